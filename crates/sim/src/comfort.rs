//! ISO 2631-1:1997 whole-body vibration: the Wk frequency weighting (vertical, seated /
//! standing comfort and health) and the weighted RMS acceleration.
//!
//! Wk is the product of four analogue filters (ISO 2631-1 Annex A, Table A.2):
//! - band limiting high-pass, f1 = 0.4 Hz, Q1 = 1/√2: `s²/(s² + ω1·s/Q1 + ω1²)`
//! - band limiting low-pass, f2 = 100 Hz, Q2 = 1/√2: `ω2²/(s² + ω2·s/Q2 + ω2²)`
//! - acceleration–velocity transition, f3 = f4 = 12.5 Hz, Q4 = 0.63:
//!   `(1 + s/ω3)·ω4²/(s² + ω4·s/Q4 + ω4²)`
//! - upward step, f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91:
//!   `(s² + ω5·s/Q5 + ω5²)/(s² + ω6·s/Q6 + ω6²)` (gain (f5/f6)² ≈ 0.5 below, 1 above)
//!
//! The time-domain filter is that cascade discretised by the bilinear transform (second-order
//! sections; at the 10 kHz default sample rate the frequency warping below 100 Hz is under
//! 0.2 %). A test checks the analogue magnitude against the standard's tabulated Wk values.

use core::f64::consts::PI;

/// Magnitude of the analogue Wk weighting at `f_hz`.
pub fn wk_magnitude(f_hz: f64) -> f64 {
    let w = 2.0 * PI * f_hz;
    let s = num_complex_j(w);
    let (w1, w2, w3, w4, w5, w6) = wk_omegas();
    let q1 = core::f64::consts::FRAC_1_SQRT_2;
    let hp = s.mul(s).div(s.mul(s).add(s.scale(w1 / q1)).add_re(w1 * w1));
    let lp = C::re(w2 * w2).div(s.mul(s).add(s.scale(w2 / q1)).add_re(w2 * w2));
    let tr = C::re(1.0)
        .add(s.scale(1.0 / w3))
        .mul(C::re(w4 * w4).div(s.mul(s).add(s.scale(w4 / 0.63)).add_re(w4 * w4)));
    let st = s
        .mul(s)
        .add(s.scale(w5 / 0.91))
        .add_re(w5 * w5)
        .div(s.mul(s).add(s.scale(w6 / 0.91)).add_re(w6 * w6));
    hp.mul(lp).mul(tr).mul(st).abs()
}

fn wk_omegas() -> (f64, f64, f64, f64, f64, f64) {
    let w = |f: f64| 2.0 * PI * f;
    (w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35))
}

#[derive(Clone, Copy, Debug)]
struct C {
    re: f64,
    im: f64,
}

fn num_complex_j(w: f64) -> C {
    C { re: 0.0, im: w }
}

impl C {
    fn re(re: f64) -> Self {
        C { re, im: 0.0 }
    }
    fn add(self, o: C) -> C {
        C {
            re: self.re + o.re,
            im: self.im + o.im,
        }
    }
    fn add_re(self, r: f64) -> C {
        C {
            re: self.re + r,
            im: self.im,
        }
    }
    fn scale(self, k: f64) -> C {
        C {
            re: self.re * k,
            im: self.im * k,
        }
    }
    fn mul(self, o: C) -> C {
        C {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
    fn div(self, o: C) -> C {
        let d = o.re * o.re + o.im * o.im;
        C {
            re: (self.re * o.re + self.im * o.im) / d,
            im: (self.im * o.re - self.re * o.im) / d,
        }
    }
    fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// A second-order section `(b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²)`, direct form II
/// transposed.
#[derive(Clone, Copy, Debug)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    z: [f64; 2],
}

impl Biquad {
    /// Bilinear transform of `(n2 s² + n1 s + n0)/(d2 s² + d1 s + d0)` at sample period `dt`.
    fn bilinear(n: [f64; 3], d: [f64; 3], dt: f64) -> Self {
        let k = 2.0 / dt;
        let k2 = k * k;
        let (n2, n1, n0) = (n[0], n[1], n[2]);
        let (d2, d1, d0) = (d[0], d[1], d[2]);
        let a0 = d2 * k2 + d1 * k + d0;
        let b = [
            (n2 * k2 + n1 * k + n0) / a0,
            (2.0 * n0 - 2.0 * n2 * k2) / a0,
            (n2 * k2 - n1 * k + n0) / a0,
        ];
        let a = [
            (2.0 * d0 - 2.0 * d2 * k2) / a0,
            (d2 * k2 - d1 * k + d0) / a0,
        ];
        Self { b, a, z: [0.0; 2] }
    }
    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.z[0];
        self.z[0] = self.b[1] * x - self.a[0] * y + self.z[1];
        self.z[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

/// The Wk weighting filter at sample period `dt_s`, one sample at a time, with the running
/// mean square of its output: what [`wk_weighted_rms`] computes, without holding the signal
/// (a sweep run streams its samples through it).
#[derive(Clone, Copy, Debug)]
pub struct WkFilter {
    sections: [Biquad; 4],
    sum_sq: f64,
    n: u64,
}

impl WkFilter {
    /// The filter at rest.
    pub fn new(dt_s: f64) -> Self {
        let (w1, w2, w3, w4, w5, w6) = wk_omegas();
        let q1 = core::f64::consts::FRAC_1_SQRT_2;
        Self {
            sections: [
                Biquad::bilinear([1.0, 0.0, 0.0], [1.0, w1 / q1, w1 * w1], dt_s),
                Biquad::bilinear([0.0, 0.0, w2 * w2], [1.0, w2 / q1, w2 * w2], dt_s),
                Biquad::bilinear(
                    [0.0, w4 * w4 / w3, w4 * w4],
                    [1.0, w4 / 0.63, w4 * w4],
                    dt_s,
                ),
                Biquad::bilinear([1.0, w5 / 0.91, w5 * w5], [1.0, w6 / 0.91, w6 * w6], dt_s),
            ],
            sum_sq: 0.0,
            n: 0,
        }
    }

    /// Filter one sample; returns the weighted value.
    #[inline]
    pub fn push(&mut self, x: f64) -> f64 {
        let w = self.sections.iter_mut().fold(x, |v, s| s.step(v));
        self.sum_sq += w * w;
        self.n += 1;
        w
    }

    /// RMS of the weighted samples so far (0 before any).
    pub fn rms(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }
}

/// Wk-weight a uniformly sampled acceleration signal (sample period `dt_s`).
pub fn wk_filter(signal: &[f64], dt_s: f64) -> Vec<f64> {
    let mut f = WkFilter::new(dt_s);
    signal.iter().map(|&x| f.push(x)).collect()
}

/// ISO 2631-1 weighted RMS acceleration a_w [m/s²] of a sampled vertical acceleration.
pub fn wk_weighted_rms(signal: &[f64], dt_s: f64) -> f64 {
    let mut f = WkFilter::new(dt_s);
    for &x in signal {
        f.push(x);
    }
    f.rms()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magnitude_matches_the_iso_2631_table() {
        // ISO 2631-1:1997 Table 3, Wk weighting factors at the nominal one-third-octave centres.
        let table = [
            (1.0, 0.482),
            (2.0, 0.531),
            (4.0, 0.967),
            (6.3, 1.054),
            (8.0, 1.036),
            (16.0, 0.768),
            (31.5, 0.405),
            (63.0, 0.186),
        ];
        for (f, w) in table {
            let m = wk_magnitude(f);
            // Within one unit of the table's last printed digit.
            assert!((m - w).abs() <= 0.001, "Wk({f} Hz) = {m}, table {w}");
        }
    }

    #[test]
    fn time_domain_filter_has_the_analogue_gain() {
        let dt = 1e-4;
        for f in [1.0, 4.0, 8.0, 20.0] {
            let n = (20.0 / dt) as usize;
            let x: Vec<f64> = (0..n)
                .map(|i| (2.0 * PI * f * i as f64 * dt).sin())
                .collect();
            let y = wk_filter(&x, dt);
            // RMS over the last 10 s (transient gone); a unit sine has RMS 1/√2.
            let tail = &y[n / 2..];
            let rms = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt();
            let gain = rms * 2f64.sqrt();
            assert!(
                (gain / wk_magnitude(f) - 1.0).abs() < 0.01,
                "{f} Hz: {gain} vs {}",
                wk_magnitude(f)
            );
        }
    }
}
