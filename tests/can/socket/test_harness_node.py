"""tools/can_harness.py drives the controller end (node_can + the firmware
codec) with scripted frames: corrupted, stale, repeated, out of order."""

import time

import pytest

import can_harness
import cmcan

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
        cmd, hb = sh.tick(sensor(k), OP)
        assert cmd["seq"] == k and cmd["mode"] == 1
        assert cmd["scope_goal_mm"] == 670560 and cmd["tension_goal_cn"] == 31138
        assert cmd["payout_rate_cmd_umps"] == k * 20 + (670560 - 487680) * 3
        assert hb == dict.fromkeys(cmcan.REJECT_KINDS, 0)


def test_rejected_frames_are_counted_and_never_acted_on(ship):
    sh, _ = ship
    assert sh.tick(sensor(0), OP) is not None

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
    cmd, hb = sh.tick(sensor(5), OP)
    assert cmd["payout_rate_cmd_umps"] == 5 * 20 + (670560 - 487680) * 3
    assert hb["crc"] == 1
    assert hb["dlc"] == 1
    assert hb["counter"] == 1 + 7 + 1  # skip after the CRC loss, the repeated tick, skip after the DLC loss
    assert hb["stale"] == 2  # Sync of ticks 1 and 2
    assert hb["range"] == 0 and hb["unknown"] == 0


def test_retransmitted_tick_answers_the_cached_command(ship, peer_ctrl):
    sh, ctrl = ship
    a = sh.tick(sensor(0), OP)
    b = sh.tick(sensor(0, tension_cn=1), OP)  # same seq, other values: not stepped again
    assert a[0] == b[0]


def test_out_of_order_tick_frames(ship):
    sh, _ = ship
    assert sh.tick(sensor(0), OP) is not None
    f = sh.frames(sensor(1), OP)
    # Sync first, data after it: the tick is incomplete at Sync time.
    sh.send([f[-1]] + f[:-1])
    assert sh.answer(1, timeout=0.5) is None
    cmd, hb = sh.tick(sensor(2), OP)
    assert cmd["seq"] == 2 and hb["stale"] == 1
