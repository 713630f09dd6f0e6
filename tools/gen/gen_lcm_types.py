#!/usr/bin/env python3
"""Writes an LCM type of the loop from its template and the signal table.

sensor_t, operator_t and command_t carry the fields of cm_sensor_t,
cm_operator_t and cm_command_t, which are the signal table's rows
(firmware/include/cablemgr/cm_signals.h). Their templates
(lcmtypes/NAME.lcm.in) hold only what the table does not: the loop's own
fields (run and controller identity, time, digest, the nested operator
command), the comments, and where the rows go:

    @signal FIELD@   that one row (the struct's row whose field is FIELD)
    @signals@        every row of the struct not placed by name, in the table's order

each on a line of its own, its indentation kept. The rows must come out in the
table's order (the wire's): a template that places them otherwise fails. A
row's LCM type is the narrowest that holds its C type (LCM has no unsigned
types but byte): uint8_t -> byte, uint16_t -> int32_t, int32_t -> int32_t,
uint32_t -> int64_t; a row whose range its C type does not hold fails.

The output is written at build time (build/gen/lcm/, never committed): a new
signal is one row of the table, and every LCM type that mirrors it follows.

Usage: gen_lcm_types.py TEMPLATE OUT [--signals CM_SIGNALS_H]   (exit 1 and FILE:LINE: why)
"""
import argparse
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SIGNALS_H = "firmware/include/cablemgr/cm_signals.h"

# C type -> (its range, the LCM type that holds it)
C_TYPES = {
    "uint8_t": ((0, 2**8 - 1), "byte"),
    "uint16_t": ((0, 2**16 - 1), "int32_t"),
    "int32_t": ((-(2**31), 2**31 - 1), "int32_t"),
    "uint32_t": ((0, 2**32 - 1), "int64_t"),
}
ROW = re.compile(r'^#define CM_SIG_(\w+)\s+(sensor|operator|command),\s*(\w+),\s*(\w+),\s*(\w+),\s*(-?\d+),\s*(-?\d+),'
                 r'\s*"([^"]*)",\s*(-?\d+),\s*(-?\d+),\s*(\w+),\s*"([^"]*)"\s*$')
PLACE = re.compile(r"^(\s*)@signal (\w+)@\s*$")
REST = re.compile(r"^(\s*)@signals@\s*$")
STRUCT = re.compile(r"^\s*struct\s+(\w+)_t\s*$")


class Error(Exception):
    pass


def table_rows(path):
    """The rows of the signal table, in its order: dicts of their columns."""
    rows = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if not re.match(r"#define CM_SIG_\w+\s+(sensor|operator|command)\b", line):
                continue
            m = ROW.match(line)
            if not m:
                raise Error(f"{path}:{n}: a row of the signal table that does not read as one (11 columns: "
                            "struct, field, message, signal, lsb num, den, unit, min, max, type, doc)")
            r = dict(row=m[1], struct=m[2], field=m[3], message=m[4], signal=m[5], num=int(m[6]),
                     den=int(m[7]), unit=m[8], min=int(m[9]), max=int(m[10]), ctype=m[11], doc=m[12],
                     where=f"{path}:{n}")
            if r["ctype"] not in C_TYPES:
                raise Error(f"{r['where']}: CM_SIG_{r['row']}: C type {r['ctype']} is none of "
                            f"{', '.join(C_TYPES)}")
            lo, hi = C_TYPES[r["ctype"]][0]
            if r["min"] < lo or r["max"] > hi:
                raise Error(f"{r['where']}: CM_SIG_{r['row']}: {r['ctype']} does not hold "
                            f"{r['min']}..{r['max']}")
            rows.append(r)
    if not rows:
        raise Error(f"{path}: no rows read")
    return rows


def lsb_text(r):
    lsb = f"{r['num']}" if r["den"] == 1 else f"{r['num']}/{r['den']}"
    return f"LSB {lsb} {r['unit']}".rstrip() if r["unit"] else f"LSB {lsb}"


def field_line(indent, r):
    lcm = C_TYPES[r["ctype"]][1]
    decl = f"{lcm:<7} {r['field']};"
    return (f"{indent}{decl:<30} // {r['doc']} ({lsb_text(r)}, {r['min']}..{r['max']}; "
            f"cm_io.h {r['ctype']})\n")


def generate(template, rows):
    with open(template, encoding="utf-8") as f:
        lines = f.readlines()
    struct = None
    for line in lines:
        m = STRUCT.match(line.split("//")[0])
        if m:
            struct = m[1]
            break
    mine = [r for r in rows if r["struct"] == struct]
    if not mine:
        raise Error(f"{template}: struct {struct}_t: the signal table has no {struct} rows")
    by_field = {r["field"]: r for r in mine}
    named = set()
    for n, line in enumerate(lines, 1):
        m = PLACE.match(line)
        if m:
            if m[2] not in by_field:
                raise Error(f"{template}:{n}: @signal {m[2]}@: no {struct} row has the field {m[2]}")
            named.add(m[2])
    out, placed = [], []
    rest_done = False
    for n, line in enumerate(lines, 1):
        if "@" not in line:
            out.append(line)
            continue
        m, rest = PLACE.match(line), REST.match(line)
        if m:
            take = [by_field[m[2]]]
        elif rest and not rest_done:
            take = [r for r in mine if r["field"] not in named]
            rest_done = True
        else:
            raise Error(f"{template}:{n}: '@' outside @signal FIELD@ or one @signals@ line")
        indent = (m or rest)[1]
        out.extend(field_line(indent, r) for r in take)
        placed.extend(r["field"] for r in take)
    if not rest_done:
        raise Error(f"{template}: no @signals@ line: a new {struct} row would have nowhere to go")
    if placed != [r["field"] for r in mine]:
        raise Error(f"{template}: the rows come out as {', '.join(placed)}, not in the table's order "
                    f"({', '.join(r['field'] for r in mine)}): the order is the wire's")
    name = os.path.basename(template)[: -len(".in")]
    return (f"// {name}: generated by tools/gen/gen_lcm_types.py from lcmtypes/{name}.in and the signal table\n"
            f"// ({SIGNALS_H}); edit those, not this file.\n") + "".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("template")
    ap.add_argument("out")
    ap.add_argument("--signals", default=os.path.join(ROOT, SIGNALS_H))
    args = ap.parse_args()
    try:
        text = generate(args.template, table_rows(args.signals))
    except Error as e:
        print(f"gen_lcm_types: {e}", file=sys.stderr)
        return 1
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out + ".tmp", "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(args.out + ".tmp", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
