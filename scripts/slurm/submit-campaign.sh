#!/usr/bin/env bash
# Submit a campaign as a Slurm job array of K shards (campaign-array.sh) and a merge job that runs
# once every shard has succeeded (campaign-merge.sh, --dependency=afterok). Prints the two job ids.
#
#   bash scripts/slurm/submit-campaign.sh examples/campaigns/quickstart.json results/quickstart.h5 --shards 8
#
# The parts go to PARTS_DIR (default: OUTPUT without .h5, plus .parts), the Slurm logs next to them;
# submitting again with the same K resumes every shard where it stopped.
# CPUS_PER_TASK (default 1): cores, and cases run at once, per shard. TOUGHNESS_BIN: the program
# (default: toughness on PATH). Other sbatch options through sbatch's own variables
# (SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...). Output on stdout:
#   array_job=<id>
#   merge_job=<id>
set -euo pipefail
usage() { echo "usage: $0 MANIFEST OUTPUT [--shards K]" >&2; exit 2; }
[ $# -ge 2 ] || usage
manifest=$1 output=$2 shards=${SHARDS:-4}
shift 2
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) [ $# -ge 2 ] || usage; shards=$2; shift 2 ;;
    --shards=*) shards=${1#--shards=}; shift ;;
    *) usage ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit-campaign: --shards: expected a positive integer, found '$shards'" >&2; exit 2; }
[ -f "$manifest" ] || { echo "submit-campaign: no manifest $manifest" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bin=${TOUGHNESS_BIN:-$(command -v toughness || true)}
if [ -z "$bin" ] || [ ! -x "$bin" ]; then
  echo "submit-campaign: set TOUGHNESS_BIN to the toughness program (none on PATH, or not executable)" >&2
  exit 2
fi
# absolute paths, passed in the environment (--export=ALL) so that spaces and commas survive
MANIFEST=$(realpath "$manifest") OUTPUT=$(realpath -m "$output") TOUGHNESS_BIN=$(realpath "$bin")
PARTS_DIR=$(realpath -m "${PARTS_DIR:-${OUTPUT%.h5}.parts}")
export MANIFEST OUTPUT TOUGHNESS_BIN PARTS_DIR
mkdir -p "$PARTS_DIR"
# resubmitting with the same K resumes each shard; parts of another K must not be mixed with these
if [ -f "$PARTS_DIR/shards" ] && [ "$(cat "$PARTS_DIR/shards")" != "$shards" ]; then
  echo "submit-campaign: $PARTS_DIR holds the parts of $(cat "$PARTS_DIR/shards") shards, not $shards;" \
    "use another PARTS_DIR (or the same --shards)" >&2
  exit 2
fi
echo "$shards" >"$PARTS_DIR/shards"
array=$(sbatch --parsable --export=ALL --array="0-$((shards - 1))" --cpus-per-task="${CPUS_PER_TASK:-1}" \
  --output="$PARTS_DIR/slurm-%A_%a.out" "$here/campaign-array.sh")
array=${array%%;*}
merge=$(sbatch --parsable --export=ALL --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$PARTS_DIR/slurm-merge-%j.out" "$here/campaign-merge.sh")
echo "array_job=$array"
echo "merge_job=${merge%%;*}"
