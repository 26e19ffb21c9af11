//! The sweep grammars on arbitrary text: `--param` (and the points of a plan of it),
//! `--shard` (and its slice of the runs), `--constraint`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sdu_study::{Axis, Constraint, Plan, Sampling, Shard, parse_param};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(p) = parse_param(text) {
        for sampling in [Sampling::Grid, Sampling::Random { runs: 7, seed: 1 }] {
            let plan = Plan {
                categories: vec![],
                params: vec![p.clone()],
                sampling,
            };
            if let Ok(len) = plan.validate() {
                for run in [0, len / 2, len - 1] {
                    let v = plan.point(run).values[0];
                    match &p.axis {
                        Axis::Range { lo, hi, .. } => {
                            assert!(*lo <= v && v <= *hi, "{v} off {text}")
                        }
                        Axis::List(values) => assert!(values.contains(&v), "{v} off {text}"),
                    }
                }
            }
        }
    }
    if let Ok(s) = Shard::parse(text) {
        assert!(s.index < s.count);
        let r = s.range(u64::MAX);
        assert!(r.start <= r.end);
    }
    if let Ok(c) = Constraint::parse(text) {
        assert!(!c.value.is_nan(), "{text}");
        let _ = c.holds(0.0);
    }
});
