"""Processor in the loop: the M0+ PIL image on QEMU microbit, against
cablesim --transport pil and against a ship side written from the DBC."""
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import (CABLESIM, DIAG_ID, PIL_IMAGE, ROOT, SCENARIOS, BUILD, Image, need_built, operator, sensor,
                      slcan, status_bit)
import cmcan

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "common"))
from short_scenarios import short_3d  # noqa: E402


def command(ans):
    """The command of an answer without the image's instance id (random per
    image run, so two images differ there and only there)."""
    return {k: v for k, v in ans[0].items() if k != "instance_id"}


def run_sim(out, *extra, timeout=120):
    return subprocess.run([str(CABLESIM), "run", str(SCENARIOS / "deploy.ini"), "--out", str(out), "--quiet",
                           *extra], capture_output=True, text=True, timeout=timeout)


def test_short_deployment_over_pil_is_byte_identical_to_in_process(tmp_path):
    need_built()
    args = ("--n", "10", "--duration", "30")
    a = run_sim(tmp_path / "inproc", *args)
    b = run_sim(tmp_path / "pil", *args, "--transport", "pil")
    assert a.returncode == 0, a.stderr
    assert b.returncode == 0, b.stderr
    csv_a = (tmp_path / "inproc" / "timeseries.csv").read_bytes()
    csv_b = (tmp_path / "pil" / "timeseries.csv").read_bytes()
    assert len(csv_a.splitlines()) == 302  # header + ticks 0..300
    assert csv_a == csv_b
    rep = json.loads((tmp_path / "pil" / "pil.json").read_text())
    # every tick stepped once on the target and timed there; nothing rejected
    assert rep["ticks"] == 301 and rep["steps_timed"] == 301
    assert rep["retransmissions"] == 0 and rep["rejected"] == 0 and rep["bad_lines"] == 0
    assert 0 < rep["step_insns_mean"] <= rep["step_insns_max"]
    assert "PIL:" in (tmp_path / "pil" / "summary.txt").read_text()


@pytest.mark.parametrize("name", ["turn90", "seastate4"])
def test_3d_runs_over_pil_are_byte_identical_to_in_process(tmp_path, name):
    """A turn (headings, lateral offsets in the sensor frames) and a seeded sea
    (the tension the waves make) through the M0+ image, as in process."""
    need_built()
    scen = short_3d(name, tmp_path)
    args = ("--n", "10", "--duration", "10", "--quiet")
    runs = {}
    for kind, extra in (("inproc", ()), ("pil", ("--transport", "pil"))):
        r = subprocess.run([str(CABLESIM), "run", str(scen), "--out", str(tmp_path / kind), *args, *extra],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        runs[kind] = (tmp_path / kind / "timeseries.csv").read_bytes()
    assert len(runs["inproc"].splitlines()) == 102  # header + ticks 0..100
    assert runs["inproc"] == runs["pil"]


# The sea case: the sea, the fast winch, the tension mode on; the -sea PIL
# images hold its [controller] values (cmpil/cm_pil_sea.h).
SEA = SCENARIOS / "seastate4_ahc.ini"


def test_sea_case_parameters_are_the_sea_images(tmp_path):
    """seastate4_ahc.ini's parameters are those of the -sea images: the link
    gets past its parameter check to the image (missing here), where it
    would refuse the scenario naming the field that differs."""
    need_built()
    line, _ = one_error(tmp_path, "--image", str(tmp_path / "nope.elf"), scenario=SEA)
    assert "nope.elf: No such file or directory" in line


def test_sea_case_over_pil_is_byte_identical_and_within_its_budget(tmp_path):
    """The sea case itself (seastate4_ahc.ini, 60 s: the waves ramped in, the
    drive in tension mode, the set-point moving) on the M0+ in the loop
    (pil-microbit-sea, chosen for its parameters; the image's NodeParams
    digest is checked against the scenario's as for the defaults),
    byte-identical to in process in timeseries.csv and shapes.csv, the mode
    in AUTO throughout, and cm_step at most 2 % of the 100 ms period at
    16 MHz (32 000 instructions, one cycle each) at its worst."""
    need_built()
    if not (BUILD / "arm" / "pil-microbit-sea" / "cablemgr.elf").exists():
        pytest.skip("make arm-pil builds the tension-mode PIL image")
    args = ("--duration", "60", "--quiet")
    runs = {}
    for kind, extra in (("inproc", ()), ("pil", ("--transport", "pil"))):
        r = subprocess.run([str(CABLESIM), "run", str(SEA), "--out", str(tmp_path / kind), *args, *extra],
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        runs[kind] = (tmp_path / kind / "timeseries.csv").read_bytes()
    assert len(runs["inproc"].splitlines()) == 602  # header + ticks 0..600 (the 100 ms period)
    assert runs["inproc"] == runs["pil"]
    shapes = (tmp_path / "inproc" / "shapes.csv").read_bytes()
    assert shapes and shapes == (tmp_path / "pil" / "shapes.csv").read_bytes()
    assert "pil-microbit-sea" in (tmp_path / "pil" / "summary.txt").read_text()
    rows = runs["pil"].decode().splitlines()
    head = rows[0].split(",")
    mode, status = head.index("mode"), head.index("status")
    hold = status_bit("SAFE_HOLD")
    assert all(r.split(",")[mode] == "1" and not int(float(r.split(",")[status])) & hold for r in rows[1:])
    # the drive in tension mode from the first second on (the first sheave samples)
    t_s, drive = head.index("t_s"), head.index("drive_tension_mode")
    assert all(r.split(",")[drive] == "1" for r in rows[1:] if float(r.split(",")[t_s]) > 1.0)
    rep = json.loads((tmp_path / "pil" / "pil.json").read_text())
    print("tension mode on the M0+ (PIL):", rep["step_insns_mean"], rep["step_insns_max"])
    assert rep["steps_timed"] == rep["ticks"] == 601  # one controller period each 100 ms
    assert 0 < rep["step_insns_mean"] <= rep["step_insns_max"] <= 32000


def test_another_parameter_beside_the_sea_images_is_refused(tmp_path):
    need_built()
    sc = tmp_path / "seastate4_ahc_jump.ini"
    text = SEA.read_text()
    assert "\nscope_jump_max_m = 0.3\n" in text
    sc.write_text(text.replace("\nscope_jump_max_m = 0.3\n", "\nscope_jump_max_m = 0.25\n"))
    line, _ = one_error(tmp_path, scenario=sc)
    assert "default controller parameters" in line and "scope_jump_max_mm" in line


def test_m4f_image_on_mps2_an386_is_byte_identical_too(tmp_path):
    need_built()
    if not (BUILD / "arm" / "pil-an386" / "cablemgr.elf").exists():
        pytest.skip("make arm-pil builds the mps2-an386 PIL image")
    args = ("--n", "10", "--duration", "10")
    a = run_sim(tmp_path / "inproc", *args)
    b = run_sim(tmp_path / "m4f", *args, "--transport", "pil", "--machine", "mps2-an386")
    assert a.returncode == 0 and b.returncode == 0, b.stderr
    assert (tmp_path / "inproc" / "timeseries.csv").read_bytes() == (tmp_path / "m4f" / "timeseries.csv").read_bytes()
    rep = json.loads((tmp_path / "m4f" / "pil.json").read_text())
    assert rep["machine"] == "mps2-an386" and rep["steps_timed"] == rep["ticks"] == 101


def test_qemu_killed_mid_run_stops_the_simulator_naming_the_tick(tmp_path):
    need_built()
    out = tmp_path / "run"
    p = subprocess.Popen([str(CABLESIM), "run", str(SCENARIOS / "deploy.ini"), "--out", str(out), "--quiet",
                          "--n", "10", "--duration", "600", "--transport", "pil"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    csv = out / "timeseries.csv"
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and (not csv.exists() or len(csv.read_bytes().splitlines()) < 50):
        time.sleep(0.05)
    kids = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout.split()
    assert len(kids) == 1, "expected QEMU as cablesim's one child"
    os.kill(int(kids[0]), signal.SIGKILL)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 1, err
    m = re.search(r"seq (\d+): the PIL image's UART closed [a-z ]+: QEMU killed by signal 9",
                  err)
    assert m, err
    rows = len(csv.read_bytes().splitlines()) - 1
    assert int(m.group(1)) == rows  # ticks 0..rows-1 logged, the named one never answered


def test_sigterm_stops_cablesim_and_its_qemu(tmp_path):
    need_built()
    out = tmp_path / "run"
    p = subprocess.Popen([str(CABLESIM), "run", str(SCENARIOS / "deploy.ini"), "--out", str(out), "--quiet",
                          "--n", "10", "--duration", "600", "--transport", "pil"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    csv = out / "timeseries.csv"
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and (not csv.exists() or len(csv.read_bytes().splitlines()) < 20):
        time.sleep(0.05)
    kids = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout.split()
    assert len(kids) == 1
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 143, err
    assert "PIL:" in err  # the report of the ticks run
    # QEMU was stopped and reaped: no such process any more
    assert not os.path.exists(f"/proc/{kids[0]}")


def test_garbage_on_the_line_is_counted_and_never_acted_on():
    need_built()
    junk_lines = [b"hello", b"t1108" + b"zz" * 8, b"x" * 80, b"t9998" + b"00" * 8, b"t110", b"T00000110800"]
    clean, dirty = Image(), Image()
    try:
        for seq in range(3):
            clean.send_tick(sensor(seq, 31138 + 500 * seq), operator())
            dirty.send_raw(b"\r".join(junk_lines) + b"\r")
            # frames the codec must reject: a bad CRC (another tension), a wrong DLC
            fid, data = cmcan.encode("SensorTension", {"TensionCn": 900000, "TensionValid": 1, "TensionFresh": 1},
                                     0, seq=seq)
            bad = bytearray(data)
            bad[0] ^= 0x01
            dirty.send_raw(slcan(fid, bad) + slcan(fid, data[:7]))
            dirty.send_tick(sensor(seq, 31138 + 500 * seq), operator())
            a, b = clean.read_answer(), dirty.read_answer()
            assert a is not None and b is not None
            assert command(a) == command(b)  # the same command, bit for bit
        cmd, hb, diag = b
        assert hb["crc"] == 3 and hb["dlc"] == 3 and hb["counter"] == 0 and hb["unknown"] == 0
        assert diag["line_rejects"] == 3 * len(junk_lines)
        assert dirty.bels == 3 * len(junk_lines) and clean.bels == 0
        # a tick whose data frame is corrupted is not a tick: no answer, counted stale
        frames = cmcan.sim_tick_frames(dirty.tx, sensor(3), operator())
        fid, data = frames[0]
        dirty.send_raw(slcan(fid, bytes([data[0] ^ 0xFF]) + data[1:]) + b"".join(slcan(f, d) for f, d in frames[1:]))
        assert dirty.read_answer(timeout=0.5) is None
        dirty.tx.counter["SensorTension"] -= 1  # that frame never arrived: its counter continues
        dirty.send_tick(sensor(3), operator())
        clean.send_tick(sensor(3), operator())
        b, a = dirty.read_answer(), clean.read_answer()
        assert command(a) == command(b) and b[1]["stale"] == 1 and b[1]["crc"] == 4
    finally:
        clean.close()
        dirty.close()


def test_frames_stop_the_watchdog_holds_the_winch_and_says_so():
    need_built()
    safe, stale = status_bit("SAFE_HOLD"), status_bit("TENSION_STALE")
    steady = Image()
    try:  # the reference: the same ticks without a pause
        want = []
        for seq in range(13):  # tension above goal: AUTO pays out
            steady.send_tick(sensor(seq, 40000), operator())
            want.append(command(steady.read_answer()))
    finally:
        steady.close()
    paused = Image()
    try:
        for seq in range(10):
            paused.send_tick(sensor(seq, 40000), operator())
            a = paused.read_answer()
            assert command(a) == want[seq] and a[0]["watchdog"] == 0
        assert a[0]["payout_rate_cmd_umps"] > 0
        # silence: after 1 s the image steps on its own clock, every 100 ms;
        # QEMU's clock lags the wall clock on a busy machine, so the wait is
        # for the safe hold itself (60 s and 30 s: hang guards only)
        wd = []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (wd and wd[-1][0]["status"] & safe):
            ans = paused.read_answer(timeout=30)
            assert ans is not None, "no watchdog command within 30 s of silence"
            wd.append(ans)
        cmd, _, diag = wd[-1]
        assert all(w[0]["watchdog"] == 1 for w in wd)
        assert cmd["status"] & safe and cmd["status"] & stale
        assert cmd["payout_rate_cmd_umps"] == 0
        assert diag["watchdog_episodes"] == 1
        assert len(wd) >= 5  # the core's stale_periods before the hold
        # ticks resume: the controller of the last tick before the silence goes
        # on, as if there had been no pause
        for seq in range(10, 13):
            paused.send_tick(sensor(seq, 40000), operator())
            a = paused.read_answer()
            while a[0]["watchdog"] == 1:  # one sent before the tick arrived
                a = paused.read_answer()
            assert command(a) == want[seq]
    finally:
        paused.close()


def test_a_retransmitted_tick_gets_the_cached_answer(image):
    image.send_tick(sensor(0, 40000), operator())
    first = image.read_answer()
    image.send_tick(sensor(0, 40000), operator())  # same values, fresh counters
    again = image.read_answer()
    assert again[0] == first[0]  # instance id included: the same controller
    assert first[0]["instance_id"] != 0
    assert first[2]["step_ticks"] > 0 and again[2]["step_ticks"] == 0  # not stepped again


def one_error(tmp_path, *extra, scenario=None):
    out = tmp_path / "out"
    r = subprocess.run([str(CABLESIM), "run", str(scenario or SCENARIOS / "deploy.ini"), "--out", str(out),
                        "--quiet", "--n", "10", "--duration", "5", "--transport", "pil", *extra],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert not (out / "timeseries.csv").exists()  # before the run starts
    return lines[0], r


def test_missing_image_is_one_error_before_the_run(tmp_path):
    need_built()
    line, _ = one_error(tmp_path, "--image", str(tmp_path / "nope.elf"))
    assert "nope.elf: No such file or directory" in line


def test_missing_qemu_is_one_error_before_the_run(tmp_path, monkeypatch):
    need_built()
    monkeypatch.setenv("CABLESIM_QEMU", str(tmp_path / "no-qemu"))
    line, _ = one_error(tmp_path)
    assert "cannot start" in line and "no-qemu" in line and "No such file or directory" in line


def test_not_an_arm_elf_is_one_error_before_the_run(tmp_path):
    need_built()
    line, _ = one_error(tmp_path, "--image", str(SCENARIOS / "deploy.ini"))
    assert "not a 32-bit ARM ELF executable" in line


@pytest.mark.parametrize("other", ["test-microbit", "m0plus"])
def test_an_image_without_the_pil_port_is_one_error_before_the_run(tmp_path, other):
    need_built()
    other = BUILD / "arm" / other / "cablemgr.elf"
    if not other.exists():
        pytest.skip(f"not built: {other}")
    line, _ = one_error(tmp_path, "--image", str(other))
    # It dies (semihosting off: a lockup) or keeps silent; either way it is
    # named, and by the link's own boot check: the UART closed, or no
    # identity within the link's boot limit (CS_LINK_PIL_BOOT_MS, named in the
    # error), not by a tick's timeout or the run's, which would
    # have written the CSV (one_error: none) or hit the subprocess's timeout.
    m = re.search(r"closed its UART before naming itself|did not answer as the cablemgr PIL image "
                  r'\(SLCAN "N" -> "[^"]+"\) within (\d+) ms', line)
    assert m, line
    boot_ms = re.search(r"#define CS_LINK_PIL_BOOT_MS (\d+)",
                        (ROOT / "sim" / "include" / "cablesim" / "link_pil.h").read_text())
    assert m[1] is None or int(m[1]) == int(boot_ms[1]), line


def test_unported_machine_and_other_parameters_are_refused(tmp_path):
    need_built()
    line, _ = one_error(tmp_path, "--machine", "lm3s6965evb")
    assert "microbit (nRF51 UART) and mps2-an386 (CMSDK UART) only" in line
    sc = tmp_path / "kt.ini"
    sc.write_text((SCENARIOS / "deploy.ini").read_text().replace(
        "[controller]\n", "[controller]\nkt_mps_per_n = 0.005\n"))
    line, _ = one_error(tmp_path, scenario=sc)
    assert "default controller parameters" in line and "kt_nmps_per_n" in line


def test_python_can_slcan_talks_to_the_image_over_a_pty():
    """Standard tooling: python-can's slcan interface on the image's UART."""
    need_built()
    import can

    q = subprocess.Popen(["qemu-system-arm", "-M", "microbit", "-nographic", "-monitor", "none", "-icount",
                          "shift=0", "-serial", "pty", "-kernel", str(PIL_IMAGE)],
                         stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        pty = None
        for _ in range(50):
            line = q.stdout.readline()
            m = re.search(r"(/dev/pts/\d+)", line)
            if m:
                pty = m.group(1)
                break
        assert pty, "QEMU named no pty"
        bus = can.Bus(interface="slcan", channel=pty, bitrate=500000, sleep_after_open=0)
        try:
            tx = cmcan.Tx()
            for fid, data in cmcan.sim_tick_frames(tx, sensor(7, 40000), operator()):
                bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
            got = []
            deadline = time.monotonic() + 10
            n_ctrl = len(cmcan.CTRL_ORDER)
            while len(got) < n_ctrl + 1 and time.monotonic() < deadline:
                m = bus.recv(1.0)
                if m is not None:
                    got.append((m.arbitration_id, bytes(m.data)))
            assert [f for f, _ in got] == [0x180, 0x181, 0x182, 0x183, 0x184, 0x190, 0x1F0, DIAG_ID]
            cmd, hb = cmcan.command_from_frames(got[:n_ctrl])
            assert cmd["seq"] == 7 and cmd["watchdog"] == 0 and cmd["mode"] == 1
            assert hb == dict.fromkeys(cmcan.REJECT_KINDS, 0)
        finally:
            bus.shutdown()
    finally:
        q.terminate()
        q.wait(10)


def test_realtime_the_image_steps_on_its_own_systick(tmp_path):
    """--realtime: ticks go out on the wall clock, the image steps every
    100 ms on its SysTick with the newest tick; every tick is accounted."""
    need_built()
    t0 = time.monotonic()
    r = run_sim(tmp_path / "rt", "--n", "10", "--duration", "3", "--transport", "pil", "--realtime")
    wall_s = time.monotonic() - t0
    assert r.returncode == 0, r.stderr
    rep = json.loads((tmp_path / "rt" / "pil.json").read_text())
    assert rep["realtime"] is True and rep["ticks"] == 31
    assert rep["on_time"] + rep["missing"] == rep["ticks"]
    assert rep["on_time"] > 0 and rep["rejected"] == 0
    # The image stepped on its own clock, each step timed. How many steps a
    # run of 3 s gets depends on the load (QEMU's clock lags the wall clock
    # when it is not scheduled), so only what load cannot break is asserted:
    # it stepped, and never faster than its 100 ms SysTick (the wall time
    # of the whole run, QEMU's boot included, is at least its steps'
    # periods: a lower bound on time).
    assert rep["steps_timed"] >= 1
    assert rep["steps_timed"] <= wall_s / 0.1 + 1, (rep["steps_timed"], wall_s)
    rows = (tmp_path / "rt" / "timeseries.csv").read_text().splitlines()
    assert len(rows) == 32
