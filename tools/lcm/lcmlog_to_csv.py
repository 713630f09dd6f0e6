#!/usr/bin/env python3
"""lcmlog_to_csv.py LOG OUT_DIR: turn an lcm-logger log of a lockstep run back
into cablesim's timeseries.csv and shapes.csv (same headers, "%.9g").

Every column comes from the run's CABLEMGR_STATE messages (state_t), which
carry each timeseries.csv column as the double the simulator printed into its
row, and the cable node positions of the tick: each tick present in the log
gives exactly the run's line (byte for byte), and shapes.csv has the run's
lines at every snapshot tick present. A tick the logger did not record is
left out and reported, never invented.

A log may hold several runs; the one with the most ticks is used unless
--run-id is given. Duplicated messages are merged (first copy wins).
"""
import argparse
import sys
from pathlib import Path

import lcm

HEADER = (
    "t_s,scope_m,scope_cmd_m,tension_n,tension_cmd_n,payout_rate_mps,payout_rate_cmd_mps,ship_x_m,"
    "ship_speed_mps,uuv_x_m,uuv_y_m,uuv_z_m,uuv_speed_mps,vehicle_speed_cmd_mps,constraint_error_m,"
    "lambda_iterations,mode,status,ship_y_m,ship_heading_deg,uuv_heading_deg,cross_track_m,tow_x_m,tow_y_m,"
    "tow_z_m,wave_elevation_m,tow_tension_n"
)
STATE = "CABLEMGR_STATE"
# The double columns of HEADER, in order, as state_t fields of the same name:
# the planar model's 15, the three integers, then the 3-D ones.
DOUBLE_COLUMNS = HEADER.split(",")[:15]
DOUBLE_COLUMNS_3D = HEADER.split(",")[18:]


def g(x):
    # Python's %-formatting of a float follows C's printf "%.9g" (exponent
    # with at least two digits, "nan", "inf", "-0").
    return "%.9g" % x


def load_types():
    here = Path(__file__).resolve().parent
    sys.path.insert(0, str(here.parent.parent / "build" / "gen" / "py"))
    try:
        import cablemgr  # noqa: F401
    except ImportError:
        sys.exit("lcmlog_to_csv: generated LCM types not found in build/gen/py: run make gen-py")
    return sys.modules["cablemgr"]


def read_log(path, cm):
    """run_id -> {seq: state_t}; and the number of undecodable messages."""
    runs = {}
    rejected = 0
    try:
        log = lcm.EventLog(str(path), "r")
    except (IOError, OSError) as e:
        raise SystemExit(f"lcmlog_to_csv: {path}: cannot open: {e}")
    for ev in log:
        if ev.channel != STATE:
            continue
        try:
            m = cm.state_t.decode(ev.data)
        except ValueError:
            rejected += 1  # another state_t version, or a damaged message
            continue
        runs.setdefault(m.run_id, {}).setdefault(m.seq, m)
    log.close()
    return runs, rejected


def timeseries_line(st):
    return ",".join([*(g(getattr(st, c)) for c in DOUBLE_COLUMNS),
                     str(st.lambda_iterations), str(st.mode), str(st.status),
                     *(g(getattr(st, c)) for c in DOUBLE_COLUMNS_3D)])


def shape_lines(st):
    t = g(st.t_s)
    return [f"{t},{j},{g(st.node_x_m[j])},{g(st.node_y_m[j])},{g(st.node_z_m[j])}" for j in range(st.n_nodes)]


def ranges(seqs):
    """[3, 4, 5, 9] -> "3-5, 9"."""
    out, start = [], None
    for i, s in enumerate(seqs):
        if start is None:
            start = s
        if i + 1 == len(seqs) or seqs[i + 1] != s + 1:
            out.append(str(start) if start == s else f"{start}-{s}")
            start = None
    return ", ".join(out)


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
        sys.exit(f"lcmlog_to_csv: {a.log}: no decodable {STATE} messages"
                 + (f" ({rejected} of another state_t version or damaged)" if rejected else ""))
    if a.run_id is not None:
        rid = a.run_id if a.run_id < 2**63 else a.run_id - 2**64
        if rid not in runs:
            sys.exit(f"lcmlog_to_csv: run {a.run_id:#x} not in the log")
    else:
        rid = max(runs, key=lambda r: len(runs[r]))
    run = runs[rid]
    seqs = sorted(run)
    out = Path(a.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    every = round(a.snapshot_interval / 0.1)
    with open(out / "timeseries.csv", "w") as ts, open(out / "shapes.csv", "w") as sh:
        ts.write(HEADER + "\n")
        sh.write("t_s,node,x_m,y_m,z_m\n")
        for seq in seqs:
            ts.write(timeseries_line(run[seq]) + "\n")
            if seq % every == 0:
                sh.writelines(line + "\n" for line in shape_lines(run[seq]))
    # A run starts at seq 0; ticks after the last one logged are unknown.
    present = set(seqs)
    missing = [s for s in range(0, seqs[-1] + 1) if s not in present]
    print(f"lcmlog_to_csv: run {rid & (2**64 - 1):016x}: {len(seqs)} ticks (seq 0..{seqs[-1]}) -> "
          f"{out}/timeseries.csv, {out}/shapes.csv"
          + (f"; {len(missing)} ticks missing from the log: seq {ranges(missing)}" if missing else "")
          + (f"; {rejected} undecodable messages" if rejected else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
