"""tools/check/check_includes.py: the tree passes, and each kind of reach past an
area's boundary in a small planted tree is reported (so the check can fail)."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
CHECK = os.path.join(ROOT, "tools", "check", "check_includes.py")


def run(root):
    return subprocess.run([sys.executable, CHECK, "--root", str(root)], capture_output=True, text=True)


def plant(root, files):
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)


CLEAN = {
    "firmware/include/cablemgr/cm_io.h": "#include <stdint.h>\n",
    "firmware/src/cm_ctrl.c": '#include "cablemgr/cm_io.h"\n#include "ctrl_part.h"\n',
    "firmware/src/ctrl_part.h": "#include <stdint.h>\n",
    "firmware/hostio/include/cmhost/cm_lcm.h": '#include "cablemgr/cm_io.h"\n#include "cablemgr_sensor_t.h"\n',
    "sim/include/cablesim/cable.h": "#include <stddef.h>\n",
    "sim/include/cablesim/link.h": '#include "cablemgr/cm_io.h"\n',
    "sim/src/cable/cable_internal.h": '#include "cablesim/cable.h"\n',
    "sim/src/cable/cable_aba.c": '#include "cable_internal.h"\n#include <math.h>\n',
    "sim/src/link/link_lcm.c": '#include "cablesim/link.h"\n#include "cmhost/cm_lcm.h"\n',
}


def test_tree_passes():
    r = run(ROOT)
    assert r.returncode == 0, r.stdout + r.stderr


def test_clean_planted_tree_passes(tmp_path):
    plant(tmp_path, CLEAN)
    r = run(tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr


@pytest.mark.parametrize(
    "rel,text,expect",
    [
        # relative path out of the area (the old target test runner)
        ("firmware/port/cortex-m/test_main.c", '#include "../../../tests/fwt.h"\n', "outside the product's areas"),
        # the core reaching a host or simulator header
        ("firmware/src/cm_x.c", '#include "cmhost/cm_lcm.h"\n', "not found"),
        ("firmware/src/cm_y.c", '#include "../../sim/include/cablesim/link.h"\n', "is not among"),
        # a hosted system header in the core
        ("firmware/src/cm_z.c", "#include <stdio.h>\n", "freestanding"),
        # another folder's *_internal.h, by a relative path
        ("sim/src/system/system.c", '#include "../cable/cable_internal.h"\n', "internal header of sim/src/cable"),
        # the cable reaching the firmware through a simulator header
        ("sim/include/cablesim/system.h", '#include "cablesim/link.h"\n', "reached from sim/src/cable"),
        # an app header in the links
        ("sim/src/link/link_can.c", '#include "../../app/runlog_row.h"\n', "internal header of sim/app"),
    ],
)
def test_each_violation_is_reported(tmp_path, rel, text, expect):
    plant(tmp_path, CLEAN)
    plant(tmp_path, {"sim/app/runlog_row.h": "\n", "tests/fwt.h": "\n"})
    if rel == "sim/include/cablesim/system.h":
        plant(tmp_path, {"sim/src/cable/cable_model.c": '#include "cablesim/system.h"\n'})
    plant(tmp_path, {rel: text})
    r = run(tmp_path)
    assert r.returncode == 1, r.stdout
    assert expect in r.stdout, r.stdout


def test_the_areas_come_from_the_trees_table(tmp_path):
    """tools/areas.mk is the one declaration: an area it does not let see sim/include fails."""
    plant(tmp_path, CLEAN)
    with open(os.path.join(ROOT, "tools", "areas.mk")) as f:
        table = f.read()
    plant(tmp_path, {"tools/areas.mk": table})
    assert run(tmp_path).returncode == 0
    plant(tmp_path, {"tools/areas.mk": table.replace("AREA.sim/src/cable            := sim",
                                                     "AREA.sim/src/cable            := fw")})
    r = run(tmp_path)
    assert r.returncode == 1 and "sim/src/cable/cable_internal.h" in r.stdout, r.stdout
    plant(tmp_path, {"tools/areas.mk": table + "AREA.sim/src/x := nosuch\n"})
    r = run(tmp_path)
    assert r.returncode != 0 and "no PUBLIC.nosuch" in r.stdout + r.stderr, r.stdout + r.stderr
