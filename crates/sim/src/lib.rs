//! Simulation of the SDU unit: quarter-car frames over floor inputs, the five spring-damper
//! concepts, events, metrics — the plant side of the future software-in-the-loop.
//!
//! Integration uses `sdu-ode` (DOPRI5 with dense output and event location). A run
//! ([`simulate()`]) reserves its sample storage at setup; the step loop allocates nothing.

pub mod actuation;
pub mod actuators;
pub mod comfort;
pub mod compare;
pub mod concept;
pub mod frame;
pub mod iso8608;
pub mod linear;
pub mod metrics;
pub mod psd;
pub mod ride_height;
pub mod road;
pub mod simulate;
pub mod vehicle;

pub use concept::{Concept, Form};
pub use frame::FrameKind;
pub use metrics::Metrics;
pub use road::RoadSpec;
pub use simulate::{RunResult, RunSpec, SimError, simulate};
pub mod method;

/// What the full-vehicle twin assumes where the thesis and the SPEC are silent: the Markdown
/// of `crates/sim/ASSUMPTIONS.md` (its `## Assumptions` list is what the engineering report
/// shows; `docs/vehicle.md` points at the file).
pub const ASSUMPTIONS_MD: &str = include_str!("../ASSUMPTIONS.md");
