#!/usr/bin/env python3
"""plot_3d.py RUN_DIR [--out DIR] [--from-s T]: the 3-D figures of one cablesim run.

Reads RUN_DIR/timeseries.csv (with the 3-D columns) and RUN_DIR/shapes.csv
and writes PNGs (into RUN_DIR unless --out is given):
  plan.png               plan view: the x-y tracks of ship, tow point and
                         vehicle, and the cable's snapshots seen from above
  shapes3d.png           the cable's snapshots in 3-D (z up, depth below the surface)
  tension_spectrum.png   the tension at the vehicle end over time with its goal (and
                         the slack intervals and snap loads of summary.json), and
                         its power spectral density (Welch: Hann windows, half
                         overlapping, mean removed, one-sided) with the tow point's
                         heave for comparison
The spectrum is taken from --from-s on (default: summary.json's
tension_stats_from_t_s, else the whole run), so the start's transient does
not fill its low frequencies. An incomplete last row is dropped with a note.
"""
import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_run import LBF_N, RunError, drop_partial_snapshot, mark_slack, read_csv, save_figures, twin_y  # noqa: E402

TS_COLS = ("t_s", "tension_n", "tension_cmd_n", "ship_x_m", "ship_y_m", "uuv_x_m", "uuv_y_m", "tow_x_m",
           "tow_y_m", "tow_z_m")
SHAPES_COLS = ("t_s", "node", "x_m", "y_m", "z_m")


def welch(x, fs, nperseg=1024):
    """One-sided power spectral density of x (units^2 per Hz) by Welch's
    method: Hann segments of nperseg samples (fewer if x is shorter),
    half overlapping, each segment's mean removed, averaged. Its integral
    over frequency is the variance of x (Parseval), up to the window's
    leakage. Returns (f_hz, psd)."""
    x = np.asarray(x, dtype=float)
    n = min(nperseg, len(x))
    if n < 8:
        raise RunError(f"too few samples ({len(x)}) for a spectrum")
    step = n // 2
    w = np.hanning(n)
    scale = 1.0 / (fs * np.sum(w * w))
    acc = np.zeros(n // 2 + 1)
    k = 0
    for start in range(0, len(x) - n + 1, step):
        seg = x[start:start + n]
        spec = np.fft.rfft((seg - seg.mean()) * w)
        acc += np.abs(spec) ** 2
        k += 1
    psd = acc / k * scale
    psd[1:-1 if n % 2 == 0 else None] *= 2.0  # one-sided: the negative frequencies folded in
    return np.fft.rfftfreq(n, 1.0 / fs), psd


def decades(p, n=5):
    """y limits of a log axis: n decades below the peak (the leakage floor
    of a calm run's round-off would otherwise take the whole axis)."""
    top = float(np.max(p)) if len(p) and np.max(p) > 0 else 1.0
    return top * 10.0 ** -n, top * 3.0


def snapshot_times(sh, n_max=8):
    times = np.unique(sh["t_s"])
    if len(times) > n_max:
        times = times[np.linspace(0, len(times) - 1, n_max).round().astype(int)]
    return times


def fig_plan(ts, sh, title):
    fig, ax = plt.subplots(figsize=(8, 6))
    if sh is not None:
        for i, t in enumerate(snapshot_times(sh)):
            m = sh["t_s"] == t
            ax.plot(sh["x_m"][m], sh["y_m"][m], color="0.6", lw=0.8, label="cable (snapshots)" if i == 0 else None)
    ax.plot(ts["ship_x_m"], ts["ship_y_m"], label="ship (reference point)")
    ax.plot(ts["tow_x_m"], ts["tow_y_m"], "--", lw=0.8, label="tow point")
    ax.plot(ts["uuv_x_m"], ts["uuv_y_m"], label="vehicle")
    ax.plot(ts["ship_x_m"][-1], ts["ship_y_m"][-1], "s", color="C0")
    ax.plot(ts["uuv_x_m"][-1], ts["uuv_y_m"][-1], "o", color="C2")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m, the initial track)")
    ax.set_ylabel("y (m, + to port)")
    ax.set_title(f"{title}: plan view")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return fig


def fig_shapes3d(sh, title):
    fig = plt.figure(figsize=(8, 6))
    ax = fig.add_subplot(projection="3d")
    for t in snapshot_times(sh):
        m = sh["t_s"] == t
        ax.plot(sh["x_m"][m], sh["y_m"][m], sh["z_m"][m], lw=1.0, label=f"t = {t:.0f} s")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m, + to port)")
    ax.set_zlabel("z (m, up)")
    ax.set_title(f"{title}: cable shapes")
    ax.legend(loc="upper left", fontsize=7)
    return fig


def fig_tension_spectrum(ts, title, from_s, summary=None):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7.5))
    t = ts["t_s"]
    a1.plot(t, ts["tension_n"], lw=0.7, label="tension at the vehicle")
    a1.plot(t, ts["tension_cmd_n"], "--", color="k", lw=0.8, label="goal")
    if from_s > t[0]:
        a1.axvline(from_s, color="0.5", lw=0.8, ls=":", label=f"statistics from {from_s:.0f} s")
    mark_slack(a1, summary)
    a1.set_xlabel("t (s)")
    a1.set_ylabel("tension (N)")
    twin_y(a1, LBF_N, "tension (lbf)")
    a1.set_title(f"{title}: tension")
    a1.grid(True, alpha=0.3)
    a1.legend(loc="best", fontsize=8)
    m = t >= from_s - 1e-9
    fs = 1.0 / np.median(np.diff(t))
    f, p = welch(ts["tension_n"][m], fs)
    f_max = min(0.5, f[-1])
    shown = (f > 0) & (f <= f_max)
    a2.semilogy(f[shown], p[shown], label="tension (N²/Hz)")
    a2.set_ylim(*decades(p[shown]))
    fz, pz = welch(ts["tow_z_m"][m], fs)
    if np.any(pz[shown] > 0):
        a3 = a2.twinx()
        a3.semilogy(fz[shown], pz[shown], color="C1", lw=0.8, label="tow point heave (m²/Hz)")
        a3.set_ylim(*decades(pz[shown]))
        a3.set_ylabel("tow point heave PSD (m²/Hz)")
        a3.legend(loc="upper right", fontsize=8)
    a2.set_xlim(0, f_max)
    a2.set_xlabel("frequency (Hz)")
    a2.set_ylabel("tension PSD (N²/Hz)")
    a2.set_title(f"spectrum from t = {from_s:.0f} s (Welch, {len(f) * 2 - 2}-sample Hann segments)")
    a2.grid(True, which="both", alpha=0.3)
    a2.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    return fig


def make_figures(run_dir, from_s=None, notes=None):
    notes = [] if notes is None else notes
    run_dir = Path(run_dir)
    ts = read_csv(run_dir / "timeseries.csv", TS_COLS, notes)
    if len(ts["t_s"]) < 2:
        raise RunError(f"{run_dir / 'timeseries.csv'}: fewer than two complete rows")
    js = None
    try:
        js = json.loads((run_dir / "summary.json").read_text())
    except (OSError, ValueError):
        notes.append("no readable summary.json: no slack marks" + ("" if from_s is not None else
                                                                     ", and the spectrum is over the whole run"))
    if from_s is None:
        from_s = float(ts["t_s"][0])
        if js and js.get("tension_stats_from_t_s") is not None:
            from_s = float(js["tension_stats_from_t_s"])
    if np.count_nonzero(ts["t_s"] >= from_s - 1e-9) < 8:
        from_s = float(ts["t_s"][0])
    sh = None
    shapes = run_dir / "shapes.csv"
    if shapes.exists() and shapes.stat().st_size > 0:
        sh = drop_partial_snapshot(read_csv(shapes, SHAPES_COLS, notes), shapes, notes)
        if len(sh["t_s"]) == 0:
            sh = None
    title = run_dir.name
    figs = {"plan.png": fig_plan(ts, sh, title), "tension_spectrum.png": fig_tension_spectrum(ts, title, from_s, js)}
    if sh is not None:
        figs["shapes3d.png"] = fig_shapes3d(sh, title)
    else:
        notes.append("no cable snapshots: shapes3d.png not written")
    return figs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", help="folder for the PNGs (default: RUN_DIR)")
    ap.add_argument("--from-s", type=float, help="the spectrum from this time on (default: the statistics' start)")
    a = ap.parse_args(argv)
    notes = []
    try:
        figs = make_figures(a.run_dir, a.from_s, notes)
    except RunError as e:
        print(f"plot_3d: {e}", file=sys.stderr)
        return 1
    save_figures(figs, Path(a.out or a.run_dir))
    for n in notes:
        print(f"plot_3d: {n}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
