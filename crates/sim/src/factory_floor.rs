//! Factory floors: random profiles that meet a DIN 18202 flatness class, the discrete features
//! of an industrial slab (joints, a crack field, door thresholds and cable covers), and the
//! surveyor's measurement that checks a floor against the class.
//!
//! # The flatness class (DIN 18202, Table 3)
//!
//! DIN 18202 limits the *step measure* (Stichmaß): lay a straightedge on two high points a
//! distance apart (the *gauge length*) and measure the gap under it. Table 3 gives the limit
//! for distances between the measuring points up to 0.1, 1, 4, 10 and 15 m. The rows for
//! floors, in mm ([`FlatnessRow::limits_m`]; figures as quoted in
//! `shared/reference/floor-flatness.md`, "DIN 18202, Table 3", not yet checked against the
//! standard's text):
//!
//! | row | surface                                                      | 0.1 m | 1 m | 4 m | 10 m | 15 m |
//! |-----|--------------------------------------------------------------|------:|----:|----:|-----:|-----:|
//! | 2   | unfinished slabs with stricter needs; floors for minor use   |     5 |   8 |  12 |   15 |   20 |
//! | 3   | finished floors (wearing screed, floorings)                  |     2 |   4 |  10 |   12 |   15 |
//! | 4   | as row 3, stricter                                           |     1 |   3 |   9 |   12 |   15 |
//!
//! One published source quotes row 4 at 1 m as 2 mm: that cell is uncertain and this module
//! uses 3 mm (the looser value; a floor generated for row 4 is then not guaranteed to meet
//! 2 mm there). Between the listed distances the standard's figures are read by linear
//! interpolation ([`FlatnessRow::limit_at_m`], assumed: the reference says "interpolated");
//! the 15 m value holds beyond 15 m and the 0.1 m value below 0.1 m.
//!
//! # The surveyor's measurement
//!
//! The reference's grid method: for three points 1, 2, 3 on a line with 2 midway, the step
//! measure is `|h2 − (h1 + h3)/2|` and the gauge length is the distance from 1 to 3
//! ([`step_measure_m`]). [`survey`] applies it to a line of heights levelled at a uniform
//! spacing, at every listed gauge length and at *every* position (not only at a 1 m grid):
//! a stricter reading than a surveyor's, so a floor that passes it passes any grid the
//! surveyor lays on it.
//!
//! # Generation: a spectrum fitted to the limits, scaled on its own survey
//!
//! The choice, and why: a floor of a class is not one spectrum given by the standard (DIN
//! 18202 sets tolerances, not a PSD). An ISO 8608-shaped profile scaled to the worst limit
//! would use the class at one gauge length only — a w = 2 profile's step measure grows like
//! √L while the table's limits grow slower at long distances — and would then fail to tell
//! rows 3 and 4 apart (they differ at 0.1, 1 and 4 m only). So [`FlatnessProfile`] fits
//! the spectrum to the table:
//!
//! 1. The profile is a sum of harmonics at `n_i = i / P` (P = [`FlatnessSpec::period_m`]),
//!    so it repeats exactly every P metres, from `1/P` up to `1/λ_min`
//!    ([`FlatnessSpec::shortest_wavelength_m`]). Because it is periodic, a survey of one
//!    period (with wrap-around) covers the whole floor: the guarantee holds everywhere, not
//!    only on the stretch that was checked.
//! 2. The harmonics are split into one band per gauge length (band edges at the geometric
//!    means of the neighbouring `1/L`); inside a band the PSD has ISO 8608's shape
//!    `n^-2` (waviness 2). A harmonic of amplitude `a` adds `a·(1 − cos(π n L))` to the step
//!    measure at gauge length L, so the step measure's variance at each gauge length is
//!    linear in the band powers. The band powers are fitted (non-negative, Gauss–Seidel
//!    from the shortest gauge) so that the step measure's RMS at each gauge length is
//!    proportional to its limit: every gauge length uses a similar part of its tolerance.
//! 3. The phases are drawn from a `ChaCha8Rng` seeded with the seed; the profile is sampled
//!    over one period at [`FlatnessSpec::survey_dx_m`], surveyed, and scaled so its *worst*
//!    reading (over every gauge length) is [`FlatnessSpec::fraction`] of its limit
//!    (default [`DEFAULT_FRACTION`]). The other gauge lengths sit below that by how much
//!    their own worst reading happened to fall short (reported by the survey).
//!
//! The shortest wavelength, 50 mm by default, is assumed: it resolves the 0.1 m gauge length
//! (its step measure responds most to wavelengths of 0.1 m and 0.033 m), and shorter floor
//! texture is bridged by a wheel's contact patch. The period, 51.2 m by default, is assumed:
//! over three times the longest gauge length, so the 15 m readings are not one sample.
//!
//! # Evaluation: a table of one period
//!
//! Summing the 1024 harmonics at every call costs a cosine each; the twin samples the floor
//! under every wheel at every right-hand-side evaluation. So [`FlatnessProfile::new`]
//! tabulates one period: nodes `(z, dz/dx)` at `dx = P/N`, N the power of two at or above
//! [`TABLE_NODES_PER_SHORTEST_WAVELENGTH`] × the harmonic count (51.2 m / 65 536 =
//! 0.78 mm with the defaults), computed exactly by two FFTs (the harmonics sit on the
//! DFT's frequencies `i/P`), and [`FlatnessProfile::derivatives`] reads a cubic Hermite
//! interpolant that wraps at the period (1 MiB per profile). Its error against the sum
//! ([`FlatnessProfile::harmonic_derivatives`]) is bounded at every x by
//! [`FlatnessProfile::table_error_bound`] (the Hermite remainders with `‖z⁗‖ ≤ Σ a·k⁴`):
//! at most 1.1 nm in height and 4.3e-6 in slope with the defaults (row 2, the roughest;
//! measured: 0.15 nm, 5.2e-7), against the 20 % of the tolerance (≥ 0.2 mm) the generator
//! leaves, so a floor that passes the survey of its harmonic sum passes it on the table.
//!
//! Only the flatness profile is tabulated. The discrete features below stay analytic (a
//! joint is one raised cosine, a crack one dip found by bisection among the sorted
//! centres): their edges are far shorter than the profile's shortest wavelength — the
//! crack's half-width is 1 mm, the joint's chamfer 3 mm — and a table that resolved the
//! crack's half-width to the same relative accuracy (64 nodes on it) would need a node
//! every 16 µm, 3.3 million per 51.2 m period, for a feature that is exact in closed form.
//! The crack half-width limits the integrator's step instead
//! ([`FactoryFloor::shortest_feature_m`]), not the table's.
//!
//! # Discrete features
//!
//! Joints, cracks, thresholds and cable covers are not part of the flatness class (the
//! reference: "model them separately"); [`FactoryFloor`] adds them to the flatness profile.
//! Every edge is a raised-cosine transition (continuous slope), as a point contact sees it:
//! the filtering by the wheel's contact patch is not modelled here. No standard in the
//! reference gives their sizes, so every default is assumed, with its reason at the field.
//!
//! Units: distances and heights in m, spatial frequencies in cycles/m.

use core::f64::consts::PI;
use core::fmt;
use core::str::FromStr;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The gauge lengths (distances between the measuring points) of DIN 18202 Table 3 \[m\].
pub const GAUGE_LENGTHS_M: [f64; 5] = [0.1, 1.0, 4.0, 10.0, 15.0];

/// DIN 18202 Table 3 limits of the step measure for rows 2, 3, 4 at [`GAUGE_LENGTHS_M`] \[mm\]
/// (as quoted in `shared/reference/floor-flatness.md`; row 4 at 1 m uncertain, 2 or 3 mm).
const LIMITS_MM: [[f64; 5]; 3] = [
    [5.0, 8.0, 12.0, 15.0, 20.0],
    [2.0, 4.0, 10.0, 12.0, 15.0],
    [1.0, 3.0, 9.0, 12.0, 15.0],
];

/// Default part of the tolerance the worst reading of a generated floor uses [-] (assumed:
/// a real part of the tolerance, with 20 % left for a survey that reads between the
/// generator's sample points).
pub const DEFAULT_FRACTION: f64 = 0.8;

/// Default period of the flatness profile \[m\] (assumed: 2¹³ survey steps, over three times
/// the longest gauge length).
pub const DEFAULT_PERIOD_M: f64 = 51.2;

/// Default shortest wavelength of the flatness profile \[m\] (assumed: see the module docs).
pub const DEFAULT_SHORTEST_WAVELENGTH_M: f64 = 0.05;

/// Default spacing of the generator's own survey \[m\]: 1/16 of the 0.1 m gauge length, so
/// every half gauge length is a whole number of steps.
pub const DEFAULT_SURVEY_DX_M: f64 = 0.1 / 16.0;

/// Table nodes per shortest wavelength, at least (so the height error bound,
/// `(2π/64)⁴/384 ≈ 2.4e-7` of the summed amplitudes, is far below any limit of table 3;
/// see [`FlatnessProfile::table_error_bound`]).
pub const TABLE_NODES_PER_SHORTEST_WAVELENGTH: usize = 64;

/// Gauss–Seidel sweeps of the band-power fit (it converges in a few; the coupling from long
/// bands to short gauge lengths is small).
const FIT_SWEEPS: usize = 100;

/// A row of DIN 18202 Table 3 for floors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum FlatnessRow {
    /// Row 2: unfinished slabs with stricter needs (e.g. under industrial floors); finished
    /// surfaces for minor use (stores, basements).
    Row2,
    /// Row 3: finished floors (wearing screed, floorings).
    Row3,
    /// Row 4: as row 3, stricter.
    Row4,
}

impl FlatnessRow {
    /// Every row, roughest first.
    pub const ALL: [FlatnessRow; 3] = [FlatnessRow::Row2, FlatnessRow::Row3, FlatnessRow::Row4];

    /// The row's number in Table 3.
    pub fn number(self) -> u8 {
        match self {
            FlatnessRow::Row2 => 2,
            FlatnessRow::Row3 => 3,
            FlatnessRow::Row4 => 4,
        }
    }

    /// The limits of the step measure at [`GAUGE_LENGTHS_M`] \[m\] (DIN 18202 Table 3).
    pub fn limits_m(self) -> [f64; 5] {
        let row = match self {
            FlatnessRow::Row2 => LIMITS_MM[0],
            FlatnessRow::Row3 => LIMITS_MM[1],
            FlatnessRow::Row4 => LIMITS_MM[2],
        };
        row.map(|mm| mm * 1e-3)
    }

    /// The limit at a distance between the measuring points \[m\]: linear between the listed
    /// distances (the standard's figures, read as assumed), the 0.1 m value below and the
    /// 15 m value beyond.
    pub fn limit_at_m(self, distance_m: f64) -> f64 {
        let lim = self.limits_m();
        let g = GAUGE_LENGTHS_M;
        if distance_m <= g[0] {
            return lim[0];
        }
        for j in 1..g.len() {
            if distance_m <= g[j] {
                let t = (distance_m - g[j - 1]) / (g[j] - g[j - 1]);
                return lim[j - 1] + t * (lim[j] - lim[j - 1]);
            }
        }
        lim[g.len() - 1]
    }
}

impl fmt::Display for FlatnessRow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.number())
    }
}

/// An unknown DIN 18202 row.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown DIN 18202 table 3 row `{0}`: rows 2, 3, 4")]
pub struct UnknownRow(pub String);

impl FromStr for FlatnessRow {
    type Err = UnknownRow;
    /// `2`, `3`, `4`, optionally written `row3`.
    fn from_str(s: &str) -> Result<Self, UnknownRow> {
        let t = s.trim().to_ascii_lowercase();
        match t.strip_prefix("row").unwrap_or(&t) {
            "2" => Ok(FlatnessRow::Row2),
            "3" => Ok(FlatnessRow::Row3),
            "4" => Ok(FlatnessRow::Row4),
            _ => Err(UnknownRow(s.to_string())),
        }
    }
}

/// The step measure of three heights on a line, point 2 midway between 1 and 3 \[m\].
pub fn step_measure_m(h1_m: f64, h2_m: f64, h3_m: f64) -> f64 {
    (h2_m - 0.5 * (h1_m + h3_m)).abs()
}

/// One gauge length of a survey.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GaugeReading {
    /// Distance between the outer measuring points \[m\].
    pub gauge_length_m: f64,
    /// The worst step measure found \[m\].
    pub worst_step_m: f64,
    /// Where the middle point of the worst reading lies, from the line's first point \[m\].
    pub at_m: f64,
    /// The class's limit at this gauge length \[m\].
    pub limit_m: f64,
}

impl GaugeReading {
    /// Worst reading over the limit [-] (≤ 1 passes).
    pub fn utilisation(&self) -> f64 {
        self.worst_step_m / self.limit_m
    }
}

/// A survey of a line of heights against one DIN 18202 row.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Survey {
    /// The row surveyed against.
    pub row: FlatnessRow,
    /// One reading per gauge length of [`GAUGE_LENGTHS_M`] that fits in the line.
    pub readings: Vec<GaugeReading>,
}

impl Survey {
    /// Whether every reading is within its limit.
    pub fn meets(&self) -> bool {
        self.readings.iter().all(|r| r.worst_step_m <= r.limit_m)
    }

    /// The largest utilisation over the gauge lengths [-].
    pub fn worst_utilisation(&self) -> f64 {
        self.readings
            .iter()
            .map(GaugeReading::utilisation)
            .fold(0.0, f64::max)
    }
}

/// What is wrong with a survey or a generator's parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FloorError {
    /// The spacing does not divide a half gauge length into whole steps.
    #[error(
        "survey spacing {dx_m} m does not divide half of the {gauge_length_m} m gauge length into whole steps"
    )]
    Spacing {
        /// The spacing \[m\].
        dx_m: f64,
        /// The gauge length \[m\].
        gauge_length_m: f64,
    },
    /// A parameter is out of its range.
    #[error("{0}")]
    Invalid(String),
}

/// Steps of `dx_m` in half of `gauge_length_m`, if whole (to 1e-9).
fn half_steps(gauge_length_m: f64, dx_m: f64) -> Result<usize, FloorError> {
    let k = 0.5 * gauge_length_m / dx_m;
    let r = k.round();
    if r >= 1.0 && (k - r).abs() <= 1e-9 * k.max(1.0) {
        Ok(r as usize)
    } else {
        Err(FloorError::Spacing {
            dx_m,
            gauge_length_m,
        })
    }
}

/// Survey a line of heights levelled every `dx_m` against `row`: at every gauge length of
/// [`GAUGE_LENGTHS_M`] and every middle point, the step measure of the triple. With
/// `periodic`, the line wraps (a periodic profile's one period); otherwise only triples
/// inside the line count and a gauge length longer than the line is left out.
pub fn survey(
    heights_m: &[f64],
    dx_m: f64,
    row: FlatnessRow,
    periodic: bool,
) -> Result<Survey, FloorError> {
    if !(dx_m.is_finite() && dx_m > 0.0) {
        return Err(FloorError::Invalid(format!(
            "survey spacing {dx_m} m is not positive"
        )));
    }
    let n = heights_m.len();
    let limits = row.limits_m();
    let mut readings = Vec::with_capacity(GAUGE_LENGTHS_M.len());
    for (j, &gauge) in GAUGE_LENGTHS_M.iter().enumerate() {
        let k = half_steps(gauge, dx_m)?;
        let (lo, hi) = if periodic {
            if 2 * k >= n {
                continue;
            }
            (0, n)
        } else {
            if 2 * k >= n {
                continue;
            }
            (k, n - k)
        };
        let mut worst = 0.0;
        let mut at = lo;
        for i in lo..hi {
            let (a, c) = if periodic {
                ((i + n - k) % n, (i + k) % n)
            } else {
                (i - k, i + k)
            };
            let s = step_measure_m(heights_m[a], heights_m[i], heights_m[c]);
            if s > worst {
                worst = s;
                at = i;
            }
        }
        readings.push(GaugeReading {
            gauge_length_m: gauge,
            worst_step_m: worst,
            at_m: at as f64 * dx_m,
            limit_m: limits[j],
        });
    }
    Ok(Survey { row, readings })
}

/// Parameters of a [`FlatnessProfile`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatnessSpec {
    /// The DIN 18202 row the floor meets.
    pub row: FlatnessRow,
    /// Seed of the phases.
    pub seed: u64,
    /// Part of the tolerance the worst reading uses, in (0, 1] [-].
    pub fraction: f64,
    /// Period of the profile \[m\]; a whole number of survey steps, over twice the longest
    /// gauge length.
    pub period_m: f64,
    /// Shortest wavelength \[m\].
    pub shortest_wavelength_m: f64,
    /// Spacing of the generator's survey \[m\]; divides every half gauge length.
    pub survey_dx_m: f64,
}

impl FlatnessSpec {
    /// The defaults for a row and seed.
    pub fn new(row: FlatnessRow, seed: u64) -> Self {
        Self {
            row,
            seed,
            fraction: DEFAULT_FRACTION,
            period_m: DEFAULT_PERIOD_M,
            shortest_wavelength_m: DEFAULT_SHORTEST_WAVELENGTH_M,
            survey_dx_m: DEFAULT_SURVEY_DX_M,
        }
    }
}

/// The gain of a harmonic of spatial frequency `n` on the step measure at gauge length `l`.
fn step_gain(n_cycles_per_m: f64, gauge_length_m: f64) -> f64 {
    1.0 - (PI * n_cycles_per_m * gauge_length_m).cos()
}

/// The band (index into [`GAUGE_LENGTHS_M`]) a spatial frequency belongs to: the gauge
/// length whose `1/L` is nearest on a log scale.
fn band_of(n_cycles_per_m: f64) -> usize {
    let g = GAUGE_LENGTHS_M;
    for j in 0..g.len() - 1 {
        let edge = 1.0 / (g[j] * g[j + 1]).sqrt();
        if n_cycles_per_m >= edge {
            return j;
        }
    }
    g.len() - 1
}

/// A periodic random profile that meets a DIN 18202 row (see the module docs).
#[derive(Clone, Debug)]
pub struct FlatnessProfile {
    spec: FlatnessSpec,
    /// Amplitudes \[m\].
    amplitudes_m: Vec<f64>,
    /// Angular spatial frequencies [rad/m].
    wavenumbers_rad_per_m: Vec<f64>,
    /// Phases \[rad\].
    phases_rad: Vec<f64>,
    /// The generator's own survey of one period (after scaling).
    survey: Survey,
    /// One period tabulated for [`FlatnessProfile::derivatives`] (see the module docs).
    table: PeriodicTable,
}

/// One period of the profile as nodes `(z, dz/dx)` at `x = j·dx`, `j = 0..N` (N a power of
/// two), read by cubic Hermite interpolation, wrapping at the period.
#[derive(Clone, Debug)]
struct PeriodicTable {
    dx_m: f64,
    nodes: Vec<(f64, f64)>,
}

impl PeriodicTable {
    /// `(z, dz/dx, d²z/dx²)` at `x` (any x: the table wraps).
    #[inline]
    fn eval(&self, x_m: f64) -> (f64, f64, f64) {
        let n = self.nodes.len();
        let u = x_m / self.dx_m;
        let fl = u.floor();
        let t = u - fl;
        // rem_euclid of a float index: exact for |u| < 2^53.
        let j = (fl.rem_euclid(n as f64) as usize).min(n - 1);
        let h = self.dx_m;
        let (z0, m0) = self.nodes[j];
        let (z1, m1) = self.nodes[if j + 1 == n { 0 } else { j + 1 }];
        crate::iso8608::hermite(t, h, (z0, m0), (z1, m1))
    }
}

/// Bounds on the error of the tabulated profile against its harmonic sum, everywhere
/// ([`FlatnessProfile::table_error_bound`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TableErrorBound {
    /// Node spacing of the table \[m\].
    pub dx_m: f64,
    /// Height \[m\]: `dx⁴/384 · Σ a·k⁴`.
    pub height_m: f64,
    /// Slope [-]: `√3/216 · dx³ · Σ a·k⁴`.
    pub slope: f64,
    /// Curvature [1/m]: `dx²/12 · Σ a·k⁴`.
    pub curvature_per_m: f64,
}

impl FlatnessProfile {
    /// Fit, draw, survey and scale (see the module docs).
    pub fn new(spec: &FlatnessSpec) -> Result<Self, FloorError> {
        let bad = |m: String| Err(FloorError::Invalid(m));
        if !(spec.fraction > 0.0 && spec.fraction <= 1.0) {
            return bad(format!("fraction {} is not in (0, 1]", spec.fraction));
        }
        let longest = GAUGE_LENGTHS_M[GAUGE_LENGTHS_M.len() - 1];
        if !(spec.period_m.is_finite() && spec.period_m > 2.0 * longest) {
            return bad(format!(
                "period {} m is not over twice the longest gauge length ({longest} m)",
                spec.period_m
            ));
        }
        if !(spec.shortest_wavelength_m > 0.0 && spec.shortest_wavelength_m < spec.period_m) {
            return bad(format!(
                "shortest wavelength {} m is not in (0, period)",
                spec.shortest_wavelength_m
            ));
        }
        for g in GAUGE_LENGTHS_M {
            half_steps(g, spec.survey_dx_m)?;
        }
        let samples = spec.period_m / spec.survey_dx_m;
        let samples_whole = samples.round();
        if (samples - samples_whole).abs() > 1e-9 * samples || samples_whole > 1e7 {
            return bad(format!(
                "period {} m is not a whole number (≤ 1e7) of survey steps of {} m",
                spec.period_m, spec.survey_dx_m
            ));
        }
        let samples = samples_whole as usize;
        let count = (spec.period_m / spec.shortest_wavelength_m).floor() as usize;
        if count == 0 || count > crate::iso8608::MAX_HARMONICS {
            return bad(format!("{count} harmonics"));
        }
        let dn = 1.0 / spec.period_m;
        let freqs: Vec<f64> = (1..=count).map(|i| i as f64 * dn).collect();

        // The band powers: the step measure's variance at gauge j is Σ_b p_b · G[b][j].
        let bands = GAUGE_LENGTHS_M.len();
        let mut gmat = vec![[0.0f64; 5]; bands];
        for &n in &freqs {
            let b = band_of(n);
            // Variance of one harmonic of amplitude a: a²/2; a² = 2 · n⁻² · Δn · p_b.
            let shape = dn / (n * n);
            for (j, &l) in GAUGE_LENGTHS_M.iter().enumerate() {
                gmat[b][j] += shape * step_gain(n, l).powi(2);
            }
        }
        let target: Vec<f64> = spec.row.limits_m().iter().map(|l| l * l).collect();
        let mut p = vec![0.0f64; bands];
        for _ in 0..FIT_SWEEPS {
            for j in 0..bands {
                if gmat[j][j] <= 0.0 {
                    continue;
                }
                let others: f64 = (0..bands)
                    .filter(|&b| b != j)
                    .map(|b| p[b] * gmat[b][j])
                    .sum();
                p[j] = ((target[j] - others) / gmat[j][j]).max(0.0);
            }
        }

        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let mut amplitudes_m = Vec::with_capacity(count);
        let mut wavenumbers_rad_per_m = Vec::with_capacity(count);
        let mut phases_rad = Vec::with_capacity(count);
        for &n in &freqs {
            let phase_unit: f64 = rng.random();
            amplitudes_m.push((2.0 * p[band_of(n)] * dn / (n * n)).sqrt());
            wavenumbers_rad_per_m.push(2.0 * PI * n);
            phases_rad.push(2.0 * PI * phase_unit);
        }
        let mut profile = Self {
            spec: *spec,
            amplitudes_m,
            wavenumbers_rad_per_m,
            phases_rad,
            survey: Survey {
                row: spec.row,
                readings: Vec::new(),
            },
            table: PeriodicTable {
                dx_m: spec.period_m,
                nodes: Vec::new(),
            },
        };
        let heights = profile.sample_period(samples);
        let raw = survey(&heights, spec.survey_dx_m, spec.row, true)?;
        let worst = raw.worst_utilisation();
        if !(worst > 0.0 && worst.is_finite()) {
            return bad("the fitted profile is flat".into());
        }
        let scale = spec.fraction / worst;
        for a in profile.amplitudes_m.iter_mut() {
            *a *= scale;
        }
        let heights: Vec<f64> = heights.iter().map(|h| h * scale).collect();
        profile.survey = survey(&heights, spec.survey_dx_m, spec.row, true)?;
        profile.table = profile.tabulate();
        Ok(profile)
    }

    /// The table of one period: nodes `(z, dz/dx)` at `N` = the power of two at or above
    /// [`TABLE_NODES_PER_SHORTEST_WAVELENGTH`] × the harmonic count, so `dx ≤ λ_min / 64`.
    /// The harmonics sit at `i/P` (i = 1..count < N/2), so the nodes are an N-point DFT of
    /// the harmonic table: two FFTs (heights, slopes) give every node exactly (to rounding),
    /// instead of `N × count` cosines.
    fn tabulate(&self) -> PeriodicTable {
        let count = self.amplitudes_m.len();
        let n = (TABLE_NODES_PER_SHORTEST_WAVELENGTH * count).next_power_of_two();
        let fft = crate::iso8608::Fft::new(n);
        // Forward DFT Σ_i c_i e^{-2πi·im/N} with c_i = a_i e^{-iφ_i}: its real part is
        // Σ a_i cos(2π i m/N + φ_i) = z(m·dx); with c_i = a_i k_i e^{-iφ_i} its imaginary
        // part is −Σ a_i k_i sin(…) = dz/dx(m·dx).
        let spectrum = |gain: &dyn Fn(usize) -> f64| {
            let mut re = vec![0.0; n];
            let mut im = vec![0.0; n];
            for (i, (&a, &phi)) in self.amplitudes_m.iter().zip(&self.phases_rad).enumerate() {
                let (s, c) = phi.sin_cos();
                let g = a * gain(i);
                re[i + 1] = g * c;
                im[i + 1] = -g * s;
            }
            fft.forward(&mut re, &mut im);
            (re, im)
        };
        let (z, _) = spectrum(&|_| 1.0);
        let (_, dz) = spectrum(&|i| self.wavenumbers_rad_per_m[i]);
        PeriodicTable {
            dx_m: self.spec.period_m / n as f64,
            nodes: z.into_iter().zip(dz).collect(),
        }
    }

    /// Bounds on the table's error against the harmonic sum, at every x: the cubic Hermite
    /// remainders of Birkhoff & Priver ("Hermite interpolation errors for derivatives",
    /// J. Math. and Physics 46, 1967: `‖e‖ ≤ h⁴/384·‖f⁗‖`, `‖e′‖ ≤ √3/216·h³·‖f⁗‖`,
    /// `‖e″‖ ≤ h²/12·‖f⁗‖`) with `‖f⁗‖ ≤ Σ a·k⁴` and exact nodes (the FFT's rounding,
    /// ~1e-16 of Σ a, is far below them).
    pub fn table_error_bound(&self) -> TableErrorBound {
        let h = self.table.dx_m;
        let d4: f64 = self
            .amplitudes_m
            .iter()
            .zip(&self.wavenumbers_rad_per_m)
            .map(|(a, k)| a * k.powi(4))
            .sum();
        TableErrorBound {
            dx_m: h,
            height_m: h.powi(4) / 384.0 * d4,
            slope: 3f64.sqrt() / 216.0 * h.powi(3) * d4,
            curvature_per_m: h * h / 12.0 * d4,
        }
    }

    /// One period sampled at `samples` equal steps from x = 0 (rotation recurrence per
    /// harmonic, re-anchored every 1024 samples against drift).
    fn sample_period(&self, samples: usize) -> Vec<f64> {
        let dx = self.spec.period_m / samples as f64;
        let mut h = vec![0.0; samples];
        for ((&a, &k), &phi) in self
            .amplitudes_m
            .iter()
            .zip(&self.wavenumbers_rad_per_m)
            .zip(&self.phases_rad)
        {
            let (sd, cd) = (k * dx).sin_cos();
            let (mut s, mut c) = (0.0, 0.0);
            for (m, hm) in h.iter_mut().enumerate() {
                if m % 1024 == 0 {
                    (s, c) = (k * m as f64 * dx + phi).sin_cos();
                }
                *hm += a * c;
                (c, s) = (c * cd - s * sd, s * cd + c * sd);
            }
        }
        h
    }

    /// The parameters.
    pub fn spec(&self) -> &FlatnessSpec {
        &self.spec
    }

    /// The generator's survey of one period (after scaling): the worst reading is
    /// `fraction` of its limit.
    pub fn survey(&self) -> &Survey {
        &self.survey
    }

    /// Number of harmonics.
    pub fn harmonics(&self) -> usize {
        self.amplitudes_m.len()
    }

    /// Height at `x_m` \[m\].
    pub fn height_m(&self, x_m: f64) -> f64 {
        self.derivatives(x_m).0
    }

    /// `(z, dz/dx, d²z/dx²)` at `x_m`, from the table of one period (one cubic; within
    /// [`Self::table_error_bound`] of [`Self::harmonic_derivatives`]). Does not allocate.
    #[inline]
    pub fn derivatives(&self, x_m: f64) -> (f64, f64, f64) {
        self.table.eval(x_m)
    }

    /// `(z, dz/dx, d²z/dx²)` at `x_m`, summed over every harmonic (the reference the table
    /// is checked against; a cosine per harmonic).
    pub fn harmonic_derivatives(&self, x_m: f64) -> (f64, f64, f64) {
        let (mut z, mut dz, mut d2z) = (0.0, 0.0, 0.0);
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

    /// The shortest wavelength present \[m\].
    pub fn shortest_wavelength_m(&self) -> f64 {
        self.spec.period_m / self.harmonics() as f64
    }
}

/// `(s, ds/du, d²s/du²)` of the raised-cosine step from 0 (u ≤ 0) to 1 (u ≥ 1).
fn raised_cosine(u: f64) -> (f64, f64, f64) {
    if u <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if u >= 1.0 {
        (1.0, 0.0, 0.0)
    } else {
        let (s, c) = (PI * u).sin_cos();
        (0.5 * (1.0 - c), 0.5 * PI * s, 0.5 * PI * PI * c)
    }
}

/// `height · (rise over [a, a + ramp] − fall over [b − ramp, b])`: a plateau of `height`
/// from `a + ramp` to `b − ramp` with raised-cosine ramps; `(z, dz/dx, d²z/dx²)`.
fn plateau(x: f64, a: f64, b: f64, ramp: f64, height: f64) -> (f64, f64, f64) {
    let (r, dr, d2r) = raised_cosine((x - a) / ramp);
    let (f, df, d2f) = raised_cosine((x - (b - ramp)) / ramp);
    (
        height * (r - f),
        height * (dr - df) / ramp,
        height * (d2r - d2f) / (ramp * ramp),
    )
}

/// Saw-cut or construction joints between slabs, at regular spacing.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Joints {
    /// Distance between joints \[m\] (assumed 6 m: a common sawn-joint spacing of
    /// ground-bearing industrial slabs; no standard in the reference gives it).
    pub spacing_m: f64,
    /// Position of the first joint \[m\] (assumed 3 m: half a slab in, past the lead-in).
    pub first_m: f64,
    /// Width of the open joint at the slab surface below the chamfers \[m\] (assumed 5 mm: a
    /// saw cut widened by shrinkage).
    pub width_m: f64,
    /// Width (and depth, a 45° chamfer) of the chamfer on each arris \[m\] (assumed 3 mm).
    pub chamfer_m: f64,
    /// Height by which every other slab stands proud of its neighbours \[m\] (assumed 2 mm:
    /// curling or settlement a site would still leave in service). The sealant is assumed
    /// flush with the chamfer roots, so a point contact drops by `chamfer_m` in the joint.
    pub step_m: f64,
}

impl Default for Joints {
    fn default() -> Self {
        Self {
            spacing_m: 6.0,
            first_m: 3.0,
            width_m: 0.005,
            chamfer_m: 0.003,
            step_m: 0.002,
        }
    }
}

impl Joints {
    /// `(z, dz/dx, d²z/dx²)` of the joints at `x`.
    fn derivatives(&self, x: f64) -> (f64, f64, f64) {
        if x < self.first_m - self.spacing_m * 0.5 {
            return (0.0, 0.0, 0.0);
        }
        let k = ((x - self.first_m) / self.spacing_m).round().max(0.0);
        let centre = self.first_m + k * self.spacing_m;
        let half_top = 0.5 * self.width_m + self.chamfer_m;
        // Slab levels: slab i (after joint i - 1) stands `step_m` proud when i is odd.
        let (before, after) = if (k as u64).is_multiple_of(2) {
            (0.0, self.step_m)
        } else {
            (self.step_m, 0.0)
        };
        let (s, ds, d2s) = raised_cosine((x - (centre - half_top)) / (2.0 * half_top));
        let w = 2.0 * half_top;
        let mut z = before + (after - before) * s;
        let mut dz = (after - before) * ds / w;
        let mut d2z = (after - before) * d2s / (w * w);
        // The groove: down by the chamfer over each chamfer, flat between.
        let (g, dg, d2g) = plateau(
            x,
            centre - half_top,
            centre + half_top,
            self.chamfer_m,
            self.chamfer_m,
        );
        z -= g;
        dz -= dg;
        d2z -= d2g;
        (z, dz, d2z)
    }

    fn validate(&self) -> Result<(), FloorError> {
        let ok = self.spacing_m > 2.0 * (0.5 * self.width_m + self.chamfer_m)
            && self.first_m >= 0.0
            && self.width_m >= 0.0
            && self.chamfer_m > 0.0
            && self.step_m.is_finite()
            && self.spacing_m.is_finite();
        if ok {
            Ok(())
        } else {
            Err(FloorError::Invalid(format!("joints {self:?}")))
        }
    }
}

/// Random hairline-to-open cracks across the path, as narrow dips.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CrackField {
    /// Mean number of cracks per metre of path [1/m] (assumed 0.2: a worn slab with a
    /// crack every 5 m on average).
    pub density_per_m: f64,
    /// Stretch of path the cracks lie in \[m\] (assumed 60 m: longer than a 1.3 m/s, 40 s run).
    pub length_m: f64,
    /// Width of a crack at the surface \[m\] (assumed 2 mm: an open shrinkage crack, wider
    /// than the 0.3 mm hairline limit common in slab specifications).
    pub width_m: f64,
    /// Depth a point contact drops into a crack \[m\] (assumed 1 mm: edges spalled that far).
    pub depth_m: f64,
}

impl Default for CrackField {
    fn default() -> Self {
        Self {
            density_per_m: 0.2,
            length_m: 60.0,
            width_m: 0.002,
            depth_m: 0.001,
        }
    }
}

/// A door threshold or a cable cover across the path: a plateau with ramps.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Threshold {
    /// Where its first ramp starts \[m\].
    pub start_m: f64,
    /// Height \[m\].
    pub height_m: f64,
    /// Length of each ramp \[m\].
    pub ramp_m: f64,
    /// Length of the flat top \[m\].
    pub top_m: f64,
}

impl Threshold {
    /// A door threshold at `start_m` (assumed 5 mm high with 25 mm ramps and a 60 mm top: a
    /// flush-mounted steel threshold profile; no standard in the reference sizes it).
    pub fn door(start_m: f64) -> Self {
        Self {
            start_m,
            height_m: 0.005,
            ramp_m: 0.025,
            top_m: 0.06,
        }
    }

    /// A cable cover at `start_m` (assumed 10 mm high with 50 mm ramps and a 40 mm channel
    /// top: a low-profile floor cable protector).
    pub fn cable_cover(start_m: f64) -> Self {
        Self {
            start_m,
            height_m: 0.01,
            ramp_m: 0.05,
            top_m: 0.04,
        }
    }

    fn end_m(&self) -> f64 {
        self.start_m + 2.0 * self.ramp_m + self.top_m
    }

    fn derivatives(&self, x: f64) -> (f64, f64, f64) {
        if x <= self.start_m || x >= self.end_m() {
            return (0.0, 0.0, 0.0);
        }
        plateau(x, self.start_m, self.end_m(), self.ramp_m, self.height_m)
    }
}

/// Parameters of a [`FactoryFloor`].
#[derive(Clone, Debug, PartialEq)]
pub struct FactoryFloorSpec {
    /// The flatness profile.
    pub flatness: FlatnessSpec,
    /// Joints, if any.
    pub joints: Option<Joints>,
    /// A crack field, if any (positions drawn from the flatness seed).
    pub cracks: Option<CrackField>,
    /// Door thresholds and cable covers.
    pub thresholds: Vec<Threshold>,
}

impl FactoryFloorSpec {
    /// The flatness profile alone.
    pub fn flatness_only(row: FlatnessRow, seed: u64) -> Self {
        Self {
            flatness: FlatnessSpec::new(row, seed),
            joints: None,
            cracks: None,
            thresholds: Vec::new(),
        }
    }

    /// The flatness profile with the default joints and crack field, a door threshold at
    /// 10 m and a cable cover at 20 m (assumed positions: inside a 30 m run, clear of the
    /// joints).
    pub fn with_default_features(row: FlatnessRow, seed: u64) -> Self {
        Self {
            flatness: FlatnessSpec::new(row, seed),
            joints: Some(Joints::default()),
            cracks: Some(CrackField::default()),
            thresholds: vec![Threshold::door(10.0), Threshold::cable_cover(20.0)],
        }
    }
}

/// A factory floor: a DIN 18202 flatness profile plus discrete features.
#[derive(Clone, Debug)]
pub struct FactoryFloor {
    flatness: FlatnessProfile,
    joints: Option<Joints>,
    /// Crack centres, sorted \[m\].
    crack_centres_m: Vec<f64>,
    crack: Option<CrackField>,
    thresholds: Vec<Threshold>,
    /// The floor as a rigid wheel rolling on it sees it, near the discrete features
    /// ([`FactoryFloor::with_wheel_envelope`]); `None`: a point follower.
    envelope: Option<WheelEnvelope>,
}

/// The envelope of a rigid wheel of radius R over the floor near its discrete features,
/// tabulated: the height of the wheel's lowest point when its centre is above x, `h_e(x) =
/// max_|u|≤R [h(x + u) − (R − √(R² − u²))]` (the wheel touches the floor where that maximum
/// is; Zegelaar's "effective road surface" of a rigid ring, the geometric filter of
/// tyre-model texts), with its slope `h'(x + u*)` (the envelope theorem).
#[derive(Clone, Debug)]
struct WheelEnvelope {
    radius_m: f64,
    /// The stretch it was made for \[m\].
    span_m: (f64, f64),
    regions: Vec<EnvelopeRegion>,
}

/// One stretch `[x0, x0 + (n − 1)·dx]` around a feature: nodes `(h_e, slope)`.
#[derive(Clone, Debug)]
struct EnvelopeRegion {
    x0_m: f64,
    dx_m: f64,
    nodes: Vec<(f64, f64)>,
}

/// Grid of the tabulated envelope near a feature \[m\] (assumed: a twentieth of the
/// narrowest feature, the 2 mm crack, which the wheel bridges on two arcs of its radius
/// that meet in a kink; each node carries the exact slope, and a test holds the cubics
/// between the nodes to a brute-force envelope within 0.5 µm).
const ENVELOPE_FEATURE_DX_M: f64 = 0.0001;
/// Grid of the tabulated envelope elsewhere, over the flatness profile \[m\] (assumed: a
/// fiftieth of its 50 mm shortest wavelength).
const ENVELOPE_DX_M: f64 = 0.001;
/// The most nodes of the background grid (10 km of floor at 1 mm): a bound on the table's
/// memory, 160 MB.
const MAX_ENVELOPE_NODES: usize = 10_000_000;
/// Golden-section iterations refining a sampled maximum (each shrinks the bracket by
/// 0.618: 40 take two sample spacings to below 1e-8 of one).
const GOLDEN_ITERATIONS: usize = 40;
/// Samples across a feature's extent, widened by its width on each side, in the envelope's
/// search (then refined by golden section).
const ENVELOPE_SAMPLES: usize = 100;
/// Samples across the whole footprint (the flatness profile: 1 mm apart for the 95 mm
/// wheel, against its 50 mm shortest wavelength), then refined by golden section.
const ENVELOPE_FOOTPRINT_SAMPLES: usize = 190;

impl FactoryFloor {
    /// Build the floor: the flatness profile and the crack positions (uniform over the
    /// crack field's length, drawn after the phases from a generator seeded with the seed
    /// plus one, so the flatness profile is the same with or without cracks).
    pub fn new(spec: &FactoryFloorSpec) -> Result<Self, FloorError> {
        let flatness = FlatnessProfile::new(&spec.flatness)?;
        if let Some(j) = &spec.joints {
            j.validate()?;
        }
        for t in &spec.thresholds {
            if !(t.ramp_m > 0.0 && t.top_m >= 0.0 && t.height_m.is_finite() && t.start_m >= 0.0) {
                return Err(FloorError::Invalid(format!("threshold {t:?}")));
            }
        }
        let mut crack_centres_m = Vec::new();
        if let Some(c) = &spec.cracks {
            let ok = c.density_per_m >= 0.0
                && c.length_m > 0.0
                && c.width_m > 0.0
                && c.depth_m >= 0.0
                && c.density_per_m * c.length_m <= 1e5;
            if !ok {
                return Err(FloorError::Invalid(format!("crack field {c:?}")));
            }
            let count = (c.density_per_m * c.length_m).round() as usize;
            let mut rng = ChaCha8Rng::seed_from_u64(spec.flatness.seed.wrapping_add(1));
            crack_centres_m = (0..count)
                .map(|_| rng.random::<f64>() * c.length_m)
                .collect();
            crack_centres_m.sort_by(f64::total_cmp);
        }
        Ok(Self {
            flatness,
            joints: spec.joints,
            crack_centres_m,
            crack: spec.cracks,
            thresholds: spec.thresholds.clone(),
            envelope: None,
        })
    }

    /// The same discrete features — joints, the same crack centres, thresholds — on another
    /// flatness profile: the other wheel track of a floor whose joints, cracks and
    /// thresholds run across the path.
    pub fn with_flatness(&self, flatness: &FlatnessSpec) -> Result<Self, FloorError> {
        let floor = Self {
            flatness: FlatnessProfile::new(flatness)?,
            envelope: None,
            ..self.clone()
        };
        match &self.envelope {
            // The envelope is the floor's: made again on the new profile.
            Some(e) => floor.with_wheel_envelope(e.radius_m, e.span_m.0, e.span_m.1),
            None => Ok(floor),
        }
    }

    /// The floor as a rigid wheel of radius `radius_m` sees it over `x_min_m..x_max_m` (the
    /// stretch the wheel centres cover): the height is the wheel's envelope
    /// (the wheel's envelope table), so the wheel bridges a crack or a joint groove narrower than its
    /// footprint and rolls over a threshold's edge on its rim instead of following the
    /// edge's kink; on the flatness profile it touches under its centre except at crests and
    /// troughs sharper than itself. Tabulated on a 0.1 mm grid near the features and 1 mm
    /// elsewhere (made once; a lookup is one cubic). Outside the stretch: the surface.
    pub fn with_wheel_envelope(
        mut self,
        radius_m: f64,
        x_min_m: f64,
        x_max_m: f64,
    ) -> Result<Self, FloorError> {
        if !(radius_m.is_finite()
            && radius_m > 0.0
            && x_min_m.is_finite()
            && x_max_m.is_finite()
            && x_max_m > x_min_m
            && (x_max_m - x_min_m) / ENVELOPE_DX_M <= MAX_ENVELOPE_NODES as f64)
        {
            return Err(FloorError::Invalid(format!(
                "wheel envelope: radius {radius_m} m over {x_min_m}..{x_max_m} m"
            )));
        }
        self.envelope = None;
        let extents = self.feature_extents_m(x_min_m - radius_m, x_max_m + radius_m);
        // Fine regions where the wheel can touch a feature (its extent widened by the
        // radius, merged where they overlap), then the whole stretch on a coarse grid for
        // the flatness profile; a lookup takes the first region that holds x.
        let mut spans: Vec<(f64, f64, f64)> = Vec::new();
        for &(a, b) in &extents {
            let (lo, hi) = ((a - radius_m).max(x_min_m), (b + radius_m).min(x_max_m));
            if hi <= lo {
                continue;
            }
            match spans.last_mut() {
                Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                _ => spans.push((lo, hi, ENVELOPE_FEATURE_DX_M)),
            }
        }
        spans.push((x_min_m, x_max_m, ENVELOPE_DX_M));
        let regions = spans
            .into_iter()
            .map(|(lo, hi, step)| {
                let n = ((hi - lo) / step).ceil().max(1.0) as usize + 1;
                let dx = (hi - lo) / (n - 1) as f64;
                // The features within reach of each node: a window over the sorted extents.
                let mut first = 0;
                let nodes = (0..n)
                    .map(|i| {
                        let x = lo + i as f64 * dx;
                        while first < extents.len()
                            && extents[first].1 + 2.0 * (extents[first].1 - extents[first].0)
                                < x - radius_m
                        {
                            first += 1;
                        }
                        self.envelope_at(x, radius_m, &extents[first..])
                    })
                    .collect();
                EnvelopeRegion {
                    x0_m: lo,
                    dx_m: dx,
                    nodes,
                }
            })
            .collect();
        self.envelope = Some(WheelEnvelope {
            radius_m,
            span_m: (x_min_m, x_max_m),
            regions,
        });
        Ok(self)
    }

    /// The wheel's radius of the envelope, if the floor has one.
    pub fn wheel_envelope_radius_m(&self) -> Option<f64> {
        self.envelope.as_ref().map(|e| e.radius_m)
    }

    /// The extents `[a, b]` of the joints, cracks and thresholds that overlap `lo..hi`,
    /// sorted by `a`.
    fn feature_extents_m(&self, lo: f64, hi: f64) -> Vec<(f64, f64)> {
        let mut v = Vec::new();
        if let Some(j) = &self.joints {
            let half_top = 0.5 * j.width_m + j.chamfer_m;
            let k0 = ((lo - j.first_m) / j.spacing_m).floor().max(0.0) as u64;
            let mut k = k0;
            loop {
                let c = j.first_m + k as f64 * j.spacing_m;
                if c - half_top > hi {
                    break;
                }
                if c + half_top >= lo {
                    v.push((c - half_top, c + half_top));
                }
                k += 1;
            }
        }
        if let Some(c) = &self.crack {
            let half = 0.5 * c.width_m;
            for &m in &self.crack_centres_m {
                if m + half >= lo && m - half <= hi {
                    v.push((m - half, m + half));
                }
            }
        }
        for t in &self.thresholds {
            if t.end_m() >= lo && t.start_m <= hi {
                v.push((t.start_m, t.end_m()));
            }
        }
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    }

    /// The envelope's `(h_e, slope)` at `x`: the wheel's lowest point over the surface, the
    /// maximum of `h(x + u) − (R − √(R² − u²))` over the wheel's footprint: sampled across
    /// the footprint and, finer, across each feature within reach, widened by its own width
    /// on both sides (a dip's maximum lies on its edges), each best sample refined by golden
    /// section.
    fn envelope_at(&self, x: f64, r: f64, extents: &[(f64, f64)]) -> (f64, f64) {
        let g = |u: f64| self.surface(x + u).0 - (r - (r * r - u * u).max(0.0).sqrt());
        let (mut best_u, mut best) = (0.0, g(0.0));
        // The whole footprint (the flatness profile), then each feature within reach.
        let footprint = core::iter::once((-r, r, ENVELOPE_FOOTPRINT_SAMPLES));
        // Sorted by their start: none past the widest one's reach is within reach.
        let widest = extents.iter().map(|&(a, b)| b - a).fold(0.0, f64::max);
        let features = extents
            .iter()
            .take_while(|&&(a, _)| a - widest - x <= r)
            .map(|&(a, b)| {
                let w = b - a;
                ((a - w - x).max(-r), (b + w - x).min(r), ENVELOPE_SAMPLES)
            });
        for (lo, hi, samples) in footprint.chain(features) {
            if hi <= lo {
                continue;
            }
            let du = (hi - lo) / samples as f64;
            // The two best samples (two near-equal peaks on the footprint: the sampling could
            // rank them wrong, so both are refined).
            let (mut top, mut second) = ((lo, g(lo)), (f64::NAN, f64::NEG_INFINITY));
            for i in 1..=samples {
                let u = lo + i as f64 * du;
                let v = g(u);
                if v > top.1 {
                    second = top;
                    top = (u, v);
                } else if v > second.1 {
                    second = (u, v);
                }
            }
            let refine = |(u0, v0): (f64, f64)| -> (f64, f64) {
                if !u0.is_finite() {
                    return (u0, v0);
                }
                let (mut p, mut q) = ((u0 - du).max(lo), (u0 + du).min(hi));
                let phi = 0.5 * (5f64.sqrt() - 1.0);
                for _ in 0..GOLDEN_ITERATIONS {
                    let (m1, m2) = (q - phi * (q - p), p + phi * (q - p));
                    if g(m1) < g(m2) {
                        p = m1;
                    } else {
                        q = m2;
                    }
                }
                let um = 0.5 * (p + q);
                let vm = g(um);
                if vm > v0 { (um, vm) } else { (u0, v0) }
            };
            let (a1, a2) = (refine(top), refine(second));
            let (u, v) = if a2.1 > a1.1 { a2 } else { a1 };
            if v > best {
                (best_u, best) = (u, v);
            }
        }
        (best, self.surface(x + best_u).1)
    }

    /// Joints, if any.
    pub fn joints(&self) -> Option<&Joints> {
        self.joints.as_ref()
    }

    /// The crack field, if any.
    pub fn crack_field(&self) -> Option<&CrackField> {
        self.crack.as_ref()
    }

    /// Door thresholds and cable covers.
    pub fn thresholds(&self) -> &[Threshold] {
        &self.thresholds
    }

    /// The flatness profile.
    pub fn flatness(&self) -> &FlatnessProfile {
        &self.flatness
    }

    /// Crack centres \[m\].
    pub fn crack_centres_m(&self) -> &[f64] {
        &self.crack_centres_m
    }

    /// Height at `x_m` \[m\] (the wheel's envelope where the floor has one).
    pub fn height_m(&self, x_m: f64) -> f64 {
        self.derivatives(x_m).0
    }

    /// `(z, dz/dx, d²z/dx²)` at `x_m`: of the wheel's envelope where the floor has one
    /// ([`FactoryFloor::with_wheel_envelope`]) and `x_m` is near a feature, else of the
    /// surface.
    pub fn derivatives(&self, x_m: f64) -> (f64, f64, f64) {
        if let Some(e) = &self.envelope
            && let Some(v) = e.at(x_m)
        {
            return v;
        }
        self.surface(x_m)
    }

    /// `(z, dz/dx, d²z/dx²)` of the surface itself at `x_m` (what a point follower sees).
    pub fn surface(&self, x_m: f64) -> (f64, f64, f64) {
        let (mut z, mut dz, mut d2z) = self.flatness.derivatives(x_m);
        let mut add = |(a, b, c): (f64, f64, f64)| {
            z += a;
            dz += b;
            d2z += c;
        };
        if let Some(j) = &self.joints {
            add(j.derivatives(x_m));
        }
        if let Some(c) = &self.crack {
            let half = 0.5 * c.width_m;
            let from = self.crack_centres_m.partition_point(|&m| m < x_m - half);
            for &m in self.crack_centres_m[from..]
                .iter()
                .take_while(|&&m| m <= x_m + half)
            {
                let (g, dg, d2g) = plateau(x_m, m - half, m + half, half, c.depth_m);
                add((-g, -dg, -d2g));
            }
        }
        for t in &self.thresholds {
            add(t.derivatives(x_m));
        }
        (z, dz, d2z)
    }

    /// The shortest length the integrator must resolve \[m\]: the shortest wavelength, chamfer,
    /// crack half-width or ramp.
    pub fn shortest_feature_m(&self) -> f64 {
        let mut len = self.flatness.shortest_wavelength_m();
        if let Some(j) = &self.joints {
            len = len.min(j.chamfer_m);
        }
        if let (Some(c), false) = (&self.crack, self.crack_centres_m.is_empty()) {
            len = len.min(0.5 * c.width_m);
        }
        for t in &self.thresholds {
            len = len.min(t.ramp_m);
        }
        len
    }
}

impl WheelEnvelope {
    /// The tabulated envelope at `x_m`, if a region holds it.
    fn at(&self, x_m: f64) -> Option<(f64, f64, f64)> {
        // The fine regions (sorted, all but the last), then the whole stretch.
        let (background, fine) = self.regions.split_last()?;
        let k = fine.partition_point(|r| r.x0_m <= x_m);
        if let Some(v) = k.checked_sub(1).and_then(|k| fine[k].at(x_m)) {
            return Some(v);
        }
        background.at(x_m)
    }
}

impl EnvelopeRegion {
    fn at(&self, x_m: f64) -> Option<(f64, f64, f64)> {
        let f = (x_m - self.x0_m) / self.dx_m;
        // Before the region, past its last node, or not a number (checked before the cast,
        // which would saturate).
        if !(f >= 0.0 && f < (self.nodes.len() - 1) as f64) {
            return None;
        }
        let i = f.floor() as usize;
        if i + 1 >= self.nodes.len() {
            return None;
        }
        Some(crate::iso8608::hermite(
            f - i as f64,
            self.dx_m,
            self.nodes[i],
            self.nodes[i + 1],
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_parse_and_an_unknown_row_names_the_allowed_ones() {
        assert_eq!("3".parse(), Ok(FlatnessRow::Row3));
        assert_eq!("Row4".parse(), Ok(FlatnessRow::Row4));
        let e = "5".parse::<FlatnessRow>().expect_err("no row 5");
        assert_eq!(
            e.to_string(),
            "unknown DIN 18202 table 3 row `5`: rows 2, 3, 4"
        );
    }

    #[test]
    fn limits_interpolate_between_the_listed_distances() {
        let r = FlatnessRow::Row3;
        assert_eq!(r.limit_at_m(0.05), 0.002);
        assert!((r.limit_at_m(2.5) - 0.007).abs() < 1e-12);
        assert_eq!(r.limit_at_m(40.0), 0.015);
    }

    #[test]
    fn the_survey_reads_a_known_dip() {
        // A 3 mm dip at one point on a flat line: every gauge length reads 3 mm there.
        let dx = DEFAULT_SURVEY_DX_M;
        let mut h = vec![0.0; 8192];
        h[4000] = -0.003;
        let s = survey(&h, dx, FlatnessRow::Row3, false).expect("survey");
        assert_eq!(s.readings.len(), 5);
        for r in &s.readings {
            assert!((r.worst_step_m - 0.003).abs() < 1e-15, "{r:?}");
            assert!((r.at_m - 4000.0 * dx).abs() < 1e-9);
        }
        // 3 mm > 2 mm at 0.1 m: row 3 is not met; row 2 (5 mm) is.
        assert!(!s.meets());
        assert!(
            survey(&h, dx, FlatnessRow::Row2, false)
                .expect("survey")
                .meets()
        );
        assert!(matches!(
            survey(&h, 0.03, FlatnessRow::Row2, false),
            Err(FloorError::Spacing { .. })
        ));
    }

    #[test]
    fn the_table_is_within_its_stated_bound_of_the_harmonic_sum() {
        for row in FlatnessRow::ALL {
            let p = FlatnessProfile::new(&FlatnessSpec::new(row, 7)).expect("floor");
            let b = p.table_error_bound();
            // 51.2 m / 65 536 nodes.
            assert!(
                (b.dx_m - DEFAULT_PERIOD_M / 65_536.0).abs() < 1e-15,
                "{b:?}"
            );
            // The bound itself: far below the tightest limit of the row (1 mm or more).
            assert!(b.height_m < 1e-6 * row.limits_m()[0], "{b:?}");
            let (mut ez, mut es, mut ec) = (0.0f64, 0.0f64, 0.0f64);
            let mut zmax = 0.0f64;
            // Points off the nodes (an irrational step), over a period and beyond it, and
            // below zero (the table wraps).
            for i in 0..20_000 {
                let x = -60.0 + 0.007_213_1 * i as f64 * 1.000_37;
                let (z, dz, d2z) = p.harmonic_derivatives(x);
                let (zt, dzt, d2zt) = p.derivatives(x);
                ez = ez.max((z - zt).abs());
                es = es.max((dz - dzt).abs());
                ec = ec.max((d2z - d2zt).abs());
                zmax = zmax.max(z.abs());
            }
            eprintln!(
                "row {row}: dx {:.3e} m; height {ez:.2e} ≤ {:.2e} m, slope {es:.2e} ≤ {:.2e}, curvature {ec:.2e} ≤ {:.2e} 1/m",
                b.dx_m, b.height_m, b.slope, b.curvature_per_m
            );
            assert!(ez <= b.height_m, "row {row}: {ez:e} > {:e}", b.height_m);
            assert!(es <= b.slope, "row {row}: {es:e} > {:e}", b.slope);
            assert!(ec <= b.curvature_per_m, "row {row}: {ec:e}");
            // The comparison is not trivial: the profile has millimetres of height.
            assert!(zmax > 1e-3, "{zmax}");
            // On a node the table is the sum (to rounding).
            let x = 1234.0 * b.dx_m;
            assert!((p.derivatives(x).0 - p.harmonic_derivatives(x).0).abs() < 1e-15);
        }
    }

    #[test]
    fn features_have_their_stated_sizes() {
        let j = Joints::default();
        let (z, _, _) = j.derivatives(j.first_m);
        // In the groove, halfway between the slab levels (0 and the step), down by the chamfer.
        assert!((z - (0.5 * j.step_m - j.chamfer_m)).abs() < 1e-12, "{z}");
        // Slab 1 (between joints 0 and 1) stands proud.
        assert!((j.derivatives(j.first_m + 0.5 * j.spacing_m).0 - j.step_m).abs() < 1e-15);
        assert_eq!(j.derivatives(j.first_m + 1.5 * j.spacing_m).0, 0.0);
        let t = Threshold::cable_cover(1.0);
        assert!((t.derivatives(1.0 + t.ramp_m + 0.5 * t.top_m).0 - t.height_m).abs() < 1e-15);
        assert_eq!(t.derivatives(0.99).0, 0.0);
        let floor = FactoryFloor::new(&FactoryFloorSpec::with_default_features(
            FlatnessRow::Row3,
            1,
        ))
        .expect("floor");
        assert_eq!(floor.crack_centres_m().len(), 12);
        let m = floor.crack_centres_m()[0];
        let dip = floor.height_m(m) - floor.flatness().height_m(m);
        assert!((dip + 0.001).abs() < 1e-9, "crack dip {dip}");
    }
}
