#!/usr/bin/env python3
"""A lossy wire between cablesim and cablemgr-node: forwards CABLEMGR_SENSOR
from the simulator's LCM URL to the controller's and CABLEMGR_COMMAND back,
dropping and duplicating messages on a fixed pattern (deterministic, so a
failure can be reproduced). Prints "proxy ready" once subscribed and its
counters when stopped (SIGTERM/SIGINT).

usage: lcm_proxy.py SIM_URL NODE_URL [--drop-sensor N] [--dup-sensor N]
                    [--drop-command N] [--dup-command N]
  --drop-sensor N   drop every Nth sensor message (0 = never), likewise others
"""
import argparse
import select
import signal
import sys

import lcm

SENSOR, COMMAND = "CABLEMGR_SENSOR", "CABLEMGR_COMMAND"


class Leg:
    def __init__(self, name, dst, channel, drop_every, dup_every):
        self.name, self.dst, self.channel = name, dst, channel
        self.drop_every, self.dup_every = drop_every, dup_every
        self.seen = self.dropped = self.duplicated = 0

    def __call__(self, channel, data):
        self.seen += 1
        if self.drop_every and self.seen % self.drop_every == 0:
            self.dropped += 1
            return
        self.dst.publish(self.channel, data)
        if self.dup_every and self.seen % self.dup_every == 0:
            self.dst.publish(self.channel, data)
            self.duplicated += 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sim_url")
    ap.add_argument("node_url")
    for opt in ("--drop-sensor", "--dup-sensor", "--drop-command", "--dup-command"):
        ap.add_argument(opt, type=int, default=0)
    a = ap.parse_args()
    sim, node = lcm.LCM(a.sim_url), lcm.LCM(a.node_url)
    legs = [Leg("sensor", node, SENSOR, a.drop_sensor, a.dup_sensor),
            Leg("command", sim, COMMAND, a.drop_command, a.dup_command)]
    sim.subscribe(SENSOR, legs[0])
    node.subscribe(COMMAND, legs[1])
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    print("proxy ready", flush=True)
    fds = {sim.fileno(): sim, node.fileno(): node}
    while not stop:
        try:
            ready = select.select(list(fds), [], [], 0.2)[0]
        except InterruptedError:
            continue
        for fd in ready:
            fds[fd].handle()
    for leg in legs:
        print(f"proxy {leg.name}: seen {leg.seen} dropped {leg.dropped} duplicated {leg.duplicated}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
