//! Plain parameter structs of the unit, in SI units named in every field.
//!
//! These carry no defaults of their own: the defaults are the thesis unit in the embedded
//! configuration (`configs/thesis-unit.toml`), converted by `sdu-config`. Each field's unit
//! is in its name; meaning and source are documented in the configuration schema (the
//! fields of [`VehicleParams`], [`WheelParams`] and [`DrivetrainParams`] also name their
//! key, default, range and source here).

/// Everything one suspension-drive unit needs for the quarter-car simulations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitParams {
    /// Sprung mass carried by the unit (quarter car) [kg].
    pub sprung_mass_kg: f64,
    /// Unsprung mass: wheel, gearbox, motor, arm [kg].
    pub unsprung_mass_kg: f64,
    /// Gravitational acceleration [m/s²].
    pub gravity_m_s2: f64,
    /// Strut stroke per unit of wheel travel [-].
    pub motion_ratio: f64,
    /// Roller-floor contact of the 2-DOF frame.
    pub roller: RollerParams,
    /// Mecanum wheel: radius, spin inertia, friction (`unit.*` keys).
    pub wheel: WheelParams,
    /// Ambient absolute pressure [Pa].
    pub atmosphere_abs_pa: f64,
    /// Hydraulic oil.
    pub oil: OilParams,
    /// Thesis bump dimensions.
    pub bump: BumpParams,
    /// Concept (a): coil-over.
    pub coilover: LinearStrutParams,
    /// Concept (b): air spring.
    pub airspring: AirspringParams,
    /// Concept (c): servo-actuated spring.
    pub servo: ServoParams,
    /// Concept (d): hydro-pneumatic.
    pub hydropneumatic: HydroParams,
    /// Concept (e): oleo strut.
    pub oleo: OleoParams,
    /// Vehicle-level values (full-vehicle twin, design tools).
    pub vehicle: VehicleParams,
    /// Drive train of one unit: motor, gearbox (`drive.*` keys; the motor's torque table is
    /// `sdu_model::motor::HPM3000B_FULL_THROTTLE`).
    pub drive: DrivetrainParams,
    /// Orifice plunger actuator (stepper + lead screw).
    pub plunger: crate::plunger::PlungerParams,
    /// Ride-height pneumatics (valves, reservoir).
    pub pneumatics: PneumaticsParams,
}

/// Valves and reservoir of the ride-height system (thesis App. T, SPEC §1, §2.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PneumaticsParams {
    /// Standard nominal flow of each valve [l/min ANR].
    pub valve_nominal_flow_l_min: f64,
    /// ISO 6358 critical pressure ratio b [-].
    pub valve_critical_ratio: f64,
    /// Switching-on delay [s].
    pub valve_on_delay_s: f64,
    /// Switching-off delay [s].
    pub valve_off_delay_s: f64,
    /// Valve medium pressure rating, gauge [Pa].
    pub valve_max_pressure_gauge_pa: f64,
    /// Initial reservoir pressure, gauge [Pa].
    pub reservoir_pressure_gauge_pa: f64,
    /// Reservoir volume [m³].
    pub reservoir_volume_m3: f64,
    /// Gas and ambient temperature [K].
    pub temperature_k: f64,
}

/// Roller-floor contact (unilateral spring-damper).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollerParams {
    /// Contact stiffness [N/m].
    pub contact_stiffness_n_per_m: f64,
    /// Contact damping [N·s/m].
    pub contact_damping_n_s_per_m: f64,
}

/// Hydraulic oil properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OilParams {
    /// Density [kg/m³].
    pub density_kg_m3: f64,
    /// Kinematic viscosity [m²/s] (dynamic viscosity μ = ρ·ν).
    pub kinematic_viscosity_m2_s: f64,
}

/// The thesis worst-case bump (Table 4.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BumpParams {
    /// Height [m].
    pub height_m: f64,
    /// Length along the path [m].
    pub length_m: f64,
}

/// A linear spring and viscous damper in parallel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearStrutParams {
    /// Spring rate [N/m].
    pub stiffness_n_per_m: f64,
    /// Damping coefficient [N·s/m].
    pub damping_n_s_per_m: f64,
}

/// Air spring (Continental SK 37-8) with a parallel damper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirspringParams {
    /// Linear rate used by the thesis form [N/m].
    pub stiffness_n_per_m: f64,
    /// Parallel damper [N·s/m].
    pub damping_n_s_per_m: f64,
    /// Static (design) height of the bellows [m].
    pub design_height_m: f64,
    /// Gas polytropic exponent of the physical form [-].
    pub polytropic_exponent: f64,
}

/// Servo-actuated spring (thesis §4.4, App. D, Table 4.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoParams {
    /// Parallel mechanical spring [N/m].
    pub spring_stiffness_n_per_m: f64,
    /// Motor viscous friction B_m [N·m·s/rad].
    pub motor_damping_n_m_s_per_rad: f64,
    /// Rotor inertia J_m [kg·m²].
    pub motor_inertia_kg_m2: f64,
    /// Armature inductance [H].
    pub armature_inductance_h: f64,
    /// Armature resistance [Ω].
    pub armature_resistance_ohm: f64,
    /// Torque constant [N·m/A].
    pub torque_constant_n_m_per_a: f64,
    /// Back-EMF constant [V·s/rad].
    pub back_emf_v_s_per_rad: f64,
    /// Amplifier gain [V/V].
    pub amplifier_gain: f64,
    /// Armature current clamp [A].
    pub current_limit_a: f64,
    /// PLC output saturation ±[V].
    pub plc_voltage_limit_v: f64,
    /// Stroke sensor gain [V/m].
    pub pot_gain_v_per_m: f64,
    /// Pinion radius [m].
    pub pinion_radius_m: f64,
    /// PID proportional gain [-].
    pub kp: f64,
    /// PID integral gain [1/s].
    pub ki: f64,
    /// PID derivative gain [s].
    pub kd: f64,
    /// Derivative filter time constant of the physical form [s].
    pub derivative_filter_time_s: f64,
}

/// Hydro-pneumatic strut (thesis §4.5, App. F, Table 4.6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydroParams {
    /// Air bladder spring constant [N/m].
    pub bladder_stiffness_n_per_m: f64,
    /// Hydraulic cylinder radius [m].
    pub cylinder_radius_m: f64,
    /// Air bladder cylinder radius [m].
    pub bladder_cylinder_radius_m: f64,
    /// Open throttling reservoir radius [m].
    pub reservoir_radius_m: f64,
    /// Pipe l1 length [m].
    pub pipe1_length_m: f64,
    /// Pipe l2 length [m].
    pub pipe2_length_m: f64,
    /// Pipe l1 radius [m].
    pub pipe1_radius_m: f64,
    /// Pipe l2 radius [m].
    pub pipe2_radius_m: f64,
    /// Throttle coefficient R of Δp = R·(ρq)^n, as printed (units of the thesis).
    pub throttle_resistance: f64,
    /// Bladder gas polytropic exponent (physical form) [-].
    pub polytropic_exponent: f64,
}

/// Oleo-pneumatic strut (thesis §4.6, App. H, Table 4.7; SPEC §2.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OleoParams {
    /// Internal radius of the outer cylinder [m].
    pub outer_radius_m: f64,
    /// Internal radius of the inner cylinder = load-bearing and gas area [m].
    pub inner_radius_m: f64,
    /// Gas column length at static load [m].
    pub gas_column_m: f64,
    /// Orifice radius at full opening [m].
    pub orifice_radius_m: f64,
    /// Orifice length [m].
    pub orifice_length_m: f64,
    /// Shock-loss flow-type coefficient α (thesis form) [-].
    pub flow_type_coefficient: f64,
    /// Discharge coefficient Cd (physical form) [-].
    pub discharge_coefficient: f64,
    /// Gas polytropic exponent [-].
    pub polytropic_exponent: f64,
    /// Coulomb seal friction [N].
    pub seal_friction_n: f64,
    /// tanh smoothing velocity of the seal friction [m/s].
    pub friction_smoothing_velocity_m_s: f64,
    /// Usable stroke between the end stops [m].
    pub stroke_max_m: f64,
    /// Stroke at static load [m].
    pub static_stroke_m: f64,
    /// End-stop stiffness [N/m].
    pub end_stop_stiffness_n_per_m: f64,
    /// End-stop damping [N·s/m].
    pub end_stop_damping_n_s_per_m: f64,
    /// Lowest absolute pressure of the load chamber (cavitation) [Pa].
    pub vapour_pressure_abs_pa: f64,
    /// Fixed orifice opening as a fraction of the full area [-].
    pub orifice_opening: f64,
    /// Linearisation point `a` of the thesis gas spring (eq. H.15) [m].
    pub thesis_linearisation_point_m: f64,
    /// Trend-line fit range ±v of the thesis damping terms (eq. H.24-H.57) [m/s].
    pub thesis_fit_velocity_max_m_s: f64,
    /// Samples of the trend-line fits [-].
    pub thesis_fit_samples: usize,
}

/// Vehicle-level values (thesis §2.4, Table 5.1; SPEC §1). Ranges are those of the
/// configuration schema; cross-checks (e.g. the CG above the wheel centre) are the
/// full-vehicle twin's (`sdu_sim::vehicle::VehicleTwinParams::validate`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleParams {
    /// Maximum vehicle mass incl. payload and the four units [kg]: 1000, `vehicle.mass_kg`,
    /// range (0, 1e5]. Thesis §2.4 obj. 1.
    pub mass_kg: f64,
    /// Maximum speed [m/s]: 1.3, `vehicle.max_speed_m_s`, range (0, 20]. Thesis Table 5.1.
    pub max_speed_m_s: f64,
    /// Time 0 -> max speed [s]: 2, `vehicle.accel_time_s`, range (0, 600]. Thesis Table 5.1.
    pub accel_time_s: f64,
    /// Front–rear axle distance [m]: 1.2, `vehicle.wheelbase_m`, range (0, 20]. Assumed
    /// (SPEC §1).
    pub wheelbase_m: f64,
    /// Left–right wheel distance [m]: 0.8, `vehicle.track_m`, range (0, 20]. Assumed (SPEC §1).
    pub track_m: f64,
    /// Height of the vehicle's centre of gravity above the floor [m]: 0.4,
    /// `vehicle.cg_height_m`, range [0, 10]. Assumed.
    pub cg_height_m: f64,
    /// CG ahead of the centre of the wheel rectangle [m]: 0, `vehicle.cg_offset_x_m`, range
    /// [-10, 10]. Assumed (a centred load).
    pub cg_offset_x_m: f64,
    /// CG left of the centre of the wheel rectangle [m]: 0, `vehicle.cg_offset_y_m`, range
    /// [-10, 10]. Assumed (a centred load).
    pub cg_offset_y_m: f64,
    /// Length of the box used for the pitch/roll/yaw inertia [m]: 1.6,
    /// `vehicle.body_length_m`, range (0, 20]. Assumed (SPEC §1).
    pub body_length_m: f64,
    /// Width of the inertia box [m]: 1.0, `vehicle.body_width_m`, range (0, 20]. Assumed.
    pub body_width_m: f64,
    /// Height of the inertia box [m]: 0.6, `vehicle.body_height_m`, range (0, 20]. Assumed.
    pub body_height_m: f64,
    /// Slip velocity along the roller axis at which the traction reaches tanh(1) = 76 % of
    /// μ·N [m/s]: 0.02, `vehicle.slip_reference_velocity_m_s`, range (0, 1]. Assumed (a stiff
    /// polyurethane roller: 96 % of μ·N at 4 cm/s).
    pub slip_reference_velocity_m_s: f64,
    /// Speed over which the rolling resistance builds up from zero at rest [m/s]: 0.01,
    /// `vehicle.rolling_smoothing_velocity_m_s`, range (0, 1]. Assumed
    /// (`F = Crr·N·v/√(v² + v₀²)`, 98 % of Crr·N at 5 cm/s).
    pub rolling_smoothing_velocity_m_s: f64,
    /// Traction utilisation |F|/(μ·N) from which a wheel is reported as slipping [-]: 0.95,
    /// `vehicle.slip_utilisation`, range (0, 1]. Assumed.
    pub slip_utilisation: f64,
}

/// The mecanum wheel of one unit and its contact with the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelParams {
    /// Wheel radius [m]: 0.095, `unit.wheel_radius_m`, range (0, 5]. Thesis §5, Table 5.1
    /// (its "95 mm diameter" is a radius).
    pub radius_m: f64,
    /// Spin inertia of the wheel (hub + rollers) about its axle [kg·m²]: 0.02,
    /// `unit.wheel_inertia_kg_m2`, range [0, 100]. Assumed (≈ 4.4 kg disc of r = 0.095 m).
    pub inertia_kg_m2: f64,
    /// Static friction coefficient wheel–concrete, the friction limit μ of the roller force
    /// [-]: 0.7, `unit.static_friction`, range (0, 3]. Thesis App. I (Table 5.1's 0.07 is a
    /// typo).
    pub static_friction: f64,
    /// Rolling-resistance coefficient wheel–concrete [-]: 0.06, `unit.rolling_friction`, range
    /// [0, 1]. Thesis Table 5.1, App. I.
    pub rolling_friction: f64,
}

/// The drive train of one unit: HPM3000B motor and worm gearbox (thesis App. Q, R).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrivetrainParams {
    /// Motor supply (battery bus) voltage [V]: 48, `drive.motor.voltage_v`, range (0, 1000].
    /// Thesis App. Q.
    pub motor_voltage_v: f64,
    /// Motor rotor inertia [kg·m²]: 1.0e-3, `drive.motor.rotor_inertia_kg_m2`, range [0, 10].
    /// Assumed (App. Q gives none; typical of a 3 kW BLDC motor).
    pub motor_rotor_inertia_kg_m2: f64,
    /// Gearbox reduction ratio, input turns per output turn [-]: 20, `drive.gearbox.ratio`,
    /// range (0, 1e4]. Thesis App. R.
    pub gearbox_ratio: f64,
    /// Gearbox efficiency [-]: 0.82, `drive.gearbox.efficiency`, range (0, 1]. Thesis App. R.
    pub gearbox_efficiency: f64,
    /// Gearbox inertia at its input [kg·m²]: 1.07e-4, `drive.gearbox.inertia_kg_m2`, range
    /// [0, 10]. Thesis App. R Table R.2.
    pub gearbox_inertia_kg_m2: f64,
    /// Back-driving output speed over which the gearbox's driving law blends into the
    /// back-driving law [rad/s]: 0.1, `drive.gearbox.blend_speed_rad_s`, range (0, 100].
    /// Assumed (`sdu_model::motor::Gearbox`).
    pub gearbox_blend_speed_rad_s: f64,
}
