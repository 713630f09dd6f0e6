"""One point of a study, on a worker: cablesim in a fresh folder, its
summary.json and the metrics of its timeseries.csv, returned as one row.

This module is sent to the workers by value (cloudpickle), so a Dask worker
needs only Python with numpy, and the cablesim binary at the path given."""

import ctypes
import json
import os
import shutil
import signal
import socket
import subprocess
import time
import uuid

import numpy as np

# The members of summary.json a row carries (sim/app/summary.c); their absence
# is a failed point, never a guess.
SUMMARY_KEYS = {
    "verdict": "string",
    "settled": "bool",
    "exit_status": "int64",
    "settle_time_s": "float64",
    "scope_overshoot_m": "float64",
    "final_scope_m": "float64",
    "scope_goal_m": "float64",
    "scope_error_m": "float64",
    "final_tension_n": "float64",
    "tension_goal_n": "float64",
    "tension_min_n": "float64",
    "tension_max_n": "float64",
    "tension_rms_error_n": "float64",
    "constraint_error_max_m": "float64",
    "lambda_iterations": "int64",
    "lambda_failures": "int64",
    "sim_time_s": "float64",
    "wall_time_s": "float64",
}
# Computed here from timeseries.csv over the tail window (the last tail_s of
# the run): the size of a limit cycle, which no end-of-run number shows.
METRIC_KEYS = {
    "tail_window_s": "float64",
    "tension_p2p_tail_n": "float64",
    "tension_std_tail_n": "float64",
    "tension_mean_tail_n": "float64",
    "payout_rate_p2p_tail_mps": "float64",
    "scope_p2p_tail_m": "float64",
    "tension_max_ts_n": "float64",
    "tension_min_ts_n": "float64",
}
ROW_KEYS = {
    "point_id": "string",
    "point_index": "int64",
    "status": "string",  # "ok" or "failed"
    "error": "string",
    "events_json": "string",
    "summary_json": "string",  # the whole summary.json, for the members not in columns
    "host": "string",
    "worker_pid": "int64",
    "run_dir": "string",
    "process_wall_s": "float64",  # cablesim (and its peer) from start to exit
    "point_wall_s": "float64",  # the whole point on the worker: folder, run, collection
    "finished_unix_s": "float64",
}

_PR_SET_PDEATHSIG = 1


def _die_with_parent():
    """The run stops when its worker dies (a killed worker's point is rerun
    elsewhere; its orphan must not go on writing)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except OSError:
        pass


def tail_metrics(csv_path, tail_s):
    with open(csv_path) as f:
        header = f.readline().strip().split(",")
    names = ["t_s", "tension_n", "payout_rate_mps", "scope_m"]
    missing = [n for n in names if n not in header]
    if missing:
        raise ValueError(f"no column {', '.join(missing)}")
    # only the columns needed: a third of the time of reading them all
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2, usecols=[header.index(n) for n in names])
    col = {n: data[:, i] for i, n in enumerate(names)}
    t = col["t_s"]
    if len(t) == 0:
        raise ValueError("timeseries.csv has no rows")
    span = t[-1] - t[0]
    window = tail_s if tail_s is not None else span / 4
    window = min(window, span)
    sel = t >= t[-1] - window
    tension = col["tension_n"][sel]
    return {
        "tail_window_s": float(window),
        "tension_p2p_tail_n": float(np.ptp(tension)),
        "tension_std_tail_n": float(np.std(tension)),
        "tension_mean_tail_n": float(np.mean(tension)),
        "payout_rate_p2p_tail_mps": float(np.ptp(col["payout_rate_mps"][sel])),
        "scope_p2p_tail_m": float(np.ptp(col["scope_m"][sel])),
        "tension_max_ts_n": float(np.max(col["tension_n"])),
        "tension_min_ts_n": float(np.min(col["tension_n"])),
    }


def _last_lines(text, n=3):
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return " | ".join(lines[-n:])


def run_point(task):
    """task: point_id, point_index, inputs, scenario_text, out_dir, cablesim,
    lockstep (script for the lcm transport), transport, timeout_s, tail_s."""
    t0 = time.perf_counter()
    row = {k: None for k in list(SUMMARY_KEYS) + list(METRIC_KEYS) + list(ROW_KEYS)}
    row.update(task["inputs"])
    row.update(
        point_id=task["point_id"],
        point_index=task["point_index"],
        host=socket.gethostname(),
        worker_pid=os.getpid(),
        status="failed",
    )
    final = os.path.join(task["out_dir"], task["point_id"])
    # a fresh folder per attempt: a rerun after a lost worker never mixes files
    work = f"{final}.run-{uuid.uuid4().hex[:8]}"
    try:
        os.makedirs(work)
        with open(os.path.join(work, "attempt.json"), "w") as f:
            json.dump({"host": row["host"], "worker_pid": row["worker_pid"]}, f)
        scen = os.path.join(work, "scenario.ini")
        with open(scen, "w") as f:
            f.write(task["scenario_text"])
        run_dir = os.path.join(work, "run")  # cablesim's own folder: it must be new
        env = dict(os.environ)
        if task["transport"] == "lcm":
            # each point in a network namespace of its own, even when the
            # sweep itself already runs inside one
            env.pop("CABLEMGR_IN_NETNS", None)
            env["BIN"] = os.path.dirname(task["cablesim"])
            env["NODE_LOG"] = os.path.join(work, "node.log")
            cmd = [task["lockstep"], scen, run_dir, "--quiet"]
        else:
            cmd = [task["cablesim"], "run", scen, "--out", run_dir, "--quiet"]
        t_run = time.perf_counter()
        # its own process group: a timeout stops the whole run (over LCM a
        # script, the node and cablesim), not only the first process
        p = subprocess.Popen(
            cmd,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
            start_new_session=True,
            preexec_fn=_die_with_parent,
        )
        try:
            _, err_text = p.communicate(timeout=task["timeout_s"])
            rc = p.returncode
        except subprocess.TimeoutExpired:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            _, tail = p.communicate()
            rc, err_text = None, f"timed out after {task['timeout_s']:g} s; {_last_lines(tail or '')}"
        row["process_wall_s"] = time.perf_counter() - t_run
        if os.path.exists(final):
            shutil.rmtree(final)
        os.rename(work, final)
        work = final
        run_dir = os.path.join(final, "run")
        row["run_dir"] = run_dir
        summary_path = os.path.join(run_dir, "summary.json")
        summary = None
        problems = []
        if rc is None:
            problems.append(err_text.strip())
        elif rc != 0:
            problems.append(f"cablesim exit {rc}: {_last_lines(err_text)}")
        try:
            with open(summary_path) as f:
                summary = json.load(f)
            if not isinstance(summary, dict):
                raise ValueError("not a JSON object")
        except FileNotFoundError:
            problems.append(f"no summary.json in {run_dir}")
            summary = None
        except (OSError, ValueError) as e:
            problems.append(f"summary.json unreadable: {e}")
            summary = None
        if summary is not None:
            missing = [k for k in SUMMARY_KEYS if k not in summary]
            if missing:
                problems.append(f"summary.json lacks {', '.join(missing)}")
            for k in SUMMARY_KEYS:
                if k in summary:
                    row[k] = summary[k]
            row["events_json"] = json.dumps(summary.get("events", []))
            row["summary_json"] = json.dumps(summary)
            if summary.get("error") and rc == 0:
                problems.append(str(summary["error"]))
        ts = os.path.join(run_dir, "timeseries.csv")
        if os.path.exists(ts) and os.path.getsize(ts) > 0:
            try:
                row.update(tail_metrics(ts, task["tail_s"]))
            except (ValueError, KeyError, IndexError) as e:
                problems.append(f"timeseries.csv: {e}")
        if not problems:
            row["status"] = "ok"
        else:
            row["error"] = "; ".join(problems)
    except OSError as e:
        row["error"] = f"{e.filename or work}: {e.strerror}"
    row["point_wall_s"] = time.perf_counter() - t0
    row["finished_unix_s"] = time.time()
    return row
