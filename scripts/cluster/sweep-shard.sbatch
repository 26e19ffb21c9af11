#!/bin/bash
# One shard of an `sdu sweep`, as one task of a Slurm job array (docs/cluster.md):
#
#   sbatch --array=1-N sweep-shard.sbatch N OUT_DIR SWEEP_OPTIONS…
#
# writes OUT_DIR/shard-<task id>.csv. `--shard auto/N` takes the shard from the task's id
# (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN) and checks the array's task count against N,
# so a mis-sized array is refused by every task (exit 2) instead of leaving runs out.
# The binary is $SDU (default: `sdu` on PATH). Options on sbatch's command line override
# the directives below (e.g. `sbatch -c 8 …`: the sweep then runs 8 threads).
#SBATCH --job-name=sdu-sweep
#SBATCH --cpus-per-task=1
#SBATCH --mem=256M
#SBATCH --time=02:00:00
set -uo pipefail
if (($# < 3)); then
    echo "usage: sbatch --array=1-N $0 N OUT_DIR SWEEP_OPTIONS…" >&2
    exit 2
fi
n=$1 out=$2
shift 2
"${SDU:-sdu}" sweep "$@" --threads "${SLURM_CPUS_PER_TASK:-1}" --no-progress \
    --shard "auto/$n" --out "$out/shard-$SLURM_ARRAY_TASK_ID.csv"
rc=$?
# Exit 1 means some runs failed: the shard is complete and each failed row says why, which
# is a result, not a broken task; report it and let the merge (afterok) go on. Bad input (2)
# and an interrupted shard (130: time limit, preemption; its rows kept, marked) stay
# failures: the merge would refuse them anyway.
if ((rc == 1)); then
    echo "sdu-sweep: shard $SLURM_ARRAY_TASK_ID: some runs failed (status column); shard complete" >&2
    rc=0
fi
exit "$rc"
