"""tools/check_lcm_signals.py: the tree passes, and each kind of drift of the .lcm files from
the signal table, planted in a copy, is reported (so the check can fail)."""
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
CHECK = os.path.join(ROOT, "tools", "check_lcm_signals.py")
SIGNALS_H = "firmware/include/cablemgr/cm_signals.h"


def run(root):
    return subprocess.run([sys.executable, CHECK, "--root", str(root)], capture_output=True, text=True)


def copy_tree(tmp_path):
    os.makedirs(tmp_path / os.path.dirname(SIGNALS_H))
    shutil.copy(os.path.join(ROOT, SIGNALS_H), tmp_path / SIGNALS_H)
    shutil.copytree(os.path.join(ROOT, "lcmtypes"), tmp_path / "lcmtypes")
    return tmp_path


def edit(path, old, new):
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))


def test_tree_passes():
    r = run(ROOT)
    assert r.returncode == 0, r.stdout + r.stderr


@pytest.mark.parametrize(
    "rel,old,new,expect",
    [
        # a row the LCM type lacks
        ("lcmtypes/sensor_t.lcm", "    int32_t scope_mm;", "    int32_t scope_m;", "sensor_t has no field scope_mm"),
        # a type too narrow for the row's range (0..16777215 in a 16-bit field)
        ("lcmtypes/command_t.lcm", "    int32_t tension_goal_cn;", "    int16_t tension_goal_cn;", "does not hold"),
        # a field with no row
        ("lcmtypes/operator_t.lcm", "    byte    fault_reset;", "    byte    fault_reset;\n    byte    extra;",
         "operator_t.extra: no row"),
        # a row's field dropped from the message
        ("lcmtypes/sensor_t.lcm", "    int32_t ship_speed_mmps;   // ship speed through the water\n",
         "", "sensor_t has no field ship_speed_mmps"),
    ],
)
def test_each_drift_is_reported(tmp_path, rel, old, new, expect):
    root = copy_tree(tmp_path)
    edit(root / rel, old, new)
    r = run(root)
    assert r.returncode == 1, r.stdout
    assert expect in r.stdout, r.stdout


def test_order_is_the_tables(tmp_path):
    root = copy_tree(tmp_path)
    p = root / "lcmtypes" / "sensor_t.lcm"
    text = p.read_text()
    a = "    int32_t vehicle_depth_cm;  // vehicle depth\n"
    b = "    int32_t lateral_offset_dm; // lateral offset from the ship's track\n"
    assert a + b in text
    p.write_text(text.replace(a + b, b + a))
    r = run(root)
    assert r.returncode == 1 and "not in the table's order" in r.stdout, r.stdout
