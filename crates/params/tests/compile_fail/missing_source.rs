use sdu_params::Params;

/// A strut.
#[derive(Params)]
struct Strut {
    /// Stroke.
    #[param(default = 0.1, unit = "m", range = "(0, 1]")]
    stroke_m: f64,
}

fn main() {}
