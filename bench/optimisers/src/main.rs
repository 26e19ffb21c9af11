//! Evaluations to reach a tolerance, and success over seeds, of three optimisers on test
//! functions with a known optimum. Run:
//! `cargo run --release --manifest-path bench/optimisers/Cargo.toml`
//! (the table is docs/optimise.md's).

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use cmaes::{CMAESOptions, DVector};
use rand::{Rng, SeedableRng};
use std::cell::Cell;

/// Budget of evaluations per run.
const BUDGET: usize = 20_000;
/// Seeds per (function, method).
const SEEDS: u64 = 20;
/// Fitness of an infeasible point, `INFEASIBLE * (1 + violation)`: above every feasible
/// value, ordered by violation (Deb's feasibility rule as one scalar, exact under rank-based
/// selection), as sdu-study's optimiser does it.
const INFEASIBLE: f64 = 1e100;
/// Fitness of a point outside the box, `OUTSIDE * (1 + distance)` (not evaluated).
const OUTSIDE: f64 = 1e280;

struct Test {
    name: &'static str,
    dim: usize,
    /// Search box (each coordinate).
    lo: f64,
    hi: f64,
    /// Known optimum value.
    best: f64,
    /// Success: feasible and f - best <= tol.
    tol: f64,
    /// (objective, constraint violation >= 0).
    f: fn(&[f64]) -> (f64, f64),
}

fn rosenbrock(x: &[f64]) -> (f64, f64) {
    let f = x
        .windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
        .sum();
    (f, 0.0)
}

/// min (x-2)^2 + (y-1)^2 s.t. x + y <= 2: optimum (1.5, 0.5), value 0.5, the constraint active.
fn constrained_quadratic(x: &[f64]) -> (f64, f64) {
    let f = (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2);
    (f, (x[0] + x[1] - 2.0).max(0.0))
}

/// Counts evaluations and remembers the first one that reached the tolerance.
struct Counted<'a> {
    t: &'a Test,
    evals: Cell<usize>,
    hit: Cell<Option<usize>>,
}

impl Counted<'_> {
    fn fitness(&self, x: &[f64]) -> f64 {
        let out = x
            .iter()
            .map(|&v| (self.t.lo - v).max(0.0) + (v - self.t.hi).max(0.0));
        let outside: f64 = out.sum();
        if outside > 0.0 {
            // Not an evaluation: nothing is simulated outside the box.
            return OUTSIDE * (1.0 + outside);
        }
        let n = self.evals.get() + 1;
        self.evals.set(n);
        let (f, viol) = (self.t.f)(x);
        if viol > 0.0 {
            return INFEASIBLE * (1.0 + viol);
        }
        if self.hit.get().is_none() && f - self.t.best <= self.t.tol {
            self.hit.set(Some(n));
        }
        f
    }
}

// argmin's CostFunction takes &self; the counter is a Cell, so the problem is not Sync and
// argmin's (sequential) executor is used, as a like-for-like count.
struct Cost<'a>(&'a Counted<'a>);
impl CostFunction for Cost<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, Error> {
        Ok(self.0.fitness(p))
    }
}

fn start(t: &Test, seed: u64) -> Vec<f64> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    // A start in the box's central half, away from the optimum.
    let (c, h) = ((t.lo + t.hi) / 2.0, (t.hi - t.lo) / 4.0);
    (0..t.dim)
        .map(|_| c + h * (2.0 * rng.random::<f64>() - 1.0))
        .collect()
}

fn nelder_mead(c: &Counted, seed: u64) {
    let x0 = start(c.t, seed);
    let step = (c.t.hi - c.t.lo) / 10.0;
    let mut simplex = vec![x0.clone()];
    for i in 0..c.t.dim {
        let mut x = x0.clone();
        x[i] += step;
        simplex.push(x);
    }
    let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-14) else {
        return;
    };
    let _ = Executor::new(Cost(c), solver)
        .configure(|s| s.max_iters(BUDGET as u64))
        .run();
}

fn particle_swarm(c: &Counted, seed: u64) {
    let lo = vec![c.t.lo; c.t.dim];
    let hi = vec![c.t.hi; c.t.dim];
    let solver = ParticleSwarm::new((lo, hi), 40)
        .with_rng_generator(rand::rngs::StdRng::seed_from_u64(seed));
    let _ = Executor::new(Cost(c), solver)
        .configure(|s| s.max_iters((BUDGET / 40) as u64))
        .run();
}

fn cma_es(c: &Counted, seed: u64) {
    let x0 = start(c.t, seed);
    let sigma = (c.t.hi - c.t.lo) / 4.0;
    let Ok(mut s) = CMAESOptions::new(DVector::from_vec(x0), sigma)
        .seed(seed)
        .max_function_evals(BUDGET)
        .fun_target(c.t.best + c.t.tol)
        .build(|x: &DVector<f64>| c.fitness(x.as_slice()))
    else {
        return;
    };
    let _ = s.run();
}

/// One optimiser: a run on a counted test function from a seed.
type Method = fn(&Counted, u64);

fn main() {
    let tests = [
        Test {
            name: "Rosenbrock 2-D",
            dim: 2,
            lo: -5.0,
            hi: 5.0,
            best: 0.0,
            tol: 1e-8,
            f: rosenbrock,
        },
        Test {
            name: "Rosenbrock 4-D",
            dim: 4,
            lo: -5.0,
            hi: 5.0,
            best: 0.0,
            tol: 1e-8,
            f: rosenbrock,
        },
        Test {
            name: "quadratic, x+y<=2 active",
            dim: 2,
            lo: -5.0,
            hi: 5.0,
            best: 0.5,
            tol: 1e-6,
            f: constrained_quadratic,
        },
    ];
    let methods: [(&str, Method); 3] = [
        ("argmin Nelder-Mead", nelder_mead),
        ("argmin particle swarm (40)", particle_swarm),
        ("cmaes CMA-ES", cma_es),
    ];
    println!("budget {BUDGET} evaluations, seeds 0..{SEEDS}");
    println!("| function | method | success | evals to tol: median | max | evals used (median) |");
    println!("|---|---|---|---|---|---|");
    for t in &tests {
        for (name, run) in methods {
            let mut hits = Vec::new();
            let mut used = Vec::new();
            for seed in 0..SEEDS {
                let c = Counted {
                    t,
                    evals: Cell::new(0),
                    hit: Cell::new(None),
                };
                run(&c, seed);
                used.push(c.evals.get());
                if let Some(h) = c.hit.get() {
                    hits.push(h);
                }
            }
            hits.sort_unstable();
            used.sort_unstable();
            let med = |v: &[usize]| {
                v.get(v.len() / 2)
                    .map_or("—".to_string(), |m| m.to_string())
            };
            let max = hits.last().map_or("—".to_string(), |m| m.to_string());
            println!(
                "| {} | {} | {}/{} | {} | {} | {} |",
                t.name,
                name,
                hits.len(),
                SEEDS,
                med(&hits),
                max,
                med(&used)
            );
        }
    }
}
