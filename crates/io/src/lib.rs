//! The SDU controller's real I/O: the PLC's register map and the four units' I/O image
//! over Modbus TCP, behind [`sdu_hal::UnitIo`].
//!
//! Why a crate of its own (embedded-hal's split): the controller (`sdu-control`) sees only
//! `UnitInputs`/`UnitOutputs`; the protocol, the register addresses and the S7 raw formats
//! live here and nowhere else. The deployment it is made for (thesis §7.3.1, issue 13): the
//! controller runs as a Linux process on the vehicle computer and exchanges one I/O image
//! per tick with a Siemens S7-1200 that serves it with `MB_SERVER` and keeps the fast
//! hardware (pulse-train output, high-speed counters, analogue I/O); the same map serves a
//! Modbus TCP remote-I/O coupler.
//!
//! - [`map`]: the register map, typed configuration (`io.*`), validated, printable
//!   (`sdu io map`).
//! - [`plc`]: the PLC program's behaviour SDU assumes (watchdog, pulse release), as a
//!   model the HIL server runs.
//! - [`image`]: the codec between frames and registers (both sides: the controller's, and
//!   the PLC's that the HIL server and the test peers play).
//! - `modbus` (feature `modbus`, on by default): [`ModbusUnitIo`], the Modbus TCP client.
//! - `commission` (feature `modbus`): a plain register client for commissioning — both
//!   images read back (`sdu io read`), one output jogged with the heartbeat kept moving
//!   (`sdu io force`).
//! - [`plc_source`]: the PLC-side source that matches the map (`sdu io plc-source`).
//! - `server` (feature `server`): the PLC's side, a Modbus TCP server over a register bank
//!   with injectable link faults (the HIL server and the link tests).
//!
//! The PLC-side behaviour the map assumes (watchdog, safe outputs, pulse release) is in
//! `docs/io.md`.

#[cfg(feature = "modbus")]
pub mod commission;
pub mod image;
pub mod map;
#[cfg(feature = "modbus")]
pub mod modbus;
pub mod plc;
pub mod plc_source;
#[cfg(feature = "server")]
pub mod server;

pub use image::{Inputs, PanelInputs, PlcState};
pub use map::{
    ByteOrder, Direction, Format, IoParams, MapError, ModbusParams, PlcParams, Point, RegisterMap,
    WordOrder,
};
#[cfg(feature = "modbus")]
pub use modbus::{LinkError, LinkStats, ModbusUnitIo, UnitPort};
pub use plc::PlcProgram;
