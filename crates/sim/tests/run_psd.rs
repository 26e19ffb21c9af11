//! The PSD of a run over an ISO 8608 floor (`sdu_sim::psd::run_psd`): the body-acceleration
//! and contact-force PSDs integrate to the variances of the same run's samples (Parseval).

use sdu_sim::iso8608::RoughnessClass;
use sdu_sim::{Concept, Form, FrameKind, RoadSpec, RunSpec, simulate};

fn variance(y: &[f64]) -> f64 {
    let m = y.iter().sum::<f64>() / y.len() as f64;
    y.iter().map(|v| (v - m).powi(2)).sum::<f64>() / y.len() as f64
}

/// The 2-DOF coil-over over class C at 1.3 m/s, 60 s sampled at 200 Hz (12 000 samples,
/// segments of 1024 = 5.1 s, 0.2 Hz resolution): `Σ psd·Δf` against the sample variance
/// within 3 %. Why not exact: Welch removes each segment's mean, so power below one
/// segment's frequency 1/5.1 s is lost, and the window weights the ends of the run
/// less than its middle; body acceleration and contact force hold little power that slow
/// (their response to floor height vanishes as ω² at low frequency). Measured: 0.9 % and
/// 0.6 %.
#[test]
fn iso_run_psd_integrates_to_the_variance() {
    let p = sdu_model::UnitParams::THESIS;
    let spec = RunSpec {
        road: RoadSpec::Iso8608(RoughnessClass::C, 1),
        speed_m_s: 1.3,
        duration_s: 60.0,
        sample_rate_hz: 200.0,
        tol: sdu_ode::Tolerances {
            rtol: 1e-6,
            atol: 1e-9,
        },
        ..RunSpec::thesis_bump(Concept::Coilover, Form::Thesis, FrameKind::TwoDof)
    };
    let r = simulate(&p, &spec).expect("run");
    let psd = sdu_sim::psd::run_psd(&r).expect("psd");
    assert_eq!(psd.segment_len, 1024);
    let df = psd.frequency_hz[1] - psd.frequency_hz[0];
    assert!((df - 200.0 / 1024.0).abs() < 1e-12);
    for (name, p) in [
        ("body_a_m_s2", &psd.body_a_psd_m2_s4_per_hz),
        ("contact_force_n", &psd.contact_force_psd_n2_per_hz),
    ] {
        let var = variance(r.series.column(name).expect(name));
        let total: f64 = p.iter().sum::<f64>() * df;
        let rel = (total / var - 1.0).abs();
        eprintln!("{name}: ∫PSD {total:e}, variance {var:e}, rel {rel:.4}");
        assert!(rel < 0.03, "{name}: ∫PSD df {total:e}, variance {var:e}");
    }
}
