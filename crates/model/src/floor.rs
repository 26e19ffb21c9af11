//! Analytic floor inputs along the wheel's path (SPEC §2.1).
//!
//! Heights are z-up \[m\] as a function of the distance x travelled \[m\]. Every profile is C¹
//! (continuous slope) so that the wheel velocity of the 1-DOF frame is continuous and its
//! acceleration finite — the thesis forms need the wheel acceleration (eq. A.8). Each profile
//! reports its breakpoints (where the second derivative jumps), which the simulation gives the
//! integrator as stop points: an adaptive solver would otherwise step over a short bump that
//! follows a quiet spell.
//!
//! - [`FloorProfile::Bump`]: the thesis worst-case bump, `h/2·(1 − cos(2πξ/L))` for
//!   `0 ≤ ξ ≤ L` (Table 4.1: 10 mm × 20 mm). The thesis' "URP" block is not published; this is
//!   our stand-in.
//! - [`FloorProfile::Step`]: a raised-cosine rise of height h over a short length.
//! - [`FloorProfile::Ramp`]: constant grade between parabolic blends (C¹ corners).
//! - [`FloorProfile::Sine`]: `A·(1 − cos(2πξ/λ))`, a sine of amplitude A about the mean A that
//!   starts with zero slope.

use crate::ModelError;
use core::f64::consts::PI;

/// Height and its spatial derivatives at one point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FloorPoint {
    /// Height z \[m\].
    pub z_m: f64,
    /// Slope dz/dx [-].
    pub slope: f64,
    /// Curvature d²z/dx² [1/m].
    pub curvature_per_m: f64,
}

/// An analytic floor profile; `start_m` is where the feature begins.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FloorProfile {
    /// Flat floor at z = 0.
    Flat,
    /// 1 − cos bump.
    Bump {
        /// Start \[m\].
        start_m: f64,
        /// Height \[m\].
        height_m: f64,
        /// Length \[m\].
        length_m: f64,
    },
    /// Raised-cosine step.
    Step {
        /// Start \[m\].
        start_m: f64,
        /// Height \[m\] (negative for a step down).
        height_m: f64,
        /// Length of the rise \[m\].
        rise_m: f64,
    },
    /// Ramp with parabolic blends.
    Ramp {
        /// Start \[m\].
        start_m: f64,
        /// Total rise \[m\].
        height_m: f64,
        /// Total length including the blends \[m\].
        length_m: f64,
        /// Length of each blend \[m\] (< length/2).
        blend_m: f64,
    },
    /// Periodic `A·(1 − cos)` undulation.
    Sine {
        /// Start \[m\].
        start_m: f64,
        /// Amplitude A \[m\].
        amplitude_m: f64,
        /// Wavelength λ \[m\].
        wavelength_m: f64,
    },
}

impl FloorProfile {
    /// Check the parameters.
    pub fn validate(&self) -> Result<(), ModelError> {
        let ok = |c: bool, m| {
            if c {
                Ok(())
            } else {
                Err(ModelError::InvalidFloor(m))
            }
        };
        match *self {
            FloorProfile::Flat => Ok(()),
            FloorProfile::Bump {
                start_m,
                height_m,
                length_m,
            } => {
                ok(
                    start_m.is_finite() && height_m.is_finite(),
                    "bump start and height must be finite",
                )?;
                ok(
                    length_m > 0.0 && length_m.is_finite(),
                    "bump length must be > 0 m",
                )
            }
            FloorProfile::Step {
                start_m,
                height_m,
                rise_m,
            } => {
                ok(
                    start_m.is_finite() && height_m.is_finite(),
                    "step start and height must be finite",
                )?;
                ok(
                    rise_m > 0.0 && rise_m.is_finite(),
                    "step rise length must be > 0 m",
                )
            }
            FloorProfile::Ramp {
                start_m,
                height_m,
                length_m,
                blend_m,
            } => {
                ok(
                    start_m.is_finite() && height_m.is_finite(),
                    "ramp start and height must be finite",
                )?;
                ok(
                    length_m > 0.0 && length_m.is_finite(),
                    "ramp length must be > 0 m",
                )?;
                ok(
                    blend_m > 0.0 && blend_m < 0.5 * length_m,
                    "ramp blend must be > 0 and < half the ramp length",
                )
            }
            FloorProfile::Sine {
                start_m,
                amplitude_m,
                wavelength_m,
            } => {
                ok(
                    start_m.is_finite() && amplitude_m.is_finite(),
                    "sine start and amplitude must be finite",
                )?;
                ok(
                    wavelength_m > 0.0 && wavelength_m.is_finite(),
                    "sine wavelength must be > 0 m",
                )
            }
        }
    }

    /// Height and derivatives at distance `x_m`.
    pub fn at(&self, x_m: f64) -> FloorPoint {
        self.at_on_branch(x_m, x_m)
    }

    /// Height and derivatives at distance `x_m` of the branch (the smooth piece between two
    /// [breakpoints](Self::breakpoints)) that holds at `branch_x_m`, extended beyond the
    /// piece's ends by its own formula. An integrator that stops at every breakpoint
    /// evaluates each piece on its own branch, so that at a breakpoint it sees the one-sided
    /// value of the piece it integrates (the curvature jumps there) whatever side the rounding
    /// of `x` falls on. `at(x)` is `at_on_branch(x, x)`.
    pub fn at_on_branch(&self, x_m: f64, branch_x_m: f64) -> FloorPoint {
        match *self {
            FloorProfile::Flat => FloorPoint::default(),
            FloorProfile::Bump {
                start_m,
                height_m,
                length_m,
            } => {
                let xi = x_m - start_m;
                let xb = branch_x_m - start_m;
                if xb <= 0.0 || xb >= length_m {
                    return FloorPoint::default();
                }
                let k = 2.0 * PI / length_m;
                FloorPoint {
                    z_m: 0.5 * height_m * (1.0 - crate::math::cos(k * xi)),
                    slope: 0.5 * height_m * k * crate::math::sin(k * xi),
                    curvature_per_m: 0.5 * height_m * k * k * crate::math::cos(k * xi),
                }
            }
            FloorProfile::Step {
                start_m,
                height_m,
                rise_m,
            } => {
                let xi = x_m - start_m;
                let xb = branch_x_m - start_m;
                if xb <= 0.0 {
                    return FloorPoint::default();
                }
                if xb >= rise_m {
                    return FloorPoint {
                        z_m: height_m,
                        ..FloorPoint::default()
                    };
                }
                let k = PI / rise_m;
                FloorPoint {
                    z_m: 0.5 * height_m * (1.0 - crate::math::cos(k * xi)),
                    slope: 0.5 * height_m * k * crate::math::sin(k * xi),
                    curvature_per_m: 0.5 * height_m * k * k * crate::math::cos(k * xi),
                }
            }
            FloorProfile::Ramp {
                start_m,
                height_m,
                length_m,
                blend_m,
            } => {
                let xi = x_m - start_m;
                let xb = branch_x_m - start_m;
                let s = height_m / (length_m - blend_m);
                let c = s / blend_m;
                if xb <= 0.0 {
                    FloorPoint::default()
                } else if xb < blend_m {
                    FloorPoint {
                        z_m: 0.5 * c * xi * xi,
                        slope: c * xi,
                        curvature_per_m: c,
                    }
                } else if xb <= length_m - blend_m {
                    FloorPoint {
                        z_m: s * (xi - 0.5 * blend_m),
                        slope: s,
                        curvature_per_m: 0.0,
                    }
                } else if xb < length_m {
                    let r = length_m - xi;
                    FloorPoint {
                        z_m: height_m - 0.5 * c * r * r,
                        slope: c * r,
                        curvature_per_m: -c,
                    }
                } else {
                    FloorPoint {
                        z_m: height_m,
                        ..FloorPoint::default()
                    }
                }
            }
            FloorProfile::Sine {
                start_m,
                amplitude_m,
                wavelength_m,
            } => {
                let xi = x_m - start_m;
                if branch_x_m - start_m <= 0.0 {
                    return FloorPoint::default();
                }
                let k = 2.0 * PI / wavelength_m;
                FloorPoint {
                    z_m: amplitude_m * (1.0 - crate::math::cos(k * xi)),
                    slope: amplitude_m * k * crate::math::sin(k * xi),
                    curvature_per_m: amplitude_m * k * k * crate::math::cos(k * xi),
                }
            }
        }
    }

    /// Distances where the curvature jumps (integrator stop points); returns the count.
    pub fn breakpoints(&self, out: &mut [f64; 4]) -> usize {
        let pts: &[f64] = &match *self {
            FloorProfile::Flat => [f64::NAN; 4],
            FloorProfile::Bump {
                start_m, length_m, ..
            } => [start_m, start_m + length_m, f64::NAN, f64::NAN],
            FloorProfile::Step {
                start_m, rise_m, ..
            } => [start_m, start_m + rise_m, f64::NAN, f64::NAN],
            FloorProfile::Ramp {
                start_m,
                length_m,
                blend_m,
                ..
            } => [
                start_m,
                start_m + blend_m,
                start_m + length_m - blend_m,
                start_m + length_m,
            ],
            FloorProfile::Sine { start_m, .. } => [start_m, f64::NAN, f64::NAN, f64::NAN],
        };
        let mut n = 0;
        for p in pts.iter().filter(|p| p.is_finite()) {
            out[n] = *p;
            n += 1;
        }
        n
    }

    /// The shortest length over which the profile changes \[m\] (∞ for a flat floor); the
    /// simulation caps its step so that it resolves this feature.
    pub fn shortest_feature_m(&self) -> f64 {
        match *self {
            FloorProfile::Flat => f64::INFINITY,
            FloorProfile::Bump { length_m, .. } => length_m,
            FloorProfile::Step { rise_m, .. } => rise_m,
            FloorProfile::Ramp { blend_m, .. } => blend_m,
            FloorProfile::Sine { wavelength_m, .. } => wavelength_m,
        }
    }

    /// Height after the feature (the level the body settles to) \[m\].
    pub fn final_height_m(&self) -> f64 {
        match *self {
            FloorProfile::Step { height_m, .. } | FloorProfile::Ramp { height_m, .. } => height_m,
            _ => 0.0,
        }
    }

    /// Where the feature starts \[m\] (0 for a flat floor).
    pub fn start_m(&self) -> f64 {
        match *self {
            FloorProfile::Flat => 0.0,
            FloorProfile::Bump { start_m, .. }
            | FloorProfile::Step { start_m, .. }
            | FloorProfile::Ramp { start_m, .. }
            | FloorProfile::Sine { start_m, .. } => start_m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_derivatives(p: FloorProfile, x0: f64, x1: f64) {
        let h = 1e-7;
        let n = 200;
        for i in 1..n {
            let x = x0 + (x1 - x0) * i as f64 / n as f64;
            let mut bp = [0.0; 4];
            let nb = p.breakpoints(&mut bp);
            if bp[..nb].iter().any(|b| (x - b).abs() < 1e-6) {
                continue; // the curvature jumps at breakpoints by design
            }
            let a = p.at(x);
            let fd = (p.at(x + h).z_m - p.at(x - h).z_m) / (2.0 * h);
            let fd2 = (p.at(x + h).slope - p.at(x - h).slope) / (2.0 * h);
            assert!(
                (a.slope - fd).abs() < 1e-6 * (1.0 + a.slope.abs()),
                "{p:?} x={x}"
            );
            assert!(
                (a.curvature_per_m - fd2).abs() < 1e-4 * (1.0 + a.curvature_per_m.abs()),
                "{p:?} x={x}"
            );
        }
    }

    #[test]
    fn derivatives_match_finite_differences_and_profiles_are_c1() {
        let bump = FloorProfile::Bump {
            start_m: 0.1,
            height_m: 0.01,
            length_m: 0.02,
        };
        check_derivatives(bump, 0.0, 0.2);
        let step = FloorProfile::Step {
            start_m: 0.1,
            height_m: 0.01,
            rise_m: 0.005,
        };
        check_derivatives(step, 0.0, 0.2);
        let ramp = FloorProfile::Ramp {
            start_m: 0.1,
            height_m: 0.02,
            length_m: 0.5,
            blend_m: 0.05,
        };
        check_derivatives(ramp, 0.0, 1.0);
        let sine = FloorProfile::Sine {
            start_m: 0.1,
            amplitude_m: 0.005,
            wavelength_m: 0.5,
        };
        check_derivatives(sine, 0.0, 2.0);
        // C¹ at the ramp corners and the ramp reaches its height.
        assert!((ramp.at(0.6).z_m - 0.02).abs() < 1e-15);
        let e = 1e-9;
        for corner in [0.1, 0.15, 0.55, 0.6] {
            assert!((ramp.at(corner - e).slope - ramp.at(corner + e).slope).abs() < 1e-6);
        }
    }

    #[test]
    fn each_branch_gives_the_one_sided_limits_at_its_breakpoints() {
        let (h, l) = (0.01, 0.02);
        let k = 2.0 * PI / l;
        let profiles = [
            FloorProfile::Bump {
                start_m: 0.1,
                height_m: h,
                length_m: l,
            },
            FloorProfile::Step {
                start_m: 0.1,
                height_m: h,
                rise_m: 0.005,
            },
            FloorProfile::Ramp {
                start_m: 0.1,
                height_m: 0.02,
                length_m: 0.5,
                blend_m: 0.05,
            },
            FloorProfile::Sine {
                start_m: 0.1,
                amplitude_m: 0.005,
                wavelength_m: 0.5,
            },
        ];
        let (d, e) = (1e-9, 1e-7);
        for p in profiles {
            let mut bp = [0.0; 4];
            let n = p.breakpoints(&mut bp);
            assert!(n >= 1, "{p:?}");
            for &b in &bp[..n] {
                let left = p.at_on_branch(b, b - d);
                let right = p.at_on_branch(b, b + d);
                // C¹: height and slope agree from both sides.
                assert!((left.z_m - right.z_m).abs() < 1e-15, "{p:?} at {b}");
                assert!((left.slope - right.slope).abs() < 1e-12, "{p:?} at {b}");
                // Each side's curvature is the limit of the pointwise curvature from that side.
                let (l_lim, r_lim) = (p.at(b - e), p.at(b + e));
                let tol =
                    1e-3 * (1.0 + l_lim.curvature_per_m.abs().max(r_lim.curvature_per_m.abs()));
                assert!(
                    (left.curvature_per_m - l_lim.curvature_per_m).abs() < tol,
                    "{p:?} at {b}"
                );
                assert!(
                    (right.curvature_per_m - r_lim.curvature_per_m).abs() < tol,
                    "{p:?} at {b}"
                );
                // And the two differ: it is a breakpoint.
                assert!(
                    (left.curvature_per_m - right.curvature_per_m).abs() > 1e-3,
                    "{p:?} at {b}"
                );
            }
        }
        // The bump's edges in closed form: the curvature jumps from 0 to h/2·(2π/L)² going in
        // and from h/2·(2π/L)² to 0 coming out.
        let bump = profiles[0];
        let jump = 0.5 * h * k * k;
        assert_eq!(bump.at_on_branch(0.1, 0.1 - d).curvature_per_m, 0.0);
        assert!((bump.at_on_branch(0.1, 0.1 + d).curvature_per_m - jump).abs() < 1e-9 * jump);
        assert!((bump.at_on_branch(0.12, 0.12 - d).curvature_per_m - jump).abs() < 1e-9 * jump);
        assert_eq!(bump.at_on_branch(0.12, 0.12 + d).curvature_per_m, 0.0);
    }

    #[test]
    fn bump_has_the_thesis_dimensions() {
        let bump = FloorProfile::Bump {
            start_m: 0.0,
            height_m: 0.01,
            length_m: 0.02,
        };
        assert!((bump.at(0.01).z_m - 0.01).abs() < 1e-15);
        assert_eq!(bump.at(0.03).z_m, 0.0);
        let mut bp = [0.0; 4];
        assert_eq!(bump.breakpoints(&mut bp), 2);
        assert_eq!(bp[1], 0.02);
    }

    #[test]
    fn invalid_profiles_are_rejected() {
        assert!(
            FloorProfile::Bump {
                start_m: 0.0,
                height_m: 0.01,
                length_m: 0.0
            }
            .validate()
            .is_err()
        );
        assert!(
            FloorProfile::Ramp {
                start_m: 0.0,
                height_m: 0.01,
                length_m: 1.0,
                blend_m: 0.6
            }
            .validate()
            .is_err()
        );
        assert!(
            FloorProfile::Sine {
                start_m: 0.0,
                amplitude_m: f64::NAN,
                wavelength_m: 1.0
            }
            .validate()
            .is_err()
        );
    }
}
