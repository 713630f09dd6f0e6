"""make bench-sweep: the same 16-point study on a 1-worker and a 2-worker
LocalCluster in one run, through tools/studies/sweep's own code path (spec, Dask,
a Parquet file per point). Prints the speed-up and the overhead per point:
the serial study's wall time per point less the mean wall time of the
cablesim process itself (scheduling, the point's folder, collecting the
summary and timeseries, writing the row)."""

import os
import shutil
import statistics
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "studies"))

from cmsweep import results, runner  # noqa: E402
from cmsweep.spec import Spec  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SPEC = f"""
description = "bench: 16 station-keeping points, n = 20"
base = "{ROOT}/sim/scenarios/stationkeep.ini"
[set]
"run.n" = 20
"run.snapshot_interval_s" = 600
[grid]
"run.duration_s" = [580, 590, 600, 610]
"winch.time_constant_s" = [4, 4.5, 5, 5.5]
"""


def one(spec, points, workers, tmp):
    out = os.path.join(tmp, f"w{workers}")
    os.makedirs(tmp, exist_ok=True)
    os.makedirs(os.path.join(out, "runs"))
    schema = results.schema_for(spec)
    cablesim = os.path.join(ROOT, "build", "bin", "cablesim")
    tasks = [dict(point_id=p.id, point_index=p.index, inputs=p.inputs, scenario_text=spec.scenario_text(p)[0],
                  out_dir=os.path.join(out, "runs"), cablesim=cablesim, lockstep="", transport="inproc",
                  timeout_s=600, tail_s=None) for p in points]
    t0 = time.perf_counter()
    client, cluster = runner.open_client(None, workers)
    t_up = time.perf_counter() - t0
    try:
        client.wait_for_workers(workers)
        t0 = time.perf_counter()
        done, failed, _ = runner.run(spec, points, tasks, out, schema, client, progress_stream=open(os.devnull, "w"))
        wall = time.perf_counter() - t0
    finally:
        client.close()
        cluster.close()
    rows = results.read(out, schema).to_pylist()
    if failed or len(rows) != len(points):
        sys.exit(f"bench-sweep: {failed} failed points, {len(rows)} rows of {len(points)}")
    return wall, t_up, rows


def main():
    tmp = tempfile.mkdtemp(prefix="bench-sweep-")
    try:
        path = os.path.join(tmp, "bench.toml")
        with open(path, "w") as f:
            f.write(SPEC)
        spec = Spec(path)
        points = spec.points()
        # 2, 1, 2 workers: the serial run is compared with the mean of the two
        # parallel ones around it, so a drift of the machine's load cancels
        w2a, up2, _ = one(spec, points, 2, os.path.join(tmp, "a"))
        w1, up1, rows1 = one(spec, points, 1, os.path.join(tmp, "b"))
        w2b, _, _ = one(spec, points, 2, os.path.join(tmp, "c"))
        w2 = (w2a + w2b) / 2
        proc1 = [r["process_wall_s"] for r in rows1]
        run1 = [r["wall_time_s"] for r in rows1]
        worker_side = [r["point_wall_s"] - r["process_wall_s"] for r in rows1]
        overhead = w1 / len(points) - statistics.mean(proc1)
        speedup = w1 / w2
        print(f"bench-sweep: {len(points)} points (stationkeep, n = 20, ~600 s simulated each)")
        print(f"  1 worker : {w1:7.2f} s  (cluster start {up1:.2f} s, not counted)")
        print(f"  2 workers: {w2:7.2f} s  (mean of {w2a:.2f} s before and {w2b:.2f} s after the 1-worker run; "
              f"cluster start {up2:.2f} s, not counted)")
        print(f"  speed-up 2 vs 1 worker: {speedup:.2f}x (goal >= 1.8x; the machine is shared)")
        print(f"  per point, 1 worker: cablesim process {statistics.mean(proc1) * 1e3:.0f} ms "
              f"(its own wall time in summary.json {statistics.mean(run1) * 1e3:.0f} ms)")
        print(f"  overhead per point (scheduling, folder, collection, Parquet row): {overhead * 1e3:.1f} ms "
              f"(goal <= 50 ms); of it on the worker: {statistics.mean(worker_side) * 1e3:.1f} ms")
        ok = speedup >= 1.8 and overhead <= 0.050
        print(f"bench-sweep: {'goals met' if ok else 'goal NOT met'}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
