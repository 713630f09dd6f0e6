"""Frames on the real bus carry the DLC and IDs of the DBC (candump view)."""

import subprocess

import cmcan

from conftest import BIN, END, START, Dump

TICKS = 6


def dbc_id(name):
    """The frame's ID as candump -L prints it (3 hex digits), from the DBC."""
    return "%03X" % cmcan.DB.get_message_by_name(name).frame_id


def groups(frames, names, seq_of):
    """One side's frames cut into ticks of len(names): [(seq, [ids])]; each
    frame's SeqLo (where it has one) checked against the tick's seq."""
    out = []
    for i in range(0, len(frames), len(names)):
        tick = frames[i:i + len(names)]
        seq = seq_of(tick)
        for fid, sig in tick:
            lo = [v for k, v in sig.items() if k.endswith("_SeqLo")]
            assert lo in ([], [seq & 0x0F]), "frame %s of tick %d has SeqLo %s" % (fid, seq, lo)
        out.append((seq, [fid for fid, _ in tick]))
    return out


def test_candump_sees_dbc_frames(peer_ctrl, canif):
    """Every frame on the bus between the markers has a DBC ID, the DBC's DLC
    and a good E2E CRC; each side's frames come in the DBC's order, whole
    ticks, every tick from 0 to the last, a resend repeating its tick whole;
    each answer follows its tick's Sync. No exact count: a resend (a busy
    machine) adds ticks, it must not break the test."""
    dump = Dump(canif)
    try:
        # Not the kernel's receive list: the first CAN socket of the guest loads
        # can.ko and can_raw.ko, /proc/net/can appears only then, and the
        # fixed sleep taken without it was too short under load.
        dump.mark(START)
        ctrl = peer_ctrl("--idle-exit-ms", "3000")
        run = subprocess.run([BIN + "/can_loop_peer", "sim", "--can-if", canif, "--ticks", str(TICKS)],
                             capture_output=True, text=True, timeout=120)
        assert run.returncode == 0, run.stderr
        ctrl.wait(timeout=120)  # its last Heartbeat is out
        dump.mark(END)
    finally:
        seen = dump.stop()
    first, last = dump.between()
    ids = [f for f, _ in seen]
    body = seen[first:last]

    dbc = {dbc_id(n): cmcan.DB.get_message_by_name(n) for n in cmcan.SIM_ORDER + cmcan.CTRL_ORDER}
    for fid, data in body:
        assert fid in dbc, "frame %s is not in the DBC" % fid
        assert len(data) == 2 * dbc[fid].length, "frame %s has DLC %d" % (fid, len(data) // 2)
        assert cmcan.e2e_ok(int(fid, 16), bytes.fromhex(data)), "frame %s#%s: bad CRC" % (fid, data)
    sig = [(fid, cmcan.decode(int(fid, 16), bytes.fromhex(data))) for fid, data in body]
    sim_ids = [dbc_id(n) for n in cmcan.SIM_ORDER]
    ctrl_ids = [dbc_id(n) for n in cmcan.CTRL_ORDER]
    sim = [f for f in sig if f[0] in sim_ids]
    ctrl_frames = [f for f in sig if f[0] in ctrl_ids]
    assert len(sim) % len(sim_ids) == 0 and len(ctrl_frames) % len(ctrl_ids) == 0, ids[first:]
    sim_ticks = groups(sim, sim_ids, lambda t: t[-1][1]["Sync_Seq"])
    status = cmcan.CTRL_ORDER.index("Status")
    ctrl_ticks = groups(ctrl_frames, ctrl_ids, lambda t: t[status][1]["Status_Seq"])
    for side, ticks, order in (("ship", sim_ticks, sim_ids), ("controller", ctrl_ticks, ctrl_ids)):
        assert all(t == order for _, t in ticks), (side, ticks)
        seqs = [s for s, _ in ticks]
        assert seqs[0] == 0 and seqs[-1] == TICKS - 1, (side, seqs)
        assert all(b - a in (0, 1) for a, b in zip(seqs, seqs[1:])), (side, seqs)  # a resend repeats its tick
    # The ship speaks first, and each answer comes after its tick's Sync.
    assert [f for f, _ in body[:len(sim_ids)]] == sim_ids, ids[first:]
    synced, answers = set(), iter(ctrl_ticks)
    for fid, s in sig:
        if fid == dbc_id("Sync"):
            synced.add(s["Sync_Seq"])
        elif fid == ctrl_ids[0]:
            seq = next(answers)[0]
            assert seq in synced, "the answer to tick %d came before its Sync: %s" % (seq, ids[first:])
