"""Concurrency and interrupts of the programs and scripts a user starts by
hand: `make run` (tools/run/run_deploy.sh) refuses a second run into its folder,
replaces an earlier run only through cablesim's --force (never a folder that
holds anything else), and a Ctrl-C (SIGINT to the whole process group, as a
terminal sends it) says where the partial results are. The sweep's Ctrl-C:
tests/py/test_sweep.py."""
import fcntl
import os
import re
import signal
import subprocess

from conftest import CABLESIM, ROOT, SCENARIOS, need_programs, wait_rows

RUN_DEPLOY = ROOT / "tools" / "run" / "run_deploy.sh"


def run_deploy(out, **kw):
    env = dict(os.environ, RUN_DEPLOY_OUT=str(out))
    return subprocess.Popen(["bash", str(RUN_DEPLOY)], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def test_a_second_run_is_refused_while_one_holds_the_folder(tmp_path):
    need_programs()
    out = tmp_path / "deploy"
    out.mkdir()
    (out / "timeseries.csv").write_text("t_s\n")  # an earlier run's
    with open(f"{out}.lock", "w") as held:  # as a running make run holds it
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        p = run_deploy(out)
        stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 1
    assert f"another run is writing {out}/" in stderr
    assert (out / "timeseries.csv").read_text() == "t_s\n"  # untouched


def test_a_folder_that_is_not_a_run_is_not_removed(tmp_path):
    need_programs()
    out = tmp_path / "deploy"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    p = run_deploy(out)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 1, stdout + stderr
    assert (out / "notes.txt").read_text() == "mine\n"
    assert "--force replaces only an earlier run's folder" in stderr and "not removing it" in stderr, stderr


def csv_lines(path):
    try:
        return path.read_text().splitlines()
    except FileNotFoundError:
        return []


def interrupt_mid_run(p, out, hang_s=60):
    """Ctrl-C (SIGINT to the whole process group) that lands mid-run by
    construction, however fast or slow the machine: once the run has written
    its first rows the group is paused (SIGSTOP), so it cannot end before the
    signal; the run is seen not to have ended (no summary, fewer rows than the
    whole run), then SIGINT and SIGCONT: the signal is taken as the run goes on."""
    csv = out / "timeseries.csv"
    # two rows: the loop runs (hang_s only a hang guard)
    assert wait_rows(csv, 2, p, hang_s) and p.poll() is None, "no rows in %s (exit %s)" % (csv, p.poll())
    os.killpg(p.pid, signal.SIGSTOP)
    try:
        rows_at_pause = len(csv_lines(csv)) - 1
        assert not (out / "summary.txt").exists(), "the run ended before it was paused"
    finally:
        os.killpg(p.pid, signal.SIGINT)
        os.killpg(p.pid, signal.SIGCONT)
    stdout, stderr = p.communicate(timeout=120)  # a hang guard
    return rows_at_pause, stdout, stderr


def assert_rows_flushed_to_the_stop(out, rows_at_pause):
    """Flushed on the signal: every row whole, 0.1 s apart from t = 0, at
    least as many as when the signal was sent, and the last one at the time
    the summary says the run was interrupted (before the run's end)."""
    lines = csv_lines(out / "timeseries.csv")
    header, rows = lines[0].split(","), [ln.split(",") for ln in lines[1:]]
    assert all(len(r) == len(header) for r in rows)
    t = [float(r[header.index("t_s")]) for r in rows]
    assert len(t) >= rows_at_pause >= 2 and all(abs(b - a - 0.1) < 1e-6 for a, b in zip(t, t[1:])) and t[0] == 0, t
    m = re.search(r"INTERRUPTED by SIGINT at t = ([\d.]+) s of ([\d.]+) s\.", (out / "summary.txt").read_text())
    assert m and float(m[1]) < float(m[2]), (out / "summary.txt").read_text()
    assert "%.1f" % t[-1] == m[1], (t[-1], m[0])


def test_ctrl_c_of_make_run_says_where_the_partial_results_are(tmp_path):
    need_programs()
    out = tmp_path / "deploy"
    p = run_deploy(out, start_new_session=True)
    rows_at_pause, stdout, stderr = interrupt_mid_run(p, out)
    assert p.returncode == 130, stdout + stderr
    assert f"cablesim: stopped by SIGINT: the partial results are in {out}/" in stderr
    assert f"run_deploy: stopped: the partial results are in {out}/" in stderr
    assert_rows_flushed_to_the_stop(out, rows_at_pause)


def test_ctrl_c_of_cablesim_run_says_where(tmp_path):
    out = tmp_path / "run"
    p = subprocess.Popen([str(CABLESIM), "run", str(SCENARIOS / "deploy.ini"), "--out", str(out), "--n", "200",
                          "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    rows_at_pause, stdout, stderr = interrupt_mid_run(p, out)
    assert p.returncode == 130, stderr
    assert f"cablesim: stopped by SIGINT: the partial results are in {out}/" in stderr
    assert_rows_flushed_to_the_stop(out, rows_at_pause)
