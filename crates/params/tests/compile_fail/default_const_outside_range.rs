use sdu_params::Params;

/// Not a literal: checked by a constant assertion.
const LONG: f64 = 2.0;

/// A strut.
#[derive(Params)]
struct Strut {
    /// Stroke.
    #[param(default = LONG, unit = "m", range = "(0, 1]", source = "assumed")]
    stroke_m: f64,
}

fn main() {}
