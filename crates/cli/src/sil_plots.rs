//! SVG figures of a recorded SIL run (`sdu sil`, `sdu report`): one stacked SVG per run with
//! body motion, contact forces, strut gas pressures, plunger and valves, wheel speeds,
//! motor torques, and the fault state.

use sdu_plot::{Chart, LineStyle, Series, decimate_min_max, render_svg_stack};
use sdu_sil::record::Trace;
use sdu_sil::scenario::RecordedRun;

/// Corner column prefixes and labels, in the wheel order FL, FR, RL, RR.
const CORNERS: [(&str, &str); 4] = [("fl", "FL"), ("fr", "FR"), ("rl", "RL"), ("rr", "RR")];

/// Height of one panel of the stack [px].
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

/// The stacked figure of one run of `scenario`; `max_points` decimates each series (min/max
/// per bucket, peaks kept) to keep an embedding page small. `None` when the run recorded
/// nothing.
pub fn run_figure(
    scenario: &str,
    run: &RecordedRun,
    max_points: Option<usize>,
) -> anyhow::Result<Option<String>> {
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
    Ok(Some(render_svg_stack(&charts)?))
}
