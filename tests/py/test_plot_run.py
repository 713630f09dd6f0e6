"""tools/plot/plot_run.py on a synthetic run made from known functions: the
figures plot exactly the input data, with SI and ft/lbf axes, and the PNGs
are real images."""
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest

from conftest import ROOT
import plot_run

HEADER = (
    "t_s,scope_m,scope_cmd_m,tension_n,tension_cmd_n,payout_rate_mps,payout_rate_cmd_mps,ship_x_m,"
    "ship_speed_mps,uuv_x_m,uuv_y_m,uuv_z_m,uuv_speed_mps,vehicle_speed_cmd_mps,constraint_error_m,"
    "lambda_iterations,mode,status"
)


def synthetic_run(d):
    t = np.arange(0, 300.1, 0.1)
    scope = 487.68 + 182.88 * (1 - np.exp(-t / 60))  # 1600 ft -> 2200 ft
    tension = 311.4 + 40 * np.exp(-t / 30) * np.sin(t / 5)
    cerr = 1e-3 * np.exp(-t / 10) + 1e-6
    cols = {
        "t_s": t, "scope_m": scope, "scope_cmd_m": np.full_like(t, 670.56), "tension_n": tension,
        "tension_cmd_n": np.full_like(t, 311.38), "constraint_error_m": cerr,
    }
    names = HEADER.split(",")
    with open(d / "timeseries.csv", "w") as f:
        f.write(HEADER + "\n")
        for i in range(len(t)):
            f.write(",".join("%.9g" % cols.get(n, np.zeros_like(t))[i] for n in names) + "\n")
    with open(d / "shapes.csv", "w") as f:
        f.write("t_s,node,x_m,y_m,z_m\n")
        for ts in (0, 50, 100, 150, 200, 250, 300):
            L = np.interp(ts, t, scope)
            for j in range(21):
                s = L * j / 20
                x_tow = 1.8288 * ts  # the ship moves on; shapes are plotted from the tow point
                f.write("%.9g,%d,%.9g,0,%.9g\n" % (ts, j, x_tow + 0.8 * s, -0.6 * s + 5 * np.sin(np.pi * j / 20)))
    return cols


def test_figures_plot_the_data_with_twin_units(tmp_path):
    cols = synthetic_run(tmp_path)
    figs = plot_run.make_figures(tmp_path)
    assert set(figs) == {"scope.png", "tension.png", "constraint.png", "shapes.png"}
    for name, key, unit, twin in (("scope.png", "scope_m", "[m]", "[ft]"),
                                  ("tension.png", "tension_n", "[N]", "[lbf]"),
                                  ("constraint.png", "constraint_error_m", "[m]", "[ft]")):
        ax = figs[name].axes[0]
        x, y = ax.lines[0].get_data()
        np.testing.assert_allclose(x, cols["t_s"], rtol=1e-8)
        np.testing.assert_allclose(y, cols[key], rtol=1e-8)
        assert ax.get_xlabel() == "time [s]"
        assert ax.get_ylabel().endswith(unit)
        labels = [a.get_ylabel() for a in ax.child_axes]
        assert any(lbl.endswith(twin) for lbl in labels), labels
    # The twin axis converts: 670.56 m is 2200 ft, 311.38 N is 70 lbf.
    sec = figs["scope.png"].axes[0].child_axes[0]
    assert sec._functions[0](670.56) == pytest.approx(2200.0)
    sec = figs["tension.png"].axes[0].child_axes[0]
    assert sec._functions[0](70 * 4.448222) == pytest.approx(70.0)
    # Shapes: several instants, each the node polyline of that instant.
    lines = figs["shapes.png"].axes[0].lines
    assert len(lines) == 6
    x, z = lines[-1].get_data()
    assert len(x) == 21 and x[-1] == pytest.approx(0.8 * cols["scope_m"][-1], rel=1e-6)
    assert z[-1] == pytest.approx(-0.6 * cols["scope_m"][-1], rel=1e-6)


def test_cli_writes_real_pngs(tmp_path):
    synthetic_run(tmp_path)
    out = tmp_path / "png"
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "plot" / "plot_run.py"), str(tmp_path), "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    for name in ("scope.png", "tension.png", "constraint.png", "shapes.png"):
        p = out / name
        assert p.stat().st_size > 10_000, name
        img = mpimg.imread(p)
        assert img.shape[0] > 300 and img.shape[1] > 500
        # Not a blank canvas: many distinct colours and real contrast.
        assert img[..., :3].std() > 0.05
        assert len(np.unique(img[..., :3].reshape(-1, 3), axis=0)) > 50


def test_cli_reports_bad_input(tmp_path):
    (tmp_path / "timeseries.csv").write_text("t_s,scope_m\n0,1\n")
    (tmp_path / "shapes.csv").write_text("t_s,node,x_m,y_m,z_m\n0,0,0,0,0\n")
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "plot" / "plot_run.py"), str(tmp_path)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 1
    assert "missing column(s) scope_cmd_m" in r.stderr
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "plot" / "plot_run.py"), str(tmp_path / "nope")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "No such file" in r.stderr


def test_plots_what_a_cut_run_wrote(tmp_path):
    """Issue 11: a run stopped by a full disk left a partial last row (and an
    older one a partial snapshot): the figures are made from the complete
    rows, and the note says what was left out."""
    cols = synthetic_run(tmp_path)
    ts = tmp_path / "timeseries.csv"
    ts.write_text(ts.read_text() + "300.1,670.5,670.56,311")  # cut mid-row, no newline
    sh = tmp_path / "shapes.csv"
    sh.write_text(sh.read_text() + "350,0,1,0,-1\n350,1,2,0,-2\n")  # 2 of 21 nodes
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "plot" / "plot_run.py"), str(tmp_path), "--out",
                        str(tmp_path / "png")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    n_rows = len(cols["t_s"])
    assert f"timeseries.csv:{n_rows + 2}: the last row is incomplete (4 of 18 fields, no end of line): left out" \
        in r.stderr, r.stderr
    assert "the last snapshot (t = 350 s) has 2 of 21 nodes: left out" in r.stderr, r.stderr
    figs = plot_run.make_figures(tmp_path)
    x, _ = figs["scope.png"].axes[0].lines[0].get_data()
    assert len(x) == n_rows and x[-1] == pytest.approx(300.0)
    assert len(figs["shapes.png"].axes[0].lines) == 6
    # A last row with every field but no newline may be cut inside a number: left out too.
    ts.write_text(ts.read_text().rsplit("\n", 1)[0] + "\n" + "300.1," + ",".join(["1"] * 17))
    notes = []
    figs = plot_run.make_figures(tmp_path, notes)
    assert len(figs["scope.png"].axes[0].lines[0].get_data()[0]) == n_rows
    assert any("no end of line" in n for n in notes), notes
    # shapes.csv with its header only (a run stopped before the first snapshot): three figures.
    sh.write_text("t_s,node,x_m,y_m,z_m\n")
    notes = []
    figs = plot_run.make_figures(tmp_path, notes)
    assert set(figs) == {"scope.png", "tension.png", "constraint.png"}
    assert any("no data rows: no shapes.png" in n for n in notes), notes
    # A bad row before the end is not a cut: an error naming its line.
    lines = ts.read_text().splitlines(keepends=True)
    lines[5] = "0.4,x\n"
    ts.write_text("".join(lines))
    with pytest.raises(plot_run.RunError, match=r"timeseries.csv:6: not a row of 18 numbers"):
        plot_run.make_figures(tmp_path)
