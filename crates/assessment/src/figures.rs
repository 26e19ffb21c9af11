//! SVG figures of the runs (`sdu simulate`), of a comparison (`sdu compare`, the report's
//! comparison section) and of a recorded SIL run (`sdu sil`, the report's scenarios), as
//! SVG text: one definition of each figure, whether a command writes it to a file or the
//! report embeds it.

use sdu_plot::{
    Chart, LineStyle, PlotError, Series, decimate_min_max, render_svg, render_svg_stack,
};
use sdu_sil::record::Trace;
use sdu_sil::scenario::RecordedRun;
use sdu_sim::RunResult;

/// A figure that could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("plotting {figure}")]
pub struct FigureError {
    /// Which figure (a file name, or `scenario / run`).
    pub figure: String,
    /// Why.
    #[source]
    pub source: PlotError,
}

fn plotting(figure: &str) -> impl FnOnce(PlotError) -> FigureError + '_ {
    move |source| FigureError {
        figure: figure.to_string(),
        source,
    }
}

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

/// Every file name [`run_figures`] may return; a run has those its concept and frame have.
pub const RUN_FIGURE_FILES: [&str; 6] = [
    "displacement.svg",
    "velocity.svg",
    "acceleration.svg",
    "pressure.svg",
    "contact_force.svg",
    "strut_state.svg",
];

/// The figures of one quarter-car run (thesis Fig. 4.5–4.33 layout: wheel, difference,
/// body), as (file name, SVG document), in order.
pub fn run_figures(r: &RunResult) -> Result<Vec<(String, String)>, FigureError> {
    let mut figures = Vec::new();
    let mut put = |name: &str, svg: Result<String, PlotError>| -> Result<(), FigureError> {
        figures.push((name.to_string(), svg.map_err(plotting(name))?));
        Ok(())
    };
    let disp = ["wheel_z_m", "difference_z_m", "body_z_m"];
    let vel = ["wheel_v_m_s", "difference_v_m_s", "body_v_m_s"];
    let acc = ["wheel_a_m_s2", "difference_a_m_s2", "body_a_m_s2"];
    put(
        "displacement.svg",
        render_svg(&wdb(r, "displacement", "mm", 1e3, disp, false)),
    )?;
    put(
        "velocity.svg",
        render_svg_stack(&[
            wdb(r, "velocity", "m/s", 1.0, vel, false),
            wdb(r, "velocity", "m/s", 1.0, vel, true),
        ]),
    )?;
    put(
        "acceleration.svg",
        render_svg_stack(&[
            wdb(r, "acceleration", "m/s²", 1.0, acc, false),
            wdb(r, "acceleration", "m/s²", 1.0, acc, true),
        ]),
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
        put("pressure.svg", render_svg_stack(&[chart, zoomed]))?;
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
        put("contact_force.svg", render_svg_stack(&[chart, zoomed]))?;
    }
    if r.series.column("gas_mass_kg").is_some() {
        let name = r.spec.concept.name();
        // A series of column `c` scaled by `k`.
        let line = |label: &str, c: &str, k: f64, style: LineStyle| {
            let y = col(r, c).iter().map(|v| v * k).collect();
            Series::new(label, t.clone(), y).with_style(style)
        };
        let height = Chart::new(
            format!("{name} — stroke (ride height) and load"),
            "time [s]",
            "stroke [mm] / mass [kg]/10",
        )
        .with_series(line(
            "absolute stroke [mm]",
            "absolute_stroke_m",
            1e3,
            LineStyle::Solid,
        ))
        .with_series(line(
            "sprung mass [kg]/10",
            "sprung_mass_kg",
            0.1,
            LineStyle::Dashed,
        ));
        let gas = Chart::new(
            format!("{name} — gas"),
            "time [s]",
            "gas mass [g] / pressure [bar]",
        )
        .with_series(line("gas mass [g]", "gas_mass_kg", 1e3, LineStyle::Solid))
        .with_series(line(
            "gas pressure, gauge [bar]",
            "gas_pressure_gauge_pa",
            1e-5,
            LineStyle::Dashed,
        ))
        .with_series(line(
            "reservoir pressure, gauge [bar]",
            "reservoir_pressure_gauge_pa",
            1e-5,
            LineStyle::Dotted,
        ));
        let act = Chart::new(
            format!("{name} — actuators"),
            "time [s]",
            "plunger [steps] / valve state ×100",
        )
        .with_series(line(
            "plunger position [steps]",
            "plunger_position_steps",
            1.0,
            LineStyle::Solid,
        ))
        .with_series(line(
            "fill valve open ×100",
            "fill_valve_open",
            100.0,
            LineStyle::Dashed,
        ))
        .with_series(line(
            "vent valve open ×100",
            "vent_valve_open",
            100.0,
            LineStyle::Dotted,
        ))
        .with_series(line(
            "stepper alarm ×100",
            "stepper_alarm",
            100.0,
            LineStyle::Solid,
        ));
        put("strut_state.svg", render_svg_stack(&[height, gas, act]))?;
    }
    Ok(figures)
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

/// The overlays of a comparison's runs (one form) as (file name, SVG document), in order.
pub fn compare_figures(runs: &[RunResult]) -> Result<Vec<(String, String)>, FigureError> {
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
        .map_err(plotting(file))?;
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
        let file = "pressure.svg";
        figures.push((file.to_string(), render_svg(&c).map_err(plotting(file))?));
    }
    Ok(figures)
}

/// Corner column prefixes and labels, in the wheel order FL, FR, RL, RR.
const CORNERS: [(&str, &str); 4] = [("fl", "FL"), ("fr", "FR"), ("rl", "RL"), ("rr", "RR")];

/// Height of one panel of the stack \[px\].
const PANEL_HEIGHT_PX: u32 = 300;

struct Figure<'a> {
    trace: &'a Trace,
    t: Vec<f64>,
    max_points: Option<usize>,
    title: String,
}

impl Figure<'_> {
    /// A series of column `name` scaled by `scale` (offset by `offset` first); `None` when
    /// the trace has no such column.
    fn series(
        &self,
        label: &str,
        name: &str,
        offset: f64,
        scale: f64,
        style: LineStyle,
    ) -> Option<Series> {
        let y: Vec<f64> = self
            .trace
            .column(name)
            .iter()
            .map(|v| (v - offset) * scale)
            .collect();
        self.values(label, y, style)
    }

    /// A series of computed values (one per sample); `None` when the lengths differ.
    fn values(&self, label: &str, y: Vec<f64>, style: LineStyle) -> Option<Series> {
        if y.len() != self.t.len() || y.is_empty() {
            return None;
        }
        let (x, y) = match self.max_points {
            Some(max) if y.len() > max => {
                let pts: Vec<(f64, f64)> = self.t.iter().copied().zip(y).collect();
                decimate_min_max(&pts, max).into_iter().unzip()
            }
            _ => (self.t.clone(), y),
        };
        Some(Series::new(label, x, y).with_style(style))
    }

    fn chart(&self, what: &str, y_label: &str, series: Vec<Option<Series>>) -> Option<Chart> {
        let mut c = Chart::new(format!("{} — {what}", self.title), "time [s]", y_label)
            .size(sdu_plot::DEFAULT_WIDTH_PX, PANEL_HEIGHT_PX);
        let mut any = false;
        for s in series.into_iter().flatten() {
            c = c.with_series(s);
            any = true;
        }
        any.then_some(c)
    }

    fn per_corner(&self, column: &str, scale: f64, style: LineStyle) -> Vec<Option<Series>> {
        CORNERS
            .iter()
            .map(|(p, l)| self.series(l, &format!("{p}_{column}"), 0.0, scale, style))
            .collect()
    }
}

/// The stacked figure of one recorded SIL run of `scenario` (body motion, contact forces,
/// strut gas pressures, plunger and valves, wheel speeds, motor torques, the fault state);
/// `max_points` decimates each series (min/max per bucket, peaks kept) to keep an embedding
/// page small. `None` when the run recorded nothing.
pub fn sil_run_figure(
    scenario: &str,
    run: &RecordedRun,
    max_points: Option<usize>,
) -> Result<Option<String>, FigureError> {
    let trace = &run.trace;
    let t = trace.column("t_s");
    if t.is_empty() {
        return Ok(None);
    }
    let f = Figure {
        trace,
        t,
        max_points,
        title: format!("{scenario} / {}", run.name),
    };
    let z0 = trace.column("z_m").first().copied().unwrap_or(0.0);
    let valves: Vec<Option<Series>> = CORNERS
        .iter()
        .map(|(p, l)| {
            let fill = trace.column(&format!("{p}_fill_open"));
            let vent = trace.column(&format!("{p}_vent_open"));
            if fill.len() != vent.len() {
                return None;
            }
            let y = fill
                .iter()
                .zip(&vent)
                .map(|(a, b)| (a - b) * 100.0)
                .collect();
            f.values(
                &format!("{l} valve ×100 (fill +, vent −)"),
                y,
                LineStyle::Dashed,
            )
        })
        .collect();
    let mut plunger = f.per_corner("plunger_steps", 1.0, LineStyle::Solid);
    for s in plunger.iter_mut().flatten() {
        s.label = format!("{} plunger [steps]", s.label);
    }
    plunger.extend(valves);
    let mut speeds = f.per_corner("wheel_speed_rad_s", 1.0, LineStyle::Solid);
    speeds.extend(CORNERS.iter().map(|(p, l)| {
        f.series(
            &format!("{l} target"),
            &format!("{p}_wheel_target_rad_s"),
            0.0,
            1.0,
            LineStyle::Dashed,
        )
    }));
    let mut faults = vec![
        f.series(
            "state severity",
            "state_severity",
            0.0,
            1.0,
            LineStyle::Solid,
        ),
        f.series(
            "reaction level",
            "reaction_level",
            0.0,
            1.0,
            LineStyle::Dashed,
        ),
    ];
    for (p, l) in CORNERS {
        faults.push(f.series(
            &format!("{l} fault mask"),
            &format!("{p}_fault_mask"),
            0.0,
            1.0,
            LineStyle::Dotted,
        ));
    }
    let charts: Vec<Chart> = [
        f.chart(
            "body motion",
            "Δz [mm] / pitch, roll [mrad]",
            vec![
                f.series("heave Δz [mm]", "z_m", z0, 1e3, LineStyle::Solid),
                f.series("pitch [mrad]", "pitch_rad", 0.0, 1e3, LineStyle::Dashed),
                f.series("roll [mrad]", "roll_rad", 0.0, 1e3, LineStyle::Dotted),
            ],
        ),
        f.chart(
            "contact forces",
            "contact force [N]",
            f.per_corner("contact_force_n", 1.0, LineStyle::Solid),
        ),
        f.chart(
            "strut gas pressure (gauge)",
            "gas pressure [bar]",
            f.per_corner("gas_pressure_gauge_pa", 1e-5, LineStyle::Solid),
        ),
        f.chart(
            "plunger and valves",
            "plunger [steps] / valve state ×100",
            plunger,
        ),
        f.chart("wheel speeds", "wheel speed [rad/s]", speeds),
        f.chart(
            "motor torques",
            "motor torque [N·m]",
            f.per_corner("motor_torque_n_m", 1.0, LineStyle::Solid),
        ),
        f.chart("faults", "severity / reaction / fault mask [bits]", faults),
    ]
    .into_iter()
    .flatten()
    .collect();
    if charts.is_empty() {
        return Ok(None);
    }
    render_svg_stack(&charts)
        .map(Some)
        .map_err(plotting(&f.title))
}

/// The PSD figure of an ISO 8608 run (`psd.svg`): body acceleration above contact force,
/// log–log, the zero-frequency bin left out (a log axis has no place for it).
pub fn psd_figure(p: &sdu_sim::psd::RunPsd, title: &str) -> Result<String, FigureError> {
    let f = &p.frequency_hz[1..];
    let panel = |what: &str, unit: &str, y: &[f64]| {
        Chart::new(
            format!(
                "{title}: {what} PSD (Welch, Hann, {} samples, 50 % overlap)",
                p.segment_len
            ),
            "frequency [Hz]",
            format!("PSD [{unit}]"),
        )
        .log_x()
        .log_y()
        .with_series(Series::new(what, f.to_vec(), y[1..].to_vec()))
    };
    render_svg_stack(&[
        panel(
            "body acceleration",
            "(m/s²)²/Hz",
            &p.body_a_psd_m2_s4_per_hz,
        ),
        panel("contact force", "N²/Hz", &p.contact_force_psd_n2_per_hz),
    ])
    .map_err(plotting("psd.svg"))
}
