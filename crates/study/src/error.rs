//! The errors of the sweep engine ([`SweepError`]): one enum for the plan, the shard, the
//! constraints and the merge, each variant with the argument it refuses and why, so that a
//! caller can name the option it came from (the CLI prefixes `--param`, `--shard`, …).

use crate::MAX_RUNS;

/// A sweep that cannot be set up or run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A swept parameter that cannot be parsed or swept.
    #[error("sweep parameter `{arg}`: {why}")]
    BadParam {
        /// The argument (or, from [`Plan::validate`], the key).
        arg: String,
        /// What is wrong and what is allowed.
        why: String,
    },
    /// A bad shard.
    #[error("shard `{arg}`: {why}")]
    BadShard {
        /// The argument.
        arg: String,
        /// What is wrong.
        why: String,
    },
    /// `--shard auto/N` whose index cannot be taken from the scheduler's environment: the
    /// variable is missing, not a whole number, out of range, or disagrees with N.
    #[error("shard `{arg}`: {why}")]
    ShardEnv {
        /// The argument (`auto/N`).
        arg: String,
        /// The variable at fault (or the pair, when neither or both are set).
        var: &'static str,
        /// What is wrong and what is allowed; names the variable.
        why: String,
    },
    /// A constraint that cannot be parsed.
    #[error("constraint `{arg}`: {why}")]
    BadConstraint {
        /// The argument.
        arg: String,
        /// What is wrong and what is allowed.
        why: String,
    },
    /// A random sweep of no runs.
    #[error("a random sweep needs at least 1 run")]
    NoRandomRuns,
    /// More than [`MAX_RUNS`] runs.
    #[error(
        "the sweep has more than {MAX_RUNS} runs; split it into smaller sweeps or sample it at random"
    )]
    TooManyRuns,
    /// The plan is empty or too large.
    #[error("{0}")]
    BadPlan(String),
    /// Reading or writing failed.
    #[error("{what}")]
    Io {
        /// What was being done.
        what: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// Files that cannot be merged.
    #[error("{0}")]
    Merge(String),
    /// Stopped by SIGINT/SIGTERM (the stop flag).
    #[error("interrupted (SIGINT/SIGTERM)")]
    Interrupted,
}
