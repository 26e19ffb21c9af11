//! Static load sharing on N supports (`sdu_model::load_sharing`) against independent truth:
//! the lever rule of four equal springs, a closed form for six units with one stiffer strut,
//! independent solves of the energy minimum for asymmetric layouts (nalgebra: the
//! (N+3)-square saddle-point system of its Lagrange conditions by SVD and LU, and the
//! minimum-norm solution by SVD, rather than the library's factored 3×3 normal equations),
//! a brute-force search over the contact sets where units lift off, and equilibrium and the
//! contact conditions for random layouts.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use sdu_model::load_sharing::{BodyLoad, LoadSharingError, Support, static_loads};

const G: f64 = 9.8;

fn support(x_m: f64, y_m: f64, k: f64) -> Support {
    Support {
        x_m,
        y_m,
        stiffness_n_per_m: k,
    }
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

/// The minimum of `½·Σ F_i²/K_i` subject to `AᵀF = w` over the supports `subset`, solved
/// as the saddle-point system of its Lagrange conditions,
///
/// ```text
/// ⎡ diag(1/K)  A ⎤ ⎡ F ⎤   ⎡ 0 ⎤
/// ⎣ Aᵀ         0 ⎦ ⎣ μ ⎦ = ⎣ w ⎦        (μ = −q, the body's compression)
/// ```
///
/// by nalgebra's SVD or its fully pivoted LU; returns (F, q). Solved for `F/k₀` with `k₀` the mean stiffness
/// (the blocks `k₀/K` and `A` then have entries of one size), or the pivots would mix
/// 1e-5 m/N with 1 m.
fn lagrange_solve(
    s: &[Support],
    subset: &[usize],
    w: [f64; 3],
    svd: bool,
) -> Option<(Vec<f64>, [f64; 3])> {
    let n = subset.len();
    let k0 = subset.iter().map(|&i| s[i].stiffness_n_per_m).sum::<f64>() / n as f64;
    let mut m = DMatrix::<f64>::zeros(n + 3, n + 3);
    let mut b = DVector::<f64>::zeros(n + 3);
    for (r, &i) in subset.iter().enumerate() {
        m[(r, r)] = k0 / s[i].stiffness_n_per_m;
        let a = [1.0, s[i].y_m, -s[i].x_m];
        for j in 0..3 {
            m[(r, n + j)] = a[j];
            m[(n + j, r)] = a[j];
        }
    }
    for j in 0..3 {
        b[n + j] = w[j] / k0;
    }
    let x = if svd {
        m.svd(true, true).solve(&b, 1e-14).ok()?
    } else {
        m.full_piv_lu().solve(&b)?
    };
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let f = x.as_slice()[..n].iter().map(|v| v * k0).collect();
    Some((f, [-x[n], -x[n + 1], -x[n + 2]]))
}

/// The same minimum as the minimum-norm solution of an underdetermined system, by SVD: with
/// `g_i = F_i/√K_i` the problem is "the shortest `g` with `C·g = w`", `C = Aᵀ·√K` (3 × n),
/// so `g = C⁺·w` and `F = √K·g`; the body's compression is `q = (C·Cᵀ)⁻¹·w = U·Σ⁻²·Uᵀ·w`
/// from `C = U·Σ·Vᵀ`. This never forms `AᵀKA` nor the saddle-point matrix, so it keeps the
/// digits on nearly collinear sets where both lose them. `None` when `C` has rank < 3.
fn min_norm_solve(s: &[Support], subset: &[usize], w: [f64; 3]) -> Option<(Vec<f64>, [f64; 3])> {
    let n = subset.len();
    let mut c = DMatrix::<f64>::zeros(3, n);
    for (r, &i) in subset.iter().enumerate() {
        let root = s[i].stiffness_n_per_m.sqrt();
        c[(0, r)] = root;
        c[(1, r)] = root * s[i].y_m;
        c[(2, r)] = -root * s[i].x_m;
    }
    let svd = c.svd(true, true);
    let sigma = &svd.singular_values;
    let largest = sigma.max();
    if sigma.iter().any(|&x| x <= 1e-10 * largest) {
        return None;
    }
    let u = svd.u.as_ref()?;
    let v_t = svd.v_t.as_ref()?;
    let w = DVector::from_column_slice(&w);
    // g = V·Σ⁻¹·Uᵀ·w, q = U·Σ⁻²·Uᵀ·w.
    let utw = u.transpose() * &w;
    let g = v_t.transpose() * DVector::from_iterator(3, (0..3).map(|k| utw[k] / sigma[k]));
    let q = u * DVector::from_iterator(3, (0..3).map(|k| utw[k] / (sigma[k] * sigma[k])));
    let f = subset
        .iter()
        .enumerate()
        .map(|(r, &i)| s[i].stiffness_n_per_m.sqrt() * g[r])
        .collect();
    Some((f, [q[0], q[1], q[2]]))
}

/// The unilateral problem by brute force: every contact set of at least three supports,
/// largest first, solved by [`min_norm_solve`] and kept when it meets the contact conditions
/// (every force ≥ 0, every other support with a gap). Returns the forces (0 for lifted ones).
fn brute_force(s: &[Support], w: [f64; 3]) -> Option<Vec<f64>> {
    let n = s.len();
    let tol = 1e-10 * w[0];
    let mut masks: Vec<u32> = (0..1u32 << n).filter(|m| m.count_ones() >= 3).collect();
    masks.sort_by_key(|m| std::cmp::Reverse(m.count_ones()));
    for mask in masks {
        let subset: Vec<usize> = (0..n).filter(|i| mask & (1 << i) != 0).collect();
        let Some((f, q)) = min_norm_solve(s, &subset, w) else {
            continue;
        };
        let loads_ok = f.iter().all(|&fi| fi >= -tol);
        let gaps_ok = (0..n).filter(|i| mask & (1 << i) == 0).all(|i| {
            let c = q[0] + s[i].y_m * q[1] - s[i].x_m * q[2];
            s[i].stiffness_n_per_m * c <= tol
        });
        if loads_ok && gaps_ok {
            let mut all = vec![0.0; n];
            for (r, &i) in subset.iter().enumerate() {
                all[i] = f[r];
            }
            return Some(all);
        }
    }
    None
}

fn weight(mass_kg: f64, x_m: f64, y_m: f64) -> BodyLoad {
    BodyLoad::of_weight(mass_kg, G, x_m, y_m)
}

fn vector(l: &BodyLoad) -> [f64; 3] {
    [l.force_n, l.moment_x_n_m, l.moment_y_n_m]
}

#[test]
fn four_equal_springs_share_by_the_lever_rule() {
    // Rectangle half-sizes A, B; N_i = W/4·(1 + x_c·x_i/A² + y_c·y_i/B²) (the twin's static
    // loads, `VehicleModel::new`): linear in the CG offset, exact for equal springs.
    for (a, b) in [(0.6, 0.4), (1.5, 0.35)] {
        let s: Vec<Support> = [(a, b), (a, -b), (-a, b), (-a, -b)]
            .iter()
            .map(|&(x, y)| support(x, y, 4.3e4))
            .collect();
        for (xc, yc) in [(0.0, 0.0), (0.1, 0.0), (-0.2, 0.05), (0.3, -0.12)] {
            let load = weight(1000.0, xc, yc);
            let got = static_loads(&s, &load).expect("stands");
            let w = load.force_n;
            for (f, p) in got.forces_n().iter().zip(&s) {
                let lever = w / 4.0 * (1.0 + xc * p.x_m / (a * a) + yc * p.y_m / (b * b));
                assert!(rel(*f, lever, w) < 1e-12, "({xc}, {yc}): {f} vs {lever}");
            }
            assert!(got.in_contact().iter().all(|c| *c));
        }
    }
}

/// Six units in a 3 × 2 grid, `x ∈ {a, 0, −a}`, `y ∈ {b, −b}`, in the order FL, FR, ML, MR,
/// RL, RR, all of stiffness `k` but FL of `2k`, the load centred. With `u = b·r_x`,
/// `v = a·r_y` the compression of unit `i` is `δ_i = c + (y_i/b)·u − (x_i/a)·v` and the
/// normal equations `(AᵀKA)·q = w` become, per `k`,
///
/// ```text
/// ⎡  7   1  −1 ⎤ ⎡ c ⎤   ⎡ W/k ⎤
/// ⎢  1   7  −1 ⎥ ⎢ u ⎥ = ⎢  0  ⎥      (Σ K = 7k, Σ K·y/b = k, Σ K·x/a = k,
/// ⎣ −1  −1   5 ⎦ ⎣ v ⎦   ⎣  0  ⎦       Σ K·(y/b)² = 7k, Σ K·(x/a)² = 5k, Σ K·xy/ab = k)
/// ```
///
/// whose determinant is 228 and whose inverse's first column is (34, −4, 6)/228. So
/// `k·(c, u, v) = W·(34, −4, 6)/228` and `F_i = K_i·δ_i`:
///
/// ```text
/// FL = 2·(34 − 4 − 6) = 48,  FR = 34 + 4 − 6 = 32,  ML = 34 − 4 = 30,
/// MR = 34 + 4 = 38,          RL = 34 − 4 + 6 = 36,  RR = 34 + 4 + 6 = 44     (× W/228)
/// ```
///
/// — independent of `a`, `b` and `k`; they sum to 228, and the moments vanish
/// (48 − 32 + 30 − 38 + 36 − 44 = 0 left-right, 48 + 32 − 36 − 44 = 0 front-rear). The stiff
/// unit carries 4/19 = 21.1 % instead of 1/6.
#[test]
fn six_units_with_one_strut_twice_as_stiff_carry_the_closed_form() {
    let shares = [48.0, 32.0, 30.0, 38.0, 36.0, 44.0].map(|n| n / 228.0);
    for (a, b, k) in [(0.6, 0.4, 4.3e4), (1.1, 0.45, 2.0e5), (0.8, 0.8, 1.0)] {
        let mut s: Vec<Support> = [(a, b), (a, -b), (0.0, b), (0.0, -b), (-a, b), (-a, -b)]
            .iter()
            .map(|&(x, y)| support(x, y, k))
            .collect();
        s[0].stiffness_n_per_m = 2.0 * k;
        let load = weight(1500.0, 0.0, 0.0);
        let got = static_loads(&s, &load).expect("stands");
        for (i, (f, share)) in got.forces_n().iter().zip(shares).enumerate() {
            let want = share * load.force_n;
            assert!(
                rel(*f, want, want) < 1e-12,
                "unit {i} ({a}, {b}, {k}): {f} vs {want}"
            );
        }
    }
}

#[test]
fn asymmetric_layouts_match_an_independent_lagrange_solve() {
    let layouts: [&[(f64, f64, f64)]; 4] = [
        // Three (determinate), five, six and eight supports, off-centre and of mixed stiffness.
        &[(0.7, 0.3, 5e4), (-0.4, 0.5, 9e4), (-0.2, -0.6, 2e4)],
        &[
            (0.9, 0.4, 4e4),
            (0.8, -0.35, 6e4),
            (0.1, 0.55, 3e4),
            (-0.7, 0.2, 8e4),
            (-0.6, -0.5, 4.5e4),
        ],
        &[
            (1.0, 0.4, 4e4),
            (1.05, -0.4, 4e4),
            (0.1, 0.45, 9e4),
            (-0.05, -0.4, 4e4),
            (-0.9, 0.3, 2.5e4),
            (-1.0, -0.45, 4e4),
        ],
        &[
            (1.4, 0.5, 4e4),
            (1.4, -0.5, 5e4),
            (0.5, 0.5, 4e4),
            (0.45, -0.55, 3e4),
            (-0.5, 0.5, 7e4),
            (-0.4, -0.5, 4e4),
            (-1.4, 0.45, 4e4),
            (-1.35, -0.5, 6e4),
        ],
    ];
    for (n, l) in layouts.iter().enumerate() {
        let s: Vec<Support> = l.iter().map(|&(x, y, k)| support(x, y, k)).collect();
        for (xc, yc) in [(0.0, 0.0), (0.05, -0.08), (-0.1, 0.1)] {
            let load = weight(1200.0, xc, yc);
            let got = static_loads(&s, &load).expect("stands");
            assert!(
                got.in_contact().iter().all(|c| *c),
                "layout {n}: all in contact"
            );
            let all: Vec<usize> = (0..s.len()).collect();
            for svd in [true, false] {
                let (f, q) = lagrange_solve(&s, &all, vector(&load), svd).expect("solves");
                for (i, (a, b)) in got.forces_n().iter().zip(&f).enumerate() {
                    assert!(
                        rel(*a, *b, b.abs()) < 1e-9,
                        "layout {n}, unit {i}: {a} vs {b}"
                    );
                }
                for (a, b) in got.body_compression().iter().zip(q) {
                    assert!(
                        rel(*a, b, b.abs().max(1e-12)) < 1e-9,
                        "layout {n}: q {a} vs {b}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_unit_that_would_pull_lifts_and_the_rest_carry_the_load() {
    // Six units, the load far forward and left: on equal springs RR would carry
    // W/6·(1 − 0.75/(4/6) − 0.2·0.45/0.2025) = −0.57·W/6, a pull.
    let s: Vec<Support> = [
        (1.0, 0.45),
        (1.0, -0.45),
        (0.0, 0.45),
        (0.0, -0.45),
        (-1.0, 0.45),
        (-1.0, -0.45),
    ]
    .iter()
    .map(|&(x, y)| support(x, y, 4e4))
    .collect();
    let load = weight(1500.0, 0.75, 0.2);
    let got = static_loads(&s, &load).expect("stands");
    let lifted: Vec<bool> = got.in_contact().iter().map(|c| !c).collect();
    assert!(lifted[5], "RR lifts: {:?}", got.in_contact());
    let want = brute_force(&s, vector(&load)).expect("a contact set");
    for (i, (a, b)) in got.forces_n().iter().zip(&want).enumerate() {
        assert!(rel(*a, *b, load.force_n) < 1e-9, "unit {i}: {a} vs {b}");
    }
    for (i, c) in got.compressions_m().iter().enumerate() {
        if lifted[i] {
            assert!(*c <= 0.0, "unit {i}: a gap, not {c}");
            assert_eq!(got.forces_n()[i], 0.0);
        }
    }
    // And without the lift-off the rear loads would be negative (the unconstrained solve).
    let all: Vec<usize> = (0..6).collect();
    let (f, _) = lagrange_solve(&s, &all, vector(&load), true).expect("solves");
    assert!(f[5] < 0.0, "{f:?}");
}

#[test]
fn a_load_outside_or_on_the_edge_of_the_supports_tips_the_body() {
    let s = [
        support(0.6, 0.4, 1e5),
        support(0.6, -0.4, 1e5),
        support(-0.6, 0.4, 1e5),
        support(-0.6, -0.4, 1e5),
    ];
    let e = static_loads(&s, &weight(1000.0, 0.7, 0.0)).expect_err("outside");
    assert!(
        matches!(e, LoadSharingError::CentreOutside { depth_m, .. } if (depth_m + 0.1).abs() < 1e-12),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("m outside the supports' polygon"),
        "{e}"
    );
    assert!(matches!(
        static_loads(&s, &weight(1000.0, 0.6, 0.0)),
        Err(LoadSharingError::CentreOutside { .. })
    ));
    let line = [
        support(1.0, 0.0, 1e5),
        support(0.0, 0.0, 1e5),
        support(-1.0, 0.0, 1e5),
    ];
    assert!(matches!(
        static_loads(&line, &weight(1000.0, 0.0, 0.0)),
        Err(LoadSharingError::CentreOutside { depth_m, .. }) if depth_m == f64::NEG_INFINITY
    ));
}

#[test]
fn bad_input_is_refused_naming_what() {
    let s = [
        support(0.6, 0.4, 1e5),
        support(0.6, -0.4, 1e5),
        support(-0.6, 0.0, 1e5),
    ];
    let load = weight(1000.0, 0.0, 0.0);
    assert_eq!(
        static_loads(&s[..2], &load),
        Err(LoadSharingError::TooFewSupports { count: 2 })
    );
    assert_eq!(
        static_loads(&[s[0]; 9], &load),
        Err(LoadSharingError::TooManySupports { count: 9 })
    );
    let mut soft = s;
    soft[1].stiffness_n_per_m = 0.0;
    assert_eq!(
        static_loads(&soft, &load),
        Err(LoadSharingError::BadSupport {
            index: 1,
            what: "stiffness_n_per_m",
            value: 0.0
        })
    );
    let mut nan = s;
    nan[2].x_m = f64::NAN;
    assert!(matches!(
        static_loads(&nan, &load),
        Err(LoadSharingError::BadSupport {
            index: 2,
            what: "x_m",
            ..
        })
    ));
    assert!(matches!(
        static_loads(&s, &weight(-1.0, 0.0, 0.0)),
        Err(LoadSharingError::BadLoad {
            what: "force_n",
            ..
        })
    ));
}

/// A nearly collinear triangle (the third point 0.2 mm off the line of the other two, 2.1 m
/// apart; found by the property test below) against its exact answer, the barycentric
/// coordinates of the load's centre solved in rational arithmetic (Python's `fractions`, from
/// the printed `f64`s): the library keeps 1e-11 of the load (the problem's condition, span
/// over width, is 1e4) where a saddle-point solve lost 2e-9.
#[test]
fn a_nearly_collinear_triangle_keeps_its_digits() {
    let s = [
        support(-0.992347159915424, -0.29881428642550134, 1000.0),
        support(0.9503190694939442, 0.5407900818894669, 27065.762189802834),
        support(
            -0.4450856755913494,
            -0.06249153792614735,
            5220.3816979097455,
        ),
    ];
    let load = BodyLoad {
        force_n: 980.0000000000001,
        moment_x_n_m: -237.50362349498906,
        moment_y_n_m: 844.4445174376052,
    };
    let exact = [877.1410305823539, 51.42948470880979, 51.429484708836476];
    let got = static_loads(&s, &load).expect("stands");
    for (a, b) in got.forces_n().iter().zip(exact) {
        assert!(rel(*a, b, load.force_n) < 1e-11, "{a} vs {b}");
    }
}

/// 3 to 8 supports in a 3 m × 1.5 m area, each of stiffness 1e3 to 1e6 N/m, and the load's
/// centre a convex combination of them with every weight ≥ 0.05 of the sum (so strictly
/// inside their polygon).
fn layout_and_load() -> impl Strategy<Value = (Vec<Support>, BodyLoad)> {
    (3usize..=8)
        .prop_flat_map(|n| {
            (
                prop::collection::vec((-1.5f64..1.5, -0.75f64..0.75, 3.0f64..6.0), n),
                prop::collection::vec(0.05f64..1.0, n),
                100.0f64..3000.0,
            )
        })
        .prop_map(|(pts, lambdas, mass)| {
            let s: Vec<Support> = pts
                .iter()
                .map(|&(x, y, lg)| support(x, y, 10f64.powf(lg)))
                .collect();
            let total: f64 = lambdas.iter().sum();
            let xc = s.iter().zip(&lambdas).map(|(p, l)| p.x_m * l).sum::<f64>() / total;
            let yc = s.iter().zip(&lambdas).map(|(p, l)| p.y_m * l).sum::<f64>() / total;
            (s, weight(mass, xc, yc))
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 2000,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_layouts_are_in_equilibrium_and_meet_the_contact_conditions((s, load) in layout_and_load()) {
        let got = match static_loads(&s, &load) {
            Ok(got) => got,
            // Nearly collinear draws leave the centre within rounding of the edge.
            Err(LoadSharingError::CentreOutside { depth_m, .. }) if depth_m < 1e-6 => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        let w = load.force_n;
        let f = got.forces_n();
        let fz: f64 = f.iter().sum();
        let mx: f64 = f.iter().zip(&s).map(|(fi, p)| fi * p.y_m).sum();
        let my: f64 = f.iter().zip(&s).map(|(fi, p)| -fi * p.x_m).sum();
        prop_assert!(rel(fz, w, w) < 1e-9, "ΣF {} vs W {}", fz, w);
        prop_assert!(rel(mx, load.moment_x_n_m, w) < 1e-9, "M_x {} vs {}", mx, load.moment_x_n_m);
        prop_assert!(rel(my, load.moment_y_n_m, w) < 1e-9, "M_y {} vs {}", my, load.moment_y_n_m);
        for (i, (&fi, (&contact, &c))) in f
            .iter()
            .zip(got.in_contact().iter().zip(got.compressions_m()))
            .enumerate()
        {
            if contact {
                prop_assert!(fi >= -1e-9 * w, "unit {} pulls: {}", i, fi);
            } else {
                prop_assert!(fi == 0.0 && c <= 1e-12, "unit {} lifted", i);
            }
        }
        let want = brute_force(&s, vector(&load)).expect("a contact set");
        for (i, (a, b)) in f.iter().zip(&want).enumerate() {
            prop_assert!(rel(*a, *b, w) < 1e-9, "unit {}: {} vs {}", i, a, b);
        }
    }
}
