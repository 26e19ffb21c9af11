//! Shared helper: the embedded thesis unit as model parameters.
#![allow(dead_code)] // each test binary uses a subset of the helpers

use sdu_model::UnitParams;

/// Parameters of the embedded default configuration.
pub fn thesis_unit() -> UnitParams {
    let c = sdu_config::Config::thesis_default().expect("embedded default loads");
    *c.unit()
}
