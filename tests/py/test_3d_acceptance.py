"""Issue 13's acceptance numbers on the 3-D scenarios, in process, by the same
measure as `make bench-3d` (tools/accept_3d.py):

- through the 90 and 180 deg turns the tension at the vehicle stays within
  +-20 % of its goal and the scope within 2 % of its goal, from the heading
  command to the end of the run;
- in the 0.3 m/s cross current the cross-track error stays below 5 m from
  120 s on.

The scenarios are run whole: at n = 50 and the 0.1 s tick each costs about
1 s of CPU (turn180, 1800 s: 1.6 s), so no shortened variant is needed.
`make bench-3d` prints the same numbers in a table, with the turn-rate
variants that show where the scope band is lost. The cross current is also
run without the vehicle's lateral control, to show that the limit is the
control's doing (the vehicle then drifts off by more than a hundred
metres)."""
import subprocess
import sys

import pytest

from conftest import CABLESIM, ROOT, SCENARIOS, need_programs

sys.path.insert(0, str(ROOT / "tools"))
from accept_3d import CROSS_TRACK_AFTER_S, CROSS_TRACK_LIMIT_M, SCOPE_BAND, TENSION_BAND, metrics  # noqa: E402


def run(tmp_path, name, *extra, ini=None):
    need_programs()
    ini = ini or SCENARIOS / f"{name}.ini"
    assert ini.exists(), f"{ini} is missing"
    out = tmp_path / (name + "_run")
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


def test_cross_current_needs_the_lateral_control(tmp_path):
    """The same run with the vehicle's sway force, crab and line of sight off
    leaves the track by far more than the limit: the criterion measures the
    control, not a calm case."""
    text = (SCENARIOS / "crosscurrent.ini").read_text()
    assert "\n[uuv]\n" in text
    off = "sway_kp = 0\nsway_kd = 0\nsway_ki = 0\nmax_crab_deg = 0\nlos_lookahead_m = 100000\n"
    ini = tmp_path / "crosscurrent_nolateral.ini"
    ini.write_text(text.replace("\n[uuv]\n", "\n[uuv]\n" + off, 1))
    _, out = run(tmp_path, "crosscurrent_nolateral", ini=ini)
    m = metrics(out, ini)
    print(m)
    assert m["cross_track_max_after_m"] > 10 * CROSS_TRACK_LIMIT_M, m
