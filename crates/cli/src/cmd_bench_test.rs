//! `sdu bench-test`: a strut bench record from the twin (`sdu-identify`'s bench generator):
//! the imposed stroke of a programme, the force and gas pressure the model answers with,
//! sensor noise, to a CSV that `sdu identify` reads.

use crate::args::{parse_concept, parse_form, parse_length_above_zero_m, parse_length_m};
use crate::output::{OutKind, check_outputs, write_atomic};
use crate::{Failure, Format, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::Args;
use sdu_identify::{BenchSpec, DropTest, Noise, Programme};

/// Record length after the release of a drop when `--duration` is not given \[s\] (assumed:
/// 2 s, the oleo under the unit's load settles within about 1 s of a 20 mm drop).
const DEFAULT_DROP_DURATION_S: f64 = 2.0;
/// Stroke amplitude of sine and triangle when `--amplitude` is not given \[m\] (assumed: 5 mm,
/// a fifth of the oleo's 25 mm either side of its static position).
const DEFAULT_AMPLITUDE_M: f64 = 5e-3;
/// Free fall before contact when `--drop-height` is not given \[m\] (assumed: 20 mm, a wheel
/// dropping off a step of the height of a cable cover or door threshold).
const DEFAULT_DROP_HEIGHT_M: f64 = 20e-3;
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(
    after_help = "The stroke is imposed from the static position (+ compression); the \
strut's internal states (the oleo's gas pressure) are integrated under it. CSV columns: \
time_s, stroke_m, force_n (relative to the static preload, + pushing apart, oil inertance \
included) and, where the model has a gas volume, gas_pressure_gauge_pa. The true parameters \
are the configuration's (`--config`, `--set`). docs/identify.md.

Examples:
  sdu bench-test --programme sine --amplitude 5mm --frequency 1,2 --out bench.csv
  sdu bench-test --programme sine --amplitude 5mm --sweep 0.5..3 --duration 8 --out chirp.csv
  sdu bench-test --programme triangle --amplitude 5mm --speed 0.01,0.03 --force-noise-n 20 --out tri.csv
  sdu bench-test --programme drop --drop-height 20mm --duration 2 --out drop.csv

Drop: the record starts at rest at the static position, the rig lifts the load off over 2 s \
(the strut extends to full extension, where it carries nothing), the mass is released \
--drop-height above the strut top and lands on it; the stroke is then the result of the mass \
on the strut. Before contact the strut stands at full extension: stroke_m = its free stroke \
(< 0), force_n = minus the static preload (an unloaded strut on a load cell tared at the \
static load)."
)]
pub struct BenchTestArgs {
    /// Strut concept on the bench.
    #[arg(long, alias = "concept", default_value = "oleo", value_parser = parse_concept())]
    pub model: sdu_sim::Concept,
    /// Model form.
    #[arg(long, default_value = "physical", value_parser = parse_form())]
    pub form: sdu_sim::Form,
    /// Programme.
    #[arg(long, value_enum, default_value_t = ProgrammeName::Sine)]
    pub programme: ProgrammeName,
    /// Sine, triangle: stroke amplitude about the static position, with its unit: `5mm` or
    /// `0.005m` [default: 5mm].
    #[arg(long, value_parser = parse_length_above_zero_m)]
    pub amplitude: Option<f64>,
    /// Sine: frequencies \[Hz\], played in order, e.g. `0.5,1,2`.
    #[arg(long, value_delimiter = ',', value_name = "HZ")]
    pub frequency: Vec<f64>,
    /// Sine: a linear sweep `F0..F1` \[Hz\] over `--duration` instead of a frequency list.
    #[arg(long, value_name = "F0..F1", value_parser = parse_hz_range)]
    pub sweep: Option<(f64, f64)>,
    /// Sweep duration \[s\]; drop: the record after the release \[s\] (default 2).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Drop: free fall before contact, with its unit: `20mm` or `0.02m`, 0 ..= 1 m
    /// [default: 20mm].
    #[arg(long, value_name = "LENGTH", value_parser = parse_length_m)]
    pub drop_height: Option<f64>,
    /// Drop: the dropped mass \[kg\], above 0, at most 1000 [default: unit.sprung_mass_kg].
    #[arg(long, value_name = "KG")]
    pub drop_mass: Option<f64>,
    /// Triangle: stroke speeds [m/s], played in order, e.g. `0.01,0.05`.
    #[arg(long, value_delimiter = ',', value_name = "M_S")]
    pub speed: Vec<f64>,
    /// Cycles per frequency (sine, ≥ 3; default 4) or per speed (triangle, ≥ 1; default 2).
    #[arg(long)]
    pub cycles: Option<u32>,
    /// Sample rate \[Hz\].
    #[arg(long, default_value_t = 1000.0)]
    pub sample_rate_hz: f64,
    /// Force sensor noise, standard deviation \[N\] (Gaussian).
    #[arg(long, default_value_t = 0.0)]
    pub force_noise_n: f64,
    /// Pressure sensor noise, standard deviation \[Pa\] (Gaussian).
    #[arg(long, default_value_t = 0.0)]
    pub pressure_noise_pa: f64,
    /// Stroke sensor noise, standard deviation \[m\] (Gaussian).
    #[arg(long, default_value_t = 0.0)]
    pub stroke_noise_m: f64,
    /// Seed of the noise (ChaCha8).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The CSV to write.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Output format of the summary on stdout (text, markdown, json).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// A bench programme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ProgrammeName {
    /// A frequency list or a sweep of sines.
    Sine,
    /// Constant-velocity strokes.
    Triangle,
    /// A mass dropped onto the strut.
    Drop,
}

use ProgrammeName::{Drop, Sine, Triangle};

impl ProgrammeName {
    /// The name as written after `--programme`, and what a refused flag's message adds.
    fn describe(self) -> &'static str {
        match self {
            Sine => "sine",
            Triangle => "triangle",
            Drop => "drop (the stroke is a result, not imposed)",
        }
    }
}

/// A sweep's `F0..F1` in Hz.
fn parse_hz_range(s: &str) -> Result<(f64, f64), String> {
    s.split_once("..")
        .and_then(|(x, y)| Some((x.trim().parse().ok()?, y.trim().parse().ok()?)))
        .ok_or_else(|| "give F0..F1 in Hz, e.g. 0.5..3".to_string())
}

/// The programme-specific flags: each flag, whether it was given, and the programmes it
/// applies to (one table: a flag given for a programme it does not apply to is refused).
fn programme_flags(a: &BenchTestArgs) -> [(&'static str, bool, &'static [ProgrammeName]); 8] {
    [
        ("--amplitude", a.amplitude.is_some(), &[Sine, Triangle]),
        ("--frequency", !a.frequency.is_empty(), &[Sine]),
        ("--sweep", a.sweep.is_some(), &[Sine]),
        ("--speed", !a.speed.is_empty(), &[Triangle]),
        ("--cycles", a.cycles.is_some(), &[Sine, Triangle]),
        ("--duration", a.duration.is_some(), &[Sine, Drop]),
        ("--drop-height", a.drop_height.is_some(), &[Drop]),
        ("--drop-mass", a.drop_mass.is_some(), &[Drop]),
    ]
}

pub fn run(g: &GlobalOpts, a: &BenchTestArgs) -> Result<(), Failure> {
    let cfg = load_config(g)?;
    let (concept, form) = (a.model, a.form);
    for (flag, given, applies) in programme_flags(a) {
        if given && !applies.contains(&a.programme) {
            return Err(Failure::input(anyhow!(
                "{flag} does not apply to --programme {}",
                a.programme.describe()
            )));
        }
    }
    let amplitude_m = a.amplitude.unwrap_or(DEFAULT_AMPLITUDE_M);
    let programme = match a.programme {
        Sine => match a.sweep {
            Some(_) if !a.frequency.is_empty() => {
                return Err(Failure::input(anyhow!(
                    "--frequency and --sweep: give one (a list of frequencies or a sweep)"
                )));
            }
            Some(_) if a.cycles.is_some() => {
                return Err(Failure::input(anyhow!(
                    "--cycles does not apply to a sweep (its length is --duration)"
                )));
            }
            Some((f_start_hz, f_end_hz)) => Programme::Sweep {
                amplitude_m,
                f_start_hz,
                f_end_hz,
                duration_s: a
                    .duration
                    .ok_or_else(|| Failure::input(anyhow!("--sweep needs --duration (seconds)")))?,
            },
            None if a.duration.is_some() => {
                return Err(Failure::input(anyhow!(
                    "--duration applies to --sweep only (a frequency list lasts --cycles per frequency)"
                )));
            }
            None => Programme::Sine {
                amplitude_m,
                frequencies_hz: if a.frequency.is_empty() {
                    vec![1.0, 2.0]
                } else {
                    a.frequency.clone()
                },
                cycles: a.cycles.unwrap_or(4),
            },
        },
        Triangle => Programme::Triangle {
            amplitude_m,
            speeds_m_s: if a.speed.is_empty() {
                vec![0.01, 0.03]
            } else {
                a.speed.clone()
            },
            cycles: a.cycles.unwrap_or(2),
        },
        Drop => {
            let d = DropTest {
                height_m: a.drop_height.unwrap_or(DEFAULT_DROP_HEIGHT_M),
                mass_kg: a.drop_mass,
                duration_s: a.duration.unwrap_or(DEFAULT_DROP_DURATION_S),
            };
            // Name the flag of a value out of range (the library names the value).
            if let Err(e) = d.check() {
                let sdu_identify::programme::ProgrammeError::Bad { what, .. } = &e;
                let flag = match *what {
                    sdu_identify::drop::HEIGHT => "--drop-height",
                    sdu_identify::drop::MASS => "--drop-mass",
                    _ => "--duration",
                };
                return Err(Failure::input(anyhow!("{flag}: {e}")));
            }
            Programme::Drop(d)
        }
    };
    check_outputs(g, &[("--out", Some(&a.out), OutKind::File)], &[])?;
    let spec = BenchSpec {
        concept,
        form,
        programme,
        sample_rate_hz: a.sample_rate_hz,
        noise: Noise {
            force_n: a.force_noise_n,
            pressure_pa: a.pressure_noise_pa,
            stroke_m: a.stroke_noise_m,
        },
        seed: a.seed,
    };
    let (data, drop_run) =
        sdu_identify::bench::generate_run(cfg.unit(), &spec).map_err(|e| match e {
            e if crate::args::from_model_values(&e) => Failure::input(e),
            sdu_identify::BenchError::Travel(t) => Failure::input(anyhow!(
                "--amplitude {} m: {t}",
                sdu_params::Num(amplitude_m)
            )),
            sdu_identify::BenchError::Twin(_)
            | sdu_identify::BenchError::Drop(sdu_identify::drop::DropError::NonFinite { .. }) => {
                Failure::run(e)
            }
            _ => Failure::input(e),
        })?;
    if data.len() < sdu_identify::data::MIN_SAMPLES {
        return Err(Failure::input(anyhow!(
            "the record would hold {} sample(s): `sdu identify` needs at least {} (raise --sample-rate-hz, or lengthen the programme: more --cycles or --duration, a lower --frequency or --speed)",
            data.len(),
            sdu_identify::data::MIN_SAMPLES
        )));
    }
    write_atomic(&a.out, data.to_csv().as_bytes()).map_err(Failure::run)?;
    let prefix = format!("strut.{}.", concept.name());
    let truth: Vec<(&str, String)> = cfg
        .iter()
        .filter(|k| k.starts_with(&prefix))
        .filter_map(|k| cfg.value_text(k).map(|v| (k, v)))
        .collect();
    let duration = data.time_s.last().copied().unwrap_or(0.0);
    match a.format {
        Format::Json => {
            let doc = serde_json::json!({
                "out": a.out.display().to_string(),
                "concept": concept.name(),
                "form": form.name(),
                "samples": data.len(),
                "duration_s": duration,
                "sample_rate_hz": a.sample_rate_hz,
                "columns": sdu_identify::data::COLUMNS.iter().take(if data.gas_pressure_gauge_pa.is_some() { 4 } else { 3 }).collect::<Vec<_>>(),
                "noise": {"force_n": a.force_noise_n, "pressure_pa": a.pressure_noise_pa, "stroke_m": a.stroke_noise_m, "seed": a.seed},
                "drop": drop_run.as_ref().map(|r| serde_json::json!({
                    "mass_kg": r.mass_kg,
                    "free_stroke_m": r.free_stroke_m,
                    "release_s": sdu_identify::drop::LIFT_DURATION_S,
                    "contact_s": r.contact_s,
                    "landing_speed_m_s": r.landing_speed_m_s,
                    "peak_stroke_m": r.peak_stroke_m,
                    "peak_s": r.peak_s,
                    "separations": r.separations,
                })),
                "parameters": truth.iter().map(|(k, v)| (k.to_string(), serde_json::Value::String(v.clone()))).collect::<serde_json::Map<_, _>>(),
            });
            outln!(
                "{}",
                serde_json::to_string_pretty(&doc).map_err(Failure::run)?
            );
        }
        Format::Text | Format::Markdown => {
            let md = a.format == Format::Markdown;
            outln!(
                "{}bench test: {} {}, {} samples over {:.3} s at {} Hz -> {}",
                if md { "## " } else { "" },
                concept.name(),
                form.name(),
                data.len(),
                duration,
                a.sample_rate_hz,
                a.out.display()
            );
            outln!(
                "noise (1 sigma): force {} N, pressure {} Pa, stroke {} m, seed {}",
                a.force_noise_n,
                a.pressure_noise_pa,
                a.stroke_noise_m,
                a.seed
            );
            if let Some(r) = &drop_run {
                outln!(
                    "drop: {} kg released at {} s, lands at {:.4} s at {:.3} m/s on the strut at full extension ({:.2} mm from static); peak stroke {:.3} mm at {:.4} s; {} separation(s)",
                    r.mass_kg,
                    sdu_identify::drop::LIFT_DURATION_S,
                    r.contact_s,
                    r.landing_speed_m_s,
                    r.free_stroke_m * 1e3,
                    r.peak_stroke_m * 1e3,
                    r.peak_s,
                    r.separations
                );
            }
            outln!("true parameters:");
            for (k, v) in &truth {
                outln!("{}{k} = {v}", if md { "- " } else { "  " });
            }
        }
    }
    Ok(())
}
