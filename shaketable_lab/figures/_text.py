"""Phrases for the figures' one-sentence descriptions (their alt text): numbers, lists, ranges."""

from __future__ import annotations

import numpy as np

from shaketable_lab.result_table import format_number, format_quantity

__all__ = ["q", "num", "and_list", "clauses", "plural", "finite", "span"]


def q(value, unit: str, digits: int = 3) -> str:
    """A quantity with its unit and an SI prefix (see :func:`~shaketable_lab.result_table.format_quantity`)."""
    return format_quantity(float(value), unit, digits)


def num(value, digits: int = 3) -> str:
    """A dimensionless number with ``digits`` significant digits."""
    return format_number(float(value), digits)


def and_list(parts) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    parts = [str(p) for p in parts]
    if len(parts) <= 1:
        return "".join(parts)
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def clauses(parts) -> str:
    """Clauses joined by semicolons (for parts that hold an "and" of their own)."""
    return "; ".join(str(p) for p in parts)


def plural(n: int, word: str) -> str:
    """``1 sample``, ``2 samples``."""
    return f"{n} {word}" + ("" if n == 1 else "s")


def finite(values) -> np.ndarray:
    """The finite values of an array, flattened (real part of complex ones)."""
    v = np.real(np.asarray(values, dtype=complex if np.iscomplexobj(values) else float)).ravel()
    return v[np.isfinite(v)]


def span(values, unit: str, digits: int = 3) -> str:
    """``from a to b unit`` over the finite values (one value if they are all equal)."""
    v = finite(values)
    if v.size == 0:
        return "no finite values"
    lo, hi = float(v.min()), float(v.max())
    if format_quantity(lo, unit, digits) == format_quantity(hi, unit, digits):
        return q(lo, unit, digits)
    return f"from {q(lo, unit, digits)} to {q(hi, unit, digits)}"
