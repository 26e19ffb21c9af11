//! The vehicle layout: which suspension-drive units a vehicle stands on, where each is
//! mounted and which way its rollers run (issue 24).
//!
//! Why a type: the unit exists to be modular (thesis ch. 1–2: units swapped in minutes, an
//! AGV "adapted to different requirements without a full redesign"), yet the rest of the
//! workspace knows one vehicle, four units at the corners of the wheelbase × track rectangle
//! in the order FL, FR, RL, RR. A [`VehicleLayout`] is the list that replaces that
//! assumption: 3 to [`MAX_UNITS`] [`UnitMount`]s, each with a name, its position in the body
//! frame and its roller handedness, and room for a per-unit [`UnitOverlay`].
//! [`VehicleLayout::thesis`] is today's vehicle, unit for unit.
//!
//! Fixed-size and `Copy` (no allocation): the crate is `no_std` and the layout is meant to
//! travel with the parameters into the twin and, converted, into the controller, whose arrays
//! are sized by the same maximum.
//!
//! Positions: x forward, y left (REP 103) from the body's reference point, the centre of the
//! thesis wheel rectangle (the point `vehicle.cg_offset_x_m`/`_y_m` are measured from), of
//! the wheel's floor contact in plan, as the twin places its corners. [`VehicleLayout::validate`]
//! refuses a layout the vehicle cannot be built or driven on, each error naming the unit and
//! what is allowed ([`LayoutError`]).

use crate::math::{fabs, sqrt};
use crate::plane;

/// The most units a layout holds: 8. The largest vehicle issue 24 asks for is a 2000 kg cart
/// on eight units (the thesis's 250 kg per unit, §2.4); the controller's fixed arrays and
/// every per-unit table are sized by it, so a larger maximum costs memory in every build.
pub const MAX_UNITS: usize = 8;

// The plane geometry's buffers hold every unit.
const _: () = assert!(plane::CAPACITY == MAX_UNITS);

/// The fewest units a layout holds: 3, the fewest points a rigid body stands on.
pub const MIN_UNITS: usize = 3;

/// The longest unit name \[bytes\]: 12, room for names like `mid_left` or `rear_left_2`
/// (names become parts of configuration keys and column names, so they stay short).
pub const MAX_NAME_LEN: usize = 12;

/// How far a layout's wheels may be from one line before it counts as collinear \[m\]: 1 mm,
/// assumed: a mounting tolerance; units closer to one line than this give the body no width
/// to stand on.
pub const COLLINEAR_TOLERANCE_M: f64 = 1e-3;

/// The smallest conditioning of the mecanum Jacobian a layout may have \[-\]: 1e-6, assumed.
/// The Jacobian `J` has a row `[1, s_i, s_i·x_i − y_i]` per wheel (the wheel's rim speed per
/// body twist `(vx, vy, ωz)`, [`RollerHandedness::axis_sign`] `s_i`); its conditioning is
/// `det(JᵀJ) / (N²·2·Σ|p_i − p̄|²)`, in \[0, 1\] (Hadamard's inequality, the yaw column bounded
/// by √2 × each wheel's distance from the units' centroid `p̄`), independent of the
/// reference point; the thesis layout has 0.96, a rank-deficient one 0. Near 0 some body
/// motion barely turns the wheels: at 1e-6 it needs about a thousand times the wheel torque,
/// and odometry amplifies wheel-speed error as much, so below it the layout counts as
/// rank-deficient.
pub const MIN_MECANUM_CONDITIONING: f64 = 1e-6;

/// A unit's name: 1 to [`MAX_NAME_LEN`] ASCII letters, digits or `_`, starting with a letter
/// (it becomes part of keys and column names). Stored inline, so the layout stays `Copy`.
/// Two names that differ only in case are the same unit (columns are written lower-case).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct UnitName {
    bytes: [u8; MAX_NAME_LEN],
    len: u8,
}

/// Why a string is not a [`UnitName`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum NameError {
    /// Empty, or longer than [`MAX_NAME_LEN`] bytes.
    #[error("a unit name has 1 to {MAX_NAME_LEN} characters (got {len})")]
    Length {
        /// Its length in bytes.
        len: usize,
    },
    /// A character other than an ASCII letter, digit or `_`, or a first one that is no letter.
    #[error(
        "a unit name is ASCII letters, digits and `_`, starting with a letter (byte {position} is not allowed)"
    )]
    Character {
        /// Where, counted from 0.
        position: usize,
    },
}

impl UnitName {
    /// The name `s`, checked.
    pub const fn new(s: &str) -> Result<Self, NameError> {
        let b = s.as_bytes();
        if b.is_empty() || b.len() > MAX_NAME_LEN {
            return Err(NameError::Length { len: b.len() });
        }
        let mut i = 0;
        while i < b.len() {
            let c = b[i];
            let ok = c.is_ascii_alphabetic() || (i > 0 && (c.is_ascii_digit() || c == b'_'));
            if !ok {
                return Err(NameError::Character { position: i });
            }
            i += 1;
        }
        Ok(Self::literal(s))
    }

    /// A name known valid (the crate's own constants; the tests check them with [`Self::new`]).
    const fn literal(s: &str) -> Self {
        let b = s.as_bytes();
        let mut bytes = [0u8; MAX_NAME_LEN];
        let mut i = 0;
        while i < b.len() && i < MAX_NAME_LEN {
            bytes[i] = b[i];
            i += 1;
        }
        Self {
            bytes,
            len: i as u8,
        }
    }

    /// The name as written.
    pub fn as_str(&self) -> &str {
        // Only ASCII is ever stored, so this cannot fail; "" keeps it panic-free regardless.
        core::str::from_utf8(&self.bytes[..self.len as usize]).unwrap_or("")
    }

    /// True when the two names differ at most in case (the same unit).
    pub fn same_unit(&self, other: &UnitName) -> bool {
        self.as_str().eq_ignore_ascii_case(other.as_str())
    }
}

impl core::fmt::Display for UnitName {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl core::fmt::Debug for UnitName {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}

/// Which way a mecanum wheel's rollers run, named by the axis of the roller in contact with
/// the floor (45° to the wheel's axle, in plan; vendors' "left-hand"/"right-hand" labels
/// disagree between catalogues, so the axis is the definition). A wheel turning forward pushes
/// the body along its contact roller's axis, so the name says where a wheel alone drives the
/// vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RollerHandedness {
    /// Contact roller axis `(1, −1)/√2`: a wheel turning forward drives the body forward and
    /// to the right. The thesis's FL and RR (thesis Fig. 3.33; the twin's `Corner::roller_axis`).
    ForwardRight,
    /// Contact roller axis `(1, 1)/√2`: forward and to the left. The thesis's FR and RL.
    ForwardLeft,
}

impl RollerHandedness {
    /// `s` of the contact roller axis `(1, s)/√2`: −1 for [`Self::ForwardRight`], +1 for
    /// [`Self::ForwardLeft`].
    pub const fn axis_sign(self) -> f64 {
        match self {
            RollerHandedness::ForwardRight => -1.0,
            RollerHandedness::ForwardLeft => 1.0,
        }
    }

    /// Unit vector of the contact roller's axis in the body's plane (x forward, y left).
    pub fn roller_axis(self) -> [f64; 2] {
        let c = core::f64::consts::FRAC_1_SQRT_2;
        [c, self.axis_sign() * c]
    }

    /// `forward_right` or `forward_left` (the configuration's spelling, later).
    pub const fn name(self) -> &'static str {
        match self {
            RollerHandedness::ForwardRight => "forward_right",
            RollerHandedness::ForwardLeft => "forward_left",
        }
    }
}

/// What one unit has of its own beyond the vehicle's unit parameters: nothing yet. Issue 24
/// gives it a different strut charge, a heavier unit and the unit's identity (its pot
/// calibration, gas charge, plunger zero); the field exists so a layout keeps its shape when
/// they arrive.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct UnitOverlay {}

impl UnitOverlay {
    /// No overlay: the unit is the vehicle's unit as configured.
    pub const NONE: UnitOverlay = UnitOverlay {};
}

/// One unit of a layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitMount {
    /// Its name (FL, FR, RL, RR in the thesis layout).
    pub name: UnitName,
    /// Forward position of the wheel's floor contact from the body's reference point \[m\].
    pub x_m: f64,
    /// Leftward position \[m\].
    pub y_m: f64,
    /// Which way its rollers run.
    pub handedness: RollerHandedness,
    /// What differs from the vehicle's unit parameters (nothing yet).
    pub overlay: UnitOverlay,
}

impl UnitMount {
    /// A unit without overlay.
    pub const fn new(name: UnitName, x_m: f64, y_m: f64, handedness: RollerHandedness) -> Self {
        Self {
            name,
            x_m,
            y_m,
            handedness,
            overlay: UnitOverlay::NONE,
        }
    }

    /// `[x, y]` \[m\].
    pub const fn position_m(&self) -> [f64; 2] {
        [self.x_m, self.y_m]
    }
}

/// What a layout is checked against: the body it is mounted under and the wheels' size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayoutBounds {
    /// Length of the body, centred on the reference point \[m\]. The configuration has no body
    /// outline of its own: `vehicle.body_length_m` (the inertia box) is the nearest.
    pub body_length_m: f64,
    /// Width of the body, centred on the reference point \[m\] (`vehicle.body_width_m`).
    pub body_width_m: f64,
    /// Wheel radius \[m\] (`unit.wheel_radius_m`): two wheels whose contacts are closer than a
    /// wheel diameter overlap, so that is "one spot".
    pub wheel_radius_m: f64,
}

impl LayoutBounds {
    /// The bounds of the configured vehicle: its inertia box and wheel.
    pub fn of_unit(u: &crate::UnitParams) -> Self {
        Self {
            body_length_m: u.vehicle.body_length_m,
            body_width_m: u.vehicle.body_width_m,
            wheel_radius_m: u.wheel.radius_m,
        }
    }
}

/// A layout the vehicle cannot be built or driven on.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LayoutError {
    /// Fewer than [`MIN_UNITS`] units.
    #[error("a vehicle stands on at least {MIN_UNITS} units (got {count})")]
    TooFewUnits {
        /// How many were given.
        count: usize,
    },
    /// More than [`MAX_UNITS`] units.
    #[error("a vehicle has at most {MAX_UNITS} units (got {count})")]
    TooManyUnits {
        /// How many were given.
        count: usize,
    },
    /// Two units with one name (names differing only in case are one name).
    #[error("units {first} and {second} have the same name; each unit needs its own")]
    DuplicateName {
        /// The first unit's name.
        first: UnitName,
        /// The second's.
        second: UnitName,
    },
    /// A position that is no number.
    #[error("unit {unit}: its {what} is {value}; a position is a finite number of metres")]
    NotFinite {
        /// The unit.
        unit: UnitName,
        /// `x_m` or `y_m`.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// Two units closer than a wheel diameter: their wheels overlap.
    #[error(
        "units {unit} and {other} are {} m apart; wheels need at least a wheel diameter ({} m) between their contacts",
        sdu_params::Num(*.distance_m),
        sdu_params::Num(*.min_distance_m)
    )]
    SameSpot {
        /// The later unit.
        unit: UnitName,
        /// The earlier one it collides with.
        other: UnitName,
        /// Their distance \[m\].
        distance_m: f64,
        /// The least allowed \[m\].
        min_distance_m: f64,
    },
    /// A unit outside the body's length × width.
    #[error(
        "unit {unit} at x = {} m, y = {} m is outside the body; allowed: |x| <= {} m (half vehicle.body_length_m), |y| <= {} m (half vehicle.body_width_m)",
        sdu_params::Num(*.x_m),
        sdu_params::Num(*.y_m),
        sdu_params::Num(*.half_length_m),
        sdu_params::Num(*.half_width_m)
    )]
    OutsideBody {
        /// The unit.
        unit: UnitName,
        /// Its x \[m\].
        x_m: f64,
        /// Its y \[m\].
        y_m: f64,
        /// Half the body length \[m\].
        half_length_m: f64,
        /// Half the body width \[m\].
        half_width_m: f64,
    },
    /// All units on one line: the body has no width to stand on.
    #[error(
        "the units lie on one line (within {} m; the tolerance is {} m): a body cannot stand on them",
        sdu_params::Num(*.width_m),
        sdu_params::Num(COLLINEAR_TOLERANCE_M)
    )]
    Collinear {
        /// How far the units are from one line \[m\].
        width_m: f64,
    },
    /// The wheels cannot produce all three body velocities (the mecanum Jacobian's rank < 3).
    #[error(
        "the wheels cannot produce all three body velocities (vx, vy, yaw rate): {reason} (Jacobian conditioning {}, at least {} needed)",
        sdu_params::Num(*.conditioning),
        sdu_params::Num(MIN_MECANUM_CONDITIONING)
    )]
    KinematicRank {
        /// Why, in words.
        reason: &'static str,
        /// The Jacobian's conditioning ([`MIN_MECANUM_CONDITIONING`]).
        conditioning: f64,
    },
}

/// Where a vehicle's units are: 3 to [`MAX_UNITS`] [`UnitMount`]s in a fixed array.
/// Two layouts are equal when their units are, in order (the unused slots do not count).
#[derive(Clone, Copy, Debug)]
pub struct VehicleLayout {
    units: [UnitMount; MAX_UNITS],
    count: usize,
}

impl PartialEq for VehicleLayout {
    fn eq(&self, other: &Self) -> bool {
        self.units() == other.units()
    }
}

impl VehicleLayout {
    /// Today's vehicle: four units at the corners of the `wheelbase_m` × `track_m` rectangle
    /// centred on the reference point, in the order FL, FR, RL, RR, rollers in the thesis's
    /// X (Fig. 3.33): FL and RR [`RollerHandedness::ForwardRight`], FR and RL
    /// [`RollerHandedness::ForwardLeft`].
    pub const fn thesis(wheelbase_m: f64, track_m: f64) -> Self {
        let (a, b) = (0.5 * wheelbase_m, 0.5 * track_m);
        let unused = UnitMount::new(
            UnitName::literal("unused"),
            0.0,
            0.0,
            RollerHandedness::ForwardRight,
        );
        let mut units = [unused; MAX_UNITS];
        units[0] = UnitMount::new(
            UnitName::literal("FL"),
            a,
            b,
            RollerHandedness::ForwardRight,
        );
        units[1] = UnitMount::new(
            UnitName::literal("FR"),
            a,
            -b,
            RollerHandedness::ForwardLeft,
        );
        units[2] = UnitMount::new(
            UnitName::literal("RL"),
            -a,
            b,
            RollerHandedness::ForwardLeft,
        );
        units[3] = UnitMount::new(
            UnitName::literal("RR"),
            -a,
            -b,
            RollerHandedness::ForwardRight,
        );
        Self { units, count: 4 }
    }

    /// A layout of `units`, in their order. Only the count is checked here (what the fixed
    /// array can hold); [`Self::validate`] checks the rest.
    pub fn from_units(units: &[UnitMount]) -> Result<Self, LayoutError> {
        let count = units.len();
        if count < MIN_UNITS {
            return Err(LayoutError::TooFewUnits { count });
        }
        if count > MAX_UNITS {
            return Err(LayoutError::TooManyUnits { count });
        }
        let mut all = [units[0]; MAX_UNITS];
        all[..count].copy_from_slice(units);
        Ok(Self { units: all, count })
    }

    /// The units, in order.
    pub fn units(&self) -> &[UnitMount] {
        &self.units[..self.count]
    }

    /// How many units.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Never true (a layout has at least [`MIN_UNITS`]); for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The units' positions `[x, y]` \[m\]: the first [`Self::len`] entries (the rest 0).
    pub fn positions_m(&self) -> [[f64; 2]; MAX_UNITS] {
        let mut out = [[0.0; 2]; MAX_UNITS];
        for (o, u) in out.iter_mut().zip(self.units()) {
            *o = u.position_m();
        }
        out
    }

    /// The conditioning of the mecanum Jacobian, [`MIN_MECANUM_CONDITIONING`] says how it is
    /// defined; 0 for a layout with a non-finite position or all units on one spot.
    pub fn mecanum_conditioning(&self) -> f64 {
        let units = self.units();
        let n = units.len() as f64;
        let (mut cx, mut cy) = (0.0, 0.0);
        for u in units {
            cx += u.x_m / n;
            cy += u.y_m / n;
        }
        let mut g = [[0.0; 3]; 3];
        let mut spread_m2 = 0.0;
        for u in units {
            // Rows about the centroid: the determinant is the same about any point (the
            // shift adds multiples of the first two columns to the third), the sums smaller.
            let (x, y) = (u.x_m - cx, u.y_m - cy);
            spread_m2 += x * x + y * y;
            let s = u.handedness.axis_sign();
            let row = [1.0, s, s * x - y];
            for (i, gi) in g.iter_mut().enumerate() {
                for (j, gij) in gi.iter_mut().enumerate() {
                    *gij += row[i] * row[j];
                }
            }
        }
        let det = g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1])
            - g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0])
            + g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0]);
        let bound = n * n * 2.0 * spread_m2;
        let ratio = if bound > 0.0 { det / bound } else { 0.0 };
        if ratio.is_finite() {
            ratio.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Check the layout against the body and wheels it is for: names distinct, positions
    /// finite, inside the body, no two wheels overlapping, not all on one line, and wheels
    /// that can produce every body velocity. The first problem found is returned.
    pub fn validate(&self, bounds: &LayoutBounds) -> Result<(), LayoutError> {
        let count = self.count;
        if count < MIN_UNITS {
            return Err(LayoutError::TooFewUnits { count });
        }
        if count > MAX_UNITS {
            return Err(LayoutError::TooManyUnits { count });
        }
        let units = self.units();
        for (i, u) in units.iter().enumerate() {
            for (what, value) in [("x_m", u.x_m), ("y_m", u.y_m)] {
                if !value.is_finite() {
                    return Err(LayoutError::NotFinite {
                        unit: u.name,
                        what,
                        value,
                    });
                }
            }
            for earlier in &units[..i] {
                if earlier.name.same_unit(&u.name) {
                    return Err(LayoutError::DuplicateName {
                        first: earlier.name,
                        second: u.name,
                    });
                }
            }
        }
        let (half_length_m, half_width_m) = (0.5 * bounds.body_length_m, 0.5 * bounds.body_width_m);
        // A unit exactly on the edge is inside; the slack covers the rounding of `L/2`.
        let slack = 1e-12 * (1.0 + half_length_m.max(half_width_m));
        for u in units {
            if fabs(u.x_m) > half_length_m + slack || fabs(u.y_m) > half_width_m + slack {
                return Err(LayoutError::OutsideBody {
                    unit: u.name,
                    x_m: u.x_m,
                    y_m: u.y_m,
                    half_length_m,
                    half_width_m,
                });
            }
        }
        let min_distance_m = 2.0 * bounds.wheel_radius_m;
        for (i, u) in units.iter().enumerate() {
            for earlier in &units[..i] {
                let (dx, dy) = (u.x_m - earlier.x_m, u.y_m - earlier.y_m);
                let distance_m = sqrt(dx * dx + dy * dy);
                if distance_m < min_distance_m {
                    return Err(LayoutError::SameSpot {
                        unit: u.name,
                        other: earlier.name,
                        distance_m,
                        min_distance_m,
                    });
                }
            }
        }
        let width_m = plane::width_off_line_m(&self.positions_m()[..count]);
        if width_m < COLLINEAR_TOLERANCE_M {
            return Err(LayoutError::Collinear { width_m });
        }
        let conditioning = self.mecanum_conditioning();
        if conditioning < MIN_MECANUM_CONDITIONING {
            let first = units[0].handedness;
            let reason = if units.iter().all(|u| u.handedness == first) {
                "all rollers run one way, so no wheel can drive the body across its rollers"
            } else {
                "the lines through the wheels along their contact rollers meet in one point, so the wheels cannot turn the body about it"
            };
            return Err(LayoutError::KinematicRank {
                reason,
                conditioning,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::ToString;

    fn bounds() -> LayoutBounds {
        LayoutBounds {
            body_length_m: 1.6,
            body_width_m: 1.0,
            wheel_radius_m: 0.095,
        }
    }

    fn mount(name: &str, x_m: f64, y_m: f64, h: RollerHandedness) -> UnitMount {
        UnitMount::new(UnitName::new(name).expect("valid name"), x_m, y_m, h)
    }

    use RollerHandedness::{ForwardLeft as L, ForwardRight as R};

    #[test]
    fn the_thesis_names_are_valid_names_and_the_layout_is_valid() {
        let t = VehicleLayout::thesis(1.2, 0.8);
        let names: [&str; 4] = core::array::from_fn(|i| t.units()[i].name.as_str());
        assert_eq!(names, ["FL", "FR", "RL", "RR"]);
        for u in t.units() {
            assert_eq!(UnitName::new(u.name.as_str()), Ok(u.name));
        }
        assert_eq!(t.validate(&bounds()), Ok(()));
        // The unused slots do not count.
        assert_eq!(VehicleLayout::from_units(t.units()), Ok(t));
        // Orthogonal columns, det(JᵀJ) = 4·4·4·k² with k = 0.6 + 0.4; the bound
        // 4²·2·4·(0.6² + 0.4²).
        let expected = 64.0 / (16.0 * 8.0 * 0.52);
        assert!((t.mecanum_conditioning() - expected).abs() < 1e-14);
    }

    #[test]
    fn names_are_checked_and_compared_without_case() {
        assert_eq!(UnitName::new(""), Err(NameError::Length { len: 0 }));
        assert_eq!(
            UnitName::new("a_very_long_name"),
            Err(NameError::Length { len: 16 })
        );
        assert_eq!(
            UnitName::new("1st"),
            Err(NameError::Character { position: 0 })
        );
        assert_eq!(
            UnitName::new("mid left"),
            Err(NameError::Character { position: 3 })
        );
        let a = UnitName::new("mid_l2").expect("valid");
        assert_eq!(a.as_str(), "mid_l2");
        assert!(a.same_unit(&UnitName::new("MID_L2").expect("valid")));
        assert!(!a.same_unit(&UnitName::new("mid_l").expect("valid")));
    }

    #[test]
    fn the_count_is_refused_outside_three_to_eight() {
        let u = mount("a", 0.0, 0.0, R);
        assert_eq!(
            VehicleLayout::from_units(&[u, u]),
            Err(LayoutError::TooFewUnits { count: 2 })
        );
        assert_eq!(
            VehicleLayout::from_units(&[u; 9]),
            Err(LayoutError::TooManyUnits { count: 9 })
        );
        assert_eq!(VehicleLayout::from_units(&[u; 8]).map(|l| l.len()), Ok(8));
    }

    #[test]
    fn each_geometric_problem_is_refused_naming_the_unit() {
        let ok = [
            mount("a", 0.6, 0.4, R),
            mount("b", 0.6, -0.4, L),
            mount("c", -0.6, 0.0, L),
        ];
        let layout = |u: &[UnitMount]| VehicleLayout::from_units(u).expect("count");
        assert_eq!(layout(&ok).validate(&bounds()), Ok(()));

        let mut dup = ok;
        dup[2].name = UnitName::new("A").expect("valid");
        assert!(matches!(
            layout(&dup).validate(&bounds()),
            Err(LayoutError::DuplicateName { first, second }) if first.as_str() == "a" && second.as_str() == "A"
        ));

        let mut nan = ok;
        nan[1].y_m = f64::NAN;
        assert!(matches!(
            layout(&nan).validate(&bounds()),
            Err(LayoutError::NotFinite { unit, what: "y_m", .. }) if unit.as_str() == "b"
        ));

        let mut outside = ok;
        outside[2].x_m = -0.81;
        let e = layout(&outside).validate(&bounds()).expect_err("outside");
        assert!(matches!(e, LayoutError::OutsideBody { unit, .. } if unit.as_str() == "c"));
        // On the edge is inside.
        outside[2].x_m = -0.8;
        assert_eq!(layout(&outside).validate(&bounds()), Ok(()));

        let mut close = ok;
        close[1] = mount("b", 0.6, 0.4 - 0.18, L);
        let e = layout(&close).validate(&bounds()).expect_err("one spot");
        assert!(
            matches!(e, LayoutError::SameSpot { unit, other, distance_m, min_distance_m }
                if unit.as_str() == "b" && other.as_str() == "a"
                    && (distance_m - 0.18).abs() < 1e-12 && min_distance_m == 0.19),
            "{e:?}"
        );

        let line = [
            mount("a", 0.6, 0.0, R),
            mount("b", 0.0, 0.0005, L),
            mount("c", -0.6, 0.0, L),
        ];
        assert!(matches!(
            layout(&line).validate(&bounds()),
            Err(LayoutError::Collinear { width_m }) if (width_m - 0.0005).abs() < 1e-12
        ));
    }

    #[test]
    fn one_handedness_or_concurrent_roller_lines_cannot_drive_every_twist() {
        // All rollers one way: the translation across them needs no wheel turning.
        let mut one_way = VehicleLayout::thesis(1.2, 0.8);
        for u in one_way.units.iter_mut() {
            u.handedness = R;
        }
        let e = one_way.validate(&bounds()).expect_err("rank");
        assert!(
            matches!(e, LayoutError::KinematicRank { reason, conditioning }
                if reason.starts_with("all rollers") && conditioning == 0.0),
            "{e:?}"
        );
        // A square with the rollers swapped (an "O" from above): every contact roller's line
        // passes through the centre, so a yaw about it turns no wheel.
        let mut swapped = VehicleLayout::thesis(0.8, 0.8);
        for u in swapped.units.iter_mut() {
            u.handedness = if u.handedness == R { L } else { R };
        }
        let e = swapped.validate(&bounds()).expect_err("rank");
        assert!(
            matches!(e, LayoutError::KinematicRank { reason, .. } if reason.contains("meet in one point")),
            "{e:?}"
        );
        // The same swap on the 1.2 × 0.8 rectangle is full rank (the lines do not meet).
        let mut swapped_rect = VehicleLayout::thesis(1.2, 0.8);
        for u in swapped_rect.units.iter_mut() {
            u.handedness = if u.handedness == R { L } else { R };
        }
        assert_eq!(swapped_rect.validate(&bounds()), Ok(()));
    }

    #[test]
    fn errors_say_what_is_allowed() {
        let e = LayoutError::OutsideBody {
            unit: UnitName::new("ML").expect("valid"),
            x_m: 0.0,
            y_m: 0.6,
            half_length_m: 0.8,
            half_width_m: 0.5,
        };
        let text = e.to_string();
        assert!(text.contains("unit ML"), "{text}");
        assert!(
            text.contains("|y| <= 0.5 m (half vehicle.body_width_m)"),
            "{text}"
        );
        let e = LayoutError::TooManyUnits { count: 9 };
        assert_eq!(e.to_string(), "a vehicle has at most 8 units (got 9)");
    }
}
