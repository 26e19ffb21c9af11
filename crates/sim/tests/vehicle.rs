//! Full-vehicle twin against hand derivations: static load distribution, coast-down
//! momentum and energy, mecanum torque patterns, the floor twist of thesis objective 3, and
//! an allocation-free integration loop. Numbers are printed (`--nocapture`) and quoted in
//! `docs/vehicle.md`.

mod common;

use common::thesis_unit;
use sdu_sim::iso8608::{Iso8608Spec, RoughnessClass};
use sdu_sim::vehicle::{
    Corner, Floor, FloorFeature, InitialConditions, STATE_LEN, Suspension, VehicleModel,
    VehicleSignals, VehicleSim, VehicleSimOptions, VehicleTwinParams,
};

#[global_allocator]
static GLOBAL: sdu_testkit::CountingAllocator = sdu_testkit::CountingAllocator;

use sdu_testkit::allocations;

// ---------------------------------------------------------------------------------------

fn params() -> VehicleTwinParams {
    VehicleTwinParams::thesis_default(&thesis_unit())
}

fn oleo() -> Suspension {
    Suspension::default()
}

/// Least-squares slope of `y` over `x`.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

#[test]
fn the_twin_reads_the_units_values() {
    // The twin holds the unit; its contact and drive-train views are the unit's values.
    let p = params();
    let (u, mec, drive) = (thesis_unit(), p.mecanum(), p.drive());
    assert_eq!(p.unit, u);
    assert_eq!(mec.static_friction, u.wheel.static_friction);
    assert_eq!(mec.rolling_friction, u.wheel.rolling_friction);
    assert_eq!(drive.gearbox.ratio, u.drive.gearbox_ratio);
    assert_eq!(drive.gearbox.efficiency, u.drive.gearbox_efficiency);
    assert_eq!(drive.bus_voltage_v, u.drive.motor_voltage_v);
    // Body mass = vehicle mass − 4 × unsprung mass.
    assert_eq!(p.body_mass_kg(), 1000.0 - 4.0 * 30.0);
}

#[test]
fn static_loads_follow_the_lever_rule_and_the_body_stays_put() {
    let floor = Floor::flat();
    for suspension in [oleo(), Suspension::Rigid] {
        for cg_forward_m in [0.0, 0.03] {
            let mut p = params();
            p.unit.vehicle.cg_offset_x_m = cg_forward_m;
            let model = VehicleModel::new(&p, suspension, &floor).expect("model");
            let mut sim = VehicleSim::new(model, VehicleSimOptions::default()).expect("sim");
            let s0 = sim.signals();
            sim.advance_to(2.0).expect("integrates");
            let s = sim.signals();
            // Hand: W = m·g; front axle W·(L/2 + x)/L, split equally left/right (symmetric).
            let (m, g, l) = (1000.0, p.unit.gravity_m_s2, 1.2);
            let w = m * g;
            let front = 0.5 * w * (0.5 * l + cg_forward_m) / l;
            let rear = 0.5 * w * (0.5 * l - cg_forward_m) / l;
            let expect = [front, front, rear, rear];
            let sum: f64 = s.corners.iter().map(|c| c.contact_force_n).sum();
            assert!(
                (sum / w - 1.0).abs() < 1e-6,
                "{suspension:?} x_cg {cg_forward_m}: sum {sum} vs {w}"
            );
            let mut worst_rel: f64 = 0.0;
            for (c, e) in s.corners.iter().zip(expect) {
                let rel = (c.contact_force_n / e - 1.0).abs();
                worst_rel = worst_rel.max(rel);
                assert!(
                    rel < 1e-6,
                    "{suspension:?} x_cg {cg_forward_m}: {} vs {e}",
                    c.contact_force_n
                );
            }
            // No drift: pose unchanged to 1e-9 m / rad.
            let mut drift: f64 = 0.0;
            for k in 0..3 {
                drift = drift
                    .max((s.position_m[k] - s0.position_m[k]).abs())
                    .max((s.attitude_rad[k] - s0.attitude_rad[k]).abs());
            }
            assert!(
                drift < 1e-9,
                "{suspension:?} x_cg {cg_forward_m}: drift {drift}"
            );
            println!(
                "static {suspension:?} x_cg = {cg_forward_m} m: contact FL {:.3} FR {:.3} RL {:.3} RR {:.3} N (hand {front:.3}/{rear:.3}), worst relative error {worst_rel:.1e}, sum {sum:.6} N, pose drift over 2 s {drift:.1e}, pitch {:.3e} rad, body z {:.6} m",
                s.corners[0].contact_force_n,
                s.corners[1].contact_force_n,
                s.corners[2].contact_force_n,
                s.corners[3].contact_force_n,
                s.attitude_rad[1],
                s.position_m[2],
            );
        }
    }
}

#[test]
fn coast_down_loses_momentum_to_rolling_resistance_only() {
    let p = params();
    let floor = Floor::flat();
    let model = VehicleModel::new(&p, oleo(), &floor).expect("model");
    let y0 = model.initial_state_with(&InitialConditions {
        forward_velocity_m_s: 1.0,
        ..InitialConditions::default()
    });
    let j = model.wheel_spin_inertia_kg_m2();
    let r = p.unit.wheel.radius_m;
    let mut sim =
        VehicleSim::with_state(model, VehicleSimOptions::default(), 0.0, y0).expect("sim");
    let (m, g, crr) = (1000.0, p.unit.gravity_m_s2, p.mecanum().rolling_friction);
    let (mut t, mut p_vehicle, mut p_total, mut energy) = (vec![], vec![], vec![], vec![]);
    let dt = 1e-3;
    for k in 1..=1000 {
        sim.advance_to(k as f64 * dt).expect("integrates");
        let s = sim.signals();
        let spin: f64 = s.corners.iter().map(|c| j * c.wheel_speed_rad_s / r).sum();
        t.push(s.t_s);
        p_vehicle.push(m * s.velocity_m_s[0]);
        p_total.push(m * s.velocity_m_s[0] + spin);
        energy.push(
            sim.energy()
                .total_j()
                .expect("oleo and contact energies are known"),
        );
        assert!(s.position_m[1].abs() < 1e-9 && s.attitude_rad[2].abs() < 1e-9);
    }
    // Hand: the rollers resist only along their axes, the wheels spin down with the vehicle
    // (v = r·ω), rolling resistance Crr·N at each contact:
    //   d/dt(m·v + Σ J·ω/r) = −Crr·m·g,   m·dv/dt = −Crr·m·g · m/(m + 4·J/r²).
    let fit = |y: &[f64]| slope(&t[200..800], &y[200..800]);
    let dp_total = fit(&p_total);
    let dp_vehicle = fit(&p_vehicle);
    let hand_total = -crr * m * g;
    let hand_vehicle = hand_total * m / (m + 4.0 * j / (r * r));
    println!(
        "coast-down: d(m·v + ΣJω/r)/dt = {dp_total:.2} N (hand {hand_total:.2}), m·dv/dt = {dp_vehicle:.2} N (hand {hand_vehicle:.2}), J = {j:.4} kg·m²"
    );
    assert!((dp_total / hand_total - 1.0).abs() < 0.03, "{dp_total}");
    assert!(
        (dp_vehicle / hand_vehicle - 1.0).abs() < 0.03,
        "{dp_vehicle}"
    );
    // Energy never increases (to the integrator's rounding).
    let mut worst_rise: f64 = 0.0;
    for w in energy.windows(2) {
        worst_rise = worst_rise.max(w[1] - w[0]);
    }
    let lost = energy[0] - energy[energy.len() - 1];
    println!(
        "coast-down: energy {:.3} J -> {:.3} J over 1 s (lost {lost:.3} J), largest 1-ms rise {worst_rise:.3e} J",
        energy[0],
        energy[energy.len() - 1]
    );
    assert!(worst_rise <= 1e-6, "energy rose by {worst_rise} J");
    assert!(lost > 0.0);
}

#[test]
fn energy_is_conserved_when_nothing_dissipates() {
    // Linear strut without damping, undamped roller, no rolling resistance, frictionless
    // rollers: the only forces left are conservative (gravity, springs, the normal force on
    // the floor's slopes). Driving over a ramp and a plate under the left track with heave,
    // roll and yaw all moving, the total must stay constant: this checks that every floor
    // force enters through the exact Jacobian of the contact point.
    use sdu_model::floor::FloorProfile;
    let mut p = params();
    p.unit.coilover.damping_n_s_per_m = 0.0;
    p.unit.roller.contact_damping_n_s_per_m = 0.0;
    p.unit.wheel.rolling_friction = 0.0;
    // The declaration excludes a frictionless floor (μ > 0); the smallest positive μ
    // transmits forces far below the last bit of the others: no traction, as μ = 0.
    p.unit.wheel.static_friction = f64::MIN_POSITIVE;
    let floor = Floor::flat()
        .with(FloorFeature::ramp(0.9, 0.5, 0.01))
        .and_then(|f| {
            f.with(FloorFeature::track(
                FloorProfile::Sine {
                    start_m: 0.7,
                    amplitude_m: 0.003,
                    wavelength_m: 0.4,
                },
                0.4,
                0.1,
                0.1,
            ))
        })
        .expect("floor");
    let suspension = Suspension::Struts {
        concept: sdu_sim::Concept::Coilover,
        form: sdu_sim::Form::Physical,
    };
    let model = VehicleModel::new(&p, suspension, &floor).expect("model");
    let mut y0 = model.initial_state_with(&InitialConditions {
        forward_velocity_m_s: 1.0,
        lateral_velocity_m_s: 0.1,
        yaw_rate_rad_s: 0.2,
        ..InitialConditions::default()
    });
    y0[sdu_sim::vehicle::idx::Z] += 0.002;
    y0[sdu_sim::vehicle::idx::ROLL] += 0.002;
    let opts = VehicleSimOptions {
        tol: sdu_ode::Tolerances {
            rtol: 1e-9,
            atol: 1e-11,
        },
        h_max_s: floor.step_cap_s(1.0),
        ..VehicleSimOptions::default()
    };
    let mut sim = VehicleSim::with_state(model, opts, 0.0, y0).expect("sim");
    let e0 = sim
        .energy()
        .total_j()
        .expect("linear strut energy is known");
    let k0 = sim.energy().kinetic_j;
    let mut worst: f64 = 0.0;
    let mut contact_swing: f64 = 0.0;
    for k in 1..=150 {
        sim.advance_to(k as f64 * 0.01).expect("integrates");
        let e = sim.energy();
        worst = worst.max((e.total_j().expect("known") - e0).abs());
        contact_swing = contact_swing.max((e.kinetic_j - k0).abs());
    }
    let s = sim.signals();
    println!(
        "conservative run: x {:.3} m, z {:.4} m; kinetic energy swing {contact_swing:.3} J; total drift {worst:.2e} J of {e0:.1} J",
        s.position_m[0], s.position_m[2]
    );
    assert!(s.position_m[0] > 1.4, "drove over the ramp");
    assert!(contact_swing > 1.0, "the floor exchanged energy");
    assert!(worst < 1e-4, "energy drifted by {worst} J");
}

/// Torque pattern `coef` (scaled to `torque_n_m` on the largest) from rest for `duration_s`;
/// returns the final signals and the mean planar accelerations over [0.3, duration] s.
fn drive(
    coef: [f64; 4],
    torque_n_m: f64,
    duration_s: f64,
) -> (VehicleSignals, [f64; 3], Vec<VehicleSignals>) {
    let p = params();
    let floor = Floor::flat();
    let model = VehicleModel::new(&p, oleo(), &floor).expect("model");
    let mut sim = VehicleSim::new(model, VehicleSimOptions::default()).expect("sim");
    let big = coef.iter().fold(0.0_f64, |a, c| a.max(c.abs()));
    let mut u = sim.inputs();
    for (cmd, c) in u.motor_torque_cmd_n_m.iter_mut().zip(coef) {
        *cmd = torque_n_m * c / big;
    }
    sim.set_inputs(&u).expect("inputs");
    sim.advance_to(0.3).expect("integrates");
    let a = sim.signals();
    let mut samples = Vec::new();
    sim.advance_to_sampled(duration_s, 0.01, |s| samples.push(*s))
        .expect("integrates");
    let b = sim.signals();
    let dt = duration_s - 0.3;
    let mean = [
        (b.body_velocity_m_s[0] - a.body_velocity_m_s[0]) / dt,
        (b.body_velocity_m_s[1] - a.body_velocity_m_s[1]) / dt,
        (b.angular_velocity_rad_s[2] - a.angular_velocity_rad_s[2]) / dt,
    ];
    (b, mean, samples)
}

#[test]
fn mecanum_torque_patterns_move_the_vehicle_as_the_kinematics_say() {
    let p = params();
    let (m, g, crr) = (1000.0, p.unit.gravity_m_s2, p.mecanum().rolling_friction);
    let r = p.unit.wheel.radius_m;
    let (lx, ly) = (0.6, 0.4);
    let k = lx + ly;
    let floor = Floor::flat();
    let j = VehicleModel::new(&p, oleo(), &floor)
        .expect("model")
        .wheel_spin_inertia_kg_m2();
    // Inverse kinematics (ros2 mecanum_drive_controller), wheel speed per unit twist:
    // ω_FL = (vx − vy − k·ωz)/r, ω_FR = (vx + vy + k·ωz)/r, ω_RL = (vx + vy − k·ωz)/r,
    // ω_RR = (vx − vy + k·ωz)/r. The torque pattern of a motion is its speed pattern.
    let ik = |vx: f64, vy: f64, wz: f64| {
        [
            (vx - vy - k * wz) / r,
            (vx + vy + k * wz) / r,
            (vx + vy - k * wz) / r,
            (vx - vy + k * wz) / r,
        ]
    };
    let t_m = 2.0;
    let t_w = t_m * p.drive().gearbox.ratio * p.drive().gearbox.efficiency;
    let n = m * g / 4.0;

    // Forward: a = (4·T_w/r − Crr·m·g)/(m + 4·J/r²).
    let (s, a, _) = drive(ik(1.0, 0.0, 0.0), t_m, 1.5);
    let hand = (4.0 * t_w / r - crr * m * g) / (m + 4.0 * j / (r * r));
    println!(
        "forward: x {:.4} y {:.2e} m yaw {:.2e} rad; a {:.4} m/s² (hand {hand:.4})",
        s.position_m[0], s.position_m[1], s.attitude_rad[2], a[0]
    );
    assert!(s.position_m[0] > 0.1);
    assert!(s.position_m[1].abs() < 1e-6 * s.position_m[0]);
    assert!(s.attitude_rad[2].abs() < 1e-6);
    assert!((a[0] / hand - 1.0).abs() < 0.02, "{}", a[0]);
    // Load transfer from the CG height: ΔN = ∓m·a·h/(2·L) per front/rear wheel.
    let dn_hand = m * a[0] * p.unit.vehicle.cg_height_m / (2.0 * 1.2);
    let dn: Vec<f64> = s.corners.iter().map(|c| c.contact_force_n - n).collect();
    println!(
        "forward: load transfer ΔN FL {:+.1} FR {:+.1} RL {:+.1} RR {:+.1} N (hand ∓{dn_hand:.1})",
        dn[0], dn[1], dn[2], dn[3]
    );
    for (i, sign) in [-1.0, -1.0, 1.0, 1.0].into_iter().enumerate() {
        assert!(
            (dn[i] / (sign * dn_hand) - 1.0).abs() < 0.05,
            "{i}: {}",
            dn[i]
        );
    }

    // Lateral (+y): the same magnitude (each roller force has equal x and y parts).
    let (s, a, _) = drive(ik(0.0, 1.0, 0.0), t_m, 1.5);
    println!(
        "lateral: x {:.2e} y {:.4} m yaw {:.2e} rad; a_y {:.4} m/s² (hand {hand:.4})",
        s.position_m[0], s.position_m[1], s.attitude_rad[2], a[1]
    );
    assert!(s.position_m[1] > 0.1);
    assert!(s.position_m[0].abs() < 1e-6 * s.position_m[1]);
    assert!(s.attitude_rad[2].abs() < 1e-6);
    assert!((a[1] / hand - 1.0).abs() < 0.02, "{}", a[1]);

    // Rotation (+ωz): ψ̈ = (4·k·T_w/r − 4·Crr·N·ρ)/(I_zz + 4·J·k²/r²), ρ = |(lx, ly)|.
    // 1 s only: by 1.5 s the wheels pass 4600 rpm at the motor, where less than 2 N·m is
    // available (Table Q.1).
    let (s, a, samples) = drive(ik(0.0, 0.0, 1.0), t_m, 1.0);
    assert!(
        samples
            .iter()
            .all(|x| x.corners.iter().all(|c| !c.torque_limited))
    );
    let izz = 1000.0 * (1.6 * 1.6 + 1.0 * 1.0) / 12.0;
    let rho = f64::hypot(lx, ly);
    let hand_w = (4.0 * k * t_w / r - 4.0 * crr * n * rho) / (izz + 4.0 * j * k * k / (r * r));
    println!(
        "rotation: x {:.2e} y {:.2e} m yaw {:.4} rad; yaw accel {:.4} rad/s² (hand {hand_w:.4})",
        s.position_m[0], s.position_m[1], s.attitude_rad[2], a[2]
    );
    assert!(s.attitude_rad[2] > 0.1);
    assert!(s.position_m[0].abs() < 1e-6 && s.position_m[1].abs() < 1e-6);
    assert!((a[2] / hand_w - 1.0).abs() < 0.02, "{}", a[2]);

    // Diagonal (forward-left), FL and RR idle: along 45°,
    // a = (2·√2·T_w/r − Crr·m·g)/(m + 4·J/r²).
    let pattern = ik(1.0, 1.0, 0.0);
    assert_eq!((pattern[0], pattern[3]), (0.0, 0.0));
    let (s, a, _) = drive(pattern, t_m, 1.5);
    let heading = s.position_m[1].atan2(s.position_m[0]).to_degrees();
    let hand_d = (2.0 * 2f64.sqrt() * t_w / r - crr * m * g) / (m + 4.0 * j / (r * r));
    let a_d = a[0].hypot(a[1]);
    println!(
        "diagonal: x {:.4} y {:.4} m ({heading:.3}°), yaw {:.2e} rad; a {a_d:.4} m/s² (hand {hand_d:.4}); idle wheels {:.3} / {:.3} rad/s",
        s.position_m[0],
        s.position_m[1],
        s.attitude_rad[2],
        s.corners[0].wheel_speed_rad_s,
        s.corners[3].wheel_speed_rad_s
    );
    assert!(s.position_m[0] > 0.03 && s.position_m[1] > 0.03);
    assert!((heading - 45.0).abs() < 0.5, "{heading}");
    // A little yaw is physical: the diagonal acceleration transfers more load across the
    // 0.8 m track than along the 1.2 m wheelbase, so FR carries more than RL and the rolling
    // resistance of the pairs no longer balances about the CG.
    assert!(s.attitude_rad[2].abs() < 1e-3);
    assert!((a_d / hand_d - 1.0).abs() < 0.02, "{a_d}");

    // Asked for more than μ·N, the wheels slip: forward at 14 N·m (229.6 N·m at the wheel,
    // 2417 N forward, against μ·N·cos 45° = 1213 N). Hand: a = (4·μ·N/√2 − Crr·m·g)/m (the
    // wheels spin up freely, their inertia no longer loads the vehicle), while the motors
    // run up the motor curve (the available torque falls with speed).
    let mu = p.mecanum().static_friction;
    let model = VehicleModel::new(&p, oleo(), &floor).expect("model");
    let mut sim = VehicleSim::new(model, VehicleSimOptions::default()).expect("sim");
    let mut u = sim.inputs();
    u.motor_torque_cmd_n_m = [14.0; 4];
    sim.set_inputs(&u).expect("inputs");
    let mut samples = Vec::new();
    sim.advance_to_sampled(0.3, 2e-3, |s| samples.push(*s))
        .expect("integrates");
    let slipping: Vec<&VehicleSignals> = samples
        .iter()
        .filter(|x| x.t_s >= 0.01 && x.corners.iter().all(|c| c.slipping))
        .collect();
    let (t, v): (Vec<f64>, Vec<f64>) = slipping
        .iter()
        .map(|x| (x.t_s, x.body_velocity_m_s[0]))
        .unzip();
    let a_slip = slope(&t, &v);
    let hand_slip = (4.0 * mu * n / 2f64.sqrt() - crr * m * g) / m;
    let end = t.last().copied().unwrap_or(0.0);
    let s = &samples[samples.len() - 1];
    println!(
        "slip: all four wheels slip from 0.01 s to {end:.3} s, a {a_slip:.3} m/s² (hand {hand_slip:.3}); at 0.3 s utilisation {:.3}, motor {:.0} rpm, v {:.3} m/s",
        s.corners[0].traction_utilisation, s.corners[0].motor_speed_rpm, s.body_velocity_m_s[0]
    );
    assert!(end > 0.25, "slipping ended at {end} s");
    assert!((a_slip / hand_slip - 1.0).abs() < 0.02, "{a_slip}");
    // The spinning wheel has run up the motor curve to where the available torque balances
    // the saturated traction (≈ 7 N·m at ≈ 4200 rpm): the command is torque-limited.
    assert!(s.corners[0].torque_limited && s.corners[0].motor_speed_rpm > 4000.0);
}

/// Twist pad under FL rising by `height_m` from 0.1 s over 0.5 s; held to 2.5 s. Returns the
/// static contact force, the minimum over the run and the final one per corner.
fn twist(suspension: Suspension, height_m: f64) -> ([f64; 4], [f64; 4], [f64; 4], usize) {
    let p = params();
    let flat = Floor::flat();
    let probe = VehicleModel::new(&p, suspension, &flat).expect("model");
    let [x, y] = probe.corner_offset_m(Corner::Fl);
    let floor = Floor::flat()
        .with(FloorFeature::twist_under(x, y, height_m, 0.1, 0.5))
        .expect("floor");
    let model = VehicleModel::new(&p, suspension, &floor).expect("model");
    let n0 = model.static_contact_forces_n();
    let mut sim = VehicleSim::new(model, VehicleSimOptions::default()).expect("sim");
    let mut min = [f64::INFINITY; 4];
    sim.advance_to_sampled(2.5, 1e-3, |s| {
        for (m, c) in min.iter_mut().zip(s.corners.iter()) {
            *m = m.min(c.contact_force_n);
        }
    })
    .expect("integrates");
    let s = sim.signals();
    let last = core::array::from_fn(|i| s.corners[i].contact_force_n);
    (n0, min, last, sim.events().len())
}

#[test]
fn floor_twist_unloads_the_rigid_vehicle_but_not_the_suspended_one() {
    let p = params();
    let d = 0.01;
    // Hand: a rigid body on four equal springs k with one support raised by d keeps heave,
    // pitch and roll free; only the twist mode d/4·(1, −1, −1, 1) loads the springs:
    // ΔN = ±k·d/4. Suspended: k = series(strut gas spring, roller), the isothermal gas spring
    // n·p_abs·A_outer²/(A_inner·L) at the corner's static load W = (m/4 − m_u)·g (the load on
    // the outer bore, the gas under the floating piston in the inner cylinder; SPEC §2.4).
    let k_t = p.unit.roller.contact_stiffness_n_per_m;
    let a_outer = std::f64::consts::PI * p.unit.oleo.outer_radius_m.powi(2);
    let a_inner = std::f64::consts::PI * p.unit.oleo.inner_radius_m.powi(2);
    let w = (250.0 - 30.0) * p.unit.gravity_m_s2;
    let p_abs = w / a_outer + p.unit.atmosphere_abs_pa;
    let k_gas = p.unit.oleo.polytropic_exponent * p_abs * a_outer * a_outer
        / (a_inner * p.unit.oleo.gas_column_m);
    let k_s = 1.0 / (1.0 / k_gas + 1.0 / k_t);
    let signs = [1.0, -1.0, -1.0, 1.0];
    for h in [d, -d] {
        for (suspension, k) in [(Suspension::Rigid, k_t), (oleo(), k_s)] {
            let (n0, min, last, events) = twist(suspension, h);
            let hand = k * h / 4.0;
            println!(
                "twist {:+.0} mm {suspension:?}: static {:.1} N; min FL {:.1} FR {:.1} RL {:.1} RR {:.1} N; final ΔN FL {:+.1} FR {:+.1} RL {:+.1} RR {:+.1} N (hand ±{:.1}); events {events}",
                h * 1e3,
                n0[0],
                min[0],
                min[1],
                min[2],
                min[3],
                last[0] - n0[0],
                last[1] - n0[1],
                last[2] - n0[2],
                last[3] - n0[3],
                hand.abs()
            );
            let tol = if matches!(suspension, Suspension::Rigid) {
                0.02
            } else {
                0.08
            };
            for i in 0..4 {
                let dn = last[i] - n0[i];
                assert!(
                    (dn / (signs[i] * hand) - 1.0).abs() < tol,
                    "{suspension:?} {h}: corner {i} ΔN {dn} vs {}",
                    signs[i] * hand
                );
            }
            let worst = min.iter().fold(f64::INFINITY, |a, &b| a.min(b)) / n0[0];
            match suspension {
                // Half the static load gone from two wheels.
                Suspension::Rigid => assert!(worst < 0.55, "{worst}"),
                // All four keep contact (objective 3) and lose at most the quasi-static k·d/4
                // plus 25 % for the transient of the 0.5 s ramp. With the load on the outer
                // bore (SPEC §2.4) the gas spring is 1.8× stiffer than it was on the inner
                // cylinder, so k·d/4 is 12 % of the static load (it was under 10 %).
                _ => assert!(
                    worst > 1.0 - 1.25 * hand.abs() / n0[0] && events == 0,
                    "{worst} (hand loss {}), {events} events",
                    hand.abs() / n0[0]
                ),
            }
        }
    }
}

#[test]
fn iso8608_run_keeps_contact_and_allocates_nothing() {
    let p = params();
    let mut spec_l = Iso8608Spec::new(RoughnessClass::B, 11);
    let mut spec_r = Iso8608Spec::new(RoughnessClass::B, 12);
    spec_l.harmonics = 64; // keeps the debug-build test fast
    spec_r.harmonics = 64;
    let floor = Floor::flat()
        .with(FloorFeature::iso8608_from_specs(&spec_l, &spec_r, 0.4, -0.4).expect("iso"))
        .expect("floor");
    let model = VehicleModel::new(&p, oleo(), &floor).expect("model");
    let y0 = model.initial_state_with(&InitialConditions {
        forward_velocity_m_s: 1.3,
        ..InitialConditions::default()
    });
    let opts = VehicleSimOptions {
        h_max_s: floor.step_cap_s(1.3).min(5e-3),
        ..VehicleSimOptions::default()
    };
    let mut sim = VehicleSim::with_state(model, opts, 0.0, y0).expect("sim");
    // Rolling-resistance feed-forward: Crr·N·r/(i·η) per motor.
    let mut u = sim.inputs();
    u.motor_torque_cmd_n_m = [0.06 * 2450.0 * 0.095 / (20.0 * 0.82); 4];
    sim.set_inputs(&u).expect("inputs");
    sim.advance_to(0.05).expect("settles");
    let before = allocations();
    for k in 2..=30 {
        sim.advance_to(k as f64 * 0.025).expect("integrates");
    }
    let after = allocations();
    let s = sim.signals();
    println!(
        "iso8608 B: x {:.3} m at {:.3} m/s, contact {:.0}/{:.0}/{:.0}/{:.0} N, {} rhs evaluations, {} allocations",
        s.position_m[0],
        s.body_velocity_m_s[0],
        s.corners[0].contact_force_n,
        s.corners[1].contact_force_n,
        s.corners[2].contact_force_n,
        s.corners[3].contact_force_n,
        sim.stats().rhs_evals,
        after - before
    );
    assert_eq!(after - before, 0, "the integration loop allocated");
    assert!((s.body_velocity_m_s[0] - 1.3).abs() < 0.05);
    assert!(s.corners.iter().all(|c| c.in_contact));
}

#[test]
fn the_derivatives_alone_are_those_of_the_full_evaluation() {
    // The integrator's right-hand side (`derivatives`, no signals) and the recorded
    // evaluation (`evaluate`) are one body: bit-identical derivatives for every suspension,
    // at states away from equilibrium, driving, with the wheels spinning and on a rough floor.
    let p = params();
    let floor = Floor::flat()
        .with(
            FloorFeature::iso8608(RoughnessClass::C, 3, 8608, 0.4, -0.4)
                .expect("iso floor")
                .tabulated(-2.0, 20.0),
        )
        .expect("floor");
    for suspension in [
        oleo(),
        Suspension::Rigid,
        Suspension::Struts {
            concept: sdu_sim::Concept::Coilover,
            form: sdu_sim::Form::Physical,
        },
    ] {
        let mut model = VehicleModel::new(&p, suspension, &floor).expect("model");
        let mut u = model.inputs();
        u.motor_torque_cmd_n_m = [3.0, -2.0, 5.0, 1.5];
        model.set_inputs(&u).expect("inputs");
        let mut y = model.initial_state_with(&InitialConditions {
            forward_velocity_m_s: 1.1,
            lateral_velocity_m_s: 0.2,
            yaw_rate_rad_s: 0.3,
            ..InitialConditions::default()
        });
        for (k, v) in y.iter_mut().enumerate() {
            *v += 1e-4 * ((k as f64) * 0.7).sin();
        }
        let (mut full, mut alone) = ([0.0; STATE_LEN], [f64::NAN; STATE_LEN]);
        let sig = model.evaluate(0.37, &y, &mut full);
        model.derivatives(0.37, &y, &mut alone);
        assert!(sig.corners.iter().all(|c| c.contact_force_n.is_finite()));
        for k in 0..STATE_LEN {
            assert_eq!(
                full[k].to_bits(),
                alone[k].to_bits(),
                "{suspension:?} state {k}"
            );
        }
    }
}
