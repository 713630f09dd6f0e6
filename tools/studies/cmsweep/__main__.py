"""tools/studies/sweep SPEC --out DIR [--workers N] [--scheduler ADDRESS] [--resume]"""

import argparse
import os
import shutil
import sys

from . import results, validate
from .spec import Spec, SpecError

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))

USAGE_EPILOG = """
Runs every point of the study SPEC (TOML, see sim/studies/README.md) with
cablesim, each in a fresh folder DIR/runs/<point id>/, on Dask distributed:
a LocalCluster of N single-threaded worker processes here, or the cluster
whose scheduler is at ADDRESS (its workers must see DIR and the cablesim
binary at the same paths, e.g. on a shared file system). Writes one row per
point to DIR/results.parquet (a Parquet dataset, a file per point, written as
each point finishes) and DIR/report.html with its PNG figures.

Exit status: 0 every point ran, 1 some points failed (their rows say why),
2 bad spec or command line, 130 interrupted (the finished points are kept:
--resume goes on).
"""


def main(argv=None):
    try:
        return _main(argv)
    except KeyboardInterrupt:
        # a Ctrl-C before the points run (the cluster starting) or after
        # (the report): nothing half-written, say so without a traceback
        print("\nsweep: interrupted (the finished points are kept; --resume goes on)", file=sys.stderr)
        return 130


def _unrecorded_aside(out):
    """After a stop: a point folder in DIR/runs/ whose row was not written (the
    point ended on its worker after the stop) is renamed as an attempt
    (<id>.run-stopped-*), so the folders named as points are exactly the rows
    on disk; --resume runs that point again in a fresh folder."""
    done = results.done_ids(out)
    runs = os.path.join(out, "runs")
    for name in sorted(os.listdir(runs)) if os.path.isdir(runs) else []:
        if ".run-" not in name and name not in done and os.path.isdir(os.path.join(runs, name)):
            os.rename(os.path.join(runs, name), os.path.join(runs, f"{name}.run-stopped-{os.urandom(4).hex()}"))


def _main(argv=None):
    ap = argparse.ArgumentParser(
        prog="tools/studies/sweep",
        description="Design studies of cablesim: parameter grids and Monte Carlo on Dask.",
        epilog=USAGE_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("spec", metavar="SPEC", help="the study (TOML)")
    ap.add_argument("--out", required=True, metavar="DIR", help="output folder")
    ap.add_argument("--workers", type=int, default=2, metavar="N", help="local worker processes (default 2)")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="submit to this Dask scheduler, e.g. tcp://host:8786")
    ap.add_argument("--resume", action="store_true", help="keep the points DIR already holds, run the rest")
    ap.add_argument("--cablesim", default=os.path.join(ROOT, "build", "bin", "cablesim"), help=argparse.SUPPRESS)
    ap.add_argument("--report-only", action="store_true", help="only write DIR/report.html from DIR's table")
    a = ap.parse_args(argv)
    if a.workers < 1:
        ap.error("--workers must be at least 1")

    try:
        spec = Spec(a.spec)
        points = spec.points()
    except SpecError as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2
    schema = results.schema_for(spec)
    out = os.path.abspath(a.out)
    from . import report  # matplotlib: only when there is a report to write

    if a.report_only:
        report.write(spec, out, schema)
        print(f"sweep: report {os.path.join(out, 'report.html')}")
        return 0

    cablesim = os.path.abspath(a.cablesim)
    if not os.access(cablesim, os.X_OK):
        print(f"sweep: {cablesim} is not built (run make)", file=sys.stderr)
        return 2
    lockstep = os.path.join(ROOT, "tools", "run", "lockstep_lcm.sh")

    done = results.done_ids(out) if os.path.isdir(out) else set()
    ids = {p.id for p in points}
    if done and not a.resume:
        print(f"sweep: {out} already holds {len(done)} points of a study: --resume to go on with it, "
              "or choose another --out", file=sys.stderr)
        return 2
    stray = done - ids
    if stray:
        print(f"sweep: {out} holds {len(stray)} points that are not in {a.spec} (another study?): "
              "choose another --out", file=sys.stderr)
        return 2

    try:
        validate.check(spec, points, cablesim, workers=a.workers)
    except SpecError as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2

    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    shutil.copyfile(a.spec, os.path.join(out, "spec.toml"))
    tasks = []
    for p in points:
        if p.id in done:
            continue
        text, _ = spec.scenario_text(p)
        tasks.append(
            dict(
                point_id=p.id,
                point_index=p.index,
                inputs=p.inputs,
                scenario_text=text,
                out_dir=os.path.join(out, "runs"),
                cablesim=cablesim,
                lockstep=lockstep,
                transport=spec.transport,
                timeout_s=spec.timeout_s,
                tail_s=spec.tail_s,
            )
        )
    kind = f"{len(points)} points" + (f" ({len(done)} done before)" if done else "")
    print(f"sweep: {spec.path}: {spec.kind} of {kind}, transport {spec.transport}, base {spec.base_path}")

    from . import runner  # Dask is imported only when a study runs

    interrupted = False
    n_ok = n_failed = 0
    if tasks:
        client, cluster = runner.open_client(a.scheduler, a.workers)
        try:
            where = a.scheduler or f"LocalCluster of {a.workers} worker{'s' if a.workers > 1 else ''}"
            print(f"sweep: {where}; dashboard {client.dashboard_link}", flush=True)
            n_ok, n_failed, interrupted = runner.run(spec, points, tasks, out, schema, client)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    if interrupted:
        _unrecorded_aside(out)
    table = results.read(out, schema)
    report.write(spec, out, schema, table)
    failed = sum(1 for s in table.column("status").to_pylist() if s != "ok")
    print(
        f"sweep: {table.num_rows} of {len(points)} points in {results.results_dir(out)} "
        f"({table.num_rows - failed} ok, {failed} failed); report {os.path.join(out, 'report.html')}"
    )
    if interrupted:
        left = len(points) - table.num_rows
        print(
            f"sweep: interrupted: {table.num_rows} of {len(points)} points kept (a file each in "
            f"{results.results_dir(out)}); the other {left} run with:\n"
            f"  tools/studies/sweep {a.spec} --out {a.out} --resume",
            file=sys.stderr,
        )
        return 130
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
