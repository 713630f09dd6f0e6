#!/usr/bin/env bash
# bench_3d.sh [OUT_MD]: issue 13's acceptance numbers from full runs of the 3-D
# scenarios, in process (tools/check/accept_3d.py measures them):
# - turn90, turn180: the worst tension deviation from its goal (limit 20 %)
#   and scope deviation (limit 2 %) from the heading command on;
# - crosscurrent: the largest cross-track error after 120 s (limit 5 m);
# - offset100, seastate4: the same numbers, reported (no limit in the issue;
#   seastate4 is the elastic cable at the 0.1 s control step since issue 20,
#   its tension deviation the sea's and its snaps', not a step error);
# - variants that show where the limits lie: turn90 at faster ship turn rates
#   than the default 0.2 deg/s, and crosscurrent without the vehicle's lateral
#   control (no sway force, no crab, no line of sight).
# Prints one table and writes it to OUT_MD (default build/bench/3d/acceptance.md;
# make bench-3d also stamps it into the docs' bench:accept-3d blocks). Exits 1
# when a scenario misses a limit (the variants are reported, not judged).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${BUILD:-build}
bin=$root/$build/bin
py=${PY:-$root/.venv/bin/python}
work=$root/$build/bench/3d
out_md=${1:-$work/acceptance.md}
rm -rf "$work/runs" "$work/variants"
mkdir -p "$work/runs" "$work/variants" "$(dirname "$out_md")"
sc=$root/sim/scenarios

# variant NAME BASE KEYS...: BASE.ini with KEYS (one "section.key = value" each) added
variant() {
    local name=$1 base=$2 out=$work/variants/$1.ini
    shift 2
    cp "$sc/$base.ini" "$out"
    for kv in "$@"; do
        local section=${kv%%.*} line=${kv#*.}
        awk -v s="[$section]" -v l="$line" '{ print } $0 == s { print l }' "$out" >"$out.tmp"
        grep -qxF "[$section]" "$out" || printf '\n[%s]\n%s\n' "$section" "$line" >>"$out.tmp"
        mv "$out.tmp" "$out"
    done
    echo "$out"
}

rows=()
for name in turn90 turn180 crosscurrent offset100 seastate4; do
    rows+=("$name|$sc/$name.ini|$name|judge")
done
for r in 0.25 0.3 0.4 0.8; do
    rows+=("turn90, ship turn rate $r deg/s|$(variant "turn90_rate$r" turn90 "ship.max_turn_rate_dps = $r")|turn90|report")
done
rows+=("crosscurrent, no lateral control|$(variant crosscurrent_nolateral crosscurrent "uuv.sway_kp = 0" \
    "uuv.sway_kd = 0" "uuv.sway_ki = 0" "uuv.max_crab_deg = 0" "uuv.los_lookahead_m = 100000")|crosscurrent|report")

fail=0
{
    echo "Full runs of the scenarios in process (tools/bench/bench_3d.sh), judged by tools/check/accept_3d.py from the"
    echo "manoeuvre's command (or transient_s) to the end; variants reported, not judged:"
    echo
    echo "| run | duration | tension: worst deviation from goal (limit 20 %) | scope: worst deviation (limit 2 %) | cross-track max after 120 s (limit 5 m) | verdict |"
    echo "|---|---:|---:|---:|---:|:---:|"
} >"$out_md.tmp"
for row in "${rows[@]}"; do
    IFS='|' read -r label ini kind mode <<<"$row"
    if [ ! -f "$ini" ]; then
        echo "| $label | - | - | - | - | missing |" >>"$out_md.tmp"
        fail=1
        continue
    fi
    tag=$(basename "$ini" .ini)
    run=$work/runs/$tag
    # a goal not met is still a run (its exit status says so); a run without rows is not
    "$bin/cablesim" run "$ini" --out "$run" --quiet >"$work/runs/$tag.log" 2>&1 || true
    if [ ! -s "$run/timeseries.csv" ]; then
        echo "| $label | - | - | - | - | run failed ($work/runs/$tag.log) |" >>"$out_md.tmp"
        fail=1
        continue
    fi
    "$py" - "$here/../check" "$run" "$ini" "$label" "$kind" "$mode" >>"$out_md.tmp" <<'PY' || fail=1
import sys
sys.path.insert(0, sys.argv[1])
from accept_3d import metrics, TENSION_BAND, SCOPE_BAND, CROSS_TRACK_LIMIT_M
run, ini, label, kind, mode = sys.argv[2:7]
m = metrics(run, ini)
checks = []
if kind.startswith("turn"):
    checks += [m["tension_dev_max_frac"] <= TENSION_BAND, m["scope_dev_max_frac"] <= SCOPE_BAND]
if kind == "crosscurrent":
    ct = m.get("cross_track_max_after_m")
    checks.append(ct is not None and ct < CROSS_TRACK_LIMIT_M)
ok = all(checks)
ct = m.get("cross_track_max_after_m")
ct = "-" if ct is None else f"{ct:.2f} m"
verdict = ("pass" if ok else "FAIL") if checks else "-"
if mode == "report" and checks:
    verdict = "(within)" if ok else "(outside)"
print(f"| {label} | {m['end_s']:.0f} s | {100 * m['tension_dev_max_frac']:.1f} % (at {m['tension_dev_max_at_s']:.1f} s) "
      f"| {100 * m['scope_dev_max_frac']:.2f} % (at {m['scope_dev_max_at_s']:.1f} s) | {ct} | {verdict} |")
sys.exit(0 if ok or mode == "report" else 1)
PY
done
mv "$out_md.tmp" "$out_md"
cat "$out_md"
echo "bench-3d: runs in $work/runs; table in $out_md"
exit $fail
