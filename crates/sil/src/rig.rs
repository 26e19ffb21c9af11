//! The software-in-the-loop rig: the vehicle controller at its own tick against the
//! full-vehicle twin, through the four corners' hardware, in the runtime's own loop.
//!
//! The rig is `sdu_runtime::Runtime` on the twin's clock (copper-rs's simulation mode): its
//! I/O is the plant ([`PlantIo`]), its command source the script's navigation and operator
//! ([`Navigation`]). One tick at `t_k = k·dt` (absolute deadlines, no accumulated time) is
//! one turn of the loop, `Runtime::tick`, as on the vehicle:
//! 1. the read: the script's actions on the plant due at `t_k` (load change, faults), then
//!    every corner's sensors observe the twin (`CornerIo::observe`) and every unit's inputs
//!    are read (`UnitIo::read_inputs`);
//! 2. the poll: the script's commands and buttons due at `t_k`;
//! 3. `VehicleController::step` — the controller crates, unchanged;
//! 4. the write: every unit's outputs (`UnitIo::write_outputs`: VEC200 lines, valves,
//!    stepper pulses), and the twin integrates to `t_{k+1}` with the resulting torques and
//!    strut actuation held, split at the valves' switching instants.
//!
//! Runs are deterministic: the noise of every sensor comes from the run's seed.

use std::time::Duration;

use sdu_control::FaultSet;
use sdu_control::drive::Twist;
use sdu_control::fault::FaultCode;
use sdu_control::vehicle::{VehicleController, VehicleInputs as ControlInputs, VehicleStatus};
use sdu_hal::{UnitInputs, UnitOutputs};
use sdu_runtime::{CommandSource, Polled, Runtime, SharedClock};
use sdu_sim::vehicle::{Corner, Floor, InitialConditions, Suspension, VehicleSignals, VehicleSim};

use crate::SilError;
use crate::corner::CornerIo;
use crate::plant::{Plant, PlantIo};
use crate::script::{Action, Scheduled};
use crate::setup::SilSetup;

/// When each fault code first became active, per unit and for the vehicle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FaultLog {
    /// Per unit (FL, FR, RL, RR), per `FaultCode as usize`: first activation \[s\].
    pub unit_first_s: [[Option<f64>; FaultCode::ALL.len()]; 4],
    /// The vehicle's own faults.
    pub vehicle_first_s: [Option<f64>; FaultCode::ALL.len()],
}

impl FaultLog {
    /// The first time `code` was active anywhere \[s\].
    pub fn first_s(&self, code: FaultCode) -> Option<f64> {
        let i = code as usize;
        self.unit_first_s
            .iter()
            .filter_map(|u| u[i])
            .chain(self.vehicle_first_s[i])
            .reduce(f64::min)
    }

    /// Every code seen, with its first time, sorted by time.
    pub fn seen(&self) -> Vec<(FaultCode, f64)> {
        let mut v: Vec<(FaultCode, f64)> = FaultCode::ALL
            .iter()
            .filter_map(|&c| self.first_s(c).map(|t| (c, t)))
            .collect();
        v.sort_by(|a, b| a.1.total_cmp(&b.1));
        v
    }
}

impl FaultLog {
    /// Note the faults active after the tick at `t_s`.
    fn log(&mut self, t_s: f64, units: &[FaultSet; 4], vehicle: &FaultSet) {
        for (log, faults) in self.unit_first_s.iter_mut().zip(units) {
            for code in faults.active() {
                log[code as usize].get_or_insert(t_s);
            }
        }
        for code in vehicle.active() {
            self.vehicle_first_s[code as usize].get_or_insert(t_s);
        }
    }
}

/// The navigation and the operator around the controller in a SIL run, polled by the loop
/// as `sdu run` polls its UDP commands: the script's twist (sent every command period while
/// the link is up), the buttons (a press is a pulse of one tick: the controller acts on
/// edges) and the e-stop chain.
#[derive(Clone, Debug)]
pub struct Navigation {
    script: Vec<Scheduled>,
    next_action: usize,
    period_ns: u128,
    dt_s: f64,
    command: Option<Twist>,
    commands_lost: bool,
    next_command_tick: u64,
    command_every: u64,
    edges: (bool, bool, bool),
    estop: bool,
}

impl Navigation {
    /// The script's commands (the actions that do not act on the plant), sorted by time,
    /// at a tick of `period` (`dt_s` in seconds), a twist sent every `command_every` ticks.
    pub fn new(script: Vec<Scheduled>, period: Duration, dt_s: f64, command_every: u64) -> Self {
        Self {
            script,
            next_action: 0,
            period_ns: period.as_nanos().max(1),
            dt_s,
            command: None,
            commands_lost: false,
            next_command_tick: 0,
            command_every: command_every.max(1),
            edges: (false, false, false),
            estop: false,
        }
    }

    fn apply(&mut self, a: Action, tick: u64) {
        match a {
            Action::Start => self.edges.0 = true,
            Action::Stop => self.edges.1 = true,
            Action::Reset => self.edges.2 = true,
            Action::EStop(open) => self.estop = open,
            Action::Command(t) => {
                self.command = Some(t);
                self.next_command_tick = tick;
            }
            Action::CommandsLost(lost) => self.commands_lost = lost,
            // The plant's (`PlantIo`), never in this script.
            Action::Payload(_)
            | Action::PotWireBreak(_)
            | Action::MotorFault { .. }
            | Action::AccelLost(_)
            | Action::ValvesStuck(_) => {}
        }
    }
}

impl CommandSource for Navigation {
    fn poll(&mut self, t: Duration) -> Polled {
        let tick = u64::try_from(t.as_nanos() / self.period_ns).unwrap_or(u64::MAX);
        // The tick's time as the plant counts it (`k × dt`).
        let t_s = tick as f64 * self.dt_s;
        while let Some(s) = self
            .script
            .get(self.next_action)
            .copied()
            .filter(|s| s.t_s <= t_s + 1e-12)
        {
            self.apply(s.action, tick);
            self.next_action += 1;
        }
        let send = !self.commands_lost && tick >= self.next_command_tick;
        let command = match self.command {
            Some(c) if send => {
                self.next_command_tick = tick + self.command_every;
                Some(c)
            }
            _ => None,
        };
        Polled {
            command,
            start: core::mem::take(&mut self.edges.0),
            stop: core::mem::take(&mut self.edges.1),
            reset: core::mem::take(&mut self.edges.2),
            estop_open: self.estop,
        }
    }
}

/// The rig: the runtime's loop with the plant ([`Plant`]: the twin and its hardware) as its
/// I/O, the script's [`Navigation`] as its commands, and the twin's clock.
pub struct Rig<'a> {
    runtime: Runtime<SharedClock, PlantIo<'a>>,
    navigation: Navigation,
    dt_s: f64,
    tick: u64,
    faults: FaultLog,
}

impl<'a> Rig<'a> {
    /// A rig on `floor` with `suspension`, starting at rest (or moving: `initial`) at
    /// static equilibrium, the controller powered up in `Init`. `script` is sorted by time.
    pub fn new(
        setup: &'a SilSetup,
        suspension: Suspension,
        floor: &'a Floor,
        initial: &InitialConditions,
        mut script: Vec<Scheduled>,
    ) -> Result<Self, SilError> {
        let controller = VehicleController::new(setup.control).map_err(SilError::Control)?;
        let dt_s = setup.control.rates.tick_period_s;
        // The loop counts time in whole nanoseconds (the controller's parameters checked
        // the period is positive and finite).
        let period = Duration::try_from_secs_f64(dt_s)
            .map_err(|e| SilError::Setup(format!("tick period {dt_s} s: {e}")))?;
        let plant = Plant::new(setup, suspension, floor, initial, dt_s)?;
        if !(setup.command_period_s.is_finite() && setup.command_period_s >= dt_s) {
            return Err(SilError::Setup(format!(
                "command period must be ≥ the tick period {dt_s} s, got {} s",
                setup.command_period_s
            )));
        }
        script.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        let (on_plant, commands): (Vec<_>, Vec<_>) =
            script.into_iter().partition(|s| s.action.acts_on_plant());
        let command_every = (setup.command_period_s / dt_s).round().max(1.0) as u64;
        let clock = SharedClock::default();
        let io = PlantIo::new(plant, clock.clone(), period, dt_s, on_plant);
        Ok(Self {
            runtime: Runtime::new(controller, io, clock, period),
            navigation: Navigation::new(commands, period, dt_s, command_every),
            dt_s,
            tick: 0,
            faults: FaultLog::default(),
        })
    }

    /// The controller tick \[s\].
    pub fn tick_s(&self) -> f64 {
        self.dt_s
    }

    /// Time of the next tick \[s\].
    pub fn time_s(&self) -> f64 {
        self.tick as f64 * self.dt_s
    }

    /// The twin's signals at the start of the last tick.
    pub fn signals(&self) -> &VehicleSignals {
        self.plant().signals()
    }

    /// The controller.
    pub fn controller(&self) -> &VehicleController {
        &self.runtime.controller
    }

    /// The controller's status after the last tick.
    pub fn status(&self) -> &VehicleStatus {
        self.runtime.controller.status()
    }

    /// Everything the controller was given in the last tick (units, command, buttons).
    pub fn controller_inputs(&self) -> &ControlInputs {
        self.runtime.inputs()
    }

    /// The inputs the controller read in the last tick.
    pub fn unit_inputs(&self) -> &[UnitInputs; 4] {
        &self.runtime.inputs().units
    }

    /// The outputs it wrote.
    pub fn unit_outputs(&self) -> &[UnitOutputs; 4] {
        self.runtime.outputs()
    }

    /// A corner's hardware.
    pub fn corner(&self, c: Corner) -> &CornerIo {
        self.plant().corner(c)
    }

    /// The twin.
    pub fn sim(&self) -> &VehicleSim<'a> {
        self.plant().sim()
    }

    /// The plant.
    pub fn plant(&self) -> &Plant<'a> {
        self.runtime.io.plant()
    }

    /// When each fault first appeared.
    pub fn faults(&self) -> &FaultLog {
        &self.faults
    }

    /// The payload change now \[kg\].
    pub fn payload_kg(&self) -> f64 {
        self.plant().payload_kg()
    }

    /// Run one controller tick (one turn of the runtime's loop) and integrate the twin
    /// over it.
    pub fn step(&mut self) -> Result<(), SilError> {
        let t = self.time_s();
        let r = self.runtime.tick(&mut self.navigation);
        self.faults.log(t, &r.unit_faults, r.vehicle_faults);
        self.tick += 1;
        match self.runtime.io.take_error() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Run ticks until `t_end_s`, calling `each` after every tick.
    pub fn run_until<F: FnMut(&Rig<'a>)>(
        &mut self,
        t_end_s: f64,
        mut each: F,
    ) -> Result<(), SilError> {
        while self.time_s() < t_end_s - 0.5 * self.dt_s {
            self.step()?;
            each(self);
        }
        Ok(())
    }
}
