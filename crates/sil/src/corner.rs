//! One corner's hardware seen from the controller: the twin's truth at this corner goes in
//! through [`CornerIo::observe`], the controller reads and writes through
//! [`sdu_hal::UnitIo`] exactly as it would on the PLC's I/O, and the plant takes the
//! resulting motor torque and strut actuation back out.
//!
//! This is the only place where the twin and the controller meet (ARCHITECTURE.md: "the
//! twin and the controller meet only through hal").

use crate::params::PlantAccel;
use sdu_hal::{ChannelSet, UnitInputs, UnitIo, UnitOutputs};
use sdu_sim::vehicle::{CornerSignals, StrutActuation};

use crate::sensors::{Accelerometer, Adc, HallCounter, PotSensor, SensorSpec};
use crate::strut_io::StrutActuators;
use crate::vec200::{Vec200, Vec200Params};

/// What the corner's sensors see at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Observation {
    /// Time \[s\].
    pub t_s: f64,
    /// Absolute strut stroke (0 = fully extended, + compression) \[m\].
    pub stroke_abs_m: f64,
    /// Stroke rate \[m/s\].
    pub stroke_rate_m_s: f64,
    /// Gas gauge pressure \[Pa\] (NaN when the strut has none).
    pub gas_gauge_pa: f64,
    /// Vertical acceleration of the body at the strut top \[m/s²\].
    pub body_az_m_s2: f64,
    /// Motor shaft angle \[rad\] (wheel angle × gear ratio).
    pub motor_angle_rad: f64,
    /// Motor shaft speed \[rad/s\].
    pub motor_speed_rad_s: f64,
}

impl Observation {
    /// From the twin's corner signals, with the strut's static stroke and the gear ratio.
    pub fn from_signals(t_s: f64, c: &CornerSignals, static_stroke_m: f64, ratio: f64) -> Self {
        Self {
            t_s,
            stroke_abs_m: static_stroke_m + c.stroke_m,
            stroke_rate_m_s: c.stroke_rate_m_s,
            gas_gauge_pa: c.gas_pressure_gauge_pa,
            body_az_m_s2: c.body_corner_az_m_s2,
            motor_angle_rad: c.wheel_angle_rad * ratio,
            motor_speed_rad_s: c.wheel_speed_rad_s * ratio,
        }
    }
}

/// A stroke pot as built: gain, zero and travel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PotHardware {
    /// Stroke per volt of output \[m/V\].
    pub stroke_per_volt_m_per_v: f64,
    /// Output at zero stroke \[V\].
    pub zero_stroke_v: f64,
    /// Electrical travel \[m\].
    pub travel_m: f64,
}

/// One corner's sensors and actuators.
#[derive(Clone, Debug)]
pub struct CornerIo {
    adc: Option<Adc>,
    pot: PotSensor,
    accel: Option<Accelerometer>,
    hall: HallCounter,
    /// The motor controller.
    pub vec200: Vec200,
    /// Valves and stepper.
    pub strut: StrutActuators,
    tick_s: f64,
    obs: Observation,
    failed_writes: ChannelSet,
    /// The accelerometer signal is lost (fault injection: reads `NaN`).
    pub accel_lost: bool,
}

impl CornerIo {
    /// Hardware for one unit, as built: the pot's gain and zero, the accelerometer's zero
    /// and sensitivity (`None`: not fitted), the hall edges per motor turn; `seed` makes
    /// this corner's noise and pot error.
    #[allow(clippy::too_many_arguments)] // one argument per piece of hardware, all distinct
    pub fn new(
        pot: &PotHardware,
        accel: Option<&PlantAccel>,
        hall_edges_per_motor_rev: f64,
        sensors: &SensorSpec,
        vec200: Vec200Params,
        strut: StrutActuators,
        gravity_m_s2: f64,
        tick_s: f64,
        seed: u64,
    ) -> Self {
        Self {
            adc: sensors.adc,
            pot: PotSensor::new(
                pot.stroke_per_volt_m_per_v,
                pot.zero_stroke_v,
                pot.travel_m,
                sensors,
                seed.wrapping_mul(2).wrapping_add(1),
            ),
            accel: accel.map(|a| {
                Accelerometer::new(
                    a.zero_v,
                    a.sensitivity_v_per_m_s2,
                    gravity_m_s2,
                    sensors,
                    seed.wrapping_mul(2).wrapping_add(2),
                )
            }),
            hall: HallCounter::new(hall_edges_per_motor_rev),
            vec200: Vec200::new(vec200),
            strut,
            tick_s,
            obs: Observation::default(),
            failed_writes: ChannelSet::EMPTY,
            accel_lost: false,
        }
    }

    /// Present the twin's state at this tick to the sensors.
    pub fn observe(&mut self, obs: Observation) {
        self.obs = obs;
    }

    /// Break (or repair) the pot wire.
    pub fn set_pot_wire_broken(&mut self, broken: bool) {
        self.pot.wire_broken = broken;
    }

    /// The pot's drawn linearity error \[fraction of full scale\].
    pub fn pot_linearity(&self) -> f64 {
        self.pot.linearity()
    }

    /// The plant's inputs from this corner for the coming tick: motor torque command
    /// \[N·m\] and strut actuation.
    pub fn plant_inputs(&mut self) -> (f64, StrutActuation) {
        let o = self.obs;
        let torque = self
            .vec200
            .torque_n_m(o.t_s, self.tick_s, o.motor_speed_rad_s);
        (torque, self.strut_actuation())
    }

    /// The strut actuation now (after valves switched between ticks).
    pub fn strut_actuation(&self) -> StrutActuation {
        StrutActuation {
            fill_open: self.strut.fill_open(),
            vent_open: self.strut.vent_open(),
            orifice_area_fraction: self.strut.area_fraction(),
        }
    }
}

impl UnitIo for CornerIo {
    fn read_inputs(&mut self) -> UnitInputs {
        let o = self.obs;
        let quantise = |adc: Option<Adc>, v: f64| match adc {
            Some(a) => a.convert(v),
            None => v,
        };
        let pot_v = quantise(self.adc, self.pot.output_v(o.stroke_abs_m));
        let accel_v = match self.accel.as_mut() {
            Some(_) if self.accel_lost => Some(f64::NAN),
            Some(a) => Some(quantise(self.adc, a.output_v(o.body_az_m_s2))),
            None => None,
        };
        UnitInputs {
            pot_v,
            accel_v,
            stepper_monitor: self.strut.monitor(),
            stepper_alarm: self.strut.alarm(),
            hall_count: self.hall.count(o.motor_angle_rad),
            motor_fault_led: self.vec200.led(o.t_s),
            io_errors: self.failed_writes,
        }
    }

    fn write_outputs(&mut self, out: &UnitOutputs) -> Result<(), ChannelSet> {
        let o = self.obs;
        self.vec200.write_lines(out);
        self.strut
            .write(out, o.t_s, self.tick_s, o.stroke_rate_m_s, o.gas_gauge_pa);
        self.failed_writes = ChannelSet::EMPTY;
        Ok(())
    }
}
