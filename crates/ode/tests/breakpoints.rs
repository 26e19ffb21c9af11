//! The piecewise drivers (`solve_piecewise`): an ODE whose forcing jumps at a known time,
//! integrated with and without the breakpoint, against its closed-form solution.

use sdu_ode::{
    Control, Dop853, Dopri5, Dopri5Options, OdeError, OdeSystem, Solution, StopReason, Tolerances,
};

/// First-order lag `y' = −λ·(y − u(t))` driven by a step `u = U` from `t_b` on (0 before).
/// With `lock` the system selects the branch of `u` in [`OdeSystem::enter_piece`] (the value
/// that holds on the piece); without, `u(t)` is evaluated pointwise (right-continuous).
struct SteppedLag {
    lambda_per_s: f64,
    u_step: f64,
    t_b: f64,
    lock: bool,
    /// Branch chosen by `enter_piece` (`None` before the first piece).
    on: Option<bool>,
    /// Pieces entered, in order.
    pieces: Vec<(f64, f64)>,
    /// Step cap returned for the piece after `t_b`.
    cap_after_s: f64,
}

impl SteppedLag {
    fn new(lock: bool) -> Self {
        Self {
            lambda_per_s: 2.0,
            u_step: 1.0,
            // Not a round number: no step of the controller lands on it by chance.
            t_b: 0.313_7,
            lock,
            on: None,
            pieces: Vec::new(),
            cap_after_s: f64::INFINITY,
        }
    }

    fn u(&self, t: f64) -> f64 {
        let on = match (self.lock, self.on) {
            (true, Some(on)) => on,
            _ => t >= self.t_b,
        };
        if on { self.u_step } else { 0.0 }
    }

    /// Closed form from y(0) = y0: `y0·e^{−λt}` before `t_b`, then the lag towards `U`.
    fn exact(&self, y0: f64, t: f64) -> f64 {
        let l = self.lambda_per_s;
        if t <= self.t_b {
            y0 * (-l * t).exp()
        } else {
            let yb = y0 * (-l * self.t_b).exp();
            self.u_step + (yb - self.u_step) * (-l * (t - self.t_b)).exp()
        }
    }
}

impl OdeSystem<1> for SteppedLag {
    fn rhs(&mut self, t: f64, y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = -self.lambda_per_s * (y[0] - self.u(t));
    }
    fn enter_piece(&mut self, t_start: f64, t_end: f64) {
        self.pieces.push((t_start, t_end));
        self.on = Some(0.5 * (t_start + t_end) >= self.t_b);
    }
    fn piece_h_max_s(&self, t_start: f64, _t_end: f64) -> f64 {
        if t_start >= self.t_b {
            self.cap_after_s
        } else {
            f64::INFINITY
        }
    }
}

fn options() -> Dopri5Options {
    Dopri5Options {
        tol: Tolerances {
            rtol: 1e-9,
            atol: 1e-12,
        },
        ..Dopri5Options::default()
    }
}

/// One run: the solution, the accepted steps `(t_start, t_end)` and the largest deviation
/// from the closed form at 200 points inside each step (dense output) and at the step ends.
struct Run {
    sol: Solution<1>,
    steps: Vec<(f64, f64)>,
    max_err: f64,
}

fn run(method: &str, sys: &mut SteppedLag, breakpoints: Option<&[f64]>) -> Run {
    let y0 = [1.0];
    let t_end = 2.0;
    let mut steps = Vec::new();
    let mut max_err: f64 = 0.0;
    let exact = |t: f64| {
        let l = SteppedLag::new(false);
        l.exact(y0[0], t)
    };
    let observer = |d: &sdu_ode::DenseStep<'_, 1>| {
        steps.push((d.t_start(), d.t_end()));
        max_err = max_err.max((d.y_end()[0] - exact(d.t_end())).abs());
        for i in 1..200 {
            let t = d.t_start() + (d.t_end() - d.t_start()) * f64::from(i) / 200.0;
            let mut y = [0.0];
            d.eval(t, &mut y);
            max_err = max_err.max((y[0] - exact(t)).abs());
        }
        Control::Continue
    };
    let sol = match (method, breakpoints) {
        ("dopri5", Some(b)) => {
            Dopri5::new(options()).solve_piecewise(sys, 0.0, &y0, t_end, b, observer)
        }
        ("dopri5", None) => Dopri5::new(options()).solve(sys, 0.0, &y0, t_end, observer),
        ("dop853", Some(b)) => {
            Dop853::new(options()).solve_piecewise(sys, 0.0, &y0, t_end, b, observer)
        }
        (_, None) => Dop853::new(options()).solve(sys, 0.0, &y0, t_end, observer),
        _ => unreachable!("dopri5 or dop853"),
    }
    .expect("integrates");
    Run {
        sol,
        steps,
        max_err,
    }
}

#[test]
fn a_step_in_the_forcing_falls_on_a_step_boundary_and_matches_the_closed_form() {
    for method in ["dopri5", "dop853"] {
        let mut with = SteppedLag::new(true);
        let t_b = with.t_b;
        let a = run(method, &mut with, Some(&[t_b]));
        let mut without = SteppedLag::new(true);
        let b = run(method, &mut without, None);

        // With the breakpoint: one step ends exactly on it, the next starts there, none
        // straddles it, and the pieces were entered in order.
        assert!(a.steps.iter().any(|s| s.1 == t_b), "{method}");
        assert!(a.steps.iter().any(|s| s.0 == t_b), "{method}");
        assert!(
            !a.steps.iter().any(|s| s.0 < t_b && s.1 > t_b),
            "{method}: a step straddles the breakpoint"
        );
        assert_eq!(with.pieces, vec![(0.0, t_b), (t_b, 2.0)], "{method}");
        assert_eq!(a.sol.reason, StopReason::ReachedEnd);
        assert_eq!(a.sol.t, 2.0);
        // The stats are the totals over the pieces.
        assert_eq!(a.sol.stats.accepted, a.steps.len() as u64, "{method}");

        // Against the closed form, everywhere (dense output included): of the order of the
        // tolerances (rtol 1e-9 on |y| <= 1; DOP853's global error is the less conservative,
        // see the crate docs).
        assert!(
            a.max_err < 2e-9,
            "{method}: error {:e} with the stop",
            a.max_err
        );
        // Without it a step straddles the jump, the controller rejects and shrinks its way
        // through (measured: DOPRI5 24 rejections and 596 evaluations against 0 and 339,
        // DOP853 23 and 735 against 0 and 153), and the dense output of the straddling steps
        // cannot follow the kink in y (DOPRI5 2.6e-8 against 1.3e-10; DOP853 2.6e-9 against
        // 1.0e-9).
        assert!(
            b.steps.iter().any(|s| s.0 < t_b && s.1 > t_b),
            "{method}: expected a straddling step without the breakpoint"
        );
        assert!(
            b.max_err > a.max_err,
            "{method}: error {:e} without the stop, {:e} with",
            b.max_err,
            a.max_err
        );
        if method == "dopri5" {
            assert!(
                b.max_err > 10.0 * a.max_err,
                "{:e} vs {:e}",
                b.max_err,
                a.max_err
            );
        }
        assert_eq!(a.sol.stats.rejected, 0, "{method}");
        assert!(
            b.sol.stats.rejected > 10,
            "{method}: {}",
            b.sol.stats.rejected
        );
        assert!(
            b.sol.stats.rhs_evals > 3 * a.sol.stats.rhs_evals / 2,
            "{method}: {} evaluations without, {} with",
            b.sol.stats.rhs_evals,
            a.sol.stats.rhs_evals
        );
        // The end value of the plain run is still within the tolerance: the controller copes,
        // at a cost; the difference is in the work and in the values between the step ends.
        assert!(
            (b.sol.y[0] - without.exact(1.0, 2.0)).abs() < 1e-7,
            "{method}"
        );
    }
}

#[test]
fn the_piece_cap_holds_on_its_piece_only() {
    let mut sys = SteppedLag::new(true);
    sys.cap_after_s = 0.005;
    let t_b = sys.t_b;
    let r = run("dopri5", &mut sys, Some(&[t_b]));
    let after: Vec<_> = r.steps.iter().filter(|s| s.0 >= t_b).collect();
    assert!(after.iter().all(|s| s.1 - s.0 <= 0.005 * (1.0 + 1e-12)));
    // (2 − t_b) / 0.005 = 337.3: at least 338 steps after the breakpoint.
    assert!(after.len() >= 338, "{}", after.len());
    // Before it the steps are not capped (the controller's steps exceed the cap there).
    assert!(r.steps.iter().any(|s| s.1 <= t_b && s.1 - s.0 > 0.005));
    assert!(r.max_err < 1e-8);
}

#[test]
fn breakpoints_outside_the_interval_are_ignored_and_bad_ones_are_refused() {
    let mut sys = SteppedLag::new(true);
    let t_b = sys.t_b;
    let r = run("dopri5", &mut sys, Some(&[-1.0, 0.0, t_b, t_b, 2.0, 5.0]));
    assert_eq!(sys.pieces, vec![(0.0, t_b), (t_b, 2.0)]);
    assert!(r.max_err < 1e-8);
    for bad in [&[0.5, 0.2][..], &[f64::NAN], &[0.1, f64::INFINITY]] {
        let mut s = SteppedLag::new(true);
        let e = Dopri5::new(options())
            .solve_piecewise(&mut s, 0.0, &[1.0], 2.0, bad, |_| Control::Continue)
            .expect_err("refused");
        assert_eq!(e, OdeError::InvalidBreakpoints, "{bad:?}");
    }
    let mut s = SteppedLag::new(true);
    s.cap_after_s = 0.0;
    let e = Dopri5::new(options())
        .solve_piecewise(&mut s, 0.0, &[1.0], 2.0, &[t_b], |_| Control::Continue)
        .expect_err("refused");
    assert_eq!(e, OdeError::InvalidOptions);
}

/// The lag of [`SteppedLag`] with an event `y − level`: the piecewise driver returns at the
/// event inside a piece and goes on from there with the same breakpoints.
struct LagWithEvent {
    lag: SteppedLag,
    level: f64,
}

impl OdeSystem<1> for LagWithEvent {
    fn rhs(&mut self, t: f64, y: &[f64; 1], dydt: &mut [f64; 1]) {
        self.lag.rhs(t, y, dydt);
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&mut self, _t: f64, y: &[f64; 1], g: &mut [f64]) {
        g[0] = y[0] - self.level;
    }
    fn enter_piece(&mut self, t_start: f64, t_end: f64) {
        self.lag.enter_piece(t_start, t_end);
    }
}

#[test]
fn an_event_inside_a_piece_returns_and_the_run_goes_on_from_there() {
    // After t_b the lag rises from y(t_b) = e^{−2·0.3137} ≈ 0.534 towards 1: it crosses 0.8
    // at t_b + ln((1 − 0.534)/(1 − 0.8))/2.
    let mut sys = LagWithEvent {
        lag: SteppedLag::new(true),
        level: 0.8,
    };
    let t_b = sys.lag.t_b;
    let yb = (-2.0 * t_b).exp();
    let t_cross = t_b + ((1.0 - yb) / (1.0 - 0.8)).ln() / 2.0;
    let bps = [t_b];
    let mut solver = Dopri5::new(options());
    // The first crossing is the decay through 0.8 before t_b: y = e^{−2t} = 0.8.
    let t_down = -(0.8f64.ln()) / 2.0;
    let mut t = 0.0;
    let mut y = [1.0];
    let mut found = Vec::new();
    loop {
        let sol = solver
            .solve_piecewise(&mut sys, t, &y, 2.0, &bps, |_| Control::Continue)
            .expect("integrates");
        t = sol.t;
        y = sol.y;
        match sol.reason {
            StopReason::Event { rising, .. } => found.push((t, rising)),
            _ => break,
        }
    }
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(
        (found[0].0 - t_down).abs() < 1e-9 && !found[0].1,
        "{found:?}"
    );
    assert!(
        (found[1].0 - t_cross).abs() < 1e-9 && found[1].1,
        "{found:?}"
    );
    assert_eq!(t, 2.0);
    assert!((y[0] - sys.lag.exact(1.0, 2.0)).abs() < 1e-8);
}
