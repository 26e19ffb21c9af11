//! The one adaptive integrator API: [`Integrator`] holds the options, a method's stepper and
//! the driver's workspace, and gives every method the same calls (`solve`,
//! `solve_piecewise`, `step_fixed`, options, step and stats accessors). [`Dopri5`] and
//! [`Dop853`] are this struct with their stepper, so a method is a stepper (its stages, its
//! error norm, its dense output) and nothing else; [`Solver`] picks one at run time.
//!
//! [`Dopri5`]: crate::Dopri5
//! [`Dop853`]: crate::Dop853

use crate::driver::{self, EmbeddedPair, Workspace};
use crate::{
    Control, DenseStep, Dop853, Dopri5, Dopri5Options, OdeError, OdeSystem, Solution, Stats,
};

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

/// Which adaptive method a [`Solver`] runs (the `--method` of the commands that integrate).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "lowercase")
)]
pub enum Method {
    /// Dormand–Prince 5(4), [`Dopri5`](crate::Dopri5).
    #[default]
    Dopri5,
    /// Dormand–Prince 8(5,3), [`Dop853`](crate::Dop853).
    Dop853,
}

impl Method {
    /// Every method, in the order of their names.
    pub const ALL: [Method; 2] = [Method::Dopri5, Method::Dop853];

    /// The method's name (as parsed and as written in JSON).
    pub const fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
        }
    }
}

/// A method name that is none of [`Method::ALL`]'s (the message lists them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownMethod;

impl core::fmt::Display for UnknownMethod {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("allowed:")?;
        for (k, m) in Method::ALL.iter().enumerate() {
            f.write_str(if k == 0 { " " } else { ", " })?;
            f.write_str(m.name())?;
        }
        Ok(())
    }
}

impl core::error::Error for UnknownMethod {}

impl core::str::FromStr for Method {
    type Err = UnknownMethod;
    /// A method by its name, ignoring case and surrounding blanks.
    fn from_str(s: &str) -> Result<Self, UnknownMethod> {
        let s = s.trim();
        Method::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s))
            .ok_or(UnknownMethod)
    }
}

/// Either adaptive integrator, chosen at run time (a configuration's or a flag's choice);
/// the calls are [`Integrator`]'s.
#[derive(Clone, Debug)]
pub enum Solver<const N: usize> {
    /// DOPRI5.
    Dopri5(Dopri5<N>),
    /// DOP853.
    Dop853(Dop853<N>),
}

/// `$call` on whichever integrator the solver holds.
macro_rules! either {
    ($self:expr, $s:ident => $call:expr) => {
        match $self {
            Solver::Dopri5($s) => $call,
            Solver::Dop853($s) => $call,
        }
    };
}

impl<const N: usize> Solver<N> {
    /// The integrator of `scheme`.
    pub fn new(method: Method, options: Dopri5Options) -> Self {
        match method {
            Method::Dopri5 => Solver::Dopri5(Dopri5::new(options)),
            Method::Dop853 => Solver::Dop853(Dop853::new(options)),
        }
    }

    /// The method it runs.
    pub fn method(&self) -> Method {
        match self {
            Solver::Dopri5(_) => Method::Dopri5,
            Solver::Dop853(_) => Method::Dop853,
        }
    }

    /// See [`Integrator::options`].
    pub fn options(&self) -> &Dopri5Options {
        either!(self, s => s.options())
    }

    /// See [`Integrator::set_options`].
    pub fn set_options(&mut self, options: Dopri5Options) {
        either!(self, s => s.set_options(options))
    }

    /// Whether DOP853 computes its 7th-order dense output (see
    /// [`Dop853::set_dense_output`](crate::Dop853)); no effect on DOPRI5, whose dense output
    /// is free.
    pub fn set_dense_output(&mut self, on: bool) {
        if let Solver::Dop853(s) = self {
            s.set_dense_output(on);
        }
    }

    /// See [`Integrator::suggested_step`].
    pub fn suggested_step(&self) -> f64 {
        either!(self, s => s.suggested_step())
    }

    /// See [`Integrator::restart_step`].
    pub fn restart_step(&self) -> f64 {
        either!(self, s => s.restart_step())
    }

    /// See [`Integrator::stats`].
    pub fn stats(&self) -> Stats {
        either!(self, s => s.stats())
    }

    /// See [`Integrator::solve`].
    ///
    /// # Errors
    ///
    /// Those of [`Integrator::solve`].
    pub fn solve<S: OdeSystem<N>, F: FnMut(&DenseStep<'_, N>) -> Control>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64; N],
        t_end: f64,
        observer: F,
    ) -> Result<Solution<N>, OdeError> {
        either!(self, s => s.solve(sys, t0, y0, t_end, observer))
    }

    /// See [`Integrator::solve_piecewise`].
    ///
    /// # Errors
    ///
    /// Those of [`Integrator::solve_piecewise`].
    pub fn solve_piecewise<S: OdeSystem<N>, F: FnMut(&DenseStep<'_, N>) -> Control>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64; N],
        t_end: f64,
        breakpoints: &[f64],
        observer: F,
    ) -> Result<Solution<N>, OdeError> {
        either!(self, s => s.solve_piecewise(sys, t0, y0, t_end, breakpoints, observer))
    }

    /// See [`Integrator::step_fixed`].
    pub fn step_fixed<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &mut [f64; N],
        h: f64,
    ) -> f64 {
        either!(self, s => s.step_fixed(sys, t, y, h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn methods_parse_by_name_in_any_case_and_the_error_lists_them() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>(), Ok(m));
            assert_eq!(m.name().to_ascii_uppercase().parse::<Method>(), Ok(m));
        }
        assert_eq!(" DoPri5 ".parse::<Method>(), Ok(Method::Dopri5));
        assert_eq!("rk45".parse::<Method>(), Err(UnknownMethod));
        let mut text = [0u8; 64];
        let mut w = Cursor(&mut text, 0);
        core::fmt::write(&mut w, format_args!("{UnknownMethod}")).expect("fits");
        let n = w.1;
        assert_eq!(&text[..n], b"allowed: dopri5, dop853");
    }

    #[test]
    fn a_solver_runs_the_method_it_was_built_for() {
        for m in Method::ALL {
            let s = Solver::<1>::new(m, Dopri5Options::default());
            assert_eq!(s.method(), m);
        }
    }

    /// A `fmt::Write` into a fixed buffer (the crate has no `alloc`).
    struct Cursor<'a>(&'a mut [u8], usize);
    impl core::fmt::Write for Cursor<'_> {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            let end = self.1 + s.len();
            self.0
                .get_mut(self.1..end)
                .ok_or(core::fmt::Error)?
                .copy_from_slice(s.as_bytes());
            self.1 = end;
            Ok(())
        }
    }
}
