//! `sdu strut static`: ride height and pressure of the oleo strut vs load for the current gas
//! charge, and the gas charge each load needs for a target ride height (ideal gas, at rest).

use crate::{Failure, Format, GlobalOpts, load_config};
use clap::{Args, Subcommand};
use sdu_sim::ride_height::{MAX_GAS_CHARGE_KG, RestStop, RideHeightError};

#[derive(Subcommand, Debug)]
pub enum StrutCmd {
    /// Static ride height and pressure vs load, and the gas charge for a target height.
    Static(StaticArgs),
}

#[derive(Args, Debug)]
pub struct StaticArgs {
    /// Sprung load per unit: a range `150..350kg` or one value `250kg`.
    #[arg(long, default_value = "150..350kg", value_parser = parse_load_span)]
    pub load: LoadSpan,
    /// Number of loads in the range.
    #[arg(long, default_value_t = 9, allow_negative_numbers = true)]
    pub points: usize,
    /// Target ride height (absolute stroke from full extension) \[m\]; default `strut.oleo.static_stroke_m`.
    #[arg(long, allow_negative_numbers = true)]
    pub height: Option<f64>,
    /// Gas charge \[kg\] to evaluate instead of the configured one (sized for
    /// `unit.sprung_mass_kg` at `strut.oleo.static_stroke_m`).
    #[arg(long, allow_negative_numbers = true)]
    pub gas_mass: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// `--load`: one sprung load per unit, or a range of them \[kg\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoadSpan {
    /// `250kg`.
    One(f64),
    /// `150..350kg`, rising: `--points` loads from the first to the last.
    Range(f64, f64),
}

impl LoadSpan {
    /// The loads, `points` of a range (2 ..= 1000, else the message naming --points).
    fn loads(self, points: usize) -> Result<Vec<f64>, String> {
        match self {
            LoadSpan::One(v) => Ok(vec![v]),
            LoadSpan::Range(lo, hi) => {
                if !(2..=1000).contains(&points) {
                    return Err(format!("--points {points}: allowed 2 ..= 1000"));
                }
                Ok((0..points)
                    .map(|i| lo + (hi - lo) * i as f64 / (points - 1) as f64)
                    .collect())
            }
        }
    }
}

/// A `--load` value, each load inside the declared range of `unit.sprung_mass_kg` (a
/// declaration, the same for every configuration); clap names the option and the value.
fn parse_load_span(text: &str) -> Result<LoadSpan, String> {
    let t = text.trim();
    let num = t
        .strip_suffix("kg")
        .ok_or("give kg, e.g. 150..350kg or 250kg")?;
    let mass = sdu_params::lookup(
        sdu_params::Params::fields(&sdu_model::UnitParams::THESIS),
        "unit.sprung_mass_kg",
    )
    .ok_or("internal: unit.sprung_mass_kg is not declared")?
    .2;
    let parse = |s: &str| -> Result<f64, String> {
        let v = s
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{}` is not a number of kg", s.trim()))?;
        if !mass.range.contains(v) {
            return Err(format!(
                "{} kg is outside the range of a unit's sprung mass; allowed: {} [kg] (`unit.sprung_mass_kg`)",
                sdu_params::Num(v),
                mass.allowed()
            ));
        }
        Ok(v)
    };
    match num.split_once("..") {
        Some((a, b)) => {
            let (lo, hi) = (parse(a)?, parse(b)?);
            if hi <= lo {
                return Err("the range must rise (lo < hi)".into());
            }
            Ok(LoadSpan::Range(lo, hi))
        }
        None => Ok(LoadSpan::One(parse(num)?)),
    }
}

pub fn run(g: &GlobalOpts, cmd: &StrutCmd) -> Result<(), Failure> {
    let StrutCmd::Static(a) = cmd;
    let cfg = load_config(g)?;
    let p = *cfg.unit();
    let loads = a
        .load
        .loads(a.points)
        .map_err(|m| Failure::input(anyhow::anyhow!(m)))?;
    let table = match sdu_sim::ride_height::ride_height_table(&p, &loads, a.height, a.gas_mass) {
        Ok(t) => t,
        Err(RideHeightError::TargetOutsideStroke {
            target_m,
            stroke_max_m,
        }) => {
            return Err(Failure::input(anyhow::anyhow!(
                "--height {target_m}: allowed 0 ..= {stroke_max_m} m (strut.oleo.stroke_max_m)"
            )));
        }
        Err(RideHeightError::GasCharge { charge_kg }) => {
            return Err(Failure::input(anyhow::anyhow!(
                "--gas-mass {charge_kg}: the gas charge must be a positive mass, allowed 0 < value <= {} kg (the thesis strut holds about 0.001 kg)",
                sdu_params::Num(MAX_GAS_CHARGE_KG)
            )));
        }
    };
    let (charge, target) = (table.gas_charge_kg, table.target_ride_height_m);
    let rows: Vec<serde_json::Value> = table
        .rows
        .iter()
        .map(|r| {
            let status = match r.stop {
                Some(RestStop::TopOut) => "top-out stop",
                Some(RestStop::Compression) => "compression stop",
                None => "in stroke",
            };
            serde_json::json!({
                "load_kg": r.load_kg,
                "ride_height_m": r.ride_height_m,
                "status": status,
                "pressure_bar": r.gas_pressure_gauge_pa / 1e5,
                "gas_mass_for_target_kg": r.gas_mass_for_target_kg,
            })
        })
        .collect();
    let doc = serde_json::json!({
        "gas_charge_kg": charge,
        "charged_for_load_kg": table.charged_for_load_kg,
        "charged_ride_height_m": table.charged_ride_height_m,
        "target_ride_height_m": target,
        "rows": rows,
    });
    match a.format {
        Format::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&doc).map_err(Failure::run)?
        ),
        Format::Text | Format::Markdown => {
            let md = a.format == Format::Markdown;
            outln!(
                "Oleo strut at rest: gas charge {:.4} g ({}); target ride height {:.1} mm",
                charge * 1e3,
                if a.gas_mass.is_some() {
                    "given".to_string()
                } else {
                    format!(
                        "sized for {} kg at {:.1} mm",
                        p.sprung_mass_kg,
                        p.oleo.static_stroke_m * 1e3
                    )
                },
                target * 1e3
            );
            if md {
                outln!(
                    "\n| load [kg] | ride height [mm] | pressure, gauge [bar] | gas for target [g] | note |\n|---:|---:|---:|---:|---|"
                );
            } else {
                outln!(
                    "{:>10} {:>17} {:>22} {:>19}  note",
                    "load [kg]",
                    "ride height [mm]",
                    "pressure, gauge [bar]",
                    "gas for target [g]"
                );
            }
            for r in &rows {
                let f = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
                let (l, h, pr, gm) = (
                    f("load_kg"),
                    f("ride_height_m") * 1e3,
                    f("pressure_bar"),
                    f("gas_mass_for_target_kg") * 1e3,
                );
                let note = r["status"].as_str().unwrap_or("");
                if md {
                    outln!("| {l:.1} | {h:.2} | {pr:.3} | {gm:.4} | {note} |");
                } else {
                    outln!("{l:>10.1} {h:>17.2} {pr:>22.3} {gm:>19.4}  {note}");
                }
            }
        }
    }
    Ok(())
}
