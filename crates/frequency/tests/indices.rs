//! The floor indices of `sdu_frequency::indices` against independent truth:
//! - the ISO 8608 floor (waviness 2) is a white-noise floor *velocity*; for white velocity
//!   input the stationary variances of the linear 2-DOF quarter car are the solution of the
//!   Lyapunov equation `A·P + P·Aᵀ + W·b·bᵀ = 0` of its state-space form, written here from
//!   the parameters (tyre, wheel, strut, body) in relative coordinates, solved by the
//!   Kronecker form — no frequency response, no integration;
//! - a time run of the nonlinear simulator (`sdu_sim::simulate`) over a synthesised ISO 8608
//!   floor: the RMS of its sampled outputs against `∫|H|²·G_z df`.

use nalgebra::{DMatrix, DVector};
use sdu_frequency::Linear;
use sdu_frequency::indices::{iso8608_response, mean_squares};
use sdu_sim::iso8608::RoughnessClass;
use sdu_sim::{Concept, Form, FrameKind};
use std::f64::consts::PI;

fn unit() -> sdu_model::UnitParams {
    *sdu_config::Config::thesis_default()
        .expect("default")
        .unit()
}

/// Stationary covariance `P` of `ẋ = A·x + b·u` for white `u` of intensity `w`
/// (`E[u(t)·u(s)] = w·δ(t − s)`): `(I⊗A + A⊗I)·vec P = −w·vec(b·bᵀ)`.
fn lyapunov(a: &DMatrix<f64>, b: &DVector<f64>, w: f64) -> DMatrix<f64> {
    let n = a.nrows();
    let id = DMatrix::<f64>::identity(n, n);
    let k = id.kronecker(a) + a.kronecker(&id);
    let q = b * b.transpose() * w;
    let rhs = DVector::from_iterator(n * n, q.iter().copied());
    let x = k
        .lu()
        .solve(&(-rhs))
        .expect("a stable A has a unique solution");
    DMatrix::from_column_slice(n, n, x.as_slice())
}

/// The 2-DOF coil-over's body-acceleration and stroke variances for a white floor velocity
/// whose one-sided PSD is `g_v` [(m/s)²/Hz], by the Lyapunov route and by the frequency
/// integral of the linearisation over 10⁻⁵–10⁸ Hz: they agree to 1e-6.
#[test]
fn white_velocity_variances_match_the_lyapunov_solution() {
    let p = unit();
    assert_eq!(
        p.motion_ratio, 1.0,
        "the state-space form assumes motion ratio 1"
    );
    let (mb, mu) = (p.sprung_mass_kg, p.unsprung_mass_kg);
    let (ks, cs) = (p.coilover.stiffness_n_per_m, p.coilover.damping_n_s_per_m);
    let (kt, ct) = (
        p.roller.contact_stiffness_n_per_m,
        p.roller.contact_damping_n_s_per_m,
    );
    // x = [z_w − z_r, ż_w, z_b − z_w, ż_b], u = ż_r.
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(4, 4, &[
        0.0, 1.0, 0.0, 0.0,
        -kt / mu, -(cs + ct) / mu, ks / mu, cs / mu,
        0.0, -1.0, 0.0, 1.0,
        0.0, cs / mb, -ks / mb, -cs / mb,
    ]);
    let b = DVector::from_row_slice(&[-1.0, ct / mu, 0.0, 0.0]);
    let g_v = 1e-4;
    // One-sided PSD g_v per Hz ⇔ intensity w = g_v/2.
    let pm = lyapunov(&a, &b, g_v / 2.0);
    let c_acc = a.row(3).clone_owned();
    let var_acc = (&c_acc * &pm * c_acc.transpose())[(0, 0)];
    let var_stroke = pm[(2, 2)];

    let lin = Linear::of(&p, Concept::Coilover, Form::Thesis, FrameKind::TwoDof).expect("lin");
    let (ms, _) = mean_squares(&lin, 1e-5, 1e8, |f| g_v / (2.0 * PI * f).powi(2)).expect("ms");
    for (what, got, want) in [
        ("body acceleration", ms[0], var_acc),
        ("stroke", ms[1], var_stroke),
    ] {
        let rel = (got / want - 1.0).abs();
        assert!(
            rel < 1e-6,
            "{what}: integral {got:e}, Lyapunov {want:e}, rel {rel:e}"
        );
    }
}

/// RMS over `y` after the first `skip` samples.
fn rms(y: &[f64], skip: usize) -> f64 {
    let t = &y[skip..];
    let m = t.iter().sum::<f64>() / t.len() as f64;
    (t.iter().map(|v| (v - m).powi(2)).sum::<f64>() / t.len() as f64).sqrt()
}

/// The linear 2-DOF coil-over over ISO 8608 class C at 1.3 m/s for 200 s (sdu-sim's
/// sum-of-harmonics floor, seed 1): the RMS body acceleration, Wk-weighted body
/// acceleration (the time-domain Wk filter), stroke and dynamic contact force of the run
/// agree with the PSD integral within 5 %.
///
/// Why 5 %: one 200 s realisation of a random floor is an estimate, not the expectation. The
/// floor's 512 harmonics are `v·Δn` = 7.2 mHz apart, 1.4 spacings per 1/(200 s): the cross
/// products of neighbouring harmonics do not average out in 200 s, and the jittered
/// frequencies sample the body resonance (half-power band 0.54 Hz, ~75 harmonics) at
/// random. Seeds 1–4 give errors of at most 2.8 % (measured); a longer run costs test time.
/// The floor's own RMS is printed, not checked: it is carried by the longest wavelengths
/// (91 m), of which a 260 m run holds three, and is off by up to 9.4 % over seeds 1–4.
#[test]
fn iso_floor_rms_matches_a_time_run() {
    let p = unit();
    let (class, v) = (RoughnessClass::C, 1.3);
    let lin = Linear::of(&p, Concept::Coilover, Form::Thesis, FrameKind::TwoDof).expect("lin");
    let want = iso8608_response(&lin, class, v).expect("indices");
    let spec = sdu_sim::RunSpec {
        road: sdu_sim::RoadSpec::Iso8608(class, 1),
        speed_m_s: v,
        duration_s: 200.0,
        sample_rate_hz: 100.0,
        tol: sdu_ode::Tolerances {
            rtol: 1e-6,
            atol: 1e-9,
        },
        ..sdu_sim::RunSpec::thesis_bump(Concept::Coilover, Form::Thesis, FrameKind::TwoDof)
    };
    let run = sdu_sim::simulate(&p, &spec).expect("run");
    let col = |n: &str| run.series.column(n).expect(n);
    // 20 s for the start transient (the body mode, ζ 0.135 at 2 Hz, decays to e⁻³⁴).
    let skip = 2000;
    let a = col("body_a_m_s2");
    let aw = sdu_sim::comfort::wk_filter(a, 0.01);
    let got = [
        (
            "body acceleration",
            rms(a, skip),
            want.body_acceleration_rms_m_s2,
        ),
        (
            "Wk body acceleration",
            rms(&aw, skip),
            want.body_acceleration_wk_rms_m_s2,
        ),
        ("stroke", rms(col("stroke_m"), skip), want.stroke_rms_m),
        (
            "contact force",
            rms(col("contact_force_n"), skip),
            want.dynamic_contact_force_rms_n.expect("2-DOF"),
        ),
    ];
    for (what, time, psd) in got {
        let rel = (time / psd - 1.0).abs();
        eprintln!("{what}: time {time:e}, PSD {psd:e}, rel {rel:.4}");
        assert!(
            rel < 0.05,
            "{what}: time run {time:e}, PSD integral {psd:e}"
        );
    }
    let floor = rms(col("floor_z_m"), skip);
    eprintln!("floor: time {floor:e}, PSD {:e}", want.floor_rms_m);
}
