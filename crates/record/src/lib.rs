//! Record every tick of the controller — the four units' inputs, the command, the four
//! units' outputs — to an MCAP file, and replay a recording against the controller.
//!
//! Why: a field problem becomes a test fixture (copper-rs). `sdu run --record` and `sdu sil
//! --record` write the same format; `sdu replay` runs the controller, built from the
//! parameters stored in the file, on the recorded inputs and time steps, and reports the
//! first tick whose outputs differ. For the same build and parameters there is none: the
//! controller is deterministic and every number reads back bit for bit.
//!
//! ## The file (schema version 1)
//! MCAP, JSON messages with JSON-schema schemas (Foxglove opens it), one message per tick on
//! each channel, `log_time` = the tick's deadline since the start \[ns\]:
//!
//! | topic | schema | what |
//! |---|---|---|
//! | `/sdu/inputs` | `sdu.Inputs` | `tick`, `dt_s` (the time step the controller was given), `units`: four of `{pot_v, accel_fitted, accel_v, hall_count, stepper_monitor, stepper_alarm, motor_fault_led, io_errors}` |
//! | `/sdu/command` | `sdu.Command` | `tick`, `command` (`{vx_m_s, vy_m_s, wz_rad_s}` or null: none this tick), `estop`, `start`, `stop`, `reset` |
//! | `/sdu/outputs` | `sdu.Outputs` | `tick`, `units`: four of `{stepper_pulses, stepper_rate_steps_per_s, stepper_closing, stepper_enable, fill_valve, vent_valve, throttle_v, motor_reverse, brake_low, brake_high, e_lock}` |
//!
//! Units FL, FR, RL, RR in that order; volts, m/s, rad/s, steps/s; `io_errors` is the
//! `sdu_hal::ChannelSet` bit mask (bit n = channel n). A real number that is not finite (an
//! unreadable pot reads NaN) is `null`. Metadata record `sdu`: `schema_version`,
//! `sdu_version`, `source` (what recorded it), `config` (the effective configuration as TOML,
//! `sdu config show`).

use sdu_control::drive::Twist;
use sdu_control::vehicle::{VehicleController, VehicleInputs};
use sdu_hal::{ChannelSet, UnitInputs, UnitOutputs};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;

/// The file format's version (the metadata's `schema_version`).
pub const SCHEMA_VERSION: u32 = 1;

/// A recording that cannot be written or read.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file.
    #[error("{path}")]
    Io {
        /// Which.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// MCAP.
    #[error("{path}: not a readable MCAP recording")]
    Mcap {
        /// Which.
        path: String,
        /// Why.
        source: mcap::McapError,
    },
    /// A message that is not what its schema says.
    #[error("{path}: message {index} on {topic}: {source}")]
    Message {
        /// Which file.
        path: String,
        /// The message's index in the file.
        index: usize,
        /// Its topic.
        topic: String,
        /// Why.
        source: serde_json::Error,
    },
    /// The file could not be read (missing, a directory, over the size limit).
    #[error(transparent)]
    File(#[from] sdu_files::ReadError),
    /// Not a recording of this format.
    #[error("{path}: {message}")]
    Format {
        /// Which file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

mod finite {
    //! A real number as JSON: finite as itself, anything else as `null` (read back as NaN).
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

/// One unit's inputs as recorded.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitInputsMsg {
    /// Stroke pot \[V\] (null: unreadable).
    #[serde(with = "finite")]
    pub pot_v: f64,
    /// An accelerometer is fitted.
    pub accel_fitted: bool,
    /// Its output \[V\] (null: unreadable or not fitted).
    #[serde(with = "finite")]
    pub accel_v: f64,
    /// Hall edge count.
    pub hall_count: i32,
    /// Stepper phase-origin monitor.
    pub stepper_monitor: bool,
    /// Stepper alarm.
    pub stepper_alarm: bool,
    /// VEC200 fault LED.
    pub motor_fault_led: bool,
    /// Failed channels (bit n = channel n).
    pub io_errors: u16,
}

impl From<&UnitInputs> for UnitInputsMsg {
    fn from(u: &UnitInputs) -> Self {
        Self {
            pot_v: u.pot_v,
            accel_fitted: u.accel_v.is_some(),
            accel_v: u.accel_v.unwrap_or(f64::NAN),
            hall_count: u.hall_count,
            stepper_monitor: u.stepper_monitor,
            stepper_alarm: u.stepper_alarm,
            motor_fault_led: u.motor_fault_led,
            io_errors: u.io_errors.0,
        }
    }
}

impl From<&UnitInputsMsg> for UnitInputs {
    fn from(m: &UnitInputsMsg) -> Self {
        Self {
            pot_v: m.pot_v,
            accel_v: m.accel_fitted.then_some(m.accel_v),
            stepper_monitor: m.stepper_monitor,
            stepper_alarm: m.stepper_alarm,
            hall_count: m.hall_count,
            motor_fault_led: m.motor_fault_led,
            io_errors: ChannelSet(m.io_errors),
        }
    }
}

/// One unit's outputs as recorded.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitOutputsMsg {
    /// Stepper pulses this tick.
    pub stepper_pulses: u16,
    /// Their rate \[steps/s\].
    #[serde(with = "finite")]
    pub stepper_rate_steps_per_s: f64,
    /// Stepper direction: closing.
    pub stepper_closing: bool,
    /// Stepper driver enabled.
    pub stepper_enable: bool,
    /// Fill valve open.
    pub fill_valve: bool,
    /// Vent valve open.
    pub vent_valve: bool,
    /// Throttle \[V\].
    #[serde(with = "finite")]
    pub throttle_v: f64,
    /// Motor reverse.
    pub motor_reverse: bool,
    /// Brake LOW.
    pub brake_low: bool,
    /// Brake HIGH.
    pub brake_high: bool,
    /// E-lock.
    pub e_lock: bool,
}

impl From<&UnitOutputs> for UnitOutputsMsg {
    fn from(o: &UnitOutputs) -> Self {
        Self {
            stepper_pulses: o.stepper_pulses,
            stepper_rate_steps_per_s: o.stepper_rate_steps_per_s,
            stepper_closing: o.stepper_closing,
            stepper_enable: o.stepper_enable,
            fill_valve: o.fill_valve,
            vent_valve: o.vent_valve,
            throttle_v: o.throttle_v,
            motor_reverse: o.motor_reverse,
            brake_low: o.brake_low,
            brake_high: o.brake_high,
            e_lock: o.e_lock,
        }
    }
}

impl From<&UnitOutputsMsg> for UnitOutputs {
    fn from(m: &UnitOutputsMsg) -> Self {
        Self {
            stepper_pulses: m.stepper_pulses,
            stepper_rate_steps_per_s: m.stepper_rate_steps_per_s,
            stepper_closing: m.stepper_closing,
            stepper_enable: m.stepper_enable,
            fill_valve: m.fill_valve,
            vent_valve: m.vent_valve,
            throttle_v: m.throttle_v,
            motor_reverse: m.motor_reverse,
            brake_low: m.brake_low,
            brake_high: m.brake_high,
            e_lock: m.e_lock,
        }
    }
}

/// A twist as recorded.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwistMsg {
    /// Forward \[m/s\].
    #[serde(with = "finite")]
    pub vx_m_s: f64,
    /// Leftward \[m/s\].
    #[serde(with = "finite")]
    pub vy_m_s: f64,
    /// Yaw rate \[rad/s\].
    #[serde(with = "finite")]
    pub wz_rad_s: f64,
}

/// `/sdu/inputs`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputsMsg {
    /// Tick number.
    pub tick: u64,
    /// The time step the controller was given \[s\].
    pub dt_s: f64,
    /// FL, FR, RL, RR.
    pub units: [UnitInputsMsg; 4],
}

/// `/sdu/command`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandMsg {
    /// Tick number.
    pub tick: u64,
    /// The command received this tick.
    pub command: Option<TwistMsg>,
    /// E-stop chain open.
    pub estop: bool,
    /// Start request.
    pub start: bool,
    /// Stop request.
    pub stop: bool,
    /// Reset request.
    pub reset: bool,
}

/// `/sdu/outputs`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputsMsg {
    /// Tick number.
    pub tick: u64,
    /// FL, FR, RL, RR.
    pub units: [UnitOutputsMsg; 4],
}

const INPUTS_TOPIC: &str = "/sdu/inputs";
const COMMAND_TOPIC: &str = "/sdu/command";
const OUTPUTS_TOPIC: &str = "/sdu/outputs";

/// The JSON schemas of the three channels (draft 2020-12).
fn schema(topic: &str) -> serde_json::Value {
    use serde_json::json;
    let real = json!({"type": ["number", "null"]});
    let unit_in = json!({"type": "object", "properties": {
        "pot_v": real, "accel_fitted": {"type": "boolean"}, "accel_v": real,
        "hall_count": {"type": "integer"}, "stepper_monitor": {"type": "boolean"},
        "stepper_alarm": {"type": "boolean"}, "motor_fault_led": {"type": "boolean"},
        "io_errors": {"type": "integer"}}});
    let unit_out = json!({"type": "object", "properties": {
        "stepper_pulses": {"type": "integer"}, "stepper_rate_steps_per_s": real,
        "stepper_closing": {"type": "boolean"}, "stepper_enable": {"type": "boolean"},
        "fill_valve": {"type": "boolean"}, "vent_valve": {"type": "boolean"},
        "throttle_v": real, "motor_reverse": {"type": "boolean"},
        "brake_low": {"type": "boolean"}, "brake_high": {"type": "boolean"},
        "e_lock": {"type": "boolean"}}});
    let four = |item: serde_json::Value| json!({"type": "array", "items": item, "minItems": 4, "maxItems": 4});
    match topic {
        INPUTS_TOPIC => json!({"type": "object", "properties": {
            "tick": {"type": "integer"}, "dt_s": {"type": "number"}, "units": four(unit_in)}}),
        COMMAND_TOPIC => json!({"type": "object", "properties": {
            "tick": {"type": "integer"},
            "command": {"type": ["object", "null"], "properties": {
                "vx_m_s": real, "vy_m_s": real, "wz_rad_s": real}},
            "estop": {"type": "boolean"}, "start": {"type": "boolean"},
            "stop": {"type": "boolean"}, "reset": {"type": "boolean"}}}),
        _ => json!({"type": "object", "properties": {
            "tick": {"type": "integer"}, "units": four(unit_out)}}),
    }
}

/// Writes a recording, one tick at a time.
pub struct Recorder<W: Write + Seek> {
    path: String,
    out: mcap::Writer<W>,
    channels: [u16; 3],
    sequence: u32,
    /// One message's JSON, reused tick after tick (no allocation per tick once grown).
    buf: Vec<u8>,
}

impl Recorder<std::io::BufWriter<std::fs::File>> {
    /// Create `path`; `config_toml` is the effective configuration (stored for replay),
    /// `source` says what records.
    pub fn create(path: &Path, config_toml: &str, source: &str) -> Result<Self, RecordError> {
        let p = path.display().to_string();
        let file = std::fs::File::create(path).map_err(|source| RecordError::Io {
            path: p.clone(),
            source,
        })?;
        Self::new(std::io::BufWriter::new(file), &p, config_toml, source)
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// A recorder writing to `w` (`name` in messages).
    pub fn new(w: W, name: &str, config_toml: &str, source: &str) -> Result<Self, RecordError> {
        let mcap_err = |source| RecordError::Mcap {
            path: name.to_string(),
            source,
        };
        let mut out = mcap::Writer::new(w).map_err(mcap_err)?;
        let mut channels = [0u16; 3];
        for (i, (topic, schema_name)) in [
            (INPUTS_TOPIC, "sdu.Inputs"),
            (COMMAND_TOPIC, "sdu.Command"),
            (OUTPUTS_TOPIC, "sdu.Outputs"),
        ]
        .into_iter()
        .enumerate()
        {
            let data = serde_json::to_vec(&schema(topic)).unwrap_or_default();
            let schema_id = out
                .add_schema(schema_name, "jsonschema", &data)
                .map_err(mcap_err)?;
            channels[i] = out
                .add_channel(schema_id, topic, "json", &BTreeMap::new())
                .map_err(mcap_err)?;
        }
        let mut meta = BTreeMap::new();
        meta.insert("schema_version".to_string(), SCHEMA_VERSION.to_string());
        meta.insert(
            "sdu_version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        );
        meta.insert("source".to_string(), source.to_string());
        meta.insert("config".to_string(), config_toml.to_string());
        out.write_metadata(&mcap::records::Metadata {
            name: "sdu".to_string(),
            metadata: meta,
        })
        .map_err(mcap_err)?;
        Ok(Self {
            path: name.to_string(),
            out,
            channels,
            sequence: 0,
            buf: Vec::with_capacity(2048),
        })
    }

    /// Record one tick: `t_ns` its deadline since the start, `dt_s` the step the controller
    /// was given, what it read and what it wrote.
    pub fn tick(
        &mut self,
        tick: u64,
        t_ns: u64,
        dt_s: f64,
        inputs: &VehicleInputs,
        outputs: &[UnitOutputs; 4],
    ) -> Result<(), RecordError> {
        let inputs_msg = InputsMsg {
            tick,
            dt_s,
            units: inputs.units.each_ref().map(UnitInputsMsg::from),
        };
        let command_msg = CommandMsg {
            tick,
            command: inputs.command.map(|t| TwistMsg {
                vx_m_s: t.vx_m_s,
                vy_m_s: t.vy_m_s,
                wz_rad_s: t.wz_rad_s,
            }),
            estop: inputs.estop,
            start: inputs.start,
            stop: inputs.stop,
            reset: inputs.reset,
        };
        let outputs_msg = OutputsMsg {
            tick,
            units: outputs.each_ref().map(UnitOutputsMsg::from),
        };
        for (i, ch) in self.channels.into_iter().enumerate() {
            self.buf.clear();
            // Plain data with finite-or-null numbers into a Vec: serialising cannot fail.
            let _ = match i {
                0 => serde_json::to_writer(&mut self.buf, &inputs_msg),
                1 => serde_json::to_writer(&mut self.buf, &command_msg),
                _ => serde_json::to_writer(&mut self.buf, &outputs_msg),
            };
            self.out
                .write_to_known_channel(
                    &mcap::records::MessageHeader {
                        channel_id: ch,
                        sequence: self.sequence,
                        log_time: t_ns,
                        publish_time: t_ns,
                    },
                    &self.buf,
                )
                .map_err(|source| RecordError::Mcap {
                    path: self.path.clone(),
                    source,
                })?;
        }
        self.sequence = self.sequence.wrapping_add(1);
        Ok(())
    }

    /// Finish the file (its summary and footer).
    pub fn finish(mut self) -> Result<(), RecordError> {
        self.out.finish().map_err(|source| RecordError::Mcap {
            path: self.path.clone(),
            source,
        })?;
        Ok(())
    }
}

/// One recorded tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordedTick {
    /// Tick number.
    pub tick: u64,
    /// The time step the controller was given \[s\].
    pub dt_s: f64,
    /// What it read.
    pub inputs: VehicleInputs,
    /// What it wrote.
    pub outputs: [UnitOutputs; 4],
}

/// A recording read back.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// What recorded it.
    pub source: String,
    /// The effective configuration (TOML).
    pub config_toml: String,
    /// The ticks, in order.
    pub ticks: Vec<RecordedTick>,
}

/// The largest recording [`read`] takes [bytes]: 2 GiB, held in memory whole (assumed:
/// far past a day's bench run of compressed JSON, and within an engineering laptop's memory).
pub const MAX_RECORDING_BYTES: u64 = 2 << 30;

/// Read a recording (at most [`MAX_RECORDING_BYTES`]).
pub fn read(path: &Path) -> Result<Recording, RecordError> {
    let p = path.display().to_string();
    // The magic first, so that a wrong file (or `/dev/zero`) is refused before it is read.
    let mut magic = [0u8; 8];
    std::io::Read::read_exact(
        &mut std::fs::File::open(path).map_err(|source| RecordError::Io {
            path: p.clone(),
            source,
        })?,
        &mut magic,
    )
    .ok();
    if magic != *mcap::MAGIC && !path.is_dir() {
        return Err(RecordError::Format {
            path: p,
            message: "not an MCAP recording (it does not start with the MCAP magic)".into(),
        });
    }
    let bytes = sdu_files::read_bytes(path, MAX_RECORDING_BYTES, "a recording")?;
    read_bytes(&bytes, &p)
}

/// Read a recording from memory (`name` in messages).
pub fn read_bytes(bytes: &[u8], name: &str) -> Result<Recording, RecordError> {
    let mcap_err = |source| RecordError::Mcap {
        path: name.to_string(),
        source,
    };
    let format = |message: String| RecordError::Format {
        path: name.to_string(),
        message,
    };
    let mut meta: Option<BTreeMap<String, String>> = None;
    for rec in mcap::read::LinearReader::new(bytes).map_err(mcap_err)? {
        if let mcap::records::Record::Metadata(m) = rec.map_err(mcap_err)?
            && m.name == "sdu"
        {
            meta = Some(m.metadata);
        }
    }
    let meta =
        meta.ok_or_else(|| format("no `sdu` metadata record: not an SDU recording".into()))?;
    match meta.get("schema_version").map(String::as_str) {
        Some(v) if v == SCHEMA_VERSION.to_string() => {}
        other => {
            return Err(format(format!(
                "schema version {other:?}; this build reads version {SCHEMA_VERSION}"
            )));
        }
    }
    let mut inputs: BTreeMap<u64, InputsMsg> = BTreeMap::new();
    let mut commands: BTreeMap<u64, CommandMsg> = BTreeMap::new();
    let mut outputs: BTreeMap<u64, OutputsMsg> = BTreeMap::new();
    for (index, msg) in mcap::MessageStream::new(bytes)
        .map_err(mcap_err)?
        .enumerate()
    {
        let msg = msg.map_err(mcap_err)?;
        let topic = msg.channel.topic.clone();
        let data: Cow<'_, [u8]> = msg.data;
        let bad = |source| RecordError::Message {
            path: name.to_string(),
            index,
            topic: topic.clone(),
            source,
        };
        match topic.as_str() {
            INPUTS_TOPIC => {
                let m: InputsMsg = serde_json::from_slice(&data).map_err(bad)?;
                inputs.insert(m.tick, m);
            }
            COMMAND_TOPIC => {
                let m: CommandMsg = serde_json::from_slice(&data).map_err(bad)?;
                commands.insert(m.tick, m);
            }
            OUTPUTS_TOPIC => {
                let m: OutputsMsg = serde_json::from_slice(&data).map_err(bad)?;
                outputs.insert(m.tick, m);
            }
            _ => {}
        }
    }
    let mut ticks = Vec::with_capacity(inputs.len());
    for (tick, i) in inputs {
        let (Some(c), Some(o)) = (commands.remove(&tick), outputs.remove(&tick)) else {
            return Err(format(format!(
                "tick {tick} has inputs but not its command and outputs (a truncated file?)"
            )));
        };
        let mut vi = VehicleInputs::at_rest(0.0);
        vi.units = i.units.each_ref().map(UnitInputs::from);
        vi.command = c.command.map(|t| Twist {
            vx_m_s: t.vx_m_s,
            vy_m_s: t.vy_m_s,
            wz_rad_s: t.wz_rad_s,
        });
        vi.estop = c.estop;
        vi.start = c.start;
        vi.stop = c.stop;
        vi.reset = c.reset;
        ticks.push(RecordedTick {
            tick,
            dt_s: i.dt_s,
            inputs: vi,
            outputs: o.units.each_ref().map(UnitOutputs::from),
        });
    }
    Ok(Recording {
        source: meta.get("source").cloned().unwrap_or_default(),
        config_toml: meta.get("config").cloned().unwrap_or_default(),
        ticks,
    })
}

/// The first difference a replay found.
#[derive(Clone, Debug, PartialEq)]
pub struct Difference {
    /// The tick.
    pub tick: u64,
    /// The unit (0..4 = FL, FR, RL, RR).
    pub unit: usize,
    /// What was recorded.
    pub recorded: UnitOutputs,
    /// What the controller wrote now.
    pub replayed: UnitOutputs,
}

/// Bit-exact equality (NaN equal to NaN: a recorded NaN is a NaN replayed).
fn same(a: &UnitOutputs, b: &UnitOutputs) -> bool {
    let f = |x: f64, y: f64| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
    a.stepper_pulses == b.stepper_pulses
        && f(a.stepper_rate_steps_per_s, b.stepper_rate_steps_per_s)
        && a.stepper_closing == b.stepper_closing
        && a.stepper_enable == b.stepper_enable
        && a.fill_valve == b.fill_valve
        && a.vent_valve == b.vent_valve
        && f(a.throttle_v, b.throttle_v)
        && a.motor_reverse == b.motor_reverse
        && a.brake_low == b.brake_low
        && a.brake_high == b.brake_high
        && a.e_lock == b.e_lock
}

/// Run `controller` on the recording's inputs and time steps; the first tick whose outputs
/// differ from the recorded ones, if any.
pub fn replay(rec: &Recording, controller: &mut VehicleController) -> Option<Difference> {
    for t in &rec.ticks {
        let out = controller.step(&t.inputs, t.dt_s);
        for (unit, (r, n)) in t.outputs.iter().zip(out.units.iter()).enumerate() {
            if !same(r, n) {
                return Some(Difference {
                    tick: t.tick,
                    unit,
                    recorded: *r,
                    replayed: *n,
                });
            }
        }
    }
    None
}
