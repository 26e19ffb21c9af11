//! The oleo strut at rest over a range of loads (`sdu strut static`): the ride height and
//! the gas pressure each load gives with one gas charge, and the charge each load needs for a
//! target ride height (ideal gas, at rest; `sdu_model::strut::ActuatedOleo::at_rest`).
//!
//! Why here and not in the command: an AGV engineer asks "what does this unit do under
//! 150 to 350 kg" of the twin's strut, the one the SIL and the HIL load; the answer is the
//! model's, and a study (a sweep over charges, the optimiser) asks it too.

use sdu_model::UnitParams;
use sdu_model::strut::ActuatedOleo;
pub use sdu_model::strut::actuated::RestStop;

/// The largest gas charge accepted \[kg\] (the thesis strut holds about 0.001 kg; assumed:
/// a thousand times that is no strut of this size).
pub const MAX_GAS_CHARGE_KG: f64 = 1.0;

/// One load at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RideHeightRow {
    /// Sprung load per unit \[kg\].
    pub load_kg: f64,
    /// Ride height: absolute stroke from full extension \[m\].
    pub ride_height_m: f64,
    /// At an end stop (the gas cannot hold the strut in its stroke), or none.
    pub stop: Option<RestStop>,
    /// Gas pressure, gauge \[Pa\].
    pub gas_pressure_gauge_pa: f64,
    /// The gas charge that gives the target ride height under this load \[kg\].
    pub gas_mass_for_target_kg: f64,
}

/// The strut at rest under each load.
#[derive(Clone, Debug, PartialEq)]
pub struct RideHeightTable {
    /// The gas charge evaluated \[kg\].
    pub gas_charge_kg: f64,
    /// The load the configured charge is sized for (`unit.sprung_mass_kg`) \[kg\].
    pub charged_for_load_kg: f64,
    /// The ride height it is sized for (`strut.oleo.static_stroke_m`) \[m\].
    pub charged_ride_height_m: f64,
    /// The target ride height of the last column \[m\].
    pub target_ride_height_m: f64,
    /// One row per load, in the order given.
    pub rows: Vec<RideHeightRow>,
}

/// Why the table cannot be made.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum RideHeightError {
    /// The target ride height is outside the stroke.
    #[error("a ride height of {target_m} m is outside the stroke, 0 ..= {stroke_max_m} m")]
    TargetOutsideStroke {
        /// The target \[m\].
        target_m: f64,
        /// The stroke (`strut.oleo.stroke_max_m`) \[m\].
        stroke_max_m: f64,
    },
    /// The gas charge is not a positive mass up to [`MAX_GAS_CHARGE_KG`].
    #[error("a gas charge of {charge_kg} kg: allowed 0 < value <= {MAX_GAS_CHARGE_KG} kg")]
    GasCharge {
        /// The charge \[kg\].
        charge_kg: f64,
    },
}

/// The unit's strut at rest under each of `loads_kg` (sprung mass per unit), with the gas
/// charge `charge_kg` (none: the configured one, sized for `unit.sprung_mass_kg` at
/// `strut.oleo.static_stroke_m`), and the charge each load needs for `target_m` (none: the
/// configured static stroke).
pub fn ride_height_table(
    p: &UnitParams,
    loads_kg: &[f64],
    target_m: Option<f64>,
    charge_kg: Option<f64>,
) -> Result<RideHeightTable, RideHeightError> {
    let target = target_m.unwrap_or(p.oleo.static_stroke_m);
    if !(target.is_finite() && target >= 0.0 && target <= p.oleo.stroke_max_m) {
        return Err(RideHeightError::TargetOutsideStroke {
            target_m: target,
            stroke_max_m: p.oleo.stroke_max_m,
        });
    }
    // The strut's load from a sprung mass: through the arm's motion ratio.
    let load_n = |m: f64| m * p.gravity_m_s2 / p.motion_ratio;
    let strut = ActuatedOleo::new(
        &p.oleo,
        &p.oil,
        &crate::concept::pneumatic_params(p),
        load_n(p.sprung_mass_kg),
        p.atmosphere_abs_pa,
    );
    let charge = match charge_kg {
        None => strut.initial_gas_mass_kg(),
        Some(m) if m.is_finite() && m > 0.0 && m <= MAX_GAS_CHARGE_KG => m,
        Some(m) => return Err(RideHeightError::GasCharge { charge_kg: m }),
    };
    let rows = loads_kg
        .iter()
        .map(|&m| {
            let w = load_n(m);
            let rest = strut.at_rest(w, charge);
            RideHeightRow {
                load_kg: m,
                ride_height_m: rest.ride_height_m,
                stop: rest.stop,
                gas_pressure_gauge_pa: rest.gas_pressure_gauge_pa,
                gas_mass_for_target_kg: strut.gas_mass_for_stroke_kg(w, target),
            }
        })
        .collect();
    Ok(RideHeightTable {
        gas_charge_kg: charge,
        charged_for_load_kg: p.sprung_mass_kg,
        charged_ride_height_m: p.oleo.static_stroke_m,
        target_ride_height_m: target,
        rows,
    })
}
