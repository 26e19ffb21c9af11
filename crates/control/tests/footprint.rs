//! Memory: the whole vehicle controller state is small, fixed-size and `Copy`.
//!
//! No allocation: `sdu-control` and `sdu-hal` are `#![no_std]` and do not link `alloc`
//! (there is no `extern crate alloc` in either), so they cannot allocate; the bare-metal
//! build in CI (`thumbv7em-none-eabihf`, which has no allocator) proves it. A counting
//! global allocator would need `unsafe`, which the workspace forbids.

use sdu_control::drive::Twist;
use sdu_control::{UnitController, VehicleController, VehicleInputs, VehicleParams};

#[test]
fn the_vehicle_controller_fits_in_16_kib() {
    let size = core::mem::size_of::<VehicleController>();
    let unit = core::mem::size_of::<UnitController>();
    println!("size_of::<VehicleController>() = {size} B, size_of::<UnitController>() = {unit} B");
    assert!(size <= 16 * 1024, "{size} B");
    assert!(size >= 4 * unit, "four units inside");
}

#[test]
fn a_copy_is_an_independent_replica() {
    // The state is plain data: a copy stepped with the same inputs gives bit-identical
    // outputs (determinism; no hidden global or heap state).
    let mut a = VehicleController::new(VehicleParams::THESIS).expect("valid");
    let mut inputs = VehicleInputs::at_rest(5.0);
    for u in inputs.units.iter_mut() {
        u.accel_v = Some(7.5);
    }
    for k in 0..3000u32 {
        inputs.start = k == 800;
        inputs.command = k.is_multiple_of(20).then_some(Twist::new(1.0, 0.3, 0.2));
        a.step(&inputs, 1e-3);
    }
    let mut b = a;
    for k in 0..3000u32 {
        inputs.command = k.is_multiple_of(20).then_some(Twist::new(0.5, -0.2, 0.1));
        for (j, u) in inputs.units.iter_mut().enumerate() {
            u.hall_count = u.hall_count.wrapping_add(3 + j as i32);
            u.pot_v = 5.0 + 0.5 * libm::sin(k as f64 * 0.01 + j as f64);
        }
        let oa = a.step(&inputs, 1e-3);
        let ob = b.step(&inputs, 1e-3);
        assert_eq!(oa, ob);
    }
    assert_eq!(a, b);
}
