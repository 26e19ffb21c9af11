//! Drawing prepared charts with plotters' SVG backend.

use std::ops::Range;

use plotters::backend::SVGBackend;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::{
    BLACK, ChartBuilder, Color, DrawingArea, DrawingBackend, IntoDrawingArea, LineSeries,
    PathElement, RGBColor, SeriesLabelPosition, ShapeStyle, WHITE,
};

use crate::data::{PreparedChart, prepare};
use crate::font::{FAMILY, ensure_registered};
use crate::{Chart, LineStyle, PlotError, Scale};

/// Largest accepted width or height of one chart, in pixels.
pub(crate) const MAX_SIDE_PX: u32 = 20_000;

/// Matplotlib's "tab10" colours; series `i` gets `PALETTE[i % 10]`.
const PALETTE: [RGBColor; 10] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0x17, 0xbe, 0xcf),
];

const LINE_WIDTH: u32 = 2;
const TITLE_SIZE: u32 = 22;
const DESC_SIZE: u32 = 16;
const TICK_SIZE: u32 = 14;
const LEGEND_SIZE: u32 = 14;
const LEGEND_LINE_PX: i32 = 24;
const X_LABEL_AREA_PX: u32 = 50;

/// Dashed and dotted lines are drawn by plotters as solid polylines whose
/// opacity is one of these marker values (exact binary fractions, so they are
/// printed exactly), and the finished SVG gets the marker replaced by full
/// opacity plus an SVG `stroke-dasharray`. plotters' own `DashedLineSeries`
/// emits one `<polyline>` per dash, which for a dense or noisy series means
/// tens of thousands of elements; a dash array keeps one element per line and
/// lets the viewer lay the dashes out continuously. No other element uses
/// these opacities, and text cannot contain them (attribute quotes are
/// escaped in text), so the replacement is exact.
const DASHED_MARKER_ALPHA: f64 = 127.0 / 128.0;
/// See [`DASHED_MARKER_ALPHA`].
const DOTTED_MARKER_ALPHA: f64 = 253.0 / 256.0;

fn marker_alpha(style: LineStyle) -> f64 {
    match style {
        LineStyle::Solid => 1.0,
        LineStyle::Dashed => DASHED_MARKER_ALPHA,
        LineStyle::Dotted => DOTTED_MARKER_ALPHA,
    }
}

/// Turns the marker opacities into dash arrays, see [`DASHED_MARKER_ALPHA`].
fn apply_dash_markers(svg: &str) -> String {
    let dashed = format!("opacity=\"{DASHED_MARKER_ALPHA}\"");
    let dotted = format!("opacity=\"{DOTTED_MARKER_ALPHA}\"");
    svg.replace(&dashed, "opacity=\"1\" stroke-dasharray=\"10 6\"")
        .replace(
            &dotted,
            "opacity=\"1\" stroke-dasharray=\"1 5\" stroke-linecap=\"round\"",
        )
}

fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

fn check_size(chart: &Chart) -> Result<(), PlotError> {
    let ok = |v: u32| (1..=MAX_SIDE_PX).contains(&v);
    if ok(chart.width_px) && ok(chart.height_px) {
        Ok(())
    } else {
        Err(PlotError::InvalidSize {
            title: chart.title.clone(),
            width_px: chart.width_px,
            height_px: chart.height_px,
        })
    }
}

/// Renders `charts` stacked vertically into one SVG document.
pub(crate) fn render(charts: &[Chart]) -> Result<String, PlotError> {
    ensure_registered()?;
    let mut prepared = Vec::with_capacity(charts.len());
    for chart in charts {
        check_size(chart)?;
        prepared.push(prepare(chart)?);
    }
    let width = charts.iter().map(|c| c.width_px).max().unwrap_or(1);
    let mut breaks = Vec::with_capacity(charts.len());
    let mut height = 0u32;
    for chart in charts {
        breaks.push(height);
        height = height.saturating_add(chart.height_px);
    }

    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        // Breakpoints are the panels' top edges after the first one.
        let areas = root.split_by_breakpoints::<u32, u32, _, _>([], &breaks[1..]);
        for ((area, chart), prep) in areas.iter().zip(charts).zip(&prepared) {
            draw_chart(area, chart, prep)?;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(apply_dash_markers(&buf))
}

fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    prep: &PreparedChart,
) -> Result<(), PlotError> {
    let (x_lo, x_hi) = prep.x_range;
    let (y_lo, y_hi) = prep.y_range;
    let (xs, ys) = (chart.x_scale, chart.y_scale);
    let x_fmt = move |v: &f64| axis_tick(*v, x_lo, x_hi, xs);
    let y_fmt = move |v: &f64| axis_tick(*v, y_lo, y_hi, ys);

    let mut cc = ChartBuilder::on(area)
        .caption(&chart.title, (FAMILY, TITLE_SIZE))
        .margin(12)
        .x_label_area_size(X_LABEL_AREA_PX)
        .y_label_area_size(y_label_area_px(y_lo, y_hi, ys))
        .build_cartesian_2d(Axis::new(x_lo, x_hi, xs), Axis::new(y_lo, y_hi, ys))
        .map_err(draw_err)?;

    cc.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FAMILY, TICK_SIZE))
        .axis_desc_style((FAMILY, DESC_SIZE))
        .bold_line_style(RGBColor(0xd0, 0xd0, 0xd0))
        .light_line_style(RGBColor(0xf0, 0xf0, 0xf0))
        .max_light_lines(1)
        .draw()
        .map_err(draw_err)?;

    let mut any_label = false;
    for s in &prep.series {
        let shape = ShapeStyle {
            color: PALETTE[s.index % PALETTE.len()].mix(marker_alpha(s.style)),
            filled: false,
            stroke_width: LINE_WIDTH,
        };
        // A series with nothing to draw still gets its legend entry. (The
        // legend element's origin is the left end of the legend area.)
        let empty = [Vec::new()];
        let lines = if s.polylines.is_empty() {
            &empty[..]
        } else {
            &s.polylines[..]
        };
        for (i, line) in lines.iter().enumerate() {
            let points = line.iter().copied();
            let anno = cc
                .draw_series(LineSeries::new(points, shape))
                .map_err(draw_err)?;
            if i == 0 && !s.label.is_empty() {
                any_label = true;
                anno.label(s.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + LEGEND_LINE_PX, y)], shape)
                });
            }
        }
    }

    if any_label {
        cc.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(10)
            .legend_area_size(LEGEND_LINE_PX + 6)
            .label_font((FAMILY, LEGEND_SIZE))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.5))
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

/// An axis in its own space (`log10 v` on a log axis, see [`crate::data::to_axis`]): mapped
/// linearly to pixels; its ticks are plotters' linear ones, or on a log axis the decades and
/// their 2× and 5× ([`log_ticks`]).
struct Axis {
    linear: RangedCoordf64,
    lo: f64,
    hi: f64,
    scale: Scale,
}

impl Axis {
    fn new(lo: f64, hi: f64, scale: Scale) -> Self {
        Self {
            linear: (lo..hi).into(),
            lo,
            hi,
            scale,
        }
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.linear.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        match self.scale {
            Scale::Linear => self.linear.key_points(hint),
            Scale::Log10 => log_ticks(self.lo, self.hi, hint.max_num_points()),
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// Tick positions (in decades, `log10 v`) of a log axis spanning `lo..=hi` decades, at most
/// `max_points` of them: `1·10^k` at every decade (every `m`-th decade when there are more
/// than `max_points`), plus `2·10^k` and `5·10^k`, then all of `1..9·10^k`, when they fit.
/// A span too short to hold two of those falls back to linear ticks of the values.
pub(crate) fn log_ticks(lo: f64, hi: f64, max_points: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) || max_points == 0 {
        return Vec::new();
    }
    let ladder = |mantissas: &[f64], every: i64| -> Vec<f64> {
        // Decades lo..hi are at most ±~1233 (usable f64), so the casts are exact.
        let (k0, k1) = (lo.floor() as i64, hi.ceil() as i64);
        let mut v = Vec::new();
        for k in k0..=k1 {
            if k.rem_euclid(every) != 0 {
                continue;
            }
            for m in mantissas {
                let t = k as f64 + m.log10();
                // An end that is itself on the ladder (50 Hz) stays in despite rounding.
                if t >= lo - 1e-12 && t <= hi + 1e-12 {
                    v.push(t);
                }
            }
        }
        v
    };
    let sets: [&[f64]; 3] = [
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
        &[1.0, 2.0, 5.0],
        &[1.0],
    ];
    for set in sets {
        let t = ladder(set, 1);
        if t.len() <= max_points && t.len() >= 2 {
            return t;
        }
    }
    let decades = ladder(&[1.0], 1);
    if decades.len() > max_points {
        let every = decades.len().div_ceil(max_points);
        return ladder(&[1.0], i64::try_from(every).unwrap_or(i64::MAX));
    }
    // Less than two ticks of the ladder in the span: linear ticks of the values.
    let (a, b) = (10f64.powf(lo), 10f64.powf(hi));
    let lin: RangedCoordf64 = (a..b).into();
    lin.key_points(max_points)
        .into_iter()
        .filter(|v| *v > 0.0)
        .map(f64::log10)
        .filter(|t| (lo..=hi).contains(t))
        .collect()
}

/// A tick label: [`format_tick`] on a linear axis; on a log axis the value `10^t` itself,
/// three significant digits at most (`0.5`, `20`, `2e-4`).
fn axis_tick(t: f64, lo: f64, hi: f64, scale: Scale) -> String {
    match scale {
        Scale::Linear => format_tick(t, lo, hi),
        Scale::Log10 => format_log_tick(10f64.powf(t)),
    }
}

/// `v` (positive) with at most three significant digits: decimals between 10⁻³ and 10⁵,
/// scientific notation outside.
pub(crate) fn format_log_tick(v: f64) -> String {
    if (1e-3..1e5).contains(&v) {
        // Decimals so that three significant digits show; 0..=5 here, so the cast is exact.
        let decimals = (2.0 - v.log10().floor()).clamp(0.0, 5.0) as usize;
        trim_zeros(&format!("{v:.decimals$}")).to_string()
    } else {
        let s = format!("{v:.2e}");
        match s.split_once('e') {
            Some((mantissa, exp)) => format!("{}e{exp}", trim_zeros(mantissa)),
            None => s,
        }
    }
}

/// Width of the y label area: room for the widest tick label plus the
/// rotated axis description.
fn y_label_area_px(lo: f64, hi: f64, scale: Scale) -> u32 {
    let mid = 0.5 * (lo + hi);
    let chars = [lo, mid, hi, lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo)]
        .iter()
        .map(|&v| axis_tick(v, lo, hi, scale).chars().count())
        .max()
        .unwrap_or(4);
    let chars = u32::try_from(chars).unwrap_or(u32::MAX).min(20);
    // ~0.6 em per character at the tick font size, plus the description.
    (chars * TICK_SIZE * 6 / 10 + DESC_SIZE + 24).clamp(50, 200)
}

/// Formats a tick value on an axis spanning `lo..hi`: plain decimals with
/// just enough digits to tell ticks apart, scientific notation for very
/// large or very small magnitudes, `0` for zero (and round-off noise near
/// it).
pub(crate) fn format_tick(v: f64, lo: f64, hi: f64) -> String {
    let span = (hi - lo).abs();
    let step = if span > 0.0 {
        span / 10.0
    } else {
        v.abs().max(1.0)
    };
    if v == 0.0 || v.abs() < step * 1e-6 {
        return "0".to_string();
    }
    let mag = lo.abs().max(hi.abs());
    let s = if !(1e-3..1e6).contains(&mag) {
        // Mantissa digits so that one step shows.
        let digits = ((v.abs() / step).log10().ceil() + 1.0).clamp(0.0, 15.0);
        // Clamped to 0..=15 above, so the cast is exact.
        let digits = digits as usize;
        let s = format!("{v:.digits$e}");
        match s.split_once('e') {
            Some((mantissa, exp)) => format!("{}e{exp}", trim_zeros(mantissa)),
            None => s,
        }
    } else {
        let decimals = (-step.log10().floor() + 1.0).clamp(0.0, 15.0);
        let decimals = decimals as usize;
        trim_zeros(&format!("{v:.decimals$}")).to_string()
    };
    if s == "-0" { "0".to_string() } else { s }
}

/// `"1.500"` → `"1.5"`, `"2.000"` → `"2"`; integers are left alone.
fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::{format_log_tick, format_tick, log_ticks};

    fn values(t: &[f64]) -> Vec<String> {
        t.iter().map(|t| format_log_tick(10f64.powf(*t))).collect()
    }

    #[test]
    fn log_ticks_are_decades_and_their_multiples() {
        // 0.5 ..= 50 Hz: with room, 1..9 per decade; with less, 1-2-5; then decades.
        let (lo, hi) = (0.5f64.log10(), 50f64.log10());
        assert_eq!(values(&log_ticks(lo, hi, 100)).len(), 19);
        assert_eq!(
            values(&log_ticks(lo, hi, 10)),
            ["0.5", "1", "2", "5", "10", "20", "50"]
        );
        assert_eq!(values(&log_ticks(lo, hi, 3)), ["1", "10"]);
        // Twelve decades into five ticks: every third decade.
        assert_eq!(
            values(&log_ticks(-6.0, 6.0, 5)),
            ["1e-6", "0.001", "1", "1000", "1e6"]
        );
        // Less than a 1-2-5 step: linear ticks of the values, all inside.
        let t = log_ticks(1.1f64.log10(), 1.9f64.log10(), 10);
        assert!(t.len() >= 2, "{t:?}");
        assert!(
            t.iter()
                .all(|t| (1.1f64.log10()..=1.9f64.log10()).contains(t))
        );
        assert!(log_ticks(1.0, 1.0, 10).is_empty());
        assert!(log_ticks(0.0, 1.0, 0).is_empty());
    }

    #[test]
    fn log_tick_labels() {
        assert_eq!(format_log_tick(0.5), "0.5");
        assert_eq!(format_log_tick(1.0), "1");
        assert_eq!(format_log_tick(20.0), "20");
        assert_eq!(format_log_tick(0.001), "0.001");
        assert_eq!(format_log_tick(2e-4), "2e-4");
        assert_eq!(format_log_tick(3e5), "3e5");
        assert_eq!(format_log_tick(10f64.powf(2f64.log10() + 1.0)), "20");
    }

    #[test]
    fn tick_formatting() {
        assert_eq!(format_tick(0.0, -1.0, 1.0), "0");
        assert_eq!(format_tick(5.5e-17, -1.0, 1.0), "0");
        assert_eq!(format_tick(0.25, -1.0, 1.0), "0.25");
        assert_eq!(format_tick(0.2, -1.0, 1.0), "0.2");
        assert_eq!(format_tick(-0.5, -1.0, 1.0), "-0.5");
        assert_eq!(format_tick(100.0, 0.0, 1000.0), "100");
        assert_eq!(format_tick(3e-4, 0.0, 5e-4), "3e-4");
        assert_eq!(format_tick(3.5e-4, 0.0, 5e-4), "3.5e-4");
        assert_eq!(format_tick(2.5e7, 0.0, 1e8), "2.5e7");
        assert_eq!(format_tick(1000.002, 1000.0, 1000.01), "1000.002");
    }
}
