//! The root of the parameter tree: each section owned by the crate whose domain it is.
//!
//! Nothing is declared here but where each crate's parameters sit: the unit's hardware and
//! the quarter-car models (`sdu-model`), the design tools' ratings and targets
//! (`sdu-design`), the controller's own parameters (`sdu-control`, under `control`), the
//! SIL's world (`sdu-sil`, `sil`), the sensors as built (`sdu-sil`, `plant`) and the
//! controller's real I/O (`sdu-io`, `io`). A key is
//! the path of its field; [`KEYS`](crate::keys) lists them.

use sdu_params::Params;

/// Every parameter of SDU.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct SduParams {
    /// The unit's hardware and the quarter-car models (`unit`, `vehicle`, `strut`, `drive`, ...).
    #[param(group, key = "")]
    pub unit: sdu_model::UnitParams,
    /// The design tools' ratings and targets (`design`, `bearings`, gearbox and controller ratings).
    #[param(group, key = "")]
    pub design: sdu_design::inputs::DesignInputs,
    /// The controller's own parameters.
    #[param(group)]
    pub control: sdu_control::config::ControlParams,
    /// The world around the controller in a SIL run.
    #[param(group)]
    pub sil: sdu_sil::SilParams,
    /// The sensors as built (the controller's calibration is its belief about them).
    #[param(group)]
    pub plant: sdu_sil::PlantParams,
    /// The controller's real I/O: the Modbus TCP link and the PLC's register map.
    #[param(group)]
    pub io: sdu_io::IoParams,
}
