//! One suspension-drive unit: conditioning, damping, plunger, levelling, wheel drive,
//! unit faults and the unit supervisor.
//!
//! Loop contract: [`UnitController::step`]`(&inputs, &demand, dt) -> outputs` once per tick
//! (standalone use, with the unit's own tick counter), or [`UnitController::sense`] then
//! [`UnitController::act`] with the vehicle's schedule (the vehicle controller does this so
//! that every unit sees every other unit's faults in the same tick).

use sdu_hal::{Channel, UnitInputs, UnitOutputs};

use crate::conditioning::{
    AccelConditioner, AccelParams, BodyMotion, HallParams, PotConditioner, PotParams,
    StrokeEstimate, WheelSpeedEstimator,
};
use crate::config::{ControlParams, DampingConfig, THROTTLE_DIVIDER};
use crate::damping::{
    DampingInputs, DampingLaw, DampingRequest, InverseStrut, OpeningCommand, OrificeParams, Pacer,
    PacingParams, PlungerParams, Saturation, StepperDrive,
};
use crate::drive::{DriveMode, DriveOutput, WheelDriveParams, WheelSpeedController};
use crate::fault::{BlinkDecoder, BlinkParams, FaultCode, FaultSet, Reaction, Vec200Fault};
use crate::levelling::{Levelling, LevellingParams, ValveCommand};
use crate::plant_values::PlantValues;
use crate::rates::{LoopTimer, Rates, Schedule};
use crate::supervisor::{SupervisorInputs, UnitState, next_state};
use crate::{ConfigError, Group, Rule, check_declared, check_leaf, check_range};

/// Everything one unit needs (each field documents its sources; the `control.*`
/// configuration keys and the keys they mirror are listed in `docs/controller.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitParams {
    /// Loop rates (used by the standalone [`UnitController::step`]).
    pub rates: Rates,
    /// Stroke pot.
    pub pot: PotParams,
    /// Body accelerometer, `None` when not fitted (then only passive and limited relative
    /// displacement damping are possible).
    pub accel: Option<AccelParams>,
    /// Hall speed measurement.
    pub hall: HallParams,
    /// Orifice and oil (inverse strut model).
    pub orifice: OrificeParams,
    /// Plunger and stepper.
    pub plunger: PlungerParams,
    /// The damping law.
    pub law: DampingLaw,
    /// Its plunger pacing (rest band, dwell; off in the thesis unit).
    pub pacing: PacingParams,
    /// Fail-safe orifice opening \[-\]: 1.0 (full open, the thesis design point). Assumed:
    /// with this strut even full open is firm at bump velocities (module docs of
    /// [`crate::damping`]), so the fail-safe is the softest setting, not a firm one.
    pub fail_safe_opening: f64,
    /// Strut stroke per wheel travel \[-\]: 1.0. Thesis §3.2.2; assumed (`unit.motion_ratio`).
    pub motion_ratio: f64,
    /// Levelling.
    pub levelling: LevellingParams,
    /// Wheel speed control and VEC200.
    pub wheel: WheelDriveParams,
    /// VEC200 LED timing.
    pub blink: BlinkParams,
    /// Consecutive samples of the stepper alarm input before the fault \[-\]: 3. Assumed.
    pub stepper_alarm_samples: u16,
}

impl UnitParams {
    /// The thesis unit with an accelerometer and on-off skyhook (eq. 3.8), the law the
    /// thesis chose for industrial use (§3.2.5).
    pub const THESIS: Self = Self::from_control(&ControlParams::THESIS, &PlantValues::THESIS);

    /// Check ranges and consistency. The controller's own values are held to their declared
    /// ranges (the same the configuration applies, `crate::config`); the values it takes
    /// from the hardware ([`crate::plant_values::PlantValues`]) to what its models need.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_declared(Group::Rates, &self.rates)?;
        let p = &self.pot;
        check_declared(Group::Pot, p)?;
        check_range(Rule::PotOpenBelow, p.open_below_v, 0.0, p.short_above_v)?;
        if let Some(a) = &self.accel {
            check_declared(Group::Accel, a)?;
        } else if self.law.needs_accelerometer() {
            return Err(ConfigError::LawNeedsAccelerometer {
                law: self.law.name(),
            });
        }
        let h = &self.hall;
        check_declared(Group::Hall, h)?;
        // The values from the hardware, against what the controller's models need of them.
        let plant = |key, v| check_leaf(Group::Plant, key, v);
        let pk = PlantValues::KEYS;
        plant(pk.gear_ratio, h.gear_ratio)?;
        let o = &self.orifice;
        check_declared(Group::Plant, o)?;
        check_range(
            Rule::OrificeRadius,
            o.orifice_radius_m,
            1e-5,
            o.piston_radius_m,
        )?;
        let pl = &self.plunger;
        check_declared(Group::Plunger, pl)?;
        plant(pk.lead_m, pl.lead_m)?;
        plant(pk.steps_per_rev, f64::from(pl.steps_per_rev))?;
        plant(pk.travel_m, pl.travel_m)?;
        plant(pk.max_rate_steps_per_s, pl.max_rate_steps_per_s)?;
        plant(pk.accel_steps_per_s2, pl.accel_steps_per_s2)?;
        check_range(
            Rule::PlungerTravelSteps,
            pl.travel_steps() as f64,
            1.0,
            60_000.0,
        )?;
        plant(pk.motion_ratio, self.motion_ratio)?;
        plant(pk.static_stroke_m, self.levelling.target_stroke_m)?;
        plant(
            pk.throttle_max_v,
            self.wheel.throttle_full_scale_v / THROTTLE_DIVIDER,
        )?;
        check_leaf(
            Group::Damping,
            DampingConfig::KEYS.fail_safe_opening,
            self.fail_safe_opening,
        )?;
        check_range(
            Rule::FailSafeOpening,
            self.fail_safe_opening,
            o.min_area_fraction,
            1.0,
        )?;
        let l = &self.levelling;
        check_declared(Group::Levelling, l)?;
        check_range(
            Rule::LevellingSettleBand,
            l.settle_band_m,
            0.0,
            l.deadband_m,
        )?;
        check_range(Rule::LevellingMinOn, l.min_on_s, 0.0, l.max_on_s)?;
        let w = &self.wheel;
        check_declared(Group::Wheel, w)?;
        check_declared(Group::Blink, &self.blink)?;
        check_leaf(
            Group::Control,
            ControlParams::KEYS.stepper_alarm_samples,
            f64::from(self.stepper_alarm_samples),
        )?;
        check_declared(Group::Damping, &self.pacing)?;
        let law = |key, v| check_leaf(Group::Damping, key, v);
        let dk = DampingConfig::KEYS;
        match self.law {
            DampingLaw::Passive(p) => {
                law(dk.passive_opening, p.opening)?;
                check_range(Rule::LawOpening, p.opening, o.min_area_fraction, 1.0)
            }
            DampingLaw::LimitedRelativeDisplacement(l) => {
                law(dk.threshold_m, l.threshold_m)?;
                check_coefficients(l.low_n_s_per_m, l.high_n_s_per_m)
            }
            DampingLaw::OnOffSkyhook(l) => check_coefficients(l.low_n_s_per_m, l.high_n_s_per_m),
            DampingLaw::ContinuousSkyhook(l) => {
                law(dk.sky_n_s_per_m, l.sky_n_s_per_m)?;
                law(dk.max_n_s_per_m, l.max_n_s_per_m)?;
                law(dk.low_n_s_per_m, l.min_n_s_per_m)?;
                check_range(Rule::LawMinDamping, l.min_n_s_per_m, 0.0, l.max_n_s_per_m)
            }
            DampingLaw::ModifiedSkyhook(l) => check_coefficients(l.low_n_s_per_m, l.high_n_s_per_m),
            DampingLaw::Groundhook(l) => check_coefficients(l.low_n_s_per_m, l.high_n_s_per_m),
            DampingLaw::Add(l) => check_coefficients(l.low_n_s_per_m, l.high_n_s_per_m),
            DampingLaw::ShAdd(l) => {
                law(dk.crossover_hz, l.crossover_hz)?;
                check_coefficients(l.low_n_s_per_m, l.high_n_s_per_m)
            }
        }
    }
}

impl UnitParams {
    /// One unit's parameters from the controller's parameters and the unit's hardware
    /// values (no allocation: `const`). Check them with [`UnitParams::validate`].
    pub const fn from_control(control: &ControlParams, plant: &PlantValues) -> Self {
        let mut pl = control.plunger;
        pl.lead_m = plant.lead_m;
        pl.steps_per_rev = plant.steps_per_rev;
        pl.travel_m = plant.travel_m;
        pl.max_rate_steps_per_s = plant.max_rate_steps_per_s;
        pl.accel_steps_per_s2 = plant.accel_steps_per_s2;
        let mut hall = control.hall;
        hall.gear_ratio = plant.gear_ratio;
        let mut levelling = control.levelling;
        levelling.target_stroke_m = plant.static_stroke_m;
        let mut wheel = control.wheel;
        wheel.throttle_full_scale_v = THROTTLE_DIVIDER * plant.throttle_max_v;
        UnitParams {
            rates: control.rates,
            pot: control.pot,
            accel: if control.accel.fitted {
                Some(control.accel.sensor)
            } else {
                None
            },
            hall,
            orifice: plant.orifice,
            plunger: pl,
            law: control.damping.damping_law(),
            pacing: control.damping.pacing,
            fail_safe_opening: control.damping.fail_safe_opening,
            motion_ratio: plant.motion_ratio,
            levelling,
            wheel,
            blink: control.blink,
            stepper_alarm_samples: control.stepper_alarm_samples,
        }
    }
}

/// The two states of an on-off law: each within its declaration, low not above high.
fn check_coefficients(low: f64, high: f64) -> Result<(), ConfigError> {
    let dk = DampingConfig::KEYS;
    check_leaf(Group::Damping, dk.low_n_s_per_m, low)?;
    check_leaf(Group::Damping, dk.high_n_s_per_m, high)?;
    check_range(Rule::LawLowDamping, low, 0.0, high)
}

/// What the vehicle asks of a unit this tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDemand {
    /// Wheel-speed target \[rad/s\] (+ = rolls the vehicle forward).
    pub wheel_speed_rad_s: f64,
    /// The worst reaction elsewhere in the vehicle (vehicle faults, other units).
    pub vehicle_reaction: Reaction,
    /// The vehicle's run request.
    pub run: bool,
    /// A reset request this tick (edge).
    pub reset: bool,
    /// The ride-height error to level \[m\] (+ sagging) when the vehicle levels the body
    /// (the fitted plane at this unit, `control.levelling.mode = body`); `None`: the unit
    /// levels its own stroke.
    pub levelling_error_m: Option<f64>,
}

impl UnitDemand {
    /// Stand still, no run request.
    pub const IDLE: UnitDemand = UnitDemand {
        wheel_speed_rad_s: 0.0,
        vehicle_reaction: Reaction::None,
        run: false,
        reset: false,
        levelling_error_m: None,
    };
}

/// What a unit reports after each tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitStatus {
    /// Supervisor state.
    pub state: UnitState,
    /// The worst reaction of the unit's own faults.
    pub own_reaction: Reaction,
    /// The effective reaction (own and vehicle).
    pub reaction: Reaction,
    /// Conditioned stroke.
    pub stroke: StrokeEstimate,
    /// Low-pass-filtered stroke of the levelling \[m\].
    pub filtered_stroke_m: f64,
    /// Body motion from the accelerometer.
    pub body: Option<BodyMotion>,
    /// The damping request sent to the inverse model.
    pub request: DampingRequest,
    /// True when the configured law (not the fail-safe) made the request.
    pub law_active: bool,
    /// The commanded opening.
    pub opening: OpeningCommand,
    /// Plunger target \[steps\].
    pub plunger_target_steps: i32,
    /// Counted plunger position \[steps\].
    pub plunger_steps: i32,
    /// Measured wheel speed \[rad/s\].
    pub wheel_speed_rad_s: f64,
    /// Wheel-speed target \[rad/s\].
    pub wheel_target_rad_s: f64,
    /// The wheel's signed torque demand \[throttle fraction\].
    pub torque_demand: f64,
    /// Valve commands.
    pub valves: ValveCommand,
}

/// One unit's controller state (no allocation; `Copy` so a state can be cloned for tests
/// and benchmarks).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitController {
    params: UnitParams,
    inverse: InverseStrut,
    pot: PotConditioner,
    accel: Option<AccelConditioner>,
    hall: WheelSpeedEstimator,
    stepper: StepperDrive,
    pacer: Pacer,
    levelling: Levelling,
    wheel: WheelSpeedController,
    blink: BlinkDecoder,
    faults: FaultSet,
    state: UnitState,
    tick: u64,
    timer: LoopTimer,
    alarm_count: u16,
    drive_acc_s: f64,
    drive_dt_s: f64,
    level_acc_s: f64,
    /// Time since the last fresh sample (the pot, accelerometer, alarm and LED estimators').
    sample_acc_s: f64,
    /// Drive time since the hall estimator's last sample.
    hall_acc_s: f64,
    monitor: bool,
    body: Option<BodyMotion>,
    drive: DriveOutput,
    status: UnitStatus,
}

impl UnitController {
    /// A unit in `Init` (homing first), after checking the parameters.
    pub fn new(params: UnitParams) -> Result<Self, ConfigError> {
        params.validate()?;
        let wheel = WheelSpeedController::new(params.wheel)
            .with_measurement_window(params.hall.window_periods);
        let inverse = InverseStrut::new(&params.orifice);
        let opening = inverse.command(DampingRequest::Opening(params.fail_safe_opening), 0.0, 1.0);
        Ok(Self {
            params,
            inverse,
            pot: PotConditioner::new(params.pot),
            accel: params.accel.map(AccelConditioner::new),
            hall: WheelSpeedEstimator::new(params.hall),
            stepper: StepperDrive::new(params.plunger),
            pacer: Pacer::new(params.pacing),
            levelling: Levelling::new(params.levelling),
            wheel,
            blink: BlinkDecoder::new(params.blink),
            faults: FaultSet::new(),
            state: UnitState::Init,
            tick: 0,
            timer: LoopTimer::new(),
            alarm_count: 0,
            drive_acc_s: 0.0,
            drive_dt_s: 0.0,
            level_acc_s: 0.0,
            sample_acc_s: 0.0,
            hall_acc_s: 0.0,
            monitor: false,
            body: None,
            drive: wheel.last(),
            status: UnitStatus {
                state: UnitState::Init,
                own_reaction: Reaction::None,
                reaction: Reaction::None,
                stroke: StrokeEstimate::default(),
                filtered_stroke_m: 0.0,
                body: None,
                request: DampingRequest::Opening(params.fail_safe_opening),
                law_active: false,
                opening,
                plunger_target_steps: 0,
                plunger_steps: 0,
                wheel_speed_rad_s: 0.0,
                wheel_target_rad_s: 0.0,
                torque_demand: 0.0,
                valves: ValveCommand {
                    fill: false,
                    vent: false,
                },
            },
        })
    }

    /// Standalone tick: checks `dt` (overruns are this unit's `LoopOverrun` faults), runs
    /// [`Self::sense`] and [`Self::act`] on the unit's own tick counter.
    pub fn step(&mut self, inputs: &UnitInputs, demand: &UnitDemand, dt_s: f64) -> UnitOutputs {
        let timing = self.timer.check(&self.params.rates, dt_s);
        let sched = self.params.rates.schedule(self.tick);
        self.faults.set(FaultCode::LoopOverrun, timing.overrun);
        self.faults
            .set(FaultCode::LoopOverrunPersistent, timing.persistent);
        self.sense(inputs, demand.reset, timing.dt_s, sched, true);
        let out = self.act(demand, timing.dt_s, sched);
        self.tick = self.tick.wrapping_add(1);
        out
    }

    /// Phase 1 of a tick: condition the inputs, update the unit's fault conditions and, on
    /// a `reset` request (edge), clear the latches whose conditions are gone (re-homing the
    /// plunger after a stepper fault). Returns the worst reaction of the unit's own faults.
    ///
    /// `fresh`: the frame was read this tick. On a tick without a new sample (the I/O
    /// exchanges at a lower rate than the controller ticks, `sdu run --io-rate-hz`) the
    /// sample-based estimators — pot, accelerometer, alarm and LED counts, hall speed — are
    /// not fed the repeated values (a repeated hall count would read as a stopped wheel, a
    /// pot jump spread over several ticks as an implausible one); the next fresh sample is
    /// taken with the whole time since the last. The tasks themselves keep their rates.
    pub fn sense(
        &mut self,
        i: &UnitInputs,
        reset: bool,
        dt_s: f64,
        sched: Schedule,
        fresh: bool,
    ) -> Reaction {
        use FaultCode::*;
        self.sample_acc_s += dt_s;
        let stroke = if fresh {
            let sample_dt_s = self.sample_acc_s;
            self.sample_acc_s = 0.0;
            let stroke = self.pot.update(i.pot_v, sample_dt_s);
            let ps = self.pot.status();
            self.faults.set(PotOpen, ps.open);
            self.faults.set(PotShort, ps.short);
            self.faults.set(PotImplausible, ps.implausible);
            self.body = match self.accel.as_mut() {
                Some(a) => a.update(i.accel_v, sample_dt_s),
                None => None,
            };
            let accel_bad = match &self.accel {
                Some(a) => {
                    a.out_of_range() || i.accel_v.is_none() || i.io_errors.contains(Channel::Accel)
                }
                None => false,
            };
            self.faults.set(AccelOutOfRange, accel_bad);
            self.alarm_count = if i.stepper_alarm {
                self.alarm_count.saturating_add(1)
            } else {
                0
            };
            self.faults.set(
                StepperAlarm,
                self.alarm_count >= self.params.stepper_alarm_samples.max(1),
            );
            let motor = self.blink.update(i.motor_fault_led, sample_dt_s);
            // The LED's code, or (faster) the wheel-speed plausibility of the last drive
            // period: the VEC200 is not giving the torque asked of it.
            let implausible = self
                .wheel
                .implausible()
                .then_some(Vec200Fault::WheelNotFollowing);
            self.faults.set_motor(motor.or(implausible));
            stroke
        } else {
            self.status.stroke
        };
        self.faults
            .set(StepperPositionLost, self.stepper.position_lost());
        self.faults
            .set(LevellingTimeout, self.levelling.timed_out());
        let io = i.io_errors.contains(Channel::Hall)
            || i.io_errors.contains(Channel::MotorFaultLed)
            || i.io_errors.any_output();
        self.faults.set(IoChannel, io);
        self.monitor = i.stepper_monitor;
        self.drive_acc_s += dt_s;
        self.level_acc_s += dt_s;
        if sched.drive {
            self.drive_dt_s = self.drive_acc_s;
            self.drive_acc_s = 0.0;
            self.hall_acc_s += self.drive_dt_s;
            if fresh && !i.io_errors.contains(Channel::Hall) {
                self.hall.update(i.hall_count, self.hall_acc_s);
                self.hall_acc_s = 0.0;
            }
        }
        self.status.stroke = stroke;
        if reset {
            self.handle_reset();
        }
        self.faults.reaction()
    }

    /// Phase 2 of a tick: supervisor, damping, levelling, drive; the outputs. `d.reset`
    /// lets the supervisor leave `Fault` (the latches were cleared in [`Self::sense`]).
    pub fn act(&mut self, d: &UnitDemand, dt_s: f64, sched: Schedule) -> UnitOutputs {
        use FaultCode::*;
        let own = self.faults.reaction();
        let reaction = own.max(d.vehicle_reaction);
        let speed = self.hall.speed_rad_s();
        let at_rest =
            speed.abs() <= self.params.wheel.standstill_rad_s && d.wheel_speed_rad_s == 0.0;
        let stepper_faulted = self.faults.is_active(StepperAlarm);
        self.state = next_state(
            self.state,
            &SupervisorInputs {
                reaction,
                init_done: self.stepper.is_homed() || stepper_faulted,
                run: d.run,
                reset: d.reset,
                at_rest,
            },
        );

        // Damping, every tick.
        let p = self.params;
        let stroke = self.status.stroke;
        let pot_ok = !(self.faults.is_active(PotOpen)
            || self.faults.is_active(PotShort)
            || self.faults.is_active(PotImplausible));
        let fail_safe = DampingRequest::Opening(p.fail_safe_opening);
        let law_allowed = pot_ok
            && !matches!(self.state, UnitState::Init | UnitState::Fault)
            && !self.faults.is_active(StepperPositionLost);
        let body = if self.faults.is_active(AccelOutOfRange) {
            None
        } else {
            self.body
        };
        let mr = p.motion_ratio;
        let inputs = DampingInputs {
            rel_displacement_m: -(stroke.stroke_m - p.levelling.target_stroke_m) / mr,
            rel_velocity_m_s: -stroke.stroke_rate_m_s / mr,
            body_velocity_m_s: body.map(|b| b.velocity_m_s),
            body_accel_m_s2: body.map(|b| b.accel_m_s2),
            body_jerk_m_s3: body.map(|b| b.jerk_m_s3),
        };
        let law_request = if law_allowed {
            p.law.request(&inputs)
        } else {
            None
        };
        let request = law_request.unwrap_or(fail_safe);
        let rate = if pot_ok { stroke.stroke_rate_m_s } else { 0.0 };
        let opening = self.inverse.command(request, rate, mr);
        let law_target = p
            .plunger
            .steps_for_fraction(opening.fraction, p.orifice.min_area_fraction);
        let target = self.pacer.update(
            law_target,
            inputs.rel_velocity_m_s,
            law_request.is_some(),
            dt_s,
        );
        let step = self
            .stepper
            .update(target, !stepper_faulted, self.monitor, dt_s);

        // Levelling, valve timing every tick, decisions at the levelling rate.
        let level_dt = if sched.levelling {
            let t = self.level_acc_s;
            self.level_acc_s = 0.0;
            t
        } else {
            0.0
        };
        let levelling_on = pot_ok
            && !matches!(self.state, UnitState::Init | UnitState::Fault)
            && !self.faults.is_active(LevellingTimeout);
        let valves = self.levelling.update(
            stroke.stroke_m,
            stroke.valid,
            levelling_on,
            sched.levelling,
            dt_s,
            level_dt,
            d.levelling_error_m,
        );

        // Drive: safety modes at once, speed control at the drive rate.
        let mode = if self.state == UnitState::Fault {
            DriveMode::ImmediateStop
        } else if self.faults.is_active(MotorController) {
            DriveMode::PowerCycle
        } else if self.state.drives() {
            DriveMode::Run
        } else {
            DriveMode::Hold
        };
        let target_speed = if mode == DriveMode::Run {
            d.wheel_speed_rad_s
        } else {
            0.0
        };
        if mode != DriveMode::Run || sched.drive {
            // The safety modes run every tick, on the tick's time (the stop's brake timer).
            let dt = if mode == DriveMode::Run {
                self.drive_dt_s
            } else {
                dt_s
            };
            self.drive = self.wheel.update(target_speed, speed, mode, dt);
        }

        self.status = UnitStatus {
            state: self.state,
            own_reaction: own,
            reaction,
            stroke,
            filtered_stroke_m: self.levelling.filtered_stroke_m(),
            body,
            request,
            law_active: law_request.is_some(),
            opening,
            plunger_target_steps: target,
            plunger_steps: self.stepper.position_steps(),
            wheel_speed_rad_s: speed,
            wheel_target_rad_s: target_speed,
            torque_demand: self.wheel.demand(),
            valves,
        };
        let dr = self.drive;
        UnitOutputs {
            stepper_pulses: step.pulses,
            stepper_rate_steps_per_s: step.rate_steps_per_s,
            stepper_closing: step.closing,
            stepper_enable: step.enable,
            fill_valve: valves.fill,
            vent_valve: valves.vent,
            throttle_v: dr.throttle_v,
            motor_reverse: dr.motor_reverse,
            brake_low: dr.brake_low,
            brake_high: dr.brake_high,
            e_lock: dr.e_lock,
        }
    }

    fn handle_reset(&mut self) {
        use FaultCode::*;
        let alarm_present = self.faults.is_present(StepperAlarm);
        if !alarm_present
            && (self.faults.is_active(StepperAlarm) || self.faults.is_active(StepperPositionLost))
        {
            self.stepper.start_homing();
            self.faults.set(StepperPositionLost, false);
        }
        if self.levelling.timed_out() {
            self.levelling.reset();
            self.faults.set(LevellingTimeout, false);
        }
        self.faults.reset();
    }

    /// This unit's ride-height error for the body levelling \[m\] (+ sagging): its filtered
    /// stroke minus its target, `None` while it cannot be trusted (the filter unprimed, a
    /// pot fault).
    pub fn levelling_error_m(&self) -> Option<f64> {
        use FaultCode::*;
        let pot_ok = !(self.faults.is_active(PotOpen)
            || self.faults.is_active(PotShort)
            || self.faults.is_active(PotImplausible));
        (pot_ok && self.status.stroke.valid && self.levelling.primed())
            .then(|| self.levelling.error_m())
    }

    /// The supervisor state.
    pub const fn state(&self) -> UnitState {
        self.state
    }

    /// The unit's faults.
    pub const fn faults(&self) -> &FaultSet {
        &self.faults
    }

    /// The last status.
    pub const fn status(&self) -> &UnitStatus {
        &self.status
    }

    /// The parameters.
    pub const fn params(&self) -> &UnitParams {
        &self.params
    }

    /// The measured wheel speed \[rad/s\].
    pub const fn wheel_speed_rad_s(&self) -> f64 {
        self.hall.speed_rad_s()
    }

    /// Overruns counted by the standalone [`Self::step`].
    pub const fn overruns(&self) -> u32 {
        self.timer.overruns()
    }

    /// True when the last opening was clipped by the orifice range.
    pub fn damping_saturated(&self) -> bool {
        self.status.opening.saturation != Saturation::None
    }
}
