//! The actuated oleo strut as one plant (SPEC §2.4, §2.5; thesis §4.6, §7.2.1, §7.3.3):
//! the physical oleo strut of [`super::oleo`] with the gas mass as a state, a fill valve from
//! the on-board reservoir, a vent valve to atmosphere, and the orifice opening set by the
//! plunger position.
//!
//! ## States (inside the integrator)
//! `[gas mass m_g [kg], gas pressure p_g [Pa abs], reservoir mass m_r [kg], vented mass [kg]]`.
//!
//! ## Gas
//! Ideal gas (R = 287.05 J/(kg·K)). Between mass changes the gas is polytropic
//! (`p·Vⁿ = const`); with mass flow the pressure follows the polytropic energy balance of an
//! open volume, `dp/dt = (n/V)·(R·T_in·ṁ_in − R·T_g·ṁ_out) − n·p·V̇/V`, with `T_g = p·V/(m·R)`
//! and inflow at the reservoir temperature. For n = 1 and equal temperatures this is exactly
//! `p = m·R·T/V`; with ṁ = 0 it is exactly `p·Vⁿ = const`.
//! Areas as in [`super::oleo`] ([`OleoAreas`]): the load sits on the outer bore A_outer, the
//! gas in the inner cylinder under the floating piston of area A_inner, and a stroke moves the
//! floating piston by `r·s`, `r = A_outer/A_inner`. Gas volume: `V = A_inner·(L − r·s_abs)`,
//! where `L = gas_column_m + r·static_stroke_m` is the column at full extension (so the
//! configured column is reached at the configured static stroke); `V̇ = −A_outer·ṡ`.
//!
//! ## Ride height
//! At rest (friction zero, thermal equilibrium at T0) the gas carries the load on the piston:
//! `p = W/A_outer + p_atm`, `V = m·R·T0/p`, so the static stroke is
//! `s = (L − m·R·T0/(p·A_inner))/r` ([`ActuatedOleo::static_stroke_m`]); the gas mass for a
//! target stroke is its inverse ([`ActuatedOleo::gas_mass_for_stroke_kg`]).
//! The orifice law is [`OrificeLaw`] on A_outer at the plunger's opening.
//!
//! ## Inputs and outputs
//! The discrete inputs (fill/vent valve open, plunger area fraction) are fields the
//! co-simulation loop sets between integration segments; valve switching delays and the
//! stepper live in [`crate::pneumatics`] and [`crate::plunger`].

use super::oleo::{OleoAreas, OrificeLaw};
pub use super::oleo::{compression_stop_m, end_stop};
use super::{Strut, StrutForce, StrutMotion, circle_area_m2};
use crate::params::{OilParams, OleoParams};
use crate::pneumatics::{Iso6358, R_AIR_J_PER_KG_K, Reservoir};

/// Index of the gas mass state.
pub const GAS_MASS: usize = 0;
/// Index of the gas pressure state.
pub const GAS_PRESSURE: usize = 1;
/// Index of the reservoir mass state.
pub const RESERVOIR_MASS: usize = 2;
/// Index of the cumulative vented mass.
pub const VENTED_MASS: usize = 3;

/// Parameters of the pneumatic side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PneumaticParams {
    /// Gas and reservoir temperature \[K\].
    pub temperature_k: f64,
    /// Fill valve flow.
    pub fill: Iso6358,
    /// Vent valve flow.
    pub vent: Iso6358,
    /// Reservoir.
    pub reservoir: Reservoir,
    /// Initial reservoir pressure, gauge \[Pa\].
    pub reservoir_gauge_pa: f64,
}

/// The actuated oleo strut.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatedOleo {
    p: OleoParams,
    oil: OilParams,
    pn: PneumaticParams,
    atmosphere_abs_pa: f64,
    areas: OleoAreas,
    full_orifice_area_m2: f64,
    column_full_extension_m: f64,
    static_force_n: f64,
    initial_gas_mass_kg: f64,
    /// Fill valve open (set by the co-simulation loop).
    pub fill_open: bool,
    /// Vent valve open.
    pub vent_open: bool,
    /// Orifice area as a fraction of the full area (plunger).
    pub area_fraction: f64,
}

impl ActuatedOleo {
    /// Build, charged so that `static_force_n` sits at `p.static_stroke_m`.
    pub fn new(
        p: &OleoParams,
        oil: &OilParams,
        pn: &PneumaticParams,
        static_force_n: f64,
        atmosphere_abs_pa: f64,
    ) -> Self {
        let areas = OleoAreas::of(p);
        let mut s = Self {
            p: *p,
            oil: *oil,
            pn: *pn,
            atmosphere_abs_pa,
            areas,
            full_orifice_area_m2: circle_area_m2(p.orifice_radius_m),
            column_full_extension_m: p.gas_column_m
                + areas.floating_piston_ratio() * p.static_stroke_m,
            static_force_n,
            initial_gas_mass_kg: 0.0,
            fill_open: false,
            vent_open: false,
            area_fraction: p.orifice_opening,
        };
        s.initial_gas_mass_kg = s.gas_mass_for_stroke_kg(static_force_n, p.static_stroke_m);
        s
    }

    /// Load-bearing, oil-displacing area A_outer \[m²\].
    pub fn piston_area_m2(&self) -> f64 {
        self.areas.piston_m2
    }
    /// Piston and gas-chamber areas.
    pub fn areas(&self) -> OleoAreas {
        self.areas
    }
    /// Gas column length at full extension `L` \[m\].
    pub fn column_full_extension_m(&self) -> f64 {
        self.column_full_extension_m
    }
    /// Initial gas charge \[kg\].
    pub fn initial_gas_mass_kg(&self) -> f64 {
        self.initial_gas_mass_kg
    }
    /// Static load the initial charge was sized for \[N\].
    pub fn static_force_n(&self) -> f64 {
        self.static_force_n
    }
    /// Gas volume at absolute stroke `s_abs_m` \[m³\]: `A_inner·(L − r·s_abs)`, the column
    /// floored at 10⁻³ of the static one.
    pub fn gas_volume_m3(&self, s_abs_m: f64) -> f64 {
        self.areas.gas_m2
            * self
                .areas
                .gas_column_after_m(self.column_full_extension_m, s_abs_m)
                .max(1e-3 * self.p.gas_column_m)
    }
    /// Static absolute stroke \[m\] of `gas_mass_kg` under `load_n` (isothermal at T0).
    pub fn static_stroke_m(&self, load_n: f64, gas_mass_kg: f64) -> f64 {
        let p = self.areas.static_gauge_pa(load_n) + self.atmosphere_abs_pa;
        let v = gas_mass_kg * R_AIR_J_PER_KG_K * self.pn.temperature_k / p;
        (self.column_full_extension_m - v / self.areas.gas_m2) / self.areas.floating_piston_ratio()
    }
    /// Gas mass \[kg\] that puts `load_n` at absolute stroke `s_abs_m`.
    pub fn gas_mass_for_stroke_kg(&self, load_n: f64, s_abs_m: f64) -> f64 {
        let p = self.areas.static_gauge_pa(load_n) + self.atmosphere_abs_pa;
        p * self.areas.gas_m2
            * self
                .areas
                .gas_column_after_m(self.column_full_extension_m, s_abs_m)
            / (R_AIR_J_PER_KG_K * self.pn.temperature_k)
    }
    /// Static gauge pressure under `load_n` \[Pa\] (independent of the charge): `W/A_outer`.
    pub fn static_gauge_pa(&self, load_n: f64) -> f64 {
        self.areas.static_gauge_pa(load_n)
    }
    /// The strut at rest under `load_n` with `gas_mass_kg`: where it stands, on which stop if
    /// any, and the gas pressure. On a stop the gas carries what it can at the stop's stroke
    /// and the stop the rest; the ride height is the stop's, never beyond the strut.
    pub fn at_rest(&self, load_n: f64, gas_mass_kg: f64) -> AtRest {
        let free = self.static_stroke_m(load_n, gas_mass_kg);
        let s_max = compression_stop_m(&self.p);
        let (stroke, stop) = if free < 0.0 {
            (0.0, Some(RestStop::TopOut))
        } else if free > s_max {
            (s_max, Some(RestStop::Compression))
        } else {
            (free, None)
        };
        let gas_abs = match stop {
            None => self.areas.static_gauge_pa(load_n) + self.atmosphere_abs_pa,
            Some(_) => {
                gas_mass_kg * R_AIR_J_PER_KG_K * self.pn.temperature_k / self.gas_volume_m3(stroke)
            }
        };
        AtRest {
            ride_height_m: stroke,
            stop,
            gas_pressure_gauge_pa: gas_abs - self.atmosphere_abs_pa,
        }
    }
    /// Reservoir absolute pressure \[Pa\] for a reservoir mass.
    pub fn reservoir_pressure_abs_pa(&self, mass_kg: f64) -> f64 {
        self.pn.reservoir.pressure_abs_pa(mass_kg)
    }
    /// Ambient absolute pressure \[Pa\].
    pub fn atmosphere_abs_pa(&self) -> f64 {
        self.atmosphere_abs_pa
    }
    /// Oil properties.
    pub fn oil(&self) -> &OilParams {
        &self.oil
    }

    /// The orifice law at the current area fraction (on A_outer).
    pub fn orifice(&self) -> OrificeLaw {
        let a_o = self.full_orifice_area_m2 * self.area_fraction.clamp(1e-3, 1.0);
        OrificeLaw::new(&self.p, &self.oil, self.areas.piston_m2, a_o)
    }

    /// Damping force of the orifice at `rate_m_s` with the current opening \[N\].
    pub fn orifice_force_n(&self, rate_m_s: f64) -> f64 {
        self.orifice().force_n(rate_m_s)
    }

    /// Static absolute gas pressure \[Pa\] that carries the configured load.
    fn static_abs_pa(&self) -> f64 {
        self.areas.static_gauge_pa(self.static_force_n) + self.atmosphere_abs_pa
    }
}

impl Strut for ActuatedOleo {
    fn internal_len(&self) -> usize {
        4
    }
    fn init_internal(&self, x: &mut [f64]) {
        x[GAS_MASS] = self.initial_gas_mass_kg;
        // Exactly the static pressure (the charge was computed from it): no W − W residue.
        x[GAS_PRESSURE] = self.static_abs_pa();
        x[RESERVOIR_MASS] = self
            .pn
            .reservoir
            .mass_kg(self.pn.reservoir_gauge_pa + self.atmosphere_abs_pa);
        x[VENTED_MASS] = 0.0;
    }
    fn evaluate(&self, m: StrutMotion, x: &[f64], dx: &mut [f64]) -> StrutForce {
        let a = self.areas.piston_m2;
        let s_abs = self.p.static_stroke_m + m.stroke_m;
        let v = self.gas_volume_m3(s_abs);
        // V = A_inner·(L − r·s_abs): V̇ = −A_inner·r·ṡ = −A_outer·ṡ (the oil displaced).
        let v_dot = -a * m.stroke_rate_m_s;
        let (m_g, p_g, m_r) = (x[GAS_MASS].max(1e-12), x[GAS_PRESSURE], x[RESERVOIR_MASS]);
        let t_g = p_g * v / (m_g * R_AIR_J_PER_KG_K);
        let t_res = self.pn.temperature_k;
        let p_res = self.pn.reservoir.pressure_abs_pa(m_r);
        let fill = if self.fill_open {
            self.pn.fill.mass_flow_kg_s(p_res, p_g, t_res)
        } else {
            0.0
        };
        let vent = if self.vent_open {
            self.pn
                .vent
                .mass_flow_kg_s(p_g, self.atmosphere_abs_pa, t_g)
        } else {
            0.0
        };
        let n = self.p.polytropic_exponent;
        // Energy carried in and out: reservoir gas enters at T_res, strut gas leaves at T_g.
        let h_in = if fill >= 0.0 {
            t_res * fill
        } else {
            t_g * fill
        };
        let h_vent = if vent >= 0.0 {
            t_g * vent
        } else {
            self.pn.temperature_k * vent
        };
        dx[GAS_MASS] = fill - vent;
        dx[GAS_PRESSURE] = n / v * (R_AIR_J_PER_KG_K * (h_in - h_vent) - p_g * v_dot);
        dx[RESERVOIR_MASS] = -fill;
        dx[VENTED_MASS] = vent;
        let orifice = self.orifice();
        let p_chamber = p_g + orifice.dp_pa(m.stroke_rate_m_s);
        let friction = self.p.seal_friction_n
            * crate::math::tanh(m.stroke_rate_m_s / self.p.friction_smoothing_velocity_m_s);
        let (stop, in_stop) = end_stop(&self.p, s_abs, m.stroke_rate_m_s);
        let others = friction + stop;
        // Relative to the static pressure, which carries the static load exactly.
        let p_static = self.static_abs_pa();
        let f = (p_chamber - p_static) * a + others;
        let p_min_gauge = self.p.vapour_pressure_abs_pa - self.atmosphere_abs_pa;
        let mut out = StrutForce::plain(f);
        out.inertance_kg = orifice.inertance_at_kg(m.stroke_rate_m_s);
        out.min_force_n = (self.p.vapour_pressure_abs_pa - p_static) * a + others;
        out.pressure_gauge_pa = Some(p_chamber - self.atmosphere_abs_pa);
        out.pressure_area_m2 = a;
        out.min_pressure_gauge_pa = p_min_gauge;
        out.gas_pressure_gauge_pa = Some(p_g - self.atmosphere_abs_pa);
        out.end_stop = in_stop;
        out.aux = [s_abs, self.area_fraction, x[GAS_MASS]];
        out
    }
    fn static_pressure_gauge_pa(&self) -> Option<f64> {
        Some(self.static_gauge_pa(self.static_force_n))
    }
    fn aux_names(&self) -> [&'static str; 3] {
        ["absolute_stroke_m", "orifice_opening", "gas_mass_kg"]
    }
    fn events(&self, m: StrutMotion, out: &mut [f64]) -> usize {
        if out.len() < 2 {
            return 0;
        }
        let s_abs = self.p.static_stroke_m + m.stroke_m;
        out[0] = s_abs;
        out[1] = compression_stop_m(&self.p) - s_abs;
        2
    }
}

/// Which stop a strut at rest sits on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RestStop {
    /// Fully extended: the gas pushes harder than the load.
    TopOut,
    /// At the compression stop ([`compression_stop_m`]): the gas cannot carry the load.
    Compression,
}

/// A strut at rest ([`ActuatedOleo::at_rest`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtRest {
    /// Absolute stroke from full extension \[m\], within `0 ..= compression_stop_m`.
    pub ride_height_m: f64,
    /// The stop it sits on, if any.
    pub stop: Option<RestStop>,
    /// Gas pressure, gauge \[Pa\].
    pub gas_pressure_gauge_pa: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compression_stops_where_the_floating_piston_closes_the_gas_chamber() {
        let p = OleoParams {
            outer_radius_m: 0.045,
            inner_radius_m: 0.035,
            gas_column_m: 0.03,
            static_stroke_m: 0.025,
            stroke_max_m: 0.05,
            end_stop_stiffness_n_per_m: 5e6,
            end_stop_damping_n_s_per_m: 0.0,
            ..Default::default()
        };
        // 30 mm of column over (45/35)² = 1.653 per unit stroke: 18.15 mm past static.
        let closes = 0.025 + 0.03 * (35.0f64 / 45.0).powi(2);
        assert!((compression_stop_m(&p) - closes).abs() < 1e-15);
        assert!((closes - 0.043148).abs() < 1e-6, "{closes}");
        assert_eq!(end_stop(&p, closes - 1e-6, 0.0), (0.0, false));
        let (f, on) = end_stop(&p, closes + 1e-3, 0.0);
        assert!(on && (f - 5e6 * 1e-3).abs() < 1e-6, "{f}");
        // A column long enough leaves the bump stop at stroke_max.
        let long = OleoParams {
            gas_column_m: 0.1,
            ..p
        };
        assert_eq!(compression_stop_m(&long), 0.05);
    }
    use crate::pneumatics::{Iso6358, Reservoir, T_REF_K};

    fn strut(n: f64) -> ActuatedOleo {
        let p = OleoParams {
            polytropic_exponent: n,
            ..OleoParams::THESIS
        };
        let oil = OilParams::THESIS;
        let v = Iso6358::from_nominal_flow(170.0, 0.3, 101_325.0);
        let pn = PneumaticParams {
            temperature_k: T_REF_K,
            fill: v,
            vent: v,
            reservoir: Reservoir {
                volume_m3: 0.005,
                temperature_k: T_REF_K,
            },
            reservoir_gauge_pa: 12e5,
        };
        ActuatedOleo::new(&p, &oil, &pn, 2450.0, 101_325.0)
    }

    /// Integrate the gas states along a prescribed compression s(t) = ds·t/T (RK4).
    fn compress(s: &ActuatedOleo, ds: f64, duration: f64) -> [f64; 4] {
        let mut x = [0.0; 4];
        s.init_internal(&mut x);
        let steps = 20_000;
        let h = duration / steps as f64;
        let rate = ds / duration;
        let f = |t: f64, x: &[f64; 4]| {
            let mut d = [0.0; 4];
            s.evaluate(
                StrutMotion {
                    stroke_m: rate * t,
                    stroke_rate_m_s: rate,
                },
                x,
                &mut d,
            );
            d
        };
        for i in 0..steps {
            let t = i as f64 * h;
            let k1 = f(t, &x);
            let a =
                |k: &[f64; 4], c: f64| core::array::from_fn::<f64, 4, _>(|j| x[j] + c * h * k[j]);
            let k2 = f(t + 0.5 * h, &a(&k1, 0.5));
            let k3 = f(t + 0.5 * h, &a(&k2, 0.5));
            let k4 = f(t + h, &a(&k3, 1.0));
            for j in 0..4 {
                x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        x
    }

    /// Independent areas from the Table 4.7 radii.
    const A_OUTER: f64 = core::f64::consts::PI * 0.045 * 0.045;
    const A_INNER: f64 = core::f64::consts::PI * 0.035 * 0.035;

    #[test]
    fn isothermal_and_adiabatic_compression_follow_p_v_n() {
        for n in [1.0, 1.4] {
            let s = strut(n);
            // The load on the outer bore: p1 = W/A_outer + p_atm (SPEC §2.4).
            let p1 = 2450.0 / A_OUTER + 101_325.0;
            let x = compress(&s, 0.01, 0.5);
            // Closed form: p2 = p1·(V1/V2)ⁿ with V = A_inner·l; 10 mm of stroke moves the
            // floating piston (45/35)²·10 = 16.5 mm: l from 30 mm to 13.5 mm.
            let l2 = 0.03 - A_OUTER / A_INNER * 0.01;
            let expect = p1 * libm::pow(0.03 / l2, n);
            assert!(
                (x[GAS_PRESSURE] / expect - 1.0).abs() < 1e-9,
                "n = {n}: {} vs {expect}",
                x[GAS_PRESSURE]
            );
            assert_eq!(
                x[GAS_MASS],
                s.initial_gas_mass_kg(),
                "valves closed: mass unchanged"
            );
        }
    }

    #[test]
    fn gas_volume_falls_by_the_oil_the_outer_bore_displaces() {
        let s = strut(1.0);
        // At the static stroke the configured 30 mm column in the inner cylinder.
        assert!((s.gas_volume_m3(0.025) - A_INNER * 0.03).abs() < 1e-15);
        // Per metre of stroke the gas loses A_outer of volume (the floating piston moves
        // A_outer/A_inner as far).
        for (a, b) in [(0.0, 0.01), (0.02, 0.03), (0.01, 0.04)] {
            let dv = s.gas_volume_m3(a) - s.gas_volume_m3(b);
            assert!((dv - A_OUTER * (b - a)).abs() < 1e-15, "{a}..{b}: {dv}");
        }
        // Full extension holds L = 30 mm + (45/35)²·25 mm of column; it closes at L·A_i/A_o
        // = 43.1 mm of absolute stroke, inside the 50 mm stroke (the config rule only asks
        // the column to exceed the 25 mm travel, see docs/models.md).
        let l = 0.03 + A_OUTER / A_INNER * 0.025;
        assert!((s.column_full_extension_m() - l).abs() < 1e-15);
        assert!((l * A_INNER / A_OUTER - 0.043_148).abs() < 1e-6);
    }

    #[test]
    fn static_stroke_is_the_ideal_gas_closed_form_on_the_two_areas() {
        let s = strut(1.0);
        let m = s.initial_gas_mass_kg();
        // Charge: p·V/(R·T) with p = W/A_outer + p_atm, V = A_inner·30 mm.
        let p = 2450.0 / A_OUTER + 101_325.0;
        let expect = p * A_INNER * 0.03 / (R_AIR_J_PER_KG_K * T_REF_K);
        assert!((m / expect - 1.0).abs() < 1e-12, "{m} vs {expect}");
        // 350 kg on the same charge: V = m·R·T/p', column l = V/A_inner, stroke
        // s = (L − l)/r.
        let w = 350.0 * 9.8;
        let p2 = w / A_OUTER + 101_325.0;
        let l = m * R_AIR_J_PER_KG_K * T_REF_K / p2 / A_INNER;
        let r = A_OUTER / A_INNER;
        let s_cf = (0.03 + r * 0.025 - l) / r;
        assert!((s.static_stroke_m(w, m) - s_cf).abs() < 1e-12);
        assert!((s.static_gauge_pa(w) - w / A_OUTER).abs() < 1e-9);
        // At rest the evaluated force is zero.
        let mut x = [0.0; 4];
        s.init_internal(&mut x);
        let f = s.evaluate(StrutMotion::default(), &x, &mut [0.0; 4]);
        assert_eq!(f.force_n, 0.0);
        assert!((f.pressure_gauge_pa.unwrap_or(f64::NAN) - 2450.0 / A_OUTER).abs() < 1e-6);
    }

    #[test]
    fn the_twins_strut_has_the_relief_valve_of_the_orifice_law() {
        // The SIL's strut: with a valve (3 bar, 5e-8 m³/(s·Pa)) its force at the static
        // point is the split's pressure on A_outer plus the seal friction, its inertance the
        // orifice's share; without one, the orifice law alone (the thesis unit).
        let bare = strut(1.0);
        let mut s = bare;
        s.p.relief_cracking_pressure_pa = 3e5;
        s.p.relief_rebound_cracking_pressure_pa = 3e5;
        s.p.relief_flow_gain_m3_per_s_pa = 5e-8;
        let mut x = [0.0; 4];
        s.init_internal(&mut x);
        for v in [-2.0, -0.5, 0.02, 0.5, 2.0] {
            let m = StrutMotion {
                stroke_m: 0.0,
                stroke_rate_m_s: v,
            };
            let f = s.evaluate(m, &x, &mut [0.0; 4]);
            let fb = bare.evaluate(m, &x, &mut [0.0; 4]);
            let split = s.orifice().split(v);
            let friction = 40.0 * libm::tanh(v / 0.002);
            assert!((f.force_n - split.dp_pa * A_OUTER - friction).abs() < 1e-6 * f.force_n.abs());
            let inertance = bare.orifice().inertance_kg * split.orifice_share;
            assert!((f.inertance_kg - inertance).abs() < 1e-12, "{v}");
            if v.abs() < 0.05 {
                assert_eq!(f.force_n, fb.force_n, "{v}: below cracking");
            } else {
                assert!(
                    f.force_n.abs() < 0.05 * fb.force_n.abs(),
                    "{v}: {} vs {}",
                    f.force_n,
                    fb.force_n
                );
            }
        }
    }

    #[test]
    fn ride_height_round_trip() {
        let s = strut(1.0);
        // Up to 40 mm: the column closes at 43.1 mm (above).
        for load in [1000.0, 2450.0, 4000.0] {
            for stroke in [0.005, 0.025, 0.04] {
                let m = s.gas_mass_for_stroke_kg(load, stroke);
                assert!(m > 0.0);
                assert!((s.static_stroke_m(load, m) - stroke).abs() < 1e-12);
            }
        }
        // More load, same gas: the strut sits deeper.
        let m = s.initial_gas_mass_kg();
        assert!(s.static_stroke_m(3000.0, m) > s.static_stroke_m(2450.0, m));
    }
}
