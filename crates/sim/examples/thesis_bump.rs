//! Print the headline metrics of every concept over the thesis bump, both forms, both frames.
//!
//! Run: `cargo run --release -p sdu-sim --example thesis_bump`
//! (the embedded thesis unit; the CLI's `sdu compare` does the same with configuration files
//! and plots).

use sdu_model::UnitParams;
use sdu_sim::{Concept, Form, FrameKind, RunSpec, simulate};

fn main() {
    let p = UnitParams::THESIS;
    println!(
        "{:<15} {:<9} {:<5} {:>9} {:>9} {:>8} {:>8} {:>9} {:>9} {:>9} {:>7}",
        "concept",
        "form",
        "frame",
        "xb_mm",
        "xw_mm",
        "vb_m_s",
        "vw_m_s",
        "iso_v_%",
        "settle_s",
        "pmax_bar",
        "steps"
    );
    for frame in [FrameKind::OneDof, FrameKind::TwoDof] {
        for form in [Form::Thesis, Form::Physical] {
            for c in Concept::ALL {
                match simulate(&p, &RunSpec::thesis_bump(c, form, frame)) {
                    Ok(r) => {
                        let m = &r.metrics;
                        println!(
                            "{:<15} {:<9} {:<5} {:>9.3} {:>9.3} {:>8.3} {:>8.3} {:>9.2} {:>9.3} {:>9.2} {:>7}",
                            c.name(),
                            form.name(),
                            frame.name(),
                            m.peak_body_displacement_m * 1e3,
                            m.peak_wheel_displacement_m * 1e3,
                            m.peak_body_velocity_m_s,
                            m.peak_wheel_velocity_m_s,
                            m.isolation_velocity_pct,
                            m.settling_time_s.unwrap_or(f64::NAN),
                            m.max_pressure_bar.unwrap_or(f64::NAN),
                            r.stats.accepted_steps
                        );
                    }
                    Err(e) => println!("{} {} {}: error {e}", c.name(), form.name(), frame.name()),
                }
            }
        }
    }
}
