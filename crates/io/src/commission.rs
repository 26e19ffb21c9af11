//! Commissioning over the link: read both images as they stand (`sdu io read`), and jog one
//! output of one unit while nothing else drives (`sdu io force`).
//!
//! Why not [`crate::ModbusUnitIo`]: that client is the control loop's — one exchange per
//! tick, the input image only, a timeout of a few milliseconds, failures turned into fail-safe
//! inputs. Commissioning wants the opposite: a patient timeout (a PLC on a plant network, a
//! person at a laptop), the output image read back (what the last master wrote: is the
//! heartbeat moving?), and every failure reported as it is. [`RegisterClient`] is that
//! small client; the codec ([`RegisterMap`]'s encode/decode) is the same, so the map, its
//! word and byte order included, cannot differ between the two.
//!
//! A jog ([`force`]) refuses to start while another master writes the output image (its
//! heartbeat moves within [`idle_wait`], more than the PLC's watchdog time): two masters
//! writing one image would fight over every output. While it runs it reads the heartbeat
//! before every frame and stops (safe image) if it is not the one it wrote last. While it forces, it writes the whole output image every
//! frame (~10 ms) with the heartbeat advanced, so that the PLC's watchdog does not zero the
//! outputs; every unit but the forced line holds the immediate-stop outputs
//! ([`UnitOutputs::IMMEDIATE_STOP`]: throttle 0, brake HIGH, e-lock off, valves closed, no
//! pulses); at the end, on a stop request and after a failed write it writes that image
//! again. The Modbus link itself is not authenticated: anyone on the network segment can
//! write the image, so the link belongs on loopback or a closed plant network, and the
//! command that moves hardware asks for the operator's confirmation (the CLI's concern).

use crate::map::{ImageSpan, PlcParams, RegisterMap, UNITS};
use crate::modbus::LinkError;
use sdu_hal::UnitOutputs;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use tokio_modbus::client::sync;

/// The frame period of a jog: the output image is written this often.
pub const FRAME: Duration = Duration::from_millis(10);

/// The longest jog (and the longest pulse burst) [`Jog::check`] accepts.
pub const MAX_JOG_S: f64 = 60.0;

/// A plain Modbus TCP client for holding registers, failures reported as they are.
pub struct RegisterClient {
    ctx: sync::Context,
    requests: u64,
}

impl core::fmt::Debug for RegisterClient {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("RegisterClient")
            .field("requests", &self.requests)
            .finish_non_exhaustive()
    }
}

impl RegisterClient {
    /// Connect to `addr` as unit `unit_id`; every request (and the connect) fails after
    /// `timeout`.
    pub fn connect(addr: SocketAddr, unit_id: u8, timeout: Duration) -> Result<Self, LinkError> {
        let mut ctx = sync::tcp::connect_slave_with_timeout(
            addr,
            tokio_modbus::Slave(unit_id),
            Some(timeout),
        )
        .map_err(|source| LinkError::Connect { addr, source })?;
        ctx.set_timeout(timeout);
        Ok(Self { ctx, requests: 0 })
    }

    /// Modbus requests sent.
    pub fn requests(&self) -> u64 {
        self.requests
    }

    /// Read the registers of `span` (in requests of at most 125).
    pub fn read(&mut self, span: ImageSpan) -> Result<Vec<u16>, LinkError> {
        let mut out = vec![0; span.count as usize];
        crate::modbus::read_span(&mut self.ctx, span, &mut out, &mut self.requests)?;
        Ok(out)
    }

    /// Write `words` from register `start` on (in requests of at most 123).
    pub fn write(&mut self, start: u16, words: &[u16]) -> Result<(), LinkError> {
        crate::modbus::write_span(&mut self.ctx, start, words, &mut self.requests)
    }
}

/// Both images as they stand, decoded by the map (`sdu io read`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapshot {
    /// The input image (PLC → controller).
    pub inputs: crate::image::Inputs,
    /// The output image as the last master wrote it (controller → PLC).
    pub outputs: [UnitOutputs; UNITS],
    /// The heartbeat in the output image.
    pub heartbeat: u16,
}

/// Read both images once.
pub fn snapshot(
    client: &mut RegisterClient,
    map: &RegisterMap,
    accel_fitted: bool,
) -> Result<Snapshot, LinkError> {
    let (ins, outs) = map.images();
    let i = client.read(ins)?;
    let o = client.read(outs)?;
    let inputs = map.decode_inputs(ins.start, &i, accel_fitted);
    let (outputs, heartbeat) = map.decode_outputs(outs.start, &o);
    Ok(Snapshot {
        inputs,
        outputs,
        heartbeat,
    })
}

/// The output lines a jog may hold (a unit's digital outputs; the stepper direction goes
/// with a burst, [`Jog::Pulses`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Line {
    /// Stepper driver enable.
    StepperEnable,
    /// Fill valve.
    FillValve,
    /// Vent valve.
    VentValve,
    /// Motor direction reverse.
    MotorReverse,
    /// VEC200 brake LOW.
    BrakeLow,
    /// VEC200 brake HIGH.
    BrakeHigh,
    /// VEC200 e-lock.
    ELock,
}

impl Line {
    /// The map's point name (`fill_valve`).
    pub const fn name(self) -> &'static str {
        match self {
            Line::StepperEnable => "stepper_enable",
            Line::FillValve => "fill_valve",
            Line::VentValve => "vent_valve",
            Line::MotorReverse => "motor_reverse",
            Line::BrakeLow => "brake_low",
            Line::BrakeHigh => "brake_high",
            Line::ELock => "e_lock",
        }
    }

    fn slot(self, o: &mut UnitOutputs) -> &mut bool {
        match self {
            Line::StepperEnable => &mut o.stepper_enable,
            Line::FillValve => &mut o.fill_valve,
            Line::VentValve => &mut o.vent_valve,
            Line::MotorReverse => &mut o.motor_reverse,
            Line::BrakeLow => &mut o.brake_low,
            Line::BrakeHigh => &mut o.brake_high,
            Line::ELock => &mut o.e_lock,
        }
    }

    /// The line's state in the safe image.
    pub fn safe_state(self) -> bool {
        let mut o = UnitOutputs::IMMEDIATE_STOP;
        *self.slot(&mut o)
    }
}

/// What a jog does to one unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Jog {
    /// Hold `line` at `on` for `duration_s`.
    Line {
        /// Which line.
        line: Line,
        /// Its state while forced.
        on: bool,
        /// For how long.
        duration_s: f64,
    },
    /// One burst of `pulses` at `rate_steps_per_s` (the first frame carries it; the PLC
    /// queues it on the new heartbeat), then the heartbeat kept moving while it runs.
    Pulses {
        /// Pulses.
        pulses: u16,
        /// Pulse rate.
        rate_steps_per_s: u16,
        /// Direction: closing (firmer).
        closing: bool,
    },
}

/// A jog that cannot be done (each names what to change).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum JogError {
    /// A duration that is not a positive number up to [`MAX_JOG_S`].
    #[error("{0} s: allowed (0, 60] s")]
    Duration(f64),
    /// The forced state is the line's safe state: nothing would change.
    #[error("{line} is already {} in the safe image the jog holds; force it {}", on_off(*on), on_off(!*on))]
    NoChange {
        /// The line.
        line: &'static str,
        /// The state asked for.
        on: bool,
    },
    /// No pulses, or a rate of 0.
    #[error("a burst needs pulses >= 1 and a rate >= 1 step/s (got {pulses} at {rate} steps/s)")]
    EmptyBurst {
        /// Pulses asked.
        pulses: u16,
        /// Rate asked.
        rate: u16,
    },
    /// A burst that takes longer than [`MAX_JOG_S`].
    #[error(
        "{pulses} pulses at {rate} steps/s (the PLC starts at most at {start_stop} steps/s) take up to {seconds:.1} s; at most 60 s"
    )]
    BurstTooLong {
        /// Pulses asked.
        pulses: u16,
        /// Rate asked.
        rate: u16,
        /// The PLC's start/stop rate.
        start_stop: f64,
        /// The bound on the burst's duration.
        seconds: f64,
    },
}

fn on_off(on: bool) -> &'static str {
    if on { "on" } else { "off" }
}

impl Jog {
    /// Check the jog and return how long it forces: a line its duration; a burst the
    /// longest it can take (every pulse at no less than the lower of its rate and the
    /// PLC's start/stop rate, `io.plc.pulse_start_stop_rate_steps_per_s`) plus the
    /// watchdog time, so that the PLC never zeroes a burst that still runs.
    pub fn check(&self, plc: &PlcParams) -> Result<Duration, JogError> {
        match *self {
            Jog::Line {
                line,
                on,
                duration_s,
            } => {
                if !(duration_s.is_finite() && duration_s > 0.0 && duration_s <= MAX_JOG_S) {
                    return Err(JogError::Duration(duration_s));
                }
                if on == line.safe_state() {
                    return Err(JogError::NoChange {
                        line: line.name(),
                        on,
                    });
                }
                Ok(Duration::from_secs_f64(duration_s))
            }
            Jog::Pulses {
                pulses,
                rate_steps_per_s: rate,
                ..
            } => {
                if pulses == 0 || rate == 0 {
                    return Err(JogError::EmptyBurst { pulses, rate });
                }
                let slowest = f64::from(rate).min(plc.pulse_start_stop_rate_steps_per_s);
                let seconds = f64::from(pulses) / slowest;
                if seconds > MAX_JOG_S {
                    return Err(JogError::BurstTooLong {
                        pulses,
                        rate,
                        start_stop: plc.pulse_start_stop_rate_steps_per_s,
                        seconds,
                    });
                }
                Ok(Duration::from_secs_f64(
                    seconds + plc.watchdog_timeout_s + plc.cycle_s,
                ))
            }
        }
    }

    /// Unit `u`'s outputs in frame `frame` (0 = the first) of the jog.
    fn outputs(&self, frame: u64) -> UnitOutputs {
        let mut o = UnitOutputs::IMMEDIATE_STOP;
        match *self {
            Jog::Line { line, on, .. } => *line.slot(&mut o) = on,
            Jog::Pulses {
                pulses,
                rate_steps_per_s,
                closing,
            } => {
                o.stepper_closing = closing;
                o.stepper_enable = true;
                o.stepper_rate_steps_per_s = f64::from(rate_steps_per_s);
                // One burst: later frames carry no pulses, or each new heartbeat would
                // queue another.
                o.stepper_pulses = if frame == 0 { pulses } else { 0 };
            }
        }
        o
    }
}

/// Why a jog did not run to its end.
#[derive(Debug, thiserror::Error)]
pub enum ForceError {
    /// Another master writes the output image.
    #[error(
        "a controller is running (heartbeat moving: {first} then {second} over {waited_s:.3} s); stop it before forcing outputs"
    )]
    ControllerRunning {
        /// The heartbeat first read.
        first: u16,
        /// The heartbeat read after the wait.
        second: u16,
        /// The wait.
        waited_s: f64,
    },
    /// Another master wrote the output image while the jog ran.
    #[error("another master wrote the output image while forcing (heartbeat {found}, ours {ours}) after {frames} frame(s): stopped; the safe image {}", if *safe { "was written (the other master writes its own now)" } else { "could not be written" })]
    Contended {
        /// The heartbeat last written by the jog.
        ours: u16,
        /// The heartbeat found.
        found: u16,
        /// Frames written.
        frames: u64,
        /// The safe image was written after it.
        safe: bool,
    },
    /// The link failed before anything was written.
    #[error("{0}")]
    Before(LinkError),
    /// The link failed while forcing; whether the safe image went out after it is `safe`.
    #[error("{error} (after {frames} frame(s); the safe image {})", if *safe { "was written after it" } else { "could not be written: the PLC's watchdog zeroes the outputs" })]
    During {
        /// The failure.
        error: LinkError,
        /// Frames written before it.
        frames: u64,
        /// The safe image was written after it.
        safe: bool,
    },
}

/// What a jog did.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct ForceReport {
    /// Frames written while forcing (the safe frames after it not counted).
    pub frames: u64,
    /// The heartbeat of the first frame.
    pub first_heartbeat: u16,
    /// The heartbeat of the last safe frame.
    pub last_heartbeat: u16,
    /// A stop request ended it early.
    pub stopped: bool,
}

/// How many safe frames end a jog (two heartbeats, so the PLC applies the safe image even if
/// it missed one frame).
pub const SAFE_FRAMES: u64 = 2;

/// How long [`idle_heartbeat`] watches the heartbeat: twice the PLC's watchdog time, and at
/// least half a second — a controller whose link is down for its reconnect period
/// (`io.modbus.reconnect_period_s`, 0 by default, up to 60 s) writes nothing for that long, and
/// would come back to fight the jog.
pub fn idle_wait(plc: &PlcParams) -> Duration {
    Duration::from_secs_f64((2.0 * plc.watchdog_timeout_s).max(0.5))
}

/// The heartbeat register as it stands.
fn heartbeat_now(client: &mut RegisterClient, map: &RegisterMap) -> Result<u16, LinkError> {
    let at = u32::from(map.outputs_start) + u32::from(map.vehicle_outputs.heartbeat);
    let at = at.min(65535) as u16;
    let r = client.read(ImageSpan {
        start: at,
        count: 1,
    })?;
    Ok(map.decode_outputs(at, &r).1)
}

/// Is another master writing the output image? Read its heartbeat every [`FRAME`] for
/// `wait` ([`idle_wait`]); any change is a controller running. Returns the heartbeat read.
pub fn idle_heartbeat(
    client: &mut RegisterClient,
    map: &RegisterMap,
    wait: Duration,
) -> Result<u16, ForceError> {
    let first = heartbeat_now(client, map).map_err(ForceError::Before)?;
    let t0 = Instant::now();
    loop {
        std::thread::sleep(FRAME.min(wait));
        let now = heartbeat_now(client, map).map_err(ForceError::Before)?;
        if now != first {
            return Err(ForceError::ControllerRunning {
                first,
                second: now,
                waited_s: t0.elapsed().as_secs_f64(),
            });
        }
        if t0.elapsed() >= wait {
            return Ok(now);
        }
    }
}

/// The frame period of a jog for the PLC `plc`: [`FRAME`], or half the watchdog time if
/// that is shorter.
pub fn frame_period(plc: &PlcParams) -> Duration {
    FRAME.min(Duration::from_secs_f64(plc.watchdog_timeout_s / 2.0))
}

/// The output image, written with the heartbeat advanced each time.
struct Frames<'a> {
    map: &'a RegisterMap,
    span: ImageSpan,
    regs: Vec<u16>,
    heartbeat: u16,
}

impl Frames<'_> {
    fn write(
        &mut self,
        c: &mut RegisterClient,
        outs: &[UnitOutputs; UNITS],
    ) -> Result<u16, LinkError> {
        self.heartbeat = self.heartbeat.wrapping_add(1);
        // Values the PLC cannot hold would go out as 0 (a jog's are all representable).
        let _ = self
            .map
            .encode_outputs(self.span.start, &mut self.regs, outs, self.heartbeat);
        c.write(self.span.start, &self.regs)?;
        Ok(self.heartbeat)
    }
}

/// Run `jog` on unit `unit` for `hold` (from [`Jog::check`]), starting after heartbeat
/// `heartbeat` (from [`idle_heartbeat`]), one frame every `frame` ([`frame_period`]), until
/// `hold` is over or `stop` is raised; then the safe image ([`SAFE_FRAMES`] frames).
#[allow(clippy::too_many_arguments)]
pub fn force(
    client: &mut RegisterClient,
    map: &RegisterMap,
    unit: usize,
    jog: &Jog,
    hold: Duration,
    frame: Duration,
    heartbeat: u16,
    stop: &AtomicBool,
) -> Result<ForceReport, ForceError> {
    let (_, span) = map.images();
    let mut w = Frames {
        map,
        span,
        regs: vec![0u16; span.count as usize],
        heartbeat,
    };
    let safe = [UnitOutputs::IMMEDIATE_STOP; UNITS];
    let start = Instant::now();
    let mut frames = 0u64;
    let mut first = None;
    let mut stopped = false;
    loop {
        // Another master that wrote since our last frame: stop (safe image) and say so.
        match heartbeat_now(client, map) {
            Ok(h) if h == w.heartbeat => {}
            found => {
                let ours = w.heartbeat;
                let ok = (0..SAFE_FRAMES).all(|_| w.write(client, &safe).is_ok());
                return Err(match found {
                    Ok(h) => ForceError::Contended {
                        ours,
                        found: h,
                        frames,
                        safe: ok,
                    },
                    Err(error) => ForceError::During {
                        error,
                        frames,
                        safe: ok,
                    },
                });
            }
        }
        let mut outs = safe;
        outs[unit.min(UNITS - 1)] = jog.outputs(frames);
        match w.write(client, &outs) {
            Ok(h) => {
                first.get_or_insert(h);
            }
            Err(error) => {
                let ok = (0..SAFE_FRAMES).all(|_| w.write(client, &safe).is_ok());
                return Err(ForceError::During {
                    error,
                    frames,
                    safe: ok,
                });
            }
        }
        frames += 1;
        if stop.load(Ordering::Relaxed) {
            stopped = true;
            break;
        }
        let next = start + frame * u32::try_from(frames).unwrap_or(u32::MAX);
        if next >= start + hold {
            // The last frame stands until the hold is over (less than one frame).
            std::thread::sleep((start + hold).saturating_duration_since(Instant::now()));
            break;
        }
        std::thread::sleep(next.saturating_duration_since(Instant::now()));
    }
    let mut last = w.heartbeat;
    for _ in 0..SAFE_FRAMES {
        last = w.write(client, &safe).map_err(|error| ForceError::During {
            error,
            frames,
            safe: false,
        })?;
    }
    Ok(ForceReport {
        frames,
        first_heartbeat: first.unwrap_or(last),
        last_heartbeat: last,
        stopped,
    })
}
