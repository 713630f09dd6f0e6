"""The paper's three cases (Figs. 7-9) over LCM, two processes in lockstep,
judged on their outcomes: the commanded scope within 0.5 %, the tension
within 5 % of 70 lb once settled, and the constraint error norm below 1 cm
after the initial transient."""
import configparser

import numpy as np
import pytest

from conftest import CABLESIM, PAPER_CASE_SHA256, SCENARIOS, need_programs, planar_sha256, read_timeseries

LB_N = 4.448222
FT_M = 0.3048
SCOPE_BAND = 0.005
TENSION_BAND = 0.05
SETTLED_FOR_S = 60  # the bands must hold over at least the last minute
# README, "The paper's three cases"
SETTLE_TIME_S = {"deploy": 629.4, "retrieve": 648.7, "stationkeep": 13.7}


def scenario_value(path, section, key):
    cp = configparser.ConfigParser(inline_comment_prefixes=(";",), strict=False)
    cp.read(path)
    return float(cp[section][key])


@pytest.mark.parametrize("name,goal_ft", [("deploy", 2200), ("retrieve", 1000), ("stationkeep", 1600)])
def test_paper_case_over_lcm(tmp_path, procs, lcm_url, name, goal_ft):
    scenario = SCENARIOS / f"{name}.ini"
    node = procs.node(lcm_url, scenario)
    out = tmp_path / name
    sim = procs.sim(scenario, out, "--transport", "lcm", "--lcm-url", lcm_url)
    assert sim.wait(timeout=240) == 0, sim.log.read_text()
    node.terminate()
    node.wait(timeout=5)

    ts = read_timeseries(out / "timeseries.csv")
    t, scope, tension, cerr = ts["t_s"], ts["scope_m"], ts["tension_n"], ts["constraint_error_m"]
    goal_m, tension_goal_n = goal_ft * FT_M, 70 * LB_N
    assert ts["scope_cmd_m"][-1] == pytest.approx(goal_m, abs=1e-3)
    assert ts["tension_cmd_n"][-1] == pytest.approx(tension_goal_n, abs=0.01)
    in_band = (np.abs(scope - goal_m) <= SCOPE_BAND * goal_m) & (
        np.abs(tension - tension_goal_n) <= TENSION_BAND * tension_goal_n)
    assert in_band[-1], f"final scope {scope[-1]:.2f} m, tension {tension[-1]:.1f} N"
    out_idx = np.flatnonzero(~in_band)
    settle_t = t[out_idx[-1] + 1] if len(out_idx) else t[0]
    assert t[-1] - settle_t >= SETTLED_FOR_S, f"settled only at t = {settle_t:.1f} s of {t[-1]:.1f} s"

    transient_s = scenario_value(scenario, "run", "transient_s")
    after = t > transient_s
    assert cerr[after].max() < 0.01, f"constraint error {cerr[after].max():.3g} m after {transient_s} s"
    # The simulator's own summary agrees that the run settled.
    assert "Settled (" in (out / "summary.txt").read_text()
    # Lockstep over LCM is bit-identical to the in-process run, whose output is pinned.
    assert planar_sha256(out / "timeseries.csv") == PAPER_CASE_SHA256[name]


@pytest.mark.parametrize("name", sorted(PAPER_CASE_SHA256))
def test_paper_case_output_pinned_in_process(tmp_path, name):
    """The in-process run of each paper case writes the pinned time series."""
    import subprocess

    need_programs()
    out = tmp_path / name
    r = subprocess.run([str(CABLESIM), "run", str(SCENARIOS / f"{name}.ini"), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, r.stderr
    assert planar_sha256(out / "timeseries.csv") == PAPER_CASE_SHA256[name]
    # settled under the dwell rule (the bands held for at least the scope
    # loop's 1/K_V = 100 s), at the settling times the README quotes
    import json

    js = json.loads((out / "summary.json").read_text())
    assert js["verdict"] == "settled" and js["rule_dwell_s"] == pytest.approx(100.0)
    assert js["settle_time_s"] == pytest.approx(SETTLE_TIME_S[name], abs=0.05)
    assert js["dwell_s"] == pytest.approx(js["end_t_s"] - js["settle_time_s"]) and js["dwell_s"] >= 100
