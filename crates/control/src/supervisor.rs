//! The unit supervisor state machine.
//!
//! | from | to | when |
//! |---|---|---|
//! | Init | Ready | the plunger is homed (or cannot be: stepper alarm) |
//! | Ready | Running / Degraded | run requested and reaction ≤ warn / = degrade |
//! | Running ↔ Degraded | | reaction changes between ≤ warn and degrade |
//! | Running, Degraded | Stopping | run request cleared, or reaction = controlled stop |
//! | Stopping | Stopped | the wheel is at rest and its target is zero |
//! | Stopping, Stopped | Running / Degraded | run requested and reaction ≤ degrade again |
//! | any but Fault | Fault | reaction = immediate stop |
//! | Fault | Ready | reset, and no immediate-stop fault active |
//!
//! (The diagram is in `docs/controller.md`.)
//!
//! - Every state goes to **Fault** on an immediate-stop reaction. Fault is a latch of its
//!   own: it is left only by a reset once no immediate-stop fault is active, and it goes to
//!   **Ready**, never straight to motion.
//! - `run` is the vehicle's run request: set by a start request, cleared by a stop
//!   request, by every reset and by any immediate stop (so an e-stop never restarts by
//!   itself, ISO 3691-4 §4.1.14 in spirit).
//! - A self-clearing controlled-stop fault (command timeout) resumes from **Stopped** /
//!   **Stopping** once it clears, because `run` is still set; the twist then ramps up from
//!   zero under the acceleration limit.

use crate::fault::Reaction;

/// Unit supervisor states.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UnitState {
    /// Power-up: homing the plunger; motor held.
    Init,
    /// Homed, damping and levelling active, motor held; waiting for a run request.
    Ready,
    /// Driving, full function.
    Running,
    /// Driving under a degrade reaction (speed limit; fail-safe damping on a faulty unit).
    Degraded,
    /// Controlled stop in progress (twist ramping to zero).
    Stopping,
    /// At rest after a stop; motor held with brake LOW.
    Stopped,
    /// Immediate stop: throttle 0, brake HIGH, e-lock off. Needs a reset.
    Fault,
}

impl UnitState {
    /// A short snake_case name.
    pub const fn name(self) -> &'static str {
        match self {
            UnitState::Init => "init",
            UnitState::Ready => "ready",
            UnitState::Running => "running",
            UnitState::Degraded => "degraded",
            UnitState::Stopping => "stopping",
            UnitState::Stopped => "stopped",
            UnitState::Fault => "fault",
        }
    }

    /// True in the states in which the wheel is driven.
    pub const fn drives(self) -> bool {
        matches!(
            self,
            UnitState::Running | UnitState::Degraded | UnitState::Stopping
        )
    }

    /// Severity for aggregating units into a vehicle state (higher = worse).
    pub const fn severity(self) -> u8 {
        match self {
            UnitState::Running => 0,
            UnitState::Degraded => 1,
            UnitState::Ready => 2,
            UnitState::Stopped => 3,
            UnitState::Stopping => 4,
            UnitState::Init => 5,
            UnitState::Fault => 6,
        }
    }
}

/// What the transition function looks at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SupervisorInputs {
    /// The effective reaction: the worst of the unit's own faults and the vehicle's.
    pub reaction: Reaction,
    /// Init may end: the plunger is homed, or homing is impossible (stepper faulted).
    pub init_done: bool,
    /// The vehicle's run request.
    pub run: bool,
    /// A reset request this tick (edge).
    pub reset: bool,
    /// The wheel is at rest and its target is zero.
    pub at_rest: bool,
}

/// The next state.
pub fn next_state(state: UnitState, i: &SupervisorInputs) -> UnitState {
    use UnitState::*;
    let stop_now = i.reaction >= Reaction::ImmediateStop;
    let may_drive = i.run && i.reaction <= Reaction::Degrade;
    let driving = if i.reaction == Reaction::Degrade {
        Degraded
    } else {
        Running
    };
    match state {
        Fault => {
            if i.reset && !stop_now {
                Ready
            } else {
                Fault
            }
        }
        _ if stop_now => Fault,
        Init => {
            if i.init_done {
                Ready
            } else {
                Init
            }
        }
        Ready => {
            if may_drive {
                driving
            } else {
                Ready
            }
        }
        Running | Degraded => {
            if may_drive {
                driving
            } else {
                Stopping
            }
        }
        Stopping => {
            if may_drive {
                driving
            } else if i.at_rest {
                Stopped
            } else {
                Stopping
            }
        }
        Stopped => {
            if may_drive {
                driving
            } else {
                Stopped
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use UnitState::*;

    fn inp(reaction: Reaction, run: bool) -> SupervisorInputs {
        SupervisorInputs {
            reaction,
            init_done: true,
            run,
            reset: false,
            at_rest: false,
        }
    }

    /// Every state, in declaration order.
    const ALL: [UnitState; 7] = [Init, Ready, Running, Degraded, Stopping, Stopped, Fault];

    #[test]
    fn names_are_the_snake_case_variant_names() {
        extern crate std;
        use std::format;
        for s in ALL {
            assert_eq!(s.name(), format!("{s:?}").to_lowercase());
        }
    }

    #[test]
    fn only_running_degraded_and_stopping_drive_the_wheel() {
        // The state docs: Init, Ready and Stopped hold the motor, Fault is an immediate
        // stop; Running and Degraded drive, Stopping drives the twist down to zero.
        for s in [Init, Ready, Stopped, Fault] {
            assert!(!s.drives(), "{s:?} holds the motor");
        }
        for s in [Running, Degraded, Stopping] {
            assert!(s.drives(), "{s:?} drives");
        }
    }

    #[test]
    fn severity_orders_the_states_from_running_to_fault() {
        // The vehicle reports its worst unit: a fault anywhere is a vehicle fault, a unit
        // still homing keeps the vehicle in Init, a unit stopping outweighs one stopped,
        // a stopped or waiting unit outweighs a driving one, degraded outweighs running.
        let worse = [Running, Degraded, Ready, Stopped, Stopping, Init, Fault];
        for w in worse.windows(2) {
            assert!(
                w[0].severity() < w[1].severity(),
                "{:?} is milder than {:?}",
                w[0],
                w[1]
            );
        }
    }

    #[test]
    fn nominal_path() {
        let i = inp(Reaction::None, false);
        assert_eq!(
            next_state(
                Init,
                &SupervisorInputs {
                    init_done: false,
                    ..i
                }
            ),
            Init
        );
        assert_eq!(next_state(Init, &i), Ready);
        assert_eq!(next_state(Ready, &i), Ready);
        assert_eq!(next_state(Ready, &inp(Reaction::Warn, true)), Running);
        assert_eq!(next_state(Running, &inp(Reaction::Degrade, true)), Degraded);
        assert_eq!(next_state(Degraded, &inp(Reaction::None, true)), Running);
        assert_eq!(next_state(Running, &inp(Reaction::None, false)), Stopping);
        assert_eq!(next_state(Stopping, &inp(Reaction::None, false)), Stopping);
        let rest = SupervisorInputs {
            at_rest: true,
            ..inp(Reaction::ControlledStop, true)
        };
        assert_eq!(next_state(Stopping, &rest), Stopped);
        assert_eq!(next_state(Stopped, &rest), Stopped);
        assert_eq!(next_state(Stopped, &inp(Reaction::None, true)), Running);
    }

    #[test]
    fn fault_latches_until_reset_and_goes_to_ready() {
        for s in [Init, Ready, Running, Degraded, Stopping, Stopped] {
            assert_eq!(next_state(s, &inp(Reaction::ImmediateStop, true)), Fault);
        }
        // Cause gone, run still requested: stays in Fault without a reset.
        assert_eq!(next_state(Fault, &inp(Reaction::None, true)), Fault);
        let reset = SupervisorInputs {
            reset: true,
            ..inp(Reaction::None, true)
        };
        assert_eq!(next_state(Fault, &reset), Ready);
        // A reset while the cause is present does nothing.
        let reset_present = SupervisorInputs {
            reset: true,
            ..inp(Reaction::ImmediateStop, false)
        };
        assert_eq!(next_state(Fault, &reset_present), Fault);
    }
}
