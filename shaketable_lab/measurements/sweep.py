"""FF* from a folder of experiments: one measured record per feedforward gain.

:func:`tune_from_records` analyses each record, returns FF* (the middle of the zero-cost band,
or the gain of least J), the bracket around it and the gains to measure next;
:func:`ff_from_name` reads a gain from a file name and :func:`read_manifest` from a CSV.
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path
from dataclasses import dataclass

import numpy as np

from shaketable_lab.measurements.analysis import analyze_measurement

__all__ = ["SweepRun", "SweepResult", "tune_from_records", "ff_from_name", "read_manifest",
           "MAX_FF_A"]

MAX_FF_A = 1e9
"""Largest feedforward gain a sweep accepts, A: the model's current range, as everywhere else
in the package (``simulate.MAX_CURRENT_A``, the CLI's ``--ff``)."""


def _checked_ff(value: float, where: str) -> float:
    """``value`` if it is a finite gain in [0, :data:`MAX_FF_A`], else a ValueError naming ``where``."""
    if not (math.isfinite(value) and 0.0 <= value <= MAX_FF_A):
        raise ValueError(f"{where}: FF must be a finite gain in [0, {MAX_FF_A:g}] A, got "
                         f"{_short(value)} A")
    return value


def _short(value) -> str:
    text = repr(value) if isinstance(value, float) else str(value)
    return text if len(text) <= 40 else text[:37] + "..."


@dataclass(frozen=True)
class SweepRun:
    """One experiment of a sweep.

    Attributes
    ----------
    file : str
        The record.
    ff : float
        Its feedforward gain, A.
    cost : float
        J.
    significant : tuple of int
        η-significant harmonics k >= 2.
    n_periods : int
        N_K, the periods analysed.
    warnings : tuple of str
        The warnings of its analysis.
    tracking_rms_m : float or None
        RMS of reference minus position (true ``x`` if the file has it, else measured ``y``), m.
    tracking_column : str or None
        The position column used for ``tracking_rms_m``.
    """

    file: str
    ff: float
    cost: float
    significant: tuple[int, ...]
    n_periods: int
    warnings: tuple[str, ...]
    tracking_rms_m: float | None = None
    tracking_column: str | None = None


@dataclass(frozen=True)
class SweepResult:
    """FF* from a set of experiments.

    Attributes
    ----------
    runs : tuple of SweepRun
        Sorted by FF.
    ff_opt : float
        FF*, A: the middle of the zero-cost band, or the gain of least J.
    band : tuple of float or None
        The widest run of measured gains with J = 0, A.
    bracket : tuple of float
        Measured gains either side of FF*, A.
    next_ff : tuple of float
        Gains to measure next, narrowing the bracket, A.
    """

    runs: tuple[SweepRun, ...]
    ff_opt: float
    band: tuple[float, float] | None
    bracket: tuple[float, float]
    next_ff: tuple[float, ...]

    def as_dict(self) -> dict:
        """JSON-ready summary (the keys of ``shaketable-lab sweep --json``)."""
        return {"runs": [{"file": r.file, "ff": r.ff, "cost": r.cost, "significant": list(r.significant),
                          "n_periods": r.n_periods, "warnings": list(r.warnings),
                          "tracking_rms_m": r.tracking_rms_m, "tracking_column": r.tracking_column}
                         for r in self.runs],
                "ff_opt": self.ff_opt, "band": list(self.band) if self.band else None,
                "bracket": list(self.bracket), "next_ff": list(self.next_ff),
                "units": {"ff": "A", "ff_opt": "A", "band": "A", "next_ff": "A",
                          "tracking_rms_m": "m"}}


def _next_gains(ff, cost, band):
    """A few gains that narrow the bracket around the best point."""
    measured = set(np.round(ff, 12))
    out = []
    if band is not None:
        lo_i, hi_i = int(np.searchsorted(ff, band[0])), int(np.searchsorted(ff, band[1]))
        if lo_i > 0:
            out.append(0.5 * (ff[lo_i - 1] + ff[lo_i]))
        if hi_i < ff.size - 1:
            out.append(0.5 * (ff[hi_i] + ff[hi_i + 1]))
        out.append(0.5 * (band[0] + band[1]))
    else:
        i = int(np.argmin(cost))
        if i > 0:
            out.append(0.5 * (ff[i - 1] + ff[i]))
        else:
            out.append(ff[0] - (ff[1] - ff[0]) if ff[0] - (ff[1] - ff[0]) >= 0 else 0.5 * ff[0])
        if i < ff.size - 1:
            out.append(0.5 * (ff[i] + ff[i + 1]))
        else:
            out.append(ff[-1] + (ff[-1] - ff[-2]))
    return tuple(sorted(float(f"{v:.6g}") for v in set(out) if round(v, 12) not in measured))


def tune_from_records(records, ff_values, *, f0_hz: float, input: str = "r", output: str = "y",
                      harmonics: int = 10, skip_periods: int = 1, eta: float = 0.95,
                      method: str = "paper", **analysis) -> SweepResult:
    """FF* from one measured record per feedforward gain.

    Parameters
    ----------
    records : iterable of Measurement
        The experiments (:func:`read_measurement`).
    ff_values : iterable of float
        Their gains, A, in the same order.
    f0_hz : float
        Excitation frequency, Hz.
    input, output : str
        Signals by name, label or position.
    harmonics, skip_periods, eta, method
        As for :func:`analyze_measurement`.
    **analysis
        Further options of :func:`analyze_measurement` (scale, detrend, current, current_limit_a).

    Returns
    -------
    SweepResult

    Raises
    ------
    ValueError
        With fewer than 2 records, unequal counts, or repeated gains.
    """
    from shaketable_lab.tuning import zero_cost_band

    records, ff_values = list(records), [float(v) for v in ff_values]
    for k, v in enumerate(ff_values):
        _checked_ff(v, f"ff_values[{k}]")
    if len(records) != len(ff_values):
        raise ValueError(f"{len(records)} records but {len(ff_values)} FF values")
    if len(records) < 2:
        raise ValueError("a sweep needs at least 2 records at different FF")
    if len(set(ff_values)) != len(ff_values):
        dup = sorted(v for v in set(ff_values) if ff_values.count(v) > 1)
        raise ValueError(f"FF = {dup[0]:g} A appears more than once")
    runs = []
    for rec, ff in zip(records, ff_values):
        res = analyze_measurement(rec, f0_hz=f0_hz, input=input, output=output,
                                  harmonics=harmonics, skip_periods=skip_periods, eta=eta,
                                  method=method, **analysis)
        track, col = None, None
        for name in ("x", "y"):
            try:
                pos = rec.column(name)
            except ValueError:
                continue
            r = rec.columns[res.input]
            track, col = float(np.sqrt(np.mean((r - pos) ** 2))), rec.resolve(name)
            break
        runs.append(SweepRun(rec.path, ff, res.cost,
                             tuple(int(k) for k in np.nonzero(res.analysis.significant[2:])[0] + 2),
                             res.analysis.n_periods, tuple(w["message"] for w in res.warnings),
                             track, col))
    runs.sort(key=lambda r: r.ff)
    ff = np.array([r.ff for r in runs])
    cost = np.array([r.cost for r in runs])
    if np.all(cost == cost[0]):
        raise ValueError(
            f"the cost is the same at every FF (J = {cost[0]:.6g} at {len(runs)} gains from "
            f"{ff[0]:g} to {ff[-1]:g} A): the records do not tell the gains apart (the same "
            "record under several names, or noise hiding every harmonic), so no FF* can be "
            "chosen")
    band = zero_cost_band(ff, cost) if cost.min() == 0.0 else None
    if band is not None:
        ff_opt = 0.5 * (band[0] + band[1])
        lo_i, hi_i = int(np.searchsorted(ff, band[0])), int(np.searchsorted(ff, band[1]))
        bracket = (float(ff[max(lo_i - 1, 0)]), float(ff[min(hi_i + 1, ff.size - 1)]))
    else:
        i = int(np.argmin(cost))
        ff_opt = float(ff[i])
        bracket = (float(ff[max(i - 1, 0)]), float(ff[min(i + 1, ff.size - 1)]))
    return SweepResult(tuple(runs), float(ff_opt), band, bracket, _next_gains(ff, cost, band))


def ff_from_name(path, pattern: str) -> float:
    """The FF a file name holds, by a pattern with ``{ff}`` (``*`` matches anything).

    Parameters
    ----------
    path : str
        File path (its base name is matched).
    pattern : str
        For example ``run_ff_{ff}.csv``; ``2p5``, ``2_5`` and ``2,5`` read as 2.5. A name
        whose FF a ``*`` after ``{ff}`` would cut (``run_ff_{ff}*.csv`` over ``run_ff_1.5.2.csv``)
        is refused, never truncated.

    Examples
    --------
    >>> ff_from_name("data/run_ff_2p5.csv", "run_ff_{ff}.csv")
    2.5
    """
    if "{ff}" not in pattern:
        raise ValueError(f"the pattern must hold {{ff}}, got {pattern!r}")
    regex = re.escape(pattern).replace(r"\{ff\}", r"(?P<ff>[-+]?\d+(?:[.,p_]\d*)?(?:[eE][-+]?\d+)?)")
    regex = regex.replace(r"\*", ".*")
    name = os.path.basename(str(path))
    m = re.fullmatch(regex, name)
    if not m:
        raise ValueError(f"{path}: the name does not match the pattern {pattern!r}")
    text = m.group("ff")
    rest = name[m.end("ff"):]
    if re.match(r"[.,p_]?\d", rest) or re.search(r"[.,p_]$", text):
        raise ValueError(f"{path}: the FF in the name reads as {_short(text)!r} followed by "
                         f"{_short(rest[:8])!r}: the pattern {pattern!r} would cut a number; put the "
                         "FF between fixed parts of the name (run_ff_{ff}_take.csv)")
    return _checked_ff(float(re.sub(r"[,p_]", ".", text)),
                       f"{path}: the FF {_short(text)!r} in the name")


def read_manifest(path) -> list:
    """``(file, ff)`` pairs from a CSV with columns ``file`` and ``ff`` (paths relative to it).

    A ``;`` or tab manifest may write FF with a decimal comma (``1,5``).

    Parameters
    ----------
    path : str or pathlib.Path
    """
    import csv

    from shaketable_lab.io import check_input_file

    path = check_input_file(str(path), "a manifest file (a CSV with columns file,ff)")
    raw = Path(path).read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:  # a manifest saved by a Latin-1 spreadsheet: its names are that
        text = raw.decode("latin-1")
    header = text.split("\n", 1)[0]
    sep = ";" if ";" in header and "," not in header else ("\t" if "\t" in header else ",")
    rows = list(csv.DictReader(text.splitlines(), delimiter=sep))
    if not rows or not {"file", "ff"} <= {k.strip().lower() for k in rows[0]}:
        raise ValueError(f"{path}: a manifest needs a header with the columns file and ff")
    folder = os.path.dirname(path)
    out = []
    for n, row in enumerate(rows, start=2):
        if None in row:  # csv puts the fields beyond the header under None
            raise ValueError(f"{path}: line {n} has {len(row) - 1 + len(row[None])} fields, the "
                             f"header {len(row) - 1}")
        row = {k.strip().lower(): (v or "").strip() for k, v in row.items()}
        try:
            ff = float(row["ff"].replace(",", ".") if sep != "," else row["ff"])
        except ValueError:
            raise ValueError(f"{path}: line {n}, column 'ff': {_short(row['ff'])!r} is not a "
                             "number") from None
        _checked_ff(ff, f"{path}: line {n}, column 'ff' ({_short(row['ff'])!r})")
        f = row["file"]
        out.append((f if os.path.isabs(f) else os.path.join(folder, f), ff))
    return out
