import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools", "can"))
BIN = os.path.join(ROOT, "build", "bin")
IF = os.environ.get("CM_CAN_IF", "vcan0")


@pytest.fixture(scope="session")
def canif():
    if not os.path.exists("/sys/class/net/%s" % IF):
        pytest.fail("no %s: run through tools/can/vm_run.sh (make test-can)" % IF)
    return IF


@pytest.fixture
def peer_ctrl(canif):
    """The controller end (node_can) of the loop peer, stopped after the test."""
    procs = []

    def start(*args):
        # Its first tick may come late: the simulator process is started after
        # it, which a busy guest can take seconds to do (the idle exit then
        # only ends a run, never a run not yet begun).
        p = subprocess.Popen([os.path.join(BIN, "can_loop_peer"), "ctrl", "--can-if", canif,
                              "--start-wait-ms", "60000", *args],
                             stderr=subprocess.PIPE, text=True)
        procs.append(p)
        line = p.stderr.readline()  # its socket is bound: nothing sent from now on is lost
        assert "ready" in line, line
        return p

    yield start
    for p in procs:
        if p.poll() is None:
            p.terminate()
        p.wait(timeout=10)
