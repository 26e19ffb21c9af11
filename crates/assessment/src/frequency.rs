//! The report's `frequency` section: the five concepts linearised about their static
//! equilibrium (`sdu-frequency`, 2-DOF frame, physical form) — their modes, their RMS
//! response travelling over an ISO 8608 floor (comfort `a_w`, suspension travel, dynamic
//! wheel load), the body-acceleration transmissibility over 0.5–50 Hz in one figure; and the
//! modes of the full-vehicle twin (heave, pitch, roll, wheel hop) with the thesis strut.
//!
//! Why in the report: comfort and road holding are read in the frequency domain first; the
//! modes say where a concept's body and wheel resonate and how well damped they are.

use sdu_frequency::indices::{FloorResponse, iso8608_response};
use sdu_frequency::{Linear, Mode, log_frequencies};
use sdu_report::{Block, Cell, Section, Table};
use sdu_sim::iso8608::RoughnessClass;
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
    /// The RMS response on the [`FLOOR_CLASS`] floor at the vehicle's top speed.
    pub floor: FloorResponse,
}

/// The floor of the comfort and road-holding table: ISO 8608 class B, the class of the SIL's
/// `iso-floor` scenario (a road standard's floor, its band ending at 2.83 cycles/m; the
/// factory floors of DIN 18202 are the `factory-floor` scenario's).
pub const FLOOR_CLASS: RoughnessClass = RoughnessClass::B;

/// The band of the figure \[Hz\] (the 0.5–50 Hz: the body and wheel modes and the
/// ISO 2631-1 weighting's main band).
pub const BAND_HZ: (f64, f64) = (0.5, 50.0);

/// What the section shows: the concepts on the quarter car and the vehicle twin's modes.
#[derive(Clone, Debug)]
pub struct Frequency {
    /// Every concept, physical form, 2-DOF.
    pub concepts: Vec<ConceptResponse>,
    /// The passive vehicle twin with the physical oleo (`sdu frequency --vehicle`), its
    /// modes by frequency.
    pub vehicle_modes: Vec<Mode>,
}

/// The section's figures for the unit `p`; an error names the concept or the vehicle.
pub fn compute(p: &sdu_model::UnitParams) -> Result<Frequency, String> {
    let twin = sdu_sim::vehicle::VehicleTwinParams::thesis_default(p);
    let vehicle = Linear::of_vehicle(
        &twin,
        sdu_sim::vehicle::Suspension::default(),
        [1.0; 4],
        sdu_sim::vehicle::Corner::Fl,
    )
    .map_err(|e| format!("the vehicle twin: {e}"))?;
    Ok(Frequency {
        concepts: concepts(p)?,
        vehicle_modes: vehicle
            .modes()
            .map_err(|e| format!("the vehicle twin: {e}"))?,
    })
}

/// Every concept of `p`, physical form, 2-DOF; an error names the concept.
fn concepts(p: &sdu_model::UnitParams) -> Result<Vec<ConceptResponse>, String> {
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
            let floor = iso8608_response(&lin, FLOOR_CLASS, p.vehicle.max_speed_m_s)
                .map_err(|e| format!("{}: {e}", c.name()))?;
            Ok(ConceptResponse {
                concept: c,
                modes: lin.modes().map_err(|e| format!("{}: {e}", c.name()))?,
                body_acceleration: body,
                floor,
            })
        })
        .collect()
}

/// The section for `f`.
pub fn section(f: &Frequency) -> Section {
    let r = &f.concepts;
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
    if let Some(first) = r.first() {
        let f = &first.floor;
        let rows = r
            .iter()
            .map(|c| {
                let fr = &c.floor;
                vec![
                    Cell::text(c.concept.name()),
                    Cell::num(format!("{:.3}", fr.body_acceleration_wk_rms_m_s2)),
                    Cell::num(format!("{:.3}", fr.body_acceleration_rms_m_s2)),
                    Cell::num(format!("{:.2}", fr.stroke_rms_m * 1e3)),
                    Cell::num(
                        fr.dynamic_contact_force_rms_n
                            .map_or("-".into(), |n| format!("{n:.0}")),
                    ),
                    Cell::num(
                        fr.dynamic_contact_force_rms_pct_of_static
                            .map_or("-".into(), |p| format!("{p:.1}")),
                    ),
                ]
            })
            .collect();
        s = s.with_block(Block::Table(Table {
            caption: format!(
                "Comfort and road holding, linearised, travelling at {} m/s (vehicle.max_speed_m_s) over an ISO 8608 class {} floor (the SIL iso-floor scenario's), {:.3}–{:.2} Hz: RMS responses, a_w Wk-weighted per ISO 2631-1 (sdu frequency --floor-class)",
                f.speed_m_s, f.class, f.band_hz.0, f.band_hz.1
            ),
            headers: [
                "concept",
                "a_w [m/s²]",
                "body a RMS [m/s²]",
                "stroke RMS [mm]",
                "dyn. contact force RMS [N]",
                "of static [%]",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        }));
    }
    if !f.vehicle_modes.is_empty() {
        let rows = f
            .vehicle_modes
            .iter()
            .map(|m| {
                vec![
                    Cell::text(m.label.unwrap_or("-")),
                    Cell::num(format!("{:.3}", m.natural_frequency_hz)),
                    Cell::num(format!("{:.3}", m.damping_ratio)),
                ]
            })
            .collect();
        s = s.with_block(Block::Table(Table {
            caption: "The vehicle twin's modes: passive (motors off, valves closed, plunger at its configured opening), physical oleo struts, linearised about the static equilibrium (sdu frequency --vehicle; a real eigenvalue is a first-order mode, ζ = 1)".into(),
            headers: ["mode (most kinetic energy in)", "natural frequency [Hz]", "damping ratio"]
                .map(String::from)
                .to_vec(),
            rows,
        }));
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_table_has_every_concept_and_the_road_holding_of_the_2dof_frame() {
        let c = sdu_config::Config::thesis_default().expect("embedded default");
        let f = compute(c.unit()).expect("linearises");
        let sec = section(&f);
        let r = &f.concepts;
        let table = sec
            .blocks
            .iter()
            .find_map(|b| match b {
                Block::Table(t) if t.caption.starts_with("Comfort and road holding") => Some(t),
                _ => None,
            })
            .expect("the floor table");
        assert_eq!(table.rows.len(), Concept::ALL.len());
        assert!(table.caption.contains("class B"), "{}", table.caption);
        for (row, cr) in table.rows.iter().zip(r) {
            // The a_w cell is the concept's own response at the vehicle's top speed.
            let want = iso8608_response(
                &Linear::of(c.unit(), cr.concept, Form::Physical, FrameKind::TwoDof)
                    .expect("linear"),
                FLOOR_CLASS,
                c.unit().vehicle.max_speed_m_s,
            )
            .expect("floor");
            assert_eq!(
                row[1].text,
                format!("{:.3}", want.body_acceleration_wk_rms_m_s2)
            );
            assert!(want.body_acceleration_wk_rms_m_s2 > 0.0);
            assert!(want.dynamic_contact_force_rms_pct_of_static.is_some());
        }
    }

    #[test]
    fn the_vehicle_modes_are_the_twins_and_include_its_heave() {
        let c = sdu_config::Config::thesis_default().expect("embedded default");
        let f = compute(c.unit()).expect("linearises");
        let twin = sdu_sim::vehicle::VehicleTwinParams::thesis_default(c.unit());
        let want = Linear::of_vehicle(
            &twin,
            sdu_sim::vehicle::Suspension::default(),
            [1.0; 4],
            sdu_sim::vehicle::Corner::Fl,
        )
        .expect("vehicle")
        .modes()
        .expect("modes");
        assert_eq!(f.vehicle_modes, want);
        assert!(f.vehicle_modes.iter().any(|m| m.label == Some("heave")));
        let sec = section(&f);
        let table = sec
            .blocks
            .iter()
            .find_map(|b| match b {
                Block::Table(t) if t.caption.starts_with("The vehicle twin's modes") => Some(t),
                _ => None,
            })
            .expect("the vehicle table");
        assert_eq!(table.rows.len(), want.len());
    }
}
