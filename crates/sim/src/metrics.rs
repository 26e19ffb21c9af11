//! Metrics of one run (SPEC §3).
//!
//! **Where they come from.** Peaks, extrema, the RMS and the airborne time are accumulated
//! over the integration itself ([`StepMetrics`]), not over the output samples, so they do not
//! depend on `--sample-rate`: at the start of every piece between floor breakpoints (on the
//! new piece's branch, so a jump of the wheel acceleration at a bump edge counts), at the
//! middle and the end of every accepted step, and at the interior maxima located from the
//! dense output (where the parabola through the three values of a step puts a maximum above
//! the running one, the signals are evaluated there). The RMS is the integral
//! `sqrt(∫ a_body² dt / T)` by Simpson's rule on each step. The ISO 2631-1 Wk-weighted RMS
//! carries the analogue filter's state through the steps ([`crate::comfort::WkStepwise`]),
//! and the settling time is located on the steps ([`Settling`]): no metric reads the uniform
//! samples, so a run that needs only its metrics (a sweep) takes none, and no metric depends
//! on the sample rate (issue 12).
//!
//! Definitions (z up; body/wheel quantities are deviations from the static equilibrium on a
//! flat floor):
//! - `peak_body_displacement_m` = max |z_body(t)|; likewise wheel, velocity, acceleration.
//! - `isolation_*_pct` = (1 − peak_body / peak_wheel)·100 — the thesis' "reduction %"
//!   (§4.2.3, §4.6.3). Negative means amplification.
//! - `settling_time_s`: reference `z_ref` = the floor height after the feature (the body's
//!   final equilibrium); band = 2 % of max |z_body − z_ref|; the settling time is the last
//!   sample time at which |z_body − z_ref| exceeds the band, minus the time the feature
//!   starts. Absent for random or periodic floors. `settled` is false when the body is
//!   still outside the band at the last sample (the settling time is then a lower bound).
//! - `rms_body_acceleration_m_s2` = sqrt(∫ a_body² dt / T) over the whole run;
//!   `wk_rms_body_acceleration_m_s2` = sqrt(∫ a_w² dt / T) of the acceleration after the
//!   ISO 2631-1 Wk weighting ([`crate::comfort`]).
//! - `max_stroke_m` = max |s| (suspension travel used, either direction, from static);
//!   `max_compression_m` = max(s), `max_extension_m` = max(−s).
//! - 2-DOF: `min_contact_force_n`, `max_contact_force_n` (total, incl. static weight), their
//!   ratios to the static contact force, `contact_lost` (zero contact force at any evaluated
//!   instant, or a located contact-loss event) and `airborne_time_s` (the total length of the
//!   steps with zero contact force: lift-off and landing are located events, so the contact
//!   state does not change inside a step).
//! - Gas struts: `static_pressure_bar`, `max_pressure_bar`, `min_pressure_bar` of the
//!   load-carrying chamber, gauge; `max_gas_pressure_bar`, `min_gas_pressure_bar` of the gas.
//! - `cavitation` (oleo physical: rebound chamber at vapour pressure at any evaluated
//!   instant), `end_stop_contact`.
//! - Servo: peak motor torque, speed and current.
//! - Oleo physical (the actuated plant): final absolute stroke, gas mass at start and end,
//!   final reservoir pressure, whether the stepper alarm was raised, and whether the gas
//!   pressure exceeded the valves' 22 bar rating.

use crate::frame::Signals;
use serde::Serialize;

/// One metric of [`Metrics`]: its name (the JSON field and the sweep's column) and its
/// unit (SI, or the engineering unit the name ends in: `bar`, `rpm`, `pct`; `0/1` for a
/// flag, `-` for a ratio).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MetricName {
    /// The name, e.g. `max_stroke_m`.
    pub name: &'static str,
    /// The unit, e.g. `m`.
    pub unit: &'static str,
}

/// The number a metric field holds: a value as itself, a flag as 0 or 1, `None` as none.
trait MetricValue {
    fn number(&self) -> Option<f64>;
}
impl MetricValue for f64 {
    fn number(&self) -> Option<f64> {
        Some(*self)
    }
}
impl MetricValue for bool {
    fn number(&self) -> Option<f64> {
        Some(f64::from(u8::from(*self)))
    }
}
impl<T: MetricValue> MetricValue for Option<T> {
    fn number(&self) -> Option<f64> {
        self.as_ref().and_then(MetricValue::number)
    }
}

/// Declares [`Metrics`] once: each field with its doc, serde attributes, type and unit;
/// from that one list come the struct (its JSON, by serde), [`Metrics::NAMES`] (the
/// schema: name and unit, in declaration order) and [`Metrics::for_each`] (the values by
/// name, what a sweep writes) — a new metric is one line here.
macro_rules! metrics {
    ($($(#[$attr:meta])* $name:ident: $ty:ty => $unit:literal,)*) => {
        /// The metrics of a run. `None` fields are omitted from JSON.
        #[derive(Clone, Debug, Default, PartialEq, Serialize)]
        pub struct Metrics {
            $($(#[$attr])* pub $name: $ty,)*
        }

        impl Metrics {
            /// Every metric a run can report, with its unit, in declaration order (the
            /// order of the JSON fields): the schema a sweep's metric columns are drawn from.
            pub const NAMES: &'static [MetricName] = &[
                $(MetricName { name: stringify!($name), unit: $unit },)*
            ];

            /// Each metric that has a value, by name (the JSON field names, in declaration
            /// order), as a number (a flag as 0 or 1) — what a sweep writes per run, without
            /// building a JSON value. Absent metrics (`None`) are left out, as in JSON.
            pub fn for_each(&self, mut f: impl FnMut(&'static str, f64)) {
                $(if let Some(v) = MetricValue::number(&self.$name) {
                    f(stringify!($name), v);
                })*
            }
        }
    };
}

metrics! {
    /// max |z_body| \[m\].
    peak_body_displacement_m: f64 => "m",
    /// max |z_wheel| \[m\].
    peak_wheel_displacement_m: f64 => "m",
    /// max |v_body| [m/s].
    peak_body_velocity_m_s: f64 => "m/s",
    /// max |v_wheel| [m/s].
    peak_wheel_velocity_m_s: f64 => "m/s",
    /// max |a_body| [m/s²].
    peak_body_acceleration_m_s2: f64 => "m/s²",
    /// max |a_wheel| [m/s²].
    peak_wheel_acceleration_m_s2: f64 => "m/s²",
    /// Displacement isolation [%].
    isolation_displacement_pct: f64 => "%",
    /// Velocity isolation [%].
    isolation_velocity_pct: f64 => "%",
    /// Acceleration isolation [%].
    isolation_acceleration_pct: f64 => "%",
    /// 2 % settling time after the feature start \[s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    settling_time_s: Option<f64> => "s",
    /// Whether the body ended inside the 2 % band.
    #[serde(skip_serializing_if = "Option::is_none")]
    settled: Option<bool> => "0/1",
    /// RMS body acceleration [m/s²].
    rms_body_acceleration_m_s2: f64 => "m/s²",
    /// ISO 2631-1 Wk-weighted RMS body acceleration a_w [m/s²].
    wk_rms_body_acceleration_m_s2: f64 => "m/s²",
    /// max |stroke| \[m\].
    max_stroke_m: f64 => "m",
    /// max compression \[m\].
    max_compression_m: f64 => "m",
    /// max extension \[m\].
    max_extension_m: f64 => "m",
    /// Peak |strut force| (dynamic part) \[N\].
    peak_strut_force_n: f64 => "N",
    /// Minimum contact force \[N\] (2-DOF).
    #[serde(skip_serializing_if = "Option::is_none")]
    min_contact_force_n: Option<f64> => "N",
    /// Maximum contact force \[N\] (2-DOF).
    #[serde(skip_serializing_if = "Option::is_none")]
    max_contact_force_n: Option<f64> => "N",
    /// min / static contact force [-] (2-DOF).
    #[serde(skip_serializing_if = "Option::is_none")]
    min_contact_force_ratio: Option<f64> => "-",
    /// max / static contact force [-] (2-DOF).
    #[serde(skip_serializing_if = "Option::is_none")]
    max_contact_force_ratio: Option<f64> => "-",
    /// The wheel lost contact (2-DOF).
    #[serde(skip_serializing_if = "Option::is_none")]
    contact_lost: Option<bool> => "0/1",
    /// Time without contact \[s\] (2-DOF).
    #[serde(skip_serializing_if = "Option::is_none")]
    airborne_time_s: Option<f64> => "s",
    /// Static load-chamber pressure, gauge \[bar\].
    #[serde(skip_serializing_if = "Option::is_none")]
    static_pressure_bar: Option<f64> => "bar",
    /// Maximum load-chamber pressure, gauge \[bar\].
    #[serde(skip_serializing_if = "Option::is_none")]
    max_pressure_bar: Option<f64> => "bar",
    /// Minimum load-chamber pressure, gauge \[bar\].
    #[serde(skip_serializing_if = "Option::is_none")]
    min_pressure_bar: Option<f64> => "bar",
    /// Maximum gas pressure, gauge \[bar\].
    #[serde(skip_serializing_if = "Option::is_none")]
    max_gas_pressure_bar: Option<f64> => "bar",
    /// Minimum gas pressure, gauge \[bar\].
    #[serde(skip_serializing_if = "Option::is_none")]
    min_gas_pressure_bar: Option<f64> => "bar",
    /// Rebound chamber reached vapour pressure.
    cavitation: bool => "0/1",
    /// An end stop was hit.
    end_stop_contact: bool => "0/1",
    /// Absolute strut stroke at the end \[m\] (oleo physical: the ride height if at rest).
    #[serde(skip_serializing_if = "Option::is_none")]
    final_absolute_stroke_m: Option<f64> => "m",
    /// Gas mass at the start \[kg\] (oleo physical).
    #[serde(skip_serializing_if = "Option::is_none")]
    gas_mass_initial_kg: Option<f64> => "kg",
    /// Gas mass at the end \[kg\] (oleo physical).
    #[serde(skip_serializing_if = "Option::is_none")]
    gas_mass_final_kg: Option<f64> => "kg",
    /// Reservoir pressure at the end, gauge \[bar\] (oleo physical).
    #[serde(skip_serializing_if = "Option::is_none")]
    reservoir_pressure_final_bar: Option<f64> => "bar",
    /// The stepper driver raised its alarm (oleo physical).
    #[serde(skip_serializing_if = "Option::is_none")]
    stepper_alarm: Option<bool> => "0/1",
    /// The gas pressure exceeded the valves' medium-pressure rating (App. T, 22 bar).
    #[serde(skip_serializing_if = "Option::is_none")]
    gas_pressure_above_valve_rating: Option<bool> => "0/1",
    /// Peak |motor torque| [N·m] (servo).
    #[serde(skip_serializing_if = "Option::is_none")]
    peak_motor_torque_n_m: Option<f64> => "N·m",
    /// Peak |motor speed| \[rpm\] (servo).
    #[serde(skip_serializing_if = "Option::is_none")]
    peak_motor_speed_rpm: Option<f64> => "rpm",
    /// Peak |motor current| \[A\] (servo).
    #[serde(skip_serializing_if = "Option::is_none")]
    peak_motor_current_a: Option<f64> => "A",
}

/// Inputs to [`compute`] that are not in the samples.
#[derive(Clone, Copy, Debug)]
pub struct MetricContext {
    /// Body reference height for settling \[m\]; `None` for no settling metric.
    pub settle_reference_m: Option<f64>,
    /// Time the floor feature starts \[s\].
    pub feature_start_s: f64,
    /// 2-DOF frame.
    pub two_dof: bool,
    /// Static contact force \[N\].
    pub static_contact_n: f64,
    /// Static chamber pressure, gauge \[Pa\], for gas struts.
    pub static_pressure_gauge_pa: Option<f64>,
    /// A located contact-loss event happened (between samples).
    pub contact_loss_event: bool,
    /// Servo aux signals are present.
    pub servo: bool,
}

/// Number of quantities [`StepMetrics`] tracks the maximum of.
const NQ: usize = 18;

/// Index of each tracked quantity in [`quantities`] (each one a value whose maximum is kept;
/// minima are kept as maxima of the negated value).
mod q {
    pub const BODY: [usize; 3] = [0, 1, 2];
    pub const WHEEL: [usize; 3] = [3, 4, 5];
    pub const COMPRESSION: usize = 6;
    pub const EXTENSION: usize = 7;
    pub const STRUT_FORCE: usize = 8;
    pub const CONTACT_MAX: usize = 9;
    pub const CONTACT_MIN: usize = 10;
    pub const PRESSURE_MAX: usize = 11;
    pub const PRESSURE_MIN: usize = 12;
    pub const GAS_MAX: usize = 13;
    pub const GAS_MIN: usize = 14;
    pub const AUX: [usize; 3] = [15, 16, 17];
}

/// The tracked quantities of one instant (NaN where a signal is absent, e.g. no pressure).
fn quantities(s: &Signals) -> [f64; NQ] {
    [
        s.body[0].abs(),
        s.body[1].abs(),
        s.body[2].abs(),
        s.wheel[0].abs(),
        s.wheel[1].abs(),
        s.wheel[2].abs(),
        s.stroke[0],
        -s.stroke[0],
        s.strut_force_n.abs(),
        s.contact_force_n,
        -s.contact_force_n,
        s.pressure_gauge_pa,
        -s.pressure_gauge_pa,
        s.gas_pressure_gauge_pa,
        -s.gas_pressure_gauge_pa,
        s.aux[0].abs(),
        s.aux[1].abs(),
        s.aux[2].abs(),
    ]
}

/// Iterations of the successive parabolic interpolation that locates an interior maximum
/// inside a step (it converges superlinearly; assumed: 6 are ample from the first parabola
/// through the step's three values, which already has the vertex to a fraction of the step).
const REFINE_ITERATIONS: usize = 6;

/// Width (as a fraction of the step) below which the location of a maximum is not refined
/// further (assumed: far below what changes the value at the tolerances of a run).
const REFINE_THETA_TOL: f64 = 1e-9;

/// Vertex of the parabola through three points `(x, f)` (NaN when they are collinear).
fn parabola_vertex(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    let (p, q) = ((b.0 - a.0) * (b.1 - c.1), (b.0 - c.0) * (b.1 - a.1));
    let den = p - q;
    b.0 - 0.5 * ((b.0 - a.0) * p - (b.0 - c.0) * q) / den
}

/// One step kept by [`Settling`]: its start and length, the body displacement on it (the
/// quintic Hermite interpolant of the values and slopes at its start, middle and end) and the
/// largest |z − z_ref| on it. Opaque: the element of the buffer a sweep reuses from run to run.
#[derive(Clone, Copy, Debug)]
pub struct SettleStep {
    t0_s: f64,
    h_s: f64,
    /// Newton coefficients on the nodes [`HERMITE_NODES`].
    newton: [f64; 6],
    max_dev_m: f64,
}

/// The nodes of the step's Hermite interpolant in θ (each twice: value and slope).
const HERMITE_NODES: [f64; 6] = [0.0, 0.0, 0.5, 0.5, 1.0, 1.0];

impl SettleStep {
    /// The step of `h_s` from `t0_s` with z and v at its start, middle and end.
    fn new(t0_s: f64, h_s: f64, [z0, zm, z1]: [f64; 3], v_m_s: [f64; 3]) -> Self {
        let d = v_m_s.map(|v| v * h_s);
        // Generalised divided differences, column by column, in place; `newton` keeps their
        // tops.
        let mut col = [d[0], 2.0 * (zm - z0), d[1], 2.0 * (z1 - zm), d[2]];
        let mut newton = [z0; 6];
        newton[1] = col[0];
        for (k, t) in newton.iter_mut().enumerate().skip(2) {
            for i in 0..6 - k {
                col[i] = (col[i + 1] - col[i]) / (HERMITE_NODES[i + k] - HERMITE_NODES[i]);
            }
            *t = col[0];
        }
        Self {
            t0_s,
            h_s,
            newton,
            max_dev_m: 0.0,
        }
    }

    /// z(θ) on the step (θ ∈ [0, 1]; exact for a quintic).
    fn z_at(&self, theta: f64) -> f64 {
        let mut p = self.newton[5];
        for k in (0..5).rev() {
            p = p * (theta - HERMITE_NODES[k]) + self.newton[k];
        }
        p
    }
}

/// Sub-intervals of a step scanned for its largest deviation and for the last crossing of
/// the band (assumed: a step resolves the body's motion, whose deviation has at most a few
/// extrema on it; 16 points find them, then bisection refines the crossing).
const SETTLE_SCAN: usize = 16;

/// The settling time located on the integration steps, without samples (module docs). The
/// band (2 % of the run's peak) is known only at the end, so the steps that may hold the
/// last exceedance are kept: a step whose largest deviation is under 2 % of the running
/// peak never can (the peak only grows), and an earlier step whose deviation a later one
/// reaches is overtaken by it. What is left is a stack of steps with decreasing deviations,
/// in `scratch` (reused from run to run).
#[derive(Clone, Debug)]
pub struct Settling {
    z_ref_m: f64,
    peak_m: f64,
    stack: Vec<SettleStep>,
    end_s: f64,
    end_dev_m: f64,
}

impl Settling {
    /// Nothing seen yet; `stack` is reused (its contents are dropped).
    pub fn new(z_ref_m: f64, mut stack: Vec<SettleStep>) -> Self {
        stack.clear();
        Self {
            z_ref_m,
            peak_m: 0.0,
            stack,
            end_s: 0.0,
            end_dev_m: 0.0,
        }
    }

    /// Include a step of `h_s` from `t0_s` with the body displacement and velocity at its
    /// start, middle and end.
    pub fn step(&mut self, t0_s: f64, h_s: f64, z_m: [f64; 3], v_m_s: [f64; 3]) {
        let dev = |x: f64| (x - self.z_ref_m).abs();
        self.end_s = t0_s + h_s;
        self.end_dev_m = dev(z_m[2]);
        // A cheap bound first: a step whose nodes and slopes cannot reach 2 % of the peak
        // (|z − z_ref| ≤ the nodes' largest plus a quarter step at the fastest node speed,
        // doubled for the interpolant's bulge) changes nothing.
        let node_max = z_m.iter().map(|&z| dev(z)).fold(0.0, f64::max);
        let v_max = v_m_s.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if node_max + 0.5 * h_s * v_max <= 0.02 * self.peak_m {
            return;
        }
        let mut st = SettleStep::new(t0_s, h_s, z_m, v_m_s);
        st.max_dev_m = (0..=SETTLE_SCAN)
            .map(|i| dev(st.z_at(i as f64 / SETTLE_SCAN as f64)))
            .fold(0.0, f64::max);
        self.peak_m = self.peak_m.max(st.max_dev_m);
        if st.max_dev_m.is_nan() || st.max_dev_m <= 0.02 * self.peak_m {
            return;
        }
        while self
            .stack
            .last()
            .is_some_and(|l| l.max_dev_m <= st.max_dev_m)
        {
            self.stack.pop();
        }
        self.stack.push(st);
    }

    /// (settling time after `start_s`, settled) per the module definition.
    pub fn result(&self, start_s: f64) -> (f64, bool) {
        if self.peak_m == 0.0 {
            return (0.0, true);
        }
        let band = 0.02 * self.peak_m;
        let Some(st) = self.stack.iter().rev().find(|s| s.max_dev_m > band) else {
            return (0.0, true);
        };
        if self.end_dev_m > band && st.t0_s + st.h_s >= self.end_s {
            // Still outside at the end: a lower bound.
            return ((self.end_s - start_s).max(0.0), false);
        }
        let out = |theta: f64| (st.z_at(theta) - self.z_ref_m).abs() > band;
        // The last scanned point outside the band, then bisection to the crossing after it.
        let n = SETTLE_SCAN as f64;
        let last_out = (0..=SETTLE_SCAN).rev().find(|&i| out(i as f64 / n));
        let theta = match last_out {
            None => 0.0,
            Some(i) if i == SETTLE_SCAN => 1.0,
            Some(i) => {
                let (mut a, mut b) = (i as f64 / n, (i + 1) as f64 / n);
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if out(m) {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                0.5 * (a + b)
            }
        };
        ((st.t0_s + theta * st.h_s - start_s).max(0.0), true)
    }

    /// The stack's memory, for the next run.
    pub fn into_buffer(self) -> Vec<SettleStep> {
        self.stack
    }
}

/// Metrics accumulated over the integration (module docs): running maxima of the tracked
/// quantities, `∫ a_body² dt`, the integrated time and the airborne time. Fixed size; no
/// allocation.
#[derive(Clone, Debug)]
pub struct StepMetrics {
    max: [f64; NQ],
    a2_integral_m2_s3: f64,
    time_s: f64,
    airborne_s: f64,
    cavitation: bool,
    end_stop: bool,
    wk: crate::comfort::WkStepwise,
    settling: Option<Settling>,
}

impl Default for StepMetrics {
    fn default() -> Self {
        Self::new(None, Vec::new())
    }
}

impl StepMetrics {
    /// Nothing accumulated yet; the settling against `settle_reference_m` where the floor
    /// has one, its kept steps in `buffer` (reused: see [`Self::into_buffer`]).
    pub fn new(settle_reference_m: Option<f64>, buffer: Vec<SettleStep>) -> Self {
        Self {
            max: [f64::NEG_INFINITY; NQ],
            a2_integral_m2_s3: 0.0,
            time_s: 0.0,
            airborne_s: 0.0,
            cavitation: false,
            end_stop: false,
            wk: crate::comfort::WkStepwise::new(),
            settling: settle_reference_m.map(|z| Settling::new(z, buffer)),
        }
    }

    /// The settling's buffer, for the next run.
    pub fn into_buffer(self) -> Vec<SettleStep> {
        self.settling.map(Settling::into_buffer).unwrap_or_default()
    }

    /// Include the signals of one instant in the extrema (the start of a piece, a step end,
    /// a located interior maximum). Non-finite values (absent signals) are skipped.
    pub fn include(&mut self, s: &Signals) {
        for (m, v) in self.max.iter_mut().zip(quantities(s)) {
            if v.is_finite() && v > *m {
                *m = v;
            }
        }
        self.cavitation |= s.cavitating;
        self.end_stop |= s.end_stop;
    }

    /// Include an accepted step of length `h_s` from `t0_s`, from its signals at the start, the
    /// middle and the end (all three on the step's floor branch): the extrema of the three,
    /// Simpson's rule for `∫ a_body² dt`, the Wk filter and the settling advanced over it, and
    /// the step as airborne when the contact force is zero in
    /// its middle. Then, for each quantity whose parabola through the three values has its
    /// maximum inside the step and above the running maximum, the maximum is located by
    /// successive parabolic interpolation, evaluating the signals with `eval_at(θ)` at
    /// fractions `θ ∈ (0, 1)` of the step (the caller's dense output), and included. (A
    /// maximum just outside the step is inside the neighbouring one, whose parabola finds it;
    /// one at a step boundary is a step point.)
    pub fn step<E: FnMut(f64) -> Signals>(
        &mut self,
        t0_s: f64,
        [s0, sm, s1]: [&Signals; 3],
        h_s: f64,
        mut eval_at: E,
    ) {
        self.include(s0);
        self.include(sm);
        self.include(s1);
        let (a0, am, a1) = (s0.body[2], sm.body[2], s1.body[2]);
        self.a2_integral_m2_s3 += h_s / 6.0 * (a0 * a0 + 4.0 * am * am + a1 * a1);
        self.time_s += h_s;
        self.wk.step(h_s, a0, am, a1);
        if let Some(st) = self.settling.as_mut() {
            st.step(
                t0_s,
                h_s,
                [s0.body[0], sm.body[0], s1.body[0]],
                [s0.body[1], sm.body[1], s1.body[1]],
            );
        }
        if sm.contact_force_n <= 0.0 {
            self.airborne_s += h_s;
        }
        let (q0, qm, q1) = (quantities(s0), quantities(sm), quantities(s1));
        for i in 0..NQ {
            let (f0, fm, f1) = (q0[i], qm[i], q1[i]);
            if !(f0.is_finite() && fm.is_finite() && f1.is_finite()) {
                continue;
            }
            // p(θ) = a·θ² + b·θ + f0 through (0, f0), (½, fm), (1, f1): a maximum inside the
            // step when a < 0 and the vertex −b/(2a) lies in (0, 1).
            let a = 2.0 * (f0 - 2.0 * fm + f1);
            let b = 4.0 * fm - 3.0 * f0 - f1;
            let mut theta = -b / (2.0 * a);
            if !(a < 0.0 && theta > 0.0 && theta < 1.0 && f0 - b * b / (4.0 * a) > self.max[i]) {
                continue;
            }
            // Successive parabolic interpolation: add the vertex, keep the best point and its
            // two neighbours; stop when the best is an end of the step (the maximum is there,
            // or beyond it in the neighbouring step) or the vertex no longer moves.
            let mut pts = [(0.0, f0), (0.5, fm), (1.0, f1)];
            for _ in 0..REFINE_ITERATIONS {
                let s = eval_at(theta);
                self.include(&s);
                let f = quantities(&s)[i];
                if !f.is_finite() {
                    break;
                }
                let mut four = [pts[0], pts[1], pts[2], (theta, f)];
                four.sort_by(|x, y| x.0.total_cmp(&y.0));
                let best = (0..4).fold(0, |k, j| if four[j].1 > four[k].1 { j } else { k });
                if best == 0 || best == 3 {
                    break;
                }
                pts = [four[best - 1], four[best], four[best + 1]];
                let next = parabola_vertex(pts[0], pts[1], pts[2]);
                if !(next > pts[0].0 && next < pts[2].0)
                    || (next - pts[1].0).abs() < REFINE_THETA_TOL
                {
                    break;
                }
                theta = next;
            }
        }
    }

    /// `sqrt(∫ a_body² dt / T)` over the integrated time T [m/s²] (0 before any step).
    pub fn rms_body_acceleration_m_s2(&self) -> f64 {
        if self.time_s > 0.0 {
            (self.a2_integral_m2_s3 / self.time_s).sqrt()
        } else {
            0.0
        }
    }

    /// Running maximum of |body displacement|, |velocity|, |acceleration| [m, m/s, m/s²].
    pub fn peak_body(&self) -> [f64; 3] {
        q::BODY.map(|i| self.max[i].max(0.0))
    }

    /// Running maximum of |wheel displacement|, |velocity|, |acceleration|.
    pub fn peak_wheel(&self) -> [f64; 3] {
        q::WHEEL.map(|i| self.max[i].max(0.0))
    }

    /// (min, max) of the contact force \[N\] (±∞ before any instant).
    pub fn contact_range_n(&self) -> (f64, f64) {
        (-self.max[q::CONTACT_MIN], self.max[q::CONTACT_MAX])
    }
}

fn isolation(body: f64, wheel: f64) -> f64 {
    if wheel > 0.0 {
        (1.0 - body / wheel) * 100.0
    } else {
        0.0
    }
}

/// Settling time per the module definition: (time, settled).
pub fn settling_time(t: &[f64], z: &[f64], z_ref: f64, start_s: f64) -> (f64, bool) {
    let peak = z.iter().fold(0.0f64, |m, x| m.max((x - z_ref).abs()));
    if peak == 0.0 {
        return (0.0, true);
    }
    let band = 0.02 * peak;
    let last_out = z.iter().rposition(|x| (x - z_ref).abs() > band);
    match last_out {
        None => (0.0, true),
        Some(i) => ((t[i] - start_s).max(0.0), i + 1 < z.len()),
    }
}

/// Compute all metrics from the accumulated integration.
pub fn compute(acc: &StepMetrics, ctx: &MetricContext) -> Metrics {
    let pb = acc.peak_body();
    let pw = acc.peak_wheel();
    let mx = |i: usize| acc.max[i];
    let mut m = Metrics {
        peak_body_displacement_m: pb[0],
        peak_wheel_displacement_m: pw[0],
        peak_body_velocity_m_s: pb[1],
        peak_wheel_velocity_m_s: pw[1],
        peak_body_acceleration_m_s2: pb[2],
        peak_wheel_acceleration_m_s2: pw[2],
        isolation_displacement_pct: isolation(pb[0], pw[0]),
        isolation_velocity_pct: isolation(pb[1], pw[1]),
        isolation_acceleration_pct: isolation(pb[2], pw[2]),
        rms_body_acceleration_m_s2: acc.rms_body_acceleration_m_s2(),
        wk_rms_body_acceleration_m_s2: acc.wk.rms(),
        max_stroke_m: mx(q::COMPRESSION).max(mx(q::EXTENSION)).max(0.0),
        max_compression_m: mx(q::COMPRESSION).max(0.0),
        max_extension_m: mx(q::EXTENSION).max(0.0),
        peak_strut_force_n: mx(q::STRUT_FORCE).max(0.0),
        cavitation: acc.cavitation,
        end_stop_contact: acc.end_stop,
        ..Metrics::default()
    };
    if let Some(st) = &acc.settling {
        let (ts, ok) = st.result(ctx.feature_start_s);
        m.settling_time_s = Some(ts);
        m.settled = Some(ok);
    }
    if ctx.two_dof {
        let (cmin, cmax) = acc.contact_range_n();
        m.min_contact_force_n = Some(cmin);
        m.max_contact_force_n = Some(cmax);
        m.min_contact_force_ratio = Some(cmin / ctx.static_contact_n);
        m.max_contact_force_ratio = Some(cmax / ctx.static_contact_n);
        m.contact_lost = Some(cmin <= 0.0 || ctx.contact_loss_event);
        m.airborne_time_s = Some(acc.airborne_s);
    }
    if let Some(p0) = ctx.static_pressure_gauge_pa {
        let (pmin, pmax) = (-mx(q::PRESSURE_MIN), mx(q::PRESSURE_MAX));
        let (gmin, gmax) = (-mx(q::GAS_MIN), mx(q::GAS_MAX));
        m.static_pressure_bar = Some(p0 / 1e5);
        m.max_pressure_bar = Some(pmax / 1e5);
        m.min_pressure_bar = Some(pmin / 1e5);
        if gmin.is_finite() {
            m.max_gas_pressure_bar = Some(gmax / 1e5);
            m.min_gas_pressure_bar = Some(gmin / 1e5);
        }
    }
    if ctx.servo {
        let [a0, a1, a2] = q::AUX.map(|i| mx(i).max(0.0));
        m.peak_motor_torque_n_m = Some(a0);
        m.peak_motor_speed_rpm = Some(a1);
        m.peak_motor_current_a = Some(a2);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn the_schema_names_every_json_field_in_order_with_the_unit_its_name_ends_in() {
        // Every optional metric present: the JSON has every field, in declaration order.
        let m = Metrics {
            settling_time_s: Some(1.0),
            settled: Some(true),
            min_contact_force_n: Some(1.0),
            max_contact_force_n: Some(1.0),
            min_contact_force_ratio: Some(1.0),
            max_contact_force_ratio: Some(1.0),
            contact_lost: Some(false),
            airborne_time_s: Some(0.0),
            static_pressure_bar: Some(1.0),
            max_pressure_bar: Some(1.0),
            min_pressure_bar: Some(1.0),
            max_gas_pressure_bar: Some(1.0),
            min_gas_pressure_bar: Some(1.0),
            final_absolute_stroke_m: Some(0.0),
            gas_mass_initial_kg: Some(1.0),
            gas_mass_final_kg: Some(1.0),
            reservoir_pressure_final_bar: Some(1.0),
            stepper_alarm: Some(false),
            gas_pressure_above_valve_rating: Some(false),
            peak_motor_torque_n_m: Some(1.0),
            peak_motor_speed_rpm: Some(1.0),
            peak_motor_current_a: Some(1.0),
            ..Metrics::default()
        };
        let json = serde_json::to_value(&m).expect("json");
        let keys: Vec<&str> = json
            .as_object()
            .expect("object")
            .keys()
            .map(String::as_str)
            .collect();
        let mut names: Vec<&str> = Metrics::NAMES.iter().map(|n| n.name).collect();
        let mut sorted = keys.clone();
        sorted.sort_unstable();
        names.sort_unstable();
        assert_eq!(
            names, sorted,
            "serde_json's map is sorted; NAMES holds the same set"
        );
        let mut seen = Vec::new();
        m.for_each(|k, _| seen.push(k));
        let declared: Vec<&str> = Metrics::NAMES.iter().map(|n| n.name).collect();
        assert_eq!(seen, declared, "for_each follows the declaration order");
        // Units in names (the convention): the unit says what the suffix says.
        for n in Metrics::NAMES {
            let suffix = match n.unit {
                "m" => "_m",
                "m/s" => "_m_s",
                "m/s²" => "_m_s2",
                "%" => "_pct",
                "s" => "_s",
                "N" => "_n",
                "bar" => "_bar",
                "kg" => "_kg",
                "N·m" => "_n_m",
                "rpm" => "_rpm",
                "A" => "_a",
                "-" => "_ratio",
                "0/1" => "",
                other => panic!("{}: unit {other} has no suffix rule", n.name),
            };
            assert!(n.name.ends_with(suffix), "{} [{}]", n.name, n.unit);
        }
    }

    #[test]
    fn for_each_names_the_json_fields_with_their_values() {
        let m = Metrics {
            peak_body_acceleration_m_s2: 3.5,
            cavitation: true,
            min_contact_force_n: Some(12.0),
            ..Metrics::default()
        };
        let json = serde_json::to_value(&m).expect("json");
        let obj = json.as_object().expect("object");
        let mut seen = Vec::new();
        m.for_each(|k, v| seen.push((k, v)));
        assert_eq!(seen.len(), obj.len());
        for (k, v) in &seen {
            let j = &obj[*k];
            let want = j.as_f64().or(j.as_bool().map(|b| f64::from(u8::from(b))));
            assert_eq!(Some(*v), want, "{k}");
        }
        // JSON order.
        let keys: Vec<&str> = obj.keys().map(String::as_str).collect();
        let mut ordered: Vec<&str> = seen.iter().map(|(k, _)| *k).collect();
        ordered.sort_unstable();
        let mut sorted = keys.clone();
        sorted.sort_unstable();
        assert_eq!(ordered, sorted);
    }

    #[test]
    fn settling_of_a_decaying_exponential() {
        // z = e^{-t}: peak 1 at t=0, band 0.02 -> last time above is ln(50) = 3.912 s.
        let t: Vec<f64> = (0..=10_000).map(|i| i as f64 * 1e-3).collect();
        let z: Vec<f64> = t.iter().map(|t| (-t).exp()).collect();
        let (ts, ok) = settling_time(&t, &z, 0.0, 0.0);
        assert!((ts - 50f64.ln()).abs() < 1.5e-3, "{ts}");
        assert!(ok);
        let (ts2, ok2) = settling_time(&t[..3000], &z[..3000], 0.0, 0.5);
        assert!(!ok2 && (ts2 - (2.999 - 0.5)).abs() < 1e-9);
    }

    #[test]
    fn the_step_interpolant_is_exact_for_a_quintic() {
        let z = |t: f64| {
            0.3 - 2.0 * t + 5.0 * t.powi(2) + 1.5 * t.powi(3) - 4.0 * t.powi(4) + t.powi(5)
        };
        let v = |t: f64| -2.0 + 10.0 * t + 4.5 * t.powi(2) - 16.0 * t.powi(3) + 5.0 * t.powi(4);
        let (t0, h) = (0.7, 0.4);
        let st = SettleStep::new(
            t0,
            h,
            [z(t0), z(t0 + 0.5 * h), z(t0 + h)],
            [v(t0), v(t0 + 0.5 * h), v(t0 + h)],
        );
        for i in 0..=20 {
            let th = i as f64 / 20.0;
            assert!((st.z_at(th) - z(t0 + th * h)).abs() < 1e-13, "θ {th}");
        }
    }

    /// Feed `Settling` with steps of `h` of the exact z(t), v(t) up to `t_end`.
    fn settle_on(z: impl Fn(f64) -> f64, v: impl Fn(f64) -> f64, h: f64, t_end: f64) -> Settling {
        let mut st = Settling::new(0.0, Vec::new());
        let n = (t_end / h).round() as usize;
        for i in 0..n {
            let t = i as f64 * h;
            st.step(
                t,
                h,
                [z(t), z(t + 0.5 * h), z(t + h)],
                [v(t), v(t + 0.5 * h), v(t + h)],
            );
        }
        st
    }

    #[test]
    fn settling_on_steps_of_a_decaying_exponential_is_ln_50() {
        // z = e^{-t}: peak 1 at t = 0, band 0.02, the last time above it ln 50 = 3.912 s —
        // exactly, not to a sample interval; steps of 50 ms.
        let st = settle_on(|t| (-t).exp(), |t| -(-t).exp(), 0.05, 10.0);
        let (ts, ok) = st.result(0.0);
        assert!((ts - 50f64.ln()).abs() < 1e-9, "{ts}");
        assert!(ok);
        // After a feature starting at 0.5 s.
        assert!((st.result(0.5).0 - (50f64.ln() - 0.5)).abs() < 1e-9);
        // Cut at 3 s it is still outside: a lower bound, not settled.
        let cut = settle_on(|t| (-t).exp(), |t| -(-t).exp(), 0.05, 3.0);
        let (tc, okc) = cut.result(0.5);
        assert!(!okc && (tc - 2.5).abs() < 1e-12, "{tc}");
        // Kept: only steps above 2 % of the peak (79 of the 200), each below the one before.
        assert!(st.stack.len() <= 79, "{}", st.stack.len());
        assert!(st.stack.iter().all(|s| s.max_dev_m > 0.02));
        assert!(st.stack.windows(2).all(|w| w[1].max_dev_m < w[0].max_dev_m));
    }

    #[test]
    fn settling_of_a_decaying_oscillation_is_its_last_excursion() {
        // z = e^{-t/2}·cos(2π·t): the band is 2 % of the peak (1 at t = 0); the last time
        // |z| exceeds it is found by bisection on the exact function.
        let z = |t: f64| (-0.5 * t).exp() * (2.0 * PI * t).cos();
        let v = |t: f64| {
            (-0.5 * t).exp() * (-0.5 * (2.0 * PI * t).cos() - 2.0 * PI * (2.0 * PI * t).sin())
        };
        let st = settle_on(z, v, 0.01, 12.0);
        let band = 0.02;
        // Independent: scan the exact function finely from the end, then bisect.
        let dt = 1e-4;
        let mut t = 12.0;
        while z(t).abs() <= band {
            t -= dt;
        }
        let (mut a, mut b) = (t, t + dt);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if z(m).abs() > band {
                a = m;
            } else {
                b = m;
            }
        }
        let (ts, ok) = st.result(0.0);
        assert!(ok);
        assert!((ts - a).abs() < 1e-8, "{ts} vs {a}");
    }

    #[test]
    fn isolation_is_the_thesis_reduction() {
        // §4.2.3: body 0.1 m/s vs wheel 2.15 m/s -> 95.3 %.
        assert!((isolation(0.1, 2.15) - 95.35).abs() < 0.01);
    }
}
