#!/usr/bin/env bash
# Merge the part files of a sharded campaign (campaign-array.sh) into one results file. Submit it to
# run after every array task has succeeded:
#
#   PARTS_DIR=/path/parts OUTPUT=/path/results.h5 \
#     sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/campaign-merge.sh
#
# It merges every part-*.h5 in PARTS_DIR: use a fresh folder per shard count.
# PARTS_DIR (required) the folder holding part-*.h5.
# OUTPUT (required)    the merged results file.
# TOUGHNESS_BIN        the program (default: toughness on PATH).
#SBATCH --job-name=toughness-merge
#SBATCH --output=toughness-merge-%j.out
#SBATCH --ntasks=1
set -euo pipefail
: "${PARTS_DIR:?set PARTS_DIR to the folder with the part files}" "${OUTPUT:?set OUTPUT to the merged results file}"
shopt -s nullglob
parts=("$PARTS_DIR"/part-*.h5)
[ ${#parts[@]} -gt 0 ] || { echo "campaign-merge: no part-*.h5 in $PARTS_DIR" >&2; exit 1; }
mkdir -p "$(dirname "$OUTPUT")"
exec "${TOUGHNESS_BIN:-toughness}" merge "${parts[@]}" -o "$OUTPUT"
