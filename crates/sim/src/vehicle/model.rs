//! The full-vehicle equations (SPEC §2.6, §2.7). Derivation in `docs/vehicle.md`,
//! assumptions in `crates/sim/ASSUMPTIONS.md`; summary:
//!
//! ## Bodies and coordinates
//! - **Body** (sprung mass `m_b = m − 4·m_u`): world position of its CG `(X, Y, Z)`, roll φ,
//!   pitch θ (small angles: `sin ≈ angle`, no products of roll/pitch rates), yaw ψ (any
//!   angle). The body CG sits `M/m_b` times the vehicle-CG offset from the wheel rectangle's
//!   centre, at the nominal height `h_b = (M·h − 4·m_u·r)/m_b`, so that body and wheels
//!   together have their CG at the configured height `h` and offset.
//! - **Corners** `i` at `(a_i, b_i)` from the body CG (body frame): the body point above the
//!   wheel is at height `z_c = Z + b_i·φ − a_i·θ`. Each **wheel** (unsprung mass `m_u`) moves
//!   vertically (`z_w`, suspended variant) and spins (`ω`, + rolls forward); horizontally it
//!   moves with the body. The trailing arm is represented by the motion ratio
//!   (`unit.motion_ratio`): strut stroke `s = MR·((z_w − r) − (z_c − h_b))` (+ compression,
//!   deviation from static).
//! - **Rigid** variant: no strut, `z_w = z_c − (h_b − r)`; the wheels join the body's
//!   vertical motion. The roller contact stays unilateral and compliant.
//!
//! ## Kinetic energy (Lagrange, constant mass matrix)
//! `T = ½·M·(Ẋ² + Ẏ²) + ½·I_zz·ψ̇² + ½·m_b·Ż² + ½·I_xx·φ̇² + ½·I_yy·θ̇² + Σ ½·m_u·ż_w²
//!  + Σ ½·m_I·ṡ² + Σ ½·J·ω²` — the planar motion carries the whole mass `M` (wheels move
//! with the body), `m_I` is a strut's inertance (oil in the orifice), `J` the wheel's spin
//! inertia with the motor and gearbox reflected. Inertia: the 1.6 × 1.0 × 0.6 m box of mass
//! `M` (SPEC §1); roll and pitch of the body scaled by `m_b/M`, yaw of the whole vehicle.
//!
//! ## Floor forces at the contact point
//! The contact point of corner `i` is `p_i = (X, Y) + R(ψ)·(a_i − h·θ, b_i + h·φ)`: under the
//! corner, `h` (the vehicle CG height) below the roll and pitch axes. Its velocity `v_i` is
//! the exact derivative; every floor force `F` there enters through the same Jacobian
//! (`Q_X = F_x`, `Q_Y = F_y`, `Q_ψ = (R·o)×F`, `Q_θ = −h·F_fwd`, `Q_φ = h·F_left`), so the power
//! of the floor forces is exactly `F·v_i` (the energy test relies on this). With the planar
//! motion lumped, the arm `h` gives the exact quasi-static load transfer `M·a·h/L`.
//! - **Normal force** (2-DOF contact of the quarter car): penetration
//!   `δ = z_floor(p_i, t) + r − z_w`, `N = max(0, k·δ + c·δ̇)` while `δ > 0`, else 0. It acts
//!   along `(−∂z/∂x, −∂z/∂y, 1)` (from the penetration potential: on a slope it has a downhill
//!   horizontal part `−N·∇z`).
//! - **Mecanum traction**: the contact roller turns freely about its axis `e_i`
//!   ([`crate::vehicle::Corner::roller_axis`]), absorbing any slip perpendicular to it; the
//!   slip along it, `v_s = (v_i,h − r·ω·x̂)·e_i` (heading frame), is resisted by
//!   `F = −μ·N·tanh(v_s/v_ref)` along `e_i`, saturating at the friction limit μ·N (beyond it
//!   the wheel slips; [`CornerSignals::slipping`]). The wheel feels `−r·F·e_x` about its axle.
//! - **Rolling resistance** `−Crr·N·v/√(|v|² + v₀²)` against the contact point's horizontal
//!   velocity `v` (hub or roller rolling alike), on the vehicle.
//!
//! ## Drive
//! Motor torque = command clamped to the HPM3000B full-throttle torque at the motor speed
//! `|ω|·i` ([`sdu_model::motor::MotorCurve`]); wheel torque through the gearbox
//! ([`sdu_model::motor::Gearbox`]); `J·ω̇ = T_wheel − r·F·e_x`. Bus current from the table
//! (linear in torque at the speed; 0 while back-driven).
//!
//! ## Vertical solve
//! The vertical coordinates `(Z, φ, θ, z_w1..4)` have the mass matrix
//! `diag(m_b, I_xx, I_yy, m_u…) + Σ m_I·G_i·G_iᵀ` (`G_i = ∂s_i/∂q`): solved by Cholesky each
//! evaluation; a strut whose total dynamic force would fall below its minimum (cavitation)
//! is clamped to it and its inertance dropped (active set, as the quarter car does).

use super::floor::{Floor, FloorSample};
use super::linalg::{cholesky, solve_factored, solve_spd};
use super::params::{DriveParams, MecanumParams, VehicleTwinParams};
use super::{Corner, STATE_LEN, VehicleError, VehicleState, idx};
use crate::concept::{Concept, Form, StrutModel};
use sdu_model::strut::actuated::GAS_PRESSURE;
use sdu_model::strut::{MAX_INTERNAL, Strut, StrutForce, StrutMotion};
use sdu_ode::OdeSystem;

/// Suspension of the four corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Suspension {
    /// A strut at each corner, each built for its static corner load.
    Struts {
        /// Spring-damper concept.
        concept: Concept,
        /// Model form.
        form: Form,
    },
    /// No suspension: wheels rigidly on the body (the original VWSA AGV).
    Rigid,
}

impl Default for Suspension {
    /// The physical oleo strut (the actuated plant).
    fn default() -> Self {
        Suspension::Struts {
            concept: Concept::Oleo,
            form: Form::Physical,
        }
    }
}

/// Valve and plunger state of one actuated oleo strut (ignored by other struts).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrutActuation {
    /// Fill valve open.
    pub fill_open: bool,
    /// Vent valve open.
    pub vent_open: bool,
    /// Orifice area as a fraction of the full area (plunger), in (0, 1].
    pub orifice_area_fraction: f64,
}

/// Inputs held constant over an integration segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleInputs {
    /// Motor shaft torque command per corner [N·m] (+ turns the wheel forward); clamped to
    /// the motor's available torque at its speed.
    pub motor_torque_cmd_n_m: [f64; 4],
    /// Strut actuators per corner.
    pub struts: [StrutActuation; 4],
    /// Mass added to the body at its CG since the start \[kg\] (load change; its weight acts,
    /// the struts' static preloads stay; inertia unchanged).
    pub payload_change_kg: f64,
}

/// Start pose and velocity (heading-frame twist); the wheels spin without slip.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InitialConditions {
    /// World x of the body CG \[m\].
    pub x_m: f64,
    /// World y of the body CG \[m\].
    pub y_m: f64,
    /// Yaw \[rad\].
    pub yaw_rad: f64,
    /// Forward velocity [m/s].
    pub forward_velocity_m_s: f64,
    /// Leftward velocity [m/s].
    pub lateral_velocity_m_s: f64,
    /// Yaw rate [rad/s].
    pub yaw_rate_rad_s: f64,
}

/// Everything observable at one corner.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CornerSignals {
    /// World position of the contact point \[m\].
    pub contact_position_m: [f64; 2],
    /// Floor height under the wheel \[m\].
    pub floor_z_m: f64,
    /// Height of the body point above the wheel (`Z + b·φ − a·θ`) \[m\].
    pub body_corner_z_m: f64,
    /// Vertical acceleration of that body point [m/s²] (a corner accelerometer).
    pub body_corner_az_m_s2: f64,
    /// Wheel-centre height \[m\].
    pub wheel_z_m: f64,
    /// Wheel-centre vertical velocity [m/s].
    pub wheel_vz_m_s: f64,
    /// Wheel-centre vertical acceleration [m/s²].
    pub wheel_az_m_s2: f64,
    /// Strut stroke deviation from static (+ compression) \[m\] (0 when rigid).
    pub stroke_m: f64,
    /// Stroke rate [m/s].
    pub stroke_rate_m_s: f64,
    /// Total strut force incl. the static preload (+ pushing apart) \[N\] (NaN when rigid).
    pub strut_force_n: f64,
    /// Load-chamber gauge pressure \[Pa\] (NaN when none).
    pub pressure_gauge_pa: f64,
    /// Gas gauge pressure \[Pa\] (NaN when none).
    pub gas_pressure_gauge_pa: f64,
    /// The strut force is at its lower limit (cavitation).
    pub cavitating: bool,
    /// A strut end stop is in contact.
    pub end_stop: bool,
    /// Concept-specific strut signals (the strut's `aux_names`).
    pub strut_aux: [f64; 3],
    /// Roller penetration \[m\] (negative: off the floor).
    pub penetration_m: f64,
    /// Normal contact force \[N\].
    pub contact_force_n: f64,
    /// The wheel touches the floor with a positive force.
    pub in_contact: bool,
    /// Traction along the roller axis, on the vehicle \[N\].
    pub traction_n: f64,
    /// |traction| / (μ·N) [-] (0 off the floor).
    pub traction_utilisation: f64,
    /// Slip velocity along the roller axis [m/s].
    pub slip_velocity_m_s: f64,
    /// Traction saturated (utilisation ≥ `mecanum.slip_utilisation`): the wheel slips.
    pub slipping: bool,
    /// Rolling-resistance force magnitude \[N\].
    pub rolling_resistance_n: f64,
    /// Horizontal floor force on the vehicle in the heading frame (traction, rolling
    /// resistance, slope part of the normal force) \[N\]: forward, left.
    pub floor_force_n: [f64; 2],
    /// Wheel spin [rad/s] (+ forward).
    pub wheel_speed_rad_s: f64,
    /// Wheel angle \[rad\].
    pub wheel_angle_rad: f64,
    /// Motor speed \[rpm\] (signed).
    pub motor_speed_rpm: f64,
    /// Motor torque command [N·m].
    pub motor_torque_cmd_n_m: f64,
    /// Motor torque after the available-torque limit [N·m].
    pub motor_torque_n_m: f64,
    /// Available motor torque at this speed [N·m].
    pub motor_torque_limit_n_m: f64,
    /// The command exceeded the available torque.
    pub torque_limited: bool,
    /// Torque at the wheel [N·m].
    pub wheel_torque_n_m: f64,
    /// Battery current of this motor \[A\].
    pub bus_current_a: f64,
}

/// Everything observable at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VehicleSignals {
    /// Time \[s\].
    pub t_s: f64,
    /// Body CG: world x, y and height z \[m\].
    pub position_m: [f64; 3],
    /// Roll, pitch, yaw \[rad\].
    pub attitude_rad: [f64; 3],
    /// Body CG velocity, world frame [m/s].
    pub velocity_m_s: [f64; 3],
    /// Planar velocity in the heading frame: forward, left [m/s].
    pub body_velocity_m_s: [f64; 2],
    /// Roll, pitch, yaw rates [rad/s].
    pub angular_velocity_rad_s: [f64; 3],
    /// Body CG acceleration: forward, left (heading frame), vertical [m/s²].
    pub acceleration_m_s2: [f64; 3],
    /// Roll, pitch, yaw accelerations [rad/s²].
    pub angular_acceleration_rad_s2: [f64; 3],
    /// The four corners, FL, FR, RL, RR.
    pub corners: [CornerSignals; 4],
    /// Battery current of the four motors \[A\].
    pub bus_current_a: f64,
}

/// Mechanical energy. Only its changes matter: dissipation makes the total fall, the motors
/// and a moving floor feed it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VehicleEnergy {
    /// Kinetic: planar, vertical, strut inertance, wheel spin \[J\].
    pub kinetic_j: f64,
    /// Gravitational potential of body and wheels above the floor datum z = 0 \[J\].
    pub gravity_j: f64,
    /// Elastic energy in the roller contacts, `½·k·δ²` \[J\].
    pub contact_j: f64,
    /// Stored strut energy relative to the static stroke (preload work, spring, gas, end
    /// stops) \[J\]: 0 when rigid; `None` for strut models without a stored-energy expression
    /// (only the linear and the physical oleo struts have one).
    pub strut_j: Option<f64>,
}

impl VehicleEnergy {
    /// The sum, when every part is known \[J\].
    pub fn total_j(&self) -> Option<f64> {
        self.strut_j
            .map(|s| self.kinetic_j + self.gravity_j + self.contact_j + s)
    }
}

/// Kinematics of one contact.
#[derive(Clone, Copy, Debug, Default)]
struct Contact {
    /// World offset of the contact point from the body CG (R·o) \[m\].
    ro: [f64; 2],
    /// World contact position \[m\].
    p: [f64; 2],
    /// Heading-frame contact velocity [m/s].
    vh: [f64; 2],
    floor: FloorSample,
    /// Body corner height and rate.
    zc: f64,
    vzc: f64,
    /// Wheel centre height and rate.
    zw: f64,
    vzw: f64,
    delta: f64,
    ddelta: f64,
}

/// The Cholesky factor of the vertical mass matrix (body heave, roll, pitch and the four
/// wheels, coupled by the struts' inertances), with what it was built from: the body mass and
/// each strut's effective inertance (0 where none or clamped). Those change only when the
/// payload or a plunger moves or a strut clamps, so most evaluations reuse the factor.
#[derive(Clone, Copy, Debug)]
struct MassFactor {
    m_body_kg: f64,
    inertance_kg: [f64; 4],
    l: [[f64; 7]; 7],
    positive_definite: bool,
}

/// One corner's loads at `(t, y)`, the parts of [`VehicleModel::evaluate`] the generalised
/// forces, the derivatives and the signals are made of.
#[derive(Clone, Copy, Debug)]
struct CornerLoads {
    k: Contact,
    /// Floor contact force (normal) \[N\].
    n: f64,
    /// Wheel spin \[rad/s\].
    omega: f64,
    /// Slip velocity along the roller axis \[m/s\].
    v_s: f64,
    /// Friction limit `μ·N` \[N\].
    mu_n: f64,
    /// Traction along the roller axis \[N\].
    f_e: f64,
    /// Rolling-resistance coefficient over the smoothed speed \[N·s/m\].
    rr: f64,
    /// Contact speed squared \[m²/s²\].
    speed2: f64,
    /// Horizontal floor force, world frame \[N\].
    fw: [f64; 2],
    /// Horizontal floor force, heading frame \[N\].
    fh_tot: [f64; 2],
    /// Motor speed \[rpm\].
    motor_rpm: f64,
    /// Motor torque limit at that speed \[N·m\].
    t_lim: f64,
    /// Commanded motor torque \[N·m\].
    t_cmd: f64,
    /// Motor torque after the limit \[N·m\].
    t_m: f64,
    /// Wheel torque through the gearbox \[N·m\].
    t_w: f64,
    /// The strut's force and its gradient in the vertical coordinates (None: rigid).
    strut: Option<(StrutForce, [f64; 7])>,
}

/// The full vehicle as an ODE system over [`VehicleState`].
#[derive(Clone, Debug)]
pub struct VehicleModel<'a> {
    p: VehicleTwinParams,
    /// The wheel–floor contact ([`VehicleTwinParams::mecanum`]), built once.
    mecanum: MecanumParams,
    /// The drive train ([`VehicleTwinParams::drive`]), built once.
    drive: DriveParams,
    suspension: Suspension,
    struts: Option<[StrutModel; 4]>,
    floor: &'a Floor,
    inputs: VehicleInputs,
    g: f64,
    m_total: f64,
    m_u: f64,
    m_b: f64,
    ixx: f64,
    iyy: f64,
    izz: f64,
    h: f64,
    h_b: f64,
    r_w: f64,
    mr: f64,
    k_t: f64,
    c_t: f64,
    spin_j: f64,
    xy: [[f64; 2]; 4],
    axes: [[f64; 2]; 4],
    static_contact_n: [f64; 4],
    static_wheel_load_n: [f64; 4],
    n_int: usize,
    strut_events: bool,
    /// Added to the floor's height and its rate of change under each corner: the floor input
    /// of the linearisation ([`super::linear`]); zero otherwise.
    floor_offset: [[f64; 2]; 4],
    /// The last mass-matrix factor (a cache: the right-hand side takes `&self`).
    mass_factor: core::cell::Cell<Option<MassFactor>>,
}

const TWO_PI: f64 = 2.0 * core::f64::consts::PI;

impl<'a> VehicleModel<'a> {
    /// Build the vehicle on `floor`.
    ///
    /// Static loads: with the CG `(x_c, y_c)` off the centre of the wheel rectangle
    /// (half-sizes `A = L/2`, `B = T/2`), corner `i` at `(±A, ±B)` carries
    /// `N_i = M·g/4·(1 + x_c·(±A)/A² + y_c·(±B)/B²)` — the lever rule, the unique static
    /// solution of a rigid body on four equal contact springs. Each strut is built for (its
    /// oleo gas charge levelled to) its corner's sprung load `N_i − m_u·g`, so all struts sit
    /// at their static stroke at rest.
    pub fn new(
        params: &VehicleTwinParams,
        suspension: Suspension,
        floor: &'a Floor,
    ) -> Result<Self, VehicleError> {
        params.validate()?;
        let u = &params.unit;
        let g = u.gravity_m_s2;
        let v = &u.vehicle;
        let m_total = v.mass_kg;
        let m_u = u.unsprung_mass_kg;
        let m_b = params.body_mass_kg();
        let (ax, by) = (0.5 * v.wheelbase_m, 0.5 * v.track_m);
        let (xc, yc) = (v.cg_offset_x_m, v.cg_offset_y_m);
        let (xb, yb) = (xc * m_total / m_b, yc * m_total / m_b);
        let r_w = u.wheel.radius_m;
        let h = v.cg_height_m;
        let h_b = (m_total * h - 4.0 * m_u * r_w) / m_b;
        let (bl, bw, bh) = (v.body_length_m, v.body_width_m, v.body_height_m);
        let scale = m_b / m_total;
        let mut xy = [[0.0; 2]; 4];
        let mut axes = [[0.0; 2]; 4];
        let mut static_contact_n = [0.0; 4];
        let mut static_wheel_load_n = [0.0; 4];
        for c in Corner::ALL {
            let i = c.index();
            let (a0, b0) = (c.sign_x() * ax, c.sign_y() * by);
            xy[i] = [a0 - xb, b0 - yb];
            axes[i] = c.roller_axis();
            static_contact_n[i] =
                0.25 * m_total * g * (1.0 + xc * a0 / (ax * ax) + yc * b0 / (by * by));
            static_wheel_load_n[i] = static_contact_n[i] - m_u * g;
        }
        let struts = match suspension {
            Suspension::Rigid => None,
            Suspension::Struts { concept, form } => {
                let mut out = [StrutModel::Linear(sdu_model::strut::LinearStrut {
                    stiffness_n_per_m: 0.0,
                    damping_n_s_per_m: 0.0,
                }); 4];
                for c in Corner::ALL {
                    let mut ui = *u;
                    ui.sprung_mass_kg = static_wheel_load_n[c.index()] / g;
                    out[c.index()] = StrutModel::build(concept, form, &ui).map_err(|source| {
                        VehicleError::Strut {
                            concept: concept.name(),
                            corner: c.name(),
                            source,
                        }
                    })?;
                }
                Some(out)
            }
        };
        let (n_int, strut_events) = match &struts {
            Some(s) => {
                let mut buf = [0.0; 4];
                (
                    s[0].internal_len().min(MAX_INTERNAL),
                    s[0].events(StrutMotion::default(), &mut buf) >= 2,
                )
            }
            None => (0, false),
        };
        let mut model = Self {
            mass_factor: core::cell::Cell::new(None),
            p: *params,
            mecanum: params.mecanum(),
            drive: params.drive(),
            suspension,
            struts,
            floor,
            inputs: VehicleInputs {
                motor_torque_cmd_n_m: [0.0; 4],
                struts: [StrutActuation {
                    fill_open: false,
                    vent_open: false,
                    orifice_area_fraction: 1.0,
                }; 4],
                payload_change_kg: 0.0,
            },
            g,
            m_total,
            m_u,
            m_b,
            ixx: scale * m_total * (bw * bw + bh * bh) / 12.0,
            iyy: scale * m_total * (bl * bl + bh * bh) / 12.0,
            izz: sdu_model::params::box_yaw_inertia_kg_m2(m_total, bl, bw),
            h,
            h_b,
            r_w,
            mr: u.motion_ratio,
            k_t: u.roller.contact_stiffness_n_per_m,
            c_t: u.roller.contact_damping_n_s_per_m,
            spin_j: params.drive().wheel_spin_inertia_kg_m2(),
            xy,
            axes,
            static_contact_n,
            static_wheel_load_n,
            n_int,
            strut_events,
            floor_offset: [[0.0; 2]; 4],
        };
        // The inputs start as the struts are built (valves closed, configured opening).
        if let Some(s) = &model.struts {
            for (i, st) in s.iter().enumerate() {
                if let Some(a) = st.actuated() {
                    model.inputs.struts[i] = StrutActuation {
                        fill_open: a.fill_open,
                        vent_open: a.vent_open,
                        orifice_area_fraction: a.area_fraction,
                    };
                }
            }
        }
        Ok(model)
    }

    /// Add `[height m, rate m/s]` to the floor under each corner (the linearisation's input).
    pub(crate) fn set_floor_offset(&mut self, offset: [[f64; 2]; 4]) {
        self.floor_offset = offset;
    }

    /// Number of internal states of each strut (0 when rigid).
    pub fn strut_internal_len(&self) -> usize {
        self.n_int
    }

    /// Parameters.
    pub fn params(&self) -> &VehicleTwinParams {
        &self.p
    }
    /// Suspension variant.
    pub fn suspension(&self) -> Suspension {
        self.suspension
    }
    /// The floor.
    pub fn floor(&self) -> &'a Floor {
        self.floor
    }
    /// The strut of a corner (`None` when rigid).
    pub fn strut(&self, c: Corner) -> Option<&StrutModel> {
        self.struts.as_ref().map(|s| &s[c.index()])
    }
    /// The strut of a corner, mutable (e.g. to drive an actuated oleo directly).
    pub fn strut_mut(&mut self, c: Corner) -> Option<&mut StrutModel> {
        self.struts.as_mut().map(|s| &mut s[c.index()])
    }
    /// Whether the struts are the actuated oleo plant (valves and plunger act).
    pub fn is_actuated(&self) -> bool {
        self.struts
            .as_ref()
            .is_some_and(|s| s[0].actuated().is_some())
    }
    /// Vehicle mass incl. the payload change \[kg\].
    pub fn mass_kg(&self) -> f64 {
        self.m_total + self.inputs.payload_change_kg
    }
    /// Body (sprung) mass at the start: vehicle mass − 4 × unsprung mass \[kg\].
    pub fn body_mass_kg(&self) -> f64 {
        self.m_b
    }
    /// Nominal height of the body CG (struts at static stroke, rollers undeformed) \[m\].
    pub fn body_cg_height_m(&self) -> f64 {
        self.h_b
    }
    /// Roll, pitch, yaw inertia used [kg·m²] (roll/pitch of the body, yaw of the vehicle).
    pub fn inertia_kg_m2(&self) -> [f64; 3] {
        [self.ixx, self.iyy, self.izz]
    }
    /// Spin inertia of one wheel with the reflected motor and gearbox [kg·m²].
    pub fn wheel_spin_inertia_kg_m2(&self) -> f64 {
        self.spin_j
    }
    /// Corner position relative to the body CG in the body frame \[m\].
    pub fn corner_offset_m(&self, c: Corner) -> [f64; 2] {
        self.xy[c.index()]
    }
    /// Static contact forces (lever rule) \[N\].
    pub fn static_contact_forces_n(&self) -> [f64; 4] {
        self.static_contact_n
    }
    /// Static load each strut carries at wheel level, `N_i − m_u·g` \[N\].
    pub fn static_strut_loads_n(&self) -> [f64; 4] {
        self.static_wheel_load_n
    }
    /// The current inputs.
    pub fn inputs(&self) -> VehicleInputs {
        self.inputs
    }

    /// Set the inputs (between integration segments). Actuations reach only actuated struts.
    pub fn set_inputs(&mut self, inputs: &VehicleInputs) -> Result<(), VehicleError> {
        for c in Corner::ALL {
            let i = c.index();
            let t = inputs.motor_torque_cmd_n_m[i];
            if !t.is_finite() {
                return Err(VehicleError::InvalidInput {
                    name: "motor_torque_cmd_n_m",
                    corner: c.name(),
                    value: t,
                    reason: "must be finite",
                });
            }
            let a = inputs.struts[i].orifice_area_fraction;
            if !(a > 0.0 && a <= 1.0) {
                return Err(VehicleError::InvalidInput {
                    name: "orifice_area_fraction",
                    corner: c.name(),
                    value: a,
                    reason: "must be in (0, 1]",
                });
            }
        }
        let dm = inputs.payload_change_kg;
        if !(dm.is_finite() && self.m_b + dm > 0.0) {
            return Err(VehicleError::InvalidInput {
                name: "payload_change_kg",
                corner: "-",
                value: dm,
                reason: "must be finite and leave a positive body mass",
            });
        }
        self.inputs = *inputs;
        if let Some(s) = self.struts.as_mut() {
            for (st, act) in s.iter_mut().zip(inputs.struts.iter()) {
                if let Some(a) = st.actuated_mut() {
                    a.fill_open = act.fill_open;
                    a.vent_open = act.vent_open;
                    a.area_fraction = act.orifice_area_fraction;
                }
            }
        }
        Ok(())
    }

    /// Wheel speeds [rad/s] that roll without slip at the heading-frame twist
    /// `(forward, left, yaw rate)`: `ω_i = (v_i·e_i)/(r·e_i,x)` with `v_i` the contact
    /// velocity. With the CG at the centre this is the ros2 `mecanum_drive_controller`
    /// inverse kinematics `ω_FL = (vx − vy − (lx + ly)·ωz)/r`, … .
    pub fn wheel_speeds_for_twist(
        &self,
        forward_m_s: f64,
        left_m_s: f64,
        yaw_rate: f64,
    ) -> [f64; 4] {
        let mut w = [0.0; 4];
        for (i, wi) in w.iter_mut().enumerate() {
            let [a, b] = self.xy[i];
            let e = self.axes[i];
            let (vx, vy) = (forward_m_s - yaw_rate * b, left_m_s + yaw_rate * a);
            *wi = (vx * e[0] + vy * e[1]) / (self.r_w * e[0]);
        }
        w
    }

    /// Static equilibrium at rest at the origin (see [`Self::initial_state_with`]).
    pub fn initial_state(&self) -> VehicleState {
        self.initial_state_with(&InitialConditions::default())
    }

    /// The start state: each wheel on the floor (at t = 0) with its static penetration
    /// `N_i/k`, each strut at its static stroke, the body on the plane through the four
    /// corners (least squares), the wheels spinning without slip at the given twist, the
    /// strut internals at their static values. On a flat floor (or any floor planar under the
    /// four wheels) at rest this is the exact static equilibrium; elsewhere a short settling
    /// transient follows.
    pub fn initial_state_with(&self, ic: &InitialConditions) -> VehicleState {
        let mut y = [0.0; STATE_LEN];
        y[idx::X] = ic.x_m;
        y[idx::Y] = ic.y_m;
        y[idx::YAW] = ic.yaw_rad;
        let (s, c) = ic.yaw_rad.sin_cos();
        y[idx::VX] = c * ic.forward_velocity_m_s - s * ic.lateral_velocity_m_s;
        y[idx::VY] = s * ic.forward_velocity_m_s + c * ic.lateral_velocity_m_s;
        y[idx::YAW_RATE] = ic.yaw_rate_rad_s;
        let mut zw = [0.0; 4];
        // Two passes: the contact points move a little with the fitted roll and pitch.
        for _ in 0..2 {
            let mut zc = [0.0; 4];
            for i in 0..4 {
                let [a, b] = self.xy[i];
                let (ox, oy) = (a - self.h * y[idx::PITCH], b + self.h * y[idx::ROLL]);
                let px = ic.x_m + c * ox - s * oy;
                let py = ic.y_m + s * ox + c * oy;
                let zf = self.floor.sample(px, py, 0.0).z_m;
                zw[i] = zf + self.r_w - self.static_contact_n[i] / self.k_t;
                zc[i] = zw[i] - self.r_w + self.h_b;
            }
            // Least squares of Z + b·φ − a·θ = z_c.
            let mut m = [[0.0; 3]; 3];
            let mut rhs = [0.0; 3];
            for (&[a, b], &z) in self.xy.iter().zip(zc.iter()) {
                let j = [1.0, b, -a];
                for r in 0..3 {
                    rhs[r] += j[r] * z;
                    for q in 0..3 {
                        m[r][q] += j[r] * j[q];
                    }
                }
            }
            if solve_spd(&mut m, &mut rhs) {
                y[idx::Z] = rhs[0];
                y[idx::ROLL] = rhs[1];
                y[idx::PITCH] = rhs[2];
            }
        }
        let spins = self.wheel_speeds_for_twist(
            ic.forward_velocity_m_s,
            ic.lateral_velocity_m_s,
            ic.yaw_rate_rad_s,
        );
        for i in 0..4 {
            let base = idx::corner(i);
            if self.struts.is_some() {
                y[base + idx::WHEEL_Z] = zw[i];
            }
            y[base + idx::SPIN] = spins[i];
            if let Some(st) = &self.struts {
                let off = base + idx::INTERNAL;
                st[i].init_internal(&mut y[off..off + self.n_int]);
            }
        }
        y
    }

    #[inline]
    fn contact(&self, i: usize, t: f64, y: &VehicleState, s_yaw: f64, c_yaw: f64) -> Contact {
        let [a, b] = self.xy[i];
        let h = self.h;
        let (ox, oy) = (a - h * y[idx::PITCH], b + h * y[idx::ROLL]);
        let ro = [c_yaw * ox - s_yaw * oy, s_yaw * ox + c_yaw * oy];
        let p = [y[idx::X] + ro[0], y[idx::Y] + ro[1]];
        // d/dt of R·o: yaw-rate cross product plus R·(−h·θ̇, h·φ̇).
        let (dox, doy) = (-h * y[idx::PITCH_RATE], h * y[idx::ROLL_RATE]);
        let wz = y[idx::YAW_RATE];
        let v = [
            y[idx::VX] - wz * ro[1] + c_yaw * dox - s_yaw * doy,
            y[idx::VY] + wz * ro[0] + s_yaw * dox + c_yaw * doy,
        ];
        let vh = [c_yaw * v[0] + s_yaw * v[1], -s_yaw * v[0] + c_yaw * v[1]];
        let mut floor = self.floor.sample(p[0], p[1], t);
        floor.z_m += self.floor_offset[i][0];
        floor.dz_dt_m_s += self.floor_offset[i][1];
        let zc = y[idx::Z] + b * y[idx::ROLL] - a * y[idx::PITCH];
        let vzc = y[idx::VZ] + b * y[idx::ROLL_RATE] - a * y[idx::PITCH_RATE];
        let base = idx::corner(i);
        let (zw, vzw) = if self.struts.is_some() {
            (y[base + idx::WHEEL_Z], y[base + idx::WHEEL_VZ])
        } else {
            (zc - (self.h_b - self.r_w), vzc)
        };
        let delta = floor.z_m + self.r_w - zw;
        let ddelta = floor.dz_dx * v[0] + floor.dz_dy * v[1] + floor.dz_dt_m_s - vzw;
        Contact {
            ro,
            p,
            vh,
            floor,
            zc,
            vzc,
            zw,
            vzw,
            delta,
            ddelta,
        }
    }

    /// Strut motion of a corner: stroke deviation and rate (strut coordinate).
    #[inline]
    fn strut_motion(&self, k: &Contact) -> StrutMotion {
        StrutMotion {
            stroke_m: self.mr * ((k.zw - self.r_w) - (k.zc - self.h_b)),
            stroke_rate_m_s: self.mr * (k.vzw - k.vzc),
        }
    }

    /// Evaluate the derivatives at `(t, y)` into `dy` and return all signals. Allocation-free.
    pub fn evaluate(&self, t: f64, y: &VehicleState, dy: &mut VehicleState) -> VehicleSignals {
        let mut sig = VehicleSignals {
            t_s: t,
            ..VehicleSignals::default()
        };
        self.evaluate_into(t, y, dy, Some(&mut sig));
        sig
    }

    /// The derivatives at `(t, y)` alone: what the integrator needs at each of its stages.
    /// The same equations as [`Self::evaluate`] (one body), without the signals — the bus
    /// currents, utilisations and pressures that only a record reads (issue 12: the signals
    /// are evaluated where they are recorded).
    pub fn derivatives(&self, t: f64, y: &VehicleState, dy: &mut VehicleState) {
        self.evaluate_into(t, y, dy, None);
    }

    /// The one body of [`Self::evaluate`] and [`Self::derivatives`]: the derivatives into
    /// `dy`, and the signals into `sig` where there is one. In four parts: each corner's
    /// loads ([`Self::corner_loads`]) summed into the generalised forces, the vertical
    /// accelerations ([`Self::vertical_accelerations`]), the derivatives
    /// ([`Self::write_derivatives`]) and the signals ([`Self::corner_signals`],
    /// [`Self::strut_signals`], [`Self::body_signals`]).
    #[inline(always)]
    fn evaluate_into(
        &self,
        t: f64,
        y: &VehicleState,
        dy: &mut VehicleState,
        mut sig: Option<&mut VehicleSignals>,
    ) {
        let (s_yaw, c_yaw) = y[idx::YAW].sin_cos();
        let dm = self.inputs.payload_change_kg;
        let m_body = self.m_b + dm;
        let m_planar = self.m_total + dm;
        let mut qp = [0.0; 3]; // X, Y, yaw
        let mut qv = [0.0; 7]; // Z, roll, pitch, z_w1..4
        qv[0] -= m_body * self.g;
        let mut kin = [Contact::default(); 4];
        let mut sf = [StrutForce::plain(0.0); 4];
        let mut grad = [[0.0; 7]; 4];
        let mut d_int = [[0.0; MAX_INTERNAL]; 4];
        for i in 0..4 {
            let c = self.corner_loads(i, t, y, s_yaw, c_yaw, &mut d_int[i]);
            self.add_corner_loads(i, &c, &mut qp, &mut qv);
            let base = idx::corner(i);
            dy[base + idx::SPIN] = (c.t_w - self.r_w * c.f_e * self.axes[i][0]) / self.spin_j;
            dy[base + idx::ANGLE] = c.omega;
            kin[i] = c.k;
            if let Some((force, g)) = c.strut {
                sf[i] = force;
                grad[i] = g;
            }
            if let Some(sig) = sig.as_deref_mut() {
                self.corner_signals(i, y, &c, sig);
            }
        }
        let (qdd, clamped) = self.vertical_accelerations(m_body, qv, &sf, &grad);
        let (ax_w, ay_w) = (qp[0] / m_planar, qp[1] / m_planar);
        self.write_derivatives(y, dy, &kin, &d_int, &qdd, [ax_w, ay_w, qp[2] / self.izz]);
        let Some(sig) = sig else {
            return;
        };
        self.strut_signals(&kin, &sf, &grad, &qdd, &clamped, sig);
        self.body_signals(y, s_yaw, c_yaw, [ax_w, ay_w], &qdd, dy[idx::YAW_RATE], sig);
    }

    /// Corner `i`'s contact, floor forces, drive and strut at `(t, y)`; the strut's internal
    /// derivatives into `d_int`.
    #[inline(always)]
    fn corner_loads(
        &self,
        i: usize,
        t: f64,
        y: &VehicleState,
        s_yaw: f64,
        c_yaw: f64,
        d_int: &mut [f64; MAX_INTERNAL],
    ) -> CornerLoads {
        let mec = &self.mecanum;
        let drive = &self.drive;
        let base = idx::corner(i);
        let k = self.contact(i, t, y, s_yaw, c_yaw);
        let [a, b] = self.xy[i];
        let n = if k.delta > 0.0 {
            (self.k_t * k.delta + self.c_t * k.ddelta).max(0.0)
        } else {
            0.0
        };
        // Traction along the roller axis.
        let e = self.axes[i];
        let omega = y[base + idx::SPIN];
        let v_s = k.vh[0] * e[0] + k.vh[1] * e[1] - self.r_w * omega * e[0];
        let mu_n = mec.static_friction * n;
        let f_e = -mu_n * (v_s / mec.slip_reference_velocity_m_s).tanh();
        // Rolling resistance against the contact velocity.
        let speed2 = k.vh[0] * k.vh[0] + k.vh[1] * k.vh[1];
        let v0 = mec.rolling_smoothing_velocity_m_s;
        let rr = mec.rolling_friction * n / (speed2 + v0 * v0).sqrt();
        let frr = [-rr * k.vh[0], -rr * k.vh[1]];
        // Horizontal floor force: heading frame, then world with the slope part of N.
        let fh = [f_e * e[0] + frr[0], f_e * e[1] + frr[1]];
        let fw = [
            c_yaw * fh[0] - s_yaw * fh[1] - n * k.floor.dz_dx,
            s_yaw * fh[0] + c_yaw * fh[1] - n * k.floor.dz_dy,
        ];
        let fh_tot = [
            c_yaw * fw[0] + s_yaw * fw[1],
            -s_yaw * fw[0] + c_yaw * fw[1],
        ];
        // Drive.
        let motor_rpm = omega * drive.gearbox.ratio * 60.0 / TWO_PI;
        let t_lim = drive.motor.max_torque_n_m(motor_rpm);
        let t_cmd = self.inputs.motor_torque_cmd_n_m[i];
        let t_m = t_cmd.clamp(-t_lim, t_lim);
        let t_w = drive.gearbox.output_torque_n_m(t_m, omega);
        // Strut.
        let strut = self.struts.as_ref().map(|st| {
            let motion = self.strut_motion(&k);
            let off = base + idx::INTERNAL;
            let force = st[i].evaluate(motion, &y[off..off + self.n_int], &mut d_int[..self.n_int]);
            let mr = self.mr;
            let mut g = [0.0; 7];
            g[0] = -mr;
            g[1] = -mr * b;
            g[2] = mr * a;
            g[3 + i] = mr;
            (force, g)
        });
        CornerLoads {
            k,
            n,
            omega,
            v_s,
            mu_n,
            f_e,
            rr,
            speed2,
            fw,
            fh_tot,
            motor_rpm,
            t_lim,
            t_cmd,
            t_m,
            t_w,
            strut,
        }
    }

    /// Add corner `i`'s loads to the planar (`qp`: X, Y, yaw) and vertical (`qv`: Z, roll,
    /// pitch, the four wheels) generalised forces.
    #[inline(always)]
    fn add_corner_loads(&self, i: usize, c: &CornerLoads, qp: &mut [f64; 3], qv: &mut [f64; 7]) {
        let [a, b] = self.xy[i];
        let (fw, fh_tot) = (c.fw, c.fh_tot);
        qp[0] += fw[0];
        qp[1] += fw[1];
        qp[2] += c.k.ro[0] * fw[1] - c.k.ro[1] * fw[0];
        qv[1] += self.h * fh_tot[1];
        qv[2] -= self.h * fh_tot[0];
        // Vertical: contact and wheel weight.
        let net = c.n - self.m_u * self.g;
        if self.struts.is_some() {
            qv[3 + i] += net;
        } else {
            qv[0] += net;
            qv[1] += net * b;
            qv[2] -= net * a;
        }
    }

    /// The vertical accelerations (Z, roll, pitch, the four wheels) from the generalised
    /// forces `qv` and the struts' forces `sf` along their gradients `grad`, and which struts
    /// are clamped at their least force (cavitation): the strut forces are added, the mass
    /// matrix (with the struts' fluid inertance) is factored — once per body mass and
    /// inertance, cached — and solved, and a strut whose force with its inertance term falls
    /// below its least is clamped and the solve repeated (at most five passes). NaN when the
    /// mass matrix is not positive definite (the integrator rejects the step).
    #[inline(always)]
    fn vertical_accelerations(
        &self,
        m_body: f64,
        qv: [f64; 7],
        sf: &[StrutForce; 4],
        grad: &[[f64; 7]; 4],
    ) -> ([f64; 7], [bool; 4]) {
        let mut qdd = [0.0; 7];
        let mut clamped = [false; 4];
        let mut ok = true;
        if self.struts.is_some() {
            for _pass in 0..5 {
                let mut rhs = qv;
                for i in 0..4 {
                    let gi = &grad[i];
                    let f_dyn = if clamped[i] {
                        sf[i].min_force_n
                    } else {
                        sf[i].force_n
                    };
                    let f = self.static_wheel_load_n[i] / self.mr + f_dyn;
                    for r in 0..7 {
                        rhs[r] -= f * gi[r];
                    }
                }
                let inertance: [f64; 4] = core::array::from_fn(|i| {
                    let mi = sf[i].inertance_kg;
                    if !clamped[i] && mi > 0.0 { mi } else { 0.0 }
                });
                let factor = self.factored_mass(m_body, inertance, grad);
                ok = factor.positive_definite;
                if ok {
                    solve_factored(&factor.l, &mut rhs);
                }
                qdd = rhs;
                let mut changed = false;
                for i in 0..4 {
                    if clamped[i] {
                        continue;
                    }
                    let sdd: f64 = (0..7).map(|r| grad[i][r] * qdd[r]).sum();
                    if sf[i].force_n + sf[i].inertance_kg * sdd < sf[i].min_force_n {
                        clamped[i] = true;
                        changed = true;
                    }
                }
                if !ok || !changed {
                    break;
                }
            }
        } else {
            let mut m = [[0.0; 3]; 3];
            m[0][0] = m_body;
            m[1][1] = self.ixx;
            m[2][2] = self.iyy;
            for i in 0..4 {
                let [a, b] = self.xy[i];
                let j = [1.0, b, -a];
                for r in 0..3 {
                    for q in 0..3 {
                        m[r][q] += self.m_u * j[r] * j[q];
                    }
                }
            }
            let mut rhs = [qv[0], qv[1], qv[2]];
            ok = solve_spd(&mut m, &mut rhs);
            qdd[..3].copy_from_slice(&rhs);
        }
        if !ok {
            qdd = [f64::NAN; 7]; // the integrator rejects the step
        }
        (qdd, clamped)
    }

    /// The Cholesky factor of the vertical mass matrix for a body mass and the struts'
    /// inertances: the cached one when both are bit for bit those it was made for, else a
    /// new one (cached).
    #[inline(always)]
    fn factored_mass(&self, m_body: f64, inertance: [f64; 4], grad: &[[f64; 7]; 4]) -> MassFactor {
        match self.mass_factor.get() {
            Some(f)
                if f.m_body_kg.to_bits() == m_body.to_bits()
                    && f.inertance_kg.map(f64::to_bits) == inertance.map(f64::to_bits) =>
            {
                f
            }
            _ => {
                let mut m = [[0.0; 7]; 7];
                m[0][0] = m_body;
                m[1][1] = self.ixx;
                m[2][2] = self.iyy;
                for i in 0..4 {
                    m[3 + i][3 + i] = self.m_u;
                }
                for (i, &mi) in inertance.iter().enumerate() {
                    if mi > 0.0 {
                        let gi = &grad[i];
                        for r in 0..7 {
                            for q in 0..7 {
                                m[r][q] += mi * gi[r] * gi[q];
                            }
                        }
                    }
                }
                let positive_definite = cholesky(&mut m);
                let f = MassFactor {
                    m_body_kg: m_body,
                    inertance_kg: inertance,
                    l: m,
                    positive_definite,
                };
                self.mass_factor.set(Some(f));
                f
            }
        }
    }

    /// The body's and the corners' derivatives (the wheels' spin and angle are the corners'
    /// own, written with their loads): `planar` is the world X, Y and the yaw accelerations.
    #[inline(always)]
    fn write_derivatives(
        &self,
        y: &VehicleState,
        dy: &mut VehicleState,
        kin: &[Contact; 4],
        d_int: &[[f64; MAX_INTERNAL]; 4],
        qdd: &[f64; 7],
        planar: [f64; 3],
    ) {
        dy[idx::X] = y[idx::VX];
        dy[idx::Y] = y[idx::VY];
        dy[idx::Z] = y[idx::VZ];
        dy[idx::ROLL] = y[idx::ROLL_RATE];
        dy[idx::PITCH] = y[idx::PITCH_RATE];
        dy[idx::YAW] = y[idx::YAW_RATE];
        dy[idx::VX] = planar[0];
        dy[idx::VY] = planar[1];
        dy[idx::VZ] = qdd[0];
        dy[idx::ROLL_RATE] = qdd[1];
        dy[idx::PITCH_RATE] = qdd[2];
        dy[idx::YAW_RATE] = planar[2];
        for i in 0..4 {
            let base = idx::corner(i);
            if self.struts.is_some() {
                dy[base + idx::WHEEL_Z] = kin[i].vzw;
                dy[base + idx::WHEEL_VZ] = qdd[3 + i];
                let off = base + idx::INTERNAL;
                dy[off..off + self.n_int].copy_from_slice(&d_int[i][..self.n_int]);
                for v in dy[off + self.n_int..base + idx::CORNER_LEN].iter_mut() {
                    *v = 0.0;
                }
            } else {
                for v in dy[base..base + idx::CORNER_LEN].iter_mut().take(2) {
                    *v = 0.0;
                }
                for v in dy[base + idx::INTERNAL..base + idx::CORNER_LEN].iter_mut() {
                    *v = 0.0;
                }
            }
        }
    }

    /// Corner `i`'s contact, traction and drive signals (its strut's follow the vertical
    /// solve, [`Self::strut_signals`]), and its bus current added to the vehicle's.
    #[inline(always)]
    fn corner_signals(
        &self,
        i: usize,
        y: &VehicleState,
        c: &CornerLoads,
        sig: &mut VehicleSignals,
    ) {
        let drive = &self.drive;
        let k = &c.k;
        let current = if c.t_m * c.omega >= 0.0 {
            drive.motor.bus_current_a(c.t_m, c.motor_rpm)
        } else {
            0.0
        };
        sig.bus_current_a += current;
        sig.corners[i] = CornerSignals {
            contact_position_m: k.p,
            floor_z_m: k.floor.z_m,
            body_corner_z_m: k.zc,
            wheel_z_m: k.zw,
            wheel_vz_m_s: k.vzw,
            penetration_m: k.delta,
            contact_force_n: c.n,
            in_contact: c.n > 0.0,
            traction_n: c.f_e,
            traction_utilisation: if c.mu_n > 0.0 {
                c.f_e.abs() / c.mu_n
            } else {
                0.0
            },
            slip_velocity_m_s: c.v_s,
            slipping: c.mu_n > 0.0 && c.f_e.abs() >= self.mecanum.slip_utilisation * c.mu_n,
            rolling_resistance_n: c.rr * c.speed2.sqrt(),
            floor_force_n: c.fh_tot,
            wheel_speed_rad_s: c.omega,
            wheel_angle_rad: y[idx::corner(i) + idx::ANGLE],
            motor_speed_rpm: c.motor_rpm,
            motor_torque_cmd_n_m: c.t_cmd,
            motor_torque_n_m: c.t_m,
            motor_torque_limit_n_m: c.t_lim,
            torque_limited: c.t_cmd.abs() > c.t_lim,
            wheel_torque_n_m: c.t_w,
            bus_current_a: current,
            strut_force_n: f64::NAN,
            pressure_gauge_pa: f64::NAN,
            gas_pressure_gauge_pa: f64::NAN,
            strut_aux: [f64::NAN; 3],
            ..CornerSignals::default()
        };
    }

    /// The corners' accelerations and strut signals after the vertical solve.
    #[inline(always)]
    fn strut_signals(
        &self,
        kin: &[Contact; 4],
        sf: &[StrutForce; 4],
        grad: &[[f64; 7]; 4],
        qdd: &[f64; 7],
        clamped: &[bool; 4],
        sig: &mut VehicleSignals,
    ) {
        for i in 0..4 {
            let [a, b] = self.xy[i];
            let c = &mut sig.corners[i];
            c.body_corner_az_m_s2 = qdd[0] + b * qdd[1] - a * qdd[2];
            if self.struts.is_some() {
                c.wheel_az_m_s2 = qdd[3 + i];
                let sdd: f64 = (0..7).map(|r| grad[i][r] * qdd[r]).sum();
                let f = &sf[i];
                let dynamic = if clamped[i] {
                    f.min_force_n
                } else {
                    f.force_n + f.inertance_kg * sdd
                };
                let motion = self.strut_motion(&kin[i]);
                c.stroke_m = motion.stroke_m;
                c.stroke_rate_m_s = motion.stroke_rate_m_s;
                c.strut_force_n = self.static_wheel_load_n[i] / self.mr + dynamic;
                c.cavitating = clamped[i];
                c.end_stop = f.end_stop;
                c.strut_aux = f.aux;
                c.pressure_gauge_pa = match f.pressure_gauge_pa {
                    Some(p) if f.pressure_area_m2 > 0.0 => {
                        (p + f.inertance_kg * sdd / f.pressure_area_m2).max(f.min_pressure_gauge_pa)
                    }
                    Some(p) => p,
                    None => f64::NAN,
                };
                c.gas_pressure_gauge_pa = f.gas_pressure_gauge_pa.unwrap_or(f64::NAN);
            } else {
                c.wheel_az_m_s2 = c.body_corner_az_m_s2;
            }
        }
    }

    /// The body's pose, velocities and accelerations (body frame where the name says so);
    /// `a_world` is the planar acceleration in the world frame.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)] // the parts of one evaluation, passed, not recomputed
    fn body_signals(
        &self,
        y: &VehicleState,
        s_yaw: f64,
        c_yaw: f64,
        a_world: [f64; 2],
        qdd: &[f64; 7],
        yaw_acceleration_rad_s2: f64,
        sig: &mut VehicleSignals,
    ) {
        let [ax_w, ay_w] = a_world;
        sig.position_m = [y[idx::X], y[idx::Y], y[idx::Z]];
        sig.attitude_rad = [y[idx::ROLL], y[idx::PITCH], y[idx::YAW]];
        sig.velocity_m_s = [y[idx::VX], y[idx::VY], y[idx::VZ]];
        sig.body_velocity_m_s = [
            c_yaw * y[idx::VX] + s_yaw * y[idx::VY],
            -s_yaw * y[idx::VX] + c_yaw * y[idx::VY],
        ];
        sig.angular_velocity_rad_s = [y[idx::ROLL_RATE], y[idx::PITCH_RATE], y[idx::YAW_RATE]];
        sig.acceleration_m_s2 = [
            c_yaw * ax_w + s_yaw * ay_w,
            -s_yaw * ax_w + c_yaw * ay_w,
            qdd[0],
        ];
        sig.angular_acceleration_rad_s2 = [qdd[1], qdd[2], yaw_acceleration_rad_s2];
    }

    /// All signals at `(t, y)`.
    pub fn signals(&self, t: f64, y: &VehicleState) -> VehicleSignals {
        let mut scratch = [0.0; STATE_LEN];
        self.evaluate(t, y, &mut scratch)
    }

    /// Mechanical energy at `(t, y)` (see [`VehicleEnergy`]). The oleo gas energy is
    /// `∫(p − p_atm)·A·ds` along its polytropic `p·Vⁿ = const` of the current gas mass.
    pub fn energy(&self, t: f64, y: &VehicleState) -> VehicleEnergy {
        let (s_yaw, c_yaw) = y[idx::YAW].sin_cos();
        let dm = self.inputs.payload_change_kg;
        let m_body = self.m_b + dm;
        let sq = |v: f64| v * v;
        let mut kinetic = 0.5 * (self.m_total + dm) * (sq(y[idx::VX]) + sq(y[idx::VY]))
            + 0.5 * self.izz * sq(y[idx::YAW_RATE])
            + 0.5 * m_body * sq(y[idx::VZ])
            + 0.5 * self.ixx * sq(y[idx::ROLL_RATE])
            + 0.5 * self.iyy * sq(y[idx::PITCH_RATE]);
        let mut gravity = m_body * self.g * y[idx::Z];
        let mut contact = 0.0;
        let mut strut = Some(0.0);
        for i in 0..4 {
            let base = idx::corner(i);
            let k = self.contact(i, t, y, s_yaw, c_yaw);
            kinetic += 0.5 * self.spin_j * sq(y[base + idx::SPIN]) + 0.5 * self.m_u * sq(k.vzw);
            gravity += self.m_u * self.g * k.zw;
            if k.delta > 0.0 {
                contact += 0.5 * self.k_t * sq(k.delta);
            }
            if let Some(st) = &self.struts {
                let motion = self.strut_motion(&k);
                let off = base + idx::INTERNAL;
                let internal = &y[off..off + self.n_int];
                let mut scratch = [0.0; MAX_INTERNAL];
                let f = st[i].evaluate(motion, internal, &mut scratch[..self.n_int]);
                kinetic += 0.5 * f.inertance_kg * sq(motion.stroke_rate_m_s);
                let w = self.static_wheel_load_n[i] / self.mr;
                strut = match (
                    strut,
                    self.strut_energy_j(&st[i], w, motion.stroke_m, internal),
                ) {
                    (Some(a), Some(b)) => Some(a + b),
                    _ => None,
                };
            }
        }
        VehicleEnergy {
            kinetic_j: kinetic,
            gravity_j: gravity,
            contact_j: contact,
            strut_j: strut,
        }
    }

    fn strut_energy_j(
        &self,
        st: &StrutModel,
        static_force_n: f64,
        stroke_m: f64,
        internal: &[f64],
    ) -> Option<f64> {
        match st {
            StrutModel::Linear(l) => {
                Some(static_force_n * stroke_m + 0.5 * l.stiffness_n_per_m * stroke_m * stroke_m)
            }
            StrutModel::OleoPhysical(a) => {
                let o = &self.p.unit.oleo;
                let s_abs = o.static_stroke_m + stroke_m;
                let v = a.gas_volume_m3(s_abs);
                let v0 = a.gas_volume_m3(o.static_stroke_m);
                let p = *internal.get(GAS_PRESSURE)?;
                let n = o.polytropic_exponent;
                let c = p * v.powf(n);
                let gas = if (n - 1.0).abs() < 1e-12 {
                    c * (v0 / v).ln()
                } else {
                    c * (v0.powf(1.0 - n) - v.powf(1.0 - n)) / (1.0 - n)
                };
                let atm = -a.atmosphere_abs_pa() * (v0 - v);
                let k = o.end_stop_stiffness_n_per_m;
                let stop = if s_abs < 0.0 {
                    0.5 * k * s_abs * s_abs
                } else if s_abs > o.stroke_max_m {
                    0.5 * k * (s_abs - o.stroke_max_m) * (s_abs - o.stroke_max_m)
                } else {
                    0.0
                };
                Some(gas + atm + stop)
            }
            _ => None,
        }
    }

    /// Event functions: 0..4 contact of FL..RR (`min(δ, (k·δ + c·δ̇)/k)`, positive in
    /// contact), then 4..8 strut travel (`min(s_abs, s_max − s_abs)`, positive between the
    /// end stops) where the strut has end stops.
    fn event_values(&self, t: f64, y: &VehicleState, g: &mut [f64]) {
        let (s_yaw, c_yaw) = y[idx::YAW].sin_cos();
        for i in 0..4 {
            let k = self.contact(i, t, y, s_yaw, c_yaw);
            let raw = self.k_t * k.delta + self.c_t * k.ddelta;
            if let Some(v) = g.get_mut(i) {
                *v = k.delta.min(raw / self.k_t);
            }
            if let (true, Some(st)) = (self.strut_events, &self.struts) {
                let mut buf = [0.0; 4];
                let n = st[i].events(self.strut_motion(&k), &mut buf);
                if let (true, Some(v)) = (n >= 2, g.get_mut(4 + i)) {
                    *v = buf[0].min(buf[1]);
                }
            }
        }
    }

    /// Number of event functions.
    pub fn event_len(&self) -> usize {
        if self.strut_events { 8 } else { 4 }
    }
}

impl OdeSystem<STATE_LEN> for VehicleModel<'_> {
    fn rhs(&mut self, t: f64, y: &VehicleState, dydt: &mut VehicleState) {
        self.derivatives(t, y, dydt);
    }
    fn event_count(&self) -> usize {
        self.event_len()
    }
    fn events(&mut self, t: f64, y: &VehicleState, g: &mut [f64]) {
        self.event_values(t, y, g);
    }
}
