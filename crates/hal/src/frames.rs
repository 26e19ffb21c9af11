//! The per-tick data frames: [`UnitInputs`] and [`UnitOutputs`] are declared by the channel
//! table (`crate::channel`); what is not a channel's is here.

use crate::UnitInputs;

impl UnitInputs {
    /// A healthy unit at rest at `pot_v` with no accelerometer: no alarm, zero count.
    pub const fn at_rest(pot_v: f64) -> Self {
        Self {
            pot_v,
            ..Self::REST
        }
    }

    /// What a unit reads when none of its inputs could be read: every input channel's
    /// fail-safe value (the counter's last good count from `last`), every input channel
    /// in [`UnitInputs::io_errors`].
    pub fn lost(last: &UnitInputs) -> Self {
        let mut u = Self::REST;
        for c in crate::Channel::ALL {
            u.substitute(c, last);
        }
        u
    }
}

/// The PLC's own evidence about the link, as the I/O layer judges it each tick: its
/// heartbeat watchdog, and whether it echoes the heartbeat the controller writes. The
/// judgement (the grace after the first heartbeat, the bound on the echo's lag) is the
/// link's (`sdu-io`); the reaction is the controller's (`PlcWatchdog`, `PlcHeartbeatLost`:
/// immediate stop, latched until reset).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PlcLink {
    /// The PLC reports its watchdog tripped, after it had seen the controller's heartbeat.
    pub watchdog_tripped: bool,
    /// The PLC's heartbeat echo lags the heartbeat written by more than the link's bound.
    pub heartbeat_lost: bool,
}

impl PlcLink {
    /// No PLC, or a PLC that sees every heartbeat.
    pub const HEALTHY: Self = Self {
        watchdog_tripped: false,
        heartbeat_lost: false,
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_rest_is_the_rest_frame_with_the_pot_at_the_given_voltage() {
        let u = UnitInputs::at_rest(4.2);
        assert_eq!(u.pot_v, 4.2);
        assert_eq!(
            UnitInputs {
                pot_v: 4.2,
                ..UnitInputs::REST
            },
            u
        );
        assert_ne!(UnitInputs::REST.pot_v, 4.2);
    }
}
