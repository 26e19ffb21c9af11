//! The loop (ros2_control's read → update → write, with the loop owning the clock): at
//! each absolute deadline `k × period` it reads every input, steps the controller with the
//! time measured since the previous tick, and writes every output. A tick that runs past
//! the next deadline is an overrun; deadlines it ran past are skipped (a late controller
//! does not catch up with bursts of ticks). On a stop request (SIGINT/SIGTERM, or the
//! caller's flag) it writes the immediate-stop outputs, waits one period, writes
//! everything off, and returns.
//!
//! The exchange may run at a lower rate than the controller (`with_exchange_every(n)`:
//! a PLC that answers in one of its own 10–20 ms cycles cannot do a read and a write in a
//! 10 ms tick): every `n`-th tick reads, steps and writes; the ticks between step the
//! controller at its rate on the last frame, marked not fresh (its estimators take no
//! repeated sample: `UnitController::sense`), and their stepper bursts go out with the next
//! write, merged. The controller's rates stay; its inputs are up to `n` ticks old, its outputs
//! reach the PLC up to `n − 1` ticks late.
//!
//! A *held* frame (the link bridged a lost read, `io.modbus.hold_s`) is not stepped on:
//! its inputs are the last good image again, and a controller stepped on them would read
//! a frozen hall count as a stopped wheel and wind its speed loop up. The tick writes the
//! last outputs again with no stepper pulses (a burst repeated would be queued twice), so
//! the PLC keeps seeing the heartbeat; the controller's next step is given the whole time
//! since its last one.

use crate::clock::Clock;
use crate::commands::CommandSource;
use crate::stats::LoopStats;
use sdu_control::FaultSet;
use sdu_control::vehicle::{VehicleController, VehicleInputs, VehicleStatus};
pub use sdu_hal::{Frame, LinkCounters, PanelInputs, VehicleIo};
use sdu_hal::{PlcLink, UnitInputs, UnitOutputs};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// The deadline of tick `k`: `k × period`, exact in nanoseconds (584 years of ticks).
fn tick_time(period: Duration, k: u64) -> Duration {
    let ns = u64::try_from(period.as_nanos()).unwrap_or(u64::MAX);
    Duration::from_nanos(ns.saturating_mul(k))
}

/// An I/O that, when `active`, reads and never writes (`sdu run --dry-run`): the
/// controller reads the real inputs and steps, its outputs go nowhere. On a PLC the
/// watchdog then holds every output safe throughout (no heartbeat ever comes), and the PLC's
/// evidence stays neutral (no image written, so no echo to lag and no watchdog grace to
/// end). Inactive, it passes everything through.
#[derive(Debug)]
pub struct DryRun<I> {
    /// The I/O read from (and written to when inactive).
    pub io: I,
    /// Withhold every write.
    pub active: bool,
    /// Output frames withheld.
    pub withheld: u64,
}

impl<I> DryRun<I> {
    /// `io`, withholding its writes when `active`.
    pub fn new(io: I, active: bool) -> Self {
        Self {
            io,
            active,
            withheld: 0,
        }
    }
}

impl<I: VehicleIo> VehicleIo for DryRun<I> {
    fn read(&mut self) -> Frame {
        self.io.read()
    }
    fn write(&mut self, outputs: &[UnitOutputs; 4]) {
        if self.active {
            self.withheld += 1;
        } else {
            self.io.write(outputs);
        }
    }
    fn link(&self) -> LinkCounters {
        self.io.link()
    }
    fn last_error(&self) -> Option<&str> {
        self.io.last_error()
    }
    fn flush(&mut self) {
        self.io.flush();
    }
}

/// `now`'s outputs carrying, per unit, the stepper pulses of `pending` too (the bursts of the
/// ticks since the last write): the net count in its direction, at the faster rate. The
/// PLC emits the sum in one burst, so the plunger ends where the ticks' bursts would have
/// put it.
pub(crate) fn merge_bursts(pending: &[UnitOutputs; 4], now: &[UnitOutputs; 4]) -> [UnitOutputs; 4] {
    let mut o = *now;
    for (u, p) in o.iter_mut().zip(pending) {
        if p.stepper_pulses == 0 {
            continue;
        }
        let signed = |x: &UnitOutputs| {
            let n = i32::from(x.stepper_pulses);
            if x.stepper_closing { n } else { -n }
        };
        let net = signed(p) + signed(u);
        u.stepper_closing = net > 0 || (net == 0 && u.stepper_closing);
        u.stepper_pulses = u16::try_from(net.unsigned_abs()).unwrap_or(u16::MAX);
        u.stepper_rate_steps_per_s = u.stepper_rate_steps_per_s.max(p.stepper_rate_steps_per_s);
    }
    o
}

/// The outputs of a held tick: the last ones, without a new stepper burst.
fn held_outputs(last: &[UnitOutputs; 4]) -> [UnitOutputs; 4] {
    let mut o = *last;
    for u in &mut o {
        u.stepper_pulses = 0;
    }
    o
}

/// What one tick did, for a recorder or a monitor.
#[derive(Clone, Copy, Debug)]
pub struct TickRecord<'a> {
    /// The tick's number (deadlines skipped by an overrun are not counted).
    pub tick: u64,
    /// The time step the controller was given \[s\].
    pub dt_s: f64,
    /// The tick's deadline since the run's start.
    pub deadline: Duration,
    /// When it woke.
    pub woke: Duration,
    /// The controller's inputs.
    pub inputs: &'a VehicleInputs,
    /// Its outputs.
    pub outputs: &'a [UnitOutputs; 4],
    /// Its status after the tick.
    pub status: &'a VehicleStatus,
    /// The controller was not stepped: the frame was held (module docs) and the last
    /// outputs went out again (`inputs` are the last ones stepped on).
    pub held: bool,
    /// The vehicle's faults after the tick.
    pub vehicle_faults: &'a FaultSet,
    /// Each unit's faults after the tick, FL, FR, RL, RR.
    pub unit_faults: [FaultSet; 4],
    /// The link's counters after the tick.
    pub link: LinkCounters,
    /// The link's last failure.
    pub link_error: Option<&'a str>,
}

/// Why the loop ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// The run's duration was over.
    Duration,
    /// A stop was requested (signal or flag).
    StopRequested,
}

/// The runtime: the controller, its I/O and its clock.
pub struct Runtime<C: Clock, I: VehicleIo> {
    /// The controller.
    pub controller: VehicleController,
    /// The I/O.
    pub io: I,
    clock: C,
    period: Duration,
    stop: Arc<AtomicBool>,
    /// Latency and overrun counters.
    pub stats: LoopStats,
    exchange_every: u64,
    state: LoopState,
}

/// What the loop carries from one turn to the next.
#[derive(Clone, Copy, Debug)]
struct LoopState {
    /// The clock's time at the first turn (deadlines count from it); none before it.
    origin: Option<Duration>,
    /// The next deadline's number (`k × period`).
    k: u64,
    /// The skip past the deadlines an overrun missed is done for deadline `k`.
    accounted: bool,
    /// When the last stepped tick woke (its `dt` is measured from it).
    prev_woke: Option<Duration>,
    /// The controller's inputs at its last step.
    inputs: VehicleInputs,
    /// The outputs of the last tick.
    last_out: [UnitOutputs; 4],
    /// The time step of the last step \[s\].
    last_dt_s: f64,
    /// Turns run (the exchange ticks are every `exchange_every`-th of them).
    ran: u64,
    /// The last frame read.
    last_frame: Frame,
    /// Stepper bursts of the ticks since the last write.
    pending: [UnitOutputs; 4],
}

impl LoopState {
    fn new(period: Duration) -> Self {
        Self {
            origin: None,
            k: 0,
            accounted: false,
            prev_woke: None,
            inputs: VehicleInputs::at_rest(0.0),
            // Before the first step nothing may move: a held first frame writes this.
            last_out: [UnitOutputs::IMMEDIATE_STOP; 4],
            last_dt_s: period.as_secs_f64(),
            ran: 0,
            last_frame: Frame {
                units: [UnitInputs::at_rest(f64::NAN); 4],
                panel: PanelInputs::default(),
                plc: PlcLink::HEALTHY,
                held: false,
                fresh: false,
            },
            pending: [UnitOutputs::OFF; 4],
        }
    }
}

/// Raise `flag` on SIGINT and SIGTERM instead of ending the process: the one way every
/// long-running `sdu` command (the daemon, the HIL server, sweeps and merges) learns it
/// should stop, so that it can stop cleanly (write its safe outputs, keep its finished
/// results, remove its temporary files). The handlers stay for the rest of the process.
pub fn stop_on_signals(flag: &Arc<AtomicBool>) -> std::io::Result<()> {
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, flag.clone())?;
    }
    Ok(())
}

impl<C: Clock, I: VehicleIo> Runtime<C, I> {
    /// A runtime ticking every `period` (the controller's `control.rates.tick_period_s`).
    pub fn new(controller: VehicleController, io: I, clock: C, period: Duration) -> Self {
        Self {
            controller,
            io,
            clock,
            period,
            stop: Arc::new(AtomicBool::new(false)),
            stats: LoopStats::default(),
            exchange_every: 1,
            state: LoopState::new(period),
        }
    }

    /// The flag that ends the loop (set it from another thread, or register it for
    /// SIGINT/SIGTERM with [`Runtime::stop_on_signals`]).
    pub fn stop_flag(&self) -> Arc<AtomicBool> {
        self.stop.clone()
    }

    /// End the loop on SIGINT and SIGTERM (the safe outputs are still written).
    pub fn stop_on_signals(&self) -> std::io::Result<()> {
        stop_on_signals(&self.stop)
    }

    /// Run until `duration` (none: until stopped), calling `each` after every tick, then
    /// shut down ([`Runtime::shutdown`]): `sdu run`.
    pub fn run(
        &mut self,
        commands: &mut dyn CommandSource,
        duration: Option<Duration>,
        each: impl FnMut(&TickRecord<'_>),
    ) -> Ended {
        let ended = self.run_ticks(commands, duration, each);
        self.shutdown();
        ended
    }

    /// Turn the loop ([`Runtime::tick`]) until the next deadline is at or past `until`
    /// (none: until stopped), calling `each` after every tick; the outputs stay as the last
    /// tick wrote them. A later call goes on from the next deadline.
    pub fn run_ticks(
        &mut self,
        commands: &mut dyn CommandSource,
        until: Option<Duration>,
        mut each: impl FnMut(&TickRecord<'_>),
    ) -> Ended {
        loop {
            if self.stop.load(Ordering::Relaxed) {
                return Ended::StopRequested;
            }
            if until.is_some_and(|d| self.next_deadline() >= d) {
                return Ended::Duration;
            }
            each(&self.tick(commands));
        }
    }

    /// The next tick's deadline since the run's start: the first one still ahead when the
    /// last tick ended (an overrun skips the deadlines it missed; counted once per tick).
    pub fn next_deadline(&mut self) -> Duration {
        let now = self.clock.now();
        let s = &mut self.state;
        let Some(origin) = s.origin else {
            s.origin = Some(now);
            s.accounted = true;
            return Duration::ZERO;
        };
        if !s.accounted {
            s.accounted = true;
            let done = now.saturating_sub(origin);
            if done > tick_time(self.period, s.k) {
                self.stats.overruns += 1;
                let period_ns = self.period.as_nanos().max(1);
                let ahead = u64::try_from(done.as_nanos() / period_ns + 1).unwrap_or(u64::MAX);
                self.stats.skipped += ahead - s.k;
                s.k = ahead;
            }
        }
        tick_time(self.period, s.k)
    }

    /// One turn of the loop, the one piece of code every loop of SDU runs (`sdu run` on the
    /// wall clock, `sdu sil` on the twin's): sleep until the next deadline, read every
    /// input, step the controller with the time since its last step, write every output,
    /// and account the deadline (module docs: exchanges at a lower rate, held frames).
    pub fn tick(&mut self, commands: &mut dyn CommandSource) -> TickRecord<'_> {
        let deadline = self.next_deadline();
        let origin = self.state.origin.unwrap_or_default();
        self.clock.sleep_until(origin + deadline);
        let woke = self.clock.now().saturating_sub(origin);
        self.stats.wake(woke.saturating_sub(deadline));
        let s = &mut self.state;
        // The exchange ticks: every `exchange_every`-th tick run (module docs).
        let exchange = s.ran.is_multiple_of(self.exchange_every);
        s.ran += 1;
        let frame = if exchange {
            let read_from = self.clock.now();
            let f = self.io.read();
            self.stats
                .read
                .add(self.clock.now().saturating_sub(read_from));
            s.last_frame = f;
            f
        } else {
            Frame {
                held: false,
                ..s.last_frame
            }
        };
        let out = if frame.held {
            self.stats.held += 1;
            held_outputs(&s.last_out)
        } else {
            let dt = match s.prev_woke {
                Some(p) => woke.saturating_sub(p),
                None => self.period,
            };
            s.prev_woke = Some(woke);
            // Polled only on a stepped tick: a button press is not lost in a held one.
            let polled = commands.poll(deadline);
            let inputs = &mut s.inputs;
            inputs.units = frame.units;
            inputs.command = polled.command;
            inputs.estop = frame.panel.estop_open || polled.estop_open;
            inputs.start = frame.panel.start || polled.start;
            inputs.stop = frame.panel.stop || polled.stop;
            inputs.reset = frame.panel.reset || polled.reset;
            inputs.plc = frame.plc;
            inputs.fresh = exchange && frame.fresh;
            s.last_dt_s = dt.as_secs_f64();
            self.controller.step(inputs, s.last_dt_s).units
        };
        s.last_out = out;
        // Between exchanges the tick's stepper bursts are kept for the next write.
        let burst = merge_bursts(&s.pending, &out);
        if exchange {
            let write_from = self.clock.now();
            self.io.write(&burst);
            self.stats
                .write
                .add(self.clock.now().saturating_sub(write_from));
            s.pending = [UnitOutputs::OFF; 4];
        } else {
            s.pending = burst;
        }
        s.k += 1;
        s.accounted = false;
        let s = &self.state;
        TickRecord {
            tick: self.stats.ticks - 1,
            dt_s: s.last_dt_s,
            deadline,
            woke,
            inputs: &s.inputs,
            outputs: &s.last_out,
            status: self.controller.status(),
            held: frame.held,
            vehicle_faults: self.controller.faults(),
            unit_faults: core::array::from_fn(|k| {
                self.controller
                    .unit(k)
                    .map_or_else(FaultSet::new, |u| *u.faults())
            }),
            link: self.io.link(),
            link_error: self.io.last_error(),
        }
    }

    /// The controller's inputs at its last step.
    pub fn inputs(&self) -> &VehicleInputs {
        &self.state.inputs
    }

    /// The outputs of the last tick (before merging bursts for a lower-rate exchange).
    pub fn outputs(&self) -> &[UnitOutputs; 4] {
        &self.state.last_out
    }

    /// Exchange with the I/O only every `n`-th tick (module docs; `sdu run --io-rate-hz`);
    /// 1 (the default) is every tick.
    pub fn with_exchange_every(mut self, n: u64) -> Self {
        self.exchange_every = n.max(1);
        self
    }

    /// The immediate-stop outputs, one period, then everything off (each written through).
    pub fn shutdown(&mut self) {
        self.io.write(&[UnitOutputs::IMMEDIATE_STOP; 4]);
        self.io.flush();
        let now = self.clock.now();
        self.clock.sleep_until(now + self.period);
        self.io.write(&[UnitOutputs::OFF; 4]);
        self.io.flush();
    }

    /// The I/O back (after [`Runtime::run`]).
    pub fn into_io(self) -> I {
        self.io
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn burst(pulses: u16, closing: bool, rate: f64) -> [UnitOutputs; 4] {
        let mut o = [UnitOutputs::OFF; 4];
        o[0].stepper_pulses = pulses;
        o[0].stepper_closing = closing;
        o[0].stepper_rate_steps_per_s = rate;
        o
    }

    #[test]
    fn bursts_between_exchanges_merge_to_their_net_count_at_the_faster_rate() {
        // Same direction: the sum.
        let m = merge_bursts(&burst(7, true, 800.0), &burst(5, true, 1000.0));
        assert_eq!(
            (
                m[0].stepper_pulses,
                m[0].stepper_closing,
                m[0].stepper_rate_steps_per_s
            ),
            (12, true, 1000.0)
        );
        // Opposite directions: the net, in the direction of the larger.
        let m = merge_bursts(&burst(7, true, 800.0), &burst(10, false, 600.0));
        assert_eq!((m[0].stepper_pulses, m[0].stepper_closing), (3, false));
        // Nothing pending: this tick's burst as it is; other units untouched.
        let now = burst(4, false, 500.0);
        assert_eq!(merge_bursts(&[UnitOutputs::OFF; 4], &now), now);
        let m = merge_bursts(&burst(3, true, 900.0), &[UnitOutputs::OFF; 4]);
        assert_eq!((m[0].stepper_pulses, m[0].stepper_closing), (3, true));
        assert_eq!(m[1], UnitOutputs::OFF);
    }
}
