//! Pacing the plunger: a damping law adapted to what the plunger can do (issue 23).
//!
//! Why: the switching laws change their plunger target whenever the sign of a product of
//! two velocities changes, and the plunger needs ≈ 0.18 s for its full travel (the stepper's
//! rate and ramp, [`super::plunger`]). On a flat floor the products are sensor noise: in the
//! thesis unit the plunger cycles between 0 and ≈ 160 steps at about 2 Hz before the bump
//! (stepper wear, noise and energy for nothing), and on an ISO 8608 floor it spends its time
//! travelling between the extremes, a quarter of its travel behind the law's target.
//!
//! Two rules between the law's target and the stepper, each off at 0 (the thesis unit):
//! - **rest band** (`control.damping.rest_velocity_m_s`): while the strut's relative velocity
//!   is below the band, a damper can make no force worth switching for (`F = c·v_rel`) and
//!   the law's decision is the noise's: the plunger keeps its target (it rests).
//! - **dwell** (`control.damping.dwell_s`): a target, once taken, is kept at least this long,
//!   so that the plunger gets there before the law may ask for another.
//!
//! The fail-safe opening (law inactive: Init, Fault, a lost sensor) is never held back:
//! it passes at once and restarts the dwell.

use sdu_params::Params;

/// The rest band and the dwell (`control.damping.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PacingParams {
    /// Relative strut velocity below which the plunger keeps its target (0: the law decides
    /// at every velocity, the thesis unit).
    #[param(
        default = 0.0,
        unit = "m/s",
        range = "[0, 1]",
        source = "thesis §3.2.5: the laws switch on the signs alone (no band)"
    )]
    pub rest_velocity_m_s: f64,
    /// Least time a plunger target is kept before the law may change it (0: at once, the
    /// thesis unit).
    #[param(
        default = 0.0,
        unit = "s",
        range = "[0, 10]",
        source = "thesis §3.2.5: the laws switch at every sample (no dwell)"
    )]
    pub dwell_s: f64,
}

impl PacingParams {
    /// True when either rule is on.
    pub fn active(&self) -> bool {
        self.rest_velocity_m_s > 0.0 || self.dwell_s > 0.0
    }
}

/// The pacing state of one unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pacer {
    /// Parameters.
    pub params: PacingParams,
    held_steps: Option<i32>,
    since_s: f64,
}

impl Pacer {
    /// A pacer with no target yet (the first one passes).
    pub const fn new(params: PacingParams) -> Self {
        Self {
            params,
            held_steps: None,
            since_s: 0.0,
        }
    }

    /// The plunger target \[steps\] to command this tick, from the law's `law_target_steps`,
    /// the strut's relative velocity `rel_velocity_m_s` (the law's input), whether the law
    /// (not the fail-safe) made the request, and the tick `dt_s`.
    pub fn update(
        &mut self,
        law_target_steps: i32,
        rel_velocity_m_s: f64,
        law_active: bool,
        dt_s: f64,
    ) -> i32 {
        let p = self.params;
        if !p.active() {
            return law_target_steps;
        }
        if dt_s.is_finite() && dt_s > 0.0 {
            self.since_s += dt_s;
        }
        let held = match self.held_steps {
            Some(h) if law_active => h,
            _ => return self.take(law_target_steps),
        };
        let resting =
            libm::fabs(rel_velocity_m_s) < p.rest_velocity_m_s || rel_velocity_m_s.is_nan();
        if law_target_steps == held || resting || self.since_s < p.dwell_s {
            held
        } else {
            self.take(law_target_steps)
        }
    }

    /// The target now held, if any.
    pub const fn held_steps(&self) -> Option<i32> {
        self.held_steps
    }

    fn take(&mut self, target: i32) -> i32 {
        if self.held_steps != Some(target) {
            self.since_s = 0.0;
        }
        self.held_steps = Some(target);
        target
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.001;

    fn pacer(rest: f64, dwell: f64) -> Pacer {
        Pacer::new(PacingParams {
            rest_velocity_m_s: rest,
            dwell_s: dwell,
        })
    }

    #[test]
    fn the_thesis_defaults_pass_every_target_at_once() {
        let mut p = Pacer::new(PacingParams::THESIS);
        assert!(!PacingParams::THESIS.active());
        for (k, t) in [0, 160, 0, 160, 3, 250, 0].into_iter().enumerate() {
            let v = if k % 2 == 0 { 1e-4 } else { -1e-4 };
            assert_eq!(p.update(t, v, true, DT), t);
        }
    }

    #[test]
    fn inside_the_rest_band_the_target_is_kept() {
        // A law flipping between 0 and 160 steps on noise of ±4 mm/s: with a 10 mm/s band
        // the plunger keeps the first target; a real stroke velocity moves it.
        let mut p = pacer(0.01, 0.0);
        assert_eq!(
            p.update(160, 0.004, true, DT),
            160,
            "the first target passes"
        );
        for k in 0..1000 {
            let (t, v) = if k % 2 == 0 {
                (0, -0.004)
            } else {
                (160, 0.004)
            };
            assert_eq!(p.update(t, v, true, DT), 160, "tick {k}");
        }
        assert_eq!(p.update(0, 0.02, true, DT), 0, "outside the band");
        assert_eq!(p.update(0, -0.02, true, DT), 0);
        assert_eq!(p.update(160, -0.0099, true, DT), 0, "inside again");
        assert_eq!(p.update(160, f64::NAN, true, DT), 0, "no velocity: rest");
    }

    #[test]
    fn a_new_target_waits_for_the_dwell() {
        // 50 ms dwell at 1 ms ticks: a change is taken 50 ticks after the last one, not
        // before; a request equal to the held target is always "taken".
        let mut p = pacer(0.0, 0.05);
        assert_eq!(p.update(0, 0.1, true, DT), 0);
        let mut changes = std::vec::Vec::new();
        let mut out = 0;
        for k in 1..=400 {
            let law = if (k / 10) % 2 == 0 { 0 } else { 160 };
            let t = p.update(law, 0.1, true, DT);
            if t != out {
                changes.push(k);
                out = t;
            }
        }
        assert!(!changes.is_empty());
        let mut last = 0;
        for &k in &changes {
            assert!(k - last >= 50, "changes at {changes:?}");
            last = k;
        }
        // At most one change per dwell over 400 ms.
        assert!(changes.len() <= 8, "{changes:?}");
    }

    #[test]
    fn the_fail_safe_is_never_held_back() {
        let mut p = pacer(0.05, 1.0);
        assert_eq!(p.update(200, 0.0, true, DT), 200);
        // Inside the band and the dwell, the law is not active: its fail-safe (full open,
        // 0 steps) passes at once, and the law's next target waits a whole dwell from there.
        assert_eq!(p.update(0, 0.0, false, DT), 0);
        assert_eq!(p.held_steps(), Some(0));
        assert_eq!(p.update(200, 0.5, true, DT), 0, "dwell restarted");
        for _ in 0..998 {
            assert_eq!(p.update(200, 0.5, true, DT), 0);
        }
        assert_eq!(p.update(200, 0.5, true, DT), 200, "after 1 s");
    }

    #[test]
    fn the_band_and_the_dwell_end_exactly_at_their_values() {
        // Binary-exact values: a band of 1/64 m/s, a dwell of 0.5 s in ticks of 0.25 s.
        let band = 0.015_625;
        let mut p = pacer(band, 0.0);
        assert_eq!(p.update(40, 1.0, true, 0.25), 40);
        assert_eq!(p.held_steps(), Some(40));
        assert_eq!(
            p.update(80, band, true, 0.25),
            80,
            "at the band's edge: moving"
        );
        assert_eq!(p.held_steps(), Some(80));
        assert_eq!(
            p.update(120, -band * 0.5, true, 0.25),
            80,
            "inside: resting"
        );
        let mut p = pacer(0.0, 0.5);
        assert_eq!(p.update(40, 1.0, true, 0.25), 40);
        assert_eq!(
            p.update(80, 1.0, true, 0.25),
            40,
            "0.25 s: within the dwell"
        );
        assert_eq!(
            p.update(80, 1.0, true, 0.25),
            80,
            "0.5 s: the dwell is over"
        );
    }

    #[test]
    fn a_tick_of_no_finite_length_does_not_end_the_dwell() {
        let mut p = pacer(0.0, 0.5);
        assert_eq!(p.update(40, 1.0, true, 0.25), 40);
        assert_eq!(p.update(80, 1.0, true, f64::INFINITY), 40);
        assert_eq!(p.update(80, 1.0, true, f64::NAN), 40);
        assert_eq!(p.update(80, 1.0, true, -1.0), 40);
        assert_eq!(p.update(80, 1.0, true, 0.25), 40, "0.25 s of real ticks");
        assert_eq!(p.update(80, 1.0, true, 0.25), 80, "0.5 s of real ticks");
    }

    extern crate std;
}
