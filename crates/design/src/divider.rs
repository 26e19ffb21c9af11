//! Voltage divider feeding the stroke pot from 24 V (thesis §7.3.1, eq. 7.3–7.4).
//!
//! ## `thesis` method
//! `V_o/V_i = R_s/(R_1 + R_s)`, so `R_1 = R_s·V_i/V_o − R_s` = 1.4 kΩ for 24 V → 10 V
//! across the 1 kΩ LP-50FP. The pot then spans exactly the PLC's 0–10 V input.
//!
//! ## `physical` method
//! The same nominal design plus its tolerances: supply (±`supply_tolerance_pct`),
//! resistor (±`resistor_tolerance_pct`) and the pot's total resistance
//! (±`sensor_resistance_tolerance_pct`). The pot voltage at full stroke then ranges
//! `V_i⁺·R_s⁺/(R_1⁻ + R_s⁺)` … `V_i⁻·R_s⁻/(R_1⁺ + R_s⁻)`; nominally it sits exactly at the
//! top of the input range, so any upward tolerance drives the full-stroke reading past it.
//! The calibration `d = 5·V` (eq. 7.2) also shifts with the full-scale voltage.
//!
//! With `design.divider.size_for_worst_case`, R_1 is sized for the worst case instead
//! ([`r1_for_worst_case`]), rounded up to the next E96 value ([`e96_at_least`]): the worst
//! case high then sits just inside the range and the nominal full stroke below it (the
//! pot's calibration `pot.full_scale_v` follows).

use crate::inputs::{DesignInputs, require};
use crate::report::Report;
use crate::{DesignError, Method};

/// Divider results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Divider {
    /// Series resistor \[Ω\].
    pub r1_ohm: f64,
    /// Nominal pot voltage \[V\].
    pub v_out_v: f64,
    /// Worst-case highest pot voltage \[V\].
    pub v_out_max_v: f64,
    /// Worst-case lowest pot voltage \[V\].
    pub v_out_min_v: f64,
    /// Nominal pot dissipation \[W\].
    pub pot_power_w: f64,
    /// Worst-case pot dissipation \[W\].
    pub pot_power_max_w: f64,
}

/// Compute the divider.
pub fn divider(inp: &DesignInputs) -> Result<Divider, DesignError> {
    let d = &inp.divider;
    inp.validate()?;
    require(
        d.supply_v >= d.plc_input_max_v,
        "design.divider.supply_v",
        d.supply_v,
        ">= design.divider.plc_input_max_v (a divider only lowers the voltage)",
    )?;
    let rs = d.sensor_resistance_ohm;
    let ts = d.supply_tolerance_pct / 100.0;
    let tr = d.resistor_tolerance_pct / 100.0;
    let tp = d.sensor_resistance_tolerance_pct / 100.0;
    let r1 = if d.size_for_worst_case {
        e96_at_least(r1_for_worst_case(
            d.supply_v,
            d.plc_input_max_v,
            rs,
            ts,
            tr,
            tp,
        ))
    } else {
        rs * (d.supply_v / d.plc_input_max_v) - rs
    };
    let vo = |vi: f64, r1: f64, rs: f64| vi * rs / (r1 + rs);
    let v_nom = vo(d.supply_v, r1, rs);
    let v_max = vo(d.supply_v * (1.0 + ts), r1 * (1.0 - tr), rs * (1.0 + tp));
    let v_min = vo(d.supply_v * (1.0 - ts), r1 * (1.0 + tr), rs * (1.0 - tp));
    // Highest dissipation: highest voltage on the lowest resistance pot.
    let p_max = {
        let (vi, r1m, rsm) = (d.supply_v * (1.0 + ts), r1 * (1.0 - tr), rs * (1.0 - tp));
        let v = vo(vi, r1m, rsm);
        v * v / rsm
    };
    Ok(Divider {
        r1_ohm: r1,
        v_out_v: v_nom,
        v_out_max_v: v_max,
        v_out_min_v: v_min,
        pot_power_w: v_nom * v_nom / rs,
        pot_power_max_w: p_max,
    })
}

/// The series resistor whose worst case high (supply `+ts`, R_1 `−tr`, pot `+tp`) puts the
/// pot's full stroke exactly at `v_max`: from `V_i⁺·R_s⁺/(R_1⁻ + R_s⁺) = V_max`,
/// `R_1 = R_s·(1 + tp)·(V_i·(1 + ts)/V_max − 1)/(1 − tr)`.
pub fn r1_for_worst_case(supply_v: f64, v_max: f64, rs: f64, ts: f64, tr: f64, tp: f64) -> f64 {
    rs * (1.0 + tp) * (supply_v * (1.0 + ts) / v_max - 1.0) / (1.0 - tr)
}

/// The E96 series (IEC 60063, the 1 % resistor values) per decade.
const E96: [f64; 96] = [
    100., 102., 105., 107., 110., 113., 115., 118., 121., 124., 127., 130., 133., 137., 140., 143.,
    147., 150., 154., 158., 162., 165., 169., 174., 178., 182., 187., 191., 196., 200., 205., 210.,
    215., 221., 226., 232., 237., 243., 249., 255., 261., 267., 274., 280., 287., 294., 301., 309.,
    316., 324., 332., 340., 348., 357., 365., 374., 383., 392., 402., 412., 422., 432., 442., 453.,
    464., 475., 487., 499., 511., 523., 536., 549., 562., 576., 590., 604., 619., 634., 649., 665.,
    681., 698., 715., 732., 750., 768., 787., 806., 825., 845., 866., 887., 909., 931., 953., 976.,
];

/// The smallest E96 value not below `r_ohm` (a larger R_1 only lowers the pot voltage);
/// `r_ohm` itself where it is not positive and finite.
pub fn e96_at_least(r_ohm: f64) -> f64 {
    if !(r_ohm.is_finite() && r_ohm > 0.0) {
        return r_ohm;
    }
    let mut decade = 10f64.powi(r_ohm.log10().floor() as i32 - 2);
    loop {
        for v in E96 {
            // A relative tolerance so that an exact series value is kept.
            if v * decade >= r_ohm * (1.0 - 1e-12) {
                return v * decade;
            }
        }
        decade *= 10.0;
    }
}

/// The `divider` report.
pub fn report(inp: &DesignInputs, method: Method) -> Result<Report, DesignError> {
    let x = divider(inp)?;
    let d = &inp.divider;
    let mut r = Report::new(
        "divider",
        method,
        "Stroke-pot voltage divider (thesis §7.3.1, eq. 7.3–7.4)",
    );
    r.push(
        "supply",
        "supply voltage V_i",
        d.supply_v,
        "V",
        2,
        "eq. 7.4",
    )
    .thesis(24.0);
    r.push(
        "v_out",
        "pot voltage V_o (nominal)",
        x.v_out_v,
        "V",
        2,
        "eq. 7.3",
    )
    .thesis(10.0);
    r.push(
        "sensor_resistance",
        "pot resistance R_sensor",
        d.sensor_resistance_ohm,
        "Ω",
        0,
        "App. S",
    )
    .thesis(1000.0);
    r.push("r1", "series resistor R_1", x.r1_ohm, "Ω", 1, "eq. 7.4")
        .thesis(1400.0);
    r.push(
        "current",
        "divider current",
        d.supply_v / (x.r1_ohm + d.sensor_resistance_ohm) * 1e3,
        "mA",
        2,
        "eq. 7.3",
    );
    r.push(
        "r1_power",
        "R_1 dissipation",
        {
            let i = d.supply_v / (x.r1_ohm + d.sensor_resistance_ohm);
            i * i * x.r1_ohm
        },
        "W",
        3,
        "eq. 7.3",
    );
    r.push(
        "pot_power",
        "pot dissipation (nominal)",
        x.pot_power_w,
        "W",
        3,
        "App. S",
    );
    if method == Method::Physical {
        r.push(
            "v_out_max",
            "pot voltage, worst case high",
            x.v_out_max_v,
            "V",
            3,
            "eq. 7.3",
        )
        .note("supply +, R_1 −, pot +");
        r.push(
            "v_out_min",
            "pot voltage, worst case low",
            x.v_out_min_v,
            "V",
            3,
            "eq. 7.3",
        )
        .note("supply −, R_1 +, pot −");
        r.push(
            "full_scale_error_max",
            "stroke error at full travel from the nominal calibration (worst case high)",
            (x.v_out_max_v / d.plc_input_max_v - 1.0) * inp.unit.pot.travel_m * 1e3,
            "mm",
            2,
            "eq. 7.2",
        )
        .note("the pot reads this much long at full travel when its full-scale voltage is high");
        r.push(
            "pot_power_max",
            "pot dissipation, worst case",
            x.pot_power_max_w,
            "W",
            3,
            "App. S",
        );
        if d.size_for_worst_case {
            r.note("R_1 sized for the worst case (design.divider.size_for_worst_case): R_1 = R_s·(1 + tp)·(V_i·(1 + ts)/V_max − 1)/(1 − tr), rounded up to E96; set pot.full_scale_v to the nominal pot voltage.");
        }
        r.note("Physical: the nominal divider puts the pot's full-stroke voltage exactly at the top of the PLC input; supply, resistor and pot tolerances push it past. A regulated 10 V reference, or a ratiometric reading (the PLC measuring the pot supply too), removes the dependence.");
    } else {
        r.note("Eq. 7.4 as printed: R_1 = R_s·V_i/V_o − R_s.");
    }
    Ok(r)
}
