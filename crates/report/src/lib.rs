//! Engineering reports for SDU rendered as **one self-contained HTML file**.
//!
//! A [`Report`] is a title, a subtitle and a tree of [`Section`]s; each section
//! holds [`Block`]s (paragraphs, lists, tables, figures, PASS/FAIL verdicts,
//! command lines) and subsections. [`render_html`] turns it into an HTML5
//! document as a `String`; [`write_html`] writes that document atomically.
//!
//! ```
//! use sdu_report::{render_html, Block, Cell, Report, Section, Table};
//!
//! let report = Report::new("Strut check", "thesis unit, physical model").with_section(
//!     Section::new("static", "Static sag")
//!         .with_block(Block::Paragraph("Sag at nominal load.".into()))
//!         .with_block(Block::Table(Table {
//!             caption: "Sag per wheel".into(),
//!             headers: vec!["wheel".into(), "sag [mm]".into(), "verdict".into()],
//!             rows: vec![vec![Cell::text("FL"), Cell::num("12.4"), Cell::pass(true)]],
//!         }))
//!         .with_block(Block::Verdict { pass: true, text: "All struts within limits.".into() }),
//! );
//! let html = render_html(&report);
//! assert!(html.starts_with("<!DOCTYPE html>"));
//! assert!(html.contains(r##"<a href="#static">"##));
//! ```
//!
//! # What "self-contained" means here
//!
//! - All CSS is in one `<style>` element; there is no script, no web font, no
//!   `<link>`, no `<img>` and no `url(…)`. The page renders the same offline,
//!   from a mail attachment or from a CI artefact store.
//! - Figures are SVG documents (as written by plotters' SVG backend) inlined
//!   into the page: the XML declaration, doctype and comments before the root
//!   element are dropped, the `<svg>` element is kept, and the SVG and XLink
//!   namespace declarations are removed (the HTML parser puts inline `<svg>`
//!   into the SVG namespace itself; keeping them would put `http://` strings in
//!   the page). See [`inline_svg`] for what is rejected.
//! - The page is print-friendly: colours are kept in print, tables and figures
//!   avoid page breaks, links print as plain text.
//!
//! # Text and escaping
//!
//! Every string of the report (titles, paragraphs, list items, cells, captions,
//! verdicts, code) is plain text: `&`, `<`, `>`, `"` and `'` are escaped, so no
//! string can inject markup. Only a figure's `svg` is markup, and it goes
//! through [`inline_svg`].
//!
//! # Section ids
//!
//! Each section gets an HTML `id` that the table of contents links to. The
//! section's `id` field is sanitised to `[a-z0-9-]` (ASCII letters lowercased,
//! every other character becomes `-`, runs of `-` collapse, leading and
//! trailing `-` go); an id that ends up empty is made the same way from the
//! section's title, and failing that is `section`. Ids are **made unique by a
//! suffix**, not rejected: the second `results` becomes `results-2`, the third
//! `results-3`, in document order (depth first). `toc` and `top` are used by
//! the page itself and get a suffix too. [`section_ids`] returns the ids as
//! they appear in the page, so callers (and tests) need not repeat the rule.
//!
//! # Figures that are not SVG
//!
//! A figure whose `svg` is not an SVG document (no `<svg` root, no closing
//! `</svg>`, a script, an external reference) is not inlined: the page shows
//! an error note with the reason in its place, with the caption kept.
//! Rendering never fails and never panics.

use std::fmt::Display;
use std::path::PathBuf;

mod escape;
mod ids;
mod render;
mod svg;
mod write;

pub use escape::escape_html;
pub use ids::{sanitize_id, section_ids};
pub use render::render_html;
pub use svg::{SvgError, inline_svg};
pub use write::write_html;

/// An engineering report: a title, a subtitle and a tree of sections.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Report {
    /// The report's title: the page's `<title>` and its `<h1>`. An empty title
    /// renders as "Report" in `<title>` (HTML requires a non-empty one) and
    /// leaves the `<h1>` out.
    pub title: String,
    /// One line under the title (unit, configuration, date…); left out when empty.
    pub subtitle: String,
    /// The top-level sections, in order.
    pub sections: Vec<Section>,
}

impl Report {
    /// A report with a title and a subtitle and no sections.
    pub fn new(title: impl Into<String>, subtitle: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            subtitle: subtitle.into(),
            sections: Vec::new(),
        }
    }

    /// Appends a top-level section.
    #[must_use]
    pub fn with_section(mut self, section: Section) -> Self {
        self.sections.push(section);
        self
    }
}

/// A section of a report: a heading, content blocks and nested subsections.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Section {
    /// The anchor the table of contents links to; sanitised and made unique
    /// when rendered (see the crate docs, "Section ids").
    pub id: String,
    /// The section heading.
    pub title: String,
    /// The section's content, in order, before its subsections.
    pub blocks: Vec<Block>,
    /// Nested sections, rendered after the blocks, one heading level down.
    pub subsections: Vec<Section>,
}

impl Section {
    /// A section with an id and a title and no content.
    pub fn new(id: impl Into<String>, title: impl Into<String>) -> Self {
        Self {
            id: id.into(),
            title: title.into(),
            blocks: Vec::new(),
            subsections: Vec::new(),
        }
    }

    /// Appends a content block.
    #[must_use]
    pub fn with_block(mut self, block: Block) -> Self {
        self.blocks.push(block);
        self
    }

    /// Appends a subsection.
    #[must_use]
    pub fn with_subsection(mut self, section: Section) -> Self {
        self.subsections.push(section);
        self
    }
}

/// One piece of section content.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Block {
    /// A paragraph of plain text (escaped).
    Paragraph(String),
    /// A bulleted list; each item is plain text.
    List(Vec<String>),
    /// A table.
    Table(Table),
    /// A figure: an SVG document, inlined, with a caption.
    Figure {
        /// The SVG document, e.g. from `sdu_plot::render_svg`; it may start
        /// with an `<?xml …?>` declaration and a doctype. See [`inline_svg`].
        svg: String,
        /// The caption under the figure (plain text); left out when empty.
        caption: String,
    },
    /// A PASS/FAIL badge with a sentence. The badge says PASS or FAIL in words;
    /// colour only repeats it.
    Verdict {
        /// Whether the check passed.
        pass: bool,
        /// The sentence after the badge (plain text).
        text: String,
    },
    /// Preformatted text, e.g. the command line that reproduces a result.
    Code(String),
}

/// A table with an optional caption and header row.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Table {
    /// The caption above the table (plain text); left out when empty.
    pub caption: String,
    /// Column headings; no header row when empty. Rows shorter than the
    /// header row are padded with empty cells.
    pub headers: Vec<String>,
    /// The rows, each a list of cells.
    pub rows: Vec<Vec<Cell>>,
}

/// One table cell: text and how it is shown.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cell {
    /// The cell's text (plain text, escaped).
    pub text: String,
    /// How the cell is shown (alignment, PASS/FAIL colour).
    pub class: CellClass,
}

impl Cell {
    /// A left-aligned text cell.
    pub fn text(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            class: CellClass::Text,
        }
    }

    /// A right-aligned number cell with tabular digits. Takes anything that
    /// displays, so the caller chooses the format: `Cell::num(format!("{x:.2}"))`
    /// or `Cell::num(42)`.
    pub fn num(value: impl Display) -> Self {
        Self {
            text: value.to_string(),
            class: CellClass::Number,
        }
    }

    /// A verdict cell: the text `PASS` (green) or `FAIL` (red).
    pub fn pass(pass: bool) -> Self {
        if pass {
            Self {
                text: "PASS".to_owned(),
                class: CellClass::Pass,
            }
        } else {
            Self {
                text: "FAIL".to_owned(),
                class: CellClass::Fail,
            }
        }
    }
}

/// How a [`Cell`] is shown.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum CellClass {
    /// Plain text, left-aligned.
    #[default]
    Text,
    /// A number: right-aligned, tabular digits.
    Number,
    /// A passed check: bold on green.
    Pass,
    /// A failed check: bold on red.
    Fail,
}

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Creating, writing or renaming the file failed. The file at `path` is
    /// as it was (still absent, or with its old contents) and the temporary
    /// file has been removed.
    #[error("cannot write report {}: {source}", path.display())]
    Io {
        /// The report's destination path, as given.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The path names no file (e.g. it is empty or ends in `..`).
    #[error("cannot write report {}: the path names no file", path.display())]
    NotAFile {
        /// The path as given.
        path: PathBuf,
    },
}
