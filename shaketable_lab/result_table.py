"""Readable results: numbers with sensible digits and units, and the small tables chapters display.

A chapter that shows a result shows it as a :class:`ResultTable` — a
quantity column whose names carry the unit, and values rounded to a few
significant digits — instead of a bare ``dict``, tuple or ``array([...])``
repr with sixteen digits.  :func:`format_number` and :func:`format_quantity`
are the same rounding rules for text (figure descriptions, printed lines).

Pure Python and numpy: nothing here imports matplotlib or IPython.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["format_number", "format_quantity", "ResultTable", "result_table"]

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
_PREFIXES = ((1e9, "G"), (1e6, "M"), (1e3, "k"), (1.0, ""), (1e-3, "m"), (1e-6, "µ"), (1e-9, "n"),
             (1e-12, "p"))
_PREFIXABLE = {"m", "A", "s", "Hz", "V", "N", "W", "rad"}
"""Units that take an SI prefix in :func:`format_quantity`."""


def _check_digits(digits) -> int:
    if isinstance(digits, bool) or not isinstance(digits, numbers.Integral) or not 1 <= digits <= 15:
        raise ValueError(f"digits must be an integer from 1 to 15, got {digits!r}")
    return int(digits)


def format_number(value, digits: int = 4) -> str:
    """A number as a reader wants it: ``digits`` significant digits, no float noise.

    ``0.0010000000000000228`` becomes ``0.001``, ``1576.0555`` becomes
    ``1576``, ``5.77e-06`` becomes ``5.77 × 10⁻⁶``; integers stay whole,
    ``True``/``False`` become ``yes``/``no``, ``None`` and NaN an em dash,
    complex numbers ``a ± bj``; sequences and arrays become comma-separated
    lists of formatted numbers (an empty one ``none``).

    Parameters
    ----------
    value : number, bool, None, str, sequence or numpy.ndarray
        What to format (strings are returned unchanged).
    digits : int
        Significant digits, 1 to 15.

    Returns
    -------
    str
    """
    digits = _check_digits(digits)
    if value is None:
        return "—"
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (np.ndarray, list, tuple)):
        arr = np.asarray(value, dtype=object).ravel() if isinstance(value, np.ndarray) else value
        if len(arr) == 0:
            return "none"
        return ", ".join(format_number(v, digits) for v in arr)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Complex) and not isinstance(value, numbers.Real):
        z = complex(value)
        sign = "−" if z.imag < 0 else "+"
        return f"{format_number(z.real, digits)} {sign} {format_number(abs(z.imag), digits)}j"
    if not isinstance(value, numbers.Real):
        raise TypeError(f"value must be a number, bool, None, str or a sequence of them, "
                        f"got {type(value).__name__}")
    x = float(value)
    if math.isnan(x):
        return "—"
    if math.isinf(x):
        return "∞" if x > 0 else "−∞"
    if x == 0.0:
        return "0"
    exponent = math.floor(math.log10(abs(x)))
    if -4 <= exponent < max(digits, 6):
        text = f"{x:.{digits}g}"
        if "e" in text:  # rounding carried into the next decade: print it whole
            text = f"{x:.{max(digits - exponent - 1, 0)}f}"
        return text.replace("-", "−")
    mantissa, exp = f"{x:.{digits - 1}e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".") if "." in mantissa else mantissa
    return f"{mantissa.replace('-', '−')} × 10{str(int(exp)).translate(_SUPERSCRIPT)}"


def format_quantity(value, unit: str, digits: int = 3) -> str:
    """A number with its unit, an SI prefix chosen so that the mantissa is readable.

    ``format_quantity(3.75e-8, "m")`` is ``"37.5 nm"``, ``format_quantity(0.00068, "A")``
    is ``"680 µA"``; units without prefixes (``"%"``, ``"dB"``, ``"mm"``) keep the number as it is.

    Parameters
    ----------
    value : float
        The quantity in ``unit``.
    unit : str
        Its unit; ``m``, ``A``, ``s``, ``Hz``, ``V``, ``N``, ``W``, ``rad`` take a prefix.
    digits : int
        Significant digits, 1 to 15.

    Returns
    -------
    str
    """
    digits = _check_digits(digits)
    if not isinstance(unit, str):
        raise TypeError(f"unit must be a str, got {type(unit).__name__}")
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"value must be a real number, got {type(value).__name__}")
    x = float(value)
    if unit not in _PREFIXABLE or x == 0.0 or not math.isfinite(x):
        text = format_number(x, digits)
    else:
        scale, prefix = next(((s, p) for s, p in _PREFIXES if abs(x) >= 0.9995 * s), _PREFIXES[-1])
        text = format_number(x / scale, digits)
        unit = prefix + unit
    return f"{text} {unit}".rstrip() if unit not in ("%", "°") else f"{text}{unit}"


def _markdown_cell(text: str) -> str:
    for ch in ("\\", "|", "*", "_", "$", "`", "<", "["):
        text = text.replace(ch, "\\" + ch)
    return text.replace("\n", " ")


class ResultTable:
    """Rows of results with named columns, shown as a table with units and sensible digits.

    In a notebook the table displays as Markdown (a real table in the
    book and in JupyterLab); ``str()`` and the plain-text repr are an
    aligned text table.  Values are formatted by :func:`format_number`.

    Parameters
    ----------
    rows : sequence of dict
        One dict per row; column names should carry the unit, e.g. ``"FF* (A)"``.
    columns : sequence of str or None
        Column order (default: the keys of the rows, in first-seen order).
    digits : int
        Significant digits of every number.
    caption : str or None
        A line shown above the table.
    """

    def __init__(self, rows, columns=None, *, digits: int = 4, caption: str | None = None):
        rows = [dict(r) for r in rows]
        if not rows:
            raise ValueError("rows must hold at least one row")
        if columns is None:
            columns = []
            for r in rows:
                columns += [k for k in r if k not in columns]
        self.columns = [str(c) for c in columns]
        if not self.columns:
            raise ValueError("rows must have at least one column")
        self.rows = rows
        self.digits = _check_digits(digits)
        if caption is not None and not isinstance(caption, str):
            raise TypeError(f"caption must be a str or None, got {type(caption).__name__}")
        self.caption = caption

    def cells(self) -> list[list[str]]:
        """The formatted cells, row by row (a missing value is an em dash)."""
        return [[format_number(r.get(c), self.digits) for c in self.columns] for r in self.rows]

    def to_markdown(self) -> str:
        """The table as Markdown (escaped so that ``*``, ``_``, ``|`` and ``$`` stay literal)."""
        head = "| " + " | ".join(_markdown_cell(c) for c in self.columns) + " |"
        rule = "|" + "|".join("---" for _ in self.columns) + "|"
        body = ["| " + " | ".join(_markdown_cell(v) for v in row) + " |" for row in self.cells()]
        lines = [head, rule, *body]
        if self.caption:
            lines = [_markdown_cell(self.caption), ""] + lines
        return "\n".join(lines)

    def to_frame(self):
        """The raw values as a :class:`pandas.DataFrame` (pandas is imported on use)."""
        import pandas as pd

        return pd.DataFrame([[r.get(c) for c in self.columns] for r in self.rows], columns=self.columns)

    def __str__(self) -> str:
        cells = self.cells()
        widths = [max(len(c), *(len(row[j]) for row in cells)) for j, c in enumerate(self.columns)]
        fmt = "  ".join("{:<%d}" % w for w in widths)
        lines = [fmt.format(*self.columns), "  ".join("-" * w for w in widths)]
        lines += [fmt.format(*row) for row in cells]
        if self.caption:
            lines.insert(0, self.caption)
        return "\n".join(line.rstrip() for line in lines)

    def __repr__(self) -> str:
        return str(self)

    def _repr_markdown_(self) -> str:
        return self.to_markdown()

    def _repr_pretty_(self, p, cycle):  # IPython's text/plain
        p.text(str(self))


def result_table(results, *, digits: int = 4, caption: str | None = None) -> ResultTable:
    """Results as a table: a mapping becomes quantity/value rows, a list of dicts one row each.

    Parameters
    ----------
    results : dict or sequence of dict
        ``{"FF* (A)": 2.0, "J at FF = 0": 0.00103}`` gives a two-column
        table (quantity, value); a list of dicts gives one row per dict.
        Put the unit in the name.
    digits : int
        Significant digits of every number.
    caption : str or None
        A line shown above the table.

    Returns
    -------
    ResultTable

    Examples
    --------
    >>> print(result_table({"FF* (A)": 2.0000000000000004, "J at FF = 0": 0.0010280594745022565}))
    quantity     value
    -----------  --------
    FF* (A)      2
    J at FF = 0  0.001028
    """
    if isinstance(results, dict):
        rows = [{"quantity": str(k), "value": v} for k, v in results.items()]
        return ResultTable(rows, ["quantity", "value"], digits=digits, caption=caption)
    if isinstance(results, (list, tuple)) and all(isinstance(r, dict) for r in results):
        return ResultTable(results, digits=digits, caption=caption)
    raise TypeError(f"results must be a dict or a list of dicts, got {type(results).__name__}")
