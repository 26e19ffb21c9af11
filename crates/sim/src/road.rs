//! Floor inputs under the wheel: the analytic profiles of `sdu-model` and ISO 8608 random
//! floors, traversed at a constant speed, and the `--road` grammar.
//!
//! Grammar (case-insensitive), distances in metres:
//! - `bump[:HEIGHT[:LENGTH]]` — 1 − cos bump; defaults from `road.bump.*` (10 mm × 20 mm).
//! - `step[:HEIGHT[:RISE]]` — raised-cosine step; defaults 10 mm (`unit.deviation_to_absorb_m`)
//!   over a 5 mm rise (assumed: a sharp floor-plate edge).
//! - `ramp[:HEIGHT[:LENGTH]]` — constant grade with blended corners (blend = 10 % of the
//!   length); defaults 10 mm over 0.5 m (assumed).
//! - `sine[:AMPLITUDE[:WAVELENGTH]]` — `A·(1 − cos)`; defaults 5 mm, 0.5 m (assumed).
//! - `iso8608:CLASS[:SEED]` — ISO 8608 class A–H, seed default 1.
//! - `din18202:ROW[:SEED]` — a random floor meeting DIN 18202 table 3 row 2, 3 or 4
//!   ([`crate::factory_floor`]), seed default 1.
//! - `factory:ROW[:SEED]` — the same floor with the default joints, crack field, a door
//!   threshold and a cable cover ([`FactoryFloorSpec::with_default_features`]).
//! - `flat`.
//!
//! Every analytic feature starts after a lead-in of [`LEAD_IN_S`] of travel, so the plots show
//! the quiet state before it.

use crate::factory_floor::{FactoryFloor, FactoryFloorSpec, FlatnessRow};
use crate::iso8608::{Iso8608Profile, Iso8608Spec, RoughnessClass};
use sdu_model::UnitParams;
use sdu_model::floor::FloorProfile;
use sdu_script::token;

/// Time of travel before an analytic feature starts \[s\].
pub const LEAD_IN_S: f64 = 0.01;

/// A parsed `--road` argument (before the speed is known).
#[derive(Clone, Debug, PartialEq)]
pub enum RoadSpec {
    /// Flat floor.
    Flat,
    /// 1 − cos bump (height, length) \[m\]; `None` = configuration default.
    Bump(Option<f64>, Option<f64>),
    /// Step (height, rise) \[m\].
    Step(Option<f64>, Option<f64>),
    /// Ramp (height, length) \[m\].
    Ramp(Option<f64>, Option<f64>),
    /// Sine (amplitude, wavelength) \[m\].
    Sine(Option<f64>, Option<f64>),
    /// ISO 8608 class and seed.
    Iso8608(RoughnessClass, u64),
    /// DIN 18202 table 3 row and seed: the flatness profile alone.
    Din18202(FlatnessRow, u64),
    /// DIN 18202 table 3 row and seed with the default joints, cracks and thresholds.
    Factory(FlatnessRow, u64),
}

/// The road grammar, as error messages list it.
pub const GRAMMAR: &str = "bump[:H[:L]], step[:H[:RISE]], ramp[:H[:L]], sine[:A[:WAVELENGTH]], iso8608:A..H[:SEED], flat, din18202:2..4[:SEED], factory:2..4[:SEED] (metres)";

/// What went wrong with a road argument.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RoadError {
    /// The text does not follow the grammar.
    #[error("road `{input}`: {message}; allowed: {GRAMMAR}")]
    Syntax {
        /// The argument.
        input: String,
        /// What is wrong.
        message: String,
    },
    /// The profile's numbers are invalid.
    #[error("road: {0}")]
    Invalid(String),
}

impl RoadError {
    /// What is wrong and what is allowed, without naming the road: for a caller that names
    /// it itself (the binary names its command-line option and the value given).
    pub fn detail(&self) -> String {
        match self {
            RoadError::Syntax { message, .. } => format!("{message}; allowed: {GRAMMAR}"),
            RoadError::Invalid(why) => why.clone(),
        }
    }
}

impl core::str::FromStr for RoadSpec {
    type Err = RoadError;
    fn from_str(input: &str) -> Result<Self, RoadError> {
        let err = |message: String| RoadError::Syntax {
            input: input.to_string(),
            message,
        };
        let trimmed = input.trim();
        let lower = trimmed.to_ascii_lowercase();
        let mut parts = lower.split(':');
        let kind = parts.next().unwrap_or("");
        // The class letter as the user wrote it, for messages.
        let original: Vec<&str> = trimmed.split(':').collect();
        let rest: Vec<&str> = parts.collect();
        let num = |i: usize| -> Result<Option<f64>, RoadError> {
            match rest.get(i) {
                None => Ok(None),
                Some(s) => match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(Some(v)),
                    _ => Err(err(format!(
                        "parameter {} `{}` is not a finite number",
                        i + 1,
                        token(s)
                    ))),
                },
            }
        };
        let max_params = |n: usize| {
            if rest.len() > n {
                Err(err(format!("`{kind}` takes at most {n} parameters")))
            } else {
                Ok(())
            }
        };
        match kind {
            "flat" => {
                max_params(0)?;
                Ok(RoadSpec::Flat)
            }
            "bump" => {
                max_params(2)?;
                Ok(RoadSpec::Bump(num(0)?, num(1)?))
            }
            "step" => {
                max_params(2)?;
                Ok(RoadSpec::Step(num(0)?, num(1)?))
            }
            "ramp" => {
                max_params(2)?;
                Ok(RoadSpec::Ramp(num(0)?, num(1)?))
            }
            "sine" => {
                max_params(2)?;
                Ok(RoadSpec::Sine(num(0)?, num(1)?))
            }
            "iso8608" => {
                max_params(2)?;
                let class_text = rest
                    .first()
                    .ok_or_else(|| err("iso8608 needs a class, e.g. iso8608:B".into()))?;
                let class: RoughnessClass = class_text.parse().map_err(|_| {
                    err(format!(
                        "unknown ISO 8608 class `{}`: classes A, B, C, D, E, F, G, H",
                        token(original.get(1).unwrap_or(class_text))
                    ))
                })?;
                let seed = match rest.get(1) {
                    None => 1,
                    Some(s) => s.parse::<u64>().map_err(|_| {
                        err(format!("seed `{}` is not a non-negative integer", token(s)))
                    })?,
                };
                Ok(RoadSpec::Iso8608(class, seed))
            }
            "din18202" | "factory" => {
                max_params(2)?;
                let row_text = rest.first().ok_or_else(|| {
                    err(format!(
                        "{kind} needs a DIN 18202 table 3 row, e.g. {kind}:3"
                    ))
                })?;
                let row: FlatnessRow = row_text.parse().map_err(|_| {
                    err(format!(
                        "unknown DIN 18202 table 3 row `{}`: rows 2, 3, 4",
                        token(original.get(1).unwrap_or(row_text))
                    ))
                })?;
                let seed = match rest.get(1) {
                    None => 1,
                    Some(s) => s.parse::<u64>().map_err(|_| {
                        err(format!("seed `{}` is not a non-negative integer", token(s)))
                    })?,
                };
                Ok(if kind == "factory" {
                    RoadSpec::Factory(row, seed)
                } else {
                    RoadSpec::Din18202(row, seed)
                })
            }
            other => Err(err(format!("unknown road kind `{}`", token(other)))),
        }
    }
}

impl RoadSpec {
    /// A short label, e.g. `bump 10 mm × 20 mm` or `ISO 8608 class B (seed 1)`.
    pub fn label(&self, p: &UnitParams) -> String {
        match self.build(p, 1.0) {
            Ok(Road::Analytic(FloorProfile::Bump {
                height_m, length_m, ..
            })) => {
                format!("bump {:.1} mm × {:.1} mm", height_m * 1e3, length_m * 1e3)
            }
            Ok(Road::Analytic(FloorProfile::Step {
                height_m, rise_m, ..
            })) => {
                format!(
                    "step {:.1} mm (rise {:.1} mm)",
                    height_m * 1e3,
                    rise_m * 1e3
                )
            }
            Ok(Road::Analytic(FloorProfile::Ramp {
                height_m, length_m, ..
            })) => {
                format!("ramp {:.1} mm over {:.2} m", height_m * 1e3, length_m)
            }
            Ok(Road::Analytic(FloorProfile::Sine {
                amplitude_m,
                wavelength_m,
                ..
            })) => {
                format!(
                    "sine {:.1} mm, wavelength {:.2} m",
                    amplitude_m * 1e3,
                    wavelength_m
                )
            }
            _ => match self {
                RoadSpec::Iso8608(c, s) => format!("ISO 8608 class {c} (seed {s})"),
                RoadSpec::Din18202(r, s) => format!("DIN 18202 table 3 row {r} (seed {s})"),
                RoadSpec::Factory(r, s) => {
                    format!(
                        "factory floor: DIN 18202 row {r}, joints, cracks, thresholds (seed {s})"
                    )
                }
                _ => "flat".into(),
            },
        }
    }

    /// Build the floor for travel at `speed_m_s`. Every dimension given in the argument is
    /// checked against the declaration of the configuration key that holds its default
    /// (`road.bump.height_m`, …), so `--road bump:10` is refused as `--set
    /// road.bump.height_m=10` is.
    pub fn build(&self, p: &UnitParams, speed_m_s: f64) -> Result<Road, RoadError> {
        let start_m = speed_m_s * LEAD_IN_S;
        let profile = match *self {
            RoadSpec::Flat => FloorProfile::Flat,
            RoadSpec::Bump(h, l) => {
                let mut b = p.bump;
                given(&mut b, "road.bump", [("height_m", h), ("length_m", l)])?;
                FloorProfile::Bump {
                    start_m,
                    height_m: b.height_m,
                    length_m: b.length_m,
                }
            }
            RoadSpec::Step(h, r) => {
                let mut s = p.step;
                given(&mut s, "road.step", [("height_m", h), ("rise_m", r)])?;
                FloorProfile::Step {
                    start_m,
                    height_m: s.height_m,
                    rise_m: s.rise_m,
                }
            }
            RoadSpec::Ramp(h, l) => {
                let mut r = p.ramp;
                given(&mut r, "road.ramp", [("height_m", h), ("length_m", l)])?;
                FloorProfile::Ramp {
                    start_m,
                    height_m: r.height_m,
                    length_m: r.length_m,
                    // The corner blend, 10 % of the length (assumed: smooth enough for the
                    // integrator, short enough to keep the grade).
                    blend_m: 0.1 * r.length_m,
                }
            }
            RoadSpec::Sine(a, w) => {
                let mut s = p.sine;
                given(
                    &mut s,
                    "road.sine",
                    [("amplitude_m", a), ("wavelength_m", w)],
                )?;
                FloorProfile::Sine {
                    start_m,
                    amplitude_m: s.amplitude_m,
                    wavelength_m: s.wavelength_m,
                }
            }
            RoadSpec::Iso8608(class, seed) => {
                let prof = Iso8608Profile::new(&Iso8608Spec::new(class, seed))
                    .map_err(|e| RoadError::Invalid(e.to_string()))?;
                return Ok(Road::Iso(Box::new(prof)));
            }
            RoadSpec::Din18202(row, seed) | RoadSpec::Factory(row, seed) => {
                let spec = if matches!(self, RoadSpec::Factory(..)) {
                    FactoryFloorSpec::with_default_features(row, seed)
                } else {
                    FactoryFloorSpec::flatness_only(row, seed)
                };
                let floor =
                    FactoryFloor::new(&spec).map_err(|e| RoadError::Invalid(e.to_string()))?;
                return Ok(Road::Factory(Box::new(floor)));
            }
        };
        profile
            .validate()
            .map_err(|e| RoadError::Invalid(e.to_string()))?;
        Ok(Road::Analytic(profile))
    }
}

/// Set the dimensions given in a `--road` argument on a copy of the configured defaults,
/// each checked against its key's declared range.
fn given<const N: usize>(
    group: &mut dyn sdu_params::Params,
    prefix: &str,
    values: [(&str, Option<f64>); N],
) -> Result<(), RoadError> {
    for (key, v) in values {
        let Some(v) = v else { continue };
        sdu_params::set(group, key, sdu_params::Value::Real(v)).map_err(|e| {
            let allowed = match e {
                sdu_params::SetError::OutOfRange { leaf }
                | sdu_params::SetError::NotFinite { leaf }
                | sdu_params::SetError::WrongKind { leaf } => {
                    format!("{} [{}]", leaf.allowed(), leaf.unit)
                }
                sdu_params::SetError::UnknownKey => "a declared key".into(),
            };
            RoadError::Invalid(format!(
                "{} = {} m is outside the range of `{prefix}.{key}`; allowed: {allowed}",
                key.trim_end_matches("_m"),
                sdu_params::Num(v)
            ))
        })?;
    }
    Ok(())
}

/// A floor along the path.
#[derive(Clone, Debug)]
pub enum Road {
    /// An analytic profile.
    Analytic(FloorProfile),
    /// An ISO 8608 random profile.
    Iso(Box<Iso8608Profile>),
    /// A factory floor (DIN 18202 flatness and discrete features).
    Factory(Box<FactoryFloor>),
}

/// Height and its time derivatives under a wheel moving at constant speed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelPath {
    /// Floor height \[m\].
    pub z_m: f64,
    /// dz/dt [m/s].
    pub v_m_s: f64,
    /// d²z/dt² [m/s²].
    pub a_m_s2: f64,
}

impl Road {
    /// Floor under the wheel at time `t_s` for travel at `speed_m_s` from x = 0.
    pub fn at_time(&self, t_s: f64, speed_m_s: f64) -> WheelPath {
        self.at_time_on(t_s, t_s, speed_m_s)
    }

    /// Floor under the wheel at time `t_s` on the branch of the profile that holds at
    /// `branch_t_s` (see [`FloorProfile::at_on_branch`]): an integration piece between two
    /// breakpoints is evaluated on its own branch up to and including its ends. An ISO 8608
    /// floor is smooth and has a single branch.
    pub fn at_time_on(&self, t_s: f64, branch_t_s: f64, speed_m_s: f64) -> WheelPath {
        let x = speed_m_s * t_s;
        let (z, dz, d2z) = match self {
            Road::Analytic(p) => {
                let f = p.at_on_branch(x, speed_m_s * branch_t_s);
                (f.z_m, f.slope, f.curvature_per_m)
            }
            Road::Iso(p) => p.derivatives(x),
            Road::Factory(p) => p.derivatives(x),
        };
        WheelPath {
            z_m: z,
            v_m_s: dz * speed_m_s,
            a_m_s2: d2z * speed_m_s * speed_m_s,
        }
    }

    /// Stop times where the profile's curvature jumps \[s\] (sorted), without allocating;
    /// returns how many of `out` are filled.
    pub fn breakpoint_times_into(&self, speed_m_s: f64, out: &mut [f64; 4]) -> usize {
        match self {
            Road::Analytic(p) => {
                let n = p.breakpoints(out);
                for x in out[..n].iter_mut() {
                    *x /= speed_m_s;
                }
                n
            }
            Road::Iso(_) | Road::Factory(_) => 0,
        }
    }

    /// Step-size cap inside the feature \[s\], so the integrator resolves it.
    pub fn feature_step_cap_s(&self, speed_m_s: f64) -> f64 {
        let len = match self {
            Road::Analytic(p) => p.shortest_feature_m(),
            Road::Iso(p) => p.shortest_wavelength_m(),
            Road::Factory(p) => p.shortest_feature_m(),
        };
        len / speed_m_s / 8.0
    }

    /// Whether the step cap applies everywhere (random floors) or only inside the feature.
    pub fn cap_everywhere(&self) -> bool {
        matches!(
            self,
            Road::Iso(_) | Road::Factory(_) | Road::Analytic(FloorProfile::Sine { .. })
        )
    }

    /// Body reference height at the end (the floor level after the feature) \[m\]; `None` for a
    /// random floor (no settling defined).
    pub fn final_height_m(&self) -> Option<f64> {
        match self {
            Road::Analytic(FloorProfile::Sine { .. }) | Road::Iso(_) | Road::Factory(_) => None,
            Road::Analytic(p) => Some(p.final_height_m()),
        }
    }

    /// When the feature starts \[s\].
    pub fn start_time_s(&self, speed_m_s: f64) -> f64 {
        match self {
            Road::Analytic(p) => p.start_m() / speed_m_s,
            Road::Iso(_) | Road::Factory(_) => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grammar() {
        assert_eq!("bump".parse::<RoadSpec>(), Ok(RoadSpec::Bump(None, None)));
        assert_eq!(
            "bump:0.02:0.05".parse::<RoadSpec>(),
            Ok(RoadSpec::Bump(Some(0.02), Some(0.05)))
        );
        assert_eq!(
            "ISO8608:b:7".parse::<RoadSpec>(),
            Ok(RoadSpec::Iso8608(RoughnessClass::B, 7))
        );
        assert_eq!(
            "iso8608:C".parse::<RoadSpec>(),
            Ok(RoadSpec::Iso8608(RoughnessClass::C, 1))
        );
        for bad in [
            "pothole",
            "bump:x",
            "bump:1:2:3",
            "iso8608",
            "iso8608:Z",
            "iso8608:B:-1",
            "sine:nan",
        ] {
            let e = bad.parse::<RoadSpec>();
            assert!(matches!(e, Err(RoadError::Syntax { .. })), "{bad}: {e:?}");
        }
    }

    #[test]
    fn din18202_and_factory_floors_parse_and_build() {
        assert_eq!(
            "din18202:3".parse::<RoadSpec>(),
            Ok(RoadSpec::Din18202(FlatnessRow::Row3, 1))
        );
        assert_eq!(
            "DIN18202:row2:9".parse::<RoadSpec>(),
            Ok(RoadSpec::Din18202(FlatnessRow::Row2, 9))
        );
        assert_eq!(
            "factory:4:2".parse::<RoadSpec>(),
            Ok(RoadSpec::Factory(FlatnessRow::Row4, 2))
        );
        for bad in [
            "din18202",
            "din18202:5",
            "factory:B",
            "din18202:3:-1",
            "din18202:3:1:2",
        ] {
            let e = bad.parse::<RoadSpec>();
            assert!(matches!(e, Err(RoadError::Syntax { .. })), "{bad}: {e:?}");
        }
        let e = "din18202:5".parse::<RoadSpec>().expect_err("no row 5");
        assert_eq!(
            e.detail(),
            format!("unknown DIN 18202 table 3 row `5`: rows 2, 3, 4; allowed: {GRAMMAR}")
        );
        let p = sdu_model::UnitParams::THESIS;
        let spec = RoadSpec::Factory(FlatnessRow::Row3, 1);
        assert_eq!(
            spec.label(&p),
            "factory floor: DIN 18202 row 3, joints, cracks, thresholds (seed 1)"
        );
        let road = spec.build(&p, 1.3).expect("builds");
        assert!(matches!(road, Road::Factory(_)));
        assert!(road.cap_everywhere());
        assert_eq!(road.final_height_m(), None);
        // At 1.3 m/s the wheel reaches the door threshold's top (10.025 m .. 10.085 m).
        let on_threshold = road.at_time(10.05 / 1.3, 1.3).z_m;
        let Road::Factory(floor) = &road else {
            unreachable!()
        };
        assert!((on_threshold - floor.height_m(10.05)).abs() < 1e-15);
        assert!(on_threshold - floor.flatness().height_m(10.05) > 0.004);
    }

    #[test]
    fn errors_name_the_road_not_an_option() {
        let e = "bump:x".parse::<RoadSpec>().expect_err("bad");
        assert_eq!(
            e.to_string(),
            format!("road `bump:x`: parameter 1 `x` is not a finite number; allowed: {GRAMMAR}")
        );
        assert_eq!(
            e.detail(),
            format!("parameter 1 `x` is not a finite number; allowed: {GRAMMAR}")
        );
        let p = sdu_model::UnitParams::THESIS;
        let e = RoadSpec::Bump(Some(0.01), Some(0.0))
            .build(&p, 1.0)
            .expect_err("zero length");
        assert!(e.to_string().starts_with("road: "), "{e}");
        assert!(
            e.detail()
                .contains("outside the range of `road.bump.length_m`"),
            "{e}"
        );
        assert!(!e.to_string().contains("--"), "{e}");
    }

    /// The range a dimension given on the command line is held to is the declaration of the
    /// configuration key holding its default — read here from the declaration itself.
    #[test]
    fn every_given_dimension_is_held_to_its_keys_declared_range() {
        let p = sdu_model::UnitParams::THESIS;
        let range = |key: &str| {
            let mut found = None;
            sdu_params::visit(&p, &mut |path, _, leaf, _| {
                if path.is(key) {
                    found = Some(leaf.range);
                }
            });
            found.unwrap_or_else(|| panic!("{key} is declared"))
        };
        type Make = fn(Option<f64>, Option<f64>) -> RoadSpec;
        let cases: [(Make, &str, &str); 4] = [
            (RoadSpec::Bump, "road.bump.height_m", "road.bump.length_m"),
            (RoadSpec::Step, "road.step.height_m", "road.step.rise_m"),
            (RoadSpec::Ramp, "road.ramp.height_m", "road.ramp.length_m"),
            (
                RoadSpec::Sine,
                "road.sine.amplitude_m",
                "road.sine.wavelength_m",
            ),
        ];
        for (make, first, second) in cases {
            for (slot, key) in [(0, first), (1, second)] {
                let r = range(key);
                let at = |v: f64| {
                    if slot == 0 {
                        make(Some(v), None)
                    } else {
                        make(None, Some(v))
                    }
                };
                // Just inside both ends builds; just outside is refused naming the key.
                let inside = [r.min + 1e-9 * r.min.abs().max(1.0), r.max];
                for v in inside {
                    at(v)
                        .build(&p, 1.0)
                        .unwrap_or_else(|e| panic!("{key} = {v}: {e}"));
                }
                for v in [
                    r.max * (1.0 + 1e-9) + 1e-12,
                    r.min - 1e-9 * r.min.abs().max(1.0),
                    1e308,
                ] {
                    let e = at(v).build(&p, 1.0).expect_err("outside");
                    assert!(
                        e.to_string().contains(&format!("`{key}`")),
                        "{key} = {v}: {e}"
                    );
                }
            }
            // Not given: the configured default.
            assert!(make(None, None).build(&p, 1.0).is_ok());
        }
        // The case: a 10 m bump.
        let e = "bump:10"
            .parse::<RoadSpec>()
            .expect("grammar")
            .build(&p, 1.3);
        assert!(e.is_err());
    }
}
