//! Criterion benchmark of issue 12's goals, as ratios within one run: the 1-DOF coil-over
//! (thesis form) over the thesis bump, 3 s at 1.3 m/s, DOPRI5 at rtol 1e-6 / atol 1e-9.
//!
//! - `sweep_run/reference-differential-equations-dopri5`: the same equations solved by
//!   `differential-equations` 0.7.0's DOPRI5 (a dev-dependency of this benchmark only), with
//!   the same treatment of the bump edges as ours: one solve per piece between the floor's
//!   breakpoints, the floor evaluated on that piece's branch (`Road::at_time_on`), default
//!   step-size control, only the final state kept. Before timing, its final state is checked
//!   against ours (the same problem).
//! - `sweep_run/bare-solve`: [`sdu_sim::simulate::integrate_only`] — integration only.
//! - `sweep_run/sweep-run`: what `sdu sweep` does per run — the swept keys set on the base
//!   tree ([`sdu_config::Config::swept`], ranges and rules checked) and the run with its
//!   samples (10 kHz) streamed into the metrics ([`sdu_sim::simulate::simulate_metrics`]).
//! - `sweep_run/sweep-run-100hz`: the same at a 100 Hz sample rate (the cost of the samples).
//! - `sweep_run/simulate`: [`sdu_sim::simulate`], every sample stored (what `sdu simulate`
//!   does).
//!
//! At the end the ratios of the medians are printed (`ratio A / B = …`) from criterion's
//! estimates. Run: `cargo bench -p sdu-config --bench sweep_run` (about a minute).

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;
use differential_equations::prelude::*;
use sdu_model::UnitParams;
use sdu_ode::Tolerances;
use sdu_sim::method::Method as SduMethod;
use sdu_sim::road::Road;
use sdu_sim::simulate::{MetricsScratch, integrate_only, simulate_metrics};
use sdu_sim::{Concept, Form, FrameKind, RunSpec, simulate};

const TOL: Tolerances = Tolerances {
    rtol: 1e-6,
    atol: 1e-9,
};

fn spec(rate_hz: f64) -> RunSpec {
    RunSpec {
        tol: TOL,
        method: SduMethod::Dopri5,
        sample_rate_hz: rate_hz,
        ..RunSpec::thesis_bump(Concept::Coilover, Form::Thesis, FrameKind::OneDof)
    }
}

/// The 1-DOF linear quarter car of the thesis form (SPEC §2.2, eq. A.8): the body on a
/// spring-damper whose lower end follows the floor, `m·a_b = k·(z_w − z_b) + c·(v_w − v_b)`
/// (motion ratio 1, no inertance), the floor on one piece's branch.
struct Reference<'a> {
    road: &'a Road,
    speed_m_s: f64,
    branch_t_s: f64,
    m_kg: f64,
    k_n_per_m: f64,
    c_n_s_per_m: f64,
    /// Right-hand-side calls (printed beside ours: the same problem, the step counts).
    calls: &'a std::cell::Cell<u64>,
}

impl ODE<f64, [f64; 2]> for Reference<'_> {
    fn diff(&self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        self.calls.set(self.calls.get() + 1);
        let w = self.road.at_time_on(t, self.branch_t_s, self.speed_m_s);
        dydt[0] = y[1];
        dydt[1] =
            (self.k_n_per_m * (w.z_m - y[0]) + self.c_n_s_per_m * (w.v_m_s - y[1])) / self.m_kg;
    }
}

/// Keeps nothing: the final state is the solver's last step.
struct Nothing;

impl Solout<f64, [f64; 2]> for Nothing {
    fn solout<I>(
        &mut self,
        t_curr: f64,
        _t_prev: f64,
        y_curr: &[f64; 2],
        _y_prev: &[f64; 2],
        _interpolator: &mut I,
        solution: &mut Solution<f64, [f64; 2]>,
    ) -> ControlFlag<f64, [f64; 2]>
    where
        I: Interpolation<f64, [f64; 2]> + ?Sized,
    {
        solution.t.clear();
        solution.y.clear();
        solution.push(t_curr, *y_curr);
        ControlFlag::Continue
    }
}

/// The reference solve, piece by piece between the breakpoints; the final state.
fn reference(p: &UnitParams, road: &Road, s: &RunSpec, calls: &std::cell::Cell<u64>) -> [f64; 2] {
    let mut bp = [0.0; 4];
    let n = road.breakpoint_times_into(s.speed_m_s, &mut bp);
    let mut stops: Vec<f64> = bp[..n]
        .iter()
        .copied()
        .filter(|&b| b > 0.0 && b < s.duration_s)
        .collect();
    stops.push(s.duration_s);
    let start = road.at_time_on(0.0, 0.5 * stops[0], s.speed_m_s);
    let (mut t, mut y) = (0.0, [start.z_m, start.v_m_s]);
    for stop in stops {
        let sys = Reference {
            road,
            speed_m_s: s.speed_m_s,
            branch_t_s: 0.5 * (t + stop),
            m_kg: p.sprung_mass_kg,
            k_n_per_m: p.coilover.stiffness_n_per_m,
            c_n_s_per_m: p.coilover.damping_n_s_per_m,
            calls,
        };
        let sol = IVP::ode(&sys, t, stop, y)
            .method(ExplicitRungeKutta::dopri5().rtol(TOL.rtol).atol(TOL.atol))
            .solout(Nothing)
            .solve()
            .expect("the reference solves");
        if let Ok((tf, yf)) = sol.last() {
            (t, y) = (*tf, *yf);
        }
    }
    y
}

fn main() {
    let cfg = sdu_config::Config::thesis_default().expect("the embedded configuration");
    let p = *cfg.unit();
    let s10k = spec(10_000.0);
    let s100 = spec(100.0);
    let road = s10k.road.build(&p, s10k.speed_m_s).expect("the bump");
    let keys = cfg
        .sweep_keys(&[
            "strut.coilover.stiffness_n_per_m",
            "strut.coilover.damping_n_s_per_m",
        ])
        .expect("keys");
    let values = [p.coilover.stiffness_n_per_m, p.coilover.damping_n_s_per_m];

    // The same problem: the reference's final state against ours.
    let (ours, st) = integrate_only(&p, &s10k, &road).expect("our solve");
    let calls = std::cell::Cell::new(0);
    let theirs = reference(&p, &road, &s10k, &calls);
    let diff = (ours[0] - theirs[0]).abs().max((ours[1] - theirs[1]).abs());
    println!(
        "final state: ours {ours:?} ({} RHS calls, {} steps), differential-equations {theirs:?} ({} RHS calls); largest difference {diff:.2e}",
        st.rhs_evals,
        st.accepted_steps + st.rejected_steps,
        calls.get()
    );
    assert!(diff < 1e-6, "not the same problem: {diff}");

    let mut c = Criterion::default()
        .configure_from_args()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    {
        let mut g = c.benchmark_group("sweep_run");
        g.bench_function("reference-differential-equations-dopri5", |b| {
            b.iter(|| reference(black_box(&p), black_box(&road), black_box(&s10k), &calls))
        });
        g.bench_function("bare-solve", |b| {
            b.iter(|| integrate_only(black_box(&p), black_box(&s10k), black_box(&road)))
        });
        let mut scratch = MetricsScratch::default();
        g.bench_function("sweep-run", |b| {
            b.iter(|| {
                let params = cfg.swept(&keys, black_box(&values)).expect("valid");
                simulate_metrics(&params.unit, black_box(&s10k), &mut scratch).expect("runs")
            })
        });
        g.bench_function("sweep-run-100hz", |b| {
            b.iter(|| {
                let params = cfg.swept(&keys, black_box(&values)).expect("valid");
                simulate_metrics(&params.unit, black_box(&s100), &mut scratch).expect("runs")
            })
        });
        g.bench_function("simulate", |b| {
            b.iter(|| simulate(black_box(&p), black_box(&s10k)).expect("runs"))
        });
        g.finish();
    }
    c.final_summary();
    print_ratios();
}

/// The median of one case from criterion's estimates \[ns\].
fn median_ns(dir: &std::path::Path, case: &str) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join(case).join("new/estimates.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["median"]["point_estimate"].as_f64()
}

fn print_ratios() {
    // Criterion writes below the target directory.
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    let dir = target.join("criterion/sweep_run");
    let m = |c: &str| median_ns(&dir, c);
    let reference = "reference-differential-equations-dopri5";
    for (a, b, goal) in [
        ("bare-solve", reference, "goal ≤ 1.0"),
        ("sweep-run", "bare-solve", "goal ≤ 1.5"),
        ("sweep-run-100hz", "bare-solve", "samples at 100 Hz"),
        ("simulate", "bare-solve", "every sample stored"),
    ] {
        match (m(a), m(b)) {
            (Some(x), Some(y)) => println!(
                "ratio {a} / {b} = {:.2} ({:.1} µs / {:.1} µs; {goal})",
                x / y,
                x / 1e3,
                y / 1e3
            ),
            _ => println!("ratio {a} / {b}: no estimates in {}", dir.display()),
        }
    }
}
