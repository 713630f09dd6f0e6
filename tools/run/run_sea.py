#!/usr/bin/env python3
"""run_sea.py [--out DIR] [--duration S] [--cablesim PATH]: the tension mode at sea, four rows.

`make run-sea`. Runs sea state 4 (sim/scenarios/seastate4_ahc.ini's sea, cable, ship, vehicle and
goals) four ways and compares them (README "At sea"):
  paper/paper   the paper's law on the paper's winch: sim/scenarios/seastate4.ini as shipped
  paper/fast    the paper's law on the fast winch: seastate4_ahc.ini with tension_mode = 0
  mode/fast     the tension mode on the fast winch: seastate4_ahc.ini as shipped
  floor         the tension mode on the ideal winch ([winch] model = ideal), dt 10 ms
Writes into DIR (default build/sea): scenarios/ (the four files run), runs/NAME/ (each run's
output), sea_table.md (the table, stamped), sea.json (its numbers) and sea.png (both ends'
tensions over time and their spectra, the payout rate against the sheave's heave velocity, the
slack and snap events). Statistics from t = [run] transient_s (60 s) on, as the runs' summaries.
"""
import argparse
import configparser
import datetime
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "plot"))
from plot_run import LBF_N, RunError, mark_slack, read_csv, read_summary, twin_y  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent.parent
SCENARIOS = ROOT / "sim" / "scenarios"
T0_S = 60.0  # the scenarios' transient_s: the waves ramp in over 30 s
STATUS_EXT_DRIVE_SAT = 1 << 6  # firmware/README.md "At sea"
STATUS_EXT_FALLBACK = 1 << 4
ROWS = (
    ("paper/paper", "the paper's law, the paper's winch"),
    ("paper/fast", "the paper's law, the fast winch"),
    ("mode/fast", "the tension mode, the fast winch"),
    ("floor", "the floor: the tension mode, the ideal winch"),
)


def substitute(text, pattern, repl):
    out, k = re.subn(pattern, repl, text, flags=re.M)
    if k != 1:
        raise RunError(f"seastate4_ahc.ini: expected one line matching {pattern!r}, found {k}")
    return out


def scenario_texts(duration_s=None):
    """The four scenario files' texts, keyed by row name."""
    ahc = (SCENARIOS / "seastate4_ahc.ini").read_text()
    texts = {
        "paper/paper": (SCENARIOS / "seastate4.ini").read_text(),
        "paper/fast": substitute(ahc, r"^tension_mode = 1\b.*$", "tension_mode = 0"),
        "mode/fast": ahc,
        "floor": substitute(substitute(ahc, r"^model = fast\b.*$", "model = ideal"), r"^dt_s = \S+.*$",
                            "dt_s = 0.01"),
    }
    if duration_s is not None:
        texts = {k: substitute(v, r"^duration_s = \S+.*$", f"duration_s = {duration_s:g}")
                 for k, v in texts.items()}
    return texts


def run_all(out, cablesim, duration_s=None):
    """Writes and runs the four scenarios; returns {name: run_dir}."""
    (out / "scenarios").mkdir(parents=True, exist_ok=True)
    dirs = {}
    for name, text in scenario_texts(duration_s).items():
        slug = name.replace("/", "_")
        sc = out / "scenarios" / f"{slug}.ini"
        sc.write_text(text)
        run_dir = out / "runs" / slug
        r = subprocess.run([str(cablesim), "run", str(sc), "--out", str(run_dir), "--force", "--quiet"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise RunError(f"{sc}: cablesim run failed ({r.returncode}): {r.stderr.strip()}")
        dirs[name] = run_dir
    return dirs


def winch_limits(scenario_text):
    """The winch's model and limits as the scenario sets them: its [winch]
    keys (sim/scenarios/README.md) over their defaults, which
    sim/scenarios/template.ini holds (`cablesim template`'s text, kept equal
    to it by tests/py/test_first_hour.py). Returns (model, rate m/s, accel
    m/s^2, power W or None)."""
    cp = configparser.ConfigParser(inline_comment_prefixes=(";",), strict=False, interpolation=None)
    cp.read(SCENARIOS / "template.ini")
    cp.read_string(scenario_text)
    w = cp["winch"]

    def num(key):
        return float(w[key].split()[0])

    model = w["model"].split()[0]
    if model == "fast":
        return model, num("fast_max_rate_mps"), num("fast_max_accel_mps2"), num("fast_max_power_w")
    if model == "paper":
        return model, num("max_rate_mps"), num("max_accel_mps2"), None
    return model, None, None, None


def limits(ts, scenario_text):
    """Which limit held: the share of ticks (from T0) at each winch limit,
    the limits read from the row's scenario (winch_limits)."""
    m = ts["t_s"] >= T0_S - 1e-9
    rate, tow = np.abs(ts["payout_rate_mps"][m]), ts["tow_tension_n"][m]
    _, rate_max, acc_max, power_max = winch_limits(scenario_text)
    if rate_max is None:
        return "none (no limits)", 0.0
    if power_max is None:
        lim = rate_max * np.ones_like(rate)
        label = f"rate {rate_max:g} m/s"
    else:
        lim = np.minimum(rate_max, power_max / np.maximum(tow, 1e-9))
        label = f"rate {rate_max:g} m/s or power {power_max / 1000:g} kW"
    frac = float(np.mean(rate >= 0.99 * lim))
    # the acceleration limit, where a whole tick's change of rate is at it
    acc = np.abs(np.diff(ts["payout_rate_mps"])) / np.diff(ts["t_s"])
    acc_frac = float(np.mean(acc[m[1:]] >= 0.99 * acc_max))
    label += f": {100 * frac:.1f} %, acceleration {acc_max:g} m/s^2: {100 * acc_frac:.1f} %"
    frac = max(frac, acc_frac)
    sat = ""
    if "status_ext" in ts:
        sat_frac = float(np.mean((ts["status_ext"][m].astype(int) & STATUS_EXT_DRIVE_SAT) != 0))
        sat = f", DRIVE_SAT {100 * sat_frac:.1f} %"
    return f"{label} of ticks{sat}", frac


def row_stats(name, run_dir, scenario_text):
    notes = []
    ts = read_csv(run_dir / "timeseries.csv", ("t_s", "tension_n", "tow_tension_n", "payout_rate_mps"), notes)
    js = read_summary(run_dir, notes) or {}
    m = ts["t_s"] >= T0_S - 1e-9
    goal = js.get("scope_goal_m") or ts["scope_cmd_m"][-1]
    scope_err = float(np.max(np.abs(ts["scope_m"][m] - goal)) / goal)
    rate = ts["payout_rate_mps"][m]
    held, frac = limits(ts, scenario_text)
    return {
        "name": name,
        "vehicle": {k: float(js[f"tension_{s}"]) for k, s in
                    (("mean", "mean_n"), ("std", "std_n"), ("significant", "significant_n"), ("max", "stats_max_n"))},
        "sheave": {k: float(js[f"tow_tension_{s}"]) for k, s in
                   (("mean", "mean_n"), ("std", "std_n"), ("significant", "significant_n"), ("max", "stats_max_n"))},
        "sheave_min_n": float(ts["tow_tension_n"][m].min()),
        "slack_vehicle": int(js.get("slack_vehicle_intervals", 0)),
        "slack_ship": int(js.get("slack_ship_intervals", 0)),
        "snap_max_n": float(max(js.get("slack_vehicle_max_snap_n") or 0.0, js.get("slack_ship_max_snap_n") or 0.0)),
        "scope_error_max_pct": 100.0 * scope_err,
        "rate_std_mps": float(rate.std()),
        "rate_max_mps": float(np.abs(rate).max()),
        "limit_held": held,
        "limit_frac": frac,
        "verdict": js.get("verdict"),
        "notes": notes,
    }


def table(rows, command, date):
    head = (f"Measured by `{command}`, {date} (600 s of sea state 4 each, statistics from t = 60 s; the "
            "floor at dt 10 ms, the fast winch at 20 ms, the paper's winch at 0.1 s):\n\n")
    lines = ["| row | vehicle tension mean / std / significant / max | sheave tension mean / std / significant / max "
             "| slack events vehicle / ship (largest snap) | scope error (max) | payout rate std / max | limit held |",
             "|---|---|---|---|---:|---|---|"]
    for r in rows:
        v, s = r["vehicle"], r["sheave"]
        snap = f" ({r['snap_max_n']:.0f} N)" if r["slack_vehicle"] + r["slack_ship"] else ""
        lines.append(f"| {dict(ROWS)[r['name']]} | {v['mean']:.1f} / {v['std']:.2f} / {v['significant']:.1f} / "
                     f"{v['max']:.1f} N | {s['mean']:.1f} / {s['std']:.2f} / {s['significant']:.1f} / {s['max']:.1f} N "
                     f"| {r['slack_vehicle']} / {r['slack_ship']}{snap} | {r['scope_error_max_pct']:.2f} % "
                     f"| {r['rate_std_mps']:.3f} / {r['rate_max_mps']:.3f} m/s | {r['limit_held']} |")
    return head + "\n".join(lines) + "\n"


def spectrum(t, x):
    """One-sided amplitude spectrum of x (mean removed, Hann window) over
    frequency in Hz."""
    x = np.asarray(x) - np.mean(x)
    w = np.hanning(len(x))
    dt = float(np.median(np.diff(t)))
    f = np.fft.rfftfreq(len(x), dt)
    a = 2.0 * np.abs(np.fft.rfft(x * w)) / np.sum(w)
    return f, a


def figure(dirs, out_png):
    fig, ax = plt.subplots(3, 2, figsize=(13, 11))
    colors = dict(zip((n for n, _ in ROWS), ("tab:red", "tab:orange", "tab:blue", "tab:green")))
    summaries = {}
    for name, label in ROWS:
        notes = []
        ts = read_csv(dirs[name] / "timeseries.csv", ("t_s", "tension_n", "tow_tension_n", "payout_rate_mps",
                                                       "tow_z_m"), notes)
        summaries[name] = read_summary(dirs[name], notes)
        t, m = ts["t_s"], ts["t_s"] >= T0_S - 1e-9
        c = colors[name]
        ax[0, 0].plot(t, ts["tension_n"], color=c, lw=0.7, label=label)
        ax[0, 1].plot(t, ts["tow_tension_n"], color=c, lw=0.7, label=label)
        for col, a in (("tension_n", ax[1, 0]), ("tow_tension_n", ax[1, 1])):
            f, amp = spectrum(t[m], ts[col][m])
            a.semilogy(f[1:], np.maximum(amp[1:], 1e-4), color=c, lw=0.8, label=label)
        heave_v = np.gradient(ts["tow_z_m"], t)
        ax[2, 0].plot(heave_v[m][::2], ts["payout_rate_mps"][m][::2], ".", color=c, ms=1.5, alpha=0.5, label=label)
    # the slack and snap events of the paper's winch (the only row that has them in sea state 4),
    # on their own panel with its vehicle and sheave tensions
    notes = []
    pp = read_csv(dirs["paper/paper"] / "timeseries.csv", ("t_s", "tension_n", "tow_tension_n"), notes)
    a = ax[2, 1]
    a.plot(pp["t_s"], pp["tension_n"], color="tab:red", lw=0.6, label="vehicle")
    a.plot(pp["t_s"], pp["tow_tension_n"], color="tab:gray", lw=0.6, label="sheave")
    n_slack = sum(mark_slack(a, summaries[n]) for n in ("paper/paper",))
    for n in ("paper/fast", "mode/fast", "floor"):
        n_other = mark_slack(ax[0, 1], summaries[n])
        n_slack += n_other
    a.set_title(f"slack and snap events: the paper's law, the paper's winch\n({n_slack} slack intervals in all four rows)")
    for a, title, unit in ((ax[0, 0], "tension at the vehicle", "N"), (ax[0, 1], "tension at the sheave", "N"),
                           (ax[2, 1], None, "N")):
        if title:
            a.set_title(f"{title} vs time")
        a.set_xlabel("time [s]")
        a.set_ylabel(f"tension [{unit}]")
        twin_y(a, LBF_N, "tension [lbf]")
    for a, title in ((ax[1, 0], "vehicle"), (ax[1, 1], "sheave")):
        a.set_title(f"amplitude spectrum of the tension at the {title} (t >= {T0_S:g} s)")
        a.set_xlabel("frequency [Hz]")
        a.set_ylabel("amplitude [N]")
        a.set_xlim(0.0, 0.5)
    ax[2, 0].set_title("payout rate against the sheave's heave velocity")
    ax[2, 0].set_xlabel("sheave heave velocity [m/s] (+ up)")
    ax[2, 0].set_ylabel("payout rate [m/s] (+ out)")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="upper right", markerscale=4 if a is ax[2, 0] else 1)
    fig.suptitle("Sea state 4 (Hs 1.9 m, Tp 8.8 s, head seas), 1600 ft at 70 lb, 6 ft/s: four winch rows")
    fig.tight_layout()
    fig.savefig(out_png, dpi=80)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "build" / "sea")
    ap.add_argument("--duration", type=float, default=None, help="seconds of each run (default: the files' 600)")
    ap.add_argument("--cablesim", type=Path, default=ROOT / "build" / "bin" / "cablesim")
    a = ap.parse_args(argv)
    try:
        dirs = run_all(a.out, a.cablesim, a.duration)
        texts = scenario_texts(a.duration)
        rows = [row_stats(n, dirs[n], texts[n]) for n, _ in ROWS]
        md = table(rows, "make run-sea", datetime.date.today().isoformat())
        (a.out / "sea_table.md").write_text(md)
        (a.out / "sea.json").write_text(json.dumps(rows, indent=1) + "\n")
        figure(dirs, a.out / "sea.png")
    except RunError as e:
        print(f"run_sea: {e}", file=sys.stderr)
        return 1
    print(md)
    print(f"run_sea: {os.path.relpath(a.out / 'sea.png')}, {os.path.relpath(a.out / 'sea_table.md')}, "
          f"{os.path.relpath(a.out / 'sea.json')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
