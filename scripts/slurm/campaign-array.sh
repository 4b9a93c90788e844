#!/usr/bin/env bash
# One shard of a campaign per Slurm array task: task i of N runs the cases with index % N == i
# (`toughness run --shard i/N`) into its own results file PARTS_DIR/part-i.h5.
#
#   MANIFEST=/path/campaign.json PARTS_DIR=/path/parts \
#     sbatch --array=0-7 --cpus-per-task=4 scripts/slurm/campaign-array.sh
#
# (sbatch passes its environment on by default; submit-campaign.sh does both jobs at once.)
# MANIFEST (required)  the campaign manifest.
# PARTS_DIR (required) folder for the part files (created); merge them with campaign-merge.sh.
# TOUGHNESS_BIN        the program (default: toughness on PATH).
# Cases run at once: SLURM_CPUS_PER_TASK (default 1), passed as `-j`. A task that is requeued or
# resubmitted resumes: the cases already in its part file are skipped. N is the array's task count and
# i counts from the array's first index, so the array must be a plain range (--array=0-7, no step).
#SBATCH --job-name=toughness-shard
#SBATCH --output=toughness-shard-%A_%a.out
set -euo pipefail
: "${MANIFEST:?set MANIFEST to the campaign manifest}" "${PARTS_DIR:?set PARTS_DIR to the folder for the part files}"
: "${SLURM_ARRAY_TASK_ID:?not an array task (submit with sbatch --array=0-K)}"
n=$SLURM_ARRAY_TASK_COUNT i=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
if [ $((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1)) -ne "$n" ]; then
  echo "campaign-array: --array must be a plain range like 0-$((n - 1)), found $n tasks in" \
    "$SLURM_ARRAY_TASK_MIN-$SLURM_ARRAY_TASK_MAX" >&2
  exit 2
fi
mkdir -p "$PARTS_DIR"
exec "${TOUGHNESS_BIN:-toughness}" run "$MANIFEST" -o "$PARTS_DIR/part-$i.h5" --shard "$i/$n" \
  -j "${SLURM_CPUS_PER_TASK:-1}"
