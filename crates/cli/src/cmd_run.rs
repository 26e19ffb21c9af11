//! `sdu run`: the controller daemon on real I/O (Modbus TCP to the PLC), on absolute
//! deadlines, until SIGINT/SIGTERM or `--duration`; the safe outputs are written before it
//! exits, then the loop's latency and overrun figures are printed.

use crate::args::{ModbusUrl, parse_modbus_url};
use crate::sil_run::config_error;
use crate::{Failure, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::Args;
use sdu_runtime::exchange::{ExchangeError, MAX_TICKS_PER_EXCHANGE};
use sdu_runtime::{
    AllOf, CommandScript, MonotonicClock, RunClock, Runtime, SteppedClock, UdpCommands,
};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

/// The longest `--duration` \[s\]: 1e10 s, 317 years (the loop counts its deadlines in
/// nanoseconds, 584 years; anything longer is "until stopped", which is the default).
const MAX_DURATION_S: f64 = 1e10;

/// The link's wall-clock timeout in lock step by default (a guard against a dead peer; the
/// run's time is the simulated clock's, so a slow answer costs wall time only).
const LOCKSTEP_TIMEOUT_S: f64 = 10.0;

/// The link as the loop drives it: on the loop's thread, or on its own (an exchange at a
/// lower rate than the tick, on the wall clock).
#[allow(clippy::large_enum_variant)] // reason: one value per run, never moved in a loop; boxing the link would only add an indirection per tick
enum Link {
    Direct(sdu_io::ModbusUnitIo),
    Task(sdu_runtime::IoTask<sdu_io::ModbusUnitIo>),
}

impl Link {
    /// The Modbus link back, its thread (if any) stopped after a last exchange.
    fn into_modbus(self) -> Option<sdu_io::ModbusUnitIo> {
        match self {
            Link::Direct(m) => Some(m),
            Link::Task(t) => t.finish(),
        }
    }
}

impl sdu_runtime::VehicleIo for Link {
    fn read(&mut self) -> sdu_runtime::Frame {
        match self {
            Link::Direct(m) => m.read(),
            Link::Task(t) => t.read(),
        }
    }
    fn write(&mut self, outputs: &[sdu_hal::UnitOutputs; 4]) {
        match self {
            Link::Direct(m) => m.write(outputs),
            Link::Task(t) => t.write(outputs),
        }
    }
    fn link(&self) -> sdu_runtime::LinkCounters {
        match self {
            Link::Direct(m) => m.link(),
            Link::Task(t) => t.link(),
        }
    }
    fn last_error(&self) -> Option<&str> {
        match self {
            Link::Direct(m) => sdu_runtime::VehicleIo::last_error(m),
            Link::Task(t) => t.last_error(),
        }
    }
    fn flush(&mut self) {
        match self {
            Link::Direct(m) => m.flush(),
            Link::Task(t) => t.flush(),
        }
    }
}

/// How `sdu run` writes its log.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum LogFormat {
    /// One line of text per event.
    Text,
    /// One JSON object per line.
    Json,
}

/// stderr for the log: a line that cannot be written (a closed pipe, a full disk) is
/// dropped — the daemon goes on controlling the vehicle and ends with its safe outputs; a
/// log reader that goes away must not stop it (tracing would otherwise fall back to
/// `eprintln!`, which panics on a closed pipe).
struct LogSink;

impl std::io::Write for LogSink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let _ = std::io::Write::write_all(&mut std::io::stderr(), buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Send the run's log to stderr in `format` (once per process; a second call keeps the first).
fn init_log(format: LogFormat) {
    let b = tracing_subscriber::fmt()
        .with_writer(|| LogSink)
        .with_target(false)
        .with_ansi(false)
        .with_max_level(tracing::Level::INFO);
    let _ = match format {
        LogFormat::Text => b.try_init(),
        LogFormat::Json => b.json().flatten_event(false).try_init(),
    };
}

/// Log one event at its level.
fn log_event(e: &sdu_runtime::RunEvent, t_s: f64, tick: u64) {
    let kind = match e {
        sdu_runtime::RunEvent::State { .. } => "state",
        sdu_runtime::RunEvent::FaultRaised { .. } => "fault_raised",
        sdu_runtime::RunEvent::FaultCleared { .. } => "fault_cleared",
        sdu_runtime::RunEvent::LinkLost { .. } => "link_lost",
        sdu_runtime::RunEvent::LinkBack { .. } => "link_back",
        sdu_runtime::RunEvent::Reconnected { .. } => "reconnected",
    };
    let text = e.text();
    match e.level() {
        "error" => tracing::error!(kind, t_s, tick, "{text}"),
        "warn" => tracing::warn!(kind, t_s, tick, "{text}"),
        _ => tracing::info!(kind, t_s, tick, "{text}"),
    }
}

/// Arguments of `sdu run`.
#[derive(Args, Debug)]
#[command(after_help = "\
The controller (sdu-control) runs in a periodic loop: read the whole I/O image from the PLC,
step, write the whole output image (with the heartbeat the PLC's watchdog watches). A link
fault puts the channels into the controller's io_errors and its fault reactions apply; after
the link is back the vehicle needs a reset and a new command (no automatic restart).

Commands: --commands FILE (a timed script: `0s:vx=0; 1s:start; 2s:vx=0.5; 6s:vx=0`; see
docs/io.md) and/or --udp ADDR (JSON twists {\"vx_m_s\":0.5,\"vy_m_s\":0,\"wz_rad_s\":0}, loopback
only: the endpoint is not authenticated). Without either the vehicle gets no command: it
stands (the command timeout holds it).

Rates: --rate-hz (default 100 Hz) sets the controller's tick (control.rates.tick_period_s);
rates that work keep the drive (100 Hz) and levelling (10 Hz) periods whole: multiples of
100 Hz. --io-rate-hz (default: the tick rate) sets how often it exchanges with the PLC: the
tick rate over a whole number (at most 10). Two requests per exchange must fit its period:
2 × io.modbus.timeout_s < 1 / io-rate (1 kHz needs a timeout below 0.5 ms: a loopback HIL,
not a PLC). A PLC that answers in one of its own 10 ms cycles needs a timeout of about 15 ms
and --io-rate-hz 25: the controller still ticks at 100 Hz on inputs up to 4 ticks old; its
estimators take each sample once, and the stepper bursts of the ticks between go out
merged with the next write.

Lock step (--lockstep): the loop runs on a simulated clock — each tick starts when the
previous one has ended, its deadline the simulated time — against `sdu hil serve --lockstep`,
which advances the twin one tick per heartbeat before it answers the write. The run is then
the same on an idle and on a loaded machine (the end-to-end tests use it). Loopback only:
on a real PLC a simulated clock would step the controller faster than time passes. In lock
step the link's wall-clock timeout is --lockstep-timeout (10 s by default: a guard against a
dead peer; a slow answer only slows the run) instead of io.modbus.timeout_s, and the rule
2 × timeout < tick does not apply.

Dry run (--dry-run): read the PLC and step the controller every tick, write nothing — not even
the heartbeat, so the PLC's watchdog holds every output safe throughout; with --record the
recording holds what the controller would have written. For checking the inputs, the
calibration and the command path on a vehicle that must not move.

Log: each state change, fault raised or cleared (with its reaction), link loss, link back
and reconnect goes to stderr as it happens, with the run's time (t_s, simulated in lock step)
and the tick: text lines, or JSON lines with --log-format json (one object per line:
timestamp, level, fields {message, kind, t_s, tick}).

Exit codes: 0 stopped (signal or --duration) with the controller not in Fault; 1 a run
failure, or the controller ended in Fault (a latched fault: the last line names it); 2 bad
input (URL, unreachable host, invalid map, rate, script).

Examples:
  sdu run --io modbus://192.168.0.10:502
  sdu run --io modbus://127.0.0.1:5020 --commands drive.txt --duration 20
  sdu run --io modbus://127.0.0.1:5020 --udp 127.0.0.1:7010 --realtime --cpu 1")]
pub struct RunArgs {
    /// The PLC: modbus://HOST:PORT.
    #[arg(long, value_name = "URL", value_parser = parse_modbus_url)]
    pub io: ModbusUrl,
    /// Controller tick rate \[Hz\]: a multiple of 100 Hz; 100 Hz is what an S7-1200's Modbus
    /// server sustains (the SIL scenarios pass at 100 Hz, docs/io.md).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 100.0,
        allow_negative_numbers = true
    )]
    pub rate_hz: f64,
    /// Exchange with the PLC at this rate \[Hz\] (default: every tick): the tick rate over a
    /// whole number, for a PLC that cannot answer a read and a write within one tick; the
    /// controller keeps its rates.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub io_rate_hz: Option<f64>,
    /// SCHED_FIFO, mlockall (and --cpu pinning) for the loop; reported if refused, never required.
    #[arg(long)]
    pub realtime: bool,
    /// Pin the loop to this CPU (with --realtime).
    #[arg(
        long,
        value_name = "N",
        requires = "realtime",
        allow_negative_numbers = true
    )]
    pub cpu: Option<usize>,
    /// A timed command script (the grammar of --actuate; docs/io.md).
    #[arg(long, value_name = "FILE")]
    pub commands: Option<PathBuf>,
    /// A loopback UDP address taking JSON twists.
    #[arg(long, value_name = "ADDR")]
    pub udp: Option<SocketAddr>,
    /// Stop after this long \[s\] (default: until SIGINT/SIGTERM).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Record every tick (inputs, command, outputs) to this MCAP file; `sdu replay FILE`.
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// Run on a simulated clock in lock step with `sdu hil serve --lockstep` (loopback only).
    #[arg(long)]
    pub lockstep: bool,
    /// Read and step, write nothing (the PLC's watchdog holds its outputs safe).
    #[arg(long)]
    pub dry_run: bool,
    /// The run's log on stderr: text or json (one JSON object per line).
    #[arg(long, value_enum, default_value_t = LogFormat::Text, value_name = "FORMAT")]
    pub log_format: LogFormat,
    /// In lock step, the link's wall-clock timeout \[s\] (a guard against a dead peer).
    #[arg(
        long,
        value_name = "S",
        requires = "lockstep",
        allow_negative_numbers = true
    )]
    pub lockstep_timeout: Option<f64>,
    /// At the end, write the loop's figures (wake-up latency, read and write times as
    /// histograms, overruns) to this JSON file.
    #[arg(long, value_name = "FILE")]
    pub stats: Option<PathBuf>,
}

/// Run `sdu run`.
pub fn run(g: &GlobalOpts, a: &RunArgs) -> Result<(), Failure> {
    let mut cfg = load_config(g)?;
    let addr = a.io.value;
    cfg.set_control_rate_hz(a.rate_hz, &format!("--rate-hz {}", a.rate_hz))
        .map_err(|e| Failure::input(anyhow!("--rate-hz {}: {e}", a.rate_hz)))?;
    let params = cfg.to_control().map_err(config_error)?;
    let mut io = *cfg.io();
    let tick_s = params.rates.tick_period_s;
    if a.lockstep {
        if !addr.ip().is_loopback() {
            return Err(Failure::input(anyhow!(
                "--lockstep with --io {}: a simulated clock runs only against a HIL in lock step on loopback (127.0.0.1 or ::1); on a real PLC it would step the controller faster than time passes",
                a.io
            )));
        }
        if a.realtime {
            return Err(Failure::input(anyhow!(
                "--lockstep with --realtime: a simulated clock does not sleep; real-time scheduling cannot apply"
            )));
        }
        if let Some(o) = cfg.origin("io.modbus.timeout_s")
            && !matches!(o, sdu_config::Origin::Default)
        {
            return Err(Failure::input(anyhow!(
                "io.modbus.timeout_s (set by {o}) with --lockstep: in lock step the link's wall-clock timeout is --lockstep-timeout (default {} s), not io.modbus.timeout_s",
                sdu_params::Num(LOCKSTEP_TIMEOUT_S)
            )));
        }
        if io.modbus.hold_s > 0.0 {
            return Err(Failure::input(anyhow!(
                "io.modbus.hold_s = {} with --lockstep: bridging is judged on the wall clock, which a lock-step run does not follow (its result would depend on the machine's load); in lock step leave it 0",
                sdu_params::Num(io.modbus.hold_s)
            )));
        }
        let guard = a.lockstep_timeout.unwrap_or(LOCKSTEP_TIMEOUT_S);
        if !(guard.is_finite() && (0.001..=600.0).contains(&guard)) {
            return Err(Failure::input(anyhow!(
                "--lockstep-timeout {guard}: a timeout in seconds, 0.001 to 600"
            )));
        }
        io.modbus.timeout_s = guard;
    }
    // The exchange every `every` ticks (--io-rate-hz): the runtime's rule.
    let rate_hz = 1.0 / tick_s;
    let io_rate_hz = a.io_rate_hz.unwrap_or(rate_hz);
    let timeout_s = (!a.lockstep).then_some(io.modbus.timeout_s);
    let every = match sdu_runtime::exchange::plan(tick_s, a.io_rate_hz, timeout_s) {
        Ok(p) => p.ticks,
        Err(ExchangeError::NotWholeTicks { .. }) => {
            return Err(Failure::input(anyhow!(
                "--io-rate-hz {}: the exchange runs every whole number of controller ticks, at most {MAX_TICKS_PER_EXCHANGE}: the tick rate {} Hz over 1, 2, 3, … (e.g. {} Hz)",
                sdu_params::Num(io_rate_hz),
                sdu_params::Num(rate_hz),
                sdu_params::Num(rate_hz / 2.0)
            )));
        }
        Err(ExchangeError::TimeoutTooLong {
            timeout_s,
            period_s,
            fewest_ticks,
        }) => {
            let fits = match fewest_ticks {
                Some(need) => format!(
                    "exchange at --io-rate-hz {} or lower (the controller keeps its {} Hz; the tick rate over {need} or more), or set io.modbus.timeout_s below {} s",
                    sdu_params::Num(rate_hz / need as f64),
                    sdu_params::Num(rate_hz),
                    sdu_params::Num(period_s / 2.0)
                ),
                None => format!(
                    "set io.modbus.timeout_s below {} s",
                    sdu_params::Num(period_s / 2.0)
                ),
            };
            return Err(Failure::input(anyhow!(
                "--rate-hz {} with --io-rate-hz {}: an exchange (read, write) may take 2 × io.modbus.timeout_s = {} s, not less than its period of {} s; {fits}",
                sdu_params::Num(a.rate_hz),
                sdu_params::Num(io_rate_hz),
                sdu_params::Num(2.0 * timeout_s),
                sdu_params::Num(period_s),
            )));
        }
    };
    if let Some(d) = a.duration
        && !(d.is_finite() && d > 0.0 && d <= MAX_DURATION_S)
    {
        return Err(Failure::input(anyhow!(
            "--duration {d}: a positive number of seconds, at most {} (leave it out to run until SIGINT/SIGTERM)",
            sdu_params::Num(MAX_DURATION_S)
        )));
    }
    let mut script = match &a.commands {
        Some(p) => {
            let text = sdu_files::read_text(p, sdu_files::MAX_TEXT_BYTES, "a command script")
                .map_err(|e| Failure::input(anyhow!("--commands {e}")))?;
            Some(
                CommandScript::parse_within(&text, Some(&params.limits)).map_err(|e| {
                    Failure::input(anyhow!("--commands {}: {}", p.display(), e.detail()))
                })?,
            )
        }
        None => None,
    };
    let mut udp = match a.udp {
        Some(u) => {
            crate::args::loopback_only("--udp", u, "the command endpoint", None)?;
            Some(UdpCommands::bind(u).map_err(|e| Failure::input(anyhow!("--udp {u}: {e}")))?)
        }
        None => None,
    };
    // The outputs' places are checked before the PLC is touched (the recording itself is
    // made once the link is up, so a refused connection leaves nothing behind; the figures
    // at the end, so they are not lost to a bad --stats after the whole run).
    crate::output::check_outputs(
        g,
        &[
            (
                "--record",
                a.record.as_deref(),
                crate::output::OutKind::File,
            ),
            ("--stats", a.stats.as_deref(), crate::output::OutKind::File),
        ],
        &[("--commands", a.commands.as_deref())],
    )?;
    let controller = sdu_control::vehicle::VehicleController::new(params)
        .map_err(|e| Failure::input(anyhow!("the controller's parameters: {e}")))?;
    let link =
        sdu_io::ModbusUnitIo::connect(addr, io.modbus, io.map, params.units[0].accel.is_some())
            .map_err(|e| Failure::input(anyhow!("--io {}: {e}", a.io)))?;
    if a.realtime {
        crate::output::stderr(&(sdu_runtime::realtime::setup(a.cpu).text() + "\n"));
    }
    let period = Duration::from_secs_f64(tick_s);
    let clock = if a.lockstep {
        RunClock::Simulated(SteppedClock::default())
    } else {
        RunClock::Monotonic(MonotonicClock)
    };
    init_log(a.log_format);
    // Exchanging at a lower rate on the wall clock: the link on its own thread, so the loop
    // keeps its deadlines; in lock step it stays on the loop's (deterministic).
    let (link, every_tick) = if every > 1 && !a.lockstep {
        // A dry run's thread only reads (the loop's writes are withheld before it, too).
        let task = sdu_runtime::IoTask::start(link, period * every as u32, !a.dry_run)
            .map_err(Failure::run)?;
        (Link::Task(task), 1)
    } else {
        (Link::Direct(link), every)
    };
    let mut rt = Runtime::new(
        controller,
        sdu_runtime::DryRun::new(link, a.dry_run),
        clock,
        period,
    )
    .with_exchange_every(every_tick);
    rt.stop_on_signals().map_err(Failure::run)?;
    crate::output::stderr(&format!(
        "sdu run: {} at {} Hz{}{}{}{}\n",
        addr,
        sdu_params::Num(1.0 / tick_s),
        if every > 1 {
            format!(", exchanging at {} Hz", sdu_params::Num(io_rate_hz))
        } else {
            String::new()
        },
        match (a.lockstep, a.dry_run) {
            (true, true) => " (lock step, simulated clock; dry run: nothing written)",
            (true, false) => " (lock step, simulated clock)",
            (false, true) => " (dry run: nothing written)",
            (false, false) => "",
        },
        a.commands.as_ref().map_or(String::new(), |p| format!(
            ", commands from {}",
            p.display()
        )),
        udp.as_ref()
            .and_then(|u| u.local_addr().ok())
            .map_or(String::new(), |u| format!(", UDP commands on {u}"))
    ));
    let mut sources = AllOf::default();
    if let Some(s) = script.as_mut() {
        sources.0.push(s);
    }
    if let Some(u) = udp.as_mut() {
        sources.0.push(u);
    }
    let mut recorder = match &a.record {
        Some(p) => Some(
            sdu_record::Recorder::create(
                p,
                &cfg.to_toml(false),
                &format!("sdu run --io {}", a.io),
                sdu_record::RecorderOptions::starting_now(),
            )
            .map_err(|e| Failure::input(anyhow!("--record: {e}")))?,
        ),
        None => None,
    };
    let mut record_error = None;
    let mut watch = sdu_runtime::EventWatch::new();
    let ended = rt.run(&mut sources, a.duration.map(Duration::from_secs_f64), |t| {
        watch.observe(t, |e| log_event(&e, t.deadline.as_secs_f64(), t.tick));
        // A held tick is no step of the controller: a replay steps only on what it stepped on.
        if t.held {
            return;
        }
        if let Some(r) = recorder.as_mut() {
            let ns = u64::try_from(t.deadline.as_nanos()).unwrap_or(u64::MAX);
            if let Err(e) = r.tick(t.status.tick, ns, t.dt_s, t.inputs, t.outputs) {
                record_error.get_or_insert(e);
                recorder = None;
            }
        }
    });
    if let Some(r) = recorder {
        r.finish().map_err(Failure::run)?;
    }
    let s = *rt.controller.status();
    let mut faults: Vec<String> = rt
        .controller
        .faults()
        .active()
        .map(|c| format!("{c:?}"))
        .collect();
    for (k, name) in sdu_io::map::UNIT_NAMES.iter().enumerate() {
        if let Some(u) = rt.controller.unit(k) {
            faults.extend(u.faults().active().map(|c| format!("{name}.{c:?}")));
        }
    }
    out!("{}", rt.stats.text());
    let loop_stats = rt.stats.json();
    if a.dry_run {
        outln!(
            "dry run: {} output frames withheld, nothing written to the PLC",
            rt.io.withheld
        );
    }
    drop(sources);
    if let Some(u) = &udp {
        outln!(
            "UDP commands: {} accepted, {} rejected (not a JSON twist of the documented fields)",
            u.accepted,
            u.rejected
        );
    }
    let exchange_times = match &rt.io.io {
        Link::Task(t) => Some(t.exchange_times()),
        Link::Direct(_) => None,
    };
    if let Some((r, w)) = &exchange_times {
        outln!(
            "exchange on the I/O thread: read of the input image: {}; write of the output image: {}",
            r.summary(),
            w.summary()
        );
    }
    let modbus = rt.into_io().io.into_modbus();
    let link = modbus
        .as_ref()
        .map(sdu_io::ModbusUnitIo::stats)
        .unwrap_or_default();
    outln!(
        "ended: {ended:?}; controller: state {:?}, reaction {:?}, faults [{}], {} overruns seen; link: {} exchanges, {} failed ({} bridged; {} reads, {} writes), {} reconnects{}",
        s.state,
        s.reaction,
        faults.join(", "),
        s.overruns,
        link.exchanges,
        link.failures,
        link.bridged,
        link.read_failures,
        link.write_failures,
        link.reconnects,
        modbus
            .as_ref()
            .and_then(sdu_io::ModbusUnitIo::last_error)
            .map_or(String::new(), |e| format!(", last error: {e}"))
    );
    if let Some(p) = &a.stats {
        let mut doc = loop_stats;
        if let Some((r, w)) = &exchange_times {
            // The loop's read and write only hand over; the exchange's own times.
            doc["exchange_read"] = r.json();
            doc["exchange_write"] = w.json();
        }
        doc["rate_hz"] = serde_json::json!(1.0 / tick_s);
        doc["link"] = serde_json::json!(link);
        let text = serde_json::to_string_pretty(&doc).map_err(Failure::run)? + "\n";
        crate::output::write_atomic(p, text.as_bytes()).map_err(Failure::run)?;
    }
    if let Some(e) = record_error {
        return Err(Failure::run(anyhow!("--record: {e}")));
    }
    if s.state == sdu_control::UnitState::Fault {
        return Err(Failure::run(anyhow!(
            "the controller ended in Fault (faults [{}]); the outputs were left safe",
            faults.join(", ")
        )));
    }
    Ok(())
}
