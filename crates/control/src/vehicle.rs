//! The vehicle controller: four units, command handling, twist limits, mecanum kinematics,
//! wheel-speed saturation, odometry, vehicle faults and the run request.
//!
//! Per tick ([`VehicleController::step`]): check `dt`; edges of start/stop/reset; command
//! (fresh, timed out or invalid); vehicle fault conditions; every unit's `sense`; the
//! combined reaction; the run request; at the drive rate the motion chain
//! `command → clamp (1.3 m/s, or 0.3 m/s degraded) → ramp (0.65 m/s²) → inverse
//! kinematics → wheel saturation (all wheels together) → wheel targets` and odometry; every
//! unit's `act` with its wheel target and the combined reaction.

use sdu_hal::{UnitInputs, UnitOutputs};

use crate::config::ControlParams;
use crate::drive::{
    MecanumGeometry, Odometry, Twist, TwistLimits, TwistRamp, clamp_twist, saturate_wheels,
};
use crate::fault::{FaultCode, FaultSet, Reaction};
use crate::levelling::{LevellingMode, fit_body_plane};
use crate::plant_values::PlantValues;
use crate::rates::{LoopTimer, Rates};
use crate::supervisor::UnitState;
use crate::unit::{UnitController, UnitDemand, UnitParams};
use crate::{ConfigError, Group, Inconsistency, Rule, check_declared, check_leaf, check_range};
pub use sdu_hal::PlcLink;

/// Vehicle parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleParams {
    /// Loop rates (the single tick counter lives in the vehicle controller).
    pub rates: Rates,
    /// Mecanum geometry.
    pub geometry: MecanumGeometry,
    /// Twist limits.
    pub limits: TwistLimits,
    /// No valid command for this long → controlled stop \[s\]: 0.5. Issue default, assumed
    /// (the ros2_controllers `mecanum_drive_controller` also has a reference timeout).
    pub command_timeout_s: f64,
    /// The four units, FL, FR, RL, RR.
    pub units: [UnitParams; 4],
    /// What the levelling holds: each unit's stroke, or the body plane fitted to all
    /// (`control.levelling.mode`).
    pub levelling_mode: LevellingMode,
}

impl VehicleParams {
    /// The thesis vehicle: four identical thesis units, from the declared defaults
    /// ([`ControlParams::THESIS`] and [`PlantValues::THESIS`]).
    pub const THESIS: Self = Self::from_control(&ControlParams::THESIS, &PlantValues::THESIS);

    /// Check ranges and consistency.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_declared(Group::Plant, &self.geometry)?;
        let l = &self.limits;
        check_declared(Group::Limits, l)?;
        check_leaf(
            Group::Plant,
            PlantValues::KEYS.max_speed_m_s,
            l.max_speed_m_s,
        )?;
        check_range(Rule::LimitsAccel, l.accel_m_s2, 1e-3, 10.0)?;
        check_range(
            Rule::LimitsDegradedSpeed,
            l.degraded_speed_m_s,
            0.0,
            l.max_speed_m_s,
        )?;
        check_leaf(
            Group::Control,
            ControlParams::KEYS.command_timeout_s,
            self.command_timeout_s,
        )?;
        for u in &self.units {
            u.validate()?;
            if u.rates != self.rates {
                return Err(ConfigError::Inconsistent {
                    what: Inconsistency::UnitRates,
                });
            }
        }
        Ok(())
    }
}

impl VehicleParams {
    /// The vehicle parameters: four identical units ([`UnitParams::from_control`]) from the
    /// controller's parameters and the unit's hardware values (no allocation: `const`).
    /// Check them with [`VehicleParams::validate`].
    pub const fn from_control(control: &ControlParams, plant: &PlantValues) -> Self {
        let mut limits = control.limits;
        limits.max_speed_m_s = plant.max_speed_m_s;
        limits.accel_m_s2 = plant.max_speed_m_s / plant.accel_time_s;
        VehicleParams {
            rates: control.rates,
            geometry: plant.geometry,
            limits,
            command_timeout_s: control.command_timeout_s,
            units: [UnitParams::from_control(control, plant); 4],
            levelling_mode: control.levelling.mode,
        }
    }
}

/// One tick's vehicle inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleInputs {
    /// The four units' input frames, FL, FR, RL, RR.
    pub units: [UnitInputs; 4],
    /// A command received this tick (`None`: nothing new). Body twist, REP 103.
    pub command: Option<Twist>,
    /// The e-stop chain is open (monitoring contact of the safety relay).
    pub estop: bool,
    /// Start request (acted on at its rising edge).
    pub start: bool,
    /// Stop request (rising edge): controlled stop, run request cleared.
    pub stop: bool,
    /// Fault reset request (rising edge).
    pub reset: bool,
    /// The PLC's supervision of the link, as the link judged it (none without a PLC).
    pub plc: PlcLink,
    /// The unit frames were read this tick (false: the I/O exchanges at a lower rate and
    /// these are the last ones read; see `UnitController::sense`).
    pub fresh: bool,
}

impl VehicleInputs {
    /// Four units at rest at `pot_v`, nothing else.
    pub const fn at_rest(pot_v: f64) -> Self {
        Self {
            units: [UnitInputs::at_rest(pot_v); 4],
            command: None,
            estop: false,
            start: false,
            stop: false,
            reset: false,
            plc: PlcLink::HEALTHY,
            fresh: true,
        }
    }
}

/// One tick's vehicle outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleOutputs {
    /// The four units' output frames, FL, FR, RL, RR.
    pub units: [UnitOutputs; 4],
}

/// What the vehicle reports after each tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleStatus {
    /// The tick just run.
    pub tick: u64,
    /// The most severe unit state.
    pub state: UnitState,
    /// The combined reaction.
    pub reaction: Reaction,
    /// The run request.
    pub run: bool,
    /// The last valid command.
    pub command: Twist,
    /// The limited, ramped twist reference.
    pub twist_reference: Twist,
    /// Wheel-speed targets \[rad/s\], FL, FR, RL, RR.
    pub wheel_targets_rad_s: [f64; 4],
    /// The factor the wheel saturation applied (1 = none).
    pub saturation_scale: f64,
    /// Odometry.
    pub odometry: Odometry,
    /// Overruns counted.
    pub overruns: u32,
    /// The unit states, FL, FR, RL, RR.
    pub unit_states: [UnitState; 4],
}

/// The vehicle controller (no allocation; its size is reported in `docs/controller.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleController {
    rates: Rates,
    geometry: MecanumGeometry,
    limits: TwistLimits,
    command_timeout_s: f64,
    levelling_mode: LevellingMode,
    units: [UnitController; 4],
    faults: FaultSet,
    timer: LoopTimer,
    tick: u64,
    ramp: TwistRamp,
    held_target: Twist,
    held_accel: f64,
    odometry: Odometry,
    command: Twist,
    since_command_s: f64,
    command_invalid: bool,
    run: bool,
    prev_start: bool,
    prev_stop: bool,
    prev_reset: bool,
    drive_acc_s: f64,
    max_wheel_rad_s: f64,
    status: VehicleStatus,
}

impl VehicleController {
    /// A vehicle with four units in `Init`, after checking the parameters.
    pub fn new(p: VehicleParams) -> Result<Self, ConfigError> {
        p.validate()?;
        let mut units = [UnitController::new(p.units[0])?; 4];
        for (u, up) in units.iter_mut().zip(p.units.iter()).skip(1) {
            *u = UnitController::new(*up)?;
        }
        let max_wheel_rad_s = p
            .units
            .iter()
            .map(|u| u.wheel.max_wheel_speed_rad_s)
            .fold(f64::INFINITY, f64::min);
        Ok(Self {
            rates: p.rates,
            geometry: p.geometry,
            limits: p.limits,
            command_timeout_s: p.command_timeout_s,
            levelling_mode: p.levelling_mode,
            units,
            faults: FaultSet::new(),
            timer: LoopTimer::new(),
            tick: 0,
            ramp: TwistRamp::new(),
            held_target: Twist::ZERO,
            held_accel: p.limits.stop_decel_m_s2,
            odometry: Odometry::new(),
            command: Twist::ZERO,
            since_command_s: f64::INFINITY,
            command_invalid: false,
            run: false,
            prev_start: false,
            prev_stop: false,
            prev_reset: false,
            drive_acc_s: 0.0,
            max_wheel_rad_s,
            status: VehicleStatus {
                tick: 0,
                state: UnitState::Init,
                reaction: Reaction::None,
                run: false,
                command: Twist::ZERO,
                twist_reference: Twist::ZERO,
                wheel_targets_rad_s: [0.0; 4],
                saturation_scale: 1.0,
                odometry: Odometry::new(),
                overruns: 0,
                unit_states: [UnitState::Init; 4],
            },
        })
    }

    /// With `control.levelling.mode = body`: the body plane fitted to the units' ride-height
    /// errors (as filtered up to the last tick; the filter's 1 s constant makes a tick's
    /// lag nothing), evaluated at each unit; `None` in corner mode, or when fewer than three
    /// units have a trusted stroke (each unit then levels its own).
    fn body_levelling_errors(&self) -> Option<[f64; 4]> {
        if self.levelling_mode != LevellingMode::Body {
            return None;
        }
        let (a, b) = (0.5 * self.geometry.wheelbase_m, 0.5 * self.geometry.track_m);
        // FL, FR, RL, RR in the body frame (x forward, y left).
        let x_m = [a, a, -a, -a];
        let y_m = [b, -b, b, -b];
        let own = [
            self.units[0].levelling_error_m(),
            self.units[1].levelling_error_m(),
            self.units[2].levelling_error_m(),
            self.units[3].levelling_error_m(),
        ];
        let e_m = own.map(|e| e.unwrap_or(f64::NAN));
        let mut fitted = [0.0; 4];
        fit_body_plane(&x_m, &y_m, &e_m, &own.map(|e| e.is_some()), &mut fitted).then_some(fitted)
    }

    /// One tick: `inputs` read this tick, `dt_s` the time since the previous tick.
    pub fn step(&mut self, inputs: &VehicleInputs, dt_s: f64) -> VehicleOutputs {
        let timing = self.timer.check(&self.rates, dt_s);
        let dt = timing.dt_s;
        let sched = self.rates.schedule(self.tick);
        let start = inputs.start && !self.prev_start;
        let stop = inputs.stop && !self.prev_stop;
        let reset = inputs.reset && !self.prev_reset;
        self.prev_start = inputs.start;
        self.prev_stop = inputs.stop;
        self.prev_reset = inputs.reset;

        // Command.
        match inputs.command {
            Some(c) if c.is_finite() => {
                self.command = c;
                self.since_command_s = 0.0;
                self.command_invalid = false;
            }
            Some(_) => {
                self.command_invalid = true;
                self.since_command_s += dt;
            }
            None => self.since_command_s += dt,
        }

        // Vehicle faults.
        use FaultCode::*;
        self.faults.set(
            CommandTimeout,
            self.since_command_s >= self.command_timeout_s - 1e-12,
        );
        self.faults.set(CommandInvalid, self.command_invalid);
        self.faults.set(EStop, inputs.estop);
        self.faults.set(LoopOverrun, timing.overrun);
        self.faults.set(LoopOverrunPersistent, timing.persistent);
        self.faults.set(PlcWatchdog, inputs.plc.watchdog_tripped);
        self.faults.set(PlcHeartbeatLost, inputs.plc.heartbeat_lost);
        if reset {
            self.faults.reset();
            self.run = false;
        }

        // Units sense; combined reaction.
        let mut reaction = self.faults.reaction();
        for (u, ui) in self.units.iter_mut().zip(inputs.units.iter()) {
            reaction = reaction.max(u.sense(ui, reset, dt, sched, inputs.fresh));
        }

        // Run request.
        if stop || reaction >= Reaction::ImmediateStop {
            self.run = false;
        }
        let all_ready = self
            .units
            .iter()
            .all(|u| !matches!(u.state(), UnitState::Init | UnitState::Fault));
        if start && reaction < Reaction::ImmediateStop && all_ready {
            self.run = true;
        }

        // Motion, at the drive rate.
        self.drive_acc_s += dt;
        if reaction >= Reaction::ImmediateStop {
            self.ramp.set(Twist::ZERO);
            self.held_target = Twist::ZERO;
            self.status.twist_reference = Twist::ZERO;
            self.status.wheel_targets_rad_s = [0.0; 4];
        }
        if sched.drive {
            let ddt = self.drive_acc_s;
            self.drive_acc_s = 0.0;
            let l = self.limits;
            let moving_allowed = self.run && reaction <= Reaction::Degrade;
            let (target, accel) = if moving_allowed {
                let vmax = if reaction == Reaction::Degrade {
                    l.degraded_speed_m_s
                } else {
                    l.max_speed_m_s
                };
                (
                    clamp_twist(&self.command, vmax, l.max_yaw_rate_rad_s),
                    l.accel_m_s2,
                )
            } else {
                (Twist::ZERO, l.stop_decel_m_s2)
            };
            // With a jerk limit the ramp aims at the twist the wheels can reach (the target
            // scaled by the wheel-speed limit, as the saturation below would scale the
            // reference), so that its S-curve ends where the wheels saturate instead of the
            // saturation cutting the acceleration off at once. Without one, the thesis
            // unit's order: the ramp, then the saturation.
            let target = if l.jerk_m_s3 > 0.0 {
                let mut wheels = self.geometry.inverse(&target);
                target.scaled(saturate_wheels(&mut wheels, self.max_wheel_rad_s))
            } else {
                target
            };
            // A degraded limit below the present speed decelerates at the stop rate.
            let accel = if target.speed_m_s() < self.ramp.current().speed_m_s() {
                accel.max(l.stop_decel_m_s2)
            } else {
                accel
            };
            // The ramp integrates the target that held over the period just ended (one
            // drive period of latency), so that |v(t)| ≤ accel·(t − t_command) holds for
            // the held reference at every instant, not only at the drive ticks.
            // The jerk limit shapes a rise (or a hold) of the speed, never a stop or a
            // slowdown: those decelerate at their rate at once, as short as the thesis
            // unit's.
            let jerk = if self.held_target.speed_m_s() < self.ramp.current().speed_m_s() {
                0.0
            } else {
                l.jerk_m_s3
            };
            let mut reference = self.ramp.step_jerk(
                &self.held_target,
                self.held_accel,
                l.yaw_accel_rad_s2,
                jerk,
                ddt,
            );
            self.held_target = target;
            self.held_accel = accel;
            let mut wheels = self.geometry.inverse(&reference);
            let scale = saturate_wheels(&mut wheels, self.max_wheel_rad_s);
            if scale < 1.0 {
                reference = reference.scaled(scale);
                self.ramp.set(reference);
            }
            self.status.wheel_targets_rad_s = wheels;
            self.status.saturation_scale = scale;
            self.status.twist_reference = reference;
            let measured = [
                self.units[0].wheel_speed_rad_s(),
                self.units[1].wheel_speed_rad_s(),
                self.units[2].wheel_speed_rad_s(),
                self.units[3].wheel_speed_rad_s(),
            ];
            self.odometry.update(self.geometry.forward(&measured), ddt);
        }

        // Units act.
        let targets = self.status.wheel_targets_rad_s;
        let levelling = self.body_levelling_errors();
        let mut out = [UnitOutputs::IMMEDIATE_STOP; 4];
        for (k, u) in self.units.iter_mut().enumerate() {
            out[k] = u.act(
                &UnitDemand {
                    wheel_speed_rad_s: targets[k],
                    vehicle_reaction: reaction,
                    run: self.run,
                    reset,
                    levelling_error_m: levelling.map(|e| e[k]),
                },
                dt,
                sched,
            );
        }
        let unit_states = [
            self.units[0].state(),
            self.units[1].state(),
            self.units[2].state(),
            self.units[3].state(),
        ];
        let state = unit_states
            .iter()
            .copied()
            .max_by_key(|s| s.severity())
            .unwrap_or(UnitState::Fault);
        self.status = VehicleStatus {
            tick: self.tick,
            state,
            reaction,
            run: self.run,
            command: self.command,
            odometry: self.odometry,
            overruns: self.timer.overruns(),
            unit_states,
            ..self.status
        };
        self.tick = self.tick.wrapping_add(1);
        VehicleOutputs { units: out }
    }

    /// The last status.
    pub const fn status(&self) -> &VehicleStatus {
        &self.status
    }

    /// The vehicle-level faults.
    pub const fn faults(&self) -> &FaultSet {
        &self.faults
    }

    /// One unit (0..4 = FL, FR, RL, RR).
    pub fn unit(&self, index: usize) -> Option<&UnitController> {
        self.units.get(index)
    }

    /// The tick counter (the next tick to run).
    pub const fn tick(&self) -> u64 {
        self.tick
    }

    /// The geometry.
    pub const fn geometry(&self) -> &MecanumGeometry {
        &self.geometry
    }
}
