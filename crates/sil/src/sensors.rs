//! Sensor models between the twin's truth and the controller's input frame: the 12-bit
//! analogue input of the PLC, the LP-50FP stroke potentiometer with its 1 % linearity
//! error, the body accelerometer, the hall edge counter, and seeded Gaussian noise.
//!
//! Why these and no more: they are the error sources the controller must live with in the
//! vehicle (quantisation, noise, a bowed pot characteristic, a counter that only knows
//! whole edges). Everything is deterministic for a given seed.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The PLC's analogue input: `bits` bits over `0..=full_scale_v` (issue 6: 12 bit, 0–10 V;
/// the S7-1200 SM 1231 class of input). Inputs outside the span clip to its ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adc {
    /// Resolution \[bit\]: 12.
    pub bits: u32,
    /// Full scale \[V\]: 10.
    pub full_scale_v: f64,
}

impl Adc {
    /// 12 bit over 0–10 V.
    pub const fn twelve_bit_10v() -> Self {
        Self {
            bits: 12,
            full_scale_v: 10.0,
        }
    }

    /// One code step \[V\] (2.44 mV for 12 bit over 10 V).
    pub fn lsb_v(&self) -> f64 {
        self.full_scale_v / self.max_code()
    }

    fn max_code(&self) -> f64 {
        ((1u64 << self.bits) - 1) as f64
    }

    /// The voltage the PLC reports for the input `volts` (rounded to the nearest code).
    /// A non-finite input reads as 0 V (an open input pulled down).
    pub fn convert(&self, volts: f64) -> f64 {
        if !volts.is_finite() {
            return 0.0;
        }
        let code = (volts / self.full_scale_v * self.max_code())
            .round()
            .clamp(0.0, self.max_code());
        code * self.lsb_v()
    }
}

/// Seeded white Gaussian noise (Box–Muller on a ChaCha8 stream).
#[derive(Clone, Debug)]
pub struct GaussianNoise {
    rng: ChaCha8Rng,
    spare: Option<f64>,
}

impl GaussianNoise {
    /// A stream for `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            spare: None,
        }
    }

    /// A standard normal sample.
    pub fn standard(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        // u1 in (0, 1] keeps the logarithm finite.
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random::<f64>();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (core::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// A uniform sample in `[-1, 1)`.
    pub fn uniform_symmetric(&mut self) -> f64 {
        2.0 * self.rng.random::<f64>() - 1.0
    }
}

/// Noise levels and imperfections of the sensors (all assumed where the datasheets are
/// silent; `ideal()` switches every one off for physics checks).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorSpec {
    /// The analogue input; `None` = an ideal, unquantised input.
    pub adc: Option<Adc>,
    /// Pot output noise, standard deviation \[V\]: 0.002. Assumed ≈ 1 LSB of the 12-bit input
    /// (wiper noise and pickup on a 10 V span).
    pub pot_noise_v: f64,
    /// Pot independent linearity, bound of the error as a fraction of full scale \[-\]: 0.01.
    /// LP-50FP datasheet (thesis App. S): ±1 %.
    pub pot_linearity: f64,
    /// Accelerometer output noise, standard deviation \[V\]: 0.01 (≈ 0.1 m/s² at the default
    /// 0.102 V per m/s², ±5 g). Assumed, a typical analogue MEMS sensor over a 1 kHz band.
    pub accel_noise_v: f64,
}

impl SensorSpec {
    /// The thesis sensors: 12-bit ADC, the noise of `sil.pot` and `sil.accel`, the pot's
    /// linearity (`pot.linearity_pct`), all from the declared defaults.
    pub const THESIS: Self = Self {
        adc: Some(Adc::twelve_bit_10v()),
        pot_noise_v: crate::SilParams::THESIS.pot.noise_v,
        pot_linearity: sdu_model::UnitParams::THESIS.pot.linearity_pct / 100.0,
        accel_noise_v: crate::SilParams::THESIS.accel.noise_v,
    };

    /// No quantisation, noise or linearity error.
    pub const fn ideal() -> Self {
        Self {
            adc: None,
            pot_noise_v: 0.0,
            pot_linearity: 0.0,
            accel_noise_v: 0.0,
        }
    }
}

impl Default for SensorSpec {
    fn default() -> Self {
        Self::THESIS
    }
}

/// The LP-50FP stroke pot (thesis §7.2.3, eq. 7.2: d\[mm\] = 5·V over 0–50 mm).
///
/// Its characteristic is bowed: `V = s/k + ε·V_fs·sin(π·s/L)`, zero error at both ends
/// and `|error| ≤ ε·V_fs` in between (an end-point linearity figure of ±ε). The sign and
/// size of `ε` (within the datasheet bound) are drawn per unit from the seed.
#[derive(Clone, Debug)]
pub struct PotSensor {
    stroke_per_volt_m_per_v: f64,
    zero_stroke_v: f64,
    travel_m: f64,
    full_scale_v: f64,
    linearity: f64,
    noise_v: f64,
    noise: GaussianNoise,
    /// Wire broken (output pulled to 0 V).
    pub wire_broken: bool,
}

impl PotSensor {
    /// A pot with the given scale over `travel_m`, imperfections from `spec`, noise from
    /// `seed`.
    pub fn new(
        stroke_per_volt_m_per_v: f64,
        zero_stroke_v: f64,
        travel_m: f64,
        spec: &SensorSpec,
        seed: u64,
    ) -> Self {
        let mut noise = GaussianNoise::new(seed);
        let linearity = spec.pot_linearity * noise.uniform_symmetric();
        Self {
            stroke_per_volt_m_per_v,
            zero_stroke_v,
            travel_m,
            full_scale_v: travel_m / stroke_per_volt_m_per_v,
            linearity,
            noise_v: spec.pot_noise_v,
            noise,
            wire_broken: false,
        }
    }

    /// The linearity error this unit drew, as a fraction of full scale \[-\].
    pub fn linearity(&self) -> f64 {
        self.linearity
    }

    /// The noiseless output at absolute stroke `stroke_m` \[V\] (the pot's own travel clips).
    pub fn characteristic_v(&self, stroke_m: f64) -> f64 {
        let s = stroke_m.clamp(0.0, self.travel_m);
        self.zero_stroke_v
            + s / self.stroke_per_volt_m_per_v
            + self.linearity * self.full_scale_v * (core::f64::consts::PI * s / self.travel_m).sin()
    }

    /// The output with noise at absolute stroke `stroke_m` \[V\]; 0 V with the wire broken.
    pub fn output_v(&mut self, stroke_m: f64) -> f64 {
        let n = if self.noise_v > 0.0 {
            self.noise_v * self.noise.standard()
        } else {
            0.0
        };
        if self.wire_broken {
            return 0.0;
        }
        self.characteristic_v(stroke_m) + n
    }
}

/// The body accelerometer at the unit's strut top: it measures specific force, so at rest
/// it reads +1 g (`V = V₀ + S·(a_z + g)`); the controller's high-pass removes the offset.
#[derive(Clone, Debug)]
pub struct Accelerometer {
    zero_v: f64,
    sensitivity_v_per_m_s2: f64,
    gravity_m_s2: f64,
    noise_v: f64,
    noise: GaussianNoise,
    /// The sensor's own output range \[V\]: it saturates at 0 and 10 V.
    pub output_range_v: (f64, f64),
}

impl Accelerometer {
    /// A sensor with the controller's nominal scale (`zero_v`, `sensitivity`).
    pub fn new(
        zero_v: f64,
        sensitivity_v_per_m_s2: f64,
        gravity_m_s2: f64,
        spec: &SensorSpec,
        seed: u64,
    ) -> Self {
        Self {
            zero_v,
            sensitivity_v_per_m_s2,
            gravity_m_s2,
            noise_v: spec.accel_noise_v,
            noise: GaussianNoise::new(seed),
            output_range_v: (0.0, 10.0),
        }
    }

    /// The output for the vertical acceleration `az_m_s2` (z up) \[V\].
    pub fn output_v(&mut self, az_m_s2: f64) -> f64 {
        let n = if self.noise_v > 0.0 {
            self.noise_v * self.noise.standard()
        } else {
            0.0
        };
        (self.zero_v + self.sensitivity_v_per_m_s2 * (az_m_s2 + self.gravity_m_s2) + n)
            .clamp(self.output_range_v.0, self.output_range_v.1)
    }
}

/// The motor's hall sensors as a signed edge counter (the PLC's high-speed counter).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HallCounter {
    edges_per_rad: f64,
}

impl HallCounter {
    /// `edges_per_motor_rev` edges per motor revolution (the controller's `HallParams`).
    pub fn new(edges_per_motor_rev: f64) -> Self {
        Self {
            edges_per_rad: edges_per_motor_rev / core::f64::consts::TAU,
        }
    }

    /// The cumulative, wrapping count at motor angle `motor_angle_rad` (whole edges passed).
    pub fn count(&self, motor_angle_rad: f64) -> i32 {
        let edges = (motor_angle_rad * self.edges_per_rad).floor();
        // Wrap like a 32-bit hardware counter.
        (edges.rem_euclid(4_294_967_296.0) as u64 as u32) as i32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adc_rounds_to_codes_and_clips() {
        let a = Adc::twelve_bit_10v();
        assert!((a.lsb_v() - 10.0 / 4095.0).abs() < 1e-15);
        assert_eq!(a.convert(-1.0), 0.0);
        assert_eq!(a.convert(11.0), 10.0);
        assert_eq!(a.convert(f64::NAN), 0.0);
        let v = 3.3333;
        let q = a.convert(v);
        assert!((q - v).abs() <= a.lsb_v() / 2.0 + 1e-12);
        assert!(((q / a.lsb_v()).round() - q / a.lsb_v()).abs() < 1e-9);
    }

    #[test]
    fn gaussian_noise_has_unit_variance_and_is_seeded() {
        let mut g = GaussianNoise::new(7);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| g.standard()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard errors: mean 1/√n = 0.0022, variance √(2/n) = 0.0032.
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
        let mut h = GaussianNoise::new(7);
        assert_eq!(h.standard(), xs[0]);
    }

    #[test]
    fn pot_error_is_bounded_by_its_linearity_and_zero_at_the_ends() {
        let spec = SensorSpec {
            pot_noise_v: 0.0,
            ..SensorSpec::THESIS
        };
        for seed in 0..20 {
            let p = PotSensor::new(0.005, 0.0, 0.05, &spec, seed);
            assert!(p.linearity().abs() <= 0.01);
            let mut worst: f64 = 0.0;
            for i in 0..=500 {
                let s = 0.05 * i as f64 / 500.0;
                worst = worst.max((p.characteristic_v(s) - s / 0.005).abs());
            }
            assert!(worst <= 0.01 * 10.0 + 1e-12, "{worst}");
            assert!((worst - p.linearity().abs() * 10.0).abs() < 1e-3);
            assert!(p.characteristic_v(0.0).abs() < 1e-12);
            assert!((p.characteristic_v(0.05) - 10.0).abs() < 1e-12);
        }
    }

    #[test]
    fn a_broken_pot_wire_reads_zero_volts() {
        let mut p = PotSensor::new(0.005, 0.0, 0.05, &SensorSpec::THESIS, 1);
        assert!(p.output_v(0.025) > 4.0);
        p.wire_broken = true;
        assert_eq!(p.output_v(0.025), 0.0);
    }

    #[test]
    fn accelerometer_reads_one_g_at_rest_and_saturates() {
        let mut a = Accelerometer::new(5.0, 5.0 / 19.62, 9.81, &SensorSpec::ideal(), 0);
        assert!((a.output_v(0.0) - 7.5).abs() < 1e-12);
        assert!((a.output_v(-9.81) - 5.0).abs() < 1e-12);
        assert_eq!(a.output_v(100.0), 10.0);
    }

    #[test]
    fn hall_counter_counts_whole_edges_signed_and_wraps() {
        let h = HallCounter::new(24.0);
        assert_eq!(h.count(0.0), 0);
        assert_eq!(h.count(core::f64::consts::TAU), 24);
        assert_eq!(h.count(-core::f64::consts::TAU), -24);
        assert_eq!(h.count(core::f64::consts::TAU * 0.99), 23);
        let big = (i32::MAX as f64 + 10.0) / 24.0 * core::f64::consts::TAU;
        assert!(h.count(big) < 0, "wrapped");
    }
}
