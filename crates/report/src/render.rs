//! The HTML document.

use crate::escape::push_escaped;
use crate::ids::{Resolved, resolve};
use crate::svg::inline_svg;
use crate::{Block, Cell, CellClass, Report, Table};

/// The page's language (`<html lang>`): SDU reports are written in English.
const LANG: &str = "en";

/// The whole style sheet. No `url(…)`, no web fonts: the page loads nothing.
const CSS: &str = r#"
:root { --fg: #1b1f24; --muted: #57606a; --rule: #d0d7de; --head: #f3f5f7;
  --pass-fg: #0b5d1e; --pass-bg: #dafbe1; --fail-fg: #a40e26; --fail-bg: #ffebe9; }
* { box-sizing: border-box; }
html { -webkit-text-size-adjust: 100%; }
body { margin: 0 auto; max-width: 60rem; padding: 1.5rem; color: var(--fg); background: #fff;
  font: 16px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", "Liberation Sans", Arial, sans-serif; }
h1 { font-size: 1.9rem; margin: 0 0 .25rem; line-height: 1.2; }
h2 { font-size: 1.45rem; margin: 2rem 0 .6rem; padding-bottom: .2rem; border-bottom: 1px solid var(--rule); }
h3 { font-size: 1.2rem; margin: 1.6rem 0 .5rem; }
h4, h5, h6 { font-size: 1.05rem; margin: 1.2rem 0 .4rem; }
h2, h3, h4, h5, h6 { line-height: 1.25; break-after: avoid; page-break-after: avoid; }
.subtitle { margin: 0; color: var(--muted); font-size: 1.1rem; }
header { margin-bottom: 1.5rem; }
.secnum { color: var(--muted); font-variant-numeric: tabular-nums; margin-right: .4em; }
nav { border: 1px solid var(--rule); border-radius: 6px; padding: .6rem 1rem; margin: 1rem 0 2rem; background: #fafbfc; }
nav h2 { font-size: 1.1rem; margin: 0 0 .3rem; border: 0; padding: 0; }
nav ol { list-style: none; margin: 0; padding-left: 1.2rem; }
nav > ol { padding-left: 0; }
nav li { margin: .1rem 0; }
a { color: #0a4fa8; text-decoration: none; }
a:hover, a:focus { text-decoration: underline; }
p, ul { margin: .5rem 0 .8rem; }
.table-wrap { overflow-x: auto; margin: .8rem 0 1.2rem; }
table { border-collapse: collapse; font-size: .95rem; break-inside: avoid; page-break-inside: avoid; }
caption { caption-side: top; text-align: left; font-weight: 600; padding: 0 0 .35rem; }
th, td { border: 1px solid var(--rule); padding: .3rem .6rem; vertical-align: top; }
thead th { background: var(--head); text-align: left; font-weight: 600; }
tbody tr:nth-child(even) td { background: #fbfcfd; }
th.num-col, td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.pass, td.fail { font-weight: 700; text-align: center; white-space: nowrap; }
td.pass, tbody tr:nth-child(even) td.pass { color: var(--pass-fg); background: var(--pass-bg); }
td.fail, tbody tr:nth-child(even) td.fail { color: var(--fail-fg); background: var(--fail-bg); }
.label { font-weight: 700; margin-right: .4em; }
figure { margin: 1rem 0 1.4rem; break-inside: avoid; page-break-inside: avoid; }
figure svg { display: block; max-width: 100%; height: auto; }
figcaption { font-size: .95rem; color: var(--muted); margin-top: .4rem; }
.figure-error .error { border: 2px dashed var(--fail-fg); color: var(--fail-fg); background: var(--fail-bg); padding: .6rem .8rem; margin: 0; }
.verdict { border-left: 5px solid; padding: .45rem .8rem; border-radius: 0 4px 4px 0; }
.verdict-pass { border-color: var(--pass-fg); background: var(--pass-bg); }
.verdict-fail { border-color: var(--fail-fg); background: var(--fail-bg); }
.badge { display: inline-block; font-weight: 700; letter-spacing: .04em; padding: 0 .45em; margin-right: .5em; border-radius: 3px; color: #fff; }
.verdict-pass .badge { background: var(--pass-fg); }
.verdict-fail .badge { background: var(--fail-fg); }
pre { background: #f6f8fa; border: 1px solid var(--rule); border-radius: 4px; padding: .6rem .8rem; overflow-x: auto;
  white-space: pre-wrap; overflow-wrap: anywhere; }
code { font: .9rem/1.45 ui-monospace, "DejaVu Sans Mono", "Liberation Mono", Menlo, Consolas, monospace; }
@page { margin: 16mm 14mm; }
@media print {
  * { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
  body { max-width: none; padding: 0; font-size: 11pt; }
  nav { background: none; }
  a { color: inherit; }
  .table-wrap { overflow: visible; }
  tbody tr:nth-child(even) td { background: none; }
  pre, .verdict, figure { break-inside: avoid; page-break-inside: avoid; }
}
"#;

/// Renders `report` as one self-contained HTML5 document.
///
/// The page has a header (title, subtitle), a table of contents linking to
/// every section and subsection (left out when there are none) and the
/// sections, numbered (1, 1.1, …) with `<h2>` for top-level sections down to
/// `<h6>`. Figures and tables are numbered in document order. All text is
/// escaped; see the crate docs for ids, figures and what "self-contained"
/// means. Never fails: a figure that cannot be inlined becomes an error note.
pub fn render_html(report: &Report) -> String {
    let tree = resolve(&report.sections);
    let mut out = String::with_capacity(8 * 1024);
    out.push_str("<!DOCTYPE html>\n<html lang=\"");
    out.push_str(LANG);
    out.push_str("\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out.push_str(concat!(
        "<meta name=\"generator\" content=\"sdu-report ",
        env!("CARGO_PKG_VERSION"),
        "\">\n<title>"
    ));
    if report.title.trim().is_empty() {
        out.push_str("Report");
    } else {
        push_escaped(&mut out, &report.title);
    }
    out.push_str("</title>\n<style>");
    out.push_str(CSS);
    out.push_str("</style>\n</head>\n<body>\n<header id=\"top\">\n");
    if !report.title.trim().is_empty() {
        out.push_str("<h1>");
        push_escaped(&mut out, &report.title);
        out.push_str("</h1>\n");
    }
    if !report.subtitle.trim().is_empty() {
        out.push_str("<p class=\"subtitle\">");
        push_escaped(&mut out, &report.subtitle);
        out.push_str("</p>\n");
    }
    out.push_str("</header>\n");
    if !tree.is_empty() {
        out.push_str("<nav id=\"toc\" aria-label=\"Contents\">\n<h2>Contents</h2>\n");
        push_toc(&mut out, &tree);
        out.push_str("</nav>\n");
    }
    out.push_str("<main>\n");
    let mut counters = Counters::default();
    for node in &tree {
        push_section(&mut out, node, 2, &mut counters);
    }
    out.push_str("</main>\n</body>\n</html>\n");
    out
}

/// Running figure and table numbers.
#[derive(Default)]
struct Counters {
    figures: usize,
    tables: usize,
}

fn push_toc(out: &mut String, nodes: &[Resolved<'_>]) {
    out.push_str("<ol>\n");
    for node in nodes {
        out.push_str("<li><a href=\"#");
        out.push_str(&node.id);
        out.push_str("\"><span class=\"secnum\">");
        out.push_str(&node.number);
        out.push_str("</span>");
        push_escaped(out, &node.section.title);
        out.push_str("</a>");
        if !node.children.is_empty() {
            out.push('\n');
            push_toc(out, &node.children);
        }
        out.push_str("</li>\n");
    }
    out.push_str("</ol>\n");
}

fn push_section(out: &mut String, node: &Resolved<'_>, level: u8, counters: &mut Counters) {
    let h = level.min(6);
    out.push_str("<section id=\"");
    out.push_str(&node.id);
    out.push_str(&format!("\">\n<h{h}><span class=\"secnum\">"));
    out.push_str(&node.number);
    out.push_str("</span>");
    push_escaped(out, &node.section.title);
    out.push_str(&format!("</h{h}>\n"));
    for block in &node.section.blocks {
        push_block(out, block, counters);
    }
    for child in &node.children {
        push_section(out, child, level.saturating_add(1), counters);
    }
    out.push_str("</section>\n");
}

fn push_block(out: &mut String, block: &Block, counters: &mut Counters) {
    match block {
        Block::Paragraph(text) => {
            out.push_str("<p>");
            push_escaped(out, text);
            out.push_str("</p>\n");
        }
        Block::List(items) => {
            if items.is_empty() {
                return;
            }
            out.push_str("<ul>\n");
            for item in items {
                out.push_str("<li>");
                push_escaped(out, item);
                out.push_str("</li>\n");
            }
            out.push_str("</ul>\n");
        }
        Block::Table(table) => {
            counters.tables += 1;
            push_table(out, table, counters.tables);
        }
        Block::Figure { svg, caption } => {
            counters.figures += 1;
            match inline_svg(svg) {
                Ok(svg) => {
                    out.push_str("<figure class=\"figure\">\n");
                    out.push_str(&svg);
                    out.push('\n');
                }
                Err(e) => {
                    out.push_str("<figure class=\"figure figure-error\">\n");
                    out.push_str(
                        "<p class=\"error\" role=\"note\"><strong>Figure not shown:</strong> ",
                    );
                    push_escaped(out, &e.to_string());
                    out.push_str("</p>\n");
                }
            }
            out.push_str(&format!(
                "<figcaption><span class=\"label\">Figure {}</span>",
                counters.figures
            ));
            push_escaped(out, caption);
            out.push_str("</figcaption>\n</figure>\n");
        }
        Block::Verdict { pass, text } => {
            if *pass {
                out.push_str(
                    "<p class=\"verdict verdict-pass\"><span class=\"badge\">✔ PASS</span>",
                );
            } else {
                out.push_str(
                    "<p class=\"verdict verdict-fail\"><span class=\"badge\">✘ FAIL</span>",
                );
            }
            push_escaped(out, text);
            out.push_str("</p>\n");
        }
        Block::Code(code) => {
            out.push_str("<pre class=\"code\"><code>");
            push_escaped(out, code);
            out.push_str("</code></pre>\n");
        }
    }
}

fn cell_class(cell: &Cell) -> Option<&'static str> {
    match cell.class {
        CellClass::Text => None,
        CellClass::Number => Some("num"),
        CellClass::Pass => Some("pass"),
        CellClass::Fail => Some("fail"),
    }
}

fn push_table(out: &mut String, table: &Table, number: usize) {
    let columns = table
        .rows
        .iter()
        .map(Vec::len)
        .chain(std::iter::once(table.headers.len()))
        .max()
        .unwrap_or(0);
    out.push_str("<div class=\"table-wrap\">\n<table>\n");
    out.push_str(&format!(
        "<caption><span class=\"label\">Table {number}</span>"
    ));
    push_escaped(out, &table.caption);
    out.push_str("</caption>\n");
    if !table.headers.is_empty() {
        out.push_str("<thead>\n<tr>");
        for (col, header) in table.headers.iter().enumerate() {
            // A column whose every cell is a number gets a right-aligned header.
            let numeric = !table.rows.is_empty()
                && table
                    .rows
                    .iter()
                    .all(|row| row.get(col).is_some_and(|c| c.class == CellClass::Number));
            out.push_str(if numeric {
                "<th scope=\"col\" class=\"num-col\">"
            } else {
                "<th scope=\"col\">"
            });
            push_escaped(out, header);
            out.push_str("</th>");
        }
        out.push_str("</tr>\n</thead>\n");
    }
    out.push_str("<tbody>\n");
    for row in &table.rows {
        out.push_str("<tr>");
        for cell in row {
            match cell_class(cell) {
                Some(class) => {
                    out.push_str("<td class=\"");
                    out.push_str(class);
                    out.push_str("\">");
                }
                None => out.push_str("<td>"),
            }
            push_escaped(out, &cell.text);
            out.push_str("</td>");
        }
        for _ in row.len()..columns {
            out.push_str("<td></td>");
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n</div>\n");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Section;

    fn one_block(block: Block) -> String {
        render_html(&Report::new("T", "").with_section(Section::new("s", "S").with_block(block)))
    }

    #[test]
    fn headings_go_down_one_level_per_depth_and_stop_at_h6() {
        let mut s = Section::new("l7", "L7");
        for k in (1..7).rev() {
            s = Section::new(format!("l{k}"), format!("L{k}")).with_subsection(s);
        }
        let html = render_html(&Report::new("T", "").with_section(s));
        assert!(html.contains("<h2><span class=\"secnum\">1</span>L1</h2>"));
        assert!(html.contains("<h3><span class=\"secnum\">1.1</span>L2</h3>"));
        assert!(html.contains("<h6><span class=\"secnum\">1.1.1.1.1</span>L5</h6>"));
        assert!(html.contains("<h6><span class=\"secnum\">1.1.1.1.1.1.1</span>L7</h6>"));
        assert!(!html.contains("<h7"));
    }

    #[test]
    fn verdict_says_pass_or_fail_in_words() {
        let pass = one_block(Block::Verdict {
            pass: true,
            text: "ok".into(),
        });
        assert!(pass.contains("class=\"verdict verdict-pass\""));
        assert!(pass.contains(">✔ PASS</span>ok</p>"));
        let fail = one_block(Block::Verdict {
            pass: false,
            text: "a < b".into(),
        });
        assert!(fail.contains(">✘ FAIL</span>a &lt; b</p>"));
    }

    #[test]
    fn short_rows_are_padded_and_numeric_columns_get_right_aligned_headers() {
        let html = one_block(Block::Table(Table {
            caption: String::new(),
            headers: vec!["name".into(), "value".into(), "note".into()],
            rows: vec![
                vec![Cell::text("a"), Cell::num(1.5)],
                vec![Cell::text("b"), Cell::num(2), Cell::text("n")],
            ],
        }));
        assert!(html.contains("<th scope=\"col\" class=\"num-col\">value</th>"));
        assert!(html.contains("<th scope=\"col\">note</th>"));
        assert!(html.contains("<tr><td>a</td><td class=\"num\">1.5</td><td></td></tr>"));
    }

    #[test]
    fn a_bad_figure_becomes_an_error_note_with_its_caption() {
        let html = one_block(Block::Figure {
            svg: "<p>oops</p>".into(),
            caption: "Heave".into(),
        });
        assert!(html.contains("figure-error"));
        assert!(html.contains("Figure not shown:</strong> not an SVG document"));
        assert!(html.contains("<span class=\"label\">Figure 1</span>Heave</figcaption>"));
        assert!(!html.contains("<p>oops"));
    }

    #[test]
    fn figures_and_tables_are_numbered_in_order() {
        let svg = "<svg width=\"1\" height=\"1\"></svg>".to_owned();
        let html = render_html(
            &Report::new("T", "")
                .with_section(
                    Section::new("a", "A")
                        .with_block(Block::Figure {
                            svg: svg.clone(),
                            caption: "one".into(),
                        })
                        .with_block(Block::Table(Table::default())),
                )
                .with_section(Section::new("b", "B").with_block(Block::Figure {
                    svg,
                    caption: "two".into(),
                })),
        );
        assert!(html.contains("Figure 1</span>one"));
        assert!(html.contains("Figure 2</span>two"));
        assert!(html.contains("Table 1</span></caption>"));
    }

    #[test]
    fn empty_list_renders_nothing() {
        assert!(!one_block(Block::List(vec![])).contains("<ul>"));
    }

    #[test]
    fn code_is_preformatted_and_escaped() {
        let html = one_block(Block::Code("sdu sim --set 'a=1' > out.json".into()));
        assert!(html.contains(
            "<pre class=\"code\"><code>sdu sim --set &#39;a=1&#39; &gt; out.json</code></pre>"
        ));
    }

    #[test]
    fn css_loads_nothing() {
        assert!(!CSS.contains("url("));
        assert!(!CSS.contains("@import"));
        assert!(!CSS.contains("http"));
    }
}
