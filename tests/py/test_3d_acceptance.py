"""Issue 13's acceptance numbers on the 3-D scenarios, in process, by the same
measure as `make bench-3d` (tools/check/accept_3d.py):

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

sys.path.insert(0, str(ROOT / "tools" / "check"))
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


def test_accept_3d_measures_from_the_manoeuvre(tmp_path):
    """The measure itself, on a hand-made run: deviations before the heading
    command do not count, the worst after it does, with its time; the
    cross-track maximum is taken from 120 s on."""
    ini = tmp_path / "s.ini"
    ini.write_text("[run]\ntransient_s = 5\n\n[commands]\nat = 0 mode=auto ; ship_heading_deg=1 in a comment\n"
                   "at = 50 ship_heading_deg=90\n")
    rows = ["t_s,scope_m,scope_cmd_m,tension_n,tension_cmd_n,cross_track_m,ship_heading_deg"]
    for k in range(0, 201):
        t = float(k)
        tension = 500.0 if t < 50 else (330.0 if t == 70 else 300.0)   # +10 % at 70 s
        scope = 400.0 if t < 50 else (404.0 if t == 90 else 400.0)     # +1 % at 90 s
        ct = 9.0 if t == 100 else (3.0 if t == 150 else 0.5)           # 9 m before 120 s, 3 m after
        rows.append(f"{t},{scope},400,{tension},300,{ct},{min(90.0, max(0.0, t - 50))}")
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "timeseries.csv").write_text("\n".join(rows) + "\n")
    m = metrics(run_dir, ini)
    assert m["from_s"] == 50.0
    assert m["tension_dev_max_frac"] == pytest.approx(0.10) and m["tension_dev_max_at_s"] == 70.0
    assert m["scope_dev_max_frac"] == pytest.approx(0.01) and m["scope_dev_max_at_s"] == 90.0
    assert m["cross_track_max_after_m"] == 3.0
    assert (m["ship_heading_start_deg"], m["ship_heading_end_deg"]) == (0.0, 90.0)
    # no manoeuvre: from transient_s
    ini.write_text("[run]\ntransient_s = 5\n\n[commands]\nat = 0 mode=auto\n")
    assert metrics(run_dir, ini)["from_s"] == 5.0


# ---- the turn feed-forward (firmware/README.md "Turns", [controller] turn_ff_gain) ----
# The 90 deg turn at 0.5 and 1 deg/s (radius 210 m and 105 m, inside the 484 m
# stand-off), with the feed-forward off (the paper's law) and on at g = 0.5.
TURN_FF_GAIN = 0.5
TURN_TARGET_SCOPE, TURN_TARGET_TENSION = 0.02, 0.10


def turn_copy(tmp_path, rate_dps, gain):
    text = (SCENARIOS / "turn90.ini").read_text()
    for old, new in [("\nspeed_cmd_mps = 1.8288", f"\nmax_turn_rate_dps = {rate_dps}\nspeed_cmd_mps = 1.8288"),
                     ("\n[controller]\n", f"\n[controller]\nturn_ff_gain = {gain}\n"),
                     ("at = 60 ship_heading_deg=90", f"at = 60 ship_heading_deg=90 ship_turn_rate_dps={rate_dps}")]:
        assert old in text, old
        text = text.replace(old, new, 1)
    ini = tmp_path / f"turn90_{rate_dps}_ff{gain}.ini"
    ini.write_text(text)
    return ini


@pytest.fixture(scope="module")
def turn_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("turn_ff")
    out = {}
    for rate in (0.5, 1.0):
        for gain in (0.0, TURN_FF_GAIN):
            ini = turn_copy(tmp, rate, gain)
            _, run_dir = run(tmp, ini.stem, ini=ini)
            m = metrics(run_dir, ini)
            m["payout_max_mps"] = max(float(r["payout_rate_cmd_mps"]) for r in accept_rows(run_dir))
            out[rate, gain] = m
    return out


def accept_rows(run_dir):
    import csv
    with open(run_dir / "timeseries.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_turn_feed_forward_halves_the_tension_swing_at_half_a_degree(turn_runs):
    """At 0.5 deg/s the chord's predicted rate fed into the payout takes the
    tension's worst deviation from 22 % of the goal to 12 % (at most 0.6 of
    the paper law's), and leaves the scope's as it was (within half a point)."""
    off, on = turn_runs[0.5, 0.0], turn_runs[0.5, TURN_FF_GAIN]
    print("off", off, "\non", on)
    assert on["tension_dev_max_frac"] <= 0.6 * off["tension_dev_max_frac"], (off, on)
    assert on["scope_dev_max_frac"] <= off["scope_dev_max_frac"] + 0.005, (off, on)


def test_turn_feed_forward_at_one_degree_is_held_by_the_winch_rate(turn_runs):
    """At 1 deg/s the chord lengthens through the ship's turn faster than the
    paper's winch pays out (0.762 m/s): the command sits at the rate limit with
    the feed-forward on as off, and the tension's worst deviation moves by
    less than two points of the goal."""
    off, on = turn_runs[1.0, 0.0], turn_runs[1.0, TURN_FF_GAIN]
    print("off", off, "\non", on)
    assert on["payout_max_mps"] == pytest.approx(0.762, abs=1e-6)
    assert off["payout_max_mps"] == pytest.approx(0.762, abs=1e-6)
    assert abs(on["tension_dev_max_frac"] - off["tension_dev_max_frac"]) < 0.02, (off, on)


@pytest.mark.xfail(strict=True, reason="not met by the payout feed-forward (measured 2026-12-25, g = 0.5): "
                   "0.5 deg/s scope 8.8 %, tension 12.2 %; 1 deg/s scope 10.2 %, tension 48.5 %. The chord falls "
                   "11-15 % below the stand-off; paying that change out through the winch moves the scope by "
                   "definition, and at 1 deg/s the winch is at its rate limit. The turn mode below holds the chord "
                   "by the vehicle instead (firmware/README.md, Turns)")
@pytest.mark.parametrize("rate", [0.5, 1.0])
def test_turn_target_with_the_feed_forward(turn_runs, rate):
    m = turn_runs[rate, TURN_FF_GAIN]
    assert m["scope_dev_max_frac"] <= TURN_TARGET_SCOPE and m["tension_dev_max_frac"] <= TURN_TARGET_TENSION, m


# ---- the turn mode (firmware/README.md "Turns", [controller] turn_speed_margin_mps) ----
# While the formation bends the winch holds the scope and the vehicle the
# tension, its speed at most the margin above the ship's. 0.7 m/s is what
# the simulated vehicle can add at 90 % of the 70 lb goal (its 489.1 N of
# thrust against 34 U^2 of hull drag: 2.48 m/s, sim/PARAMETERS.md).
TURN_MARGIN_MPS = 0.7
BIG_THRUST_N, BIG_MARGIN_MPS = 5000, 3.0
# The vehicle's guidance that holds the chord to the ship in turns tighter
# than half the stand-off ([uuv] chord_radius_ratio; sim/src/system/README.md,
# "Holding the chord"), at its default turn rate of the chord (1.1 V).
CHORD_RADIUS_RATIO = 0.5


def turn_mode_copy(tmp_path, rate_dps, margin_mps, thrust_n=None, chord_radius_ratio=None):
    ini = turn_copy(tmp_path, rate_dps, 0.0)
    text = ini.read_text().replace("\n[controller]\n", f"\n[controller]\nturn_speed_margin_mps = {margin_mps}\n", 1)
    assert "\n[uuv]\n" in text
    if thrust_n is not None:
        text = text.replace("\n[uuv]\n", f"\n[uuv]\nmax_thrust_n = {thrust_n}\n", 1)
    if chord_radius_ratio is not None:
        text = text.replace("\n[uuv]\n", f"\n[uuv]\nchord_radius_ratio = {chord_radius_ratio}\n", 1)
    out = tmp_path / f"turn90_{rate_dps}_margin{margin_mps}_thrust{thrust_n}_chord{chord_radius_ratio}.ini"
    out.write_text(text)
    return out


def chord_range(rows, from_s):
    """The horizontal distance from the ship's reference point to the vehicle
    from from_s on (rows: accept_rows of the run), as fractions of its value
    at from_s: (min, max)."""
    import math
    rows = [r for r in rows if float(r["t_s"]) >= from_s]
    c = [math.hypot(float(r["uuv_x_m"]) - float(r["ship_x_m"]), float(r["uuv_y_m"]) - float(r["ship_y_m"]))
         for r in rows]
    return min(c) / c[0], max(c) / c[0]


def ground_speed_range_mps(rows):
    """The vehicle's ground speed over 1 s (10 rows) from its positions
    (rows: accept_rows of the run)."""
    import math
    p = [(float(r["uuv_x_m"]), float(r["uuv_y_m"])) for r in rows]
    t = [float(r["t_s"]) for r in rows]
    v = [math.hypot(p[k + 10][0] - p[k][0], p[k + 10][1] - p[k][1]) / (t[k + 10] - t[k]) for k in range(len(p) - 10)]
    return min(v), max(v)


@pytest.fixture(scope="module")
def turn_mode_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("turn_mode")
    out = {}
    for key, (margin, thrust, chord) in {(0.5, "vehicle"): (TURN_MARGIN_MPS, None, None),
                                         (1.0, "vehicle"): (TURN_MARGIN_MPS, None, None),
                                         (1.0, "big"): (BIG_MARGIN_MPS, BIG_THRUST_N, None),
                                         (0.5, "chord"): (TURN_MARGIN_MPS, None, CHORD_RADIUS_RATIO),
                                         (1.0, "chord"): (TURN_MARGIN_MPS, None, CHORD_RADIUS_RATIO)}.items():
        ini = turn_mode_copy(tmp, key[0], margin, thrust, chord)
        _, run_dir = run(tmp, ini.stem, ini=ini)
        m = metrics(run_dir, ini)
        rows = accept_rows(run_dir)
        m["vehicle_speed_cmd_max_mps"] = max(float(r["vehicle_speed_cmd_mps"]) for r in rows)
        m["ground_speed_min_mps"], m["ground_speed_max_mps"] = ground_speed_range_mps(rows)
        m["speed_limit_ticks"] = sum(1 for r in rows if int(r["status"]) & (1 << 9))  # CM_STB_SPEED_LIMIT
        m["chord_min_frac"], m["chord_max_frac"] = chord_range(rows, m["from_s"])
        out[key] = m
    return out


@pytest.mark.parametrize("rate", [
    0.5,
    pytest.param(1.0, marks=pytest.mark.xfail(strict=True, reason=(
        "not met (measured 2026-12-25, margin 0.7 m/s): tension 44.5 %, scope 3.0 %. The vehicle's thrust "
        "holds it: rounding its corner it must outrun the chord's shortening at about 2.76 m/s over ground "
        "with the tension near its goal (the same law with 5000 N of thrust: tension 7.2 %, scope 1.3 %, "
        "test_turn_mode_at_one_degree_is_held_by_the_vehicle_thrust); its 489.1 N reach 2.29 m/s at 311 N "
        "(measured at most 2.54 m/s as the tension falls), so the tension falls to 173 N (-44 %) "
        "(firmware/README.md, Turns). The vehicle that holds the chord instead of the path meets it: "
        "test_turn_target_holding_the_chord"))),
])
def test_turn_target_with_the_turn_mode(turn_mode_runs, rate):
    """Issue 22's turn target: a 90 deg turn keeps the scope within 2 % and
    the tension within 10 % of their goals, from the heading command on."""
    m = turn_mode_runs[rate, "vehicle"]
    print(m)
    assert m["scope_dev_max_frac"] <= TURN_TARGET_SCOPE and m["tension_dev_max_frac"] <= TURN_TARGET_TENSION, m


def test_turn_mode_at_one_degree_is_held_by_the_vehicle_thrust(turn_mode_runs):
    """At 1 deg/s the limit is the vehicle, not the law: the same law with a
    vehicle of 5000 N of thrust (and a 3 m/s margin) meets the target, its
    ground speed reaching more than the 2.54 m/s the real vehicle makes,
    while the real vehicle's command sits at its margin (SPEED_LIMIT)."""
    real, big = turn_mode_runs[1.0, "vehicle"], turn_mode_runs[1.0, "big"]
    print("real", real, "\nbig", big)
    assert big["scope_dev_max_frac"] <= TURN_TARGET_SCOPE and big["tension_dev_max_frac"] <= TURN_TARGET_TENSION, big
    assert big["ground_speed_max_mps"] > real["ground_speed_max_mps"] + 0.15, (real, big)
    assert real["vehicle_speed_cmd_max_mps"] == pytest.approx(1.829 + TURN_MARGIN_MPS, abs=1e-6)
    assert real["speed_limit_ticks"] > 100, real


# ---- the turn mode with the vehicle holding the chord ([uuv] chord_radius_ratio) ----

@pytest.mark.parametrize("rate", [0.5, 1.0])
def test_turn_target_holding_the_chord(turn_mode_runs, rate):
    """Issue 22's turn target met at 0.5 and 1 deg/s by the turn mode when the
    vehicle's guidance holds the chord to the ship through the turn instead of
    following the ship's path (measured 2026-12-25: 0.5 deg/s tension 4.0 %,
    scope 0.03 %; 1 deg/s tension 7.1 %, scope 0.08 %), with the vehicle's
    own 489.1 N of thrust."""
    m = turn_mode_runs[rate, "chord"]
    print(m)
    assert m["scope_dev_max_frac"] <= TURN_TARGET_SCOPE and m["tension_dev_max_frac"] <= TURN_TARGET_TENSION, m


def test_holding_the_chord_keeps_the_stand_off(turn_mode_runs):
    """The guidance does what it says: through the 1 deg/s turn the distance
    from the ship to the vehicle stays within 5 % of its value at the command
    (measured 0.966..1.000; held by the turn mode's speed loop on the
    tension, the guidance turning it at the rate a ground speed of 1.1 x the
    ship's allows), while on the ship's path, under the same law, it falls
    below 0.92 (measured 0.907: two points a stand-off apart on a 105 m arc
    are closer than on the line). And the turn mode is still what holds the
    tension: the vehicle's command leaves the ship's speed."""
    chord, path = turn_mode_runs[1.0, "chord"], turn_mode_runs[1.0, "vehicle"]
    print("chord", chord, "\npath", path)
    assert chord["chord_min_frac"] >= 0.95 and chord["chord_max_frac"] <= 1.05, chord
    assert path["chord_min_frac"] < 0.92, path
    assert chord["vehicle_speed_cmd_max_mps"] > 1.829 + 0.2, chord


def test_chord_keys_are_checked(tmp_path):
    """The guidance's keys are validated at load with the file and line."""
    need_programs()
    text = (SCENARIOS / "turn90.ini").read_text()
    for key, value, why in [("chord_speed_ratio", "1", "(1, 2]"), ("chord_radius_ratio", "-0.1", "[0, 10]")]:
        ini = tmp_path / f"bad_{key}.ini"
        ini.write_text(text.replace("\n[uuv]\n", f"\n[uuv]\n{key} = {value}\n", 1))
        line = ini.read_text().splitlines().index(f"{key} = {value}") + 1
        p = subprocess.run([str(CABLESIM), "run", str(ini), "--out", str(tmp_path / key), "--quiet"],
                           capture_output=True, text=True, timeout=60)
        assert p.returncode != 0, p.stdout
        assert f"{ini}:{line}: [uuv] {key}" in p.stderr and why in p.stderr, p.stderr
