//! Factory floors measured the way a surveyor would: generated floors of each DIN 18202
//! table 3 row, several seeds each, levelled along a line at points the generator never
//! sampled, every triple at every gauge length of table 3 checked against the row's limits
//! — and a rougher row's floor shown to fail the next tighter row.

use sdu_sim::factory_floor::{
    DEFAULT_FRACTION, DEFAULT_SURVEY_DX_M, FactoryFloor, FactoryFloorSpec, FlatnessProfile,
    FlatnessRow, FlatnessSpec, GAUGE_LENGTHS_M, Survey, survey,
};

const SEEDS: [u64; 4] = [1, 2, 3, 17];

/// Level the floor along a line: `count` points `dx` apart from `x0` (not on the
/// generator's grid), as a surveyor's level would read it.
fn level(floor: &FlatnessProfile, x0_m: f64, dx_m: f64, count: usize) -> Vec<f64> {
    (0..count)
        .map(|i| floor.height_m(x0_m + i as f64 * dx_m))
        .collect()
}

/// A survey line of two periods, offset from the generator's grid by a fraction of a step.
fn survey_line(floor: &FlatnessProfile, row: FlatnessRow) -> Survey {
    let dx = DEFAULT_SURVEY_DX_M;
    let count = (2.0 * floor.spec().period_m / dx) as usize;
    let h = level(floor, 7.3 + 0.37 * dx, dx, count);
    survey(&h, dx, row, false).expect("survey")
}

#[test]
fn generated_floors_meet_their_row_and_use_a_real_part_of_it() {
    for row in FlatnessRow::ALL {
        for seed in SEEDS {
            let floor = FlatnessProfile::new(&FlatnessSpec::new(row, seed)).expect("floor");
            // The generator's own survey: the worst reading is the stated fraction.
            let own = floor.survey();
            assert!(
                (own.worst_utilisation() - DEFAULT_FRACTION).abs() < 1e-9,
                "row {row} seed {seed}: {own:?}"
            );
            // The surveyor's line, between the generator's points, over two periods.
            let s = survey_line(&floor, row);
            assert_eq!(s.readings.len(), GAUGE_LENGTHS_M.len());
            for r in &s.readings {
                eprintln!(
                    "row {row} seed {seed}: {:5.1} m: {:6.3} mm of {:4.1} mm ({:3.0} %)",
                    r.gauge_length_m,
                    r.worst_step_m * 1e3,
                    r.limit_m * 1e3,
                    100.0 * r.utilisation()
                );
            }
            assert!(s.meets(), "row {row} seed {seed} fails its row: {s:?}");
            // A real part of the tolerance, at every gauge length (the fit spreads it).
            assert!(
                s.worst_utilisation() >= 0.95 * DEFAULT_FRACTION,
                "row {row} seed {seed}: {s:?}"
            );
            for r in &s.readings {
                assert!(
                    r.utilisation() >= 0.4,
                    "row {row} seed {seed}: {} m uses {:.0} % only",
                    r.gauge_length_m,
                    100.0 * r.utilisation()
                );
            }
        }
    }
}

#[test]
fn a_rougher_rows_floor_does_not_meet_the_tighter_row() {
    let pairs = [
        (FlatnessRow::Row2, FlatnessRow::Row3),
        (FlatnessRow::Row3, FlatnessRow::Row4),
        (FlatnessRow::Row2, FlatnessRow::Row4),
    ];
    for (rough, tight) in pairs {
        for seed in SEEDS {
            let floor = FlatnessProfile::new(&FlatnessSpec::new(rough, seed)).expect("floor");
            assert!(survey_line(&floor, rough).meets());
            let s = survey_line(&floor, tight);
            assert!(
                !s.meets(),
                "a row {rough} floor (seed {seed}) meets row {tight}: {s:?}"
            );
        }
    }
}

#[test]
fn the_profile_is_periodic_and_seeded() {
    let spec = FlatnessSpec::new(FlatnessRow::Row3, 5);
    let a = FlatnessProfile::new(&spec).expect("floor");
    let b = FlatnessProfile::new(&spec).expect("floor");
    let c = FlatnessProfile::new(&FlatnessSpec::new(FlatnessRow::Row3, 6)).expect("floor");
    let p = spec.period_m;
    for x in [0.0, 1.234, 20.0, 49.9] {
        assert_eq!(a.height_m(x), b.height_m(x));
        assert_ne!(a.height_m(x), c.height_m(x));
        assert!((a.height_m(x) - a.height_m(x + p)).abs() < 1e-12);
    }
    // A tighter fraction scales the floor down: the worst reading follows.
    let half = FlatnessProfile::new(&FlatnessSpec {
        fraction: 0.4,
        ..spec
    })
    .expect("floor");
    assert!((half.survey().worst_utilisation() - 0.4).abs() < 1e-9);
    assert!((half.height_m(3.0) - 0.5 * a.height_m(3.0)).abs() < 1e-12);
    // Out-of-range parameters are refused.
    for bad in [
        FlatnessSpec {
            fraction: 1.5,
            ..spec
        },
        FlatnessSpec {
            period_m: 20.0,
            ..spec
        },
        FlatnessSpec {
            survey_dx_m: 0.03,
            ..spec
        },
    ] {
        assert!(FlatnessProfile::new(&bad).is_err(), "{bad:?}");
    }
}

#[test]
fn the_features_sit_on_the_flatness_profile() {
    let spec = FactoryFloorSpec::with_default_features(FlatnessRow::Row3, 1);
    let floor = FactoryFloor::new(&spec).expect("floor");
    let flat = floor.flatness();
    let joints = spec.joints.expect("default joints");
    // Away from every feature, the floor is the flatness profile.
    let x = 0.5;
    assert!(floor.crack_centres_m().iter().all(|c| (c - x).abs() > 0.01));
    assert_eq!(floor.height_m(x), flat.height_m(x));
    // At the first joint the floor drops below the profile by the groove.
    let dz = floor.height_m(joints.first_m) - flat.height_m(joints.first_m);
    assert!(
        (dz - (0.5 * joints.step_m - joints.chamfer_m)).abs() < 1e-9,
        "{dz}"
    );
    // On the cable cover's top the floor stands 10 mm proud.
    let cover = spec.thresholds[1];
    let x = cover.start_m + cover.ramp_m + 0.5 * cover.top_m;
    let slab = if ((x - joints.first_m) / joints.spacing_m).round() as u64 % 2 == 1 {
        joints.step_m
    } else {
        0.0
    };
    let proud = floor.height_m(x) - flat.height_m(x) - slab;
    assert!((proud - cover.height_m).abs() < 1e-9, "{proud}");
    // The slope and curvature are those of the height (central differences).
    let h = 1e-6;
    for x in [joints.first_m - 0.004, cover.start_m + 0.01, 7.77] {
        let (_, dz, _) = floor.derivatives(x);
        let fd = (floor.height_m(x + h) - floor.height_m(x - h)) / (2.0 * h);
        assert!(
            (dz - fd).abs() < 1e-5 * (1.0 + dz.abs()),
            "x {x}: {dz} vs {fd}"
        );
    }
    assert!(floor.shortest_feature_m() <= 0.001);
}
