//! The quarter car linearised about its static equilibrium on a flat floor: the Jacobian of
//! the model's own right-hand side, for the frequency domain (`sdu-frequency`).
//!
//! Why here: the linearisation is a property of the model — the same right-hand side the
//! integrator steps ([`QuarterCar::evaluate_under`]), differentiated, so the frequency
//! response and the time response cannot disagree about the model.
//!
//! With the state deviation `x = y − y₀` and the floor under the wheel `r` (height `z_r`,
//! its velocity and acceleration), `ẋ = A·x + B_z·z_r + B_v·ż_r + B_a·z̈_r` and each output
//! `q = C·x + d_z·z_r + d_v·ż_r + d_a·z̈_r`; for a floor `z_r = Z·e^{jωt}` the input vector is
//! `B_z + jω·B_v − ω²·B_a`. The derivatives are central differences (exact to rounding for a
//! linear model) with a step of 10⁻⁶ m, m/s or m/s² for the frame's states and the floor,
//! 10⁻⁶ of an internal state's magnitude.

use crate::concept::{Concept, Form, StrutModel};
use crate::frame::{FrameKind, QuarterCar, Signals, state_len};
use crate::road::{RoadSpec, WheelPath};
use crate::simulate::{SimError, with_state_len};
use sdu_model::UnitParams;

/// One output of the linear model: `q = C·x + d·[z_r, ż_r, z̈_r]`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearOutput {
    /// Name with its unit, e.g. `body_acceleration_m_s2`.
    pub name: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// Row of C.
    pub c: Vec<f64>,
    /// Feed-through from the floor's height, velocity and acceleration.
    pub d: [f64; 3],
}

/// A degree of freedom of a linear model, for naming its modes: a mode is named after the
/// degree of freedom that holds most of its kinetic energy (`weight·|λ·x_i|²` for a
/// position state, `weight·|x_i|²` for a velocity state).
#[derive(Clone, Debug, PartialEq)]
pub struct Dof {
    /// The name a mode dominated by it gets: `heave`, `pitch`, `roll`, `wheel hop`, …
    pub label: &'static str,
    /// Its state's index.
    pub state: usize,
    /// Its mass or inertia \[kg or kg·m²\].
    pub weight: f64,
    /// The state is a velocity (else a position).
    pub velocity: bool,
}

/// The linearised quarter car (module docs) or vehicle ([`crate::vehicle::linear`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LinearModel {
    /// State length.
    pub n: usize,
    /// `A`, row-major `n × n` \[1/s\].
    pub a: Vec<f64>,
    /// `B_z`, `B_v`, `B_a`: the floor's height, velocity and acceleration.
    pub b: [Vec<f64>; 3],
    /// Outputs: body acceleration, stroke, and (2-DOF) the dynamic contact force.
    pub outputs: Vec<LinearOutput>,
    /// The equilibrium the model is linearised about.
    pub y0: Vec<f64>,
    /// The static contact force of the wheel on the floor \[N\] (the sprung and unsprung
    /// weight), the reference of a relative dynamic contact force.
    pub static_contact_n: f64,
    /// The degrees of freedom that name the modes (empty: modes are not named).
    pub dofs: Vec<Dof>,
    /// The states' names, in order.
    pub state_names: Vec<String>,
}

/// Linearise `concept` in `form` on `frame` about its static equilibrium on a flat floor.
pub fn linearise(
    p: &UnitParams,
    concept: Concept,
    form: Form,
    frame: FrameKind,
) -> Result<LinearModel, SimError> {
    let strut = StrutModel::build(concept, form, p).map_err(|source| SimError::Model {
        concept: concept.name(),
        source,
    })?;
    with_state_len!(state_len(frame, &strut), linearise_n(p, strut, frame))
}

/// The names of every output a linear model can have (body acceleration, stroke, and the
/// 2-DOF frame's dynamic contact force).
pub const OUTPUT_NAMES: [&str; 3] = [
    "body_acceleration_m_s2",
    "stroke_m",
    "dynamic_contact_force_n",
];

/// An output: name, unit, and its value from the signals and the static contact force.
type OutputFn = (&'static str, &'static str, fn(&Signals, f64) -> f64);

/// The outputs as functions of the signals.
fn outputs(frame: FrameKind) -> Vec<OutputFn> {
    let mut v: Vec<OutputFn> = vec![
        (OUTPUT_NAMES[0], "m/s²", |s, _| s.body[2]),
        (OUTPUT_NAMES[1], "m", |s, _| s.stroke[0]),
    ];
    if frame == FrameKind::TwoDof {
        v.push((OUTPUT_NAMES[2], "N", |s, f0| s.contact_force_n - f0));
    }
    v
}

/// The difference step of state `j` at `v`: 10⁻⁶ of the frame states' metre or metre per
/// second (small against the strut's smoothing scales, large against the rounding of the
/// static forces), 10⁻⁶ of an internal state's own magnitude (at least 10⁻⁹).
fn step(j: usize, off: usize, v: f64) -> f64 {
    if j < off {
        1e-6 * v.abs().max(1.0)
    } else {
        1e-6 * v.abs().max(1e-3)
    }
}

fn linearise_n<const N: usize>(
    p: &UnitParams,
    strut: StrutModel,
    frame: FrameKind,
) -> Result<LinearModel, SimError> {
    let road = RoadSpec::Flat.build(p, 1.0)?;
    let sys = QuarterCar::<N>::new(p, strut, frame, &road, 1.0)
        .ok_or_else(|| SimError::Spec("internal: state length mismatch".into()))?;
    let y0 = sys.initial_state();
    let flat = WheelPath::default();
    let static_contact = sys.static_contact_n();
    let outs = outputs(frame);
    // f(y, r) and the outputs at (y, r).
    let eval = |y: &[f64; N], r: WheelPath| -> ([f64; N], Vec<f64>) {
        let mut dy = [0.0; N];
        let s = sys.evaluate_under(r, y, &mut dy);
        (
            dy,
            outs.iter().map(|(_, _, f)| f(&s, static_contact)).collect(),
        )
    };
    let nq = outs.len();
    let mut a = vec![0.0; N * N];
    let mut c = vec![vec![0.0; N]; nq];
    for j in 0..N {
        let h = step(j, crate::frame::internal_offset(frame), y0[j]);
        let (mut up, mut dn) = (y0, y0);
        up[j] += h;
        dn[j] -= h;
        let ((fu, qu), (fd, qd)) = (eval(&up, flat), eval(&dn, flat));
        for i in 0..N {
            a[i * N + j] = (fu[i] - fd[i]) / (2.0 * h);
        }
        for k in 0..nq {
            c[k][j] = (qu[k] - qd[k]) / (2.0 * h);
        }
    }
    let mut b = [vec![0.0; N], vec![0.0; N], vec![0.0; N]];
    let mut d = vec![[0.0; 3]; nq];
    for (m, bm) in b.iter_mut().enumerate() {
        let h = 1e-6;
        let set = |v: f64| {
            let mut r = flat;
            match m {
                0 => r.z_m = v,
                1 => r.v_m_s = v,
                _ => r.a_m_s2 = v,
            }
            r
        };
        let ((fu, qu), (fd, qd)) = (eval(&y0, set(h)), eval(&y0, set(-h)));
        for i in 0..N {
            bm[i] = (fu[i] - fd[i]) / (2.0 * h);
        }
        for k in 0..nq {
            d[k][m] = (qu[k] - qd[k]) / (2.0 * h);
        }
    }
    Ok(LinearModel {
        n: N,
        a,
        b,
        outputs: outs
            .iter()
            .zip(c)
            .zip(d)
            .map(|(((name, unit, _), c), d)| LinearOutput { name, unit, c, d })
            .collect(),
        y0: y0.to_vec(),
        static_contact_n: static_contact,
        dofs: Vec::new(),
        state_names: (0..N).map(|j| format!("x{j}")).collect(),
    })
}
