#!/usr/bin/env bash
# bench_lcm.sh [SCENARIO]: the lockstep loop's cost over LCM. Runs SCENARIO
# (default: the deployment case) in process and as two processes over LCM in a
# private network namespace, and prints one table: the round trip per tick
# (sensor out, command back, as cablesim's LCM link measures it) and each
# run's real-time factor. Also checks that both runs wrote the same CSV.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ "${CABLEMGR_IN_NETNS:-}" != 1 ]; then
    exec "$here/netns_run.sh" "$0" "$@"
fi
root=$here/..
build=${BUILD:-build}
bin=$root/$build/bin
scenario=${1:-$root/sim/scenarios/deploy.ini}
work=$root/$build/bench/lcm
rm -rf "$work"
mkdir -p "$work"

"$bin/cablesim" run "$scenario" --out "$work/inproc" --quiet
"$here/lockstep_lcm.sh" "$scenario" "$work/lcm" --quiet --lcm-rtt-out "$work/rtt_us.txt"

rtf() { grep -o 'real-time factor [0-9.]*' "$1/summary.txt" | grep -o '[0-9.]*$'; }
wall() { grep -o 'Wall time [0-9.]* s' "$1/summary.txt" | grep -o '[0-9.]*'; }
read -r n med p99 max < <(sort -n "$work/rtt_us.txt" | awk '{ a[NR] = $1 } END {
    m = a[int((NR + 1) / 2)]; p = a[int(NR * 0.99 + 0.999999)]; printf "%d %d %d %d\n", NR, m, p, a[NR] }')
same=no
cmp -s "$work/inproc/timeseries.csv" "$work/lcm/timeseries.csv" && same=yes
ticks=$(($(wc -l <"$work/inproc/timeseries.csv") - 1))

echo "bench-lcm: $(basename "$scenario"), $ticks ticks, lockstep over LCM (udpm, loopback, private netns)"
printf '| %-34s | %12s | %12s | %10s | %16s |\n' "run" "RTT median" "RTT p99" "wall [s]" "real-time factor"
printf '|%s|%s|%s|%s|%s|\n' "------------------------------------" "--------------" "--------------" "------------" "------------------"
printf '| %-34s | %12s | %12s | %10s | %15sx |\n' "in process (firmware core linked)" "-" "-" "$(wall "$work/inproc")" "$(rtf "$work/inproc")"
printf '| %-34s | %9s us | %9s us | %10s | %15sx |\n' "two processes over LCM" "$med" "$p99" "$(wall "$work/lcm")" "$(rtf "$work/lcm")"
echo "bench-lcm: round trips measured: $n (max $max us); timeseries.csv identical in process and over LCM: $same"
[ "$same" = yes ]
