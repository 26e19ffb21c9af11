//! The parameters of the unit's hardware and of the quarter-car models, in SI units named
//! in every field.
//!
//! Each field is declared once, here: its doc, unit, allowed range and the source of its
//! default (`#[param(...)]`, `sdu-params`); the configuration key is the path of the field
//! (`#[param(key = ...)]` where the key is not the field name). The schema that `sdu config
//! schema` prints, the loader's checks and the docs all come from these declarations. The
//! default values are the thesis unit in the embedded `configs/thesis-unit.toml` (one line
//! per field), loaded by `sdu-config`.

use sdu_params::Params;

/// Everything one suspension-drive unit needs for the quarter-car simulations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct UnitParams {
    /// Sprung mass carried by one unit (quarter car).
    #[param(
        default = 250.0,
        key = "unit.sprung_mass_kg",
        unit = "kg",
        range = "[1, 100000]",
        source = "thesis Table 4.2"
    )]
    pub sprung_mass_kg: f64,
    /// Wheel, gearbox, motor and arm.
    #[param(
        default = 30.0,
        key = "unit.unsprung_mass_kg",
        unit = "kg",
        range = "(0, 10000]",
        source = "assumed"
    )]
    pub unsprung_mass_kg: f64,
    /// Gravitational acceleration (the thesis uses 9.8).
    #[param(
        default = 9.8,
        key = "unit.gravity_m_s2",
        unit = "m/s²",
        range = "(0, 100]",
        source = "thesis App. I"
    )]
    pub gravity_m_s2: f64,
    /// Strut stroke per unit of wheel travel.
    #[param(
        default = 1.0,
        key = "unit.motion_ratio",
        unit = "-",
        range = "[0.1, 10]",
        source = "assumed: thesis quarter car is 1:1 (§3.2.2)"
    )]
    pub motion_ratio: f64,
    /// Roller-floor contact of the 2-DOF frame.
    #[param(group, key = "unit.roller")]
    pub roller: RollerParams,
    /// Mecanum wheel: radius, spin inertia, friction (`unit.*` keys).
    #[param(group, key = "unit")]
    pub wheel: WheelParams,
    /// Ambient absolute pressure.
    #[param(
        default = 101325.0,
        key = "atmosphere.pressure_abs_pa",
        unit = "Pa",
        range = "(0, 200000]",
        source = "ISO 2533"
    )]
    pub atmosphere_abs_pa: f64,
    /// Hydraulic oil.
    #[param(group)]
    pub oil: OilParams,
    /// Thesis bump dimensions.
    #[param(group, key = "road.bump")]
    pub bump: BumpParams,
    /// Default floor step (`--road step`).
    #[param(group, key = "road.step")]
    pub step: StepParams,
    /// Default floor ramp (`--road ramp`).
    #[param(group, key = "road.ramp")]
    pub ramp: RampParams,
    /// Default sinusoidal floor (`--road sine`).
    #[param(group, key = "road.sine")]
    pub sine: SineParams,
    /// Concept (a): coil-over.
    #[param(group, key = "strut.coilover")]
    pub coilover: LinearStrutParams,
    /// Concept (b): air spring.
    #[param(group, key = "strut.airspring")]
    pub airspring: AirspringParams,
    /// Concept (c): servo-actuated spring.
    #[param(group, key = "strut.servo")]
    pub servo: ServoParams,
    /// Concept (d): hydro-pneumatic.
    #[param(group, key = "strut.hydropneumatic")]
    pub hydropneumatic: HydroParams,
    /// Concept (e): oleo strut.
    #[param(group, key = "strut.oleo")]
    pub oleo: OleoParams,
    /// Vehicle-level values (full-vehicle twin, design tools).
    #[param(group)]
    pub vehicle: VehicleParams,
    /// Drive train of one unit: motor, gearbox (`drive.*` keys; the motor's torque table is
    /// `sdu_model::motor::HPM3000B_FULL_THROTTLE`).
    #[param(group)]
    pub drive: DrivetrainParams,
    /// Orifice plunger actuator (stepper + lead screw).
    #[param(group, key = "")]
    pub plunger: crate::plunger::PlungerParams,
    /// Ride-height pneumatics (valves, reservoir).
    #[param(group, key = "")]
    pub pneumatics: PneumaticsParams,
    /// Stroke potentiometer (LP-50FP): the sensor hardware as it is.
    #[param(group)]
    pub pot: PotParams,
}

/// The stroke potentiometer of one strut (LP-50FP, thesis §7.2.3, App. S): the hardware as
/// it is. The controller's belief about it is its own calibration (`control.pot.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PotParams {
    /// Potentiometer electrical travel.
    #[param(
        default = 0.05,
        unit = "m",
        range = "(0, 10]",
        source = "thesis §7.2.3, App. S"
    )]
    pub travel_m: f64,
    /// Output at full travel.
    #[param(
        default = 10.0,
        unit = "V",
        range = "(0, 100]",
        source = "thesis eq. 7.2"
    )]
    pub full_scale_v: f64,
    /// Independent linearity.
    #[param(
        default = 1.0,
        unit = "%",
        range = "[0, 100]",
        source = "thesis App. S"
    )]
    pub linearity_pct: f64,
}

/// Valves and reservoir of the ride-height system (thesis App. T, SPEC §1, §2.5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PneumaticsParams {
    /// Standard nominal flow of the solenoid valves.
    #[param(
        default = 170.0,
        key = "valve.nominal_flow_l_min",
        unit = "l/min (ANR)",
        range = "(0, 100000]",
        source = "thesis App. T"
    )]
    pub valve_nominal_flow_l_min: f64,
    /// ISO 6358 critical pressure ratio b.
    #[param(
        default = 0.3,
        key = "valve.critical_pressure_ratio",
        unit = "-",
        range = "(0, 0.999]",
        source = "SPEC §2.5; assumed"
    )]
    pub valve_critical_ratio: f64,
    /// Switching-on time.
    #[param(
        default = 0.020,
        key = "valve.on_delay_s",
        unit = "s",
        range = "[0, 10]",
        source = "thesis App. T"
    )]
    pub valve_on_delay_s: f64,
    /// Switching-off time.
    #[param(
        default = 0.018,
        key = "valve.off_delay_s",
        unit = "s",
        range = "[0, 10]",
        source = "thesis App. T"
    )]
    pub valve_off_delay_s: f64,
    /// Valve medium pressure rating.
    #[param(
        default = 22.0e5,
        key = "valve.max_pressure_gauge_pa",
        unit = "Pa",
        range = "(0, 1e8]",
        source = "thesis App. T"
    )]
    pub valve_max_pressure_gauge_pa: f64,
    /// Initial reservoir pressure.
    #[param(
        default = 12.0e5,
        key = "reservoir.pressure_gauge_pa",
        unit = "Pa",
        range = "[0, 1e8]",
        source = "assumed: above the 9.2 bar strut peak"
    )]
    pub reservoir_pressure_gauge_pa: f64,
    /// Reservoir volume.
    #[param(
        default = 0.005,
        key = "reservoir.volume_m3",
        unit = "m³",
        range = "(0, 10]",
        source = "assumed"
    )]
    pub reservoir_volume_m3: f64,
    /// Ambient and gas temperature at rest.
    #[param(
        default = 293.15,
        key = "atmosphere.temperature_k",
        unit = "K",
        range = "[200, 400]",
        source = "assumed: factory at 20 °C"
    )]
    pub temperature_k: f64,
}

/// Roller-floor contact (unilateral spring-damper).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RollerParams {
    /// Roller-floor contact stiffness (2-DOF frame).
    #[param(
        default = 500000.0,
        unit = "N/m",
        range = "(0, 1e10]",
        source = "assumed: polyurethane roller"
    )]
    pub contact_stiffness_n_per_m: f64,
    /// Roller-floor contact damping (2-DOF frame).
    #[param(
        default = 500.0,
        unit = "N·s/m",
        range = "[0, 1e8]",
        source = "assumed"
    )]
    pub contact_damping_n_s_per_m: f64,
}

/// Hydraulic oil properties.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OilParams {
    /// Hydraulic oil density (ISO VG 32).
    #[param(
        default = 868.0,
        unit = "kg/m³",
        range = "[100, 2000]",
        source = "thesis Tables 4.6, 4.7"
    )]
    pub density_kg_m3: f64,
    /// Hydraulic oil kinematic viscosity.
    #[param(
        default = 32.2e-6,
        unit = "m²/s",
        range = "[1e-7, 1e-2]",
        source = "thesis Tables 4.6, 4.7"
    )]
    pub kinematic_viscosity_m2_s: f64,
}

/// The thesis worst-case bump (Table 4.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BumpParams {
    /// Height of the 1-cos bump.
    #[param(
        default = 0.01,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.1"
    )]
    pub height_m: f64,
    /// Length of the 1-cos bump.
    #[param(
        default = 0.02,
        unit = "m",
        range = "[1e-3, 100]",
        source = "thesis Table 4.1; range assumed: below 1 mm a bump is shorter than the \
                  roller's contact patch (and its edges than any integrator step)"
    )]
    pub length_m: f64,
}

/// A raised-cosine floor step (a floor-plate edge, a threshold): the default of `--road
/// step`, and the range any step height or rise is checked against.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepParams {
    /// Step height (negative: a step down).
    #[param(
        default = 0.01,
        unit = "m",
        range = "[-0.1, 0.1]",
        source = "the unit's deviation to absorb, 10 mm (thesis §2.4 obj. 3); range assumed: \
                  ±0.1 m is past any floor an AGV of 25 mm ride height crosses"
    )]
    pub height_m: f64,
    /// Horizontal length over which the step rises.
    #[param(
        default = 0.005,
        unit = "m",
        range = "[1e-4, 10]",
        source = "assumed: a sharp floor-plate edge, 5 mm"
    )]
    pub rise_m: f64,
}

/// A constant-grade floor ramp with blended corners (blend = 10 % of the length).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RampParams {
    /// Height gained over the ramp (negative: down).
    #[param(
        default = 0.01,
        unit = "m",
        range = "[-1, 1]",
        source = "assumed: 10 mm, a levelling test; ±1 m bounds a factory ramp"
    )]
    pub height_m: f64,
    /// Horizontal length of the ramp.
    #[param(
        default = 0.5,
        unit = "m",
        range = "[1e-3, 1000]",
        source = "assumed: 0.5 m"
    )]
    pub length_m: f64,
}

/// A sinusoidal floor `A·(1 − cos(2πx/λ))`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SineParams {
    /// Amplitude A (the floor rises 0 … 2A).
    #[param(
        default = 0.005,
        unit = "m",
        range = "(0, 0.5]",
        source = "assumed: 5 mm, a worn floor"
    )]
    pub amplitude_m: f64,
    /// Wavelength λ.
    #[param(
        default = 0.5,
        unit = "m",
        range = "[1e-3, 1000]",
        source = "assumed: 0.5 m"
    )]
    pub wavelength_m: f64,
}

/// A linear spring and viscous damper in parallel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LinearStrutParams {
    /// Spring rate.
    #[param(
        default = 43200.0,
        unit = "N/m",
        range = "(0, 1e9]",
        source = "thesis Table 4.3"
    )]
    pub stiffness_n_per_m: f64,
    /// Damping coefficient.
    #[param(
        default = 1000.0,
        unit = "N·s/m",
        range = "[0, 1e8]",
        source = "thesis Table 4.3"
    )]
    pub damping_n_s_per_m: f64,
}

/// Air spring (Continental SK 37-8) with a parallel damper.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AirspringParams {
    /// Linear spring rate (thesis form).
    #[param(
        default = 43200.0,
        unit = "N/m",
        range = "(0, 1e9]",
        source = "thesis Table 4.4"
    )]
    pub stiffness_n_per_m: f64,
    /// Parallel damper coefficient.
    #[param(
        default = 1000.0,
        unit = "N·s/m",
        range = "[0, 1e8]",
        source = "thesis Table 4.4"
    )]
    pub damping_n_s_per_m: f64,
    /// Static height of the SK 37-8 (inside its table, 65-95 mm).
    #[param(
        default = 0.075,
        unit = "m",
        range = "[0.065, 0.095]",
        source = "thesis App. B"
    )]
    pub design_height_m: f64,
    /// Gas polytropic exponent (physical form).
    #[param(
        default = 1.0,
        unit = "-",
        range = "[1, 1.4]",
        source = "SPEC §1; assumed"
    )]
    pub polytropic_exponent: f64,
}

/// Servo-actuated spring (thesis §4.4, App. D, Table 4.5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ServoParams {
    /// Parallel mechanical spring.
    #[param(
        default = 43200.0,
        unit = "N/m",
        range = "(0, 1e9]",
        source = "thesis Table 4.5"
    )]
    pub spring_stiffness_n_per_m: f64,
    /// Motor viscous friction B_m.
    #[param(
        default = 7.92e-4,
        unit = "N·m·s/rad",
        range = "[0, 10]",
        source = "thesis Table 4.5"
    )]
    pub motor_damping_n_m_s_per_rad: f64,
    /// Rotor inertia J_m.
    #[param(
        default = 21.4e-6,
        unit = "kg·m²",
        range = "[0, 10]",
        source = "thesis Table 4.5"
    )]
    pub motor_inertia_kg_m2: f64,
    /// Armature inductance L_a.
    #[param(
        default = 0.005,
        unit = "H",
        range = "(0, 10]",
        source = "thesis Table 4.5"
    )]
    pub armature_inductance_h: f64,
    /// Armature resistance R_a.
    #[param(
        default = 7.8,
        unit = "Ω",
        range = "(0, 10000]",
        source = "thesis Table 4.5"
    )]
    pub armature_resistance_ohm: f64,
    /// Motor torque constant K_m.
    #[param(
        default = 0.09,
        unit = "N·m/A",
        range = "(0, 100]",
        source = "thesis Table 4.5"
    )]
    pub torque_constant_n_m_per_a: f64,
    /// Back-EMF constant K_b.
    #[param(
        default = 0.095,
        unit = "V·s/rad",
        range = "[0, 100]",
        source = "thesis Table 4.5"
    )]
    pub back_emf_v_s_per_rad: f64,
    /// Power amplifier gain K_amp.
    #[param(
        default = 4.0,
        unit = "V/V",
        range = "(0, 1000]",
        source = "thesis Table 4.5"
    )]
    pub amplifier_gain: f64,
    /// Armature current clamp.
    #[param(
        default = 5.0,
        unit = "A",
        range = "(0, 1000]",
        source = "thesis Table 4.5"
    )]
    pub current_limit_a: f64,
    /// PLC analogue output saturation ±V.
    #[param(
        default = 10.0,
        unit = "V",
        range = "(0, 1000]",
        source = "thesis App. D"
    )]
    pub plc_voltage_limit_v: f64,
    /// Stroke sensor gain.
    #[param(
        default = 1.0,
        unit = "V/m",
        range = "(0, 1e6]",
        source = "thesis Table 4.5"
    )]
    pub pot_gain_v_per_m: f64,
    /// Rack-and-pinion pinion radius.
    #[param(
        default = 0.02,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.5"
    )]
    pub pinion_radius_m: f64,
    /// PID proportional gain.
    #[param(
        default = 100.0,
        unit = "-",
        range = "[0, 1e7]",
        source = "thesis Table 4.5"
    )]
    pub kp: f64,
    /// PID integral gain.
    #[param(
        default = 10.0,
        unit = "1/s",
        range = "[0, 1e7]",
        source = "thesis Table 4.5"
    )]
    pub ki: f64,
    /// PID derivative gain.
    #[param(
        default = 500.0,
        unit = "s",
        range = "[0, 1e7]",
        source = "thesis Table 4.5"
    )]
    pub kd: f64,
    /// First-order filter on the D term (physical form).
    #[param(default = 0.001, unit = "s", range = "(0, 1]", source = "assumed")]
    pub derivative_filter_time_s: f64,
}

/// Hydro-pneumatic strut (thesis §4.5, App. F, Table 4.6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HydroParams {
    /// Air bladder spring constant.
    #[param(
        default = 43200.0,
        unit = "N/m",
        range = "(0, 1e9]",
        source = "thesis Table 4.6"
    )]
    pub bladder_stiffness_n_per_m: f64,
    /// Hydraulic cylinder radius.
    #[param(
        default = 0.08,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.6"
    )]
    pub cylinder_radius_m: f64,
    /// Air bladder cylinder radius.
    #[param(
        default = 0.08,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.6"
    )]
    pub bladder_cylinder_radius_m: f64,
    /// Open throttling reservoir radius.
    #[param(
        default = 0.01,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.6"
    )]
    pub reservoir_radius_m: f64,
    /// Bladder-cylinder pipe length l1.
    #[param(
        default = 0.05,
        unit = "m",
        range = "[0, 10]",
        source = "thesis Table 4.6"
    )]
    pub pipe1_length_m: f64,
    /// Reservoir-cylinder pipe length l2.
    #[param(
        default = 0.05,
        unit = "m",
        range = "[0, 10]",
        source = "thesis Table 4.6"
    )]
    pub pipe2_length_m: f64,
    /// Radius of pipe l1.
    #[param(
        default = 0.008,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.6"
    )]
    pub pipe1_radius_m: f64,
    /// Radius of pipe l2.
    #[param(
        default = 0.008,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.6"
    )]
    pub pipe2_radius_m: f64,
    /// Throttle coefficient R in Δp = R·(ρq)^n.
    #[param(
        default = 2000.0,
        unit = "N·s/m⁵ (as printed)",
        range = "[0, 1e12]",
        source = "thesis Table 4.6, eq. F.19"
    )]
    pub throttle_resistance: f64,
    /// Bladder gas exponent (physical form).
    #[param(
        default = 1.0,
        unit = "-",
        range = "[1, 1.4]",
        source = "SPEC §1; assumed"
    )]
    pub polytropic_exponent: f64,
}

/// Oleo-pneumatic strut (thesis §4.6, App. H, Table 4.7; SPEC §2.4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OleoParams {
    /// Internal radius of the outer cylinder: its bore holds the seal, so the inner
    /// cylinder's end is a piston of this radius — the load-bearing, oil-displacing area
    /// A_outer (SPEC §2.4, thesis §7.2.1, Fig. 7.3–7.5).
    #[param(
        default = 0.045,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.7"
    )]
    pub outer_radius_m: f64,
    /// Internal radius of the inner cylinder: the gas chamber and floating piston, area
    /// A_inner; a stroke s moves the floating piston by (A_outer/A_inner)·s (SPEC §2.4).
    #[param(
        default = 0.035,
        unit = "m",
        range = "[1e-3, 1]",
        source = "thesis Table 4.7"
    )]
    pub inner_radius_m: f64,
    /// Gas column length at static load (at `static_stroke_m`), in the gas chamber of area
    /// A_inner: the static gas volume is A_inner·gas_column_m.
    #[param(
        default = 0.03,
        unit = "m",
        range = "(0, 1]",
        source = "thesis Table 4.7"
    )]
    pub gas_column_m: f64,
    /// Orifice radius (full opening).
    #[param(
        default = 0.0025,
        unit = "m",
        range = "[1e-5, 0.5]",
        source = "thesis Table 4.7"
    )]
    pub orifice_radius_m: f64,
    /// Orifice length.
    #[param(
        default = 0.01,
        unit = "m",
        range = "[1e-4, 1]",
        source = "thesis Table 4.7"
    )]
    pub orifice_length_m: f64,
    /// Α of the shock-loss term (thesis form).
    #[param(
        default = 1.05,
        unit = "-",
        range = "(0, 10]",
        source = "thesis Table 4.7"
    )]
    pub flow_type_coefficient: f64,
    /// Orifice discharge coefficient Cd (physical form).
    #[param(
        default = 0.7,
        unit = "-",
        range = "[0.1, 1]",
        source = "SPEC §1; assumed"
    )]
    pub discharge_coefficient: f64,
    /// Gas polytropic exponent.
    #[param(
        default = 1.0,
        unit = "-",
        range = "[1, 1.4]",
        source = "SPEC §1; App. C"
    )]
    pub polytropic_exponent: f64,
    /// Coulomb seal friction.
    #[param(
        default = 40.0,
        unit = "N",
        range = "[0, 100000]",
        source = "SPEC §1; assumed"
    )]
    pub seal_friction_n: f64,
    /// Tanh smoothing velocity of the seal friction.
    #[param(default = 0.002, unit = "m/s", range = "(0, 1]", source = "assumed")]
    pub friction_smoothing_velocity_m_s: f64,
    /// Usable stroke between the end stops.
    #[param(
        default = 0.05,
        unit = "m",
        range = "(0, 1]",
        source = "thesis §7.2.3 (LP-50FP)"
    )]
    pub stroke_max_m: f64,
    /// Stroke at static load (must lie inside the stroke).
    #[param(
        default = 0.025,
        unit = "m",
        range = "(0, 0.2]",
        source = "assumed: mid travel"
    )]
    pub static_stroke_m: f64,
    /// End-stop contact stiffness.
    #[param(default = 5.0e6, unit = "N/m", range = "(0, 1e11]", source = "assumed")]
    pub end_stop_stiffness_n_per_m: f64,
    /// End-stop contact damping.
    #[param(
        default = 5000.0,
        unit = "N·s/m",
        range = "[0, 1e9]",
        source = "assumed"
    )]
    pub end_stop_damping_n_s_per_m: f64,
    /// Lowest rebound-chamber pressure (cavitation clamp).
    #[param(
        default = 2000.0,
        unit = "Pa",
        range = "[0, 100000]",
        source = "assumed"
    )]
    pub vapour_pressure_abs_pa: f64,
    /// Fixed orifice opening as a fraction of the full area.
    #[param(
        default = 1.0,
        unit = "-",
        range = "[0.1, 1]",
        source = "SPEC §1, thesis §7.2.1"
    )]
    pub orifice_opening: f64,
    /// Cracking pressure of the pressure-relief (blow-off) valve in the piston in
    /// compression: the pressure difference across the orifice plate above which the relief
    /// opens beside the orifice while the strut compresses. Used only when the flow gain is
    /// positive.
    #[param(
        default = 1.0e6,
        unit = "Pa",
        range = "[0, 1e9]",
        source = "assumed: no relief in the thesis design (Table 4.7, §7.2.1); inactive at zero flow gain"
    )]
    pub relief_cracking_pressure_pa: f64,
    /// Cracking pressure of the relief valve in rebound (the strut extending): a damper's
    /// compression and rebound valves are separate shims, so the two may differ. Used only
    /// when the flow gain is positive.
    #[param(
        default = 1.0e6,
        unit = "Pa",
        range = "[0, 1e9]",
        source = "assumed: no relief in the thesis design (Table 4.7, §7.2.1); inactive at zero flow gain"
    )]
    pub relief_rebound_cracking_pressure_pa: f64,
    /// Flow gain of the relief valve: its flow per pressure above cracking,
    /// `Q_r = g·(|Δp| − p_crack)` (0 = no relief valve, the thesis unit).
    #[param(
        default = 0.0,
        unit = "m³/(s·Pa)",
        range = "[0, 1e-3]",
        source = "thesis Table 4.7, §7.2.1: the thesis strut has no relief valve"
    )]
    pub relief_flow_gain_m3_per_s_pa: f64,
    /// Linearisation point a of eq. H.9-H.15.
    #[param(
        default = 0.0,
        unit = "m",
        range = "[-0.1, 0.1]",
        source = "assumed: thesis code not published"
    )]
    pub thesis_linearisation_point_m: f64,
    /// Trend-line fit range ±v of eq. H.24-H.35.
    #[param(
        default = 2.0,
        unit = "m/s",
        range = "(0, 100]",
        source = "assumed: VelSetUp.mdl not published"
    )]
    pub thesis_fit_velocity_max_m_s: f64,
    /// Samples n of the trend-line fits.
    #[param(default = 1001, unit = "-", range = "[2, 1e6]", source = "assumed")]
    pub thesis_fit_samples: usize,
}

/// Vehicle-level values (thesis §2.4, Table 5.1; SPEC §1). Ranges are those of the
/// configuration schema; cross-checks (e.g. the CG above the wheel centre) are the
/// full-vehicle twin's (`sdu_sim::vehicle::VehicleTwinParams::validate`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct VehicleParams {
    /// Maximum vehicle mass including payload.
    #[param(
        default = 1000.0,
        unit = "kg",
        range = "(0, 100000]",
        source = "thesis §2.4 obj. 1"
    )]
    pub mass_kg: f64,
    /// Maximum travel speed.
    #[param(
        default = 1.3,
        unit = "m/s",
        range = "(0, 10]",
        source = "thesis Table 5.1"
    )]
    pub max_speed_m_s: f64,
    /// Time to accelerate from 0 to max speed.
    #[param(
        default = 2.0,
        unit = "s",
        range = "(0, 600]",
        source = "thesis Table 5.1"
    )]
    pub accel_time_s: f64,
    /// Front-rear wheel distance.
    #[param(default = 1.2, unit = "m", range = "[0.01, 20]", source = "assumed")]
    pub wheelbase_m: f64,
    /// Left-right wheel distance.
    #[param(default = 0.8, unit = "m", range = "[0.01, 20]", source = "assumed")]
    pub track_m: f64,
    /// Centre of gravity above the floor.
    #[param(default = 0.4, unit = "m", range = "[0, 10]", source = "assumed")]
    pub cg_height_m: f64,
    /// CG ahead of the centre of the wheel rectangle (full-vehicle twin).
    #[param(
        default = 0.0,
        unit = "m",
        range = "[-10, 10]",
        source = "assumed: centred load"
    )]
    pub cg_offset_x_m: f64,
    /// CG left of the centre of the wheel rectangle (full-vehicle twin).
    #[param(
        default = 0.0,
        unit = "m",
        range = "[-10, 10]",
        source = "assumed: centred load"
    )]
    pub cg_offset_y_m: f64,
    /// Length of the inertia box.
    #[param(default = 1.6, unit = "m", range = "(0, 20]", source = "assumed")]
    pub body_length_m: f64,
    /// Width of the inertia box.
    #[param(default = 1.0, unit = "m", range = "(0, 20]", source = "assumed")]
    pub body_width_m: f64,
    /// Height of the inertia box.
    #[param(default = 0.6, unit = "m", range = "(0, 20]", source = "assumed")]
    pub body_height_m: f64,
    /// Roller-axis slip velocity at which the traction reaches tanh(1) of mu·N.
    #[param(
        default = 0.02,
        unit = "m/s",
        range = "(0, 1]",
        source = "assumed: stiff polyurethane roller"
    )]
    pub slip_reference_velocity_m_s: f64,
    /// Speed over which the rolling resistance builds up from zero at rest.
    #[param(default = 0.01, unit = "m/s", range = "(0, 1]", source = "assumed")]
    pub rolling_smoothing_velocity_m_s: f64,
    /// Traction utilisation |F|/(mu·N) from which a wheel is reported as slipping.
    #[param(default = 0.95, unit = "-", range = "(0, 1]", source = "assumed")]
    pub slip_utilisation: f64,
}

impl VehicleParams {
    /// Yaw inertia of the whole vehicle about its CG \[kg·m²\]: a uniform box of the
    /// inertia box's length and width, `m·(l² + w²)/12` (SPEC §1, assumed) — the
    /// full-vehicle twin's and the design tools' rotation.
    pub fn yaw_inertia_kg_m2(&self) -> f64 {
        box_yaw_inertia_kg_m2(self.mass_kg, self.body_length_m, self.body_width_m)
    }
}

/// Yaw inertia of a uniform box of mass `mass_kg`, length and width \[kg·m²\]: `m·(l² + w²)/12`.
pub fn box_yaw_inertia_kg_m2(mass_kg: f64, length_m: f64, width_m: f64) -> f64 {
    mass_kg * (length_m * length_m + width_m * width_m) / 12.0
}

/// The mecanum wheel of one unit and its contact with the floor.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WheelParams {
    /// Mecanum wheel radius.
    #[param(
        default = 0.095,
        key = "wheel_radius_m",
        unit = "m",
        range = "[0.01, 1]",
        source = "thesis §5, Table 5.1"
    )]
    pub radius_m: f64,
    /// Spin inertia of the mecanum wheel (hub + rollers) about its axle.
    #[param(
        default = 0.02,
        key = "wheel_inertia_kg_m2",
        unit = "kg·m²",
        range = "[0, 100]",
        source = "assumed: ≈ 4.4 kg disc of r = 0.095 m"
    )]
    pub inertia_kg_m2: f64,
    /// Static friction coefficient wheel-concrete.
    #[param(default = 0.7, unit = "-", range = "(0, 3]", source = "thesis App. I")]
    pub static_friction: f64,
    /// Rolling resistance coefficient wheel-concrete.
    #[param(
        default = 0.06,
        unit = "-",
        range = "[0, 1]",
        source = "thesis Table 5.1, App. I"
    )]
    pub rolling_friction: f64,
}

/// The drive train of one unit: HPM3000B motor and worm gearbox (thesis App. Q, R).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DrivetrainParams {
    /// Motor supply voltage.
    #[param(
        default = 48.0,
        key = "motor.voltage_v",
        unit = "V",
        range = "(0, 1000]",
        source = "thesis App. Q"
    )]
    pub motor_voltage_v: f64,
    /// Motor rotor inertia.
    #[param(
        default = 1.0e-3,
        key = "motor.rotor_inertia_kg_m2",
        unit = "kg·m²",
        range = "[0, 10]",
        source = "assumed: App. Q gives none; typical of a 3 kW BLDC motor"
    )]
    pub motor_rotor_inertia_kg_m2: f64,
    /// Gearbox reduction ratio.
    #[param(
        default = 20.0,
        key = "gearbox.ratio",
        unit = "-",
        range = "[0.01, 1000]",
        source = "thesis App. R"
    )]
    pub gearbox_ratio: f64,
    /// Gearbox efficiency.
    #[param(
        default = 0.82,
        key = "gearbox.efficiency",
        unit = "-",
        range = "(0, 1]",
        source = "thesis App. R"
    )]
    pub gearbox_efficiency: f64,
    /// Gearbox inertia at its input.
    #[param(
        default = 1.07e-4,
        key = "gearbox.inertia_kg_m2",
        unit = "kg·m²",
        range = "[0, 10]",
        source = "thesis App. R Table R.2"
    )]
    pub gearbox_inertia_kg_m2: f64,
    /// Back-driving output speed over which the driving law blends into the back-driving law.
    #[param(
        default = 0.1,
        key = "gearbox.blend_speed_rad_s",
        unit = "rad/s",
        range = "(0, 100]",
        source = "assumed"
    )]
    pub gearbox_blend_speed_rad_s: f64,
    /// VEC200 throttle input full scale.
    #[param(
        default = 5.0,
        key = "controller.throttle_max_v",
        unit = "V",
        range = "[0.05, 5]",
        source = "thesis §7.3.1, App. Q"
    )]
    pub controller_throttle_max_v: f64,
    /// VEC200 current limit, as the motor torque it allows at full throttle (the throttle's
    /// full scale then commands this torque; the brakes are held to it too).
    #[param(
        default = 14.2,
        key = "controller.torque_limit_n_m",
        unit = "N·m",
        range = "(0, 1000]",
        source = "thesis App. Q Table Q.2: the HPM3000B's highest tested torque (the thesis unit sets no lower limit)"
    )]
    pub controller_torque_limit_n_m: f64,
    /// A spring-applied (power-off) parking brake on the motor shaft: applied while the
    /// VEC200 is unpowered (e-lock off), released while it is powered.
    #[param(
        default = false,
        key = "parking_brake.fitted",
        source = "thesis unit: none"
    )]
    pub parking_brake_fitted: bool,
    /// Parking-brake torque at the motor shaft (dynamic, while slipping).
    #[param(
        default = 2.0,
        key = "parking_brake.torque_n_m",
        unit = "N·m",
        range = "[0, 100]",
        source = "assumed: 40 N·m at the wheel through 1:20, below the gearbox's 61.53 N·m; 0.65 m/s² at 1000 kg needs 0.77 N·m per motor (docs/improved-unit.md, Stopping)"
    )]
    pub parking_brake_torque_n_m: f64,
}
