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


TEMPLATE = SCENARIOS / "template.ini"


def test_template_is_the_key_table():
    """sim/scenarios/template.ini is what `cablesim template` writes from the
    key table: a key added, removed or re-defaulted without regenerating it
    fails here, and every key has its unit and meaning."""
    r = cablesim("template")
    assert r.returncode == 0
    assert r.stderr == "", r.stderr  # "[section] key has no unit and meaning"
    assert TEMPLATE.read_text() == r.stdout, \
        "regenerate: build/bin/cablesim template > sim/scenarios/template.ini"
    keys = re.findall(r"(?m)^([a-z_0-9]+) = ", r.stdout)
    assert len(keys) >= 60 and all(len(x) < 200 for x in r.stdout.splitlines())
    # each comment line above a key gives its range and its default (or says required)
    for block in re.findall(r"(?m)^; (.*)\n[a-z_0-9]+ = ", r.stdout[:r.stdout.index("\n[current]")]):
        assert ("Range: " in block or "Takes one of" in block) and ("Default: " in block or "Required." in block)


def test_parameters_md_names_every_key():
    text = (SCENARIOS.parent / "PARAMETERS.md").read_text()
    sections = ("cable", "ship", "uuv", "winch", "constraint", "waves")  # the physical ones
    missing = []
    section = None
    for line in TEMPLATE.read_text().splitlines():
        m = re.match(r"^\[([a-z_]+)\]$", line)
        if m:
            section = m.group(1)
        m = re.match(r"^([a-z_0-9]+) = ", line)
        if m and section in sections and f"`{m.group(1)}`" not in text and f"] {m.group(1)}`" not in text:
            missing.append(f"[{section}] {m.group(1)}")
    assert not missing, f"sim/PARAMETERS.md does not name {missing}"


def user_scenario(tmp_path, name, diameter_m, speed_mps, tension_n):
    """A new user's scenario: the template copied, their cable and goal entered."""
    text = TEMPLATE.read_text()
    text = re.sub(r"(?m)^diameter_m = .*$", f"diameter_m = {diameter_m}", text)
    text = re.sub(r"(?m)^speed_cmd_mps = .*$", f"speed_cmd_mps = {speed_mps}", text)
    text = re.sub(r"(?m)^at = 0 mode=auto .*$",
                  f"at = 0 mode=auto scope_goal_m=670.56 tension_goal_n={tension_n}", text)
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_new_user_gets_a_settled_run_or_what_would_work(tmp_path):
    """Issue 21's "done when": a 6 mm cable at 400 N and 2.57 m/s (which once
    ran the scope out to 803 m) stops before running, with what would work;
    the same cable at 300 N and 1.4 m/s settles, each in one command."""
    bad = user_scenario(tmp_path, "mine.ini", 0.006, 2.57, 400)
    r = cablesim("run", bad, "--out", tmp_path / "bad", "--strict", "--expect", "settled")
    assert r.returncode == 1 and "nothing run (--strict)" in r.stderr
    assert "needs 624.2 N of thrust; the vehicle has 489.1 N" in r.stderr
    m = re.search(r"what would work at 2.570 m/s .*a ship speed of at most ([\d.]+) m/s", r.stderr)
    assert m and 1.0 < float(m.group(1)) < 2.57, r.stderr
    assert "or a vehicle with 624.2 N of thrust" in r.stderr
    good = user_scenario(tmp_path, "mine2.ini", 0.006, 1.4, 300)
    r = cablesim("run", good, "--out", tmp_path / "good", "--strict", "--expect", "settled", "--quiet")
    assert r.returncode == 0, r.stderr
    assert "Verdict: settled" in (tmp_path / "good" / "summary.txt").read_text()


def test_goal_table_by_file(tmp_path):
    """`[controller] goal_table = FILE`, relative to the scenario: the table
    `cablesim envelope` wrote, referenced rather than pasted, gives the run its
    goals."""
    env = tmp_path / "envelope"
    r = cablesim("envelope", SCENARIOS / "deploy.ini", "--out", env, "--speeds", "1.5240,1.8288",
                 "--depths", "25,50", "--no-plot")
    assert r.returncode == 0, r.stderr
    rows = (env / "envelope.csv").read_text().splitlines()
    goal = [x.split(",") for x in rows[1:] if x.startswith("1.8288,50.00,")][0]
    tension = float(goal[5])
    text = (SCENARIOS / "deploy.ini").read_text()
    text = text.replace("[controller]\n", "[controller]\ngoal_table = envelope/goal_table.ini\n")
    text = re.sub(r"(?m)^at = 0 mode=auto .*$", "at = 0 mode=auto scope_goal_m=table tension_goal_n=table", text)
    text = re.sub(r"(?m)^duration_s = .*$", "duration_s = 40", text)  # past transient_s (30 s)
    scenario = tmp_path / "by_file.ini"
    scenario.write_text(text)
    r = cablesim("feasible", scenario)
    assert r.returncode == 0, r.stdout + r.stderr
    assert f"and {tension:.2f} N [table] at 1.829 m/s, 50.0 m deep" in r.stdout
    r = cablesim("run", scenario, "--out", tmp_path / "run", "--quiet", "--strict")
    assert r.returncode == 0, r.stderr
    last = (tmp_path / "run" / "timeseries.csv").read_text().splitlines()[-1].split(",")
    assert abs(float(last[4]) - tension) < 0.01  # tension_cmd_n: the table's goal in force
    # the file missing: named at the key's line
    (env / "goal_table.ini").unlink()
    r = cablesim("feasible", scenario)
    assert r.returncode == 1 and "[controller] goal_table: " in r.stderr and "No such file" in r.stderr


def test_minor_command_line_items(tmp_path):
    """Issue 21 item 11: each refused with the rule, nothing silently changed."""
    deploy = SCENARIOS / "deploy.ini"
    r = cablesim("run", deploy, "--out", tmp_path / "a", "--duration", "0.05")
    assert r.returncode == 2 and "less than one 0.1 s control tick" in r.stderr
    r = cablesim("run", deploy, "--out", tmp_path / "a", "--duration", "2.25")
    assert r.returncode == 2 and "(2.2 s or 2.3 s are)" in r.stderr
    text = re.sub(r"(?m)^duration_s = .*$", "duration_s = 0.05", deploy.read_text())
    (tmp_path / "d.ini").write_text(text)
    r = cablesim("run", tmp_path / "d.ini", "--out", tmp_path / "a")
    line = text.split("\n").index("duration_s = 0.05") + 1
    assert r.returncode == 1 and f"d.ini:{line}: [run] duration_s: 0.05 s is less than one" in r.stderr
    r = cablesim("run", deploy, "--out", tmp_path / "a", "--n", "20", "--n", "30")
    assert r.returncode == 2 and "option '--n' given twice" in r.stderr
    r = cablesim("run", deploy, "--out", "")
    assert r.returncode == 2 and "--out needs a folder name" in r.stderr
    r = cablesim("run", deploy, "--out", tmp_path / "a", "--transport", "lcmx")
    assert r.returncode == 2 and "unknown transport 'lcmx' (one of inproc, lcm, can, pil)" in r.stderr
    assert not (tmp_path / "a").exists()


def test_version_of_both_programs():
    from conftest import NODE
    out = [subprocess.run([str(p), "--version"], capture_output=True, text=True, timeout=30) for p in (CABLESIM, NODE)]
    digests = []
    for r, name in zip(out, ("cablesim", "cablemgr-node")):
        assert r.returncode == 0, r.stderr
        m = re.fullmatch(rf"{name} ([0-9a-f]{{12}}(-dirty)?|unknown); controller parameters \(defaults\) digest "
                         r"(0x[0-9a-f]{8})\n", r.stdout)
        assert m, r.stdout
        digests.append(m.group(3))
    assert digests[0] == digests[1]
    head = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], capture_output=True, text=True, cwd=SCENARIOS)
    if head.returncode == 0:  # built from this tree: its commit (the build may be a commit behind a new one)
        assert out[0].stdout.split()[1][:12] == out[1].stdout.split()[1][:12]


def test_turn_inside_the_stand_off_is_warned(tmp_path):
    """1 deg/s at 6 ft/s is a 105 m radius against a 484 m stand-off."""
    text = (SCENARIOS / "turn90.ini").read_text().replace("[ship]\n", "[ship]\nmax_turn_rate_dps = 1\n", 1)
    (tmp_path / "t.ini").write_text(text)
    r = cablesim("run", tmp_path / "t.ini", "--out", tmp_path / "o", "--duration", "1", "--quiet")
    assert r.returncode == 0
    assert re.search(r"t.ini:\d+: a turn at 1 deg/s and 1.829 m/s has a radius of 104.8 m, inside the vehicle's "
                     r"484.\d m stand-off", r.stderr), r.stderr
    assert "0.216 deg/s or less" in r.stderr and "[uuv] chord_radius_ratio" in r.stderr
    r = cablesim("run", SCENARIOS / "turn90.ini", "--out", tmp_path / "o2", "--duration", "1", "--quiet")
    assert "a turn at" not in r.stderr  # 0.2 deg/s: 524 m


def test_rk4_step_rule_is_enforced_and_its_advice_runs(tmp_path):
    """The explicit reference's step rule (sim/PARAMETERS.md): refused before
    the run with the bound, and the step and rod count it names run past the
    0.6 s where 20 ms on 200 rods diverged, without a failed lambda solve."""
    import json
    deploy = SCENARIOS / "deploy.ini"
    r = cablesim("run", deploy, "--out", tmp_path / "x", "--n", "50", "--integrator", "rk4", "--dt", "0.05")
    assert r.returncode == 2 and "needs dt <= 0.02 s (the drag relaxation" in r.stderr
    r = cablesim("run", deploy, "--out", tmp_path / "x", "--n", "200", "--integrator", "rk4", "--dt", "0.02")
    assert r.returncode == 2
    assert "needs dt <= 0.0165 s here: rods of 2.44 m" in r.stderr and "under 311.4 N" in r.stderr
    m = re.search(r"use dt ([\d.]+) s, n <= (\d+), or integrator extrapolated", r.stderr)
    assert m, r.stderr
    assert not (tmp_path / "x").exists()
    for i, args in enumerate((("--n", "200", "--dt", m.group(1)), ("--n", m.group(2), "--dt", "0.02"))):
        out = tmp_path / f"ok{i}"
        r = cablesim("run", deploy, "--out", out, "--integrator", "rk4", *args, "--duration", "2", "--quiet")
        assert r.returncode == 0, r.stderr
        s = json.loads((out / "summary.json").read_text())
        assert s["lambda_failures"] == 0 and s["stiff_steps"] == 0 and not s["diverged"], s


def test_rk4_start_failure_names_the_step(tmp_path):
    """A 0.3 m/s cross current with RK4 at 20 ms (inside the rule) blows up in
    the start's relaxation: the error names the step and half of it, which
    runs."""
    cc = SCENARIOS / "crosscurrent.ini"
    r = cablesim("run", cc, "--out", tmp_path / "a", "--integrator", "rk4", "--dt", "0.02", "--duration", "1")
    assert r.returncode == 1
    assert "initial condition:" in r.stderr
    assert "(the explicit RK4 reference at dt = 0.02 s on 50 rods: a smaller step, dt 0.01 s, or integrator " \
           "extrapolated" in r.stderr
    r = cablesim("run", cc, "--out", tmp_path / "b", "--integrator", "rk4", "--dt", "0.01", "--duration", "1",
                 "--quiet")
    assert r.returncode == 0, r.stderr
