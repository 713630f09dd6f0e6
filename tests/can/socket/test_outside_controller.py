"""A controller built only from the DBC and firmware/can/README.md (the Python
harness, tools/can/can_harness.py Controller, not the C node) against the real
cablesim over SocketCAN: the handshake with a parameter digest it computes
itself from its config file (the README's canonical listing, never echoed),
and the errors that name a broken handshake (issue 23)."""

import os
import re
import subprocess
import threading

import can_harness
import cmcan

from conftest import BIN, ROOT

CABLESIM = os.path.join(BIN, "cablesim")
SCEN = os.path.join(ROOT, "sim", "scenarios", "stationkeep.ini")
OTHER = os.path.join(ROOT, "tests", "can", "data", "params_every_key.ini")
# The simulator's waits on the controller, which is Python under an emulated
# kernel here: a load on the host makes it slow. Where a test asserts what
# the controller answers at the first send, the simulator waits up to 20 s
# for it (an answer ends the wait, so a fast one costs nothing; ticks took
# 1.7 s each in the guest at a host load of 9, where the default 500 ms would
# have resent them) and gives up only after 60 s (a hang guard).
PATIENT = ("--can-timeout-ms", "20000", "--can-silence-ms", "60000")
# A broken controller, whose answers never count, is given up on after 6
# sends 1 s apart: its first answer must come within those 6 s (the window
# the simulator's own give-up sets; the test waits it out whole).
GIVE_UP = ("--can-timeout-ms", "1000", "--can-silence-ms", "6000")
REJECTS = re.compile(r"(\d+) ticks, \d+ frames sent, \d+ received, (\d+) retransmissions, (\d+) rejected "
                     r"\(dlc \d+ crc \d+ counter \d+ range \d+ stale (\d+) unknown \d+\)")
SENT = re.compile(r"cablesim: CAN \S+: \d+ ticks, (\d+) frames sent")


class Counted(can_harness.Controller):
    """The harness controller, counting the simulator's frames it took."""

    def __init__(self, canif, **controller):
        super().__init__(canif, **controller)
        self.taken = 0
        self.cv = threading.Condition()

    def on_frame(self, held, fid, data):
        super().on_frame(held, fid, data)
        with self.cv:
            self.taken += 1
            self.cv.notify_all()

    def wait_taken(self, n, limit_s=60):
        """Until it has taken n frames (a hang guard: it returns once there)."""
        with self.cv:
            return self.cv.wait_for(lambda: self.taken >= n, limit_s)


def run_against(canif, tmp_path, duration_s, timeouts=(), **controller):
    """cablesim (station keeping, n = 10) against the harness controller,
    which answers from its own thread until it has taken every frame the
    simulator sent (the simulator's own count), not for a fixed time."""
    c = Counted(canif, **controller)
    stop = threading.Event()
    th = threading.Thread(target=c.run, args=(0.2, stop), daemon=True)
    th.start()
    try:
        r = subprocess.run([CABLESIM, "run", SCEN, "--out", str(tmp_path / "out"), "--quiet", "--n", "10",
                            "--duration", str(duration_s), "--transport", "can", "--can-if", canif, *timeouts],
                           capture_output=True, text=True, timeout=300)
        m = SENT.search(r.stderr)
        assert m, r.stderr
        assert c.wait_taken(int(m[1])), (c.taken, r.stderr)
    finally:
        stop.set()
        th.join(timeout=30)
        c.close()
    return r, c


def test_outside_controller_with_its_own_digest_completes_the_handshake(canif, tmp_path):
    """The digest the controller computed from the scenario's parameters is
    the simulator's: every tick is answered at its first send, nothing
    rejected, the run completes."""
    r, c = run_against(canif, tmp_path, 1, PATIENT, config=SCEN)
    assert r.returncode == 0, r.stderr
    assert c.digest == cmcan.config_digest(SCEN) and c.sim_digests == {c.digest}, (c.digest, c.sim_digests)
    m = REJECTS.search(r.stderr)
    assert m, r.stderr
    ticks, retransmissions, rejected, stale = map(int, m.groups())
    assert ticks == 11 and rejected == 0 and stale == 0, r.stderr
    rows = (tmp_path / "out" / "timeseries.csv").read_text().splitlines()
    assert len(rows) == 12


def test_outside_controller_with_other_parameters_is_refused(canif, tmp_path):
    """The same controller running other parameters (its digest computed from
    another file): the run stops at the first answer naming both digests. The
    digest is real: an echo could never be refused."""
    r, c = run_against(canif, tmp_path, 1, PATIENT, config=OTHER)
    assert r.returncode == 1, r.stderr
    assert c.digest == cmcan.config_digest(OTHER) != cmcan.config_digest(SCEN)
    assert re.search(r"controller parameters differ at seq 0: cablesim runs \S+ \(digest %08x\).*\(digest %08x[;)]"
                     % (cmcan.config_digest(SCEN), c.digest), r.stderr), r.stderr


def test_controller_without_identity_and_nodeparams_is_told_so(canif, tmp_path):
    """A controller that predates the handshake (answers without Identity and
    NodeParams): the error names the missing frames, not only 'no command'."""
    r, c = run_against(canif, tmp_path, 1, GIVE_UP, config=SCEN, omit=("Identity", "NodeParams"))
    assert r.returncode == 1, r.stderr
    m = re.search(r"no command for seq 0 from the controller on CAN \S+ after (\d+) sends 1000 ms apart: its Status "
                  r"came without the frames an answer needs before it \(no Identity, no NodeParams\)", r.stderr)
    assert m, r.stderr
    assert c.answered == int(m[1]) == 6, (c.answered, r.stderr)  # every send answered, once


def test_identity_after_status_is_named_once(canif, tmp_path):
    """Identity and NodeParams sent after Status: each tick's first answer is
    stale and only the resend completes it. The run completes, and the log
    says once what the controller does wrong."""
    order = ["WinchVehicleCmd", "GoalsInForce", "DriveCmd", "Status", "Identity", "NodeParams", "Heartbeat"]
    # each tick waits one timeout for the resend that completes it: 300 ms
    # (11 ticks, 3.3 s), the give-up a hang guard (the default is 6 s)
    r, c = run_against(canif, tmp_path, 1, ("--can-timeout-ms", "300", "--can-silence-ms", "30000"), config=SCEN,
                       order=order)
    assert r.returncode == 0, r.stderr
    assert len(re.findall(r"came after its Status", r.stderr)) == 1, r.stderr
    assert re.search(r"Identity of seq 0 came after its Status, which was refused as stale: the controller must "
                     r"send WinchVehicleCmd, GoalsInForce, Identity, NodeParams and DriveCmd before Status", r.stderr), r.stderr
    m = REJECTS.search(r.stderr)
    assert m and int(m[1]) == 11 and int(m[2]) >= 11 and int(m[4]) >= 11, r.stderr
