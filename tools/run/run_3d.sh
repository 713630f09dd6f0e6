#!/usr/bin/env bash
# run_3d.sh [SCENARIO] (make run-3d): a 3-D case (default: the 90-degree turn,
# sim/scenarios/turn90.ini) with the simulator and the controller as two
# processes in lockstep over LCM inside a private network namespace; CSV, the
# paper's figures (tools/plot/plot_run.py) and the 3-D ones (tools/plot/plot_3d.py) into
# runs/NAME/ (an earlier run's folder is replaced; any other content is refused).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build}
scenario=${1:-sim/scenarios/turn90.ini}
[ -r "$scenario" ] || { echo "run_3d: cannot read scenario $scenario" >&2; exit 2; }
missing=()
for p in cablesim cablemgr-node; do
    [ -x "$build/bin/$p" ] || missing+=("$build/bin/$p")
done
if ((${#missing[@]})); then
    echo "run_3d: building ${missing[*]}"
    make -j2 "${missing[@]}"
fi

name=$(basename "$scenario" .ini)
out=runs/$name
source tools/run/run_dir.sh
prepare_run_dir "$out"
echo "run_3d: $scenario: cablesim and cablemgr-node in lockstep over LCM"
start=$(date +%s.%N)
rc=0
tools/run/lockstep_lcm.sh "$scenario" "$out" --quiet "${RUN_FORCE[@]}" || rc=$?
wall=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
# nothing to draw when the run never started (a refused folder, a bad scenario)
[ -e "$out/timeseries.csv" ] || exit $((rc ? rc : 1))
# the figures of whatever the run wrote, also when it did not end settled
.venv/bin/python tools/plot/plot_run.py "$out" >/dev/null
.venv/bin/python tools/plot/plot_3d.py "$out" >/dev/null

echo
cat "$out/summary.txt"
echo
echo "run_3d: done in $wall s (cablesim exit status $rc). Output in $out/:"
for f in timeseries.csv shapes.csv summary.txt summary.json node.log scope.png tension.png constraint.png \
    shapes.png plan.png shapes3d.png tension_spectrum.png; do
    [ -e "$out/$f" ] && printf '  %s\n' "$out/$f"
done
exit $rc
