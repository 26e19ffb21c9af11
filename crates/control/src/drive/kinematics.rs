//! Mecanum kinematics (thesis §3.3.3, Fig. 3.33/3.34), with the equations of the
//! ros2_controllers `mecanum_drive_controller` (`src/mecanum_drive_controller.cpp`,
//! inverse kinematics, and `src/odometry.cpp`, forward kinematics; base frame at the
//! centre, no offset).
//!
//! Body twist (x forward, y left, z up, REP 103), wheel order FL, FR, RL, RR, wheel speeds
//! positive when the wheel rolls the vehicle forward, rollers at 45°, `k = lx + ly`,
//! `lx = wheelbase/2`, `ly = track/2`. The equations hold for the usual layout of thesis
//! Fig. 3.33 in which the axis of each wheel's *floor-contact* roller is perpendicular to
//! the line from that wheel to the vehicle centre (the contact rollers draw an "O"; seen
//! from above, the top rollers draw an "X"). Derivation, FL at (lx, ly): the contact roller
//! axis is a = (1, −1)/√2, the wheel must supply the velocity component along a, so
//! `ω·r·(x̂·a) = v_contact·a` with `v_contact = (vx − ωz·ly, vy + ωz·lx)`, giving
//! `ω_FL·r = vx − vy − (lx + ly)·ωz`; the other three follow by mirror symmetry.
//!
//! ```text
//! ω_FL = (vx − vy − k·ωz)/r      ω_FR = (vx + vy + k·ωz)/r
//! ω_RL = (vx + vy − k·ωz)/r      ω_RR = (vx − vy + k·ωz)/r
//!
//! vx = r/4·( ω_FL + ω_FR + ω_RL + ω_RR)
//! vy = r/4·(−ω_FL + ω_FR + ω_RL − ω_RR)
//! ωz = r/(4k)·(−ω_FL + ω_FR − ω_RL + ω_RR)
//! ```
//!
//! The forward map is the left inverse of the inverse map (4 wheels, 3 DOF): forward ∘
//! inverse is the identity on twists; inverse ∘ forward projects wheel speeds onto the
//! kinematically consistent subspace.

/// A planar body twist (REP 103).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist {
    /// Forward velocity \[m/s\].
    pub vx_m_s: f64,
    /// Leftward velocity \[m/s\].
    pub vy_m_s: f64,
    /// Yaw rate, counter-clockwise seen from above \[rad/s\].
    pub wz_rad_s: f64,
}

impl Twist {
    /// Zero twist.
    pub const ZERO: Twist = Twist {
        vx_m_s: 0.0,
        vy_m_s: 0.0,
        wz_rad_s: 0.0,
    };

    /// A twist from its components.
    pub const fn new(vx_m_s: f64, vy_m_s: f64, wz_rad_s: f64) -> Self {
        Self {
            vx_m_s,
            vy_m_s,
            wz_rad_s,
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.vx_m_s.is_finite() && self.vy_m_s.is_finite() && self.wz_rad_s.is_finite()
    }

    /// Linear speed |(vx, vy)| \[m/s\].
    pub fn speed_m_s(&self) -> f64 {
        libm::hypot(self.vx_m_s, self.vy_m_s)
    }

    /// Every component scaled by `s`.
    #[must_use]
    pub fn scaled(&self, s: f64) -> Twist {
        Twist::new(self.vx_m_s * s, self.vy_m_s * s, self.wz_rad_s * s)
    }
}

/// Wheel index: FL, FR, RL, RR (the order used everywhere).
pub const FL: usize = 0;
/// Front right.
pub const FR: usize = 1;
/// Rear left.
pub const RL: usize = 2;
/// Rear right.
pub const RR: usize = 3;

/// Geometry of the mecanum base (the ranges: what the kinematics accept of the hardware,
/// `crate::plant_values::PlantValues`).
#[derive(Clone, Copy, Debug, Default, PartialEq, sdu_params::Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MecanumGeometry {
    /// Wheel radius r: 0.095 m (the thesis's "95 mm diameter" is a radius).
    #[param(
        default = 0.095,
        unit = "m",
        range = "[0.01, 1]",
        source = "thesis §5, Table 5.1"
    )]
    pub wheel_radius_m: f64,
    /// Wheelbase, front–rear axle distance: 1.2 m.
    #[param(
        default = 1.2,
        unit = "m",
        range = "[0.01, 20]",
        source = "SPEC §1, assumed"
    )]
    pub wheelbase_m: f64,
    /// Track, left–right wheel distance: 0.8 m.
    #[param(
        default = 0.8,
        unit = "m",
        range = "[0.01, 20]",
        source = "SPEC §1, assumed"
    )]
    pub track_m: f64,
}

impl MecanumGeometry {
    /// `k = lx + ly` \[m\].
    pub fn k_m(&self) -> f64 {
        0.5 * (self.wheelbase_m + self.track_m)
    }

    /// Inverse kinematics: twist → wheel speeds \[rad/s\], FL, FR, RL, RR.
    pub fn inverse(&self, t: &Twist) -> [f64; 4] {
        let r = self.wheel_radius_m;
        let kw = self.k_m() * t.wz_rad_s;
        [
            (t.vx_m_s - t.vy_m_s - kw) / r,
            (t.vx_m_s + t.vy_m_s + kw) / r,
            (t.vx_m_s + t.vy_m_s - kw) / r,
            (t.vx_m_s - t.vy_m_s + kw) / r,
        ]
    }

    /// Forward kinematics: wheel speeds \[rad/s\] (FL, FR, RL, RR) → twist.
    pub fn forward(&self, w: &[f64; 4]) -> Twist {
        let q = 0.25 * self.wheel_radius_m;
        Twist {
            vx_m_s: q * (w[FL] + w[FR] + w[RL] + w[RR]),
            vy_m_s: q * (-w[FL] + w[FR] + w[RL] - w[RR]),
            wz_rad_s: q / self.k_m() * (-w[FL] + w[FR] - w[RL] + w[RR]),
        }
    }
}

/// Scale all four wheel speeds together so none exceeds `max_rad_s`; returns the factor
/// applied (1 when within limits). Scaling all wheels by one factor scales the twist by the
/// same factor: the direction of motion is kept (SPEC §4.4).
pub fn saturate_wheels(w: &mut [f64; 4], max_rad_s: f64) -> f64 {
    let peak = w.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if peak > max_rad_s && peak > 0.0 && max_rad_s >= 0.0 {
        let s = max_rad_s / peak;
        for x in w.iter_mut() {
            *x *= s;
        }
        s
    } else {
        1.0
    }
}
