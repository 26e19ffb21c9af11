//! The whole vehicle's I/O as a control loop uses it (ros2_control's hardware interface):
//! every unit's frame and the vehicle words read at once ([`Frame`]), every output written
//! at once, behind one small trait ([`VehicleIo`]) that the real link (`sdu-io`'s Modbus
//! client), the software-in-the-loop plant and the tests implement. A failure is no error
//! here: it is in the frames (`io_errors`, fail-safe values) and in the link's counters.

use crate::{PlcLink, UnitInputs, UnitOutputs};

/// The vehicle-level inputs the PLC serves beside the units': the operator panel and the
/// safety relay.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PanelInputs {
    /// The e-stop chain is open.
    pub estop_open: bool,
    /// Start request.
    pub start: bool,
    /// Stop request.
    pub stop: bool,
    /// Fault reset request.
    pub reset: bool,
}

/// One read of the whole vehicle's inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The four units' frames, FL, FR, RL, RR.
    pub units: [UnitInputs; 4],
    /// The operator panel and the safety relay.
    pub panel: PanelInputs,
    /// The PLC's evidence about the link.
    pub plc: PlcLink,
    /// The inputs are not this tick's (the link bridged a lost read): hold the outputs.
    pub held: bool,
    /// A new frame (false: the last one again, from an I/O that exchanges at its own rate,
    /// `sdu_runtime::IoTask`); the controller takes no repeated sample.
    pub fresh: bool,
}

impl Frame {
    /// A fresh, healthy frame of four units at rest at `pot_v` (no accelerometer, no
    /// alarm, zero counts), the panel idle and the PLC link healthy: what a test I/O or a
    /// bench reads when nothing happens.
    pub fn at_rest(pot_v: f64) -> Self {
        Self {
            units: [UnitInputs::at_rest(pot_v); 4],
            panel: PanelInputs::default(),
            plc: PlcLink::HEALTHY,
            held: false,
            fresh: true,
        }
    }
}

/// The vehicle's I/O as the loop uses it: all inputs at once, all outputs at once. A
/// failure is not an error here: it is in the frames (`io_errors`, fail-safe values).
pub trait VehicleIo {
    /// Read every input.
    fn read(&mut self) -> Frame;
    /// Write every output.
    fn write(&mut self, outputs: &[UnitOutputs; 4]);
    /// The link's counters (an I/O without a link: all zero, connected).
    fn link(&self) -> LinkCounters {
        LinkCounters {
            connected: true,
            ..LinkCounters::default()
        }
    }
    /// The link's last failure, as text.
    fn last_error(&self) -> Option<&str> {
        None
    }
    /// Return once every output written so far has reached the I/O (an I/O that writes on
    /// a thread of its own waits for it; the others have written already).
    fn flush(&mut self) {}
}

/// The counters of a link, as the loop reports them with each tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkCounters {
    /// Connected now.
    pub connected: bool,
    /// Failed exchanges so far (bridged ones included).
    pub failures: u64,
    /// Of them, bridged.
    pub bridged: u64,
    /// Connections reopened.
    pub reconnects: u64,
}
