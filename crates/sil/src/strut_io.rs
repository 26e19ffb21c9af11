//! The strut's actuators as the controller drives them: the fill and vent solenoid valves
//! with their switching delays (App. T) and the BS1D200P10 stepper on the plunger's lead
//! screw (App. O) with its load model, alarm, phase-origin monitor and the mechanical open
//! end stop used for homing.
//!
//! The continuous gas flow is the plant's (`sdu_model::strut::actuated`); this module only
//! decides, per tick, whether each valve is open and where the plunger is.

use sdu_hal::UnitOutputs;
use sdu_model::UnitParams;
use sdu_model::plunger::{PlungerDrive, PlungerParams, StepCommand};
use sdu_model::pneumatics::SwitchingValve;

/// Valves and stepper of one strut.
#[derive(Clone, Debug)]
pub struct StrutActuators {
    fill: SwitchingValve,
    vent: SwitchingValve,
    plunger: PlungerParams,
    drive: PlungerDrive,
    oil_density_kg_m3: f64,
    gravity_m_s2: f64,
    /// Pulses that ran into the open end stop (homing) \[pulses\].
    pub end_stop_pulses: u64,
    /// Valve stuck closed (fault injection): commands are ignored.
    pub valves_stuck_closed: bool,
    monitor_period_steps: i64,
}

impl StrutActuators {
    /// The unit's valves and plunger, the plunger at `start_steps` from the open end.
    /// `monitor_period_steps`: full steps per phase-origin monitor pulse of the driver (0: it
    /// has no monitor output).
    pub fn new(p: &UnitParams, start_steps: i64, monitor_period_steps: u32) -> Self {
        let valve = SwitchingValve::from_params(&p.pneumatics, p.atmosphere_abs_pa);
        Self {
            fill: valve,
            vent: valve,
            plunger: p.plunger,
            drive: PlungerDrive {
                position_steps: start_steps.clamp(0, p.plunger.travel_steps()),
                ..PlungerDrive::default()
            },
            oil_density_kg_m3: p.oil.density_kg_m3,
            gravity_m_s2: p.gravity_m_s2,
            end_stop_pulses: 0,
            valves_stuck_closed: false,
            monitor_period_steps: i64::from(monitor_period_steps),
        }
    }

    /// Apply this tick's outputs at `t_s`: valve commands (they switch after their delays)
    /// and the stepper pulses of the coming tick of `dt_s`, against the plunger load at the
    /// strut's `stroke_rate_m_s` and `gas_gauge_pa`.
    pub fn write(
        &mut self,
        out: &UnitOutputs,
        t_s: f64,
        dt_s: f64,
        stroke_rate_m_s: f64,
        gas_gauge_pa: f64,
    ) {
        let (fill, vent) = if self.valves_stuck_closed {
            (false, false)
        } else {
            (out.fill_valve, out.vent_valve)
        };
        if fill != self.fill.is_commanded() {
            self.fill.command(t_s, fill);
        }
        if vent != self.vent.is_commanded() {
            self.vent.command(t_s, vent);
        }
        self.fill.update(t_s);
        self.vent.update(t_s);
        let mut pulses = u32::from(out.stepper_pulses);
        let stopped = !out.stepper_closing && i64::from(pulses) > self.drive.position_steps;
        if stopped {
            // The plunger reaches the open stop; the rest of the pulses stall against it
            // (an open-loop stepper loses them silently — what homing relies on).
            let reach = self.drive.position_steps.max(0) as u32;
            self.end_stop_pulses += u64::from(pulses - reach);
            pulses = reach;
        }
        let p_gas = if gas_gauge_pa.is_finite() {
            gas_gauge_pa
        } else {
            0.0
        };
        let load = self.plunger.load_n(
            stroke_rate_m_s,
            p_gas,
            self.oil_density_kg_m3,
            self.gravity_m_s2,
        );
        self.drive.tick(
            &self.plunger,
            StepCommand {
                pulses,
                rate_steps_per_s: out.stepper_rate_steps_per_s,
                closing: out.stepper_closing,
                enable: out.stepper_enable,
            },
            dt_s,
            load,
        );
        if stopped {
            // Against the stop the rotor stands still.
            self.drive.rate_steps_per_s = 0.0;
        }
    }

    /// Let the valves switch at `t_s` (their delays expire between ticks).
    pub fn update_valves(&mut self, t_s: f64) {
        self.fill.update(t_s);
        self.vent.update(t_s);
    }

    /// The next valve switching instant after the present one (∞ when none is pending).
    pub fn next_switch_s(&self) -> f64 {
        self.fill
            .pending_switch_s()
            .min(self.vent.pending_switch_s())
    }

    /// Fill valve open (gas flows).
    pub fn fill_open(&self) -> bool {
        self.fill.is_open()
    }

    /// Vent valve open.
    pub fn vent_open(&self) -> bool {
        self.vent.is_open()
    }

    /// Plunger position \[steps from the open end\].
    pub fn position_steps(&self) -> i64 {
        self.drive.position_steps
    }

    /// Orifice area fraction at the plunger's position \[-\].
    pub fn area_fraction(&self) -> f64 {
        self.plunger.area_fraction(self.drive.position_steps)
    }

    /// The driver's alarm output.
    pub fn alarm(&self) -> bool {
        self.drive.alarm
    }

    /// The phase-origin monitor output (active every `monitor_period_steps` steps; never
    /// when the driver has none).
    pub fn monitor(&self) -> bool {
        self.monitor_period_steps > 0
            && self
                .drive
                .position_steps
                .rem_euclid(self.monitor_period_steps)
                == 0
    }

    /// Pulses the driver lost to stalls.
    pub fn lost_pulses(&self) -> u64 {
        self.drive.lost_pulses
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis_unit() -> UnitParams {
        UnitParams::THESIS
    }

    fn pulses(n: u16, closing: bool) -> UnitOutputs {
        UnitOutputs {
            stepper_pulses: n,
            stepper_rate_steps_per_s: 500.0,
            stepper_closing: closing,
            stepper_enable: true,
            ..UnitOutputs::OFF
        }
    }

    #[test]
    fn homing_stops_at_the_open_end_without_an_alarm() {
        let p = thesis_unit();
        let mut a = StrutActuators::new(&p, 120, 4);
        for _ in 0..600 {
            a.write(&pulses(1, false), 0.0, 1e-3, 0.0, 5e5);
        }
        assert_eq!(a.position_steps(), 0);
        assert!(!a.alarm());
        assert_eq!(a.end_stop_pulses, 480);
        assert!(a.monitor());
        a.write(&pulses(1, true), 0.0, 1e-3, 0.0, 5e5);
        assert!(!a.monitor());
        assert!((a.area_fraction() - p.plunger.area_fraction(1)).abs() < 1e-15);
    }

    #[test]
    fn valves_open_after_their_delay() {
        let p = thesis_unit();
        let mut a = StrutActuators::new(&p, 0, 4);
        let on = UnitOutputs {
            fill_valve: true,
            ..UnitOutputs::OFF
        };
        a.write(&on, 1.0, 1e-3, 0.0, 5e5);
        assert!(!a.fill_open());
        let t_open = a.next_switch_s();
        assert!((t_open - 1.0 - p.pneumatics.valve_on_delay_s).abs() < 1e-12);
        a.update_valves(t_open);
        assert!(a.fill_open() && !a.vent_open());
        a.valves_stuck_closed = true;
        a.write(&on, 2.0, 1e-3, 0.0, 5e5);
        a.update_valves(3.0);
        assert!(!a.fill_open(), "a stuck valve ignores the command");
    }
}
