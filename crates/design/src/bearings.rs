//! Reactions of the two wheel-shaft bearings (thesis §7.2.2, Tables 7.1–7.2, App. P).
//!
//! Coordinates of App. P: x the driving direction, y vertical, z along the axle. Bearing A
//! (radial, FY 20 TF) at the origin, bearing B (thrust, FY 25 TF) at `z = L`, the wheel's
//! contact point C at `z = d`, a wheel radius `rad` below the axle. Contact force
//! `F_C = (−F_drive, −F_g, F_slip)`. Moments about A give the load on B, the force sum the
//! load on A (the force the shaft puts on each bearing):
//!
//! - `B_x = −d·F_drive/L`, `B_y = (rad·F_slip − d·F_g)/L`, `B_z = F_slip` (P.3–P.5),
//! - `A_x = −F_drive − B_x`, `A_y = −F_g − B_y`, `A_z = 0` (P.6–P.8).
//!
//! **Geometry.** The thesis does not print `d` and `L`. Table 7.2 fixes them: `B_x/F_drive =
//! −d/L` gives `d/L = 863.08/1093.5 = 0.78928`, and `B_y` then gives
//! `rad·F_slip/L = 0.78928·2450 − 1562.74 = 371.00 N`, so with `rad = 0.095 m` (the wheel
//! radius) `L = 0.095·1093.5/371.00 = 0.2800 m` and `d = 0.78928·L = 0.2210 m`. With
//! `d = 0.221 m`, `L = 0.280 m` every entry of Table 7.2 is reproduced to its printed
//! 0.01 N (a unit test checks it). (Printed-value rounding leaves ±10 µm in L.)
//!
//! ## `thesis` method
//! The forces of Table 7.1 (the Table 5.5 values as printed: 1093.5 N drive and thrust,
//! 2450 N weight), the thrust with the sign App. P uses.
//!
//! ## `physical` method
//! Every wheel of every physical drive state, with both signs of the drive force and of
//! the thrust (forward/reverse, left/right wheels: the thrust moment `rad·F_slip` adds to
//! the weight moment for one of them — App. P took the favourable sign); per bearing the
//! case with the largest SKF static equivalent load `P0 = 0.6·F_r + 0.5·F_a`.
//! Ratings: SKF YAR 204-2F (FY 20 TF) and YAR 205-2F (FY 25 TF) inserts, configuration
//! keys `bearings.radial.*` / `bearings.thrust.*`.

use crate::drive::{self, MotionState, WHEELS};
use crate::inputs::{BearingRating, DesignInputs};
use crate::report::Report;
use crate::{DesignError, Method, r2};

/// Loads on the two bearings \[N\] (the force the shaft applies), App. P axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BearingLoads {
    /// Bearing A (x, y, z).
    pub a: [f64; 3],
    /// Bearing B (x, y, z).
    pub b: [f64; 3],
}

impl BearingLoads {
    /// Radial load of A.
    pub fn a_radial(&self) -> f64 {
        self.a[0].hypot(self.a[1])
    }
    /// Radial load of B.
    pub fn b_radial(&self) -> f64 {
        self.b[0].hypot(self.b[1])
    }
}

/// Eq. P.3–P.8 for contact-point forces `f_drive`, `f_g`, `f_slip` \[N\], wheel radius
/// `rad`, wheel plane at `d` from A, bearings `l` apart \[m\].
pub fn loads(f_drive: f64, f_g: f64, f_slip: f64, rad: f64, d: f64, l: f64) -> BearingLoads {
    let bx = d * (-f_drive) / l;
    let by = (rad * f_slip - d * f_g) / l;
    let bz = f_slip;
    BearingLoads {
        a: [-f_drive - bx, -f_g - by, 0.0],
        b: [bx, by, bz],
    }
}

/// SKF static equivalent load `P0 = 0.6·F_r + 0.5·F_a`, not less than `F_r` \[N\].
pub fn static_equivalent(fr: f64, fa: f64) -> f64 {
    (0.6 * fr + 0.5 * fa).max(fr)
}

/// SKF equivalent dynamic load of a deep-groove (Y-) bearing, normal clearance \[N\].
pub fn dynamic_equivalent(fr: f64, fa: f64, r: &BearingRating) -> f64 {
    // SKF table: f0·Fa/C0 → (e, Y), X = 0.56 when Fa/Fr > e.
    const T: [(f64, f64, f64); 9] = [
        (0.172, 0.19, 2.30),
        (0.345, 0.22, 1.99),
        (0.689, 0.26, 1.71),
        (1.03, 0.28, 1.55),
        (1.38, 0.30, 1.45),
        (2.07, 0.34, 1.31),
        (3.45, 0.38, 1.15),
        (5.17, 0.42, 1.04),
        (6.89, 0.44, 1.00),
    ];
    if fa <= 0.0 {
        return fr;
    }
    let q = (r.calc_factor_f0 * fa / r.static_rating_n).clamp(T[0].0, T[8].0);
    let mut e = T[8].1;
    let mut y = T[8].2;
    for w in T.windows(2) {
        if q >= w[0].0 && q <= w[1].0 {
            let s = (q - w[0].0) / (w[1].0 - w[0].0);
            e = w[0].1 + s * (w[1].1 - w[0].1);
            y = w[0].2 + s * (w[1].2 - w[0].2);
            break;
        }
    }
    if fr > 0.0 && fa / fr <= e {
        fr
    } else {
        0.56 * fr + y * fa
    }
}

/// L10 life in hours at `rpm` under equivalent load `p` \[N\].
pub fn l10_hours(r: &BearingRating, p: f64, rpm: f64) -> f64 {
    if p <= 0.0 || rpm <= 0.0 {
        return f64::INFINITY;
    }
    (r.dynamic_rating_n / p).powi(3) * 1e6 / (60.0 * rpm)
}

/// The governing load case of one bearing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Governing {
    /// Radial load \[N\].
    pub radial_n: f64,
    /// Axial load \[N\].
    pub axial_n: f64,
    /// Static equivalent load \[N\].
    pub p0_n: f64,
    /// Where it happens (`diagonal_accelerating.fr`).
    pub case: &'static str,
    /// Which wheel.
    pub wheel: &'static str,
}

/// Everything the report and the checks use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BearingResult {
    /// The loads of B's governing case (thesis: Table 7.2, one case for both).
    pub loads: BearingLoads,
    /// The loads of A's governing case (thesis: Table 7.2).
    pub loads_a: BearingLoads,
    /// Governing case of A (largest P0).
    pub a: Governing,
    /// Governing case of B (largest P0).
    pub b: Governing,
    /// B's case with the largest axial load (the axial limits' case; it need not be the
    /// one with the largest P0).
    pub b_axial: Governing,
    /// Continuous (straight, constant speed) loads, for the L10 life.
    pub continuous: BearingLoads,
    /// Wheel speed at constant speed \[rpm\].
    pub continuous_rpm: f64,
}

fn governing_of(
    l: &BearingLoads,
    case: &'static str,
    wheel: &'static str,
) -> (Governing, Governing) {
    let ar = l.a_radial();
    let br = l.b_radial();
    let bz = l.b[2].abs();
    (
        Governing {
            radial_n: ar,
            axial_n: 0.0,
            p0_n: static_equivalent(ar, 0.0),
            case,
            wheel,
        },
        Governing {
            radial_n: br,
            axial_n: bz,
            p0_n: static_equivalent(br, bz),
            case,
            wheel,
        },
    )
}

/// The key of a drive case: its state, with the direction where the state has two
/// (`straight_accelerating.lateral`).
pub fn case_key(st: &drive::StateResult) -> &'static str {
    use MotionState::*;
    match (st.state, st.direction) {
        (StraightConstant, "forward") => "straight_constant.forward",
        (StraightConstant, _) => "straight_constant.lateral",
        (StraightAccelerating, "forward") => "straight_accelerating.forward",
        (StraightAccelerating, _) => "straight_accelerating.lateral",
        (s, _) => s.key(),
    }
}

/// Compute the bearing loads.
pub fn bearings(inp: &DesignInputs, method: Method) -> Result<BearingResult, DesignError> {
    let g = &inp.bearings;
    inp.validate()?;
    let rad = inp.unit.wheel.radius_m;
    let (d, l) = (g.wheel_plane_from_a_m, g.spacing_m);
    let dr = drive::drive(inp, method)?;
    let sc = dr.state(MotionState::StraightConstant);
    let scw = sc.wheels[sc.reported_wheel];
    match method {
        Method::Thesis => {
            let s = dr.state(MotionState::DiagonalAccelerating);
            let (fd, fg, fs) = (
                r2(s.radial_horizontal_n),
                r2(s.radial_vertical_n),
                r2(s.thrust_n),
            );
            let ld = loads(fd, fg, fs, rad, d, l);
            let (a, b) = governing_of(&ld, "diagonal_accelerating", "fr");
            Ok(BearingResult {
                loads: ld,
                loads_a: ld,
                a,
                b,
                b_axial: b,
                continuous: loads(
                    sc.radial_horizontal_n,
                    sc.radial_vertical_n,
                    sc.thrust_n,
                    rad,
                    d,
                    l,
                ),
                continuous_rpm: sc.wheel_rpm,
            })
        }
        Method::Physical => {
            let mut best_a: Option<(Governing, BearingLoads)> = None;
            let mut best_b: Option<(Governing, BearingLoads)> = None;
            let mut best_axial: Option<Governing> = None;
            for st in &dr.cases {
                for (i, w) in st.wheels.iter().enumerate() {
                    for sd in [1.0, -1.0] {
                        for ss in [1.0, -1.0] {
                            let ld =
                                loads(sd * w.drive_force_n, w.normal_n, ss * w.thrust_n, rad, d, l);
                            let (a, b) = governing_of(&ld, case_key(st), WHEELS[i]);
                            if best_a.is_none_or(|x| a.p0_n > x.0.p0_n) {
                                best_a = Some((a, ld));
                            }
                            if best_b.is_none_or(|x| b.p0_n > x.0.p0_n) {
                                best_b = Some((b, ld));
                            }
                            if best_axial.is_none_or(|x| b.axial_n > x.axial_n) {
                                best_axial = Some(b);
                            }
                        }
                    }
                }
            }
            let (Some((a, la)), Some((b, ld)), Some(b_axial)) = (best_a, best_b, best_axial) else {
                return Err(DesignError::Invalid {
                    key: "design.bearings".into(),
                    value: f64::NAN,
                    allowed: "at least one load case",
                });
            };
            // Continuous: the adverse thrust sign as well.
            let cont = loads(scw.drive_force_n, scw.normal_n, -scw.thrust_n, rad, d, l);
            Ok(BearingResult {
                loads: ld,
                loads_a: la,
                a,
                b,
                b_axial,
                continuous: cont,
                continuous_rpm: sc.wheel_rpm,
            })
        }
    }
}

/// The `bearings` report.
pub fn report(inp: &DesignInputs, method: Method) -> Result<Report, DesignError> {
    let res = bearings(inp, method)?;
    let g = &inp.bearings;
    let mut r = Report::new(
        "bearings",
        method,
        "Wheel-shaft bearing reactions (thesis §7.2.2, Table 7.2, App. P)",
    );
    let t = "Table 7.2";
    r.push(
        "geometry.contact_offset",
        "contact point below the axle (wheel radius) rad",
        inp.unit.wheel.radius_m,
        "m",
        3,
        "App. P",
    )
    .thesis(0.095);
    r.push(
        "geometry.wheel_plane_from_a",
        "wheel plane from bearing A, d",
        g.wheel_plane_from_a_m,
        "m",
        3,
        "App. P",
    )
    .note("derived from Table 7.2: d/L = 863.08/1093.5");
    r.push(
        "geometry.spacing",
        "bearing spacing A–B, L",
        g.spacing_m,
        "m",
        3,
        "App. P",
    )
    .note("derived from Table 7.2: L = rad·F_slip/(d/L·F_g − 1562.74)");
    if method == Method::Thesis {
        let s = drive::drive(inp, method)?;
        let s = s.state(MotionState::DiagonalAccelerating);
        r.push(
            "input.thrust",
            "thrust reaction force F_slip",
            r2(s.thrust_n),
            "N",
            2,
            "Table 7.1",
        )
        .thesis(1093.5);
        r.push(
            "input.gravity",
            "gravitational reaction force F_g",
            r2(s.radial_vertical_n),
            "N",
            2,
            "Table 7.1",
        )
        .thesis(2450.0);
        r.push(
            "input.drive",
            "forward reaction force F_drive",
            r2(s.radial_horizontal_n),
            "N",
            2,
            "Table 7.1",
        )
        .thesis(1093.5);
    } else {
        r.push(
            "governing.a.case",
            "bearing A governing case",
            format!("{} ({})", res.a.case, res.a.wheel),
            "",
            0,
            t,
        );
        r.push(
            "governing.b.case",
            "bearing B governing case",
            format!("{} ({})", res.b.case, res.b.wheel),
            "",
            0,
            t,
        );
        r.push(
            "governing.b_axial.case",
            "bearing B largest axial load: case",
            format!("{} ({})", res.b_axial.case, res.b_axial.wheel),
            "",
            0,
            t,
        );
        r.push(
            "b.axial_max",
            "bearing B largest axial load",
            res.b_axial.axial_n,
            "N",
            2,
            t,
        );
    }
    // Each bearing's forces in its own governing case (the case rows above name it).
    let (la, lb) = (&res.loads_a, &res.loads);
    let printed_a = [-230.42, -887.26, 0.0, 916.69, 0.0];
    let printed_b = [-863.08, -1562.74, 1093.50, 1785.24, 1093.50];
    let vals_a = [la.a[0], la.a[1], la.a[2], la.a_radial(), 0.0];
    let vals_b = [lb.b[0], lb.b[1], lb.b[2], lb.b_radial(), lb.b[2].abs()];
    let names = [
        ("force_x", "force in the x direction"),
        ("force_y", "force in the y direction"),
        ("force_z", "force in the z direction"),
        ("radial", "radial force"),
        ("thrust", "thrust force"),
    ];
    for (bearing, label, vals, printed) in [
        ("a", "bearing A (radial, FY 20 TF)", vals_a, printed_a),
        ("b", "bearing B (thrust, FY 25 TF)", vals_b, printed_b),
    ] {
        for (j, (k, n)) in names.iter().enumerate() {
            let row = r.push(
                format!("{bearing}.{k}"),
                format!("{label}: {n}"),
                vals[j],
                "N",
                2,
                t,
            );
            if method == Method::Thesis {
                row.thesis(printed[j]);
            }
        }
    }
    let ra = &g.radial;
    let rb = &g.thrust;
    r.push(
        "a.static_equivalent",
        "bearing A static equivalent load P0 (governing)",
        res.a.p0_n,
        "N",
        1,
        "SKF",
    );
    r.push(
        "b.static_equivalent",
        "bearing B static equivalent load P0 (governing)",
        res.b.p0_n,
        "N",
        1,
        "SKF",
    );
    r.push(
        "a.static_safety",
        "bearing A static safety s0 = C0/P0",
        ra.static_rating_n / res.a.p0_n,
        "-",
        2,
        "SKF",
    );
    r.push(
        "b.static_safety",
        "bearing B static safety s0 = C0/P0",
        rb.static_rating_n / res.b.p0_n,
        "-",
        2,
        "SKF",
    );
    let c = &res.continuous;
    let pa = dynamic_equivalent(c.a_radial(), 0.0, ra);
    let pb = dynamic_equivalent(c.b_radial(), c.b[2].abs(), rb);
    r.push(
        "a.l10_h_continuous",
        "bearing A L10 life at constant-speed load",
        l10_hours(ra, pa, res.continuous_rpm),
        "h",
        0,
        "SKF",
    )
    .note("straight motion at constant speed, continuously");
    r.push(
        "b.l10_h_continuous",
        "bearing B L10 life at constant-speed load",
        l10_hours(rb, pb, res.continuous_rpm),
        "h",
        0,
        "SKF",
    )
    .note("straight motion at constant speed, continuously");
    match method {
        Method::Thesis => r.note("Thesis: the forces of Table 7.1 (Table 5.5 as printed) and the geometry derived from Table 7.2 (rad = 0.095 m, d = 0.221 m, L = 0.280 m)."),
        Method::Physical => r.note("Physical: every wheel of every physical drive case (forward, lateral, diagonal, rotation; constant and accelerating), both signs of the drive force and the thrust (reverse motion and the other side flip them; App. P used the favourable thrust sign); per bearing the case with the largest SKF P0 = 0.6·Fr + 0.5·Fa, each bearing's forces printed for its own case, and B's largest axial load on its own."),
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_7_2_from_the_derived_geometry() {
        let l = loads(1093.5, 2450.0, 1093.5, 0.095, 0.221, 0.280);
        let close = |a: f64, b: f64| (a - b).abs() < 0.005;
        assert!(close(l.a[0], -230.42), "{}", l.a[0]);
        assert!(close(l.a[1], -887.26), "{}", l.a[1]);
        assert!(close(l.a_radial(), 916.69));
        assert!(close(l.b[0], -863.08));
        assert!(close(l.b[1], -1562.74));
        assert!(close(l.b[2], 1093.50));
        assert!(close(l.b_radial(), 1785.24));
        // The forces balance: A + B = −F_C... as loads: A + B = F_C (x, y) and z.
        assert!((l.a[0] + l.b[0] + 1093.5).abs() < 1e-9);
        assert!((l.a[1] + l.b[1] + 2450.0).abs() < 1e-9);
    }

    #[test]
    fn dynamic_equivalent_follows_the_skf_table() {
        let r = BearingRating {
            dynamic_rating_n: 14_000.0,
            static_rating_n: 7_800.0,
            calc_factor_f0: 14.0,
        };
        // Pure radial: P = Fr.
        assert_eq!(dynamic_equivalent(1000.0, 0.0, &r), 1000.0);
        // f0·Fa/C0 = 14·557.14/7800 = 1.0 -> between 0.689 (e .26, Y 1.71) and 1.03 (.28, 1.55).
        let fa = 1.0 * 7800.0 / 14.0;
        let s = (1.0 - 0.689) / (1.03 - 0.689);
        let y = 1.71 + s * (1.55 - 1.71);
        let p = dynamic_equivalent(1000.0, fa, &r);
        assert!((p - (0.56 * 1000.0 + y * fa)).abs() < 1e-9);
    }
}
