"""The firmware's C codec against the DBC as cantools reads it: every frame C
writes decodes with cantools to the same raw and physical values, every frame
cantools encodes decodes in C to the same values, over the signals' full
ranges and edges; out-of-range values are refused on both sides."""

import glob
import os
import random

import pytest

import cmcan

DB = cmcan.DB


def frames_of(reply):
    assert reply[0] == "OK", reply
    out = []
    for tok in reply[1:]:
        fid, hexdata = tok.split(":")
        out.append((int(fid, 16), bytes.fromhex(hexdata)))
    return out


def fmt(frames):
    return " ".join("%03X:%s" % (fid, data.hex().upper()) for fid, data in frames)


def signal(msg_name, sig_name):
    return DB.get_message_by_name(msg_name).get_signal_by_name(sig_name)


def raw_range(msg_name, sig_name):
    """The DBC's [min|max] in raw units."""
    s = signal(msg_name, sig_name)
    return round((s.minimum - s.offset) / s.scale), round((s.maximum - s.offset) / s.scale)


def edge_values(msg_name, sig_name, rng, n_random=3):
    lo, hi = raw_range(msg_name, sig_name)
    vals = {lo, hi, lo + 1, hi - 1, (lo + hi) // 2}
    if lo < 0 < hi:
        vals |= {0, -1, 1}
    vals |= {rng.randint(lo, hi) for _ in range(n_random)}
    return sorted(v for v in vals if lo <= v <= hi)


# every field of the signal table (0 unless named here), so a new signal is covered too
SENSOR_DEFAULT = dict({f: 0 for f in cmcan.SENSOR_FIELDS}, seq=0, tension_cn=31138, tension_valid=1, tension_fresh=1, scope_mm=487680,
                      ship_speed_mmps=2057, vehicle_depth_cm=15240, lateral_offset_dm=0)
OP_DEFAULT = dict({f: 0 for f in cmcan.OPERATOR_FIELDS}, op_seq=1, mode_request=1, override_scope=0, override_tension=0, fault_reset=0,
                  scope_goal_mm=670560, tension_goal_cn=31138, manual_payout_umps=0)
CMD_DEFAULT = dict({f: 0 for f in cmcan.COMMAND_FIELDS}, seq=0, payout_rate_cmd_umps=250000, vehicle_speed_cmd_umps=2057000, mode=1, status=0,
                   scope_goal_mm=670560, tension_goal_cn=31138)


def sim_cases():
    rng = random.Random(6)
    cases = []
    for field, (msg, sig) in list(cmcan.SENSOR_SIGNALS.items()) + list(cmcan.OPERATOR_SIGNALS.items()):
        for v in edge_values(msg, sig, rng):
            s, op = dict(SENSOR_DEFAULT), dict(OP_DEFAULT)
            (s if field in s else op)[field] = v
            cases.append((field, s, op))
    for seq in (0, 1, 15, 16, 65535, 65536, 2**31, 2**32 - 1):
        s = dict(SENSOR_DEFAULT, seq=seq)
        cases.append(("seq", s, dict(OP_DEFAULT)))
    return cases


def ps_line(s, op):
    return "PS " + " ".join(str(s[f]) for f in cmcan.SENSOR_FIELDS) + " " + " ".join(
        str(op[f]) for f in cmcan.OPERATOR_FIELDS)


@pytest.mark.parametrize("field,s,op", sim_cases())
def test_sim_frames_c_to_cantools(codec, field, s, op):
    frames = frames_of(codec.ask(ps_line(s, op)))
    assert [DB.get_message_by_frame_id(fid).name for fid, _ in frames] == cmcan.SIM_ORDER
    # Byte for byte what cantools + our E2E layer produce from the same values.
    assert frames == cmcan.sim_tick_frames(cmcan.Tx(), s, op)
    got = {}
    for fid, data in frames:
        assert len(data) == 8
        assert cmcan.e2e_ok(fid, data)
        msg = DB.get_message_by_frame_id(fid)
        raw = cmcan.decode(fid, data)
        phys = cmcan.decode(fid, data, scaling=True)
        assert raw[msg.name + "_Counter"] == 0
        if msg.name == "Sync":
            got["seq"] = raw["Sync_Seq"]
        else:
            assert raw[msg.name + "_SeqLo"] == s["seq"] & 0xF
        for f, (m, sig) in list(cmcan.SENSOR_SIGNALS.items()) + list(cmcan.OPERATOR_SIGNALS.items()):
            if m == msg.name:
                got[f] = raw[sig]
                sd = msg.get_signal_by_name(sig)
                assert phys[sig] == pytest.approx(raw[sig] * sd.scale + sd.offset, rel=1e-12, abs=1e-12)
    assert got == dict(s, **op)


@pytest.mark.parametrize("field,s,op", sim_cases())
def test_sim_frames_cantools_physical_to_c(codec, field, s, op):
    """cantools encodes from physical (SI) values; C decodes the raw integers."""
    tx = cmcan.Tx()
    frames = []
    groups = {}
    for f, (m, sig) in list(cmcan.SENSOR_SIGNALS.items()) + list(cmcan.OPERATOR_SIGNALS.items()):
        sd = signal(m, sig)
        groups.setdefault(m, {})[sig] = (s if f in s else op)[f] * sd.scale + sd.offset
    groups["Sync"] = {"Sync_Seq": s["seq"]}
    groups["SimParams"] = {"SimParamsDigest": 0}
    for n in cmcan.SIM_ORDER:
        frames.append(cmcan.encode(n, groups[n], tx.next(n), seq=s["seq"], scaling=True))
    reply = codec.ask("US " + fmt(frames))
    assert reply[0] == "TICK", reply
    assert [int(x) for x in reply[1:]] == [s[f] for f in cmcan.SENSOR_FIELDS] + [op[f] for f in cmcan.OPERATOR_FIELDS]


def cmd_cases():
    rng = random.Random(7)
    cases = []
    for field, (msg, sig) in cmcan.COMMAND_SIGNALS.items():
        for v in edge_values(msg, sig, rng):
            cases.append(dict(CMD_DEFAULT, **{field: v}))
    return cases


@pytest.mark.parametrize("cmd", cmd_cases())
def test_ctrl_frames_both_ways(codec, cmd):
    rej = [0, 1, 254, 255, 256, 10**6]
    reply = codec.ask("PC " + " ".join(str(cmd[f]) for f in cmcan.COMMAND_FIELDS) + " " + " ".join(map(str, rej)))
    frames = frames_of(reply)
    assert frames == cmcan.ctrl_tick_frames(cmcan.Tx(), cmd, rej)
    got, hb = cmcan.command_from_frames(frames)
    assert got.pop("watchdog") == 0
    assert got.pop("instance_id") == cmcan.DEFAULT_INSTANCE_ID and got.pop("params_digest") == 0
    assert got == cmd
    assert hb == dict(zip(cmcan.REJECT_KINDS, [min(r, 255) for r in rej]))
    # cantools -> C
    back = codec.ask("UC " + fmt(cmcan.ctrl_tick_frames(cmcan.Tx(), cmd, rej)))
    assert back[0] == "TICK", back
    assert [int(x) for x in back[1:1 + len(cmcan.COMMAND_FIELDS)]] == [cmd[f] for f in cmcan.COMMAND_FIELDS]
    assert [int(x) for x in back[2 + len(cmcan.COMMAND_FIELDS):]] == [min(r, 255) for r in rej]


@pytest.mark.parametrize("cmd", cmd_cases())
def test_ctrl_frames_cantools_physical_to_c(codec, cmd):
    """cantools encodes the controller's frames from physical (SI) values; C
    decodes the raw integers, and the bytes equal the raw-encoded frames."""
    rej = [0, 1, 17, 254, 255, 3]
    tx = cmcan.Tx()
    groups = {}
    for f, (m, sig) in cmcan.COMMAND_SIGNALS.items():
        sd = signal(m, sig)
        groups.setdefault(m, {})[sig] = cmd[f] * sd.scale + sd.offset
    groups["Heartbeat"] = {}
    groups["Identity"] = {"InstanceId": cmcan.DEFAULT_INSTANCE_ID}
    groups["NodeParams"] = {"NodeParamsDigest": 0}
    for sig, r in zip(cmcan.HEARTBEAT_SIGNALS, rej):
        sd = signal("Heartbeat", sig)
        groups["Heartbeat"][sig] = r * sd.scale + sd.offset
    frames = [cmcan.encode(n, groups[n], tx.next(n), seq=cmd["seq"], scaling=True) for n in cmcan.CTRL_ORDER]
    assert frames == cmcan.ctrl_tick_frames(cmcan.Tx(), cmd, rej)
    back = codec.ask("UC " + fmt(frames))
    assert back[0] == "TICK", back
    assert [int(x) for x in back[1:1 + len(cmcan.COMMAND_FIELDS)]] == [cmd[f] for f in cmcan.COMMAND_FIELDS]
    assert [int(x) for x in back[2 + len(cmcan.COMMAND_FIELDS):]] == rej


def bits_range(msg, sig):
    """What the signal's bits can hold, raw."""
    sd = signal(msg, sig)
    if sd.is_signed:
        return -(1 << (sd.length - 1)), (1 << (sd.length - 1)) - 1
    return 0, (1 << sd.length) - 1


# cm_io.h fields whose C type is exactly their signal's width (uint32_t seq
# and op_seq, uint16_t status and status_ext): they cannot hold a value outside it.
EXACT_WIDTH_FIELDS = ("seq", "op_seq", "status", "status_ext")


def out_of_range(signals):
    """(field, msg, sig, v, fits_bits) just outside each signal's range."""
    cases = []
    for field, (msg, sig) in signals:
        lo, hi = raw_range(msg, sig)
        bits_lo, bits_hi = bits_range(msg, sig)
        if field in EXACT_WIDTH_FIELDS:
            continue
        for v in (lo - 1, hi + 1):
            cases.append((field, msg, sig, v, bits_lo <= v <= bits_hi))
    return cases


def tampered(frames, order, msg, sig, v, seq):
    """frames with msg's signal sig set to v by a sender that ignores the DBC
    range (the raw value fits the bits, not the range)."""
    idx = order.index(msg)
    bad = dict(cmcan.decode(*frames[idx]))
    bad[sig] = v
    frames[idx] = cmcan.encode(msg, bad, 0, seq=seq, strict=False)
    return idx


@pytest.mark.parametrize("field,msg,sig,v,fits_bits", out_of_range(cmcan.COMMAND_SIGNALS.items()))
def test_cmd_out_of_range_refused_both_sides(codec, field, msg, sig, v, fits_bits):
    cmd = dict(CMD_DEFAULT, **{field: v})
    rej = [0] * 6
    assert codec.ask("PC " + " ".join(str(cmd[f]) for f in cmcan.COMMAND_FIELDS) + " " +
                     " ".join(map(str, rej))) == ["ERR", "range"]
    with pytest.raises(Exception):
        cmcan.ctrl_tick_frames(cmcan.Tx(), cmd, rej)  # cantools strict encoding
    if fits_bits:
        # The ship's C receiver rejects the frame and delivers no command.
        frames = cmcan.ctrl_tick_frames(cmcan.Tx(), CMD_DEFAULT, rej)
        idx = tampered(frames, cmcan.CTRL_ORDER, msg, sig, v, CMD_DEFAULT["seq"])
        assert codec.ask("UC " + fmt(frames)) == ["REJ", "range", str(idx)]


@pytest.mark.parametrize("field,msg,sig,v,fits_field",
                         out_of_range(list(cmcan.SENSOR_SIGNALS.items()) + list(cmcan.OPERATOR_SIGNALS.items())))
def test_out_of_range_refused_both_sides(codec, field, msg, sig, v, fits_field):
    s, op = dict(SENSOR_DEFAULT), dict(OP_DEFAULT)
    (s if field in s else op)[field] = v
    assert codec.ask(ps_line(s, op)) == ["ERR", "range"]
    with pytest.raises(Exception):
        cmcan.sim_tick_frames(cmcan.Tx(), s, op)  # cantools strict encoding
    if fits_field:
        # The C receiver rejects the frame and delivers no tick.
        frames = cmcan.sim_tick_frames(cmcan.Tx(), SENSOR_DEFAULT, OP_DEFAULT)
        idx = tampered(frames, cmcan.SIM_ORDER, msg, sig, v, 0)
        assert codec.ask("US " + fmt(frames)) == ["REJ", "range", str(idx)]


def test_corruptions_rejected_by_c(codec):
    good = cmcan.sim_tick_frames(cmcan.Tx(), SENSOR_DEFAULT, OP_DEFAULT)
    assert codec.ask("US " + fmt(good))[0] == "TICK"
    for i in range(len(good)):
        fid, data = good[i]
        for byte in range(8):
            for bit in range(8):
                bad = list(good)
                d = bytearray(data)
                d[byte] ^= 1 << bit
                bad[i] = (fid, bytes(d))
                # The CRC covers the ID and bytes 1..7: any single-bit error,
                # the counter's bits included, is a CRC error.
                assert codec.ask("US " + fmt(bad)) == ["REJ", "crc", str(i)], (i, byte, bit)
        short = list(good)
        short[i] = (fid, data[:7])
        assert codec.ask("US " + fmt(short)) == ["REJ", "dlc", str(i)]
    # Missing data frame: Sync finds the tick incomplete.
    assert codec.ask("US " + fmt(good[1:])) == ["REJ", "stale", str(len(good) - 2)]
    # Repeated frame (same counter) is refused.
    assert codec.ask("US " + fmt([good[0], good[0]])) == ["REJ", "counter", "1"]


# ---- the parameter digest: the README's canonical listing in Python against cm_params_digest ----
DIGEST_CONFIGS = sorted(glob.glob(os.path.join(cmcan.ROOT, "sim", "scenarios", "*.ini"))) + [
    os.path.join(cmcan.ROOT, "tests", "can", "data", "params_every_key.ini")]


@pytest.mark.parametrize("path", DIGEST_CONFIGS, ids=os.path.basename)
def test_digest_from_config_file_is_the_firmwares(codec, path):
    """tools/can/cmcan.py computes, from a config file alone, the digest the
    firmware computes for the parameters cm_config_load reads from it."""
    assert codec.ask("DG " + path) == ["DIGEST", "%08x" % cmcan.config_digest(path)]


def test_digest_test_vectors(codec, tmp_path):
    """The README's test vectors; each item and the table's shape count."""
    empty = tmp_path / "empty.ini"
    empty.write_text("")
    assert cmcan.config_digest(str(empty)) == 0xCB61D04D  # the defaults (CM_PARAMS_DEFAULT)
    assert codec.ask("DG %s" % empty) == ["DIGEST", "cb61d04d"]
    assert cmcan.config_digest(DIGEST_CONFIGS[-1]) == 0x580CC991  # params_every_key.ini
    items = cmcan.canonical_items(cmcan.params_from_config(str(empty)))
    assert len(items) == 21 + 5 + 7 + 5 + 1 + 35 + 35
    # one LSB in one item changes the digest (the C agrees)
    one = tmp_path / "one.ini"
    one.write_text("[controller]\nstale_periods = 6\n")
    assert codec.ask("DG %s" % one) == ["DIGEST", "%08x" % cmcan.config_digest(str(one))] != ["DIGEST", "cb61d04d"]
