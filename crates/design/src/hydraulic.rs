//! Hydraulic coupling: pump driven by the electric motor, hydraulic motor at the wheel
//! (thesis §5.4.1, Table 5.8, App. K).
//!
//! ## `thesis` method (eq. K.1–K.7)
//! - `q = V_m·n_m/1000` [l/min] (V_m in cc), `p = 2π·T/V_m·[(1 − e) + 1]` \[bar\],
//!   `V_p = 1000·q/n_p` \[cc\], `T_p = (p + p_loss)·V_p/(2π)`, `P_pump = T_p·ω_p`,
//!   `P_motor = T·ω_m`, `P_lost = P_pump − P_motor`; with the design point as printed
//!   (146.91 N·m, 130.67 rpm), e = 0.7, p_loss = 5 bar, 89 cc, 3000 rpm.
//! - Eq. K.4 as printed has a factor 1000 where bar·cc → N·m needs 10⁵·10⁻⁶ = 0.1;
//!   Table 5.8's 8.63 N·m follows only from the correct factor, which we use.
//!
//! ## `physical` method
//! `(1 − e) + 1 = 2 − e` is a first-order stand-in for `1/e`; the physical method divides
//! by the efficiency (`p = 2π·T/(V_m·e)`) at the physical design point.

use crate::gearbox::design_point;
use crate::inputs::DesignInputs;
use crate::report::Report;
use crate::{DesignError, Method, r2};
use core::f64::consts::PI;

/// Results in SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coupling {
    /// Flow [m³/s].
    pub flow_m3_s: f64,
    /// Working pressure \[Pa\].
    pub pressure_pa: f64,
    /// Pump displacement [m³/rev].
    pub pump_displacement_m3: f64,
    /// Pump (= electric motor) torque [N·m].
    pub pump_torque_n_m: f64,
    /// Pump input power \[W\].
    pub pump_power_w: f64,
    /// Hydraulic motor output power \[W\].
    pub motor_power_w: f64,
}

/// Size the coupling for wheel torque `t` [N·m] at `n` \[rpm\].
pub fn coupling(inp: &DesignInputs, t: f64, n: f64, method: Method) -> Coupling {
    let h = &inp.hydraulic;
    let vm = h.motor_displacement_m3;
    let flow = vm * n / 60.0;
    let ideal = 2.0 * PI * t / vm;
    let pressure = match method {
        Method::Thesis => ideal * ((1.0 - h.efficiency) + 1.0),
        Method::Physical => ideal / h.efficiency,
    };
    let vp = flow * 60.0 / h.pump_speed_rpm;
    let tp = (pressure + h.pressure_loss_pa) * vp / (2.0 * PI);
    Coupling {
        flow_m3_s: flow,
        pressure_pa: pressure,
        pump_displacement_m3: vp,
        pump_torque_n_m: tp,
        pump_power_w: tp * h.pump_speed_rpm * 2.0 * PI / 60.0,
        motor_power_w: t * n * 2.0 * PI / 60.0,
    }
}

/// The `hydraulic` report.
pub fn report(inp: &DesignInputs, method: Method) -> Result<Report, DesignError> {
    let h = &inp.hydraulic;
    inp.validate()?;
    let p = design_point(inp, method)?;
    let c = coupling(inp, p.wheel_torque_n_m, p.wheel_rpm, method);
    let mut r = Report::new(
        "hydraulic",
        method,
        "Hydraulic coupling (thesis §5.4.1, Table 5.8, App. K)",
    );
    let t = "Table 5.8";
    r.push(
        "general.flow",
        "maximum fluid flow rate",
        c.flow_m3_s * 60_000.0,
        "l/min",
        2,
        t,
    )
    .thesis(11.63);
    r.push(
        "general.pressure",
        "maximum pressure",
        c.pressure_pa / 1e5,
        "bar",
        2,
        t,
    )
    .thesis(134.83);
    r.push(
        "general.power_lost",
        "power lost in the system",
        // The thesis subtracts the printed (rounded) powers: 2710.27 − 2010.28 = 699.99.
        match method {
            Method::Thesis => r2(c.pump_power_w) - r2(c.motor_power_w),
            Method::Physical => c.pump_power_w - c.motor_power_w,
        },
        "W",
        2,
        t,
    )
    .thesis(699.99);
    r.push(
        "pump.rpm",
        "pump / electric motor speed",
        h.pump_speed_rpm,
        "rpm",
        0,
        t,
    )
    .thesis(3000.0);
    r.push(
        "pump.torque",
        "pump / electric motor torque",
        c.pump_torque_n_m,
        "N·m",
        2,
        t,
    )
    .thesis(8.63)
    .note("eq. K.4 prints ×1000; bar·cc → N·m needs ×0.1 (10⁵·10⁻⁶), which gives the printed 8.63");
    r.push("pump.power", "pump power in", c.pump_power_w, "W", 2, t)
        .thesis(2710.27);
    r.push(
        "pump.displacement",
        "pump size",
        c.pump_displacement_m3 * 1e6,
        "cc",
        2,
        t,
    )
    .thesis(3.88);
    r.push(
        "motor.rpm",
        "hydraulic motor speed",
        p.wheel_rpm,
        "rpm",
        2,
        t,
    )
    .thesis(130.67);
    r.push(
        "motor.torque",
        "hydraulic motor torque",
        p.wheel_torque_n_m,
        "N·m",
        2,
        t,
    )
    .thesis(146.91);
    r.push(
        "motor.power",
        "hydraulic motor power out",
        c.motor_power_w,
        "W",
        2,
        t,
    )
    .thesis(2010.28);
    r.push(
        "motor.displacement",
        "hydraulic motor size",
        h.motor_displacement_m3 * 1e6,
        "cc",
        2,
        t,
    )
    .thesis(89.00);
    match method {
        Method::Thesis => r.note("Eq. K.2 with the efficiency factor (1 − e) + 1, at the printed design point (146.91 N·m, 130.67 rpm)."),
        Method::Physical => r.note("Physical: p = 2π·T/(V_m·e) (dividing by the efficiency, which (1 − e) + 1 approximates to first order), at the physical design point."),
    }
    Ok(r)
}
