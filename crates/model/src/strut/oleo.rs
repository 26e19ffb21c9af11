//! Concept (e): the oleo-pneumatic strut (thesis §4.6, §7.2.1, App. H, Table 4.7; SPEC §2.4).
//!
//! ## The hardware and its areas ([`OleoAreas`]; thesis §7.2.1, Fig. 7.3–7.5)
//! The outer cylinder slides over the inner one; the seal sits in the outer cylinder's bore
//! (radius `outer_radius_m`, 45 mm). The inner cylinder's end is therefore a piston of the
//! *bore's* area `A_outer = π·45² mm²` = 6.362·10⁻³ m²: it carries the load and displaces oil
//! at `Q = A_outer·ṡ` through the orifice plate into the inner cylinder, where the oil pushes
//! the floating piston (area `A_inner = π·35² mm²` = 3.848·10⁻³ m², the gas chamber's) into
//! the gas. A stroke `s` moves the floating piston by `(A_outer/A_inner)·s` = 1.653·s.
//!
//! ## `thesis` form ([`OleoThesis`]) — eq. H.58–H.62 as published
//! - Gas spring (H.8) linearised about `a` (H.15) with the *gauge* pressure P1 = m·g/A_inner
//!   (eq. H.4: 6.37 bar at 250 kg) in Boyle's law (the physical law needs absolute
//!   pressure), and the floating piston moving with the stroke (`Δl = z`, H.6).
//! - Shock loss (H.18–H.23) `F3 = ½·ρ·K_L·A_outer·ż|ż|` with the *piston* velocity ż — the
//!   jet in the orifice is `A_outer/A_o` = 324 times faster, so the published term is
//!   324² ≈ 105 000 times too small; `K_L` is the contraction + squared-expansion sum of H.18.
//! - Laminar friction (H.40–H.45) `ΔP5 = R·(ρ·q)²`, `q = A_outer·ż` — the Hagen–Poiseuille
//!   loss is *linear* in q; the thesis squared it (and used the kinematic viscosity for μ).
//! - Both damping terms are replaced by least-squares trend lines over ±v (H.24–H.57, using
//!   the formula of the thesis' code, Fig. H.14, which has the `n·Σv²` the printed H.29
//!   lacks). The fit range and `a` are not published (VelSetUp.mdl, Fig. H.18): configuration
//!   keys, marked assumed.
//! - Orifice oil inertance `F4 = (ρ·l/A_o)·A_outer²·z̈` (H.39).
//! - The published model is inconsistent in its areas: the spring carries the load on
//!   A_inner (P1 = m·g/A_inner, rate P1·A_inner/l1 = m·g/l1 = 81.7 kN/m at 250 kg), while the
//!   orifice flow and the inertance use A_outer (H.22–H.45). One consistent piston of area
//!   A_outer carries the load at m·g/A_outer = 3.85 bar and, with the floating piston moving
//!   1.653·z, has the gauge-Boyle rate m·g·(A_outer/A_inner)/l1 = 135 kN/m (170.5 kN/m with
//!   absolute pressure, the physical form). The thesis form keeps the published areas.
//!
//! ## `physical` form ([`OleoPhysical`]) — SPEC §2.4
//! - Gas: polytropic `p·Vⁿ = const` on *absolute* pressure in the gas chamber of area
//!   A_inner; `gas_column_m` is the gas column length in that chamber at the static point;
//!   a stroke `s` shortens it to `l1 − (A_outer/A_inner)·s` (gas volume
//!   `A_inner·l1 − A_outer·s`). The static pressure is `m·g/A_outer` gauge (3.85 bar for
//!   250 kg), the static gas-spring rate `n·p_abs·A_outer²/(A_inner·l1)`.
//! - Orifice: `Δp = ρ·Q·|Q|/(2·Cd²·A_o²) + 128·μ·l·Q/(π·d⁴)` with `Q = A_outer·ṡ`, `μ = ρ·ν`,
//!   plus the oil inertance `ρ·l/A_o` on `Q̇` (effective mass `ρ·l·A_outer²/A_o`), the force
//!   on the stroke `Δp·A_outer` ([`OrificeLaw`]).
//! - The load chamber (the outer cylinder's oil) cannot go below the vapour pressure
//!   (cavitation clamp on `A_outer`, flagged).
//! - Seal friction (tanh-smoothed Coulomb) and stiff end stops at 0 and `stroke_max_m`.
//!   With the thesis unit the gas column closes at `l1·A_inner/A_outer` = 18.1 mm of
//!   compression from the static point, before the bump stop 25 mm away: the gas pressure
//!   rises without bound first (the column is floored at 10⁻³·l1 so the model never divides
//!   by zero).
//!
//! With the 5 mm orifice the strut nearly locks at bump velocities: at ṡ = 1 m/s the orifice
//! Δp is ≈ 930 bar (`ρ·(A_outer/A_o)²/(2·Cd²)`). The roller compliance then carries the bump
//! (2-DOF frame).

use super::{Strut, StrutForce, StrutMotion, circle_area_m2};
use crate::params::{OilParams, OleoParams};

/// The areas of the oleo strut from its hardware (SPEC §2.4; thesis §7.2.1, Fig. 7.3–7.5):
/// the one declaration the twin, the design tools and the controller's configuration use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OleoAreas {
    /// Load-bearing and oil-displacing area A_outer = π·`outer_radius_m`² \[m²\] (the seal
    /// sits in the outer cylinder's bore).
    pub piston_m2: f64,
    /// Gas-chamber (floating piston) area A_inner = π·`inner_radius_m`² \[m²\].
    pub gas_m2: f64,
}

impl OleoAreas {
    /// The areas of a strut.
    pub fn of(p: &OleoParams) -> Self {
        Self {
            piston_m2: circle_area_m2(p.outer_radius_m),
            gas_m2: circle_area_m2(p.inner_radius_m),
        }
    }

    /// Floating-piston travel per unit stroke, A_outer/A_inner [-] (1.653 for 45/35 mm).
    pub fn floating_piston_ratio(&self) -> f64 {
        self.piston_m2 / self.gas_m2
    }

    /// Gauge pressure \[Pa\] that carries `load_n` on the piston: `load/A_outer`.
    pub fn static_gauge_pa(&self, load_n: f64) -> f64 {
        load_n / self.piston_m2
    }

    /// The thesis' static gauge pressure P1 = `load/A_inner` \[Pa\] (eq. H.4).
    pub fn thesis_static_gauge_pa(&self, load_n: f64) -> f64 {
        load_n / self.gas_m2
    }

    /// Gas column length \[m\] after a compression `stroke_m` from a point where the column is
    /// `column_m`: `column − (A_outer/A_inner)·stroke` (not floored).
    pub fn gas_column_after_m(&self, column_m: f64, stroke_m: f64) -> f64 {
        column_m - self.floating_piston_ratio() * stroke_m
    }

    /// Gas-spring rate on the stroke [N/m] of a column `column_m` at absolute pressure
    /// `p_abs_pa`, polytropic exponent `n`: `n·p·A_outer²/(A_inner·l)`.
    pub fn gas_rate_n_per_m(&self, n: f64, p_abs_pa: f64, column_m: f64) -> f64 {
        n * p_abs_pa * self.piston_m2 * self.piston_m2 / (self.gas_m2 * column_m)
    }
}

/// The physical orifice law on the stroke (SPEC §2.4): oil flow `Q = A_p·ṡ` through the
/// orifice area `A_o`, `Δp = ρ·Q·|Q|/(2·Cd²·A_o²) + 128·μ·l·Q/(π·d⁴)` with
/// `d = 2·√(A_o/π)`, `μ = ρ·ν`, the force `Δp·A_p`, and the oil inertance `ρ·l/A_o` on `Q̇`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrificeLaw {
    /// Piston (oil-displacing) area A_p \[m²\].
    pub piston_m2: f64,
    /// Orifice area A_o \[m²\].
    pub orifice_m2: f64,
    /// Quadratic coefficient ρ·A_p³/(2·Cd²·A_o²) [N·s²/m²].
    pub quadratic_n_s2_per_m2: f64,
    /// Laminar coefficient A_p²·128·μ·l/(π·d⁴) [N·s/m].
    pub laminar_n_s_per_m: f64,
    /// Oil inertance on the stroke ρ·l·A_p²/A_o \[kg\].
    pub inertance_kg: f64,
    /// The pressure-relief valve beside the orifice (none in the thesis unit).
    pub relief: Relief,
}

/// A pressure-relief (blow-off) valve in the piston, in parallel with the orifice
/// (`strut.oleo.relief_*`): closed while the pressure difference across the orifice plate
/// stays at or below the cracking pressure, above it a flow `Q_r = g·(|Δp| − p_crack)`
/// (the linear pressure-override characteristic of a spring-loaded relief valve), in
/// compression and in rebound, each with its own cracking pressure (a damper's compression
/// and rebound shims are separate). With `g = 0` there is no relief valve (the thesis unit).
///
/// With the orifice's `Δp = a·Q_o·|Q_o| + b·Q_o` and the total flow `Q = Q_o + Q_r` fixed by the
/// stroke, the open valve's orifice flow solves `g·a·x² + (1 + g·b)·x − (|Q| + g·p_crack) = 0`
/// (x = |Q_o|) in closed form ([`Relief::split`]). The pressure is continuous at cracking
/// (there `Q_r = 0`) and grows with slope `1/(g + 1/r_o)` above it instead of the orifice's
/// `r_o = 2·a·|Q_o| + b`.
///
/// The oil inertance is the orifice's (`ρ·l/A_o`) on its share of the flow
/// `φ = Q_o/Q` (1 while the valve is closed, so the force stays continuous): the relief's
/// own passage is taken as short and wide (no inertance of its own) and `φ̇` is neglected
/// (quasi-static split) — assumed, see `docs/improved-unit.md`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Relief {
    /// Cracking pressure p_crack in compression (positive flow) \[Pa\].
    pub cracking_pa: f64,
    /// Cracking pressure in rebound (negative flow) \[Pa\].
    pub rebound_cracking_pa: f64,
    /// Flow gain g \[m³/(s·Pa)\] (0: no relief valve).
    pub gain_m3_per_s_pa: f64,
}

/// The pressure across the orifice plate with the relief valve ([`Relief::split`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReliefSplit {
    /// Pressure difference \[Pa\] (the sign of the flow).
    pub dp_pa: f64,
    /// Share of the flow through the orifice, `Q_o/Q` \[-\] (1 with the valve closed).
    pub orifice_share: f64,
    /// Flow through the relief valve \[m³/s\] (the sign of the flow).
    pub relief_flow_m3_s: f64,
}

impl Relief {
    /// The valve of a strut's parameters.
    pub fn of(p: &OleoParams) -> Self {
        Self {
            cracking_pa: p.relief_cracking_pressure_pa,
            rebound_cracking_pa: p.relief_rebound_cracking_pressure_pa,
            gain_m3_per_s_pa: p.relief_flow_gain_m3_per_s_pa,
        }
    }

    /// True when the strut has a relief valve (positive flow gain).
    pub fn fitted(&self) -> bool {
        self.gain_m3_per_s_pa > 0.0
    }

    /// Split the total flow `q_m3_s` between an orifice of law `Δp = a·Q·|Q| + b·Q`
    /// (`a` \[Pa·s²/m⁶\], `b` \[Pa·s/m³\]) and the valve; `dp_closed_pa` is that law at `q`
    /// (the pressure with the valve closed, computed by the caller).
    pub fn split(&self, q_m3_s: f64, dp_closed_pa: f64, a: f64, b: f64) -> ReliefSplit {
        let g = self.gain_m3_per_s_pa;
        let crack = if q_m3_s < 0.0 {
            self.rebound_cracking_pa
        } else {
            self.cracking_pa
        };
        if g <= 0.0 || crate::math::fabs(dp_closed_pa) <= crack {
            return ReliefSplit {
                dp_pa: dp_closed_pa,
                orifice_share: 1.0,
                relief_flow_m3_s: 0.0,
            };
        }
        let q = crate::math::fabs(q_m3_s);
        let (qa, qb, qc) = (g * a, 1.0 + g * b, q + g * crack);
        // x = (−B + √(B² + 4·A·C))/(2·A), written without the cancellation (and for A = 0).
        let x = 2.0 * qc / (qb + crate::math::sqrt(qb * qb + 4.0 * qa * qc));
        let dp = a * x * x + b * x;
        let sign = if q_m3_s < 0.0 { -1.0 } else { 1.0 };
        ReliefSplit {
            dp_pa: sign * dp,
            orifice_share: if q > 0.0 { (x / q).min(1.0) } else { 1.0 },
            relief_flow_m3_s: sign * (q - x).max(0.0),
        }
    }
}

impl OrificeLaw {
    /// The law of orifice area `orifice_m2` under a piston of area `piston_m2`.
    pub fn new(p: &OleoParams, oil: &OilParams, piston_m2: f64, orifice_m2: f64) -> Self {
        let (a_p, a_o) = (piston_m2, orifice_m2);
        let rho = oil.density_kg_m3;
        let mu = rho * oil.kinematic_viscosity_m2_s;
        // d⁴ of the orifice's diameter d = 2·√(a_o/π), as (d²)² (no power: it runs per step
        // of the twin, whose orifice opening the plunger changes).
        let d2 = 4.0 * a_o / core::f64::consts::PI;
        let cd = p.discharge_coefficient;
        Self {
            piston_m2: a_p,
            orifice_m2: a_o,
            quadratic_n_s2_per_m2: rho * a_p * a_p * a_p / (2.0 * cd * cd * a_o * a_o),
            laminar_n_s_per_m: a_p * a_p * 128.0 * mu * p.orifice_length_m
                / (core::f64::consts::PI * d2 * d2),
            inertance_kg: rho * p.orifice_length_m * a_p * a_p / a_o,
            relief: Relief::of(p),
        }
    }

    /// Orifice force on the stroke \[N\] at stroke rate `rate_m_s` (no inertance), the
    /// relief valve (if fitted) open beside it above its cracking pressure.
    pub fn force_n(&self, rate_m_s: f64) -> f64 {
        let closed = self.quadratic_n_s2_per_m2 * rate_m_s * crate::math::fabs(rate_m_s)
            + self.laminar_n_s_per_m * rate_m_s;
        if !self.relief.fitted() {
            return closed;
        }
        self.split(rate_m_s).dp_pa * self.piston_m2
    }

    /// Orifice pressure drop \[Pa\] at stroke rate `rate_m_s` (no inertance).
    pub fn dp_pa(&self, rate_m_s: f64) -> f64 {
        self.force_n(rate_m_s) / self.piston_m2
    }

    /// The flow split with the relief valve at stroke rate `rate_m_s` ([`Relief::split`]).
    pub fn split(&self, rate_m_s: f64) -> ReliefSplit {
        let a_p = self.piston_m2;
        // The law in the flow Q = A_p·ṡ: Δp = a·Q·|Q| + b·Q.
        let a = self.quadratic_n_s2_per_m2 / (a_p * a_p * a_p);
        let b = self.laminar_n_s_per_m / (a_p * a_p);
        let q = a_p * rate_m_s;
        let closed = self.quadratic_n_s2_per_m2 * rate_m_s * crate::math::fabs(rate_m_s)
            + self.laminar_n_s_per_m * rate_m_s;
        self.relief.split(q, closed / a_p, a, b)
    }

    /// The oil inertance on the stroke at stroke rate `rate_m_s` \[kg\]: the orifice's on its
    /// share of the flow (all of it with the valve closed).
    pub fn inertance_at_kg(&self, rate_m_s: f64) -> f64 {
        if !self.relief.fitted() {
            return self.inertance_kg;
        }
        self.inertance_kg * self.split(rate_m_s).orifice_share
    }
}

/// Least-squares straight line `F ≈ grad·v + intercept` through `n` samples of `f` over
/// `v ∈ [-v_max, v_max]`, with the formula of the thesis' code (Fig. H.14).
pub fn trend_line(f: impl Fn(f64) -> f64, v_max: f64, n: usize) -> (f64, f64) {
    let n = n.max(2);
    let (mut sv, mut sf, mut svf, mut svv) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let v = -v_max + 2.0 * v_max * (i as f64) / ((n - 1) as f64);
        let fv = f(v);
        sv += v;
        sf += fv;
        svf += v * fv;
        svv += v * v;
    }
    let nf = n as f64;
    let grad = (nf * svf - sv * sf) / (nf * svv - sv * sv);
    let intercept = (sf - grad * sv) / nf;
    (grad, intercept)
}

/// Shock-loss coefficient sum K_L of eq. H.18 (as printed: contraction plus squared expansion).
pub fn thesis_shock_loss_coefficient(p: &OleoParams) -> f64 {
    let ratio = (p.orifice_radius_m / p.inner_radius_m) * (p.orifice_radius_m / p.inner_radius_m);
    let expansion = p.flow_type_coefficient * (1.0 - ratio) * (1.0 - ratio);
    -0.609 * ratio + expansion * expansion
}

/// The published linearised oleo model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OleoThesis {
    /// Static gauge pressure P1 = m·g/A_inner \[Pa\] (eq. H.4).
    pub p1_gauge_pa: f64,
    /// Inner cylinder area A_inner \[m²\], on which the thesis carries the load.
    pub inner_area_m2: f64,
    /// Linearised gas-spring rate (H.15) [N/m].
    pub stiffness_n_per_m: f64,
    /// Trend-line damping GRAD1 + GRAD2 [N·s/m].
    pub damping_n_s_per_m: f64,
    /// Shock-loss trend-line slope GRAD1 [N·s/m].
    pub grad_shock_n_s_per_m: f64,
    /// Friction trend-line slope GRAD2 [N·s/m].
    pub grad_friction_n_s_per_m: f64,
    /// Constant force term of H.60 (initial-condition term) \[N\].
    pub constant_n: f64,
    /// Orifice inertance on the stroke (H.39) \[kg\].
    pub inertance_kg: f64,
    /// Piston area A_outer of the published flow and inertance terms \[m²\].
    pub piston_m2: f64,
    /// The pressure-relief valve beside the (linearised) orifice (none in the thesis unit).
    pub relief: Relief,
}

impl OleoThesis {
    /// Build from parameters, static force W = m·g.
    pub fn new(p: &OleoParams, oil: &OilParams, static_force_n: f64) -> Self {
        // The published areas (see the module docs): the spring on A_inner (H.3, H.4), the
        // orifice flow and the inertance on A_outer (H.22–H.45).
        let areas = OleoAreas::of(p);
        let (a_in, a_out) = (areas.gas_m2, areas.piston_m2);
        let a_o = circle_area_m2(p.orifice_radius_m);
        let rho = oil.density_kg_m3;
        let p1 = areas.thesis_static_gauge_pa(static_force_n);
        let l1 = p.gas_column_m;
        let a = p.thesis_linearisation_point_m;
        let k = p1 * a_in * l1 / ((l1 - a) * (l1 - a));
        let f_at_a = p1 * a_in * (l1 / (l1 - a) - 1.0);
        let kl = thesis_shock_loss_coefficient(p);
        let f3 = |v: f64| 0.5 * rho * kl * a_out * v * crate::math::fabs(v);
        let d = 2.0 * p.orifice_radius_m;
        let r_or = 128.0 * oil.kinematic_viscosity_m2_s * p.orifice_length_m
            / (core::f64::consts::PI * crate::math::pow(d, 4.0));
        let f5 = |v: f64| r_or * rho * rho * a_out * a_out * a_out * v * crate::math::fabs(v);
        let (g1, y1) = trend_line(f3, p.thesis_fit_velocity_max_m_s, p.thesis_fit_samples);
        let (g2, y2) = trend_line(f5, p.thesis_fit_velocity_max_m_s, p.thesis_fit_samples);
        Self {
            p1_gauge_pa: p1,
            inner_area_m2: a_in,
            stiffness_n_per_m: k,
            damping_n_s_per_m: g1 + g2,
            grad_shock_n_s_per_m: g1,
            grad_friction_n_s_per_m: g2,
            constant_n: f_at_a - k * a + y1 + y2,
            inertance_kg: rho * p.orifice_length_m / a_o * a_out * a_out,
            piston_m2: a_out,
            relief: Relief::of(p),
        }
    }

    /// The damping force \[N\] and the inertance \[kg\] at stroke rate `rate_m_s`: the
    /// trend-line damping `c·ṡ`, a linear orifice `Δp = (c/A_outer²)·Q` with `Q = A_outer·ṡ`,
    /// and the relief valve beside it above its cracking pressure ([`Relief::split`] with
    /// `a = 0`; the inertance on the orifice's share of the flow).
    pub fn damping_n(&self, rate_m_s: f64) -> (f64, f64) {
        let linear = self.damping_n_s_per_m * rate_m_s;
        if !self.relief.fitted() {
            return (linear, self.inertance_kg);
        }
        let a = self.piston_m2;
        let split = self.relief.split(
            a * rate_m_s,
            linear / a,
            0.0,
            self.damping_n_s_per_m / (a * a),
        );
        (split.dp_pa * a, self.inertance_kg * split.orifice_share)
    }
}

impl Strut for OleoThesis {
    fn evaluate(&self, m: StrutMotion, _i: &[f64], _d: &mut [f64]) -> StrutForce {
        let spring = self.stiffness_n_per_m * m.stroke_m;
        let (damping, inertance_kg) = self.damping_n(m.stroke_rate_m_s);
        let f = spring + self.constant_n + damping;
        let mut out = StrutForce::plain(f);
        out.inertance_kg = inertance_kg;
        out.pressure_gauge_pa = Some(self.p1_gauge_pa + f / self.inner_area_m2);
        out.pressure_area_m2 = self.inner_area_m2;
        out.gas_pressure_gauge_pa = Some(self.p1_gauge_pa + spring / self.inner_area_m2);
        out
    }
    fn static_pressure_gauge_pa(&self) -> Option<f64> {
        Some(self.p1_gauge_pa)
    }
}

/// The oleo strut with nonlinear physics (fixed orifice opening, fixed gas mass).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OleoPhysical {
    /// Piston (A_outer) and gas-chamber (A_inner) areas.
    pub areas: OleoAreas,
    /// Orifice law at the configured opening, on the piston area A_outer.
    pub orifice: OrificeLaw,
    /// Static gas pressure, absolute \[Pa\]: `W/A_outer + p_atm`.
    pub gas_static_abs_pa: f64,
    /// Static load \[N\].
    pub static_force_n: f64,
    p: OleoParams,
    atmosphere_abs_pa: f64,
}

impl OleoPhysical {
    /// Build from parameters, static force W = m·g and the ambient pressure.
    pub fn new(
        p: &OleoParams,
        oil: &OilParams,
        static_force_n: f64,
        atmosphere_abs_pa: f64,
    ) -> Self {
        let areas = OleoAreas::of(p);
        let a_o = circle_area_m2(p.orifice_radius_m) * p.orifice_opening;
        Self {
            areas,
            orifice: OrificeLaw::new(p, oil, areas.piston_m2, a_o),
            gas_static_abs_pa: areas.static_gauge_pa(static_force_n) + atmosphere_abs_pa,
            static_force_n,
            p: *p,
            atmosphere_abs_pa,
        }
    }

    /// Gas column length \[m\] at compression deviation `stroke_m` (floored at 10⁻³ of the
    /// static column so the volume stays positive).
    pub fn gas_column_m(&self, stroke_m: f64) -> f64 {
        let l1 = self.p.gas_column_m;
        self.areas.gas_column_after_m(l1, stroke_m).max(1e-3 * l1)
    }

    /// Gas volume \[m³\] at compression deviation `stroke_m`: `A_inner·l`.
    pub fn gas_volume_m3(&self, stroke_m: f64) -> f64 {
        self.areas.gas_m2 * self.gas_column_m(stroke_m)
    }

    /// Gas pressure, absolute \[Pa\], at compression deviation `stroke_m`.
    pub fn gas_pressure_abs_pa(&self, stroke_m: f64) -> f64 {
        let l1 = self.p.gas_column_m;
        self.gas_static_abs_pa
            * crate::math::pow(l1 / self.gas_column_m(stroke_m), self.p.polytropic_exponent)
    }

    /// Orifice pressure drop \[Pa\] at stroke rate `rate_m_s` (quadratic + laminar, no inertance).
    pub fn orifice_dp_pa(&self, rate_m_s: f64) -> f64 {
        self.orifice.dp_pa(rate_m_s)
    }

    /// Absolute stroke \[m\] (0 = fully extended) for a deviation from static.
    pub fn absolute_stroke_m(&self, stroke_m: f64) -> f64 {
        self.p.static_stroke_m + stroke_m
    }
}

impl Strut for OleoPhysical {
    fn evaluate(&self, m: StrutMotion, _i: &[f64], _d: &mut [f64]) -> StrutForce {
        let a = self.areas.piston_m2;
        let p_gas = self.gas_pressure_abs_pa(m.stroke_m);
        let p_chamber = p_gas + self.orifice_dp_pa(m.stroke_rate_m_s);
        let friction = self.p.seal_friction_n
            * crate::math::tanh(m.stroke_rate_m_s / self.p.friction_smoothing_velocity_m_s);
        let s_abs = self.absolute_stroke_m(m.stroke_m);
        let (stop, in_stop) = end_stop(&self.p, s_abs, m.stroke_rate_m_s);
        let others = friction + stop;
        // Relative to the static gas pressure, which carries the static load exactly: this
        // keeps the force at rest exactly zero (no W − W rounding residue).
        let f = (p_chamber - self.gas_static_abs_pa) * a + others;
        let p_min_gauge = self.p.vapour_pressure_abs_pa - self.atmosphere_abs_pa;
        let mut out = StrutForce::plain(f);
        out.inertance_kg = self.orifice.inertance_at_kg(m.stroke_rate_m_s);
        out.min_force_n = (self.p.vapour_pressure_abs_pa - self.gas_static_abs_pa) * a + others;
        out.pressure_gauge_pa = Some(p_chamber - self.atmosphere_abs_pa);
        out.pressure_area_m2 = a;
        out.min_pressure_gauge_pa = p_min_gauge;
        out.gas_pressure_gauge_pa = Some(p_gas - self.atmosphere_abs_pa);
        out.end_stop = in_stop;
        out.aux = [s_abs, self.p.orifice_opening, 0.0];
        out
    }
    fn static_pressure_gauge_pa(&self) -> Option<f64> {
        Some(self.gas_static_abs_pa - self.atmosphere_abs_pa)
    }
    fn aux_names(&self) -> [&'static str; 3] {
        ["absolute_stroke_m", "orifice_opening", ""]
    }
    fn events(&self, m: StrutMotion, out: &mut [f64]) -> usize {
        if out.len() < 2 {
            return 0;
        }
        let s_abs = self.absolute_stroke_m(m.stroke_m);
        out[0] = s_abs; // top-out stop contact
        out[1] = compression_stop_m(&self.p) - s_abs; // compression stop
        2
    }
}

/// The absolute stroke \[m\] at which compression stops: the bump stop at `stroke_max_m`, or
/// sooner where the floating piston reaches the end of the gas chamber first. The chamber is
/// `gas_column_m` long at `static_stroke_m` and shortens by A_outer/A_inner per unit stroke
/// (SPEC §2.4), so it closes at `static + column·A_inner/A_outer`; past that the oil is
/// locked between the piston and the closed chamber (a hydraulic stop, modelled as stiff as
/// the bump stop). The thesis unit's 30 mm column closes at 43.1 mm, 6.9 mm before its
/// 50 mm stop (`docs/models.md`).
pub fn compression_stop_m(p: &OleoParams) -> f64 {
    let ratio = OleoAreas::of(p).floating_piston_ratio();
    p.stroke_max_m
        .min(p.static_stroke_m + p.gas_column_m / ratio)
}

/// End-stop force at absolute stroke `s_abs` \[N\] (top-out at 0, the compression stop of
/// [`compression_stop_m`]), and whether a stop is in contact.
pub fn end_stop(p: &OleoParams, s_abs: f64, rate: f64) -> (f64, bool) {
    let k = p.end_stop_stiffness_n_per_m;
    let c = p.end_stop_damping_n_s_per_m;
    let s_max = compression_stop_m(p);
    if s_abs < 0.0 {
        ((k * s_abs + c * rate).min(0.0), true)
    } else if s_abs > s_max {
        ((k * (s_abs - s_max) + c * rate).max(0.0), true)
    } else {
        (0.0, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn table_4_7() -> (OleoParams, OilParams) {
        (OleoParams::THESIS, OilParams::THESIS)
    }

    /// Independent areas from the Table 4.7 radii (not through [`OleoAreas`]).
    fn a_outer() -> f64 {
        core::f64::consts::PI * 0.045 * 0.045
    }
    fn a_inner() -> f64 {
        core::f64::consts::PI * 0.035 * 0.035
    }
    const G: f64 = 9.8; // thesis App. I, SPEC §1
    const ATM: f64 = 101_325.0;

    fn force(s: &OleoPhysical, stroke_m: f64, rate_m_s: f64) -> f64 {
        s.evaluate(
            StrutMotion {
                stroke_m,
                stroke_rate_m_s: rate_m_s,
            },
            &[],
            &mut [],
        )
        .force_n
    }

    #[test]
    fn physical_static_pressure_is_m_g_over_the_outer_bore_3_85_bar() {
        // SPEC §2.4: the load sits on A_outer = π·45² mm²: 250·9.8/A_outer = 3.85 bar.
        let (p, oil) = table_4_7();
        let w = 250.0 * G;
        let s = OleoPhysical::new(&p, &oil, w, ATM);
        let bar = s.static_pressure_gauge_pa().unwrap_or(0.0) / 1e5;
        assert!((bar - 3.85).abs() < 0.01, "{bar}");
        assert!((bar - w / a_outer() / 1e5).abs() < 1e-12, "{bar}");
        // In equilibrium at rest: no force, the chamber at the static pressure.
        let f = s.evaluate(StrutMotion::default(), &[], &mut []);
        assert_eq!(f.force_n, 0.0);
        let chamber = f.pressure_gauge_pa.unwrap_or(f64::NAN);
        assert!((chamber - w / a_outer()).abs() < 1e-6, "{chamber}");
        // The static gauge pressure times the piston area is the load again.
        assert!(((s.gas_static_abs_pa - ATM) * a_outer() - w).abs() < 1e-9 * w);
        // The gas chamber's total force (on the smaller floating piston) is less: the oil
        // pressure is the same on both pistons, the areas differ.
        assert!((s.gas_static_abs_pa - ATM) * a_inner() < 0.7 * w);
    }

    #[test]
    fn thesis_static_pressure_stays_6_37_bar_at_250_kg() {
        // Thesis §4.6.3, eq. H.4: P1 = m·g/A_inner = 6.37 bar at 250 kg (g = 9.8).
        let (p, oil) = table_4_7();
        let t = OleoThesis::new(&p, &oil, 250.0 * G);
        assert!(
            (t.p1_gauge_pa / 1e5 - 6.37).abs() < 0.005,
            "{}",
            t.p1_gauge_pa
        );
        assert_eq!(t.static_pressure_gauge_pa(), Some(t.p1_gauge_pa));
        // Its spring (H.15 at a = 0) is P1·A_inner/l1 = m·g/l1: the load on A_inner.
        assert!((t.stiffness_n_per_m - 250.0 * G / 0.03).abs() < 1e-6);
        // The same load on the physical piston: the pressure ratio is the area ratio.
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        let ratio = t.p1_gauge_pa / s.static_pressure_gauge_pa().unwrap_or(f64::NAN);
        assert!((ratio - (45.0f64 / 35.0).powi(2)).abs() < 1e-12, "{ratio}");
    }

    #[test]
    fn a_stroke_moves_the_floating_piston_by_the_area_ratio() {
        // The oil displaced by the 45 mm piston fills the 35 mm inner cylinder: the gas volume
        // falls by A_outer·s, the column by (A_outer/A_inner)·s = (45/35)²·s.
        let (p, oil) = table_4_7();
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        assert!((s.areas.floating_piston_ratio() - 2025.0 / 1225.0).abs() < 1e-12);
        let v0 = s.gas_volume_m3(0.0);
        assert!((v0 - a_inner() * 0.03).abs() < 1e-15);
        for stroke in [-0.01, 0.002, 0.01] {
            let dv = v0 - s.gas_volume_m3(stroke);
            assert!((dv - a_outer() * stroke).abs() < 1e-15, "{stroke}: {dv}");
            let dl = 0.03 - s.gas_column_m(stroke);
            assert!(
                (dl - 2025.0 / 1225.0 * stroke).abs() < 1e-15,
                "{stroke}: {dl}"
            );
        }
        // The column closes at l1·A_inner/A_outer = 18.1 mm of compression: floored there.
        let closing: f64 = 0.03 * 1225.0 / 2025.0;
        assert!((closing - 0.018_148).abs() < 1e-6);
        assert_eq!(s.gas_column_m(closing + 1e-3), 1e-3 * 0.03);
    }

    #[test]
    fn static_gas_rate_is_n_p_abs_a_outer_squared_over_a_inner_l() {
        // Closed form: F = (p(s) − p1)·A_outer with p(s) = p1·(l1/(l1 − r·s))ⁿ, r = A_o/A_i:
        // dF/ds at 0 = n·p1·r·A_outer/l1 = n·p1·A_outer²/(A_inner·l1), against a central
        // difference of the model's force (friction is odd in the rate, zero at rest).
        let (mut p, oil) = table_4_7();
        let w = 250.0 * G;
        for n in [1.0, 1.4] {
            p.polytropic_exponent = n;
            let s = OleoPhysical::new(&p, &oil, w, ATM);
            let p_abs = w / a_outer() + ATM;
            let k = n * p_abs * a_outer() * a_outer() / (a_inner() * 0.03);
            let h = 1e-7;
            let k_fd = (force(&s, h, 0.0) - force(&s, -h, 0.0)) / (2.0 * h);
            assert!((k_fd / k - 1.0).abs() < 1e-6, "n = {n}: {k_fd} vs {k}");
            let k_areas = s.areas.gas_rate_n_per_m(n, p_abs, 0.03);
            assert!((k_areas / k - 1.0).abs() < 1e-12);
        }
        // Isothermal: 170.5 kN/m, 2.09× the thesis' m·g/l1 = 81.7 kN/m.
        let k1 = (w / a_outer() + ATM) * a_outer() * a_outer() / (a_inner() * 0.03);
        assert!((k1 / 1e3 - 170.5).abs() < 0.05, "{k1}");
        assert!(
            (k1 / (w / 0.03) - 2.088).abs() < 0.001,
            "{}",
            k1 / (w / 0.03)
        );
    }

    #[test]
    fn isothermal_gas_spring_obeys_boyle() {
        let (p, oil) = table_4_7();
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        // Half the column -> twice the absolute pressure; the floating piston travels r·s, so
        // half the 30 mm column is a stroke of 15 mm·A_inner/A_outer.
        let stroke = 0.015 * a_inner() / a_outer();
        let p2 = s.gas_pressure_abs_pa(stroke);
        assert!((p2 / s.gas_static_abs_pa - 2.0).abs() < 1e-12, "{p2}");
    }

    #[test]
    fn orifice_drop_is_the_closed_form_with_the_outer_bore_flow() {
        // Q = A_outer·ṡ; Δp = ρ·Q|Q|/(2·Cd²·A_o²) + 128·μ·l·Q/(π·d⁴), μ = ρ·ν; F = Δp·A_outer.
        let (p, oil) = table_4_7();
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        let a_o = core::f64::consts::PI * 0.0025 * 0.0025;
        let mu = 868.0 * 32.2e-6;
        for v in [-1.0, -0.1, 0.1, 1.0] {
            let q = a_outer() * v;
            let dp = 868.0 * q * q.abs() / (2.0 * 0.49 * a_o * a_o)
                + 128.0 * mu * 0.01 * q / (core::f64::consts::PI * 0.005f64.powi(4));
            assert!((s.orifice_dp_pa(v) / dp - 1.0).abs() < 1e-12, "{v}");
            // The strut force at the static point is that drop on A_outer, plus friction.
            let friction = 40.0 * libm::tanh(v / 0.002);
            let f = force(&s, 0.0, v);
            assert!(
                (f - dp * a_outer() - friction).abs() < 1e-9 * f.abs(),
                "{v}: {f}"
            );
        }
        // Hundreds of bar at 1 m/s: the jet is (45/2.5)² = 324 times the piston velocity.
        let jet = 868.0 * 324.0f64.powi(2) / (2.0 * 0.49);
        assert!((jet / 1e5 - 929.8).abs() < 0.1, "{}", jet / 1e5);
        assert!(s.orifice_dp_pa(1.0) / 1e5 > 900.0);
    }

    #[test]
    fn physical_inertance_is_the_thesis_h39_inertance() {
        // Both now use A_outer: ρ·l·A_outer²/A_o = 17.9 kg (H.39).
        let (p, oil) = table_4_7();
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        let t = OleoThesis::new(&p, &oil, 250.0 * G);
        let a_o = core::f64::consts::PI * 0.0025 * 0.0025;
        let expect = 868.0 * 0.01 * a_outer() * a_outer() / a_o;
        assert!((s.orifice.inertance_kg / expect - 1.0).abs() < 1e-12);
        assert!((t.inertance_kg / expect - 1.0).abs() < 1e-12);
        assert!((expect - 17.89).abs() < 0.01, "{expect}");
        let f = s.evaluate(StrutMotion::default(), &[], &mut []);
        assert_eq!(f.pressure_area_m2, s.areas.piston_m2);
    }

    #[test]
    fn trend_line_of_an_odd_quadratic_is_three_quarters_v_max() {
        // Closed form: least squares of v|v| on uniform [-V, V] has slope 3V/4 (continuous limit)
        // and zero intercept.
        let (g, y) = trend_line(|v| v * v.abs(), 2.0, 100_001);
        assert!((g - 1.5).abs() < 1e-4, "{g}");
        assert!(y.abs() < 1e-9);
        // A straight line is reproduced exactly.
        let (g, y) = trend_line(|v| 3.0 * v + 2.0, 1.0, 7);
        assert!((g - 3.0).abs() < 1e-12 && (y - 2.0).abs() < 1e-12);
    }

    #[test]
    fn thesis_shock_term_is_far_below_the_jet_velocity_term() {
        // The published F3 uses the piston velocity: at 1 m/s it is ~3 N, the jet-velocity
        // orifice force (same area, Cd = 0.7) is ~6·10⁵ N.
        let (p, oil) = table_4_7();
        let kl = thesis_shock_loss_coefficient(&p);
        let a_out = circle_area_m2(p.outer_radius_m);
        let f3 = 0.5 * 868.0 * kl * a_out;
        assert!(f3 > 2.0 && f3 < 4.0, "{f3}");
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        assert!(s.orifice.quadratic_n_s2_per_m2 / f3 > 1e5);
    }

    #[test]
    fn cavitation_floor_is_the_vapour_pressure_on_the_outer_bore() {
        let (p, oil) = table_4_7();
        let w = 250.0 * G;
        let s = OleoPhysical::new(&p, &oil, w, ATM);
        let f = s.evaluate(
            StrutMotion {
                stroke_m: 0.0,
                stroke_rate_m_s: -1.0,
            },
            &[],
            &mut [],
        );
        assert!(
            f.force_n < f.min_force_n,
            "fast extension demands more pull than the oil can give"
        );
        // The floor: the chamber at 2 kPa abs instead of W/A_outer + p_atm, on A_outer,
        // plus the (full, −40 N) seal friction.
        let floor = (2000.0 - (w / a_outer() + ATM)) * a_outer() - 40.0 * libm::tanh(500.0);
        assert!(
            (f.min_force_n - floor).abs() < 1e-9 * w,
            "{}",
            f.min_force_n
        );
        assert!((f.min_pressure_gauge_pa - (2000.0 - ATM)).abs() < 1e-9);
    }

    #[test]
    fn absolute_pressure_makes_the_physical_spring_stiffer_than_gauge_boyle() {
        // Same hardware areas, gauge vs absolute pressure in Boyle's law: the rate ratio is
        // p_abs/p_gauge = 1.263 at 3.85 bar gauge (the thesis' own 1.16 was at 6.37 bar).
        let (p, oil) = table_4_7();
        let w = 250.0 * G;
        let s = OleoPhysical::new(&p, &oil, w, ATM);
        let k_phys = (force(&s, 1e-7, 0.0) - force(&s, -1e-7, 0.0)) / 2e-7;
        let p_gauge = w / a_outer();
        let k_gauge_boyle = p_gauge * a_outer() * a_outer() / (a_inner() * 0.03);
        let ratio = k_phys / k_gauge_boyle;
        assert!((ratio - (p_gauge + ATM) / p_gauge).abs() < 1e-6, "{ratio}");
        assert!((ratio - 1.263).abs() < 0.001, "{ratio}");
    }

    /// The thesis strut with a relief valve: cracking at `crack_pa`, flow gain `g`.
    fn with_relief(crack_pa: f64, g: f64) -> (OleoParams, OilParams) {
        let (mut p, oil) = table_4_7();
        p.relief_cracking_pressure_pa = crack_pa;
        p.relief_rebound_cracking_pressure_pa = crack_pa;
        p.relief_flow_gain_m3_per_s_pa = g;
        (p, oil)
    }

    /// The pressure across the plate for a total flow `q` by bisection on Δp, from the two
    /// laws alone (independent of the closed form): `Q_o(Δp)` inverts `Δp = a·Q_o² + b·Q_o`,
    /// `Q_r = g·(Δp − p_crack)⁺`, and `Q_o + Q_r = q` (q ≥ 0).
    fn dp_by_bisection(q: f64, a: f64, b: f64, crack: f64, g: f64) -> f64 {
        let q_o = |dp: f64| {
            if a == 0.0 {
                dp / b
            } else {
                (-b + (b * b + 4.0 * a * dp).sqrt()) / (2.0 * a)
            }
        };
        let total = |dp: f64| q_o(dp) + g * (dp - crack).max(0.0);
        let (mut lo, mut hi) = (0.0, 1e12);
        for _ in 0..400 {
            let mid = 0.5 * (lo + hi);
            if total(mid) < q { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn no_relief_flow_below_the_cracking_pressure() {
        // 10 bar cracking: below it the orifice law alone, the whole flow through the orifice.
        let (p, oil) = with_relief(10e5, 2.5e-8);
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        let (bare_p, _) = table_4_7();
        let bare = OleoPhysical::new(&bare_p, &oil, 250.0 * G, ATM);
        // The orifice reaches 10 bar near ṡ = √(10/929.8) = 0.104 m/s.
        for v in [-0.09, -0.01, 0.0, 0.01, 0.05, 0.09] {
            let split = s.orifice.split(v);
            assert!(split.dp_pa.abs() <= 10e5, "{v}: {}", split.dp_pa);
            assert_eq!(split.relief_flow_m3_s, 0.0, "{v}");
            assert_eq!(split.orifice_share, 1.0, "{v}");
            assert_eq!(s.orifice_dp_pa(v), bare.orifice_dp_pa(v), "{v}");
            assert_eq!(force(&s, 0.0, v), force(&bare, 0.0, v), "{v}");
        }
    }

    #[test]
    fn above_cracking_the_flows_add_up_to_the_displaced_oil_at_the_closed_form_pressure() {
        // Q = A_outer·ṡ = Q_o + Q_r with Δp = a·Q_o² + b·Q_o and Q_r = g·(Δp − p_crack),
        // against a bisection on Δp of the same two laws.
        let (crack, g) = (10e5, 2.5e-8);
        let (p, oil) = with_relief(crack, g);
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        let a_o = core::f64::consts::PI * 0.0025 * 0.0025;
        let a = 868.0 / (2.0 * 0.49 * a_o * a_o);
        let b = 128.0 * 868.0 * 32.2e-6 * 0.01 / (core::f64::consts::PI * 0.005f64.powi(4));
        for v in [0.2, 0.5, 1.0, 2.0, -0.3, -2.0] {
            let q = a_outer() * v;
            let split = s.orifice.split(v);
            let dp = dp_by_bisection(q.abs(), a, b, crack, g);
            assert!(
                (split.dp_pa.abs() / dp - 1.0).abs() < 1e-9,
                "{v}: {} vs {dp}",
                split.dp_pa
            );
            assert_eq!(split.dp_pa.signum(), v.signum(), "{v}");
            let q_r = g * (dp - crack);
            assert!(
                (split.relief_flow_m3_s.abs() / q_r - 1.0).abs() < 1e-6,
                "{v}"
            );
            let q_o = q.abs() - q_r;
            assert!((split.orifice_share - q_o / q.abs()).abs() < 1e-6, "{v}");
            // The force is that pressure on A_outer (plus the seal friction).
            let friction = 40.0 * libm::tanh(v / 0.002);
            assert!((force(&s, 0.0, v) - split.dp_pa * a_outer() - friction).abs() < 1e-6);
            // Far below the orifice alone: at 2 m/s ≈ 3700 bar without the valve.
            assert!(split.dp_pa.abs() < s.orifice_dp_pa(0.0).abs() + crack + q.abs() / g);
        }
        let locked = OleoPhysical::new(&table_4_7().0, &oil, 250.0 * G, ATM);
        assert!(locked.orifice_dp_pa(2.0) / 1e5 > 3000.0);
        assert!(s.orifice_dp_pa(2.0) / 1e5 < 10.0 + a_outer() * 2.0 / g / 1e5);
    }

    #[test]
    fn compression_and_rebound_crack_at_their_own_pressures() {
        // 10 bar in compression, 2 bar in rebound: at ±0.09 m/s the orifice alone makes
        // ≈ 7.5 bar (under 10, over 2), so only the rebound valve opens, at the pressure of
        // the bisection with the rebound's cracking pressure.
        let (crack, rebound, g) = (10e5, 2e5, 2.5e-8);
        let (mut p, oil) = with_relief(crack, g);
        p.relief_rebound_cracking_pressure_pa = rebound;
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        let (bare_p, _) = table_4_7();
        let bare = OleoPhysical::new(&bare_p, &oil, 250.0 * G, ATM);
        let a_o = core::f64::consts::PI * 0.0025 * 0.0025;
        let a = 868.0 / (2.0 * 0.49 * a_o * a_o);
        let b = 128.0 * 868.0 * 32.2e-6 * 0.01 / (core::f64::consts::PI * 0.005f64.powi(4));
        let v = 0.09;
        assert!(bare.orifice_dp_pa(v).abs() > rebound && bare.orifice_dp_pa(v).abs() < crack);
        let up = s.orifice.split(v);
        assert_eq!(up.relief_flow_m3_s, 0.0);
        assert_eq!(up.dp_pa, bare.orifice.split(v).dp_pa);
        let down = s.orifice.split(-v);
        assert!(down.relief_flow_m3_s < 0.0, "{down:?}");
        let dp = dp_by_bisection(a_outer() * v, a, b, rebound, g);
        assert!(
            (down.dp_pa / -dp - 1.0).abs() < 1e-9,
            "{} vs {dp}",
            down.dp_pa
        );
        assert!(down.dp_pa.abs() < bare.orifice_dp_pa(-v).abs());
    }

    #[test]
    fn the_force_and_the_inertance_are_continuous_at_cracking() {
        // The rate at which the orifice alone reaches the cracking pressure, by bisection;
        // just below and above it force and inertance agree to first order in the step.
        let (crack, g) = (10e5, 2.5e-8);
        let (p, oil) = with_relief(crack, g);
        let s = OleoPhysical::new(&p, &oil, 250.0 * G, ATM);
        let (bare_p, _) = table_4_7();
        let bare = OleoPhysical::new(&bare_p, &oil, 250.0 * G, ATM);
        for sign in [1.0, -1.0] {
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if bare.orifice_dp_pa(mid) < crack {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            let v_c = sign * 0.5 * (lo + hi);
            let h = 1e-7;
            let (below, above) = (v_c - sign * h, v_c + sign * h);
            let ev = |v: f64| {
                s.evaluate(
                    StrutMotion {
                        stroke_m: 0.0,
                        stroke_rate_m_s: v,
                    },
                    &[],
                    &mut [],
                )
            };
            let (fb, fa) = (ev(below), ev(above));
            // The slope of the closed law there is ≈ 2·K·v_c ≈ 2·10⁵ N per m/s: h of it.
            assert!(
                (fa.force_n - fb.force_n).abs() < 1.0,
                "{sign}: {} vs {}",
                fb.force_n,
                fa.force_n
            );
            assert!((fa.inertance_kg - fb.inertance_kg).abs() < 1e-3, "{sign}");
            assert_eq!(fb.inertance_kg, bare.orifice.inertance_kg);
            // Well above cracking the relief takes most of the flow, and the inertance with it.
            let far = ev(sign * 2.0);
            assert!(
                far.inertance_kg < 0.2 * bare.orifice.inertance_kg,
                "{}",
                far.inertance_kg
            );
        }
    }

    #[test]
    fn the_thesis_form_with_a_relief_is_the_linear_closed_form() {
        // Linear orifice (a = 0): Q_o = Δp/R with R = c/A_outer², so above cracking
        // Δp = (Q + g·p_crack)/(1/R + g), the force Δp·A_outer; below it c·ṡ.
        let (crack, g) = (2e5, 1e-8);
        let (p, oil) = with_relief(crack, g);
        let t = OleoThesis::new(&p, &oil, 250.0 * G);
        let bare = OleoThesis::new(&table_4_7().0, &oil, 250.0 * G);
        let c = t.damping_n_s_per_m;
        let r = c / (a_outer() * a_outer());
        for v in [0.001, 0.01, 0.1, 0.5, -0.5] {
            let q = a_outer() * v;
            let dp_lin = r * q;
            let expect = if dp_lin.abs() <= crack {
                dp_lin
            } else {
                v.signum() * (q.abs() + g * crack) / (1.0 / r + g)
            };
            let (f, m) = t.damping_n(v);
            assert!(
                (f - expect * a_outer()).abs() < 1e-9 * f.abs().max(1.0),
                "{v}: {f}"
            );
            let share = (expect.abs() / r) / q.abs();
            assert!((m - bare.inertance_kg * share.min(1.0)).abs() < 1e-9, "{v}");
            let d = |x: &OleoThesis| {
                x.evaluate(
                    StrutMotion {
                        stroke_m: 0.0,
                        stroke_rate_m_s: v,
                    },
                    &[],
                    &mut [],
                )
                .force_n
            };
            assert!((d(&t) - d(&bare) - (f - c * v)).abs() < 1e-6, "{v}");
        }
        // Without the valve the published term exactly.
        assert_eq!(
            bare.damping_n(0.3),
            (bare.damping_n_s_per_m * 0.3, bare.inertance_kg)
        );
    }
}
