//! Line charts rendered to SVG for SDU.
//!
//! This crate turns simulation output (time histories, sweeps, …) into
//! self-contained SVG documents: a [`Chart`] holds one or more [`Series`],
//! [`render_svg`] returns the SVG as a `String`, [`write_svg`] writes it to a
//! file and [`render_svg_stack`] stacks several charts vertically in one SVG
//! (e.g. displacement / velocity / acceleration panels sharing a time axis).
//!
//! ```
//! use sdu_plot::{render_svg, Chart, LineStyle, Series};
//!
//! let t: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.01).collect();
//! let z: Vec<f64> = t.iter().map(|t| (6.0 * t).sin() * (-t).exp()).collect();
//! let chart = Chart::new("Body heave", "time [s]", "displacement [m]")
//!     .with_series(Series::new("z_body", t.clone(), z.clone()))
//!     .with_series(Series::new("road", t, vec![0.0; 200]).with_style(LineStyle::Dashed));
//! let svg = render_svg(&chart)?;
//! assert!(svg.starts_with("<svg"));
//! # Ok::<(), sdu_plot::PlotError>(())
//! ```
//!
//! # Why `plotters` without default features
//!
//! `plotters`' default features pull in the bitmap backend, image codecs and,
//! above all, the `ttf` font backend, which goes through `font-kit` to the
//! system's fontconfig and freetype libraries. That would make every build of
//! SDU (and CI) depend on C libraries and on whatever fonts the machine has
//! installed. This crate only needs SVG output and line series, so it enables
//! just `svg_backend`, `line_series` and `ab_glyph`: the build is pure Rust
//! and needs no system library at all.
//!
//! # Why an embedded font
//!
//! Even though SVG text is drawn by the viewer, plotters still has to measure
//! text to lay out the chart (title height, tick label widths, legend box
//! size). With the `ab_glyph` feature plotters has no font of its own and
//! looks fonts up only in a table filled by
//! [`plotters::style::register_font`]. This crate therefore embeds
//! DejaVu Sans (`assets/DejaVuSans.ttf`, licence in
//! `assets/DejaVu-LICENSE.txt`: the permissive Bitstream Vera / DejaVu
//! licence, which allows embedding and redistribution) and registers it once
//! per process under the generic family name `sans-serif`. The same name ends
//! up in the SVG's `font-family` attributes, so any viewer renders the text
//! with its own sans-serif face; the layout is computed with metrics that are
//! identical on every machine, so the output is reproducible byte for byte.
//!
//! # Data handling
//!
//! * Points where x or y is NaN or infinite (or beyond ±[`f64::MAX`]/4, so
//!   that range arithmetic cannot overflow) are skipped: the line is broken
//!   there, leaving a gap, and nothing panics.
//! * With [`Chart::x_range`] set, lines are clipped exactly at the range's
//!   ends (segments crossing an end are cut at the crossing point). Without
//!   it the x range spans all finite data.
//! * The y range is computed from the data inside the x range (including the
//!   clipped crossing points), padded by 5 % of its span on each side. A flat
//!   series still gets a non-zero range (±5 % of its value, or ±1 around 0).
//!   A chart without any finite point inside its x range is drawn with empty
//!   axes and a y range of −1…1.
//! * Large series are decimated for drawing, see [`decimate_min_max`]: at most
//!   about [`MAX_DRAW_POINTS`] points per series are drawn, keeping each
//!   bucket's minimum and maximum so that peaks survive. Ranges are computed
//!   before decimation (and decimation never loses the extremes anyway).
//! * A series with no points, or whose `x` and `y` differ in length, is an
//!   error ([`PlotError::EmptySeries`], [`PlotError::LengthMismatch`]), never a
//!   panic.
//!
//! # Logarithmic axes
//!
//! Either axis may be logarithmic ([`Scale::Log10`], [`Chart::log_x`], [`Chart::log_y`]), as
//! a Bode plot's frequency and magnitude axes are. Everything above then happens in the
//! axis' own space, `log10 v`: a value that is not positive has no place on a log axis and
//! is skipped like a NaN (the line breaks there); clipping interpolates along `log10 x`,
//! the y range is padded by 5 % of its span in decades, a fixed x range must be positive.
//! Ticks sit at `1·10^k` (every decade, or every few decades when there are too many), with
//! `2·10^k` and `5·10^k` added when they fit, and the labels print the value itself
//! (`0.5`, `10`, `2e-4`), not its logarithm.
//!
//! Series colours come from a fixed palette (the ten "tab10" colours) picked
//! by the series' index in its chart; the [`LineStyle`] picks solid, dashed
//! or dotted lines, which keeps series apart in black-and-white prints.
//! Dashes are written as an SVG `stroke-dasharray` on a single `<polyline>`
//! (plotters' `DashedLineSeries` would emit one element per dash, which for a
//! dense series means tens of thousands of elements).

mod data;
mod font;
mod render;

use std::path::{Path, PathBuf};

pub use data::{MAX_DRAW_POINTS, decimate_min_max};

/// Default chart width in pixels (see [`Chart::new`]).
pub const DEFAULT_WIDTH_PX: u32 = 900;
/// Default chart height in pixels (see [`Chart::new`]).
pub const DEFAULT_HEIGHT_PX: u32 = 450;

/// How a series' line is drawn. The colour is chosen separately, from a fixed
/// palette by the series' index in its chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LineStyle {
    /// A continuous line.
    #[default]
    Solid,
    /// Long dashes.
    Dashed,
    /// Short dots.
    Dotted,
}

/// How an axis maps values to positions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Scale {
    /// Position proportional to the value.
    #[default]
    Linear,
    /// Position proportional to `log10` of the value (positive values only).
    Log10,
}

/// One line of a chart: `y[i]` plotted against `x[i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label (an empty label is left out of the legend).
    pub label: String,
    /// Abscissae; must have the same length as `y`.
    pub x: Vec<f64>,
    /// Ordinates; must have the same length as `x`.
    pub y: Vec<f64>,
    /// Line style (solid, dashed, dotted).
    pub style: LineStyle,
}

impl Series {
    /// A solid series. Lengths are checked when the chart is rendered.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style: LineStyle::Solid,
        }
    }

    /// The same series with another line style.
    #[must_use]
    pub fn with_style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }
}

/// A line chart: title, axis labels and one or more series.
///
/// Axis labels are printed as given, so the caller puts the units in them,
/// e.g. `"time [s]"`.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Title printed above the plot.
    pub title: String,
    /// Label of the x axis, including units.
    pub x_label: String,
    /// Label of the y axis, including units.
    pub y_label: String,
    /// The series, drawn in order; the colour follows the index.
    pub series: Vec<Series>,
    /// Fixed x range `(lo, hi)` with `lo < hi`; `None` spans the data.
    pub x_range: Option<(f64, f64)>,
    /// Scale of the x axis.
    pub x_scale: Scale,
    /// Scale of the y axis.
    pub y_scale: Scale,
    /// Width of the SVG in pixels.
    pub width_px: u32,
    /// Height of the SVG in pixels (of this panel, in a stack).
    pub height_px: u32,
}

impl Chart {
    /// An empty chart of [`DEFAULT_WIDTH_PX`] × [`DEFAULT_HEIGHT_PX`] pixels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_range: None,
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            width_px: DEFAULT_WIDTH_PX,
            height_px: DEFAULT_HEIGHT_PX,
        }
    }

    /// The same chart with one more series.
    #[must_use]
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The same chart with a fixed x range (checked when rendered: both ends
    /// finite and `lo < hi`).
    #[must_use]
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// The same chart with a logarithmic x axis (see the crate docs).
    #[must_use]
    pub fn log_x(mut self) -> Self {
        self.x_scale = Scale::Log10;
        self
    }

    /// The same chart with a logarithmic y axis (see the crate docs).
    #[must_use]
    pub fn log_y(mut self) -> Self {
        self.y_scale = Scale::Log10;
        self
    }

    /// The same chart with another size in pixels.
    #[must_use]
    pub fn size(mut self, width_px: u32, height_px: u32) -> Self {
        self.width_px = width_px;
        self.height_px = height_px;
        self
    }
}

/// Why a chart could not be rendered or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// A chart has no series at all.
    #[error("chart {title:?} has no series")]
    NoSeries {
        /// Title of the chart.
        title: String,
    },
    /// [`render_svg_stack`] was given no chart.
    #[error("no charts to stack")]
    NoCharts,
    /// A series has no points.
    #[error("series {label:?} in chart {title:?} has no points")]
    EmptySeries {
        /// Title of the chart.
        title: String,
        /// Label of the series.
        label: String,
    },
    /// A series' `x` and `y` have different lengths.
    #[error("series {label:?} in chart {title:?}: x has {x_len} values but y has {y_len}")]
    LengthMismatch {
        /// Title of the chart.
        title: String,
        /// Label of the series.
        label: String,
        /// Length of `x`.
        x_len: usize,
        /// Length of `y`.
        y_len: usize,
    },
    /// The chart's fixed x range is not finite or not increasing (or, on a logarithmic x
    /// axis, not positive).
    #[error(
        "chart {title:?}: invalid x range {lo}..{hi} (need finite lo < hi, both > 0 on a log axis)"
    )]
    InvalidXRange {
        /// Title of the chart.
        title: String,
        /// Lower end as given.
        lo: f64,
        /// Upper end as given.
        hi: f64,
    },
    /// Width or height is zero or too large.
    #[error("chart {title:?}: invalid size {width_px}x{height_px} px (each side 1..={max})", max = render::MAX_SIDE_PX)]
    InvalidSize {
        /// Title of the chart.
        title: String,
        /// Width as given.
        width_px: u32,
        /// Height as given.
        height_px: u32,
    },
    /// The embedded font could not be registered with plotters.
    #[error("the embedded font could not be registered with plotters")]
    Font,
    /// plotters reported an error while drawing.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// Writing the SVG file failed.
    #[error("cannot write SVG to {}: {source}", path.display())]
    Io {
        /// The file that could not be written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// Renders one chart to an SVG document.
///
/// # Errors
///
/// See [`PlotError`]: no series, an empty series, mismatched lengths, an
/// invalid x range or size, or a drawing failure.
pub fn render_svg(chart: &Chart) -> Result<String, PlotError> {
    render::render(std::slice::from_ref(chart))
}

/// Renders several charts stacked vertically (top to bottom, in order) in one
/// SVG document, e.g. displacement / velocity / acceleration panels.
///
/// The document is as wide as the widest chart; every panel uses that width
/// and its own `height_px`, so the document's height is their sum.
///
/// # Errors
///
/// [`PlotError::NoCharts`] for an empty slice, otherwise as [`render_svg`]
/// for any of the charts.
pub fn render_svg_stack(charts: &[Chart]) -> Result<String, PlotError> {
    if charts.is_empty() {
        return Err(PlotError::NoCharts);
    }
    render::render(charts)
}

/// Renders one chart and writes it to `path` (created or truncated).
///
/// # Errors
///
/// As [`render_svg`], and [`PlotError::Io`] (naming `path`) when the file
/// cannot be written, e.g. because its directory does not exist.
pub fn write_svg(path: &Path, chart: &Chart) -> Result<(), PlotError> {
    let svg = render_svg(chart)?;
    std::fs::write(path, svg).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })
}
