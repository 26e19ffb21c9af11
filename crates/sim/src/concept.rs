//! Selecting a spring-damper concept and model form, and building its strut model.

use sdu_model::UnitParams;
use sdu_model::strut::*;
use serde::Serialize;

/// The five spring-damper concepts of thesis §4.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Concept {
    /// (a) Coil-over: linear spring and damper (§4.2, App. A).
    Coilover,
    /// (b) Air spring + damper (§4.3, App. A–C).
    Airspring,
    /// (c) Servo-actuated spring (§4.4, App. D).
    Servo,
    /// (d) Hydro-pneumatic (§4.5, App. F).
    Hydropneumatic,
    /// (e) Oleo-pneumatic strut (§4.6, App. H).
    Oleo,
}

impl Concept {
    /// All five, in thesis order.
    pub const ALL: [Concept; 5] = [
        Concept::Coilover,
        Concept::Airspring,
        Concept::Servo,
        Concept::Hydropneumatic,
        Concept::Oleo,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Concept::Coilover => "coilover",
            Concept::Airspring => "airspring",
            Concept::Servo => "servo",
            Concept::Hydropneumatic => "hydropneumatic",
            Concept::Oleo => "oleo",
        }
    }

    /// The thesis section describing the concept.
    pub fn thesis_section(self) -> &'static str {
        match self {
            Concept::Coilover => "§4.2",
            Concept::Airspring => "§4.3",
            Concept::Servo => "§4.4",
            Concept::Hydropneumatic => "§4.5",
            Concept::Oleo => "§4.6",
        }
    }

    /// Whether the concept has a gas/oil pressure to report.
    pub fn has_pressure(self) -> bool {
        matches!(
            self,
            Concept::Airspring | Concept::Hydropneumatic | Concept::Oleo
        )
    }
}

impl core::str::FromStr for Concept {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Concept::ALL
            .into_iter()
            .find(|c| c.name() == s.trim().to_ascii_lowercase())
            .ok_or_else(|| {
                format!(
                    "unknown concept `{s}`; allowed: {}",
                    Concept::ALL.map(Concept::name).join(", ")
                )
            })
    }
}

/// Model form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Form {
    /// Equations exactly as published (linearisations, trend lines, errors included).
    Thesis,
    /// Our best nonlinear physics (default).
    Physical,
}

impl Form {
    /// Both, the published form first.
    pub const ALL: [Form; 2] = [Form::Thesis, Form::Physical];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Form::Thesis => "thesis",
            Form::Physical => "physical",
        }
    }
}

impl core::str::FromStr for Form {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let name = s.trim().to_ascii_lowercase();
        Form::ALL
            .into_iter()
            .find(|f| f.name() == name)
            .ok_or_else(|| {
                format!(
                    "unknown form `{s}`; allowed: {}",
                    Form::ALL.map(Form::name).join(", ")
                )
            })
    }
}

/// A built strut model (enum dispatch keeps the right-hand side monomorphic and allocation-free).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StrutModel {
    /// Linear spring-damper (coil-over both forms; air spring thesis form).
    Linear(LinearStrut),
    /// SK 37-8 table air spring.
    Airspring(AirspringPhysical),
    /// Servo, thesis form.
    ServoThesis(ServoThesis),
    /// Servo, physical form.
    ServoPhysical(ServoPhysical),
    /// Hydro-pneumatic, thesis form.
    HydroThesis(HydroThesis),
    /// Hydro-pneumatic, physical form.
    HydroPhysical(HydroPhysical),
    /// Oleo, thesis form.
    OleoThesis(OleoThesis),
    /// Oleo, physical form: the actuated plant (gas mass state, valves, plunger).
    OleoPhysical(ActuatedOleo),
}

impl StrutModel {
    /// Build the strut of `concept` in `form` for the unit `p`.
    pub fn build(
        concept: Concept,
        form: Form,
        p: &UnitParams,
    ) -> Result<Self, sdu_model::ModelError> {
        let w = p.sprung_mass_kg * p.gravity_m_s2 / p.motion_ratio;
        Ok(match (concept, form) {
            (Concept::Coilover, _) => StrutModel::Linear(LinearStrut::new(&p.coilover)),
            (Concept::Airspring, Form::Thesis) => StrutModel::Linear(LinearStrut {
                stiffness_n_per_m: p.airspring.stiffness_n_per_m,
                damping_n_s_per_m: p.airspring.damping_n_s_per_m,
            }),
            (Concept::Airspring, Form::Physical) => StrutModel::Airspring(AirspringPhysical::new(
                &p.airspring,
                w,
                p.atmosphere_abs_pa,
            )?),
            (Concept::Servo, Form::Thesis) => StrutModel::ServoThesis(ServoThesis { p: p.servo }),
            (Concept::Servo, Form::Physical) => {
                StrutModel::ServoPhysical(ServoPhysical { p: p.servo })
            }
            (Concept::Hydropneumatic, Form::Thesis) => StrutModel::HydroThesis(HydroThesis::new(
                &p.hydropneumatic,
                &p.oil,
                w,
                p.gravity_m_s2,
            )),
            (Concept::Hydropneumatic, Form::Physical) => {
                StrutModel::HydroPhysical(HydroPhysical::new(
                    &p.hydropneumatic,
                    &p.oil,
                    w,
                    p.gravity_m_s2,
                    p.atmosphere_abs_pa,
                ))
            }
            (Concept::Oleo, Form::Thesis) => {
                StrutModel::OleoThesis(OleoThesis::new(&p.oleo, &p.oil, w))
            }
            (Concept::Oleo, Form::Physical) => StrutModel::OleoPhysical(ActuatedOleo::new(
                &p.oleo,
                &p.oil,
                &pneumatic_params(p),
                w,
                p.atmosphere_abs_pa,
            )),
        })
    }
}

impl StrutModel {
    /// The actuated oleo plant, when this is one (valves and plunger can be driven).
    pub fn actuated_mut(&mut self) -> Option<&mut ActuatedOleo> {
        match self {
            StrutModel::OleoPhysical(a) => Some(a),
            _ => None,
        }
    }
    /// The actuated oleo plant, read-only.
    pub fn actuated(&self) -> Option<&ActuatedOleo> {
        match self {
            StrutModel::OleoPhysical(a) => Some(a),
            _ => None,
        }
    }
}

/// The valves and reservoir of the unit as the plant's pneumatic parameters.
pub fn pneumatic_params(p: &UnitParams) -> PneumaticParams {
    let pn = &p.pneumatics;
    let valve = sdu_model::pneumatics::Iso6358::from_nominal_flow(
        pn.valve_nominal_flow_l_min,
        pn.valve_critical_ratio,
        p.atmosphere_abs_pa,
    );
    PneumaticParams {
        temperature_k: pn.temperature_k,
        fill: valve,
        vent: valve,
        reservoir: sdu_model::pneumatics::Reservoir {
            volume_m3: pn.reservoir_volume_m3,
            temperature_k: pn.temperature_k,
        },
        reservoir_gauge_pa: pn.reservoir_pressure_gauge_pa,
    }
}

/// Static dispatch over the variants (a `&dyn` call would block inlining in the hot RHS).
macro_rules! dispatch {
    ($self:ident, $s:ident => $e:expr) => {
        match $self {
            StrutModel::Linear($s) => $e,
            StrutModel::Airspring($s) => $e,
            StrutModel::ServoThesis($s) => $e,
            StrutModel::ServoPhysical($s) => $e,
            StrutModel::HydroThesis($s) => $e,
            StrutModel::HydroPhysical($s) => $e,
            StrutModel::OleoThesis($s) => $e,
            StrutModel::OleoPhysical($s) => $e,
        }
    };
}

impl Strut for StrutModel {
    fn internal_len(&self) -> usize {
        dispatch!(self, s => s.internal_len())
    }
    fn init_internal(&self, x: &mut [f64]) {
        dispatch!(self, s => s.init_internal(x))
    }
    #[inline]
    fn evaluate(&self, m: StrutMotion, x: &[f64], dx: &mut [f64]) -> StrutForce {
        dispatch!(self, s => s.evaluate(m, x, dx))
    }
    fn static_pressure_gauge_pa(&self) -> Option<f64> {
        dispatch!(self, s => s.static_pressure_gauge_pa())
    }
    fn aux_names(&self) -> [&'static str; 3] {
        dispatch!(self, s => s.aux_names())
    }
    fn events(&self, m: StrutMotion, out: &mut [f64]) -> usize {
        dispatch!(self, s => s.events(m, out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FrameKind;

    #[test]
    fn every_name_of_all_parses_back_in_any_case_and_an_unknown_one_lists_them() {
        for c in Concept::ALL {
            assert_eq!(c.name().parse::<Concept>(), Ok(c));
            assert_eq!(format!(" {} ", c.name().to_uppercase()).parse(), Ok(c));
        }
        for f in Form::ALL {
            assert_eq!(f.name().parse::<Form>(), Ok(f));
        }
        for k in FrameKind::ALL {
            assert_eq!(k.name().to_uppercase().parse::<FrameKind>(), Ok(k));
        }
        assert_eq!(
            "x".parse::<Concept>(),
            Err(
                "unknown concept `x`; allowed: coilover, airspring, servo, hydropneumatic, oleo"
                    .into()
            )
        );
        assert_eq!(
            "x".parse::<Form>(),
            Err("unknown form `x`; allowed: thesis, physical".into())
        );
        assert_eq!(
            "3dof".parse::<FrameKind>(),
            Err("unknown frame `3dof`; allowed: 1dof, 2dof".into())
        );
    }
}
