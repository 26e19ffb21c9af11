//! The merge of shard CSVs into the file of the whole sweep: a streaming k-way merge by run
//! index that checks the first lines (one sweep, no shard missing, twice or interrupted),
//! the column headers and every row, in bounded memory, into any [`MergeSink`] (the CSV
//! here, the Parquet file in [`crate::sink`]).

use crate::header::runs_verb;
use crate::{Completion, Shard, ShardHeader, SweepError, SweepId, runs_text};
use std::io::{BufRead, Write};
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

/// What a merge did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MergeStats {
    /// Files merged.
    pub files: usize,
    /// Rows written: every run of the sweep, `0..rows`.
    pub rows: u64,
    /// The sweep.
    pub sweep: SweepId,
}

/// The longest line (and the longest row, with its line end) [`merge`] reads: 1 MiB. A
/// sweep row is a few hundred bytes (≈ 30 numbers and a status); an error message in the
/// status column a few hundred more. Assumed: 1000× that, so no row sdu writes comes near,
/// while a file that is not a sweep CSV (`/dev/zero`, a binary file) is refused after at
/// most this many bytes instead of filling the memory.
pub const MAX_ROW_BYTES: usize = 1 << 20;

/// What the CSV reader of [`merge`] reads ahead of the row it returns (its buffer).
const CSV_BUFFER_BYTES: usize = 64 << 10;

/// The error [`LineIndex`] reads when a row grows past [`MAX_ROW_BYTES`].
#[derive(Debug, thiserror::Error)]
#[error("a row longer than {MAX_ROW_BYTES} bytes")]
struct RowTooLong;

/// A reader that remembers where its line ends are, for the line numbers of
/// [`merge`]'s messages: the `csv` crate's own `Position::line` lags behind blank lines
/// and CRLF line ends (rust-csv issues 208 and 395), its byte offsets do not.
///
/// It keeps the runs of `\r`/`\n` bytes from the start of the current row on ([`line_at`]
/// forgets those before it; rows only move forward), and refuses to read more than
/// [`MAX_ROW_BYTES`] (plus the CSV reader's buffer) past the current row's start, so its
/// memory, and the CSV reader's, stays bounded whatever the input.
///
/// [`line_at`]: LineIndex::line_at
struct LineIndex<R> {
    inner: R,
    /// Bytes handed out so far.
    offset: u64,
    /// Line ends (`\n`) handed out so far, plus the lines read before this reader.
    newlines: u64,
    /// Line ends before the first kept run.
    base: u64,
    /// Runs of line-end bytes: start, end (exclusive), line ends up to its end.
    runs: std::collections::VecDeque<(u64, u64, u64)>,
    /// Where the current row starts.
    row_start: u64,
    /// The last byte handed out.
    last: Option<u8>,
}

impl<R> LineIndex<R> {
    /// A reader over `inner`, whose first byte is on line `lines_before + 1`.
    fn new(inner: R, lines_before: u64) -> Self {
        Self {
            inner,
            offset: 0,
            newlines: lines_before,
            base: lines_before,
            runs: std::collections::VecDeque::new(),
            row_start: 0,
            last: None,
        }
    }
    /// The line (from 1) of the record the CSV reader says starts at byte `pos`: csv
    /// reports the first byte after the previous record, so skip the line ends there.
    /// Forgets the line ends before `pos`.
    fn line_at(&mut self, pos: u64) -> u64 {
        while let Some(&(_, end, n)) = self.runs.front() {
            if end > pos {
                break;
            }
            self.base = n;
            self.runs.pop_front();
        }
        match self.runs.front() {
            Some(&(start, _, n)) if start <= pos => n + 1,
            _ => self.base + 1,
        }
    }
}

impl<R: std::io::Read> std::io::Read for LineIndex<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let ahead = self.offset - self.row_start;
        let allowed = (MAX_ROW_BYTES + CSV_BUFFER_BYTES) as u64;
        if ahead > allowed {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                RowTooLong,
            ));
        }
        let room = usize::try_from(allowed + 1 - ahead).unwrap_or(usize::MAX);
        let n = buf.len().min(room);
        let n = self.inner.read(&mut buf[..n])?;
        for &b in &buf[..n] {
            if b == b'\n' || b == b'\r' {
                self.newlines += u64::from(b == b'\n');
                match self.runs.back_mut() {
                    Some(run) if run.1 == self.offset => {
                        run.1 += 1;
                        run.2 = self.newlines;
                    }
                    _ => self
                        .runs
                        .push_back((self.offset, self.offset + 1, self.newlines)),
                }
            }
            self.offset += 1;
        }
        if n > 0 {
            self.last = Some(buf[n - 1]);
        }
        Ok(n)
    }
}

/// Read the first line of `r` (at most [`MAX_ROW_BYTES`]), without its line end.
fn first_line<R: BufRead>(name: &str, r: &mut R) -> Result<String, SweepError> {
    let mut buf = Vec::new();
    std::io::Read::take(&mut *r, MAX_ROW_BYTES as u64 + 1)
        .read_until(b'\n', &mut buf)
        .map_err(|source| SweepError::Io {
            what: format!("cannot read {name}"),
            source,
        })?;
    if buf.is_empty() {
        return Err(SweepError::Merge(format!("{name}: empty file")));
    }
    if buf.last() != Some(&b'\n') {
        return Err(SweepError::Merge(if buf.len() > MAX_ROW_BYTES {
            format!(
                "{name}:1: the first line is longer than {MAX_ROW_BYTES} bytes; not a sweep CSV"
            )
        } else {
            format!("{name}:1: the file ends in its first line; not a sweep CSV")
        }));
    }
    buf.pop();
    if buf.last() == Some(&b'\r') {
        buf.pop();
    }
    String::from_utf8(buf)
        .map_err(|_| SweepError::Merge(format!("{name}:1: not UTF-8 text; not a sweep CSV")))
}

/// Merge the shard CSVs of one sweep (as `sdu sweep --shard I/N` writes them, any order)
/// into the CSV of the whole sweep, byte for byte what the unsharded sweep writes, streaming
/// one row at a time.
///
/// Refused, before any row is written, with the run indices named: a file without a
/// [`ShardHeader`]; an interrupted shard ([`Completion::Interrupted`]); shards of different
/// sweeps ([`SweepId`]); runs in no file (a missing shard) or in two (a duplicate); column
/// headers that differ. Refused while reading, naming the file and line: a row with another
/// number of fields than the header or without its line end (a file cut mid-row); a row
/// that is not the next run (unsorted, a repeat, or rows missing from a truncated file);
/// text that is not UTF-8; a row longer than [`MAX_ROW_BYTES`]. `stop` (raised by
/// SIGINT/SIGTERM) ends the merge with [`SweepError::Interrupted`].
///
/// Read and written with the `csv` crate, so quoted cells pass through intact.
pub fn merge<R: BufRead, W: Write>(
    inputs: Vec<(String, R)>,
    out: W,
    stop: &AtomicBool,
) -> Result<MergeStats, SweepError> {
    merge_into(inputs, &mut CsvSink::Start(Some(out)), stop)
}

/// One checked row of a merge, as [`MergeSink::row`] gets it.
pub struct MergedRow<'a>(&'a csv::ByteRecord);

impl<'a> MergedRow<'a> {
    /// Its fields, in column order (UTF-8: the merge refuses a row that is not, before it
    /// hands the row over).
    pub fn fields(&self) -> impl Iterator<Item = &'a str> + 'a {
        self.0
            .iter()
            .map(|f| std::str::from_utf8(f).unwrap_or_default())
    }
}

/// Where [`merge_into`] writes the merged sweep: called only once every input is checked
/// (one sweep, every run exactly once, none interrupted, the same column header), then row
/// by row in run order; a row the merge refuses later (a truncated shard) ends it with the
/// error, and the caller drops what was written.
pub trait MergeSink {
    /// The merged file's first line (`header`: the unsharded sweep's, `shard=1/1`) and its
    /// column header (`columns`, line 2 of the file `from`, the same in every file).
    fn begin(
        &mut self,
        header: &ShardHeader,
        columns: &[String],
        from: &str,
    ) -> Result<(), SweepError>;
    /// One row: the next run, with the header's number of fields. A [`SweepError::Merge`]
    /// says what is wrong with the row; the merge names its file and line.
    fn row(&mut self, row: MergedRow<'_>) -> Result<(), SweepError>;
    /// After the last row.
    fn end(&mut self) -> Result<(), SweepError>;
}

/// The CSV of a merge: byte for byte the unsharded sweep's.
enum CsvSink<W: Write> {
    /// Before [`MergeSink::begin`].
    Start(Option<W>),
    /// Writing (boxed: one per merge, and the writer is large).
    Rows(Box<csv::Writer<W>>),
}

impl<W: Write> CsvSink<W> {
    fn write_error(e: csv::Error) -> SweepError {
        SweepError::Io {
            what: "cannot write the merged CSV".into(),
            source: match e.into_kind() {
                csv::ErrorKind::Io(source) => source,
                other => std::io::Error::other(format!("{other:?}")),
            },
        }
    }
    fn rows(&mut self) -> Result<&mut csv::Writer<W>, SweepError> {
        match self {
            CsvSink::Rows(w) => Ok(w),
            CsvSink::Start(_) => Err(SweepError::Io {
                what: "cannot write the merged CSV".into(),
                source: std::io::Error::other("a row before the header (a bug of sdu)"),
            }),
        }
    }
}

impl<W: Write> MergeSink for CsvSink<W> {
    fn begin(
        &mut self,
        header: &ShardHeader,
        columns: &[String],
        _from: &str,
    ) -> Result<(), SweepError> {
        let CsvSink::Start(Some(mut out)) = std::mem::replace(self, CsvSink::Start(None)) else {
            return Err(SweepError::Io {
                what: "cannot write the merged CSV".into(),
                source: std::io::Error::other("begun twice (a bug of sdu)"),
            });
        };
        out.write_all(header.line().as_bytes())
            .map_err(|source| SweepError::Io {
                what: "cannot write the merged CSV".into(),
                source,
            })?;
        let mut out = csv::WriterBuilder::new().flexible(false).from_writer(out);
        out.write_record(columns).map_err(Self::write_error)?;
        *self = CsvSink::Rows(Box::new(out));
        Ok(())
    }
    fn row(&mut self, row: MergedRow<'_>) -> Result<(), SweepError> {
        self.rows()?
            .write_byte_record(row.0)
            .map_err(Self::write_error)
    }
    fn end(&mut self) -> Result<(), SweepError> {
        self.rows()?.flush().map_err(|e| SweepError::Io {
            what: "cannot write the merged CSV".into(),
            source: e,
        })
    }
}

/// [`merge`] into any [`MergeSink`] (the CSV, or the CLI's Parquet writer): the same
/// checks, the same refusals, the rows handed over one at a time in run order.
pub fn merge_into<R: BufRead, S: MergeSink>(
    inputs: Vec<(String, R)>,
    sink: &mut S,
    stop: &AtomicBool,
) -> Result<MergeStats, SweepError> {
    if inputs.is_empty() {
        return Err(SweepError::Merge(
            "nothing to merge: give at least one CSV".into(),
        ));
    }
    struct Src<R> {
        name: String,
        header: ShardHeader,
        reader: csv::Reader<LineIndex<R>>,
        record: csv::ByteRecord,
        /// Where the last record read starts.
        last_start: u64,
    }
    /// `name:line` of the record that starts at `pos`.
    fn at<R: BufRead>(s: &mut Src<R>, pos: Option<&csv::Position>) -> String {
        match pos {
            Some(p) => format!("{}:{}", s.name, s.reader.get_mut().line_at(p.byte())),
            None => s.name.clone(),
        }
    }
    /// Read the next record into `s.record`, checked: `Ok(false)` at the end of the file.
    fn next_record<R: BufRead>(s: &mut Src<R>, fields: Option<usize>) -> Result<bool, SweepError> {
        let more = match s.reader.read_byte_record(&mut s.record) {
            Ok(more) => more,
            Err(e) => {
                let at = match e.position() {
                    Some(p) => at(s, Some(p)),
                    // An I/O error has no position: the row it was in started here.
                    None => {
                        let row = s.reader.get_ref().row_start;
                        format!("{}:{}", s.name, s.reader.get_mut().line_at(row))
                    }
                };
                let text = e.to_string();
                return Err(match e.into_kind() {
                    csv::ErrorKind::Io(source)
                        if source.get_ref().is_some_and(|x| x.is::<RowTooLong>()) =>
                    {
                        SweepError::Merge(format!(
                            "{at}: a row longer than {MAX_ROW_BYTES} bytes; not a sweep CSV"
                        ))
                    }
                    csv::ErrorKind::Io(source) => SweepError::Io {
                        what: format!("cannot read {}", s.name),
                        source,
                    },
                    _ => SweepError::Merge(format!("{at}: {text}")),
                });
            }
        };
        if !more {
            if s.reader.get_ref().last.is_some_and(|b| b != b'\n') {
                // The last row of the file has no line end: it was cut off (sdu ends every
                // row with one).
                let line = s.reader.get_mut().line_at(s.last_start);
                return Err(SweepError::Merge(format!(
                    "{}:{line}: the last row has no line end; the file is cut short mid-row",
                    s.name
                )));
            }
            return Ok(false);
        }
        let pos = s.record.position().cloned();
        let start = pos.as_ref().map_or(0, csv::Position::byte);
        let next = s.reader.position().byte();
        if next - start > MAX_ROW_BYTES as u64 {
            return Err(SweepError::Merge(format!(
                "{}: a row longer than {MAX_ROW_BYTES} bytes; not a sweep CSV",
                at(s, pos.as_ref())
            )));
        }
        if let Some(n) = fields
            && s.record.len() != n
        {
            return Err(SweepError::Merge(format!(
                "{}: {} field(s) where the header has {n}; the file is cut short (a row cut \
                 off?) or not a sweep CSV",
                at(s, pos.as_ref()),
                s.record.len()
            )));
        }
        if s.record.iter().any(|f| std::str::from_utf8(f).is_err()) {
            return Err(SweepError::Merge(format!(
                "{}: not UTF-8 text; a sweep CSV is UTF-8",
                at(s, pos.as_ref())
            )));
        }
        // The line ends before this row are no longer needed; the limit counts from here.
        s.reader.get_mut().line_at(start);
        s.last_start = start;
        s.reader.get_mut().row_start = next;
        Ok(true)
    }

    // Every file's first line, then its column header.
    let mut srcs: Vec<Src<R>> = Vec::with_capacity(inputs.len());
    for (name, mut r) in inputs {
        let line = first_line(&name, &mut r)?;
        let header = ShardHeader::parse(&line)
            .map_err(|why| SweepError::Merge(format!("{name}:1: {why}")))?;
        if let Completion::Interrupted { next } = header.completion {
            return Err(SweepError::Merge(format!(
                "{name}: shard {}/{} was interrupted: it holds {} of its {}; {} not run \
                 (run `sdu sweep … --shard {}/{}` again)",
                header.shard.index + 1,
                header.shard.count,
                runs_text(&header.held()),
                runs_text(&header.runs),
                runs_verb(&(next..header.runs.end), "was", "were"),
                header.shard.index + 1,
                header.shard.count,
            )));
        }
        if let Some(first) = srcs.first()
            && (first.header.sweep != header.sweep
                || first.header.total != header.total
                || first.header.config != header.config)
        {
            // The configuration hashes are named only where they differ (the sweep ids then
            // differ too, unless a first line was edited).
            let config = |h: &ShardHeader| match h.config {
                Some(c) if first.header.config != header.config => format!(", config {c}"),
                None if first.header.config != header.config => ", no config".into(),
                _ => String::new(),
            };
            return Err(SweepError::Merge(format!(
                "{name} is from another sweep than {} (sweep {} of {} runs{}, not {} of {}{}): \
                 only the shards of one sweep — the same parameters, sampling and seed, \
                 categories, run options, configuration and sdu version — can be merged",
                first.name,
                header.sweep,
                header.total,
                config(&header),
                first.header.sweep,
                first.header.total,
                config(&first.header)
            )));
        }
        let reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .buffer_capacity(CSV_BUFFER_BYTES)
            .from_reader(LineIndex::new(r, 1));
        let mut s = Src {
            name,
            header,
            reader,
            record: csv::ByteRecord::new(),
            last_start: 0,
        };
        if !next_record(&mut s, None)? {
            return Err(SweepError::Merge(format!(
                "{}:2: no column header after the first line; the file is cut short",
                s.name
            )));
        }
        if let Some(first) = srcs.first()
            && first.record != s.record
        {
            // Fewer columns that begin like the first file's (the last one maybe cut): a
            // file cut short in its header.
            let n = s.record.len();
            let cut = n < first.record.len()
                && (0..n).all(|i| {
                    let (a, b) = (&first.record[i], &s.record[i]);
                    a == b || (i + 1 == n && a.starts_with(b))
                });
            return Err(SweepError::Merge(if cut {
                format!(
                    "{}:2: the column header is cut short ({n} of {} columns); the file is \
                     truncated",
                    s.name,
                    first.record.len()
                )
            } else {
                format!(
                    "{}:2: the column header differs from {}'s; only shards of the same sweep \
                     can be merged",
                    s.name, first.name
                )
            }));
        }
        srcs.push(s);
    }
    // The files' runs must tile the sweep's: none missing, none twice.
    srcs.sort_by_key(|s| (s.header.runs.start, s.header.runs.end));
    let total = srcs[0].header.total;
    let sweep = srcs[0].header.sweep;
    let missing = |gap: Range<u64>, srcs: &[Src<R>]| {
        // Name the missing shards when every file is a shard of the same split.
        let count = srcs[0].header.shard.count;
        let mut hint = String::new();
        if srcs.iter().all(|s| s.header.shard.count == count) {
            let gone: Vec<String> = (0..count)
                .filter(|&i| !srcs.iter().any(|s| s.header.shard.index == i))
                .map(|i| format!("{}/{count}", i + 1))
                .collect();
            if !gone.is_empty() {
                hint = format!(" (missing: shard {})", gone.join(", "));
            }
        }
        SweepError::Merge(format!(
            "{} of the sweep's {total} {} in none of the files{hint}; merge every shard",
            runs_text(&gap),
            if gap.end - gap.start == 1 {
                "is"
            } else {
                "are"
            }
        ))
    };
    let mut covered = 0;
    for (k, s) in srcs.iter().enumerate() {
        let r = &s.header.runs;
        if r.is_empty() {
            continue;
        }
        if r.start > covered {
            return Err(missing(covered..r.start, &srcs));
        }
        if r.start < covered {
            let other = srcs[..k]
                .iter()
                .rev()
                .find(|o| o.header.runs.end > r.start)
                .map_or("another file", |o| o.name.as_str());
            return Err(SweepError::Merge(format!(
                "{} in both {other} and {}: a shard given twice, or shards of two splits \
                 that overlap",
                runs_verb(&(r.start..covered.min(r.end)), "is", "are"),
                s.name
            )));
        }
        covered = r.end;
    }
    if covered < total {
        return Err(missing(covered..total, &srcs));
    }

    // Stream the rows, file after file in run order.
    let merged = ShardHeader {
        config: srcs[0].header.config,
        ..ShardHeader::new(sweep, Shard::ALL, total)
    };
    let columns: Vec<String> = MergedRow(&srcs[0].record)
        .fields()
        .map(str::to_string)
        .collect();
    sink.begin(&merged, &columns, &srcs[0].name)?;
    let n_fields = columns.len();
    let files = srcs.len();
    let mut rows = 0;
    for s in &mut srcs {
        let mut expect = s.header.runs.start;
        while next_record(s, Some(n_fields))? {
            if stop.load(Ordering::Relaxed) {
                return Err(SweepError::Interrupted);
            }
            let pos = s.record.position().cloned();
            let first = String::from_utf8_lossy(s.record.get(0).unwrap_or_default())
                .trim()
                .to_string();
            let Ok(run) = first.parse::<u64>() else {
                return Err(SweepError::Merge(format!(
                    "{}: first column `{first}` is not a run index",
                    at(s, pos.as_ref())
                )));
            };
            // A row past the promised runs is refused even where it follows on (run = end).
            if run != expect || run >= s.header.runs.end {
                let why = if run >= s.header.runs.end {
                    format!(
                        "run {run} is not one of the file's {}",
                        runs_text(&s.header.runs)
                    )
                } else if run < expect {
                    format!(
                        "run {run} after run {}; the file is not sorted by run (or repeats one)",
                        expect.saturating_sub(1)
                    )
                } else {
                    format!(
                        "run {run} where run {expect} was expected: {} missing",
                        runs_verb(&(expect..run), "is", "are")
                    )
                };
                return Err(SweepError::Merge(format!("{}: {why}", at(s, pos.as_ref()))));
            }
            match sink.row(MergedRow(&s.record)) {
                Ok(()) => {}
                Err(SweepError::Merge(why)) => {
                    return Err(SweepError::Merge(format!("{}: {why}", at(s, pos.as_ref()))));
                }
                Err(e) => return Err(e),
            }
            expect += 1;
            rows += 1;
        }
        if expect < s.header.runs.end {
            return Err(SweepError::Merge(format!(
                "{}: the file ends after {} but its first line promises {}: {} missing \
                 (the file is truncated)",
                s.name,
                if expect == s.header.runs.start {
                    "its column header".to_string()
                } else {
                    format!("run {}", expect - 1)
                },
                runs_text(&s.header.runs),
                runs_verb(&(expect..s.header.runs.end), "is", "are")
            )));
        }
    }
    sink.end()?;
    Ok(MergeStats { files, rows, sweep })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::*;

    /// A sweep file of sweep `id`: shard `i`/`n` of `total` runs, with rows `run,v<run>`
    /// for `held` (default: the shard's runs).
    pub(crate) fn shard_file(
        id: u64,
        i: u64,
        n: u64,
        total: u64,
        held: Option<Range<u64>>,
    ) -> String {
        let shard = Shard {
            index: i - 1,
            count: n,
        };
        let mut h = ShardHeader::new(SweepId(id), shard, total);
        let held = held.unwrap_or(h.runs.clone());
        if held != h.runs {
            h.completion = Completion::Interrupted { next: held.end };
        }
        let mut s = h.line() + "run,x\n";
        for r in held {
            s.push_str(&format!("{r},v{r}\n"));
        }
        s
    }

    pub(crate) fn merge_texts(files: &[(&str, &str)]) -> Result<String, SweepError> {
        let mut out = Vec::new();
        merge(
            files
                .iter()
                .map(|(n, t)| ((*n).to_string(), t.as_bytes()))
                .collect(),
            &mut out,
            &AtomicBool::new(false),
        )?;
        Ok(String::from_utf8(out).expect("utf8"))
    }

    #[test]
    fn a_row_past_a_shards_promised_runs_is_refused() {
        // Shard 1/2 of 6 promises runs 0..=2; a fourth row, run 3 (the next shard's first,
        // following on), is refused, naming the file's runs, though run 3 comes in order.
        let mut p1 = shard_file(7, 1, 2, 6, None);
        p1.push_str("3,v3\n");
        let p2 = shard_file(7, 2, 2, 6, None);
        let e = merge_texts(&[("p1", &p1), ("p2", &p2)]).expect_err("refused");
        let e = e.to_string();
        assert!(
            e.contains("p1") && e.contains("run 3 is not one of the file's runs 0..=2"),
            "{e}"
        );
        // And the whole sweep with one row too many.
        let mut whole = shard_file(7, 1, 1, 6, None);
        whole.push_str("6,v6\n");
        let e = merge_texts(&[("w", &whole)])
            .expect_err("refused")
            .to_string();
        assert!(e.contains("run 6 is not one of the file's"), "{e}");
    }

    #[test]
    fn merged_shards_equal_the_whole_sweep_in_any_order() {
        let whole = shard_file(7, 1, 1, 10, None);
        let parts: Vec<String> = (1..=3).map(|i| shard_file(7, i, 3, 10, None)).collect();
        let m =
            merge_texts(&[("c", &parts[2]), ("a", &parts[0]), ("b", &parts[1])]).expect("merge");
        assert_eq!(m, whole);
        // The whole sweep merged alone is itself; more shards than runs leave empty shards.
        assert_eq!(merge_texts(&[("w", &whole)]).expect("alone"), whole);
        let tiny: Vec<String> = (1..=4).map(|i| shard_file(7, i, 4, 2, None)).collect();
        let refs: Vec<(&str, &str)> = tiny.iter().map(|t| ("t", t.as_str())).collect();
        assert_eq!(
            merge_texts(&refs).expect("tiny"),
            shard_file(7, 1, 1, 2, None)
        );
    }

    #[test]
    fn merge_refuses_missing_duplicate_mismatched_and_interrupted_shards_naming_the_runs() {
        let p = |i| shard_file(7, i, 3, 10, None);
        let (p1, p2, p3) = (p(1), p(2), p(3));
        // Shard 2/3 holds runs 3..=5 (10 · 1/3 = 3 to 10 · 2/3 = 6, exclusive).
        let e = merge_texts(&[("p1", &p1), ("p3", &p3)]).expect_err("missing");
        assert_eq!(
            e.to_string(),
            "runs 3..=5 of the sweep's 10 are in none of the files (missing: shard 2/3); merge every shard"
        );
        let e = merge_texts(&[("p1", &p1), ("p2", &p2)]).expect_err("missing tail");
        assert!(
            e.to_string().starts_with("runs 6..=9 of the sweep's 10"),
            "{e}"
        );
        let e =
            merge_texts(&[("p1", &p1), ("p2", &p2), ("again", &p2), ("p3", &p3)]).expect_err("dup");
        assert!(
            e.to_string()
                .starts_with("runs 3..=5 are in both p2 and again"),
            "{e}"
        );
        let other = shard_file(8, 2, 3, 10, None);
        let e = merge_texts(&[("p1", &p1), ("x", &other), ("p3", &p3)]).expect_err("mismatch");
        assert!(
            e.to_string().starts_with(
                "x is from another sweep than p1 (sweep 0000000000000008 of 10 runs, not 0000000000000007 of 10)"
            ),
            "{e}"
        );
        let cut = shard_file(7, 2, 3, 10, Some(3..4));
        let e = merge_texts(&[("p1", &p1), ("cut", &cut), ("p3", &p3)]).expect_err("cut");
        assert_eq!(
            e.to_string(),
            "cut: shard 2/3 was interrupted: it holds run 3 of its runs 3..=5; runs 4..=5 were \
             not run (run `sdu sweep … --shard 2/3` again)"
        );
        let cols = p2.replace("run,x", "run,y");
        let e = merge_texts(&[("p1", &p1), ("c", &cols), ("p3", &p3)]).expect_err("columns");
        assert!(
            e.to_string()
                .starts_with("c:2: the column header differs from p1's"),
            "{e}"
        );
        let e = merge_texts(&[("n", "run,x\n0,a\n")]).expect_err("no header");
        assert!(
            e.to_string().starts_with("n:1: not a sweep CSV of sdu"),
            "{e}"
        );
    }

    #[test]
    fn merge_refuses_a_shard_cut_short_naming_file_line_and_runs() {
        let p1 = shard_file(7, 1, 2, 6, None);
        let p2 = shard_file(7, 2, 2, 6, None); // runs 3..=5, lines 3..=5
        let merge2 = |b: &str| merge_texts(&[("p1.csv", &p1), ("p2.csv", b)]);
        // Cut at a row boundary: the rows it promises are missing.
        let at_row = &p2[..p2.find("5,v5").expect("row 5")];
        let e = merge2(at_row).expect_err("truncated");
        assert_eq!(
            e.to_string(),
            "p2.csv: the file ends after run 4 but its first line promises runs 3..=5: run 5 is \
             missing (the file is truncated)"
        );
        // Cut inside the last cell: the same number of fields, but no line end.
        let e = merge2(&p2[..p2.len() - 2]).expect_err("mid-cell");
        assert_eq!(
            e.to_string(),
            "p2.csv:5: the last row has no line end; the file is cut short mid-row"
        );
        // Cut after the first field: too few fields.
        let e = merge2(&p2[..p2.len() - 4]).expect_err("mid-row");
        assert!(
            e.to_string()
                .starts_with("p2.csv:5: 1 field(s) where the header has 2"),
            "{e}"
        );
        // Cut in the column header, or right after the first line.
        let e = merge2(&p2[..p2.find("run,x").expect("cols") + 3]).expect_err("in header");
        assert!(
            e.to_string()
                .starts_with("p2.csv:2: the column header is cut short (1 of 2 columns)"),
            "{e}"
        );
        // Alone (nothing to compare the header with), the missing line end is found.
        let whole = shard_file(7, 1, 1, 3, None);
        let e = merge_texts(&[("p2.csv", &whole[..whole.find("run,x").expect("cols") + 3])])
            .expect_err("alone");
        assert!(
            e.to_string()
                .starts_with("p2.csv:2: the last row has no line end"),
            "{e}"
        );
        let e = merge2(&p2[..p2.find("run,x").expect("cols")]).expect_err("no columns");
        assert!(
            e.to_string().starts_with("p2.csv:2: no column header"),
            "{e}"
        );
        let e = merge2(&p2[..20]).expect_err("in line 1");
        assert!(
            e.to_string()
                .starts_with("p2.csv:1: the file ends in its first line"),
            "{e}"
        );
        let e = merge2("").expect_err("empty");
        assert_eq!(e.to_string(), "p2.csv: empty file");
        // A row missing in the middle, a repeat, an unsorted file, a row from elsewhere.
        let e = merge2(&p2.replace("4,v4\n", "")).expect_err("gap");
        assert_eq!(
            e.to_string(),
            "p2.csv:4: run 5 where run 4 was expected: run 4 is missing"
        );
        let e = merge2(&p2.replace("4,v4\n", "3,v3\n")).expect_err("repeat");
        assert!(
            e.to_string().starts_with("p2.csv:4: run 3 after run 3"),
            "{e}"
        );
        let e = merge2(&p2.replace("5,v5\n", "9,v9\n")).expect_err("outside");
        assert!(
            e.to_string()
                .starts_with("p2.csv:5: run 9 is not one of the file's runs 3..=5"),
            "{e}"
        );
        let e = merge2(&p2.replace("4,v4", "x,v4")).expect_err("not a run");
        assert_eq!(
            e.to_string(),
            "p2.csv:4: first column `x` is not a run index"
        );
        // Line numbers count blank lines and CRLF line ends (the csv crate's own lag).
        let crlf = p2
            .replace("run,x\n", "run,x\r\n\r\n")
            .replace("5,v5\n", "5\r\n");
        let e = merge2(&crlf).expect_err("short, CRLF");
        assert!(e.to_string().starts_with("p2.csv:6: 1 field(s)"), "{e}");
    }

    #[test]
    fn merge_refuses_text_that_is_not_utf8_or_rows_without_end_in_bounded_memory() {
        use std::io::Read as _;
        let p = shard_file(7, 1, 1, 2, None);
        let mut bytes = p.clone().into_bytes();
        let at = p.find("v1").expect("v1");
        bytes[at] = 0xff;
        let e = merge(
            vec![("b.csv".to_string(), bytes.as_slice())],
            Vec::new(),
            &AtomicBool::new(false),
        )
        .expect_err("not utf-8");
        assert_eq!(
            e.to_string(),
            "b.csv:4: not UTF-8 text; a sweep CSV is UTF-8"
        );
        let mut first = p.clone().into_bytes();
        first[3] = 0xc3;
        let e = merge(
            vec![("f.csv".to_string(), first.as_slice())],
            Vec::new(),
            &AtomicBool::new(false),
        )
        .expect_err("first line");
        assert_eq!(e.to_string(), "f.csv:1: not UTF-8 text; not a sweep CSV");
        // Endless input (`/dev/zero`): refused after about MAX_ROW_BYTES, in the first line
        // or in a row. `take` makes a test that regresses fail instead of running forever.
        let endless = || std::io::BufReader::new(std::io::repeat(0).take(1 << 30));
        let e = merge(
            vec![("zero".to_string(), endless())],
            Vec::new(),
            &AtomicBool::new(false),
        )
        .expect_err("endless");
        assert_eq!(
            e.to_string(),
            format!("zero:1: the first line is longer than {MAX_ROW_BYTES} bytes; not a sweep CSV")
        );
        let head = p[..p.find("0,v0").expect("row 0")].to_string();
        let e = merge(
            vec![(
                "z".to_string(),
                std::io::BufReader::new(
                    std::io::Cursor::new(head).chain(std::io::repeat(b'7').take(1 << 30)),
                ),
            )],
            Vec::new(),
            &AtomicBool::new(false),
        )
        .expect_err("endless row");
        assert_eq!(
            e.to_string(),
            format!("z:3: a row longer than {MAX_ROW_BYTES} bytes; not a sweep CSV")
        );
        // A row of exactly the limit is read.
        let long = "y".repeat(MAX_ROW_BYTES - 3);
        let ok = p.replace("v0", &long);
        assert_eq!(ok.lines().nth(2).map(|l| l.len() + 1), Some(MAX_ROW_BYTES));
        assert_eq!(merge_texts(&[("ok", &ok)]).expect("at the limit"), ok);
        let over = p.replace("v0", &format!("{long}y"));
        let e = merge_texts(&[("over", &over)]).expect_err("over the limit");
        assert!(
            e.to_string().starts_with("over:3: a row longer than"),
            "{e}"
        );
    }

    #[test]
    fn merge_stops_on_the_flag() {
        let p = shard_file(7, 1, 1, 3, None);
        let e = merge(
            vec![("p".to_string(), p.as_bytes())],
            Vec::new(),
            &AtomicBool::new(true),
        )
        .expect_err("stopped");
        assert!(matches!(e, SweepError::Interrupted), "{e:?}");
    }
}
