//! Hardware in the loop without hardware: the full-vehicle twin, paced to wall-clock time,
//! behind the same register map as the PLC, served over Modbus TCP — so that `sdu run`, the
//! controller as it will run on the vehicle, can be tested end to end on one machine.
//!
//! Why the twin stands where the PLC stands: the controller's process, its Modbus client,
//! its clock and its command sources are then the real ones; only the PLC and the unit are
//! simulated. The PLC part is the behaviour SDU assumes of the PLC program (`sdu_io::plc`:
//! the heartbeat watchdog, the pulse release); the unit part is the SIL's plant (the same
//! sensor, VEC200, valve and stepper models as `sdu sil`).
//!
//! One PLC cycle (`io.plc.cycle_s`) at `t_k = k × cycle`: read the output image → the PLC
//! program → write the outputs to the plant (`sdu_sil::PlantIo`, the SIL's plant as an I/O:
//! it actuates the twin and integrates to `t_{k+1}`); the plant's clock to `t_{k+1}`; read
//! the plant (the scenario's plant events due at `t_{k+1}`, then the sensors) → write the
//! input image. The plant is the one `sdu sil` steps; only the side that reads and writes it
//! differs (the PLC's registers here, the controller there).
//!
//! Two ways to pace the cycles:
//! - [`Hil::run_paced`]: to the monotonic clock (absolute deadlines), as a PLC runs; a
//!   cycle that runs late is counted. What the controller then meets depends on the host's
//!   scheduling (a loaded machine delays one side or the other), as on a real link.
//! - [`Hil::run_lock_step`]: on the controller's simulated clock, over real TCP. Every output
//!   image the controller writes with a new heartbeat advances the twin by one controller
//!   tick (`tick / cycle` PLC cycles) before the server answers the write, so the next read
//!   sees the plant one tick later. Nothing depends on the wall clock: the same build,
//!   configuration and command script give the same run on an idle or a loaded machine —
//!   what the end-to-end tests need to judge the controller and the link, not the host.

use sdu_hal::{UnitOutputs, VehicleIo};
use sdu_io::map::ImageSpan;
use sdu_io::server::{BankEvent, RegisterBank};
use sdu_io::{Inputs, IoParams, PanelInputs, PlcProgram, PlcState, RegisterMap};
use sdu_runtime::{Clock, LoopStats, SharedClock};
use sdu_sil::{Plant, PlantIo, SilError, SilSetup, World};
use sdu_sim::vehicle::{Corner, InitialConditions, Suspension};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Why the HIL could not run.
#[derive(Debug, thiserror::Error)]
pub enum HilError {
    /// The twin or its hardware could not be built or integrated.
    #[error(transparent)]
    Sil(#[from] SilError),
    /// The register map cannot work.
    #[error("register map: {0}")]
    Map(#[from] sdu_io::MapError),
    /// The ground-truth log could not be written.
    #[error("ground-truth log: {0}")]
    Log(#[from] csv::Error),
}

/// The ground truth of one cycle (what the twin is, not what the sensors say).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    /// Time since the start \[s\].
    pub t_s: f64,
    /// Body position, world frame, x forward, y left \[m\].
    pub position_m: [f64; 2],
    /// Yaw \[rad\], counter-clockwise.
    pub yaw_rad: f64,
    /// Forward and leftward body velocity \[m/s\].
    pub body_velocity_m_s: [f64; 2],
    /// Stroke from the static stroke, FL, FR, RL, RR \[m\] (positive: compressed).
    pub stroke_m: [f64; 4],
    /// Wheel contact force \[N\].
    pub contact_n: [f64; 4],
    /// Plunger position \[steps from the open end\].
    pub plunger_steps: [i64; 4],
    /// The stroke pots' output as the PLC's input sees it, FL, FR, RL, RR \[V\] (the
    /// sensor model: gain, zero, linearity error, noise).
    pub pot_v: [f64; 4],
    /// Fill valve open (as the valve is, after its switching delay), FL, FR, RL, RR.
    pub fill_open: [bool; 4],
    /// Vent valve open.
    pub vent_open: [bool; 4],
    /// Payload change applied \[kg\].
    pub payload_kg: f64,
    /// The PLC watchdog holds the outputs safe.
    pub watchdog_tripped: bool,
    /// The heartbeat the PLC last saw.
    pub heartbeat: u16,
}

/// The HIL: the plant, the PLC program and the registers.
pub struct Hil<'a> {
    plant: PlantIo<'a>,
    clock: SharedClock,
    period: Duration,
    plc: PlcProgram,
    map: RegisterMap,
    bank: RegisterBank,
    inputs_span: ImageSpan,
    outputs_span: ImageSpan,
    cycle_s: f64,
    k: u64,
    applied: [UnitOutputs; 4],
    sensed: [sdu_hal::UnitInputs; 4],
}

impl<'a> Hil<'a> {
    /// The twin of `setup` in `world` (its floor; `setup`'s mass must be the world's, see
    /// [`world_setup`]) behind `io`'s map on `bank`. The input image is filled at once, so
    /// a controller that connects sees the unit at rest.
    pub fn new(
        setup: &'a SilSetup,
        world: &'a World,
        io: &IoParams,
        bank: RegisterBank,
    ) -> Result<Self, HilError> {
        io.map.validate()?;
        let cycle_s = io.plc.cycle_s;
        let plant = Plant::new(
            setup,
            Suspension::default(),
            &world.floor,
            &InitialConditions::default(),
            cycle_s,
        )?;
        let (inputs_span, outputs_span) = io.map.images();
        let mut script = world.script.clone();
        script.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        // Buttons and commands are the controller side's (`World::command_script`).
        script.retain(|s| s.action.acts_on_plant());
        // The configuration's checks bound the cycle (positive, finite).
        let period = Duration::try_from_secs_f64(cycle_s)
            .map_err(|e| SilError::Setup(format!("PLC cycle {cycle_s} s: {e}")))?;
        let clock = SharedClock::default();
        let mut hil = Self {
            plant: PlantIo::new(plant, clock.clone(), period, cycle_s, script),
            clock,
            period,
            plc: PlcProgram::new(io.plc),
            map: io.map,
            bank,
            inputs_span,
            outputs_span,
            cycle_s,
            k: 0,
            applied: [UnitOutputs::OFF; 4],
            sensed: [sdu_hal::UnitInputs::at_rest(0.0); 4],
        };
        let units = hil.plant.read().units;
        hil.check()?;
        hil.publish(units);
        Ok(hil)
    }

    fn publish(&mut self, units: [sdu_hal::UnitInputs; 4]) {
        self.sensed = units;
        let inputs = Inputs {
            units,
            panel: PanelInputs::default(),
            plc: PlcState {
                watchdog_tripped: self.plc.tripped(),
                heartbeat_echo: self.plc.heartbeat_echo(),
            },
        };
        let span = self.inputs_span;
        let map = self.map;
        self.bank.with(|regs| {
            let at = usize::from(span.start);
            if let Some(r) = regs.get_mut(at..at + span.count as usize) {
                map.encode_inputs(span.start, r, &inputs);
            }
        });
    }

    /// Time of the next cycle \[s\].
    pub fn time_s(&self) -> f64 {
        self.k as f64 * self.cycle_s
    }

    /// The plant's failure, if it failed.
    fn check(&mut self) -> Result<(), HilError> {
        match self.plant.take_error() {
            Some(e) => Err(e.into()),
            None => Ok(()),
        }
    }

    /// One PLC cycle (see the crate docs).
    pub fn cycle(&mut self) -> Result<(), HilError> {
        let t = self.time_s();
        let span = self.outputs_span;
        let map = self.map;
        let (written, heartbeat) = self.bank.with(|regs| {
            let at = usize::from(span.start);
            let r = regs.get(at..at + span.count as usize).unwrap_or(&[]);
            map.decode_outputs(span.start, r)
        });
        self.applied = self.plc.cycle(t, &written, heartbeat);
        self.plant.write(&self.applied);
        self.check()?;
        self.k += 1;
        let period_ns = u64::try_from(self.period.as_nanos()).unwrap_or(u64::MAX);
        self.clock
            .sleep_until(Duration::from_nanos(period_ns.saturating_mul(self.k)));
        let units = self.plant.read().units;
        self.check()?;
        self.publish(units);
        Ok(())
    }

    /// The ground truth now.
    pub fn truth(&self) -> Truth {
        let p = self.plant.plant();
        let s = p.signals();
        Truth {
            t_s: s.t_s,
            position_m: [s.position_m[0], s.position_m[1]],
            yaw_rad: s.attitude_rad[2],
            body_velocity_m_s: s.body_velocity_m_s,
            stroke_m: core::array::from_fn(|i| s.corners[i].stroke_m),
            contact_n: core::array::from_fn(|i| s.corners[i].contact_force_n),
            plunger_steps: core::array::from_fn(|i| {
                p.corner(Corner::ALL[i]).strut.position_steps()
            }),
            pot_v: core::array::from_fn(|i| self.sensed[i].pot_v),
            fill_open: core::array::from_fn(|i| p.corner(Corner::ALL[i]).strut.fill_open()),
            vent_open: core::array::from_fn(|i| p.corner(Corner::ALL[i]).strut.vent_open()),
            payload_kg: p.payload_kg(),
            watchdog_tripped: self.plc.tripped(),
            heartbeat: self.plc.heartbeat_echo(),
        }
    }

    /// The outputs the PLC applied in the last cycle.
    pub fn applied(&self) -> &[UnitOutputs; 4] {
        &self.applied
    }

    /// Times the PLC watchdog tripped.
    pub fn watchdog_trips(&self) -> u64 {
        self.plc.trips
    }

    /// Run cycles paced to `clock` until `duration_s` or `stop`, logging the truth every
    /// `log_every` cycles with `log`. Returns the pacing statistics.
    pub fn run_paced(
        &mut self,
        clock: &mut impl Clock,
        duration_s: f64,
        stop: &Arc<AtomicBool>,
        log_every: u64,
        mut log: impl FnMut(&Truth) -> Result<(), HilError>,
    ) -> Result<LoopStats, HilError> {
        let mut stats = LoopStats::default();
        let origin = clock.now();
        let period = Duration::from_secs_f64(self.cycle_s);
        let period_ns = u64::try_from(period.as_nanos()).unwrap_or(u64::MAX).max(1);
        log(&self.truth())?;
        while self.time_s() < duration_s - 0.5 * self.cycle_s && !stop.load(Ordering::Relaxed) {
            let deadline = Duration::from_nanos(period_ns.saturating_mul(self.k));
            clock.sleep_until(origin + deadline);
            let woke = clock.now().saturating_sub(origin);
            stats.wake(woke.saturating_sub(deadline));
            self.cycle()?;
            if log_every > 0 && self.k.is_multiple_of(log_every) {
                log(&self.truth())?;
            }
            let done = clock.now().saturating_sub(origin);
            if done > Duration::from_nanos(period_ns.saturating_mul(self.k)) {
                // The twin runs behind the wall clock here; it does not skip (the plant's
                // time is the truth), it catches up over the next cycles.
                stats.overruns += 1;
            }
        }
        Ok(stats)
    }
}

/// How a lock-step run ([`Hil::run_lock_step`]) ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LockStepEnd {
    /// The duration was reached.
    Duration,
    /// The stop flag was raised.
    Stopped,
    /// The server's side of the bank went away (no more events can come).
    Closed,
}

/// How a lock-step run ([`Hil::run_lock_step`]) paces the twin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LockStep {
    /// PLC cycles per controller tick (the controller's tick over `io.plc.cycle_s`).
    pub cycles_per_tick: u64,
    /// The twin's time at which the run ends \[s\].
    pub duration_s: f64,
    /// Once a controller has connected and every connection has ended, run on by itself,
    /// unpaced, to the duration (when it is finite). Off where a test drops the server
    /// itself and a controller will connect again.
    pub free_run_when_alone: bool,
}

/// What a lock-step run did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LockStepStats {
    /// How it ended.
    pub ended: LockStepEnd,
    /// Output images written with a new heartbeat (controller ticks followed).
    pub ticks: u64,
    /// Writes that completed the image with the heartbeat unchanged (no time passed).
    pub repeated: u64,
    /// PLC cycles run after the last controller disconnected (to the duration, unpaced).
    pub free_cycles: u64,
}

impl Hil<'_> {
    /// Put the bank in lock step with this twin ([`RegisterBank::lock_step`] on the output
    /// image's last register): the events [`Hil::run_lock_step`] follows.
    pub fn lock_step(&self) -> std::sync::mpsc::Receiver<BankEvent> {
        let s = self.outputs_span;
        let last = (u32::from(s.start) + s.count.max(1) - 1).min(u32::from(u16::MAX));
        self.bank.lock_step(last as u16)
    }

    /// Run in lock step with the controller (crate docs): every output image written with a
    /// new heartbeat advances the twin by `cycles_per_tick` PLC cycles per heartbeat count
    /// before the write is answered. Once a controller has connected and every connection
    /// has ended, no more ticks can come: with `free_run_when_alone` the twin runs on by
    /// itself to the duration, unpaced (so the PLC's watchdog is seen to trip after the
    /// controller stopped), when the duration is finite; otherwise it waits for the next
    /// controller. `events` is the bank's ([`RegisterBank::lock_step`]).
    pub fn run_lock_step(
        &mut self,
        events: &std::sync::mpsc::Receiver<BankEvent>,
        pace: LockStep,
        stop: &Arc<AtomicBool>,
        log_every: u64,
        mut log: impl FnMut(&Truth) -> Result<(), HilError>,
    ) -> Result<LockStepStats, HilError> {
        /// A heartbeat that moves by more than this is a new controller's count, not ticks
        /// missed: it advances one tick (assumed: no controller misses 1000 ticks in a row and
        /// goes on; its link faults would have stopped it long before).
        const MAX_TICKS_PER_WRITE: u16 = 1000;
        let LockStep {
            cycles_per_tick,
            duration_s,
            free_run_when_alone,
        } = pace;
        let end = |h: &Self| h.time_s() >= duration_s - 0.5 * h.cycle_s;
        let mut stats = LockStepStats {
            ended: LockStepEnd::Duration,
            ticks: 0,
            repeated: 0,
            free_cycles: 0,
        };
        let span = self.outputs_span;
        let map = self.map;
        let mut last_hb = self.bank.with(|regs| {
            let at = usize::from(span.start);
            let r = regs.get(at..at + span.count as usize).unwrap_or(&[]);
            map.decode_outputs(span.start, r).1
        });
        let (mut connected, mut ever) = (0u32, false);
        let cycle = |h: &mut Self, log: &mut dyn FnMut(&Truth) -> Result<(), HilError>| {
            h.cycle()?;
            if log_every > 0 && h.k.is_multiple_of(log_every) {
                log(&h.truth())?;
            }
            Ok::<(), HilError>(())
        };
        log(&self.truth())?;
        stats.ended = loop {
            if end(self) {
                break LockStepEnd::Duration;
            }
            if stop.load(Ordering::Relaxed) {
                break LockStepEnd::Stopped;
            }
            // The wall-clock wait only lets the stop flag be seen; it decides nothing.
            let event = match events.recv_timeout(Duration::from_millis(100)) {
                Ok(e) => e,
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => continue,
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break LockStepEnd::Closed,
            };
            match event {
                BankEvent::Connected => {
                    connected += 1;
                    ever = true;
                }
                BankEvent::Disconnected => {
                    connected = connected.saturating_sub(1);
                    if connected == 0 && ever && free_run_when_alone && duration_s.is_finite() {
                        while !end(self) && !stop.load(Ordering::Relaxed) {
                            cycle(self, &mut log)?;
                            stats.free_cycles += 1;
                        }
                    }
                }
                BankEvent::ImageWritten { done } => {
                    let hb = self.bank.with(|regs| {
                        let at = usize::from(span.start);
                        let r = regs.get(at..at + span.count as usize).unwrap_or(&[]);
                        map.decode_outputs(span.start, r).1
                    });
                    let d = hb.wrapping_sub(last_hb);
                    last_hb = hb;
                    if d == 0 {
                        stats.repeated += 1;
                    } else {
                        let ticks = if d > MAX_TICKS_PER_WRITE { 1 } else { d };
                        stats.ticks += u64::from(ticks);
                        for _ in 0..u64::from(ticks) * cycles_per_tick {
                            if end(self) {
                                break;
                            }
                            cycle(self, &mut log)?;
                        }
                    }
                    // The server answers the write now (a controller gone is no error).
                    let _ = done.send(());
                }
            }
        };
        Ok(stats)
    }
}

/// `setup` for `world`: its starting mass and the step cap its floor needs.
pub fn world_setup(setup: &SilSetup, world: &World) -> SilSetup {
    let mut s = setup.clone();
    s.twin.unit.vehicle.mass_kg = world.mass_kg;
    s.sim.h_max_s = s.sim.h_max_s.min(world.step_cap_s);
    s
}

/// The ground-truth log's header (CSV, units in the names).
pub const TRUTH_HEADER: [&str; 33] = [
    "t_s",
    "x_m",
    "y_m",
    "yaw_rad",
    "vx_m_s",
    "vy_m_s",
    "stroke_fl_m",
    "stroke_fr_m",
    "stroke_rl_m",
    "stroke_rr_m",
    "contact_fl_n",
    "contact_fr_n",
    "contact_rl_n",
    "contact_rr_n",
    "plunger_fl_steps",
    "plunger_fr_steps",
    "plunger_rl_steps",
    "plunger_rr_steps",
    "pot_fl_v",
    "pot_fr_v",
    "pot_rl_v",
    "pot_rr_v",
    "fill_fl",
    "fill_fr",
    "fill_rl",
    "fill_rr",
    "vent_fl",
    "vent_fr",
    "vent_rl",
    "vent_rr",
    "payload_kg",
    "watchdog_tripped",
    "heartbeat",
];

/// One row of the ground-truth log.
pub fn truth_row(t: &Truth) -> Vec<String> {
    use sdu_model::CsvNumber;
    let n = |v: f64| CsvNumber(v).to_string();
    let mut r = vec![
        n(t.t_s),
        n(t.position_m[0]),
        n(t.position_m[1]),
        n(t.yaw_rad),
        n(t.body_velocity_m_s[0]),
        n(t.body_velocity_m_s[1]),
    ];
    r.extend(t.stroke_m.iter().map(|v| n(*v)));
    r.extend(t.contact_n.iter().map(|v| n(*v)));
    r.extend(t.plunger_steps.iter().map(|v| v.to_string()));
    r.extend(t.pot_v.iter().map(|v| n(*v)));
    r.extend(t.fill_open.iter().map(|v| u8::from(*v).to_string()));
    r.extend(t.vent_open.iter().map(|v| u8::from(*v).to_string()));
    r.push(n(t.payload_kg));
    r.push(u8::from(t.watchdog_tripped).to_string());
    r.push(t.heartbeat.to_string());
    r
}
