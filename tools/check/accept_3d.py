#!/usr/bin/env python3
"""The 3-D acceptance numbers of a run, from its timeseries.csv (issue 13's
"Done when"):

- through a turn, the tension at the vehicle stays within +-20 % of its goal
  and the scope within 2 % of its goal: the worst relative deviation of each
  from the first heading command to the end of the run (judged_from_s; or
  from --from-s);
- in a cross current, the cross-track error stays below 5 m after 120 s: the
  largest |cross_track_m| from t = 120 s on (or from --after-s).

Usage: accept_3d.py RUN_DIR [--scenario INI] [--from-s T] [--after-s T] [--json]
Prints one line per number (or a JSON object) and exits 0; the limits are
applied by the caller (tests/py/test_3d_acceptance.py, tools/bench/bench_3d.sh)."""
import argparse
import csv
import json
import re
import sys
from pathlib import Path

TENSION_BAND = 0.20
SCOPE_BAND = 0.02
CROSS_TRACK_LIMIT_M = 5.0
CROSS_TRACK_AFTER_S = 120.0


def read_rows(run_dir):
    path = Path(run_dir) / "timeseries.csv"
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    return rows


def judged_from_s(scenario):
    """Where a scenario's manoeuvre starts: its first [commands] line that sets
    ship_heading_deg (a turn) or vehicle_offset_m (a track change), else its
    [run] transient_s, else 0 (None without a scenario)."""
    if scenario is None:
        return None
    section, transient = None, 0.0
    for line in Path(scenario).read_text().splitlines():
        s = line.split(";", 1)[0].strip()
        if s.startswith("["):
            section = s
            continue
        if section == "[run]":
            m = re.match(r"transient_s\s*=\s*([0-9.eE+-]+)", s)
            if m:
                transient = float(m.group(1))
        if section == "[commands]":
            m = re.match(r"at\s*=\s*([0-9.eE+-]+)\s+(.*)", s)
            if m and ("ship_heading_deg=" in m.group(2) or "vehicle_offset_m=" in m.group(2)):
                return float(m.group(1))
    return transient


def metrics(run_dir, scenario=None, from_s=None, after_s=CROSS_TRACK_AFTER_S):
    rows = read_rows(run_dir)
    t = [float(r["t_s"]) for r in rows]
    start = from_s if from_s is not None else judged_from_s(scenario)
    if start is None:
        start = 0.0
    tension_dev = scope_dev = 0.0
    worst_t = worst_s = None
    for r, tk in zip(rows, t):
        if tk < start:
            continue
        goal_t, goal_s = float(r["tension_cmd_n"]), float(r["scope_cmd_m"])
        dt = abs(float(r["tension_n"]) - goal_t) / goal_t
        ds = abs(float(r["scope_m"]) - goal_s) / goal_s
        if dt > tension_dev:
            tension_dev, worst_t = dt, tk
        if ds > scope_dev:
            scope_dev, worst_s = ds, tk
    out = {
        "from_s": start,
        "end_s": t[-1],
        "tension_dev_max_frac": tension_dev,
        "tension_dev_max_at_s": worst_t,
        "scope_dev_max_frac": scope_dev,
        "scope_dev_max_at_s": worst_s,
    }
    if "cross_track_m" in rows[0]:
        late = [abs(float(r["cross_track_m"])) for r, tk in zip(rows, t) if tk >= after_s]
        out["cross_track_after_s"] = after_s
        out["cross_track_max_after_m"] = max(late) if late else None
    if "ship_heading_deg" in rows[0]:
        h = [float(r["ship_heading_deg"]) for r in rows]
        out["ship_heading_start_deg"], out["ship_heading_end_deg"] = h[0], h[-1]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--scenario", help="the run's scenario (the turn starts at its first heading command)")
    ap.add_argument("--from-s", type=float, help="judge tension and scope from this time on")
    ap.add_argument("--after-s", type=float, default=CROSS_TRACK_AFTER_S, help="cross-track judged from then")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    m = metrics(a.run_dir, a.scenario, a.from_s, a.after_s)
    if a.json:
        print(json.dumps(m))
    else:
        for k, v in m.items():
            print(f"{k} {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
