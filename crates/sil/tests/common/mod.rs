//! Shared helpers: the embedded thesis unit as a SIL setup and the design ratings.
#![allow(dead_code)] // each test binary uses a subset of the helpers

use sdu_sil::SilSetup;
use sdu_sil::scenario::Ratings;
use sdu_sim::vehicle::VehicleTwinParams;

/// The thesis unit (the declared defaults) as a SIL setup.
pub fn setup() -> SilSetup {
    SilSetup::new(
        VehicleTwinParams::thesis_default(&sdu_model::UnitParams::THESIS),
        sdu_control::vehicle::VehicleParams::THESIS,
    )
}

/// The design ratings of the thesis unit.
pub fn ratings() -> Ratings {
    Ratings::from_design(
        &sdu_design::inputs::DesignInputs::THESIS.with_unit(&sdu_model::UnitParams::THESIS),
    )
}
