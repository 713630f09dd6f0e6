"""cablesim's verdict and output folder under faults (issues 10 and 11): a goal
outside the controller's window is never "settled", the exit status and
summary.json say what the controller did, an output folder is fresh or
replaced on request, a full or read-only disk stops the run with the path and
errno text and leaves whole rows, and a directory is not a scenario for
either program."""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import CABLESIM, NODE, ROOT, SCENARIOS, TIMESERIES_HEADER, need_programs, wait_for_text

DEPLOY = SCENARIOS / "deploy.ini"
STATIONKEEP = SCENARIOS / "stationkeep.ini"
CONTRACT_KEYS = {
    "verdict": str, "settled": bool, "exit_status": int, "settle_time_s": (float, int, type(None)),
    "scope_overshoot_m": (float, int), "final_scope_m": (float, int), "scope_goal_m": (float, int),
    "scope_error_m": (float, int), "final_tension_n": (float, int), "tension_goal_n": (float, int),
    "tension_min_n": (float, int), "tension_max_n": (float, int), "tension_rms_error_n": (float, int),
    "constraint_error_max_m": (float, int, type(None)), "lambda_iterations": int, "lambda_failures": int,
    "sim_time_s": (float, int), "wall_time_s": (float, int), "events": list,
}


def cablesim(*args, timeout=120):
    need_programs()
    return subprocess.run([str(CABLESIM), "run", *map(str, args)], capture_output=True, text=True, timeout=timeout)


def with_goal(tmp_path, scope_goal_m, name):
    """deploy.ini with its operator command's scope goal replaced."""
    text = DEPLOY.read_text()
    assert "scope_goal_m=670.56" in text
    p = tmp_path / name
    p.write_text(text.replace("scope_goal_m=670.56", f"scope_goal_m={scope_goal_m}"))
    return p


def summary(out):
    return (out / "summary.txt").read_text(), json.loads((out / "summary.json").read_text())


def complete_rows(path, n_fields):
    """Every row of a CSV ends with a newline and has n_fields numbers."""
    text = path.read_text()
    assert text.endswith("\n"), repr(text[-80:])
    rows = text.splitlines()[1:]
    for r in rows:
        f = r.split(",")
        assert len(f) == n_fields, r
        [float(v) for v in f]
    return rows


@pytest.mark.parametrize("goal_m,goal_ft", [(822.96, 2700), (243.84, 800)])
def test_goal_outside_the_window_is_not_settled(tmp_path, goal_m, goal_ft):
    """The reproducer of issue 10: a scope goal outside the controller's
    window (250..800 m) used to end "Settled at t = 0.0 s" against the table
    goal while the controller stayed OFF."""
    scen = with_goal(tmp_path, goal_m, f"deploy_{goal_ft}ft.ini")
    out = tmp_path / "run"
    r = cablesim(scen, "--out", out, "--n", 5, "--duration", 3, "--quiet")
    assert r.returncode == 0, r.stderr
    # warned at load, naming the goal, its line and the window
    assert re.search(rf"warning: .*deploy_{goal_ft}ft.ini:40: \[commands\] at: scope goal {goal_m:g} m "
                     rf"\({goal_ft}.0 ft\) is outside the controller's scope window \[250, 800\] m", r.stderr), r.stderr
    text, js = summary(out)
    assert "Verdict: command_rejected" in text and "Settled (" not in text, text
    # no comparison with goals nobody commanded
    assert " vs goal " not in text and "RMS error" not in text and "Not settled (" not in text, text
    assert "the goals in force (487.68 m, 311.4 N) are not the operator's" in text, text
    assert js["verdict"] == "command_rejected" and js["settled"] is False and js["settle_time_s"] is None
    assert js["never_auto"] is True and js["final_mode"] == "OFF" and js["commands_rejected"] == 1
    rejected = [e for e in js["events"] if e["kind"] == "command_rejected"]
    assert len(rejected) == 1 and rejected[0]["t_s"] == 0, js["events"]
    assert f"scope_goal_m={goal_m:g}" in rejected[0]["detail"] and "line 40" in rejected[0]["detail"]
    # --expect settled: exit 3, and the JSON records that status
    out2 = tmp_path / "run2"
    r = cablesim(scen, "--out", out2, "--n", 5, "--duration", 3, "--quiet", "--expect", "settled")
    assert r.returncode == 3, r.stderr
    assert "expected the verdict settled, the run ended command_rejected" in r.stderr
    assert summary(out2)[1]["exit_status"] == 3
    # --strict: an error at load, nothing run, no folder made
    out3 = tmp_path / "run3"
    r = cablesim(scen, "--out", out3, "--n", 5, "--duration", 3, "--quiet", "--strict")
    assert r.returncode == 1 and "(an error under --strict)" in r.stderr, r.stderr
    assert not out3.exists()


def test_settled_and_the_json_contract(tmp_path):
    """Station keeping from a straight cable settles (in AUTO on its goals);
    summary.json holds the contract's keys with their types, and the same
    numbers as summary.txt."""
    out = tmp_path / "sk"
    # 120 s: the bands held from t = 13.5 s for more than the dwell rule's 100 s
    r = cablesim(STATIONKEEP, "--out", out, "--n", 10, "--duration", 120, "--quiet", "--expect", "settled")
    assert r.returncode == 0, r.stderr
    text, js = summary(out)
    for k, t in CONTRACT_KEYS.items():
        assert k in js, k
        assert isinstance(js[k], t), (k, js[k])
    assert js["verdict"] == "settled" and js["settled"] is True and js["exit_status"] == 0
    m = re.search(r"Settled \(.*\) at t = ([0-9.]+) s", text)
    assert m and float(m.group(1)) == pytest.approx(js["settle_time_s"], abs=0.05), text
    m = re.search(r"Final scope ([0-9.]+) m", text)
    assert float(m.group(1)) == pytest.approx(js["final_scope_m"], abs=0.005)
    assert js["scope_error_m"] == pytest.approx(js["final_scope_m"] - js["scope_goal_m"])
    assert js["tension_min_n"] <= js["final_tension_n"] <= js["tension_max_n"]
    assert js["events"][0] == {"t_s": 0, "kind": "mode", "detail": "AUTO at the first tick"}
    ts = complete_rows(out / "timeseries.csv", len(TIMESERIES_HEADER.split(",")))
    assert len(ts) == js["ticks"] == 1201
    assert js["dwell_s"] >= js["rule_dwell_s"] == 100 and js["rule_slowest_time_constant"] == "the scope loop's 1/K_V"
    # a planar calm run prints no wave statistics and no cross-track line (summary.json keeps the numbers)
    assert "Tension from t" not in text and "Cross-track" not in text, text
    # the straight start is slack at the vehicle for its first tick(s): the interval as the CSV has it
    tcol = np.array([float(r.split(",")[0]) for r in ts])
    tens = np.array([float(r.split(",")[3]) for r in ts])
    want = slack_intervals(tcol, tens, 0.01 * 311.38, 2.0)
    assert js["slack_vehicle_intervals"] == len(want) and ("Slack at the vehicle" in text) == bool(want)
    assert js["tension_mean_n"] is not None and js["cross_track_abs_max_m"] == 0
    # the plant at the end: stand-off and ship-end tension from the CSV, the departure angle from the last
    # snapshot's first rod, the thrust against the vehicle's 489.1 N
    last = ts[-1].split(",")
    names = TIMESERIES_HEADER.split(",")
    col = {n: float(last[i]) for i, n in enumerate(names)}
    assert js["final_standoff_m"] == pytest.approx(
        ((col["uuv_x_m"] - col["tow_x_m"]) ** 2 + (col["uuv_y_m"] - col["tow_y_m"]) ** 2) ** 0.5, abs=1e-6)
    assert js["final_tow_tension_n"] == pytest.approx(col["tow_tension_n"], rel=1e-8)
    nodes = [list(map(float, r.split(","))) for r in (out / "shapes.csv").read_text().splitlines()[1:]]
    n0, n1 = [r for r in nodes if r[0] == 120 and r[1] in (0, 1)]
    angle = np.degrees(np.arctan2(n0[4] - n1[4], np.hypot(n1[2] - n0[2], n1[3] - n0[3])))
    assert js["final_departure_angle_deg"] == pytest.approx(angle, abs=1e-6)
    assert js["thrust_available_n"] == pytest.approx(489.1, abs=0.05) and 0 < js["final_thrust_n"] <= js["thrust_max_n"]
    assert js["final_thrust_pct"] == pytest.approx(100 * js["final_thrust_n"] / js["thrust_available_n"])
    assert js["goals_in_force"] == "operator_override"
    assert re.search(r"At the end: stand-off %.1f m, the cable leaving the tow point %.1f deg below the horizontal, "
                     r"tension at the ship end %.1f N; the vehicle's thrust [0-9.]+ N of the 489.1 N it has"
                     % (js["final_standoff_m"], js["final_departure_angle_deg"], js["final_tow_tension_n"]), text), text
    assert "(the goals in force: the operator's override)" in text
    assert not list(out.glob("*.tmp"))
    # the same run under a mode the controller is never in: never_auto
    scen = tmp_path / "off.ini"
    scen.write_text(STATIONKEEP.read_text().replace("mode=auto", "mode=off"))
    r = cablesim(scen, "--out", tmp_path / "off", "--n", 10, "--duration", 5, "--quiet", "--expect", "never_auto")
    assert r.returncode == 0, r.stderr
    assert summary(tmp_path / "off")[1]["verdict"] == "never_auto"


def test_non_empty_output_folder(tmp_path):
    """An earlier run's folder is refused (its files untouched); --force
    removes every old file first, so a crashed run can never leave an old
    "Settled" summary beside a new CSV; --force on a folder that holds no run
    removes nothing."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.txt").write_text("x.ini: completed 900.0 s. Settled at t = 0.0 s.\n")
    (out / "scope.png").write_bytes(b"old figure")
    (out / "old").mkdir()
    (out / "old" / "notes.txt").write_text("old")
    before = sorted(p.name for p in out.rglob("*"))
    r = cablesim(STATIONKEEP, "--out", out, "--n", 5, "--duration", 1, "--quiet")
    assert r.returncode == 1
    assert f"{out}: the output folder is not empty" in r.stderr and "--force" in r.stderr, r.stderr
    assert sorted(p.name for p in out.rglob("*")) == before
    assert "Settled at t = 0.0 s" in (out / "summary.txt").read_text()

    r = cablesim(STATIONKEEP, "--out", out, "--n", 5, "--duration", 1, "--quiet", "--force")
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in out.iterdir()) == ["shapes.csv", "summary.json", "summary.txt",
                                                    "timeseries.csv"]
    assert "completed 1.0 s" in (out / "summary.txt").read_text()

    other = tmp_path / "home"
    other.mkdir()
    (other / "thesis.tex").write_text("keep me")
    r = cablesim(STATIONKEEP, "--out", other, "--n", 5, "--duration", 1, "--quiet", "--force")
    assert r.returncode == 1 and "not removing it" in r.stderr, r.stderr
    assert (other / "thesis.tex").read_text() == "keep me" and len(list(other.iterdir())) == 1


def in_mount_namespace(tmp_path, mount_opts, script):
    """Runs `script` (sh) in a private mount namespace with a tmpfs mounted
    at tmp_path/mnt; skips when that cannot be done here."""
    mnt = tmp_path / "mnt"
    mnt.mkdir()
    probe = subprocess.run(["unshare", "-m", "sh", "-c", f"mount -t tmpfs -o {mount_opts} none '{mnt}'"],
                           capture_output=True, text=True)
    if probe.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs in a private mount namespace here: {probe.stderr.strip()}")
    return subprocess.run(["unshare", "-m", "sh", "-c", f"mount -t tmpfs -o {mount_opts} none '{mnt}' && {script}"],
                          capture_output=True, text=True, timeout=120), mnt


def test_disk_full_on_a_64k_tmpfs(tmp_path):
    """Issue 11: a full disk used to leave a partial CSV row, an empty
    summary.txt and a CSV plot_run refused. Now the run stops with the path
    and errno text, the rows are whole, the summary (its space reserved at
    the start) records the failure, and the figures are made."""
    need_programs()
    keep = tmp_path / "kept"
    r, mnt = in_mount_namespace(
        tmp_path, "size=64k",
        f"'{CABLESIM}' run '{STATIONKEEP}' --out '{tmp_path}/mnt/run' --n 5 --duration 3000 --quiet; "
        f"echo $? > '{tmp_path}/rc'; cp -r '{tmp_path}/mnt/run' '{keep}'")
    assert r.returncode == 0, r.stderr
    rc = int((tmp_path / "rc").read_text())
    assert rc == 1, r.stderr
    m = re.search(r"cablesim: (\S+/mnt/run/(timeseries|shapes)\.csv): cannot write: No space left on device", r.stderr)
    assert m, r.stderr
    text, js = summary(keep)
    assert "STOPPED BY AN ERROR" in text and "No space left on device" in text, text
    assert js["verdict"] == "failed" and js["exit_status"] == 1 and m.group(1) in js["error"]
    rows = complete_rows(keep / "timeseries.csv", len(TIMESERIES_HEADER.split(",")))
    assert len(rows) == js["ticks"] and len(rows) > 10
    assert float(rows[-1].split(",")[0]) == pytest.approx(js["end_t_s"])
    complete_rows(keep / "shapes.csv", 5)
    assert not list(keep.glob("*.tmp"))
    p = subprocess.run([sys.executable, str(ROOT / "tools" / "plot" / "plot_run.py"), str(keep)], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0, p.stderr


def test_read_only_output_folder(tmp_path):
    """A read-only folder (or parent) stops the run before it starts, naming
    the path and the errno text; nothing is half-written."""
    need_programs()
    r, mnt = in_mount_namespace(
        tmp_path, "size=64k,ro",
        f"'{CABLESIM}' run '{STATIONKEEP}' --out '{tmp_path}/mnt' --n 5 --duration 1 --quiet; echo rc=$?; "
        f"'{CABLESIM}' run '{STATIONKEEP}' --out '{tmp_path}/mnt/sub' --n 5 --duration 1 --quiet; echo rc=$?")
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["rc=1", "rc=1"], r.stdout + r.stderr
    assert f"cablesim: {tmp_path}/mnt/summary.txt.tmp: cannot create: Read-only file system" in r.stderr, r.stderr
    assert f"cablesim: {tmp_path}/mnt/sub: cannot create the output folder: Read-only file system" in r.stderr


def test_summary_that_cannot_be_written_exits_4(tmp_path, procs):
    """When the summary itself cannot be put in place (here summary.txt was
    made a folder during the run), cablesim says so on stderr with the
    summary's text and exits 4, and leaves no half summary."""
    out = tmp_path / "run"
    sim = procs.sim(STATIONKEEP, out, "--n", 5, "--duration", 100000)
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and (not (out / "timeseries.csv").exists()
                                           or len((out / "timeseries.csv").read_text().splitlines()) < 20):
        time.sleep(0.02)
    (out / "summary.txt").mkdir()
    (out / "summary.txt" / "x").write_text("in the way")
    sim.send_signal(signal.SIGINT)
    assert sim.wait(timeout=20) == 4
    err = sim.log.read_text()
    assert re.search(r"summary\.txt: cannot rename summary\.txt\.tmp to it: (Is a directory|Directory not empty)", err), err
    assert "the summary could not be written; it was:" in err and "INTERRUPTED by SIGINT" in err
    assert not (out / "summary.json").exists() and not list(out.glob("*.tmp"))


def test_directory_as_scenario(tmp_path):
    """Issue 11: a directory used to give ':0: missing required key' in
    cablesim, and the node ran on its defaults."""
    r = cablesim(SCENARIOS, "--out", tmp_path / "o", "--quiet")
    assert r.returncode == 1
    assert r.stderr.strip() == f"cablesim: {SCENARIOS}: is a directory, not a scenario file", r.stderr
    assert not (tmp_path / "o").exists()
    r = subprocess.run([str(NODE), "--scenario", str(SCENARIOS), "--transport", "lcm"], capture_output=True,
                       text=True, timeout=10)
    assert r.returncode == 2 and "listening" not in r.stderr
    assert r.stderr.strip() == f"cablemgr-node: {SCENARIOS}: is a directory, not a scenario file", r.stderr


@pytest.mark.parametrize("extra,message", [
    ("[Controller]\nkt_mps_per_n = 0.01\n",
     r":43: unknown section \[Controller\] \(did you mean \[controller\]\? section names are case-sensitive\)"),
    ("[controller]\nkv_per_s = 0.02\nkv_per_s = 0.03\n", r":45: \[controller\] kv_per_s: given twice \(first at line 44\)"),
])
def test_both_programs_refuse_a_misspelled_section_and_duplicate_keys(tmp_path, extra, message):
    """Issue 10 part 5: these used to load the defaults in cablemgr-node and
    say nothing."""
    scen = tmp_path / "s.ini"
    base = DEPLOY.read_text()
    assert base.count("\n") == 40  # the appended lines' numbers below
    scen.write_text(base + "\n\n" + extra)
    r = subprocess.run([str(NODE), "--scenario", str(scen), "--transport", "lcm"], capture_output=True, text=True,
                       timeout=10)
    assert r.returncode == 2 and re.search(re.escape(str(scen)) + message, r.stderr), r.stderr
    r = cablesim(scen, "--out", tmp_path / "o", "--quiet")
    assert r.returncode == 1 and re.search(re.escape(str(scen)) + message, r.stderr), r.stderr


def test_commands_cut_off_by_duration_are_counted(tmp_path):
    """A [commands] line after the file's duration_s is an error at load;
    one cut off by --duration is counted in the summary, not silently lost."""
    scen = tmp_path / "late.ini"
    scen.write_text(DEPLOY.read_text() + "at = 901 tension_goal_n=table\n")
    r = cablesim(scen, "--out", tmp_path / "o", "--quiet")
    assert r.returncode == 1
    assert re.search(r"late\.ini:41: \[commands\] at: time 901 s is after the end of the run "
                     r"\(\[run\] duration_s = 900 s, line 12\)", r.stderr), r.stderr
    scen.write_text(DEPLOY.read_text() + "at = 500 tension_goal_n=table\n")
    r = cablesim(scen, "--out", tmp_path / "o", "--quiet", "--n", 5, "--duration", 2)
    assert r.returncode == 0, r.stderr
    text, js = summary(tmp_path / "o")
    assert js["commands_unused"] == 1 and "1 [commands] line(s) after the end of the run were not used" in text


@pytest.mark.parametrize("args,message", [
    (["--out"], "option '--out' needs a value"),
    (["--out", "O", "--frob"], "unknown option '--frob'"),
    (["--out", "O", "--lcm"], "option '--lcm' is ambiguous (--lcm-url, --lcm-timeout-ms, --lcm-silence-ms, "
                              "--lcm-rtt-out)"),
    (["--out", "O", "--quiet=1"], "option '--quiet' takes no value ('--quiet=1')"),
    (["--out", "O", "--lcm-url", "udpm://239.255.76.67:7667"], "option '--lcm-url' does not apply to "
                                                               "--transport inproc"),
    (["--out", "O", "--n", "0"], "--n '0' is not an integer in 1..1000"),
    (["--out", "O", "--duration", "inf"], "--duration 'inf' is not a time in s in (0, 1e6]"),
    ([str(DEPLOY), "--out", "O"], f"more than one scenario given ('{DEPLOY}')"),
])
def test_command_line_errors(tmp_path, args, message):
    """getopt_long's cases, each with its own message and exit 2, before the
    scenario is read or anything is written."""
    args = [str(tmp_path / "o") if a == "O" else a for a in args]
    r = cablesim(DEPLOY, *args)
    assert r.returncode == 2, r.stderr
    assert r.stderr == f"cablesim: {message}\n(cablesim --help for usage)\n", r.stderr
    assert not (tmp_path / "o").exists()


SEASTATE = SCENARIOS / "seastate4.ini"
SCOPE_GOAL_M, TENSION_GOAL_N = 487.68, 311.38


def in_bands(scope_m, tension_n):
    return abs(scope_m - SCOPE_GOAL_M) <= 0.005 * SCOPE_GOAL_M and abs(tension_n - TENSION_GOAL_N) <= 0.05 * TENSION_GOAL_N


def test_sea_state_too_short_to_tell(tmp_path):
    """Issue 21's reproducer: sea state 4 for 102.4 s said "settled at t =
    102.4 s" with the tension at 29.9-860.4 N. A sea-state verdict needs the
    60 s transient and then 30 peak periods (264 s): too short."""
    out = tmp_path / "ss"
    r = cablesim(SEASTATE, "--out", out, "--duration", 102.4, "--quiet")
    assert r.returncode == 0, r.stderr
    text, js = summary(out)
    assert js["verdict"] == "too_short" and js["settled"] is False and js["settle_time_s"] is None, text
    assert js["sea_state"] is True and js["rule_dwell_s"] == pytest.approx(30 * 8.8)
    short = [c for c in js["criteria"] if c["name"] == "run_length"]
    assert len(short) == 1 and short[0]["pass"] is False and short[0]["limit"] == pytest.approx(60 + 264)
    assert "Verdict: too_short" in text and "Settled" not in text and "settled at" not in text, text
    assert "a sea-state verdict needs the 60.0 s transient and then 264.0 s" in text, text
    assert js["tension_min_n"] < 0.2 * TENSION_GOAL_N and js["tension_max_n"] > 2 * TENSION_GOAL_N


@pytest.mark.parametrize("n,duration_s", [(1, 324.7), (10, 332.9)])
def test_sea_state_ending_in_the_bands_is_judged_on_its_statistics(tmp_path, n, duration_s):
    """Issue 21's reproducers `--n 1` (settled at 600.0 s) and `--duration
    7200` (settled at 7199.9 s): a sea-state run whose last tick happens to
    enter the bands was "settled". Shortened: each duration ends on the tick
    the bands are entered (checked from the CSV), past the 324 s the window
    needs. The verdict is now the window's statistics, and the tension's
    standard deviation (above 25 % of the goal) fails it, recomputed here from
    the CSV over the same window."""
    out = tmp_path / "ss"
    # the durations were found on the scenario's inextensible cable at 5 ms (its cable is
    # elastic at 0.1 s since issue 20): the same run, its copy
    text = SEASTATE.read_text()
    text, k1 = re.subn(r"(?m)^ea_n = \S+", "ea_n = inf", text)
    text, k2 = re.subn(r"(?m)^dt_s = \S+", "dt_s = 0.005", text)
    assert k1 == 1 and k2 == 1
    sea = tmp_path / "seastate4_inextensible.ini"
    sea.write_text(text)
    r = cablesim(sea, "--out", out, "--n", n, "--duration", duration_s, "--quiet", timeout=240)
    assert r.returncode == 0, r.stderr
    text, js = summary(out)
    rows = [list(map(float, line.split(",")[:4])) for line in (out / "timeseries.csv").read_text().splitlines()[1:]]
    t, scope, tension = (np.array([x[i] for x in rows]) for i in (0, 1, 3))
    assert t[-1] == pytest.approx(duration_s)
    # the old rule's "settled at t = end": the last tick in the bands, the one before not
    assert in_bands(scope[-1], tension[-1]) and not in_bands(scope[-2], tension[-2])
    assert js["verdict"] == "not_settled" and js["settle_time_s"] is None, text
    window = t >= duration_s - 264 - 1e-6
    assert js["judged_from_t_s"] == pytest.approx(t[window][0])
    assert js["judged_tension_mean_n"] == pytest.approx(tension[window].mean(), rel=1e-8)
    assert js["judged_tension_std_n"] == pytest.approx(tension[window].std(), rel=1e-6)
    assert js["judged_scope_mean_m"] == pytest.approx(scope[window].mean(), rel=1e-8)
    std_pct = 100 * tension[window].std() / TENSION_GOAL_N
    assert std_pct > 25
    failed = {c["name"] for c in js["criteria"] if not c["pass"]}
    assert "tension_std" in failed, js["criteria"]
    assert re.search(r"Verdict: not_settled \(the controller was in AUTO from t = 0\.0 s, but the run did not end "
                     r"settled; failed: [a-z_, ]*tension_std", text), text
    assert re.search(r"tension standard deviation [0-9.]+ N, %.1f %% of the goal \(limit 25 %%\) FAILED" % std_pct, text), text
    # slack and snap at both ends, and the ship end's statistics, recomputed from the CSV
    cols = [line.split(",") for line in (out / "timeseries.csv").read_text().splitlines()[1:]]
    tow = np.array([float(c[26]) for c in cols])
    for prefix, x in (("slack_vehicle", tension), ("slack_ship", tow)):
        want = slack_intervals(t, x, 0.01 * TENSION_GOAL_N, 2.0)
        assert js[f"{prefix}_intervals"] == len(want), prefix
        got = js[f"{prefix}_events"]
        assert len(got) == min(len(want), 64)
        for g, w in zip(got, want):
            assert g["t_s"] == pytest.approx(w[0]) and g["duration_s"] == pytest.approx(w[1])
            assert g["snap_n"] == pytest.approx(w[2], rel=1e-8) and g["snap_t_s"] == pytest.approx(w[3])
    if n == 10:  # at n = 10 the sea slackens the cable at the tow point (at n = 1 it does not)
        assert js["slack_ship_intervals"] > 0 and js["slack_ship_max_snap_n"] > TENSION_GOAL_N
    stats = t >= 60 - 1e-9
    assert js["tow_tension_mean_n"] == pytest.approx(tow[stats].mean(), rel=1e-8)
    assert js["tow_tension_std_n"] == pytest.approx(tow[stats].std(), rel=1e-6)
    assert js["tow_tension_stats_max_n"] == pytest.approx(tow[stats].max(), rel=1e-8)
    assert "At the ship end (the tow point) from t = 60.0 s: mean" in text
    assert ("Slack at the ship end" in text) == (js["slack_ship_intervals"] > 0)
    # the figure shades each interval and marks its snap load
    import plot_run

    ax = plot_run.make_figures(out)["tension.png"].axes[0]
    assert len(ax.patches) == len(js["slack_vehicle_events"]) + len(js["slack_ship_events"])
    if js["slack_ship_events"]:
        labels = ax.get_legend_handles_labels()[1]
        assert "slack at the ship end" in labels and "snap load at the ship end" in labels


def slack_intervals(t, x, level_n, window_s):
    """(start, duration, snap load, its time) of each stretch below level_n:
    from its first tick to the first tick at or above it again, the snap the
    peak from that tick through window_s after it (cut by the next slack)."""
    out, i, n = [], 0, len(t)
    while i < n:
        if x[i] >= level_n:
            i += 1
            continue
        j = i
        while j < n and x[j] < level_n:
            j += 1
        if j == n:
            break  # slack at the end: no snap
        k = j
        best = j
        while k < n and t[k] <= t[j] + window_s + 1e-6 and x[k] >= level_n:
            if x[k] > x[best]:
                best = k
            k += 1
        out.append((t[i], t[j] - t[i], x[best], t[best]))
        i = j
    return out


def status_bit_stretch(path, bit):
    """From the CSV: the fraction of ticks with a status bit set, its first
    tick, and the start of the stretch that runs to the end (None if clear
    at the end)."""
    rows = [line.split(",") for line in path.read_text().splitlines()[1:]]
    t = np.array([float(r[0]) for r in rows])
    on = np.array([(int(r[17]) >> bit) & 1 for r in rows], dtype=bool)
    since = None
    if on[-1]:
        off = np.flatnonzero(~on)
        since = t[off[-1] + 1] if len(off) else t[0]
    return on.mean(), t[np.argmax(on)], since, t


@pytest.mark.parametrize("case", ["90lb", "6mm", "6mm_400N"])
def test_a_failed_run_names_its_causes(tmp_path, case):
    """Issue 21's reproducers of a run that said only not_settled. 90 lb at
    6 ft/s (infeasible: the vehicle lacks the thrust) reels the scope in
    below the 250 m minimum, SCOPE_MIN set (the issue's 1800 s run, cut to
    1300 s: SCOPE_MIN is set from t = 1246.3 s); a 6 mm cable at 2.57 m/s
    held to 100 N runs the scope out past the 800 m maximum to 803 m,
    SCOPE_MAX set (900 s); at the issue's 400 N the same cable's vehicle runs
    out of thrust and the winch reels it in to SCOPE_MIN. The summary names the limit as a cause set to the
    end, with its fraction and start as the CSV's status column has them,
    and the vehicle's thrust or the scope loop behind it; summary.json
    carries each cause, also as an event."""
    base = DEPLOY.read_text()
    if case == "90lb":
        text = base.replace("scope_goal_m=670.56 tension_goal_n=311.38", "scope_goal_m=487.68 tension_goal_n=400.34")
        duration, bit, name, limit_ok = 1300, 5, "scope_min", lambda s: s < 250
        also = "thrust_saturated"
    elif case == "6mm_400N":
        # the issue's own goal for that cable: here the vehicle lacks the thrust and the winch reels in
        text = (base.replace("scope_goal_m=670.56 tension_goal_n=311.38", "scope_goal_m=487.68 tension_goal_n=400")
                .replace("speed_cmd_mps = 1.8288", "speed_cmd_mps = 2.57")
                .replace("initial_tension_n = 311.38", "initial_tension_n = 200")
                .replace("[run]", "[cable]\ndiameter_m = 0.006\n\n[run]", 1))
        duration, bit, name, limit_ok = 900, 5, "scope_min", lambda s: s < 250
        also = "thrust_saturated"
    else:
        text = (base.replace("scope_goal_m=670.56 tension_goal_n=311.38", "scope_goal_m=487.68 tension_goal_n=100")
                .replace("speed_cmd_mps = 1.8288", "speed_cmd_mps = 2.57")
                .replace("initial_tension_n = 311.38", "initial_tension_n = 200")
                .replace("[run]", "[cable]\ndiameter_m = 0.006\n\n[run]", 1))
        duration, bit, name, limit_ok = 900, 6, "scope_max", lambda s: s > 800
        also = "speed_limited"
    assert text != base
    scen = tmp_path / f"{case}.ini"
    scen.write_text(text)
    out = tmp_path / "run"
    r = cablesim(scen, "--out", out, "--duration", duration, "--quiet")
    assert r.returncode == 0, r.stderr
    txt, js = summary(out)
    assert js["verdict"] == "not_settled" and limit_ok(js["final_scope_m"]), (js["final_scope_m"], txt)
    frac, first, since, t = status_bit_stretch(out / "timeseries.csv", bit)
    assert since is not None and frac > 0.02
    causes = {c["name"]: c for c in js["causes"]}
    c = causes[name]
    assert c["at_end"] is True and c["fraction"] == pytest.approx(frac, abs=1e-12)
    assert c["first_t_s"] == pytest.approx(first) and c["since_t_s"] == pytest.approx(since)
    assert causes[also]["at_end"] is True
    m = re.search(r"Causes: (.*?)\. Controller:", txt)
    assert m, txt
    want = "(%s) for %.1f %% of the run, from t = %.1f s" % ("SCOPE_MIN" if bit == 5 else "SCOPE_MAX", 100 * frac, first)
    assert want in m.group(1), m.group(1)
    events = [e for e in js["events"] if e["kind"] == "cause" and e.get("name") == name]
    assert len(events) == 1 and events[0]["t_s"] == pytest.approx(first) and events[0]["detail"] == c["detail"]
