//! The one adaptive integrator API: [`Integrator`] holds the options, a method's stepper and
//! the driver's workspace, and gives every method the same calls (`solve`,
//! `solve_piecewise`, `step_fixed`, options, step and stats accessors). [`Dopri5`] and
//! [`Dop853`] are this struct with their stepper, so a method is a stepper (its stages, its
//! error norm, its dense output) and nothing else; [`Solver`](crate::Solver) picks one at
//! run time.
//!
//! [`Dopri5`]: crate::Dopri5
//! [`Dop853`]: crate::Dop853

use crate::driver::{self, EmbeddedPair, Workspace};
use crate::{Control, DenseStep, Dopri5Options, OdeError, OdeSystem, Solution, Stats};

/// An adaptive embedded Runge–Kutta integrator with dense output and event location; `M` is
/// the method's stepper (see [`Dopri5`](crate::Dopri5) and [`Dop853`](crate::Dop853)).
///
/// All workspace arrays are stored inline; the struct can be reused for many calls of
/// [`solve`](Self::solve) without any allocation.
#[derive(Clone, Debug)]
pub struct Integrator<M, const N: usize> {
    options: Dopri5Options,
    pub(crate) stepper: M,
    work: Workspace<N>,
}

// Callers name the integrators by their aliases (`Dopri5`, `Dop853`) and cannot add a method
// of their own: the driver's invariants (stage 1 is f at the step start, the FSAL stage, the
// dense output's coefficients) are the crate's, so its trait stays crate-private.
#[allow(private_bounds)] // the bound is the crate-private method trait (sealed on purpose)
impl<M: EmbeddedPair<N>, const N: usize> Integrator<M, N> {
    /// Create an integrator with the given options (they are validated by each `solve`).
    pub fn new(options: Dopri5Options) -> Self {
        Self {
            options,
            stepper: M::fresh(),
            work: Workspace::new(),
        }
    }

    /// The options in use.
    pub fn options(&self) -> &Dopri5Options {
        &self.options
    }

    /// Replace the options (e.g. to pass [`suggested_step`](Self::suggested_step) as the next
    /// initial step).
    pub fn set_options(&mut self, options: Dopri5Options) {
        self.options = options;
    }

    /// The step size the controller proposed after the last accepted step of the last call of
    /// `solve` (NaN before any step). Useful as `h_initial_s` when restarting after an event.
    pub fn suggested_step(&self) -> f64 {
        self.work.h_next
    }

    /// The step to start the next call with when the last one reached its `t_end` and the
    /// system goes on from there (e.g. a plant whose inputs are held piecewise constant):
    /// [`suggested_step`](Self::suggested_step), unless the last step was shortened to land
    /// on `t_end` — then the step the controller had proposed for it, so that a short last
    /// step does not shrink the next call's first (NaN before any step).
    pub fn restart_step(&self) -> f64 {
        self.work.h_restart
    }

    /// Work counters of the last call of `solve`.
    pub fn stats(&self) -> Stats {
        self.work.stats
    }

    /// Integrate from (t0, y0) towards t_end (t_end > t0). Returns at t_end exactly (the last
    /// step is shortened to land on it), or at the first located event (all events are
    /// "terminal": the caller decides what to do and calls solve again from the returned t,
    /// y), or when the observer returns Stop. The observer is called after every accepted
    /// step (with the dense output of that step, truncated at the event time when an event
    /// was found in it).
    ///
    /// Details:
    /// * The observer's answer for a step that ends in an event is ignored (the event is
    ///   returned anyway). On the final step, `Stop` takes precedence and gives
    ///   [`StopReason::ObserverStop`](crate::StopReason::ObserverStop) at `t_end`.
    /// * An event located within `event_tol_s` of `t_end` is reported as an event at (or just
    ///   before) `t_end`; a caller that restarts should check `sol.t < t_end` first, since
    ///   `solve(.., t, .., t_end)` with `t == t_end` is [`OdeError::InvalidInterval`].
    /// * [`Stats`] are counted per call (also available through [`stats`](Self::stats) after
    ///   an error). Each call starts afresh: it evaluates `f(t0, y0)` and the events at `t0`,
    ///   and chooses its initial step (automatic unless `h_initial_s` is set).
    ///
    /// # Errors
    ///
    /// [`OdeError::InvalidOptions`], [`OdeError::InvalidInterval`],
    /// [`OdeError::StepSizeUnderflow`], [`OdeError::TooManySteps`] or [`OdeError::NonFinite`],
    /// as described in the crate documentation.
    pub fn solve<S: OdeSystem<N>, F: FnMut(&DenseStep<'_, N>) -> Control>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64; N],
        t_end: f64,
        observer: F,
    ) -> Result<Solution<N>, OdeError> {
        driver::solve(
            &mut self.stepper,
            &mut self.work,
            self.options,
            sys,
            t0,
            y0,
            t_end,
            observer,
        )
    }

    /// Integrate from (t0, y0) towards t_end piece by piece between the `breakpoints` (times
    /// where the right-hand side or one of its derivatives is discontinuous, sorted ascending;
    /// those outside `(t0, t_end)` are ignored, so the same slice can be passed again after
    /// an event). No step straddles a breakpoint: the step before it is cut to land on it
    /// exactly, and the integration restarts there (`f` evaluated afresh at the breakpoint,
    /// after [`OdeSystem::enter_piece`] of the new piece, with the step the controller
    /// proposed last as its first step). Before each piece the system's
    /// [`OdeSystem::enter_piece`] is called and its [`OdeSystem::piece_h_max_s`] caps the
    /// steps of that piece. Without the stop, an adaptive step that straddles a jump is
    /// rejected and shrunk until it is small enough that the jump's error passes the test,
    /// which costs steps and leaves an error of the order of the tolerance times the jump.
    ///
    /// Returns like [`solve`](Self::solve): at `t_end`, at the first located event (call it
    /// again from the returned `t`, `y` with the same breakpoints to go on), or when the
    /// observer returns Stop. [`Stats`] are the totals over the pieces of this call. Event
    /// functions are evaluated afresh at each breakpoint: a jump of an event function across
    /// zero exactly at a breakpoint is not reported.
    ///
    /// # Errors
    ///
    /// Those of [`solve`](Self::solve), and [`OdeError::InvalidBreakpoints`] when the
    /// breakpoints are not finite and sorted ascending, [`OdeError::InvalidOptions`] when a
    /// piece's cap is not positive.
    pub fn solve_piecewise<S: OdeSystem<N>, F: FnMut(&DenseStep<'_, N>) -> Control>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64; N],
        t_end: f64,
        breakpoints: &[f64],
        observer: F,
    ) -> Result<Solution<N>, OdeError> {
        driver::solve_piecewise(
            &mut self.stepper,
            &mut self.work,
            self.options,
            sys,
            t0,
            y0,
            t_end,
            breakpoints,
            observer,
        )
    }

    /// Take one step of size `h` from `(t, y)` without error control (the higher-order
    /// solution replaces `y`) and return the method's error norm of the step (with the
    /// tolerances of the options; the quantity the controller compares with 1): for DOPRI5
    /// the weighted RMS norm of the embedded error estimate (seven RHS evaluations), for
    /// DOP853 the combined 5th/3rd-order estimate (twelve). No FSAL reuse, no dense output.
    /// Intended for convergence-order tests and fixed-step use.
    pub fn step_fixed<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &mut [f64; N],
        h: f64,
    ) -> f64 {
        self.stepper.step_fixed(sys, t, y, h, self.options.tol)
    }
}
