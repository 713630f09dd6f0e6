#!/usr/bin/env python3
"""bound_lcm_decode.py FILE.c...: post-processes the C that lcm-gen writes
(1.3.1 and 1.5.3 write the same decode), in place, before it is compiled.

lcm-gen sizes a variable-length array from the message's own count field and
allocates it before reading a single element, and its decode returns on an
error without freeing what it allocated. So one crafted datagram makes any C
subscriber request 0xfffffffffffff800 bytes (a negative count), allocate
gigabytes (a huge one) or leak (a truncated message). Three edits fix it:

1. Before each array allocation in a decode, the count is checked against
   the bytes left in the message: negative, or more elements than those bytes
   can hold, and the decode fails (-1) before allocating. Every allocation is
   then at most the message's own size. Only arrays of primitive types are
   handled: an array of structs makes this script fail, so a new message type
   cannot slip past it unchecked.
2. TYPE_decode zeroes the message first and, when the decode fails, frees
   what it had allocated (the generated cleanup, which frees NULL safely).
3. A subscription's handler stub, instead of printing "error N decoding
   TYPE!!!" on stderr for every datagram that does not decode, calls the
   user's handler with msg NULL, so the subscriber counts decode errors in
   its link statistics and logs them at the rate it chooses.

lcmtypes/README.md ("Decoding hostile input") states the limit. Each edit
must apply exactly where expected: a pattern that matches nothing fails the
build rather than leaving a decode unbounded.
"""
import re
import sys

# the wire size of each primitive element: a count claiming more elements than
# the bytes left can hold is refused
WIRE_SIZE = {"int8_t": 1, "uint8_t": 1, "int16_t": 2, "int32_t": 4, "int64_t": 8, "float": 4, "double": 8}

ALLOC = re.compile(r"^(?P<ind>\s*)(?P<dst>p\[element\]\.\w+) = \((?P<type>[\w ]+)\*\) "
                   r"lcm_malloc\(sizeof\((?P=type)\) \* (?P<count>p\[element\]\.\w+)\);$")
DECODE_TOP = re.compile(r"^(?P<ind>\s*)thislen = __(?P<name>\w+)_decode_array\(buf, offset \+ pos, "
                        r"maxlen - pos, p, 1\);\n(?P=ind)if \(thislen < 0\) return thislen; else pos \+= thislen;$",
                        re.M)
STUB_ERR = re.compile(r"^(?P<ind>\s*)fprintf \(stderr, \"error %d decoding (?P<name>\w+)!!!\\n\", status\);$", re.M)


class Unexpected(Exception):
    pass


def bound_allocations(lines):
    """Edit 1, in the decode functions only (the copy function allocates too)."""
    out, n = [], 0
    for i, line in enumerate(lines):
        m = ALLOC.match(line)
        if m and i + 1 < len(lines) and "maxlen - pos" in lines[i + 1]:
            t = m.group("type").strip()
            if t not in WIRE_SIZE:
                raise Unexpected(f"an array of {t} ({m.group('dst')}): only primitive arrays are bounded")
            c, ind = m.group("count"), m.group("ind")
            out.append(f"{ind}/* bound_lcm_decode.py: the count against the bytes left, before allocating */\n")
            out.append(f"{ind}if ({c} < 0 || {c} > (maxlen - pos) / {WIRE_SIZE[t]}) return -1;\n")
            n += 1
        out.append(line)
    return out, n


def process(text):
    lines, n_alloc = bound_allocations(text.splitlines(keepends=True))
    text = "".join(lines)

    def clean_on_error(m):
        ind, name = m.group("ind"), m.group("name")
        return (f"{ind}/* bound_lcm_decode.py: zeroed first, freed on an error */\n"
                f"{ind}memset(p, 0, sizeof(*p));\n"
                f"{ind}thislen = __{name}_decode_array(buf, offset + pos, maxlen - pos, p, 1);\n"
                f"{ind}if (thislen < 0) {{ __{name}_decode_array_cleanup(p, 1); return thislen; }} "
                f"else pos += thislen;")

    text, n_top = DECODE_TOP.subn(clean_on_error, text)

    def to_handler(m):
        ind, name = m.group("ind"), m.group("name")
        return (f"{ind}/* bound_lcm_decode.py: the handler counts it (msg NULL), no line per datagram */\n"
                f"{ind}{name}_subscription_t *hs = ({name}_subscription_t*) userdata;\n"
                f"{ind}hs->user_handler (rbuf, channel, NULL, hs->userdata);")

    text, n_stub = STUB_ERR.subn(to_handler, text)
    if n_top != 1 or n_stub != 1:
        raise Unexpected(f"{n_top} top-level decode(s) and {n_stub} handler stub(s) found: expected one of each")
    if "#include <string.h>" not in text:
        raise Unexpected("no #include <string.h> for memset")
    return text, n_alloc


def main(paths):
    if not paths:
        print("usage: bound_lcm_decode.py FILE.c...", file=sys.stderr)
        return 2
    for path in paths:
        with open(path) as f:
            text = f.read()
        if "bound_lcm_decode.py" in text:
            continue  # already processed
        try:
            text, n = process(text)
        except Unexpected as e:
            print(f"bound_lcm_decode.py: {path}: {e}: the generated code changed; fix this script", file=sys.stderr)
            return 1
        with open(path, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
