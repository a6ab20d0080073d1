"""The time column of a measured record: found by its name, its unit, a given rate or none.

``NO_TIME`` (``--time none``) says that no column is the time; :data:`TIME_UNITS` lists the
units a column's name or a units row may give; a rate given beside stamps sets the grid when
the stamps count samples or lie one per grid point (:func:`_stamps_on_rate`).
"""

from __future__ import annotations

import re

import numpy as np

__all__ = ["NO_TIME", "TIME_UNITS"]

NO_TIME = "none"
"""``time=NO_TIME`` (``--time none``): no column is the time; the grid comes from ``fs_hz``."""

TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "μs": 1e-6}
"""Time units accepted in a header or by ``time_unit``, with their factor to seconds."""

_TIME_NAME = re.compile(r"(t|time|timestamp)\s*(?:[\(\[]\s*([a-zµμ]+)\s*[\)\]]|[_ ]([a-zµμ]+))?")


def _stamps_on_rate(t, t_col, fs_hz):
    """The note for a time column that agrees with a given rate sample for sample, else None.

    It agrees when it counts samples (0, 1, 2, …, any start) or when every stamp lies nearer
    its own point of the grid ``t[0] + n / fs_hz`` than any other (a gap, a repeated stamp or
    another rate moves some stamp half a period or more).
    """
    rel = t - t[0]
    n = np.arange(t.size)
    if np.array_equal(rel, n):
        return f"time column {t_col!r} counts samples: the grid comes from --fs {fs_hz:g} Hz"
    off = np.abs(rel * fs_hz - n)
    worst = float(off.max())
    if worst < 0.5:
        return (f"time column {t_col!r} not used for the grid, which comes from --fs {fs_hz:g} Hz: "
                f"its stamps agree to within {100 * worst:.3g} % of a sample period")
    return None


def _time_unit_of(name: str):
    """The unit a time column's name gives ('' when none), or None if the name is not a time's."""
    m = _TIME_NAME.fullmatch(name.strip().lower())
    if not m:
        return None
    unit = m.group(2) or m.group(3) or ""
    if unit and unit not in TIME_UNITS:
        return None
    return unit


def _pick_time(names, time, path, line, drop=()):
    """The time column's index (None: no time column): ``time`` by name, ``"none"`` for none,
    or the first column named like a time that is not dropped."""
    if time == NO_TIME:
        return None
    if time is not None and time in drop:
        raise ValueError(f"{path}: the time column {time!r} is also dropped: drop it and give "
                         "the sample rate (--fs HZ), or keep it as the time")
    if time is not None:
        matches = [j for j, n in enumerate(names) if n == time] or \
                  [j for j, n in enumerate(names) if n.casefold() == time.casefold()]
        if not matches:
            raise ValueError(f"{path}: line {line}: no time column {time!r}; the columns are "
                             f"{', '.join(names)}")
        return matches[0]
    for j, n in enumerate(names):
        if n not in drop and _time_unit_of(n) is not None:
            return j
    return None
