//! The frequency study of `sdu frequency`: the model linearised about its static
//! equilibrium, its modes and its response over a logarithmic grid, the band indices, the
//! RMS response on an ISO 8608 floor, and the stepped sine — the nonlinear model (or, on the
//! vehicle, the SIL rig with the controller in the loop) driven at each grid frequency and
//! each floor amplitude, a sweep of amplitudes × frequencies.
//!
//! Why here and not in `sdu-study`: every step is a frequency-domain analysis of this crate
//! ([`Linear`], [`stepped_sine`], [`stepped_sine_in_loop`], [`crate::indices`]), and the
//! stepped sine shares nothing with a sweep's shards, metric columns or CSV/Parquet sinks;
//! here the study's result types stay this crate's own, and the CLI only parses and renders.

use crate::indices::{
    BandIndex, FloorResponse, band_index_sampled, band_indices, iso8608_response,
};
use crate::{
    FrequencyError, Harmonic, Linear, Mode, Response, SineOptions, log_frequencies, stepped_sine,
    stepped_sine_in_loop,
};
use sdu_model::{CsvNumber, UnitParams};
use sdu_sil::SilSetup;
use sdu_sim::iso8608::RoughnessClass;
use sdu_sim::vehicle::{Corner, Suspension, VehicleTwinParams};
use sdu_sim::{Concept, Form, FrameKind};

/// The band the grid may span \[Hz\] (assumed: well below the slowest and above the fastest
/// mode a unit has; the linear model itself has no limit).
pub const F_RANGE_HZ: (f64, f64) = (1e-3, 1e4);

/// Most grid points (a table per output is printed).
pub const MAX_POINTS: usize = 10_000;

/// Samples per cycle the in-loop stepped sine needs at least at the controller's tick
/// (assumed: the first harmonic of a 20-sample cycle is within 0.5 % of the exact DFT's).
pub const LOOP_SAMPLES_PER_CYCLE: f64 = 20.0;

/// What is analysed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Subject {
    /// The quarter car in this frame.
    QuarterCar(FrameKind),
    /// The passive vehicle twin: the floor's weight under each corner (FL, FR, RL, RR; all
    /// ones: the same floor under all four in phase) and the corner of the outputs.
    Vehicle {
        /// The floor under each corner.
        pattern: [f64; 4],
        /// The corner of the outputs (and of the shaker of an in-loop stepped sine).
        corner: Corner,
    },
}

/// A frequency study.
pub struct Plan<'a> {
    /// The unit.
    pub unit: &'a UnitParams,
    /// Its concept.
    pub concept: Concept,
    /// Its model form.
    pub form: Form,
    /// The quarter car or the vehicle.
    pub subject: Subject,
    /// Lowest grid frequency \[Hz\].
    pub f_min_hz: f64,
    /// Highest grid frequency \[Hz\].
    pub f_max_hz: f64,
    /// Grid points (logarithmic, both ends included).
    pub points: usize,
    /// Floor amplitudes of the stepped sine \[m\] (none: no stepped sine).
    pub amplitudes_m: Vec<f64>,
    /// The ISO 8608 floor class and speed [m/s] of the RMS response, if any.
    pub floor: Option<(RoughnessClass, f64)>,
    /// The SIL setup of the vehicle's stepped sine with the controller in the loop.
    pub in_loop: Option<&'a SilSetup>,
    /// The stepped sine's settings.
    pub sine: SineOptions,
}

/// Why a frequency study could not be made.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The linear analysis failed.
    #[error(transparent)]
    Frequency(#[from] FrequencyError),
    /// The grid's top is above what the in-loop stepped sine samples.
    #[error(
        "the loop samples at the controller's tick ({tick_period_s} s, `control.rates.tick_period_s`), allowed up to {f_top_hz} Hz (20 samples a cycle)"
    )]
    AboveLoopRate {
        /// The grid's top \[Hz\].
        f_max_hz: f64,
        /// The controller's tick \[s\].
        tick_period_s: f64,
        /// The highest frequency allowed \[Hz\].
        f_top_hz: f64,
    },
    /// A stepped sine failed.
    #[error("stepped sine {}at {f_hz} Hz, {amplitude_m} m: {why}", if *.in_loop { "in the loop " } else { "" })]
    SteppedSine {
        /// With the controller in the loop.
        in_loop: bool,
        /// The frequency \[Hz\].
        f_hz: f64,
        /// The floor amplitude \[m\].
        amplitude_m: f64,
        /// Why.
        why: String,
    },
}

impl StudyError {
    /// Whether this is bad input (a grid the loop cannot sample) rather than a failed run.
    pub fn is_input(&self) -> bool {
        matches!(self, StudyError::AboveLoopRate { .. })
    }
}

/// The stepped sine at one amplitude: the first harmonic (and distortion) of each output
/// at each grid frequency.
pub type Stepped = (f64, Vec<Vec<Harmonic>>);

/// A frequency study's results.
pub struct Study {
    /// The linear model.
    pub lin: Linear,
    /// Its modes.
    pub modes: Vec<Mode>,
    /// Its outputs' names.
    pub names: Vec<&'static str>,
    /// The grid \[Hz\].
    pub freqs: Vec<f64>,
    /// The linear response at each grid frequency.
    pub rows: Vec<(f64, Vec<Response>)>,
    /// The band indices.
    pub indices: Vec<BandIndex>,
    /// The RMS response on the ISO 8608 floor.
    pub floor: Option<FloorResponse>,
    /// The stepped sine, per amplitude.
    pub stepped: Vec<Stepped>,
    /// Faults the controller raised in the in-loop stepped sine (`f Hz, a m: fault`).
    pub loop_faults: Vec<String>,
    /// The damping law in the loop (`on-off-skyhook`, …), if the stepped sine ran the SIL.
    pub law_in_loop: Option<String>,
    /// How many outputs the stepped sine has (the vehicle's heave, pitch and roll are the
    /// linearisation's only).
    pub n_stepped: usize,
}

/// Run the study `plan`.
pub fn run(plan: &Plan<'_>) -> Result<Study, StudyError> {
    let suspension = Suspension::Struts {
        concept: plan.concept,
        form: plan.form,
    };
    let lin = match plan.subject {
        Subject::Vehicle { pattern, corner } => Linear::of_vehicle(
            &VehicleTwinParams::thesis_default(plan.unit),
            suspension,
            pattern,
            corner,
        ),
        Subject::QuarterCar(frame) => Linear::of(plan.unit, plan.concept, plan.form, frame),
    }?;
    let modes = lin.modes()?;
    let names = lin.output_names();
    let freqs = log_frequencies(plan.f_min_hz, plan.f_max_hz, plan.points);
    let mut rows = Vec::with_capacity(freqs.len());
    for &f in &freqs {
        rows.push((f, lin.response(f)?));
    }
    let indices = band_indices(&lin)?;
    let floor = plan
        .floor
        .map(|(class, v)| iso8608_response(&lin, class, v))
        .transpose()?;
    let in_loop = match plan.subject {
        Subject::Vehicle { corner, .. } if !plan.amplitudes_m.is_empty() => {
            plan.in_loop.map(|s| (s, corner))
        }
        _ => None,
    };
    if let Some((setup, _)) = in_loop {
        // The loop samples at the controller's tick.
        let dt = setup.control.rates.tick_period_s;
        let f_top = 1.0 / (LOOP_SAMPLES_PER_CYCLE * dt);
        if plan.f_max_hz > f_top {
            return Err(StudyError::AboveLoopRate {
                f_max_hz: plan.f_max_hz,
                tick_period_s: dt,
                f_top_hz: f_top,
            });
        }
    }
    let mut stepped = Vec::new();
    let mut loop_faults: Vec<String> = Vec::new();
    for &amp in &plan.amplitudes_m {
        let mut per_f = Vec::with_capacity(freqs.len());
        for &f in &freqs {
            let failed = |in_loop: bool| {
                move |e: FrequencyError| StudyError::SteppedSine {
                    in_loop,
                    f_hz: f,
                    amplitude_m: amp,
                    why: e.to_string(),
                }
            };
            let h = match (in_loop, plan.subject) {
                (Some((setup, corner)), _) => {
                    let (h, faults) =
                        stepped_sine_in_loop(setup, suspension, corner, amp, f, &plan.sine)
                            .map_err(failed(true))?;
                    for fault in faults {
                        loop_faults.push(format!("{f} Hz, {amp} m: {fault}"));
                    }
                    h
                }
                (None, subject) => {
                    let frame = match subject {
                        Subject::QuarterCar(frame) => frame,
                        // A vehicle's stepped sine runs in the loop (the CLI refuses it
                        // without a SIL setup): the quarter car's default frame, as before.
                        Subject::Vehicle { .. } => FrameKind::TwoDof,
                    };
                    stepped_sine(
                        plan.unit,
                        plan.concept,
                        plan.form,
                        frame,
                        amp,
                        f,
                        &plan.sine,
                    )
                    .map_err(failed(false))?
                }
            };
            per_f.push(h);
        }
        stepped.push((amp, per_f));
    }
    let law_in_loop = in_loop.map(|(s, _)| s.control.units[0].law.name().replace('_', "-"));
    let n_stepped = stepped
        .first()
        .and_then(|(_, per_f)| per_f.first())
        .map_or(0, Vec::len)
        .min(names.len());
    Ok(Study {
        lin,
        modes,
        names,
        freqs,
        rows,
        indices,
        floor,
        stepped,
        loop_faults,
        law_in_loop,
        n_stepped,
    })
}

impl Study {
    /// The response as CSV: `frequency_hz`, then |H| and phase per output, then the stepped
    /// sine's first harmonic and distortion per amplitude and output (every number as
    /// [`CsvNumber`]).
    pub fn csv(&self) -> String {
        let names = &self.names;
        let mut s = String::from("frequency_hz");
        for n in names {
            s.push_str(&format!(",{n}_magnitude_per_m,{n}_phase_deg"));
        }
        for (amp, _) in &self.stepped {
            let mm = amp * 1e3;
            for n in &names[..self.n_stepped] {
                s.push_str(&format!(
                    ",{n}_sine_{mm}mm_magnitude_per_m,{n}_sine_{mm}mm_phase_deg,{n}_sine_{mm}mm_distortion"
                ));
            }
        }
        s.push('\n');
        for (k, (f, r)) in self.rows.iter().enumerate() {
            s.push_str(&CsvNumber(*f).to_string());
            for x in r {
                s.push_str(&format!(
                    ",{},{}",
                    CsvNumber(x.magnitude),
                    CsvNumber(x.phase_deg)
                ));
            }
            for (_, per_f) in &self.stepped {
                for h in &per_f[k] {
                    s.push_str(&format!(
                        ",{},{},{}",
                        CsvNumber(h.magnitude),
                        CsvNumber(h.phase_deg),
                        CsvNumber(h.distortion)
                    ));
                }
            }
            s.push('\n');
        }
        s
    }

    /// The stepped sine's band indices at one amplitude (`per_f`): each linear index's
    /// output, weighting and band, from the first harmonics on the grid.
    pub fn sampled_indices(&self, per_f: &[Vec<Harmonic>]) -> Vec<(&BandIndex, Option<f64>)> {
        self.indices
            .iter()
            .map(|i| {
                let k = match i.output {
                    "body_acceleration_m_s2" => 0,
                    "stroke_m" => 1,
                    _ => 2,
                };
                let samples: Vec<(f64, f64)> = self
                    .freqs
                    .iter()
                    .zip(per_f)
                    .filter_map(|(f, h)| h.get(k).map(|h| (*f, h.magnitude)))
                    .collect();
                (i, band_index_sampled(&samples, i.weighting, i.band))
            })
            .collect()
    }
}
