//! Stdout that cannot be written: a reader that went away (`sdu … | head`) ends a command
//! quietly (exit 0), a full disk (`> /dev/full`) with one line on stderr (exit 1) — never a
//! panic, on every subcommand that prints; files already written stay complete.

use crate::common::TempDir;
use std::process::{Command, Stdio};

/// The commands that print something, with the arguments to make them (`DIR` → a fresh
/// output directory).
fn printing() -> Vec<Vec<String>> {
    let cmds: [&[&str]; 10] = [
        &["config", "show"],
        &["config", "schema"],
        &["io", "map", "--format", "csv"],
        &["design", "all", "--format", "json", "--no-simulation"],
        &["strut", "static", "--load", "150..350kg"],
        &[
            "simulate",
            "--concept",
            "coilover",
            "--frame",
            "1dof",
            "--duration",
            "0.2",
            "--format",
            "json",
            "--out",
            "DIR",
        ],
        &[
            "compare",
            "--duration",
            "0.2",
            "--frame",
            "1dof",
            "--out",
            "DIR",
        ],
        &[
            "sil",
            "--scenario",
            "load-change",
            "--out",
            "DIR",
            "--format",
            "json",
        ],
        &[
            "sweep",
            "--concept",
            "coilover",
            "--frame",
            "1dof",
            "--duration",
            "0.2",
            "--param",
            "strut.coilover.stiffness_n_per_m=20000..30000:2",
            "--out",
            "DIR/s.csv",
        ],
        &["--help"],
    ];
    cmds.iter()
        .map(|c| c.iter().map(|s| s.to_string()).collect())
        .collect()
}

fn with_dir(args: &[String], d: &TempDir, i: usize) -> Vec<String> {
    let dir = d.path(&format!("run{i}"));
    std::fs::create_dir_all(&dir).expect("dir");
    args.iter().map(|a| a.replace("DIR", &dir)).collect()
}

#[test]
fn a_closed_pipe_ends_every_command_quietly() {
    let d = TempDir::new("closed-pipe");
    for (i, args) in printing().iter().enumerate() {
        let args = with_dir(args, &d, i);
        let mut child = Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start");
        // Hang up before it prints (it takes milliseconds to start).
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("exit");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "sdu {}: {err}", args.join(" "));
        // A run whose verdict is FAIL exits 1 before printing would have mattered; a
        // closed pipe itself is exit 0.
        assert!(
            matches!(out.status.code(), Some(0) | Some(1)),
            "sdu {}: {:?}\n{err}",
            args.join(" "),
            out.status
        );
        assert!(
            !err.contains("cannot write to stdout"),
            "sdu {}: {err}",
            args.join(" ")
        );
    }
    // What it wrote before stays complete: compare's JSON parses.
    let json = std::fs::read_to_string(d.path("run6/comparison.json")).expect("written");
    serde_json::from_str::<serde_json::Value>(&json).expect("complete JSON");
}

#[test]
fn a_full_disk_is_one_line_on_stderr_and_exit_1() {
    if !std::path::Path::new("/dev/full").exists() {
        return; // not Linux: nothing to test with
    }
    let d = TempDir::new("full-disk");
    for (i, args) in printing().iter().enumerate() {
        let args = with_dir(args, &d, i);
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let out = Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args(&args)
            .stdout(full)
            .stderr(Stdio::piped())
            .output()
            .expect("run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "sdu {}: {err}", args.join(" "));
        if args[0] == "--help" {
            continue; // clap writes the help itself
        }
        assert_eq!(out.status.code(), Some(1), "sdu {}: {err}", args.join(" "));
        let last = err.lines().last().unwrap_or_default();
        assert!(
            last.starts_with("error: cannot write to stdout"),
            "sdu {}: {err}",
            args.join(" ")
        );
    }
}
