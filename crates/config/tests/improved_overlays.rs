//! The improved-unit overlays state the pot's calibration by hand (TOML has no formulas):
//! each must be what `sdu design divider` computes for the divider it configures, in the
//! twin's pot, the controller's calibration and the pot's span alike, or the controller
//! would misread the stroke it levels and the end stops it judges.

use sdu_config::Config;
use std::path::Path;

fn overlay(name: &str) -> Config {
    let mut c = Config::thesis_default().expect("default");
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs")
        .join(name);
    c.load_file(&path).expect("overlay");
    c
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn each_overlays_pot_calibration_is_its_dividers_nominal() {
    for name in ["improved-unit.toml", "improved-drive.toml"] {
        let c = overlay(name);
        let d = sdu_design::divider::divider(&c.design_inputs()).expect("divider");
        let p = c.params();
        let span = d.v_out_v - d.v_zero_v;
        // Four significant digits, as the overlay writes them.
        let rel = 1e-4;
        assert!(
            close(p.unit.pot.full_scale_v, span, rel),
            "{name}: pot.full_scale_v {} against the span {span}",
            p.unit.pot.full_scale_v
        );
        assert!(
            close(p.control.pot.zero_stroke_v, d.v_zero_v, rel),
            "{name}: control.pot.zero_stroke_v {} against {}",
            p.control.pot.zero_stroke_v,
            d.v_zero_v
        );
        assert_eq!(
            p.plant.pot.zero_stroke_v, p.control.pot.zero_stroke_v,
            "{name}: the twin's pot is the calibrated one"
        );
        let spv = d.stroke_per_volt_m_per_v(p.unit.pot.travel_m);
        assert!(
            close(p.control.pot.stroke_per_volt_m_per_v, spv, rel),
            "{name}: control.pot.stroke_per_volt_m_per_v {} against {spv}",
            p.control.pot.stroke_per_volt_m_per_v
        );
        // Both end stops inside the controller's window, in the worst case.
        assert!(d.v_zero_min_v > p.control.pot.open_below_v, "{name}");
        assert!(d.v_out_max_v < p.control.pot.short_above_v, "{name}");
    }
}
