"""The exercise registry: every reference passes its own check and a wrong answer fails it."""

import json
import pathlib
import re

import numpy as np
import pytest

from shaketable_lab import course
from shaketable_lab.course import _answer as answer
from shaketable_lab.course import check, exercises

BOOK = pathlib.Path(__file__).resolve().parents[1] / "book"
ALL = exercises()


def _wrong(ex, ref):
    """An answer that must be judged wrong: outside the tolerance, or another choice."""
    if ex.kind == "number":
        return float(ref) * (1 + 3 * ex.rtol) + 3 * ex.atol + (1.0 if ref == 0 else 0.0)
    if ex.kind == "array":
        a = np.array(ref, dtype=float)
        a.flat[0] = a.flat[0] * (1 + 3 * ex.rtol) + 3 * ex.atol + (1.0 if a.flat[0] == 0 else 0.0)
        return a
    if ex.kind == "set":
        return set(ref) ^ {max(set(ref) | {0}) + 1}
    if ex.kind == "choice":
        return next(c for c in ex.choices if c != str(ref).lower())
    return not bool(ref)


@pytest.mark.parametrize("ex", ALL, ids=lambda e: e.id)
def test_reference_answer_passes_its_check(ex):
    assert check(ex.id, answer(ex.id)).correct


@pytest.mark.parametrize("ex", ALL, ids=lambda e: e.id)
def test_wrong_answer_fails_without_revealing_the_reference(ex):
    ref = answer(ex.id)
    verdict = check(ex.id, _wrong(ex, ref))
    assert not verdict.correct
    for word in ("too high", "too low", "too large", "too small", "missing", "should not be there"):
        assert word not in verdict.message
    if ex.kind == "number":
        shown = set(re.findall(r"\d[\d.eE+-]*", verdict.message))
        shown -= {f"{float(_wrong(ex, ref)):.4g}", ex.id, f"{100 * ex.rtol:g}"}  # echo, id, tolerance
        shown -= set(re.findall(r"\d[\d.eE+-]*", ex.hint))  # the hint is static text
        assert f"{float(ref):.4g}" not in shown and f"{float(ref):.3g}" not in shown


def test_check_messages_for_bad_input():
    first = ALL[0]
    assert "expected" in check(first.id, "abc").message or first.kind != "number"
    with pytest.raises(ValueError, match="no exercise"):
        check("4.99", 1.0)
    with pytest.raises(TypeError, match="exercise_id"):
        check(4.1, 1.0)


def _notebook_exercise_labels(chapter):
    path = next(BOOK.glob(f"{chapter:02d}_*.ipynb"))
    text = "".join("".join(c["source"]) for c in json.loads(path.read_text())["cells"]
                   if c["cell_type"] == "markdown")
    return re.findall(r":label: (ex-\d+-\d+)", text)


@pytest.mark.parametrize("chapter", course.CHAPTERS)
def test_every_registered_exercise_is_in_its_chapter(chapter):
    labels = set(_notebook_exercise_labels(chapter))
    for ex in exercises(chapter):
        assert ex.label in labels, f"{ex.id} is registered but chapter {chapter} has no {ex.label}"


def test_placeholder_and_kinds_give_guidance():
    first = ALL[0]
    verdict = check(first.id, ...)
    assert not verdict.correct and "replace the ..." in verdict.message
    choice = next(e for e in ALL if e.kind == "choice")
    assert "answer one of" in check(choice.id, "none of them").message
    assert check(choice.id, str(answer(choice.id)).upper()).correct  # case-insensitive


NUMBERS = [e for e in ALL if e.kind == "number" and float(answer(e.id)) != 0]


def _miss(ex, ref, side):
    """A plain miss on one side: outside the tolerance, no factor slip."""
    return float(ref) * (1 + side * (3 * ex.rtol + 0.05)) + side * 3 * ex.atol * np.sign(float(ref))


@pytest.mark.parametrize("ex", NUMBERS, ids=lambda e: e.id)
def test_a_plain_miss_reads_the_same_on_either_side(ex):
    """No direction: the message for a miss above and below differs only in the number echoed."""
    ref = answer(ex.id)
    above, below = _miss(ex, ref, +1), _miss(ex, ref, -1)
    m_above = check(ex.id, above).message.replace(f"{above:.4g}", "<v>")
    m_below = check(ex.id, below).message.replace(f"{below:.4g}", "<v>")
    assert m_above == m_below


@pytest.mark.parametrize("factor, word", [(2 * np.pi, "2π"), (1 / (2 * np.pi), "2π"), (1e3, "1000"),
                                          (1e-3, "1000"), (-1.0, "sign"), (180 / np.pi, "degrees")])
def test_check_names_the_usual_slips(factor, word):
    ex = next(e for e in NUMBERS if e.id == "4.1")
    verdict = check(ex.id, float(answer(ex.id)) * factor)
    assert not verdict.correct and word in verdict.message, verdict.message


def test_a_set_answer_does_not_say_how_many_are_missing():
    ex = next(e for e in ALL if e.kind == "set")
    ref = set(answer(ex.id))
    partial = check(ex.id, set(list(ref)[:-1])).message
    extra = check(ex.id, ref | {max(ref) + 2}).message
    assert partial.replace(repr(set(list(ref)[:-1])), "") == extra.replace(repr(ref | {max(ref) + 2}), "")
    assert not any(ch.isdigit() for ch in partial.split("—", 1)[1].split("Hint:")[0])


def test_check_without_an_answer_says_how_to_give_one():
    verdict = check("4.1")
    assert not verdict.correct and 'check("4.1", your_answer)' in verdict.message


def test_reference_answers_are_not_public_api():
    assert "answer" not in course.__all__ and not hasattr(course, "answer")
    assert "glue_answers" not in course.__all__
