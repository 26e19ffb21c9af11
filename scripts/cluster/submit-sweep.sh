#!/usr/bin/env bash
# Submit a sharded `sdu sweep` to Slurm: a job array of N tasks (one shard each), then the
# merge as a job that starts only when every task has succeeded (docs/cluster.md).
#
#   scripts/cluster/submit-sweep.sh N OUT_DIR SWEEP_OPTIONS…
#
# e.g. scripts/cluster/submit-sweep.sh 100 /shared/sweep1 --concept oleo --random 10000000 \
#          --param strut.oleo.orifice_radius_m=0.002..0.01:2
# Prints `array=ID merge=ID`; the merged CSV is OUT_DIR/all.csv, the logs OUT_DIR/*.log.
# $SDU (the binary, default `sdu`) and extra sbatch options in $SBATCH_OPTS (e.g. "-p long
# -c 4") reach both jobs; $MAX_RUNNING caps the tasks running at once (`--array=1-N%M`).
# OUT_DIR must be on a file system every node sees.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if (($# < 3)); then
    echo "usage: $0 N OUT_DIR SWEEP_OPTIONS…" >&2
    exit 2
fi
n=$1 out=$2
shift 2
mkdir -p "$out"
out=$(cd "$out" && pwd)
read -r -a extra <<<"${SBATCH_OPTS:-}"
array=$(sbatch --parsable "${extra[@]}" --array=1-"$n"${MAX_RUNNING:+%$MAX_RUNNING} --output="$out/shard-%a.log" \
    "$here/sweep-shard.sbatch" "$n" "$out" "$@")
array=${array%%;*}
merge=$(sbatch --parsable "${extra[@]}" --dependency=afterok:"$array" --output="$out/merge.log" \
    "$here/sweep-merge.sbatch" "$out" "$out/all.csv")
echo "array=$array merge=${merge%%;*}"
