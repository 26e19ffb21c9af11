//! The arguments of `sdu compare`, and the comparison they describe: `sdu report` runs the
//! comparison that `sdu compare` runs when given none, read from these definitions (one
//! declaration of the defaults), without importing the command.

use crate::args::{RoadArg, check_numbers, parse_frame, parse_road, sim_failure};
use crate::{Failure, Format};
use clap::{Args, Parser};
use sdu_sim::compare::{Compared, ComparisonSpec, compare_forms};
use sdu_sim::{Form, FrameKind};
use std::path::PathBuf;

/// The forms `sdu compare` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FormChoice {
    /// The thesis's published equations.
    Thesis,
    /// The physical model.
    Physical,
    /// Both, side by side.
    Both,
}

/// Arguments of `sdu compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Model form, or both (default: both, so published and physical sit side by side).
    #[arg(long, value_enum, default_value_t = FormChoice::Both)]
    pub form: FormChoice,
    /// Quarter-car frame: 1dof (thesis) or 2dof.
    #[arg(long, value_parser = parse_frame(), default_value = "2dof")]
    pub frame: FrameKind,
    /// Floor (see `sdu simulate --help`).
    #[arg(long, value_parser = parse_road, default_value = "bump")]
    pub road: RoadArg,
    /// Travel speed [m/s]; default `vehicle.max_speed_m_s`.
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Simulated time \[s\].
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Sample rate \[Hz\].
    #[arg(long, default_value_t = 10_000.0, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// Output directory: comparison.txt, comparison.md, comparison.json and overlay plots per form.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Format of the table on stdout.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// Only to read the defaults of `sdu compare` from its own argument definitions.
#[derive(Parser, Debug)]
struct DefaultCompare {
    #[command(flatten)]
    args: CompareArgs,
}

/// The arguments `sdu compare` runs with when given none (what `sdu report` compares).
pub fn default_args() -> Result<CompareArgs, Failure> {
    DefaultCompare::try_parse_from(["compare"])
        .map(|d| d.args)
        .map_err(|e| Failure::run(anyhow::anyhow!("internal: the compare defaults: {e}")))
}

/// Run the comparison `a` describes for the unit `p` (bad numbers are bad input).
pub fn compute(p: &sdu_model::UnitParams, a: &CompareArgs) -> Result<Compared, Failure> {
    let speed = a.speed.unwrap_or(p.vehicle.max_speed_m_s);
    check_numbers(speed, a.duration, a.sample_rate, 1e-8)?;
    let forms = match a.form {
        FormChoice::Thesis => vec![Form::Thesis],
        FormChoice::Physical => vec![Form::Physical],
        FormChoice::Both => vec![Form::Thesis, Form::Physical],
    };
    let spec = ComparisonSpec {
        forms,
        frame: a.frame,
        road: a.road.spec.clone(),
        speed_m_s: speed,
        duration_s: a.duration,
        sample_rate_hz: a.sample_rate,
    };
    compare_forms(p, &spec).map_err(|e| sim_failure(e, &a.road))
}
