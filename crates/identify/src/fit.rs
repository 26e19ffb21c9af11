//! The identification: bounded nonlinear least squares (Levenberg–Marquardt, the
//! `levenberg-marquardt` crate) of a strut model's parameters against a bench record.
//!
//! ## The model under the measured stroke
//! The stroke column is smoothed and differentiated ([`crate::derivative`]) into stroke, rate
//! and acceleration at every sample; the model is simulated under that motion (linearly
//! interpolated between samples, one RK4 step per sample interval, [`crate::twin`]) and gives
//! the force and, where the model has a gas volume and the record a pressure column, the gas
//! pressure.
//!
//! ## Residuals and weighting
//! `r = [(F_model − F_meas)/σ_F ; (p_model − p_meas)/σ_p]`, every sample of each channel.
//! σ per channel is estimated, not assumed: a first fit weighs each channel by the RMS of its
//! measured signal (about its mean) so the two units meet on one scale; then σ_c is set to the
//! RMS of that fit's residuals in channel c and the fit is run again from there. At the end
//! each channel's weighted residuals have an RMS near 1: each channel weighs by its own noise.
//!
//! ## Bounds
//! Every fitted key keeps to its declared range (the key schema's, one declaration: the
//! parameter's own `#[param(range…)]`) through a logistic map: the optimiser moves `u ∈ ℝ`,
//! the model sees `x = lo + (hi − lo)·σ(u)`. A start on a bound is moved
//! [`START_MARGIN`] of the range inside (the map reaches a bound only at ±∞). A key with an
//! unbounded range is refused.
//!
//! ## Standard errors, correlation, identifiability
//! At the optimum the Jacobian `J` of the weighted residuals with respect to the parameters
//! themselves (central differences in x, one-sided at a bound — not through the map, whose
//! `∂x/∂u` vanishes at a bound) gives
//! `Cov = σ²·(JᵀJ)⁻¹` with `σ² = SSR/(n − p)`; standard errors are `√diag`, correlations
//! `Cov_ij/(se_i·se_j)`. The set is **not identifiable** when a parameter has no effect (its
//! column of J is zero), when `JᵀJ` with unit-scaled columns has a reciprocal condition
//! number below [`RCOND_MIN`], or when a pair's |correlation| exceeds [`CORRELATION_MAX`];
//! the report names the parameters. A parameter that ends on a bound is named too
//! ([`Identifiability::at_bound`]): the data push it out of its declared range. These standard errors assume independent residuals:
//! stroke noise, smoothed over the derivative window, makes neighbouring force residuals
//! correlated, which they do not account for (`docs/identify.md`).

use crate::data::BenchData;
use crate::derivative::{MIN_WINDOW, Sampled, kinematics};
use crate::programme::Kinematics;
use crate::twin::{TwinError, simulate};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra_lm::{DMatrix, DVector, Dyn, Owned};
use sdu_config::{Config, Kind, SweepKeys};
use sdu_sim::concept::StrutModel;
use sdu_sim::{Concept, Form};
use serde::Serialize;

/// Largest |correlation| of an identifiable pair (the brief's criterion: 0.99).
pub const CORRELATION_MAX: f64 = 0.99;

/// Smallest reciprocal condition number of the unit-scaled JᵀJ (assumed: 10⁻¹⁰ — with
/// double precision about 10⁶ ε; a smaller one leaves standard errors that mean nothing).
pub const RCOND_MIN: f64 = 1e-10;

/// Where a start on a bound is moved inside, as a fraction of the range (assumed: 0.1 %).
pub const START_MARGIN: f64 = 1e-3;

/// Step of the central-difference Jacobian in the optimiser's variable u (assumed: 10⁻⁶;
/// the simulation is smooth in its parameters and its rounding is ~10⁻¹⁵ relative).
pub const JACOBIAN_STEP: f64 = 1e-6;

/// Initial trust region of Levenberg–Marquardt, relative to |u| (assumed: 0.1 — steps of
/// about one unit of u at first, i.e. a factor e in a bound's tail).
pub const LM_STEP_BOUND: f64 = 0.1;

/// Default derivative window \[samples\] (assumed: 21, ±10 ms at 1 kHz).
pub const DEFAULT_WINDOW: usize = 21;

/// What to fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitSpec {
    /// The concept whose strut parameters are fitted.
    pub concept: Concept,
    /// Model form.
    pub form: Form,
    /// Keys to fit (`strut.<concept>.<name>`, real-valued).
    pub keys: Vec<String>,
    /// Derivative window \[samples\] (odd, ≥ [`MIN_WINDOW`]).
    pub window: usize,
}

/// A fit that cannot be set up (bad input) or run.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// No keys.
    #[error("no keys to fit: give at least one")]
    NoKeys,
    /// A key the schema does not have.
    #[error("`{key}`: no such key{}", suggestion.as_ref().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default())]
    UnknownKey {
        /// Key.
        key: String,
        /// Closest key.
        suggestion: Option<String>,
    },
    /// A key of another concept (or not a strut parameter).
    #[error("`{key}`: not a parameter of the {concept} strut (its keys start `strut.{concept}.`)")]
    OtherConcept {
        /// Key.
        key: String,
        /// Concept fitted.
        concept: String,
    },
    /// A key that is not a real number.
    #[error("`{key}`: is {kind}, not a real number; only real-valued keys can be fitted")]
    NotReal {
        /// Key.
        key: String,
        /// What it is.
        kind: &'static str,
    },
    /// A key given twice.
    #[error("`{key}`: given twice")]
    Duplicate {
        /// Key.
        key: String,
    },
    /// A key whose declared range is unbounded.
    #[error("`{key}`: its declared range {range} is unbounded; the fit maps a bounded range")]
    Unbounded {
        /// Key.
        key: String,
        /// Range as printed.
        range: String,
    },
    /// The derivative window.
    #[error("derivative window {window}: it must be odd and at least {MIN_WINDOW} samples")]
    Window {
        /// Given.
        window: usize,
    },
    /// Too few samples for this fit.
    #[error("{samples} samples; this fit needs at least {min} ({why})")]
    TooFewSamples {
        /// Samples.
        samples: usize,
        /// Minimum.
        min: usize,
        /// Why.
        why: String,
    },
    /// The configuration refused the keys or a trial value (boxed: a ConfigError is large
    /// and this error is returned through every evaluation).
    #[error(transparent)]
    Config(Box<sdu_config::ConfigError>),
    /// The model could not be built.
    #[error("strut model: {0}")]
    Model(sdu_model::ModelError),
    /// The simulation failed.
    #[error("simulation: {0}")]
    Twin(TwinError),
    /// The record's stroke is beyond the strut's travel (at the start values).
    #[error("the record's stroke_m: {0}")]
    Travel(crate::travel::TravelError),
    /// The model could not be evaluated at a trial point (a cross-key rule refused it, the
    /// simulation diverged).
    #[error("the fit stopped: at a trial point {message}")]
    Evaluation {
        /// What failed.
        message: String,
    },
}

// The variants above carry their cause in the message (`{0}`), not as a `source`: a chain
// printed in full (`{:#}`) would say it twice.
impl From<sdu_model::ModelError> for FitError {
    fn from(e: sdu_model::ModelError) -> Self {
        Self::Model(e)
    }
}

impl From<TwinError> for FitError {
    fn from(e: TwinError) -> Self {
        Self::Twin(e)
    }
}

impl From<sdu_config::ConfigError> for FitError {
    fn from(e: sdu_config::ConfigError) -> Self {
        FitError::Config(Box::new(e))
    }
}

/// One fitted parameter.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fitted {
    /// Key.
    pub key: String,
    /// Unit as declared.
    pub unit: &'static str,
    /// Start value (the configuration's, moved inside a bound if on one).
    pub start: f64,
    /// Fitted value.
    pub value: f64,
    /// Standard error (None where not identifiable).
    pub std_error: Option<f64>,
    /// Declared lower bound.
    pub lower: f64,
    /// Declared upper bound.
    pub upper: f64,
    /// Within 10⁻⁶ of the range of a bound (the standard error is then not meaningful).
    pub at_bound: bool,
}

/// Residual statistics of one channel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Channel {
    /// Column name.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Samples.
    pub samples: usize,
    /// RMS of the residual at the start values.
    pub rms_start: f64,
    /// RMS of the residual at the fitted values.
    pub rms_fit: f64,
    /// σ used for its weight (the RMS of the first fit's residuals).
    pub sigma: f64,
}

/// Identifiability verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Identifiability {
    /// True when every parameter is identifiable (the statistics: effect, conditioning,
    /// correlation); see also [`Identifiability::at_bound`].
    pub identifiable: bool,
    /// Parameters with no effect on the data.
    pub no_effect: Vec<String>,
    /// Pairs with |correlation| > [`CORRELATION_MAX`]: (a, b, correlation).
    pub correlated: Vec<(String, String, f64)>,
    /// Parameters in the (near-)null direction of JᵀJ, when it is (near-)singular.
    pub singular: Vec<String>,
    /// Reciprocal condition number of the unit-scaled JᵀJ.
    pub reciprocal_condition: f64,
    /// Parameters that ended on a bound of their declared range: the data push them out of
    /// it (or the start was in another valley); their standard errors do not hold.
    pub at_bound: Vec<String>,
}

impl Identifiability {
    /// The parameters named in the verdict, each once, in order.
    pub fn named(&self) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        let all = self
            .no_effect
            .iter()
            .chain(self.at_bound.iter())
            .chain(self.singular.iter())
            .chain(self.correlated.iter().flat_map(|(a, b, _)| [a, b]));
        for k in all {
            if !v.contains(k) {
                v.push(k.clone());
            }
        }
        v
    }
}

/// The fit's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitReport {
    /// Concept.
    pub concept: Concept,
    /// Form.
    pub form: Form,
    /// Parameters.
    pub parameters: Vec<Fitted>,
    /// Correlation matrix (in parameter order); None where JᵀJ is singular.
    pub correlation: Option<Vec<Vec<f64>>>,
    /// Channels.
    pub channels: Vec<Channel>,
    /// Identifiability.
    pub identifiability: Identifiability,
    /// Levenberg–Marquardt iterations (Jacobian evaluations), both passes.
    pub iterations: usize,
    /// Residual evaluations, both passes.
    pub evaluations: usize,
    /// Why the last pass stopped.
    pub termination: String,
    /// Whether the optimiser reports convergence.
    pub converged: bool,
    /// Residuals n.
    pub residuals: usize,
    /// σ² = SSR/(n − p) of the weighted residuals.
    pub sigma2: f64,
    /// Derivative window \[samples\].
    pub window: usize,
    /// Remarks (a pressure column the model cannot use, …).
    pub notes: Vec<String>,
    /// Time, measured and fitted traces (for plots).
    #[serde(skip)]
    pub traces: Traces,
}

/// Measured and fitted channels over time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Traces {
    /// Time \[s\].
    pub time_s: Vec<f64>,
    /// Measured force \[N\].
    pub force_measured_n: Vec<f64>,
    /// Fitted force \[N\].
    pub force_fitted_n: Vec<f64>,
    /// Measured gas pressure, gauge \[Pa\] (when fitted).
    pub pressure_measured_pa: Option<Vec<f64>>,
    /// Fitted gas pressure, gauge \[Pa\].
    pub pressure_fitted_pa: Option<Vec<f64>>,
}

#[derive(Clone, Copy, Debug)]
struct Bound {
    lo: f64,
    hi: f64,
    range: sdu_config::Range,
}

impl Bound {
    fn x(&self, u: f64) -> f64 {
        let s = 1.0 / (1.0 + (-u).exp());
        let x = self.lo + (self.hi - self.lo) * s;
        // Rounding at |u| ≫ 1 can land on an excluded bound: step just inside.
        if self.range.contains(x) {
            x
        } else if x <= self.lo {
            self.lo + (self.hi - self.lo) * 1e-12
        } else {
            self.hi - (self.hi - self.lo) * 1e-12
        }
    }
    fn u(&self, x: f64) -> f64 {
        let span = self.hi - self.lo;
        let q = (x - self.lo) / span;
        // On (or within rounding of) a bound: START_MARGIN inside; elsewhere as it is.
        let q = if q < 1e-9 {
            START_MARGIN
        } else if q > 1.0 - 1e-9 {
            1.0 - START_MARGIN
        } else {
            q
        };
        (q / (1.0 - q)).ln()
    }
}

/// The resolved parameter set of a fit.
struct Setup {
    keys: SweepKeys,
    names: Vec<String>,
    units: Vec<&'static str>,
    bounds: Vec<Bound>,
}

fn resolve(cfg: &Config, spec: &FitSpec) -> Result<Setup, FitError> {
    if spec.keys.is_empty() {
        return Err(FitError::NoKeys);
    }
    let prefix = format!("strut.{}.", spec.concept.name());
    let mut names: Vec<String> = Vec::new();
    let mut units = Vec::new();
    let mut bounds = Vec::new();
    for k in &spec.keys {
        let k = k.trim();
        let Some(info) = sdu_config::keys::find(k) else {
            return Err(FitError::UnknownKey {
                key: k.to_string(),
                suggestion: sdu_config::keys::suggest(k).map(str::to_string),
            });
        };
        if !k.starts_with(&prefix) {
            return Err(FitError::OtherConcept {
                key: k.to_string(),
                concept: spec.concept.name().to_string(),
            });
        }
        if info.leaf.kind != Kind::Real {
            return Err(FitError::NotReal {
                key: k.to_string(),
                kind: info.leaf.kind.expected(),
            });
        }
        if names.iter().any(|n| n == k) {
            return Err(FitError::Duplicate { key: k.to_string() });
        }
        let r = info.leaf.range;
        if !(r.min.is_finite() && r.max.is_finite() && r.max > r.min) {
            return Err(FitError::Unbounded {
                key: k.to_string(),
                range: info.leaf.allowed().to_string(),
            });
        }
        names.push(k.to_string());
        units.push(info.leaf.unit);
        bounds.push(Bound {
            lo: r.min,
            hi: r.max,
            range: r,
        });
    }
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let keys = cfg.sweep_keys(&refs)?;
    Ok(Setup {
        keys,
        names,
        units,
        bounds,
    })
}

/// Everything a residual evaluation needs.
struct Ctx<'a> {
    cfg: &'a Config,
    spec: &'a FitSpec,
    setup: &'a Setup,
    times: &'a [f64],
    motion: Vec<Kinematics>,
    force: &'a [f64],
    pressure: Option<&'a [f64]>,
}

struct Channels {
    force: Vec<f64>,
    pressure: Option<Vec<f64>>,
}

impl Ctx<'_> {
    fn x_of(&self, u: &DVector<f64>) -> Vec<f64> {
        u.iter()
            .zip(&self.setup.bounds)
            .map(|(&u, b)| b.x(u))
            .collect()
    }

    fn model_at(&self, x: &[f64]) -> Result<Channels, FitError> {
        let p = self.cfg.swept(&self.setup.keys, x)?;
        let model = StrutModel::build(self.spec.concept, self.spec.form, &p.unit)?;
        let sampled = Sampled {
            times_s: self.times,
            at: &self.motion,
        };
        let tr = simulate(&model, &sampled, self.times, f64::INFINITY)?;
        Ok(Channels {
            force: tr.force_n,
            pressure: if self.pressure.is_some() {
                tr.gas_pressure_gauge_pa
            } else {
                None
            },
        })
    }

    fn weighted(&self, c: &Channels, sigma: (f64, f64)) -> Option<DVector<f64>> {
        let np = self.pressure.map_or(0, <[f64]>::len);
        let mut r = DVector::zeros(self.force.len() + np);
        for (i, (m, d)) in c.force.iter().zip(self.force).enumerate() {
            r[i] = (m - d) / sigma.0;
        }
        if let (Some(pm), Some(pd)) = (&c.pressure, self.pressure) {
            let off = self.force.len();
            for (i, (m, d)) in pm.iter().zip(pd).enumerate() {
                r[off + i] = (m - d) / sigma.1;
            }
        }
        r.iter().all(|v| v.is_finite()).then_some(r)
    }
}

struct Problem<'a> {
    ctx: &'a Ctx<'a>,
    u: DVector<f64>,
    sigma: (f64, f64),
    jacobians: std::cell::Cell<usize>,
    failure: std::cell::RefCell<Option<String>>,
}

impl Problem<'_> {
    fn residuals_at(&self, u: &DVector<f64>) -> Option<DVector<f64>> {
        match self.ctx.model_at(&self.ctx.x_of(u)) {
            Ok(c) => self.ctx.weighted(&c, self.sigma),
            Err(e) => {
                *self.failure.borrow_mut() = Some(e.to_string());
                None
            }
        }
    }

    fn jacobian_at(&self, u: &DVector<f64>) -> Option<DMatrix<f64>> {
        let p = u.len();
        let mut cols = Vec::with_capacity(p);
        for j in 0..p {
            let mut up = u.clone();
            let mut dn = u.clone();
            up[j] += JACOBIAN_STEP;
            dn[j] -= JACOBIAN_STEP;
            let (a, b) = (self.residuals_at(&up)?, self.residuals_at(&dn)?);
            cols.push((a - b) / (2.0 * JACOBIAN_STEP));
        }
        Some(DMatrix::from_columns(&cols))
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.u.copy_from(x);
    }
    fn params(&self) -> DVector<f64> {
        self.u.clone()
    }
    fn residuals(&self) -> Option<DVector<f64>> {
        self.residuals_at(&self.u)
    }
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        self.jacobians.set(self.jacobians.get() + 1);
        self.jacobian_at(&self.u)
    }
}

/// Step of the Jacobian in x at the optimum, relative to |x| (assumed: 10⁻⁶, as
/// [`JACOBIAN_STEP`]); at least 10⁻⁹ of the range for a value at 0.
const X_STEP: f64 = 1e-6;

/// The Jacobian of the weighted residuals with respect to the parameters themselves at `x`:
/// central differences, one-sided where a step would leave the declared range (a value on
/// a bound still has its own column, not the map's vanishing ∂x/∂u).
fn jacobian_x(ctx: &Ctx<'_>, x: &[f64], sigma: (f64, f64)) -> Result<DMatrix<f64>, String> {
    let eval = |x: &[f64]| -> Result<DVector<f64>, String> {
        let c = ctx.model_at(x).map_err(|e| e.to_string())?;
        ctx.weighted(&c, sigma)
            .ok_or_else(|| "the residuals near the optimum are not finite".to_string())
    };
    let mut cols = Vec::with_capacity(x.len());
    for (j, b) in ctx.setup.bounds.iter().enumerate() {
        let h = X_STEP * x[j].abs().max(1e-3 * (b.hi - b.lo));
        let (mut up, mut dn) = (x.to_vec(), x.to_vec());
        up[j] += h;
        dn[j] -= h;
        let (hi_ok, lo_ok) = (b.range.contains(up[j]), b.range.contains(dn[j]));
        let col = match (lo_ok, hi_ok) {
            (true, true) => (eval(&up)? - eval(&dn)?) / (2.0 * h),
            (false, true) => (eval(&up)? - eval(x)?) / h,
            (true, false) => (eval(x)? - eval(&dn)?) / h,
            (false, false) => return Err(format!("{}: no room for a step", ctx.setup.names[j])),
        };
        cols.push(col);
    }
    Ok(DMatrix::from_columns(&cols))
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for x in v {
        s += x * x;
        n += 1;
    }
    if n == 0 { 0.0 } else { (s / n as f64).sqrt() }
}

fn rms_about_mean(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len().max(1) as f64;
    rms(v.iter().map(|x| x - m))
}

fn termination_text(t: &TerminationReason) -> String {
    match t {
        TerminationReason::User(s) => format!("the model could not be evaluated ({s})"),
        TerminationReason::Numerical(s) => format!("non-finite numbers in {s}"),
        TerminationReason::ResidualsZero => "the residuals are exactly zero".into(),
        TerminationReason::Orthogonal => {
            "converged: the residuals are orthogonal to the Jacobian (gtol)".into()
        }
        TerminationReason::Converged { ftol, xtol } => format!(
            "converged: {}",
            match (ftol, xtol) {
                (true, true) =>
                    "relative change of the sum of squares and of the parameters (ftol, xtol)",
                (true, false) => "relative change of the sum of squares (ftol)",
                _ => "relative change of the parameters (xtol)",
            }
        ),
        TerminationReason::NoImprovementPossible(s) => {
            format!("no further improvement possible at machine precision ({s})")
        }
        TerminationReason::LostPatience => "stopped: the evaluation limit was reached".into(),
        TerminationReason::NoParameters => "no parameters".into(),
        TerminationReason::NoResiduals => "no residuals".into(),
        TerminationReason::WrongDimensions(s) => format!("wrong dimensions ({s})"),
    }
}

/// Fit `spec.keys` of the strut in `cfg` (whose values are the start) to `data`.
pub fn fit(cfg: &Config, data: &BenchData, spec: &FitSpec) -> Result<FitReport, FitError> {
    let setup = resolve(cfg, spec)?;
    if spec.window.is_multiple_of(2) || spec.window < MIN_WINDOW {
        return Err(FitError::Window {
            window: spec.window,
        });
    }
    let p = setup.names.len();
    let n = data.len();
    let min = spec.window.max(p + 1).max(crate::data::MIN_SAMPLES);
    if n < min {
        return Err(FitError::TooFewSamples {
            samples: n,
            min,
            why: format!(
                "the derivative window of {} samples, more samples than the {p} parameters, and the stated minimum {}",
                spec.window,
                crate::data::MIN_SAMPLES
            ),
        });
    }
    let start_x: Vec<f64> = setup
        .names
        .iter()
        .zip(&setup.bounds)
        .map(|(k, b)| {
            let x = cfg.number(k).unwrap_or(b.lo);
            b.x(b.u(x))
        })
        .collect();
    let mut notes = Vec::new();
    let start_model = {
        let p0 = cfg.swept(&setup.keys, &start_x)?;
        // Before any integration: a stroke the strut cannot make (a record in km).
        crate::travel::check(spec.concept, &p0.unit, data.stroke_m.iter().copied())
            .map_err(FitError::Travel)?;
        StrutModel::build(spec.concept, spec.form, &p0.unit)?
    };
    let has_gas = {
        use sdu_model::strut::{MAX_INTERNAL, Strut, StrutMotion};
        let mut y = [0.0; MAX_INTERNAL];
        let k = start_model.internal_len().min(MAX_INTERNAL);
        start_model.init_internal(&mut y[..k]);
        let mut d = [0.0; MAX_INTERNAL];
        start_model
            .evaluate(StrutMotion::default(), &y[..k], &mut d[..k])
            .gas_pressure_gauge_pa
            .is_some()
    };
    let pressure = match (&data.gas_pressure_gauge_pa, has_gas) {
        (Some(p), true) => Some(p.as_slice()),
        (Some(_), false) => {
            notes.push(format!(
                "the record has a gas pressure column, but the {} {} model has no gas volume: force only",
                spec.concept.name(),
                spec.form.name()
            ));
            None
        }
        (None, _) => None,
    };
    let ctx = Ctx {
        cfg,
        spec,
        setup: &setup,
        times: &data.time_s,
        motion: kinematics(&data.time_s, &data.stroke_m, spec.window),
        force: &data.force_n,
        pressure,
    };
    let u0 = DVector::from_iterator(p, start_x.iter().zip(&setup.bounds).map(|(&x, b)| b.u(x)));
    let start = ctx.model_at(&start_x)?;
    let rms_start = (
        rms(start.force.iter().zip(ctx.force).map(|(a, b)| a - b)),
        match (&start.pressure, ctx.pressure) {
            (Some(a), Some(b)) => rms(a.iter().zip(b).map(|(a, b)| a - b)),
            _ => 0.0,
        },
    );
    let scale = |v: f64| if v > 0.0 { v } else { 1.0 };
    let sigma1 = (
        scale(rms_about_mean(ctx.force)),
        ctx.pressure.map_or(1.0, |p| scale(rms_about_mean(p))),
    );
    // Plain (unscaled) steps in u with a small initial trust region: in the logistic map's
    // tails ∂x/∂u is tiny, and a column-scaled trust region would let the first steps jump
    // to the far bound, where the map saturates and the fit sticks.
    let lm = LevenbergMarquardt::new()
        .with_scale_diag(false)
        .with_stepbound(LM_STEP_BOUND);
    let run = |u: DVector<f64>, sigma: (f64, f64)| {
        let prob = Problem {
            ctx: &ctx,
            u,
            sigma,
            jacobians: std::cell::Cell::new(0),
            failure: std::cell::RefCell::new(None),
        };
        let (prob, rep) = lm.minimize(prob);
        let failure = prob.failure.borrow().clone();
        (prob.u.clone(), prob.jacobians.get(), rep, failure)
    };
    let (u1, j1, rep1, fail1) = run(u0, sigma1);
    if let (TerminationReason::User(_), Some(f)) = (&rep1.termination, fail1) {
        return Err(FitError::Evaluation { message: f });
    }
    let first = ctx.model_at(&ctx.x_of(&u1))?;
    let floor = |r: f64, s: f64| if r > 1e-12 * s { r } else { 1e-12 * s };
    let sigma2 = (
        floor(
            rms(first.force.iter().zip(ctx.force).map(|(a, b)| a - b)),
            sigma1.0,
        ),
        match (&first.pressure, ctx.pressure) {
            (Some(a), Some(b)) => floor(rms(a.iter().zip(b).map(|(a, b)| a - b)), sigma1.1),
            _ => 1.0,
        },
    );
    let (u, j2, rep, fail2) = run(u1, sigma2);
    if let (TerminationReason::User(_), Some(f)) = (&rep.termination, fail2) {
        return Err(FitError::Evaluation { message: f });
    }
    let x = ctx.x_of(&u);
    let fin = ctx.model_at(&x)?;
    let r = ctx
        .weighted(&fin, sigma2)
        .ok_or_else(|| FitError::Evaluation {
            message: "the residuals at the optimum are not finite".into(),
        })?;
    let jx = jacobian_x(&ctx, &x, sigma2).map_err(|message| FitError::Evaluation { message })?;
    let nres = r.len();
    let ssr = r.norm_squared();
    let s2 = ssr / (nres.saturating_sub(p).max(1)) as f64;
    let stats = statistics(&jx, s2, &setup.names);
    let mut stats = stats;
    let parameters: Vec<Fitted> = (0..p)
        .map(|j| {
            let b = setup.bounds[j];
            let span = b.hi - b.lo;
            Fitted {
                key: setup.names[j].clone(),
                unit: setup.units[j],
                start: start_x[j],
                value: x[j],
                std_error: stats.std_errors.as_ref().map(|s| s[j]),
                lower: b.lo,
                upper: b.hi,
                at_bound: (x[j] - b.lo) < 1e-6 * span || (b.hi - x[j]) < 1e-6 * span,
            }
        })
        .collect();
    stats.verdict.at_bound = parameters
        .iter()
        .filter(|f| f.at_bound)
        .map(|f| f.key.clone())
        .collect();
    let mut channels = vec![Channel {
        name: crate::data::FORCE,
        unit: "N",
        samples: ctx.force.len(),
        rms_start: rms_start.0,
        rms_fit: rms(fin.force.iter().zip(ctx.force).map(|(a, b)| a - b)),
        sigma: sigma2.0,
    }];
    if let (Some(a), Some(b)) = (&fin.pressure, ctx.pressure) {
        channels.push(Channel {
            name: crate::data::GAS_PRESSURE,
            unit: "Pa",
            samples: b.len(),
            rms_start: rms_start.1,
            rms_fit: rms(a.iter().zip(b).map(|(a, b)| a - b)),
            sigma: sigma2.1,
        });
    }
    let traces = Traces {
        time_s: data.time_s.clone(),
        force_measured_n: data.force_n.clone(),
        force_fitted_n: fin.force.clone(),
        pressure_measured_pa: ctx.pressure.map(<[f64]>::to_vec),
        pressure_fitted_pa: fin.pressure.clone(),
    };
    Ok(FitReport {
        concept: spec.concept,
        form: spec.form,
        parameters,
        correlation: stats.correlation,
        channels,
        identifiability: stats.verdict,
        iterations: j1 + j2,
        evaluations: rep1.number_of_evaluations + rep.number_of_evaluations,
        termination: termination_text(&rep.termination),
        converged: rep.termination.was_successful(),
        residuals: nres,
        sigma2: s2,
        window: spec.window,
        notes,
        traces,
    })
}

struct Stats {
    std_errors: Option<Vec<f64>>,
    correlation: Option<Vec<Vec<f64>>>,
    verdict: Identifiability,
}

/// Standard errors, correlation and the identifiability verdict from the Jacobian `jx` of the
/// weighted residuals with respect to the parameters, and σ² (see the module docs).
fn statistics(jx: &DMatrix<f64>, s2: f64, names: &[String]) -> Stats {
    let p = jx.ncols();
    let norms: Vec<f64> = (0..p).map(|j| jx.column(j).norm()).collect();
    let max_norm = norms.iter().copied().fold(0.0_f64, f64::max);
    let no_effect: Vec<String> = (0..p)
        .filter(|&j| norms[j] <= 1e-12 * max_norm || !norms[j].is_finite())
        .map(|j| names[j].clone())
        .collect();
    let mut jn = jx.clone();
    for (j, &nj) in norms.iter().enumerate() {
        if nj > 0.0 {
            let mut c = jn.column_mut(j);
            c /= nj;
        }
    }
    let m = jn.transpose() * &jn;
    let eig = m.clone().symmetric_eigen();
    let (mut lmin, mut lmax, mut imin) = (f64::INFINITY, 0.0_f64, 0);
    for (i, &l) in eig.eigenvalues.iter().enumerate() {
        if l < lmin {
            lmin = l;
            imin = i;
        }
        lmax = lmax.max(l);
    }
    let rcond = if lmax > 0.0 {
        (lmin / lmax).max(0.0)
    } else {
        0.0
    };
    let singular_set = !no_effect.is_empty() || rcond < RCOND_MIN || rcond.is_nan();
    let singular: Vec<String> = if singular_set && no_effect.is_empty() {
        let v = eig.eigenvectors.column(imin);
        (0..p)
            .filter(|&j| v[j].abs() > 0.1)
            .map(|j| names[j].clone())
            .collect()
    } else {
        Vec::new()
    };
    let inv = if singular_set { None } else { m.try_inverse() };
    let (std_errors, correlation, correlated) = match inv {
        Some(mi) => {
            // Cov = s²·D⁻¹·M⁻¹·D⁻¹ with D = diag(norms).
            let se: Vec<f64> = (0..p)
                .map(|j| (s2 * mi[(j, j)]).sqrt() / norms[j])
                .collect();
            let corr: Vec<Vec<f64>> = (0..p)
                .map(|i| {
                    (0..p)
                        .map(|j| mi[(i, j)] / (mi[(i, i)] * mi[(j, j)]).sqrt())
                        .collect()
                })
                .collect();
            let mut pairs = Vec::new();
            for i in 0..p {
                for j in i + 1..p {
                    if corr[i][j].abs() > CORRELATION_MAX {
                        pairs.push((names[i].clone(), names[j].clone(), corr[i][j]));
                    }
                }
            }
            (Some(se), Some(corr), pairs)
        }
        None => (None, None, Vec::new()),
    };
    let identifiable = !singular_set && correlated.is_empty() && std_errors.is_some();
    let singular =
        if !identifiable && singular.is_empty() && no_effect.is_empty() && correlated.is_empty() {
            names.to_vec()
        } else {
            singular
        };
    Stats {
        std_errors,
        correlation,
        verdict: Identifiability {
            identifiable,
            no_effect,
            correlated,
            singular,
            reciprocal_condition: rcond,
            at_bound: Vec::new(),
        },
    }
}

/// The fitted keys as a TOML overlay that `--config` accepts (one table per key prefix).
pub fn overlay_toml(report: &FitReport, header: &str) -> String {
    let mut s = String::new();
    for line in header.lines() {
        s.push_str(&format!("# {line}\n"));
    }
    let mut tables: Vec<(&str, Vec<(&str, f64)>)> = Vec::new();
    for f in &report.parameters {
        let (t, name) = f.key.rsplit_once('.').unwrap_or(("", f.key.as_str()));
        match tables.iter_mut().find(|(x, _)| *x == t) {
            Some((_, v)) => v.push((name, f.value)),
            None => tables.push((t, vec![(name, f.value)])),
        }
    }
    for (t, kv) in tables {
        s.push_str(&format!("\n[{t}]\n"));
        for (k, v) in kv {
            // `{:?}` of an f64 is TOML float syntax (`0.62`, `40.0`, `1e-5`) and round-trips.
            s.push_str(&format!("{k} = {v:?}\n"));
        }
    }
    s
}
