"""A new user's first hour: what would make a goal feasible (`cablesim
feasible`, and the same answers at load), the template scenario, a goal table
referenced by file, and the one-command answer from a copied template. The
numbers come from the steady-tow solver; the tests check that each answer is
an edge of the feasible set by asking the command again just past it."""
import re
import subprocess

from conftest import CABLESIM, SCENARIOS


def cablesim(*args, timeout=300):
    return subprocess.run([str(CABLESIM), *map(str, args)], capture_output=True, text=True, timeout=timeout)


def with_goal(tmp_path, name, commands):
    """deploy.ini with its [commands] replaced."""
    text = (SCENARIOS / "deploy.ini").read_text()
    text = text[:text.index("[commands]")] + "[commands]\n" + commands
    path = tmp_path / name
    path.write_text(text)
    return path


def test_feasible_answers_are_edges(tmp_path):
    """90 lb at 6 ft/s on 2200 ft: more thrust than the vehicle has. The
    largest tension and the highest speed it names hold; 1 % past them does
    not."""
    goal = with_goal(tmp_path, "g90.ini", "at = 0 mode=auto scope_goal_m=670.56 tension_goal_n=400.34\n")
    r = cablesim("feasible", goal)
    assert r.returncode == 3, r.stdout + r.stderr
    assert "needs 514.0 N of thrust; the vehicle has 489.1 N" in r.stdout
    m = re.search(r"a tension goal of ([\d.]+)\.\.([\d.]+) N", r.stdout)
    hi = float(m.group(2))
    v = float(re.search(r"a ship speed of at most ([\d.]+) m/s", r.stdout).group(1))
    assert "or a vehicle with 514.0 N of thrust" in r.stdout
    assert "0 of 1 goals feasible" in r.stdout
    ok = with_goal(tmp_path, "hi.ini", f"at = 0 mode=auto scope_goal_m=670.56 tension_goal_n={hi:.2f}\n")
    assert cablesim("feasible", ok).returncode == 0
    past = with_goal(tmp_path, "past.ini", f"at = 0 mode=auto scope_goal_m=670.56 tension_goal_n={hi * 1.01:.2f}\n")
    assert cablesim("feasible", past).returncode == 3
    slow = with_goal(tmp_path, "slow.ini",
                     f"at = 0 mode=auto scope_goal_m=670.56 tension_goal_n=400.34 ship_speed_mps={v:.4f}\n")
    assert cablesim("feasible", slow).returncode == 0
    fast = with_goal(tmp_path, "fast.ini",
                     f"at = 0 mode=auto scope_goal_m=670.56 tension_goal_n=400.34 ship_speed_mps={v * 1.01:.4f}\n")
    assert cablesim("feasible", fast).returncode == 3


def test_feasible_scope_that_reaches(tmp_path):
    """200 m deep on 1600 ft at 70 lb: the cable does not reach; the scope
    named does, 1 % less does not."""
    goal = with_goal(tmp_path, "deep.ini",
                     "at = 0 mode=auto scope_goal_m=487.68 tension_goal_n=311.38 vehicle_depth_m=200\n")
    r = cablesim("feasible", goal)
    assert r.returncode == 3
    s = float(re.search(r"a scope of at least ([\d.]+) m", r.stdout).group(1))
    assert s > 487.68
    for scope, rc in ((s, 0), (s * 0.99, 3)):
        g = with_goal(tmp_path, "s.ini",
                      f"at = 0 mode=auto scope_goal_m={scope:.3f} tension_goal_n=311.38 vehicle_depth_m=200\n")
        assert cablesim("feasible", g).returncode == rc, scope


def test_load_time_warning_says_what_would_work(tmp_path):
    goal = with_goal(tmp_path, "g90.ini", "at = 0 mode=auto scope_goal_m=670.56 tension_goal_n=400.34\n")
    r = cablesim("run", goal, "--out", tmp_path / "run", "--strict")
    assert r.returncode == 1
    assert "cablesim: error: infeasible goal: " in r.stderr
    assert re.search(r"g90.ini:\d+: what would work at 1.829 m/s \(6.00 ft/s\), 50.0 m deep: a tension goal of",
                     r.stderr)
    assert not (tmp_path / "run").exists()


def test_feasible_paper_case_and_bad_command_line(tmp_path):
    r = cablesim("feasible", SCENARIOS / "deploy.ini")
    assert r.returncode == 0 and "1 of 1 goals feasible" in r.stdout
    assert cablesim("feasible").returncode == 2
    assert cablesim("feasible", SCENARIOS / "deploy.ini", "--bogus").returncode == 2
