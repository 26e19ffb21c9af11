//! Recovery: bench records generated from the twin with known parameters (different from the
//! defaults the fit starts from) give those parameters back within their own stated standard
//! errors; a parameter with no effect is reported as not identifiable.

mod common;

use common::{KEYS, NOISE, TRUTH, fit_spec, residuals_are_the_noise, truth_config};

use sdu_config::Config;
use sdu_identify::{BenchSpec, Noise, Programme, fit, generate};
use sdu_sim::{Concept, Form};

fn spec(noise: Noise, seed: u64) -> BenchSpec {
    BenchSpec {
        concept: Concept::Oleo,
        form: Form::Physical,
        programme: Programme::Sine {
            amplitude_m: 0.005,
            frequencies_hz: vec![1.0, 2.0],
            cycles: 4,
        },
        sample_rate_hz: 500.0,
        noise,
        seed,
    }
}

/// Largest relative standard error that shows the record informs each parameter (10 %).
const MAX_RELATIVE_SE: f64 = 0.10;

#[test]
fn noisy_records_give_the_truth_back_within_three_standard_errors() {
    let truth = truth_config();
    let start = Config::thesis_default().expect("default");
    for seed in 1..=5 {
        let data = generate(truth.unit(), &spec(NOISE, seed)).expect("bench test");
        let r = fit(&start, &data, &fit_spec(&KEYS)).expect("fit");
        assert!(r.converged, "seed {seed}: {}", r.termination);
        assert!(
            r.identifiability.identifiable,
            "seed {seed}: {:?}",
            r.identifiability
        );
        for (p, t) in r.parameters.iter().zip(TRUTH) {
            let se = p.std_error.expect("standard error");
            assert!(
                (p.value - t).abs() <= 3.0 * se,
                "seed {seed}: {} = {} ± {se}, truth {t}",
                p.key,
                p.value
            );
            assert!(
                se / t < MAX_RELATIVE_SE,
                "seed {seed}: {} se {se} vs {t}",
                p.key
            );
        }
        residuals_are_the_noise(&r, seed);
    }
}

#[test]
fn a_noise_free_record_gives_the_truth_back_closely() {
    let truth = truth_config();
    let start = Config::thesis_default().expect("default");
    let data = generate(truth.unit(), &spec(Noise::default(), 0)).expect("bench test");
    let r = fit(&start, &data, &fit_spec(&KEYS)).expect("fit");
    assert!(r.converged, "{}", r.termination);
    for (p, t) in r.parameters.iter().zip(TRUTH) {
        assert!(
            ((p.value - t) / t).abs() < 2e-4,
            "{} = {}, truth {t}",
            p.key,
            p.value
        );
    }
}

#[test]
fn a_parameter_without_effect_is_not_identifiable() {
    // The end stops are never touched by a ±5 mm stroke about the static position.
    let truth = truth_config();
    let start = Config::thesis_default().expect("default");
    let data = generate(truth.unit(), &spec(NOISE, 7)).expect("bench test");
    let keys = [KEYS[0], "strut.oleo.end_stop_damping_n_s_per_m"];
    let r = fit(&start, &data, &fit_spec(&keys)).expect("fit");
    assert!(!r.identifiability.identifiable);
    assert_eq!(
        r.identifiability.named(),
        vec!["strut.oleo.end_stop_damping_n_s_per_m".to_string()]
    );
}

#[test]
fn triangle_and_sweep_records_give_the_truth_back_too() {
    let truth = truth_config();
    let start = Config::thesis_default().expect("default");
    let programmes = [
        Programme::Triangle {
            amplitude_m: 0.005,
            speeds_m_s: vec![0.01, 0.03],
            cycles: 2,
        },
        Programme::Sweep {
            amplitude_m: 0.005,
            f_start_hz: 0.5,
            f_end_hz: 3.0,
            duration_s: 6.0,
        },
    ];
    for (i, programme) in programmes.into_iter().enumerate() {
        let mut s = spec(NOISE, 11 + i as u64);
        s.programme = programme;
        let data = generate(truth.unit(), &s).expect("bench test");
        let r = fit(&start, &data, &fit_spec(&KEYS)).expect("fit");
        assert!(
            r.converged && r.identifiability.identifiable,
            "{:?}",
            s.programme
        );
        for (p, t) in r.parameters.iter().zip(TRUTH) {
            let se = p.std_error.expect("standard error");
            assert!(
                (p.value - t).abs() <= 3.0 * se,
                "{:?}: {} = {} ± {se}, truth {t}",
                s.programme,
                p.key,
                p.value
            );
            assert!(se / t < MAX_RELATIVE_SE);
        }
    }
}

#[test]
fn two_parameters_that_enter_as_a_product_are_not_identifiable() {
    // The orifice area is π·r²·opening: radius and opening enter the model only through it.
    let truth = truth_config();
    let start = Config::thesis_default().expect("default");
    let data = generate(truth.unit(), &spec(NOISE, 8)).expect("bench test");
    let keys = ["strut.oleo.orifice_radius_m", "strut.oleo.orifice_opening"];
    let r = fit(&start, &data, &fit_spec(&keys)).expect("fit");
    assert!(!r.identifiability.identifiable, "{:?}", r.identifiability);
    let named = r.identifiability.named();
    assert!(
        keys.iter().all(|k| named.iter().any(|n| n == k)),
        "{named:?}"
    );
}
