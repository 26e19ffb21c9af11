//! ISO 8608 random floor (road) profiles: synthesis, PSD estimation and classification.
//!
//! # Roughness model
//!
//! ISO 8608:2016 describes the vertical displacement of a travelled surface by its one-sided
//! displacement power spectral density (PSD) over spatial frequency `n` [cycles/m]:
//!
//! ```text
//! Gd(n) = Gd(n0) · (n / n0)^(-w),   n0 = 0.1 cycles/m,   w = 2 (waviness)
//! ```
//!
//! `Gd` is in m²/(cycles/m) = m³. The standard's table of road classes (ISO 8608:2016 Table 3)
//! gives, for each class A–H, a lower bound, a geometric mean and an upper bound of `Gd(n0)`.
//! Each class spans a factor 4 (its bounds are the geometric mean ÷2 and ×2; the mean is the
//! geometric mean of the bounds) and each class is 4× the previous one. This module uses the
//! geometric means, [`RoughnessClass::gd_n0_m3`]:
//!
//! | class | `Gd(n0)` [1e-6 m³] | range [1e-6 m³] |
//! |-------|-------------------:|-----------------|
//! | A     |     16             | < 32            |
//! | B     |     64             | 32 – 128        |
//! | C     |    256             | 128 – 512       |
//! | D     |   1024             | 512 – 2048      |
//! | E     |   4096             | 2048 – 8192     |
//! | F     |  16384             | 8192 – 32768    |
//! | G     |  65536             | 32768 – 131072  |
//! | H     | 262144             | ≥ 131072        |
//!
//! # Synthesis: sum of harmonics
//!
//! [`Iso8608Profile`] is the classic sinusoid-superposition ("sum of harmonics") realisation
//! of that PSD, as used with ISO 8608 in e.g. Tyan, Hong, Tu & Jeng, "Generation of random
//! road profiles", J. Advanced Engineering 4(2), 2009, and Agostinacchio, Ciampa & Olita,
//! "The vibrations induced by surface irregularities in road pavements – a Matlab approach",
//! European Transport Research Review 6, 2014:
//!
//! ```text
//! z(x) = Σ_{i=0}^{N-1} sqrt(2 · Gd(n_i) · Δn) · cos(2π n_i x + φ_i)
//! Δn   = (n_max − n_min) / N
//! n_i  = n_min + (i + u_i) · Δn,   u_i ~ U[0, 1)
//! φ_i  ~ U[0, 2π)
//! ```
//!
//! Parameters ([`Iso8608Spec`]): the class, a `u64` seed, the band `[n_min, n_max]`
//! (default 0.011 – 2.83 cycles/m, i.e. wavelengths ≈ 0.35 – 91 m, the spatial frequency range
//! of ISO 8608) and the harmonic count `N` (default 512).
//!
//! Deliberate choice: each frequency `n_i` is **jittered** uniformly inside its own bin
//! (`u_i`) instead of being placed at the bin centre. With fixed, equally spaced frequencies
//! the profile would repeat exactly every `1/Δn` metres (≈ 182 m with the defaults); with the
//! jitter it does not repeat, and the expected power of each bin, `E[Gd(n_i)]·Δn`, equals the
//! exact integral of `Gd` over the bin. Both `u_i` and `φ_i` come from a
//! [`rand_chacha::ChaCha8Rng`] seeded with [`SeedableRng::seed_from_u64`] (for each harmonic,
//! in order: `u_i` then `φ_i`), so the same spec always gives the bit-identical harmonic table.
//!
//! The amplitudes, angular spatial frequencies `k_i = 2π n_i` [rad/m] and phases are built once
//! in [`Iso8608Profile::new`]; evaluation ([`Iso8608Profile::height_m`],
//! [`Iso8608Profile::derivatives`]) only sums them and never allocates. For uniformly spaced
//! samples, [`Iso8608Profile::sample_uniform`] is much cheaper than repeated point evaluation.
//!
//! # Analysis: Welch PSD and classification
//!
//! [`welch_psd`] estimates the one-sided PSD of a uniformly sampled profile (Hann window, 50 %
//! overlap, segment mean removed, density scaling so that `Σ psd·df` ≈ variance — the
//! conventions of `scipy.signal.welch` with its defaults). It uses a small private radix-2 FFT,
//! so the segment length must be a power of two. [`classify`] fits `Gd(n0)` with `w = 2` fixed
//! and returns the ISO class whose range contains it.
//!
//! Units: distances in m, heights in m, spatial frequencies in cycles/m, PSD in m³.

use core::f64::consts::PI;
use core::fmt;
use core::str::FromStr;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Reference spatial frequency `n0` of ISO 8608 [cycles/m].
pub const N0_CYCLES_PER_M: f64 = 0.1;

/// Waviness exponent `w` of the ISO 8608 PSD model [-].
pub const WAVINESS: f64 = 2.0;

/// Default lower spatial frequency of the synthesised band [cycles/m] (ISO 8608 range).
pub const DEFAULT_N_MIN_CYCLES_PER_M: f64 = 0.011;

/// Default upper spatial frequency of the synthesised band [cycles/m] (ISO 8608 range).
pub const DEFAULT_N_MAX_CYCLES_PER_M: f64 = 2.83;

/// Default number of harmonics of the synthesis.
pub const DEFAULT_HARMONICS: usize = 512;

/// Largest accepted number of harmonics (bounds the setup allocation and evaluation cost).
pub const MAX_HARMONICS: usize = 1 << 20;

/// Smallest accepted Welch segment length (samples).
pub const MIN_SEGMENT_LEN: usize = 8;

/// Largest segment length [`classify`] chooses (samples).
const CLASSIFY_MAX_SEGMENT_LEN: usize = 1 << 14;

/// Number of octave bands [`classify`] needs at least inside its fit band.
const CLASSIFY_MIN_BANDS: usize = 3;

/// Geometric-mean `Gd(n0)` of classes A..H in 1e-6 m³ — ISO 8608:2016 Table 3
/// (each class is 4× the previous; the class bounds are these values ÷2 and ×2).
const GD_N0_GEOMEAN_1E6_M3: [f64; 8] = [
    16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
];

/// ISO 8608 road roughness class, A (smoothest) to H (roughest).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum RoughnessClass {
    /// Class A: `Gd(n0)` = 16e-6 m³ (below 32e-6 m³).
    A,
    /// Class B: `Gd(n0)` = 64e-6 m³ (32e-6 – 128e-6 m³).
    B,
    /// Class C: `Gd(n0)` = 256e-6 m³ (128e-6 – 512e-6 m³).
    C,
    /// Class D: `Gd(n0)` = 1024e-6 m³ (512e-6 – 2048e-6 m³).
    D,
    /// Class E: `Gd(n0)` = 4096e-6 m³ (2048e-6 – 8192e-6 m³).
    E,
    /// Class F: `Gd(n0)` = 16384e-6 m³ (8192e-6 – 32768e-6 m³).
    F,
    /// Class G: `Gd(n0)` = 65536e-6 m³ (32768e-6 – 131072e-6 m³).
    G,
    /// Class H: `Gd(n0)` = 262144e-6 m³ (131072e-6 m³ and above).
    H,
}

impl RoughnessClass {
    /// All classes, smoothest first.
    pub const ALL: [RoughnessClass; 8] = [
        RoughnessClass::A,
        RoughnessClass::B,
        RoughnessClass::C,
        RoughnessClass::D,
        RoughnessClass::E,
        RoughnessClass::F,
        RoughnessClass::G,
        RoughnessClass::H,
    ];

    fn index(self) -> usize {
        self as usize
    }

    /// Geometric-mean displacement PSD at `n0 = 0.1` cycles/m, `Gd(n0)` \[m³\]
    /// (ISO 8608:2016 Table 3; A = 16e-6 m³ … H = 262144e-6 m³).
    pub fn gd_n0_m3(self) -> f64 {
        GD_N0_GEOMEAN_1E6_M3[self.index()] * 1e-6
    }

    /// Class range of `Gd(n0)` \[m³\] as `(lower, upper)`: the geometric mean ÷2 and ×2, with
    /// `lower = 0` for A and `upper = +∞` for H. A value belongs to the class when
    /// `lower <= Gd(n0) < upper`.
    pub fn bounds_m3(self) -> (f64, f64) {
        let mean = self.gd_n0_m3();
        let lower = if self == RoughnessClass::A {
            0.0
        } else {
            0.5 * mean
        };
        let upper = if self == RoughnessClass::H {
            f64::INFINITY
        } else {
            2.0 * mean
        };
        (lower, upper)
    }

    /// The class whose range ([`RoughnessClass::bounds_m3`]) contains `gd_n0_m3` \[m³\];
    /// `None` for a negative or non-finite value.
    pub fn from_gd_n0_m3(gd_n0_m3: f64) -> Option<Self> {
        if !gd_n0_m3.is_finite() || gd_n0_m3 < 0.0 {
            return None;
        }
        // H's upper bound is +∞, so a finite value always finds a class.
        Self::ALL.into_iter().find(|c| gd_n0_m3 < c.bounds_m3().1)
    }

    /// The ISO 8608 model PSD of this class, `Gd(n) = Gd(n0)·(n/n0)^-2` \[m³\], unbounded in
    /// frequency; `+∞` at `n = 0` and `NaN` for negative or non-finite `n`.
    pub fn psd_m3(self, n_cycles_per_m: f64) -> f64 {
        if n_cycles_per_m.is_nan() || n_cycles_per_m < 0.0 {
            return f64::NAN;
        }
        let r = n_cycles_per_m / N0_CYCLES_PER_M;
        self.gd_n0_m3() / (r * r)
    }

    /// The class for a letter `'A'..='H'` (case-insensitive).
    pub fn from_letter(c: char) -> Option<Self> {
        match c.to_ascii_uppercase() {
            'A' => Some(RoughnessClass::A),
            'B' => Some(RoughnessClass::B),
            'C' => Some(RoughnessClass::C),
            'D' => Some(RoughnessClass::D),
            'E' => Some(RoughnessClass::E),
            'F' => Some(RoughnessClass::F),
            'G' => Some(RoughnessClass::G),
            'H' => Some(RoughnessClass::H),
            _ => None,
        }
    }

    /// The upper-case letter of the class.
    pub fn letter(self) -> char {
        ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'][self.index()]
    }
}

impl fmt::Display for RoughnessClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl FromStr for RoughnessClass {
    type Err = Iso8608Error;

    /// Parses `"A"`..`"H"`, case-insensitive, surrounding whitespace ignored.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let mut chars = s.trim().chars();
        match (chars.next(), chars.next()) {
            (Some(c), None) => Self::from_letter(c),
            _ => None,
        }
        .ok_or_else(|| Iso8608Error::UnknownClass {
            input: s.to_owned(),
        })
    }
}

/// Errors of this module. Every message names the allowed values or range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Iso8608Error {
    /// The spatial frequency band of an [`Iso8608Spec`] is not `0 < n_min < n_max < ∞`.
    #[error(
        "invalid spatial frequency band [{n_min_cycles_per_m}, {n_max_cycles_per_m}] cycles/m: \
         need finite limits with 0 < n_min < n_max (ISO 8608 range: 0.011 to 2.83 cycles/m)"
    )]
    InvalidBand {
        /// Requested lower limit [cycles/m].
        n_min_cycles_per_m: f64,
        /// Requested upper limit [cycles/m].
        n_max_cycles_per_m: f64,
    },
    /// The harmonic count is zero or too large.
    #[error("invalid harmonic count {harmonics}: allowed 1 to {max}")]
    InvalidHarmonics {
        /// Requested count.
        harmonics: usize,
        /// Largest accepted count ([`MAX_HARMONICS`]).
        max: usize,
    },
    /// A roughness class string is not one of `A`..`H`.
    #[error(
        "unknown ISO 8608 roughness class {input:?}: allowed A, B, C, D, E, F, G, H \
         (case-insensitive)"
    )]
    UnknownClass {
        /// The rejected input.
        input: String,
    },
    /// The sample spacing is not finite and positive.
    #[error("invalid sample spacing {dx_m} m: must be finite and > 0")]
    InvalidSpacing {
        /// Rejected spacing \[m\].
        dx_m: f64,
    },
    /// The Welch segment length is not a power of two of at least [`MIN_SEGMENT_LEN`].
    #[error("invalid segment length {segment_len}: must be a power of two >= {min}")]
    InvalidSegmentLength {
        /// Rejected segment length (samples).
        segment_len: usize,
        /// Smallest accepted length.
        min: usize,
    },
    /// Fewer samples than the operation needs.
    #[error("too few samples: got {samples}, need at least {needed}")]
    TooFewSamples {
        /// Number of samples given.
        samples: usize,
        /// Number needed.
        needed: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not finite ({value}); all samples must be finite")]
    NonFiniteSample {
        /// Index of the first offending sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The profile is too short or too coarsely sampled for [`classify`].
    #[error(
        "profile too short or too coarse to classify: the usable fit band \
         [{n_lo_cycles_per_m:.4}, {n_hi_cycles_per_m:.4}] cycles/m holds {bands} octave bands, \
         need at least {min}; use a longer profile (several times 90 m) sampled at dx <= 0.14 m"
    )]
    FitBandTooNarrow {
        /// Lower end of the usable band [cycles/m].
        n_lo_cycles_per_m: f64,
        /// Upper end of the usable band [cycles/m].
        n_hi_cycles_per_m: f64,
        /// Octave bands found.
        bands: usize,
        /// Octave bands needed.
        min: usize,
    },
    /// The estimated PSD vanishes in a fit band (e.g. a perfectly flat profile).
    #[error(
        "the profile has no power in the octave band centred at {n_center_cycles_per_m:.4} \
         cycles/m; a log-PSD fit needs a PSD > 0 throughout the fit band"
    )]
    NoPower {
        /// Centre of the empty band [cycles/m].
        n_center_cycles_per_m: f64,
    },
}

/// Parameters of a synthesised ISO 8608 profile.
#[derive(Clone, Debug)]
pub struct Iso8608Spec {
    /// Roughness class (sets `Gd(n0)`).
    pub class: RoughnessClass,
    /// Seed of the `ChaCha8Rng` drawing frequency jitter and phases.
    pub seed: u64,
    /// Lower limit of the synthesised band [cycles/m] (default 0.011).
    pub n_min_cycles_per_m: f64,
    /// Upper limit of the synthesised band [cycles/m] (default 2.83).
    pub n_max_cycles_per_m: f64,
    /// Number of harmonics (default 512).
    pub harmonics: usize,
}

impl Iso8608Spec {
    /// A spec with the default band (0.011 – 2.83 cycles/m) and harmonic count (512).
    pub fn new(class: RoughnessClass, seed: u64) -> Self {
        Self {
            class,
            seed,
            n_min_cycles_per_m: DEFAULT_N_MIN_CYCLES_PER_M,
            n_max_cycles_per_m: DEFAULT_N_MAX_CYCLES_PER_M,
            harmonics: DEFAULT_HARMONICS,
        }
    }
}

/// A synthesised ISO 8608 profile: a fixed table of harmonics built once from an
/// [`Iso8608Spec`]. See the module docs for the method.
#[derive(Clone, Debug)]
pub struct Iso8608Profile {
    class: RoughnessClass,
    n_min_cycles_per_m: f64,
    n_max_cycles_per_m: f64,
    /// Amplitudes `sqrt(2·Gd(n_i)·Δn)` \[m\].
    amplitudes_m: Vec<f64>,
    /// Angular spatial frequencies `k_i = 2π n_i` [rad/m].
    wavenumbers_rad_per_m: Vec<f64>,
    /// Phases `φ_i` \[rad\].
    phases_rad: Vec<f64>,
    /// Optional cubic Hermite table of the realisation over a stretch of path.
    table: Option<HermiteTable>,
}

/// Height and slope of a profile at equally spaced nodes; evaluated by cubic Hermite
/// interpolation (C¹, error ≈ (k·dx)⁴/384 of the amplitude of a harmonic of wavenumber k).
#[derive(Clone, Debug)]
struct HermiteTable {
    x0_m: f64,
    dx_m: f64,
    /// `(z, dz/dx)` at `x0 + j·dx`.
    nodes: Vec<(f64, f64)>,
}

impl HermiteTable {
    /// `(z, dz/dx, d²z/dx²)` at `x`, or `None` outside the table.
    fn eval(&self, x: f64) -> Option<(f64, f64, f64)> {
        let u = (x - self.x0_m) / self.dx_m;
        if !(u >= 0.0 && u < (self.nodes.len() - 1) as f64) {
            return None;
        }
        let j = u.floor() as usize;
        let t = u - j as f64;
        let h = self.dx_m;
        let (z0, m0) = self.nodes[j];
        let (z1, m1) = self.nodes[j + 1];
        Some(hermite(t, h, (z0, m0), (z1, m1)))
    }
}

impl Iso8608Profile {
    /// Builds the harmonic table. Errors on a band that is not `0 < n_min < n_max < ∞` or on a
    /// harmonic count outside `1..=MAX_HARMONICS`.
    pub fn new(spec: &Iso8608Spec) -> Result<Self, Iso8608Error> {
        let (n_min, n_max) = (spec.n_min_cycles_per_m, spec.n_max_cycles_per_m);
        let band_ok = n_min.is_finite() && n_max.is_finite() && n_min > 0.0 && n_max > n_min;
        if !band_ok {
            return Err(Iso8608Error::InvalidBand {
                n_min_cycles_per_m: n_min,
                n_max_cycles_per_m: n_max,
            });
        }
        if spec.harmonics == 0 || spec.harmonics > MAX_HARMONICS {
            return Err(Iso8608Error::InvalidHarmonics {
                harmonics: spec.harmonics,
                max: MAX_HARMONICS,
            });
        }
        let count = spec.harmonics;
        let dn = (n_max - n_min) / count as f64;
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let mut amplitudes_m = Vec::with_capacity(count);
        let mut wavenumbers_rad_per_m = Vec::with_capacity(count);
        let mut phases_rad = Vec::with_capacity(count);
        for i in 0..count {
            let jitter: f64 = rng.random(); // [0, 1)
            let phase_unit: f64 = rng.random(); // [0, 1)
            // Stay inside the band even if rounding pushes the last bin's edge.
            let n = (n_min + (i as f64 + jitter) * dn).clamp(n_min, n_max);
            amplitudes_m.push((2.0 * spec.class.psd_m3(n) * dn).sqrt());
            wavenumbers_rad_per_m.push(2.0 * PI * n);
            phases_rad.push(2.0 * PI * phase_unit);
        }
        Ok(Self {
            class: spec.class,
            n_min_cycles_per_m: n_min,
            n_max_cycles_per_m: n_max,
            amplitudes_m,
            wavenumbers_rad_per_m,
            phases_rad,
            table: None,
        })
    }

    /// Tabulate the realisation over `[x_min_m, x_max_m]` (height and slope at nodes 1/64 of
    /// the shortest wavelength apart), so that [`Self::derivatives`] costs one cubic
    /// instead of a sum over every harmonic there; outside the stretch it stays analytic.
    /// The interpolation error is below 3·10⁻⁷ of each harmonic's amplitude (Hermite
    /// remainder `(k·dx)⁴/384` with `k·dx ≤ 2π/64`). A stretch that is empty, not finite or
    /// longer than 10 km leaves the profile untabulated.
    pub fn tabulate(&mut self, x_min_m: f64, x_max_m: f64) {
        let dx = self.shortest_wavelength_m() / 64.0;
        let len = x_max_m - x_min_m;
        if !(len.is_finite() && len > 0.0 && len <= 1e4 && dx > 0.0) {
            self.table = None;
            return;
        }
        let count = (len / dx).ceil() as usize + 2;
        self.table = None;
        let nodes = (0..count)
            .map(|j| {
                let (z, dz, _) = self.derivatives(x_min_m + j as f64 * dx);
                (z, dz)
            })
            .collect();
        self.table = Some(HermiteTable {
            x0_m: x_min_m,
            dx_m: dx,
            nodes,
        });
    }

    /// Whether a stretch is tabulated.
    pub fn is_tabulated(&self) -> bool {
        self.table.is_some()
    }

    /// The roughness class the profile was built for.
    pub fn class(&self) -> RoughnessClass {
        self.class
    }

    /// Number of harmonics.
    pub fn harmonics(&self) -> usize {
        self.amplitudes_m.len()
    }

    /// Height z \[m\] at distance `x_m` \[m\] along the path.
    pub fn height_m(&self, x_m: f64) -> f64 {
        self.amplitudes_m
            .iter()
            .zip(&self.wavenumbers_rad_per_m)
            .zip(&self.phases_rad)
            .map(|((&a, &k), &phi)| a * (k * x_m + phi).cos())
            .sum()
    }

    /// Height z \[m\] at distance `x_m` \[m\] and its first and second spatial derivatives:
    /// `(z [m], dz/dx [-], d²z/dx² [1/m])`, evaluated analytically — or, inside a stretch
    /// prepared by [`Self::tabulate`], from its cubic table. Does not allocate.
    pub fn derivatives(&self, x_m: f64) -> (f64, f64, f64) {
        if let Some(v) = self.table.as_ref().and_then(|t| t.eval(x_m)) {
            return v;
        }
        let mut z = 0.0;
        let mut dz = 0.0;
        let mut d2z = 0.0;
        for ((&a, &k), &phi) in self
            .amplitudes_m
            .iter()
            .zip(&self.wavenumbers_rad_per_m)
            .zip(&self.phases_rad)
        {
            let (s, c) = (k * x_m + phi).sin_cos();
            z += a * c;
            dz -= a * k * s;
            d2z -= a * k * k * c;
        }
        (z, dz, d2z)
    }

    /// Heights \[m\] at `x0_m + j·dx_m` for `j = 0..count`, equal to [`Self::height_m`] up to
    /// rounding (|difference| ≲ 1e-12 of the RMS height) but much cheaper: each harmonic is
    /// advanced by a complex rotation per sample and re-anchored exactly every 256 samples.
    /// Non-finite `x0_m` or `dx_m` give NaN heights.
    pub fn sample_uniform(&self, x0_m: f64, dx_m: f64, count: usize) -> Vec<f64> {
        const BLOCK: usize = 256;
        let mut out = vec![0.0; count];
        for ((&a, &k), &phi) in self
            .amplitudes_m
            .iter()
            .zip(&self.wavenumbers_rad_per_m)
            .zip(&self.phases_rad)
        {
            let (rot_s, rot_c) = (k * dx_m).sin_cos();
            for (block_index, block) in out.chunks_mut(BLOCK).enumerate() {
                let x_start = x0_m + (block_index * BLOCK) as f64 * dx_m;
                let (mut s, mut c) = (k * x_start + phi).sin_cos();
                for z in block.iter_mut() {
                    *z += a * c;
                    let c_next = c * rot_c - s * rot_s;
                    s = s * rot_c + c * rot_s;
                    c = c_next;
                }
            }
        }
        out
    }

    /// The target one-sided PSD of this profile, `Gd(n) = Gd(n0)·(n/n0)^-2` \[m³\], inside the
    /// synthesised band `[n_min, n_max]` and 0 outside it (the profile has no power there).
    pub fn target_psd_m3(&self, n_cycles_per_m: f64) -> f64 {
        if n_cycles_per_m >= self.n_min_cycles_per_m && n_cycles_per_m <= self.n_max_cycles_per_m {
            self.class.psd_m3(n_cycles_per_m)
        } else {
            0.0
        }
    }

    /// RMS height of the profile \[m\]: `sqrt(Σ a_i² / 2)`, the exact standard deviation of
    /// the realisation over an infinite path.
    pub fn rms_height_m(&self) -> f64 {
        (0.5 * self.amplitudes_m.iter().map(|a| a * a).sum::<f64>()).sqrt()
    }

    /// Shortest wavelength in the profile \[m\], `1/n_max`; lets the caller cap the integrator
    /// step (resolve it with several steps at the travel speed).
    pub fn shortest_wavelength_m(&self) -> f64 {
        1.0 / self.n_max_cycles_per_m
    }
}

/// One-sided PSD estimate of a uniformly sampled profile by Welch's method.
///
/// Segments of `segment_len` samples (a power of two, at least [`MIN_SEGMENT_LEN`]) overlap
/// by 50 %; each has its mean removed and is multiplied by a periodic Hann window
/// `w[j] = 0.5 − 0.5·cos(2π j / L)`; the modified periodograms are averaged. Density scaling:
/// `psd[k] = c_k · |X_k|² / (fs · Σ w²)` with `fs = 1/dx` and `c_k = 2` except at 0 and
/// Nyquist, so that `Σ psd·Δf` ≈ the variance. Trailing samples that do not fill a segment are
/// ignored. Returns `(frequencies [cycles/m], psd [m³])`, both of length `segment_len/2 + 1`,
/// frequencies `k / (segment_len·dx)`.
///
/// Errors: `dx_m` not finite and positive, bad `segment_len`, fewer samples than
/// `segment_len`, a non-finite sample.
pub fn welch_psd(
    samples: &[f64],
    dx_m: f64,
    segment_len: usize,
) -> Result<(Vec<f64>, Vec<f64>), Iso8608Error> {
    if !(dx_m.is_finite() && dx_m > 0.0) {
        return Err(Iso8608Error::InvalidSpacing { dx_m });
    }
    if !segment_len.is_power_of_two() || segment_len < MIN_SEGMENT_LEN {
        return Err(Iso8608Error::InvalidSegmentLength {
            segment_len,
            min: MIN_SEGMENT_LEN,
        });
    }
    if samples.len() < segment_len {
        return Err(Iso8608Error::TooFewSamples {
            samples: samples.len(),
            needed: segment_len,
        });
    }
    if let Some((index, &value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Iso8608Error::NonFiniteSample { index, value });
    }

    let len = segment_len;
    let hop = len / 2;
    let segments = (samples.len() - len) / hop + 1;
    let window: Vec<f64> = (0..len)
        .map(|j| 0.5 - 0.5 * (2.0 * PI * j as f64 / len as f64).cos())
        .collect();
    let window_power: f64 = window.iter().map(|w| w * w).sum();
    let fft = Fft::new(len);
    let mut re = vec![0.0; len];
    let mut im = vec![0.0; len];
    let bins = len / 2 + 1;
    let mut psd = vec![0.0; bins];

    for s in 0..segments {
        let segment = &samples[s * hop..s * hop + len];
        let mean = segment.iter().sum::<f64>() / len as f64;
        for (((r, i), &v), &w) in re.iter_mut().zip(im.iter_mut()).zip(segment).zip(&window) {
            *r = (v - mean) * w;
            *i = 0.0;
        }
        fft.forward(&mut re, &mut im);
        for (k, p) in psd.iter_mut().enumerate() {
            *p += re[k] * re[k] + im[k] * im[k];
        }
    }

    let fs = 1.0 / dx_m;
    let scale = 1.0 / (fs * window_power * segments as f64);
    for (k, p) in psd.iter_mut().enumerate() {
        let one_sided = if k == 0 || k == len / 2 { 1.0 } else { 2.0 };
        *p *= scale * one_sided;
    }
    let df = 1.0 / (len as f64 * dx_m);
    let freqs = (0..bins).map(|k| k as f64 * df).collect();
    Ok((freqs, psd))
}

/// Classifies a measured (or synthesised) profile sampled every `dx_m` metres.
///
/// Returns `(class, Gd(n0) [m³])`. Procedure:
/// 1. [`welch_psd`] with the largest power-of-two segment of at most a quarter of the samples
///    (so ≥ 7 overlapping segments are averaged), capped at 16384 samples.
/// 2. Fit band: `[max(0.011, 4·Δf), min(2.83, 0.4/dx)]` cycles/m (ISO 8608 range, excluding
///    the lowest Welch bins, which the mean removal and the window distort, and the top 20 %
///    below the Nyquist frequency).
/// 3. Octave bands centred at `n0·2^m` (edges ×/÷ √2) lying wholly inside the fit band; in
///    each, `G_b = Σ psd_k / Σ (n_k/n0)^-2` over the Welch bins of the band (the band-averaged
///    PSD divided by the band-averaged model shape).
/// 4. Least squares on the log PSD with the slope fixed at `w = 2`: each band contributes
///    one equally weighted point, so `ln Gd(n0) = mean_b ln G_b`.
/// 5. The class whose range contains `Gd(n0)` ([`RoughnessClass::from_gd_n0_m3`]).
///
/// Octave (not narrower) bands keep the estimate stable for sum-of-harmonics profiles, whose
/// lines are sparse at low frequency. Errors: bad `dx_m`, a non-finite sample, fewer than 3
/// octave bands in the fit band (profile too short or too coarse) or a band with no power.
pub fn classify(samples: &[f64], dx_m: f64) -> Result<(RoughnessClass, f64), Iso8608Error> {
    if !(dx_m.is_finite() && dx_m > 0.0) {
        return Err(Iso8608Error::InvalidSpacing { dx_m });
    }
    let min_samples = 4 * MIN_SEGMENT_LEN;
    if samples.len() < min_samples {
        return Err(Iso8608Error::TooFewSamples {
            samples: samples.len(),
            needed: min_samples,
        });
    }
    let quarter = samples.len() / 4;
    let segment_len =
        (1usize << (usize::BITS - 1 - quarter.leading_zeros())).min(CLASSIFY_MAX_SEGMENT_LEN);
    let (freqs, psd) = welch_psd(samples, dx_m, segment_len)?;

    let df = 1.0 / (segment_len as f64 * dx_m);
    let n_lo = DEFAULT_N_MIN_CYCLES_PER_M.max(4.0 * df);
    let n_hi = DEFAULT_N_MAX_CYCLES_PER_M.min(0.4 / dx_m);

    let mut log_sum = 0.0;
    let mut bands = 0usize;
    if n_hi > n_lo {
        // Octave centres n0·2^m with the whole band [c/√2, c·√2] inside [n_lo, n_hi].
        let mut m = (n_lo / N0_CYCLES_PER_M).log2().floor() as i32;
        loop {
            let center = N0_CYCLES_PER_M * 2f64.powi(m);
            let lo = center / core::f64::consts::SQRT_2;
            let hi = center * core::f64::consts::SQRT_2;
            if hi > n_hi {
                break;
            }
            if lo >= n_lo {
                let mut power = 0.0;
                let mut shape = 0.0;
                for (&n, &p) in freqs.iter().zip(&psd) {
                    if n >= lo && n < hi {
                        let r = n / N0_CYCLES_PER_M;
                        power += p;
                        shape += 1.0 / (r * r);
                    }
                }
                if shape > 0.0 {
                    if power <= 0.0 {
                        return Err(Iso8608Error::NoPower {
                            n_center_cycles_per_m: center,
                        });
                    }
                    log_sum += (power / shape).ln();
                    bands += 1;
                }
            }
            m += 1;
        }
    }
    if bands < CLASSIFY_MIN_BANDS {
        return Err(Iso8608Error::FitBandTooNarrow {
            n_lo_cycles_per_m: n_lo,
            n_hi_cycles_per_m: n_hi,
            bands,
            min: CLASSIFY_MIN_BANDS,
        });
    }
    let gd_n0 = (log_sum / bands as f64).exp();
    let class = RoughnessClass::from_gd_n0_m3(gd_n0).ok_or(Iso8608Error::NoPower {
        n_center_cycles_per_m: N0_CYCLES_PER_M,
    })?;
    Ok((class, gd_n0))
}

/// Plain iterative radix-2 decimation-in-time complex FFT (forward, unnormalised:
/// `X_k = Σ_j x_j · e^{-2πi jk/N}`), on split real/imaginary arrays.
pub(crate) struct Fft {
    len: usize,
    /// `e^{-2πi j/N}` for `j = 0..N/2`, as (cos, -sin).
    twiddle_re: Vec<f64>,
    twiddle_im: Vec<f64>,
}

impl Fft {
    /// `len` must be a power of two (checked by the callers).
    pub(crate) fn new(len: usize) -> Self {
        let half = len / 2;
        let (twiddle_re, twiddle_im) = (0..half)
            .map(|j| {
                let (s, c) = (-2.0 * PI * j as f64 / len as f64).sin_cos();
                (c, s)
            })
            .unzip();
        Self {
            len,
            twiddle_re,
            twiddle_im,
        }
    }

    pub(crate) fn forward(&self, re: &mut [f64], im: &mut [f64]) {
        let n = self.len;
        debug_assert!(n.is_power_of_two() && re.len() == n && im.len() == n);
        if n < 2 {
            return;
        }
        // Bit-reversal permutation.
        let bits = n.trailing_zeros();
        for i in 0..n {
            let j = i.reverse_bits() >> (usize::BITS - bits);
            if j > i {
                re.swap(i, j);
                im.swap(i, j);
            }
        }
        // Butterflies.
        let mut size = 2;
        while size <= n {
            let half = size / 2;
            let stride = n / size;
            for start in (0..n).step_by(size) {
                for j in 0..half {
                    let (wr, wi) = (self.twiddle_re[j * stride], self.twiddle_im[j * stride]);
                    let (a, b) = (start + j, start + j + half);
                    let tr = re[b] * wr - im[b] * wi;
                    let ti = re[b] * wi + im[b] * wr;
                    re[b] = re[a] - tr;
                    im[b] = im[a] - ti;
                    re[a] += tr;
                    im[a] += ti;
                }
            }
            size *= 2;
        }
    }
}

/// The cubic Hermite interpolant between two nodes `(height, slope)` a step `h` apart, at
/// the fraction `t` of the step: height, slope and curvature (the tabulated floors of this
/// module and of `factory_floor` read their tables through it).
#[inline]
pub(crate) fn hermite(
    t: f64,
    h: f64,
    (z0, m0): (f64, f64),
    (z1, m1): (f64, f64),
) -> (f64, f64, f64) {
    let (t2, t3) = (t * t, t * t * t);
    let z = (2.0 * t3 - 3.0 * t2 + 1.0) * z0
        + (t3 - 2.0 * t2 + t) * h * m0
        + (-2.0 * t3 + 3.0 * t2) * z1
        + (t3 - t2) * h * m1;
    let dz = ((6.0 * t2 - 6.0 * t) * z0
        + (3.0 * t2 - 4.0 * t + 1.0) * h * m0
        + (-6.0 * t2 + 6.0 * t) * z1
        + (3.0 * t2 - 2.0 * t) * h * m1)
        / h;
    let d2z = ((12.0 * t - 6.0) * z0
        + (6.0 * t - 4.0) * h * m0
        + (-12.0 * t + 6.0) * z1
        + (6.0 * t - 2.0) * h * m1)
        / (h * h);
    (z, dz, d2z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabulated_profile_matches_the_harmonic_sum() {
        let spec = Iso8608Spec::new(RoughnessClass::B, 11);
        let exact = Iso8608Profile::new(&spec).expect("profile");
        let mut table = exact.clone();
        table.tabulate(-1.0, 30.0);
        assert!(table.is_tabulated());
        let rms = exact.rms_height_m();
        // Largest slope amplitude: Σ a·k bounds |dz/dx|.
        let slope_scale: f64 = exact
            .amplitudes_m
            .iter()
            .zip(&exact.wavenumbers_rad_per_m)
            .map(|(a, k)| a * k)
            .sum();
        let (mut ez, mut es) = (0.0f64, 0.0f64);
        for i in 0..20_000 {
            let x = -1.0 + 31.0 * (i as f64 + 0.37) / 20_000.0;
            let (z, dz, _) = exact.derivatives(x);
            let (zt, dzt, _) = table.derivatives(x);
            ez = ez.max((z - zt).abs());
            es = es.max((dz - dzt).abs());
        }
        // Hermite remainder (k·dx)⁴/384 per harmonic summed over the amplitudes: < 3e-7 of
        // Σa; far below 1e-5 of the RMS height.
        assert!(ez < 1e-5 * rms, "height error {ez:e} (rms {rms:e})");
        assert!(
            es < 1e-3 * slope_scale,
            "slope error {es:e} ({slope_scale:e})"
        );
        // Outside the stretch it is the harmonic sum itself.
        assert_eq!(table.derivatives(40.0), exact.derivatives(40.0));
        table.tabulate(5.0, f64::NAN);
        assert!(!table.is_tabulated());
    }

    #[test]
    fn fft_matches_direct_dft() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for len in [1usize, 2, 4, 8, 64] {
            let x_re: Vec<f64> = (0..len).map(|_| rng.random::<f64>() - 0.5).collect();
            let x_im: Vec<f64> = (0..len).map(|_| rng.random::<f64>() - 0.5).collect();
            let (mut re, mut im) = (x_re.clone(), x_im.clone());
            Fft::new(len).forward(&mut re, &mut im);
            for k in 0..len {
                let (mut dr, mut di) = (0.0, 0.0);
                for j in 0..len {
                    let (s, c) = (-2.0 * PI * (j * k) as f64 / len as f64).sin_cos();
                    dr += x_re[j] * c - x_im[j] * s;
                    di += x_re[j] * s + x_im[j] * c;
                }
                assert!((re[k] - dr).abs() < 1e-12, "len {len} bin {k} re");
                assert!((im[k] - di).abs() < 1e-12, "len {len} bin {k} im");
            }
        }
    }

    #[test]
    fn class_table_is_geometric() {
        for pair in RoughnessClass::ALL.windows(2) {
            let ratio = pair[1].gd_n0_m3() / pair[0].gd_n0_m3();
            assert!((ratio - 4.0).abs() < 1e-12);
            assert_eq!(pair[0].bounds_m3().1, pair[1].bounds_m3().0);
        }
        assert!((RoughnessClass::A.gd_n0_m3() - 16e-6).abs() < 1e-18);
        assert!((RoughnessClass::H.gd_n0_m3() - 262144e-6).abs() < 1e-12);
    }
}
