//! Mecanum kinematics for wheels at any positions and of either roller handedness (issue 24):
//! the N-unit generalisation of [`MecanumGeometry`]'s four-wheel equations, not yet used by
//! the vehicle controller (it still drives the thesis four through [`MecanumGeometry`]).
//!
//! Why: a vehicle on six or eight units, or with a unit off the corner, needs the same three
//! maps the four-wheel code has — twist to wheel speeds, wheel speeds to twist (odometry),
//! and a wheel-speed limit that keeps the direction — for any layout, and a check that the
//! layout can produce every twist at all.
//!
//! A wheel at `(x_i, y_i)` (x forward, y left, from the reference point) whose floor-contact
//! roller has the axis `a_i = (1, s_i)/√2` ([`RollerHandedness`], `s_i = ±1`) must roll the
//! contact's velocity component along `a_i` (the roller turns freely across it): with
//! `v_i = (vx − ωz·y_i, vy + ωz·x_i)`, `ω_i·r·(x̂·a_i) = v_i·a_i`, so
//!
//! ```text
//! ω_i = (vx + s_i·vy + (s_i·x_i − y_i)·ωz) / r        (rows of J, N × 3)
//! ```
//!
//! — for FL at `(lx, ly)`, `s = −1`: `(vx − vy − (lx + ly)·ωz)/r`, the four-wheel equation.
//! The forward map is the least-squares inverse `(JᵀJ)⁻¹Jᵀ` (N ≥ 3 wheels, 3 DOF), computed
//! once per layout: forward ∘ inverse is the identity on twists, inverse ∘ forward projects
//! measured wheel speeds onto the consistent ones. It exists only when `J` has rank 3:
//! [`MecanumLayout::new`] refuses layouts whose conditioning (the same measure as
//! `sdu_model::layout::MIN_MECANUM_CONDITIONING`) is below [`MIN_MECANUM_CONDITIONING`].
//!
//! `no_std`, no allocation: fixed arrays of [`MAX_WHEELS`] with a count.

use super::{MecanumGeometry, Twist};

/// The most wheels a layout holds: 8, the vehicle layout's maximum
/// (`sdu_model::layout::MAX_UNITS`: issue 24's largest vehicle, eight units; a test holds the
/// two equal).
pub const MAX_WHEELS: usize = 8;

/// The smallest Jacobian conditioning a layout may have \[-\]: 1e-6, assumed, the vehicle
/// layout's bound (`sdu_model::layout::MIN_MECANUM_CONDITIONING`, which says how it is
/// defined and why this value; a test holds the two equal). Below it some body motion barely
/// turns the wheels, and odometry would amplify wheel-speed error about a thousandfold.
pub const MIN_MECANUM_CONDITIONING: f64 = 1e-6;

/// Which way a wheel's rollers run, named by its floor-contact roller's axis (as
/// `sdu_model::layout::RollerHandedness`; the controller does not depend on the model crate).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollerHandedness {
    /// Axis `(1, −1)/√2`: turning forward, the wheel drives the body forward and to the right
    /// (the thesis's FL and RR).
    ForwardRight,
    /// Axis `(1, 1)/√2`: forward and to the left (the thesis's FR and RL).
    ForwardLeft,
}

impl RollerHandedness {
    /// `s` of the axis `(1, s)/√2`.
    pub const fn axis_sign(self) -> f64 {
        match self {
            RollerHandedness::ForwardRight => -1.0,
            RollerHandedness::ForwardLeft => 1.0,
        }
    }
}

/// One wheel of a layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelMount {
    /// Forward position of the wheel's floor contact \[m\].
    pub x_m: f64,
    /// Leftward position \[m\].
    pub y_m: f64,
    /// Its rollers.
    pub handedness: RollerHandedness,
}

/// One speed per wheel \[rad/s\] (+ rolls the vehicle forward), in the layout's order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSpeeds {
    rad_s: [f64; MAX_WHEELS],
    count: usize,
}

impl WheelSpeeds {
    /// The speeds \[rad/s\].
    pub fn as_slice(&self) -> &[f64] {
        &self.rad_s[..self.count]
    }
    /// How many wheels.
    pub fn len(&self) -> usize {
        self.count
    }
    /// True for no wheels (never, from a layout).
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
    /// The largest magnitude \[rad/s\].
    pub fn peak_rad_s(&self) -> f64 {
        self.as_slice()
            .iter()
            .fold(0.0f64, |m, w| m.max(libm::fabs(*w)))
    }
}

/// A wheel layout the kinematics cannot work with, or wheel speeds that do not fit it.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// Fewer than three wheels.
    #[error("mecanum kinematics need at least 3 wheels (got {count})")]
    TooFewWheels {
        /// How many.
        count: usize,
    },
    /// More than [`MAX_WHEELS`].
    #[error("mecanum kinematics take at most {MAX_WHEELS} wheels (got {count})")]
    TooManyWheels {
        /// How many.
        count: usize,
    },
    /// A position that is no finite number.
    #[error("wheel {index}: its {what} is {value}; positions are finite numbers of metres")]
    NotFinite {
        /// Which wheel, from 0.
        index: usize,
        /// `x_m` or `y_m`.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A wheel radius that is not a positive number.
    #[error("the wheel radius is {value} m; it must be finite and > 0")]
    BadRadius {
        /// The value \[m\].
        value: f64,
    },
    /// The wheels cannot produce all three body velocities.
    #[error(
        "the wheels cannot produce all three body velocities (vx, vy, yaw rate): the Jacobian's conditioning is {conditioning:e}, at least {MIN_MECANUM_CONDITIONING:e} needed (rollers all one way, or the lines along the contact rollers meeting in one point)"
    )]
    RankDeficient {
        /// The conditioning found.
        conditioning: f64,
    },
    /// Wheel speeds for another number of wheels.
    #[error("{got} wheel speeds for a layout of {expected} wheels")]
    WheelCount {
        /// The layout's wheels.
        expected: usize,
        /// The speeds given.
        got: usize,
    },
}

/// The kinematics of one layout: `J` and its least-squares inverse, computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MecanumLayout {
    wheel_radius_m: f64,
    wheels: [WheelMount; MAX_WHEELS],
    count: usize,
    /// Rows of `r·J`, rim speed per twist component `[1, s_i, s_i·x_i − y_i]` (the wheel
    /// speed divides by `r` last, as [`MecanumGeometry::inverse`] does, so the thesis layout
    /// gives its bits).
    rim: [[f64; 3]; MAX_WHEELS],
    /// `(JᵀJ)⁻¹Jᵀ`, 3 × count.
    pseudo_inverse: [[f64; MAX_WHEELS]; 3],
    conditioning: f64,
}

impl MecanumLayout {
    /// The kinematics of `wheels` of radius `wheel_radius_m`; refused with the reason when
    /// there are not 3 to [`MAX_WHEELS`], a position is not finite, or the layout cannot
    /// produce every twist.
    pub fn new(wheel_radius_m: f64, wheels: &[WheelMount]) -> Result<Self, KinematicsError> {
        let count = wheels.len();
        if count < 3 {
            return Err(KinematicsError::TooFewWheels { count });
        }
        if count > MAX_WHEELS {
            return Err(KinematicsError::TooManyWheels { count });
        }
        if !(wheel_radius_m.is_finite() && wheel_radius_m > 0.0) {
            return Err(KinematicsError::BadRadius {
                value: wheel_radius_m,
            });
        }
        for (index, w) in wheels.iter().enumerate() {
            for (what, value) in [("x_m", w.x_m), ("y_m", w.y_m)] {
                if !value.is_finite() {
                    return Err(KinematicsError::NotFinite { index, what, value });
                }
            }
        }
        let conditioning = conditioning(wheels);
        // `conditioning` is never NaN (0 for non-finite sums).
        if conditioning < MIN_MECANUM_CONDITIONING {
            return Err(KinematicsError::RankDeficient { conditioning });
        }
        let mut all = [wheels[0]; MAX_WHEELS];
        all[..count].copy_from_slice(wheels);
        let mut rim = [[0.0; 3]; MAX_WHEELS];
        let mut g = [[0.0; 3]; 3];
        for (row, w) in rim.iter_mut().zip(wheels) {
            let s = w.handedness.axis_sign();
            *row = [1.0, s, s * w.x_m - w.y_m];
            for i in 0..3 {
                for j in 0..3 {
                    g[i][j] += row[i] * row[j];
                }
            }
        }
        // Conditioning ≥ 1e-6 keeps the 3 × 3 inverse well away from singular.
        let g_inv = invert3(&g).ok_or(KinematicsError::RankDeficient { conditioning })?;
        // J = rim/r, so (JᵀJ)⁻¹Jᵀ = r·(rimᵀrim)⁻¹rimᵀ.
        let mut pseudo_inverse = [[0.0; MAX_WHEELS]; 3];
        for (i, p) in pseudo_inverse.iter_mut().enumerate() {
            for (k, row) in rim.iter().take(count).enumerate() {
                p[k] = wheel_radius_m * (0..3).map(|j| g_inv[i][j] * row[j]).sum::<f64>();
            }
        }
        Ok(Self {
            wheel_radius_m,
            wheels: all,
            count,
            rim,
            pseudo_inverse,
            conditioning,
        })
    }

    /// The thesis vehicle's four wheels of `geometry`, FL, FR, RL, RR at `(±lx, ±ly)`, rollers
    /// in the thesis's X: what [`MecanumGeometry::inverse`] and [`MecanumGeometry::forward`]
    /// compute.
    pub fn thesis(geometry: &MecanumGeometry) -> Result<Self, KinematicsError> {
        let (a, b) = (0.5 * geometry.wheelbase_m, 0.5 * geometry.track_m);
        let w = |x_m, y_m, handedness| WheelMount {
            x_m,
            y_m,
            handedness,
        };
        use RollerHandedness::{ForwardLeft as L, ForwardRight as R};
        Self::new(
            geometry.wheel_radius_m,
            &[w(a, b, R), w(a, -b, L), w(-a, b, L), w(-a, -b, R)],
        )
    }

    /// The wheels, in order.
    pub fn wheels(&self) -> &[WheelMount] {
        &self.wheels[..self.count]
    }

    /// How many wheels.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Never true (a layout has at least three wheels).
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The wheel radius \[m\].
    pub fn wheel_radius_m(&self) -> f64 {
        self.wheel_radius_m
    }

    /// The Jacobian's conditioning, in \[0, 1\] ([`MIN_MECANUM_CONDITIONING`]).
    pub fn conditioning(&self) -> f64 {
        self.conditioning
    }

    /// Inverse kinematics: twist → each wheel's speed \[rad/s\].
    pub fn inverse(&self, t: &Twist) -> WheelSpeeds {
        let mut rad_s = [0.0; MAX_WHEELS];
        for (w, row) in rad_s.iter_mut().zip(&self.rim).take(self.count) {
            *w =
                (row[0] * t.vx_m_s + row[1] * t.vy_m_s + row[2] * t.wz_rad_s) / self.wheel_radius_m;
        }
        WheelSpeeds {
            rad_s,
            count: self.count,
        }
    }

    /// Forward kinematics (odometry): wheel speeds \[rad/s\], one per wheel in order → the
    /// twist that fits them best (least squares).
    pub fn forward(&self, wheel_rad_s: &[f64]) -> Result<Twist, KinematicsError> {
        if wheel_rad_s.len() != self.count {
            return Err(KinematicsError::WheelCount {
                expected: self.count,
                got: wheel_rad_s.len(),
            });
        }
        let dot =
            |p: &[f64; MAX_WHEELS]| -> f64 { p.iter().zip(wheel_rad_s).map(|(a, b)| a * b).sum() };
        Ok(Twist::new(
            dot(&self.pseudo_inverse[0]),
            dot(&self.pseudo_inverse[1]),
            dot(&self.pseudo_inverse[2]),
        ))
    }

    /// The twist scaled as a whole so that no wheel exceeds `max_wheel_rad_s`: the fastest
    /// wheel then meets the limit and the direction of motion (the ratio of vx, vy and ωz) is
    /// kept (SPEC §4.4). Returns the twist and the factor (1 when within the limit, or when
    /// the limit is not a number ≥ 0, as [`super::saturate_wheels`] does).
    pub fn limit_twist(&self, t: &Twist, max_wheel_rad_s: f64) -> (Twist, f64) {
        let peak = self.inverse(t).peak_rad_s();
        if peak > max_wheel_rad_s && peak > 0.0 && max_wheel_rad_s >= 0.0 {
            let s = max_wheel_rad_s / peak;
            (t.scaled(s), s)
        } else {
            (*t, 1.0)
        }
    }
}

/// The conditioning of the layout's Jacobian (rows `[1, s_i, s_i·x_i − y_i]` about the wheels'
/// centroid): `det(JᵀJ) / (N²·2·Σ|p_i − p̄|²)`, in \[0, 1\] — the measure of
/// `sdu_model::layout::VehicleLayout::mecanum_conditioning`.
fn conditioning(wheels: &[WheelMount]) -> f64 {
    let n = wheels.len() as f64;
    let (mut cx, mut cy) = (0.0, 0.0);
    for w in wheels {
        cx += w.x_m / n;
        cy += w.y_m / n;
    }
    let mut g = [[0.0; 3]; 3];
    let mut spread_m2 = 0.0;
    for w in wheels {
        let (x, y) = (w.x_m - cx, w.y_m - cy);
        spread_m2 += x * x + y * y;
        let s = w.handedness.axis_sign();
        let row = [1.0, s, s * x - y];
        for i in 0..3 {
            for j in 0..3 {
                g[i][j] += row[i] * row[j];
            }
        }
    }
    let bound = n * n * 2.0 * spread_m2;
    let ratio = if bound > 0.0 { det3(&g) / bound } else { 0.0 };
    if ratio.is_finite() {
        ratio.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

fn det3(g: &[[f64; 3]; 3]) -> f64 {
    g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1])
        - g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0])
        + g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0])
}

/// The inverse of a 3 × 3 matrix by Gauss–Jordan elimination with partial pivoting; `None`
/// when a pivot vanishes.
fn invert3(m: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let mut a = *m;
    let mut inv = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for c in 0..3 {
        let p = (c..3).max_by(|&i, &j| libm::fabs(a[i][c]).total_cmp(&libm::fabs(a[j][c])))?;
        if a[p][c] == 0.0 || !a[p][c].is_finite() {
            return None;
        }
        a.swap(c, p);
        inv.swap(c, p);
        let d = a[c][c];
        for j in 0..3 {
            a[c][j] /= d;
            inv[c][j] /= d;
        }
        for r in 0..3 {
            if r != c {
                let f = a[r][c];
                for j in 0..3 {
                    a[r][j] -= f * a[c][j];
                    inv[r][j] -= f * inv[c][j];
                }
            }
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;
    use RollerHandedness::{ForwardLeft as L, ForwardRight as R};

    fn w(x_m: f64, y_m: f64, handedness: RollerHandedness) -> WheelMount {
        WheelMount {
            x_m,
            y_m,
            handedness,
        }
    }

    #[test]
    fn a_lone_wheel_turning_drives_along_its_contact_roller() {
        // The thesis FL alone at 1 rad/s: the least-squares twist of (1, 0, 0, 0) is
        // r/4·(1, −1, −1/k), forward and to the right, turning clockwise.
        let l = MecanumLayout::thesis(&MecanumGeometry::THESIS).expect("valid");
        let t = l.forward(&[1.0, 0.0, 0.0, 0.0]).expect("four");
        let q = 0.25 * 0.095;
        assert!(
            (t.vx_m_s - q).abs() < 1e-15 && (t.vy_m_s + q).abs() < 1e-15,
            "{t:?}"
        );
        assert!((t.wz_rad_s + q / 1.0).abs() < 1e-15, "{t:?}");
    }

    #[test]
    // i, j, k are the indices of the matrix product, written as in the formula.
    #[allow(clippy::needless_range_loop)]
    fn the_inverse_of_a_known_matrix_and_a_singular_one() {
        let m = [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]];
        let inv = invert3(&m).expect("regular");
        for i in 0..3 {
            for j in 0..3 {
                let e: f64 = (0..3).map(|k| m[i][k] * inv[k][j]).sum();
                assert!(
                    (e - if i == j { 1.0 } else { 0.0 }).abs() < 1e-15,
                    "{i}{j}: {e}"
                );
            }
        }
        assert_eq!(
            invert3(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]),
            None
        );
    }

    #[test]
    fn refusals_say_why() {
        assert_eq!(
            MecanumLayout::new(0.095, &[w(0.0, 0.0, R); 2]),
            Err(KinematicsError::TooFewWheels { count: 2 })
        );
        assert_eq!(
            MecanumLayout::new(0.095, &[w(0.0, 0.0, R); 9]),
            Err(KinematicsError::TooManyWheels { count: 9 })
        );
        let tri = [w(0.5, 0.3, R), w(0.5, -0.3, L), w(-0.5, 0.0, L)];
        assert_eq!(
            MecanumLayout::new(0.0, &tri),
            Err(KinematicsError::BadRadius { value: 0.0 })
        );
        let mut nan = tri;
        nan[2].y_m = f64::INFINITY;
        assert!(matches!(
            MecanumLayout::new(0.095, &nan),
            Err(KinematicsError::NotFinite {
                index: 2,
                what: "y_m",
                ..
            })
        ));
        let l = MecanumLayout::new(0.095, &tri).expect("valid");
        assert_eq!(
            l.forward(&[1.0, 2.0]),
            Err(KinematicsError::WheelCount {
                expected: 3,
                got: 2
            })
        );
    }
}
