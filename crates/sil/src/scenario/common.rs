//! What the scenarios share: the run loop with progress, the start-up script, the design
//! ratings, and small statistics.

use sdu_control::drive::Twist;
use sdu_design::inputs::DesignInputs;
use sdu_sim::vehicle::{Floor, InitialConditions, Suspension, VehicleEvent, VehicleEventKind};

use super::{Mode, Progress, ScenarioName};
use crate::SilError;
use crate::record::Trace;
use crate::rig::{FaultLog, Rig};
use crate::script::{Action, Scheduled};
use crate::setup::SilSetup;

/// Start button time \[s\]: homing (300 steps at 500 steps/s = 0.6 s) is done by then.
pub const T_START_S: f64 = 1.0;

/// Component ratings the scenarios check against (from the design inputs, one source).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ratings {
    /// Gearbox rated output torque \[N·m\] (App. R: 61.53).
    pub gearbox_rated_output_torque_n_m: f64,
    /// Gearbox service factor \[-\] (App. R: 1.8).
    pub gearbox_service_factor: f64,
    /// Gearbox rated input speed \[rpm\] (App. R: 3000).
    pub gearbox_input_speed_rpm: f64,
    /// VEC200 rated current \[A\] (Table Q.3: 70).
    pub controller_rated_current_a: f64,
    /// Valve medium pressure rating \[Pa gauge\] (App. T: 22 bar).
    pub valve_max_pressure_gauge_pa: f64,
}

impl Ratings {
    /// From the design inputs (`sdu_config::Config::design_inputs`).
    pub fn from_design(d: &DesignInputs) -> Self {
        Self {
            gearbox_rated_output_torque_n_m: d.gearbox.rated_output_torque_n_m,
            gearbox_service_factor: d.gearbox.service_factor,
            gearbox_input_speed_rpm: d.gearbox.input_speed_rpm,
            controller_rated_current_a: d.motor.controller_rated_current_a,
            valve_max_pressure_gauge_pa: d.unit.pneumatics.valve_max_pressure_gauge_pa,
        }
    }
}

/// A scenario's context.
pub struct Ctx<'p> {
    pub name: ScenarioName,
    pub setup: SilSetup,
    pub ratings: Ratings,
    pub mode: Mode,
    progress: &'p mut dyn Progress,
    pub simulated_s: f64,
    planned_s: f64,
    runs: usize,
}

impl<'p> Ctx<'p> {
    pub fn new(
        name: ScenarioName,
        setup: &SilSetup,
        ratings: &Ratings,
        mode: Mode,
        progress: &'p mut dyn Progress,
    ) -> Self {
        Self {
            name,
            setup: setup.clone(),
            ratings: *ratings,
            mode,
            progress,
            simulated_s: 0.0,
            planned_s: super::planned_s(name, mode),
            runs: 0,
        }
    }

    /// Run a rig to `t_end_s`, recording every `record_every` ticks, calling `each` after
    /// every tick.
    #[allow(clippy::too_many_arguments)] // the pieces of one run, each distinct
    pub fn run<F: FnMut(&Rig<'_>)>(
        &mut self,
        setup: &SilSetup,
        suspension: Suspension,
        floor: &Floor,
        initial: &InitialConditions,
        script: Vec<Scheduled>,
        t_end_s: f64,
        record_every: u64,
        mut each: F,
    ) -> Result<(Trace, RunSummary), SilError> {
        let mut rig = Rig::new(setup, suspension, floor, initial, script)?;
        let ticks = (t_end_s / rig.tick_s()).round() as u64;
        let mut trace = Trace::with_capacity((ticks / record_every.max(1)) as usize + 2);
        let base = self.simulated_s;
        let mut k: u64 = 0;
        self.progress.run_begins(self.name, self.runs);
        self.runs += 1;
        while rig.time_s() < t_end_s - 0.5 * rig.tick_s() {
            if let Err(e) = rig.step() {
                self.progress.run_ends();
                return Err(e);
            }
            self.progress.tick(&rig);
            each(&rig);
            if k.is_multiple_of(record_every.max(1)) {
                trace.push(&rig);
            }
            k += 1;
            if k.is_multiple_of(500) {
                self.progress
                    .update(self.name, base + rig.time_s(), self.planned_s);
            }
        }
        self.progress.run_ends();
        self.simulated_s = base + rig.time_s();
        self.progress
            .update(self.name, self.simulated_s, self.planned_s);
        let summary = RunSummary {
            events: rig.sim().events().to_vec(),
            faults: *rig.faults(),
        };
        Ok((trace, summary))
    }
}

/// What a run leaves besides its trace.
#[derive(Clone, Debug, Default)]
pub struct RunSummary {
    /// The twin's located events (contact lost/landed, end stops).
    pub events: Vec<VehicleEvent>,
    /// When each fault first appeared.
    pub faults: FaultLog,
}

impl RunSummary {
    /// Count of events of `kind`.
    pub fn count(&self, kind: VehicleEventKind) -> usize {
        self.events.iter().filter(|e| e.kind == kind).count()
    }

    /// The faults seen, as text (`PotOpen at 3.504 s`), or "none".
    pub fn faults_text(&self) -> String {
        let v = self.faults.seen();
        if v.is_empty() {
            return "none".to_string();
        }
        v.iter()
            .map(|(c, t)| format!("{c:?} at {t:.3} s"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The start-up: zero commands from power-up, start after homing, then `cmd` from `t_cmd_s`.
pub fn drive_script(cmd: Twist, t_cmd_s: f64) -> Vec<Scheduled> {
    vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(T_START_S, Action::Start),
        Scheduled::at(t_cmd_s.max(T_START_S), Action::Command(cmd)),
    ]
}

/// A forward twist.
pub fn forward(v_m_s: f64) -> Twist {
    Twist {
        vx_m_s: v_m_s,
        vy_m_s: 0.0,
        wz_rad_s: 0.0,
    }
}

/// Running extremes and RMS of one signal.
#[derive(Clone, Copy, Debug)]
pub struct Stat {
    pub min: f64,
    pub max: f64,
    sum_sq: f64,
    n: u64,
}

impl Default for Stat {
    fn default() -> Self {
        Self {
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            sum_sq: 0.0,
            n: 0,
        }
    }
}

impl Stat {
    pub fn add(&mut self, v: f64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
        self.sum_sq += v * v;
        self.n += 1;
    }
    pub fn rms(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }
    pub fn abs_max(&self) -> f64 {
        self.max.abs().max(self.min.abs())
    }
}

/// Distance travelled in the plane from the first sample at or after `t0_s` until the speed
/// stays below `v_stop_m_s`, and that stop time; `None` when it never stops.
pub fn stopping(trace: &Trace, t0_s: f64, v_stop_m_s: f64) -> Option<(f64, f64)> {
    let t = trace.column("t_s");
    let x = trace.column("x_m");
    let y = trace.column("y_m");
    let vf = trace.column("v_forward_m_s");
    let vl = trace.column("v_left_m_s");
    let i0 = t.iter().position(|&ti| ti >= t0_s)?;
    let moving = |i: usize| vf[i].hypot(vl[i]) >= v_stop_m_s;
    let last_moving = (i0..t.len()).rev().find(|&i| moving(i)).unwrap_or(i0);
    let stop = last_moving + 1;
    if stop >= t.len() {
        return None;
    }
    let d = (i0 + 1..=stop)
        .map(|i| (x[i] - x[i - 1]).hypot(y[i] - y[i - 1]))
        .sum();
    Some((d, t[stop]))
}
