#!/usr/bin/env bash
# make run-pil / make bench-pil: the paper's deployment (n = 50, 900 s) with
# the M0+ PIL image on QEMU microbit in the loop, beside the same run in
# process; fails unless both timeseries.csv are byte-identical. Prints the
# round trip, the real-time factors and the cm_step cost measured on the
# target. Usage: [PIL_OPTS="--machine mps2-an386"] tools/run/run_pil.sh [OUT_DIR] [cablesim run options...]
# (PIL_OPTS go to the PIL run only.)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build}
out=${1:-runs/pil}
shift || true
source tools/bench/bench_lib.sh
for p in "$build/bin/cablesim" "$build/arm/pil-microbit/cablemgr.elf"; do
    [ -e "$p" ] || { echo "run_pil: $p missing (make all arm-pil)" >&2; exit 1; }
done
# OUT_DIR is the user's: replaced only when it holds nothing but an earlier run's
source tools/run/run_dir.sh
prepare_run_dir "$out" inproc pil pil.log
echo "run_pil: deployment 1600 ft -> 2200 ft at 70 lb, in process and with the PIL image in the loop"
"$build/bin/cablesim" run sim/scenarios/deploy.ini --out "$out/inproc" --quiet "$@"
# shellcheck disable=SC2086
"$build/bin/cablesim" run sim/scenarios/deploy.ini --out "$out/pil" --quiet --transport pil \
    --pil-rtt-out "$out/pil/rtt_us.txt" ${PIL_OPTS:-} "$@" 2>"$out/pil.log" || { cat "$out/pil.log" >&2; exit 1; }
a=$(sha256sum <"$out/inproc/timeseries.csv" | cut -c1-16)
b=$(sha256sum <"$out/pil/timeseries.csv" | cut -c1-16)
rows=$(($(wc -l <"$out/pil/timeseries.csv") - 1))
read -r n med p99 max < <(rtt_stats "$out/pil/rtt_us.txt")
echo
table_header
table_row "in process (firmware core linked)" "$out/inproc"
machine=$(grep -o '"machine": "[^"]*"' "$out/pil/pil.json" | cut -d'"' -f4)
table_row "PIL: image on QEMU $machine UART" "$out/pil" "$med" "$p99"
echo
grep -o 'cm_step on the target.*period ([^)]*)' "$out/pil/pil.txt" || true
grep -o 'boot [0-9]* ms' "$out/pil/pil.txt" | sed 's/^/QEMU start to the first answer: /' || true
echo "round trips: $n ticks, median $med us, p99 $p99 us, max $max us"
# the hash the paper-case pin and the docs quote: the planar columns (tools/check/planar_hash.py)
planar=$(python3 tools/check/planar_hash.py "$out/pil/timeseries.csv" | cut -c1-16)
echo "timeseries.csv: in process $a, PIL $b ($rows ticks, all columns); planar columns (the pinned hash) $planar"
if [ "$a" != "$b" ]; then
    echo "run_pil: FAILED: the PIL run's timeseries.csv differs from the in-process run's" >&2
    exit 1
fi
echo "run_pil: byte-identical. Output in $out/"
