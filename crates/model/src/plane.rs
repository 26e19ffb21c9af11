//! Plane geometry of at most [`CAPACITY`] points, without allocation: the support polygon
//! (convex hull) and how far a point lies inside it, and how far a set of points is from
//! lying on one line. The layout's validation and the static load sharing both ask these
//! questions of the units' positions, so they are answered once here.

use crate::math::{fabs, sqrt};

/// The most points looked at: the layout's maximum, 8 (`layout` asserts it at compile time;
/// the constant is not imported from there, which would make the two files import each other).
pub(crate) const CAPACITY: usize = 8;

/// `(b − a) × (c − a)`: twice the signed area of the triangle a, b, c (> 0 counter-clockwise).
fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    sqrt(dx * dx + dy * dy)
}

/// How far the points are from one line \[m\]: the largest distance of a point from the line
/// through the two points farthest apart (0 when all lie on one line or coincide). Only the
/// first [`CAPACITY`] points are looked at.
pub(crate) fn width_off_line_m(points: &[[f64; 2]]) -> f64 {
    let points = &points[..points.len().min(CAPACITY)];
    let (mut a, mut b, mut span) = ([0.0; 2], [0.0; 2], 0.0);
    for (i, &p) in points.iter().enumerate() {
        for &q in &points[i + 1..] {
            let d = distance(p, q);
            if d > span {
                (a, b, span) = (p, q, d);
            }
        }
    }
    if span == 0.0 {
        return 0.0;
    }
    points
        .iter()
        .map(|&p| fabs(cross(a, b, p)) / span)
        .fold(0.0, f64::max)
}

/// The convex hull of the points, counter-clockwise, without repeated or collinear vertices
/// (Andrew's monotone chain); the vertices are in `out[..n]`, `n` returned. Only the first
/// [`CAPACITY`] points are looked at.
pub(crate) fn convex_hull(points: &[[f64; 2]], out: &mut [[f64; 2]; CAPACITY]) -> usize {
    let n = points.len().min(CAPACITY);
    let mut sorted = [[0.0; 2]; CAPACITY];
    sorted[..n].copy_from_slice(&points[..n]);
    let sorted = &mut sorted[..n];
    sorted.sort_unstable_by(|p, q| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])));
    if n < 3 {
        out[..n].copy_from_slice(sorted);
        return n;
    }
    // Lower then upper chain into one buffer of at most 2n points.
    let mut chain = [[0.0; 2]; 2 * CAPACITY];
    let mut k = 0;
    for &p in sorted.iter() {
        while k >= 2 && cross(chain[k - 2], chain[k - 1], p) <= 0.0 {
            k -= 1;
        }
        chain[k] = p;
        k += 1;
    }
    let lower = k + 1;
    for &p in sorted.iter().rev().skip(1) {
        while k >= lower && cross(chain[k - 2], chain[k - 1], p) <= 0.0 {
            k -= 1;
        }
        chain[k] = p;
        k += 1;
    }
    // The last point repeats the first.
    let m = (k - 1).min(CAPACITY);
    out[..m].copy_from_slice(&chain[..m]);
    m
}

/// Signed distance of `p` inside the convex hull of `points` \[m\]: the distance to the
/// nearest edge, > 0 inside, 0 on an edge, < 0 outside (then minus the largest distance
/// beyond an edge's line: the distance to the polygon where its nearest point is on an edge). `f64::NEG_INFINITY` when the points do not
/// span an area (fewer than three off one line): no polygon to be inside.
pub(crate) fn depth_inside_hull_m(points: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let mut hull = [[0.0; 2]; CAPACITY];
    let n = convex_hull(points, &mut hull);
    if n < 3 {
        return f64::NEG_INFINITY;
    }
    let mut depth = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (hull[i], hull[(i + 1) % n]);
        depth = depth.min(cross(a, b, p) / distance(a, b));
    }
    depth
}

#[cfg(test)]
mod tests {
    use super::*;

    const RECT: [[f64; 2]; 4] = [[0.6, 0.4], [0.6, -0.4], [-0.6, 0.4], [-0.6, -0.4]];

    #[test]
    fn a_line_has_no_width_and_a_rectangle_its_shorter_side_across_the_diagonal() {
        assert_eq!(width_off_line_m(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]), 0.0);
        assert_eq!(width_off_line_m(&[[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]]), 0.0);
        // The farthest pair of the rectangle is a diagonal; the other corners lie
        // (2·0.6·0.4·2)/|diag| = 0.96/1.4422 from it.
        let w = width_off_line_m(&RECT);
        assert!((w - 0.96 / libm::hypot(1.2, 0.8)).abs() < 1e-15, "{w}");
    }

    #[test]
    fn the_hull_drops_inner_and_collinear_points_and_runs_counter_clockwise() {
        let pts = [
            [0.6, 0.4],
            [0.0, 0.4], // on the left edge
            [0.6, -0.4],
            [0.0, 0.0], // inside
            [-0.6, 0.4],
            [-0.6, -0.4],
        ];
        let mut hull = [[0.0; 2]; CAPACITY];
        let n = convex_hull(&pts, &mut hull);
        assert_eq!(n, 4);
        assert_eq!(
            &hull[..n],
            &[[-0.6, -0.4], [0.6, -0.4], [0.6, 0.4], [-0.6, 0.4]]
        );
    }

    #[test]
    fn depth_is_the_distance_to_the_nearest_edge_with_its_sign() {
        assert!((depth_inside_hull_m(&RECT, [0.0, 0.0]) - 0.4).abs() < 1e-15);
        assert!((depth_inside_hull_m(&RECT, [0.5, 0.0]) - 0.1).abs() < 1e-15);
        assert!(depth_inside_hull_m(&RECT, [0.6, 0.0]).abs() < 1e-15);
        assert!((depth_inside_hull_m(&RECT, [0.7, 0.0]) + 0.1).abs() < 1e-15);
        let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert_eq!(depth_inside_hull_m(&line, [1.0, 0.0]), f64::NEG_INFINITY);
    }
}
