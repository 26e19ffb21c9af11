//! `sdu sweep` and `sdu sweep merge`: rows equal to single `sdu simulate` runs; the
//! `# sdu-sweep` first line; shards merging to the unsharded sweep byte for byte; merges
//! refused (exit 2, naming the runs) for missing, duplicate, truncated, mismatched and
//! interrupted shards and for files that are not sweep CSVs; `--out` checked before the
//! first run; SIGINT keeping the finished rows, marked, exit 130; `--shard auto/N` from a
//! Slurm array's or a Kubernetes Indexed Job's variables, merging to the unsharded sweep.

use super::common::*;
use serde_json::Value;

/// The first line of a sweep CSV (the `# sdu-sweep …` comment), without its line end.
fn first_line(path: &str) -> String {
    let text = std::fs::read_to_string(path).expect("csv");
    let line = text.lines().next().unwrap_or_default().to_string();
    assert!(
        line.starts_with("# sdu-sweep format=1 sweep="),
        "{path}: {line}"
    );
    line
}

/// Parse a sweep CSV into (header, rows) the way a user would: skip the first line (the
/// `# sdu-sweep` comment), then a plain CSV reader (cells may be quoted).
fn read_csv(path: &str) -> (Vec<String>, Vec<Vec<String>>) {
    first_line(path);
    let (_, header, rows) = crate::common::read_sweep_csv(path);
    (header, rows)
}

/// The entries of a directory, hidden ones included, sorted.
fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Short runs (no metric reads samples: a sweep takes none, `--sample-rate` is refused).
const FAST: &[&str] = &["--duration", "0.3"];

#[test]
fn sweep_rows_equal_single_simulate_runs() {
    let d = TempDir::new("sweep-eq");
    let out = d.path("s.csv");
    let mut args = vec![
        "sweep",
        "--concept",
        "coilover",
        "--frame",
        "1dof,2dof",
        "--param",
        "strut.coilover.stiffness_n_per_m=30000..50000:3",
        "--out",
        &out,
        "--no-progress",
    ];
    args.extend_from_slice(FAST);
    sdu(&args).expect_code(0);
    let (h, rows) = read_csv(&out);
    assert_eq!(rows.len(), 6);
    assert_eq!(
        &h[..7],
        &[
            "run",
            "concept",
            "form",
            "frame",
            "road",
            "strut.coilover.stiffness_n_per_m",
            "status"
        ]
    );
    for r in &rows {
        assert_eq!(r[6], "ok");
        let k = &r[5];
        let mut sim = vec![
            "simulate",
            "--concept",
            "coilover",
            "--frame",
            r[3].as_str(),
            "--format",
            "json",
        ];
        let set = format!("strut.coilover.stiffness_n_per_m={k}");
        sim.extend_from_slice(&["--set", &set]);
        sim.extend_from_slice(FAST);
        let s = sdu(&sim);
        s.expect_code(0);
        let j = s.json();
        let mut compared = 0;
        for (name, cell) in h.iter().zip(r).skip(7) {
            match &j[name] {
                Value::Number(x) => {
                    // Equal to the last bits: serde_json's default float parser (no
                    // `float_roundtrip` feature) may round the JSON text 1 ulp off, while the
                    // CSV cell is Rust's round-trip formatting, parsed exactly.
                    let v: f64 = cell.parse().expect("number");
                    let w = x.as_f64().expect("f64");
                    assert!(
                        (v - w).abs() <= 2.0 * f64::EPSILON * w.abs(),
                        "run {} {name}: {v} vs {w}",
                        r[0]
                    );
                    compared += 1;
                }
                Value::Bool(b) => {
                    assert_eq!(cell.parse::<f64>().expect("flag"), f64::from(u8::from(*b)));
                }
                Value::Null => assert!(cell.is_empty(), "{name}: {cell}"),
                other => panic!("{name}: {other}"),
            }
        }
        assert!(compared > 10, "only {compared} metrics compared");
    }
}

/// The arguments of an 11-run random sweep to `out` (shards of 3: runs 0..=2, 3..=6, 7..=10).
fn random_sweep(out: &str, extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = [
        "sweep",
        "--concept",
        "coilover",
        "--frame",
        "1dof",
        "--random",
        "11",
        "--seed",
        "42",
        "--param",
        "strut.coilover.stiffness_n_per_m=20000..60000:2",
        "--param",
        "strut.coilover.damping_n_s_per_m=500,1000,2000",
        "--no-progress",
        "--out",
        out,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(FAST.iter().map(|s| s.to_string()));
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

/// The three shards of [`random_sweep`] in `d` (with `extra` arguments).
fn shards(d: &TempDir, stem: &str, extra: &[&str]) -> Vec<String> {
    (1..=3)
        .map(|i| {
            let p = d.path(&format!("{stem}{i}.csv"));
            let shard = format!("{i}/3");
            let mut a = extra.to_vec();
            a.extend(["--shard", shard.as_str()]);
            sdu(&random_sweep(&p, &a)).expect_code(0);
            p
        })
        .collect()
}

#[test]
fn shards_merge_to_the_unsharded_sweep_byte_for_byte_and_random_is_reproducible() {
    let d = TempDir::new("shards");
    let all = d.path("all.csv");
    sdu(&random_sweep(&all, &[])).expect_code(0);
    let parts = shards(&d, "part", &[]);
    let merged = d.path("merged.csv");
    // Shards in any order.
    sdu(&[
        "sweep", "merge", &parts[2], &parts[0], &parts[1], "--out", &merged,
    ])
    .expect_code(0)
    .stdout_has(&["merged 3 file(s): runs 0..=10 of sweep "]);
    let a = std::fs::read(&all).expect("all");
    let m = std::fs::read(&merged).expect("merged");
    assert!(
        a == m,
        "merged shards must equal the unsharded sweep byte for byte"
    );
    // The first lines: one sweep; the shards' slices of the 11 runs (11·i/3, rounded down).
    let line = first_line(&all);
    let id = line
        .split_whitespace()
        .find_map(|w| w.strip_prefix("sweep="))
        .expect("sweep=")
        .to_string();
    assert_eq!(id.len(), 16);
    let config = line
        .split_whitespace()
        .find_map(|w| w.strip_prefix("config="))
        .expect("config=")
        .to_string();
    assert_eq!(config.len(), 16);
    assert!(
        line.ends_with("shard=1/1 runs=0..11 total=11 state=complete"),
        "{line}"
    );
    for (p, (i, runs)) in parts.iter().zip([(1, "0..3"), (2, "3..7"), (3, "7..11")]) {
        assert_eq!(
            first_line(p),
            format!(
                "# sdu-sweep format=1 sweep={id} config={config} shard={i}/3 runs={runs} \
                 total=11 state=complete"
            )
        );
    }
    // Random values: in range, from the list, the same for the same seed.
    let (_, rows) = read_csv(&all);
    assert_eq!(rows.len(), 11);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0], k.to_string());
        let s: f64 = r[5].parse().expect("k");
        let c: f64 = r[6].parse().expect("c");
        assert!((20000.0..=60000.0).contains(&s));
        assert!([500.0, 1000.0, 2000.0].contains(&c));
    }
    let again = d.path("again.csv");
    sdu(&random_sweep(&again, &[])).expect_code(0);
    assert!(a == std::fs::read(&again).expect("again"));
}

/// Every variable `--shard auto/N` reads, removed (the tests may run inside a scheduler).
const SCHEDULER: [&str; 5] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_MAX",
    "SLURM_ARRAY_TASK_COUNT",
    "JOB_COMPLETION_INDEX",
];

/// The environment of one task: the scheduler's variables removed, then `set`.
fn task_env<'a>(set: &[(&'a str, &'a str)]) -> Vec<(&'a str, Option<&'a str>)> {
    let mut env: Vec<_> = SCHEDULER.iter().map(|v| (*v, None)).collect();
    env.extend(set.iter().map(|(k, v)| (*k, Some(*v))));
    env
}

#[test]
fn auto_shards_from_slurm_and_kubernetes_merge_to_the_unsharded_sweep() {
    let d = TempDir::new("auto-shards");
    let all = d.path("all.csv");
    sdu_env(&random_sweep(&all, &[]), &task_env(&[])).expect_code(0);
    let want = std::fs::read(&all).expect("all");
    let line = first_line(&all);
    let field = |k: &str| {
        line.split_whitespace()
            .find_map(|w| w.strip_prefix(k))
            .expect(k)
            .to_string()
    };
    let (id, config) = (field("sweep="), field("config="));
    // A Slurm array `--array=1-2` (ids from 1), and a Kubernetes Indexed Job (from 0).
    let slurm = |id: &'static str| {
        vec![
            ("SLURM_ARRAY_TASK_ID", id),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
        ]
    };
    let k8s = |i: &'static str| vec![("JOB_COMPLETION_INDEX", i)];
    /// The variables of the two tasks of one scheduler.
    type Tasks<'a> = [Vec<(&'a str, &'a str)>; 2];
    let tasks: [(&str, Tasks); 2] = [
        ("slurm", [slurm("1"), slurm("2")]),
        ("k8s", [k8s("0"), k8s("1")]),
    ];
    for (name, envs) in &tasks {
        let mut parts = Vec::new();
        for (i, env) in envs.iter().enumerate() {
            let p = d.path(&format!("{name}-{i}.csv"));
            sdu_env(&random_sweep(&p, &["--shard", "auto/2"]), &task_env(env)).expect_code(0);
            let runs = ["0..5", "5..11"][i];
            assert_eq!(
                first_line(&p),
                format!(
                    "# sdu-sweep format=1 sweep={id} config={config} shard={}/2 runs={runs} \
                     total=11 state=complete",
                    i + 1
                ),
                "{name}"
            );
            parts.push(p);
        }
        let merged = d.path(&format!("{name}-all.csv"));
        sdu(&["sweep", "merge", &parts[1], &parts[0], "--out", &merged]).expect_code(0);
        assert!(
            std::fs::read(&merged).expect("merged") == want,
            "{name}: the merged auto shards must equal the unsharded sweep byte for byte"
        );
    }
    // A missing, garbled or out-of-range variable is bad input naming it; nothing written.
    let bad = d.path("bad.csv");
    let refused = |env: &[(&str, &str)], needles: &[&str]| {
        let r = sdu_env(&random_sweep(&bad, &["--shard", "auto/2"]), &task_env(env));
        r.expect_code(2).stderr_has(&["error", "--shard auto/2"]);
        r.stderr_has(needles);
        assert!(r.stdout.is_empty(), "{}", r.stdout);
        assert!(
            !std::path::Path::new(&bad).exists(),
            "a refused sweep writes no CSV"
        );
    };
    refused(
        &[],
        &[
            "SLURM_ARRAY_TASK_ID",
            "JOB_COMPLETION_INDEX",
            "neither is set",
        ],
    );
    refused(
        &[("SLURM_ARRAY_TASK_ID", "one")],
        &["SLURM_ARRAY_TASK_ID=`one` is not a whole number"],
    );
    refused(
        &[("JOB_COMPLETION_INDEX", "2")],
        &["JOB_COMPLETION_INDEX=2", "allowed 0..=1"],
    );
    refused(
        &[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ],
        &["SLURM_ARRAY_TASK_COUNT=4", "auto/4"],
    );
}

#[test]
fn merge_refuses_missing_duplicate_truncated_and_mismatched_shards_naming_the_runs() {
    let d = TempDir::new("merge-refuse");
    let p = shards(&d, "part", &[]);
    let out = d.path("out.csv");
    let merge = |files: &[&str], needles: &[&str]| {
        let mut a = vec!["sweep", "merge"];
        a.extend_from_slice(files);
        a.extend(["--out", out.as_str()]);
        bad_input(&a, needles);
        assert!(
            !std::path::Path::new(&out).exists(),
            "a refused merge writes no CSV"
        );
    };
    merge(
        &[&p[0], &p[2]],
        &[
            "runs 3..=6 of the sweep's 11 are in none of the files",
            "shard 2/3",
        ],
    );
    merge(
        &[&p[0], &p[1]],
        &["runs 7..=10 of the sweep's 11", "shard 3/3"],
    );
    merge(
        &[&p[0], &p[1], &p[1], &p[2]],
        &["runs 3..=6 are in both", "part2.csv"],
    );
    // Truncated at a row boundary: its first line promises runs 3..=6.
    let text = std::fs::read_to_string(&p[1]).expect("part 2");
    let last = text.trim_end().rfind('\n').expect("two lines") + 1;
    let short = d.file_arg("short.csv", &text[..last]);
    merge(
        &[&p[0], &short, &p[2]],
        &[
            "short.csv: the file ends after run 5",
            "runs 3..=6",
            "run 6 is missing",
        ],
    );
    // Cut mid-row (a copy that stopped short): named with its line.
    let lines = text.lines().count();
    let cut = d.file_arg("cut.csv", &text[..last + (text.len() - last) / 2]);
    merge(
        &[&p[0], &cut, &p[2]],
        &[
            &format!("cut.csv:{lines}: "),
            "field(s) where the header has",
        ],
    );
    let cut_end = d.file_arg("cut-end.csv", &text[..text.len() - 1]);
    merge(
        &[&p[0], &cut_end, &p[2]],
        &[&format!(
            "cut-end.csv:{lines}: the last row has no line end"
        )],
    );
    // Shards of other sweeps: another seed, another configuration value, other run options.
    for (stem, extra) in [
        ("seed", vec![]),
        ("set", vec!["--set", "unit.sprung_mass_kg=251"]),
        ("rtol", vec!["--rtol", "1e-7"]),
    ] {
        let o = d.path(&format!("{stem}.csv"));
        let mut a = extra.clone();
        a.extend(["--shard", "2/3"]);
        let mut args = random_sweep(&o, &a);
        if stem == "seed" {
            let at = args.iter().position(|x| x == "--seed").expect("--seed") + 1;
            args[at] = "43".into();
        }
        sdu(&args).expect_code(0);
        merge(
            &[&p[0], &o, &p[2]],
            &[&format!("{o} is from another sweep than")],
        );
    }
    // Not a sweep CSV at all (a CSV without the first line).
    let plain = d.file_arg("plain.csv", &text[text.find('\n').expect("line") + 1..]);
    merge(&[&plain], &["plain.csv:1: not a sweep CSV of sdu"]);
    let left: Vec<String> = entries(&d.0)
        .into_iter()
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

#[test]
fn merge_of_a_directory_non_utf8_or_endless_input_is_bad_input() {
    let d = TempDir::new("merge-bad-files");
    let out = d.path("out.csv");
    bad_input(
        &["sweep", "merge", &d.arg(""), "--out", &out],
        &["is a directory"],
    );
    let bin = d.0.join("bin.csv");
    std::fs::write(&bin, b"# sdu-sweep \xff\xfe\n").expect("write");
    bad_input(
        &["sweep", "merge", &bin.display().to_string(), "--out", &out],
        &["bin.csv:1: not UTF-8 text"],
    );
    // A line longer than the documented 1 MiB (a sweep row is a few hundred bytes).
    let long = d.file_arg("long.csv", &"x".repeat((1 << 20) + 10));
    bad_input(
        &["sweep", "merge", &long, "--out", &out],
        &["long.csv:1: the first line is longer than 1048576 bytes"],
    );
    // An endless input is refused after a bounded read, not after filling the memory.
    let t = std::time::Instant::now();
    bad_input(
        &["sweep", "merge", "/dev/zero", "--out", &out],
        &["/dev/zero:1: the first line is longer than 1048576 bytes"],
    );
    assert!(t.elapsed().as_secs() < 30, "{:?}", t.elapsed());
    assert_eq!(entries(&d.0), ["bin.csv", "long.csv"]);
}

#[test]
fn an_out_that_is_a_directory_is_refused_before_the_first_run() {
    let d = TempDir::new("out-dir");
    // A million runs: found only after the sweep, this test would take hours.
    let big = |out: &str| {
        vec![
            "sweep".to_string(),
            "--concept".into(),
            "coilover".into(),
            "--random".into(),
            "1000000".into(),
            "--param".into(),
            "strut.coilover.stiffness_n_per_m=20000..60000:2".into(),
            "--no-progress".into(),
            "--out".into(),
            out.to_string(),
        ]
    };
    let t = std::time::Instant::now();
    bad_input(&big(&d.arg("")), &["--out", "is a directory"]);
    bad_input(&big(&d.path("missing/s.csv")), &["--out", "missing"]);
    assert!(t.elapsed().as_secs() < 30, "{:?}", t.elapsed());
    let p = shards(&d, "part", &[]);
    bad_input(
        &["sweep", "merge", &p[0], &p[1], &p[2], "--out", &d.arg("")],
        &["--out", "is a directory"],
    );
    assert_eq!(entries(&d.0), ["part1.csv", "part2.csv", "part3.csv"]);
}

/// Start a long sweep writing `d/<file>`, wait until more than 8 kB of rows are in its
/// hidden temporary file (at most `wait_s`), interrupt it with SIGINT and return how it
/// ended. The sweep is killed if the test fails before it ends (it would run for minutes).
pub(crate) fn interrupted_sweep(d: &TempDir, file: &str, wait_s: u64) -> std::process::Output {
    use std::process::{Command, Stdio};
    struct Reap(Option<std::process::Child>);
    impl Drop for Reap {
        fn drop(&mut self) {
            if let Some(c) = self.0.as_mut() {
                let _ = c.kill();
                let _ = c.wait();
            }
        }
    }
    let out = d.path(file);
    // A sweep on every core: not while a test that runs against the wall clock runs.
    shared(|| {
        // Far more short runs than finish in the time the test waits.
        let child = Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args([
                "sweep",
                "--concept",
                "coilover",
                "--frame",
                "1dof",
                "--random",
                "5000000",
                "--param",
                "strut.coilover.stiffness_n_per_m=20000..60000:2",
                "--duration",
                "0.05",
                "--no-progress",
                "--out",
                &out,
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start sdu sweep");
        let mut child = Reap(Some(child));
        let hidden = format!(".{file}.");
        let t0 = std::time::Instant::now();
        loop {
            let grown = std::fs::read_dir(&d.0).expect("dir").flatten().any(|e| {
                e.file_name().to_string_lossy().starts_with(&hidden)
                    && e.metadata().is_ok_and(|m| m.len() > 8192)
            });
            if grown {
                break;
            }
            assert!(t0.elapsed().as_secs() < wait_s, "no rows written");
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        let pid = child
            .0
            .as_ref()
            .map(std::process::Child::id)
            .expect("child");
        let killed = Command::new("kill")
            .args(["-INT", &pid.to_string()])
            .status()
            .expect("kill");
        assert!(killed.success());
        let c = child.0.take().expect("child");
        c.wait_with_output().expect("exit")
    })
}

#[test]
fn sigint_keeps_the_finished_rows_marked_interrupted_and_exits_130() {
    let d = TempDir::new("sigint");
    let out = d.path("s.csv");
    let res = interrupted_sweep(&d, "s.csv", 120);
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted (SIGINT/SIGTERM): runs 0..="),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    // Only the CSV is left: no temporary file.
    assert_eq!(entries(&d.0), ["s.csv"]);
    // Its first line says which runs it holds; the rows are exactly those, in order.
    let line = first_line(&out);
    let done = line
        .split(" state=interrupted done=0..")
        .nth(1)
        .unwrap_or_else(|| panic!("not marked interrupted: {line}"));
    let n: usize = done.parse().expect("done=0..N");
    assert!(
        line.contains(" shard=1/1 runs=0..5000000 total=5000000 "),
        "{line}"
    );
    let (h, rows) = read_csv(&out);
    assert_eq!(h[0], "run");
    assert_eq!(rows.len(), n);
    // At least the chunk seen on disk (256 runs at least), far from all.
    assert!((256..5_000_000).contains(&n), "{n}");
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0], k.to_string());
        assert_eq!(r[6], "ok");
    }
    assert!(
        stderr.contains(&format!("runs {n}..=4999999 not run")),
        "{stderr}"
    );
    // An interrupted file is not merged.
    bad_input(
        &["sweep", "merge", &out, "--out", &d.path("m.csv")],
        &[
            "was interrupted",
            &format!("runs {n}..=4999999 were not run"),
        ],
    );
}

#[test]
fn sweep_objective_constraint_and_bad_input() {
    let d = TempDir::new("objective");
    let out = d.path("o.csv");
    let mut args = vec![
        "sweep",
        "--concept",
        "coilover",
        "--frame",
        "1dof",
        "--param",
        "strut.coilover.damping_n_s_per_m=500..3000:6",
        "--objective",
        "peak_body_acceleration_m_s2",
        "--constraint",
        "max_stroke_m<=0.0099",
        "--top",
        "3",
        "--format",
        "json",
        "--no-progress",
        "--out",
        &out,
    ];
    args.extend_from_slice(FAST);
    let r = sdu(&args);
    r.expect_code(0);
    let j = r.json();
    let best = j["best"].as_array().expect("best");
    assert!(!best.is_empty() && best.len() <= 3);
    // Sorted ascending, all feasible, and nothing feasible in the CSV beats the first.
    let (h, rows) = read_csv(&out);
    let oi = h
        .iter()
        .position(|c| c == "peak_body_acceleration_m_s2")
        .expect("col");
    let si = h.iter().position(|c| c == "max_stroke_m").expect("col");
    let feasible_min = rows
        .iter()
        .filter(|r| r[si].parse::<f64>().expect("s") <= 0.0099)
        .map(|r| r[oi].parse::<f64>().expect("o"))
        .fold(f64::INFINITY, f64::min);
    assert_eq!(
        best[0]["peak_body_acceleration_m_s2"].as_f64(),
        Some(feasible_min)
    );
    for w in best.windows(2) {
        assert!(
            w[0]["peak_body_acceleration_m_s2"].as_f64()
                <= w[1]["peak_body_acceleration_m_s2"].as_f64()
        );
    }
    for b in best {
        assert!(b["max_stroke_m"].as_f64().expect("s") <= 0.0099);
    }

    let o = d.path("bad.csv");
    let sweep = |extra: &[&str]| {
        let mut a = vec![
            "sweep",
            "--concept",
            "coilover",
            "--out",
            o.as_str(),
            "--no-progress",
        ];
        a.extend_from_slice(FAST);
        a.extend_from_slice(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    bad_input(
        &sweep(&["--param", "strut.coilover.stiffness_n_per_m=1..2:0"]),
        &["no points"],
    );
    bad_input(
        &sweep(&["--param", "strut.coilover.stifness_n_per_m=1..2:3"]),
        &["unknown key", "strut.coilover.stiffness_n_per_m"],
    );
    bad_input(
        &sweep(&["--param", "unit.wheel_radius_m=-1..0.1:3"]),
        &["allowed range", "unit.wheel_radius_m"],
    );
    bad_input(
        &sweep(&["--objective", "nonsense_metric"]),
        &["unknown metric", "peak_body_acceleration_m_s2"],
    );
    bad_input(
        &sweep(&["--constraint", "max_stroke_m=3"]),
        &["METRIC<=VALUE"],
    );
    bad_input(&sweep(&["--shard", "4/3"]), &["1 <= I <= N"]);
    bad_input(&sweep(&["--concept", "banana"]), &["--concept"]);
    assert!(
        !std::path::Path::new(&o).exists(),
        "a rejected sweep writes no CSV"
    );
}

/// A SIL sweep (`--scenario`) over a choice key: each row is the scenario's outcome for the
/// run's values with the run's seed — the same figures `sdu sil` gives for those settings
/// and that seed — and the file does not depend on the number of threads.
#[test]
fn a_sil_sweep_over_a_choice_key_equals_the_single_sil_runs() {
    let d = TempDir::new("sweep-sil");
    let (one, two) = (d.path("one.csv"), d.path("two.csv"));
    let laws = "control.damping.law=passive,on-off-skyhook";
    for (out, threads) in [(&one, "1"), (&two, "2")] {
        sdu(&[
            "sweep",
            "--scenario",
            "bump",
            "--param",
            laws,
            "--seed",
            "7",
            "--threads",
            threads,
            "--no-progress",
            "--out",
            out,
        ])
        .expect_code(0);
    }
    assert_eq!(
        std::fs::read(&one).expect("one"),
        std::fs::read(&two).expect("two"),
        "the threads change the file"
    );
    let (head, rows) = read_csv(&one);
    let col = |n: &str| {
        head.iter()
            .position(|h| h == n)
            .unwrap_or_else(|| panic!("no column {n} in {head:?}"))
    };
    assert_eq!(rows.len(), 2);
    for (run, row) in rows.iter().enumerate() {
        let law = &row[col("control.damping.law")];
        assert_eq!(row[col("scenario")], "bump");
        assert_eq!(row[col("status")], "ok");
        let seed = sdu_study::run_seed(7, run as u64).to_string();
        let sil = sdu(&[
            "sil",
            "--scenario",
            "bump",
            "--format",
            "json",
            "--seed",
            &seed,
            "--out",
            &d.path(&format!("sil-{run}")),
            "--set",
            &format!("control.damping.law={law}"),
        ]);
        let j = sil.json();
        let o = &j["scenarios"][0];
        for m in ["oleo_peak_body_az_fl_m_s2", "oleo_min_contact_fl_n"] {
            let want = o["metrics"][m].as_f64().expect("metric");
            let got: f64 = row[col(m)].parse().expect("number");
            assert_eq!(got, want, "run {run} ({law}) {m}");
        }
        let pass = if o["pass"].as_bool() == Some(true) {
            "1"
        } else {
            "0"
        };
        assert_eq!(row[col("pass")], pass, "run {run}");
    }
    // Bad input: a name the key does not have; a choice key in a quarter-car sweep; the
    // quarter car's options with --scenario.
    sdu(&[
        "sweep",
        "--scenario",
        "bump",
        "--param",
        "control.damping.law=gentle",
        "--out",
        &d.path("x.csv"),
    ])
    .expect_code(2)
    .stderr_has(&[
        "`gentle` is not a value of `control.damping.law`",
        "passive",
    ]);
    sdu(&[
        "sweep",
        "--concept",
        "oleo",
        "--param",
        laws,
        "--out",
        &d.path("y.csv"),
    ])
    .expect_code(2)
    .stderr_has(&["--scenario"]);
    sdu(&[
        "sweep",
        "--scenario",
        "bump",
        "--concept",
        "oleo",
        "--out",
        &d.path("z.csv"),
    ])
    .expect_code(2);
    sdu(&["sweep", "--scenario", "nope", "--out", &d.path("w.csv")])
        .expect_code(2)
        .stderr_has(&["invalid value 'nope' for '--scenario", "twist"]);
}

#[test]
fn the_sample_rate_applies_to_the_physical_oleo_and_nothing_else() {
    // The physical oleo's plant metrics (final stroke, gas masses, stepper alarm) are read
    // from its record: `--sample-rate` is accepted there, and its rows equal `sdu simulate`'s
    // at that rate. (For any other run it is refused: bad_input.rs.)
    let d = TempDir::new("sweep-rate");
    let out = d.path("s.csv");
    sdu(&[
        "sweep",
        "--concept",
        "oleo",
        "--form",
        "physical",
        "--param",
        "strut.oleo.seal_friction_n=20,60",
        "--duration",
        "0.3",
        "--sample-rate",
        "2000",
        "--out",
        &out,
        "--no-progress",
    ])
    .expect_code(0);
    let (h, rows) = read_csv(&out);
    assert_eq!(rows.len(), 2);
    let col = |n: &str| h.iter().position(|x| x == n).expect(n);
    let stroke = col("final_absolute_stroke_m");
    for r in &rows {
        let f = &r[col("strut.oleo.seal_friction_n")];
        let s = sdu(&[
            "simulate",
            "--concept",
            "oleo",
            "--form",
            "physical",
            "--set",
            &format!("strut.oleo.seal_friction_n={f}"),
            "--duration",
            "0.3",
            "--sample-rate",
            "2000",
            "--format",
            "json",
            "--out",
            &d.path(&format!("sim{f}")),
        ]);
        s.expect_code(0);
        let want = s.json()["final_absolute_stroke_m"]
            .as_f64()
            .expect("final stroke");
        let got: f64 = r[stroke].parse().expect("number");
        assert_eq!(got.to_bits(), want.to_bits(), "{f}");
    }
}

/// `sdu sweep --design`: each row holds what `sdu design all --method physical` reports at
/// its point — a calculation's number, every rating check's status and the counts, as the
/// design command counts them — and a swept choice key (the live-zero divider) takes effect.
#[test]
fn a_design_sweeps_rows_are_the_design_tools_figures() {
    let d = TempDir::new("sweep-design");
    let out = d.path("design.csv");
    sdu(&[
        "sweep",
        "--design",
        "--param",
        "design.divider.size_for_worst_case=false,true",
        "--param",
        "drive.controller.torque_limit_n_m=3.75,14.2",
        "--no-progress",
        "--out",
        &out,
    ])
    .expect_code(0);
    let (header, rows) = read_csv(&out);
    assert_eq!(rows.len(), 4);
    let col = |row: &[String], name: &str| -> String {
        let i = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
        row[i].clone()
    };
    for row in &rows {
        let sized = col(row, "design.divider.size_for_worst_case");
        let torque = col(row, "drive.controller.torque_limit_n_m");
        let design = sdu(&[
            "design",
            "all",
            "--method",
            "physical",
            "--format",
            "json",
            "--set",
            &format!("design.divider.size_for_worst_case={sized}"),
            "--set",
            &format!("drive.controller.torque_limit_n_m={torque}"),
        ])
        .json();
        let reports = design["reports"].as_array().expect("reports");
        let checks: Vec<&Value> = reports
            .iter()
            .filter(|r| r["calc"] == "checks")
            .flat_map(|r| r["checks"].as_array().expect("checks"))
            .collect();
        let count = |s: &str| checks.iter().filter(|c| c["status"] == s).count();
        assert_eq!(
            col(row, "checks_failed"),
            count("FAIL").to_string(),
            "{sized} {torque}"
        );
        assert_eq!(
            col(row, "checks_not_checkable"),
            count("NOT CHECKABLE").to_string()
        );
        for c in &checks {
            let key = c["key"].as_str().expect("key");
            let want = match c["status"].as_str() {
                Some("PASS") => "1",
                Some("FAIL") => "0",
                _ => "",
            };
            assert_eq!(col(row, &format!("check.{key}.pass")), want, "{key}");
        }
        let r1 = reports
            .iter()
            .find(|r| r["calc"] == "divider")
            .and_then(|r| r["rows"].as_array())
            .and_then(|rows| rows.iter().find(|x| x["key"] == "r1"))
            .and_then(|x| x["value"].as_f64())
            .expect("r1");
        assert_eq!(col(row, "divider.r1").parse::<f64>().ok(), Some(r1));
        // The sized divider's R_1 is the E96 value above 1.4 kΩ.
        assert_eq!(r1 > 1400.0, sized == "true", "{sized}: {r1}");
    }
}
