//! Hardware abstraction of one SDU suspension-drive unit: small fallible capability traits
//! and the two plain data frames the controller exchanges with the hardware once per tick.
//!
//! `#!\[no_std\]`, no allocation, no dependencies. The controller (`sdu-control`) and the
//! digital twin (`sdu-sim`, software in the loop) meet only here.
//!
//! ## The I/O of one unit (thesis §7.3.1, SPEC §4.1)
//!
//! | channel | kind | thesis pin (§7.3.1) | frame field |
//! |---|---|---|---|
//! | stroke pot LP-50FP, 0–10 V | analogue in | 3 | [`UnitInputs::pot_v`] |
//! | stepper phase-origin monitor | digital in | 5 | [`UnitInputs::stepper_monitor`] |
//! | stepper alarm | digital in | 6 | [`UnitInputs::stepper_alarm`] |
//! | wheel speed, motor hall pulses | pulse counter | added (SPEC §4.1) | [`UnitInputs::hall_count`] |
//! | body vertical accelerometer (optional) | analogue in | added (SPEC §4.1) | [`UnitInputs::accel_v`] |
//! | VEC200 fault LED line | digital in | added (App. Q blink codes) | [`UnitInputs::motor_fault_led`] |
//! | motor throttle, PLC 0–10 V (VEC200 sees 0–5 V through a ½ divider) | analogue out | 4 | [`UnitOutputs::throttle_v`] |
//! | stepper pulse train | pulse train | 7 | [`UnitOutputs::stepper_pulses`] |
//! | fill valve (valve 1) | digital out | 8 | [`UnitOutputs::fill_valve`] |
//! | vent valve (valve 2) | digital out | 9 | [`UnitOutputs::vent_valve`] |
//! | brake LOW | digital out | 10 | [`UnitOutputs::brake_low`] |
//! | brake HIGH | digital out | 11 | [`UnitOutputs::brake_high`] |
//! | motor direction (0 V forward, 5 V reverse) | digital out | 12 | [`UnitOutputs::motor_reverse`] |
//! | motor e-lock (48 V relay) | digital out | 13 | [`UnitOutputs::e_lock`] |
//! | stepper direction | digital out | 14 | [`UnitOutputs::stepper_closing`] |
//! | stepper activation | digital out | 15 | [`UnitOutputs::stepper_enable`] |
//!
//! Which of the two valves fills and which vents is not stated in the thesis: valve 1 = fill
//! is assumed. The frames carry *logical* levels ("alarm active", "valve open"); electrical
//! inversion (open-collector outputs, opto-couplers) belongs to a backend.
//!
//! ## Two ways to plug in hardware
//! - Implement [`UnitIo`] directly (what the twin of the software-in-the-loop work is meant
//!   to do: fill a [`UnitInputs`] from its state and apply a [`UnitOutputs`]).
//! - Implement the per-channel capability traits ([`AnalogIn`], [`AnalogOut`], [`DigitalIn`],
//!   [`DigitalOut`], [`PulseTrain`], [`PulseCounter`]) and wrap them in [`UnitPins`], which
//!   implements [`UnitIo`]: a failed channel read is replaced by its fail-safe value and
//!   reported in [`UnitInputs::io_errors`], so the controller sees every failure.
//!
//! No protocol or register detail lives here.
#![no_std]

mod channel;
mod frames;
mod pins;
mod traits;
mod vehicle;

pub use channel::{Channel, ChannelSet, ChannelSetBits, IoErrorKind};
pub use frames::{PlcLink, UnitInputs, UnitOutputs};
pub use pins::UnitPins;
pub use traits::{AnalogIn, AnalogOut, DigitalIn, DigitalOut, PulseCounter, PulseTrain, UnitIo};
pub use vehicle::{Frame, LinkCounters, PanelInputs, VehicleIo};
