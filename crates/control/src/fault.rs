//! Typed faults, their reactions and latching (SPEC §4.5), and the VEC200 LED blink-code
//! decoder (thesis App. Q, Tables Q.4/Q.5).
//!
//! A fault has a *condition* (present or not, evaluated every tick) and, for latching
//! faults, a *latch* set when the condition appears. A fault is *active* while its
//! condition is present or its latch is set. A reset clears the latches of faults whose
//! condition is gone; it never clears a fault that is still present, and it never starts
//! motion by itself (a start request is needed after every reset).
//!
//! | fault | scope | detection | reaction | latch |
//! |---|---|---|---|---|
//! | `PotOpen` | unit | pot < 0.25 V (or unreadable) for 5 samples | degrade | until reset |
//! | `PotShort` | unit | pot > 9.75 V for 5 samples | degrade | until reset |
//! | `PotImplausible` | unit | 5 consecutive samples jumping faster than 5 m/s | degrade | until reset |
//! | `AccelOutOfRange` | unit | accelerometer outside 0.25–9.75 V for 5 samples (or unreadable) | warn; laws needing it fall back to fail-safe damping | until reset |
//! | `StepperAlarm` | unit | stepper driver alarm input for 3 samples (or unreadable) | degrade; driver disabled | until reset, then re-homing |
//! | `StepperPositionLost` | unit | phase-origin monitor disagrees with the step count for 20 ms at rest | degrade | until reset, then re-homing |
//! | `MotorController` | unit | VEC200 LED blink code seen twice in a row | per code (below) | until reset; e-lock held off while active |
//! | `LevellingTimeout` | unit | a levelling correction not settled after 30 s | warn; levelling off, valves shut | until reset |
//! | `IoChannel` | unit | hall counter or fault-LED read failed, or any output write failed | immediate stop | until reset |
//! | `CommandTimeout` | vehicle | no valid command for 0.5 s | controlled stop | self-clearing on a valid command |
//! | `CommandInvalid` | vehicle | a command with a non-finite component | controlled stop | self-clearing on a valid command |
//! | `EStop` | vehicle | e-stop input active | immediate stop | until reset with the e-stop released; then start |
//! | `LoopOverrun` | vehicle | a tick longer than 1.5 × the period (or an invalid dt) | warn; counted | self-clearing |
//! | `LoopOverrunPersistent` | vehicle | 5 consecutive overruns | controlled stop | until reset |
//! | `PlcWatchdog` | vehicle | the PLC reports its heartbeat watchdog tripped (it has zeroed the outputs) after it had seen the controller's heartbeat | immediate stop | until reset |
//! | `PlcHeartbeatLost` | vehicle | the PLC's heartbeat echo lags the heartbeat written by more than the link's bound (`io.modbus.echo_lag_max_ticks`): the outputs are not reaching it | immediate stop | until reset |
//!
//! Reactions, from mild to severe: *warn* (reported only), *degrade* (fail-safe damping on
//! the unit with the fault, vehicle speed limited to 0.3 m/s), *controlled stop* (twist
//! ramped to zero at the stop deceleration, then brake LOW), *immediate stop* (throttle 0,
//! brake HIGH, e-lock off on every unit).
//!
//! VEC200 codes (Tables Q.4/Q.5; reaction assumed):
//!
//! | blinks | fault | reaction |
//! |---|---|---|
//! | 1 | over-voltage | controlled stop |
//! | 2 | under-voltage | controlled stop |
//! | 3 | motor over-current (phase short) | immediate stop |
//! | 4 | stalling | controlled stop |
//! | 5 | hall input abnormal | controlled stop |
//! | 6 | MOSFET self-check abnormal | immediate stop |
//! | 7 | phase winding disconnected | immediate stop |
//! | 10 | power-on self-check abnormal | immediate stop |
//! | 11 | controller over-heat | controlled stop |
//! | 12 | throttle input abnormal | immediate stop |
//! | 13 | motor over-heat | controlled stop |
//! | other, or steadily lit | unrecognised | immediate stop |
//! | — (wheel-speed plausibility, `control.wheel.plausibility_error_rad_s` > 0) | the wheel does not follow its demand | immediate stop |

use sdu_params::Params;
/// How the vehicle reacts to a fault, ordered from mild to severe.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Reaction {
    /// No fault.
    None,
    /// Report only.
    Warn,
    /// Fail-safe damping on the faulty unit and the degraded speed limit.
    Degrade,
    /// Ramp to zero, then brake.
    ControlledStop,
    /// Throttle 0, brake HIGH, e-lock off.
    ImmediateStop,
}

impl Reaction {
    /// A short snake_case name.
    pub const fn name(self) -> &'static str {
        match self {
            Reaction::None => "none",
            Reaction::Warn => "warn",
            Reaction::Degrade => "degrade",
            Reaction::ControlledStop => "controlled_stop",
            Reaction::ImmediateStop => "immediate_stop",
        }
    }
}

/// Whether a fault is held after its condition disappears.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Latch {
    /// Active only while the condition is present.
    SelfClearing,
    /// Held until a reset after the condition has gone.
    UntilReset,
}

/// Where a fault is detected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// By one unit.
    Unit,
    /// By the vehicle controller.
    Vehicle,
}

/// The fault classes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum FaultCode {
    /// Pot below its window: wire break.
    PotOpen = 0,
    /// Pot above its window: short to supply.
    PotShort = 1,
    /// Pot jumps faster than the strut can move.
    PotImplausible = 2,
    /// Accelerometer outside its window or unreadable.
    AccelOutOfRange = 3,
    /// Stepper driver alarm.
    StepperAlarm = 4,
    /// Plunger steps lost (monitor check).
    StepperPositionLost = 5,
    /// VEC200 fault, code decoded from its LED.
    MotorController = 6,
    /// Levelling could not reach the ride height.
    LevellingTimeout = 7,
    /// An I/O channel failed (hall, fault LED, any output).
    IoChannel = 8,
    /// No valid command within the timeout.
    CommandTimeout = 9,
    /// A command with a non-finite component.
    CommandInvalid = 10,
    /// Emergency stop.
    EStop = 11,
    /// A control tick overran its period.
    LoopOverrun = 12,
    /// Consecutive overruns.
    LoopOverrunPersistent = 13,
    /// The PLC's heartbeat watchdog tripped: it holds the outputs safe.
    PlcWatchdog = 14,
    /// The PLC does not echo the controller's heartbeat: the outputs are not reaching it.
    PlcHeartbeatLost = 15,
}

/// Static description of a fault class.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FaultInfo {
    /// Reaction (for `MotorController`, the most severe of its codes; see [`Vec200Fault::reaction`]).
    pub reaction: Reaction,
    /// Latching rule.
    pub latch: Latch,
    /// Detected by a unit or by the vehicle.
    pub scope: Scope,
    /// snake_case name.
    pub name: &'static str,
}

impl FaultCode {
    /// Every fault class, in discriminant order.
    pub const ALL: [FaultCode; 16] = [
        FaultCode::PotOpen,
        FaultCode::PotShort,
        FaultCode::PotImplausible,
        FaultCode::AccelOutOfRange,
        FaultCode::StepperAlarm,
        FaultCode::StepperPositionLost,
        FaultCode::MotorController,
        FaultCode::LevellingTimeout,
        FaultCode::IoChannel,
        FaultCode::CommandTimeout,
        FaultCode::CommandInvalid,
        FaultCode::EStop,
        FaultCode::LoopOverrun,
        FaultCode::LoopOverrunPersistent,
        FaultCode::PlcWatchdog,
        FaultCode::PlcHeartbeatLost,
    ];

    /// The fault table (module docs).
    pub const fn info(self) -> FaultInfo {
        use FaultCode::*;
        use Latch::*;
        use Reaction::*;
        let (reaction, latch, scope, name) = match self {
            PotOpen => (Degrade, UntilReset, Scope::Unit, "pot_open"),
            PotShort => (Degrade, UntilReset, Scope::Unit, "pot_short"),
            PotImplausible => (Degrade, UntilReset, Scope::Unit, "pot_implausible"),
            AccelOutOfRange => (Warn, UntilReset, Scope::Unit, "accel_out_of_range"),
            StepperAlarm => (Degrade, UntilReset, Scope::Unit, "stepper_alarm"),
            StepperPositionLost => (Degrade, UntilReset, Scope::Unit, "stepper_position_lost"),
            MotorController => (ImmediateStop, UntilReset, Scope::Unit, "motor_controller"),
            LevellingTimeout => (Warn, UntilReset, Scope::Unit, "levelling_timeout"),
            IoChannel => (ImmediateStop, UntilReset, Scope::Unit, "io_channel"),
            CommandTimeout => (
                ControlledStop,
                SelfClearing,
                Scope::Vehicle,
                "command_timeout",
            ),
            CommandInvalid => (
                ControlledStop,
                SelfClearing,
                Scope::Vehicle,
                "command_invalid",
            ),
            EStop => (ImmediateStop, UntilReset, Scope::Vehicle, "e_stop"),
            LoopOverrun => (Warn, SelfClearing, Scope::Vehicle, "loop_overrun"),
            LoopOverrunPersistent => (
                ControlledStop,
                UntilReset,
                Scope::Vehicle,
                "loop_overrun_persistent",
            ),
            PlcWatchdog => (ImmediateStop, UntilReset, Scope::Vehicle, "plc_watchdog"),
            PlcHeartbeatLost => (
                ImmediateStop,
                UntilReset,
                Scope::Vehicle,
                "plc_heartbeat_lost",
            ),
        };
        FaultInfo {
            reaction,
            latch,
            scope,
            name,
        }
    }

    const fn bit(self) -> u16 {
        1 << self as u16
    }
}

/// A VEC200 fault, decoded from the LED blink count (thesis App. Q, Tables Q.4/Q.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Vec200Fault {
    /// 1 blink: battery voltage above its limit.
    OverVoltage,
    /// 2: battery voltage below its limit.
    UnderVoltage,
    /// 3: motor phase short-circuit or phase-to-ground short.
    MotorOverCurrent,
    /// 4: motor stalled for longer than its limit.
    Stalling,
    /// 5: hall input abnormal.
    Hall,
    /// 6: MOSFET self-check abnormal.
    Mosfet,
    /// 7: a motor phase is disconnected.
    PhaseDisconnect,
    /// 10: power-on self-check abnormal.
    SelfCheck,
    /// 11: controller over-temperature.
    ControllerOverheat,
    /// 12: throttle input abnormal.
    Throttle,
    /// 13: motor over-temperature.
    MotorOverheat,
    /// A count not in the tables (0 = LED steadily lit).
    Unrecognised(u8),
    /// Not an LED code: the controller's wheel-speed plausibility check found the wheel
    /// lagging its target while driven towards it (the VEC200 gives no torque), long
    /// before the LED's code is decoded (`control.wheel.plausibility_error_rad_s`).
    WheelNotFollowing,
}

impl Vec200Fault {
    /// Decode a blink count.
    pub const fn from_blinks(n: u8) -> Self {
        match n {
            1 => Vec200Fault::OverVoltage,
            2 => Vec200Fault::UnderVoltage,
            3 => Vec200Fault::MotorOverCurrent,
            4 => Vec200Fault::Stalling,
            5 => Vec200Fault::Hall,
            6 => Vec200Fault::Mosfet,
            7 => Vec200Fault::PhaseDisconnect,
            10 => Vec200Fault::SelfCheck,
            11 => Vec200Fault::ControllerOverheat,
            12 => Vec200Fault::Throttle,
            13 => Vec200Fault::MotorOverheat,
            other => Vec200Fault::Unrecognised(other),
        }
    }

    /// The blink count of the code.
    pub const fn blinks(self) -> u8 {
        match self {
            Vec200Fault::OverVoltage => 1,
            Vec200Fault::UnderVoltage => 2,
            Vec200Fault::MotorOverCurrent => 3,
            Vec200Fault::Stalling => 4,
            Vec200Fault::Hall => 5,
            Vec200Fault::Mosfet => 6,
            Vec200Fault::PhaseDisconnect => 7,
            Vec200Fault::SelfCheck => 10,
            Vec200Fault::ControllerOverheat => 11,
            Vec200Fault::Throttle => 12,
            Vec200Fault::MotorOverheat => 13,
            Vec200Fault::Unrecognised(n) => n,
            // Not an LED code (the controller's own finding): no blinks.
            Vec200Fault::WheelNotFollowing => 0,
        }
    }

    /// Reaction (assumed; module docs): immediate stop where the power stage or the command
    /// path is broken, controlled stop where the controller only protects itself.
    pub const fn reaction(self) -> Reaction {
        match self {
            Vec200Fault::OverVoltage
            | Vec200Fault::UnderVoltage
            | Vec200Fault::Stalling
            | Vec200Fault::Hall
            | Vec200Fault::ControllerOverheat
            | Vec200Fault::MotorOverheat => Reaction::ControlledStop,
            Vec200Fault::MotorOverCurrent
            | Vec200Fault::Mosfet
            | Vec200Fault::PhaseDisconnect
            | Vec200Fault::SelfCheck
            | Vec200Fault::Throttle
            | Vec200Fault::Unrecognised(_)
            | Vec200Fault::WheelNotFollowing => Reaction::ImmediateStop,
        }
    }

    /// Table Q.4/Q.5 description.
    pub const fn description(self) -> &'static str {
        match self {
            Vec200Fault::OverVoltage => "battery voltage is higher than default value",
            Vec200Fault::UnderVoltage => "battery voltage is lower than default value",
            Vec200Fault::MotorOverCurrent => {
                "motor phase is short-circuited or phase to ground is short-circuited"
            }
            Vec200Fault::Stalling => "motor stalling time is over default value",
            Vec200Fault::Hall => "HALL input is abnormal",
            Vec200Fault::Mosfet => "MOSFET self-checking is abnormal",
            Vec200Fault::PhaseDisconnect => "one of the motor phases is disconnected",
            Vec200Fault::SelfCheck => "system internal power-on self-checking is abnormal",
            Vec200Fault::ControllerOverheat => {
                "controller operation temperature is higher than default value"
            }
            Vec200Fault::Throttle => "throttle input is abnormal",
            Vec200Fault::MotorOverheat => "motor temperature is higher than default value",
            Vec200Fault::Unrecognised(_) => "blink code not in Tables Q.4/Q.5",
            Vec200Fault::WheelNotFollowing => {
                "the wheel does not follow its torque demand (wheel-speed plausibility)"
            }
        }
    }
}

/// The faults of one unit or of the vehicle: conditions, latches, the decoded motor code
/// and occurrence counters. Allocation-free (bit masks).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FaultSet {
    present: u16,
    latched: u16,
    motor: Option<Vec200Fault>,
    occurrences: [u16; 16],
}

impl FaultSet {
    /// No fault.
    pub const fn new() -> Self {
        Self {
            present: 0,
            latched: 0,
            motor: None,
            occurrences: [0; 16],
        }
    }

    /// Set the condition of `code` for this tick (latching faults latch on `true`).
    pub fn set(&mut self, code: FaultCode, present: bool) {
        let b = code.bit();
        if present {
            if self.present & b == 0 {
                let n = &mut self.occurrences[code as usize];
                *n = n.saturating_add(1);
            }
            self.present |= b;
            if matches!(code.info().latch, Latch::UntilReset) {
                self.latched |= b;
            }
        } else {
            self.present &= !b;
        }
    }

    /// Set the motor-controller condition with its decoded code.
    pub fn set_motor(&mut self, code: Option<Vec200Fault>) {
        if let Some(c) = code {
            // Keep the most severe code seen while latched.
            let keep = match self.motor {
                Some(old) if self.is_active(FaultCode::MotorController) => {
                    if c.reaction() >= old.reaction() {
                        c
                    } else {
                        old
                    }
                }
                _ => c,
            };
            self.motor = Some(keep);
        }
        self.set(FaultCode::MotorController, code.is_some());
    }

    /// True while the condition of `code` is present.
    pub const fn is_present(&self, code: FaultCode) -> bool {
        self.present & code.bit() != 0
    }

    /// True while `code` is active (present or latched).
    pub const fn is_active(&self, code: FaultCode) -> bool {
        (self.present | self.latched) & code.bit() != 0
    }

    /// True while `code` is latched.
    pub const fn is_latched(&self, code: FaultCode) -> bool {
        self.latched & code.bit() != 0
    }

    /// True when no fault is active.
    pub const fn is_clear(&self) -> bool {
        self.present | self.latched == 0
    }

    /// The decoded VEC200 code of the (last) motor-controller fault.
    pub const fn motor_fault(&self) -> Option<Vec200Fault> {
        self.motor
    }

    /// Times the condition of `code` has appeared.
    pub const fn occurrences(&self, code: FaultCode) -> u16 {
        self.occurrences[code as usize]
    }

    /// The reaction of one active fault.
    pub fn reaction_of(&self, code: FaultCode) -> Reaction {
        if !self.is_active(code) {
            return Reaction::None;
        }
        match (code, self.motor) {
            (FaultCode::MotorController, Some(m)) => m.reaction(),
            _ => code.info().reaction,
        }
    }

    /// The most severe reaction over the active faults.
    pub fn reaction(&self) -> Reaction {
        FaultCode::ALL
            .iter()
            .map(|&c| self.reaction_of(c))
            .max()
            .unwrap_or(Reaction::None)
    }

    /// The active faults.
    pub fn active(&self) -> impl Iterator<Item = FaultCode> + '_ {
        FaultCode::ALL.into_iter().filter(|&c| self.is_active(c))
    }

    /// Reset: clear the latches of faults whose condition is gone. Returns the faults that
    /// were cleared.
    pub fn reset(&mut self) -> FaultSet {
        let cleared = self.latched & !self.present;
        self.latched &= self.present;
        if cleared & FaultCode::MotorController.bit() != 0 {
            self.motor = None;
        }
        FaultSet {
            present: 0,
            latched: cleared,
            motor: None,
            occurrences: [0; 16],
        }
    }
}

/// Timing of the VEC200 fault LED (not published: assumed).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BlinkParams {
    /// Shortest accepted VEC200 LED on or off phase.
    #[param(
        default = 0.05,
        unit = "s",
        range = "(0, 60]",
        source = "assumed: glitch filter"
    )]
    pub min_phase_s: f64,
    /// An LED off phase this long ends a burst of blinks.
    #[param(
        default = 1.2,
        unit = "s",
        range = "(0, 60]",
        source = "assumed: between the 0.5 s blink gap and the 2 s burst pause"
    )]
    pub burst_gap_s: f64,
    /// LED lit this long without blinking: steadily lit.
    #[param(default = 3.0, unit = "s", range = "(0, 60]", source = "assumed")]
    pub steady_on_s: f64,
    /// No blink for this long: the code is gone.
    #[param(
        default = 4.0,
        unit = "s",
        range = "(0, 60]",
        source = "assumed: one pause plus one blink"
    )]
    pub clear_after_s: f64,
}

/// Counts LED blinks into bursts; a code is confirmed when two consecutive bursts agree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlinkDecoder {
    /// Parameters.
    pub params: BlinkParams,
    stable: bool,
    raw: bool,
    raw_s: f64,
    stable_s: f64,
    count: u8,
    last_burst: Option<u8>,
    confirmed: Option<Vec200Fault>,
    since_rise_s: f64,
}

impl BlinkDecoder {
    /// A decoder with the LED dark.
    pub const fn new(params: BlinkParams) -> Self {
        Self {
            params,
            stable: false,
            raw: false,
            raw_s: 0.0,
            stable_s: 0.0,
            count: 0,
            last_burst: None,
            confirmed: None,
            since_rise_s: 0.0,
        }
    }

    /// Sample the LED line; returns the code present now (`None` when none).
    pub fn update(&mut self, led: bool, dt_s: f64) -> Option<Vec200Fault> {
        let p = self.params;
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        if led != self.raw {
            self.raw = led;
            self.raw_s = 0.0;
        }
        self.raw_s += dt;
        self.stable_s += dt;
        self.since_rise_s += dt;
        if self.raw != self.stable && self.raw_s >= p.min_phase_s - 1e-12 {
            self.stable = self.raw;
            self.stable_s = self.raw_s;
            if self.stable {
                self.count = self.count.saturating_add(1);
                self.since_rise_s = self.raw_s;
            }
        }
        if !self.stable && self.count > 0 && self.stable_s >= p.burst_gap_s {
            if self.last_burst == Some(self.count) {
                self.confirmed = Some(Vec200Fault::from_blinks(self.count));
            }
            self.last_burst = Some(self.count);
            self.count = 0;
        }
        if self.stable && self.stable_s >= p.steady_on_s {
            self.confirmed = Some(Vec200Fault::Unrecognised(0));
            self.count = 0;
            self.last_burst = None;
            self.since_rise_s = 0.0;
        }
        if !self.stable && self.since_rise_s >= p.clear_after_s {
            self.confirmed = None;
            self.last_burst = None;
            self.count = 0;
        }
        self.confirmed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Drive the decoder with `bursts` bursts of `n` blinks (0.5 s on, 0.5 s off, 2 s pause).
    fn blink(d: &mut BlinkDecoder, n: u8, bursts: usize) -> Option<Vec200Fault> {
        let dt = 0.01;
        let mut out = None;
        for _ in 0..bursts {
            for _ in 0..n {
                for _ in 0..50 {
                    out = d.update(true, dt);
                }
                for _ in 0..50 {
                    out = d.update(false, dt);
                }
            }
            for _ in 0..200 {
                out = d.update(false, dt);
            }
        }
        out
    }

    #[test]
    fn every_table_q4_q5_code_decodes() {
        let table = [
            (1, Vec200Fault::OverVoltage),
            (2, Vec200Fault::UnderVoltage),
            (3, Vec200Fault::MotorOverCurrent),
            (13, Vec200Fault::MotorOverheat),
            (4, Vec200Fault::Stalling),
            (5, Vec200Fault::Hall),
            (6, Vec200Fault::Mosfet),
            (7, Vec200Fault::PhaseDisconnect),
            (10, Vec200Fault::SelfCheck),
            (11, Vec200Fault::ControllerOverheat),
            (12, Vec200Fault::Throttle),
        ];
        for (n, f) in table {
            assert_eq!(Vec200Fault::from_blinks(n), f);
            assert_eq!(f.blinks(), n);
            let mut d = BlinkDecoder::new(BlinkParams::THESIS);
            assert_eq!(blink(&mut d, n, 1), None, "one burst is not enough");
            assert_eq!(blink(&mut d, n, 1), Some(f), "{n} blinks");
        }
        assert_eq!(Vec200Fault::from_blinks(8), Vec200Fault::Unrecognised(8));
    }

    #[test]
    fn glitches_steady_light_and_clearing() {
        let p = BlinkParams::THESIS;
        let mut d = BlinkDecoder::new(p);
        // 20 ms glitches are ignored.
        for _ in 0..20 {
            d.update(true, 0.01);
            d.update(true, 0.01);
            for _ in 0..100 {
                d.update(false, 0.01);
            }
        }
        assert_eq!(d.update(false, 0.01), None);
        // Disagreeing bursts do not confirm.
        let mut d = BlinkDecoder::new(p);
        blink(&mut d, 3, 1);
        assert_eq!(blink(&mut d, 4, 1), None);
        assert_eq!(blink(&mut d, 4, 1), Some(Vec200Fault::Stalling));
        // Dark for the clear time: gone.
        for _ in 0..400 {
            d.update(false, 0.01);
        }
        assert_eq!(d.update(false, 0.01), None);
        // Steadily lit.
        let mut d = BlinkDecoder::new(p);
        let mut out = None;
        for _ in 0..301 {
            out = d.update(true, 0.01);
        }
        assert_eq!(out, Some(Vec200Fault::Unrecognised(0)));
    }

    extern crate std;
    use std::string::String;

    /// `CamelCase` → `camel_case`.
    fn snake(camel: &str) -> String {
        let mut out = String::new();
        for (k, c) in camel.chars().enumerate() {
            if c.is_ascii_uppercase() && k > 0 {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        }
        out
    }

    #[test]
    fn reaction_names_are_the_snake_case_variant_names() {
        use Reaction::*;
        for r in [None, Warn, Degrade, ControlledStop, ImmediateStop] {
            assert_eq!(r.name(), snake(&std::format!("{r:?}")));
        }
    }

    #[test]
    fn descriptions_are_those_of_tables_q4_q5() {
        use Vec200Fault::*;
        // Thesis App. Q, Tables Q.4 and Q.5, "Description" column.
        let table = [
            (OverVoltage, "Battery voltage is higher than default value"),
            (UnderVoltage, "Battery voltage is lower than default value"),
            (
                MotorOverCurrent,
                "Motor phase is short-circuited or phase to ground is short-circuited",
            ),
            (
                MotorOverheat,
                "Motor temperature is higher than default value",
            ),
            (Stalling, "Motor stalling time is over default value"),
            (Hall, "HALL input is abnormal"),
            (Mosfet, "MOSFET self-checking is abnormal"),
            (
                SelfCheck,
                "System internal power-on self-checking is abnormal",
            ),
            (
                ControllerOverheat,
                "Controller operation temperature is higher than default value",
            ),
            (Throttle, "Throttle input is abnormal"),
        ];
        for (f, text) in table {
            assert!(
                f.description().eq_ignore_ascii_case(text),
                "{f:?}: {:?}",
                f.description()
            );
        }
        // The table's "One of the motor phase is disconnected", grammar mended.
        assert!(
            PhaseDisconnect
                .description()
                .contains("motor phases is disconnected")
        );
        let other = Unrecognised(8).description();
        assert!(!other.is_empty() && table.iter().all(|(f, _)| f.description() != other));
    }

    #[test]
    fn presence_latch_and_activity_are_reported_separately() {
        use FaultCode::*;
        let mut f = FaultSet::new();
        assert!(f.is_clear());
        for c in FaultCode::ALL {
            assert!(
                !f.is_present(c) && !f.is_latched(c) && !f.is_active(c),
                "{c:?}"
            );
        }
        // A latching fault: present, latched and active while its condition holds...
        f.set(PotOpen, true);
        assert!(f.is_present(PotOpen) && f.is_latched(PotOpen) && f.is_active(PotOpen));
        assert!(!f.is_clear());
        // ...then latched and active, no longer present.
        f.set(PotOpen, false);
        assert!(!f.is_present(PotOpen) && f.is_latched(PotOpen) && f.is_active(PotOpen));
        assert!(!f.is_clear(), "a latch alone is a fault");
        // A self-clearing fault is never latched.
        f.set(LoopOverrun, true);
        assert!(f.is_present(LoopOverrun) && !f.is_latched(LoopOverrun));
        f.set(LoopOverrun, false);
        assert!(!f.is_active(LoopOverrun));
        // Other codes untouched.
        for c in FaultCode::ALL.into_iter().filter(|&c| c != PotOpen) {
            assert!(
                !f.is_present(c) && !f.is_latched(c) && !f.is_active(c),
                "{c:?}"
            );
        }
        f.reset();
        assert!(f.is_clear());
        // A self-clearing condition alone is a fault too, while present.
        f.set(CommandTimeout, true);
        assert!(!f.is_clear());
    }

    #[test]
    fn occurrences_count_each_appearance_of_a_condition() {
        use FaultCode::*;
        let mut f = FaultSet::new();
        assert_eq!(f.occurrences(PotShort), 0);
        // Three appearances, each held for a few ticks.
        for _ in 0..3 {
            for _ in 0..4 {
                f.set(PotShort, true);
            }
            f.set(PotShort, false);
        }
        assert_eq!(f.occurrences(PotShort), 3);
        assert_eq!(f.occurrences(PotOpen), 0);
        // A reset clears the latch, not the count.
        f.reset();
        assert_eq!(f.occurrences(PotShort), 3);
    }

    #[test]
    fn a_reset_while_the_vec200_still_blinks_keeps_its_code() {
        let mut f = FaultSet::new();
        f.set_motor(Some(Vec200Fault::Stalling));
        let cleared = f.reset();
        assert!(
            cleared.is_clear(),
            "nothing cleared: the code is still present"
        );
        assert_eq!(f.motor_fault(), Some(Vec200Fault::Stalling));
        // Its own (controlled-stop) reaction, not the class's worst case (immediate stop).
        assert_eq!(f.reaction(), Reaction::ControlledStop);
        // Once gone, the reset clears it.
        f.set_motor(None);
        assert!(f.reset().is_active(FaultCode::MotorController));
        assert_eq!((f.motor_fault(), f.reaction()), (None, Reaction::None));
    }

    #[test]
    fn a_led_phase_counts_from_the_minimum_phase_length_on() {
        // 10 ms samples, 50 ms minimum phase: blinks of 5 samples on and 5 off are blinks,
        // of 4 on and 4 off glitches. Bursts of 3, then a 2 s pause; two bursts confirm.
        let p = BlinkParams::THESIS;
        let dt = 0.01;
        let samples = libm::round(p.min_phase_s / dt) as usize;
        assert_eq!(samples, 5);
        for (len, expect) in [
            (samples, Some(Vec200Fault::MotorOverCurrent)),
            (samples - 1, None),
        ] {
            let mut d = BlinkDecoder::new(p);
            let mut out = None;
            for _ in 0..2 {
                for _ in 0..3 {
                    for _ in 0..len {
                        out = d.update(true, dt);
                    }
                    for _ in 0..len {
                        out = d.update(false, dt);
                    }
                }
                for _ in 0..200 {
                    out = d.update(false, dt);
                }
            }
            assert_eq!(out, expect, "phases of {len} samples");
        }
    }

    #[test]
    fn latching_and_reset_rules() {
        let mut f = FaultSet::new();
        f.set(FaultCode::PotOpen, true);
        f.set(FaultCode::CommandTimeout, true);
        assert_eq!(f.reaction(), Reaction::ControlledStop);
        f.set(FaultCode::PotOpen, false);
        f.set(FaultCode::CommandTimeout, false);
        assert!(f.is_active(FaultCode::PotOpen), "latched");
        assert!(!f.is_active(FaultCode::CommandTimeout), "self-clearing");
        assert_eq!(f.reaction(), Reaction::Degrade);
        // A reset while the condition is present does not clear it.
        f.set(FaultCode::EStop, true);
        let cleared = f.reset();
        assert!(cleared.is_active(FaultCode::PotOpen) && !cleared.is_active(FaultCode::EStop));
        assert!(f.is_active(FaultCode::EStop) && !f.is_active(FaultCode::PotOpen));
        f.set(FaultCode::EStop, false);
        assert!(f.is_active(FaultCode::EStop));
        f.reset();
        assert!(f.is_clear());
        assert_eq!(f.occurrences(FaultCode::EStop), 1);
    }

    #[test]
    fn motor_fault_reaction_follows_the_code() {
        let mut f = FaultSet::new();
        f.set_motor(Some(Vec200Fault::Stalling));
        assert_eq!(f.reaction(), Reaction::ControlledStop);
        f.set_motor(Some(Vec200Fault::MotorOverCurrent));
        assert_eq!(f.reaction(), Reaction::ImmediateStop);
        // A milder later code does not hide the severe one while latched.
        f.set_motor(Some(Vec200Fault::UnderVoltage));
        assert_eq!(f.motor_fault(), Some(Vec200Fault::MotorOverCurrent));
        f.set_motor(None);
        assert_eq!(f.reaction(), Reaction::ImmediateStop);
        f.reset();
        assert_eq!((f.reaction(), f.motor_fault()), (Reaction::None, None));
    }
}
