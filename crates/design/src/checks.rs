//! Rating checks the thesis did not make: each chosen component's rating against the
//! demand of the chosen method, PASS / FAIL / NOT CHECKABLE with the margin
//! `capacity/demand − 1`.
//!
//! Every check states its demand's case (the motion state and the wheel or bearing it
//! comes from), the demand's basis (continuous, short-time with its duration, peak,
//! static), the capacity's basis (rated, rated at an operating point, selection point,
//! test point, limit, derived) and its source. A check compares like with like or says it
//! cannot (`NOT CHECKABLE`, naming the missing datum) — it never passes or fails by
//! accident:
//!
//! - **Governing cases are searched**, not assumed: every case of the drive model
//!   (forward, lateral, diagonal, rotation; constant and accelerating), every wheel, for
//!   bearings every load component and sign ([`governing`]).
//! - **Speed-dependent ratings** hold where the datasheet quotes them: the gearbox's
//!   (App. R) are quoted at 3000 rpm input. Below that speed they are taken as they are
//!   (worm-gear torque ratings fall with speed, so the 3000 rpm figure is the lower one;
//!   assumed); above it a check is not checkable.
//! - **Continuous ratings against continuous demands**: the gearbox's thermal power and
//!   the controller's rated current against the duty cycle's mean power and RMS current
//!   ([`crate::duty`]). A short-time demand within a continuous rating passes (the rating
//!   is conservative for it); above it the check is not checkable without a short-time
//!   rating.
//! - The 1.1 kW the gearbox was selected for is a selection point, not a rating; the motor's
//!   stall torque is not in its data (App. Q's lowest tested speed is 2135 rpm). Both are
//!   reported as not checkable. A check of the pot's travel against the strut's stroke
//!   would pass by construction (the stroke is the pot's travel, `pot.travel_m`), and so
//!   would the nominal pot voltage against the PLC's range (the divider is sized to it):
//!   neither is a check; the pot's tolerances are.

use crate::bearings::{self, BearingResult, static_equivalent};
use crate::data::MotorTable;
use crate::divider::{Divider, divider};
use crate::drive::{self, DriveResult, StateResult, WHEELS, WheelLoad};
use crate::duty::Duty;
use crate::gearbox::{DesignPoint, design_point};
use crate::report::{CapacityBasis, Check, DemandBasis, Report, SourceKind};
use crate::stepper::StepperDemand;
use crate::{DesignData, DesignError, DesignInputs, External, Method, duty, stepper};
use core::f64::consts::PI;
use sdu_model::strut::OleoAreas;

/// The governing one of `items` for `margin` (capacity/demand, smallest first): the first
/// with the smallest finite margin, else the first whose margin is not finite.
pub fn governing<T: Copy>(
    items: impl IntoIterator<Item = T>,
    margin: impl Fn(&T) -> f64,
) -> Option<T> {
    let mut best: Option<(T, f64)> = None;
    for it in items {
        let m = margin(&it);
        let m = if m.is_nan() { f64::NEG_INFINITY } else { m };
        if best.is_none_or(|(_, b)| m < b) {
            best = Some((it, m));
        }
    }
    best.map(|(t, _)| t)
}

/// One wheel in one drive case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelCase {
    /// The case.
    pub case: StateResult,
    /// The wheel (FL, FR, RL, RR = 0..4).
    pub wheel: usize,
}

impl WheelCase {
    /// The wheel's loads.
    pub fn load(&self) -> WheelLoad {
        self.case.wheels[self.wheel]
    }
    /// `diagonal_accelerating (FR)`.
    pub fn name(&self) -> String {
        format!(
            "{} ({})",
            bearings::case_key(&self.case),
            WHEELS[self.wheel].to_uppercase()
        )
    }
    /// How long the case lasts.
    pub fn basis(&self) -> DemandBasis {
        self.case
            .duration_s
            .map_or(DemandBasis::Continuous, DemandBasis::ShortTime)
    }
}

/// Every wheel of every case of `d`.
pub fn wheel_cases(d: &DriveResult) -> impl Iterator<Item = WheelCase> + '_ {
    d.cases
        .iter()
        .flat_map(|c| (0..4).map(|wheel| WheelCase { case: *c, wheel }))
}

/// The `checks` report: the demand rows, then every check of [`CHECKS`] that applies, in
/// that order.
pub fn report(
    inp: &DesignInputs,
    data: &DesignData,
    method: Method,
    ext: &External,
) -> Result<Report, DesignError> {
    let d = Demands::of(inp, data, method, ext)?;
    let mut r = Report::new(
        "checks",
        method,
        "Component ratings against the demands (the checks the thesis missed)",
    );
    demand_rows(&d, &mut r);
    for (key, check) in CHECKS {
        if let Some(c) = check(&d) {
            debug_assert_eq!(c.key, *key, "a check's key is its entry's");
            r.checks.push(c);
        }
    }
    r.note(match method {
        Method::Thesis => "Demands of the thesis method (Table 5.5 as printed: 146.91 N·m at 130.67 rpm); the ratings are the datasheets'. Power and current demands include the gearbox efficiency.",
        Method::Physical => "Demands of the physical method (largest physical wheel torque and speed); the ratings are the datasheets'.",
    });
    r.note("Bearing ratings: SKF YAR 204-2F (FY 20 TF) C = 12.7 kN, C0 = 6.55 kN; YAR 205-2F (FY 25 TF) C = 14 kN, C0 = 7.8 kN (SKF product data; configuration keys bearings.*). Axial limits per SKF: Fa ≤ 0.25·C0, grub-screw locking ≈ 0.2·C.");
    Ok(r)
}

/// One rating check: the check of the demands, or `None` where it does not apply (a
/// physical-method check under the thesis method, a case the drive model does not have).
pub type CheckFn = fn(&Demands) -> Option<Check>;

/// Every rating check, in report order, with its key. A new check is a function and a line.
pub const CHECKS: &[(&str, CheckFn)] = &[
    ("gearbox.output_torque", gearbox_output_torque),
    (
        "gearbox.output_torque_service_factor",
        gearbox_output_torque_service_factor,
    ),
    ("gearbox.rating_speed", gearbox_rating_speed),
    ("gearbox.motor_peak_torque", gearbox_motor_peak_torque),
    ("gearbox.motor_stall_torque", gearbox_motor_stall_torque),
    ("gearbox.input_power", gearbox_input_power),
    ("gearbox.thermal_power", gearbox_thermal_power),
    ("motor.torque_at_speed", motor_torque_at_speed),
    ("motor.speed", motor_speed),
    ("controller.peak_current", controller_peak_current),
    ("controller.current", controller_current),
    ("bearings.a.static", bearings_a_static),
    ("bearings.b.static", bearings_b_static),
    ("bearings.b.axial", bearings_b_axial),
    ("bearings.b.axial_locking", bearings_b_axial_locking),
    ("valve.strut_pressure", valve_strut_pressure),
    ("valve.reservoir_pressure", valve_reservoir_pressure),
    ("stepper.holding_torque", stepper_holding_torque),
    ("stepper.pull_out_at_max_rate", stepper_pull_out_at_max_rate),
    ("pot.plc_range_worst_case", pot_plc_range_worst_case),
    (
        "pot.short_threshold_worst_case",
        pot_short_threshold_worst_case,
    ),
    (
        "pot.open_threshold_worst_case",
        pot_open_threshold_worst_case,
    ),
    ("pot.dissipation", pot_dissipation),
    ("drive.slip", drive_slip),
];

/// What the checks compare with the ratings: the inputs and the calculations' results,
/// computed once (in the order whose first error [`report`] returns).
pub struct Demands<'a> {
    inp: &'a DesignInputs,
    data: &'a DesignData,
    method: Method,
    ext: &'a External,
    p: DesignPoint,
    dr: DriveResult,
    /// The wheel and case with the largest output torque.
    torque_case: WheelCase,
    du: Duty,
    b: BearingResult,
    sd: StepperDemand,
    dv: Divider,
}

impl<'a> Demands<'a> {
    /// The demands of `method` for the unit of `inp`.
    pub fn of(
        inp: &'a DesignInputs,
        data: &'a DesignData,
        method: Method,
        ext: &'a External,
    ) -> Result<Self, DesignError> {
        inp.validate()?;
        let p = design_point(inp, method)?;
        let dr = drive::drive(inp, method)?;
        // Gearbox: the output torque of the case with the largest one.
        let torque_case =
            governing(wheel_cases(&dr), |w| -w.load().torque_n_m).ok_or(DesignError::Invalid {
                key: "design.drive".into(),
                value: f64::NAN,
                allowed: "at least one drive case",
            })?;
        let du = duty::duty(inp, &dr, &data.motor_table);
        let b = bearings::bearings(inp, method)?;
        let sd = stepper::demand(inp, method, ext)?;
        let dv = divider(inp)?;
        Ok(Self {
            inp,
            data,
            method,
            ext,
            p,
            dr,
            torque_case,
            du,
            b,
            sd,
            dv,
        })
    }

    fn tbl(&self) -> &MotorTable {
        &self.data.motor_table
    }

    fn motor(&self) -> &str {
        self.tbl().designation.as_str()
    }

    /// The gear ratio.
    fn i(&self) -> f64 {
        self.inp.unit.drive.gearbox_ratio
    }

    /// The input speed the gearbox's ratings are quoted at \[rpm\].
    fn rating_rpm(&self) -> f64 {
        self.inp.gearbox.input_speed_rpm
    }

    /// Whether `rpm` is above the rating speed (beyond rounding: a case sized to run at the
    /// rating speed, `design.drive.diagonal_at_wheel_speed_limit`, is at it).
    fn beyond_rating(&self, rpm: f64) -> bool {
        rpm > self.rating_rpm() * (1.0 + 1e-9)
    }

    /// The highest motor speed of any wheel in any case \[rpm\].
    fn max_motor_rpm(&self) -> f64 {
        self.dr
            .cases
            .iter()
            .flat_map(|c| c.wheels.iter().map(|w| w.wheel_rpm))
            .fold(0.0, f64::max)
            * self.i()
    }

    /// Why a gearbox check at `rpm` input is not checkable.
    fn above(&self, rpm: f64) -> String {
        let rating_rpm = self.rating_rpm();
        format!(
            "the datasheet quotes the gearbox's ratings at {rating_rpm:.0} rpm input; this case runs it at {rpm:.0} rpm, where its rating is not given"
        )
    }

    /// A wheel case's motor supply current \[A\], if the motor table reaches its torque.
    fn supply_current(&self, w: &WheelCase) -> Option<f64> {
        let l = w.load();
        duty::supply_current_a(
            self.tbl(),
            l.motor_torque_n_m,
            l.wheel_rpm * self.i(),
            self.inp.unit.drive.motor_voltage_v,
        )
    }
}

/// The gearbox's ratings hold at the rating speed of App. R.
const RATED_AT: CapacityBasis = CapacityBasis::RatedAt("3000 rpm input (App. R)");

/// The rows of the demands the checks use, in report order.
fn demand_rows(d: &Demands, r: &mut Report) {
    let p = &d.p;
    let (i, eta) = (d.i(), d.inp.unit.drive.gearbox_efficiency);
    r.push(
        "demand.wheel_torque",
        "design wheel torque",
        p.wheel_torque_n_m,
        "N·m",
        2,
        "Table 5.5",
    );
    r.push(
        "demand.wheel_rpm",
        "design wheel speed",
        p.wheel_rpm,
        "rpm",
        2,
        "Table 5.5",
    );
    r.push(
        "demand.wheel_power",
        "design wheel power",
        p.wheel_power_w,
        "W",
        2,
        "eq. 5.1",
    );
    r.push(
        "demand.motor_rpm",
        "motor speed i·n",
        i * p.wheel_rpm,
        "rpm",
        1,
        "eq. 5.3",
    );
    r.push(
        "demand.motor_torque",
        "motor torque T/(i·η)",
        p.wheel_torque_n_m / (i * eta),
        "N·m",
        3,
        "eq. 5.2",
    );
    r.push(
        "demand.duty_cycle",
        "duty cycle (forward, lateral, diagonal, rotation, standstill)",
        d.du.cycle_s,
        "s",
        1,
        "design.duty",
    );
    r.push(
        "demand.duty_mean_input_power",
        "mean gearbox input power over the duty cycle (most loaded wheel)",
        d.du.mean_input_power_w,
        "W",
        1,
        "design.duty",
    );
    if let Some(oil) = d.ext.strut_peak_oil_pressure_gauge_pa {
        r.push(
            "demand.strut_peak_oil_pressure",
            "strut peak oil pressure (bump simulation)",
            oil / 1e5,
            "bar",
            2,
            "§4.6.3",
        );
    }
    // The nominal divider is sized to put the full stroke at the top of the PLC's range
    // (R1 from eq. 7.3): compared with it, it would pass by construction. A row, not a
    // check; the tolerances are what can fail.
    r.push(
        "demand.pot_full_stroke_nominal",
        "pot full-stroke voltage, nominal (the divider is sized to the PLC's range)",
        d.dv.v_out_v,
        "V",
        3,
        "eq. 7.3",
    );
}

/// A gearbox output-torque check against `capacity`, in the case with the largest torque.
fn gearbox_torque(d: &Demands, key: &str, label: &str, capacity: f64, note: Option<&str>) -> Check {
    let w = d.torque_case;
    let tw = w.load();
    let t_rpm = tw.wheel_rpm.max(w.case.wheel_rpm) * d.i();
    let mut c = Check::new(
        key,
        label,
        tw.torque_n_m,
        capacity,
        "N·m",
        2,
        "App. R, App. I",
    )
    .on(w.name(), w.basis(), RATED_AT);
    if let Some(n) = note {
        c = c.with_note(n);
    }
    if d.beyond_rating(t_rpm) {
        c = c.not_checkable(d.above(t_rpm));
    }
    c
}

fn gearbox_output_torque(d: &Demands) -> Option<Check> {
    Some(gearbox_torque(
        d,
        "gearbox.output_torque",
        "gearbox rated output torque ≥ wheel shaft torque",
        d.inp.gearbox.rated_output_torque_n_m,
        None,
    ))
}

fn gearbox_output_torque_service_factor(d: &Demands) -> Option<Check> {
    let gb = &d.inp.gearbox;
    Some(gearbox_torque(
        d,
        "gearbox.output_torque_service_factor",
        "rated output torque × service factor ≥ wheel shaft torque",
        gb.rated_output_torque_n_m * gb.service_factor,
        Some(
            "the most the datasheet allows, if 61.53 N·m is the application torque at fs = 1.8 (open: 1.1 kW at 0.82 gives 57.4 N·m at 150 rpm)",
        ),
    ))
}

fn gearbox_rating_speed(d: &Demands) -> Option<Check> {
    let (max_rpm, rating_rpm) = (d.max_motor_rpm(), d.rating_rpm());
    let mut c = Check::new(
        "gearbox.rating_speed",
        "the gearbox's ratings hold at the highest motor speed (quoted at the rating speed)",
        max_rpm,
        rating_rpm,
        "rpm",
        0,
        "App. R",
    )
    .on("the fastest case", DemandBasis::Peak, RATED_AT);
    if d.beyond_rating(max_rpm) {
        c = c.not_checkable(format!(
            "the gearbox's ratings at {max_rpm:.0} rpm input (App. R quotes them at {rating_rpm:.0} rpm)"
        ));
    }
    Some(c)
}

fn gearbox_motor_peak_torque(d: &Demands) -> Option<Check> {
    let (gb, motor) = (&d.inp.gearbox, d.motor());
    let (table_t, table_n) = d.tbl().peak_torque_point();
    let limit_t = d.inp.unit.drive.controller_torque_limit_n_m;
    if limit_t < table_t {
        // The controller's current limit holds the motor below its highest tested torque:
        // that limit is the most the motor gives, at any speed (the rating speed's case).
        let mut c = Check::new(
            "gearbox.motor_peak_torque",
            format!("gearbox rated output torque ≥ {motor} torque at the VEC200 current limit × i × η"),
            limit_t * d.i() * d.inp.unit.drive.gearbox_efficiency,
            gb.rated_output_torque_n_m,
            "N·m",
            2,
            "drive.controller.torque_limit_n_m, App. R",
        )
        .on(
            format!("{motor} at the current limit, {limit_t} N·m"),
            DemandBasis::Peak,
            RATED_AT,
        )
        .with_note("the VEC200's current limit (drive.controller.torque_limit_n_m) caps the motor torque below its highest tested one");
        if d.beyond_rating(d.max_motor_rpm()) {
            c = c.not_checkable(d.above(d.max_motor_rpm()));
        }
        return Some(c);
    }
    let (peak_t, peak_n) = (table_t, table_n);
    let mut c = Check::new(
        "gearbox.motor_peak_torque",
        format!("gearbox rated output torque ≥ {motor} highest tested torque × i × η"),
        peak_t * d.i() * d.inp.unit.drive.gearbox_efficiency,
        gb.rated_output_torque_n_m,
        "N·m",
        2,
        "App. Q (Table Q.2), App. R",
    )
    .on(
        format!("{motor} full throttle, {peak_t} N·m at {peak_n:.0} rpm"),
        DemandBasis::Peak,
        RATED_AT,
    )
    .with_note("the motor running at full throttle against a load that holds it there; needs a controller current limit");
    if d.beyond_rating(peak_n) {
        c = c.not_checkable(d.above(peak_n));
    }
    Some(c)
}

fn gearbox_motor_stall_torque(d: &Demands) -> Option<Check> {
    let motor = d.motor();
    Some(
        Check::new(
            "gearbox.motor_stall_torque",
            format!("gearbox rated output torque ≥ {motor} stall torque × i × η (a blocked wheel)"),
            f64::NAN,
            d.inp.gearbox.rated_output_torque_n_m,
            "N·m",
            2,
            "App. Q, App. R",
        )
        .on("a blocked wheel at full throttle", DemandBasis::Peak, RATED_AT)
        .not_checkable(format!(
            "the motor's stall torque (App. Q's lowest tested speed is {:.0} rpm) and the gearbox's starting efficiency",
            d.tbl().speed_range().0
        )),
    )
}

fn gearbox_input_power(d: &Demands) -> Option<Check> {
    let i = d.i();
    let power_case = governing(wheel_cases(&d.dr), |w| {
        -(w.load().motor_torque_n_m * w.load().wheel_rpm * i * 2.0 * PI / 60.0)
    });
    let (pw, pname, pbasis) = power_case.map_or((0.0, String::new(), DemandBasis::Peak), |w| {
        let l = w.load();
        (
            l.motor_torque_n_m * l.wheel_rpm * i * 2.0 * PI / 60.0,
            w.name(),
            w.basis(),
        )
    });
    Some(
        Check::new(
            "gearbox.input_power",
            "gearbox input power rating ≥ motor shaft power",
            pw,
            d.inp.gearbox.requested_power_w,
            "W",
            1,
            "App. R Table R.1",
        )
        .on(pname, pbasis, CapacityBasis::SelectionPoint)
        .not_checkable(
            "a rated input power: App. R's 1.1 kW is the power the gearbox was selected for (\"requested power\"), not a rating",
        ),
    )
}

fn gearbox_thermal_power(d: &Demands) -> Option<Check> {
    let du = &d.du;
    let mut c = Check::new(
        "gearbox.thermal_power",
        "gearbox thermal power ≥ mean input power over the duty cycle",
        du.mean_input_power_w,
        d.inp.gearbox.thermal_power_w,
        "W",
        1,
        "App. R Table R.1, design.duty",
    )
    .on(
        format!(
            "duty cycle of {:.0} s ({})",
            du.cycle_s,
            WHEELS[du.power_wheel].to_uppercase()
        ),
        DemandBasis::Continuous,
        RATED_AT,
    );
    if d.beyond_rating(du.max_motor_rpm) {
        c = c.not_checkable(d.above(du.max_motor_rpm));
    }
    Some(c)
}

/// Motor: torque available at each case's speed against the motor torque it needs.
fn motor_torque_at_speed(d: &Demands) -> Option<Check> {
    let (tbl, i, motor) = (d.tbl(), d.i(), d.motor());
    let (lo, hi) = tbl.speed_range();
    // The VEC200's current limit caps what full throttle gives (drive.controller.torque_limit_n_m).
    let limit = d.inp.unit.drive.controller_torque_limit_n_m;
    let avail = |w: &WheelCase| {
        let l = w.load();
        if l.motor_torque_n_m <= 0.0 {
            return f64::INFINITY;
        }
        tbl.torque_at_speed_or_slower(l.wheel_rpm * i)
            .map_or(f64::NAN, |t| t.min(limit) / l.motor_torque_n_m)
    };
    let w = governing(wheel_cases(&d.dr), avail)?;
    let l = w.load();
    let n = l.wheel_rpm * i;
    let available = tbl.torque_at_speed_or_slower(n).map(|t| t.min(limit));
    let mut c = Check::new(
        "motor.torque_at_speed",
        format!("{motor} full-throttle torque at the case's speed ≥ motor torque"),
        l.motor_torque_n_m,
        available.unwrap_or(f64::NAN),
        "N·m",
        3,
        "App. Q (Tables Q.1/Q.2)",
    )
    .on(w.name(), w.basis(), CapacityBasis::TestPoint);
    if available.is_none() {
        c = c.with_note(format!(
            "{n:.0} rpm is above the tested {lo:.0}–{hi:.0} rpm"
        ));
    } else if n < lo {
        c = c.with_note(format!(
            "{n:.0} rpm is below the tested {lo:.0}–{hi:.0} rpm: the {lo:.0} rpm point's torque (assumed: no less as the motor slows under its current limit)"
        ));
    }
    Some(c)
}

fn motor_speed(d: &Demands) -> Option<Check> {
    let motor = d.motor();
    Some(
        Check::new(
            "motor.speed",
            format!("{motor} highest tested speed (full throttle, lightest load) ≥ motor speed"),
            d.max_motor_rpm(),
            d.tbl().speed_range().1,
            "rpm",
            0,
            "App. Q",
        )
        .on(
            "the fastest case",
            DemandBasis::Peak,
            CapacityBasis::TestPoint,
        ),
    )
}

fn controller_peak_current(d: &Demands) -> Option<Check> {
    let rated_a = d.inp.motor.controller_rated_current_a;
    let missing_current = "a short-time supply-current rating of the VEC200 (Table Q.3 gives the rated 70 A and a 200 A maximum phase current)";
    let w = governing(wheel_cases(&d.dr), |w| {
        d.supply_current(w).map_or(f64::NAN, |a| rated_a / a)
    })?;
    let a = d.supply_current(&w);
    let mut c = Check::new(
        "controller.peak_current",
        "VEC200 rated current ≥ motor supply current in the governing case, at its speed",
        a.unwrap_or(f64::NAN),
        rated_a,
        "A",
        1,
        "App. Q (Tables Q.1–Q.3)",
    )
    .on(w.name(), w.basis(), CapacityBasis::Rated)
    .against_continuous_rating(missing_current);
    if a.is_none() {
        c = c.with_note("the motor torque is above the motor table");
    }
    Some(c)
}

fn controller_current(d: &Demands) -> Option<Check> {
    let du = &d.du;
    let mut c = Check::new(
        "controller.current",
        "VEC200 rated current ≥ RMS motor supply current over the duty cycle",
        du.rms_current_a.unwrap_or(f64::NAN),
        d.inp.motor.controller_rated_current_a,
        "A",
        1,
        "App. Q (Tables Q.1–Q.3), design.duty",
    )
    .on(
        format!(
            "duty cycle of {:.0} s ({})",
            du.cycle_s,
            WHEELS[du.current_wheel].to_uppercase()
        ),
        DemandBasis::Continuous,
        CapacityBasis::Rated,
    );
    if du.rms_current_a.is_none() {
        c = c.with_note("a motor torque of the duty cycle is above the motor table");
    }
    Some(c)
}

/// A bearing check's case: `forward_accelerating (FL)`.
fn bearing_case(g: &bearings::Governing) -> String {
    format!("{} ({})", g.case, g.wheel.to_uppercase())
}

/// A bearing load's basis: short-time while accelerating, else a peak.
fn bearing_basis(d: &Demands, case: &str) -> DemandBasis {
    if case.contains("accelerating") {
        DemandBasis::ShortTime(d.inp.unit.vehicle.accel_time_s)
    } else {
        DemandBasis::Peak
    }
}

fn bearings_a_static(d: &Demands) -> Option<Check> {
    let (b, bi) = (&d.b, &d.inp.bearings);
    Some(
        Check::new(
            "bearings.a.static",
            "FY 20 TF (A): C0/s0 ≥ static equivalent load",
            b.a.p0_n,
            bi.radial.static_rating_n / bi.static_safety_factor_min,
            "N",
            1,
            "Table 7.2, SKF",
        )
        .on(
            bearing_case(&b.a),
            bearing_basis(d, b.a.case),
            CapacityBasis::Rated,
        ),
    )
}

fn bearings_b_static(d: &Demands) -> Option<Check> {
    let (b, bi) = (&d.b, &d.inp.bearings);
    Some(
        Check::new(
            "bearings.b.static",
            "FY 25 TF (B): C0/s0 ≥ static equivalent load",
            static_equivalent(b.b.radial_n, b.b.axial_n),
            bi.thrust.static_rating_n / bi.static_safety_factor_min,
            "N",
            1,
            "Table 7.2, SKF",
        )
        .on(
            bearing_case(&b.b),
            bearing_basis(d, b.b.case),
            CapacityBasis::Rated,
        ),
    )
}

fn bearings_b_axial(d: &Demands) -> Option<Check> {
    let (b, bi) = (&d.b, &d.inp.bearings);
    Some(
        Check::new(
            "bearings.b.axial",
            "FY 25 TF (B): 0.25·C0 ≥ largest axial load",
            b.b_axial.axial_n,
            0.25 * bi.thrust.static_rating_n,
            "N",
            1,
            "SKF",
        )
        .on(
            bearing_case(&b.b_axial),
            bearing_basis(d, b.b_axial.case),
            CapacityBasis::Derived("SKF's Fa ≤ 0.25·C0 for Y-bearings"),
        ),
    )
}

fn bearings_b_axial_locking(d: &Demands) -> Option<Check> {
    let (b, bi) = (&d.b, &d.inp.bearings);
    Some(
        Check::new(
            "bearings.b.axial_locking",
            "FY 25 TF (B): grub-screw locking ≈ 0.2·C ≥ largest axial load",
            b.b_axial.axial_n,
            0.2 * bi.thrust.dynamic_rating_n,
            "N",
            1,
            "SKF",
        )
        .on(
            bearing_case(&b.b_axial),
            bearing_basis(d, b.b_axial.case),
            CapacityBasis::Derived("SKF's ≈ 0.2·C for grub-screw locking"),
        ),
    )
}

fn valve_strut_pressure(d: &Demands) -> Option<Check> {
    let inp = d.inp;
    // The load on the outer bore (SPEC §2.4), the twin's areas.
    let static_gauge = OleoAreas::of(&inp.unit.oleo)
        .static_gauge_pa(inp.unit.sprung_mass_kg * inp.unit.gravity_m_s2);
    let (peak, note, case, basis) = match d.method {
        Method::Thesis => (
            inp.checks.thesis_peak_pressure_gauge_pa,
            "the thesis's expected maximum dynamic pressure (§7.2.3)".to_string(),
            "the thesis's expected bump",
            DemandBasis::Peak,
        ),
        Method::Physical => match d.ext.strut_peak_gas_pressure_gauge_pa {
            Some(pk) => (
                pk,
                "peak gas pressure of the physical bump simulation (2-DOF)".to_string(),
                "the thesis bump at 1.3 m/s, 2-DOF",
                DemandBasis::Peak,
            ),
            None => (
                static_gauge,
                "no simulation given: static pressure m·g/A_outer only".to_string(),
                "at rest under the sprung mass",
                DemandBasis::Static,
            ),
        },
    };
    Some(
        Check::new(
            "valve.strut_pressure",
            "valve medium pressure rating ≥ strut peak gas pressure",
            peak / 1e5,
            inp.unit.pneumatics.valve_max_pressure_gauge_pa / 1e5,
            "bar",
            2,
            "App. T, §7.2.3",
        )
        .on(case, basis, CapacityBasis::Rated)
        .with_note(note),
    )
}

fn valve_reservoir_pressure(d: &Demands) -> Option<Check> {
    let pn = &d.inp.unit.pneumatics;
    Some(
        Check::new(
            "valve.reservoir_pressure",
            "fill-valve medium pressure rating ≥ reservoir pressure",
            pn.reservoir_pressure_gauge_pa / 1e5,
            pn.valve_max_pressure_gauge_pa / 1e5,
            "bar",
            2,
            "App. T",
        )
        .on(
            "the regulated reservoir",
            DemandBasis::Continuous,
            CapacityBasis::Rated,
        ),
    )
}

fn stepper_holding_torque(d: &Demands) -> Option<Check> {
    Some(
        Check::new(
            "stepper.holding_torque",
            "SS2421 holding torque ≥ App. M torque demand",
            d.sd.torque_n_m,
            d.inp.unit.plunger.holding_torque_n_m,
            "N·m",
            4,
            "App. M, App. N",
        )
        .on(
            "the plunger against the orifice flow (App. M)",
            DemandBasis::Peak,
            CapacityBasis::Rated,
        ),
    )
}

fn stepper_pull_out_at_max_rate(d: &Demands) -> Option<Check> {
    if d.method != Method::Physical {
        return None;
    }
    let pl = &d.inp.unit.plunger;
    Some(
        Check::new(
            "stepper.pull_out_at_max_rate",
            "pull-out torque at the pulse-rate limit ≥ torque demand",
            d.sd.torque_n_m,
            pl.pull_out_torque_n_m(pl.max_rate_steps_per_s),
            "N·m",
            4,
            "App. N",
        )
        .on(
            "the plunger against the orifice flow, at the pulse-rate limit",
            DemandBasis::Peak,
            CapacityBasis::Derived("linear pull-out model (assumed)"),
        ),
    )
}

fn pot_plc_range_worst_case(d: &Demands) -> Option<Check> {
    Some(
        Check::new(
            "pot.plc_range_worst_case",
            "PLC input range ≥ pot full-stroke voltage (supply, resistor, pot tolerances)",
            d.dv.v_out_max_v,
            d.inp.divider.plc_input_max_v,
            "V",
            3,
            "eq. 7.3, App. S",
        )
        .on(
            "the pot at full stroke",
            DemandBasis::Static,
            CapacityBasis::Limit,
        )
        .with_note(if d.inp.divider.size_for_worst_case {
            "R_1 sized for the worst case (design.divider.size_for_worst_case)"
        } else {
            "the nominal design sits exactly at the top of the range"
        }),
    )
}

/// The pot at its end stop must not read as a short: above `control.pot.short_above_v`
/// for the debounce window the controller faults the unit (SPEC §4.5).
fn pot_short_threshold_worst_case(d: &Demands) -> Option<Check> {
    Some(
        Check::new(
            "pot.short_threshold_worst_case",
            "controller short threshold ≥ pot full-stroke voltage (supply, resistor, pot tolerances)",
            d.dv.v_out_max_v,
            d.inp.divider.controller_short_above_v,
            "V",
            3,
            "SPEC §4.5 (control.pot.short_above_v), eq. 7.3",
        )
        .set_by(SourceKind::Specification)
        .on(
            "the pot at full stroke (the compression end stop)",
            DemandBasis::Static,
            CapacityBasis::Limit,
        ),
    )
}

/// The pot at full extension must not read as a broken wire: below
/// `control.pot.open_below_v` the controller faults the unit (SPEC §4.5). The demand is the
/// threshold, the capacity the lowest reading the divider can give there.
fn pot_open_threshold_worst_case(d: &Demands) -> Option<Check> {
    Some(
        Check::new(
            "pot.open_threshold_worst_case",
            "pot zero-stroke voltage (supply, resistor, pot tolerances) ≥ controller open threshold",
            d.inp.divider.controller_open_below_v,
            d.dv.v_zero_min_v,
            "V",
            3,
            "SPEC §4.5 (control.pot.open_below_v), eq. 7.3",
        )
        .set_by(SourceKind::Specification)
        .on(
            "the pot at zero stroke (the rebound end stop)",
            DemandBasis::Static,
            CapacityBasis::Limit,
        )
        .with_note(if d.inp.divider.live_zero {
            "R_2 below the pot lifts the zero (design.divider.live_zero)"
        } else {
            "the pot's foot at 0 V: a fully extended strut reads as a broken wire"
        }),
    )
}

fn pot_dissipation(d: &Demands) -> Option<Check> {
    Some(
        Check::new(
            "pot.dissipation",
            "LP-50FP rated dissipation ≥ pot dissipation (worst case)",
            d.dv.pot_power_max_w,
            d.inp.divider.pot_rated_dissipation_w,
            "W",
            3,
            "App. S",
        )
        .on(
            "the pot at the worst-case supply",
            DemandBasis::Continuous,
            CapacityBasis::Rated,
        ),
    )
}

/// Wheel slip: the wheel with the smallest friction margin in any case.
fn drive_slip(d: &Demands) -> Option<Check> {
    let slip = |w: &WheelCase| {
        let l = w.load();
        if l.traction_n > 0.0 {
            l.friction_limit_n / l.traction_n
        } else {
            f64::INFINITY
        }
    };
    let w = governing(wheel_cases(&d.dr), slip)?;
    let l = w.load();
    Some(
        Check::new(
            "drive.slip",
            "friction limit μs·N ≥ contact force of the wheel with the smallest margin",
            l.traction_n,
            l.friction_limit_n,
            "N",
            1,
            w.case.state.table(),
        )
        .set_by(SourceKind::Thesis)
        .on(w.name(), w.basis(), CapacityBasis::Limit),
    )
}
