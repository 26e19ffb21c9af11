//! Shared helper: the embedded thesis unit as model parameters.
#![allow(dead_code)] // each test binary uses a subset of the helpers

use sdu_model::UnitParams;

/// The thesis unit (the declared defaults, the embedded configuration's values).
pub fn thesis_unit() -> UnitParams {
    UnitParams::THESIS
}
