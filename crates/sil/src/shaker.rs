//! The vehicle on a shaker with its controller in the loop: the stepped sine of a
//! semi-active law (`sdu frequency --vehicle --amplitude`, the first harmonic in
//! `sdu-frequency`).
//!
//! The vehicle stands on a flat floor with a round pad under one wheel
//! ([`FloorFeature::shaker_under`], the twist pad's size); the controller is started as in
//! the `twist` scenario (zero twist commanded from 0 s, Start pressed at 1 s) and the pad
//! starts to move, `A·sin(2πf·(t − t₀))`, at `t₀` = [`SHAKER_START_S`], when the standing
//! `twist` scenario's pad starts to rise (the controller is running by then). The run goes
//! on for `settle_s` and then whole cycles, recorded tick by tick (the controller's tick)
//! from the twin's own signals at that corner: the floor under it, the body's vertical
//! acceleration above it, the stroke and the contact force.

use sdu_control::drive::Twist;
use sdu_sim::vehicle::{Corner, Floor, FloorFeature, InitialConditions, Suspension};

use crate::rig::Rig;
use crate::scenario::T_START_S;
use crate::script::{Action, Scheduled};
use crate::{SilError, SilSetup};

/// When the pad starts to move \[s\]: 1.5, as the `twist` scenario's pad (assumed: the
/// controller, started at 1 s, runs by then).
pub const SHAKER_START_S: f64 = 1.5;

/// The record of one shaker run at one corner, tick by tick.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShakerRecord {
    /// Time \[s\].
    pub time_s: Vec<f64>,
    /// Floor height under the wheel \[m\].
    pub floor_z_m: Vec<f64>,
    /// Body vertical acceleration above the wheel \[m/s²\].
    pub body_az_m_s2: Vec<f64>,
    /// Stroke (+ compression, from static) \[m\].
    pub stroke_m: Vec<f64>,
    /// Contact force \[N\].
    pub contact_force_n: Vec<f64>,
    /// Fault codes the controller raised during the run (their names).
    pub faults: Vec<&'static str>,
}

/// Run the vehicle with `suspension` and the controller of `setup` on a shaker of
/// `amplitude_m` at `f_hz` under `corner` (module docs), recording from `record_from_s`
/// (after the shaker's start) to `duration_s` after it.
pub fn shaker_run(
    setup: &SilSetup,
    suspension: Suspension,
    corner: Corner,
    amplitude_m: f64,
    f_hz: f64,
    record_from_s: f64,
    duration_s: f64,
) -> Result<ShakerRecord, SilError> {
    if !(record_from_s.is_finite() && duration_s.is_finite() && record_from_s < duration_s) {
        return Err(SilError::Setup(format!(
            "shaker: record from {record_from_s} s to {duration_s} s"
        )));
    }
    let t = &setup.twin;
    let (x, y) = (
        corner.sign_x() * 0.5 * t.unit.vehicle.wheelbase_m - t.unit.vehicle.cg_offset_x_m,
        corner.sign_y() * 0.5 * t.unit.vehicle.track_m - t.unit.vehicle.cg_offset_y_m,
    );
    let floor = Floor::flat().with(FloorFeature::shaker_under(
        x,
        y,
        amplitude_m,
        f_hz,
        SHAKER_START_S,
    ))?;
    let script = vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(T_START_S, Action::Start),
    ];
    let mut rig = Rig::new(
        setup,
        suspension,
        &floor,
        &InitialConditions::default(),
        script,
    )?;
    let (from, end) = (SHAKER_START_S + record_from_s, SHAKER_START_S + duration_s);
    let ci = corner.index();
    let mut rec = ShakerRecord::default();
    rig.run_until(end, |r| {
        let t = r.time_s();
        if t >= from - 1e-9 {
            let c = r.sim().signals().corners[ci];
            rec.time_s.push(t);
            rec.floor_z_m.push(c.floor_z_m);
            rec.body_az_m_s2.push(c.body_corner_az_m_s2);
            rec.stroke_m.push(c.stroke_m);
            rec.contact_force_n.push(c.contact_force_n);
        }
    })?;
    rec.faults = rig
        .faults()
        .seen()
        .into_iter()
        .map(|(code, _)| code.info().name)
        .collect();
    Ok(rec)
}
