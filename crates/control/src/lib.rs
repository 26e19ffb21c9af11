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
//! | [`drive`] | mecanum kinematics (ros2_controllers equations; any layout of 3 to 8 wheels: [`drive::MecanumLayout`], not yet used by the vehicle), twist limits, wheel speed PI → VEC200 lines, odometry |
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
    /// A value outside the bounds a rule between values sets (or not finite).
    #[error("{} = {value} is outside {min} ..= {max}", .rule.name())]
    OutOfRange {
        /// The rule, e.g. [`Rule::PotOpenBelow`] (`pot.open_below_v`).
        rule: Rule,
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
        "{}{}{key} = {} [{}] is out of range; allowed: {}",
        .group.name(),
        if .group.name().is_empty() { "" } else { "." },
        sdu_params::Num(*.value),
        .leaf.unit,
        .leaf.allowed()
    )]
    Declared {
        /// The group of [`config::ControlParams`] (or the hardware's values).
        group: Group,
        /// The field's key in its group (its declaration's).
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
        what: Inconsistency,
    },
}

/// Where a declared value of the controller sits: a group of [`config::ControlParams`]
/// (`control.<group>.*`), its top level, or the values it takes from the hardware
/// ([`config::PlantValues`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// The top level of [`config::ControlParams`] (`control.*`).
    Control,
    /// `control.rates`.
    Rates,
    /// `control.pot`.
    Pot,
    /// `control.accel`.
    Accel,
    /// `control.hall`.
    Hall,
    /// `control.damping`.
    Damping,
    /// `control.plunger`.
    Plunger,
    /// `control.levelling`.
    Levelling,
    /// `control.wheel`.
    Wheel,
    /// `control.blink`.
    Blink,
    /// `control.limits`.
    Limits,
    /// A value from the hardware ([`config::PlantValues`]; the configuration names the
    /// unit's key it comes from).
    Plant,
}

impl Group {
    /// The group's key in [`config::ControlParams`] (empty for the top level), `plant` for
    /// the hardware's values.
    pub const fn name(self) -> &'static str {
        match self {
            Group::Control => "",
            Group::Rates => "rates",
            Group::Pot => "pot",
            Group::Accel => "accel",
            Group::Hall => "hall",
            Group::Damping => "damping",
            Group::Plunger => "plunger",
            Group::Levelling => "levelling",
            Group::Wheel => "wheel",
            Group::Blink => "blink",
            Group::Limits => "limits",
            Group::Plant => "plant",
        }
    }
}

/// A rule of the controller between its values: the bounds of one value set by others (or
/// by what the controller's models can hold).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// The pot's open-circuit threshold in `0 ..= short_above_v`.
    PotOpenBelow,
    /// The orifice radius in `1e-5 ..= piston_radius_m`.
    OrificeRadius,
    /// The plunger's travel in steps (travel / lead × steps per rev) in `1 ..= 60000`.
    PlungerTravelSteps,
    /// The fail-safe opening in `min_area_fraction ..= 1`.
    FailSafeOpening,
    /// The levelling settle band in `0 ..= deadband_m`.
    LevellingSettleBand,
    /// The levelling minimum on-time in `0 ..= max_on_s`.
    LevellingMinOn,
    /// The passive law's opening in `min_area_fraction ..= 1`.
    LawOpening,
    /// The continuous skyhook's minimum in `0 ..= max_n_s_per_m`.
    LawMinDamping,
    /// An on-off law's low state in `0 ..= high_n_s_per_m`.
    LawLowDamping,
    /// The acceleration limit (max speed / accel time) in `1e-3 ..= 10` m/s².
    LimitsAccel,
    /// The degraded speed in `0 ..= max_speed_m_s`.
    LimitsDegradedSpeed,
}

impl Rule {
    /// Every rule.
    pub const ALL: [Rule; 11] = [
        Rule::PotOpenBelow,
        Rule::OrificeRadius,
        Rule::PlungerTravelSteps,
        Rule::FailSafeOpening,
        Rule::LevellingSettleBand,
        Rule::LevellingMinOn,
        Rule::LawOpening,
        Rule::LawMinDamping,
        Rule::LawLowDamping,
        Rule::LimitsAccel,
        Rule::LimitsDegradedSpeed,
    ];

    /// The bound parameter's name as messages print it (`pot.open_below_v`).
    pub const fn name(self) -> &'static str {
        match self {
            Rule::PotOpenBelow => "pot.open_below_v",
            Rule::OrificeRadius => "orifice.orifice_radius_m",
            Rule::PlungerTravelSteps => "plunger.travel_steps",
            Rule::FailSafeOpening => "fail_safe_opening",
            Rule::LevellingSettleBand => "levelling.settle_band_m",
            Rule::LevellingMinOn => "levelling.min_on_s",
            Rule::LawOpening => "law.opening",
            Rule::LawMinDamping => "law.min_n_s_per_m",
            Rule::LawLowDamping => "law.low_n_s_per_m",
            Rule::LimitsAccel => "limits.accel_m_s2",
            Rule::LimitsDegradedSpeed => "limits.degraded_speed_m_s",
        }
    }
}

/// Parameters that contradict each other as a whole.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Inconsistency {
    /// A unit runs at other rates than the vehicle.
    #[error("every unit's rates must equal the vehicle's rates")]
    UnitRates,
}

/// Every declared field of `params`, the group `group` of [`config::ControlParams`], within
/// its declared range.
pub(crate) fn check_declared(
    group: Group,
    params: &dyn sdu_params::Params,
) -> Result<(), ConfigError> {
    sdu_params::check_ranges(params).map_err(|e| ConfigError::Declared {
        group,
        key: e.key.segments().last().copied().unwrap_or(""),
        value: e.value,
        leaf: e.leaf,
    })
}

/// `value` within the range declared for `key` (in the group `group`): for values the
/// runtime structs hold in another shape than the declaration (the damping laws).
pub(crate) fn check_leaf(
    group: Group,
    key: sdu_params::Key,
    value: f64,
) -> Result<(), ConfigError> {
    let leaf = key.leaf();
    if value.is_finite() && leaf.range.contains(value) {
        Ok(())
    } else {
        Err(ConfigError::Declared {
            group,
            key: key.field().key,
            value,
            leaf,
        })
    }
}

/// `Ok` when `value` is finite and in `min..=max`.
pub(crate) fn check_range(rule: Rule, value: f64, min: f64, max: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            rule,
            value,
            min,
            max,
        })
    }
}
