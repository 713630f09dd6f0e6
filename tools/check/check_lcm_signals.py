#!/usr/bin/env python3
"""Fails when the LCM messages of the loop drift from the signal table.

The fields of cm_sensor_t, cm_operator_t and cm_command_t are declared once, in
the signal table (firmware/include/cablemgr/cm_signals.h); the LCM types
sensor_t, operator_t and command_t are written from it at build time
(tools/gen/gen_lcm_types.py, into build/gen/lcm). This check reads what came out
with a reader of its own and holds it to the table, so that a generator (or
template) error cannot pass unseen:
  - every row of struct S has a field of the same name in S_t, of an LCM type
    that holds the row's raw range (min..max in LSB);
  - the rows' fields come in the table's order (the table is the schema's order);
  - every other field of S_t is one of the loop's envelope fields below (run and
    controller identity, time, digest, the nested operator command), which are
    not cm_io.h fields and have no row.

Usage: check_lcm_signals.py [--root DIR] [--lcm-dir DIR]   (exit 1 and one line per problem;
       DIR defaults to ROOT/build/gen/lcm)
"""
import argparse
import os
import re
import sys

SIGNALS_H = "firmware/include/cablemgr/cm_signals.h"
LCMTYPES = "build/gen/lcm"
STRUCT_OF = {"sensor": "sensor_t", "operator": "operator_t", "command": "command_t"}
# S_t fields that are the loop's, not cm_io.h's (lcmtypes/README.md says what each does)
ENVELOPE = {
    "sensor_t": {"run_id", "sim_time_us", "params_digest", "op"},
    "operator_t": set(),
    "command_t": {"run_id", "instance_id", "params_digest", "watchdog"},
}
# the integers each LCM type holds (byte is unsigned in LCM's C and Python)
LCM_RANGE = {
    "boolean": (0, 1),
    "byte": (0, 255),
    "int8_t": (-(2**7), 2**7 - 1),
    "int16_t": (-(2**15), 2**15 - 1),
    "int32_t": (-(2**31), 2**31 - 1),
    "int64_t": (-(2**63), 2**63 - 1),
}
ROW = re.compile(r"^#define CM_SIG_(\w+)\s+(sensor|operator|command),\s*(\w+),\s*\w+,\s*\w+,\s*-?\d+,\s*-?\d+,"
                 r'\s*"[^"]*",\s*(-?\d+),\s*(-?\d+),\s*\w+,\s*"[^"]*"\s*$')
STRUCT = re.compile(r"^\s*struct\s+(\w+)\s*$")
FIELD = re.compile(r"^\s*(\w+)\s+(\w+)\s*(\[[^\]]*\])?\s*;")


def table_rows(root):
    rows = []
    with open(os.path.join(root, SIGNALS_H), encoding="utf-8") as f:
        for line in f:
            m = ROW.match(line)
            if not m and re.match(r"#define CM_SIG_\w+\s+(sensor|operator|command)\b", line):
                raise SystemExit(f"{SIGNALS_H}: {line.split()[1]}: not a row of the signal table's 11 columns")
            if m:
                rows.append(dict(row=m[1], struct=STRUCT_OF[m[2]], field=m[3], min=int(m[4]), max=int(m[5])))
    return rows


def lcm_fields(d):
    """{struct name: [(field, type, file:line)]} of every .lcm file in folder d."""
    structs = {}
    for fn in sorted(os.listdir(d)):
        if not fn.endswith(".lcm"):
            continue
        cur = None
        with open(os.path.join(d, fn), encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                line = line.split("//")[0]
                m = STRUCT.match(line)
                if m:
                    cur = structs.setdefault(m[1], [])
                    continue
                m = FIELD.match(line)
                if m and cur is not None and m[1] != "package":
                    cur.append((m[2], m[1], f"{os.path.join(d, fn)}:{n}"))
    return structs


def check(root, lcm_dir):
    problems = []
    rows = table_rows(root)
    if not rows:
        return [f"{SIGNALS_H}: no rows read"]
    if not os.path.isdir(lcm_dir):
        return [f"{lcm_dir}: no such folder (make lcm-types writes it)"]
    structs = lcm_fields(lcm_dir)
    for name in sorted(set(STRUCT_OF.values())):
        if name not in structs:
            problems.append(f"{lcm_dir}/: no struct {name}")
            continue
        fields = {f: (t, where) for f, t, where in structs[name]}
        mine = [r for r in rows if r["struct"] == name]
        for r in mine:
            if r["field"] not in fields:
                problems.append(f"{SIGNALS_H}: CM_SIG_{r['row']}: {name} has no field {r['field']}")
                continue
            t, where = fields[r["field"]]
            lo, hi = LCM_RANGE.get(t, (None, None))
            if lo is None or r["min"] < lo or r["max"] > hi:
                problems.append(f"{where}: {name}.{r['field']} is {t}, which does not hold "
                                f"{r['min']}..{r['max']} (CM_SIG_{r['row']})")
        order = [f for f, _, _ in structs[name] if any(r["field"] == f for r in mine)]
        if order != [r["field"] for r in mine if r["field"] in fields]:
            problems.append(f"{lcm_dir}: {name}: the signal fields are not in the table's order "
                            f"({', '.join(order)})")
        for f, _, where in structs[name]:
            if f not in ENVELOPE[name] and not any(r["field"] == f for r in mine):
                problems.append(f"{where}: {name}.{f}: no row in {SIGNALS_H} and not an envelope field "
                                "(tools/check/check_lcm_signals.py)")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    ap.add_argument("--lcm-dir", help="the generated .lcm files (default ROOT/build/gen/lcm)")
    args = ap.parse_args()
    root = os.path.abspath(args.root)
    problems = check(root, os.path.abspath(args.lcm_dir or os.path.join(root, LCMTYPES)))
    for p in problems:
        print(p)
    if problems:
        print(f"check_lcm_signals: {len(problems)} problem(s)", file=sys.stderr)
        return 1
    print("check_lcm_signals: sensor_t, operator_t and command_t carry the signal table's fields, in its order")
    return 0


if __name__ == "__main__":
    sys.exit(main())
