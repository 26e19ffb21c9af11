//! Levelling on one unit (standalone `UnitController::step`) against an isothermal gas
//! plant: restores the ride height after a load change, ignores bumps and vibration, keeps
//! the valve timing rules, times out when the reservoir is empty.

use sdu_control::damping::{DampingLaw, Passive};
use sdu_control::{FaultCode, UnitController, UnitDemand, UnitParams, UnitState};
use sdu_hal::UnitInputs;

const DT: f64 = 1e-3;
const AREA_M2: f64 = core::f64::consts::PI * 0.035 * 0.035;
const P_ATM: f64 = 101_325.0;
const RT: f64 = 287.0 * 293.15;
/// Strut length reference: stroke = L − gas column (25 mm stroke at a 30 mm column).
const L_M: f64 = 0.055;
/// Fill / vent mass flow with the assumed restrictor [kg/s].
const FLOW_KG_S: f64 = 3e-3;

/// Isothermal gas column under a load.
struct Strut {
    gas_kg: f64,
    load_n: f64,
    reservoir_empty: bool,
}

impl Strut {
    /// Gas mass that gives the 25 mm ride height under `load_n`.
    fn levelled(load_n: f64) -> Self {
        let p = load_n / AREA_M2 + P_ATM;
        Self {
            gas_kg: p * 0.030 * AREA_M2 / RT,
            load_n,
            reservoir_empty: false,
        }
    }
    fn stroke_m(&self) -> f64 {
        let p = self.load_n / AREA_M2 + P_ATM;
        (L_M - self.gas_kg * RT / (p * AREA_M2)).clamp(0.0, 0.05)
    }
    fn step(&mut self, fill: bool, vent: bool) {
        if fill && !self.reservoir_empty {
            self.gas_kg += FLOW_KG_S * DT;
        }
        if vent {
            self.gas_kg = (self.gas_kg - FLOW_KG_S * DT).max(0.0);
        }
    }
}

fn unit() -> UnitController {
    let p = UnitParams {
        accel: None,
        law: DampingLaw::Passive(Passive::THESIS),
        ..UnitParams::THESIS
    };
    UnitController::new(p).expect("valid")
}

/// Valve activity log: (fill, vent) per tick.
struct Run {
    fill: Vec<bool>,
    vent: Vec<bool>,
}

fn run(u: &mut UnitController, s: &mut Strut, seconds: f64, bump: impl Fn(f64) -> f64) -> Run {
    let n = (seconds / DT).round() as usize;
    let mut r = Run {
        fill: Vec::with_capacity(n),
        vent: Vec::with_capacity(n),
    };
    for k in 0..n {
        let stroke = s.stroke_m() + bump(k as f64 * DT);
        let i = UnitInputs::at_rest(stroke / 0.005);
        let o = u.step(&i, &UnitDemand::IDLE, DT);
        assert!(!(o.fill_valve && o.vent_valve), "never both valves");
        s.step(o.fill_valve, o.vent_valve);
        r.fill.push(o.fill_valve);
        r.vent.push(o.vent_valve);
    }
    r
}

/// (start tick, length) of every valve-open interval.
fn pulses(v: &[bool]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (k, &on) in v.iter().enumerate() {
        match (on, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                out.push((s, k - s));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// Change the load linearly over `seconds` (a real load change is not a step: the pot's
/// plausibility check would reject a 10 mm jump in 1 ms, as it should).
/// Returns the tick (from the ramp's start) at which the filtered stroke first left the
/// deadband, if it did during the ramp.
fn ramp_load(u: &mut UnitController, s: &mut Strut, to_n: f64, seconds: f64) -> Option<usize> {
    let from = s.load_n;
    let n = (seconds / DT) as usize;
    let mut left = None;
    for k in 1..=n {
        s.load_n = from + (to_n - from) * k as f64 / n as f64;
        run(u, s, DT, |_| 0.0);
        if left.is_none() && (u.status().filtered_stroke_m - 0.025).abs() > 0.002 {
            left = Some(k);
        }
    }
    assert!(!u.faults().is_active(FaultCode::PotImplausible));
    left
}

#[test]
fn restores_ride_height_after_a_600_to_1000_kg_load_change() {
    // 150 kg per unit levelled, then 250 kg: the column shrinks to 30·4.83/7.38 ≈ 19.6 mm,
    // the stroke grows to ≈ 35.4 mm.
    let mut u = unit();
    let mut s = Strut::levelled(150.0 * 9.8);
    run(&mut u, &mut s, 2.0, |_| 0.0);
    assert_eq!(u.state(), UnitState::Ready);
    let left = ramp_load(&mut u, &mut s, 250.0 * 9.8, 1.0);
    assert!((s.stroke_m() - 0.0354).abs() < 2e-4, "{}", s.stroke_m());
    let r = run(&mut u, &mut s, 40.0, |_| 0.0);
    let left = left.expect("the filtered stroke leaves the deadband during the 1 s ramp");
    let fills = pulses(&r.fill);
    let vents = pulses(&r.vent);
    assert!(!fills.is_empty());
    assert!(
        (s.stroke_m() - 0.025).abs() <= 0.002,
        "ride height {} mm",
        s.stroke_m() * 1e3
    );
    assert!(!u.faults().is_active(FaultCode::LevellingTimeout));
    // Valve timing: every pulse ≥ 25 ms and ≤ 300 ms; ≥ 3 s between any two pulses.
    let mut all: Vec<(usize, usize)> = fills.iter().chain(vents.iter()).copied().collect();
    all.sort_unstable();
    for &(_, len) in &all {
        assert!((25..=300).contains(&len), "pulse {len} ms");
    }
    for w in all.windows(2) {
        let gap = w[1].0 - (w[0].0 + w[0].1);
        assert!(gap >= 3000, "off time {gap} ms");
    }
    // The first correction waits for the 1 s confirmation after the filtered stroke left
    // the deadband (decisions at 10 Hz: within 100 ms more).
    let first = 1000 + all[0].0;
    assert!(
        first >= left + 1000 && first <= left + 1100,
        "first pulse {first} ms, left {left} ms"
    );
    assert!(all.len() <= 8, "{} pulses", all.len());
    // Then it stays put.
    let r = run(&mut u, &mut s, 20.0, |_| 0.0);
    assert!(r.fill.iter().chain(r.vent.iter()).all(|&v| !v));
}

#[test]
fn unloading_vents() {
    let mut u = unit();
    let mut s = Strut::levelled(250.0 * 9.8);
    run(&mut u, &mut s, 2.0, |_| 0.0);
    ramp_load(&mut u, &mut s, 150.0 * 9.8, 1.0);
    let r = run(&mut u, &mut s, 40.0, |_| 0.0);
    assert!(!pulses(&r.vent).is_empty());
    assert!((s.stroke_m() - 0.025).abs() <= 0.002, "{}", s.stroke_m());
}

#[test]
fn bumps_and_vibration_are_ignored() {
    let mut u = unit();
    let mut s = Strut::levelled(250.0 * 9.8);
    // The thesis bump (10 mm, 1 − cos over 20 mm at 1.3 m/s = 15.4 ms) every 0.5 s for 60 s.
    let bump = |t: f64| {
        let tau = t % 0.5;
        let d = 0.02 / 1.3;
        if tau < d {
            0.005 * (1.0 - libm::cos(2.0 * core::f64::consts::PI * tau / d))
        } else {
            0.0
        }
    };
    let r = run(&mut u, &mut s, 60.0, bump);
    assert!(
        r.fill.iter().chain(r.vent.iter()).all(|&v| !v),
        "no valve for bumps"
    );
    // Nor does the filtered stroke stray: the levelling's 1 s low-pass (`filter_tau_s`) is
    // in its periodic steady state, each bump adding its area A = 5 mm × d (the mean of
    // 1 − cos is 1) that decays as e^(−t/τ). At the last sample, t = 0.499 s − d/2 after
    // the last bump's centre, the sum over all past bumps is
    // A/τ · e^(−t/τ) / (1 − e^(−0.5 s/τ)) ≈ 0.12 mm above the ride height.
    let d = 0.02 / 1.3;
    let t = 0.499 - d / 2.0;
    let expect = 0.005 * d * libm::exp(-t) / (1.0 - libm::exp(-0.5));
    let f = u.status().filtered_stroke_m - 0.025;
    assert!(
        (f - expect).abs() < 5e-6,
        "filtered stroke {f} m above the ride height, expected {expect} m"
    );
    // ±5 mm at 3 Hz (body mode) and ±3 mm at 22 Hz (wheel hop) for 60 s.
    let vib = |t: f64| {
        let w = 2.0 * core::f64::consts::PI;
        0.005 * libm::sin(w * 3.1 * t) + 0.003 * libm::sin(w * 22.0 * t)
    };
    let r = run(&mut u, &mut s, 60.0, vib);
    assert!(
        r.fill.iter().chain(r.vent.iter()).all(|&v| !v),
        "no valve for vibration"
    );
}

#[test]
fn empty_reservoir_times_out_and_reset_re_enables() {
    let mut u = unit();
    let mut s = Strut::levelled(150.0 * 9.8);
    s.reservoir_empty = true;
    run(&mut u, &mut s, 1.0, |_| 0.0);
    ramp_load(&mut u, &mut s, 250.0 * 9.8, 1.0);
    let mut t = 0.0;
    while !u.faults().is_active(FaultCode::LevellingTimeout) {
        run(&mut u, &mut s, 0.1, |_| 0.0);
        t += 0.1;
        assert!(t < 40.0, "times out");
    }
    // Confirmation (partly during the load ramp) + 30 s.
    assert!((30.0..32.0).contains(&t), "{t}");
    let r = run(&mut u, &mut s, 10.0, |_| 0.0);
    assert!(
        r.fill.iter().all(|&v| !v),
        "levelling off after the timeout"
    );
    // Refilled reservoir, reset: levelling works again.
    s.reservoir_empty = false;
    let i = UnitInputs::at_rest(s.stroke_m() / 0.005);
    u.step(
        &i,
        &UnitDemand {
            reset: true,
            ..UnitDemand::IDLE
        },
        DT,
    );
    assert!(!u.faults().is_active(FaultCode::LevellingTimeout));
    run(&mut u, &mut s, 40.0, |_| 0.0);
    assert!((s.stroke_m() - 0.025).abs() <= 0.002);
}

/// Four units held at fixed strokes (a standing vehicle whose strokes do not move): how
/// many ticks each unit's fill and vent valve is open over `seconds`, with the levelling in
/// `mode`. The pot reads 0.2 V per mm (thesis eq. 7.2: d = 5·V mm).
fn valve_ticks(
    mode: sdu_control::levelling::LevellingMode,
    strokes_mm: [f64; 4],
    seconds: f64,
) -> [(u32, u32); 4] {
    use sdu_control::vehicle::{VehicleController, VehicleInputs, VehicleParams};
    let mut v = VehicleController::new(VehicleParams {
        levelling_mode: mode,
        ..VehicleParams::THESIS
    })
    .expect("valid");
    let mut inputs = VehicleInputs::at_rest(5.0);
    for (u, s) in inputs.units.iter_mut().zip(strokes_mm) {
        u.pot_v = s / 5.0;
        // The thesis law (on-off skyhook) needs its accelerometer: reading no acceleration.
        u.accel_v = Some(sdu_control::conditioning::AccelParams::THESIS.zero_v);
    }
    let mut open = [(0, 0); 4];
    for _ in 0..(seconds / DT) as usize {
        let o = v.step(&inputs, DT);
        for (n, u) in open.iter_mut().zip(&o.units) {
            n.0 += u32::from(u.fill_valve);
            n.1 += u32::from(u.vent_valve);
        }
    }
    open
}

#[test]
fn body_levelling_leaves_a_twist_alone_and_levels_heave_pitch_and_roll() {
    use sdu_control::levelling::LevellingMode::{Body, Corner};
    // A twist: FL and RR 3 mm compressed, FR and RL 3 mm extended (beyond the 2 mm deadband).
    let twist = [28.0, 22.0, 22.0, 28.0];
    let corner = valve_ticks(Corner, twist, 6.0);
    // Each corner corrects its own stroke: FL and RR fill (sagging), FR and RL vent.
    for k in [0, 3] {
        assert!(
            corner[k].0 > 0 && corner[k].1 == 0,
            "corner {k}: {corner:?}"
        );
    }
    for k in [1, 2] {
        assert!(
            corner[k].1 > 0 && corner[k].0 == 0,
            "corner {k}: {corner:?}"
        );
    }
    // The body: the plane through a twist is flat, so no valve opens.
    assert_eq!(valve_ticks(Body, twist, 6.0), [(0, 0); 4]);
    // Heave (all 3 mm compressed): every unit fills, as in corner mode.
    let heave = valve_ticks(Body, [28.0; 4], 6.0);
    assert!(heave.iter().all(|&(f, v)| f > 0 && v == 0), "{heave:?}");
    // Pitch (front compressed, rear extended): the front fills, the rear vents.
    let pitch = valve_ticks(Body, [28.0, 28.0, 22.0, 22.0], 6.0);
    assert!(pitch[0].0 > 0 && pitch[1].0 > 0, "{pitch:?}");
    assert!(pitch[2].1 > 0 && pitch[3].1 > 0, "{pitch:?}");
    // A twist on top of a heave: the units level the heave only, all alike.
    let both = valve_ticks(Body, [31.0, 25.0, 25.0, 31.0], 6.0);
    assert!(both.iter().all(|&(f, v)| f > 0 && v == 0), "{both:?}");
    assert!(
        both.iter().all(|&(f, _)| f == both[0].0),
        "same plane error: {both:?}"
    );
}
