//! The report's `frequency` section: the five concepts linearised about their static
//! equilibrium (`sdu-frequency`, 2-DOF frame, physical form) — their modes, and the
//! body-acceleration transmissibility over 0.5–50 Hz in one figure.
//!
//! Why in the report: comfort and road holding are read in the frequency domain first; the
//! modes say where a concept's body and wheel resonate and how well damped they are.

use sdu_frequency::{Linear, Mode, log_frequencies};
use sdu_report::{Block, Cell, Section, Table};
use sdu_sim::{Concept, Form, FrameKind};

/// One concept's linear response.
#[derive(Clone, Debug)]
pub struct ConceptResponse {
    /// The concept.
    pub concept: Concept,
    /// Its modes.
    pub modes: Vec<Mode>,
    /// (frequency \[Hz\], |body acceleration| per m of floor \[(m/s²)/m\]).
    pub body_acceleration: Vec<(f64, f64)>,
}

/// The band of the figure \[Hz\] (the 0.5–50 Hz: the body and wheel modes and the
/// ISO 2631-1 weighting's main band).
pub const BAND_HZ: (f64, f64) = (0.5, 50.0);

/// Every concept of `p`, physical form, 2-DOF; an error names the concept.
pub fn compute(p: &sdu_model::UnitParams) -> Result<Vec<ConceptResponse>, String> {
    let freqs = log_frequencies(BAND_HZ.0, BAND_HZ.1, 120);
    Concept::ALL
        .iter()
        .map(|&c| {
            let lin = Linear::of(p, c, Form::Physical, FrameKind::TwoDof)
                .map_err(|e| format!("{}: {e}", c.name()))?;
            let mut body = Vec::with_capacity(freqs.len());
            for &f in &freqs {
                let r = lin.response(f).map_err(|e| format!("{}: {e}", c.name()))?;
                body.push((f, r[0].magnitude));
            }
            Ok(ConceptResponse {
                concept: c,
                modes: lin.modes(),
                body_acceleration: body,
            })
        })
        .collect()
}

/// The section for `r`.
pub fn section(r: &[ConceptResponse]) -> Section {
    let mut s = Section::new("frequency", "Frequency response (linearised)").with_block(
        Block::Paragraph(
            "Each concept in its physical form on the 2-DOF frame, linearised about its static equilibrium (the Jacobian of the model's own right-hand side; sdu frequency, docs/frequency.md): its modes, and the body-acceleration transmissibility per metre of floor height. A linearisation leaves out what depends on the amplitude (the oleo's quadratic orifice, friction): sdu frequency --amplitude runs the stepped sine.".into(),
        ),
    );
    let rows = r
        .iter()
        .map(|c| {
            let m = |k: usize| {
                c.modes.get(k).map_or(String::from("-"), |m| {
                    format!("{:.3} Hz, ζ {:.3}", m.natural_frequency_hz, m.damping_ratio)
                })
            };
            vec![
                Cell::text(c.concept.name()),
                Cell::text(m(0)),
                Cell::text(m(1)),
                Cell::text(m(2)),
            ]
        })
        .collect();
    s = s.with_block(Block::Table(Table {
        caption: "Modes (natural frequency and damping ratio, by frequency)".into(),
        headers: ["concept", "mode 1", "mode 2", "mode 3"]
            .map(String::from)
            .to_vec(),
        rows,
    }));
    let mut chart = sdu_plot::Chart::new(
        "Body-acceleration transmissibility",
        "log10 frequency [Hz]",
        "|a_body / z_floor| [dB re 1 (m/s²)/m]",
    );
    for c in r {
        let (x, y): (Vec<f64>, Vec<f64>) = c
            .body_acceleration
            .iter()
            .map(|(f, h)| (f.log10(), 20.0 * h.log10()))
            .unzip();
        chart = chart.with_series(sdu_plot::Series::new(c.concept.name(), x, y));
    }
    s.with_block(match sdu_plot::render_svg(&chart) {
        Ok(svg) => Block::Figure {
            svg,
            caption: format!(
                "Body-acceleration transmissibility, {}–{} Hz, five concepts (physical form, 2-DOF, linearised)",
                BAND_HZ.0, BAND_HZ.1
            ),
        },
        Err(e) => Block::Verdict {
            pass: false,
            text: format!("the figure could not be drawn: {e}"),
        },
    })
}
