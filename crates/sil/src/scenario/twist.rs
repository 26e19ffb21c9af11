//! `twist`: thesis objective 3 (§2.4) — "handle a deviation in the driving plane of 10 mm
//! when fully loaded, by maintaining all wheels in contact". Standing: a pad under the FL
//! wheel rises (+10 mm) or sinks (−10 mm) over 0.5 s with the controller running
//! (levelling included). Moving: the vehicle drives at 0.5 m/s over a 10 mm plate and a
//! 10 mm pit under the left track. The rigid vehicle runs the same floors; where its
//! compliant rollers alone keep it on the floor, a 20 mm twist shows the lift-off.

use sdu_sim::vehicle::{Floor, FloorFeature, InitialConditions, Suspension, VehicleEventKind};

use super::common::{Ctx, T_START_S, drive_script, forward};
use super::{Criterion, Mode, RecordedRun, Relation, ScenarioOutcome, SourceKind};
use crate::SilError;
use crate::script::{Action, Scheduled};
use sdu_control::drive::Twist;

/// Objective 3's deviation \[m\] (§2.4, §2.6 "will not exceed 10 mm up or down").
const DEVIATION_M: f64 = 0.010;
/// Driving speed over the plate \[m/s\]: a slow floor-flatness case (the bump scenario
/// covers speed). Assumed.
const MOVING_SPEED_M_S: f64 = 0.5;
const PAD_START_S: f64 = 1.5;
const PAD_RAMP_S: f64 = 0.5;

fn static_end(mode: Mode) -> f64 {
    match mode {
        Mode::Reduced => 3.0,
        // Long enough for levelling to answer (1 s confirmation, pulses, 3 s pauses).
        Mode::Full => 15.0,
    }
}

fn moving_end(_mode: Mode) -> f64 {
    // Ramp to 0.5 m/s (0.77 s), plate 1.0–2.0 m and pit 3.0–4.0 m under the left track:
    // the rear wheel leaves the pit at x_cg ≈ 4.4 m.
    T_START_S + 0.8 + 5.2 / MOVING_SPEED_M_S
}

pub fn planned_s(mode: Mode) -> f64 {
    4.0 * static_end(mode) + static_end(Mode::Reduced) + 2.0 * moving_end(mode)
}

struct Result1 {
    min_n: [f64; 4],
    static_n: [f64; 4],
    /// Contact forces once the pad has settled, before the levelling could act
    /// ([`LEVELLING_FREE_S`]).
    settled_n: [f64; 4],
    final_n: [f64; 4],
    lost: usize,
}

/// Time after the pad's ramp at which the contact forces are the suspension's own answer to
/// the twist \[s\]: 0.5 s, inside the levelling's confirmation time (1 s,
/// `control.levelling.confirm_s`), so no valve has moved yet. Assumed.
const LEVELLING_FREE_S: f64 = 0.5;

/// A levelling that fights a twist may shift at most this much more load onto a diagonal
/// than the suspension itself does (assumed: 10 % for the gas's slow settling).
const DIAGONAL_SHIFT_BOUND: f64 = 1.1;

/// Half the difference between the two diagonals' loads (FL + RR against FR + RL) \[N\].
fn diagonal_imbalance_n(n: &[f64; 4]) -> f64 {
    0.5 * ((n[0] + n[3]) - (n[1] + n[2])).abs()
}

impl Result1 {
    fn min_ratio(&self) -> f64 {
        (0..4)
            .map(|i| self.min_n[i] / self.static_n[i])
            .fold(f64::INFINITY, f64::min)
    }
    fn min_force(&self) -> f64 {
        self.min_n.iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// The final diagonal imbalance over the settled one (1: the levelling shifted nothing).
    fn diagonal_shift(&self) -> f64 {
        diagonal_imbalance_n(&self.final_n) / diagonal_imbalance_n(&self.settled_n)
    }
}

#[allow(clippy::too_many_arguments)] // one run's pieces
fn one(
    ctx: &mut Ctx<'_>,
    out: &mut ScenarioOutcome,
    name: &str,
    susp: Suspension,
    floor: &Floor,
    script: Vec<Scheduled>,
    end_s: f64,
    from_s: f64,
) -> Result<Result1, SilError> {
    let mut setup = ctx.setup.clone();
    setup.sim.h_max_s = setup.sim.h_max_s.min(floor.step_cap_s(MOVING_SPEED_M_S));
    let mut min_n = [f64::INFINITY; 4];
    let mut static_n = [f64::NAN; 4];
    let mut final_n = [f64::NAN; 4];
    let mut settled_n = [f64::NAN; 4];
    let settled_at_s = PAD_START_S + PAD_RAMP_S + LEVELLING_FREE_S;
    let (trace, summary) = ctx.run(
        &setup,
        susp,
        floor,
        &InitialConditions::default(),
        script,
        end_s,
        5,
        |rig| {
            let s = rig.signals();
            if static_n[0].is_nan() {
                for (k, c) in s.corners.iter().enumerate() {
                    static_n[k] = c.contact_force_n;
                }
            }
            if s.t_s >= from_s {
                for (m, c) in min_n.iter_mut().zip(&s.corners) {
                    *m = m.min(c.contact_force_n);
                }
            }
            for (f, c) in final_n.iter_mut().zip(&s.corners) {
                *f = c.contact_force_n;
            }
            if settled_n[0].is_nan() && s.t_s >= settled_at_s {
                settled_n = final_n;
            }
        },
    )?;
    let r = Result1 {
        min_n,
        static_n,
        settled_n,
        final_n,
        lost: summary.count(VehicleEventKind::ContactLost),
    };
    out.metric(&format!("{name}_min_contact_n"), r.min_force());
    out.metric(&format!("{name}_min_load_ratio"), r.min_ratio());
    out.metric(&format!("{name}_contact_losses"), r.lost as f64);
    out.note(format!(
        "{name}: min contact FL {:.0} N, FR {:.0} N, RL {:.0} N, RR {:.0} N (static {:.0} N); final FL {:.0} N, FR {:.0} N, RL {:.0} N, RR {:.0} N; faults: {}",
        r.min_n[0],
        r.min_n[1],
        r.min_n[2],
        r.min_n[3],
        r.static_n[0],
        r.final_n[0],
        r.final_n[1],
        r.final_n[2],
        r.final_n[3],
        summary.faults_text()
    ));
    out.runs.push(RecordedRun {
        name: name.to_string(),
        trace,
    });
    Ok(r)
}

/// Objective 3 for one case: the least contact force stays positive and no wheel leaves
/// the floor.
fn check_contact(out: &mut ScenarioOutcome, case: &str, r: &Result1) {
    out.check(
        Criterion::new(
            format!("{case}: every wheel keeps contact (least contact force)"),
            Relation::Above,
            0.0,
            r.min_force(),
            "N",
            SourceKind::ThesisObjective,
            "thesis objective 3 (§2.4)",
        )
        .objective(3)
        .because("a wheel lost contact with the floor"),
    );
    out.check(
        Criterion::new(
            format!("{case}: contact losses"),
            Relation::AtMost,
            0.0,
            r.lost as f64,
            "-",
            SourceKind::ThesisObjective,
            "thesis objective 3 (§2.4)",
        )
        .objective(3)
        .because("a wheel left the floor"),
    );
}

/// The moving case's floor: a 10 mm plate (1–2 m) and a 10 mm pit (3–4 m) under the left
/// track, 0.3 m wide, 0.2 m ramps.
fn moving_floor(t: &sdu_sim::vehicle::VehicleTwinParams) -> Result<Floor, SilError> {
    let (fl_x, fl_y) = (
        0.5 * t.unit.vehicle.wheelbase_m - t.unit.vehicle.cg_offset_x_m,
        0.5 * t.unit.vehicle.track_m - t.unit.vehicle.cg_offset_y_m,
    );
    let (y0, y1) = (fl_y - 0.15, fl_y + 0.15);
    Ok(Floor::flat()
        .with(FloorFeature::plate(
            1.0 + fl_x,
            2.0 + fl_x,
            y0,
            y1,
            DEVIATION_M,
            0.2,
        ))?
        .with(FloorFeature::pit(
            3.0 + fl_x,
            4.0 + fl_x,
            y0,
            y1,
            DEVIATION_M,
            0.2,
        ))?)
}

/// The moving case as a world (the HIL server plays it; `run` below runs the same).
pub fn world(setup: &crate::SilSetup, mode: Mode) -> Result<super::World, SilError> {
    let floor = moving_floor(&setup.twin)?;
    Ok(super::World {
        name: "twist (moving over a plate and a pit)",
        step_cap_s: floor.step_cap_s(MOVING_SPEED_M_S),
        floor,
        mass_kg: setup.twin.unit.vehicle.mass_kg,
        script: drive_script(forward(MOVING_SPEED_M_S), T_START_S),
        duration_s: moving_end(mode),
    })
}

pub fn run(ctx: &mut Ctx<'_>, out: &mut ScenarioOutcome) -> Result<(), SilError> {
    let t = ctx.setup.twin;
    let (fl_x, fl_y) = (
        0.5 * t.unit.vehicle.wheelbase_m - t.unit.vehicle.cg_offset_x_m,
        0.5 * t.unit.vehicle.track_m - t.unit.vehicle.cg_offset_y_m,
    );
    let standing = vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(T_START_S, Action::Start),
    ];
    let end = static_end(ctx.mode);
    let mut suspended_static = Vec::new();
    for (label, d) in [("up", DEVIATION_M), ("down", -DEVIATION_M)] {
        let floor = Floor::flat().with(FloorFeature::twist_under(
            fl_x,
            fl_y,
            d,
            PAD_START_S,
            PAD_RAMP_S,
        ))?;
        for (susp_name, susp) in [
            ("oleo", Suspension::default()),
            ("rigid", Suspension::Rigid),
        ] {
            let name = format!("static_{label}_{susp_name}");
            let r = one(ctx, out, &name, susp, &floor, standing.clone(), end, 0.0)?;
            if susp_name == "oleo" {
                suspended_static.push((label, r));
            }
        }
    }
    for (label, r) in &suspended_static {
        let case = format!("standing, FL {label} 10 mm");
        check_contact(out, &case, r);
        out.metric(
            &format!("static_{label}_oleo_diagonal_shift"),
            r.diagonal_shift(),
        );
        out.check(
            Criterion::new(
                format!("{case}: the levelling loads no diagonal (final diagonal imbalance over the suspension's own)"),
                Relation::AtMost,
                DIAGONAL_SHIFT_BOUND,
                r.diagonal_shift(),
                "-",
                SourceKind::Assumed,
                "assumed: levelling each corner on a twisted floor moves load onto one diagonal (issue 23); 10 % for the gas settling",
            )
            .because("the levelling pumped the floor's twist into the wheel loads (control.levelling.mode = body levels the body and leaves a twist alone)"),
        );
    }
    // Lift-off of the rigid vehicle: twice the deviation.
    let floor20 = Floor::flat().with(FloorFeature::twist_under(
        fl_x,
        fl_y,
        2.0 * DEVIATION_M,
        PAD_START_S,
        PAD_RAMP_S,
    ))?;
    let r20 = one(
        ctx,
        out,
        "static_up20_rigid",
        Suspension::Rigid,
        &floor20,
        standing.clone(),
        static_end(Mode::Reduced),
        0.0,
    )?;
    out.note(format!(
        "rigid vehicle, FL raised 20 mm: least contact force {:.0} N, {} contact loss(es) — its compliant rollers alone carry ±10 mm (a lift needs 4·N/k = {:.1} mm)",
        r20.min_force(),
        r20.lost,
        4.0 * r20.static_n[1] / t.unit.roller.contact_stiffness_n_per_m * 1e3
    ));
    // Moving over a plate and a pit under the left track.
    let floor = moving_floor(&t)?;
    let end = moving_end(ctx.mode);
    let script = drive_script(forward(MOVING_SPEED_M_S), T_START_S);
    let mo = one(
        ctx,
        out,
        "moving_oleo",
        Suspension::default(),
        &floor,
        script.clone(),
        end,
        T_START_S,
    )?;
    one(
        ctx,
        out,
        "moving_rigid",
        Suspension::Rigid,
        &floor,
        script,
        end,
        T_START_S,
    )?;
    check_contact(out, "driving over a ±10 mm plate and pit", &mo);
    Ok(())
}
