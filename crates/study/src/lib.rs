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
//!   [`merge`] (a streaming k-way merge by run index that checks headers and duplicates);
//! - parallel execution in fixed-size chunks with rayon ([`execute`], feature `parallel`):
//!   results are written in run order as each chunk completes, so memory stays flat in the
//!   number of runs;
//! - CSV rows ([`CsvLayout`]), objectives and constraints ([`Objective`], [`Constraint`])
//!   and the best-runs table ([`TopK`]).
//!
//! Random sampling is a pure function of (seed, numeric index, parameter index) — the same
//! run index gives the same point in every shard and on every machine.

pub mod best;
pub mod cluster;
pub mod error;
#[cfg(feature = "parallel")]
pub mod execute;
pub mod header;
pub mod layout;
pub mod merge;
pub mod plan;
pub mod shard;

pub use best::{Candidate, Constraint, Objective, Op, TopK};
pub use cluster::{
    JOB_COMPLETION_INDEX, SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MAX,
    SLURM_ARRAY_TASK_MIN,
};
pub use error::SweepError;
#[cfg(feature = "parallel")]
pub use execute::{Executed, execute};
pub use header::{Completion, FORMAT, HEADER_TAG, ShardHeader, SweepId, runs_text};
pub use layout::{Cells, ColumnKind, CsvLayout};
pub use merge::{MAX_ROW_BYTES, MergeSink, MergeStats, MergedRow, merge, merge_into};
pub use plan::{
    Axis, Category, MAX_RUNS, Param, Plan, Point, Sampling, parse_param, run_seed, uniform,
};
pub use shard::Shard;
