//! `sdu sweep --out FILE.parquet`: a Parquet file (the `PAR1` magic at both ends) that the
//! parquet crate's reader reads back as the CSV of the same sweep, with the sweep's
//! identity in its metadata; `--out-format` and the extension, a contradiction refused
//! (exit 2, naming both); `sweep merge` of CSV shards writing the unsharded sweep's Parquet
//! file (cell by cell, metadata and bytes), its refusals kept for Parquet, Parquet shards
//! refused; SIGINT leaving a valid Parquet file marked interrupted, exit 130.

use super::common::*;
use parquet::basic::Repetition;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use std::collections::BTreeMap;

/// Short runs (no metric reads samples: a sweep takes none, `--sample-rate` is refused).
const FAST: &[&str] = &["--duration", "0.3"];

/// The arguments of a 6-run sweep (two frames × three stiffnesses) to `out`.
fn small(out: &str, extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = [
        "sweep",
        "--concept",
        "coilover",
        "--frame",
        "1dof,2dof",
        "--param",
        "strut.coilover.stiffness_n_per_m=30000..50000:3",
        "--no-progress",
        "--out",
        out,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(FAST.iter().chain(extra).map(|s| s.to_string()));
    v
}

/// A Parquet file read with the parquet crate: column names, every cell as the CSV would
/// write it (numbers as `f64` bits, text as text), and the key-value metadata.
struct Table {
    names: Vec<String>,
    rows: Vec<Vec<Cell>>,
    meta: BTreeMap<String, String>,
}

#[derive(Debug, PartialEq)]
enum Cell {
    Run(u64),
    Text(String),
    Number(f64),
}

fn read_parquet(path: &str) -> Table {
    let bytes = std::fs::read(path).expect("parquet file");
    assert!(bytes.len() > 8, "{path}: {} bytes", bytes.len());
    assert_eq!(&bytes[..4], b"PAR1", "{path}: the magic at the start");
    assert_eq!(
        &bytes[bytes.len() - 4..],
        b"PAR1",
        "{path}: the magic at the end"
    );
    let r = SerializedFileReader::new(std::fs::File::open(path).expect("open"))
        .expect("a Parquet file");
    let fm = r.metadata().file_metadata();
    let meta = fm
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .map(|e| (e.key.clone(), e.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    let columns = fm.schema_descr().columns();
    assert!(
        columns
            .iter()
            .all(|c| c.self_type().get_basic_info().repetition() == Repetition::REQUIRED),
        "no nullable column"
    );
    let names = columns.iter().map(|c| c.name().to_string()).collect();
    let mut rows = Vec::new();
    for rec in r.get_row_iter(None).expect("rows") {
        let row = rec
            .expect("row")
            .get_column_iter()
            .map(|(name, f)| match f {
                Field::ULong(v) => Cell::Run(*v),
                Field::Str(v) => Cell::Text(v.clone()),
                Field::Double(v) => Cell::Number(*v),
                other => panic!("{name}: unexpected cell {other:?}"),
            })
            .collect();
        rows.push(row);
    }
    Table { names, rows, meta }
}

/// The first line, the header and the rows of a sweep CSV.
fn read_csv(path: &str) -> (String, Vec<String>, Vec<Vec<String>>) {
    crate::common::read_sweep_csv(path)
}

#[test]
fn out_parquet_writes_the_table_of_the_csv_with_the_sweep_in_its_metadata() {
    let d = TempDir::new("parquet-eq");
    let (csv_out, pq_out) = (d.path("s.csv"), d.path("s.parquet"));
    sdu(&small(&csv_out, &[])).expect_code(0);
    let r = sdu(&small(&pq_out, &["--format", "json"]));
    r.expect_code(0);
    assert_eq!(r.json()["out_format"], "parquet");
    let t = read_parquet(&pq_out);
    let (first, header, rows) = read_csv(&csv_out);
    assert_eq!(t.names, header, "the CSV's columns, in its order");
    assert_eq!(t.rows.len(), 6);
    assert_eq!(t.rows.len(), rows.len());
    for (p, c) in t.rows.iter().zip(&rows) {
        for ((cell, text), name) in p.iter().zip(c).zip(&header) {
            match cell {
                Cell::Run(v) => assert_eq!(v.to_string(), *text, "{name}"),
                Cell::Text(v) => assert_eq!(v, text, "{name}"),
                // The CSV's empty cell is NaN or ±∞; any other is the shortest text that
                // reads back to the same f64.
                Cell::Number(v) if text.is_empty() => assert!(!v.is_finite(), "{name}: {v}"),
                Cell::Number(v) => {
                    let w: f64 = text.parse().expect("number");
                    assert_eq!(v.to_bits(), w.to_bits(), "{name}: {v} vs {text}");
                }
            }
        }
    }
    let m = |k: &str| t.meta.get(&format!("sdu-sweep.{k}")).map(String::as_str);
    assert_eq!(m("header"), Some(first.as_str()), "the CSV's first line");
    assert!(
        first.ends_with(" shard=1/1 runs=0..6 total=6 state=complete"),
        "{first}"
    );
    let sweep = first
        .split(" sweep=")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .expect("sweep=");
    assert_eq!(m("sweep"), Some(sweep), "the same sweep as the CSV's");
    assert_eq!(m("format"), Some("1"));
    assert_eq!(m("shard"), Some("1/1"));
    assert_eq!(m("runs"), Some("0..6"));
    assert_eq!(m("total"), Some("6"));
    assert_eq!(m("state"), Some("complete"));
    assert_eq!(m("done"), Some("0..6"));
    let config = m("config").expect("the configuration hash");
    assert!(config.len() == 16 && config.bytes().all(|b| b.is_ascii_hexdigit()));
    assert!(
        first.contains(&format!(" config={config} ")),
        "the CSV's first line carries the configuration hash: {first}"
    );
    // Another configuration: another hash (and another sweep).
    let other = d.path("k.parquet");
    let mut args = small(&other, &["--shard", "2/3"]);
    args.extend(["--set".into(), "unit.sprung_mass_kg=180".into()]);
    sdu(&args).expect_code(0);
    let o = read_parquet(&other);
    let om = |k: &str| o.meta.get(&format!("sdu-sweep.{k}")).map(String::as_str);
    assert_ne!(om("config"), Some(config));
    assert_ne!(om("sweep"), Some(sweep));
    assert_eq!(om("shard"), Some("2/3"));
    assert_eq!(om("runs"), Some("2..4"));
    assert_eq!(o.rows.len(), 2);
    assert_eq!(o.rows[0][0], Cell::Run(2));
}

#[test]
fn out_format_names_the_format_of_a_name_without_one_and_a_contradiction_is_refused() {
    let d = TempDir::new("parquet-flag");
    let dat = d.path("s.dat");
    sdu(&small(&dat, &["--out-format", "parquet"])).expect_code(0);
    assert_eq!(read_parquet(&dat).rows.len(), 6);
    // CSV stays the default for any other name.
    let txt = d.path("s.txt");
    sdu(&small(&txt, &[])).expect_code(0);
    let text = std::fs::read_to_string(&txt).expect("csv");
    assert!(text.starts_with("# sdu-sweep format=1 "), "{text}");
    // The flag and the extension must agree: refused before any run, nothing written.
    let pq = d.path("x.parquet");
    bad_input(
        &small(&pq, &["--out-format", "csv"]),
        &["--out-format csv", &format!("--out {pq}"), "contradicts"],
    );
    let csv = d.path("x.csv");
    bad_input(
        &small(&csv, &["--out-format", "parquet"]),
        &[
            "--out-format parquet",
            &format!("--out {csv}"),
            "contradicts",
        ],
    );
    bad_input(
        &small(&d.path("y.csv"), &["--out-format", "feather"]),
        &["--out-format", "feather"],
    );
    let mut left: Vec<String> = std::fs::read_dir(&d.0)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["s.dat", "s.txt"]);
}

/// The arguments of a 36-run sweep (two concepts × two frames × nine coil-overs) to `out`:
/// the oleo's pressure metrics are empty CSV cells (NaN) for the coil-over.
fn mixed(out: &str, extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = [
        "sweep",
        "--concept",
        "coilover,oleo",
        "--form",
        "thesis",
        "--frame",
        "1dof,2dof",
        "--param",
        "strut.coilover.stiffness_n_per_m=20000..60000:3",
        "--param",
        "strut.coilover.damping_n_s_per_m=500,1500,3000",
        "--no-progress",
        "--out",
        out,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(FAST.iter().chain(extra).map(|s| s.to_string()));
    v
}

/// Shards `1/n` … `n/n` of [`mixed`] as CSV, `stem1.csv` …
fn mixed_shards(d: &TempDir, stem: &str, n: usize, extra: &[&str]) -> Vec<String> {
    (1..=n)
        .map(|i| {
            let p = d.path(&format!("{stem}{i}.csv"));
            let shard = format!("{i}/{n}");
            let mut a = extra.to_vec();
            a.extend(["--shard", shard.as_str()]);
            sdu(&mixed(&p, &a)).expect_code(0);
            p
        })
        .collect()
}

/// Cell by cell (numbers to the bit: NaN only where NaN), the same columns, the same
/// metadata.
fn assert_same_table(got: &Table, want: &Table) {
    assert_eq!(got.names, want.names, "the columns, in order");
    assert_eq!(got.rows.len(), want.rows.len(), "the rows");
    let mut nan = 0;
    for (k, (g, w)) in got.rows.iter().zip(&want.rows).enumerate() {
        assert_eq!(g.len(), w.len(), "row {k}");
        for ((a, b), name) in g.iter().zip(w).zip(&want.names) {
            match (a, b) {
                (Cell::Number(x), Cell::Number(y)) => {
                    nan += usize::from(y.is_nan());
                    assert_eq!(x.to_bits(), y.to_bits(), "row {k} {name}: {x} vs {y}");
                }
                _ => assert_eq!(a, b, "row {k} {name}"),
            }
        }
    }
    assert!(nan > 0, "the sweep has empty cells (NaN) to carry");
    assert_eq!(got.meta, want.meta, "the key-value metadata");
}

#[test]
fn four_csv_shards_merge_to_the_parquet_file_of_the_unsharded_sweep() {
    let d = TempDir::new("parquet-merge-eq");
    let all = d.path("all.parquet");
    sdu(&mixed(&all, &[])).expect_code(0);
    let parts = mixed_shards(&d, "part", 4, &[]);
    let merged = d.path("merged.parquet");
    sdu(&[
        "sweep", "merge", &parts[2], &parts[0], &parts[3], &parts[1], "--out", &merged,
    ])
    .expect_code(0)
    .stdout_has(&["merged 4 file(s): runs 0..=35 of sweep ", "merged.parquet"]);
    let want = read_parquet(&all);
    assert_eq!(want.rows.len(), 36);
    assert_same_table(&read_parquet(&merged), &want);
    // The writer is deterministic (no time, no path in the file): the same bytes.
    let bytes = std::fs::read(&all).expect("all");
    assert!(
        std::fs::read(&merged).expect("merged") == bytes,
        "the merged Parquet file equals the unsharded sweep's byte for byte"
    );
    // --out-format parquet for a name without the extension: the same file.
    let dat = d.path("merged.dat");
    let mut a = vec!["sweep", "merge"];
    a.extend(parts.iter().map(String::as_str));
    a.extend(["--out", &dat, "--out-format", "parquet"]);
    sdu(&a).expect_code(0);
    assert!(std::fs::read(&dat).expect("dat") == bytes);
    // A contradiction is refused as `sdu sweep` refuses it.
    let x = d.path("x.csv");
    let mut a = vec!["sweep", "merge"];
    a.extend(parts.iter().map(String::as_str));
    a.extend(["--out", &x, "--out-format", "parquet"]);
    bad_input(
        &a,
        &["--out-format parquet", &format!("--out {x}"), "contradicts"],
    );
    assert!(!std::path::Path::new(&x).exists());
}

#[test]
fn a_sil_sweep_over_a_choice_key_merges_to_its_parquet_file() {
    // The choice key is a category (text), as the sweep writes it.
    let d = TempDir::new("parquet-merge-sil");
    let args = |out: &str, extra: &[&str]| {
        let mut v: Vec<String> = [
            "sweep",
            "--scenario",
            "bump",
            "--param",
            "control.damping.law=passive,on-off-skyhook",
            "--no-progress",
            "--out",
            out,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let all = d.path("all.parquet");
    sdu(&args(&all, &[])).expect_code(0);
    let parts: Vec<String> = (1..=2)
        .map(|i| {
            let p = d.path(&format!("sil{i}.csv"));
            sdu(&args(&p, &["--shard", &format!("{i}/2")])).expect_code(0);
            p
        })
        .collect();
    let merged = d.path("merged.parquet");
    sdu(&["sweep", "merge", &parts[1], &parts[0], "--out", &merged]).expect_code(0);
    let (got, want) = (read_parquet(&merged), read_parquet(&all));
    let law = want
        .names
        .iter()
        .position(|n| n == "control.damping.law")
        .expect("the choice key's column");
    assert_eq!(want.rows[1][law], Cell::Text("on-off-skyhook".into()));
    assert_eq!(got.names, want.names);
    assert_eq!(got.meta, want.meta);
    assert!(
        std::fs::read(&merged).expect("merged") == std::fs::read(&all).expect("all"),
        "the merged SIL sweep equals the unsharded Parquet file byte for byte"
    );
}

#[test]
fn a_merge_to_parquet_keeps_the_refusals_and_writes_nothing_then() {
    let d = TempDir::new("parquet-merge-refuse");
    let p = mixed_shards(&d, "part", 4, &[]);
    let out = d.path("out.parquet");
    // What --out held before is kept (the merge writes a temporary file, renamed at the end).
    std::fs::write(&out, "kept").expect("old out");
    let merge = |files: &[&str], needles: &[&str]| {
        let mut a = vec!["sweep", "merge"];
        a.extend_from_slice(files);
        a.extend(["--out", out.as_str()]);
        bad_input(&a, needles);
        assert_eq!(std::fs::read_to_string(&out).expect("out"), "kept");
    };
    merge(
        &[&p[0], &p[1], &p[3]],
        &[
            "runs 18..=26 of the sweep's 36 are in none of the files",
            "shard 3/4",
        ],
    );
    let other = d.path("other.csv");
    sdu(&mixed(
        &other,
        &["--shard", "3/4", "--set", "unit.sprung_mass_kg=180"],
    ))
    .expect_code(0);
    merge(
        &[&p[0], &p[1], &other, &p[3]],
        &[&format!("{other} is from another sweep than")],
    );
    merge(&[&p[0], &p[1], &p[1], &p[2], &p[3]], &["are in both"]);
    // An interrupted shard (its first line says so, its last rows not there).
    let text3 = std::fs::read_to_string(&p[2]).expect("part 3");
    let (first3, rest3) = text3.split_once('\n').expect("first line");
    let kept: Vec<&str> = rest3.lines().take(4).collect();
    let cut = d.file_arg(
        "cut.csv",
        &format!(
            "{}\n{}\n",
            first3.replace("state=complete", "state=interrupted done=18..21"),
            kept.join("\n")
        ),
    );
    merge(
        &[&p[0], &p[1], &cut, &p[3]],
        &[
            "cut.csv: shard 3/4 was interrupted",
            "runs 21..=26 were not run",
        ],
    );
    // Truncated at a row boundary: refused after rows were written, still nothing kept.
    let text = std::fs::read_to_string(&p[3]).expect("part 4");
    let last = text.trim_end().rfind('\n').expect("two lines") + 1;
    let short = d.file_arg("short.csv", &text[..last]);
    merge(
        &[&p[0], &p[1], &p[2], &short],
        &["short.csv: the file ends after run 34", "run 35 is missing"],
    );
    // A cell that is not a number where the column is one: named with its file, line and
    // column (a CSV merge copies cells as they are).
    let lines: Vec<&str> = text.lines().collect();
    let header: Vec<&str> = lines[1].split(',').collect();
    let k = header
        .iter()
        .position(|c| *c == "peak_body_acceleration_m_s2")
        .expect("a metric");
    let mut cells: Vec<&str> = lines[3].split(',').collect();
    cells[k] = "fast";
    let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    edited[3] = cells.join(",");
    let bad = d.file_arg("bad.csv", &(edited.join("\n") + "\n"));
    merge(
        &[&p[0], &p[1], &p[2], &bad],
        &["bad.csv:4: column `peak_body_acceleration_m_s2`: `fast` is not a number"],
    );
    // Shards whose first line has no `config=` (an older sdu): CSV only.
    let old: Vec<String> = p
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let t = std::fs::read_to_string(f).expect("shard");
            let (first, rest) = t.split_once('\n').expect("first line");
            let first: Vec<&str> = first
                .split(' ')
                .filter(|w| !w.starts_with("config="))
                .collect();
            d.file_arg(
                &format!("old{i}.csv"),
                &format!("{}\n{rest}", first.join(" ")),
            )
        })
        .collect();
    let old_args: Vec<&str> = old.iter().map(String::as_str).collect();
    merge(
        &old_args,
        &[
            "old0.csv:1: the first line has no `config=`",
            "--out FILE.csv",
        ],
    );
    let old_csv = d.path("old.csv");
    let mut a = vec!["sweep", "merge"];
    a.extend(old_args.iter().copied());
    a.extend(["--out", &old_csv]);
    sdu(&a).expect_code(0);
    // A Parquet shard is refused, whatever the output.
    let pq = d.path("s.parquet");
    sdu(&small(&pq, &[])).expect_code(0);
    merge(&[&pq], &[&pq, "is a Parquet file", "CSV shards"]);
    bad_input(
        &["sweep", "merge", &pq, "--out", &d.path("m.csv")],
        &[&pq, "is a Parquet file", "CSV shards"],
    );
    assert!(!d.0.join("m.csv").exists());
    let left: Vec<String> = std::fs::read_dir(&d.0)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

#[test]
fn sigint_leaves_a_valid_parquet_file_marked_interrupted_and_exits_130() {
    let d = TempDir::new("parquet-sigint");
    let out = d.path("s.parquet");
    let res = crate::sweep::interrupted_sweep(&d, "s.parquet", 180);
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted (SIGINT/SIGTERM): runs 0..=")
            && stderr.contains("sdu-sweep.state=interrupted"),
        "{stderr}"
    );
    let left: Vec<String> = std::fs::read_dir(&d.0)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["s.parquet"], "no temporary file left");
    let t = read_parquet(&out);
    let m = |k: &str| t.meta.get(&format!("sdu-sweep.{k}")).map(String::as_str);
    assert_eq!(m("state"), Some("interrupted"));
    let n = t.rows.len();
    assert_eq!(m("done"), Some(format!("0..{n}").as_str()));
    assert_eq!(m("runs"), Some("0..5000000"));
    let header = m("header").expect("header");
    assert!(
        header.ends_with(&format!(
            " shard=1/1 runs=0..5000000 total=5000000 state=interrupted done=0..{n}"
        )),
        "{header}"
    );
    // At least the row group seen on disk, far from all; every row, in order.
    assert!(
        (sdu_columnar::ROW_GROUP_ROWS..5_000_000).contains(&n),
        "{n}"
    );
    for (k, r) in t.rows.iter().enumerate() {
        assert_eq!(r[0], Cell::Run(k as u64));
        assert_eq!(r[6], Cell::Text("ok".into()));
    }
    assert!(
        stderr.contains(&format!("runs {n}..=4999999 not run")),
        "{stderr}"
    );
}
