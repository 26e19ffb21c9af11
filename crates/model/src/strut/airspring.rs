//! Concept (b): air spring with a parallel damper (thesis §4.3, App. A–C).
//!
//! - `thesis` form: the thesis treats the air spring as the linear spring of concept (a)
//!   (k = 43 200 N/m, §4.3.1) — [`AirspringThesis`] is a [`LinearStrut`]. Note: the thesis
//!   took 43 200 N/m from the 5 bar row of the datasheet (1.8 kN), but at its 2.45 kN load the
//!   datasheet's dynamic rate is ≈ 53 000 N/m (between the 6 and 7 bar rows).
//! - `physical` form ([`AirspringPhysical`]): the Continental SK 37-8 P02 static table
//!   (App. B, Fig. B.1: force vs height and gauge pressure, and volume vs height) is
//!   interpolated. The gas mass is fixed at the static charge; the pressure follows the
//!   polytropic law `p·Vⁿ = const` (absolute pressure) as the height changes, and the force
//!   is the table's effective area `A_e(H, p) = F/p` times the gauge pressure.

use super::{LinearStrut, Strut, StrutForce, StrutMotion};
use crate::ModelError;
use crate::params::AirspringParams;

/// The thesis form: a linear spring-damper.
pub type AirspringThesis = LinearStrut;

/// Table heights \[m\], App. B Fig. B.1 (static characteristic), ascending.
pub const TABLE_HEIGHT_M: [f64; 4] = [0.065, 0.075, 0.085, 0.095];
/// Table gauge pressures \[Pa\] (3 … 8 bar), App. B.
pub const TABLE_PRESSURE_PA: [f64; 6] = [3e5, 4e5, 5e5, 6e5, 7e5, 8e5];
/// Table forces \[N\], rows = heights (65, 75, 85, 95 mm), columns = pressures. App. B Fig. B.1.
pub const TABLE_FORCE_N: [[f64; 6]; 4] = [
    [1130.0, 1510.0, 1900.0, 2290.0, 2680.0, 3080.0],
    [1090.0, 1460.0, 1830.0, 2210.0, 2600.0, 2980.0],
    [1050.0, 1400.0, 1750.0, 2110.0, 2500.0, 2850.0],
    [950.0, 1250.0, 1570.0, 1840.0, 2200.0, 2510.0],
];
/// Bellows volume at each table height \[m³\] (0.21 … 0.30 l), App. B Fig. B.1.
pub const TABLE_VOLUME_M3: [f64; 4] = [0.21e-3, 0.24e-3, 0.27e-3, 0.30e-3];
/// Datasheet dynamic characteristic at the design height 75 mm (App. B): (force \[N\],
/// dynamic spring rate [N/m]) for 3 … 8 bar. Used to check the physical model.
pub const DATASHEET_DYNAMIC_RATE: [(f64, f64); 6] = [
    (1100.0, 30200.0),
    (1500.0, 37400.0),
    (1800.0, 43200.0),
    (2200.0, 49700.0),
    (2600.0, 55200.0),
    (3000.0, 61500.0),
];

/// Piecewise-linear interpolation in an ascending table, linear extrapolation outside
/// ([`crate::table::interpolate`]).
pub fn interp1(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    crate::table::interpolate(n, |i| (xs[i], ys[i]), x, crate::table::Outside::Extend)
        .unwrap_or(f64::NAN)
}

/// Effective area `A_e = F/p` \[m²\] at height `h_m` and gauge pressure `p_pa`: bilinear in the
/// table, with height and pressure clamped to the table (constant area outside it).
pub fn effective_area_m2(h_m: f64, p_pa: f64) -> f64 {
    let h = h_m.clamp(TABLE_HEIGHT_M[0], TABLE_HEIGHT_M[3]);
    let p = p_pa.clamp(TABLE_PRESSURE_PA[0], TABLE_PRESSURE_PA[5]);
    let mut col = [0.0; 4];
    for (r, row) in TABLE_FORCE_N.iter().enumerate() {
        let mut areas = [0.0; 6];
        for (c, f) in row.iter().enumerate() {
            areas[c] = f / TABLE_PRESSURE_PA[c];
        }
        col[r] = interp1(&TABLE_PRESSURE_PA, &areas, p);
    }
    interp1(&TABLE_HEIGHT_M, &col, h)
}

/// Bellows volume at height `h_m` \[m³\] (linear in the table, extrapolated, never below 1 % of
/// the smallest table volume).
pub fn volume_m3(h_m: f64) -> f64 {
    interp1(&TABLE_HEIGHT_M, &TABLE_VOLUME_M3, h_m).max(0.01 * TABLE_VOLUME_M3[0])
}

/// Air spring from the SK 37-8 tables with a parallel linear damper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirspringPhysical {
    design_height_m: f64,
    static_force_n: f64,
    static_gauge_pa: f64,
    static_abs_pa: f64,
    static_volume_m3: f64,
    exponent: f64,
    damping_n_s_per_m: f64,
    atmosphere_abs_pa: f64,
}

impl AirspringPhysical {
    /// Charge the spring so that it carries `static_force_n` at its design height.
    pub fn new(
        p: &AirspringParams,
        static_force_n: f64,
        atmosphere_abs_pa: f64,
    ) -> Result<Self, ModelError> {
        let h = p.design_height_m;
        let force_at = |pg: f64| effective_area_m2(h, pg) * pg;
        // The table spans 3-8 bar; allow mild extrapolation (1-10 bar) with constant area.
        let (mut lo, mut hi) = (1e5, 10e5);
        if !(force_at(lo) <= static_force_n && static_force_n <= force_at(hi)) {
            return Err(ModelError::OutOfTable {
                what: "air spring static load",
                value: static_force_n,
                min: force_at(lo),
                max: force_at(hi),
                unit: "N",
            });
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if force_at(mid) < static_force_n {
                lo = mid
            } else {
                hi = mid
            }
        }
        let pg = 0.5 * (lo + hi);
        Ok(Self {
            design_height_m: h,
            static_force_n,
            static_gauge_pa: pg,
            static_abs_pa: pg + atmosphere_abs_pa,
            static_volume_m3: volume_m3(h),
            exponent: p.polytropic_exponent,
            damping_n_s_per_m: p.damping_n_s_per_m,
            atmosphere_abs_pa,
        })
    }

    /// Spring force (no damper) at compression deviation `stroke_m` \[N\], and gauge pressure \[Pa\].
    pub fn spring_force_n(&self, stroke_m: f64) -> (f64, f64) {
        let h = self.design_height_m - stroke_m;
        let p_abs = self.static_abs_pa
            * crate::math::pow(self.static_volume_m3 / volume_m3(h), self.exponent);
        let pg = p_abs - self.atmosphere_abs_pa;
        ((effective_area_m2(h, pg) * pg).max(0.0), pg)
    }

    /// Local spring rate dF/ds at `stroke_m` [N/m] (central difference over ±0.1 mm).
    pub fn rate_n_per_m(&self, stroke_m: f64) -> f64 {
        let d = 1e-4;
        (self.spring_force_n(stroke_m + d).0 - self.spring_force_n(stroke_m - d).0) / (2.0 * d)
    }
}

impl Strut for AirspringPhysical {
    fn evaluate(&self, m: StrutMotion, _i: &[f64], _d: &mut [f64]) -> StrutForce {
        let (f, pg) = self.spring_force_n(m.stroke_m);
        let mut out =
            StrutForce::plain(f - self.static_force_n + self.damping_n_s_per_m * m.stroke_rate_m_s);
        out.pressure_gauge_pa = Some(pg);
        out.gas_pressure_gauge_pa = Some(pg);
        out.aux[0] = self.design_height_m - m.stroke_m;
        out
    }
    fn static_pressure_gauge_pa(&self) -> Option<f64> {
        Some(self.static_gauge_pa)
    }
    fn aux_names(&self) -> [&'static str; 3] {
        ["bellows_height_m", "", ""]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(n: f64) -> AirspringParams {
        AirspringParams {
            stiffness_n_per_m: 43200.0,
            damping_n_s_per_m: 1000.0,
            design_height_m: 0.075,
            polytropic_exponent: n,
        }
    }

    #[test]
    fn table_is_reproduced_at_its_nodes() {
        for (r, h) in TABLE_HEIGHT_M.iter().enumerate() {
            for (c, p) in TABLE_PRESSURE_PA.iter().enumerate() {
                let f = effective_area_m2(*h, *p) * p;
                assert!((f - TABLE_FORCE_N[r][c]).abs() < 1e-6, "{h} {p}");
            }
        }
    }

    #[test]
    fn static_charge_carries_the_load() {
        let a = AirspringPhysical::new(&params(1.0), 2450.0, 101325.0).expect("in table");
        // 2450 N at 75 mm lies between 6 bar (2210 N) and 7 bar (2600 N).
        let pg = a.static_pressure_gauge_pa().unwrap_or(0.0);
        assert!(pg > 6e5 && pg < 7e5, "{pg}");
        assert!((a.spring_force_n(0.0).0 - 2450.0).abs() < 1e-6);
        let f = a.evaluate(StrutMotion::default(), &[], &mut []);
        assert!(f.force_n.abs() < 1e-6);
    }

    #[test]
    fn datasheet_dynamic_rate_lies_between_isothermal_and_adiabatic() {
        // Independent truth: the datasheet's dynamic spring rate at 75 mm, interpolated to the
        // load. A real dynamic compression lies between isothermal (n = 1) and adiabatic
        // (n = 1.4), so the table-based model must bracket the measured rate.
        let load = 2450.0;
        let fs: [f64; 6] = DATASHEET_DYNAMIC_RATE.map(|(f, _)| f);
        let ks: [f64; 6] = DATASHEET_DYNAMIC_RATE.map(|(_, k)| k);
        let k_sheet = interp1(&fs, &ks, load);
        let rate = |n: f64| {
            AirspringPhysical::new(&params(n), load, 101325.0).map(|a| a.rate_n_per_m(0.0))
        };
        let (k_iso, k_ad) = (rate(1.0).unwrap_or(f64::NAN), rate(1.4).unwrap_or(f64::NAN));
        assert!(
            k_iso < k_sheet && k_sheet < k_ad,
            "isothermal {k_iso}, datasheet {k_sheet}, adiabatic {k_ad} N/m"
        );
        // And the thesis' 43 200 N/m is the 1.8 kN row, not the 2.45 kN load.
        assert!(k_sheet > 50_000.0);
    }

    #[test]
    fn load_outside_the_table_is_an_error() {
        assert!(AirspringPhysical::new(&params(1.0), 20_000.0, 101325.0).is_err());
    }
}
