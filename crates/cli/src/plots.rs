//! SVG figures of a run (thesis Fig. 4.5–4.33 layout: wheel, difference, body) and the
//! overlay figures of a comparison.

use anyhow::Context;
use sdu_plot::{Chart, LineStyle, Series, render_svg, render_svg_stack};
use sdu_sim::RunResult;
use std::path::Path;

use crate::output::write_atomic;

fn col(r: &RunResult, name: &str) -> Vec<f64> {
    r.series
        .column(name)
        .map(<[f64]>::to_vec)
        .unwrap_or_default()
}

/// The window around the floor feature for zoomed panels (s).
fn zoom(r: &RunResult) -> (f64, f64) {
    let t0 = sdu_sim::road::LEAD_IN_S;
    let hi = (t0 + 0.1).min(r.spec.duration_s);
    (0.0, hi)
}

fn wdb(r: &RunResult, what: &str, unit: &str, scale: f64, cols: [&str; 3], zoomed: bool) -> Chart {
    let t = col(r, "time_s");
    let mut c = Chart::new(
        format!(
            "{} — {} ({}, {}): {}",
            r.spec.concept.name(),
            what,
            r.spec.form.name(),
            r.spec.frame.name(),
            r.road_label
        ),
        "time [s]",
        format!("{what} [{unit}]"),
    );
    for (label, name, style) in [
        ("wheel", cols[0], LineStyle::Solid),
        ("difference", cols[1], LineStyle::Dotted),
        ("body", cols[2], LineStyle::Dashed),
    ] {
        let y: Vec<f64> = col(r, name).iter().map(|v| v * scale).collect();
        c = c.with_series(Series::new(label, t.clone(), y).with_style(style));
    }
    if zoomed {
        let (lo, hi) = zoom(r);
        c = c.x_range(lo, hi);
    }
    c
}

/// Write the figures of one run into `dir`; returns the file names written.
pub fn write_run(dir: &Path, r: &RunResult) -> anyhow::Result<Vec<String>> {
    let mut written = Vec::new();
    let mut put = |name: &str, svg: String| -> anyhow::Result<()> {
        write_atomic(&dir.join(name), svg.as_bytes())?;
        written.push(name.to_string());
        Ok(())
    };
    let disp = ["wheel_z_m", "difference_z_m", "body_z_m"];
    let vel = ["wheel_v_m_s", "difference_v_m_s", "body_v_m_s"];
    let acc = ["wheel_a_m_s2", "difference_a_m_s2", "body_a_m_s2"];
    put(
        "displacement.svg",
        render_svg(&wdb(r, "displacement", "mm", 1e3, disp, false))?,
    )?;
    put(
        "velocity.svg",
        render_svg_stack(&[
            wdb(r, "velocity", "m/s", 1.0, vel, false),
            wdb(r, "velocity", "m/s", 1.0, vel, true),
        ])?,
    )?;
    put(
        "acceleration.svg",
        render_svg_stack(&[
            wdb(r, "acceleration", "m/s²", 1.0, acc, false),
            wdb(r, "acceleration", "m/s²", 1.0, acc, true),
        ])?,
    )?;
    let t = col(r, "time_s");
    if r.spec.concept.has_pressure() {
        let p: Vec<f64> = col(r, "pressure_gauge_pa")
            .iter()
            .map(|v| v / 1e5)
            .collect();
        let g: Vec<f64> = col(r, "gas_pressure_gauge_pa")
            .iter()
            .map(|v| v / 1e5)
            .collect();
        let chart = Chart::new(
            format!(
                "{} — pressure, gauge ({}, {})",
                r.spec.concept.name(),
                r.spec.form.name(),
                r.spec.frame.name()
            ),
            "time [s]",
            "pressure [bar]",
        )
        .with_series(Series::new("load chamber", t.clone(), p))
        .with_series(Series::new("gas", t.clone(), g).with_style(LineStyle::Dashed));
        let zoomed = chart.clone().x_range(zoom(r).0, zoom(r).1);
        put("pressure.svg", render_svg_stack(&[chart, zoomed])?)?;
    }
    if r.spec.frame == sdu_sim::FrameKind::TwoDof {
        let f = col(r, "contact_force_n");
        let chart = Chart::new(
            format!("{} — roller contact force", r.spec.concept.name()),
            "time [s]",
            "force [N]",
        )
        .with_series(Series::new("contact force", t.clone(), f));
        let zoomed = chart.clone().x_range(zoom(r).0, zoom(r).1);
        put("contact_force.svg", render_svg_stack(&[chart, zoomed])?)?;
    }
    if r.series.column("gas_mass_kg").is_some() {
        let name = r.spec.concept.name();
        let scaled = |c: &str, k: f64| -> Vec<f64> { col(r, c).iter().map(|v| v * k).collect() };
        let height = Chart::new(
            format!("{name} — stroke (ride height) and load"),
            "time [s]",
            "stroke [mm] / mass [kg]/10",
        )
        .with_series(Series::new(
            "absolute stroke [mm]",
            t.clone(),
            scaled("absolute_stroke_m", 1e3),
        ))
        .with_series(
            Series::new(
                "sprung mass [kg]/10",
                t.clone(),
                scaled("sprung_mass_kg", 0.1),
            )
            .with_style(LineStyle::Dashed),
        );
        let gas = Chart::new(
            format!("{name} — gas"),
            "time [s]",
            "gas mass [g] / pressure [bar]",
        )
        .with_series(Series::new(
            "gas mass [g]",
            t.clone(),
            scaled("gas_mass_kg", 1e3),
        ))
        .with_series(
            Series::new(
                "gas pressure, gauge [bar]",
                t.clone(),
                scaled("gas_pressure_gauge_pa", 1e-5),
            )
            .with_style(LineStyle::Dashed),
        )
        .with_series(
            Series::new(
                "reservoir pressure, gauge [bar]",
                t.clone(),
                scaled("reservoir_pressure_gauge_pa", 1e-5),
            )
            .with_style(LineStyle::Dotted),
        );
        let act = Chart::new(
            format!("{name} — actuators"),
            "time [s]",
            "plunger [steps] / valve state ×100",
        )
        .with_series(Series::new(
            "plunger position [steps]",
            t.clone(),
            col(r, "plunger_position_steps"),
        ))
        .with_series(
            Series::new(
                "fill valve open ×100",
                t.clone(),
                scaled("fill_valve_open", 100.0),
            )
            .with_style(LineStyle::Dashed),
        )
        .with_series(
            Series::new(
                "vent valve open ×100",
                t.clone(),
                scaled("vent_valve_open", 100.0),
            )
            .with_style(LineStyle::Dotted),
        )
        .with_series(Series::new(
            "stepper alarm ×100",
            t.clone(),
            scaled("stepper_alarm", 100.0),
        ));
        put("strut_state.svg", render_svg_stack(&[height, gas, act])?)?;
    }
    // A figure this run does not have must not survive from an earlier run in the same dir.
    for stale in ["pressure.svg", "contact_force.svg", "strut_state.svg"] {
        let path = dir.join(stale);
        if !written.iter().any(|w| w == stale) && path.exists() {
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove stale {}", path.display()))?;
        }
    }
    Ok(written)
}

/// Overlay of one column for every run.
fn overlay(
    runs: &[RunResult],
    name: &str,
    what: &str,
    unit: &str,
    scale: f64,
    zoomed: bool,
) -> Chart {
    let first = &runs[0];
    let mut c = Chart::new(
        format!(
            "{what}, all concepts ({}, {}): {}",
            first.spec.form.name(),
            first.spec.frame.name(),
            first.road_label
        ),
        "time [s]",
        format!("{what} [{unit}]"),
    );
    // Alternate dash patterns too: identical curves (coil-over and thesis air spring) stay visible.
    let styles = [LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted];
    for (i, r) in runs.iter().enumerate() {
        let t = col(r, "time_s");
        let y: Vec<f64> = col(r, name).iter().map(|v| v * scale).collect();
        c = c.with_series(
            Series::new(r.spec.concept.name(), t, y).with_style(styles[i % styles.len()]),
        );
    }
    if zoomed {
        let (lo, hi) = zoom(first);
        c = c.x_range(lo, hi);
    }
    c
}

/// Write the comparison overlays into `dir`.
pub fn write_compare(dir: &Path, runs: &[RunResult]) -> anyhow::Result<Vec<String>> {
    let mut written = Vec::new();
    for (file, svg) in compare_figures(runs)? {
        write_atomic(&dir.join(&file), svg.as_bytes())?;
        written.push(file);
    }
    Ok(written)
}

/// The comparison overlays as (file name, SVG document), in order.
pub fn compare_figures(runs: &[RunResult]) -> anyhow::Result<Vec<(String, String)>> {
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    let mut figures = Vec::new();
    let figs = [
        (
            "body_displacement.svg",
            "body_z_m",
            "body displacement",
            "mm",
            1e3,
        ),
        (
            "body_velocity.svg",
            "body_v_m_s",
            "body velocity",
            "m/s",
            1.0,
        ),
        (
            "body_acceleration.svg",
            "body_a_m_s2",
            "body acceleration",
            "m/s²",
            1.0,
        ),
    ];
    for (file, name, what, unit, scale) in figs {
        let svg = render_svg_stack(&[
            overlay(runs, name, what, unit, scale, false),
            overlay(runs, name, what, unit, scale, true),
        ])
        .with_context(|| format!("plotting {file}"))?;
        figures.push((file.to_string(), svg));
    }
    let gas: Vec<RunResult> = runs
        .iter()
        .filter(|r| r.spec.concept.has_pressure())
        .cloned()
        .collect();
    if !gas.is_empty() {
        let c = overlay(
            &gas,
            "pressure_gauge_pa",
            "pressure (gauge)",
            "bar",
            1e-5,
            false,
        );
        figures.push(("pressure.svg".to_string(), render_svg(&c)?));
    }
    Ok(figures)
}
