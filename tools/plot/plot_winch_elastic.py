#!/usr/bin/env python3
"""The winch tau boundary against the cable's EA, from winch_elastic.toml's artefact.

    plot_winch_elastic.py [CSV] [--figdir DIR] [--level N]

CSV (default sim/studies/results/winch_elastic.csv, written by `tools/docs/doc_tables.py
csv-from-sweep`) has a row per point: run.n, cable.ea_n, winch.time_constant_s,
tension_p2p_tail_n, ..., status. A point is stable when it ran (status ok) and its
tension peak-to-peak over the run's tail is below LEVEL (10 N). At each n and EA the
boundary is the least tau from which every larger tau of the grid is stable, with the
largest unstable tau below it. Prints the table (Markdown) and writes DIR/winch_elastic_boundary.png
(boundary against EA) and DIR/winch_elastic_p2p.png (the peak-to-peak over EA x tau);
--name changes the prefix (winch_elastic_dt for winch_elastic_dt.toml's artefact).
"""

import argparse
import csv
import math
import os

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def load(path, default_n=20):
    rows = []
    with open(path, newline="", encoding="utf-8") as fh:
        for r in csv.DictReader(fh):
            p2p = r["tension_p2p_tail_n"]
            rows.append(
                {
                    # a study with one n sets it in [set]: no column (winch_elastic_dt.toml, 20)
                    "n": int(float(r["run.n"])) if "run.n" in r else default_n,
                    "ea": float(r["cable.ea_n"]),
                    "tau": float(r["winch.time_constant_s"]),
                    "p2p": float(p2p) if p2p not in ("", None) else math.nan,
                    "ok": r.get("status", "ok") == "ok",
                }
            )
    return rows


def stable(r, level):
    return r["ok"] and not math.isnan(r["p2p"]) and r["p2p"] < level


def boundaries(rows, level):
    """{(n, ea): (largest unstable tau or None, least stable tau of the stable tail or None)}"""
    out = {}
    for n in sorted({r["n"] for r in rows}):
        for ea in sorted({r["ea"] for r in rows if r["n"] == n}):
            pts = sorted((r for r in rows if r["n"] == n and r["ea"] == ea), key=lambda r: r["tau"])
            unstable = [r["tau"] for r in pts if not stable(r, level)]
            last_bad = max(unstable) if unstable else None
            above = [r["tau"] for r in pts if last_bad is None or r["tau"] > last_bad]
            out[(n, ea)] = (last_bad, min(above) if above else None)
    return out


def fmt_ea(ea):
    if math.isinf(ea):
        return "inf (inextensible)"
    return f"{ea:.3g} N".replace("e+0", "e").replace("e+", "e")


def table(rows, level):
    b = boundaries(rows, level)
    ns = sorted({k[0] for k in b})
    eas = sorted({k[1] for k in b})
    taus = sorted({r["tau"] for r in rows})
    lo = taus[0]

    def cell(v):
        bad, good = v
        if bad is None:
            return f"stable at every τ (from {lo:g} s)"
        if good is None:
            return f"unstable at every τ (to {bad:g} s)"
        return f"{bad:g} / {good:g} s"

    lines = ["| EA | " + " | ".join(f"n = {n}: last unstable / first stable τ" for n in ns) + " |"]
    lines.append("|---|" + "---:|" * len(ns))
    for ea in eas:
        lines.append(f"| {fmt_ea(ea)} | " + " | ".join(cell(b[(n, ea)]) if (n, ea) in b else "-" for n in ns) + " |")
    return "\n".join(lines)


def plot(rows, level, figdir, name="winch_elastic", title=""):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    b = boundaries(rows, level)
    ns = sorted({k[0] for k in b})
    eas = sorted({k[1] for k in b})
    finite = [e for e in eas if not math.isinf(e)]
    # inf is drawn one decade-step beyond the stiffest finite EA
    x_inf = finite[-1] * 4 if finite else 1.0
    xs = {e: (x_inf if math.isinf(e) else e) for e in eas}

    fig, ax = plt.subplots(figsize=(7, 4.2))
    for k, n in enumerate(ns):
        x = np.array([xs[e] for e in eas]) * (1.06 if k else 1 / 1.06)
        good = [b[(n, e)][1] for e in eas]
        bad = [b[(n, e)][0] for e in eas]
        g = np.array([v if v is not None else np.nan for v in good])
        u = np.array([v if v is not None else np.nan for v in bad])
        mid = np.where(np.isnan(u), g, (g + u) / 2)
        err = np.vstack([mid - np.where(np.isnan(u), g, u), g - mid])
        line = ax.errorbar(x, mid, yerr=err, fmt="o-", capsize=4, label=f"n = {n}")
        allok = np.isnan(u) & ~np.isnan(g)  # stable at every tau of the grid: the boundary is below it
        if allok.any():
            ax.plot(x[allok], g[allok], "v", ms=10, color=line[0].get_color(), mfc="none")
    ax.set_xscale("log")
    ax.set_xticks([xs[e] for e in eas])
    ax.set_xticklabels([("inf" if math.isinf(e) else f"{e:.2g}") for e in eas], rotation=45, fontsize=8)
    ax.axvline(1e6, color="grey", ls=":", lw=1)
    ax.text(1e6, ax.get_ylim()[1] * 0.95, " the 4 mm tether", color="grey", fontsize=8, va="top")
    ax.set_xlabel("cable axial stiffness EA (N), c_a = 1e4 N s")
    ax.set_ylabel("winch time constant τ at the boundary (s)")
    ax.set_title(f"{title}tension limit-cycle boundary (tail p2p {level:g} N): stable above the bar;\n"
                 "open triangle: stable at every τ of the grid (the boundary is below it)", fontsize=9)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    p1 = os.path.join(figdir, f"{name}_boundary.png")
    fig.savefig(p1, dpi=110)
    plt.close(fig)

    taus = sorted({r["tau"] for r in rows})
    fig, axs = plt.subplots(1, len(ns), figsize=(5.2 * len(ns), 4.4), squeeze=False)
    idx = {(r["n"], r["ea"], r["tau"]): r for r in rows}
    for ax, n in zip(axs[0], ns):
        z = np.full((len(taus), len(eas)), np.nan)
        for i, t in enumerate(taus):
            for j, e in enumerate(eas):
                r = idx.get((n, e, t))
                if r is not None and r["ok"]:
                    z[i, j] = r["p2p"]
        im = ax.imshow(np.log10(np.maximum(z, 1e-3)), origin="lower", aspect="auto", cmap="viridis", vmin=-3, vmax=2.3)
        for i, t in enumerate(taus):
            for j, e in enumerate(eas):
                r = idx.get((n, e, t))
                if r is None:
                    continue
                s = "fail" if not r["ok"] else (f"{r['p2p']:.0f}" if r["p2p"] >= 1 else "")
                ax.text(j, i, s, ha="center", va="center", fontsize=6, color="w" if not stable(r, level) else "k")
        ax.set_xticks(range(len(eas)))
        ax.set_xticklabels([("inf" if math.isinf(e) else f"{e:.2g}") for e in eas], rotation=45, fontsize=7)
        ax.set_yticks(range(len(taus)))
        ax.set_yticklabels([f"{t:g}" for t in taus], fontsize=7)
        ax.set_xlabel("EA (N)")
        ax.set_ylabel("winch τ (s)")
        ax.set_title(f"{title}tension p2p, last 100 s (N), n = {n}", fontsize=9)
    fig.colorbar(im, ax=axs[0].tolist(), label="log10 p2p (N)")
    p2 = os.path.join(figdir, f"{name}_p2p.png")
    fig.savefig(p2, dpi=110)
    plt.close(fig)
    return p1, p2


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv", nargs="?", default=os.path.join(ROOT, "sim/studies/results/winch_elastic.csv"))
    ap.add_argument("--figdir", default=os.path.join(ROOT, "sim/studies/figures"))
    ap.add_argument("--level", type=float, default=10.0)
    ap.add_argument("--name", default="winch_elastic", help="the figures' file name prefix")
    ap.add_argument("--title", default="", help="a prefix to the figures' titles")
    a = ap.parse_args()
    rows = load(a.csv)
    print(table(rows, a.level))
    for p in plot(rows, a.level, a.figdir, a.name, a.title):
        print(f"wrote {os.path.relpath(p, ROOT)}")


if __name__ == "__main__":
    main()
