//! Orifice sizing for a target damping-ratio band (SPEC §2.4, §3), from the physical oleo
//! model (`sdu_model::strut::OleoPhysical`: quadratic orifice law with Cd, laminar term,
//! polytropic gas on absolute pressure). The thesis has no sizing; its 5 mm orifice
//! (Table 4.7) is evaluated against the same band.
//!
//! Definitions (the same for both methods — this calculation has only a physical form):
//! - Areas from the hardware (SPEC §2.4, `sdu_model::strut::OleoAreas`, the twin's): the
//!   piston A_p = A_outer = π·`outer_radius_m`² carries the load and displaces the oil, the
//!   gas sits under the floating piston A_inner = π·`inner_radius_m`².
//! - Gas-spring rate at the static point `k = A_p·dp_gas/ds` (numerically from the model;
//!   `n·p_abs·A_outer²/(A_inner·l)`); sprung mass `m` = `unit.sprung_mass_kg`; motion ratio
//!   `MR` = `unit.motion_ratio`; body mode on that spring `√(k/m)/(2π)`.
//! - Orifice force at stroke velocity `v`: `F(v) = Δp(v)·A_p = K·v·|v| + c_lam·v` with
//!   `Q = A_p·v`, `K = ρ·A_p³/(2·Cd²·A_o²)`. Equivalent (secant) damping `c(v) = F(v)/v`, damping ratio
//!   `ζ(v) = c(v)·MR/(2·√(k·m))`.
//! - A quadratic orifice's ζ grows in proportion to v, so one fixed orifice holds ζ inside
//!   a band `[ζ_min, ζ_max]` only over a velocity ratio `ζ_max/ζ_min`. We give the orifice
//!   diameters that put ζ at the band's edges at the lowest and highest velocity, the
//!   full-open diameter for the mid-band at the highest velocity, and the area range the
//!   plunger must span (`A(ζ_mid, v_min)/A(ζ_mid, v_max) ≈ √(v_min/v_max)`), against the
//!   plunger's `min_area_fraction`.

use crate::inputs::{DesignInputs, require};
use crate::report::{CapacityBasis, Check, DemandBasis, Report, SourceKind};
use crate::{DesignError, Method};
use core::f64::consts::PI;
use sdu_model::strut::OleoPhysical;

/// The oleo strut with orifice radius `r` \[m\], fully open.
fn strut(inp: &DesignInputs, r: f64) -> OleoPhysical {
    let mut p = inp.unit.oleo;
    p.orifice_radius_m = r;
    p.orifice_opening = 1.0;
    OleoPhysical::new(
        &p,
        &inp.unit.oil,
        inp.unit.sprung_mass_kg * inp.unit.gravity_m_s2,
        inp.unit.atmosphere_abs_pa,
    )
}

/// Gas-spring rate at the static point [N/m].
pub fn gas_rate_n_per_m(inp: &DesignInputs) -> f64 {
    let s = strut(inp, inp.unit.oleo.orifice_radius_m);
    let h = 1e-6 * inp.unit.oleo.gas_column_m;
    (s.gas_pressure_abs_pa(h) - s.gas_pressure_abs_pa(-h)) / (2.0 * h) * s.areas.piston_m2
}

/// Damping ratio at stroke velocity `v` [m/s] with orifice radius `r` \[m\].
pub fn damping_ratio(inp: &DesignInputs, r: f64, v: f64) -> f64 {
    let s = strut(inp, r);
    let c = s.orifice.force_n(v) / v;
    let k = gas_rate_n_per_m(inp);
    c * inp.unit.motion_ratio / (2.0 * (k * inp.unit.sprung_mass_kg).sqrt())
}

/// Orifice radius \[m\] giving damping ratio `zeta` at velocity `v` (bisection; ζ falls
/// monotonically with the radius; the orifice plate closes the inner cylinder, so its radius
/// stays below `inner_radius_m`).
pub fn radius_for(inp: &DesignInputs, zeta: f64, v: f64) -> f64 {
    let (mut lo, mut hi) = (1e-5, inp.unit.oleo.inner_radius_m * 0.999);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if damping_ratio(inp, mid, v) > zeta {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The `orifice` report.
pub fn report(inp: &DesignInputs, method: Method) -> Result<Report, DesignError> {
    let o = &inp.orifice;
    inp.validate()?;
    require(
        o.damping_ratio_max > o.damping_ratio_min,
        DesignInputs::KEYS.orifice.damping_ratio_max,
        o.damping_ratio_max,
        "> design.orifice.damping_ratio_min",
    )?;
    require(
        o.stroke_velocity_max_m_s > o.stroke_velocity_min_m_s,
        DesignInputs::KEYS.orifice.stroke_velocity_max_m_s,
        o.stroke_velocity_max_m_s,
        "> design.orifice.stroke_velocity_min_m_s",
    )?;
    let (zl, zh) = (o.damping_ratio_min, o.damping_ratio_max);
    let zm = 0.5 * (zl + zh);
    let (vl, vh) = (o.stroke_velocity_min_m_s, o.stroke_velocity_max_m_s);
    let k = gas_rate_n_per_m(inp);
    let m = inp.unit.sprung_mass_kg;
    let mut r = Report::new(
        "orifice",
        method,
        "Orifice sizing for a damping-ratio band (physical oleo model)",
    );
    let t = "SPEC §2.4";
    r.push(
        "gas_rate",
        "gas-spring rate at the static point",
        k,
        "N/m",
        0,
        t,
    );
    r.push(
        "critical_damping",
        "critical damping 2·√(k·m)",
        2.0 * (k * m).sqrt(),
        "N·s/m",
        0,
        t,
    );
    r.push(
        "natural_frequency",
        "body mode on the gas spring √(k/m)/(2π)",
        (k / m).sqrt() / (2.0 * PI),
        "Hz",
        2,
        t,
    );
    r.push(
        "band.damping_ratio_min",
        "target damping ratio, low",
        zl,
        "-",
        2,
        t,
    );
    r.push(
        "band.damping_ratio_max",
        "target damping ratio, high",
        zh,
        "-",
        2,
        t,
    );
    r.push("band.velocity_min", "stroke velocity, low", vl, "m/s", 3, t);
    r.push(
        "band.velocity_max",
        "stroke velocity, high",
        vh,
        "m/s",
        3,
        t,
    );
    // The thesis orifice.
    let r0 = inp.unit.oleo.orifice_radius_m;
    let z0l = damping_ratio(inp, r0, vl);
    let z0h = damping_ratio(inp, r0, vh);
    let s0 = strut(inp, r0);
    r.push(
        "thesis_orifice.diameter",
        "thesis orifice diameter",
        2.0 * r0 * 1e3,
        "mm",
        2,
        "Table 4.7",
    )
    .thesis(5.0);
    r.push(
        "thesis_orifice.damping_ratio_at_vmin",
        "thesis orifice: damping ratio at the low velocity",
        z0l,
        "-",
        2,
        t,
    );
    r.push(
        "thesis_orifice.damping_ratio_at_vmax",
        "thesis orifice: damping ratio at the high velocity",
        z0h,
        "-",
        2,
        t,
    );
    r.push(
        "thesis_orifice.pressure_drop_at_vmax",
        "thesis orifice: pressure drop at the high velocity",
        s0.orifice_dp_pa(vh) / 1e5,
        "bar",
        1,
        t,
    );
    r.push(
        "thesis_orifice.force_at_vmax",
        "thesis orifice: damping force at the high velocity",
        s0.orifice.force_n(vh),
        "N",
        0,
        t,
    );
    // Sizing.
    let d_hi_vh = 2.0 * radius_for(inp, zh, vh);
    let d_lo_vh = 2.0 * radius_for(inp, zl, vh);
    let d_hi_vl = 2.0 * radius_for(inp, zh, vl);
    let d_lo_vl = 2.0 * radius_for(inp, zl, vl);
    let d_mid_vh = 2.0 * radius_for(inp, zm, vh);
    let d_mid_vl = 2.0 * radius_for(inp, zm, vl);
    r.push(
        "sized.diameter_zmax_at_vmax",
        "diameter for ζ_max at the high velocity (smallest that keeps ζ ≤ ζ_max there)",
        d_hi_vh * 1e3,
        "mm",
        2,
        t,
    );
    r.push(
        "sized.diameter_zmin_at_vmax",
        "diameter for ζ_min at the high velocity",
        d_lo_vh * 1e3,
        "mm",
        2,
        t,
    );
    r.push(
        "sized.diameter_zmax_at_vmin",
        "diameter for ζ_max at the low velocity",
        d_hi_vl * 1e3,
        "mm",
        2,
        t,
    );
    r.push(
        "sized.diameter_zmin_at_vmin",
        "diameter for ζ_min at the low velocity (largest that keeps ζ ≥ ζ_min there)",
        d_lo_vl * 1e3,
        "mm",
        2,
        t,
    );
    let fixed_ok = d_hi_vh <= d_lo_vl;
    r.push(
        "sized.fixed_orifice_possible",
        "one fixed orifice holds the band over the whole velocity range",
        fixed_ok,
        "",
        0,
        t,
    )
    .note("needs d(ζ_max, v_max) ≤ d(ζ_min, v_min)");
    r.push(
        "sized.full_open_diameter",
        "recommended full-open diameter (mid-band at the high velocity)",
        d_mid_vh * 1e3,
        "mm",
        2,
        t,
    );
    r.push(
        "sized.min_diameter",
        "diameter for mid-band at the low velocity",
        d_mid_vl * 1e3,
        "mm",
        2,
        t,
    );
    let a_full = PI * d_mid_vh * d_mid_vh / 4.0;
    let a_min = PI * d_mid_vl * d_mid_vl / 4.0;
    r.push(
        "sized.full_open_area",
        "full-open orifice area",
        a_full * 1e6,
        "mm²",
        2,
        t,
    );
    r.push(
        "sized.min_area",
        "smallest orifice area needed",
        a_min * 1e6,
        "mm²",
        2,
        t,
    );
    let frac = a_min / a_full;
    r.push(
        "sized.area_fraction_needed",
        "plunger area range needed (min/full)",
        frac,
        "-",
        3,
        t,
    );
    r.push(
        "sized.plunger_min_area_fraction",
        "plunger's minimum area fraction (plunger.min_area_fraction)",
        inp.unit.plunger.min_area_fraction,
        "-",
        3,
        "§7.2.1",
    );
    let zr = damping_ratio(inp, d_mid_vh / 2.0, vh);
    r.push(
        "sized.damping_ratio_check",
        "damping ratio of the full-open orifice at the high velocity",
        zr,
        "-",
        3,
        t,
    );
    const AT_VMIN: &str = "the stroke velocity design.orifice.stroke_velocity_min_m_s";
    r.checks.push(
        Check::new(
            "thesis_orifice.zeta_at_vmax",
            "thesis 5 mm orifice: ζ at the high velocity within ζ_max",
            z0h,
            zh,
            "-",
            2,
            "Table 4.7",
        )
        .set_by(SourceKind::Thesis)
        .on(
            "the stroke velocity design.orifice.stroke_velocity_max_m_s",
            DemandBasis::Peak,
            CapacityBasis::Limit,
        )
        .with_note("the strut nearly locks at bump velocities"),
    );
    r.checks.push(
        Check::new(
            "thesis_orifice.zeta_at_vmin",
            "thesis 5 mm orifice: ζ at the low velocity within ζ_max",
            z0l,
            zh,
            "-",
            2,
            "Table 4.7",
        )
        .set_by(SourceKind::Thesis)
        .on(AT_VMIN, DemandBasis::Continuous, CapacityBasis::Limit),
    );
    r.checks.push(
        Check::new(
            "thesis_orifice.zeta_min_at_vmin",
            "thesis 5 mm orifice: ζ at the low velocity reaches ζ_min",
            zl,
            z0l,
            "-",
            2,
            "Table 4.7",
        )
        .set_by(SourceKind::Thesis)
        .on(AT_VMIN, DemandBasis::Continuous, CapacityBasis::Limit),
    );
    r.checks.push(
        Check::new(
            "plunger.area_range",
            "plunger area range covers the band (needed full/min area ratio ≤ 1/min_area_fraction)",
            1.0 / frac,
            1.0 / inp.unit.plunger.min_area_fraction,
            "-",
            2,
            "§7.2.1",
        )
        .set_by(SourceKind::Thesis)
        .on(
            "the damping band over the stroke velocities",
            DemandBasis::Continuous,
            CapacityBasis::Limit,
        ),
    );
    r.note("ζ(v) = c(v)·MR/(2·√(k·m)) with the secant damping c(v) = F(v)/v of the quadratic + laminar orifice law; a quadratic orifice's ζ grows ∝ v, so a fixed orifice covers only a velocity ratio ζ_max/ζ_min — the plunger has to open it with speed.");
    if method == Method::Thesis {
        r.note("The thesis has no orifice sizing; this calculation uses the physical model for both methods.");
    }
    Ok(r)
}
