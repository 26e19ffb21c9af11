//! The adaptive driver shared by [`Dopri5`](crate::Dopri5) and [`Dop853`](crate::Dop853):
//! step-size control, the `h_max`/`h_min`/`max_steps` guards, the retry after non-finite
//! values, initial step selection, event detection and location on the dense output, observer
//! calls and landing on `t_end`; and the piecewise driver that integrates between breakpoints.
//! The methods plug in through the private [`EmbeddedPair`] trait.

use crate::{
    Control, DenseStep, Dopri5Options, MAX_EVENTS, MAX_NONFINITE_RETRIES, NONFINITE_SHRINK,
    OdeError, OdeSystem, Rcont, Solution, Stats, StopReason, Tolerances, all_finite, locate_root,
    sign,
};

/// One embedded Runge–Kutta pair with dense output, as seen by [`solve`].
///
/// The method owns the state `y` at the start of the step, the proposed `y_new`, its stages
/// (stage 1 is `f(t, y)`) and its dense-output coefficients.
pub(crate) trait EmbeddedPair<const N: usize> {
    /// Safety factor of the step-size controller.
    const SAFETY: f64;
    /// Smallest step-size ratio `h_new / h`.
    const FAC_MIN: f64;
    /// Largest step-size ratio `h_new / h`.
    const FAC_MAX: f64;
    /// Exponent of the previous error in the PI controller (0 for a plain I-controller).
    const BETA: f64;
    /// Exponent of the current error.
    const EXPO1: f64;
    /// Exponent `1 / IORD` of the initial step selection (`HINIT`).
    const HINIT_EXPONENT: f64;
    /// RHS evaluations of [`step`](Self::step).
    const STEP_EVALS: u64;
    /// Whether a step whose end point gives non-finite event values still counts as accepted
    /// (and sets the suggested step) in the [`Stats`] left after the error: DOPRI5 evaluates
    /// the events after accepting the step, DOP853 before (it needs the sign changes to decide
    /// on its dense output). Only for methods whose [`complete`](Self::complete) and
    /// [`dense_stages`](Self::dense_stages) cannot fail.
    const ACCEPT_BEFORE_EVENTS: bool;

    /// Set `y := y0` and stage 1 to `f(t, y0)` (one RHS evaluation); `false` if that is not
    /// finite.
    fn start<S: OdeSystem<N>>(&mut self, sys: &mut S, t: f64, y0: &[f64; N]) -> bool;

    /// A stepper with zeroed stages (before any `solve`).
    fn fresh() -> Self;

    /// One step of size `h` from `(t, y)` without error control, `y` replaced by the
    /// method's solution; the error norm of the step (see
    /// [`Integrator::step_fixed`](crate::Integrator::step_fixed)): `f(t, y)` and the
    /// stages, `1 + STEP_EVALS` RHS evaluations, no FSAL reuse, no dense output.
    fn step_fixed<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &mut [f64; N],
        h: f64,
        tol: Tolerances,
    ) -> f64 {
        self.start(sys, t, y);
        let (err, _) = self.step(sys, t, h, t + h, tol);
        *y = *self.y_new();
        err
    }

    /// `(y, stage 1, stage-state scratch, stage 2 scratch)` for the initial step selection.
    fn hinit_parts(&mut self) -> (&[f64; N], &[f64; N], &mut [f64; N], &mut [f64; N]);

    /// Compute the stages of a step of size `h` from `(t, y)` ending at `t_new`
    /// ([`STEP_EVALS`](Self::STEP_EVALS) RHS evaluations) and fill `y_new`. Returns the error
    /// norm (compared with 1) and whether everything computed is finite.
    fn step<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
        tol: Tolerances,
    ) -> (f64, bool);

    /// Complete a step that passed the error test (e.g. the FSAL stage at `t_new`); `false` if
    /// non-finite values appeared.
    fn complete<S: OdeSystem<N>>(&mut self, sys: &mut S, t_new: f64, stats: &mut Stats) -> bool;

    /// Prepare the dense output of the step (extra stages where needed); `crossing` tells
    /// whether an event function changes sign over the step. `false` if non-finite values
    /// appeared.
    fn dense_stages<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        crossing: bool,
        stats: &mut Stats,
    ) -> bool;

    /// Fill the dense-output coefficients of the accepted step of size `h`.
    fn dense_coefficients(&mut self, h: f64);

    /// The dense-output coefficients of the accepted step.
    fn rcont(&self) -> Rcont<'_, N>;

    /// State at the start of the step.
    fn y(&self) -> &[f64; N];

    /// Proposed state at the end of the step.
    fn y_new(&self) -> &[f64; N];

    /// Move to the end of the accepted step: `y := y_new`, stage 1 := the FSAL stage.
    fn advance(&mut self);
}

/// The method-independent workspace of [`solve`].
#[derive(Clone, Debug)]
pub(crate) struct Workspace<const N: usize> {
    y_event: [f64; N],
    y_tmp: [f64; N],
    g_old: [f64; MAX_EVENTS],
    g_new: [f64; MAX_EVENTS],
    g_tmp: [f64; MAX_EVENTS],
    sign_old: [i8; MAX_EVENTS],
    /// The step size proposed after the last accepted step (NaN before any).
    pub(crate) h_next: f64,
    /// The step to restart with after a call that reached its end: [`Self::h_next`], or,
    /// where the last step was shortened to land on the end, the step the controller had
    /// proposed for it (NaN before any).
    pub(crate) h_restart: f64,
    /// Work counters of the last call of [`solve`].
    pub(crate) stats: Stats,
}

impl<const N: usize> Workspace<N> {
    pub(crate) fn new() -> Self {
        Self {
            y_event: [0.0; N],
            y_tmp: [0.0; N],
            g_old: [0.0; MAX_EVENTS],
            g_new: [0.0; MAX_EVENTS],
            g_tmp: [0.0; MAX_EVENTS],
            sign_old: [0; MAX_EVENTS],
            h_next: f64::NAN,
            h_restart: f64::NAN,
            stats: Stats::default(),
        }
    }
}

/// Integrate from (t0, y0) towards t_end with method `m`: the common body of
/// [`Dopri5::solve`](crate::Dopri5::solve) and [`Dop853::solve`](crate::Dop853::solve), whose
/// documentation describes the behaviour.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve<const N: usize, M, S, F>(
    m: &mut M,
    w: &mut Workspace<N>,
    opts: Dopri5Options,
    sys: &mut S,
    t0: f64,
    y0: &[f64; N],
    t_end: f64,
    mut observer: F,
) -> Result<Solution<N>, OdeError>
where
    M: EmbeddedPair<N>,
    S: OdeSystem<N>,
    F: FnMut(&DenseStep<'_, N>) -> Control,
{
    opts.validate()?;
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0) {
        return Err(OdeError::InvalidInterval);
    }
    let n_ev = sys.event_count();
    if n_ev > MAX_EVENTS {
        return Err(OdeError::InvalidOptions);
    }
    w.stats = Stats::default();
    if !all_finite(y0) {
        return Err(OdeError::NonFinite { t: t0 });
    }
    let mut t = t0;
    let k1_finite = m.start(sys, t, y0);
    w.stats.rhs_evals += 1;
    if !k1_finite {
        return Err(OdeError::NonFinite { t });
    }
    if n_ev > 0 {
        sys.events(t, m.y(), &mut w.g_old[..n_ev]);
        if !all_finite(&w.g_old[..n_ev]) {
            return Err(OdeError::NonFinite { t });
        }
        for i in 0..n_ev {
            w.sign_old[i] = sign(w.g_old[i]);
        }
    }

    let mut h = match opts.h_initial_s {
        Some(h0) => h0,
        None => initial_step(m, sys, &opts, t, t_end, &mut w.stats),
    };
    h = h.min(opts.h_max_s);
    let mut reject = false;
    let mut facold: f64 = 1e-4;
    let mut nonfinite_tries: u32 = 0;
    let mut steps: u64 = 0;

    loop {
        if steps >= opts.max_steps {
            return Err(OdeError::TooManySteps { t });
        }
        steps += 1;

        let remaining = t_end - t;
        let mut h_step = h.min(opts.h_max_s);
        let last = remaining <= opts.h_max_s && t + 1.01 * h_step >= t_end;
        if last {
            h_step = remaining;
        } else if h_step < opts.h_min_s || t + h_step == t {
            return Err(OdeError::StepSizeUnderflow { t, h: h_step });
        }
        let t_new = if last { t_end } else { t + h_step };

        let (err, mut finite) = m.step(sys, t, h_step, t_new, opts.tol);
        w.stats.rhs_evals += M::STEP_EVALS;
        let fac11 = crate::math::pow(err, M::EXPO1);
        if finite && err > 1.0 {
            // Rejected: shrink with the I-controller.
            nonfinite_tries = 0;
            w.stats.rejected += 1;
            h = h_step / (1.0 / M::FAC_MIN).min(fac11 / M::SAFETY);
            reject = true;
            continue;
        }
        if finite {
            finite = m.complete(sys, t_new, &mut w.stats);
        }
        let mut crossing = false;
        if finite && n_ev > 0 {
            sys.events(t_new, m.y_new(), &mut w.g_new[..n_ev]);
            if !all_finite(&w.g_new[..n_ev]) {
                if M::ACCEPT_BEFORE_EVENTS {
                    accept::<N, M>(w, &opts, err, fac11, h_step, &mut facold, &mut reject);
                }
                return Err(OdeError::NonFinite { t: t_new });
            }
            crossing = (0..n_ev).any(|i| {
                let (s_old, s_new) = (w.sign_old[i], sign(w.g_new[i]));
                s_old != 0 && s_new != 0 && s_new != s_old
            });
        }
        if finite {
            finite = m.dense_stages(sys, t, h_step, crossing, &mut w.stats);
        }
        if !finite {
            w.stats.rejected += 1;
            nonfinite_tries += 1;
            h = h_step * NONFINITE_SHRINK;
            reject = true;
            if nonfinite_tries > MAX_NONFINITE_RETRIES || h < opts.h_min_s || t + h == t {
                return Err(OdeError::NonFinite { t });
            }
            continue;
        }
        nonfinite_tries = 0;

        // Accepted.
        let h_new = accept::<N, M>(w, &opts, err, fac11, h_step, &mut facold, &mut reject);
        let h_proposed = h.min(opts.h_max_s);
        w.h_restart = if last && h_step < h_proposed {
            h_proposed
        } else {
            h_new
        };
        m.dense_coefficients(h_step);
        let rcont = m.rcont();

        // Event detection over [t, t_new] (`g_new` was evaluated above).
        let mut event: Option<(usize, f64)> = None;
        if crossing {
            for i in 0..n_ev {
                let s_old = w.sign_old[i];
                let s_new = sign(w.g_new[i]);
                if s_old == 0 || s_new == 0 || s_new == s_old {
                    continue;
                }
                let dense = DenseStep {
                    t_old: t,
                    h: h_step,
                    t_end: t_new,
                    rcont,
                    y_end: m.y_new(),
                };
                let t_root = locate_root(
                    sys,
                    &dense,
                    i,
                    n_ev,
                    f64::from(s_old),
                    t,
                    w.g_old[i],
                    t_new,
                    w.g_new[i],
                    opts.event_tol_s,
                    &mut w.y_tmp,
                    &mut w.g_tmp,
                )?;
                if event.is_none_or(|(_, te)| t_root < te) {
                    event = Some((i, t_root));
                }
            }
        }

        if let Some((index, t_ev)) = event {
            let rising = w.sign_old[index] < 0;
            if t_ev >= t_new {
                w.y_event = *m.y_new();
            } else {
                let dense = DenseStep {
                    t_old: t,
                    h: h_step,
                    t_end: t_new,
                    rcont,
                    y_end: m.y_new(),
                };
                dense.eval(t_ev, &mut w.y_event);
            }
            let dense = DenseStep {
                t_old: t,
                h: h_step,
                t_end: t_ev,
                rcont,
                y_end: &w.y_event,
            };
            // The observer cannot override a terminal event.
            let _ = observer(&dense);
            return Ok(Solution {
                t: t_ev,
                y: w.y_event,
                reason: StopReason::Event { index, rising },
                stats: w.stats,
            });
        }

        let control = observer(&DenseStep {
            t_old: t,
            h: h_step,
            t_end: t_new,
            rcont,
            y_end: m.y_new(),
        });

        // Advance.
        t = t_new;
        m.advance();
        if n_ev > 0 {
            for i in 0..n_ev {
                w.g_old[i] = w.g_new[i];
                let s = sign(w.g_new[i]);
                if s != 0 {
                    w.sign_old[i] = s;
                }
            }
        }
        h = h_new;

        if control == Control::Stop {
            return Ok(Solution {
                t,
                y: *m.y(),
                reason: StopReason::ObserverStop,
                stats: w.stats,
            });
        }
        if last {
            return Ok(Solution {
                t,
                y: *m.y(),
                reason: StopReason::ReachedEnd,
                stats: w.stats,
            });
        }
    }
}

/// Integrate from (t0, y0) to t_end piece by piece between `breakpoints`: the common body of
/// [`Dopri5::solve_piecewise`](crate::Dopri5::solve_piecewise) and
/// [`Dop853::solve_piecewise`](crate::Dop853::solve_piecewise), whose documentation describes
/// the behaviour. Each piece is one call of [`solve`] that lands on the breakpoint exactly;
/// the next piece restarts there (stage 1 evaluated afresh, after
/// [`OdeSystem::enter_piece`]) with the step the controller proposed last. No step straddles
/// a breakpoint.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_piecewise<const N: usize, M, S, F>(
    m: &mut M,
    w: &mut Workspace<N>,
    opts: Dopri5Options,
    sys: &mut S,
    t0: f64,
    y0: &[f64; N],
    t_end: f64,
    breakpoints: &[f64],
    mut observer: F,
) -> Result<Solution<N>, OdeError>
where
    M: EmbeddedPair<N>,
    S: OdeSystem<N>,
    F: FnMut(&DenseStep<'_, N>) -> Control,
{
    if !breakpoints.iter().all(|b| b.is_finite()) || breakpoints.windows(2).any(|p| p[1] < p[0]) {
        return Err(OdeError::InvalidBreakpoints);
    }
    let mut total = Stats::default();
    let mut t = t0;
    let mut y = *y0;
    let mut h_initial = opts.h_initial_s;
    let mut next = 0;
    loop {
        while next < breakpoints.len() && breakpoints[next] <= t {
            next += 1;
        }
        let stop = match breakpoints.get(next) {
            Some(&b) if b < t_end => b,
            _ => t_end,
        };
        sys.enter_piece(t, stop);
        let cap = sys.piece_h_max_s(t, stop);
        if cap.is_nan() || cap <= 0.0 {
            return Err(OdeError::InvalidOptions);
        }
        let piece = Dopri5Options {
            h_max_s: opts.h_max_s.min(cap),
            h_initial_s: h_initial,
            ..opts
        };
        let result = solve(m, w, piece, sys, t, &y, stop, &mut observer);
        total.rhs_evals += w.stats.rhs_evals;
        total.accepted += w.stats.accepted;
        total.rejected += w.stats.rejected;
        w.stats = total;
        let mut sol = result?;
        sol.stats = total;
        if sol.reason != StopReason::ReachedEnd || stop >= t_end {
            return Ok(sol);
        }
        t = stop;
        y = sol.y;
        h_initial = (w.h_next.is_finite() && w.h_next > 0.0).then_some(w.h_next);
    }
}

/// Bookkeeping of an accepted step of size `h_step` with error norm `err`
/// (`fac11 = err^EXPO1`): count it, update the controller memory and return the next step
/// size (also stored as the suggested step).
fn accept<const N: usize, M: EmbeddedPair<N>>(
    w: &mut Workspace<N>,
    opts: &Dopri5Options,
    err: f64,
    fac11: f64,
    h_step: f64,
    facold: &mut f64,
    reject: &mut bool,
) -> f64 {
    w.stats.accepted += 1;
    let fac = (fac11 / crate::math::pow(*facold, M::BETA) / M::SAFETY)
        .clamp(1.0 / M::FAC_MAX, 1.0 / M::FAC_MIN);
    let mut h_new = h_step / fac;
    *facold = err.max(1e-4);
    if *reject {
        h_new = h_new.min(h_step);
    }
    *reject = false;
    h_new = h_new.min(opts.h_max_s);
    w.h_next = h_new;
    h_new
}

/// Hairer's initial step size selection (`HINIT` with `IORD = 1 / HINIT_EXPONENT`), from `y`
/// and stage 1 of `m`. Costs one RHS evaluation. The result is capped by `h_max_s` and
/// `t_end - t`.
fn initial_step<const N: usize, M: EmbeddedPair<N>, S: OdeSystem<N>>(
    m: &mut M,
    sys: &mut S,
    opts: &Dopri5Options,
    t: f64,
    t_end: f64,
    stats: &mut Stats,
) -> f64 {
    let Tolerances { rtol, atol } = opts.tol;
    let h_max = opts.h_max_s.min(t_end - t);
    let n = N.max(1) as f64;
    let (y, k1, y_stage, k2) = m.hinit_parts();
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        let sk = atol + rtol * crate::math::fabs(y[i]);
        let a = k1[i] / sk;
        let b = y[i] / sk;
        dnf += a * a;
        dny += b * b;
    }
    dnf /= n;
    dny /= n;
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        crate::math::sqrt(dny / dnf) * 0.01
    };
    h = h.min(h_max);
    // Explicit Euler step to estimate the second derivative.
    for i in 0..N {
        y_stage[i] = y[i] + h * k1[i];
    }
    sys.rhs(t + h, y_stage, k2);
    stats.rhs_evals += 1;
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = atol + rtol * crate::math::fabs(y[i]);
        let d = (k2[i] - k1[i]) / sk;
        der2 += d * d;
    }
    let der2 = crate::math::sqrt(der2 / n) / h;
    if !der2.is_finite() {
        // The trial evaluation failed; fall back to the first guess and let the step
        // controller (and its non-finite guard) take over.
        return h;
    }
    let der12 = der2.max(crate::math::sqrt(dnf));
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        crate::math::pow(0.01 / der12, M::HINIT_EXPONENT)
    };
    (100.0 * h).min(h1).min(h_max)
}
