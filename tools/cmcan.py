"""The lockstep loop's CAN frames in Python: cantools against the DBC
(firmware/can/cablemgr.dbc) plus the E2E layer (rolling counter, CRC-8
SAE-J1850 over the ID and bytes 1..7). Field names are those of cm_io.h; raw
signal values are those integers unchanged. Which field rides in which
signal is read from the signal table, firmware/include/cablemgr/cm_signals.h."""

import os
import re

import cantools
from cantools.database.can.c_source import camel_to_snake_case

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DBC_PATH = os.path.join(ROOT, "firmware", "can", "cablemgr.dbc")
DB = cantools.database.load_file(DBC_PATH)

SIGNALS_H = os.path.join(ROOT, "firmware", "include", "cablemgr", "cm_signals.h")

# The signal table's rows (cm_signals.h): one #define per row, all columns on
# one line, message and signal named as cantools' C code names them.
_ROW = re.compile(r'^#define CM_SIG_(\w+)\s+(sensor|operator|command),\s*(\w+),\s*(\w+),\s*(\w+),\s*(-?\d+),'
                  r'\s*(-?\d+),\s*"([^"]*)",\s*(-?\d+),\s*(-?\d+)\s*$')


def _table():
    by_snake = {}
    for m in DB.messages:
        for sig in m.signals:
            by_snake[(camel_to_snake_case(m.name), camel_to_snake_case(sig.name))] = (m.name, sig.name)
    rows = []
    with open(SIGNALS_H) as f:
        for line in f:
            m = _ROW.match(line)
            if not m:
                continue
            row, struct, field, msg, sig, num, den, unit, lo, hi = m.groups()
            if (msg, sig) not in by_snake:
                raise ValueError("%s: row CM_SIG_%s names %s.%s, which the DBC does not have" %
                                 (SIGNALS_H, row, msg, sig))
            rows.append(dict(row=row, struct=struct, field=field, message=by_snake[(msg, sig)][0],
                             signal=by_snake[(msg, sig)][1], lsb=(int(num), int(den)), unit=unit,
                             min=int(lo), max=int(hi)))
    if not rows:
        raise ValueError("%s: no rows read" % SIGNALS_H)
    return rows


SIGNAL_TABLE = _table()


def _signals(struct, skip=()):
    return {r["field"]: (r["message"], r["signal"]) for r in SIGNAL_TABLE if r["struct"] == struct
            and r["field"] not in skip}


# cm_io.h field -> (message, signal), in cm_io.h order; the sensor's seq
# (Sync_Seq) is kept apart, as the tick number.
SENSOR_SIGNALS = _signals("sensor", skip=("seq",))
OPERATOR_SIGNALS = _signals("operator")
COMMAND_SIGNALS = _signals("command")
SENSOR_FIELDS = ["seq"] + list(SENSOR_SIGNALS)
OPERATOR_FIELDS = list(OPERATOR_SIGNALS)
COMMAND_FIELDS = list(COMMAND_SIGNALS)
REJECT_KINDS = ["dlc", "crc", "counter", "range", "stale", "unknown"]
HEARTBEAT_SIGNALS = ["RejDlc", "RejCrc", "RejCounter", "RejRange", "RejStale", "RejUnknown"]

SIM_ORDER = ["SensorTension", "SensorWinch", "SensorVehicle", "SensorDrive", "OperatorMode", "OperatorGoals",
             "OperatorManual", "SimParams", "Sync"]
CTRL_ORDER = ["WinchVehicleCmd", "GoalsInForce", "Identity", "NodeParams", "DriveCmd", "Status", "Heartbeat"]
# The controller's identity and parameter digest (not cm_io.h fields).
IDENT_SIGNALS = {
    "instance_id": ("Identity", "InstanceId"),
    "params_digest": ("NodeParams", "NodeParamsDigest"),
}
# A fixed instance id for scripted controllers (a real node draws a random one).
DEFAULT_INSTANCE_ID = 0x00C0FFEE
SIM_IDS = {DB.get_message_by_name(n).frame_id for n in SIM_ORDER}
CTRL_IDS = {DB.get_message_by_name(n).frame_id for n in CTRL_ORDER}


def crc8_sae_j1850(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def frame_crc(frame_id, data):
    return crc8_sae_j1850(bytes([frame_id & 0xFF, frame_id >> 8]) + bytes(data[1:8]))


def e2e_ok(frame_id, data):
    return len(data) == 8 and data[0] == frame_crc(frame_id, data)


def _e2e_names(msg):
    return msg.name + "_CRC", msg.name + "_Counter", msg.name + "_SeqLo"


def encode(name, signals, counter, seq=None, scaling=False, strict=True):
    """Encodes message `name` from its signals (raw ints unless scaling),
    fills SeqLo from seq, the counter and the CRC; returns (id, bytes)."""
    msg = DB.get_message_by_name(name)
    crc_name, ctr_name, seqlo_name = _e2e_names(msg)
    values = {s.name: 0 for s in msg.signals}
    values.update(signals)
    values[crc_name] = 0
    values[ctr_name] = counter & 0x0F
    if seqlo_name in values and seq is not None:
        values[seqlo_name] = seq & 0x0F
    data = bytearray(msg.encode(values, scaling=scaling, strict=strict))
    data[0] = frame_crc(msg.frame_id, data)
    return msg.frame_id, bytes(data)


def decode(frame_id, data, scaling=False):
    return DB.decode_message(frame_id, bytes(data), scaling=scaling, decode_choices=False)


class Tx:
    """Per-ID rolling counters of one sender."""

    def __init__(self):
        self.counter = {}

    def next(self, name):
        c = self.counter.get(name, 0)
        self.counter[name] = (c + 1) & 0x0F
        return c


def _group(fields, mapping):
    out = {}
    for field, (msg, sig) in mapping.items():
        if field in fields:
            out.setdefault(msg, {})[sig] = fields[field]
    return out


def sim_tick_frames(tx, sensor, op, params_digest=0):
    """The 9 frames of tick sensor['seq'] in sending order (raw ints in)."""
    groups = _group(sensor, SENSOR_SIGNALS)
    groups.update(_group(op, OPERATOR_SIGNALS))
    groups["SimParams"] = {"SimParamsDigest": params_digest}
    groups["Sync"] = {"Sync_Seq": sensor["seq"]}
    return [encode(n, groups.get(n, {}), tx.next(n), seq=sensor["seq"]) for n in SIM_ORDER]


def ctrl_tick_frames(tx, cmd, rejects=(0,) * 6, instance_id=DEFAULT_INSTANCE_ID, params_digest=0):
    groups = _group(cmd, COMMAND_SIGNALS)
    groups["Identity"] = {"InstanceId": instance_id}
    groups["NodeParams"] = {"NodeParamsDigest": params_digest}
    groups["Heartbeat"] = {s: min(r, 255) for s, r in zip(HEARTBEAT_SIGNALS, rejects)}
    return [encode(n, groups.get(n, {}), tx.next(n), seq=cmd["seq"]) for n in CTRL_ORDER]


def command_from_frames(frames):
    """Decodes the controller's answer (a list of (id, bytes)); raises on E2E errors."""
    cmd, hb = {}, None
    for fid, data in frames:
        if not e2e_ok(fid, data):
            raise ValueError("bad CRC/DLC on 0x%03X" % fid)
        msg = DB.get_message_by_frame_id(fid)
        sig = decode(fid, data)
        if msg.name == "Status":
            cmd["watchdog"] = sig["Watchdog"]
        if msg.name == "Heartbeat":
            hb = dict(zip(REJECT_KINDS, (sig[s] for s in HEARTBEAT_SIGNALS)))
            continue
        for field, (m, s) in IDENT_SIGNALS.items():
            if m == msg.name:
                cmd[field] = sig[s]
        for field, (m, s) in COMMAND_SIGNALS.items():
            if m == msg.name:
                cmd[field] = sig[s]
    return cmd, hb
