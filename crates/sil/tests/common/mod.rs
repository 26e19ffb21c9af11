//! Shared helpers: the embedded thesis unit as a SIL setup and the design ratings.
#![allow(dead_code)] // each test binary uses a subset of the helpers

use sdu_sil::SilSetup;
use sdu_sil::scenario::Ratings;
use sdu_sim::vehicle::VehicleTwinParams;

/// The embedded default configuration as a SIL setup.
pub fn setup() -> SilSetup {
    let c = sdu_config::Config::thesis_default().expect("embedded default loads");
    let unit = *c.unit();
    SilSetup::new(
        VehicleTwinParams::thesis_default(&unit),
        sdu_control::vehicle::VehicleParams::THESIS,
    )
}

/// The design ratings of the embedded default.
pub fn ratings() -> Ratings {
    let c = sdu_config::Config::thesis_default().expect("embedded default loads");
    Ratings::from_design(&c.design_inputs())
}
