#!/usr/bin/env bash
# bench_integrators.sh: the in-process deployment (n = 50, the firmware in the
# loop, `cablesim run`) on the default integrator and on RK4 at 20 ms, side by
# side in one run: real-time factor on CPU time from each summary, and how far
# the default is from that RK4 run (tools/check/compare_runs.py). Not a test.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/bin}
out=$(mktemp -d /tmp/bench_integrators.XXXXXX)
trap 'rm -rf "$out"' EXIT
run() { # name, args...
    local name=$1
    shift
    "$BIN/cablesim" run sim/scenarios/deploy.ini --out "$out/$name" --quiet "$@"
    grep -o 'real-time factor [0-9.]*x ([0-9.]*x on CPU time)' "$out/$name/summary.txt" |
        sed "s/^/$name: /"
}
cpu_rtf() { grep -o '[0-9.]*x on CPU time' "$out/$1/summary.txt" | grep -o '^[0-9]*'; }
echo "In-process deployment (sim/scenarios/deploy.ini, n = 50, 900 s), one run each:"
run default
run rk4-20ms --integrator rk4 --dt 0.02
run semi-implicit --integrator semi-implicit
echo
echo "| run | real-time factor (CPU) | tension RMS vs RK4 20 ms | final scope | settle time | stand-off (end, max) |"
echo "|---|---:|---:|---:|---:|---:|"
row() { # run, label
    .venv/bin/python tools/check/compare_runs.py "$out/rk4-20ms" "$out/$1" --scenario sim/scenarios/deploy.ini \
        --markdown "$2" | sed "s/^\(| [^|]* |\)/\1 $(cpu_rtf "$1")× |/"
}
row default "default (extrapolated, 0.1 s)"
settle=$(.venv/bin/python -c 'import json, sys; print("%.1f s" % json.load(open(sys.argv[1]))["settle_time_s"])' \
    "$out/rk4-20ms/summary.json")
echo "| RK4, 20 ms | $(cpu_rtf rk4-20ms)× | – | – | $settle | – |"
row semi-implicit "semi-implicit, 0.1 s"
