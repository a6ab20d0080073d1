"""The instructor's kit: hand a chapter out and grade what comes back, in nbgrader's format.

nbgrader (https://nbgrader.readthedocs.io) is the grader JupyterHub courses run; it works on
one machine with no service and no container, and its notebooks are ordinary notebooks with
cell metadata, so a course that already uses it takes these assignments as they are.  (otter-
grader, the other common choice, grades in Docker by default and targets Gradescope.)

From the same registry that drives :func:`shaketable_lab.course.check`:

* :func:`source_notebook` turns a chapter into nbgrader's *source* notebook: the worked
  solutions and the cells that compute reference answers are dropped; each check cell becomes
  an autograded answer cell whose ``### BEGIN SOLUTION`` region answers with the reference;
  after it, a locked cell of hidden tests (one point) asserts that ``check`` accepts the answer.
* :func:`release` writes that notebook into an nbgrader course folder
  (``source/chNN/``) and runs nbgrader's ``generate_assignment``: the student release in
  ``release/chNN/`` has ``answer_4_1 = ...`` where the solution was and no hidden test.
* :func:`grade` runs nbgrader's ``autograde`` on ``submitted/<student>/chNN/`` and reads the
  gradebook into one row per student: points per exercise and the total.

nbgrader is imported only here, on use (``pip install nbgrader``; it is in requirements.txt).
"""

from __future__ import annotations

import ast
import contextlib
import copy
import csv
import json
import os
import re
import sys
import warnings
from pathlib import Path

from shaketable_lab.course import CHAPTERS, exercises

__all__ = ["assignment_name", "chapter_notebook", "source_notebook", "release", "grade",
           "write_grades_csv"]

BOOK = Path(__file__).resolve().parents[2] / "book"
_CHECK_CELL = re.compile(r'^(?P<head>(?:#[^\n]*\n)*)answer_(?P<var>\d+_\d+) = \.\.\.\n'
                         r'check\("(?P<id>[\d.]+)", answer_(?P=var)\)\s*$')
_PRIVATE = ("reference_answers", "reference_value", "_solutions", "ref[")
_SCHEMA = 3


def assignment_name(chapter: int) -> str:
    """The nbgrader assignment of a chapter: ``"ch04"``.

    Parameters
    ----------
    chapter : int
        A chapter with exercises.
    """
    _chapter(chapter)
    return f"ch{chapter:02d}"


def _chapter(chapter) -> int:
    if isinstance(chapter, bool) or not isinstance(chapter, int):
        raise TypeError(f"chapter must be a whole number, got {chapter!r}")
    if chapter not in CHAPTERS:
        raise ValueError(f"chapter must be one of {', '.join(map(str, CHAPTERS))} "
                         f"(the chapters with exercises), got {chapter}")
    return chapter


def chapter_notebook(chapter: int) -> Path:
    """The book's notebook of ``chapter``.

    Parameters
    ----------
    chapter : int
        A chapter with exercises.
    """
    _chapter(chapter)
    found = sorted(BOOK.glob(f"{chapter:02d}_*.ipynb"))
    if not found:
        raise FileNotFoundError(f"no notebook for chapter {chapter} in {BOOK}")
    return found[0]


def _text(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def _set(cell, text: str) -> None:
    cell["source"] = text


def _without_private_statements(code: str) -> str:
    """The code with every top-level statement that reads a reference answer removed."""
    try:
        tree = ast.parse(code)
    except SyntaxError:
        return code
    lines = code.split("\n")
    drop = set()
    for st in tree.body:
        seg = "\n".join(lines[st.lineno - 1:st.end_lineno])
        if any(p in seg for p in _PRIVATE):
            drop.update(range(st.lineno - 1, st.end_lineno))
    kept = [line for i, line in enumerate(lines) if i not in drop]
    return re.sub(r"\n{3,}", "\n\n", "\n".join(kept)).strip("\n")


def _nbgrader(cell_id: str, *, solution: bool, grade: bool, locked: bool, points=None) -> dict:
    meta = {"grade": grade, "grade_id": cell_id, "locked": locked, "schema_version": _SCHEMA,
            "solution": solution}
    if points is not None:
        meta["points"] = points
    return meta


def source_notebook(chapter: int) -> dict:
    """nbgrader's source notebook of ``chapter`` (a notebook dict, nbformat 4).

    Parameters
    ----------
    chapter : int
        A chapter with exercises.

    Raises
    ------
    ValueError
        If a registered exercise has no check cell in the chapter, or the text quotes a
        number that only the dropped cells computed.
    """
    path = chapter_notebook(chapter)
    nb = json.loads(path.read_text(encoding="utf-8"))
    cells = []
    graded = []
    for cell in nb["cells"]:
        text = _text(cell)
        if cell["cell_type"] == "markdown" and re.search(r"^`{3,}\{solution\}", text, re.M):
            continue  # the worked solutions stay in the book
        if cell["cell_type"] == "code":
            m = _CHECK_CELL.match(text.strip() + "\n") if "check(" in text else None
            if m:
                ex_id, var = m.group("id"), m.group("var")
                answer = copy.deepcopy(cell)
                _set(answer, f"{m.group('head')}answer_{var} = ...\n"
                             "### BEGIN SOLUTION\n"
                             "from shaketable_lab.course._solutions import reference\n"
                             f"answer_{var} = reference(\"{ex_id}\")\n"
                             "### END SOLUTION\n"
                             f"check(\"{ex_id}\", answer_{var})")
                answer["metadata"] = {"tags": ["exercise-answer"],
                                      "nbgrader": _nbgrader(f"answer-{var.replace('_', '-')}",
                                                            solution=True, grade=False, locked=False)}
                answer["outputs"], answer["execution_count"] = [], None
                test = {"cell_type": "code", "execution_count": None, "id": f"grade-{var}",
                        "outputs": [], "source": (
                            f"# Exercise {ex_id}: graded here (one point)\n"
                            "### BEGIN HIDDEN TESTS\n"
                            "from shaketable_lab.course import check as _check\n"
                            f"assert _check(\"{ex_id}\", answer_{var}).correct, "
                            f"\"Exercise {ex_id} is not right yet\"\n"
                            "### END HIDDEN TESTS"),
                        "metadata": {"nbgrader": _nbgrader(f"ex-{var.replace('_', '-')}", solution=False,
                                                           grade=True, locked=True, points=1)}}
                cells += [answer, test]
                graded.append(ex_id)
                continue
            if any(p in text for p in _PRIVATE):
                text = _without_private_statements(text)
                if not text.strip():
                    continue
                cell = copy.deepcopy(cell)
                _set(cell, text)
        cell = copy.deepcopy(cell)
        if cell["cell_type"] == "code":
            cell["outputs"], cell["execution_count"] = [], None
        cells.append(cell)
    missing = [e.id for e in exercises(chapter) if e.id not in graded]
    if missing:
        raise ValueError(f"chapter {chapter}: exercises {', '.join(missing)} have no check cell "
                         "of the form answer_N_K = ... / check(\"N.K\", answer_N_K)")
    assigned = set()
    for cell in cells:
        if cell["cell_type"] == "code":
            assigned |= set(re.findall(r"^\s*num\.(\w+)\s*=", _text(cell), re.M))
    quoted = set()
    for cell in cells:
        if cell["cell_type"] == "markdown":
            quoted |= set(re.findall(r"\{eval\}`num\.(\w+)`", _text(cell)))
    if quoted - assigned:
        raise ValueError(f"chapter {chapter}: the text quotes {sorted(quoted - assigned)[:5]}, which "
                         "only the reference cells computed")
    out = dict(nb)
    out["cells"] = cells
    out["metadata"] = dict(nb.get("metadata", {}))
    out["metadata"]["kernelspec"] = {"display_name": "Python 3", "language": "python", "name": "python3"}
    return out


@contextlib.contextmanager
def _tools_on_path():
    """nbgrader runs ``alembic`` by name when it makes a gradebook: find it beside this Python."""
    old = os.environ.get("PATH", "")
    here = str(Path(sys.executable).parent)
    os.environ["PATH"] = here + (os.pathsep + old if old else "")
    try:
        yield
    finally:
        os.environ["PATH"] = old


def _api(course_dir: Path, timeout_s: int):
    from nbgrader.apps import NbGraderAPI
    from traitlets.config import Config

    c = Config()
    c.CourseDirectory.root = str(course_dir)
    c.CourseDirectory.course_id = "shaketable-lab"
    c.ClearSolutions.code_stub = {"python": ""}
    c.ExecutePreprocessor.timeout = timeout_s
    c.ExecutePreprocessor.kernel_name = "python3"
    c.Execute.timeout = timeout_s
    c.Execute.kernel_name = "python3"
    return NbGraderAPI(config=c)


def _course_dir(course_dir) -> Path:
    if not isinstance(course_dir, (str, os.PathLike)):
        raise TypeError(f"course_dir must be a path, got {course_dir!r}")
    path = Path(course_dir)
    if path.exists() and not path.is_dir():
        raise ValueError(f"course_dir {str(path)!r} exists and is not a folder")
    return path


def release(chapter: int, course_dir, *, timeout_s: int = 600) -> Path:
    """Write chapter's nbgrader source and generate the student release; return the release.

    Parameters
    ----------
    chapter : int
        A chapter with exercises.
    course_dir : path
        The nbgrader course folder (made if missing): ``source/chNN/`` and ``release/chNN/``
        are written there, and nbgrader's ``gradebook.db``.
    timeout_s : int
        Per-cell execution limit nbgrader applies later, when grading.
    """
    course = _course_dir(course_dir)
    name = assignment_name(chapter)
    nb = source_notebook(chapter)
    src = course / "source" / name / f"{name}.ipynb"
    src.parent.mkdir(parents=True, exist_ok=True)
    tmp = src.with_suffix(".ipynb.tmp")
    tmp.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    os.replace(tmp, src)
    with _tools_on_path():
        result = _api(course, timeout_s).generate_assignment(name, force=True, create=True)
    if not result.get("success"):
        raise RuntimeError(f"nbgrader generate_assignment {name} failed: {result.get('error') or result.get('log')}")
    out = course / "release" / name / f"{name}.ipynb"
    if not out.is_file():
        raise RuntimeError(f"nbgrader wrote no release at {out}")
    return out


def grade(chapter: int, course_dir, *, timeout_s: int = 600) -> list[dict]:
    """Autograde every submission of ``chapter``; one row per student.

    Submissions are nbgrader's layout: ``course_dir/submitted/<student>/chNN/chNN.ipynb``.

    Parameters
    ----------
    chapter : int
        The chapter released earlier with :func:`release`.
    course_dir : path
        The nbgrader course folder.
    timeout_s : int
        Per-cell execution limit while grading, s.

    Returns
    -------
    list of dict
        ``{"student": id, "4.1": points, …, "total": points, "max": points}``, sorted by student.
    """
    course = _course_dir(course_dir)
    name = assignment_name(chapter)
    if not (course / "source" / name).is_dir():
        raise ValueError(f"no release of chapter {chapter} in {str(course)!r}: run the release first")
    submitted = sorted(p.parent.parent.name for p in (course / "submitted").glob(f"*/{name}/{name}.ipynb"))
    if not submitted:
        raise ValueError(f"no submissions of {name} under {str(course / 'submitted')!r} "
                         f"(expected submitted/<student>/{name}/{name}.ipynb)")
    api = _api(course, timeout_s)
    for student in submitted:
        with _tools_on_path(), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # nbgrader's own SQLAlchemy session warnings
            result = api.autograde(name, student, force=True, create=True)
        if not result.get("success"):
            raise RuntimeError(f"nbgrader autograde {name} {student} failed: "
                               f"{result.get('error') or result.get('log')}")
    from nbgrader.api import Gradebook

    ids = [e.id for e in exercises(chapter)]
    rows = []
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gb:
        for student in submitted:
            sub = gb.find_submission_notebook(name, name, student)
            by_cell = {g.name: g for g in sub.grades}
            row = {"student": student}
            for ex_id in ids:
                g = by_cell.get("ex-" + ex_id.replace(".", "-"))
                row[ex_id] = float(g.score) if g is not None else 0.0
            row["total"] = float(sum(row[i] for i in ids))
            row["max"] = float(sum(g.max_score for g in sub.grades))
            rows.append(row)
    return rows


def write_grades_csv(rows: list[dict], path) -> Path:
    """Write :func:`grade`'s rows as CSV (one row per student), atomically.

    Parameters
    ----------
    rows : list of dict
        As :func:`grade` returns them.
    path : path
        A regular file to write (replaced whole, never half-written).
    """
    from shaketable_lab.io import check_output_path

    path = check_output_path(path, name="path")
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)
    return path
