//! A sweep's result table written as Apache Parquet.
//!
//! Why a crate: one job, the columnar form of `sdu sweep`'s results, kept apart from the
//! sweep engine and the CLI so that the Parquet and Arrow dependencies are built only where
//! they are used, and so that the CLI only calls [`ParquetSweepWriter`].
//!
//! The table is the sweep CSV's, column for column and in the same order (names as given,
//! units in the names):
//!
//! | column | Arrow type (Parquet physical type) | nullable |
//! | --- | --- | --- |
//! | `run` | `UInt64` (INT64, unsigned) | no |
//! | each category (`concept`, `form`, `frame`, `road`) | `Utf8` (BYTE_ARRAY, UTF-8) | no |
//! | each swept parameter (configuration key) | `Float64` (DOUBLE) | no |
//! | `status` | `Utf8` | no |
//! | each metric | `Float64` | no |
//!
//! No cell is null: a metric a run did not produce, or every metric of a failed run, is
//! NaN (the CSV's empty cell), and NaN and ±∞ are stored as they are. Rows are buffered in
//! record batches of [`BATCH_ROWS`] rows and written in row groups of at most
//! [`ROW_GROUP_ROWS`] rows (so memory stays bounded whatever the run count), Snappy
//! compressed, dictionary encoded where the values repeat (the categories, the status).
//!
//! What identifies the table (the sweep, the shard, its state) goes in the file's
//! key-value metadata, given to [`ParquetSweepWriter::finish`]: it is written with the
//! footer, so it can still say how the writing ended (e.g. that the sweep was
//! interrupted). A file is valid Parquet only once `finish` has written the footer.

use arrow_array::builder::{Float64Builder, StringBuilder, UInt64Builder};
use arrow_array::{ArrayRef, RecordBatch};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::fs::File;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

/// Rows buffered before they are handed to the Parquet writer as one record batch.
pub const BATCH_ROWS: usize = 4096;

/// The most rows in one row group: 65 536 (16 batches). The Parquet writer holds a row
/// group's encoded pages in memory until it is full (≈ 10 MB for a 30-column sweep
/// before compression), so this bounds the memory a long sweep needs.
pub const ROW_GROUP_ROWS: usize = 16 * BATCH_ROWS;

/// The column names of a sweep table besides `run` and `status`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Columns {
    /// Category columns (text), after `run`.
    pub categories: Vec<String>,
    /// Parameter columns (numbers), after the categories.
    pub params: Vec<String>,
    /// Metric columns (numbers), after `status`.
    pub metrics: Vec<String>,
}

impl Columns {
    /// Every column name in table order: `run`, categories, parameters, `status`, metrics.
    pub fn names(&self) -> Vec<&str> {
        std::iter::once("run")
            .chain(self.categories.iter().map(String::as_str))
            .chain(self.params.iter().map(String::as_str))
            .chain(std::iter::once("status"))
            .chain(self.metrics.iter().map(String::as_str))
            .collect()
    }

    /// The Arrow schema of the table (see the crate docs).
    pub fn schema(&self) -> Schema {
        let text = |n: &str| Field::new(n, DataType::Utf8, false);
        let number = |n: &str| Field::new(n, DataType::Float64, false);
        let fields: Vec<Field> = std::iter::once(Field::new("run", DataType::UInt64, false))
            .chain(self.categories.iter().map(|n| text(n)))
            .chain(self.params.iter().map(|n| number(n)))
            .chain(std::iter::once(text("status")))
            .chain(self.metrics.iter().map(|n| number(n)))
            .collect();
        Schema::new(fields)
    }
}

/// Why a sweep table could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ColumnarError {
    /// The file could not be created.
    #[error("cannot create {path}: {source}")]
    Create {
        /// The file as named.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// A row whose values do not match the table's columns (a bug of the caller).
    #[error("run {run}: {got} {what} for the table's {want} {what} columns")]
    Shape {
        /// The row's run.
        run: u64,
        /// Which values: `categories`, `parameters` or `metrics`.
        what: &'static str,
        /// Values given.
        got: usize,
        /// Columns of the table.
        want: usize,
    },
    /// The Parquet writer failed (writing the file, encoding, the footer).
    #[error("cannot write the Parquet file: {0}")]
    Parquet(#[source] parquet::errors::ParquetError),
    /// A record batch could not be built.
    #[error("cannot build a record batch: {0}")]
    Arrow(#[source] arrow_schema::ArrowError),
}

impl From<parquet::errors::ParquetError> for ColumnarError {
    fn from(e: parquet::errors::ParquetError) -> Self {
        ColumnarError::Parquet(e)
    }
}

impl From<arrow_schema::ArrowError> for ColumnarError {
    fn from(e: arrow_schema::ArrowError) -> Self {
        ColumnarError::Arrow(e)
    }
}

/// Writes a sweep's result table as Parquet to `W`, row by row in the caller's order.
///
/// ```no_run
/// # fn main() -> Result<(), sdu_columnar::ColumnarError> {
/// use sdu_columnar::{Columns, ParquetSweepWriter};
/// let columns = Columns {
///     categories: vec!["concept".into()],
///     params: vec!["strut.coilover.stiffness_n_per_m".into()],
///     metrics: vec!["peak_body_acceleration_m_s2".into()],
/// };
/// let mut w = ParquetSweepWriter::create("sweep.parquet".as_ref(), &columns)?;
/// w.write_row(0, &["coilover"], &[20000.0], "ok", &[1.25])?;
/// w.finish(&[("sdu-sweep.state".into(), "complete".into())])?;
/// # Ok(()) }
/// ```
pub struct ParquetSweepWriter<W: Write + Send> {
    writer: ArrowWriter<W>,
    schema: SchemaRef,
    run: UInt64Builder,
    categories: Vec<StringBuilder>,
    params: Vec<Float64Builder>,
    status: StringBuilder,
    metrics: Vec<Float64Builder>,
    /// Rows in the builders.
    buffered: usize,
    /// Rows written so far (buffered included).
    rows: u64,
}

impl ParquetSweepWriter<File> {
    /// Create (or truncate) the file `path` and write the table to it.
    pub fn create(path: &Path, columns: &Columns) -> Result<Self, ColumnarError> {
        let f = File::create(path).map_err(|source| ColumnarError::Create {
            path: path.display().to_string(),
            source,
        })?;
        Self::new(f, columns)
    }
}

impl<W: Write + Send> ParquetSweepWriter<W> {
    /// Write the table with `columns` to `writer` (the Parquet writer buffers its writes).
    pub fn new(writer: W, columns: &Columns) -> Result<Self, ColumnarError> {
        let schema = Arc::new(columns.schema());
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            .set_created_by(format!(
                "sdu-columnar {} (parquet-rs)",
                env!("CARGO_PKG_VERSION")
            ))
            .build();
        let writer = ArrowWriter::try_new(writer, Arc::clone(&schema), Some(props))?;
        let text = || StringBuilder::with_capacity(BATCH_ROWS, BATCH_ROWS * 8);
        let number = || Float64Builder::with_capacity(BATCH_ROWS);
        Ok(Self {
            writer,
            schema,
            run: UInt64Builder::with_capacity(BATCH_ROWS),
            categories: columns.categories.iter().map(|_| text()).collect(),
            params: columns.params.iter().map(|_| number()).collect(),
            status: StringBuilder::with_capacity(BATCH_ROWS, BATCH_ROWS * 2),
            metrics: columns.metrics.iter().map(|_| number()).collect(),
            buffered: 0,
            rows: 0,
        })
    }

    /// Append one row: the run index, one text per category column, one number per
    /// parameter column, the status, one number per metric column (NaN for none).
    pub fn write_row(
        &mut self,
        run: u64,
        categories: &[&str],
        params: &[f64],
        status: &str,
        metrics: &[f64],
    ) -> Result<(), ColumnarError> {
        let shape = |what, got: usize, want: usize| {
            if got == want {
                Ok(())
            } else {
                Err(ColumnarError::Shape {
                    run,
                    what,
                    got,
                    want,
                })
            }
        };
        shape("categories", categories.len(), self.categories.len())?;
        shape("parameters", params.len(), self.params.len())?;
        shape("metrics", metrics.len(), self.metrics.len())?;
        self.run.append_value(run);
        for (b, v) in self.categories.iter_mut().zip(categories) {
            b.append_value(v);
        }
        for (b, v) in self.params.iter_mut().zip(params) {
            b.append_value(*v);
        }
        self.status.append_value(status);
        for (b, v) in self.metrics.iter_mut().zip(metrics) {
            b.append_value(*v);
        }
        self.buffered += 1;
        self.rows += 1;
        if self.buffered >= BATCH_ROWS {
            self.write_batch()?;
        }
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Hand the buffered rows to the Parquet writer as one record batch.
    fn write_batch(&mut self) -> Result<(), ColumnarError> {
        if self.buffered == 0 {
            return Ok(());
        }
        let mut cols: Vec<ArrayRef> = Vec::with_capacity(self.schema.fields().len());
        cols.push(Arc::new(self.run.finish()));
        for b in &mut self.categories {
            cols.push(Arc::new(b.finish()));
        }
        for b in &mut self.params {
            cols.push(Arc::new(b.finish()));
        }
        cols.push(Arc::new(self.status.finish()));
        for b in &mut self.metrics {
            cols.push(Arc::new(b.finish()));
        }
        let batch = RecordBatch::try_new(Arc::clone(&self.schema), cols)?;
        self.writer.write(&batch)?;
        self.buffered = 0;
        Ok(())
    }

    /// Write the buffered rows, `metadata` (key-value pairs, in this order, after the
    /// `ARROW:schema` entry the Arrow writer adds) and the footer; returns the writer,
    /// flushed (not synced to disk). The file is valid Parquet from here on.
    pub fn finish(mut self, metadata: &[(String, String)]) -> Result<W, ColumnarError> {
        self.write_batch()?;
        for (k, v) in metadata {
            self.writer
                .append_key_value_metadata(KeyValue::new(k.clone(), v.clone()));
        }
        Ok(self.writer.into_inner()?)
    }
}

impl<W: Write + Send> std::fmt::Debug for ParquetSweepWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParquetSweepWriter")
            .field("columns", &self.schema.fields().len())
            .field("rows", &self.rows)
            .field("buffered", &self.buffered)
            .finish_non_exhaustive()
    }
}
