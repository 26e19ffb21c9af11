//! Signal conditioning: pot volts → stroke and stroke rate (eq. 7.2, SPEC §4.5 plausibility),
//! accelerometer volts → high-passed body acceleration, jerk and a band-limited body
//! velocity (eq. 3.17 remark), hall edges → wheel speed.

use crate::filter::{Derivative, HighPass, LeakyIntegrator};
use sdu_params::Params;

/// Stroke potentiometer LP-50FP and its plausibility checks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PotParams {
    /// The controller's pot calibration: stroke per volt (the sensor as it is: pot.*).
    #[param(
        default = 0.005,
        unit = "m/V",
        range = "[1e-06, 1]",
        source = "thesis eq. 7.2: d[mm] = 5·V (LP-50FP, 50 mm over 10 V)"
    )]
    pub stroke_per_volt_m_per_v: f64,
    /// Stroke-pot voltage at zero stroke (fully extended).
    #[param(
        default = 0.0,
        unit = "V",
        range = "[0, 10]",
        source = "assumed: compression raises the voltage"
    )]
    pub zero_stroke_v: f64,
    /// Below this the pot wiper or supply is open (wire break); <= short_above_v.
    #[param(default = 0.25, unit = "V", range = "[0, 24]", source = "SPEC §4.5")]
    pub open_below_v: f64,
    /// Above this the pot is shorted to the supply; >= open_below_v.
    #[param(default = 9.75, unit = "V", range = "[0, 24]", source = "SPEC §4.5")]
    pub short_above_v: f64,
    /// Consecutive out-of-window samples before PotOpen / PotShort.
    #[param(
        default = 5,
        unit = "-",
        range = "[1, 65535]",
        source = "assumed: rejects single-sample glitches"
    )]
    pub window_samples: u16,
    /// Fastest plausible stroke rate (jump check).
    #[param(
        default = 5.0,
        unit = "m/s",
        range = "[0.01, 100]",
        source = "assumed: 3x the peak stroke rate of the thesis bump"
    )]
    pub max_stroke_rate_m_s: f64,
    /// Noise allowance of the jump check.
    #[param(
        default = 0.0005,
        unit = "m",
        range = "[0, 1]",
        source = "assumed: 1 % linearity of 50 mm (thesis App. S)"
    )]
    pub jump_noise_m: f64,
    /// Consecutive rejected jumps before PotImplausible.
    #[param(default = 5, unit = "-", range = "[1, 65535]", source = "assumed")]
    pub implausible_samples: u16,
    /// Time constant of the stroke-rate derivative filter.
    #[param(
        default = 0.003,
        unit = "s",
        range = "[0, 1]",
        source = "assumed: above the 22 Hz wheel-hop mode"
    )]
    pub rate_filter_tau_s: f64,
}

impl PotParams {
    /// Stroke \[m\] for a pot voltage (eq. 7.2).
    pub fn stroke_m(&self, volts: f64) -> f64 {
        (volts - self.zero_stroke_v) * self.stroke_per_volt_m_per_v
    }
}

/// Plausibility conditions of the pot, as present this sample (debounced).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PotStatus {
    /// Below the window (wire break) or unreadable (`NaN`).
    pub open: bool,
    /// Above the window (short to supply).
    pub short: bool,
    /// Jumps faster than the strut can move.
    pub implausible: bool,
}

impl PotStatus {
    /// True when any condition is present.
    pub const fn any(&self) -> bool {
        self.open || self.short || self.implausible
    }
}

/// Conditioned stroke.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrokeEstimate {
    /// Stroke \[m\], + compression, 0 = fully extended (last valid value while rejected).
    pub stroke_m: f64,
    /// Filtered stroke rate \[m/s\], + compressing.
    pub stroke_rate_m_s: f64,
    /// True when this sample was accepted and no condition is present.
    pub valid: bool,
}

/// Pot conditioning state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PotConditioner {
    /// Parameters.
    pub params: PotParams,
    rate: Derivative,
    last_good_m: f64,
    primed: bool,
    low_count: u16,
    high_count: u16,
    jump_count: u16,
    status: PotStatus,
    estimate: StrokeEstimate,
}

impl PotConditioner {
    /// A conditioner with no sample yet.
    pub const fn new(params: PotParams) -> Self {
        Self {
            params,
            rate: Derivative::new(params.rate_filter_tau_s),
            last_good_m: 0.0,
            primed: false,
            low_count: 0,
            high_count: 0,
            jump_count: 0,
            status: PotStatus {
                open: false,
                short: false,
                implausible: false,
            },
            estimate: StrokeEstimate {
                stroke_m: 0.0,
                stroke_rate_m_s: 0.0,
                valid: false,
            },
        }
    }

    /// Condition one sample taken `dt_s` after the previous one.
    pub fn update(&mut self, volts: f64, dt_s: f64) -> StrokeEstimate {
        let p = &self.params;
        let low = volts.is_nan() || volts < p.open_below_v; // NaN counts as open
        let high = volts > p.short_above_v;
        self.low_count = if low {
            self.low_count.saturating_add(1)
        } else {
            0
        };
        self.high_count = if high {
            self.high_count.saturating_add(1)
        } else {
            0
        };
        self.status.open = self.low_count >= p.window_samples;
        self.status.short = self.high_count >= p.window_samples;
        let mut accepted = false;
        if !low && !high {
            let s = p.stroke_m(volts);
            let max_jump = p.max_stroke_rate_m_s * dt_s.max(0.0) + p.jump_noise_m;
            if self.primed && (s - self.last_good_m).abs() > max_jump {
                self.jump_count = self.jump_count.saturating_add(1);
                self.rate.hold(self.last_good_m);
                if self.jump_count >= p.implausible_samples {
                    // Declare the condition for this sample and re-base on the new reading,
                    // so that the condition clears once the readings are consistent again
                    // (the fault latch keeps the record until a reset).
                    self.status.implausible = true;
                    self.jump_count = 0;
                    self.last_good_m = s;
                    self.rate.hold(s);
                    self.estimate = StrokeEstimate {
                        stroke_m: s,
                        stroke_rate_m_s: self.rate.value(),
                        valid: false,
                    };
                    return self.estimate;
                }
            } else {
                self.jump_count = 0;
                self.last_good_m = s;
                if self.primed {
                    self.rate.update(s, dt_s);
                } else {
                    self.rate.hold(s);
                }
                self.primed = true;
                accepted = true;
            }
        } else {
            self.rate.hold(self.last_good_m);
        }
        self.status.implausible = false;
        self.estimate = StrokeEstimate {
            stroke_m: self.last_good_m,
            stroke_rate_m_s: self.rate.value(),
            valid: accepted && self.primed && !self.status.any(),
        };
        self.estimate
    }

    /// The conditions present after the last sample.
    pub const fn status(&self) -> PotStatus {
        self.status
    }

    /// The last estimate.
    pub const fn estimate(&self) -> StrokeEstimate {
        self.estimate
    }
}

/// Body vertical accelerometer (optional, SPEC §4.1) and the filters of eq. 3.17.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AccelParams {
    /// Accelerometer output at 0 m/s².
    #[param(
        default = 5.0,
        unit = "V",
        range = "[0, 24]",
        source = "assumed: ±5 g sensor centred in 0-10 V"
    )]
    pub zero_v: f64,
    /// Accelerometer sensitivity.
    #[param(
        default = 0.1019367991845056,
        unit = "V/(m/s²)",
        range = "[1e-06, 100]",
        source = "assumed: ±5 g over ±5 V = 5/(5·9.81); a ±2 g part saturates on the thesis bump (docs/sil.md)"
    )]
    pub sensitivity_v_per_m_s2: f64,
    /// Accelerometer plausibility window, low edge.
    #[param(
        default = 0.25,
        unit = "V",
        range = "[0, 24]",
        source = "assumed, as the pot (SPEC §4.5)"
    )]
    pub window_low_v: f64,
    /// Accelerometer plausibility window, high edge.
    #[param(
        default = 9.75,
        unit = "V",
        range = "[0, 24]",
        source = "assumed, as the pot (SPEC §4.5)"
    )]
    pub window_high_v: f64,
    /// Consecutive out-of-window samples before AccelOutOfRange.
    #[param(default = 5, unit = "-", range = "[1, 65535]", source = "assumed")]
    pub window_samples: u16,
    /// High-pass time constant removing gravity and offset drift.
    #[param(
        default = 0.32,
        unit = "s",
        range = "[0.001, 100]",
        source = "assumed: 0.5 Hz (Rao et al. via thesis §3.2.5)"
    )]
    pub high_pass_tau_s: f64,
    /// Roll-off of the jerk derivative.
    #[param(
        default = 0.005,
        unit = "s",
        range = "[0, 1]",
        source = "assumed: ≈ 32 Hz"
    )]
    pub jerk_tau_s: f64,
    /// Forgetting time of the body-velocity leaky integrator.
    #[param(
        default = 0.5,
        unit = "s",
        range = "[0.001, 100]",
        source = "assumed: 0.32 Hz, under the body mode"
    )]
    pub velocity_tau_s: f64,
}

/// Body motion estimated from the accelerometer (z up).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyMotion {
    /// High-passed body vertical acceleration z̈_s \[m/s²\].
    pub accel_m_s2: f64,
    /// Body jerk z⃛_s \[m/s³\], derivative of the high-passed acceleration.
    pub jerk_m_s3: f64,
    /// Band-limited body vertical velocity ż_s \[m/s\] (leaky integral of `accel_m_s2`).
    pub velocity_m_s: f64,
}

/// Accelerometer conditioning state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelConditioner {
    /// Parameters.
    pub params: AccelParams,
    hp: HighPass,
    jerk: Derivative,
    vel: LeakyIntegrator,
    bad_count: u16,
    out_of_range: bool,
}

impl AccelConditioner {
    /// A conditioner with no sample yet.
    pub const fn new(params: AccelParams) -> Self {
        Self {
            params,
            hp: HighPass::new(params.high_pass_tau_s),
            jerk: Derivative::new(params.jerk_tau_s),
            vel: LeakyIntegrator::new(params.velocity_tau_s),
            bad_count: 0,
            out_of_range: false,
        }
    }

    /// Condition one sample; `None` (not fitted) or a rejected sample gives `None`.
    pub fn update(&mut self, volts: Option<f64>, dt_s: f64) -> Option<BodyMotion> {
        let v = volts?;
        let p = &self.params;
        let ok = v >= p.window_low_v && v <= p.window_high_v;
        self.bad_count = if ok {
            0
        } else {
            self.bad_count.saturating_add(1)
        };
        self.out_of_range = self.bad_count >= p.window_samples;
        if !ok || self.out_of_range {
            return None;
        }
        let a = (v - p.zero_v) / p.sensitivity_v_per_m_s2;
        let a_hp = self.hp.update(a, dt_s);
        let jerk = self.jerk.update(a_hp, dt_s);
        let vel = self.vel.update(a_hp, dt_s);
        Some(BodyMotion {
            accel_m_s2: a_hp,
            jerk_m_s3: jerk,
            velocity_m_s: vel,
        })
    }

    /// True when the sensor has been outside its window for `window_samples` samples.
    pub const fn out_of_range(&self) -> bool {
        self.out_of_range
    }
}

/// Hall pulses → wheel speed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HallParams {
    /// Hall edges per motor revolution.
    #[param(
        default = 24.0,
        integer,
        unit = "-",
        range = "[1, 10000]",
        source = "assumed: 4 pole pairs x 6 edges (pole count not in thesis App. Q)"
    )]
    pub edges_per_motor_rev: f64,
    /// Gearbox ratio motor:wheel \[-\]: 20. Thesis App. R (1:20 worm gearbox).
    #[param(skip, default = crate::plant_values::PlantValues::THESIS.gear_ratio)]
    pub gear_ratio: f64,
    /// Hall speed window in drive periods (at most 8).
    #[param(
        default = 5,
        unit = "-",
        range = "[1, 8]",
        source = "assumed: 50 ms at 100 Hz"
    )]
    pub window_periods: usize,
}

/// Largest hall window \[drive periods\].
pub const HALL_WINDOW_MAX: usize = 8;

/// Wheel speed from a hall edge counter over a sliding window of drive periods.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSpeedEstimator {
    /// Parameters.
    pub params: HallParams,
    counts: [i32; HALL_WINDOW_MAX + 1],
    periods_s: [f64; HALL_WINDOW_MAX + 1],
    head: usize,
    filled: usize,
    speed_rad_s: f64,
}

impl WheelSpeedEstimator {
    /// An estimator with no sample yet (speed 0).
    pub const fn new(params: HallParams) -> Self {
        Self {
            params,
            counts: [0; HALL_WINDOW_MAX + 1],
            periods_s: [0.0; HALL_WINDOW_MAX + 1],
            head: 0,
            filled: 0,
            speed_rad_s: 0.0,
        }
    }

    /// Take the counter value at a drive tick, `dt_s` after the previous drive tick; returns
    /// the wheel speed \[rad/s\] (+ = the motor's forward direction).
    pub fn update(&mut self, count: i32, dt_s: f64) -> f64 {
        let n = self.params.window_periods.clamp(1, HALL_WINDOW_MAX);
        let len = HALL_WINDOW_MAX + 1;
        self.head = (self.head + 1) % len;
        self.counts[self.head] = count;
        self.periods_s[self.head] = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        if self.filled < len {
            self.filled += 1;
        }
        let span = n.min(self.filled - 1);
        if span == 0 {
            self.speed_rad_s = 0.0;
            return 0.0;
        }
        let old = (self.head + len - span) % len;
        let edges = count.wrapping_sub(self.counts[old]) as f64;
        let mut t = 0.0;
        for k in 0..span {
            t += self.periods_s[(self.head + len - k) % len];
        }
        let per_rad = self.params.edges_per_motor_rev * self.params.gear_ratio
            / (2.0 * core::f64::consts::PI);
        self.speed_rad_s = if t > 0.0 && per_rad > 0.0 {
            edges / per_rad / t
        } else {
            0.0
        };
        self.speed_rad_s
    }

    /// The last speed \[rad/s\].
    pub const fn speed_rad_s(&self) -> f64 {
        self.speed_rad_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1e-3;

    #[test]
    fn eq_7_2_five_millimetres_per_volt() {
        let p = PotParams::THESIS;
        assert!((p.stroke_m(5.0) - 0.025).abs() < 1e-15);
        assert!((p.stroke_m(10.0) - 0.050).abs() < 1e-15);
        let mut c = PotConditioner::new(p);
        let e = c.update(2.0, DT);
        assert!(e.valid && (e.stroke_m - 0.010).abs() < 1e-15);
    }

    #[test]
    fn window_edges_and_debounce() {
        let p = PotParams::THESIS;
        let mut c = PotConditioner::new(p);
        assert!(c.update(0.25, DT).valid, "0.25 V is inside the window");
        let mut c = PotConditioner::new(p);
        assert!(c.update(9.75, DT).valid, "9.75 V is inside the window");
        let mut c = PotConditioner::new(p);
        c.update(5.0, DT);
        for k in 1..=5 {
            let e = c.update(0.2, DT);
            assert!(!e.valid);
            assert_eq!(c.status().open, k >= 5, "debounce at sample {k}");
            assert!((e.stroke_m - 0.025).abs() < 1e-15, "last good stroke held");
        }
        let mut c = PotConditioner::new(p);
        c.update(9.7, DT);
        for _ in 0..5 {
            c.update(9.8, DT);
        }
        assert!(c.status().short && !c.status().open);
        let mut c = PotConditioner::new(p);
        for _ in 0..5 {
            c.update(f64::NAN, DT);
        }
        assert!(c.status().open, "NaN reads as a wire break");
    }

    #[test]
    fn stroke_rate_follows_a_ramp() {
        let mut c = PotConditioner::new(PotParams::THESIS);
        // 0.1 m/s = 20 V/s compression.
        let mut e = StrokeEstimate::default();
        for k in 0..200 {
            e = c.update(3.0 + 20.0 * DT * k as f64, DT);
        }
        assert!(
            (e.stroke_rate_m_s - 0.1).abs() < 1e-9,
            "{}",
            e.stroke_rate_m_s
        );
    }

    #[test]
    fn a_single_spike_is_rejected_a_sustained_jump_is_implausible() {
        let mut c = PotConditioner::new(PotParams::THESIS);
        for _ in 0..10 {
            c.update(5.0, DT);
        }
        // 1 V = 5 mm in 1 ms = 5 m/s + noise: rejected.
        let e = c.update(6.2, DT);
        assert!(!e.valid && (e.stroke_m - 0.025).abs() < 1e-15);
        let e = c.update(5.0, DT);
        assert!(e.valid && !c.status().implausible);
        for _ in 0..4 {
            c.update(8.0, DT);
            assert!(!c.status().implausible);
        }
        c.update(8.0, DT);
        assert!(c.status().implausible, "fifth consecutive jump");
        // Re-based: consistent readings at the new level clear the condition.
        let e = c.update(8.0, DT);
        assert!(!c.status().implausible && e.valid && (e.stroke_m - 0.040).abs() < 1e-15);
    }

    #[test]
    fn accelerometer_removes_gravity_and_differentiates() {
        let p = AccelParams::THESIS;
        let mut a = AccelConditioner::new(p);
        let g_v = p.zero_v + 9.81 * p.sensitivity_v_per_m_s2;
        let mut m = BodyMotion::default();
        for _ in 0..10_000 {
            m = a.update(Some(g_v), DT).expect("in range");
        }
        assert!(m.accel_m_s2.abs() < 1e-6 && m.velocity_m_s.abs() < 1e-6);
        // A 1 m/s³ acceleration ramp: the high-passed ramp is τ_hp·(1 − e^{−t/τ_hp}), its
        // derivative e^{−t/τ_hp}, seen through the derivative's τ_d lag: ≈ e^{−(t−τ_d)/τ_hp}.
        for k in 1..=50 {
            m = a
                .update(
                    Some(g_v + 1.0 * DT * k as f64 * p.sensitivity_v_per_m_s2),
                    DT,
                )
                .expect("in range");
        }
        let expect = libm::exp(-(0.05 - p.jerk_tau_s) / p.high_pass_tau_s);
        assert!(
            (m.jerk_m_s3 - expect).abs() < 0.01,
            "{} vs {expect}",
            m.jerk_m_s3
        );
        assert!(a.update(None, DT).is_none());
        for _ in 0..5 {
            assert!(a.update(Some(0.1), DT).is_none());
        }
        assert!(a.out_of_range());
    }

    #[test]
    fn hall_speed_closed_form_and_wrap() {
        let p = HallParams::THESIS;
        let mut w = WheelSpeedEstimator::new(p);
        // 1.3 m/s on a 0.095 m wheel: ω = 13.684 rad/s → edges/s = ω·24·20/(2π).
        let omega = 1.3 / 0.095;
        let eps = omega * 24.0 * 20.0 / (2.0 * core::f64::consts::PI);
        let dt = 0.01;
        let mut count: i32 = i32::MAX - 100; // crosses the wrap
        let mut acc = 0.0;
        let mut s = 0.0;
        for _ in 0..20 {
            acc += eps * dt;
            let whole = libm::floor(acc) as i32;
            acc -= whole as f64;
            count = count.wrapping_add(whole);
            s = w.update(count, dt);
        }
        // Quantisation over 5 periods: at most one edge in 50 ms.
        let res = 2.0 * core::f64::consts::PI / (24.0 * 20.0) / 0.05;
        assert!((s - omega).abs() <= res + 1e-9, "{s} vs {omega}");
        // Reverse gives a negative speed.
        let mut w = WheelSpeedEstimator::new(p);
        let mut c = 0i32;
        for _ in 0..10 {
            c -= 10;
            s = w.update(c, dt);
        }
        let expect = -10.0 / dt / (24.0 * 20.0) * 2.0 * core::f64::consts::PI;
        assert!((s - expect).abs() < 1e-12);
    }
}
