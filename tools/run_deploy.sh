#!/usr/bin/env bash
# The deployment case (1600 ft -> 2200 ft at 70 lb, 6 ft/s): runs cablesim with
# the controller in process and writes runs/deploy/.
set -euo pipefail
cd "$(dirname "$0")/.."

out=runs/deploy
bin=build/bin/cablesim
[ -x "$bin" ] || { echo "run_deploy: $bin is not built (run make)" >&2; exit 1; }

"$bin" run sim/scenarios/deploy.ini --out "$out"
echo
echo "run_deploy: output in $out/: timeseries.csv, shapes.csv, summary.txt"
