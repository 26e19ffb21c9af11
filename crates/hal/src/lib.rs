//! Hardware abstraction of one SDU suspension-drive unit: small fallible capability traits
//! and the two plain data frames the controller exchanges with the hardware once per tick.
//!
//! `#!\[no_std\]`, no allocation, no dependencies. The controller (`sdu-control`) and the
//! digital twin (`sdu-sim`, software in the loop) meet only here.
//!
//! ## The I/O of one unit
//! Declared once, in the channel table (`channel.rs`): see [`Channel`] for the list (thesis
//! §7.3.1, SPEC §4.1). [`Channel`], the frames [`UnitInputs`] and [`UnitOutputs`], their
//! rest, off and immediate-stop values, each input's fail-safe value
//! ([`UnitInputs::substitute`]) and the recorded columns ([`Recorded`]) all follow from it.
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
mod columns;
mod frames;
mod pins;
mod traits;
mod vehicle;

pub use channel::{Channel, ChannelSet, ChannelSetBits, IoErrorKind, UnitInputs, UnitOutputs};
pub use columns::{Cell, CellError, Column, ColumnKind, Recorded};
pub use frames::PlcLink;
pub use pins::UnitPins;
pub use traits::{AnalogIn, AnalogOut, DigitalIn, DigitalOut, PulseCounter, PulseTrain, UnitIo};
pub use vehicle::{Frame, LinkCounters, PanelInputs, VehicleIo};
