//! The bad-input matrix: every subcommand given input it must refuse. Each case must exit 2
//! with nothing on stdout, one `error:` message that names the place (file and line, key,
//! option) and the allowed values, a message of bounded length (no value echoed whole), and
//! nothing written: the case's directory holds afterwards exactly the files it held before.
//!
//! `{D}` in an argument is the case's own temporary directory, prepared with the files of
//! [`prepare`].

use crate::common::{TempDir, sdu};
use std::collections::BTreeMap;
use std::path::Path;

/// One case: the arguments and the texts the message must contain.
struct Case {
    args: &'static [&'static str],
    needles: &'static [&'static str],
}

const fn case(args: &'static [&'static str], needles: &'static [&'static str]) -> Case {
    Case { args, needles }
}

/// The inputs the cases refer to, written into each case's directory.
fn prepare(d: &TempDir) {
    d.file(
        "unknown.toml",
        "[unit]\nsprung_mass_kg = 250.0\nnonsense_kg = 1.0\n",
    );
    d.file("wrongtype.toml", "vehicle = [1, 2]\n");
    d.file("range.toml", "[unit]\nsprung_mass_kg = 0.5\n");
    d.file("syntax.toml", "[unit\nsprung_mass_kg = 1\n");
    d.file(
        "dup.toml",
        "[unit]\nsprung_mass_kg = 200.0\nsprung_mass_kg = 210.0\n",
    );
    d.file("string.toml", "[unit]\nsprung_mass_kg = \"heavy\"\n");
    d.file("choice.toml", "[control.damping]\nlaw = \"soft\"\n");
    d.file("big.toml", &"# padding\n".repeat(120_000));
    std::fs::write(d.0.join("nonutf8.toml"), b"\xff\xfe[unit]\n").expect("write");
    d.file("notmcap.mcap", "not an MCAP file");
    d.file("badcmd.txt", "1s:start; 2x:stop\n");
    d.file("lostcmd.txt", "1s:jump\n");
    d.file("fastcmd.txt", "0s:vx=0\n1s:vx=1e308\n");
    d.file("twicecmd.txt", "1s:vx=0.2; 1s:vx=0.3\n");
    d.file("afile", "KEEP\n");
    d.file("empty.toml", "");
    // A bench record in kilometres (a stroke column written in the wrong unit, ×10⁶).
    let km: String = (0..40)
        .map(|i| {
            format!(
                "{},{},0\n",
                f64::from(i) * 1e-3,
                5e3 * (f64::from(i) * 0.1).sin()
            )
        })
        .collect();
    d.file("km.csv", &format!("time_s,stroke_m,force_n\n{km}"));
    d.file("okcmd.txt", "1s:vx=0.1\n");
    d.file("shard.csv", "KEEP\n");
    std::fs::create_dir_all(d.0.join("adir")).expect("mkdir");
}

/// Every file under `dir` with its contents.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(p) = stack.pop() {
        for e in std::fs::read_dir(&p).expect("read dir").flatten() {
            let path = e.path();
            if path.is_dir() {
                out.insert(format!("{}/", path.display()), Vec::new());
                stack.push(path);
            } else {
                out.insert(
                    path.display().to_string(),
                    std::fs::read(&path).unwrap_or_default(),
                );
            }
        }
    }
    out
}

const CASES: &[Case] = &[
    // --- a degenerate model: refused at once, not an eigenvalue iteration without end
    case(
        &[
            "frequency",
            "--concept",
            "oleo",
            "--set",
            "unit.unsprung_mass_kg=1e-300",
        ],
        &["modes could not be found", "degenerate"],
    ),
    // --- configuration files (every command loads them the same way; `config show` here)
    case(
        &["config", "show", "--config", "{D}/missing.toml"],
        &["{D}/missing.toml", "cannot read"],
    ),
    case(
        &["config", "show", "--config", "{D}/adir"],
        &["{D}/adir", "is a directory", "at most 1048576 bytes"],
    ),
    case(
        &["config", "show", "--config", "{D}/nonutf8.toml"],
        &["nonutf8.toml:1", "not UTF-8"],
    ),
    case(
        &["config", "show", "--config", "{D}/big.toml"],
        &["big.toml", "at most 1048576 bytes"],
    ),
    case(
        &["config", "show", "--config", "/dev/zero"],
        &["/dev/zero", "at most 1048576 bytes"],
    ),
    case(
        &["config", "show", "--config", "{D}/unknown.toml"],
        &["unknown.toml:3", "`unit.nonsense_kg`", "sdu config schema"],
    ),
    case(
        &["config", "show", "--config", "{D}/wrongtype.toml"],
        &[
            "wrongtype.toml:1",
            "`vehicle` must be a table",
            "found an array",
        ],
    ),
    case(
        &["config", "show", "--config", "{D}/range.toml"],
        &[
            "range.toml:2",
            "`unit.sprung_mass_kg`",
            "1 <= value <= 100000 [kg]",
        ],
    ),
    case(
        &["config", "show", "--config", "{D}/syntax.toml"],
        &["syntax.toml:1", "TOML syntax error"],
    ),
    case(
        &["config", "show", "--config", "{D}/dup.toml"],
        &["dup.toml:3", "duplicate key"],
    ),
    case(
        &["config", "show", "--config", "{D}/string.toml"],
        &["string.toml:2", "must be a number [kg]", "found a string"],
    ),
    case(
        &["config", "show", "--config", "{D}/choice.toml"],
        &[
            "choice.toml:2",
            "`control.damping.law`",
            "passive",
            "sh-add",
        ],
    ),
    // --- --set (every command; the grammar and the checks are one)
    case(
        &["config", "show", "--set", "unit.sprung_mass_kg"],
        &["--set unit.sprung_mass_kg", "expected key=value"],
    ),
    case(
        &["config", "show", "--set", "unit.nonsense=1"],
        &["--set unit.nonsense=1", "unknown key", "sdu config schema"],
    ),
    case(
        &["config", "show", "--set", "unit.sprung_mass_kg=0"],
        &["--set unit.sprung_mass_kg=0", "1 <= value <= 100000 [kg]"],
    ),
    case(
        &["config", "show", "--set", "unit.sprung_mass_kg=NaN"],
        &["--set unit.sprung_mass_kg=NaN", "1 <= value <= 100000"],
    ),
    case(
        &["config", "show", "--set", "unit.sprung_mass_kg=inf"],
        &[
            "--set unit.sprung_mass_kg=inf",
            "finite",
            "1 <= value <= 100000",
        ],
    ),
    case(
        &["config", "show", "--set", "unit.sprung_mass_kg=true"],
        &[
            "`unit.sprung_mass_kg` must be a number [kg]",
            "found a boolean",
        ],
    ),
    case(
        &["config", "show", "--set", "control.damping.law=soft"],
        &["`control.damping.law`", "passive", "sh-add"],
    ),
    case(
        &["config", "show", "--set", "control.damping.law=3"],
        &["`control.damping.law`", "passive"],
    ),
    case(
        &["config", "show", "--set", "control.accel.fitted=2"],
        &["`control.accel.fitted`", "false, true"],
    ),
    case(
        &["design", "all", "--set", "vehicle.mass_kg=1e-300"],
        &[
            "--set vehicle.mass_kg=1e-300",
            "unit.sprung_mass_kg",
            "1 <= value <= 100000",
        ],
    ),
    case(
        &[
            "sil",
            "--scenario",
            "bump",
            "--out",
            "{D}/sil",
            "--set",
            "sil.adc.bits=99",
        ],
        &["--set sil.adc.bits=99", "0 <= value <= 24 [bit]"],
    ),
    case(
        &[
            "report",
            "--out",
            "{D}/rep",
            "--set",
            "unit.sprung_mass_kg=0",
        ],
        &["--set unit.sprung_mass_kg=0", "1 <= value <= 100000"],
    ),
    case(
        &["report", "--out", "{D}/rep", "--config", "{D}/missing.toml"],
        &["{D}/missing.toml"],
    ),
    // --- simulate: options, the floor grammar and its ranges
    case(
        &["simulate", "--concept", "bogus"],
        &[
            "--concept",
            "bogus",
            "coilover, airspring, servo, hydropneumatic, oleo",
        ],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "bump:10"],
        &[
            "--road `bump:10`",
            "`road.bump.height_m`",
            "0 < value <= 1 [m]",
        ],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "bump:1e308"],
        &[
            "--road `bump:1e308`",
            "`road.bump.height_m`",
            "0 < value <= 1 [m]",
        ],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "bump:0.01:0"],
        &["`road.bump.length_m`", "0.001 <= value <= 100 [m]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "step:-0.5"],
        &["`road.step.height_m`", "-0.1 <= value <= 0.1 [m]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "step:0.01:0"],
        &["`road.step.rise_m`", "1e-4 <= value <= 10 [m]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "sine:0"],
        &["`road.sine.amplitude_m`", "0 < value <= 0.5 [m]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "sine:0.005:1e9"],
        &["`road.sine.wavelength_m`", "0.001 <= value <= 1000 [m]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "ramp:1:0"],
        &["`road.ramp.length_m`", "0.001 <= value <= 1000 [m]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "ramp:5"],
        &["`road.ramp.height_m`", "-1 <= value <= 1 [m]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "iso8608:Z"],
        &["--road", "iso8608:Z", "classes A, B, C, D, E, F, G, H"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "iso8608:B:-1"],
        &["--road", "seed `-1`", "non-negative integer"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "cobbles"],
        &["--road", "unknown road kind `cobbles`", "bump[:H[:L]]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "bump:x"],
        &["--road", "parameter 1 `x`", "bump[:H[:L]]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--road", "bump:1:2:3"],
        &["--road", "at most 2 parameters"],
    ),
    // --- simulate: the load and actuator scripts
    case(
        &["simulate", "--concept", "oleo", "--load", "0.1s:-1000kg"],
        &[
            "--load",
            "-750 kg",
            "1 <= value <= 100000 [kg]",
            "unit.sprung_mass_kg",
        ],
    ),
    case(
        &["simulate", "--concept", "oleo", "--load", "0.1s:+1e308kg"],
        &["--load", "1e308 kg", "1 <= value <= 100000 [kg]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--load", "0.1s:=0kg"],
        &["--load", "0 kg", "1 <= value <= 100000 [kg]"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--duration",
            "1",
            "--load",
            "5s:+1kg",
        ],
        &["--load", "at 5 s", "after the end of the run (1 s)"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--load",
            "0.1s:+1kg;0.1s:+2kg",
        ],
        &["--load", "two load steps at 0.1 s"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--load", "0.1s:100kg"],
        &["--load", "column 6", "+ (add), - (remove) or = (set)"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--load", "0.1s:+100lb"],
        &["--load", "column 6", "needs the unit kg"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--load", "1:+100kg"],
        &["--load", "column 1", "needs a unit"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--actuate",
            "0.1s:fill=on,fill=off",
        ],
        &["--actuate", "two `fill` commands at 0.1 s"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--actuate",
            "0.1s:vent=on;100ms:vent=off",
        ],
        &["--actuate", "two `vent` commands at 0.1 s"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--duration",
            "1",
            "--actuate",
            "3s:fill=on",
        ],
        &["--actuate", "at 3 s", "after the end of the run (1 s)"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--actuate",
            "0.1s:plunger=100000",
        ],
        &["--actuate", "column 14", "allowed 0 ..= 250 steps"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--actuate",
            "0.1s:valve=on",
        ],
        &[
            "--actuate",
            "unknown actuator `valve`",
            "fill, vent, plunger, stepper",
        ],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--actuate",
            "0.1s:fill=maybe",
        ],
        &["--actuate", "expected `on` or `off`"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "coilover",
            "--actuate",
            "0.1s:fill=on",
        ],
        &["--actuate needs --concept oleo --form physical"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--form",
            "thesis",
            "--actuate",
            "0.1s:fill=on",
        ],
        &[
            "--actuate needs --concept oleo --form physical",
            "thesis form",
        ],
    ),
    // --- simulate: run settings (declared once in sdu-sim)
    case(
        &["simulate", "--concept", "oleo", "--speed", "0"],
        &["--speed 0", "0 < value <= 20 [m/s]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--speed", "1e308"],
        &["--speed 1e308", "0 < value <= 20 [m/s]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--speed", "NaN"],
        &["--speed NaN", "0 < value <= 20 [m/s]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--duration", "0"],
        &["--duration 0", "0 < value <= 3600 [s]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--duration", "-1"],
        &["--duration -1", "0 < value <= 3600 [s]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--duration", "1e9"],
        &["--duration 1e9", "0 < value <= 3600 [s]"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--sample-rate",
            "1e6",
            "--duration",
            "20",
        ],
        &[
            "4.48 GB",
            "budget of 1.07 GB",
            "--sample-rate",
            "--duration",
            "239674 Hz",
        ],
    ),
    case(
        &["simulate", "--concept", "oleo", "--sample-rate", "1"],
        &["--sample-rate 1", "10 <= value <= 1e6 [Hz]"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--rtol", "0"],
        &["--rtol 0", "1e-13 <= value <= 0.01"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--frame", "3dof"],
        &["--frame", "3dof", "1dof, 2dof"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--form", "bogus"],
        &["--form", "thesis, physical"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--method", "bogus"],
        &["--method", "dopri5, dop853"],
    ),
    case(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--out",
            "{D}/sim",
            "--road",
            "bump:10",
        ],
        &["`road.bump.height_m`"],
    ),
    // --- compare
    case(
        &["compare", "--road", "bump:10"],
        &["--road `bump:10`", "`road.bump.height_m`"],
    ),
    case(
        &["compare", "--duration", "1e9"],
        &["--duration 1e9", "0 < value <= 3600 [s]"],
    ),
    case(&["compare", "--frame", "bogus"], &["--frame", "1dof, 2dof"]),
    case(
        &["compare", "--speed", "-1"],
        &["--speed -1", "0 < value <= 20 [m/s]"],
    ),
    case(
        &["compare", "--out", "{D}/cmp", "--sample-rate", "5"],
        &["--sample-rate 5", "10 <= value <= 1e6 [Hz]"],
    ),
    // --- strut static
    case(
        &["strut", "static", "--load", "1e308kg"],
        &[
            "invalid value '1e308kg' for '--load",
            "1 <= value <= 100000 [kg]",
            "unit.sprung_mass_kg",
        ],
    ),
    case(
        &["strut", "static", "--load", "0kg"],
        &[
            "invalid value '0kg' for '--load",
            "1 <= value <= 100000 [kg]",
        ],
    ),
    case(
        &["strut", "static", "--load", "150..1e6kg"],
        &[
            "invalid value '150..1e6kg' for '--load",
            "1 <= value <= 100000 [kg]",
        ],
    ),
    case(
        &["strut", "static", "--load", "350..150kg"],
        &["invalid value '350..150kg' for '--load", "must rise"],
    ),
    case(
        &["strut", "static", "--load", "150..350kg", "--points", "1"],
        &["--points 1", "2 ..= 1000"],
    ),
    case(
        &["strut", "static", "--height", "1"],
        &["--height 1", "strut.oleo.stroke_max_m"],
    ),
    case(
        &["strut", "static", "--height", "-1"],
        &["--height -1", "strut.oleo.stroke_max_m"],
    ),
    case(
        &["strut", "static", "--gas-mass", "-1"],
        &["--gas-mass -1", "0 < value <= 1 kg"],
    ),
    case(
        &["strut", "static", "--load", "250"],
        &["invalid value '250' for '--load", "give kg"],
    ),
    // --- design
    case(
        &["design", "bogus"],
        &["bogus", "drive, gearbox", "checks, all"],
    ),
    case(
        &["design", "all", "--method", "bogus"],
        &["--method", "thesis, physical"],
    ),
    case(
        &["design", "all", "--motors", "{D}/missing.csv"],
        &["{D}/missing.csv"],
    ),
    case(
        &["design", "all", "--merit", "{D}/missing.csv"],
        &["{D}/missing.csv"],
    ),
    case(
        &["design", "all", "--motor-table", "{D}/badcmd.txt"],
        &["{D}/badcmd.txt", "line 1"],
    ),
    // --- sweep (grid, options; the merge and its shards have their own tests)
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "nonsense",
        ],
        &["--param nonsense", "KEY=LO..HI:N or KEY=A,B,C"],
    ),
    // No metric of a coil-over run reads samples: the sample rate cannot apply.
    case(
        &[
            "sweep",
            "--concept",
            "coilover",
            "--out",
            "{D}/s.csv",
            "--param",
            "strut.coilover.stiffness_n_per_m=20000..40000:2",
            "--sample-rate",
            "1000",
        ],
        &[
            "--sample-rate has no effect here",
            "--concept oleo --form physical",
        ],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.nonsense_kg=1..2:3",
        ],
        &["--param unit.nonsense_kg=1..2:3", "unknown key"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.sprung_mass_kg=300..200:3",
        ],
        &[
            "--param unit.sprung_mass_kg=300..200:3",
            "HI must not be below LO",
        ],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.sprung_mass_kg=200..300:0",
        ],
        &["N must be >= 1"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.sprung_mass_kg=0..300:3",
        ],
        &["`unit.sprung_mass_kg`", "1 <= value <= 100000"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "road.bump.height_m=0.01..10:3",
        ],
        &["`road.bump.height_m`", "0 < value <= 1"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.sprung_mass_kg=200..300:3",
            "--shard",
            "0/4",
        ],
        &["invalid value '0/4' for '--shard", "1 <= I <= N"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.sprung_mass_kg=200..300:3",
            "--shard",
            "5/4",
        ],
        &["invalid value '5/4' for '--shard", "1 <= I <= N"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.sprung_mass_kg=200..300:3",
            "--constraint",
            "bogus",
        ],
        &["invalid value 'bogus' for '--constraint", "METRIC<=VALUE"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.sprung_mass_kg=200..300:3",
            "--objective",
            "bogus",
        ],
        &["unknown metric `bogus`", "peak_body_acceleration_m_s2"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--random",
            "0",
            "--param",
            "unit.sprung_mass_kg=200..300:3",
        ],
        &["--random 0", "at least 1 run"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.sprung_mass_kg=200..300:3",
            "--road",
            "bump:10",
        ],
        &["--road bump:10", "`road.bump.height_m`"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--out",
            "{D}/s.csv",
            "--param",
            "unit.sprung_mass_kg=200..300:3",
            "--duration",
            "0",
        ],
        &["--duration 0", "0 < value <= 3600 [s]"],
    ),
    case(
        &[
            "sweep",
            "merge",
            "--out",
            "{D}/merged.csv",
            "{D}/missing.csv",
        ],
        &["{D}/missing.csv"],
    ),
    // --- sil, report
    case(
        &["sil", "--scenario", "bogus", "--out", "{D}/sil"],
        &[
            "invalid value 'bogus' for '--scenario",
            "bump, twist, load-change",
            "faults, all",
        ],
    ),
    case(
        &[
            "sil",
            "--scenario",
            "bump",
            "--seed",
            "-1",
            "--out",
            "{D}/sil",
        ],
        &["--seed", "-1"],
    ),
    // --- io, run, hil, replay
    case(
        &["io", "map", "--format", "bogus"],
        &["--format", "text, markdown, json, csv"],
    ),
    case(
        &["io", "read", "--io", "http://localhost:502"],
        &[
            "invalid value 'http://localhost:502' for '--io",
            "modbus://HOST:PORT",
        ],
    ),
    case(
        &["io", "read", "--io", "modbus://localhost:notaport"],
        &["port `notaport`", "1 ..= 65535"],
    ),
    case(
        &["io", "read", "--io", "modbus://localhost:99999"],
        &["port `99999`", "1 ..= 65535"],
    ),
    case(
        &["io", "read", "--io", "modbus://localhost"],
        &["the port is missing", "modbus://HOST:PORT"],
    ),
    case(
        &["run", "--io", "modbus://127.0.0.1:1", "--rate-hz", "150"],
        &["--rate-hz 150", "multiples of 100 Hz"],
    ),
    case(
        &["run", "--io", "modbus://127.0.0.1:1", "--rate-hz", "0"],
        &["--rate-hz 0", "multiples of 100 Hz"],
    ),
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--udp",
            "0.0.0.0:5000",
        ],
        &["--udp 0.0.0.0:5000", "loopback only"],
    ),
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--commands",
            "{D}/missing.txt",
        ],
        &["--commands {D}/missing.txt"],
    ),
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--commands",
            "{D}/badcmd.txt",
        ],
        &["--commands {D}/badcmd.txt", "column 11", "needs a unit"],
    ),
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--commands",
            "{D}/lostcmd.txt",
        ],
        &["--commands {D}/lostcmd.txt", "jump"],
    ),
    // A speed the controller would clamp without a word, and one axis twice at an instant.
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--commands",
            "{D}/fastcmd.txt",
        ],
        &[
            "--commands {D}/fastcmd.txt",
            "control.limits.max_speed_m_s",
            "allowed: -1.3 ..= 1.3",
        ],
    ),
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--commands",
            "{D}/twicecmd.txt",
        ],
        &["--commands {D}/twicecmd.txt", "given twice at 1 s"],
    ),
    case(
        &["run", "--io", "modbus://127.0.0.1:1", "--duration", "-1"],
        &["--duration -1", "positive"],
    ),
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--record",
            "{D}/adir",
        ],
        &["--record {D}/adir", "is a directory"],
    ),
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--record",
            "{D}/nowhere/run.mcap",
        ],
        &["--record {D}/nowhere/run.mcap", "does not exist"],
    ),
    case(
        &["hil", "serve", "--scenario", "bogus"],
        &[
            "invalid value 'bogus' for '--scenario",
            "bump, twist, load-change",
        ],
    ),
    case(
        &["hil", "serve", "--log-rate-hz", "0"],
        &["--log-rate-hz 0", "positive"],
    ),
    case(
        &["hil", "serve", "--duration", "0"],
        &["--duration 0", "positive"],
    ),
    // An unauthenticated register bank on every interface needs --public (the rule of
    // `run --udp`, one function: `args::loopback_only`).
    case(
        &["hil", "serve", "--listen", "0.0.0.0:0"],
        &[
            "--listen 0.0.0.0:0",
            "Modbus TCP register bank",
            "not authenticated",
            "loopback only (127.0.0.1 or ::1) unless --public is given",
        ],
    ),
    case(
        &["hil", "serve", "--listen", "[::]:0"],
        &["--listen [::]:0", "unless --public is given"],
    ),
    case(
        &["hil", "serve", "--listen", "127.0.0.1:0", "--public"],
        &["--public with --listen 127.0.0.1:0", "applies only"],
    ),
    case(
        &["hil", "serve", "--listen", "notanaddress"],
        &["--listen", "notanaddress"],
    ),
    case(
        &["replay", "{D}/missing.mcap"],
        &["{D}/missing.mcap", "No such file"],
    ),
    case(
        &["replay", "{D}/notmcap.mcap"],
        &["{D}/notmcap.mcap", "not an MCAP recording"],
    ),
    // A device (or a FIFO) is refused by its type, before it is opened or read.
    case(
        &["replay", "/dev/zero"],
        &["/dev/zero", "not a regular file"],
    ),
    case(&["replay", "{D}/adir"], &["{D}/adir", "is a directory"]),
    // --- every output checked (a file, a directory, not an input) before any work or
    // any byte on stdout, by one check shared by every command (`output::check_outputs`)
    case(
        &[
            "hil",
            "serve",
            "--listen",
            "127.0.0.1:0",
            "--log",
            "{D}/adir",
        ],
        &["--log {D}/adir", "is a directory; give a file name"],
    ),
    case(
        &["hil", "serve", "--commands-out", "{D}/adir"],
        &[
            "--commands-out {D}/adir",
            "is a directory; give a file name",
        ],
    ),
    case(
        &["hil", "serve", "--commands-out", "/dev/full"],
        &["--commands-out /dev/full", "not a regular file"],
    ),
    case(
        &["hil", "serve", "--log", "{D}/nowhere/t.csv"],
        &["--log {D}/nowhere/t.csv", "does not exist"],
    ),
    case(
        &[
            "hil",
            "serve",
            "--commands-out",
            "{D}/afile",
            "--log",
            "{D}/afile",
        ],
        &["--commands-out {D}/afile", "the same file as --log"],
    ),
    case(
        &[
            "identify",
            "--data",
            "{D}/afile",
            "--fit",
            "strut.oleo.seal_friction_n",
            "--out",
            "{D}/afile",
        ],
        &["--out {D}/afile", "not a directory", "give a directory"],
    ),
    case(
        &[
            "identify",
            "--data",
            "{D}/afile",
            "--fit",
            "strut.oleo.seal_friction_n",
            "--write-config",
            "{D}/afile",
        ],
        &["--write-config {D}/afile", "the same file as --data"],
    ),
    case(
        &[
            "identify",
            "--data",
            "{D}/afile",
            "--fit",
            "strut.oleo.seal_friction_n",
            "--out",
            "{D}/afile/sub",
        ],
        &["--out {D}/afile/sub", "{D}/afile is not a directory"],
    ),
    case(
        &["run", "--io", "modbus://127.0.0.1:1", "--stats", "{D}/adir"],
        &["--stats {D}/adir", "is a directory"],
    ),
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--commands",
            "{D}/okcmd.txt",
            "--stats",
            "{D}/okcmd.txt",
        ],
        &["--stats {D}/okcmd.txt", "the same file as --commands"],
    ),
    case(
        &["bench-test", "--out", "{D}/adir"],
        &["--out {D}/adir", "is a directory"],
    ),
    case(
        &["bench-test", "--out", "/dev/full"],
        &["--out /dev/full", "not a regular file"],
    ),
    case(
        &[
            "bench-test",
            "--config",
            "{D}/empty.toml",
            "--out",
            "{D}/empty.toml",
        ],
        &["--out {D}/empty.toml", "the same file as --config"],
    ),
    case(
        &["frequency", "--concept", "oleo", "--csv", "{D}/adir"],
        &["--csv {D}/adir", "is a directory"],
    ),
    case(
        &["simulate", "--concept", "oleo", "--out", "{D}/afile"],
        &["--out {D}/afile", "not a directory"],
    ),
    case(
        &["compare", "--out", "{D}/afile/sub"],
        &["--out {D}/afile/sub", "is not a directory"],
    ),
    case(
        &["sil", "--scenario", "bump", "--out", "{D}/afile"],
        &["--out {D}/afile", "not a directory"],
    ),
    case(
        &["report", "--out", "{D}/afile"],
        &["--out {D}/afile", "not a directory"],
    ),
    case(
        &["io", "plc-source", "--out", "{D}/afile"],
        &["--out {D}/afile", "not a directory"],
    ),
    case(
        &["sweep", "merge", "{D}/shard.csv", "--out", "{D}/shard.csv"],
        &["--out {D}/shard.csv", "the same file as a shard"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--param",
            "unit.sprung_mass_kg=200,210",
            "--out",
            "/dev/full",
        ],
        &["--out /dev/full", "not a regular file"],
    ),
    // --- a model's values refused as bad input on every command that builds it (one
    // judgement: `args::from_model_values`), and a stroke beyond the strut's travel refused
    // before anything is integrated
    case(
        &[
            "frequency",
            "--concept",
            "airspring",
            "--set",
            "unit.sprung_mass_kg=2000",
        ],
        &[
            "air spring static load",
            "outside the datasheet table",
            "363 .. 3725 N",
        ],
    ),
    case(
        &[
            "identify",
            "--model",
            "airspring",
            "--data",
            "{D}/km.csv",
            "--fit",
            "strut.airspring.damping_n_s_per_m",
            "--set",
            "unit.sprung_mass_kg=2000",
        ],
        &["air spring static load", "363 .. 3725 N"],
    ),
    case(
        &["bench-test", "--amplitude", "0.04m", "--out", "{D}/b.csv"],
        &[
            "--amplitude 0.04 m",
            "beyond the oleo strut's travel",
            "full extension at -25.0 mm and the compression stop at 18.1 mm",
            "strut.oleo.stroke_max_m",
        ],
    ),
    case(
        &[
            "identify",
            "--data",
            "{D}/km.csv",
            "--fit",
            "strut.oleo.seal_friction_n",
        ],
        &[
            "--data {D}/km.csv",
            "beyond the oleo strut's travel",
            "full extension at -25.0 mm and the compression stop at 18.1 mm",
            "strut.oleo.static_stroke_m",
        ],
    ),
    // --- a value listed twice is refused in every list alike (`sdu_study::plan::first_repeat`)
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--concept",
            "oleo",
            "--param",
            "unit.sprung_mass_kg=200,210",
            "--out",
            "{D}/s.csv",
        ],
        &["--concept: `oleo` is listed twice"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--road",
            "bump,bump",
            "--param",
            "unit.sprung_mass_kg=200,210",
            "--out",
            "{D}/s.csv",
        ],
        &["--road: `bump` is listed twice"],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--param",
            "strut.oleo.seal_friction_n=1000,1000",
            "--out",
            "{D}/s.csv",
        ],
        &[
            "--param strut.oleo.seal_friction_n=1000,1000",
            "`1000` is listed twice",
        ],
    ),
    case(
        &[
            "sweep",
            "--concept",
            "oleo",
            "--param",
            "strut.oleo.seal_friction_n=10..10:3",
            "--out",
            "{D}/s.csv",
        ],
        &[
            "--param strut.oleo.seal_friction_n=10..10:3",
            "LO = HI with N = 3",
            "give N = 1",
        ],
    ),
    case(
        &[
            "optimise",
            "--concept",
            "oleo,oleo",
            "--param",
            "strut.oleo.seal_friction_n=10..100",
            "--objective",
            "max_stroke_m",
            "--out",
            "{D}/o.csv",
        ],
        &["--concept: `oleo` is listed twice"],
    ),
    case(
        &["frequency", "--concept", "oleo", "--amplitude", "1mm,1mm"],
        &["--amplitude: 0.001 m is listed twice"],
    ),
    case(
        &[
            "sweep",
            "--scenario",
            "bump",
            "--param",
            "control.damping.law=passive,passive",
            "--out",
            "{D}/s.csv",
        ],
        &[
            "--param control.damping.law=passive,passive",
            "`passive` is listed twice",
        ],
    ),
    // --- options that cannot apply, refused with the reason
    case(
        &[
            "sweep",
            "--concept",
            "coilover",
            "--param",
            "strut.oleo.seal_friction_n=10,20",
            "--out",
            "{D}/s.csv",
        ],
        &[
            "--param strut.oleo.seal_friction_n",
            "a key of the oleo strut",
            "concepts swept (coilover)",
            "every run would be the same",
        ],
    ),
    case(
        &[
            "optimise",
            "--concept",
            "coilover",
            "--param",
            "strut.oleo.seal_friction_n=10..100",
            "--objective",
            "max_stroke_m",
            "--out",
            "{D}/o.csv",
        ],
        &[
            "--param strut.oleo.seal_friction_n",
            "a key of the oleo strut",
        ],
    ),
    case(
        &[
            "sweep",
            "--scenario",
            "bump",
            "--param",
            "strut.coilover.stiffness_n_per_m=20000,30000",
            "--out",
            "{D}/s.csv",
        ],
        &[
            "--param strut.coilover.stiffness_n_per_m",
            "has the oleo strut only",
        ],
    ),
    case(
        &["hil", "serve", "--full"],
        &["--full applies only with --scenario"],
    ),
    case(
        &[
            "io",
            "read",
            "--io",
            "modbus://127.0.0.1:1",
            "--format",
            "markdown",
        ],
        &["--format markdown", "text or json"],
    ),
    case(
        &[
            "identify",
            "--data",
            "{D}/km.csv",
            "--fit",
            "strut.oleo.seal_friction_n",
            "--column",
            "force_n=time_s",
        ],
        &[
            "--column",
            "force_n=time_s",
            "also the column of `time_s`",
            "one column holds one signal",
        ],
    ),
    // --- every input file has a size limit
    case(
        &["design", "all", "--motors", "/dev/zero"],
        &["/dev/zero", "a design data file is at most 1048576 bytes"],
    ),
    case(
        &["design", "all", "--motor-table", "{D}/big.toml"],
        &["big.toml", "at most 1048576 bytes"],
    ),
    case(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:1",
            "--commands",
            "/dev/zero",
        ],
        &[
            "--commands /dev/zero",
            "a command script is at most 1048576 bytes",
        ],
    ),
    case(
        &["design", "all", "--merit", "{D}/nonutf8.toml"],
        &["nonutf8.toml:1", "not UTF-8"],
    ),
];

/// The longest message a case may print: a value the user gave is echoed cut, not whole.
const MAX_MESSAGE_BYTES: usize = 1200;

#[test]
fn every_bad_input_is_refused_naming_the_place_and_the_allowed_values() {
    assert!(CASES.len() >= 170, "the matrix has {} cases", CASES.len());
    let mut failures = Vec::new();
    for (i, c) in CASES.iter().enumerate() {
        let d = TempDir::new(&format!("bad-input-{i}"));
        prepare(&d);
        let before = snapshot(&d.0);
        let dir = d.0.display().to_string();
        let args: Vec<String> = c.args.iter().map(|a| a.replace("{D}", &dir)).collect();
        let r = sdu(&args);
        let mut why = Vec::new();
        if r.code != 2 {
            why.push(format!("exit {} (expected 2)", r.code));
        }
        if !r.stdout.is_empty() {
            why.push(format!("stdout not empty: {:?}", r.stdout));
        }
        if !r.stderr.starts_with("error: ") {
            why.push("stderr does not start with `error: `".to_string());
        }
        if r.stderr.len() > MAX_MESSAGE_BYTES {
            why.push(format!("message of {} bytes", r.stderr.len()));
        }
        for n in c.needles {
            let n = n.replace("{D}", &dir);
            if !r.stderr.contains(&n) {
                why.push(format!("message lacks {n:?}"));
            }
        }
        if snapshot(&d.0) != before {
            why.push("files were written or changed".into());
        }
        if !why.is_empty() {
            failures.push(format!(
                "`sdu {}`: {}\n  stderr: {}",
                r.args,
                why.join("; "),
                r.stderr.trim_end()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        CASES.len(),
        failures.join("\n")
    );
}

/// A value of any length is echoed cut, with its length; a long number in short form.
#[test]
fn long_values_are_echoed_cut_and_long_numbers_short() {
    let long = "x".repeat(100_000);
    let r = sdu(&[
        "config",
        "show",
        "--set",
        &format!("unit.sprung_mass_kg={long}"),
    ]);
    r.expect_code(2).stderr_has(&[
        "(100020 characters)",
        // The value as found, cut by the loader (its own length, without the quotes).
        "(100000 characters)",
        "unit.sprung_mass_kg",
    ]);
    assert!(r.stderr.len() < MAX_MESSAGE_BYTES, "{}", r.stderr);
    let r = sdu(&["simulate", "--concept", "oleo", "--road", &long]);
    r.expect_code(2).stderr_has(&["characters)", "--road"]);
    assert!(r.stderr.len() < MAX_MESSAGE_BYTES, "{}", r.stderr);
    let r = sdu(&[
        "simulate",
        "--concept",
        "oleo",
        "--load",
        &format!("1s:+1kg;{long}"),
    ]);
    r.expect_code(2).stderr_has(&["--load", "column 9"]);
    assert!(r.stderr.len() < MAX_MESSAGE_BYTES, "{}", r.stderr);
    let big = format!("1{}", "0".repeat(308));
    let r = sdu(&[
        "config",
        "show",
        "--set",
        &format!("unit.sprung_mass_kg={big}"),
    ]);
    r.expect_code(2)
        .stderr_has(&["unit.sprung_mass_kg=1e308", "1 <= value <= 100000"]);
    assert!(r.stderr.len() < 300, "{}", r.stderr);
}

#[test]
fn refusals_found_by_the_probe_keep_earlier_outputs_and_exit_2() {
    let d = TempDir::new("probe-refusals");
    // simulate: a PSD that cannot be made is refused before any file is written; the
    // earlier run's files stay as they were.
    let out = d.path("s5");
    sdu(&[
        "simulate",
        "--concept",
        "coilover",
        "--frame",
        "1dof",
        "--form",
        "thesis",
        "--road",
        "iso8608:C",
        "--duration",
        "0.5",
        "--sample-rate",
        "100",
        "--out",
        &out,
    ])
    .expect_code(0);
    let before = snapshot(Path::new(&out));
    sdu(&[
        "simulate",
        "--concept",
        "coilover",
        "--frame",
        "1dof",
        "--form",
        "thesis",
        "--road",
        "iso8608:D",
        "--duration",
        "0.2",
        "--sample-rate",
        "10",
        "--out",
        &out,
    ])
    .expect_code(2)
    .stderr_has(&["a PSD needs at least"]);
    assert_eq!(snapshot(Path::new(&out)), before, "the earlier run is kept");
    // frequency: --out that is a file is bad input, and --csv is not written first.
    let csv = d.file("k.csv", "KEEP\n");
    let afile = d.file("afile", "x");
    sdu(&[
        "frequency",
        "--concept",
        "coilover",
        "--points",
        "2",
        "--f-min",
        "10",
        "--f-max",
        "20",
        "--csv",
        csv.to_str().expect("utf-8"),
        "--out",
        afile.to_str().expect("utf-8"),
    ])
    .expect_code(2)
    .stderr_has(&["--out", "not a directory"]);
    assert_eq!(std::fs::read_to_string(&csv).expect("csv"), "KEEP\n");
    // bench-test: a record too short for `sdu identify` is refused; a symlink is not replaced.
    let rec = d.path("t.csv");
    sdu(&[
        "bench-test",
        "--programme",
        "sine",
        "--frequency",
        "600",
        "--sample-rate-hz",
        "100",
        "--out",
        &rec,
    ])
    .expect_code(2)
    .stderr_has(&["1 sample(s)", "--sample-rate-hz"]);
    assert!(!Path::new(&rec).exists());
    #[cfg(unix)]
    {
        let real = d.file("real.csv", "KEEP\n");
        let link = d.path("link.csv");
        std::os::unix::fs::symlink(&real, &link).expect("symlink");
        sdu(&[
            "bench-test",
            "--programme",
            "sine",
            "--frequency",
            "1",
            "--out",
            &link,
        ])
        .expect_code(2)
        .stderr_has(&["symbolic link"]);
        assert_eq!(std::fs::read_to_string(&real).expect("real"), "KEEP\n");
    }
}

/// A named pipe with no writer, given as an input file, does not hang the command (opening
/// a FIFO blocks until a writer comes): `--config` reads it as an empty overlay and exits 0,
/// a sweep shard is refused (not a regular file), a command script reads as empty. The
/// deadline only guards against the hang; a correct run takes well under a second.
#[cfg(unix)]
#[test]
fn a_named_pipe_without_a_writer_does_not_hang_an_input() {
    let d = TempDir::new("fifo-input");
    let fifo = d.path("pipe");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo");
    assert!(made.success());
    let run = |args: &[&str]| -> i32 {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args(args)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("sdu starts");
        for _ in 0..600 {
            if let Some(s) = child.try_wait().expect("wait") {
                return s.code().unwrap_or(-1);
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        let _ = child.kill();
        panic!(
            "`sdu {}` still running after 60 s: it blocks on the pipe",
            args.join(" ")
        );
    };
    assert_eq!(run(&["config", "show", "--config", &fifo]), 0);
    assert_eq!(
        run(&["sweep", "merge", &fifo, "--out", &d.path("m.csv")]),
        2
    );
    // Design data read from an empty pipe: no motors, refused.
    assert_eq!(run(&["design", "pairing", "--motors", &fifo]), 2);
}

/// `hil serve` binds `--listen` before it writes anything: with the port in use it exits 2
/// and the user's `--commands-out` and `--log` files are as they were.
#[test]
fn hil_serve_on_a_port_in_use_writes_nothing() {
    let d = TempDir::new("hil-port-in-use");
    let taken = std::net::TcpListener::bind("127.0.0.1:0").expect("a port");
    let addr = taken.local_addr().expect("addr").to_string();
    let cmds = d.file("cmds.txt", "KEEP\n");
    let log = d.file("truth.csv", "KEEP\n");
    let before = snapshot(&d.0);
    let r = sdu(&[
        "hil",
        "serve",
        "--listen",
        &addr,
        "--scenario",
        "bump",
        "--commands-out",
        cmds.to_str().expect("utf-8"),
        "--log",
        log.to_str().expect("utf-8"),
    ]);
    r.expect_code(2).stderr_has(&[&format!("--listen {addr}")]);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert_eq!(snapshot(&d.0), before, "nothing written or replaced");
}

/// A named pipe given as an output is refused by its type before it is opened (opening a
/// FIFO for writing blocks until a reader comes, and `hil serve --log FIFO` then ignored
/// SIGTERM): every output is a regular file written whole. The deadline only guards
/// against the hang.
#[cfg(unix)]
#[test]
fn a_named_pipe_as_an_output_is_refused_at_once() {
    let d = TempDir::new("fifo-output");
    let fifo = d.path("pipe");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo");
    assert!(made.success());
    for args in [
        &["hil", "serve", "--listen", "127.0.0.1:0", "--log", &fifo][..],
        &[
            "hil",
            "serve",
            "--listen",
            "127.0.0.1:0",
            "--commands-out",
            &fifo,
        ],
        &["bench-test", "--out", &fifo],
        &["run", "--io", "modbus://127.0.0.1:1", "--record", &fifo],
    ] {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("sdu starts");
        let mut code = None;
        for _ in 0..600 {
            if let Some(s) = child.try_wait().expect("wait") {
                code = s.code();
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        if code.is_none() {
            let _ = child.kill();
            panic!("`sdu {}` still running after 60 s", args.join(" "));
        }
        let out = child.wait_with_output().expect("output");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(code, Some(2), "`sdu {}`: {stderr}", args.join(" "));
        assert!(out.stdout.is_empty(), "`sdu {}`", args.join(" "));
        assert!(stderr.contains("not a regular file"), "{stderr}");
    }
}
