//! The SDU controller's runtime: the controller (`sdu-control`, unchanged) on real I/O in a
//! periodic loop on absolute deadlines.
//!
//! Why a crate apart from the controller: the controller is `no_std` and knows no clock, no
//! thread and no protocol; the runtime owns exactly those (ros2_control's split): the
//! clock ([`clock`]: `clock_nanosleep` on `CLOCK_MONOTONIC` with `TIMER_ABSTIME`), the loop
//! ([`runloop`]: read every input, step, write every output), the command sources
//! ([`commands`]: a timed script, loopback UDP JSON), what a run's log reports ([`events`]:
//! state changes, faults raised and cleared, the link lost and back), the statistics ([`stats`]: wake-up
//! latency histogram, overruns) and the real-time setup ([`realtime`]: SCHED_FIFO,
//! `mlockall`, CPU pinning; never required) and the rule of a lower-rate exchange
//! ([`exchange`]).

pub mod clock;
pub mod commands;
pub mod events;
pub mod exchange;
pub mod io_task;
pub mod realtime;
pub mod runloop;
pub mod stats;

pub use clock::{Clock, MonotonicClock, RunClock, SharedClock, SteppedClock};
pub use commands::{AllOf, CommandScript, CommandSource, Polled, UdpCommands};
pub use events::{EventWatch, RunEvent};
pub use io_task::IoTask;
pub use runloop::{
    DryRun, Ended, Frame, LinkCounters, Runtime, TickRecord, VehicleIo, stop_on_signals,
};
pub use stats::{Histogram, LoopStats};
