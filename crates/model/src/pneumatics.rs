//! Pneumatics of the oleo strut's ride-height system (thesis §7.3.3, App. T; SPEC §2.5):
//! ISO 6358 valve flow, switching valves with delays, and the on-board reservoir.
//!
//! ## ISO 6358 flow
//! Mass flow through a valve from `p1` (upstream, absolute) to `p2`:
//! `q_m = C·p1·ρ0·sqrt(T0/T1)` when choked (`p2/p1 ≤ b`), and
//! `q_m = C·p1·ρ0·sqrt(T0/T1)·sqrt(1 − ((p2/p1 − b)/(1 − b))²)` when subsonic,
//! with the sonic conductance C [m³/(s·Pa)], the critical pressure ratio b, and the ISO 8778
//! reference atmosphere (T0 = 293.15 K, p0 = 100 kPa, ρ0 = 1.185 kg/m³).
//!
//! C comes from the valve's *standard nominal flow* (App. T: 170 l/min ANR), which (Festo's
//! definition, assumed to apply) is measured at p1 = 6 bar gauge, p2 = 5 bar gauge:
//! `C = Qn / (p1·sqrt(1 − ((p2/p1 − b)/(1 − b))²))`, b = 0.3 (assumed, SPEC §2.5). The
//! datasheet's Kv = 0.16 m³/h gives an independent estimate (`C ≈ Kv/(36·… )`, see
//! [`sonic_conductance_from_kv`]) that agrees within 5 % — a test.
//!
//! Flow goes in the direction of the pressure drop (the poppet's "non-reversible" marking
//! concerns its rated direction; reverse flow is not blocked in this model).

/// Specific gas constant of dry air [J/(kg·K)].
pub const R_AIR_J_PER_KG_K: f64 = 287.05;
/// ISO 8778 reference temperature \[K\].
pub const T_REF_K: f64 = 293.15;
/// ISO 8778 reference pressure \[Pa\].
pub const P_REF_PA: f64 = 100_000.0;
/// ISO 8778 reference density [kg/m³].
pub const RHO_REF_KG_M3: f64 = 1.185;

/// An ISO 6358 flow element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iso6358 {
    /// Sonic conductance C [m³/(s·Pa)].
    pub sonic_conductance_m3_per_s_pa: f64,
    /// Critical pressure ratio b [-].
    pub critical_ratio: f64,
}

fn subsonic_factor(ratio: f64, b: f64) -> f64 {
    if ratio <= b {
        1.0
    } else if ratio >= 1.0 {
        0.0
    } else {
        let x = (ratio - b) / (1.0 - b);
        crate::math::sqrt(1.0 - x * x)
    }
}

impl Iso6358 {
    /// From a standard nominal flow [l/min ANR] measured at 6 → 5 bar gauge.
    pub fn from_nominal_flow(
        nominal_flow_l_min: f64,
        critical_ratio: f64,
        atmosphere_abs_pa: f64,
    ) -> Self {
        let q = nominal_flow_l_min / 60_000.0;
        let p1 = 6e5 + atmosphere_abs_pa;
        let p2 = 5e5 + atmosphere_abs_pa;
        let c = q / (p1 * subsonic_factor(p2 / p1, critical_ratio));
        Self {
            sonic_conductance_m3_per_s_pa: c,
            critical_ratio,
        }
    }

    /// Mass flow [kg/s] from `p_a` to `p_b` (absolute \[Pa\]); negative when it flows from b to a.
    /// `t_up_k` is the upstream gas temperature.
    pub fn mass_flow_kg_s(&self, p_a_pa: f64, p_b_pa: f64, t_up_k: f64) -> f64 {
        let (p1, p2, sign) = if p_a_pa >= p_b_pa {
            (p_a_pa, p_b_pa, 1.0)
        } else {
            (p_b_pa, p_a_pa, -1.0)
        };
        if p1 <= 0.0 || p1.is_nan() {
            return 0.0;
        }
        let t = if t_up_k > 0.0 { t_up_k } else { T_REF_K };
        sign * self.sonic_conductance_m3_per_s_pa
            * p1
            * RHO_REF_KG_M3
            * crate::math::sqrt(T_REF_K / t)
            * subsonic_factor(p2 / p1, self.critical_ratio)
    }
}

/// Sonic conductance estimate from a Kv value [m³/h] (water flow at 1 bar drop): the common
/// conversion `C [dm³/(s·bar)] ≈ Kv [m³/h] · 4.0` (VDMA 24575 / Festo engineering note),
/// returned in m³/(s·Pa). Used only as a cross-check of the nominal-flow derivation.
pub fn sonic_conductance_from_kv(kv_m3_h: f64) -> f64 {
    kv_m3_h * 4.0 * 1e-3 / 1e5
}

/// An on/off solenoid valve, normally closed, with switching delays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwitchingValve {
    /// Flow element when open.
    pub flow: Iso6358,
    /// Delay from command on to open \[s\].
    pub on_delay_s: f64,
    /// Delay from command off to closed \[s\].
    pub off_delay_s: f64,
    commanded: bool,
    open: bool,
    switch_at_s: f64,
}

impl SwitchingValve {
    /// A closed valve.
    pub fn new(flow: Iso6358, on_delay_s: f64, off_delay_s: f64) -> Self {
        Self {
            flow,
            on_delay_s,
            off_delay_s,
            commanded: false,
            open: false,
            switch_at_s: f64::INFINITY,
        }
    }
    /// A closed valve of the unit's type (`pneumatics.valve_*`: ISO 6358 conductance from
    /// the nominal flow, switching delays), venting against `atmosphere_abs_pa`.
    pub fn from_params(p: &crate::params::PneumaticsParams, atmosphere_abs_pa: f64) -> Self {
        Self::new(
            Iso6358::from_nominal_flow(
                p.valve_nominal_flow_l_min,
                p.valve_critical_ratio,
                atmosphere_abs_pa,
            ),
            p.valve_on_delay_s,
            p.valve_off_delay_s,
        )
    }
    /// Command on/off at time `t_s`.
    pub fn command(&mut self, t_s: f64, on: bool) {
        if on != self.commanded {
            self.commanded = on;
            self.switch_at_s = t_s
                + if on {
                    self.on_delay_s
                } else {
                    self.off_delay_s
                };
        }
    }
    /// Advance to `t_s`: the valve changes state when its delay has elapsed.
    pub fn update(&mut self, t_s: f64) {
        if t_s >= self.switch_at_s {
            self.open = self.commanded;
            self.switch_at_s = f64::INFINITY;
        }
    }
    /// Whether the valve is open.
    pub fn is_open(&self) -> bool {
        self.open
    }
    /// Whether it is commanded on.
    pub fn is_commanded(&self) -> bool {
        self.commanded
    }
    /// Time of the pending state change \[s\] (∞ when none).
    pub fn pending_switch_s(&self) -> f64 {
        self.switch_at_s
    }
}

/// An isothermal air reservoir: `p = m·R·T/V`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reservoir {
    /// Volume \[m³\].
    pub volume_m3: f64,
    /// Gas temperature \[K\].
    pub temperature_k: f64,
}

impl Reservoir {
    /// Absolute pressure \[Pa\] of `mass_kg` of air.
    pub fn pressure_abs_pa(&self, mass_kg: f64) -> f64 {
        mass_kg * R_AIR_J_PER_KG_K * self.temperature_k / self.volume_m3
    }
    /// Mass \[kg\] at absolute pressure `p_abs_pa`.
    pub fn mass_kg(&self, p_abs_pa: f64) -> f64 {
        p_abs_pa * self.volume_m3 / (R_AIR_J_PER_KG_K * self.temperature_k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_flow_reproduces_itself_and_agrees_with_kv() {
        let v = Iso6358::from_nominal_flow(170.0, 0.3, 101_325.0);
        // Back to volumetric ANR flow at the nominal condition: q_m / ρ0 = 170 l/min.
        let q = v.mass_flow_kg_s(7.01325e5, 6.01325e5, T_REF_K) / RHO_REF_KG_M3 * 60_000.0;
        assert!((q - 170.0).abs() < 1e-9, "{q}");
        let c_kv = sonic_conductance_from_kv(0.16);
        let c = v.sonic_conductance_m3_per_s_pa;
        assert!(
            (c / c_kv - 1.0).abs() < 0.06,
            "C {c:e} vs Kv estimate {c_kv:e}"
        );
    }

    #[test]
    fn choked_and_subsonic_regimes_follow_iso_6358() {
        let v = Iso6358 {
            sonic_conductance_m3_per_s_pa: 6.7e-9,
            critical_ratio: 0.3,
        };
        let p1 = 13e5;
        // Choked: independent of p2 below b·p1.
        let a = v.mass_flow_kg_s(p1, 1e5, T_REF_K);
        let b = v.mass_flow_kg_s(p1, 3.8e5, T_REF_K);
        assert!((a - b).abs() < 1e-15 && (a - 6.7e-9 * p1 * 1.185).abs() < 1e-12);
        // Subsonic: the elliptic law, evaluated here independently.
        let p2 = 9e5;
        let x: f64 = (p2 / p1 - 0.3) / 0.7;
        let expect = 6.7e-9 * p1 * 1.185 * (1.0 - x * x).sqrt();
        assert!((v.mass_flow_kg_s(p1, p2, T_REF_K) - expect).abs() < 1e-15);
        // Reverse and zero drop.
        assert!(v.mass_flow_kg_s(p2, p1, T_REF_K) < 0.0);
        assert_eq!(v.mass_flow_kg_s(p1, p1, T_REF_K), 0.0);
    }

    #[test]
    fn valve_switches_after_its_delays() {
        let mut v = SwitchingValve::new(
            Iso6358 {
                sonic_conductance_m3_per_s_pa: 1e-9,
                critical_ratio: 0.3,
            },
            0.020,
            0.018,
        );
        v.command(1.0, true);
        v.update(1.019);
        assert!(!v.is_open());
        v.update(1.020);
        assert!(v.is_open());
        v.command(2.0, false);
        v.update(2.017);
        assert!(v.is_open());
        v.update(2.018);
        assert!(!v.is_open());
    }
}
