"""tools/studies/sweep: design studies on Dask with the real cablesim. Tiny scenarios
(n = 5..10 rods, tens to a few hundred simulated seconds) keep each point
well under a second or two."""
import glob
import json
import os
import re
import signal
import subprocess
import threading
import time

import pyarrow.parquet as pq
import pytest

from conftest import CABLESIM, ROOT, SCENARIOS, need_programs

from cmsweep import results, runner
from cmsweep.__main__ import main as sweep_main
from cmsweep.scenario import apply_overrides
from cmsweep.spec import Spec

SWEEP = ROOT / "tools" / "studies" / "sweep"


def write_spec(tmp_path, body, name="study.toml"):
    p = tmp_path / name
    p.write_text(body)
    return p


def sweep(*args, check=None):
    p = subprocess.run([str(SWEEP), *map(str, args)], capture_output=True, text=True, timeout=300)
    if check is not None:
        assert p.returncode == check, p.stdout + p.stderr
    return p


@pytest.fixture(scope="module")
def scheduler():
    """One 2-worker LocalCluster for the studies of this module (starting one
    costs seconds); tools/studies/sweep reaches it with --scheduler."""
    from distributed import LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           memory_limit=0)
    yield cluster.scheduler_address
    cluster.close()


def run_main(*args):
    return sweep_main([str(a) for a in args])


def table(out):
    return pq.read_table(str(out / "results.parquet")).sort_by("point_index").to_pylist()


# ---- the scenario text ---------------------------------------------------------
BASE = """; a comment
[run]
n = 50
duration_s = 900   ; 15 min

[current]
point = 0 0.1 0 0
point = 100 0.2 0 0

[controller]
"""


def test_overrides_replace_append_and_add_sections():
    text, where = apply_overrides(
        BASE,
        [("run", "duration_s", [30]), ("run", "dt_s", [0.02]), ("current", "point", ["0 0.3 0 0"]),
         ("controller", "kt_mps_per_n", [0.01]), ("winch", "time_constant_s", [2.5])],
    )
    lines = text.splitlines()
    assert lines[0] == "; a comment" and "duration_s = 30" in lines and "n = 50" in lines
    assert "duration_s = 900" not in text
    # a repeated key is replaced whole, by one line
    assert [ln for ln in lines if ln.startswith("point")] == ["point = 0 0.3 0 0"]
    # an absent key goes at the end of its section, an absent section at the end
    assert lines.index("dt_s = 0.02") < lines.index("[current]")
    assert lines.index("kt_mps_per_n = 0.01") > lines.index("[controller]")
    assert lines[-2:] == ["[winch]", "time_constant_s = 2.5"]
    for (sec, key), nums in where.items():
        for n in nums:
            assert lines[n - 1].startswith(key + " = ")


def test_point_file_is_what_cablesim_runs(tmp_path):
    """The override is in effect in the run (its simulated time and rods)."""
    need_programs()
    spec = write_spec(tmp_path, f'base = "{SCENARIOS}/stationkeep.ini"\n[set]\n"run.n" = 5\n"run.transient_s" = 1\n'
                      '[grid]\n"run.duration_s" = [3, 4.5]\n')
    p = sweep(spec, "--out", tmp_path / "o", "--workers", "1", check=0)  # the command itself, its own cluster
    assert "dashboard http" in p.stdout
    rows = table(tmp_path / "o")
    assert [r["sim_time_s"] for r in rows] == pytest.approx([3.0, 4.5], abs=1e-9)
    for r in rows:
        n_nodes = len({ln.split(",")[1] for ln in open(os.path.join(r["run_dir"], "shapes.csv")).readlines()[1:]})
        assert n_nodes == 6  # n = 5 rods have 6 nodes
        assert r["status"] == "ok" and r["verdict"] and r["error"] is None


# ---- bad specs: one clear error naming the spec's line -------------------------------
GOOD_HEAD = f'base = "{SCENARIOS}/stationkeep.ini"\n'
BAD = [
    ("unknown scenario key", GOOD_HEAD + '[grid]\n"winch.time_constnt_s" = [1, 2]\n', 3, "unknown key"),
    ("unknown section", GOOD_HEAD + '[set]\n"run.n" = 5\n[grid]\n"wnch.time_constant_s" = [1]\n', 5,
     "unknown section"),
    ("value out of range", GOOD_HEAD + '[grid]\n"winch.time_constant_s" = [1, 500]\n', 3, "out of range"),
    ("bad controller value", GOOD_HEAD + '[grid]\n"controller.kt_mps_per_n" = [0.001, 7]\n', 3, "kt_mps_per_n"),
    ("empty axis", GOOD_HEAD + '[grid]\n"run.n" = [5]\n"winch.time_constant_s" = []\n', 4, "empty axis"),
    ("bad distribution", GOOD_HEAD + '[montecarlo]\nsamples = 4\nseed = 1\n"uuv.mass_kg" = {dist = "gauss", mean = 1}\n',
     5, "not one of"),
    ("normal without sd", GOOD_HEAD + '[montecarlo]\nsamples = 4\n\n"uuv.mass_kg" = {dist = "normal", mean = 300}\n',
     5, "needs 'sd'"),
    ("uniform backwards", GOOD_HEAD + '[montecarlo]\nsamples = 4\n"cable.normal_drag_coeff" = {dist = "uniform", low = 2, high = 1}\n',
     4, "less than high"),
    ("unknown spec key", GOOD_HEAD + 'workers = 3\n[grid]\n"run.n" = [5]\n', 2, "unknown key"),
    ("template of no axis", GOOD_HEAD + '[set]\n"commands.at" = "0 mode=auto scope_goal_m={goal}"\n[grid]\n"run.n" = [5]\n',
     3, "'{goal}' is not an axis"),
    ("rule across keys", GOOD_HEAD + '[set]\n"controller.scope_min_m" = 600\n[grid]\n"run.n" = [5]\n', 3,
     "goal table scope value outside"),
    ("TOML syntax", GOOD_HEAD + '[grid]\n"run.n" = [5,\n\n', 4, "TOML syntax"),
]


@pytest.mark.parametrize("name,body,line,words", BAD, ids=[b[0] for b in BAD])
def test_bad_spec_one_error_naming_the_line(tmp_path, capsys, name, body, line, words):
    need_programs()
    spec = write_spec(tmp_path, body)
    assert sweep_main([str(spec), "--out", str(tmp_path / "o")]) == 2
    stderr = capsys.readouterr().err
    err = [ln for ln in stderr.splitlines() if ln.strip()]
    assert len(err) == 1, stderr
    assert err[0].startswith(f"sweep: {spec}:{line}: "), err[0]
    assert words in err[0], err[0]
    assert not (tmp_path / "o" / "results.parquet").exists()


def test_montecarlo_draws_are_seeded_and_bounded(tmp_path):
    spec = write_spec(tmp_path, GOOD_HEAD + '[montecarlo]\nsamples = 200\nseed = 7\n'
                      '"uuv.mass_kg" = {dist = "normal", mean = 300, sd = 40, low = 250, high = 320}\n'
                      '"cable.normal_drag_coeff" = {dist = "uniform", low = 1.0, high = 1.5}\n')
    a, b = Spec(str(spec)).points(), Spec(str(spec)).points()
    assert [p.inputs for p in a] == [p.inputs for p in b]
    masses = [p.inputs["uuv.mass_kg"] for p in a]
    assert min(masses) >= 250 and max(masses) <= 320 and len(set(masses)) == 200
    drags = [p.inputs["cable.normal_drag_coeff"] for p in a]
    assert 1.0 <= min(drags) and max(drags) <= 1.5
    assert len({p.id for p in a}) == 200


# ---- a worker killed mid-study: every point exactly once ----------------------------------
def test_killed_worker_every_point_once(tmp_path):
    need_programs()
    from distributed import Client, LocalCluster

    # stationkeep starts straight: no steady-state solve; a fraction of a second per point
    spec_path = write_spec(tmp_path, GOOD_HEAD + '[set]\n"run.n" = 10\n"run.snapshot_interval_s" = 600\n'
                           '[grid]\n"run.duration_s" = [300, 350, 400, 450]\n')
    spec = Spec(str(spec_path))
    points = spec.points()
    out = tmp_path / "o"
    (out / "runs").mkdir(parents=True)
    schema = results.schema_for(spec)
    tasks = [dict(point_id=p.id, point_index=p.index, inputs=p.inputs, scenario_text=spec.scenario_text(p)[0],
                  out_dir=str(out / "runs"), cablesim=str(CABLESIM), lockstep="", transport="inproc",
                  timeout_s=120, tail_s=None) for p in points]
    killed = []
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           memory_limit=0)
    client = Client(cluster)
    try:
        def killer(futures):
            def go():
                # the first point under way: its worker wrote attempt.json into the point's new folder
                deadline = time.monotonic() + 60
                while time.monotonic() < deadline:
                    for f in glob.glob(str(out / "runs" / "*.run-*" / "attempt.json")):
                        try:
                            pid = json.load(open(f))["worker_pid"]
                        except (OSError, ValueError):
                            continue
                        os.kill(pid, signal.SIGKILL)
                        killed.append(pid)
                        return
                    time.sleep(0.01)
            threading.Thread(target=go, daemon=True).start()

        done, failed, interrupted = runner.run(spec, points, tasks, str(out), schema, client,
                                               progress_stream=open(os.devnull, "w"), on_submitted=killer)
    finally:
        client.close()
        cluster.close()
    assert killed, "no worker was killed: the test did not exercise a loss"
    rows = table(out)
    assert sorted(r["point_id"] for r in rows) == sorted(p.id for p in points)  # each exactly once
    assert (done, failed, interrupted) == (4, 0, False)
    assert all(r["status"] == "ok" for r in rows), [r["error"] for r in rows]
    assert [r["sim_time_s"] for r in rows] == pytest.approx([300, 350, 400, 450], abs=1e-6)
    # the killed worker's attempt left its folder; its point was run again to the end elsewhere
    assert glob.glob(str(out / "runs" / "*.run-*"))
    assert killed[0] not in {r["worker_pid"] for r in rows}


# ---- --resume, failed points as rows, the report --------------------------------------
def test_resume_skips_done_points(tmp_path, capsys, scheduler):
    need_programs()
    spec = write_spec(tmp_path, GOOD_HEAD + '[set]\n"run.n" = 5\n"run.transient_s" = 1\n[grid]\n"run.duration_s" = [5, 6, 7]\n')
    out = tmp_path / "o"
    assert run_main(spec, "--out", out, "--scheduler", scheduler) == 0
    first = {r["point_id"]: r["finished_unix_s"] for r in table(out)}
    capsys.readouterr()
    assert run_main(spec, "--out", out, "--scheduler", scheduler) == 2  # not without --resume
    assert "--resume" in capsys.readouterr().err
    gone = sorted(first)[1]
    os.remove(out / "results.parquet" / f"part-{gone}.parquet")
    assert run_main(spec, "--out", out, "--scheduler", scheduler, "--resume") == 0
    assert "(2 done before)" in capsys.readouterr().out
    second = {r["point_id"]: r["finished_unix_s"] for r in table(out)}
    assert set(second) == set(first)
    for pid in first:
        if pid == gone:
            assert second[pid] > first[pid]
        else:
            assert second[pid] == first[pid]  # not run again
    # nothing left to do: no cluster is reached, the table stays
    assert run_main(spec, "--out", out, "--scheduler", "tcp://127.0.0.1:9", "--resume") == 0
    assert "dashboard" not in capsys.readouterr().out and len(table(out)) == 3


def test_failed_point_is_a_row_and_in_the_report(tmp_path, scheduler):
    need_programs()
    # the 2 s point (milliseconds of work) has 3 s, on a busy machine too;
    # the 50000 s one needs 200 s of CPU here, out of reach of the limit
    spec = write_spec(tmp_path, GOOD_HEAD + 'timeout_s = 3\n[set]\n"run.n" = 10\n"run.transient_s" = 1\n'
                      '[grid]\n"run.duration_s" = [2, 50000]\n')
    out = tmp_path / "o"
    assert run_main(spec, "--out", out, "--scheduler", scheduler) == 1
    rows = table(out)
    assert [r["status"] for r in rows] == ["ok", "failed"]
    assert "timed out after 3 s" in rows[1]["error"]
    html = (out / "report.html").read_text()
    assert "Failed points (1)" in html and "timed out after 3 s" in html
    for f in glob.glob(str(out / "*.png")):
        assert open(f, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
    assert glob.glob(str(out / "line_*.png"))


def test_missing_summary_json_is_a_failed_point(tmp_path, scheduler):
    """A binary that runs but writes no summary.json gives a failed row that
    says so, never numbers from elsewhere."""
    need_programs()
    fake = tmp_path / "cablesim"
    fake.write_text(f'#!/bin/sh\n"{CABLESIM}" "$@" && rm -f "$4/summary.json"\n')
    fake.chmod(0o755)
    spec = write_spec(tmp_path, GOOD_HEAD + '[set]\n"run.n" = 5\n"run.transient_s" = 1\n[grid]\n"run.duration_s" = [3]\n')
    out = tmp_path / "o"
    assert run_main(spec, "--out", out, "--scheduler", scheduler, "--cablesim", fake) == 1
    (row,) = table(out)
    assert row["status"] == "failed" and "no summary.json" in row["error"]
    assert row["verdict"] is None and row["settle_time_s"] is None


def test_lcm_transport_matches_inproc(tmp_path, scheduler):
    """Over LCM each point is two processes in a namespace of its own; the run
    is the in-process one, byte for byte."""
    need_programs()
    rows = {}
    for tr in ("inproc", "lcm"):
        spec = write_spec(tmp_path, GOOD_HEAD + f'transport = "{tr}"\n[set]\n"run.n" = 5\n"run.transient_s" = 1\n'
                          '[grid]\n"run.duration_s" = [20, 30]\n', name=f"{tr}.toml")
        assert run_main(spec, "--out", tmp_path / tr, "--scheduler", scheduler) == 0
        rows[tr] = table(tmp_path / tr)
    for a, b in zip(rows["inproc"], rows["lcm"]):
        assert a["point_id"] == b["point_id"] and b["status"] == "ok"
        ta = open(os.path.join(a["run_dir"], "timeseries.csv")).read()
        tb = open(os.path.join(b["run_dir"], "timeseries.csv")).read()
        assert ta == tb
        assert os.path.exists(os.path.join(os.path.dirname(b["run_dir"]), "node.log"))


def test_boundary_is_where_the_metric_stays_below_the_level():
    """The report's boundary: for each x, the least y from which every larger
    y holds (a cell that cycles above a holding one moves the boundary up)."""
    import numpy as np
    from cmsweep import report

    class A:
        def __init__(self, name, values):
            self.name, self.values = name, values

    class S:
        axes = [A("k", [1, 2, 3]), A("tau", [0.5, 1, 2, 3])]

    nan = float("nan")
    z = np.array([[100, 100, 100],   # tau 0.5
                  [1, 100, 100],     # tau 1
                  [1, 100, 100],     # tau 2: k = 2 still cycles
                  [1, 1, nan]])      # tau 3: k = 3 has no number (failed)
    assert report.boundary_table(S, "k", "tau", z, 10) == [(1, 1, 0.5), (2, 3, 2), (3, None, None)]


def test_cluster_started_elsewhere_gets_the_point_code(tmp_path, capsys):
    """`dask scheduler` and `dask worker` from the venv, without this project's
    tools/ on their path: tools/studies/sweep sends what a point needs."""
    need_programs()
    dask = ROOT / ".venv" / "bin" / "dask"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    port = 18000 + os.getpid() % 1000
    procs = [subprocess.Popen([str(dask), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--dashboard-address", "127.0.0.1:0"], cwd="/", env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        procs.append(subprocess.Popen([str(dask), "worker", f"tcp://127.0.0.1:{port}", "--nthreads", "1",
                                       "--nworkers", "1"], cwd="/", env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        from distributed import Client

        with Client(f"tcp://127.0.0.1:{port}", timeout="60s") as c:
            c.wait_for_workers(1, timeout=60)
            assert c.run(lambda: __import__("importlib").util.find_spec("cmsweep") is None)
        spec = write_spec(tmp_path, GOOD_HEAD + '[set]\n"run.n" = 5\n"run.transient_s" = 1\n[grid]\n"run.duration_s" = [4]\n')
        assert run_main(spec, "--out", tmp_path / "o", "--scheduler", f"tcp://127.0.0.1:{port}") == 0, \
            capsys.readouterr()
        (row,) = table(tmp_path / "o")
        assert row["status"] == "ok" and row["sim_time_s"] == pytest.approx(4.0)
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(timeout=30)


# ---- Ctrl-C ----------------------------------------------------------------------------
def test_sigint_stops_cleanly_with_a_count_that_matches_the_files(tmp_path):
    """A real SIGINT to the sweep's whole process group (what Ctrl-C at a
    terminal sends, the workers included) once the first point is written: no
    traceback, exit 130, the count said is the rows on disk and the folders
    named as points, and the hint's command finishes the study."""
    need_programs()
    spec = write_spec(tmp_path, f'base = "{SCENARIOS}/deploy.ini"\n[set]\n"run.n" = 50\n'
                      '[grid]\n"run.duration_s" = [300, 310, 320, 330, 340, 350, 360, 370]\n')
    out = tmp_path / "o"
    p = subprocess.Popen([str(SWEEP), str(spec), "--out", str(out), "--workers", "2"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    parts = out / "results.parquet"
    deadline = time.monotonic() + 240
    while not glob.glob(str(parts / "part-*.parquet")) and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 130, stdout + stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    m = re.search(r"interrupted: (\d+) of 8 points kept", stderr)
    assert m, stderr
    kept = int(m.group(1))
    files = glob.glob(str(parts / "part-*.parquet"))
    points = [d for d in os.listdir(out / "runs") if ".run-" not in d]
    assert 1 <= kept < 8 and len(files) == kept and len(points) == kept, (kept, files, points)
    assert f"{kept} of 8 points in" in stdout
    hint = re.search(r"(?m)^  (tools/studies/sweep .* --resume)$", stderr).group(1)
    assert hint == f"tools/studies/sweep {spec} --out {out} --resume"
    r = subprocess.run([str(SWEEP), str(spec), "--out", str(out), "--resume"], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert f"({kept} done before)" in r.stdout and len(table(out)) == 8
