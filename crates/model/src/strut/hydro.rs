//! Concept (d): hydro-pneumatic strut (thesis §4.5, App. F, Table 4.6).
//!
//! A double-acting cylinder (area A) connects through pipe l1 to an air-bladder cylinder
//! (the spring) and through pipe l2 and a throttle to an open reservoir. With incompressible
//! oil the flow in both pipes is `q = A·ṡ`, so the oil in the pipes acts as an effective mass
//! `A²·ρ·(l1/A1 + l2/A2)` on the stroke (eq. F.13, F.26) — 174.5 kg for Table 4.6, which is
//! the body-wheel coupling the thesis found (§4.5.3).
//!
//! - `thesis` form ([`HydroThesis`]): eq. F.37 as published, a linear second-order system:
//!   pipe resistances `R = 32·ν·l/(A·d_h²)` with `d_h² = 4A/(2πr)` (eq. F.17, F.18 as printed,
//!   with the kinematic viscosity of Table 4.6), the throttle term `A²·ρ·R_thr·ṡ` (F.37 drops
//!   the exponent n = 2 that F.20 introduced), the bladder rate `A²·k/A_b²` (F.8) and the
//!   reservoir capacitance `A²/C`. The thesis gives no value for C; we use the standard
//!   capacitance of an open tank `C = A_res/(ρ·g)` (the thesis' ref. \[18\]), marked assumed.
//! - `physical` form ([`HydroPhysical`]): the bladder is a polytropic gas volume charged to
//!   carry the static load, sized so that its small-stroke rate equals `A²·k/A_b²`; pipe
//!   friction by Hagen–Poiseuille `128·μ·l/(π·d⁴)` with `μ = ρ·ν`; the throttle quadratic in
//!   flow `Δp = R_thr·(ρq)·|ρq|` (eq. F.19 with n = 2, the law the thesis states); the same
//!   reservoir head and pipe inertance.

use super::{Strut, StrutForce, StrutMotion, circle_area_m2};
use crate::params::{HydroParams, OilParams};

/// Geometry and lumped coefficients shared by both forms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydroLumped {
    /// Cylinder area A \[m²\].
    pub cylinder_area_m2: f64,
    /// Effective mass of the pipe oil on the stroke \[kg\].
    pub inertance_kg: f64,
    /// Stiffness from the open reservoir head, A²·ρ·g/A_res [N/m].
    pub reservoir_stiffness_n_per_m: f64,
    /// Bladder rate seen at the cylinder, A²·k/A_b² [N/m].
    pub bladder_rate_n_per_m: f64,
    /// Static load \[N\].
    pub static_force_n: f64,
}

impl HydroLumped {
    /// Compute from parameters.
    pub fn new(p: &HydroParams, oil: &OilParams, static_force_n: f64, gravity_m_s2: f64) -> Self {
        let a = circle_area_m2(p.cylinder_radius_m);
        let ab = circle_area_m2(p.bladder_cylinder_radius_m);
        let a1 = circle_area_m2(p.pipe1_radius_m);
        let a2 = circle_area_m2(p.pipe2_radius_m);
        let ares = circle_area_m2(p.reservoir_radius_m);
        let rho = oil.density_kg_m3;
        Self {
            cylinder_area_m2: a,
            inertance_kg: a * a * rho * (p.pipe1_length_m / a1 + p.pipe2_length_m / a2),
            reservoir_stiffness_n_per_m: a * a * rho * gravity_m_s2 / ares,
            bladder_rate_n_per_m: a * a * p.bladder_stiffness_n_per_m / (ab * ab),
            static_force_n,
        }
    }
}

/// Eq. F.37 as published.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydroThesis {
    /// Lumped coefficients.
    pub lumped: HydroLumped,
    /// Damping `A²·ρ·(R1 + R2 + R_thr)` [N·s/m].
    pub damping_n_s_per_m: f64,
}

impl HydroThesis {
    /// Build from parameters.
    pub fn new(p: &HydroParams, oil: &OilParams, static_force_n: f64, gravity_m_s2: f64) -> Self {
        let lumped = HydroLumped::new(p, oil, static_force_n, gravity_m_s2);
        let r_pipe = |l: f64, r: f64| {
            let a = circle_area_m2(r);
            let dh2 = 4.0 * a / (2.0 * core::f64::consts::PI * r); // eq. F.18 as printed
            32.0 * oil.kinematic_viscosity_m2_s * l / (a * dh2) // eq. F.17
        };
        let a = lumped.cylinder_area_m2;
        let r_sum = r_pipe(p.pipe1_length_m, p.pipe1_radius_m)
            + r_pipe(p.pipe2_length_m, p.pipe2_radius_m)
            + p.throttle_resistance;
        Self {
            lumped,
            damping_n_s_per_m: a * a * oil.density_kg_m3 * r_sum,
        }
    }
}

impl Strut for HydroThesis {
    fn evaluate(&self, m: StrutMotion, _i: &[f64], _d: &mut [f64]) -> StrutForce {
        let l = &self.lumped;
        let k = l.bladder_rate_n_per_m + l.reservoir_stiffness_n_per_m;
        let f = k * m.stroke_m + self.damping_n_s_per_m * m.stroke_rate_m_s;
        let mut out = StrutForce::plain(f);
        out.inertance_kg = l.inertance_kg;
        out.pressure_gauge_pa = Some((l.static_force_n + f) / l.cylinder_area_m2);
        out.pressure_area_m2 = l.cylinder_area_m2;
        out.gas_pressure_gauge_pa =
            Some((l.static_force_n + l.bladder_rate_n_per_m * m.stroke_m) / l.cylinder_area_m2);
        out
    }
    fn static_pressure_gauge_pa(&self) -> Option<f64> {
        Some(self.lumped.static_force_n / self.lumped.cylinder_area_m2)
    }
}

/// The same device with a polytropic bladder, Hagen–Poiseuille pipes and a quadratic throttle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydroPhysical {
    /// Lumped coefficients.
    pub lumped: HydroLumped,
    /// Laminar pipe damping A²·(R1 + R2) [N·s/m].
    pub laminar_n_s_per_m: f64,
    /// Throttle coefficient: F = A·R·ρ²·A²·ṡ|ṡ| [N·s²/m²].
    pub throttle_n_s2_per_m2: f64,
    /// Static absolute gas pressure \[Pa\].
    pub gas_static_abs_pa: f64,
    /// Gas volume at static \[m³\].
    pub gas_volume_m3: f64,
    /// Polytropic exponent.
    pub exponent: f64,
}

impl HydroPhysical {
    /// Build from parameters.
    pub fn new(
        p: &HydroParams,
        oil: &OilParams,
        static_force_n: f64,
        gravity_m_s2: f64,
        atmosphere_abs_pa: f64,
    ) -> Self {
        let lumped = HydroLumped::new(p, oil, static_force_n, gravity_m_s2);
        let a = lumped.cylinder_area_m2;
        let mu = oil.density_kg_m3 * oil.kinematic_viscosity_m2_s;
        let hp = |l: f64, r: f64| {
            128.0 * mu * l / (core::f64::consts::PI * crate::math::pow(2.0 * r, 4.0))
        };
        let rho = oil.density_kg_m3;
        let p0 = static_force_n / a + atmosphere_abs_pa;
        // n·p0·A²/V0 = bladder rate  ->  V0
        let v0 = p.polytropic_exponent * p0 * a * a / lumped.bladder_rate_n_per_m;
        Self {
            lumped,
            laminar_n_s_per_m: a
                * a
                * (hp(p.pipe1_length_m, p.pipe1_radius_m) + hp(p.pipe2_length_m, p.pipe2_radius_m)),
            throttle_n_s2_per_m2: a * p.throttle_resistance * rho * rho * a * a,
            gas_static_abs_pa: p0,
            gas_volume_m3: v0,
            exponent: p.polytropic_exponent,
        }
    }
}

impl Strut for HydroPhysical {
    fn evaluate(&self, m: StrutMotion, _i: &[f64], _d: &mut [f64]) -> StrutForce {
        let l = &self.lumped;
        let a = l.cylinder_area_m2;
        let v = (self.gas_volume_m3 - a * m.stroke_m).max(1e-3 * self.gas_volume_m3);
        let p_gas =
            self.gas_static_abs_pa * crate::math::pow(self.gas_volume_m3 / v, self.exponent);
        let f_gas = (p_gas - self.gas_static_abs_pa) * a;
        let r = m.stroke_rate_m_s;
        let f = f_gas
            + l.reservoir_stiffness_n_per_m * m.stroke_m
            + self.laminar_n_s_per_m * r
            + self.throttle_n_s2_per_m2 * r * crate::math::fabs(r);
        let mut out = StrutForce::plain(f);
        out.inertance_kg = l.inertance_kg;
        out.pressure_gauge_pa = Some((l.static_force_n + f) / a);
        out.pressure_area_m2 = a;
        out.gas_pressure_gauge_pa = Some(l.static_force_n / a + (p_gas - self.gas_static_abs_pa));
        out
    }
    fn static_pressure_gauge_pa(&self) -> Option<f64> {
        Some(self.lumped.static_force_n / self.lumped.cylinder_area_m2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table_4_6() -> (HydroParams, OilParams) {
        (
            HydroParams {
                bladder_stiffness_n_per_m: 43200.0,
                cylinder_radius_m: 0.08,
                bladder_cylinder_radius_m: 0.08,
                reservoir_radius_m: 0.01,
                pipe1_length_m: 0.05,
                pipe2_length_m: 0.05,
                pipe1_radius_m: 0.008,
                pipe2_radius_m: 0.008,
                throttle_resistance: 2000.0,
                polytropic_exponent: 1.0,
            },
            OilParams {
                density_kg_m3: 868.0,
                kinematic_viscosity_m2_s: 32.2e-6,
            },
        )
    }

    #[test]
    fn pipe_inertance_of_table_4_6() {
        // Hand calculation: A = π·0.08², A_pipe = π·0.008²: A²·ρ·2·l/A_pipe = 174.5 kg.
        let (p, oil) = table_4_6();
        let l = HydroLumped::new(&p, &oil, 2450.0, 9.8);
        let a = core::f64::consts::PI * 0.0064;
        let ap = core::f64::consts::PI * 0.000064;
        let expect = a * a * 868.0 * 0.1 / ap;
        assert!((l.inertance_kg - expect).abs() < 1e-9);
        assert!((l.inertance_kg - 174.5).abs() < 0.1, "{}", l.inertance_kg);
        assert!((l.bladder_rate_n_per_m - 43200.0).abs() < 1e-6);
    }

    #[test]
    fn physical_small_stroke_rate_equals_the_bladder_rate() {
        let (p, oil) = table_4_6();
        let h = HydroPhysical::new(&p, &oil, 2450.0, 9.8, 101325.0);
        let f = |s: f64| {
            h.evaluate(
                StrutMotion {
                    stroke_m: s,
                    stroke_rate_m_s: 0.0,
                },
                &[],
                &mut [],
            )
            .force_n
        };
        let k = (f(1e-6) - f(-1e-6)) / 2e-6;
        let expect = h.lumped.bladder_rate_n_per_m + h.lumped.reservoir_stiffness_n_per_m;
        assert!((k / expect - 1.0).abs() < 1e-4, "{k} vs {expect}");
        // Quadratic throttle: doubling the rate quadruples the throttle force.
        let g = |v: f64| {
            h.evaluate(
                StrutMotion {
                    stroke_m: 0.0,
                    stroke_rate_m_s: v,
                },
                &[],
                &mut [],
            )
            .force_n
        };
        let (f1, f2) = (
            g(0.5) - h.laminar_n_s_per_m * 0.5,
            g(1.0) - h.laminar_n_s_per_m * 1.0,
        );
        assert!((f2 / f1 - 4.0).abs() < 1e-9);
    }
}
