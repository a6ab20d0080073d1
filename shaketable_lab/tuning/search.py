"""The feedforward search of the paper's Fig. 2, in small pure steps.

:func:`tune_feedforward` runs the flowchart: J on a coarse grid of FF >= 0
(FF = 0 included), then refinements around the best point — or around both
edges of a zero-cost band, where J leaves zero — and finally FF* from the
evaluated table.  Each step is a function of its own, free of simulation
and tested alone:

* :func:`coarse_grid` — the first grid;
* :func:`refinement_interval` and :func:`refinement_points` — where the next
  refinement evaluates, from the table evaluated so far;
* :func:`choose_optimum` — FF* from the evaluated table (the band's midpoint,
  or the argmin);
* :func:`batch_costs` — the one step that simulates: J of each FF of one
  batch (the same noise realisation at every FF).

J jumps wherever the set of significant harmonics changes, so a smooth
scalar minimiser is not used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.hosidf import DEFAULT_FLOOR_RATIO, MIN_MOTION_RATIO, analyze_simulation
from shaketable_lab.simulation import LoopSettings, simulate_batch
from shaketable_lab.tuning.costs import _check_method, _cost_table, hosidf_cost, zero_cost_band

__all__ = ["TuningResult", "tune_feedforward", "coarse_grid", "refinement_interval",
           "refinement_points", "choose_optimum", "batch_costs"]


@dataclass(frozen=True, eq=False)
class TuningResult:
    """Outcome of :func:`tune_feedforward`.

    Attributes
    ----------
    ff_opt : float
        The chosen gain FF*, A.
    cost_opt : float
        J(FF*), measured at FF*.
    cost_uncompensated : float
        J(0).
    ff_grid : numpy.ndarray
        Every FF evaluated, sorted, A.
    cost : numpy.ndarray
        J at each grid point.
    significant : tuple of tuple of int
        The significant harmonics k >= 2 at each grid point.
    band : tuple of float or None
        ``(low, high)`` of the zero-cost band FF* was taken from, or ``None``.
    method : str
        The cost used.
    harmonics : int
        K of the analysis.
    eta : float
        Confidence level of Eq. 8.
    n_runs : int
        Simulations run: the distinct FF values simulated (none twice).
    settings : LoopSettings or None
        The model the search ran on.
    """

    ff_opt: float
    cost_opt: float
    cost_uncompensated: float
    ff_grid: np.ndarray
    cost: np.ndarray
    significant: tuple[tuple[int, ...], ...]
    band: tuple[float, float] | None
    method: str
    harmonics: int
    eta: float
    n_runs: int
    settings: LoopSettings | None = field(repr=False, default=None)

    def as_dict(self) -> dict:
        """JSON-ready summary (the keys of ``shaketable-lab tune --json``)."""
        return {
            "ff_opt": self.ff_opt, "cost_opt": self.cost_opt,
            "cost_uncompensated": self.cost_uncompensated,
            "band": list(self.band) if self.band else None,
            "method": self.method, "harmonics": self.harmonics, "eta": self.eta,
            "n_runs": self.n_runs,
            "ff_grid": self.ff_grid.tolist(), "cost": self.cost.tolist(),
            "significant": [list(s) for s in self.significant],
        }


def coarse_grid(ff_min: float, ff_max: float, coarse_points: int) -> np.ndarray:
    """The search's first grid: ``coarse_points`` uniform points on [ff_min, ff_max], and FF = 0.

    Parameters
    ----------
    ff_min, ff_max : float
        The search interval, A.
    coarse_points : int
        Points of the uniform grid.

    Returns
    -------
    numpy.ndarray
        The distinct values, sorted, A; FF = 0 is always among them (the
        flowchart starts there).

    Examples
    --------
    >>> coarse_grid(1.0, 3.0, 3).tolist()
    [0.0, 1.0, 2.0, 3.0]
    """
    return np.unique(np.append(np.linspace(ff_min, ff_max, coarse_points), 0.0))


def refinement_interval(ff_grid, cost) -> tuple[float, float, tuple[float, float] | None]:
    """The grid neighbours that bracket the best point, or the zero-cost band, of a table.

    Parameters
    ----------
    ff_grid : array_like
        The FF values evaluated so far, sorted and distinct, A.
    cost : array_like
        J at each of them.

    Returns
    -------
    low, high : float
        The grid points just left and right of the best point (the
        smallest FF of least J) or of the zero-cost band (see
        :func:`~shaketable_lab.tuning.zero_cost_band`), A; the point itself
        at either end of the grid.
    band : tuple of float or None
        The zero-cost band, or ``None`` when no point has J = 0.

    Examples
    --------
    >>> refinement_interval([0.0, 1.0, 2.0, 3.0], [0.5, 0.2, 0.3, 0.4])
    (0.0, 2.0, None)
    >>> refinement_interval([0.0, 1.0, 2.0, 3.0, 4.0], [0.5, 0.0, 0.0, 0.3, 0.4])
    (0.0, 3.0, (1.0, 2.0))
    """
    grid = np.asarray(ff_grid, dtype=float)
    cost = np.asarray(cost, dtype=float)
    band = zero_cost_band(grid, cost)
    if band is not None:
        lo_i, hi_i = int(np.searchsorted(grid, band[0])), int(np.searchsorted(grid, band[1]))
    else:
        lo_i = hi_i = int(np.argmin(cost))
    return float(grid[max(lo_i - 1, 0)]), float(grid[min(hi_i + 1, grid.size - 1)]), band


def refinement_points(ff_grid, cost, refine_points: int) -> np.ndarray:
    """The FF values one refinement evaluates, from the table evaluated so far.

    Without a zero-cost band, ``refine_points`` uniform points between the
    best point's neighbours; with one, ``refine_points // 2 + 1`` points on
    each of its edges — from the left neighbour to the band's low end and
    from its high end to the right neighbour — where J leaves zero.

    Parameters
    ----------
    ff_grid : array_like
        The FF values evaluated so far, sorted and distinct, A.
    cost : array_like
        J at each of them.
    refine_points : int
        Points of the refinement (>= 3).

    Returns
    -------
    numpy.ndarray
        The points, A (some may coincide with points already evaluated).

    Examples
    --------
    >>> refinement_points([0.0, 1.0, 2.0, 3.0], [0.5, 0.2, 0.3, 0.4], 5).tolist()
    [0.0, 0.5, 1.0, 1.5, 2.0]
    >>> refinement_points([0.0, 1.0, 2.0, 3.0, 4.0], [0.5, 0.0, 0.0, 0.3, 0.4], 5).tolist()
    [0.0, 0.5, 1.0, 2.0, 2.5, 3.0]
    """
    low, high, band = refinement_interval(ff_grid, cost)
    if band is None:
        return np.linspace(low, high, refine_points)
    per_edge = refine_points // 2 + 1
    return np.concatenate([np.linspace(low, band[0], per_edge),
                           np.linspace(band[1], high, per_edge)])


def choose_optimum(ff_grid, cost) -> tuple[float, tuple[float, float] | None]:
    """FF* from an evaluated table: the zero-cost band's midpoint, or the point of least J.

    Parameters
    ----------
    ff_grid : array_like
        The FF values evaluated, sorted, A.
    cost : array_like
        J at each of them.

    Returns
    -------
    ff_opt : float
        The midpoint of the widest zero-cost band — the point farthest
        from where harmonics reappear — or, without a band, the smallest
        FF of least J, A.
    band : tuple of float or None
        The band the midpoint was taken from, or ``None``.

    Examples
    --------
    >>> choose_optimum([0.0, 1.0, 2.0, 3.0], [0.5, 0.0, 0.0, 0.4])
    (1.5, (1.0, 2.0))
    >>> choose_optimum([0.0, 1.0, 2.0, 3.0], [0.5, 0.1, 0.1, 0.4])
    (1.0, None)
    """
    grid, cost = _cost_table(ff_grid, cost, allow_nan=False)
    band = zero_cost_band(grid, cost)
    if band is not None:
        return 0.5 * (band[0] + band[1]), band
    return float(grid[int(np.argmin(cost))]), None


def batch_costs(ff_gains, *, method: str = "paper", harmonics: int = 10, eta: float = 0.95,
                skip_periods: int = 1, floor_ratio: float = DEFAULT_FLOOR_RATIO,
                **simulation) -> tuple[np.ndarray, tuple[tuple[int, ...], ...], LoopSettings]:
    """J at each FF of one batch run (the same model and noise at every FF).

    Parameters
    ----------
    ff_gains : array_like
        Feedforward gains, A.
    method : str
        The cost (see :func:`~shaketable_lab.tuning.hosidf_cost`).
    harmonics, eta, skip_periods, floor_ratio
        As for :func:`~shaketable_lab.hosidf.analyze_simulation`.
    **simulation
        Model options of :func:`~shaketable_lab.simulation.simulate_batch`.

    Returns
    -------
    cost : numpy.ndarray
        J per FF; ``inf`` where the stage does not move (no fundamental, or
        one below ``MIN_MOTION_RATIO`` of the reference's).
    significant : tuple of tuple of int
        The significant harmonics k >= 2 per FF.
    settings : LoopSettings
        The model the batch ran on.

    Examples
    --------
    >>> cost, sig, _ = batch_costs([0.0, 2.0], periods=3)
    >>> bool(cost[0] > 0), sig[0]
    (True, (3, 5, 7, 9))
    """
    batch = simulate_batch(ff_gains, store=("y",), **simulation)
    analysis = analyze_simulation(batch, harmonics=harmonics, skip_periods=skip_periods,
                                  eta=eta, floor_ratio=floor_ratio, require_fundamental=False)
    cost = np.atleast_1d(hosidf_cost(analysis, method=method))  # inf: the stage is stuck
    # the output is the table's position, in the reference's units: one that follows less
    # than MIN_MOTION_RATIO of the reference does not move either
    still = analysis.amplitude[..., 1] < MIN_MOTION_RATIO * np.abs(analysis.U[..., 1])
    cost = np.where(np.atleast_1d(still), np.inf, cost)
    sig = analysis.significant
    significant = tuple(tuple(int(k) for k in np.nonzero(sig[j, 2:])[0] + 2)
                        for j in range(cost.size))
    return cost, significant, batch.settings


class _CostTable:
    """J of every FF evaluated so far; each FF is simulated once."""

    def __init__(self, run: Callable, progress: Callable | None, planned: int):
        self._run, self._progress, self._planned = run, progress, planned
        self.entries: dict[float, tuple[float, tuple[int, ...]]] = {}
        self.settings: LoopSettings | None = None

    def evaluate(self, ffs) -> None:
        """Simulate, in one batch, the FF values of ``ffs`` not evaluated yet."""
        new = np.array(sorted(set(float(f) for f in ffs) - self.entries.keys()))
        if new.size == 0:
            return
        cost, significant, self.settings = self._run(new)
        for ff, c, s in zip(new, cost, significant):
            self.entries[float(ff)] = (float(c), s)
        if self._progress is not None:
            self._progress(len(self.entries), self._planned)

    def grid_and_cost(self) -> tuple[np.ndarray, np.ndarray]:
        grid = np.array(sorted(self.entries))
        return grid, np.array([self.entries[f][0] for f in grid])


MAX_REFINE_LEVELS = 40
"""Most refinement levels of the FF search: each divides the interval by about refine_points/2,
so 40 levels reach far below float64's resolution of any FF (10⁶ levels ran on for hours)."""


def _check_search(ff_min, ff_max, coarse_points, refine_levels, refine_points, method, progress,
                  skip_periods, simulation: dict) -> tuple:
    """The search's options, validated (and the coarse batch's memory checked) before any run."""
    from shaketable_lab.simulation import MAX_CURRENT_A, run_memory_bytes

    ff_min = _validate.nonnegative("ff_min", ff_min)
    ff_max = _validate.positive("ff_max", ff_max)
    _validate.at_most("ff_max", ff_max, MAX_CURRENT_A, "A", "the model's current range")
    if ff_max <= ff_min:
        raise _validate.ParameterError(f"{{0}} must exceed {{1}} = {ff_min:g}, got {ff_max:g}",
                                       "ff_max", "ff_min")
    coarse_points = _validate.whole_number("coarse_points", coarse_points, minimum=3)
    refine_levels = _validate.whole_number("refine_levels", refine_levels, minimum=0,
                                           maximum=MAX_REFINE_LEVELS)
    refine_points = _validate.whole_number("refine_points", refine_points, minimum=3)
    method = _check_method(method)
    progress = _validate.callable_or_none("progress", progress)
    skip_periods = _validate.whole_number("skip_periods", skip_periods)
    if "ff_gains" in simulation or "store" in simulation:
        raise ValueError("tune_feedforward chooses ff_gains and store itself")
    periods = simulation.get("periods", 10)
    if simulation.get("duration_s") is None and simulation.get("reference") is None:
        periods = _validate.whole_number("periods", periods, minimum=1)
        if periods < skip_periods + 2:
            raise _validate.ParameterError(
                f"{{0}} = {periods} is too short to tune: the analysis drops {skip_periods} "
                f"transient period(s) and needs 2 more; use {{0}} >= {skip_periods + 2}",
                "periods")
        fs, f0 = simulation.get("fs_hz", 10_000.0), simulation.get("f0_hz", 1.0)
        if (isinstance(fs, (int, float)) and isinstance(f0, (int, float)) and f0 > 0
                and math.isfinite(fs / f0)):
            rows = coarse_points + 1
            _validate.check_memory(
                run_memory_bytes(float(periods) * fs / f0, rows, 1) * 2,  # y and its spectra
                f"tuning on {{0}} = {coarse_points} + 1 runs at once, each {periods} periods of "
                f"{fs / f0:.6g} samples", "coarse_points", "periods", "fs_hz", "f0_hz")
    return (ff_min, ff_max, coarse_points, refine_levels, refine_points, method, progress,
            skip_periods)


def tune_feedforward(*, ff_min: float = 0.0, ff_max: float = 30.0, coarse_points: int = 31,
                     refine_levels: int = 2, refine_points: int = 21, method: str = "paper",
                     harmonics: int = 10, eta: float = 0.95, skip_periods: int = 1,
                     floor_ratio: float = DEFAULT_FLOOR_RATIO,
                     progress: Callable[[int, int], None] | None = None,
                     **simulation) -> TuningResult:
    """Search the feedforward gain that minimises the HOSIDF cost (the paper's Fig. 2).

    Parameters
    ----------
    ff_min, ff_max : float
        Search interval of FF, A (0 <= ff_min < ff_max).  FF = 0 is always
        evaluated, as the flowchart starts there.
    coarse_points : int
        Points of the first, uniform grid (>= 3).
    refine_levels : int
        Number of refinements (>= 0); each evaluates ``refine_points`` new
        points between the neighbours of the best point so far, or
        ``refine_points // 2 + 1`` on each edge of a zero-cost band.
    refine_points : int
        Points per refinement (>= 3).
    method : str
        The cost (see :func:`hosidf_cost`).
    harmonics : int
        K of the analysis.
    eta : float
        Confidence level of Eq. 8.
    skip_periods : int
        Transient periods dropped before the analysis.
    floor_ratio : float
        Numerical floor of the test.
    progress : callable or None
        Called as ``progress(runs_done, runs_planned)`` after each batch.
    **simulation
        Model options of :func:`~shaketable_lab.simulation.simulate_batch`
        (friction, noise_m, seed, f0_hz, periods, fs_hz, …), the same at every FF.

    Returns
    -------
    TuningResult

    Raises
    ------
    ValueError
        For an empty or negative interval, too few points, or an invalid
        model option.

    Examples
    --------
    >>> res = tune_feedforward(ff_max=6.0, coarse_points=7, refine_levels=1, periods=3)
    >>> abs(res.ff_opt - 2.0) < 0.1
    True
    """
    (ff_min, ff_max, coarse_points, refine_levels, refine_points, method, progress,
     skip_periods) = _check_search(ff_min, ff_max, coarse_points, refine_levels, refine_points,
                                   method, progress, skip_periods, simulation)
    planned = coarse_points + (ff_min > 0) + refine_levels * refine_points + 1

    def run(ffs):
        return batch_costs(ffs, method=method, harmonics=harmonics, eta=eta,
                           skip_periods=skip_periods, floor_ratio=floor_ratio, **simulation)

    table = _CostTable(run, progress, planned)
    table.evaluate(coarse_grid(ff_min, ff_max, coarse_points))
    if not np.any(np.isfinite(table.grid_and_cost()[1])):
        raise ValueError(
            f"the stage does not move at any FF in [{ff_min:g}, {ff_max:g}] A: the output has "
            "no fundamental above the noise floor (friction exceeds the drive), so no FF* can "
            "be chosen; lower the friction or raise ff_max")
    grid, coarse = table.grid_and_cost()
    step = (ff_max - ff_min) / max(coarse_points - 1, 1)
    hidden = coarse[0] == 0.0 and grid[0] == 0.0  # no harmonic significant without compensation
    zero = np.flatnonzero(np.isfinite(coarse) & (coarse > 0.0))
    if hidden and (zero.size == 0 or grid[zero[0]] - grid[0] > step * (1 + 1e-9)):
        # J = 0 from FF = 0 over more than one grid step: nothing tells the gains apart there
        reach = f"any FF in [{ff_min:g}, {ff_max:g}] A" if zero.size == 0 else \
            f"any FF from 0 to {grid[zero[0] - 1]:g} A (J = 0 there)"
        raise _validate.ParameterError(
            f"no harmonic is significant at {reach}, so FF* cannot be chosen: the noise hides "
            "the friction's harmonics (lower {0}, or analyse more {1})", "noise_m", "periods")
    for _ in range(refine_levels):
        table.evaluate(refinement_points(*table.grid_and_cost(), refine_points))
    ff_opt, band = choose_optimum(*table.grid_and_cost())
    table.evaluate([ff_opt])  # a band's midpoint is new; J(FF*) is measured, not assumed
    grid, cost = table.grid_and_cost()
    if progress is not None:  # the plan counted points that coincided: report completion
        progress(len(table.entries), len(table.entries))
    return TuningResult(ff_opt=float(ff_opt), cost_opt=table.entries[float(ff_opt)][0],
                        cost_uncompensated=table.entries[0.0][0], ff_grid=grid, cost=cost,
                        significant=tuple(table.entries[f][1] for f in grid), band=band,
                        method=method, harmonics=harmonics, eta=eta,
                        n_runs=len(table.entries), settings=table.settings)
