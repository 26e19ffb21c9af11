//! The five spring-damper concepts of thesis §4, each in a `thesis` and a `physical` form,
//! behind one interface the quarter-car frames use.
//!
//! ## Conventions
//! - `stroke_m` is the strut compression *deviation from the static position*, positive in
//!   compression (wheel moving towards the body). In z-up frame coordinates
//!   `stroke = (z_wheel - z_body) · motion_ratio`.
//! - The strut force is positive when it pushes the body up and the wheel down (pushes
//!   apart). [`StrutForce::force_n`] excludes the static preload, which balances the sprung
//!   weight at `stroke = 0`; so `force_n = 0` at rest.
//! - A strut may couple the two masses through an effective mass (oil or rotor inertance):
//!   the full dynamic force is `force_n + inertance_kg · stroke_acceleration`. The frame solves
//!   that small linear system, then applies [`StrutForce::min_force_n`] (the most negative
//!   force the strut can make, e.g. when the rebound chamber cavitates).
//! - Internal states (motor current, controller integrator) live in the integrator's state
//!   vector: [`Strut::internal_len`] of them, at most [`MAX_INTERNAL`].

pub mod actuated;
pub mod airspring;
pub mod coilover;
pub mod hydro;
pub mod oleo;
pub mod servo;

pub use actuated::{ActuatedOleo, PneumaticParams};
pub use airspring::{AirspringPhysical, AirspringThesis};
pub use coilover::LinearStrut;
pub use hydro::{HydroPhysical, HydroThesis};
pub use oleo::{OleoAreas, OleoPhysical, OleoThesis, OrificeLaw, Relief, ReliefSplit};
pub use servo::{ServoPhysical, ServoThesis};

/// Most internal states any strut model uses.
pub const MAX_INTERNAL: usize = 4;

/// Kinematic input of a strut evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrutMotion {
    /// Compression deviation from static \[m\] (+ compression).
    pub stroke_m: f64,
    /// Compression rate [m/s].
    pub stroke_rate_m_s: f64,
}

/// Output of a strut evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrutForce {
    /// Dynamic force (total minus static preload), + pushing apart \[N\], excluding the
    /// inertance term.
    pub force_n: f64,
    /// Effective mass on the stroke acceleration \[kg\] (0 for none).
    pub inertance_kg: f64,
    /// Lowest total dynamic force the strut can produce \[N\] (`-inf` when unbounded).
    pub min_force_n: f64,
    /// Pressure of the load-carrying chamber, gauge \[Pa\], where the concept has one,
    /// excluding the inertial part (the frame adds `inertance_kg·s̈ / pressure_area_m2`).
    pub pressure_gauge_pa: Option<f64>,
    /// Area that converts the inertial force into chamber pressure \[m²\] (0 when none).
    pub pressure_area_m2: f64,
    /// Lowest chamber pressure, gauge \[Pa\] (vapour pressure; `-inf` when none).
    pub min_pressure_gauge_pa: f64,
    /// Gas pressure, gauge \[Pa\], where the concept has a gas volume.
    pub gas_pressure_gauge_pa: Option<f64>,
    /// True when an end stop is in contact.
    pub end_stop: bool,
    /// Extra per-concept signals for recording (e.g. motor torque, speed, current).
    pub aux: [f64; 3],
}

impl StrutForce {
    /// A plain force with no inertance, pressure or limits.
    pub fn plain(force_n: f64) -> Self {
        Self {
            force_n,
            inertance_kg: 0.0,
            min_force_n: f64::NEG_INFINITY,
            pressure_gauge_pa: None,
            pressure_area_m2: 0.0,
            min_pressure_gauge_pa: f64::NEG_INFINITY,
            gas_pressure_gauge_pa: None,
            end_stop: false,
            aux: [0.0; 3],
        }
    }
}

/// One strut model.
pub trait Strut {
    /// Number of internal states (≤ [`MAX_INTERNAL`]).
    fn internal_len(&self) -> usize {
        0
    }
    /// Initial internal states at static equilibrium.
    fn init_internal(&self, _internal: &mut [f64]) {}
    /// Force at the given motion and internal state; write the internal state derivatives.
    /// Must not allocate (it runs inside the ODE right-hand side).
    fn evaluate(&self, motion: StrutMotion, internal: &[f64], d_internal: &mut [f64])
    -> StrutForce;
    /// Gauge pressure of the load chamber at static load \[Pa\], where there is one.
    fn static_pressure_gauge_pa(&self) -> Option<f64> {
        None
    }
    /// Names of the [`StrutForce::aux`] signals with units, empty strings for unused.
    fn aux_names(&self) -> [&'static str; 3] {
        ["", "", ""]
    }
    /// Event functions the integrator should locate (e.g. end-stop contact); write up to
    /// `out.len()` values and return how many.
    fn events(&self, _motion: StrutMotion, _out: &mut [f64]) -> usize {
        0
    }
}

/// Area of a circle of radius `r` \[m²\].
pub fn circle_area_m2(radius_m: f64) -> f64 {
    core::f64::consts::PI * radius_m * radius_m
}
