//! The cluster side of sharding: `--shard auto/N` takes the shard index from the job
//! scheduler that started the process — a Slurm job array or a Kubernetes Indexed Job — and
//! checks what the scheduler says of the array against N. Here, beside the shards, because
//! the scripts in `scripts/cluster/` (and `scripts/slurm-sweep-check.sh`, which runs them
//! under a real Slurm) rely on exactly these variables and refusals.

use crate::plan::token;
use crate::{Shard, SweepError};

/// Slurm's task id in a job array (`sbatch --array=…`); ids start at `--array`'s first value.
pub const SLURM_ARRAY_TASK_ID: &str = "SLURM_ARRAY_TASK_ID";
/// Slurm's lowest task id of the array.
pub const SLURM_ARRAY_TASK_MIN: &str = "SLURM_ARRAY_TASK_MIN";
/// Slurm's highest task id of the array.
pub const SLURM_ARRAY_TASK_MAX: &str = "SLURM_ARRAY_TASK_MAX";
/// Slurm's number of tasks in the array.
pub const SLURM_ARRAY_TASK_COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
/// Kubernetes' 0-based index of a pod of an Indexed Job (`completionMode: Indexed`).
pub const JOB_COMPLETION_INDEX: &str = "JOB_COMPLETION_INDEX";

/// The `--shard` argument as read, before the scheduler is asked: `I/N`, or `auto/N` whose
/// index the job scheduler gives when the sweep starts ([`ShardSpec::resolve`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShardSpec {
    /// `I/N`.
    Fixed(Shard),
    /// `auto/N`: N shards, this one's index from the scheduler.
    Auto {
        /// Number of shards.
        count: u64,
    },
}

impl core::str::FromStr for ShardSpec {
    type Err = SweepError;
    /// `I/N` (1-based, [`Shard::parse`]) or `auto/N` (N >= 1); the scheduler is not asked.
    fn from_str(arg: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::BadShard {
            arg: arg.to_string(),
            why: why.to_string(),
        };
        match arg.split_once('/') {
            Some((i, n)) if i.trim() == "auto" => {
                let count: u64 = n
                    .trim()
                    .parse()
                    .map_err(|_| bad("N is not a whole number"))?;
                if count == 0 {
                    return Err(bad("need N >= 1"));
                }
                Ok(ShardSpec::Auto { count })
            }
            None if arg.trim() == "auto" => Err(bad(
                "give the number of shards too: auto/N (N = the array's task count or the \
                 Job's completions)",
            )),
            None => Err(bad(
                "expected I/N with 1 <= I <= N, e.g. 2/8, or auto/N (I from the scheduler)",
            )),
            Some(_) => Shard::parse(arg).map(ShardSpec::Fixed),
        }
    }
}

impl core::fmt::Display for ShardSpec {
    /// As the argument is written: `I/N` (1-based) or `auto/N`.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ShardSpec::Fixed(s) => write!(f, "{}/{}", s.index + 1, s.count),
            ShardSpec::Auto { count } => write!(f, "auto/{count}"),
        }
    }
}

impl ShardSpec {
    /// The shard: a fixed one as it is, `auto/N`'s index from the scheduler that started
    /// this process ([`Shard::from_scheduler`]; `env` looks a variable up).
    pub fn resolve(self, env: impl Fn(&str) -> Option<String>) -> Result<Shard, SweepError> {
        match self {
            ShardSpec::Fixed(s) => Ok(s),
            ShardSpec::Auto { count } => {
                Shard::from_scheduler(count, env).map_err(|(var, why)| SweepError::ShardEnv {
                    arg: self.to_string(),
                    var,
                    why,
                })
            }
        }
    }
}

impl Shard {
    /// Parse the `--shard` argument: `I/N` (1-based, [`Shard::parse`]) or `auto/N`, whose
    /// index comes from the scheduler that started this process ([`Shard::from_scheduler`]);
    /// `env` looks a variable up (`std::env::var` in the CLI, a table in tests).
    pub fn resolve(arg: &str, env: impl Fn(&str) -> Option<String>) -> Result<Self, SweepError> {
        arg.parse::<ShardSpec>()?.resolve(env).map_err(|e| match e {
            // The argument as given, not as [`ShardSpec`] writes it.
            SweepError::ShardEnv { var, why, .. } => SweepError::ShardEnv {
                arg: arg.to_string(),
                var,
                why,
            },
            e => e,
        })
    }

    /// Shard `?` of `count`, the 0-based index taken from the scheduler's environment (`env`
    /// looks a variable up):
    /// - a Slurm job array ([`SLURM_ARRAY_TASK_ID`]): index = ID − [`SLURM_ARRAY_TASK_MIN`]
    ///   (array ids may start anywhere, `--array=1-N` as well as `0-(N-1)`; MIN is taken as 0
    ///   when unset). Where Slurm sets them, [`SLURM_ARRAY_TASK_COUNT`] must equal `count`
    ///   and [`SLURM_ARRAY_TASK_MAX`] − MIN + 1 too (the ids contiguous: no step, no list —
    ///   with `--array=1-7:2` the four tasks would not tile four shards);
    /// - a Kubernetes Indexed Job ([`JOB_COMPLETION_INDEX`], 0-based, `completions: count`).
    ///
    /// Exactly one of the two must be set. The error is the variable at fault and why, naming
    /// the variable and what is allowed.
    pub fn from_scheduler(
        count: u64,
        env: impl Fn(&str) -> Option<String>,
    ) -> Result<Self, (&'static str, String)> {
        let number = |var: &'static str| -> Result<Option<u64>, (&'static str, String)> {
            match env(var) {
                None => Ok(None),
                Some(v) => v.parse::<u64>().map(Some).map_err(|_| {
                    (
                        var,
                        format!("{var}=`{}` is not a whole number (0 or more)", token(&v)),
                    )
                }),
            }
        };
        let last = count - 1;
        let slurm = env(SLURM_ARRAY_TASK_ID).is_some();
        let k8s = env(JOB_COMPLETION_INDEX).is_some();
        let index = match (slurm, k8s) {
            (false, false) => {
                return Err((
                    "SLURM_ARRAY_TASK_ID/JOB_COMPLETION_INDEX",
                    format!(
                        "`auto` takes the shard from {SLURM_ARRAY_TASK_ID} (a Slurm job array) \
                         or {JOB_COMPLETION_INDEX} (a Kubernetes Indexed Job), and neither is \
                         set; run it as a task of one, or give I/N"
                    ),
                ));
            }
            (true, true) => {
                return Err((
                    "SLURM_ARRAY_TASK_ID/JOB_COMPLETION_INDEX",
                    format!(
                        "both {SLURM_ARRAY_TASK_ID} and {JOB_COMPLETION_INDEX} are set, so the \
                         scheduler is ambiguous; unset the one that is not this job's, or give \
                         I/N"
                    ),
                ));
            }
            (false, true) => {
                let i = number(JOB_COMPLETION_INDEX)?.unwrap_or_default();
                if i > last {
                    return Err((
                        JOB_COMPLETION_INDEX,
                        format!(
                            "{JOB_COMPLETION_INDEX}={i} is not a shard of {count}: allowed \
                             0..={last} (0-based; the Job's completions must be {count})"
                        ),
                    ));
                }
                i
            }
            (true, false) => {
                let id = number(SLURM_ARRAY_TASK_ID)?.unwrap_or_default();
                let min = number(SLURM_ARRAY_TASK_MIN)?;
                let base = min.unwrap_or(0);
                let min_text = match min {
                    Some(m) => format!("{SLURM_ARRAY_TASK_MIN}={m}"),
                    None => format!("0 ({SLURM_ARRAY_TASK_MIN} unset)"),
                };
                if let Some(c) = number(SLURM_ARRAY_TASK_COUNT)?
                    && c != count
                {
                    return Err((
                        SLURM_ARRAY_TASK_COUNT,
                        format!(
                            "{SLURM_ARRAY_TASK_COUNT}={c}, but the sweep is split into {count}: \
                             submit the array with {count} tasks (--array=0-{last}) or give \
                             auto/{c}"
                        ),
                    ));
                }
                if let Some(max) = number(SLURM_ARRAY_TASK_MAX)?
                    && max.checked_sub(base) != Some(last)
                {
                    return Err((
                        SLURM_ARRAY_TASK_MAX,
                        format!(
                            "{SLURM_ARRAY_TASK_MAX}={max} with a first id of {min_text}: the \
                             array's ids must run contiguously over {count} values (e.g. \
                             --array=0-{last} or --array=1-{count}; no step, no list)"
                        ),
                    ));
                }
                match id.checked_sub(base) {
                    Some(i) if i <= last => i,
                    Some(i) => {
                        return Err((
                            SLURM_ARRAY_TASK_ID,
                            format!(
                                "{SLURM_ARRAY_TASK_ID}={id} less {min_text} is {i}, not a shard \
                                 of {count}: allowed 0..={last} (submit the array as \
                                 --array=0-{last} or --array=1-{count})"
                            ),
                        ));
                    }
                    None => {
                        return Err((
                            SLURM_ARRAY_TASK_ID,
                            format!(
                                "{SLURM_ARRAY_TASK_ID}={id} is below the array's first id, \
                                 {min_text}"
                            ),
                        ));
                    }
                }
            }
        };
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::*;

    /// `Shard::resolve(arg)` with exactly the variables `vars` set.
    fn resolve_with(arg: &str, vars: &[(&str, &str)]) -> Result<Shard, SweepError> {
        Shard::resolve(arg, |k| {
            vars.iter()
                .find(|(name, _)| *name == k)
                .map(|(_, v)| v.to_string())
        })
    }

    /// The variable and the message of a `--shard auto/N` that must fail.
    fn env_error(arg: &str, vars: &[(&str, &str)]) -> (&'static str, String) {
        match resolve_with(arg, vars) {
            Err(e @ SweepError::ShardEnv { var, .. }) => (var, e.to_string()),
            other => panic!("{arg} with {vars:?}: {other:?}"),
        }
    }

    #[test]
    fn the_spec_reads_the_grammar_and_asks_the_scheduler_only_on_resolve() {
        let spec: ShardSpec = "auto/4".parse().expect("auto");
        assert_eq!(spec, ShardSpec::Auto { count: 4 });
        assert_eq!(spec.to_string(), "auto/4");
        let fixed: ShardSpec = " 2/8".parse().expect("fixed");
        assert_eq!(fixed, ShardSpec::Fixed(Shard { index: 1, count: 8 }));
        assert_eq!(fixed.to_string(), "2/8");
        // A fixed shard never looks at the environment.
        assert_eq!(
            fixed.resolve(|_| panic!("asked the scheduler")).ok(),
            Some(Shard { index: 1, count: 8 })
        );
        let env = |k: &str| (k == JOB_COMPLETION_INDEX).then(|| "3".to_string());
        assert_eq!(spec.resolve(env).ok(), Some(Shard { index: 3, count: 4 }));
        for bad in ["auto", "auto/0", "auto/x", "3/2", "x", "0/1"] {
            assert!(
                matches!(bad.parse::<ShardSpec>(), Err(SweepError::BadShard { .. })),
                "{bad}"
            );
        }
        // Without a variable: the scheduler's refusal names the argument.
        match spec.resolve(|_| None) {
            Err(SweepError::ShardEnv { arg, .. }) => assert_eq!(arg, "auto/4"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn auto_shard_takes_the_index_from_slurm_or_kubernetes() {
        let shard = |index, count| Shard { index, count };
        // Kubernetes Indexed Job: JOB_COMPLETION_INDEX is 0-based.
        for i in 0..4 {
            let v = i.to_string();
            assert_eq!(
                resolve_with("auto/4", &[(JOB_COMPLETION_INDEX, &v)]).expect("k8s"),
                shard(i, 4)
            );
        }
        // Slurm, --array=0-3: the id is the index.
        assert_eq!(
            resolve_with("auto/4", &[(SLURM_ARRAY_TASK_ID, "2")]).expect("no MIN"),
            shard(2, 4)
        );
        // Slurm, --array=1-4 (MIN 1) and --array=100-103: ID − MIN.
        let slurm = |id: &str, min: &str| {
            resolve_with(
                "auto/4",
                &[
                    (SLURM_ARRAY_TASK_ID, id),
                    (SLURM_ARRAY_TASK_MIN, min),
                    (
                        SLURM_ARRAY_TASK_MAX,
                        &(min.parse::<u64>().expect("min") + 3).to_string(),
                    ),
                    (SLURM_ARRAY_TASK_COUNT, "4"),
                ],
            )
        };
        assert_eq!(slurm("1", "1").expect("first"), shard(0, 4));
        assert_eq!(slurm("4", "1").expect("last"), shard(3, 4));
        assert_eq!(slurm("102", "100").expect("offset"), shard(2, 4));
        // One shard: the only index.
        assert_eq!(
            resolve_with("auto/1", &[(JOB_COMPLETION_INDEX, "0")]).expect("one"),
            Shard::ALL
        );
        // I/N still parses, and ignores the environment.
        assert_eq!(
            resolve_with("3/4", &[(JOB_COMPLETION_INDEX, "0")]).expect("I/N"),
            shard(2, 4)
        );
        // The shards of auto/N tile the runs like those of I/N.
        let total = 103;
        let mut next = 0;
        for id in 1..=7 {
            let r = resolve_with(
                "auto/7",
                &[
                    (SLURM_ARRAY_TASK_ID, &id.to_string()),
                    (SLURM_ARRAY_TASK_MIN, "1"),
                ],
            )
            .expect("shard")
            .range(total);
            assert_eq!(r.start, next);
            next = r.end;
        }
        assert_eq!(next, total);
    }

    #[test]
    fn auto_shard_refuses_missing_garbage_and_out_of_range_variables_naming_them() {
        // Neither variable set, or both.
        let (var, e) = env_error("auto/4", &[]);
        assert_eq!(var, "SLURM_ARRAY_TASK_ID/JOB_COMPLETION_INDEX");
        assert!(
            e.starts_with("shard `auto/4`: `auto` takes the shard from SLURM_ARRAY_TASK_ID")
                && e.contains("JOB_COMPLETION_INDEX (a Kubernetes Indexed Job)")
                && e.contains("neither is set"),
            "{e}"
        );
        let (_, e) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "0"), (JOB_COMPLETION_INDEX, "0")],
        );
        assert!(
            e.contains("both SLURM_ARRAY_TASK_ID and JOB_COMPLETION_INDEX"),
            "{e}"
        );
        // Garbage in each variable, named with what is allowed.
        for var in [
            SLURM_ARRAY_TASK_ID,
            SLURM_ARRAY_TASK_MIN,
            SLURM_ARRAY_TASK_MAX,
            SLURM_ARRAY_TASK_COUNT,
        ] {
            for junk in ["x", "", "-1", "1.5", "0x2", "99999999999999999999"] {
                let mut vars = vec![(SLURM_ARRAY_TASK_ID, "1"), (SLURM_ARRAY_TASK_MIN, "1")];
                vars.retain(|(k, _)| *k != var);
                vars.push((var, junk));
                let (at, e) = env_error("auto/4", &vars);
                assert_eq!(at, var, "{e}");
                assert_eq!(
                    e,
                    format!("shard `auto/4`: {var}=`{junk}` is not a whole number (0 or more)")
                );
            }
        }
        let (at, e) = env_error("auto/4", &[(JOB_COMPLETION_INDEX, "two")]);
        assert_eq!(at, JOB_COMPLETION_INDEX);
        assert!(
            e.contains("JOB_COMPLETION_INDEX=`two` is not a whole number"),
            "{e}"
        );
        // A long value is cut, with its length.
        let long = "7".repeat(500);
        let (_, e) = env_error("auto/4", &[(JOB_COMPLETION_INDEX, &long)]);
        assert!(e.contains("(500 characters)") && e.len() < 200, "{e}");
        // Out of range.
        let (at, e) = env_error("auto/4", &[(JOB_COMPLETION_INDEX, "4")]);
        assert_eq!(at, JOB_COMPLETION_INDEX);
        assert_eq!(
            e,
            "shard `auto/4`: JOB_COMPLETION_INDEX=4 is not a shard of 4: allowed 0..=3 \
             (0-based; the Job's completions must be 4)"
        );
        let (at, e) = env_error("auto/4", &[(SLURM_ARRAY_TASK_ID, "4")]);
        assert_eq!(at, SLURM_ARRAY_TASK_ID);
        assert!(
            e.contains("SLURM_ARRAY_TASK_ID=4 less 0 (SLURM_ARRAY_TASK_MIN unset) is 4")
                && e.contains("allowed 0..=3")
                && e.contains("--array=1-4"),
            "{e}"
        );
        // TASK_MIN offset: id 5 of an array from 1 is index 4, out of range for 4 shards;
        // an id below MIN is named.
        let (_, e) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "5"), (SLURM_ARRAY_TASK_MIN, "1")],
        );
        assert!(
            e.contains("SLURM_ARRAY_TASK_ID=5 less SLURM_ARRAY_TASK_MIN=1 is 4"),
            "{e}"
        );
        let (at, e) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "0"), (SLURM_ARRAY_TASK_MIN, "1")],
        );
        assert_eq!(at, SLURM_ARRAY_TASK_ID);
        assert!(
            e.contains(
                "SLURM_ARRAY_TASK_ID=0 is below the array's first id, SLURM_ARRAY_TASK_MIN=1"
            ),
            "{e}"
        );
        // COUNT disagrees with N: even a valid-looking id is refused.
        let (at, e) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "0"), (SLURM_ARRAY_TASK_COUNT, "8")],
        );
        assert_eq!(at, SLURM_ARRAY_TASK_COUNT);
        assert_eq!(
            e,
            "shard `auto/4`: SLURM_ARRAY_TASK_COUNT=8, but the sweep is split into 4: submit \
             the array with 4 tasks (--array=0-3) or give auto/8"
        );
        // A stepped array (--array=1-7:2: ids 1, 3, 5, 7; COUNT 4): MAX gives it away.
        let (at, e) = env_error(
            "auto/4",
            &[
                (SLURM_ARRAY_TASK_ID, "3"),
                (SLURM_ARRAY_TASK_MIN, "1"),
                (SLURM_ARRAY_TASK_MAX, "7"),
                (SLURM_ARRAY_TASK_COUNT, "4"),
            ],
        );
        assert_eq!(at, SLURM_ARRAY_TASK_MAX);
        assert!(
            e.contains("SLURM_ARRAY_TASK_MAX=7 with a first id of SLURM_ARRAY_TASK_MIN=1")
                && e.contains("no step, no list"),
            "{e}"
        );
        let (at, _) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "3"), (SLURM_ARRAY_TASK_MAX, "2")],
        );
        assert_eq!(at, SLURM_ARRAY_TASK_MAX);
        // The argument itself.
        for (arg, why) in [
            ("auto", "give the number of shards too: auto/N"),
            ("auto/0", "need N >= 1"),
            ("auto/x", "N is not a whole number"),
            ("auto/", "N is not a whole number"),
            ("3", "expected I/N with 1 <= I <= N, e.g. 2/8, or auto/N"),
            ("0/4", "need 1 <= I <= N"),
        ] {
            match resolve_with(arg, &[(JOB_COMPLETION_INDEX, "0")]) {
                Err(SweepError::BadShard { arg: a, why: w }) => {
                    assert_eq!(a, arg);
                    assert!(w.starts_with(why), "{arg}: {w}");
                }
                other => panic!("{arg}: {other:?}"),
            }
        }
        // `auto` is an argument, not a header: a file's first line never says it.
        assert!(Shard::parse("auto/4").is_err());
    }
}
