#!/usr/bin/env bash
# bench_elastic.sh: the elastic cable's cost beside the inextensible one's,
# side by side in one run (`cablesim run`, the firmware in the loop, in
# process): real-time factor on CPU time from each summary, the best of
# REPS runs of each case (default 3: on a shared machine a single run's CPU
# time varies by 10-20 % with the load), and the whole step's cost exponent
# in n. Goals (issue 20): deployment n = 50 elastic at
# 0.1 s >= 1000x; sea state 4 elastic at 0.1 s >= 500x (beside the
# inextensible cable at the 5 ms it needed); n = 1000 at 1600 ft elastic >= 30x;
# exponent <= 1.1. Not a test.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/bin}
out=$(mktemp -d /tmp/bench_elastic.XXXXXX)
trap 'rm -rf "$out"' EXIT
ELASTIC=$'\n[cable]\nea_n = 1.0e6\naxial_damping_ns = 1.0e4\n'
# scenario copies: the shipped file and its other cable
cat sim/scenarios/deploy.ini >"$out/deploy.ini"
{ cat sim/scenarios/deploy.ini; printf '%s' "$ELASTIC"; } >"$out/deploy_el.ini"
sed 's/^ea_n = .*/ea_n = inf/' sim/scenarios/seastate4.ini >"$out/sea_inext.ini"
cp sim/scenarios/seastate4.ini "$out/sea_el.ini"
REPS=${REPS:-3}
run() { # name, scenario, args...: REPS runs, in name.1 .. name.REPS
    local name=$1 sc=$2 k
    shift 2
    for k in $(seq "$REPS"); do
        "$BIN/cablesim" run "$out/$sc" --out "$out/$name.$k" --quiet "$@" >/dev/null
    done
}
# the best of the runs: the largest real-time factor, the least CPU seconds
cpu_rtf() { cat "$out/$1".*/summary.txt | grep -o '[0-9.]*x on CPU time' | grep -o '^[0-9.]*' | sort -g | tail -1; }
cpu_s() { for f in "$out/$1".*/summary.txt; do grep -o 'CPU [0-9.]* s' "$f" | head -1 | grep -o '[0-9.]*'; done | sort -g | head -1; }
run dep_in deploy.ini
run dep_el deploy_el.ini
run sea_in sea_inext.ini --dt 0.005 --duration 300
run sea_el sea_el.ini --duration 300
run long_el sea_el.ini --n 1000 --duration 60
echo "Elastic (EA 1 MN, c_a 1e4 N s) beside inextensible, in process, the best of $REPS runs each (real-time factor on CPU time):"
echo
echo "| case | inextensible | elastic | elastic / inextensible | goal (elastic) |"
echo "|---|---:|---:|---:|---|"
row() { # label, inext run, elastic run, goal
    local a b
    a=$(cpu_rtf "$2")
    b=$(cpu_rtf "$3")
    awk -v l="$1" -v a="$a" -v b="$b" -v g="$4" 'BEGIN {
        printf "| %s | %.0fx | %.0fx | %.2f | >= %dx: %s |\n", l, a, b, b / a, g, (b >= g ? "met" : "NOT met") }'
}
row "deployment, n = 50, 0.1 s (900 s)" dep_in dep_el 1000
row "sea state 4, n = 50, inextensible 5 ms / elastic 0.1 s (300 s)" sea_in sea_el 500
b=$(cpu_rtf long_el)
awk -v b="$b" 'BEGIN { printf "| sea state 4, n = 1000 at 1600 ft, 0.1 s (60 s) | | %.0fx | | >= 30x: %s |\n", b,
    (b >= 30 ? "met" : "NOT met") }'
echo
# the whole step's cost in n: CPU seconds per simulated second, elastic, 60 s of sea state 4
pts=""
for n in 50 100 200 400 1000; do
    run "exp_$n" sea_el.ini --n "$n" --duration 60
    pts="$pts $n $(cpu_s "exp_$n")"
done
echo "$pts" | awk '{
    k = 0; for (i = 1; i < NF; i += 2) { x[k] = log($i); y[k] = log($(i + 1)); k++ }
    sx = sy = sxx = sxy = 0; for (i = 0; i < k; i++) { sx += x[i]; sy += y[i]; sxx += x[i] * x[i]; sxy += x[i] * y[i] }
    e = (k * sxy - sx * sy) / (k * sxx - sx * sx)
    printf "Elastic step cost exponent in n (CPU time of 60 s of sea state 4 at n = 50..1000, log-log fit): %.3f (goal <= 1.1: %s)\n",
        e, (e <= 1.1 ? "met" : "NOT met") }'
