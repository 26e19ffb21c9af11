//! `sdu run`: the controller daemon on real I/O (Modbus TCP to the PLC), on absolute
//! deadlines, until SIGINT/SIGTERM or `--duration`; the safe outputs are written before it
//! exits, then the loop's latency and overrun figures are printed.

use crate::args::parse_modbus_url;
use crate::sil_run::config_error;
use crate::{Failure, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::Args;
use sdu_runtime::{AllOf, CommandScript, MonotonicClock, Runtime, UdpCommands};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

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
100 Hz. Two exchanges per tick must fit: 2 × io.modbus.timeout_s < the tick (1 kHz needs a
timeout below 0.5 ms: a loopback HIL, not a PLC).

Exit codes: 0 stopped (signal or --duration); 1 a run failure; 2 bad input (URL, unreachable
host, invalid map, rate, script).

Examples:
  sdu run --io modbus://192.168.0.10:502
  sdu run --io modbus://127.0.0.1:5020 --commands drive.txt --duration 20
  sdu run --io modbus://127.0.0.1:5020 --udp 127.0.0.1:7010 --realtime --cpu 1")]
pub struct RunArgs {
    /// The PLC: modbus://HOST:PORT.
    #[arg(long, value_name = "URL")]
    pub io: String,
    /// Controller tick rate [Hz]: a multiple of 100 Hz; 100 Hz is what an S7-1200's Modbus
    /// server sustains (the SIL scenarios pass at 100 Hz, docs/io.md).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 100.0,
        allow_negative_numbers = true
    )]
    pub rate_hz: f64,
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
    /// Stop after this long [s] (default: until SIGINT/SIGTERM).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Record every tick (inputs, command, outputs) to this MCAP file; `sdu replay FILE`.
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// At the end, write the loop's figures (wake-up latency, read and write times as
    /// histograms, overruns) to this JSON file.
    #[arg(long, value_name = "FILE")]
    pub stats: Option<PathBuf>,
}

/// Run `sdu run`.
pub fn run(g: &GlobalOpts, a: &RunArgs) -> Result<(), Failure> {
    let mut cfg = load_config(g)?;
    let addr = parse_modbus_url(&a.io)?;
    cfg.set_control_rate_hz(a.rate_hz, &format!("--rate-hz {}", a.rate_hz))
        .map_err(|e| Failure::input(anyhow!("--rate-hz {}: {e}", a.rate_hz)))?;
    let params = cfg.to_control().map_err(config_error)?;
    let io = *cfg.io();
    let tick_s = params.rates.tick_period_s;
    if 2.0 * io.modbus.timeout_s >= tick_s {
        let fits_hz = (0.5 / io.modbus.timeout_s / 100.0).floor() * 100.0;
        return Err(Failure::input(anyhow!(
            "--rate-hz {}: two exchanges per tick (read, write) may take 2 × io.modbus.timeout_s = {} s, not less than the tick of {} s; {}",
            sdu_params::Num(a.rate_hz),
            sdu_params::Num(2.0 * io.modbus.timeout_s),
            sdu_params::Num(tick_s),
            if fits_hz >= 100.0 {
                format!(
                    "run at --rate-hz {} or lower, or set io.modbus.timeout_s below {} s",
                    sdu_params::Num(fits_hz),
                    sdu_params::Num(tick_s / 2.0)
                )
            } else {
                format!(
                    "set io.modbus.timeout_s below {} s",
                    sdu_params::Num(tick_s / 2.0)
                )
            }
        )));
    }
    if let Some(d) = a.duration
        && !(d.is_finite() && d > 0.0)
    {
        return Err(Failure::input(anyhow!(
            "--duration {d}: must be a positive number of seconds"
        )));
    }
    let mut script = match &a.commands {
        Some(p) => {
            let text = sdu_files::read_text(p, sdu_files::MAX_TEXT_BYTES, "a command script")
                .map_err(|e| Failure::input(anyhow!("--commands {e}")))?;
            Some(CommandScript::parse(&text).map_err(|e| {
                Failure::input(anyhow!("--commands {}: {}", p.display(), e.detail()))
            })?)
        }
        None => None,
    };
    let mut udp = match a.udp {
        Some(u) if !u.ip().is_loopback() => {
            return Err(Failure::input(anyhow!(
                "--udp {u}: the command endpoint is not authenticated; it binds to loopback only (127.0.0.1 or ::1)"
            )));
        }
        Some(u) => {
            Some(UdpCommands::bind(u).map_err(|e| Failure::input(anyhow!("--udp {u}: {e}")))?)
        }
        None => None,
    };
    // The recording's place is checked before the PLC is touched (the file itself is made
    // once the link is up, so a refused connection leaves nothing behind).
    if let Some(p) = &a.record {
        crate::output::check_output_file(p)
            .map_err(|e| Failure::input(anyhow!("--record {}: {e}", p.display())))?;
    }
    let controller = sdu_control::vehicle::VehicleController::new(params)
        .map_err(|e| Failure::input(anyhow!("the controller's parameters: {e}")))?;
    let link =
        sdu_io::ModbusUnitIo::connect(addr, io.modbus, io.map, params.units[0].accel.is_some())
            .map_err(|e| Failure::input(anyhow!("--io {}: {e}", a.io)))?;
    if a.realtime {
        crate::output::stderr(&(sdu_runtime::realtime::setup(a.cpu).text() + "\n"));
    }
    let period = Duration::from_secs_f64(tick_s);
    let mut rt = Runtime::new(controller, link, MonotonicClock, period);
    rt.stop_on_signals().map_err(Failure::run)?;
    crate::output::stderr(&format!(
        "sdu run: {} at {} Hz{}{}\n",
        addr,
        sdu_params::Num(1.0 / tick_s),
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
    let ended = rt.run(&mut sources, a.duration.map(Duration::from_secs_f64), |t| {
        if let Some(r) = recorder.as_mut() {
            let ns = u64::try_from(t.deadline.as_nanos()).unwrap_or(u64::MAX);
            if let Err(e) = r.tick(t.tick, ns, t.dt_s, t.inputs, t.outputs) {
                record_error.get_or_insert(e);
                recorder = None;
            }
        }
    });
    if let Some(r) = recorder {
        r.finish().map_err(Failure::run)?;
    }
    let s = rt.controller.status();
    let link = rt.io.stats();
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
    outln!(
        "ended: {ended:?}; controller: state {:?}, reaction {:?}, faults [{}], {} overruns seen; link: {} exchanges, {} failed ({} bridged), {} reconnects{}",
        s.state,
        s.reaction,
        faults.join(", "),
        s.overruns,
        link.exchanges,
        link.failures,
        link.bridged,
        link.reconnects,
        rt.io
            .last_error()
            .map_or(String::new(), |e| format!(", last error: {e}"))
    );
    if let Some(p) = &a.stats {
        let mut doc = rt.stats.json();
        doc["rate_hz"] = serde_json::json!(1.0 / tick_s);
        doc["link"] = serde_json::json!(link);
        let text = serde_json::to_string_pretty(&doc).map_err(Failure::run)? + "\n";
        crate::output::write_atomic(p, text.as_bytes()).map_err(Failure::run)?;
    }
    if let Some(e) = record_error {
        return Err(Failure::run(anyhow!("--record: {e}")));
    }
    Ok(())
}
