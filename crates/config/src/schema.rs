//! The key schema: every configuration key with its meaning, unit, allowed range and source.
//!
//! The schema is the single list of what a configuration may contain. Loading rejects keys
//! that are not here, values outside their range, and values of the wrong kind; `sdu config
//! schema` prints it. Default *values* live in the embedded `configs/thesis-unit.toml`; a test
//! checks that the two name exactly the same keys.
//!
//! Every value is held as a number: a [`Kind::Choice`] key by the index of its name in
//! [`Range::choices`], a [`Kind::Boolean`] key as 0 (false) or 1 (true). So every key has a
//! numeric range (`0 ..= n − 1` for a choice), and [`Range`]'s `Display` lists the names.

/// What kind of value a key holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A finite real number (TOML float or integer).
    Real,
    /// A whole number (TOML integer, or a float with no fractional part).
    Integer,
    /// One name out of [`Range::choices`] (a TOML string; on `--set` the bare name is
    /// accepted too). Held as the name's index.
    Choice,
    /// `true` or `false` (a TOML boolean). Held as 0 or 1.
    Boolean,
}

/// Allowed values of a key: an interval, or (for choice and boolean keys) a set of names.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// True when the lower bound itself is not allowed (`min < value`).
    pub min_exclusive: bool,
    /// Upper bound (inclusive).
    pub max: f64,
    /// The allowed names of a [`Kind::Choice`] / [`Kind::Boolean`] key, in index order
    /// (`min` = 0, `max` = len − 1); empty for numbers.
    pub choices: &'static [&'static str],
}

/// The names of a [`Kind::Boolean`] key, in value order (false = 0, true = 1).
pub const BOOLEAN_NAMES: &[&str] = &["false", "true"];

impl Range {
    /// `min <= value <= max`.
    pub const fn closed(min: f64, max: f64) -> Self {
        Self {
            min,
            min_exclusive: false,
            max,
            choices: &[],
        }
    }
    /// `min < value <= max`.
    pub const fn above(min: f64, max: f64) -> Self {
        Self {
            min,
            min_exclusive: true,
            max,
            choices: &[],
        }
    }
    /// One of `names` (at least two), held as its index `0 ..= names.len() − 1`.
    pub const fn one_of(names: &'static [&'static str]) -> Self {
        Self {
            min: 0.0,
            min_exclusive: false,
            max: (names.len() - 1) as f64,
            choices: names,
        }
    }
    /// The index of `name` among the choices.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.choices.iter().position(|c| *c == name)
    }
    /// The choice that value `v` (an index) stands for, if any.
    pub fn name_of(&self, v: f64) -> Option<&'static str> {
        if v.fract() != 0.0 || v < 0.0 {
            return None;
        }
        self.choices.get(v as usize).copied()
    }
    /// Whether `v` lies in the range.
    pub fn contains(&self, v: f64) -> bool {
        let lo = if self.min_exclusive {
            v > self.min
        } else {
            v >= self.min
        };
        lo && v <= self.max
    }
}

impl core::fmt::Display for Range {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if !self.choices.is_empty() {
            return write!(f, "one of {}", self.choices.join(", "));
        }
        let op = if self.min_exclusive { "<" } else { "<=" };
        write!(
            f,
            "{} {op} value <= {}",
            fmt_num(self.min),
            fmt_num(self.max)
        )
    }
}

/// Formats a number compactly for messages (`250`, `0.0025`, `5e+06`).
pub fn fmt_num(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-3) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// One configuration key.
#[derive(Clone, Copy, Debug)]
pub struct KeyDef {
    /// Dotted key, `section.subsection.name_unit`.
    pub key: &'static str,
    /// Unit as printed (SI), `-` for dimensionless.
    pub unit: &'static str,
    /// Number kind.
    pub kind: Kind,
    /// Allowed values.
    pub range: Range,
    /// Where the default comes from: a thesis reference or "assumed: why".
    pub source: &'static str,
    /// What the value means.
    pub doc: &'static str,
}

const fn real(
    key: &'static str,
    unit: &'static str,
    range: Range,
    source: &'static str,
    doc: &'static str,
) -> KeyDef {
    KeyDef {
        key,
        unit,
        kind: Kind::Real,
        range,
        source,
        doc,
    }
}

const fn int(
    key: &'static str,
    unit: &'static str,
    range: Range,
    source: &'static str,
    doc: &'static str,
) -> KeyDef {
    KeyDef {
        key,
        unit,
        kind: Kind::Integer,
        range,
        source,
        doc,
    }
}

const fn choice(
    key: &'static str,
    names: &'static [&'static str],
    source: &'static str,
    doc: &'static str,
) -> KeyDef {
    KeyDef {
        key,
        unit: "-",
        kind: Kind::Choice,
        range: Range::one_of(names),
        source,
        doc,
    }
}

const fn boolean(key: &'static str, source: &'static str, doc: &'static str) -> KeyDef {
    KeyDef {
        key,
        unit: "-",
        kind: Kind::Boolean,
        range: Range::one_of(BOOLEAN_NAMES),
        source,
        doc,
    }
}

/// The names of `control.damping.law`, in the order of
/// `sdu_control::damping::DampingLaw::ALL_DEFAULTS`.
pub const DAMPING_LAWS: &[&str] = &[
    "passive",
    "limited-relative-displacement",
    "on-off-skyhook",
    "continuous-skyhook",
    "modified-skyhook",
    "groundhook",
    "add",
    "sh-add",
];

/// Every key, in the order of the default file.
pub static SCHEMA: &[KeyDef] = &[
    // vehicle
    real(
        "vehicle.mass_kg",
        "kg",
        Range::above(0.0, 1e5),
        "thesis §2.4 obj. 1",
        "maximum vehicle mass including payload",
    ),
    real(
        "vehicle.max_speed_m_s",
        "m/s",
        Range::above(0.0, 20.0),
        "thesis Table 5.1",
        "maximum travel speed",
    ),
    real(
        "vehicle.accel_time_s",
        "s",
        Range::above(0.0, 600.0),
        "thesis Table 5.1",
        "time to accelerate from 0 to max speed",
    ),
    real(
        "vehicle.wheelbase_m",
        "m",
        Range::above(0.0, 20.0),
        "assumed",
        "front-rear wheel distance",
    ),
    real(
        "vehicle.track_m",
        "m",
        Range::above(0.0, 20.0),
        "assumed",
        "left-right wheel distance",
    ),
    real(
        "vehicle.cg_height_m",
        "m",
        Range::closed(0.0, 10.0),
        "assumed",
        "centre of gravity above the floor",
    ),
    real(
        "vehicle.body_length_m",
        "m",
        Range::above(0.0, 20.0),
        "assumed",
        "length of the inertia box",
    ),
    real(
        "vehicle.body_width_m",
        "m",
        Range::above(0.0, 20.0),
        "assumed",
        "width of the inertia box",
    ),
    real(
        "vehicle.body_height_m",
        "m",
        Range::above(0.0, 20.0),
        "assumed",
        "height of the inertia box",
    ),
    real(
        "vehicle.cg_offset_x_m",
        "m",
        Range::closed(-10.0, 10.0),
        "assumed: centred load",
        "CG ahead of the centre of the wheel rectangle (full-vehicle twin)",
    ),
    real(
        "vehicle.cg_offset_y_m",
        "m",
        Range::closed(-10.0, 10.0),
        "assumed: centred load",
        "CG left of the centre of the wheel rectangle (full-vehicle twin)",
    ),
    real(
        "vehicle.slip_reference_velocity_m_s",
        "m/s",
        Range::above(0.0, 1.0),
        "assumed: stiff polyurethane roller",
        "roller-axis slip velocity at which the traction reaches tanh(1) of mu·N",
    ),
    real(
        "vehicle.rolling_smoothing_velocity_m_s",
        "m/s",
        Range::above(0.0, 1.0),
        "assumed",
        "speed over which the rolling resistance builds up from zero at rest",
    ),
    real(
        "vehicle.slip_utilisation",
        "-",
        Range::above(0.0, 1.0),
        "assumed",
        "traction utilisation |F|/(mu·N) from which a wheel is reported as slipping",
    ),
    // unit
    real(
        "unit.sprung_mass_kg",
        "kg",
        Range::closed(1.0, 1e5),
        "thesis Table 4.2",
        "sprung mass carried by one unit (quarter car)",
    ),
    real(
        "unit.unsprung_mass_kg",
        "kg",
        Range::above(0.0, 1e4),
        "assumed",
        "wheel, gearbox, motor and arm",
    ),
    real(
        "unit.gravity_m_s2",
        "m/s²",
        Range::above(0.0, 100.0),
        "thesis App. I",
        "gravitational acceleration (the thesis uses 9.8)",
    ),
    real(
        "unit.wheel_radius_m",
        "m",
        Range::above(0.0, 5.0),
        "thesis §5, Table 5.1",
        "mecanum wheel radius",
    ),
    real(
        "unit.rolling_friction",
        "-",
        Range::closed(0.0, 1.0),
        "thesis Table 5.1, App. I",
        "rolling resistance coefficient wheel-concrete",
    ),
    real(
        "unit.static_friction",
        "-",
        Range::above(0.0, 3.0),
        "thesis App. I",
        "static friction coefficient wheel-concrete",
    ),
    real(
        "unit.wheel_inertia_kg_m2",
        "kg·m²",
        Range::closed(0.0, 100.0),
        "assumed: ≈ 4.4 kg disc of r = 0.095 m",
        "spin inertia of the mecanum wheel (hub + rollers) about its axle",
    ),
    real(
        "unit.motion_ratio",
        "-",
        Range::above(0.0, 10.0),
        "assumed: thesis quarter car is 1:1 (§3.2.2)",
        "strut stroke per unit of wheel travel",
    ),
    real(
        "unit.deviation_to_absorb_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis §2.4 obj. 3",
        "floor deviation the suspension must absorb",
    ),
    real(
        "unit.roller.contact_stiffness_n_per_m",
        "N/m",
        Range::above(0.0, 1e10),
        "assumed: polyurethane roller",
        "roller-floor contact stiffness (2-DOF frame)",
    ),
    real(
        "unit.roller.contact_damping_n_s_per_m",
        "N·s/m",
        Range::closed(0.0, 1e8),
        "assumed",
        "roller-floor contact damping (2-DOF frame)",
    ),
    // environment and fluids
    real(
        "atmosphere.pressure_abs_pa",
        "Pa",
        Range::above(0.0, 2e5),
        "ISO 2533",
        "ambient absolute pressure",
    ),
    real(
        "atmosphere.temperature_k",
        "K",
        Range::closed(200.0, 400.0),
        "assumed: factory at 20 °C",
        "ambient and gas temperature at rest",
    ),
    real(
        "oil.density_kg_m3",
        "kg/m³",
        Range::above(0.0, 5000.0),
        "thesis Tables 4.6, 4.7",
        "hydraulic oil density (ISO VG 32)",
    ),
    real(
        "oil.kinematic_viscosity_m2_s",
        "m²/s",
        Range::above(0.0, 1.0),
        "thesis Tables 4.6, 4.7",
        "hydraulic oil kinematic viscosity",
    ),
    // road
    real(
        "road.bump.height_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.1",
        "height of the 1-cos bump",
    ),
    real(
        "road.bump.length_m",
        "m",
        Range::above(0.0, 100.0),
        "thesis Table 4.1",
        "length of the 1-cos bump",
    ),
    // coil-over
    real(
        "strut.coilover.stiffness_n_per_m",
        "N/m",
        Range::above(0.0, 1e9),
        "thesis Table 4.3",
        "spring rate",
    ),
    real(
        "strut.coilover.damping_n_s_per_m",
        "N·s/m",
        Range::closed(0.0, 1e8),
        "thesis Table 4.3",
        "damping coefficient",
    ),
    // air spring
    real(
        "strut.airspring.stiffness_n_per_m",
        "N/m",
        Range::above(0.0, 1e9),
        "thesis Table 4.4",
        "linear spring rate (thesis form)",
    ),
    real(
        "strut.airspring.damping_n_s_per_m",
        "N·s/m",
        Range::closed(0.0, 1e8),
        "thesis Table 4.4",
        "parallel damper coefficient",
    ),
    real(
        "strut.airspring.design_height_m",
        "m",
        Range::closed(0.065, 0.095),
        "thesis App. B",
        "static height of the SK 37-8 (inside its table, 65-95 mm)",
    ),
    real(
        "strut.airspring.polytropic_exponent",
        "-",
        Range::closed(1.0, 1.4),
        "SPEC §1; assumed",
        "gas polytropic exponent (physical form)",
    ),
    // servo
    real(
        "strut.servo.spring_stiffness_n_per_m",
        "N/m",
        Range::above(0.0, 1e9),
        "thesis Table 4.5",
        "parallel mechanical spring",
    ),
    real(
        "strut.servo.motor_damping_n_m_s_per_rad",
        "N·m·s/rad",
        Range::closed(0.0, 10.0),
        "thesis Table 4.5",
        "motor viscous friction B_m",
    ),
    real(
        "strut.servo.motor_inertia_kg_m2",
        "kg·m²",
        Range::closed(0.0, 10.0),
        "thesis Table 4.5",
        "rotor inertia J_m",
    ),
    real(
        "strut.servo.armature_inductance_h",
        "H",
        Range::above(0.0, 10.0),
        "thesis Table 4.5",
        "armature inductance L_a",
    ),
    real(
        "strut.servo.armature_resistance_ohm",
        "Ω",
        Range::above(0.0, 1e4),
        "thesis Table 4.5",
        "armature resistance R_a",
    ),
    real(
        "strut.servo.torque_constant_n_m_per_a",
        "N·m/A",
        Range::above(0.0, 100.0),
        "thesis Table 4.5",
        "motor torque constant K_m",
    ),
    real(
        "strut.servo.back_emf_v_s_per_rad",
        "V·s/rad",
        Range::closed(0.0, 100.0),
        "thesis Table 4.5",
        "back-EMF constant K_b",
    ),
    real(
        "strut.servo.amplifier_gain",
        "V/V",
        Range::above(0.0, 1e3),
        "thesis Table 4.5",
        "power amplifier gain K_amp",
    ),
    real(
        "strut.servo.current_limit_a",
        "A",
        Range::above(0.0, 1e3),
        "thesis Table 4.5",
        "armature current clamp",
    ),
    real(
        "strut.servo.plc_voltage_limit_v",
        "V",
        Range::above(0.0, 1e3),
        "thesis App. D",
        "PLC analogue output saturation ±V",
    ),
    real(
        "strut.servo.pot_gain_v_per_m",
        "V/m",
        Range::above(0.0, 1e6),
        "thesis Table 4.5",
        "stroke sensor gain",
    ),
    real(
        "strut.servo.pinion_radius_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.5",
        "rack-and-pinion pinion radius",
    ),
    real(
        "strut.servo.kp",
        "-",
        Range::closed(0.0, 1e7),
        "thesis Table 4.5",
        "PID proportional gain",
    ),
    real(
        "strut.servo.ki",
        "1/s",
        Range::closed(0.0, 1e7),
        "thesis Table 4.5",
        "PID integral gain",
    ),
    real(
        "strut.servo.kd",
        "s",
        Range::closed(0.0, 1e7),
        "thesis Table 4.5",
        "PID derivative gain",
    ),
    real(
        "strut.servo.derivative_filter_time_s",
        "s",
        Range::above(0.0, 1.0),
        "assumed",
        "first-order filter on the D term (physical form)",
    ),
    // hydro-pneumatic
    real(
        "strut.hydropneumatic.bladder_stiffness_n_per_m",
        "N/m",
        Range::above(0.0, 1e9),
        "thesis Table 4.6",
        "air bladder spring constant",
    ),
    real(
        "strut.hydropneumatic.cylinder_radius_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.6",
        "hydraulic cylinder radius",
    ),
    real(
        "strut.hydropneumatic.bladder_cylinder_radius_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.6",
        "air bladder cylinder radius",
    ),
    real(
        "strut.hydropneumatic.reservoir_radius_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.6",
        "open throttling reservoir radius",
    ),
    real(
        "strut.hydropneumatic.pipe1_length_m",
        "m",
        Range::closed(0.0, 10.0),
        "thesis Table 4.6",
        "bladder-cylinder pipe length l1",
    ),
    real(
        "strut.hydropneumatic.pipe2_length_m",
        "m",
        Range::closed(0.0, 10.0),
        "thesis Table 4.6",
        "reservoir-cylinder pipe length l2",
    ),
    real(
        "strut.hydropneumatic.pipe1_radius_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.6",
        "radius of pipe l1",
    ),
    real(
        "strut.hydropneumatic.pipe2_radius_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.6",
        "radius of pipe l2",
    ),
    real(
        "strut.hydropneumatic.throttle_resistance",
        "N·s/m⁵ (as printed)",
        Range::closed(0.0, 1e12),
        "thesis Table 4.6, eq. F.19",
        "throttle coefficient R in Δp = R·(ρq)^n",
    ),
    real(
        "strut.hydropneumatic.polytropic_exponent",
        "-",
        Range::closed(1.0, 1.4),
        "SPEC §1; assumed",
        "bladder gas exponent (physical form)",
    ),
    // oleo
    real(
        "strut.oleo.outer_radius_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.7",
        "internal radius of the outer cylinder",
    ),
    real(
        "strut.oleo.inner_radius_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.7",
        "internal radius of the inner cylinder (load-bearing area)",
    ),
    real(
        "strut.oleo.gas_column_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.7",
        "gas column length at static load",
    ),
    real(
        "strut.oleo.orifice_radius_m",
        "m",
        Range::above(0.0, 0.5),
        "thesis Table 4.7",
        "orifice radius (full opening)",
    ),
    real(
        "strut.oleo.orifice_length_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis Table 4.7",
        "orifice length",
    ),
    real(
        "strut.oleo.flow_type_coefficient",
        "-",
        Range::above(0.0, 10.0),
        "thesis Table 4.7",
        "α of the shock-loss term (thesis form)",
    ),
    real(
        "strut.oleo.discharge_coefficient",
        "-",
        Range::above(0.0, 1.0),
        "SPEC §1; assumed",
        "orifice discharge coefficient Cd (physical form)",
    ),
    real(
        "strut.oleo.polytropic_exponent",
        "-",
        Range::closed(1.0, 1.4),
        "SPEC §1; App. C",
        "gas polytropic exponent",
    ),
    real(
        "strut.oleo.seal_friction_n",
        "N",
        Range::closed(0.0, 1e5),
        "SPEC §1; assumed",
        "Coulomb seal friction",
    ),
    real(
        "strut.oleo.friction_smoothing_velocity_m_s",
        "m/s",
        Range::above(0.0, 1.0),
        "assumed",
        "tanh smoothing velocity of the seal friction",
    ),
    real(
        "strut.oleo.stroke_max_m",
        "m",
        Range::above(0.0, 1.0),
        "thesis §7.2.3 (LP-50FP)",
        "usable stroke between the end stops",
    ),
    real(
        "strut.oleo.static_stroke_m",
        "m",
        Range::above(0.0, 1.0),
        "assumed: mid travel",
        "stroke at static load (must lie inside the stroke)",
    ),
    real(
        "strut.oleo.end_stop_stiffness_n_per_m",
        "N/m",
        Range::above(0.0, 1e11),
        "assumed",
        "end-stop contact stiffness",
    ),
    real(
        "strut.oleo.end_stop_damping_n_s_per_m",
        "N·s/m",
        Range::closed(0.0, 1e9),
        "assumed",
        "end-stop contact damping",
    ),
    real(
        "strut.oleo.vapour_pressure_abs_pa",
        "Pa",
        Range::closed(0.0, 1e5),
        "assumed",
        "lowest rebound-chamber pressure (cavitation clamp)",
    ),
    real(
        "strut.oleo.orifice_opening",
        "-",
        Range::closed(0.1, 1.0),
        "SPEC §1, thesis §7.2.1",
        "fixed orifice opening as a fraction of the full area",
    ),
    real(
        "strut.oleo.thesis_linearisation_point_m",
        "m",
        Range::closed(-0.1, 0.1),
        "assumed: thesis code not published",
        "linearisation point a of eq. H.9-H.15",
    ),
    real(
        "strut.oleo.thesis_fit_velocity_max_m_s",
        "m/s",
        Range::above(0.0, 100.0),
        "assumed: VelSetUp.mdl not published",
        "trend-line fit range ±v of eq. H.24-H.35",
    ),
    int(
        "strut.oleo.thesis_fit_samples",
        "-",
        Range::closed(2.0, 1e6),
        "assumed",
        "samples n of the trend-line fits",
    ),
    // plunger and stepper (used by the oleo twin)
    real(
        "plunger.lead_m",
        "m/rev",
        Range::above(0.0, 0.1),
        "thesis App. M",
        "lead-screw lead",
    ),
    real(
        "plunger.screw_major_diameter_m",
        "m",
        Range::above(0.0, 0.1),
        "thesis App. M",
        "lead-screw major diameter",
    ),
    real(
        "plunger.screw_friction",
        "-",
        Range::closed(0.0, 1.0),
        "thesis App. M",
        "thread friction coefficient",
    ),
    real(
        "plunger.travel_m",
        "m",
        Range::above(0.0, 0.1),
        "SPEC §1; law assumed",
        "plunger travel from full to minimum orifice area",
    ),
    real(
        "plunger.min_area_fraction",
        "-",
        Range::above(0.0, 1.0),
        "SPEC §1; assumed",
        "orifice area at full travel over full area",
    ),
    real(
        "plunger.mass_kg",
        "kg",
        Range::closed(0.0, 100.0),
        "thesis App. M eq. M.8",
        "moving plunger mass",
    ),
    real(
        "plunger.head_diameter_m",
        "m",
        Range::closed(0.0, 0.5),
        "thesis App. M",
        "plunger head diameter (drag area)",
    ),
    real(
        "plunger.drag_coefficient",
        "-",
        Range::closed(0.0, 10.0),
        "thesis App. M Table M.1",
        "drag coefficient of the head",
    ),
    real(
        "plunger.rod_diameter_m",
        "m",
        Range::closed(0.0, 0.1),
        "assumed: MWC20-5-5 coupling bore",
        "rod diameter loaded by the gas pressure",
    ),
    int(
        "stepper.steps_per_rev",
        "steps/rev",
        Range::closed(1.0, 1e5),
        "thesis App. N",
        "full steps per revolution",
    ),
    real(
        "stepper.holding_torque_n_m",
        "N·m",
        Range::above(0.0, 100.0),
        "thesis App. N",
        "holding torque",
    ),
    real(
        "stepper.max_rate_steps_per_s",
        "steps/s",
        Range::above(0.0, 1e6),
        "assumed",
        "maximum step rate",
    ),
    real(
        "stepper.accel_steps_per_s2",
        "steps/s²",
        Range::above(0.0, 1e8),
        "assumed",
        "pulse-generator acceleration ramp",
    ),
    real(
        "stepper.pull_out_zero_rate_steps_per_s",
        "steps/s",
        Range::above(0.0, 1e6),
        "assumed: Fig. N.1 not in text",
        "step rate where the pull-out torque reaches zero",
    ),
    real(
        "stepper.inertia_kg_m2",
        "kg·m²",
        Range::closed(0.0, 1.0),
        "thesis App. N Table N.1",
        "rotor inertia",
    ),
    real(
        "stepper.mass_kg",
        "kg",
        Range::closed(0.0, 100.0),
        "thesis App. N, eq. M.7",
        "motor mass moved with the plunger",
    ),
    // pneumatics
    real(
        "valve.nominal_flow_l_min",
        "l/min (ANR)",
        Range::above(0.0, 1e5),
        "thesis App. T",
        "standard nominal flow of the solenoid valves",
    ),
    real(
        "valve.on_delay_s",
        "s",
        Range::closed(0.0, 10.0),
        "thesis App. T",
        "switching-on time",
    ),
    real(
        "valve.off_delay_s",
        "s",
        Range::closed(0.0, 10.0),
        "thesis App. T",
        "switching-off time",
    ),
    real(
        "valve.max_pressure_gauge_pa",
        "Pa",
        Range::above(0.0, 1e8),
        "thesis App. T",
        "valve medium pressure rating",
    ),
    real(
        "valve.critical_pressure_ratio",
        "-",
        Range::above(0.0, 0.999),
        "SPEC §2.5; assumed",
        "ISO 6358 critical pressure ratio b",
    ),
    real(
        "reservoir.pressure_gauge_pa",
        "Pa",
        Range::closed(0.0, 1e8),
        "assumed: above the 9.2 bar strut peak",
        "initial reservoir pressure",
    ),
    real(
        "reservoir.volume_m3",
        "m³",
        Range::above(0.0, 10.0),
        "assumed",
        "reservoir volume",
    ),
    // sensor
    real(
        "pot.travel_m",
        "m",
        Range::above(0.0, 10.0),
        "thesis §7.2.3, App. S",
        "potentiometer electrical travel",
    ),
    real(
        "pot.full_scale_v",
        "V",
        Range::above(0.0, 100.0),
        "thesis eq. 7.2",
        "output at full travel",
    ),
    real(
        "pot.linearity_pct",
        "%",
        Range::closed(0.0, 100.0),
        "thesis App. S",
        "independent linearity",
    ),
    // drive
    real(
        "drive.motor.voltage_v",
        "V",
        Range::above(0.0, 1e3),
        "thesis App. Q",
        "motor supply voltage",
    ),
    real(
        "drive.motor.rotor_inertia_kg_m2",
        "kg·m²",
        Range::closed(0.0, 10.0),
        "assumed: App. Q gives none; typical of a 3 kW BLDC motor",
        "motor rotor inertia",
    ),
    real(
        "drive.gearbox.ratio",
        "-",
        Range::above(0.0, 1e4),
        "thesis App. R",
        "gearbox reduction ratio",
    ),
    real(
        "drive.gearbox.efficiency",
        "-",
        Range::above(0.0, 1.0),
        "thesis App. R",
        "gearbox efficiency",
    ),
    real(
        "drive.gearbox.rated_output_torque_n_m",
        "N·m",
        Range::above(0.0, 1e5),
        "thesis App. R",
        "gearbox rated output torque",
    ),
    real(
        "drive.gearbox.service_factor",
        "-",
        Range::above(0.0, 100.0),
        "thesis App. R",
        "gearbox service factor",
    ),
    real(
        "drive.gearbox.inertia_kg_m2",
        "kg·m²",
        Range::closed(0.0, 10.0),
        "thesis App. R Table R.2",
        "gearbox inertia at its input",
    ),
    real(
        "drive.gearbox.blend_speed_rad_s",
        "rad/s",
        Range::above(0.0, 100.0),
        "assumed",
        "back-driving output speed over which the driving law blends into the back-driving law",
    ),
    real(
        "drive.controller.throttle_max_v",
        "V",
        Range::above(0.0, 100.0),
        "thesis §7.3.1, App. Q",
        "VEC200 throttle input full scale",
    ),
    // controller (sdu-control; docs/controller.md)
    real(
        "control.command_timeout_s",
        "s",
        Range::closed(0.001, 60.0),
        "assumed (issue default; ros2_controllers reference timeout)",
        "no valid command for this long: controlled stop",
    ),
    int(
        "control.stepper_alarm_samples",
        "-",
        Range::closed(1.0, 65535.0),
        "assumed",
        "consecutive stepper-alarm samples before the StepperAlarm fault",
    ),
    real(
        "control.rates.tick_period_s",
        "s",
        Range::closed(1e-05, 0.1),
        "assumed: damping-law rate, 2 plunger steps per tick",
        "nominal controller tick period (1 kHz)",
    ),
    int(
        "control.rates.drive_divider",
        "-",
        Range::closed(1.0, 1000.0),
        "assumed",
        "drive tasks (hall speed, wheel PI, kinematics, odometry) every this many ticks",
    ),
    int(
        "control.rates.levelling_divider",
        "-",
        Range::closed(1.0, 100000.0),
        "assumed",
        "levelling decisions every this many ticks",
    ),
    real(
        "control.rates.overrun_factor",
        "-",
        Range::closed(1.0, 100.0),
        "assumed",
        "a tick longer than this multiple of the period is an overrun",
    ),
    int(
        "control.rates.persistent_overruns",
        "-",
        Range::closed(1.0, 1000000.0),
        "assumed",
        "consecutive overruns that make a persistent overrun (controlled stop)",
    ),
    real(
        "control.pot.zero_stroke_v",
        "V",
        Range::closed(0.0, 10.0),
        "assumed: compression raises the voltage",
        "stroke-pot voltage at zero stroke (fully extended)",
    ),
    real(
        "control.pot.open_below_v",
        "V",
        Range::closed(0.0, 24.0),
        "SPEC §4.5",
        "below this the pot wiper or supply is open (wire break); <= short_above_v",
    ),
    real(
        "control.pot.short_above_v",
        "V",
        Range::closed(0.0, 24.0),
        "SPEC §4.5",
        "above this the pot is shorted to the supply; >= open_below_v",
    ),
    int(
        "control.pot.window_samples",
        "-",
        Range::closed(1.0, 65535.0),
        "assumed: rejects single-sample glitches",
        "consecutive out-of-window samples before PotOpen / PotShort",
    ),
    real(
        "control.pot.max_stroke_rate_m_s",
        "m/s",
        Range::closed(0.01, 100.0),
        "assumed: 3x the peak stroke rate of the thesis bump",
        "fastest plausible stroke rate (jump check)",
    ),
    real(
        "control.pot.jump_noise_m",
        "m",
        Range::closed(0.0, 1.0),
        "assumed: 1 % linearity of 50 mm (thesis App. S)",
        "noise allowance of the jump check",
    ),
    int(
        "control.pot.implausible_samples",
        "-",
        Range::closed(1.0, 65535.0),
        "assumed",
        "consecutive rejected jumps before PotImplausible",
    ),
    real(
        "control.pot.rate_filter_tau_s",
        "s",
        Range::closed(0.0, 1.0),
        "assumed: above the 22 Hz wheel-hop mode",
        "time constant of the stroke-rate derivative filter",
    ),
    boolean(
        "control.accel.fitted",
        "assumed (SPEC §4.1: optional sensor)",
        "the body accelerometer is fitted (needed by every law except passive and limited-relative-displacement)",
    ),
    real(
        "control.accel.zero_v",
        "V",
        Range::closed(0.0, 24.0),
        "assumed: ±5 g sensor centred in 0-10 V",
        "accelerometer output at 0 m/s²",
    ),
    real(
        "control.accel.sensitivity_v_per_m_s2",
        "V/(m/s²)",
        Range::closed(1e-06, 100.0),
        "assumed: ±5 g over ±5 V = 5/(5·9.81); a ±2 g part saturates on the thesis bump (docs/sil.md)",
        "accelerometer sensitivity",
    ),
    real(
        "control.accel.window_low_v",
        "V",
        Range::closed(0.0, 24.0),
        "assumed, as the pot (SPEC §4.5)",
        "accelerometer plausibility window, low edge",
    ),
    real(
        "control.accel.window_high_v",
        "V",
        Range::closed(0.0, 24.0),
        "assumed, as the pot (SPEC §4.5)",
        "accelerometer plausibility window, high edge",
    ),
    int(
        "control.accel.window_samples",
        "-",
        Range::closed(1.0, 65535.0),
        "assumed",
        "consecutive out-of-window samples before AccelOutOfRange",
    ),
    real(
        "control.accel.high_pass_tau_s",
        "s",
        Range::closed(0.001, 100.0),
        "assumed: 0.5 Hz (Rao et al. via thesis §3.2.5)",
        "high-pass time constant removing gravity and offset drift",
    ),
    real(
        "control.accel.jerk_tau_s",
        "s",
        Range::closed(0.0, 1.0),
        "assumed: ≈ 32 Hz",
        "roll-off of the jerk derivative",
    ),
    real(
        "control.accel.velocity_tau_s",
        "s",
        Range::closed(0.001, 100.0),
        "assumed: 0.32 Hz, under the body mode",
        "forgetting time of the body-velocity leaky integrator",
    ),
    int(
        "control.hall.edges_per_motor_rev",
        "-",
        Range::closed(1.0, 10000.0),
        "assumed: 4 pole pairs x 6 edges (pole count not in thesis App. Q)",
        "hall edges per motor revolution",
    ),
    int(
        "control.hall.window_periods",
        "-",
        Range::closed(1.0, 8.0),
        "assumed: 50 ms at 100 Hz",
        "hall speed window in drive periods (at most 8)",
    ),
    choice(
        "control.damping.law",
        DAMPING_LAWS,
        "thesis §3.2.5 (on-off skyhook chosen for industrial use)",
        "semi-active damping law of every unit",
    ),
    real(
        "control.damping.fail_safe_opening",
        "-",
        Range::above(0.0, 1.0),
        "assumed: full open is the softest setting",
        "fail-safe orifice opening, fraction of the full area (>= plunger.min_area_fraction)",
    ),
    real(
        "control.damping.passive_opening",
        "-",
        Range::above(0.0, 1.0),
        "thesis Table 4.7 (full 5 mm orifice)",
        "orifice opening of the passive law (>= plunger.min_area_fraction)",
    ),
    real(
        "control.damping.high_n_s_per_m",
        "N·s/m",
        Range::closed(0.0, 10000000.0),
        "assumed: ≈ critical for 94.7 kN/m and 250 kg",
        "high damping state B_max of the on-off laws, at the wheel",
    ),
    real(
        "control.damping.low_n_s_per_m",
        "N·s/m",
        Range::closed(0.0, 10000000.0),
        "thesis eq. 3.7, 3.8 (as close to zero as possible)",
        "low damping state B_min (continuous skyhook: lowest coefficient); <= high / max",
    ),
    real(
        "control.damping.threshold_m",
        "m",
        Range::closed(0.0, 0.1),
        "assumed: half the 10 mm deviation (thesis §2.4 obj. 3)",
        "set value alpha of limited relative displacement (eq. 3.7)",
    ),
    real(
        "control.damping.sky_n_s_per_m",
        "N·s/m",
        Range::closed(0.0, 10000000.0),
        "assumed: zeta ≈ 0.5 of the body mode",
        "skyhook gain B_sky of continuous skyhook (eq. 3.12)",
    ),
    real(
        "control.damping.max_n_s_per_m",
        "N·s/m",
        Range::closed(0.0, 10000000.0),
        "assumed: 2x the on-off high state",
        "highest coefficient of continuous skyhook",
    ),
    real(
        "control.damping.crossover_hz",
        "Hz",
        Range::closed(0.01, 1000.0),
        "assumed: body mode (Savaresi & Spelta 2007)",
        "SH-ADD crossover frequency",
    ),
    real(
        "control.plunger.homing_rate_steps_per_s",
        "steps/s",
        Range::closed(1.0, 1000000.0),
        "assumed: a quarter of the maximum rate",
        "plunger homing step rate",
    ),
    real(
        "control.plunger.start_stop_rate_steps_per_s",
        "steps/s",
        Range::closed(0.0, 1e6),
        "assumed: the homing rate",
        "step rate the plunger stepper may jump to from rest (and back) in one tick",
    ),
    int(
        "control.plunger.homing_margin_steps",
        "steps",
        Range::closed(0.0, 1000000.0),
        "assumed: 20 % of the travel",
        "extra homing steps beyond the full travel",
    ),
    int(
        "control.plunger.monitor_period_steps",
        "steps",
        Range::closed(0.0, 10000.0),
        "assumed: 2-phase full step (0 disables the check)",
        "full steps per phase-origin monitor pulse (thesis App. O)",
    ),
    int(
        "control.plunger.monitor_mismatch_ticks",
        "-",
        Range::closed(1.0, 65535.0),
        "assumed: 20 ms",
        "at-rest samples of monitor disagreement before StepperPositionLost",
    ),
    real(
        "control.levelling.filter_tau_s",
        "s",
        Range::closed(0.0, 100.0),
        "assumed: a twentieth of the body mode",
        "stroke low-pass time constant of the levelling",
    ),
    real(
        "control.levelling.deadband_m",
        "m",
        Range::closed(0.0, 0.05),
        "assumed: 4 % of the travel",
        "deadband half-width: start correcting beyond it",
    ),
    real(
        "control.levelling.settle_band_m",
        "m",
        Range::closed(0.0, 0.05),
        "assumed: hysteresis",
        "settle band half-width: stop correcting inside it (<= deadband_m)",
    ),
    real(
        "control.levelling.confirm_s",
        "s",
        Range::closed(0.0, 600.0),
        "assumed",
        "time the error must stay beyond the deadband before a correction",
    ),
    real(
        "control.levelling.fill_s_per_m",
        "s/m",
        Range::closed(0.0, 10000.0),
        "assumed: 75 % of ≈ 11 s/m at a 3 g/s restrictor",
        "fill pulse length per metre of error",
    ),
    real(
        "control.levelling.vent_s_per_m",
        "s/m",
        Range::closed(0.0, 10000.0),
        "assumed: as fill",
        "vent pulse length per metre of error",
    ),
    real(
        "control.levelling.min_on_s",
        "s",
        Range::closed(0.0, 60.0),
        "assumed: above the 20 ms switching-on time (thesis App. T)",
        "minimum valve on time (<= max_on_s)",
    ),
    real(
        "control.levelling.max_on_s",
        "s",
        Range::closed(0.0, 60.0),
        "assumed",
        "maximum single valve pulse",
    ),
    real(
        "control.levelling.min_off_s",
        "s",
        Range::closed(0.0, 600.0),
        "assumed: 3 filter time constants",
        "minimum valve off time between pulses",
    ),
    real(
        "control.levelling.timeout_s",
        "s",
        Range::closed(0.1, 3600.0),
        "assumed",
        "a correction not settled after this long is a LevellingTimeout",
    ),
    real(
        "control.wheel.max_wheel_speed_rad_s",
        "rad/s",
        Range::closed(0.1, 1000.0),
        "thesis Table 7.4, App. R: 3000 rpm / 20",
        "highest wheel speed (wheel saturation)",
    ),
    real(
        "control.wheel.kp_per_rad_s",
        "1/(rad/s)",
        Range::closed(0.0, 100.0),
        "assumed: ≈ 10 rad/s speed loop",
        "wheel speed PI proportional gain, throttle fraction per rad/s",
    ),
    real(
        "control.wheel.ki_per_rad",
        "1/rad",
        Range::closed(0.0, 1000.0),
        "assumed: PI zero at 3 rad/s",
        "wheel speed PI integral gain, throttle fraction per rad",
    ),
    real(
        "control.wheel.rolling_feedforward",
        "-",
        Range::closed(0.0, 1.0),
        "assumed: 0.06·250 kg·9.8 at r through 20 x 0.82 over 14.2 N·m",
        "rolling-resistance feed-forward, throttle fraction",
    ),
    real(
        "control.wheel.standstill_rad_s",
        "rad/s",
        Range::closed(0.0, 100.0),
        "assumed: ≈ one hall edge per 50 ms",
        "below this wheel speed the wheel is at rest",
    ),
    real(
        "control.wheel.brake_threshold",
        "-",
        Range::closed(0.0, 1.0),
        "assumed",
        "braking demand (throttle fraction) that applies brake LOW",
    ),
    boolean(
        "control.wheel.reverse_mounting",
        "assumed",
        "the motor's forward turns the wheel backwards (mirrored mounting)",
    ),
    real(
        "control.blink.min_phase_s",
        "s",
        Range::above(0.0, 60.0),
        "assumed: glitch filter",
        "shortest accepted VEC200 LED on or off phase",
    ),
    real(
        "control.blink.burst_gap_s",
        "s",
        Range::above(0.0, 60.0),
        "assumed: between the 0.5 s blink gap and the 2 s burst pause",
        "an LED off phase this long ends a burst of blinks",
    ),
    real(
        "control.blink.steady_on_s",
        "s",
        Range::above(0.0, 60.0),
        "assumed",
        "LED lit this long without blinking: steadily lit",
    ),
    real(
        "control.blink.clear_after_s",
        "s",
        Range::above(0.0, 60.0),
        "assumed: one pause plus one blink",
        "no blink for this long: the code is gone",
    ),
    real(
        "control.limits.stop_decel_m_s2",
        "m/s²",
        Range::closed(0.001, 20.0),
        "assumed: as the acceleration (thesis Table 5.1)",
        "linear deceleration of a controlled stop",
    ),
    real(
        "control.limits.max_yaw_rate_rad_s",
        "rad/s",
        Range::closed(0.0, 10.0),
        "assumed",
        "maximum yaw rate",
    ),
    real(
        "control.limits.yaw_accel_rad_s2",
        "rad/s²",
        Range::closed(0.001, 20.0),
        "assumed: 0.65 m/s² at the 1 m lever",
        "yaw acceleration limit",
    ),
    real(
        "control.limits.degraded_speed_m_s",
        "m/s",
        Range::closed(0.0, 10.0),
        "assumed: walking pace / 4",
        "linear speed limit while degraded (<= vehicle.max_speed_m_s)",
    ),
    // software-in-the-loop hardware models (sdu sil, sdu report; docs/sil.md). Derived, not
    // keys: the PLC input span (`design.divider.plc_input_max_v`), the pot linearity
    // (`pot.linearity_pct`), the VEC200 throttle full scale (2 x
    // `drive.controller.throttle_max_v`) and its peak torque (the largest torque of
    // configs/design/hpm3000b.toml).
    real(
        "sil.command_period_s",
        "s",
        Range::closed(0.001, 1.0),
        "assumed: 20 Hz navigation",
        "period of the navigation's twist commands, rounded to whole controller ticks \
         (>= control.rates.tick_period_s, < control.command_timeout_s)",
    ),
    int(
        "sil.plunger_start_steps",
        "steps",
        Range::closed(0.0, 100000.0),
        "assumed: unknown at power-up; homing must find the open end",
        "plunger position at power-up, full steps from the open end \
         (<= the travel, plunger.travel_m / plunger.lead_m x stepper.steps_per_rev)",
    ),
    int(
        "sil.adc.bits",
        "bit",
        Range::closed(0.0, 24.0),
        "assumed: issue 6, S7-1200 SM 1231 class input (12 bit)",
        "resolution of the PLC analogue inputs over 0 ..= design.divider.plc_input_max_v, \
         rounded to the nearest code, clipped at the ends; 0 = ideal (no quantisation, no clipping)",
    ),
    real(
        "sil.pot.noise_v",
        "V",
        Range::closed(0.0, 1.0),
        "assumed: ≈ 1 LSB of the 12-bit input (wiper noise and pickup on a 10 V span)",
        "stroke-pot output noise, standard deviation (white, Gaussian, seeded)",
    ),
    real(
        "sil.accel.noise_v",
        "V",
        Range::closed(0.0, 1.0),
        "assumed: a typical analogue MEMS sensor over a 1 kHz band (≈ 0.1 m/s² at the default ±5 g scale)",
        "accelerometer output noise, standard deviation (white, Gaussian, seeded)",
    ),
    real(
        "sil.vec200.torque_time_constant_s",
        "s",
        Range::closed(0.0, 1.0),
        "assumed: current loop and throttle filter of a hobby-class BLDC controller",
        "first-order lag of the VEC200 torque response (0 = none)",
    ),
    real(
        "sil.vec200.brake_low_n_m",
        "N·m",
        Range::closed(0.0, 100.0),
        "assumed: 30 % of the 14.2 N·m peak (regenerative)",
        "motor torque of brake LOW against the motor speed (<= brake_high_n_m)",
    ),
    real(
        "sil.vec200.brake_high_n_m",
        "N·m",
        Range::closed(0.0, 100.0),
        "assumed: 100 % of the 14.2 N·m peak",
        "motor torque of brake HIGH against the motor speed",
    ),
    real(
        "sil.vec200.brake_fade_rad_s",
        "rad/s",
        Range::above(0.0, 1000.0),
        "assumed: regenerative braking fades with the back-EMF (≈ 290 rpm)",
        "motor speed below which the brake torque fades linearly to zero",
    ),
    real(
        "sil.vec200.blink_phase_s",
        "s",
        Range::above(0.0, 60.0),
        "assumed: the fault decoder's assumption (docs/controller.md)",
        "fault LED on time and off time of one blink",
    ),
    real(
        "sil.vec200.blink_pause_s",
        "s",
        Range::closed(0.0, 60.0),
        "assumed: the fault decoder's assumption (docs/controller.md)",
        "fault LED dark pause between two bursts of blinks",
    ),
    // design tools (sdu design; docs/design.md)
    real(
        "drive.gearbox.rating.requested_power_w",
        "W",
        Range::above(0.0, 1e7),
        "thesis App. R Table R.1",
        "input power the gearbox rating is stated for (design checks)",
    ),
    real(
        "drive.gearbox.rating.thermal_power_w",
        "W",
        Range::above(0.0, 1e7),
        "thesis App. R Table R.1",
        "gearbox thermal power rating (design checks)",
    ),
    real(
        "drive.gearbox.rating.input_speed_rpm",
        "rpm",
        Range::above(0.0, 1e5),
        "thesis App. R Table R.1",
        "gearbox rated input speed (design checks)",
    ),
    real(
        "drive.controller.rating.rated_current_a",
        "A",
        Range::above(0.0, 1e4),
        "thesis App. Q Table Q.3",
        "motor controller rated current (design checks)",
    ),
    real(
        "design.drive.diagonal_constant_duration_s",
        "s",
        Range::above(0.0, 1e6),
        "thesis Table 5.4 (App. I code: tim4 = 30)",
        "duration printed for diagonal constant motion",
    ),
    real(
        "design.hydraulic.efficiency",
        "-",
        Range::above(0.0, 1.0),
        "SPEC §3 (reproduces thesis Table 5.8)",
        "hydraulic coupling efficiency e of eq. K.2",
    ),
    real(
        "design.hydraulic.pressure_loss_pa",
        "Pa",
        Range::closed(0.0, 1e8),
        "SPEC §3 (reproduces thesis Table 5.8)",
        "hydraulic fluid-friction pressure loss",
    ),
    real(
        "design.hydraulic.motor_displacement_m3",
        "m³/rev",
        Range::above(0.0, 1.0),
        "thesis Table 5.8",
        "hydraulic motor displacement (89 cc)",
    ),
    real(
        "design.hydraulic.pump_speed_rpm",
        "rpm",
        Range::above(0.0, 1e5),
        "thesis Table 5.8",
        "electric motor = hydraulic pump speed",
    ),
    real(
        "design.bearings.wheel_plane_from_a_m",
        "m",
        Range::above(0.0, 10.0),
        "derived from thesis Table 7.2 (docs/design.md)",
        "axial distance from bearing A to the wheel plane",
    ),
    real(
        "design.bearings.spacing_m",
        "m",
        Range::above(0.0, 10.0),
        "derived from thesis Table 7.2 (docs/design.md)",
        "axial distance between the wheel-shaft bearings A and B",
    ),
    real(
        "design.bearings.static_safety_factor_min",
        "-",
        Range::above(0.0, 100.0),
        "assumed: SKF s0 >= 1 for normal demands",
        "required static safety C0/P0 of the wheel-shaft bearings",
    ),
    real(
        "bearings.radial.dynamic_rating_n",
        "N",
        Range::above(0.0, 1e8),
        "assumed: SKF product data, YAR 204-2F insert of FY 20 TF (unit named in thesis §7.2.2)",
        "basic dynamic load rating C of bearing A",
    ),
    real(
        "bearings.radial.static_rating_n",
        "N",
        Range::above(0.0, 1e8),
        "assumed: SKF product data, YAR 204-2F",
        "basic static load rating C0 of bearing A",
    ),
    real(
        "bearings.radial.calc_factor_f0",
        "-",
        Range::above(0.0, 100.0),
        "assumed: SKF product data, YAR 204-2F",
        "SKF calculation factor f0 of bearing A",
    ),
    real(
        "bearings.thrust.dynamic_rating_n",
        "N",
        Range::above(0.0, 1e8),
        "assumed: SKF product data, YAR 205-2F insert of FY 25 TF (unit named in thesis §7.2.2)",
        "basic dynamic load rating C of bearing B",
    ),
    real(
        "bearings.thrust.static_rating_n",
        "N",
        Range::above(0.0, 1e8),
        "assumed: SKF product data, YAR 205-2F",
        "basic static load rating C0 of bearing B",
    ),
    real(
        "bearings.thrust.calc_factor_f0",
        "-",
        Range::above(0.0, 100.0),
        "assumed: SKF product data, YAR 205-2F",
        "SKF calculation factor f0 of bearing B",
    ),
    real(
        "design.stepper.fluid_velocity_m_s",
        "m/s",
        Range::closed(0.0, 100.0),
        "thesis App. M (Fig. 4.29)",
        "fluid velocity at the plunger head for the drag load",
    ),
    real(
        "design.stepper.thesis_efficiency_factor",
        "-",
        Range::closed(0.0, 10.0),
        "thesis App. M eq. M.14",
        "e of the (1 + e) torque multiplier of the thesis method",
    ),
    real(
        "design.divider.supply_v",
        "V",
        Range::above(0.0, 1000.0),
        "thesis §7.3.1",
        "pot voltage-divider supply",
    ),
    real(
        "design.divider.plc_input_max_v",
        "V",
        Range::above(0.0, 1000.0),
        "thesis §7.3.1",
        "top of the PLC analogue input range",
    ),
    real(
        "design.divider.sensor_resistance_ohm",
        "Ω",
        Range::above(0.0, 1e9),
        "thesis App. S",
        "stroke-pot total resistance",
    ),
    real(
        "design.divider.supply_tolerance_pct",
        "%",
        Range::closed(0.0, 50.0),
        "assumed: industrial 24 V supply ±5 %",
        "divider supply tolerance",
    ),
    real(
        "design.divider.resistor_tolerance_pct",
        "%",
        Range::closed(0.0, 50.0),
        "assumed: 1 % metal-film resistor",
        "series resistor tolerance",
    ),
    real(
        "design.divider.sensor_resistance_tolerance_pct",
        "%",
        Range::closed(0.0, 50.0),
        "assumed: typical conductive-plastic pot (not in App. S)",
        "pot total-resistance tolerance",
    ),
    real(
        "design.divider.pot_rated_dissipation_w",
        "W",
        Range::above(0.0, 1e4),
        "thesis App. S",
        "stroke-pot rated dissipation",
    ),
    real(
        "design.orifice.damping_ratio_min",
        "-",
        Range::above(0.0, 100.0),
        "assumed: ride-comfort range 0.2-0.4",
        "low edge of the target damping-ratio band",
    ),
    real(
        "design.orifice.damping_ratio_max",
        "-",
        Range::above(0.0, 100.0),
        "assumed: ride-comfort range 0.2-0.4",
        "high edge of the target damping-ratio band",
    ),
    real(
        "design.orifice.stroke_velocity_min_m_s",
        "m/s",
        Range::above(0.0, 100.0),
        "assumed: slow floor undulation",
        "slowest stroke velocity the orifice must damp",
    ),
    real(
        "design.orifice.stroke_velocity_max_m_s",
        "m/s",
        Range::above(0.0, 100.0),
        "assumed: ≈ π·h·v/L = 2.04 m/s of the thesis bump at 1.3 m/s",
        "fastest stroke velocity the orifice must damp",
    ),
    real(
        "design.checks.thesis_peak_pressure_gauge_pa",
        "Pa",
        Range::closed(0.0, 1e9),
        "thesis §7.2.3",
        "strut peak pressure the thesis expects (9.17 bar), thesis-method valve check",
    ),
];

/// The definition of `key`, if the schema has it.
pub fn find(key: &str) -> Option<&'static KeyDef> {
    SCHEMA.iter().find(|d| d.key == key)
}

/// The schema key closest to `key` (for "did you mean" hints), by edit distance.
pub fn suggest(key: &str) -> Option<&'static str> {
    let mut best: Option<(usize, &'static str)> = None;
    for d in SCHEMA {
        let dist = edit_distance(key, d.key);
        if best.is_none_or(|(b, _)| dist < b) {
            best = Some((dist, d.key));
        }
    }
    best.filter(|(d, k)| *d <= (k.len() / 3).max(3))
        .map(|(_, k)| k)
}

/// Every table (section) of the schema, in schema order.
pub fn tables() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for d in SCHEMA {
        if let Some((sec, _)) = d.key.rsplit_once('.') {
            // Include every prefix level, e.g. `strut` and `strut.oleo`.
            let mut end = 0;
            while let Some(i) = sec[end..].find('.') {
                let p = &sec[..end + i];
                if !out.contains(&p) {
                    out.push(p);
                }
                end += i + 1;
            }
            if !out.contains(&sec) {
                out.push(sec);
            }
        }
    }
    out
}

/// The known table closest to `table`, by edit distance.
pub fn suggest_table(table: &str) -> Option<String> {
    tables()
        .into_iter()
        .map(|t| (edit_distance(table, t), t))
        .min()
        .filter(|(d, t)| *d <= (t.len() / 3).max(2))
        .map(|(_, t)| t.to_string())
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_named_in_snake_case() {
        for (i, d) in SCHEMA.iter().enumerate() {
            assert!(
                d.key
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '.'),
                "{}",
                d.key
            );
            assert!(
                SCHEMA[i + 1..].iter().all(|e| e.key != d.key),
                "duplicate {}",
                d.key
            );
            assert!(d.range.min < d.range.max, "{}", d.key);
            assert!(!d.source.is_empty() && !d.doc.is_empty(), "{}", d.key);
        }
    }

    #[test]
    fn suggestion_finds_a_near_typo() {
        assert_eq!(suggest("unit.sprung_mas_kg"), Some("unit.sprung_mass_kg"));
        assert_eq!(suggest("completely.unrelated.thing_that_is_long"), None);
    }

    #[test]
    fn table_suggestions() {
        assert_eq!(suggest_table("strut.oleoo").as_deref(), Some("strut.oleo"));
        assert_eq!(suggest_table("unti").as_deref(), Some("unit"));
        assert!(tables().contains(&"strut") && tables().contains(&"unit.roller"));
    }

    #[test]
    fn range_bounds() {
        let r = Range::above(0.0, 1.0);
        assert!(!r.contains(0.0) && r.contains(1e-9) && r.contains(1.0) && !r.contains(1.0001));
        assert!(Range::closed(0.0, 1.0).contains(0.0));
    }
}
