"""Chapter 14 (measuring on a real table): the chapter's files, studies and reference answers.

Every record comes from :class:`~shaketable_lab.mystery.MysteryTable` (the
seed of chapter 13), is written to a temporary folder as a real export would
be, and is read back with :func:`~shaketable_lab.measurements.read_measurement`,
so the chapter, its hidden check and the worked solutions
share one computation (each study is cached).
"""

from __future__ import annotations

import math
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..hosidf import analyze_harmonics
from ..io import write_record
from ..measurements import analyze_measurement, read_measurement, tune_from_records
from ..mystery import MysteryTable
from . import exercise
from .ch13 import hidden_optimum

__all__ = ["SEED", "FS_HZ", "DRIFT_M_S", "SATURATION_RUN", "folder", "table", "baseline_file",
           "noise_floor_rows", "drift_file", "saturation_file", "sweep_files", "sweep", "FIRST_ROUND", "second_round", "truth"]

SEED = 13
"""The mystery table (the one of chapter 13's lab)."""
FS_HZ = 10_000.0
"""The table's sample rate, Hz."""
DRIFT_M_S = 2e-4
"""The drift added to the measured position in the drift pitfall, m/s."""
SATURATION_RUN = {"f0_hz": 4.0, "amplitude_m": 0.034, "ff_gain": 2.0, "periods": 6}
"""A run at the edge of the envelope where the 15 A amplifier clips."""
_FLOOR_PERIODS = (10, 20, 40, 80)


@lru_cache(maxsize=1)
def folder() -> Path:
    """A temporary folder for the chapter's files (made once per session)."""
    return Path(tempfile.mkdtemp(prefix="ch14_"))


@lru_cache(maxsize=1)
def table() -> MysteryTable:
    """The chapter's mystery table."""
    return MysteryTable(SEED)


@lru_cache(maxsize=1)
def baseline_file() -> str:
    """An 11-period, FF = 0, 1 Hz, 5 cm run written as CSV; its path."""
    path = folder() / "run_ff_0.csv"
    table().run(ff_gain=0.0, f0_hz=1.0, amplitude_m=0.05, periods=11).to_csv(path)
    return str(path)


@lru_cache(maxsize=1)
def noise_floor_rows() -> list[dict]:
    """Noise floor sqrt(Eq. 5) of one 81-period run (FF = 0) for N = 10…80 periods.

    Each row compares the floor with its 1/sqrt(N) prediction from N = 10.
    """
    rec = table().run(ff_gain=0.0, f0_hz=1.0, amplitude_m=0.05, periods=max(_FLOOR_PERIODS) + 1)
    P = int(FS_HZ)
    r, y = rec.column("r"), rec.column("y")
    floors = [float(np.sqrt(analyze_harmonics(r[:P * (N + 1)], y[:P * (N + 1)], fs_hz=FS_HZ,
                                              f0_hz=1.0).average_variance))
              for N in _FLOOR_PERIODS]
    rows = []
    for N, fl in zip(_FLOOR_PERIODS, floors):
        pred = floors[0] * math.sqrt(_FLOOR_PERIODS[0] / N)
        rows.append({"periods N": N, "floor (nm)": 1e9 * fl, "predicted (nm)": 1e9 * pred,
                     "rel. difference": fl / pred - 1})
    return rows


@lru_cache(maxsize=1)
def drift_file() -> str:
    """The baseline run with a drift of :data:`DRIFT_M_S` added to ``y``; its path."""
    rec = read_measurement(baseline_file())
    path = folder() / "run_drift.csv"
    write_record(path, {"t": rec.t_s, **rec.columns, "y": rec.columns["y"] + DRIFT_M_S * rec.t_s})
    return str(path)


@lru_cache(maxsize=1)
def saturation_file() -> str:
    """The :data:`SATURATION_RUN` written as CSV; its path."""
    path = folder() / "run_saturated.csv"
    table().run(**SATURATION_RUN).to_csv(path)
    return str(path)


def sweep_files(ff_values) -> list[str]:
    """One 11-period run per FF (1 Hz, 5 cm) written as ``run_ff_<FF>.csv``; their paths.

    Parameters
    ----------
    ff_values : iterable of float
        Feedforward gains, A.
    """
    paths = []
    for ff in ff_values:
        path = folder() / (f"run_ff_{ff:g}".replace(".", "p") + ".csv")
        if not path.exists():
            table().run(ff_gain=float(ff), f0_hz=1.0, amplitude_m=0.05, periods=11).to_csv(path)
        paths.append(str(path))
    return paths


@lru_cache(maxsize=4)
def sweep(ff_values: tuple):
    """:func:`~shaketable_lab.measurements.tune_from_records` on :func:`sweep_files` (cached).

    Parameters
    ----------
    ff_values : tuple of float
        Feedforward gains, A.
    """
    files = sweep_files(ff_values)
    return tune_from_records([read_measurement(f) for f in files], ff_values, f0_hz=1.0)


FIRST_ROUND = (0.0, 1.0, 2.0, 3.0, 4.0)
"""The first sweep: FF = 0…4 A in steps of 1 A."""


def second_round() -> tuple:
    """The first round's gains plus its ``next_ff``, sorted."""
    return tuple(sorted(set(FIRST_ROUND) | set(sweep(FIRST_ROUND).next_ff)))


def truth() -> dict:
    """The hidden optimum of the table (chapter 13's noise-free tune of the revealed model)."""
    return hidden_optimum(SEED)


# --------------------------------------------------------------------------- exercises

@exercise("14.1", title="The nearest whole period above 3 Hz", unit="Hz", rtol=1e-6,
          hint="fs/f0 must be a whole number P: take the largest P with fs/P above 3 Hz.")
def _whole_f0():
    return FS_HZ / math.floor(FS_HZ / 3.0)


@exercise("14.2", title="The floor at 40 periods", unit="m", rtol=0.15,
          hint="The floor is a standard deviation of a mean over N periods: it scales as 1/sqrt(N).")
def _floor_40():
    row = next(r for r in noise_floor_rows() if r["periods N"] == 40)
    return 1e-9 * row["floor (nm)"]


@exercise("14.3", title="Periods for a third of the floor", rtol=0.05,
          hint="N grows with the square of the factor by which the floor must fall.")
def _periods_third():
    return math.ceil(_FLOOR_PERIODS[0] * 3.0 ** 2)


@exercise("14.4", title="The drift's leak into H_2", unit="m", rtol=0.02,
          hint="Over one period a ramp s·t minus its mean is a saw tooth; its harmonic k has "
               "amplitude s·T0/(π k).")
def _drift_leak():
    a = analyze_measurement(read_measurement(drift_file()), f0_hz=1.0)
    return float(a.analysis.amplitude[2])


@exercise("14.5", title="Samples at the current limit", rtol=0.02,
          hint="Count the samples with |i| at 15 A over the whole record, as the analysis does.")
def _saturation():
    a = analyze_measurement(read_measurement(saturation_file()), f0_hz=SATURATION_RUN["f0_hz"],
                            current="i", current_limit_a=15.0)
    return float(a.saturation_fraction)


@exercise("14.6", title="FF* after the second round", unit="A", rtol=0.03,
          hint="Measure the first round's next_ff too, then tune_from_records on all runs.")
def _ff_second():
    return float(sweep(second_round()).ff_opt)
