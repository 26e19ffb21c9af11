//! Helpers the strut-model tests share.
#![allow(dead_code)] // each test binary uses some of them

use sdu_model::strut::StrutMotion;

/// The strut's motion: stroke \[m\] and stroke rate [m/s].
pub fn mo(s: f64, v: f64) -> StrutMotion {
    StrutMotion {
        stroke_m: s,
        stroke_rate_m_s: v,
    }
}

/// `a` equals `b` to 1e-9 relative (plus 1e-9 absolute).
pub fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
        "{what}: got {a}, expected {b}"
    );
}
