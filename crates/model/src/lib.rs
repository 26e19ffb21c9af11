//! Physics of the SDU suspension-drive unit: parameters, the five spring-damper concepts
//! (thesis §4) in `thesis` and `physical` form, the analytic floor inputs, the vehicle layout
//! (which units, where: [`layout`]) and the static load sharing of a body on N supports
//! ([`load_sharing`]).
//!
//! `#![no_std]`: the model runs unchanged inside simulations, the software-in-the-loop twin
//! and, where wanted, on a microcontroller. It knows no integrator and no I/O; SI units
//! inside, units in every name. Axes: x forward, y left, z up (ROS REP 103); the thesis uses
//! SAE J670 (z down) — converted where results are compared.
#![cfg_attr(not(feature = "std"), no_std)]

mod csv_number;
pub mod floor;
pub mod layout;
pub mod load_sharing;
// The elementary functions, std or libm (one copy for the model and the integrators).
use sdu_math as math;
pub mod motor;
pub mod params;
mod plane;
pub mod plunger;
pub mod pneumatics;
pub mod strut;
pub mod table;

pub use csv_number::CsvNumber;
pub use params::UnitParams;

/// A model that cannot be built from its parameters.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A value falls outside a datasheet table the model interpolates.
    #[error("{what} {value} {unit} is outside the datasheet table ({min:.0} .. {max:.0} {unit})")]
    OutOfTable {
        /// What was looked up.
        what: &'static str,
        /// The value.
        value: f64,
        /// Lowest covered value.
        min: f64,
        /// Highest covered value.
        max: f64,
        /// Unit.
        unit: &'static str,
    },
    /// A floor profile parameter is invalid.
    #[error("invalid floor profile: {0}")]
    InvalidFloor(&'static str),
}
