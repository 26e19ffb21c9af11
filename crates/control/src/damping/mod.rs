//! Semi-active damping: the laws (thesis §3.2.5 and the semi-active literature), the inverse
//! strut model (orifice Δp law → orifice area) and the plunger stepper path.
//!
//! ## Quarter-car signs (z up, ROS REP 103)
//! `z_s`, `z_u` are the sprung (body) and unsprung (wheel) heights; the *relative velocity*
//! is `v_rel = ż_s − ż_u` (positive when the masses separate, the strut extends). The
//! strut stroke is positive in compression, so `v_rel = −ṡ / motion_ratio`. A damper of coefficient `c` pushes the
//! body with `F_ac = −c·v_rel` (eq. 3.10) and the wheel with `+c·v_rel`.
//!
//! The thesis uses SAE J670 (z down). Every switching condition below is a *product* of two
//! velocities (or of jerk/acceleration and velocity), which is unchanged when both change
//! sign: the laws read the same in either axis convention.
//!
//! ## The four skyhook cases (§3.2.5)
//! | case | thesis wording | `ż_s` | `v_rel` | skyhook state |
//! |---|---|---|---|---|
//! | 1 | both moving up, separating | > 0 | > 0 | high (eq. 3.12/3.13) |
//! | 2 | both moving down, coming together | < 0 | < 0 | high (eq. 3.16) |
//! | 3 | body up, masses coming together | > 0 | < 0 | low |
//! | 4 | body down, masses *separating* | < 0 | > 0 | low |
//!
//! The thesis prints case 4 as "sprung mass moving downward while masses are moving
//! together", which is case 2 again; the remaining sign combination (body down, separating)
//! is meant. It also prints eq. 3.13 as `F_ac = B_sky·ż_s`; from eq. 3.11 the force on the
//! body is `F_ac = −B_sky·ż_s` (3.13 gives its magnitude). Both are corrected here.
//!
//! ## Laws
//! | law | struct | output | needs |
//! |---|---|---|---|
//! | passive (fixed opening) | [`Passive`] | opening | — |
//! | limited relative displacement, eq. 3.7 | [`LimitedRelativeDisplacement`] | high/low | stroke |
//! | on-off skyhook, eq. 3.8 | [`OnOffSkyhook`] | high/low | ż_s, v_rel |
//! | continuous skyhook, eq. 3.12–3.13 clipped | [`ContinuousSkyhook`] | coefficient | ż_s, v_rel |
//! | modified skyhook with jerk, eq. 3.17 | [`ModifiedSkyhook`] | high/low | z⃛_s, v_rel |
//! | groundhook (Valášek et al. 1997) | [`Groundhook`] | high/low | ż_u, v_rel |
//! | ADD (Savaresi et al. 2005) | [`Add`] | high/low | z̈_s, v_rel |
//! | SH-ADD (Savaresi & Spelta 2007) | [`ShAdd`] | high/low | ż_s, z̈_s, v_rel |
//!
//! A law outputs a [`DampingRequest`]: a coefficient at the wheel (the strut coefficient is
//! `c / motion_ratio²`) or a fixed opening. [`InverseStrut`] turns a coefficient into an
//! orifice area at the present stroke rate, clipped to what the orifice can do;
//! [`Pacer`] holds the target inside a rest band and for a dwell (off in the thesis unit);
//! [`StepperDrive`] moves the plunger there at the stepper's rate limit.
//!
//! ## Default coefficients
//! The oleo strut's gas spring at the static point is `k = n·p_abs·A_outer²/(A_inner·l)`
//! ≈ 170.5 kN/m (load on the 45 mm bore at 3.85 bar gauge, floating piston in the 35 mm
//! inner cylinder with a 30 mm column; SPEC §2.4), so the body mode of a 250 kg corner is
//! ≈ 4.2 Hz and its critical damping `2·√(k·m)` ≈ 13.1 kN·s/m. The defaults were chosen when
//! the twin carried the load on the inner cylinder (94.7 kN/m, 3.1 Hz, 9.7 kN·s/m) and are
//! kept: high state 10 kN·s/m (≈ 0.77 of critical now), low state 0 (the thesis' "as close
//! to zero as possible" — the orifice clips it to full open), skyhook/groundhook gain
//! 5 kN·s/m (ζ ≈ 0.38). All assumed; configured by the `control.damping.*` keys.

mod inverse;
mod laws;
mod pacing;
mod plunger;

pub use inverse::{InverseStrut, OpeningCommand, OrificeParams, Saturation};
pub use laws::{
    Add, ContinuousSkyhook, DampingInputs, DampingLaw, DampingRequest, Groundhook,
    LimitedRelativeDisplacement, ModifiedSkyhook, OnOffSkyhook, Passive, ShAdd,
};
pub use pacing::{Pacer, PacingParams};
pub use plunger::{PlungerParams, StepperCommand, StepperDrive};
