//! Comfort and road-holding indices from the frequency response.
//!
//! **Band indices** ([`band_indices`]): the RMS transmissibility of an output over a band,
//! `√(∫|W(f)·H(f)|² df / (f₂ − f₁))` — the RMS response per metre of a floor whose height
//! spectrum is flat over the band (a relative figure: one concept against another):
//! - body acceleration weighted by ISO 2631-1:1997 Wk (its analogue form, Annex A Table A.2,
//!   [`sdu_sim::comfort::wk_magnitude`]) over 0.5–80 Hz, the band ISO 2631-1 §6 gives for
//!   health, comfort and perception [(m/s²)/m];
//! - stroke over the same 0.5–80 Hz, unweighted [m/m];
//! - dynamic contact force over the wheel-hop band, unweighted [N/m] (2-DOF frame).
//!   The band is assumed: one octave, `f_w/√2 … f_w·√2`, about the highest-frequency
//!   oscillatory mode `f_w` (the wheel hop of a quarter car; of the vehicle, its highest
//!   mode named wheel hop, where one is oscillatory), which holds the resonance
//!   peak's half-power band `f_w·(1 ± ζ)` for ζ up to 0.29 — the wheel-hop peak is where the
//!   dynamic wheel load, and so road holding, is worst.
//!
//! **ISO 8608 floor** ([`iso8608_response`]): the RMS of each output travelling at speed
//! `v` over a floor of class A–H, `σ² = ∫|W(f)·H(f)|²·G_z(f) df` with the temporal
//! displacement PSD `G_z(f) = G_d(f/v)/v` (ISO 8608:2016 §5: `G_d(n) = G_d(n₀)·(n/n₀)⁻²`,
//! `n₀` = 0.1 cycles/m, the class's geometric mean; temporal frequency `f = v·n`), over the
//! band the simulated floor holds, `n` = 0.011–2.83 cycles/m
//! ([`sdu_sim::iso8608::DEFAULT_N_MIN_CYCLES_PER_M`] …), so that it is the RMS a time run
//! over `--road iso8608:CLASS` measures. The Wk-weighted body acceleration is ISO 2631-1's
//! `a_w`; the dynamic contact force is also given against the static wheel load.
//!
//! Integration: the trapezoidal rule on a logarithmic grid of [`GRID_PER_DECADE`] points
//! per decade (resonance peaks of ζ ≥ 0.01 get ≥ 40 points in their half-power band).

use crate::{FrequencyError, Linear, log_frequencies};
use sdu_sim::comfort::wk_magnitude;
use sdu_sim::iso8608::{
    DEFAULT_N_MAX_CYCLES_PER_M, DEFAULT_N_MIN_CYCLES_PER_M, N0_CYCLES_PER_M, RoughnessClass,
};
use serde::Serialize;

/// Points per decade of the integration grid (module docs).
pub const GRID_PER_DECADE: usize = 2000;

/// The ISO 2631-1 band for health, comfort and perception \[Hz\] (ISO 2631-1:1997 §6).
pub const ISO2631_BAND_HZ: (f64, f64) = (0.5, 80.0);

/// A frequency band.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Band {
    /// Short name: `iso2631` or `wheel_hop`.
    pub name: &'static str,
    /// Lower edge \[Hz\].
    pub f_lo_hz: f64,
    /// Upper edge \[Hz\].
    pub f_hi_hz: f64,
    /// Where it comes from.
    pub source: &'static str,
}

/// One output's RMS transmissibility over a band.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BandIndex {
    /// The output (`body_acceleration_m_s2`, …).
    pub output: &'static str,
    /// `wk` (ISO 2631-1 Wk) or `none`.
    pub weighting: &'static str,
    /// The band.
    pub band: Band,
    /// `√(∫|W·H|² df/(f₂ − f₁))`, per metre of floor height (the output's unit per m).
    pub rms_transmissibility_per_m: f64,
}

/// The RMS response on an ISO 8608 floor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FloorResponse {
    /// The class, `A`–`H`.
    pub class: char,
    /// `G_d(n₀)` of the class \[m³\].
    pub gd_n0_m3: f64,
    /// Travel speed \[m/s\].
    pub speed_m_s: f64,
    /// The temporal band integrated, `v·n_min … v·n_max` \[Hz\].
    pub band_hz: (f64, f64),
    /// RMS floor height over the band \[m\].
    pub floor_rms_m: f64,
    /// RMS body acceleration \[m/s²\].
    pub body_acceleration_rms_m_s2: f64,
    /// RMS Wk-weighted body acceleration, ISO 2631-1 `a_w` \[m/s²\].
    pub body_acceleration_wk_rms_m_s2: f64,
    /// RMS stroke \[m\].
    pub stroke_rms_m: f64,
    /// RMS dynamic contact force \[N\] (2-DOF frame).
    pub dynamic_contact_force_rms_n: Option<f64>,
    /// That against the static contact force \[%\].
    pub dynamic_contact_force_rms_pct_of_static: Option<f64>,
}

/// The wheel-hop band of `lin` (module docs): an octave about its highest oscillatory mode;
/// `None` when it has none; an error when its modes cannot be found.
pub fn wheel_hop_band(lin: &Linear) -> Result<Option<Band>, FrequencyError> {
    let modes = lin.modes()?;
    let highest = |named: bool| {
        modes
            .iter()
            .filter(|m| m.damping_ratio < 1.0 && m.imag_rad_s > 0.0)
            .filter(|m| !named || m.label == Some("wheel hop"))
            .map(|m| m.natural_frequency_hz)
            .fold(None, |a: Option<f64>, f| Some(a.map_or(f, |a| a.max(f))))
    };
    // A model that names its modes (the vehicle): its highest wheel-hop mode.
    let Some(f) = highest(true).or_else(|| highest(false)) else {
        return Ok(None);
    };
    Ok(Some(Band {
        name: "wheel_hop",
        f_lo_hz: f / std::f64::consts::SQRT_2,
        f_hi_hz: f * std::f64::consts::SQRT_2,
        source: "assumed: one octave about the highest oscillatory mode (the wheel hop), holding its half-power band for damping ratios up to 0.29",
    }))
}

/// The ISO 2631-1 band.
pub fn iso2631_band() -> Band {
    Band {
        name: "iso2631",
        f_lo_hz: ISO2631_BAND_HZ.0,
        f_hi_hz: ISO2631_BAND_HZ.1,
        source: "ISO 2631-1:1997 §6 (0.5-80 Hz: health, comfort, perception); Wk from Annex A",
    }
}

/// `∫ g(f) df` over `f_lo..f_hi` by the trapezoidal rule on the logarithmic grid.
fn integrate(
    f_lo: f64,
    f_hi: f64,
    mut g: impl FnMut(f64) -> Result<f64, FrequencyError>,
) -> Result<f64, FrequencyError> {
    let decades = (f_hi / f_lo).log10();
    // At least 2 points; a band of a few decades has some thousand.
    let points = ((decades * GRID_PER_DECADE as f64).ceil() as usize).max(2);
    let grid = log_frequencies(f_lo, f_hi, points);
    let mut sum = 0.0;
    let mut prev: Option<(f64, f64)> = None;
    for f in grid {
        let v = g(f)?;
        if let Some((fp, vp)) = prev {
            sum += 0.5 * (v + vp) * (f - fp);
        }
        prev = Some((f, v));
    }
    Ok(sum)
}

/// The index of output `k` (if `lin` has it) over `band`, weighted by `w`.
fn band_index(
    lin: &Linear,
    k: usize,
    weighting: &'static str,
    band: Band,
) -> Result<Option<BandIndex>, FrequencyError> {
    let names = lin.output_names();
    let Some(&output) = names.get(k) else {
        return Ok(None);
    };
    let ms = integrate(band.f_lo_hz, band.f_hi_hz, |f| {
        let h = lin.response_complex(f)?[k].norm();
        let w = if weighting == "wk" {
            wk_magnitude(f)
        } else {
            1.0
        };
        Ok((w * h).powi(2))
    })?;
    Ok(Some(BandIndex {
        output,
        weighting,
        band,
        rms_transmissibility_per_m: (ms / (band.f_hi_hz - band.f_lo_hz)).sqrt(),
    }))
}

/// The band indices of `lin` (module docs): Wk-weighted body acceleration and stroke over
/// ISO 2631-1's band, the dynamic contact force over the wheel-hop band (2-DOF).
pub fn band_indices(lin: &Linear) -> Result<Vec<BandIndex>, FrequencyError> {
    let mut v = Vec::new();
    v.extend(band_index(lin, 0, "wk", iso2631_band())?);
    v.extend(band_index(lin, 1, "none", iso2631_band())?);
    if let Some(b) = wheel_hop_band(lin)? {
        v.extend(band_index(lin, 2, "none", b)?);
    }
    Ok(v)
}

/// The same index from sampled magnitudes `(f, |H|)` (a stepped sine's first harmonic on
/// its grid): the trapezoidal rule over the samples inside `band`, divided by the span they
/// cover; `None` with fewer than two samples in the band.
pub fn band_index_sampled(
    samples: &[(f64, f64)],
    weighting: &'static str,
    band: Band,
) -> Option<f64> {
    let inside: Vec<(f64, f64)> = samples
        .iter()
        .copied()
        .filter(|(f, h)| (band.f_lo_hz..=band.f_hi_hz).contains(f) && h.is_finite())
        .collect();
    if inside.len() < 2 {
        return None;
    }
    let g = |(f, h): (f64, f64)| {
        let w = if weighting == "wk" {
            wk_magnitude(f)
        } else {
            1.0
        };
        (w * h).powi(2)
    };
    let ms: f64 = inside
        .windows(2)
        .map(|p| 0.5 * (g(p[0]) + g(p[1])) * (p[1].0 - p[0].0))
        .sum();
    let span = inside[inside.len() - 1].0 - inside[0].0;
    (span > 0.0).then(|| (ms / span).sqrt())
}

/// The mean squares `∫|W·H_k|²·G_z df` of every output over `f_lo..f_hi` for a floor of
/// temporal displacement PSD `g_z` \[m²/Hz\], and that of the floor itself; body
/// acceleration twice: unweighted, then Wk-weighted.
pub fn mean_squares(
    lin: &Linear,
    f_lo_hz: f64,
    f_hi_hz: f64,
    g_z: impl Fn(f64) -> f64,
) -> Result<(Vec<f64>, f64), FrequencyError> {
    let nq = lin.output_names().len();
    let mut out = vec![0.0; nq + 1];
    let mut floor = 0.0;
    let decades = (f_hi_hz / f_lo_hz).log10();
    let points = ((decades * GRID_PER_DECADE as f64).ceil() as usize).max(2);
    let grid = log_frequencies(f_lo_hz, f_hi_hz, points);
    let mut prev: Option<(f64, Vec<f64>, f64)> = None;
    for f in grid {
        let h = lin.response_complex(f)?;
        let g = g_z(f);
        let mut v: Vec<f64> = h.iter().map(|h| h.norm_sqr() * g).collect();
        v.push(v[0] * wk_magnitude(f).powi(2));
        if let Some((fp, vp, gp)) = &prev {
            let df = f - fp;
            for (o, (a, b)) in out.iter_mut().zip(v.iter().zip(vp)) {
                *o += 0.5 * (a + b) * df;
            }
            floor += 0.5 * (g + gp) * df;
        }
        prev = Some((f, v, g));
    }
    Ok((out, floor))
}

/// The RMS response of `lin` travelling at `speed_m_s` over an ISO 8608 floor of `class`
/// (module docs).
pub fn iso8608_response(
    lin: &Linear,
    class: RoughnessClass,
    speed_m_s: f64,
) -> Result<FloorResponse, FrequencyError> {
    let v = speed_m_s;
    let band = (
        v * DEFAULT_N_MIN_CYCLES_PER_M,
        v * DEFAULT_N_MAX_CYCLES_PER_M,
    );
    let (ms, floor) = mean_squares(lin, band.0, band.1, |f| class.psd_m3(f / v) / v)?;
    let f0 = lin.model().static_contact_n;
    let force = lin
        .output_names()
        .iter()
        .position(|n| *n == sdu_sim::linear::OUTPUT_NAMES[2])
        .map(|k| ms[k].sqrt());
    Ok(FloorResponse {
        class: class.letter(),
        gd_n0_m3: class.psd_m3(N0_CYCLES_PER_M),
        speed_m_s: v,
        band_hz: band,
        floor_rms_m: floor.sqrt(),
        body_acceleration_rms_m_s2: ms[0].sqrt(),
        body_acceleration_wk_rms_m_s2: ms[ms.len() - 1].sqrt(),
        stroke_rms_m: ms[1].sqrt(),
        dynamic_contact_force_rms_n: force,
        dynamic_contact_force_rms_pct_of_static: force.map(|f| 100.0 * f / f0),
    })
}
