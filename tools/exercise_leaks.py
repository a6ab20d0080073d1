"""Find checked exercises whose answer is printed on the page before the exercise.

The reference answer of every number (and array) exercise is formatted the ways the book
prints numbers — fixed point with 0–5 decimals and 2–6 significant digits, with and without
its sign — and searched, as a whole number, in what a reader sees above the exercise: the
prose with its quoted numbers, tables, printed outputs and the solutions of earlier exercises.
The value is also searched scaled by 10³, 10⁶, 10⁹, 10⁻³ and 100 (the same answer printed in
mm, µm, nm, as a percentage), in forms of four or more significant digits. A set answer (two or more whole numbers) is searched as the book lists one, "3, 5, 7, 9".
Only forms with three or more significant digits are searched ("2.09", "0.955", "178.1"):
a one- or two-digit number such as "2" or "0.5" occurs on every page for other reasons.

Two sources of "what a reader sees":

* ``--html DIR`` (default ``_build/html``): the built book — what the test reads after
  ``make book``;
* ``--execute``: the chapter notebook run here with nbclient (no book build), the text's
  ``{eval}`num.name``` roles replaced by the values the run computed — for an author
  checking one chapter while editing it.

Usage::

    python tools/exercise_leaks.py 4 7            # chapters 4 and 7 from the built HTML
    python tools/exercise_leaks.py --execute 4    # run chapter 4 and check it

Exit status 0 when no answer is printed before its exercise, 1 otherwise.
"""

from __future__ import annotations

import argparse
import html as _html
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from shaketable_lab.course import CHAPTERS, _answer, exercises  # noqa: E402

_NUM_MARK = "@@shaketable-num@@"


# An answer in metres may be printed in mm, µm or nm, a fraction as a percentage, a current
# in A as mA: the same digits, scaled by a power of ten.
UNIT_SCALES = (1.0, 1e3, 1e6, 1e9, 1e-3, 100.0)


def printed_forms(value) -> set[str]:
    """The ways the book could print ``value`` (in its unit or a decimal multiple of it) that
    are specific enough to search for."""
    v = float(value)
    if v == 0 or not abs(v) < 1e15:
        return set()
    keep = set()
    for scale in UNIT_SCALES:
        # in its own unit three significant digits are specific enough; scaled, four (a dB
        # value 1.25 would otherwise match "125 Hz")
        need = 3 if scale == 1.0 else 4
        for x in (scale * v, scale * abs(v)):
            forms = {f"{x:.{n}f}" for n in range(0, 6)} | {f"{x:.{n}g}" for n in range(2, 7)}
            for s in forms:
                digits = re.sub(r"[^0-9]", "", s.split("e")[0]).lstrip("0")
                if len(digits) >= need:
                    keep.add(s)
    return keep


def _strip_tags(h: str) -> str:
    h = re.sub(r"<(script|style)[^>]*>.*?</\1>", " ", h, flags=re.S)
    h = re.sub(r'<div class="cell_input[^"]*".*?</div>\s*</div>', " ", h, flags=re.S)  # code, not output
    return _html.unescape(re.sub(r"<[^>]+>", " ", h))


def texts_before_exercises_html(chapter: int, html_dir: Path) -> dict[str, str]:
    """{exercise id: the page's text above it}, from the built HTML page."""
    page = next(Path(html_dir).glob(f"book/{chapter:02d}_*.html"), None)
    if page is None:
        raise FileNotFoundError(f"no built page for chapter {chapter} under {html_dir}/book (make book)")
    h = page.read_text(encoding="utf-8")
    main = h[h.index("<main"):] if "<main" in h else h
    out = {}
    for ex in exercises(chapter):
        i = main.find(f'id="{ex.label}"')
        if i < 0:
            raise ValueError(f"chapter {chapter}: no exercise {ex.label} on the page")
        out[ex.id] = _strip_tags(main[:i])
    return out


def _output_text(output) -> str:
    if output.get("output_type") == "stream":
        return output.get("text", "") if isinstance(output.get("text"), str) else "".join(output["text"])
    data = output.get("data", {})
    for mime in ("text/markdown", "text/plain"):
        if mime in data:
            v = data[mime]
            return v if isinstance(v, str) else "".join(v)
    if "text/html" in data:
        v = data["text/html"]
        return _strip_tags(v if isinstance(v, str) else "".join(v))
    return ""


def texts_before_exercises_executed(chapter: int) -> dict[str, str]:
    """{exercise id: the text above it}, from running the chapter notebook here."""
    import nbformat
    from nbclient import NotebookClient

    path = next((ROOT / "book").glob(f"{chapter:02d}_*.ipynb"))
    nb = nbformat.read(path, as_version=4)
    probe = nbformat.v4.new_code_cell(
        "import json as _json\n"
        f"print({_NUM_MARK!r} + _json.dumps({{k: str(v) for k, v in vars(num).items()}}))")
    nb.cells.append(probe)
    NotebookClient(nb, timeout=900, kernel_name="python3",
                   resources={"metadata": {"path": str(ROOT / "book")}}).execute()
    printed = "".join(_output_text(o) for o in nb.cells[-1].outputs)
    values = json.loads(printed.split(_NUM_MARK, 1)[1])
    labels = {ex.label: ex.id for ex in exercises(chapter)}
    out, seen = {}, []
    for cell in nb.cells[:-1]:
        if cell.cell_type == "markdown":
            text = cell.source
            for label, ex_id in labels.items():
                if re.search(rf"^:label: {label}\s*$", text, re.M) and "{exercise}" in text:
                    out[ex_id] = "\n".join(seen)
            text = re.sub(r"\{eval\}`num\.(\w+)`", lambda m: values.get(m.group(1), m.group(0)), text)
            seen.append(text)
        else:
            seen.extend(_output_text(o) for o in cell.get("outputs", []))
    missing = [i for i in labels.values() if i not in out]
    if missing:
        raise ValueError(f"chapter {chapter}: no exercise cell for {missing}")
    return out


def leaks(chapter: int, texts: dict[str, str]) -> list[tuple[str, str, str]]:
    """[(exercise id, printed form, context)] for every answer found before its exercise."""
    import numpy as np

    found = []
    for ex in exercises(chapter):
        if ex.kind == "set":
            ref = sorted(int(k) for k in _answer(ex.id))
            if len(ref) >= 2:  # a set of one is a number the prose uses for other reasons
                joined = ", ".join(map(str, ref))
                m = re.search(r"(?<![\d.,] )(?<![\d.])\{?" + re.escape(joined) + r"\}?(?![\d]|, \d)",
                              texts[ex.id])
                if m:
                    ctx = " ".join(texts[ex.id][max(0, m.start() - 70):m.end() + 20].split())
                    found.append((ex.id, joined, ctx))
            continue
        if ex.kind not in ("number", "array"):
            continue
        ref = _answer(ex.id)
        before = texts[ex.id]
        for v in (np.ravel(np.asarray(ref, dtype=float)) if ex.kind == "array" else [ref]):
            for form in sorted(printed_forms(v), key=len, reverse=True):
                m = re.search(r"(?<![\d.])" + re.escape(form) + r"(?![\d])", before)
                if m:
                    ctx = " ".join(before[max(0, m.start() - 70):m.end() + 20].split())
                    found.append((ex.id, form, ctx))
                    break
            else:
                continue
            break
    return found


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("chapters", nargs="*", type=int, help="chapters (default: all with exercises)")
    ap.add_argument("--html", default=str(ROOT / "_build" / "html"), help="built book (default _build/html)")
    ap.add_argument("--execute", action="store_true", help="run the notebooks here instead of reading the HTML")
    a = ap.parse_args(argv)
    bad = 0
    for chapter in a.chapters or CHAPTERS:
        texts = (texts_before_exercises_executed(chapter) if a.execute
                 else texts_before_exercises_html(chapter, Path(a.html)))
        for ex_id, form, ctx in leaks(chapter, texts):
            bad += 1
            print(f"{ex_id}: its answer {form} is printed before it: …{ctx}…")
    print(f"{bad} exercise(s) with the answer printed before them")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
