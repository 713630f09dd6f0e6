"""The sea case with the tension mode (sim/scenarios/seastate4_ahc.ini) over
SocketCAN: issue 22's identity of the same sea in process, over LCM
(tests/py/test_sea.py), over SocketCAN (here) and in PIL on the M0+
(tests/pil/test_pil.py)."""

import csv
import os
import re
import subprocess

from conftest import CABLESIM, ROOT, sha, start_node, stop_node

AHC = os.path.join(ROOT, "sim", "scenarios", "seastate4_ahc.ini")
# 15 s of the 600: 151 ticks (0..15 s), the drive in tension mode from the first one
# and the waves ramping in (ramp_s = 30), so the sheave's tension, the
# set-point and the payout rate already move with them; all n = 50 rods (the
# drive's loop is the scenario's). The 60 s run took 68.8 s in the guest; these
# 15 s take 10-19 s there (12.3 s in the whole suite at load 4.5, 2026-12-25).
DURATION = "15"
TENSION_MODE = 1 << 5  # status_ext (cm_status.h)
ZERO_REJECTS = "dlc 0, crc 0, counter 0, range 0, stale 0, unknown 0"


def scenario(tmp_path):
    """The scenario with a cable shape every 5 s (its 30 s would leave the
    15 s run only the initial shape in shapes.csv)."""
    with open(AHC) as f:
        text = f.read()
    text, n = re.subn(r"(?m)^snapshot_interval_s = 30$", "snapshot_interval_s = 5", text)
    assert n == 1
    path = tmp_path / "seastate4_ahc.ini"
    path.write_text(text)
    return path


def columns(path):
    """path's CSV as a dict of float columns (no numpy: its import over the
    guest's 9p costs seconds)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def ptp(xs):
    return max(xs) - min(xs)


def run(sc, out, *args):
    return subprocess.run([CABLESIM, "run", str(sc), "--out", str(out), "--quiet", "--duration", DURATION, *args],
                          capture_output=True, text=True, timeout=400)


def test_sea_case_over_can_is_byte_identical_to_inproc(canif, tmp_path):
    """In process and over vcan0 to cablemgr-node holding the scenario's
    [controller] (the mode, the drive's gain and limits): byte-identical
    timeseries.csv (with the sheave's tension, its set-point, the drive's
    state and status_ext) and shapes.csv, no frame rejected on either side.
    Not vacuous: the mode is on at every tick and the waves move the
    sheave's tension and the payout rate."""
    sc = scenario(tmp_path)
    ref = tmp_path / "inproc"
    r = run(sc, ref)
    assert r.returncode == 0, r.stderr
    node = start_node(canif, "--scenario", str(sc))
    try:
        out = tmp_path / "can"
        r = run(sc, out, "--transport", "can", "--can-if", canif)
        assert r.returncode == 0, r.stderr
    finally:
        log = stop_node(node)
    assert sha(out / "timeseries.csv") == sha(ref / "timeseries.csv")
    assert sha(out / "shapes.csv") == sha(ref / "shapes.csv")
    assert "151 ticks received, rejected frames: " + ZERO_REJECTS in log, log
    assert re.search(r"151 ticks, .* 0 rejected \(.*\), 0 error frames, .*; controller rejected: "
                     r"dlc 0 crc 0 counter 0 range 0 stale 0 unknown 0", r.stderr), r.stderr

    ts = columns(ref / "timeseries.csv")
    assert len(ts["t_s"]) == 151
    assert all(m == 1 for m in ts["drive_tension_mode"])
    assert all(int(se) & TENSION_MODE for se in ts["status_ext"])
    late = [k for k, t in enumerate(ts["t_s"]) if t >= 5.0]

    def late_ptp(name):
        return ptp([ts[name][k] for k in late])

    assert late_ptp("tow_z_m") > 0.3  # the sheave heaves (0.74 m measured)
    assert late_ptp("tow_tension_n") > 3.0  # its tension moves (279.0..285.0 N measured)
    assert ptp(ts["sheave_tension_cmd_n"]) > 0.3  # the set-point moves (281.7..282.4 N)
    assert late_ptp("payout_rate_mps") > 0.1  # the drive follows (0.19 m/s)
    assert sorted(set(columns(ref / "shapes.csv")["t_s"])) == [0.0, 5.0, 10.0, 15.0]
