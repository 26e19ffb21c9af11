//! The SDU controller core: what runs in the vehicle in place of the thesis's S7-1200 PLC
//! program (thesis §7.3.1), for one suspension-drive unit and for the four-unit vehicle.
//!
//! `#!\[no_std\]`, no allocation, no panics on input paths, time injected (`dt` and a tick
//! counter, never a clock). SI units, units in names; axes x forward, y left, z up
//! (ROS REP 103); strut stroke + in compression; wheel order FL, FR, RL, RR.
//!
//! | module | what |
//! |---|---|
//! | [`conditioning`] | pot volts → stroke and rate (eq. 7.2), plausibility (SPEC §4.5), accelerometer → high-passed acceleration, jerk, body velocity (eq. 3.17 remark), hall → wheel speed |
//! | [`filter`] | first-order low-pass, high-pass, derivative, leaky integrator |
//! | [`damping`] | the eight damping laws (§3.2.5, eq. 3.7–3.17, groundhook, ADD, SH-ADD), inverse strut model, plunger stepper |
//! | [`levelling`] | ride-height levelling (SPEC §4.3) |
//! | [`drive`] | mecanum kinematics (ros2_controllers equations), twist limits, wheel speed PI → VEC200 lines, odometry |
//! | [`fault`] | typed faults, reactions, latching, VEC200 blink codes (App. Q) |
//! | [`supervisor`] | the unit state machine |
//! | [`rates`] | the loop contract: tick counter, 1 kHz / 100 Hz / 10 Hz, overruns |
//! | [`unit`](mod@unit) | [`UnitController`]: one unit, `step(&inputs, &demand, dt) -> outputs` |
//! | [`vehicle`] | [`VehicleController`]: four units, `step(&inputs, dt) -> outputs` |
//!
//! The hardware meets the controller only through `sdu-hal`'s frames
//! ([`sdu_hal::UnitInputs`], [`sdu_hal::UnitOutputs`]). The controller knows no physics
//! beyond its own inverse strut model. See `docs/controller.md` for the state diagram,
//! rates, the fault table, the benchmark and the sizes.
#![no_std]

pub mod conditioning;
pub mod config;
pub mod damping;
pub mod drive;
pub mod fault;
pub mod filter;
pub mod levelling;
pub mod plant_values;
pub mod rates;
pub mod supervisor;
pub mod unit;
pub mod vehicle;

pub use fault::{FaultCode, FaultSet, Reaction, Vec200Fault};
pub use rates::{RateError, Rates, Schedule};

/// What the controller assumes that is not in the thesis or the SPEC: the Markdown of
/// `crates/control/ASSUMPTIONS.md` (its `## Assumptions` list is what the engineering report
/// shows; `docs/controller.md` points at the file).
pub const ASSUMPTIONS_MD: &str = include_str!("../ASSUMPTIONS.md");

pub use supervisor::UnitState;
pub use unit::{UnitController, UnitDemand, UnitParams, UnitStatus};
pub use vehicle::{VehicleController, VehicleInputs, VehicleOutputs, VehicleParams, VehicleStatus};

/// A parameter set the controller cannot run with.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A value outside its allowed range (or not finite).
    #[error("{name} = {value} is outside {min} ..= {max}")]
    OutOfRange {
        /// Parameter path, e.g. `pot.open_below_v`.
        name: &'static str,
        /// The value.
        value: f64,
        /// Lowest allowed value.
        min: f64,
        /// Highest allowed value.
        max: f64,
    },
    /// The damping law needs the body accelerometer, which is not fitted.
    #[error("damping law {law} needs the body accelerometer, which is not fitted")]
    LawNeedsAccelerometer {
        /// The law's name.
        law: &'static str,
    },
    /// A value outside the range declared for it (`sdu-params`): the same range the
    /// configuration loader applies to the key `control.<group>.<key>`.
    #[error(
        "{group}{}{key} = {} [{}] is out of range; allowed: {}",
        if .group.is_empty() { "" } else { "." },
        sdu_params::Num(*.value),
        .leaf.unit,
        .leaf.allowed()
    )]
    Declared {
        /// The group of [`config::ControlParams`] (`pot`, `rates`, ...).
        group: &'static str,
        /// The field's key in its group.
        key: &'static str,
        /// The value.
        value: f64,
        /// The declaration (unit, range, source).
        leaf: &'static sdu_params::Leaf,
    },
    /// Parameters that contradict each other.
    #[error("inconsistent parameters: {what}")]
    Inconsistent {
        /// What is wrong.
        what: &'static str,
    },
}

/// Every declared field of `params`, the group `group` of [`config::ControlParams`], within
/// its declared range.
pub(crate) fn check_declared(
    group: &'static str,
    params: &dyn sdu_params::Params,
) -> Result<(), ConfigError> {
    sdu_params::check_ranges(params).map_err(|e| ConfigError::Declared {
        group,
        key: e.key.segments().last().copied().unwrap_or(""),
        value: e.value,
        leaf: e.leaf,
    })
}

/// `value` within the range declared for `key` in `fields` (the group `group`): for values
/// the runtime structs hold in another shape than the declaration (the damping laws).
pub(crate) fn check_leaf(
    group: &'static str,
    fields: &'static [sdu_params::Field],
    key: &'static str,
    value: f64,
) -> Result<(), ConfigError> {
    let Some((_, _, leaf)) = sdu_params::lookup(fields, key) else {
        return Err(ConfigError::Inconsistent {
            what: "internal: a checked parameter has no declaration",
        });
    };
    if value.is_finite() && leaf.range.contains(value) {
        Ok(())
    } else {
        Err(ConfigError::Declared {
            group,
            key,
            value,
            leaf,
        })
    }
}

/// `Ok` when `value` is finite and in `min..=max`.
pub(crate) fn check_range(
    name: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<(), ConfigError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            name,
            value,
            min,
            max,
        })
    }
}
