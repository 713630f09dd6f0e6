"""The 3-D outputs of a run: the columns after the planar 18, the tension
statistics of summary.txt and summary.json (recomputed here from the CSV by
their definitions), the 3-D figures, a seeded sea state byte-identical in
process, over LCM and from run to run, calm water changing nothing, and the
[waves] keys validated. Shortened copies of the scenarios keep it brief."""
import json
import re
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest

from conftest import (CABLESIM, ELASTIC_COLUMNS, PLANAR_HEADER, ROOT, SCENARIOS, TIMESERIES_HEADER,
                      need_programs, planar_sha256, read_timeseries, sha256)

SEASTATE = SCENARIOS / "seastate4.ini"
SHORT_S = 120  # ramp 30 s, statistics from 40 s: about ten encounter periods


def short_copy(src, dst, duration_s, transient_s=None, extra=""):
    text = src.read_text()
    text, n = re.subn(r"(?m)^duration_s = \S+", f"duration_s = {duration_s}", text)
    assert n == 1
    if transient_s is None:  # the loader refuses a transient that is not before the end
        m = re.search(r"(?m)^transient_s = (\S+)", text)
        if m and float(m[1]) >= duration_s:
            transient_s = duration_s / 2
    if transient_s is not None:
        text, n = re.subn(r"(?m)^transient_s = \S+", f"transient_s = {transient_s}", text)
        assert n == 1
    dst.write_text(text + extra)
    return dst


def run(scenario, out, *args):
    need_programs()
    r = subprocess.run([str(CABLESIM), "run", str(scenario), "--out", str(out), "--quiet", *map(str, args)],
                       capture_output=True, text=True, timeout=120)
    return r


@pytest.fixture(scope="module")
def seastate_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("seastate")
    sc = short_copy(SEASTATE, d / "seastate4_short.ini", SHORT_S, transient_s=40)
    out = d / "inproc"
    r = run(sc, out)
    assert r.returncode == 0, r.stderr
    return sc, out


def test_columns_after_the_planar_ones(seastate_run):
    _, out = seastate_run
    header = (out / "timeseries.csv").read_text().split("\n", 1)[0]
    assert header == TIMESERIES_HEADER + "," + ELASTIC_COLUMNS  # seastate4's cable is elastic
    assert header.startswith(PLANAR_HEADER + ",")
    assert header.split(",")[18:25] == ["ship_y_m", "ship_heading_deg", "uuv_heading_deg", "cross_track_m",
                                        "tow_x_m", "tow_y_m", "tow_z_m"]
    ts = read_timeseries(out / "timeseries.csv")
    t = ts["t_s"]
    # the sea ramps in from t = 0: calm at the start, moving after the ramp
    assert ts["tow_z_m"][0] == 0.0
    after = t >= 40
    assert np.std(ts["tow_z_m"][after]) > 0.2
    assert np.std(ts["wave_elevation_m"][after]) == pytest.approx(1.9 / 4, rel=0.35)
    # the tow point rides 30 m aft of the ship's reference point (surge from
    # pitch is zero at the waterline tow point)
    assert np.allclose(ts["tow_x_m"], ts["ship_x_m"] - 30.0, atol=1e-6)
    # the elastic cable's first rod goes slack in the deepest troughs (0 N
    # exactly, 134 of 6001 ticks over the scenario's 600 s): never negative,
    # taut nearly always
    assert np.all(ts["tow_tension_n"] >= 0)
    assert np.mean(ts["tow_tension_n"] > 0) > 0.9


def significant(t, tension, goal, from_s):
    """The README's definition, written again: a wave runs from one up-
    crossing of the goal by the tension to the next; its peak is its largest
    tension; the significant tension is the mean of the highest third."""
    m = t >= from_s - 1e-9
    x, g = tension[m], goal[m]
    e = x - g
    ups = np.flatnonzero((e[:-1] < 0) & (e[1:] >= 0)) + 1
    peaks = [x[a:b].max() for a, b in zip(ups[:-1], ups[1:])]
    peaks.sort(reverse=True)
    third = len(peaks) // 3
    return np.mean(peaks[:third]), len(peaks)


def test_tension_statistics(seastate_run):
    _, out = seastate_run
    js = json.loads((out / "summary.json").read_text())
    ts = read_timeseries(out / "timeseries.csv")
    t, T = ts["t_s"], ts["tension_n"]
    m = t >= 40 - 1e-9
    assert js["tension_stats_from_t_s"] == pytest.approx(40.0)
    # the CSV holds 9 significant digits of what the summary accumulated
    assert js["tension_mean_n"] == pytest.approx(T[m].mean(), rel=1e-8)
    assert js["tension_std_n"] == pytest.approx(T[m].std(), rel=1e-6)
    assert js["tension_stats_max_n"] == pytest.approx(T[m].max(), rel=1e-8)
    sig, waves = significant(t, T, ts["tension_cmd_n"], 40.0)
    assert waves >= 6 and js["tension_waves"] == waves
    assert js["tension_significant_n"] == pytest.approx(sig, rel=1e-8)
    # the sea makes the tension fluctuate: well above the calm run's swing
    assert js["tension_std_n"] > 20.0
    assert js["tension_mean_n"] < js["tension_significant_n"] < js["tension_stats_max_n"]
    text = (out / "summary.txt").read_text()
    assert re.search(r"significant [0-9.]+ N \(mean of the highest third of %d wave peaks\)" % waves, text), text
    assert "standard deviation" in text


def test_figures(seastate_run, tmp_path):
    _, out = seastate_run
    r = subprocess.run([sys.executable, ROOT / "tools" / "plot" / "plot_3d.py", out, "--out", tmp_path],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    for name in ("plan.png", "shapes3d.png", "tension_spectrum.png"):
        img = mpimg.imread(tmp_path / name)
        assert img.shape[0] > 300 and img.shape[1] > 400, name
        assert img[..., :3].std() > 0.02, name  # not blank


def test_welch_parseval_and_peak():
    import plot_3d

    fs, f0 = 10.0, 0.125
    t = np.arange(0, 600, 1 / fs)
    x = 3.0 + 2.0 * np.sin(2 * np.pi * f0 * t) + 0.1 * np.random.default_rng(1).standard_normal(len(t))
    f, p = plot_3d.welch(x, fs)
    assert f[np.argmax(p)] == pytest.approx(f0, abs=fs / 1024)
    # integral of the one-sided PSD = variance (2^2 / 2 + 0.1^2), the window's leakage aside
    assert np.sum(p) * (f[1] - f[0]) == pytest.approx(np.var(x), rel=0.03)


def test_seeded_sea_byte_identical_in_process_and_over_lcm(seastate_run, tmp_path):
    sc, out = seastate_run
    again = tmp_path / "again"
    r = run(sc, again)
    assert r.returncode == 0, r.stderr
    assert sha256(again / "timeseries.csv") == sha256(out / "timeseries.csv")
    lcm = tmp_path / "lcm"
    r = subprocess.run([str(ROOT / "tools" / "run" / "lockstep_lcm.sh"), str(sc), str(lcm), "--quiet"],
                       capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr
    assert (lcm / "timeseries.csv").read_bytes() == (out / "timeseries.csv").read_bytes()
    assert (lcm / "shapes.csv").read_bytes() == (out / "shapes.csv").read_bytes()
    # another seed, another sea
    other = short_copy(SEASTATE, tmp_path / "seed5.ini", 40)
    other.write_text(other.read_text().replace("seed = 4", "seed = 5"))
    r = run(other, tmp_path / "seed5")
    assert r.returncode == 0, r.stderr
    a = read_timeseries(out / "timeseries.csv")["wave_elevation_m"][:401]
    b = read_timeseries(tmp_path / "seed5" / "timeseries.csv")["wave_elevation_m"]
    assert np.abs(a - b).max() > 0.1


def test_turn_over_lcm_byte_identical_and_plotted(tmp_path):
    """The first 300 s of the 90-degree turn: the vehicle turns first (its
    heading toward 90 deg, the ship's still 0 while the vehicle has not reached
    its turn point), the same bytes in process and over LCM, and the plan view."""
    sc = short_copy(SCENARIOS / "turn90.ini", tmp_path / "turn90_short.ini", 300)
    r = run(sc, tmp_path / "inproc")
    assert r.returncode == 0, r.stderr
    r = subprocess.run([str(ROOT / "tools" / "run" / "lockstep_lcm.sh"), str(sc), str(tmp_path / "lcm"), "--quiet"],
                       capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr
    for f in ("timeseries.csv", "shapes.csv"):
        assert (tmp_path / "lcm" / f).read_bytes() == (tmp_path / "inproc" / f).read_bytes(), f
    ts = read_timeseries(tmp_path / "inproc" / "timeseries.csv")
    t = ts["t_s"]
    assert np.all(ts["ship_heading_deg"][t <= 60] == 0.0) and np.all(ts["uuv_heading_deg"][t <= 60] == 0.0)
    assert ts["uuv_heading_deg"][-1] > 20.0  # turning toward +y (to port)
    assert ts["uuv_y_m"][-1] > 10.0
    js = json.loads((tmp_path / "inproc" / "summary.json").read_text())
    assert js["cross_track_max_after_120s_m"] == pytest.approx(np.abs(ts["cross_track_m"][t >= 120 - 1e-9]).max(),
                                                               rel=1e-8)
    r = subprocess.run([sys.executable, ROOT / "tools" / "plot" / "plot_3d.py", tmp_path / "inproc"], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert mpimg.imread(tmp_path / "inproc" / "plan.png").shape[0] > 300


def test_calm_sea_changes_nothing(tmp_path):
    """hs_m = 0 (or no [waves] section) leaves every column as it was."""
    deploy = SCENARIOS / "deploy.ini"
    plain = short_copy(deploy, tmp_path / "plain.ini", 20)
    calm = short_copy(deploy, tmp_path / "calm.ini", 20, extra="\n[waves]\nhs_m = 0\ntp_s = 8.8\nseed = 9\n")
    assert run(plain, tmp_path / "a").returncode == 0
    assert run(calm, tmp_path / "b").returncode == 0
    assert sha256(tmp_path / "a" / "timeseries.csv") == sha256(tmp_path / "b" / "timeseries.csv")
    ts = read_timeseries(tmp_path / "a" / "timeseries.csv")
    for c in ("ship_y_m", "cross_track_m", "tow_y_m", "tow_z_m", "wave_elevation_m"):
        assert np.all(ts[c] == 0.0), c
    assert planar_sha256(tmp_path / "a" / "timeseries.csv") == planar_sha256(tmp_path / "b" / "timeseries.csv")


@pytest.mark.parametrize("line,key,reason", [
    ("hs_m = -1", "hs_m", "out of range"),
    ("tp_s = 0.5", "tp_s", "out of range"),
    ("gamma = 9", "gamma", "out of range"),
    ("seed = 1.5", "seed", "not an integer"),
    ("components = 0", "components", "out of range"),
    ("swell = 1", "swell", "unknown key"),
    ("hs_m = 10\ntp_s = 5", "hs_m", "steepness"),
])
def test_waves_keys_validated(tmp_path, line, key, reason):
    sc = short_copy(SCENARIOS / "deploy.ini", tmp_path / "bad.ini", 10, extra=f"\n[waves]\n{line}\n")
    r = run(sc, tmp_path / "out")
    assert r.returncode != 0
    assert re.search(r"bad\.ini:\d+: \[waves\] %s: .*%s" % (key, reason), r.stderr), r.stderr



def test_a_diverging_step_is_named_not_reported_as_physics(tmp_path):
    """Sea state 4 on the inextensible cable at 0.1 s loses the snap loads at
    77.2 s: its tip constraint error jumps to 4.6 cm where a sound run stays
    within millimetres (it ran away from there before the step relinearized
    its geometric stiffness; the scenario's cable is now elastic). With the
    divergence threshold at 4 cm the run must stop there, say the integration
    diverged and what to change, and keep every row up to it."""
    text = SEASTATE.read_text()
    text, k = re.subn(r"(?m)^ea_n = \S+", "ea_n = inf", text)
    assert k == 1
    text, k = re.subn(r"(?m)^\[run\]$", "[run]\ndiverged_constraint_m = 0.04", text)
    assert k == 1
    inext = tmp_path / "seastate4_inextensible.ini"
    inext.write_text(text)
    sc = short_copy(inext, tmp_path / "seastate4_coarse.ini", 90)
    out = tmp_path / "coarse"
    r = run(sc, out, "--dt", "0.1")
    assert r.returncode == 1, r.stderr
    assert "the integration diverged at t = 77.2 s" in r.stderr, r.stderr
    assert "try a smaller [run] dt_s / --dt" in r.stderr, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "failed"
    ts = read_timeseries(out / "timeseries.csv")
    # the rows end at the last sound tick, and every row is whole
    assert ts["t_s"][-1] == pytest.approx(77.1)
    assert ts["constraint_error_m"].max() < 1.0
