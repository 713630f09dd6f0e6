"""The lockstep loop over real SocketCAN (vcan0): both links, byte-identical
to the in-process loop, a dead controller, candump record and replay."""

import hashlib
import os
import signal
import subprocess
import sys
import time

import can

import cmcan

from conftest import BIN

PEER = os.path.join(BIN, "can_loop_peer")


def sha(text):
    return hashlib.sha256(text.encode()).hexdigest()


def test_lockstep_over_vcan_is_byte_identical_to_in_process(peer_ctrl, canif):
    # the reference first: under load it may take longer than the peer's idle exit
    ref = subprocess.run([PEER, "inproc", "--ticks", "300"], capture_output=True, text=True, check=True).stdout
    ctrl = peer_ctrl("--idle-exit-ms", "1500")
    run = subprocess.run([PEER, "sim", "--can-if", canif, "--ticks", "300"], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    assert len(ref.splitlines()) == 300
    assert sha(run.stdout) == sha(ref)
    ctrl.wait(timeout=10)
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
    log = tmp_path / "run.log"
    with open(log, "w") as out:
        dump = subprocess.Popen(["candump", "-L", canif], stdout=out)
        time.sleep(0.5)
        ctrl = peer_ctrl("--idle-exit-ms", "1000")
        run = subprocess.run([PEER, "sim", "--can-if", canif, "--ticks", "20"], capture_output=True, text=True,
                             timeout=60)
        assert run.returncode == 0, run.stderr
        ctrl.wait(timeout=10)
        time.sleep(0.3)
        dump.send_signal(signal.SIGINT)
        dump.wait(timeout=5)
    msgs = list(can.CanutilsLogReader(str(log)))
    assert len(msgs) == 20 * (len(cmcan.SIM_ORDER) + len(cmcan.CTRL_ORDER))
    assert all(cmcan.e2e_ok(m.arbitration_id, bytes(m.data)) for m in msgs)
    sync_id = cmcan.DB.get_message_by_name("Sync").frame_id
    seqs = [cmcan.decode(m.arbitration_id, bytes(m.data))["Sync_Seq"] for m in msgs if m.arbitration_id == sync_id]
    assert seqs == list(range(20))
    # Every controller frame (WinchVehicleCmd, GoalsInForce, Status), in order;
    # Heartbeat's reject counts are this run's own, not compared.
    answer_ids = [cmcan.DB.get_message_by_name(n).frame_id for n in cmcan.CTRL_ORDER if n != "Heartbeat"]
    recorded = [cmcan.decode(m.arbitration_id, bytes(m.data)) for m in msgs if m.arbitration_id in answer_ids]
    assert len(recorded) == 20 * len(answer_ids)

    # Replay the ship's half of the log into a fresh controller: it steps the
    # same 20 ticks and answers exactly what was recorded.
    ctrl = peer_ctrl("--idle-exit-ms", "1000")
    time.sleep(0.5)
    bus = can.Bus(interface="socketcan", channel=canif,
                  can_filters=[{"can_id": i, "can_mask": 0x7FF, "extended": False} for i in answer_ids])
    try:
        for m in msgs:
            if m.arbitration_id in cmcan.SIM_IDS:
                bus.send(can.Message(arbitration_id=m.arbitration_id, data=m.data, is_extended_id=False))
        answers = []
        while len(answers) < len(recorded):
            r = bus.recv(3.0)
            assert r is not None, "replayed run sent only %d answer frames" % len(answers)
            answers.append(cmcan.decode(r.arbitration_id, bytes(r.data)))
    finally:
        bus.shutdown()
    assert sum(1 for a in recorded if "Status_Seq" in a) == 20
    strip = [{k: v for k, v in a.items() if not k.endswith(("_CRC", "_Counter"))} for a in answers]
    assert strip == [{k: v for k, v in a.items() if not k.endswith(("_CRC", "_Counter"))} for a in recorded]
    ctrl.wait(timeout=10)
    assert "steps=20" in ctrl.stderr.read()


def test_harness_as_controller_against_the_ship_link(canif, capsys):
    """tools/can/can_harness.py's controller (run in this process: a second Python
    would spend most of the test importing python-can and cantools over 9p)."""
    import threading

    import can_harness

    harness = threading.Thread(target=can_harness.controller, args=(canif, 2.0), daemon=True)
    harness.start()
    try:
        time.sleep(0.5)  # its bus is open
        run = subprocess.run([PEER, "sim", "--can-if", canif, "--ticks", "10", "--timeout-ms", "1000"],
                             capture_output=True, text=True, timeout=60)
        assert run.returncode == 0, run.stderr
        lines = [ln.split(",") for ln in run.stdout.splitlines()]
        assert [int(ln[0]) for ln in lines] == list(range(10))
        # The harness holds the winch and sets the vehicle to ship speed.
        assert all(int(ln[3]) == 0 and int(ln[4]) == 2057 * 1000 and int(ln[5]) == 0 for ln in lines)
    finally:
        harness.join(timeout=20)
    assert "answered 10 ticks" in capsys.readouterr().err
