use sdu_params::Params;

/// A stepper.
#[derive(Params)]
struct Stepper {
    /// Steps per revolution.
    #[param(default = 200.5, unit = "-", range = "[1, 1e5]", source = "assumed")]
    steps_per_rev: u32,
}

fn main() {}
