#!/usr/bin/env bash
# bench_can.sh [SCENARIO] [DURATION_S]: the lockstep loop's cost over SocketCAN
# (vcan0). Runs where vcan exists: on this host's kernel if it has vcan, else
# inside the guest kernel of tools/can/vm_run.sh (QEMU TCG: software emulation, so
# the figures are many times those of real hardware; the table says which).
# Prints the round trip per tick (7 frames out, 4 back, as cablesim's CAN link
# measures it) for the real programs, the bare link's round trip (no physics,
# can_loop_peer) and each run's real-time factor, and checks that the CAN run
# wrote the same CSV as the in-process one.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -e /sys/class/net/vcan0 ]; then
    exec "$here/../can/vm_run.sh" "$0" "$@"
fi
root=$here/../..
build=${BUILD:-build}
bin=$root/$build/bin
scenario=${1:-$root/sim/scenarios/deploy.ini}
duration=${2:-30}
work=$root/$build/bench/can
rm -rf "$work"
mkdir -p "$work"
where="host kernel $(uname -r)"
[ "${CM_IN_GUEST:-}" = 1 ] && where="guest kernel $(uname -r) under QEMU TCG (emulated)"

"$bin/cablesim" run "$scenario" --out "$work/inproc" --quiet --duration "$duration"
"$bin/cablemgr-node" --transport can --can-if vcan0 2>"$work/node.log" &
node=$!
trap 'kill $node 2>/dev/null || true' EXIT
for _ in $(seq 50); do grep -q listening "$work/node.log" && break; sleep 0.1; done
grep -q listening "$work/node.log" ||
    { echo "bench_can: cablemgr-node is not listening after 5 s; its log:" >&2; cat "$work/node.log" >&2; exit 1; }
"$bin/cablesim" run "$scenario" --out "$work/can" --quiet --duration "$duration" --transport can --can-if vcan0 \
    --can-rtt-out "$work/rtt_us.txt" 2>"$work/sim.log"
kill -TERM $node
wait $node || true
trap - EXIT

"$bin/can_loop_peer" ctrl --can-if vcan0 --idle-exit-ms 1500 2>"$work/peer_ctrl.log" &
peer=$!
sleep 0.3
bare=$("$bin/can_loop_peer" sim --can-if vcan0 --ticks 2000 --bench 2>"$work/peer_sim.log") ||
    { echo "bench_can: can_loop_peer sim failed; its log:" >&2; cat "$work/peer_sim.log" "$work/peer_ctrl.log" >&2; exit 1; }
wait $peer ||
    { echo "bench_can: can_loop_peer ctrl failed; its log:" >&2; cat "$work/peer_ctrl.log" >&2; exit 1; }

. "$here/bench_lib.sh"
read -r n med p99 max < <(rtt_stats "$work/rtt_us.txt")
bmed=$(sed -n 's/.*median_us=\([0-9.]*\).*/\1/p' <<<"$bare")
bp99=$(sed -n 's/.*p99_us=\([0-9.]*\).*/\1/p' <<<"$bare")
same_ticks=$(same_run "$work/inproc" "$work/can")
read -r same ticks <<<"$same_ticks"

echo "bench-can: $(basename "$scenario"), $duration s, $ticks ticks, lockstep over SocketCAN vcan0, measured on the $where"
table_header
table_row "in process (firmware core linked)" "$work/inproc"
table_row "two processes over CAN (vcan0)" "$work/can" "$med" "$p99"
printf '| %-34s | %9s us | %9s us | %10s | %16s |\n' "bare link (no physics), 2000 ticks" "$bmed" "$bp99" "-" "-"
echo "bench-can: round trips measured: $n (max $max us); timeseries.csv identical in process and over CAN: $same"
[ "$same" = yes ]
