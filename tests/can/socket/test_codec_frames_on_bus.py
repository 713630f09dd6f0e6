"""Frames on the real bus carry the DLC and IDs of the DBC (candump view)."""

import subprocess
import time

import cmcan

from conftest import BIN


def dbc_id(name):
    """The frame's ID as candump -L prints it (3 hex digits), from the DBC."""
    return "%03X" % cmcan.DB.get_message_by_name(name).frame_id


def receivers(canif):
    """How many sockets receive every frame on canif (the kernel's list), or
    None where the kernel does not show it."""
    try:
        with open("/proc/net/can/rcvlist_all") as f:
            return sum(1 for ln in f if ln.split()[:1] == [canif])
    except OSError:
        return None


def test_candump_sees_dbc_frames(peer_ctrl, canif):
    n_frames = 2 * (len(cmcan.SIM_ORDER) + len(cmcan.CTRL_ORDER))  # two ticks, both sides
    before = receivers(canif)
    dump = subprocess.Popen(["candump", "-n", str(n_frames), "-L", canif], stdout=subprocess.PIPE, text=True)
    # The ticks go out once candump receives (its socket in the kernel's
    # list), not after a fixed sleep: under load candump took more than
    # 0.5 s to start in the guest, missed the first frames and waited for
    # them until its timeout.
    t0 = time.monotonic()
    while before is not None and receivers(canif) <= before and time.monotonic() - t0 < 30:
        assert dump.poll() is None, "candump exited"
        time.sleep(0.05)
    if before is None:
        time.sleep(0.5)
    assert before is None or receivers(canif) > before, "candump not receiving within 30 s"
    # a generous idle exit: under load the sim process can take over a second to start in the guest
    ctrl = peer_ctrl("--idle-exit-ms", "3000")
    run = subprocess.run([BIN + "/can_loop_peer", "sim", "--can-if", canif, "--ticks", "2"], capture_output=True,
                         text=True, timeout=30)
    assert run.returncode == 0, run.stderr
    out, _ = dump.communicate(timeout=10)
    ctrl.wait(timeout=10)
    ids = [ln.split()[2].split("#")[0] for ln in out.splitlines()]
    # Each side's frames in the DBC's order (the ship may start tick 1 on
    # Status, before the controller's Heartbeat of tick 0 is out).
    sim_ids = [dbc_id(n) for n in cmcan.SIM_ORDER]
    ctrl_ids = [dbc_id(n) for n in cmcan.CTRL_ORDER]
    assert sim_ids[-1] == dbc_id("Sync") and dbc_id("Status") in ctrl_ids
    assert [i for i in ids if i in sim_ids] == sim_ids * 2
    assert [i for i in ids if i in ctrl_ids] == ctrl_ids * 2
    assert ids.index(dbc_id("Status")) > ids.index(dbc_id("Sync")) and ids[:len(sim_ids)] == sim_ids
    dlc = {dbc_id(n): cmcan.DB.get_message_by_name(n).length for n in cmcan.SIM_ORDER + cmcan.CTRL_ORDER}
    assert all(len(ln.split("#")[1]) == 2 * dlc[ln.split()[2].split("#")[0]] for ln in out.splitlines())
