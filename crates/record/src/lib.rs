//! Record every tick of the controller — the four units' inputs, the command, the four
//! units' outputs — to an MCAP file, and replay a recording against the controller.
//!
//! Why: a field problem becomes a test fixture (copper-rs). `sdu run --record` and `sdu sil
//! --record` write the same format; `sdu replay` runs the controller, built from the
//! parameters stored in the file, on the recorded inputs and time steps, and reports the
//! first tick whose outputs differ. For the same build and parameters there is none: the
//! controller is deterministic and every number reads back bit for bit.
//!
//! ## The file (schema version 2)
//! MCAP, JSON messages with JSON-schema schemas (Foxglove opens it), one message per tick on
//! each channel, `log_time` = `start_realtime_ns` + the tick's deadline since the start
//! \[ns\] (so a run lines up with a PLC trace and a viewer shows the real date):
//!
//! | topic | schema | what |
//! |---|---|---|
//! | `/sdu/inputs` | `sdu.Inputs` | `tick`, `dt_s` (the time step the controller was given), `fresh` (read this tick; false between exchanges at a lower I/O rate; schema 2, true when absent), `units`: four `sdu_hal::UnitInputs`, each an object of its columns (`sdu_hal::Recorded::COLUMNS`, from the hal's channel table: `pot_v`, `accel_fitted`, `accel_v`, … `io_errors`) |
//! | `/sdu/command` | `sdu.Command` | `tick`, `command` (`{vx_m_s, vy_m_s, wz_rad_s}` or null: none this tick), `estop`, `start`, `stop`, `reset`, `plc_watchdog_tripped`, `plc_heartbeat_lost` (the PLC's evidence as the link judged it; schema 2, false when absent) |
//! | `/sdu/outputs` | `sdu.Outputs` | `tick`, `units`: four `sdu_hal::UnitOutputs`, each an object of its columns (`stepper_pulses`, `stepper_rate_steps_per_s`, … `e_lock`) |
//!
//! Units FL, FR, RL, RR in that order; volts, m/s, rad/s, steps/s; `io_errors` is the
//! `sdu_hal::ChannelSet` bit mask (bit n = channel n). A real number that is not finite (an
//! unreadable pot reads NaN) is `null`. Metadata record `sdu`:
//!
//! | key | what |
//! |---|---|
//! | `schema_version` | `2` ([`SCHEMA_VERSION`]: a column added since, with its `since`, raises it) |
//! | `sdu_version` | the writer's version |
//! | `source` | what recorded it (`sdu run --io …`, `sdu sil --scenario … (run k)`) |
//! | `config` | the effective configuration as TOML (`sdu config show`) |
//! | `config_sha256` | `sha256:` and the 64 hex digits of `config`'s SHA-256; a mismatch on read is [`RecordError::ConfigDamaged`] |
//! | `start_realtime_ns` | CLOCK_REALTIME at the start \[ns since the Unix epoch\] (`sdu run`: when the recorder was created, just before the run loop; `sdu sil`: 0, see [`StartTime::EPOCH`]) |
//! | `start_monotonic_ns` | CLOCK_MONOTONIC at the same moment \[ns\], the clock of `sdu run`'s deadlines |
//! | `flush_interval_ns` | [`RecorderOptions::flush_interval_ns`] |
//!
//! Schema 1 (still read; `tests/fixtures/v1.mcap`) had no `config_sha256`, no start, and
//! `log_time` = the deadline since the start.
//!
//! ## Crashes and damage
//! Why: a field recording is most wanted after something went wrong, which is when the
//! process is least likely to finish its file. The recorder closes its chunk and hands it to
//! the OS after the first tick at least [`RecorderOptions::flush_interval_ns`] (default 1 s
//! of recorded time, not the wall clock, so a file is deterministic) after the chunk's first,
//! and at [`MAX_CHUNK_BYTES`]; a chunk is kept in memory until then and written whole, and
//! always holds whole ticks. A SIGKILL (or a power cut, once the OS has written its cache;
//! no fsync is done) loses the open chunk: at most the flush interval plus one tick. Every
//! chunk carries the CRC of its contents.
//!
//! A [`Reader`] walks the file record by record, one chunk in memory at a time (at most
//! [`MAX_CHUNK_READ_BYTES`]; a chunk declaring more is refused unread, as a decompression
//! bomb would be), and keeps every chunk whose CRC matches (a chunk reached in sequence
//! that carries none, CRC 0, is read unverified, as the MCAP specification allows); a
//! chunk that fails, a record the file ends inside, garbage after the last good record are
//! skipped and listed ([`Recording::skipped`], byte offsets and why), and the walk resumes
//! at the next chunk it can verify. A file without summary or footer (not finished) reads
//! as far as it goes. Refused as a corrupt file (not replayed): no `sdu` metadata before
//! the first message, a configuration that fails its hash, a `dt_s` that is not finite and
//! positive or is longer than the time between the deadlines around its tick
//! ([`Reader`]'s `hand_on`: the loop's own bound), tick numbers or deadlines that do not
//! strictly increase on a channel, and — where no part of the file is damaged — a tick
//! missing from one of the three channels, a missing tick number, a first tick other than
//! 0, or no tick at all. [`replay`] runs from tick 0 to the first gap in the tick numbers
//! (a chunk lost in the middle: the controller's state cannot be carried across).
//! [`read`] and [`read_bytes`] collect every tick into a [`Recording`]; `sdu replay`
//! steps the controller tick by tick as the [`Reader`] hands them on.

use sdu_control::drive::Twist;
use sdu_control::vehicle::{VehicleController, VehicleInputs};
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;

mod parse;
mod recover;
pub use recover::{FileSource, SkipReason, Skipped, Source};
use recover::{Item, WalkError};
/// The output frame the recording holds (re-exported: [`replay_all`] hands them out).
pub use sdu_hal::UnitOutputs;
use sdu_hal::{Recorded, UnitInputs};

/// The file format's version (the metadata's `schema_version`): 2, or the newest `since`
/// of a frame's recorded column (a field added to the hal's channel table with `since 3`
/// makes the files this build writes version 3; it reads every version up to its own, a
/// column absent from an older file at its rest value).
pub const SCHEMA_VERSION: u32 = newest_since(
    newest_since(2, <UnitInputs as Recorded>::COLUMNS),
    <UnitOutputs as Recorded>::COLUMNS,
);

/// The larger of `v` and the newest `since` of `columns`.
const fn newest_since(mut v: u32, columns: &[sdu_hal::Column]) -> u32 {
    let mut k = 0;
    while k < columns.len() {
        if let Some(n) = columns[k].since
            && n > v
        {
            v = n;
        }
        k += 1;
    }
    v
}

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
    /// The MCAP writer failed for another reason than the file's I/O (those are
    /// [`RecordError::Io`]).
    #[error("{path}: cannot write the recording: {message}")]
    Write {
        /// Which file.
        path: String,
        /// Why, in one line.
        message: String,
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
    /// A chunk or record larger than a recording's ([`MAX_CHUNK_READ_BYTES`]): a damaged
    /// header or a decompression bomb, refused before it is read or decompressed.
    #[error(
        "{path}: the {what} at byte {offset} {}, over the {MAX_CHUNK_READ_BYTES} bytes a recording's chunk may hold (docs/limits.md): refused unread (a damaged header, or a decompression bomb)",
        size_text(*.declared, *.decompressed)
    )]
    TooLarge {
        /// Which file.
        path: String,
        /// Where the chunk or record starts \[byte offset\].
        offset: u64,
        /// `chunk` or `record`.
        what: &'static str,
        /// `declared` is the size of its records once decompressed (else its own length).
        decompressed: bool,
        /// The bytes it declares.
        declared: u64,
    },
    /// The stored configuration does not match its hash.
    #[error(
        "{path}: the stored configuration is damaged (hash {computed}, the file says {stored})"
    )]
    ConfigDamaged {
        /// Which file.
        path: String,
        /// The hash the metadata holds.
        stored: String,
        /// The hash of the configuration it holds.
        computed: String,
    },
    /// Not a recording of this format, or impossible contents (a corrupt file).
    #[error("{path}: {message}")]
    Format {
        /// Which file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

/// A writer's error as a [`RecordError`]: the I/O error it carries, if any (a full disk),
/// else its one-line text (the chain of `mcap`'s encoder error is `binrw`'s backtrace).
fn write_error(path: &str, e: mcap::McapError) -> RecordError {
    let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(&e);
    while let Some(c) = cause {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            return RecordError::Io {
                path: path.to_string(),
                source: std::io::Error::new(io.kind(), io.to_string()),
            };
        }
        cause = c.source();
    }
    RecordError::Write {
        path: path.to_string(),
        message: e.to_string(),
    }
}

/// What a [`RecordError::TooLarge`] declares.
fn size_text(declared: u64, decompressed: bool) -> String {
    if decompressed {
        format!("declares {declared} bytes once decompressed")
    } else {
        format!("is {declared} bytes long")
    }
}

mod messages;
pub use messages::{CommandMsg, InputsMsg, OutputsMsg, TwistMsg};

const INPUTS_TOPIC: &str = "/sdu/inputs";
const COMMAND_TOPIC: &str = "/sdu/command";
const OUTPUTS_TOPIC: &str = "/sdu/outputs";

/// The JSON schemas of the three channels (draft 2020-12), from the messages' declarations.
fn schema(topic: &str) -> serde_json::Value {
    match topic {
        INPUTS_TOPIC => InputsMsg::schema(),
        COMMAND_TOPIC => CommandMsg::schema(),
        _ => OutputsMsg::schema(),
    }
}

/// When a recording started: log times are `realtime_ns` plus the tick's deadline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StartTime {
    /// CLOCK_REALTIME at the start \[ns since the Unix epoch\].
    pub realtime_ns: u64,
    /// CLOCK_MONOTONIC at the start \[ns\] (the clock `sdu run`'s deadlines are kept on).
    pub monotonic_ns: u64,
}

impl StartTime {
    /// A fixed start, the epoch on both clocks: what `sdu sil --record` uses, so that a SIL
    /// recording is the same file run after run (log times = simulated time).
    pub const EPOCH: Self = Self {
        realtime_ns: 0,
        monotonic_ns: 0,
    };

    /// Both clocks now.
    pub fn now() -> Self {
        let realtime_ns = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX));
        // CLOCK_MONOTONIC cannot fail on Linux for a valid clock id; zero if it ever did.
        let monotonic_ns = nix::time::clock_gettime(nix::time::ClockId::CLOCK_MONOTONIC)
            .map_or(0, |t| {
                u64::try_from(std::time::Duration::from(t).as_nanos()).unwrap_or(u64::MAX)
            });
        Self {
            realtime_ns,
            monotonic_ns,
        }
    }
}

/// The default [`RecorderOptions::flush_interval_ns`]: 1 s of recorded time.
pub const DEFAULT_FLUSH_INTERVAL_NS: u64 = 1_000_000_000;

/// The largest chunk [bytes of uncompressed messages]: a chunk is also closed once it holds
/// this much, whatever the flush interval (about 0.5 s at 1 kHz).
pub const MAX_CHUNK_BYTES: usize = 1 << 20;

/// How a [`Recorder`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RecorderOptions {
    /// The open chunk is closed and handed to the OS after the first tick whose deadline is
    /// at least this long after the chunk's first tick \[ns of recorded time\]: a crash loses
    /// at most this plus one tick. Recorded time, not the wall clock, so that the file is
    /// deterministic.
    pub flush_interval_ns: u64,
    /// When the recording started.
    pub start: StartTime,
}

impl RecorderOptions {
    /// Starting at `start`, flushing every [`DEFAULT_FLUSH_INTERVAL_NS`].
    pub fn starting_at(start: StartTime) -> Self {
        Self {
            flush_interval_ns: DEFAULT_FLUSH_INTERVAL_NS,
            start,
        }
    }

    /// Starting now ([`StartTime::now`]), flushing every [`DEFAULT_FLUSH_INTERVAL_NS`].
    pub fn starting_now() -> Self {
        Self::starting_at(StartTime::now())
    }

    /// The same, flushing every `ns` of recorded time.
    pub fn flush_interval_ns(self, ns: u64) -> Self {
        Self {
            flush_interval_ns: ns,
            ..self
        }
    }
}

/// The SHA-256 of `text`, as `sha256:` and 64 hex digits (the metadata's `config_sha256`).
pub fn config_hash(text: &str) -> String {
    use sha2::Digest;
    let d = sha2::Sha256::digest(text.as_bytes());
    let mut s = String::with_capacity(7 + 64);
    s.push_str("sha256:");
    for b in d.iter() {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

/// Writes a recording, one tick at a time.
pub struct Recorder<W: Write + Seek> {
    path: String,
    out: mcap::Writer<W>,
    channels: [u16; 3],
    sequence: u32,
    options: RecorderOptions,
    /// The deadline of the open chunk's first tick (None: no chunk open).
    chunk_start_ns: Option<u64>,
    /// The bytes of messages in the open chunk.
    chunk_bytes: usize,
    /// One message's JSON, reused tick after tick (no allocation per tick once grown).
    buf: Vec<u8>,
}

impl Recorder<std::io::BufWriter<std::fs::File>> {
    /// Create `path`; `config_toml` is the effective configuration (stored for replay),
    /// `source` says what records.
    pub fn create(
        path: &Path,
        config_toml: &str,
        source: &str,
        options: RecorderOptions,
    ) -> Result<Self, RecordError> {
        let p = path.display().to_string();
        let file = std::fs::File::create(path).map_err(|source| RecordError::Io {
            path: p.clone(),
            source,
        })?;
        Self::new(
            std::io::BufWriter::new(file),
            &p,
            config_toml,
            source,
            options,
        )
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// A recorder writing to `w` (`name` in messages).
    pub fn new(
        w: W,
        name: &str,
        config_toml: &str,
        source: &str,
        options: RecorderOptions,
    ) -> Result<Self, RecordError> {
        let mcap_err = |e| write_error(name, e);
        // Chunks are closed here (flush interval, MAX_CHUNK_BYTES), always between two
        // ticks, so a chunk holds whole ticks; each is kept in memory until it is closed and
        // then written whole (`disable_seeking`), so a crash leaves at most one cut record.
        let opts = mcap::WriteOptions::new()
            .chunk_size(None)
            .disable_seeking(true);
        let mut out = mcap::Writer::with_options(w, opts).map_err(mcap_err)?;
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
        meta.insert("config_sha256".to_string(), config_hash(config_toml));
        meta.insert(
            "start_realtime_ns".to_string(),
            options.start.realtime_ns.to_string(),
        );
        meta.insert(
            "start_monotonic_ns".to_string(),
            options.start.monotonic_ns.to_string(),
        );
        meta.insert(
            "flush_interval_ns".to_string(),
            options.flush_interval_ns.to_string(),
        );
        out.write_metadata(&mcap::records::Metadata {
            name: "sdu".to_string(),
            metadata: meta,
        })
        .map_err(mcap_err)?;
        // The channels and the metadata reach the OS before the first tick.
        out.flush().map_err(mcap_err)?;
        Ok(Self {
            path: name.to_string(),
            out,
            channels,
            sequence: 0,
            options,
            chunk_start_ns: None,
            chunk_bytes: 0,
            buf: Vec::with_capacity(2048),
        })
    }

    /// Record one tick: `t_ns` its deadline since the start (its log time is the start's
    /// CLOCK_REALTIME plus that), `dt_s` the step the controller was given, what it read and
    /// what it wrote. Closes the chunk and flushes the file when the flush interval is up.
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
            units: inputs.units,
            fresh: inputs.fresh,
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
            plc_watchdog_tripped: inputs.plc.watchdog_tripped,
            plc_heartbeat_lost: inputs.plc.heartbeat_lost,
        };
        let outputs_msg = OutputsMsg {
            tick,
            units: *outputs,
        };
        let log_time = self.options.start.realtime_ns.saturating_add(t_ns);
        let mcap_err = |e| write_error(&self.path, e);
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
                        log_time,
                        publish_time: log_time,
                    },
                    &self.buf,
                )
                .map_err(mcap_err)?;
            // The message record: its header (31 bytes) and data.
            self.chunk_bytes += 31 + self.buf.len();
        }
        self.sequence = self.sequence.wrapping_add(1);
        let first = *self.chunk_start_ns.get_or_insert(t_ns);
        if t_ns.saturating_sub(first) >= self.options.flush_interval_ns
            || self.chunk_bytes >= MAX_CHUNK_BYTES
        {
            self.out.flush().map_err(mcap_err)?;
            self.chunk_start_ns = None;
            self.chunk_bytes = 0;
        }
        Ok(())
    }

    /// Finish the file (its last chunk, summary and footer); the writer is handed back,
    /// flushed (`sdu sil` renames its temporary file into place).
    pub fn finish(mut self) -> Result<W, RecordError> {
        let mcap_err = |e| write_error(&self.path, e);
        self.out.finish().map_err(mcap_err)?;
        // The buffered tail reaches the OS here, its error reported (a drop would lose it).
        let mut w = self.out.into_inner();
        w.flush().map_err(|source| RecordError::Io {
            path: self.path.clone(),
            source,
        })?;
        Ok(w)
    }
}

/// One recorded tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordedTick {
    /// Tick number.
    pub tick: u64,
    /// Its deadline since the start \[ns\] (schema 1: the log time itself).
    pub t_ns: u64,
    /// The time step the controller was given \[s\].
    pub dt_s: f64,
    /// What it read.
    pub inputs: VehicleInputs,
    /// What it wrote.
    pub outputs: [UnitOutputs; 4],
}

/// What a recording says of itself (its `sdu` metadata), read before its first tick.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// The file's schema version (1 or 2).
    pub schema_version: u32,
    /// What recorded it.
    pub source: String,
    /// The effective configuration (TOML).
    pub config_toml: String,
    /// When it started (schema 2; schema 1 recorded none).
    pub start: Option<StartTime>,
}

/// A recording read back whole ([`read`], [`read_bytes`]: every tick in memory; `sdu
/// replay` streams them with a [`Reader`] instead).
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// The file's schema version (1 or 2).
    pub schema_version: u32,
    /// What recorded it.
    pub source: String,
    /// The effective configuration (TOML).
    pub config_toml: String,
    /// When it started (schema 2; schema 1 recorded none).
    pub start: Option<StartTime>,
    /// The ticks recovered, in order.
    pub ticks: Vec<RecordedTick>,
    /// The regions of the file that were skipped (damaged or cut short), in file order.
    pub skipped: Vec<Skipped>,
    /// Ticks that lost some of their messages to a skipped region (left out of `ticks`).
    pub incomplete_ticks: Vec<u64>,
    /// The file ends with its summary and footer (the recorder was finished).
    pub finished: bool,
}

impl Recording {
    /// The ticks a replay can run: from tick 0 up to the first gap in the tick numbers (a
    /// chunk lost in the middle; the controller's state cannot be carried across it).
    pub fn replayable(&self) -> &[RecordedTick] {
        if self.ticks.first().is_none_or(|t| t.tick != 0) {
            return &[];
        }
        let n = self
            .ticks
            .windows(2)
            .position(|w| w[1].tick != w[0].tick + 1)
            .map_or(self.ticks.len(), |k| k + 1);
        &self.ticks[..n]
    }
}

/// The largest chunk a recording is read with \[bytes\], decompressed and compressed alike,
/// and the largest record outside chunks: 16 MiB, 16 times the largest chunk this writer
/// closes ([`MAX_CHUNK_BYTES`] and one tick's messages, about 3 KiB), so that a later
/// writer's larger chunks (a longer flush interval at a higher rate) still read. A chunk
/// is decompressed whole (its CRC covers all of it), so this bounds a replay's memory: at
/// most two chunks' bytes (compressed and decompressed) and an index of their messages,
/// tens of megabytes whatever the file's size. A chunk declaring more is refused unread
/// ([`RecordError::TooLarge`]): a damaged header, or a decompression bomb (a few kilobytes
/// of zstd that declare gigabytes of zeros).
pub const MAX_CHUNK_READ_BYTES: u64 = 16 * MAX_CHUNK_BYTES as u64;

/// The most ticks held while they wait for a message on another channel: a tick's three
/// messages are written one after the other (in one chunk), so more than this waiting means
/// a channel's messages are lost, and the oldest is left out as incomplete (a bound on the
/// memory a file that lacks a channel can take; assumed: 1 s of ticks at 1 kHz).
const MAX_PENDING_TICKS: usize = 1024;

/// A recovered tick, and whether a replay runs it (it is in the run from tick 0 up to the
/// first gap: [`Recording::replayable`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recovered {
    /// The tick.
    pub tick: RecordedTick,
    /// In the replayable run.
    pub replayable: bool,
}

/// What a [`Reader`] found besides the ticks, once they are all read.
#[derive(Clone, Debug, PartialEq)]
pub struct Ending {
    /// The regions of the file that were skipped (damaged or cut short), in file order.
    pub skipped: Vec<Skipped>,
    /// Ticks that lost some of their messages to a skipped region (left out).
    pub incomplete_ticks: Vec<u64>,
    /// The file ends with its summary and footer (the recorder was finished).
    pub finished: bool,
    /// The ticks recovered.
    pub recovered: usize,
    /// The ticks a replay runs (from tick 0 to the first gap).
    pub replayable: usize,
    /// The replayable run ends at a gap after a lost region: its last tick, and the next
    /// tick recovered.
    pub stops: Option<(u64, u64)>,
}

/// A tick's messages as they are found.
#[derive(Default)]
struct Partial {
    inputs: Option<(u64, InputsMsg)>,
    command: Option<CommandMsg>,
    outputs: Option<OutputsMsg>,
}

impl Partial {
    fn has(&self, slot: usize) -> bool {
        match slot {
            0 => self.inputs.is_some(),
            1 => self.command.is_some(),
            _ => self.outputs.is_some(),
        }
    }

    /// The tick, if all three messages are there.
    fn into_tick(self, tick: u64) -> Option<RecordedTick> {
        let (Some((t_ns, i)), Some(c), Some(o)) = (self.inputs, self.command, self.outputs) else {
            return None;
        };
        let mut vi = VehicleInputs::at_rest(0.0);
        vi.units = i.units;
        vi.fresh = i.fresh;
        vi.command = c.command.map(|t| Twist {
            vx_m_s: t.vx_m_s,
            vy_m_s: t.vy_m_s,
            wz_rad_s: t.wz_rad_s,
        });
        vi.estop = c.estop;
        vi.start = c.start;
        vi.stop = c.stop;
        vi.reset = c.reset;
        vi.plc = sdu_hal::PlcLink {
            watchdog_tripped: c.plc_watchdog_tripped,
            heartbeat_lost: c.plc_heartbeat_lost,
        };
        Some(RecordedTick {
            tick,
            t_ns,
            dt_s: i.dt_s,
            inputs: vi,
            outputs: o.units,
        })
    }
}

const TOPICS: [&str; 3] = [INPUTS_TOPIC, COMMAND_TOPIC, OUTPUTS_TOPIC];

/// The channel ids this writer gives (schema 1 and 2): the fallback for a file whose
/// channel records were lost with a damaged chunk.
const WRITER_CHANNELS: [(u16, &str); 3] =
    [(1, INPUTS_TOPIC), (2, COMMAND_TOPIC), (3, OUTPUTS_TOPIC)];

/// A number as a message shows it: plain, or in exponent form when very large or small
/// (`1e308`, not 309 digits).
fn num(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Reads a recording tick by tick, one chunk in memory at a time ([`MAX_CHUNK_READ_BYTES`]),
/// checking it as it goes (module docs: what is refused as a corrupt file). Its header (the
/// `sdu` metadata) is read and checked when it is opened, before the first tick.
pub struct Reader<S> {
    name: String,
    walker: recover::Walker<S>,
    header: Header,
    origin_ns: u64,
    topics: BTreeMap<u16, String>,
    /// Messages seen (the index in errors).
    index: usize,
    /// The last tick seen on each channel.
    last: [Option<u64>; 3],
    pending: BTreeMap<u64, Partial>,
    /// The last complete tick, held until the next one bounds its time step.
    held: Option<RecordedTick>,
    /// The deadline of the tick handed out last \[ns\].
    prev_ns: Option<u64>,
    ready: std::collections::VecDeque<Recovered>,
    skipped: Vec<Skipped>,
    incomplete: Vec<u64>,
    first: Option<u64>,
    last_out: Option<u64>,
    replaying: bool,
    stops: Option<(u64, u64)>,
    recovered: usize,
    replayable: usize,
    done: bool,
}

impl Reader<FileSource> {
    /// Open the recording `path` and read its header.
    pub fn open(path: &Path) -> Result<Self, RecordError> {
        let p = path.display().to_string();
        let io = |source| RecordError::Io {
            path: p.clone(),
            source,
        };
        // The file's type before it is opened: opening a FIFO blocks until a writer comes,
        // and a recording is read where the walk is (positional reads: a regular file).
        let m = std::fs::metadata(path).map_err(io)?;
        if !m.is_file() {
            return Err(RecordError::Format {
                path: p,
                message: if m.is_dir() {
                    "is a directory, not a recording".into()
                } else {
                    "not a regular file (a recording is read from a file)".into()
                },
            });
        }
        let file = std::fs::File::open(path).map_err(io)?;
        let src = FileSource::new(file).map_err(io)?;
        Self::start(src, p)
    }
}

impl<'a> Reader<&'a [u8]> {
    /// A recording in memory (`name` in messages), its header read.
    pub fn from_bytes(bytes: &'a [u8], name: &str) -> Result<Self, RecordError> {
        Self::start(bytes, name.to_string())
    }
}

impl<S: Source> Reader<S> {
    fn start(src: S, name: String) -> Result<Self, RecordError> {
        let format = |message: String| RecordError::Format {
            path: name.clone(),
            message,
        };
        let mut magic = [0u8; 8];
        if src.size() < 8 || src.read_at(0, &mut magic).is_err() || magic != *mcap::MAGIC {
            return Err(format(
                "not an MCAP recording (it does not start with the MCAP magic)".into(),
            ));
        }
        let mut walker = recover::Walker::new(src);
        let mut topics = BTreeMap::new();
        let mut skipped = Vec::new();
        // The metadata comes before the first tick (the writer writes it when it is created).
        let meta = loop {
            let item = walker.next().map_err(|e| walk_error(&name, e))?;
            let ticks_first = match item {
                Some(Item::Metadata(n, m)) if n == "sdu" => break m,
                Some(Item::Channel(id, topic)) => {
                    topics.entry(id).or_insert(topic);
                    false
                }
                Some(Item::Skipped(s)) => {
                    skipped.push(s);
                    false
                }
                Some(Item::Chunk(c)) => {
                    let mut messages = false;
                    for r in c.records {
                        match r {
                            recover::InChunk::Channel(id, topic) => {
                                topics.entry(id).or_insert(topic);
                            }
                            recover::InChunk::Message { .. } => messages = true,
                        }
                    }
                    messages
                }
                Some(Item::Message(..)) => true,
                None => {
                    return Err(format(if skipped.is_empty() {
                        "no `sdu` metadata record: not an SDU recording".into()
                    } else {
                        format!(
                            "no `sdu` metadata record (the file is damaged: {})",
                            skipped_text(&skipped)
                        )
                    }));
                }
                Some(Item::Metadata(..)) => false,
            };
            if ticks_first {
                return Err(format(if skipped.is_empty() {
                    "no `sdu` metadata record before its first message: not an SDU recording".into()
                } else {
                    format!(
                        "no `sdu` metadata record (the file is damaged: {})",
                        skipped_text(&skipped)
                    )
                }));
            }
        };
        let schema_version = match meta.get("schema_version").map(|v| v.parse::<u32>()) {
            Some(Ok(v)) if (1..=SCHEMA_VERSION).contains(&v) => v,
            _ => {
                let other = meta.get("schema_version").map(|v| parse::shown(v));
                return Err(format(format!(
                    "schema version {}; this build reads versions 1 to {SCHEMA_VERSION}",
                    other.as_deref().unwrap_or("missing")
                )));
            }
        };
        let config_toml = meta.get("config").cloned().unwrap_or_default();
        let mut start = None;
        if schema_version >= 2 {
            let stored = meta.get("config_sha256").map_or("none", String::as_str);
            let computed = config_hash(&config_toml);
            if stored != computed {
                return Err(RecordError::ConfigDamaged {
                    path: name,
                    stored: parse::shown(stored),
                    computed,
                });
            }
            let ns = |key: &str| {
                meta.get(key)
                    .and_then(|v| v.parse::<u64>().ok())
                    .ok_or_else(|| {
                        format(format!("metadata `{key}` missing or not a whole number"))
                    })
            };
            start = Some(StartTime {
                realtime_ns: ns("start_realtime_ns")?,
                monotonic_ns: ns("start_monotonic_ns")?,
            });
        }
        Ok(Self {
            origin_ns: start.map_or(0, |s| s.realtime_ns),
            header: Header {
                schema_version,
                source: meta.get("source").cloned().unwrap_or_default(),
                config_toml,
                start,
            },
            name,
            walker,
            topics,
            index: 0,
            last: [None; 3],
            pending: BTreeMap::new(),
            held: None,
            prev_ns: None,
            ready: std::collections::VecDeque::new(),
            skipped,
            incomplete: Vec::new(),
            first: None,
            last_out: None,
            replaying: true,
            stops: None,
            recovered: 0,
            replayable: 0,
            done: false,
        })
    }

    /// What the recording says of itself.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// The next recovered tick, in order; none after the last. An impossible content is an
    /// error when it is met (a time step, a tick number out of order); a missing tick or
    /// message in a file with no damaged region, or no tick at all, when the file ends.
    pub fn next_tick(&mut self) -> Result<Option<Recovered>, RecordError> {
        loop {
            if let Some(r) = self.ready.pop_front() {
                return Ok(Some(r));
            }
            if self.done {
                return Ok(None);
            }
            match self.walker.next().map_err(|e| walk_error(&self.name, e))? {
                None => self.end()?,
                Some(Item::Skipped(s)) => self.skipped.push(s),
                Some(Item::Channel(id, topic)) => {
                    self.topics.entry(id).or_insert(topic);
                }
                Some(Item::Metadata(..)) => {}
                Some(Item::Message(ch, log_time, data)) => self.message(ch, log_time, &data)?,
                Some(Item::Chunk(c)) => {
                    for r in c.records {
                        match r {
                            recover::InChunk::Channel(id, topic) => {
                                self.topics.entry(id).or_insert(topic);
                            }
                            recover::InChunk::Message {
                                channel_id,
                                log_time,
                                data,
                            } => self.message(channel_id, log_time, &c.data[data])?,
                        }
                    }
                }
            }
        }
    }

    /// What was found besides the ticks (complete once [`Reader::next_tick`] gave none).
    pub fn ending(&self) -> Ending {
        Ending {
            skipped: self.skipped.clone(),
            incomplete_ticks: self.incomplete.clone(),
            finished: self.walker.finished,
            recovered: self.recovered,
            replayable: self.replayable,
            stops: self.stops,
        }
    }

    fn format(&self, message: String) -> RecordError {
        RecordError::Format {
            path: self.name.clone(),
            message,
        }
    }

    /// The channel's slot (0 inputs, 1 command, 2 outputs), if it is one of the three.
    fn slot(&self, channel: u16) -> Option<usize> {
        let topic = match self.topics.get(&channel) {
            Some(t) => t.as_str(),
            None => WRITER_CHANNELS
                .iter()
                .find(|(id, t)| *id == channel && !self.topics.values().any(|v| v == t))
                .map(|(_, t)| *t)?,
        };
        TOPICS.iter().position(|t| *t == topic)
    }

    fn message(&mut self, channel: u16, log_time: u64, data: &[u8]) -> Result<(), RecordError> {
        let index = self.index;
        self.index += 1;
        let Some(slot) = self.slot(channel) else {
            return Ok(());
        };
        let bad = |source| RecordError::Message {
            path: self.name.clone(),
            index,
            topic: TOPICS[slot].to_string(),
            source,
        };
        let tick = match slot {
            0 => {
                let m: InputsMsg = serde_json::from_slice(data).map_err(bad)?;
                if !(m.dt_s.is_finite() && m.dt_s > 0.0) {
                    return Err(self.format(format!(
                        "tick {}: recorded time step dt_s = {} is not finite and positive: a corrupt file",
                        m.tick,
                        num(m.dt_s)
                    )));
                }
                let Some(t_ns) = log_time.checked_sub(self.origin_ns) else {
                    return Err(self.format(format!(
                        "tick {}: log time {log_time} ns before the recorded start {} ns: a corrupt file",
                        m.tick, self.origin_ns
                    )));
                };
                let tick = m.tick;
                self.pending.entry(tick).or_default().inputs = Some((t_ns, m));
                tick
            }
            1 => {
                let m: CommandMsg = serde_json::from_slice(data).map_err(bad)?;
                let tick = m.tick;
                self.pending.entry(tick).or_default().command = Some(m);
                tick
            }
            _ => {
                let m: OutputsMsg = serde_json::from_slice(data).map_err(bad)?;
                let tick = m.tick;
                self.pending.entry(tick).or_default().outputs = Some(m);
                tick
            }
        };
        if let Some(prev) = self.last[slot].replace(tick)
            && tick <= prev
        {
            return Err(self.format(format!(
                "{}: tick {tick} after tick {prev} (ticks must strictly increase): a corrupt file",
                TOPICS[slot]
            )));
        }
        self.settle(false)
    }

    /// Hand on the waiting ticks that are complete, in order, and leave out as incomplete
    /// those a channel has gone past without their message (all of them at the end).
    fn settle(&mut self, at_end: bool) -> Result<(), RecordError> {
        loop {
            let crowded = self.pending.len() > MAX_PENDING_TICKS;
            let Some(entry) = self.pending.first_entry() else {
                break;
            };
            let tick = *entry.key();
            let p = entry.get();
            let complete = (0..3).all(|s| p.has(s));
            let passed = (0..3).all(|s| p.has(s) || self.last[s].is_some_and(|l| l > tick));
            if !(complete || passed || at_end || crowded) {
                break;
            }
            match entry.remove().into_tick(tick) {
                Some(t) => self.complete(t)?,
                None => self.incomplete.push(tick),
            }
        }
        Ok(())
    }

    /// A complete tick: the one before it is handed on, its time step bounded by this
    /// one's deadline.
    fn complete(&mut self, t: RecordedTick) -> Result<(), RecordError> {
        if let Some(prev) = self.held.take() {
            if t.t_ns <= prev.t_ns {
                return Err(self.format(format!(
                    "tick {}: its deadline {} ns is not after tick {}'s ({} ns): a corrupt file",
                    t.tick, t.t_ns, prev.tick, prev.t_ns
                )));
            }
            self.hand_on(prev, Some(&t))?;
        }
        self.held = Some(t);
        Ok(())
    }

    /// Check `t`'s time step against the deadlines around it, and hand it on.
    ///
    /// Why this bound: the loop sleeps until a tick's deadline and steps the controller
    /// with the time since its previous wake, and a tick ends before the next deadline it
    /// keeps (an overrun skips the missed ones: `sdu_runtime`); so a tick's step is at most
    /// the time from the previous tick's deadline to the next one's (`sdu sil`: two
    /// periods). For the last tick no next deadline is known: at most what a recording's
    /// clock counts (2⁶⁴ ns). 1 ns of slack: a SIL deadline is rounded to the nanosecond.
    fn hand_on(&mut self, t: RecordedTick, next: Option<&RecordedTick>) -> Result<(), RecordError> {
        let from_ns = self.prev_ns.unwrap_or(0);
        let bound_ns = next.map_or(u64::MAX, |n| n.t_ns - from_ns);
        if t.dt_s * 1e9 > bound_ns as f64 + 1.0 {
            let what = match next {
                Some(n) => format!(
                    "the {} s from the deadline before it to tick {}'s",
                    num(bound_ns as f64 * 1e-9),
                    n.tick
                ),
                None => "the 584 years (2^64 ns) a recording's clock counts".into(),
            };
            return Err(self.format(format!(
                "tick {}: recorded time step dt_s = {} s is longer than {what}: a corrupt file",
                t.tick,
                num(t.dt_s)
            )));
        }
        self.prev_ns = Some(t.t_ns);
        self.first.get_or_insert(t.tick);
        let replayable = self.replaying
            && match self.last_out {
                None => t.tick == 0,
                Some(p) => t.tick == p + 1,
            };
        if self.replaying && !replayable {
            self.replaying = false;
            self.stops = self.last_out.map(|p| (p, t.tick));
        }
        self.last_out = Some(t.tick);
        self.recovered += 1;
        self.replayable += usize::from(replayable);
        self.ready.push_back(Recovered {
            tick: t,
            replayable,
        });
        Ok(())
    }

    /// The file is over: the waiting ticks handed on, and what can only be judged now.
    fn end(&mut self) -> Result<(), RecordError> {
        self.done = true;
        self.settle(true)?;
        if let Some(t) = self.held.take() {
            self.hand_on(t, None)?;
        }
        if self.skipped.is_empty() {
            if let Some(&t) = self.incomplete.first() {
                return Err(self.format(format!(
                    "tick {t} is missing from one of the three channels, and no part of the file is damaged: a corrupt file"
                )));
            }
            if let Some(t) = self.first.filter(|&t| t != 0) {
                return Err(self.format(format!(
                    "its first tick is tick {t}, not 0, and no part of the file is damaged: a corrupt file"
                )));
            }
            if let Some((a, b)) = self.stops {
                return Err(self.format(format!(
                    "tick {} is missing (tick {b} follows tick {a}), and no part of the file is damaged: a corrupt file",
                    a + 1
                )));
            }
        }
        if self.recovered == 0 {
            return Err(self.format(if self.skipped.is_empty() {
                "no tick recorded".into()
            } else {
                format!(
                    "no complete tick could be recovered ({})",
                    skipped_text(&self.skipped)
                )
            }));
        }
        Ok(())
    }

    /// Every tick, into a [`Recording`].
    fn collect(mut self) -> Result<Recording, RecordError> {
        let mut ticks = Vec::new();
        while let Some(r) = self.next_tick()? {
            ticks.push(r.tick);
        }
        let e = self.ending();
        Ok(Recording {
            schema_version: self.header.schema_version,
            source: self.header.source,
            config_toml: self.header.config_toml,
            start: self.header.start,
            ticks,
            skipped: e.skipped,
            incomplete_ticks: e.incomplete_ticks,
            finished: e.finished,
        })
    }
}

fn walk_error(name: &str, e: WalkError) -> RecordError {
    match e {
        WalkError::Io(source) => RecordError::Io {
            path: name.to_string(),
            source,
        },
        WalkError::TooLarge {
            offset,
            what,
            decompressed,
            declared,
        } => RecordError::TooLarge {
            path: name.to_string(),
            offset,
            what,
            decompressed,
            declared,
        },
    }
}

/// Read a recording whole, recovering every verified chunk of a damaged or unfinished file
/// ([`Recording::skipped`] says what was left out).
pub fn read(path: &Path) -> Result<Recording, RecordError> {
    Reader::open(path)?.collect()
}

/// Read a recording from memory (`name` in messages).
pub fn read_bytes(bytes: &[u8], name: &str) -> Result<Recording, RecordError> {
    Reader::from_bytes(bytes, name)?.collect()
}

/// The skipped regions in one line (the first three, and how many more).
pub fn skipped_text(skipped: &[Skipped]) -> String {
    let list: Vec<String> = skipped.iter().take(3).map(ToString::to_string).collect();
    let more = skipped.len().saturating_sub(3);
    if more > 0 {
        format!("skipped {}; and {more} more region(s)", list.join("; "))
    } else {
        format!("skipped {}", list.join("; "))
    }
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

/// Run `controller` on the recording's replayable ticks ([`Recording::replayable`]); the
/// first tick whose outputs differ from the recorded ones, if any.
pub fn replay(rec: &Recording, controller: &mut VehicleController) -> Option<Difference> {
    rec.replayable()
        .iter()
        .find_map(|t| replay_tick(controller, t).1)
}

/// Step `controller` on one recorded tick: what it wrote now, and how that differs from the
/// recorded outputs (bit for bit, a NaN equal to a NaN), if it does.
pub fn replay_tick(
    controller: &mut VehicleController,
    t: &RecordedTick,
) -> ([UnitOutputs; 4], Option<Difference>) {
    let out = controller.step(&t.inputs, t.dt_s);
    (out.units, first_difference(t, &out.units))
}

fn first_difference(t: &RecordedTick, replayed: &[UnitOutputs; 4]) -> Option<Difference> {
    t.outputs
        .iter()
        .zip(replayed.iter())
        .enumerate()
        .find(|(_, (r, n))| !same(r, n))
        .map(|(unit, (r, n))| Difference {
            tick: t.tick,
            unit,
            recorded: *r,
            replayed: *n,
        })
}

/// What [`replay_all`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplaySummary {
    /// Ticks replayed.
    pub ticks: usize,
    /// Ticks whose outputs differ from the recorded ones.
    pub differing: usize,
    /// The first of them.
    pub first: Option<Difference>,
}

/// Run `controller` on every replayable tick, not stopping at a difference; `each` sees
/// every tick with what the controller wrote now (an alternative trace) and whether that
/// differs from the recorded outputs (bit for bit, a NaN equal to a NaN).
pub fn replay_all(
    rec: &Recording,
    controller: &mut VehicleController,
    mut each: impl FnMut(&RecordedTick, &[UnitOutputs; 4], bool),
) -> ReplaySummary {
    let mut s = ReplaySummary {
        ticks: 0,
        differing: 0,
        first: None,
    };
    for t in rec.replayable() {
        let (out, d) = replay_tick(controller, t);
        each(t, &out, d.is_some());
        s.ticks += 1;
        if let Some(d) = d {
            s.differing += 1;
            s.first.get_or_insert(d);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disk that fills after `room` bytes.
    struct Full {
        room: usize,
        at: u64,
    }

    impl std::io::Write for Full {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            if b.len() > self.room {
                return Err(std::io::Error::from(std::io::ErrorKind::StorageFull));
            }
            self.room -= b.len();
            self.at += b.len() as u64;
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl std::io::Seek for Full {
        fn seek(&mut self, _: std::io::SeekFrom) -> std::io::Result<u64> {
            Ok(self.at)
        }
    }

    #[test]
    fn a_full_disk_is_an_io_error_of_one_line_whichever_record_it_stops() {
        let vi = VehicleInputs::at_rest(1.0);
        let opts = RecorderOptions::starting_at(StartTime::EPOCH).flush_interval_ns(1);
        let mut seen = 0;
        for room in [0, 10, 200, 2_000, 20_000, 200_000] {
            let full = Full { room, at: 0 };
            let e = match Recorder::new(full, "full.mcap", "# c", "test", opts) {
                Err(e) => e,
                Ok(mut r) => match (0..1000)
                    .map(|k| r.tick(k, k * 1_000_000, 1e-3, &vi, &[UnitOutputs::OFF; 4]))
                    .find_map(Result::err)
                {
                    Some(e) => e,
                    None => continue,
                },
            };
            seen += 1;
            assert!(
                matches!(&e, RecordError::Io { source, .. }
                    if source.kind() == std::io::ErrorKind::StorageFull),
                "{e:?}"
            );
            // The text with its whole chain, as the CLI prints it.
            let mut text = e.to_string();
            let mut cause = std::error::Error::source(&e);
            while let Some(c) = cause {
                text.push_str(&format!(": {c}"));
                cause = c.source();
            }
            assert!(text.starts_with("full.mcap: "), "{text}");
            assert!(!text.contains('\n') && !text.contains("binrw"), "{text}");
        }
        assert!(seen >= 5, "{seen} of the disks filled");
    }

    #[test]
    fn a_tick_missing_from_one_channel_is_a_corrupt_file() {
        let mut buf = std::io::Cursor::new(Vec::new());
        let opts = RecorderOptions::starting_at(StartTime::EPOCH);
        let mut rec = Recorder::new(&mut buf, "memory", "# c", "test", opts).expect("recorder");
        let vi = VehicleInputs::at_rest(1.0);
        rec.tick(0, 0, 1e-3, &vi, &[UnitOutputs::OFF; 4])
            .expect("tick");
        // Tick 1 on /sdu/inputs only.
        let msg = InputsMsg {
            tick: 1,
            dt_s: 1e-3,
            units: vi.units,
            fresh: true,
        };
        let data = serde_json::to_vec(&msg).expect("json");
        let header = mcap::records::MessageHeader {
            channel_id: rec.channels[0],
            sequence: 1,
            log_time: 1_000_000,
            publish_time: 1_000_000,
        };
        rec.out
            .write_to_known_channel(&header, &data)
            .expect("message");
        rec.finish().expect("finish");
        let e = read_bytes(&buf.into_inner(), "one-sided").expect_err("corrupt");
        assert!(
            e.to_string()
                .contains("tick 1 is missing from one of the three channels"),
            "{e}"
        );
    }
}
