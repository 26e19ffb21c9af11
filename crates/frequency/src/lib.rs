//! The quarter car in the frequency domain: its modes (natural frequencies and damping
//! ratios) and its transfer functions from the floor to the body acceleration, the stroke
//! and the dynamic contact force, from the model linearised about its static equilibrium
//! ([`sdu_sim::linear`]).
//!
//! Why: a suspension engineer reads a suspension in the frequency domain first —
//! transmissibility of body acceleration (comfort), dynamic wheel load (road holding) and
//! suspension travel over 0.5–50 Hz. The linearisation is the Jacobian of the same
//! right-hand side the time simulation integrates, so the two cannot disagree about the
//! model; amplitude-dependent behaviour (the oleo's quadratic orifice, friction) is what the
//! linearisation leaves out.
//!
//! `H(jω) = C·(jω·I − A)⁻¹·b(jω) + d(jω)` with `b(jω) = B_z + jω·B_v − ω²·B_a` (likewise
//! `d`), per unit floor height: the body acceleration in (m/s²)/m, the stroke in m/m, the
//! contact force in N/m. Modes from the eigenvalues `λ` of `A` (`nalgebra`'s Schur
//! decomposition): `f_n = |λ|/2π`, `ζ = −Re λ/|λ|`; a real eigenvalue is an overdamped
//! (first-order) mode with `ζ = 1` and its time constant.

pub mod figures;
pub mod indices;
pub mod study;

use nalgebra::{Complex, DMatrix, DVector};
use sdu_model::UnitParams;
use sdu_sim::linear::{LinearModel, linearise};
use sdu_sim::{Concept, Form, FrameKind};
use serde::Serialize;
use std::f64::consts::PI;

/// Why a frequency analysis could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FrequencyError {
    /// The model could not be built or linearised.
    #[error(transparent)]
    Model(#[from] sdu_sim::SimError),
    /// The vehicle twin could not be built or linearised.
    #[error(transparent)]
    Vehicle(#[from] sdu_sim::vehicle::VehicleError),
    /// The software-in-the-loop run failed.
    #[error(transparent)]
    Sil(#[from] sdu_sil::SilError),
    /// `jω·I − A` is singular at this frequency (a mode without damping exactly there).
    #[error("the model has an undamped mode at {0} Hz: the response is unbounded there")]
    Singular(f64),
    /// The modes could not be found: the linear model holds a value that is not a finite
    /// number, or its eigenvalue iteration did not converge within its limit (a degenerate
    /// model, e.g. a mass of 1e-300 kg beside a stiff spring: the time scales are too far
    /// apart for the arithmetic).
    #[error(
        "the linear model's modes could not be found ({0}): the parameters make a degenerate model (a mass, stiffness or length far from the unit's; check the --set and --config values)"
    )]
    Modes(&'static str),
}

/// The most QR sweeps of the eigenvalue solve (nalgebra's Schur decomposition; its default
/// is no limit). Assumed: a few hundred per eigenvalue converge any well-posed model of
/// this size (the 44-state vehicle converges in under 200 in total); 100 000 bounds the
/// solve of a degenerate one to well under a second.
pub const MAX_SCHUR_ITERATIONS: usize = 100_000;

/// One mode of the linear model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Mode {
    /// Undamped natural frequency `|λ|/2π` \[Hz\].
    pub natural_frequency_hz: f64,
    /// Damping ratio `−Re λ/|λ|` (1 for a real eigenvalue).
    pub damping_ratio: f64,
    /// Damped frequency `|Im λ|/2π` \[Hz\] (0 for a real eigenvalue).
    pub damped_frequency_hz: f64,
    /// The eigenvalue's real part \[1/s\].
    pub real_per_s: f64,
    /// Its imaginary part (≥ 0: one per conjugate pair) \[rad/s\].
    pub imag_rad_s: f64,
    /// The degree of freedom holding most of the mode's kinetic energy (`heave`, `pitch`,
    /// `roll`, `wheel hop`, …), where the model names its degrees of freedom.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<&'static str>,
}

/// The response of one output at one frequency.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Response {
    /// |H| (per metre of floor height, in the output's unit).
    pub magnitude: f64,
    /// arg H \[deg\], in (−180, 180].
    pub phase_deg: f64,
}

/// The degrees of freedom of the body and the wheels (see [`Linear::modes`]'s labels).
const VERTICAL_DOFS: [&str; 4] = ["heave", "pitch", "roll", "wheel hop"];

/// A linearised quarter car, ready for the frequency domain.
#[derive(Clone, Debug)]
pub struct Linear {
    model: LinearModel,
    a: DMatrix<f64>,
}

impl Linear {
    /// Linearise `concept` in `form` on `frame` for the unit `p`.
    pub fn of(
        p: &UnitParams,
        concept: Concept,
        form: Form,
        frame: FrameKind,
    ) -> Result<Self, FrequencyError> {
        Ok(Self::from_model(linearise(p, concept, form, frame)?))
    }

    /// Linearise the passive vehicle twin (`sdu_sim::vehicle::linear`) with `suspension`,
    /// driven by the floor `pattern` (FL, FR, RL, RR), with the outputs at `corner`.
    pub fn of_vehicle(
        p: &sdu_sim::vehicle::VehicleTwinParams,
        suspension: sdu_sim::vehicle::Suspension,
        pattern: [f64; 4],
        corner: sdu_sim::vehicle::Corner,
    ) -> Result<Self, FrequencyError> {
        Ok(Self::from_model(sdu_sim::vehicle::linear::linearise(
            p, suspension, pattern, corner,
        )?))
    }

    /// A linear model made elsewhere.
    pub fn from_model(model: LinearModel) -> Self {
        let a = DMatrix::from_row_slice(model.n, model.n, &model.a);
        Self { model, a }
    }

    /// The name of the mode of eigenvalue `l` (see [`Mode::label`]): its eigenvector by
    /// inverse iteration (two solves of `(A − μ·I)·x = x` with `μ` a hair off `l`), then the
    /// degree of freedom with the largest kinetic energy.
    fn label(&self, l: Complex<f64>) -> Option<&'static str> {
        let dofs = &self.model.dofs;
        if dofs.is_empty() {
            return None;
        }
        let n = self.model.n;
        let mu = l * (1.0 + 1e-9) + Complex::new(1e-12, 0.0);
        let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            let diag = if i == j { mu } else { Complex::new(0.0, 0.0) };
            Complex::new(self.a[(i, j)], 0.0) - diag
        });
        let lu = m.lu();
        let mut x = DVector::<Complex<f64>>::from_element(n, Complex::new(1.0, 0.0));
        for _ in 0..2 {
            x = lu.solve(&x)?;
            let norm = x.norm();
            if !(norm.is_finite() && norm > 0.0) {
                return None;
            }
            x /= Complex::new(norm, 0.0);
        }
        let mut energy: Vec<(&'static str, f64)> = Vec::new();
        for d in dofs {
            let e = d.weight * x[d.state].norm_sqr() * if d.velocity { 1.0 } else { l.norm_sqr() };
            match energy.iter_mut().find(|(label, _)| *label == d.label) {
                Some((_, sum)) => *sum += e,
                None => energy.push((d.label, e)),
            }
        }
        // A body or wheel motion names the mode when those hold a quarter of its energy or
        // more (assumed: a roll mode that drags the vehicle sideways through the rollers is
        // still the roll mode to a suspension engineer); else the largest of the rest.
        let total: f64 = energy.iter().map(|e| e.1).sum();
        let vertical = |l: &str| VERTICAL_DOFS.contains(&l);
        let best = |v: bool| {
            energy
                .iter()
                .filter(|e| vertical(e.0) == v)
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .copied()
        };
        let v_sum: f64 = energy.iter().filter(|e| vertical(e.0)).map(|e| e.1).sum();
        match best(true) {
            Some((label, _)) if v_sum >= 0.25 * total => Some(label),
            _ => best(false).or(best(true)).map(|e| e.0),
        }
    }

    /// The linear model (A, B, C, D).
    pub fn model(&self) -> &LinearModel {
        &self.model
    }

    /// The outputs' names, in [`Linear::response`] order.
    pub fn output_names(&self) -> Vec<&'static str> {
        self.model.outputs.iter().map(|o| o.name).collect()
    }

    /// The modes, by natural frequency (one per conjugate pair; real eigenvalues included;
    /// a zero eigenvalue — a neutral state such as a gas mass held constant — is left out).
    pub fn modes(&self) -> Result<Vec<Mode>, FrequencyError> {
        if !self.a.iter().all(|v| v.is_finite()) {
            return Err(FrequencyError::Modes(
                "a state matrix entry is not a finite number",
            ));
        }
        let ev =
            nalgebra::linalg::Schur::try_new(self.a.clone(), f64::EPSILON, MAX_SCHUR_ITERATIONS)
                .ok_or(FrequencyError::Modes(
                    "the eigenvalue iteration did not converge",
                ))?
                .complex_eigenvalues();
        let scale = self.a.norm().max(1.0);
        let mut out: Vec<Mode> = ev
            .iter()
            .filter(|l| l.im >= 0.0 && l.norm() > 1e-9 * scale)
            .map(|l| {
                let w = l.norm();
                Mode {
                    natural_frequency_hz: w / (2.0 * PI),
                    damping_ratio: -l.re / w,
                    damped_frequency_hz: l.im.abs() / (2.0 * PI),
                    real_per_s: l.re,
                    imag_rad_s: l.im,
                    label: self.label(*l),
                }
            })
            .collect();
        out.sort_by(|x, y| x.natural_frequency_hz.total_cmp(&y.natural_frequency_hz));
        Ok(out)
    }

    /// The complex response of every output at `f_hz`, per unit floor height.
    pub fn response_complex(&self, f_hz: f64) -> Result<Vec<Complex<f64>>, FrequencyError> {
        let n = self.model.n;
        let w = 2.0 * PI * f_hz;
        let jw = Complex::new(0.0, w);
        let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            let diag = if i == j { jw } else { Complex::new(0.0, 0.0) };
            diag - Complex::new(self.a[(i, j)], 0.0)
        });
        let [bz, bv, ba] = &self.model.b;
        let b = DVector::<Complex<f64>>::from_fn(n, |i, _| {
            Complex::new(bz[i] - w * w * ba[i], w * bv[i])
        });
        let x = m.lu().solve(&b).ok_or(FrequencyError::Singular(f_hz))?;
        Ok(self
            .model
            .outputs
            .iter()
            .map(|o| {
                let cx: Complex<f64> = o.c.iter().zip(x.iter()).map(|(c, xi)| xi * *c).sum();
                cx + Complex::new(o.d[0] - w * w * o.d[2], w * o.d[1])
            })
            .collect())
    }

    /// Magnitude and phase of every output at `f_hz`.
    pub fn response(&self, f_hz: f64) -> Result<Vec<Response>, FrequencyError> {
        Ok(self
            .response_complex(f_hz)?
            .into_iter()
            .map(|h| Response {
                magnitude: h.norm(),
                phase_deg: h.arg().to_degrees(),
            })
            .collect())
    }
}

/// `points` frequencies spaced logarithmically from `f_min_hz` to `f_max_hz`, both included.
pub fn log_frequencies(f_min_hz: f64, f_max_hz: f64, points: usize) -> Vec<f64> {
    match points {
        0 => Vec::new(),
        1 => vec![f_min_hz],
        _ => {
            let (a, b) = (f_min_hz.ln(), f_max_hz.ln());
            (0..points)
                .map(|k| (a + (b - a) * k as f64 / (points - 1) as f64).exp())
                .collect()
        }
    }
}

/// How a stepped sine is run (see [`stepped_sine`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SineOptions {
    /// Simulated time before the analysed cycles: the transient's decay \[s\].
    pub settle_s: f64,
    /// Whole cycles analysed at the end of the run.
    pub cycles: u32,
    /// Samples per cycle (the analysis and the output grid).
    pub samples_per_cycle: u32,
    /// Travel speed \[m/s\]; the floor's wavelength is `speed / f`.
    pub speed_m_s: f64,
    /// Integrator relative tolerance.
    pub rtol: f64,
}

impl Default for SineOptions {
    /// 6 s to settle (assumed: the slowest lightly damped mode of a unit, ζ ≈ 0.13 at
    /// 2 Hz, decays to e⁻⁹ in 6 s), 10 cycles of 64 samples at 1 m/s, rtol 1e-8.
    fn default() -> Self {
        Self {
            settle_s: 6.0,
            cycles: 10,
            samples_per_cycle: 64,
            speed_m_s: 1.0,
            rtol: 1e-8,
        }
    }
}

/// One output's steady response to a sine floor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Harmonic {
    /// First harmonic per unit floor height (the floor's own first harmonic).
    #[serde(skip)]
    pub h1: Complex<f64>,
    /// |h1|.
    pub magnitude: f64,
    /// arg h1 \[deg\].
    pub phase_deg: f64,
    /// Harmonics 2–5 against the first, `√Σ|X_k|²/|X_1|` \[-\].
    pub distortion: f64,
}

/// The nonlinear model under a sine floor of `amplitude_m` at `f_hz` (a stepped sine, one
/// frequency): simulated until the transient has decayed, then the first harmonic of every
/// output over whole cycles against the floor's (a DFT at the drive frequency), and the
/// distortion from harmonics 2–5. For a linear model it is the linearisation's `H`.
pub fn stepped_sine(
    p: &UnitParams,
    concept: Concept,
    form: Form,
    frame: FrameKind,
    amplitude_m: f64,
    f_hz: f64,
    o: &SineOptions,
) -> Result<Vec<Harmonic>, FrequencyError> {
    let period = 1.0 / f_hz;
    let duration = o.settle_s + f64::from(o.cycles) * period;
    let spec = sdu_sim::RunSpec {
        road: sdu_sim::RoadSpec::Sine(Some(amplitude_m), Some(o.speed_m_s / f_hz)),
        speed_m_s: o.speed_m_s,
        duration_s: duration,
        sample_rate_hz: f64::from(o.samples_per_cycle) * f_hz,
        tol: sdu_ode::Tolerances {
            rtol: o.rtol,
            atol: o.rtol * 1e-3,
        },
        ..sdu_sim::RunSpec::thesis_bump(concept, form, frame)
    };
    let run = sdu_sim::simulate(p, &spec)?;
    let n = (o.cycles * o.samples_per_cycle) as usize;
    let col = |name: &str| -> &[f64] {
        let c = run.series.column(name).unwrap_or(&[]);
        &c[c.len().saturating_sub(n)..]
    };
    let mut names = vec!["body_a_m_s2", "stroke_m"];
    if frame == FrameKind::TwoDof {
        names.push("contact_force_n");
    }
    let outputs: Vec<&[f64]> = names.into_iter().map(col).collect();
    Ok(harmonics(f_hz, col("time_s"), col("floor_z_m"), &outputs))
}

/// The first harmonic of each of `outputs` against the floor's, and its distortion, from
/// samples at times `t` over whole cycles of `f_hz` (a DFT at the drive frequency and at
/// its harmonics 2–5).
fn harmonics(f_hz: f64, t: &[f64], floor: &[f64], outputs: &[&[f64]]) -> Vec<Harmonic> {
    let dft = |y: &[f64], m: f64| -> Complex<f64> {
        y.iter()
            .zip(t)
            .map(|(v, tk)| Complex::from_polar(*v, -m * 2.0 * PI * f_hz * tk))
            .sum()
    };
    let floor = dft(floor, 1.0);
    outputs
        .iter()
        .map(|y| {
            let x1 = dft(y, 1.0);
            let rest: f64 = (2..=5).map(|m| dft(y, f64::from(m)).norm_sqr()).sum();
            let h1 = x1 / floor;
            Harmonic {
                h1,
                magnitude: h1.norm(),
                phase_deg: h1.arg().to_degrees(),
                distortion: rest.sqrt() / x1.norm(),
            }
        })
        .collect()
}

/// The stepped sine of the vehicle with its controller in the loop (one frequency): the
/// software-in-the-loop rig of `setup` (its damping law, its sensors and actuators) with
/// `suspension`, on a shaker of `amplitude_m` at `f_hz` under `corner`
/// ([`sdu_sil::shaker`]); after `o.settle_s`, `o.cycles` whole cycles sampled at the
/// controller's tick. Outputs at that corner, as [`Linear::of_vehicle`]'s first three: body
/// acceleration, stroke, dynamic contact force (per unit floor height). Also the names of
/// the faults the controller raised (a run with faults is not a clean measurement).
/// `o.samples_per_cycle` and `o.speed_m_s` do not apply (the tick sets the sampling, the
/// vehicle stands).
pub fn stepped_sine_in_loop(
    setup: &sdu_sil::SilSetup,
    suspension: sdu_sim::vehicle::Suspension,
    corner: sdu_sim::vehicle::Corner,
    amplitude_m: f64,
    f_hz: f64,
    o: &SineOptions,
) -> Result<(Vec<Harmonic>, Vec<&'static str>), FrequencyError> {
    let analysed_s = f64::from(o.cycles) / f_hz;
    let rec = sdu_sil::shaker::shaker_run(
        setup,
        suspension,
        corner,
        amplitude_m,
        f_hz,
        o.settle_s,
        o.settle_s + analysed_s,
    )?;
    // Whole cycles at the tick: the last round(cycles/(f·dt)) samples.
    let dt = setup.control.rates.tick_period_s;
    let n = ((analysed_s / dt).round() as usize).min(rec.time_s.len());
    let tail = |v: &[f64]| -> Vec<f64> { v[v.len() - n..].to_vec() };
    let force = tail(&rec.contact_force_n);
    let mean = force.iter().sum::<f64>() / n.max(1) as f64;
    let force: Vec<f64> = force.iter().map(|f| f - mean).collect();
    let h = harmonics(
        f_hz,
        &tail(&rec.time_s),
        &tail(&rec.floor_z_m),
        &[&tail(&rec.body_az_m_s2), &tail(&rec.stroke_m), &force],
    );
    Ok((h, rec.faults))
}
