"""Frames on the real bus carry the DLC and IDs of the DBC (candump view)."""

import subprocess
import time

from conftest import BIN


def test_candump_sees_dbc_frames(peer_ctrl, canif):
    dump = subprocess.Popen(["candump", "-n", "22", "-L", canif], stdout=subprocess.PIPE, text=True)
    time.sleep(0.5)
    ctrl = peer_ctrl("--idle-exit-ms", "800")
    run = subprocess.run([BIN + "/can_loop_peer", "sim", "--can-if", canif, "--ticks", "2"], capture_output=True,
                         text=True, timeout=30)
    assert run.returncode == 0, run.stderr
    out, _ = dump.communicate(timeout=10)
    ctrl.wait(timeout=10)
    ids = [ln.split()[2].split("#")[0] for ln in out.splitlines()]
    assert ids == ["110", "111", "112", "120", "121", "122", "100", "180", "181", "190", "1F0"] * 2
    assert all(len(ln.split("#")[1]) == 16 for ln in out.splitlines())
