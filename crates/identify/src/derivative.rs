//! Stroke rate and acceleration from a sampled stroke: a local polynomial least-squares fit
//! (Savitzky–Golay on the actual sample times, so uneven sampling is fine).
//!
//! Why: the strut's force depends on the stroke *rate* (orifice, friction) and its
//! acceleration (oil inertance), but a bench records the stroke. Differencing the noisy stroke
//! would amplify its noise by 1/Δt; a local fit of degree [`DEGREE`] over a window of `K`
//! samples averages it, and its bias on a smooth motion is of order `(ω·h)⁴` (h the half
//! window), far below the noise of the data this crate fits (`docs/identify.md`).

use crate::programme::Kinematics;
use nalgebra_lm::{SMatrix, SVector};

/// Degree of the local polynomial (assumed: 4 — the first derivative of a symmetric
/// degree-3 and degree-4 fit are the same, the second derivative then has an O(h²) bias).
pub const DEGREE: usize = 4;

/// Smallest window \[samples\] (DEGREE + 3: a fit with some averaging).
pub const MIN_WINDOW: usize = DEGREE + 3;

const NC: usize = DEGREE + 1;

/// Smoothed stroke, rate and acceleration at every sample of `stroke_m` (times `times_s`,
/// strictly increasing) from a window of `window` samples (odd, ≥ [`MIN_WINDOW`], at most
/// the number of samples; the window is shifted, not shrunk, at the ends).
pub fn kinematics(times_s: &[f64], stroke_m: &[f64], window: usize) -> Vec<Kinematics> {
    let n = times_s.len().min(stroke_m.len());
    let k = window.min(n);
    let mut out = Vec::with_capacity(n);
    if k < NC {
        return stroke_m
            .iter()
            .map(|&s| Kinematics {
                stroke_m: s,
                ..Kinematics::default()
            })
            .collect();
    }
    for i in 0..n {
        let lo = i.saturating_sub(k / 2).min(n - k);
        let hi = lo + k;
        let scale = 0.5 * (times_s[hi - 1] - times_s[lo]);
        let mut a = SMatrix::<f64, NC, NC>::zeros();
        let mut b = SVector::<f64, NC>::zeros();
        for j in lo..hi {
            let tau = (times_s[j] - times_s[i]) / scale;
            let mut phi = SVector::<f64, NC>::zeros();
            let mut p = 1.0;
            for c in 0..NC {
                phi[c] = p;
                p *= tau;
            }
            a += phi * phi.transpose();
            b += phi * stroke_m[j];
        }
        let c = a.cholesky().map(|ch| ch.solve(&b));
        out.push(match c {
            Some(c) => Kinematics {
                stroke_m: c[0],
                stroke_rate_m_s: c[1] / scale,
                stroke_acceleration_m_s2: 2.0 * c[2] / (scale * scale),
            },
            None => Kinematics {
                stroke_m: stroke_m[i],
                ..Kinematics::default()
            },
        });
    }
    out
}

/// A sampled motion, linearly interpolated inside each sample interval.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampled<'a> {
    /// Sample times \[s\].
    pub times_s: &'a [f64],
    /// Kinematics at each sample.
    pub at: &'a [Kinematics],
}

impl crate::twin::Motion for Sampled<'_> {
    fn at(&self, interval: usize, t_s: f64) -> Kinematics {
        let i = interval.min(self.at.len().saturating_sub(2));
        let (Some(a), Some(b)) = (self.at.get(i), self.at.get(i + 1)) else {
            return self.at.first().copied().unwrap_or_default();
        };
        let (t0, t1) = (self.times_s[i], self.times_s[i + 1]);
        let w = ((t_s - t0) / (t1 - t0)).clamp(0.0, 1.0);
        let lerp = |x: f64, y: f64| x + w * (y - x);
        Kinematics {
            stroke_m: lerp(a.stroke_m, b.stroke_m),
            stroke_rate_m_s: lerp(a.stroke_rate_m_s, b.stroke_rate_m_s),
            stroke_acceleration_m_s2: lerp(a.stroke_acceleration_m_s2, b.stroke_acceleration_m_s2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quartic_is_differentiated_exactly_even_on_uneven_samples() {
        let t: Vec<f64> = (0..200)
            .map(|i| 0.001 * f64::from(i) + 1e-5 * f64::from(i % 3))
            .collect();
        let s: Vec<f64> = t
            .iter()
            .map(|&t| 1e-3 + 0.2 * t - 3.0 * t * t + 5.0 * t.powi(4))
            .collect();
        let k = kinematics(&t, &s, 21);
        for (i, &t) in t.iter().enumerate() {
            let v = 0.2 - 6.0 * t + 20.0 * t.powi(3);
            let a = -6.0 + 60.0 * t * t;
            assert!((k[i].stroke_rate_m_s - v).abs() < 1e-9, "rate at {t}");
            assert!(
                (k[i].stroke_acceleration_m_s2 - a).abs() < 1e-6,
                "acc at {t}"
            );
        }
    }
}
