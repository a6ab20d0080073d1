"""The instructor's kit: a chapter handed out and graded in nbgrader's own format, by nbgrader.

One course folder serves the module: chapter 2 is released once; three submissions are
graded by nbgrader's ``autograde`` — the instructor's source (every answer is the reference:
full marks), the release as handed out (zero) and the release with exactly one answer filled
in right (that exercise only).
"""

import csv
import io
import json

import pytest

pytest.importorskip("nbgrader", reason="the course kit needs nbgrader (pip install nbgrader)")

from shaketable_lab.cli import main  # noqa: E402
from shaketable_lab.course import _answer, exercises, kit  # noqa: E402

CHAPTER = 2  # the chapter that executes fastest
NAME = kit.assignment_name(CHAPTER)


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    root = tmp_path_factory.mktemp("course")
    out, err = io.StringIO(), io.StringIO()
    assert main(["course", "release", str(CHAPTER), "--course-dir", str(root)], out, err) == 0, err.getvalue()
    assert "student release" in out.getvalue()
    return root


def _cells(path):
    return json.loads(path.read_text())["cells"]


def test_release_has_no_solution_no_reference_and_marks_every_answer(course):
    released = course / "release" / NAME / f"{NAME}.ipynb"
    text = released.read_text()
    for secret in ("_solutions", "reference(", "reference_answers", "{solution}", "BEGIN HIDDEN TESTS",
                   "BEGIN SOLUTION"):
        assert secret not in text, secret
    answers = {c["metadata"]["nbgrader"]["grade_id"]: "".join(c["source"]) for c in _cells(released)
               if c["metadata"].get("nbgrader", {}).get("solution")}
    for ex in exercises(CHAPTER):
        var = ex.id.replace(".", "_")
        cell = answers[f"answer-{var.replace('_', '-')}"]
        assert f"answer_{var} = ..." in cell and f'check("{ex.id}", answer_{var})' in cell
    graded = [c for c in _cells(released) if c["metadata"].get("nbgrader", {}).get("grade")]
    assert len(graded) == len(exercises(CHAPTER))
    assert all(c["metadata"]["nbgrader"]["locked"] and c["metadata"]["nbgrader"]["points"] == 1 for c in graded)


def test_source_keeps_the_chapter_text_without_its_worked_solutions():
    book = json.loads(kit.chapter_notebook(CHAPTER).read_text())
    source = kit.source_notebook(CHAPTER)
    book_md = ["".join(c["source"]) for c in book["cells"] if c["cell_type"] == "markdown"]
    source_md = [c["source"] if isinstance(c["source"], str) else "".join(c["source"])
                 for c in source["cells"] if c["cell_type"] == "markdown"]
    assert [m for m in book_md if "{solution}" not in m] == source_md


def _submit(course, student, notebook):
    folder = course / "submitted" / student / NAME
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{NAME}.ipynb").write_text(json.dumps(notebook))


def test_grading_gives_full_marks_zero_and_exactly_the_one_answer(course, tmp_path):
    released = json.loads((course / "release" / NAME / f"{NAME}.ipynb").read_text())
    _submit(course, "instructor", json.loads((course / "source" / NAME / f"{NAME}.ipynb").read_text()))
    _submit(course, "blank", released)
    one_id = exercises(CHAPTER)[2].id
    var = one_id.replace(".", "_")
    one = json.loads(json.dumps(released))
    for c in one["cells"]:
        src = "".join(c["source"])
        if f"answer_{var} = ..." in src:
            c["source"] = src.replace(f"answer_{var} = ...", f"answer_{var} = {float(_answer(one_id))!r}")
    _submit(course, "one-right", one)

    out, err = io.StringIO(), io.StringIO()
    table = tmp_path / "grades.csv"
    assert main(["course", "grade", str(CHAPTER), "--course-dir", str(course), "--csv", str(table)],
                out, err) == 0, err.getvalue()
    rows = {r["student"]: r for r in csv.DictReader(table.open())}
    n = len(exercises(CHAPTER))
    assert float(rows["instructor"]["total"]) == n == float(rows["instructor"]["max"])
    assert float(rows["blank"]["total"]) == 0
    assert float(rows["one-right"]["total"]) == 1 and float(rows["one-right"][one_id]) == 1
    assert "instructor" in out.getvalue() and "total" in out.getvalue()


def test_bad_requests_get_one_line_and_status_2(tmp_path):
    a_file = tmp_path / "f"
    a_file.write_text("x")
    for argv, words in ((["course", "release", "15", "--course-dir", str(tmp_path)], "CHAPTER must be one of"),
                        (["course", "release", "2", "--course-dir", str(a_file)], "not a folder"),
                        (["course", "grade", "2", "--course-dir", str(tmp_path / "none")], "run the release first")):
        out, err = io.StringIO(), io.StringIO()
        assert main(argv, out, err) == 2
        assert words in err.getvalue() and err.getvalue().count("\n") == 1


def test_library_refuses_chapters_without_exercises():
    with pytest.raises(ValueError, match="chapter must be one of"):
        kit.source_notebook(15)
    with pytest.raises(TypeError, match="whole number"):
        kit.source_notebook("2")
