//! Static load sharing: what each of N units carries when a rigid body stands on them
//! (issue 24).
//!
//! Why: on three supports the loads follow from statics alone; on four or more a rigid body
//! is statically indeterminate and the share of each unit depends on how stiff each support
//! is. The thesis vehicle hides this: four equal supports at the corners of a rectangle give
//! the lever rule (the twin's static loads). Six or eight units, a stiffer strut, a unit off
//! the corner do not, and the load each unit carries is what the strut's charge, the drive
//! demand and the "250 kg per unit" objective are checked against.
//!
//! The model: each support is a vertical spring of stiffness `K_i` at `(x_i, y_i)` (x forward,
//! y left), touching the unloaded, level body (a flat floor, supports of equal free height).
//! The body sinks by `c` and tilts, so support `i` is compressed by `δ_i = A_i·q` with
//! `A_i = [1, y_i, −x_i]` and `q = (c, r_x, r_y)` the body's compression at the reference
//! point and its compression gradients (per metre left, per metre back). The supports push
//! with `F_i = K_i·δ_i`; equilibrium with the load `w` ([`BodyLoad`]) is `AᵀF = w`, so
//!
//! ```text
//! q = (AᵀKA)⁻¹·w,    F = K·A·q
//! ```
//!
//! the minimum of the elastic energy `½·Σ F_i²/K_i` among the force sets in equilibrium.
//! A support cannot pull: where `F_i` would be negative the unit lifts off. The active set
//! drops the most negative support and solves again, and takes back a lifted support the body
//! would sink into, until every support in contact carries `F_i ≥ 0` and every lifted one has
//! a gap (`δ_i ≤ 0`) — the conditions (Karush–Kuhn–Tucker) of the unilateral energy minimum.
//! The load's centre must lie inside the polygon of the supports, or the body tips.

use crate::layout::MAX_UNITS;
use crate::plane;

/// One support: a vertical spring under the body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Support {
    /// Forward position from the reference point \[m\].
    pub x_m: f64,
    /// Leftward position \[m\].
    pub y_m: f64,
    /// Vertical stiffness \[N/m\] (> 0): the unit's strut and roller in series, at the wheel.
    pub stiffness_n_per_m: f64,
}

/// What the supports must carry together: the vertical force and its moments about the
/// reference point's x and y axes, as reactions. `AᵀF = w` means `ΣF_i = force_n`,
/// `ΣF_i·y_i = moment_x_n_m`, `−ΣF_i·x_i = moment_y_n_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyLoad {
    /// Total vertical load \[N\] (> 0).
    pub force_n: f64,
    /// `Σ F_i·y_i` \[N·m\]: + when the load sits left of the reference point.
    pub moment_x_n_m: f64,
    /// `−Σ F_i·x_i` \[N·m\]: + when the load sits behind it.
    pub moment_y_n_m: f64,
}

impl BodyLoad {
    /// The weight of `mass_kg` with its centre of gravity at `(cg_x_m, cg_y_m)`:
    /// `w = m·g·(1, y_cg, −x_cg)`.
    pub fn of_weight(mass_kg: f64, gravity_m_s2: f64, cg_x_m: f64, cg_y_m: f64) -> Self {
        let w = mass_kg * gravity_m_s2;
        Self {
            force_n: w,
            moment_x_n_m: w * cg_y_m,
            moment_y_n_m: -w * cg_x_m,
        }
    }

    /// Where the load acts: `(x, y)` \[m\] with `x = −M_y/F`, `y = M_x/F`.
    pub fn centre_m(&self) -> [f64; 2] {
        [
            -self.moment_y_n_m / self.force_n,
            self.moment_x_n_m / self.force_n,
        ]
    }
}

/// The static loads of the supports, in their order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticLoads {
    forces_n: [f64; MAX_UNITS],
    compressions_m: [f64; MAX_UNITS],
    in_contact: [bool; MAX_UNITS],
    body_compression: [f64; 3],
    count: usize,
}

impl StaticLoads {
    /// The force each support carries \[N\] (0 for a lifted one).
    pub fn forces_n(&self) -> &[f64] {
        &self.forces_n[..self.count]
    }
    /// How far the body compresses each support `δ_i = A_i·q` \[m\]; ≤ 0 for a lifted one
    /// (minus its gap).
    pub fn compressions_m(&self) -> &[f64] {
        &self.compressions_m[..self.count]
    }
    /// Whether each support is in contact (false: it lifted off).
    pub fn in_contact(&self) -> &[bool] {
        &self.in_contact[..self.count]
    }
    /// The body's compression at the reference point \[m\] and its gradients: per metre left
    /// \[m/m\] and per metre back \[m/m\] (`q` of the module docs).
    pub fn body_compression(&self) -> [f64; 3] {
        self.body_compression
    }
}

/// A load sharing that has no answer.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LoadSharingError {
    /// Fewer than three supports.
    #[error("a body stands on at least 3 supports (got {count})")]
    TooFewSupports {
        /// How many.
        count: usize,
    },
    /// More than [`MAX_UNITS`].
    #[error("at most {MAX_UNITS} supports (got {count})")]
    TooManySupports {
        /// How many.
        count: usize,
    },
    /// A support's position is not finite or its stiffness not a positive number.
    #[error(
        "support {index}: its {what} is {value}; positions are finite, stiffnesses finite and > 0"
    )]
    BadSupport {
        /// Which support, from 0.
        index: usize,
        /// `x_m`, `y_m` or `stiffness_n_per_m`.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// The load is not a finite, positive (downward) force with finite moments.
    #[error(
        "the load's {what} is {value}; the vertical load must be finite and > 0, its moments finite"
    )]
    BadLoad {
        /// `force_n`, `moment_x_n_m` or `moment_y_n_m`.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// The load's centre is not inside the supports' polygon: the body tips over.
    #[error(
        "the load's centre (x = {} m, y = {} m) is {} m outside the supports' polygon (on its edge counts as outside): the body tips over",
        sdu_params::Num(*.x_m),
        sdu_params::Num(*.y_m),
        sdu_params::Num(-*.depth_m)
    )]
    CentreOutside {
        /// The centre's x \[m\].
        x_m: f64,
        /// Its y \[m\].
        y_m: f64,
        /// How far inside the polygon it is \[m\] (≤ 0; −∞ when the supports lie on one line).
        depth_m: f64,
    },
    /// No set of three or more supports off one line carries the load with every support
    /// pushing. Not met with the load's centre inside the polygon (the energy then has a
    /// minimum, whose contact set is one); kept so that a failure is an error, not a panic.
    #[error(
        "no three or more supports off one line carry the load with every one pushing: the body cannot stand on them"
    )]
    NoContactSet,
}

/// A centre of load closer than this to the support polygon's edge counts as on it \[m\]:
/// 1 nm, assumed (rounding of positions given in metres, far below any mounting tolerance).
pub const EDGE_TOLERANCE_M: f64 = 1e-9;

/// The forces below which a support counts as unloaded, relative to the total load \[-\]:
/// 1e-12, assumed (rounding of the 3×3 solve).
const FORCE_TOLERANCE: f64 = 1e-12;

/// The static loads of a rigid body on `supports` under `load`, with lift-off (module docs).
pub fn static_loads(
    supports: &[Support],
    load: &BodyLoad,
) -> Result<StaticLoads, LoadSharingError> {
    let count = supports.len();
    if count < 3 {
        return Err(LoadSharingError::TooFewSupports { count });
    }
    if count > MAX_UNITS {
        return Err(LoadSharingError::TooManySupports { count });
    }
    for (index, s) in supports.iter().enumerate() {
        for (what, value, ok) in [
            ("x_m", s.x_m, s.x_m.is_finite()),
            ("y_m", s.y_m, s.y_m.is_finite()),
            (
                "stiffness_n_per_m",
                s.stiffness_n_per_m,
                s.stiffness_n_per_m.is_finite() && s.stiffness_n_per_m > 0.0,
            ),
        ] {
            if !ok {
                return Err(LoadSharingError::BadSupport { index, what, value });
            }
        }
    }
    for (what, value, ok) in [
        (
            "force_n",
            load.force_n,
            load.force_n.is_finite() && load.force_n > 0.0,
        ),
        (
            "moment_x_n_m",
            load.moment_x_n_m,
            load.moment_x_n_m.is_finite(),
        ),
        (
            "moment_y_n_m",
            load.moment_y_n_m,
            load.moment_y_n_m.is_finite(),
        ),
    ] {
        if !ok {
            return Err(LoadSharingError::BadLoad { what, value });
        }
    }
    let mut points = [[0.0; 2]; MAX_UNITS];
    for (p, s) in points.iter_mut().zip(supports) {
        *p = [s.x_m, s.y_m];
    }
    let [x_m, y_m] = load.centre_m();
    let depth_m = plane::depth_inside_hull_m(&points[..count], [x_m, y_m]);
    if depth_m.is_nan() || depth_m <= EDGE_TOLERANCE_M {
        return Err(LoadSharingError::CentreOutside { x_m, y_m, depth_m });
    }
    let tol_n = FORCE_TOLERANCE * load.force_n;
    let mut active = [false; MAX_UNITS];
    active[..count].fill(true);
    // Each pass changes the active set by one support; a set seen twice would be a cycle, so
    // more passes than sets cannot help. The search below then decides.
    for _ in 0..(1usize << count) {
        let Some(q) = solve_active(supports, &active, load) else {
            break;
        };
        let (f, c) = forces(supports, &active, &q);
        let drop = (0..count)
            .filter(|&i| active[i] && f[i] < -tol_n)
            .min_by(|&i, &j| f[i].total_cmp(&f[j]));
        if let Some(i) = drop {
            active[i] = false;
            continue;
        }
        let take = (0..count)
            .filter(|&i| !active[i] && supports[i].stiffness_n_per_m * c[i] > tol_n)
            .max_by(|&i, &j| c[i].total_cmp(&c[j]));
        if let Some(i) = take {
            active[i] = true;
            continue;
        }
        return Ok(result(supports, &active, q, f, c));
    }
    search_active_sets(supports, load, tol_n)
}

/// Every active set, largest first, for the first that meets the conditions: the answer
/// when dropping and taking back one support at a time meets a singular set (supports in
/// contact on one line) or cycles.
fn search_active_sets(
    supports: &[Support],
    load: &BodyLoad,
    tol_n: f64,
) -> Result<StaticLoads, LoadSharingError> {
    let count = supports.len();
    for size in (3..=count).rev() {
        for mask in 0u32..(1u32 << count) {
            if mask.count_ones() as usize != size {
                continue;
            }
            let mut active = [false; MAX_UNITS];
            for (i, a) in active.iter_mut().enumerate().take(count) {
                *a = mask & (1 << i) != 0;
            }
            let Some(q) = solve_active(supports, &active, load) else {
                continue;
            };
            let (f, c) = forces(supports, &active, &q);
            let consistent = (0..count).all(|i| {
                if active[i] {
                    f[i] >= -tol_n
                } else {
                    supports[i].stiffness_n_per_m * c[i] <= tol_n
                }
            });
            if consistent {
                return Ok(result(supports, &active, q, f, c));
            }
        }
    }
    Err(LoadSharingError::NoContactSet)
}

fn result(
    supports: &[Support],
    active: &[bool; MAX_UNITS],
    q: [f64; 3],
    forces_n: [f64; MAX_UNITS],
    compressions_m: [f64; MAX_UNITS],
) -> StaticLoads {
    StaticLoads {
        forces_n,
        compressions_m,
        in_contact: *active,
        body_compression: q,
        count: supports.len(),
    }
}

/// The row `A_i = [1, y_i, −x_i]`.
fn row(s: &Support) -> [f64; 3] {
    [1.0, s.y_m, -s.x_m]
}

/// `q` of the supports in `active`: `(Σ K_i·A_iᵀ·A_i)·q = w`; `None` when they are fewer than
/// three or on one line (singular to within rounding).
///
/// Solved without forming `AᵀKA`, whose condition number is the square of the problem's:
/// the rows `√K_i·A_i` are taken about the stiffness-weighted centroid `p̄` (which decouples
/// the heave from the tilts) and factored `B = Q·R` (modified Gram–Schmidt, twice); then
/// `AᵀKA = RᵀR` and `q = R⁻¹·R⁻ᵀ·w`, with `w` moved to `p̄` and `q` moved back.
fn solve_active(
    supports: &[Support],
    active: &[bool; MAX_UNITS],
    load: &BodyLoad,
) -> Option<[f64; 3]> {
    let (mut k_sum, mut kx, mut ky) = (0.0, 0.0, 0.0);
    for (s, _) in supports.iter().zip(active).filter(|(_, a)| **a) {
        k_sum += s.stiffness_n_per_m;
        kx += s.stiffness_n_per_m * s.x_m;
        ky += s.stiffness_n_per_m * s.y_m;
    }
    if k_sum.is_nan() || k_sum <= 0.0 {
        return None;
    }
    let (xb, yb) = (kx / k_sum, ky / k_sum);
    // The columns of B (rows of inactive supports zero).
    let mut col = [[0.0; MAX_UNITS]; 3];
    for (i, (s, _)) in supports
        .iter()
        .zip(active)
        .enumerate()
        .filter(|(_, (_, a))| **a)
    {
        let r = crate::math::sqrt(s.stiffness_n_per_m);
        col[0][i] = r;
        col[1][i] = r * (s.y_m - yb);
        col[2][i] = -r * (s.x_m - xb);
    }
    let dot = |a: &[f64; MAX_UNITS], b: &[f64; MAX_UNITS]| {
        a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>()
    };
    let mut rm = [[0.0; 3]; 3];
    for j in 0..3 {
        let norm0 = crate::math::sqrt(dot(&col[j], &col[j]));
        for _ in 0..2 {
            for i in 0..j {
                let (qi, cj) = (col[i], &mut col[j]);
                let p = dot(&qi, cj);
                rm[i][j] += p;
                for (c, q) in cj.iter_mut().zip(qi) {
                    *c -= p * q;
                }
            }
        }
        let norm = crate::math::sqrt(dot(&col[j], &col[j]));
        if norm.is_nan() || norm <= 1e-12 * norm0 {
            return None;
        }
        rm[j][j] = norm;
        for c in col[j].iter_mut() {
            *c /= norm;
        }
    }
    // w about p̄: the moments of the same forces about the centroid.
    let w = [
        load.force_n,
        load.moment_x_n_m - yb * load.force_n,
        load.moment_y_n_m + xb * load.force_n,
    ];
    // Rᵀ·z = w, then R·q' = z.
    let mut z = [0.0; 3];
    for i in 0..3 {
        let mut sum = w[i];
        for k in 0..i {
            sum -= rm[k][i] * z[k];
        }
        z[i] = sum / rm[i][i];
    }
    let mut qc = [0.0; 3];
    for i in (0..3).rev() {
        let mut sum = z[i];
        for k in i + 1..3 {
            sum -= rm[i][k] * qc[k];
        }
        qc[i] = sum / rm[i][i];
    }
    // δ = c' + (y − ȳ)·r_x − (x − x̄)·r_y = (c' − ȳ·r_x + x̄·r_y) + y·r_x − x·r_y.
    Some([qc[0] - yb * qc[1] + xb * qc[2], qc[1], qc[2]])
}

/// The forces of the active supports and every support's compression under `q`.
fn forces(
    supports: &[Support],
    active: &[bool; MAX_UNITS],
    q: &[f64; 3],
) -> ([f64; MAX_UNITS], [f64; MAX_UNITS]) {
    let mut f = [0.0; MAX_UNITS];
    let mut c = [0.0; MAX_UNITS];
    for (i, s) in supports.iter().enumerate() {
        let a = row(s);
        c[i] = a[0] * q[0] + a[1] * q[1] + a[2] * q[2];
        if active[i] {
            f[i] = s.stiffness_n_per_m * c[i];
        }
    }
    (f, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn support(x_m: f64, y_m: f64, k: f64) -> Support {
        Support {
            x_m,
            y_m,
            stiffness_n_per_m: k,
        }
    }

    #[test]
    fn three_supports_carry_what_statics_alone_says_whatever_their_stiffness() {
        // A triangle is determinate: (0, 0), (1, 0), (0, 1) under a load at (0.2, 0.3)
        // carry (1 − 0.2 − 0.3, 0.2, 0.3) of it (barycentric coordinates).
        let load = BodyLoad::of_weight(100.0, 10.0, 0.2, 0.3);
        for k in [[1e5, 1e5, 1e5], [1e5, 7e5, 2e3]] {
            let s = [
                support(0.0, 0.0, k[0]),
                support(1.0, 0.0, k[1]),
                support(0.0, 1.0, k[2]),
            ];
            let got = static_loads(&s, &load).expect("stands");
            for (f, want) in got.forces_n().iter().zip([500.0, 200.0, 300.0]) {
                assert!((f - want).abs() < 1e-9, "{k:?}: {:?}", got.forces_n());
            }
        }
    }

    #[test]
    fn the_solve_refuses_supports_on_one_line() {
        let s = [
            support(1.0, 0.2, 1e5),
            support(0.0, 0.2, 3e5),
            support(-1.0, 0.2, 1e5),
        ];
        let load = BodyLoad::of_weight(100.0, 10.0, 0.0, 0.2);
        assert_eq!(solve_active(&s, &[true; MAX_UNITS], &load), None);
    }

    #[test]
    fn the_search_agrees_with_the_active_set_where_a_unit_lifts() {
        // A long body on four, the load far forward: the rear-centre unit lifts.
        let s = [
            support(1.0, 0.5, 1e5),
            support(1.0, -0.5, 1e5),
            support(-1.0, 0.0, 1e5),
            support(0.9, 0.0, 1e5),
        ];
        // (The rear unit lifts once the centre is ahead of x = 5.71/5.9 = 0.968 m.)
        let load = BodyLoad::of_weight(1000.0, 9.8, 0.99, 0.1);
        let a = static_loads(&s, &load).expect("stands");
        assert_eq!(a.in_contact(), [true, true, false, true]);
        let b = search_active_sets(&s, &load, FORCE_TOLERANCE * load.force_n).expect("stands");
        assert_eq!(a, b);
        assert!(a.compressions_m()[2] < 0.0, "a gap under the lifted unit");
    }
}
