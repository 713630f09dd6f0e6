"""Issue 13's acceptance numbers on the 3-D scenarios, in process, by the same
measure as `make bench-3d` (tools/accept_3d.py):

- through the 90 and 180 deg turns the tension at the vehicle stays within
  +-20 % of its goal and the scope within 2 % of its goal, from the heading
  command to the end of the run;
- in the 0.3 m/s cross current the cross-track error stays below 5 m from
  120 s on.

The runs here are the scenarios cut short (--duration, --n) where a full run
would cost more than a few seconds; `make bench-3d` runs them whole. A cut
run still holds the whole turn (it ends well after the ship's heading has
settled), so it asserts the same property."""
import subprocess
import sys

import pytest

from conftest import CABLESIM, ROOT, SCENARIOS, need_programs

sys.path.insert(0, str(ROOT / "tools"))
from accept_3d import CROSS_TRACK_AFTER_S, CROSS_TRACK_LIMIT_M, SCOPE_BAND, TENSION_BAND, metrics  # noqa: E402


def run(tmp_path, name, *extra):
    need_programs()
    ini = SCENARIOS / f"{name}.ini"
    assert ini.exists(), f"{ini} is missing"
    out = tmp_path / name
    p = subprocess.run([str(CABLESIM), "run", str(ini), "--out", str(out), "--quiet", *map(str, extra)],
                       capture_output=True, text=True, timeout=120)
    assert (out / "timeseries.csv").exists(), p.stdout + p.stderr
    return ini, out


@pytest.mark.parametrize("name", ["turn90", "turn180"])
def test_turn_tension_and_scope(tmp_path, name):
    ini, out = run(tmp_path, name)
    m = metrics(out, ini)
    print(name, m)
    assert m["from_s"] > 0.0, "the scenario has no ship_heading_deg command"
    turned = abs(m["ship_heading_end_deg"] - m["ship_heading_start_deg"])
    assert turned > (80.0 if name == "turn90" else 170.0), m
    assert m["tension_dev_max_frac"] <= TENSION_BAND, m
    assert m["scope_dev_max_frac"] <= SCOPE_BAND, m


def test_cross_current_cross_track(tmp_path):
    ini, out = run(tmp_path, "crosscurrent")
    m = metrics(out, ini)
    print(m)
    assert m["end_s"] > CROSS_TRACK_AFTER_S + 60.0, m
    assert m["cross_track_max_after_m"] < CROSS_TRACK_LIMIT_M, m
