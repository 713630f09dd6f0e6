#!/usr/bin/env python3
"""chaos.py: a seeded fault campaign on the two-process loop over LCM.

One cablesim run (lockstep, --transport lcm) against cablemgr-node, while
  - the link loses, delays (with jitter) and reorders datagrams: netem on the
    loopback interface of the network namespace the campaign runs in
    (tools/can/vm_run.sh boots a guest kernel where the host has no netem);
  - the controller is killed and restarted, paused with SIGSTOP, the simulator
    paused with SIGSTOP, and, last, a second controller appears;
all at simulated times drawn from the seed. Then it checks the invariants:
  - no hang: every process ends within its deadline;
  - whole CSV rows: every row has the header's columns, t_s steps by 0.1 s;
  - every fault named with its time: each restart in cablesim's stderr and as
    a safe_hold event in summary.json at that time, the second controller in
    the run's error (and summary.json) with its time;
  - the verdict: never settled while the winch was held: every row from a
    restart to its re-arm is on the safe command (SAFE_HOLD, winch held); the
    run that a second controller stops ends with verdict failed;
  - the controller's output always inside its limits: |payout| <= rate_max,
    |vehicle speed - ship speed| <= speed_limit, in every row;
and reports the faults injected and survived, as counts (stdout and
OUT/chaos.json). Exit 0 when every invariant held.

  tools/can/vm_run.sh .venv/bin/python tools/run/chaos.py --seed 1 --sim-s 3700   # make chaos
  chaos.py --seed 7 --sim-s 120 --scenario sim/scenarios/stationkeep.ini --n 10   # the short variant
"""
import argparse
import json
import os
import random
import re
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.join(ROOT, "build", "bin")
CABLESIM = os.path.join(BIN, "cablesim")
NODE = os.path.join(BIN, "cablemgr-node")
PERIOD_S = 0.1
CM_ST_SAFE_HOLD = 1 << 12  # cm_status.h
RATE_MAX_MPS = 0.762  # CM_PARAMS_DEFAULT rate_max_umps
SPEED_LIMIT_MPS = 0.4572  # CM_PARAMS_DEFAULT speed_limit_umps
REARM_AFTER_S = 60.0  # an operator's fresh AUTO command this long after a restart


def sh(*cmd, check=True):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if check and r.returncode != 0:
        sys.exit("chaos: %s failed: %s" % (" ".join(cmd), r.stderr.strip()))
    return r


def setup_link(netem):
    """Loopback multicast in this namespace, with netem's faults on it."""
    sh("ip", "link", "set", "lo", "up")
    sh("ip", "link", "set", "lo", "multicast", "on")
    sh("ip", "route", "replace", "224.0.0.0/4", "dev", "lo")
    if not netem:
        return "none"
    sh("modprobe", "sch_netem", check=False)
    r = sh("tc", "qdisc", "replace", "dev", "lo", "root", "netem", *netem.split(), check=False)
    if r.returncode != 0:
        sys.exit("chaos: netem is not available here (%s): run it in the guest kernel, "
                 "tools/can/vm_run.sh .venv/bin/python tools/run/chaos.py ..." % r.stderr.strip())
    return sh("tc", "qdisc", "show", "dev", "lo").stdout.strip()


def plan(rng, sim_s, restarts, pauses):
    """The faults at simulated times: each restart in its own stretch of the
    first three quarters, re-armed by an AUTO command within that stretch;
    node and simulator pauses in turn anywhere before the end; the second
    controller last (it stops the run, by design), within the last 90 s of a
    long run (after 3610 s of the default 3700 s) and in the last 15 % of a
    short one."""
    faults = []
    start, width = 0.1 * sim_s, 0.65 * sim_s / max(restarts, 1)
    rearm_after = min(REARM_AFTER_S, width / 2)
    for i in range(restarts):
        lo = start + i * width
        t = round(rng.uniform(lo, lo + width / 2 - 1.0), 1)
        faults.append(dict(kind="restart", t_s=t, rearm_t_s=round(t + rearm_after, 1)))
    for i in range(pauses):
        who = "node" if i % 2 == 0 else "simulator"
        faults.append(dict(kind="pause_" + who, t_s=round(rng.uniform(0.05 * sim_s, 0.8 * sim_s), 1),
                           pause_s=round(rng.uniform(0.5, 3.0), 2)))
    # Last, and in a long campaign after its first hour, so that the hour of
    # deployment the campaign promises is all simulated before the run stops.
    lo = max(0.85 * sim_s, sim_s - 90.0)
    hi = max(lo, 0.95 * sim_s, sim_s - 10.0)
    faults.append(dict(kind="second_controller", t_s=round(rng.uniform(lo, hi), 1)))
    return sorted(faults, key=lambda f: f["t_s"])


def write_scenario(base, out, sim_s, faults):
    """The base scenario run for sim_s, an AUTO command after each restart
    (the safe command holds until an operator re-arms: lcmtypes/README.md)."""
    text = open(base).read()
    text, n = re.subn(r"(?m)^duration_s = \S+", "duration_s = %g" % sim_s, text)
    assert n == 1, base
    m = re.search(r"(?m)^at = 0 mode=auto(.*?)(;.*)?$", text)
    assert m, "%s: no 'at = 0 mode=auto' command to repeat" % base
    for f in faults:
        if f["kind"] == "restart":
            text += "at = %g mode=auto%s\n" % (f["rearm_t_s"], m[1].rstrip())
    path = os.path.join(out, "scenario.ini")
    with open(path, "w") as fh:
        fh.write(text)
    return path


class Rows:
    """Follows the growing timeseries.csv: the simulated time reached."""

    def __init__(self, path):
        self.path, self.pos, self.n = path, 0, 0

    def t_s(self):
        try:
            with open(self.path, "rb") as f:
                f.seek(self.pos)
                chunk = f.read()
        except FileNotFoundError:
            return -1.0
        self.n += chunk.count(b"\n")
        self.pos += len(chunk)
        return (self.n - 2) * PERIOD_S  # the header; the first row is t = 0


def start_node(url, scenario, log):
    f = open(log, "a")
    p = subprocess.Popen([NODE, "--scenario", scenario, "--transport", "lcm", "--lcm-url", url],
                         stdout=subprocess.DEVNULL, stderr=f)
    f.close()
    return p


def stop(p, timeout=10):
    if p.poll() is None:
        p.send_signal(signal.SIGCONT)
        p.terminate()
    try:
        return p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        return None


def campaign(a):
    rng = random.Random(a.seed)
    os.makedirs(a.out, exist_ok=True)
    link = setup_link(a.netem)
    faults = plan(rng, a.sim_s, a.restarts, a.pauses)
    scen = write_scenario(a.scenario, a.out, a.sim_s, faults)
    url = "udpm://239.255.76.67:%d?ttl=0" % (7700 + a.seed % 200)
    run = os.path.join(a.out, "run")
    node_log = os.path.join(a.out, "node.log")
    sim_log = os.path.join(a.out, "sim.log")
    nodes = [start_node(url, scen, node_log)]
    time.sleep(0.5)
    t0 = time.monotonic()
    with open(sim_log, "w") as err:
        sim = subprocess.Popen([CABLESIM, "run", scen, "--out", run, "--quiet", "--transport", "lcm",
                                "--lcm-url", url, "--lcm-timeout-ms", str(a.lcm_timeout_ms), *a.sim_args],
                               stdout=subprocess.DEVNULL, stderr=err)
    rows = Rows(os.path.join(run, "timeseries.csv"))
    pending = list(faults)
    hang = False
    while sim.poll() is None:
        if time.monotonic() - t0 > a.deadline_s:
            hang = True
            break
        t = rows.t_s()
        while pending and t >= pending[0]["t_s"]:
            f = pending.pop(0)
            f["at_t_s"] = round(t, 1)
            if f["kind"] == "restart":
                nodes[-1].kill()
                nodes[-1].wait()
                time.sleep(1.0)  # silent for longer than a resend interval: a restart, not a second controller
                nodes.append(start_node(url, scen, node_log))
            elif f["kind"] == "pause_node":
                nodes[-1].send_signal(signal.SIGSTOP)
                time.sleep(f["pause_s"])
                nodes[-1].send_signal(signal.SIGCONT)
            elif f["kind"] == "pause_simulator":
                sim.send_signal(signal.SIGSTOP)
                time.sleep(f["pause_s"])
                sim.send_signal(signal.SIGCONT)
            elif f["kind"] == "second_controller":
                nodes.append(start_node(url, scen, node_log))
        time.sleep(0.05)
    if hang:
        sim.kill()
    rc = sim.wait()
    wall_s = time.monotonic() - t0
    node_rcs = [stop(p) for p in nodes]
    return check(a, faults, pending, hang, rc, node_rcs, wall_s, link, run, sim_log)


def check(a, faults, pending, hang, rc, node_rcs, wall_s, link, run, sim_log):
    log = open(sim_log).read()
    problems = []

    def need(ok, what):
        if not ok:
            problems.append(what)
        return ok

    need(not hang, "the run did not end within %d s (a hang)" % a.deadline_s)
    need(all(r is not None for r in node_rcs), "a controller did not stop on SIGTERM")
    need(not pending, "faults never injected: %s" % [f["kind"] for f in pending])
    # whole CSV rows, time in 0.1 s steps
    lines = open(os.path.join(run, "timeseries.csv")).read().split("\n")
    need(lines[-1] == "", "the last CSV row is cut")
    header = lines[0].split(",")
    body = [ln.split(",") for ln in lines[1:-1]]
    need(all(len(r) == len(header) for r in body), "a CSV row without every column")
    col = {c: i for i, c in enumerate(header)}
    t = [float(r[col["t_s"]]) for r in body]
    need(all(abs(b - a_ - PERIOD_S) < 1e-6 for a_, b in zip(t, t[1:])), "t_s does not step by 0.1 s")
    sim_s = t[-1] if t else 0.0
    # the controller's output inside its limits, every row
    worst_payout = max(abs(float(r[col["payout_rate_cmd_mps"]])) for r in body)
    worst_speed = max(abs(float(r[col["vehicle_speed_cmd_mps"]]) - float(r[col["ship_speed_mps"]])) for r in body)
    need(worst_payout <= RATE_MAX_MPS + 1e-9, "payout command %.6f m/s beyond rate_max" % worst_payout)
    need(worst_speed <= SPEED_LIMIT_MPS + 0.002, "vehicle speed %.6f m/s off the ship's speed" % worst_speed)
    js = json.load(open(os.path.join(run, "summary.json")))
    events = js.get("events", [])
    survived = {}
    for f in faults:
        k = f["kind"]
        ok = True
        if k == "restart":
            m = [float(x) for x in re.findall(r"controller restarted at t = ([0-9.]+) s", log)]
            ok = need(any(abs(x - f["at_t_s"]) <= 1.0 for x in m), "restart at %.1f s not reported" % f["at_t_s"])
            hold = [e["t_s"] for e in events if e["kind"] == "safe_hold" and abs(e["t_s"] - f["at_t_s"]) <= 1.0]
            ok &= need(bool(hold), "no safe_hold event in summary.json at the restart (%.1f s)" % f["at_t_s"])
            if hold:
                # held from the restart to the re-arm: the safe command in every row
                i0, i1 = int(round(hold[0] / PERIOD_S)), int(round(f["rearm_t_s"] / PERIOD_S))
                held = body[i0:min(i1, len(body))]
                ok &= need(all(int(r[col["status"]]) & CM_ST_SAFE_HOLD and float(r[col["payout_rate_cmd_mps"]]) == 0
                               for r in held), "a row between the restart at %.1f s and its re-arm is not held"
                           % f["at_t_s"])
        elif k == "second_controller":
            m = re.search(r"two controllers at seq \d+ \(t = ([0-9.]+) s\)", log)
            ok = need(rc == 1 and bool(m), "the second controller did not stop the run with its name")
            ok &= need(js.get("verdict") == "failed" and "two controllers" in json.dumps(js),
                       "summary.json does not name the second controller (verdict %s)" % js.get("verdict"))
            if m:
                f["named_t_s"] = float(m[1])
        else:
            ok = need(f["at_t_s"] < sim_s, "the run ended before the pause at %.1f s" % f["t_s"])
        survived[k] = survived.get(k, 0) + bool(ok)
    stats = re.search(r"LCM link: (\d+) retransmissions, (\d+) stale/duplicate replies", log)
    injected = {}
    for f in faults:
        injected[f["kind"]] = injected.get(f["kind"], 0) + 1
    report = dict(seed=a.seed, netem=link, scenario=os.path.relpath(a.scenario, ROOT), sim_s=sim_s,
                  wall_s=round(wall_s, 1), exit_status=rc, verdict=js.get("verdict"), injected=injected,
                  survived=survived, retransmissions=int(stats[1]) if stats else 0,
                  stale_replies=int(stats[2]) if stats else 0, rows=len(body),
                  worst_payout_mps=worst_payout, worst_speed_off_ship_mps=round(worst_speed, 6),
                  faults=faults, problems=problems)
    with open(os.path.join(a.out, "chaos.json"), "w") as fh:
        json.dump(report, fh, indent=1)
    print("chaos: seed %d, %.1f s simulated in one run (%d rows) in %.0f s wall; link: %s"
          % (a.seed, sim_s, len(body), wall_s, link))
    for k in injected:
        print("chaos:   %-18s injected %d, survived %d" % (k, injected[k], survived.get(k, 0)))
    print("chaos:   link: %d retransmissions (lost or late datagrams), %d stale or duplicate replies"
          % (report["retransmissions"], report["stale_replies"]))
    print("chaos:   worst payout command %.4f m/s (limit %.4f), worst vehicle speed off the ship's %.4f m/s "
          "(limit %.4f); verdict %s, exit %d" % (worst_payout, RATE_MAX_MPS, worst_speed, SPEED_LIMIT_MPS,
                                                 js.get("verdict"), rc))
    for p in problems:
        print("chaos: FAILED: %s" % p, file=sys.stderr)
    return 1 if problems else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--sim-s", type=float, default=3700.0, help="simulated seconds of the one run")
    ap.add_argument("--scenario", default=os.path.join(ROOT, "sim", "scenarios", "deploy.ini"))
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "chaos"))
    ap.add_argument("--restarts", type=int, default=3)
    ap.add_argument("--pauses", type=int, default=6, help="SIGSTOP pauses, node and simulator in turn")
    ap.add_argument("--netem", default="delay 5ms 2ms distribution normal loss 1% reorder 5% 50%",
                    help="netem's arguments for lo ('' for none)")
    ap.add_argument("--lcm-timeout-ms", type=int, default=100)
    ap.add_argument("--deadline-s", type=float, default=3000.0, help="a run still going then is a hang")
    ap.add_argument("sim_args", nargs="*", help="more cablesim run options (after --)")
    a = ap.parse_args()
    a.scenario = os.path.abspath(a.scenario)
    sys.exit(campaign(a))


if __name__ == "__main__":
    main()
