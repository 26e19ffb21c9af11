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
//! case high then sits just inside the range — and inside the controller's plausibility
//! window: the short threshold `control.pot.short_above_v` (9.75 V, SPEC §4.5) less
//! `window_margin_v` — and the nominal full stroke below it (the pot's calibration
//! `pot.full_scale_v` follows). At the thesis's nominal 10 V the pot at its end stop reads
//! above the short threshold already.
//!
//! ## Live zero
//! With the pot's foot at 0 V a fully extended strut reads below the controller's open
//! threshold (`control.pot.open_below_v`, 0.25 V): the wire-break fault and full
//! extension cannot be told apart. `design.divider.live_zero` puts a resistor R_2 below
//! the pot and sizes R_1 and R_2 together so that the worst case low at zero stroke
//! (supply −, R_1 +, pot +, R_2 −) stays above the open threshold plus the margin and the
//! worst case high at full stroke below the short threshold less it ([`r2_for_worst_case`],
//! [`r1_for_worst_case_with`]). The rating checks `pot.open_threshold_worst_case` and
//! `pot.short_threshold_worst_case` judge any divider against the window.

use crate::inputs::{DesignInputs, DividerInputs, require};
use crate::report::Report;
use crate::{DesignError, Method};

/// Divider results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Divider {
    /// Series resistor above the pot \[Ω\].
    pub r1_ohm: f64,
    /// Resistor below the pot, the live zero (0: none) \[Ω\].
    pub r2_ohm: f64,
    /// Nominal pot voltage at full stroke \[V\].
    pub v_out_v: f64,
    /// Worst-case highest pot voltage at full stroke \[V\].
    pub v_out_max_v: f64,
    /// Worst-case lowest pot voltage at full stroke \[V\].
    pub v_out_min_v: f64,
    /// Nominal pot voltage at zero stroke (the foot of the pot) \[V\].
    pub v_zero_v: f64,
    /// Worst-case lowest pot voltage at zero stroke \[V\].
    pub v_zero_min_v: f64,
    /// Nominal pot dissipation \[W\].
    pub pot_power_w: f64,
    /// Worst-case pot dissipation \[W\].
    pub pot_power_max_w: f64,
}

impl Divider {
    /// The nominal stroke per volt the controller's calibration must use,
    /// `control.pot.stroke_per_volt_m_per_v` (eq. 7.2 with this divider's span).
    pub fn stroke_per_volt_m_per_v(&self, travel_m: f64) -> f64 {
        travel_m / (self.v_out_v - self.v_zero_v)
    }
}

/// The supply, the three resistors and the pot's tolerances, as fractions.
#[derive(Clone, Copy)]
struct Chain {
    vi: f64,
    rs: f64,
    ts: f64,
    tr: f64,
    tp: f64,
}

impl Chain {
    /// The wiper's voltage at full stroke: `V_i·(R_s + R_2)/(R_1 + R_s + R_2)`.
    fn full(vi: f64, r1: f64, rs: f64, r2: f64) -> f64 {
        vi * (rs + r2) / (r1 + rs + r2)
    }
    /// The wiper's voltage at zero stroke: `V_i·R_2/(R_1 + R_s + R_2)`.
    fn zero(vi: f64, r1: f64, rs: f64, r2: f64) -> f64 {
        vi * r2 / (r1 + rs + r2)
    }
    /// Full stroke, worst case high: supply +, R_1 −, pot +, R_2 + (each raises it).
    fn full_max(&self, r1: f64, r2: f64) -> f64 {
        Self::full(
            self.vi * (1.0 + self.ts),
            r1 * (1.0 - self.tr),
            self.rs * (1.0 + self.tp),
            r2 * (1.0 + self.tr),
        )
    }
    /// Zero stroke, worst case low: supply −, R_1 +, pot +, R_2 − (each lowers it).
    fn zero_min(&self, r1: f64, r2: f64) -> f64 {
        Self::zero(
            self.vi * (1.0 - self.ts),
            r1 * (1.0 + self.tr),
            self.rs * (1.0 + self.tp),
            r2 * (1.0 - self.tr),
        )
    }
}

/// Compute the divider.
pub fn divider(inp: &DesignInputs) -> Result<Divider, DesignError> {
    let d = &inp.divider;
    inp.validate()?;
    require(
        d.supply_v >= d.plc_input_max_v,
        DesignInputs::KEYS.divider.supply_v,
        d.supply_v,
        ">= design.divider.plc_input_max_v (a divider only lowers the voltage)",
    )?;
    require(
        !d.live_zero || d.size_for_worst_case,
        DesignInputs::KEYS.divider.live_zero,
        1.0,
        "false unless design.divider.size_for_worst_case is true (R_2 is sized for the worst case)",
    )?;
    let rs = d.sensor_resistance_ohm;
    let ts = d.supply_tolerance_pct / 100.0;
    let tr = d.resistor_tolerance_pct / 100.0;
    let tp = d.sensor_resistance_tolerance_pct / 100.0;
    let chain = Chain {
        vi: d.supply_v,
        rs,
        ts,
        tr,
        tp,
    };
    let (r1, r2) = if d.size_for_worst_case {
        size_for_worst_case(d, chain)?
    } else {
        (rs * (d.supply_v / d.plc_input_max_v) - rs, 0.0)
    };
    let v_nom = Chain::full(d.supply_v, r1, rs, r2);
    let v_max = chain.full_max(r1, r2);
    let v_min = Chain::full(
        d.supply_v * (1.0 - ts),
        r1 * (1.0 + tr),
        rs * (1.0 - tp),
        r2 * (1.0 - tr),
    );
    // The voltage across the pot's track: `V_i·R_s/(R_1 + R_s + R_2)`.
    let across = |vi: f64, r1: f64, rs: f64, r2: f64| vi * rs / (r1 + rs + r2);
    let v_across = across(d.supply_v, r1, rs, r2);
    // Highest dissipation: highest supply, lowest resistors beside the pot, and the pot's
    // resistance where `P = V_i²·R_s/(R_o + R_s)²` (R_o = R_1 + R_2) peaks on its tolerance
    // band: it rises with R_s while R_s < R_o, so at R_s = R_o clamped to the band.
    let p_max = {
        let others = r1 * (1.0 - tr) + r2 * (1.0 - tr);
        let rsp = others.clamp(rs * (1.0 - tp), rs * (1.0 + tp));
        let v = across(
            d.supply_v * (1.0 + ts),
            r1 * (1.0 - tr),
            rsp,
            r2 * (1.0 - tr),
        );
        v * v / rsp
    };
    Ok(Divider {
        r1_ohm: r1,
        r2_ohm: r2,
        v_out_v: v_nom,
        v_out_max_v: v_max,
        v_out_min_v: v_min,
        v_zero_v: Chain::zero(d.supply_v, r1, rs, r2),
        v_zero_min_v: chain.zero_min(r1, r2),
        pot_power_w: v_across * v_across / rs,
        pot_power_max_w: p_max,
    })
}

/// R_1 (and, with the live zero, R_2) for the worst case, each an E96 value: the worst
/// case high at full stroke at most the PLC's range and the controller's short threshold
/// less the margin; with the live zero the worst case low at zero stroke at least the
/// open threshold plus the margin.
fn size_for_worst_case(d: &DividerInputs, c: Chain) -> Result<(f64, f64), DesignError> {
    let v_high = d
        .plc_input_max_v
        .min(d.controller_short_above_v - d.window_margin_v);
    require(
        v_high > 0.0 && v_high < c.vi * (1.0 + c.ts),
        DesignInputs::KEYS.divider.window_margin_v,
        d.window_margin_v,
        "below control.pot.short_above_v, and the window below the supply",
    )?;
    if !d.live_zero {
        let r1 = e96_at_least(r1_for_worst_case(c.vi, v_high, c.rs, c.ts, c.tr, c.tp));
        return Ok((r1, 0.0));
    }
    let v_low = d.controller_open_below_v + d.window_margin_v;
    let r2 = r2_for_worst_case(c.vi, v_high, v_low, c.rs, c.ts, c.tr, c.tp);
    require(
        r2.is_finite() && r2 > 0.0,
        DesignInputs::KEYS.divider.window_margin_v,
        d.window_margin_v,
        "a window (control.pot.open_below_v + margin … short_above_v − margin) that the supply's and resistors' tolerances fit in",
    )?;
    // Rounded up, R_2 raises both ends; R_1 rounded up then lowers both. Where the
    // rounding of R_1 pulls the low end below its bound, the next R_2 is taken.
    let mut r2 = e96_at_least(r2);
    for _ in 0..E96.len() {
        let r1 = e96_at_least(r1_for_worst_case_with(
            c.vi, v_high, c.rs, r2, c.ts, c.tr, c.tp,
        ));
        if c.zero_min(r1, r2) >= v_low {
            return Ok((r1, r2));
        }
        // The next E96 value (the series steps by ≥ 1.7 %).
        r2 = e96_at_least(r2 * 1.001);
    }
    Err(DesignError::Invalid {
        key: DesignInputs::KEYS.divider.window_margin_v.to_string(),
        value: d.window_margin_v,
        allowed: "a window that E96 resistors can meet",
    })
}

/// The series resistor whose worst case high (supply `+ts`, R_1 `−tr`, pot `+tp`) puts the
/// pot's full stroke exactly at `v_max`: from `V_i⁺·R_s⁺/(R_1⁻ + R_s⁺) = V_max`,
/// `R_1 = R_s·(1 + tp)·(V_i·(1 + ts)/V_max − 1)/(1 − tr)`.
pub fn r1_for_worst_case(supply_v: f64, v_max: f64, rs: f64, ts: f64, tr: f64, tp: f64) -> f64 {
    rs * (1.0 + tp) * (supply_v * (1.0 + ts) / v_max - 1.0) / (1.0 - tr)
}

/// [`r1_for_worst_case`] with a resistor `r2` below the pot: from
/// `V_i⁺·(R_s⁺ + R_2⁺)/(R_1⁻ + R_s⁺ + R_2⁺) = V_max`,
/// `R_1 = (V_i·(1 + ts)/V_max − 1)·(R_s·(1 + tp) + R_2·(1 + tr))/(1 − tr)`.
pub fn r1_for_worst_case_with(
    supply_v: f64,
    v_max: f64,
    rs: f64,
    r2: f64,
    ts: f64,
    tr: f64,
    tp: f64,
) -> f64 {
    (supply_v * (1.0 + ts) / v_max - 1.0) * (rs * (1.0 + tp) + r2 * (1.0 + tr)) / (1.0 - tr)
}

/// The resistor below the pot whose worst case low at zero stroke (supply `−ts`, R_1 `+tr`,
/// pot `+tp`, R_2 `−tr`) is exactly `v_min` while R_1 ([`r1_for_worst_case_with`]) holds
/// the worst case high at `v_max`. With `k = (V_i·(1 + ts)/V_max − 1)/(1 − tr)` (so
/// `R_1 = k·(R_s⁺ + R_2⁺)`), `V_i⁻·R_2⁻ = V_min·(R_1⁺ + R_s⁺ + R_2⁻)` is linear in R_2:
/// `R_2 = V_min·R_s⁺·(1 + k·(1 + tr)) / ((1 − tr)·(V_i⁻ − V_min) − V_min·k·(1 + tr)²)`.
/// Not positive where no divider holds both ends (the window is too narrow for the
/// tolerances).
pub fn r2_for_worst_case(
    supply_v: f64,
    v_max: f64,
    v_min: f64,
    rs: f64,
    ts: f64,
    tr: f64,
    tp: f64,
) -> f64 {
    let k = (supply_v * (1.0 + ts) / v_max - 1.0) / (1.0 - tr);
    let rsp = rs * (1.0 + tp);
    let den = (1.0 - tr) * (supply_v * (1.0 - ts) - v_min) - v_min * k * (1.0 + tr).powi(2);
    v_min * rsp * (1.0 + k * (1.0 + tr)) / den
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
    // So small or large a value that its decade is not a normal number: no series value.
    if !(decade.is_normal() && (decade * 1e3).is_finite()) {
        return r_ohm;
    }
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
    if d.live_zero {
        r.push(
            "r2",
            "resistor below the pot R_2 (live zero)",
            x.r2_ohm,
            "Ω",
            1,
            "SPEC §4.5",
        );
        r.push(
            "v_zero",
            "pot voltage at zero stroke (nominal): control.pot.zero_stroke_v",
            x.v_zero_v,
            "V",
            4,
            "eq. 7.3",
        );
    }
    r.push(
        "current",
        "divider current",
        d.supply_v / (x.r1_ohm + d.sensor_resistance_ohm + x.r2_ohm) * 1e3,
        "mA",
        2,
        "eq. 7.3",
    );
    r.push(
        "r1_power",
        "R_1 dissipation",
        {
            let i = d.supply_v / (x.r1_ohm + d.sensor_resistance_ohm + x.r2_ohm);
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
        .note(if d.live_zero {
            "supply +, R_1 −, pot +, R_2 +"
        } else {
            "supply +, R_1 −, pot +"
        });
        r.push(
            "v_out_min",
            "pot voltage, worst case low",
            x.v_out_min_v,
            "V",
            3,
            "eq. 7.3",
        )
        .note(if d.live_zero {
            "supply −, R_1 +, pot −, R_2 −"
        } else {
            "supply −, R_1 +, pot −"
        });
        if d.live_zero {
            r.push(
                "v_zero_min",
                "pot voltage at zero stroke, worst case low",
                x.v_zero_min_v,
                "V",
                4,
                "eq. 7.3",
            )
            .note("supply −, R_1 +, pot +, R_2 −");
        }
        r.push(
            "full_scale_error_max",
            "stroke error at full travel from the nominal calibration (worst case high)",
            if d.size_for_worst_case {
                // Calibrated on the nominal span (`stroke_per_volt` below).
                ((x.v_out_max_v - x.v_zero_v) / (x.v_out_v - x.v_zero_v) - 1.0)
                    * inp.unit.pot.travel_m
                    * 1e3
            } else {
                // Eq. 7.2's calibration: the travel over the PLC's range.
                (x.v_out_max_v / d.plc_input_max_v - 1.0) * inp.unit.pot.travel_m * 1e3
            },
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
            r.push(
                "span",
                "pot span, zero to full stroke (nominal): pot.full_scale_v",
                x.v_out_v - x.v_zero_v,
                "V",
                4,
                "eq. 7.3",
            );
            r.push(
                "stroke_per_volt",
                "controller calibration: control.pot.stroke_per_volt_m_per_v",
                x.stroke_per_volt_m_per_v(inp.unit.pot.travel_m) * 1e3,
                "mm/V",
                4,
                "eq. 7.2",
            )
            .note("pot.travel_m over the nominal span; pot.full_scale_v is the span");
            r.note("R_1 sized for the worst case (design.divider.size_for_worst_case): R_1 = R_s·(1 + tp)·(V_i·(1 + ts)/V_max − 1)/(1 − tr), rounded up to E96, with V_max the PLC's range or the controller's short threshold less the window margin, whichever is lower; set pot.full_scale_v to the nominal span and control.pot.stroke_per_volt_m_per_v to the calibration above.");
        }
        if d.live_zero {
            r.note("Live zero (design.divider.live_zero): R_2 below the pot lifts the zero-stroke reading so that its worst case low stays above the controller's open threshold plus the margin, and a broken wire (0 V) reads apart from a fully extended strut; set control.pot.zero_stroke_v and plant.pot.zero_stroke_v to the nominal zero-stroke voltage.");
        }
        r.note("Physical: the nominal divider puts the pot's full-stroke voltage exactly at the top of the PLC input; supply, resistor and pot tolerances push it past. A regulated 10 V reference, or a ratiometric reading (the PLC measuring the pot supply too), removes the dependence.");
    } else {
        r.note("Eq. 7.4 as printed: R_1 = R_s·V_i/V_o − R_s.");
    }
    Ok(r)
}
