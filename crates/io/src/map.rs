//! The register map: where every channel of every unit sits in the PLC's Modbus holding
//! registers, in which format, with which scaling and bit.
//!
//! Why a map in configuration: the PLC program (a data block served by the S7-1200's
//! `MB_SERVER`, or a Modbus TCP remote-I/O coupler) is written by the people who build the
//! unit, not by SDU; the map says what SDU expects and lets them move things. The default
//! (the `[io.map]` tables of `thesis-unit.toml`) mirrors one S7-1200 data block: the input
//! image (PLC → controller) at holding register 0, the output image (controller → PLC)
//! right after it, each small enough for one request (at most 125 registers, the
//! `MB_CLIENT`/`MB_SERVER` limit).
//!
//! Layout: an image starts with its vehicle words (PLC status, heartbeat echo, panel
//! buttons; the controller's heartbeat), then one block per unit (FL, FR, RL, RR) at a
//! fixed stride; a channel's address is `image start + first unit block + unit × stride +
//! the channel's offset`. Every register is one 16-bit word; a counter is two words, high
//! word first (an S7 `DINT` in a data block) unless `io.map.word_order` says the low word
//! comes first, and every word goes over the wire as Modbus has it (high byte first) unless
//! `io.map.byte_order` says the device swaps the two bytes. Why both are keys: an S7 data
//! block is big-endian throughout, but remote-I/O couplers and gateways differ, and a
//! wrong order is only seen on commissioning (`sdu io read`), as a hall count that jumps by
//! 65536 or a pot that reads 256 times its value.

use sdu_hal::{Channel, ChannelSet, ChannelSetBits, UnitInputs, UnitOutputs};
use sdu_params::{Choice, Params};

/// Which word of a 32-bit value (the hall counter) comes first (`io.map.word_order`).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Choice, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum WordOrder {
    /// The high word in the lower register, as an S7 data block stores a DINT.
    #[default]
    HighFirst,
    /// The low word in the lower register (some couplers and gateways).
    LowFirst,
}

/// The order of the two bytes of every register as the device holds them
/// (`io.map.byte_order`).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Choice, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum ByteOrder {
    /// High byte first, as Modbus sends a register and an S7 stores a word.
    #[default]
    BigEndian,
    /// The two bytes of every register swapped (a little-endian device behind a gateway
    /// that copies bytes): every word, bit words included, is swapped on both sides.
    Swapped,
}

impl WordOrder {
    /// The two registers of `v`, in register order.
    pub const fn split(self, v: i32) -> [u16; 2] {
        let v = v as u32;
        let (hi, lo) = ((v >> 16) as u16, v as u16);
        match self {
            WordOrder::HighFirst => [hi, lo],
            WordOrder::LowFirst => [lo, hi],
        }
    }

    /// The value of two registers `r` (in register order).
    pub const fn join(self, r: [u16; 2]) -> i32 {
        let (hi, lo) = match self {
            WordOrder::HighFirst => (r[0], r[1]),
            WordOrder::LowFirst => (r[1], r[0]),
        };
        (((hi as u32) << 16) | lo as u32) as i32
    }
}

impl ByteOrder {
    /// A register as the wire has it ↔ the word the device means (the same swap both ways).
    pub const fn apply(self, w: u16) -> u16 {
        match self {
            ByteOrder::BigEndian => w,
            ByteOrder::Swapped => w.swap_bytes(),
        }
    }
}

/// The number of units a vehicle carries (FL, FR, RL, RR).
pub const UNITS: usize = 4;

/// The most registers one Modbus read may ask for (Modbus application protocol v1.1b3
/// §6.3; the S7-1200 `MB_CLIENT` limit, `NOTES-dependencies.md`).
pub const MAX_READ_REGISTERS: u16 = 125;

/// The most registers one Modbus write-multiple may carry (§6.12).
pub const MAX_WRITE_REGISTERS: u16 = 123;

/// The unit names in image order.
pub const UNIT_NAMES: [&str; UNITS] = ["fl", "fr", "rl", "rr"];

/// The Modbus TCP link (`io.modbus.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct ModbusParams {
    /// Modbus unit identifier of the server (the S7-1200 MB_SERVER answers any; a coupler or gateway checks it).
    #[param(
        default = 255,
        unit = "-",
        range = "[0, 255]",
        source = "Modbus messaging on TCP/IP v1.0b §4.4.2: 255 (or 0) addresses the server itself"
    )]
    pub unit_id: u8,
    /// An exchange (one request and its response) later than this fails: its channels go into io_errors for that tick.
    #[param(
        default = 0.004,
        unit = "s",
        range = "[0.0001, 10]",
        source = "assumed: an S7-1200 answers within one PLC cycle (a few ms); below the controller's command timeout"
    )]
    pub timeout_s: f64,
    /// After a failed connection attempt (nothing listening, host unreachable) the next one is made no sooner than this (0: at every exchange). A connection that fails is reopened at the next exchange at once, so that the safe image still goes out on the same tick.
    #[param(
        default = 0.0,
        unit = "s",
        range = "[0, 60]",
        source = "assumed: 0, a connect attempt every exchange while the PLC is away (a refused one costs microseconds, an unreachable host one timeout: two fit the tick by the timeout rule)"
    )]
    pub reconnect_period_s: f64,
    /// For this long after the last good exchange a failed one is bridged: the frame is held (the controller is not stepped on the repeated image and its last outputs go out again, without a new stepper burst), and the link reconnects at once; past it every failure is reported (0: at once).
    #[param(
        default = 0.0,
        unit = "s",
        range = "[0, 0.05]",
        source = "assumed: 0 by default, the conservative choice (a lost frame stops the vehicle); at most the PLC watchdog's default 50 ms, beyond which the PLC zeroes the outputs anyway (docs/io.md)"
    )]
    pub hold_s: f64,
    /// The PLC's heartbeat echo may lag the heartbeat written by at most this many ticks; more is the PlcHeartbeatLost fault (immediate stop). It is also the grace after the first heartbeat before the PLC's watchdog bit counts (PlcWatchdog).
    #[param(
        default = 5,
        unit = "ticks",
        range = "[1, 1000]",
        source = "assumed: 5 ticks, the PLC watchdog's 50 ms at sdu run's 100 Hz (a PLC cycling within a tick echoes at once)"
    )]
    pub echo_lag_max_ticks: u16,
}

/// The analogue format (`io.map.analog.*`): S7 raw integers for a 0–10 V channel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct AnalogFormat {
    /// Raw value at the channel's full-scale voltage (the rated range's end).
    #[param(
        default = 27648,
        unit = "-",
        range = "[1, 32767]",
        source = "Siemens S7-1200 system manual, analogue value representation: 27648 = 10 V"
    )]
    pub raw_full_scale: u16,
    /// Voltage at raw_full_scale.
    #[param(
        default = 10.0,
        unit = "V",
        range = "(0, 100]",
        source = "S7-1200 SM 1231/1232, 0–10 V range"
    )]
    pub full_scale_v: f64,
    /// Largest raw input value that is still a measurement; above it the PLC reports overflow (32767) or a wire break.
    #[param(
        default = 32511,
        unit = "-",
        range = "[1, 32767]",
        source = "Siemens S7-1200 system manual: 27649..32511 is the overshoot range, 32767 overflow"
    )]
    pub raw_max_valid: u16,
}

/// The vehicle words of the input image (`io.map.vehicle_inputs.*`: offsets from the
/// input image's start).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct VehicleInputWords {
    /// PLC status word (bit: io.map.bits.watchdog_tripped).
    #[param(
        default = 0,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub plc_status: u16,
    /// The last controller heartbeat the PLC saw (its watchdog's view).
    #[param(
        default = 1,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub heartbeat_echo: u16,
    /// Operator panel and safety-relay word (bits: io.map.bits.estop_open, start, stop, reset).
    #[param(
        default = 2,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub panel: u16,
}

/// The vehicle words of the output image (`io.map.vehicle_outputs.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct VehicleOutputWords {
    /// Controller heartbeat: +1 every tick; the PLC's watchdog zeroes the outputs when it stops changing, and a new value releases that tick's stepper pulses.
    #[param(
        default = 0,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub heartbeat: u16,
}

/// One unit's input block (`io.map.unit_inputs.*`: offsets within the block).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct UnitInputWords {
    /// Stroke pot, S7 analogue raw (io.map.analog).
    #[param(
        default = 0,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub pot: u16,
    /// Body accelerometer, S7 analogue raw (read only where control.accel.fitted).
    #[param(
        default = 1,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub accel: u16,
    /// Hall edge counter, signed 32 bit, high word here and low word in the next register (S7 DINT).
    #[param(
        default = 2,
        unit = "register",
        range = "[0, 65534]",
        source = "assumed: SDU's data block layout (docs/io.md); the PLC's high-speed counter"
    )]
    pub hall: u16,
    /// Digital inputs (bits: io.map.bits.stepper_monitor, stepper_alarm, motor_fault_led).
    #[param(
        default = 4,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub status: u16,
    /// PLC channel diagnostics: bit n set = channel n failed on the PLC side (module fault, wire break), in sdu_hal::Channel order.
    #[param(
        default = 5,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub diagnostics: u16,
}

/// One unit's output block (`io.map.unit_outputs.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct UnitOutputWords {
    /// Throttle, S7 analogue raw (io.map.analog).
    #[param(
        default = 0,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub throttle: u16,
    /// Stepper pulses to emit this tick (unsigned); the PLC's pulse-train output starts them when the heartbeat changes.
    #[param(
        default = 1,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub pulses: u16,
    /// Stepper pulse rate, whole steps/s (unsigned).
    #[param(
        default = 2,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub rate: u16,
    /// Digital outputs (bits: io.map.bits.stepper_closing ... e_lock).
    #[param(
        default = 3,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub control: u16,
}

/// Bit positions in the packed words (`io.map.bits.*`; bit 0 = least significant).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct Bits {
    /// PLC status: the PLC's watchdog has tripped (outputs zeroed by the PLC).
    #[param(
        default = 0,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub watchdog_tripped: u8,
    /// Panel: the e-stop chain is open (safety relay monitoring contact).
    #[param(
        default = 0,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub estop_open: u8,
    /// Panel: start request.
    #[param(
        default = 1,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub start: u8,
    /// Panel: stop request.
    #[param(
        default = 2,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub stop: u8,
    /// Panel: fault reset request.
    #[param(
        default = 3,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub reset: u8,
    /// Unit status: stepper phase-origin monitor active.
    #[param(
        default = 0,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub stepper_monitor: u8,
    /// Unit status: stepper alarm active.
    #[param(
        default = 1,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub stepper_alarm: u8,
    /// Unit status: VEC200 fault LED lit.
    #[param(
        default = 2,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub motor_fault_led: u8,
    /// Unit control: stepper direction, set = closing (firmer).
    #[param(
        default = 0,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub stepper_closing: u8,
    /// Unit control: stepper driver enabled.
    #[param(
        default = 1,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub stepper_enable: u8,
    /// Unit control: fill valve open.
    #[param(
        default = 2,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub fill_valve: u8,
    /// Unit control: vent valve open.
    #[param(
        default = 3,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub vent_valve: u8,
    /// Unit control: motor direction reverse.
    #[param(
        default = 4,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub motor_reverse: u8,
    /// Unit control: VEC200 brake LOW.
    #[param(
        default = 5,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub brake_low: u8,
    /// Unit control: VEC200 brake HIGH.
    #[param(
        default = 6,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub brake_high: u8,
    /// Unit control: VEC200 e-lock (controller enabled).
    #[param(
        default = 7,
        unit = "bit",
        range = "[0, 15]",
        source = "assumed: SDU's data block layout (docs/io.md)"
    )]
    pub e_lock: u8,
}

/// The register map (`io.map.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct RegisterMap {
    /// Holding register address of the input image's first word (PLC → controller).
    #[param(
        default = 0,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: data block word 0 (MB_SERVER MB_HOLD_REG at the DB's start)"
    )]
    pub inputs_start: u16,
    /// Holding register address of the output image's first word (controller → PLC).
    #[param(
        default = 40,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: right after the input image in the same data block"
    )]
    pub outputs_start: u16,
    /// Offset of unit FL's input block from the input image's start.
    #[param(
        default = 4,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: after the vehicle words"
    )]
    pub unit_inputs_first: u16,
    /// Registers from one unit's input block to the next.
    #[param(
        default = 8,
        unit = "register",
        range = "[1, 16384]",
        source = "assumed: 8, room to grow"
    )]
    pub unit_inputs_stride: u16,
    /// Offset of unit FL's output block from the output image's start.
    #[param(
        default = 2,
        unit = "register",
        range = "[0, 65535]",
        source = "assumed: after the vehicle words"
    )]
    pub unit_outputs_first: u16,
    /// Registers from one unit's output block to the next.
    #[param(
        default = 4,
        unit = "register",
        range = "[1, 16384]",
        source = "assumed: 4, the block's size"
    )]
    pub unit_outputs_stride: u16,
    /// Which word of a 32-bit counter (the hall count) sits in the lower register.
    #[param(
        default = WordOrder::HighFirst,
        choice,
        source = "assumed: high-first, as an S7 data block stores a DINT; low-first for couplers that put the low word first"
    )]
    pub word_order: WordOrder,
    /// Byte order within every register (bit words included).
    #[param(
        default = ByteOrder::BigEndian,
        choice,
        source = "Modbus application protocol v1.1b3 §4.2 (big-endian registers, as an S7 stores a word); swapped for a device that holds its words little-endian"
    )]
    pub byte_order: ByteOrder,
    /// The analogue format.
    #[param(group)]
    pub analog: AnalogFormat,
    /// Vehicle words of the input image.
    #[param(group)]
    pub vehicle_inputs: VehicleInputWords,
    /// Vehicle words of the output image.
    #[param(group)]
    pub vehicle_outputs: VehicleOutputWords,
    /// One unit's input block.
    #[param(group)]
    pub unit_inputs: UnitInputWords,
    /// One unit's output block.
    #[param(group)]
    pub unit_outputs: UnitOutputWords,
    /// Bit positions.
    #[param(group)]
    pub bits: Bits,
}

/// What SDU assumes of the PLC program (`io.plc.*`, docs/io.md); the HIL server plays it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct PlcParams {
    /// PLC cycle: the input image is refreshed and the outputs applied once per cycle.
    #[param(
        default = 0.001,
        unit = "s",
        range = "[0.0001, 0.1]",
        source = "assumed: an S7-1200 cycle of about 1 ms with a small program"
    )]
    pub cycle_s: f64,
    /// The PLC zeroes the outputs (safe state) when the controller's heartbeat has not changed for this long.
    #[param(
        default = 0.05,
        unit = "s",
        range = "[0.001, 10]",
        source = "assumed: a few controller ticks at 100 Hz, well below the controller's command timeout"
    )]
    pub watchdog_timeout_s: f64,
    /// The pulse-train outputs ramp between frequencies at this rate (a burst asked faster than the output runs waits in its queue).
    #[param(
        default = 20000.0,
        unit = "steps/s²",
        range = "(0, 10000000]",
        source = "assumed: the controller's own ramp (control.plunger.accel_steps_per_s2), as an S7-1200 axis configured alike"
    )]
    pub pulse_accel_steps_per_s2: f64,
    /// From rest (or at a reversal) a pulse-train output starts at no more than this frequency, then ramps.
    #[param(
        default = 500.0,
        unit = "steps/s",
        range = "(0, 1000000]",
        source = "assumed: the stepper's start/stop rate as the controller has it (control.plunger.start_stop_rate_steps_per_s), as an S7-1200 axis configured alike"
    )]
    pub pulse_start_stop_rate_steps_per_s: f64,
}

/// Everything about the controller's I/O (`io.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct IoParams {
    /// The Modbus TCP link.
    #[param(group)]
    pub modbus: ModbusParams,
    /// The PLC program's behaviour.
    #[param(group)]
    pub plc: PlcParams,
    /// The register map.
    #[param(group)]
    pub map: RegisterMap,
}

/// Which way a register goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// PLC → controller (the input image).
    Input,
    /// Controller → PLC (the output image).
    Output,
}

/// How a point is encoded in its register(s).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Format {
    /// An S7 analogue raw value: `raw = V / full_scale_v × raw_full_scale`.
    Analog {
        /// Raw value at full scale.
        raw_full_scale: u16,
        /// Volts at full scale.
        full_scale_v: f64,
    },
    /// A signed 32-bit counter in two registers.
    Counter32 {
        /// Which word comes first.
        word_order: WordOrder,
    },
    /// An unsigned 16-bit number with a unit.
    Unsigned {
        /// The unit of one count.
        unit: &'static str,
    },
    /// One bit of a packed word.
    Bit {
        /// Bit position (0 = least significant).
        bit: u8,
    },
    /// A whole word of flags, bit n = [`Channel`] n.
    ChannelFlags,
    /// The second word of flags (a unit of more than 16 channels), bit n = [`Channel`] 16 + n.
    ChannelFlagsHigh,
}

impl core::fmt::Display for Format {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Format::Analog {
                raw_full_scale,
                full_scale_v,
            } => write!(
                f,
                "raw = V × {raw_full_scale}/{}",
                sdu_params::Num(*full_scale_v)
            ),
            Format::Counter32 {
                word_order: WordOrder::HighFirst,
            } => f.write_str("high word, then low word"),
            Format::Counter32 {
                word_order: WordOrder::LowFirst,
            } => f.write_str("low word, then high word"),
            Format::Unsigned { unit } => write!(f, "1 = 1 {unit}"),
            Format::Bit { bit } => write!(f, "bit {bit}"),
            Format::ChannelFlags => f.write_str("bit n = channel n"),
            Format::ChannelFlagsHigh => f.write_str("bit n = channel 16 + n"),
        }
    }
}

impl Format {
    /// The registers the format takes.
    pub const fn registers(self) -> u16 {
        match self {
            Format::Counter32 { .. } => 2,
            _ => 1,
        }
    }

    /// The PLC data type of the register(s).
    pub const fn plc_type(self) -> &'static str {
        match self {
            Format::Analog { .. } => "INT",
            Format::Counter32 { .. } => "DINT",
            Format::Unsigned { .. } => "UINT",
            Format::Bit { .. } => "WORD (bit)",
            Format::ChannelFlags | Format::ChannelFlagsHigh => "WORD",
        }
    }
}

/// One point of the map, resolved to its address.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Point {
    /// The unit (`fl`, `fr`, `rl`, `rr`), `None` for a vehicle word.
    pub unit: Option<&'static str>,
    /// What it is.
    pub name: &'static str,
    /// The controller's channel it carries, if it is one.
    #[serde(serialize_with = "channel_name")]
    pub channel: Option<Channel>,
    /// Which way.
    pub direction: Direction,
    /// Holding register address (0-based, as on the wire).
    pub address: u16,
    /// Encoding.
    pub format: Format,
    /// What the value means.
    pub meaning: &'static str,
}

fn channel_name<S: serde::Serializer>(c: &Option<Channel>, s: S) -> Result<S::Ok, S::Error> {
    match c {
        Some(c) => s.serialize_str(c.name()),
        None => s.serialize_none(),
    }
}

/// A map that cannot work.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MapError {
    /// An address beyond the 16-bit register space.
    #[error("the {what} ends at register {end}, beyond the last Modbus register (65535)")]
    OutOfSpace {
        /// Which point.
        what: String,
        /// The register after its last.
        end: u32,
    },
    /// Two points in the same register (and, for bits, the same bit).
    #[error("{a} and {b} both sit at register {address}{}", bit.map_or(String::new(), |b| format!(" bit {b}")))]
    Overlap {
        /// One point.
        a: String,
        /// The other.
        b: String,
        /// The register.
        address: u16,
        /// The bit, for two bits of one word.
        bit: Option<u8>,
    },
    /// The input and output images share registers.
    #[error(
        "the input image (registers {inputs:?}) and the output image ({outputs:?}) overlap: the controller would read its own outputs"
    )]
    ImagesOverlap {
        /// The input image's registers.
        inputs: core::ops::Range<u32>,
        /// The output image's.
        outputs: core::ops::Range<u32>,
    },
    /// An analogue format with a measurement range below full scale.
    #[error(
        "io.map.analog.raw_max_valid = {max} is below io.map.analog.raw_full_scale = {full}: full scale would read as a fault"
    )]
    AnalogRange {
        /// `raw_max_valid`.
        max: u16,
        /// `raw_full_scale`.
        full: u16,
    },
}

impl Point {
    /// `fl.pot` or `heartbeat`: how messages name the point.
    pub fn label(&self) -> String {
        match self.unit {
            Some(u) => format!("{u}.{}", self.name),
            None => self.name.to_string(),
        }
    }
}

impl RegisterMap {
    /// Address of unit `u`'s input word at `offset`.
    pub fn unit_input(&self, u: usize, offset: u16) -> u32 {
        u32::from(self.inputs_start)
            + u32::from(self.unit_inputs_first)
            + u as u32 * u32::from(self.unit_inputs_stride)
            + u32::from(offset)
    }

    /// Address of unit `u`'s output word at `offset`.
    pub fn unit_output(&self, u: usize, offset: u16) -> u32 {
        u32::from(self.outputs_start)
            + u32::from(self.unit_outputs_first)
            + u as u32 * u32::from(self.unit_outputs_stride)
            + u32::from(offset)
    }

    fn analog(&self) -> Format {
        Format::Analog {
            raw_full_scale: self.analog.raw_full_scale,
            full_scale_v: self.analog.full_scale_v,
        }
    }

    /// Every point of the map, inputs first, vehicle words before the units'; addresses
    /// as `u32` so that an impossible map can be reported ([`RegisterMap::validate`]).
    fn raw_points(&self) -> Vec<(Point, u32)> {
        use Direction::*;
        let b = &self.bits;
        let vi = &self.vehicle_inputs;
        let mut out = Vec::with_capacity(64);
        let vin = |off: u16| u32::from(self.inputs_start) + u32::from(off);
        let vout = |off: u16| u32::from(self.outputs_start) + u32::from(off);
        let mut vehicle = |name, direction, address, format, meaning| {
            let p = Point {
                unit: None,
                name,
                channel: None,
                direction,
                address: 0,
                format,
                meaning,
            };
            out.push((p, address));
        };
        vehicle(
            "watchdog_tripped",
            Input,
            vin(vi.plc_status),
            Format::Bit {
                bit: b.watchdog_tripped,
            },
            "the PLC's watchdog tripped and zeroed the outputs",
        );
        vehicle(
            "heartbeat_echo",
            Input,
            vin(vi.heartbeat_echo),
            Format::Unsigned { unit: "count" },
            "the last heartbeat the PLC received",
        );
        for (name, bit, meaning) in [
            ("estop_open", b.estop_open, "the e-stop chain is open"),
            ("start", b.start, "start request (rising edge)"),
            ("stop", b.stop, "stop request (rising edge)"),
            ("reset", b.reset, "fault reset request (rising edge)"),
        ] {
            vehicle(name, Input, vin(vi.panel), Format::Bit { bit }, meaning);
        }
        vehicle(
            "heartbeat",
            Output,
            vout(self.vehicle_outputs.heartbeat),
            Format::Unsigned { unit: "count" },
            "+1 every tick; the PLC watchdog and the pulse release watch it",
        );
        let ui = &self.unit_inputs;
        let uo = &self.unit_outputs;
        for (u, unit) in UNIT_NAMES.iter().enumerate() {
            let mut point = |name, channel, direction, address, format, meaning| {
                let p = Point {
                    unit: Some(*unit),
                    name,
                    channel,
                    direction,
                    address: 0,
                    format,
                    meaning,
                };
                out.push((p, address));
            };
            let inp = |off| self.unit_input(u, off);
            let outp = |off| self.unit_output(u, off);
            point(
                "pot",
                Some(Channel::Pot),
                Input,
                inp(ui.pot),
                self.analog(),
                "stroke pot voltage",
            );
            point(
                "accel",
                Some(Channel::Accel),
                Input,
                inp(ui.accel),
                self.analog(),
                "body accelerometer voltage (if fitted)",
            );
            point(
                "hall",
                Some(Channel::Hall),
                Input,
                inp(ui.hall),
                Format::Counter32 {
                    word_order: self.word_order,
                },
                "hall edge count, signed, wrapping",
            );
            for (name, channel, bit, meaning) in [
                (
                    "stepper_monitor",
                    Channel::StepperMonitor,
                    b.stepper_monitor,
                    "stepper phase-origin monitor active",
                ),
                (
                    "stepper_alarm",
                    Channel::StepperAlarm,
                    b.stepper_alarm,
                    "stepper alarm active",
                ),
                (
                    "motor_fault_led",
                    Channel::MotorFaultLed,
                    b.motor_fault_led,
                    "VEC200 fault LED lit",
                ),
            ] {
                point(
                    name,
                    Some(channel),
                    Input,
                    inp(ui.status),
                    Format::Bit { bit },
                    meaning,
                );
            }
            point(
                "diagnostics",
                None,
                Input,
                inp(ui.diagnostics),
                Format::ChannelFlags,
                "PLC-side channel faults",
            );
            if DIAGNOSTIC_WORDS > 1 {
                point(
                    "diagnostics_high",
                    None,
                    Input,
                    inp(ui.diagnostics.wrapping_add(1)),
                    Format::ChannelFlagsHigh,
                    "PLC-side channel faults, channels 16 and up",
                );
            }
            point(
                "throttle",
                Some(Channel::Throttle),
                Output,
                outp(uo.throttle),
                self.analog(),
                "throttle voltage at the PLC output",
            );
            point(
                "pulses",
                Some(Channel::StepperPulses),
                Output,
                outp(uo.pulses),
                Format::Unsigned { unit: "pulses" },
                "stepper pulses this tick",
            );
            point(
                "rate",
                Some(Channel::StepperPulses),
                Output,
                outp(uo.rate),
                Format::Unsigned { unit: "steps/s" },
                "stepper pulse rate",
            );
            for (name, channel, bit, meaning) in [
                (
                    "stepper_closing",
                    Channel::StepperDirection,
                    b.stepper_closing,
                    "stepper direction: closing (firmer)",
                ),
                (
                    "stepper_enable",
                    Channel::StepperEnable,
                    b.stepper_enable,
                    "stepper driver enabled",
                ),
                (
                    "fill_valve",
                    Channel::FillValve,
                    b.fill_valve,
                    "fill valve open",
                ),
                (
                    "vent_valve",
                    Channel::VentValve,
                    b.vent_valve,
                    "vent valve open",
                ),
                (
                    "motor_reverse",
                    Channel::MotorDirection,
                    b.motor_reverse,
                    "motor direction reverse",
                ),
                (
                    "brake_low",
                    Channel::BrakeLow,
                    b.brake_low,
                    "VEC200 brake LOW",
                ),
                (
                    "brake_high",
                    Channel::BrakeHigh,
                    b.brake_high,
                    "VEC200 brake HIGH",
                ),
                (
                    "e_lock",
                    Channel::ELock,
                    b.e_lock,
                    "VEC200 e-lock (enabled)",
                ),
            ] {
                point(
                    name,
                    Some(channel),
                    Output,
                    outp(uo.control),
                    Format::Bit { bit },
                    meaning,
                );
            }
        }
        out
    }

    /// Check that the map can work: every point inside the register space, no two points
    /// in one register (bits of one word apart), the images apart, full scale measurable.
    pub fn validate(&self) -> Result<(), MapError> {
        if self.analog.raw_max_valid < self.analog.raw_full_scale {
            return Err(MapError::AnalogRange {
                max: self.analog.raw_max_valid,
                full: self.analog.raw_full_scale,
            });
        }
        let pts = self.raw_points();
        for (p, a) in &pts {
            let end = a + u32::from(p.format.registers());
            if end > 65536 {
                return Err(MapError::OutOfSpace {
                    what: p.label(),
                    end,
                });
            }
        }
        for (i, (p, a)) in pts.iter().enumerate() {
            for (q, b) in &pts[..i] {
                let (pa, pb) = (*a, a + u32::from(p.format.registers()));
                let (qa, qb) = (*b, b + u32::from(q.format.registers()));
                if pa >= qb || qa >= pb {
                    continue;
                }
                let bits = match (p.format, q.format) {
                    (Format::Bit { bit: x }, Format::Bit { bit: y }) if pa == qa => Some((x, y)),
                    _ => None,
                };
                match bits {
                    Some((x, y)) if x != y => continue,
                    _ => {
                        return Err(MapError::Overlap {
                            a: q.label(),
                            b: p.label(),
                            address: pa.max(qa) as u16,
                            bit: bits.map(|(x, _)| x),
                        });
                    }
                }
            }
        }
        let (inputs, outputs) = (
            self.span(&pts, Direction::Input),
            self.span(&pts, Direction::Output),
        );
        if inputs.start < outputs.end && outputs.start < inputs.end {
            return Err(MapError::ImagesOverlap { inputs, outputs });
        }
        Ok(())
    }

    fn span(&self, pts: &[(Point, u32)], d: Direction) -> core::ops::Range<u32> {
        let mut lo = u32::MAX;
        let mut hi = 0;
        for (p, a) in pts.iter().filter(|(p, _)| p.direction == d) {
            lo = lo.min(*a);
            hi = hi.max(a + u32::from(p.format.registers()));
        }
        lo.min(hi)..hi
    }

    /// Every point with its address, inputs first (the table `sdu io map` prints). Call
    /// [`RegisterMap::validate`] first: an address beyond the register space is cut here.
    pub fn points(&self) -> Vec<Point> {
        self.raw_points()
            .into_iter()
            .map(|(mut p, a)| {
                p.address = a.min(65535) as u16;
                p
            })
            .collect()
    }

    /// How point `p` is encoded in its register(s), the byte order included (the
    /// encoding column of `sdu io map`).
    pub fn encoding(&self, p: &Point) -> String {
        match self.byte_order {
            ByteOrder::BigEndian => p.format.to_string(),
            ByteOrder::Swapped => format!("{}, bytes swapped", p.format),
        }
    }

    /// The registers each image spans (first, count): what one exchange reads and writes.
    pub fn images(&self) -> (ImageSpan, ImageSpan) {
        let pts = self.raw_points();
        let span = |d| {
            let r = self.span(&pts, d);
            ImageSpan {
                start: r.start.min(65535) as u16,
                count: (r.end - r.start).min(65536),
            }
        };
        (span(Direction::Input), span(Direction::Output))
    }
}

/// The registers of one image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct ImageSpan {
    /// First register.
    pub start: u16,
    /// How many.
    pub count: u32,
}

impl ImageSpan {
    /// The requests that cover the span, each at most `max` registers: (start, count).
    pub fn chunks(self, max: u16) -> impl Iterator<Item = (u16, u16)> {
        let max = u32::from(max.max(1));
        let n = self.count.div_ceil(max);
        (0..n).map(move |i| {
            let first = i * max;
            let count = (self.count - first).min(max);
            ((u32::from(self.start) + first) as u16, count as u16)
        })
    }
}

/// Whether bit `b` of `word` is set.
pub(crate) fn bit(word: u16, b: u8) -> bool {
    word & (1 << (b & 15)) != 0
}

/// Set or clear bit `b` of `word`.
pub(crate) fn set_bit(word: &mut u16, b: u8, on: bool) {
    if on {
        *word |= 1 << (b & 15);
    } else {
        *word &= !(1 << (b & 15));
    }
}

/// The registers of a unit's PLC channel diagnostics: bit n of the word at
/// `io.map.unit_inputs.diagnostics` flags channel n; a unit of more than 16 channels has a
/// second word right after it (`diagnostics_high`, bit n = channel 16 + n), which the map
/// lists and checks like any other point.
pub const DIAGNOSTIC_WORDS: u16 = Channel::COUNT.div_ceil(16) as u16;

const _: () = assert!(
    DIAGNOSTIC_WORDS <= 2,
    "more channels than two diagnostic words hold (a ChannelSet holds 32)"
);

/// A unit's failed channels 0–15 as its diagnostic register.
pub(crate) fn diagnostics_word(set: ChannelSet) -> u16 {
    (set.0 & 0xFFFF) as u16
}

/// One unit's block, channel by channel: its codec. Why here, beside the block's offsets,
/// bits and points: a channel's register is declared, listed and coded in one file
/// (`image.rs` moves whole images and the vehicle words). Each function sees the block
/// through its offsets (`io.map.unit_inputs`, `io.map.unit_outputs`); the word and byte
/// orders are the image's.
impl RegisterMap {
    /// Volts of an S7 analogue raw value; `None` when it is no measurement.
    pub fn raw_to_v(&self, raw: u16) -> Option<f64> {
        let r = raw as i16;
        if r < 0 || raw > self.analog.raw_max_valid {
            return None;
        }
        Some(f64::from(r) * self.analog.full_scale_v / f64::from(self.analog.raw_full_scale))
    }

    /// The S7 raw value of `v` volts (rounded to the nearest count); `None` outside 0..=full
    /// scale or not finite.
    pub fn v_to_raw(&self, v: f64) -> Option<u16> {
        let fs = self.analog.full_scale_v;
        if !(0.0..=fs).contains(&v) {
            return None;
        }
        Some((v / fs * f64::from(self.analog.raw_full_scale)).round() as u16)
    }

    /// One unit's inputs from its block (`w`: the word at an offset, `None` outside the
    /// image read). `accel_fitted`: read the accelerometer (else `accel_v` is `None`).
    pub(crate) fn decode_unit_inputs(
        &self,
        w: impl Fn(u16) -> Option<u16>,
        accel_fitted: bool,
    ) -> UnitInputs {
        let ui = &self.unit_inputs;
        let b = &self.bits;
        let mut f = UnitInputs::at_rest(f64::NAN);
        let mut errors = match w(ui.diagnostics) {
            Some(d) => ChannelSet(d.into()),
            None => ChannelSet::EMPTY,
        };
        if DIAGNOSTIC_WORDS > 1
            && let Some(d) = w(ui.diagnostics.wrapping_add(1))
        {
            errors = errors.union(ChannelSet(ChannelSetBits::from(d) << 16));
        }
        let mut analog = |off, c: Channel| match w(off).and_then(|r| self.raw_to_v(r)) {
            Some(v) if !errors.contains(c) => v,
            _ => {
                errors.insert(c);
                f64::NAN
            }
        };
        f.pot_v = analog(ui.pot, Channel::Pot);
        f.accel_v = accel_fitted.then(|| analog(ui.accel, Channel::Accel));
        if !accel_fitted {
            // A channel that is not there has no fault.
            errors = ChannelSet(errors.0 & !ChannelSet::EMPTY.with(Channel::Accel).0);
        }
        match (w(ui.hall), w(ui.hall.wrapping_add(1))) {
            (Some(first), Some(second)) => f.hall_count = self.word_order.join([first, second]),
            _ => errors.insert(Channel::Hall),
        }
        match w(ui.status) {
            Some(s) => {
                f.stepper_monitor = bit(s, b.stepper_monitor);
                f.stepper_alarm = bit(s, b.stepper_alarm);
                f.motor_fault_led = bit(s, b.motor_fault_led);
            }
            None => {
                // Unreadable: the alarm lines read active (fail safe).
                f.stepper_alarm = true;
                f.motor_fault_led = true;
                errors.insert(Channel::StepperMonitor);
                errors.insert(Channel::StepperAlarm);
                errors.insert(Channel::MotorFaultLed);
            }
        }
        f.io_errors = errors;
        f
    }

    /// One unit's inputs into its block (the PLC's side; `put(offset, word)`).
    pub(crate) fn encode_unit_inputs(&self, f: &UnitInputs, mut put: impl FnMut(u16, u16)) {
        let ui = &self.unit_inputs;
        let b = &self.bits;
        // What a wire break reads as on an S7 analogue input.
        const OVERFLOW: u16 = 32767;
        let raw = |v: f64| self.v_to_raw(v.max(0.0)).unwrap_or(OVERFLOW);
        put(ui.pot, raw(f.pot_v));
        put(ui.accel, f.accel_v.map_or(OVERFLOW, raw));
        let [first, second] = self.word_order.split(f.hall_count);
        put(ui.hall, first);
        put(ui.hall.wrapping_add(1), second);
        let mut s = 0;
        set_bit(&mut s, b.stepper_monitor, f.stepper_monitor);
        set_bit(&mut s, b.stepper_alarm, f.stepper_alarm);
        set_bit(&mut s, b.motor_fault_led, f.motor_fault_led);
        put(ui.status, s);
        put(ui.diagnostics, diagnostics_word(f.io_errors));
        if DIAGNOSTIC_WORDS > 1 {
            put(ui.diagnostics.wrapping_add(1), (f.io_errors.0 >> 16) as u16);
        }
    }

    /// One unit's outputs into its block (`put(offset, word)`); the channels that could not
    /// be represented (written as 0 instead).
    pub(crate) fn encode_unit_outputs(
        &self,
        o: &UnitOutputs,
        mut put: impl FnMut(u16, u16),
    ) -> ChannelSet {
        let uo = &self.unit_outputs;
        let b = &self.bits;
        let mut failed = ChannelSet::EMPTY;
        let throttle = self.v_to_raw(o.throttle_v).unwrap_or_else(|| {
            failed.insert(Channel::Throttle);
            0
        });
        // The direction is its own bit: the rate goes out as a magnitude.
        let rate = o.stepper_rate_steps_per_s.abs().round();
        let (pulses, rate) = if (0.0..=65535.0).contains(&rate) {
            (o.stepper_pulses, rate as u16)
        } else {
            failed.insert(Channel::StepperPulses);
            (0, 0)
        };
        let mut control = 0u16;
        for (on, bit) in [
            (o.stepper_closing, b.stepper_closing),
            (o.stepper_enable, b.stepper_enable),
            (o.fill_valve, b.fill_valve),
            (o.vent_valve, b.vent_valve),
            (o.motor_reverse, b.motor_reverse),
            (o.brake_low, b.brake_low),
            (o.brake_high, b.brake_high),
            (o.e_lock, b.e_lock),
        ] {
            set_bit(&mut control, bit, on);
        }
        put(uo.throttle, throttle);
        put(uo.pulses, pulses);
        put(uo.rate, rate);
        put(uo.control, control);
        failed
    }

    /// One unit's outputs from its block (the PLC's side; `word(offset)`, 0 outside the image).
    pub(crate) fn decode_unit_outputs(&self, word: impl Fn(u16) -> u16) -> UnitOutputs {
        let uo = &self.unit_outputs;
        let b = &self.bits;
        let mut o = UnitOutputs::OFF;
        let c = word(uo.control);
        o.throttle_v = self.raw_to_v(word(uo.throttle)).unwrap_or(0.0);
        o.stepper_pulses = word(uo.pulses);
        o.stepper_rate_steps_per_s = f64::from(word(uo.rate));
        o.stepper_closing = bit(c, b.stepper_closing);
        o.stepper_enable = bit(c, b.stepper_enable);
        o.fill_valve = bit(c, b.fill_valve);
        o.vent_valve = bit(c, b.vent_valve);
        o.motor_reverse = bit(c, b.motor_reverse);
        o.brake_low = bit(c, b.brake_low);
        o.brake_high = bit(c, b.brake_high);
        o.e_lock = bit(c, b.e_lock);
        o
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The default layout: the map's declared defaults (`thesis-unit.toml` is generated
    /// from them; the link tests in `tests/link.rs` run on the loaded file).
    pub(crate) fn map() -> RegisterMap {
        RegisterMap::THESIS
    }

    #[test]
    fn the_layout_is_valid_and_fits_one_request_each_way() {
        let m = map();
        m.validate().expect("valid");
        let (i, o) = m.images();
        assert_eq!((i.start, i.count), (0, 34));
        assert_eq!((o.start, o.count), (40, 18));
        assert_eq!(i.chunks(MAX_READ_REGISTERS).count(), 1);
        // Every channel of every unit is on the map, the pulse channel twice (count, rate).
        let pts = m.points();
        for c in Channel::ALL {
            let n = pts.iter().filter(|p| p.channel == Some(c)).count();
            let want = if c == Channel::StepperPulses { 8 } else { 4 };
            assert_eq!(n, want, "{c:?}");
        }
        let rr_pot = pts
            .iter()
            .find(|p| p.unit == Some("rr") && p.name == "pot")
            .expect("rr.pot");
        assert_eq!(rr_pot.address, 4 + 3 * 8);
    }

    #[test]
    fn overlapping_points_and_images_are_refused_by_name() {
        let mut m = map();
        m.bits.brake_high = m.bits.e_lock;
        let e = m.validate().expect_err("two bits in one place");
        assert!(matches!(e, MapError::Overlap { bit: Some(7), .. }), "{e}");
        assert!(
            e.to_string().contains("fl.brake_high") && e.to_string().contains("fl.e_lock"),
            "{e}"
        );
        let mut m = map();
        m.unit_inputs.status = 3; // on the hall counter's low word
        let e = m.validate().expect_err("status on the counter");
        assert!(e.to_string().contains("fl.hall"), "{e}");
        let mut m = map();
        m.outputs_start = 20;
        assert!(matches!(
            m.validate(),
            Err(MapError::Overlap { .. } | MapError::ImagesOverlap { .. })
        ));
        let mut m = map();
        m.unit_inputs_stride = 6;
        m.outputs_start = 30;
        m.unit_outputs_first = 0;
        m.vehicle_outputs.heartbeat = 17;
        assert!(m.validate().is_ok(), "{:?}", m.validate());
        let mut m = map();
        m.outputs_start = 65530;
        let e = m.validate().expect_err("beyond 65535");
        assert!(matches!(e, MapError::OutOfSpace { .. }), "{e}");
        let mut m = map();
        m.analog.raw_max_valid = 20000;
        assert!(matches!(m.validate(), Err(MapError::AnalogRange { .. })));
    }

    #[test]
    fn chunks_cover_a_span_without_gaps() {
        let s = ImageSpan {
            start: 10,
            count: 300,
        };
        let c: Vec<_> = s.chunks(125).collect();
        assert_eq!(c, vec![(10, 125), (135, 125), (260, 50)]);
        assert_eq!(ImageSpan { start: 0, count: 0 }.chunks(125).count(), 0);
    }
}
