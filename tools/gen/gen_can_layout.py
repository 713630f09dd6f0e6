"""Writes the DBC's frame layout as a C header (build/gen, never committed):
per message its ID and DLC, per signal its start bit, length, signedness,
scale (as a fraction), offset, unit, raw range and the cm_io.h field it
carries. tests/can/test_cm_can_dbc.c checks the firmware codec against it (a
moved, resized or re-ID'd signal fails the unit tests) and the signal table
(cm_signals.h) against it (a row whose LSB, range or unit the DBC does not
share fails them too).

    python tools/gen/gen_can_layout.py firmware/can/cablemgr.dbc OUT.h
"""
import os
import re
import sys
from fractions import Fraction

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "can"))
import cmcan  # noqa: E402  (the field <-> signal map of the harness)


def upper_snake(name):
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).upper()


def main(dbc_path, out_path):
    import cantools
    from cantools.database.can.c_source import camel_to_snake_case
    db = cantools.database.load_file(dbc_path)
    where = {}
    for field, (msg, sig) in cmcan.SENSOR_SIGNALS.items():
        where[(msg, sig)] = "s->" + field
    for field, (msg, sig) in cmcan.OPERATOR_SIGNALS.items():
        where[(msg, sig)] = "op->" + field
    for field, (msg, sig) in cmcan.COMMAND_SIGNALS.items():
        where[(msg, sig)] = "c->" + field
    where[("Sync", "Sync_Seq")] = "s->seq"
    where[("SimParams", "SimParamsDigest")] = "sim_digest"
    for field, (msg, sig) in cmcan.IDENT_SIGNALS.items():
        where[(msg, sig)] = "id->" + field
    lines = ["/* Generated from %s by tools/gen/gen_can_layout.py: do not edit. */" % os.path.basename(dbc_path),
             "#ifndef CM_CAN_DBC_H", "#define CM_CAN_DBC_H", "", "#include <stdint.h>", "",
             '#include "cablemgr/cm_can.h"', '#include "cablemgr/cm_io.h"', ""]
    for m in db.messages:
        lines.append("#define CM_DBC_ID_%s 0x%03Xu" % (upper_snake(m.name), m.frame_id))
        lines.append("#define CM_DBC_DLC_%s %du" % (upper_snake(m.name), m.length))
    lines += ["#define CM_DBC_N_MESSAGES %du" % len(db.messages), "",
              "typedef struct {", "    uint16_t id;", "    const char *name;",
              "    const char *snake; /* message.signal as cantools' C code names them */",
              "    uint8_t start, length, is_signed;",
              "    int64_t raw_min, raw_max;",
              "    int64_t scale_num, scale_den, offset_num, offset_den; /* exact: the DBC's decimals */",
              "    const char *unit;",
              "    int field; /* index for cm_dbc_field(), -1: E2E or a heartbeat count */", "} cm_dbc_signal_t;", "",
              "static const cm_dbc_signal_t cm_dbc_signals[] = {"]
    getters = []
    for m in db.messages:
        for s in m.signals:
            assert s.byte_order == "little_endian", (m.name, s.name)
            key = (m.name, s.name)
            idx = -1
            if key in where:
                idx = len(getters)
                getters.append(where[key])
            lo = round((s.minimum - s.offset) / s.scale)
            hi = round((s.maximum - s.offset) / s.scale)
            scale, offset = Fraction(str(s.scale)), Fraction(str(s.offset))
            lines.append('    {0x%03Xu, "%s.%s", "%s.%s", %d, %d, %d, %dLL, %dLL, %dLL, %dLL, %dLL, %dLL, "%s", %d},' %
                         (m.frame_id, m.name, s.name, camel_to_snake_case(m.name), camel_to_snake_case(s.name),
                          s.start, s.length, int(s.is_signed), lo, hi, scale.numerator, scale.denominator,
                          offset.numerator, offset.denominator, s.unit or "", idx))
    lines += ["};", "#define CM_DBC_N_SIGNALS (sizeof cm_dbc_signals / sizeof cm_dbc_signals[0])", "",
              "/* The raw value of cm_dbc_signals[].field from the structs. */",
              "static inline int64_t cm_dbc_field(int i, const cm_sensor_t *s, const cm_operator_t *op,",
              "                                   const cm_command_t *c, const cm_can_ident_t *id, uint32_t sim_digest)",
              "{",
              "    switch (i) {"]
    for i, g in enumerate(getters):
        lines.append("    case %d:" % i)
        lines.append("        return (int64_t)%s;" % g)
    lines += ["    default:", "        (void)s;", "        (void)op;", "        (void)c;", "        (void)id;", "        (void)sim_digest;", "        return 0;", "    }",
              "}", "", "#endif", ""]
    tmp = out_path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, out_path)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
