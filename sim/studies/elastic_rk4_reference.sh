#!/usr/bin/env bash
# elastic_rk4_reference.sh [OUTDIR]: the elastic cable's step at sea against
# RK4 (issue 20, item 5). seastate4.ini (EA 1 MN, c_a 1e4 N s) at its 0.1 s
# step (extrapolated), and the same model with RK4 at 0.2, 0.125 and 0.1 ms and
# the extrapolated step at 5 ms, over the first 120 s: the statistics from
# t = 60 s (the scenario's transient) cover 60 s of sea and the snap at 78 s,
# the largest before 496 s. RK4 costs about 2 s of CPU per simulated second at
# 0.1 ms (the axial damper's rate c_a (2 sqrt(EA/mu)/L)^2 / EA ~ 2.6e4 /s
# bounds its step at 2.785 / 2.6e4 = 0.107 ms), so the window is not the whole
# 600 s. 0.1 ms is the smallest step cablesim takes: the steps above it show
# RK4 past its bound, and the converged reference is confirmed by the other
# integrator at 5 ms instead. Then Hs 3 m and 4 m at 0.1 s over the whole
# 600 s, which must not diverge. Prints one Markdown table. Not a test: it
# takes about 10 min of CPU.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/bin}
PY=${PY:-.venv/bin/python}
out=${1:-$(mktemp -d /tmp/elastic_rk4.XXXXXX)}
mkdir -p "$out"
sc=sim/scenarios/seastate4.ini
for hs in 3 4; do
    sed "s/^hs_m = .*/hs_m = $hs/" "$sc" >"$out/hs$hs.ini"
done
run() { # name, scenario, args...
    local name=$1 s=$2
    shift 2
    "$BIN/cablesim" run "$s" --out "$out/$name" --force --quiet "$@" >/dev/null
}
run step_0.1s "$sc" --duration 120
run step_5ms "$sc" --duration 120 --dt 0.005
run rk4_0.2ms "$sc" --duration 120 --integrator rk4 --dt 0.0002
run rk4_0.125ms "$sc" --duration 120 --integrator rk4 --dt 0.000125
run rk4_0.1ms "$sc" --duration 120 --integrator rk4 --dt 0.0001
run hs3_0.1s "$out/hs3.ini"
run hs4_0.1s "$out/hs4.ini"
"$PY" - "$out" <<'EOF'
import json, sys
out = sys.argv[1]
rows = [("step_0.1s", "extrapolated, 0.1 s, 120 s"), ("step_5ms", "extrapolated, 5 ms, 120 s"),
        ("rk4_0.2ms", "RK4, 0.2 ms, 120 s"), ("rk4_0.125ms", "RK4, 0.125 ms, 120 s"), ("rk4_0.1ms", "RK4, 0.1 ms, 120 s (the reference)"),
        ("hs3_0.1s", "Hs 3 m, extrapolated, 0.1 s, 600 s"), ("hs4_0.1s", "Hs 4 m, extrapolated, 0.1 s, 600 s")]
keys = ["tension_mean_n", "tension_std_n", "tension_significant_n", "tension_stats_max_n"]
s = {name: json.load(open(f"{out}/{name}/summary.json")) for name, _ in rows}
print("| run | ends | tension mean | std | significant | maximum | peak constraint error | CPU |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for name, label in rows:
    j = s[name]
    v = [j[k] for k in keys]
    print(f"| {label} | {j['end_t_s']:.0f} s, {j['verdict']} | {v[0]:.1f} N | {v[1]:.2f} N | {v[2]:.1f} N | "
          f"{v[3]:.1f} N | {1e3 * j['constraint_error_max_m']:.3g} mm | {j['cpu_time_s']:.1f} s |")
ref = s["rk4_0.1ms"]
print()
for name in ("rk4_0.2ms", "rk4_0.125ms", "step_5ms", "step_0.1s"):
    d = [100.0 * (s[name][k] / ref[k] - 1.0) for k in keys]
    print(f"{name} against RK4 at 0.1 ms (from t = {ref['tension_stats_from_t_s']:.0f} s): mean {d[0]:+.3f} %, "
          f"std {d[1]:+.3f} %, significant {d[2]:+.3f} %, maximum {d[3]:+.3f} %")
print("targets for the 0.1 s step: mean, std, significant within 2 %, maximum within 5 %")
EOF
