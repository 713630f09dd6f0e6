"""tools/bench/bench_lib.sh's same_run, which bench-can and bench-lcm use to
compare the in-process and the link's timeseries.csv and count the ticks."""
import subprocess

from conftest import ROOT

LIB = ROOT / "tools" / "bench" / "bench_lib.sh"


def same_run(a, b):
    return subprocess.run(["bash", "-c", '. "$0"; set -euo pipefail; r=$(same_run "$1" "$2"); echo "$r"',
                           str(LIB), str(a), str(b)], capture_output=True, text=True, timeout=30)


def runs(tmp_path, inproc, link):
    dirs = []
    for name, text in (("inproc", inproc), ("link", link)):
        d = tmp_path / name
        d.mkdir()
        if text is not None:
            (d / "timeseries.csv").write_text(text)
        dirs.append(d)
    return dirs


def test_identical_runs_and_their_ticks(tmp_path):
    r = same_run(*runs(tmp_path, "t_s,x\n0.0,1\n0.1,2\n0.2,3\n", "t_s,x\n0.0,1\n0.1,2\n0.2,3\n"))
    assert (r.returncode, r.stdout) == (0, "yes 3\n"), r.stderr


def test_one_byte_off_is_not_the_same(tmp_path):
    r = same_run(*runs(tmp_path, "t_s,x\n0.0,1\n0.1,2\n", "t_s,x\n0.0,1\n0.1,3\n"))
    assert (r.returncode, r.stdout) == (0, "no 2\n"), r.stderr


def test_a_missing_run_fails_naming_the_file(tmp_path):
    inproc, link = runs(tmp_path, "t_s,x\n0.0,1\n", None)
    r = same_run(inproc, link)
    assert r.returncode != 0 and r.stdout == ""
    assert f"bench: {link}/timeseries.csv missing" in r.stderr
