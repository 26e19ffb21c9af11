//! The design reports (`sdu_design`) with the strut pressures the physical method needs
//! from a simulation: `sdu-design` knows no simulator, so the oleo bump run (`sdu-sim`) that
//! feeds the pressure checks is made here, for `sdu design` and the engineering report alike.

use sdu_design::{Calc, DesignData, DesignInputs, External, Method, Report};
use sdu_model::UnitParams;
use sdu_sim::{Concept, Form, FrameKind, RunSpec, SimError};

/// Which design reports to compute, and how.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignRequest {
    /// The calculations, in document order.
    pub calcs: Vec<Calc>,
    /// The method.
    pub method: Method,
    /// Physical `checks` / `stepper`: run the oleo bump simulation for the strut's peak
    /// pressures (else the static pressure stands in for them).
    pub simulate_bump: bool,
}

impl DesignRequest {
    /// Every calculation, default method, with the bump simulation: what `sdu design all`
    /// computes when given nothing else, and what the engineering report shows.
    pub fn all() -> Self {
        Self {
            calcs: Calc::ALL.to_vec(),
            method: Method::default(),
            simulate_bump: true,
        }
    }

    /// Whether these reports need the bump simulation.
    pub fn needs_simulation(&self) -> bool {
        self.method == Method::Physical
            && self.simulate_bump
            && self
                .calcs
                .iter()
                .any(|c| matches!(c, Calc::Checks | Calc::Stepper))
    }
}

/// Why the design reports could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum DesignRunError {
    /// The bump simulation for the strut pressures failed.
    #[error("bump simulation for the pressure check")]
    Simulation(#[source] SimError),
    /// A calculation rejected its inputs.
    #[error(transparent)]
    Design(#[from] sdu_design::DesignError),
}

/// The oleo strut's peak pressures over the thesis bump (physical form, 2-DOF, at the
/// vehicle's top speed, 1 s).
pub fn bump_pressures(p: &UnitParams) -> Result<External, SimError> {
    let mut spec = RunSpec::thesis_bump(Concept::Oleo, Form::Physical, FrameKind::TwoDof);
    spec.speed_m_s = p.vehicle.max_speed_m_s;
    spec.duration_s = 1.0;
    let r = sdu_sim::simulate(p, &spec)?;
    Ok(External {
        strut_peak_gas_pressure_gauge_pa: r.metrics.max_gas_pressure_bar.map(|b| b * 1e5),
        strut_peak_oil_pressure_gauge_pa: r.metrics.max_pressure_bar.map(|b| b * 1e5),
    })
}

/// The reports `request` asks for, from the design inputs, the unit (for the bump
/// simulation) and the design tables.
pub fn compute(
    request: &DesignRequest,
    inputs: &DesignInputs,
    unit: &UnitParams,
    data: &DesignData,
) -> Result<Vec<Report>, DesignRunError> {
    let ext = if request.needs_simulation() {
        bump_pressures(unit).map_err(DesignRunError::Simulation)?
    } else {
        External::default()
    };
    request
        .calcs
        .iter()
        .map(|&c| Ok(sdu_design::run(c, request.method, inputs, data, &ext)?))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_physical_pressure_checks_need_the_simulation() {
        let all = DesignRequest::all();
        assert!(all.needs_simulation());
        let thesis = DesignRequest {
            method: Method::Thesis,
            ..all.clone()
        };
        assert!(!thesis.needs_simulation());
        let drive = DesignRequest {
            calcs: vec![Calc::Drive],
            ..all.clone()
        };
        assert!(!drive.needs_simulation());
        let static_pressure = DesignRequest {
            simulate_bump: false,
            ..all
        };
        assert!(!static_pressure.needs_simulation());
    }
}
