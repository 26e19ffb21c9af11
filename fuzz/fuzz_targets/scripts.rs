//! The timed scripts on arbitrary text: `--actuate`, `--load` (and the schedule check of
//! what parses), the runtime's `--commands` file and the shared grammar. An error names a
//! column inside the script and its message stays short.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sdu_runtime::{CommandScript, CommandSource};
use sdu_script::ScriptError;
use sdu_sim::actuation::{check_schedule, parse_actuation, parse_load};
use std::time::Duration;

fn check(e: &ScriptError) {
    let chars = e.input.chars().count();
    assert!(
        (1..=chars + 1).contains(&e.column),
        "column {} of {chars}",
        e.column
    );
    let n = e.to_string().chars().count();
    assert!(n <= 400, "message of {n} characters: {e}");
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mass = sdu_config::keys::find("unit.sprung_mass_kg")
        .expect("declared")
        .leaf;
    let cmds = parse_actuation(text, 250)
        .map_err(|e| check(&e))
        .unwrap_or_default();
    let loads = parse_load(text).map_err(|e| check(&e)).unwrap_or_default();
    for duration_s in [0.0, 10.0, f64::MAX] {
        if let Err(e) = check_schedule(&cmds, &loads, 250.0, mass, duration_s) {
            let _ = e.to_string();
        }
    }
    match CommandScript::parse(text) {
        Ok(mut s) => {
            let _ = s.end_s();
            let _ = s.poll(Duration::from_millis(100));
            let _ = s.poll(Duration::MAX);
        }
        Err(e) => check(&e),
    }
    if let Err(e) = sdu_script::items("script", text, "1s:x") {
        check(&e);
    }
});
