//! Restarting after a call that reached its end (`restart_step`): a system integrated in
//! short segments, as a plant whose inputs are held between controller ticks is. Each call
//! would otherwise choose its first step afresh (an extra evaluation, and a trial step that
//! is often rejected), or start from the short step that landed on the last segment's end.

mod common;

use common::{Oscillator, max_abs_diff};
use sdu_ode::{Control, Dop853, Dopri5, Dopri5Options, Tolerances};

const TOL: Tolerances = Tolerances {
    rtol: 1e-8,
    atol: 1e-10,
};

/// Segments of `seg_s` up to `t_end_s`; each call starts with `first(previous solver)`.
/// Returns the final state, the RHS evaluations and the rejected steps.
fn segments(seg_s: f64, t_end_s: f64, carry: bool) -> ([f64; 2], u64, u64) {
    let mut sys = Oscillator::standard();
    let mut solver = Dopri5::<2>::new(Dopri5Options {
        tol: TOL,
        ..Dopri5Options::default()
    });
    let (mut t, mut y) = (0.0, sys.y0());
    let (mut evals, mut rejected) = (0, 0);
    let mut k = 1;
    while t < t_end_s {
        let h = solver.restart_step();
        solver.set_options(Dopri5Options {
            tol: TOL,
            h_initial_s: (carry && h.is_finite()).then_some(h),
            ..Dopri5Options::default()
        });
        let stop = (k as f64 * seg_s).min(t_end_s);
        let sol = solver
            .solve(&mut sys, t, &y, stop, |_| Control::Continue)
            .expect("solves");
        (t, y) = (sol.t, sol.y);
        evals += sol.stats.rhs_evals;
        rejected += sol.stats.rejected;
        k += 1;
    }
    (y, evals, rejected)
}

#[test]
fn the_restart_step_is_the_proposal_the_last_step_was_shortened_from() {
    let mut sys = Oscillator::standard();
    let y0 = sys.y0();
    let opts = Dopri5Options {
        tol: TOL,
        ..Dopri5Options::default()
    };
    let mut solver = Dopri5::<2>::new(opts);
    assert!(solver.restart_step().is_nan(), "NaN before any step");
    // The controller's steps over 1 s.
    let mut widths = Vec::new();
    solver
        .solve(&mut sys, 0.0, &y0, 1.0, |d| {
            widths.push(d.t_end() - d.t_start());
            Control::Continue
        })
        .expect("solves");
    // End a run a tenth of the way into step k: its last step is shortened to a tenth of
    // what the controller proposed, and the steps before it are the same.
    let k = widths.len() / 2;
    let t_end = widths[..k].iter().sum::<f64>() + 0.1 * widths[k];
    let mut solver = Dopri5::<2>::new(opts);
    let mut last = 0.0;
    solver
        .solve(&mut sys, 0.0, &y0, t_end, |d| {
            last = d.t_end() - d.t_start();
            Control::Continue
        })
        .expect("solves");
    assert!((last - 0.1 * widths[k]).abs() < 1e-9 * widths[k], "{last}");
    let r = solver.restart_step();
    assert!(
        (r - widths[k]).abs() < 1e-9 * widths[k],
        "{r} vs {}",
        widths[k]
    );
    // The suggested step follows from the short one (at most 10× it).
    assert!(solver.suggested_step() <= 10.0 * last * (1.0 + 1e-12));
    assert!(solver.suggested_step() < r);
}

#[test]
fn segments_restarted_with_it_keep_the_accuracy_and_save_evaluations() {
    // 1 ms segments over 2 s (2000 calls), like the SIL's controller ticks.
    let exact = Oscillator::standard().exact(2.0);
    let (fresh, fresh_evals, fresh_rejected) = segments(1e-3, 2.0, false);
    let (carried, carried_evals, carried_rejected) = segments(1e-3, 2.0, true);
    assert!(max_abs_diff(&fresh, &exact) < 1e-7, "{fresh:?}");
    assert!(max_abs_diff(&carried, &exact) < 1e-7, "{carried:?}");
    // Fresh: an initial-step evaluation per call. Carried: none, and no more rejections.
    assert!(
        carried_evals < fresh_evals,
        "carried {carried_evals}, fresh {fresh_evals}"
    );
    assert!(carried_rejected <= fresh_rejected);
}

#[test]
fn dop853_has_it_too() {
    let mut sys = Oscillator::standard();
    let y0 = sys.y0();
    let mut solver = Dop853::<2>::new(Dopri5Options {
        tol: TOL,
        ..Dopri5Options::default()
    });
    let mut widths = Vec::new();
    solver
        .solve(&mut sys, 0.0, &y0, 1.0, |d| {
            widths.push(d.t_end() - d.t_start());
            Control::Continue
        })
        .expect("solves");
    let last = widths.pop().expect("steps");
    let r = solver.restart_step();
    assert!(r.is_finite() && r >= last, "{r} vs last {last}");
}
