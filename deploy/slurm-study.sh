#!/usr/bin/env bash
# A study spread over a Slurm job array: one shard per array task, then
# one merge job after all of them.
#
#   SHARDS=16 RACES=10000 sbatch --array=0-15 deploy/slurm-study.sh
#   sbatch --dependency=afterok:<array job id> --export=ALL,MERGE=1 deploy/slurm-study.sh
#
# Each shard writes to $OUT/shard-<i>; an interrupted task resumes where it
# stopped when resubmitted (the race store is append-only).
#SBATCH --job-name=gne-study
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=gne-study-%A_%a.log
set -euo pipefail

SHARDS=${SHARDS:?set SHARDS to the number of array tasks}
RACES=${RACES:-10000}
SEED=${SEED:-0}
SCENARIO=${SCENARIO:-paper}   # a built-in name (gne scenarios) or a file every task can read
OUT=${OUT:-results/study}
GNE=${GNE:-./target/release/gne}
EXTRA=${EXTRA:-}   # e.g. "--ego-policy adaptive" (must be the same for every shard)

if [[ -n "${MERGE:-}" ]]; then
    dirs=()
    for ((i = 0; i < SHARDS; i++)); do dirs+=("$OUT/shard-$i"); done
    "$GNE" merge "${dirs[@]}" --out "$OUT/merged" --json > "$OUT/summary.json"
    exit 0
fi

i=${SLURM_ARRAY_TASK_ID:?run as an array job: sbatch --array=0-$((SHARDS - 1))}
# shellcheck disable=SC2086
"$GNE" study --scenario "$SCENARIO" --races "$RACES" --seed "$SEED" --shard "$i/$SHARDS" \
    --jobs "${SLURM_CPUS_PER_TASK:-2}" --out "$OUT/shard-$i" --json $EXTRA \
    > "$OUT/shard-$i.json"
