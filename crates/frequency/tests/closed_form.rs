//! The linearised 2-DOF coil-over against the quarter-car transmissibility derived here in
//! closed form, to 1e-6 over 0.1–100 Hz, and its modes against the characteristic quartic
//! (Vieta's relations: the four eigenvalues are its roots, with their sums and products).
//!
//! The 2-DOF quarter car (motion ratio 1, linear strut k_s, c_s; roller contact k_t, c_t),
//! floor height z_r = Z·e^{jωt}, deviations from the static equilibrium:
//!   m_b·z̈_b = k_s·(z_w − z_b) + c_s·(ż_w − ż_b)
//!   m_u·z̈_w = −k_s·(z_w − z_b) − c_s·(ż_w − ż_b) + k_t·(z_r − z_w) + c_t·(ż_r − ż_w)
//! so with s = jω, S = k_s + c_s·s, T = k_t + c_t·s:
//!   [m_b·s² + S, −S; −S, m_u·s² + S + T]·[Z_b; Z_w] = [0; T·Z]  (Cramer's rule below).

use nalgebra::Complex;
use sdu_frequency::Linear;
use sdu_sim::{Concept, Form, FrameKind};
use std::f64::consts::PI;

type C = Complex<f64>;

struct QuarterCar {
    m_b: f64,
    m_u: f64,
    k_s: f64,
    c_s: f64,
    k_t: f64,
    c_t: f64,
}

impl QuarterCar {
    fn of(p: &sdu_model::UnitParams) -> Self {
        assert_eq!(p.motion_ratio, 1.0, "the derivation assumes motion ratio 1");
        Self {
            m_b: p.sprung_mass_kg,
            m_u: p.unsprung_mass_kg,
            k_s: p.coilover.stiffness_n_per_m,
            c_s: p.coilover.damping_n_s_per_m,
            k_t: p.roller.contact_stiffness_n_per_m,
            c_t: p.roller.contact_damping_n_s_per_m,
        }
    }

    /// (body acceleration, stroke, dynamic contact force) per unit floor height.
    fn response(&self, f_hz: f64) -> [C; 3] {
        let s = C::new(0.0, 2.0 * PI * f_hz);
        let big_s = C::new(self.k_s, 0.0) + s * self.c_s;
        let big_t = C::new(self.k_t, 0.0) + s * self.c_t;
        let a11 = s * s * self.m_b + big_s;
        let a12 = -big_s;
        let a22 = s * s * self.m_u + big_s + big_t;
        let det = a11 * a22 - a12 * a12;
        // Right-hand side [0; T].
        let zb = (-(a12 * big_t)) / det;
        let zw = (a11 * big_t) / det;
        [s * s * zb, zw - zb, big_t * (C::new(1.0, 0.0) - zw)]
    }
}

fn unit() -> sdu_model::UnitParams {
    *sdu_config::Config::thesis_default()
        .expect("default")
        .unit()
}

#[test]
fn the_linearised_2dof_coilover_is_the_closed_form_quarter_car() {
    let p = unit();
    let lin = Linear::of(&p, Concept::Coilover, Form::Thesis, FrameKind::TwoDof).expect("linear");
    assert_eq!(
        lin.output_names(),
        [
            "body_acceleration_m_s2",
            "stroke_m",
            "dynamic_contact_force_n"
        ]
    );
    let qc = QuarterCar::of(&p);
    let mut worst: f64 = 0.0;
    for f in sdu_frequency::log_frequencies(0.1, 100.0, 200) {
        let ours = lin.response_complex(f).expect("regular");
        let want = qc.response(f);
        for (o, w) in ours.iter().zip(want.iter()) {
            let rel = (o - w).norm() / w.norm();
            worst = worst.max(rel);
            assert!(rel < 1e-6, "{f} Hz: {o} vs {w} ({rel:e})");
        }
    }
    println!("largest relative difference {worst:e}");
}

#[test]
fn the_modes_are_the_roots_of_the_characteristic_quartic() {
    let p = unit();
    let qc = QuarterCar::of(&p);
    let lin = Linear::of(&p, Concept::Coilover, Form::Thesis, FrameKind::TwoDof).expect("linear");
    let modes = lin.modes().expect("modes");
    assert_eq!(modes.len(), 2, "{modes:?}");
    // The four eigenvalues (each pair and its conjugate).
    let roots: Vec<C> = modes
        .iter()
        .flat_map(|m| {
            [
                C::new(m.real_per_s, m.imag_rad_s),
                C::new(m.real_per_s, -m.imag_rad_s),
            ]
        })
        .collect();
    // det = m_b·m_u·s⁴ + (m_b·(c_s + c_t) + m_u·c_s)·s³ + (m_b·(k_s + k_t) + m_u·k_s + c_s·c_t)·s²
    //       + (c_s·k_t + k_s·c_t)·s + k_s·k_t, monic after dividing by m_b·m_u.
    let lead = qc.m_b * qc.m_u;
    let c3 = (qc.m_b * (qc.c_s + qc.c_t) + qc.m_u * qc.c_s) / lead;
    let c2 = (qc.m_b * (qc.k_s + qc.k_t) + qc.m_u * qc.k_s + qc.c_s * qc.c_t) / lead;
    let c1 = (qc.c_s * qc.k_t + qc.k_s * qc.c_t) / lead;
    let c0 = qc.k_s * qc.k_t / lead;
    // Vieta: e1 = −c3, e2 = c2, e3 = −c1, e4 = c0.
    let r = &roots;
    let e1: C = r.iter().sum();
    let mut e2 = C::new(0.0, 0.0);
    let mut e3 = C::new(0.0, 0.0);
    for i in 0..4 {
        for j in i + 1..4 {
            e2 += r[i] * r[j];
            for k in j + 1..4 {
                e3 += r[i] * r[j] * r[k];
            }
        }
    }
    let e4 = r[0] * r[1] * r[2] * r[3];
    for (got, want) in [(e1, -c3), (e2, c2), (e3, -c1), (e4, c0)] {
        assert!(
            (got - C::new(want, 0.0)).norm() <= 1e-7 * want.abs(),
            "{got} vs {want}"
        );
    }
    // The body mode near the textbook √(k·k_t/(k + k_t)/m_b), the wheel hop above.
    let k_eff = qc.k_s * qc.k_t / (qc.k_s + qc.k_t);
    let body = (k_eff / qc.m_b).sqrt() / (2.0 * PI);
    assert!(
        (modes[0].natural_frequency_hz / body - 1.0).abs() < 0.05,
        "{modes:?}"
    );
    assert!(modes[1].natural_frequency_hz > 5.0 * modes[0].natural_frequency_hz);
}

#[test]
fn every_concept_and_form_linearises_and_is_stable() {
    let p = unit();
    for c in Concept::ALL {
        for form in [Form::Thesis, Form::Physical] {
            for frame in [FrameKind::OneDof, FrameKind::TwoDof] {
                let lin = Linear::of(&p, c, form, frame)
                    .unwrap_or_else(|e| panic!("{c:?} {form:?} {frame:?}: {e}"));
                for m in lin.modes().expect("modes") {
                    assert!(
                        m.real_per_s <= 1e-9 * m.natural_frequency_hz.max(1.0),
                        "{c:?} {form:?} {frame:?}: unstable mode {m:?}"
                    );
                }
                let r = lin.response(5.0).expect("regular at 5 Hz");
                assert!(r.iter().all(|x| x.magnitude.is_finite()));
            }
        }
    }
}

/// The stepped sine of a linear model (the coil-over, 1 mm) agrees with its linearisation
/// within 1 % in magnitude (and 1° in phase), with no distortion to speak of; the oleo's
/// response depends on the amplitude (its orifice is quadratic).
#[test]
fn the_stepped_sine_of_a_linear_model_is_its_linearisation() {
    let p = unit();
    let o = sdu_frequency::SineOptions::default();
    let lin = Linear::of(&p, Concept::Coilover, Form::Thesis, FrameKind::TwoDof).expect("linear");
    for f in [0.7, 2.0, 5.0, 21.4, 40.0] {
        let want = lin.response_complex(f).expect("regular");
        let got = sdu_frequency::stepped_sine(
            &p,
            Concept::Coilover,
            Form::Thesis,
            FrameKind::TwoDof,
            0.001,
            f,
            &o,
        )
        .expect("runs");
        for (g, w) in got.iter().zip(&want) {
            let rel = (g.h1.norm() - w.norm()).abs() / w.norm();
            let dphase = (g.h1 / w).arg().to_degrees().abs();
            assert!(
                rel < 0.01 && dphase < 1.0,
                "{f} Hz: {} vs {} ({rel:e}, {dphase}°)",
                g.h1,
                w
            );
            assert!(g.distortion < 1e-3, "{f} Hz: distortion {}", g.distortion);
        }
    }
    // The physical oleo at 5 Hz: 1 mm and 5 mm give different transmissibilities.
    let at = |a: f64| {
        sdu_frequency::stepped_sine(
            &p,
            Concept::Oleo,
            Form::Physical,
            FrameKind::TwoDof,
            a,
            5.0,
            &o,
        )
        .expect("runs")[0]
            .magnitude
    };
    let (small, large) = (at(0.001), at(0.005));
    assert!((small / large - 1.0).abs() > 0.02, "{small} {large}");
}

/// A degenerate model (a wheel of 1e-300 kg: its time scale 150 orders of magnitude below
/// the body's) has no modes the arithmetic can find: an error, at once, not an eigenvalue
/// iteration without end (nalgebra's Schur decomposition is unbounded by default).
#[test]
fn a_degenerate_model_is_refused_not_iterated_for_ever() {
    for m in [1e-300, 1e-150, 1e-30] {
        let mut p = sdu_model::UnitParams::THESIS;
        p.unsprung_mass_kg = m;
        let lin = Linear::of(&p, Concept::Oleo, Form::Physical, FrameKind::TwoDof);
        // Either the linearisation refuses it, or the modes do; neither hangs. Whatever modes
        // come back are numbers.
        let refused = match lin {
            Err(_) => true,
            Ok(lin) => match lin.modes() {
                Ok(modes) => {
                    assert!(
                        modes.iter().all(|x| x.natural_frequency_hz.is_finite()),
                        "{m}"
                    );
                    false
                }
                Err(e) => {
                    assert!(e.to_string().contains("degenerate"), "{e}");
                    true
                }
            },
        };
        // 1e-300 kg overflows the state matrix: refused.
        if m == 1e-300 {
            assert!(refused, "a 1e-300 kg wheel");
        }
    }
}
