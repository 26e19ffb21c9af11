//! Motor requirements per gearbox ratio (thesis §5.2.1, eq. 5.1–5.3, Table 5.6) and the
//! motor–gearbox pairing (§7.2.2, Tables 7.3–7.5).
//!
//! ## `thesis` method
//! - Design point: the diagonal-accelerating torque and the wheel speed, **rounded to the
//!   printed 146.91 N·m and 130.67 rpm** (the thesis re-typed them: Table 5.6 prints
//!   5 × 130.67 = 653.35 rpm, the unrounded product is 653.37 rpm).
//! - Motor torque `T/i`, motor speed `i·n` (no gearbox efficiency).
//! - Pairing: for each motor the largest standard ratio whose required motor speed does
//!   not exceed the motor's rated speed and whose required motor torque `T/i` does not
//!   exceed its rated torque ("the gearbox whose desired motor RPM most closely matched
//!   the maximum output RPM of the given motor, while still producing a torque equal to or
//!   more than the needed gearbox input torque"); output speed `n_motor/i`, output torque
//!   `T_motor·i`, unused power `P_rated − P_required` (eq. 7.1).
//!
//! ## `physical` method
//! - Design point: the largest torque and the largest wheel speed of the physical drive
//!   states (diagonal motion at full speed needs √2·v/r), unrounded.
//! - Motor torque `T/(i·η)` with the gearbox efficiency; the pairing requires
//!   `T_motor·i·η ≥ T`; the required motor power is the wheel power over η.

use crate::drive::{self, MotionState};
use crate::inputs::DesignInputs;
use crate::report::Report;
use crate::{DesignData, DesignError, Method, r2, slug};
use core::f64::consts::PI;

/// The design point the gearbox and motor must meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignPoint {
    /// Wheel torque [N·m].
    pub wheel_torque_n_m: f64,
    /// Wheel speed \[rpm\].
    pub wheel_rpm: f64,
    /// Wheel power \[W\].
    pub wheel_power_w: f64,
}

/// The design point of `method` (see the module docs).
pub fn design_point(inp: &DesignInputs, method: Method) -> Result<DesignPoint, DesignError> {
    let d = drive::drive(inp, method)?;
    Ok(match method {
        Method::Thesis => {
            let s = d.state(MotionState::DiagonalAccelerating);
            let t = r2(s.wheel_torque_n_m);
            let n = r2(s.wheel_rpm);
            DesignPoint {
                wheel_torque_n_m: t,
                wheel_rpm: n,
                wheel_power_w: t * n * 2.0 * PI / 60.0,
            }
        }
        Method::Physical => DesignPoint {
            wheel_torque_n_m: d.worst().wheel_torque_n_m,
            wheel_rpm: d.max_rpm(),
            wheel_power_w: d.max_power_w(),
        },
    })
}

fn ratio_key(i: f64) -> String {
    if i.fract() == 0.0 {
        format!("{}", i as i64)
    } else {
        format!("{i}").replace('.', "_")
    }
}

/// Table 5.6 as printed: (ratio, motor rpm, motor torque).
const TABLE_5_6: [(f64, f64, f64); 8] = [
    (5.0, 653.35, 29.38),
    (7.0, 914.69, 20.99),
    (10.0, 1306.70, 14.69),
    (15.0, 1960.05, 9.79),
    (20.0, 2613.40, 7.35),
    (28.0, 3658.76, 5.25),
    (40.0, 5226.80, 3.67),
    (49.0, 6402.83, 3.00),
];

/// Motor speed and torque for ratio `i` at design point `p`.
pub fn motor_requirement(p: &DesignPoint, i: f64, efficiency: f64, method: Method) -> (f64, f64) {
    let eta = match method {
        Method::Thesis => 1.0,
        Method::Physical => efficiency,
    };
    (i * p.wheel_rpm, p.wheel_torque_n_m / (i * eta))
}

/// The `gearbox` report (Table 5.6, eq. 5.1–5.3).
pub fn report(
    inp: &DesignInputs,
    data: &DesignData,
    method: Method,
) -> Result<Report, DesignError> {
    inp.validate()?;
    let p = design_point(inp, method)?;
    let eta = inp.unit.drive.gearbox_efficiency;
    let mut r = Report::new(
        "gearbox",
        method,
        "Motor speed and torque per gearbox ratio (thesis §5.2.1, Table 5.6)",
    );
    r.push(
        "design.wheel_torque",
        "design wheel torque",
        p.wheel_torque_n_m,
        "N·m",
        2,
        "Table 5.5",
    )
    .thesis(146.91);
    r.push(
        "design.wheel_rpm",
        "design wheel speed",
        p.wheel_rpm,
        "rpm",
        2,
        "Table 5.5",
    )
    .thesis(130.67);
    r.push(
        "design.wheel_power",
        "wheel power P = T·ω",
        p.wheel_power_w,
        "W",
        2,
        "eq. 5.1",
    )
    .thesis(2010.28);
    let i0 = inp.unit.drive.gearbox_ratio;
    let (n0, t0) = motor_requirement(&p, i0, eta, method);
    let row = r.push(
        "configured.ratio",
        "configured gearbox ratio (drive.gearbox.ratio)",
        i0,
        "-",
        0,
        "App. R",
    );
    row.thesis(20.0);
    let row = r.push(
        "configured.motor_torque",
        "motor torque at the configured ratio",
        t0,
        "N·m",
        2,
        "eq. 5.2",
    );
    if i0 == 20.0 {
        row.thesis(7.35);
    }
    let row = r.push(
        "configured.motor_rpm",
        "motor speed at the configured ratio",
        n0,
        "rpm",
        2,
        "eq. 5.3",
    );
    if i0 == 20.0 {
        row.thesis(2613.4);
    }
    for &i in &data.motors.standard_ratios {
        let (n, t) = motor_requirement(&p, i, eta, method);
        let printed = TABLE_5_6.iter().find(|x| x.0 == i);
        let k = ratio_key(i);
        let row = r.push(
            format!("ratio_{k}.motor_rpm"),
            format!("1:{k} motor speed"),
            n,
            "rpm",
            2,
            "Table 5.6",
        );
        if let Some(x) = printed {
            row.thesis(x.1);
        }
        let row = r.push(
            format!("ratio_{k}.motor_torque"),
            format!("1:{k} motor torque"),
            t,
            "N·m",
            2,
            "Table 5.6",
        );
        if let Some(x) = printed {
            row.thesis(x.2);
        }
    }
    match method {
        Method::Thesis => {
            r.note("Thesis method: T = 146.91 N·m and n = 130.67 rpm as printed (rounded), motor torque T/i without the gearbox efficiency (eq. 5.2).");
        }
        Method::Physical => {
            r.note(format!(
                "Physical method: the largest torque and the largest wheel speed of the physical drive states; motor torque T/(i·η), η = {eta}."
            ));
        }
    }
    Ok(r)
}

/// Table 7.5 as printed: (slug, ratio, output rpm, output torque, unused power).
const TABLE_7_5: [(&str, f64, f64, f64, f64); 5] = [
    ("eth_2_4_4_5_23_04", 15.0, 153.33, 149.40, 390.0),
    ("ret_30", 15.0, 166.67, 570.0, 7990.0),
    ("hpm3000b", 20.0, 150.0, 200.0, 990.0),
    ("zd2973a", 15.0, 173.33, 165.0, 990.0),
    ("dc48_3_28", 20.0, 140.0, 204.0, 990.0),
];

/// The pairing of one motor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pairing {
    /// Chosen ratio, or `None` when no standard ratio works.
    pub ratio: Option<f64>,
    /// Gearbox output speed \[rpm\].
    pub output_rpm: f64,
    /// Gearbox output torque [N·m].
    pub output_torque_n_m: f64,
    /// Rated power minus required power \[W\].
    pub unused_power_w: f64,
}

/// Pair one motor (rated `speed_rpm`, `torque_n_m`, `power_w`) with a standard ratio.
pub fn pair(
    ratios: &[f64],
    p: &DesignPoint,
    speed_rpm: f64,
    torque_n_m: f64,
    power_w: f64,
    efficiency: f64,
    method: Method,
) -> Pairing {
    let eta = match method {
        Method::Thesis => 1.0,
        Method::Physical => efficiency,
    };
    let mut best: Option<f64> = None;
    for &i in ratios {
        let (n_req, t_req) = motor_requirement(p, i, efficiency, method);
        if n_req <= speed_rpm && torque_n_m >= t_req && best.is_none_or(|b| i > b) {
            best = Some(i);
        }
    }
    let required_power = p.wheel_power_w / eta;
    match best {
        Some(i) => Pairing {
            ratio: Some(i),
            output_rpm: speed_rpm / i,
            output_torque_n_m: torque_n_m * i * eta,
            unused_power_w: power_w - required_power,
        },
        None => Pairing {
            ratio: None,
            output_rpm: 0.0,
            output_torque_n_m: 0.0,
            unused_power_w: power_w - required_power,
        },
    }
}

/// The `pairing` report (Tables 7.3–7.5).
pub fn pairing_report(
    inp: &DesignInputs,
    data: &DesignData,
    method: Method,
) -> Result<Report, DesignError> {
    inp.validate()?;
    let p = design_point(inp, method)?;
    let eta = inp.unit.drive.gearbox_efficiency;
    let mut r = Report::new(
        "pairing",
        method,
        "Motor–gearbox pairing (thesis §7.2.2, Tables 7.3–7.5)",
    );
    r.push(
        "required.wheel_rpm",
        "required wheel speed",
        p.wheel_rpm,
        "rpm",
        2,
        "Table 7.3",
    )
    .thesis(130.67);
    r.push(
        "required.wheel_torque",
        "required wheel torque",
        p.wheel_torque_n_m,
        "N·m",
        2,
        "Table 7.3",
    )
    .thesis(146.91);
    let required_power = match method {
        Method::Thesis => p.wheel_power_w,
        Method::Physical => p.wheel_power_w / eta,
    };
    r.push(
        "required.motor_power",
        "required motor power",
        required_power,
        "W",
        2,
        "Table 7.3",
    )
    .thesis(2010.27)
    .note("Table 7.3 prints 2010.27, eq. 5.1 prints 2010.28 for the same 146.91 N·m · 130.67 rpm (= 2010.2775 W)");
    for m in &data.motors.motors {
        let s = slug(&m.designation);
        let pr = pair(
            &data.motors.standard_ratios,
            &p,
            m.speed_rpm,
            m.torque_n_m,
            m.power_w,
            eta,
            method,
        );
        let printed = TABLE_7_5.iter().find(|x| x.0 == s);
        let name = &m.designation;
        match pr.ratio {
            Some(i) => {
                let row = r.push(
                    format!("{s}.ratio"),
                    format!("{name}: best gear ratio 1:i"),
                    i,
                    "-",
                    0,
                    "Table 7.5",
                );
                if let Some(x) = printed {
                    row.thesis(x.1);
                }
            }
            None => {
                r.push(
                    format!("{s}.ratio"),
                    format!("{name}: best gear ratio 1:i"),
                    "none",
                    "",
                    0,
                    "Table 7.5",
                )
                .note("no standard ratio meets both the speed and the torque");
            }
        }
        let row = r.push(
            format!("{s}.output_rpm"),
            format!("{name}: gearbox output speed"),
            pr.output_rpm,
            "rpm",
            2,
            "Table 7.5",
        );
        if let Some(x) = printed {
            row.thesis(x.2);
        }
        let row = r.push(
            format!("{s}.output_torque"),
            format!("{name}: gearbox output torque"),
            pr.output_torque_n_m,
            "N·m",
            2,
            "Table 7.5",
        );
        if let Some(x) = printed {
            row.thesis(x.3);
        }
        let row = r.push(
            format!("{s}.unused_power"),
            format!("{name}: unused power P_rated − P_required"),
            pr.unused_power_w,
            "W",
            2,
            "eq. 7.1",
        );
        if let Some(x) = printed {
            row.thesis(x.4).note("the thesis prints ≈, to 10 W");
        }
    }
    match method {
        Method::Thesis => r.note("Thesis rule: the largest standard ratio whose required motor speed i·n stays within the motor's rated speed and whose required motor torque T/i stays within its rated torque; no gearbox efficiency."),
        Method::Physical => r.note(format!("Physical: the same rule at the physical design point, with the gearbox efficiency η = {eta} in the torque (T_motor·i·η ≥ T) and in the required motor power.")),
    }
    Ok(r)
}
