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
//! Two time-domain forms:
//! - [`WkStepwise`], the one the run metrics use: the analogue cascade itself in modal form
//!   (four complex pole pairs and their residues), advanced exactly over each integration
//!   step of any length, its input the body acceleration as the quadratic through the step's
//!   start, middle and end; `∫ a_w² dt` by Simpson's rule on each half of the step. No
//!   uniform samples, so it costs per step, not per sample, and does not depend on a sample
//!   rate (issue 12: a sweep run carries the filter state through the integration).
//! - [`WkFilter`], for uniformly sampled signals (a recorded trace): the cascade discretised
//!   by the bilinear transform (second-order sections; at 10 kHz the frequency warping below
//!   100 Hz is under 0.2 %).
//!
//! Tests check the analogue magnitude against the standard's tabulated Wk values, the modal
//! form against the product form, and the two time-domain forms against each other.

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
    fn sub(self, o: C) -> C {
        C {
            re: self.re - o.re,
            im: self.im - o.im,
        }
    }
    fn conj(self) -> C {
        C {
            re: self.re,
            im: -self.im,
        }
    }
    fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    fn exp(self) -> C {
        let (s, c) = self.im.sin_cos();
        let m = self.re.exp();
        C {
            re: m * c,
            im: m * s,
        }
    }
}

/// The four second-order factors of Wk (module docs), each `N(s)/(s² + (ω/Q)·s + ω²)`:
/// the numerator's `[s², s, 1]` coefficients and the denominator's `(ω, Q)`.
fn wk_factors() -> [([f64; 3], (f64, f64)); 4] {
    let (w1, w2, w3, w4, w5, w6) = wk_omegas();
    let q1 = core::f64::consts::FRAC_1_SQRT_2;
    [
        ([1.0, 0.0, 0.0], (w1, q1)),
        ([0.0, 0.0, w2 * w2], (w2, q1)),
        ([0.0, w4 * w4 / w3, w4 * w4], (w4, 0.63)),
        ([1.0, w5 / 0.91, w5 * w5], (w6, 0.91)),
    ]
}

/// `N(s)/D(s)` of one factor.
fn factor_at(n: [f64; 3], (w, q): (f64, f64), s: C) -> C {
    let num = s.mul(s).scale(n[0]).add(s.scale(n[1])).add_re(n[2]);
    num.div(s.mul(s).add(s.scale(w / q)).add_re(w * w))
}

/// `e^z, φ₁(z), φ₂(z), φ₃(z)`, with `φ_j(z) = Σ_m z^m/(m+j)!` (`e^z = 1 + z·φ₁`,
/// `φ₁ = 1 + z·φ₂`, `φ₂ = ½ + z·φ₃`): by the series below |z| = ½, where the closed forms
/// `φ₁ = (e^z − 1)/z`, … cancel, and by the closed forms above it.
fn phi(z: C) -> [C; 4] {
    if z.norm_sqr() < 0.25 {
        // φ₃ by Horner on 14 terms: the first left out, (½)¹⁴/17!, is 2e-19 of φ₃(0) = 1/6.
        let mut p3 = C::re(PHI3_SERIES[PHI3_SERIES.len() - 1]);
        for c in PHI3_SERIES.iter().rev().skip(1) {
            p3 = p3.mul(z).add_re(*c);
        }
        let p2 = z.mul(p3).add_re(0.5);
        let p1 = z.mul(p2).add_re(1.0);
        [z.mul(p1).add_re(1.0), p1, p2, p3]
    } else {
        let e = z.exp();
        let inv = C::re(1.0).div(z);
        let p1 = e.add_re(-1.0).mul(inv);
        let p2 = p1.add_re(-1.0).mul(inv);
        let p3 = p2.add_re(-0.5).mul(inv);
        [e, p1, p2, p3]
    }
}

/// `1/(m+3)!` for m = 0…13: the coefficients of φ₃'s series.
const PHI3_SERIES: [f64; 14] = {
    let mut c = [0.0; 14];
    let mut f = 6.0; // 3!
    let mut m = 0;
    while m < 14 {
        c[m] = 1.0 / f;
        f *= (m + 4) as f64;
        m += 1;
    }
    c
};

/// `e^z, φ₁(z), φ₂(z), φ₃(z)` from their values at `z/2` (`[E, φ₁, φ₂, φ₃]` there), by the
/// doubling relations `e^z = E²`, `φ₁(z) = ½·φ₁·(E + 1)`, `φ₂(z) = ¼·(φ₁ + (E + 1)·φ₂)`,
/// `φ₃(z) = ⅛·(φ₂ + φ₁·φ₂ + 2·φ₃)` (from the definitions; tested against the direct form).
fn phi_doubled([e, p1, p2, p3]: [C; 4]) -> [C; 4] {
    let e1 = e.add_re(1.0);
    [
        e.mul(e),
        p1.mul(e1).scale(0.5),
        p1.add(e1.mul(p2)).scale(0.25),
        p2.add(p1.mul(p2)).add(p3.scale(2.0)).scale(0.125),
    ]
}

/// The Wk weighting advanced over integration steps (module docs): the modal states of the
/// four upper-half-plane poles `p_k` with residues `r_k`, `Wk(s) = Σ r_k/(s − p_k) + c.c.`, so
/// the weighted output is `a_w = 2·Re Σ r_k·x_k`. Fixed size; no allocation.
#[derive(Clone, Copy, Debug)]
pub struct WkStepwise {
    poles: [C; 4],
    residues: [C; 4],
    x: [C; 4],
    a_w_m_s2: f64,
    sum_sq: f64,
    time_s: f64,
}

impl Default for WkStepwise {
    fn default() -> Self {
        Self::new()
    }
}

impl WkStepwise {
    /// The filter at rest (zero state and output).
    pub fn new() -> Self {
        let f = wk_factors();
        let mut poles = [C::re(0.0); 4];
        let mut residues = [C::re(0.0); 4];
        for (j, (n, (w, q))) in f.iter().enumerate() {
            // The upper root of s² + (ω/Q)·s + ω² (every Q here is above ½: complex roots).
            let p = C {
                re: -w / (2.0 * q),
                im: w * (1.0 - 1.0 / (4.0 * q * q)).max(0.0).sqrt(),
            };
            // Residue: the other factors at p times this factor's N(p)/(p − p̄).
            let own_num = p.mul(p).scale(n[0]).add(p.scale(n[1])).add_re(n[2]);
            let mut r = own_num.div(p.sub(p.conj()));
            for (i, (ni, di)) in f.iter().enumerate() {
                if i != j {
                    r = r.mul(factor_at(*ni, *di, p));
                }
            }
            poles[j] = p;
            residues[j] = r;
        }
        Self {
            poles,
            residues,
            x: [C::re(0.0); 4],
            a_w_m_s2: 0.0,
            sum_sq: 0.0,
            time_s: 0.0,
        }
    }

    /// The analogue response `Wk(jω)` from the modal form (it equals the product form;
    /// tested).
    pub fn response(&self, f_hz: f64) -> (f64, f64) {
        let s = num_complex_j(2.0 * PI * f_hz);
        let h = (0..4).fold(C::re(0.0), |acc, k| {
            acc.add(self.residues[k].div(s.sub(self.poles[k])))
                .add(self.residues[k].conj().div(s.sub(self.poles[k].conj())))
        });
        (h.re, h.im)
    }

    /// Advance over a step of `h_s` whose input (the unweighted acceleration) is `a0`, `am`,
    /// `a1` at its start, middle and end, taken as the quadratic through them; each mode
    /// exactly for that input (`x(τ) = e^{pτ}·x + τ·φ₁·u₀ + τ²·φ₂·u₁ + 2τ³·φ₃·u₂`, with
    /// `u(τ) = u₀ + u₁·τ + u₂·τ²`), at the middle and the end; `∫ a_w² dt` by Simpson's rule
    /// on the step. Returns the weighted output at the end.
    pub fn step(&mut self, h_s: f64, a0: f64, am: f64, a1: f64) -> f64 {
        if h_s.is_nan() || h_s <= 0.0 {
            return self.a_w_m_s2;
        }
        let u0 = a0;
        let u1 = (4.0 * am - 3.0 * a0 - a1) / h_s;
        let u2 = 2.0 * (a0 - 2.0 * am + a1) / (h_s * h_s);
        let advance = |x: C, [e, p1, p2, p3]: [C; 4], tau: f64| -> C {
            e.mul(x)
                .add(p1.scale(tau * u0))
                .add(p2.scale(tau * tau * u1))
                .add(p3.scale(2.0 * tau * tau * tau * u2))
        };
        let (mut y_mid, mut y_end) = (0.0, 0.0);
        for k in 0..4 {
            let (p, r) = (self.poles[k], self.residues[k]);
            let half = phi(p.scale(0.5 * h_s));
            let xm = advance(self.x[k], half, 0.5 * h_s);
            let xe = advance(self.x[k], phi_doubled(half), h_s);
            y_mid += 2.0 * r.mul(xm).re;
            y_end += 2.0 * r.mul(xe).re;
            self.x[k] = xe;
        }
        let y0 = self.a_w_m_s2;
        self.sum_sq += h_s / 6.0 * (y0 * y0 + 4.0 * y_mid * y_mid + y_end * y_end);
        self.time_s += h_s;
        self.a_w_m_s2 = y_end;
        y_end
    }

    /// `sqrt(∫ a_w² dt / T)` over the time advanced [m/s²] (0 before any step).
    pub fn rms(&self) -> f64 {
        if self.time_s > 0.0 {
            (self.sum_sq / self.time_s).sqrt()
        } else {
            0.0
        }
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
    fn the_modal_form_is_the_product_form() {
        let w = WkStepwise::new();
        for k in 0..200 {
            let f = 0.01 * 10f64.powf(k as f64 * 5.0 / 199.0); // 0.01 Hz – 1 kHz
            let (re, im) = w.response(f);
            let m = re.hypot(im);
            assert!((m / wk_magnitude(f) - 1.0).abs() < 1e-10, "{f} Hz: {m}");
        }
    }

    #[test]
    fn phi_functions_agree_on_both_sides_of_the_switch() {
        // Series just below |z| = 1, closed form just above: continuous to rounding.
        for arg in [0.0, 1.0, 2.0, 3.0] {
            let (below, above) = (0.499_999_9, 0.500_000_1);
            let z = |r: f64| C {
                re: r * f64::cos(arg),
                im: r * f64::sin(arg),
            };
            let (a, b) = (phi(z(below)), phi(z(above)));
            for (x, y) in a.iter().zip(&b) {
                assert!(x.sub(*y).abs() < 1e-6, "{x:?} vs {y:?}");
            }
            // And the series at z = 0 is the factorials' reciprocals.
            let [e, p1, p2, p3] = phi(C::re(0.0));
            assert_eq!((e.re, p1.re, p2.re, p3.re), (1.0, 1.0, 0.5, 1.0 / 6.0));
        }
    }

    #[test]
    fn doubling_gives_the_direct_values() {
        // At z and from z/2, on both sides of the series switch and far out (|z| up to 40,
        // the 100 Hz pole over 60 ms).
        for r in [0.01, 0.3, 0.6, 0.99, 1.5, 7.0, 40.0] {
            for arg in [1.6, 2.2, 2.9, 3.1] {
                let z = C {
                    re: r * f64::cos(arg),
                    im: r * f64::sin(arg),
                };
                let direct = phi(z);
                let doubled = phi_doubled(phi(z.scale(0.5)));
                for (a, b) in direct.iter().zip(&doubled) {
                    let tol = 1e-13 * a.abs().max(1.0);
                    assert!(a.sub(*b).abs() < tol, "|z| {r}: {a:?} vs {b:?}");
                }
            }
        }
    }

    #[test]
    fn steps_of_any_length_give_the_same_state_for_a_quadratic_input() {
        // The mode update is exact for a quadratic input: one step of 40 ms or 40 steps of
        // 1 ms over u(t) = 3 + 20·t − 150·t² end in the same state.
        let u = |t: f64| 3.0 + 20.0 * t - 150.0 * t * t;
        let (mut one, mut many) = (WkStepwise::new(), WkStepwise::new());
        let h = 0.04;
        let y1 = one.step(h, u(0.0), u(0.5 * h), u(h));
        let mut y2 = 0.0;
        for i in 0..40 {
            let t = i as f64 * 1e-3;
            y2 = many.step(1e-3, u(t), u(t + 0.5e-3), u(t + 1e-3));
        }
        assert!((y1 - y2).abs() < 1e-12 * y1.abs().max(1.0), "{y1} vs {y2}");
        for k in 0..4 {
            assert!(one.x[k].sub(many.x[k]).abs() < 1e-13, "mode {k}");
        }
    }

    #[test]
    fn the_stepwise_filter_has_the_analogue_gain_at_any_step() {
        // A unit sine through steps of 0.1 ms, 2 ms and 5 ms (the step the integrator
        // takes where the floor is smooth): RMS of the steady output = |Wk(f)|/√2.
        for f in [0.5, 1.0, 4.0, 8.0, 20.0] {
            for h in [1e-4, 2e-3, 5e-3] {
                let mut w = WkStepwise::new();
                let n = (20.0 / h) as usize;
                let x = |t: f64| (2.0 * PI * f * t).sin();
                for i in 0..n / 2 {
                    let t = i as f64 * h;
                    w.step(h, x(t), x(t + 0.5 * h), x(t + h));
                }
                let mut tail = WkStepwise {
                    sum_sq: 0.0,
                    time_s: 0.0,
                    ..w
                };
                for i in n / 2..n {
                    let t = i as f64 * h;
                    tail.step(h, x(t), x(t + 0.5 * h), x(t + h));
                }
                let gain = tail.rms() * 2f64.sqrt();
                // The quadratic input's error grows as (2πf·h)³; 0.1 % where 2πf·h ≤ 0.63.
                assert!(
                    (gain / wk_magnitude(f) - 1.0).abs() < 1e-3,
                    "{f} Hz, h {h}: {gain} vs {}",
                    wk_magnitude(f)
                );
            }
        }
    }

    #[test]
    fn stepwise_and_sampled_filters_agree_on_a_transient() {
        // A decaying 6 Hz burst: the bilinear filter at 100 kHz against the stepwise filter on
        // 1 ms steps.
        let x = |t: f64| (-3.0 * t).exp() * (2.0 * PI * 6.0 * t).sin() * 5.0;
        let dt = 1e-5;
        let n = (4.0 / dt) as usize;
        let sampled: Vec<f64> = (0..=n).map(|i| x(i as f64 * dt)).collect();
        let rms_sampled = wk_weighted_rms(&sampled, dt);
        let mut w = WkStepwise::new();
        let h = 1e-3;
        for i in 0..(4.0 / h) as usize {
            let t = i as f64 * h;
            w.step(h, x(t), x(t + 0.5 * h), x(t + h));
        }
        assert!(
            (w.rms() / rms_sampled - 1.0).abs() < 1e-4,
            "{} vs {rms_sampled}",
            w.rms()
        );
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
