//! Bench data: the CSV a strut bench records, read with every error naming its line and
//! column, and written the same way `sdu bench-test` writes it.
//!
//! Columns (names carry their units; `docs/identify.md`):
//! - `time_s` — sample time \[s\], strictly increasing;
//! - `stroke_m` — compression from the static position \[m\], + compression;
//! - `force_n` — strut force relative to the static preload \[N\] (load cell tared at the
//!   static position), + pushing apart;
//! - `gas_pressure_gauge_pa` — gas pressure, gauge \[Pa\] (optional: fitted when present and
//!   the model has a gas volume).
//!
//! Other columns are ignored; a file's own names map onto these with [`ColumnMap`].
//! Lines starting with `#` are comments.

use sdu_model::CsvNumber;

/// The time column.
pub const TIME: &str = "time_s";
/// The stroke column.
pub const STROKE: &str = "stroke_m";
/// The force column.
pub const FORCE: &str = "force_n";
/// The (optional) gas pressure column, gauge.
pub const GAS_PRESSURE: &str = "gas_pressure_gauge_pa";
/// Every column this crate knows, in file order.
pub const COLUMNS: [&str; 4] = [TIME, STROKE, FORCE, GAS_PRESSURE];

/// Fewest samples a bench record may have (assumed: 20 — below that neither the stroke
/// derivative's window nor the fit's statistics mean anything; the fit also needs more
/// residuals than parameters and at least its derivative window).
pub const MIN_SAMPLES: usize = 20;

/// One bench record.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchData {
    /// Sample times \[s\].
    pub time_s: Vec<f64>,
    /// Stroke from static \[m\] (+ compression).
    pub stroke_m: Vec<f64>,
    /// Force relative to the static preload \[N\] (+ pushing apart).
    pub force_n: Vec<f64>,
    /// Gas pressure, gauge \[Pa\], when recorded.
    pub gas_pressure_gauge_pa: Option<Vec<f64>>,
}

/// A file's column names for the canonical ones (`--column force_n=F_meas`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ColumnMap {
    pairs: Vec<(&'static str, String)>,
}

/// One mapping of `--column`, `canonical=header`: the file's `header` holds the canonical
/// column `canonical` (one of [`COLUMNS`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ColumnMapping {
    /// The canonical column.
    pub canonical: &'static str,
    /// The file's name for it (not empty).
    pub header: String,
}

impl core::str::FromStr for ColumnMapping {
    type Err = DataError;
    /// `canonical=header`; an unknown canonical name or an empty header is refused.
    fn from_str(a: &str) -> Result<Self, DataError> {
        let bad = |why: String| DataError::BadMapping {
            arg: a.to_string(),
            why,
        };
        let Some((k, v)) = a.split_once('=') else {
            return Err(bad("give CANONICAL=HEADER, e.g. force_n=F_meas".into()));
        };
        let (k, v) = (k.trim(), v.trim());
        let Some(canon) = COLUMNS.iter().find(|c| **c == k) else {
            return Err(bad(format!(
                "`{k}` is not a column; allowed: {}",
                COLUMNS.join(", ")
            )));
        };
        if v.is_empty() {
            return Err(bad("the header name is empty".into()));
        }
        Ok(ColumnMapping {
            canonical: canon,
            header: v.to_string(),
        })
    }
}

impl ColumnMap {
    /// Parse `canonical=header` mappings; an unknown canonical name or a repeated one is refused.
    pub fn parse<S: AsRef<str>>(args: &[S]) -> Result<Self, DataError> {
        let mappings = args
            .iter()
            .map(|a| a.as_ref().parse())
            .collect::<Result<Vec<ColumnMapping>, _>>()?;
        Self::new(&mappings)
    }

    /// The map of `mappings`, each parsed ([`ColumnMapping`]): a canonical column mapped
    /// twice, or one header for two canonical columns, is refused.
    pub fn new(mappings: &[ColumnMapping]) -> Result<Self, DataError> {
        let mut pairs: Vec<(&'static str, String)> = Vec::new();
        for m in mappings {
            let (canon, v) = (m.canonical, m.header.as_str());
            let bad = |why: String| DataError::BadMapping {
                arg: format!("{canon}={v}"),
                why,
            };
            if pairs.iter().any(|(c, _)| *c == canon) {
                return Err(bad(format!("`{canon}` is mapped twice")));
            }
            if let Some((other, _)) = pairs.iter().find(|(_, h)| h == v) {
                return Err(bad(format!(
                    "`{v}` is already the column of `{other}`: one column holds one signal"
                )));
            }
            pairs.push((canon, v.to_string()));
        }
        let map = Self { pairs };
        // A header that an unmapped canonical column keeps as its own name (`force_n=time_s`
        // while `time_s` is still read from `time_s`).
        for m in mappings {
            if let Some(other) = COLUMNS
                .iter()
                .find(|c| **c != m.canonical && map.header(c) == m.header)
            {
                return Err(DataError::BadMapping {
                    arg: format!("{}={}", m.canonical, m.header),
                    why: format!(
                        "`{}` is also the column of `{other}` (its own name, not mapped elsewhere): one column holds one signal; map `{other}` to its column too (`{other}=HEADER`)",
                        m.header
                    ),
                });
            }
        }
        Ok(map)
    }

    /// The header that holds canonical column `c`.
    pub fn header<'a>(&'a self, c: &'a str) -> &'a str {
        self.pairs
            .iter()
            .find(|(k, _)| *k == c)
            .map_or(c, |(_, v)| v.as_str())
    }
}

/// Bad bench data: every variant names the line (1-based, as an editor shows it) and column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataError {
    /// A `--column` mapping that cannot apply.
    #[error("column mapping `{arg}`: {why}")]
    BadMapping {
        /// The argument.
        arg: String,
        /// Why.
        why: String,
    },
    /// No header line.
    #[error("{file}: empty (no header line)")]
    Empty {
        /// File name.
        file: String,
    },
    /// A column name appears twice in the header.
    #[error(
        "{file}:{line}: column `{column}` is named twice in the header ({header}): which one holds the signal cannot be told; rename one"
    )]
    DuplicateColumn {
        /// File name.
        file: String,
        /// Header line.
        line: u64,
        /// The name.
        column: String,
        /// The header as found.
        header: String,
    },
    /// A required column is not in the header.
    #[error("{file}:{line}: no column `{column}`{mapped} (header: {header})")]
    MissingColumn {
        /// File name.
        file: String,
        /// Header line.
        line: u64,
        /// The column looked for.
        column: String,
        /// ` (for time_s)` when mapped from a canonical name, else empty.
        mapped: String,
        /// The header as found.
        header: String,
    },
    /// A cell that is not a number.
    #[error("{file}:{line}: column `{column}`: `{text}` is not a number")]
    NotNumeric {
        /// File name.
        file: String,
        /// Line.
        line: u64,
        /// Column name.
        column: String,
        /// The cell.
        text: String,
    },
    /// NaN or ±∞ (or an empty cell, which is how the CSVs of sdu write them).
    #[error(
        "{file}:{line}: column `{column}`: `{text}` is not a finite number (NaN, ±inf and empty cells cannot be fitted)"
    )]
    NotFinite {
        /// File name.
        file: String,
        /// Line.
        line: u64,
        /// Column name.
        column: String,
        /// The cell.
        text: String,
    },
    /// Time not strictly increasing.
    #[error(
        "{file}:{line}: column `{column}`: time {this} s is not after the previous sample's {previous} s (time must increase strictly)"
    )]
    NonMonotonicTime {
        /// File name.
        file: String,
        /// Line.
        line: u64,
        /// Column name.
        column: String,
        /// This time \[s\].
        this: String,
        /// Previous time \[s\].
        previous: String,
    },
    /// A malformed record (wrong number of cells, broken quoting).
    #[error("{file}:{line}: {message}")]
    Malformed {
        /// File name.
        file: String,
        /// Line.
        line: u64,
        /// What the reader said.
        message: String,
    },
    /// Too few samples.
    #[error("{file}: {samples} samples; at least {min} are needed ({why})")]
    TooFewSamples {
        /// File name.
        file: String,
        /// Samples found.
        samples: usize,
        /// Minimum.
        min: usize,
        /// Why that minimum.
        why: String,
    },
}

impl BenchData {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Read a bench CSV (`file` names it in messages). Requires `time_s`, `stroke_m` and
    /// `force_n` (through `map`), reads `gas_pressure_gauge_pa` when present (or mapped:
    /// then it is required), and at least [`MIN_SAMPLES`] rows.
    pub fn parse_csv(file: &str, text: &str, map: &ColumnMap) -> Result<Self, DataError> {
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let malformed = |e: &csv::Error| DataError::Malformed {
            file: file.to_string(),
            line: e.position().map_or(0, csv::Position::line),
            message: match e.kind() {
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => format!("{len} cells where the header has {expected_len}"),
                csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".into(),
                _ => e.to_string(),
            },
        };
        let headers = rdr.headers().map_err(|e| malformed(&e))?.clone();
        if headers.is_empty() || headers.iter().all(str::is_empty) {
            return Err(DataError::Empty {
                file: file.to_string(),
            });
        }
        let header_line = rdr.position().line().saturating_sub(1).max(1);
        // A name twice in the header: which column is the signal cannot be told.
        for (i, h) in headers.iter().enumerate() {
            if !h.is_empty() && headers.iter().skip(i + 1).any(|x| x == h) {
                return Err(DataError::DuplicateColumn {
                    file: file.to_string(),
                    line: header_line,
                    column: h.to_string(),
                    header: headers.iter().collect::<Vec<_>>().join(","),
                });
            }
        }
        let find = |canon: &str, required: bool| -> Result<Option<usize>, DataError> {
            let h = map.header(canon);
            match headers.iter().position(|x| x == h) {
                Some(i) => Ok(Some(i)),
                None if required || h != canon => Err(DataError::MissingColumn {
                    file: file.to_string(),
                    line: header_line,
                    column: h.to_string(),
                    mapped: if h == canon {
                        String::new()
                    } else {
                        format!(" (for {canon})")
                    },
                    header: headers.iter().collect::<Vec<_>>().join(","),
                }),
                None => Ok(None),
            }
        };
        let cols = [
            find(TIME, true)?,
            find(STROKE, true)?,
            find(FORCE, true)?,
            find(GAS_PRESSURE, false)?,
        ];
        let mut out = BenchData {
            time_s: Vec::new(),
            stroke_m: Vec::new(),
            force_n: Vec::new(),
            gas_pressure_gauge_pa: cols[3].map(|_| Vec::new()),
        };
        let mut rec = csv::StringRecord::new();
        loop {
            match rdr.read_record(&mut rec) {
                Ok(false) => break,
                Ok(true) => {}
                Err(e) => return Err(malformed(&e)),
            }
            let line = rec.position().map_or(0, csv::Position::line);
            let mut vals = [0.0; 4];
            for (c, (col, canon)) in cols.iter().zip(COLUMNS).enumerate() {
                let Some(i) = col else { continue };
                let name = headers.get(*i).unwrap_or(canon).to_string();
                let text = rec.get(*i).unwrap_or("");
                let v = cell(file, line, &name, text)?;
                vals[c] = v;
            }
            if let Some(&prev) = out.time_s.last()
                && vals[0].partial_cmp(&prev) != Some(core::cmp::Ordering::Greater)
            {
                return Err(DataError::NonMonotonicTime {
                    file: file.to_string(),
                    line,
                    column: map.header(TIME).to_string(),
                    this: CsvNumber(vals[0]).to_string(),
                    previous: CsvNumber(prev).to_string(),
                });
            }
            out.time_s.push(vals[0]);
            out.stroke_m.push(vals[1]);
            out.force_n.push(vals[2]);
            if let Some(p) = out.gas_pressure_gauge_pa.as_mut() {
                p.push(vals[3]);
            }
        }
        if out.len() < MIN_SAMPLES {
            return Err(DataError::TooFewSamples {
                file: file.to_string(),
                samples: out.len(),
                min: MIN_SAMPLES,
                why: "the stated minimum of a bench record".into(),
            });
        }
        Ok(out)
    }

    /// The record as CSV text (the columns of [`COLUMNS`] present, shortest round-trip numbers).
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.len() * 64);
        s.push_str("time_s,stroke_m,force_n");
        if self.gas_pressure_gauge_pa.is_some() {
            s.push_str(",gas_pressure_gauge_pa");
        }
        s.push('\n');
        for i in 0..self.len() {
            s.push_str(&format!(
                "{},{},{}",
                CsvNumber(self.time_s[i]),
                CsvNumber(self.stroke_m[i]),
                CsvNumber(self.force_n[i])
            ));
            if let Some(p) = &self.gas_pressure_gauge_pa {
                s.push_str(&format!(",{}", CsvNumber(p[i])));
            }
            s.push('\n');
        }
        s
    }
}

fn cell(file: &str, line: u64, column: &str, text: &str) -> Result<f64, DataError> {
    let t = text.trim();
    let v: f64 = match t.parse() {
        Ok(v) => v,
        Err(_) if t.is_empty() => f64::NAN,
        Err(_) => {
            return Err(DataError::NotNumeric {
                file: file.to_string(),
                line,
                column: column.to_string(),
                text: t.chars().take(40).collect(),
            });
        }
    };
    if v.is_finite() {
        Ok(v)
    } else {
        Err(DataError::NotFinite {
            file: file.to_string(),
            line,
            column: column.to_string(),
            text: t.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mapping_reads_alone_and_the_map_refuses_repeats() {
        let m: ColumnMapping = " force_n = F_meas ".parse().expect("mapping");
        assert_eq!(
            m,
            ColumnMapping {
                canonical: FORCE,
                header: "F_meas".into()
            }
        );
        for (bad, why) in [
            ("force_n", "CANONICAL=HEADER"),
            ("forces=F", "`forces` is not a column"),
            ("force_n=", "the header name is empty"),
        ] {
            let e = bad.parse::<ColumnMapping>().expect_err(bad);
            assert!(e.to_string().contains(why), "{bad}: {e}");
        }
        let parsed = |a: &str| a.parse::<ColumnMapping>().expect("mapping");
        let twice = ColumnMap::new(&[parsed("force_n=A"), parsed("force_n=B")]);
        assert!(
            twice
                .expect_err("mapped twice")
                .to_string()
                .contains("`force_n` is mapped twice")
        );
        let map = ColumnMap::new(&[parsed("force_n=A"), parsed("stroke_m=B")]).expect("map");
        assert_eq!((map.header(FORCE), map.header(STROKE)), ("A", "B"));
        assert_eq!(map.header(TIME), TIME, "unmapped: its own name");
        // One column as both time and force: the unmapped time keeps its own name.
        let e = ColumnMap::new(&[parsed("force_n=time_s")]).expect_err("one column, two signals");
        assert!(e.to_string().contains("also the column of `time_s`"), "{e}");
        // Moved out of the way, the name is free.
        ColumnMap::new(&[parsed("force_n=time_s"), parsed("time_s=t")]).expect("swapped");
    }
}
