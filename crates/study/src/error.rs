//! The errors of the sweep engine ([`SweepError`]: one enum for the plan, the shard, the
//! constraints and the merge, each variant with the argument it refuses and why, so that a
//! caller can name the option it came from; the CLI prefixes `--param`, `--shard`, …) and
//! of the sweep over the configuration ([`StudyError`]).

/// A sweep that cannot be set up or run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A swept parameter that cannot be parsed or swept.
    #[error("sweep parameter `{arg}`: {why}")]
    BadParam {
        /// The argument (or, from [`crate::Plan::validate`], the key).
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
    /// More than `max` runs (`crate::MAX_RUNS`).
    #[error(
        "the sweep has more than {max} runs; split it into smaller sweeps or sample it at random"
    )]
    TooManyRuns {
        /// The most runs a sweep may have.
        max: u64,
    },
    /// The plan is empty or too large.
    #[error("{0}")]
    BadPlan(String),
    /// A category (`concept`, `road`, a choice key) lists a value twice: its runs would be
    /// run twice under one name ([`crate::plan::first_repeat`]).
    #[error("`{value}` is listed twice in `{category}`")]
    Repeated {
        /// The category's name (the quarter car's are its options' names).
        category: String,
        /// The value given twice.
        value: String,
    },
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

/// A sweep that cannot be set up or written.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A swept parameter that cannot be swept: `ARG: why` (the command names its option).
    #[error("{arg}: {why}")]
    Param {
        /// The argument as given.
        arg: String,
        /// What is wrong and what is allowed.
        why: String,
    },
    /// Input that cannot be used, the sentence naming what (the first run fails, an
    /// unknown metric, a key the configuration cannot sweep).
    #[error("{0}")]
    Input(String),
    /// The engine refused (a plan, a shard, a constraint) or failed to read or write.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// The sweep's file could not be written: `cannot write PATH: why` (the whole chain of
    /// causes in `why`).
    #[error("cannot write {path}: {why}")]
    Write {
        /// The file.
        path: String,
        /// Why, with its causes.
        why: String,
    },
    /// The worker threads could not be started.
    #[error("cannot start the worker threads: {0}")]
    Threads(String),
}

impl StudyError {
    /// Whether this is bad input (exit 2 in the CLI) rather than a failure to run or write.
    pub fn is_input(&self) -> bool {
        match self {
            StudyError::Param { .. } | StudyError::Input(_) => true,
            StudyError::Sweep(e) => !matches!(e, SweepError::Io { .. }),
            StudyError::Write { .. } | StudyError::Threads(_) => false,
        }
    }
}

/// An error with its causes, `outer: cause: cause`, as the CLI prints errors.
pub(crate) fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        s.push_str(&format!(": {x}"));
        src = x.source();
    }
    s
}
