#!/usr/bin/env bash
# bench_accuracy.sh: the three paper cases (n = 50) on the default integrator
# at each scenario's step (0.1 s; station keeping 5 ms) and on RK4 at 1 ms,
# the accuracy table of sim/src/system/README.md, then station keeping at
# the divisors of the tick (why its scenario uses 5 ms)
# (tools/check/compare_runs.py). RK4 at 1 ms takes minutes per case: run it niced.
# Usage: tools/bench/bench_accuracy.sh [OUT_DIR]   (default runs/accuracy)
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/bin}
out=${1:-runs/accuracy}
mkdir -p "$out"
for c in deploy retrieve stationkeep; do
    nice -n 10 "$BIN/cablesim" run "sim/scenarios/$c.ini" --integrator rk4 --dt 0.001 --out "$out/${c}_rk4" --force --quiet
    "$BIN/cablesim" run "sim/scenarios/$c.ini" --out "$out/${c}_default" --force --quiet
    "$BIN/cablesim" run "sim/scenarios/$c.ini" --integrator semi-implicit --out "$out/${c}_semi" --force --quiet
done
# station keeping at one step per tick: why its scenario does not use it
"$BIN/cablesim" run sim/scenarios/stationkeep.ini --dt 0.1 --out "$out/stationkeep_default_0.1" --force --quiet
echo "| case, integrator (the scenario's step) | tension RMS difference | final scope | settle time vs RK4 1 ms | stand-off (end, max over the run) |"
echo "|---|---:|---:|---:|---:|"
fail=0
for c in deploy retrieve stationkeep; do
    .venv/bin/python tools/check/compare_runs.py "$out/${c}_rk4" "$out/${c}_default" --scenario "sim/scenarios/$c.ini" \
        --markdown "$c, extrapolated (default)" --check || fail=1
    .venv/bin/python tools/check/compare_runs.py "$out/${c}_rk4" "$out/${c}_semi" --scenario "sim/scenarios/$c.ini" \
        --markdown "$c, semi-implicit" || true
done
.venv/bin/python tools/check/compare_runs.py "$out/stationkeep_rk4" "$out/stationkeep_default_0.1" \
    --scenario sim/scenarios/stationkeep.ini --markdown "stationkeep, extrapolated at 0.1 s (not the default)" || true
[ $fail -eq 0 ] || echo "bench-accuracy: the default misses a target (above)"

# station keeping on the extrapolated step at the divisors of the tick: why 5 ms
echo
echo "Station keeping (600 s) on the extrapolated step at divisors of the 0.1 s tick against the same RK4 1 ms run:"
echo
echo "| dt | tension RMS difference | final scope | settle time vs RK4 1 ms | stand-off (end, max over the run) | all four targets |"
echo "|---:|---:|---:|---:|---:|:---:|"
for k in 1 2 4 5 8 10 11 12 13 14 15 16 20; do # dt = 0.1 s / k
    dt=$(awk -v k=$k 'BEGIN { printf "%.15g", 0.1 / k }')
    label=$(awk -v k=$k 'BEGIN { d = 0.1 / k; e = d * 1e5 - int(d * 1e5 + 0.5)
        if (e < 1e-6 && e > -1e-6) printf "%g s", d; else printf "0.1/%d s", k }')
    [ "$k" = 20 ] && label="$label (the scenario's)"
    d=$out/stationkeep_dt_$k
    [ "$k" = 20 ] && d=$out/stationkeep_default
    [ "$k" = 20 ] || "$BIN/cablesim" run sim/scenarios/stationkeep.ini --dt "$dt" --out "$d" --force --quiet
    all=yes
    row=$(.venv/bin/python tools/check/compare_runs.py "$out/stationkeep_rk4" "$d" --scenario sim/scenarios/stationkeep.ini \
        --markdown "$label" --check 2>/dev/null) || all=no
    echo "$row $all |"
done
