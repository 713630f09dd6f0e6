#!/usr/bin/env python3
"""lcmlog_to_csv.py LOG OUT_DIR: turn an lcm-logger log of a lockstep run back
into cablesim's timeseries.csv and shapes.csv (same headers, "%.9g").

Where each column comes from (the log carries the loop's messages, not the
simulator's internal state):
  exact:  t_s, constraint_error_m, lambda_iterations (state_t); scope_cmd_m,
          tension_cmd_n, payout_rate_cmd_mps, vehicle_speed_cmd_mps, mode,
          status (command_t, converted as the simulator converts them);
          shapes.csv (state_t node positions)
  |lambda|: tension_n (the simulator's tension is |lambda| at the vehicle)
  sensor resolution: scope_m (1 mm), ship_speed_mps (1 mm/s), uuv_z_m
          (-depth, 1 cm), uuv_y_m (lateral offset, 0.1 m)
  cable tip / tow point: uuv_x_m (the tip node, within the constraint error),
          ship_x_m (the tow point node)
  not carried: payout_rate_mps, uuv_speed_mps (written as nan)
A log may hold several runs; the one with the most ticks is used unless
--run-id is given. Retransmitted and duplicated messages are merged.
"""
import argparse
import math
import sys
from pathlib import Path

import lcm

HEADER = (
    "t_s,scope_m,scope_cmd_m,tension_n,tension_cmd_n,payout_rate_mps,payout_rate_cmd_mps,ship_x_m,"
    "ship_speed_mps,uuv_x_m,uuv_y_m,uuv_z_m,uuv_speed_mps,vehicle_speed_cmd_mps,constraint_error_m,"
    "lambda_iterations,mode,status"
)
SENSOR, COMMAND, STATE = "CABLEMGR_SENSOR", "CABLEMGR_COMMAND", "CABLEMGR_STATE"


def g(x):
    return "%.9g" % x


def load_types():
    here = Path(__file__).resolve().parent
    sys.path.insert(0, str(here.parent / "build" / "gen" / "py"))
    try:
        import cablemgr  # noqa: F401
    except ImportError:
        sys.exit("lcmlog_to_csv: generated LCM types not found in build/gen/py: run make gen-py")
    return sys.modules["cablemgr"]


def read_log(path, cm):
    runs = {}  # run_id -> {"sensor": {seq: msg}, "command": {...}, "state": {...}}
    rejected = 0
    try:
        log = lcm.EventLog(str(path), "r")
    except (IOError, OSError) as e:
        raise SystemExit(f"lcmlog_to_csv: {path}: cannot open: {e}")
    for ev in log:
        kind = {SENSOR: ("sensor", cm.sensor_t), COMMAND: ("command", cm.command_t),
                STATE: ("state", cm.state_t)}.get(ev.channel)
        if kind is None:
            continue
        try:
            m = kind[1].decode(ev.data)
        except ValueError:
            rejected += 1
            continue
        if kind[0] == "command" and m.watchdog:
            continue
        run = runs.setdefault(m.run_id, {"sensor": {}, "command": {}, "state": {}})
        run[kind[0]].setdefault(m.seq, m)  # first copy wins; retransmissions are equal
    log.close()
    return runs, rejected


def rows_of(run):
    for seq in sorted(run["state"]):
        st, s, c = run["state"][seq], run["sensor"].get(seq), run["command"].get(seq)
        if s is None or c is None:
            continue
        n = st.n_nodes
        yield seq, [
            g(st.t_s),
            g(s.scope_mm * 1e-3),
            g(c.scope_goal_mm * 1e-3),
            g(math.sqrt(sum(v * v for v in st.lambda_n))),
            g(c.tension_goal_cn * 1e-2),
            "nan",
            g(c.payout_rate_cmd_umps * 1e-6),
            g(st.node_x_m[0]) if n else "nan",
            g(s.ship_speed_mmps * 1e-3),
            g(st.node_x_m[n - 1]) if n else "nan",
            g(s.lateral_offset_dm * 1e-1),
            g(-s.vehicle_depth_cm * 1e-2),
            "nan",
            g(c.vehicle_speed_cmd_umps * 1e-6),
            g(st.constraint_error_m),
            str(st.lambda_iterations),
            str(c.mode),
            str(c.status),
        ]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log", help="an lcm-logger log file")
    ap.add_argument("out_dir")
    ap.add_argument("--snapshot-interval", type=float, default=10.0, metavar="S",
                    help="seconds between cable shapes in shapes.csv (default 10, as cablesim)")
    ap.add_argument("--run-id", type=lambda v: int(v, 0), help="which run of the log (default: the longest)")
    a = ap.parse_args(argv)
    if not a.snapshot_interval >= 0.1:
        ap.error("--snapshot-interval must be >= 0.1 s")
    cm = load_types()
    runs, rejected = read_log(a.log, cm)
    if not runs:
        sys.exit(f"lcmlog_to_csv: {a.log}: no {SENSOR}/{COMMAND}/{STATE} messages")
    if a.run_id is not None:
        rid = a.run_id if a.run_id < 2**63 else a.run_id - 2**64
        if rid not in runs:
            sys.exit(f"lcmlog_to_csv: run {a.run_id:#x} not in the log")
    else:
        rid = max(runs, key=lambda r: len(runs[r]["state"]))
    run = runs[rid]
    out = Path(a.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    every = round(a.snapshot_interval / 0.1)
    n_rows = 0
    with open(out / "timeseries.csv", "w") as ts, open(out / "shapes.csv", "w") as sh:
        ts.write(HEADER + "\n")
        sh.write("t_s,node,x_m,y_m,z_m\n")
        for seq, row in rows_of(run):
            ts.write(",".join(row) + "\n")
            n_rows += 1
            if seq % every == 0:
                st = run["state"][seq]
                for j in range(st.n_nodes):
                    sh.write(f"{g(st.t_s)},{j},{g(st.node_x_m[j])},{g(st.node_y_m[j])},{g(st.node_z_m[j])}\n")
    seqs = sorted(run["state"])
    gaps = (seqs[-1] - seqs[0] + 1 - len(seqs)) if seqs else 0
    print(f"lcmlog_to_csv: run {rid & (2**64 - 1):016x}: {n_rows} ticks -> {out}/timeseries.csv, "
          f"{out}/shapes.csv" + (f"; {gaps} ticks missing from the log" if gaps else "")
          + (f"; {rejected} undecodable messages" if rejected else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
