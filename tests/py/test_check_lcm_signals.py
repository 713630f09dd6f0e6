"""The LCM types that mirror the signal table: tools/gen/gen_lcm_types.py writes them from
the table and their templates (a new row lands in its message, in the table's order;
a template or row it cannot honour fails, naming the line), and
tools/check/check_lcm_signals.py, a reader of its own, passes what it wrote and reports each
kind of drift planted in a copy (so the check can fail)."""
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
CHECK = os.path.join(ROOT, "tools", "check", "check_lcm_signals.py")
GEN = os.path.join(ROOT, "tools", "gen", "gen_lcm_types.py")
SIGNALS_H = "firmware/include/cablemgr/cm_signals.h"
TYPES = ("sensor_t", "operator_t", "command_t")
# the row the recipe adds (README.md, "Recipes": a sensor signal), in SensorVehicle's spare bits
NEW_ROW = ('#define CM_SIG_VEHICLE_HEADING_CDEG   sensor,   vehicle_heading_cdeg,   sensor_vehicle,     '
           'vehicle_heading_cdeg,     1, 100,     "deg",  0,         35999,      int32_t,  "vehicle heading"\n')


def gen(root, name, signals=None):
    return subprocess.run([sys.executable, GEN, str(root / "lcmtypes" / f"{name}.lcm.in"),
                           str(root / "build" / "gen" / "lcm" / f"{name}.lcm"),
                           "--signals", str(signals or root / SIGNALS_H)], capture_output=True, text=True)


def check(root):
    return subprocess.run([sys.executable, CHECK, "--root", str(root)], capture_output=True, text=True)


def copy_tree(tmp_path):
    """A copy of the table and the templates, with the types generated from them."""
    os.makedirs(tmp_path / os.path.dirname(SIGNALS_H))
    shutil.copy(os.path.join(ROOT, SIGNALS_H), tmp_path / SIGNALS_H)
    shutil.copytree(os.path.join(ROOT, "lcmtypes"), tmp_path / "lcmtypes")
    for name in TYPES:
        r = gen(tmp_path, name)
        assert r.returncode == 0, r.stderr
    return tmp_path


def edit(path, old, new):
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))


def lcm(root, name):
    return (root / "build" / "gen" / "lcm" / f"{name}.lcm").read_text()


def test_generated_types_pass(tmp_path):
    root = copy_tree(tmp_path)
    r = check(root)
    assert r.returncode == 0, r.stdout + r.stderr


def test_generated_fields_are_the_wire_order(tmp_path):
    """sensor_t's fields as the loop has always sent them (the envelope between seq and the
    rows), then any row added since, then op."""
    text = lcm(copy_tree(tmp_path), "sensor_t")
    fields = [ln.split("//")[0].split()[1].rstrip(";") for ln in text.splitlines()
              if ln.startswith("    ") and ";" in ln.split("//")[0]]
    assert fields[:16] == ["run_id", "seq", "sim_time_us", "params_digest", "tension_cn", "tension_valid",
                           "tension_fresh", "scope_mm", "ship_speed_mmps", "vehicle_depth_cm",
                           "lateral_offset_dm", "sheave_tension_dn", "sheave_tension_valid",
                           "sheave_tension_fresh", "drive_rate_umps", "drive_power_w"]
    assert fields[-1] == "op"
    assert "    int64_t seq;" in text and "    byte    tension_valid;" in text


def test_a_new_row_lands_before_op(tmp_path):
    root = copy_tree(tmp_path)
    h = root / SIGNALS_H
    last = "CM_SIG_ROW(X, CM_SIG_DRIVE_POWER_W)"
    edit(h, "#define CM_SIG_OP_SEQ ", NEW_ROW + "#define CM_SIG_OP_SEQ ")
    edit(h, last, last + " CM_SIG_ROW(X, CM_SIG_VEHICLE_HEADING_CDEG)")
    assert gen(root, "sensor_t").returncode == 0
    text = lcm(root, "sensor_t")
    assert text.index("drive_power_w;") < text.index("int32_t vehicle_heading_cdeg;") < text.index("operator_t op;")
    assert check(root).returncode == 0


@pytest.mark.parametrize(
    "old,new,expect",
    [
        # a C type that does not hold the row's range
        ("16777215,   int32_t,  \"tension at the vehicle end\"", "16777215,   uint8_t,  \"tension at the vehicle end\"",
         "CM_SIG_TENSION_CN: uint8_t does not hold 0..16777215"),
        # a C type the generator has no LCM type for
        ("1,          uint8_t,  \"1 if the sensor flags", "1,          bool,     \"1 if the sensor flags",
         "C type bool is none of"),
        # a row with a column missing (the old 9-column form)
        ("16777215,   int32_t,  \"tension at the vehicle end\"", "16777215", "does not read as one"),
    ],
)
def test_a_bad_row_fails_naming_it(tmp_path, old, new, expect):
    root = copy_tree(tmp_path)
    edit(root / SIGNALS_H, old, new)
    r = gen(root, "sensor_t")
    assert r.returncode == 1 and expect in r.stderr, r.stderr
    assert f"{SIGNALS_H}:" in r.stderr, r.stderr


@pytest.mark.parametrize(
    "old,new,expect",
    [
        ("    @signals@\n", "", "no @signals@ line"),
        ("    @signal seq@\n", "    @signal sequence@\n", "no sensor row has the field sequence"),
        # the rows placed out of the table's order
        ("    @signal seq@\n", "", "not in the table's order"),
    ],
)
def test_a_bad_template_fails(tmp_path, old, new, expect):
    root = copy_tree(tmp_path)
    t = root / "lcmtypes" / "sensor_t.lcm.in"
    if expect == "not in the table's order":
        edit(t, "    @signals@\n", "    @signals@\n    @signal seq@\n")
    else:
        edit(t, old, new)
    r = gen(root, "sensor_t")
    assert r.returncode == 1 and expect in r.stderr, r.stderr


@pytest.mark.parametrize(
    "name,old,new,expect",
    [
        # a row the LCM type lacks
        ("sensor_t", "    int32_t scope_mm;", "    int32_t scope_m;", "sensor_t has no field scope_mm"),
        # a type too narrow for the row's range (0..16777215 in a 16-bit field)
        ("command_t", "    int32_t tension_goal_cn;", "    int16_t tension_goal_cn;", "does not hold"),
        # a field with no row
        ("operator_t", "    byte    fault_reset;", "    byte    extra;\n    byte    fault_reset;",
         "operator_t.extra: no row"),
    ],
)
def test_each_drift_is_reported(tmp_path, name, old, new, expect):
    root = copy_tree(tmp_path)
    edit(root / "build" / "gen" / "lcm" / f"{name}.lcm", old, new)
    r = check(root)
    assert r.returncode == 1, r.stdout
    assert expect in r.stdout, r.stdout


def test_order_is_the_tables(tmp_path):
    root = copy_tree(tmp_path)
    p = root / "build" / "gen" / "lcm" / "sensor_t.lcm"
    lines = p.read_text().splitlines(keepends=True)
    i = next(n for n, ln in enumerate(lines) if "vehicle_depth_cm;" in ln)
    assert "lateral_offset_dm;" in lines[i + 1]
    lines[i], lines[i + 1] = lines[i + 1], lines[i]
    p.write_text("".join(lines))
    r = check(root)
    assert r.returncode == 1 and "not in the table's order" in r.stdout, r.stdout
