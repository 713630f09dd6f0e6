"""tools/run/run_dir.sh, which the run scripts (run_3d.sh, run_paper_cases.sh,
run_pil.sh) use before a run: an output folder is emptied only when it is an
earlier run's; a folder holding anything else is refused, with the entry
named, and nothing in it is removed."""
import subprocess

from conftest import ROOT

HELPER = ROOT / "tools" / "run" / "run_dir.sh"


def prepare(path, *subfolders):
    script = f'set -euo pipefail; source "{HELPER}"; prepare_run_dir "$@"; echo "force=${{RUN_FORCE[*]:-}}"'
    return subprocess.run(["bash", "-c", script, "run_pil.sh", str(path), *subfolders], capture_output=True,
                          text=True, timeout=30)


def test_a_new_folder_is_made(tmp_path):
    p = prepare(tmp_path / "a" / "b", "inproc", "pil")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "a" / "b").is_dir() and p.stdout.strip() == "force="


def test_an_earlier_runs_folder_is_emptied(tmp_path):
    out = tmp_path / "pil"
    for sub in ("inproc", "pil"):
        (out / sub).mkdir(parents=True)
        (out / sub / "timeseries.csv").write_text("t_s\n")
    (out / "pil.log").write_text("log\n")
    p = prepare(out, "inproc", "pil", "pil.log")
    assert p.returncode == 0, p.stderr
    assert out.is_dir() and list(out.iterdir()) == []


def test_a_foreign_entry_is_refused_and_kept(tmp_path):
    out = tmp_path / "home"
    (out / "inproc").mkdir(parents=True)
    (out / "inproc" / "timeseries.csv").write_text("t_s\n")
    (out / "thesis.tex").write_text("precious\n")
    p = prepare(out, "inproc", "pil", "pil.log")
    assert p.returncode != 0
    assert "thesis.tex" in p.stderr and "not replacing" in p.stderr, p.stderr
    assert (out / "thesis.tex").read_text() == "precious\n"
    assert (out / "inproc" / "timeseries.csv").exists()


def test_a_hidden_entry_or_a_link_is_refused(tmp_path):
    out = tmp_path / "o"
    out.mkdir()
    (out / ".git").mkdir()
    p = prepare(out, "inproc", "pil")
    assert p.returncode != 0 and ".git" in p.stderr, p.stderr
    assert (out / ".git").is_dir()
    out2 = tmp_path / "o2"
    out2.mkdir()
    (out2 / "pil").symlink_to(tmp_path / "elsewhere", target_is_directory=True)
    p = prepare(out2, "inproc", "pil")
    assert p.returncode != 0 and "'pil'" in p.stderr, p.stderr
    assert (out2 / "pil").is_symlink()


def test_a_subfolder_without_a_runs_files_is_refused(tmp_path):
    out = tmp_path / "o"
    (out / "pil").mkdir(parents=True)
    (out / "pil" / "notes.txt").write_text("mine\n")
    p = prepare(out, "inproc", "pil")
    assert p.returncode != 0 and "holds no run's files" in p.stderr, p.stderr
    assert (out / "pil" / "notes.txt").exists()


def test_without_subfolders_the_decision_is_cablesims(tmp_path):
    out = tmp_path / "o"
    out.mkdir()
    (out / "thesis.tex").write_text("precious\n")
    p = prepare(out)
    # nothing removed here; --force is handed to cablesim, which refuses a
    # folder holding no run's files (sim/app/outdir.c)
    assert p.returncode == 0 and p.stdout.strip() == "force=--force", p.stdout + p.stderr
    assert (out / "thesis.tex").exists()


def test_a_file_in_the_folders_place_is_refused(tmp_path):
    f = tmp_path / "out"
    f.write_text("x\n")
    p = prepare(f, "pil")
    assert p.returncode != 0 and "not a folder" in p.stderr, p.stderr
    assert f.read_text() == "x\n"
