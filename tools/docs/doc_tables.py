#!/usr/bin/env python3
"""The measured tables of the docs, kept honest.

A measured table (or paragraph of measured numbers) in a doc sits between markers:

    <!-- bench:NAME begin -->          written by `make bench` (the bench's own output)
    <!-- measured:NAME begin -->       written by hand from a run, stamped
    <!-- derived:NAME begin from=PATH -->   generated from a committed artefact PATH
    ...
    <!-- NAME end -->

Every block starts with its stamp, one line naming the command that produced it and the
date: "Measured by `COMMAND`, YYYY-MM-DD ...". Usage:

    doc_tables.py capture --cmd 'make bench-x' [--input FILE] NAME[:K][^][+]...
        writes the K-th (default 1st) Markdown table of the bench's output (FILE, or stdin,
        echoed; with ^ / +, and the paragraph before / after it), stamped, into every doc's bench:NAME
        block. tools/bench/bench_doc.sh runs a bench and does this when it succeeds.
    doc_tables.py derive NAME      rewrites the derived:NAME blocks from their artefact.
    doc_tables.py csv-from-sweep RESULTS.parquet OUT.csv COLUMN... [--keys K]   (a study's
        artefact; rows sorted by the first K columns, default 2)
    doc_tables.py params           prints the controller's parameters (their table in
        firmware/include/cablemgr/cm_params.h) as a Markdown table.
    doc_tables.py rederive [--only WHAT...]   the docs' cheap numbers derived again from what
        measures them (quick runs, the ARM images, the envelope, a fast study, the paper pins:
        tools/docs/doc_rederive.py); exit 1 with one line per number that differs.
    doc_tables.py check            every block well formed and stamped (command, date), the
        commands' make targets and files exist, blocks of one name identical in every doc,
        derived blocks equal to what their artefact gives, every [controller] key a doc names
        a row of the parameter table. Exit 1 with one line per problem.
"""

import argparse
import csv
import datetime
import os
import re
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

# The docs that carry measured numbers (relative to the root); globs are expanded.
DOCS = [
    "README.md",
    "firmware/README.md",
    "firmware/can/README.md",
    "firmware/port/cortex-m/README.md",
    "sim/app/README.md",
    "sim/src/*/README.md",
    "sim/PARAMETERS.md",
    "sim/scenarios/README.md",
    "sim/studies/README.md",
    "lcmtypes/README.md",
    "tests/sim_3d/README.md",
]

KINDS = ("bench", "measured", "derived")
BEGIN_RE = re.compile(r"^<!-- (?P<kind>[a-z]+):(?P<name>[A-Za-z0-9_.-]+) begin(?: from=(?P<src>\S+))? -->$")
END_RE = re.compile(r"^<!-- (?P<name>[A-Za-z0-9_.-]+) end -->$")
ANY_MARK_RE = re.compile(r"<!--.*(\b(begin|end|begn|bgin)\b|[a-z]+:[A-Za-z0-9_.-]+)")  # anything meant as a marker
STAMP_RE = re.compile(r"^Measured by `(?P<cmd>[^`]+)`, (?P<date>\d{4}-\d{2}-\d{2})\b")


def doc_paths(root=ROOT):
    import glob

    out = []
    for pattern in DOCS:
        hits = sorted(glob.glob(os.path.join(root, pattern)))
        out += [os.path.relpath(h, root) for h in hits]
    return out


class Block:
    def __init__(self, doc, kind, name, src, begin, end, lines):
        self.doc, self.kind, self.name, self.src = doc, kind, name, src
        self.begin, self.end = begin, end  # line indexes of the markers
        self.lines = lines  # the lines between them

    @property
    def where(self):
        return f"{self.doc}:{self.begin + 1}"

    def stamp(self):
        for line in self.lines:
            if line.strip():
                return STAMP_RE.match(line.strip())
        return None


def parse(doc, text):
    """The blocks of one doc and the problems of its markers."""
    blocks, problems = [], []
    lines = text.split("\n")
    open_ = None
    for i, line in enumerate(lines):
        s = line.strip()
        if not (s.startswith("<!--") and ANY_MARK_RE.search(s)):  # a marker is a line of its own
            continue
        m = BEGIN_RE.match(s)
        if m:
            if m["kind"] not in KINDS:
                problems.append(f"{doc}:{i + 1}: unknown block kind {m['kind']!r} (one of {', '.join(KINDS)})")
                continue
            if open_:
                problems.append(f"{doc}:{i + 1}: block {m['name']} begins inside {open_[1]} (from line {open_[0] + 1})")
            if (m["kind"] == "derived") != bool(m["src"]):
                problems.append(f"{doc}:{i + 1}: a derived block, and only that, names its artefact (from=PATH)")
            open_ = (i, m["name"], m["kind"], m["src"])
            continue
        m = END_RE.match(s)
        if m:
            if not open_ or open_[1] != m["name"]:
                problems.append(f"{doc}:{i + 1}: end of {m['name']} without its begin")
                open_ = None
                continue
            blocks.append(Block(doc, open_[2], open_[1], open_[3], open_[0], i, lines[open_[0] + 1 : i]))
            open_ = None
            continue
        problems.append(f"{doc}:{i + 1}: malformed marker {s!r}")
    if open_:
        problems.append(f"{doc}:{open_[0] + 1}: block {open_[1]} has no end marker")
    return blocks, problems


def first_tables(text):
    """The Markdown tables in text, each a list of lines."""
    tables, cur = [], []
    for line in text.split("\n"):
        if line.startswith("|"):
            cur.append(line.rstrip())
        else:
            if len(cur) >= 2:
                tables.append(cur)
            cur = []
    if len(cur) >= 2:
        tables.append(cur)
    return tables


def make_targets(root=ROOT):
    """The targets named in the Makefile and the areas' fragments (*.mk)."""
    files = [os.path.join(root, "Makefile")]
    for d, subdirs, names in os.walk(root):
        subdirs[:] = [x for x in subdirs if x not in ("build", "runs", ".venv", ".git") and not x.startswith(".")]
        files += [os.path.join(d, n) for n in names if n.endswith(".mk")]
    targets = set()
    for f in files:
        if not os.path.exists(f):
            continue
        with open(f, encoding="utf-8") as fh:
            for line in fh:
                m = re.match(r"^([A-Za-z0-9_.-]+(?:[ \t]+[A-Za-z0-9_.-]+)*)[ \t]*:(?!=)", line)
                if m:
                    targets.update(m.group(1).split())
    return targets


def check_command(cmd, targets, root=ROOT):
    """Problems with a stamp's command: an unknown make target or a file that is not there."""
    problems = []
    words = cmd.split()
    if not words:
        return ["empty command"]
    if words[0] == "make":
        for w in words[1:]:
            if "=" in w or w.startswith("-"):
                continue
            if w not in targets:
                problems.append(f"`make {w}`: no such make target")
    for w in words:
        if re.search(r"\.(ini|toml|sh|py|csv|lcm|dbc)$", w) and "NAME" not in w and "*" not in w:
            path = w if os.path.isabs(w) else os.path.join(root, w)
            if not os.path.exists(path):
                problems.append(f"{w}: no such file")
    return problems


# ---- derived tables: one generator per name, from its committed artefact ---------------------


def derive_winch_boundary(path):
    """The winch boundary bisection (sim/studies/winch_boundary.toml) at the paper's K_T: the
    tension's peak-to-peak over the last 100 s for each tau, one column per rod count."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))

    def fmt(p2p):
        if p2p < 0.01:
            return "< 0.01 N"
        return f"{p2p:.1f} N" if p2p >= 10 else f"{p2p:.2f} N"

    ns = sorted({int(float(r["run.n"])) for r in rows})
    taus = sorted({float(r["winch.time_constant_s"]) for r in rows})
    cell = {(float(r["winch.time_constant_s"]), int(float(r["run.n"]))): fmt(float(r["tension_p2p_tail_n"])) for r in rows}
    head = "| winch τ | " + " | ".join(f"n = {n}" for n in ns) + " |"
    sep = "|---:|" + "---:|" * len(ns)
    body = [f"| {t:g} s | " + " | ".join(cell.get((t, n), "–") for n in ns) + " |" for t in taus]
    return [head, sep] + body


def split_columns(text):
    """The comma-separated columns of a C table row (commas inside "..." or (...) kept)."""
    cols, cur, depth, quoted = [], "", 0, False
    for ch in text:
        if ch == '"':
            quoted = not quoted
        elif not quoted and ch in "()":
            depth += 1 if ch == "(" else -1
        elif not quoted and depth == 0 and ch == ",":
            cols.append(cur.strip())
            cur = ""
            continue
        cur += ch
    cols.append(cur.strip())
    return cols


def c_rows(path, prefix):
    """{row name: columns} of the #define PREFIX... table rows of a header."""
    rows = {}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            m = re.match(rf"^#define ({prefix}[A-Z0-9_]+)\s+(\S.*,.*)$", line)
            if m:
                rows[m[1]] = split_columns(m[2])
    return rows


def derive_controller_params(path):
    """The controller's parameters from their table (CM_PARAMS in cm_params.h; a signal's
    bound from cm_signals.h beside it): field, [controller] key, LSB, range, rule, error."""
    sigs = c_rows(os.path.join(os.path.dirname(path), "cm_signals.h"), "CM_SIG_")
    rows = [c for name, c in c_rows(path, "CM_PAR_").items() if len(c) == 13]

    def bound(tok):
        m = re.fullmatch(r"CM_SIG_(MIN|MAX)_LIT\((CM_SIG_[A-Z0-9_]+)\)", tok)
        if m:
            return int(sigs[m[2]][7 if m[1] == "MIN" else 8])
        return int(tok)

    def num(x):
        return f"{x:.10g}"

    rules = {"ANY": "", "AT_MOST": "≤ `{}`", "BELOW": "< `{}`", "ABOVE_TRAVEL": "> one period of winch travel at `{}`"}
    head = "| field | `[controller]` key | LSB | range (LSB) | key's range (SI) | and | default (SI) | error | meaning |"
    sep = "|---|---|---|---|---|---|---:|---|---|"
    body = []
    for field, _type, dflt, key, n, den, unit, lo, hi, rule, on, err, doc in rows:
        n, den, unit, lo, hi = int(n), int(den), unit.strip('"'), bound(lo), bound(hi)
        count = n == den and not unit
        lsb = "1" if count else f"{num(n / den)} {unit}"
        lo_si = "(0" if lo == 1 and not count else f"[{num(lo * n / den)}"
        si = f"{lo_si}, {num(hi * n / den)}]" + ("" if count else f" {unit}")
        body.append(
            f"| `{field}` | `{key.strip(chr(34))}` | {lsb} | {lo}..{hi} | {si} | {rules[rule].format(on)} | "
            f"{num(int(dflt) * n / den)} | `{err}` | "
            f"{doc.strip(chr(34))} |"
        )
    return [head, sep] + body


DERIVED = {"winch-boundary": derive_winch_boundary}

# The controller's parameters are documented by their own table (cm_params.h), which the docs
# do not copy (a new parameter then costs its row and its use): `doc_tables.py params` prints
# it as Markdown, and check fails on a doc naming a [controller] key the table does not have.
PARAMS_H = "firmware/include/cablemgr/cm_params.h"
CONTROLLER_KEY_RES = (re.compile(r"\[controller\] ([a-z][a-z0-9_]*)"), re.compile(r"\bcontroller\.([a-z][a-z0-9_]*)"))


# [controller] keys of the loader that are not parameters: goal_table = FILE (cm_config.c)
LOADER_KEYS = {"goal_table"}


def controller_keys(root=ROOT):
    return {c[3].strip('"') for c in c_rows(os.path.join(root, PARAMS_H), "CM_PAR_").values() if len(c) == 13}


def check_controller_keys(root=ROOT):
    if not os.path.exists(os.path.join(root, PARAMS_H)):
        return []
    keys, problems = controller_keys(root) | LOADER_KEYS, []
    for doc in doc_paths(root):
        for i, line in enumerate(read(os.path.join(root, doc)).split("\n")):
            for rx in CONTROLLER_KEY_RES:
                for m in rx.finditer(line):
                    if m[1] not in keys:
                        problems.append(f"{doc}:{i + 1}: [controller] {m[1]}: no such key in {PARAMS_H}")
    return problems


def table_of(block):
    tables = first_tables("\n".join(block.lines))
    return tables[0] if tables else None


# ---- commands ---------------------------------------------------------------------------------


def read(path):
    with open(path, encoding="utf-8") as fh:
        return fh.read()


def write_block(root, name, kind, table, stamp):
    """Replace the body of every KIND:NAME block with the stamp and table; the docs written."""
    parsed, problems = [], []
    for doc in doc_paths(root):
        text = read(os.path.join(root, doc))
        blocks, p = parse(doc, text)
        parsed.append((doc, text, blocks))
        problems += p
    if problems:  # before any doc is touched
        raise SystemExit("doc_tables: nothing written: " + "; ".join(problems))
    written = []
    for doc, text, blocks in parsed:
        path = os.path.join(root, doc)
        hits = [b for b in blocks if b.name == name and b.kind == kind]
        if not hits:
            continue
        lines = text.split("\n")
        for b in reversed(hits):
            lines[b.begin + 1 : b.end] = [stamp, ""] + table
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write("\n".join(lines))
        os.replace(tmp, path)
        written.append(doc)
    return written


def load_average():
    try:
        return os.getloadavg()[0]
    except OSError:
        return None


def pick(out, spec):
    """NAME, lines for a capture spec NAME[:K][^][+]: the K-th table of out (default the 1st);
    with ^, also the paragraph just before it (a bench's caption line), with +, the paragraph
    just after it (the bench's fitted exponents, goals)."""
    m = re.fullmatch(r"([A-Za-z0-9_.-]+)(?::(\d+))?(\^?)(\+?)", spec)
    if not m:
        raise SystemExit(f"doc_tables: {spec!r}: not NAME[:K][^][+]")
    name, k, before, after = m[1], int(m[2] or 1), bool(m[3]), bool(m[4])
    lines = out.split("\n")

    def paragraph(j, step):
        while 0 <= j < len(lines) and not lines[j].strip():
            j += step
        text = []
        while 0 <= j < len(lines) and lines[j].strip() and not lines[j].startswith("|"):
            text.append(lines[j].rstrip())
            j += step
        return text if step > 0 else text[::-1]

    count = 0
    for i, line in enumerate(lines):
        if line.startswith("|") and (i == 0 or not lines[i - 1].startswith("|")):
            count += 1
            if count == k:
                j = i
                while j < len(lines) and lines[j].startswith("|"):
                    j += 1
                block = [x.rstrip() for x in lines[i:j]]
                if before and paragraph(i - 1, -1):
                    block = paragraph(i - 1, -1) + [""] + block
                if after and paragraph(j, 1):
                    block += [""] + paragraph(j, 1)
                return name, block
    raise SystemExit(f"doc_tables: {name}: the output has {count} tables, not {k}")


def cmd_capture(args):
    if args.input:
        out = read(args.input)
    else:
        out = sys.stdin.read()
        sys.stdout.write(out)
        sys.stdout.flush()
    la = load_average()
    today = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    stamp = f"Measured by `{args.cmd}`, {today}" + (f" (load average {la:.1f})." if la is not None else ".")
    status = 0
    for spec in args.names:
        name, table = pick(out, spec)
        written = write_block(args.root, name, "bench", table, stamp)
        if written:
            print(f"doc_tables: table {name} written into {', '.join(written)}")
        else:
            print(f"doc_tables: no doc has a bench:{name} block", file=sys.stderr)
            status = 1
    return status


def cmd_derive(args):
    for doc in doc_paths(args.root):
        path = os.path.join(args.root, doc)
        blocks, problems = parse(doc, read(path))
        for b in blocks:
            if b.kind == "derived" and b.name == args.name:
                table = DERIVED[b.name](os.path.join(args.root, b.src))
                stamp = b.lines[0] if b.lines and STAMP_RE.match(b.lines[0].strip()) else None
                if stamp is None:
                    print(f"doc_tables: {b.where}: no stamp to keep", file=sys.stderr)
                    return 1
                write_block(args.root, b.name, "derived", table, stamp)
                print(f"doc_tables: {b.name} rewritten from {b.src}")
                return 0
    print(f"doc_tables: no derived:{args.name} block", file=sys.stderr)
    return 1


def cmd_csv_from_sweep(args):
    import pyarrow.parquet as pq

    rows = pq.read_table(args.results).to_pylist()
    rows.sort(key=lambda r: tuple(r[c] for c in args.columns[: args.keys]))
    with open(args.out, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(args.columns)
        for r in rows:
            w.writerow([f"{r[c]:.6g}" if isinstance(r[c], float) else r[c] for c in args.columns])
    return 0


def check(root=ROOT, today=None):
    """Every problem of the docs' measured blocks, one line each."""
    today = today or datetime.date.today()
    problems, by_name = [], {}
    targets = make_targets(root)
    for doc in doc_paths(root):
        blocks, p = parse(doc, read(os.path.join(root, doc)))
        problems += p
        for b in blocks:
            m = b.stamp()
            if not m:
                problems.append(f"{b.where}: {b.kind}:{b.name} has no stamp (first line: Measured by `COMMAND`, YYYY-MM-DD)")
            else:
                try:
                    d = datetime.date.fromisoformat(m["date"])
                    if d > today:
                        problems.append(f"{b.where}: {b.name}: the stamp's date {d} is in the future")
                except ValueError:
                    problems.append(f"{b.where}: {b.name}: {m['date']} is not a date")
                problems += [f"{b.where}: {b.name}: {e}" for e in check_command(m["cmd"], targets, root)]
                if b.kind == "bench" and not m["cmd"].startswith("make bench"):
                    problems.append(f"{b.where}: {b.name}: a bench block is written by a `make bench...` target")
            if b.kind in ("bench", "derived") and table_of(b) is None:
                problems.append(f"{b.where}: {b.name}: no table in the block")
            if b.kind == "derived":
                gen = DERIVED.get(b.name)
                src = os.path.join(root, b.src or "")
                if gen is None:
                    problems.append(f"{b.where}: {b.name}: no generator for this derived table")
                elif not os.path.exists(src):
                    problems.append(f"{b.where}: {b.name}: its artefact {b.src} does not exist")
                elif table_of(b) != gen(src):
                    problems.append(
                        f"{b.where}: {b.name}: the table differs from {b.src} (tools/docs/doc_tables.py derive {b.name})"
                    )
            by_name.setdefault(b.name, []).append(b)
    problems += check_controller_keys(root)
    for name, bs in by_name.items():
        for b in bs[1:]:
            if b.kind != bs[0].kind or b.lines != bs[0].lines:
                problems.append(f"{b.where}: {name} differs from the block of the same name at {bs[0].where}")
    return problems


def cmd_params(args):
    print("\n".join(derive_controller_params(os.path.join(args.root, PARAMS_H))))
    return 0


def cmd_check(args):
    problems = check(args.root)
    for p in problems:
        print(p)
    if problems:
        print(f"doc_tables: {len(problems)} problem(s) in the docs' measured tables", file=sys.stderr)
        return 1
    n = sum(len(parse(d, read(os.path.join(args.root, d)))[0]) for d in doc_paths(args.root))
    print(f"doc_tables: {n} measured blocks, each stamped; derived ones match their artefacts")
    return 0


def cmd_rederive(args):
    import doc_rederive

    build = os.environ.get("BUILD", os.path.join(args.root, "build"))
    if not os.path.isabs(build):
        build = os.path.join(args.root, build)
    problems = doc_rederive.rederive(args.root, build, args.only)
    for p in problems:
        print(p)
    if problems:
        print(f"doc_tables: {len(problems)} number(s) in the docs differ from what derives them now "
              "(tools/docs/doc_rederive.py)", file=sys.stderr)
        return 1
    n = len([r for r in doc_rederive.RULES if not args.only or any(o in r.what for o in args.only)])
    print(f"doc_tables: {n} rules re-derived (paper cases, envelope, ARM images, PIL pin, studies): the docs agree")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--root", default=ROOT, help=argparse.SUPPRESS)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("capture")
    c.add_argument("names", nargs="+", metavar="NAME[:K][^][+]")
    c.add_argument("--cmd", required=True)
    c.add_argument("--input", help="the bench's saved output (default: stdin, echoed)")
    c.set_defaults(func=cmd_capture)
    d = sub.add_parser("derive")
    d.add_argument("name")
    d.set_defaults(func=cmd_derive)
    s = sub.add_parser("csv-from-sweep")
    s.add_argument("results")
    s.add_argument("out")
    s.add_argument("columns", nargs="+")
    s.add_argument("--keys", type=int, default=2, help="sort the rows by the first KEYS columns (default 2)")
    s.set_defaults(func=cmd_csv_from_sweep)
    k = sub.add_parser("check")
    k.set_defaults(func=cmd_check)
    m = sub.add_parser("params")
    m.set_defaults(func=cmd_params)
    r = sub.add_parser("rederive")
    r.add_argument("--only", nargs="+", metavar="WHAT", help="only the rules whose subject contains WHAT")
    r.set_defaults(func=cmd_rederive)
    args = ap.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
