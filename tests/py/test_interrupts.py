"""Concurrency and interrupts of the programs and scripts a user starts by
hand: `make run` (tools/run/run_deploy.sh) refuses a second run into its folder,
replaces an earlier run only through cablesim's --force (never a folder that
holds anything else), and a Ctrl-C (SIGINT to the whole process group, as a
terminal sends it) says where the partial results are. The sweep's Ctrl-C:
tests/py/test_sweep.py."""
import fcntl
import os
import signal
import subprocess
import time

from conftest import CABLESIM, ROOT, SCENARIOS, need_programs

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


def sigint_after(p, seconds):
    time.sleep(seconds)
    os.killpg(p.pid, signal.SIGINT)
    return p.communicate(timeout=120)


def test_ctrl_c_of_make_run_says_where_the_partial_results_are(tmp_path):
    need_programs()
    out = tmp_path / "deploy"
    p = run_deploy(out, start_new_session=True)
    deadline = time.monotonic() + 60
    while not (out / "timeseries.csv").exists() and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    stdout, stderr = sigint_after(p, 0.5)
    assert p.returncode == 130, stdout + stderr
    assert f"cablesim: stopped by SIGINT: the partial results are in {out}/" in stderr
    assert f"run_deploy: stopped: the partial results are in {out}/" in stderr
    assert "INTERRUPTED by SIGINT" in (out / "summary.txt").read_text()


def test_ctrl_c_of_cablesim_run_says_where(tmp_path):
    out = tmp_path / "run"
    p = subprocess.Popen([str(CABLESIM), "run", str(SCENARIOS / "deploy.ini"), "--out", str(out), "--n", "200",
                          "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    deadline = time.monotonic() + 60
    while not (out / "timeseries.csv").exists() and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    stdout, stderr = sigint_after(p, 0.3)
    assert p.returncode == 130
    assert f"cablesim: stopped by SIGINT: the partial results are in {out}/" in stderr
    assert (out / "timeseries.csv").stat().st_size > 0
