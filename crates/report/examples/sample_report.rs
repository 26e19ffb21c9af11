//! Writes a sample SDU report with every block kind to the path given.
//!
//! ```text
//! cargo run -p sdu-report --example sample_report -- target/sample-report.html
//! scripts/check-report-html.sh target/sample-report.html summary ratings heave reproduce
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use sdu_plot::{Chart, LineStyle, Series, render_svg};
use sdu_report::{Block, Cell, Report, Section, Table, section_ids, write_html};

fn heave_figure() -> Result<String, sdu_plot::PlotError> {
    let t: Vec<f64> = (0..300).map(|i| f64::from(i) * 0.01).collect();
    let z: Vec<f64> = t
        .iter()
        .map(|t| 0.02 * (1.0 - (-2.0 * t).exp() * (9.0 * t).cos()))
        .collect();
    let chart = Chart::new("Body heave after a 20 mm step", "time [s]", "z [m]")
        .with_series(Series::new("z_body", t.clone(), z))
        .with_series(Series::new("z_road", t, vec![0.02; 300]).with_style(LineStyle::Dashed));
    render_svg(&chart)
}

fn sample(svg: String) -> Report {
    Report::new(
        "SDU sample report",
        "thesis unit, physical model (illustrative numbers)",
    )
    .with_section(
        Section::new("summary", "Summary")
            .with_block(Block::Paragraph(
                "An illustration of every block kind of sdu-report; the numbers are made up."
                    .into(),
            ))
            .with_block(Block::List(vec![
                "Static sag at nominal load".into(),
                "Motor and gearbox ratings".into(),
                "Body heave after a step".into(),
            ]))
            .with_block(Block::Verdict {
                pass: false,
                text: "One of two rating checks failed.".into(),
            }),
    )
    .with_section(
        Section::new("ratings", "Ratings")
            .with_block(Block::Table(Table {
                caption: "Motor and gearbox ratings".into(),
                headers: vec![
                    "check".into(),
                    "value".into(),
                    "limit".into(),
                    "verdict".into(),
                ],
                rows: vec![
                    vec![
                        Cell::text("output torque [N·m]"),
                        Cell::num(format!("{:.1}", 12.34)),
                        Cell::num(format!("{:.1}", 15.0)),
                        Cell::pass(true),
                    ],
                    vec![
                        Cell::text("motor speed [rpm]"),
                        Cell::num(3120),
                        Cell::num(3000),
                        Cell::pass(false),
                    ],
                ],
            }))
            .with_block(Block::Verdict {
                pass: true,
                text: "Torque within the gearbox rating.".into(),
            })
            .with_subsection(
                Section::new("heave", "Body heave").with_block(Block::Figure {
                    svg,
                    caption: "Body heave after a 20 mm road step, FL unit".into(),
                }),
            ),
    )
    .with_section(
        Section::new("reproduce", "Reproduce").with_block(Block::Code(
            "sdu design rating --config configs/thesis-unit.toml --format json".into(),
        )),
    )
}

fn main() -> ExitCode {
    let Some(path) = std::env::args_os().nth(1).map(PathBuf::from) else {
        eprintln!("usage: sample_report OUT.html");
        return ExitCode::from(2);
    };
    let svg = match heave_figure() {
        Ok(svg) => svg,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let report = sample(svg);
    if let Err(e) = write_html(&report, &path) {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    println!("wrote {}", path.display());
    println!("sections: {}", section_ids(&report).join(" "));
    ExitCode::SUCCESS
}
