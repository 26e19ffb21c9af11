//! Inverse strut model: requested damping coefficient → orifice area.
//!
//! The orifice law of the physical strut model (SPEC §2.4, `sdu-model` `OleoPhysical`):
//!
//! `Δp = ρ·Q·|Q| / (2·Cd²·A_o²) + 128·μ·l·Q / (π·d⁴)`, `Q = A_p·ṡ`, `d = 2·√(A_o/π)`, `μ = ρ·ν`,
//! where `A_p` is the load-bearing, oil-displacing area: the outer cylinder's bore, in which
//! the seal sits (SPEC §2.4, `sdu_model::strut::OleoAreas::piston_m2`).
//!
//! With `d⁴ = 16·A_o²/π²` the laminar term is `8·π·μ·l·Q / A_o²`, so *both* terms scale with
//! `1/A_o²` and the law inverts in closed form. The strut force `F = Δp·A_p` over the
//! stroke rate gives the strut's damping coefficient
//!
//! `c(A_o, ṡ) = A_p²·(ρ·A_p·|ṡ|/(2·Cd²) + 8·π·μ·l) / A_o²`, hence
//! `A_o = A_p·√((ρ·A_p·|ṡ|/(2·Cd²) + 8·π·μ·l) / c)`.
//!
//! The coefficient is finite at `ṡ = 0` (laminar limit), so no division by a vanishing
//! stroke rate occurs. The oil inertance (a mass, not a damping) and the gas spring are not
//! part of the damping request and are left out. With the thesis orifice under the 45 mm
//! bore the full-open coefficient is ≈ 737 + 591 500·|ṡ| N·s/m (59.9 kN·s/m at 0.1 m/s) and
//! the plunger's 10 % area multiplies it by 100: the achievable band is narrow in the sense
//! that at bump velocities even full open is very firm (SPEC §2.4: the strut nearly locks).

use sdu_params::Params;

use super::DampingRequest;

/// Orifice and oil, as the twin's physical strut (thesis Table 4.7, SPEC §1). The ranges
/// are what the inverse model needs of the hardware (`crate::plant_values::PlantValues`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OrificeParams {
    /// Radius of the load-bearing, oil-displacing piston — the outer cylinder's bore, where
    /// the seal sits (`strut.oleo.outer_radius_m`): 0.045 m.
    #[param(
        default = 0.045,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.7, §7.2.1; SPEC §2.4"
    )]
    pub piston_radius_m: f64,
    /// Orifice radius at full opening: 0.0025 m.
    #[param(
        default = 0.0025,
        unit = "m",
        range = "[1e-5, 0.5]",
        source = "thesis Table 4.7"
    )]
    pub orifice_radius_m: f64,
    /// Orifice length: 0.010 m.
    #[param(
        default = 0.01,
        unit = "m",
        range = "[1e-4, 1]",
        source = "thesis Table 4.7"
    )]
    pub orifice_length_m: f64,
    /// Discharge coefficient Cd: 0.7 (below 0.1 the sharp-edged orifice model does not hold).
    #[param(
        default = 0.7,
        unit = "-",
        range = "[0.1, 1]",
        source = "SPEC §1, assumed"
    )]
    pub discharge_coefficient: f64,
    /// Oil density: 868 kg/m³ (ISO VG 32).
    #[param(
        default = 868.0,
        unit = "kg/m³",
        range = "[100, 2000]",
        source = "thesis Table 4.7"
    )]
    pub oil_density_kg_m3: f64,
    /// Oil kinematic viscosity: 32.2e-6 m²/s (ISO VG 32, 40 °C).
    #[param(
        default = 32.2e-6,
        unit = "m²/s",
        range = "[1e-7, 1e-2]",
        source = "thesis Table 4.7"
    )]
    pub oil_kinematic_viscosity_m2_s: f64,
    /// Smallest orifice area at full plunger travel, fraction of full: 0.1 (never closed, never full).
    #[param(
        default = 0.1,
        unit = "-",
        range = "[0.01, 0.99]",
        source = "SPEC §1, §7.2.1, App. M; law assumed"
    )]
    pub min_area_fraction: f64,
}

/// Whether a request was clipped by the orifice's range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Saturation {
    /// Within range.
    None,
    /// Softer than full opening can give: clipped to full open.
    Softest,
    /// Firmer than the smallest opening can give: clipped to the minimum area.
    Firmest,
}

/// The orifice opening to command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpeningCommand {
    /// Orifice area as a fraction of the full area \[-\], in `min_area_fraction..=1`.
    pub fraction: f64,
    /// Whether the request was clipped.
    pub saturation: Saturation,
    /// The strut coefficient this opening gives at the present stroke rate \[N·s/m\].
    pub coefficient_n_s_per_m: f64,
}

/// The inverse orifice model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseStrut {
    /// Load-bearing, oil-displacing area A_p (the outer bore) \[m²\].
    pub piston_area_m2: f64,
    /// Full orifice area \[m²\].
    pub full_area_m2: f64,
    /// Smallest area fraction \[-\].
    pub min_area_fraction: f64,
    /// Quadratic (jet) coefficient ρ·A_p³/(2·Cd²) \[N·s²·m²\]: `c·A_o² = this·|ṡ| + laminar`.
    pub quadratic_n_s2_m2: f64,
    /// Laminar coefficient 8·π·μ·l·A_p² \[N·s·m³\].
    pub laminar_n_s_m3: f64,
}

impl InverseStrut {
    /// Build from the orifice parameters.
    pub fn new(p: &OrificeParams) -> Self {
        let pi = core::f64::consts::PI;
        let a_p = pi * p.piston_radius_m * p.piston_radius_m;
        let mu = p.oil_density_kg_m3 * p.oil_kinematic_viscosity_m2_s;
        let cd = p.discharge_coefficient;
        Self {
            piston_area_m2: a_p,
            full_area_m2: pi * p.orifice_radius_m * p.orifice_radius_m,
            min_area_fraction: p.min_area_fraction,
            quadratic_n_s2_m2: p.oil_density_kg_m3 * a_p * a_p * a_p / (2.0 * cd * cd),
            laminar_n_s_m3: 8.0 * pi * mu * p.orifice_length_m * a_p * a_p,
        }
    }

    /// Strut damping coefficient \[N·s/m\] of orifice area `area_m2` at stroke rate `rate_m_s`.
    pub fn coefficient_n_s_per_m(&self, area_m2: f64, rate_m_s: f64) -> f64 {
        (self.quadratic_n_s2_m2 * rate_m_s.abs() + self.laminar_n_s_m3) / (area_m2 * area_m2)
    }

    /// Orifice damping force \[N\] (+ resisting compression) at `area_m2`, `rate_m_s`.
    pub fn force_n(&self, area_m2: f64, rate_m_s: f64) -> f64 {
        self.coefficient_n_s_per_m(area_m2, rate_m_s) * rate_m_s
    }

    /// Unclipped orifice area \[m²\] that gives strut coefficient `c` at `rate_m_s`
    /// (`+∞` for `c ≤ 0`).
    pub fn area_for_coefficient_m2(&self, c_n_s_per_m: f64, rate_m_s: f64) -> f64 {
        if c_n_s_per_m <= 0.0 {
            return f64::INFINITY;
        }
        libm::sqrt((self.quadratic_n_s2_m2 * rate_m_s.abs() + self.laminar_n_s_m3) / c_n_s_per_m)
    }

    /// The opening for a law's request at strut stroke rate `strut_rate_m_s`. A coefficient
    /// request is at the wheel; the strut coefficient is `c / motion_ratio²`. Non-finite
    /// requests give full open (softest, the fail-safe direction of this strut).
    pub fn command(
        &self,
        request: DampingRequest,
        strut_rate_m_s: f64,
        motion_ratio: f64,
    ) -> OpeningCommand {
        let lo = self.min_area_fraction;
        let rate = if strut_rate_m_s.is_finite() {
            strut_rate_m_s
        } else {
            0.0
        };
        let (fraction, saturation) = match request {
            DampingRequest::Opening(f) => {
                if f.is_nan() {
                    (1.0, Saturation::Softest)
                } else if f < lo {
                    (lo, Saturation::Firmest)
                } else if f > 1.0 {
                    (1.0, Saturation::Softest)
                } else {
                    (f, Saturation::None)
                }
            }
            DampingRequest::Coefficient(c) => {
                let c_strut = c / (motion_ratio * motion_ratio);
                let f = self.area_for_coefficient_m2(c_strut, rate) / self.full_area_m2;
                if f.is_nan() || f >= 1.0 {
                    (1.0, Saturation::Softest)
                } else if f <= lo {
                    (lo, Saturation::Firmest)
                } else {
                    (f, Saturation::None)
                }
            }
        };
        OpeningCommand {
            fraction,
            saturation,
            coefficient_n_s_per_m: self.coefficient_n_s_per_m(fraction * self.full_area_m2, rate),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_numbers_of_the_thesis_orifice() {
        let s = InverseStrut::new(&OrificeParams::THESIS);
        // A_p/A_o = (45/2.5)² = 324 (the outer bore over the orifice, SPEC §2.4).
        assert!((s.piston_area_m2 / s.full_area_m2 - 324.0).abs() < 1e-9);
        // Full open at 0.1 m/s: A_p²/A_o²·(ρ·A_p·0.1/(2·0.49) + 8π·ρν·l), with A_p = π·45².
        let a_p = core::f64::consts::PI * 0.045 * 0.045;
        let expect = 324.0f64
            * 324.0
            * (868.0 * a_p * 0.1 / 0.98 + 8.0 * core::f64::consts::PI * 868.0 * 32.2e-6 * 0.01);
        let c = s.coefficient_n_s_per_m(s.full_area_m2, 0.1);
        assert!((c / expect - 1.0).abs() < 1e-12, "{c} vs {expect}");
        // By hand: 324²·(0.5635 + 0.0070) = 59 890 N·s/m.
        assert!((c - 59_890.0).abs() < 10.0, "{c}");
        // 10 % area: 100× the coefficient.
        let c10 = s.coefficient_n_s_per_m(0.1 * s.full_area_m2, 0.1);
        assert!((c10 / c - 100.0).abs() < 1e-9);
    }

    #[test]
    fn inverse_is_exact_within_range() {
        let s = InverseStrut::new(&OrificeParams::THESIS);
        for &rate in &[-0.5, -0.02, 0.0, 0.003, 0.1, 1.0] {
            for &f in &[0.1001, 0.25, 0.5, 0.999] {
                let c = s.coefficient_n_s_per_m(f * s.full_area_m2, rate);
                let cmd = s.command(DampingRequest::Coefficient(c), rate, 1.0);
                assert_eq!(cmd.saturation, Saturation::None);
                assert!((cmd.fraction / f - 1.0).abs() < 1e-12);
                assert!((cmd.coefficient_n_s_per_m / c - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn clipping_and_motion_ratio() {
        let s = InverseStrut::new(&OrificeParams::THESIS);
        let soft = s.command(DampingRequest::Coefficient(0.0), 0.1, 1.0);
        assert_eq!((soft.fraction, soft.saturation), (1.0, Saturation::Softest));
        let soft = s.command(DampingRequest::Coefficient(f64::NAN), 0.1, 1.0);
        assert_eq!(soft.fraction, 1.0);
        let firm = s.command(DampingRequest::Coefficient(1e12), 0.1, 1.0);
        assert_eq!((firm.fraction, firm.saturation), (0.1, Saturation::Firmest));
        let o = s.command(DampingRequest::Opening(0.05), 0.1, 1.0);
        assert_eq!((o.fraction, o.saturation), (0.1, Saturation::Firmest));
        let o = s.command(DampingRequest::Opening(0.4), 0.1, 1.0);
        assert_eq!((o.fraction, o.saturation), (0.4, Saturation::None));
        // Motion ratio 2: the wheel coefficient c is c/4 at the strut.
        let c_strut = s.coefficient_n_s_per_m(0.5 * s.full_area_m2, 0.05);
        let cmd = s.command(DampingRequest::Coefficient(4.0 * c_strut), 0.05, 2.0);
        assert!((cmd.fraction - 0.5).abs() < 1e-12);
    }
}
