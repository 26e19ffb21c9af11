//! Choice of the adaptive integrator: DOPRI5 (default) or DOP853.
//!
//! DOPRI5 suits moderate tolerances and inputs with kinks (bump edges, contact events);
//! DOP853 needs far fewer right-hand-side calls at tight tolerances on smooth stretches
//! (see `sdu-ode`'s docs and `docs/benchmarks.md`).

use sdu_ode::{
    Control, DenseStep, Dop853, Dopri5, Dopri5Options, OdeError, OdeSystem, Solution, Stats,
};
use serde::Serialize;

/// Integration method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Dormand–Prince 5(4).
    #[default]
    Dopri5,
    /// Dormand–Prince 8(5,3).
    Dop853,
}

impl core::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "dopri5" => Ok(Method::Dopri5),
            "dop853" => Ok(Method::Dop853),
            _ => Err(format!("unknown method `{s}`; allowed: dopri5, dop853")),
        }
    }
}

/// Either solver behind one interface.
pub enum Solver<const N: usize> {
    /// DOPRI5.
    Dopri5(Dopri5<N>),
    /// DOP853.
    Dop853(Dop853<N>),
}

impl<const N: usize> Solver<N> {
    /// Build the solver of `method`.
    pub fn new(method: Method, options: Dopri5Options) -> Self {
        match method {
            Method::Dopri5 => Solver::Dopri5(Dopri5::new(options)),
            Method::Dop853 => Solver::Dop853(Dop853::new(options)),
        }
    }
    /// Replace the options.
    pub fn set_options(&mut self, o: Dopri5Options) {
        match self {
            Solver::Dopri5(s) => s.set_options(o),
            Solver::Dop853(s) => s.set_options(o),
        }
    }
    /// Whether DOP853 computes its 7th-order dense output (3 extra stages per step); without
    /// it, events are still located exactly. No effect on DOPRI5 (its dense output is free).
    pub fn set_dense_output(&mut self, on: bool) {
        if let Solver::Dop853(s) = self {
            s.set_dense_output(on);
        }
    }
    /// The step to start the next call with (see `sdu_ode::Dopri5::restart_step`).
    pub fn restart_step(&self) -> f64 {
        match self {
            Solver::Dopri5(s) => s.restart_step(),
            Solver::Dop853(s) => s.restart_step(),
        }
    }
    /// Statistics of the last `solve`.
    pub fn stats(&self) -> Stats {
        match self {
            Solver::Dopri5(s) => s.stats(),
            Solver::Dop853(s) => s.stats(),
        }
    }
    /// Integrate (see `sdu_ode::Dopri5::solve`).
    pub fn solve<S: OdeSystem<N>, F: FnMut(&DenseStep<'_, N>) -> Control>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64; N],
        t_end: f64,
        observer: F,
    ) -> Result<Solution<N>, OdeError> {
        match self {
            Solver::Dopri5(s) => s.solve(sys, t0, y0, t_end, observer),
            Solver::Dop853(s) => s.solve(sys, t0, y0, t_end, observer),
        }
    }

    /// Integrate piece by piece between `breakpoints` (see
    /// `sdu_ode::Dopri5::solve_piecewise`).
    pub fn solve_piecewise<S: OdeSystem<N>, F: FnMut(&DenseStep<'_, N>) -> Control>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64; N],
        t_end: f64,
        breakpoints: &[f64],
        observer: F,
    ) -> Result<Solution<N>, OdeError> {
        match self {
            Solver::Dopri5(s) => s.solve_piecewise(sys, t0, y0, t_end, breakpoints, observer),
            Solver::Dop853(s) => s.solve_piecewise(sys, t0, y0, t_end, breakpoints, observer),
        }
    }
}
