//! Quarter-car frames (SPEC §2.2): the sprung body on a strut above the wheel.
//!
//! z-up coordinates, each measured from its static equilibrium on a flat floor:
//! `z_body`, `z_wheel`; strut stroke `s = motion_ratio·(z_wheel − z_body)` (+ compression).
//! Gravity and the static preloads cancel in these coordinates (each strut model returns its
//! force minus the static preload).
//!
//! - **1-DOF** (thesis §3.2.3): the wheel follows the floor exactly; body:
//!   `(m_b + MR²·m_I)·a_b = MR·F + MR²·m_I·a_w` — for a linear strut this is the thesis' eq.
//!   A.8 `m·z̈ + c·ż + k·z = −m·ÿ` in `z = z_b − z_w`.
//! - **2-DOF**: the unsprung mass rests on the roller contact, a unilateral spring-damper:
//!   `F_c = max(0, k_t·δ + c_t·δ̇)` while the penetration `δ = δ_static + z_floor − z_wheel`
//!   is positive, else 0 (the floor can only push). Lift-off and landing are located as
//!   events (`δ = 0` and `k_t·δ + c_t·δ̇ = 0`).
//!
//! **Start**: every run starts in static equilibrium *on the floor under the wheel at t = 0*:
//! body and wheel displaced by the floor height there and moving with the floor's vertical
//! velocity (no relative motion), the strut at its static stroke, the contact at its static
//! penetration, so strut and contact forces are the static ones at t = 0 on any floor (an
//! ISO 8608 floor is not at 0 under the wheel at t = 0, nor is a floor that starts on a step).
//!
//! **Breakpoints**: the floor's breakpoints (where its curvature jumps, as times at the travel
//! speed) are the stop points of the piecewise integration
//! ([`sdu_ode::Dopri5::solve_piecewise`]); on each piece the frame evaluates the floor on the
//! branch of that piece ([`OdeSystem::enter_piece`], [`Road::at_time_on`]) and caps the step
//! inside the floor's feature ([`OdeSystem::piece_h_max_s`]).
//!
//! The state is a fixed-size array `[f64; N]`: `[z_b, v_b, (z_w, v_w,) internal…]` — the
//! wheel states only in the 2-DOF frame (1-DOF reads the wheel from the floor), then the
//! strut's internal states. `N` is a const generic chosen per run ([`state_len`]), so a
//! 1-DOF coil-over integrates 2 numbers, not [`STATE_LEN`]; fixed arrays keep the
//! right-hand side free of allocation.

use crate::concept::StrutModel;
use crate::road::{Road, WheelPath};
use sdu_model::UnitParams;
use sdu_model::strut::{MAX_INTERNAL, Strut, StrutMotion};
use sdu_ode::OdeSystem;
use serde::Serialize;

/// Longest state vector of any frame and strut.
pub const STATE_LEN: usize = 4 + MAX_INTERNAL;

/// Offset of the strut's internal states in the state vector.
pub fn internal_offset(frame: FrameKind) -> usize {
    match frame {
        FrameKind::OneDof => 2,
        FrameKind::TwoDof => 4,
    }
}

/// State length for this frame and strut.
pub fn state_len(frame: FrameKind, strut: &StrutModel) -> usize {
    internal_offset(frame) + strut.internal_len()
}

/// Which quarter-car frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum FrameKind {
    /// Wheel follows the floor (thesis).
    #[serde(rename = "1dof")]
    OneDof,
    /// Unsprung mass on a unilateral roller contact.
    #[serde(rename = "2dof")]
    TwoDof,
}

impl FrameKind {
    /// Both, the thesis's first.
    pub const ALL: [FrameKind; 2] = [FrameKind::OneDof, FrameKind::TwoDof];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            FrameKind::OneDof => "1dof",
            FrameKind::TwoDof => "2dof",
        }
    }
}

impl core::str::FromStr for FrameKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let name = s.trim().to_ascii_lowercase();
        FrameKind::ALL
            .into_iter()
            .find(|f| f.name() == name)
            .ok_or_else(|| {
                format!(
                    "unknown frame `{s}`; allowed: {}",
                    FrameKind::ALL.map(FrameKind::name).join(", ")
                )
            })
    }
}

/// Everything observable at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Signals {
    /// Floor under the wheel.
    pub floor: WheelPath,
    /// Body displacement, velocity, acceleration [m, m/s, m/s²].
    pub body: [f64; 3],
    /// Wheel displacement, velocity, acceleration [m, m/s, m/s²].
    pub wheel: [f64; 3],
    /// Strut stroke deviation, rate, acceleration (+ compression) [m, m/s, m/s²].
    pub stroke: [f64; 3],
    /// Total dynamic strut force (incl. inertance, after the cavitation clamp) \[N\].
    pub strut_force_n: f64,
    /// Roller contact force (total, 2-DOF; static weight in 1-DOF) \[N\].
    pub contact_force_n: f64,
    /// Load-chamber gauge pressure \[Pa\] (NaN when the concept has none).
    pub pressure_gauge_pa: f64,
    /// Gas gauge pressure \[Pa\] (NaN when none).
    pub gas_pressure_gauge_pa: f64,
    /// The strut force hit its lower limit (rebound chamber at vapour pressure).
    pub cavitating: bool,
    /// An end stop is in contact.
    pub end_stop: bool,
    /// Concept-specific signals (see the strut's `aux_names`).
    pub aux: [f64; 3],
}

/// The quarter car as an ODE system with an `N`-long state (see [`state_len`]).
#[derive(Clone, Debug)]
pub struct QuarterCar<'a, const N: usize> {
    /// Strut model.
    pub strut: StrutModel,
    /// Frame.
    pub frame: FrameKind,
    /// Floor.
    pub road: &'a Road,
    /// Travel speed [m/s].
    pub speed_m_s: f64,
    m_b: f64,
    m_u: f64,
    mr: f64,
    k_t: f64,
    c_t: f64,
    static_contact_n: f64,
    static_penetration_m: f64,
    off: usize,
    n_int: usize,
    gravity_m_s2: f64,
    /// Sprung mass added since the start (load steps) \[kg\]; its weight acts on the body.
    pub extra_sprung_mass_kg: f64,
    /// The floor's breakpoints as times \[s\], sorted (the first `n_breakpoints`).
    breakpoints_s: [f64; 4],
    n_breakpoints: usize,
    /// Step cap inside the floor's feature \[s\] (everywhere on random and periodic floors).
    feature_cap_s: f64,
    /// The floor branch in use: the time whose branch holds on the piece being integrated
    /// (`None`: the branch at the evaluation time itself).
    branch_t_s: Option<f64>,
}

impl<'a, const N: usize> QuarterCar<'a, N> {
    /// Assemble a frame; `None` when `N` is not [`state_len`] of this frame and strut.
    pub fn new(
        p: &UnitParams,
        strut: StrutModel,
        frame: FrameKind,
        road: &'a Road,
        speed_m_s: f64,
    ) -> Option<Self> {
        if N != state_len(frame, &strut) {
            return None;
        }
        let static_contact_n = (p.sprung_mass_kg + p.unsprung_mass_kg) * p.gravity_m_s2;
        let mut breakpoints_s = [0.0; 4];
        let n_breakpoints = road.breakpoint_times_into(speed_m_s, &mut breakpoints_s);
        Some(Self {
            breakpoints_s,
            n_breakpoints,
            feature_cap_s: road.feature_step_cap_s(speed_m_s),
            branch_t_s: None,
            off: internal_offset(frame),
            n_int: strut.internal_len(),
            gravity_m_s2: p.gravity_m_s2,
            extra_sprung_mass_kg: 0.0,
            strut,
            frame,
            road,
            speed_m_s,
            m_b: p.sprung_mass_kg,
            m_u: p.unsprung_mass_kg,
            mr: p.motion_ratio,
            k_t: p.roller.contact_stiffness_n_per_m,
            c_t: p.roller.contact_damping_n_s_per_m,
            static_contact_n,
            static_penetration_m: static_contact_n / p.roller.contact_stiffness_n_per_m,
        })
    }

    /// Static (total) contact force \[N\].
    pub fn static_contact_n(&self) -> f64 {
        self.static_contact_n
    }

    /// The floor's breakpoints as times \[s\], sorted: the stop points of the integration.
    pub fn breakpoints_s(&self) -> &[f64] {
        &self.breakpoints_s[..self.n_breakpoints]
    }

    /// A time on the first integration piece (between t = 0 and the first breakpoint after
    /// it): the floor branch that holds from t = 0 on.
    pub fn start_branch_t_s(&self) -> f64 {
        let first = self.breakpoints_s().iter().copied().find(|&b| b > 0.0);
        0.5 * first.unwrap_or(1.0)
    }

    /// Initial state: static equilibrium on the floor under the wheel at t = 0 (module
    /// docs): body and wheel at the floor height there, moving with the floor's vertical
    /// velocity, the strut internals at their static values.
    pub fn initial_state(&self) -> [f64; N] {
        let mut y = [0.0; N];
        let floor = self
            .road
            .at_time_on(0.0, self.start_branch_t_s(), self.speed_m_s);
        y[0] = floor.z_m;
        y[1] = floor.v_m_s;
        if let (FrameKind::TwoDof, [_, _, zw, vw, ..]) = (self.frame, y.as_mut_slice()) {
            *zw = floor.z_m;
            *vw = floor.v_m_s;
        }
        self.strut
            .init_internal(&mut y[self.off..self.off + self.n_int]);
        y
    }

    fn contact_raw(&self, floor: &WheelPath, zw: f64, vw: f64) -> (f64, f64) {
        let delta = self.static_penetration_m + floor.z_m - zw;
        let raw = self.k_t * delta + self.c_t * (floor.v_m_s - vw);
        (delta, raw)
    }

    /// Evaluate derivatives and all signals at (t, y), with the floor on the branch of the
    /// piece being integrated (the last [`OdeSystem::enter_piece`]; before any, the branch
    /// at `t`).
    #[inline]
    pub fn evaluate(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) -> Signals {
        self.evaluate_on(t, y, dy, self.branch_t_s.unwrap_or(t))
    }

    /// Evaluate derivatives and all signals at (t, y) with the floor on the branch that holds
    /// at `branch_t_s` (e.g. the middle of the integration step that `t` belongs to).
    #[inline]
    pub fn evaluate_on(&self, t: f64, y: &[f64; N], dy: &mut [f64; N], branch_t_s: f64) -> Signals {
        let floor = self.road.at_time_on(t, branch_t_s, self.speed_m_s);
        self.evaluate_under(floor, y, dy)
    }

    /// Evaluate derivatives and all signals at state `y` with the floor under the wheel
    /// given (height, vertical velocity and acceleration): the model as a function of its
    /// input, e.g. to linearise it ([`crate::linear`]).
    #[inline]
    pub fn evaluate_under(&self, floor: WheelPath, y: &[f64; N], dy: &mut [f64; N]) -> Signals {
        let mut s = Signals::default();
        self.evaluate_into(floor, y, dy, Some(&mut s));
        s
    }

    /// The derivatives alone at (t, y) on the floor branch in use: the integrator's
    /// right-hand side. The same body as [`Self::evaluate`], without the signals (the
    /// chamber pressure and the record), which are evaluated where they are recorded.
    #[inline]
    pub fn derivatives(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        let floor = self
            .road
            .at_time_on(t, self.branch_t_s.unwrap_or(t), self.speed_m_s);
        self.evaluate_into(floor, y, dy, None);
    }

    /// The one body of [`Self::evaluate_under`] and [`Self::derivatives`].
    #[inline(always)]
    fn evaluate_into(
        &self,
        floor: WheelPath,
        y: &[f64; N],
        dy: &mut [f64; N],
        signals: Option<&mut Signals>,
    ) {
        let (zb, vb) = (y[0], y[1]);
        let (zw, vw) = match self.frame {
            FrameKind::OneDof => (floor.z_m, floor.v_m_s),
            FrameKind::TwoDof => wheel_states(y),
        };
        let mr = self.mr;
        let motion = StrutMotion {
            stroke_m: mr * (zw - zb),
            stroke_rate_m_s: mr * (vw - vb),
        };
        let (off, n_int) = (self.off, self.n_int);
        let mut d_int = [0.0; MAX_INTERNAL];
        let sf = self
            .strut
            .evaluate(motion, &y[off..off + n_int], &mut d_int[..n_int]);
        let mi = mr * mr * sf.inertance_kg;
        // Load steps: the current sprung mass, and the weight the static preload does not carry.
        let m_b = self.m_b + self.extra_sprung_mass_kg;
        let f_load = -self.extra_sprung_mass_kg * self.gravity_m_s2;
        let (mut ab, mut aw, contact);
        match self.frame {
            FrameKind::OneDof => {
                aw = floor.a_m_s2;
                ab = (mr * sf.force_n + mi * aw + f_load) / (m_b + mi);
                contact = self.static_contact_n - f_load;
            }
            FrameKind::TwoDof => {
                let (delta, raw) = self.contact_raw(&floor, zw, vw);
                contact = if delta > 0.0 { raw.max(0.0) } else { 0.0 };
                let fc = contact - self.static_contact_n;
                let inv = 1.0 / self.m_u + 1.0 / m_b;
                let r = (fc / self.m_u - mr * sf.force_n * inv - f_load / m_b) / (1.0 + mi * inv);
                ab = (mr * sf.force_n + mi * r + f_load) / m_b;
                aw = (fc - mr * sf.force_n - mi * r) / self.m_u;
            }
        }
        let mut total = sf.force_n + sf.inertance_kg * mr * (aw - ab);
        let mut cavitating = false;
        if total < sf.min_force_n {
            cavitating = true;
            total = sf.min_force_n;
            ab = (mr * total + f_load) / m_b;
            if self.frame == FrameKind::TwoDof {
                aw = (contact - self.static_contact_n - mr * total) / self.m_u;
            }
        }
        let stroke_acc = mr * (aw - ab);
        dy[0] = vb;
        dy[1] = ab;
        if let (FrameKind::TwoDof, [_, _, dz, dv, ..]) = (self.frame, dy.as_mut_slice()) {
            *dz = vw;
            *dv = aw;
        }
        dy[off..off + n_int].copy_from_slice(&d_int[..n_int]);
        let Some(signals) = signals else {
            return;
        };
        let pressure = match sf.pressure_gauge_pa {
            Some(p) if sf.pressure_area_m2 > 0.0 => (p + sf.inertance_kg * stroke_acc
                / sf.pressure_area_m2)
                .max(sf.min_pressure_gauge_pa),
            Some(p) => p,
            None => f64::NAN,
        };
        *signals = Signals {
            floor,
            body: [zb, vb, ab],
            wheel: [zw, vw, aw],
            stroke: [motion.stroke_m, motion.stroke_rate_m_s, stroke_acc],
            strut_force_n: total,
            contact_force_n: contact,
            pressure_gauge_pa: pressure,
            gas_pressure_gauge_pa: sf.gas_pressure_gauge_pa.unwrap_or(f64::NAN),
            cavitating,
            end_stop: sf.end_stop,
            aux: sf.aux,
        };
    }

    /// Number of event functions: 2 for the 2-DOF contact plus the strut's.
    pub fn event_names(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        if self.frame == FrameKind::TwoDof {
            v.push("contact_penetration");
            v.push("contact_force");
        }
        let mut buf = [0.0; 4];
        let n = self.strut.events(StrutMotion::default(), &mut buf);
        for i in 0..n {
            v.push(match i {
                0 => "strut_top_out_stop",
                1 => "strut_bump_stop",
                _ => "strut_event",
            });
        }
        v
    }
}

/// `(z_w, v_w)` of a 2-DOF state (N ≥ 4 by construction; zeros otherwise, never a panic).
#[inline]
fn wheel_states<const N: usize>(y: &[f64; N]) -> (f64, f64) {
    match y.as_slice() {
        [_, _, z, v, ..] => (*z, *v),
        _ => (0.0, 0.0),
    }
}

impl<const N: usize> OdeSystem<N> for QuarterCar<'_, N> {
    fn rhs(&mut self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.derivatives(t, y, dydt);
    }
    fn enter_piece(&mut self, t_start: f64, t_end: f64) {
        self.branch_t_s = Some(0.5 * (t_start + t_end));
    }
    /// The feature cap on random and periodic floors everywhere, on the other floors on the
    /// pieces between the feature's first and last breakpoint; no cap elsewhere.
    fn piece_h_max_s(&self, t_start: f64, t_end: f64) -> f64 {
        let b = self.breakpoints_s();
        // 1e-12 s: a rounding margin on the piece ends, which are breakpoints or stop times.
        let in_feature = match (b.first(), b.last()) {
            (Some(&first), Some(&last)) => {
                last > first && t_start >= first - 1e-12 && t_end <= last + 1e-12
            }
            _ => false,
        };
        if self.road.cap_everywhere() || in_feature {
            self.feature_cap_s
        } else {
            f64::INFINITY
        }
    }
    fn event_count(&self) -> usize {
        let mut buf = [0.0; 4];
        let contact = if self.frame == FrameKind::TwoDof {
            2
        } else {
            0
        };
        contact + self.strut.events(StrutMotion::default(), &mut buf)
    }
    fn events(&mut self, t: f64, y: &[f64; N], g: &mut [f64]) {
        let mut k = 0;
        let floor = self
            .road
            .at_time_on(t, self.branch_t_s.unwrap_or(t), self.speed_m_s);
        let (zw, vw) = match self.frame {
            FrameKind::OneDof => (floor.z_m, floor.v_m_s),
            FrameKind::TwoDof => wheel_states(y),
        };
        if self.frame == FrameKind::TwoDof {
            let (delta, raw) = self.contact_raw(&floor, zw, vw);
            g[0] = delta;
            g[1] = raw;
            k = 2;
        }
        let motion = StrutMotion {
            stroke_m: self.mr * (zw - y[0]),
            stroke_rate_m_s: self.mr * (vw - y[1]),
        };
        self.strut.events(motion, &mut g[k..]);
    }
}
