use sdu_params::Params;

/// A strut.
#[derive(Params)]
struct Strut {
    /// Travel: an empty interval.
    #[param(default = 0.1, unit = "m", range = "[1, 0]", source = "assumed")]
    travel_m: f64,
}

fn main() {}
