//! Ride-height levelling (SPEC §4.3): low-pass-filtered stroke, deadband with confirmation
//! time, pulse-width valve control with minimum on/off times, fill vs vent, timeout.
//!
//! Why pulses: the strut holds very little gas. At 3.85 bar gauge (the load on the 45 mm
//! bore, SPEC §2.4) its 30 mm × 38.5 cm² column is ≈ 115 cm³ at 4.9 bar absolute, ≈ 0.67 g
//! of air. Raising the body by e moves the floating piston by (45/35)²·e = 1.65·e at (nearly)
//! constant pressure, so Δm/m = 1.65·e/l: 2 mm is ≈ 0.07 g. The
//! 170 l/min (standard) valve of App. T has a sonic conductance C ≈ 6.7e-9 m³/(s·Pa)
//! (ISO 6358 from its nominal flow at 7 → 6 bar abs, b = 0.3), so from a 12 bar reservoir
//! into the strut it passes ≈ 10 g/s: 2 mm in ≈ 7 ms, and its own 20 ms switching time
//! (App. T) lets through ≈ 0.2 g ≈ 5 mm per shortest pulse — more than the deadband. The
//! defaults here therefore assume a flow restrictor that limits the fill and vent flow to
//! ≈ 3 g/s (assumed; a design item for the SIL and design issues), for which 2 mm takes
//! ≈ 25 ms (12 s/m; ≈ 11 s/m when the twin still carried the load on the inner cylinder,
//! which the default was set from). The valve is opened for a pulse proportional to the
//! error (`fill_s_per_m` 8 s/m, ≈ 2/3 of that: it under-corrects and iterates), then held shut for
//! `min_off_s` while the filtered stroke settles, then the error is evaluated again.
//! Decisions run at the levelling rate (10 Hz); the pulse itself is timed at tick (1 kHz)
//! resolution.
//!
//! Bumps: a 10 mm × 20 mm bump at 1.3 m/s lasts 15 ms; through the 1 s low-pass it moves the
//! filtered stroke by ≈ 0.08 mm, far inside the 2 mm deadband, and an error must persist
//! for `confirm_s` before any valve moves.
//!
//! Sign: stroke + compression. Stroke above target (sagging under load) → fill; below →
//! vent.
//!
//! What is levelled ([`LevellingMode`]): each unit its own stroke (`corner`, the SPEC §4.3
//! levelling), or the body (`body`): the vehicle fits the body's heave, pitch and roll to
//! the units' stroke errors by least squares ([`fit_body_plane`], any number of units at
//! any positions, at least three not in a line) and each unit levels the fitted plane at
//! its own position. Four wheels have one more degree of freedom than the plane: the warp
//! (FL and RR against FR and RL), which a twisted floor imposes. Levelling each corner to
//! its target on such a floor fills the two struts on the low diagonal and vents the two on
//! the high one until the strokes are equal — the body cannot twist, so it only moves load
//! onto one diagonal (the floor's twist becomes a wheel-load imbalance, the opposite of what
//! the suspension is for). The fit leaves the warp alone.

use crate::filter::LowPass;
use sdu_params::{Choice, Params};

/// What the levelling holds at its target (`control.levelling.mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Choice)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum LevellingMode {
    /// Each unit its own stroke (SPEC §4.3).
    #[default]
    Corner,
    /// The body's heave, pitch and roll, fitted to the units' strokes by least squares; a
    /// floor twist (what the plane does not explain) is left alone.
    Body,
}

/// The body plane through the units' stroke errors: `e ≈ z + p·x + r·y` fitted by least
/// squares to the units whose `valid` is set (heave `z`, and the pitch and roll slopes `p`,
/// `r` \[m/m\]), unit `i` at (`x_m[i]`, `y_m[i]`) in the body frame (x forward, y left). The
/// plane at each unit's position is written to `fitted_m` (every unit, valid or not).
/// Returns false, writing nothing, when fewer than three valid units are given or they lie
/// in a line (the plane is not determined). The slices must have the same length (any
/// number of units); a shorter one limits the units taken.
pub fn fit_body_plane(
    x_m: &[f64],
    y_m: &[f64],
    e_m: &[f64],
    valid: &[bool],
    fitted_m: &mut [f64],
) -> bool {
    let units = || {
        x_m.iter()
            .zip(y_m)
            .zip(e_m)
            .zip(valid)
            .filter(|(_, v)| **v)
            .map(|(((x, y), e), _)| (*x, *y, *e))
    };
    if units().count() < 3 {
        return false;
    }
    // Centred coordinates: the normal equations of the slopes decouple from the heave.
    let n = units().count() as f64;
    let (mx, my, me) = units().fold((0.0, 0.0, 0.0), |(a, b, c), (x, y, e)| {
        (a + x / n, b + y / n, c + e / n)
    });
    let (mut sxx, mut sxy, mut syy, mut sxe, mut sye) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (x, y, e) in units() {
        let (dx, dy, de) = (x - mx, y - my, e - me);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
        sxe += dx * de;
        sye += dy * de;
    }
    let det = sxx * syy - sxy * sxy;
    // In a line: the 2×2 moment matrix is singular (relative to its own size).
    // (Written so that a NaN moment, a NaN position of a valid unit, refuses too.)
    let tolerance = 1e-12 * (sxx + syy) * (sxx + syy);
    if det.is_nan() || det <= tolerance || tolerance.is_nan() {
        return false;
    }
    let p = (syy * sxe - sxy * sye) / det;
    let r = (sxx * sye - sxy * sxe) / det;
    for ((f, x), y) in fitted_m.iter_mut().zip(x_m).zip(y_m) {
        *f = me + p * (x - mx) + r * (y - my);
    }
    true
}

/// Levelling parameters (configuration keys `control.levelling.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LevellingParams {
    /// Target stroke (ride height) \[m\]: 0.025, mid travel (`strut.oleo.static_stroke_m`,
    /// assumed). Range 0–0.05.
    #[param(default = crate::plant_values::PlantValues::THESIS.static_stroke_m, skip)]
    pub target_stroke_m: f64,
    /// Stroke low-pass time constant of the levelling.
    #[param(
        default = 1.0,
        unit = "s",
        range = "[0, 100]",
        source = "assumed: a twentieth of the body mode"
    )]
    pub filter_tau_s: f64,
    /// Deadband half-width: start correcting beyond it.
    #[param(
        default = 0.002,
        unit = "m",
        range = "[0, 0.05]",
        source = "assumed: 4 % of the travel"
    )]
    pub deadband_m: f64,
    /// Settle band half-width: stop correcting inside it (<= deadband_m).
    #[param(
        default = 0.0012,
        unit = "m",
        range = "[0, 0.05]",
        source = "assumed: hysteresis"
    )]
    pub settle_band_m: f64,
    /// Time the error must stay beyond the deadband before a correction.
    #[param(default = 1.0, unit = "s", range = "[0, 600]", source = "assumed")]
    pub confirm_s: f64,
    /// Fill pulse length per metre of error.
    #[param(
        default = 8.0,
        unit = "s/m",
        range = "[0, 10000]",
        source = "assumed: 75 % of ≈ 11 s/m at a 3 g/s restrictor"
    )]
    pub fill_s_per_m: f64,
    /// Vent pulse length per metre of error.
    #[param(
        default = 8.0,
        unit = "s/m",
        range = "[0, 10000]",
        source = "assumed: as fill"
    )]
    pub vent_s_per_m: f64,
    /// Minimum valve on time (<= max_on_s).
    #[param(
        default = 0.025,
        unit = "s",
        range = "[0, 60]",
        source = "assumed: above the 20 ms switching-on time (thesis App. T)"
    )]
    pub min_on_s: f64,
    /// Maximum single valve pulse.
    #[param(default = 0.3, unit = "s", range = "[0, 60]", source = "assumed")]
    pub max_on_s: f64,
    /// Minimum valve off time between pulses.
    #[param(
        default = 3.0,
        unit = "s",
        range = "[0, 600]",
        source = "assumed: 3 filter time constants"
    )]
    pub min_off_s: f64,
    /// A correction not settled after this long is a LevellingTimeout.
    #[param(default = 30.0, unit = "s", range = "[0.1, 3600]", source = "assumed")]
    pub timeout_s: f64,
    /// What is levelled: each unit's own stroke (corner), or the body's heave, pitch and roll
    /// fitted to all of them by least squares, a floor twist left alone (body).
    #[param(
        default = LevellingMode::Corner,
        choice,
        source = "SPEC §4.3 (corner); body: issue 23, a floor twist left alone"
    )]
    pub mode: LevellingMode,
}

/// Valve commands.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ValveCommand {
    /// Fill valve open.
    pub fill: bool,
    /// Vent valve open.
    pub vent: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    /// Within the deadband, or confirming an error seen at the decisions since
    /// `confirm_s` ago (`None`: no error seen).
    Idle { confirm_s: Option<f64> },
    /// A valve is open for `remaining_s` more.
    Pulse { fill: bool, remaining_s: f64 },
    /// Both valves shut for `remaining_s` more; then re-evaluate.
    Wait { remaining_s: f64 },
    /// Waiting for the next levelling decision.
    Evaluate,
}

/// Levelling controller state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Levelling {
    /// Parameters.
    pub params: LevellingParams,
    filter: LowPass,
    phase: Phase,
    correcting: bool,
    correcting_s: f64,
    timed_out: bool,
    pulses: u32,
}

impl Levelling {
    /// A levelling controller at rest.
    pub const fn new(params: LevellingParams) -> Self {
        Self {
            params,
            filter: LowPass::new(params.filter_tau_s),
            phase: Phase::Idle { confirm_s: None },
            correcting: false,
            correcting_s: 0.0,
            timed_out: false,
            pulses: 0,
        }
    }

    /// One tick. `stroke_m`/`valid`: the conditioned stroke; `enabled`: levelling allowed
    /// (no fault forbids it); `decide`: this is a levelling-rate tick; `dt_s`: tick length;
    /// `decide_dt_s`: time since the previous levelling decision; `error_m`: the error to
    /// level, when the vehicle gives one (the body plane at this unit, [`fit_body_plane`]),
    /// else (`None`) this unit's filtered stroke minus its target.
    #[allow(clippy::too_many_arguments)] // one tick's inputs, each a different signal
    pub fn update(
        &mut self,
        stroke_m: f64,
        valid: bool,
        enabled: bool,
        decide: bool,
        dt_s: f64,
        decide_dt_s: f64,
        error_m: Option<f64>,
    ) -> ValveCommand {
        let p = self.params;
        if valid {
            self.filter.update(stroke_m, dt_s);
        }
        if !enabled || !valid || self.timed_out || !self.filter.is_primed() {
            self.phase = Phase::Idle { confirm_s: None };
            self.correcting = false;
            self.correcting_s = 0.0;
            return ValveCommand::default();
        }
        if self.correcting {
            self.correcting_s += dt_s;
            if self.correcting_s > p.timeout_s {
                self.timed_out = true;
                self.correcting = false;
                self.phase = Phase::Idle { confirm_s: None };
                return ValveCommand::default();
            }
        }
        // Tick-resolution valve timing.
        match self.phase {
            Phase::Pulse { fill, remaining_s } => {
                let r = remaining_s - dt_s;
                if r > 1e-12 {
                    self.phase = Phase::Pulse {
                        fill,
                        remaining_s: r,
                    };
                    return ValveCommand { fill, vent: !fill };
                }
                self.phase = Phase::Wait {
                    remaining_s: p.min_off_s,
                };
                return ValveCommand::default();
            }
            Phase::Wait { remaining_s } => {
                let r = remaining_s - dt_s;
                self.phase = if r > 1e-12 {
                    Phase::Wait { remaining_s: r }
                } else {
                    Phase::Evaluate
                };
                return ValveCommand::default();
            }
            Phase::Idle { .. } | Phase::Evaluate => {}
        }
        if !decide {
            return ValveCommand::default();
        }
        let e = error_m.unwrap_or_else(|| self.error_m());
        if self.correcting {
            if e.abs() <= p.settle_band_m {
                self.correcting = false;
                self.correcting_s = 0.0;
                self.phase = Phase::Idle { confirm_s: None };
                return ValveCommand::default();
            }
            return self.start_pulse(e);
        }
        let confirm = match self.phase {
            Phase::Idle { confirm_s } => confirm_s,
            _ => None,
        };
        if e.abs() > p.deadband_m {
            // Counted from the first decision that saw the error, so the error has been
            // seen continuously for at least `confirm_s` when a correction starts.
            let c = confirm.map_or(0.0, |c| c + decide_dt_s);
            if c >= p.confirm_s - 1e-9 {
                self.correcting = true;
                self.correcting_s = 0.0;
                return self.start_pulse(e);
            }
            self.phase = Phase::Idle { confirm_s: Some(c) };
        } else {
            self.phase = Phase::Idle { confirm_s: None };
        }
        ValveCommand::default()
    }

    fn start_pulse(&mut self, e: f64) -> ValveCommand {
        let p = self.params;
        let fill = e > 0.0;
        let gain = if fill { p.fill_s_per_m } else { p.vent_s_per_m };
        let t = (gain * e.abs()).clamp(p.min_on_s, p.max_on_s.max(p.min_on_s));
        self.phase = Phase::Pulse {
            fill,
            remaining_s: t,
        };
        self.pulses = self.pulses.saturating_add(1);
        ValveCommand { fill, vent: !fill }
    }

    /// The filtered stroke \[m\].
    pub const fn filtered_stroke_m(&self) -> f64 {
        self.filter.value()
    }

    /// This unit's own error: the filtered stroke minus the target \[m\] (+ sagging).
    pub fn error_m(&self) -> f64 {
        self.filter.value() - self.params.target_stroke_m
    }

    /// True once the stroke filter has a value (the error means something).
    pub const fn primed(&self) -> bool {
        self.filter.is_primed()
    }

    /// True when a correction timed out (condition held until [`Levelling::reset`]).
    pub const fn timed_out(&self) -> bool {
        self.timed_out
    }

    /// True while a correction is in progress.
    pub const fn correcting(&self) -> bool {
        self.correcting
    }

    /// Valve pulses issued so far.
    pub const fn pulses(&self) -> u32 {
        self.pulses
    }

    /// Clear a timeout (fault reset).
    pub fn reset(&mut self) {
        self.timed_out = false;
        self.correcting = false;
        self.correcting_s = 0.0;
        self.phase = Phase::Idle { confirm_s: None };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tick length \[s\]: a binary fraction, so that sums of ticks are exact.
    const DT_S: f64 = 0.25;
    /// Target stroke \[m\]: 1/32, binary-exact like every length below, so that an error of
    /// exactly the deadband is representable.
    const TARGET_M: f64 = 0.031_25;
    /// Deadband \[m\]: 1/512.
    const DEADBAND_M: f64 = 0.001_953_125;

    /// Levelling with exact parameters: no filter lag (τ = 0 passes the stroke through), a
    /// pulse of 64 s/m × error between 0.25 and 1 s, 0.5 s off, 0.5 s confirmation, 30 s
    /// timeout.
    fn exact() -> Levelling {
        Levelling::new(LevellingParams {
            target_stroke_m: TARGET_M,
            filter_tau_s: 0.0,
            deadband_m: DEADBAND_M,
            settle_band_m: DEADBAND_M / 2.0,
            confirm_s: 0.5,
            fill_s_per_m: 64.0,
            vent_s_per_m: 64.0,
            min_on_s: 0.25,
            max_on_s: 1.0,
            min_off_s: 0.5,
            timeout_s: 30.0,
            mode: LevellingMode::Corner,
        })
    }

    /// One tick, a levelling decision every tick, stroke valid, levelling enabled.
    fn tick(l: &mut Levelling, stroke_m: f64) -> ValveCommand {
        l.update(stroke_m, true, true, true, DT_S, DT_S, None)
    }

    const SHUT: ValveCommand = ValveCommand {
        fill: false,
        vent: false,
    };
    const FILL: ValveCommand = ValveCommand {
        fill: true,
        vent: false,
    };

    #[test]
    fn an_error_of_exactly_the_deadband_is_inside_it() {
        // "Start correcting beyond it": |e| = deadband never opens a valve, on either side.
        for stroke in [TARGET_M + DEADBAND_M, TARGET_M - DEADBAND_M] {
            let mut l = exact();
            for k in 0..40 {
                assert_eq!(tick(&mut l, stroke), SHUT, "stroke {stroke}, tick {k}");
            }
            assert!(!l.correcting());
            assert_eq!(l.pulses(), 0);
        }
        // Twice the deadband (sagging): fill after the 0.5 s confirmation, i.e. at the
        // third decision (0, 0.25, 0.5 s).
        let mut l = exact();
        assert_eq!(tick(&mut l, TARGET_M + 2.0 * DEADBAND_M), SHUT);
        assert_eq!(tick(&mut l, TARGET_M + 2.0 * DEADBAND_M), SHUT);
        assert_eq!(tick(&mut l, TARGET_M + 2.0 * DEADBAND_M), FILL);
    }

    #[test]
    fn a_correction_reports_itself_and_counts_its_pulses() {
        let mut l = exact();
        let sag = TARGET_M + 4.0 * DEADBAND_M;
        // Confirmation: 2 ticks shut, then a 64 s/m × 4/512 m = 0.5 s pulse (2 ticks),
        // 0.5 s off (2 ticks), one tick to the next decision.
        let expect = [SHUT, SHUT, FILL, FILL, SHUT, SHUT, SHUT];
        for (k, want) in expect.iter().enumerate() {
            assert_eq!(tick(&mut l, sag), *want, "tick {k}");
            assert_eq!(l.correcting(), k >= 2, "tick {k}");
        }
        assert_eq!(l.pulses(), 1);
        // Still sagging at the decision: a second pulse, at once (no new confirmation).
        assert_eq!(tick(&mut l, sag), FILL);
        assert_eq!(l.pulses(), 2);
        // Levelled: the pulse and the off time run out, then the decision inside the settle
        // band ends the correction.
        let mut opened = 1;
        for _ in 0..4 {
            opened += usize::from(tick(&mut l, TARGET_M).fill);
        }
        assert_eq!(opened, 2, "the second pulse is 0.5 s too");
        assert!(l.correcting());
        assert_eq!(tick(&mut l, TARGET_M), SHUT);
        assert!(!l.correcting(), "settled");
        assert_eq!(l.pulses(), 2);
    }

    #[test]
    fn a_correction_times_out_once_it_has_lasted_longer_than_the_timeout() {
        let mut l = Levelling::new(LevellingParams {
            confirm_s: 0.0,
            timeout_s: 1.0,
            ..exact().params
        });
        // The strut does not respond (empty reservoir). The correction starts at tick 0;
        // after tick k it has lasted k·0.25 s: at tick 4 exactly the 1 s timeout, not
        // beyond it.
        let sag = TARGET_M + 4.0 * DEADBAND_M;
        assert_eq!(tick(&mut l, sag), FILL);
        for k in 1..=4 {
            tick(&mut l, sag);
            assert!(!l.timed_out(), "tick {k}: {} s", k as f64 * DT_S);
        }
        assert_eq!(tick(&mut l, sag), SHUT);
        assert!(l.timed_out(), "1.25 s > 1 s");
        assert!(!l.correcting());
        // The timeout holds the valves shut by itself (enabled, valid stroke, still
        // sagging) until a reset.
        for k in 0..40 {
            assert_eq!(tick(&mut l, sag), SHUT, "tick {k} after the timeout");
            assert!(l.timed_out());
        }
        l.reset();
        assert!(!l.timed_out());
        assert_eq!(tick(&mut l, sag), FILL, "corrects again after the reset");
    }

    #[test]
    fn disabled_levelling_shuts_the_valves_and_abandons_the_correction() {
        let mut l = Levelling::new(LevellingParams {
            confirm_s: 0.0,
            ..exact().params
        });
        let sag = TARGET_M + 4.0 * DEADBAND_M;
        assert_eq!(tick(&mut l, sag), FILL);
        assert!(l.correcting());
        // Disabled (a fault forbids levelling) with the stroke valid and still sagging.
        for k in 0..40 {
            assert_eq!(
                l.update(sag, true, false, true, DT_S, DT_S, None),
                SHUT,
                "tick {k}"
            );
            assert!(!l.correcting(), "tick {k}");
        }
        // Enabled again: a new correction starts from scratch.
        assert_eq!(tick(&mut l, sag), FILL);
        assert_eq!(l.pulses(), 2);
    }

    #[test]
    fn an_invalid_stroke_shuts_the_valves_whatever_the_filter_last_saw() {
        let mut l = Levelling::new(LevellingParams {
            confirm_s: 0.0,
            ..exact().params
        });
        let sag = TARGET_M + 4.0 * DEADBAND_M;
        assert_eq!(tick(&mut l, sag), FILL);
        // The pot fails: the filter keeps the sagging value, but nothing is done with it.
        for k in 0..40 {
            assert_eq!(
                l.update(sag, false, true, true, DT_S, DT_S, None),
                SHUT,
                "tick {k}"
            );
            assert!(!l.correcting(), "tick {k}");
        }
        assert_eq!(l.filtered_stroke_m(), sag, "the last valid stroke");
        assert_eq!(l.pulses(), 1);
    }

    /// The thesis vehicle's unit positions (wheelbase 1.2 m, track 0.8 m), FL, FR, RL, RR.
    const X_M: [f64; 4] = [0.6, 0.6, -0.6, -0.6];
    const Y_M: [f64; 4] = [0.4, -0.4, 0.4, -0.4];

    #[test]
    fn the_fit_reproduces_a_plane_and_leaves_a_pure_warp_alone() {
        let (z, p, r) = (0.004, -0.01, 0.02);
        let plane: [f64; 4] = core::array::from_fn(|i| z + p * X_M[i] + r * Y_M[i]);
        let warp = [0.003, -0.003, -0.003, 0.003]; // FL, RR against FR, RL
        let e: [f64; 4] = core::array::from_fn(|i| plane[i] + warp[i]);
        let mut fitted = [f64::NAN; 4];
        assert!(fit_body_plane(&X_M, &Y_M, &e, &[true; 4], &mut fitted));
        for i in 0..4 {
            assert!((fitted[i] - plane[i]).abs() < 1e-15, "{i}: {fitted:?}");
        }
        // A pure warp (a floor twist) fits to the flat plane: nothing to level.
        assert!(fit_body_plane(&X_M, &Y_M, &warp, &[true; 4], &mut fitted));
        assert!(fitted.iter().all(|f| f.abs() < 1e-15), "{fitted:?}");
    }

    #[test]
    fn three_valid_units_determine_the_plane_and_the_fourth_gets_its_value() {
        let (z, p, r) = (-0.002, 0.005, 0.0);
        let plane: [f64; 4] = core::array::from_fn(|i| z + p * X_M[i] + r * Y_M[i]);
        let mut e = plane;
        e[3] = f64::NAN; // RR unreadable
        let mut fitted = [0.0; 4];
        assert!(fit_body_plane(
            &X_M,
            &Y_M,
            &e,
            &[true, true, true, false],
            &mut fitted
        ));
        assert!((fitted[3] - plane[3]).abs() < 1e-15, "{fitted:?}");
        // Two valid units do not determine a plane: nothing written.
        let mut untouched = [7.0; 4];
        assert!(!fit_body_plane(
            &X_M,
            &Y_M,
            &e,
            &[true, false, true, false],
            &mut untouched
        ));
        assert_eq!(untouched, [7.0; 4]);
    }

    #[test]
    fn units_in_a_line_are_refused_and_six_units_fit_like_four() {
        // Three units along the left track: the roll is not determined.
        let mut f = [0.0; 3];
        assert!(!fit_body_plane(
            &[0.6, 0.0, -0.6],
            &[0.4; 3],
            &[0.0, 0.001, 0.002],
            &[true; 3],
            &mut f
        ));
        // Six units (a long vehicle: three axles): the least-squares plane of a plane with
        // a warp of zero mean along each axle and track is the plane itself.
        let x = [1.0, 1.0, 0.0, 0.0, -1.0, -1.0];
        let y = [0.4, -0.4, 0.4, -0.4, 0.4, -0.4];
        let (z, p, r) = (0.001, 0.002, -0.003);
        let noise = [0.0005, -0.0005, -0.001, 0.001, 0.0005, -0.0005];
        let e: [f64; 6] = core::array::from_fn(|i| z + p * x[i] + r * y[i] + noise[i]);
        let mut fitted = [0.0; 6];
        assert!(fit_body_plane(&x, &y, &e, &[true; 6], &mut fitted));
        for i in 0..6 {
            let want = z + p * x[i] + r * y[i];
            assert!(
                (fitted[i] - want).abs() < 1e-15,
                "{i}: {} vs {want}",
                fitted[i]
            );
        }
    }
}
