//! The five-concept comparison of thesis §4: the same floor, frame and form for every concept
//! ([`compare`]), over one or more forms ([`compare_forms`], what `sdu compare` and the
//! engineering report run), and the columns of its table ([`columns`]) — one definition, so
//! that every rendering of the comparison shows the same figures.

use crate::concept::{Concept, Form};
use crate::frame::FrameKind;
use crate::road::RoadSpec;
use crate::simulate::{RunResult, RunSpec, SimError, simulate};
use sdu_model::UnitParams;

/// Settings shared by all five runs.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareSpec {
    /// Model form.
    pub form: Form,
    /// Frame.
    pub frame: FrameKind,
    /// Floor.
    pub road: RoadSpec,
    /// Speed [m/s].
    pub speed_m_s: f64,
    /// Duration \[s\].
    pub duration_s: f64,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
}

/// Run every concept; results in thesis order (a)–(e).
pub fn compare(p: &UnitParams, spec: &CompareSpec) -> Result<Vec<RunResult>, SimError> {
    Concept::ALL
        .iter()
        .map(|&concept| {
            let mut run = RunSpec::thesis_bump(concept, spec.form, spec.frame);
            run.road = spec.road.clone();
            run.speed_m_s = spec.speed_m_s;
            run.duration_s = spec.duration_s;
            run.sample_rate_hz = spec.sample_rate_hz;
            simulate(p, &run)
        })
        .collect()
}

/// A comparison over one or more model forms: the settings shared by every run.
#[derive(Clone, Debug, PartialEq)]
pub struct ComparisonSpec {
    /// The model forms, in the order the runs are made and shown.
    pub forms: Vec<Form>,
    /// Frame.
    pub frame: FrameKind,
    /// Floor.
    pub road: RoadSpec,
    /// Speed [m/s].
    pub speed_m_s: f64,
    /// Duration \[s\].
    pub duration_s: f64,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
}

impl ComparisonSpec {
    /// The settings of the runs of one form.
    pub fn of_form(&self, form: Form) -> CompareSpec {
        CompareSpec {
            form,
            frame: self.frame,
            road: self.road.clone(),
            speed_m_s: self.speed_m_s,
            duration_s: self.duration_s,
            sample_rate_hz: self.sample_rate_hz,
        }
    }
}

/// A comparison: every run, per form, and the title line.
#[derive(Clone, Debug)]
pub struct Compared {
    /// Title line (frame, floor, speed, duration), ending in a newline.
    pub title: String,
    /// Floor label.
    pub road_label: String,
    /// Travel speed [m/s].
    pub speed_m_s: f64,
    /// The runs of each form, in concept order.
    pub per_form: Vec<(Form, Vec<RunResult>)>,
    /// All runs, form by form.
    pub all: Vec<RunResult>,
}

/// Run every concept in every form of `spec`.
pub fn compare_forms(p: &UnitParams, spec: &ComparisonSpec) -> Result<Compared, SimError> {
    let mut all = Vec::new();
    let mut per_form = Vec::with_capacity(spec.forms.len());
    for &form in &spec.forms {
        let runs = compare(p, &spec.of_form(form))?;
        all.extend(runs.iter().cloned());
        per_form.push((form, runs));
    }
    let road_label = spec.road.label(p);
    let title = format!(
        "Five spring-damper concepts (thesis §4), {} frame, {} at {} m/s, {} s\n",
        spec.frame.name(),
        road_label,
        spec.speed_m_s,
        spec.duration_s
    );
    Ok(Compared {
        title,
        road_label,
        speed_m_s: spec.speed_m_s,
        per_form,
        all,
    })
}

/// One column of the comparison table.
pub struct Col {
    /// Heading (with unit).
    pub head: &'static str,
    /// The cell of a run.
    pub get: fn(&RunResult) -> String,
}

fn opt(v: Option<f64>, scale: f64, d: usize) -> String {
    v.map_or("-".into(), |x| format!("{:.*}", d, x * scale))
}

/// The columns of the comparison table; the first two (concept, form) are text, the others
/// numbers.
pub fn columns() -> Vec<Col> {
    vec![
        Col {
            head: "concept",
            get: |r| r.spec.concept.name().into(),
        },
        Col {
            head: "form",
            get: |r| r.spec.form.name().into(),
        },
        Col {
            head: "body peak [mm]",
            get: |r| format!("{:.3}", r.metrics.peak_body_displacement_m * 1e3),
        },
        Col {
            head: "wheel peak [mm]",
            get: |r| format!("{:.3}", r.metrics.peak_wheel_displacement_m * 1e3),
        },
        Col {
            head: "body v [m/s]",
            get: |r| format!("{:.4}", r.metrics.peak_body_velocity_m_s),
        },
        Col {
            head: "wheel v [m/s]",
            get: |r| format!("{:.3}", r.metrics.peak_wheel_velocity_m_s),
        },
        Col {
            head: "body a [m/s²]",
            get: |r| format!("{:.2}", r.metrics.peak_body_acceleration_m_s2),
        },
        Col {
            head: "iso x/v/a [%]",
            get: |r| {
                let m = &r.metrics;
                format!(
                    "{:.1}/{:.1}/{:.1}",
                    m.isolation_displacement_pct,
                    m.isolation_velocity_pct,
                    m.isolation_acceleration_pct
                )
            },
        },
        Col {
            head: "settle [s]",
            get: |r| match (r.metrics.settling_time_s, r.metrics.settled) {
                (Some(t), Some(true)) => format!("{t:.3}"),
                (Some(t), _) => format!(">{t:.2}"),
                _ => "-".into(),
            },
        },
        Col {
            head: "a rms [m/s²]",
            get: |r| format!("{:.3}", r.metrics.rms_body_acceleration_m_s2),
        },
        Col {
            head: "stroke [mm]",
            get: |r| format!("{:.2}", r.metrics.max_stroke_m * 1e3),
        },
        Col {
            head: "min Fc [N]",
            get: |r| opt(r.metrics.min_contact_force_n, 1.0, 0),
        },
        Col {
            head: "lift-off",
            get: |r| {
                r.metrics
                    .contact_lost
                    .map_or("-".into(), |b| if b { "YES".into() } else { "no".into() })
            },
        },
        Col {
            head: "p min/max [bar]",
            get: |r| match (r.metrics.min_pressure_bar, r.metrics.max_pressure_bar) {
                (Some(a), Some(b)) => format!("{a:.2}/{b:.2}"),
                _ => "-".into(),
            },
        },
        Col {
            head: "gas p max [bar]",
            get: |r| opt(r.metrics.max_gas_pressure_bar, 1.0, 2),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_comparison_runs_every_concept_per_form_and_a_column_per_figure() {
        let p = sdu_model::UnitParams::THESIS;
        let spec = ComparisonSpec {
            forms: vec![Form::Thesis, Form::Physical],
            frame: FrameKind::TwoDof,
            road: RoadSpec::Bump(None, None),
            speed_m_s: 1.3,
            duration_s: 0.2,
            sample_rate_hz: 1000.0,
        };
        let c = compare_forms(&p, &spec).expect("runs");
        assert_eq!(c.per_form.len(), 2);
        assert_eq!(c.all.len(), 2 * Concept::ALL.len());
        assert_eq!(c.per_form[1].0, Form::Physical);
        assert!(c.title.contains("2dof frame") && c.title.ends_with("0.2 s\n"));
        let cols = columns();
        assert_eq!(cols[0].head, "concept");
        assert!(
            c.all
                .iter()
                .all(|r| cols.iter().all(|col| !(col.get)(r).is_empty()))
        );
    }
}
