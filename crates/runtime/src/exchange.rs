//! How often the loop exchanges with the I/O (`sdu run --io-rate-hz`), and the rule that an
//! exchange fits its period.
//!
//! Why a rule: the loop exchanges every `n`-th tick ([`crate::Runtime::with_exchange_every`]),
//! so the exchange rate is the tick rate over a whole number; and an exchange is a read and
//! a write, each of which may wait up to the link's timeout, so two timeouts must fit the
//! exchange's period or a slow PLC makes the loop miss its deadlines by design. The rule is
//! declared here, once, for every command that runs the loop on real I/O.

/// The most controller ticks per exchange: the inputs are then up to 10 ticks old (assumed:
/// 100 ms at 100 Hz, the levelling's period; slower than that the drive loop would run on
/// samples older than its own time constant).
pub const MAX_TICKS_PER_EXCHANGE: u64 = 10;

/// The exchange every `ticks` ticks, a period of `period_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExchangePlan {
    /// Ticks per exchange (1: every tick).
    pub ticks: u64,
    /// The exchange's period \[s\].
    pub period_s: f64,
}

/// Why an exchange rate cannot apply.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ExchangeError {
    /// The rate is not the tick rate over a whole number of ticks from 1 to
    /// [`MAX_TICKS_PER_EXCHANGE`].
    #[error(
        "the exchange runs every whole number of controller ticks, at most {MAX_TICKS_PER_EXCHANGE}: the tick rate {tick_rate_hz} Hz over 1, 2, 3, …"
    )]
    NotWholeTicks {
        /// The rate asked for \[Hz\].
        io_rate_hz: f64,
        /// The controller's tick rate \[Hz\].
        tick_rate_hz: f64,
    },
    /// Two timeouts do not fit the exchange's period.
    #[error(
        "an exchange (read, write) may take 2 × the timeout = {} s, not less than its period of {period_s} s",
        2.0 * timeout_s
    )]
    TimeoutTooLong {
        /// The link's timeout \[s\].
        timeout_s: f64,
        /// The exchange's period \[s\].
        period_s: f64,
        /// The fewest ticks per exchange whose period holds two timeouts, when that is at
        /// most [`MAX_TICKS_PER_EXCHANGE`].
        fewest_ticks: Option<u64>,
    },
}

/// The exchange at `io_rate_hz` (none: every tick) for a tick of `tick_s`; `timeout_s` is the
/// link's timeout that two of must fit the period (none: the clock is simulated, a slow answer
/// only slows the run).
pub fn plan(
    tick_s: f64,
    io_rate_hz: Option<f64>,
    timeout_s: Option<f64>,
) -> Result<ExchangePlan, ExchangeError> {
    let tick_rate_hz = 1.0 / tick_s;
    let io_rate_hz = io_rate_hz.unwrap_or(tick_rate_hz);
    let every_f = tick_rate_hz / io_rate_hz;
    // Whole within the rounding of a rate given in decimal (1e-6 of a tick).
    if !(io_rate_hz.is_finite() && io_rate_hz > 0.0)
        || every_f < 1.0 - 1e-9
        || (every_f - every_f.round()).abs() > 1e-6
        || every_f.round() > MAX_TICKS_PER_EXCHANGE as f64
    {
        return Err(ExchangeError::NotWholeTicks {
            io_rate_hz,
            tick_rate_hz,
        });
    }
    let ticks = every_f.round() as u64;
    let period_s = ticks as f64 * tick_s;
    if let Some(timeout_s) = timeout_s
        && 2.0 * timeout_s >= period_s
    {
        let need = (2.0 * timeout_s / tick_s).floor() as u64 + 1;
        return Err(ExchangeError::TimeoutTooLong {
            timeout_s,
            period_s,
            fewest_ticks: (need <= MAX_TICKS_PER_EXCHANGE).then_some(need),
        });
    }
    Ok(ExchangePlan { ticks, period_s })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rate_is_the_tick_rate_over_a_whole_number_of_ticks_that_holds_two_timeouts() {
        // 100 Hz ticks, 25 Hz exchange: every 4th tick, 40 ms; two 15 ms timeouts fit.
        let p = plan(0.01, Some(25.0), Some(0.015)).expect("fits");
        assert_eq!(p.ticks, 4);
        assert!((p.period_s - 0.04).abs() < 1e-15);
        assert_eq!(plan(0.01, None, Some(0.004)).expect("every tick").ticks, 1);
        // 30 Hz is not 100 Hz over a whole number; 200 Hz is faster than the ticks; 9 Hz
        // is beyond the most ticks per exchange.
        for r in [30.0, 200.0, 9.0, 0.0, -25.0, f64::NAN] {
            assert!(
                matches!(
                    plan(0.01, Some(r), None),
                    Err(ExchangeError::NotWholeTicks { .. })
                ),
                "{r} Hz"
            );
        }
        // Every tick with a 15 ms timeout: 30 ms does not fit 10 ms; 4 ticks (40 ms) would.
        assert_eq!(
            plan(0.01, None, Some(0.015)),
            Err(ExchangeError::TimeoutTooLong {
                timeout_s: 0.015,
                period_s: 0.01,
                fewest_ticks: Some(4),
            })
        );
        // A timeout no allowed exchange holds: no rate to suggest.
        assert!(matches!(
            plan(0.01, None, Some(0.1)),
            Err(ExchangeError::TimeoutTooLong {
                fewest_ticks: None,
                ..
            })
        ));
        // A simulated clock has no timeout rule.
        assert_eq!(plan(0.01, None, None).expect("lock step").ticks, 1);
    }
}
