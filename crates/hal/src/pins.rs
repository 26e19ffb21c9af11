//! [`UnitPins`]: a [`UnitIo`] built from per-channel capability implementations.

use crate::{
    AnalogIn, AnalogOut, Channel, ChannelSet, DigitalIn, DigitalOut, PulseCounter, PulseTrain,
    UnitInputs, UnitIo, UnitOutputs,
};

/// One unit's channels, each a capability implementation, assembled into a [`UnitIo`].
///
/// A failed read is replaced by the channel's fail-safe value from the channel table
/// ([`UnitInputs::substitute`]: the pot `NaN`, a wire break; the accelerometer `Some(NaN)`;
/// the alarm lines active; the monitor inactive; the hall counter its last good count), and
/// the channel is listed in [`UnitInputs::io_errors`].
///
/// Outputs are written in a safe order: throttle first, then brakes, direction, e-lock,
/// valves and the stepper. Every channel is attempted even when an earlier one fails.
#[derive(Debug)]
pub struct UnitPins<Ai, Ao, Di, Do, Pt, Pc> {
    /// Stroke potentiometer (pin 3).
    pub pot: Ai,
    /// Body accelerometer, if fitted.
    pub accel: Option<Ai>,
    /// Throttle (pin 4).
    pub throttle: Ao,
    /// Stepper phase-origin monitor (pin 5).
    pub stepper_monitor: Di,
    /// Stepper alarm (pin 6).
    pub stepper_alarm: Di,
    /// VEC200 fault LED line (added).
    pub motor_fault_led: Di,
    /// Hall counter (added).
    pub hall: Pc,
    /// Stepper pulse train (pin 7).
    pub stepper_pulses: Pt,
    /// Stepper direction (pin 14).
    pub stepper_direction: Do,
    /// Stepper activation (pin 15).
    pub stepper_enable: Do,
    /// Fill valve (pin 8).
    pub fill_valve: Do,
    /// Vent valve (pin 9).
    pub vent_valve: Do,
    /// Motor direction (pin 12).
    pub motor_direction: Do,
    /// Brake LOW (pin 10).
    pub brake_low: Do,
    /// Brake HIGH (pin 11).
    pub brake_high: Do,
    /// E-lock relay (pin 13).
    pub e_lock: Do,
    last: UnitInputs,
    failed_writes: ChannelSet,
}

impl<Ai, Ao, Di, Do, Pt, Pc> UnitPins<Ai, Ao, Di, Do, Pt, Pc>
where
    Ai: AnalogIn,
    Ao: AnalogOut,
    Di: DigitalIn,
    Do: DigitalOut,
    Pt: PulseTrain,
    Pc: PulseCounter,
{
    /// Assemble the channels. Digital outputs are given in the order
    /// `[stepper_direction, stepper_enable, fill_valve, vent_valve, motor_direction,
    /// brake_low, brake_high, e_lock]`; digital inputs as
    /// `\[stepper_monitor, stepper_alarm, motor_fault_led\]`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        pot: Ai,
        accel: Option<Ai>,
        throttle: Ao,
        digital_in: [Di; 3],
        hall: Pc,
        stepper_pulses: Pt,
        digital_out: [Do; 8],
    ) -> Self {
        let [stepper_monitor, stepper_alarm, motor_fault_led] = digital_in;
        let [
            stepper_direction,
            stepper_enable,
            fill_valve,
            vent_valve,
            motor_direction,
            brake_low,
            brake_high,
            e_lock,
        ] = digital_out;
        Self {
            pot,
            accel,
            throttle,
            stepper_monitor,
            stepper_alarm,
            motor_fault_led,
            hall,
            stepper_pulses,
            stepper_direction,
            stepper_enable,
            fill_valve,
            vent_valve,
            motor_direction,
            brake_low,
            brake_high,
            e_lock,
            last: UnitInputs::REST,
            failed_writes: ChannelSet::EMPTY,
        }
    }
}

impl<Ai, Ao, Di, Do, Pt, Pc> UnitIo for UnitPins<Ai, Ao, Di, Do, Pt, Pc>
where
    Ai: AnalogIn,
    Ao: AnalogOut,
    Di: DigitalIn,
    Do: DigitalOut,
    Pt: PulseTrain,
    Pc: PulseCounter,
{
    fn read_inputs(&mut self) -> UnitInputs {
        let last = self.last;
        let mut u = UnitInputs {
            io_errors: self.failed_writes,
            ..UnitInputs::REST
        };
        // Each channel's value, or its fail-safe value and its bit in `io_errors`.
        if self.pot.read_v().map(|v| u.pot_v = v).is_err() {
            u.substitute(Channel::Pot, &last);
        }
        if let Some(a) = self.accel.as_mut()
            && a.read_v().map(|v| u.accel_v = Some(v)).is_err()
        {
            u.substitute(Channel::Accel, &last);
        }
        let monitor = self.stepper_monitor.is_active();
        if monitor.map(|v| u.stepper_monitor = v).is_err() {
            u.substitute(Channel::StepperMonitor, &last);
        }
        let alarm = self.stepper_alarm.is_active();
        if alarm.map(|v| u.stepper_alarm = v).is_err() {
            u.substitute(Channel::StepperAlarm, &last);
        }
        let led = self.motor_fault_led.is_active();
        if led.map(|v| u.motor_fault_led = v).is_err() {
            u.substitute(Channel::MotorFaultLed, &last);
        }
        if self.hall.count().map(|v| u.hall_count = v).is_err() {
            u.substitute(Channel::Hall, &last);
        }
        self.last = u;
        u
    }

    fn write_outputs(&mut self, o: &UnitOutputs) -> Result<(), ChannelSet> {
        let mut failed = ChannelSet::EMPTY;
        let mut check = |r: Result<(), crate::IoErrorKind>, c: Channel| {
            if r.is_err() {
                failed.insert(c);
            }
        };
        check(self.throttle.write_v(o.throttle_v), Channel::Throttle);
        check(self.brake_high.set_active(o.brake_high), Channel::BrakeHigh);
        check(self.brake_low.set_active(o.brake_low), Channel::BrakeLow);
        check(
            self.motor_direction.set_active(o.motor_reverse),
            Channel::MotorDirection,
        );
        check(self.e_lock.set_active(o.e_lock), Channel::ELock);
        check(self.fill_valve.set_active(o.fill_valve), Channel::FillValve);
        check(self.vent_valve.set_active(o.vent_valve), Channel::VentValve);
        check(
            self.stepper_enable.set_active(o.stepper_enable),
            Channel::StepperEnable,
        );
        check(
            self.stepper_direction.set_active(o.stepper_closing),
            Channel::StepperDirection,
        );
        check(
            self.stepper_pulses
                .emit(o.stepper_pulses, o.stepper_rate_steps_per_s),
            Channel::StepperPulses,
        );
        self.failed_writes = failed;
        if failed.is_empty() {
            Ok(())
        } else {
            Err(failed)
        }
    }
}
