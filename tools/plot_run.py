#!/usr/bin/env python3
"""plot_run.py RUN_DIR [--out DIR]: the paper's figures of one cablesim run.

Reads RUN_DIR/timeseries.csv and RUN_DIR/shapes.csv and writes PNGs (into
RUN_DIR unless --out is given), every axis labelled in SI with a twin axis
in ft or lbf:
  scope.png        cable length vs time (Figs. 7a, 8a, 9a)
  tension.png      tension at the vehicle end vs time (Figs. 7b, 8b, 9b)
  constraint.png   constraint error norm vs time (Figs. 7c, 8c)
  shapes.png       cable shapes at several instants (Fig. 7d)
"""
import argparse
import csv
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


def read_csv(path, needed):
    """Columns of a CSV as float arrays, checking the header has `needed`."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise RunError(f"{path}: {e.strerror}") from None
    if not rows:
        raise RunError(f"{path}: empty file")
    header = rows[0]
    missing = [c for c in needed if c not in header]
    if missing:
        raise RunError(f"{path}: missing column(s) {', '.join(missing)}")
    body = [r for r in rows[1:] if r]
    if not body:
        raise RunError(f"{path}: no data rows")
    try:
        data = np.array([[float(v) for v in r] for r in body])
    except ValueError as e:
        raise RunError(f"{path}: not a number: {e}") from None
    if data.shape[1] != len(header):
        raise RunError(f"{path}: rows do not match the header's {len(header)} columns")
    return {name: data[:, i] for i, name in enumerate(header)}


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


def make_figures(run_dir):
    """{file name: matplotlib figure} for a run directory."""
    run_dir = Path(run_dir)
    ts = read_csv(run_dir / "timeseries.csv", TIMESERIES_COLS)
    sh = read_csv(run_dir / "shapes.csv", SHAPES_COLS)
    title = run_dir.resolve().name
    return {
        "scope.png": fig_series(ts, title, "scope_m", "cable length", "m", FT_M, "ft", "cable length",
                                "scope_cmd_m"),
        "tension.png": fig_series(ts, title, "tension_n", "tension at the vehicle", "N", LBF_N, "lbf",
                                  "cable tension", "tension_cmd_n"),
        "constraint.png": fig_series(ts, title, "constraint_error_m", "constraint error norm", "m", FT_M, "ft",
                                     "constraint error norm"),
        "shapes.png": fig_shapes(sh, title),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", help="a cablesim --out directory")
    ap.add_argument("--out", help="where to write the PNGs (default: RUN_DIR)")
    a = ap.parse_args(argv)
    out = Path(a.out or a.run_dir)
    try:
        figs = make_figures(a.run_dir)
        out.mkdir(parents=True, exist_ok=True)
        for name, fig in figs.items():
            fig.savefig(out / name, dpi=110, bbox_inches="tight")
            plt.close(fig)
            print(out / name)
    except RunError as e:
        print(f"plot_run: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
