"""Chapter 14 (measuring on a real table): the chapter's files, studies and reference answers.

Every record comes from :class:`~shaketable_lab.simulation.mystery.MysteryTable` (the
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

from shaketable_lab.course import exercise
from shaketable_lab.studies.real_table import hidden_optimum
from shaketable_lab.hosidf import analyze_harmonics
from shaketable_lab.io import write_record
from shaketable_lab.measurements import analyze_measurement, read_measurement, tune_from_records
from shaketable_lab.simulation.mystery import MysteryTable

__all__ = ["SEED", "FS_HZ", "DRIFT_M_S", "SATURATION_RUN", "folder", "table", "baseline_file",
           "noise_floor_rows", "drift_file", "saturation_file", "sweep_files", "sweep", "FIRST_ROUND", "second_round", "third_round", "v_vertex",
           "truth"]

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


SETTLING_OFFSET_M, SETTLING_TAU_S, SETTLING_PERIODS = 1e-3, 1.5, 24
"""The settling record: a start-up offset of 1 mm decaying with 1.5 s, on a 24-period run."""


@lru_cache(maxsize=1)
def millimetre_file() -> str:
    """The baseline as a European spreadsheet writes it: ``;``, decimal commas, positions in mm
    under a units row (``s;mm;mm``); its path."""
    rec = read_measurement(baseline_file())
    rows = np.column_stack([rec.t_s, 1e3 * rec.column("r"), 1e3 * rec.column("y")])
    body = "\n".join(";".join(f"{v:.7g}" for v in row) for row in rows).replace(".", ",")
    path = folder() / "position_mm.csv"
    path.write_text("t;r;y\ns;mm;mm\n" + body + "\n", encoding="utf-8")
    return str(path)


@lru_cache(maxsize=1)
def settling_files() -> tuple[str, str]:
    """A :data:`SETTLING_PERIODS`-period run (FF = 0, 1 Hz, 5 cm) and the same run with the
    decaying offset of :data:`SETTLING_OFFSET_M` / :data:`SETTLING_TAU_S` added to ``y``;
    their paths ``(clean, settling)``."""
    rec = table().run(ff_gain=0.0, f0_hz=1.0, amplitude_m=0.05, periods=SETTLING_PERIODS)
    clean, settling = folder() / "long.csv", folder() / "settling.csv"
    rec.to_csv(clean)
    y = rec.column("y") + SETTLING_OFFSET_M * np.exp(-rec.t / SETTLING_TAU_S)
    write_record(settling, {"t": rec.t, "r": rec.column("r"), "y": y})
    return str(clean), str(settling)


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

@exercise("14.1", title="A whole period near 7 Hz", unit="Hz", rtol=1e-6, tier="design",
          hint="fs/f0 must be a whole number P: take the largest P with fs/P at or above 7 Hz.",
          slips={"that f0 lies below 7 Hz: P = fs/f0 must be rounded down, not to the nearest":
                 lambda: FS_HZ / round(FS_HZ / 7.0)})
def _whole_f0():
    return FS_HZ / math.floor(FS_HZ / 7.0)


def _floor_10() -> float:
    """The measured 10-period noise floor, m."""
    return 1e-9 * noise_floor_rows()[0]["floor (nm)"]


@exercise("14.2", title="The floor at 160 periods", unit="m", rtol=0.02, tier="understand",
          hint="The floor is a standard deviation of a mean over N periods.",
          slips={"that scales with 1/N; a standard deviation of a mean falls as 1/sqrt(N)":
                 lambda: _floor_10() * _FLOOR_PERIODS[0] / 160})
def _floor_160():
    return _floor_10() * math.sqrt(_FLOOR_PERIODS[0] / 160)


@exercise("14.3", title="Periods for a third of the floor", rtol=0.05, tier="design",
          hint="N grows with the square of the factor by which the floor must fall.",
          slips={"that is linear in the factor; the floor falls only as 1/sqrt(N)":
                 lambda: _FLOOR_PERIODS[0] * 3.0})
def _periods_third():
    return math.ceil(_FLOOR_PERIODS[0] * 3.0 ** 2)


def _drift_amplitude(k: int) -> float:
    a = analyze_measurement(read_measurement(drift_file()), f0_hz=1.0)
    return float(a.analysis.amplitude[k])


@exercise("14.4", title="The drift's leak into H_6", unit="m", rtol=0.02, tier="understand",
          hint="Over one period a ramp s·t minus its mean is a saw tooth; its Fourier series gives "
               "every harmonic.",
          slips={"that is the leak into H_2; the exercise asks for k = 6": lambda: _drift_amplitude(2)})
def _drift_leak():
    return _drift_amplitude(6)


@exercise("14.5", title="Clipped samples after the start-up", rtol=0.02, tier="understand",
          hint="Count the samples with |i| at 15 A after the first period, the part the analysis keeps.",
          slips={"that counts the whole record, start-up included (the warning's number)":
                 lambda: float(analyze_measurement(read_measurement(saturation_file()),
                                                   f0_hz=SATURATION_RUN["f0_hz"], current="i",
                                                   current_limit_a=15.0).saturation_fraction)})
def _saturation():
    rec = read_measurement(saturation_file())
    i = rec.column("i")[int(round(rec.fs_hz / SATURATION_RUN["f0_hz"])):]
    return float(np.mean(np.abs(i) >= 15.0 * (1 - 1e-6)))


def third_round():
    """The gains of the third round (the second round's plus its ``next_ff``) and its sweep."""
    ff = tuple(sorted(set(second_round()) | set(sweep(second_round()).next_ff)))
    return ff, sweep(ff)


def v_vertex(ff_values, costs, *, points: int = 20001) -> float:
    """The vertex c of the V J = s|FF − c| + b fitted to (FF, J) by least squares, A.

    For each c on a fine grid over the gains the fit is linear in s and b; the c with the
    smallest residual wins.

    Parameters
    ----------
    ff_values, costs : array_like
        Feedforward gains, A, and their costs.
    points : int
        Grid points for c.
    """
    ff, cost = np.asarray(ff_values, dtype=float), np.asarray(costs, dtype=float)
    best_c, best_r = float(ff[0]), math.inf
    for c in np.linspace(ff.min(), ff.max(), points):
        design = np.column_stack([np.abs(ff - c), np.ones_like(ff)])
        coef, *_ = np.linalg.lstsq(design, cost, rcond=None)
        r = float(np.sum((design @ coef - cost) ** 2))
        if r < best_r:
            best_c, best_r = float(c), r
    return best_c


def _v_fit(width_a: float | None) -> float:
    runs = third_round()[1].runs
    best = min(runs, key=lambda r: r.cost).ff
    near = [r for r in runs if width_a is None or abs(r.ff - best) <= width_a + 1e-9]
    return v_vertex([r.ff for r in near], [r.cost for r in near])


@exercise("14.6", title="The V's vertex from the third round", unit="A", rtol=0.005,
          tier="implement",
          hint="Fit J = s|FF − c| + b to the runs near the best one: for a fixed c the fit is linear "
               "least squares; scan c finely and keep the smallest residual.",
          slips={"that fit uses every run; at FF = 0 and 1 A other harmonics are significant and J "
                 "is not on the same V": lambda: _v_fit(None),
                 "that is the best grid point; the V's vertex lies between the points":
                 lambda: float(third_round()[1].ff_opt)})
def _ff_vertex():
    return _v_fit(0.5)


@exercise("14.7", title="The largest tolerable drift", unit="m/s", rtol=0.02, tier="design",
          hint="The saw tooth puts s·T0/(π k) into harmonic k; keep that at k = 2 below the floor.",
          slips={"that uses the 80-period floor; the specification is the 10-period one":
                 lambda: 2 * math.pi * 1e-9 * noise_floor_rows()[-1]["floor (nm)"] / 1.0,
                 "that is the limit for k = 1; the even harmonic k = 2 is the one that betrays drift":
                 lambda: math.pi * _floor_10() / 1.0})
def _drift_tolerance():
    T0 = 1.0
    return math.pi * 2 * _floor_10() / T0
