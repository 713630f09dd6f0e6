"""The short seeded variant of the fault campaign (tools/run/chaos.py; make chaos
runs the hour): in this guest kernel, whose loopback netem loses, delays and
reorders datagrams, one run over LCM with a controller restart, a node and
a simulator pause and a second controller at the end. chaos.py checks every
invariant (no hang, whole CSV rows, each fault named with its time, held
while it should be, outputs inside their limits) and fails naming the one
that broke; here its report is read back as well."""

import json
import os
import subprocess
import sys

import pytest

from conftest import ROOT

CHAOS = os.path.join(ROOT, "tools", "run", "chaos.py")


def test_short_seeded_fault_campaign(tmp_path):
    if os.environ.get("CM_IN_GUEST") != "1":
        pytest.skip("needs the guest kernel's netem and a private loopback (tools/can/vm_run.sh)")
    out = tmp_path / "chaos"
    r = subprocess.run([sys.executable, CHAOS, "--seed", "7", "--sim-s", "60", "--restarts", "1", "--pauses", "2",
                        "--scenario", os.path.join(ROOT, "sim", "scenarios", "stationkeep.ini"), "--out", str(out),
                        # hang guards only: the run took 139 s at load 10 beside a second guest
                        "--deadline-s", "600", "--", "--n", "10"], capture_output=True, text=True, timeout=660)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    rep = json.loads((out / "chaos.json").read_text())
    assert "netem" in rep["netem"] and "loss 1%" in rep["netem"], rep["netem"]
    assert rep["injected"] == {"restart": 1, "pause_node": 1, "pause_simulator": 1, "second_controller": 1}
    assert rep["survived"] == rep["injected"] and rep["problems"] == []
    assert rep["verdict"] == "failed" and rep["exit_status"] == 1  # the second controller stops it, by design
    assert rep["sim_s"] >= 0.85 * 60
