//! Parallel execution of a run range (feature `parallel`, rayon) in fixed-size chunks:
//! results are handed on in run order as each chunk completes, so memory stays flat in the
//! number of runs, and a stop flag ends the range with a gapless prefix.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

/// How [`execute`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Executed {
    /// Every run of the range was handed to the sink.
    All,
    /// The stop flag was raised: the runs from the range's start up to `next` (exclusive)
    /// were handed to the sink, in order; none after.
    Stopped {
        /// The first run not handed to the sink.
        next: u64,
    },
}

/// Evaluate runs `range` in parallel, `chunk` at a time, and hand each result to `sink`
/// in run order. Memory holds one chunk of results at most.
///
/// `stop` (e.g. raised by SIGINT/SIGTERM) is looked at before each run: once it is raised,
/// the runs not yet begun are skipped, the finished runs of the current chunk are handed to
/// the sink up to the first skipped one (so the sink always sees a gapless prefix of the
/// range), and [`Executed::Stopped`] says where the prefix ends.
pub fn execute<R, E, S, X>(
    range: Range<u64>,
    chunk: usize,
    stop: &AtomicBool,
    eval: E,
    mut sink: S,
) -> Result<Executed, X>
where
    R: Send,
    E: Fn(u64) -> R + Sync,
    S: FnMut(u64, R) -> Result<(), X>,
{
    use rayon::prelude::*;
    let chunk = chunk.max(1) as u64;
    let mut start = range.start;
    while start < range.end {
        if stop.load(Ordering::Relaxed) {
            return Ok(Executed::Stopped { next: start });
        }
        let end = start.saturating_add(chunk).min(range.end);
        let results: Vec<Option<R>> = (start..end)
            .into_par_iter()
            .map(|i| (!stop.load(Ordering::Relaxed)).then(|| eval(i)))
            .collect();
        for (k, r) in results.into_iter().enumerate() {
            let index = start + k as u64;
            match r {
                Some(r) => sink(index, r)?,
                None => return Ok(Executed::Stopped { next: index }),
            }
        }
        start = end;
    }
    Ok(Executed::All)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn execute_keeps_run_order() {
        let mut seen = Vec::new();
        let ended = execute(
            3..40,
            4,
            &AtomicBool::new(false),
            |i| i * i,
            |i, r| -> Result<(), ()> {
                seen.push((i, r));
                Ok(())
            },
        )
        .expect("runs");
        assert_eq!(ended, Executed::All);
        assert_eq!(seen.len(), 37);
        assert!(seen.iter().all(|&(i, r)| r == i * i));
        assert!(seen.windows(2).all(|w| w[0].0 + 1 == w[1].0));
    }

    #[test]
    fn execute_stops_on_the_flag_with_a_gapless_prefix() {
        for stop_at in [3u64, 5, 13, 17, 39] {
            let stop = AtomicBool::new(false);
            let mut seen = Vec::new();
            let ended = execute(
                3..40,
                8,
                &stop,
                |i| {
                    if i == stop_at {
                        stop.store(true, Ordering::Relaxed);
                    }
                    i
                },
                |i, r| -> Result<(), ()> {
                    seen.push((i, r));
                    Ok(())
                },
            )
            .expect("runs");
            let next = match ended {
                Executed::Stopped { next } => next,
                // Raised in the last chunk, after its other runs began: all ran.
                Executed::All if stop_at >= 35 => 40,
                Executed::All => panic!("stop at {stop_at}: all ran"),
            };
            // Every run handed over is the next one; the run that raised the flag finished,
            // so the prefix reaches at least the start of its chunk and at most its end.
            let want: Vec<(u64, u64)> = (3..next).map(|i| (i, i)).collect();
            assert_eq!(seen, want, "stop at {stop_at}");
            let chunk_start = 3 + (stop_at - 3) / 8 * 8;
            assert!(
                (chunk_start..=(chunk_start + 8).min(40)).contains(&next),
                "stop at {stop_at}: next {next}"
            );
        }
        // Raised before the start: nothing runs.
        let mut calls = 0;
        let ended = execute(
            0..10,
            4,
            &AtomicBool::new(true),
            |i| i,
            |_, _| -> Result<(), ()> {
                calls += 1;
                Ok(())
            },
        );
        assert_eq!(ended, Ok(Executed::Stopped { next: 0 }));
        assert_eq!(calls, 0);
    }
}
