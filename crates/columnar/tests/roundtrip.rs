//! A table written by `ParquetSweepWriter`, read back with the parquet crate's own reader
//! (file metadata, schema, rows): column names, order, physical and logical types, every
//! value (NaN and ±∞ as written, nothing null), the row groups, the key-value metadata.

use parquet::basic::{ConvertedType, LogicalType, Repetition, Type as Physical};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use sdu_columnar::{ColumnarError, Columns, ParquetSweepWriter, ROW_GROUP_ROWS};
use std::fs::File;

fn columns() -> Columns {
    Columns {
        categories: vec!["concept".into(), "road".into()],
        params: vec!["strut.coilover.stiffness_n_per_m".into()],
        metrics: vec!["peak_body_acceleration_m_s2".into(), "max_stroke_m".into()],
    }
}

/// The row of run `i`: what the test writes and expects back.
fn row(i: u64) -> (Vec<&'static str>, Vec<f64>, String, Vec<f64>) {
    let concept = ["coilover", "oleo", "air, \"spring\"\nnew line"][(i % 3) as usize];
    let road = if i.is_multiple_of(2) {
        "bump"
    } else {
        "iso8608:B:7"
    };
    let k = 20000.0 + i as f64 * 0.1;
    let (status, metrics) = match i % 5 {
        // A failed run: every metric NaN.
        4 => (format!("error: run {i} failed"), vec![f64::NAN, f64::NAN]),
        3 => ("ok".to_string(), vec![f64::INFINITY, -0.0]),
        2 => ("ok".to_string(), vec![f64::NEG_INFINITY, 1e-300]),
        _ => (
            "ok".to_string(),
            vec![1.0 / (i as f64 + 3.0), f64::MIN_POSITIVE],
        ),
    };
    (vec![concept, road], vec![k], status, metrics)
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn write(path: &std::path::Path, n: u64, metadata: &[(String, String)]) {
    let mut w = ParquetSweepWriter::create(path, &columns()).expect("create");
    for i in 0..n {
        let (c, p, s, m) = row(i);
        w.write_row(i, &c, &p, &s, &m).expect("write_row");
    }
    assert_eq!(w.rows(), n);
    w.finish(metadata).expect("finish");
}

#[test]
fn a_table_reads_back_with_its_types_values_and_metadata() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("t.parquet");
    // More rows than one row group, and a partial last one.
    let n = ROW_GROUP_ROWS as u64 + 4113;
    let meta = vec![
        ("sdu-sweep.state".to_string(), "interrupted".to_string()),
        ("sdu-sweep.done".to_string(), format!("0..{n}")),
    ];
    write(&path, n, &meta);

    let bytes = std::fs::read(&path).expect("read");
    assert_eq!(&bytes[..4], b"PAR1");
    assert_eq!(&bytes[bytes.len() - 4..], b"PAR1");

    let r = SerializedFileReader::new(File::open(&path).expect("open")).expect("a Parquet file");
    let md = r.metadata();
    assert_eq!(md.file_metadata().num_rows(), n as i64);
    assert_eq!(
        md.num_row_groups(),
        2,
        "row groups of {ROW_GROUP_ROWS} rows"
    );
    assert_eq!(md.row_group(0).num_rows(), ROW_GROUP_ROWS as i64);
    let kv = md
        .file_metadata()
        .key_value_metadata()
        .expect("key-value metadata");
    let get = |k: &str| kv.iter().find(|e| e.key == k).and_then(|e| e.value.clone());
    assert_eq!(get("sdu-sweep.state").as_deref(), Some("interrupted"));
    assert_eq!(get("sdu-sweep.done"), Some(format!("0..{n}")));
    assert_eq!(kv.len(), 2, "the given metadata, nothing else");

    let schema = md.file_metadata().schema_descr();
    let names: Vec<&str> = schema.columns().iter().map(|c| c.name()).collect();
    assert_eq!(names, columns().names());
    assert_eq!(
        names,
        [
            "run",
            "concept",
            "road",
            "strut.coilover.stiffness_n_per_m",
            "status",
            "peak_body_acceleration_m_s2",
            "max_stroke_m"
        ]
    );
    let types: Vec<(Physical, Option<LogicalType>, ConvertedType)> = schema
        .columns()
        .iter()
        .map(|c| {
            (
                c.physical_type(),
                c.logical_type_ref().cloned(),
                c.converted_type(),
            )
        })
        .collect();
    let run = (
        Physical::INT64,
        Some(LogicalType::integer(64, false)),
        ConvertedType::UINT_64,
    );
    let text = (
        Physical::BYTE_ARRAY,
        Some(LogicalType::String),
        ConvertedType::UTF8,
    );
    let number = (Physical::DOUBLE, None, ConvertedType::NONE);
    assert_eq!(
        types,
        [
            run,
            text.clone(),
            text.clone(),
            number.clone(),
            text,
            number.clone(),
            number
        ]
    );
    assert!(
        schema
            .columns()
            .iter()
            .all(|c| c.self_type().get_basic_info().repetition() == Repetition::REQUIRED),
        "no column nullable"
    );

    let mut next = 0u64;
    for rec in r.get_row_iter(None).expect("rows") {
        let rec = rec.expect("row");
        let cells: Vec<&Field> = rec.get_column_iter().map(|(_, f)| f).collect();
        let (c, p, s, m) = row(next);
        let number = |f: &Field| match f {
            Field::Double(v) => *v,
            other => panic!("run {next}: {other:?} is not a DOUBLE"),
        };
        assert_eq!(cells[0], &Field::ULong(next));
        assert_eq!(cells[1], &Field::Str(c[0].to_string()));
        assert_eq!(cells[2], &Field::Str(c[1].to_string()));
        assert!(same(number(cells[3]), p[0]), "run {next}: {:?}", cells[3]);
        assert_eq!(cells[4], &Field::Str(s));
        assert!(
            same(number(cells[5]), m[0]),
            "run {next}: {:?} {}",
            cells[5],
            m[0]
        );
        assert!(
            same(number(cells[6]), m[1]),
            "run {next}: {:?} {}",
            cells[6],
            m[1]
        );
        next += 1;
    }
    assert_eq!(next, n, "every row, in order");
}

#[test]
fn a_run_index_keeps_all_its_64_bits() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("big.parquet");
    let mut w = ParquetSweepWriter::create(&path, &columns()).expect("create");
    for run in [u64::MAX, 1 << 63, 0] {
        w.write_row(run, &["a", "b"], &[1.0], "ok", &[1.0, 2.0])
            .expect("write_row");
    }
    w.finish(&[]).expect("finish");
    let r = SerializedFileReader::new(File::open(&path).expect("open")).expect("a Parquet file");
    let runs: Vec<Field> = r
        .get_row_iter(None)
        .expect("rows")
        .map(|rec| {
            rec.expect("row")
                .get_column_iter()
                .next()
                .expect("run")
                .1
                .clone()
        })
        .collect();
    assert_eq!(
        runs,
        [
            Field::ULong(u64::MAX),
            Field::ULong(1 << 63),
            Field::ULong(0)
        ]
    );
}

#[test]
fn an_empty_table_is_a_valid_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("empty.parquet");
    write(&path, 0, &[("k".into(), "v".into())]);
    let r = SerializedFileReader::new(File::open(&path).expect("open")).expect("a Parquet file");
    assert_eq!(r.metadata().file_metadata().num_rows(), 0);
    assert_eq!(r.metadata().file_metadata().schema_descr().num_columns(), 7);
}

#[test]
fn a_row_of_the_wrong_shape_is_refused() {
    let mut w = ParquetSweepWriter::new(Vec::new(), &columns()).expect("new");
    let e = w
        .write_row(7, &["coilover"], &[1.0], "ok", &[1.0, 2.0])
        .expect_err("one category for two columns");
    assert!(matches!(
        e,
        ColumnarError::Shape {
            run: 7,
            what: "categories",
            got: 1,
            want: 2
        }
    ));
    assert_eq!(
        e.to_string(),
        "run 7: 1 categories for the table's 2 categories columns"
    );
    let e = w
        .write_row(8, &["a", "b"], &[1.0], "ok", &[1.0])
        .expect_err("one metric for two columns");
    assert!(matches!(
        e,
        ColumnarError::Shape {
            what: "metrics",
            ..
        }
    ));
    assert_eq!(w.rows(), 0, "a refused row is not written");
}

#[test]
fn a_missing_directory_is_a_create_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("no-such-dir").join("t.parquet");
    let e = ParquetSweepWriter::create(&path, &columns()).expect_err("no directory");
    assert!(matches!(e, ColumnarError::Create { .. }));
    assert!(e.to_string().starts_with("cannot create "), "{e}");
}

/// `read_table` gives back what was written: the metadata, the names in table order, every
/// cell (NaN and ±∞ as written; the texts with their commas, quotes and line ends).
#[test]
fn read_table_gives_back_every_cell_and_the_metadata() {
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("t.parquet");
    let meta = vec![(
        "sdu-sweep.header".to_string(),
        "# sdu-sweep x=1".to_string(),
    )];
    let n = 7;
    write(&path, n, &meta);
    let t = sdu_columnar::read_table(&path).expect("read");
    assert_eq!(t.metadata, meta);
    assert_eq!(t.names, columns().names());
    assert_eq!(t.rows.len(), n as usize);
    for (i, cells) in t.rows.iter().enumerate() {
        let (cats, params, status, metrics) = row(i as u64);
        assert_eq!(cells[0], sdu_columnar::Cell::Int(i as u64));
        for (k, c) in cats.iter().enumerate() {
            assert_eq!(cells[1 + k], sdu_columnar::Cell::Text(c.to_string()));
        }
        let num = |c: &sdu_columnar::Cell| match c {
            sdu_columnar::Cell::Num(v) => *v,
            other => panic!("{other:?}"),
        };
        assert!(same(num(&cells[3]), params[0]));
        assert_eq!(cells[4], sdu_columnar::Cell::Text(status));
        for (k, m) in metrics.iter().enumerate() {
            assert!(same(num(&cells[5 + k]), *m), "run {i} metric {k}");
        }
    }
    // Not Parquet: an error naming what it is not, no panic.
    let bad = dir.path().join("x.csv");
    std::fs::write(&bad, "run,status\n").expect("write");
    let e = sdu_columnar::read_table(&bad)
        .expect_err("not parquet")
        .to_string();
    assert!(e.contains("Parquet"), "{e}");
    assert!(sdu_columnar::read_table(&dir.path().join("missing")).is_err());
}
