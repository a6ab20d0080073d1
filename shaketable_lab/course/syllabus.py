"""The course at a glance, read from the chapters themselves: outcomes, exercises, tiers.

The instructor's page of the book (``book/instructors_guide.ipynb``) shows these tables, so
they cannot drift from the chapters: the learning outcomes are each chapter's "Learning
goals" box, the exercises are its ``{exercise}`` blocks (``4.1 · Design · title``), and
whether an exercise is checked comes from the registry that drives ``check``.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

from shaketable_lab.course import TIERS, exercises

__all__ = ["ChapterOutline", "ExerciseOutline", "outline", "SETTINGS", "NEEDS"]

BOOK = Path(__file__).resolve().parents[2] / "book"
_EXERCISE = re.compile(r"^`{3,}\{exercise\} (?P<id>\d+\.\d+) · (?P<tier>[A-Z][a-z]+) · (?P<title>.+)$", re.M)

SETTINGS = {
    "understand": "homework; exam (a formula and a number)",
    "implement": "homework; lab session (about 30 min of code in JupyterLab)",
    "design": "lab session; project (simulations to run and a choice to defend)",
}
"""Where each tier suits a course best (a suggestion the instructor's page states as one)."""

NEEDS = {
    "default": "JupyterLab with this package",
    13: "JupyterLab; a real table can replace the Shake Table II–class twin",
    14: "JupyterLab; a real table's exported records can replace the synthetic ones",
}
"""What the exercises of a chapter need to be done."""


@dataclass(frozen=True)
class ExerciseOutline:
    """One exercise as the chapter titles it.

    Attributes
    ----------
    id : str
        ``"4.1"``.
    tier : str
        One of ``TIERS``.
    title : str
        The title after the tier.
    checked : bool
        Whether ``check`` knows its answer.
    """

    id: str
    tier: str
    title: str
    checked: bool


@dataclass(frozen=True)
class ChapterOutline:
    """A chapter: its number, title, learning goals and exercises.

    Attributes
    ----------
    number : int
    title : str
        Without the chapter number.
    goals : tuple of str
        The "Learning goals" box, one item each.
    exercises : tuple of ExerciseOutline
        In page order.
    """

    number: int
    title: str
    goals: tuple[str, ...]
    exercises: tuple[ExerciseOutline, ...]

    def needs(self) -> str:
        """What this chapter's exercises need."""
        return NEEDS.get(self.number, NEEDS["default"])


def _markdown(path: Path) -> str:
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    return "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")


def _goals(text: str) -> tuple[str, ...]:
    box = re.search(r":::\{admonition\} Learning goals\n(.*?)\n:::", text, re.S)
    if not box:
        return ()
    items, current = [], None
    for line in box.group(1).splitlines():
        if line.startswith("- "):
            current = [line[2:].strip()]
            items.append(current)
        elif current is not None and line.startswith("  "):
            current.append(line.strip())
    return tuple(" ".join(i).rstrip(";.") for i in items)


def outline() -> list[ChapterOutline]:
    """Every chapter of the book, in order."""
    out = []
    for path in sorted(BOOK.glob("[01][0-9]_*.ipynb")):
        number = int(path.name[:2])
        text = _markdown(path)
        title = re.search(r"^#\s+(?:\d+\.\s*)?(.+)$", text, re.M).group(1).strip()
        checked = set()
        try:
            checked = {e.id for e in exercises(number)}
        except ValueError:  # a chapter that registers none
            pass
        items = []
        for m in _EXERCISE.finditer(text):
            tier = m.group("tier").lower()
            if tier not in TIERS:
                raise ValueError(f"{path.name}: exercise {m.group('id')} has tier {m.group('tier')!r}; "
                                 f"allowed: {', '.join(TIERS)}")
            items.append(ExerciseOutline(m.group("id"), tier, m.group("title").strip(), m.group("id") in checked))
        out.append(ChapterOutline(number, title, _goals(text), tuple(items)))
    return out
