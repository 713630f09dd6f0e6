#!/usr/bin/env bash
# bench_lcm.sh [SCENARIO]: the lockstep loop's cost over LCM. Runs SCENARIO
# (default: the deployment case) in process and as two processes over LCM in a
# private network namespace, and prints one table: the round trip per tick
# (sensor out, command back, as cablesim's LCM link measures it) and each
# run's real-time factor. Also checks that both runs wrote the same CSV.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ "${CABLEMGR_IN_NETNS:-}" != 1 ]; then
    exec "$here/../run/netns_run.sh" "$0" "$@"
fi
root=$here/../..
build=${BUILD:-build}
bin=$root/$build/bin
scenario=${1:-$root/sim/scenarios/deploy.ini}
work=$root/$build/bench/lcm
rm -rf "$work"
mkdir -p "$work"

"$bin/cablesim" run "$scenario" --out "$work/inproc" --quiet
"$here/../run/lockstep_lcm.sh" "$scenario" "$work/lcm" --quiet --lcm-rtt-out "$work/rtt_us.txt"

. "$here/bench_lib.sh"
read -r n med p99 max < <(rtt_stats "$work/rtt_us.txt")
same_ticks=$(same_run "$work/inproc" "$work/lcm")
read -r same ticks <<<"$same_ticks"

echo "bench-lcm: $(basename "$scenario"), $ticks ticks, lockstep over LCM (udpm, loopback, private netns)"
table_header
table_row "in process (firmware core linked)" "$work/inproc"
table_row "two processes over LCM" "$work/lcm" "$med" "$p99"
echo "bench-lcm: round trips measured: $n (max $max us); timeseries.csv identical in process and over LCM: $same"
[ "$same" = yes ]
