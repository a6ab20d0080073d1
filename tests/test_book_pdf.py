"""The printed book (``make pdf``): one PDF with every chapter, its exercises and solutions,
its figures and the paper's numbered equations.

``make test`` builds the PDF before the tests; here ``pdftotext`` and ``pdfimages`` (Debian's
poppler-utils) read it back.
"""

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from browser_support import require

ROOT = Path(__file__).resolve().parent.parent
PDF = ROOT / "_build" / "latex" / "shaketable-lab.pdf"
CHAPTERS = sorted((ROOT / "book").glob("[01][0-9]_*.ipynb"))


@pytest.fixture(scope="module")
def pdf_text():
    require(PDF.is_file(), "the PDF book is missing (make pdf)")
    require(shutil.which("pdftotext") is not None, "pdftotext is missing (apt-get install poppler-utils)")
    out = subprocess.run(["pdftotext", "-layout", str(PDF), "-"], capture_output=True, text=True, check=True)
    return " ".join(out.stdout.split())


def _title(path):
    first = "".join(json.loads(path.read_text())["cells"][0]["source"])
    return re.match(r"#\s+(.+)", first).group(1).strip()


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_every_chapter_is_in_the_pdf(pdf_text, path):
    title = re.sub(r"^\d+\.\s*", "", _title(path))
    words = " ".join(title.split()[:4])
    assert words in pdf_text, f"chapter {path.name} ({words!r}) is not in the PDF"


def test_exercises_solutions_equations_and_no_raw_markup(pdf_text):
    assert "Exercise (4.1 ·" in pdf_text and "Solution to Exercise (4.1 ·" in pdf_text
    for tag in ("(1)", "(7)", "(9)", "(10)"):
        assert tag in pdf_text
    # a role the build did not render (the API pages' docstrings may name the roles in code)
    for raw in (r"\{eval\}`num\.", r"\{glue:", r"\{cite:[tp]\}`[a-z]"):
        assert not re.search(raw, pdf_text), raw


def test_the_pdf_holds_the_figures():
    require(PDF.is_file(), "the PDF book is missing (make pdf)")
    require(shutil.which("pdfimages") is not None, "pdfimages is missing (apt-get install poppler-utils)")
    listing = subprocess.run(["pdfimages", "-list", str(PDF)], capture_output=True, text=True, check=True)
    images = [line for line in listing.stdout.splitlines()[2:] if line.strip()]
    executed = sorted((ROOT / "_build" / "jupyter_execute" / "book").glob("[01][0-9]_*.ipynb"))
    require(len(executed) == len(CHAPTERS), "the executed chapters are missing (make book)")
    figures = sum(1 for nb in executed for cell in json.loads(nb.read_text())["cells"]
                  for out in cell.get("outputs", []) if "image/png" in out.get("data", {}))
    assert figures > 30 and len(images) >= figures, (len(images), figures)
