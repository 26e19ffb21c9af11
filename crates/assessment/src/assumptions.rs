//! What the models and the controller assume where the thesis and the SPEC are silent: the
//! lists each crate owns (`crates/sim`, `crates/control`, `crates/sil`: `ASSUMPTIONS.md`,
//! embedded as `ASSUMPTIONS_MD`; the docs point at them) and the values of this run's SIL
//! hardware models, which come from the configuration and so are listed from the setup.

use crate::markdown::markdown_items;
use sdu_report::{Block, Section};
use sdu_sil::SilSetup;
use sdu_sil::scenario::num;

/// The heading of the list in each crate's `ASSUMPTIONS.md`.
pub const HEADING: &str = "## Assumptions";

/// The values of the SIL hardware models in `setup`, one item each, with their keys.
pub fn sil_values(setup: &SilSetup) -> Vec<String> {
    let s = &setup.sensors;
    let v = &setup.vec200;
    let mut out = Vec::new();
    match &s.adc {
        Some(adc) => out.push(format!(
            "PLC analogue input: {} bit over 0–{} V ({:.2} mV per code; sil.adc.bits, design.divider.plc_input_max_v); outside the span clips",
            adc.bits,
            adc.full_scale_v,
            adc.lsb_v() * 1e3
        )),
        None => out.push("PLC analogue input: ideal (no quantisation; sil.adc.bits = 0)".into()),
    }
    out.push(format!(
        "Stroke pot noise: σ = {} mV (sil.pot.noise_v; assumed ≈ 1 LSB); linearity error bound ±{} % of full scale (pot.linearity_pct; LP-50FP datasheet, App. S), sign and size drawn per unit from the seed",
        num(s.pot_noise_v * 1e3),
        num(s.pot_linearity * 100.0)
    ));
    out.push(format!(
        "Accelerometer noise: σ = {} mV (sil.accel.noise_v; assumed, a typical analogue MEMS sensor)",
        num(s.accel_noise_v * 1e3)
    ));
    out.push(format!(
        "VEC200 throttle: {} V at the PLC is full scale (2 × drive.controller.throttle_max_v) = {} N·m motor torque (HPM3000B peak, Table Q.2, configs/design/hpm3000b.toml); torque time constant {} ms (sil.vec200.torque_time_constant_s; assumed)",
        num(v.throttle_full_scale_v),
        num(v.peak_torque_n_m),
        num(v.torque_time_constant_s * 1e3)
    ));
    out.push(format!(
        "VEC200 brake: LOW {} N·m, HIGH {} N·m, fading to zero below {} rad/s motor speed (sil.vec200.brake_low_n_m, brake_high_n_m, brake_fade_rad_s; assumed)",
        num(v.brake_low_n_m),
        num(v.brake_high_n_m),
        num(v.brake_fade_rad_s)
    ));
    out.push(format!(
        "VEC200 fault LED: {} s on / {} s off per blink, {} s between bursts (sil.vec200.blink_phase_s, blink_pause_s; assumed)",
        num(v.blink_phase_s),
        num(v.blink_phase_s),
        num(v.blink_pause_s)
    ));
    out.push(format!(
        "Navigation commands every {} s ({} Hz) (sil.command_period_s; assumed)",
        num(setup.command_period_s),
        num(1.0 / setup.command_period_s)
    ));
    out.push(format!(
        "Plunger position at power-up: {} steps from the open end (sil.plunger_start_steps; assumed; homing finds the end)",
        setup.plunger_start_steps
    ));
    out.push(format!(
        "Twin integrator: {:?}, rtol {:e}, atol {:e}, step cap {} ms (code defaults, no keys; tightened per scenario for short floor features)",
        setup.sim.method,
        setup.sim.tol.rtol,
        setup.sim.tol.atol,
        num(setup.sim.h_max_s * 1e3)
    ));
    out.push(format!("Noise seed: {}", setup.seed));
    out
}

/// The `assumptions` section: the lists of the twin, the controller and the SIL, and the
/// values of this run's SIL hardware models.
pub fn section(setup: &SilSetup) -> Section {
    Section::new("assumptions", "Assumptions")
        .with_block(Block::Paragraph(
            "What the models and the controller assume where the thesis and the SPEC are \
             silent. The first three lists are taken from the docs when sdu is built; the \
             last lists the values of this run's SIL hardware models."
                .into(),
        ))
        .with_subsection(
            Section::new("assumptions-vehicle", "Full-vehicle twin (docs/vehicle.md)")
                .with_block(Block::List(markdown_items(sdu_sim::ASSUMPTIONS_MD, HEADING))),
        )
        .with_subsection(
            Section::new("assumptions-controller", "Controller (docs/controller.md)").with_block(
                Block::List(markdown_items(sdu_control::ASSUMPTIONS_MD, HEADING)),
            ),
        )
        .with_subsection(
            Section::new("assumptions-sil", "Software-in-the-loop (docs/sil.md)")
                .with_block(Block::List(markdown_items(sdu_sil::ASSUMPTIONS_MD, HEADING))),
        )
        .with_subsection(
            Section::new(
                "assumptions-sil-values",
                "SIL hardware model values in this run (the sil.* configuration keys; sdu-sil: sensors, VEC200, rig)",
            )
            .with_block(Block::List(sil_values(setup))),
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crates_assumption_lists_parse_into_items() {
        let v = markdown_items(sdu_sim::ASSUMPTIONS_MD, HEADING);
        assert!(v.len() >= 5, "{v:?}");
        assert!(
            v[0].starts_with("Roll and pitch are small angles"),
            "{}",
            v[0]
        );
        // A wrapped item is one item.
        assert!(
            v.iter()
                .any(|i| i.contains("anti-squat") && i.contains("neglected"))
        );
        let c = markdown_items(sdu_control::ASSUMPTIONS_MD, HEADING);
        assert!(c.len() >= 5, "{c:?}");
        assert!(c.iter().all(|i| !i.starts_with("- ") && !i.contains('`')));
        assert!(c.iter().any(|i| i.starts_with("Pot:")));
        let s = markdown_items(sdu_sil::ASSUMPTIONS_MD, HEADING);
        assert!(s.len() >= 3, "{s:?}");
    }
}
