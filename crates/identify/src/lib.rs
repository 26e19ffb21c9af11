//! Strut parameter identification from bench data (issue 14 part 2).
//!
//! Why a crate of its own: a bench record is the outside truth the twin's strut parameters
//! should be held to — the orifice's discharge coefficient, the seal friction, the gas's
//! polytropic exponent are "assumed" or datasheet values in the configuration until a bench
//! test measures them. This crate holds the domain logic of both sides of that loop, so the
//! CLI commands (`sdu bench-test`, `sdu identify`) stay glue:
//!
//! - [`programme`]: the bench's imposed stroke (sine blocks, a chirp, constant-velocity
//!   strokes), in closed form;
//! - [`mod@drop`]: the drop test, a mass dropped onto the strut: the stroke a result of the
//!   1-DOF mass on the strut, with unilateral contact;
//! - [`twin`]: the strut model under an imposed stroke, its internal states integrated
//!   (RK4 from `sdu-ode`), sampled as a bench samples;
//! - [`mod@bench`]: a synthetic bench record from the twin, with seeded Gaussian sensor noise;
//! - [`data`]: the bench CSV, read with every error naming its line and column;
//! - [`derivative`]: stroke rate and acceleration from the sampled stroke;
//! - [`mod@fit`]: bounded Levenberg–Marquardt over any real `strut.<concept>.*` key, with standard
//!   errors, correlations and an identifiability verdict, and the fitted keys as a TOML
//!   overlay.
//!
//! Conventions are the strut's (`sdu_model::strut`): stroke from the static position,
//! + compression; force relative to the static preload, + pushing apart; gas pressure gauge.
//!
//! The method, the weighting and a worked example: `docs/identify.md`.

pub mod bench;
pub mod data;
pub mod derivative;
pub mod drop;
mod error;
pub mod fit;
pub mod programme;
pub mod travel;
pub mod twin;

pub use bench::{BenchError, BenchSpec, Noise, generate};
pub use data::{BenchData, ColumnMap, ColumnMapping, DataError};
pub use drop::DropTest;
pub use fit::{FitError, FitReport, FitSpec, fit, overlay_toml};
pub use programme::{Kinematics, Programme};
pub use travel::TravelError;
