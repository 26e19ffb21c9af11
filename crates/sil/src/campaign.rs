//! A list of scenarios run one after the other, and their totals: what `sdu sil --scenario
//! all` and the engineering report run. A scenario that cannot run is recorded with its
//! error and does not stop the others, so that every output can name it.

use crate::SilError;
use crate::scenario::{self, Mode, Progress, Ratings, ScenarioName, ScenarioOutcome};
use crate::setup::SilSetup;

/// One scenario's result.
#[derive(Debug)]
pub struct Ran {
    /// Which.
    pub name: ScenarioName,
    /// Its outcome, or why it could not run.
    pub result: Result<ScenarioOutcome, SilError>,
}

impl Ran {
    /// It ran and every criterion held.
    pub fn passed(&self) -> bool {
        self.result.as_ref().is_ok_and(|o| o.pass)
    }
}

/// Run `names` one after the other on `setup` in `mode`, checking `ratings`; `progress`
/// hears each scenario's updates and its end ([`Progress::scenario_done`]).
pub fn run_scenarios(
    names: &[ScenarioName],
    setup: &SilSetup,
    ratings: &Ratings,
    mode: Mode,
    progress: &mut dyn Progress,
) -> Vec<Ran> {
    let mut out = Vec::with_capacity(names.len());
    for &name in names {
        let result = scenario::run(name, setup, ratings, mode, progress);
        progress.scenario_done(name);
        out.push(Ran { name, result });
    }
    out
}

/// Totals over the scenarios of one campaign.
#[derive(Clone, Copy, Debug)]
pub struct Totals {
    /// Simulated time of the scenarios that ran \[s\].
    pub simulated_s: f64,
    /// Wall time \[s\] (of all scenarios, those that failed to run included).
    pub wall_s: f64,
    /// Simulated over wall time.
    pub real_time_factor: f64,
    /// Scenarios that ran and passed.
    pub passed: usize,
    /// Scenarios that ran and failed a criterion.
    pub failed: usize,
    /// Scenarios that could not run.
    pub not_run: usize,
    /// Every scenario ran and passed (and there was one).
    pub pass: bool,
}

/// Totals of `ran`, with `wall_s` measured around the runs.
pub fn totals(ran: &[Ran], wall_s: f64) -> Totals {
    // Folded from +0.0: an empty float `sum()` is −0.0, which would print as "-0".
    let simulated_s = ran
        .iter()
        .filter_map(|r| r.result.as_ref().ok())
        .map(|o| o.simulated_s)
        .fold(0.0, |a, b| a + b);
    let passed = ran.iter().filter(|r| r.passed()).count();
    let not_run = ran.iter().filter(|r| r.result.is_err()).count();
    Totals {
        simulated_s,
        wall_s,
        real_time_factor: if wall_s > 0.0 {
            simulated_s / wall_s
        } else {
            f64::INFINITY
        },
        passed,
        failed: ran.len() - passed - not_run,
        not_run,
        pass: !ran.is_empty() && passed == ran.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn totals_of_nothing_are_zero_not_negative_zero() {
        let t = totals(&[], 1.0);
        assert!(t.simulated_s == 0.0 && t.simulated_s.is_sign_positive());
        assert!(!t.pass, "nothing run is no pass");
    }

    #[test]
    fn a_scenario_that_cannot_run_is_counted_and_fails_the_campaign() {
        let ran = vec![Ran {
            name: ScenarioName::Faults,
            result: Err(SilError::Setup("WIP".into())),
        }];
        let t = totals(&ran, 0.5);
        assert!(!t.pass && !ran[0].passed());
        assert_eq!(t.simulated_s, 0.0);
        assert_eq!((t.passed, t.failed, t.not_run), (0, 0, 1));
    }
}
