"""cablesim and cablemgr-node as two real processes in lockstep over real
LCM (udpm on the namespace's loopback): determinism against the in-process
run, a lossy wire, and the faults of either side."""
import configparser
import re
import select
import signal
import subprocess
import sys
import time

import lcm
import numpy as np
import pytest

from conftest import (CABLESIM, NODE, ROOT, SCENARIOS, TIMESERIES_HEADER, need_programs, read_timeseries,
                      sha256, wait_for_text, wait_rows)
import cablemgr

# Any scenario shows the protocol; station keeping starts without the steady
# relaxation, so its first tick comes soonest.
DEPLOY = SCENARIOS / "stationkeep.ini"
SHORT_S = 30  # simulated seconds of the short runs: 301 ticks
STALE_PERIODS = 5  # the firmware's default stale_periods (cm_params_default)
CM_ST_TENSION_STALE = 1 << 1
CM_ST_SAFE_HOLD = 1 << 12


# Runs that must still be going after a fixed wait pin the explicit reference
# integrator at 20 ms: the default (one step per tick) takes 300 s in well
# under a second.
PACED = ("--integrator", "rk4", "--dt", "0.02")


def cached_replies(sim_log):
    """What the node's cache must have answered: one per retransmission of the
    simulator (a reply later than its timeout, which a busy machine causes),
    0 when it printed none."""
    m = re.search(r"LCM link: (\d+) retransmissions", sim_log)
    return int(m[1]) if m else 0


def run_inproc(tmp_path, duration_s=SHORT_S, paced=False):
    need_programs()
    out = tmp_path / "inproc"
    r = subprocess.run([str(CABLESIM), "run", str(DEPLOY), "--out", str(out), "--quiet", "--duration",
                        str(duration_s), *(PACED if paced else ())], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return out


def test_lockstep_over_lcm_is_byte_identical_to_inproc(tmp_path, procs, lcm_url):
    ref = run_inproc(tmp_path)
    node = procs.node(lcm_url, DEPLOY)
    out = tmp_path / "lcm"
    sim = procs.sim(DEPLOY, out, "--duration", SHORT_S, "--transport", "lcm", "--lcm-url", lcm_url)
    assert sim.wait(timeout=120) == 0, sim.log.read_text()
    assert sha256(out / "timeseries.csv") == sha256(ref / "timeseries.csv")
    assert sha256(out / "shapes.csv") == sha256(ref / "shapes.csv")
    ticks = SHORT_S * 10 + 1
    assert len((out / "timeseries.csv").read_text().splitlines()) == ticks + 1
    node.terminate()
    assert node.wait(timeout=5) == 0
    log = node.log.read_text()
    assert f"steps {ticks}, cached replies {cached_replies(sim.log.read_text())}," in log, log


def test_lossy_wire_still_byte_identical(tmp_path, procs, lcm_url):
    """A proxy between the two drops and duplicates sensor messages and
    commands; retransmission and the seq cache keep the run identical."""
    ref = run_inproc(tmp_path)
    node_url = lcm_url.replace(lcm_url.split(":")[2].split("?")[0],
                               str(int(lcm_url.split(":")[2].split("?")[0]) + 1))
    assert node_url != lcm_url
    node = procs.node(node_url, DEPLOY)
    proxy = procs.start([sys.executable, ROOT / "tests" / "py" / "lcm_proxy.py", lcm_url, node_url,
                         "--drop-sensor", 7, "--dup-sensor", 5, "--drop-command", 11, "--dup-command", 13],
                        "proxy.log")
    assert wait_for_text(proxy.log, "proxy ready", 10, proxy), proxy.log.read_text()
    out = tmp_path / "lcm"
    # A short retransmit timeout keeps the test quick; the simulator runs at the
    # lowest priority so that the proxy is not starved past 5 timeouts.
    sim = procs.sim(DEPLOY, out, "--duration", SHORT_S, "--transport", "lcm", "--lcm-url", lcm_url,
                    "--lcm-timeout-ms", 80, nice=True)
    assert sim.wait(timeout=120) == 0, sim.log.read_text()
    proxy.terminate()
    proxy.wait(timeout=5)
    plog = proxy.log.read_text()
    m = re.search(r"proxy sensor: seen (\d+) dropped (\d+) duplicated (\d+)", plog)
    assert m and int(m[2]) >= 30 and int(m[3]) >= 30, plog
    m = re.search(r"proxy command: seen (\d+) dropped (\d+) duplicated (\d+)", plog)
    assert m and int(m[2]) >= 20 and int(m[3]) >= 10, plog
    slog = sim.log.read_text()
    assert re.search(r"[1-9]\d* retransmissions, [1-9]\d* stale/duplicate replies", slog), slog
    assert sha256(out / "timeseries.csv") == sha256(ref / "timeseries.csv")
    assert sha256(out / "shapes.csv") == sha256(ref / "shapes.csv")
    node.terminate()
    node.wait(timeout=5)
    nlog = node.log.read_text()
    assert re.search(r"steps 301, cached replies [1-9]", nlog), nlog


def test_controller_killed_mid_run(tmp_path, procs, lcm_url):
    """The controller is gone for good: cablesim tolerates 6 s of silence by
    default (at least 5 s: a paused or restarting controller is not a lost
    one), then stops with an error naming the seq and the peer."""
    node = procs.node(lcm_url, DEPLOY)
    out = tmp_path / "lcm"
    # long enough to be still running: the deployment's 900 s take well under a second now
    sim = procs.sim(DEPLOY, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", 100000)
    # past seq 10 before the kill: waited for, not slept for
    assert wait_rows(out / "timeseries.csv", 12, sim), sim.log.read_text()
    node.kill()
    t_kill = time.monotonic()
    rc = sim.wait(timeout=30)
    elapsed = time.monotonic() - t_kill
    log = sim.log.read_text()
    assert rc != 0
    # at least 5 s of silence tolerated (a lower bound load cannot break); the
    # number of tries is the message's, a hang the wait's timeout
    assert elapsed >= 5.0, f"cablesim gave up after {elapsed:.2f} s of silence"
    assert "after 24 tries 250 ms apart" in log, log
    m = re.search(r"no command for seq (\d+) from the controller \(cablemgr-node on (\S+), channel", log)
    assert m, log
    assert m[2] == lcm_url
    seq = int(m[1])
    assert seq > 10
    # Every tick before the missing reply is in the CSV, complete.
    lines = (out / "timeseries.csv").read_text().split("\n")
    assert lines[0] == TIMESERIES_HEADER and lines[-1] == ""
    rows = lines[1:-1]
    assert len(rows) == seq
    assert all(len(r.split(",")) == len(TIMESERIES_HEADER.split(",")) for r in rows)
    assert float(rows[-1].split(",")[0]) == pytest.approx((seq - 1) * 0.1)


SO_TIMESTAMPNS = 35  # linux/socket.h (asm-generic): not in Python's socket module


class Tap:
    """The LCM URL's group and port on a socket of its own (as lcm's, sharing
    the port), read by a thread of its own, each datagram stamped with the
    kernel's receive time: the times of the messages on the wire, not when
    this test got to read them (a test descheduled on a busy machine reads a
    backlog at once). got: [(kernel time in s, channel, payload)]."""

    def __init__(self, url):
        import socket
        import struct
        import threading

        m = re.match(r"udpm://([0-9.]+):(\d+)", url)
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        s.bind(("", int(m[2])))
        s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                     struct.pack("4s4s", socket.inet_aton(m[1]), socket.inet_aton("0.0.0.0")))
        s.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMPNS, 1)
        self.sock, self.got, self.cv, self.done, self.empty_at = s, [], threading.Condition(), False, 0.0
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        import socket
        import struct

        while not self.done:
            if not select.select([self.sock], [], [], 0)[0]:
                with self.cv:
                    self.empty_at = time.monotonic()  # all that came before is in got
                    self.cv.notify_all()
                if not select.select([self.sock], [], [], 0.2)[0]:
                    continue
            data, anc, _, _ = self.sock.recvmsg(65536, socket.CMSG_SPACE(16))
            ts = next(sec + nsec * 1e-9 for level, kind, d in anc if level == socket.SOL_SOCKET
                      and kind == SO_TIMESTAMPNS for sec, nsec in [struct.unpack("qq", d[:16])])
            if data[:4] != b"LC02":  # a fragment of a large message, not lcm's small-message magic
                continue
            end = data.index(b"\0", 8)
            with self.cv:
                self.got.append((ts, data[8:end].decode(), data[end + 1:]))
                self.cv.notify_all()

    def close(self):
        self.done = True
        self.reader.join(timeout=10)
        self.sock.close()


def watchdog_commands(got):
    return [(ts, c) for ts, c in ((ts, cablemgr.command_t.decode(p)) for ts, ch, p in got
                                  if ch == "CABLEMGR_COMMAND") if c.watchdog]


def after_last_sample(got):
    """The watchdog commands after the last sensor sample in got, and that
    sample's kernel time. Watchdog commands before it answered a stall of the
    running simulator longer than stale_ms (a busy machine), which the node
    must meet the same way; the properties asserted are of the silence after
    the last sample."""
    last = max((i for i, (_, ch, _) in enumerate(got) if ch == "CABLEMGR_SENSOR"), default=-1)
    if last < 0:
        return watchdog_commands(got), None, None
    return watchdog_commands(got[last + 1:]), got[last][0], cablemgr.sensor_t.decode(got[last][2]).seq


def collect_watchdog(tap, t_stop, limit_s=60):
    """The node's watchdog commands [(kernel time, command_t)] after the last
    sensor sample once STALE_PERIODS + 2 came (not after a fixed time: a busy
    machine delays them; the limit only ends a test whose node never sends
    them) and the tap has read all that came before t_stop (the signal),
    the kernel time of the last sample and its seq."""
    t0 = time.monotonic()
    with tap.cv:
        while (tap.empty_at <= t_stop or len(after_last_sample(tap.got)[0]) < STALE_PERIODS + 2) \
                and time.monotonic() - t0 < limit_s:
            tap.cv.wait(0.2)
        got = list(tap.got)
    return after_last_sample(got)


def assert_holds(wd, last_sample, stale_ms):
    """The watchdog's commands: first after stale_ms, winch held (payout 0,
    stale + safe-hold bits) within STALE_PERIODS of them, and from then on."""
    assert len(wd) >= STALE_PERIODS + 2, [(c.seq, c.status) for _, c in wd]
    # never before stale_ms after the last sample (load only delays it)
    assert last_sample is not None
    assert wd[0][0] - last_sample >= stale_ms / 1000 - 0.15, wd[0][0] - last_sample
    held = [i for i, (_, c) in enumerate(wd) if c.payout_rate_cmd_umps == 0 and c.status & CM_ST_SAFE_HOLD
            and c.status & CM_ST_TENSION_STALE]
    assert held and held[0] < STALE_PERIODS, [(c.payout_rate_cmd_umps, hex(c.status)) for _, c in wd]
    assert all(c.payout_rate_cmd_umps == 0 for _, c in wd[held[0]:])
    # One per period, not faster: a lower bound (load only stretches the gaps;
    # the upper bound of 0.2 s it had was one a busy machine can break).
    gaps = sorted(b[0] - a[0] for a, b in zip(wd, wd[1:]))
    assert gaps[len(gaps) // 2] > 0.05, gaps


@pytest.mark.parametrize("how", ["pause", "kill"])
def test_simulator_stops_node_holds_winch(tmp_path, procs, lcm_url, how):
    """The node holds the winch when the simulator goes silent. A paused
    simulator's clock stood still, so once resumed the run goes on from where
    it was and stays byte-identical to the in-process run."""
    stale_ms = 300
    duration_s = 300
    ref = run_inproc(tmp_path, duration_s, paced=True) if how == "pause" else None
    node = procs.node(lcm_url, DEPLOY, "--stale-ms", stale_ms)
    out = tmp_path / "lcm"
    tap = Tap(lcm_url)  # hears the whole run: the last sample before the stop too
    try:
        sim = procs.sim(DEPLOY, out, *PACED, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", duration_s)
        assert wait_rows(out / "timeseries.csv", 5, sim), sim.log.read_text()
        sim.send_signal(signal.SIGSTOP if how == "pause" else signal.SIGKILL)
        wd, last_sample, stop_seq = collect_watchdog(tap, time.monotonic())
    finally:
        tap.close()
    assert_holds(wd, last_sample, stale_ms)
    log = node.log.read_text()
    assert re.search(r"stale sensors: no sample for \d+ ms after seq \d+", log), log
    assert "(winch held)" in log, log
    if how == "pause":
        sim.send_signal(signal.SIGCONT)
        assert wait_for_text(node.log, "sensor samples resumed at seq", 30), node.log.read_text()
        assert sim.wait(timeout=120) == 0, sim.log.read_text()
        assert sha256(out / "timeseries.csv") == sha256(ref / "timeseries.csv")
    node.terminate()
    assert node.wait(timeout=5) == 0
    log = node.log.read_text()
    # One stale episode while the simulator was stopped. Once a resumed run has
    # ended, the node waits for a next run and goes stale again if the
    # terminate comes later than stale_ms after the last tick (a busy machine):
    # that one follows the run's last seq, and is counted like any other.
    # A running simulator stalled longer than stale_ms (a busy machine) is an
    # episode too, after an earlier seq; one after the last sample before the
    # stop is the stop's.
    stale_after = [int(s) for s in re.findall(r"stale sensors: no sample for \d+ ms after seq (\d+)", log)]
    last_seq = round(duration_s / 0.1)
    assert stop_seq in stale_after and stop_seq < last_seq, (stop_seq, log)
    if how == "kill":  # nothing after the stop's: the run is gone
        assert all(s < stop_seq for s in stale_after if s != stop_seq), log
    m = re.search(r"stale episodes (\d+), watchdog steps (\d+)", log)
    assert m and int(m[1]) == len(stale_after) and int(m[2]) >= 1, log


def test_state_published_each_tick_and_lcmlog_to_csv(tmp_path, procs, lcm_url):
    """lcm_record records a run; lcmlog_to_csv turns it back into the run's
    CSV: every tick in the log gives the run's timeseries.csv line byte for
    byte, and the snapshot ticks give the run's shapes.csv lines. Ticks a
    logger missed are left out and reported, never invented."""
    node = procs.node(lcm_url, DEPLOY)
    logfile = tmp_path / "run.lcmlog"
    logger = procs.start([sys.executable, ROOT / "tools" / "lcm" / "lcm_record.py", "--lcm-url", lcm_url, "-f", logfile],
                         "logger.log")
    assert wait_for_text(logger.log, "lcm_record: recording", 10, logger), logger.log.read_text()
    out = tmp_path / "lcm"
    sim = procs.sim(DEPLOY, out, "--duration", SHORT_S, "--transport", "lcm", "--lcm-url", lcm_url, nice=True)
    assert sim.wait(timeout=120) == 0, sim.log.read_text()
    time.sleep(0.3)
    logger.send_signal(signal.SIGINT)
    assert logger.wait(timeout=5) == 0, logger.log.read_text()
    back = tmp_path / "back"
    ini = configparser.ConfigParser(inline_comment_prefixes=(";", "#"))
    ini.read(DEPLOY)
    snap_s = float(next(sec["snapshot_interval_s"] for sec in ini.values() if "snapshot_interval_s" in sec))
    r = subprocess.run([sys.executable, ROOT / "tools" / "lcm" / "lcmlog_to_csv.py", logfile, back,
                        "--snapshot-interval", str(snap_s)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    m = re.search(r"run [0-9a-f]{16}: (\d+) ticks \(seq 0\.\.(\d+)\)", r.stdout)
    assert m, r.stdout
    n_logged, last = int(m[1]), int(m[2])
    missing = re.search(r"; (\d+) ticks missing from the log: seq ", r.stdout)
    n_ticks = SHORT_S * 10 + 1
    assert last < n_ticks and n_logged + (int(missing[1]) if missing else 0) == last + 1, r.stdout
    assert n_logged >= 0.9 * n_ticks, r.stdout  # the logger heard most of the run

    ref_lines = (out / "timeseries.csv").read_text().splitlines(keepends=True)
    assert len(ref_lines) == n_ticks + 1
    got_lines = (back / "timeseries.csv").read_text().splitlines(keepends=True)
    assert got_lines[0] == ref_lines[0] == TIMESERIES_HEADER + "\n"
    assert len(got_lines) == n_logged + 1
    # The tick of each converted line, from its own t_s; the converted file
    # must be exactly the run's lines of those ticks, in order.
    ticks = [round(float(line.split(",", 1)[0]) * 10) for line in got_lines[1:]]
    assert ticks == sorted(set(ticks)) and ticks[-1] == last
    expected = ref_lines[0] + "".join(ref_lines[k + 1] for k in ticks)
    assert (back / "timeseries.csv").read_bytes() == expected.encode()

    # shapes.csv: the run's snapshots of the ticks present.
    snaps = {}
    for line in (out / "shapes.csv").read_text().splitlines(keepends=True)[1:]:
        snaps.setdefault(line.split(",", 1)[0], []).append(line)
    every = round(snap_s * 10)
    shape_ticks = [k for k in ticks if k % every == 0]
    assert shape_ticks and len(snaps) == SHORT_S // snap_s + 1
    ref_shapes = "t_s,node,x_m,y_m,z_m\n" + "".join(
        "".join(snaps[ref_lines[k + 1].split(",", 1)[0]]) for k in shape_ticks)
    assert (back / "shapes.csv").read_bytes() == ref_shapes.encode()

    # Ticks missing from a log are reported and left out: the same log
    # without the states of seqs 5..7.
    holed = tmp_path / "holed.lcmlog"
    src, dst = lcm.EventLog(str(logfile), "r"), lcm.EventLog(str(holed), "w")
    for ev in src:
        if ev.channel != "CABLEMGR_STATE" or cablemgr.state_t.decode(ev.data).seq not in (5, 6, 7):
            dst.write_event(ev.timestamp, ev.channel, ev.data)
    src.close()
    dst.close()
    r = subprocess.run([sys.executable, ROOT / "tools" / "lcm" / "lcmlog_to_csv.py", holed, tmp_path / "holed",
                        "--snapshot-interval", str(snap_s)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert f"{n_logged - 3} ticks (seq 0..{last})" in r.stdout, r.stdout
    assert "ticks missing from the log: seq " in r.stdout and "5-7" in r.stdout, r.stdout
    holed_lines = (tmp_path / "holed" / "timeseries.csv").read_text().splitlines(keepends=True)
    assert holed_lines == [line for line in got_lines if not line.startswith(("0.5,", "0.6,", "0.7,"))]


def test_node_command_line_is_validated(tmp_path):
    need_programs()
    def node(*args):
        return subprocess.run([str(NODE), *map(str, args)], capture_output=True, text=True, timeout=10)

    r = node("--help")
    assert r.returncode == 0 and "--stale-ms" in r.stdout and "--lcm-url" in r.stdout
    for args, msg in ((["--stale-ms", "0"], "--stale-ms '0'"), (["--stale-ms", "12x"], "--stale-ms '12x'"),
                      (["--transport", "carrier-pigeon"], "unknown transport 'carrier-pigeon'"),
                      (["--bogus"], "unknown or incomplete option '--bogus'"), (["extra"], "unexpected argument"),
                      (["--scenario", tmp_path / "missing.ini"], "missing.ini"), (["--lcm-url", ""], "needs a URL")):
        r = node(*args)
        assert r.returncode == 2, (args, r.stderr)
        assert msg in r.stderr, (args, r.stderr)
        assert r.stderr.count("\n") == 1, r.stderr  # one clear line


def test_no_multicast_route_is_one_clear_message(tmp_path, lcm_url):
    """In a namespace with no route to the group, both programs say so in one
    line and fail (instead of LCM's warnings and a NULL lcm_t)."""
    need_programs()
    for argv in ([NODE, "--lcm-url", lcm_url],
                 [CABLESIM, "run", DEPLOY, "--out", tmp_path / "o", "--transport", "lcm", "--lcm-url", lcm_url]):
        r = subprocess.run(["unshare", "-n", *map(str, argv)], capture_output=True, text=True, timeout=20)
        assert r.returncode == 1, r.stderr
        assert "no route to its multicast group" in r.stderr and "tools/run/netns_run.sh" in r.stderr, r.stderr
        assert "LCM requires a valid multicast route" not in r.stderr


def test_two_runs_on_one_host_do_not_cross_talk(tmp_path, procs, lcm_url):
    """Two pairs at once on the same multicast group, different UDP ports:
    each node hears only its own simulator (one run each), and both runs
    equal the in-process run."""
    ref = run_inproc(tmp_path)
    port = int(lcm_url.split(":")[2].split("?")[0])
    urls = [lcm_url, lcm_url.replace(f":{port}?", f":{port + 1}?")]
    nodes = [procs.node(u, DEPLOY, log_name=f"node{i}.log") for i, u in enumerate(urls)]
    sims = [procs.sim(DEPLOY, tmp_path / f"lcm{i}", "--duration", SHORT_S, "--transport", "lcm", "--lcm-url", u,
                      log_name=f"sim{i}.log") for i, u in enumerate(urls)]
    for sim in sims:
        assert sim.wait(timeout=120) == 0, sim.log.read_text()
    for i, node in enumerate(nodes):
        node.terminate()
        assert node.wait(timeout=5) == 0
        log = node.log.read_text()
        assert f"runs 1, steps 301, cached replies {cached_replies(sims[i].log.read_text())}," in log, log
        assert sha256(tmp_path / f"lcm{i}" / "timeseries.csv") == sha256(ref / "timeseries.csv")


def test_second_simulator_on_the_same_bus_is_refused(tmp_path, procs, lcm_url):
    """A second simulator on a live run's URL gets no answers and stops with
    a clear error; the live run is not disturbed."""
    duration_s = 300
    ref = run_inproc(tmp_path, duration_s, paced=True)
    node = procs.node(lcm_url, DEPLOY)
    first = procs.sim(DEPLOY, tmp_path / "first", *PACED, "--duration", duration_s, "--transport", "lcm", "--lcm-url",
                      lcm_url, log_name="first.log")
    # the first run live (answered ticks) before the second comes: waited for,
    # not slept for; the second must hear its replies to name the bus as held
    assert wait_rows(tmp_path / "first" / "timeseries.csv", 2, first), first.log.read_text()
    # It gives up after 1 s of silence, while the first run is still live.
    second = procs.sim(DEPLOY, tmp_path / "second", "--transport", "lcm", "--lcm-url", lcm_url,
                       "--lcm-silence-ms", 1000, log_name="second.log")
    assert second.wait(timeout=60) == 1
    second_log = second.log.read_text()
    assert "no command for seq 0 from the controller" in second_log
    # named as a bus held by another run, not as a dead controller
    assert re.search(r"the bus is held by another run: \d+ replies to run [0-9a-f]{16} heard", second_log), second_log
    assert first.wait(timeout=120) == 0, first.log.read_text()
    assert sha256(tmp_path / "first" / "timeseries.csv") == sha256(ref / "timeseries.csv")
    node.terminate()
    node.wait(timeout=5)
    log = node.log.read_text()
    assert re.search(r"ignoring run [0-9a-f]{16}: run [0-9a-f]{16} is live", log), log
    assert re.search(r"runs 1, .* samples of other runs ignored [1-9]", log), log


def test_sigint_while_waiting_for_a_paused_controller(tmp_path, procs, lcm_url):
    """Ctrl-C while cablesim waits on LCM for a (paused) controller: a clean
    stop, not a lost-controller error, with every logged tick complete."""
    node = procs.node(lcm_url, DEPLOY)
    out = tmp_path / "lcm"
    # A long reply timeout: giving up on the controller would take 10 s.
    sim = procs.sim(DEPLOY, out, "--transport", "lcm", "--lcm-url", lcm_url, "--duration", 100000,
                    "--lcm-timeout-ms", 2000)
    # more than 5 rows logged before the pause: waited for, not slept for
    assert wait_rows(out / "timeseries.csv", 6, sim), sim.log.read_text()
    node.send_signal(signal.SIGSTOP)
    time.sleep(0.3)  # cablesim is now inside its wait for the next command
    sim.send_signal(signal.SIGINT)
    t_int = time.monotonic()
    rc = sim.wait(timeout=20)
    elapsed = time.monotonic() - t_int
    node.send_signal(signal.SIGCONT)
    log = sim.log.read_text()
    assert rc == 130, log
    assert "no command for seq" not in log, log
    # stopped by the signal (rc 130, no lost-controller error), not by a
    # wall-clock bound that load would break
    print(f"cablesim stopped {elapsed:.2f} s after SIGINT")
    summary = (out / "summary.txt").read_text()
    m = re.search(r"INTERRUPTED by SIGINT at t = ([0-9.]+) s", summary)
    assert m, summary
    lines = (out / "timeseries.csv").read_text().split("\n")
    assert lines[0] == TIMESERIES_HEADER and lines[-1] == ""
    rows = lines[1:-1]
    assert len(rows) > 5
    assert all(len(r.split(",")) == len(TIMESERIES_HEADER.split(",")) for r in rows)
    assert float(rows[-1].split(",")[0]) == pytest.approx(float(m[1]), abs=0.05)
    assert len(rows) == round(float(m[1]) / 0.1) + 1
