#!/usr/bin/env bash
# A campaign in one multi-task allocation: each of the SLURM_NTASKS tasks runs its own shard
# (`toughness run --shard RANK/NTASKS`) into PARTS_DIR/part-RANK.h5, then the parts are merged into
# OUTPUT. toughness does no MPI communication (docs/decisions.md, 11); the launcher only starts the
# tasks. Several tasks must not write to one results file: its lock refuses a second writer.
#
#   MANIFEST=/path/campaign.json OUTPUT=/path/results.h5 \
#     sbatch --ntasks=8 --cpus-per-task=4 scripts/slurm/campaign-mpi.sh
#
# MANIFEST, OUTPUT (required); PARTS_DIR (default: OUTPUT without .h5, plus .parts);
# TOUGHNESS_BIN (default: toughness on PATH); LAUNCHER=srun (default) or mpirun (Open MPI's mpirun
# reads the Slurm allocation; as root it needs OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1).
# Cases run at once per task: SLURM_CPUS_PER_TASK (default 1).
#SBATCH --job-name=toughness-campaign
#SBATCH --output=toughness-campaign-%j.out
set -euo pipefail
: "${MANIFEST:?set MANIFEST to the campaign manifest}" "${OUTPUT:?set OUTPUT to the results file}"
: "${SLURM_NTASKS:?run inside a Slurm allocation (sbatch --ntasks=N)}"
export MANIFEST TOUGHNESS_BIN="${TOUGHNESS_BIN:-toughness}" PARTS_DIR="${PARTS_DIR:-${OUTPUT%.h5}.parts}"
export CASES_AT_ONCE="${SLURM_CPUS_PER_TASK:-1}"
mkdir -p "$PARTS_DIR"
# each task finds its rank in SLURM_PROCID (srun) or OMPI_COMM_WORLD_RANK (mpirun); $1 is the task count
# shellcheck disable=SC2016
task='r=${OMPI_COMM_WORLD_RANK:-${SLURM_PROCID:?no rank}}
exec "$TOUGHNESS_BIN" run "$MANIFEST" -o "$PARTS_DIR/part-$r.h5" --shard "$r/$1" -j "$CASES_AT_ONCE"'
case "${LAUNCHER:-srun}" in
  # srun (22.05 and later) does not inherit --cpus-per-task from the allocation: pass it on
  srun) srun --ntasks="$SLURM_NTASKS" --cpus-per-task="$CASES_AT_ONCE" bash -c "$task" shard "$SLURM_NTASKS" ;;
  mpirun) mpirun -np "$SLURM_NTASKS" -x MANIFEST -x TOUGHNESS_BIN -x PARTS_DIR -x CASES_AT_ONCE \
    bash -c "$task" shard "$SLURM_NTASKS" ;;
  *) echo "campaign-mpi: LAUNCHER must be srun or mpirun, found ${LAUNCHER}" >&2; exit 2 ;;
esac
parts=()
for ((r = 0; r < SLURM_NTASKS; r++)); do parts+=("$PARTS_DIR/part-$r.h5"); done
exec "$TOUGHNESS_BIN" merge "${parts[@]}" -o "$OUTPUT"
