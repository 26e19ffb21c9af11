//! `sdu-ode`: allocation-free ODE integrators for fixed-size states.
//!
//! This crate provides two adaptive explicit Runge–Kutta integrators of Dormand & Prince with
//! dense output and event location, [`Dopri5`] (order 5(4)) and [`Dop853`] (order 8(5,3)),
//! and a classical fixed-step Runge–Kutta 4 integrator ([`Rk4`]) for fixed-rate
//! co-simulation. States are `[f64; N]` with a const generic `N`; every workspace array lives
//! inline in the solver struct, so no step allocates, and the crate is `#![no_std]` without
//! the `alloc` crate.
//!
//! # Choosing a method
//!
//! [`Dopri5`] and [`Dop853`] are one type, [`Integrator`], with their own stepper: the same
//! calls (`new`, `solve`, `solve_piecewise`, `step_fixed`, options, stats, [`DenseStep`],
//! events), so a caller switches by changing the type, or at run time with [`Solver`] and
//! its [`Method`] (the choice a configuration or a `--method` flag names).
//!
//! * **[`Dop853`]** for tight tolerances (`rtol` ≲ 1e-8) on smooth problems: with its 8th-order
//!   solution it takes far fewer, longer steps. On the damped oscillator of the tests
//!   (ζ = 0.1, 1.5 Hz, 3 s) at `rtol = 1e-10` it needs 1 434 RHS evaluations against DOPRI5's
//!   5 534 (1 152 with its dense output off), for the same error (~1e-10).
//! * **[`Dopri5`]** for moderate tolerances (`rtol` ≳ 1e-6), and for problems with frequent
//!   discontinuities (road profiles with kinks, contact, friction) or frequent events: every
//!   discontinuity or restart cuts a step short or forces rejections, and DOPRI5's steps are
//!   cheap (6 evaluations against DOP853's 12, plus 3 for its dense output), so it loses less
//!   to each one. The same oscillator driven by a square wave that switches every 25 ms (not
//!   flagged as events) costs DOP853 about twice the evaluations of DOPRI5 at every tolerance
//!   from 1e-3 to 1e-10. Where stability rather than accuracy limits the step (stiff-ish
//!   problems at loose tolerances), DOP853's larger stability region is paid for by twice the
//!   evaluations per step and it gains nothing. At `rtol = 1e-6` on the smooth oscillator
//!   DOP853 still needs fewer evaluations (497 against 962), but its error (1.1e-6) is larger
//!   than DOPRI5's (1.7e-7): neither controller guarantees the global error, and DOP853's
//!   estimate is the less conservative one.
//!
//! # Example
//!
//! ```
//! use sdu_ode::{Control, Dop853, Dopri5, Dopri5Options, OdeSystem, StopReason};
//!
//! /// Falling mass, y = [height, velocity]; event when it reaches the ground.
//! struct Drop;
//! impl OdeSystem<2> for Drop {
//!     fn rhs(&mut self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
//!         *dydt = [y[1], -9.81];
//!     }
//!     fn event_count(&self) -> usize {
//!         1
//!     }
//!     fn events(&mut self, _t: f64, y: &[f64; 2], g: &mut [f64]) {
//!         g[0] = y[0];
//!     }
//! }
//!
//! let mut solver = Dopri5::<2>::new(Dopri5Options::default());
//! let sol = solver.solve(&mut Drop, 0.0, &[10.0, 0.0], 5.0, |_step| Control::Continue)?;
//! assert_eq!(sol.reason, StopReason::Event { index: 0, rising: false });
//! assert!((sol.t - (2.0 * 10.0 / 9.81_f64).sqrt()).abs() < 1e-9);
//!
//! // The same with the 8th-order method: only the type changes.
//! let mut solver = Dop853::<2>::new(Dopri5Options::default());
//! let sol = solver.solve(&mut Drop, 0.0, &[10.0, 0.0], 5.0, |_step| Control::Continue)?;
//! assert_eq!(sol.reason, StopReason::Event { index: 0, rising: false });
//! assert!((sol.t - (2.0 * 10.0 / 9.81_f64).sqrt()).abs() < 1e-9);
//! # Ok::<(), sdu_ode::OdeError>(())
//! ```
//!
//! # Why it is hand-written
//!
//! No crate on crates.io offers the combination this project needs: DOPRI5/DOP853 *and* dense
//! output *and* event location *and* `no_std` *and* no allocation per step. The closest candidate,
//! `differential-equations` 0.7, is `std`-only (it stores states in heap vectors) and has broken
//! its API between minor releases. The algorithm is small and well documented, so a focused
//! implementation of a few hundred lines is the lower-risk choice.
//!
//! # Algorithm: DOPRI5
//!
//! [`Dopri5`] is the explicit Runge–Kutta pair of Dormand & Prince (1980), as implemented in
//! Hairer & Wanner's `DOPRI5` code (*Solving Ordinary Differential Equations I*, §II.4–II.6):
//! seven stages, the 5th-order solution is propagated (local extrapolation) and the embedded
//! 4th-order solution only estimates the error. The last stage is evaluated at the new point,
//! so it is reused as the first stage of the next step (FSAL): an accepted step costs six
//! right-hand-side evaluations. The dense output is the 4th-order continuous extension of
//! Dormand & Prince (Hairer's `CONTD5`), which costs no extra evaluations.
//!
//! ## Error norm
//!
//! With `err_i = h Σ_j e_j k_j,i` the difference between the 5th- and 4th-order solutions,
//!
//! ```text
//! err = sqrt( (1/N) Σ_i ( err_i / (atol + rtol · max(|y_i|, |y_new_i|)) )² )
//! ```
//!
//! and a step is accepted when `err <= 1`.
//!
//! ## Step-size control
//!
//! The controller is Hairer's PI (Lund-stabilised) controller with `beta = 0.04`:
//! `fac = err^(0.2 - 0.75·beta) / err_old^beta`, `h_new = h · 0.9 / fac` with the factor
//! `h_new / h` limited to `[0.2, 10]` (safety 0.9, facmin 0.2, facmax 10), where `err_old` is
//! the error of the previous accepted step (at least `1e-4`). After a rejection the step is
//! shrunk with the plain I-controller (`h · max(0.2, 0.9 · err^-0.17)`), and the first step
//! accepted after a rejection is not allowed to increase the step size. Steps never exceed
//! [`Dopri5Options::h_max_s`]. When the end point is within `1.01·h` the step is stretched or
//! shortened to land on `t_end` exactly (the landing step never exceeds `h_max_s`).
//!
//! The initial step, unless given, is chosen by Hairer's algorithm (`HINIT`): a first guess
//! `0.01·‖y0‖/‖f0‖`, one explicit Euler step to estimate the second derivative, and the
//! step for which the leading error term of order 5 is about `0.01` (this costs one extra RHS
//! evaluation). Norms are the same weighted RMS norm as above.
//!
//! # Algorithm: DOP853
//!
//! [`Dop853`] is the explicit Runge–Kutta method of order 8 of Dormand & Prince (1981) with
//! the error estimators of orders 5 and 3 and the 7th-order dense output, as implemented in
//! Hairer's `DOP853` (*Solving Ordinary Differential Equations I*, 2nd ed., §II.10; the
//! coefficients are those of `dop853.f`, see the source of the `dop853` module). Twelve stages
//! give the 8th-order solution, which is propagated; the stage `f(t_new, y_new)` is evaluated
//! after the step is accepted and reused as the first stage of the next step (FSAL). An
//! accepted step costs 12 RHS evaluations, a rejected one 11. The 7th-order dense output
//! (Hairer's `CONTD8`) needs three more stages per accepted step; [`Dop853::set_dense_output`]
//! switches them off for observers that do not interpolate (then [`DenseStep::eval`] gives
//! the cubic Hermite interpolant of the step, and a step with an event sign change still gets
//! the 7th-order dense output for the root finder).
//!
//! ## Error norm
//!
//! With `err5_i` the difference between the 8th- and the embedded 5th-order solutions and
//! `err3_i` the one between the 8th- and the embedded 3rd-order solutions, each weighted
//! as above, `sk_i = atol + rtol · max(|y_i|, |y_new_i|)`, and `E5`, `E3` their RMS norms,
//!
//! ```text
//! err = E5² / sqrt(E5² + 0.01 · E3²)
//! ```
//!
//! (`dop853.f`'s formula `|h|·Σ(e5_i/sk_i)² / sqrt(N·Σ((e5_i/sk_i)² + 0.01·(e3_i/sk_i)²))`
//! with `e_i = err_i / h`). While `E3` dominates it behaves like `10·E5²/E3 = O(h^8)`, which
//! is why the controller uses the exponent 1/8; a step is accepted when `err <= 1`.
//!
//! ## Step-size control
//!
//! The same controller as for DOPRI5, with `dop853.f`'s defaults: exponent `1/8 - 0.2·beta`
//! with `beta = 0` (no Lund stabilisation, i.e. a plain I-controller),
//! `h_new = h · 0.9 / err^(1/8)` with the factor `h_new / h` limited to `[0.333, 6]` (safety
//! 0.9, facmin 0.333, facmax 6); after a rejection `h · max(0.333, 0.9 · err^(-1/8))`, and the
//! first step accepted after a rejection does not increase the step. `h_max_s`, the landing on
//! `t_end` and the initial step (Hairer's `HINIT` with the leading error term of order 8, one
//! extra RHS evaluation) are as for DOPRI5.
//!
//! # Guards (both methods)
//!
//! * **Step-size underflow**: if the controller asks for a step smaller than
//!   [`Dopri5Options::h_min_s`] (other than the final step that lands on `t_end`), or a step
//!   too small to change `t` in floating point, `solve` returns
//!   [`OdeError::StepSizeUnderflow`].
//! * **Step count**: more than [`Dopri5Options::max_steps`] attempted steps (accepted plus
//!   rejected) in one call of `solve` give [`OdeError::TooManySteps`].
//! * **Non-finite values**: a NaN or infinity in `y0` or in `f(t0, y0)` gives
//!   [`OdeError::NonFinite`] at once. Inside a step, a non-finite stage or error estimate
//!   first rejects the step and retries with a ten times smaller step (an overflow caused by a
//!   too-large trial step is thus recovered); after [`MAX_NONFINITE_RETRIES`] consecutive
//!   non-finite attempts, or when the retried step would fall below `h_min_s`, `solve`
//!   returns [`OdeError::NonFinite`]. A non-finite event function value is also `NonFinite`.
//!
//! # Events (both methods)
//!
//! A system may define up to [`MAX_EVENTS`] event functions `g_i(t, y)`. After each accepted
//! step the sign of each `g_i` at the step end is compared with its last nonzero sign; a change
//! is located by the Illinois variant of regula falsi (with bisection fall-back) on
//! `g_i(t, dense(t))` until the bracket is narrower than [`Dopri5Options::event_tol_s`].
//! All events are terminal: `solve` returns at the earliest located event, with the state at
//! the far end of the final bracket, i.e. slightly *after* the root, where the sign has already
//! changed, so that calling `solve` again from the returned state does not find the same root.
//! An event function that is exactly zero at `t0` is not reported there: its sign is taken from
//! its first nonzero value. Two sign changes of the same `g_i` within one step cancel and are
//! not seen; use `h_max_s` to bound the step where that matters.
//!
//! # Breakpoints (both methods)
//!
//! Where the right-hand side (or one of its low derivatives) jumps at known times — a floor
//! profile's edges under a wheel at constant speed, a switched input — `solve_piecewise`
//! ([`Dopri5::solve_piecewise`], [`Dop853::solve_piecewise`]) integrates piece by piece: the
//! step before a breakpoint is cut to land on it exactly and the integration restarts there
//! (`f` evaluated afresh, the controller's last proposal as the first step), so no step
//! straddles a discontinuity. Before each piece the system's [`OdeSystem::enter_piece`] lets
//! it select the branch of its forcing that holds on the piece (so the stages at the piece's
//! ends see one-sided values) and [`OdeSystem::piece_h_max_s`] caps the piece's steps. A step
//! that straddles a jump is otherwise rejected and shrunk until the jump's error passes the
//! test: more work, and a dense output that cannot follow the kink (the `breakpoints` test
//! measures both).
#![cfg_attr(not(feature = "std"), no_std)]
// The numerical kernels index several arrays with one index; iterator chains would obscure them.
#![allow(clippy::needless_range_loop)]

mod dop853;
mod dopri5;
mod driver;
mod integrator;
// The elementary functions, std or libm (one copy for the model and the integrators).
use sdu_math as math;
mod rk4;
mod solver;

pub use dop853::Dop853;
pub use dopri5::Dopri5;
pub use integrator::Integrator;
pub use rk4::Rk4;
pub use solver::{Method, Solver, UnknownMethod};

/// Maximum number of event functions a system may define.
pub const MAX_EVENTS: usize = 8;

/// Consecutive non-finite step attempts tolerated (each retried with a ten times smaller step)
/// before [`Dopri5::solve`] or [`Dop853::solve`] gives up with [`OdeError::NonFinite`].
pub const MAX_NONFINITE_RETRIES: u32 = 8;

/// A system dy/dt = f(t, y) with optional event functions g_i(t, y) whose sign changes are located.
pub trait OdeSystem<const N: usize> {
    /// Evaluate the right-hand side: write f(t, y) into `dydt`.
    fn rhs(&mut self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);
    /// Number of event functions, at most MAX_EVENTS (8). Default 0.
    fn event_count(&self) -> usize {
        0
    }
    /// Write g_i(t, y) into g[..event_count()]. Default: nothing.
    fn events(&mut self, _t: f64, _y: &[f64; N], _g: &mut [f64]) {}
    /// Called by the piecewise drivers ([`Dopri5::solve_piecewise`],
    /// [`Dop853::solve_piecewise`]) before they integrate the piece `[t_start, t_end]` between
    /// two breakpoints. A system whose forcing is discontinuous at the breakpoints selects here
    /// the branch that holds on this piece, so that every stage of the piece, those at its
    /// two ends included, sees the one-sided values of the piece (the branch extended
    /// smoothly up to the end points). Default: nothing.
    fn enter_piece(&mut self, _t_start: f64, _t_end: f64) {}
    /// A step-size cap for the piece `[t_start, t_end]` \[s\] (the smaller of it and
    /// [`Dopri5Options::h_max_s`] holds on the piece), e.g. to resolve a short feature of the
    /// forcing. Default: `f64::INFINITY` (no cap of its own).
    fn piece_h_max_s(&self, _t_start: f64, _t_end: f64) -> f64 {
        f64::INFINITY
    }
}

/// Scalar error tolerances: component `i` is weighted by `atol + rtol·|y_i|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance (must be `>= 0` and finite).
    pub rtol: f64,
    /// Absolute tolerance (must be `> 0` and finite).
    pub atol: f64,
}

/// Options of the [`Dopri5`] and [`Dop853`] integrators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5Options {
    /// Error tolerances.
    pub tol: Tolerances,
    /// Initial step size in seconds; `None` selects it automatically (Hairer's algorithm).
    pub h_initial_s: Option<f64>,
    /// Upper bound on the step size in seconds (`f64::INFINITY` for none). Use it to make sure
    /// short features of the forcing (e.g. road bumps) are not stepped over.
    pub h_max_s: f64,
    /// Smallest admissible step size; a smaller one gives [`OdeError::StepSizeUnderflow`].
    pub h_min_s: f64,
    /// Maximum number of attempted steps per call of `solve`.
    pub max_steps: u64,
    /// Width of the final bracket of a located event, in seconds.
    pub event_tol_s: f64,
}

/// Options of the [`Dop853`] integrator: the same as those of [`Dopri5`].
pub type Dop853Options = Dopri5Options;

impl Default for Dopri5Options {
    /// `rtol = 1e-6`, `atol = 1e-9`, no step cap, `h_min = 1e-14`, `max_steps = 10_000_000`,
    /// `event_tol = 1e-12`, automatic initial step.
    fn default() -> Self {
        Self {
            tol: Tolerances {
                rtol: 1e-6,
                atol: 1e-9,
            },
            h_initial_s: None,
            h_max_s: f64::INFINITY,
            h_min_s: 1e-14,
            max_steps: 10_000_000,
            event_tol_s: 1e-12,
        }
    }
}

impl Dopri5Options {
    /// Check the options; `Err(OdeError::InvalidOptions)` if any is out of range or NaN.
    pub fn validate(&self) -> Result<(), OdeError> {
        let Tolerances { rtol, atol } = self.tol;
        let ok = rtol.is_finite()
            && rtol >= 0.0
            && atol.is_finite()
            && atol > 0.0
            && self.h_max_s > 0.0 // excludes NaN; +inf allowed
            && self.h_min_s.is_finite()
            && self.h_min_s >= 0.0
            && self.h_min_s <= self.h_max_s
            && self.max_steps > 0
            && self.event_tol_s.is_finite()
            && self.event_tol_s > 0.0
            && self.h_initial_s.is_none_or(|h| h.is_finite() && h > 0.0);
        if ok {
            Ok(())
        } else {
            Err(OdeError::InvalidOptions)
        }
    }
}

/// Dense output over the last accepted step [t_old, t_new]: the continuous extension of the
/// method that took the step.
///
/// * [`Dopri5`]: Dormand–Prince 4th-order continuous extension (Hairer's `CONTD5`), no extra
///   RHS evaluations; [`order`](Self::order) is 4.
/// * [`Dop853`]: Dormand–Prince 7th-order continuous extension (Hairer's `CONTD8`), three
///   extra RHS evaluations per step; [`order`](Self::order) is 7. When the solver's dense
///   output is switched off ([`Dop853::set_dense_output`]) and no event was located in the
///   step, the polynomial is the cubic Hermite interpolant of the step's end values and
///   derivatives instead ([`order`](Self::order) 3).
///
/// When an event was located inside the step, [`t_end`](Self::t_end) is the event time and
/// [`y_end`](Self::y_end) the state there.
#[derive(Clone, Copy, Debug)]
pub struct DenseStep<'a, const N: usize> {
    t_old: f64,
    h: f64,
    t_end: f64,
    rcont: Rcont<'a, N>,
    y_end: &'a [f64; N],
}

/// Coefficients of a dense-output polynomial, by method.
#[derive(Clone, Copy, Debug)]
enum Rcont<'a, const N: usize> {
    /// DOPRI5's 4th-order extension (`CONTD5` layout).
    Dopri5(&'a [[f64; N]; 5]),
    /// DOP853's 7th-order extension (`CONTD8` layout).
    Dop853(&'a [[f64; N]; 8]),
    /// The first four `CONTD8` arrays only: the cubic Hermite interpolant.
    Hermite3(&'a [[f64; N]; 8]),
}

impl<const N: usize> DenseStep<'_, N> {
    /// Start of the step.
    pub fn t_start(&self) -> f64 {
        self.t_old
    }

    /// End of the step (or the event time, when the step was truncated at an event).
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// Interpolate the solution at `t`, which should lie within `[t_start, t_end]`
    /// (outside it the polynomial is extrapolated, without any guarantee of accuracy).
    pub fn eval(&self, t: f64, out: &mut [f64; N]) {
        let theta = (t - self.t_old) / self.h;
        let theta1 = 1.0 - theta;
        match self.rcont {
            Rcont::Dopri5([r0, r1, r2, r3, r4]) => {
                for i in 0..N {
                    out[i] = r0[i]
                        + theta * (r1[i] + theta1 * (r2[i] + theta * (r3[i] + theta1 * r4[i])));
                }
            }
            Rcont::Dop853([r0, r1, r2, r3, r4, r5, r6, r7]) => {
                for i in 0..N {
                    let conpar = r4[i] + theta * (r5[i] + theta1 * (r6[i] + theta * r7[i]));
                    out[i] = r0[i]
                        + theta * (r1[i] + theta1 * (r2[i] + theta * (r3[i] + theta1 * conpar)));
                }
            }
            Rcont::Hermite3([r0, r1, r2, r3, ..]) => {
                for i in 0..N {
                    out[i] = r0[i] + theta * (r1[i] + theta1 * (r2[i] + theta * r3[i]));
                }
            }
        }
    }

    /// The state at [`t_end`](Self::t_end).
    pub fn y_end(&self) -> &[f64; N] {
        self.y_end
    }

    /// Order of the interpolant: 4 for [`Dopri5`], 7 for [`Dop853`] (3 for its cubic Hermite
    /// fall-back when dense output is off). The interpolation error inside a step is
    /// `O(h^(order + 1))`.
    pub fn order(&self) -> u32 {
        match self.rcont {
            Rcont::Dopri5(_) => 4,
            Rcont::Dop853(_) => 7,
            Rcont::Hermite3(_) => 3,
        }
    }
}

/// What the observer asks after each accepted step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Keep integrating.
    Continue,
    /// Return from `solve` now with [`StopReason::ObserverStop`].
    Stop,
}

/// Why `solve` returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StopReason {
    /// `t_end` was reached.
    ReachedEnd,
    /// A sign change of event `index` was located at `t` (solution state is at the event).
    Event {
        /// Index of the event function.
        index: usize,
        /// `true` when g went from negative to positive.
        rising: bool,
    },
    /// The observer returned [`Control::Stop`].
    ObserverStop,
}

/// Result of a successful [`Dopri5::solve`] or [`Dop853::solve`].
#[derive(Clone, Copy, Debug)]
pub struct Solution<const N: usize> {
    /// Time reached.
    pub t: f64,
    /// State at `t`.
    pub y: [f64; N],
    /// Why the integration stopped.
    pub reason: StopReason,
    /// Work counters of this call.
    pub stats: Stats,
}

/// Work counters of one call of [`Dopri5::solve`] or [`Dop853::solve`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations (event function evaluations are not counted).
    pub rhs_evals: u64,
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps (error too large or non-finite values).
    pub rejected: u64,
}

/// Failure of an integration.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// The step size fell below `h_min_s` (or below floating-point resolution) at `t`.
    #[error("step size underflow at t = {t} s (h = {h} s)")]
    StepSizeUnderflow {
        /// Time at which the step failed.
        t: f64,
        /// The rejected step size.
        h: f64,
    },
    /// More than `max_steps` steps were attempted; integration stopped at `t`.
    #[error("too many steps (stopped at t = {t} s)")]
    TooManySteps {
        /// Time reached.
        t: f64,
    },
    /// NaN or infinity in the state, the right-hand side or an event function near `t`.
    #[error("non-finite value in state, right-hand side or event at t = {t} s")]
    NonFinite {
        /// Time of the last good state (or of the failing evaluation).
        t: f64,
    },
    /// `t_end <= t0`, or `t0`/`t_end` not finite.
    #[error("invalid integration interval (t_end must be finite and > t0)")]
    InvalidInterval,
    /// An option is out of range (see [`Dopri5Options::validate`]), or the system declares
    /// more than [`MAX_EVENTS`] event functions, or a piece's step cap
    /// ([`OdeSystem::piece_h_max_s`]) is not positive.
    #[error("invalid integrator options")]
    InvalidOptions,
    /// The breakpoints given to a piecewise driver are not finite and sorted ascending.
    #[error("invalid breakpoints (they must be finite and sorted ascending)")]
    InvalidBreakpoints,
}

/// Factor applied to the step after a step with non-finite values.
const NONFINITE_SHRINK: f64 = 0.1;
/// Iteration cap of the event root finder (it normally needs < 60).
const ROOT_MAX_ITER: u32 = 200;

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// Locate a sign change of event `index` inside `[a, b]` (dense output `dense`) by the
/// Illinois regula falsi with bisection fall-back. `g_a`, `g_b` are the event values at the
/// bracket ends; `s_old` is the sign before the change (g_a has that sign or is zero, g_b has
/// the opposite sign). Returns the far end of the final bracket, where the sign has changed.
#[allow(clippy::too_many_arguments)]
fn locate_root<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    dense: &DenseStep<'_, N>,
    index: usize,
    n_ev: usize,
    s_old: f64,
    mut a: f64,
    g_a: f64,
    mut b: f64,
    g_b: f64,
    event_tol: f64,
    y_tmp: &mut [f64; N],
    g_tmp: &mut [f64; MAX_EVENTS],
) -> Result<f64, OdeError> {
    // phi <= 0 on the old side, phi > 0 on the new side.
    let mut fa = -s_old * g_a;
    let mut fb = -s_old * g_b;
    let tol = event_tol.max(4.0 * f64::EPSILON * crate::math::fabs(a).max(crate::math::fabs(b)));
    let mut side: i8 = 0;
    let mut bisect = false;
    for _ in 0..ROOT_MAX_ITER {
        let width = b - a;
        if width <= tol {
            break;
        }
        let margin = 0.5 * tol;
        let lo = a + margin;
        let hi = b - margin;
        let mut c = if bisect {
            0.5 * (a + b)
        } else {
            (a * fb - b * fa) / (fb - fa)
        };
        if c.is_nan() {
            c = 0.5 * (a + b);
        }
        c = c.max(lo).min(hi);
        dense.eval(c, y_tmp);
        sys.events(c, y_tmp, &mut g_tmp[..n_ev]);
        let gc = g_tmp[index];
        if !gc.is_finite() {
            return Err(OdeError::NonFinite { t: c });
        }
        let fc = -s_old * gc;
        if fc > 0.0 {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
        // Fall back to bisection after a step that did not at least halve the bracket.
        bisect = (b - a) > 0.5 * width;
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Event system with a known root of g(t) = t - r, independent of y.
    struct Clock {
        root: f64,
    }
    impl OdeSystem<1> for Clock {
        fn rhs(&mut self, _t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
            dydt[0] = 1.0;
        }
        fn event_count(&self) -> usize {
            1
        }
        fn events(&mut self, t: f64, _y: &[f64; 1], g: &mut [f64]) {
            // Strongly nonlinear around the root so plain regula falsi would stall.
            let x = t - self.root;
            g[0] = x * x * x + 1e-3 * x;
        }
    }

    #[test]
    fn root_finder_brackets_and_returns_far_side() {
        let rcont = [[0.0; 1]; 5];
        let y_end = [0.0];
        let dense = DenseStep {
            t_old: 0.0,
            h: 1.0,
            t_end: 1.0,
            rcont: Rcont::Dopri5(&rcont),
            y_end: &y_end,
        };
        let mut sys = Clock { root: 0.3 };
        let mut ga = [0.0; MAX_EVENTS];
        sys.events(0.0, &[0.0], &mut ga[..1]);
        let mut gb = [0.0; MAX_EVENTS];
        sys.events(1.0, &[0.0], &mut gb[..1]);
        let mut y_tmp = [0.0];
        let mut g_tmp = [0.0; MAX_EVENTS];
        let t = locate_root(
            &mut sys, &dense, 0, 1, -1.0, 0.0, ga[0], 1.0, gb[0], 1e-12, &mut y_tmp, &mut g_tmp,
        )
        .expect("finite");
        assert!(t >= 0.3, "root reported before the crossing: {t}");
        assert!(t - 0.3 <= 1.5e-12, "root {t} too far from 0.3");
    }

    #[test]
    fn invalid_options_are_rejected() {
        let bad = [
            Dopri5Options {
                tol: Tolerances {
                    rtol: 1e-6,
                    atol: 0.0,
                },
                ..Default::default()
            },
            Dopri5Options {
                h_max_s: f64::NAN,
                ..Default::default()
            },
            Dopri5Options {
                h_min_s: 1.0,
                h_max_s: 0.5,
                ..Default::default()
            },
            Dopri5Options {
                h_initial_s: Some(-1.0),
                ..Default::default()
            },
            Dopri5Options {
                max_steps: 0,
                ..Default::default()
            },
            Dopri5Options {
                event_tol_s: 0.0,
                ..Default::default()
            },
        ];
        for o in bad {
            assert_eq!(o.validate(), Err(OdeError::InvalidOptions), "{o:?}");
        }
        assert_eq!(Dopri5Options::default().validate(), Ok(()));
    }
}
