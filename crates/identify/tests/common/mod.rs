//! What the identification tests share: the oleo's truth (keys and values), the bench
//! sensors' noise, the fit request and the check that each channel's residual is its noise.
#![allow(dead_code)] // each test binary uses a subset

use sdu_config::Config;
use sdu_identify::{FitReport, FitSpec, Noise};
use sdu_sim::{Concept, Form};

/// The oleo parameters the tests identify.
pub const KEYS: [&str; 3] = [
    "strut.oleo.discharge_coefficient",
    "strut.oleo.seal_friction_n",
    "strut.oleo.polytropic_exponent",
];
/// The truth: each value differs from the embedded default (0.7, 40 N, 1.0).
pub const TRUTH: [f64; 3] = [0.62, 65.0, 1.25];

/// Sensor noise of the bench (assumed bench sensors: a load cell with 20 N noise, 0.5 % of
/// 4 kN; a pressure transducer with 0.02 bar; a stroke sensor at 1 µm, the quantisation of
/// a 16-bit reading over ±25 mm).
pub const NOISE: Noise = Noise {
    force_n: 20.0,
    pressure_pa: 2000.0,
    stroke_m: 1e-6,
};

/// The embedded unit with [`KEYS`] set to [`TRUTH`].
pub fn truth_config() -> Config {
    let mut c = Config::thesis_default().expect("default");
    for (k, v) in KEYS.iter().zip(TRUTH) {
        c.set_number(k, v, "test truth").expect("truth in range");
    }
    c
}

/// Fit `keys` of the physical oleo with the default derivative window.
pub fn fit_spec(keys: &[&str]) -> FitSpec {
    FitSpec {
        concept: Concept::Oleo,
        form: Form::Physical,
        keys: keys.iter().map(|k| k.to_string()).collect(),
        window: sdu_identify::fit::DEFAULT_WINDOW,
    }
}

/// Each channel's residual RMS is the noise that was put on it (within 10 %).
#[track_caller]
pub fn residuals_are_the_noise(r: &FitReport, seed: u64) {
    for c in &r.channels {
        let sigma = if c.name == "force_n" {
            NOISE.force_n
        } else {
            NOISE.pressure_pa
        };
        assert!(
            (c.rms_fit / sigma - 1.0).abs() < 0.1,
            "seed {seed}: {} rms {}",
            c.name,
            c.rms_fit
        );
    }
}
