#!/usr/bin/env python3
"""compare_runs.py: how far a run is from a reference run of the same scenario.

Usage: compare_runs.py REF_DIR RUN_DIR [--check] [--markdown NAME]

Both directories are `cablesim run` outputs (timeseries.csv, summary.txt).
Prints the tension RMS difference over the common control ticks (and as a
fraction of 311.38 N, the paper's 70 lb), the final scope difference, both
settle times (from summary.txt) and their relative difference, and the
stand-off (vehicle ahead of the tow point) at the end and its largest
relative difference over the run. --check exits 1 when a difference is over
the accuracy targets of sim/src/system/README.md ("Accuracy"): tension RMS
<= 0.5 % of 311.38 N, final scope <= 1 cm, settle time <= 1 %, stand-off
<= 0.05 %.
"""
import argparse
import configparser
import re
import sys
from pathlib import Path

import numpy as np

TENSION_REF_N = 70 * 4.448222
LIMITS = {"tension_rms_frac": 0.005, "final_scope_m": 0.01, "settle_frac": 0.01, "standoff_frac": 0.0005}


def read(run_dir):
    path = Path(run_dir) / "timeseries.csv"
    data = np.genfromtxt(path, delimiter=",", names=True)
    text = (Path(run_dir) / "summary.txt").read_text()
    m = re.search(r"Settled \([^)]*\) at t = ([0-9.]+) s", text)
    settle = float(m.group(1)) if m else None
    m = re.search(r"real-time factor ([0-9.]+)x \(([0-9.]+)x on CPU time\)", text)
    rtf = float(m.group(2)) if m else None
    return data, settle, rtf


def tow_x_offset(scenario):
    cp = configparser.ConfigParser(inline_comment_prefixes=(";",), strict=False)
    cp.read(scenario)
    if cp.has_option("ship", "tow_point_m"):
        return float(cp["ship"]["tow_point_m"].split()[0])
    return -30.0  # the default (sim/PARAMETERS.md)


def compare(ref_dir, run_dir, scenario=None):
    a, settle_a, _ = read(ref_dir)
    b, settle_b, rtf_b = read(run_dir)
    ta = np.round(a["t_s"] * 10).astype(np.int64)
    tb = np.round(b["t_s"] * 10).astype(np.int64)
    common, ia, ib = np.intersect1d(ta, tb, return_indices=True)
    if len(common) < 2:
        raise SystemExit("compare_runs: the runs share fewer than two ticks")
    off = tow_x_offset(scenario) if scenario else -30.0
    sa = a["uuv_x_m"][ia] - (a["ship_x_m"][ia] + off)
    sb = b["uuv_x_m"][ib] - (b["ship_x_m"][ib] + off)
    d_t = b["tension_n"][ib] - a["tension_n"][ia]
    r = {
        "ticks": len(common),
        "tension_rms_n": float(np.sqrt(np.mean(d_t**2))),
        "final_scope_m": float(abs(b["scope_m"][ib][-1] - a["scope_m"][ia][-1])),
        "settle_ref_s": settle_a,
        "settle_s": settle_b,
        "standoff_final_frac": float(abs(sb[-1] - sa[-1]) / abs(sa[-1])),
        "standoff_max_frac": float(np.max(np.abs(sb - sa) / np.abs(sa))),
        "rtf_cpu": rtf_b,
    }
    r["tension_rms_frac"] = r["tension_rms_n"] / TENSION_REF_N
    if settle_a is not None and settle_b is not None:
        r["settle_frac"] = abs(settle_b - settle_a) / settle_a
    else:
        r["settle_frac"] = float("inf") if (settle_a is None) != (settle_b is None) else 0.0
    return r


def failures(r):
    out = []
    if r["tension_rms_frac"] > LIMITS["tension_rms_frac"]:
        out.append("tension RMS")
    if r["final_scope_m"] > LIMITS["final_scope_m"]:
        out.append("final scope")
    if r["settle_frac"] > LIMITS["settle_frac"]:
        out.append("settle time")
    if r["standoff_final_frac"] > LIMITS["standoff_frac"]:
        out.append("stand-off")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ref_dir")
    ap.add_argument("run_dir")
    ap.add_argument("--scenario", help="the scenario (for the tow point); default -30 m")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--markdown", metavar="NAME", help="print one markdown table row named NAME")
    args = ap.parse_args()
    r = compare(args.ref_dir, args.run_dir, args.scenario)
    fmt_settle = lambda v: "none" if v is None else f"{v:.1f}"
    if args.markdown:
        print(f"| {args.markdown} | {r['tension_rms_n']:.3f} N ({100 * r['tension_rms_frac']:.3f} %) | "
              f"{100 * r['final_scope_m']:.2f} cm | {fmt_settle(r['settle_s'])} s vs "
              f"{fmt_settle(r['settle_ref_s'])} s ({100 * r['settle_frac']:.3f} %) | "
              f"{100 * r['standoff_final_frac']:.4f} % (max {100 * r['standoff_max_frac']:.4f} %) |")
    else:
        for k, v in r.items():
            print(f"{k}: {v}")
    bad = failures(r)
    if args.check and bad:
        print("compare_runs: over the accuracy targets: " + ", ".join(bad), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
