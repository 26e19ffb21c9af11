//! Drive requirements of one unit in the four motion states (thesis §5.1, App. I,
//! Tables 5.2–5.5).
//!
//! Wheels FL, FR, RL, RR; mecanum rollers at 45° in the usual "X" layout, so in diagonal
//! (forward-left) motion FR and RL drive and FL and RR stand still.
//!
//! ## `thesis` method (App. I as published)
//! - Normal force per wheel `N = m·g/4`, rolling resistance `F_f = μ_r·N`, inertia
//!   `F_ma = m·a` with `a = v/Δt`; wheel speed `v/r` in every state (I.1).
//! - Straight (forward, reverse, lateral): `F_wheel = (4·F_f + F_ma)/4`, torque `F_wheel·r`
//!   (I.7–I.8, I.14–I.15, I.24–I.25, I.34–I.35).
//! - Diagonal: the two idle wheels are taken to resist with *static* friction `μ_s·N`
//!   (I.37): `F_wheel = (2·μ_s·N + 2·F_f + F_ma)/2` along the diagonal, projected on the
//!   wheel: `F_v = F_wheel·cos 45°`, torque `F_v·r` (I.40–I.49).
//! - Shaft loads (the App. I code, Figs. I.13–I.18, reverse-engineered from the printed
//!   tables): horizontal radial force = thrust = `(T/r)·cos 45°`, vertical = `N`, vector sum
//!   `√(horizontal² + vertical²)`. Tables 5.3 and 5.4 leave these cells blank; we fill them.
//!
//! ## `physical` method (default)
//! - A mecanum wheel transmits force (beyond rolling resistance) only along its contact
//!   roller's axis, at 45° to the wheel plane. The wheel torque gives the in-plane component
//!   `T/r`; the axial component (thrust on the shaft) is `(T/r)·tan 45° = T/r`; the contact
//!   force friction has to carry is `(T/r)/cos 45°`.
//! - Idle wheels in diagonal motion *roll* (their rollers turn freely; the vehicle moves
//!   perpendicular to their roller axes): they resist with rolling resistance `μ_r·N` only.
//! - Rolling resistance `μ_r·N` on every wheel while the vehicle moves (none at rest);
//!   driven wheels share the total resistance and the inertia force equally (identical
//!   motors, same command).
//! - Diagonal motion at speed `v` along the diagonal needs the driven wheels to turn at
//!   `(v_x + v_y)/r = √2·v/r` (mecanum inverse kinematics), not `v/r`.
//! - Load transfer from the CG height `h` during acceleration: per wheel
//!   `N = m·g/4 ∓ m·a_x·h/(2·L) ∓ m·a_y·h/(2·t)` (front/rear over the wheelbase `L`,
//!   left/right over the track `t`); the four always sum to `m·g`.
//! - Straight motion is evaluated forward and lateral; the reported direction is the one
//!   with the smaller friction margin (lateral: the track is narrower than the wheelbase).
//! - Per-wheel friction limit `μ_s·N`; a traction demand above it is flagged as wheel slip
//!   (a failed check).

use crate::report::{CapacityBasis, Check, DemandBasis, Report, SourceKind};
use crate::{DesignError, DesignInputs, Method};
use core::f64::consts::{FRAC_1_SQRT_2, PI};
use sdu_model::UnitParams;

/// Wheel names in the order FL, FR, RL, RR.
pub const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// The four motion states of Table I.1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionState {
    /// Forward/reverse/lateral at constant speed (Table 5.2).
    StraightConstant,
    /// Forward/reverse/lateral while accelerating (Table 5.3).
    StraightAccelerating,
    /// Diagonal at constant speed (Table 5.4).
    DiagonalConstant,
    /// Diagonal while accelerating (Table 5.5).
    DiagonalAccelerating,
    /// Rotation in place at the controller's yaw-rate limit (not in the thesis; physical
    /// method only).
    RotationConstant,
    /// Rotation in place, accelerating at the controller's yaw-acceleration limit.
    RotationAccelerating,
}

impl MotionState {
    /// The thesis's four, in table order.
    pub const THESIS: [MotionState; 4] = [
        MotionState::StraightConstant,
        MotionState::StraightAccelerating,
        MotionState::DiagonalConstant,
        MotionState::DiagonalAccelerating,
    ];
    /// All six (the physical method's): the thesis's four and the rotation.
    pub const ALL: [MotionState; 6] = [
        MotionState::StraightConstant,
        MotionState::StraightAccelerating,
        MotionState::DiagonalConstant,
        MotionState::DiagonalAccelerating,
        MotionState::RotationConstant,
        MotionState::RotationAccelerating,
    ];
    /// Key prefix.
    pub fn key(self) -> &'static str {
        match self {
            MotionState::StraightConstant => "straight_constant",
            MotionState::StraightAccelerating => "straight_accelerating",
            MotionState::DiagonalConstant => "diagonal_constant",
            MotionState::DiagonalAccelerating => "diagonal_accelerating",
            MotionState::RotationConstant => "rotation_constant",
            MotionState::RotationAccelerating => "rotation_accelerating",
        }
    }
    /// Human name.
    pub fn label(self) -> &'static str {
        match self {
            MotionState::StraightConstant => "straight/lateral, constant speed",
            MotionState::StraightAccelerating => "straight/lateral, accelerating",
            MotionState::DiagonalConstant => "diagonal, constant speed",
            MotionState::DiagonalAccelerating => "diagonal, accelerating",
            MotionState::RotationConstant => "rotation in place, constant yaw rate",
            MotionState::RotationAccelerating => "rotation in place, accelerating",
        }
    }
    /// The thesis table.
    pub fn table(self) -> &'static str {
        match self {
            MotionState::StraightConstant => "Table 5.2",
            MotionState::StraightAccelerating => "Table 5.3",
            MotionState::DiagonalConstant => "Table 5.4",
            MotionState::DiagonalAccelerating => "Table 5.5",
            MotionState::RotationConstant | MotionState::RotationAccelerating => {
                "SDU: rotation, not in the thesis"
            }
        }
    }
    /// Whether the vehicle accelerates in this state.
    pub fn accelerating(self) -> bool {
        matches!(
            self,
            MotionState::StraightAccelerating
                | MotionState::DiagonalAccelerating
                | MotionState::RotationAccelerating
        )
    }
    fn rotation(self) -> bool {
        matches!(
            self,
            MotionState::RotationConstant | MotionState::RotationAccelerating
        )
    }
    fn diagonal(self) -> bool {
        matches!(
            self,
            MotionState::DiagonalConstant | MotionState::DiagonalAccelerating
        )
    }
    /// What the thesis prints: torque, radial (sum, horizontal, vertical), thrust
    /// (None = blank cell).
    fn printed(self) -> [Option<f64>; 5] {
        match self {
            MotionState::StraightConstant => [
                Some(13.97),
                Some(2452.20),
                Some(103.94),
                Some(2450.00),
                Some(103.94),
            ],
            MotionState::StraightAccelerating => [Some(29.40), None, None, None, None],
            MotionState::DiagonalConstant => [Some(125.08), None, None, None, None],
            MotionState::DiagonalAccelerating => [
                Some(146.91),
                Some(2682.95),
                Some(1093.50),
                Some(2450.00),
                Some(1093.50),
            ],
            MotionState::RotationConstant | MotionState::RotationAccelerating => [None; 5],
        }
    }
}

/// Loads of one wheel in one state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelLoad {
    /// Normal force \[N\].
    pub normal_n: f64,
    /// Whether the wheel is driven in this state.
    pub driving: bool,
    /// Torque at the wheel shaft (the gearbox output) [N·m]: the contact force's, plus the
    /// wheel's own spin inertia when accelerating; for an idle wheel the torque that holds
    /// it against its rollers' rolling resistance.
    pub torque_n_m: f64,
    /// Torque at the motor shaft [N·m]: `torque/(i·η)` plus the rotor and gearbox inertia
    /// when accelerating (the thesis method: `torque/(i·η)`).
    pub motor_torque_n_m: f64,
    /// Wheel speed at the end of the state (an accelerating state: its top speed) \[rpm\].
    pub wheel_rpm: f64,
    /// Horizontal radial force on the shaft, in the wheel plane \[N\].
    pub drive_force_n: f64,
    /// Axial force on the shaft \[N\].
    pub thrust_n: f64,
    /// Contact force friction must carry \[N\].
    pub traction_n: f64,
    /// Friction limit μ_s·N \[N\].
    pub friction_limit_n: f64,
}

/// Result of one motion state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateResult {
    /// Which state.
    pub state: MotionState,
    /// `forward`, `lateral`, `diagonal` or `rotation`.
    pub direction: &'static str,
    /// Speed of the driven wheels \[rpm\].
    pub wheel_rpm: f64,
    /// Torque of a driven wheel [N·m].
    pub wheel_torque_n_m: f64,
    /// Horizontal radial shaft force of the reported wheel \[N\].
    pub radial_horizontal_n: f64,
    /// Vertical radial shaft force of the reported wheel \[N\].
    pub radial_vertical_n: f64,
    /// Vector sum \[N\].
    pub radial_n: f64,
    /// Thrust \[N\].
    pub thrust_n: f64,
    /// Duration \[s\]; `None` is continuous.
    pub duration_s: Option<f64>,
    /// Which wheel the shaft forces are reported for (the most loaded driven wheel).
    pub reported_wheel: usize,
    /// All four wheels.
    pub wheels: [WheelLoad; 4],
}

impl StateResult {
    /// Wheel power T·ω \[W\].
    pub fn power_w(&self) -> f64 {
        self.wheel_torque_n_m * self.wheel_rpm * 2.0 * PI / 60.0
    }
}

/// The motion states of a method.
#[derive(Clone, Debug, PartialEq)]
pub struct DriveResult {
    /// Method used.
    pub method: Method,
    /// In [`MotionState::ALL`] order: the thesis method's four, the physical method's six
    /// (straight: the worse of forward and lateral).
    pub states: Vec<StateResult>,
    /// Every case the governing-case searches look at: the states, and for the physical
    /// method forward and lateral each (eight cases).
    pub cases: Vec<StateResult>,
}

impl DriveResult {
    /// The result of `s` (the first state when the method has no such state).
    pub fn state(&self, s: MotionState) -> &StateResult {
        self.states
            .iter()
            .find(|x| x.state == s)
            .unwrap_or(&self.states[0])
    }
    /// The state with the largest wheel torque (the design case).
    pub fn worst(&self) -> &StateResult {
        let mut best = &self.states[0];
        for s in &self.states {
            if s.wheel_torque_n_m > best.wheel_torque_n_m {
                best = s;
            }
        }
        best
    }
    /// Highest wheel speed of any state \[rpm\].
    pub fn max_rpm(&self) -> f64 {
        self.states.iter().map(|s| s.wheel_rpm).fold(0.0, f64::max)
    }
    /// Highest wheel power of any state \[W\].
    pub fn max_power_w(&self) -> f64 {
        self.states
            .iter()
            .map(StateResult::power_w)
            .fold(0.0, f64::max)
    }
}

/// Wheel rpm for a rim speed `v` (eq. I.1).
pub fn rpm_of(v_m_s: f64, r_m: f64) -> f64 {
    v_m_s / r_m * 60.0 / (2.0 * PI)
}

/// Per-wheel normal forces with load transfer for a vehicle acceleration `(a_x, a_y)`
/// (x forward, y left), FL, FR, RL, RR. They sum to `m·g` exactly in real arithmetic.
pub fn normal_forces(u: &UnitParams, a_x: f64, a_y: f64) -> [f64; 4] {
    let base = u.vehicle.mass_kg * u.gravity_m_s2 / 4.0;
    let dx = u.vehicle.mass_kg * a_x * u.vehicle.cg_height_m / (2.0 * u.vehicle.wheelbase_m);
    let dy = u.vehicle.mass_kg * a_y * u.vehicle.cg_height_m / (2.0 * u.vehicle.track_m);
    [
        base - dx - dy, // FL: front unloads forward, left unloads leftward
        base - dx + dy, // FR
        base + dx - dy, // RL
        base + dx + dy, // RR
    ]
}

/// Compute the motion states.
pub fn drive(inp: &DesignInputs, method: Method) -> Result<DriveResult, DesignError> {
    inp.validate()?;
    Ok(match method {
        Method::Thesis => thesis(
            inp,
            inp.unit.drive.gearbox_ratio * inp.unit.drive.gearbox_efficiency,
        ),
        Method::Physical => physical(inp),
    })
}

fn duration(v: &DesignInputs, s: MotionState) -> Option<f64> {
    match s {
        MotionState::StraightConstant | MotionState::RotationConstant => None,
        MotionState::StraightAccelerating | MotionState::DiagonalAccelerating => {
            Some(v.unit.vehicle.accel_time_s)
        }
        MotionState::DiagonalConstant => Some(v.vehicle.diagonal_constant_duration_s),
        MotionState::RotationAccelerating => {
            Some(v.vehicle.yaw_rate_rad_s / v.vehicle.yaw_accel_rad_s2)
        }
    }
}

/// The drive train seen from the wheel: ratio, efficiency and the spinning inertias.
#[derive(Clone, Copy, Debug)]
struct Train {
    ratio: f64,
    efficiency: f64,
    /// Wheel (hub + rollers) spin inertia [kg·m²].
    wheel_j: f64,
    /// Rotor and gearbox inertia at the motor shaft [kg·m²].
    motor_j: f64,
}

impl Train {
    fn of(inp: &DesignInputs) -> Self {
        let d = &inp.unit.drive;
        Self {
            ratio: inp.unit.drive.gearbox_ratio,
            efficiency: inp.unit.drive.gearbox_efficiency,
            wheel_j: inp.unit.wheel.inertia_kg_m2,
            motor_j: d.motor_rotor_inertia_kg_m2 + d.gearbox_inertia_kg_m2,
        }
    }
    /// Gearbox output and motor torque [N·m] of a wheel whose contact needs `contact_n_m`
    /// while it spins up at `alpha` [rad/s²]. The rotor and gearbox spin at `i·α`; their
    /// torque is not reduced by the gearbox efficiency (it acts before the mesh).
    fn torques(&self, contact_n_m: f64, alpha: f64) -> (f64, f64) {
        let out = contact_n_m + self.wheel_j * alpha;
        let motor = out / (self.ratio * self.efficiency) + self.motor_j * self.ratio * alpha;
        (out, motor)
    }
}

fn thesis(v: &DesignInputs, i_eta: f64) -> DriveResult {
    let n = v.unit.vehicle.mass_kg * v.unit.gravity_m_s2 / 4.0;
    let ff = v.unit.wheel.rolling_friction * n;
    let fsr = v.unit.wheel.static_friction * n;
    let fma = v.unit.vehicle.mass_kg * v.unit.vehicle.max_speed_m_s / v.unit.vehicle.accel_time_s;
    let rpm = rpm_of(v.unit.vehicle.max_speed_m_s, v.unit.wheel.radius_m);
    let limit = v.unit.wheel.static_friction * n;
    let states = MotionState::THESIS.map(|s| {
        let inertia = if s.accelerating() { fma } else { 0.0 };
        // Force of one driven wheel in its driving direction and the torque.
        let (f_wheel, torque) = if s.diagonal() {
            let f_wheel = (2.0 * fsr + 2.0 * ff + inertia) / 2.0;
            (f_wheel, f_wheel * FRAC_1_SQRT_2 * v.unit.wheel.radius_m)
        } else {
            let f_wheel = (4.0 * ff + inertia) / 4.0;
            (f_wheel, f_wheel * v.unit.wheel.radius_m)
        };
        let horizontal = torque / v.unit.wheel.radius_m * FRAC_1_SQRT_2;
        let mut wheels = [WheelLoad::default(); 4];
        for (i, w) in wheels.iter_mut().enumerate() {
            let driving = !s.diagonal() || i == 1 || i == 2;
            *w = WheelLoad {
                normal_n: n,
                driving,
                torque_n_m: if driving { torque } else { 0.0 },
                motor_torque_n_m: if driving { torque / i_eta } else { 0.0 },
                wheel_rpm: if driving { rpm } else { 0.0 },
                drive_force_n: if driving { horizontal } else { 0.0 },
                thrust_n: if driving { horizontal } else { 0.0 },
                // The thesis's idle wheels hold with static friction: at the limit.
                traction_n: if driving { f_wheel } else { fsr },
                friction_limit_n: limit,
            };
        }
        StateResult {
            state: s,
            direction: if s.diagonal() { "diagonal" } else { "forward" },
            wheel_rpm: rpm,
            wheel_torque_n_m: torque,
            radial_horizontal_n: horizontal,
            radial_vertical_n: n,
            radial_n: horizontal.hypot(n),
            thrust_n: horizontal,
            duration_s: duration(v, s),
            reported_wheel: if s.diagonal() { 1 } else { 0 },
            wheels,
        }
    });
    DriveResult {
        method: Method::Thesis,
        states: states.to_vec(),
        cases: states.to_vec(),
    }
}

fn physical(inp: &DesignInputs) -> DriveResult {
    let v = inp;
    let train = Train::of(inp);
    let a = v.unit.vehicle.max_speed_m_s / v.unit.vehicle.accel_time_s;
    let moving = v.unit.vehicle.max_speed_m_s > 0.0;
    let mut states = Vec::with_capacity(6);
    let mut cases = Vec::with_capacity(8);
    for s in MotionState::ALL {
        let acc = if s.accelerating() { a } else { 0.0 };
        if s.diagonal() {
            let d = diagonal_state(v, &train, s, acc, moving);
            states.push(d);
            cases.push(d);
        } else if s.rotation() {
            let yaw_acc = if s.accelerating() {
                v.vehicle.yaw_accel_rad_s2
            } else {
                0.0
            };
            let r = rotation_state(inp, &train, s, yaw_acc);
            states.push(r);
            cases.push(r);
        } else {
            let fwd = straight_state(v, &train, s, acc, moving, false);
            let lat = straight_state(v, &train, s, acc, moving, true);
            // The direction with the smaller friction margin is the design case.
            states.push(if worst_slip_ratio(&lat) > worst_slip_ratio(&fwd) + 1e-12 {
                lat
            } else {
                fwd
            });
            cases.extend([fwd, lat]);
        }
    }
    DriveResult {
        method: Method::Physical,
        states,
        cases,
    }
}

fn worst_slip_ratio(s: &StateResult) -> f64 {
    s.wheels
        .iter()
        .filter(|w| w.driving)
        .map(|w| {
            if w.friction_limit_n > 0.0 {
                w.traction_n / w.friction_limit_n
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

fn report_wheel(wheels: &[WheelLoad; 4]) -> usize {
    let mut best = 0;
    for (i, w) in wheels.iter().enumerate() {
        if w.driving && (!wheels[best].driving || w.normal_n > wheels[best].normal_n) {
            best = i;
        }
    }
    best
}

fn finish(
    v: &DesignInputs,
    s: MotionState,
    direction: &'static str,
    rpm: f64,
    wheels: [WheelLoad; 4],
) -> StateResult {
    let k = report_wheel(&wheels);
    let w = wheels[k];
    StateResult {
        state: s,
        direction,
        wheel_rpm: rpm,
        wheel_torque_n_m: wheels.iter().map(|w| w.torque_n_m).fold(0.0, f64::max),
        radial_horizontal_n: w.drive_force_n,
        radial_vertical_n: w.normal_n,
        radial_n: w.drive_force_n.hypot(w.normal_n),
        thrust_n: w.thrust_n,
        duration_s: duration(v, s),
        reported_wheel: k,
        wheels,
    }
}

/// A driven wheel whose contact carries `in_plane` \[N\] in the wheel plane (and as much
/// along the axle: 45° rollers) while spinning up at `alpha`.
fn driven(
    v: &DesignInputs,
    train: &Train,
    n: f64,
    in_plane: f64,
    alpha: f64,
    rpm: f64,
) -> WheelLoad {
    let (torque, motor) = train.torques(in_plane * v.unit.wheel.radius_m, alpha);
    WheelLoad {
        normal_n: n,
        driving: true,
        torque_n_m: torque,
        motor_torque_n_m: motor,
        wheel_rpm: rpm,
        drive_force_n: in_plane,
        thrust_n: in_plane, // tan 45° = 1
        traction_n: in_plane / FRAC_1_SQRT_2,
        friction_limit_n: v.unit.wheel.static_friction * n,
    }
}

fn straight_state(
    v: &DesignInputs,
    train: &Train,
    s: MotionState,
    acc: f64,
    moving: bool,
    lateral: bool,
) -> StateResult {
    let (ax, ay) = if lateral { (0.0, acc) } else { (acc, 0.0) };
    let normals = normal_forces(&v.unit, ax, ay);
    let rolling: f64 = if moving {
        normals
            .iter()
            .map(|n| v.unit.wheel.rolling_friction * n)
            .sum()
    } else {
        0.0
    };
    // Each wheel's share of the force along the motion, equal for identical motors.
    // 45° rollers: in-plane component = share (forward) or share·cot 45° (lateral) — equal.
    let in_plane = (rolling + v.unit.vehicle.mass_kg * acc) / 4.0;
    // Forward and lateral alike, the wheels turn at v/r.
    let rpm = rpm_of(v.unit.vehicle.max_speed_m_s, v.unit.wheel.radius_m);
    let alpha = acc / v.unit.wheel.radius_m;
    let wheels = normals.map(|n| driven(v, train, n, in_plane, alpha, rpm));
    finish(
        v,
        s,
        if lateral { "lateral" } else { "forward" },
        rpm,
        wheels,
    )
}

/// The speed of the diagonal states: the top speed, or with
/// `design.drive.diagonal_at_wheel_speed_limit` the speed at which the driven wheels reach
/// the gearbox's rating speed, `ω_max·r/√2` with `ω_max = n_rated/i`, where lower.
pub fn diagonal_speed_m_s(v: &DesignInputs) -> f64 {
    let top = v.unit.vehicle.max_speed_m_s;
    if !v.vehicle.diagonal_at_wheel_speed_limit {
        return top;
    }
    let wheel_rad_s = v.gearbox.input_speed_rpm * 2.0 * PI / 60.0 / v.unit.drive.gearbox_ratio;
    // A part in 10¹² below, so that the round trip through the wheel rpm lands at the
    // rating speed, not a rounding error above it (a rating check compares demand ≤ rating).
    top.min(wheel_rad_s * v.unit.wheel.radius_m * FRAC_1_SQRT_2 * (1.0 - 1e-12))
}

fn diagonal_state(
    v: &DesignInputs,
    train: &Train,
    s: MotionState,
    acc: f64,
    moving: bool,
) -> StateResult {
    let ad = acc * FRAC_1_SQRT_2;
    let normals = normal_forces(&v.unit, ad, ad);
    // FR and RL drive; FL and RR stand still and their rollers carry the motion alone,
    // so they resist with the rollers' rolling coefficient.
    let driving = |i: usize| i == 1 || i == 2;
    let mu = |i: usize| {
        if !moving {
            0.0
        } else if driving(i) {
            v.unit.wheel.rolling_friction
        } else {
            v.vehicle.roller_rolling_friction
        }
    };
    let rolling: f64 = (0..4).map(|i| mu(i) * normals[i]).sum();
    // The driven wheels' roller axes lie along the motion, so each carries half of the
    // total resistance plus inertia as a roller-axis force.
    let f = (rolling + v.unit.vehicle.mass_kg * acc) / 2.0;
    // v_x = v_y = v/√2 -> driven wheels at (v_x + v_y)/r = √2·v/r.
    let rpm = rpm_of(diagonal_speed_m_s(v) * 2.0f64.sqrt(), v.unit.wheel.radius_m);
    let alpha = acc * 2.0f64.sqrt() / v.unit.wheel.radius_m;
    let wheels: [WheelLoad; 4] = core::array::from_fn(|i| {
        let n = normals[i];
        if driving(i) {
            driven(v, train, n, f * FRAC_1_SQRT_2, alpha, rpm)
        } else {
            // The rollers' rolling resistance along the motion, split into the shaft's two
            // directions; its in-plane half would turn the wheel: the motor holds it.
            let rr = mu(i) * n;
            let hold = rr * FRAC_1_SQRT_2 * v.unit.wheel.radius_m;
            WheelLoad {
                normal_n: n,
                driving: false,
                torque_n_m: hold,
                // Holding through the gearbox as if driving (conservative: a back-driven
                // worm needs less).
                motor_torque_n_m: hold / (train.ratio * train.efficiency),
                wheel_rpm: 0.0,
                drive_force_n: rr * FRAC_1_SQRT_2,
                thrust_n: rr * FRAC_1_SQRT_2,
                traction_n: rr,
                friction_limit_n: v.unit.wheel.static_friction * n,
            }
        }
    });
    finish(v, s, "diagonal", rpm, wheels)
}

/// Rotation in place about the wheel rectangle's centre at the yaw-rate limit, spinning up
/// at `yaw_acc`: every wheel turns at `(a + b)·ψ̇/r` (mecanum inverse kinematics, `a`, `b`
/// half the wheelbase and track); by virtual work each wheel's in-plane force `F` gives the
/// moment `F·(a + b)`, so `4·F·(a + b) = J_z·ψ̈ + Σ μr·N·√(a² + b²)` (rolling resistance
/// against each hub's motion, tangential at `√(a² + b²)`).
fn rotation_state(inp: &DesignInputs, train: &Train, s: MotionState, yaw_acc: f64) -> StateResult {
    let v = inp;
    let (a, b) = (
        v.unit.vehicle.wheelbase_m / 2.0,
        v.unit.vehicle.track_m / 2.0,
    );
    let normals = normal_forces(&v.unit, 0.0, 0.0);
    let moving = v.vehicle.yaw_rate_rad_s > 0.0;
    let rolling_moment: f64 = if moving {
        normals
            .iter()
            .map(|n| v.unit.wheel.rolling_friction * n)
            .sum::<f64>()
            * a.hypot(b)
    } else {
        0.0
    };
    let moment = inp.unit.vehicle.yaw_inertia_kg_m2() * yaw_acc + rolling_moment;
    let in_plane = moment / (4.0 * (a + b));
    let omega = (a + b) * v.vehicle.yaw_rate_rad_s / v.unit.wheel.radius_m;
    let rpm = omega * 60.0 / (2.0 * PI);
    let alpha = (a + b) * yaw_acc / v.unit.wheel.radius_m;
    let wheels = normals.map(|n| driven(v, train, n, in_plane, alpha, rpm));
    finish(v, s, "rotation", rpm, wheels)
}

/// The `drive` report.
pub fn report(inp: &DesignInputs, method: Method) -> Result<Report, DesignError> {
    let d = drive(inp, method)?;
    let mut r = Report::new(
        "drive",
        method,
        "Drive requirements of one unit, four motion states (thesis §5.1, App. I)",
    );
    for st in &d.states {
        let s = st.state;
        let k = s.key();
        let t = s.table();
        let p = s.printed();
        match st.duration_s {
            Some(secs) => {
                let row = r.push(
                    format!("{k}.duration"),
                    format!("{}: duration", s.label()),
                    secs,
                    "s",
                    2,
                    t,
                );
                row.thesis(if s == MotionState::DiagonalConstant {
                    30.0
                } else {
                    2.0
                });
            }
            None => {
                r.push(
                    format!("{k}.duration"),
                    format!("{}: duration", s.label()),
                    "continuous",
                    "",
                    0,
                    t,
                )
                .thesis("continuous");
            }
        }
        if method == Method::Physical {
            let row = r.push(
                format!("{k}.direction"),
                format!("{}: design direction", s.label()),
                st.direction,
                "",
                0,
                t,
            );
            if !s.diagonal() {
                row.note("the worse of forward and lateral (friction margin)");
            }
        }
        let row = r.push(
            format!("{k}.wheel_rpm"),
            format!("{}: wheel speed", s.label()),
            st.wheel_rpm,
            "rpm",
            2,
            t,
        );
        if !s.rotation() {
            row.thesis(130.67);
        }
        let row = r.push(
            format!("{k}.wheel_torque"),
            format!(
                "{}: required wheel torque (thesis: 'motor torque')",
                s.label()
            ),
            st.wheel_torque_n_m,
            "N·m",
            2,
            t,
        );
        if let Some(x) = p[0] {
            row.thesis(x);
        }
        let names = [
            ("radial_force", "radial force on shaft, vector sum"),
            ("radial_force_horizontal", "horizontal radial force"),
            ("radial_force_vertical", "vertical radial force"),
            ("thrust", "thrust on shaft"),
        ];
        let vals = [
            st.radial_n,
            st.radial_horizontal_n,
            st.radial_vertical_n,
            st.thrust_n,
        ];
        for (j, ((key, label), val)) in names.iter().zip(vals).enumerate() {
            let row = r.push(
                format!("{k}.{key}"),
                format!("{}: {label}", s.label()),
                val,
                "N",
                2,
                t,
            );
            match p[j + 1] {
                Some(x) => {
                    row.thesis(x);
                }
                None => {
                    row.note("blank in the thesis table");
                }
            }
        }
        r.push(
            format!("{k}.wheel_power"),
            format!("{}: wheel power T·ω", s.label()),
            st.power_w(),
            "W",
            2,
            "eq. 5.1",
        );
        if method == Method::Physical {
            for (i, w) in st.wheels.iter().enumerate() {
                let wn = WHEELS[i];
                r.push(
                    format!("{k}.wheel.{wn}.normal_force"),
                    format!("{}: {} normal force", s.label(), wn.to_uppercase()),
                    w.normal_n,
                    "N",
                    2,
                    t,
                );
                r.push(
                    format!("{k}.wheel.{wn}.traction"),
                    format!(
                        "{}: {} contact force ({})",
                        s.label(),
                        wn.to_uppercase(),
                        if w.driving {
                            "driven, roller axis"
                        } else {
                            "idle, rolling resistance"
                        }
                    ),
                    w.traction_n,
                    "N",
                    2,
                    t,
                );
                r.push(
                    format!("{k}.wheel.{wn}.friction_limit"),
                    format!("{}: {} friction limit μs·N", s.label(), wn.to_uppercase()),
                    w.friction_limit_n,
                    "N",
                    2,
                    t,
                );
            }
        }
        for (i, w) in st.wheels.iter().enumerate() {
            if !w.driving {
                continue;
            }
            let wn = WHEELS[i];
            // Identical wheels in the thesis method: one check per state is enough.
            if method == Method::Thesis && i != st.reported_wheel {
                continue;
            }
            let mut c = Check::new(
                format!("{k}.slip.{wn}"),
                format!(
                    "{}: {} traction within friction μs·N (no wheel slip)",
                    s.label(),
                    wn.to_uppercase()
                ),
                w.traction_n,
                w.friction_limit_n,
                "N",
                1,
                t,
            )
            .set_by(SourceKind::Thesis)
            .on(
                format!("{k} ({})", wn.to_uppercase()),
                st.duration_s
                    .map_or(DemandBasis::Continuous, DemandBasis::ShortTime),
                CapacityBasis::Limit,
            );
            if method == Method::Thesis && s.diagonal() {
                c = c.with_note(
                    "thesis model: each driven wheel must push the two idle wheels' static friction",
                );
            }
            r.checks.push(c);
        }
    }
    match method {
        Method::Thesis => {
            r.note("App. I as published: N = m·g/4 per wheel, wheel speed v/r in every state, idle wheels in diagonal motion resist with static friction μs·N (I.37).");
            r.note("Shaft loads as the thesis's code: horizontal radial force = thrust = (T/r)·cos 45°. Tables 5.3 and 5.4 print no shaft loads; ours fill the blanks.");
            r.note("The thesis's own diagonal demand exceeds the friction limit μs·N of the driven wheel: the wheel would slip before it delivered 146.91 N·m.");
        }
        Method::Physical => {
            r.note("Idle mecanum wheels in diagonal motion roll (rollers turn freely): rolling resistance μr·N only, not static friction.");
            r.note("Diagonal motion at the full speed v needs the driven wheels at √2·v/r; the thesis's 130.67 rpm corresponds to 0.92 m/s along the diagonal.");
            r.note("Load transfer from the CG height during acceleration (wheelbase, track); the normal forces sum to m·g. Driven wheels share the resistance and inertia equally.");
            r.note("45° rollers: contact force along the roller axis; in-plane component T/r (horizontal radial), axial component T/r (thrust), magnitude √2·T/r against μs·N.");
        }
    }
    Ok(r)
}
