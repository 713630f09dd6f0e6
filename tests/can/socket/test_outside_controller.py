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
# a broken controller is given up on after 1.5 s, not the default 6 s
FAST_GIVE_UP = ("--can-timeout-ms", "300", "--can-silence-ms", "1500")
REJECTS = re.compile(r"(\d+) ticks, \d+ frames sent, \d+ received, (\d+) retransmissions, (\d+) rejected "
                     r"\(dlc \d+ crc \d+ counter \d+ range \d+ stale (\d+) unknown \d+\)")


def run_against(canif, tmp_path, duration_s, timeouts=(), **controller):
    """cablesim (station keeping, n = 10) against the harness controller,
    which answers from its own thread until the run ends."""
    c = can_harness.Controller(canif, **controller)
    stop = threading.Event()
    th = threading.Thread(target=c.run, args=(0.2, stop), daemon=True)
    th.start()
    try:
        r = subprocess.run([CABLESIM, "run", SCEN, "--out", str(tmp_path / "out"), "--quiet", "--n", "10",
                            "--duration", str(duration_s), "--transport", "can", "--can-if", canif, *timeouts],
                           capture_output=True, text=True, timeout=300)
    finally:
        stop.set()
        th.join(timeout=5)
        c.close()
    return r, c


def test_outside_controller_with_its_own_digest_completes_the_handshake(canif, tmp_path):
    """The digest the controller computed from the scenario's parameters is
    the simulator's: every tick is answered at its first send, nothing
    rejected, the run completes."""
    r, c = run_against(canif, tmp_path, 1, config=SCEN)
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
    r, c = run_against(canif, tmp_path, 1, config=OTHER)
    assert r.returncode == 1, r.stderr
    assert c.digest == cmcan.config_digest(OTHER) != cmcan.config_digest(SCEN)
    assert re.search(r"controller parameters differ at seq 0: cablesim runs \S+ \(digest %08x\).*\(digest %08x[;)]"
                     % (cmcan.config_digest(SCEN), c.digest), r.stderr), r.stderr


def test_controller_without_identity_and_nodeparams_is_told_so(canif, tmp_path):
    """A controller that predates the handshake (answers without Identity and
    NodeParams): the error names the missing frames, not only 'no command'."""
    r, c = run_against(canif, tmp_path, 1, FAST_GIVE_UP, config=SCEN, omit=("Identity", "NodeParams"))
    assert r.returncode == 1, r.stderr
    assert c.answered >= 2
    assert re.search(r"no command for seq 0 from the controller on CAN \S+ after \d+ sends \d+ ms apart: its Status "
                     r"came without the frames an answer needs before it \(no Identity, no NodeParams\)",
                     r.stderr), r.stderr


def test_identity_after_status_is_named_once(canif, tmp_path):
    """Identity and NodeParams sent after Status: each tick's first answer is
    stale and only the resend completes it. The run completes, and the log
    says once what the controller does wrong."""
    order = ["WinchVehicleCmd", "GoalsInForce", "DriveCmd", "Status", "Identity", "NodeParams", "Heartbeat"]
    r, c = run_against(canif, tmp_path, 1, ("--can-timeout-ms", "300"), config=SCEN, order=order)
    assert r.returncode == 0, r.stderr
    assert len(re.findall(r"came after its Status", r.stderr)) == 1, r.stderr
    assert re.search(r"Identity of seq 0 came after its Status, which was refused as stale: the controller must "
                     r"send WinchVehicleCmd, GoalsInForce, Identity, NodeParams and DriveCmd before Status", r.stderr), r.stderr
    m = REJECTS.search(r.stderr)
    assert m and int(m[1]) == 11 and int(m[2]) >= 11 and int(m[4]) >= 11, r.stderr
