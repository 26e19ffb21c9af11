//! Wake-up latency (how late the loop woke after its deadline) and overruns, counted
//! without allocating in the loop: a fixed histogram of 10 µs bins up to 10 ms, one bin
//! beyond.

use std::time::Duration;

/// Width of one histogram bin.
pub const BIN: Duration = Duration::from_micros(10);
/// Number of bins below the overflow bin (10 µs × 1000 = 10 ms).
pub const BINS: usize = 1000;

/// Wake-up latency histogram and loop counters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoopStats {
    /// Ticks run.
    pub ticks: u64,
    /// Ticks that ended after the next deadline (the next tick then starts late; deadlines
    /// missed entirely are skipped, not caught up).
    pub overruns: u64,
    /// Deadlines skipped because a tick ran past them.
    pub skipped: u64,
    /// Largest wake-up latency.
    pub max_latency: Duration,
    /// Sum of latencies (for the mean).
    pub sum_latency: Duration,
    bins: Box<[u64; BINS + 1]>,
}

impl Default for LoopStats {
    fn default() -> Self {
        Self {
            ticks: 0,
            overruns: 0,
            skipped: 0,
            max_latency: Duration::ZERO,
            sum_latency: Duration::ZERO,
            bins: Box::new([0; BINS + 1]),
        }
    }
}

impl LoopStats {
    /// Count one wake-up `latency` late.
    pub fn wake(&mut self, latency: Duration) {
        self.ticks += 1;
        self.max_latency = self.max_latency.max(latency);
        self.sum_latency += latency;
        let i = (latency.as_nanos() / BIN.as_nanos()).min(BINS as u128) as usize;
        self.bins[i] += 1;
    }

    /// The latency below which a fraction `q` of the wake-ups fall (bin upper edge; the
    /// maximum for the overflow bin).
    pub fn quantile(&self, q: f64) -> Duration {
        let n = self.bins.iter().sum::<u64>();
        if n == 0 {
            return Duration::ZERO;
        }
        let want = (q.clamp(0.0, 1.0) * n as f64).ceil().max(1.0) as u64;
        let mut seen = 0;
        for (i, c) in self.bins.iter().enumerate() {
            seen += c;
            if seen >= want {
                return if i == BINS {
                    self.max_latency
                } else {
                    BIN * (i as u32 + 1)
                };
            }
        }
        self.max_latency
    }

    /// The non-empty bins: (lower edge, count).
    pub fn histogram(&self) -> Vec<(Duration, u64)> {
        self.bins
            .iter()
            .enumerate()
            .filter(|(_, c)| **c > 0)
            .map(|(i, c)| (BIN * i as u32, *c))
            .collect()
    }

    /// The mean latency.
    pub fn mean_latency(&self) -> Duration {
        if self.ticks == 0 {
            Duration::ZERO
        } else {
            self.sum_latency / self.ticks.min(u64::from(u32::MAX)) as u32
        }
    }

    /// A few lines for the end of a run.
    pub fn text(&self) -> String {
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        let mut s = format!(
            "{} ticks, {} overruns, {} deadlines skipped; wake-up latency: mean {:.1} µs, p50 ≤ {:.0} µs, p99 ≤ {:.0} µs, p99.9 ≤ {:.0} µs, max {:.1} µs\n",
            self.ticks,
            self.overruns,
            self.skipped,
            us(self.mean_latency()),
            us(self.quantile(0.5)),
            us(self.quantile(0.99)),
            us(self.quantile(0.999)),
            us(self.max_latency)
        );
        s.push_str("latency histogram (lower edge µs: count):");
        for (edge, c) in self.histogram().iter().take(40) {
            s.push_str(&format!(" {:.0}:{c}", us(*edge)));
        }
        s.push('\n');
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_come_from_the_bins() {
        let mut s = LoopStats::default();
        for us in [5, 15, 15, 25, 95, 20_000] {
            s.wake(Duration::from_micros(us));
        }
        assert_eq!(s.ticks, 6);
        assert_eq!(s.quantile(0.5), Duration::from_micros(20));
        assert_eq!(s.quantile(0.8), Duration::from_micros(100));
        assert_eq!(
            s.quantile(1.0),
            Duration::from_millis(20),
            "overflow bin: the max"
        );
        assert_eq!(s.histogram()[0], (Duration::ZERO, 1));
        assert!(s.text().contains("6 ticks"));
    }
}
