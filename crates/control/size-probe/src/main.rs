//! A minimal bare-metal program that builds the thesis vehicle controller and runs its tick
//! forever, so that the linker keeps exactly the code one vehicle tick needs (the four
//! units, all eight damping laws, levelling, drive, faults, supervisor, plus the `libm`
//! and compiler-builtin routines they call). Inputs and outputs pass through
//! `core::hint::black_box` so nothing is constant-folded away. It is never run; it is
//! measured with `llvm-size`.
#![no_std]
#![no_main]

use core::hint::black_box;
use core::panic::PanicInfo;

use sdu_control::damping::DampingLaw;
use sdu_control::drive::Twist;
use sdu_control::{VehicleController, VehicleInputs, VehicleParams};

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    loop {}
}

/// Entry point (the linker's default entry symbol).
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    let mut p = VehicleParams::THESIS;
    // Every law reachable: the law of each unit comes from an opaque index.
    let pick = black_box(0usize);
    for (k, u) in p.units.iter_mut().enumerate() {
        u.law = DampingLaw::ALL_DEFAULTS[(pick + k) % 8];
    }
    let p = black_box(p);
    let Ok(mut ctl) = VehicleController::new(p) else {
        loop {}
    };
    let mut inputs = VehicleInputs::at_rest(5.0);
    loop {
        black_box(&mut inputs);
        inputs.command = black_box(Some(Twist::new(0.5, 0.0, 0.0)));
        let out = ctl.step(&inputs, black_box(1e-3));
        black_box(&out);
        black_box(ctl.status());
    }
}
