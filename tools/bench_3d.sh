#!/usr/bin/env bash
# bench_3d.sh [OUT_MD]: issue 13's acceptance numbers from full runs of the 3-D
# scenarios, in process: through the 90 and 180 deg turns the worst tension
# deviation from its goal (limit +-20 %) and scope deviation (limit 2 %) from
# the turn command on; in the cross current (and the offset track) the largest
# cross-track error after 120 s (limit 5 m); the sea state's tension
# statistics. Prints one table and writes it (with the command and date) to
# OUT_MD (default build/bench/3d/acceptance.md). Exits 1 when a limit is missed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$here/..
build=${BUILD:-build}
bin=$root/$build/bin
py=${PY:-$root/.venv/bin/python}
work=$root/$build/bench/3d
out_md=${1:-$work/acceptance.md}
rm -rf "$work/runs"
mkdir -p "$work/runs" "$(dirname "$out_md")"

fail=0
{
    echo "\`make bench-3d\` (tools/bench_3d.sh), $(date -u +%Y-%m-%d), full runs in process:"
    echo
    echo "| scenario | duration | tension: worst deviation from goal (limit 20 %) | scope: worst deviation (limit 2 %) | cross-track max after 120 s (limit 5 m) | verdict |"
    echo "|---|---:|---:|---:|---:|:---:|"
} >"$out_md.tmp"
for name in turn90 turn180 crosscurrent offset100 seastate4; do
    ini=$root/sim/scenarios/$name.ini
    if [ ! -f "$ini" ]; then
        echo "| $name | - | - | - | - | missing |" >>"$out_md.tmp"
        fail=1
        continue
    fi
    run=$work/runs/$name
    if ! "$bin/cablesim" run "$ini" --out "$run" --quiet >"$work/runs/$name.log" 2>&1; then
        # a goal not met is still a run; a run that did not finish is not
        [ -f "$run/timeseries.csv" ] || { echo "| $name | - | - | - | - | run failed |" >>"$out_md.tmp"; fail=1; continue; }
    fi
    "$py" - "$here" "$run" "$ini" "$name" >>"$out_md.tmp" <<'PY' || fail=1
import sys
sys.path.insert(0, sys.argv[1])
from accept_3d import metrics, TENSION_BAND, SCOPE_BAND, CROSS_TRACK_LIMIT_M
run, ini, name = sys.argv[2:5]
m = metrics(run, ini)
checks = []
if name.startswith("turn"):
    checks += [m["tension_dev_max_frac"] <= TENSION_BAND, m["scope_dev_max_frac"] <= SCOPE_BAND]
if name in ("crosscurrent", "offset100"):
    checks.append(m.get("cross_track_max_after_m") is not None and m["cross_track_max_after_m"] < CROSS_TRACK_LIMIT_M)
ok = all(checks)
ct = m.get("cross_track_max_after_m")
ct = "-" if ct is None else f"{ct:.2f} m"
print(f"| {name} | {m['end_s']:.0f} s | {100 * m['tension_dev_max_frac']:.1f} % (at {m['tension_dev_max_at_s']:.1f} s) "
      f"| {100 * m['scope_dev_max_frac']:.2f} % (at {m['scope_dev_max_at_s']:.1f} s) | {ct} "
      f"| {'pass' if ok else ('FAIL' if checks else 'reported')} |")
sys.exit(0 if ok else 1)
PY
done
mv "$out_md.tmp" "$out_md"
cat "$out_md"
echo "bench-3d: runs in $work/runs; table in $out_md"
exit $fail
