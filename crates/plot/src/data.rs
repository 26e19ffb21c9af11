//! Data preparation: validation, skipping non-finite points, clipping to the
//! x range, axis ranges and decimation. Nothing here touches plotters.

use crate::{Chart, LineStyle, PlotError, Scale};

/// Upper bound (approximately, see [`decimate_min_max`]) on the number of
/// points drawn per series. Longer series are decimated for drawing.
pub const MAX_DRAW_POINTS: usize = 4000;

/// Values beyond this magnitude are treated as non-finite, so that spans and
/// paddings computed from them cannot overflow to infinity.
const MAX_MAGNITUDE: f64 = f64::MAX / 4.0;

/// Relative padding added on each side of the y range.
const Y_PADDING: f64 = 0.05;

/// A series ready to draw: polylines inside the x range, decimated.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PreparedSeries {
    pub label: String,
    pub style: LineStyle,
    /// Index into the palette.
    pub index: usize,
    /// Connected pieces; a non-finite point or leaving the x range breaks
    /// the line.
    pub polylines: Vec<Vec<(f64, f64)>>,
}

/// A chart ready to draw. Coordinates are in axis space: `log10 v` on a logarithmic axis.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PreparedChart {
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub series: Vec<PreparedSeries>,
}

fn usable(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_MAGNITUDE
}

/// `v` in the axis' own space: itself, or `log10 v` on a log axis (NaN, i.e. skipped, for a
/// value that is not positive).
pub(crate) fn to_axis(v: f64, scale: Scale) -> f64 {
    match scale {
        Scale::Linear => v,
        Scale::Log10 if v > 0.0 => v.log10(),
        Scale::Log10 => f64::NAN,
    }
}

/// Validates a chart and computes everything needed to draw it.
pub(crate) fn prepare(chart: &Chart) -> Result<PreparedChart, PlotError> {
    if chart.series.is_empty() {
        return Err(PlotError::NoSeries {
            title: chart.title.clone(),
        });
    }
    for s in &chart.series {
        if s.x.len() != s.y.len() {
            return Err(PlotError::LengthMismatch {
                title: chart.title.clone(),
                label: s.label.clone(),
                x_len: s.x.len(),
                y_len: s.y.len(),
            });
        }
        if s.x.is_empty() {
            return Err(PlotError::EmptySeries {
                title: chart.title.clone(),
                label: s.label.clone(),
            });
        }
    }

    // Every series in axis space (a copy only where an axis is logarithmic).
    fn axis(v: &[f64], scale: Scale) -> std::borrow::Cow<'_, [f64]> {
        match scale {
            Scale::Linear => std::borrow::Cow::Borrowed(v),
            Scale::Log10 => v.iter().map(|&x| to_axis(x, scale)).collect(),
        }
    }
    let xy: Vec<_> = chart
        .series
        .iter()
        .map(|s| (axis(&s.x, chart.x_scale), axis(&s.y, chart.y_scale)))
        .collect();

    let x_range = match chart.x_range {
        Some((lo_v, hi_v)) => {
            let (lo, hi) = (to_axis(lo_v, chart.x_scale), to_axis(hi_v, chart.x_scale));
            if !(usable(lo) && usable(hi) && lo < hi) {
                return Err(PlotError::InvalidXRange {
                    title: chart.title.clone(),
                    lo: lo_v,
                    hi: hi_v,
                });
            }
            (lo, hi)
        }
        None => data_x_range(&xy),
    };

    let mut series = Vec::with_capacity(chart.series.len());
    let mut y_min = f64::INFINITY;
    let mut y_max = f64::NEG_INFINITY;
    for (index, (s, (x, y))) in chart.series.iter().zip(&xy).enumerate() {
        let polylines = clip_polylines(x, y, x_range.0, x_range.1);
        for &(_, y) in polylines.iter().flatten() {
            y_min = y_min.min(y);
            y_max = y_max.max(y);
        }
        series.push(PreparedSeries {
            label: s.label.clone(),
            style: s.style,
            index,
            polylines: decimate_polylines(polylines, MAX_DRAW_POINTS),
        });
    }
    let y_range = if y_min <= y_max {
        padded_range(y_min, y_max)
    } else {
        (-1.0, 1.0)
    };
    Ok(PreparedChart {
        x_range,
        y_range,
        series,
    })
}

/// The x extent of all usable points (in axis space), made non-degenerate.
fn data_x_range<X: AsRef<[f64]>>(series: &[(X, X)]) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for (sx, sy) in series {
        for (&x, &y) in sx.as_ref().iter().zip(sy.as_ref()) {
            if usable(x) && usable(y) {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    if lo > hi {
        (0.0, 1.0)
    } else if lo == hi {
        let pad = flat_pad(lo);
        (lo - pad, hi + pad)
    } else {
        (lo, hi)
    }
}

/// Half-width given to a range whose ends coincide at `v`.
fn flat_pad(v: f64) -> f64 {
    let pad = v.abs() * Y_PADDING;
    // Below ~1e-290 the padding would be subnormal or zero; use 1 instead.
    if pad > 1e-290 { pad } else { 1.0 }
}

/// `[lo, hi]` widened by [`Y_PADDING`] of its span on each side; a flat range
/// (`lo == hi`) gets ±5 % of its value (±1 around zero).
pub(crate) fn padded_range(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 {
        let pad = span * Y_PADDING;
        (lo - pad, hi + pad)
    } else {
        let pad = flat_pad(lo);
        (lo - pad, lo + pad)
    }
}

/// Splits the points into polylines of usable points and clips them to
/// `x ∈ [lo, hi]`. A segment crossing an end of the range is cut at the
/// crossing (linear interpolation). Works for any x order.
pub(crate) fn clip_polylines(x: &[f64], y: &[f64], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| lo <= p.0 && p.0 <= hi;
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    let flush = |cur: &mut Vec<(f64, f64)>, out: &mut Vec<Vec<(f64, f64)>>| {
        if !cur.is_empty() {
            out.push(std::mem::take(cur));
        }
    };
    for (&xi, &yi) in x.iter().zip(y) {
        if !(usable(xi) && usable(yi)) {
            flush(&mut cur, &mut out);
            prev = None;
            continue;
        }
        let p = (xi, yi);
        match prev {
            None => {
                if inside(p) {
                    cur.push(p);
                }
            }
            Some(q) => {
                if let Some((a, b)) = clip_segment(q, p, lo, hi) {
                    if !inside(q) {
                        // Entering the range (cur is empty: it was flushed
                        // when the line left the range or broke).
                        flush(&mut cur, &mut out);
                        cur.push(a);
                    }
                    cur.push(b);
                    if !inside(p) {
                        flush(&mut cur, &mut out);
                    }
                }
            }
        }
        prev = Some(p);
    }
    flush(&mut cur, &mut out);
    out
}

/// The part of segment `q`–`p` with `x ∈ [lo, hi]`, if any. Ends that are
/// inside are returned exactly.
fn clip_segment(
    q: (f64, f64),
    p: (f64, f64),
    lo: f64,
    hi: f64,
) -> Option<((f64, f64), (f64, f64))> {
    let dx = p.0 - q.0;
    if dx == 0.0 {
        return (lo <= q.0 && q.0 <= hi).then_some((q, p));
    }
    let t_lo = (lo - q.0) / dx;
    let t_hi = (hi - q.0) / dx;
    let t0 = t_lo.min(t_hi).max(0.0);
    let t1 = t_lo.max(t_hi).min(1.0);
    if t0 > t1 {
        return None;
    }
    let at = |t: f64, bound: f64| (bound, q.1 + (p.1 - q.1) * t);
    let a = if t0 <= 0.0 {
        q
    } else {
        at(t0, if dx > 0.0 { lo } else { hi })
    };
    let b = if t1 >= 1.0 {
        p
    } else {
        at(t1, if dx > 0.0 { hi } else { lo })
    };
    Some((a, b))
}

/// Decimates a series' polylines together so that the whole series stays
/// within about `max_points`.
fn decimate_polylines(polylines: Vec<Vec<(f64, f64)>>, max_points: usize) -> Vec<Vec<(f64, f64)>> {
    let total: usize = polylines.iter().map(Vec::len).sum();
    let max_points = max_points.max(2);
    if total <= max_points {
        return polylines;
    }
    let bucket = total.div_ceil(max_points / 2);
    polylines
        .iter()
        .map(|line| decimate_buckets(line, bucket))
        .collect()
}

/// Min/max decimation of a polyline for drawing.
///
/// If `points` has at most `max_points` points (values below 2 count as 2)
/// they are returned unchanged. Otherwise the points are split, in order,
/// into `max_points / 2` buckets of equal count (the last may be shorter),
/// and each bucket is replaced by its point of minimum y and its point of
/// maximum y, in their original order (one point if they coincide). The
/// result has at most `max_points` points, and every bucket's extremes
/// survive, so the global minimum and maximum and every peak remain visible
/// exactly; only detail that is finer than a pixel at typical chart widths is
/// lost. The first and last points are kept only if they are extremes of
/// their bucket, so the line may start or end up to one bucket inside the
/// data's x extent.
///
/// Buckets go by point count, not by x, so the function works for any x
/// order but assumes roughly uniform sampling for the best picture. Points
/// should be finite: a NaN y is never selected as an extreme unless it
/// starts its bucket.
pub fn decimate_min_max(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let max_points = max_points.max(2);
    if points.len() <= max_points {
        return points.to_vec();
    }
    decimate_buckets(points, points.len().div_ceil(max_points / 2))
}

/// Keeps the min-y and max-y point of each run of `bucket` points.
fn decimate_buckets(points: &[(f64, f64)], bucket: usize) -> Vec<(f64, f64)> {
    if bucket <= 1 {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(2 * points.len().div_ceil(bucket));
    for chunk in points.chunks(bucket) {
        let mut i_min = 0;
        let mut i_max = 0;
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[i_min].1 {
                i_min = i;
            }
            if p.1 > chunk[i_max].1 {
                i_max = i;
            }
        }
        let (first, second) = if i_min <= i_max {
            (i_min, i_max)
        } else {
            (i_max, i_min)
        };
        out.push(chunk[first]);
        if second != first {
            out.push(chunk[second]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Series;

    fn chart_with(series: Series) -> Chart {
        Chart::new("t", "x", "y").with_series(series)
    }

    #[test]
    fn decimation_keeps_extremes_and_bound() {
        let n = 100_000;
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let x = f64::from(i) * 1e-3;
                (x, (x * 7.0).sin() + 0.3 * (x * 131.0).sin())
            })
            .collect();
        let mut pts = pts;
        pts[12_345].1 = 10.0; // a one-sample spike
        pts[87_654].1 = -10.0;
        let d = decimate_min_max(&pts, MAX_DRAW_POINTS);
        assert!(d.len() <= MAX_DRAW_POINTS, "{}", d.len());
        assert!(d.len() > MAX_DRAW_POINTS / 2);
        assert!(d.contains(&pts[12_345]));
        assert!(d.contains(&pts[87_654]));
        // Order is preserved.
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn decimation_short_input_unchanged() {
        let pts = vec![(0.0, 1.0), (1.0, 2.0), (2.0, 0.0)];
        assert_eq!(decimate_min_max(&pts, 4000), pts);
        assert_eq!(decimate_min_max(&pts, 0).len(), 2);
        assert!(decimate_min_max(&[], 10).is_empty());
    }

    #[test]
    fn prepared_series_is_decimated_but_range_exact() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(f64::from).collect();
        let mut y: Vec<f64> = x.iter().map(|x| (x * 0.01).sin()).collect();
        y[500] = 5.0;
        let p = prepare(&chart_with(Series::new("s", x, y))).expect("prepare");
        let pts: usize = p.series[0].polylines.iter().map(Vec::len).sum();
        assert!(pts <= MAX_DRAW_POINTS);
        assert!(p.series[0].polylines.iter().flatten().any(|p| p.1 == 5.0));
        let (lo, hi) = p.y_range;
        assert!(hi > 5.0 && lo < -1.0);
    }

    #[test]
    fn y_range_padding_and_flat() {
        let (lo, hi) = padded_range(0.0, 10.0);
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
        let (lo, hi) = padded_range(2.0, 2.0);
        assert!(lo < 2.0 && hi > 2.0);
        let (lo, hi) = padded_range(0.0, 0.0);
        assert_eq!((lo, hi), (-1.0, 1.0));
        let (lo, hi) = padded_range(-1e-300, -1e-300);
        assert!(lo < hi);
    }

    #[test]
    fn y_range_uses_only_points_in_x_range() {
        let x = vec![0.0, 1.0, 2.0, 3.0, 4.0];
        let y = vec![100.0, 1.0, 2.0, 3.0, -100.0];
        let c = chart_with(Series::new("s", x, y)).x_range(1.0, 3.0);
        let p = prepare(&c).expect("prepare");
        assert_eq!(p.x_range, (1.0, 3.0));
        let (lo, hi) = p.y_range;
        assert!((lo - 0.9).abs() < 1e-12, "{lo}");
        assert!((hi - 3.1).abs() < 1e-12, "{hi}");
    }

    #[test]
    fn clipping_interpolates_at_range_ends() {
        let x = [0.0, 2.0, 4.0];
        let y = [0.0, 2.0, 0.0];
        let lines = clip_polylines(&x, &y, 1.0, 3.0);
        assert_eq!(lines, vec![vec![(1.0, 1.0), (2.0, 2.0), (3.0, 1.0)]]);
        // Leaving and re-entering gives two pieces.
        let x = [0.0, 5.0, 0.0];
        let y = [0.0, 5.0, 0.0];
        let lines = clip_polylines(&x, &y, 1.0, 2.0);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0], vec![(1.0, 1.0), (2.0, 2.0)]);
        assert_eq!(lines[1], vec![(2.0, 2.0), (1.0, 1.0)]);
        // Entirely outside.
        assert!(clip_polylines(&[5.0, 6.0], &[0.0, 1.0], 0.0, 1.0).is_empty());
    }

    #[test]
    fn non_finite_points_break_the_line() {
        let x = [0.0, 1.0, 2.0, f64::INFINITY, 4.0, 5.0];
        let y = [0.0, 1.0, f64::NAN, 3.0, 4.0, 5.0];
        let lines = clip_polylines(&x, &y, 0.0, 5.0);
        assert_eq!(
            lines,
            vec![vec![(0.0, 0.0), (1.0, 1.0)], vec![(4.0, 4.0), (5.0, 5.0)]]
        );
        let p = prepare(&chart_with(Series::new("s", x.to_vec(), y.to_vec()))).expect("prepare");
        assert_eq!(p.x_range, (0.0, 5.0));
    }

    #[test]
    fn all_nan_gives_default_ranges() {
        let p = prepare(&chart_with(Series::new(
            "s",
            vec![f64::NAN; 3],
            vec![1.0; 3],
        )))
        .expect("prepare");
        assert_eq!(p.x_range, (0.0, 1.0));
        assert_eq!(p.y_range, (-1.0, 1.0));
    }

    #[test]
    fn validation_errors() {
        let e = prepare(&chart_with(Series::new("s", vec![1.0, 2.0], vec![1.0])));
        assert!(matches!(
            e,
            Err(PlotError::LengthMismatch {
                x_len: 2,
                y_len: 1,
                ..
            })
        ));
        let e = prepare(&chart_with(Series::new("s", vec![], vec![])));
        assert!(matches!(e, Err(PlotError::EmptySeries { .. })));
        let e = prepare(&Chart::new("t", "x", "y"));
        assert!(matches!(e, Err(PlotError::NoSeries { .. })));
        for (lo, hi) in [
            (1.0, 1.0),
            (2.0, 1.0),
            (f64::NAN, 1.0),
            (0.0, f64::INFINITY),
        ] {
            let c = chart_with(Series::new("s", vec![1.0], vec![1.0])).x_range(lo, hi);
            assert!(matches!(prepare(&c), Err(PlotError::InvalidXRange { .. })));
        }
    }

    #[test]
    fn log_axes_work_in_decades_and_skip_non_positive_values() {
        let x = vec![0.1, 1.0, 10.0, 100.0, -1.0, 1000.0];
        let y = vec![1e-2, 1.0, 0.0, 1e2, 5.0, 1e4];
        let c = chart_with(Series::new("s", x, y)).log_x().log_y();
        let p = prepare(&c).expect("prepare");
        // x spans the positive data: 10^-1 ..= 10^3, exactly.
        assert_eq!(p.x_range, (-1.0, 3.0));
        // y spans 10^-2 ..= 10^4 padded by 5 % of its 6 decades.
        assert!((p.y_range.0 + 2.3).abs() < 1e-12, "{:?}", p.y_range);
        assert!((p.y_range.1 - 4.3).abs() < 1e-12, "{:?}", p.y_range);
        // The y = 0 point (x = 10) and the x = −1 point break the line.
        let lines = &p.series[0].polylines;
        assert_eq!(lines.len(), 3, "{lines:?}");
        assert_eq!(lines[0], vec![(-1.0, -2.0), (0.0, 0.0)]);
        assert_eq!(lines[1], vec![(2.0, 2.0)]);
        assert_eq!(lines[2], vec![(3.0, 4.0)]);
    }

    #[test]
    fn log_x_range_is_given_in_values_and_must_be_positive() {
        let s = Series::new("s", vec![1.0, 10.0, 100.0], vec![1.0, 2.0, 3.0]);
        let p = prepare(&chart_with(s.clone()).log_x().x_range(2.0, 50.0)).expect("prepare");
        assert!((p.x_range.0 - 2f64.log10()).abs() < 1e-15);
        assert!((p.x_range.1 - 50f64.log10()).abs() < 1e-15);
        // Clipping interpolates along log10 x: at x = 2, y = 1 + log10 2.
        let first = p.series[0].polylines[0][0];
        assert!((first.1 - (1.0 + 2f64.log10())).abs() < 1e-12, "{first:?}");
        for (lo, hi) in [(0.0, 10.0), (-1.0, 10.0)] {
            let c = chart_with(s.clone()).log_x().x_range(lo, hi);
            assert!(matches!(
                prepare(&c),
                Err(PlotError::InvalidXRange { lo: l, .. }) if l == lo
            ));
        }
    }

    #[test]
    fn single_point_x_range_is_widened() {
        let p = prepare(&chart_with(Series::new("s", vec![3.0], vec![1.0]))).expect("prepare");
        assert!(p.x_range.0 < 3.0 && p.x_range.1 > 3.0);
    }
}
