//! Power spectral densities of a run's outputs (`sdu simulate --road iso8608:… --out`):
//! body acceleration and contact force by Welch's method ([`crate::iso8608::welch_psd`]:
//! Hann window, 50 % overlap, each segment's mean removed, one-sided density scaling so
//! that `Σ psd·Δf` is the variance — `scipy.signal.welch`'s conventions).
//!
//! Segment length ([`segment_len`]): the largest power of two at most an eighth of the
//! samples (so that at least 15 half-overlapping segments are averaged: the estimate's
//! scatter is about `1/√15` ≈ 26 % per bin, assumed adequate for a picture of the spectrum),
//! at least [`MIN_SEGMENT_LEN`] and at most [`MAX_SEGMENT_LEN`] samples. The frequency
//! resolution is `fs/L`.

use crate::iso8608::{Iso8608Error, MIN_SEGMENT_LEN, welch_psd};
use crate::simulate::RunResult;

/// Longest segment \[samples\] (2¹⁵: 3.3 s at the 10 kHz default sample rate, a resolution
/// of 0.31 Hz; assumed: finer than the body mode's half-power band of ~0.5 Hz).
pub const MAX_SEGMENT_LEN: usize = 1 << 15;

/// The Welch segment length for `samples` samples (module docs); `None` below
/// [`MIN_SEGMENT_LEN`].
pub fn segment_len(samples: usize) -> Option<usize> {
    if samples < MIN_SEGMENT_LEN {
        return None;
    }
    let target = (samples / 8).max(MIN_SEGMENT_LEN);
    // Largest power of two ≤ target.
    let l = 1usize << (usize::BITS - 1 - target.leading_zeros());
    Some(l.clamp(MIN_SEGMENT_LEN, MAX_SEGMENT_LEN))
}

/// The PSDs of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunPsd {
    /// Segment length \[samples\].
    pub segment_len: usize,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Frequencies `k·fs/L` \[Hz\].
    pub frequency_hz: Vec<f64>,
    /// Body acceleration \[(m/s²)²/Hz\].
    pub body_a_psd_m2_s4_per_hz: Vec<f64>,
    /// Contact force \[N²/Hz\].
    pub contact_force_psd_n2_per_hz: Vec<f64>,
}

/// Why a PSD could not be estimated.
#[derive(Debug, thiserror::Error)]
pub enum PsdError {
    /// Too few samples for one segment.
    #[error(
        "{samples} samples: a PSD needs at least {MIN_SEGMENT_LEN} (raise --duration or --sample-rate)"
    )]
    TooShort {
        /// Samples in the run.
        samples: usize,
    },
    /// A column is missing.
    #[error("the run has no column {0}")]
    Missing(&'static str),
    /// The estimate failed (a non-finite sample).
    #[error("{column}: {source}")]
    Welch {
        /// The column.
        column: &'static str,
        /// Why.
        source: Iso8608Error,
    },
}

/// One-sided PSD of `samples` taken `1/fs` apart with segment length `len` (module docs):
/// `(frequencies [Hz], psd [unit²/Hz])`.
pub fn psd(samples: &[f64], fs_hz: f64, len: usize) -> Result<(Vec<f64>, Vec<f64>), Iso8608Error> {
    welch_psd(samples, 1.0 / fs_hz, len)
}

/// The body-acceleration and contact-force PSDs of run `r` (module docs).
pub fn run_psd(r: &RunResult) -> Result<RunPsd, PsdError> {
    let col = |name: &'static str| r.series.column(name).ok_or(PsdError::Missing(name));
    let a = col("body_a_m_s2")?;
    let fc = col("contact_force_n")?;
    let len = segment_len(a.len()).ok_or(PsdError::TooShort { samples: a.len() })?;
    let fs = r.spec.sample_rate_hz;
    let est = |column: &'static str, y: &[f64]| {
        psd(y, fs, len).map_err(|source| PsdError::Welch { column, source })
    };
    let (f, pa) = est("body_a_m_s2", a)?;
    let (_, pf) = est("contact_force_n", fc)?;
    Ok(RunPsd {
        segment_len: len,
        sample_rate_hz: fs,
        frequency_hz: f,
        body_a_psd_m2_s4_per_hz: pa,
        contact_force_psd_n2_per_hz: pf,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;
    use rand::{RngExt, SeedableRng};

    fn integral(f: &[f64], p: &[f64]) -> f64 {
        p.iter().sum::<f64>() * (f[1] - f[0])
    }

    fn variance(y: &[f64]) -> f64 {
        let m = y.iter().sum::<f64>() / y.len() as f64;
        y.iter().map(|v| (v - m).powi(2)).sum::<f64>() / y.len() as f64
    }

    #[test]
    fn segment_lengths() {
        assert_eq!(segment_len(7), None);
        assert_eq!(segment_len(8), Some(8));
        assert_eq!(segment_len(500), Some(32));
        assert_eq!(segment_len(80_000), Some(8192));
        assert_eq!(segment_len(10_000_000), Some(MAX_SEGMENT_LEN));
    }

    /// A sine of amplitude A: Parseval, ∫PSD df = A²/2 within 1 %, the peak at its bin.
    #[test]
    fn a_sine_integrates_to_half_its_amplitude_squared() {
        let (fs, f0, amp) = (1000.0, 12.5, 0.3);
        let y: Vec<f64> = (0..80_000)
            .map(|k| amp * (2.0 * PI * f0 * f64::from(k) / fs).sin())
            .collect();
        let len = segment_len(y.len()).expect("len");
        let (f, p) = psd(&y, fs, len).expect("psd");
        let total = integral(&f, &p);
        assert!((total / (amp * amp / 2.0) - 1.0).abs() < 0.01, "{total}");
        let peak = p
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, _)| f[k])
            .expect("peak");
        assert!((peak - f0).abs() <= f[1] - f[0], "{peak}");
    }

    /// White noise of variance σ²: ∫PSD df = σ² within 1 %, and the level 2σ²/fs (one-sided)
    /// away from the ends within 5 % on average.
    #[test]
    fn white_noise_is_flat_at_its_variance() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let fs = 500.0;
        let y: Vec<f64> = (0..200_000)
            .map(|_| {
                // Uniform on [−√3, √3): variance 1.
                (2.0 * rng.random::<f64>() - 1.0) * 3f64.sqrt()
            })
            .collect();
        let var = variance(&y);
        let len = segment_len(y.len()).expect("len");
        let (f, p) = psd(&y, fs, len).expect("psd");
        let total = integral(&f, &p);
        assert!((total / var - 1.0).abs() < 0.01, "{total} vs {var}");
        let mid = &p[2..p.len() - 2];
        let level = mid.iter().sum::<f64>() / mid.len() as f64;
        assert!((level / (2.0 * var / fs) - 1.0).abs() < 0.05, "{level}");
    }
}
