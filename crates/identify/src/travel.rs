//! The strut's travel on the bench: a stroke the strut cannot make (an imposed amplitude
//! beyond its end stops, a record in kilometres) is refused before anything is integrated,
//! naming the travel and the keys that set it. Past its stops the oleo strut's stiff
//! end-stop and closed gas column make forces and pressures without physical meaning, and
//! the gas column's length goes negative (the integration then fails as "non-finite", which
//! reads as a fault of the model, not of the input).

use sdu_model::UnitParams;
use sdu_sim::Concept;

/// The keys that set the oleo strut's travel from its static position.
pub const OLEO_TRAVEL_KEYS: &str =
    "strut.oleo.static_stroke_m, strut.oleo.stroke_max_m, strut.oleo.gas_column_m";

/// The most force a stroke may put into an end stop, in static strut loads (assumed: 4,
/// beyond any bench programme's peak; a drop onto the strut or a record's noise presses a
/// stop far less, and an amplitude past the stop presses it by its stiffness times the
/// overshoot: 15 mm into the thesis unit's 5e6 N/m stop is 75 kN, 31 static loads).
pub const MAX_STOP_LOADS: f64 = 4.0;

/// A stroke outside the strut's travel.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "a stroke of {:.1} mm from the static position is beyond the {concept} strut's travel: allowed {:.1} ..= {:.1} mm from it (full extension at {:.1} mm and the compression stop at {:.1} mm, set by {keys}, and at most {MAX_STOP_LOADS} static loads into a stop; never past where the gas column closes)",
    *stroke_m * 1e3,
    *lowest_m * 1e3,
    *highest_m * 1e3,
    *min_m * 1e3,
    *max_m * 1e3
)]
pub struct TravelError {
    /// The stroke found outside \[m\] (from static, + compression).
    pub stroke_m: f64,
    /// The lowest stroke allowed \[m\].
    pub lowest_m: f64,
    /// The highest stroke allowed \[m\].
    pub highest_m: f64,
    /// Full extension \[m\] (from static, negative).
    pub min_m: f64,
    /// The compression stop \[m\] (from static).
    pub max_m: f64,
    /// The concept's name.
    pub concept: &'static str,
    /// The keys that set the travel.
    pub keys: &'static str,
}

/// The travel `(full extension, compression stop)` \[m\] from the static position, +
/// compression, of `concept` in `unit`; `None` for a concept whose model has no end stops
/// (its forces stay finite at any stroke).
pub fn travel_m(concept: Concept, unit: &UnitParams) -> Option<(f64, f64)> {
    match concept {
        Concept::Oleo => {
            let p = &unit.oleo;
            let stop = sdu_model::strut::oleo::compression_stop_m(p);
            Some((-p.static_stroke_m, stop - p.static_stroke_m))
        }
        _ => None,
    }
}

/// The strokes `(lowest, highest)` \[m\] a bench record of `concept` may hold: the travel
/// widened by the end stops' deflection under [`MAX_STOP_LOADS`] static loads, and on the
/// compression side never as far as the point where the gas column closes (its pressure is
/// infinite there, the model has no meaning beyond).
pub fn allowed_m(concept: Concept, unit: &UnitParams) -> Option<(f64, f64)> {
    let (min_m, max_m) = travel_m(concept, unit)?;
    let p = &unit.oleo;
    let preload_n = unit.sprung_mass_kg * unit.gravity_m_s2 / unit.motion_ratio;
    let give_m = MAX_STOP_LOADS * preload_n / p.end_stop_stiffness_n_per_m;
    let ratio = sdu_model::strut::oleo::OleoAreas::of(p).floating_piston_ratio();
    // The column closes here; a micrometre short of it the pressure is still finite.
    let closes_m = p.gas_column_m / ratio - 1e-6;
    Some((min_m - give_m, (max_m + give_m).min(closes_m)))
}

/// Refuse `strokes` \[m\] where one is outside what `concept` can make ([`allowed_m`]) or
/// not finite, naming the one farthest outside.
pub fn check(
    concept: Concept,
    unit: &UnitParams,
    strokes: impl IntoIterator<Item = f64>,
) -> Result<(), TravelError> {
    let (Some((min_m, max_m)), Some((lowest_m, highest_m))) =
        (travel_m(concept, unit), allowed_m(concept, unit))
    else {
        return Ok(());
    };
    // The stroke farthest outside (the programme's or the record's extreme, not the first
    // sample past the limit); a non-finite one at once.
    let mut worst: Option<(f64, f64)> = None;
    for s in strokes {
        let excess = (lowest_m - s).max(s - highest_m);
        if !s.is_finite() {
            worst = Some((s, f64::INFINITY));
            break;
        }
        if excess > 0.0 && worst.is_none_or(|(_, e)| excess > e) {
            worst = Some((s, excess));
        }
    }
    match worst.map(|(s, _)| s) {
        Some(stroke_m) => Err(TravelError {
            stroke_m,
            lowest_m,
            highest_m,
            min_m,
            max_m,
            concept: concept.name(),
            keys: OLEO_TRAVEL_KEYS,
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thesis_oleo_travels_from_full_extension_to_where_the_gas_column_closes() {
        let cfg = sdu_config::Config::thesis_default().expect("the thesis unit");
        let u = *cfg.unit();
        let (lo, hi) = travel_m(Concept::Oleo, &u).expect("the oleo has stops");
        // Full extension 25 mm below static; the 30 mm column closes after 30·(35/45)² mm.
        assert!((lo + 0.025).abs() < 1e-12, "{lo}");
        let closes = 0.03 * (0.035f64 / 0.045).powi(2);
        assert!((hi - closes.min(0.025)).abs() < 1e-12, "{hi} vs {closes}");
        assert!(check(Concept::Oleo, &u, [lo, 0.0, hi - 2e-6]).is_ok());
        // Into the top-out stop by four static loads' deflection, not more.
        let give = MAX_STOP_LOADS * u.sprung_mass_kg * u.gravity_m_s2
            / u.motion_ratio
            / u.oleo.end_stop_stiffness_n_per_m;
        assert!(check(Concept::Oleo, &u, [lo - 0.99 * give]).is_ok());
        assert!(check(Concept::Oleo, &u, [lo - 1.01 * give]).is_err());
        // The thesis unit's column closes before its bump stop: no give on that side.
        assert!(check(Concept::Oleo, &u, [hi + 1e-7]).is_err());
        let e = check(Concept::Oleo, &u, [0.0, 0.03, 0.04, 0.035]).expect_err("beyond");
        assert_eq!(e.stroke_m, 0.04, "the farthest");
        assert!(e.to_string().contains("strut.oleo.stroke_max_m"), "{e}");
        assert!(check(Concept::Oleo, &u, [f64::NAN]).is_err());
        assert!(check(Concept::Coilover, &u, [1e3]).is_ok());
    }
}
