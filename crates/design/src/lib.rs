//! Design tools of the SDU suspension-drive unit: every sizing calculation of the thesis
//! (§5, §6, §7.2, §7.3; App. I, J, K, M, P, Q, R), parameterised and reproduced; the rating
//! checks the thesis missed; and orifice sizing from the physical oleo model. (The
//! design-space sweep, which used to live here, is `sdu-study`: a study is not a sizing
//! calculation, and it evaluates the simulation and the SIL, which this crate knows nothing of.)
//!
//! Each calculation takes [`DesignInputs`] (built from the unit configuration by
//! `sdu_config::Config::design_inputs`) and, where it needs tables, [`data::DesignData`] (motor list,
//! motor table, merit tables: editable TOML files, embedded by default), and returns a
//! [`Report`]: rows (key, value, unit, thesis reference, the printed thesis value beside
//! ours) and checks (demand vs capacity, PASS/FAIL, margin).
//!
//! Two methods ([`Method`]):
//! - `thesis` reproduces the published numbers, including the thesis's simplifications,
//!   misprints it computed with, and its habit of passing values between calculations
//!   rounded to the printed two decimals (Table 5.6 multiplies the rounded 130.67 rpm);
//! - `physical` (default) is what we believe: idle mecanum wheels roll, load transfer,
//!   gearbox efficiency, the lead-screw formula with the right sign, and so on. Each
//!   module's docs say what differs.
//!
//! Calculations ([`Calc`]): `drive`, `gearbox`, `pairing`, `cv-joint`, `hydraulic`,
//! `bearings`, `stepper`, `divider`, `merit`, `checks`, `orifice`.
//!
//! Units: SI inside; rows are reported in the engineering units the thesis prints (rpm,
//! mm, bar, l/min, cc), each labelled.

pub mod bearings;
pub mod checks;
pub mod cv_joint;
pub mod data;
pub mod divider;
pub mod drive;
pub mod duty;
pub mod gearbox;
pub mod hydraulic;
pub mod inputs;
pub mod merit;
pub mod orifice;
pub mod report;
pub mod stepper;

pub use data::DesignData;
pub use inputs::DesignInputs;
pub use report::{Check, Report, Row, SourceKind, Status, Value, rating_checks};

use serde::Serialize;

/// Calculation method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// As published.
    Thesis,
    /// Corrected physics (default).
    #[default]
    Physical,
}

impl Method {
    /// `thesis` or `physical`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Thesis => "thesis",
            Method::Physical => "physical",
        }
    }
}

impl core::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "thesis" => Ok(Method::Thesis),
            "physical" => Ok(Method::Physical),
            _ => Err(format!("unknown method `{s}`; allowed: thesis, physical")),
        }
    }
}

/// A design calculation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Calc {
    /// Drive requirements, Tables 5.2–5.5.
    Drive,
    /// Motor speed/torque per standard ratio, Table 5.6.
    Gearbox,
    /// Motor–gearbox pairing, Tables 7.4/7.5.
    Pairing,
    /// CV joint shaft, Table 5.7.
    CvJoint,
    /// Hydraulic coupling, Table 5.8.
    Hydraulic,
    /// Wheel-shaft bearing reactions, Table 7.2.
    Bearings,
    /// Plunger stepper torque, App. M.
    Stepper,
    /// Pot voltage divider, eq. 7.3/7.4.
    Divider,
    /// Order-of-merit tables 6.1–6.4.
    Merit,
    /// Component ratings against demands.
    Checks,
    /// Orifice sizing for a damping-ratio band.
    Orifice,
}

impl Calc {
    /// Every calculation, in document order.
    pub const ALL: [Calc; 11] = [
        Calc::Drive,
        Calc::Gearbox,
        Calc::Pairing,
        Calc::CvJoint,
        Calc::Hydraulic,
        Calc::Bearings,
        Calc::Stepper,
        Calc::Divider,
        Calc::Merit,
        Calc::Orifice,
        Calc::Checks,
    ];
    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Calc::Drive => "drive",
            Calc::Gearbox => "gearbox",
            Calc::Pairing => "pairing",
            Calc::CvJoint => "cv-joint",
            Calc::Hydraulic => "hydraulic",
            Calc::Bearings => "bearings",
            Calc::Stepper => "stepper",
            Calc::Divider => "divider",
            Calc::Merit => "merit",
            Calc::Checks => "checks",
            Calc::Orifice => "orifice",
        }
    }
}

impl core::str::FromStr for Calc {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let t = s.trim().to_ascii_lowercase().replace('_', "-");
        Calc::ALL
            .iter()
            .copied()
            .find(|c| c.name() == t)
            .ok_or_else(|| {
                format!(
                    "unknown calculation `{s}`; allowed: {}, all",
                    Calc::ALL.map(Calc::name).join(", ")
                )
            })
    }
}

/// A calculation that cannot be done from its inputs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// An input outside what the calculation accepts.
    #[error("`{key}` = {value} is not allowed here; allowed: {allowed}")]
    Invalid {
        /// The configuration key (or option) the value comes from (a typed key's path
        /// where there is one: `DesignInputs::KEYS…`).
        key: String,
        /// The value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// An input outside the range declared for its key (`sdu-params`): the same range the
    /// configuration loader applies.
    #[error("`{key}` = {} [{unit}] is not allowed; allowed: {allowed}", sdu_params::Num(*.value))]
    OutOfRange {
        /// The configuration key.
        key: String,
        /// The value.
        value: f64,
        /// Unit.
        unit: &'static str,
        /// The declared range.
        allowed: String,
    },
    /// A data file that cannot be used.
    #[error("{file}: {message}")]
    Data {
        /// File name.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// Values computed outside this crate that some calculations use.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct External {
    /// Peak gas (valve-side) pressure of the oleo strut over the thesis bump, gauge \[Pa\],
    /// from a physical-form simulation (`sdu_assessment::design` runs it for `checks`).
    pub strut_peak_gas_pressure_gauge_pa: Option<f64>,
    /// Peak oil (load-chamber) pressure from the same run, gauge \[Pa\].
    pub strut_peak_oil_pressure_gauge_pa: Option<f64>,
}

/// Run one calculation.
pub fn run(
    calc: Calc,
    method: Method,
    inp: &DesignInputs,
    data: &DesignData,
    ext: &External,
) -> Result<Report, DesignError> {
    inp.validate()?;
    match calc {
        Calc::Drive => drive::report(inp, method),
        Calc::Gearbox => gearbox::report(inp, data, method),
        Calc::Pairing => gearbox::pairing_report(inp, data, method),
        Calc::CvJoint => cv_joint::report(inp, method),
        Calc::Hydraulic => hydraulic::report(inp, method),
        Calc::Bearings => bearings::report(inp, method),
        Calc::Stepper => stepper::report(inp, method, ext),
        Calc::Divider => divider::report(inp, method),
        Calc::Merit => merit::report(&data.merit, method),
        Calc::Checks => checks::report(inp, data, method, ext),
        Calc::Orifice => orifice::report(inp, method),
    }
}

/// Round to two decimals, as the thesis passed values between its calculations.
pub(crate) fn r2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// A stable snake_case key from a name (`ETH 2.4/4.5/23-04` → `eth_2_4_4_5_23_04`).
pub fn slug(name: &str) -> String {
    let mut out = String::new();
    let mut sep = false;
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            if sep && !out.is_empty() {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
            sep = false;
        } else {
            sep = true;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for c in Calc::ALL {
            assert_eq!(c.name().parse::<Calc>(), Ok(c));
        }
        assert!("cv_joint".parse::<Calc>().is_ok());
        let e = "nonsense".parse::<Calc>().expect_err("unknown");
        assert!(e.contains("allowed") && e.contains("drive"), "{e}");
        assert_eq!("thesis".parse::<Method>(), Ok(Method::Thesis));
        assert!("x".parse::<Method>().is_err());
    }

    #[test]
    fn slugs() {
        assert_eq!(slug("ETH 2.4/4.5/23-04"), "eth_2_4_4_5_23_04");
        assert_eq!(slug("Gearbox: Solid Shaft"), "gearbox_solid_shaft");
        assert_eq!(slug("DC48-3-28"), "dc48_3_28");
    }

    #[test]
    fn thesis_rounding() {
        assert_eq!(r2(130.674_4), 130.67);
        assert_eq!(r2(146.912_4), 146.91);
    }
}
