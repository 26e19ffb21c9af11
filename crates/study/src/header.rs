//! The identity of a sweep file: the sweep's hash ([`SweepId`]) and the `# sdu-sweep` first
//! line of every sweep CSV ([`ShardHeader`]), which says which shard of which sweep the file
//! holds and whether it is complete — what the merge checks before it reads a row.

use crate::Shard;
use std::ops::Range;

/// mistakes, not against forgery).
/// The identity of a sweep: the 64-bit FNV-1a hash of a text that describes everything
/// that determines its runs (see [`crate::Plan::describe`]; the caller appends the run options,
/// the configuration and the program version). Shown as 16 hex digits. Two shards with the
/// same id come from the same sweep; FNV-1a is not a cryptographic hash (it guards against
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SweepId(pub u64);

impl SweepId {
    /// The id of the sweep `description` describes.
    pub fn of(description: &str) -> Self {
        // FNV-1a, 64 bit: offset basis and prime of the FNV specification (IETF
        // draft-eastlake-fnv).
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for &b in description.as_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        SweepId(h)
    }
}

impl std::fmt::Display for SweepId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:016x}", self.0)
    }
}

/// Whether a sweep file holds all its runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Completion {
    /// Every run of the file's range is in it.
    Complete,
    /// The sweep was interrupted (SIGINT/SIGTERM): the file holds the runs from its
    /// range's start up to `next` (exclusive).
    Interrupted {
        /// The first run that is not in the file.
        next: u64,
    },
}

/// The first line of every sweep CSV, a `#` comment that identifies the file:
///
/// ```text
/// # sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 config=52c7d1e07a9f3b04 shard=2/3 runs=33..66 total=100 state=complete
/// # sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 config=52c7d1e07a9f3b04 shard=2/3 runs=33..66 total=100 state=interrupted done=33..51
/// ```
///
/// `config=` is the configuration's hash (the `sdu-sweep.config` of a Parquet sweep file),
/// so that a merge of CSV shards can write the Parquet file of the unsharded sweep; a
/// first line without it (files written before it was added) still reads, and merges to
/// CSV. `runs=A..B` are the run indices A to B − 1 (a half-open range, as the shard's slice of
/// `total`); `done=A..C` (interrupted files only) the ones the file holds. The column
/// header follows on line 2. An unsharded sweep is `shard=1/1 runs=0..total`, and so is a
/// merge, so that the two are byte-identical.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShardHeader {
    /// The sweep.
    pub sweep: SweepId,
    /// The configuration's hash ([`SweepId::of`] its text); none in the first line of a
    /// file written before the line carried it.
    pub config: Option<SweepId>,
    /// Which slice.
    pub shard: Shard,
    /// Its runs (`shard.range(total)`).
    pub runs: Range<u64>,
    /// Runs of the whole sweep.
    pub total: u64,
    /// Whether the file holds all of `runs`.
    pub completion: Completion,
}

/// The start of a sweep CSV's first line.
pub const HEADER_TAG: &str = "# sdu-sweep";

/// The version of the sweep CSV layout [`ShardHeader`] writes and reads.
pub const FORMAT: u32 = 1;

/// `run A` or `runs A..=B` for messages (`no runs` when empty).
pub fn runs_text(r: &Range<u64>) -> String {
    if r.is_empty() {
        "no runs".into()
    } else if r.end - r.start == 1 {
        format!("run {}", r.start)
    } else {
        format!("runs {}..={}", r.start, r.end - 1)
    }
}

/// [`runs_text`] with a verb in its number: `run 5 is`, `runs 3..=5 are`.
pub(crate) fn runs_verb(r: &Range<u64>, one: &str, many: &str) -> String {
    let verb = if r.end - r.start == 1 { one } else { many };
    format!("{} {verb}", runs_text(r))
}

impl ShardHeader {
    /// The header of shard `shard` of a sweep of `total` runs, complete, without a
    /// configuration hash (set [`Self::config`]).
    pub fn new(sweep: SweepId, shard: Shard, total: u64) -> Self {
        Self {
            sweep,
            config: None,
            shard,
            runs: shard.range(total),
            total,
            completion: Completion::Complete,
        }
    }

    /// The runs the file holds.
    pub fn held(&self) -> Range<u64> {
        match self.completion {
            Completion::Complete => self.runs.clone(),
            Completion::Interrupted { next } => self.runs.start..next,
        }
    }

    /// The line, with its line end.
    pub fn line(&self) -> String {
        let state = match self.completion {
            Completion::Complete => "state=complete".to_string(),
            Completion::Interrupted { next } => {
                format!("state=interrupted done={}..{next}", self.runs.start)
            }
        };
        let config = self
            .config
            .map(|c| format!(" config={c}"))
            .unwrap_or_default();
        format!(
            "{HEADER_TAG} format={FORMAT} sweep={}{config} shard={}/{} runs={}..{} total={} {state}\n",
            self.sweep,
            self.shard.index + 1,
            self.shard.count,
            self.runs.start,
            self.runs.end,
            self.total
        )
    }

    /// Parse a first line (without its line end); the error says what is wrong.
    pub fn parse(line: &str) -> Result<Self, String> {
        let not_ours = || {
            format!(
                "not a sweep CSV of sdu: the first line must be `{HEADER_TAG} format={FORMAT} …` \
                 (sdu sweep writes it)"
            )
        };
        let Some(rest) = line.strip_prefix(HEADER_TAG) else {
            return Err(not_ours());
        };
        let mut fields = std::collections::BTreeMap::new();
        for kv in rest.split_ascii_whitespace() {
            let Some((k, v)) = kv.split_once('=') else {
                return Err(format!("`{kv}` in the first line is not KEY=VALUE"));
            };
            if fields.insert(k, v).is_some() {
                return Err(format!("`{k}` twice in the first line"));
            }
        }
        let get = |k: &str| {
            fields
                .get(k)
                .copied()
                .ok_or_else(|| format!("the first line has no `{k}=`"))
        };
        let number = |k: &str| -> Result<u64, String> {
            let v = get(k)?;
            v.parse()
                .map_err(|_| format!("`{k}={v}` in the first line is not a whole number"))
        };
        let range = |k: &str| -> Result<Range<u64>, String> {
            let v = get(k)?;
            let bad = || format!("`{k}={v}` in the first line is not a range A..B");
            let (a, b) = v.split_once("..").ok_or_else(bad)?;
            let (a, b): (u64, u64) = (a.parse().map_err(|_| bad())?, b.parse().map_err(|_| bad())?);
            if b < a {
                return Err(bad());
            }
            Ok(a..b)
        };
        let format = number("format")?;
        if format != u64::from(FORMAT) {
            return Err(format!(
                "sweep CSV format {format}; this sdu reads format {FORMAT}"
            ));
        }
        let hash = |k: &str, text: &str| match u64::from_str_radix(text, 16) {
            Ok(v) if text.len() == 16 => Ok(SweepId(v)),
            _ => Err(format!("`{k}={text}` is not 16 hex digits")),
        };
        let sweep = hash("sweep", get("sweep")?)?;
        let config = match fields.get("config") {
            Some(text) => Some(hash("config", text)?),
            None => None,
        };
        let shard = Shard::parse(get("shard")?).map_err(|e| format!("in the first line: {e}"))?;
        let runs = range("runs")?;
        let total = number("total")?;
        if shard.range(total) != runs {
            return Err(format!(
                "`runs={}..{}` is not shard {}/{} of {total} runs ({}..{})",
                runs.start,
                runs.end,
                shard.index + 1,
                shard.count,
                shard.range(total).start,
                shard.range(total).end
            ));
        }
        let completion = match get("state")? {
            "complete" => Completion::Complete,
            "interrupted" => {
                let done = range("done")?;
                if done.start != runs.start || done.end > runs.end {
                    return Err(format!(
                        "`done={}..{}` is not a part of runs {}..{} from its start",
                        done.start, done.end, runs.start, runs.end
                    ));
                }
                Completion::Interrupted { next: done.end }
            }
            other => {
                return Err(format!(
                    "`state={other}` in the first line; expected complete or interrupted"
                ));
            }
        };
        Ok(Self {
            sweep,
            config,
            shard,
            runs,
            total,
            completion,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::merge::tests::merge_texts;
    use crate::*;

    #[test]
    fn sweep_ids_are_fnv1a_of_the_description() {
        // Test vectors of the FNV specification (FNV-1a, 64 bit).
        assert_eq!(SweepId::of("").0, 0xcbf2_9ce4_8422_2325);
        assert_eq!(SweepId::of("a").0, 0xaf63_dc4c_8601_ec8c);
        assert_eq!(SweepId::of("foobar").0, 0x8594_4171_f739_67e8);
        assert_eq!(SweepId(0xab).to_string(), "00000000000000ab");
        // Everything in the plan changes the description.
        let plan = Plan {
            categories: vec![Category {
                name: "concept".into(),
                values: vec!["oleo".into()],
            }],
            params: vec![parse_param("x=0..1:3").expect("x")],
            sampling: Sampling::Random { runs: 5, seed: 1 },
        };
        let mut variants = vec![plan.clone()];
        let mut p = plan.clone();
        p.sampling = Sampling::Random { runs: 5, seed: 2 };
        variants.push(p);
        let mut p = plan.clone();
        p.sampling = Sampling::Random { runs: 6, seed: 1 };
        variants.push(p);
        let mut p = plan.clone();
        p.sampling = Sampling::Grid;
        variants.push(p);
        let mut p = plan.clone();
        p.params[0] = parse_param("x=0..1.0000000001:3").expect("x");
        variants.push(p);
        let mut p = plan.clone();
        p.params[0] = parse_param("y=0..1:3").expect("y");
        variants.push(p);
        let mut p = plan.clone();
        p.categories[0].values[0] = "coilover".into();
        variants.push(p);
        let ids: Vec<SweepId> = variants
            .iter()
            .map(|p| SweepId::of(&p.describe()))
            .collect();
        for (i, a) in ids.iter().enumerate() {
            for b in &ids[i + 1..] {
                assert_ne!(a, b, "{variants:#?}");
            }
        }
        assert_eq!(ids[0], SweepId::of(&plan.clone().describe()));
    }

    #[test]
    fn shard_headers_read_back_and_bad_ones_are_named() {
        let h = ShardHeader::new(
            SweepId(0x9f3a_0c1d_2e4b_5a67),
            Shard { index: 1, count: 3 },
            100,
        );
        assert_eq!(h.runs, 33..66);
        assert_eq!(
            h.line(),
            "# sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 shard=2/3 runs=33..66 total=100 state=complete\n"
        );
        assert_eq!(ShardHeader::parse(h.line().trim_end()), Ok(h.clone()));
        let cut = ShardHeader {
            completion: Completion::Interrupted { next: 51 },
            ..h
        };
        assert!(cut.line().ends_with(" state=interrupted done=33..51\n"));
        assert_eq!(ShardHeader::parse(cut.line().trim_end()), Ok(cut.clone()));
        assert_eq!(cut.held(), 33..51);
        let line =
            |tail: &str| format!("# sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 shard=2/3 {tail}");
        for (text, why) in [
            ("run,x".to_string(), "not a sweep CSV of sdu"),
            (line("runs=33..66 total=100"), "no `state=`"),
            (
                line("runs=33..67 total=100 state=complete"),
                "is not shard 2/3 of 100 runs (33..66)",
            ),
            (line("runs=33..66 total=100 state=done"), "`state=done`"),
            (
                line("runs=33..66 total=100 state=interrupted done=0..5"),
                "not a part of",
            ),
            (line("runs=33..66 total=x state=complete"), "`total=x`"),
            (line("runs=66..33 total=100 state=complete"), "not a range"),
            (
                "# sdu-sweep format=2 sweep=9f3a0c1d2e4b5a67".to_string(),
                "format 2; this sdu reads format 1",
            ),
            (
                "# sdu-sweep format=1 sweep=9f3a shard=1/1 runs=0..1 total=1 state=complete"
                    .to_string(),
                "not 16 hex digits",
            ),
        ] {
            let e = ShardHeader::parse(&text).expect_err(&text);
            assert!(e.contains(why), "{text}: {e}");
        }
    }

    #[test]
    fn the_configuration_hash_follows_the_sweep_id_and_may_be_absent() {
        let h = ShardHeader {
            config: Some(SweepId(0x52c7_d1e0_7a9f_3b04)),
            ..ShardHeader::new(SweepId(0x9f3a_0c1d_2e4b_5a67), Shard::ALL, 4)
        };
        assert_eq!(
            h.line(),
            "# sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 config=52c7d1e07a9f3b04 shard=1/1 \
             runs=0..4 total=4 state=complete\n"
        );
        assert_eq!(ShardHeader::parse(h.line().trim_end()), Ok(h.clone()));
        // A first line without it (files written before it was added) reads.
        let old = "# sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 shard=1/1 runs=0..4 total=4 \
                   state=complete";
        let o = ShardHeader::parse(old).expect("old");
        assert_eq!(o.config, None);
        assert_eq!(o.line().trim_end(), old);
        let e = ShardHeader::parse(&old.replace("shard=", "config=12 shard=")).expect_err("hex");
        assert!(e.contains("`config=12` is not 16 hex digits"), "{e}");
        // Shards of one sweep id with other configuration hashes are not merged.
        let with = |c: Option<u64>, i: u64| {
            let h = ShardHeader {
                config: c.map(SweepId),
                ..ShardHeader::new(SweepId(7), Shard { index: i, count: 2 }, 4)
            };
            let mut f = h.line() + "run,x\n";
            for r in h.runs {
                f.push_str(&format!("{r},v{r}\n"));
            }
            f
        };
        let (a, b) = (with(Some(1), 0), with(Some(2), 1));
        let e = merge_texts(&[("a", &a), ("b", &b)]).expect_err("config");
        assert!(
            e.to_string().starts_with(
                "b is from another sweep than a (sweep 0000000000000007 of 4 runs, config \
                 0000000000000002, not 0000000000000007 of 4, config 0000000000000001)"
            ),
            "{e}"
        );
        let e = merge_texts(&[("a", &a), ("b", &with(None, 1))]).expect_err("none");
        assert!(e.to_string().contains("runs, no config, not"), "{e}");
        let merged = merge_texts(&[("b", &with(Some(1), 1)), ("a", &a)]).expect("merge");
        assert!(
            merged.starts_with(
                "# sdu-sweep format=1 sweep=0000000000000007 config=0000000000000001 shard=1/1 "
            ),
            "{merged}"
        );
    }
}
