//! The linear coil-over in the 1-DOF frame against its closed-form solution, and energy
//! conservation of a passive run (stored + dissipated = work done by the floor).

mod common;

use common::thesis_unit;
use sdu_model::floor::FloorProfile;
use sdu_ode::{Control, Dopri5, Dopri5Options, OdeSystem, StopReason, Tolerances};
use sdu_sim::concept::StrutModel;
use sdu_sim::frame::QuarterCar;
use sdu_sim::road::{LEAD_IN_S, Road};
use sdu_sim::{Concept, Form, FrameKind, RunSpec, simulate};

/// Closed form of m·ü + c·u̇ + k·u = −m·ÿ (u = z_body − z_wheel) for the 1 − cos bump
/// ÿ = (h/2)·Ω²·cos(Ωτ), τ ∈ [0, T], zero initial conditions; returns z_body(t).
struct ClosedForm {
    omega: f64,
    zeta: f64,
    h: f64,
    big_omega: f64,
    t0: f64,
    t_bump: f64,
}

impl ClosedForm {
    fn free(&self, u0: f64, v0: f64, tau: f64) -> (f64, f64) {
        let wd = self.omega * (1.0 - self.zeta * self.zeta).sqrt();
        let s = self.zeta * self.omega;
        let a = u0;
        let b = (v0 + s * u0) / wd;
        let e = (-s * tau).exp();
        let (sn, cs) = (wd * tau).sin_cos();
        let u = e * (a * cs + b * sn);
        let v = e * (-s * (a * cs + b * sn) + (-a * wd * sn + b * wd * cs));
        (u, v)
    }
    fn particular(&self, tau: f64) -> (f64, f64) {
        let a0 = 0.5 * self.h * self.big_omega * self.big_omega;
        let w2 = self.omega * self.omega;
        let o = self.big_omega;
        let dr = w2 - o * o;
        let di = 2.0 * self.zeta * self.omega * o;
        let den = dr * dr + di * di;
        // U = −a0 / (dr + i·di)
        let (ur, ui) = (-a0 * dr / den, a0 * di / den);
        let (sn, cs) = (o * tau).sin_cos();
        (ur * cs - ui * sn, -o * ur * sn - o * ui * cs)
    }
    fn relative(&self, t: f64) -> (f64, f64) {
        let tau = t - self.t0;
        if tau <= 0.0 {
            return (0.0, 0.0);
        }
        let during = |tau: f64| {
            let (up0, vp0) = self.particular(0.0);
            let (uh, vh) = self.free(-up0, -vp0, tau);
            let (up, vp) = self.particular(tau);
            (uh + up, vh + vp)
        };
        if tau <= self.t_bump {
            during(tau)
        } else {
            let (u1, v1) = during(self.t_bump);
            self.free(u1, v1, tau - self.t_bump)
        }
    }
    /// Floor height and velocity under the wheel.
    fn floor(&self, t: f64) -> (f64, f64) {
        let tau = t - self.t0;
        if tau > 0.0 && tau < self.t_bump {
            let (sn, cs) = (self.big_omega * tau).sin_cos();
            (
                0.5 * self.h * (1.0 - cs),
                0.5 * self.h * self.big_omega * sn,
            )
        } else {
            (0.0, 0.0)
        }
    }
    /// Body displacement, velocity and acceleration; the acceleration is the strut force
    /// over the mass, −(c·u̇ + k·u)/m = −2ζω·u̇ − ω²·u.
    fn body_states(&self, t: f64) -> [f64; 3] {
        let (u, v) = self.relative(t);
        let (y, yd) = self.floor(t);
        let a = -2.0 * self.zeta * self.omega * v - self.omega * self.omega * u;
        [u + y, v + yd, a]
    }
    fn body(&self, t: f64) -> f64 {
        let tau = t - self.t0;
        let y = if tau > 0.0 && tau < self.t_bump {
            0.5 * self.h * (1.0 - (self.big_omega * tau).cos())
        } else {
            0.0
        };
        self.relative(t).0 + y
    }
}

#[test]
fn coilover_1dof_equals_the_closed_form() {
    let p = thesis_unit();
    let mut spec = RunSpec::thesis_bump(Concept::Coilover, Form::Thesis, FrameKind::OneDof);
    spec.tol = Tolerances {
        rtol: 1e-10,
        atol: 1e-13,
    };
    let r = simulate(&p, &spec).expect("runs");
    let (m, k, c) = (
        p.sprung_mass_kg,
        p.coilover.stiffness_n_per_m,
        p.coilover.damping_n_s_per_m,
    );
    let omega = (k / m).sqrt();
    let t_bump = p.bump.length_m / spec.speed_m_s;
    let cf = ClosedForm {
        omega,
        zeta: c / (2.0 * (k * m).sqrt()),
        h: p.bump.height_m,
        big_omega: 2.0 * std::f64::consts::PI / t_bump,
        t0: LEAD_IN_S,
        t_bump,
    };
    let t = r.series.column("time_s").expect("time");
    let z = r.series.column("body_z_m").expect("body");
    let mut max_err = 0.0f64;
    for (ti, zi) in t.iter().zip(z) {
        max_err = max_err.max((zi - cf.body(*ti)).abs());
    }
    let peak = z.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(peak > 5e-4, "the bump must move the body ({peak} m)");
    assert!(
        max_err < 1e-9,
        "max |z_sim − z_closed| = {max_err:e} m (peak {peak:e} m)"
    );
}

/// The quarter car plus two energy accumulators: floor work and damper dissipation.
struct WithEnergy<'a> {
    car: QuarterCar<'a, 2>,
    damping: f64,
}

impl OdeSystem<4> for WithEnergy<'_> {
    fn rhs(&mut self, t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
        let ys = [y[0], y[1]];
        let mut ds = [0.0; 2];
        let s = self.car.evaluate(t, &ys, &mut ds);
        dy[0] = ds[0];
        dy[1] = ds[1];
        // Power the prescribed wheel delivers to the strut: F·v_wheel (1-DOF).
        dy[2] = s.strut_force_n * s.wheel[1];
        dy[3] = self.damping * s.stroke[1] * s.stroke[1];
    }
}

#[test]
fn passive_run_conserves_energy() {
    let p = thesis_unit();
    let speed = 1.3;
    let road = Road::Analytic(FloorProfile::Bump {
        start_m: speed * LEAD_IN_S,
        height_m: p.bump.height_m,
        length_m: p.bump.length_m,
    });
    let strut = StrutModel::build(Concept::Coilover, Form::Physical, &p).expect("builds");
    let car = QuarterCar::<2>::new(&p, strut, FrameKind::OneDof, &road, speed)
        .expect("1-DOF coil-over: 2 states");
    let mut sys = WithEnergy {
        car,
        damping: p.coilover.damping_n_s_per_m,
    };
    let mut solver = Dopri5::<4>::new(Dopri5Options {
        tol: Tolerances {
            rtol: 1e-11,
            atol: 1e-14,
        },
        ..Dopri5Options::default()
    });
    let t_on = LEAD_IN_S;
    let t_off = LEAD_IN_S + p.bump.length_m / speed;
    let mut y = [0.0; 4];
    let mut t = 0.0;
    let mut max_work = 0.0f64;
    for stop in [t_on, t_off, 0.05, 1.0] {
        let sol = solver
            .solve(&mut sys, t, &y, stop, |d| {
                max_work = max_work.max(d.y_end()[2].abs());
                Control::Continue
            })
            .expect("integrates");
        assert_eq!(sol.reason, StopReason::ReachedEnd);
        t = sol.t;
        y = sol.y;
        let stored = 0.5 * p.sprung_mass_kg * y[1] * y[1]
            + 0.5 * p.coilover.stiffness_n_per_m * (0.0 - y[0]).powi(2); // wheel back at 0 after the bump
        if stop >= t_off {
            let balance = stored + y[3] - y[2];
            assert!(
                balance.abs() <= 1e-6 * max_work,
                "t = {t}: stored {stored:e} + dissipated {:e} − work {:e} = {balance:e}",
                y[3],
                y[2]
            );
        }
    }
    assert!(
        y[3] > 0.0 && max_work > 0.1,
        "energy actually flowed: work {max_work} J"
    );
}

/// The largest of |f| over [0, t_end]: a scan every `dt_s`, then golden-section search in the
/// two scan intervals around the largest sample.
fn peak_of(f: impl Fn(f64) -> f64, t_end: f64, dt_s: f64) -> f64 {
    let n = (t_end / dt_s).ceil() as usize;
    let (mut best_t, mut best) = (0.0, f(0.0).abs());
    for i in 1..=n {
        let t = (i as f64 * dt_s).min(t_end);
        let v = f(t).abs();
        if v > best {
            (best_t, best) = (t, v);
        }
    }
    let (mut a, mut b) = ((best_t - dt_s).max(0.0), (best_t + dt_s).min(t_end));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c).abs() > f(d).abs() {
            b = d;
        } else {
            a = c;
        }
    }
    best.max(f(0.5 * (a + b)).abs())
}

/// Simpson's rule of f over [a, b] with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(a + i as f64 * h);
    }
    sum * h / 3.0
}

#[test]
fn peak_metrics_of_a_short_bump_are_the_closed_form_at_every_sample_rate() {
    // A 10 mm × 1 mm bump, crossed in 0.77 ms: shorter than the sample interval at 100 Hz
    // and 1 kHz. The metrics come from the integration, so every rate gives the closed form.
    let p = thesis_unit();
    let (h, l) = (0.01, 0.001);
    let mut spec = RunSpec::thesis_bump(Concept::Coilover, Form::Thesis, FrameKind::OneDof);
    spec.road = sdu_sim::RoadSpec::Bump(Some(h), Some(l));
    spec.duration_s = 0.3;
    spec.tol = Tolerances {
        rtol: 1e-10,
        atol: 1e-13,
    };
    let (m, k, c) = (
        p.sprung_mass_kg,
        p.coilover.stiffness_n_per_m,
        p.coilover.damping_n_s_per_m,
    );
    let omega = (k / m).sqrt();
    let t_bump = l / spec.speed_m_s;
    let cf = ClosedForm {
        omega,
        zeta: c / (2.0 * (k * m).sqrt()),
        h,
        big_omega: 2.0 * std::f64::consts::PI / t_bump,
        t0: LEAD_IN_S,
        t_bump,
    };
    let t_end = spec.duration_s;
    let peaks: Vec<f64> = (0..3)
        .map(|i| peak_of(|t| cf.body_states(t)[i], t_end, 1e-6))
        .collect();
    let t_off = LEAD_IN_S + t_bump;
    let a2 = |t: f64| cf.body_states(t)[2].powi(2);
    let integral = simpson(a2, 0.0, LEAD_IN_S, 2)
        + simpson(a2, LEAD_IN_S, t_off, 20_000)
        + simpson(a2, t_off, t_end, 200_000);
    let rms = (integral / t_end).sqrt();
    assert!(
        peaks[2] > 100.0,
        "the bump jolts the body ({} m/s²)",
        peaks[2]
    );
    let mut at_rates = Vec::new();
    for rate in [100.0, 1000.0, 10_000.0] {
        spec.sample_rate_hz = rate;
        let r = simulate(&p, &spec).expect("runs");
        let mm = &r.metrics;
        let got = [
            mm.peak_body_displacement_m,
            mm.peak_body_velocity_m_s,
            mm.peak_body_acceleration_m_s2,
        ];
        for (i, name) in ["displacement", "velocity", "acceleration"]
            .iter()
            .enumerate()
        {
            let rel = (got[i] - peaks[i]).abs() / peaks[i];
            // Measured: 3e-9 (displacement), 2e-11 (velocity), 5e-14 (acceleration).
            assert!(
                rel < 2e-8,
                "{rate} Hz: peak body {name} {} against the closed form {} (rel. {rel:e})",
                got[i],
                peaks[i]
            );
        }
        // Simpson's rule on the integrator's steps (an eighth of the bump inside it, where
        // most of ∫a² is): measured 1.3e-7.
        let rel = (mm.rms_body_acceleration_m_s2 - rms).abs() / rms;
        assert!(
            rel < 1e-6,
            "{rate} Hz: RMS {} against {rms} (rel. {rel:e})",
            mm.rms_body_acceleration_m_s2
        );
        at_rates.push((got, mm.rms_body_acceleration_m_s2));
    }
    // The integration does not depend on the sample rate at all.
    assert_eq!(at_rates[0], at_rates[1]);
    assert_eq!(at_rates[1], at_rates[2]);
}
