//! The full-vehicle twin linearised about its static equilibrium on a flat floor, for the
//! frequency domain (`sdu frequency --vehicle`): the Jacobian of the twin's own right-hand
//! side ([`VehicleModel::evaluate`]) by central differences, as [`crate::linear`] does for
//! the quarter car.
//!
//! The twin is **passive** here: its inputs are held as built — motor torque commands zero,
//! the oleo's fill and vent valves closed, its plunger at the configured orifice opening —
//! and no controller acts (the controller is a separate discrete-time program that meets
//! the twin only through `sdu-hal`; a semi-active law in the loop is what the stepped sine
//! with the controller is for, `docs/frequency.md`).
//!
//! States: every state the right-hand side depends on at rest on a flat floor — body
//! heave, roll, pitch and their rates, the planar velocities and yaw rate, per corner the
//! wheel's height, vertical velocity and spin and the strut's internal states. The planar
//! positions, the yaw angle and the wheel angles are left out: on a flat floor nothing
//! depends on them (they are pure integrals, zero eigenvalues). The planar velocities and
//! spins stay in because the mecanum traction couples them to pitch and roll: a pitching
//! body moves the contact points (`h·θ̇`) and the rollers resist that slip.
//!
//! Input: the floor under the corners, `z_r,i = w_i·z_r` with the pattern `w` (one corner
//! `[1, 0, 0, 0]`, all in phase `[1, 1, 1, 1]`), its height and its rate of change (the
//! contact is a spring and a damper: no floor-acceleration input). Outputs, at the chosen
//! corner: the body's vertical acceleration above the wheel, the stroke, the dynamic contact
//! force; and the body's heave, pitch and roll accelerations.

use super::floor::Floor;
use super::model::{Suspension, VehicleModel, VehicleSignals};
use super::params::VehicleTwinParams;
use super::{Corner, STATE_LEN, VehicleError, idx};
use crate::linear::{Dof, LinearModel, LinearOutput, OUTPUT_NAMES};

/// An output of the vehicle's linear model: name, unit, value from the signals (and the
/// chosen corner's index and its static contact force).
type OutputFn = (
    &'static str,
    &'static str,
    fn(&VehicleSignals, usize, f64) -> f64,
);

/// The outputs beyond the quarter car's three: the body's heave, pitch and roll
/// accelerations.
pub const BODY_OUTPUT_NAMES: [&str; 3] = [
    "heave_acceleration_m_s2",
    "pitch_acceleration_rad_s2",
    "roll_acceleration_rad_s2",
];

const OUTPUTS: [OutputFn; 6] = [
    (OUTPUT_NAMES[0], "m/s²", |s, c, _| {
        s.corners[c].body_corner_az_m_s2
    }),
    (OUTPUT_NAMES[1], "m", |s, c, _| s.corners[c].stroke_m),
    (OUTPUT_NAMES[2], "N", |s, c, f0| {
        s.corners[c].contact_force_n - f0
    }),
    (BODY_OUTPUT_NAMES[0], "m/s²", |s, _, _| {
        s.acceleration_m_s2[2]
    }),
    (BODY_OUTPUT_NAMES[1], "rad/s²", |s, _, _| {
        s.angular_acceleration_rad_s2[1]
    }),
    (BODY_OUTPUT_NAMES[2], "rad/s²", |s, _, _| {
        s.angular_acceleration_rad_s2[0]
    }),
];

/// Linearise the passive vehicle with `suspension` (struts only: the rigid vehicle has no
/// stroke) about its static equilibrium on a flat floor, driven by the floor pattern
/// `pattern` (FL, FR, RL, RR), with the outputs at `corner` (module docs).
pub fn linearise(
    params: &VehicleTwinParams,
    suspension: Suspension,
    pattern: [f64; 4],
    corner: Corner,
) -> Result<LinearModel, VehicleError> {
    if suspension == Suspension::Rigid {
        return Err(VehicleError::Run(
            "the rigid vehicle has no suspension to linearise (no stroke, no strut)".into(),
        ));
    }
    let floor = Floor::flat();
    let mut model = VehicleModel::new(params, suspension, &floor)?;
    let y0 = model.initial_state();
    let n_int = model.strut_internal_len();
    // The kept states (module docs), their names and the degrees of freedom.
    let mut keep: Vec<(usize, String)> = [
        (idx::Z, "heave_m"),
        (idx::ROLL, "roll_rad"),
        (idx::PITCH, "pitch_rad"),
        (idx::VX, "vx_m_s"),
        (idx::VY, "vy_m_s"),
        (idx::VZ, "vz_m_s"),
        (idx::ROLL_RATE, "roll_rate_rad_s"),
        (idx::PITCH_RATE, "pitch_rate_rad_s"),
        (idx::YAW_RATE, "yaw_rate_rad_s"),
    ]
    .into_iter()
    .map(|(i, n)| (i, n.to_string()))
    .collect();
    for c in Corner::ALL {
        let base = idx::corner(c.index());
        keep.push((base + idx::WHEEL_Z, format!("{c}_wheel_z_m")));
        keep.push((base + idx::WHEEL_VZ, format!("{c}_wheel_vz_m_s")));
        keep.push((base + idx::SPIN, format!("{c}_spin_rad_s")));
        for k in 0..n_int {
            keep.push((base + idx::INTERNAL + k, format!("{c}_strut_internal_{k}")));
        }
    }
    let pos = |state: usize| keep.iter().position(|(i, _)| *i == state);
    let [ixx, iyy, izz] = model.inertia_kg_m2();
    let (m_b, m_u, m) = (
        model.body_mass_kg(),
        params.unit.unsprung_mass_kg,
        model.mass_kg(),
    );
    let spin_j = model.wheel_spin_inertia_kg_m2();
    let mut dofs = Vec::new();
    let mut dof = |label: &'static str, state: usize, weight: f64, velocity: bool| {
        if let Some(s) = pos(state) {
            dofs.push(Dof {
                label,
                state: s,
                weight,
                velocity,
            });
        }
    };
    dof("heave", idx::Z, m_b, false);
    dof("roll", idx::ROLL, ixx, false);
    dof("pitch", idx::PITCH, iyy, false);
    dof("planar (roller traction)", idx::VX, m, true);
    dof("planar (roller traction)", idx::VY, m, true);
    dof("planar (roller traction)", idx::YAW_RATE, izz, true);
    for c in Corner::ALL {
        let base = idx::corner(c.index());
        dof("wheel hop", base + idx::WHEEL_Z, m_u, false);
        dof("wheel spin", base + idx::SPIN, spin_j, true);
    }

    let ci = corner.index();
    let f0 = model.static_contact_forces_n()[ci];
    let n = keep.len();
    let nq = OUTPUTS.len();
    let eval = |model: &VehicleModel, y: &[f64; STATE_LEN]| -> (Vec<f64>, Vec<f64>) {
        let mut dy = [0.0; STATE_LEN];
        let s = model.evaluate(0.0, y, &mut dy);
        (
            keep.iter().map(|(i, _)| dy[*i]).collect(),
            OUTPUTS.iter().map(|(_, _, f)| f(&s, ci, f0)).collect(),
        )
    };
    let mut a = vec![0.0; n * n];
    let mut c = vec![vec![0.0; n]; nq];
    for (j, (state, _)) in keep.iter().enumerate() {
        let is_internal = *state >= idx::CORNER_BASE
            && (*state - idx::CORNER_BASE) % idx::CORNER_LEN >= idx::INTERNAL;
        // 10⁻⁶ of a metre, m/s, rad or rad/s; of an internal state's magnitude (≥ 10⁻⁹).
        let h = if is_internal {
            1e-6 * y0[*state].abs().max(1e-3)
        } else {
            1e-6 * y0[*state].abs().max(1.0)
        };
        let (mut up, mut dn) = (y0, y0);
        up[*state] += h;
        dn[*state] -= h;
        let ((fu, qu), (fd, qd)) = (eval(&model, &up), eval(&model, &dn));
        for i in 0..n {
            a[i * n + j] = (fu[i] - fd[i]) / (2.0 * h);
        }
        for k in 0..nq {
            c[k][j] = (qu[k] - qd[k]) / (2.0 * h);
        }
    }
    let mut b = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut d = vec![[0.0; 3]; nq];
    for m in 0..2 {
        let h = 1e-6;
        let set = |model: &mut VehicleModel, v: f64| {
            model.set_floor_offset(
                pattern.map(|w| if m == 0 { [w * v, 0.0] } else { [0.0, w * v] }),
            );
        };
        set(&mut model, h);
        let (fu, qu) = eval(&model, &y0);
        set(&mut model, -h);
        let (fd, qd) = eval(&model, &y0);
        set(&mut model, 0.0);
        for i in 0..n {
            b[m][i] = (fu[i] - fd[i]) / (2.0 * h);
        }
        for k in 0..nq {
            d[k][m] = (qu[k] - qd[k]) / (2.0 * h);
        }
    }
    Ok(LinearModel {
        n,
        a,
        b,
        outputs: OUTPUTS
            .iter()
            .zip(c)
            .zip(d)
            .map(|(((name, unit, _), c), d)| LinearOutput { name, unit, c, d })
            .collect(),
        y0: keep.iter().map(|(i, _)| y0[*i]).collect(),
        static_contact_n: f0,
        dofs,
        state_names: keep.into_iter().map(|(_, n)| n).collect(),
    })
}
