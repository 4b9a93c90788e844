#!/usr/bin/env bash
# Set up, build, and run the example campaign through to its report:
#   results/quickstart.h5 and results/quickstart-report/index.html
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
start=$(date +%s%N)
./build/toughness run examples/campaigns/quickstart.json -o results/quickstart.h5
end=$(date +%s%N)
./build/toughness report results/quickstart.h5 -o results/quickstart-report
ms=$(( (end - start) / 1000000 ))
printf 'quickstart campaign: %d.%03d s wall time; report: results/quickstart-report/index.html\n' $((ms / 1000)) $((ms % 1000))
