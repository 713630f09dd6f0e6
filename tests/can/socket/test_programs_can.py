"""cablesim and cablemgr-node as two real processes over real SocketCAN."""

import os
import re
import signal
import subprocess
import sys
import time

import can

import cmcan

from conftest import CABLESIM, NODE, ROOT, sha, start_node, stop_node

sys.path.insert(0, os.path.join(ROOT, "tests", "common"))
from short_scenarios import short_3d  # noqa: E402

# Station keeping starts from a straight cable, not from the steady-state
# relaxation the deployment case runs first (2 s on the host at n = 10, many
# times that in the emulated guest): every property tested here (lockstep,
# faults, identity, real time) is the same for any scenario.
SCEN = os.path.join(ROOT, "sim", "scenarios", "stationkeep.ini")
SHORT_S = "10"  # simulated seconds: 101 ticks
STALE_PERIODS = 5  # the firmware's default stale_periods (cm_params_default)
CM_ST_TENSION_STALE = 1 << 1  # cm_status.h
CM_ST_SAFE_HOLD = 1 << 12


# n = 10 rods: the property under test does not depend on n, and each step
# costs less under emulation.
N_RODS = ["--n", "10"]


def sim(out, *args, timeout=400):
    return subprocess.run([CABLESIM, "run", SCEN, "--out", str(out), "--quiet", *N_RODS, *args],
                          capture_output=True, text=True, timeout=timeout)


def sim_bg(out, *args, **kw):
    return subprocess.Popen([CABLESIM, "run", SCEN, "--out", str(out), "--quiet", *N_RODS, *args], **kw)


def wait_rows(csv, n, timeout=300):
    """Waits until the run wrote n ticks (the initial steady state comes first)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if csv.exists() and len(csv.read_text().splitlines()) > n:
            return
        time.sleep(0.1)
    raise AssertionError("%s: fewer than %d ticks after %d s" % (csv, n, timeout))


def test_cablesim_over_can_is_byte_identical_to_inproc(canif, tmp_path):
    ref = tmp_path / "inproc"
    r = sim(ref, "--duration", SHORT_S)
    assert r.returncode == 0, r.stderr
    node = start_node(canif)
    try:
        out = tmp_path / "can"
        r = sim(out, "--duration", SHORT_S, "--transport", "can", "--can-if", canif)
        assert r.returncode == 0, r.stderr
    finally:
        log = stop_node(node)
    assert sha(out / "timeseries.csv") == sha(ref / "timeseries.csv")
    assert sha(out / "shapes.csv") == sha(ref / "shapes.csv")
    # Each send of a tick reaches the node whole: a resend (an answer later
    # than the timeout, which a busy guest causes) is one more tick received,
    # answered from the node's cache; nothing is rejected either way.
    m = re.search(r"CAN \S+: 101 ticks, \d+ frames sent, \d+ received, (\d+) retransmissions, 0 rejected", r.stderr)
    assert m, r.stderr
    assert "%d ticks received" % (101 + int(m[1])) in log, log
    assert re.search(r"rejected frames: dlc 0, crc 0, counter 0, range 0, stale 0, unknown 0", log), log


def test_3d_runs_over_can_are_byte_identical_to_inproc(canif, tmp_path):
    """A turn (headings and lateral offsets in the sensor frames) and a seeded
    sea (the tension the waves make) over SocketCAN, as in process."""
    for name in ("turn90", "seastate4"):
        scen = short_3d(name, tmp_path)
        args = ["run", str(scen), "--quiet", *N_RODS, "--duration", SHORT_S]
        r = subprocess.run([CABLESIM, *args, "--out", str(tmp_path / name / "inproc")], capture_output=True,
                           text=True, timeout=400)
        assert r.returncode == 0, r.stderr
        node = start_node(canif)
        try:
            r = subprocess.run([CABLESIM, *args, "--out", str(tmp_path / name / "can"), "--transport", "can",
                                "--can-if", canif], capture_output=True, text=True, timeout=400)
            assert r.returncode == 0, r.stderr
        finally:
            stop_node(node)
        assert sha(tmp_path / name / "can" / "timeseries.csv") == sha(tmp_path / name / "inproc" / "timeseries.csv")


# The sea case with the tension mode (seastate4_ahc.ini, n = 50, the node
# holding its parameters) over SocketCAN: test_sea_can.py, 15 s of it (60 s
# took 68.8 s in the emulated guest).


def test_controller_killed_mid_run(canif, tmp_path):
    node = start_node(canif)
    out = tmp_path / "killed"
    p = sim_bg(out, "--duration", "600", "--transport", "can", "--can-if", canif, "--can-timeout-ms", "300",
               "--can-silence-ms", "1200", stderr=subprocess.PIPE, text=True)
    try:
        wait_rows(out / "timeseries.csv", 20)
        node.kill()
        t_kill = time.monotonic()
        node.wait()
        _, err = p.communicate(timeout=30)
        elapsed = time.monotonic() - t_kill
    finally:
        p.kill()
        p.wait()
    assert p.returncode == 1
    m = re.search(r"no command for seq (\d+) from the controller on CAN " + canif + " after 4 sends 300 ms apart",
                  err)
    assert m, err
    # gave up after its 4 sends (the message), not by a wall-clock bound a busy machine breaks
    print("cablesim gave up %.2f s after the kill" % elapsed)
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert len(rows) - 1 == int(m.group(1)), "rows up to the last answered tick, flushed"


def test_sigint_while_waiting_for_a_paused_controller(canif, tmp_path):
    """Ctrl-C while cablesim waits on CAN for a (paused) node: a clean stop
    (130, INTERRUPTED, every logged row complete), not a lost-controller error
    after the retries (2 sends of 5 s here)."""
    node = start_node(canif)
    out = tmp_path / "sigint"
    p = sim_bg(out, "--duration", "600", "--transport", "can", "--can-if", canif, "--can-timeout-ms", "5000",
               stderr=subprocess.PIPE, text=True)
    try:
        wait_rows(out / "timeseries.csv", 20)
        node.send_signal(signal.SIGSTOP)
        time.sleep(0.3)
        p.send_signal(signal.SIGINT)
        t_int = time.monotonic()
        _, err = p.communicate(timeout=60)
        elapsed = time.monotonic() - t_int
    finally:
        p.kill()
        p.wait()
        node.send_signal(signal.SIGCONT)
        stop_node(node)
    assert p.returncode == 130, err
    assert "no command for seq" not in err, err
    # stopped by the signal, not after its 2 sends of 5 s: rc 130 and no
    # lost-controller error say so (no wall-clock bound: load stretches it)
    print("cablesim stopped %.2f s after SIGINT" % elapsed)
    summary = (out / "summary.txt").read_text()
    m = re.search(r"INTERRUPTED by SIGINT at t = ([0-9.]+) s", summary)
    assert m, summary
    rows = (out / "timeseries.csv").read_text().split("\n")
    assert rows[-1] == ""
    columns = len(rows[0].split(","))  # the planar 18 and the 3-D ones after them
    assert columns >= 18
    rows = rows[1:-1]
    assert all(len(r.split(",")) == columns for r in rows)
    assert len(rows) == round(float(m.group(1)) / 0.1) + 1


def test_simulator_stops_node_holds_winch(canif, tmp_path):
    """Samples stop (the simulator is killed): after stale_ms the node sends
    watchdog commands (flagged, never taken for an answer) every period, and
    within STALE_PERIODS of them the winch is held (payout 0, stale and
    safe-hold bits) and stays held. Times are the kernel's receive stamps of
    the frames on the bus (SO_TIMESTAMP), not when this test got to read
    them: a test descheduled on a busy machine reads a backlog at once."""
    stale_ms = 300
    node = start_node(canif, "--stale-ms", str(stale_ms))
    bus = can.Bus(interface="socketcan", channel=canif,
                  can_filters=[{"can_id": cmcan.DB.get_message_by_name(n).frame_id, "can_mask": 0x7FF,
                                "extended": False} for n in cmcan.CTRL_ORDER + cmcan.SIM_ORDER])
    p = sim_bg(tmp_path / "k", "--duration", "600", "--transport", "can", "--can-if", canif,
               stderr=subprocess.DEVNULL)
    try:
        wait_rows(tmp_path / "k" / "timeseries.csv", 10)
        assert p.poll() is None
        p.kill()
        p.wait()
        t_quiet, t_gone = time.monotonic(), time.time()  # the kernel's stamps are wall-clock time
        frames, watchdog, last_sample_ts, past_kill = [], [], None, False
        # Until enough watchdog commands came after the kill, not for a fixed
        # time: a busy machine delays them, it must not fail the test (the limit
        # only ends a test whose node never sends them).
        while (len(watchdog) < STALE_PERIODS + 2 or not past_kill) and time.monotonic() - t_quiet < 60:
            m = bus.recv(0.2)
            if m is None:
                continue
            past_kill = past_kill or m.timestamp > t_gone
            if m.arbitration_id in cmcan.SIM_IDS:
                # The simulator's last frame so far (the bus was read from the
                # start, in order): watchdog commands before it answered a stall
                # of the running simulator longer than stale_ms (a busy guest:
                # 1.9 s, seen), which the node must meet the same way; the
                # properties below are of the silence after its last frame.
                last_sample_ts = m.timestamp
                watchdog = []
                continue
            frames.append((m.arbitration_id, bytes(m.data)))
            if cmcan.DB.get_message_by_frame_id(m.arbitration_id).name == "Status":
                cmd, _ = cmcan.command_from_frames(frames[-(len(cmcan.CTRL_ORDER) - 1):])
                if cmd["watchdog"]:
                    watchdog.append((m.timestamp, cmd))
    finally:
        p.kill()
        p.wait()
        bus.shutdown()
        log = stop_node(node)
    assert len(watchdog) >= STALE_PERIODS + 2, log
    # never before stale_ms after the last sample (load only delays it)
    assert last_sample_ts is not None
    assert watchdog[0][0] - last_sample_ts >= stale_ms / 1000 - 0.15, watchdog[0][0] - last_sample_ts
    held = [i for i, (_, c) in enumerate(watchdog) if c["payout_rate_cmd_umps"] == 0
            and c["status"] & CM_ST_SAFE_HOLD and c["status"] & CM_ST_TENSION_STALE]
    assert held and held[0] < STALE_PERIODS, [(c["payout_rate_cmd_umps"], hex(c["status"])) for _, c in watchdog]
    assert all(c["payout_rate_cmd_umps"] == 0 for _, c in watchdog[held[0]:])
    # one per period, not faster (a lower bound: load only stretches the gaps)
    gaps = sorted(b[0] - a[0] for a, b in zip(watchdog, watchdog[1:]))
    assert gaps[len(gaps) // 2] > 0.05
    assert re.search(r"stale sensors: no sample for \d+ ms after seq \d+", log), log


def test_realtime_against_free_running_node(canif, tmp_path):
    node = start_node(canif, "--free-run")
    try:
        t0 = time.monotonic()
        r = sim(tmp_path / "rt", "--duration", "3", "--transport", "can", "--can-if", canif, "--realtime")
        wall = time.monotonic() - t0
    finally:
        log = stop_node(node)
    assert r.returncode == 0, r.stderr
    m = re.search(r"realtime: (\d+) ticks of 100 ms: commands on time (\d+), late (\d+), missing (\d+), "
                  r"rejected frames (\d+); overruns (\d+)", r.stderr)
    assert m, r.stderr
    ticks, on_time, late, missing, rejected, overruns = map(int, m.groups())
    print("realtime report:", m.group(0))
    # What real time must guarantee, whatever the machine's load: every tick
    # is counted once, on time or missing (a late answer is counted late
    # besides); nothing the node sent is rejected; the node answered at all.
    # How many answers are on time depends on the load (each miss counted), so
    # no share of them is asserted.
    assert ticks == 31
    assert on_time + missing == ticks
    assert on_time + late >= 1, r.stderr
    assert rejected == 0
    # Paced: no tick before its time (a lower bound; load only lengthens it).
    assert wall >= 3.0
    loop_s = float(re.search(r"Wall time ([0-9.]+) s", (tmp_path / "rt" / "summary.txt").read_text()).group(1))
    assert loop_s >= 2.9, loop_s
    assert "free-running" in log
    rows = (tmp_path / "rt" / "timeseries.csv").read_text().splitlines()
    assert len(rows) == 32


def test_realtime_without_controller_holds_safe_and_counts_missing(canif, tmp_path):
    r = sim(tmp_path / "rt0", "--duration", "1", "--transport", "can", "--can-if", canif, "--realtime")
    assert r.returncode == 0, r.stderr
    assert re.search(r"commands on time 0, late 0, missing 11", r.stderr), r.stderr
    # The one safe command of the core (cm_safe_command), the same as the
    # firmware's own: winch held, mode OFF, SAFE_HOLD, no goals. (The link's
    # own copy had status 0 and the scope as its goal.)
    rows = (tmp_path / "rt0" / "timeseries.csv").read_text().splitlines()
    cols = rows[0].split(",")
    for line in rows[1:]:
        v = line.split(",")
        assert float(v[cols.index("payout_rate_cmd_mps")]) == 0 and v[cols.index("mode")] == "0", line
        assert int(v[cols.index("status")]) & CM_ST_SAFE_HOLD and float(v[cols.index("scope_cmd_m")]) == 0, line


def test_command_lines_validated(canif, tmp_path):
    r = subprocess.run([NODE, "--transport", "can"], capture_output=True, text=True)
    assert r.returncode == 2 and "needs --can-if" in r.stderr
    r = subprocess.run([NODE, "--transport", "lcm", "--can-if", canif], capture_output=True, text=True)
    assert r.returncode == 2 and "only applies to --transport can" in r.stderr
    r = subprocess.run([NODE, "--transport", "can", "--can-if", "nocan7"], capture_output=True, text=True)
    assert r.returncode == 1 and "no CAN interface 'nocan7'" in r.stderr
    r = sim(tmp_path / "x", "--transport", "can")
    assert r.returncode == 1 and "needs --can-if" in r.stderr
    r = sim(tmp_path / "x", "--realtime")
    assert r.returncode == 2 and "does not apply" in r.stderr


CAN_ERR_CRTL = 0x00000004  # linux/can/error.h: controller problem (not fatal)
CAN_ERR_BUSOFF = 0x00000040  # controller went bus-off (fatal for the loop)


def send_error_frame(canif, err_class):
    """An error frame (CAN_ERR_FLAG | err_class) on the bus, as a controller's
    driver would deliver it to every raw socket with an error filter."""
    with can.Bus(interface="socketcan", channel=canif) as bus:
        bus.send(can.Message(arbitration_id=err_class, is_error_frame=True, is_extended_id=False, dlc=8,
                             data=bytes(8)))


def test_error_frames_reported_and_bus_off_stops_both(canif, tmp_path):
    """A controller error frame is reported by both ends and the run goes on;
    a bus-off error frame stops both, each saying so."""
    node = start_node(canif)
    out = tmp_path / "busoff"
    p = sim_bg(out, "--duration", "600", "--transport", "can", "--can-if", canif, stderr=subprocess.PIPE, text=True)
    try:
        wait_rows(out / "timeseries.csv", 10)
        send_error_frame(canif, CAN_ERR_CRTL)
        rows_before = len((out / "timeseries.csv").read_text().splitlines())
        wait_rows(out / "timeseries.csv", rows_before + 5)  # still running after a non-fatal error
        assert p.poll() is None and node.poll() is None
        send_error_frame(canif, CAN_ERR_BUSOFF)
        _, err = p.communicate(timeout=60)
        node.wait(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
        log = stop_node(node)
    assert p.returncode == 1, err
    assert re.search(r"cablesim: CAN error frame 0x00000004 controller on " + canif, err), err
    assert re.search(r"cablesim: CAN %s: CAN error frame 0x00000040 bus-off, stopping" % canif, err), err
    assert node.returncode != 0, log
    assert re.search(r"cablemgr-node: CAN error frame 0x00000004 controller on " + canif, log), log
    assert re.search(r"cablemgr-node: CAN error frame 0x00000040 bus-off on " + canif, log), log
    assert re.search(r"cablemgr-node: CAN %s: CAN error frame 0x00000040 bus-off, stopping" % canif, log), log
    assert re.search(r"error frames 2\n", log), log
    summary = (out / "summary.txt").read_text()
    assert "bus-off" in summary, summary


def test_realtime_counts_and_holds_the_latest_valid_command(canif, tmp_path):
    """The harness as controller answers each tick k with payout (k+1) mm/s,
    except: tick 10 with a corrupted WinchVehicleCmd, tick 20 only after tick
    21 is sent (late), tick 25 with a command for a tick never sent (future),
    ticks 30..37 not at all. The run must count each, and every CSV row must
    carry the newest valid command it had, never a rejected one, and the safe
    command once the newest is more than 5 periods old."""
    import threading

    corrupt_k, late_k, future_k, silent = 10, 20, 25, range(30, 38)
    bad_payout = {"corrupt": 777000, "future": 888000}
    stop = threading.Event()
    sent_valid = []

    def payout(k):
        return (k + 1) * 1000

    # Open before the run starts (a real-time run does not wait for it), and
    # read until the run's last Sync is taken, not for a fixed time after it.
    bus = can.Bus(interface="socketcan", channel=canif,
                  can_filters=[{"can_id": i, "can_mask": 0x7FF, "extended": False} for i in cmcan.SIM_IDS])
    last_taken = threading.Event()

    def controller():
        tx = cmcan.Tx()
        held, pending = {}, None

        def send(cmd):
            # a scripted controller: echoes the simulator's parameter digest
            for fid, data in cmcan.ctrl_tick_frames(tx, cmd, params_digest=held["SimParams"]["SimParamsDigest"]):
                bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))

        try:
            while not stop.is_set():
                m = bus.recv(0.2)
                if m is None:
                    continue
                fid, data = m.arbitration_id, bytes(m.data)
                msg = cmcan.DB.get_message_by_frame_id(fid)
                held[msg.name] = cmcan.decode(fid, data)
                if msg.name != "Sync":
                    continue
                k = held["Sync"]["Sync_Seq"]
                if k == 40:
                    last_taken.set()
                w = held.get("SensorWinch", {})
                cmd = dict(seq=k, payout_rate_cmd_umps=payout(k), vehicle_speed_cmd_umps=w.get("ShipSpeedMmps", 0) * 1000,
                           mode=0, status=0, scope_goal_mm=w.get("ScopeMm", 0), tension_goal_cn=0)
                if pending is not None:
                    send(pending)
                    pending = None
                if k in silent:
                    continue
                if k == late_k:
                    pending = cmd
                    sent_valid.append(k)
                elif k == future_k:
                    send(dict(cmd, seq=k + 50, payout_rate_cmd_umps=bad_payout["future"]))
                elif k == corrupt_k:
                    frames = cmcan.ctrl_tick_frames(tx, dict(cmd, payout_rate_cmd_umps=bad_payout["corrupt"]),
                                                    params_digest=held["SimParams"]["SimParamsDigest"])
                    fid, data = frames[0]
                    frames[0] = (fid, bytes([data[0] ^ 0x5A]) + data[1:])  # bad CRC
                    # The frame never counted: the next WinchVehicleCmd reuses its counter.
                    tx.counter["WinchVehicleCmd"] = (tx.counter["WinchVehicleCmd"] - 1) & 0x0F
                    for f in frames:
                        bus.send(can.Message(arbitration_id=f[0], data=f[1], is_extended_id=False))
                else:
                    send(cmd)
                    sent_valid.append(k)
        finally:
            bus.shutdown()

    th = threading.Thread(target=controller, daemon=True)
    th.start()
    r = None
    try:
        r = sim(tmp_path / "rtc", "--duration", "4", "--transport", "can", "--can-if", canif, "--realtime")
    finally:
        last_taken.wait(60 if r is not None and r.returncode == 0 else 0)
        stop.set()
        th.join(timeout=5)
    assert r.returncode == 0, r.stderr
    m = re.search(r"realtime: (\d+) ticks of 100 ms: commands on time (\d+), late (\d+), missing (\d+), "
                  r"rejected frames (\d+); overruns (\d+) \(worst ([0-9.]+) ms\); future-seq commands (\d+), "
                  r"ticks on the safe command after 5 periods without a newer one (\d+)", r.stderr)
    assert m, r.stderr
    print("realtime report:", m.group(0))
    ticks, on_time, late, missing, rejected, overruns = map(int, m.groups()[:6])
    worst = float(m.group(7))
    future, expired = int(m.group(8)), int(m.group(9))
    assert ticks == 41 and len(sent_valid) == 41 - 1 - 1 - len(silent)
    assert on_time + missing == ticks
    # At most every valid answer is on time or late (tick 20's only late);
    # how many of them a busy machine delivers in time is not asserted: a
    # link that overruns its ticks drops older answers unseen (measured at
    # load 10: 40 overruns, 29 of 31 answers counted late, none on time).
    assert on_time + late <= len(sent_valid), r.stderr
    assert 1 <= late and on_time <= len(sent_valid) - 1
    assert future == 1
    # The corrupted WinchVehicleCmd (crc) and its tick's Status without it (stale).
    assert rejected == 2 and re.search(r"rejected \(dlc 0 crc 1 counter 0 range 0 stale 1 unknown 0\)", r.stderr), \
        r.stderr
    # ticks 35, 36, 37 at least: the newest command (29 at the latest) is 6..8
    # periods old; a busy machine may add ticks whose answer came late
    assert expired >= 3
    assert overruns <= ticks and (overruns == 0) == (worst == 0.0)

    rows = (tmp_path / "rtc" / "timeseries.csv").read_text().splitlines()
    col = rows[0].split(",").index("payout_rate_cmd_mps")
    applied = [round(float(ln.split(",")[col]) * 1e6) for ln in rows[1:]]
    assert len(applied) == ticks
    # Each row carries the newest valid command the link had, never a rejected
    # one: the safe command (0) only before the first command or once the
    # newest one applied is more than 5 periods old; otherwise a valid
    # command at most 5 periods old, never older than one applied before.
    newest, on_time_rows, safe_after_first = -1, 0, 0
    for k, v in enumerate(applied):
        assert v not in bad_payout.values(), (k, v)
        if k in (35, 36, 37):
            assert v == 0, (k, v)
        if v == 0:
            assert newest < 0 or k - newest > 5, (k, newest)
            safe_after_first += newest >= 0
            continue
        j = v // 1000 - 1
        assert v == payout(j) and j in sent_valid, (k, v)
        assert newest <= j <= k and k - j <= 5, (k, j, newest)
        newest = j
        on_time_rows += j == k
    assert safe_after_first == expired
    assert applied[late_k] != payout(late_k) and applied[corrupt_k] != payout(corrupt_k)
    assert applied[future_k] != payout(future_k)
    assert on_time_rows == on_time


def test_can_equals_lcm_equals_inproc(canif, tmp_path):
    """The same scenario with the same arguments in process, over LCM (UDP
    multicast on loopback) and over CAN: three identical timeseries.csv."""
    if os.environ.get("CM_IN_GUEST") == "1":
        # Our own guest: loopback multicast as tools/run/netns_run.sh sets it up.
        for cmd in (["ip", "link", "set", "lo", "up"], ["ip", "link", "set", "lo", "multicast", "on"],
                    ["ip", "route", "replace", "224.0.0.0/4", "dev", "lo"]):
            subprocess.run(cmd, check=True)
    args = ["--duration", "10"]
    url = "udpm://239.255.76.67:7681?ttl=0"
    r = sim(tmp_path / "inproc", *args)
    assert r.returncode == 0, r.stderr

    p = subprocess.Popen([NODE, "--transport", "lcm", "--lcm-url", url], stderr=subprocess.PIPE, text=True)
    line = p.stderr.readline()
    assert "listening on" in line, line
    try:
        r = sim(tmp_path / "lcm", *args, "--transport", "lcm", "--lcm-url", url)
        assert r.returncode == 0, r.stderr
    finally:
        lcm_log = stop_node(p)

    node = start_node(canif)
    try:
        r = sim(tmp_path / "can", *args, "--transport", "can", "--can-if", canif)
        assert r.returncode == 0, r.stderr
    finally:
        can_log = stop_node(node)
    hashes = {t: sha(tmp_path / t / "timeseries.csv") for t in ("inproc", "lcm", "can")}
    assert len(set(hashes.values())) == 1, (hashes, lcm_log, can_log)
    assert len((tmp_path / "can" / "timeseries.csv").read_text().splitlines()) == 102


def rearm_scenario(tmp_path, rearm_s):
    p = tmp_path / "rearm.ini"
    with open(SCEN) as f:
        text = f.read()
    p.write_text(text.rstrip("\n") + "\nat = %d mode=auto scope_goal_m=487.68 tension_goal_n=311.38\n" % rearm_s)
    return p


def test_node_restarted_is_held_safe_until_rearmed(canif, tmp_path):
    """The CAN version of the restart fault: a node killed and another started
    mid-run. The new instance id is reported with its time, the safe command
    applies until the AUTO command at t = 8 s re-arms the loop."""
    rearm_s = 8
    scen = rearm_scenario(tmp_path, rearm_s)
    out = tmp_path / "restart"
    first = start_node(canif, "--scenario", str(scen))
    p = subprocess.Popen([CABLESIM, "run", str(scen), "--out", str(out), "--quiet", *N_RODS, "--duration", "12",
                          "--transport", "can", "--can-if", canif], stderr=subprocess.PIPE, text=True)
    second = None
    syncs = can.Bus(interface="socketcan", channel=canif,
                    can_filters=[{"can_id": cmcan.DB.get_message_by_name("Sync").frame_id, "can_mask": 0x7FF,
                                  "extended": False}])
    try:
        wait_rows(out / "timeseries.csv", 20)
        t_kill = time.time()  # the clock of the frames' kernel receive stamps
        first.kill()
        first.wait()
        # The second node starts once the simulator has sent a tick again
        # after the kill (a Sync received after it, of a seq already sent: the
        # first node's silence seen by the simulator itself). Sooner, a
        # starved simulator could read the first node's last answer after the
        # second had answered: two controllers by the rule (a restart follows
        # a silence). The listener was open before the run, so its queue also
        # holds resends from before the kill (a loaded machine makes them),
        # which must not count: each frame is judged by its receive stamp.
        seen, resent, t0 = set(), False, time.monotonic()
        while not resent and time.monotonic() - t0 < 60:
            m = syncs.recv(0.2)
            if m is not None:
                seq = cmcan.decode(m.arbitration_id, m.data)["Sync_Seq"]
                resent = seq in seen and m.timestamp > t_kill
                seen.add(seq)
        assert resent, "no tick sent again within 60 s of the kill"
        second = start_node(canif, "--scenario", str(scen))
        _, err = p.communicate(timeout=300)
    finally:
        p.kill()
        p.wait()
        syncs.shutdown()
        if second:
            stop_node(second)
    assert p.returncode == 0, err
    m = re.search(r"controller restarted at t = ([0-9.]+) s \(seq (\d+)\): instance ([0-9a-f]{8}) silent for "
                  r"\d+ ms, instance ([0-9a-f]{8}) answers", err)
    assert m and m[3] != m[4], err
    k = int(m[2])
    assert 20 <= k < rearm_s * 10, err
    assert re.search(r"re-armed at t = %d\.0 s \(seq %d\)" % (rearm_s, rearm_s * 10), err), err
    rows = (out / "timeseries.csv").read_text().splitlines()
    cols = rows[0].split(",")
    pay, mode, status = cols.index("payout_rate_cmd_mps"), cols.index("mode"), cols.index("status")
    for j, line in enumerate(rows[1:]):
        v = line.split(",")
        if k <= j < rearm_s * 10:
            assert float(v[pay]) == 0 and v[mode] == "0" and int(v[status]) & CM_ST_SAFE_HOLD, (j, line)
        elif j >= rearm_s * 10:
            assert v[mode] == "1", (j, line)


def test_two_nodes_stop_the_run(canif, tmp_path):
    """A second node on the bus of a live run: the simulator sees a second
    instance id in the Identity frames and stops with an error naming both;
    the first node counts the second's frames as unknown."""
    out = tmp_path / "two"
    a = start_node(canif)
    p = sim_bg(out, "--duration", "600", "--transport", "can", "--can-if", canif, stderr=subprocess.PIPE,
               text=True)
    b = None
    try:
        wait_rows(out / "timeseries.csv", 20)
        b = start_node(canif)
        _, err = p.communicate(timeout=60)
    finally:
        p.kill()
        p.wait()
        log_b = stop_node(b) if b else ""
        log_a = stop_node(a)
    assert p.returncode == 1, err
    assert re.search(r"two controllers at seq \d+ \(t = [0-9.]+ s\): instance [0-9a-f]{8} answers while "
                     r"instance [0-9a-f]{8} is live", err), err
    m = re.search(r"unknown (\d+); error frames", log_a)
    assert m and int(m[1]) > 0, (log_a, log_b)
