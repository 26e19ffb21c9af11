//! Floor maps for the full vehicle (SPEC §2.1): a height field `z(x, y, t)` in world
//! coordinates (x forward at the start, y left, z up), sampled under each wheel's contact
//! point.
//!
//! A [`Floor`] is a sum of [`FloorFeature`]s on a flat datum `z = 0`:
//! - [`FloorFeature::Plate`]: height `h` over a rectangle, raised-cosine edges of width
//!   `edge_m` outside it (C¹); a **pit** is a plate of negative height ([`FloorFeature::pit`]).
//! - [`FloorFeature::Strip`]: an analytic profile of `sdu_model::floor` along x (bump, step,
//!   **ramp**, sine) over a lateral band `y_min..y_max` (infinite for the full width) with
//!   raised-cosine side edges — e.g. the thesis bump under one wheel track, or a ramp across
//!   the floor ([`FloorFeature::ramp`]).
//! - [`FloorFeature::Twist`]: a round pad under one wheel that rises by `h` (±10 mm for
//!   objective 3) in time, from `start_s` over `ramp_s` (raised cosine): one corner of the
//!   floor jacked up under a standing (or slowly moving) vehicle. Flat top of radius
//!   `radius_m`, raised-cosine skirt of width `skirt_m` ([`FloorFeature::twist_under`]).
//! - [`FloorFeature::Iso8608`]: two independently seeded ISO 8608 profiles along x
//!   ([`crate::iso8608`]), one on the left wheel track (`y = y_left_m`) and one on the right
//!   (`y = y_right_m`); between the tracks the height is blended with a smoothstep
//!   `3u² − 2u³` (C¹, zero lateral slope on the tracks), outside them it is constant in y.
//!   This is a two-track floor, not a 2-D random surface: the lateral coherence of real
//!   floors is not modelled (documented assumption). The profiles own their harmonic tables
//!   (allocated once at setup); sampling allocates nothing.
//! - [`FloorFeature::Factory`]: two factory-floor tracks ([`crate::factory_floor`]), blended
//!   across and outside the tracks as the ISO 8608 floor is. The choice: each track's
//!   flatness profile is seeded on its own (independent, like the ISO floor's tracks),
//!   while the joints, the cracks and the thresholds are the same on both (the same x). Why:
//!   DIN 18202 table 3 limits the step measure along each measuring line and says nothing
//!   of how two lines 0.8 m apart relate, so each track meets its row by itself; saw-cut
//!   joints, door thresholds and cable covers are laid across an aisle, and the cracks are
//!   taken as transverse shrinkage cracks across it (assumed). Independent profiles give
//!   the body roll and the strut twist the most input a row allows (correlated ones would
//!   only heave it); the height difference across the tracks is not bounded (DIN 15185-1
//!   limits it for narrow aisles; not modelled).
//!
//! Samples give the height, its slopes and its time rate ([`FloorSample`]). The wheel is a
//! point follower: the roller's radius does not filter short features (a pit narrower than
//! the wheel is followed to its bottom).

use super::VehicleError;
use crate::factory_floor::{FactoryFloor, FactoryFloorSpec, FlatnessSpec};
use crate::iso8608::{Iso8608Profile, Iso8608Spec, RoughnessClass};
use core::f64::consts::PI;
use sdu_model::floor::FloorProfile;

/// Floor height and its derivatives at one point and time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FloorSample {
    /// Height z \[m\].
    pub z_m: f64,
    /// ∂z/∂x [-].
    pub dz_dx: f64,
    /// ∂z/∂y [-].
    pub dz_dy: f64,
    /// ∂z/∂t [m/s] (moving features: the twist pad).
    pub dz_dt_m_s: f64,
}

impl core::ops::AddAssign for FloorSample {
    fn add_assign(&mut self, o: Self) {
        self.z_m += o.z_m;
        self.dz_dx += o.dz_dx;
        self.dz_dy += o.dz_dy;
        self.dz_dt_m_s += o.dz_dt_m_s;
    }
}

/// One feature on the flat datum.
#[derive(Clone, Debug)]
pub enum FloorFeature {
    /// Raised (or, with negative height, sunk) rectangle.
    Plate {
        /// Rear edge of the full-height area \[m\].
        x_min_m: f64,
        /// Front edge \[m\].
        x_max_m: f64,
        /// Right edge \[m\].
        y_min_m: f64,
        /// Left edge \[m\].
        y_max_m: f64,
        /// Height (negative: pit depth) \[m\].
        height_m: f64,
        /// Width of the raised-cosine edge outside the rectangle \[m\].
        edge_m: f64,
    },
    /// An analytic profile along x over a lateral band.
    Strip {
        /// The profile (its `start_m` is a world x).
        profile: FloorProfile,
        /// Right edge of the band \[m\] (`-inf`: unbounded).
        y_min_m: f64,
        /// Left edge of the band \[m\] (`inf`: unbounded).
        y_max_m: f64,
        /// Width of the raised-cosine side edges outside the band \[m\].
        edge_m: f64,
    },
    /// A round pad rising in time (floor twist under one wheel).
    Twist {
        /// Centre x \[m\].
        x_m: f64,
        /// Centre y \[m\].
        y_m: f64,
        /// Radius of the flat top \[m\].
        radius_m: f64,
        /// Width of the raised-cosine skirt \[m\].
        skirt_m: f64,
        /// Final height (negative: the corner sinks) \[m\].
        height_m: f64,
        /// When the rise starts \[s\].
        start_s: f64,
        /// Duration of the raised-cosine rise \[s\] (0: a step at `start_s`).
        ramp_s: f64,
    },
    /// A round pad under one wheel moving up and down in time, `A·sin(2πf·(t − t₀))` from
    /// `t₀` on (a shaker, as on a four-post rig): the stepped sine of the vehicle with its
    /// controller (`sdu_sil::shaker`).
    Shaker {
        /// Centre x \[m\].
        x_m: f64,
        /// Centre y \[m\].
        y_m: f64,
        /// Radius of the flat top \[m\].
        radius_m: f64,
        /// Width of the raised-cosine skirt \[m\].
        skirt_m: f64,
        /// Amplitude \[m\].
        amplitude_m: f64,
        /// Frequency \[Hz\].
        frequency_hz: f64,
        /// When it starts (at zero height, rising) \[s\].
        start_s: f64,
    },
    /// Two ISO 8608 tracks along x.
    Iso8608 {
        /// Profile on the left track.
        left: Box<Iso8608Profile>,
        /// Profile on the right track.
        right: Box<Iso8608Profile>,
        /// y of the left track \[m\].
        y_left_m: f64,
        /// y of the right track \[m\] (< `y_left_m`).
        y_right_m: f64,
    },
    /// Two factory-floor tracks along x (their own flatness profiles, the same joints,
    /// cracks and thresholds).
    Factory {
        /// Floor on the left track.
        left: Box<FactoryFloor>,
        /// Floor on the right track.
        right: Box<FactoryFloor>,
        /// y of the left track \[m\].
        y_left_m: f64,
        /// y of the right track \[m\] (< `y_left_m`).
        y_right_m: f64,
    },
}

/// Two tracks' `(z, dz/dx)` blended across y with a smoothstep between the tracks (C¹,
/// zero lateral slope on them), constant in y outside them.
#[inline]
fn two_tracks(
    left: (f64, f64),
    right: (f64, f64),
    y_m: f64,
    y_left_m: f64,
    y_right_m: f64,
) -> FloorSample {
    let ((zl, sl), (zr, sr)) = (left, right);
    let span = y_left_m - y_right_m;
    let u = ((y_m - y_right_m) / span).clamp(0.0, 1.0);
    let s = u * u * (3.0 - 2.0 * u);
    let ds = 6.0 * u * (1.0 - u) / span;
    FloorSample {
        z_m: zr + (zl - zr) * s,
        dz_dx: sr + (sl - sr) * s,
        dz_dy: (zl - zr) * ds,
        dz_dt_m_s: 0.0,
    }
}

/// A round pad at offset `(dx, dy)` from its centre (flat top `radius`, raised-cosine skirt
/// `skirt`) of height `z` rising at `dz_dt`.
#[inline]
fn pad(dx: f64, dy: f64, radius: f64, skirt: f64, z: f64, dz_dt: f64) -> FloorSample {
    let rho = dx.hypot(dy);
    let (w, dw_drho) = if rho <= radius {
        (1.0, 0.0)
    } else {
        let (w, d) = rise(radius + skirt - rho, skirt);
        (w, -d)
    };
    if w == 0.0 {
        return FloorSample::default();
    }
    let (ux, uy) = if rho > 0.0 {
        (dx / rho, dy / rho)
    } else {
        (0.0, 0.0)
    };
    FloorSample {
        z_m: z * w,
        dz_dx: z * dw_drho * ux,
        dz_dy: z * dw_drho * uy,
        dz_dt_m_s: dz_dt * w,
    }
}

/// Raised-cosine rise from 0 at `xi = 0` to 1 at `xi = len`: (value, d/dxi).
#[inline]
fn rise(xi: f64, len: f64) -> (f64, f64) {
    if xi <= 0.0 {
        (0.0, 0.0)
    } else if xi >= len {
        (1.0, 0.0)
    } else {
        let k = PI / len;
        (0.5 * (1.0 - (k * xi).cos()), 0.5 * k * (k * xi).sin())
    }
}

/// 1 on `[lo, hi]`, raised-cosine edges of width `e` outside: (value, d/dx).
#[inline]
fn window(x: f64, lo: f64, hi: f64, e: f64) -> (f64, f64) {
    if x < lo {
        rise(x - (lo - e), e)
    } else if x > hi {
        let (w, d) = rise(hi + e - x, e);
        (w, -d)
    } else {
        (1.0, 0.0)
    }
}

impl FloorFeature {
    /// Where the feature is not exactly zero, as a box (module type `Support`), widened by
    /// [`SUPPORT_MARGIN`] of its size: a plate or strip to its edges' outer ends, a pad to its
    /// skirt's (a square around the circle), an ISO 8608 floor everywhere.
    fn support(&self) -> Support {
        let widen = |lo: f64, hi: f64| {
            let m = SUPPORT_MARGIN * (hi - lo).abs().max(lo.abs()).max(hi.abs()).max(1.0);
            (lo - m, hi + m)
        };
        let all = f64::INFINITY;
        match self {
            FloorFeature::Plate {
                x_min_m,
                x_max_m,
                y_min_m,
                y_max_m,
                edge_m,
                ..
            } => {
                let (x0, x1) = widen(x_min_m - edge_m, x_max_m + edge_m);
                let (y0, y1) = widen(y_min_m - edge_m, y_max_m + edge_m);
                [x0, x1, y0, y1]
            }
            FloorFeature::Strip {
                y_min_m,
                y_max_m,
                edge_m,
                ..
            } => {
                let (y0, y1) = widen(y_min_m - edge_m, y_max_m + edge_m);
                [-all, all, y0, y1]
            }
            FloorFeature::Twist {
                x_m,
                y_m,
                radius_m,
                skirt_m,
                ..
            }
            | FloorFeature::Shaker {
                x_m,
                y_m,
                radius_m,
                skirt_m,
                ..
            } => {
                let r = radius_m + skirt_m;
                let (x0, x1) = widen(x_m - r, x_m + r);
                let (y0, y1) = widen(y_m - r, y_m + r);
                [x0, x1, y0, y1]
            }
            FloorFeature::Iso8608 { .. } | FloorFeature::Factory { .. } => [-all, all, -all, all],
        }
    }

    /// A raised plate over `[x_min, x_max] × [y_min, y_max]` with `edge_m` raised-cosine edges.
    pub fn plate(
        x_min_m: f64,
        x_max_m: f64,
        y_min_m: f64,
        y_max_m: f64,
        height_m: f64,
        edge_m: f64,
    ) -> Self {
        FloorFeature::Plate {
            x_min_m,
            x_max_m,
            y_min_m,
            y_max_m,
            height_m,
            edge_m,
        }
    }

    /// A pit of `depth_m` (> 0 sinks the floor) over the rectangle.
    pub fn pit(
        x_min_m: f64,
        x_max_m: f64,
        y_min_m: f64,
        y_max_m: f64,
        depth_m: f64,
        edge_m: f64,
    ) -> Self {
        Self::plate(x_min_m, x_max_m, y_min_m, y_max_m, -depth_m, edge_m)
    }

    /// A ramp across the whole floor: rises by `height_m` from `x_start_m` over `length_m`
    /// (constant grade, parabolic blends of 10 % of the length, `FloorProfile::Ramp`).
    pub fn ramp(x_start_m: f64, length_m: f64, height_m: f64) -> Self {
        FloorFeature::Strip {
            profile: FloorProfile::Ramp {
                start_m: x_start_m,
                height_m,
                length_m,
                blend_m: 0.1 * length_m,
            },
            y_min_m: f64::NEG_INFINITY,
            y_max_m: f64::INFINITY,
            edge_m: 1.0,
        }
    }

    /// `profile` along x under one track only: a band `y_centre ± half_width` with
    /// raised-cosine side edges of `edge_m`.
    pub fn track(profile: FloorProfile, y_centre_m: f64, half_width_m: f64, edge_m: f64) -> Self {
        FloorFeature::Strip {
            profile,
            y_min_m: y_centre_m - half_width_m,
            y_max_m: y_centre_m + half_width_m,
            edge_m,
        }
    }

    /// A twist pad centred at the contact point `(x_m, y_m)` of one wheel: flat top of radius
    /// 0.1 m, skirt 0.2 m (reaches 0.3 m: clear of the other wheels, ≥ 0.8 m away), rising by
    /// `height_m` from `start_s` over `ramp_s`.
    pub fn twist_under(x_m: f64, y_m: f64, height_m: f64, start_s: f64, ramp_s: f64) -> Self {
        FloorFeature::Twist {
            x_m,
            y_m,
            radius_m: 0.1,
            skirt_m: 0.2,
            height_m,
            start_s,
            ramp_s,
        }
    }

    /// A shaker pad centred at the contact point `(x_m, y_m)` of one wheel, of the twist
    /// pad's size (flat top 0.1 m, skirt 0.2 m: clear of the other wheels), moving as
    /// `amplitude_m·sin(2π·frequency_hz·(t − start_s))` from `start_s` on.
    pub fn shaker_under(
        x_m: f64,
        y_m: f64,
        amplitude_m: f64,
        frequency_hz: f64,
        start_s: f64,
    ) -> Self {
        FloorFeature::Shaker {
            x_m,
            y_m,
            radius_m: 0.1,
            skirt_m: 0.2,
            amplitude_m,
            frequency_hz,
            start_s,
        }
    }

    /// Two independently seeded ISO 8608 tracks of `class` (default band and 512 harmonics).
    pub fn iso8608(
        class: RoughnessClass,
        seed_left: u64,
        seed_right: u64,
        y_left_m: f64,
        y_right_m: f64,
    ) -> Result<Self, VehicleError> {
        Self::iso8608_from_specs(
            &Iso8608Spec::new(class, seed_left),
            &Iso8608Spec::new(class, seed_right),
            y_left_m,
            y_right_m,
        )
    }

    /// Two ISO 8608 tracks from full specs (band, harmonic count).
    pub fn iso8608_from_specs(
        left: &Iso8608Spec,
        right: &Iso8608Spec,
        y_left_m: f64,
        y_right_m: f64,
    ) -> Result<Self, VehicleError> {
        let build = |s: &Iso8608Spec| {
            Iso8608Profile::new(s).map_err(|e| VehicleError::InvalidFloor(e.to_string()))
        };
        Ok(FloorFeature::Iso8608 {
            left: Box::new(build(left)?),
            right: Box::new(build(right)?),
            y_left_m,
            y_right_m,
        })
    }

    /// Two factory-floor tracks: `spec` on the left (its flatness seed, its joints, cracks
    /// and thresholds), the same features on a flatness profile seeded `right_seed` on the
    /// right (see the module docs for the choice).
    pub fn factory(
        spec: &FactoryFloorSpec,
        right_seed: u64,
        y_left_m: f64,
        y_right_m: f64,
    ) -> Result<Self, VehicleError> {
        let bad = |e: crate::factory_floor::FloorError| VehicleError::InvalidFloor(e.to_string());
        let left = FactoryFloor::new(spec).map_err(bad)?;
        let right = left
            .with_flatness(&FlatnessSpec {
                seed: right_seed,
                ..spec.flatness
            })
            .map_err(bad)?;
        Ok(FloorFeature::Factory {
            left: Box::new(left),
            right: Box::new(right),
            y_left_m,
            y_right_m,
        })
    }

    /// A factory floor as the vehicle's rigid wheels of radius `radius_m` see it over
    /// `x_min_m..x_max_m` ([`FactoryFloor::with_wheel_envelope`], both tracks); other
    /// features are unchanged (their edges are wider than a wheel's reach, or they are
    /// analytic test floors).
    pub fn with_wheel_envelope(
        mut self,
        radius_m: f64,
        x_min_m: f64,
        x_max_m: f64,
    ) -> Result<Self, VehicleError> {
        if let FloorFeature::Factory { left, right, .. } = &mut self {
            let bad =
                |e: crate::factory_floor::FloorError| VehicleError::InvalidFloor(e.to_string());
            let envelope = |f: &FactoryFloor| {
                f.clone()
                    .with_wheel_envelope(radius_m, x_min_m, x_max_m)
                    .map_err(bad)
            };
            **left = envelope(left)?;
            **right = envelope(right)?;
        }
        Ok(self)
    }

    /// Tabulate the ISO 8608 tracks of this feature over `x_min_m..x_max_m` (a stretch of
    /// path the vehicle covers), so that sampling costs one cubic per track instead of a sum
    /// over every harmonic ([`Iso8608Profile::tabulate`]); other features are unchanged.
    pub fn tabulated(mut self, x_min_m: f64, x_max_m: f64) -> Self {
        if let FloorFeature::Iso8608 { left, right, .. } = &mut self {
            left.tabulate(x_min_m, x_max_m);
            right.tabulate(x_min_m, x_max_m);
        }
        self
    }

    /// Check the numbers.
    pub fn validate(&self) -> Result<(), VehicleError> {
        let err = |m: &str| Err(VehicleError::InvalidFloor(m.to_string()));
        match self {
            FloorFeature::Plate {
                x_min_m,
                x_max_m,
                y_min_m,
                y_max_m,
                height_m,
                edge_m,
            } => {
                let all = [*x_min_m, *x_max_m, *y_min_m, *y_max_m, *height_m];
                if all.iter().any(|v| !v.is_finite()) {
                    return err("plate: bounds and height must be finite");
                }
                if x_max_m < x_min_m || y_max_m < y_min_m {
                    return err("plate: need x_min <= x_max and y_min <= y_max");
                }
                if !(edge_m.is_finite() && *edge_m > 0.0) {
                    return err("plate: edge width must be > 0 m");
                }
                Ok(())
            }
            FloorFeature::Strip {
                profile,
                y_min_m,
                y_max_m,
                edge_m,
            } => {
                profile
                    .validate()
                    .map_err(|e| VehicleError::InvalidFloor(e.to_string()))?;
                if y_min_m.is_nan() || y_max_m.is_nan() || y_max_m < y_min_m {
                    return err("strip: need y_min <= y_max");
                }
                if !(edge_m.is_finite() && *edge_m > 0.0) {
                    return err("strip: edge width must be > 0 m");
                }
                Ok(())
            }
            FloorFeature::Twist {
                x_m,
                y_m,
                radius_m,
                skirt_m,
                height_m,
                start_s,
                ramp_s,
            } => {
                if [*x_m, *y_m, *height_m, *start_s]
                    .iter()
                    .any(|v| !v.is_finite())
                {
                    return err("twist: centre, height and start must be finite");
                }
                if !(radius_m.is_finite() && *radius_m >= 0.0) {
                    return err("twist: radius must be >= 0 m");
                }
                if !(skirt_m.is_finite() && *skirt_m > 0.0) {
                    return err("twist: skirt width must be > 0 m");
                }
                if !(ramp_s.is_finite() && *ramp_s >= 0.0) {
                    return err("twist: ramp time must be >= 0 s");
                }
                Ok(())
            }
            FloorFeature::Shaker {
                x_m,
                y_m,
                radius_m,
                skirt_m,
                amplitude_m,
                frequency_hz,
                start_s,
            } => {
                if [*x_m, *y_m, *amplitude_m, *start_s]
                    .iter()
                    .any(|v| !v.is_finite())
                {
                    return err("shaker: centre, amplitude and start must be finite");
                }
                if !(frequency_hz.is_finite() && *frequency_hz > 0.0) {
                    return err("shaker: frequency must be > 0 Hz");
                }
                if !(radius_m.is_finite() && *radius_m >= 0.0) {
                    return err("shaker: radius must be >= 0 m");
                }
                if !(skirt_m.is_finite() && *skirt_m > 0.0) {
                    return err("shaker: skirt width must be > 0 m");
                }
                Ok(())
            }
            FloorFeature::Iso8608 {
                y_left_m,
                y_right_m,
                ..
            } => {
                if !(y_left_m.is_finite() && y_right_m.is_finite() && y_left_m > y_right_m) {
                    return err("iso8608: need finite track positions with y_left > y_right");
                }
                Ok(())
            }
            FloorFeature::Factory {
                y_left_m,
                y_right_m,
                ..
            } => {
                if !(y_left_m.is_finite() && y_right_m.is_finite() && y_left_m > y_right_m) {
                    return err("factory: need finite track positions with y_left > y_right");
                }
                Ok(())
            }
        }
    }

    /// Height and derivatives at `(x, y)` and time `t`. Allocation-free.
    pub fn sample(&self, x_m: f64, y_m: f64, t_s: f64) -> FloorSample {
        match self {
            FloorFeature::Plate {
                x_min_m,
                x_max_m,
                y_min_m,
                y_max_m,
                height_m,
                edge_m,
            } => {
                let (wx, dwx) = window(x_m, *x_min_m, *x_max_m, *edge_m);
                if wx == 0.0 {
                    return FloorSample::default();
                }
                let (wy, dwy) = window(y_m, *y_min_m, *y_max_m, *edge_m);
                FloorSample {
                    z_m: height_m * wx * wy,
                    dz_dx: height_m * dwx * wy,
                    dz_dy: height_m * wx * dwy,
                    dz_dt_m_s: 0.0,
                }
            }
            FloorFeature::Strip {
                profile,
                y_min_m,
                y_max_m,
                edge_m,
            } => {
                let (wy, dwy) = window(y_m, *y_min_m, *y_max_m, *edge_m);
                if wy == 0.0 {
                    return FloorSample::default();
                }
                let p = profile.at(x_m);
                FloorSample {
                    z_m: p.z_m * wy,
                    dz_dx: p.slope * wy,
                    dz_dy: p.z_m * dwy,
                    dz_dt_m_s: 0.0,
                }
            }
            FloorFeature::Twist {
                x_m: cx,
                y_m: cy,
                radius_m,
                skirt_m,
                height_m,
                start_s,
                ramp_s,
            } => {
                let (tau, dtau) = if *ramp_s > 0.0 {
                    rise(t_s - start_s, *ramp_s)
                } else if t_s >= *start_s {
                    (1.0, 0.0)
                } else {
                    (0.0, 0.0)
                };
                pad(
                    x_m - cx,
                    y_m - cy,
                    *radius_m,
                    *skirt_m,
                    height_m * tau,
                    height_m * dtau,
                )
            }
            FloorFeature::Shaker {
                x_m: cx,
                y_m: cy,
                radius_m,
                skirt_m,
                amplitude_m,
                frequency_hz,
                start_s,
            } => {
                if t_s < *start_s {
                    return FloorSample::default();
                }
                let w = 2.0 * PI * frequency_hz;
                let (sn, cs) = (w * (t_s - start_s)).sin_cos();
                pad(
                    x_m - cx,
                    y_m - cy,
                    *radius_m,
                    *skirt_m,
                    amplitude_m * sn,
                    amplitude_m * w * cs,
                )
            }
            FloorFeature::Iso8608 {
                left,
                right,
                y_left_m,
                y_right_m,
            } => {
                let (zl, sl, _) = left.derivatives(x_m);
                let (zr, sr, _) = right.derivatives(x_m);
                two_tracks((zl, sl), (zr, sr), y_m, *y_left_m, *y_right_m)
            }
            FloorFeature::Factory {
                left,
                right,
                y_left_m,
                y_right_m,
            } => {
                let (zl, sl, _) = left.derivatives(x_m);
                let (zr, sr, _) = right.derivatives(x_m);
                two_tracks((zl, sl), (zr, sr), y_m, *y_left_m, *y_right_m)
            }
        }
    }

    /// The shortest length over which the feature changes \[m\] (∞ when none).
    pub fn shortest_feature_m(&self) -> f64 {
        match self {
            FloorFeature::Plate { edge_m, .. } => *edge_m,
            FloorFeature::Strip {
                profile, edge_m, ..
            } => profile.shortest_feature_m().min(*edge_m),
            FloorFeature::Twist { skirt_m, .. } | FloorFeature::Shaker { skirt_m, .. } => *skirt_m,
            FloorFeature::Iso8608 { left, right, .. } => left
                .shortest_wavelength_m()
                .min(right.shortest_wavelength_m()),
            FloorFeature::Factory { left, right, .. } => {
                left.shortest_feature_m().min(right.shortest_feature_m())
            }
        }
    }
}

/// A floor: the flat datum plus features (built at setup; sampling never allocates).
#[derive(Clone, Debug, Default)]
pub struct Floor {
    features: Vec<FloorFeature>,
    /// Each feature's support (`FloorFeature::support`), beside it: a point outside is
    /// skipped without evaluating the feature (a tiled floor has dozens, each wheel samples
    /// them at every evaluation of the twin).
    supports: Vec<Support>,
}

/// `[x_lo, x_hi, y_lo, y_hi]` \[m\]: a feature is exactly zero (height, slopes and rate) at
/// every point with `x ≤ x_lo`, `x ≥ x_hi`, `y ≤ y_lo` or `y ≥ y_hi` (±∞ where unbounded).
type Support = [f64; 4];

/// Relative margin on a support's edges (assumed: far above the rounding of the edge
/// arithmetic, `lo − e`, `r + s`, `hypot`, so a skipped point is one the feature gives
/// exactly zero at).
const SUPPORT_MARGIN: f64 = 1e-9;

impl Floor {
    /// The flat floor `z = 0`.
    pub fn flat() -> Self {
        Self::default()
    }

    /// A floor of `features` (validated).
    pub fn new(features: Vec<FloorFeature>) -> Result<Self, VehicleError> {
        for f in &features {
            f.validate()?;
        }
        let supports = features.iter().map(FloorFeature::support).collect();
        Ok(Self { features, supports })
    }

    /// This floor with one more feature (validated).
    pub fn with(mut self, feature: FloorFeature) -> Result<Self, VehicleError> {
        feature.validate()?;
        self.supports.push(feature.support());
        self.features.push(feature);
        Ok(self)
    }

    /// The features.
    pub fn features(&self) -> &[FloorFeature] {
        &self.features
    }

    /// Height and derivatives at `(x, y)` and time `t` (the sum of the features).
    #[inline]
    pub fn sample(&self, x_m: f64, y_m: f64, t_s: f64) -> FloorSample {
        let mut s = FloorSample::default();
        for (f, b) in self.features.iter().zip(&self.supports) {
            // Outside the support the feature adds exact zeros (±0, which leave a sum that
            // starts at +0 unchanged): skipping it gives the same bits.
            if x_m <= b[0] || x_m >= b[1] || y_m <= b[2] || y_m >= b[3] {
                continue;
            }
            s += f.sample(x_m, y_m, t_s);
        }
        s
    }

    /// The shortest length over which the floor changes \[m\] (∞ for a flat floor).
    pub fn shortest_feature_m(&self) -> f64 {
        self.features
            .iter()
            .map(FloorFeature::shortest_feature_m)
            .fold(f64::INFINITY, f64::min)
    }

    /// A step-size cap that resolves the shortest feature with 8 steps at `speed_m_s`
    /// (∞ for a flat floor or a vehicle at rest).
    pub fn step_cap_s(&self, speed_m_s: f64) -> f64 {
        let l = self.shortest_feature_m();
        if speed_m_s > 0.0 && l.is_finite() {
            l / speed_m_s / 8.0
        } else {
            f64::INFINITY
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skipping_features_outside_their_support_gives_the_same_bits() {
        // Tiles (as the lateral-drift floor), a ramp, a track, a pit, a twist pad and a
        // shaker: `Floor::sample` (which skips what is outside each support) against the
        // plain sum over every feature, bit for bit, at random points and on every edge.
        let mut features = Vec::new();
        for k in 0..12 {
            let y = -1.0 + 0.6 * k as f64;
            let h = 0.01 * ((k as f64) * 1.7).sin();
            features.push(FloorFeature::plate(0.4, 0.8, y + 0.075, y + 0.525, h, 0.15));
        }
        features.push(FloorFeature::ramp(2.0, 1.5, 0.02));
        features.push(FloorFeature::track(
            FloorProfile::Bump {
                start_m: 1.0,
                height_m: 0.01,
                length_m: 0.02,
            },
            0.3,
            0.1,
            0.05,
        ));
        features.push(FloorFeature::pit(-0.5, -0.2, 0.1, 0.4, 0.005, 0.02));
        features.push(FloorFeature::twist_under(0.6, -0.3, 0.01, 1.0, 0.5));
        features.push(FloorFeature::Shaker {
            x_m: -0.6,
            y_m: 0.3,
            radius_m: 0.1,
            skirt_m: 0.2,
            amplitude_m: 0.002,
            frequency_hz: 3.0,
            start_s: 0.5,
        });
        let floor = Floor::new(features.clone()).expect("floor");
        let plain = |x: f64, y: f64, t: f64| {
            let mut s = FloorSample::default();
            for f in &features {
                s += f.sample(x, y, t);
            }
            s
        };
        let bits = |s: FloorSample| [s.z_m, s.dz_dx, s.dz_dy, s.dz_dt_m_s].map(f64::to_bits);
        let mut pts = Vec::new();
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..20_000 {
            pts.push((-1.5 + 5.0 * next(), -1.5 + 7.0 * next(), 2.0 * next()));
        }
        // Every support edge, exactly, and one ulp either side.
        for b in &floor.supports {
            for &e in b.iter().filter(|e| e.is_finite()) {
                for v in [e, e.next_up(), e.next_down()] {
                    pts.push((v, 0.3, 1.2));
                    pts.push((0.6, v, 1.2));
                }
            }
        }
        for (x, y, t) in pts {
            assert_eq!(
                bits(floor.sample(x, y, t)),
                bits(plain(x, y, t)),
                "({x}, {y}, {t})"
            );
        }
    }

    fn fd_check(f: &FloorFeature, pts: &[(f64, f64, f64)]) {
        let h = 1e-7;
        for &(x, y, t) in pts {
            let s = f.sample(x, y, t);
            let dx = (f.sample(x + h, y, t).z_m - f.sample(x - h, y, t).z_m) / (2.0 * h);
            let dy = (f.sample(x, y + h, t).z_m - f.sample(x, y - h, t).z_m) / (2.0 * h);
            let dt = (f.sample(x, y, t + h).z_m - f.sample(x, y, t - h).z_m) / (2.0 * h);
            for (a, b) in [(s.dz_dx, dx), (s.dz_dy, dy), (s.dz_dt_m_s, dt)] {
                assert!((a - b).abs() < 1e-6, "{f:?} at ({x}, {y}, {t}): {a} vs {b}");
            }
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let pts = [
            (0.995, 0.3, 0.0),
            (1.003, 0.41, 0.0),
            (1.5, -0.113, 0.0),
            (2.003, 0.395, 0.0),
            (0.7, 0.45, 0.3),
        ];
        fd_check(&FloorFeature::plate(1.0, 2.0, -0.1, 0.4, 0.01, 0.02), &pts);
        fd_check(&FloorFeature::pit(1.0, 2.0, -0.1, 0.4, 0.01, 0.02), &pts);
        fd_check(&FloorFeature::ramp(0.9, 0.5, 0.02), &pts);
        fd_check(
            &FloorFeature::track(
                FloorProfile::Bump {
                    start_m: 0.99,
                    height_m: 0.01,
                    length_m: 0.02,
                },
                0.4,
                0.05,
                0.02,
            ),
            &pts,
        );
        fd_check(&FloorFeature::twist_under(0.6, 0.4, 0.01, 0.1, 0.5), &pts);
        fd_check(&FloorFeature::shaker_under(0.6, 0.4, 0.01, 3.0, 0.1), &pts);
        let iso = FloorFeature::iso8608(RoughnessClass::B, 1, 2, 0.4, -0.4).expect("iso");
        fd_check(&iso, &pts);
        let factory = FloorFeature::factory(
            &crate::factory_floor::FactoryFloorSpec::with_default_features(
                crate::factory_floor::FlatnessRow::Row2,
                1,
            ),
            2,
            0.4,
            -0.4,
        )
        .expect("factory");
        fd_check(&factory, &pts);
    }

    #[test]
    fn features_have_their_heights() {
        let plate = FloorFeature::plate(1.0, 2.0, -0.1, 0.4, 0.01, 0.02);
        assert_eq!(plate.sample(1.5, 0.0, 0.0).z_m, 0.01);
        assert_eq!(plate.sample(0.97, 0.0, 0.0).z_m, 0.0);
        assert!((plate.sample(0.99, 0.0, 0.0).z_m - 0.005).abs() < 1e-15);
        // The shaker: A·sin(2πf(t − t₀)) on its flat top from t₀ on, nothing before.
        let shaker = FloorFeature::shaker_under(0.6, 0.4, 0.002, 5.0, 1.0);
        assert_eq!(shaker.sample(0.6, 0.4, 0.9).z_m, 0.0);
        assert!((shaker.sample(0.65, 0.4, 1.05).z_m - 0.002).abs() < 1e-15);
        assert!((shaker.sample(0.6, 0.4, 1.0).dz_dt_m_s - 0.002 * 10.0 * PI).abs() < 1e-12);
        assert_eq!(shaker.sample(1.0, 0.4, 1.05).z_m, 0.0);
        let twist = FloorFeature::twist_under(0.6, 0.4, -0.01, 0.5, 1.0);
        assert_eq!(twist.sample(0.6, 0.4, 0.0).z_m, 0.0);
        assert!((twist.sample(0.6, 0.4, 1.0).z_m + 0.005).abs() < 1e-15);
        assert_eq!(twist.sample(0.65, 0.4, 2.0).z_m, -0.01);
        // The other wheels (track 0.8 m, wheelbase 1.2 m) stay on the datum.
        for (x, y) in [(0.6, -0.4), (-0.6, 0.4), (-0.6, -0.4)] {
            assert_eq!(twist.sample(x, y, 2.0).z_m, 0.0);
        }
        // ISO: each track follows its own profile; independent seeds differ.
        let spec_l = Iso8608Spec::new(RoughnessClass::C, 3);
        let spec_r = Iso8608Spec::new(RoughnessClass::C, 4);
        let iso = FloorFeature::iso8608_from_specs(&spec_l, &spec_r, 0.4, -0.4).expect("iso");
        let (l, r) = (
            Iso8608Profile::new(&spec_l).expect("l"),
            Iso8608Profile::new(&spec_r).expect("r"),
        );
        for x in [0.0, 1.3, 7.7] {
            assert!((iso.sample(x, 0.4, 0.0).z_m - l.height_m(x)).abs() < 1e-15);
            assert!((iso.sample(x, 0.9, 0.0).z_m - l.height_m(x)).abs() < 1e-15);
            assert!((iso.sample(x, -0.4, 0.0).z_m - r.height_m(x)).abs() < 1e-15);
            assert!((l.height_m(x) - r.height_m(x)).abs() > 1e-6);
        }
        assert!(Floor::new(vec![FloorFeature::plate(2.0, 1.0, 0.0, 1.0, 0.01, 0.01)]).is_err());
        // Factory: each track its own flatness profile, the same features on both.
        use crate::factory_floor::{FactoryFloorSpec, FlatnessRow, FlatnessSpec};
        let spec = FactoryFloorSpec::with_default_features(FlatnessRow::Row3, 5);
        let f = FloorFeature::factory(&spec, 6, 0.4, -0.4).expect("factory");
        let FloorFeature::Factory { left, right, .. } = &f else {
            unreachable!()
        };
        let right_alone = FactoryFloor::new(&FactoryFloorSpec {
            flatness: FlatnessSpec::new(FlatnessRow::Row3, 6),
            ..spec.clone()
        })
        .expect("right");
        assert_eq!(left.crack_centres_m(), right.crack_centres_m());
        assert_ne!(right.crack_centres_m(), right_alone.crack_centres_m());
        for x in [0.3, 3.0, 10.05, 20.07, 33.3] {
            let (zl, zr) = (left.height_m(x), right.height_m(x));
            assert!((f.sample(x, 0.4, 0.0).z_m - zl).abs() < 1e-15);
            assert!((f.sample(x, 1.2, 0.0).z_m - zl).abs() < 1e-15);
            assert!((f.sample(x, -0.4, 0.0).z_m - zr).abs() < 1e-15);
            assert!((zl - zr).abs() > 1e-6, "independent profiles at {x}");
            // The features: the same on both tracks.
            let feat = |t: &FactoryFloor| t.height_m(x) - t.flatness().height_m(x);
            assert!((feat(left) - feat(right)).abs() < 1e-15, "{x}");
        }
        // On the door threshold's top (10.025–10.085 m) both tracks stand 5 mm proud.
        let feat = |t: &FactoryFloor| t.height_m(10.05) - t.flatness().height_m(10.05);
        assert!(feat(left) > 0.0049 && feat(right) > 0.0049);
        assert!(
            FloorFeature::factory(&spec, 6, -0.4, 0.4)
                .expect("builds")
                .validate()
                .is_err()
        );
        assert!(f.shortest_feature_m() <= 0.001);
        assert!(Floor::flat().step_cap_s(1.0).is_infinite());
    }
}
