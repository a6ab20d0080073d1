"""The chapters: stored clean, shaped for students, one-line library calls, and nbval that bites."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
NOTEBOOKS = sorted(BOOK.glob("[0-9][0-9]_*.ipynb"))


def _cells(path):
    return json.loads(path.read_text())["cells"]


def test_toc_lists_every_chapter_and_they_exist():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    files = [c["file"] for c in toc["chapters"]]
    for f in files:
        assert list(ROOT.glob(f + ".*")), f
    assert len(NOTEBOOKS) == len([f for f in files if f.split("/")[-1][:2].isdigit()])
    assert len(NOTEBOOKS) >= 12  # chapters 1-12 are notebooks; the API reference is Markdown


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_stored_without_outputs_and_with_python3_kernel(path):
    nb = json.loads(path.read_text())
    assert nb["metadata"]["kernelspec"]["name"] == "python3"
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            assert cell["outputs"] == [] and cell["execution_count"] is None


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_chapter_shape_and_hidden_check_cell(path):
    cells = _cells(path)
    text = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    assert "Learning goals" in text and "## Summary" in text and "## Exercises" in text
    assert "{solution}" in text and ":class: dropdown" in text
    last = cells[-1]
    assert last["cell_type"] == "code" and "remove-cell" in last["metadata"].get("tags", [])
    assert "assert" in "".join(last["source"])


BUILD_IT_YOURSELF = "build-it-yourself"
"""Tag of the short cells where the student writes an algorithm once, before the library's."""


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_logic_in_chapters_except_build_it_yourself_cells(path):
    cells = _cells(path)
    for n, cell in enumerate(cells):
        if cell["cell_type"] != "code":
            continue
        src = "".join(cell["source"])
        if BUILD_IT_YOURSELF in cell["metadata"].get("tags", []):
            assert len(src.splitlines()) <= 30, f"a build-it-yourself cell stays short: {src[:80]}"
            # the student's version is compared with the library's in this cell or the next
            later = src + "".join("".join(c["source"]) for c in cells[n + 1:n + 3]
                                  if c["cell_type"] == "code")
            assert "shaketable_lab" in later or "assert" in later or "allclose" in later, src[:80]
            continue
        assert not re.search(r"^(def|class)\s|^\s*(for|while)\b[^\n]*:\s*$", src, re.M), src


def _markdown(path):
    return "\n".join("".join(c["source"]) for c in _cells(path) if c["cell_type"] == "markdown")


def _prose_words(path):
    """Words of prose: markdown without display math, code fences and directive options."""
    text = _markdown(path)
    text = re.sub(r"\$\$.*?\$\$", " ", text, flags=re.S)
    text = re.sub(r"^:[a-z-]+:.*$", " ", text, flags=re.M)
    text = re.sub(r"^[`:]{3,}.*$", " ", text, flags=re.M)
    return len(re.findall(r"[A-Za-z][A-Za-z'’-]*", text))


TEACHING = [p for p in NOTEBOOKS if int(p.name[:2]) <= 10]


def test_chapters_have_the_prose_of_a_course():
    words = sorted(_prose_words(p) for p in TEACHING)
    assert words[len(words) // 2] >= 1500, words
    assert words[0] >= 1000, words


@pytest.mark.parametrize("path", TEACHING, ids=lambda p: p.name)
def test_six_or_more_exercises_with_solutions_most_of_them_checkable(path):
    from shaketable_lab.course import exercises

    text = _markdown(path)
    chapter = int(path.name[:2])
    labels = re.findall(r"```\{exercise\}[^\n]*\n:label: (ex-\d+-\d+)", text)
    assert len(labels) >= 6, labels
    assert all(lbl.startswith(f"ex-{chapter}-") for lbl in labels), labels
    for lbl in labels:
        assert re.search(r"\{solution\} " + lbl + r"\s*\n:class: dropdown", text), lbl
    checkable = {e.label for e in exercises(chapter)}
    assert len(checkable & set(labels)) > len(labels) // 2, (checkable, labels)
    code = "".join("".join(c["source"]) for c in _cells(path) if c["cell_type"] == "code")
    assert f"reference_answers({chapter})" in code  # the worked solutions quote the references
    for lbl in checkable:
        assert f'check("{lbl[3:].replace("-", ".")}"' in code, f"no check cell for {lbl}"


def test_every_paper_equation_and_figure_has_its_place():
    text = "".join(p.read_text() for p in NOTEBOOKS)
    for n in range(1, 11):
        assert f"\\\\tag{{{n}}}" in text, f"Eq. {n}"
    for name in ("fig1_hosidf_fft", "fig2_tuning_flowchart", "fig3_shake_table",
                 "fig4_block_diagram", "fig5_harmonics", "fig6_time_response"):
        assert name + "(" in text, name


def _nbval(path, cwd):
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "--nbval-lax", str(path), "-o", "addopts="],
                          capture_output=True, text=True, cwd=cwd, timeout=600)


def test_nbval_fails_when_a_model_parameter_changes(tmp_path):
    """A course's CI runs the chapters through nbval (`make nbval`): chapter 3 with one design
    parameter changed runs there with every cell passing but the hidden check, which fails.

    (The unchanged chapters are run by the book build, which fails on an error in any cell; one
    nbval run here shows nbval runs a chapter and bites, without running every chapter twice.)
    """
    original = BOOK / "03_pd_design.ipynb"
    nb = json.loads(original.read_text())
    changed = 0
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            src = "".join(cell["source"])
            if "zeta=0.75" in src:
                cell["source"] = src.replace("zeta=0.75", "zeta=0.70")
                changed += 1
    assert changed == 1
    bad = tmp_path / "bad.ipynb"
    bad.write_text(json.dumps(nb))
    failed = _nbval(bad, tmp_path)
    code_cells = sum(c["cell_type"] == "code" for c in nb["cells"])
    summary = failed.stdout.strip().splitlines()[-1]
    assert failed.returncode == 1 and "AssertionError" in failed.stdout, failed.stdout[-2000:]
    # every cell ran under nbval; only the last one, the hidden check, failed
    assert re.search(rf"\b1 failed, {code_cells - 1} passed\b", summary), summary
    assert f"::Cell {code_cells - 1}" in failed.stdout, failed.stdout[-2000:]


READABLE = [p for p in NOTEBOOKS if not p.name.startswith("11_")]


@pytest.mark.parametrize("path", READABLE, ids=lambda p: p.name)
def test_no_visible_cell_ends_in_a_bare_tuple_or_dict(path):
    """A result is shown as a table with units (shaketable_lab.result_table), not as a raw tuple/dict repr."""
    import ast

    for cell in _cells(path):
        if cell["cell_type"] != "code" or "remove-cell" in cell["metadata"].get("tags", []):
            continue
        src = "".join(cell["source"])
        try:
            body = ast.parse(src).body
        except SyntaxError:  # IPython magics
            continue
        if body and isinstance(body[-1], ast.Expr):
            shown = body[-1].value
            assert not isinstance(shown, (ast.Tuple, ast.Dict, ast.DictComp, ast.Set, ast.List, ast.ListComp)), (
                f"{path.name}: a cell shows a bare {type(shown).__name__.lower()}: {src[-120:]!r}")
