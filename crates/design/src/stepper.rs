//! Torque the orifice-plunger stepper must deliver (thesis §7.2.1, App. M, App. N).
//!
//! ## `thesis` method (eq. M.1–M.14)
//! Load `ΣF = F_D + m_motor·g + m_plunger·g` with the drag `F_D = C_D·½·ρ·v²·A` of the
//! 24 mm head (C_D = 1.1, v = 3 m/s, the relative velocity of Fig. 4.29 taken as the fluid
//! velocity); lead-screw torque to raise it, eq. M.10 **as printed**
//! `T = ΣF·d_m/2·(l + π·f·d_m)/(π·d_m + f·l)`, then "inflated" by the 42 % screw
//! efficiency: `T·(1 + 0.42)` = 0.010 N·m.
//!
//! ## `physical` method
//! - Shigley's raising torque has `π·d_m − f·l` in the denominator (the printed `+` is the
//!   lowering formula's sign pattern); it already contains the thread friction, so no
//!   further efficiency factor (dividing by an efficiency would double-count friction).
//! - The plunger rod passes the floating piston into the gas chamber; the gas pressure
//!   acting on the rod area loads the screw too (App. M omits it). We use the peak gas
//!   pressure of a bump simulation when the caller has one, else the static pressure
//!   `m·g/A_outer` (the load sits on the outer bore, SPEC §2.4; `sdu_model::strut::OleoAreas`).
//! - The same load model the twin uses (`sdu_model::plunger::PlungerParams`).

use crate::inputs::{DesignInputs, positive};
use crate::report::Report;
use crate::{DesignError, External, Method, r2};
use core::f64::consts::PI;
use sdu_model::strut::OleoAreas;

/// Stepper demand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepperDemand {
    /// Axial plunger load \[N\].
    pub load_n: f64,
    /// Motor torque the method asks for [N·m].
    pub torque_n_m: f64,
    /// Gas pressure on the rod (physical), gauge \[Pa\].
    pub gas_pressure_gauge_pa: f64,
}

/// Compute the demand.
pub fn demand(
    inp: &DesignInputs,
    method: Method,
    ext: &External,
) -> Result<StepperDemand, DesignError> {
    let p = &inp.unit.plunger;
    inp.validate()?;
    let rho = inp.unit.oil.density_kg_m3;
    let g = inp.unit.gravity_m_s2;
    let v = inp.stepper.fluid_velocity_m_s;
    let dm = p.screw_major_diameter_m - p.lead_m / 2.0;
    positive("plunger.screw_major_diameter_m - lead/2", dm)?;
    Ok(match method {
        Method::Thesis => {
            let a = PI * p.head_diameter_m * p.head_diameter_m / 4.0;
            let fd = p.drag_coefficient * 0.5 * rho * v * v * a;
            let sum = r2(fd) + r2(p.motor_mass_kg * g) + r2(p.plunger_mass_kg * g);
            let (l, f) = (p.lead_m, p.screw_friction);
            let t = sum * dm / 2.0 * (l + PI * f * dm) / (PI * dm + f * l);
            StepperDemand {
                load_n: sum,
                torque_n_m: t * (1.0 + inp.stepper.thesis_efficiency_factor),
                gas_pressure_gauge_pa: 0.0,
            }
        }
        Method::Physical => {
            let p_gas = ext.strut_peak_gas_pressure_gauge_pa.unwrap_or(
                OleoAreas::of(&inp.unit.oleo).static_gauge_pa(inp.unit.sprung_mass_kg * g),
            );
            let load = p.load_n(v, p_gas, rho, g);
            StepperDemand {
                load_n: load,
                torque_n_m: p.screw_torque_n_m(load),
                gas_pressure_gauge_pa: p_gas,
            }
        }
    })
}

/// The `stepper` report.
pub fn report(inp: &DesignInputs, method: Method, ext: &External) -> Result<Report, DesignError> {
    let d = demand(inp, method, ext)?;
    let p = &inp.unit.plunger;
    let rho = inp.unit.oil.density_kg_m3;
    let g = inp.unit.gravity_m_s2;
    let v = inp.stepper.fluid_velocity_m_s;
    let a = PI * p.head_diameter_m * p.head_diameter_m / 4.0;
    let fd = p.drag_coefficient * 0.5 * rho * v * v * a;
    let dm = p.screw_major_diameter_m - p.lead_m / 2.0;
    let mut r = Report::new(
        "stepper",
        method,
        "Orifice-plunger stepper torque (thesis App. M)",
    );
    let t = "App. M";
    r.push(
        "head_area",
        "plunger head frontal area A",
        a,
        "m²",
        7,
        "eq. M.5",
    )
    .thesis(4.52e-4);
    r.push("drag", "drag force F_D", fd, "N", 2, "eq. M.6")
        .thesis(1.94);
    r.push(
        "motor_weight",
        "stepper motor weight",
        p.motor_mass_kg * g,
        "N",
        2,
        "eq. M.7",
    )
    .thesis(0.84);
    r.push(
        "plunger_weight",
        "orifice plunger weight",
        p.plunger_mass_kg * g,
        "N",
        2,
        "eq. M.8",
    )
    .thesis(1.18);
    if method == Method::Physical {
        let a_rod = PI * p.rod_diameter_m * p.rod_diameter_m / 4.0;
        r.push(
            "gas_pressure",
            "gas pressure on the plunger rod (gauge)",
            d.gas_pressure_gauge_pa / 1e5,
            "bar",
            2,
            t,
        )
        .note(if ext.strut_peak_gas_pressure_gauge_pa.is_some() {
            "peak gas pressure of the physical bump simulation"
        } else {
            "static m·g/A_outer (no simulation given)"
        });
        r.push(
            "rod_pressure_force",
            "gas pressure × rod area",
            d.gas_pressure_gauge_pa.max(0.0) * a_rod,
            "N",
            2,
            t,
        )
        .note("not in App. M");
    }
    r.push(
        "total_force",
        "sum of forces ΣF_z",
        d.load_n,
        "N",
        2,
        "eq. M.9",
    )
    .thesis(3.96);
    r.push(
        "mean_diameter",
        "lead screw mean diameter d_m",
        dm * 1e3,
        "mm",
        2,
        "eq. M.11",
    )
    .thesis(9.0);
    r.push("lead", "lead l", p.lead_m * 1e3, "mm", 2, "eq. M.12")
        .thesis(2.0);
    let t_screw = match method {
        Method::Thesis => d.torque_n_m / (1.0 + inp.stepper.thesis_efficiency_factor),
        Method::Physical => d.torque_n_m,
    };
    r.push(
        "screw_torque",
        "lead-screw torque to raise the load",
        t_screw,
        "N·m",
        5,
        "eq. M.13",
    )
    .thesis(7.32e-3);
    r.push(
        "motor_torque",
        "required stepper torque",
        d.torque_n_m,
        "N·m",
        3,
        "eq. M.14",
    )
    .thesis(0.010);
    r.push(
        "holding_torque",
        "SS2421 holding torque",
        p.holding_torque_n_m,
        "N·m",
        3,
        "App. N",
    )
    .thesis(0.083);
    if method == Method::Physical {
        r.push(
            "pull_out_at_max_rate",
            "pull-out torque at the pulse-rate limit",
            p.pull_out_torque_n_m(p.max_rate_steps_per_s),
            "N·m",
            4,
            "App. N",
        )
        .note("linear pull-out model, zero at stepper.pull_out_zero_rate_steps_per_s (assumed)");
        r.push(
            "max_rate_against_load",
            "highest step rate against this load",
            p.max_rate_against_n(d.load_n),
            "steps/s",
            0,
            "App. N",
        );
    }
    match method {
        Method::Thesis => r.note("Eq. M.10 as printed (+ f·l in the denominator) and the 1.42 'efficiency' multiplier of eq. M.14."),
        Method::Physical => r.note("Shigley's raising torque (π·d_m − f·l in the denominator, friction included, no extra factor) and the gas pressure on the plunger rod."),
    }
    Ok(r)
}
