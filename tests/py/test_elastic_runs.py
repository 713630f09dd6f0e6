"""The elastic cable in whole runs at the control step (issue 20): the
straight start of stationkeep.ini at 0.1 s for n = 100, 200 and 1000 with and
without elasticity (it diverged at 1.0-3.3 s before the step relinearized its
geometric stiffness and stopped extrapolating across slack rods), and sea
state 4 at 0.1 s against the same model at a converged small step (shortened:
120 s, statistics from 40 s; sim/PARAMETERS.md has the 600 s numbers and the
RK4 reference)."""
import json
import re
import subprocess

import pytest

from conftest import CABLESIM, SCENARIOS, need_programs, read_timeseries
from test_3d_outputs import short_copy, significant

ELASTIC = "\n[cable]\nea_n = 1.0e6\naxial_damping_ns = 1.0e4\n"


def run(scenario, out, *args):
    need_programs()
    return subprocess.run([str(CABLESIM), "run", str(scenario), "--out", str(out), "--quiet", *map(str, args)],
                          capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("elastic", [False, True], ids=["inextensible", "elastic"])
@pytest.mark.parametrize("n", [100, 200, 1000])
def test_straight_start_at_the_control_step(tmp_path, n, elastic):
    """The first 3 s (the tension from 0 to ~300 N, where the step diverged)
    with no error and the tip constraint error below 1 cm."""
    sc = short_copy(SCENARIOS / "stationkeep.ini", tmp_path / "sk.ini", 3, transient_s=0,
                    extra=ELASTIC if elastic else "")
    r = run(sc, tmp_path / "out", "--n", n, "--dt", 0.1)
    assert r.returncode == 0, r.stderr
    ts = read_timeseries(tmp_path / "out" / "timeseries.csv")
    assert ts["t_s"][-1] == pytest.approx(3.0)
    assert ts["constraint_error_m"].max() < 0.01
    assert ts["tension_n"].max() > 150.0  # the transient happened


def stats(out, t0):
    ts = read_timeseries(out / "timeseries.csv")
    t, T = ts["t_s"], ts["tension_n"]
    m = t >= t0 - 1e-9
    sig, waves = significant(t, T, ts["tension_cmd_n"], t0)
    return {"mean": T[m].mean(), "std": T[m].std(), "max": T[m].max(), "sig": sig, "waves": waves}


def test_sea_state_at_the_control_step(tmp_path):
    """seastate4.ini (elastic) at its 0.1 s step against the same model at
    5 ms, whose statistics agree with 20 ms to 0.05 % (sim/PARAMETERS.md):
    mean, standard deviation and significant value within 2 %, maximum within
    5 %; the 0.1 s run ends (no divergence) and has slack-free statistics of a
    sea (std well above calm water's)."""
    sc = short_copy(SCENARIOS / "seastate4.ini", tmp_path / "ss4.ini", 120, transient_s=40)
    assert re.search(r"(?m)^ea_n = 1\.0e6", sc.read_text())
    assert run(sc, tmp_path / "coarse").returncode == 0
    r = run(sc, tmp_path / "fine", "--dt", 0.005)
    assert r.returncode == 0, r.stderr
    a, b = stats(tmp_path / "coarse", 40.0), stats(tmp_path / "fine", 40.0)
    print(a, b)
    assert a["waves"] >= 6
    assert a["std"] > 20.0
    for k, tol in (("mean", 0.02), ("std", 0.02), ("sig", 0.02), ("max", 0.05)):
        assert a[k] == pytest.approx(b[k], rel=tol), k
    js = json.loads((tmp_path / "coarse" / "summary.json").read_text())
    assert js["verdict"] != "failed"


@pytest.mark.parametrize("hs", [3.0, 4.0])
def test_higher_seas_run_at_the_control_step(tmp_path, hs):
    """Hs 3 m and 4 m (where the inextensible cable's snap loads reached
    2484 N and 2971 N at 5 ms) run at 0.1 s to their end, shortened. Their
    snaps are not resolved as well as sea state 4's: the tip constraint error
    peaks at ~0.10 m there (sea state 4: 10 mm; the run's divergence threshold
    is 1 m); bounded here at 0.2 m."""
    text = (SCENARIOS / "seastate4.ini").read_text()
    text, k = re.subn(r"(?m)^hs_m = \S+", f"hs_m = {hs}", text)
    assert k == 1
    src = tmp_path / "hs.ini"
    src.write_text(text)
    sc = short_copy(src, tmp_path / "hs_short.ini", 150, transient_s=40)
    r = run(sc, tmp_path / "out")
    assert r.returncode == 0, r.stderr
    ts = read_timeseries(tmp_path / "out" / "timeseries.csv")
    assert ts["t_s"][-1] == pytest.approx(150.0)
    assert ts["constraint_error_m"][ts["t_s"] >= 40].max() < 0.2


def test_stretched_length_reported(tmp_path):
    """An elastic cable's run reports its stretched length beside the
    unstretched scope: the column stretched_length_m (its last row equal to
    summary.json's final_stretched_length_m) and the summary's line. The
    towed cable's stretch is the static one, S (T_ship + T_vehicle) / (2 EA),
    the tension's mean along it taken as that of its two ends: within 2 %
    (the tension is not linear along a towed cable; measured -0.6 % at 20 s
    of deploy.ini). The inextensible run has neither column nor keys."""
    src = (SCENARIOS / "deploy.ini").read_text()
    (tmp_path / "el.ini").write_text(src + ELASTIC)
    (tmp_path / "in.ini").write_text(src)
    for name in ("el", "in"):
        r = run(tmp_path / f"{name}.ini", tmp_path / name, "--duration", 20)
        assert r.returncode == 0, r.stderr
    ts = read_timeseries(tmp_path / "el" / "timeseries.csv")
    js = json.loads((tmp_path / "el" / "summary.json").read_text())
    assert js["final_stretched_length_m"] == pytest.approx(ts["stretched_length_m"][-1], rel=1e-8)
    stretch = js["final_stretched_length_m"] - ts["scope_m"][-1]
    assert js["final_stretch_m"] == pytest.approx(stretch, abs=2e-6)  # the CSV's 9 digits of ~500 m
    expected = ts["scope_m"][-1] * (ts["tow_tension_n"][-1] + ts["tension_n"][-1]) / 2 / 1.0e6
    assert stretch == pytest.approx(expected, rel=0.02)
    assert js["stretch_max_m"] >= js["final_stretch_m"]
    assert "the elastic cable stretched to" in (tmp_path / "el" / "summary.txt").read_text()
    header = (tmp_path / "in" / "timeseries.csv").read_text().split("\n", 1)[0]
    assert "stretched_length_m" not in header
    js_in = json.loads((tmp_path / "in" / "summary.json").read_text())
    assert not any(k.startswith(("final_stretch", "stretch_max")) for k in js_in)
