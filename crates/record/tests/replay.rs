//! Record a controller run, read it back, replay it: the same controller reproduces every
//! output bit for bit; another parameter set is caught at the first tick it differs.

use sdu_control::drive::Twist;
use sdu_control::vehicle::{VehicleController, VehicleInputs};
use sdu_hal::{UnitInputs, UnitOutputs};
use sdu_record::{Recorder, read, read_bytes, replay};

fn params() -> sdu_control::vehicle::VehicleParams {
    sdu_config::Config::thesis_default()
        .expect("default")
        .to_control()
        .expect("controller")
}

/// A SIL run (the controller against the twin: homing, start, driving at 0.5 m/s) recorded
/// tick by tick; the controller's inputs and outputs as it saw them.
fn record(seconds: f64) -> (Vec<u8>, Vec<(VehicleInputs, [UnitOutputs; 4])>) {
    use sdu_sil::{Action, Rig, Scheduled};
    use sdu_sim::vehicle::{Floor, InitialConditions, Suspension};
    let setup = sdu_config::Config::thesis_default()
        .expect("default")
        .sil_setup(1)
        .expect("setup");
    let floor = Floor::flat();
    let script = vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(1.0, Action::Start),
        Scheduled::at(
            1.2,
            Action::Command(Twist {
                vx_m_s: 0.5,
                vy_m_s: 0.0,
                wz_rad_s: 0.1,
            }),
        ),
    ];
    let mut rig = Rig::new(
        &setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        script,
    )
    .expect("rig");
    let mut buf = std::io::Cursor::new(Vec::new());
    let mut rec = Recorder::new(&mut buf, "memory", "# config", "test").expect("recorder");
    let mut seen = Vec::new();
    let dt = rig.tick_s();
    let mut k = 0u64;
    rig.run_until(seconds, |r| {
        let vi = *r.controller_inputs();
        let out = *r.unit_outputs();
        rec.tick(k, k * 1_000_000, dt, &vi, &out).expect("tick");
        seen.push((vi, out));
        k += 1;
    })
    .expect("run");
    rec.finish().expect("finish");
    (buf.into_inner(), seen)
}

#[test]
fn a_recording_reads_back_bit_for_bit_and_replays_identically() {
    let (bytes, seen) = record(3.0);
    let r = read_bytes(&bytes, "memory").expect("read");
    assert_eq!(r.source, "test");
    assert_eq!(r.config_toml, "# config");
    assert_eq!(r.ticks.len(), seen.len());
    for (k, (t, (vi, out))) in r.ticks.iter().zip(&seen).enumerate() {
        assert_eq!(t.tick, k as u64);
        for (g, w) in t.inputs.units.iter().zip(vi.units.iter()) {
            assert_eq!(g.pot_v.to_bits(), w.pot_v.to_bits());
            assert_eq!(g.accel_v.map(f64::to_bits), w.accel_v.map(f64::to_bits));
            assert_eq!((g.hall_count, g.io_errors), (w.hall_count, w.io_errors));
        }
        assert_eq!(t.inputs.command, vi.command);
        assert_eq!((t.inputs.start, t.inputs.estop), (vi.start, vi.estop));
        assert_eq!(&t.outputs, out);
    }
    // The run did something: the wheels were driven.
    assert!(seen.iter().any(|(_, o)| o[0].throttle_v > 0.1));
    let mut again = VehicleController::new(params()).expect("controller");
    assert_eq!(
        replay(&r, &mut again),
        None,
        "the same controller: no difference"
    );
}

fn other_params() -> sdu_control::vehicle::VehicleParams {
    let mut p = params();
    // The wheels' speed controller: another throttle as soon as the vehicle drives.
    for u in &mut p.units {
        u.wheel.kp_per_rad_s *= 1.5;
    }
    p
}

#[test]
fn a_different_controller_is_caught_at_the_first_differing_tick() {
    let (bytes, _) = record(3.0);
    let r = read_bytes(&bytes, "memory").expect("read");
    let mut other = VehicleController::new(other_params()).expect("controller");
    let d = replay(&r, &mut other).expect("a difference");
    assert_ne!(d.recorded, d.replayed, "{d:?}");
    // The ticks before it matched: replaying only those finds nothing.
    let mut before = r.clone();
    before.ticks.retain(|t| t.tick < d.tick);
    let mut third = VehicleController::new(other_params()).expect("controller");
    assert_eq!(replay(&before, &mut third), None);
}

#[test]
fn a_truncated_or_foreign_file_is_an_error_not_a_panic() {
    let (bytes, _) = record(0.2);
    for cut in [0, 8, 100, bytes.len() / 2, bytes.len() - 1] {
        let _ = read_bytes(&bytes[..cut], "cut");
    }
    let dir = tempfile::tempdir().expect("dir");
    let p = dir.path().join("not.mcap");
    std::fs::write(&p, b"hello").expect("write");
    let e = read(&p).expect_err("not MCAP");
    assert!(e.to_string().contains("not.mcap"), "{e}");
    assert!(read(&dir.path().join("missing.mcap")).is_err());
    let _ = UnitInputs::at_rest(0.0);
}

/// A schema-1 file (`tests/fixtures/v1.mcap`, written by the schema-1 writer: a SIL run of
/// 0.15 s, the default configuration) still reads and replays.
#[test]
fn a_schema_1_recording_still_reads_and_replays() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/v1.mcap");
    let r = read(&path).expect("the v1 fixture reads");
    assert_eq!(r.source, "schema-1 fixture (SIL, 0.15 s)");
    assert!(r.config_toml.contains("[control"), "{}", r.config_toml);
    assert_eq!(r.ticks.len(), 150);
    for (k, t) in r.ticks.iter().enumerate() {
        assert_eq!(t.tick, k as u64);
        assert_eq!(t.dt_s, r.ticks[0].dt_s);
    }
    assert!(r.ticks[0].dt_s > 0.0 && r.ticks[0].dt_s < 0.1);
    let mut cfg = sdu_config::Config::thesis_default().expect("default");
    cfg.overlay_str("v1 fixture", &r.config_toml)
        .expect("config");
    let mut c = VehicleController::new(cfg.to_control().expect("controller")).expect("controller");
    assert_eq!(
        replay(&r, &mut c),
        None,
        "the same controller: no difference"
    );
}
