//! The full-vehicle twin (SPEC §2.6, §2.7): a rigid body on four suspension-drive units with
//! mecanum wheels, over a floor map, integrated with `sdu-ode`.
//!
//! - [`VehicleTwinParams`] — geometry, masses, mecanum contact, drive train
//!   ([`VehicleTwinParams::thesis_default`]).
//! - [`Floor`] / [`FloorFeature`] — height field `z(x, y, t)`: flat, plate, pit, ramp, bump
//!   under one track, twist pad, two-track ISO 8608.
//! - [`VehicleModel`] — the equations ([`sdu_ode::OdeSystem`] over [`VehicleState`]):
//!   suspended ([`Suspension::Struts`], default the physical oleo, i.e. the actuated
//!   [`sdu_model::strut::ActuatedOleo`] plant) or [`Suspension::Rigid`]; inputs
//!   ([`VehicleInputs`]) set between integration segments; outputs ([`VehicleSignals`]).
//! - [`VehicleSim`] — the integration loop: advance to a time (optionally sampling), locate
//!   contact and end-stop events, change inputs in between.
//!
//! Equations and coordinates: `docs/vehicle.md` and [`model`]; assumptions:
//! `crates/sim/ASSUMPTIONS.md` ([`crate::ASSUMPTIONS_MD`]).
//!
//! Coordinates: world x forward (at the start), y left, z up (REP 103); body roll about x
//! (+ lifts the left side), pitch about y (+ nose down), yaw about z (+ counter-clockwise
//! seen from above). Wheel order FL, FR, RL, RR ([`Corner`]). Strut stroke + compression,
//! strut force + pushing apart.

pub mod floor;
mod linalg;
pub mod linear;
pub mod model;
pub mod params;
pub mod sim;

pub use floor::{Floor, FloorFeature, FloorSample};
pub use model::{
    CornerSignals, InitialConditions, StrutActuation, Suspension, VehicleEnergy, VehicleInputs,
    VehicleModel, VehicleSignals,
};
pub use params::{DriveParams, MecanumParams, VehicleTwinParams};
pub use sim::{VehicleEvent, VehicleEventKind, VehicleSim, VehicleSimOptions};

use serde::Serialize;

/// One of the four corners (units), in the order FL, FR, RL, RR used everywhere.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Corner {
    /// Front left.
    Fl,
    /// Front right.
    Fr,
    /// Rear left.
    Rl,
    /// Rear right.
    Rr,
}

impl Corner {
    /// All four in order.
    pub const ALL: [Corner; 4] = [Corner::Fl, Corner::Fr, Corner::Rl, Corner::Rr];

    /// Index 0..4 (FL, FR, RL, RR).
    pub fn index(self) -> usize {
        self as usize
    }
    /// Short name: `fl`, `fr`, `rl`, `rr`.
    pub fn name(self) -> &'static str {
        match self {
            Corner::Fl => "fl",
            Corner::Fr => "fr",
            Corner::Rl => "rl",
            Corner::Rr => "rr",
        }
    }
    /// +1 for the front corners, −1 for the rear.
    pub fn sign_x(self) -> f64 {
        match self {
            Corner::Fl | Corner::Fr => 1.0,
            Corner::Rl | Corner::Rr => -1.0,
        }
    }
    /// +1 for the left corners, −1 for the right.
    pub fn sign_y(self) -> f64 {
        match self {
            Corner::Fl | Corner::Rl => 1.0,
            Corner::Fr | Corner::Rr => -1.0,
        }
    }
    /// Unit vector of the floor-contact roller's axis in the body's horizontal plane
    /// (x forward, y left): 45° rollers in the "X" layout seen from above (thesis Fig. 3.33,
    /// 3.34; ros2_controllers `mecanum_drive_controller`): FL and RR `(1, −1)/√2`, FR and RL
    /// `(1, 1)/√2`. The roller turns freely about this axis, so the floor's force on the wheel
    /// (beyond rolling resistance) acts along it.
    pub fn roller_axis(self) -> [f64; 2] {
        let c = core::f64::consts::FRAC_1_SQRT_2;
        let s = -self.sign_x() * self.sign_y();
        [c, s * c]
    }
    /// The corner with index `i` (`None` beyond 3).
    pub fn from_index(i: usize) -> Option<Corner> {
        Corner::ALL.get(i).copied()
    }
}

impl core::fmt::Display for Corner {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// Length of the state vector.
pub const STATE_LEN: usize = idx::CORNER_BASE + 4 * idx::CORNER_LEN;

/// The integrator's state (layout in [`idx`]).
pub type VehicleState = [f64; STATE_LEN];

/// Layout of [`VehicleState`]. Body: world position of the body (sprung-mass) centre of
/// gravity, attitude, and their rates; then per corner the wheel's vertical position and
/// velocity (unused, zero, in the rigid variant), the wheel spin and angle, and the strut's
/// internal states (as many as the strut has, at most [`sdu_model::strut::MAX_INTERNAL`];
/// the rest zero).
pub mod idx {
    /// World x of the body CG \[m\].
    pub const X: usize = 0;
    /// World y of the body CG \[m\].
    pub const Y: usize = 1;
    /// Height of the body CG above the floor datum \[m\].
    pub const Z: usize = 2;
    /// Roll \[rad\] (+ lifts the left side; small-angle).
    pub const ROLL: usize = 3;
    /// Pitch \[rad\] (+ nose down; small-angle).
    pub const PITCH: usize = 4;
    /// Yaw \[rad\] (+ counter-clockwise from above; any angle).
    pub const YAW: usize = 5;
    /// World x velocity [m/s].
    pub const VX: usize = 6;
    /// World y velocity [m/s].
    pub const VY: usize = 7;
    /// Vertical velocity [m/s].
    pub const VZ: usize = 8;
    /// Roll rate [rad/s].
    pub const ROLL_RATE: usize = 9;
    /// Pitch rate [rad/s].
    pub const PITCH_RATE: usize = 10;
    /// Yaw rate [rad/s].
    pub const YAW_RATE: usize = 11;
    /// First corner state.
    pub const CORNER_BASE: usize = 12;
    /// States per corner.
    pub const CORNER_LEN: usize = 4 + sdu_model::strut::MAX_INTERNAL;
    /// Offset in a corner: wheel-centre height \[m\].
    pub const WHEEL_Z: usize = 0;
    /// Offset in a corner: wheel-centre vertical velocity [m/s].
    pub const WHEEL_VZ: usize = 1;
    /// Offset in a corner: wheel spin [rad/s] (+ rolls the vehicle forward).
    pub const SPIN: usize = 2;
    /// Offset in a corner: wheel angle \[rad\].
    pub const ANGLE: usize = 3;
    /// Offset in a corner: first strut internal state.
    pub const INTERNAL: usize = 4;

    /// First state of corner `i` (0..4).
    pub const fn corner(i: usize) -> usize {
        CORNER_BASE + i * CORNER_LEN
    }
}

/// What went wrong building or running the vehicle twin.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// A parameter outside its declared range.
    #[error("vehicle parameter {0}")]
    OutOfRange(Box<sdu_params::RangeError>),
    /// Parameters that are each in range but do not make a vehicle.
    #[error("vehicle parameter `{key}` = {value}: {reason}")]
    InvalidParameter {
        /// The key of the parameter.
        key: Box<sdu_params::Key>,
        /// Its value.
        value: f64,
        /// What is allowed.
        reason: &'static str,
    },
    /// An input is out of range.
    #[error("vehicle input `{name}` of corner {corner} = {value}: {reason}")]
    InvalidInput {
        /// Input.
        name: &'static str,
        /// Corner (`-` for vehicle-level inputs).
        corner: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        reason: &'static str,
    },
    /// A floor feature is invalid.
    #[error("invalid floor: {0}")]
    InvalidFloor(String),
    /// The strut model cannot be built.
    #[error("cannot build the {concept} strut of corner {corner}")]
    Strut {
        /// Concept name.
        concept: &'static str,
        /// Corner.
        corner: &'static str,
        /// Why.
        source: sdu_model::ModelError,
    },
    /// Invalid integrator settings or a request in the past.
    #[error("{0}")]
    Run(String),
    /// The integrator failed.
    #[error("vehicle integration failed at t = {t_s:.6} s")]
    Ode {
        /// Time reached.
        t_s: f64,
        /// Why.
        source: sdu_ode::OdeError,
    },
    /// Events keep firing.
    #[error(
        "more than {0} events located; a contact or end stop is chattering — check the roller parameters"
    )]
    TooManyEvents(usize),
}
