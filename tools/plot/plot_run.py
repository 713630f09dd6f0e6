#!/usr/bin/env python3
"""plot_run.py RUN_DIR [--out DIR]: the paper's figures of one cablesim run.

Reads RUN_DIR/timeseries.csv and RUN_DIR/shapes.csv and writes PNGs (into
RUN_DIR unless --out is given), every axis labelled in SI with a twin axis
in ft or lbf. It plots whatever a run wrote: an incomplete last row (a run
killed mid-write, a full disk) is left out with a note on stderr, and a
missing or empty shapes.csv only drops shapes.png.
  scope.png        cable length vs time (Figs. 7a, 8a, 9a)
  tension.png      tension at the vehicle end vs time (Figs. 7b, 8b, 9b), with
                   the slack intervals at the vehicle and at the ship end shaded
                   and the snap load that ended each marked (from summary.json)
  constraint.png   constraint error norm vs time (Figs. 7c, 8c)
  shapes.png       cable shapes at several instants (Fig. 7d)
"""
import argparse
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FT_M = 0.3048
LBF_N = 4.448222
TIMESERIES_COLS = ("t_s", "scope_m", "scope_cmd_m", "tension_n", "tension_cmd_n", "constraint_error_m")
SHAPES_COLS = ("t_s", "node", "x_m", "y_m", "z_m")


class RunError(Exception):
    pass


def read_csv(path, needed, notes):
    """Columns of a CSV as float arrays, checking the header has `needed`.
    An incomplete last row (no newline, too few fields, a cut number) is
    dropped with a note in `notes`; a bad row before it is an error."""
    try:
        with open(path, newline="") as f:
            text = f.read()
    except OSError as e:
        raise RunError(f"{path}: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise RunError(f"{path}: not text: {e.reason} at byte {e.start}") from None
    lines = text.splitlines(keepends=True)
    if not lines:
        raise RunError(f"{path}: empty file")
    header = next(csv.reader([lines[0]]))
    missing = [c for c in needed if c not in header]
    if missing:
        raise RunError(f"{path}: missing column(s) {', '.join(missing)}")
    rows = []
    for n, line in enumerate(lines[1:], start=2):
        last = n == len(lines)
        if not line.strip():
            continue
        fields = line.rstrip("\r\n").split(",")
        try:
            if not line.endswith("\n") or len(fields) != len(header):
                raise ValueError(f"{len(fields)} of {len(header)} fields" + ("" if line.endswith("\n") else
                                                                            ", no end of line"))
            rows.append([float(v) for v in fields])
        except ValueError as e:
            if last:
                notes.append(f"{path}:{n}: the last row is incomplete ({e}): left out")
                continue
            raise RunError(f"{path}:{n}: not a row of {len(header)} numbers: {e}") from None
    if not rows:
        raise RunError(f"{path}: no data rows")
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(header)}


def drop_partial_snapshot(sh, path, notes):
    """A last instant with fewer nodes than the others (an older run cut
    mid-snapshot) is left out."""
    times, counts = np.unique(sh["t_s"], return_counts=True)
    if len(times) > 1 and counts[-1] < counts[:-1].max():
        notes.append(f"{path}: the last snapshot (t = {times[-1]:g} s) has {counts[-1]} of {counts[:-1].max()} "
                     "nodes: left out")
        keep = sh["t_s"] != times[-1]
        sh = {k: v[keep] for k, v in sh.items()}
    return sh


def twin_y(ax, factor, label):
    sec = ax.secondary_yaxis("right", functions=(lambda v: v / factor, lambda v: v * factor))
    sec.set_ylabel(label)
    return sec


def twin_x(ax, factor, label):
    sec = ax.secondary_xaxis("top", functions=(lambda v: v / factor, lambda v: v * factor))
    sec.set_xlabel(label)
    return sec


def fig_series(ts, title, col, label, unit_si, factor, unit_us, what, cmd_col=None):
    """One quantity vs time (and its command, dashed, if cmd_col), SI on the
    left axis, US units on the right."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(ts["t_s"], ts[col], label=label)
    if cmd_col:
        ax.plot(ts["t_s"], ts[cmd_col], "--", label="commanded")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"{label} [{unit_si}]")
    twin_y(ax, factor, f"{label} [{unit_us}]")
    ax.set_title(f"{title}: {what} vs time")
    ax.grid(True, alpha=0.3)
    if cmd_col:
        ax.legend()
    return fig


SLACK_ENDS = (("slack_vehicle", "the vehicle", "tab:red"), ("slack_ship", "the ship end", "tab:orange"))


def read_summary(run_dir, notes):
    """summary.json as a dict, or None (with a note) when it cannot be read."""
    try:
        return json.loads((Path(run_dir) / "summary.json").read_text())
    except (OSError, ValueError) as e:
        notes.append(f"no readable summary.json ({e}): no slack marks")
        return None


def mark_slack(ax, summary):
    """Shades each slack interval of summary.json (at the vehicle and at the
    ship end) and marks the snap load that ended it; returns how many
    intervals were shaded."""
    n = 0
    for prefix, where, color in SLACK_ENDS:
        events = (summary or {}).get(f"{prefix}_events") or []
        for i, e in enumerate(events):
            ax.axvspan(e["t_s"], e["t_s"] + max(e["duration_s"], 0.1), color=color, alpha=0.3, lw=0,
                       label=f"slack at {where}" if i == 0 else None)
            ax.plot([e["snap_t_s"]], [e["snap_n"]], "v", color=color, ms=5,
                    label=f"snap load at {where}" if i == 0 else None)
            n += 1
    return n


def fig_shapes(sh, title, n_instants=6):
    """The cable at up to n_instants snapshot times spread evenly over the run,
    in the vertical plane along the track, measured from the tow point (the
    ship moves on, so inertial shapes would lie side by side, not overlay)."""
    times = np.unique(sh["t_s"])
    pick = times[np.unique(np.linspace(0, len(times) - 1, min(n_instants, len(times))).round().astype(int))]
    fig, ax = plt.subplots(figsize=(7, 5))
    for t in pick:
        sel = sh["t_s"] == t
        order = np.argsort(sh["node"][sel])
        x, z = sh["x_m"][sel][order], sh["z_m"][sel][order]
        ax.plot(x - x[0], z - z[0], marker=".", ms=3, label=f"t = {t:g} s")
    ax.set_xlabel("x from the tow point, along the track [m]")
    ax.set_ylabel("z from the tow point, up [m]")
    twin_x(ax, FT_M, "x from the tow point [ft]")
    twin_y(ax, FT_M, "z [ft]")
    ax.set_title(f"{title}: cable shapes", pad=28)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def make_figures(run_dir, notes=None):
    """{file name: matplotlib figure} for a run directory; what was left out
    is appended to `notes`."""
    notes = [] if notes is None else notes
    run_dir = Path(run_dir)
    ts = read_csv(run_dir / "timeseries.csv", TIMESERIES_COLS, notes)
    title = run_dir.resolve().name
    tension = fig_series(ts, title, "tension_n", "tension at the vehicle", "N", LBF_N, "lbf", "cable tension",
                         "tension_cmd_n")
    if mark_slack(tension.axes[0], read_summary(run_dir, notes)):
        tension.axes[0].legend(fontsize=8)
    figs = {
        "scope.png": fig_series(ts, title, "scope_m", "cable length", "m", FT_M, "ft", "cable length",
                                "scope_cmd_m"),
        "tension.png": tension,
        "constraint.png": fig_series(ts, title, "constraint_error_m", "constraint error norm", "m", FT_M, "ft",
                                     "constraint error norm"),
    }
    try:
        sh = read_csv(run_dir / "shapes.csv", SHAPES_COLS, notes)
        figs["shapes.png"] = fig_shapes(drop_partial_snapshot(sh, run_dir / "shapes.csv", notes), title)
    except RunError as e:
        notes.append(f"{e}: no shapes.png")
    return figs


def save_figures(figs, out):
    """Writes each figure to out/NAME (created if missing) and prints its path."""
    out.mkdir(parents=True, exist_ok=True)
    for name, fig in figs.items():
        fig.savefig(out / name, dpi=110, bbox_inches="tight")
        plt.close(fig)
        print(out / name)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", help="a cablesim --out directory")
    ap.add_argument("--out", help="where to write the PNGs (default: RUN_DIR)")
    a = ap.parse_args(argv)
    out = Path(a.out or a.run_dir)
    notes = []
    try:
        figs = make_figures(a.run_dir, notes)
        for n in notes:
            print(f"plot_run: note: {n}", file=sys.stderr)
        save_figures(figs, out)
    except RunError as e:
        for n in notes:
            print(f"plot_run: note: {n}", file=sys.stderr)
        print(f"plot_run: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"plot_run: {e.filename}: {e.strerror}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
