"""The reference answers as the worked solutions quote them (private: the book's hidden cells).

A student reaches an answer through :func:`shaketable_lab.course.check`; the
chapter's hidden cell reads the references here so that its worked solutions
quote the same numbers the check compares with.  The student release of a
chapter (``shaketable-lab course release``) drops those cells with the solutions.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.course import _answer, exercises

__all__ = ["reference_answers", "reference"]


def reference_answers(chapter: int) -> dict:
    """Exercise id → reference, ready to format: a float, a list (arrays), "3, 5, 7" (sets), a str."""
    out = {}
    for ex in exercises(chapter):
        ref = _answer(ex.id)
        if ex.kind == "set":
            ref = ", ".join(str(k) for k in sorted(ref))
        elif ex.kind == "array":
            ref = np.asarray(ref).tolist()
        elif ex.kind == "number":
            ref = float(ref)
        out[ex.id] = ref
    return out


def reference(exercise_id: str):
    """The raw reference answer of one exercise (for a worked solution that quotes a part of it)."""
    return _answer(exercise_id)
