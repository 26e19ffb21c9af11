//! Studies over the SDU's configuration: everything a sweep is, apart from the sizing
//! calculators (`sdu-design`) and the command line (`sdu sweep` in `sdu-cli`, which parses its
//! arguments, calls this crate and prints the summary).
//!
//! Why a crate of its own: a sweep plans runs, shards them over machines, evaluates each
//! one (the quarter car, a SIL scenario), writes the rows and merges the shards. None of
//! that is a sizing calculation, and all of it is needed again by the next studies (an
//! optimiser, a design-of-experiments): it lives here, once, and the CLI stays thin.
//!
//! The engine (no simulation in it; the caller evaluates one run index):
//! - the plan: [`Axis`] per parameter (`KEY=LO..HI:N` or `KEY=A,B,C`), [`Sampling`] (grid or
//!   seeded random), categories, and the map run index → point ([`Plan::point`]);
//! - sharding ([`Shard`]: contiguous slices of the run indices, so shard files concatenate
//!   in order), with the Slurm and Kubernetes side in [`cluster`] (`--shard auto/N`), and
//!   [`merge()`] (a streaming k-way merge by run index that checks headers and duplicates);
//! - parallel execution in fixed-size chunks with rayon ([`execute()`], feature `parallel`):
//!   results are written in run order as each chunk completes, so memory stays flat in the
//!   number of runs;
//! - CSV rows ([`CsvLayout`]), objectives and constraints ([`Objective`], [`Constraint`])
//!   and the best-runs table ([`TopK`]).
//!
//! Random sampling is a pure function of (seed, numeric index, parameter index) — the same
//! run index gives the same point in every shard and on every machine.
//!
//! Over the configuration ([`sweep`]): the swept keys checked against the schema, the
//! subject of the runs (the quarter car or a SIL scenario) and its evaluator ([`eval`]),
//! the metric columns ([`metrics`]: the quarter car's schema, `Metrics::NAMES`, found
//! present by one probe run per category combination), the sinks ([`sink`]: CSV and
//! Parquet, and the Parquet side of the merge), and the run of a shard on all cores.
//!
//! The optimiser ([`optimise`]): a constrained design search over continuous keys (CMA-ES,
//! the `cmaes` crate, chosen by measurement in docs/optimise.md) and choice keys
//! (enumerated), the [`Objective`] and [`Constraint`]s of a sweep handled by Deb's
//! feasibility rules, seeded, each generation evaluated in parallel (feature `parallel`),
//! every evaluation a sweep row that the sinks write; [`search`] is that optimiser over
//! the configuration (`sdu optimise`: the keys checked, the sweep's evaluators, the file,
//! resume), and [`summary`] what a search reports (the best point, its constraints'
//! margins, the command that reproduces it), so that `sdu optimise` only prints it.
//!
//! The stepped sine of `sdu frequency` is a study too (a grid of amplitudes × frequencies),
//! but it lives in `sdu-frequency` (`sdu_frequency::study`): every step of it is a frequency-domain
//! analysis of that crate, and it shares nothing with a sweep's shards, columns or sinks.

pub mod best;
pub mod cluster;
pub mod error;
pub mod eval;
#[cfg(feature = "parallel")]
pub mod execute;
pub mod header;
pub mod layout;
pub mod merge;
pub mod metrics;
pub mod optimise;
pub mod plan;
pub mod search;
pub mod shard;
pub mod sink;
pub mod summary;
pub mod sweep;

pub use best::{Candidate, Constraint, Objective, Op, TopK};
pub use cluster::{
    JOB_COMPLETION_INDEX, SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MAX,
    SLURM_ARRAY_TASK_MIN, ShardSpec,
};
pub use error::{StudyError, SweepError};
#[cfg(feature = "parallel")]
pub use execute::{Executed, execute};
pub use header::{Completion, FORMAT, HEADER_TAG, ShardHeader, SweepId, runs_text};
pub use layout::{Cells, ColumnKind, CsvLayout};
pub use merge::{MAX_ROW_BYTES, MergeSink, MergeStats, MergedRow, merge, merge_into};
pub use plan::{
    Axis, Category, MAX_RUNS, Param, Plan, Point, Sampling, parse_param, run_seed, uniform,
};
pub use shard::Shard;
