//! The run-time choice of the adaptive integrator: [`Method`] (the name a configuration or a
//! `--method` flag gives) and [`Solver`], either [`Integrator`](crate::Integrator) behind the
//! same calls.

use crate::{
    Control, DenseStep, Dop853, Dopri5, Dopri5Options, OdeError, OdeSystem, Solution, Stats,
};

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
/// the calls are [`Integrator`](crate::Integrator)'s.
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

    /// See [`Integrator::options`](crate::Integrator::options).
    pub fn options(&self) -> &Dopri5Options {
        either!(self, s => s.options())
    }

    /// See [`Integrator::set_options`](crate::Integrator::set_options).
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

    /// See [`Integrator::suggested_step`](crate::Integrator::suggested_step).
    pub fn suggested_step(&self) -> f64 {
        either!(self, s => s.suggested_step())
    }

    /// See [`Integrator::restart_step`](crate::Integrator::restart_step).
    pub fn restart_step(&self) -> f64 {
        either!(self, s => s.restart_step())
    }

    /// See [`Integrator::stats`](crate::Integrator::stats).
    pub fn stats(&self) -> Stats {
        either!(self, s => s.stats())
    }

    /// See [`Integrator::solve`](crate::Integrator::solve).
    ///
    /// # Errors
    ///
    /// Those of [`Integrator::solve`](crate::Integrator::solve).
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

    /// See [`Integrator::solve_piecewise`](crate::Integrator::solve_piecewise).
    ///
    /// # Errors
    ///
    /// Those of [`Integrator::solve_piecewise`](crate::Integrator::solve_piecewise).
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

    /// See [`Integrator::step_fixed`](crate::Integrator::step_fixed).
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
