//! A table written by `ParquetSweepWriter`, read back with the parquet crate's own reader
//! (Arrow record batches, and the file metadata): column names, order and types, every
//! value (NaN and ±∞ as written, nothing null), the row groups, the key-value metadata.

use arrow_array::{Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use sdu_columnar::{BATCH_ROWS, ColumnarError, Columns, ParquetSweepWriter, ROW_GROUP_ROWS};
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
    let road = if i.is_multiple_of(2) { "bump" } else { "iso8608:B:7" };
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
    // More rows than one batch and than one row group, and a partial last batch.
    let n = ROW_GROUP_ROWS as u64 + BATCH_ROWS as u64 + 17;
    let meta = vec![
        ("sdu-sweep.state".to_string(), "interrupted".to_string()),
        ("sdu-sweep.done".to_string(), format!("0..{n}")),
    ];
    write(&path, n, &meta);

    let bytes = std::fs::read(&path).expect("read");
    assert_eq!(&bytes[..4], b"PAR1");
    assert_eq!(&bytes[bytes.len() - 4..], b"PAR1");

    let b = ParquetRecordBatchReaderBuilder::try_new(File::open(&path).expect("open"))
        .expect("a Parquet file");
    let md = b.metadata().clone();
    assert_eq!(md.file_metadata().num_rows(), n as i64);
    assert_eq!(
        md.num_row_groups(),
        2,
        "row groups of at most {ROW_GROUP_ROWS} rows"
    );
    assert_eq!(md.row_group(0).num_rows(), ROW_GROUP_ROWS as i64);
    let kv = md
        .file_metadata()
        .key_value_metadata()
        .expect("key-value metadata");
    let get = |k: &str| kv.iter().find(|e| e.key == k).and_then(|e| e.value.clone());
    assert_eq!(get("sdu-sweep.state").as_deref(), Some("interrupted"));
    assert_eq!(get("sdu-sweep.done"), Some(format!("0..{n}")));
    assert!(
        get("ARROW:schema").is_some(),
        "the Arrow schema for Arrow readers"
    );

    let schema = b.schema().clone();
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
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
    let types: Vec<&DataType> = schema.fields().iter().map(|f| f.data_type()).collect();
    assert_eq!(
        types,
        [
            &DataType::UInt64,
            &DataType::Utf8,
            &DataType::Utf8,
            &DataType::Float64,
            &DataType::Utf8,
            &DataType::Float64,
            &DataType::Float64
        ]
    );
    assert!(schema.fields().iter().all(|f| !f.is_nullable()));

    let mut next = 0u64;
    for batch in b.build().expect("reader") {
        let batch: RecordBatch = batch.expect("batch");
        let col = |i: usize| batch.column(i).clone();
        let run = col(0);
        let run = run.as_any().downcast_ref::<UInt64Array>().expect("UInt64");
        let text = |i: usize| {
            col(i)
                .as_any()
                .downcast_ref::<StringArray>()
                .expect("Utf8")
                .clone()
        };
        let number = |i: usize| {
            col(i)
                .as_any()
                .downcast_ref::<Float64Array>()
                .expect("Float64")
                .clone()
        };
        let (concept, road, k, status, m0, m1) =
            (text(1), text(2), number(3), text(4), number(5), number(6));
        assert!(
            batch.columns().iter().all(|c| c.null_count() == 0),
            "no nulls"
        );
        for j in 0..batch.num_rows() {
            let (c, p, s, m) = row(next);
            assert_eq!(run.value(j), next);
            assert_eq!(concept.value(j), c[0]);
            assert_eq!(road.value(j), c[1]);
            assert!(same(k.value(j), p[0]), "run {next}: {}", k.value(j));
            assert_eq!(status.value(j), s);
            assert!(
                same(m0.value(j), m[0]),
                "run {next}: {} {}",
                m0.value(j),
                m[0]
            );
            assert!(
                same(m1.value(j), m[1]),
                "run {next}: {} {}",
                m1.value(j),
                m[1]
            );
            next += 1;
        }
    }
    assert_eq!(next, n, "every row, in order");
}

#[test]
fn an_empty_table_is_a_valid_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("empty.parquet");
    write(&path, 0, &[("k".into(), "v".into())]);
    let b = ParquetRecordBatchReaderBuilder::try_new(File::open(&path).expect("open"))
        .expect("a Parquet file");
    assert_eq!(b.metadata().file_metadata().num_rows(), 0);
    assert_eq!(b.schema().fields().len(), 7);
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
