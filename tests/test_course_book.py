"""The exercises as the book shows them: tiers, the id check takes, no answer printed before.

The answer test reads the built HTML book (``make book`` runs before the tests); every
checked exercise's reference, printed the ways the book prints numbers
(``tools/exercise_leaks.py``), must not appear on the page above the exercise — not in the
prose, a table, an output or an earlier solution.
"""

import json
import re
import sys
from pathlib import Path

import pytest
from browser_support import require

from shaketable_lab.course import CHAPTERS, TIERS, exercises

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import check_eval_order  # noqa: E402
import exercise_leaks  # noqa: E402

HTML = ROOT / "_build" / "html"
NOTEBOOKS = sorted((ROOT / "book").glob("[01][0-9]_*.ipynb"))
TITLE = re.compile(r"^`{3,}\{exercise\} (?P<id>\d+\.\d+) · (?P<tier>[A-Z][a-z]+) · \S", re.M)


def _markdown(chapter):
    path = next((ROOT / "book").glob(f"{chapter:02d}_*.ipynb"))
    return "\n".join("".join(c["source"]) for c in json.loads(path.read_text())["cells"]
                     if c["cell_type"] == "markdown")


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_every_exercise_title_carries_its_id_and_tier(chapter):
    text = _markdown(chapter)
    heads = re.findall(r"^`{3,}\{exercise\}.*$", text, re.M)
    titled = TITLE.findall(text)
    assert len(titled) == len(heads), [h for h in heads if not TITLE.match(h)]
    for ex_id, tier in titled:
        assert ex_id.split(".")[0] == str(chapter) and tier.lower() in TIERS, (ex_id, tier)
    labels = re.findall(r":label: ex-(\d+)-(\d+)\n:nonumber:", text)
    assert [f"{a}.{b}" for a, b in labels] == [i for i, _ in titled]
    for ex in exercises(chapter):  # the registry says the same tier as the page
        assert (ex.id, ex.tier.capitalize()) in titled, ex.id


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_every_chapter_has_the_three_tiers_and_two_design_exercises(chapter):
    tiers = [t.lower() for _, t in TITLE.findall(_markdown(chapter))]
    assert tiers.count("understand") >= 1 and tiers.count("implement") >= 1, tiers
    assert tiers.count("design") >= 2, tiers
    checked_design = [e for e in exercises(chapter) if e.tier == "design"]
    assert len(checked_design) >= 2, "the design exercises must be checked"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_quoted_number_is_computed_above_it(path):
    assert check_eval_order.problems(path) == []


def test_the_order_check_sees_a_number_quoted_before_it_is_computed(tmp_path):
    nb = {"cells": [{"cell_type": "markdown", "metadata": {}, "source": "It is {eval}`num.x` A."},
                    {"cell_type": "code", "metadata": {"tags": ["remove-cell"]}, "source": "num.x = '1'",
                     "outputs": [], "execution_count": None}]}
    bad = tmp_path / "bad.ipynb"
    bad.write_text(json.dumps(nb))
    found = check_eval_order.problems(bad)
    assert any("no cell above" in p for p in found) and any("remove-cell" in p for p in found)


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_no_checked_answer_is_printed_before_its_exercise(chapter):
    require((HTML / "book").is_dir(), "the built book is missing (make book)")
    texts = exercise_leaks.texts_before_exercises_html(chapter, HTML)
    assert exercise_leaks.leaks(chapter, texts) == []


def test_the_leak_finder_finds_a_printed_answer():
    from shaketable_lab.course import _answer

    ex = exercises(4)[0]
    ref = float(_answer(ex.id))
    texts = {e.id: "" for e in exercises(4)}
    texts[ex.id] = f"the table shows {ref:.3f} A"
    assert [f[0] for f in exercise_leaks.leaks(4, texts)] == [ex.id]
    texts[ex.id] = f"the table shows {ref * 1e3:.1f} mA"  # the same answer in another unit
    assert [f[0] for f in exercise_leaks.leaks(4, texts)] == [ex.id]
    texts[ex.id] = f"the table shows {ref * 1.1:.3f} A"
    assert exercise_leaks.leaks(4, texts) == []


def test_the_leak_finder_finds_a_printed_set_answer():
    from shaketable_lab.course import _answer

    ex = next(e for e in exercises() if e.kind == "set")
    chapter = int(ex.id.split(".")[0])
    listed = ", ".join(map(str, sorted(_answer(ex.id))))
    texts = {e.id: "" for e in exercises(chapter)}
    texts[ex.id] = f"the significant harmonics: {listed}."
    assert [f[0] for f in exercise_leaks.leaks(chapter, texts)] == [ex.id]
    texts[ex.id] = f"the significant harmonics: 1, {listed}, 12."  # a longer list is another answer
    assert exercise_leaks.leaks(chapter, texts) == []
