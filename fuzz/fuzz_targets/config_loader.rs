//! The configuration loader on arbitrary bytes: as a file overlaid on the default (UTF-8
//! first, as `load_file` does), and each of its first lines as a `--set` argument. A
//! refusal must leave the configuration unchanged; a loaded one holds every key in range.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sdu_config::{Config, keys};
use std::sync::OnceLock;

fn default() -> &'static Config {
    static DEFAULT: OnceLock<Config> = OnceLock::new();
    DEFAULT.get_or_init(|| Config::thesis_default().expect("embedded default loads"))
}

fn in_range(c: &Config) {
    for k in keys::all() {
        let v = c.get(&k.key).expect("every key has a value");
        assert!(
            k.leaf.range.contains(v.as_f64()),
            "{} = {v:?} outside {}",
            k.key,
            k.leaf.range
        );
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut c = default().clone();
    match c.overlay_str("fuzz.toml", text) {
        Ok(()) => {
            in_range(&c);
            let _ = c.to_control();
        }
        Err(e) => {
            let _ = e.to_string();
            assert_eq!(
                c.params(),
                default().params(),
                "a refusal changed the configuration"
            );
        }
    }
    let mut c = default().clone();
    for line in text.lines().take(4) {
        match c.set(line) {
            Ok(()) => in_range(&c),
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
});
