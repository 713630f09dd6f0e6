"""The lockstep loop over real SocketCAN (vcan0): both links, byte-identical
to the in-process loop, a dead controller, candump record and replay."""

import hashlib
import os
import re
import subprocess
import sys
import time

import can

import cmcan

from conftest import BIN, END, START, Dump

PEER = os.path.join(BIN, "can_loop_peer")


def sha(text):
    return hashlib.sha256(text.encode()).hexdigest()


def test_lockstep_over_vcan_is_byte_identical_to_in_process(peer_ctrl, canif):
    # the reference first: under load it may take longer than the peer's idle exit
    ref = subprocess.run([PEER, "inproc", "--ticks", "300"], capture_output=True, text=True, check=True).stdout
    # 3 s between ticks before the controller end takes the run as over: a
    # busy guest can stall the simulator process for more than the 1.5 s it had
    ctrl = peer_ctrl("--idle-exit-ms", "3000")
    run = subprocess.run([PEER, "sim", "--can-if", canif, "--ticks", "300"], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    assert len(ref.splitlines()) == 300
    assert sha(run.stdout) == sha(ref)
    ctrl.wait(timeout=60)
    err = ctrl.stderr.read()
    assert ctrl.returncode == 0, err
    assert "steps=300" in err, err


def test_dead_controller_stops_the_run_naming_seq_and_peer(canif):
    t0 = time.monotonic()
    run = subprocess.run([PEER, "sim", "--can-if", canif, "--ticks", "5", "--timeout-ms", "100", "--retries", "2"],
                         capture_output=True, text=True, timeout=30)
    assert run.returncode == 1
    assert "no command for seq 0" in run.stderr and canif in run.stderr, run.stderr
    # Promptness is the message's: "after 3 sends" (a hang is the timeout's);
    # no wall-clock bound, which a busy machine would break.
    assert "after 3 sends 100 ms apart" in run.stderr, run.stderr


def test_missing_interface_is_a_clear_error():
    run = subprocess.run([PEER, "sim", "--can-if", "nocan7", "--ticks", "1"], capture_output=True, text=True)
    assert run.returncode == 1
    assert "no CAN interface 'nocan7'" in run.stderr


def test_candump_record_and_python_can_replay(peer_ctrl, canif, tmp_path):
    # candump records from its START marker to its END one (sent once both
    # peers exited): not from a fixed sleep to one, which a busy guest
    # outlasts at either end. A resend (load) records its tick again, so the
    # counts follow the simulator's retransmissions.
    dump = Dump(canif)
    try:
        dump.mark(START)
        ctrl = peer_ctrl("--idle-exit-ms", "3000")
        run = subprocess.run([PEER, "sim", "--can-if", canif, "--ticks", "20"], capture_output=True, text=True,
                             timeout=60)
        assert run.returncode == 0, run.stderr
        ctrl.wait(timeout=60)
        dump.mark(END)
    finally:
        dump.stop()
    first, last = dump.between()
    log = tmp_path / "run.log"
    log.write_text("".join(dump.lines[first:last]))
    resent = int(re.search(r"retransmissions=(\d+)", run.stderr)[1])
    msgs = list(can.CanutilsLogReader(str(log)))
    assert len(msgs) == (20 + resent) * (len(cmcan.SIM_ORDER) + len(cmcan.CTRL_ORDER))
    assert all(cmcan.e2e_ok(m.arbitration_id, bytes(m.data)) for m in msgs)
    sync_id = cmcan.DB.get_message_by_name("Sync").frame_id
    seqs = [cmcan.decode(m.arbitration_id, bytes(m.data))["Sync_Seq"] for m in msgs if m.arbitration_id == sync_id]
    assert sorted(set(seqs)) == list(range(20)) and seqs == sorted(seqs) and len(seqs) == 20 + resent
    # Every controller frame (WinchVehicleCmd, GoalsInForce, Status), in order;
    # Heartbeat's reject counts are this run's own, not compared.
    answer_ids = [cmcan.DB.get_message_by_name(n).frame_id for n in cmcan.CTRL_ORDER if n != "Heartbeat"]
    recorded = [cmcan.decode(m.arbitration_id, bytes(m.data)) for m in msgs if m.arbitration_id in answer_ids]
    assert len(recorded) == (20 + resent) * len(answer_ids)

    # Replay the ship's half of the log into a fresh controller: it steps the
    # same 20 ticks and answers exactly what was recorded.
    ctrl = peer_ctrl("--idle-exit-ms", "3000")
    bus = can.Bus(interface="socketcan", channel=canif,
                  can_filters=[{"can_id": i, "can_mask": 0x7FF, "extended": False} for i in answer_ids])
    try:
        for m in msgs:
            if m.arbitration_id in cmcan.SIM_IDS:
                bus.send(can.Message(arbitration_id=m.arbitration_id, data=m.data, is_extended_id=False))
        answers = []
        while len(answers) < len(recorded):
            r = bus.recv(60.0)  # only ends a replay that stopped: a busy guest may answer late
            assert r is not None, "replayed run sent only %d answer frames" % len(answers)
            answers.append(cmcan.decode(r.arbitration_id, bytes(r.data)))
    finally:
        bus.shutdown()
    assert sum(1 for a in recorded if "Status_Seq" in a) == 20 + resent
    strip = [{k: v for k, v in a.items() if not k.endswith(("_CRC", "_Counter"))} for a in answers]
    assert strip == [{k: v for k, v in a.items() if not k.endswith(("_CRC", "_Counter"))} for a in recorded]
    ctrl.wait(timeout=60)
    assert "steps=20" in ctrl.stderr.read()


def test_harness_as_controller_against_the_ship_link(canif):
    """tools/can/can_harness.py's controller (run in this process: a second Python
    would spend most of the test importing python-can and cantools over 9p).
    Its bus is open before the simulator starts, and it answers until the run
    ended, not until an idle time a busy guest can outlast."""
    import threading

    import can_harness

    c = can_harness.Controller(canif)
    stop = threading.Event()
    harness = threading.Thread(target=c.run, args=(0.2, stop), daemon=True)
    harness.start()
    try:
        run = subprocess.run([PEER, "sim", "--can-if", canif, "--ticks", "10", "--timeout-ms", "1000"],
                             capture_output=True, text=True, timeout=60)
        assert run.returncode == 0, run.stderr
        lines = [ln.split(",") for ln in run.stdout.splitlines()]
        assert [int(ln[0]) for ln in lines] == list(range(10))
        # The harness holds the winch and sets the vehicle to ship speed.
        assert all(int(ln[3]) == 0 and int(ln[4]) == 2057 * 1000 and int(ln[5]) == 0 for ln in lines)
    finally:
        stop.set()
        harness.join(timeout=20)
        c.close()
    # every tick answered (a resend answered again)
    assert c.answered >= 10
