"""DIR/report.html and its PNG figures: heat maps over two grid axes (with the
boundary where a metric crosses a level), line plots over one axis,
histograms of a Monte Carlo study, the table of failed points."""

import html
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import results  # noqa: E402

LABELS = {
    "tension_p2p_tail_n": "tension peak-to-peak, tail (N)",
    "tension_std_tail_n": "tension std, tail (N)",
    "settle_time_s": "settle time (s)",
    "tension_max_n": "peak tension (N)",
    "tension_min_n": "least tension (N)",
    "scope_overshoot_m": "scope overshoot (m)",
    "tension_rms_error_n": "tension RMS error (N)",
    "scope_error_m": "final scope error (m)",
    "constraint_error_max_m": "peak constraint error (m)",
    "payout_rate_p2p_tail_mps": "payout rate peak-to-peak, tail (m/s)",
}
GRID_METRICS = ["tension_p2p_tail_n", "settle_time_s", "tension_max_n", "scope_overshoot_m"]
MC_METRICS = ["settle_time_s", "tension_max_n", "tension_min_n", "tension_rms_error_n", "scope_overshoot_m",
              "tension_p2p_tail_n"]


def _num(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and v is not None else math.nan


def _label(name):
    return LABELS.get(name, name)


def _fmt(v):
    if v is None:
        return "–"
    if isinstance(v, float):
        if math.isnan(v):
            return "–"
        return f"{v:.4g}"
    return str(v)


def _cells(rows, axis, values):
    return {json_key(v): i for i, v in enumerate(values)}


def json_key(v):
    # the table holds numeric inputs as float64, the spec may say 1 for 1.0
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return repr(float(v))
    return repr(v)


def heatmap(rows, spec, x, y, metric, path, level=None):
    ax_x = next(a for a in spec.axes if a.name == x)
    ax_y = next(a for a in spec.axes if a.name == y)
    xi, yi = _cells(rows, x, ax_x.values), _cells(rows, y, ax_y.values)
    z = np.full((len(ax_y.values), len(ax_x.values)), np.nan)
    failed = np.zeros_like(z, dtype=bool)
    verdict = {}
    acc = {}
    for r in rows:
        i, j = yi.get(json_key(r[y])), xi.get(json_key(r[x]))
        if i is None or j is None:
            continue
        if r["status"] != "ok":
            failed[i, j] = True
            continue
        acc.setdefault((i, j), []).append(_num(r.get(metric)))
        verdict[(i, j)] = r.get("verdict")
    for (i, j), vs in acc.items():
        z[i, j] = float(np.nanmedian(vs)) if not all(math.isnan(v) for v in vs) else math.nan
    fig, ax = plt.subplots(figsize=(6.4, 4.6), dpi=80)
    m = ax.pcolormesh(np.arange(len(ax_x.values) + 1) - 0.5, np.arange(len(ax_y.values) + 1) - 0.5,
                      np.ma.masked_invalid(z), cmap="viridis", shading="flat")
    fig.colorbar(m, ax=ax, label=_label(metric))
    for i in range(z.shape[0]):
        for j in range(z.shape[1]):
            if failed[i, j]:
                ax.text(j, i, "failed", ha="center", va="center", color="red", fontsize=7)
            elif not math.isnan(z[i, j]):
                ax.text(j, i, f"{z[i, j]:.3g}", ha="center", va="center", fontsize=7,
                        color="white" if z[i, j] < np.nanmean(z) else "black")
            elif (i, j) in verdict:  # ran, but has no such number (e.g. no settle time)
                ax.text(j, i, str(verdict[(i, j)]).replace("_", " "), ha="center", va="center", fontsize=7)
    title = _label(metric)
    if level is not None:
        # the boundary between cells: below it the metric is at or above
        # level somewhere, from it upwards it stays below level
        firsts = [_first_holding(z[:, j], level) for j in range(z.shape[1])]
        xs, ys = [], []
        for j, f in enumerate(firsts):
            yv = (z.shape[0] if f is None else f) - 0.5
            xs += [j - 0.5, j + 0.5]
            ys += [yv, yv]
        ax.plot(xs, ys, color="red", lw=2.5)
        title += f" (red: boundary at {level:g})"
    ax.set_xticks(range(len(ax_x.values)), [_fmt(v) for v in ax_x.values], fontsize=8)
    ax.set_yticks(range(len(ax_y.values)), [_fmt(v) for v in ax_y.values], fontsize=8)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return z, failed


def _first_holding(col, level):
    """Index of the least y from which col stays below level, None if the
    top cell does not."""
    first = None
    for i in range(len(col) - 1, -1, -1):
        if np.isfinite(col[i]) and col[i] < level:
            first = i
        else:
            break
    return first


def boundary_table(spec, x, y, z, level):
    """For each x: the least y from which the metric stays below level."""
    ax_x = next(a for a in spec.axes if a.name == x)
    ax_y = next(a for a in spec.axes if a.name == y)
    out = []
    for j, xv in enumerate(ax_x.values):
        first = _first_holding(z[:, j], level)
        below = ax_y.values[first - 1] if first not in (None, 0) else None
        out.append((xv, ax_y.values[first] if first is not None else None, below))
    return out


def line_plot(rows, spec, x, metric, path, group=None):
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=80)
    groups = [None]
    if group is not None:
        groups = next(a for a in spec.axes if a.name == group).values
    for g in groups:
        sel = [r for r in rows if r["status"] == "ok" and (g is None or json_key(r[group]) == json_key(g))]
        sel.sort(key=lambda r: _num(r[x]))
        xs = [_num(r[x]) for r in sel]
        ys = [_num(r.get(metric)) for r in sel]
        ax.plot(xs, ys, "o-", ms=4, label=None if g is None else f"{group} = {_fmt(g)}")
    ax.set_xlabel(x)
    ax.set_ylabel(_label(metric))
    ax.grid(alpha=0.3)
    if group is not None:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def histogram(rows, metric, path):
    vals = np.array([_num(r.get(metric)) for r in rows if r["status"] == "ok"])
    vals = vals[np.isfinite(vals)]
    fig, ax = plt.subplots(figsize=(5.2, 3.6), dpi=80)
    if len(vals):
        ax.hist(vals, bins=min(30, max(5, int(math.sqrt(len(vals))) + 1)), color="tab:blue", edgecolor="white")
        for q, ls in ((0.05, ":"), (0.5, "--"), (0.95, ":")):
            ax.axvline(np.quantile(vals, q), color="k", ls=ls, lw=1)
    ax.set_xlabel(_label(metric))
    ax.set_ylabel("points")
    ax.set_title(f"{len(vals)} points (lines: 5 %, median, 95 %)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def scatter(rows, x, metric, path):
    ok = [r for r in rows if r["status"] == "ok"]
    fig, ax = plt.subplots(figsize=(5.2, 3.6), dpi=80)
    ax.plot([_num(r[x]) for r in ok], [_num(r.get(metric)) for r in ok], "o", ms=3, alpha=0.7)
    bad = [r for r in rows if r["status"] != "ok"]
    if bad:
        ax.plot([_num(r[x]) for r in bad], [0] * len(bad), "rx", label="failed")
        ax.legend(fontsize=7)
    ax.set_xlabel(x)
    ax.set_ylabel(_label(metric))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _safe(name):
    return "".join(c if c.isalnum() else "_" for c in name)


def _table(headers, rows):
    h = "".join(f"<th>{html.escape(str(c))}</th>" for c in headers)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(_fmt(v))}</td>" for v in r) + "</tr>" for r in rows)
    return f"<table><tr>{h}</tr>{body}</table>"


def write(spec, out, schema, table=None):
    if table is None:
        table = results.read(out, schema)
    rows = table.to_pylist()
    fig_dir = out
    os.makedirs(fig_dir, exist_ok=True)
    names = [a.name for a in spec.axes]
    parts = [f"<h1>{html.escape(os.path.basename(spec.path))}</h1>"]
    if spec.description:
        parts.append(f"<p>{html.escape(spec.description)}</p>")
    ok = [r for r in rows if r["status"] == "ok"]
    verdicts = {}
    for r in rows:
        v = r["verdict"] if r["status"] == "ok" else "failed point"
        verdicts[v] = verdicts.get(v, 0) + 1
    parts.append(
        f"<p>{len(rows)} points in <code>results.parquet</code> ({len(ok)} ok, {len(rows) - len(ok)} failed); "
        f"base <code>{html.escape(spec.base_path)}</code>, transport {spec.transport}.</p>"
    )
    parts.append(_table(["verdict", "points"], sorted(verdicts.items())))
    figures = []
    metrics = spec.report.get("metrics") or (GRID_METRICS if spec.kind == "grid" else MC_METRICS)
    level = spec.report.get("boundary_level")
    bmetric = spec.report.get("boundary_metric")
    if rows and spec.kind == "grid":
        numeric = [a.name for a in spec.axes]
        if len(numeric) >= 2:
            x = spec.report.get("x", numeric[0])
            y = spec.report.get("y", next(n for n in numeric if n != x))
            if len(numeric) > 2:
                parts.append(f"<p>Heat maps over {x} × {y}: the median over the other axes.</p>")
            for m in metrics:
                f = f"heatmap_{_safe(m)}.png"
                z, _ = heatmap(rows, spec, x, y, m, os.path.join(fig_dir, f), level if m == bmetric else None)
                figures.append((f, f"{_label(m)} over {x} × {y}"))
                if m == bmetric and level is not None:
                    bt = boundary_table(spec, x, y, z, level)
                    parts.append(f"<h2>Boundary: {html.escape(_label(m))} &lt; {level:g}</h2>")
                    parts.append(_table([x, f"least {y} from which it holds", f"{y} below that (fails)"], bt))
            for m in metrics[:2]:
                f = f"line_{_safe(m)}_over_{_safe(y)}.png"
                line_plot(rows, spec, y, m, os.path.join(fig_dir, f), group=x)
                figures.append((f, f"{_label(m)} over {y}"))
        else:
            for m in metrics:
                f = f"line_{_safe(m)}.png"
                line_plot(rows, spec, numeric[0], m, os.path.join(fig_dir, f))
                figures.append((f, f"{_label(m)} over {numeric[0]}"))
    elif rows:
        for m in metrics:
            f = f"hist_{_safe(m)}.png"
            histogram(rows, m, os.path.join(fig_dir, f))
            figures.append((f, f"{_label(m)}: {len(ok)} samples"))
        for a in spec.axes:
            if a.numeric:
                f = f"scatter_{_safe(metrics[0])}_{_safe(a.name)}.png"
                scatter(rows, a.name, metrics[0], os.path.join(fig_dir, f))
                figures.append((f, f"{_label(metrics[0])} against {a.name}"))
        qs = []
        for m in metrics:
            v = np.array([_num(r.get(m)) for r in ok])
            v = v[np.isfinite(v)]
            if len(v):
                qs.append((m, len(v), *np.quantile(v, [0, 0.05, 0.5, 0.95, 1]).tolist()))
        parts.append("<h2>Quantiles</h2>")
        parts.append(_table(["metric", "points", "min", "5 %", "median", "95 %", "max"], qs))
    for f, cap in figures:
        parts.append(f'<figure><img src="{f}" alt="{html.escape(cap)}"><figcaption>{html.escape(cap)}</figcaption></figure>')
    bad = [r for r in rows if r["status"] != "ok"]
    parts.append(f"<h2>Failed points ({len(bad)})</h2>")
    if bad:
        parts.append(_table(["#", "point", *names, "error"], [[r["point_index"], r["point_id"], *[r[n] for n in names], r["error"]] for r in bad]))
    else:
        parts.append("<p>none</p>")
    cols = ["verdict", "settle_time_s", "tension_p2p_tail_n", "tension_max_n", "tension_rms_error_n", "scope_error_m",
            "wall_time_s"]
    parts.append("<h2>All points</h2>")
    parts.append(_table(["#", *names, *cols], [[r["point_index"], *[r[n] for n in names], *[r[c] for c in cols]] for r in rows]))
    style = ("body{font-family:sans-serif;max-width:1100px;margin:1em auto}table{border-collapse:collapse;font-size:12px}"
             "td,th{border:1px solid #ccc;padding:2px 6px}figure{display:inline-block;margin:6px}"
             "figcaption{font-size:12px}")
    doc = f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(os.path.basename(spec.path))}</title><style>{style}</style></head><body>{''.join(parts)}</body></html>"
    tmp = os.path.join(out, ".report.html.tmp")
    with open(tmp, "w") as fh:
        fh.write(doc)
    os.replace(tmp, os.path.join(out, "report.html"))
