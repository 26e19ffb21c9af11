//! The drop test: a mass dropped onto the strut on a rig; the stroke is a *result* of a
//! 1-DOF mass on the strut, not imposed (issue 14).
//!
//! ## What is simulated
//! The record has three phases, all on one clock from `t = 0`:
//!
//! 1. **Lift** (`0 ≤ t < LIFT_DURATION_S`): the record starts, like every bench programme,
//!    at rest at the static position with the load on the strut. The rig lifts the load
//!    off: the stroke is imposed, a cycloidal ramp (rate and acceleration zero at both ends)
//!    from 0 to the strut's **free stroke** `s_free < 0` — its full extension, where it
//!    carries nothing: `W + F(s_free, 0) = 0` with `W` the static preload
//!    (`sprung_mass_kg·g/motion_ratio`) and `F` the model's dynamic force. For the linear
//!    coil-over `s_free = −W/k`; for the oleo strut it is its top-out stop (the gas preload is
//!    held by the stop, a fraction of a millimetre past full extension). Why lift in the
//!    record: `sdu identify` starts the model's internal states at the static equilibrium;
//!    a record starting at full extension would start the fitted model's gas at the wrong
//!    pressure.
//! 2. **Free fall** (`LIFT_DURATION_S ≤ t < t_contact`): the mass, held `height_m` above the
//!    strut top, is released at `t = LIFT_DURATION_S` and falls for `√(2h/g)`. The strut
//!    stands at full extension with no load: `stroke_m = s_free`, `force_n = F(s_free, 0) = −W`
//!    (the load cell is tared at the static load, so an unloaded strut reads minus the static
//!    preload), the gas at its full-extension pressure.
//! 3. **Contact** (`t ≥ t_contact`): the mass lands at `√(2gh)` and rides on the strut:
//!    `(m + m_I)·s̈ = m·g − W − F(s, ṡ)` with `m_I` the strut's inertance (the oil column);
//!    the measured force `F + m_I·s̈` is clamped at the strut's lowest force, as the
//!    quarter-car frames do (then `m·s̈ = m·g − W − F_min`). Contact is unilateral: when the
//!    contact force `W + F + m_I·s̈` would pull, the mass flies free (`ẍ = g`) and the
//!    unloaded strut extends **quasi-statically** — massless, its inertance dropped
//!    (assumed), as fast as its damping lets it: `ṡ` solves `W + F(s, ṡ) = 0`, capped at
//!    `MAX_EXTENSION_RATE_M_S`, 0 once it is back at full extension. The mass lands again
//!    when it reaches the strut top. Each landing (the first one too) is a plastic impact
//!    with the oil inertance: `v⁺ = (m·v_mass + m_I·ṡ)/(m + m_I)` (momentum; the oil column
//!    is set moving at once).
//!
//! The strut's internal states (the oleo's gas pressure) integrate throughout with the
//! fixed-step RK4 of `sdu-ode`, as [`crate::twin`] does; contact and separation are located
//! to the step ([`MAX_STEP_S`]).
//!
//! The record has the columns and conventions of the other programmes: `stroke_m` from the
//! static position (+ compression), `force_n` relative to the static preload (+ pushing
//! apart, inertance included), `gas_pressure_gauge_pa`.

use crate::error::{ProgrammeError, bad};
use core::f64::consts::TAU;
use sdu_model::strut::{MAX_INTERNAL, Strut, StrutForce, StrutMotion};
use sdu_ode::{OdeSystem, Rk4};
use sdu_sim::concept::StrutModel;

/// Time the rig takes to lift the load off the strut, from the static position to full
/// extension \[s\] (assumed: 2 s, slow: the oleo's peak rate `2·|s_free|/T` ≈ 25 mm/s gives an
/// orifice force ≈ 0.4 kN, well clear of the rebound chamber's cavitation at ≈ −0.6 kN
/// below −W).
pub const LIFT_DURATION_S: f64 = 2.0;

/// Longest RK4 step of the drop \[s\] (assumed: 10 µs; the oleo's orifice nearly locks on
/// impact, the landing speed halves in ≈ 0.7 ms from a 20 mm drop: ≥ 70 steps).
pub const MAX_STEP_S: f64 = 1e-5;

/// Fastest extension of the unloaded strut in flight [m/s] (assumed: 10 m/s, a bound for an
/// undamped strut, which would spring back at once; a damped one is far slower).
pub const MAX_EXTENSION_RATE_M_S: f64 = 10.0;

/// Highest drop height \[m\] (assumed: 1 m, a drop tower's height; the landing speed
/// √(2·g·h) = 4.4 m/s is far beyond any floor step the AGV meets).
pub const MAX_HEIGHT_M: f64 = 1.0;

/// Heaviest drop mass \[kg\] (assumed: the whole 1000 kg AGV on one strut, the worst a rig
/// would test).
pub const MAX_MASS_KG: f64 = 1000.0;

/// Longest full extension searched from the static position \[m\] (assumed: 1 m, far past
/// any strut of this unit; a strut still carrying its load there is refused).
pub const MAX_FREE_EXTENSION_M: f64 = 1.0;

/// Rate at which the free stroke is searched, marching the strut out of the static
/// position [m/s] (assumed: 10 mm/s; only the internal states depend on the path, and the
/// oleo's polytropic gas state does not on the rate).
const SEARCH_RATE_M_S: f64 = 0.01;

/// A drop test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropTest {
    /// Free fall before contact \[m\] (0 ..= [`MAX_HEIGHT_M`]).
    pub height_m: f64,
    /// Dropped mass \[kg\]; `None`: the unit's sprung mass `unit.sprung_mass_kg`.
    pub mass_kg: Option<f64>,
    /// Record length after the release \[s\].
    pub duration_s: f64,
}

/// The name [`DropTest::check`] gives the height in its errors.
pub const HEIGHT: &str = "drop height [m]";
/// The name [`DropTest::check`] gives the mass in its errors.
pub const MASS: &str = "drop mass [kg]";

impl DropTest {
    /// Check the values (each error names the value and what is allowed).
    pub fn check(&self) -> Result<(), ProgrammeError> {
        let h = self.height_m;
        if !(h.is_finite() && (0.0..=MAX_HEIGHT_M).contains(&h)) {
            return Err(bad(
                HEIGHT,
                h,
                format!("must be 0 ..= {MAX_HEIGHT_M} m (a drop tower's height, assumed)"),
            ));
        }
        if let Some(m) = self.mass_kg
            && !(m.is_finite() && m > 0.0 && m <= MAX_MASS_KG)
        {
            return Err(bad(
                MASS,
                m,
                format!("must be above 0 and at most {MAX_MASS_KG} kg (the whole AGV)"),
            ));
        }
        let d = self.duration_s;
        if !(d.is_finite() && d > 0.0) {
            return Err(bad(
                "drop duration [s]",
                d,
                "must be a finite number above 0",
            ));
        }
        Ok(())
    }

    /// Release time \[s\] (the end of the lift).
    pub fn release_s(&self) -> f64 {
        LIFT_DURATION_S
    }

    /// Total record length \[s\]: the lift and the drop.
    pub fn total_duration_s(&self) -> f64 {
        LIFT_DURATION_S + self.duration_s
    }
}

/// A simulated drop: the true signals at the sample times and what happened.
#[derive(Clone, Debug, PartialEq)]
pub struct DropRun {
    /// Stroke from static \[m\] (+ compression).
    pub stroke_m: Vec<f64>,
    /// Measured force relative to the static preload \[N\].
    pub force_n: Vec<f64>,
    /// Gas pressure, gauge \[Pa\], where the model has one.
    pub gas_pressure_gauge_pa: Option<Vec<f64>>,
    /// Full extension: the unloaded strut's stroke from static \[m\] (< 0).
    pub free_stroke_m: f64,
    /// Dropped mass \[kg\].
    pub mass_kg: f64,
    /// First contact \[s\].
    pub contact_s: f64,
    /// Landing speed [m/s], `√(2·g·h)`.
    pub landing_speed_m_s: f64,
    /// Largest stroke after contact \[m\], tracked on every integration step (the full
    /// extension when the record ends before contact).
    pub peak_stroke_m: f64,
    /// Time of the largest stroke \[s\].
    pub peak_s: f64,
    /// How often the mass left the strut.
    pub separations: usize,
}

/// Why a drop could not be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DropError {
    /// A value of the test.
    #[error("{0}")]
    Programme(ProgrammeError),
    /// The strut never unloads within [`MAX_FREE_EXTENSION_M`].
    #[error(
        "the strut still carries its static load {max_m} m extended from static: it has no full extension to drop onto"
    )]
    NoFreeLength {
        /// The extension searched \[m\].
        max_m: f64,
    },
    /// The sample times are not strictly increasing.
    #[error("sample times must be strictly increasing (sample {index})")]
    Times {
        /// Index of the offending sample.
        index: usize,
    },
    /// The model gave a non-finite force or state.
    #[error("the model's force or state became non-finite at t = {t_s} s")]
    NonFinite {
        /// Time \[s\].
        t_s: f64,
    },
}

// The variants above carry their cause in the message (`{0}`), not as a `source`: a chain
// printed in full (`{:#}`) would say it twice.
impl From<ProgrammeError> for DropError {
    fn from(e: ProgrammeError) -> Self {
        Self::Programme(e)
    }
}

const N: usize = MAX_INTERNAL + 4;
const S: usize = 0;
const V: usize = 1;
const X_MASS: usize = 2;
const U_MASS: usize = 3;
const INT: usize = 4;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    /// The stroke imposed: the cycloidal lift from 0 to `free_m` over `LIFT_DURATION_S`.
    Lift { free_m: f64 },
    /// At rest at full extension (the mass falling above it).
    Rest { free_m: f64 },
    /// The mass on the strut.
    Contact,
    /// The mass in the air, the unloaded strut extending.
    Flight,
}

/// The cycloidal lift: stroke, rate, acceleration at `t`.
fn lift(free_m: f64, t: f64) -> (f64, f64, f64) {
    let tt = LIFT_DURATION_S;
    let tau = t.clamp(0.0, tt);
    let x = TAU * tau / tt;
    (
        free_m * (tau / tt - x.sin() / TAU),
        free_m / tt * (1.0 - x.cos()),
        free_m / tt * TAU / tt * x.sin(),
    )
}

struct Sys<'a> {
    model: &'a StrutModel,
    n_int: usize,
    mass_kg: f64,
    g: f64,
    preload_n: f64,
    mode: Mode,
    scratch: [f64; MAX_INTERNAL],
}

/// One evaluation of the state: what the bench measures and the stroke's derivatives.
struct Eval {
    f: StrutForce,
    rate_m_s: f64,
    acc_m_s2: f64,
    /// Measured force relative to the static preload \[N\].
    measured_n: f64,
}

impl Sys<'_> {
    fn force(&mut self, s: f64, rate: f64, y: &[f64; N]) -> StrutForce {
        let n = self.n_int;
        self.model.evaluate(
            StrutMotion {
                stroke_m: s,
                stroke_rate_m_s: rate,
            },
            &y[INT..INT + n],
            &mut self.scratch[..n],
        )
    }

    /// The unloaded strut's extension rate at `s` (see the module docs).
    fn flight_rate(&mut self, s: f64, y: &[f64; N]) -> f64 {
        let w = self.preload_n;
        if w + self.force(s, 0.0, y).force_n <= 0.0 {
            return 0.0;
        }
        if w + self.force(s, -MAX_EXTENSION_RATE_M_S, y).force_n >= 0.0 {
            return -MAX_EXTENSION_RATE_M_S;
        }
        let (mut lo, mut hi) = (-MAX_EXTENSION_RATE_M_S, 0.0);
        // 60 halvings of 10 m/s: below 10⁻¹⁷ m/s, past f64's resolution of the bracket.
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if w + self.force(s, mid, y).force_n > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Evaluate at time `t` and state `y`; the internal derivatives are left in `scratch`.
    fn eval(&mut self, t: f64, y: &[f64; N]) -> Eval {
        match self.mode {
            Mode::Lift { free_m } => {
                let (s, v, a) = lift(free_m, t);
                let f = self.force(s, v, y);
                Eval {
                    measured_n: (f.force_n + f.inertance_kg * a).max(f.min_force_n),
                    f,
                    rate_m_s: v,
                    acc_m_s2: a,
                }
            }
            Mode::Rest { free_m } => {
                let f = self.force(free_m, 0.0, y);
                Eval {
                    measured_n: f.force_n.max(f.min_force_n),
                    f,
                    rate_m_s: 0.0,
                    acc_m_s2: 0.0,
                }
            }
            Mode::Contact => {
                let f = self.force(y[S], y[V], y);
                let (m, drive) = (self.mass_kg, self.mass_kg * self.g - self.preload_n);
                let acc = (drive - f.force_n) / (m + f.inertance_kg);
                let measured = f.force_n + f.inertance_kg * acc;
                let (acc, measured) = if measured < f.min_force_n {
                    ((drive - f.min_force_n) / m, f.min_force_n)
                } else {
                    (acc, measured)
                };
                Eval {
                    f,
                    rate_m_s: y[V],
                    acc_m_s2: acc,
                    measured_n: measured,
                }
            }
            Mode::Flight => {
                let rate = self.flight_rate(y[S], y);
                let f = self.force(y[S], rate, y);
                Eval {
                    measured_n: f.force_n,
                    f,
                    rate_m_s: rate,
                    acc_m_s2: 0.0,
                }
            }
        }
    }
}

impl OdeSystem<N> for Sys<'_> {
    fn rhs(&mut self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        let e = self.eval(t, y);
        *dydt = [0.0; N];
        dydt[INT..INT + self.n_int].copy_from_slice(&self.scratch[..self.n_int]);
        match self.mode {
            Mode::Lift { .. } | Mode::Rest { .. } => {}
            Mode::Contact => {
                dydt[S] = y[V];
                dydt[V] = e.acc_m_s2;
            }
            Mode::Flight => {
                dydt[S] = e.rate_m_s;
                dydt[X_MASS] = y[U_MASS];
                dydt[U_MASS] = self.g;
            }
        }
    }
}

/// The free stroke (full extension) of the strut under its static preload: march out of
/// the static position at [`SEARCH_RATE_M_S`], the internal states integrating, until
/// `W + F(s, 0) ≤ 0`, then bisect inside the last step.
fn free_stroke(sys: &mut Sys<'_>, y0: &[f64; N]) -> Result<f64, DropError> {
    struct March<'a, 'b> {
        sys: &'a mut Sys<'b>,
    }
    impl OdeSystem<N> for March<'_, '_> {
        fn rhs(&mut self, _t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
            let n = self.sys.n_int;
            self.sys.force(y[S], -SEARCH_RATE_M_S, y);
            *dydt = [0.0; N];
            dydt[S] = -SEARCH_RATE_M_S;
            dydt[INT..INT + n].copy_from_slice(&self.sys.scratch[..n]);
        }
    }
    let h = 1e-4; // 1 µm of stroke per step at 10 mm/s: the bisection refines inside it
    let w = sys.preload_n;
    let mut rk = Rk4::<N>::new();
    let mut y = *y0;
    let steps = (MAX_FREE_EXTENSION_M / (SEARCH_RATE_M_S * h)).ceil();
    // `steps` is a whole number (10⁶).
    for _ in 0..steps as u64 {
        let prev = y;
        rk.step(&mut March { sys }, 0.0, &mut y, h);
        if !y.iter().all(|v| v.is_finite()) {
            return Err(DropError::NonFinite { t_s: 0.0 });
        }
        if w + sys.force(y[S], 0.0, &y).force_n <= 0.0 {
            let (mut lo, mut hi) = (0.0, h);
            // 50 halvings of the 1 µm step: 10⁻²¹ m, below f64's resolution of the stroke.
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                let mut z = prev;
                rk.step(&mut March { sys }, 0.0, &mut z, mid);
                if w + sys.force(z[S], 0.0, &z).force_n <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Ok(prev[S] - SEARCH_RATE_M_S * hi);
        }
    }
    Err(DropError::NoFreeLength {
        max_m: MAX_FREE_EXTENSION_M,
    })
}

/// Simulate the drop `test` of `model` (built for a unit with static preload `preload_n`
/// \[N\] and gravity `gravity_m_s2`), sampled at `times_s` (strictly increasing from 0);
/// `mass_kg` is the dropped mass (the default filled in by the caller).
pub fn simulate(
    model: &StrutModel,
    preload_n: f64,
    gravity_m_s2: f64,
    mass_kg: f64,
    test: &DropTest,
    times_s: &[f64],
) -> Result<DropRun, DropError> {
    test.check()?;
    let n_int = model.internal_len().min(MAX_INTERNAL);
    let mut y = [0.0; N];
    model.init_internal(&mut y[INT..INT + n_int]);
    let mut sys = Sys {
        model,
        n_int,
        mass_kg,
        g: gravity_m_s2,
        preload_n,
        mode: Mode::Contact,
        scratch: [0.0; MAX_INTERNAL],
    };
    let free_m = free_stroke(&mut sys, &y)?;
    let release = test.release_s();
    let fall = (2.0 * test.height_m / gravity_m_s2).sqrt();
    let contact_s = release + fall;
    let landing = (2.0 * gravity_m_s2 * test.height_m).sqrt();
    let mut run = DropRun {
        stroke_m: Vec::with_capacity(times_s.len()),
        force_n: Vec::with_capacity(times_s.len()),
        gas_pressure_gauge_pa: None,
        free_stroke_m: free_m,
        mass_kg,
        contact_s,
        landing_speed_m_s: landing,
        peak_stroke_m: free_m,
        peak_s: contact_s,
        separations: 0,
    };
    let mut gas = Vec::with_capacity(times_s.len());
    let mut has_gas = false;
    let mut rk = Rk4::<N>::new();
    let mut t = 0.0;
    sys.mode = Mode::Lift { free_m };
    for (i, &ts) in times_s.iter().enumerate() {
        if i > 0 && ts.partial_cmp(&times_s[i - 1]) != Some(core::cmp::Ordering::Greater) {
            return Err(DropError::Times { index: i });
        }
        while t < ts {
            // The next phase boundary, if it falls before the sample.
            let boundary = match sys.mode {
                Mode::Lift { .. } => release,
                Mode::Rest { .. } => contact_s,
                Mode::Contact | Mode::Flight => f64::INFINITY,
            };
            let end = ts.min(boundary);
            if end > t {
                let steps = ((end - t) / MAX_STEP_S).ceil().max(1.0);
                let h = (end - t) / steps;
                // `steps` is a whole number ≥ 1.
                for k in 0..steps as u64 {
                    let t0 = t + h * k as f64;
                    rk.step(&mut sys, t0, &mut y, h);
                    after_step(&mut sys, &mut y, t0 + h, &mut run);
                }
            }
            t = end;
            if t >= boundary {
                sys.mode = match sys.mode {
                    Mode::Lift { .. } => {
                        if fall > 0.0 {
                            Mode::Rest { free_m }
                        } else {
                            land(&mut sys, &mut y, free_m, landing)
                        }
                    }
                    Mode::Rest { .. } => land(&mut sys, &mut y, free_m, landing),
                    m => m,
                };
            }
        }
        let e = sys.eval(ts, &y);
        let s = match sys.mode {
            Mode::Lift { free_m } => lift(free_m, ts).0,
            Mode::Rest { free_m } => free_m,
            Mode::Contact | Mode::Flight => y[S],
        };
        if !(e.measured_n.is_finite() && s.is_finite() && y.iter().all(|v| v.is_finite())) {
            return Err(DropError::NonFinite { t_s: ts });
        }
        run.stroke_m.push(s);
        run.force_n.push(e.measured_n);
        if let Some(p) = e.f.gas_pressure_gauge_pa {
            has_gas = true;
            gas.push(p);
        }
    }
    if has_gas {
        run.gas_pressure_gauge_pa = Some(gas);
    }
    Ok(run)
}

/// The mass lands on the strut top at `free_m` (or wherever the strut is, in flight):
/// a plastic impact with the oil inertance.
fn land(sys: &mut Sys<'_>, y: &mut [f64; N], free_m: f64, speed_m_s: f64) -> Mode {
    let m = sys.mass_kg;
    let m_i = sys.force(free_m, 0.0, y).inertance_kg;
    y[S] = free_m;
    y[V] = m * speed_m_s / (m + m_i);
    Mode::Contact
}

/// Mode switches after a step: separation, landing again; the peak stroke.
fn after_step(sys: &mut Sys<'_>, y: &mut [f64; N], t: f64, run: &mut DropRun) {
    match sys.mode {
        Mode::Contact => {
            if y[S] > run.peak_stroke_m {
                run.peak_stroke_m = y[S];
                run.peak_s = t;
            }
            let e = sys.eval(t, y);
            if sys.preload_n + e.measured_n < 0.0 {
                sys.mode = Mode::Flight;
                run.separations += 1;
                y[X_MASS] = y[S];
                y[U_MASS] = y[V];
                y[V] = sys.flight_rate(y[S], y);
            }
        }
        Mode::Flight => {
            y[V] = sys.flight_rate(y[S], y);
            if y[X_MASS] >= y[S] {
                let (m, m_i) = (sys.mass_kg, sys.force(y[S], y[V], y).inertance_kg);
                let v = (m * y[U_MASS] + m_i * y[V]) / (m + m_i);
                y[S] = y[X_MASS];
                y[V] = v;
                sys.mode = Mode::Contact;
            }
        }
        Mode::Lift { .. } | Mode::Rest { .. } => {}
    }
}
