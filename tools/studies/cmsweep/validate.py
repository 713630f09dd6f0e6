"""The scenario keys of a spec, checked by cablesim itself before the study
starts: the loader is the one authority on the scenario format (its key
tables, ranges and cross-key rules), and its "FILE:LINE: [section] key:"
messages are traced back to the spec line that set the key."""

import os
import re
import shutil
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor

from . import scenario as ini
from .spec import SpecError

# cablesim: PATH:LINE: [section] key: reason   or   PATH: [section] key: reason
_MSG_RE = re.compile(r"^cablesim: (?P<path>.+?):(?:(?P<line>\d+):)? (?:\[(?P<section>[^\]]*)\] (?P<key>[^:\s]+): )?(?P<reason>.*)$")


def sample_points(spec, points):
    """Points that between them hold every value of every grid axis (point j
    takes value j of each axis), or the first sample of a Monte Carlo study."""
    if spec.kind != "grid" or not points:
        return points[:1]
    width = max(len(a.values) for a in spec.axes)
    strides = []
    s = 1
    for a in reversed(spec.axes):
        strides.append(s)
        s *= len(a.values)
    strides.reverse()
    picks = []
    for j in range(width):
        idx = sum((j % len(a.values)) * st for a, st in zip(spec.axes, strides))
        picks.append(points[idx])
    return list({p.id: p for p in picks}.values())


def _load(cablesim, d, text):
    """(ok, stderr, path) of cablesim's loader on the scenario text."""
    os.makedirs(d)
    scen = os.path.join(d, "scenario.ini")
    with open(scen, "w") as f:
        f.write(text)
    # n = 1 and one tick: the loader's checks at the least cost; anything
    # that fails only then is tried again at the point's own size.
    for extra in (["--n", "1"], []):
        p = subprocess.run(
            [cablesim, "run", scen, "--out", os.path.join(d, "out"), "--duration", "0.1", "--quiet", *extra],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        if p.returncode == 0:
            return True, "", scen
        shutil.rmtree(os.path.join(d, "out"), ignore_errors=True)
    return False, p.stderr, scen


def _check_one(spec, point, cablesim, tmp):
    text, where = spec.scenario_text(point)
    d = os.path.join(tmp, point.id)
    ok, stderr, scen = _load(cablesim, d, text)
    if ok:
        return None
    return _trace(spec, point, scen, where, stderr, lambda: _culprit(spec, point, cablesim, d))


def _culprit(spec, point, cablesim, d):
    """A rule across keys names a key the study may not set: the study's key
    without which the point loads is the one to blame."""
    for i, (section, key, _) in enumerate(point.overrides):
        rest = point.overrides[:i] + point.overrides[i + 1 :]
        text, _ = ini.apply_overrides(spec.base_text, rest)
        ok, _, _ = _load(cablesim, os.path.join(d, f"without-{i}"), text)
        if ok:
            return section, key
    return None


def _trace(spec, point, scen, where, stderr, culprit):
    for raw in stderr.splitlines():
        m = _MSG_RE.match(raw.strip())
        if not m or m.group("path") != scen:
            continue
        line = int(m.group("line")) if m.group("line") else None
        section, key, reason = m.group("section"), m.group("key"), m.group("reason")
        owner = None
        if line is not None:
            owner = next((tag for tag, lines in where.items() if line in lines), None)
        if owner is None and section is not None and (section, key) in where:
            owner = (section, key)
        if owner is None:
            if section is not None and line is None:
                # a cross-key rule (e.g. cm_params_check) names the key, not a line
                origin = spec.origin(section, key)
                if origin:
                    return SpecError(spec.path, origin[0], f"{origin[1]}: at {point.inputs}: {reason}")
            guilty = culprit()
            if guilty is not None:
                origin = spec.origin(*guilty)
                if origin:
                    what = f"[{section}] {key}: {reason}" if section is not None else reason
                    return SpecError(spec.path, origin[0], f"{origin[1]}: the scenario is then rejected: {what} "
                                     f"(at {point.inputs})")
            raw = raw.replace(scen, "the point's scenario")
            return SpecError(
                spec.path,
                spec.lines.key("", "base"),
                f"the base scenario {spec.base_path} is rejected with this point's keys: {raw.strip()}",
            )
        origin = spec.origin(*owner)
        label = origin[1] if origin else f'"{owner[0]}.{owner[1]}"'
        shown = {k: v for k, v in point.inputs.items()}
        return SpecError(spec.path, origin[0] if origin else 0, f"{label}: {reason} (at {shown})")
    return None  # not a scenario problem: the point itself will say what failed


def check(spec, points, cablesim, workers=2):
    """Raises the first SpecError (in spec order) that cablesim's loader finds."""
    picks = sample_points(spec, points)
    with tempfile.TemporaryDirectory(prefix="sweep-check-") as tmp:
        with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
            errors = list(ex.map(lambda p: _check_one(spec, p, cablesim, tmp), picks))
    errors = [e for e in errors if e is not None]
    if errors:
        raise min(errors, key=lambda e: e.line or 0)
