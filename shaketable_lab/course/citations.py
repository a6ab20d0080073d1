"""Citations a chapter writes once and a reader sees in JupyterLab and in the HTML book.

A chapter cites with MyST's ``{eval}`` role: ``{eval}`cite.t("karnopp1985")```
(textual, "Karnopp (1985)") or ``{eval}`cite.p("tustin1947", "gelb1968")```
(parenthetical, "(Tustin, 1947; Gelb and Vander Velde, 1968)").  In JupyterLab
the kernel answers with that text, taken from ``book/references.bib``; in the
book build (``tools/book_html.py`` sets ``SHAKETABLE_LAB_BOOK_BUILD``) the same
call answers with a sphinxcontrib-bibtex role, so the HTML and the PDF link each
citation to the bibliography.  ``{cite}`` itself stays raw in JupyterLab, which
has no bibliography: that is why the chapters do not use it.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

__all__ = ["Citation", "cite", "BUILD_ENV", "bibliography_path"]

BUILD_ENV = "SHAKETABLE_LAB_BOOK_BUILD"
"""Set (to any non-empty value) in the environment of the book build's kernels."""


def bibliography_path() -> Path:
    """The book's ``references.bib`` (beside the chapters, in the repository)."""
    return Path(__file__).resolve().parents[2] / "book" / "references.bib"


@lru_cache(maxsize=1)
def _entries() -> dict:
    from pybtex.database import parse_file  # sphinxcontrib-bibtex's own parser

    path = bibliography_path()
    if not path.is_file():
        raise FileNotFoundError(f"the book's bibliography is not at {path}")
    return parse_file(str(path), bib_format="bibtex").entries


def _last_names(entry) -> list[str]:
    people = entry.persons.get("author") or entry.persons.get("editor") or []
    names = []
    for person in people:
        last = " ".join(person.prelast_names + person.last_names).replace("{", "").replace("}", "")
        names.append(last)
    if not names:  # an organisation as author, written in braces
        org = entry.fields.get("author") or entry.fields.get("organization") or entry.fields.get("title", "?")
        names = [org.replace("{", "").replace("}", "")]
    return names


def _author_text(entry) -> str:
    names = _last_names(entry)
    if len(names) == 1:
        return names[0]
    if len(names) == 2:
        return f"{names[0]} and {names[1]}"
    return f"{names[0]} et al."


class Citation:
    """One or more bibliography keys, shown as author–year text or as the build's cite role.

    Parameters
    ----------
    keys : tuple of str
        Keys of ``book/references.bib``.
    textual : bool
        "Author (year)" when true, "(Author, year)" when false.
    """

    def __init__(self, keys: tuple[str, ...], textual: bool):
        if not keys:
            raise ValueError("cite needs at least one bibliography key, e.g. cite.t('karnopp1985')")
        entries = _entries()
        for key in keys:
            if not isinstance(key, str):
                raise TypeError(f"a bibliography key must be a string, got {key!r}")
            if key not in entries:
                raise ValueError(f"no entry {key!r} in {bibliography_path().name}")
        self.keys = tuple(keys)
        self.textual = bool(textual)

    def text(self) -> str:
        """The citation as plain text: "Karnopp (1985)" or "(Karnopp, 1985; …)"."""
        entries = _entries()
        parts = []
        for key in self.keys:
            e = entries[key]
            year = e.fields.get("year", "n.d.")
            parts.append(f"{_author_text(e)} ({year})" if self.textual else f"{_author_text(e)}, {year}")
        if self.textual:
            return "; ".join(parts)
        return "(" + "; ".join(parts) + ")"

    def role(self) -> str:
        """The sphinxcontrib-bibtex role the book build renders."""
        return "{cite:" + ("t" if self.textual else "p") + "}`" + ",".join(self.keys) + "`"

    def _repr_mimebundle_(self, include=None, exclude=None):
        bundle = {"text/plain": self.text()}
        if os.environ.get(BUILD_ENV):
            bundle["text/markdown"] = self.role()
        return bundle

    def __repr__(self) -> str:
        return self.text()


class _Cite:
    """``cite.t(*keys)`` textual, ``cite.p(*keys)`` parenthetical, ``cite(*keys)`` = ``cite.p``."""

    def t(self, *keys: str) -> Citation:
        return Citation(keys, textual=True)

    def p(self, *keys: str) -> Citation:
        return Citation(keys, textual=False)

    def __call__(self, *keys: str) -> Citation:
        return self.p(*keys)

    def __repr__(self) -> str:
        return "cite — cite.t('key') for 'Author (year)', cite.p('key') for '(Author, year)'"


cite = _Cite()
