//! `--road` on arbitrary text: parse, build against the default unit at several speeds,
//! evaluate the floor; an error's detail stays short.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sdu_model::UnitParams;
use sdu_sim::RoadSpec;
use std::sync::OnceLock;

fn unit() -> &'static UnitParams {
    static UNIT: OnceLock<UnitParams> = OnceLock::new();
    UNIT.get_or_init(|| {
        *sdu_config::Config::thesis_default()
            .expect("embedded default loads")
            .unit()
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match text.parse::<RoadSpec>() {
        Ok(spec) => {
            let _ = spec.label(unit());
            for speed_m_s in [0.0, 1.0, -1.0, 1e308] {
                match spec.build(unit(), speed_m_s) {
                    Ok(road) => {
                        for t_s in [0.0, 0.01, 1.0] {
                            let w = road.at_time(t_s, speed_m_s.clamp(0.0, 5.0));
                            assert!(w.z_m.is_finite(), "{text}: z = {}", w.z_m);
                        }
                        let _ = road.breakpoint_times(speed_m_s);
                        let _ = road.feature_step_cap_s(speed_m_s);
                    }
                    Err(e) => assert!(e.detail().chars().count() <= 400, "{e}"),
                }
            }
        }
        Err(e) => assert!(e.detail().chars().count() <= 400, "{}", e.detail()),
    }
});
