//! `sdu frequency`: the quarter car in the frequency domain, linearised about its static
//! equilibrium (`sdu-frequency`): its modes and the transfer functions from the floor to the
//! body acceleration, the stroke and (2-DOF) the dynamic contact force, per unit floor
//! height, over a logarithmic frequency grid.

use crate::args::{
    CornerChoice, parse_choice, parse_concept, parse_corner, parse_form, parse_frame,
    parse_roughness_class,
};
use crate::output::{ensure_dir, persist, table, temp_beside, write_atomic};
use crate::{Failure, Format, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::Args;
use sdu_control::config::LawName;
use sdu_frequency::Linear;
use sdu_frequency::indices::{BandIndex, FloorResponse};
use sdu_frequency::study::{F_RANGE_HZ, MAX_POINTS, Plan, Study, StudyError, Subject};
use std::io::Write;
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(
    after_help = "Linearised about the static equilibrium on a flat floor (the \
Jacobian of the model's own right-hand side): modes (natural frequency, damping ratio) and \
|H|, phase of body acceleration [(m/s²)/m], stroke [m/m] and dynamic contact force [N/m, \
2-DOF] per metre of floor height. Amplitude-dependent effects (the oleo's quadratic orifice, \
friction) are what a linearisation leaves out.

Also: band indices (ISO 2631-1 Wk body acceleration and stroke over 0.5-80 Hz, contact \
force over the wheel-hop octave) and, with --floor-class, the RMS response on an ISO 8608 \
floor at --speed. --vehicle: the passive vehicle twin, floor under --corner; with \
--amplitude, the stepped sine on a shaker with the controller in the loop (--law).

Examples:
  sdu frequency --concept coilover --frame 2dof --f-min 0.5 --f-max 50 --points 60
  sdu frequency --concept oleo --amplitude 1mm,5mm --floor-class C --out bode
  sdu frequency --concept oleo --vehicle --corner fl --amplitude 1mm --law on-off-skyhook --f-max 20"
)]
pub struct FrequencyArgs {
    /// Concept.
    #[arg(long, value_parser = parse_concept())]
    pub concept: sdu_sim::Concept,
    /// Model form.
    #[arg(long, value_parser = parse_form(), default_value = "physical")]
    pub form: sdu_sim::Form,
    /// Frame (default 2dof; not with --vehicle).
    #[arg(long, value_parser = parse_frame())]
    pub frame: Option<sdu_sim::FrameKind>,
    /// The full-vehicle twin instead of the quarter car: passive (valves closed, plunger at
    /// its configured opening, no controller), linearised about its static equilibrium on a
    /// flat floor; modes named heave, pitch, roll, wheel hop; the floor under `--corner`.
    #[arg(long)]
    pub vehicle: bool,
    /// With --vehicle: the floor under this corner (fl, fr, rl, rr), the outputs at it; or
    /// `all`: the same floor under all four in phase, the outputs at FL.
    #[arg(long, value_name = "CORNER", value_parser = parse_corner)]
    pub corner: Option<CornerChoice>,
    /// Lowest frequency \[Hz\].
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub f_min: f64,
    /// Highest frequency \[Hz\].
    #[arg(long, default_value_t = 50.0, allow_negative_numbers = true)]
    pub f_max: f64,
    /// Grid points, logarithmically spaced, both ends included.
    #[arg(long, default_value_t = 40)]
    pub points: usize,
    /// Stepped sine (the nonlinear model) at these floor amplitudes too, e.g. `1mm,5mm`:
    /// first harmonic and distortion (harmonics 2–5) per output, after a 6 s transient.
    #[arg(long, value_delimiter = ',', value_name = "A", value_parser = parse_amplitude)]
    pub amplitude: Vec<f64>,
    /// Also write the response as CSV (frequency_hz, then |H| and phase per output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// With --vehicle --amplitude: the controller's damping law in the loop (passive,
    /// on-off-skyhook, …; default `control.damping.law`): the stepped sine runs the
    /// software-in-the-loop rig on a shaker under `--corner`.
    #[arg(long, value_name = "LAW", value_parser = parse_choice::<LawName>)]
    pub law: Option<LawName>,
    /// Also the RMS response travelling over an ISO 8608 floor of this class (A–H) at
    /// `--speed`: body acceleration (plain and ISO 2631-1 Wk-weighted), stroke, dynamic
    /// contact force (and against the static load), `∫|H|²·G_z df`.
    #[arg(long, value_name = "CLASS", value_parser = parse_roughness_class)]
    pub floor_class: Option<sdu_sim::iso8608::RoughnessClass>,
    /// Travel speed over the `--floor-class` floor [m/s] (default `vehicle.max_speed_m_s`).
    #[arg(long, value_name = "M_S", allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Output directory: a Bode plot per output, `bode_<output>.svg` (magnitude log–log
    /// above the phase), with the stepped sine's first harmonic over it when `--amplitude`
    /// is given.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Output format of stdout.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

pub fn run(g: &GlobalOpts, a: &FrequencyArgs) -> Result<(), Failure> {
    // The outputs first (bad input, exit 2): nothing is written before all of them can be.
    crate::output::check_outputs(
        g,
        &[
            ("--csv", a.csv.as_deref(), crate::output::OutKind::File),
            ("--out", a.out.as_deref(), crate::output::OutKind::Dir),
        ],
        &[],
    )?;
    let mut cfg = load_config(g)?;
    if let Some(l) = a.law {
        cfg.set(&format!(
            "control.damping.law={}",
            sdu_params::Choice::name(l)
        ))
        .map_err(Failure::input)?;
    }
    let (concept, form) = (a.concept, a.form);
    let frame = a.frame.unwrap_or(sdu_sim::FrameKind::TwoDof);
    let vehicle = parse_vehicle(a)?;
    if vehicle.is_some()
        && !a.amplitude.is_empty()
        && (concept, form) != (sdu_sim::Concept::Oleo, sdu_sim::Form::Physical)
    {
        return Err(Failure::input(anyhow!(
            "--amplitude with --vehicle and --concept {} --form {}: the stepped sine with the controller in the loop needs the actuated strut, --concept oleo --form physical (the controller drives its plunger and valves)",
            concept.name(),
            form.name()
        )));
    }
    let (lo, hi) = F_RANGE_HZ;
    for (flag, v) in [("--f-min", a.f_min), ("--f-max", a.f_max)] {
        if !(v.is_finite() && (lo..=hi).contains(&v)) {
            return Err(Failure::input(anyhow!(
                "{flag} {}: allowed {lo} ..= {hi} Hz",
                sdu_params::Num(v)
            )));
        }
    }
    if a.f_max <= a.f_min {
        return Err(Failure::input(anyhow!(
            "--f-max {} must be above --f-min {}",
            sdu_params::Num(a.f_max),
            sdu_params::Num(a.f_min)
        )));
    }
    if !(2..=MAX_POINTS).contains(&a.points) {
        return Err(Failure::input(anyhow!(
            "--points {}: allowed 2 ..= {MAX_POINTS}",
            a.points
        )));
    }
    let amplitudes = a.amplitude.clone();
    if let Some(r) = sdu_study::plan::first_repeat(&amplitudes) {
        return Err(Failure::input(anyhow!(
            "--amplitude: {} m is listed twice; give each amplitude once",
            sdu_params::Num(*r)
        )));
    }
    let floor = parse_floor(a, cfg.unit())?;
    let sine = sdu_frequency::SineOptions::default();
    if !amplitudes.is_empty() && vehicle.is_none() {
        // The floor's wavelength speed/f must be one the floor allows.
        let (wl, wh) = (1e-3, 1e3);
        if sine.speed_m_s / a.f_max < wl || sine.speed_m_s / a.f_min > wh {
            return Err(Failure::input(anyhow!(
                "--amplitude with --f-min {} --f-max {}: a stepped sine runs at {} m/s over a floor of wavelength speed/f, allowed {wl} ..= {wh} m (`road.sine.wavelength_m`): frequencies {} ..= {} Hz",
                sdu_params::Num(a.f_min),
                sdu_params::Num(a.f_max),
                sine.speed_m_s,
                sine.speed_m_s / wh,
                sine.speed_m_s / wl
            )));
        }
    }
    // The stepped sine on the vehicle runs the SIL rig with the controller in the loop.
    let sil = match vehicle {
        Some(_) if !amplitudes.is_empty() => Some(cfg.sil_setup(1).map_err(Failure::input)?),
        _ => None,
    };
    let study = sdu_frequency::study::run(&Plan {
        unit: cfg.unit(),
        concept,
        form,
        subject: match vehicle {
            Some((pattern, corner)) => Subject::Vehicle { pattern, corner },
            None => Subject::QuarterCar(frame),
        },
        f_min_hz: a.f_min,
        f_max_hz: a.f_max,
        points: a.points,
        amplitudes_m: amplitudes,
        floor,
        in_loop: sil.as_ref(),
        sine,
    })
    .map_err(|e| match e {
        StudyError::AboveLoopRate { .. } => Failure::input(anyhow!(
            "--f-max {} with --vehicle --amplitude: {e}",
            sdu_params::Num(a.f_max)
        )),
        // A model too degenerate to have modes comes from the values given: bad input.
        StudyError::Frequency(sdu_frequency::FrequencyError::Modes(_)) => Failure::input(e),
        e if crate::args::from_model_values(&e) => Failure::input(e),
        e => Failure::run(e),
    })?;
    for w in &study.loop_faults {
        crate::output::stderr(&format!(
            "warning: the controller raised a fault in the stepped sine ({w}): that point is not a clean measurement\n"
        ));
    }
    let Study {
        lin,
        modes,
        names,
        freqs,
        rows,
        indices,
        floor: floor_rms,
        stepped,
        loop_faults,
        law_in_loop,
        n_stepped,
    } = &study;
    let n_stepped = *n_stepped;
    if let Some(path) = &a.csv {
        let mut tmp = temp_beside(path).map_err(Failure::input)?;
        tmp.as_file_mut()
            .write_all(study.csv().as_bytes())
            .map_err(|e| Failure::run(anyhow!("cannot write {}: {e}", path.display())))?;
        persist(tmp, path).map_err(Failure::run)?;
    }
    let what = match vehicle {
        Some((pattern, corner)) => format!(
            "{} {} vehicle (passive), floor under {}, at {}",
            concept.name(),
            form.name(),
            if pattern == [1.0; 4] {
                "all four corners in phase".to_string()
            } else {
                corner.name().to_uppercase()
            },
            corner.name().to_uppercase()
        ),
        None => format!("{} {} {}", concept.name(), form.name(), frame.name()),
    };
    let title = format!("{what} linearised about its static equilibrium");
    if let Some(dir) = &a.out {
        write_bode(dir, &what, lin, rows, stepped).map_err(Failure::run)?;
    }
    match a.format {
        Format::Json => {
            let doc = serde_json::json!({
                "concept": concept.name(),
                "form": form.name(),
                "frame": if vehicle.is_some() { "vehicle" } else { frame.name() },
                "corner": vehicle.map(|(p, c)| if p == [1.0; 4] { "all".to_string() } else { c.name().to_string() }),
                "modes": modes,
                "outputs": names,
                "response": rows.iter().map(|(f, r)| serde_json::json!({
                    "frequency_hz": f,
                    "outputs": r,
                })).collect::<Vec<_>>(),
                "band_indices": indices,
                "floor": floor_rms,
                "stepped_sine_law_in_loop": law_in_loop,
                "stepped_sine_faults": loop_faults,
                "stepped_sine": stepped.iter().map(|(amp, per_f)| serde_json::json!({
                    "amplitude_m": amp,
                    "band_indices": study.sampled_indices(per_f).iter().map(|(i, v)| serde_json::json!({
                        "output": i.output,
                        "weighting": i.weighting,
                        "band": i.band,
                        "rms_transmissibility_per_m": v,
                    })).collect::<Vec<_>>(),
                    "response": freqs.iter().zip(per_f).map(|(f, h)| serde_json::json!({
                        "frequency_hz": f,
                        "outputs": h,
                    })).collect::<Vec<_>>(),
                })).collect::<Vec<_>>(),
            });
            outln!(
                "{}",
                serde_json::to_string_pretty(&doc).map_err(Failure::run)?
            );
        }
        Format::Text | Format::Markdown => {
            let md = a.format == Format::Markdown;
            outln!("{}{title}", if md { "## " } else { "" });
            outln!();
            outln!(
                "{}",
                table(
                    md,
                    &[
                        "mode",
                        "natural frequency [Hz]",
                        "damping ratio",
                        "damped frequency [Hz]",
                        "dominant motion"
                    ],
                    &modes
                        .iter()
                        .enumerate()
                        .map(|(i, m)| vec![
                            (i + 1).to_string(),
                            format!("{:.3}", m.natural_frequency_hz),
                            format!("{:.4}", m.damping_ratio),
                            format!("{:.3}", m.damped_frequency_hz),
                            m.label.unwrap_or("-").to_string(),
                        ])
                        .collect::<Vec<_>>()
                )
            );
            outln!("{}", indices_table(md, indices));
            if let Some(fr) = &floor_rms {
                outln!("{}", floor_text(md, fr));
            }
            let mut head = vec!["f [Hz]".to_string()];
            for n in names {
                head.push(format!("|{n}| per m"));
                head.push(format!("{n} phase [deg]"));
            }
            let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
            let body: Vec<Vec<String>> = rows
                .iter()
                .map(|(f, r)| {
                    let mut v = vec![format!("{f:.4}")];
                    for x in r {
                        v.push(format!("{:.6e}", x.magnitude));
                        v.push(format!("{:.2}", x.phase_deg));
                    }
                    v
                })
                .collect();
            outln!("{}", table(md, &head_ref, &body));
            for (amp, per_f) in stepped {
                outln!(
                    "{}stepped sine, floor amplitude {} mm{} (first harmonic per m of floor; distortion = harmonics 2–5 / first)",
                    if md { "### " } else { "" },
                    amp * 1e3,
                    law_in_loop.as_ref().map_or(String::new(), |l| format!(
                        ", shaker under {}, the controller in the loop (law {l})",
                        vehicle.map_or("-", |v| v.1.name()).to_uppercase()
                    ))
                );
                outln!();
                let mut head = vec!["f [Hz]".to_string()];
                for n in &names[..n_stepped] {
                    head.push(format!("|{n}| per m"));
                    head.push(format!("{n} distortion"));
                }
                let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
                let body: Vec<Vec<String>> = freqs
                    .iter()
                    .zip(per_f)
                    .map(|(f, h)| {
                        let mut v = vec![format!("{f:.4}")];
                        for x in h {
                            v.push(format!("{:.6e}", x.magnitude));
                            v.push(format!("{:.4}", x.distortion));
                        }
                        v
                    })
                    .collect();
                outln!("{}", table(md, &head_ref, &body));
                let rows: Vec<Vec<String>> = study
                    .sampled_indices(per_f)
                    .iter()
                    .map(|(i, v)| {
                        vec![
                            i.output.to_string(),
                            i.weighting.to_string(),
                            format!("{:.3}–{:.3}", i.band.f_lo_hz, i.band.f_hi_hz),
                            v.map_or("- (under two grid points in the band)".into(), |v| {
                                format!("{v:.4e}")
                            }),
                        ]
                    })
                    .collect();
                outln!(
                    "{}",
                    table(
                        md,
                        &[
                            "output",
                            "weighting",
                            "band [Hz]",
                            "RMS over the grid's points in the band, per m"
                        ],
                        &rows
                    )
                );
            }
        }
    }
    Ok(())
}

/// The band indices as a table.
fn indices_table(md: bool, indices: &[BandIndex]) -> String {
    let rows: Vec<Vec<String>> = indices
        .iter()
        .map(|i| {
            vec![
                i.output.to_string(),
                i.weighting.to_string(),
                format!("{:.3}–{:.3}", i.band.f_lo_hz, i.band.f_hi_hz),
                format!("{:.4e}", i.rms_transmissibility_per_m),
                i.band.name.to_string(),
            ]
        })
        .collect();
    let mut sources: Vec<String> = Vec::new();
    for i in indices {
        let line = format!("- {}: {}", i.band.name, i.band.source);
        if !sources.contains(&line) {
            sources.push(line);
        }
    }
    format!(
        "{}band indices: RMS transmissibility √(∫|W·H|² df/(f₂−f₁)), per m of floor height\n\n{}\n{}\n",
        if md { "### " } else { "" },
        table(
            md,
            &["output", "weighting", "band [Hz]", "RMS per m", "band"],
            &rows
        ),
        sources.join("\n")
    )
}

/// The ISO 8608 floor's RMS response.
fn floor_text(md: bool, f: &FloorResponse) -> String {
    let force = match (
        f.dynamic_contact_force_rms_n,
        f.dynamic_contact_force_rms_pct_of_static,
    ) {
        (Some(n), Some(pct)) => format!("{n:.2} N ({pct:.2} % of static)"),
        _ => "- (the 1-DOF frame has no contact force)".into(),
    };
    let rows = vec![
        vec![
            "floor height".into(),
            format!("{:.3} mm", f.floor_rms_m * 1e3),
        ],
        vec![
            "body acceleration".into(),
            format!("{:.4} m/s²", f.body_acceleration_rms_m_s2),
        ],
        vec![
            "body acceleration, Wk-weighted (ISO 2631-1 a_w)".into(),
            format!("{:.4} m/s²", f.body_acceleration_wk_rms_m_s2),
        ],
        vec!["stroke".into(), format!("{:.3} mm", f.stroke_rms_m * 1e3)],
        vec!["dynamic contact force".into(), force],
    ];
    format!(
        "{}ISO 8608 class {} (G_d(n0) = {:e} m³) at {} m/s: RMS over {:.4}–{:.3} Hz (n = {}–{} cycles/m, the simulated floor's band)\n\n{}",
        if md { "### " } else { "" },
        f.class,
        f.gd_n0_m3,
        f.speed_m_s,
        f.band_hz.0,
        f.band_hz.1,
        sdu_sim::iso8608::DEFAULT_N_MIN_CYCLES_PER_M,
        sdu_sim::iso8608::DEFAULT_N_MAX_CYCLES_PER_M,
        table(md, &["RMS of", "value"], &rows)
    )
}

/// `--vehicle` and `--corner`: the floor pattern (FL, FR, RL, RR) and the corner of the
/// outputs, or `None` for the quarter car; a flag that cannot apply is refused.
fn parse_vehicle(
    a: &FrequencyArgs,
) -> Result<Option<([f64; 4], sdu_sim::vehicle::Corner)>, Failure> {
    use sdu_sim::vehicle::Corner;
    if let Some(l) = a.law
        && (!a.vehicle || a.amplitude.is_empty())
    {
        return Err(Failure::input(anyhow!(
            "--law {}: applies only with --vehicle and --amplitude (the stepped sine with the controller in the loop)",
            sdu_params::Choice::name(l)
        )));
    }
    if !a.vehicle {
        if let Some(c) = a.corner {
            return Err(Failure::input(anyhow!(
                "--corner {}: applies only with --vehicle (the quarter car has one corner)",
                c.name()
            )));
        }
        return Ok(None);
    }
    if let Some(f) = a.frame {
        return Err(Failure::input(anyhow!(
            "--frame {}: not with --vehicle (the vehicle twin is its own frame: body heave, pitch, roll and four wheels)",
            f.name()
        )));
    }
    let c = a.corner.unwrap_or(CornerChoice::All);
    if !a.amplitude.is_empty() && c == CornerChoice::All {
        return Err(Failure::input(anyhow!(
            "--amplitude with --vehicle needs --corner fl|fr|rl|rr: the stepped sine with the controller drives a shaker under one wheel"
        )));
    }
    let pick = |corner: Corner| {
        let mut w = [0.0; 4];
        w[corner.index()] = 1.0;
        (w, corner)
    };
    Ok(Some(match c {
        CornerChoice::All => ([1.0; 4], Corner::Fl),
        CornerChoice::One(k) => pick(k),
    }))
}

/// `--floor-class` and `--speed`: the class and the speed, or `None`; `--speed` alone is
/// refused (it has no effect without a floor).
fn parse_floor(
    a: &FrequencyArgs,
    p: &sdu_model::UnitParams,
) -> Result<Option<(sdu_sim::iso8608::RoughnessClass, f64)>, Failure> {
    let Some(class) = a.floor_class else {
        if let Some(v) = a.speed {
            return Err(Failure::input(anyhow!(
                "--speed {}: applies only with --floor-class (the speed over an ISO 8608 floor)",
                sdu_params::Num(v)
            )));
        }
        return Ok(None);
    };
    let v = a.speed.unwrap_or(p.vehicle.max_speed_m_s);
    let leaf = sdu_params::lookup(sdu_params::Params::fields(p), "vehicle.max_speed_m_s")
        .map(|l| l.2)
        .ok_or_else(|| Failure::run(anyhow!("internal: vehicle.max_speed_m_s is not declared")))?;
    if !(v.is_finite() && v > 0.0 && leaf.range.contains(v)) {
        return Err(Failure::input(anyhow!(
            "--speed {}: allowed above 0 within {} [m/s] (`vehicle.max_speed_m_s`'s range)",
            sdu_params::Num(v),
            leaf.allowed()
        )));
    }
    Ok(Some((class, v)))
}

/// The Bode plots into `dir` (created); a plot of an output this run does not have (the
/// contact force of a 1-DOF run) must not survive from an earlier run in the same dir.
fn write_bode(
    dir: &std::path::Path,
    title: &str,
    lin: &Linear,
    rows: &[(f64, Vec<sdu_frequency::Response>)],
    stepped: &[(f64, Vec<Vec<sdu_frequency::Harmonic>>)],
) -> anyhow::Result<()> {
    use sdu_frequency::figures::{bode_file, bode_svg};
    ensure_dir(dir)?;
    let outs = &lin.model().outputs;
    for (k, o) in outs.iter().enumerate() {
        let svg = bode_svg(title, k, o.name, o.unit, rows, stepped)?;
        write_atomic(&dir.join(bode_file(o.name)), svg.as_bytes())?;
    }
    for stale in sdu_sim::linear::OUTPUT_NAMES
        .iter()
        .chain(&sdu_sim::vehicle::linear::BODY_OUTPUT_NAMES)
    {
        let path = dir.join(bode_file(stale));
        if !outs.iter().any(|o| o.name == *stale) && path.exists() {
            std::fs::remove_file(&path)
                .map_err(|e| anyhow!("cannot remove stale {}: {e}", path.display()))?;
        }
    }
    Ok(())
}

/// A floor amplitude `1mm`, `0.5 mm` or `0.002m`, inside `road.sine.amplitude_m`'s declared
/// range (a declaration, the same for every configuration); clap names the option and the
/// value.
fn parse_amplitude(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let (num, scale) = if let Some(n) = t.strip_suffix("mm") {
        (n, 1e-3)
    } else if let Some(n) = t.strip_suffix('m') {
        (n, 1.0)
    } else {
        return Err("give a length with its unit, e.g. 1mm or 0.002m".into());
    };
    let v = num
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("`{}` is not a number", num.trim()))?
        * scale;
    let leaf = sdu_params::lookup(
        sdu_params::Params::fields(&sdu_model::UnitParams::THESIS),
        "road.sine.amplitude_m",
    )
    .map(|l| l.2)
    .ok_or("internal: road.sine.amplitude_m is not declared")?;
    if !leaf.range.contains(v) {
        return Err(format!(
            "{} m is outside the floor's amplitude range {} [m] (`road.sine.amplitude_m`)",
            sdu_params::Num(v),
            leaf.allowed()
        ));
    }
    Ok(v)
}
