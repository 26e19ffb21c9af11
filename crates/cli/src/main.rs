//! `sdu` — the command-line tool of the SDU suspension-drive unit.
//!
//! Glue only: parse → load and validate the configuration → call a library → render.
//! Exit codes: 0 success; 1 a run failed (integration error, I/O); 2 bad input (arguments,
//! configuration, road grammar, input files); 130 interrupted by SIGINT/SIGTERM (`sweep`,
//! `sweep merge`: what was finished is kept, temporary files are removed). Errors go to
//! stderr; a panic is a bug.

#[macro_use]
mod output;
mod args;
mod cmd_bench_test;
mod cmd_compare;
mod cmd_config;
mod cmd_design;
mod cmd_frequency;
mod cmd_hil;
mod cmd_identify;
mod cmd_io;
mod cmd_optimise;
mod cmd_replay;
mod cmd_report;
mod cmd_run;
mod cmd_sil;
mod cmd_simulate;
mod cmd_strut;
mod cmd_sweep;
mod compare_args;
mod help_text;
mod message;
mod owned;
mod plots;
mod sil_run;
mod study_args;

use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

/// Software for the modular omnidirectional suspension-drive unit (SDU) of a 1000 kg AGV.
///
/// Simulates the five spring-damper concepts of the thesis (coil-over, air spring, servo,
/// hydro-pneumatic, oleo strut) in their published (`thesis`) and physically correct
/// (`physical`) forms, on quarter-car frames over floor inputs. The default unit is the
/// thesis unit, embedded; `sdu config show` prints it. `sdu sil` runs the controller against
/// the full-vehicle twin in named scenarios with pass criteria; `sdu report` puts the
/// comparison, the design tools and every scenario into one self-contained HTML file.
///
/// Concepts (--concept): coilover, airspring, servo, hydropneumatic, oleo.
/// Forms (--form): thesis (as published), physical (default).
/// Frames (--frame): 1dof (wheel follows the floor), 2dof (roller contact, default).
/// Floors (--road, metres): bump\[:H\[:L\]\], step\[:H\[:RISE\]\], ramp\[:H\[:L\]\],
///   sine\[:A\[:WAVELENGTH\]\], iso8608:A..H\[:SEED\], flat, din18202:2..4\[:SEED\],
///   factory:2..4\[:SEED\].
/// Exit codes: 0 success, 1 a run failed, 2 bad input, 130 interrupted (SIGINT/SIGTERM).
///
/// Examples:
///   sdu compare --out out                       five concepts over the thesis bump
///   sdu simulate --concept oleo --road bump --out out/oleo
///   sdu simulate --concept coilover --frame 1dof --form thesis --format json --out out/c
///   sdu simulate --concept oleo --set strut.oleo.orifice_radius_m=0.006 --out out/o6
///   sdu simulate --concept oleo --road flat --set unit.sprung_mass_kg=150 \
///        --load "0.2s:+100kg" --actuate "1s:fill=on; 1.04s:fill=off" --out out/fill
///   sdu strut static --load 150..350kg          ride height vs load, gas charge
///   sdu config schema                           every key with unit, range and source
///   sdu sil --scenario twist --out out/sil      SIL scenario: ±10 mm, all wheels in contact
///   sdu report --out out                        everything above in out/report.html
///   sdu io map                                  the PLC register map (Modbus TCP)
///   sdu bench-test --programme sine --amplitude 5mm --frequency 1,2 --out bench.csv
///                                               a strut bench record from the twin
///   sdu identify --data bench.csv --model oleo --fit strut.oleo.seal_friction_n
///                                               fit strut parameters to a bench record
#[derive(Parser, Debug)]
#[command(name = "sdu", version, about, long_about, verbatim_doc_comment)]
struct Cli {
    #[command(flatten)]
    global: GlobalOpts,
    #[command(subcommand)]
    command: Command,
}

/// Options every command accepts.
#[derive(Args, Debug, Clone)]
pub struct GlobalOpts {
    /// Unit configuration file (TOML) overlaid on the embedded thesis unit; any subset of keys.
    #[arg(long, global = true, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override one key, e.g. `--set unit.sprung_mass_kg=180` (repeatable; applied after --config).
    // Text: the loader (`sdu_config::Config::set`) reads it against the key's declaration,
    // after --config's file, and keeps it as the value's origin (`config show --origins`)
    // and in the reproduction commands as given.
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Output format of a command's stdout.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable table.
    Text,
    /// Markdown table.
    Markdown,
    /// One JSON object.
    Json,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate one concept over a floor input; writes timeseries.csv, metrics.json and SVG plots.
    Simulate(cmd_simulate::SimulateArgs),
    /// Run all five concepts and write one comparison table (text, Markdown, JSON) and overlay plots.
    Compare(compare_args::CompareArgs),
    /// Oleo strut calculations (static ride height, gas charge).
    #[command(subcommand)]
    Strut(cmd_strut::StrutCmd),
    /// Show the effective configuration or the key schema.
    #[command(subcommand)]
    Config(cmd_config::ConfigCmd),
    /// Sizing calculations of the thesis and rating checks (`sdu design all`); a failed check exits 1.
    Design(cmd_design::DesignArgs),
    /// The quarter car linearised: modes and transfer functions from the floor (Bode table, CSV, JSON).
    Frequency(cmd_frequency::FrequencyArgs),
    /// Grid or random sweeps over configuration keys, in parallel, to one CSV; `sdu sweep merge` joins shards.
    Sweep(cmd_sweep::SweepArgs),
    /// Constrained design search (CMA-ES) over configuration keys, every evaluation to a resumable sweep file.
    Optimise(cmd_optimise::OptimiseArgs),
    /// Software-in-the-loop scenarios (controller against the vehicle twin) with pass criteria; a FAIL exits 1.
    Sil(cmd_sil::SilArgs),
    /// Comparison, design tools and every SIL scenario in one self-contained HTML report.
    Report(cmd_report::ReportArgs),
    /// The controller's real I/O: the PLC register map (`sdu io map`).
    #[command(subcommand)]
    Io(cmd_io::IoCmd),
    /// The controller daemon on real I/O (Modbus TCP to the PLC), until SIGINT/SIGTERM.
    Run(cmd_run::RunArgs),
    /// Hardware in the loop without hardware: the twin behind the register map (`sdu hil serve`).
    #[command(subcommand)]
    Hil(cmd_hil::HilCmd),
    /// Replay a recording (MCAP) against the controller; the first tick whose outputs differ.
    Replay(cmd_replay::ReplayArgs),
    /// A strut bench record (CSV) generated from the twin: imposed stroke, force, gas pressure, noise.
    BenchTest(cmd_bench_test::BenchTestArgs),
    /// Fit strut parameters to a bench record; not identifiable or not converged exits 1.
    Identify(cmd_identify::IdentifyArgs),
}

/// An error with its exit code.
#[derive(Debug)]
pub struct Failure {
    /// 1 run failure, 2 bad input, 130 interrupted; 0 for a reader that went away
    /// (nothing to say).
    pub code: u8,
    /// What to print.
    pub error: anyhow::Error,
}

impl Failure {
    /// Bad input (exit 2).
    pub fn input(e: impl Into<anyhow::Error>) -> Self {
        Self {
            code: 2,
            error: e.into(),
        }
    }
    /// A run that failed (exit 1).
    pub fn run(e: impl Into<anyhow::Error>) -> Self {
        Self {
            code: 1,
            error: e.into(),
        }
    }
    /// Stopped by SIGINT/SIGTERM (exit 130, the shell's 128 + SIGINT), after keeping what
    /// was finished and removing temporary files.
    pub fn interrupted(e: impl Into<anyhow::Error>) -> Self {
        Self {
            code: 130,
            error: e.into(),
        }
    }
    /// Stdout's reader went away (`sdu … | head`): the command ends quietly, exit 0, with
    /// whatever files it already wrote complete.
    pub fn closed_pipe() -> Self {
        Self {
            code: 0,
            error: anyhow::anyhow!("stdout closed"),
        }
    }
}

/// Load the effective configuration from the global options.
pub fn load_config(g: &GlobalOpts) -> Result<sdu_config::Config, Failure> {
    let mut c = sdu_config::Config::thesis_default().map_err(Failure::run)?;
    if let Some(path) = &g.config {
        c.load_file(path).map_err(Failure::input)?;
    }
    for s in &g.set {
        c.set(s).map_err(Failure::input)?;
    }
    for w in c.warnings() {
        output::stderr(&format!("warning: {w}\n"));
    }
    Ok(c)
}

fn main() -> ExitCode {
    // The doc comments' escapes for rustdoc (`\[s\]`) removed from the help (help_text.rs).
    let mut cmd = help_text::unescaped(Cli::command());
    let parsed = cmd
        .try_get_matches_from_mut(std::env::args_os())
        .and_then(|mut m| Cli::from_arg_matches_mut(&mut m).map_err(|e| e.format(&mut cmd)));
    let cli = match parsed {
        Ok(c) => c,
        Err(e) => {
            if !e.use_stderr() {
                // --help and --version: to stdout, a closed pipe is not an error.
                let _ = output::stdout(&e.render().to_string());
                return ExitCode::SUCCESS;
            }
            output::stderr(&message::tidy(&e.render().to_string()));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Simulate(a) => cmd_simulate::run(&cli.global, &a),
        Command::Compare(a) => cmd_compare::run(&cli.global, &a),
        Command::Config(c) => cmd_config::run(&cli.global, &c),
        Command::Strut(c) => cmd_strut::run(&cli.global, &c),
        Command::Design(a) => cmd_design::run(&cli.global, &a),
        Command::Frequency(a) => cmd_frequency::run(&cli.global, &a),
        Command::Sweep(a) => cmd_sweep::run(&cli.global, &a),
        Command::Optimise(a) => cmd_optimise::run(&cli.global, &a),
        Command::Sil(a) => cmd_sil::run(&cli.global, &a),
        Command::Report(a) => cmd_report::run(&cli.global, &a),
        Command::Io(c) => cmd_io::run(&cli.global, &c),
        Command::Run(a) => cmd_run::run(&cli.global, &a),
        Command::Hil(c) => cmd_hil::run(&cli.global, &c),
        Command::Replay(a) => cmd_replay::run(&cli.global, &a),
        Command::BenchTest(a) => cmd_bench_test::run(&cli.global, &a),
        Command::Identify(a) => cmd_identify::run(&cli.global, &a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) if f.code == 0 => ExitCode::SUCCESS,
        Err(f) => {
            output::stderr(&message::tidy(&format!("error: {:#}\n", f.error)));
            ExitCode::from(f.code)
        }
    }
}
