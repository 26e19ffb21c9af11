//! The four units' I/O over Modbus TCP: one exchange per tick, reading the whole input
//! image and writing the whole output image in as few requests as the protocol allows.
//!
//! Why synchronous: the runtime's loop owns the clock (absolute deadlines) and does read →
//! step → write on one thread; the exchange must finish, or fail, inside the tick. The
//! `tokio-modbus` synchronous client runs each request on its own current-thread runtime
//! with the configured timeout, so a stalled PLC costs one timeout, not the loop.
//!
//! Fail safe on the wire: the read and the write of a tick fail and recover independently.
//! A failed read marks every input channel as failed (pot `NaN`, alarms active, the e-stop
//! chain open) so the controller's own reactions apply, and the same tick's write still goes
//! out — on the open connection, or on one reopened at once — carrying the safe image the
//! controller computed from those inputs. An exception response is an answer from a
//! healthy connection and keeps it; a transport failure (timeout, reset, a response for
//! another unit id or one that does not parse) leaves the stream in an unknown state and
//! closes it, to be reopened at the next exchange. Only a failed *connection attempt*
//! (nothing listening, host unreachable) waits `io.modbus.reconnect_period_s` (0 by default)
//! before the next. Whether the vehicle drives again is the controller's decision (it needs
//! a reset and a new command; ISO 3691-4 allows no automatic restart).
//!
//! The PLC's evidence ([`sdu_hal::PlcLink`]): the PLC echoes the last heartbeat it received
//! and reports its own watchdog. A read judges both: the echo may lag the heartbeat written
//! by at most `io.modbus.echo_lag_max_ticks` ticks, and the watchdog bit counts once that
//! many images have been written (before the first heartbeat the PLC holds the outputs safe
//! by design).
//!
//! Bridging (`io.modbus.hold_s`, 0 by default): a link on a loaded host, or a PLC whose
//! communication runs in a busy cycle, loses a frame now and then. For `hold_s` after the
//! last good read a failed one is not reported: the frame is marked *held*
//! ([`ModbusUnitIo::held`]) and the runtime holds the last outputs (no step of the
//! controller on inputs that did not change, so no loop winds up on a frozen hall count);
//! a failed write within `hold_s` of the last good one is not reported either (the next
//! tick's write carries the whole image). Past `hold_s` every failure is reported as above.

use crate::image::{Inputs, PanelInputs, PlcState};
use crate::map::{
    ImageSpan, MAX_READ_REGISTERS, MAX_WRITE_REGISTERS, MapError, ModbusParams, RegisterMap, UNITS,
};
use sdu_hal::{Channel, ChannelSet, PlcLink, UnitInputs, UnitIo, UnitOutputs};
use std::net::SocketAddr;
use std::time::{Duration, Instant};
use tokio_modbus::client::sync::{self, Reader, Writer};

/// Why an exchange (or the connection) failed.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// The map cannot work.
    #[error("register map: {0}")]
    Map(#[from] MapError),
    /// The image does not fit the register space one client can address.
    #[error("the {what} image spans {count} registers; at most 65536")]
    TooLarge {
        /// Which image.
        what: &'static str,
        /// Its size.
        count: u32,
    },
    /// Could not connect.
    #[error("cannot connect to {addr}: {source}")]
    Connect {
        /// The server.
        addr: SocketAddr,
        /// Why.
        source: std::io::Error,
    },
    /// No connection now (a connection attempt failed; the next after the reconnect period).
    #[error("not connected (the last connection attempt failed; retrying)")]
    NotConnected,
    /// The server answered with a Modbus exception.
    #[error("{request} at register {address}: exception {code:?}")]
    Exception {
        /// Which request.
        request: &'static str,
        /// Its first register.
        address: u16,
        /// The exception.
        code: tokio_modbus::ExceptionCode,
    },
    /// Transport or protocol failure (timeout, reset, a response for another request or unit).
    #[error("{request} at register {address}: {source}")]
    Transport {
        /// Which request.
        request: &'static str,
        /// Its first register.
        address: u16,
        /// Why.
        source: tokio_modbus::Error,
    },
    /// A response of the wrong length.
    #[error("read at register {address}: {got} registers for {asked}")]
    ShortRead {
        /// First register.
        address: u16,
        /// Asked for.
        asked: u16,
        /// Received.
        got: usize,
    },
}

/// Counters of the link's health.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct LinkStats {
    /// Exchanges attempted (a read and a write each count once).
    pub exchanges: u64,
    /// Of them, failed.
    pub failures: u64,
    /// Connections opened after the first.
    pub reconnects: u64,
    /// Connections closed after a transport failure.
    pub disconnects: u64,
    /// Modbus requests sent.
    pub requests: u64,
    /// Of the failed exchanges, bridged by `io.modbus.hold_s` (not reported to the controller).
    pub bridged: u64,
    /// Of the failed exchanges, reads.
    pub read_failures: u64,
    /// Of the failed exchanges, writes.
    pub write_failures: u64,
}

/// The four units' I/O over Modbus TCP (see the module docs).
pub struct ModbusUnitIo {
    addr: SocketAddr,
    link: ModbusParams,
    map: RegisterMap,
    accel_fitted: bool,
    ctx: Option<sync::Context>,
    next_connect: Instant,
    input_span: ImageSpan,
    output_span: ImageSpan,
    input_regs: Vec<u16>,
    output_regs: Vec<u16>,
    inputs: Inputs,
    pending: [UnitOutputs; UNITS],
    unencodable: [ChannelSet; UNITS],
    write_failed: [ChannelSet; UNITS],
    heartbeat: u16,
    /// Output images written (attempted) since the connection was made.
    images_written: u64,
    /// The last read was bridged: the image is the last good one.
    held: bool,
    plc_link: PlcLink,
    stats: LinkStats,
    last_error: Option<String>,
    /// When the input image was last read, and the output image last written, in full.
    last_read: Option<Instant>,
    last_write: Option<Instant>,
}

impl core::fmt::Debug for ModbusUnitIo {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("ModbusUnitIo")
            .field("addr", &self.addr)
            .field("connected", &self.ctx.is_some())
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

/// Every input channel a unit's image carries.
fn input_channels(accel_fitted: bool) -> ChannelSet {
    let mut s = ChannelSet::EMPTY;
    for c in Channel::ALL.into_iter().filter(|c| !c.is_output()) {
        if c != Channel::Accel || accel_fitted {
            s.insert(c);
        }
    }
    s
}

/// Every output channel.
fn output_channels() -> ChannelSet {
    let mut s = ChannelSet::EMPTY;
    for c in Channel::ALL.into_iter().filter(|c| c.is_output()) {
        s.insert(c);
    }
    s
}

/// What a unit reads when the image could not be read: every channel failed, its
/// fail-safe value (the channel table's, `UnitInputs::lost`; the hall counter its last
/// count `last`, since a counter that jumps would read as wheel motion).
fn lost_inputs(accel_fitted: bool, last: &UnitInputs) -> UnitInputs {
    let mut u = UnitInputs::lost(last);
    if !accel_fitted {
        // A channel that is not there has no value and no fault.
        u.accel_v = None;
    }
    u.io_errors = input_channels(accel_fitted);
    u
}

/// Read `span` into `out` (its length `span.count`) in requests of at most 125 registers,
/// counting them in `requests` (the link's and the commissioning client's one reader).
pub(crate) fn read_span(
    ctx: &mut sync::Context,
    span: ImageSpan,
    out: &mut [u16],
    requests: &mut u64,
) -> Result<(), LinkError> {
    for (start, count) in span.chunks(MAX_READ_REGISTERS) {
        *requests += 1;
        let regs = match ctx.read_holding_registers(start, count) {
            Ok(Ok(r)) => r,
            Ok(Err(code)) => {
                return Err(LinkError::Exception {
                    request: "read holding registers",
                    address: start,
                    code,
                });
            }
            Err(source) => {
                return Err(LinkError::Transport {
                    request: "read holding registers",
                    address: start,
                    source,
                });
            }
        };
        if regs.len() != usize::from(count) {
            return Err(LinkError::ShortRead {
                address: start,
                asked: count,
                got: regs.len(),
            });
        }
        let at = usize::from(start - span.start);
        out[at..at + regs.len()].copy_from_slice(&regs);
    }
    Ok(())
}

/// Write `words` from register `start` on in requests of at most 123 registers, counting
/// them in `requests`.
pub(crate) fn write_span(
    ctx: &mut sync::Context,
    start: u16,
    words: &[u16],
    requests: &mut u64,
) -> Result<(), LinkError> {
    let span = ImageSpan {
        start,
        count: words.len() as u32,
    };
    for (at, count) in span.chunks(MAX_WRITE_REGISTERS) {
        *requests += 1;
        let i = usize::from(at - start);
        match ctx.write_multiple_registers(at, &words[i..i + usize::from(count)]) {
            Ok(Ok(())) => {}
            Ok(Err(code)) => {
                return Err(LinkError::Exception {
                    request: "write multiple registers",
                    address: at,
                    code,
                });
            }
            Err(source) => {
                return Err(LinkError::Transport {
                    request: "write multiple registers",
                    address: at,
                    source,
                });
            }
        }
    }
    Ok(())
}

impl ModbusUnitIo {
    /// Connect to the PLC at `addr` (a failure here is the caller's bad input: wrong
    /// address, nothing listening). `accel_fitted` follows `control.accel.fitted`.
    pub fn connect(
        addr: SocketAddr,
        link: ModbusParams,
        map: RegisterMap,
        accel_fitted: bool,
    ) -> Result<Self, LinkError> {
        map.validate()?;
        let (input_span, output_span) = map.images();
        for (what, s) in [("input", input_span), ("output", output_span)] {
            if s.count > 65536 {
                return Err(LinkError::TooLarge {
                    what,
                    count: s.count,
                });
            }
        }
        let mut io = Self {
            addr,
            link,
            map,
            accel_fitted,
            ctx: None,
            next_connect: Instant::now(),
            input_span,
            output_span,
            input_regs: vec![0; input_span.count as usize],
            output_regs: vec![0; output_span.count as usize],
            inputs: Inputs {
                units: [lost_inputs(accel_fitted, &UnitInputs::REST); UNITS],
                panel: PanelInputs {
                    estop_open: true,
                    ..PanelInputs::default()
                },
                plc: PlcState::default(),
            },
            pending: [UnitOutputs::OFF; UNITS],
            unencodable: [ChannelSet::EMPTY; UNITS],
            write_failed: [ChannelSet::EMPTY; UNITS],
            heartbeat: 0,
            images_written: 0,
            held: false,
            plc_link: PlcLink::HEALTHY,
            stats: LinkStats::default(),
            last_error: None,
            last_read: None,
            last_write: None,
        };
        io.ctx = Some(io.open()?);
        Ok(io)
    }

    fn timeout(&self) -> Duration {
        Duration::from_secs_f64(self.link.timeout_s)
    }

    fn open(&self) -> Result<sync::Context, LinkError> {
        let mut ctx = sync::tcp::connect_slave_with_timeout(
            self.addr,
            tokio_modbus::Slave(self.link.unit_id),
            Some(self.timeout()),
        )
        .map_err(|source| LinkError::Connect {
            addr: self.addr,
            source,
        })?;
        ctx.set_timeout(self.timeout());
        Ok(ctx)
    }

    /// The connection, reopened now if it was closed (a failed attempt waits the reconnect
    /// period before the next).
    fn context(&mut self) -> Result<&mut sync::Context, LinkError> {
        if self.ctx.is_none() {
            let now = Instant::now();
            if now < self.next_connect {
                return Err(LinkError::NotConnected);
            }
            match self.open() {
                Ok(ctx) => {
                    self.ctx = Some(ctx);
                    self.stats.reconnects += 1;
                }
                Err(e) => {
                    self.next_connect = now + Duration::from_secs_f64(self.link.reconnect_period_s);
                    return Err(e);
                }
            }
        }
        self.ctx.as_mut().ok_or(LinkError::NotConnected)
    }

    /// Whether a failure now, `last` being the last success of its kind, is bridged
    /// (`io.modbus.hold_s`).
    fn bridges(&self, last: Option<Instant>, now: Instant) -> bool {
        self.link.hold_s > 0.0
            && last.is_some_and(|t| {
                now.saturating_duration_since(t) <= Duration::from_secs_f64(self.link.hold_s)
            })
    }

    /// Count a failed exchange; a transport failure closes the connection (reopened at the
    /// next exchange), an exception response keeps it (the server answered).
    fn fail(&mut self, e: &LinkError, bridged: bool, write: bool) {
        self.stats.failures += 1;
        if write {
            self.stats.write_failures += 1;
        } else {
            self.stats.read_failures += 1;
        }
        if bridged {
            self.stats.bridged += 1;
        }
        self.last_error = Some(e.to_string());
        let keeps = matches!(e, LinkError::Exception { .. } | LinkError::NotConnected);
        if !keeps && self.ctx.take().is_some() {
            self.stats.disconnects += 1;
        }
    }

    fn read_image(&mut self) -> Result<(), LinkError> {
        self.context()?;
        let Self {
            ctx,
            input_regs,
            input_span,
            stats,
            ..
        } = self;
        let ctx = ctx.as_mut().ok_or(LinkError::NotConnected)?;
        read_span(ctx, *input_span, input_regs, &mut stats.requests)
    }

    fn write_image(&mut self) -> Result<(), LinkError> {
        self.context()?;
        let Self {
            ctx,
            output_regs,
            output_span,
            stats,
            ..
        } = self;
        let ctx = ctx.as_mut().ok_or(LinkError::NotConnected)?;
        write_span(ctx, output_span.start, output_regs, &mut stats.requests)
    }

    /// Read the whole input image (once per tick, before the controller steps). On failure
    /// every unit reads its fail-safe inputs with every channel in `io_errors` — unless
    /// the failure is bridged (`io.modbus.hold_s`): then the last good image stands and the
    /// frame is held ([`ModbusUnitIo::held`]).
    pub fn read_all(&mut self) -> &Inputs {
        self.stats.exchanges += 1;
        self.held = false;
        match self.read_image() {
            Ok(()) => {
                self.last_read = Some(Instant::now());
                self.inputs = self.map.decode_inputs(
                    self.input_span.start,
                    &self.input_regs,
                    self.accel_fitted,
                );
                self.plc_link = self.judge_plc();
            }
            Err(e) if self.bridges(self.last_read, Instant::now()) => {
                self.fail(&e, true, false);
                self.held = true;
            }
            Err(e) => {
                self.fail(&e, false, false);
                for u in &mut self.inputs.units {
                    *u = lost_inputs(self.accel_fitted, u);
                }
                self.inputs.panel = PanelInputs {
                    estop_open: true,
                    ..PanelInputs::default()
                };
                // What the PLC says is unknown; the lost channels stop the vehicle.
                self.plc_link = PlcLink::HEALTHY;
            }
        }
        for (u, f) in self.inputs.units.iter_mut().enumerate() {
            f.io_errors = f.io_errors.union(self.write_failed[u]);
        }
        &self.inputs
    }

    /// The PLC's evidence in the image just read (module docs).
    fn judge_plc(&self) -> PlcLink {
        let bound = u64::from(self.link.echo_lag_max_ticks);
        let plc = self.inputs.plc;
        // Ticks since the PLC last saw a heartbeat of ours: at most the images written
        // (before the first it cannot have seen one, and that is no lag).
        let lag =
            u64::from(self.heartbeat.wrapping_sub(plc.heartbeat_echo)).min(self.images_written);
        PlcLink {
            watchdog_tripped: plc.watchdog_tripped && self.images_written > bound,
            heartbeat_lost: lag > bound,
        }
    }

    /// Write the whole output image (once per tick, after the controller stepped), with the
    /// heartbeat advanced, on the open connection or one reopened now. Returns the channels
    /// that failed, per unit.
    pub fn write_all(&mut self) -> Result<(), [ChannelSet; UNITS]> {
        self.stats.exchanges += 1;
        self.heartbeat = self.heartbeat.wrapping_add(1);
        self.images_written += 1;
        self.unencodable = self.map.encode_outputs(
            self.output_span.start,
            &mut self.output_regs,
            &self.pending,
            self.heartbeat,
        );
        let result = self.write_image();
        self.write_failed = match result {
            Ok(()) => {
                self.last_write = Some(Instant::now());
                self.unencodable
            }
            // The next tick's write carries the whole image again.
            Err(e) if self.bridges(self.last_write, Instant::now()) => {
                self.fail(&e, true, true);
                self.unencodable
            }
            Err(e) => {
                self.fail(&e, false, true);
                [output_channels(); UNITS]
            }
        };
        if self.write_failed.iter().all(|s| s.is_empty()) {
            Ok(())
        } else {
            Err(self.write_failed)
        }
    }

    /// The last read was bridged (`io.modbus.hold_s`): the inputs are the last good image,
    /// not this tick's; the loop holds its outputs instead of stepping on them.
    pub fn held(&self) -> bool {
        self.held
    }

    /// The PLC's evidence as the last good read judged it.
    pub fn plc_link(&self) -> PlcLink {
        self.plc_link
    }

    /// Stage unit `u`'s outputs for the next [`ModbusUnitIo::write_all`].
    pub fn stage(&mut self, u: usize, outputs: &UnitOutputs) {
        if let Some(p) = self.pending.get_mut(u) {
            *p = *outputs;
        }
    }

    /// Unit `u`'s port (FL, FR, RL, RR = 0..4): the [`UnitIo`] of one unit on this link.
    pub fn unit(&mut self, u: usize) -> UnitPort<'_> {
        UnitPort {
            io: self,
            unit: u.min(UNITS - 1),
        }
    }

    /// The last decoded input image.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// The link's counters.
    pub fn stats(&self) -> LinkStats {
        self.stats
    }

    /// The last failure, as text.
    pub fn last_error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }

    /// Connected now.
    pub fn is_connected(&self) -> bool {
        self.ctx.is_some()
    }

    /// The heartbeat last written.
    pub fn heartbeat(&self) -> u16 {
        self.heartbeat
    }
}

/// One unit's [`UnitIo`] on a [`ModbusUnitIo`]: reads the last image the link read, stages
/// outputs for the link's next write (the loop calls `read_all` before and `write_all`
/// after the controller's step).
#[derive(Debug)]
pub struct UnitPort<'a> {
    io: &'a mut ModbusUnitIo,
    unit: usize,
}

impl UnitIo for UnitPort<'_> {
    fn read_inputs(&mut self) -> UnitInputs {
        self.io.inputs.units[self.unit]
    }

    fn write_outputs(&mut self, outputs: &UnitOutputs) -> Result<(), ChannelSet> {
        self.io.stage(self.unit, outputs);
        // What the PLC cannot represent is known now; a failed transfer only after the write.
        let mut probe = [0u16; 0];
        let mut one = [UnitOutputs::OFF; UNITS];
        one[self.unit] = *outputs;
        let bad = self.io.map.encode_outputs(0, &mut probe, &one, 0)[self.unit];
        if bad.is_empty() { Ok(()) } else { Err(bad) }
    }
}

/// The link as a control loop drives it (`sdu-runtime`): the whole image read, the whole
/// image written, once per exchange.
impl sdu_hal::VehicleIo for ModbusUnitIo {
    fn read(&mut self) -> sdu_hal::Frame {
        let i = *self.read_all();
        sdu_hal::Frame {
            units: i.units,
            panel: i.panel,
            plc: self.plc_link(),
            held: self.held(),
            fresh: true,
        }
    }

    fn write(&mut self, outputs: &[UnitOutputs; 4]) {
        for (u, o) in outputs.iter().enumerate() {
            self.stage(u, o);
        }
        // A failed write is reported in the next read's `io_errors`.
        let _ = self.write_all();
    }

    fn link(&self) -> sdu_hal::LinkCounters {
        let s = self.stats();
        sdu_hal::LinkCounters {
            connected: self.is_connected(),
            failures: s.failures,
            bridged: s.bridged,
            reconnects: s.reconnects,
        }
    }

    fn last_error(&self) -> Option<&str> {
        ModbusUnitIo::last_error(self)
    }
}
