//! Opens a rendered report in headless Chromium through
//! `scripts/check-report-html.sh`. Needs Debian's `chromium` at
//! `/usr/bin/chromium`, so it is ignored by default; run it with
//!
//! ```text
//! cargo test -p sdu-report --test chromium -- --ignored
//! ```

use std::path::Path;
use std::process::Command;

use sdu_plot::{Chart, LineStyle, Series, render_svg};
use sdu_report::{Block, Cell, Report, Section, Table, section_ids, write_html};

const CHROMIUM: &str = "/usr/bin/chromium";

/// A report with every block kind, nested sections and a real plotters figure.
fn sample_report() -> Report {
    let t: Vec<f64> = (0..300).map(|i| f64::from(i) * 0.01).collect();
    let z: Vec<f64> = t
        .iter()
        .map(|t| 0.02 * (1.0 - (-2.0 * t).exp() * (9.0 * t).cos()))
        .collect();
    let chart = Chart::new("Body heave after a 20 mm step", "time [s]", "z [m]")
        .with_series(Series::new("z_body", t.clone(), z))
        .with_series(Series::new("z_road", t, vec![0.02; 300]).with_style(LineStyle::Dashed));
    let svg = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{}",
        render_svg(&chart).expect("plot renders")
    );
    Report::new("SDU sample report", "every block kind <&> \"quotes\" 'too'")
        .with_section(
            Section::new("summary", "Summary")
                .with_block(Block::Paragraph("Escaped text: a < b && c > d.".into()))
                .with_block(Block::List(vec!["first".into(), "second".into()]))
                .with_block(Block::Verdict {
                    pass: true,
                    text: "Static sag within limits.".into(),
                })
                .with_block(Block::Verdict {
                    pass: false,
                    text: "Motor speed above rating.".into(),
                }),
        )
        .with_section(
            Section::new("ratings", "Ratings")
                .with_block(Block::Table(Table {
                    caption: "Ratings".into(),
                    headers: vec!["check".into(), "value".into(), "verdict".into()],
                    rows: vec![
                        vec![
                            Cell::text("torque [N·m]"),
                            Cell::num("12.3"),
                            Cell::pass(true),
                        ],
                        vec![
                            Cell::text("speed [rpm]"),
                            Cell::num(3120),
                            Cell::pass(false),
                        ],
                    ],
                }))
                .with_subsection(Section::new("heave", "Heave").with_block(Block::Figure {
                    svg,
                    caption: "Body heave".into(),
                }))
                .with_subsection(Section::new("broken", "Broken figure").with_block(
                    Block::Figure {
                        svg: "not an svg".into(),
                        caption: "shown as an error note".into(),
                    },
                ))
                .with_subsection(
                    Section::new("reproduce", "Reproduce")
                        .with_block(Block::Code("sdu design rating --format json".into())),
                ),
        )
}

#[test]
#[ignore = "needs headless Chromium (/usr/bin/chromium); run with -- --ignored"]
fn chromium_renders_the_report() {
    assert!(
        Path::new(CHROMIUM).exists(),
        "SKIPPED AS FAILURE: {CHROMIUM} is not installed (Debian: apt-get install -y chromium)"
    );
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("chromium");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("sample report.html");
    let report = sample_report();
    write_html(&report, &path).expect("writes the report");

    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/check-report-html.sh");
    let ids = section_ids(&report);
    let output = Command::new("bash")
        .arg(&script)
        .arg(&path)
        .args(&ids)
        .env("CHROMIUM", CHROMIUM)
        .output()
        .expect("runs the check script");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    println!("{stdout}");
    eprintln!("{stderr}");
    assert!(output.status.success(), "check failed: {stdout}\n{stderr}");
    for id in &ids {
        assert!(
            stdout.contains(&format!("found section id=\"{id}\"")),
            "{id}"
        );
    }
    assert!(stdout.contains("OK:"));
}

#[test]
#[ignore = "needs headless Chromium (/usr/bin/chromium); run with -- --ignored"]
fn chromium_check_fails_for_a_missing_section() {
    assert!(
        Path::new(CHROMIUM).exists(),
        "SKIPPED AS FAILURE: {CHROMIUM} is not installed (Debian: apt-get install -y chromium)"
    );
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("chromium-missing");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("report.html");
    write_html(&sample_report(), &path).expect("writes the report");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/check-report-html.sh");
    let output = Command::new("bash")
        .arg(&script)
        .arg(&path)
        .args(["summary", "no-such-section"])
        .env("CHROMIUM", CHROMIUM)
        .output()
        .expect("runs the check script");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("section id=\"no-such-section\" not in the rendered DOM"),
        "{stderr}"
    );
}
