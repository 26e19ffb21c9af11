//! Mecanum kinematics: round trips (property tests), the pure motions of thesis Fig. 3.34,
//! saturation keeping the direction.

use proptest::prelude::*;
use sdu_control::drive::{FL, FR, MecanumGeometry, RL, RR, Twist, saturate_wheels};

fn geo() -> MecanumGeometry {
    MecanumGeometry::THESIS
}

fn close(a: &Twist, b: &Twist, tol: f64) -> bool {
    (a.vx_m_s - b.vx_m_s).abs() < tol
        && (a.vy_m_s - b.vy_m_s).abs() < tol
        && (a.wz_rad_s - b.wz_rad_s).abs() < tol
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 1000,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// forward(inverse(t)) = t for any twist.
    #[test]
    fn forward_of_inverse_is_identity(vx in -2.0f64..2.0, vy in -2.0f64..2.0, wz in -2.0f64..2.0) {
        let g = geo();
        let t = Twist::new(vx, vy, wz);
        let back = g.forward(&g.inverse(&t));
        prop_assert!(close(&back, &t, 1e-12), "{:?} vs {:?}", back, t);
    }

    /// inverse(forward(w)) projects: applying it twice changes nothing, and wheel speeds that
    /// come from a twist are reproduced exactly.
    #[test]
    fn inverse_of_forward_is_a_projection(w in proptest::array::uniform4(-15.0f64..15.0)) {
        let g = geo();
        let p1 = g.inverse(&g.forward(&w));
        let p2 = g.inverse(&g.forward(&p1));
        for k in 0..4 {
            prop_assert!((p1[k] - p2[k]).abs() < 1e-10);
        }
        // The residual lies in the null space of the forward map, the one pattern
        // (+1, +1, −1, −1) (fronts against rears, no net twist).
        let r: Vec<f64> = (0..4).map(|k| w[k] - p1[k]).collect();
        prop_assert!((r[0] - r[1]).abs() < 1e-10 && (r[2] - r[3]).abs() < 1e-10 && (r[0] + r[2]).abs() < 1e-10);
        let n = g.forward(&[1.0, 1.0, -1.0, -1.0]);
        prop_assert!(close(&n, &Twist::ZERO, 1e-15));
    }

    /// Saturation scales all wheels by one factor: the twist keeps its direction.
    #[test]
    fn saturation_keeps_the_direction(vx in -3.0f64..3.0, vy in -3.0f64..3.0, wz in -3.0f64..3.0) {
        let g = geo();
        let t = Twist::new(vx, vy, wz);
        let mut w = g.inverse(&t);
        let max = 15.708;
        let s = saturate_wheels(&mut w, max);
        prop_assert!(s > 0.0 && s <= 1.0);
        prop_assert!(w.iter().all(|x| x.abs() <= max + 1e-9));
        let back = g.forward(&w);
        prop_assert!(close(&back, &t.scaled(s), 1e-9));
        // Parallel to the command (each component scaled by the same s ≥ 0).
        let cross = back.vx_m_s * t.vy_m_s - back.vy_m_s * t.vx_m_s;
        prop_assert!(cross.abs() < 1e-9);
    }
}

fn signs(w: &[f64; 4]) -> [i8; 4] {
    w.map(|x| {
        if x > 1e-12 {
            1
        } else if x < -1e-12 {
            -1
        } else {
            0
        }
    })
}

#[test]
fn fig_3_34_pure_motions() {
    let g = geo();
    // (a) forward: all four wheels forward; reverse: all back.
    assert_eq!(signs(&g.inverse(&Twist::new(1.0, 0.0, 0.0))), [1, 1, 1, 1]);
    assert_eq!(
        signs(&g.inverse(&Twist::new(-1.0, 0.0, 0.0))),
        [-1, -1, -1, -1]
    );
    // (b) lateral left: FL and RR back, FR and RL forward (diagonal pairs opposed).
    let w = g.inverse(&Twist::new(0.0, 1.0, 0.0));
    assert_eq!(signs(&w), [-1, 1, 1, -1]);
    assert!(
        w.iter().all(|x| (x.abs() - 1.0 / 0.095).abs() < 1e-12),
        "equal magnitudes"
    );
    assert_eq!(
        signs(&g.inverse(&Twist::new(0.0, -1.0, 0.0))),
        [1, -1, -1, 1]
    );
    // (c) forward diagonal, forward-left at 45°: FL and RR idle, FR and RL forward at 2v/r.
    let w = g.inverse(&Twist::new(1.0, 1.0, 0.0));
    assert_eq!(signs(&w), [0, 1, 1, 0]);
    assert!((w[FR] - 2.0 / 0.095).abs() < 1e-12);
    // Forward-right: FR and RL idle, FL and RR forward.
    assert_eq!(signs(&g.inverse(&Twist::new(1.0, -1.0, 0.0))), [1, 0, 0, 1]);
    // (d) reverse diagonals.
    assert_eq!(
        signs(&g.inverse(&Twist::new(-1.0, 1.0, 0.0))),
        [-1, 0, 0, -1]
    );
    assert_eq!(
        signs(&g.inverse(&Twist::new(-1.0, -1.0, 0.0))),
        [0, -1, -1, 0]
    );
    // (e) yaw, counter-clockwise: left wheels back, right wheels forward, |ω| = k·ωz/r.
    let w = g.inverse(&Twist::new(0.0, 0.0, 1.0));
    assert_eq!(signs(&w), [-1, 1, -1, 1]);
    assert!((w[RR] - (0.6 + 0.4) / 0.095).abs() < 1e-12);
    assert_eq!((w[FL], w[RL]), (w[RL], -w[FR]));
}

#[test]
fn ros2_controllers_equations_by_hand() {
    // ω_FL = (vx − vy − (lx+ly)ωz)/r etc., lx = 0.6, ly = 0.4, r = 0.095.
    let g = geo();
    let (vx, vy, wz) = (0.7, -0.3, 0.25);
    let k = 0.6 + 0.4;
    let w = g.inverse(&Twist::new(vx, vy, wz));
    let r = 0.095;
    assert!((w[FL] - (vx - vy - k * wz) / r).abs() < 1e-12);
    assert!((w[FR] - (vx + vy + k * wz) / r).abs() < 1e-12);
    assert!((w[RL] - (vx + vy - k * wz) / r).abs() < 1e-12);
    assert!((w[RR] - (vx - vy + k * wz) / r).abs() < 1e-12);
}

#[test]
fn saturation_below_the_limit_is_a_no_op() {
    let mut w = [1.0, -2.0, 3.0, -4.0];
    assert_eq!(saturate_wheels(&mut w, 15.0), 1.0);
    assert_eq!(w, [1.0, -2.0, 3.0, -4.0]);
    let mut w = [10.0, -20.0, 5.0, 0.0];
    let s = saturate_wheels(&mut w, 10.0);
    assert_eq!(s, 0.5);
    assert_eq!(w, [5.0, -10.0, 2.5, 0.0]);
}

#[test]
fn yaw_scales_with_half_the_wheelbase_plus_track() {
    // The thesis base has lx + ly = 0.6 + 0.4 = 1 m, where k and 1/k cannot be told apart;
    // a 1.0 m × 0.6 m base on 0.1 m wheels has k = 0.5 + 0.3 = 0.8 m.
    let g = MecanumGeometry {
        wheel_radius_m: 0.1,
        wheelbase_m: 1.0,
        track_m: 0.6,
    };
    assert!((g.k_m() - 0.8).abs() < 1e-15);
    // Pure yaw at 1 rad/s: every wheel at k·ωz/r = 8 rad/s, left back, right forward.
    let w = g.inverse(&Twist::new(0.0, 0.0, 1.0));
    for (k, expect) in [-8.0, 8.0, -8.0, 8.0].iter().enumerate() {
        assert!((w[k] - expect).abs() < 1e-12, "wheel {k}: {}", w[k]);
    }
    // And back: 8 rad/s on the right, −8 on the left is ωz = r·8/k = 1 rad/s.
    let t = g.forward(&[-8.0, 8.0, -8.0, 8.0]);
    assert!(close(&t, &Twist::new(0.0, 0.0, 1.0), 1e-12), "{t:?}");
    // A mixed twist round trip on this base.
    let t = Twist::new(0.4, -0.2, 0.7);
    assert!(close(&g.forward(&g.inverse(&t)), &t, 1e-12));
}
