//! Reference run for the SciPy cross-check (`bench/scipy_reference.py`): the linear coil-over
//! (thesis form) in the 1-DOF frame over the thesis bump (1 − cos, 10 mm × 20 mm, 1.3 m/s,
//! starting after the lead-in `sdu_sim::road::LEAD_IN_S`), 3 s, with the embedded default
//! unit (k = 43 200 N/m, c = 1000 N·s/m, m = 250 kg).
//!
//! Prints one JSON object on stdout: the problem's parameters, the body displacement and
//! velocity at t = 0.02, 0.05, 0.1, 0.5, 1.0, 2.0 and 3.0 s (from `simulate` sampled at
//! 1 kHz, which hits those times), the final state from `integrate_only`, and the time per
//! `integrate_only` solve with its solver statistics: the mean over `--reps` repetitions and
//! the median of the means of 20 batches (less sensitive to other load on the machine).
//!
//! Run: `cargo run --release -q -p sdu-sim --example coilover_reference -- [--rtol 1e-10]
//! [--atol 1e-12] [--reps 2000] [--method dopri5|dop853]`. Exit codes: 0 ok, 1 the run failed, 2 bad arguments.

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use sdu_model::floor::FloorProfile;
use sdu_ode::Tolerances;
use sdu_sim::road::{LEAD_IN_S, Road};
use sdu_sim::simulate::integrate_only;
use sdu_sim::{Concept, Form, FrameKind, RunSpec, simulate};
use serde_json::json;

/// Output times \[s\].
const TIMES_S: [f64; 7] = [0.02, 0.05, 0.1, 0.5, 1.0, 2.0, 3.0];
/// Sample rate that puts a sample on each output time \[Hz\].
const SAMPLE_RATE_HZ: f64 = 1000.0;

struct Args {
    rtol: f64,
    atol: f64,
    reps: u32,
    method: sdu_sim::method::Method,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        rtol: 1e-10,
        atol: 1e-12,
        reps: 2000,
        method: sdu_sim::method::Method::Dopri5,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("`{flag}` needs a value"))?;
        let num = || -> Result<f64, String> {
            value
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| format!("`{flag} {value}`: expected a positive number"))
        };
        match flag.as_str() {
            "--rtol" => a.rtol = num()?,
            "--method" => {
                a.method = value
                    .parse()
                    .map_err(|e| format!("unknown method `{value}`; {e}"))?
            }
            "--atol" => a.atol = num()?,
            "--reps" => {
                a.reps = value
                    .parse::<u32>()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| format!("`--reps {value}`: expected a positive integer"))?
            }
            other => {
                return Err(format!(
                    "unknown argument `{other}`; allowed: --rtol X, --atol X, --reps N, --method dopri5|dop853"
                ));
            }
        }
    }
    Ok(a)
}

fn run(args: &Args) -> Result<serde_json::Value, String> {
    let p = sdu_model::UnitParams::THESIS;
    let spec = RunSpec {
        sample_rate_hz: SAMPLE_RATE_HZ,
        tol: Tolerances {
            rtol: args.rtol,
            atol: args.atol,
        },
        method: args.method,
        ..RunSpec::thesis_bump(Concept::Coilover, Form::Thesis, FrameKind::OneDof)
    };
    let road = spec
        .road
        .build(&p, spec.speed_m_s)
        .map_err(|e| e.to_string())?;
    let (bump_start_m, bump_height_m, bump_length_m) = match road {
        Road::Analytic(FloorProfile::Bump {
            start_m,
            height_m,
            length_m,
        }) => (start_m, height_m, length_m),
        ref other => return Err(format!("expected the thesis bump, got {other:?}")),
    };

    // Samples from the full run.
    let r = simulate(&p, &spec).map_err(|e| e.to_string())?;
    let col = |n: &str| {
        r.series
            .column(n)
            .ok_or_else(|| format!("the run has no column `{n}`"))
    };
    let (t, z, v) = (col("time_s")?, col("body_z_m")?, col("body_v_m_s")?);
    let mut samples = Vec::new();
    for &tk in &TIMES_S {
        let k = (tk * SAMPLE_RATE_HZ).round() as usize;
        if k >= t.len() || (t[k] - tk).abs() > 1e-9 {
            return Err(format!("no sample at t = {tk} s"));
        }
        samples.push(json!({ "t_s": tk, "body_z_m": z[k], "body_v_m_s": v[k] }));
    }

    // Integration only: one solve for the final state, then the timing.
    let (y_end, stats) = integrate_only(&p, &spec, &road).map_err(|e| e.to_string())?;
    let warm = (args.reps / 10).max(1);
    for _ in 0..warm {
        black_box(integrate_only(black_box(&p), black_box(&spec), black_box(&road)).ok());
    }
    // Timed in up to 20 batches: the mean over all repetitions, and the median of the batch
    // means (robust against other load on the machine).
    let n_batches = args.reps.min(20);
    let mut batch_s = Vec::with_capacity(n_batches as usize);
    let mut total_s = 0.0;
    let mut done = 0;
    for b in 0..n_batches {
        let n = (args.reps - done) / (n_batches - b);
        let start = Instant::now();
        for _ in 0..n {
            black_box(integrate_only(black_box(&p), black_box(&spec), black_box(&road)).ok());
        }
        let e = start.elapsed().as_secs_f64();
        total_s += e;
        batch_s.push(e / f64::from(n));
        done += n;
    }
    let per_solve_s = total_s / f64::from(args.reps);
    batch_s.sort_by(f64::total_cmp);
    let median_s = batch_s[batch_s.len() / 2];

    Ok(json!({
        "problem": {
            "concept": spec.concept.name(),
            "form": spec.form.name(),
            "frame": spec.frame.name(),
            "stiffness_n_per_m": p.coilover.stiffness_n_per_m,
            "damping_n_s_per_m": p.coilover.damping_n_s_per_m,
            "sprung_mass_kg": p.sprung_mass_kg,
            "motion_ratio": p.motion_ratio,
            "speed_m_s": spec.speed_m_s,
            "lead_in_s": LEAD_IN_S,
            "bump_start_m": bump_start_m,
            "bump_height_m": bump_height_m,
            "bump_length_m": bump_length_m,
            "duration_s": spec.duration_s,
        },
        "rtol": args.rtol,
        "method": args.method,
        "atol": args.atol,
        "samples": samples,
        "simulate_stats": {
            "rhs_evals": r.stats.rhs_evals,
            "accepted_steps": r.stats.accepted_steps,
            "rejected_steps": r.stats.rejected_steps,
        },
        "integrate_only_final": { "t_s": spec.duration_s, "body_z_m": y_end[0], "body_v_m_s": y_end[1] },
        "timing": {
            "function": "sdu_sim::simulate::integrate_only",
            "reps": args.reps,
            "seconds_per_solve": per_solve_s,
            "seconds_per_solve_median_of_batches": median_s,
            "batches": n_batches,
            "rhs_evals": stats.rhs_evals,
            "accepted_steps": stats.accepted_steps,
            "rejected_steps": stats.rejected_steps,
        },
    }))
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("coilover_reference: {e}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(v) => match serde_json::to_string_pretty(&v) {
            Ok(s) => {
                println!("{s}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("coilover_reference: {e}");
                ExitCode::FAILURE
            }
        },
        Err(e) => {
            eprintln!("coilover_reference: {e}");
            ExitCode::FAILURE
        }
    }
}
