//! The factory floor as a rigid wheel sees it (`FactoryFloor::with_wheel_envelope`), against
//! closed forms and an independent brute-force envelope: a wheel of radius R bridges a gap of
//! width w with a drop of at most `R − √(R² − w²/4)`; over a convex edge its lowest point
//! follows an arc of radius R, so the envelope's curvature is never below −1/R; it never lies
//! below the surface, and on a flat wider than its footprint it is the surface.

use sdu_sim::factory_floor::{
    CrackField, FactoryFloor, FactoryFloorSpec, FlatnessRow, FlatnessSpec, Joints, Threshold,
};

const R: f64 = 0.095;
/// The tabulated envelope against the brute force \[m\]: 0.5 µm, against features of
/// 1–5 mm (a point follower's error is the feature itself).
const TOL_M: f64 = 5e-7;

/// Features on a floor whose flatness profile is scaled to nanometres.
fn featured() -> FactoryFloor {
    let mut flatness = FlatnessSpec::new(FlatnessRow::Row3, 18204);
    flatness.fraction = 1e-6;
    FactoryFloor::new(&FactoryFloorSpec {
        flatness,
        joints: Some(Joints::default()),
        cracks: Some(CrackField {
            length_m: 10.0,
            ..CrackField::default()
        }),
        thresholds: vec![Threshold::door(4.5)],
    })
    .expect("floor")
}

/// The envelope by brute force: the maximum over 40 001 points of the footprint.
fn brute(floor: &FactoryFloor, x: f64) -> f64 {
    let n = 40_000;
    (0..=n)
        .map(|i| {
            let u = -R + 2.0 * R * i as f64 / n as f64;
            floor.surface(x + u).0 - (R - (R * R - u * u).sqrt())
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn the_wheel_bridges_cracks_and_joint_grooves() {
    let point = featured();
    let wheel = featured()
        .with_wheel_envelope(R, 0.0, 10.0)
        .expect("envelope");
    assert_eq!(wheel.wheel_envelope_radius_m(), Some(R));
    let c = CrackField::default();
    let cracks = point.crack_centres_m().to_vec();
    assert!(!cracks.is_empty());
    let bridge = |w: f64| R - (R * R - 0.25 * w * w).sqrt();
    for &m in cracks.iter().filter(|&&m| m > 0.2 && m < 9.8) {
        // The surface either side of the crack (a joint's slab step may lie beneath).
        let flat = 0.5 * (point.height_m(m - c.width_m) + point.height_m(m + c.width_m));
        // The point follower drops the crack's depth; the wheel at most the bridge's sag.
        assert!(
            (flat - point.height_m(m) - c.depth_m).abs() < 1e-6,
            "crack at {m}"
        );
        let drop = flat - wheel.height_m(m);
        assert!(
            drop >= -1e-9 && drop <= bridge(c.width_m) + 1e-9,
            "crack at {m}: {drop}"
        );
        assert!(
            (wheel.height_m(m) - brute(&point, m)).abs() < TOL_M,
            "crack at {m}"
        );
    }
    let j = Joints::default();
    for k in 0..2 {
        let x = j.first_m + k as f64 * j.spacing_m;
        let groove = j.width_m + 2.0 * j.chamfer_m;
        // Beside the groove the slabs differ by the step: the wheel's drop is measured from
        // the lower slab.
        let lower = point.height_m(x - groove).min(point.height_m(x + groove));
        assert!(
            lower - point.height_m(x) > 0.5 * j.chamfer_m,
            "the point falls in"
        );
        assert!(
            lower - wheel.height_m(x) <= bridge(groove) + 1e-9,
            "joint at {x}"
        );
        assert!(
            (wheel.height_m(x) - brute(&point, x)).abs() < 1e-8,
            "joint at {x}"
        );
    }
}

#[test]
fn over_a_threshold_the_wheel_rolls_on_its_rim() {
    let point = featured();
    let wheel = featured()
        .with_wheel_envelope(R, 0.0, 10.0)
        .expect("envelope");
    let t = Threshold::door(4.5);
    let (a, b) = (t.start_m - R, t.start_m + 2.0 * t.ramp_m + t.top_m + R);
    let n = 4000;
    let (mut min_curv_point, mut min_curv_wheel) = (f64::INFINITY, f64::INFINITY);
    for i in 0..=n {
        let x = a + (b - a) * i as f64 / n as f64;
        let (zp, _, cp) = point.derivatives(x);
        let (zw, _, cw) = wheel.derivatives(x);
        assert!(zw >= zp - 1e-9, "below the surface at {x}: {zw} < {zp}");
        min_curv_point = min_curv_point.min(cp);
        min_curv_wheel = min_curv_wheel.min(cw);
        if i % 97 == 0 {
            assert!(
                (zw - brute(&point, x)).abs() < TOL_M,
                "at {x}: {zw} against {}",
                brute(&point, x)
            );
        }
    }
    // The threshold's top edge is sharper than the wheel (raised-cosine ramp: −π²h/(2·ramp²)
    // = −39.5 1/m); the wheel's lowest point pivots on it on an arc of radius R.
    assert!(min_curv_point < -3.0 / R, "{min_curv_point}");
    assert!(
        min_curv_wheel >= -1.0 / R * 1.05,
        "{min_curv_wheel} against {}",
        -1.0 / R
    );
    // On the 60 mm top, under the wheel's centre, the wheel stands on the threshold.
    let top = t.start_m + t.ramp_m + 0.5 * t.top_m;
    assert!((wheel.height_m(top) - point.height_m(top)).abs() < 1e-9);
    // The wheel meets the ramp before its centre gets there: ahead of it, by up to
    // √(R² − (R − h)²) for the full height.
    assert!(wheel.height_m(t.start_m - 0.002) > point.height_m(t.start_m - 0.002) + 1e-5);
}

#[test]
fn away_from_the_features_the_wheel_sees_the_surface() {
    // A floor gentler than the wheel (the flatness scaled to nanometres): the wheel touches
    // under its centre.
    let point = featured();
    let wheel = featured()
        .with_wheel_envelope(R, 0.0, 10.0)
        .expect("envelope");
    let near = |x: f64| {
        let j = Joints::default();
        let joint = (0..3).any(|k| (x - (j.first_m + k as f64 * j.spacing_m)).abs() < R + 0.02);
        let crack = point
            .crack_centres_m()
            .iter()
            .any(|m| (x - m).abs() < R + 0.01);
        let door = x > 4.5 - R - 0.01 && x < 4.5 + 0.11 + R + 0.01;
        joint || crack || door
    };
    let mut checked = 0;
    for i in 0..2000 {
        let x = 0.25 + 9.5 * i as f64 / 2000.0;
        if !near(x) {
            let (zw, sw, _) = wheel.derivatives(x);
            let (zp, sp, _) = point.derivatives(x);
            assert!((zw - zp).abs() < 1e-12 && (sw - sp).abs() < 1e-9, "at {x}");
            checked += 1;
        }
    }
    assert!(checked > 500);
    // Outside the stretch it was made for: the surface.
    assert_eq!(wheel.derivatives(12.0), point.derivatives(12.0));
}

/// On the flatness profiles themselves (full scale, every row): the tabulated envelope is
/// the brute force's, and never below the surface; where a crest or a trough is sharper
/// than the wheel (row 2's roughest reaches 1.1/R) it departs from the surface.
#[test]
fn the_envelope_of_each_rows_flatness_profile_is_the_brute_forces() {
    for row in FlatnessRow::ALL {
        let spec = FactoryFloorSpec::flatness_only(row, 18204);
        let point = FactoryFloor::new(&spec).expect("floor");
        let wheel = FactoryFloor::new(&spec)
            .expect("floor")
            .with_wheel_envelope(R, 1.0, 3.0)
            .expect("envelope");
        for i in 0..300 {
            let x = 1.2 + 1.6 * i as f64 / 300.0 + 1.3e-5;
            let zw = wheel.height_m(x);
            assert!(zw >= point.height_m(x) - TOL_M, "row {row} at {x}");
            assert!((zw - brute(&point, x)).abs() < TOL_M, "row {row} at {x}");
        }
    }
}

#[test]
fn a_bad_envelope_is_refused() {
    assert!(featured().with_wheel_envelope(0.0, 0.0, 1.0).is_err());
    assert!(featured().with_wheel_envelope(R, 1.0, 1.0).is_err());
    assert!(featured().with_wheel_envelope(f64::NAN, 0.0, 1.0).is_err());
    assert!(
        featured()
            .with_wheel_envelope(R, 0.0, f64::INFINITY)
            .is_err()
    );
    assert!(
        featured().with_wheel_envelope(R, 0.0, 1e9).is_err(),
        "a table too large"
    );
    // A diverging simulation's position: the surface's value, no panic.
    let w = featured()
        .with_wheel_envelope(R, 0.0, 10.0)
        .expect("envelope");
    for x in [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        1e300,
        10.0,
        10.0 - 1e-12,
    ] {
        let _ = w.derivatives(x);
    }
    // The other track keeps the envelope, made on its own profile.
    let w = featured()
        .with_wheel_envelope(R, 0.0, 10.0)
        .expect("envelope");
    let other = w
        .with_flatness(&FlatnessSpec::new(FlatnessRow::Row3, 15185))
        .expect("other track");
    assert_eq!(other.wheel_envelope_radius_m(), Some(R));
    for x in [4.5 - 0.002, 4.5 + 0.025 + 0.03, 4.6] {
        assert!(
            (other.height_m(x) - brute(&other, x)).abs() < TOL_M,
            "at {x}"
        );
    }
    assert!(other.height_m(4.5 - 0.002) > other.surface(4.5 - 0.002).0 + 1e-5);
}
