//! Mecanum kinematics for any layout (`MecanumLayout`, issue 24) against the four-wheel
//! equations the controller drives with today (`MecanumGeometry`, the ros2_controllers
//! equations), round trips for 3 to 8 wheels, the rank check (and that it agrees with the
//! vehicle layout's in `sdu-model`), and the wheel-speed limit that scales the whole twist.

use proptest::prelude::*;
use sdu_control::drive::{
    KinematicsError, MAX_WHEELS, MIN_MECANUM_CONDITIONING, MecanumGeometry, MecanumLayout,
    RollerHandedness, Twist, WheelMount, saturate_wheels,
};
use sdu_model::layout as model;

use RollerHandedness::{ForwardLeft as L, ForwardRight as R};

fn geometries() -> [MecanumGeometry; 3] {
    [
        MecanumGeometry::THESIS,
        MecanumGeometry {
            wheel_radius_m: 0.1,
            wheelbase_m: 1.0,
            track_m: 0.6,
        },
        MecanumGeometry {
            wheel_radius_m: 0.0635,
            wheelbase_m: 0.47,
            track_m: 2.2,
        },
    ]
}

/// A grid of twists: each component over −2 … 2 in 9 steps (729 twists).
fn twist_grid() -> Vec<Twist> {
    let steps: Vec<f64> = (0..9).map(|i| -2.0 + 0.5 * i as f64).collect();
    let mut out = Vec::new();
    for &vx in &steps {
        for &vy in &steps {
            for &wz in &steps {
                out.push(Twist::new(vx, vy, wz));
            }
        }
    }
    out
}

fn close(a: &Twist, b: &Twist, tol: f64) -> bool {
    (a.vx_m_s - b.vx_m_s).abs() <= tol
        && (a.vy_m_s - b.vy_m_s).abs() <= tol
        && (a.wz_rad_s - b.wz_rad_s).abs() <= tol
}

#[test]
fn the_thesis_layout_gives_what_the_four_wheel_equations_give() {
    let g = MecanumGeometry::THESIS;
    assert_eq!(
        0.5 * g.wheelbase_m + 0.5 * g.track_m,
        g.k_m(),
        "the bit-for-bit case below is met"
    );
    for g in geometries() {
        let l = MecanumLayout::thesis(&g).expect("valid");
        for t in twist_grid() {
            let want = g.inverse(&t);
            let got = l.inverse(&t);
            assert_eq!(got.len(), 4);
            for (k, (a, b)) in got.as_slice().iter().zip(want).enumerate() {
                assert!((a - b).abs() <= 1e-12, "{g:?} {t:?} wheel {k}: {a} vs {b}");
            }
            // Where `lx + ly` rounds as `(wheelbase + track)/2` does (the thesis's 0.6 + 0.4
            // and 1.2 + 0.8 are both exact), the same operations give the same bits: wiring
            // the layout in for the thesis vehicle leaves its wheel targets as they are.
            let (lx, ly) = (0.5 * g.wheelbase_m, 0.5 * g.track_m);
            if lx + ly == g.k_m() {
                let bits = |w: &[f64]| w.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(got.as_slice()), bits(&want), "{g:?} {t:?}");
            }
            // Odometry of the same wheel speeds, and of speeds no twist gives (a warp).
            for w in [
                want,
                [want[0] + 0.3, want[1] - 0.3, want[2] - 0.3, want[3] + 0.3],
            ] {
                let a = l.forward(&w).expect("four");
                let b = g.forward(&w);
                assert!(close(&a, &b, 1e-12), "{g:?} {w:?}: {a:?} vs {b:?}");
            }
        }
    }
}

#[test]
fn the_thesis_layouts_twist_limit_is_the_wheel_saturation() {
    let g = MecanumGeometry::THESIS;
    let l = MecanumLayout::thesis(&g).expect("valid");
    let max_rad_s = 12.0;
    for t in twist_grid().iter().map(|t| t.scaled(3.0)) {
        let (limited, factor) = l.limit_twist(&t, max_rad_s);
        let mut w = g.inverse(&t);
        let s = saturate_wheels(&mut w, max_rad_s);
        assert!((factor - s).abs() <= 1e-12, "{t:?}: {factor} vs {s}");
        for (a, b) in l.inverse(&limited).as_slice().iter().zip(w) {
            assert!((a - b).abs() <= 1e-11, "{t:?}: {a} vs {b}");
        }
    }
}

#[test]
fn layouts_that_cannot_produce_every_twist_are_refused() {
    // All rollers one way, for every count: the motion across the rollers turns no wheel.
    for n in 3..=MAX_WHEELS {
        let wheels: Vec<WheelMount> = (0..n)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / n as f64;
                WheelMount {
                    x_m: 0.7 * a.cos(),
                    y_m: 0.4 * a.sin(),
                    handedness: L,
                }
            })
            .collect();
        let e = MecanumLayout::new(0.095, &wheels).expect_err("rank 2");
        assert!(
            matches!(e, KinematicsError::RankDeficient { conditioning } if conditioning < MIN_MECANUM_CONDITIONING),
            "{n}: {e:?}"
        );
    }
    // The square with the rollers swapped (an "O" from above): every contact roller's line
    // passes through the centre, so yawing about it turns no wheel.
    let s = 0.4;
    let o = [
        WheelMount {
            x_m: s,
            y_m: s,
            handedness: L,
        },
        WheelMount {
            x_m: s,
            y_m: -s,
            handedness: R,
        },
        WheelMount {
            x_m: -s,
            y_m: s,
            handedness: R,
        },
        WheelMount {
            x_m: -s,
            y_m: -s,
            handedness: L,
        },
    ];
    let e = MecanumLayout::new(0.095, &o).expect_err("rank 2");
    assert!(
        e.to_string()
            .starts_with("the wheels cannot produce all three body velocities"),
        "{e}"
    );
    // Check the claim: that yaw needs no wheel to turn.
    let yaw = Twist::new(0.0, 0.0, 1.0);
    for w in o {
        let rim = yaw.vx_m_s
            + w.handedness.axis_sign() * yaw.vy_m_s
            + (w.handedness.axis_sign() * w.x_m - w.y_m) * yaw.wz_rad_s;
        assert!(rim.abs() < 1e-15);
    }
}

#[test]
fn the_issues_example_layouts_round_trip_to_rounding() {
    let six = [
        (1.0, 0.4, R),
        (1.0, -0.4, L),
        (0.0, 0.4, L),
        (0.0, -0.4, R),
        (-1.0, 0.4, L),
        (-1.0, -0.4, R),
    ];
    let eight = [
        (1.5, 0.45, R),
        (1.5, -0.45, L),
        (0.5, 0.45, L),
        (0.5, -0.45, R),
        (-0.5, 0.45, R),
        (-0.5, -0.45, L),
        (-1.5, 0.45, L),
        (-1.5, -0.45, R),
    ];
    let three = [(0.4, 0.0, R), (-0.2, 0.35, L), (-0.2, -0.35, R)];
    for layout in [&six[..], &eight[..], &three[..]] {
        let wheels: Vec<WheelMount> = layout
            .iter()
            .map(|&(x_m, y_m, handedness)| WheelMount {
                x_m,
                y_m,
                handedness,
            })
            .collect();
        let l = MecanumLayout::new(0.095, &wheels).expect("valid");
        assert!(l.conditioning() > 0.1, "{}", l.conditioning());
        for t in twist_grid() {
            let back = l.forward(l.inverse(&t).as_slice()).expect("same count");
            assert!(
                close(&back, &t, 1e-14),
                "{} wheels: {back:?} vs {t:?}",
                l.len()
            );
        }
    }
}

#[test]
fn the_bounds_are_the_vehicle_layouts() {
    assert_eq!(MAX_WHEELS, model::MAX_UNITS);
    assert_eq!(MIN_MECANUM_CONDITIONING, model::MIN_MECANUM_CONDITIONING);
}

/// 3 to 8 wheels in a 3 m × 1.5 m area, either handedness.
fn wheels() -> impl Strategy<Value = Vec<WheelMount>> {
    prop::collection::vec(
        (-1.5f64..1.5, -0.75f64..0.75, any::<bool>()),
        3..=MAX_WHEELS,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(x_m, y_m, left)| WheelMount {
                x_m,
                y_m,
                handedness: if left { L } else { R },
            })
            .collect()
    })
}

fn twist() -> impl Strategy<Value = Twist> {
    (-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0).prop_map(|(vx, vy, wz)| Twist::new(vx, vy, wz))
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 2000,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// forward(inverse(t)) = t for any twist on any layout the rank check accepts, to
    /// rounding amplified by the normal equations' condition number — at most 27 over the
    /// layout's conditioning `c` (the normalised `JᵀJ` has determinant `c` and eigenvalues
    /// ≤ 3, so its smallest is ≥ c/9), hence the tolerance `1e-13/c`.
    #[test]
    fn forward_of_inverse_is_the_identity(w in wheels(), t in twist()) {
        let Ok(l) = MecanumLayout::new(0.095, &w) else {
            return Ok(());
        };
        let back = l.forward(l.inverse(&t).as_slice()).expect("same count");
        let tol = 1e-13 / l.conditioning();
        prop_assert!(close(&back, &t, tol), "{:?} vs {:?} (conditioning {})", back, t, l.conditioning());
    }

    /// inverse ∘ forward is a projection: speeds a twist gives come back, and any speeds
    /// projected once stay put.
    #[test]
    fn inverse_of_forward_projects(w in wheels(), speeds in prop::collection::vec(-20.0f64..20.0, MAX_WHEELS)) {
        let Ok(l) = MecanumLayout::new(0.095, &w) else {
            return Ok(());
        };
        let n = l.len();
        let p1 = l.inverse(&l.forward(&speeds[..n]).expect("n"));
        let p2 = l.inverse(&l.forward(p1.as_slice()).expect("n"));
        let tol = 1e-12 / l.conditioning();
        for (a, b) in p1.as_slice().iter().zip(p2.as_slice()) {
            prop_assert!((a - b).abs() <= tol, "{} vs {}", a, b);
        }
    }

    /// The controller's rank check and the vehicle layout's agree, on the same measure.
    #[test]
    fn the_rank_check_is_the_vehicle_layouts(w in wheels()) {
        let units: Vec<model::UnitMount> = w
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let name = model::UnitName::new(&format!("u{i}")).expect("valid");
                let h = match m.handedness {
                    L => model::RollerHandedness::ForwardLeft,
                    R => model::RollerHandedness::ForwardRight,
                };
                model::UnitMount::new(name, m.x_m, m.y_m, h)
            })
            .collect();
        let layout = model::VehicleLayout::from_units(&units).expect("3 to 8");
        let c = layout.mecanum_conditioning();
        match MecanumLayout::new(0.095, &w) {
            Ok(l) => {
                prop_assert!((l.conditioning() - c).abs() <= 1e-15, "{} vs {}", l.conditioning(), c);
                prop_assert!(c >= model::MIN_MECANUM_CONDITIONING);
            }
            Err(KinematicsError::RankDeficient { conditioning }) => {
                prop_assert!((conditioning - c).abs() <= 1e-15);
                prop_assert!(c < model::MIN_MECANUM_CONDITIONING);
            }
            Err(e) => prop_assert!(false, "{}", e),
        }
    }

    /// The twist limit: beyond it the fastest wheel meets the limit exactly and the twist keeps
    /// its direction (scaled by one factor in (0, 1)); within it nothing changes.
    #[test]
    fn the_twist_limit_scales_the_whole_twist(w in wheels(), t in twist(), max in 0.5f64..30.0) {
        let Ok(l) = MecanumLayout::new(0.095, &w) else {
            return Ok(());
        };
        let peak = l.inverse(&t).peak_rad_s();
        let (limited, s) = l.limit_twist(&t, max);
        if peak > max {
            prop_assert!(s > 0.0 && s < 1.0);
            prop_assert!((l.inverse(&limited).peak_rad_s() - max).abs() <= 1e-12 * max);
            // Direction kept: the limited twist is s·t component by component.
            prop_assert!(close(&limited, &t.scaled(s), 0.0));
            // ... and the wheels are scaled by the same factor.
            for (a, b) in l.inverse(&limited).as_slice().iter().zip(l.inverse(&t).as_slice()) {
                prop_assert!((a - s * b).abs() <= 1e-12 * max);
            }
        } else {
            prop_assert_eq!(s, 1.0);
            prop_assert_eq!(limited, t);
        }
    }
}
