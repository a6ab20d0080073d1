"""The instructor's tables come from the chapters: outcomes, exercises and tiers."""

import pytest

from shaketable_lab.course import TIERS, exercises
from shaketable_lab.course.syllabus import NEEDS, SETTINGS, outline


def test_every_chapter_has_its_goals_and_title():
    chapters = outline()
    assert [c.number for c in chapters] == list(range(1, 15))
    for c in chapters:
        assert c.title and len(c.goals) >= 3, (c.number, c.goals)
        assert not any(g.startswith("-") or "\n" in g for g in c.goals)


def test_every_registered_exercise_is_in_the_outline_as_checked():
    by_id = {e.id: e for c in outline() for e in c.exercises}
    for ex in exercises():
        assert by_id[ex.id].checked and by_id[ex.id].tier == ex.tier, ex.id
    assert set(SETTINGS) == set(TIERS)
    assert {c.needs() for c in outline()} <= set(NEEDS.values())


def test_a_title_with_an_unknown_tier_is_refused(tmp_path, monkeypatch):
    import json

    from shaketable_lab.course import syllabus

    nb = {"cells": [{"cell_type": "markdown", "metadata": {},
                     "source": "# 1. X\n\n```{exercise} 1.1 · Easy · A title\n:label: ex-1-1\n```"}]}
    (tmp_path / "01_x.ipynb").write_text(json.dumps(nb))
    monkeypatch.setattr(syllabus, "BOOK", tmp_path)
    with pytest.raises(ValueError, match="tier 'Easy'"):
        syllabus.outline()
