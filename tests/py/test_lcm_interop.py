"""The C types of Debian's lcm-gen 1.3.1 and the Python types of the pinned
PyPI lcm (1.5.3) are the same wire format: same fingerprints, and every type
survives a round trip Python -> C (decode, re-encode) -> Python over udpm."""
import select
import subprocess
import time

import lcm
import pytest

from conftest import BUILD
import cablemgr

ECHO = BUILD / "tests" / "lcm_interop_echo"


def sample_messages():
    op = cablemgr.operator_t()
    op.op_seq = 4294967295
    op.mode_request = 2
    op.override_scope = 1
    op.override_tension = 0
    op.fault_reset = 1
    op.scope_goal_mm = 670560
    op.tension_goal_cn = -31137
    op.manual_payout_umps = -762000

    s = cablemgr.sensor_t()
    s.run_id = -0x0123456789ABCDEF
    s.seq = 4294967295
    s.sim_time_us = 123456789012
    s.params_digest = 0xFFFFFFFF
    s.tension_cn = 16777215
    s.tension_valid = 1
    s.tension_fresh = 0
    s.scope_mm = 8388607
    s.ship_speed_mmps = -32768
    s.vehicle_depth_cm = 65535
    s.lateral_offset_dm = 32767
    s.op = op

    c = cablemgr.command_t()
    c.run_id = 7
    c.seq = 42
    c.instance_id = 0xFEDCBA98
    c.params_digest = 0x01234567
    c.watchdog = 1
    c.payout_rate_cmd_umps = -8388608
    c.vehicle_speed_cmd_umps = 8388607
    c.mode = 3
    c.status = 65535
    c.scope_goal_mm = 487680
    c.tension_goal_cn = 31138

    st = cablemgr.state_t()
    st.run_id = 7
    st.seq = 42
    st.t_s = 4.2
    st.n_nodes = 5
    st.node_x_m = [0.0, -1.5, -3.25, 1e-300, 2.5e6]
    st.node_y_m = [0.0, 0.1, -0.2, 0.3, -0.4]
    st.node_z_m = [-0.5, -10.0, -20.0, -30.0, -40.0]
    st.lambda_n = [311.0, -0.0, 1.0 / 3.0]
    st.constraint_error_m = 1.25e-9
    st.lambda_iterations = 17
    st.scope_m = 487.68
    st.payout_rate_mps = -1.0 / 7.0
    st.uuv_z_m = -152.4
    st.mode = 3
    st.status = 65535
    return {"sensor_t": s, "command_t": c, "operator_t": op, "state_t": st}


def test_fingerprints_and_round_trip(lcm_url):
    msgs = sample_messages()
    lc = lcm.LCM(lcm_url)
    echoed = {}

    def on_echo(channel, data):
        echoed[channel] = data

    for name in msgs:
        lc.subscribe(f"INTEROP_{name.upper()[:-2]}_ECHO", on_echo)

    peer = subprocess.Popen(
        [str(ECHO), lcm_url, str(len(msgs)), "60000"],  # it exits on the last message: a hang guard
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        c_hashes = {}
        for line in peer.stdout:
            if line.strip() == "ready":
                break
            name, h = line.split()
            c_hashes[name] = int(h, 16)
        # Same fingerprint from both generators.
        for name, msg in msgs.items():
            py_hash = int.from_bytes(type(msg)._get_packed_fingerprint(), "big")
            assert c_hashes[name] == py_hash, name

        # the peer's socket is in the group before it prints "ready"
        for name, msg in msgs.items():
            lc.publish(f"INTEROP_{name.upper()[:-2]}", msg.encode())
        t0 = time.monotonic()
        while len(echoed) < len(msgs):  # every echo, however late: 60 s is a hang guard
            assert time.monotonic() - t0 < 60, (sorted(echoed), peer.poll())
            if select.select([lc.fileno()], [], [], 0.2)[0]:
                lc.handle()
        assert peer.wait(timeout=60) == 0, peer.stderr.read()
    finally:
        if peer.poll() is None:
            peer.kill()
            peer.wait()

    for name, msg in msgs.items():
        data = echoed.get(f"INTEROP_{name.upper()[:-2]}_ECHO")
        assert data is not None, f"no echo of {name}"
        # Byte-identical after a C decode + encode, and decodes back equal.
        assert data == msg.encode(), name
        back = type(msg).decode(data)
        for field in msg.__slots__:
            if field == "op":
                continue
            got, want = getattr(back, field), getattr(msg, field)
            if isinstance(want, (list, tuple)):
                got, want = list(got), list(want)
            assert got == want, (name, field)
    assert cablemgr.sensor_t.decode(echoed["INTEROP_SENSOR_ECHO"]).op.op_seq == 4294967295


def test_c_peer_rejects_corrupt_fingerprint(lcm_url):
    """A message whose fingerprint does not match is not delivered to the C
    handler: it is counted as undecodable, and the good message sent after
    it (which ends the peer's wait, not a timeout) is the one it heard."""
    lc = lcm.LCM(lcm_url)
    peer = subprocess.Popen([str(ECHO), lcm_url, "1", "60000"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        for line in peer.stdout:
            if line.strip() == "ready":
                break
        data = bytearray(sample_messages()["sensor_t"].encode())
        data[0] ^= 0xFF
        lc.publish("INTEROP_SENSOR", bytes(data))
        lc.publish("INTEROP_COMMAND", sample_messages()["command_t"].encode())  # after it on the one socket
        assert peer.wait(timeout=60) == 0  # a hang guard: it exits on the good message
        assert "heard 1 of 1 messages (1 undecodable)" in peer.stderr.read()
    finally:
        if peer.poll() is None:
            peer.kill()
            peer.wait()
