//! A sweep's result table written as Apache Parquet.
//!
//! Why a crate: one job, the columnar form of `sdu sweep`'s results, kept apart from the
//! sweep engine and the CLI so that the Parquet dependency is built only where it is used,
//! and so that the CLI only calls [`ParquetSweepWriter`].
//!
//! The table is the sweep CSV's, column for column and in the same order (names as given,
//! units in the names); every column is `REQUIRED` (no nulls):
//!
//! | column | Parquet physical type (logical type) | what Arrow readers see |
//! | --- | --- | --- |
//! | `run` | INT64 (INTEGER(64, unsigned)) | `uint64` |
//! | each category (`concept`, `form`, `frame`, `road`) | BYTE_ARRAY (STRING) | `string` |
//! | each swept parameter (configuration key) | DOUBLE | `double` (`float64`) |
//! | `status` | BYTE_ARRAY (STRING) | `string` |
//! | each metric | DOUBLE | `double` |
//!
//! A metric a run did not produce, or every metric of a failed run, is NaN (the CSV's
//! empty cell), and NaN and ±∞ are stored as they are. Rows are buffered and written in
//! row groups of [`ROW_GROUP_ROWS`] rows (so memory stays bounded whatever the run
//! count: one row group's values), Snappy compressed, dictionary encoded where the values
//! repeat (the categories, the status).
//!
//! Written with the `parquet` crate's own column writers, without its Arrow layer: with
//! the Arrow writer (`arrow` feature: `arrow-array`, `arrow-select`, `arrow-cmp`,
//! `arrow-ipc`, …) the new crates of a clean release build took about 520 s of compile
//! time instead of about 51 s, for the same file (docs/design.md, `## sdu sweep`).
//!
//! What identifies the table (the sweep, the shard, its state) goes in the file's
//! key-value metadata, given to [`ParquetSweepWriter::finish`]: it is written with the
//! footer, so it can still say how the writing ended (e.g. that the sweep was
//! interrupted). A file is valid Parquet only once `finish` has written the footer.
//!
//! [`read_table`] reads such a file back (the optimiser resumes from it), with the
//! `parquet` crate's row reader, again without Arrow.

use parquet::basic::{Compression, ConvertedType, LogicalType, Repetition, Type as Physical};
use parquet::data_type::{ByteArray, ByteArrayType, DataType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::{SerializedFileWriter, SerializedRowGroupWriter};
use parquet::schema::types::Type;
use std::fs::File;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

/// The rows of one row group: 16 384. The writer holds them until the row group is full
/// (≈ 4 MB for a 30-column sweep), which bounds the memory a long sweep needs.
pub const ROW_GROUP_ROWS: usize = 16 * 1024;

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

    /// The Parquet schema of the table (see the crate docs).
    fn schema(&self) -> Result<Type, ColumnarError> {
        let column = |name: &str, physical, logical: Option<LogicalType>, converted| {
            Type::primitive_type_builder(name, physical)
                .with_repetition(Repetition::REQUIRED)
                .with_logical_type(logical)
                .with_converted_type(converted)
                .build()
                .map(Arc::new)
        };
        let text = |n: &str| {
            column(
                n,
                Physical::BYTE_ARRAY,
                Some(LogicalType::String),
                ConvertedType::UTF8,
            )
        };
        let number = |n: &str| column(n, Physical::DOUBLE, None, ConvertedType::NONE);
        let mut fields = vec![column(
            "run",
            Physical::INT64,
            Some(LogicalType::integer(64, false)),
            ConvertedType::UINT_64,
        )?];
        for n in &self.categories {
            fields.push(text(n)?);
        }
        for n in &self.params {
            fields.push(number(n)?);
        }
        fields.push(text("status")?);
        for n in &self.metrics {
            fields.push(number(n)?);
        }
        Ok(Type::group_type_builder("sdu_sweep")
            .with_fields(fields)
            .build()?)
    }
}

/// A sweep table read back ([`read_table`]): its key-value metadata, its column names in
/// table order and its rows, one cell per column.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The file's key-value metadata, in file order (a key without a value is left out).
    pub metadata: Vec<(String, String)>,
    /// The column names, in table order.
    pub names: Vec<String>,
    /// The rows, in file order.
    pub rows: Vec<Vec<Cell>>,
}

/// One cell of a [`Table`]: `run` is an integer, the categories and `status` text, the
/// parameters and metrics numbers.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// An integer (`run`).
    Int(u64),
    /// A number (a parameter, a metric; NaN where the CSV's cell is empty).
    Num(f64),
    /// A text (a category, `status`).
    Text(String),
}

/// Read a sweep table that [`ParquetSweepWriter`] wrote (any Parquet file of those column
/// types: INT64, DOUBLE, STRING). A column of another type, or a file that is not
/// Parquet, is an error naming it.
pub fn read_table(path: &Path) -> Result<Table, ColumnarError> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let file = File::open(path).map_err(|source| ColumnarError::Open {
        path: path.display().to_string(),
        source,
    })?;
    let reader = SerializedFileReader::new(file).map_err(ColumnarError::Read)?;
    let meta = reader.metadata().file_metadata();
    let metadata = meta
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .filter_map(|k| k.value.as_ref().map(|v| (k.key.clone(), v.clone())))
                .collect()
        })
        .unwrap_or_default();
    let names: Vec<String> = meta
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let mut rows = Vec::new();
    for row in reader.get_row_iter(None).map_err(ColumnarError::Read)? {
        let row = row.map_err(ColumnarError::Read)?;
        let cells = row
            .get_column_iter()
            .map(|(name, f)| match f {
                Field::ULong(v) => Ok(Cell::Int(*v)),
                Field::Long(v) => {
                    u64::try_from(*v)
                        .map(Cell::Int)
                        .map_err(|_| ColumnarError::Column {
                            name: name.clone(),
                            why: format!("a negative run number {v}"),
                        })
                }
                Field::Double(v) => Ok(Cell::Num(*v)),
                Field::Str(s) => Ok(Cell::Text(s.clone())),
                other => Err(ColumnarError::Column {
                    name: name.clone(),
                    why: format!("a cell of an unexpected type ({other})"),
                }),
            })
            .collect::<Result<Vec<_>, _>>()?;
        rows.push(cells);
    }
    Ok(Table {
        metadata,
        names,
        rows,
    })
}

/// Why a sweep table could not be written or read.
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
    /// A file to read is not a Parquet file the reader can read.
    #[error("cannot read it as Parquet: {0}")]
    Read(#[source] parquet::errors::ParquetError),
    /// A file to read could not be opened.
    #[error("cannot open {path}: {source}")]
    Open {
        /// The file as named.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A column of a file read holds what no sweep table does.
    #[error("column `{name}`: {why}")]
    Column {
        /// The column.
        name: String,
        /// What is wrong.
        why: String,
    },
}

impl From<parquet::errors::ParquetError> for ColumnarError {
    fn from(e: parquet::errors::ParquetError) -> Self {
        ColumnarError::Parquet(e)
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
    writer: SerializedFileWriter<W>,
    /// The buffered row group, column by column (`run` as its bits in an INT64).
    run: Vec<i64>,
    categories: Vec<Vec<ByteArray>>,
    params: Vec<Vec<f64>>,
    status: Vec<ByteArray>,
    metrics: Vec<Vec<f64>>,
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
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            .set_created_by(format!(
                "sdu-columnar {} (parquet-rs)",
                env!("CARGO_PKG_VERSION")
            ))
            .build();
        let writer =
            SerializedFileWriter::new(writer, Arc::new(columns.schema()?), Arc::new(props))?;
        let numbers = |n: usize| vec![Vec::with_capacity(ROW_GROUP_ROWS); n];
        Ok(Self {
            writer,
            run: Vec::with_capacity(ROW_GROUP_ROWS),
            categories: vec![Vec::with_capacity(ROW_GROUP_ROWS); columns.categories.len()],
            params: numbers(columns.params.len()),
            status: Vec::with_capacity(ROW_GROUP_ROWS),
            metrics: numbers(columns.metrics.len()),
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
        // INT64 holds the run's 64 bits; the logical type says they are unsigned.
        self.run.push(run as i64);
        for (c, v) in self.categories.iter_mut().zip(categories) {
            c.push(ByteArray::from(*v));
        }
        for (c, v) in self.params.iter_mut().zip(params) {
            c.push(*v);
        }
        self.status.push(ByteArray::from(status));
        for (c, v) in self.metrics.iter_mut().zip(metrics) {
            c.push(*v);
        }
        self.rows += 1;
        if self.run.len() >= ROW_GROUP_ROWS {
            self.write_row_group()?;
        }
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Write the buffered rows as one row group, column after column in table order.
    fn write_row_group(&mut self) -> Result<(), ColumnarError> {
        if self.run.is_empty() {
            return Ok(());
        }
        let mut rg = self.writer.next_row_group()?;
        column::<Int64Type, W>(&mut rg, &self.run)?;
        for c in &self.categories {
            column::<ByteArrayType, W>(&mut rg, c)?;
        }
        for c in &self.params {
            column::<DoubleType, W>(&mut rg, c)?;
        }
        column::<ByteArrayType, W>(&mut rg, &self.status)?;
        for c in &self.metrics {
            column::<DoubleType, W>(&mut rg, c)?;
        }
        rg.close()?;
        self.run.clear();
        self.categories.iter_mut().for_each(Vec::clear);
        self.params.iter_mut().for_each(Vec::clear);
        self.status.clear();
        self.metrics.iter_mut().for_each(Vec::clear);
        Ok(())
    }

    /// Write the buffered rows, `metadata` (key-value pairs, in this order) and the
    /// footer; returns the writer, flushed (not synced to disk). The file is valid Parquet
    /// from here on.
    pub fn finish(mut self, metadata: &[(String, String)]) -> Result<W, ColumnarError> {
        self.write_row_group()?;
        for (k, v) in metadata {
            self.writer
                .append_key_value_metadata(KeyValue::new(k.clone(), v.clone()));
        }
        Ok(self.writer.into_inner()?)
    }
}

/// Write `values` as the next column of the row group `rg` (of type `T`).
fn column<T: DataType, W: Write + Send>(
    rg: &mut SerializedRowGroupWriter<'_, W>,
    values: &[T::T],
) -> Result<(), ColumnarError> {
    let Some(mut col) = rg.next_column()? else {
        return Err(ColumnarError::Parquet(
            parquet::errors::ParquetError::General(
                "more columns written than the schema has (a bug of sdu-columnar)".into(),
            ),
        ));
    };
    col.typed::<T>().write_batch(values, None, None)?;
    col.close()?;
    Ok(())
}

impl<W: Write + Send> std::fmt::Debug for ParquetSweepWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParquetSweepWriter")
            .field("rows", &self.rows)
            .field("buffered", &self.run.len())
            .finish_non_exhaustive()
    }
}
