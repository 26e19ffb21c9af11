//! The world's script: what happens to the vehicle and around it at which time (buttons,
//! the navigation's commands, a load change, injected faults). The rig splits it: the
//! plant's actions go to the plant ([`crate::plant::PlantIo`]), the others are the
//! commands the controller polls ([`crate::rig::Navigation`]).

use sdu_control::drive::Twist;
use sdu_control::fault::Vec200Fault;
use sdu_sim::vehicle::Corner;

/// Something the script does at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// Press start (one rising edge).
    Start,
    /// Press stop.
    Stop,
    /// Press fault reset.
    Reset,
    /// Open (`true`) or close the e-stop chain.
    EStop(bool),
    /// The navigation's twist command from now on (sent every command period).
    Command(Twist),
    /// The command link is lost (`true`) or back.
    CommandsLost(bool),
    /// Set the payload change (mass added at the body CG) \[kg\].
    Payload(f64),
    /// Break a corner's pot wire.
    PotWireBreak(Corner),
    /// A motor-controller fault at a corner.
    MotorFault {
        /// Where.
        corner: Corner,
        /// What the LED blinks.
        fault: Vec200Fault,
        /// Survives a power cycle.
        permanent: bool,
    },
    /// A corner's accelerometer signal is lost.
    AccelLost(Corner),
    /// A corner's valves stick closed.
    ValvesStuck(Corner),
}

/// An action at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scheduled {
    /// When \[s\].
    pub t_s: f64,
    /// What.
    pub action: Action,
}

impl Scheduled {
    /// `action` at `t_s`.
    pub const fn at(t_s: f64, action: Action) -> Self {
        Self { t_s, action }
    }
}

impl Action {
    /// Whether it acts on the plant (the twin and its hardware: load, wire breaks, motor
    /// faults, lost sensors, stuck valves), not on the controller's inputs (buttons, the
    /// e-stop chain, the navigation's commands).
    pub const fn acts_on_plant(&self) -> bool {
        matches!(
            self,
            Action::Payload(_)
                | Action::PotWireBreak(_)
                | Action::MotorFault { .. }
                | Action::AccelLost(_)
                | Action::ValvesStuck(_)
        )
    }
}
