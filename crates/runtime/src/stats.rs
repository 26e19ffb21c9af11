//! What the loop measures of itself, counted without allocating in the loop: the wake-up
//! latency (how late it woke after its deadline), how long the read and the write of the
//! I/O image took (on Modbus: one round trip each), and the overruns. Each duration goes
//! into a fixed histogram of 10 µs bins up to 10 ms, one bin beyond.

use std::time::Duration;

/// Width of one histogram bin.
pub const BIN: Duration = Duration::from_micros(10);
/// Number of bins below the overflow bin (10 µs × 1000 = 10 ms).
pub const BINS: usize = 1000;

/// A histogram of durations (10 µs bins, one overflow bin), with count, sum and maximum.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Histogram {
    /// Durations counted.
    pub count: u64,
    /// Their sum.
    pub sum: Duration,
    /// The largest.
    pub max: Duration,
    bins: Box<[u64; BINS + 1]>,
}

impl Default for Histogram {
    fn default() -> Self {
        Self {
            count: 0,
            sum: Duration::ZERO,
            max: Duration::ZERO,
            bins: Box::new([0; BINS + 1]),
        }
    }
}

impl Histogram {
    /// Count `d`.
    pub fn add(&mut self, d: Duration) {
        self.count += 1;
        self.sum += d;
        self.max = self.max.max(d);
        let i = (d.as_nanos() / BIN.as_nanos()).min(BINS as u128) as usize;
        self.bins[i] += 1;
    }

    /// The duration below which a fraction `q` of the counted ones fall (bin upper edge;
    /// the maximum for the overflow bin).
    pub fn quantile(&self, q: f64) -> Duration {
        if self.count == 0 {
            return Duration::ZERO;
        }
        let want = (q.clamp(0.0, 1.0) * self.count as f64).ceil().max(1.0) as u64;
        let mut seen = 0;
        for (i, c) in self.bins.iter().enumerate() {
            seen += c;
            if seen >= want {
                return if i == BINS {
                    self.max
                } else {
                    BIN * (i as u32 + 1)
                };
            }
        }
        self.max
    }

    /// The non-empty bins: (lower edge, count).
    pub fn bins(&self) -> Vec<(Duration, u64)> {
        self.bins
            .iter()
            .enumerate()
            .filter(|(_, c)| **c > 0)
            .map(|(i, c)| (BIN * i as u32, *c))
            .collect()
    }

    /// The mean.
    pub fn mean(&self) -> Duration {
        if self.count == 0 {
            Duration::ZERO
        } else {
            Duration::from_secs_f64(self.sum.as_secs_f64() / self.count as f64)
        }
    }

    /// One line: mean, p50, p99, p99.9, max \[µs\].
    pub fn summary(&self) -> String {
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        format!(
            "mean {:.1} µs, p50 ≤ {:.0} µs, p99 ≤ {:.0} µs, p99.9 ≤ {:.0} µs, max {:.1} µs",
            us(self.mean()),
            us(self.quantile(0.5)),
            us(self.quantile(0.99)),
            us(self.quantile(0.999)),
            us(self.max)
        )
    }

    /// As JSON: the summary figures \[µs\] and the non-empty bins (lower edge µs, count).
    pub fn json(&self) -> serde_json::Value {
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        serde_json::json!({
            "count": self.count,
            "mean_us": us(self.mean()),
            "p50_us": us(self.quantile(0.5)),
            "p99_us": us(self.quantile(0.99)),
            "p999_us": us(self.quantile(0.999)),
            "max_us": us(self.max),
            "bin_us": us(BIN),
            "bins": self.bins().iter().map(|(e, c)| (us(*e), *c)).collect::<Vec<_>>(),
        })
    }
}

/// The loop's counters and histograms.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoopStats {
    /// Ticks run.
    pub ticks: u64,
    /// Ticks that ended after the next deadline (the next tick then starts late; deadlines
    /// missed entirely are skipped, not caught up).
    pub overruns: u64,
    /// Deadlines skipped because a tick ran past them.
    pub skipped: u64,
    /// Ticks whose frame was held (the link bridged a lost read): outputs held, no step.
    pub held: u64,
    /// Wake-up latency.
    pub wake: Histogram,
    /// Time to read the input image.
    pub read: Histogram,
    /// Time to write the output image.
    pub write: Histogram,
}

impl LoopStats {
    /// Count one wake-up `latency` late.
    pub fn wake(&mut self, latency: Duration) {
        self.ticks += 1;
        self.wake.add(latency);
    }

    /// The largest wake-up latency.
    pub fn max_latency(&self) -> Duration {
        self.wake.max
    }

    /// A few lines for the end of a run.
    pub fn text(&self) -> String {
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        let mut s = format!(
            "{} ticks, {} overruns, {} deadlines skipped, {} held\nwake-up latency: {}\n",
            self.ticks,
            self.overruns,
            self.skipped,
            self.held,
            self.wake.summary()
        );
        if self.read.count > 0 {
            s.push_str(&format!(
                "read of the input image: {}\n",
                self.read.summary()
            ));
            s.push_str(&format!(
                "write of the output image: {}\n",
                self.write.summary()
            ));
        }
        s.push_str("wake-up latency histogram (lower edge µs: count):");
        for (edge, c) in self.wake.bins().iter().take(40) {
            s.push_str(&format!(" {:.0}:{c}", us(*edge)));
        }
        s.push('\n');
        s
    }

    /// As JSON (`sdu run --stats`).
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "ticks": self.ticks,
            "overruns": self.overruns,
            "skipped": self.skipped,
            "held": self.held,
            "wake_latency": self.wake.json(),
            "read": self.read.json(),
            "write": self.write.json(),
        })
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
        let h = &s.wake;
        assert_eq!(h.quantile(0.5), Duration::from_micros(20));
        assert_eq!(h.quantile(0.8), Duration::from_micros(100));
        assert_eq!(
            h.quantile(1.0),
            Duration::from_millis(20),
            "overflow bin: the max"
        );
        assert_eq!(h.bins()[0], (Duration::ZERO, 1));
        assert!(s.text().contains("6 ticks"));
        assert_eq!(s.json()["wake_latency"]["count"], 6);
        assert_eq!(h.mean(), Duration::from_secs_f64(20_155e-6 / 6.0));
    }
}
