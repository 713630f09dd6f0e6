#!/usr/bin/env python3
"""Worst-case stack depth of a Cortex-M image from GCC's -fstack-usage /
-fcallgraph-info=su output (the .ci files under a build directory).

usage: stack_depth.py [--total] [--indirect CALLERS=TARGETS]... DIR[:DIR...] ELF ROOT [ISR...]

Several DIRs (joined with ":") serve an image linked from objects of more
than one build directory (the PIL image uses the M0+ image's core objects).

The depth of a root is the largest sum of frame sizes along its call tree.
ISRs nest on top of the main chain with a hardware exception frame (32 B, 104
with the FP context). A cycle (recursion), a dynamic frame or a function
pointer call makes the bound unknown and fails. Functions compiled without
-fstack-usage (libgcc's __aeabi_* helpers) are measured from the image's
disassembly: every push, vpush and `sub sp` in the body counts (an upper
bound), and their `bl` targets are followed."""
import re
import sys
from pathlib import Path

import subprocess


def load(d):
    size, edges, fp = {}, {}, set()
    for ci in (c for one in d.split(":") for c in Path(one).rglob("*.ci")):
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


def disassembly_frames(elf, size, edges):
    """Frames and calls of the functions the .ci files do not describe."""
    out = subprocess.run(["arm-none-eabi-objdump", "-d", elf], check=True, capture_output=True, text=True).stdout
    fn = None
    frames, calls = {}, {}
    for line in out.splitlines():
        m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
        if m:
            fn = m.group(1)
            frames[fn] = 0
            calls[fn] = set()
            continue
        if fn is None:
            continue
        m = re.search(r"\t(push|stmdb|vpush)(?:\.w)?\t(?:sp!, )?\{([^}]*)\}", line)
        if m:
            regs = 0
            for part in m.group(2).split(","):
                part = part.strip()
                r = re.match(r"[rsd](\d+)-[rsd](\d+)", part)
                regs += (int(r.group(2)) - int(r.group(1)) + 1) if r else 1
            frames[fn] += regs * (8 if m.group(2).strip().startswith("d") else 4)
            continue
        m = re.search(r"\tsub(?:\.w)?\tsp, (?:sp, )?#(\d+)", line)
        if m:
            frames[fn] += int(m.group(1))
            continue
        m = re.search(r"\tbl\t[0-9a-f]+ <([^>+]+)>", line)
        if m:
            calls[fn].add(m.group(1))
    for fn, fr in frames.items():
        if fn not in size:
            size[fn] = fr
            edges[fn] = calls[fn]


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
    own = size.get(root)
    if own is None and root.startswith("__aeabi_") and path:
        # a helper GCC's call graph names but the code generator replaced
        # (e.g. a division by a constant): not in the image, never called
        return 0, ()
    if own is None:
        raise SystemExit("no stack data for %s (called from %s)" % (root, path[-1] if path else "-"))
    best, chain = 0, ()
    for callee in edges.get(root, ()):
        d, c = depth(callee, size, edges, fp, path + (root,))
        if d > best:
            best, chain = d, c
    return own + best, (root.split(":")[-1],) + chain


def bind_indirect(edges, spec):
    """--indirect CALLERS=TARGETS: the function pointer calls in CALLERS (base
    names, comma-separated) reach exactly TARGETS, as the image's own call
    sites show (e.g. cm_params_digest hands cm_params_visit only crc_item)."""
    callers, targets = (set(x.split(",")) for x in spec.split("=", 1))
    full = {t for t in set(edges) | {c for cs in edges.values() for c in cs} if t.split(":")[-1] in targets}
    if len(full) < len(targets):
        raise SystemExit("--indirect %s: a target has no stack data" % spec)
    for title, callees in edges.items():
        if title.split(":")[-1] in callers and "__indirect_call" in callees:
            callees.discard("__indirect_call")
            callees.update(full)


def main(argv):
    total_only = argv[:1] == ["--total"]
    if total_only:
        argv = argv[1:]
    indirect = []
    while argv[:1] == ["--indirect"]:
        indirect.append(argv[1])
        argv = argv[2:]
    d, elf, roots = argv[0], argv[1], argv[2:]
    size, edges, fp = load(d)
    for spec in indirect:
        bind_indirect(edges, spec)
    disassembly_frames(elf, size, edges)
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
