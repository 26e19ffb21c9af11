//! The strut on the bench: the model driven by an imposed stroke, its internal states
//! (the oleo strut's gas pressure, a servo's current, …) integrated with `sdu-ode`'s fixed-step
//! RK4 (the integrator `sdu-sim` uses for fixed-rate co-simulation), sampled at given times.
//!
//! What the bench measures (`docs/identify.md`):
//! - force: the strut's dynamic force (total minus the static preload: the load cell is tared
//!   at the static position), + pushing apart, *including* the inertance term
//!   `inertance_kg · s̈` and clamped at the lowest force the strut can make
//!   ([`StrutForce::min_force_n`], the rebound chamber's cavitation), as the quarter-car frames
//!   do;
//! - gas pressure, gauge, where the concept has a gas volume.

use crate::programme::Kinematics;
use sdu_model::strut::{MAX_INTERNAL, Strut, StrutForce, StrutMotion};
use sdu_ode::{OdeSystem, Rk4};
use sdu_sim::concept::StrutModel;

/// The measured channels of a run, one value per sample time.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Strut force relative to the static preload \[N\] (+ pushing apart), inertance included.
    pub force_n: Vec<f64>,
    /// Gas pressure, gauge \[Pa\], where the model has one.
    pub gas_pressure_gauge_pa: Option<Vec<f64>>,
}

/// The motion a simulation follows: `at(i, t)` for `t` in the sample interval
/// `[times[i], times[i + 1]]` (the index lets a sampled motion interpolate without a search).
pub trait Motion {
    /// The kinematics at `t_s` inside sample interval `interval`.
    fn at(&self, interval: usize, t_s: f64) -> Kinematics;
}

impl Motion for crate::programme::Plan {
    fn at(&self, _interval: usize, t_s: f64) -> Kinematics {
        crate::programme::Plan::at(self, t_s)
    }
}

struct Rhs<'a, M: Motion> {
    model: &'a StrutModel,
    motion: &'a M,
    interval: usize,
}

fn motion_of(k: Kinematics) -> StrutMotion {
    StrutMotion {
        stroke_m: k.stroke_m,
        stroke_rate_m_s: k.stroke_rate_m_s,
    }
}

impl<M: Motion> OdeSystem<MAX_INTERNAL> for Rhs<'_, M> {
    fn rhs(&mut self, t: f64, y: &[f64; MAX_INTERNAL], dydt: &mut [f64; MAX_INTERNAL]) {
        let k = self.motion.at(self.interval, t);
        *dydt = [0.0; MAX_INTERNAL];
        let n = self.model.internal_len().min(MAX_INTERNAL);
        self.model.evaluate(motion_of(k), &y[..n], &mut dydt[..n]);
    }
}

/// The measured force of an evaluation at acceleration `acc`.
fn measured_force_n(f: &StrutForce, acc: f64) -> f64 {
    (f.force_n + f.inertance_kg * acc).max(f.min_force_n)
}

/// Why a simulation could not be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TwinError {
    /// The sample times are not strictly increasing (checked on loading data).
    #[error("sample times must be strictly increasing (sample {index})")]
    Times {
        /// Index of the offending sample.
        index: usize,
    },
    /// The model gave a non-finite force or state.
    #[error("the model's force or internal state became non-finite at t = {t_s} s")]
    NonFinite {
        /// Time \[s\].
        t_s: f64,
    },
}

/// Simulate `model` under `motion`, sampled at `times_s` (strictly increasing, the first at
/// the static equilibrium), with RK4 steps of at most `max_step_s` between samples.
pub fn simulate<M: Motion>(
    model: &StrutModel,
    motion: &M,
    times_s: &[f64],
    max_step_s: f64,
) -> Result<Trace, TwinError> {
    let n_int = model.internal_len().min(MAX_INTERNAL);
    let mut y = [0.0; MAX_INTERNAL];
    model.init_internal(&mut y[..n_int]);
    let has_gas = {
        let mut d = [0.0; MAX_INTERNAL];
        model
            .evaluate(StrutMotion::default(), &y[..n_int], &mut d[..n_int])
            .gas_pressure_gauge_pa
            .is_some()
    };
    let mut force = Vec::with_capacity(times_s.len());
    let mut gas = has_gas.then(|| Vec::with_capacity(times_s.len()));
    let mut rk = Rk4::<MAX_INTERNAL>::new();
    let mut sys = Rhs {
        model,
        motion,
        interval: 0,
    };
    let mut scratch = [0.0; MAX_INTERNAL];
    for (i, &t) in times_s.iter().enumerate() {
        if i > 0 {
            let t0 = times_s[i - 1];
            let span = t - t0;
            if span.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
                return Err(TwinError::Times { index: i });
            }
            sys.interval = i - 1;
            // Whole steps of equal length, none longer than max_step_s.
            let steps = (span / max_step_s).ceil().max(1.0);
            let h = span / steps;
            // `steps` is a whole number ≥ 1 (span / max_step_s rounded up).
            for k in 0..steps as u64 {
                rk.step(&mut sys, t0 + h * k as f64, &mut y, h);
            }
        }
        let k = motion.at(i.saturating_sub(1), t);
        let f = model.evaluate(motion_of(k), &y[..n_int], &mut scratch[..n_int]);
        let fm = measured_force_n(&f, k.stroke_acceleration_m_s2);
        if !fm.is_finite() || y.iter().any(|v| !v.is_finite()) {
            return Err(TwinError::NonFinite { t_s: t });
        }
        force.push(fm);
        if let Some(g) = gas.as_mut() {
            g.push(f.gas_pressure_gauge_pa.unwrap_or(f64::NAN));
        }
    }
    Ok(Trace {
        force_n: force,
        gas_pressure_gauge_pa: gas,
    })
}
