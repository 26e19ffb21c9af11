//! `sdu bench-test`: a strut bench record generated from the twin — the "measurement" whose
//! true parameters are known, so the identification can be checked against them.
//!
//! The bench imposes the stroke of a [`Programme`] (from the static position, + compression;
//! for [`Programme::Drop`] the stroke is instead the result of a mass dropped onto the strut,
//! [`crate::drop`]);
//! the strut model integrates its internal states under it ([`crate::twin`]); the record
//! samples the stroke, the force and (where the model has one) the gas pressure at
//! `sample_rate_hz`, each with Gaussian sensor noise of its own standard deviation from a
//! seeded ChaCha8 stream (Box–Muller), so a record is reproducible from its seed.

use crate::data::BenchData;
use crate::drop::{DropError, DropRun, DropTest};
use crate::programme::{Plan, Programme, ProgrammeError};
use crate::travel::TravelError;
use crate::twin::{Trace, TwinError, simulate};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sdu_model::UnitParams;
use sdu_sim::concept::StrutModel;
use sdu_sim::{Concept, Form};

/// Longest RK4 step of the generator \[s\] (assumed: 0.1 ms, at least ten steps per sample at
/// the 1 kHz default; the gas state is smooth on that scale).
pub const MAX_STEP_S: f64 = 1e-4;

/// Most samples a record may have (assumed: 10⁷, ≈ 0.6 GB of CSV — a bound, not a target).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Sensor noise, standard deviations (0 for none).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Noise {
    /// Force \[N\].
    pub force_n: f64,
    /// Gas pressure \[Pa\].
    pub pressure_pa: f64,
    /// Stroke \[m\].
    pub stroke_m: f64,
}

/// What a bench test is.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchSpec {
    /// Concept on the bench.
    pub concept: Concept,
    /// Model form.
    pub form: Form,
    /// The imposed stroke.
    pub programme: Programme,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Sensor noise.
    pub noise: Noise,
    /// Seed of the noise.
    pub seed: u64,
}

/// Why a bench test could not be generated.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The programme's values.
    #[error("programme: {0}")]
    Programme(ProgrammeError),
    /// A value of the test that cannot apply.
    #[error("{what} = {value}: {why}")]
    Bad {
        /// Which.
        what: &'static str,
        /// Value.
        value: String,
        /// What is allowed.
        why: String,
    },
    /// The model could not be built from the configuration.
    #[error("strut model: {0}")]
    Model(sdu_model::ModelError),
    /// The simulation failed.
    #[error("simulation: {0}")]
    Twin(TwinError),
    /// The drop could not be simulated.
    #[error("drop: {0}")]
    Drop(DropError),
    /// The programme's stroke is beyond the strut's travel.
    #[error("programme: {0}")]
    Travel(TravelError),
}

// The variants above carry their cause in the message (`{0}`), not as a `source`: a chain
// printed in full (`{:#}`) would say it twice.
impl From<ProgrammeError> for BenchError {
    fn from(e: ProgrammeError) -> Self {
        Self::Programme(e)
    }
}

impl From<sdu_model::ModelError> for BenchError {
    fn from(e: sdu_model::ModelError) -> Self {
        Self::Model(e)
    }
}

impl From<TwinError> for BenchError {
    fn from(e: TwinError) -> Self {
        Self::Twin(e)
    }
}

impl From<DropError> for BenchError {
    fn from(e: DropError) -> Self {
        Self::Drop(e)
    }
}

/// One standard normal deviate (Box–Muller; `u1` in (0, 1]).
fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (core::f64::consts::TAU * u2).cos()
}

/// Generate the record of `spec` for the unit `unit`.
pub fn generate(unit: &UnitParams, spec: &BenchSpec) -> Result<BenchData, BenchError> {
    generate_run(unit, spec).map(|(d, _)| d)
}

/// Generate the record of `spec` and, for a drop, what happened in it ([`DropRun`]: the
/// free stroke, the peak, the separations; its signals are the noise-free record).
pub fn generate_run(
    unit: &UnitParams,
    spec: &BenchSpec,
) -> Result<(BenchData, Option<DropRun>), BenchError> {
    // An imposed stroke (Ok) or a drop (Err: no plan, the stroke is a result).
    let source: Result<Plan, DropTest> = match &spec.programme {
        Programme::Drop(d) => {
            d.check()?;
            Err(*d)
        }
        p => Ok(p.plan()?),
    };
    let duration_s = match &source {
        Ok(p) => p.duration_s(),
        Err(d) => d.total_duration_s(),
    };
    let fs = spec.sample_rate_hz;
    if !(fs.is_finite() && fs > 0.0) {
        return Err(BenchError::Bad {
            what: "sample rate [Hz]",
            value: fs.to_string(),
            why: "must be a finite number above 0".into(),
        });
    }
    for (what, v) in [
        ("force noise [N]", spec.noise.force_n),
        ("pressure noise [Pa]", spec.noise.pressure_pa),
        ("stroke noise [m]", spec.noise.stroke_m),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(BenchError::Bad {
                what,
                value: v.to_string(),
                why: "a standard deviation: finite, 0 or more".into(),
            });
        }
    }
    let samples_f = (duration_s * fs).floor() + 1.0;
    if samples_f > MAX_SAMPLES as f64 {
        return Err(BenchError::Bad {
            what: "samples (duration × sample rate)",
            value: samples_f.to_string(),
            why: format!("at most {MAX_SAMPLES}"),
        });
    }
    // A whole number ≤ MAX_SAMPLES (checked above).
    let samples = samples_f as usize;
    let times: Vec<f64> = (0..samples).map(|i| i as f64 / fs).collect();
    let model = StrutModel::build(spec.concept, spec.form, unit)?;
    let (stroke, trace, run) = match &source {
        Ok(plan) => {
            let stroke: Vec<f64> = times.iter().map(|&t| plan.at(t).stroke_m).collect();
            crate::travel::check(spec.concept, unit, stroke.iter().copied())
                .map_err(BenchError::Travel)?;
            let trace = simulate(&model, plan, &times, MAX_STEP_S.min(1.0 / fs))?;
            (stroke, trace, None)
        }
        Err(d) => {
            // The strut's static preload: the sprung weight through the motion ratio, as
            // `StrutModel::build` charges it.
            let preload_n = unit.sprung_mass_kg * unit.gravity_m_s2 / unit.motion_ratio;
            let mass_kg = d.mass_kg.unwrap_or(unit.sprung_mass_kg);
            let mut run =
                crate::drop::simulate(&model, preload_n, unit.gravity_m_s2, mass_kg, d, &times)?;
            let trace = Trace {
                force_n: core::mem::take(&mut run.force_n),
                gas_pressure_gauge_pa: run.gas_pressure_gauge_pa.take(),
            };
            let stroke = core::mem::take(&mut run.stroke_m);
            (stroke, trace, Some(run))
        }
    };
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let mut data = BenchData {
        time_s: times.clone(),
        stroke_m: Vec::with_capacity(samples),
        force_n: Vec::with_capacity(samples),
        gas_pressure_gauge_pa: trace
            .gas_pressure_gauge_pa
            .as_ref()
            .map(|_| Vec::with_capacity(samples)),
    };
    let n = spec.noise;
    for (i, &s) in stroke.iter().enumerate() {
        data.stroke_m.push(s + n.stroke_m * gauss(&mut rng));
        data.force_n
            .push(trace.force_n[i] + n.force_n * gauss(&mut rng));
        if let (Some(out), Some(p)) = (
            data.gas_pressure_gauge_pa.as_mut(),
            trace.gas_pressure_gauge_pa.as_ref(),
        ) {
            out.push(p[i] + n.pressure_pa * gauss(&mut rng));
        }
    }
    let run = run.map(|mut r| {
        r.stroke_m = stroke;
        r.force_n = trace.force_n;
        r.gas_pressure_gauge_pa = trace.gas_pressure_gauge_pa;
        r
    });
    Ok((data, run))
}
