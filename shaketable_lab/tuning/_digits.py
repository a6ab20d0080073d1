"""Rounding for the book's tables."""


def _g4(v) -> float:
    """A float rounded to four significant digits (for the book's tables)."""
    return float(f"{float(v):.4g}")
