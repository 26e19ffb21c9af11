//! What a run's log reports: the moments an operator or a commissioning engineer needs to
//! see while the daemon runs — the supervisor's state changing, a fault raised or cleared
//! (with its reaction), the link lost, back, reopened — found by comparing each tick with
//! the one before ([`EventWatch`]). Typed here; the CLI renders them (text or JSON lines on
//! stderr), so a test can check what is reported without parsing text.

use crate::runloop::{LinkCounters, TickRecord};
use sdu_control::{FaultCode, FaultSet, Reaction, UnitState};

/// One thing worth a log line.
#[derive(Clone, Debug, PartialEq)]
pub enum RunEvent {
    /// The vehicle's state (the most severe unit state) changed.
    State {
        /// Before.
        from: UnitState,
        /// Now.
        to: UnitState,
    },
    /// A fault became active.
    FaultRaised {
        /// The unit (FL, FR, RL, RR = 0..4), or `None` for a vehicle fault.
        unit: Option<usize>,
        /// Which.
        code: FaultCode,
        /// Its reaction.
        reaction: Reaction,
    },
    /// A fault is no longer active (its condition gone and, if latching, reset).
    FaultCleared {
        /// The unit, or `None`.
        unit: Option<usize>,
        /// Which.
        code: FaultCode,
    },
    /// An exchange failed after good ones (bridged or not).
    LinkLost {
        /// Why (the link's last error).
        error: String,
        /// Whether `io.modbus.hold_s` bridged it.
        bridged: bool,
    },
    /// A tick without a failed exchange after failed ones.
    LinkBack {
        /// Exchanges that failed while it was down.
        failed: u64,
    },
    /// The link reopened its connection.
    Reconnected {
        /// Connections reopened so far.
        count: u64,
    },
}

impl RunEvent {
    /// How loud: `error` for an immediate stop or a lost link, `warn` for other faults and a
    /// bridged loss, `info` for the rest.
    pub fn level(&self) -> &'static str {
        match self {
            RunEvent::FaultRaised { reaction, .. } if *reaction >= Reaction::ImmediateStop => {
                "error"
            }
            RunEvent::FaultRaised { .. } => "warn",
            RunEvent::LinkLost { bridged: false, .. } => "error",
            RunEvent::LinkLost { bridged: true, .. } => "warn",
            RunEvent::State {
                to: UnitState::Fault,
                ..
            } => "error",
            _ => "info",
        }
    }

    /// One line of text.
    pub fn text(&self) -> String {
        let who = |u: &Option<usize>| match u {
            Some(k) => format!(
                "{}.",
                ["fl", "fr", "rl", "rr"].get(*k).copied().unwrap_or("unit")
            ),
            None => String::new(),
        };
        match self {
            RunEvent::State { from, to } => format!("state {from:?} -> {to:?}"),
            RunEvent::FaultRaised {
                unit,
                code,
                reaction,
            } => format!(
                "fault raised: {}{code:?} (reaction {})",
                who(unit),
                reaction.name()
            ),
            RunEvent::FaultCleared { unit, code } => {
                format!("fault cleared: {}{code:?}", who(unit))
            }
            RunEvent::LinkLost { error, bridged } => format!(
                "link lost{}: {error}",
                if *bridged { " (bridged)" } else { "" }
            ),
            RunEvent::LinkBack { failed } => {
                format!("link back after {failed} failed exchange(s)")
            }
            RunEvent::Reconnected { count } => format!("link reconnected ({count} so far)"),
        }
    }
}

/// Finds the [`RunEvent`]s in a run, tick by tick.
#[derive(Clone, Debug, Default)]
pub struct EventWatch {
    seen: bool,
    state: Option<UnitState>,
    faults: [FaultSet; 5],
    link: LinkCounters,
    down_since_failures: Option<u64>,
}

impl EventWatch {
    /// A watch that has seen nothing (the first tick reports its state and its faults).
    pub fn new() -> Self {
        Self::default()
    }

    /// Compare `t` with the tick before and report what changed through `emit`.
    pub fn observe(&mut self, t: &TickRecord<'_>, mut emit: impl FnMut(RunEvent)) {
        let now = [
            *t.vehicle_faults,
            t.unit_faults[0],
            t.unit_faults[1],
            t.unit_faults[2],
            t.unit_faults[3],
        ];
        if self.state != Some(t.status.state) {
            if let Some(from) = self.state {
                emit(RunEvent::State {
                    from,
                    to: t.status.state,
                });
            }
            self.state = Some(t.status.state);
        }
        for (k, (was, is)) in self.faults.iter().zip(now.iter()).enumerate() {
            let unit = k.checked_sub(1);
            for code in FaultCode::ALL {
                match (was.is_active(code), is.is_active(code)) {
                    (false, true) => emit(RunEvent::FaultRaised {
                        unit,
                        code,
                        reaction: match code {
                            FaultCode::MotorController => is
                                .motor_fault()
                                .map_or(code.info().reaction, |m| m.reaction()),
                            _ => code.info().reaction,
                        },
                    }),
                    (true, false) => emit(RunEvent::FaultCleared { unit, code }),
                    _ => {}
                }
            }
        }
        self.faults = now;
        let l = t.link;
        if self.seen && l.reconnects > self.link.reconnects {
            emit(RunEvent::Reconnected {
                count: l.reconnects,
            });
        }
        let failed_now = l.failures > self.link.failures;
        match (self.down_since_failures, failed_now) {
            (None, true) => {
                emit(RunEvent::LinkLost {
                    error: t.link_error.unwrap_or("unknown").to_string(),
                    bridged: l.bridged > self.link.bridged,
                });
                self.down_since_failures = Some(self.link.failures);
            }
            (Some(from), false) => {
                emit(RunEvent::LinkBack {
                    failed: l.failures - from,
                });
                self.down_since_failures = None;
            }
            _ => {}
        }
        self.link = l;
        self.seen = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sdu_control::vehicle::{VehicleController, VehicleInputs, VehicleParams};
    use sdu_hal::UnitOutputs;
    use std::time::Duration;

    /// Feed `ticks` (link counters, error, vehicle faults) through a watch; the events.
    fn watch(ticks: &[(LinkCounters, Option<&str>, FaultSet)]) -> Vec<(u64, RunEvent)> {
        let ctl = VehicleController::new(VehicleParams::THESIS).expect("controller");
        let inputs = VehicleInputs::at_rest(5.0);
        let outputs = [UnitOutputs::OFF; 4];
        let mut w = EventWatch::new();
        let mut out = Vec::new();
        for (k, (link, err, vf)) in ticks.iter().enumerate() {
            let t = TickRecord {
                tick: k as u64,
                dt_s: 0.01,
                deadline: Duration::from_millis(10 * k as u64),
                woke: Duration::from_millis(10 * k as u64),
                inputs: &inputs,
                outputs: &outputs,
                status: ctl.status(),
                held: false,
                vehicle_faults: vf,
                unit_faults: [FaultSet::new(); 4],
                link: *link,
                link_error: *err,
            };
            w.observe(&t, |e| out.push((k as u64, e)));
        }
        out
    }

    fn link(failures: u64, bridged: u64, reconnects: u64) -> LinkCounters {
        LinkCounters {
            connected: true,
            failures,
            bridged,
            reconnects,
        }
    }

    #[test]
    fn the_link_is_reported_lost_once_back_once_and_each_reconnect() {
        let none = FaultSet::new();
        let ev = watch(&[
            (link(0, 0, 0), None, none),
            (link(2, 0, 0), Some("read: timed out"), none),
            (link(4, 0, 1), Some("read: timed out"), none),
            (link(4, 0, 1), Some("read: timed out"), none),
            (link(5, 1, 1), Some("write: busy"), none),
        ]);
        assert_eq!(
            ev,
            vec![
                (
                    1,
                    RunEvent::LinkLost {
                        error: "read: timed out".into(),
                        bridged: false
                    }
                ),
                (2, RunEvent::Reconnected { count: 1 }),
                (3, RunEvent::LinkBack { failed: 4 }),
                (
                    4,
                    RunEvent::LinkLost {
                        error: "write: busy".into(),
                        bridged: true
                    }
                ),
            ]
        );
        assert_eq!(ev[0].1.level(), "error");
        assert_eq!(ev[3].1.level(), "warn");
    }

    #[test]
    fn a_fault_is_reported_when_raised_and_when_cleared_with_its_reaction() {
        let mut f = FaultSet::new();
        f.set(FaultCode::PlcWatchdog, true);
        let mut gone = f;
        gone.set(FaultCode::PlcWatchdog, false);
        gone.reset();
        let ev = watch(&[
            (link(0, 0, 0), None, FaultSet::new()),
            (link(0, 0, 0), None, f),
            (link(0, 0, 0), None, f),
            (link(0, 0, 0), None, gone),
        ]);
        assert_eq!(
            ev,
            vec![
                (
                    1,
                    RunEvent::FaultRaised {
                        unit: None,
                        code: FaultCode::PlcWatchdog,
                        reaction: Reaction::ImmediateStop
                    }
                ),
                (
                    3,
                    RunEvent::FaultCleared {
                        unit: None,
                        code: FaultCode::PlcWatchdog
                    }
                ),
            ]
        );
        assert_eq!(ev[0].1.level(), "error");
        assert!(
            ev[0]
                .1
                .text()
                .contains("PlcWatchdog (reaction immediate_stop)")
        );
    }
}
