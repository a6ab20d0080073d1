"""The measured record on its nominal time grid: :class:`Measurement` and its column look-up.

A :class:`Measurement` holds the samples :func:`~shaketable_lab.measurements.read_measurement`
read, the timing repairs made and the notes written while reading; its columns are found by
name, label, position or a case-insensitive name, and a header name that differs only by an
invisible character is named in the error.
"""

from __future__ import annotations

import unicodedata
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # annotations only
    from shaketable_lab.io import Record

__all__ = ["Measurement"]


@dataclass(frozen=True, eq=False)
class Measurement:
    """A measured record on its nominal time grid.

    Attributes
    ----------
    t_s : numpy.ndarray
        Nominal sample times, s (epoch stamps are referred to the first one).
    columns : dict of str to numpy.ndarray
        The signals (without the time column) by header name or label, in file order.
    fs_hz : float
        Sample rate of the nominal grid, Hz.
    path : str
        The file.
    format : str
        What was read, e.g. ``"text (';', decimal comma, thousands '.')"`` or ``"MATLAB To File"``.
    time_column : str or None
        The time column used (None: the grid came from ``fs_hz``).
    time_unit : str
        Unit of the time column as read (``s``, ``ms``, ``us``).
    jitter : float
        Largest deviation of a stamp from the nominal grid, in sample periods.
    gaps_filled : int
        Samples filled by interpolation.
    duplicates_removed : int
        Duplicated rows removed.
    units : dict of str to str
        Units of the columns from a units row, where the file has one.
    notes : tuple of str
        What was repaired or assumed while reading.
    longest_gap : int
        The longest gap filled by interpolation, samples (0 without one).
    """

    t_s: np.ndarray
    columns: dict[str, np.ndarray]
    fs_hz: float
    path: str
    format: str = "text"
    time_column: str | None = "t"
    time_unit: str = "s"
    jitter: float = 0.0
    gaps_filled: int = 0
    duplicates_removed: int = 0
    units: dict[str, str] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    longest_gap: int = 0

    @property
    def names(self) -> list[str]:
        """Signal names in order; position ``n`` (from 1) is ``names[n - 1]``."""
        return list(self.columns)

    def resolve(self, key: str) -> str:
        """The signal name for a name, a label, a position ``1``, ``2``, … or a case-insensitive name.

        Parameters
        ----------
        key : str
            What the user typed.

        Raises
        ------
        ValueError
            When no signal matches; names a header that differs only by an invisible character.
        """
        key = str(key)
        if key in self.columns:
            return key
        if key.isdigit() and 1 <= int(key) <= len(self.columns):
            return self.names[int(key) - 1]
        folded = [n for n in self.columns if n.casefold() == key.casefold()]
        if len(folded) == 1:
            return folded[0]
        for n in self.columns:
            if _visible(n) == key:
                raise ValueError(f"{self.path}: the header name {n!r} holds an invisible character "
                                 f"(U+{ord(_invisible(n)[0]):04X}); re-save the file as plain UTF-8 "
                                 "or rename the column")
        raise ValueError(f"{self.path}: no column {key!r}; the columns are "
                         f"{', '.join(self.columns)} (or 1…{len(self.columns)} by position)")

    def column(self, key: str) -> np.ndarray:
        """One signal by name, label or position (see :meth:`resolve`).

        Parameters
        ----------
        key : str
        """
        return self.columns[self.resolve(key)]

    @property
    def record(self) -> Record:
        """The same samples as an :class:`~shaketable_lab.io.Record` with a ``t`` column."""
        from shaketable_lab.io import Record

        return Record({"t": self.t_s, **{k: v for k, v in self.columns.items() if k != "t"}},
                      self.fs_hz, self.path)


def _invisible(name: str) -> list:
    return [c for c in name if unicodedata.category(c) in ("Cf", "Cc", "Zs") and c != " "]


def _visible(name: str) -> str:
    return "".join(c for c in name if c not in _invisible(name))
