#!/usr/bin/env python3
"""Worst-case stack depth of a Cortex-M image from GCC's -fstack-usage /
-fcallgraph-info=su output (the .ci files under a build directory).

usage: stack_depth.py [--total] DIR ROOT [ISR...]

The depth of a root is the largest sum of frame sizes along its call tree.
ISRs nest on top of the main chain with a hardware exception frame (32 B, 104
with the FP context). A cycle (recursion), a dynamic frame or a function
pointer call makes the bound unknown and fails. libgcc helpers (__aeabi_*)
have no .su data: they are counted as LIBGCC_FRAME bytes each (their frames
are a few registers; 64 is a safe allowance)."""
import re
import sys
from pathlib import Path

LIBGCC_FRAME = 64
BUILTIN_ZERO = {"memcpy", "memset", "memmove", "memcmp"}  # ours: they have .ci nodes


def load(d):
    size, edges, fp = {}, {}, set()
    for ci in Path(d).rglob("*.ci"):
        for line in ci.read_text().splitlines():
            m = re.match(r'node: \{ title: "([^"]+)" label: "([^"]*)"', line)
            if m:
                title, label = m.groups()
                s = re.search(r"\\n(\d+) bytes \((\w+)", label)
                if s:
                    if s.group(2) == "dynamic":
                        fp.add(title)
                    size[title] = max(size.get(title, 0), int(s.group(1)))
                continue
            m = re.match(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', line)
            if m:
                edges.setdefault(m.group(1), set()).add(m.group(2))
    return size, edges, fp


def resolve(name, size):
    if name in size:
        return name
    base = name.split(":")[-1]
    return base if base in size else name


def depth(root, size, edges, fp, path=()):
    root = resolve(root, size)
    if root in path:
        raise SystemExit("recursion: " + " -> ".join(path + (root,)))
    if root in fp:
        raise SystemExit("dynamic stack frame in " + root)
    if root == "__indirect_call":
        raise SystemExit("indirect call below " + " -> ".join(path))
    own = size.get(root, LIBGCC_FRAME if root.startswith("__") else None)
    if own is None:
        raise SystemExit("no stack data for %s (called from %s)" % (root, path[-1] if path else "-"))
    best, chain = 0, ()
    for callee in edges.get(root, ()):
        d, c = depth(callee, size, edges, fp, path + (root,))
        if d > best:
            best, chain = d, c
    return own + best, (root.split(":")[-1],) + chain


def main(argv):
    total_only = argv[:1] == ["--total"]
    if total_only:
        argv = argv[1:]
    d, roots = argv[0], argv[1:]
    size, edges, fp = load(d)
    frame = 104 if "/m4" in d or "an386" in d else 32
    main_d, main_c = depth(roots[0], size, edges, fp)
    total = main_d
    lines = ["stack: %s %d B (%s)" % (roots[0], main_d, " > ".join(main_c))]
    for isr in roots[1:]:
        isr_d, isr_c = depth(isr, size, edges, fp)
        total += frame + isr_d
        lines.append("stack: %s %d B + %d B exception frame" % (isr, isr_d, frame))
    lines.append("stack: worst total %d B" % total)
    print(total if total_only else "\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1:])
