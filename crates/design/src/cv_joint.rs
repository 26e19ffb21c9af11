//! CV joint shaft length change (thesis §5.2.3, Table 5.7, App. J).
//!
//! ## `thesis` method (eq. J.1–J.4)
//! `α = 90° − max`, `h = stroke / cos α`, `x = h·cos(max)`, `Δ = h − x`, with the stroke
//! the whole suspension travel (2 × the ±10 mm deviation = 20 mm) and `max` half the 45°
//! a universal joint allows. Geometrically this is a shaft that is level at one end of
//! the travel and reaches the joint limit at the other: `h·sin(max) = stroke`.
//!
//! ## `physical` method
//! The joint is level at mid-travel (static ride height), so it sees only half the stroke
//! either way: `h = (stroke/2)/sin(max)`, `x = h·cos(max)`, `Δ = h − x` — the same joint
//! angle with half the shaft length and half the plunge.

use crate::inputs::DesignInputs;
use crate::report::Report;
use crate::{DesignError, Method};

/// Shaft lengths for `stroke_m` and the joint angle `max_deg` \[m\].
pub fn lengths(stroke_m: f64, max_deg: f64, method: Method) -> (f64, f64, f64) {
    let max = max_deg.to_radians();
    let h = match method {
        Method::Thesis => stroke_m / (core::f64::consts::FRAC_PI_2 - max).cos(),
        Method::Physical => stroke_m / 2.0 / max.sin(),
    };
    let x = h * max.cos();
    (h, x, h - x)
}

/// Half the 45° maximum universal-joint angle (§5.2.3, ref. \[38\]).
pub const MAX_JOINT_ANGLE_DEG: f64 = 22.5;

/// The `cv-joint` report.
pub fn report(inp: &DesignInputs, method: Method) -> Result<Report, DesignError> {
    let dev = inp.deviation_to_absorb_m;
    inp.validate()?;
    let stroke = 2.0 * dev;
    let max = MAX_JOINT_ANGLE_DEG;
    let (h, x, d) = lengths(stroke, max, method);
    let mut r = Report::new(
        "cv-joint",
        method,
        "CV joint shaft (thesis §5.2.3, Table 5.7, App. J)",
    );
    let t = "Table 5.7";
    r.push(
        "stroke",
        "suspension stroke (2 × unit.deviation_to_absorb_m)",
        stroke * 1e3,
        "mm",
        2,
        t,
    )
    .thesis(20.0);
    r.push(
        "max_joint_angle",
        "maximum universal joint angle (half of 45°)",
        max,
        "°",
        2,
        t,
    )
    .thesis(22.50);
    r.push("alpha", "alpha angle 90° − max", 90.0 - max, "°", 2, t)
        .thesis(67.50);
    r.push(
        "rod_length_max",
        "maximum connecting rod length h",
        h * 1e3,
        "mm",
        2,
        t,
    )
    .thesis(52.26);
    r.push(
        "rod_length_min",
        "minimum connecting rod length x",
        x * 1e3,
        "mm",
        2,
        t,
    )
    .thesis(48.28);
    r.push(
        "rod_length_difference",
        "max and min rod length difference",
        d * 1e3,
        "mm",
        2,
        t,
    )
    .thesis(3.98);
    match method {
        Method::Thesis => r.note("Eq. J.1–J.4: the shaft is level at one end of the 20 mm travel and at the joint limit at the other."),
        Method::Physical => r.note("Physical: the shaft is level at mid-travel (the static ride height), so each joint sees ±stroke/2: half the shaft length and half the plunge of the thesis layout for the same joint angle."),
    }
    Ok(r)
}
