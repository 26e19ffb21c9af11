//! Bode plots: per output, the magnitude (log–log) above the phase (log frequency), the
//! linearisation solid and each stepped-sine amplitude's first harmonic as a dashed or
//! dotted series over it.

use crate::{Harmonic, Response};
use sdu_plot::{Chart, LineStyle, PlotError, Series, render_svg_stack};

/// The file of output `name`'s Bode plot: `bode_<name>.svg`.
pub fn bode_file(name: &str) -> String {
    format!("bode_{name}.svg")
}

/// The magnitude's unit of a linear output with unit `unit`, per metre of floor height.
fn per_metre(unit: &str) -> String {
    if unit == "m" {
        "m/m".into()
    } else {
        format!("({unit})/m")
    }
}

/// The Bode plot of output `k` (name `name`, unit `unit`) as one SVG: `rows` are the
/// linearisation's response per frequency (all outputs, in [`crate::Linear::response`]
/// order), `stepped` each stepped-sine amplitude \[m\] with its harmonics per frequency (the
/// same frequencies).
pub fn bode_svg(
    title: &str,
    k: usize,
    name: &str,
    unit: &str,
    rows: &[(f64, Vec<Response>)],
    stepped: &[(f64, Vec<Vec<Harmonic>>)],
) -> Result<String, PlotError> {
    let f: Vec<f64> = rows.iter().map(|(f, _)| *f).collect();
    let pick = |get: &dyn Fn(&Response) -> f64| -> Vec<f64> {
        rows.iter()
            .map(|(_, r)| r.get(k).map_or(f64::NAN, get))
            .collect()
    };
    let mut mag = Chart::new(
        format!("{title}: {name}"),
        "frequency [Hz]",
        format!("|H| [{}]", per_metre(unit)),
    )
    .log_x()
    .log_y()
    .with_series(Series::new("linearised", f.clone(), pick(&|r| r.magnitude)));
    let mut phase = Chart::new("", "frequency [Hz]", "phase [deg]")
        .log_x()
        .with_series(Series::new("linearised", f.clone(), pick(&|r| r.phase_deg)));
    // A stepped sine that did not measure this output (the vehicle's heave, pitch, roll)
    // adds nothing.
    let measured = stepped
        .iter()
        .filter(|(_, per_f)| per_f.iter().any(|h| h.len() > k));
    for (i, (amp, per_f)) in measured.enumerate() {
        let style = if i % 2 == 0 {
            LineStyle::Dashed
        } else {
            LineStyle::Dotted
        };
        let label = format!("stepped sine {} mm", amp * 1e3);
        let get = |g: &dyn Fn(&Harmonic) -> f64| -> Vec<f64> {
            per_f.iter().map(|h| h.get(k).map_or(f64::NAN, g)).collect()
        };
        mag = mag.with_series(
            Series::new(label.clone(), f.clone(), get(&|h| h.magnitude)).with_style(style),
        );
        phase = phase
            .with_series(Series::new(label, f.clone(), get(&|h| h.phase_deg)).with_style(style));
    }
    render_svg_stack(&[mag, phase.size(sdu_plot::DEFAULT_WIDTH_PX, 300)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    #[test]
    fn a_bode_plot_has_both_panels_and_every_series() {
        let rows: Vec<(f64, Vec<Response>)> = [0.5, 5.0, 50.0]
            .iter()
            .map(|&f| {
                (
                    f,
                    vec![Response {
                        magnitude: 1.0 / f,
                        phase_deg: -90.0,
                    }],
                )
            })
            .collect();
        let h = Harmonic {
            h1: Complex::new(1.0, 0.0),
            magnitude: 1.0,
            phase_deg: 0.0,
            distortion: 0.0,
        };
        let stepped = vec![(1e-3, vec![vec![h]; 3]), (5e-3, vec![vec![h]; 3])];
        let svg = bode_svg("t", 0, "stroke_m", "m", &rows, &stepped).expect("render");
        assert!(svg.starts_with("<svg"));
        for s in [
            "linearised",
            "stepped sine 1 mm",
            "stepped sine 5 mm",
            "[m/m]",
            "phase [deg]",
        ] {
            assert!(svg.contains(s), "{s}");
        }
        assert_eq!(bode_file("stroke_m"), "bode_stroke_m.svg");
    }
}
