#!/usr/bin/env python3
"""plot_envelope.py ENVELOPE_CSV OUT_PNG: the figure of `cablesim envelope`.

Left: the (ship speed, vehicle depth) grid; feasible points in green with the
chosen goals (tension in lbf, scope in ft), infeasible points as red crosses
with their reason's kind (thrust, clearance, reach, window, vertical force)
and a numbered list of the full reasons below. Right: the usable tension
range at each point (tension_min_n..tension_max_n, a bar per depth) and the
chosen tension goal. SI axes with ft/s and lbf twins.
"""
import csv
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FT_M = 0.3048
LBF_N = 4.448222
NEEDED = ("ship_speed_mps", "depth_m", "feasible", "scope_goal_m", "tension_goal_n", "reason",
          "tension_min_n", "tension_max_n")
KINDS = (("thrust", "thrust"), ("clearing the ship", "clearance"), ("reaches at most", "reach"),
         ("cannot reach", "reach"), ("window", "scope window"), ("vertical force", "vertical force"),
         ("render", "render"))
MARKERS = {"thrust": "X", "clearance": "v", "reach": "s", "scope window": "D", "vertical force": "^",
           "render": "P", "other": "x"}


class EnvelopeError(Exception):
    pass


def read(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise EnvelopeError(f"{path}: {e.strerror}") from None
    if not rows:
        raise EnvelopeError(f"{path}: no points")
    missing = [c for c in NEEDED if c not in rows[0]]
    if missing:
        raise EnvelopeError(f"{path}: missing columns {', '.join(missing)}")
    out = []
    for i, r in enumerate(rows, start=2):
        try:
            p = {k: float(r[k]) for k in NEEDED if k != "reason"}
        except ValueError:
            raise EnvelopeError(f"{path}:{i}: a value is not a number") from None
        p["reason"] = r["reason"]
        p["feasible"] = int(p["feasible"]) == 1
        out.append(p)
    return out


def kind(reason):
    for key, name in KINDS:
        if key in reason:
            return name
    return "other"


def plot(points, png):
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(14, 6.5), constrained_layout=True)
    feas = [p for p in points if p["feasible"]]
    bad = [p for p in points if not p["feasible"]]
    if feas:
        ax.scatter([p["ship_speed_mps"] for p in feas], [p["depth_m"] for p in feas], s=90, c="tab:green",
                   label="feasible (goal: lbf / ft)", zorder=3)
    for p in feas:
        ax.annotate(f"{p['tension_goal_n'] / LBF_N:.0f} / {p['scope_goal_m'] / FT_M:.0f}",
                    (p["ship_speed_mps"], p["depth_m"]), textcoords="offset points", xytext=(0, 8),
                    ha="center", fontsize=7)
    notes = []
    seen = set()
    for p in bad:
        k = kind(p["reason"])
        notes.append(p["reason"])
        ax.scatter(p["ship_speed_mps"], p["depth_m"], s=110, c="tab:red", marker=MARKERS[k], zorder=3,
                   label=f"infeasible: {k}" if k not in seen else None)
        seen.add(k)
        ax.annotate(str(len(notes)), (p["ship_speed_mps"], p["depth_m"]), textcoords="offset points",
                    xytext=(7, -12), fontsize=8, color="tab:red")
    dmin = min(p["depth_m"] for p in points)
    dmax = max(p["depth_m"] for p in points)
    pad = 0.08 * (dmax - dmin) + 2.0
    ax.set_ylim(dmax + pad, dmin - pad)  # depth grows downward
    ax.set_xlabel("ship speed (m/s)")
    ax.set_ylabel("vehicle depth (m)")
    ax.set_title("steady tow: feasible goals and why not")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.09), ncol=3, fontsize=8)
    top = ax.secondary_xaxis("top", functions=(lambda v: v / FT_M, lambda v: v * FT_M))
    top.set_xlabel("ship speed (ft/s)")

    depths = sorted({p["depth_m"] for p in points})
    speeds = sorted({p["ship_speed_mps"] for p in points})
    dv = (speeds[1] - speeds[0]) if len(speeds) > 1 else 0.3
    width = 0.8 * dv / max(1, len(depths))
    for j, d in enumerate(depths):
        pts = [p for p in points if p["depth_m"] == d]
        x = [p["ship_speed_mps"] + (j - (len(depths) - 1) / 2) * width for p in pts]
        lo = [p["tension_min_n"] for p in pts]
        hi = [p["tension_max_n"] for p in pts]
        bars = ax2.bar(x, [h - l for h, l in zip(hi, lo)], bottom=lo, width=width, alpha=0.45,
                       label=f"usable range, {d:g} m")
        ax2.scatter([xi for xi, p in zip(x, pts) if p["feasible"]],
                    [p["tension_goal_n"] for p in pts if p["feasible"]], s=18, color=bars.patches[0].get_facecolor()
                    if bars.patches else None, edgecolor="k", zorder=3)
    ax2.set_xlabel("ship speed (m/s)")
    ax2.set_ylabel("tension at the vehicle (N)")
    ax2.set_title("usable tension range (bars) and tension goal (dots)")
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=8)
    right = ax2.secondary_yaxis("right", functions=(lambda t: t / LBF_N, lambda t: t * LBF_N))
    right.set_ylabel("tension (lbf)")
    if notes:
        text = "\n".join(textwrap.shorten(f"{i}. {n}", 190) for i, n in enumerate(notes, start=1))
        fig.text(0.01, -0.06, text, fontsize=7, va="top", family="monospace")
    fig.savefig(png, dpi=110, bbox_inches="tight")
    plt.close(fig)


def main(argv):
    if len(argv) != 3:
        print("usage: plot_envelope.py ENVELOPE_CSV OUT_PNG", file=sys.stderr)
        return 2
    try:
        plot(read(argv[1]), argv[2])
    except EnvelopeError as e:
        print(f"plot_envelope: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
