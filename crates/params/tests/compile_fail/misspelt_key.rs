use sdu_params::Params;

/// A strut.
#[derive(Params)]
struct Strut {
    /// Stroke.
    #[param(default = 0.1, unit = "m", range = "(0, 1]", source = "assumed")]
    stroke_m: f64,
}

fn main() {
    // A typed key names a field: a misspelt one does not compile.
    let _ = Strut::KEYS.stroke_mm;
}
