//! Behaviour of the rendered page and of `write_html`, through the public API.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use sdu_plot::{Chart, Series, render_svg};
use sdu_report::{
    Block, Cell, CellClass, Report, ReportError, Section, Table, render_html, section_ids,
    write_html,
};

/// A string with every character that must be escaped, and markup.
const NASTY: &str = "<script>alert(\"R&D's\")</script>";
const NASTY_ESCAPED: &str = "&lt;script&gt;alert(&quot;R&amp;D&#39;s&quot;)&lt;/script&gt;";

fn plot_svg() -> String {
    let t: Vec<f64> = (0..100).map(|i| f64::from(i) * 0.01).collect();
    let z: Vec<f64> = t.iter().map(|t| (6.0 * t).sin()).collect();
    let chart = Chart::new("Body heave", "time [s]", "z [m]").with_series(Series::new("z", t, z));
    render_svg(&chart).expect("plot renders")
}

/// A report with every block kind, nested sections and awkward ids.
fn full_report() -> Report {
    let svg = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n\
         <!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\" \"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\">\n{}",
        plot_svg()
    );
    Report::new("SDU rating report", "thesis unit · physical model")
        .with_section(
            Section::new("Summary", "Summary")
                .with_block(Block::Paragraph("All checks of the thesis unit.".into()))
                .with_block(Block::Verdict {
                    pass: false,
                    text: "One check failed.".into(),
                })
                .with_subsection(
                    Section::new("summary", "Summary again")
                        .with_block(Block::List(vec!["one".into(), "two".into()])),
                ),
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
                            Cell::text("torque [N·m]"),
                            Cell::num("12.3"),
                            Cell::num(15),
                            Cell::pass(true),
                        ],
                        vec![
                            Cell::text("speed [rpm]"),
                            Cell::num(format!("{:.1}", 3120.04)),
                            Cell::num(3000),
                            Cell::pass(false),
                        ],
                    ],
                }))
                .with_subsection(Section::new("ratings/heave figure", "Heave").with_block(
                    Block::Figure {
                        svg,
                        caption: "Body heave over a 20 mm step".into(),
                    },
                ))
                .with_subsection(
                    Section::new("", "Reproduce")
                        .with_block(Block::Code("sdu design rating --config thesis.toml".into())),
                ),
        )
}

/// Checks that every opened element is closed in order (void elements and
/// `/>` aside): a crude but useful well-formedness test.
fn assert_balanced(html: &str) {
    const VOID: [&str; 6] = ["meta", "br", "hr", "img", "input", "link"];
    let mut stack: Vec<String> = Vec::new();
    let mut rest = html;
    while let Some(at) = rest.find('<') {
        rest = &rest[at..];
        let end = rest.find('>').expect("tag closed");
        let tag = &rest[1..end];
        rest = &rest[end + 1..];
        if tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack
                .pop()
                .unwrap_or_else(|| panic!("</{name}> without an open tag"));
            assert_eq!(open, name, "</{name}> closes <{open}>");
            continue;
        }
        let name: String = tag
            .chars()
            .take_while(|c| !c.is_whitespace() && *c != '/')
            .collect();
        if !(tag.ends_with('/') || VOID.contains(&name.as_str())) {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
}

fn all_ids(html: &str) -> Vec<String> {
    html.split(" id=\"")
        .skip(1)
        .map(|s| s[..s.find('"').expect("closed")].to_owned())
        .collect()
}

fn nav(html: &str) -> &str {
    let start = html
        .find("<nav id=\"toc\"")
        .expect("has a table of contents");
    let end = start + html[start..].find("</nav>").expect("nav closed");
    &html[start..end]
}

#[test]
fn page_is_html5_with_charset_lang_and_inline_style() {
    let html = render_html(&full_report());
    assert!(
        html.starts_with("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">")
    );
    assert!(html.contains("<title>SDU rating report</title>"));
    assert_eq!(html.matches("<style>").count(), 1);
    assert!(html.trim_end().ends_with("</html>"));
    assert_balanced(&html);
}

#[test]
fn every_text_is_escaped() {
    let report = Report::new(NASTY, NASTY).with_section(
        Section::new(NASTY, NASTY)
            .with_block(Block::Paragraph(NASTY.into()))
            .with_block(Block::List(vec![NASTY.into()]))
            .with_block(Block::Table(Table {
                caption: NASTY.into(),
                headers: vec![NASTY.into()],
                rows: vec![vec![Cell::text(NASTY)], vec![Cell::num(NASTY)]],
            }))
            .with_block(Block::Figure {
                svg: "<svg></svg>".into(),
                caption: NASTY.into(),
            })
            .with_block(Block::Verdict {
                pass: true,
                text: NASTY.into(),
            })
            .with_block(Block::Code(NASTY.into())),
    );
    let html = render_html(&report);
    assert!(!html.contains("<script"), "markup leaked");
    assert!(!html.contains("R&D"), "raw & leaked");
    // title, h1, subtitle, toc entry, h2, paragraph, list, caption, header,
    // two cells, figcaption, verdict, code.
    assert_eq!(html.matches(NASTY_ESCAPED).count(), 14);
    // The id is sanitised, not escaped.
    assert_eq!(section_ids(&report), ["script-alert-r-d-s-script"]);
    assert_balanced(&html);
}

#[test]
fn toc_links_to_every_section_and_subsection() {
    let report = full_report();
    let ids = section_ids(&report);
    assert_eq!(
        ids,
        [
            "summary",
            "summary-2",
            "ratings",
            "ratings-heave-figure",
            "reproduce"
        ]
    );
    let html = render_html(&report);
    let toc = nav(&html);
    assert_eq!(toc.matches("<a href=\"#").count(), ids.len());
    for id in &ids {
        assert!(
            toc.contains(&format!("<a href=\"#{id}\">")),
            "toc lacks {id}"
        );
        assert_eq!(
            html.matches(&format!("<section id=\"{id}\">")).count(),
            1,
            "{id}"
        );
    }
    // Nesting: the subsection's entry is inside its parent's list item.
    let parent = toc.find("href=\"#ratings\"").expect("parent");
    let child = toc.find("href=\"#ratings-heave-figure\"").expect("child");
    assert!(parent < child);
    assert!(toc[parent..child].contains("<ol>"));
}

#[test]
fn ids_in_the_page_are_unique_and_sanitised() {
    let report = Report::new("r", "")
        .with_section(Section::new("A", "a").with_subsection(Section::new("a", "a")))
        .with_section(Section::new("a", "a"))
        .with_section(Section::new("toc", "Contents?"))
        .with_section(Section::new("Ω", "Ω"));
    let html = render_html(&report);
    let ids = all_ids(&html);
    let unique: HashSet<&String> = ids.iter().collect();
    assert_eq!(unique.len(), ids.len(), "duplicate ids: {ids:?}");
    for id in &ids {
        assert!(
            id.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
            "{id}"
        );
    }
    assert_eq!(
        section_ids(&report),
        ["a", "a-2", "a-3", "toc-2", "section"]
    );
}

#[test]
fn figure_is_inlined_without_the_xml_declaration() {
    let html = render_html(&full_report());
    assert!(!html.contains("<?xml"));
    assert!(!html.contains("<!DOCTYPE svg"));
    assert_eq!(html.matches("<!DOCTYPE").count(), 1);
    let fig = html
        .find("<figure class=\"figure\">\n<svg ")
        .expect("svg inside figure");
    let close = fig + html[fig..].find("</figure>").expect("figure closed");
    let figure = &html[fig..close];
    assert!(figure.contains("</svg>\n<figcaption>"));
    assert!(figure.contains("Body heave over a 20 mm step</figcaption>"));
    assert!(figure.contains("<polyline"), "the plot's line is there");
}

#[test]
fn plot_svg_is_inlined_verbatim_except_the_namespace() {
    let svg = plot_svg();
    let inlined = sdu_report::inline_svg(&svg).expect("plotters output inlines");
    assert_eq!(
        inlined,
        svg.trim_end()
            .replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
    );
}

#[test]
fn a_non_svg_figure_is_an_error_note_not_a_panic() {
    let report =
        Report::new("r", "").with_section(Section::new("f", "F").with_block(Block::Figure {
            svg: "PNG\u{0}\u{1}binary".into(),
            caption: "broken".into(),
        }));
    let html = render_html(&report);
    assert!(html.contains("figure-error"));
    assert!(html.contains("no &lt;svg&gt; element"));
    assert!(html.contains("broken</figcaption>"));
    assert_balanced(&html);
}

#[test]
fn page_refers_to_nothing_outside_itself() {
    let html = render_html(&full_report());
    for needle in [
        "http://", "https://", "url(", "@import", "<link", "<script", "<img", "<iframe",
    ] {
        assert!(!html.contains(needle), "page contains {needle}");
    }
    // Every href and src points inside the page (or is inline data).
    for attr in [" href=\"", " src=\"", " xlink:href=\""] {
        for value in html.split(attr).skip(1) {
            assert!(
                value.starts_with('#') || value.starts_with("data:"),
                "{attr}{}",
                &value[..value.len().min(40)]
            );
        }
    }
}

#[test]
fn pass_and_fail_cells_are_classed_and_say_so() {
    assert_eq!(Cell::pass(true).text, "PASS");
    assert_eq!(Cell::pass(true).class, CellClass::Pass);
    assert_eq!(Cell::pass(false).text, "FAIL");
    assert_eq!(Cell::pass(false).class, CellClass::Fail);
    assert_eq!(Cell::num(2.5).class, CellClass::Number);
    assert_eq!(Cell::text("x").class, CellClass::Text);
    let html = render_html(&full_report());
    assert!(html.contains("<td class=\"pass\">PASS</td>"));
    assert!(html.contains("<td class=\"fail\">FAIL</td>"));
    assert!(html.contains("<td class=\"num\">3120.0</td><td class=\"num\">3000</td>"));
    assert!(html.contains(
        "<caption><span class=\"label\">Table 1</span>Motor and gearbox ratings</caption>"
    ));
    assert!(html.contains("<th scope=\"col\" class=\"num-col\">value</th>"));
    // Colour is not the only signal: the CSS colours the cell, the text says it.
    assert!(html.contains("td.pass"));
    assert!(html.contains("td.fail"));
}

#[test]
fn empty_report_is_still_a_valid_page() {
    let html = render_html(&Report::default());
    assert!(html.starts_with("<!DOCTYPE html>\n<html lang=\"en\">"));
    assert!(html.contains("<meta charset=\"utf-8\">"));
    assert!(html.contains("<title>Report</title>"), "a non-empty title");
    assert!(!html.contains("<nav"), "no empty table of contents");
    assert!(!html.contains("<h1>"));
    assert!(html.contains("<main>\n</main>"));
    assert_balanced(&html);
}

/// A fresh directory under cargo's per-package temporary directory.
fn temp_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("render-{test}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn write_html_writes_the_rendered_page_and_replaces_an_old_one() {
    let dir = temp_dir("write");
    let path = dir.join("report.html");
    std::fs::write(&path, "old").expect("old file");
    let report = full_report();
    write_html(&report, &path).expect("writes");
    assert_eq!(
        std::fs::read_to_string(&path).expect("reads"),
        render_html(&report)
    );
    assert_eq!(entries(&dir), ["report.html"], "no temporary file left");
}

#[test]
fn write_html_into_a_missing_directory_fails_naming_the_path_and_leaves_nothing() {
    let dir = temp_dir("missing");
    let missing = dir.join("no-such-dir");
    let path = missing.join("report.html");
    let err = write_html(&full_report(), &path).expect_err("directory is missing");
    match &err {
        ReportError::Io { path: p, source } => {
            assert_eq!(p, &path);
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("unexpected error {other:?}"),
    }
    let msg = err.to_string();
    assert!(msg.contains(&path.display().to_string()), "{msg}");
    assert!(!missing.exists(), "the directory was not created");
    assert!(
        entries(&dir).is_empty(),
        "nothing left: {:?}",
        entries(&dir)
    );
}

#[test]
fn write_html_that_cannot_rename_removes_its_temporary_file() {
    let dir = temp_dir("rename");
    // The destination is a directory: the temporary file is written, the
    // rename fails.
    let path = dir.join("report.html");
    std::fs::create_dir(&path).expect("blocking directory");
    let err = write_html(&full_report(), &path).expect_err("cannot replace a directory");
    assert!(err.to_string().contains("report.html"), "{err}");
    assert_eq!(entries(&dir), ["report.html"], "temporary file removed");
    assert!(path.is_dir(), "destination untouched");
}
