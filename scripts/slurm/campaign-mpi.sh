#!/usr/bin/env bash
# A campaign as one MPI task farm in one allocation: rank 0 reads the manifest, schedules the cases
# (largest first) and alone writes OUTPUT; every task solves cases (docs/decisions.md, 63). Rerunning the
# job resumes: finished cases are kept, also when a task died.
#
#   MANIFEST=/path/campaign.json OUTPUT=/path/results.h5 \
#     sbatch --ntasks=8 --cpus-per-task=4 scripts/slurm/campaign-mpi.sh
#
# MANIFEST, OUTPUT (required); TOUGHNESS_BIN (default: toughness on PATH, built with MPI: `toughness
# version` says "MPI task farm on"); LAUNCHER=mpirun (default: Open MPI's mpirun reads the Slurm
# allocation; as root it needs OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1) or srun (needs
# Slurm's PMIx plugin for the MPI library: srun --mpi=list). Cases at once per task: SLURM_CPUS_PER_TASK
# (default 1). Extra arguments go to `toughness run` (--retry-failed, --force, --json).
#SBATCH --job-name=toughness-campaign
#SBATCH --output=toughness-campaign-%j.out
set -euo pipefail
: "${MANIFEST:?set MANIFEST to the campaign manifest}" "${OUTPUT:?set OUTPUT to the results file}"
: "${SLURM_NTASKS:?run inside a Slurm allocation (sbatch --ntasks=N)}"
bin="${TOUGHNESS_BIN:-toughness}"
per_task="${SLURM_CPUS_PER_TASK:-1}"
run=("$bin" run "$MANIFEST" -o "$OUTPUT" -j "$per_task" "$@")
case "${LAUNCHER:-mpirun}" in
  # one slot per task, each task bound to its own cores
  mpirun) exec mpirun -np "$SLURM_NTASKS" --map-by "slot:PE=$per_task" "${run[@]}" ;;
  # srun (22.05 and later) does not inherit --cpus-per-task from the allocation: pass it on
  srun) exec srun --mpi=pmix --ntasks="$SLURM_NTASKS" --cpus-per-task="$per_task" "${run[@]}" ;;
  *) echo "campaign-mpi: LAUNCHER must be mpirun or srun, found ${LAUNCHER}" >&2; exit 2 ;;
esac
