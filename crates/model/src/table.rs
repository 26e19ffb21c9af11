//! Piecewise-linear tables: the one interpolation every datasheet curve in SDU goes through
//! (the airspring's force and volume tables, the motor's load test, the design tools' motor
//! table). One place so that one table gives one value whatever reads it.
//!
//! `no_std` and allocation-free: the points come from a closure over an index, so a caller
//! reads its own rows (a struct field, two arrays) without copying them.

/// What a value outside the table's range of `x` gives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outside {
    /// Nothing (`None`): a datasheet says nothing beyond its tested range.
    Refuse,
    /// The end segment extended (a smooth physical curve, e.g. a bellows volume).
    Extend,
}

/// `y(x)` on the polyline through `n` points `point(0)…point(n-1)`, whose `x` is monotonic
/// (ascending or descending; equal neighbours give the first one's `y`). Each segment is
/// interpolated from its lower-`x` end, `y_lo + t·(y_hi − y_lo)` with `t = (x − x_lo)/(x_hi
/// − x_lo)`. `None` for no points, for one point unless `x` is its `x`, and outside the
/// range when `outside` is [`Outside::Refuse`]; a NaN `x` gives NaN (or `None` when refused).
pub fn interpolate(
    n: usize,
    point: impl Fn(usize) -> (f64, f64),
    x: f64,
    outside: Outside,
) -> Option<f64> {
    match n {
        0 => return None,
        1 => {
            let (x0, y0) = point(0);
            return (x == x0 || outside == Outside::Extend).then_some(y0);
        }
        _ => {}
    }
    let segment = |i: usize| {
        let (a, b) = (point(i), point(i + 1));
        if a.0 <= b.0 { (a, b) } else { (b, a) }
    };
    let inside = (0..n - 1)
        .map(segment)
        .find(|(lo, hi)| x >= lo.0 && x <= hi.0);
    let (lo, hi) = match (inside, outside) {
        (Some(s), _) => s,
        (None, Outside::Refuse) => return None,
        (None, Outside::Extend) => {
            let ascending = point(0).0 <= point(n - 1).0;
            let (low_end, high_end) = if ascending {
                (segment(0), segment(n - 2))
            } else {
                (segment(n - 2), segment(0))
            };
            // NaN compares false: the high end, where NaN stays NaN.
            if x < low_end.0.0 { low_end } else { high_end }
        }
    };
    if hi.0 == lo.0 {
        return Some(lo.1);
    }
    let t = (x - lo.0) / (hi.0 - lo.0);
    Some(lo.1 + t * (hi.1 - lo.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(x: f64, outside: Outside) -> Option<f64> {
        let pts = [(0.0, 0.0), (1.0, 10.0), (3.0, 30.0), (4.0, 20.0)];
        interpolate(pts.len(), |i| pts[i], x, outside)
    }

    #[test]
    fn inside_the_table_it_is_the_chord_of_the_segment() {
        assert_eq!(table(0.5, Outside::Refuse), Some(5.0));
        assert_eq!(table(2.0, Outside::Refuse), Some(20.0));
        assert_eq!(table(3.5, Outside::Refuse), Some(25.0));
        // The points themselves.
        for (x, y) in [(0.0, 0.0), (1.0, 10.0), (3.0, 30.0), (4.0, 20.0)] {
            assert_eq!(table(x, Outside::Refuse), Some(y));
        }
    }

    #[test]
    fn outside_it_refuses_or_extends_the_end_segment() {
        assert_eq!(table(-1.0, Outside::Refuse), None);
        assert_eq!(table(5.0, Outside::Refuse), None);
        assert_eq!(table(-1.0, Outside::Extend), Some(-10.0));
        assert_eq!(table(5.0, Outside::Extend), Some(10.0));
        assert!(table(f64::NAN, Outside::Refuse).is_none());
        assert!(table(f64::NAN, Outside::Extend).is_some_and(f64::is_nan));
    }

    #[test]
    fn a_descending_table_gives_the_same_values_as_its_reverse() {
        let up = [(1.0, 2.0), (2.0, 5.0), (4.0, 1.0)];
        let down = [(4.0, 1.0), (2.0, 5.0), (1.0, 2.0)];
        for x in [0.0, 1.0, 1.3, 2.0, 3.7, 4.0, 6.0] {
            for o in [Outside::Refuse, Outside::Extend] {
                let a = interpolate(3, |i| up[i], x, o);
                let b = interpolate(3, |i| down[i], x, o);
                assert_eq!(a, b, "x = {x}, {o:?}");
            }
        }
    }

    #[test]
    fn degenerate_tables() {
        assert_eq!(interpolate(0, |_| (0.0, 0.0), 1.0, Outside::Extend), None);
        assert_eq!(
            interpolate(1, |_| (1.0, 7.0), 1.0, Outside::Refuse),
            Some(7.0)
        );
        assert_eq!(interpolate(1, |_| (1.0, 7.0), 2.0, Outside::Refuse), None);
        assert_eq!(
            interpolate(1, |_| (1.0, 7.0), 2.0, Outside::Extend),
            Some(7.0)
        );
        let dup = [(1.0, 3.0), (1.0, 9.0)];
        assert_eq!(interpolate(2, |i| dup[i], 1.0, Outside::Refuse), Some(3.0));
    }
}
