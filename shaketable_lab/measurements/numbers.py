"""How a text export writes its numbers: the decimal mark and the digit grouping.

A German spreadsheet writes ``1.234,5`` (grouping ``.``, decimal ``,``), an English one
``1,234.5``; a lone ``12.345`` or ``20,123`` is either reading.  :func:`number_format`
decides from a large sample of the body — every field of the first rows, not the first row
alone — what each mark must be, and refuses a file where both readings stay possible or that
mixes decimal points and decimal commas, naming the fields that show it.

Evidence, per field (a sign and an exponent allowed):

* a mark followed by other than three digits (``7,37``, ``12.3456``), or a leading zero
  before it (``0,001``), or an exponent (``1.5e-3``): that mark is the decimal mark;
* one mark repeated (``1.234.567``) or both marks (``1.234,5``): grouping and decimal;
* ``d,ddd`` / ``d.ddd`` with a first group of 1–3 digits not starting with 0: either reading.
"""

from __future__ import annotations

import csv
import re

__all__ = ["NumberFormat", "number_format", "SAMPLE_LINES"]

SAMPLE_LINES = 20_000
"""How many body lines are looked at (at most; fewer in a short file)."""

_SAMPLE_BYTES = 4 << 20

_EXP = r"(?:[eE][+-]?\d+)?"


def _decimal_evidence(m: str) -> re.Pattern:
    """A field with one mark ``m`` that can only be a decimal mark."""
    e = re.escape(m)
    return re.compile(rf"^[+-]?(?:\d*{e}(?:\d{{1,2}}|\d{{4,}}){_EXP}|0?{e}\d+{_EXP}|\d*{e}\d+[eE][+-]?\d+"
                      rf"|\d{{4,}}{e}\d+{_EXP}|0\d+{e}\d+{_EXP})$", re.M)


_DECIMAL = {m: _decimal_evidence(m) for m in ".,"}
_AMBIGUOUS = {m: re.compile(rf"^[+-]?[1-9]\d{{0,2}}{re.escape(m)}\d{{3}}$", re.M) for m in ".,"}
_GROUPED_INT = {m: re.compile(rf"^[+-]?[1-9]\d{{0,2}}(?:{re.escape(m)}\d{{3}}){{2,}}$", re.M) for m in ".,"}
_GROUPED_DEC = {  # grouping mark g, decimal mark d
    (g, d): re.compile(rf"^[+-]?[1-9]\d{{0,2}}(?:{re.escape(g)}\d{{3}})+{re.escape(d)}\d+{_EXP}$", re.M)
    for g, d in ((".", ","), (",", "."))}


def _fields_text(lines, sep) -> str:
    """The sample as one field per line (separators and surrounding spaces removed)."""
    text = "\n".join(lines[:SAMPLE_LINES])
    if '"' in text:
        rows = csv.reader(lines[:SAMPLE_LINES], delimiter=sep or " ", quotechar='"',
                          skipinitialspace=True)
        text = "\n".join(f.strip() for row in rows for f in row)
    elif sep is None:
        text = re.sub(r"\s+", "\n", text)
    else:
        text = text.replace(sep, "\n")
    return re.sub(r"[ \t]*\n[ \t]*", "\n", text).strip()


class NumberFormat:
    """The decimal mark and the grouping mark (None: no grouping) of a file's numbers.

    Parameters
    ----------
    decimal : str
        ``"."`` or ``","``.
    thousands : str or None
        ``"."``, ``","`` or None.
    """

    def __init__(self, decimal: str, thousands: str | None):
        self.decimal = decimal
        self.thousands = thousands

    def describe(self) -> str:
        """Words for the report: "decimal comma, thousands '.'"."""
        parts = []
        if self.decimal == ",":
            parts.append("decimal comma")
        if self.thousands:
            parts.append(f"thousands {self.thousands!r}")
        return ", ".join(parts)

    def parse(self, text: str) -> float:
        """One field as a number (raises ValueError)."""
        s = text.strip().strip('"').strip()
        if self.thousands:
            s = s.replace(self.thousands, "")
        if self.decimal != ".":
            s = s.replace(self.decimal, ".")
        return float(s)


def _check_mark(name: str, value):
    if value not in (None, ".", ","):
        raise ValueError(f"{name} must be '.' or ','" + (" or None" if name == "thousands" else "")
                         + f", got {value!r}")


def number_format(lines, sep, *, path="", first_line: int = 1, decimal: str | None = None,
                  thousands: str | None = None, thousands_given: bool = False) -> NumberFormat:
    """Decide the decimal and grouping marks of the body ``lines`` (an iterable of text lines).

    Parameters
    ----------
    lines : iterable of str
        Body lines (no header), in file order.
    sep : str or None
        The field separator (None: whitespace).
    path : str
        For messages.
    first_line : int
        The file's line number of the first of ``lines``, for messages.
    decimal : str or None
        ``"."`` or ``","`` given by the user; None decides from the data.
    thousands : str or None
        The grouping mark given by the user (``"."``, ``","``); with ``thousands_given`` and
        None: the user said there is none.
    thousands_given : bool
        Whether ``thousands`` was given (None then means "no grouping").

    Raises
    ------
    ValueError
        Both readings remain possible, or the file mixes decimal points and commas, or the
        marks given contradict each other.
    """
    _check_mark("decimal", decimal)
    _check_mark("thousands", thousands)
    if decimal is not None and thousands is not None and decimal == thousands:
        raise ValueError(f"decimal and thousands must differ, both are {decimal!r}")
    lines = list(lines)
    fields = _fields_text(lines, sep)

    def first(rx):
        m = rx.search(fields)
        if m is None:
            return None
        token = m.group(0)
        line = next((first_line + n for n, ln in enumerate(lines) if token in ln), first_line)
        return (line, token)

    evidence = {m: first(_DECIMAL[m]) for m in ".,"}
    grouping = {m: first(_GROUPED_INT[m]) for m in ".,"}
    ambiguous = {m: first(_AMBIGUOUS[m]) for m in ".,"}
    for (g, d), rx in _GROUPED_DEC.items():
        found = first(rx)
        if found:
            evidence[d] = evidence[d] or found
            grouping[g] = grouping[g] or found
    if decimal is None:
        if evidence["."] and evidence[","]:
            (l1, f1), (l2, f2) = evidence["."], evidence[","]
            raise ValueError(f"{path}: the file mixes decimal points (line {l1}: {f1!r}) and decimal "
                             f"commas (line {l2}: {f2!r}); give --decimal . or --decimal ,")
        if evidence[","] or grouping["."]:
            decimal = ","
        elif evidence["."] or grouping[","]:
            decimal = "."
        else:
            amb = ambiguous["."] or ambiguous[","]
            if amb and not thousands_given:
                mark = "." if ambiguous["."] else ","
                line, field = amb
                as_decimal = field.replace(mark, ".")
                as_grouped = field.replace(mark, "")
                raise ValueError(
                    f"{path}: line {line}: {field!r} reads as {as_decimal} (decimal {mark!r}) or as "
                    f"{as_grouped} ({mark!r} grouping thousands), and no field in the first "
                    f"{SAMPLE_LINES} lines decides: give --decimal {mark} or --thousands {mark}")
            if thousands_given and thousands is not None:
                decimal = "," if thousands == "." else "."
            elif thousands_given and amb:  # "no grouping": the ambiguous mark is the decimal one
                decimal = "." if ambiguous["."] else ","
            else:
                decimal = "."
    if not thousands_given:
        other = "," if decimal == "." else "."
        thousands = other if (grouping[other] or ambiguous[other]) else None
        if evidence[other] and thousands:
            line, field = evidence[other]
            raise ValueError(f"{path}: line {line}: {field!r} has {other!r} as a decimal mark, but the "
                             f"file's decimal mark is {decimal!r}: give --decimal and --thousands")
    if thousands == decimal:
        raise ValueError(f"{path}: decimal and thousands marks are both {decimal!r}: give --decimal "
                         "or --thousands")
    return NumberFormat(decimal, thousands)


def sample_body(path, body_start: int, encoding: str):
    """The first lines of the body (at most a few MB), as text."""
    with open(path, "rb") as fh:
        fh.seek(body_start)
        chunk = fh.read(_SAMPLE_BYTES)
    text = chunk.decode(encoding, errors="replace")
    lines = text.split("\n")
    if len(chunk) == _SAMPLE_BYTES:
        lines = lines[:-1]  # the last one may be cut
    return [ln.rstrip("\r") for ln in lines if ln.strip()]
