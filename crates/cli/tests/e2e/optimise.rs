//! `sdu optimise`: the quarter car's best point against the sweep's grid over the same box
//! (at least as good, its constraint active) and reproduced by `sdu simulate`; a SIL search
//! reproduced by `sdu sil` at the point it reports; the documented answer to the real
//! question (docs/optimise.md) reproduced by `sdu sil`; bad input exits 2 naming the flag;
//! the file reads back with `sdu sweep merge`; the same rows on 1 and 2 threads; resume from a
//! cut file, from a complete one and after SIGINT gives the uninterrupted search's file byte
//! for byte; a file of another search is refused, naming what differs.

use super::common::*;
use serde_json::Value;

/// The quarter-car search of these tests: spring rate and damping of the coil-over over the
/// thesis bump, peak body acceleration minimised with the stroke bounded (the bound is
/// active at the optimum: softer and less damped lowers the acceleration and raises the
/// stroke).
const QC: &[&str] = &[
    "optimise",
    "--concept",
    "coilover",
    "--road",
    "bump",
    "--duration",
    "1.5",
    "--rtol",
    "1e-6",
    "--param",
    "strut.coilover.stiffness_n_per_m=20000..60000",
    "--param",
    "strut.coilover.damping_n_s_per_m=200..3000",
    "--objective",
    "peak_body_acceleration_m_s2",
    "--constraint",
    "max_stroke_m<=0.006",
    "--no-progress",
];

fn args<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
    base.iter().chain(extra).copied().collect()
}

/// A metric of `sdu simulate`'s metrics.json.
fn metric(json: &Value, name: &str) -> f64 {
    json[name]
        .as_f64()
        .unwrap_or_else(|| panic!("no metric {name} in {json}"))
}

#[test]
fn the_quarter_car_optimum_beats_the_grid_and_is_reproduced_by_simulate() {
    let d = TempDir::new("opt-qc");
    let out = d.path("qc.csv");
    let r = sdu(&args(
        QC,
        &["--max-evals", "60", "--out", &out, "--format", "json"],
    ));
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["evaluations"], 60, "{j}");
    assert_eq!(j["evaluated"], 60);
    assert_eq!(j["resumed"], 0);
    let best = &j["best"];
    assert_eq!(best["feasible"], true);
    let objective = best["objective"].as_f64().expect("objective");
    let c = &best["constraints"][0];
    assert_eq!(c["constraint"], "max_stroke_m<=0.006");
    let stroke = c["value"].as_f64().expect("value");
    let margin = c["margin"].as_f64().expect("margin");
    assert!(c["holds"] == true && stroke <= 0.006);
    assert!((margin - (0.006 - stroke)).abs() < 1e-15, "{c}");
    // The constraint is active: the optimum lies on it (within 1 % of the bound).
    assert!(margin < 6e-5, "{c}");

    // The sweep's 9 × 9 grid over the same box: its best feasible run is no better.
    let grid = d.path("grid.csv");
    let g = sdu(&[
        "sweep",
        "--concept",
        "coilover",
        "--road",
        "bump",
        "--duration",
        "1.5",
        "--rtol",
        "1e-6",
        "--param",
        "strut.coilover.stiffness_n_per_m=20000..60000:9",
        "--param",
        "strut.coilover.damping_n_s_per_m=200..3000:9",
        "--objective",
        "peak_body_acceleration_m_s2",
        "--constraint",
        "max_stroke_m<=0.006",
        "--top",
        "1",
        "--no-progress",
        "--format",
        "json",
        "--out",
        &grid,
    ]);
    g.expect_code(0);
    let grid_best = g.json()["best"][0]["peak_body_acceleration_m_s2"]
        .as_f64()
        .expect("grid best");
    assert!(
        objective <= grid_best,
        "optimiser {objective} against the grid's {grid_best}"
    );

    // `sdu simulate` at the reported point gives the reported figures.
    let rep = best["reproduce"].as_str().expect("reproduce");
    let sim_dir = d.arg("sim");
    let words: Vec<String> = rep
        .split_whitespace()
        .skip(1)
        .map(|w| {
            if w == "DIR" {
                sim_dir.clone()
            } else {
                w.into()
            }
        })
        .collect();
    assert_eq!(words[0], "simulate", "{rep}");
    sdu(&words).expect_code(0);
    let m: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{sim_dir}/metrics.json")).expect("metrics.json"),
    )
    .expect("json");
    assert_eq!(
        metric(&m, "peak_body_acceleration_m_s2"),
        objective,
        "{rep}"
    );
    assert_eq!(metric(&m, "max_stroke_m"), stroke, "{rep}");

    // The text summary says the same.
    let t = sdu(&args(QC, &["--max-evals", "60", "--out", &d.path("t.csv")]));
    t.expect_code(0).stdout_has(&[
        "optimise: 60 evaluations (60 run, 0 read from the resume file)",
        "(feasible), min peak_body_acceleration_m_s2 = ",
        "max_stroke_m<=0.006",
        "(holds)",
        "reproduce: sdu simulate --concept coilover",
    ]);
    assert_eq!(
        std::fs::read(&out).expect("qc"),
        std::fs::read(d.path("t.csv")).expect("t"),
        "the same search writes the same file"
    );
}

#[test]
fn bad_input_exits_2_naming_the_flag() {
    let d = TempDir::new("opt-bad");
    let out = d.path("x.csv");
    let base = |param: &str, objective: &str| -> Vec<String> {
        [
            "optimise",
            "--concept",
            "coilover",
            "--duration",
            "0.3",
            "--no-progress",
            "--out",
            &out,
            "--param",
            param,
            "--objective",
            objective,
        ]
        .map(String::from)
        .to_vec()
    };
    let k = "strut.coilover.stiffness_n_per_m";
    let obj = "peak_body_acceleration_m_s2";
    bad_input(
        &base(&format!("{k}=60000..20000"), obj),
        &["--param", "LO must be below HI"],
    );
    bad_input(
        &base(&format!("{k}=20000..x"), obj),
        &["--param", "`x` is not a number"],
    );
    bad_input(
        &base(&format!("{k}=20000..60000:5"), obj),
        &["--param", "drop the number of points"],
    );
    bad_input(
        &base(&format!("{k}=20000,60000"), obj),
        &["--param", "KEY=LO..HI"],
    );
    bad_input(
        &base("strut.coilover.stiffnes_n_per_m=1..2", obj),
        &[
            "--param",
            "unknown key",
            "did you mean `strut.coilover.stiffness_n_per_m`",
        ],
    );
    // A box outside the key's declared range, the range named.
    bad_input(
        &base("plunger.travel_m=0.001..0.2", obj),
        &[
            "--param plunger.travel_m=0.001..0.2",
            "1e-5 <= value <= 0.1",
        ],
    );
    bad_input(
        &base("control.damping.law=passive", obj),
        &["--param", "choice key", "--evaluator sil"],
    );
    bad_input(
        &base(&format!("{k}=20000..60000"), "no_such_metric"),
        &[
            "--objective",
            "unknown metric `no_such_metric`",
            "max_stroke_m",
        ],
    );
    let mut a = base(&format!("{k}=20000..60000"), obj);
    a.extend(["--constraint".into(), "zz<=1".into()]);
    bad_input(&a, &["--constraint zz<=1", "unknown metric `zz`"]);
    let mut a = base(&format!("{k}=20000..60000"), obj);
    a.extend(["--constraint".into(), "max_stroke_m=1".into()]);
    bad_input(&a, &["--constraint", "METRIC<=VALUE"]);
    let mut a = base(&format!("{k}=20000..60000"), obj);
    a.extend(["--max-evals".into(), "0".into()]);
    bad_input(&a, &["--max-evals 0"]);
    bad_input(
        &[
            "optimise",
            "--evaluator",
            "sil",
            "--param",
            "plunger.travel_m=0.001..0.004",
            "--objective",
            "x",
            "--out",
            &out,
        ],
        &["--evaluator sil needs --scenario", "bump"],
    );
    bad_input(
        &[
            "optimise",
            "--scenario",
            "bump",
            "--road",
            "step",
            "--param",
            "plunger.travel_m=0.001..0.004",
            "--objective",
            "x",
            "--out",
            &out,
        ],
        &["--road applies to --evaluator simulate"],
    );
    bad_input(
        &[
            "optimise",
            "--scenario",
            "nope",
            "--param",
            "plunger.travel_m=0.001..0.004",
            "--objective",
            "x",
            "--out",
            &out,
        ],
        &[
            "invalid value 'nope' for '--scenario",
            "possible values: bump",
        ],
    );
    bad_input(
        &[
            "optimise",
            "--evaluator",
            "hil",
            "--param",
            "plunger.travel_m=0.001..0.004",
            "--objective",
            "x",
            "--out",
            &out,
        ],
        &["--evaluator", "simulate, sil, design"],
    );
    // The design tools take no quarter-car or scenario options, and name the unknown metric.
    bad_input(
        &[
            "optimise",
            "--evaluator",
            "design",
            "--scenario",
            "bump",
            "--param",
            "plunger.travel_m=0.001..0.004",
            "--objective",
            "x",
            "--out",
            &out,
        ],
        &["--scenario", "design tools"],
    );
    bad_input(
        &[
            "optimise",
            "--evaluator",
            "design",
            "--param",
            "plunger.travel_m=0.001..0.004",
            "--objective",
            "check.pot.dissipation.margn_pct",
            "--out",
            &out,
        ],
        &["--objective", "check.pot.dissipation.margin_pct", "more"],
    );
    assert!(!std::path::Path::new(&out).exists(), "no file written");
}

#[test]
fn the_file_reads_back_with_sweep_merge_and_does_not_depend_on_the_threads() {
    let d = TempDir::new("opt-merge");
    let one = d.path("one.csv");
    let two = d.path("two.csv");
    sdu(&args(
        QC,
        &["--max-evals", "30", "--jobs", "1", "--out", &one],
    ))
    .expect_code(0);
    sdu(&args(
        QC,
        &["--max-evals", "30", "--threads", "2", "--out", &two],
    ))
    .expect_code(0);
    let text = std::fs::read_to_string(&one).expect("one");
    assert_eq!(
        text,
        std::fs::read_to_string(&two).expect("two"),
        "1 and 2 threads"
    );
    let (first, rest) = text.split_once('\n').expect("first line");
    assert!(
        first.contains(" optimise=1 seed=1 objective=min:peak_body_acceleration_m_s2 constraints=max_stroke_m<=0.006 box=strut.coilover.stiffness_n_per_m:20000..60000;strut.coilover.damping_n_s_per_m:200..3000 eval="),
        "{first}"
    );
    // The merge reads it as a sweep of one shard: the same rows, the sweep's first line.
    let merged = d.path("merged.csv");
    sdu(&["sweep", "merge", &one, "--out", &merged])
        .expect_code(0)
        .stdout_has(&["merged 1 file(s): runs 0..="]);
    let m = std::fs::read_to_string(&merged).expect("merged");
    let (mfirst, mrest) = m.split_once('\n').expect("first line");
    assert_eq!(mrest, rest, "the rows read back unchanged");
    assert_eq!(
        mfirst,
        first.split(" optimise=").next().expect("sweep fields"),
        "the sweep's fields of the first line"
    );
    let (_, header, rows) = read_sweep_csv(&one);
    assert_eq!(
        &header[..8],
        [
            "run",
            "concept",
            "form",
            "frame",
            "road",
            "strut.coilover.stiffness_n_per_m",
            "strut.coilover.damping_n_s_per_m",
            "status"
        ]
    );
    assert!(rows.len() >= 30 && rows.iter().all(|r| r[7] == "ok"));
    // And as Parquet.
    let pq = d.path("merged.parquet");
    sdu(&["sweep", "merge", &one, "--out", &pq]).expect_code(0);
    let bytes = std::fs::read(&pq).expect("parquet");
    assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
    // The optimiser's own Parquet file carries the search's facts in its metadata.
    let own = d.path("own.parquet");
    sdu(&args(QC, &["--max-evals", "30", "--out", &own])).expect_code(0);
    let text = String::from_utf8_lossy(&std::fs::read(&own).expect("own")).into_owned();
    assert!(
        text.contains("sdu-sweep.optimise.objective")
            && text.contains("min:peak_body_acceleration_m_s2"),
        "metadata"
    );
    // Resumed from the Parquet file, the search reads its 30 rows, runs none, and writes the
    // CSV the uninterrupted search writes, byte for byte.
    let from_parquet = d.path("r.csv");
    let r = sdu(&args(
        QC,
        &[
            "--max-evals",
            "30",
            "--out",
            &from_parquet,
            "--resume",
            &own,
            "--format",
            "json",
        ],
    ));
    r.expect_code(0);
    let j = r.json();
    assert_eq!(
        (j["resumed"].as_u64(), j["evaluated"].as_u64()),
        (Some(30), Some(0)),
        "{j}"
    );
    let whole = d.path("whole.csv");
    sdu(&args(QC, &["--max-evals", "30", "--out", &whole])).expect_code(0);
    assert_eq!(
        std::fs::read(&from_parquet).expect("resumed"),
        std::fs::read(&whole).expect("whole")
    );
    // A damaged one is refused, naming it.
    let damaged = d.path("damaged.parquet");
    std::fs::write(&damaged, b"PAR1 not really").expect("write");
    bad_input(
        &args(
            QC,
            &[
                "--max-evals",
                "30",
                "--out",
                &d.path("r2.csv"),
                "--resume",
                &damaged,
            ],
        ),
        &["--resume", "damaged.parquet", "Parquet"],
    );
}

/// `text` (a search's CSV) cut after its first `k` rows, its first line marked as an
/// interrupted file of those rows (what a killed search leaves).
fn cut(text: &str, k: usize) -> String {
    let mut lines = text.lines();
    let first = lines.next().expect("first line");
    let header = lines.next().expect("header");
    let (sweep, facts) = first.split_once(" optimise=").expect("facts");
    let sweep: Vec<String> = sweep
        .split(' ')
        .map(|f| match f.split_once('=') {
            Some(("runs", _)) => format!("runs=0..{k}"),
            Some(("total", _)) => format!("total={k}"),
            Some(("state", _)) => format!("state=interrupted done=0..{k}"),
            _ => f.to_string(),
        })
        .collect();
    let mut out = format!("{} optimise={facts}\n{header}\n", sweep.join(" "));
    for l in lines.take(k) {
        out.push_str(l);
        out.push('\n');
    }
    out
}

#[test]
fn resume_takes_the_rows_of_the_file_and_gives_the_uninterrupted_search() {
    let d = TempDir::new("opt-resume");
    let full = d.path("full.csv");
    let r = sdu(&args(
        QC,
        &["--max-evals", "48", "--out", &full, "--format", "json"],
    ));
    r.expect_code(0);
    let whole = r.json();
    let n = whole["evaluations"].as_u64().expect("n") as usize;
    let full_text = std::fs::read_to_string(&full).expect("full");

    // Cut after 20 rows, resumed into the same file: 20 read, the rest run, the same file.
    let part = d.file_arg("part.csv", &cut(&full_text, 20));
    let r = sdu(&args(
        QC,
        &[
            "--max-evals",
            "48",
            "--out",
            &part,
            "--resume",
            "--format",
            "json",
        ],
    ));
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["resumed"], 20, "{j}");
    assert_eq!(j["evaluated"].as_u64(), Some(n as u64 - 20), "{j}");
    assert_eq!(j["best"], whole["best"]);
    assert_eq!(std::fs::read_to_string(&part).expect("part"), full_text);

    // Resumed from the complete file: nothing evaluated, the same file.
    let again = d.path("again.csv");
    let r = sdu(&args(
        QC,
        &[
            "--max-evals",
            "48",
            "--out",
            &again,
            "--resume",
            &full,
            "--format",
            "json",
        ],
    ));
    r.expect_code(0);
    assert_eq!(r.json()["evaluated"], 0);
    assert_eq!(r.json()["resumed"].as_u64(), Some(n as u64));
    assert_eq!(std::fs::read_to_string(&again).expect("again"), full_text);

    // A larger budget goes on with the same search: its first rows are the file's.
    let more = d.path("more.csv");
    let r = sdu(&args(
        QC,
        &[
            "--max-evals",
            "90",
            "--out",
            &more,
            "--resume",
            &full,
            "--format",
            "json",
        ],
    ));
    r.expect_code(0);
    assert_eq!(r.json()["resumed"].as_u64(), Some(n as u64));
    let more_text = std::fs::read_to_string(&more).expect("more");
    let body = |t: &str| t.lines().skip(1).map(String::from).collect::<Vec<_>>();
    assert_eq!(body(&more_text)[..=n], body(&full_text)[..]);
    let fresh = d.path("fresh.csv");
    sdu(&args(QC, &["--max-evals", "90", "--out", &fresh])).expect_code(0);
    assert_eq!(std::fs::read_to_string(&fresh).expect("fresh"), more_text);
}

#[test]
fn a_file_of_another_search_is_refused_naming_what_differs() {
    let d = TempDir::new("opt-mismatch");
    let full = d.path("full.csv");
    sdu(&args(QC, &["--max-evals", "12", "--out", &full])).expect_code(0);
    let o = d.path("o.csv");
    let resume = |extra: &[&str], needles: &[&str]| {
        let mut a: Vec<String> = QC.iter().map(|s| s.to_string()).collect();
        // Replace an option of QC where `extra` gives it again (clap takes the last, and
        // --param/--constraint repeat: those are given whole in `extra`).
        a.extend(extra.iter().map(|s| s.to_string()));
        a.extend(["--out".into(), o.clone(), "--resume".into(), full.clone()]);
        bad_input(&a, needles);
    };
    resume(
        &["--seed", "2"],
        &["--resume", "seed: the file's 1, this search's 2", "--seed"],
    );
    resume(
        &["--maximize"],
        &[
            "objective: the file's min:peak_body_acceleration_m_s2",
            "--objective",
        ],
    );
    resume(
        &["--constraint", "max_stroke_m<=0.01"],
        &[
            "constraints: the file's max_stroke_m<=0.006, this search's max_stroke_m<=0.006;max_stroke_m<=0.01",
            "--constraint",
        ],
    );
    resume(
        &["--param", "unit.sprung_mass_kg=150..250"],
        &["keys:", "--param"],
    );
    resume(
        &["--set", "unit.sprung_mass_kg=200"],
        &["configuration:", "--config, --set"],
    );
    resume(&["--speed", "1.0"], &["evaluator:", "--evaluator"]);
    // Not an optimiser's file: a sweep's.
    let sweep = d.path("sweep.csv");
    sdu(&[
        "sweep",
        "--concept",
        "coilover",
        "--duration",
        "0.3",
        "--param",
        "strut.coilover.stiffness_n_per_m=20000..60000:2",
        "--no-progress",
        "--out",
        &sweep,
    ])
    .expect_code(0);
    bad_input(
        &args(QC, &["--out", &o, "--resume", &sweep]),
        &["--resume", "a sweep's file, not an optimiser's"],
    );
    bad_input(
        &args(QC, &["--out", &o, "--resume", &d.path("missing.csv")]),
        &["--resume", "cannot read it"],
    );
    assert!(!std::path::Path::new(&o).exists());
}

/// The bump search of the SIL tests: orifice and plunger travel, peak body acceleration at
/// the front-left corner with both wheels over the bump in contact (the right wheels are
/// on the flat) and the vehicle over the bump at all (see docs/optimise.md).
const BUMP: &[&str] = &[
    "optimise",
    "--evaluator",
    "sil",
    "--scenario",
    "bump",
    "--param",
    "strut.oleo.orifice_radius_m=0.0005..0.005",
    "--param",
    "plunger.travel_m=0.001..0.004",
    "--objective",
    "oleo_peak_body_az_fl_m_s2",
    "--constraint",
    "oleo_min_contact_fl_n>0",
    "--constraint",
    "oleo_min_contact_rl_n>0",
    "--constraint",
    "rigid_peak_body_az_fl_m_s2>=1",
    "--no-progress",
];

/// The arguments of a summary's `reproduce:` command (after `sdu`), its output at `dir`.
fn reproduction_args(rep: &str, dir: &str) -> Vec<String> {
    rep.split_whitespace()
        .skip(1)
        .map(|w| if w == "DIR" { dir.into() } else { w.into() })
        .collect()
}

/// The SIL metrics of `sdu sil --format json` (its one scenario).
fn sil_metrics(args: &[String]) -> Value {
    let r = sdu(args);
    assert!(r.code == 0 || r.code == 1, "{}", r.stderr);
    r.json()["scenarios"][0]["metrics"].clone()
}

#[test]
fn a_sil_search_is_reproduced_by_sdu_sil_at_the_point_it_reports() {
    let d = TempDir::new("opt-sil");
    let out = d.path("bump.csv");
    let r = sdu(&args(
        BUMP,
        &["--max-evals", "8", "--out", &out, "--format", "json"],
    ));
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["evaluator"], "sil");
    assert_eq!(j["scenario"], "bump");
    let best = &j["best"];
    let rep = best["reproduce"].as_str().expect("reproduce");
    let mut words = reproduction_args(rep, &d.arg("sil"));
    assert_eq!(words[..5], ["sil", "--scenario", "bump", "--seed", "1"]);
    words.extend(["--format".into(), "json".into()]);
    let m = sil_metrics(&words);
    assert_eq!(
        m["oleo_peak_body_az_fl_m_s2"].as_f64(),
        best["objective"].as_f64(),
        "{rep}"
    );
    for c in best["constraints"].as_array().expect("constraints") {
        let name = c["metric"].as_str().expect("metric");
        assert_eq!(m[name].as_f64(), c["value"].as_f64(), "{name}: {rep}");
    }
}

/// A search over two scenarios: the objective one's figure, a constraint the other's; each
/// figure named `SCENARIO.FIGURE`, and the point reproduced by `sdu sil` over both.
#[test]
fn a_search_over_two_scenarios_is_reproduced_by_sdu_sil_over_both() {
    let d = TempDir::new("opt-two");
    let out = d.path("two.csv");
    let r = sdu(&[
        "optimise",
        "--scenario",
        "bump,twist",
        "--param",
        "strut.oleo.orifice_radius_m=0.0015..0.004",
        "--objective",
        "bump.oleo_peak_body_az_fl_m_s2",
        "--constraint",
        "twist.criteria_held>=1",
        "--constraint",
        "bump.oleo_min_contact_fl_n>0",
        "--max-evals",
        "4",
        "--no-progress",
        "--out",
        &out,
        "--format",
        "json",
    ]);
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["scenario"], "bump+twist");
    let best = &j["best"];
    let rep = best["reproduce"].as_str().expect("reproduce");
    let mut words = reproduction_args(rep, &d.arg("sil"));
    assert_eq!(words[..3], ["sil", "--scenario", "bump,twist"], "{rep}");
    words.extend(["--format".into(), "json".into()]);
    let s = sdu(&words);
    assert!(s.code == 0 || s.code == 1, "{}", s.stderr);
    let sil = s.json();
    let scenarios = sil["scenarios"].as_array().expect("scenarios");
    let names: Vec<&str> = scenarios
        .iter()
        .map(|x| x["scenario"].as_str().unwrap_or(""))
        .collect();
    assert_eq!(names, ["bump", "twist"]);
    let figure = |name: &str| -> Option<f64> {
        let (scenario, metric) = name.split_once('.')?;
        let o = scenarios.iter().find(|x| x["scenario"] == scenario)?;
        match metric {
            "criteria_held" => o["criteria"]
                .as_array()
                .map(|c| c.iter().filter(|c| c["pass"] == true).count() as f64),
            _ => o["metrics"][metric].as_f64(),
        }
    };
    assert_eq!(
        figure("bump.oleo_peak_body_az_fl_m_s2"),
        best["objective"].as_f64(),
        "{rep}"
    );
    for c in best["constraints"].as_array().expect("constraints") {
        let name = c["metric"].as_str().expect("metric");
        assert_eq!(figure(name), c["value"].as_f64(), "{name}: {rep}");
    }
    // The file's columns carry the scenario's name, and the totals.
    let text = std::fs::read_to_string(&out).expect("file");
    let header = text.lines().nth(1).expect("columns");
    for col in [
        "bump.oleo_min_contact_fl_n",
        "twist.pass",
        "pass",
        "criteria_held",
    ] {
        assert!(header.split(',').any(|h| h == col), "{col} not in {header}");
    }
}

/// A scenario named twice, or `all` beside a name, is refused before anything runs.
#[test]
fn a_scenario_list_naming_one_twice_is_refused() {
    let d = TempDir::new("opt-twice");
    let out = d.path("x.csv");
    for (list, says) in [
        ("bump,Bump", "`bump` is named twice"),
        ("all,twist", "`all` already names every scenario"),
    ] {
        bad_input(
            &[
                "optimise",
                "--scenario",
                list,
                "--param",
                "plunger.travel_m=0.001..0.004",
                "--objective",
                "x",
                "--out",
                &out,
            ],
            &["--scenario", says],
        );
        bad_input(
            &["sil", "--scenario", list, "--out", &d.arg("sil")],
            &["--scenario", says],
        );
    }
    assert!(!std::path::Path::new(&out).exists());
}

/// The answer docs/optimise.md reports for the real question (`## The real question`):
/// its best point and its figures, as the optimiser printed them.
const REPORTED_ORIFICE_M: &str = "0.0005032844102523213";
const REPORTED_TRAVEL_M: &str = "0.00233831463825539";
const REPORTED_PEAK_M_S2: f64 = 17.280414399744465;
const REPORTED_MIN_CONTACT_FL_N: f64 = 1250.8693482513777;
const REPORTED_MIN_CONTACT_RL_N: f64 = 1133.174952599147;

#[test]
fn the_reported_answer_to_the_real_question_is_reproduced_by_sdu_sil() {
    let d = TempDir::new("opt-answer");
    let words: Vec<String> = [
        "sil",
        "--scenario",
        "bump",
        "--seed",
        "1",
        "--out",
        &d.arg("sil"),
        "--format",
        "json",
        "--set",
        &format!("strut.oleo.orifice_radius_m={REPORTED_ORIFICE_M}"),
        "--set",
        &format!("plunger.travel_m={REPORTED_TRAVEL_M}"),
    ]
    .map(String::from)
    .to_vec();
    let r = sdu(&words);
    // Every criterion of the bump holds at the reported point.
    r.expect_code(0);
    let m = &r.json()["scenarios"][0]["metrics"];
    // Exact: the same configuration, the same seed, the same deterministic run.
    assert_eq!(
        m["oleo_peak_body_az_fl_m_s2"].as_f64(),
        Some(REPORTED_PEAK_M_S2)
    );
    assert_eq!(
        m["oleo_min_contact_fl_n"].as_f64(),
        Some(REPORTED_MIN_CONTACT_FL_N)
    );
    assert_eq!(
        m["oleo_min_contact_rl_n"].as_f64(),
        Some(REPORTED_MIN_CONTACT_RL_N)
    );
    // Below the rigid vehicle's peak (the bump's assumed criterion, which the thesis unit fails).
    assert!(REPORTED_PEAK_M_S2 < m["rigid_peak_body_az_fl_m_s2"].as_f64().expect("rigid"));
}

#[test]
#[ignore = "the whole search of docs/optimise.md (288 SIL runs, 2-5 min on 2 cores); run: cargo test -p sdu-cli --test e2e optimise::the_real_question -- --ignored"]
fn the_real_question_search_reports_the_documented_answer() {
    let d = TempDir::new("opt-real");
    let out = d.path("bump-opt.csv");
    let r = sdu(&args(
        BUMP,
        &[
            "--max-evals",
            "300",
            "--seed",
            "1",
            "--out",
            &out,
            "--format",
            "json",
        ],
    ));
    r.expect_code(0);
    let j = r.json();
    let best = &j["best"];
    assert_eq!(best["feasible"], true);
    assert_eq!(best["objective"].as_f64(), Some(REPORTED_PEAK_M_S2));
    assert_eq!(
        best["params"]["strut.oleo.orifice_radius_m"].as_f64(),
        REPORTED_ORIFICE_M.parse().ok()
    );
    assert_eq!(
        best["params"]["plunger.travel_m"].as_f64(),
        REPORTED_TRAVEL_M.parse().ok()
    );
}

#[test]
fn sigint_keeps_the_rows_so_far_and_resume_gives_the_uninterrupted_search() {
    use std::process::{Command, Stdio};
    let d = TempDir::new("opt-sigint");
    let out = d.path("int.csv");
    // A budget far beyond what runs before the interrupt; the rows so far reach --out
    // after 5 s (the first checkpoint), then SIGINT.
    let output = shared(|| {
        let mut child = Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args(args(BUMP, &["--max-evals", "2000", "--out", &out]))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start sdu optimise");
        let t0 = std::time::Instant::now();
        while !std::path::Path::new(&out).exists() {
            if t0.elapsed().as_secs() > 300 {
                let _ = child.kill();
                let _ = child.wait();
                panic!("no checkpoint written");
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        let killed = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .expect("kill");
        assert!(killed.success());
        child.wait_with_output().expect("exit")
    });
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("--resume"), "{stderr}");
    let (first, _, rows) = read_sweep_csv(&out);
    assert!(first.contains("state=interrupted"), "{first}");
    let k = rows.len();
    assert!(k > 0);
    // Resumed with a budget of 12: the same file as the uninterrupted search of 12.
    let budget = "12";
    let r = sdu(&args(
        BUMP,
        &[
            "--max-evals",
            budget,
            "--out",
            &out,
            "--resume",
            "--format",
            "json",
        ],
    ));
    r.expect_code(0);
    let resumed = r.json()["resumed"].as_u64().expect("resumed") as usize;
    assert!(resumed > 0 && resumed <= k, "{resumed} of {k}");
    let fresh = d.path("fresh.csv");
    sdu(&args(BUMP, &["--max-evals", budget, "--out", &fresh])).expect_code(0);
    assert_eq!(
        std::fs::read_to_string(&out).expect("resumed"),
        std::fs::read_to_string(&fresh).expect("fresh")
    );
}

/// A design search with a closed-form optimum: the largest VEC200 torque limit whose peak
/// motor torque the gearbox still takes, `T = T_rated,out/(i·η)` (61.53 N·m/(20 × 0.82) =
/// 3.7518 N·m, App. R): the constraint active at the optimum, within 0.2 %, and the
/// reported point reproduced by `sdu design checks`.
#[test]
fn a_design_search_finds_the_torque_limit_the_gearbox_takes() {
    let d = TempDir::new("opt-design");
    let out = d.path("torque.csv");
    let overlay = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../configs/improved-drive.toml"
    );
    // The search, as the resume below repeats it.
    let search = |extra: &[&str]| {
        let mut a = vec![
            "optimise",
            "--evaluator",
            "design",
            "--config",
            overlay,
            "--param",
            "drive.controller.torque_limit_n_m=1..14",
            "--maximize",
            "--objective",
            "check.gearbox.motor_peak_torque.demand",
            "--constraint",
            "check.gearbox.motor_peak_torque.margin_pct>=0",
            "--max-evals",
            "150",
            "--no-progress",
            "--format",
            "json",
            "--out",
            &out,
        ];
        a.extend_from_slice(extra);
        sdu(&a)
    };
    let r = search(&[]);
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["evaluator"], "design");
    let best = &j["best"];
    assert_eq!(best["feasible"], true, "{j}");
    let t = best["params"]["drive.controller.torque_limit_n_m"]
        .as_f64()
        .expect("point");
    let exact = 61.53 / (20.0 * 0.82);
    assert!((t / exact - 1.0).abs() < 2e-3, "{t} against {exact}");
    assert!(t <= exact * (1.0 + 1e-12), "the constraint holds: {t}");
    // `sdu design checks` at the point: the same demand.
    let c = sdu(&[
        "design",
        "checks",
        "--config",
        overlay,
        "--set",
        &format!("drive.controller.torque_limit_n_m={t}"),
        "--format",
        "json",
    ]);
    let checks = c.json();
    let k = checks["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .find(|k| k["key"] == "gearbox.motor_peak_torque")
        .cloned()
        .expect("the check");
    assert_eq!(k["status"], "PASS");
    assert_eq!(k["demand"].as_f64(), best["objective"].as_f64(), "{k}");
    // Resumed from its own file: every row read, none run again, the same best.
    let again = search(&["--resume"]);
    again.expect_code(0);
    let a = again.json();
    assert_eq!(a["evaluated"], 0, "{a}");
    assert_eq!(a["resumed"], j["evaluations"]);
    assert_eq!(a["best"]["params"], best["params"]);
    // And its file merges to Parquet (the `evaluator` column typed as a category).
    let pq = d.path("torque.parquet");
    sdu(&["sweep", "merge", &out, "--out", &pq]).expect_code(0);
}
