//! The orifice plunger actuator (thesis §7.2.1, App. M, N, O; SPEC §1): a Sanyo Denki
//! SS2421 stepper on a 2 mm lead screw drives a plunger that narrows the orifice.
//!
//! - **Orifice law** (SPEC §1, assumed): area linear from the full `π·r_o²` at plunger position
//!   0 to `min_area_fraction` of it at full travel; never closed.
//! - **Kinematics**: one full step moves the plunger `lead / steps_per_rev` (10 µm), so the
//!   2.5 mm travel is 250 steps.
//! - **Load model** (explicit, App. M plus one term the thesis missed):
//!   `F = C_D·½·ρ·v²·A_head + (m_motor + m_plunger)·g + p_gas,gauge·A_rod`, with the fluid
//!   velocity v taken as the strut stroke rate (App. M's approximation, kept and marked:
//!   the jet in the orifice is A_p/A_o times faster), C_D = 1.1, head Ø 24 mm (App. M), the
//!   rod through the floating piston Ø 5 mm (the MWC20-5-5 coupling bore, §7.2.1; assumed)
//!   loaded by the gas pressure.
//! - **Lead-screw torque** to raise the load, Shigley's power-screw formula
//!   `T = F·d_m/2·(l + π·f·d_m)/(π·d_m − f·l)`, `d_m = d − p/2` (eq. M.10–M.12; the thesis
//!   printed `+ f·l` in the denominator and then multiplied by (1 + 0.42) — see `sdu design`).
//! - **Motor**: pull-out torque `T_po(f) = T_hold·(1 − f/f_0)` falling linearly from the
//!   holding torque at standstill to zero at `f_0` (assumed: the datasheet curve, Fig. N.1,
//!   is not in the text). Each tick the drive accepts the commanded pulses if
//!   `T_load + J·α ≤ T_po(f)`; otherwise the motor stalls, the pulses are lost and the
//!   driver's alarm output latches until `enable` is dropped (BS1D200P10 behaviour, App. O).
//!   Disabled, the screw is self-locking (f = 0.35 > tan of the lead angle), so the plunger
//!   holds its position.

use core::f64::consts::PI;

use sdu_params::Params;

/// Parameters of the plunger actuator.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlungerParams {
    /// Lead-screw lead.
    #[param(
        default = 0.002,
        key = "plunger.lead_m",
        unit = "m/rev",
        range = "[1e-5, 0.1]",
        source = "thesis App. M"
    )]
    pub lead_m: f64,
    /// Lead-screw major diameter.
    #[param(
        default = 0.01,
        key = "plunger.screw_major_diameter_m",
        unit = "m",
        range = "(0, 0.1]",
        source = "thesis App. M"
    )]
    pub screw_major_diameter_m: f64,
    /// Thread friction coefficient.
    #[param(
        default = 0.35,
        key = "plunger.screw_friction",
        unit = "-",
        range = "[0, 1]",
        source = "thesis App. M"
    )]
    pub screw_friction: f64,
    /// Plunger travel from full to minimum orifice area.
    #[param(
        default = 0.0025,
        key = "plunger.travel_m",
        unit = "m",
        range = "[1e-5, 0.1]",
        source = "SPEC §1; law assumed"
    )]
    pub travel_m: f64,
    /// Orifice area at full travel over full area.
    #[param(
        default = 0.1,
        key = "plunger.min_area_fraction",
        unit = "-",
        range = "[0.01, 0.99]",
        source = "SPEC §1; assumed"
    )]
    pub min_area_fraction: f64,
    /// Full steps per revolution.
    #[param(
        default = 200.0,
        key = "stepper.steps_per_rev",
        integer,
        unit = "steps/rev",
        range = "[1, 100000]",
        source = "thesis App. N"
    )]
    pub steps_per_rev: f64,
    /// Holding torque.
    #[param(
        default = 0.083,
        key = "stepper.holding_torque_n_m",
        unit = "N·m",
        range = "(0, 100]",
        source = "thesis App. N"
    )]
    pub holding_torque_n_m: f64,
    /// Maximum step rate.
    #[param(
        default = 2000.0,
        key = "stepper.max_rate_steps_per_s",
        unit = "steps/s",
        range = "[1, 1e6]",
        source = "assumed"
    )]
    pub max_rate_steps_per_s: f64,
    /// Pulse-generator acceleration ramp.
    #[param(
        default = 20000.0,
        key = "stepper.accel_steps_per_s2",
        unit = "steps/s²",
        range = "(0, 1e8]",
        source = "assumed"
    )]
    pub accel_steps_per_s2: f64,
    /// Step rate where the pull-out torque reaches zero.
    #[param(
        default = 4000.0,
        key = "stepper.pull_out_zero_rate_steps_per_s",
        unit = "steps/s",
        range = "(0, 1e6]",
        source = "assumed: Fig. N.1 not in text"
    )]
    pub pull_out_zero_rate_steps_per_s: f64,
    /// Rotor inertia.
    #[param(
        default = 0.015e-4,
        key = "stepper.inertia_kg_m2",
        unit = "kg·m²",
        range = "[0, 1]",
        source = "thesis App. N Table N.1"
    )]
    pub inertia_kg_m2: f64,
    /// Moving plunger mass.
    #[param(
        default = 0.12,
        key = "plunger.mass_kg",
        unit = "kg",
        range = "[0, 100]",
        source = "thesis App. M eq. M.8"
    )]
    pub plunger_mass_kg: f64,
    /// Motor mass moved with the plunger.
    #[param(
        default = 0.086,
        key = "stepper.mass_kg",
        unit = "kg",
        range = "[0, 100]",
        source = "thesis App. N, eq. M.7"
    )]
    pub motor_mass_kg: f64,
    /// Plunger head diameter (drag area).
    #[param(
        default = 0.024,
        key = "plunger.head_diameter_m",
        unit = "m",
        range = "[0, 0.5]",
        source = "thesis App. M"
    )]
    pub head_diameter_m: f64,
    /// Drag coefficient of the head.
    #[param(
        default = 1.1,
        key = "plunger.drag_coefficient",
        unit = "-",
        range = "[0, 10]",
        source = "thesis App. M Table M.1"
    )]
    pub drag_coefficient: f64,
    /// Rod diameter loaded by the gas pressure.
    #[param(
        default = 0.005,
        key = "plunger.rod_diameter_m",
        unit = "m",
        range = "[0, 0.1]",
        source = "assumed: MWC20-5-5 coupling bore"
    )]
    pub rod_diameter_m: f64,
}

impl PlungerParams {
    /// Linear plunger travel per full step \[m\].
    pub fn step_m(&self) -> f64 {
        self.lead_m / self.steps_per_rev
    }
    /// Travel in steps (rounded down).
    pub fn travel_steps(&self) -> i64 {
        crate::math::floor(self.travel_m / self.step_m() + 1e-9) as i64
    }
    /// Orifice area fraction at `position_steps` (clamped to the travel).
    pub fn area_fraction(&self, position_steps: i64) -> f64 {
        let x = (position_steps as f64 * self.step_m() / self.travel_m).clamp(0.0, 1.0);
        1.0 - (1.0 - self.min_area_fraction) * x
    }
    /// Axial load on the plunger \[N\] (module docs) at fluid velocity `v_m_s` and gas gauge
    /// pressure `p_gas_gauge_pa`.
    pub fn load_n(
        &self,
        v_m_s: f64,
        p_gas_gauge_pa: f64,
        oil_density_kg_m3: f64,
        gravity_m_s2: f64,
    ) -> f64 {
        let a_head = PI * self.head_diameter_m * self.head_diameter_m / 4.0;
        let a_rod = PI * self.rod_diameter_m * self.rod_diameter_m / 4.0;
        self.drag_coefficient * 0.5 * oil_density_kg_m3 * v_m_s * v_m_s * a_head
            + (self.motor_mass_kg + self.plunger_mass_kg) * gravity_m_s2
            + p_gas_gauge_pa.max(0.0) * a_rod
    }
    /// Motor torque to raise `load_n` through the screw [N·m] (Shigley).
    pub fn screw_torque_n_m(&self, load_n: f64) -> f64 {
        let dm = self.screw_major_diameter_m - self.lead_m / 2.0;
        let (l, f) = (self.lead_m, self.screw_friction);
        load_n * dm / 2.0 * (l + PI * f * dm) / (PI * dm - f * l)
    }
    /// Pull-out torque at `rate_steps_per_s` [N·m].
    pub fn pull_out_torque_n_m(&self, rate_steps_per_s: f64) -> f64 {
        self.holding_torque_n_m
            * (1.0 - crate::math::fabs(rate_steps_per_s) / self.pull_out_zero_rate_steps_per_s)
                .max(0.0)
    }
    /// Highest step rate the motor can hold against `load_n` at zero acceleration [steps/s].
    pub fn max_rate_against_n(&self, load_n: f64) -> f64 {
        let t = self.screw_torque_n_m(load_n);
        (self.pull_out_zero_rate_steps_per_s * (1.0 - t / self.holding_torque_n_m)).max(0.0)
    }
}

/// Inputs of the stepper driver for one tick (the PLC's pulse train, direction, enable).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepCommand {
    /// Pulses in this tick.
    pub pulses: u32,
    /// Pulse-train frequency [steps/s] (what a PLC pulse-train output is set to; the pulses
    /// of a tick are an integer sample of it).
    pub rate_steps_per_s: f64,
    /// True: towards smaller orifice area (positive steps).
    pub closing: bool,
    /// Driver enabled (power to the windings).
    pub enable: bool,
}

/// State of the stepper + plunger.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlungerDrive {
    /// Position \[steps\] from the full-open end.
    pub position_steps: i64,
    /// Step rate of the last tick (signed, + closing) [steps/s].
    pub rate_steps_per_s: f64,
    /// Alarm output (stall or travel end), latched until the driver is disabled.
    pub alarm: bool,
    /// Pulses lost to stalls since the start.
    pub lost_pulses: u64,
}

impl PlungerDrive {
    /// Advance one tick of `dt_s` with `cmd` against the plunger `load_n`.
    pub fn tick(&mut self, p: &PlungerParams, cmd: StepCommand, dt_s: f64, load_n: f64) {
        if !cmd.enable {
            self.alarm = false; // disabling resets the driver alarm
            self.rate_steps_per_s = 0.0;
            return;
        }
        let sign = if cmd.closing { 1.0 } else { -1.0 };
        let rate = sign * crate::math::fabs(cmd.rate_steps_per_s);
        let accel = (rate - self.rate_steps_per_s) / dt_s;
        let alpha = accel * 2.0 * PI / p.steps_per_rev;
        let need = p.screw_torque_n_m(load_n) + p.inertia_kg_m2 * crate::math::fabs(alpha);
        let target = self.position_steps + sign as i64 * i64::from(cmd.pulses);
        let beyond = target < 0 || target > p.travel_steps();
        if self.alarm || cmd.pulses > 0 && (need > p.pull_out_torque_n_m(rate) || beyond) {
            self.alarm = true;
            self.lost_pulses += u64::from(cmd.pulses);
            self.rate_steps_per_s = 0.0;
            return;
        }
        self.position_steps = target;
        self.rate_steps_per_s = rate;
    }
}

/// A trapezoidal pulse generator: moves towards a target position with a step-rate limit
/// and an acceleration ramp, emitting whole pulses per tick (the PLC's pulse-train output).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PulseGenerator {
    /// Target position \[steps\].
    pub target_steps: i64,
    /// Planned position (may run ahead of the motor if it stalls) \[steps\].
    pub planned_steps: f64,
    /// Planned signed rate [steps/s].
    pub rate_steps_per_s: f64,
}

impl PulseGenerator {
    /// The command for the next tick of `dt_s`.
    pub fn next(&mut self, max_rate: f64, accel: f64, dt_s: f64) -> StepCommand {
        let remaining = self.target_steps as f64 - self.planned_steps;
        let dir = if remaining > 0.0 { 1.0 } else { -1.0 };
        let v = self.rate_steps_per_s;
        // Speed allowed by the distance left (decelerate to stop at the target).
        let v_stop = crate::math::sqrt(2.0 * accel * crate::math::fabs(remaining));
        let v_goal = if remaining == 0.0 {
            0.0
        } else {
            dir * max_rate.min(v_stop)
        };
        let dv = (v_goal - v).clamp(-accel * dt_s, accel * dt_s);
        let mut v_new = v + dv;
        let mut step = v_new * dt_s;
        // Pulse-train frequency during this tick (kept for the landing tick, where the plan
        // stops at the target).
        let mut tick_rate = crate::math::fabs(v_new);
        if crate::math::fabs(step) >= crate::math::fabs(remaining) {
            // Land exactly on the (whole-step) target and stop.
            step = remaining;
            tick_rate = crate::math::fabs(v);
            v_new = 0.0;
        }
        // A pulse is emitted when the planned position crosses a whole step (floor when
        // closing, ceiling when opening), so the motor never runs ahead of the plan.
        let whole = |x: f64| {
            if step >= 0.0 {
                crate::math::floor(x + 1e-9)
            } else {
                -crate::math::floor(-x + 1e-9)
            }
        };
        let before = whole(self.planned_steps);
        self.planned_steps += step;
        self.rate_steps_per_s = v_new;
        let pulses = (whole(self.planned_steps) - before) as i64;
        StepCommand {
            pulses: pulses.unsigned_abs() as u32,
            rate_steps_per_s: tick_rate,
            closing: pulses >= 0,
            enable: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn thesis() -> PlungerParams {
        PlungerParams {
            lead_m: 0.002,
            screw_major_diameter_m: 0.01,
            screw_friction: 0.35,
            travel_m: 0.0025,
            min_area_fraction: 0.1,
            steps_per_rev: 200.0,
            holding_torque_n_m: 0.083,
            max_rate_steps_per_s: 2000.0,
            accel_steps_per_s2: 20_000.0,
            pull_out_zero_rate_steps_per_s: 4000.0,
            inertia_kg_m2: 0.015e-4,
            plunger_mass_kg: 0.12,
            motor_mass_kg: 0.086,
            head_diameter_m: 0.024,
            drag_coefficient: 1.1,
            rod_diameter_m: 0.005,
        }
    }

    #[test]
    fn orifice_law_and_travel() {
        let p = thesis();
        assert_eq!(p.travel_steps(), 250);
        assert!((p.area_fraction(0) - 1.0).abs() < 1e-15);
        assert!((p.area_fraction(250) - 0.1).abs() < 1e-12);
        assert!((p.area_fraction(125) - 0.55).abs() < 1e-12);
        assert!(
            (p.area_fraction(400) - 0.1).abs() < 1e-12,
            "clamped, never closed"
        );
    }

    #[test]
    fn app_m_load_and_torque() {
        let p = thesis();
        // App. M: drag 1.94 N at 3 m/s (with its A = 4.52e-4 m²) + weights 0.84 + 1.18 N.
        let f = p.load_n(3.0, 0.0, 868.0, 9.8);
        assert!((f - 3.96).abs() < 0.01, "{f}");
        // Shigley with the minus sign: 3.96 N -> 7.69e-3 N·m (the thesis' '+ f·l' gives 7.32e-3).
        let t = p.screw_torque_n_m(3.96);
        assert!((t - 7.69e-3).abs() < 0.01e-3, "{t}");
    }

    #[test]
    fn full_travel_time_at_the_rate_limit_is_the_trapezoid_time() {
        let p = thesis();
        let mut g = PulseGenerator {
            target_steps: 250,
            ..Default::default()
        };
        let mut d = PlungerDrive::default();
        let dt = 1e-4;
        let mut t = 0.0;
        while d.position_steps < 250 && t < 1.0 {
            let c = g.next(p.max_rate_steps_per_s, p.accel_steps_per_s2, dt);
            d.tick(&p, c, dt, p.load_n(0.0, 6.4e5, 868.0, 9.8));
            t += dt;
        }
        assert!(!d.alarm);
        // Trapezoid: t = d/v + v/a = 250/2000 + 2000/20000 = 0.225 s. The generator plans
        // tick by tick (it takes the stopping speed from the distance left at the start of
        // each tick), which arrives up to ~2 % early.
        assert!((t - 0.225).abs() < 5e-3, "{t}");
    }

    #[test]
    fn too_fast_a_command_stalls_and_raises_the_alarm_until_disabled() {
        let p = thesis();
        let load = p.load_n(0.0, 6.4e5, 868.0, 9.8);
        let v_max = p.max_rate_against_n(load);
        assert!(v_max > p.max_rate_steps_per_s && v_max < p.pull_out_zero_rate_steps_per_s);
        let mut d = PlungerDrive::default();
        let dt = 1e-3;
        // Ramp gently to 1.2 × the motor's limit: the alarm must come on.
        let mut rate = 0.0;
        while rate < 1.2 * v_max {
            rate += 50.0;
            let c = StepCommand {
                pulses: (rate * dt) as u32,
                rate_steps_per_s: rate,
                closing: true,
                enable: true,
            };
            d.tick(&p, c, dt, load);
            if d.position_steps >= 200 {
                d.position_steps = 0; // keep inside the travel for this test
            }
        }
        assert!(
            d.alarm,
            "a {rate} steps/s command above {v_max} steps/s must stall"
        );
        let held = d.position_steps;
        d.tick(
            &p,
            StepCommand {
                pulses: 1,
                rate_steps_per_s: 1000.0,
                closing: true,
                enable: true,
            },
            dt,
            load,
        );
        assert!(d.alarm && d.position_steps == held, "latched");
        d.tick(
            &p,
            StepCommand {
                enable: false,
                ..StepCommand::default()
            },
            dt,
            load,
        );
        assert!(!d.alarm, "disable resets");
    }
}
