#!/usr/bin/env bash
# The main job (make run): the paper's deployment case, 1600 ft -> 2200 ft at
# 70 lb, with the simulator and the controller as two processes in lockstep
# over LCM inside a private network namespace; CSV and PNG figures into
# runs/deploy/ (RUN_DEPLOY_OUT=DIR: elsewhere). One run at a time per folder
# (the lock DIR.lock); an earlier run's folder is replaced by cablesim's
# --force; Ctrl-C says where the partial results are.
set -euo pipefail
cd "$(dirname "$0")/../.."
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

out=${RUN_DEPLOY_OUT:-runs/deploy}
mkdir -p "$(dirname "$out")"
# One run at a time in this folder: a second one is refused (while the first
# holds the lock) instead of the two writing each other's files.
lock="$out.lock"
exec 9>"$lock"
if ! flock -n 9; then
    echo "run_deploy: another run is writing $out/ (it holds $lock): wait for it to finish," >&2
    echo "  or run one into a folder of its own: tools/run/lockstep_lcm.sh sim/scenarios/deploy.ini DIR" >&2
    exit 1
fi
# An earlier run's folder is replaced by cablesim itself (--force removes
# only a folder that holds a run's files; anything else is refused).
force=()
[ -d "$out" ] && [ -n "$(ls -A "$out")" ] && force=(--force)
echo "run_deploy: deployment 1600 ft -> 2200 ft at 70 lb: cablesim and cablemgr-node in lockstep over LCM"
start=$(date +%s.%N)
rc=0
tools/run/lockstep_lcm.sh sim/scenarios/deploy.ini "$out" --quiet "${force[@]}" || rc=$?
if [ $rc = 130 ] || [ $rc = 143 ]; then
    echo "run_deploy: stopped: the partial results are in $out/ (summary.txt says where the run stopped;" >&2
    echo "  tools/plot/plot_run.py $out draws them)" >&2
    exit $rc
fi
[ $rc = 0 ] || exit $rc
wall=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
.venv/bin/python tools/plot/plot_run.py "$out" >/dev/null

echo
cat "$out/summary.txt"
echo
echo "run_deploy: done in $wall s. Output in $out/:"
for f in timeseries.csv shapes.csv summary.txt summary.json node.log scope.png tension.png constraint.png shapes.png; do
    printf '  %s\n' "$out/$f"
done
