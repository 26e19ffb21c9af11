//! The software-in-the-loop rig: the vehicle controller at its own tick against the
//! full-vehicle twin, through the four corners' hardware.
//!
//! One tick at `t_k = k·dt` (absolute deadlines, no accumulated time):
//! 1. the script's actions due at `t_k` (commands, start/stop, load change, faults);
//! 2. every corner's sensors observe the twin (`CornerIo::observe`), every unit's inputs
//!    are read (`UnitIo::read_inputs`);
//! 3. `VehicleController::step` — the controller crates, unchanged;
//! 4. every unit's outputs are written (`UnitIo::write_outputs`): VEC200 lines, valves,
//!    stepper pulses;
//! 5. the twin integrates to `t_{k+1}` with the resulting torques and strut actuation
//!    held, split at the valves' switching instants.
//!
//! Runs are deterministic: the noise of every sensor comes from the run's seed.

use sdu_control::drive::Twist;
use sdu_control::fault::{FaultCode, Vec200Fault};
use sdu_control::vehicle::{VehicleController, VehicleInputs as ControlInputs, VehicleStatus};
use sdu_hal::{UnitInputs, UnitIo, UnitOutputs};
use sdu_sim::vehicle::{
    Corner, Floor, InitialConditions, Suspension, VehicleInputs as PlantInputs, VehicleModel,
    VehicleSignals, VehicleSim, VehicleSimOptions, VehicleTwinParams,
};

use crate::SilError;
use crate::corner::{CornerIo, Observation, PotHardware};
use crate::params::{PlantAccel, PlantHall, PlantParams, PlantPot, PlantStepper};
use crate::sensors::SensorSpec;
use crate::strut_io::StrutActuators;
use crate::vec200::{InjectedMotorFault, Vec200Params};

/// Everything a run is made of, apart from its floor and script.
#[derive(Clone, Debug)]
pub struct SilSetup {
    /// The twin (its `unit` is the model's unit).
    pub twin: VehicleTwinParams,
    /// The controller.
    pub control: sdu_control::vehicle::VehicleParams,
    /// Sensor imperfections.
    pub sensors: SensorSpec,
    /// The motor controllers.
    pub vec200: Vec200Params,
    /// Noise seed of the run.
    pub seed: u64,
    /// Period of the twist commands from the navigation \[s\]: 0.05 (20 Hz). Assumed.
    pub command_period_s: f64,
    /// Plunger position at power-up \[steps from the open end\]: 40. Assumed (unknown;
    /// homing must find the end).
    pub plunger_start_steps: i64,
    /// Integrator settings of the twin.
    pub sim: VehicleSimOptions,
    /// The sensors as built (the controller's calibration is its belief about them).
    pub plant: PlantParams,
}

impl SilSetup {
    /// A setup for a twin and a controller, with default sensors and VEC200s.
    /// The sensors are built as the controller believes them to be (`plant` = its
    /// calibration).
    pub fn new(twin: VehicleTwinParams, control: sdu_control::vehicle::VehicleParams) -> Self {
        let u = &control.units[0];
        let accel = u
            .accel
            .unwrap_or(sdu_control::conditioning::AccelParams::THESIS);
        let plant = PlantParams {
            pot: PlantPot {
                zero_stroke_v: u.pot.zero_stroke_v,
            },
            accel: PlantAccel {
                zero_v: accel.zero_v,
                sensitivity_v_per_m_s2: accel.sensitivity_v_per_m_s2,
            },
            hall: PlantHall {
                edges_per_motor_rev: u.hall.edges_per_motor_rev,
            },
            stepper: PlantStepper {
                monitor_period_steps: u.plunger.monitor_period_steps,
            },
        };
        Self {
            plant,
            twin,
            control,
            sensors: SensorSpec::THESIS,
            vec200: Vec200Params::THESIS,
            seed: 1,
            command_period_s: 0.05,
            plunger_start_steps: 40,
            sim: VehicleSimOptions::default(),
        }
    }
}

/// Something the script does at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// Press start (one rising edge).
    Start,
    /// Press stop.
    Stop,
    /// Press fault reset.
    Reset,
    /// Open (`true`) or close the e-stop chain.
    EStop(bool),
    /// The navigation's twist command from now on (sent every command period).
    Command(Twist),
    /// The command link is lost (`true`) or back.
    CommandsLost(bool),
    /// Set the payload change (mass added at the body CG) \[kg\].
    Payload(f64),
    /// Break a corner's pot wire.
    PotWireBreak(Corner),
    /// A motor-controller fault at a corner.
    MotorFault {
        /// Where.
        corner: Corner,
        /// What the LED blinks.
        fault: Vec200Fault,
        /// Survives a power cycle.
        permanent: bool,
    },
    /// A corner's accelerometer signal is lost.
    AccelLost(Corner),
    /// A corner's valves stick closed.
    ValvesStuck(Corner),
}

/// An action at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scheduled {
    /// When \[s\].
    pub t_s: f64,
    /// What.
    pub action: Action,
}

impl Scheduled {
    /// `action` at `t_s`.
    pub const fn at(t_s: f64, action: Action) -> Self {
        Self { t_s, action }
    }
}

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

/// The rig: the plant ([`Plant`]: the twin and its hardware) and the controller, with the
/// script and the navigation between them.
pub struct Rig<'a> {
    plant: Plant<'a>,
    controller: VehicleController,
    dt_s: f64,
    tick: u64,
    script: Vec<Scheduled>,
    next_action: usize,
    command: Option<Twist>,
    commands_lost: bool,
    next_command_tick: u64,
    command_every: u64,
    edges: (bool, bool, bool),
    estop: bool,
    inputs: ControlInputs,
    outputs: [UnitOutputs; 4],
    faults: FaultLog,
}

/// The plant: the full-vehicle twin behind its four corners' hardware (sensors, VEC200s,
/// valves, stepper), stepped tick by tick from outside. The SIL's [`Rig`] drives it with
/// the controller in the same process; the HIL server drives it from the PLC's registers.
pub struct Plant<'a> {
    sim: VehicleSim<'a>,
    corners: [CornerIo; 4],
    static_stroke_m: f64,
    gear_ratio: f64,
    payload_kg: f64,
    signals: VehicleSignals,
    plant_inputs: PlantInputs,
}

impl<'a> Plant<'a> {
    /// The plant of `setup` on `floor` with `suspension`, at static equilibrium (or moving:
    /// `initial`); `dt_s` is the tick its hardware models sample at.
    pub fn new(
        setup: &'a SilSetup,
        suspension: Suspension,
        floor: &'a Floor,
        initial: &InitialConditions,
        dt_s: f64,
    ) -> Result<Self, SilError> {
        let twin = &setup.twin;
        let model = VehicleModel::new(twin, suspension, floor)?;
        let y0 = model.initial_state_with(initial);
        let sim = VehicleSim::with_state(model, setup.sim, 0.0, y0)?;
        let unit = &twin.unit;
        let corners = core::array::from_fn(|i| {
            let plant = &setup.plant;
            let pot = PotHardware {
                stroke_per_volt_m_per_v: unit.pot.travel_m / unit.pot.full_scale_v,
                zero_stroke_v: plant.pot.zero_stroke_v,
                travel_m: unit.pot.travel_m,
            };
            CornerIo::new(
                &pot,
                setup.control.units[i].accel.map(|_| &plant.accel),
                plant.hall.edges_per_motor_rev,
                &setup.sensors,
                setup.vec200,
                StrutActuators::new(
                    unit,
                    setup.plunger_start_steps,
                    plant.stepper.monitor_period_steps,
                ),
                unit.gravity_m_s2,
                dt_s,
                setup.seed.wrapping_mul(16).wrapping_add(i as u64),
            )
        });
        let signals = sim.signals();
        let plant_inputs = sim.inputs();
        Ok(Self {
            sim,
            corners,
            static_stroke_m: unit.oleo.static_stroke_m,
            gear_ratio: twin.drive.gearbox.ratio,
            payload_kg: 0.0,
            signals,
            plant_inputs,
        })
    }

    /// Observe the twin at `t_s` (its time now) through every corner's sensors: the four
    /// units' input frames.
    pub fn sense(&mut self, t_s: f64) -> [UnitInputs; 4] {
        self.signals = self.sim.signals();
        let mut out = [UnitInputs::at_rest(0.0); 4];
        for (k, c) in self.corners.iter_mut().enumerate() {
            c.observe(Observation::from_signals(
                t_s,
                &self.signals.corners[k],
                self.static_stroke_m,
                self.gear_ratio,
            ));
            out[k] = c.read_inputs();
        }
        out
    }

    /// Apply the four units' outputs to the hardware (VEC200 lines, valves, stepper) and
    /// the resulting torques and strut actuation to the twin.
    pub fn actuate(&mut self, outputs: &[UnitOutputs; 4]) -> Result<(), SilError> {
        let mut plant = PlantInputs {
            payload_change_kg: self.payload_kg,
            ..self.sim.inputs()
        };
        for (k, c) in self.corners.iter_mut().enumerate() {
            // A write never fails in the twin (`CornerIo` has no failing channel).
            let _ = c.write_outputs(&outputs[k]);
            let (torque, strut) = c.plant_inputs();
            plant.motor_torque_cmd_n_m[k] = torque;
            plant.struts[k] = strut;
        }
        self.sim.set_inputs(&plant)?;
        self.plant_inputs = plant;
        Ok(())
    }

    /// Integrate the twin to `t_next_s` with the actuation held, stopping where a valve
    /// switches.
    pub fn advance_to(&mut self, t_next_s: f64) -> Result<(), SilError> {
        loop {
            let ts = self
                .corners
                .iter()
                .map(|c| c.strut.next_switch_s())
                .fold(f64::INFINITY, f64::min);
            if ts >= t_next_s {
                break;
            }
            if ts > self.sim.time_s() {
                self.sim.advance_to(ts)?;
            }
            for (k, c) in self.corners.iter_mut().enumerate() {
                c.strut.update_valves(ts);
                self.plant_inputs.struts[k] = c.strut_actuation();
            }
            self.sim.set_inputs(&self.plant_inputs)?;
        }
        self.sim.advance_to(t_next_s)?;
        Ok(())
    }

    /// Apply a script action that acts on the plant (payload, wire break, motor fault,
    /// lost accelerometer, stuck valves) at `t_s`; the others (buttons, commands) are not
    /// the plant's: `false`.
    pub fn apply(&mut self, a: Action, t_s: f64) -> bool {
        match a {
            Action::Payload(kg) => self.payload_kg = kg,
            Action::PotWireBreak(c) => self.corners[c.index()].set_pot_wire_broken(true),
            Action::MotorFault {
                corner,
                fault,
                permanent,
            } => self.corners[corner.index()]
                .vec200
                .inject(InjectedMotorFault {
                    from_s: t_s,
                    fault,
                    permanent,
                }),
            Action::AccelLost(c) => self.corners[c.index()].accel_lost = true,
            Action::ValvesStuck(c) => self.corners[c.index()].strut.valves_stuck_closed = true,
            _ => return false,
        }
        true
    }

    /// The twin's signals at the last [`Plant::sense`].
    pub fn signals(&self) -> &VehicleSignals {
        &self.signals
    }

    /// A corner's hardware.
    pub fn corner(&self, c: Corner) -> &CornerIo {
        &self.corners[c.index()]
    }

    /// The twin.
    pub fn sim(&self) -> &VehicleSim<'a> {
        &self.sim
    }

    /// The payload change now \[kg\].
    pub fn payload_kg(&self) -> f64 {
        self.payload_kg
    }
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
        let plant = Plant::new(setup, suspension, floor, initial, dt_s)?;
        if !(setup.command_period_s.is_finite() && setup.command_period_s >= dt_s) {
            return Err(SilError::Setup(format!(
                "command period must be ≥ the tick period {dt_s} s, got {} s",
                setup.command_period_s
            )));
        }
        script.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        Ok(Self {
            plant,
            controller,
            dt_s,
            tick: 0,
            script,
            next_action: 0,
            command: None,
            commands_lost: false,
            next_command_tick: 0,
            command_every: (setup.command_period_s / dt_s).round().max(1.0) as u64,
            edges: (false, false, false),
            estop: false,
            inputs: ControlInputs::at_rest(0.0),
            outputs: [UnitOutputs::OFF; 4],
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
        self.plant.signals()
    }

    /// The controller.
    pub fn controller(&self) -> &VehicleController {
        &self.controller
    }

    /// The controller's status after the last tick.
    pub fn status(&self) -> &VehicleStatus {
        self.controller.status()
    }

    /// Everything the controller was given in the last tick (units, command, buttons).
    pub fn controller_inputs(&self) -> &ControlInputs {
        &self.inputs
    }

    /// The inputs the controller read in the last tick.
    pub fn unit_inputs(&self) -> &[UnitInputs; 4] {
        &self.inputs.units
    }

    /// The outputs it wrote.
    pub fn unit_outputs(&self) -> &[UnitOutputs; 4] {
        &self.outputs
    }

    /// A corner's hardware.
    pub fn corner(&self, c: Corner) -> &CornerIo {
        self.plant.corner(c)
    }

    /// The twin.
    pub fn sim(&self) -> &VehicleSim<'a> {
        self.plant.sim()
    }

    /// The plant.
    pub fn plant(&self) -> &Plant<'a> {
        &self.plant
    }

    /// When each fault first appeared.
    pub fn faults(&self) -> &FaultLog {
        &self.faults
    }

    /// The payload change now \[kg\].
    pub fn payload_kg(&self) -> f64 {
        self.plant.payload_kg()
    }

    fn apply(&mut self, a: Action) {
        if self.plant.apply(a, self.time_s()) {
            return;
        }
        match a {
            Action::Start => self.edges.0 = true,
            Action::Stop => self.edges.1 = true,
            Action::Reset => self.edges.2 = true,
            Action::EStop(open) => self.estop = open,
            Action::Command(t) => {
                self.command = Some(t);
                self.next_command_tick = self.tick;
            }
            Action::CommandsLost(lost) => self.commands_lost = lost,
            // The plant's own (applied above).
            Action::Payload(_)
            | Action::PotWireBreak(_)
            | Action::MotorFault { .. }
            | Action::AccelLost(_)
            | Action::ValvesStuck(_) => {}
        }
    }

    /// Run one controller tick and integrate the twin over it.
    pub fn step(&mut self) -> Result<(), SilError> {
        let t = self.time_s();
        let t_next = (self.tick + 1) as f64 * self.dt_s;
        // 1. Script.
        while let Some(s) = self
            .script
            .get(self.next_action)
            .copied()
            .filter(|s| s.t_s <= t + 1e-12)
        {
            self.apply(s.action);
            self.next_action += 1;
        }
        // 2. Sense.
        self.inputs.units = self.plant.sense(t);
        let send = !self.commands_lost && self.tick >= self.next_command_tick;
        self.inputs.command = match self.command {
            Some(c) if send => {
                self.next_command_tick = self.tick + self.command_every;
                Some(c)
            }
            _ => None,
        };
        // Buttons are pulses of one tick (the controller acts on edges).
        self.inputs.start = core::mem::take(&mut self.edges.0);
        self.inputs.stop = core::mem::take(&mut self.edges.1);
        self.inputs.reset = core::mem::take(&mut self.edges.2);
        self.inputs.estop = self.estop;
        // 3. Control.
        let out = self.controller.step(&self.inputs, self.dt_s);
        self.outputs = out.units;
        self.log_faults(t);
        // 4. Actuate.
        self.plant.actuate(&out.units)?;
        // 5. Integrate, stopping where a valve switches.
        self.plant.advance_to(t_next)?;
        self.tick += 1;
        Ok(())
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

    fn log_faults(&mut self, t: f64) {
        for (k, log) in self.faults.unit_first_s.iter_mut().enumerate() {
            if let Some(u) = self.controller.unit(k) {
                for code in u.faults().active() {
                    log[code as usize].get_or_insert(t);
                }
            }
        }
        for code in self.controller.faults().active() {
            self.faults.vehicle_first_s[code as usize].get_or_insert(t);
        }
    }
}
