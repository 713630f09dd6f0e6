"""tools/can/can_harness.py drives the controller end (node_can + the firmware
codec) with scripted frames: corrupted, stale, repeated, out of order."""

import time

import pytest

import can_harness
import cmcan

# The wait for an answer that must come: a hang guard (tick() returns on the
# answer); the harness's 2 s default is short for a busy guest. The 0.5 s waits
# for answers that must not come stay: a late one is told apart by its seq.
ANSWER_S = 30
OP = dict(op_seq=1, mode_request=1, override_scope=0, override_tension=0, fault_reset=0, scope_goal_mm=670560,
          tension_goal_cn=31138, manual_payout_umps=0)


def sensor(k, **kw):
    s = dict(seq=k, tension_cn=31138 + k, tension_valid=1, tension_fresh=1, scope_mm=487680, ship_speed_mmps=2057,
             vehicle_depth_cm=15240, lateral_offset_dm=0)
    s.update(kw)
    return s


@pytest.fixture
def ship(peer_ctrl, canif):
    ctrl = peer_ctrl("--idle-exit-ms", "20000")
    time.sleep(0.3)
    sh = can_harness.Ship(canif)
    yield sh, ctrl
    sh.close()
    ctrl.terminate()


def test_good_ticks_answered(ship):
    sh, _ = ship
    for k in range(3):
        cmd, hb = sh.tick(sensor(k), OP, timeout=ANSWER_S)
        assert cmd["seq"] == k and cmd["mode"] == 1
        assert cmd["scope_goal_mm"] == 670560 and cmd["tension_goal_cn"] == 31138
        assert cmd["payout_rate_cmd_umps"] == k * 20 + (670560 - 487680) * 3
        assert hb == dict.fromkeys(cmcan.REJECT_KINDS, 0)


def test_rejected_frames_are_counted_and_never_acted_on(ship):
    sh, _ = ship
    assert sh.tick(sensor(0), OP, timeout=ANSWER_S) is not None

    # Corrupted tension frame: CRC reject, the tick is incomplete: no answer.
    f = sh.frames(sensor(1, tension_cn=99999), OP)
    fid, data = f[0]
    f[0] = (fid, bytes([data[0], data[1], data[2] ^ 0x01]) + data[3:])
    sh.send(f)
    assert sh.answer(1, timeout=0.5) is None

    # Stale: the winch frame of tick 2 claims tick 1.
    f = sh.frames(sensor(2), OP)
    bad = dict(cmcan.decode(*f[1]))
    f[1] = cmcan.encode("SensorWinch", bad, bad["SensorWinch_Counter"], seq=1)
    sh.send(f)
    assert sh.answer(2, timeout=0.5) is None

    # Repeated frames (same counters, e.g. a stuck transmitter): all rejected.
    sh.send(f)
    assert sh.answer(2, timeout=0.5) is None

    # Wrong DLC on the Sync.
    f = sh.frames(sensor(3), OP)
    sh.send(f[:-1])
    sh.bus.send(can_harness.to_msg(f[-1][0], f[-1][1][:6]))
    assert sh.answer(3, timeout=0.5) is None

    # The Sync lost to the DLC error makes the next Sync's counter skip: that
    # one is rejected too (and the receiver resynchronises on it).
    sh.send(sh.frames(sensor(4), OP))
    assert sh.answer(4, timeout=0.5) is None

    # A good tick again: the corrupted value never reached the controller.
    cmd, hb = sh.tick(sensor(5), OP, timeout=ANSWER_S)
    assert cmd["payout_rate_cmd_umps"] == 5 * 20 + (670560 - 487680) * 3
    assert hb["crc"] == 1
    assert hb["dlc"] == 1
    # skip after the CRC loss, the repeated tick (all its frames), skip after the DLC loss
    assert hb["counter"] == 1 + len(cmcan.SIM_ORDER) + 1
    assert hb["stale"] == 2  # Sync of ticks 1 and 2
    assert hb["range"] == 0 and hb["unknown"] == 0


def test_retransmitted_tick_answers_the_cached_command(ship, peer_ctrl):
    sh, ctrl = ship
    a = sh.tick(sensor(0), OP, timeout=ANSWER_S)
    b = sh.tick(sensor(0, tension_cn=1), OP, timeout=ANSWER_S)  # same seq, other values: not stepped again
    assert a[0] == b[0]


def test_out_of_order_tick_frames(ship):
    sh, _ = ship
    assert sh.tick(sensor(0), OP, timeout=ANSWER_S) is not None
    f = sh.frames(sensor(1), OP)
    # Sync first, data after it: the tick is incomplete at Sync time.
    sh.send([f[-1]] + f[:-1])
    assert sh.answer(1, timeout=0.5) is None
    cmd, hb = sh.tick(sensor(2), OP, timeout=ANSWER_S)
    assert cmd["seq"] == 2 and hb["stale"] == 1


def real_node(canif):
    import os
    import subprocess

    from conftest import BIN
    p = subprocess.Popen([os.path.join(BIN, "cablemgr-node"), "--transport", "can", "--can-if", canif,
                          "--stale-ms", "20000"], stderr=subprocess.PIPE, text=True)
    assert "listening on CAN" in p.stderr.readline()
    return p


def stop(p):
    p.terminate()
    p.wait(timeout=10)
    return p.stderr.read()


def test_real_node_never_acts_on_rejected_frames(canif):
    """The real cablemgr-node (firmware core) gets ticks 0..5 with corrupted,
    stale, repeated and out-of-order frames in between; a second real node gets
    only the ticks the first one accepted. Their answers are identical: nothing
    from a rejected frame reached the controller."""
    node = real_node(canif)
    sh = can_harness.Ship(canif)
    try:
        a0 = sh.tick(sensor(0), OP, timeout=ANSWER_S)
        assert a0 is not None and a0[0]["seq"] == 0
        f = sh.frames(sensor(1, tension_cn=99999, scope_mm=600000), OP)
        fid, data = f[0]
        f[0] = (fid, bytes([data[0] ^ 0x5A]) + data[1:])  # CRC
        sh.send(f)
        assert sh.answer(1, timeout=0.5) is None
        f = sh.frames(sensor(2, tension_cn=5, ship_speed_mmps=-3000), OP)
        bad = dict(cmcan.decode(*f[1]))
        f[1] = cmcan.encode("SensorWinch", bad, bad["SensorWinch_Counter"], seq=1)  # stale SeqLo
        sh.send(f)
        assert sh.answer(2, timeout=0.5) is None
        sh.send(f)  # repeated counters
        assert sh.answer(2, timeout=0.5) is None
        f = sh.frames(sensor(3, tension_cn=7), OP)
        sh.send([f[-1]] + f[:-1])  # Sync before its data
        assert sh.answer(3, timeout=0.5) is None
        f = sh.frames(sensor(4, scope_mm=1), OP)
        bad = dict(cmcan.decode(*f[1]))
        bad["ScopeMm"] = 8388608  # out of the signal's range
        f[1] = cmcan.encode("SensorWinch", bad, bad["SensorWinch_Counter"], seq=4, strict=False)
        sh.send(f)
        assert sh.answer(4, timeout=0.5) is None
        a5 = sh.tick(sensor(5), OP, timeout=ANSWER_S)
        assert a5 is not None, "the controller did not recover"
    finally:
        sh.close()
        log_a = stop(node)
    # Exact counts: crc 1 (tick 1's SensorTension); counter 9 (tick 2's
    # SensorTension, a skip after the CRC-rejected one, then all 8 repeated
    # frames of tick 2); stale 4 (the Syncs of ticks 1, 2, 3 and 4: each finds a
    # data frame missing or of another tick); range 1 (tick 4's ScopeMm).
    assert {k: a5[1][k] for k in ("dlc", "crc", "counter", "range", "stale", "unknown")} == \
        {"dlc": 0, "crc": 1, "counter": 1 + len(cmcan.SIM_ORDER), "range": 1, "stale": 4, "unknown": 0}, a5[1]
    assert "6 ticks received" not in log_a and "2 ticks received" in log_a, log_a

    node = real_node(canif)
    sh = can_harness.Ship(canif)
    try:
        b0 = sh.tick(sensor(0), OP, timeout=ANSWER_S)
        b5 = sh.tick(sensor(5), OP, timeout=ANSWER_S)
    finally:
        sh.close()
        stop(node)
    # the same answers from another node run; only the instance id differs
    assert b0[0]["instance_id"] != a0[0]["instance_id"]
    for b, a in ((b0, a0), (b5, a5)):
        assert dict(b[0], instance_id=0) == dict(a[0], instance_id=0)
