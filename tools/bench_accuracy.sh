#!/usr/bin/env bash
# bench_accuracy.sh: the three paper cases (n = 50) on the default integrator
# at each scenario's step (0.1 s; station keeping 5 ms) and on RK4 at 1 ms,
# the accuracy table of sim/src/system/README.md
# (tools/compare_runs.py). RK4 at 1 ms takes minutes per case: run it niced.
# Usage: tools/bench_accuracy.sh [OUT_DIR]   (default runs/accuracy)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/bin}
out=${1:-runs/accuracy}
mkdir -p "$out"
for c in deploy retrieve stationkeep; do
    nice -n 10 "$BIN/cablesim" run "sim/scenarios/$c.ini" --integrator rk4 --dt 0.001 --out "$out/${c}_rk4" --quiet
    "$BIN/cablesim" run "sim/scenarios/$c.ini" --out "$out/${c}_default" --quiet
    "$BIN/cablesim" run "sim/scenarios/$c.ini" --integrator semi-implicit --out "$out/${c}_semi" --quiet
done
# station keeping at one step per tick: why its scenario does not use it
"$BIN/cablesim" run sim/scenarios/stationkeep.ini --dt 0.1 --out "$out/stationkeep_default_0.1" --quiet
echo "| case, integrator (the scenario's step) | tension RMS difference | final scope | settle time vs RK4 1 ms | stand-off (end, max over the run) |"
echo "|---|---:|---:|---:|---:|"
fail=0
for c in deploy retrieve stationkeep; do
    .venv/bin/python tools/compare_runs.py "$out/${c}_rk4" "$out/${c}_default" --scenario "sim/scenarios/$c.ini" \
        --markdown "$c, extrapolated (default)" --check || fail=1
    .venv/bin/python tools/compare_runs.py "$out/${c}_rk4" "$out/${c}_semi" --scenario "sim/scenarios/$c.ini" \
        --markdown "$c, semi-implicit" || true
done
.venv/bin/python tools/compare_runs.py "$out/stationkeep_rk4" "$out/stationkeep_default_0.1" \
    --scenario sim/scenarios/stationkeep.ini --markdown "stationkeep, extrapolated at 0.1 s (not the default)" || true
[ $fail -eq 0 ] || echo "bench-accuracy: the default misses a target (above)"
