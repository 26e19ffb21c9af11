//! `sdu sweep --out FILE.parquet`: a Parquet file (the `PAR1` magic at both ends) that the
//! parquet crate's reader reads back as the CSV of the same sweep, with the sweep's
//! identity in its metadata; `--out-format` and the extension, a contradiction refused
//! (exit 2, naming both); `sweep merge` refusing Parquet; SIGINT leaving a valid Parquet
//! file marked interrupted, exit 130.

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
    let text = std::fs::read_to_string(path).expect("csv");
    let (first, body) = text.split_once('\n').expect("first line");
    let mut r = csv::Reader::from_reader(body.as_bytes());
    let header = r
        .headers()
        .expect("header")
        .iter()
        .map(str::to_string)
        .collect();
    let rows = r
        .records()
        .map(|rec| rec.expect("row").iter().map(str::to_string).collect())
        .collect();
    (first.to_string(), header, rows)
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

#[test]
fn merge_takes_csv_shards_only() {
    let d = TempDir::new("parquet-merge");
    let pq = d.path("s.parquet");
    sdu(&small(&pq, &[])).expect_code(0);
    bad_input(
        &["sweep", "merge", &pq, "--out", &d.path("m.csv")],
        &[&pq, "is a Parquet file", "CSV shards"],
    );
    let csv = d.path("s.csv");
    sdu(&small(&csv, &[])).expect_code(0);
    bad_input(
        &["sweep", "merge", &csv, "--out", &d.path("m.parquet")],
        &["--out", "m.parquet", "writes CSV"],
    );
    assert!(!d.0.join("m.csv").exists() && !d.0.join("m.parquet").exists());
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
