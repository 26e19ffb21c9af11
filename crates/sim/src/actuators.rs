//! The discrete side of the oleo twin during a run: solenoid valves with their switching
//! delays, the stepper pulse generator and driver, scripted commands and load steps. The
//! simulation loop integrates the continuous plant between the instants this module names
//! ([`Actuators::next_time`]) and applies its updates there ([`Actuators::advance`]).

use crate::actuation::{ActuatorAction, ActuatorCommand, LoadChange, LoadStep};
use crate::frame::QuarterCar;
use sdu_model::UnitParams;
use sdu_model::plunger::{PlungerDrive, PlungerParams, PulseGenerator, StepCommand};
use sdu_model::pneumatics::SwitchingValve;
use sdu_model::strut::actuated::{RESERVOIR_MASS, VENTED_MASS};

/// Update period of the stepper pulse generator \[s\] (a PLC pulse-train output updated every
/// 1 ms, the S7-1200's typical cycle; assumed).
pub const STEPPER_TICK_S: f64 = 1e-3;

/// Names of the extra recorded columns.
pub const COLUMNS: [&str; 7] = [
    "fill_valve_open",
    "vent_valve_open",
    "plunger_position_steps",
    "stepper_alarm",
    "reservoir_pressure_gauge_pa",
    "sprung_mass_kg",
    "vented_gas_mass_kg",
];

/// Valves, stepper and scripts.
#[derive(Clone, Debug)]
pub struct Actuators {
    script: Vec<ActuatorCommand>,
    next_cmd: usize,
    loads: Vec<LoadStep>,
    next_load: usize,
    fill: SwitchingValve,
    vent: SwitchingValve,
    plunger: PlungerParams,
    generator: PulseGenerator,
    drive: PlungerDrive,
    stepper_enabled: bool,
    next_tick_s: f64,
    base_sprung_mass_kg: f64,
    oil_density_kg_m3: f64,
    gravity_m_s2: f64,
    actuated: bool,
}

impl Actuators {
    /// Build for a run; `initial_area_fraction` sets the plunger's start position.
    pub fn new(
        p: &UnitParams,
        script: &[ActuatorCommand],
        loads: &[LoadStep],
        actuated: bool,
        initial_area_fraction: f64,
    ) -> Self {
        let valve = SwitchingValve::from_params(&p.pneumatics, p.atmosphere_abs_pa);
        let pl = p.plunger;
        let x = ((1.0 - initial_area_fraction) / (1.0 - pl.min_area_fraction)).clamp(0.0, 1.0);
        let start = (x * pl.travel_steps() as f64).round() as i64;
        Self {
            script: script.to_vec(),
            next_cmd: 0,
            loads: loads.to_vec(),
            next_load: 0,
            fill: valve,
            vent: valve,
            plunger: pl,
            generator: PulseGenerator {
                target_steps: start,
                planned_steps: start as f64,
                rate_steps_per_s: 0.0,
            },
            drive: PlungerDrive {
                position_steps: start,
                ..PlungerDrive::default()
            },
            stepper_enabled: true,
            next_tick_s: f64::INFINITY,
            base_sprung_mass_kg: p.sprung_mass_kg,
            oil_density_kg_m3: p.oil.density_kg_m3,
            gravity_m_s2: p.gravity_m_s2,
            actuated,
        }
    }

    /// Whether the plunger is moving or asked to move.
    fn plunger_busy(&self) -> bool {
        self.generator.target_steps != self.drive.position_steps
            || self.generator.rate_steps_per_s != 0.0
    }

    /// The next instant after `t` at which something discrete happens (∞ when nothing will).
    pub fn next_time(&self, t: f64) -> f64 {
        let mut n = f64::INFINITY;
        if let Some(c) = self.script.get(self.next_cmd) {
            n = n.min(c.t_s);
        }
        if let Some(l) = self.loads.get(self.next_load) {
            n = n.min(l.t_s);
        }
        n = n
            .min(self.fill.pending_switch_s())
            .min(self.vent.pending_switch_s());
        if self.plunger_busy() {
            n = n.min(self.next_tick_s);
        }
        if n <= t { t } else { n }
    }

    /// Apply everything due at `t`, with the plant state `y`, to the frame `sys`.
    pub fn advance<const N: usize>(&mut self, t: f64, sys: &mut QuarterCar<'_, N>, y: &[f64; N]) {
        while let Some(l) = self.loads.get(self.next_load).filter(|l| l.t_s <= t) {
            let m_now = self.base_sprung_mass_kg + sys.extra_sprung_mass_kg;
            let m_new = match l.change {
                LoadChange::Add(dm) => m_now + dm,
                LoadChange::Set(m) => m,
            };
            sys.extra_sprung_mass_kg = m_new - self.base_sprung_mass_kg;
            self.next_load += 1;
        }
        while let Some(c) = self.script.get(self.next_cmd).filter(|c| c.t_s <= t) {
            match c.action {
                ActuatorAction::Fill(on) => self.fill.command(c.t_s, on),
                ActuatorAction::Vent(on) => self.vent.command(c.t_s, on),
                ActuatorAction::Plunger(target) => {
                    self.generator.target_steps = target;
                    if !self.next_tick_s.is_finite() || self.next_tick_s < t {
                        self.next_tick_s = t;
                    }
                }
                ActuatorAction::Stepper(on) => self.stepper_enabled = on,
            }
            self.next_cmd += 1;
        }
        self.fill.update(t);
        self.vent.update(t);
        if self.plunger_busy() && t >= self.next_tick_s {
            let mut scratch = [0.0; N];
            let s = sys.evaluate(t, y, &mut scratch);
            let p_gas = if s.gas_pressure_gauge_pa.is_finite() {
                s.gas_pressure_gauge_pa
            } else {
                0.0
            };
            let load = self.plunger.load_n(
                s.stroke[1],
                p_gas,
                self.oil_density_kg_m3,
                self.gravity_m_s2,
            );
            let mut cmd = if self.drive.alarm {
                StepCommand {
                    enable: self.stepper_enabled,
                    ..StepCommand::default()
                }
            } else {
                self.generator.next(
                    self.plunger.max_rate_steps_per_s,
                    self.plunger.accel_steps_per_s2,
                    STEPPER_TICK_S,
                )
            };
            cmd.enable = self.stepper_enabled;
            self.drive.tick(&self.plunger, cmd, STEPPER_TICK_S, load);
            if self.drive.alarm {
                // The PLC stops the pulse train on an alarm; the plan restarts from the motor.
                self.generator.planned_steps = self.drive.position_steps as f64;
                self.generator.rate_steps_per_s = 0.0;
                self.generator.target_steps = self.drive.position_steps;
            }
            self.next_tick_s = t + STEPPER_TICK_S;
        }
        if let Some(a) = sys.strut.actuated_mut() {
            a.fill_open = self.fill.is_open();
            a.vent_open = self.vent.is_open();
            a.area_fraction = self.plunger.area_fraction(self.drive.position_steps);
        }
    }

    /// The recorded values, in [`COLUMNS`] order: the discrete state of this module and the
    /// reservoir/vented masses from the plant state `y` (which the caller samples).
    pub fn row<const N: usize>(&self, sys: &QuarterCar<'_, N>, y: &[f64; N]) -> [f64; 7] {
        Self::row_from(self.discrete(sys), sys, y)
    }

    /// The discrete part of [`Actuators::row`] (constant between two discrete instants).
    pub fn discrete<const N: usize>(&self, sys: &QuarterCar<'_, N>) -> [f64; 5] {
        [
            f64::from(u8::from(self.fill.is_open())),
            f64::from(u8::from(self.vent.is_open())),
            self.drive.position_steps as f64,
            f64::from(u8::from(self.drive.alarm)),
            self.base_sprung_mass_kg + sys.extra_sprung_mass_kg,
        ]
    }

    /// A full row from a discrete snapshot and the plant state.
    pub fn row_from<const N: usize>(
        d: [f64; 5],
        sys: &QuarterCar<'_, N>,
        y: &[f64; N],
    ) -> [f64; 7] {
        // The actuated strut's 4 internal states are the last 4 of the state vector.
        let off = y.len().saturating_sub(4);
        let (res, vented) = match sys.strut.actuated() {
            Some(a) => (
                a.reservoir_pressure_abs_pa(y[off + RESERVOIR_MASS]) - a.atmosphere_abs_pa(),
                y[off + VENTED_MASS],
            ),
            None => (f64::NAN, f64::NAN),
        };
        [d[0], d[1], d[2], d[3], res, d[4], vented]
    }

    /// Whether the plant is the actuated oleo strut.
    pub fn actuated(&self) -> bool {
        self.actuated
    }
    /// Pulses lost to stalls.
    pub fn lost_pulses(&self) -> u64 {
        self.drive.lost_pulses
    }
}
