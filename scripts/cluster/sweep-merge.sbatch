#!/bin/bash
# The merge of a sharded `sdu sweep`, after its array (docs/cluster.md):
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID sweep-merge.sbatch OUT_DIR MERGED.csv
#
# streams OUT_DIR/shard-*.csv into MERGED.csv, byte for byte the unsharded sweep, or refuses
# (exit 2) a missing, duplicate, interrupted or truncated shard, naming it. A MERGED name
# ending in .parquet writes the same sweep as Apache Parquet: the file of the unsharded
# `sdu sweep … --out MERGED.parquet`, byte for byte.
#SBATCH --job-name=sdu-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=256M
#SBATCH --time=01:00:00
set -euo pipefail
if (($# != 2)); then
    echo "usage: sbatch --dependency=afterok:ARRAY_JOB_ID $0 OUT_DIR MERGED.csv|MERGED.parquet" >&2
    exit 2
fi
shopt -s nullglob
shards=("$1"/shard-*.csv)
exec "${SDU:-sdu}" sweep merge "${shards[@]}" --out "$2"
