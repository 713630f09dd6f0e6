"""The independent lumped-mass replay (tools/studies/lumped_replay.py, README "At sea", "Why a
replay finds the along-cable copy worse"): its physics checks, and the answer to why issue 22's replay and
this simulator disagree about copying the sheave's along-cable motion.

Shortened against the study's 180 s windows: the paper's law on the ideal winch (the runs of
tests/py/test_sea.py's copies), 150 s of sea state 4, replayed over its last 30 s (the first 10 s
the copy's ramp, the statistics over 130..150 s, about 2.5 waves at the peak period); the effects
asserted are a factor 10 and more in the study, the margins stated per test."""
import pytest

from conftest import CABLESIM, need_programs

import lumped_replay as lr

T0, T1 = 120.0, 150.0
STATS_FROM = T0 + 10.0


def test_axial_wave_speed():
    """A taut 100 m tether between fixed ends (no weight, drag or damper) started in its first
    axial mode oscillates with the period 2 L / c, c = sqrt(EA / mu) = 7824 m/s (measured 0.010 %
    off; asserted within 0.2 %, and within 0.1 % of the 50-segment chain's own pi l / (c sin(pi /
    2N)), which is 0.016 % from the continuum)."""
    r = lr.check_axial_wave()
    assert abs(r["period_s"] / r["continuum_s"] - 1.0) < 2e-3, r
    assert abs(r["period_s"] / r["discrete_s"] - 1.0) < 1e-3, r


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    need_programs()
    out = tmp_path_factory.mktemp("lumped")
    return out, {name: lr.run_cablesim(CABLESIM, name, T1, out / "runs") for name in ("law", "law_along")}


def test_steady_tow_against_the_coupled_simulator(runs):
    """The calm steady tow (seastate4.ini with no sea, the coupled run's ends replayed for 20 s
    from its steady start): the lumped tether's tension at both ends is the coupled simulator's
    (cs_steady_solve's start, 311.38 N at the vehicle and 282.0 N at the sheave) within 0.5 %
    (measured -0.15 % and +0.04 %): a different discretization, drag per node, the same physics."""
    out, _ = runs
    r = lr.check_steady(CABLESIM, out / "checks", duration_s=20.0)
    assert abs(r["lumped_vehicle_n"] / r["coupled_vehicle_n"] - 1.0) < 5e-3, r
    assert abs(r["lumped_sheave_n"] / r["coupled_sheave_n"] - 1.0) < 5e-3, r


def std_of(run_dir, tip, payout, cases=("none", "along")):
    """The replay's vehicle tension std per case over STATS_FROM..T1, and lr.replay_stats's
    whole answer (with "none"'s correlation with the coupled run)."""
    r = lr.replay_stats(run_dir, T0, T1, STATS_FROM, cases, 0.01, tip, payout, lr.Law())
    return {c: r[c]["vehicle"]["std"] for c in cases}, r


@pytest.fixture(scope="module")
def frozen(runs):
    """Issue 22's replay: both ends and the payout recorded from the run without the copy."""
    return std_of(runs[1]["law"], "prescribed", "recorded")


def test_the_replay_reproduces_the_coupled_run(runs, frozen):
    """Without a copy, the replay with both ends prescribed and the recorded payout follows the
    coupled run's vehicle tension (correlation above 0.95, measured 0.98 over 180 s): the model
    is the same physics, so what follows is the loops, not the model."""
    _, r = frozen
    assert r["none"]["corr_coupled"] > 0.95


def test_the_copy_hurts_only_with_the_loops_frozen(runs, frozen):
    """Issue 22's replay prescribes the vehicle's motion and the payout from a run without the
    copy. Done so here, the along-cable copy raises the vehicle's tension std (asserted by more
    than 2x; 13.8 -> 228.5 N over 130..300 s in the study, 9.0 -> 154.8 N here): the recorded
    payout is the law's answer to the waves and already pays out the along-cable heave (0.88 of
    its rate), so the copy pays it twice. With the loops closed (the vehicle free on its own
    speed and depth loops, the law paying out on the replay's own tension) the same model finds
    what the coupled simulator finds: the copy lowers the std (asserted below 0.5x; 9.3 -> 1.0 N
    here, the coupled simulator 1.16 N)."""
    closed, _ = std_of(runs[1]["law"], "loops", "law")
    ts, _, _ = lr.read_run(runs[1]["law_along"])
    coupled_along = lr.window_stats(ts["t_s"], ts["tension_n"], STATS_FROM, T1)["std"]
    print({"frozen": frozen[0], "closed": closed, "coupled_along": coupled_along})
    assert frozen[0]["along"] > 2.0 * frozen[0]["none"]
    assert closed["along"] < 0.5 * closed["none"]
    assert coupled_along < 0.5 * closed["none"]
