//! The damping laws. Signs: see the module documentation of [`crate::damping`].

use crate::config::{DampingConfig, LawName};

/// What a law sees (quarter-car, z up, at the wheel).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DampingInputs {
    /// Relative displacement from the ride-height point `z_s − z_u` \[m\] (+ = extended
    /// beyond the levelling target).
    pub rel_displacement_m: f64,
    /// Relative velocity `v_rel = ż_s − ż_u` \[m/s\] (+ = separating).
    pub rel_velocity_m_s: f64,
    /// Body vertical velocity ż_s \[m/s\], when an accelerometer gives one.
    pub body_velocity_m_s: Option<f64>,
    /// High-passed body vertical acceleration z̈_s \[m/s²\], when available.
    pub body_accel_m_s2: Option<f64>,
    /// Body jerk z⃛_s \[m/s³\], when available.
    pub body_jerk_m_s3: Option<f64>,
}

/// A law's output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DampingRequest {
    /// Damping coefficient at the wheel \[N·s/m\], ≥ 0.
    Coefficient(f64),
    /// A fixed orifice opening, fraction of the full area \[-\] (passive and fail-safe).
    Opening(f64),
}

/// Passive damping: a fixed orifice opening.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Passive {
    /// Orifice opening, fraction of the full area \[-\]: 1.0 (full 5 mm orifice, the thesis
    /// design point, Table 4.7; `strut.oleo.orifice_opening`). Range: the plunger's
    /// `min_area_fraction`..1.
    pub opening: f64,
}

impl Passive {
    /// The thesis coefficients: `control.damping.*` ([`DampingConfig::THESIS`]).
    pub const THESIS: Self = match DampingConfig::THESIS.law_named(LawName::Passive) {
        DampingLaw::Passive(l) => l,
        _ => panic!("law_named gives the law named"),
    };
}

/// Limited relative displacement control, eq. 3.7:
/// `B = B_max if |z_s − z_u| ≥ α, else B_min`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitedRelativeDisplacement {
    /// Set value α \[m\]: 5 mm. Assumed: half of the ±10 mm deviation to absorb (§2.4 obj. 3).
    pub threshold_m: f64,
    /// High damping state B_max \[N·s/m\]: 10 000. Assumed (≈ critical, module docs).
    pub high_n_s_per_m: f64,
    /// Low damping state \[N·s/m\]: 0 (eq. 3.7).
    pub low_n_s_per_m: f64,
}

impl LimitedRelativeDisplacement {
    /// The thesis coefficients: `control.damping.*` ([`DampingConfig::THESIS`]).
    pub const THESIS: Self =
        match DampingConfig::THESIS.law_named(LawName::LimitedRelativeDisplacement) {
            DampingLaw::LimitedRelativeDisplacement(l) => l,
            _ => panic!("law_named gives the law named"),
        };

    /// Eq. 3.7.
    pub fn coefficient(&self, i: &DampingInputs) -> f64 {
        if i.rel_displacement_m.abs() >= self.threshold_m {
            self.high_n_s_per_m
        } else {
            self.low_n_s_per_m
        }
    }
}

/// On-off skyhook, eq. 3.8: `B = B_max if ż_s·(ż_s − ż_u) ≥ 0, else B_min`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnOffSkyhook {
    /// High state B_max \[N·s/m\]: 10 000. Assumed.
    pub high_n_s_per_m: f64,
    /// Low state \[N·s/m\]: 0 (eq. 3.8).
    pub low_n_s_per_m: f64,
}

impl OnOffSkyhook {
    /// The thesis coefficients: `control.damping.*` ([`DampingConfig::THESIS`]).
    pub const THESIS: Self = match DampingConfig::THESIS.law_named(LawName::OnOffSkyhook) {
        DampingLaw::OnOffSkyhook(l) => l,
        _ => panic!("law_named gives the law named"),
    };

    /// Eq. 3.8 for body velocity `zs_dot` and relative velocity `v_rel`.
    pub fn coefficient(&self, zs_dot: f64, v_rel: f64) -> f64 {
        if zs_dot * v_rel >= 0.0 {
            self.high_n_s_per_m
        } else {
            self.low_n_s_per_m
        }
    }
}

/// Continuous skyhook, eq. 3.12–3.13, clipped to what a damper can do:
/// `B = clip(B_sky·ż_s/(ż_s − ż_u), B_min, B_max)` in cases 1–2, `B_min` in cases 3–4.
/// The force on the body is then `F_ac = −B·v_rel = −B_sky·ż_s` where unclipped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuousSkyhook {
    /// Skyhook gain B_sky \[N·s/m\]: 5 000 (ζ ≈ 0.5 of the body mode). Assumed.
    pub sky_n_s_per_m: f64,
    /// Lowest coefficient \[N·s/m\]: 0.
    pub min_n_s_per_m: f64,
    /// Highest coefficient \[N·s/m\]: 20 000. Assumed (2× the on-off high state).
    pub max_n_s_per_m: f64,
}

impl ContinuousSkyhook {
    /// The thesis coefficients: `control.damping.*` ([`DampingConfig::THESIS`]).
    pub const THESIS: Self = match DampingConfig::THESIS.law_named(LawName::ContinuousSkyhook) {
        DampingLaw::ContinuousSkyhook(l) => l,
        _ => panic!("law_named gives the law named"),
    };

    /// Eq. 3.12 clipped, without dividing by a vanishing `v_rel`.
    pub fn coefficient(&self, zs_dot: f64, v_rel: f64) -> f64 {
        if zs_dot * v_rel <= 0.0 {
            // Cases 3 and 4: minimise. At v_rel = 0 no coefficient makes a force; the
            // minimum is chosen (no plunger motion for nothing).
            return self.min_n_s_per_m;
        }
        let num = self.sky_n_s_per_m * zs_dot.abs();
        if num >= self.max_n_s_per_m * v_rel.abs() {
            self.max_n_s_per_m
        } else {
            (num / v_rel.abs()).max(self.min_n_s_per_m)
        }
    }
}

/// Modified skyhook with jerk, eq. 3.17: `B = B_max if z⃛_s·(ż_s − ż_u) ≥ 0, else B_min`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModifiedSkyhook {
    /// High state \[N·s/m\]: 10 000. Assumed.
    pub high_n_s_per_m: f64,
    /// Low state \[N·s/m\]: 0 (eq. 3.17).
    pub low_n_s_per_m: f64,
}

impl ModifiedSkyhook {
    /// The thesis coefficients: `control.damping.*` ([`DampingConfig::THESIS`]).
    pub const THESIS: Self = match DampingConfig::THESIS.law_named(LawName::ModifiedSkyhook) {
        DampingLaw::ModifiedSkyhook(l) => l,
        _ => panic!("law_named gives the law named"),
    };

    /// Eq. 3.17 for jerk `jerk` and relative velocity `v_rel`.
    pub fn coefficient(&self, jerk: f64, v_rel: f64) -> f64 {
        if jerk * v_rel >= 0.0 {
            self.high_n_s_per_m
        } else {
            self.low_n_s_per_m
        }
    }
}

/// On-off groundhook (Valášek, Novák, Šika, Vaculín 1997): the wheel-side counterpart of
/// skyhook. The ideal groundhook damper pushes the wheel with `−B_gh·ż_u`; the strut pushes
/// it with `+B·v_rel`, so it can only do so when `−ż_u·v_rel ≥ 0`:
/// `B = B_max if −ż_u·(ż_s − ż_u) ≥ 0, else B_min`, with `ż_u = ż_s − v_rel`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Groundhook {
    /// High state \[N·s/m\]: 10 000. Assumed.
    pub high_n_s_per_m: f64,
    /// Low state \[N·s/m\]: 0.
    pub low_n_s_per_m: f64,
}

impl Groundhook {
    /// The thesis coefficients: `control.damping.*` ([`DampingConfig::THESIS`]).
    pub const THESIS: Self = match DampingConfig::THESIS.law_named(LawName::Groundhook) {
        DampingLaw::Groundhook(l) => l,
        _ => panic!("law_named gives the law named"),
    };

    /// The switching law for wheel velocity `zu_dot` and relative velocity `v_rel`.
    pub fn coefficient(&self, zu_dot: f64, v_rel: f64) -> f64 {
        if -zu_dot * v_rel >= 0.0 {
            self.high_n_s_per_m
        } else {
            self.low_n_s_per_m
        }
    }
}

/// Acceleration-driven damper, ADD (Savaresi, Silani, Bittanti, J. Dyn. Sys. Meas. Control
/// 127(2), 2005): the comfort-optimal two-state law without road preview,
/// `B = B_max if z̈_s·(ż_s − ż_u) > 0, else B_min` — damp hard exactly when the damper force
/// `−B·v_rel` opposes the body acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Add {
    /// High state \[N·s/m\]: 10 000. Assumed.
    pub high_n_s_per_m: f64,
    /// Low state \[N·s/m\]: 0.
    pub low_n_s_per_m: f64,
}

impl Add {
    /// The thesis coefficients: `control.damping.*` ([`DampingConfig::THESIS`]).
    pub const THESIS: Self = match DampingConfig::THESIS.law_named(LawName::Add) {
        DampingLaw::Add(l) => l,
        _ => panic!("law_named gives the law named"),
    };

    /// The ADD switching law.
    pub fn coefficient(&self, zs_ddot: f64, v_rel: f64) -> f64 {
        if zs_ddot * v_rel > 0.0 {
            self.high_n_s_per_m
        } else {
            self.low_n_s_per_m
        }
    }
}

/// Mixed skyhook–ADD, SH-ADD (Savaresi & Spelta, J. Dyn. Sys. Meas. Control 129(4), 2007,
/// doi 10.1115/1.2745846): skyhook below, ADD above the crossover frequency, chosen per
/// sample by comparing `ż_s²` with `α²·z̈_s²` (for a sinusoid at ω, `|z̈|/|ż| = ω`):
/// - `ż_s² − α²·z̈_s² ≤ 0` (fast content): ADD, `B_max if z̈_s·v_rel > 0`;
/// - otherwise (slow content): skyhook, `B_max if ż_s·v_rel > 0`;
/// - `B_min` in every other case. `α = 1/(2π·f_cross)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShAdd {
    /// High state \[N·s/m\]: 10 000. Assumed.
    pub high_n_s_per_m: f64,
    /// Low state \[N·s/m\]: 0.
    pub low_n_s_per_m: f64,
    /// Crossover frequency f_cross \[Hz\]: 3.1. Assumed: the body mode of the oleo unit
    /// (module docs), where skyhook's and ADD's benefits trade places (Savaresi & Spelta).
    pub crossover_hz: f64,
}

impl ShAdd {
    /// The thesis coefficients: `control.damping.*` ([`DampingConfig::THESIS`]).
    pub const THESIS: Self = match DampingConfig::THESIS.law_named(LawName::ShAdd) {
        DampingLaw::ShAdd(l) => l,
        _ => panic!("law_named gives the law named"),
    };

    /// α = 1/(2π·f_cross) \[s\].
    pub fn alpha_s(&self) -> f64 {
        1.0 / (2.0 * core::f64::consts::PI * self.crossover_hz)
    }

    /// The SH-ADD switching law.
    pub fn coefficient(&self, zs_dot: f64, zs_ddot: f64, v_rel: f64) -> f64 {
        let a = self.alpha_s();
        let high = if zs_dot * zs_dot - a * a * zs_ddot * zs_ddot <= 0.0 {
            zs_ddot * v_rel > 0.0
        } else {
            zs_dot * v_rel > 0.0
        };
        if high {
            self.high_n_s_per_m
        } else {
            self.low_n_s_per_m
        }
    }
}

/// One unit's damping law (enum dispatch: no allocation, no trait objects).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DampingLaw {
    /// Fixed opening.
    Passive(Passive),
    /// Eq. 3.7.
    LimitedRelativeDisplacement(LimitedRelativeDisplacement),
    /// Eq. 3.8.
    OnOffSkyhook(OnOffSkyhook),
    /// Eq. 3.12–3.13, clipped.
    ContinuousSkyhook(ContinuousSkyhook),
    /// Eq. 3.17.
    ModifiedSkyhook(ModifiedSkyhook),
    /// Groundhook.
    Groundhook(Groundhook),
    /// ADD.
    Add(Add),
    /// SH-ADD.
    ShAdd(ShAdd),
}

impl DampingLaw {
    /// Every law with its defaults, in the order of the module table.
    pub const ALL_DEFAULTS: [DampingLaw; 8] = [
        DampingLaw::Passive(Passive::THESIS),
        DampingLaw::LimitedRelativeDisplacement(LimitedRelativeDisplacement::THESIS),
        DampingLaw::OnOffSkyhook(OnOffSkyhook::THESIS),
        DampingLaw::ContinuousSkyhook(ContinuousSkyhook::THESIS),
        DampingLaw::ModifiedSkyhook(ModifiedSkyhook::THESIS),
        DampingLaw::Groundhook(Groundhook::THESIS),
        DampingLaw::Add(Add::THESIS),
        DampingLaw::ShAdd(ShAdd::THESIS),
    ];

    /// A short snake_case name.
    pub const fn name(&self) -> &'static str {
        match self {
            DampingLaw::Passive(_) => "passive",
            DampingLaw::LimitedRelativeDisplacement(_) => "limited_relative_displacement",
            DampingLaw::OnOffSkyhook(_) => "on_off_skyhook",
            DampingLaw::ContinuousSkyhook(_) => "continuous_skyhook",
            DampingLaw::ModifiedSkyhook(_) => "modified_skyhook",
            DampingLaw::Groundhook(_) => "groundhook",
            DampingLaw::Add(_) => "add",
            DampingLaw::ShAdd(_) => "sh_add",
        }
    }

    /// True when the law needs the body accelerometer.
    pub const fn needs_accelerometer(&self) -> bool {
        !matches!(
            self,
            DampingLaw::Passive(_) | DampingLaw::LimitedRelativeDisplacement(_)
        )
    }

    /// Evaluate the law; `None` when a signal it needs is missing (the caller falls back
    /// to fail-safe damping).
    pub fn request(&self, i: &DampingInputs) -> Option<DampingRequest> {
        let v = i.rel_velocity_m_s;
        let c = match self {
            DampingLaw::Passive(p) => return Some(DampingRequest::Opening(p.opening)),
            DampingLaw::LimitedRelativeDisplacement(l) => l.coefficient(i),
            DampingLaw::OnOffSkyhook(l) => l.coefficient(i.body_velocity_m_s?, v),
            DampingLaw::ContinuousSkyhook(l) => l.coefficient(i.body_velocity_m_s?, v),
            DampingLaw::ModifiedSkyhook(l) => l.coefficient(i.body_jerk_m_s3?, v),
            DampingLaw::Groundhook(l) => l.coefficient(i.body_velocity_m_s? - v, v),
            DampingLaw::Add(l) => l.coefficient(i.body_accel_m_s2?, v),
            DampingLaw::ShAdd(l) => l.coefficient(i.body_velocity_m_s?, i.body_accel_m_s2?, v),
        };
        Some(DampingRequest::Coefficient(c))
    }
}
