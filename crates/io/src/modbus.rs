//! The four units' I/O over Modbus TCP: one exchange per tick, reading the whole input
//! image and writing the whole output image in as few requests as the protocol allows.
//!
//! Why synchronous: the runtime's loop owns the clock (absolute deadlines) and does read →
//! step → write on one thread; the exchange must finish, or fail, inside the tick. The
//! `tokio-modbus` synchronous client runs each request on its own current-thread runtime
//! with the configured timeout, so a stalled PLC costs one timeout, not the loop.
//!
//! Fail safe: a request that fails (timeout, closed connection, exception response, a
//! response for another unit id) drops the connection and marks every channel the image
//! carries as failed — inputs read their fail-safe values (pot `NaN`, alarms active, the
//! e-stop chain open), outputs are reported in the next read's `io_errors` — so the
//! controller's own fault reactions apply. The link reconnects no sooner than
//! `io.modbus.reconnect_period_s` later and keeps writing what the controller writes
//! (after a fault: its safe outputs). Whether the vehicle drives again is the controller's
//! decision (it needs a reset and a new command; ISO 3691-4 allows no automatic restart).
//!
//! Bridging (`io.modbus.hold_s`, 0 by default): a link on a loaded host, or a PLC whose
//! communication runs in a busy cycle, loses a frame now and then. For `hold_s` after the
//! last good read (write) a failed one is not reported: the controller reads the last
//! good image again, the next tick's write carries the whole output image, and the link
//! reconnects at the next exchange. The price is inputs up to `hold_s` old, the e-stop
//! chain's included (the hard-wired e-stop does not wait for them); past it the failure is
//! reported as above.

use crate::image::{Inputs, PanelInputs, PlcState};
use crate::map::{
    ImageSpan, MAX_READ_REGISTERS, MAX_WRITE_REGISTERS, MapError, ModbusParams, RegisterMap, UNITS,
};
use sdu_hal::{Channel, ChannelSet, UnitInputs, UnitIo, UnitOutputs};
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
    /// No connection now (waiting for the reconnect period).
    #[error("not connected (reconnecting)")]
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
    /// Modbus requests sent.
    pub requests: u64,
    /// Of the failed exchanges, bridged by `io.modbus.hold_s` (not reported to the controller).
    pub bridged: u64,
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

/// What a unit reads when the image could not be read: every channel failed, fail-safe values.
fn lost_inputs(accel_fitted: bool, last_hall: i32) -> UnitInputs {
    UnitInputs {
        pot_v: f64::NAN,
        accel_v: accel_fitted.then_some(f64::NAN),
        stepper_monitor: false,
        stepper_alarm: true,
        // The last count: a counter that jumps would read as wheel motion.
        hall_count: last_hall,
        motor_fault_led: true,
        io_errors: input_channels(accel_fitted),
    }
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
                units: [lost_inputs(accel_fitted, 0); UNITS],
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

    /// The connection, reopened if the reconnect period is over.
    fn context(&mut self) -> Result<&mut sync::Context, LinkError> {
        if self.ctx.is_none() {
            let now = Instant::now();
            if now < self.next_connect {
                return Err(LinkError::NotConnected);
            }
            self.next_connect = now + Duration::from_secs_f64(self.link.reconnect_period_s);
            self.ctx = Some(self.open()?);
            self.stats.reconnects += 1;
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

    /// Count a failed exchange and drop the connection; a bridged one reconnects at the
    /// next exchange, any other no sooner than the reconnect period.
    fn fail(&mut self, e: LinkError, bridged: bool) {
        self.stats.failures += 1;
        if bridged {
            self.stats.bridged += 1;
        }
        self.last_error = Some(e.to_string());
        if self.ctx.take().is_some() {
            let now = Instant::now();
            self.next_connect = if bridged {
                now
            } else {
                now + Duration::from_secs_f64(self.link.reconnect_period_s)
            };
        }
    }

    fn read_image(&mut self) -> Result<(), LinkError> {
        let span = self.input_span;
        let mut requests = 0;
        self.context()?;
        let Self {
            ctx, input_regs, ..
        } = self;
        let ctx = ctx.as_mut().ok_or(LinkError::NotConnected)?;
        for (start, count) in span.chunks(MAX_READ_REGISTERS) {
            requests += 1;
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
            input_regs[at..at + regs.len()].copy_from_slice(&regs);
        }
        self.stats.requests += requests;
        Ok(())
    }

    fn write_image(&mut self) -> Result<(), LinkError> {
        let span = self.output_span;
        let ctx = self.ctx.as_mut().ok_or(LinkError::NotConnected)?;
        let mut requests = 0;
        for (start, count) in span.chunks(MAX_WRITE_REGISTERS) {
            requests += 1;
            let at = usize::from(start - span.start);
            let words = &self.output_regs[at..at + usize::from(count)];
            match ctx.write_multiple_registers(start, words) {
                Ok(Ok(())) => {}
                Ok(Err(code)) => {
                    return Err(LinkError::Exception {
                        request: "write multiple registers",
                        address: start,
                        code,
                    });
                }
                Err(source) => {
                    return Err(LinkError::Transport {
                        request: "write multiple registers",
                        address: start,
                        source,
                    });
                }
            }
        }
        self.stats.requests += requests;
        Ok(())
    }

    /// Read the whole input image (once per tick, before the controller steps). On failure
    /// every unit reads its fail-safe inputs with every channel in `io_errors` — unless
    /// the failure is bridged (`io.modbus.hold_s`): then the last good image stands.
    pub fn read_all(&mut self) -> &Inputs {
        self.stats.exchanges += 1;
        match self.read_image() {
            Ok(()) => {
                self.last_read = Some(Instant::now());
                self.inputs = self.map.decode_inputs(
                    self.input_span.start,
                    &self.input_regs,
                    self.accel_fitted,
                );
            }
            Err(e) if self.bridges(self.last_read, Instant::now()) => self.fail(e, true),
            Err(e) => {
                self.fail(e, false);
                for u in &mut self.inputs.units {
                    *u = lost_inputs(self.accel_fitted, u.hall_count);
                }
                self.inputs.panel = PanelInputs {
                    estop_open: true,
                    ..PanelInputs::default()
                };
            }
        }
        for (u, f) in self.inputs.units.iter_mut().enumerate() {
            f.io_errors = f.io_errors.union(self.write_failed[u]);
        }
        &self.inputs
    }

    /// Write the whole output image (once per tick, after the controller stepped), with the
    /// heartbeat advanced. Returns the channels that failed, per unit.
    pub fn write_all(&mut self) -> Result<(), [ChannelSet; UNITS]> {
        self.stats.exchanges += 1;
        self.heartbeat = self.heartbeat.wrapping_add(1);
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
                self.fail(e, true);
                self.unencodable
            }
            Err(e) => {
                self.fail(e, false);
                [output_channels(); UNITS]
            }
        };
        if self.write_failed.iter().all(|s| s.is_empty()) {
            Ok(())
        } else {
            Err(self.write_failed)
        }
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
