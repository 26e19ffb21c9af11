//! Acceptance tests of the ISO 8608 floor profiles: the Welch PSD of synthesised profiles
//! matches the ISO target band by band, synthesis is deterministic, the analytic derivatives
//! are consistent, classification recovers the class, and bad input gives errors.
//!
//! Run with `--nocapture` to see the per-band errors.

use sdu_sim::iso8608::{
    Iso8608Error, Iso8608Profile, Iso8608Spec, MAX_HARMONICS, RoughnessClass, classify, welch_psd,
};

/// Profile length \[m\], sample spacing \[m\] (Nyquist 5 cycles/m > n_max = 2.83: no aliasing),
/// Welch segment (409.6 m, Δf = 0.00244 cycles/m, 8 segments per profile), seeds per class.
const LENGTH_M: f64 = 2000.0;
const DX_M: f64 = 0.1;
const SEGMENT_LEN: usize = 4096;
const SEEDS: u64 = 8;
/// Acceptance tolerance per band.
const TOLERANCE: f64 = 0.20;

fn profile(class: RoughnessClass, seed: u64) -> Iso8608Profile {
    Iso8608Profile::new(&Iso8608Spec::new(class, seed)).expect("default spec is valid")
}

fn sample_count() -> usize {
    (LENGTH_M / DX_M).round() as usize
}

/// Seed-averaged Welch PSD of `SEEDS` profiles of `class` (seeds `first_seed..`).
fn averaged_psd(class: RoughnessClass, first_seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut freqs = Vec::new();
    let mut sum: Vec<f64> = Vec::new();
    for seed in 0..SEEDS {
        let z = profile(class, first_seed + seed).sample_uniform(0.0, DX_M, sample_count());
        let (f, p) = welch_psd(&z, DX_M, SEGMENT_LEN).expect("welch");
        if sum.is_empty() {
            sum = vec![0.0; p.len()];
            freqs = f;
        }
        for (s, v) in sum.iter_mut().zip(&p) {
            *s += v;
        }
    }
    for s in &mut sum {
        *s /= SEEDS as f64;
    }
    (freqs, sum)
}

/// Band edges from 0.05 to 2.0 cycles/m in steps of `ratio` (last band clipped at 2.0).
fn band_edges(ratio: f64) -> Vec<(f64, f64)> {
    let mut edges = Vec::new();
    let mut lo = 0.05;
    while lo < 2.0 * (1.0 - 1e-9) {
        let hi = (lo * ratio).min(2.0);
        edges.push((lo, hi));
        lo *= ratio;
    }
    edges
}

/// Relative error (estimate/target − 1) of the band-averaged PSD in each band.
fn band_errors(
    profile: &Iso8608Profile,
    freqs: &[f64],
    psd: &[f64],
    edges: &[(f64, f64)],
) -> Vec<(f64, f64, f64)> {
    edges
        .iter()
        .map(|&(lo, hi)| {
            let (mut est, mut tgt, mut bins) = (0.0, 0.0, 0usize);
            for (&n, &p) in freqs.iter().zip(psd) {
                if n >= lo && n < hi {
                    est += p;
                    tgt += profile.target_psd_m3(n);
                    bins += 1;
                }
            }
            assert!(bins >= 4, "band [{lo}, {hi}) has only {bins} Welch bins");
            (lo, hi, est / tgt - 1.0)
        })
        .collect()
}

#[test]
fn welch_psd_matches_iso_target_per_band() {
    let mut failures = Vec::new();
    // Disjoint seed sets: the PSD shape of a realisation does not depend on the class (the
    // amplitudes scale with sqrt(Gd(n0))), so equal seeds would repeat the same check.
    for (class, first_seed) in [(RoughnessClass::A, 1000), (RoughnessClass::C, 2000)] {
        let (freqs, psd) = averaged_psd(class, first_seed);
        let reference = profile(class, 0);
        // Observed over 40 independent 8-seed trials (class C): worst band |error| at most
        // 5.6 % in octave bands and 13.1 % in third-octave bands, against the 20 % tolerance.
        for (label, ratio) in [("octave", 2.0), ("third-octave", 2f64.powf(1.0 / 3.0))] {
            let errors = band_errors(&reference, &freqs, &psd, &band_edges(ratio));
            let worst = errors.iter().map(|e| e.2.abs()).fold(0.0, f64::max);
            eprintln!(
                "class {class}, {label} bands (worst |error| {:.1} %):",
                100.0 * worst
            );
            for &(lo, hi, err) in &errors {
                eprintln!("  [{lo:.4}, {hi:.4}) cycles/m: {:+.1} %", 100.0 * err);
                if err.abs() > TOLERANCE {
                    failures.push(format!("class {class} [{lo:.4}, {hi:.4}): {err:+.3}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "bands outside ±20 %: {failures:?}");
}

#[test]
fn welch_psd_integrates_to_variance_of_a_sine() {
    // A sine of amplitude 0.01 m at an exact bin frequency: Σ psd·Δf = a²/2.
    let (dx, len) = (0.1, 1024usize);
    let n_sine = 37.0 / (len as f64 * dx);
    let z: Vec<f64> = (0..8 * len)
        .map(|j| 0.01 * (2.0 * std::f64::consts::PI * n_sine * j as f64 * dx).sin())
        .collect();
    let (f, p) = welch_psd(&z, dx, len).expect("welch");
    assert_eq!(f.len(), len / 2 + 1);
    let df = f[1] - f[0];
    let power: f64 = p.iter().sum::<f64>() * df;
    assert!((power / 0.5e-4 - 1.0).abs() < 1e-9, "power {power}");
    let peak = p
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, _)| k);
    assert_eq!(peak, Some(37));
}

#[test]
fn rms_height_matches_samples_and_target_integral() {
    let p = profile(RoughnessClass::C, 3);
    let z = p.sample_uniform(0.0, DX_M, sample_count());
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    let var = z.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / z.len() as f64;
    let rms_expected = p.rms_height_m();
    // ∫ Gd dn over [0.011, 2.83] = Gd(n0)·n0²·(1/0.011 − 1/2.83).
    let target_var = RoughnessClass::C.gd_n0_m3() * 0.01 * (1.0 / 0.011 - 1.0 / 2.83);
    assert!((rms_expected.powi(2) / target_var - 1.0).abs() < 0.25);
    // A 2 km window of the longest (91 m) waves: sample variance within 25 %.
    assert!((var / rms_expected.powi(2) - 1.0).abs() < 0.25, "var {var}");
}

#[test]
fn same_seed_same_profile_different_seed_different() {
    let a = profile(RoughnessClass::D, 42);
    let b = profile(RoughnessClass::D, 42);
    let c = profile(RoughnessClass::D, 43);
    let xs: Vec<f64> = (0..200).map(|i| i as f64 * 1.37).collect();
    let ha: Vec<f64> = xs.iter().map(|&x| a.height_m(x)).collect();
    let hb: Vec<f64> = xs.iter().map(|&x| b.height_m(x)).collect();
    let hc: Vec<f64> = xs.iter().map(|&x| c.height_m(x)).collect();
    assert_eq!(ha, hb, "same seed must give bit-identical heights");
    assert_eq!(
        a.sample_uniform(5.0, 0.05, 1000),
        b.sample_uniform(5.0, 0.05, 1000)
    );
    let differing = ha.iter().zip(&hc).filter(|(x, y)| x != y).count();
    assert_eq!(
        differing,
        ha.len(),
        "different seeds must differ everywhere"
    );
}

#[test]
fn sample_uniform_matches_point_evaluation() {
    let p = profile(RoughnessClass::E, 9);
    let (x0, dx, count) = (-12.5, 0.05, 5000);
    let z = p.sample_uniform(x0, dx, count);
    let scale = p.rms_height_m();
    for j in (0..count).step_by(97).chain([count - 1]) {
        let exact = p.height_m(x0 + j as f64 * dx);
        assert!(
            (z[j] - exact).abs() < 1e-11 * scale,
            "sample {j}: {} vs {exact}",
            z[j]
        );
    }
    assert!(p.sample_uniform(0.0, 0.1, 0).is_empty());
}

#[test]
fn derivatives_match_central_differences() {
    let p = profile(RoughnessClass::C, 5);
    let h = 1e-4;
    let (mut slope_scale, mut curv_scale) = (0.0f64, 0.0f64);
    let xs: Vec<f64> = (0..50).map(|i| 3.1 + i as f64 * 7.77).collect();
    let mut worst = (0.0f64, 0.0f64);
    let results: Vec<_> = xs
        .iter()
        .map(|&x| {
            let (z, dz, d2z) = p.derivatives(x);
            assert!((z - p.height_m(x)).abs() < 1e-12 * p.rms_height_m());
            let fd_dz = (p.height_m(x + h) - p.height_m(x - h)) / (2.0 * h);
            let fd_d2z = (p.derivatives(x + h).1 - p.derivatives(x - h).1) / (2.0 * h);
            let fd2_d2z = (p.height_m(x + h) - 2.0 * z + p.height_m(x - h)) / (h * h);
            slope_scale = slope_scale.max(dz.abs());
            curv_scale = curv_scale.max(d2z.abs());
            (dz, fd_dz, d2z, fd_d2z, fd2_d2z)
        })
        .collect();
    for (dz, fd_dz, d2z, fd_d2z, fd2_d2z) in results {
        worst.0 = worst.0.max((dz - fd_dz).abs() / slope_scale);
        worst.1 = worst.1.max((d2z - fd_d2z).abs() / curv_scale);
        // Second difference of z: roundoff ~ ε·z/h² limits it to ~1e-3 of the scale.
        assert!((d2z - fd2_d2z).abs() < 1e-3 * curv_scale);
    }
    // Truncation error (k_max·h)²/6 ≈ 5e-7.
    assert!(worst.0 < 1e-5, "slope error {}", worst.0);
    assert!(worst.1 < 1e-5, "curvature error {}", worst.1);
    assert!((p.shortest_wavelength_m() - 1.0 / 2.83).abs() < 1e-12);
}

#[test]
fn classify_recovers_generated_classes() {
    // 2 km class-C profile (the acceptance case), then every class on 500 m.
    let z = profile(RoughnessClass::C, 77).sample_uniform(0.0, 0.05, 40_000);
    let (class, gd) = classify(&z, 0.05).expect("classify");
    eprintln!("class C, 2 km: Gd(n0) = {:.1}e-6 m³ -> {class}", gd * 1e6);
    assert_eq!(class, RoughnessClass::C);
    assert!((gd / RoughnessClass::C.gd_n0_m3() - 1.0).abs() < 0.25);
    for (i, truth) in RoughnessClass::ALL.into_iter().enumerate() {
        let z = profile(truth, 500 + i as u64).sample_uniform(0.0, 0.1, 5000);
        let (class, gd) = classify(&z, 0.1).expect("classify");
        eprintln!(
            "class {truth}, 500 m: Gd(n0) = {:.1}e-6 m³ -> {class}",
            gd * 1e6
        );
        assert_eq!(class, truth);
        assert!((gd / truth.gd_n0_m3() - 1.0).abs() < 0.4);
    }
}

#[test]
fn classify_rejects_unusable_profiles() {
    assert!(matches!(
        classify(&[0.0; 10], 0.1),
        Err(Iso8608Error::TooFewSamples { .. })
    ));
    // 20 m: too short for three octave bands above 4·Δf.
    let short = profile(RoughnessClass::B, 1).sample_uniform(0.0, 0.1, 200);
    let err = classify(&short, 0.1).expect_err("too short");
    assert!(
        matches!(err, Iso8608Error::FitBandTooNarrow { .. }),
        "{err}"
    );
    assert!(matches!(
        classify(&vec![0.0; 5000], 0.1),
        Err(Iso8608Error::NoPower { .. })
    ));
    assert!(matches!(
        classify(&vec![0.0; 5000], -0.1),
        Err(Iso8608Error::InvalidSpacing { .. })
    ));
}

#[test]
fn invalid_specs_return_errors() {
    let base = Iso8608Spec::new(RoughnessClass::A, 0);
    let bands = [
        (0.0, 2.83),
        (-0.1, 2.83),
        (f64::NAN, 2.83),
        (0.011, f64::INFINITY),
        (0.5, 0.5),
        (2.83, 0.011),
    ];
    for (lo, hi) in bands {
        let spec = Iso8608Spec {
            n_min_cycles_per_m: lo,
            n_max_cycles_per_m: hi,
            ..base.clone()
        };
        let err = Iso8608Profile::new(&spec).expect_err("invalid band");
        assert!(matches!(err, Iso8608Error::InvalidBand { .. }));
        assert!(err.to_string().contains("0 < n_min < n_max"), "{err}");
    }
    for harmonics in [0, MAX_HARMONICS + 1] {
        let spec = Iso8608Spec {
            harmonics,
            ..base.clone()
        };
        let err = Iso8608Profile::new(&spec).expect_err("invalid count");
        assert!(err.to_string().contains("allowed 1 to"), "{err}");
    }
    let one = Iso8608Spec {
        harmonics: 1,
        ..base
    };
    assert!(Iso8608Profile::new(&one).is_ok());
}

#[test]
fn welch_rejects_bad_input() {
    let z = vec![0.0; 256];
    for (len, dx) in [
        (100, 0.1),
        (4, 0.1),
        (0, 0.1),
        (512, 0.1),
        (64, 0.0),
        (64, f64::NAN),
    ] {
        assert!(welch_psd(&z, dx, len).is_err(), "len {len} dx {dx}");
    }
    let err = welch_psd(&z, 0.1, 100).expect_err("not a power of two");
    assert!(err.to_string().contains("power of two"), "{err}");
    let mut bad = z.clone();
    bad[17] = f64::NAN;
    assert!(matches!(
        welch_psd(&bad, 0.1, 64),
        Err(Iso8608Error::NonFiniteSample { index: 17, .. })
    ));
}

#[test]
fn class_letters_parse_and_print() {
    for (c, class) in "ABCDEFGH".chars().zip(RoughnessClass::ALL) {
        assert_eq!(class.letter(), c);
        assert_eq!(RoughnessClass::from_letter(c), Some(class));
        assert_eq!(
            RoughnessClass::from_letter(c.to_ascii_lowercase()),
            Some(class)
        );
        assert_eq!(c.to_string().parse::<RoughnessClass>(), Ok(class));
        assert_eq!(c.to_ascii_lowercase().to_string().parse(), Ok(class));
        assert_eq!(class.to_string(), c.to_string());
        assert_eq!(RoughnessClass::from_gd_n0_m3(class.gd_n0_m3()), Some(class));
    }
    assert_eq!(RoughnessClass::from_letter('I'), None);
    for bad in ["", "I", "AB", "c1", "é"] {
        let err = bad.parse::<RoughnessClass>().expect_err("invalid class");
        assert!(err.to_string().contains("A, B, C, D, E, F, G, H"), "{err}");
    }
    assert!((RoughnessClass::C.gd_n0_m3() - 256e-6).abs() < 1e-15);
    assert_eq!(RoughnessClass::C.bounds_m3(), (128e-6, 512e-6));
    assert_eq!(
        RoughnessClass::from_gd_n0_m3(128e-6),
        Some(RoughnessClass::C)
    );
    assert_eq!(RoughnessClass::from_gd_n0_m3(0.0), Some(RoughnessClass::A));
    assert_eq!(RoughnessClass::from_gd_n0_m3(1.0), Some(RoughnessClass::H));
    assert_eq!(RoughnessClass::from_gd_n0_m3(f64::NAN), None);
    let p = Iso8608Profile::new(&Iso8608Spec::new(RoughnessClass::B, 0)).expect("valid");
    assert!((p.target_psd_m3(0.1) - 64e-6).abs() < 1e-15);
    assert!((p.target_psd_m3(0.2) - 16e-6).abs() < 1e-15);
    assert_eq!(p.target_psd_m3(0.005), 0.0);
    assert_eq!(p.target_psd_m3(3.0), 0.0);
    assert_eq!(p.harmonics(), 512);
    assert_eq!(p.class(), RoughnessClass::B);
    assert_eq!(
        serde_json::to_string(&RoughnessClass::G).ok().as_deref(),
        Some("\"G\"")
    );
}
