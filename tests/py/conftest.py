"""Shared helpers of the integration tests: paths, the generated Python LCM
types, and one UDP port per LCM "bus" so that tests never hear each other."""
import itertools
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("BUILD", ROOT / "build"))
if not BUILD.is_absolute():
    BUILD = ROOT / BUILD
BIN = BUILD / "bin"
GEN_PY = BUILD / "gen" / "py"
sys.path.insert(0, str(GEN_PY))
for _sub in ("check", "plot", "studies", "docs", "lcm", "run"):  # the tools the tests import
    sys.path.insert(0, str(ROOT / "tools" / _sub))

_ports = itertools.count(17000 + (os.getpid() % 500) * 8)


def pytest_configure(config):
    if os.environ.get("CABLEMGR_IN_NETNS") != "1":
        pytest.exit(
            "these tests send UDP multicast: run them through tools/run/netns_run.sh "
            "(make test-py does), so nothing leaves the machine",
            returncode=2,
        )
    if not (GEN_PY / "cablemgr" / "__init__.py").exists():
        pytest.exit(f"generated LCM types missing in {GEN_PY}: run make gen-py", returncode=2)


@pytest.fixture
def lcm_url():
    """A fresh LCM URL (own UDP port; ttl=0 keeps it on this host)."""
    return f"udpm://239.255.76.67:{next(_ports)}?ttl=0"


SCENARIOS = ROOT / "sim" / "scenarios"
CABLESIM = BIN / "cablesim"
NODE = BIN / "cablemgr-node"
# The planar model's 18 columns, then the 3-D ones (ship track and heading,
# vehicle heading and cross-track error, the tow point, the sea surface, the
# tension at the tow point), always appended after them.
from planar_hash import PLANAR_HEADER, planar_sha256  # noqa: E402  (tools/: one definition)

COLUMNS_3D = (
    "ship_y_m,ship_heading_deg,uuv_heading_deg,cross_track_m,tow_x_m,tow_y_m,tow_z_m,"
    "wave_elevation_m,tow_tension_n"
)
TIMESERIES_HEADER = PLANAR_HEADER + "," + COLUMNS_3D
# after them, in an elastic cable's run only
ELASTIC_COLUMNS = "stretched_length_m"
DRIVE_COLUMNS = "sheave_tension_cmd_n,drive_tension_mode,status_ext"


def need_programs():
    missing = [p.name for p in (CABLESIM, NODE) if not p.exists()]
    if missing:
        pytest.skip(f"not built in this tree: {', '.join(missing)}")


def wait_for_text(path, text, timeout_s, proc=None):
    """Wait until `text` appears in the file at `path`; False on timeout or
    if `proc` exits first."""
    import time

    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            if text in Path(path).read_text():
                return True
        except FileNotFoundError:
            pass
        if proc is not None and proc.poll() is not None:
            return text in Path(path).read_text()
        time.sleep(0.02)
    return False


def wait_rows(csv, n, proc, timeout_s=120):
    """Waits until the run wrote n rows, not for a fixed time (a busy machine
    starts and runs it later); False if proc ended first or on the timeout,
    which only ends a test whose run never gets there."""
    import time

    def rows():
        return len(csv.read_text().splitlines()) - 1 if csv.exists() else 0

    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if rows() >= n:
            return True
        if proc.poll() is not None:
            return rows() >= n
        time.sleep(0.02)
    return False


class Procs:
    """Processes a test starts; all stopped at teardown."""

    def __init__(self, tmp_path):
        self.tmp = tmp_path
        self.procs = []

    def node(self, url, scenario, *extra, log_name="node.log"):
        import subprocess

        need_programs()
        log = self.tmp / log_name
        f = open(log, "w")
        p = subprocess.Popen([str(NODE), "--scenario", str(scenario), "--transport", "lcm", "--lcm-url", url,
                              *map(str, extra)], stdout=subprocess.DEVNULL, stderr=f)
        f.close()
        self.procs.append(p)
        # a hang guard (it returns once the line is there): a busy machine
        # can take seconds to start a process
        assert wait_for_text(log, "listening on", 30, p), log.read_text()
        p.log = log
        return p

    def sim(self, scenario, out, *args, log_name="sim.log", nice=False):
        """Start cablesim (not waiting); its stderr goes to a file. nice: at
        the lowest priority, so that its peers keep up on a loaded machine."""
        import subprocess

        need_programs()
        log = self.tmp / log_name
        f = open(log, "w")
        p = subprocess.Popen(["nice", "-n", "19"] * nice + [str(CABLESIM), "run", str(scenario), "--out", str(out), "--quiet", *map(str, args)],
                             stdout=subprocess.DEVNULL, stderr=f)
        f.close()
        self.procs.append(p)
        p.log = log
        return p

    def start(self, argv, log_name):
        import subprocess

        log = self.tmp / log_name
        f = open(log, "w")
        p = subprocess.Popen([str(a) for a in argv], stdout=f, stderr=subprocess.STDOUT)
        f.close()
        self.procs.append(p)
        p.log = log
        return p

    def stop_all(self):
        import signal

        for p in self.procs:
            if p.poll() is None:
                try:
                    p.send_signal(signal.SIGCONT)
                    p.terminate()
                    p.wait(timeout=5)
                except Exception:
                    p.kill()
                    p.wait()


@pytest.fixture
def procs(tmp_path):
    ps = Procs(tmp_path)
    yield ps
    ps.stop_all()


def sha256(path):
    import hashlib

    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def read_timeseries(path):
    import numpy as np

    lines = Path(path).read_text().splitlines()
    # the contract's columns, then an elastic cable's, then the drive's (a
    # controller with its tension mode): sim/app/runlog.h
    assert lines[0] in (TIMESERIES_HEADER + e + d for e in ("", "," + ELASTIC_COLUMNS) for d in ("", "," + DRIVE_COLUMNS))
    names = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}


# The columns every run has written since the planar model: a refactor, or a
# feature that only adds columns, leaves them byte-identical (planar_sha256,
# tools/check/planar_hash.py).
PLANAR_COLUMNS = PLANAR_HEADER.split(",")


# sha256 (planar_sha256) of the paper cases' timeseries.csv as `cablesim run`
# writes them with the integrator and step each scenario file selects. They
# pin the output through refactors that must not change it: when a change is
# meant to alter the physics or the law, the new values go here with the
# reason in the commit message.
PAPER_CASE_SHA256 = {
    "deploy": "5ee47ce144651d66beaa7d506e9692c3c66b228c3b932db1206df3f4ba008419",
    "retrieve": "62ae7960859ad88b054bdc67bb6248d55b21fb1350aa558b3bc4524ae82e1cbe",
    "stationkeep": "8c655512dccace827ba5992d0d71054732eae22058b9cd78f1541b778f2e045a",
}
