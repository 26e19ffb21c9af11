use sdu_params::Params;

/// A strut.
#[derive(Params)]
struct Strut {
    /// Stroke.
    #[param(default = 2.0, unit = "m", range = "(0, 1]", source = "assumed")]
    stroke_m: f64,
}

fn main() {}
