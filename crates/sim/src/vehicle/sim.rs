//! The integration loop of the full-vehicle twin: DOPRI5 (or DOP853) through
//! [`crate::method::Solver`], contact and end-stop events located and recorded, inputs changed
//! between segments.
//!
//! ```text
//! let mut sim = VehicleSim::new(model, VehicleSimOptions::default())?;
//! loop {                                    // e.g. every controller tick
//!     let s = sim.signals();                // sensors from the plant
//!     let mut u = sim.inputs();
//!     u.motor_torque_cmd_n_m = …;           // actuators from the controller
//!     sim.set_inputs(&u)?;
//!     sim.advance_to(sim.time_s() + 1e-3)?; // plant runs with the inputs held
//! }
//! ```
//!
//! The loop allocates nothing except when an event is recorded (capacity reserved at setup).

use super::model::{VehicleEnergy, VehicleInputs, VehicleModel, VehicleSignals};
use super::{Corner, STATE_LEN, VehicleError, VehicleState};
use crate::method::{Method, Solver};
use crate::simulate::SolverStats;
use sdu_ode::{Control, Dopri5Options, StopReason, Tolerances};
use serde::Serialize;

/// Integrator settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleSimOptions {
    /// Method (default DOPRI5).
    pub method: Method,
    /// Tolerances (default rtol 1e-7, atol 1e-9).
    pub tol: Tolerances,
    /// Step-size cap \[s\] (default 5 ms; use [`crate::vehicle::Floor::step_cap_s`] to resolve
    /// short floor features at speed).
    pub h_max_s: f64,
    /// Most events recorded before the run is declared chattering.
    pub max_events: usize,
}

impl Default for VehicleSimOptions {
    fn default() -> Self {
        Self {
            method: Method::Dopri5,
            tol: Tolerances {
                rtol: 1e-7,
                atol: 1e-9,
            },
            h_max_s: 5e-3,
            max_events: 100_000,
        }
    }
}

/// What a located event was.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VehicleEventKind {
    /// The wheel lost contact with the floor.
    ContactLost,
    /// The wheel touched down.
    WheelLanded,
    /// The strut reached an end stop.
    EndStopContact,
    /// The strut left an end stop.
    EndStopReleased,
}

/// A located event.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct VehicleEvent {
    /// Time \[s\].
    pub t_s: f64,
    /// Corner.
    pub corner: Corner,
    /// What happened.
    pub kind: VehicleEventKind,
}

/// The vehicle twin with its integrator and current state.
pub struct VehicleSim<'a> {
    model: VehicleModel<'a>,
    solver: Solver<STATE_LEN>,
    options: VehicleSimOptions,
    t_s: f64,
    y: VehicleState,
    events: Vec<VehicleEvent>,
    stats: SolverStats,
    /// The first step of the next segment: the integrator's restart step of the last one (each
    /// segment would otherwise choose its step afresh, costing an evaluation and, at a
    /// tick's length, a rejected step in three; docs/benchmarks.md).
    h_next_s: Option<f64>,
}

impl<'a> VehicleSim<'a> {
    /// Start at rest in static equilibrium at the origin, t = 0.
    pub fn new(model: VehicleModel<'a>, options: VehicleSimOptions) -> Result<Self, VehicleError> {
        let y0 = model.initial_state();
        Self::with_state(model, options, 0.0, y0)
    }

    /// Start from state `y0` at time `t0_s` (e.g. [`VehicleModel::initial_state_with`]).
    pub fn with_state(
        model: VehicleModel<'a>,
        options: VehicleSimOptions,
        t0_s: f64,
        y0: VehicleState,
    ) -> Result<Self, VehicleError> {
        let o = Self::solver_options(&options);
        o.validate()
            .map_err(|e| VehicleError::Run(format!("invalid integrator options: {e}")))?;
        if !t0_s.is_finite() || y0.iter().any(|v| !v.is_finite()) {
            return Err(VehicleError::Run(
                "the start time and state must be finite".into(),
            ));
        }
        Ok(Self {
            model,
            solver: Solver::new(options.method, o),
            options,
            t_s: t0_s,
            y: y0,
            events: Vec::with_capacity(256),
            stats: SolverStats::default(),
            h_next_s: None,
        })
    }

    fn solver_options(o: &VehicleSimOptions) -> Dopri5Options {
        Dopri5Options {
            tol: o.tol,
            h_max_s: o.h_max_s,
            ..Dopri5Options::default()
        }
    }

    /// Current time \[s\].
    pub fn time_s(&self) -> f64 {
        self.t_s
    }
    /// Current state.
    pub fn state(&self) -> &VehicleState {
        &self.y
    }
    /// The model.
    pub fn model(&self) -> &VehicleModel<'a> {
        &self.model
    }
    /// The model, mutable (between segments).
    pub fn model_mut(&mut self) -> &mut VehicleModel<'a> {
        &mut self.model
    }
    /// The current inputs.
    pub fn inputs(&self) -> VehicleInputs {
        self.model.inputs()
    }
    /// Set the inputs for the next segments.
    pub fn set_inputs(&mut self, inputs: &VehicleInputs) -> Result<(), VehicleError> {
        self.model.set_inputs(inputs)
    }
    /// Signals at the current time.
    pub fn signals(&self) -> VehicleSignals {
        self.model.signals(self.t_s, &self.y)
    }
    /// Mechanical energy at the current time.
    pub fn energy(&self) -> VehicleEnergy {
        self.model.energy(self.t_s, &self.y)
    }
    /// Events located so far.
    pub fn events(&self) -> &[VehicleEvent] {
        &self.events
    }
    /// Integrator work so far.
    pub fn stats(&self) -> SolverStats {
        self.stats
    }
    /// Change the step cap (e.g. before driving onto a short feature).
    pub fn set_step_cap_s(&mut self, h_max_s: f64) -> Result<(), VehicleError> {
        let mut o = self.options;
        o.h_max_s = h_max_s;
        Self::solver_options(&o)
            .validate()
            .map_err(|e| VehicleError::Run(format!("invalid step cap {h_max_s} s: {e}")))?;
        self.options = o;
        Ok(())
    }

    /// Integrate to `t_end_s` with the current inputs held.
    pub fn advance_to(&mut self, t_end_s: f64) -> Result<(), VehicleError> {
        self.run(t_end_s, None::<(f64, fn(&VehicleSignals))>)
    }

    /// Integrate to `t_end_s`, calling `f` with the signals at every `k·dt_s` in
    /// `(now, t_end_s]` (interpolated from the integrator's dense output).
    pub fn advance_to_sampled<F: FnMut(&VehicleSignals)>(
        &mut self,
        t_end_s: f64,
        dt_s: f64,
        f: F,
    ) -> Result<(), VehicleError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(VehicleError::Run(format!(
                "sample period must be finite and > 0 s, got {dt_s}"
            )));
        }
        self.run(t_end_s, Some((dt_s, f)))
    }

    fn run<F: FnMut(&VehicleSignals)>(
        &mut self,
        t_end_s: f64,
        mut sample: Option<(f64, F)>,
    ) -> Result<(), VehicleError> {
        if !t_end_s.is_finite() || t_end_s < self.t_s {
            return Err(VehicleError::Run(format!(
                "cannot advance from t = {} s to t = {t_end_s} s",
                self.t_s
            )));
        }
        if t_end_s == self.t_s {
            return Ok(());
        }
        self.solver.set_options(Dopri5Options {
            h_initial_s: self.h_next_s,
            ..Self::solver_options(&self.options)
        });
        // The model is constant over the segment: sample with a snapshot.
        let snapshot = sample.as_ref().map(|_| self.model.clone());
        let mut next_k: i64 = match &sample {
            Some((dt, _)) => (self.t_s / dt).floor() as i64 + 1,
            None => 0,
        };
        let Self {
            model,
            solver,
            options,
            t_s,
            y,
            events,
            stats,
            h_next_s,
        } = self;
        while *t_s < t_end_s {
            let sol = solver
                .solve(model, *t_s, y, t_end_s, |d| {
                    if let (Some((dt, f)), Some(m)) = (sample.as_mut(), snapshot.as_ref()) {
                        loop {
                            let tk = next_k as f64 * *dt;
                            if tk > d.t_end() || tk > t_end_s {
                                break;
                            }
                            let mut yk = [0.0; STATE_LEN];
                            d.eval(tk.max(d.t_start()), &mut yk);
                            f(&m.signals(tk, &yk));
                            next_k += 1;
                        }
                    }
                    Control::Continue
                })
                .map_err(|source| VehicleError::Ode { t_s: *t_s, source })?;
            let st = solver.stats();
            stats.rhs_evals += st.rhs_evals;
            stats.accepted_steps += st.accepted;
            stats.rejected_steps += st.rejected;
            *t_s = sol.t;
            *y = sol.y;
            let h = solver.restart_step();
            if h.is_finite() && h > 0.0 {
                *h_next_s = Some(h);
            }
            match sol.reason {
                StopReason::ReachedEnd | StopReason::ObserverStop => break,
                StopReason::Event { index, rising } => {
                    let corner = Corner::from_index(index % 4).unwrap_or(Corner::Fl);
                    let kind = match (index < 4, rising) {
                        (true, true) => VehicleEventKind::WheelLanded,
                        (true, false) => VehicleEventKind::ContactLost,
                        (false, true) => VehicleEventKind::EndStopReleased,
                        (false, false) => VehicleEventKind::EndStopContact,
                    };
                    events.push(VehicleEvent {
                        t_s: sol.t,
                        corner,
                        kind,
                    });
                    if events.len() > options.max_events {
                        return Err(VehicleError::TooManyEvents(options.max_events));
                    }
                }
            }
        }
        *t_s = t_end_s;
        // Grid points the last step's rounding left out.
        if let (Some((dt, f)), Some(m)) = (sample.as_mut(), snapshot.as_ref()) {
            while (next_k as f64 * *dt) <= t_end_s * (1.0 + 1e-12) {
                f(&m.signals(next_k as f64 * *dt, y));
                next_k += 1;
            }
        }
        Ok(())
    }
}
