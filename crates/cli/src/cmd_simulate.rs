//! `sdu simulate`: one concept, one floor.

use crate::args::{
    Given, RoadArg, check_numbers, given, parse_concept, parse_form, parse_frame, parse_method,
    parse_road, sim_failure,
};
use crate::output::{ensure_dir, metrics_json, write_atomic, write_csv};
use crate::{Failure, Format, GlobalOpts, load_config, plots};
use clap::Args;
use sdu_ode::Tolerances;
use sdu_sim::actuation::{
    ActuatorCommand, LoadStep, parse_actuation, parse_actuation_grammar, parse_load,
};
use sdu_sim::{Concept, Form, FrameKind, RunResult, RunSpec, simulate};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Spring-damper concept.
    #[arg(long, value_parser = parse_concept())]
    pub concept: Concept,
    /// Model form: `thesis` (as published) or `physical` (correct nonlinear physics).
    #[arg(long, value_parser = parse_form(), default_value = "physical")]
    pub form: Form,
    /// Quarter-car frame: `1dof` (wheel follows the floor, thesis) or `2dof` (roller contact).
    #[arg(long, value_parser = parse_frame(), default_value = "2dof")]
    pub frame: FrameKind,
    /// Floor: bump\[:H\[:L\]\], step\[:H\[:RISE\]\], ramp\[:H\[:L\]\], sine\[:A\[:WAVELENGTH\]\], iso8608:A..H\[:SEED\], flat, din18202:2..4\[:SEED\] (DIN 18202 table 3 row), factory:2..4\[:SEED\] (that floor with joints, cracks, a threshold and a cable cover) (metres).
    #[arg(long, value_parser = parse_road, default_value = "bump")]
    pub road: RoadArg,
    /// Travel speed [m/s]; default `vehicle.max_speed_m_s` (1.3 m/s).
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Simulated time \[s\].
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Output sample rate \[Hz\].
    #[arg(long, default_value_t = 10_000.0, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// Integrator relative tolerance.
    #[arg(long, default_value_t = 1e-8, allow_negative_numbers = true)]
    pub rtol: f64,
    /// Integration method: dopri5 (default; kinks and events) or dop853 (tight tolerances).
    #[arg(long, value_parser = parse_method, default_value = "dopri5")]
    pub method: sdu_sim::method::Method,
    /// Actuator script for the oleo strut (physical form), e.g.
    /// "0.5s:fill=on; 2.5s:fill=off; 3s:plunger=150". Actions: fill=on|off, vent=on|off,
    /// plunger=STEPS (0 = full open .. travel), stepper=on|off; times in s or ms.
    // Two stages: clap reads the grammar; the plunger targets' range, the travel of the
    // configuration (`plunger.travel_m`, --config/--set), is checked once it is loaded.
    #[arg(long, allow_hyphen_values = true, value_parser = given(actuation_grammar))]
    pub actuate: Option<Given<Vec<ActuatorCommand>>>,
    /// Load steps on the sprung mass, e.g. "1s:+100kg; 4s:=250kg" (+ add, - remove, = set).
    #[arg(long, allow_hyphen_values = true, value_parser = load_script)]
    pub load: Option<LoadScript>,
    /// Output directory (timeseries.csv, metrics.json, *.svg; on an ISO 8608 floor also
    /// psd.csv and psd.svg: body-acceleration and contact-force PSDs by Welch's method).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Format of the summary on stdout.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// A `--load` script, parsed (its steps in their order).
#[derive(Clone, Debug)]
pub struct LoadScript(pub Vec<LoadStep>);

/// `--load`: where and what is wrong (clap names the option and the value).
fn load_script(s: &str) -> Result<LoadScript, String> {
    parse_load(s).map(LoadScript).map_err(|e| e.detail())
}

/// `--actuate`'s grammar, the travel left to the configuration (see [`SimulateArgs`]).
fn actuation_grammar(s: &str) -> Result<Vec<ActuatorCommand>, String> {
    parse_actuation_grammar(s).map_err(|e| e.detail())
}

/// A script option's error: the option and its value, then where and what is wrong.
fn script_failure(option: &str, e: sdu_sim::actuation::ScriptError) -> Failure {
    Failure::input(anyhow::anyhow!(
        "{option} \"{}\": {}",
        e.excerpt,
        e.detail()
    ))
}

fn fmt_opt(v: Option<f64>, scale: f64, digits: usize) -> String {
    v.map_or("-".into(), |x| format!("{:.*}", digits, x * scale))
}

/// Text summary of one run.
pub fn summary_text(r: &RunResult) -> String {
    let m = &r.metrics;
    let mut s = format!(
        "{} ({} form, {} frame) over {} at {} m/s, {} s\n",
        r.spec.concept.name(),
        r.spec.form.name(),
        r.spec.frame.name(),
        r.road_label,
        r.spec.speed_m_s,
        r.spec.duration_s
    );
    let rows: Vec<(&str, String)> = vec![
        (
            "peak body displacement",
            format!("{:.3} mm", m.peak_body_displacement_m * 1e3),
        ),
        (
            "peak wheel displacement",
            format!("{:.3} mm", m.peak_wheel_displacement_m * 1e3),
        ),
        (
            "peak body velocity",
            format!("{:.4} m/s", m.peak_body_velocity_m_s),
        ),
        (
            "peak wheel velocity",
            format!("{:.4} m/s", m.peak_wheel_velocity_m_s),
        ),
        (
            "peak body acceleration",
            format!("{:.2} m/s²", m.peak_body_acceleration_m_s2),
        ),
        (
            "peak wheel acceleration",
            format!("{:.1} m/s²", m.peak_wheel_acceleration_m_s2),
        ),
        (
            "isolation displacement / velocity / acceleration",
            format!(
                "{:.1} / {:.1} / {:.1} %",
                m.isolation_displacement_pct,
                m.isolation_velocity_pct,
                m.isolation_acceleration_pct
            ),
        ),
        (
            "settling time (2 %)",
            match (m.settling_time_s, m.settled) {
                (Some(t), Some(true)) => format!("{t:.3} s"),
                (Some(t), _) => format!("> {t:.3} s (not settled)"),
                _ => "-".into(),
            },
        ),
        (
            "RMS body acceleration",
            format!("{:.3} m/s²", m.rms_body_acceleration_m_s2),
        ),
        (
            "max stroke (from static)",
            format!("{:.3} mm", m.max_stroke_m * 1e3),
        ),
        (
            "min / max contact force",
            format!(
                "{} / {} N",
                fmt_opt(m.min_contact_force_n, 1.0, 0),
                fmt_opt(m.max_contact_force_n, 1.0, 0)
            ),
        ),
        (
            "contact lost",
            m.contact_lost
                .map_or("-".into(), |b| if b { "YES".into() } else { "no".into() }),
        ),
        (
            "pressure static / min / max (gauge)",
            format!(
                "{} / {} / {} bar",
                fmt_opt(m.static_pressure_bar, 1.0, 2),
                fmt_opt(m.min_pressure_bar, 1.0, 2),
                fmt_opt(m.max_pressure_bar, 1.0, 2)
            ),
        ),
        (
            "gas pressure min / max (gauge)",
            format!(
                "{} / {} bar",
                fmt_opt(m.min_gas_pressure_bar, 1.0, 2),
                fmt_opt(m.max_gas_pressure_bar, 1.0, 2)
            ),
        ),
        (
            "cavitation / end stop",
            format!("{} / {}", m.cavitation, m.end_stop_contact),
        ),
    ];
    for (k, v) in rows {
        s.push_str(&format!("  {k:<50} {v}\n"));
    }
    if let (Some(t), Some(w), Some(i)) = (
        m.peak_motor_torque_n_m,
        m.peak_motor_speed_rpm,
        m.peak_motor_current_a,
    ) {
        s.push_str(&format!(
            "  {:<50} {t:.3} N·m / {w:.1} rpm / {i:.2} A\n",
            "servo peak torque / speed / current"
        ));
    }
    s.push_str(&format!(
        "  {:<50} {} accepted, {} rejected, {} RHS calls; {} events\n",
        "integrator",
        r.stats.accepted_steps,
        r.stats.rejected_steps,
        r.stats.rhs_evals,
        r.events.len()
    ));
    s
}

pub fn run(g: &GlobalOpts, a: &SimulateArgs) -> Result<(), Failure> {
    crate::output::check_outputs(
        g,
        &[("--out", a.out.as_deref(), crate::output::OutKind::Dir)],
        &[],
    )?;
    let cfg = load_config(g)?;
    let p = *cfg.unit();
    let speed = a.speed.unwrap_or(p.vehicle.max_speed_m_s);
    check_numbers(speed, a.duration, a.sample_rate, a.rtol)?;
    let spec = RunSpec {
        concept: a.concept,
        form: a.form,
        frame: a.frame,
        road: a.road.spec.clone(),
        speed_m_s: speed,
        duration_s: a.duration,
        sample_rate_hz: a.sample_rate,
        tol: Tolerances {
            rtol: a.rtol,
            atol: a.rtol * 1e-2,
        },
        method: a.method,
        // The second stage: the grammar was clap's, the travel is the configuration's.
        actuation: match &a.actuate {
            Some(script) => parse_actuation(&script.text, p.plunger.travel_steps())
                .map_err(|e| script_failure("--actuate", e))?,
            None => Vec::new(),
        },
        load_steps: a.load.as_ref().map(|l| l.0.clone()).unwrap_or_default(),
    };
    let r = simulate(&p, &spec).map_err(|e| sim_failure(e, &a.road))?;
    let json = metrics_json(&r);
    if let Some(dir) = &a.out {
        // Everything that can refuse the run before any file is written: a failed run leaves
        // an earlier run's files as they were.
        let psd = run_psd(&r)?;
        ensure_dir(dir).map_err(Failure::run)?;
        write_csv(&dir.join("timeseries.csv"), &r).map_err(Failure::run)?;
        let text = serde_json::to_string_pretty(&json).map_err(Failure::run)?;
        write_atomic(&dir.join("metrics.json"), format!("{text}\n").as_bytes())
            .map_err(Failure::run)?;
        plots::write_run(dir, &r).map_err(Failure::run)?;
        write_psd(dir, &r, psd.as_ref())?;
    }
    match a.format {
        Format::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&json).map_err(Failure::run)?
        ),
        Format::Text | Format::Markdown => {
            out!("{}", summary_text(&r));
            if let Some(dir) = &a.out {
                outln!("  written to {}", dir.display());
            }
        }
    }
    Ok(())
}

/// On an ISO 8608 floor, the body-acceleration and contact-force PSDs (`sdu_sim::psd`);
/// `None` on any other floor; refused (exit 2) where the run is too short for one.
fn run_psd(r: &sdu_sim::RunResult) -> Result<Option<sdu_sim::psd::RunPsd>, Failure> {
    if !matches!(r.spec.road, sdu_sim::RoadSpec::Iso8608(..)) {
        return Ok(None);
    }
    sdu_sim::psd::run_psd(r).map(Some).map_err(|e| match e {
        sdu_sim::psd::PsdError::TooShort { .. } => {
            Failure::input(anyhow::anyhow!("--duration × --sample-rate: {e}"))
        }
        e => Failure::run(e),
    })
}

/// The PSDs `psd` as `psd.csv` and `psd.svg` in `dir`; without (not an ISO 8608 floor) an
/// earlier run's are removed.
fn write_psd(
    dir: &std::path::Path,
    r: &sdu_sim::RunResult,
    psd: Option<&sdu_sim::psd::RunPsd>,
) -> Result<(), Failure> {
    let files = ["psd.csv", "psd.svg"];
    let Some(p) = psd else {
        for f in files {
            let path = dir.join(f);
            if path.exists() {
                std::fs::remove_file(&path).map_err(|e| {
                    Failure::run(anyhow::anyhow!(
                        "cannot remove stale {}: {e}",
                        path.display()
                    ))
                })?;
            }
        }
        return Ok(());
    };
    let mut s = String::from("frequency_hz,body_a_psd_m2_s4_per_hz,contact_force_psd_n2_per_hz\n");
    for ((f, a), c) in p
        .frequency_hz
        .iter()
        .zip(&p.body_a_psd_m2_s4_per_hz)
        .zip(&p.contact_force_psd_n2_per_hz)
    {
        s.push_str(&format!(
            "{},{},{}\n",
            sdu_model::CsvNumber(*f),
            sdu_model::CsvNumber(*a),
            sdu_model::CsvNumber(*c)
        ));
    }
    write_atomic(&dir.join(files[0]), s.as_bytes()).map_err(Failure::run)?;
    let svg = sdu_assessment::figures::psd_figure(p, &r.road_label).map_err(Failure::run)?;
    write_atomic(&dir.join(files[1]), svg.as_bytes()).map_err(Failure::run)?;
    Ok(())
}
