"""tools/check/check_tools_layout.py: the tree passes, and a file dropped directly into tools/
(a copy of the tree's top level) is named, while the allowed ones and sub-folders pass."""
import os
import shutil
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
CHECK = os.path.join(ROOT, "tools", "check", "check_tools_layout.py")


def run(root):
    return subprocess.run([sys.executable, CHECK, "--root", str(root)], capture_output=True, text=True)


def top_copy(tmp_path):
    """tools/'s top-level files and (empty) sub-folders."""
    src = os.path.join(ROOT, "tools")
    (tmp_path / "tools").mkdir()
    for n in os.listdir(src):
        p = os.path.join(src, n)
        if os.path.isfile(p):
            shutil.copy(p, tmp_path / "tools" / n)
        else:
            (tmp_path / "tools" / n).mkdir()
    return tmp_path


def test_tree_passes():
    r = run(ROOT)
    assert r.returncode == 0, r.stdout + r.stderr


def test_a_file_at_the_top_is_named(tmp_path):
    root = top_copy(tmp_path)
    assert run(root).returncode == 0
    (root / "tools" / "new_tool.py").write_text("")
    r = run(root)
    assert r.returncode == 1 and "tools/new_tool.py: directly in tools/" in r.stdout, r.stdout


def test_a_file_in_a_sub_folder_passes(tmp_path):
    root = top_copy(tmp_path)
    (root / "tools" / "check" / "new_check.py").write_text("")
    assert run(root).returncode == 0
