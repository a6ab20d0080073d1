"""The book's exercises: reference answers, and a ``check`` a student calls in the notebook.

Each exercise of chapters 1–10 is registered once, in ``course/chNN.py``,
with a function that *computes* its reference answer from the library (no
number is typed in).  The same registry drives three things, so they cannot
drift apart:

* :func:`check` — in JupyterLab the student passes an answer and is told
  right or wrong, and why, without being shown the reference;
* the worked solutions — a hidden cell of the chapter reads the references
  through the private ``course._solutions.reference_answers`` and the text
  quotes them with MyST's ``{eval}`` role (shown in JupyterLab and in the HTML);
* ``tests/test_course.py`` — every reference passes its own check, and a
  perturbed one fails it.

A chapter module registers an exercise with the :func:`exercise` decorator::

    @exercise("4.2", title="Stick threshold", unit="A", rtol=0.01,
              hint="At the stick instant the drive is F_c - K_f A w^2.")
    def _stick_threshold():
        return theory.stick_threshold_a()

and the notebook says ``check("4.2", my_value)``.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

__all__ = ["Exercise", "CheckResult", "exercise", "exercises", "check", "cite", "CHAPTERS"]

CHAPTERS = tuple(range(1, 15))
"""Chapters whose exercises are registered here (every chapter, the lab included)."""

KINDS = ("number", "array", "set", "choice", "bool")
TIERS = ("understand", "implement", "design")
"""What an exercise asks: a number from a formula; an algorithm written once; a choice made
against a specification (a filter for a noise spec, a sample rate for a margin, …)."""

_REGISTRY: dict[str, "Exercise"] = {}
_CACHE: dict[str, object] = {}


@dataclass(frozen=True)
class Exercise:
    """One exercise with a checkable answer.

    Attributes
    ----------
    id : str
        ``"chapter.number"``, e.g. ``"4.3"``; the book labels it ``ex-4-3``.
    title : str
        Short title, as in the book.
    compute : callable
        Returns the reference answer (computed by the library, cached).
    kind : str
        ``"number"`` (a float within ``rtol``/``atol``), ``"array"`` (element
        by element), ``"set"`` (of whole numbers, order free), ``"choice"``
        (one of ``choices``, case-insensitive) or ``"bool"``.
    unit : str
        Unit the answer is expected in (``""`` if dimensionless).
    rtol, atol : float
        Tolerances of a number or array answer.
    hint : str
        Said when the answer is wrong: an idea to follow, not the call that computes it.
    choices : tuple of str
        The allowed answers of a ``"choice"`` exercise.
    tier : str
        One of :data:`TIERS`; the chapter's title of the exercise says it too
        (``4.1 · Understand · …``).
    slips : tuple of (str, callable)
        Answers a student reaches by a known wrong route (the continuous loop where the
        sampled one is asked, the amplitude where the peak-to-peak is asked): each is a
        message and a function computing that wrong answer.  :func:`check` names the slip
        when an answer matches one.
    """

    id: str
    title: str
    compute: Callable[[], object] = field(repr=False)
    kind: str = "number"
    unit: str = ""
    rtol: float = 0.02
    atol: float = 0.0
    hint: str = ""
    choices: tuple = ()
    slips: tuple = field(default=(), repr=False)
    tier: str = "understand"

    @property
    def label(self) -> str:
        """The book's label of the exercise (``ex-4-3`` for ``"4.3"``)."""
        return "ex-" + self.id.replace(".", "-")

    @property
    def chapter(self) -> int:
        """The chapter number."""
        return int(self.id.split(".")[0])


def exercise(id: str, *, title: str, kind: str = "number", unit: str = "", rtol: float = 0.02,
             atol: float = 0.0, hint: str = "", choices=(), slips=None, tier: str = "understand"):
    """Decorator registering ``compute`` as the reference answer of exercise ``id``.

    Parameters
    ----------
    id : str
        ``"chapter.number"``.
    title, kind, unit, rtol, atol, hint, choices, tier
        As the attributes of :class:`Exercise`.
    slips : dict of str to callable, optional
        Known wrong routes: message → function computing the answer that route gives.
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
    if tier not in TIERS:
        raise ValueError(f"tier must be one of {', '.join(TIERS)}, got {tier!r}")
    if kind == "choice" and not choices:
        raise ValueError("a 'choice' exercise needs its choices")
    if rtol < 0 or atol < 0:
        raise ValueError("rtol and atol must be >= 0")

    def register(compute):
        if id in _REGISTRY:
            raise ValueError(f"exercise {id} is registered twice")
        _REGISTRY[id] = Exercise(id, title, compute, kind, unit, float(rtol), float(atol), hint,
                                 tuple(str(c).lower() for c in choices),
                                 tuple((slips or {}).items()), tier)
        return compute

    return register


def _load(chapter: int) -> None:
    importlib.import_module(f"{__name__}.ch{chapter:02d}")


def _get(exercise_id) -> Exercise:
    if not isinstance(exercise_id, str):
        raise TypeError(f"exercise_id must be a string such as '4.3', got {exercise_id!r}")
    try:
        chapter = int(exercise_id.split(".")[0])
    except ValueError:
        raise ValueError(f"exercise_id must look like '4.3', got {exercise_id!r}") from None
    if chapter in CHAPTERS:
        _load(chapter)
    if exercise_id not in _REGISTRY:
        known = ", ".join(e.id for e in exercises(chapter)) if chapter in CHAPTERS else "none"
        raise ValueError(f"no exercise {exercise_id!r}; chapter {chapter} has: {known}")
    return _REGISTRY[exercise_id]


def exercises(chapter: int | None = None) -> list[Exercise]:
    """The registered exercises of one chapter (or of all), in order.

    Parameters
    ----------
    chapter : int or None
        Chapter number, or ``None`` for every chapter.
    """
    for c in (CHAPTERS if chapter is None else (chapter,)):
        if c not in CHAPTERS:
            raise ValueError(f"chapter must be one of {', '.join(map(str, CHAPTERS))}, got {c!r}")
        _load(c)
    found = [e for e in _REGISTRY.values() if chapter is None or e.chapter == chapter]
    return sorted(found, key=lambda e: tuple(int(p) for p in e.id.split(".")))


def _answer(exercise_id: str):
    """The reference answer of an exercise (computed once, then cached).

    Private: the book's hidden solution cells and the tests read it; a student's
    route to an answer is :func:`check`.

    Parameters
    ----------
    exercise_id : str
        ``"chapter.number"``.
    """
    ex = _get(exercise_id)
    if ex.id not in _CACHE:
        _CACHE[ex.id] = ex.compute()
    return _CACHE[ex.id]


@dataclass(frozen=True)
class CheckResult:
    """The verdict of :func:`check`; true when the answer is right.

    Attributes
    ----------
    exercise_id : str
    correct : bool
    message : str
        What the student sees (never the reference answer itself).
    """

    exercise_id: str
    correct: bool
    message: str

    def __bool__(self) -> bool:
        return self.correct

    def __repr__(self) -> str:
        return self.message

    def _repr_markdown_(self) -> str:
        return self.message


def _as_float(value):
    if isinstance(value, bool) or isinstance(value, (str, bytes)):
        return None
    try:
        out = float(value)
    except (TypeError, ValueError):
        return None
    return out if math.isfinite(out) else None


# Factors a right computation is often off by, with what they usually mean.  A number that
# matches the reference times one of them (within the tolerance) is that slip.
_FACTOR_SLIPS = (
    (2 * math.pi, "a factor 2π: hertz and radians per second mixed up (ω = 2π·f)?"),
    (180 / math.pi, "a factor 180/π: degrees and radians mixed up?"),
    (1e3, "a factor 1000: check the unit"),
    (1e6, "a factor 10⁶: check the unit"),
    (100.0, "a factor 100: a percentage and a fraction mixed up?"),
)


def _close(v: float, target: float, ex: Exercise) -> bool:
    return abs(v - target) <= ex.atol + ex.rtol * abs(target)


def _number_slip(ex: Exercise, v: float, ref: float) -> str | None:
    """Name the slip that turns the reference into ``v``, or None: a plain miss."""
    if ref != 0 and _close(v, -ref, ex):
        return "the sign is wrong"
    for factor, what in _FACTOR_SLIPS:
        for scaled, sign in ((ref * factor, 1), (ref / factor, 1), (-ref * factor, -1), (-ref / factor, -1)):
            # relative only: an absolute tolerance would call a near-zero miss a slip
            if ref != 0 and abs(v - scaled) <= max(ex.rtol, 0.005) * abs(scaled):
                return what + ("; and the sign is wrong" if sign < 0 else "")
    return None


def _tolerance_text(ex: Exercise, ref: float) -> str:
    """What the check accepts, in words (no number that depends on the reference)."""
    if ex.rtol == 0 and ex.atol < 0.5 and float(ref).is_integer():
        return "a whole number is asked"
    if ex.rtol == 0:
        return f"the check accepts {ex.atol:g}{(' ' + ex.unit) if ex.unit else ''} either side"
    return f"the check accepts {100 * ex.rtol:g} % either side"


def _verdict(ex: Exercise, value, ref) -> tuple[bool, str]:
    """(right?, why not) — never the direction of a plain miss, never a count of what is missing."""
    unit = f" {ex.unit}" if ex.unit else ""
    if ex.kind == "number":
        v = _as_float(value)
        if v is None:
            return False, f"expected one finite number{(' in' + unit) if unit else ''}, got {value!r}"
        if _close(v, float(ref), ex):
            return True, ""
        for message, wrong_route in ex.slips:
            alt = _as_float(wrong_route())
            if alt is not None and _close(v, alt, ex):
                return False, f"{v:.4g}{unit} is the answer of another question: {message}"
        slip = _number_slip(ex, v, float(ref))
        if slip:
            return False, f"{v:.4g}{unit} is off by {slip}" if slip.startswith("a factor") \
                else f"{v:.4g}{unit}: {slip}"
        return False, f"{v:.4g}{unit} is not it ({_tolerance_text(ex, float(ref))})"
    if ex.kind == "array":
        try:
            a = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            return False, f"expected a sequence of numbers, got {value!r}"
        ref_a = np.asarray(ref, dtype=float)
        if a.shape != ref_a.shape:
            return False, f"expected {ref_a.size} values (shape {ref_a.shape}), got shape {a.shape}"
        close = np.isclose(a, ref_a, rtol=ex.rtol, atol=ex.atol)
        if np.all(close):
            return True, ""
        for factor, what in ((-1.0, "the sign is wrong"),) + tuple(
                (f, w) for f, w in _FACTOR_SLIPS) + tuple((1 / f, w) for f, w in _FACTOR_SLIPS):
            if np.all(np.isclose(a, ref_a * factor, rtol=ex.rtol, atol=ex.atol)) and np.any(ref_a != 0):
                return False, f"every entry is off by {what}" if what.startswith("a factor") else what
        bad = [str(i) for i in np.nonzero(~close.ravel())[0][:5]]
        return False, f"entries at positions {', '.join(bad)} are not right"
    if ex.kind == "set":
        try:
            got = {int(v) for v in value}
        except (TypeError, ValueError):
            return False, f"expected a set of whole numbers, got {value!r}"
        return got == set(ref), "that is not the set"
    if ex.kind == "choice":
        if not isinstance(value, str) or value.strip().lower() not in ex.choices:
            return False, f"answer one of {', '.join(repr(c) for c in ex.choices)}"
        return value.strip().lower() == str(ref).lower(), "that is not the one"
    # bool
    if not isinstance(value, (bool, np.bool_)):
        return False, f"answer True or False, got {value!r}"
    return bool(value) == bool(ref), "that is not it"


_MISSING = object()


def check(exercise_id: str, value=_MISSING) -> CheckResult:
    """Check an answer to an exercise; says right or wrong and why, not the answer.

    Parameters
    ----------
    exercise_id : str
        ``"chapter.number"``, as printed under the exercise (e.g. ``"4.3"``).
    value
        Your answer, in the unit the exercise asks for.

    Returns
    -------
    CheckResult
        True when right; displays its message in a notebook.
    """
    ex = _get(exercise_id)
    if value is _MISSING:
        return CheckResult(ex.id, False, f"Exercise {ex.id}: give your answer after the id, "
                           f"check(\"{ex.id}\", your_answer)"
                           + (f", in {ex.unit}" if ex.unit else "") + ".")
    if value is Ellipsis:
        return CheckResult(ex.id, False, f"… Exercise {ex.id}: replace the ... with your answer"
                           + (f" (in {ex.unit})" if ex.unit else "") + ", then run the cell.")
    ok, why = _verdict(ex, value, _answer(exercise_id))
    if ok:
        tol = ""
        if ex.kind in ("number", "array") and ex.rtol:
            tol = f" (within {100 * ex.rtol:g} %)"
        return CheckResult(ex.id, True, f"✓ Exercise {ex.id}: right{tol}.")
    hint = f" Hint: {ex.hint}" if ex.hint else ""
    end = "" if why.endswith("?") else "."
    return CheckResult(ex.id, False, f"✗ Exercise {ex.id}: not yet — {why}{end}{hint}")


# light: pybtex is imported on first use
from shaketable_lab.course.citations import cite  # noqa: E402
