//! Bench programmes: the stroke a bench actuator imposes on the strut, in closed form.
//!
//! Every programme is a sequence of blocks; each block starts and ends at rest at the static
//! position (`stroke = 0`, `stroke_rate = 0`), and inside a block the stroke is C¹ with a
//! continuous acceleration except where stated, so the stroke rate and acceleration that
//! `sdu identify` recovers from the sampled stroke ([`crate::derivative`]) are not spoiled by
//! kinks the programme put there.
//!
//! - [`Programme::Sine`]: for each frequency, `s = A·w(τ)·sin(2πfτ)` over `cycles` cycles;
//!   the envelope `w` rises as a raised cosine over the first cycle and falls over the last
//!   (so `w'' · sin` is zero where `w''` jumps: the acceleration is continuous).
//! - [`Programme::Sweep`]: a linear chirp from `f_start` to `f_end` over `duration`, the same
//!   envelope over the first and last `1/f_start` and `1/f_end` (capped at a quarter of the
//!   duration); the acceleration has small steps at the envelope's ends.
//! - [`Programme::Triangle`]: constant-velocity strokes between `−A` and `+A` at each speed,
//!   turning round on a half cosine of velocity in the outer [`TURN_FRACTION`] of the
//!   amplitude (acceleration continuous), starting and ending with a raised-cosine velocity
//!   ramp from and to rest at `s = 0`.

pub use crate::error::ProgrammeError;
use crate::error::bad;
use core::f64::consts::PI;

/// Part of the amplitude a triangle stroke spends turning round (assumed: 10 %, a bench
/// actuator's reversal is short but not instantaneous; it keeps the acceleration finite).
pub const TURN_FRACTION: f64 = 0.1;

/// Stroke, rate and acceleration at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kinematics {
    /// Compression from the static position \[m\] (+ compression).
    pub stroke_m: f64,
    /// Compression rate [m/s].
    pub stroke_rate_m_s: f64,
    /// Compression acceleration [m/s²].
    pub stroke_acceleration_m_s2: f64,
}

/// A bench programme.
#[derive(Clone, Debug, PartialEq)]
pub enum Programme {
    /// Sine blocks, one per frequency.
    Sine {
        /// Stroke amplitude \[m\].
        amplitude_m: f64,
        /// Frequencies \[Hz\], played in order.
        frequencies_hz: Vec<f64>,
        /// Cycles per frequency (≥ 3: one up, one or more full, one down).
        cycles: u32,
    },
    /// A linear chirp.
    Sweep {
        /// Stroke amplitude \[m\].
        amplitude_m: f64,
        /// Start frequency \[Hz\].
        f_start_hz: f64,
        /// End frequency \[Hz\].
        f_end_hz: f64,
        /// Duration \[s\].
        duration_s: f64,
    },
    /// Constant-velocity strokes, one block per speed.
    Triangle {
        /// Stroke amplitude \[m\].
        amplitude_m: f64,
        /// Stroke speeds [m/s], played in order.
        speeds_m_s: Vec<f64>,
        /// Full strokes (down and up) per speed (≥ 1).
        cycles: u32,
    },
    /// A drop test: the stroke is a result, not imposed ([`crate::drop`]).
    Drop(crate::drop::DropTest),
}

/// One velocity segment: a raised-cosine change from `v0` to `v1` over `duration_s`
/// (a cruise when they are equal), starting at stroke `s0`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Segment {
    t0_s: f64,
    duration_s: f64,
    s0_m: f64,
    v0_m_s: f64,
    v1_m_s: f64,
}

impl Segment {
    fn at(&self, t: f64) -> Kinematics {
        let tau = (t - self.t0_s).clamp(0.0, self.duration_s);
        let (big_t, dv) = (self.duration_s, self.v1_m_s - self.v0_m_s);
        let x = PI * tau / big_t;
        Kinematics {
            stroke_m: self.s0_m + self.v0_m_s * tau + 0.5 * dv * (tau - big_t / PI * x.sin()),
            stroke_rate_m_s: self.v0_m_s + 0.5 * dv * (1.0 - x.cos()),
            stroke_acceleration_m_s2: 0.5 * dv * PI / big_t * x.sin(),
        }
    }
    fn end_m(&self) -> f64 {
        self.at(self.t0_s + self.duration_s).stroke_m
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Block {
    Chirp {
        t0_s: f64,
        duration_s: f64,
        amplitude_m: f64,
        f0_hz: f64,
        f1_hz: f64,
        ramp_in_s: f64,
        ramp_out_s: f64,
    },
    Segments(Vec<Segment>),
}

impl Block {
    fn span(&self) -> (f64, f64) {
        match self {
            Block::Chirp {
                t0_s, duration_s, ..
            } => (*t0_s, t0_s + duration_s),
            Block::Segments(s) => {
                let first = s.first().map_or(0.0, |x| x.t0_s);
                let last = s.last().map_or(0.0, |x| x.t0_s + x.duration_s);
                (first, last)
            }
        }
    }

    fn at(&self, t: f64) -> Kinematics {
        match self {
            Block::Chirp {
                t0_s,
                duration_s,
                amplitude_m,
                f0_hz,
                f1_hz,
                ramp_in_s,
                ramp_out_s,
            } => {
                let tau = (t - t0_s).clamp(0.0, *duration_s);
                let k = (f1_hz - f0_hz) / duration_s;
                let phi = 2.0 * PI * (f0_hz * tau + 0.5 * k * tau * tau);
                let dphi = 2.0 * PI * (f0_hz + k * tau);
                let ddphi = 2.0 * PI * k;
                let (w, dw, ddw) = envelope(tau, *duration_s, *ramp_in_s, *ramp_out_s);
                let (sn, cs) = phi.sin_cos();
                let a = *amplitude_m;
                Kinematics {
                    stroke_m: a * w * sn,
                    stroke_rate_m_s: a * (dw * sn + w * dphi * cs),
                    stroke_acceleration_m_s2: a
                        * (ddw * sn + 2.0 * dw * dphi * cs + w * (ddphi * cs - dphi * dphi * sn)),
                }
            }
            Block::Segments(segs) => {
                let i = segs.partition_point(|s| s.t0_s + s.duration_s < t);
                segs.get(i.min(segs.len().saturating_sub(1)))
                    .map_or(Kinematics::default(), |s| s.at(t))
            }
        }
    }
}

/// Raised-cosine envelope over `[0, ramp_in]` up and `[T − ramp_out, T]` down: value and
/// its first two derivatives.
fn envelope(tau: f64, big_t: f64, ramp_in: f64, ramp_out: f64) -> (f64, f64, f64) {
    let half_cos = |x: f64, r: f64, sign: f64| {
        let q = PI * x / r;
        (
            0.5 * (1.0 - q.cos()),
            sign * 0.5 * PI / r * q.sin(),
            0.5 * (PI / r) * (PI / r) * q.cos(),
        )
    };
    if tau < ramp_in {
        half_cos(tau, ramp_in, 1.0)
    } else if tau > big_t - ramp_out {
        half_cos(big_t - tau, ramp_out, -1.0)
    } else {
        (1.0, 0.0, 0.0)
    }
}

fn positive(what: &'static str, v: f64) -> Result<(), ProgrammeError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(what, v, "must be a finite number above 0"))
    }
}

/// A programme laid out in time ([`Programme::plan`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    blocks: Vec<Block>,
    duration_s: f64,
}

impl Plan {
    /// Total duration \[s\].
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// The imposed motion at time `t_s` (at rest at 0 outside the programme).
    pub fn at(&self, t_s: f64) -> Kinematics {
        let i = self.blocks.partition_point(|b| b.span().1 < t_s);
        match self.blocks.get(i) {
            Some(b) if b.span().0 <= t_s => b.at(t_s),
            _ => Kinematics::default(),
        }
    }
}

impl Programme {
    /// The largest stroke amplitude \[m\] of an imposed programme (`None` for a drop).
    pub fn amplitude_m(&self) -> Option<f64> {
        match self {
            Programme::Sine { amplitude_m, .. }
            | Programme::Sweep { amplitude_m, .. }
            | Programme::Triangle { amplitude_m, .. } => Some(*amplitude_m),
            Programme::Drop(_) => None,
        }
    }

    /// Lay an imposed programme out in time, checking its values (a drop has no imposed
    /// stroke: refused).
    pub fn plan(&self) -> Result<Plan, ProgrammeError> {
        let Some(amplitude_m) = self.amplitude_m() else {
            return Err(bad(
                "programme",
                "drop",
                "a drop test imposes no stroke (its stroke is a result: sdu_identify::drop)",
            ));
        };
        positive("amplitude [m]", amplitude_m)?;
        let mut blocks = Vec::new();
        let mut t = 0.0;
        match self {
            Programme::Sine {
                amplitude_m,
                frequencies_hz,
                cycles,
            } => {
                if frequencies_hz.is_empty() {
                    return Err(bad("frequencies", "(none)", "give at least one frequency"));
                }
                if *cycles < 3 {
                    return Err(bad(
                        "cycles",
                        cycles,
                        "at least 3 (one to ramp up, one or more at full amplitude, one down)",
                    ));
                }
                for &f in frequencies_hz {
                    positive("frequency [Hz]", f)?;
                    let period = 1.0 / f;
                    let d = f64::from(*cycles) * period;
                    blocks.push(Block::Chirp {
                        t0_s: t,
                        duration_s: d,
                        amplitude_m: *amplitude_m,
                        f0_hz: f,
                        f1_hz: f,
                        ramp_in_s: period,
                        ramp_out_s: period,
                    });
                    t += d;
                }
            }
            Programme::Sweep {
                amplitude_m,
                f_start_hz,
                f_end_hz,
                duration_s,
            } => {
                positive("sweep start frequency [Hz]", *f_start_hz)?;
                positive("sweep end frequency [Hz]", *f_end_hz)?;
                positive("duration [s]", *duration_s)?;
                blocks.push(Block::Chirp {
                    t0_s: 0.0,
                    duration_s: *duration_s,
                    amplitude_m: *amplitude_m,
                    f0_hz: *f_start_hz,
                    f1_hz: *f_end_hz,
                    ramp_in_s: (1.0 / f_start_hz).min(0.25 * duration_s),
                    ramp_out_s: (1.0 / f_end_hz).min(0.25 * duration_s),
                });
                t = *duration_s;
            }
            Programme::Triangle {
                amplitude_m,
                speeds_m_s,
                cycles,
            } => {
                if speeds_m_s.is_empty() {
                    return Err(bad("speeds", "(none)", "give at least one speed"));
                }
                if *cycles < 1 {
                    return Err(bad("cycles", cycles, "at least 1"));
                }
                for &v in speeds_m_s {
                    positive("speed [m/s]", v)?;
                    let segs = triangle_block(t, *amplitude_m, v, *cycles);
                    t = segs.last().map_or(t, |s| s.t0_s + s.duration_s);
                    blocks.push(Block::Segments(segs));
                }
            }
            Programme::Drop(_) => {}
        }
        Ok(Plan {
            blocks,
            duration_s: t,
        })
    }
}

/// One triangle block at speed `v` (see the module docs).
fn triangle_block(t0: f64, a: f64, v: f64, cycles: u32) -> Vec<Segment> {
    let d = TURN_FRACTION * a;
    // A half-cosine turn from v to −v over T goes v·T/π past its start: T = π·d/v.
    let turn = PI * d / v;
    let mut segs: Vec<Segment> = Vec::new();
    let push = |segs: &mut Vec<Segment>, duration_s: f64, v0: f64, v1: f64| {
        let (t, s0) = segs
            .last()
            .map_or((t0, 0.0), |s: &Segment| (s.t0_s + s.duration_s, s.end_m()));
        if duration_s > 0.0 {
            segs.push(Segment {
                t0_s: t,
                duration_s,
                s0_m: s0,
                v0_m_s: v0,
                v1_m_s: v1,
            });
        }
    };
    let edge = a - d;
    // Ramp from rest: covers v·T/2 = π·d/2.
    let ramp = 0.5 * PI * d;
    push(&mut segs, turn, 0.0, v);
    push(&mut segs, (edge - ramp) / v, v, v);
    for c in 0..cycles {
        push(&mut segs, turn, v, -v);
        push(&mut segs, 2.0 * edge / v, -v, -v);
        push(&mut segs, turn, -v, v);
        let to = if c + 1 == cycles { -ramp } else { edge };
        push(&mut segs, (to + edge) / v, v, v);
    }
    push(&mut segs, turn, v, 0.0);
    segs
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of the stroke agree with the closed-form rate and acceleration,
    /// and every block starts and ends at rest.
    fn check(p: &Programme) {
        let plan = p.plan().expect("plan");
        let h = 1e-6;
        let n = 3989; // prime: no sample on the sweep envelope's ends, where its acceleration steps
        for i in 1..n {
            let t = plan.duration_s() * i as f64 / n as f64;
            let (a, b, c) = (plan.at(t - h), plan.at(t), plan.at(t + h));
            let rate = (c.stroke_m - a.stroke_m) / (2.0 * h);
            let acc = (c.stroke_rate_m_s - a.stroke_rate_m_s) / (2.0 * h);
            let scale = p.amplitude_m().expect("imposed");
            assert!(
                (rate - b.stroke_rate_m_s).abs() < 1e-6 * scale.max(1.0) * 100.0,
                "rate at {t}"
            );
            assert!(
                (acc - b.stroke_acceleration_m_s2).abs() < 1e-3,
                "acc at {t}: {acc} vs {}",
                b.stroke_acceleration_m_s2
            );
            assert!(b.stroke_m.abs() <= scale * (1.0 + 1e-9), "amplitude at {t}");
        }
        let end = plan.at(plan.duration_s());
        assert!(end.stroke_m.abs() < 1e-12 && end.stroke_rate_m_s.abs() < 1e-12);
    }

    #[test]
    fn programmes_are_smooth_and_start_and_end_at_rest() {
        check(&Programme::Sine {
            amplitude_m: 0.005,
            frequencies_hz: vec![1.0, 2.0],
            cycles: 4,
        });
        check(&Programme::Sweep {
            amplitude_m: 0.005,
            f_start_hz: 0.5,
            f_end_hz: 3.0,
            duration_s: 6.0,
        });
        check(&Programme::Triangle {
            amplitude_m: 0.005,
            speeds_m_s: vec![0.01, 0.05],
            cycles: 2,
        });
    }

    #[test]
    fn a_triangle_reaches_its_amplitude_at_its_speed() {
        let p = Programme::Triangle {
            amplitude_m: 0.01,
            speeds_m_s: vec![0.02],
            cycles: 1,
        };
        let plan = p.plan().expect("plan");
        let (mut max_s, mut min_s, mut max_v) = (0.0_f64, 0.0_f64, 0.0_f64);
        for i in 0..=100_000 {
            let k = plan.at(plan.duration_s() * f64::from(i) / 1e5);
            max_s = max_s.max(k.stroke_m);
            min_s = min_s.min(k.stroke_m);
            max_v = max_v.max(k.stroke_rate_m_s.abs());
        }
        assert!((max_s - 0.01).abs() < 1e-9 && (min_s + 0.01).abs() < 1e-9);
        assert!((max_v - 0.02).abs() < 1e-12);
    }
}
