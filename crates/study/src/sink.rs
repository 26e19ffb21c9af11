//! The sinks of a sweep: which format its file is written in (CSV, the default, or Apache
//! Parquet through `sdu-columnar`), one finished row in the form its writer takes, the
//! writer of each format, and the Parquet side of the merge ([`ParquetMerge`]). Here, not
//! in the CLI, so that every study writes the same two files the same way.

use crate::{
    ColumnKind, Completion, CsvLayout, FORMAT, MergeSink, MergedRow, ShardHeader, SweepError,
    SweepId,
};
use sdu_columnar::{ColumnarError, Columns, ParquetSweepWriter};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// A sweep file that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum SinkError {
    /// Writing the file failed.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The Parquet writer failed.
    #[error(transparent)]
    Parquet(#[from] ColumnarError),
    /// A row made for the other format (a bug).
    #[error("a row of the other format (a bug of sdu)")]
    OtherFormat,
}

/// The file format of a sweep (`sdu sweep --out`).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum OutFormat {
    /// CSV with the `# sdu-sweep` first line (the default).
    Csv,
    /// Apache Parquet, the sweep's identity in the file's key-value metadata.
    Parquet,
}

impl OutFormat {
    /// The name on the command line, which is also the file extension.
    pub fn name(self) -> &'static str {
        match self {
            OutFormat::Csv => "csv",
            OutFormat::Parquet => "parquet",
        }
    }

    /// The format the extension of `path` names (`.csv` or `.parquet`, any case); none for
    /// any other extension, or none.
    pub fn of_extension(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?;
        [OutFormat::Csv, OutFormat::Parquet]
            .into_iter()
            .find(|f| ext.eq_ignore_ascii_case(f.name()))
    }
}

/// A format asked for that contradicts the extension of the output file (the command names
/// its options).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "the format {} contradicts the file {} (a .{} name)",
    flag.name(),
    out.display(),
    extension.name()
)]
pub struct FormatClash {
    /// The format asked for.
    pub flag: OutFormat,
    /// The file.
    pub out: std::path::PathBuf,
    /// The format its extension names.
    pub extension: OutFormat,
}

/// The format of `--out PATH` under `--out-format FLAG`: the flag when given (and the
/// extension names no format, or the same one); else the format the extension names
/// (`.parquet`, `.csv`); else CSV. A flag that contradicts the extension
/// (`--out-format csv --out x.parquet`) is refused, naming both.
pub fn choose(flag: Option<OutFormat>, out: &Path) -> Result<OutFormat, FormatClash> {
    match (flag, OutFormat::of_extension(out)) {
        (Some(f), Some(e)) if f != e => Err(FormatClash {
            flag: f,
            out: out.to_path_buf(),
            extension: e,
        }),
        (Some(f), _) => Ok(f),
        (None, Some(e)) => Ok(e),
        (None, None) => Ok(OutFormat::Csv),
    }
}

/// One finished row, made on a worker thread in the form its writer takes.
pub enum Row {
    /// The CSV line, with its line end.
    Csv(String),
    /// The cells, for the Parquet writer.
    Cells {
        /// Run index.
        run: u64,
        /// One value per category column.
        categories: Vec<String>,
        /// One value per parameter column.
        params: Vec<f64>,
        /// `ok` or the error.
        status: String,
        /// One value per metric column (NaN for none).
        metrics: Vec<f64>,
    },
}

impl Row {
    /// The row of run `run` for a file of `format` with `layout`'s columns.
    pub fn new(
        format: OutFormat,
        layout: &CsvLayout,
        run: u64,
        categories: &[&str],
        params: &[f64],
        status: &str,
        metrics: &[f64],
    ) -> Self {
        match format {
            OutFormat::Csv => Row::Csv(layout.row(run, categories, params, status, metrics)),
            OutFormat::Parquet => Row::Cells {
                run,
                categories: categories.iter().map(|s| (*s).to_string()).collect(),
                params: params.to_vec(),
                status: status.to_string(),
                metrics: metrics.to_vec(),
            },
        }
    }
}

/// The Parquet columns of a sweep table with `layout`'s columns (the CSV's, in its order).
fn columns(layout: &CsvLayout) -> Columns {
    Columns {
        categories: layout.categories.clone(),
        params: layout.params.clone(),
        metrics: layout.metrics.clone(),
    }
}

/// The key-value metadata of a Parquet sweep file: the facts of the CSV's `# sdu-sweep`
/// first line one per key, that line itself, the held runs, the configuration's hash
/// `config` and the sdu version (keys listed in docs/design.md, `## sdu sweep`).
pub fn parquet_metadata(header: &ShardHeader, config: SweepId) -> Vec<(String, String)> {
    let range = |r: &std::ops::Range<u64>| format!("{}..{}", r.start, r.end);
    let state = match header.completion {
        Completion::Complete => "complete",
        Completion::Interrupted { .. } => "interrupted",
    };
    let line = header.line();
    [
        ("header", line.trim_end().to_string()),
        ("format", FORMAT.to_string()),
        ("sweep", header.sweep.to_string()),
        (
            "shard",
            format!("{}/{}", header.shard.index + 1, header.shard.count),
        ),
        ("runs", range(&header.runs)),
        ("total", header.total.to_string()),
        ("state", state.to_string()),
        ("done", range(&header.held())),
        ("config", config.to_string()),
        ("sdu_version", env!("CARGO_PKG_VERSION").to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (format!("sdu-sweep.{k}"), v))
    .collect()
}

/// The writer of a sweep's `--out` (its temporary file).
pub enum SweepWriter<'a> {
    /// CSV: the first line and the header written, rows appended as lines.
    Csv(BufWriter<&'a mut File>),
    /// Parquet: rows buffered by row groups, the footer written by [`Self::finish`].
    Parquet(Box<ParquetSweepWriter<&'a mut File>>),
}

impl<'a> SweepWriter<'a> {
    /// Start the file of `format`: a CSV's first line (`header`) and column header; a
    /// Parquet file's schema (`layout`'s columns).
    pub fn start(
        format: OutFormat,
        file: &'a mut File,
        header: &ShardHeader,
        layout: &CsvLayout,
    ) -> Result<Self, SinkError> {
        Self::start_line(format, file, &header.line(), layout)
    }

    /// [`Self::start`] with the CSV's first line given whole (with its line end): the
    /// optimiser's is a [`ShardHeader`]'s line with its search's facts appended (which
    /// [`ShardHeader::parse`] passes over).
    pub fn start_line(
        format: OutFormat,
        file: &'a mut File,
        first_line: &str,
        layout: &CsvLayout,
    ) -> Result<Self, SinkError> {
        Ok(match format {
            OutFormat::Csv => {
                let mut w = BufWriter::with_capacity(1 << 20, file);
                w.write_all(first_line.as_bytes())?;
                w.write_all(layout.header().as_bytes())?;
                SweepWriter::Csv(w)
            }
            OutFormat::Parquet => {
                SweepWriter::Parquet(Box::new(ParquetSweepWriter::new(file, &columns(layout))?))
            }
        })
    }

    /// Append one row (rows come in run order).
    pub fn write(&mut self, row: Row) -> Result<(), SinkError> {
        match (self, row) {
            (SweepWriter::Csv(w), Row::Csv(line)) => w.write_all(line.as_bytes())?,
            (
                SweepWriter::Parquet(w),
                Row::Cells {
                    run,
                    categories,
                    params,
                    status,
                    metrics,
                },
            ) => {
                let cats: Vec<&str> = categories.iter().map(String::as_str).collect();
                w.write_row(run, &cats, &params, &status, &metrics)?;
            }
            _ => return Err(SinkError::OtherFormat),
        }
        Ok(())
    }

    /// The end of a chunk of runs: a CSV's rows so far go to the file (a Parquet file
    /// grows by row groups, as they fill).
    pub fn end_chunk(&mut self) -> Result<(), SinkError> {
        if let SweepWriter::Csv(w) = self {
            w.flush()?;
        }
        Ok(())
    }

    /// Finish the file: a CSV's rows flushed (its first line is rewritten by the caller
    /// when the sweep was interrupted); a Parquet file's last rows, `metadata` and footer
    /// written, so it is a valid Parquet file whether the sweep ended or was interrupted.
    pub fn finish(self, metadata: &[(String, String)]) -> Result<(), SinkError> {
        match self {
            SweepWriter::Csv(mut w) => w.flush()?,
            // The writer's buffer is flushed into the file (synced by the rename).
            SweepWriter::Parquet(w) => drop(w.finish(metadata)?),
        }
        Ok(())
    }
}

/// The Parquet file of `sdu sweep merge --out FILE.parquet`: the merged CSV rows read back
/// to typed cells ([`CsvLayout::read_row`]) and written by the sweep's own Parquet writer,
/// with the metadata of the unsharded sweep, so that the file is the one `sdu sweep --out
/// FILE.parquet` writes.
pub struct ParquetMerge<'a> {
    /// The file, until [`MergeSink::begin`] starts the writer on it.
    file: Option<&'a mut File>,
    /// What each column between `run` and `status` is (the sweep's own declarations).
    kind: fn(&str) -> Option<ColumnKind>,
    /// The writer and what it needs, from [`MergeSink::begin`] on.
    open: Option<OpenMerge<'a>>,
}

/// A [`ParquetMerge`] writing.
struct OpenMerge<'a> {
    writer: Box<ParquetSweepWriter<&'a mut File>>,
    layout: CsvLayout,
    header: ShardHeader,
    config: SweepId,
}

/// A write of the merged Parquet file that failed.
fn write_failed(e: impl std::fmt::Display) -> SweepError {
    SweepError::Io {
        what: "cannot write the merged Parquet file".into(),
        source: std::io::Error::other(e.to_string()),
    }
}

impl<'a> ParquetMerge<'a> {
    /// The merge into `file`, its columns typed by `kind`.
    pub fn new(file: &'a mut File, kind: fn(&str) -> Option<ColumnKind>) -> Self {
        Self {
            file: Some(file),
            kind,
            open: None,
        }
    }

    fn open(&mut self) -> Result<&mut OpenMerge<'a>, SweepError> {
        self.open
            .as_mut()
            .ok_or_else(|| write_failed("a row before the header (a bug of sdu)"))
    }
}

impl MergeSink for ParquetMerge<'_> {
    fn begin(
        &mut self,
        header: &ShardHeader,
        names: &[String],
        from: &str,
    ) -> Result<(), SweepError> {
        let Some(config) = header.config else {
            return Err(SweepError::Merge(format!(
                "{from}:1: the first line has no `config=` (the shard was written by an sdu \
                 whose first line did not yet carry the configuration's hash), so the Parquet \
                 file's sdu-sweep.config would be unknown; merge to CSV (--out FILE.csv), or \
                 run the shards again with this sdu"
            )));
        };
        let layout = CsvLayout::from_header(names, self.kind)
            .map_err(|why| SweepError::Merge(format!("{from}:2: {why}")))?;
        let file = self
            .file
            .take()
            .ok_or_else(|| write_failed("begun twice (a bug of sdu)"))?;
        let writer = ParquetSweepWriter::new(file, &columns(&layout)).map_err(write_failed)?;
        self.open = Some(OpenMerge {
            writer: Box::new(writer),
            layout,
            header: header.clone(),
            config,
        });
        Ok(())
    }

    fn row(&mut self, row: MergedRow<'_>) -> Result<(), SweepError> {
        let o = self.open()?;
        let c = o.layout.read_row(row.fields()).map_err(SweepError::Merge)?;
        let cats: Vec<&str> = c.categories.iter().map(String::as_str).collect();
        o.writer
            .write_row(c.run, &cats, &c.params, &c.status, &c.metrics)
            .map_err(write_failed)
    }

    fn end(&mut self) -> Result<(), SweepError> {
        let o = self
            .open
            .take()
            .ok_or_else(|| write_failed("ended before the header (a bug of sdu)"))?;
        // The writer's buffer is flushed into the file (synced by the rename).
        o.writer
            .finish(&parquet_metadata(&o.header, o.config))
            .map_err(write_failed)?;
        Ok(())
    }
}

/// Whether `f`, a regular file, starts with Parquet's magic `PAR1` (it is left at its
/// start; a pipe or device is not looked at, so that a reader after this reads all of it).
pub fn is_parquet(f: &mut File) -> bool {
    use std::io::{Read, Seek};
    if !f.metadata().is_ok_and(|m| m.is_file()) {
        return false;
    }
    let mut magic = [0u8; 4];
    let parquet = f.read_exact(&mut magic).is_ok() && &magic == b"PAR1";
    // Were it not rewound, the merge would find no `# sdu-sweep` first line and refuse it.
    let _ = f.rewind();
    parquet
}

/// The finished rows of an interrupted CSV sweep under their new first line: `header`'s
/// line (marked interrupted), then the rows of `from` after its first `skip` bytes (its
/// own first line), to `to`.
pub fn copy_marked(
    header: &ShardHeader,
    from: &mut File,
    skip: u64,
    to: &mut impl Write,
) -> std::io::Result<()> {
    use std::io::{Seek, SeekFrom};
    to.write_all(header.line().as_bytes())?;
    from.seek(SeekFrom::Start(skip))?;
    std::io::copy(from, to)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parquet_is_told_by_its_magic_and_the_file_is_left_at_its_start() {
        use std::io::{Read, Seek};
        let mut f = tempfile::tempfile().expect("file");
        f.write_all(b"PAR1rest").expect("write");
        f.rewind().expect("rewind");
        assert!(is_parquet(&mut f));
        let mut all = String::new();
        f.read_to_string(&mut all).expect("read");
        assert_eq!(all, "PAR1rest", "read from its start");
        let mut csv = tempfile::tempfile().expect("file");
        csv.write_all(b"# sdu-sweep").expect("write");
        csv.rewind().expect("rewind");
        assert!(!is_parquet(&mut csv));
        let mut short = tempfile::tempfile().expect("file");
        assert!(!is_parquet(&mut short), "empty");
    }

    #[test]
    fn an_interrupted_csv_keeps_its_rows_under_the_marked_first_line() {
        use crate::{Shard, SweepId};
        let header = ShardHeader::new(SweepId(0xab), Shard::ALL, 4);
        let first = header.line();
        let mut f = tempfile::tempfile().expect("file");
        f.write_all(format!("{first}run,x\n0,1\n1,2\n").as_bytes())
            .expect("write");
        let kept = ShardHeader {
            completion: Completion::Interrupted { next: 2 },
            ..header
        };
        let mut out = Vec::new();
        copy_marked(&kept, &mut f, first.len() as u64, &mut out).expect("copy");
        let text = String::from_utf8(out).expect("utf-8");
        assert_eq!(text, format!("{}run,x\n0,1\n1,2\n", kept.line()));
        assert!(kept.line().contains("state=interrupted"), "{}", kept.line());
    }
    use std::path::PathBuf;

    #[test]
    fn the_flag_wins_only_over_an_extension_that_names_no_format() {
        use OutFormat::{Csv, Parquet};
        let p = |s: &str| PathBuf::from(s);
        assert_eq!(choose(None, &p("s.csv")), Ok(Csv));
        assert_eq!(choose(None, &p("s.parquet")), Ok(Parquet));
        assert_eq!(choose(None, &p("dir/S.PARQUET")), Ok(Parquet));
        assert_eq!(choose(None, &p("s")), Ok(Csv), "CSV is the default");
        assert_eq!(choose(None, &p("s.txt")), Ok(Csv));
        assert_eq!(choose(Some(Parquet), &p("s")), Ok(Parquet));
        assert_eq!(choose(Some(Parquet), &p("s.dat")), Ok(Parquet));
        assert_eq!(choose(Some(Csv), &p("s.csv")), Ok(Csv));
        assert_eq!(choose(Some(Parquet), &p("s.parquet")), Ok(Parquet));
        let e = choose(Some(Csv), &p("x.parquet")).expect_err("contradiction");
        assert_eq!((e.flag, e.extension), (Csv, Parquet), "{e}");
        assert!(e.to_string().contains("x.parquet"), "{e}");
        let e = choose(Some(Parquet), &p("x.csv")).expect_err("contradiction");
        assert_eq!((e.flag, e.extension), (Parquet, Csv), "{e}");
    }

    #[test]
    fn the_metadata_says_what_the_first_line_of_a_csv_says() {
        use crate::Shard;
        let h = ShardHeader::new(
            SweepId(0x0123_4567_89ab_cdef),
            Shard { index: 1, count: 3 },
            10,
        );
        let kept = ShardHeader {
            completion: Completion::Interrupted { next: 5 },
            ..h.clone()
        };
        let m = parquet_metadata(&kept, SweepId(0xaa));
        let get = |k: &str| {
            m.iter()
                .find(|(key, _)| key == &format!("sdu-sweep.{k}"))
                .map(|(_, v)| v.as_str())
        };
        assert_eq!(
            get("header"),
            Some(
                "# sdu-sweep format=1 sweep=0123456789abcdef shard=2/3 runs=3..6 total=10 \
                 state=interrupted done=3..5"
            )
        );
        assert_eq!(get("sweep"), Some("0123456789abcdef"));
        assert_eq!(get("shard"), Some("2/3"));
        assert_eq!(get("runs"), Some("3..6"));
        assert_eq!(get("total"), Some("10"));
        assert_eq!(get("state"), Some("interrupted"));
        assert_eq!(get("done"), Some("3..5"));
        assert_eq!(get("config"), Some("00000000000000aa"));
        let m = parquet_metadata(&h, SweepId(0xaa));
        assert!(m.contains(&("sdu-sweep.state".into(), "complete".into())));
        assert!(m.contains(&("sdu-sweep.done".into(), "3..6".into())));
    }
}
