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
    // The first segment that holds `x`, by bisection on the monotonic `x` (it runs inside the
    // right-hand sides: a motor curve per wheel per evaluation): the first `i` whose far end
    // has reached `x` is the only candidate, since every earlier segment ends short of it.
    let ascending = point(0).0 <= point(n - 1).0;
    let short_of = |i: usize| {
        let far = point(i + 1).0;
        if ascending { far < x } else { far > x }
    };
    let (mut lo_i, mut hi_i) = (0, n - 1);
    while lo_i < hi_i {
        let mid = lo_i + (hi_i - lo_i) / 2;
        if short_of(mid) {
            lo_i = mid + 1;
        } else {
            hi_i = mid;
        }
    }
    let inside = (lo_i < n - 1)
        .then(|| segment(lo_i))
        .filter(|(lo, hi)| x >= lo.0 && x <= hi.0);
    let (lo, hi) = match (inside, outside) {
        (Some(s), _) => s,
        (None, Outside::Refuse) => return None,
        (None, Outside::Extend) => {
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

    extern crate std;
    use std::vec::Vec;

    /// The segment search as first written: the first segment, in order, that holds `x`.
    fn linear_search(pts: &[(f64, f64)], x: f64, outside: Outside) -> Option<f64> {
        let n = pts.len();
        let seg = |i: usize| {
            let (a, b) = (pts[i], pts[i + 1]);
            if a.0 <= b.0 { (a, b) } else { (b, a) }
        };
        match (0..n - 1).map(seg).find(|(lo, hi)| x >= lo.0 && x <= hi.0) {
            Some((lo, hi)) if hi.0 == lo.0 => Some(lo.1),
            Some((lo, hi)) => Some(lo.1 + (x - lo.0) / (hi.0 - lo.0) * (hi.1 - lo.1)),
            None if outside == Outside::Refuse => None,
            None => interpolate(n, |i| pts[i], x, outside),
        }
    }

    #[test]
    fn the_bisection_finds_the_segment_the_linear_search_finds() {
        // Tables with repeated x (steps), ascending and descending, probed at every node,
        // between nodes, outside and at NaN: bit-identical to the linear search.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in 2..12 {
            for descending in [false, true] {
                let mut x = 0.0;
                let mut pts = Vec::new();
                for _ in 0..n {
                    if next() > 0.3 {
                        x += next();
                    }
                    pts.push((x, next() * 10.0 - 5.0));
                }
                if descending {
                    pts.reverse();
                }
                let mut probes: Vec<f64> = pts.iter().map(|p| p.0).collect();
                probes.extend((0..40).map(|_| next() * (x + 2.0) - 1.0));
                probes.push(f64::NAN);
                for q in probes {
                    let got = interpolate(n, |i| pts[i], q, Outside::Refuse);
                    let want = linear_search(&pts, q, Outside::Refuse);
                    assert_eq!(
                        got.map(f64::to_bits),
                        want.map(f64::to_bits),
                        "{pts:?} at {q}"
                    );
                }
            }
        }
    }
}
