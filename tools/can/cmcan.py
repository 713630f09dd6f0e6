"""The lockstep loop's CAN frames in Python: cantools against the DBC
(firmware/can/cablemgr.dbc) plus the E2E layer (rolling counter, CRC-8
SAE-J1850 over the ID and bytes 1..7). Field names are those of cm_io.h; raw
signal values are those integers unchanged. Which field rides in which
signal is read from the signal table, firmware/include/cablemgr/cm_signals.h."""

import os
import re

import cantools
from cantools.database.can.c_source import camel_to_snake_case

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DBC_PATH = os.path.join(ROOT, "firmware", "can", "cablemgr.dbc")
DB = cantools.database.load_file(DBC_PATH)

SIGNALS_H = os.path.join(ROOT, "firmware", "include", "cablemgr", "cm_signals.h")

# The signal table's rows (cm_signals.h): one #define per row, all columns on
# one line, message and signal named as cantools' C code names them.
_ROW = re.compile(r'^#define CM_SIG_(\w+)\s+(sensor|operator|command),\s*(\w+),\s*(\w+),\s*(\w+),\s*(-?\d+),'
                  r'\s*(-?\d+),\s*"([^"]*)",\s*(-?\d+),\s*(-?\d+),\s*\w+,\s*"[^"]*"\s*$')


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
                if re.match(r"#define CM_SIG_\w+\s+(sensor|operator|command)\b", line):
                    raise ValueError("%s: %s: not a row of the signal table's 11 columns" %
                                     (SIGNALS_H, line.split()[1]))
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
    """The signals of each message from a dict of cm_io.h fields; a field the dict does not
    give is 0, as in a zeroed struct (so a caller written before a new signal still works)."""
    out = {}
    for field, (msg, sig) in mapping.items():
        out.setdefault(msg, {})[sig] = fields.get(field, 0)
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


# ---- the parameter digest (firmware/can/README.md, "Parameter digest") -----
# The canonical listing: the scalar rows of CM_PARAMS, 5 goal-table counts, then the used
# entries of the five goal-table arrays, each a 32-bit two's-complement
# little-endian integer; the digest is CRC-32/ISO-HDLC (zlib.crc32) over it.

import math  # noqa: E402
import struct  # noqa: E402
import zlib  # noqa: E402

PARAMS_H = os.path.join(ROOT, "firmware", "include", "cablemgr", "cm_params.h")


def _param_rows():
    """The scalar rows of CM_PARAMS (cm_params.h) in declaration order, which
    is the digest's: [(config key, cm_params_t field, LSBs per SI unit,
    default in LSB)]. Read from the table itself, so a new row needs no edit
    here."""
    with open(PARAMS_H) as f:
        text = f.read()
    rows = {}
    for m in re.finditer(r"^#define (CM_PAR_\w+)\s+(\w+),\s*\w+,\s*(-?\d+),\s*\"(\w+)\",\s*(\d+),\s*(\d+),",
                         text, re.M):
        rows[m[1]] = (m[4], m[2], int(m[6]) / int(m[5]), int(m[3]))
    body = text[text.index("#define CM_PARAMS(X)"):]
    body = body[:body.index("/* clang-format on */")]
    order = re.findall(r"CM_PAR_ROW\(X,\s*(CM_PAR_\w+)\)", body)
    return [rows[r] for r in order]


# (config key, cm_params_t field, LSBs per SI unit), in canonical order
PARAM_SCALARS = [(k, f, s) for k, f, s, _ in _param_rows()]

# (config key in [goal_table], array field, its count field, LSBs per SI unit)
PARAM_TABLES = [
    ("speed_mps", "speed_mmps", "n_speed", 1000),
    ("depth_m", "depth_cm", "n_depth", 100),
    ("lateral_m", "lateral_dm", "n_lateral", 10),
    ("scope_m", "scope_mm", "n_scope", 1000),
    ("tension_n", "tension_cn", "n_tension", 100),
]


def default_params():
    """CM_PARAMS_DEFAULT (cm_params.h) as {field: int or [ints]}."""
    with open(PARAMS_H) as f:
        text = f.read()
    body = text[text.index("#define CM_PARAMS_DEFAULT"):].replace("\\\n", " ")
    body = body[:body.index("\n")]
    out = {}
    for m in re.finditer(r"\.(\w+)\s*=\s*(\{[^{}]*\}|-?\d+)", body):
        v = m[2]
        out[m[1]] = [int(x) for x in v.strip("{}").split(",") if x.strip()] if v.startswith("{") else int(v)
    out.update({f: d for _, f, _, d in _param_rows()})
    return out


def _llround(x):
    return int(math.copysign(math.floor(abs(x) + 0.5), x))


def params_from_config(path):
    """The parameters a config or scenario file sets ([controller] and
    [goal_table], the rest skipped), over the defaults, as cm_config_load reads
    them: llround(value x LSBs per unit); a [goal_table] key replaces its list,
    indented lines continue it. No range checks: cm_config_load refuses what
    cm_params_check refuses."""
    p = default_params()
    scalars = {k: (f, s) for k, f, s in PARAM_SCALARS}
    tables = {k: (f, n, s) for k, f, n, s in PARAM_TABLES}
    section, last = None, None
    with open(path) as f:
        for raw in f:
            line = re.sub(r"\s;.*$", "", raw.rstrip("\n"))  # inline comments: ' ;' (inih's default)
            if not line.strip() or line.lstrip()[0] in ";#":
                continue
            if line[0] in " \t" and last:  # a continuation of the list before
                field, _, scale = tables[last]
                p[field] += [_llround(float(x) * scale) for x in line.split(",") if x.strip()]
                continue
            m = re.match(r"^\[(\w+)\]", line.strip())
            if m:
                section, last = m[1], None
                continue
            key, _, value = line.partition("=")
            key, value = key.strip(), value.strip()
            last = None
            if section == "controller" and key in scalars:
                field, scale = scalars[key]
                p[field] = _llround(float(value) * scale)
            elif section == "goal_table" and key in tables:
                field, _, scale = tables[key]
                p[field] = [_llround(float(x) * scale) for x in value.split(",") if x.strip()]
                last = key
    for _, field, count, _ in PARAM_TABLES:
        p[count] = len(p[field])
    return p


def canonical_items(p):
    """The canonical listing: [(name, index or None, value)] in digest order."""
    items = [(f, None, p[f]) for _, f, _ in PARAM_SCALARS]
    items += [("goal." + n, None, p[n]) for _, _, n, _ in PARAM_TABLES]
    for _, f, n, _ in PARAM_TABLES:
        items += [("goal." + f, i, v) for i, v in enumerate(p[f][:p[n]])]
    return items


def params_digest(p):
    """CRC-32 (IEEE 802.3 / ISO-HDLC, as zlib.crc32) of the canonical listing."""
    data = b"".join(struct.pack("<i", v) for _, _, v in canonical_items(p))
    return zlib.crc32(data) & 0xFFFFFFFF


def config_digest(path):
    return params_digest(params_from_config(path))


if __name__ == "__main__":
    import sys

    if len(sys.argv) == 3 and sys.argv[1] == "digest":
        print("%08x" % config_digest(sys.argv[2]))
    elif len(sys.argv) == 3 and sys.argv[1] == "listing":
        for name, index, value in canonical_items(params_from_config(sys.argv[2])):
            print(name if index is None else "%s[%d]" % (name, index), value)
    else:
        sys.exit("usage: cmcan.py digest|listing CONFIG_FILE (a node config or a scenario file)")
