//! The per-tick data frames.

use crate::ChannelSet;

/// Snapshot of one unit's inputs, read once per control tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitInputs {
    /// Stroke potentiometer LP-50FP at the PLC analogue input \[V\]; 0–10 V over 0–50 mm
    /// (thesis eq. 7.2, d\[mm\] = 5·V). `NaN` when unreadable (treated as a wire break).
    pub pot_v: f64,
    /// Body vertical accelerometer output \[V\]; `None` when no accelerometer is fitted
    /// (it is optional, SPEC §4.1). `Some(NaN)` when fitted but unreadable.
    pub accel_v: Option<f64>,
    /// Stepper driver phase-origin monitor output (BS1D200P10, App. O), active = at origin.
    pub stepper_monitor: bool,
    /// Stepper driver alarm output, active = alarm.
    pub stepper_alarm: bool,
    /// Motor hall edge counter: cumulative, signed, wrapping \[edges\].
    pub hall_count: i32,
    /// VEC200 fault LED line, active = LED lit (App. Q Tables Q.4/Q.5 blink codes).
    pub motor_fault_led: bool,
    /// Channels whose last read (inputs) or last write (outputs) failed.
    pub io_errors: ChannelSet,
}

impl UnitInputs {
    /// A healthy unit at rest at `pot_v` with no accelerometer: no alarm, zero count.
    pub const fn at_rest(pot_v: f64) -> Self {
        Self {
            pot_v,
            accel_v: None,
            stepper_monitor: false,
            stepper_alarm: false,
            hall_count: 0,
            motor_fault_led: false,
            io_errors: ChannelSet::EMPTY,
        }
    }
}

/// One unit's outputs, written once per control tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitOutputs {
    /// Stepper pulses to emit during the coming tick \[pulses\].
    pub stepper_pulses: u16,
    /// Pulse rate for them \[steps/s\] (0 when no pulses).
    pub stepper_rate_steps_per_s: f64,
    /// Stepper direction: `true` = plunger moves in, orifice closes (firmer).
    pub stepper_closing: bool,
    /// Stepper driver activation (holding torque on).
    pub stepper_enable: bool,
    /// Fill valve open (gas in from the reservoir).
    pub fill_valve: bool,
    /// Vent valve open (gas out to the atmosphere).
    pub vent_valve: bool,
    /// Throttle at the PLC analogue output \[V\], 0–10 V (the VEC200 sees half, 0–5 V).
    pub throttle_v: f64,
    /// Motor direction pin: `false` = forward (0 V), `true` = reverse (5 V) (thesis §7.3.1).
    pub motor_reverse: bool,
    /// VEC200 brake LOW (weaker, regenerative).
    pub brake_low: bool,
    /// VEC200 brake HIGH (stronger).
    pub brake_high: bool,
    /// VEC200 e-lock: 48 V on the e-lock pin enables the controller.
    pub e_lock: bool,
}

impl UnitOutputs {
    /// The immediate-stop state (SPEC §4.5): throttle 0, brake HIGH, e-lock off, valves
    /// closed, no stepper pulses (the driver stays enabled so the plunger holds its place).
    pub const IMMEDIATE_STOP: UnitOutputs = UnitOutputs {
        stepper_pulses: 0,
        stepper_rate_steps_per_s: 0.0,
        stepper_closing: false,
        stepper_enable: true,
        fill_valve: false,
        vent_valve: false,
        throttle_v: 0.0,
        motor_reverse: false,
        brake_low: false,
        brake_high: true,
        e_lock: false,
    };

    /// Everything off and de-energised (power-up value before the first tick).
    pub const OFF: UnitOutputs = UnitOutputs {
        stepper_pulses: 0,
        stepper_rate_steps_per_s: 0.0,
        stepper_closing: false,
        stepper_enable: false,
        fill_valve: false,
        vent_valve: false,
        throttle_v: 0.0,
        motor_reverse: false,
        brake_low: false,
        brake_high: false,
        e_lock: false,
    };
}

/// The PLC's own evidence about the link, as the I/O layer judges it each tick: its
/// heartbeat watchdog, and whether it echoes the heartbeat the controller writes. The
/// judgement (the grace after the first heartbeat, the bound on the echo's lag) is the
/// link's (`sdu-io`); the reaction is the controller's (`PlcWatchdog`, `PlcHeartbeatLost`:
/// immediate stop, latched until reset).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PlcLink {
    /// The PLC reports its watchdog tripped, after it had seen the controller's heartbeat.
    pub watchdog_tripped: bool,
    /// The PLC's heartbeat echo lags the heartbeat written by more than the link's bound.
    pub heartbeat_lost: bool,
}

impl PlcLink {
    /// No PLC, or a PLC that sees every heartbeat.
    pub const HEALTHY: Self = Self {
        watchdog_tripped: false,
        heartbeat_lost: false,
    };
}
