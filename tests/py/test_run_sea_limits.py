"""tools/run/run_sea.py's "limit held" column takes the winches' limits from
the rows' scenarios ([winch] over sim/scenarios/template.ini's defaults), so
that it stays true when a scenario changes."""
import subprocess

import numpy as np

from conftest import CABLESIM, need_programs

import run_sea


def series(rate_mps, tow_n=300.0):
    t = np.arange(0.0, 100.0 + 1e-9, 0.1)
    return {"t_s": t, "payout_rate_mps": np.full_like(t, rate_mps), "tow_tension_n": np.full_like(t, tow_n)}


def test_the_shipped_rows_limits():
    texts = run_sea.scenario_texts()
    assert run_sea.winch_limits(texts["paper/paper"]) == ("paper", 0.762, 0.15, None)  # the defaults
    assert run_sea.winch_limits(texts["mode/fast"]) == ("fast", 2.0, 2.0, 3000.0)
    assert run_sea.winch_limits(texts["paper/fast"]) == ("fast", 2.0, 2.0, 3000.0)
    assert run_sea.winch_limits(texts["floor"])[1:] == (None, None, None)
    label, frac = run_sea.limits(series(1.0), texts["floor"])
    assert label == "none (no limits)" and frac == 0.0


def test_a_changed_scenario_changes_the_column():
    """At 1.19 m/s and 300 N: free under the fast winch's 2 m/s, at the limit
    with fast_max_rate_mps = 1.2 or with fast_max_power_w = 357 (1.19 m/s at
    300 N); the paper winch at 0.7 m/s likewise with [winch] max_rate_mps =
    0.7."""
    texts = run_sea.scenario_texts()
    ahc = texts["mode/fast"]
    label, frac = run_sea.limits(series(1.19), ahc)
    assert label.startswith("rate 2 m/s or power 3 kW: 0.0 %") and frac == 0.0
    slow = run_sea.substitute(ahc, r"^model = fast\b.*$", "model = fast\nfast_max_rate_mps = 1.2")
    label, frac = run_sea.limits(series(1.19), slow)
    assert label.startswith("rate 1.2 m/s or power 3 kW: 100.0 %") and frac == 1.0
    weak = run_sea.substitute(ahc, r"^model = fast\b.*$", "model = fast\nfast_max_power_w = 357 ; W")
    label, frac = run_sea.limits(series(1.19), weak)
    assert label.startswith("rate 2 m/s or power 0.357 kW: 100.0 %") and frac == 1.0
    # the paper winch at 0.7 m/s: free under its 0.762 m/s, at a 0.7 m/s limit
    assert run_sea.limits(series(0.7), texts["paper/paper"])[1] == 0.0
    paper = run_sea.substitute(texts["paper/paper"], r"^\[winch\]$", "[winch]\nmax_rate_mps = 0.7")
    label, frac = run_sea.limits(series(0.7), paper)
    assert label.startswith("rate 0.7 m/s: 100.0 %, acceleration 0.15 m/s^2") and frac == 1.0


def test_a_slower_drive_in_a_run_shows_in_the_column(tmp_path):
    """A run of the mode on a 0.3 m/s drive (90 s of sea state 4, which asks
    up to about 0.6 m/s): the row's column names 0.3 m/s and finds the drive
    at it; with the limits once written into run_sea.py (2 m/s) it read 0 %."""
    need_programs()
    text = run_sea.substitute(run_sea.scenario_texts(90)["mode/fast"], r"^model = fast\b.*$",
                              "model = fast\nfast_max_rate_mps = 0.3")
    sc = tmp_path / "slow.ini"
    sc.write_text(text)
    r = subprocess.run([str(CABLESIM), "run", str(sc), "--out", str(tmp_path / "run"), "--quiet"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    row = run_sea.row_stats("mode/fast", tmp_path / "run", text)
    print(row["limit_held"])
    assert row["limit_held"].startswith("rate 0.3 m/s or power 3 kW: ")
    assert row["limit_frac"] > 0.01
