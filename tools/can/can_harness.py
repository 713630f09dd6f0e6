#!/usr/bin/env python3
"""Stand in for either end of the CAN lockstep loop (python-can + cantools
against firmware/can/cablemgr.dbc).

  can_harness.py ship --can-if vcan0 --ticks N [--log run.log]
      play the ship side against a controller (cablemgr-node --transport can):
      send each tick's frames, print the controller's answers as CSV
  can_harness.py controller --can-if vcan0 [--idle-s 3] [--config FILE]
      play a simple controller against cablesim --transport can: hold the
      winch, vehicle speed = ship speed, mode OFF; its parameter digest
      computed from FILE (without one it echoes the ship's)
  can_harness.py replay LOG [--can-if vcan0]
      decode a candump log (can-utils' `candump -L` format) and print it, or
      send it again on an interface

As a library (pytest): Ship() sends scripted, possibly corrupted, stale or
out-of-order frames and reads the answers."""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import can  # noqa: E402

import cmcan  # noqa: E402


def open_bus(channel, ids):
    filters = [{"can_id": i, "can_mask": 0x7FF, "extended": False} for i in sorted(ids)]
    return can.Bus(interface="socketcan", channel=channel, can_filters=filters, receive_own_messages=False)


def to_msg(fid, data):
    return can.Message(arbitration_id=fid, data=data, is_extended_id=False, dlc=len(data))


class Ship:
    """The ship side: sends ticks, collects the controller's answers."""

    def __init__(self, channel="vcan0"):
        self.bus = open_bus(channel, cmcan.CTRL_IDS)
        self.tx = cmcan.Tx()

    def close(self):
        self.bus.shutdown()

    def frames(self, sensor, op):
        return cmcan.sim_tick_frames(self.tx, sensor, op)

    def send(self, frames):
        for fid, data in frames:
            self.bus.send(to_msg(fid, data))

    def answer(self, seq, timeout=2.0):
        """The answer to seq: (cmd dict, heartbeat dict) or None on timeout."""
        deadline = time.monotonic() + timeout
        got = []
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            m = self.bus.recv(left)
            if m is None:
                return None
            got.append((m.arbitration_id, bytes(m.data)))
            if m.arbitration_id == cmcan.DB.get_message_by_name("Heartbeat").frame_id:
                cmd, hb = cmcan.command_from_frames(got[-len(cmcan.CTRL_ORDER):])
                got = []
                if cmd.get("seq") == seq and not cmd.get("watchdog"):
                    return cmd, hb

    def tick(self, sensor, op, timeout=2.0):
        self.send(self.frames(sensor, op))
        return self.answer(sensor["seq"], timeout)

    def drain(self, quiet=0.3):
        while self.bus.recv(quiet) is not None:
            pass


class Controller:
    """A simple controller written from the DBC and firmware/can/README.md
    alone: holds the winch, vehicle speed = ship speed, mode OFF. Its
    NodeParamsDigest is computed from its own config file (cmcan.config_digest:
    the README's canonical listing), never copied from SimParams; without a
    config it echoes the ship's (a scripted peer, as older tests use).
    order/omit: which answer frames it sends, in which order (the README's
    tick order by default), to play a controller that breaks the handshake."""

    def __init__(self, channel="vcan0", config=None, order=cmcan.CTRL_ORDER, omit=()):
        self.bus = open_bus(channel, cmcan.SIM_IDS)
        self.tx = cmcan.Tx()
        self.digest = cmcan.config_digest(config) if config else None
        self.order = [n for n in order if n not in omit]
        self.answered = 0
        self.sim_digests = set()

    def on_frame(self, held, fid, data):
        """Takes one received frame; answers when it closes a tick."""
        if not cmcan.e2e_ok(fid, data):
            return
        msg = cmcan.DB.get_message_by_frame_id(fid)
        held[msg.name] = cmcan.decode(fid, data)
        if msg.name != "Sync":
            return
        seq = held["Sync"]["Sync_Seq"]
        winch = held.get("SensorWinch", {})
        cmd = dict(seq=seq, payout_rate_cmd_umps=0, vehicle_speed_cmd_umps=winch.get("ShipSpeedMmps", 0) * 1000,
                   mode=0, status=0, scope_goal_mm=winch.get("ScopeMm", 0), tension_goal_cn=0)
        sim_digest = held.get("SimParams", {}).get("SimParamsDigest", 0)
        self.sim_digests.add(sim_digest)
        digest = self.digest if self.digest is not None else sim_digest
        frames = dict(zip(cmcan.CTRL_ORDER, cmcan.ctrl_tick_frames(self.tx, cmd, params_digest=digest)))
        for name in self.order:
            self.bus.send(to_msg(*frames[name]))
        held.clear()
        self.answered += 1

    def run(self, idle_s, stop=None):
        held = {}
        while stop is None or not stop.is_set():
            m = self.bus.recv(idle_s)
            if m is None:
                if stop is None:
                    break
                continue
            self.on_frame(held, m.arbitration_id, bytes(m.data))

    def close(self):
        self.bus.shutdown()


def controller(channel, idle_s, config=None):
    c = Controller(channel, config)
    print("controller: ready on %s%s" % (channel, ", parameter digest %08x from %s" % (c.digest, config)
                                         if config else ""), file=sys.stderr, flush=True)
    c.run(idle_s)
    c.close()
    print("controller: answered %d ticks" % c.answered, file=sys.stderr)


def replay(path, channel):
    bus = open_bus(channel, set()) if channel else None
    n = 0
    for m in can.CanutilsLogReader(path):
        fid, data = m.arbitration_id, bytes(m.data)
        if bus:
            bus.send(to_msg(fid, data))
        else:
            try:
                name = cmcan.DB.get_message_by_frame_id(fid).name
                sig = cmcan.decode(fid, data, scaling=True)
            except KeyError:
                name, sig = "unknown", {}
            print("%.6f %03X %s %s %s" % (m.timestamp, fid, name, "ok" if cmcan.e2e_ok(fid, data) else "E2E-BAD",
                                          sig))
        n += 1
    if bus:
        bus.shutdown()
    print("replay: %d frames" % n, file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("ship")
    p.add_argument("--can-if", default="vcan0")
    p.add_argument("--ticks", type=int, default=10)
    p = sub.add_parser("controller")
    p.add_argument("--can-if", default="vcan0")
    p.add_argument("--idle-s", type=float, default=3.0)
    p.add_argument("--config", default=None,
                   help="the parameters this controller runs (a node config or scenario file): its digest")
    p = sub.add_parser("replay")
    p.add_argument("log")
    p.add_argument("--can-if", default=None)
    a = ap.parse_args()
    if a.cmd == "ship":
        ship = Ship(a.can_if)
        op = dict(op_seq=1, mode_request=1, override_scope=0, override_tension=0, fault_reset=0,
                  scope_goal_mm=670560, tension_goal_cn=31138, manual_payout_umps=0)
        print(",".join(cmcan.COMMAND_FIELDS))
        for k in range(a.ticks):
            s = dict(seq=k, tension_cn=31138, tension_valid=1, tension_fresh=1, scope_mm=487680,
                     ship_speed_mmps=2057, vehicle_depth_cm=15240, lateral_offset_dm=0)
            ans = ship.tick(s, op)
            if ans is None:
                sys.exit("ship: no answer for seq %d" % k)
            print(",".join(str(ans[0][f]) for f in cmcan.COMMAND_FIELDS))
        ship.close()
    elif a.cmd == "controller":
        controller(a.can_if, a.idle_s, a.config)
    else:
        replay(a.log, a.can_if)


if __name__ == "__main__":
    main()
