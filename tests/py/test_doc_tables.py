"""tools/docs/doc_tables.py: the docs' measured blocks are stamped, agree and match their artefacts,
and a bench's table is written into its blocks."""

import os
import subprocess
import sys

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "docs"))
import doc_tables  # noqa: E402

STAMP = "Measured by `make bench-x`, 2026-12-01 (load average 1.0)."
TABLE = "| n | us |\n|---:|---:|\n| 10 | 2.9 |"


def tree(tmp_path, readme, other=None, csv=None):
    (tmp_path / "Makefile").write_text("bench-x:\n\ttrue\n")
    (tmp_path / "README.md").write_text(readme)
    if other is not None:
        (tmp_path / "sim" / "app").mkdir(parents=True)
        (tmp_path / "sim" / "app" / "README.md").write_text(other)
    if csv is not None:
        (tmp_path / "results.csv").write_text(csv)
    return str(tmp_path)


def block(body, kind="bench", name="x", src=None):
    head = f"<!-- {kind}:{name} begin{' from=' + src if src else ''} -->"
    return f"text\n\n{head}\n{body}\n<!-- {name} end -->\n"


def test_the_docs_pass():
    assert doc_tables.check(ROOT) == []
    blocks = [b for d in doc_tables.doc_paths(ROOT) for b in doc_tables.parse(d, doc_tables.read(os.path.join(ROOT, d)))[0]]
    assert len(blocks) >= 10, "the measured tables are marked"


def test_a_stamped_block_passes(tmp_path):
    assert doc_tables.check(tree(tmp_path, block(f"{STAMP}\n\n{TABLE}"))) == []


@pytest.mark.parametrize(
    "body,why",
    [
        (TABLE, "has no stamp"),
        (f"Measured by `make bench-x`.\n\n{TABLE}", "has no stamp"),
        (f"Measured by `make bench-x`, 2999-01-01.\n\n{TABLE}", "in the future"),
        (f"Measured by `make bench-y`, 2026-12-01.\n\n{TABLE}", "no such make target"),
        (f"Measured by `tools/studies/sweep sim/studies/gone.toml`, 2026-12-01.\n\n{TABLE}", "no such file"),
        (STAMP, "no table"),
    ],
)
def test_a_bad_stamp_fails(tmp_path, body, why):
    problems = doc_tables.check(tree(tmp_path, block(body)))
    assert any(why in p for p in problems), problems


def test_a_measured_block_needs_a_stamp_too(tmp_path):
    problems = doc_tables.check(tree(tmp_path, block("1.4 ms at n = 50", kind="measured")))
    assert any("has no stamp" in p for p in problems), problems


def test_broken_markers_fail(tmp_path):
    root = tree(tmp_path, f"<!-- bench:x begin -->\n{STAMP}\n\n{TABLE}\n<!-- y end -->\n<!-- bench:z begin -->\n")
    problems = doc_tables.check(root)
    assert any("end of y without its begin" in p for p in problems)
    assert any("block z has no end marker" in p for p in problems)


@pytest.mark.parametrize("line", ["<!-- bench:x begn -->", "<!--bench:x begin-->", "<!-- bench:x begin from=y.csv -->", "<!-- table:x begin -->"])
def test_a_mistyped_marker_fails(tmp_path, line):
    problems = doc_tables.check(tree(tmp_path, f"{line}\n{STAMP}\n\n{TABLE}\n<!-- x end -->\n"))
    assert problems, line


def test_blocks_of_one_name_must_agree(tmp_path):
    other = block(f"{STAMP}\n\n{TABLE.replace('2.9', '3.1')}")
    problems = doc_tables.check(tree(tmp_path, block(f"{STAMP}\n\n{TABLE}"), other))
    assert any("differs from the block of the same name" in p for p in problems), problems


CSV = (
    "run.n,winch.time_constant_s,tension_p2p_tail_n,payout_rate_p2p_tail_mps,settle_time_s,verdict\n"
    "20,2.2,99.4,0.015,,not_settled\n20,2.3,1e-06,1e-70,138.4,settled\n"
)


def test_a_derived_table_must_match_its_artefact(tmp_path):
    root = tree(tmp_path, "", csv=CSV)
    table = "\n".join(doc_tables.derive_winch_boundary(os.path.join(root, "results.csv")))
    assert "| 2.2 s | 99.4 N |" in table and "| 2.3 s | < 0.01 N |" in table
    stamp = "Measured by `tools/studies/sweep x.toml --out DIR`, 2026-12-01."
    (tmp_path / "x.toml").write_text("")
    good = block(f"{stamp}\n\n{table}", kind="derived", name="winch-boundary", src="results.csv")
    (tmp_path / "README.md").write_text(good)
    assert doc_tables.check(root) == []
    (tmp_path / "README.md").write_text(good.replace("99.4 N", "98.0 N"))
    assert any("differs from results.csv" in p for p in doc_tables.check(root))


def test_capture_writes_the_table_stamped(tmp_path):
    root = tree(tmp_path, block("old"), block("old"))
    out = tmp_path / "bench.out"
    out.write_text(f"caption\n{TABLE}\n\nFitted exponent 1.00\n\n| other |\n|---|\n| 1 |\n")
    r = subprocess.run(
        [sys.executable, os.path.join(ROOT, "tools", "docs", "doc_tables.py"), "--root", root, "capture",
         "--cmd", "make bench-x", "--input", str(out), "x:1+"],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stderr
    text = (tmp_path / "README.md").read_text()
    assert TABLE + "\n\nFitted exponent 1.00\n<!-- x end -->" in text
    assert "| other |" not in text and "old" not in text
    assert doc_tables.STAMP_RE.match(text.split("begin -->\n")[1])
    assert doc_tables.check(root) == []


PARAMS_ROW = ('#define CM_PAR_KV  kv_uhz, int32_t, 10000, "kv_per_s", 1, 1000000, "1/s", 1, 1000000, ANY, kv_uhz, '
              'CM_E_KV, "K_V, the scope loop\'s gain"\n')


def test_a_doc_naming_a_controller_key_the_table_lacks_fails(tmp_path):
    root = tree(tmp_path, "Set `[controller] kv_per_s` or `controller.kv_per_s`.\n")
    inc = tmp_path / "firmware" / "include" / "cablemgr"
    inc.mkdir(parents=True)
    (inc / "cm_params.h").write_text(PARAMS_ROW)
    (inc / "cm_signals.h").write_text("")
    assert doc_tables.check(root) == []
    (tmp_path / "README.md").write_text("Set `[controller] kv_per_sec` and `controller.kt_per_s`.\n")
    problems = doc_tables.check(root)
    assert len(problems) == 2 and "kv_per_sec" in problems[0] and "kt_per_s" in problems[1], problems


def test_params_prints_the_real_table():
    rows = doc_tables.derive_controller_params(os.path.join(ROOT, doc_tables.PARAMS_H))
    keys = doc_tables.controller_keys(ROOT)
    assert len(rows) == 2 + len(keys) and len(keys) >= 13
    assert any("`kv_per_s` | 1e-06 1/s | 1..1000000 | (0, 1] 1/s |" in r for r in rows), rows


# ---- rederive: the docs' cheap numbers derived again ------------------------------------------
def rederive_tree(tmp_path, readme_edit):
    """The repository's README with one edit, beside links to the rest of the tree."""
    for name in ("sim", "tests", "tools", "firmware"):
        os.symlink(os.path.join(ROOT, name), tmp_path / name)
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    (tmp_path / "README.md").write_text(readme_edit(text))
    return str(tmp_path)


def test_rederive_finds_a_number_that_drifted(tmp_path):
    import re

    import doc_rederive
    from conftest import BUILD, need_programs

    need_programs()
    root = rederive_tree(tmp_path, lambda t: re.sub(r"At 1600 ft: \d+ of these", "At 1600 ft: 31 of these", t))
    problems = doc_rederive.rederive(root, str(BUILD), only=["envelope --depths"])
    assert len(problems) == 1 and "README.md:" in problems[0], problems
    assert "the doc says 31 / 35, derived now 32 / 35" in problems[0]  # PARAMETERS.md's, not edited, agrees


def test_rederive_fails_when_the_text_it_reads_is_gone(tmp_path):
    import doc_rederive

    root = rederive_tree(tmp_path, lambda t: t.replace("pins: `", "pinned as `"))
    problems = doc_rederive.rederive(root, "/nonexistent", only=["pinned sha256"])
    assert len(problems) == 1 and "the text the rule reads is gone" in problems[0], problems
