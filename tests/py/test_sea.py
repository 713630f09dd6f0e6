"""The tension mode at sea (issue 22, README "At sea"): the mode on the fast
winch against the paper's law and the floor (the ideal winch) in sea state 4
on the elastic tether, regular waves, a saturated drive, a failed sheave
sensor, the run over LCM, and the wrong design (copying the sheave's motion).

Shortened against `make run-sea`'s 600 s (tools/run/run_sea.py): 300 s, the
statistics from t = 60 s (the waves ramp in over 30 s): 240 s, about 27 waves
at the peak period; the 600 s numbers are README "At sea"'s table, which these
bounds keep with the margins stated per test."""
import re
import subprocess
import sys

import numpy as np
import pytest

from conftest import CABLESIM, ROOT, SCENARIOS, need_programs, sha256

sys.path.insert(0, str(ROOT / "tools" / "run"))
import run_sea  # noqa: E402

AHC = SCENARIOS / "seastate4_ahc.ini"
GOAL_N, GOAL_M = 311.38, 487.68
T0_S = 60.0
DRIVE_SAT, FALLBACK, SHEAVE_INVALID, TENSION_MODE = 1 << 6, 1 << 4, 1 << 0, 1 << 5


def sub(text, pattern, repl):
    out, k = re.subn(pattern, repl, text, flags=re.M)
    assert k == 1, pattern
    return out


def run(scenario, out, *args, timeout=300):
    need_programs()
    r = subprocess.run([str(CABLESIM), "run", str(scenario), "--out", str(out), "--quiet", "--force",
                        *map(str, args)], capture_output=True, text=True, timeout=timeout)
    assert r.returncode == 0, r.stderr
    cols = ("t_s", "tension_n", "tow_tension_n", "payout_rate_mps", "payout_rate_cmd_mps", "tow_z_m")
    return run_sea.read_csv(out / "timeseries.csv", cols, [])


def variant(tmp_path, name, base=AHC, subs=(), extra=""):
    text = base.read_text()
    for p, r in subs:
        text = sub(text, p, r)
    path = tmp_path / f"{name}.ini"
    path.write_text(text + extra)
    return path


@pytest.fixture(scope="module")
def rows(tmp_path_factory):
    """make run-sea's four rows, 300 s each."""
    need_programs()
    out = tmp_path_factory.mktemp("sea")
    dirs = run_sea.run_all(out, CABLESIM, 300)
    texts = run_sea.scenario_texts(300)
    return {n: run_sea.row_stats(n, dirs[n], texts[n]) for n, _ in run_sea.ROWS}


def test_sea_state_4_targets(rows):
    """Issue 22's targets for the mode on the fast winch (600 s in README "At
    sea": vehicle std 1.94 N against 106.0 N and the floor's 1.96 N, sheave
    std 4.27 N against 109.5 N): vehicle std <= 15 % of the paper law's on the
    paper winch and <= 2x the floor's; sheave std <= 15 % of the paper law's;
    the sheave's tension above half its mean at every tick (nothing slack);
    the vehicle's peak <= 1.2x the goal; the scope within 2 % of its goal."""
    pp, mode, floor = rows["paper/paper"], rows["mode/fast"], rows["floor"]
    print({n: (r["vehicle"]["std"], r["sheave"]["std"]) for n, r in rows.items()})
    assert pp["vehicle"]["std"] > 50.0  # the sea is there
    assert mode["vehicle"]["std"] <= 0.15 * pp["vehicle"]["std"]
    assert mode["vehicle"]["std"] <= 2.0 * floor["vehicle"]["std"]
    assert mode["sheave"]["std"] <= 0.15 * pp["sheave"]["std"]
    assert mode["sheave_min_n"] > 0.5 * mode["sheave"]["mean"]
    assert mode["slack_vehicle"] == mode["slack_ship"] == 0
    assert mode["vehicle"]["max"] <= 1.2 * GOAL_N
    assert mode["scope_error_max_pct"] <= 2.0
    assert mode["verdict"] in ("settled", "too_short")  # 300 s is shorter than the verdict's window


def test_floor_holds_the_sheave(rows):
    """The ideal winch is the floor: its sheave tension's std is below 1 % of
    its mean (0.80 N of 281.9 N measured; the boundary condition T = T_set up
    to the drum's M L''), below the fast drive's, and no row beats its
    vehicle std by more than 5 % (what remains is the cable's own)."""
    floor = rows["floor"]
    assert floor["sheave"]["std"] < 0.01 * floor["sheave"]["mean"]
    assert floor["sheave"]["std"] < rows["mode/fast"]["sheave"]["std"]
    for r in rows.values():
        assert r["vehicle"]["std"] >= 0.95 * floor["vehicle"]["std"], r["name"]


def test_drive_loop_refused_at_the_control_step(tmp_path):
    """The fast drive's loop is sampled at the step: at 0.1 s k (EA/L) dt =
    6.15, and the run is refused before stepping with the bound named (it
    faulted within 52 s when it ran)."""
    need_programs()
    r = subprocess.run([str(CABLESIM), "run", str(AHC), "--out", str(tmp_path / "o"), "--dt", "0.1"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode != 0
    assert "k (EA/L) dt" in r.stderr and "6.15" in r.stderr, r.stderr


def amplitude_at(t, x, w):
    a = np.c_[np.cos(w * t), np.sin(w * t), np.ones_like(t)]
    c, *_ = np.linalg.lstsq(a, x, rcond=None)
    return float(np.hypot(c[0], c[1]))


def test_regular_waves(tmp_path):
    """Regular head waves, H 2 m, T 8 s: the sheave tension's amplitude at
    the encounter frequency (the tow point's heave's, fitted by least
    squares over 60..200 s) falls at least 90 % against the paper's law on
    the paper's winch (measured 245.4 -> 10.6 N, 95.7 %)."""
    subs = ((r"^hs_m = 1\.9\b.*$", "hs_m = 2.0\nregular = 1"), (r"^tp_s = 8\.8$", "tp_s = 8"),
            (r"^duration_s = 600$", "duration_s = 200"))
    amps = {}
    for name, base in (("paper", SCENARIOS / "seastate4.ini"), ("mode", AHC)):
        ts = run(variant(tmp_path, name, base, subs), tmp_path / name)
        m = ts["t_s"] >= T0_S - 1e-9
        t, z = ts["t_s"][m], ts["tow_z_m"][m]
        f = np.fft.rfftfreq(len(t), 0.1)
        w = 2 * np.pi * f[np.argmax(np.abs(np.fft.rfft(z - z.mean())))]
        assert 0.8 < w < 1.0  # 2 pi / 8 s + k V: 0.90 rad/s
        amps[name] = amplitude_at(t, ts["tow_tension_n"][m], w)
    print(amps)
    assert amps["paper"] > 100.0
    assert amps["mode"] <= 0.10 * amps["paper"]


def test_saturation(tmp_path):
    """Hs 4 m on a drive of 1.2 m/s (the firmware told the same 1.2 m/s)
    where the sea asks up to 1.6 m/s: the rate limit clips the drive's
    command; the status reports it (DRIVE_SAT) at exactly the ticks where
    the drive's limit min(1.2 m/s, 3 kW / T) clips its rate command
    k (T_sheave - T_set), T_set the set-point in force (the previous tick's):
    31 of 3001 ticks measured, none amiss, where the measured rate, through the
    drive's lag, never quite reaches the limit; neither loop winds up: after
    each stretch at the limit ends, the sheave's tension is back within 3
    standard deviations of its set-point's error (of the ticks away from the
    limit) within one peak period (8.8 s), and the set-point's mean over the
    run stays within 2 % of the unsaturated sheave tension (no integrator run
    away); the mode never falls back."""
    subs = ((r"^hs_m = 1\.9\b.*$", "hs_m = 4.0"), (r"^duration_s = 600$", "duration_s = 300"),
            (r"^model = fast\b.*$", "model = fast\nfast_max_rate_mps = 1.2"),
            (r"^rate_max_mps = 2$", "rate_max_mps = 1.2"))
    ts = run(variant(tmp_path, "hs4", AHC, subs), tmp_path / "hs4")
    t, rate, se = ts["t_s"], np.abs(ts["payout_rate_mps"]), ts["status_ext"].astype(int)
    tow, cmd = ts["tow_tension_n"], ts["sheave_tension_cmd_n"]
    err = tow - cmd
    m = t >= T0_S - 1e-9
    want = 0.03 * (tow[1:] - cmd[:-1])  # the drive's command at each tick but the first
    lim = np.minimum(1.2, 3000.0 / np.abs(tow[1:]))
    # in tension mode at the tick before (in rate mode no set-point is in force)
    at = np.r_[False, (np.abs(want) > lim) & (ts["drive_tension_mode"][:-1] == 1)]
    # within the sheave sample's 0.05 N rounding (k x 0.05 N = 1.5 mm/s) of the limit either answer is right
    sure = np.r_[False, np.abs(np.abs(want) - lim) > 0.03 * 0.05 + 1e-6]
    sat = (se & DRIVE_SAT) != 0
    assert at[m].sum() >= 5, "the rate limit was not reached"
    assert rate.max() > 0.99 * 1.2 and rate.max() <= 1.2 + 1e-9
    amiss = np.flatnonzero(sure & (sat != at))
    assert amiss.size == 0, f"DRIVE_SAT where no limit clips, or missing where one does: t = {t[amiss]}"
    assert not np.any(se[m] & FALLBACK)
    assert np.all(se[m] & TENSION_MODE)
    free = m & ~at
    band = 3.0 * err[free].std()
    ends = np.flatnonzero(at[:-1] & ~at[1:]) + 1
    print(f"{at.sum()} ticks at the limit in {len(ends)} stretches, DRIVE_SAT at {sat.sum()}, error std off the "
          f"limit {err[free].std():.2f} N, sheave std {tow[m].std():.2f} N")
    for k in ends:
        w = (t >= t[k]) & (t <= t[k] + 8.8)
        assert np.any(np.abs(err[w]) <= band), f"no recovery within a period after t = {t[k]:.1f} s"
    assert abs(cmd[m].mean() - tow[m].mean()) < 0.02 * 281.9


def test_sheave_sensor_fault(tmp_path):
    """The sheave's load cell fails at t = 150 s: from the next tick on the
    mode falls back (FALLBACK and SHEAVE_INVALID set, the drive in rate mode)
    and the payout command never steps by more than the firmware's
    acceleration limit (accel_max_mps2, 0.5 m/s^2 by default, below the fast
    winch's 2 m/s^2) x 0.1 s: its first rate command starts at the drive's
    measured rate. The run still holds the tension and scope (settled or
    not, no fault verdict beyond the sensor's)."""
    sc = variant(tmp_path, "fault", AHC, ((r"^duration_s = 600$", "duration_s = 200"),),
                 "at = 150 sheave_sensor=fail\n")
    ts = run(sc, tmp_path / "fault")
    t, se, mode = ts["t_s"], ts["status_ext"].astype(int), ts["drive_tension_mode"]
    before, after = t < 150.0 - 1e-9, t >= 150.0 - 1e-9
    assert np.all(mode[before & (t > 1.0)] == 1)
    assert np.all(se[after] & FALLBACK) and np.all(se[after] & SHEAVE_INVALID)
    assert np.all(mode[after] == 0)
    k = int(np.argmax(after))
    cmd, rate = ts["payout_rate_cmd_mps"], ts["payout_rate_mps"]
    step_max = 0.5 * 0.1 + 2e-6  # the limit, and the command's 1 um/s quantum at each end
    assert abs(cmd[k] - rate[k]) <= step_max
    assert np.max(np.abs(np.diff(cmd[k:]))) <= step_max
    assert ts["tension_n"][after].max() < 2.0 * GOAL_N


def test_sea_case_over_lcm_is_byte_identical(tmp_path, procs, lcm_url):
    """The sea case with the mode (80 s of seastate4_ahc.ini: the waves
    ramped in, the drive in tension mode, the set-point moving) in process
    and over LCM with cablemgr-node: byte-identical timeseries.csv (with the
    drive's columns) and shapes.csv."""
    sc = variant(tmp_path, "short", AHC, ((r"^duration_s = 600$", "duration_s = 80"),))
    run(sc, tmp_path / "inproc")
    node = procs.node(lcm_url, sc)
    out = tmp_path / "lcm"
    sim = procs.sim(sc, out, "--transport", "lcm", "--lcm-url", lcm_url)
    assert sim.wait(timeout=300) == 0, sim.log.read_text()
    assert "status_ext" in (out / "timeseries.csv").read_text().splitlines()[0]
    assert sha256(out / "timeseries.csv") == sha256(tmp_path / "inproc" / "timeseries.csv")
    assert sha256(out / "shapes.csv") == sha256(tmp_path / "inproc" / "shapes.csv")
    node.terminate()
    assert node.wait(timeout=5) == 0


def copy_runs(tmp_path):
    """The paper's law in rate mode on the ideal winch (its command paid out
    exactly, no lag, no limit), 300 s of sea state 4 at 20 ms (at 10 ms the
    same within 5 %: 18.40, 2.66, 45.52 N): without the
    copy, with the along-cable copy -v_sheave . u (u 16.5 deg below the
    horizontal toward the vehicle: the steady tow's departure angle, the run's
    summary) and with the vertical-lift copy (u straight down: the heave
    alone). Vehicle tension std, max and the sheave's std from 60 s."""
    subs = [(r"^model = fast\b.*$", "model = ideal"), (r"^tension_mode = 1\b.*$", "tension_mode = 0"),
            (r"^duration_s = 600$", "duration_s = 300")]
    res = {}
    for name, extra in (("law", ""), ("along", "\nideal_copy_motion = 1\nideal_copy_angle_deg = 16.5"),
                        ("heave", "\nideal_copy_motion = 1\nideal_copy_angle_deg = 90")):
        s = list(subs)
        s[0] = (s[0][0], "model = ideal" + extra)
        ts = run(variant(tmp_path, name, AHC, s), tmp_path / name)
        m = ts["t_s"] >= T0_S - 1e-9
        res[name] = (ts["tension_n"][m].std(), ts["tension_n"][m].max(), ts["tow_tension_n"][m].std())
    print(res)
    return res


@pytest.fixture(scope="module")
def copies(tmp_path_factory):
    return copy_runs(tmp_path_factory.mktemp("copy"))


def test_copying_the_heave_raises_the_tension_std(copies):
    """The wrong design that fails here: the vertical lift's heave
    compensation, paying out the sheave's heave (u straight down), on the
    paper's law and the ideal winch raises the vehicle's tension std (asserted
    by more than 1.5x; measured 2026-12-25 18.42 -> 45.57 N, 2.5x) and its
    peak (382.9 -> 454.1 N): the cable leaves the sheave 16.5 deg below the
    horizontal, and most of the heave lies across it."""
    assert copies["heave"][0] > 1.5 * copies["law"][0]
    assert copies["heave"][1] > copies["law"][1]


def test_copying_the_along_cable_motion_what_it_does(copies):
    """The along-cable copy, asserted as measured (vehicle std 18.42 ->
    2.78 N; the next test is issue 22's expectation, which it contradicts):
    on the ideal winch it removes most of the law's swing; the tension mode
    on the fast winch does as well without knowing the cable's angle (1.94 N,
    README "At sea")."""
    assert copies["along"][0] < 0.5 * copies["law"][0]


@pytest.mark.xfail(strict=True, reason="issue 22's lumped-mass replay found the along-cable copy 2.8x worse "
                   "with the vehicle's motion and the payout prescribed from a run without the copy; an "
                   "independent replay (tools/studies/lumped_replay.py, tests/py/test_lumped_replay.py) finds "
                   "it worse only so and better with those loops closed, as this simulator does (vehicle "
                   "tension std 18.42 -> 2.78 N, paper's law on the ideal winch, sea state 4, 300 s): not met")
def test_copying_the_sheave_motion_raises_the_tension_std(copies):
    """The target (issue 22, item 6): paying out the sheave's along-cable
    motion raises the vehicle's tension std on this geometry. Compared: the
    paper's law on the ideal winch without and with the copy."""
    assert copies["along"][0] > copies["law"][0]
