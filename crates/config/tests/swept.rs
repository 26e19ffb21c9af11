//! A sweep's run sets typed fields on the base tree ([`Config::swept`]) and must give what
//! `--set` of the same values gives: the same tree, the derived pair followed, the same
//! refusals (declared range, rules between keys), named by the swept values.

use sdu_config::Config;

fn via_set(base: &Config, kv: &[(&str, f64)]) -> Result<sdu_config::SduParams, String> {
    let mut c = base.clone();
    for (k, v) in kv {
        c.set_number(k, *v, &format!("--param {k}={v}"))
            .map_err(|e| e.to_string())?;
    }
    Ok(*c.params())
}

fn via_swept(base: &Config, kv: &[(&str, f64)]) -> Result<sdu_config::SduParams, String> {
    let keys: Vec<&str> = kv.iter().map(|(k, _)| *k).collect();
    let values: Vec<f64> = kv.iter().map(|(_, v)| *v).collect();
    let sk = base.sweep_keys(&keys).map_err(|e| e.to_string())?;
    base.swept(&sk, &values).map_err(|e| e.to_string())
}

#[test]
fn swept_trees_equal_the_set_path() {
    let base = Config::thesis_default().expect("default");
    for kv in [
        vec![("strut.coilover.stiffness_n_per_m", 40_000.0)],
        vec![
            ("strut.coilover.stiffness_n_per_m", 25_000.0),
            ("strut.coilover.damping_n_s_per_m", 1200.0),
        ],
        // The derived pair: either one sets the other.
        vec![("unit.sprung_mass_kg", 180.0)],
        vec![("vehicle.mass_kg", 1400.0)],
        vec![
            ("strut.oleo.orifice_radius_m", 0.004),
            ("road.bump.height_m", 0.02),
        ],
        vec![("control.levelling.deadband_m", 0.002)],
    ] {
        let a = via_set(&base, &kv).expect("set");
        let b = via_swept(&base, &kv).expect("swept");
        assert_eq!(a, b, "{kv:?}");
    }
    let p = via_swept(&base, &[("unit.sprung_mass_kg", 180.0)]).expect("swept");
    assert_eq!(p.unit.vehicle.mass_kg, 720.0);
}

#[test]
fn swept_refusals_are_the_set_paths_and_name_the_values() {
    let base = Config::thesis_default().expect("default");
    for kv in [
        // Outside the declared range.
        vec![("strut.coilover.stiffness_n_per_m", -1.0)],
        // A rule between keys: the inner cylinder must be narrower than the outer one.
        vec![("strut.oleo.inner_radius_m", 0.05)],
        // The derived one leaves its range.
        vec![("unit.sprung_mass_kg", 30_000.0)],
        // The register map as a whole: the output image onto the input image (checked where
        // an `io.*` key is swept).
        vec![("io.map.outputs_start", 0.0)],
    ] {
        let a = via_set(&base, &kv).expect_err("set refuses");
        let b = via_swept(&base, &kv).expect_err("swept refuses");
        let (k, v) = kv[0];
        assert!(b.contains(&format!("--param {k}={v}")), "{b}");
        // The same reason (the message after the location).
        let tail = |s: &str| {
            s.split_once(": ")
                .map_or(s.to_string(), |(_, r)| r.to_string())
        };
        let (ta, tb) = (tail(&a), tail(&b));
        let first = |s: &str| s.split_whitespace().take(4).collect::<Vec<_>>().join(" ");
        assert_eq!(first(&ta), first(&tb), "\n{a}\n{b}");
    }
    // Both keys of the pair, disagreeing.
    let e = via_swept(
        &base,
        &[("unit.sprung_mass_kg", 200.0), ("vehicle.mass_kg", 1000.0)],
    )
    .expect_err("disagree");
    assert!(e.contains("1/4"), "{e}");
    assert!(base.sweep_keys(&["strut.nope"]).is_err());
}
