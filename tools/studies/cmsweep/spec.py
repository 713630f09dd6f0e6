"""The study spec (TOML) and its points.

    description = "..."                 # optional
    base = "../scenarios/deploy.ini"    # relative to the spec file
    transport = "inproc"                # or "lcm" (two processes, own netns)
    timeout_s = 600                     # per point (default 3600)
    tail_s = 100                        # window of the tail metrics (default: last quarter)

    [set]                               # every point; "{name}" is an axis' value
    "run.n" = 20
    "commands.at" = "0 mode=auto scope_goal_m={487.68 + scope_step_m}"

    [grid]                              # the cross product of the axes
    "winch.time_constant_s" = [0.5, 1, 2]
    scope_step_m = [50, 100]            # a bare name: a variable, used in [set]

    [montecarlo]                        # or: samples drawn from distributions
    samples = 40
    seed = 1
    "uuv.mass_kg" = {dist = "normal", mean = 300, sd = 20, low = 200}

    [report]
    boundary_metric = "tension_p2p_tail_n"
    boundary_level = 30

Every problem is a SpecError naming the spec's line; the scenario keys
themselves are checked by cablesim (validate.py) and traced back here.
"""

import ast
import hashlib
import itertools
import json
import math
import operator
import os
import re
import tomllib

import numpy as np

from . import scenario as ini

SCENARIO_KEY_RE = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\.([A-Za-z_][A-Za-z0-9_]*)$")
VARIABLE_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
TEMPLATE_RE = re.compile(r"\{([^{}]*)\}")
TOP_KEYS = {"description", "base", "transport", "timeout_s", "tail_s", "set", "grid", "montecarlo", "report"}
TRANSPORTS = ("inproc", "lcm")
REPORT_KEYS = {"boundary_metric", "boundary_level", "x", "y", "metrics"}
DISTRIBUTIONS = {
    "uniform": ({"low", "high"}, set()),
    "loguniform": ({"low", "high"}, set()),
    "normal": ({"mean", "sd"}, {"low", "high"}),
    "choice": ({"values"}, set()),
}


class SpecError(Exception):
    def __init__(self, path, line, msg):
        super().__init__(f"{path}:{line}: {msg}" if line else f"{path}: {msg}")
        self.path, self.line, self.msg = path, line, msg


class _Lines:
    """Finds the line of a key in a table of the TOML text (tomllib keeps no
    positions)."""

    KEY = re.compile(r"""^\s*("(?:[^"\\]|\\.)*"|'[^']*'|[A-Za-z0-9_-]+)\s*=""")
    HEADER = re.compile(r"^\s*\[\s*([^\[\]]+?)\s*\]\s*(#.*)?$")

    def __init__(self, text):
        self.keys = {}  # (table, key) -> line
        self.tables = {}  # table -> header line
        table = ""
        for n, line in enumerate(text.splitlines(), 1):
            m = self.HEADER.match(line)
            if m:
                parts = self._split_dotted(m.group(1))
                table = parts[0] if parts else ""
                self.tables.setdefault(table, n)
                if len(parts) == 2:  # [montecarlo."uuv.mass_kg"]
                    self.keys.setdefault((parts[0], parts[1]), n)
                continue
            m = self.KEY.match(line)
            if m:
                self.keys.setdefault((table, self._unquote(m.group(1))), n)

    @staticmethod
    def _unquote(k):
        if k[:1] == '"':
            return json.loads(k)
        if k[:1] == "'":
            return k[1:-1]
        return k

    @classmethod
    def _split_dotted(cls, s):
        parts = re.findall(r"""\s*("(?:[^"\\]|\\.)*"|'[^']*'|[A-Za-z0-9_-]+)\s*(?:\.|$)""", s)
        return [cls._unquote(p) for p in parts]

    def key(self, table, key):
        return self.keys.get((table, key)) or self.tables.get(table, 0)

    def table(self, table):
        return self.tables.get(table, 0)


# ---- templates: "{expr}" with numbers, axis names and + - * / ------------------
_BINOPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}


def _dotted(node):
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        inner = _dotted(node.value)
        return inner and f"{inner}.{node.attr}"
    return None


def _eval(node, names):
    if isinstance(node, ast.Expression):
        return _eval(node.body, names)
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        return node.value
    name = _dotted(node)
    if name is not None:
        if name not in names:
            raise ValueError(f"'{name}' is not an axis of this study")
        return names[name]
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        return _BINOPS[type(node.op)](_eval(node.left, names), _eval(node.right, names))
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = _eval(node.operand, names)
        return -v if isinstance(node.op, ast.USub) else v
    raise ValueError("only numbers, axis names and + - * / are allowed")


def _fmt_number(v):
    if isinstance(v, float):
        return "%.12g" % v
    return str(v)


def expand_template(text, names):
    def one(m):
        expr = m.group(1).strip()
        try:
            v = _eval(ast.parse(expr, mode="eval"), names)
        except SyntaxError:
            raise ValueError(f"'{{{expr}}}' is not an expression") from None
        except ZeroDivisionError:
            raise ValueError(f"'{{{expr}}}' divides by zero") from None
        if isinstance(v, str):
            return v
        return _fmt_number(v)

    return TEMPLATE_RE.sub(one, text)


def template_names(text):
    """The axis names a template refers to (for checking at load)."""
    out = set()
    for m in TEMPLATE_RE.finditer(text):
        tree = ast.parse(m.group(1).strip(), mode="eval")
        for node in ast.walk(tree):
            n = _dotted(node)
            if n is not None and isinstance(node, (ast.Name, ast.Attribute)):
                out.add(n)
    return out


# ---- the spec ---------------------------------------------------------------------
class Axis:
    def __init__(self, name, line, values=None, dist=None):
        self.name, self.line, self.values, self.dist = name, line, values, dist
        m = SCENARIO_KEY_RE.match(name)
        self.scenario_key = (m.group(1), m.group(2)) if m else None
        self.numeric = values is None or all(isinstance(v, (int, float)) for v in values)
        if dist is not None and dist["dist"] == "choice":
            self.numeric = all(isinstance(v, (int, float)) for v in dist["values"])


class Point:
    def __init__(self, index, inputs, overrides):
        self.index = index
        self.inputs = inputs  # axis name -> value
        self.overrides = overrides  # [(section, key, [values])]
        blob = json.dumps([[s, k, v] for s, k, v in sorted(overrides, key=lambda o: o[:2])], sort_keys=True)
        self.id = hashlib.sha1(blob.encode()).hexdigest()[:12]


class Spec:
    def __init__(self, path):
        self.path = path
        self.dir = os.path.dirname(os.path.abspath(path))
        try:
            with open(path, "rb") as f:
                raw = f.read()
        except OSError as e:
            raise SpecError(path, 0, f"cannot read: {e.strerror}") from None
        try:
            self.text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise SpecError(path, 0, "not UTF-8 text") from None
        try:
            data = tomllib.loads(self.text)
        except tomllib.TOMLDecodeError as e:
            m = re.search(r"\(at line (\d+), column \d+\)", str(e))
            line = int(m.group(1)) if m else 0
            if "(at end of document)" in str(e):
                line = max(1, len(self.text.splitlines()))
            msg = re.sub(r"\s*\(at (line \d+, column \d+|end of document)\)", "", str(e))
            raise SpecError(path, line, f"TOML syntax: {msg}") from None
        self.lines = _Lines(self.text)
        self.data = data
        self._load(data)

    def error(self, table, key, msg):
        line = self.lines.key(table, key) if key is not None else self.lines.table(table)
        where = f"[{table}] " if table else ""
        label = f'{where}"{key}": ' if key is not None else where
        return SpecError(self.path, line, f"{label}{msg}")

    def _load(self, d):
        for k in d:
            if k not in TOP_KEYS:
                raise self.error("", k, f"unknown key (expected one of {', '.join(sorted(TOP_KEYS))})")
        self.description = d.get("description", "")
        if not isinstance(self.description, str):
            raise self.error("", "description", "must be a string")
        if "base" not in d:
            raise SpecError(self.path, 1, 'no base scenario (base = "path/to/scenario.ini")')
        if not isinstance(d["base"], str):
            raise self.error("", "base", "must be a path (a string)")
        self.base_path = os.path.normpath(os.path.join(self.dir, d["base"]))
        try:
            with open(self.base_path, encoding="utf-8") as f:
                self.base_text = f.read()
        except (OSError, UnicodeDecodeError) as e:
            raise self.error("", "base", f"cannot read {self.base_path}: {getattr(e, 'strerror', e)}") from None
        self.transport = d.get("transport", "inproc")
        if self.transport not in TRANSPORTS:
            raise self.error("", "transport", f"'{self.transport}' is not one of {', '.join(TRANSPORTS)}")
        self.timeout_s = self._positive(d, "", "timeout_s", 3600.0)
        self.tail_s = self._positive(d, "", "tail_s", None)

        has_grid, has_mc = "grid" in d, "montecarlo" in d
        if has_grid == has_mc:
            line = self.lines.table("montecarlo") if has_mc else 1
            raise SpecError(self.path, line, "a study has either a [grid] or a [montecarlo] table (exactly one)")
        self.kind = "grid" if has_grid else "montecarlo"
        self.axes = self._load_grid(d["grid"]) if has_grid else self._load_mc(d["montecarlo"])
        self.sets = self._load_set(d.get("set", {}))
        self.report = self._load_report(d.get("report", {}))

    def _positive(self, table_dict, table, key, default):
        if key not in table_dict:
            return default
        v = table_dict[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (v > 0) or math.isinf(v):
            raise self.error(table, key, f"{v!r} is not a positive number")
        return float(v)

    def _check_axis_name(self, table, name):
        if not (SCENARIO_KEY_RE.match(name) or VARIABLE_RE.match(name)):
            raise self.error(
                table, name, 'not a scenario key ("section.key") nor a variable name (letters, digits, _)'
            )

    def _check_value(self, table, name, v, what="value"):
        """A scenario value: number, string, or a list of strings (a repeated key)."""
        try:
            if isinstance(v, list):
                if not v or not all(isinstance(x, str) for x in v):
                    raise ValueError("a list value (lines of a repeated key) must be non-empty strings")
                for x in v:
                    ini.format_value(x)
            else:
                ini.format_value(v)
        except ValueError as e:
            raise self.error(table, name, f"{what} {v!r}: {e}") from None

    def _load_grid(self, g):
        if not isinstance(g, dict) or not g:
            raise SpecError(self.path, self.lines.table("grid"), "[grid] has no axes")
        axes = []
        for name, values in g.items():
            self._check_axis_name("grid", name)
            if not isinstance(values, list):
                raise self.error("grid", name, "an axis is a list of values, e.g. [0.5, 1, 2]")
            if not values:
                raise self.error("grid", name, "empty axis (no values)")
            seen = set()
            for v in values:
                self._check_value("grid", name, v)
                if not SCENARIO_KEY_RE.match(name) and not isinstance(v, (int, float)):
                    if not isinstance(v, str):
                        raise self.error("grid", name, f"a variable's value must be a number or a string: {v!r}")
                key = json.dumps(v)
                if key in seen:
                    raise self.error("grid", name, f"value {v!r} given twice")
                seen.add(key)
            axes.append(Axis(name, self.lines.key("grid", name), values=values))
        return axes

    def _load_mc(self, mc):
        if not isinstance(mc, dict):
            raise SpecError(self.path, self.lines.table("montecarlo"), "[montecarlo] must be a table")
        if "samples" not in mc:
            raise SpecError(self.path, self.lines.table("montecarlo"), "[montecarlo] needs samples = N")
        n = mc["samples"]
        if isinstance(n, bool) or not isinstance(n, int) or n < 1 or n > 1_000_000:
            raise self.error("montecarlo", "samples", f"{n!r} is not a whole number in 1..1000000")
        seed = mc.get("seed", 0)
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise self.error("montecarlo", "seed", f"{seed!r} is not a whole number >= 0")
        self.samples, self.seed = n, seed
        axes = []
        for name, dist in mc.items():
            if name in ("samples", "seed"):
                continue
            self._check_axis_name("montecarlo", name)
            axes.append(Axis(name, self.lines.key("montecarlo", name), dist=self._check_dist(name, dist)))
        if not axes:
            raise SpecError(self.path, self.lines.table("montecarlo"), "[montecarlo] has no distributions")
        return axes

    def _check_dist(self, name, d):
        def bad(msg):
            return self.error("montecarlo", name, msg)

        if not isinstance(d, dict):
            raise bad('a distribution is a table, e.g. {dist = "uniform", low = 1, high = 2}')
        kind = d.get("dist")
        if kind not in DISTRIBUTIONS:
            raise bad(f"dist = {kind!r} is not one of {', '.join(DISTRIBUTIONS)}")
        need, optional = DISTRIBUTIONS[kind]
        for k in d:
            if k != "dist" and k not in need | optional:
                raise bad(f"unknown parameter '{k}' of a {kind} distribution ({', '.join(sorted(need | optional))})")
        for k in sorted(need):
            if k not in d:
                raise bad(f"a {kind} distribution needs '{k}'")
        if kind == "choice":
            vals = d["values"]
            if not isinstance(vals, list) or not vals:
                raise bad("choice needs a non-empty list of values")
            for v in vals:
                self._check_value("montecarlo", name, v)
            return dict(d)
        for k in need | optional:
            if k in d:
                v = d[k]
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    raise bad(f"{k} = {v!r} is not a finite number")
        if kind in ("uniform", "loguniform") and not d["low"] < d["high"]:
            raise bad(f"low ({d['low']}) must be less than high ({d['high']})")
        if kind == "loguniform" and d["low"] <= 0:
            raise bad("a loguniform distribution needs low > 0")
        if kind == "normal":
            if not d["sd"] > 0:
                raise bad(f"sd = {d['sd']} must be > 0")
            lo, hi = d.get("low", -math.inf), d.get("high", math.inf)
            if not lo < hi:
                raise bad(f"low ({lo}) must be less than high ({hi})")
            # truncation by redrawing: refuse bounds that would almost never be hit
            z = (np.array([lo, hi], dtype=float) - d["mean"]) / d["sd"]
            mass = 0.5 * (math.erf(z[1] / math.sqrt(2)) - math.erf(z[0] / math.sqrt(2)))
            if mass < 0.01:
                raise bad(f"[low, high] holds only {mass:.2g} of the distribution")
        return dict(d)

    def _load_set(self, s):
        if not isinstance(s, dict):
            raise SpecError(self.path, self.lines.table("set"), "[set] must be a table")
        names = {a.name for a in self.axes}
        sets = []
        used = set()
        for key, value in s.items():
            m = SCENARIO_KEY_RE.match(key)
            if not m:
                raise self.error("set", key, 'not a scenario key ("section.key")')
            if key in names:
                raise self.error("set", key, f"is also an axis of [{self.kind}]")
            self._check_value("set", key, value)
            for text in value if isinstance(value, list) else [value]:
                if isinstance(text, str):
                    try:
                        refs = template_names(text)
                    except SyntaxError:
                        raise self.error("set", key, f"'{text}': a {{...}} is not an expression") from None
                    for r in refs:
                        if r not in names:
                            raise self.error("set", key, f"'{{{r}}}' is not an axis of [{self.kind}]")
                    used |= refs
            sets.append((m.group(1), m.group(2), value))
        for a in self.axes:
            if a.scenario_key is None and a.name not in used:
                raise self.error(self.kind, a.name, "a variable (no section) that no [set] value uses")
        return sets

    def _load_report(self, r):
        if not isinstance(r, dict):
            raise SpecError(self.path, self.lines.table("report"), "[report] must be a table")
        for k in r:
            if k not in REPORT_KEYS:
                raise self.error("report", k, f"unknown key ({', '.join(sorted(REPORT_KEYS))})")
        names = [a.name for a in self.axes]
        for k in ("x", "y"):
            if k in r and r[k] not in names:
                raise self.error("report", k, f"'{r[k]}' is not an axis")
        if ("boundary_metric" in r) != ("boundary_level" in r):
            raise self.error("report", "boundary_metric" if "boundary_metric" in r else "boundary_level",
                             "boundary_metric and boundary_level go together")
        if "boundary_level" in r:
            v = r["boundary_level"]
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise self.error("report", "boundary_level", f"{v!r} is not a number")
        if "metrics" in r and not (isinstance(r["metrics"], list) and all(isinstance(m, str) for m in r["metrics"])):
            raise self.error("report", "metrics", "a list of column names")
        return dict(r)

    # ---- points ----
    def _draw(self):
        rng = np.random.default_rng(self.seed)
        cols = []
        for a in self.axes:
            d, n = a.dist, self.samples
            if d["dist"] == "uniform":
                col = rng.uniform(d["low"], d["high"], n).tolist()
            elif d["dist"] == "loguniform":
                col = np.exp(rng.uniform(math.log(d["low"]), math.log(d["high"]), n)).tolist()
            elif d["dist"] == "normal":
                lo, hi = d.get("low", -math.inf), d.get("high", math.inf)
                col = []
                while len(col) < n:
                    x = rng.normal(d["mean"], d["sd"], 2 * (n - len(col)) + 8)
                    col += [float(v) for v in x if lo <= v <= hi]
                col = col[:n]
            else:
                idx = rng.integers(0, len(d["values"]), n)
                col = [d["values"][i] for i in idx]
            cols.append(col)
        return [dict(zip([a.name for a in self.axes], vals)) for vals in zip(*cols)]

    def points(self):
        if self.kind == "grid":
            combos = [dict(zip([a.name for a in self.axes], vals)) for vals in itertools.product(*[a.values for a in self.axes])]
        else:
            combos = self._draw()
        out = []
        for i, inputs in enumerate(combos):
            out.append(Point(i, inputs, self.overrides_for(inputs)))
        return out

    def overrides_for(self, inputs):
        """[(section, key, [values])] of a point, with the line of the spec
        that each one comes from in self.origin."""
        ov = []
        for section, key, value in self.sets:
            vals = value if isinstance(value, list) else [value]
            try:
                vals = [expand_template(v, inputs) if isinstance(v, str) else v for v in vals]
                for v in vals:
                    ini.format_value(v)
            except (ValueError, TypeError) as e:
                raise self.error("set", f"{section}.{key}", f"at {inputs}: {e}") from None
            ov.append((section, key, vals))
        for a in self.axes:
            if a.scenario_key:
                v = inputs[a.name]
                ov.append((a.scenario_key[0], a.scenario_key[1], v if isinstance(v, list) else [v]))
        return ov

    def origin(self, section, key):
        """The spec line and label that set a scenario key."""
        name = f"{section}.{key}"
        for a in self.axes:
            if a.name == name:
                return a.line, f'[{self.kind}] "{name}"'
        for s, k, _ in self.sets:
            if (s, k) == (section, key):
                return self.lines.key("set", name), f'[set] "{name}"'
        return None

    def scenario_text(self, point):
        return ini.apply_overrides(
            self.base_text, point.overrides, header=f"point {point.id} of {os.path.basename(self.path)}, from {self.base_path}"
        )
