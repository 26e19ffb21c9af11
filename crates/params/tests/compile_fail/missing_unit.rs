use sdu_params::Params;

/// A strut.
#[derive(Params)]
struct Strut {
    /// Stroke.
    #[param(default = 0.1, range = "(0, 1]", source = "assumed")]
    stroke_m: f64,
}

fn main() {}
