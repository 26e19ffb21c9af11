//! `load-change`: a 400 kg payload set down on the standing 600 kg vehicle (600 → 1000 kg,
//! SPEC §5); the controller's levelling (SPEC §4.3) must bring every corner back to its
//! ride height. The full form also lifts it off again (1000 → 600 kg).
//!
//! The ride-height error is the twin's true stroke from the levelling target (not the pot
//! reading, which carries its own 1 % linearity error).

use sdu_control::drive::Twist;
use sdu_control::fault::FaultCode;
use sdu_sim::vehicle::{Floor, InitialConditions, Suspension, VehicleEventKind};

use super::common::{Ctx, T_START_S};
use super::{Criterion, Mode, RecordedRun, Relation, ScenarioOutcome, SourceKind};
use crate::SilError;
use crate::script::{Action, Scheduled};

/// Payload \[kg\]: 1000 − 600 (SPEC §5).
const PAYLOAD_KG: f64 = 400.0;
const LOAD_AT_S: f64 = 2.0;

fn end_s(mode: Mode) -> f64 {
    LOAD_AT_S
        + match mode {
            Mode::Reduced => 25.0,
            Mode::Full => 45.0,
        }
}

pub fn planned_s(mode: Mode) -> f64 {
    match mode {
        Mode::Reduced => end_s(mode),
        Mode::Full => 2.0 * end_s(mode),
    }
}

/// The script of one case: hold still, start, set the payload change down at 2 s.
fn script(change_kg: f64) -> Vec<Scheduled> {
    vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(T_START_S, Action::Start),
        Scheduled::at(LOAD_AT_S, Action::Payload(change_kg)),
    ]
}

/// The load case as a world (the HIL server plays it; `run` below runs the same).
pub fn world(setup: &crate::SilSetup, mode: Mode) -> super::World {
    super::World {
        name: "load-change (400 kg set down on the 600 kg vehicle)",
        floor: Floor::flat(),
        mass_kg: setup.twin.unit.vehicle.mass_kg - PAYLOAD_KG,
        script: script(PAYLOAD_KG),
        duration_s: end_s(mode),
        step_cap_s: f64::INFINITY,
    }
}

pub fn run(ctx: &mut Ctx<'_>, out: &mut ScenarioOutcome) -> Result<(), SilError> {
    let full_mass = ctx.setup.twin.unit.vehicle.mass_kg;
    let mut cases = vec![("load", full_mass - PAYLOAD_KG, PAYLOAD_KG)];
    if ctx.mode == Mode::Full {
        cases.push(("unload", full_mass, -PAYLOAD_KG));
    }
    let deadband = ctx.setup.control.units[0].levelling.deadband_m;
    let timeout = ctx.setup.control.units[0].levelling.timeout_s;
    let end = end_s(ctx.mode);
    let floor = Floor::flat();
    for (name, start_mass, change) in cases {
        let mut setup = ctx.setup.clone();
        setup.twin.unit.vehicle.mass_kg = start_mass;
        let script = script(change);
        let mut peak_err: f64 = 0.0;
        let mut last_outside = LOAD_AT_S;
        let mut final_err = [0.0; 4];
        let mut fill_s = [0.0; 4];
        let mut vent_s = [0.0; 4];
        let mut pulses = [0u32; 4];
        let mut prev_open = [false; 4];
        let dt = setup.control.rates.tick_period_s;
        let (trace, summary) = ctx.run(
            &setup,
            Suspension::default(),
            &floor,
            &InitialConditions::default(),
            script,
            end,
            10,
            |rig| {
                let s = rig.signals();
                if s.t_s < LOAD_AT_S {
                    return;
                }
                let mut outside = false;
                for (k, c) in s.corners.iter().enumerate() {
                    peak_err = peak_err.max(c.stroke_m.abs());
                    outside |= c.stroke_m.abs() > deadband;
                    final_err[k] = c.stroke_m;
                    let hw = rig.corner(sdu_sim::vehicle::Corner::ALL[k]);
                    let open = hw.strut.fill_open() || hw.strut.vent_open();
                    if hw.strut.fill_open() {
                        fill_s[k] += dt;
                    }
                    if hw.strut.vent_open() {
                        vent_s[k] += dt;
                    }
                    if open && !prev_open[k] {
                        pulses[k] += 1;
                    }
                    prev_open[k] = open;
                }
                if outside {
                    last_outside = s.t_s;
                }
            },
        )?;
        let settled = final_err.iter().all(|e| e.abs() <= deadband);
        let settle_s = if settled {
            last_outside - LOAD_AT_S
        } else {
            f64::INFINITY
        };
        let worst_final = final_err.iter().map(|e| e.abs()).fold(0.0, f64::max);
        let timeout_seen = summary.faults.first_s(FaultCode::LevellingTimeout);
        out.metric(&format!("{name}_peak_height_error_mm"), peak_err * 1e3);
        out.metric(&format!("{name}_final_height_error_mm"), worst_final * 1e3);
        out.metric(&format!("{name}_settle_time_s"), settle_s);
        out.metric(
            &format!("{name}_valve_pulses"),
            f64::from(pulses.iter().sum::<u32>()),
        );
        out.metric(&format!("{name}_fill_open_s"), fill_s.iter().sum());
        out.metric(&format!("{name}_vent_open_s"), vent_s.iter().sum());
        out.metric(
            &format!("{name}_end_stop_contacts"),
            summary.count(VehicleEventKind::EndStopContact) as f64,
        );
        out.note(format!(
            "{name} ({start_mass:.0} → {:.0} kg): final error FL {:+.2} mm, FR {:+.2} mm, RL {:+.2} mm, RR {:+.2} mm; valve pulses {:?}; faults: {}",
            start_mass + change,
            final_err[0] * 1e3,
            final_err[1] * 1e3,
            final_err[2] * 1e3,
            final_err[3] * 1e3,
            pulses,
            summary.faults_text()
        ));
        out.check(
            Criterion::new(
                format!("{name}: ride height settles inside the ±{:.0} mm deadband within the levelling timeout", deadband * 1e3),
                Relation::AtMost,
                timeout,
                settle_s,
                "s",
                SourceKind::Specification,
            "SPEC §4.3 levelling deadband and timeout (control.levelling.*)",
            ).objective(1)
            .because("levelling did not bring every corner back into its deadband"),
        );
        out.check(
            Criterion::new(
                format!("{name}: final ride-height error"),
                Relation::AtMost,
                deadband * 1e3,
                worst_final * 1e3,
                "mm",
                SourceKind::Specification,
                "SPEC §4.3 levelling deadband",
            )
            .objective(1)
            .because("a corner is left outside the deadband"),
        );
        out.check(
            Criterion::new(
                format!("{name}: levelling-timeout faults"),
                Relation::AtMost,
                0.0,
                if timeout_seen.is_some() { 1.0 } else { 0.0 },
                "-",
                SourceKind::Specification,
                "SPEC §4.5: a levelling timeout means the correction failed",
            )
            .objective(1)
            .because("the levelling gave up (timeout)"),
        );
        out.runs.push(RecordedRun {
            name: name.to_string(),
            trace,
        });
    }
    Ok(())
}
