"""The two-process loop over real LCM under faults (issue reproducers as
inputs): a node with other parameters, a node killed and restarted, two
nodes, a paused node, a killed simulator, SIGTERM to each program, commands
outside their range and a sample from far in the future. Real programs, real
udpm on the namespace's loopback."""
import os
import re
import select
import signal
import socket
import subprocess
import threading
import time

import lcm
import pytest

from conftest import (CABLESIM, NODE, SCENARIOS, TIMESERIES_HEADER, need_programs, read_timeseries, sha256,
                      wait_for_text, wait_rows)
import cablemgr

BASE = SCENARIOS / "stationkeep.ini"
CM_ST_SAFE_HOLD = 1 << 12
MODE_AUTO = 1


def scenario(tmp_path, name, controller="", commands=""):
    """stationkeep.ini with extra [controller] keys and [commands] lines."""
    text = BASE.read_text()
    text = text.replace("[controller]\n", "[controller]\n" + controller, 1)
    text = text.rstrip("\n") + "\n" + commands
    p = tmp_path / name
    p.write_text(text)
    return p


def run_inproc(tmp_path, scen, duration_s):
    need_programs()
    out = tmp_path / "inproc"
    r = subprocess.run([str(CABLESIM), "run", str(scen), "--out", str(out), "--quiet", "--duration", str(duration_s)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return out


def bare_node(procs, url, *args, log_name="node.log"):
    """cablemgr-node as a user might start it (no --scenario unless given)."""
    need_programs()
    p = procs.start([NODE, "--transport", "lcm", "--lcm-url", url, *args], log_name)
    assert wait_for_text(p.log, "listening on", 30, p), p.log.read_text()  # a hang guard: returns once there
    return p


def csv_rows(out):
    lines = (out / "timeseries.csv").read_text().split("\n")
    assert lines[0] == TIMESERIES_HEADER and lines[-1] == ""
    return lines[1:-1]


# ---- one parameter set per run ----------------------------------------------

def test_node_without_the_scenario_stops_the_run_naming_the_keys(tmp_path, procs, lcm_url):
    """Reproducer: the simulator's scenario sets other gains, the node is
    started without --scenario. Before: the run went on with the node's
    defaults, silently. Now: the first exchange stops it, naming both sources
    and the differing keys; nothing of the node's command is applied."""
    scen = scenario(tmp_path, "gains.ini", controller="kt_mps_per_n = 0.01\nkv_per_s = 0.02\n")
    node = bare_node(procs, lcm_url)
    out = tmp_path / "lcm"
    sim = procs.sim(scen, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", 30)
    assert sim.wait(timeout=30) == 1
    log = sim.log.read_text()
    m = re.search(r"controller parameters differ at seq 0: cablesim runs (\S+) \(digest ([0-9a-f]{8})\), "
                  r"cablemgr-node instance [0-9a-f]{8} runs its built-in defaults \(digest ([0-9a-f]{8}).*"
                  r"keys that differ \(cablesim/node\): (.*)", log)
    assert m, log
    assert m[1] == str(scen) and m[2] != m[3]
    assert m[4].split() == ["kt_nmps_per_n", "10000000/6852176", "kv_uhz", "20000/10000"], m[4]
    assert csv_rows(out) == []
    node.terminate()
    assert node.wait(timeout=5) == 0
    nlog = node.log.read_text()
    assert re.search(rf"parameter digest {m[2]} of the simulator differs from this node's {m[3]} \(built-in "
                     r"defaults\)", nlog), nlog
    assert "cablemgr-node:   kt_nmps_per_n = 6852176" in nlog, nlog


def test_node_with_another_scenario_stops_the_run(tmp_path, procs, lcm_url):
    """Neither side runs the defaults: the error names both digests and
    points to the two listings (cablesim's on its stderr, the node's in its
    log), which differ exactly in the changed key."""
    sim_scen = scenario(tmp_path, "a.ini", controller="integrator_limit_mps = 0.2\n")
    node_scen = scenario(tmp_path, "b.ini", controller="integrator_limit_mps = 0.25\n")
    node = bare_node(procs, lcm_url, "--scenario", node_scen)
    out = tmp_path / "lcm"
    sim = procs.sim(sim_scen, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", 30)
    assert sim.wait(timeout=30) == 1
    log = sim.log.read_text()
    assert re.search(rf"controller parameters differ at seq 0: cablesim runs {re.escape(str(sim_scen))} .*"
                     r"its log lists them key by key", log), log
    node.terminate()
    node.wait(timeout=5)
    nlog = node.log.read_text()
    assert f"({node_scen})" in nlog
    sim_keys = dict(re.findall(r"cablesim:   (\S+) = (-?\d+)", log))
    node_keys = dict(re.findall(r"cablemgr-node:   (\S+) = (-?\d+)", nlog))
    assert len(sim_keys) == len(node_keys) > 20
    assert {k for k in sim_keys if sim_keys[k] != node_keys.get(k)} == {"int_limit_umps"}


# ---- controller identity --------------------------------------------------

def test_node_killed_and_restarted_is_held_safe_until_rearmed(tmp_path, procs, lcm_url):
    """Reproducer: kill the node mid-run and start another. Before: the new one
    took over silently with a fresh controller. Now: the restart is reported
    with its time, the safe command applies (winch held, mode OFF, SAFE_HOLD)
    until the next AUTO command re-arms the loop at t = 60 s (of a 100 s
    run; the node is killed once the run has sent 20 ticks)."""
    rearm_s, duration_s = 60, 100
    scen = scenario(tmp_path, "rearm.ini",
                    commands=f"at = {rearm_s} mode=auto scope_goal_m=487.68 tension_goal_n=311.38\n")
    first = bare_node(procs, lcm_url, "--scenario", scen, log_name="first.log")
    lc = lcm.LCM(lcm_url)
    seqs = []
    lc.subscribe("CABLEMGR_SENSOR", lambda ch, data: seqs.append(cablemgr.sensor_t.decode(data).seq))
    out = tmp_path / "lcm"
    sim = procs.sim(scen, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", duration_s, nice=True)
    deadline = time.monotonic() + 30
    while len(seqs) < 20 and time.monotonic() < deadline:
        if select.select([lc.fileno()], [], [], 0.05)[0]:
            lc.handle()
    assert len(seqs) >= 20 and sim.poll() is None, sim.log.read_text()
    first.kill()
    first.wait()
    # The second node starts once the simulator has sent a tick again (a
    # retransmission: the first node's silence seen by the simulator itself,
    # 250 ms by its own clock). Started sooner, on a busy machine, it could
    # answer before the simulator had even read the first node's last reply:
    # that is two controllers by the rule (a restart follows a silence). Only
    # samples sent after the kill count: what came before it is taken first
    # and dropped (a retransmission before the kill, which a busy machine
    # causes, is not the first node's silence).
    while select.select([lc.fileno()], [], [], 0)[0]:
        lc.handle()
    seqs.clear()
    deadline = time.monotonic() + 30
    while len(seqs) == len(set(seqs)) and time.monotonic() < deadline:
        if select.select([lc.fileno()], [], [], 0.05)[0]:
            lc.handle()
    assert len(seqs) > len(set(seqs)), sim.log.read_text()
    bare_node(procs, lcm_url, "--scenario", scen, log_name="second.log")
    assert sim.wait(timeout=120) == 0, sim.log.read_text()
    log = sim.log.read_text()
    m = re.search(r"controller restarted at t = ([0-9.]+) s \(seq (\d+)\): instance ([0-9a-f]{8}) silent for "
                  r"(\d+) ms, instance ([0-9a-f]{8}) answers; the safe command applies until a new AUTO command "
                  r"re-arms it", log)
    assert m, log
    t_restart, k_restart = float(m[1]), int(m[2])
    assert m[3] != m[5] and int(m[4]) >= 250
    assert 0 < t_restart < rearm_s, log
    assert re.search(rf"controller {m[5]} re-armed at t = {rearm_s}\.0 s \(seq {rearm_s * 10}\) by AUTO command 2",
                     log), log
    ts = read_timeseries(out / "timeseries.csv")
    assert len(ts["t_s"]) == duration_s * 10 + 1
    held = (ts["t_s"] >= t_restart - 1e-9) & (ts["t_s"] < rearm_s - 1e-9)
    assert held.sum() == rearm_s * 10 - k_restart
    assert (ts["payout_rate_cmd_mps"][held] == 0).all()
    assert (ts["mode"][held] == 0).all()
    assert all(int(st) & CM_ST_SAFE_HOLD for st in ts["status"][held])
    # vehicle at the ship's speed (the one safe command of the core)
    assert (abs(ts["vehicle_speed_cmd_mps"][held] - ts["ship_speed_mps"][held]) < 1e-3).all()
    assert (ts["mode"][ts["t_s"] < t_restart - 1e-9] == MODE_AUTO).all()
    assert (ts["mode"][ts["t_s"] >= rearm_s - 1e-9] == MODE_AUTO).all()
    assert re.search(rf"1 controller restart\(s\), {rearm_s * 10 - k_restart} ticks on the safe command", log), log


def test_two_nodes_stop_the_run(tmp_path, procs, lcm_url):
    """Reproducer: a second node on the bus of a live run. Before: only a count
    of stale replies. Now: the run stops with an error naming both ids."""
    bare_node(procs, lcm_url, "--scenario", BASE, log_name="a.log")
    out = tmp_path / "lcm"
    sim = procs.sim(BASE, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", 600, nice=True)
    # the run under way (rows logged) before the second node comes: a fixed
    # 0.5 s let a busy machine start both nodes before the first tick
    assert wait_rows(out / "timeseries.csv", 5, sim), sim.log.read_text()
    bare_node(procs, lcm_url, "--scenario", BASE, log_name="b.log")
    assert sim.wait(timeout=60) == 1
    log = sim.log.read_text()
    assert re.search(r"two controllers at seq \d+ \(t = [0-9.]+ s\): instance ([0-9a-f]{8}) answers while "
                     r"instance ([0-9a-f]{8}) is live", log), log
    rows = csv_rows(out)
    assert 0 < len(rows) < 6001


def test_node_paused_5_s_the_run_goes_on_identical(tmp_path, procs, lcm_url):
    """A controller paused for 5 s (below the silence tolerance, here 30 s: the
    default 6 s left the pause 1 s of margin, which a test process scheduled
    late after its sleep on a busy machine could use up): the simulator
    retransmits, the node answers from where it was, and the run is
    byte-identical to the in-process one. The pause comes once the run has
    sent 20 ticks of its 600, whatever the machine's speed (the lockstep run
    waits for the paused node, so it is mid-run however fast the rest is)."""
    duration_s = 60
    ref = run_inproc(tmp_path, BASE, duration_s)
    node = bare_node(procs, lcm_url, "--scenario", BASE)
    lc = lcm.LCM(lcm_url)
    seen = []
    lc.subscribe("CABLEMGR_SENSOR", lambda ch, data: seen.append(1))
    out = tmp_path / "lcm"
    sim = procs.sim(BASE, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", duration_s,
                    "--lcm-silence-ms", 30000, nice=True)
    deadline = time.monotonic() + 30
    while len(seen) < 20 and time.monotonic() < deadline:
        if select.select([lc.fileno()], [], [], 0.05)[0]:
            lc.handle()
    assert len(seen) >= 20, sim.log.read_text()
    node.send_signal(signal.SIGSTOP)
    assert sim.poll() is None, sim.log.read_text()
    time.sleep(5.0)
    node.send_signal(signal.SIGCONT)
    assert sim.wait(timeout=120) == 0, sim.log.read_text()
    # It retransmitted; how often in the pause (about 5 s / 250 ms) depends on
    # how often the simulator, at nice 19, ran on a busy machine: not asserted.
    assert re.search(r"[1-9]\d* retransmissions", sim.log.read_text()), sim.log.read_text()
    assert sha256(out / "timeseries.csv") == sha256(ref / "timeseries.csv")
    node.terminate()
    assert node.wait(timeout=5) == 0


def test_simulator_killed_then_a_new_run_is_served(tmp_path, procs, lcm_url):
    """The simulator is killed: the node holds the winch on its watchdog and
    keeps running; the next simulator run is served from a fresh controller
    and equals the in-process run."""
    duration_s = 30
    ref = run_inproc(tmp_path, BASE, duration_s)
    node = bare_node(procs, lcm_url, "--scenario", BASE)
    first = procs.sim(BASE, tmp_path / "killed", "--transport", "lcm", "--lcm-url", lcm_url, "--duration", 600,
                      log_name="killed.log")
    # killed mid-run (rows logged: the node served it), not after a fixed 0.5 s
    assert wait_rows(tmp_path / "killed" / "timeseries.csv", 5, first), first.log.read_text()
    first.kill()
    first.wait()
    assert wait_for_text(node.log, "(winch held)", 30, node), node.log.read_text()
    out = tmp_path / "lcm"
    sim = procs.sim(BASE, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", duration_s)
    assert sim.wait(timeout=60) == 0, sim.log.read_text()
    assert sha256(out / "timeseries.csv") == sha256(ref / "timeseries.csv")
    node.terminate()
    assert node.wait(timeout=5) == 0
    assert re.search(r"new run [0-9a-f]{16} \(previous [0-9a-f]{16}\): controller re-initialized",
                     node.log.read_text())


def test_sigterm_to_the_simulator(tmp_path, procs, lcm_url):
    """SIGTERM: exit 143, an INTERRUPTED summary, every logged row complete;
    the node sees the samples stop and holds the winch."""
    node = bare_node(procs, lcm_url, "--scenario", BASE)
    out = tmp_path / "lcm"
    sim = procs.sim(BASE, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", 600)
    assert wait_rows(out / "timeseries.csv", 5, sim), sim.log.read_text()  # mid-run, not after a fixed 0.6 s
    sim.send_signal(signal.SIGTERM)
    assert sim.wait(timeout=10) == 143, sim.log.read_text()
    m = re.search(r"INTERRUPTED by SIGTERM at t = ([0-9.]+) s", (out / "summary.txt").read_text())
    assert m, (out / "summary.txt").read_text()
    rows = csv_rows(out)
    assert len(rows) == round(float(m[1]) / 0.1) + 1 and all(len(r.split(",")) == len(TIMESERIES_HEADER.split(",")) for r in rows)
    assert wait_for_text(node.log, "(winch held)", 30, node), node.log.read_text()
    node.terminate()
    assert node.wait(timeout=5) == 0


def test_sigterm_to_the_node(tmp_path, procs, lcm_url):
    """SIGTERM to the node mid-run: it exits 0 with its counters; the
    simulator gives up after its silence tolerance (1 s here) naming the seq."""
    node = bare_node(procs, lcm_url, "--scenario", BASE)
    out = tmp_path / "lcm"
    sim = procs.sim(BASE, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", 600,
                    "--lcm-silence-ms", 1000)
    assert wait_rows(out / "timeseries.csv", 5, sim), sim.log.read_text()  # mid-run, not after a fixed 0.6 s
    node.send_signal(signal.SIGTERM)
    assert node.wait(timeout=5) == 0
    assert re.search(r"runs 1, steps [1-9]\d*, .*instance [0-9a-f]{8}", node.log.read_text()), node.log.read_text()
    assert sim.wait(timeout=20) == 1
    log = sim.log.read_text()
    m = re.search(r"no command for seq (\d+) from the controller .* after 4 tries 250 ms apart", log)
    assert m, log
    assert len(csv_rows(out)) == int(m[1])


# ---- bad input on the wire ---------------------------------------------------

class FakeController:
    """Answers every sensor_t with a command made by `make(sensor)`."""

    def __init__(self, url, make):
        self.lc = lcm.LCM(url)
        self.make = make
        self.answered = 0
        self.stop = threading.Event()
        self.lc.subscribe("CABLEMGR_SENSOR", self.on_sensor)
        self.th = threading.Thread(target=self.loop, daemon=True)
        self.th.start()

    def on_sensor(self, channel, data):
        s = cablemgr.sensor_t.decode(data)
        self.lc.publish("CABLEMGR_COMMAND", self.make(s).encode())
        self.answered += 1

    def loop(self):
        while not self.stop.is_set():
            if select.select([self.lc.fileno()], [], [], 0.05)[0]:
                self.lc.handle()

    def close(self):
        self.stop.set()
        self.th.join(timeout=5)


@pytest.mark.parametrize("field,value", [("payout_rate_cmd_umps", -2**31), ("payout_rate_cmd_umps", 2**31 - 1),
                                         ("vehicle_speed_cmd_umps", -2**31), ("mode", 200),
                                         ("scope_goal_mm", -1), ("tension_goal_cn", -31138)])
def test_out_of_range_commands_rejected_counted_never_applied(tmp_path, procs, lcm_url, field, value):
    """Reproducer: over LCM the simulator took payout and vehicle speed of
    +-2^31 um/s, mode 200 and negative goals, which the CAN path rejects. Now
    each is rejected (named on stderr), counted and never applied: no tick is
    logged and the run stops for want of a valid command."""
    def make(s):
        c = cablemgr.command_t()
        c.run_id, c.seq, c.instance_id, c.params_digest = s.run_id, s.seq, 7, s.params_digest
        c.mode, c.scope_goal_mm, c.tension_goal_cn = 1, 487680, 31138
        setattr(c, field, value)
        return c

    need_programs()
    fake = FakeController(lcm_url, make)
    try:
        out = tmp_path / "lcm"
        # 1.5 s of tries: the Python controller answers at least 3 of them
        # on a busy machine too (0.3 s let a late thread answer fewer)
        sim = procs.sim(BASE, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", 10,
                        "--lcm-timeout-ms", 100, "--lcm-silence-ms", 1500)
        assert sim.wait(timeout=20) == 1
    finally:
        fake.close()
    log = sim.log.read_text()
    assert f"rejected a command: command_t seq 0: {field} out of range" in log, log
    assert re.search(r"no command for seq 0 .*; rejected replies: command_t seq 0: " + field, log), log
    assert re.search(r", ([3-9]|\d\d+) rejected replies", log), log
    assert fake.answered >= 3
    assert csv_rows(out) == []


def test_far_future_seq_does_not_lock_out_the_simulator(tmp_path, procs, lcm_url):
    """Reproducer: a well-formed sample of the live run with seq k+1000. Before:
    the node took it and dropped the real peer's k+1.. as old until the seq
    caught up. Now it is dropped and counted (acceptance window 64 ticks ahead
    while the run is live), and the run stays byte-identical."""
    duration_s = 300
    ref = run_inproc(tmp_path, BASE, duration_s)
    node = bare_node(procs, lcm_url, "--scenario", BASE)
    lc = lcm.LCM(lcm_url)
    seen = []
    lc.subscribe("CABLEMGR_SENSOR", lambda ch, data: seen.append(cablemgr.sensor_t.decode(data)))
    out = tmp_path / "lcm"
    sim = procs.sim(BASE, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", duration_s, nice=True)
    deadline = time.monotonic() + 60  # a hang guard: the run at nice 19 starts late on a busy machine
    while len(seen) < 20 and time.monotonic() < deadline:
        if select.select([lc.fileno()], [], [], 0.05)[0]:
            lc.handle()
    assert len(seen) >= 20, sim.log.read_text()
    bad = seen[-1]
    bad.seq += 1000
    bad.sim_time_us = bad.seq * 100000
    lc.publish("CABLEMGR_SENSOR", bad.encode())
    # a hang guard only: a 300 s run at nice 19 took over 120 s at load 13
    assert sim.wait(timeout=600) == 0, sim.log.read_text()
    assert sha256(out / "timeseries.csv") == sha256(ref / "timeseries.csv")
    node.terminate()
    assert node.wait(timeout=5) == 0
    nlog = node.log.read_text()
    assert re.search(r"dropping seq \d+: more than 64 ahead of the live run's seq \d+", nlog), nlog
    assert "beyond the seq window 1," in nlog, nlog


def udp_drops(pids):
    """The datagrams the kernel dropped at each process's UDP sockets (this
    network namespace's /proc/net/udp): {pid: count}."""
    inodes = {}
    for pid in pids:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
            except FileNotFoundError:
                continue
            if link.startswith("socket:["):
                inodes[link[8:-1]] = pid
    drops = dict.fromkeys(pids, 0)
    with open("/proc/net/udp") as f:
        for line in f.readlines()[1:]:
            fields = line.split()
            if fields[9] in inodes:
                drops[inodes[fields[9]]] += int(fields[12])
    return drops


def datagram_cost():
    """What one junk datagram costs a socket's receive buffer here (the
    kernel's truesize, measured on a socket of our own) and that buffer's
    size (the default a receiver gets; LCM leaves it)."""
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        rx.bind(("127.0.0.1", 0))
        tx.sendto(b"\x00" * 1024, rx.getsockname())
        select.select([rx], [], [], 10)
        ino = str(os.fstat(rx.fileno()).st_ino)
        with open("/proc/net/udp") as f:
            queued = [int(ln.split()[4].split(":")[1], 16) for ln in f.readlines()[1:] if ln.split()[9] == ino]
        return queued[0], rx.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF)
    finally:
        rx.close()
        tx.close()


def test_undecodable_datagrams_counted_and_logged_at_a_limited_rate(tmp_path, procs, lcm_url):
    """Junk on both channels during a run (issue 21 item 5): datagrams of a
    foreign type, cut-off messages and a state_t with a negative n_nodes.
    Before: one stderr line per datagram from the generated handler. Now each
    end counts them in its link statistics and logs the first and every
    1000th; the run is byte-identical to the in-process one. The junk goes
    out in bursts that fit the receivers' socket buffers, each once both
    have handled the last (two more rows: the simulator handles what came
    before the command it waits for, the node what came before the next
    sample), so none is lost whatever the buffer size or the load (the
    kernel's count of drops says so) and each end counts every one."""
    duration_s = 300
    ref = run_inproc(tmp_path, BASE, duration_s)
    node = bare_node(procs, lcm_url, "--scenario", BASE)
    out = tmp_path / "lcm"
    sim = procs.sim(BASE, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", duration_s, nice=True)
    # a hang guard: the run has started (its socket subscribed) once it writes rows
    assert wait_rows(out / "timeseries.csv", 2, sim), sim.log.read_text()
    lc = lcm.LCM(lcm_url)
    s = cablemgr.sensor_t()
    c = cablemgr.command_t()
    st = bytearray(cablemgr.state_t().encode())
    st[32:36] = (-256).to_bytes(4, "big", signed=True)
    junk = [bytes(st), s.encode()[:20], c.encode()[:-3], b"\x00" * 7]
    cost, rcvbuf = datagram_cost()
    # both channels reach every socket of the group: a burst of k pairs is
    # 2k datagrams, kept to half the buffer (the run's own are a few beside it)
    burst = max(1, rcvbuf // (4 * cost))
    n = 3000
    csv = open(out / "timeseries.csv", "rb")
    rows = [-1]  # the header's line

    def handled():
        # rows written after this read follow the junk sent before it: the
        # second one needed a command the node sent after it took the junk,
        # and the simulator takes what came before that command
        rows[0] += csv.read().count(b"\n")
        want, t0 = rows[0] + 2, time.monotonic()
        while rows[0] < want:
            assert sim.poll() is None, "the run ended before it handled the junk"
            assert time.monotonic() - t0 < 60, "no rows for 60 s (a hang guard)"
            time.sleep(0.001)
            rows[0] += csv.read().count(b"\n")

    for i in range(n):
        if i % burst == 0:
            handled()
        lc.publish("CABLEMGR_COMMAND", junk[i % len(junk)])
        lc.publish("CABLEMGR_SENSOR", junk[(i + 1) % len(junk)])
    handled()
    csv.close()
    drops = udp_drops([sim.pid, node.pid])
    assert set(drops.values()) == {0}, ("datagrams dropped by the kernel", drops, burst, cost, rcvbuf)
    # a hang guard only: a 300 s run at nice 19 took over 120 s at load 13
    assert sim.wait(timeout=600) == 0, sim.log.read_text()
    assert sha256(out / "timeseries.csv") == sha256(ref / "timeseries.csv")
    node.terminate()
    assert node.wait(timeout=5) == 0
    for log, what, type_ in ((sim.log.read_text(), "cablesim", "command_t"),
                             (node.log.read_text(), "cablemgr-node", "sensor_t")):
        m = re.search(r"(\d+) undecodable datagrams", log)
        assert m, log
        got = int(m[1])
        assert got == n, log
        lines = re.findall(rf"{what}: a \d+-byte datagram on CABLEMGR_\w+ does not decode as {type_} \((\d+) so far",
                           log)
        assert [int(k) for k in lines] == [1] + list(range(1000, got + 1, 1000)), log
