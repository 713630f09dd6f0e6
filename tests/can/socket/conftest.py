import hashlib
import os
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools", "can"))
BIN = os.path.join(ROOT, "build", "bin")
IF = os.environ.get("CM_CAN_IF", "vcan0")
CABLESIM = os.path.join(BIN, "cablesim")
NODE = os.path.join(BIN, "cablemgr-node")


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def start_node(canif, *args):
    """cablemgr-node over CAN on canif, once its socket is bound (its first
    line): nothing sent from then on is lost."""
    p = subprocess.Popen([NODE, "--transport", "can", "--can-if", canif, *args], stderr=subprocess.PIPE, text=True)
    line = p.stderr.readline()
    assert "listening on CAN" in line, line
    return p


def stop_node(p):
    """SIGTERM if it still runs; its whole log."""
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
    p.wait(timeout=10)
    return p.stderr.read()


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


# Marker frames of the tests, outside the DBC: candump printing START proves it
# receives (every later frame reaches it); END, sent once the peers have exited,
# proves it took everything they sent.
START, END = 0x7FF, 0x7FE


class Dump:
    """candump -L on canif, its frames (ID, data hex) collected as it prints them
    (it flushes each line)."""

    def __init__(self, canif):
        self.canif = canif
        self.proc = subprocess.Popen(["candump", "-L", canif], stdout=subprocess.PIPE, text=True)
        self.frames = []
        self.lines = []  # as printed, for a candump log
        self.cv = threading.Condition()
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()
        self.tx = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        self.tx.bind((canif,))

    def _read(self):
        for ln in self.proc.stdout:
            fid, _, data = ln.split()[2].partition("#")
            with self.cv:
                self.frames.append((fid, data))
                self.lines.append(ln)
                self.cv.notify_all()

    def mark(self, frame_id, limit_s=60):
        """Sends marker frame_id (again every 0.2 s) until candump printed it."""
        want = "%03X" % frame_id
        t0 = time.monotonic()
        with self.cv:
            while not any(f == want for f, _ in self.frames):
                assert self.proc.poll() is None, "candump exited"
                assert time.monotonic() - t0 < limit_s, "candump printed no 0x%s within %d s" % (want, limit_s)
                self.tx.send(struct.pack("=IB3x8s", frame_id, 0, b""))
                self.cv.wait(0.2)

    def stop(self):
        self.tx.close()
        self.proc.send_signal(signal.SIGINT)
        self.proc.wait(timeout=30)
        self.reader.join(timeout=30)
        return list(self.frames)

    def between(self):
        """The indexes of the frames after the last START and before the first
        END, asserting only markers lie outside them (call after stop)."""
        ids = [f for f, _ in self.frames]
        start, end = "%03X" % START, "%03X" % END
        first = max(i for i, f in enumerate(ids) if f == start) + 1
        last = ids.index(end)
        assert set(ids[:first]) == {start} and set(ids[last:]) == {end}, ids
        return first, last
