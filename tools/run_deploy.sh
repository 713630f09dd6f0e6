#!/usr/bin/env bash
# The main job (make run): the paper's deployment case, 1600 ft -> 2200 ft at
# 70 lb, with the simulator and the controller as two processes in lockstep
# over LCM inside a private network namespace; CSV and PNG figures into
# runs/deploy/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
missing=()
for p in cablesim cablemgr-node; do
    [ -x "$build/bin/$p" ] || missing+=("$build/bin/$p")
done
[ -f "$build/gen/py/cablemgr/__init__.py" ] || missing+=(gen-py)
if ((${#missing[@]})); then
    echo "run_deploy: building ${missing[*]}"
    make -j2 "${missing[@]}"
fi

out=runs/deploy
rm -rf "$out"
mkdir -p "$out"
echo "run_deploy: deployment 1600 ft -> 2200 ft at 70 lb: cablesim and cablemgr-node in lockstep over LCM"
start=$(date +%s.%N)
tools/lockstep_lcm.sh sim/scenarios/deploy.ini "$out" --quiet
wall=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
.venv/bin/python tools/plot_run.py "$out" >/dev/null

echo
cat "$out/summary.txt"
echo
echo "run_deploy: done in $wall s. Output in $out/:"
for f in timeseries.csv shapes.csv summary.txt summary.json node.log scope.png tension.png constraint.png shapes.png; do
    printf '  %s\n' "$out/$f"
done
