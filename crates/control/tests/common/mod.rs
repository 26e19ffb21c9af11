//! Shared test harness: a crude wheel plant per unit (throttle → torque, brakes, rolling
//! resistance, hall edges) so the vehicle controller can be run closed-loop.
#![allow(dead_code)]

use sdu_control::drive::Twist;
use sdu_control::{UnitState, VehicleController, VehicleInputs, VehicleOutputs, VehicleParams};
use sdu_hal::UnitOutputs;

pub const DT: f64 = 1e-3;
/// Pot voltage at the 25 mm ride height (eq. 7.2).
pub const POT_MID_V: f64 = 5.0;
/// Accelerometer output at rest (+1 g, z up) with the default sensor (±5 g over 0–10 V).
pub const ACCEL_1G_V: f64 = {
    let a = sdu_control::conditioning::AccelParams::THESIS;
    a.zero_v + 9.81 * a.sensitivity_v_per_m_s2
};

/// One wheel: ω' = 103·u − rolling − brakes, with no sign reversal from friction.
#[derive(Clone, Copy, Debug, Default)]
pub struct WheelPlant {
    pub omega_rad_s: f64,
    edges: f64,
    pub count: i32,
}

impl WheelPlant {
    /// Wheel acceleration per unit throttle [rad/s²] (14.2 N·m × 20 × 0.82 over
    /// 250 kg·0.095² m²).
    pub const GAIN: f64 = 14.2 * 20.0 * 0.82 / (250.0 * 0.095 * 0.095);
    /// Rolling resistance deceleration [rad/s²] (0.06·9.8 m/s² at r = 0.095 m).
    pub const ROLLING: f64 = 0.06 * 9.8 / 0.095;
    /// Brake LOW / HIGH deceleration [rad/s²] (assumed for the test).
    pub const BRAKE_LOW: f64 = 10.0;
    pub const BRAKE_HIGH: f64 = 30.0;

    pub fn step(&mut self, o: &UnitOutputs, dt: f64) {
        let powered = o.e_lock;
        let u = if powered {
            let s = if o.motor_reverse { -1.0 } else { 1.0 };
            s * (o.throttle_v / 10.0).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mut drag = Self::ROLLING;
        if powered && o.brake_low && o.throttle_v == 0.0 {
            drag += Self::BRAKE_LOW;
        }
        if powered && o.brake_high {
            drag += Self::BRAKE_HIGH;
        }
        let drive = Self::GAIN * u;
        let w = self.omega_rad_s;
        let mut next = w + drive * dt;
        // Friction opposes motion and cannot reverse it.
        let f = drag * dt;
        if next > f {
            next -= f;
        } else if next < -f {
            next += f;
        } else if drive.abs() <= drag {
            next = 0.0;
        }
        self.omega_rad_s = next;
        self.edges += next * dt * 24.0 * 20.0 / (2.0 * core::f64::consts::PI);
        let whole = self.edges.trunc();
        self.edges -= whole;
        self.count = self.count.wrapping_add(whole as i32);
    }
}

/// A vehicle controller with four wheel plants.
pub struct Harness {
    pub ctl: VehicleController,
    pub plants: [WheelPlant; 4],
    pub inputs: VehicleInputs,
    pub out: VehicleOutputs,
    pub t_s: f64,
}

impl Harness {
    pub fn new(p: VehicleParams) -> Self {
        let ctl = VehicleController::new(p).expect("valid parameters");
        Self {
            ctl,
            plants: [WheelPlant::default(); 4],
            inputs: {
                let mut i = VehicleInputs::at_rest(POT_MID_V);
                for u in i.units.iter_mut() {
                    u.accel_v = Some(ACCEL_1G_V);
                }
                i
            },
            out: VehicleOutputs {
                units: [UnitOutputs::OFF; 4],
            },
            t_s: 0.0,
        }
    }

    pub fn thesis() -> Self {
        Self::new(VehicleParams::THESIS)
    }

    /// One tick with `command` (None: nothing new this tick).
    pub fn tick(&mut self, command: Option<Twist>) {
        self.tick_dt(command, DT);
    }

    /// One tick with a given measured tick length `dt` (the plant still advances by `DT`).
    pub fn tick_dt(&mut self, command: Option<Twist>, dt: f64) {
        self.inputs.command = command;
        for (ui, p) in self.inputs.units.iter_mut().zip(self.plants.iter()) {
            ui.hall_count = p.count;
        }
        self.out = self.ctl.step(&self.inputs, dt);
        for (p, o) in self.plants.iter_mut().zip(self.out.units.iter()) {
            p.step(o, DT);
        }
        self.t_s += DT;
        self.inputs.start = false;
        self.inputs.stop = false;
        self.inputs.reset = false;
    }

    /// Tick for `seconds` sending `command` every 20 ms (50 Hz, like a ROS cmd_vel).
    pub fn run_for(&mut self, seconds: f64, command: Option<Twist>) {
        let n = (seconds / DT).round() as usize;
        for k in 0..n {
            let c = if k.is_multiple_of(20) { command } else { None };
            self.tick(c);
        }
    }

    /// Run until every unit is Ready (homing done), then press start.
    pub fn start(&mut self) {
        let mut n = 0;
        while self.ctl.status().unit_states.contains(&UnitState::Init) {
            self.tick(Some(Twist::ZERO));
            n += 1;
            assert!(n < 5000, "homing ends");
        }
        self.inputs.start = true;
        self.tick(Some(Twist::ZERO));
    }

    pub fn speeds(&self) -> [f64; 4] {
        [
            self.plants[0].omega_rad_s,
            self.plants[1].omega_rad_s,
            self.plants[2].omega_rad_s,
            self.plants[3].omega_rad_s,
        ]
    }

    pub fn state(&self) -> UnitState {
        self.ctl.status().state
    }
}
