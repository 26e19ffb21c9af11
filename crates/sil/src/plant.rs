//! The plant of a software-in-the-loop run: the full-vehicle twin behind its four corners'
//! hardware ([`Plant`]), and the same plant as the vehicle's I/O ([`PlantIo`]), which the
//! runtime's loop reads and writes as it reads and writes the PLC on the vehicle.
//!
//! Why the plant is an I/O: the SIL is the runtime on a simulated clock (copper-rs's
//! simulation mode). The loop that reads every input, steps the controller and writes every
//! output is `sdu_runtime::Runtime::tick`, the one `sdu run` turns on the wall clock; here
//! its clock is the twin's ([`sdu_runtime::SharedClock`]): a read senses the twin at the
//! tick's deadline, a write actuates it and lets it run on to the next deadline, and the
//! script's actions on the plant (load, wire breaks, motor faults) happen at their time.

use std::time::Duration;

use sdu_hal::{Frame, PanelInputs, PlcLink, UnitInputs, UnitIo, UnitOutputs, VehicleIo};
use sdu_runtime::SharedClock;
use sdu_sim::vehicle::{
    Corner, Floor, InitialConditions, Suspension, VehicleInputs as PlantInputs, VehicleModel,
    VehicleSignals, VehicleSim,
};

use crate::SilError;
use crate::corner::{CornerIo, Observation, PotHardware};
use crate::script::{Action, Scheduled};
use crate::setup::SilSetup;
use crate::strut_io::StrutActuators;
use crate::vec200::InjectedMotorFault;

/// The plant: the full-vehicle twin behind its four corners' hardware (sensors, VEC200s,
/// valves, stepper), stepped tick by tick from outside. The SIL drives it ([`PlantIo`]) with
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
            gear_ratio: twin.drive().gearbox.ratio,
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

/// The plant as the vehicle's I/O on the twin's clock (module docs). Its frames are never
/// held and always fresh (the twin has no link to lose); it has no panel (the buttons and
/// the e-stop chain are the script's commands, `crate::rig::Navigation`) and no PLC (its
/// evidence is healthy).
pub struct PlantIo<'a> {
    plant: Plant<'a>,
    clock: SharedClock,
    period_ns: u128,
    dt_s: f64,
    script: Vec<Scheduled>,
    next_action: usize,
    error: Option<SilError>,
    last: Frame,
}

impl<'a> PlantIo<'a> {
    /// `plant` on `clock`, ticking every `period` (`dt_s` in seconds: the tick's time is
    /// `k × dt_s`, the same number the plant's hardware models sample at); `script` holds
    /// the actions on the plant ([`Action::acts_on_plant`]), sorted by time.
    pub fn new(
        plant: Plant<'a>,
        clock: SharedClock,
        period: Duration,
        dt_s: f64,
        script: Vec<Scheduled>,
    ) -> Self {
        Self {
            plant,
            clock,
            period_ns: period.as_nanos().max(1),
            dt_s,
            script,
            next_action: 0,
            error: None,
            last: Frame {
                units: [UnitInputs::at_rest(f64::NAN); 4],
                panel: PanelInputs::default(),
                plc: PlcLink::HEALTHY,
                held: false,
                fresh: true,
            },
        }
    }

    /// The tick the clock is at.
    fn tick_now(&self) -> u64 {
        u64::try_from(self.clock.time().as_nanos() / self.period_ns).unwrap_or(u64::MAX)
    }

    /// The time of tick `k` \[s\]: `k × dt_s` (as the twin's hardware models count it).
    fn time_of_s(&self, k: u64) -> f64 {
        // A tick count is exact in a double far beyond any run (2^53 ticks).
        k as f64 * self.dt_s
    }

    /// The plant.
    pub fn plant(&self) -> &Plant<'a> {
        &self.plant
    }

    /// The first failure of the twin (it then stops sensing and actuating), taken.
    pub fn take_error(&mut self) -> Option<SilError> {
        self.error.take()
    }

    /// Integrate the twin to `t_s` if it is behind (a loop that exchanges less often than
    /// every tick: the actuation held meanwhile).
    fn run_on_to(&mut self, t_s: f64) {
        if self.error.is_none()
            && self.plant.sim().time_s() < t_s
            && let Err(e) = self.plant.advance_to(t_s)
        {
            self.error = Some(e);
        }
    }
}

impl VehicleIo for PlantIo<'_> {
    fn read(&mut self) -> Frame {
        let t = self.time_of_s(self.tick_now());
        self.run_on_to(t);
        if self.error.is_some() {
            return self.last;
        }
        while let Some(s) = self
            .script
            .get(self.next_action)
            .copied()
            .filter(|s| s.t_s <= t + 1e-12)
        {
            self.plant.apply(s.action, t);
            self.next_action += 1;
        }
        self.last.units = self.plant.sense(t);
        self.last
    }

    fn write(&mut self, outputs: &[UnitOutputs; 4]) {
        if self.error.is_some() {
            return;
        }
        if let Err(e) = self.plant.actuate(outputs) {
            self.error = Some(e);
            return;
        }
        // The twin runs on with these outputs while the loop sleeps to its next deadline.
        let next = self.time_of_s(self.tick_now().saturating_add(1));
        self.run_on_to(next);
    }
}
