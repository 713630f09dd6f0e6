"""The docs' cheap numbers, derived again from what measures them.

`doc_tables.py rederive` (`make test-docs`) runs or reads, for each rule below, what produced a
number a doc states (a quick in-process run, the built ARM images, the envelope command, a fast
design study, the test suite's own pin) and fails when the doc says something else. Nothing here
holds a number: each rule is a pattern over a doc's text, whose groups must equal what the
derivation gives now. A rule whose pattern no longer matches fails too (the doc moved on; the
rule must follow). Slow benches (`make bench-*`, PIL timing) are not re-run: their blocks keep
their stamps, checked by `doc_tables.py check`.
"""

import glob
import json
import os
import re
import subprocess
import sys
import tempfile

FT_M = 0.3048
LBF_N = 4.448222
MINUS = "\u2212"


def signed(x, fmt):
    """+0.049 / −0.032: the docs' typographic minus."""
    s = format(x, fmt)
    return ("+" + s) if x >= 0 else MINUS + s.lstrip("-")


class Context:
    """The derivations' inputs, each made once per check."""

    def __init__(self, root, build):
        self.root, self.build = root, build
        self.bin = os.path.join(build, "bin")
        self.tmp = tempfile.mkdtemp(prefix="doc-rederive-")
        self._cache = {}

    def once(self, key, fn):
        if key not in self._cache:
            self._cache[key] = fn()
        return self._cache[key]

    def run(self, *args, timeout=600):
        r = subprocess.run([os.path.join(self.bin, "cablesim"), *args], capture_output=True, text=True,
                           timeout=timeout, cwd=self.root)
        return r

    # -- the paper cases, in process, as the scenario files select ------------------------------
    def paper_case(self, name):
        def go():
            out = os.path.join(self.tmp, name)
            r = self.run("run", f"sim/scenarios/{name}.ini", "--out", out, "--quiet")
            if r.returncode != 0:
                raise RuntimeError(f"cablesim run {name}: exit {r.returncode}: {r.stderr.strip()[-300:]}")
            with open(os.path.join(out, "summary.json")) as f:
                return json.load(f)

        return self.once(("paper", name), go)

    # -- cablesim envelope: feasible / all points ---------------------------------------------
    def envelope_counts(self, *args):
        def go():
            out = os.path.join(self.tmp, "envelope-" + "-".join(a.replace(",", "_") for a in args))
            r = self.run("envelope", "sim/scenarios/deploy.ini", "--out", out, "--no-plot", *args)
            m = re.search(r"(\d+) of (\d+) points feasible", r.stdout)
            if not m:
                raise RuntimeError(f"cablesim envelope {' '.join(args)}: {r.stdout}{r.stderr}")
            return m.group(1), m.group(2)

        return self.once(("envelope", args), go)

    # -- the ARM images (make arm) -------------------------------------------------------------
    def arm_size(self, cfg):
        """text (with .ARM.exidx, as arm-none-eabi-size counts it), data, bss, reserved stack."""

        def go():
            elf = os.path.join(self.build, "arm", cfg, "cablemgr.elf")
            if not os.path.exists(elf):
                raise RuntimeError(f"{elf} is not built (make arm)")
            out = subprocess.run(["arm-none-eabi-size", elf], capture_output=True, text=True, check=True).stdout
            text, data = out.splitlines()[1].split()[:2]
            sec = {}
            for line in subprocess.run(["arm-none-eabi-size", "-A", elf], capture_output=True, text=True,
                                       check=True).stdout.splitlines():
                f = line.split()
                if len(f) == 3 and f[1].isdigit():
                    sec[f[0]] = f[1]
            return text, data, sec.get(".bss", "0"), sec.get(".stack", "0")

        return self.once(("arm", cfg), go)

    def arm_worst_stack(self, cfg):
        def go():
            elf = os.path.join(self.build, "arm", cfg, "cablemgr.elf")
            tool = os.path.join(self.root, "firmware", "port", "cortex-m", "stack_depth.py")
            r = subprocess.run([sys.executable, tool, "--total", os.path.join(self.build, "arm", cfg), elf,
                                "Reset_Handler", "SysTick_Handler"], capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError(f"stack_depth.py {cfg}: {r.stderr.strip()[-200:]}")
            return r.stdout.strip()

        return self.once(("stack", cfg), go)

    # -- a fast design study: its verdict counts -----------------------------------------------
    def study_verdicts(self, spec):
        def go():
            out = os.path.join(self.tmp, "study-" + os.path.basename(spec))
            r = subprocess.run([os.path.join(self.root, "tools", "studies", "sweep"), spec, "--out", out, "--workers", "2"],
                               capture_output=True, text=True, timeout=1200, cwd=self.root)
            if r.returncode != 0:
                raise RuntimeError(f"tools/studies/sweep {spec}: exit {r.returncode}: {r.stderr.strip()[-300:]}")
            import pyarrow.parquet as pq

            rows = pq.read_table(os.path.join(out, "results.parquet")).to_pylist()
            counts = {}
            for row in rows:
                counts[row["verdict"]] = counts.get(row["verdict"], 0) + 1
            return len(rows), counts

        return self.once(("study", spec), go)

    # -- the test suite's pin of the deployment ------------------------------------------------
    def paper_pin(self, name):
        sys.path.insert(0, os.path.join(self.root, "tests", "py"))
        try:
            import conftest  # noqa: E402  (the pins live with the tests that check them)
        finally:
            sys.path.pop(0)
        return conftest.PAPER_CASE_SHA256[name]


def paper_row_top(name):
    """README's paper-cases row: final scope ft (error %), tension lb, settle time."""

    def derive(ctx):
        s = ctx.paper_case(name)
        return (f"{s['final_scope_m'] / FT_M:.1f}", signed(s["scope_error_pct"], ".3f"),
                f"{s['final_tension_n'] / LBF_N:.2f}", f"{s['settle_time_s']:.1f}")

    return derive


def paper_row_app(name):
    """sim/app/README.md's row: settle time, scope m (ft), tension N (lb)."""

    def derive(ctx):
        s = ctx.paper_case(name)
        return (f"{s['settle_time_s']:.1f}", f"{s['final_scope_m']:.2f}", f"{s['final_scope_m'] / FT_M:.1f}",
                f"{s['final_tension_n']:.1f}", f"{s['final_tension_n'] / LBF_N:.2f}")

    return derive


def study_verdicts(spec):
    """A study's point count and its verdicts: settled, too_short, not_settled."""

    def derive(ctx):
        n, counts = ctx.study_verdicts(spec)
        rest = n - sum(counts.get(v, 0) for v in ("settled", "too_short", "not_settled"))
        return (str(n), str(counts.get("settled", 0)), str(counts.get("too_short", 0)),
                str(counts.get("not_settled", 0)) + (f" (and {rest} other)" if rest else ""))

    return derive


NUM = r"([\d.]+)"
SGN = r"([+\u2212-][\d.]+)"


class Rule:
    def __init__(self, doc, pattern, derive, what):
        self.doc, self.pattern, self.derive, self.what = doc, re.compile(pattern), derive, what


RULES = [
    # the paper cases: final scope, tension and settle time, from quick in-process runs
    *[Rule("README.md", rf"\| {label} .*?\| {NUM} ft \({SGN} %\) \| {NUM} lb \| {NUM} s \|", paper_row_top(name),
           f"paper case {name}") for label, name in (("deployment", "deploy"), ("retrieval", "retrieve"),
                                                     ("station keeping", "stationkeep"))],
    *[Rule("sim/app/README.md", rf"\| {name} .*?\| {NUM} s \| {NUM} m \({NUM} ft\) \| {NUM} N \({NUM} lb\) \|",
           paper_row_app(name), f"paper case {name}") for name in ("deploy", "stationkeep", "retrieve")],
    # the PIL run's hash is the deployment's pin (the planar columns: tools/check/planar_hash.py)
    Rule("README.md", r"pins: `([0-9a-f]{16})…`", lambda ctx: (ctx.paper_pin("deploy")[:16],),
         "the deployment's pinned sha256"),
    # the envelope's feasible counts
    Rule("README.md", r"At 1600 ft: (\d+) of these (\d+) points are feasible",
         lambda ctx: ctx.envelope_counts("--depths", "10,25,50,100,150"), "envelope --depths 10,25,50,100,150"),
    Rule("sim/PARAMETERS.md", r"same numbers\): (\d+) of (\d+) points feasible",
         lambda ctx: ctx.envelope_counts("--depths", "10,25,50,100,150"), "envelope --depths 10,25,50,100,150"),
    Rule("README.md", r"90 m; all (\d+) points feasible\)",
         lambda ctx: (ctx.envelope_counts()[0],) if ctx.envelope_counts()[0] == ctx.envelope_counts()[1]
         else ("not all: " + "/".join(ctx.envelope_counts()),), "envelope, default grid"),
    # the ARM images' sizes, worst stack and the M0+ budget (make arm)
    *[Rule(doc, r"\| text / data / bss \| (\d+) / (\d+) / (\d+) B \(\+(\d+)[^|]*\| (\d+) / (\d+) / (\d+) B \(\+(\d+)",
           lambda ctx: ctx.arm_size("m0plus") + ctx.arm_size("m4f"), "ARM image sizes")
      for doc in ("README.md", "firmware/README.md")],
    *[Rule(doc, r"\| worst stack[^|]*\| (\d+) B \| (\d+) B \|",
           lambda ctx: (ctx.arm_worst_stack("m0plus"), ctx.arm_worst_stack("m4f")), "ARM worst stack")
      for doc in ("README.md", "firmware/README.md")],
    *[Rule(doc, r"\| budget[^|]*\| (?:flash )?(\d+) / 8192 B, (?:RAM )?(\d+) / 1024 B",
           lambda ctx: (str(int(ctx.arm_size("m0plus")[0]) + int(ctx.arm_size("m0plus")[1])),
                        str(sum(int(x) for x in ctx.arm_size("m0plus")[1:]))), "ARM M0+ budget")
      for doc in ("README.md", "firmware/README.md")],
    # the robustness study's verdicts
    Rule("README.md", r"Of the (\d+) samples, (\d+) settle, (\d+) end `too_short` and (\d+) `not_settled`",
         study_verdicts("sim/studies/robustness.toml"), "sim/studies/robustness.toml"),
    Rule("README.md", r"(?P<s>\d+) of the (?P<n>\d+) points settle, (\d+) end `too_short` and (\d+) `not_settled`",
         lambda ctx: (lambda v: (v[1], v[0], v[2], v[3]))(study_verdicts("sim/studies/envelope.toml")(ctx)),
         "sim/studies/envelope.toml"),
]


def rederive(root, build, only=None):
    """One line per mismatch (empty: the docs say what the derivations give)."""
    ctx = Context(root, build)
    problems = []
    for rule in RULES:
        if only and not any(o in rule.what for o in only):
            continue
        path = os.path.join(root, rule.doc)
        text = open(path, encoding="utf-8").read()
        hits = list(rule.pattern.finditer(text))
        if not hits:
            problems.append(f"{rule.doc}: {rule.what}: the text the rule reads is gone ({rule.pattern.pattern[:60]}...)")
            continue
        try:
            want = tuple(rule.derive(ctx))
        except (RuntimeError, OSError, subprocess.SubprocessError) as e:
            problems.append(f"{rule.doc}: {rule.what}: cannot derive: {e}")
            continue
        for m in hits:
            line = text.count("\n", 0, m.start()) + 1
            if m.groups() != want:
                problems.append(f"{rule.doc}:{line}: {rule.what}: the doc says {' / '.join(m.groups())}, "
                                f"derived now {' / '.join(want)}")
    return problems
