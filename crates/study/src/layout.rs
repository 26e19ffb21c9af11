//! The columns of a sweep table ([`CsvLayout`]: `run`, categories, parameters, `status`,
//! metrics), its CSV rows and header, and the way back from a CSV row to typed cells (the
//! merge to Parquet reads its shards' rows so).

use sdu_model::CsvNumber;

/// [`CsvNumber`] (shortest round-trip text, empty for NaN).
/// The CSV columns: `run`, categories, parameters, `status`, metrics.
///
/// Rows are written with the `csv` crate (a cell with a comma, quote or line break is
/// quoted, so category values and error messages read back exactly) and every number as
#[derive(Clone, Debug, PartialEq)]
pub struct CsvLayout {
    /// Category column names.
    pub categories: Vec<String>,
    /// Parameter keys.
    pub params: Vec<String>,
    /// Metric names.
    pub metrics: Vec<String>,
}

/// One CSV record (with its line end) as text.
fn csv_line<I, T>(fields: I) -> String
where
    I: IntoIterator<Item = T>,
    T: AsRef<[u8]>,
{
    let mut w = csv::WriterBuilder::new()
        .buffer_capacity(256)
        .from_writer(Vec::with_capacity(256));
    // Writing to memory cannot fail; the fields are text, so the bytes are UTF-8.
    if w.write_record(fields).is_err() {
        return String::new();
    }
    w.into_inner()
        .ok()
        .and_then(|b| String::from_utf8(b).ok())
        .unwrap_or_default()
}

impl CsvLayout {
    /// The header line (with newline).
    pub fn header(&self) -> String {
        let cols = std::iter::once("run")
            .chain(self.categories.iter().map(String::as_str))
            .chain(self.params.iter().map(String::as_str))
            .chain(std::iter::once("status"))
            .chain(self.metrics.iter().map(String::as_str));
        csv_line(cols)
    }
    /// One row (with newline).
    pub fn row(
        &self,
        run: u64,
        cats: &[&str],
        params: &[f64],
        status: &str,
        metrics: &[f64],
    ) -> String {
        let num = |v: &f64| CsvNumber(*v).to_string();
        let cells = std::iter::once(run.to_string())
            .chain(cats.iter().map(|c| (*c).to_string()))
            .chain(params.iter().map(num))
            .chain(std::iter::once(status.to_string()))
            .chain(metrics.iter().map(num));
        csv_line(cells)
    }

    /// The layout of a sweep CSV's column header `names` (line 2), the inverse of
    /// [`Self::header`]: `run`, then the categories, the parameters, `status` and the
    /// metrics. Which columns between `run` and `status` are categories and which are
    /// parameters is what `kind` says of each name (the declarations the sweep builds its
    /// columns from); a name it does not know, or a category after a parameter, is refused
    /// (the error names the column).
    pub fn from_header<S: AsRef<str>>(
        names: &[S],
        kind: impl Fn(&str) -> Option<ColumnKind>,
    ) -> Result<Self, String> {
        let names: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
        let expected = "a sweep's columns are run, the categories, the parameters, status, \
                        then the metrics";
        if names.first() != Some(&"run") {
            return Err(format!(
                "the first column is `{}`, not `run`; {expected}",
                names.first().copied().unwrap_or_default()
            ));
        }
        let Some(status) = names.iter().position(|n| *n == "status") else {
            return Err(format!("no `status` column; {expected}"));
        };
        let mut layout = CsvLayout {
            categories: Vec::new(),
            params: Vec::new(),
            metrics: names[status + 1..].iter().map(|n| n.to_string()).collect(),
        };
        for name in &names[1..status] {
            match kind(name) {
                Some(ColumnKind::Category) if layout.params.is_empty() => {
                    layout.categories.push(name.to_string());
                }
                Some(ColumnKind::Category) => {
                    return Err(format!(
                        "column `{name}` (a category) after the parameter `{}`; {expected}",
                        layout.params[layout.params.len() - 1]
                    ));
                }
                Some(ColumnKind::Param) => layout.params.push(name.to_string()),
                None => {
                    return Err(format!(
                        "column `{name}` is neither a category of `sdu sweep` nor a \
                         configuration key of this sdu (`sdu config schema`); {expected}"
                    ));
                }
            }
        }
        Ok(layout)
    }

    /// The typed cells of one row (the inverse of [`Self::row`]): the run index, the
    /// category texts, the parameters, the status and the metrics, every number read back
    /// exactly from its shortest round-trip text and an empty cell as NaN (a number that
    /// was not finite: [`CsvNumber`] writes NaN and ±∞ alike). The error names the column.
    pub fn read_row<'a>(&self, fields: impl IntoIterator<Item = &'a str>) -> Result<Cells, String> {
        let mut fields = fields.into_iter();
        let mut next = |name: &str| {
            fields
                .next()
                .ok_or_else(|| format!("no `{name}` field (the row is cut short)"))
        };
        let number = |name: &str, text: &str| -> Result<f64, String> {
            if text.is_empty() {
                return Ok(f64::NAN);
            }
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(format!(
                    "column `{name}`: `{text}` is not a number as sdu writes one (a finite \
                     decimal, or an empty cell for none)"
                )),
            }
        };
        let run_text = next("run")?;
        let run = run_text
            .parse::<u64>()
            .map_err(|_| format!("column `run`: `{run_text}` is not a run index"))?;
        let mut cells = Cells {
            run,
            categories: Vec::with_capacity(self.categories.len()),
            params: Vec::with_capacity(self.params.len()),
            status: String::new(),
            metrics: Vec::with_capacity(self.metrics.len()),
        };
        for name in &self.categories {
            cells.categories.push(next(name)?.to_string());
        }
        for name in &self.params {
            cells.params.push(number(name, next(name)?)?);
        }
        cells.status = next("status")?.to_string();
        for name in &self.metrics {
            cells.metrics.push(number(name, next(name)?)?);
        }
        if fields.next().is_some() {
            return Err(format!(
                "more fields than the {} columns of the header",
                2 + self.categories.len() + self.params.len() + self.metrics.len()
            ));
        }
        Ok(cells)
    }
}

/// What a column of a sweep CSV between `run` and `status` holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnKind {
    /// A category (text: a concept, a floor, a choice key's name).
    Category,
    /// A swept parameter (a number: a real or integer configuration key).
    Param,
}

/// The typed cells of one sweep CSV row ([`CsvLayout::read_row`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Cells {
    /// Run index.
    pub run: u64,
    /// One text per category column.
    pub categories: Vec<String>,
    /// One number per parameter column.
    pub params: Vec<f64>,
    /// `ok` or the error.
    pub status: String,
    /// One number per metric column (NaN for an empty cell).
    pub metrics: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::merge::tests::merge_texts;
    use crate::*;

    #[test]
    fn a_column_header_gives_back_the_layout_that_wrote_it() {
        let kind = |n: &str| match n {
            "concept" | "road" | "control.law" => Some(ColumnKind::Category),
            "a.b" | "c.d" => Some(ColumnKind::Param),
            _ => None,
        };
        let l = CsvLayout {
            categories: vec!["concept".into(), "road".into(), "control.law".into()],
            params: vec!["a.b".into(), "c.d".into()],
            metrics: vec!["m_x".into(), "status_of_x".into()],
        };
        let names: Vec<String> = {
            let header = l.header();
            let mut r = csv::Reader::from_reader(header.as_bytes());
            r.headers()
                .expect("header")
                .iter()
                .map(str::to_string)
                .collect()
        };
        assert_eq!(CsvLayout::from_header(&names, kind), Ok(l.clone()));
        // No parameters, no metrics.
        let bare = CsvLayout {
            categories: vec!["road".into()],
            params: vec![],
            metrics: vec![],
        };
        assert_eq!(
            CsvLayout::from_header(&["run", "road", "status"], kind),
            Ok(bare)
        );
        for (names, why) in [
            (vec!["x", "status"], "the first column is `x`, not `run`"),
            (vec!["run", "road", "a.b"], "no `status` column"),
            (
                vec!["run", "a.b", "road", "status"],
                "column `road` (a category) after the parameter `a.b`",
            ),
            (
                vec!["run", "road", "e.f", "status"],
                "column `e.f` is neither a category",
            ),
        ] {
            let e = CsvLayout::from_header(&names, kind).expect_err(why);
            assert!(e.contains(why), "{names:?}: {e}");
        }
    }

    #[test]
    fn a_row_reads_back_to_the_values_it_was_written_from() {
        let l = layout();
        let values = [
            0.1,
            1e-300,
            123456789.123,
            -0.0,
            20000.0,
            1.5e-7,
            9.999999999999999e-5,
            1e16,
            -2.0 / 3.0 * 1e-7,
            f64::MAX,
            f64::MIN_POSITIVE,
        ];
        for v in values {
            let line = l.row(9, &["a, \"b\""], &[v], "error: x, y", &[v, f64::NAN]);
            let mut r = csv::ReaderBuilder::new()
                .has_headers(false)
                .from_reader(line.as_bytes());
            let rec = r.records().next().expect("a row").expect("csv");
            let c = l.read_row(rec.iter()).expect("cells");
            assert_eq!(c.run, 9);
            assert_eq!(c.categories, ["a, \"b\""]);
            assert_eq!(c.params[0].to_bits(), v.to_bits(), "{v}");
            assert_eq!(c.status, "error: x, y");
            assert_eq!(c.metrics[0].to_bits(), v.to_bits(), "{v}");
            assert!(c.metrics[1].is_nan());
        }
        // ±∞ are empty cells, as NaN is: they read back as NaN.
        let line = l.row(0, &["r"], &[1.0], "ok", &[f64::INFINITY, f64::NEG_INFINITY]);
        assert_eq!(line, "0,r,1,ok,,\n");
        for (cells, why) in [
            (
                vec!["x", "r", "1", "ok", "", ""],
                "column `run`: `x` is not a run index",
            ),
            (vec!["-1", "r", "1", "ok", "", ""], "column `run`: `-1`"),
            (
                vec!["0", "r", "one", "ok", "", ""],
                "column `a.b`: `one` is not a number",
            ),
            (
                vec!["0", "r", "1", "ok", "inf", ""],
                "column `m_x`: `inf` is not a number",
            ),
            (vec!["0", "r", "1", "ok", "NaN", ""], "column `m_x`: `NaN`"),
            (vec!["0", "r", "1", "ok", ""], "no `m_y` field"),
            (
                vec!["0", "r", "1", "ok", "", "", ""],
                "more fields than the 6 columns",
            ),
        ] {
            let e = l.read_row(cells.iter().copied()).expect_err(why);
            assert!(e.contains(why), "{cells:?}: {e}");
        }
    }

    fn layout() -> CsvLayout {
        CsvLayout {
            categories: vec!["road".into()],
            params: vec!["a.b".into()],
            metrics: vec!["m_x".into(), "m_y".into()],
        }
    }

    #[test]
    fn cells_with_commas_and_quotes_are_quoted_and_read_back_equal() {
        let l = layout();
        let road = r#"iso8608:C,"wet" 2.5"#;
        let status = "error: --road x: bad, very bad\nsecond line";
        let text = l.header() + &l.row(7, &[road], &[0.1], status, &[1e-300, f64::NAN]);
        assert!(text.contains(r#""iso8608:C,""wet"" 2.5""#), "{text}");
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let h: Vec<String> = r
            .headers()
            .expect("header")
            .iter()
            .map(String::from)
            .collect();
        assert_eq!(h, ["run", "road", "a.b", "status", "m_x", "m_y"]);
        let rows: Vec<csv::StringRecord> = r.records().collect::<Result<_, _>>().expect("rows");
        assert_eq!(rows.len(), 1);
        let cells: Vec<&str> = rows[0].iter().collect();
        assert_eq!(cells, ["7", road, "0.1", status, "1e-300", ""]);
        // And a merge passes them through unchanged.
        let file = ShardHeader::new(SweepId(1), Shard::ALL, 8).line() + &text;
        let file = file.replace("\n7,", "\n0,");
        let file = (1..8).fold(file, |f, r| {
            f + &l.row(r, &[road], &[0.1], status, &[1e-300, f64::NAN])
        });
        assert_eq!(merge_texts(&[("a", &file)]).expect("merge"), file);
    }

    #[test]
    fn rows_write_numbers_as_csv_number() {
        let l = layout();
        let vals = [0.1, 1e-300, 123456789.123, -0.0, 20000.0, 1.5e-7];
        for v in vals {
            let row = l.row(0, &["r"], &[v], "ok", &[v, f64::INFINITY]);
            let n = CsvNumber(v).to_string();
            assert_eq!(row, format!("0,r,{n},ok,{n},\n"));
            assert_eq!(n.parse::<f64>().map(f64::to_bits), Ok(v.to_bits()));
        }
    }
}
