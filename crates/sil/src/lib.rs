//! Software-in-the-loop for the SDU: the controller crates (`sdu-control`, unchanged, at
//! their own rates) drive the full-vehicle twin (`sdu_sim::vehicle`) through the hardware
//! frames of `sdu-hal`, with models of the sensors (12-bit input, noise, pot linearity), the
//! actuators (valve delays, stepper, VEC200 throttle/brake/e-lock) and a scripted world
//! (commands, load changes, injected faults); and the named scenarios of the thesis
//! objectives (SPEC §5), each with stated pass criteria and measured figures.
//!
//! Layout: [`sensors`], [`vec200`] and [`strut_io`] are the hardware models; [`corner`]
//! puts one unit's hardware behind [`sdu_hal::UnitIo`]; [`plant`] the twin and its
//! hardware as the vehicle's I/O; [`rig`] the runtime's loop on the twin's clock; [`script`]
//! the world's timed actions; [`setup`] what a run is made of; [`record`]
//! the recorded trace; [`scenario`] the scenarios and their verdicts; [`campaign`] a list of
//! scenarios run one after the other, with totals.

pub mod campaign;
pub mod corner;
pub mod params;
pub mod plant;
pub mod record;
pub mod rig;
pub mod scenario;
pub mod script;
pub mod sensors;
pub mod setup;
pub mod shaker;
pub mod strut_io;
pub mod vec200;

pub use params::{PlantParams, SilParams};
pub use plant::{Plant, PlantIo};
pub use rig::{Navigation, Rig};
pub use scenario::{Criterion, Mode, ScenarioName, ScenarioOutcome, SourceKind, World};
pub use script::{Action, Scheduled};
pub use setup::SilSetup;

/// What the software-in-the-loop assumes besides the twin and the controller: the Markdown
/// of `crates/sil/ASSUMPTIONS.md` (its `## Assumptions` list is what the engineering report
/// shows; `docs/sil.md` points at the file).
pub const ASSUMPTIONS_MD: &str = include_str!("../ASSUMPTIONS.md");

/// What can go wrong in a run.
#[derive(Debug, thiserror::Error)]
pub enum SilError {
    /// The twin rejected its parameters or failed to integrate.
    #[error("vehicle twin: {0}")]
    Twin(#[from] sdu_sim::vehicle::VehicleError),
    /// The controller rejected its parameters.
    #[error("controller parameters: {0:?}")]
    Control(sdu_control::ConfigError),
    /// The run's own setup is inconsistent.
    #[error("setup: {0}")]
    Setup(String),
}
