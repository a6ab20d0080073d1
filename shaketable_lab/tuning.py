"""The HOSIDF cost (Eq. 7), robust alternatives, and the feedforward search (Fig. 2).

The paper's cost averages the relative magnitudes of the η-significant
higher harmonics,

.. math:: J(FF) = \\frac{1}{N_K}\\sum_{k\\in\\mathcal K}
          \\frac{|\\bar Y(k\\omega_0)|}{|\\bar Y(\\omega_0)|}, \\qquad
          \\mathcal K = \\{2 \\le k \\le K : k \\text{ η-significant (Eq. 8)}\\},
          \\quad N_K = |\\mathcal K| ,        \\qquad \\text{(Eq. 7)}

and :math:`FF^* = \\arg\\min_{FF \\ge 0} J(FF)`.  When no harmonic is
significant, :math:`\\mathcal K` is empty and we define :math:`J = 0`: the
output is indistinguishable from a pure sinusoid at this noise level.  This
usually happens on a whole *band* of FF values around the optimum, where a
plain argmin would return the band's lower edge by accident of the grid.
:func:`tune_feedforward` therefore reports the band and returns its
midpoint (the widest contiguous zero-cost band when there are several) — the
point farthest from where harmonics reappear on either side.

Weaknesses of Eq. 7 (shown with numbers in :func:`cost_weakness_examples`
and in the book):

* dividing by :math:`N_K` rewards *more* small significant harmonics: adding
  a small significant harmonic to the same content lowers J;
* the F-test's false alarms make J jump between 0 and noise-level values
  wherever only noise is left (on a linear plant, for instance); near the
  optimum of the noisy shake table, though, what is left is mostly a
  *systematic* residual (see :func:`feedforward_residual`), so J stays
  above 0 there;
* J's level depends on the chosen K.

Where the cost's shape comes from.  By the harmonic formula
(:func:`shaketable_lab.theory.predicted_harmonics`) every odd harmonic is
proportional to :math:`|F_c - FF|`, so the fixed-set sum is a V with its
vertex at :math:`FF^* = F_c`, and harmonic k falls below the test's
threshold :math:`\\sqrt{F^\\eta}\\,\\sigma_{\\bar Y}(k\\omega_0)` within
:math:`|F_c - FF| < h_k = \\sqrt{F^\\eta}\\,\\sigma_{\\bar Y}(k\\omega_0)\\,\\pi k / (4|P_s(jk\\omega_0)|)`;
the zero-cost band is :math:`|F_c - FF| < \\min_k h_k`
(:func:`predicted_band_half_width`).

Robust alternatives (``method=``): ``"sum"``, the sum of
:math:`|\\bar Y(k\\omega_0)|/|\\bar Y(\\omega_0)|` over the fixed set k = 2…K
(no significance test, no division by N_K), and ``"distortion"``, the total
harmonic distortion :math:`\\sqrt{\\sum_{k=2}^K |\\bar Y(k\\omega_0)|^2}/|\\bar Y(\\omega_0)|`.

The search follows the paper's flowchart: start at FF = 0, evaluate J on a
coarse grid of FF >= 0 with the batch simulator (the same noise realisation
at every FF), then refine on finer grids around the best point.  J jumps
wherever the set of significant harmonics changes, so a smooth scalar
minimiser is not used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _validate
from .hosidf import DEFAULT_FLOOR_RATIO, MIN_MOTION_RATIO, HarmonicAnalysis, analyze_simulation
from .simulate import simulate_batch

__all__ = ["COST_METHODS", "COST_LABELS", "hosidf_cost", "TuningResult", "tune_feedforward",
           "zero_cost_band", "cost_weakness_examples", "cost_across_seeds", "optimum_by_method",
           "SeedStudy", "significance_across_seeds", "BandPrediction", "predicted_band_half_width",
           "FeedforwardResidual", "feedforward_residual", "cost_shape_rows"]

def _g4(v) -> float:
    """A float rounded to four significant digits (for the book's tables)."""
    return float(f"{float(v):.4g}")


COST_LABELS = {"paper": "Eq. 7", "sum": "fixed-set sum", "distortion": "harmonic distortion"}
"""What each cost is, by its ``method`` name (the command line's labels)."""

COST_METHODS = tuple(COST_LABELS)
"""Names accepted by ``method``: Eq. 7, the fixed-set sum, the harmonic distortion."""


def _check_method(method) -> str:
    if not isinstance(method, str):
        raise _validate.ParameterTypeError(
            f"{{0}} must be one of {', '.join(COST_METHODS)} (a str), got {type(method).__name__}",
            "method")
    if method not in COST_METHODS:
        raise _validate.ParameterError(f"{{0}} must be one of {', '.join(COST_METHODS)}, got "
                                       f"{_validate.show(method)}", "method")
    return method


def _relative_higher_harmonics(analysis: HarmonicAnalysis, max_harmonic):
    amp = analysis.amplitude
    K = amp.shape[-1] - 1
    if max_harmonic is None:
        max_harmonic = K
    max_harmonic = _validate.whole_number("max_harmonic", max_harmonic, minimum=2)
    if max_harmonic > K:
        raise ValueError(f"max_harmonic must be <= the analysed K = {K}, got {max_harmonic}")
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = amp[..., 2:max_harmonic + 1] / amp[..., 1:2]
    return rel, max_harmonic


def hosidf_cost(analysis: HarmonicAnalysis, *, method: str = "paper", max_harmonic=None):
    """The cost J of one analysis (or of each member of a batch).

    Parameters
    ----------
    analysis : HarmonicAnalysis
    method : str
        ``"paper"`` is Eq. 7 over the η-significant harmonics 2…K (0 when
        none is significant); ``"sum"`` and ``"distortion"`` use all
        harmonics 2…K (see the module notes).
    max_harmonic : int or None
        K of the cost (default: every analysed harmonic).

    Returns
    -------
    float or numpy.ndarray
        J; ``inf`` for a record whose output has no fundamental
        (``HarmonicAnalysis.fundamental_detected`` is ``False``: a table that
        does not move), whose harmonics relative
        to :math:`|\\bar Y(\\omega_0)|` mean nothing — never a J = 0 that
        would read as "perfect".

    Raises
    ------
    TypeError
        If ``analysis`` is not a :class:`~shaketable_lab.hosidf.HarmonicAnalysis`.

    Examples
    --------
    >>> import numpy as np
    >>> from shaketable_lab.hosidf import analyze_harmonics
    >>> t = np.arange(4000) / 1000.0
    >>> u = np.cos(2 * np.pi * t)
    >>> y = u + 0.01 * np.cos(3 * 2 * np.pi * t)
    >>> round(float(hosidf_cost(analyze_harmonics(u, y, fs_hz=1000.0, f0_hz=1.0))), 6)
    0.01
    """
    if not isinstance(analysis, HarmonicAnalysis):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a HarmonicAnalysis (see analyze_harmonics), got "
            f"{type(analysis).__name__}", "analysis")
    method = _check_method(method)
    rel, K = _relative_higher_harmonics(analysis, max_harmonic)
    if method == "paper":
        sig = analysis.significant[..., 2:K + 1]
        n_k = sig.sum(axis=-1)
        total = np.where(sig, rel, 0.0).sum(axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):
            cost = np.where(n_k > 0, total / np.maximum(n_k, 1), 0.0)
    elif method == "sum":
        cost = rel.sum(axis=-1)
    else:
        cost = np.sqrt(np.sum(rel**2, axis=-1))
    cost = np.where(analysis.fundamental_detected, cost, np.inf)
    return float(cost) if np.ndim(cost) == 0 else cost


def zero_cost_band(ff_grid, cost):
    """The widest contiguous run of grid points with J = 0, as ``(low, high)``, or ``None``.

    Parameters
    ----------
    ff_grid : array_like
        Sorted FF values, A.
    cost : array_like
        J at each of them.

    Examples
    --------
    >>> zero_cost_band([0, 1, 2, 3, 4], [0.3, 0.0, 0.0, 0.2, 0.0])
    (1.0, 2.0)
    """
    ff = np.asarray(ff_grid, dtype=float)
    zero = np.asarray(cost) == 0.0
    best, run_start, best_len = None, None, 0
    for j, z in enumerate(np.append(zero, False)):
        if z and run_start is None:
            run_start = j
        elif not z and run_start is not None:
            # widest in FF; ties go to the lower band (deterministic)
            width = ff[j - 1] - ff[run_start]
            if best is None or width > best[1] - best[0] or (j - run_start) > best_len and width == best[1] - best[0]:
                best, best_len = (float(ff[run_start]), float(ff[j - 1])), j - run_start
            run_start = None
    return best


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
        Simulations run.
    settings : LoopSettings
        The model the search ran on.
    """

    ff_opt: float
    cost_opt: float
    cost_uncompensated: float
    ff_grid: np.ndarray
    cost: np.ndarray
    significant: tuple
    band: tuple | None
    method: str
    harmonics: int
    eta: float
    n_runs: int
    settings: object = field(repr=False, default=None)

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


def tune_feedforward(*, ff_min: float = 0.0, ff_max: float = 30.0, coarse_points: int = 31,
                     refine_levels: int = 2, refine_points: int = 21, method: str = "paper",
                     harmonics: int = 10, eta: float = 0.95, skip_periods: int = 1,
                     floor_ratio: float = DEFAULT_FLOOR_RATIO, progress=None,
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
        points between the neighbours of the best point so far.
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
        Model options of :func:`~shaketable_lab.simulate.simulate_batch`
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
    from .simulate import MAX_CURRENT_A, run_memory_bytes

    ff_min = _validate.nonnegative("ff_min", ff_min)
    ff_max = _validate.positive("ff_max", ff_max)
    _validate.at_most("ff_max", ff_max, MAX_CURRENT_A, "A", "the model's current range")
    if ff_max <= ff_min:
        raise _validate.ParameterError(f"{{0}} must exceed {{1}} = {ff_min:g}, got {ff_max:g}",
                                       "ff_max", "ff_min")
    coarse_points = _validate.whole_number("coarse_points", coarse_points, minimum=3)
    refine_levels = _validate.whole_number("refine_levels", refine_levels, minimum=0)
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
    planned = coarse_points + (ff_min > 0) + refine_levels * refine_points + 1
    evaluated: dict[float, tuple[float, tuple]] = {}
    state = {"settings": None}

    def evaluate(ffs):
        ffs = np.array(sorted(set(float(f) for f in ffs) - evaluated.keys()))
        if ffs.size == 0:
            return
        batch = simulate_batch(ffs, store=("y",), **simulation)
        state["settings"] = batch.settings
        analysis = analyze_simulation(batch, harmonics=harmonics, skip_periods=skip_periods,
                                      eta=eta, floor_ratio=floor_ratio)
        costs = np.atleast_1d(hosidf_cost(analysis, method=method))  # inf: the stage is stuck
        # the output is the table's position, in the reference's units: one that follows less
        # than MIN_MOTION_RATIO of the reference does not move either
        still = analysis.amplitude[..., 1] < MIN_MOTION_RATIO * np.abs(analysis.U[..., 1])
        costs = np.where(np.atleast_1d(still), np.inf, costs)
        sig = analysis.significant
        for j, ff in enumerate(ffs):
            evaluated[ff] = (float(costs[j]), tuple(int(k) for k in np.nonzero(sig[j, 2:])[0] + 2))
        if progress is not None:
            progress(len(evaluated), planned)

    def table():
        grid = np.array(sorted(evaluated))
        return grid, np.array([evaluated[f][0] for f in grid])

    grid0 = np.linspace(ff_min, ff_max, coarse_points)
    evaluate(np.append(grid0, 0.0))
    grid, cost = table()
    if not np.any(np.isfinite(cost)):
        raise ValueError(
            f"the stage does not move at any FF in [{ff_min:g}, {ff_max:g}] A: the output has "
            "no fundamental above the noise floor (friction exceeds the drive), so no FF* can "
            "be chosen; lower the friction or raise ff_max")
    for _ in range(refine_levels):
        grid, cost = table()
        band = zero_cost_band(grid, cost) if cost.min() == 0.0 else None
        if band is not None:
            lo_i, hi_i = np.searchsorted(grid, band[0]), np.searchsorted(grid, band[1])
        else:
            lo_i = hi_i = int(np.argmin(cost))
        lo = grid[max(lo_i - 1, 0)]
        hi = grid[min(hi_i + 1, grid.size - 1)]
        if band is not None:  # refine both edges of the band, where J leaves zero
            evaluate(np.concatenate([np.linspace(lo, grid[lo_i], refine_points // 2 + 1),
                                     np.linspace(grid[hi_i], hi, refine_points // 2 + 1)]))
        else:
            evaluate(np.linspace(lo, hi, refine_points))
    grid, cost = table()
    band = zero_cost_band(grid, cost) if cost.min() == 0.0 else None
    if band is not None:
        ff_opt = 0.5 * (band[0] + band[1])
        evaluate([ff_opt])
        grid, cost = table()
    else:
        ff_opt = float(grid[int(np.argmin(cost))])  # ties: the smallest FF
    sig = tuple(evaluated[f][1] for f in grid)
    if progress is not None:  # the plan counted points that coincided: report completion
        progress(len(evaluated), len(evaluated))
    return TuningResult(ff_opt=float(ff_opt), cost_opt=evaluated[float(ff_opt)][0],
                        cost_uncompensated=evaluated[0.0][0], ff_grid=grid, cost=cost,
                        significant=sig, band=band, method=method, harmonics=harmonics, eta=eta,
                        n_runs=len(evaluated), settings=state["settings"])


def cost_weakness_examples() -> dict:
    """Numbers that show the weaknesses of Eq. 7 on synthetic spectra.

    Returns a dict with, for each weakness, the costs being compared:

    * ``"division_by_NK"``: a spectrum with one significant harmonic
      (:math:`|Y_3|/|Y_1| = 10^{-3}`) and the same spectrum plus a small significant
      fifth harmonic (1e-5): Eq. 7 scores the second *lower* although it
      has strictly more distortion; ``"sum"`` scores it higher.
    * ``"depends_on_K"``: the same spectrum (1e-3 at k = 3, 1e-4 at k = 9)
      scored with K = 5 and K = 10.

    Examples
    --------
    >>> ex = cost_weakness_examples()
    >>> ex["division_by_NK"]["paper"][1] < ex["division_by_NK"]["paper"][0]
    True
    """
    from .hosidf import analyze_harmonics

    fs, f0, N = 200.0, 1.0, 6
    t = np.arange(int(fs * (N + 1))) / fs
    u = np.cos(2 * np.pi * f0 * t)

    def record(levels):
        y = u.copy()
        for k, a in levels.items():
            y = y + a * np.cos(2 * np.pi * k * f0 * t)
        return analyze_harmonics(u, y, fs_hz=fs, f0_hz=f0, harmonics=10)

    a = record({3: 1e-3})
    b = record({3: 1e-3, 5: 1e-5})
    c = record({3: 1e-3, 9: 1e-4})
    return {
        "division_by_NK": {m: (hosidf_cost(a, method=m), hosidf_cost(b, method=m))
                           for m in COST_METHODS},
        "depends_on_K": {"K=5": hosidf_cost(c, max_harmonic=5),
                         "K=10": hosidf_cost(c, max_harmonic=10)},
    }


def cost_across_seeds(ff_gain: float, seeds=range(8), *, method: str = "paper",
                      harmonics: int = 10, eta: float = 0.95, **simulation) -> np.ndarray:
    """J at one FF gain for several noise realisations (one seed each).

    Where only noise is left (a linear plant, or an optimum whose residual
    is below the noise) Eq. 7 flickers between 0 and noise-level values
    from seed to seed: the F-test's false alarms.  At ``FF = F_c`` on the
    shake table with ±0.1 mm of noise it does not: a systematic residual
    keeps the same harmonics significant (see :func:`significance_across_seeds`
    and :func:`feedforward_residual`).

    Parameters
    ----------
    ff_gain : float
        Feedforward gain, A.
    seeds : iterable of int
        Noise seeds.
    method, harmonics, eta
        As for :func:`hosidf_cost` and the analysis.
    **simulation
        Model options of :func:`~shaketable_lab.simulate.simulate`.

    Returns
    -------
    numpy.ndarray
        One cost per seed.
    """
    from .simulate import simulate

    costs = []
    for seed in seeds:
        res = simulate(ff_gain=ff_gain, seed=seed, **simulation)
        costs.append(hosidf_cost(analyze_simulation(res, harmonics=harmonics, eta=eta), method=method))
    return np.array(costs)


def optimum_by_method(methods=COST_METHODS, **tuning) -> dict:
    """Tune once per cost and return ``{method: TuningResult}`` (the same model and noise).

    Parameters
    ----------
    methods : sequence of str
        Names from :data:`COST_METHODS`.
    **tuning
        Options of :func:`tune_feedforward` (model, noise, grid), shared by every method.

    Examples
    --------
    >>> res = optimum_by_method(("paper", "sum"), ff_max=4.0, coarse_points=9, refine_levels=1, periods=3)
    >>> sorted(res)
    ['paper', 'sum']
    """
    if "method" in tuning:
        raise ValueError("optimum_by_method sets method itself; pass methods=(...)")
    return {m: tune_feedforward(method=m, **tuning) for m in methods}


@dataclass(frozen=True, eq=False)
class SeedStudy:
    """The same run repeated with different noise seeds (:func:`significance_across_seeds`).

    Attributes
    ----------
    ff_gain : float
        Feedforward gain, A.
    seeds : tuple of int
        The noise seeds, one run each.
    cost : numpy.ndarray
        J (Eq. 7) per seed.
    significant : tuple of tuple of int
        The η-significant harmonics k >= 2 of each seed.
    amplitude_m : numpy.ndarray
        :math:`|\\bar Y(k\\omega_0)|` per seed and k = 0…K, m.
    threshold_m : numpy.ndarray
        :math:`\\sqrt{F^\\eta\\,\\sigma^2_{\\bar Y}(k\\omega_0)}` per seed and k, m: the amplitude a
        harmonic must exceed to be significant.
    """

    ff_gain: float
    seeds: tuple
    cost: np.ndarray
    significant: tuple
    amplitude_m: np.ndarray
    threshold_m: np.ndarray

    def set_counts(self) -> dict:
        """``{significant set: number of seeds}``, most frequent first."""
        counts: dict = {}
        for s in self.significant:
            counts[s] = counts.get(s, 0) + 1
        return dict(sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))

    def most_common_set(self) -> tuple:
        """``(set, count)`` of the significant set seen most often."""
        return next(iter(self.set_counts().items()))

    def rows(self, k: int = 3) -> list[dict]:
        """One row per seed: the significant set, J, and harmonic ``k`` against its threshold."""
        return [{"seed": seed, "significant": ", ".join(map(str, sig)) or "none",
                 "J": _g4(cost), f"amplitude_{k}_m": _g4(amp[k]), f"threshold_{k}_m": _g4(thr[k])}
                for seed, sig, cost, amp, thr in zip(self.seeds, self.significant, self.cost,
                                                      self.amplitude_m, self.threshold_m)]


def significance_across_seeds(ff_gain: float, seeds=range(8), *, harmonics: int = 10,
                              eta: float = 0.95, **simulation) -> SeedStudy:
    """Repeat one run with several noise seeds and record what Eq. 8 flags each time.

    A harmonic flagged by chance (a false alarm) changes from seed to seed;
    one flagged for every seed is really in the output.

    Parameters
    ----------
    ff_gain : float
        Feedforward gain, A.
    seeds : iterable of int
        Noise seeds.
    harmonics, eta
        As for :func:`~shaketable_lab.hosidf.analyze_simulation`.
    **simulation
        Model options of :func:`~shaketable_lab.simulate.simulate_batch`
        (friction, noise_m, periods, …).

    Returns
    -------
    SeedStudy

    Examples
    --------
    >>> s = significance_across_seeds(0.0, seeds=range(2), noise_m=1e-5, periods=4)
    >>> s.significant[0]
    (3, 5, 7, 9)
    """
    seeds = tuple(int(s) for s in seeds)
    if not seeds:
        raise ValueError("seeds must not be empty")
    if "ff_gains" in simulation or "store" in simulation or "seed" in simulation:
        raise ValueError("significance_across_seeds sets ff_gains, store and seed itself")
    costs, sig, amp, thr = [], [], [], []
    for seed in seeds:
        batch = simulate_batch([ff_gain], seed=seed, store=("y",), **simulation)
        a = analyze_simulation(batch, harmonics=harmonics, eta=eta)
        costs.append(float(np.atleast_1d(hosidf_cost(a))[0]))
        sig.append(tuple(int(k) for k in np.nonzero(a.significant[0, 2:])[0] + 2))
        amp.append(a.amplitude[0])
        thr.append(np.sqrt(a.threshold * a.variance[0]))
    return SeedStudy(float(ff_gain), seeds, np.array(costs), tuple(sig), np.array(amp), np.array(thr))


@dataclass(frozen=True, eq=False)
class BandPrediction:
    """The zero-cost band around :math:`FF^* = F_c` predicted from the harmonic formula.

    Attributes
    ----------
    half_width_a : float
        :math:`h = \\min_k h_k`, A: J = 0 while :math:`|F_c - FF| < h`.
    binding_harmonic : int
        The k that sets h (the last to fall below its threshold).
    per_harmonic_a : numpy.ndarray
        :math:`h_k` for k = 0…K, A (``nan`` for k < 3 and the even k, where the formula predicts no harmonic).
    """

    half_width_a: float
    binding_harmonic: int
    per_harmonic_a: np.ndarray


def predicted_band_half_width(analysis: HarmonicAnalysis, *, gains=None) -> BandPrediction:
    """Half-width of the zero-cost band, from the harmonic formula and the record's noise floor.

    Harmonic k of the formula, :math:`|Y_k| = \\tfrac{4|F_c-FF|}{\\pi k}|P_s(jk\\omega_0)|`
    (odd k >= 3), passes Eq. 8 when :math:`|Y_k| > \\sqrt{F^\\eta}\\,\\sigma_{\\bar Y}(k\\omega_0)`,
    so it stays undetected within :math:`|F_c - FF| < h_k = \\sqrt{F^\\eta}\\,
    \\sigma_{\\bar Y}(k\\omega_0)\\,\\pi k/(4|P_s(jk\\omega_0)|)`, and J = 0 within the
    smallest :math:`h_k`.  The noise floor :math:`\\sigma_{\\bar Y}` is read from
    ``analysis``, a record taken at (or near) :math:`FF = F_c`; a systematic
    residual at the optimum (see :func:`feedforward_residual`) is ignored, so
    the prediction holds only where that residual is below the threshold.

    Parameters
    ----------
    analysis : HarmonicAnalysis
        One record (no batch axis), at FF close to F_c.
    gains : PDGains or None
        The loop's gains (default: the paper's).

    Returns
    -------
    BandPrediction

    Examples
    --------
    >>> from shaketable_lab import simulate
    >>> a = analyze_simulation(simulate(ff_gain=2.0, noise_m=1e-5, seed=2019))
    >>> p = predicted_band_half_width(a)
    >>> p.binding_harmonic, bool(1e-4 < p.half_width_a < 3e-3)
    (3, True)
    """
    from . import theory
    from .control_design import PAPER_GAINS

    if analysis.Y.ndim != 1:
        raise ValueError("predicted_band_half_width needs a single record, not a batch")
    gains = PAPER_GAINS if gains is None else gains
    k = analysis.k
    if k[-1] < 3:
        raise ValueError("the analysis must reach at least k = 3")
    Ps = np.abs(theory.process_sensitivity(k * analysis.f0_hz, gains))
    thr = np.sqrt(analysis.threshold * analysis.variance)
    h = np.full(k.size, np.nan)
    odd = (k % 2 == 1) & (k >= 3)
    h[odd] = thr[odd] * np.pi * k[odd] / (4.0 * Ps[odd])
    j = int(np.nanargmin(h))
    return BandPrediction(float(h[j]), int(k[j]), h)


@dataclass(frozen=True, eq=False)
class FeedforwardResidual:
    """What is left of the friction after the feedforward, and the harmonics it makes.

    Attributes
    ----------
    mismatch_a : numpy.ndarray
        Per sample, the net current the plant felt from feedforward and
        friction, :math:`FF\\,\\overline{\\mathrm{sgn}} - \\tilde F`, A (see :func:`feedforward_residual`).
    period_mean_a : numpy.ndarray
        ``mismatch_a`` averaged over the analysed periods (one period, P samples), A.
    k : numpy.ndarray
        Harmonic numbers 0…K.
    predicted_m : numpy.ndarray
        :math:`|P_s(jk\\omega_0)\\,\\bar D(k\\omega_0)|`, m: the position harmonics the mismatch makes.
    measured_m : numpy.ndarray
        :math:`|\\bar Y(k\\omega_0)|` of the measured position, m.
    threshold_m : numpy.ndarray
        :math:`\\sqrt{F^\\eta\\sigma^2_{\\bar Y}}`, m: the detection threshold of the record.
    current_rms_a : float
        RMS of the drive current over the analysed periods, A.
    d_term_noise_rms_a : float
        :math:`K_D f_s a\\sqrt{2/3}`, A: the RMS current the unfiltered D term makes of uniform noise ±a.
    velocity_jitter_m_s : float
        :math:`K_D a / K_f`, m/s: how far the noise throws the stage's velocity (unfiltered D term).
    window_s : float
        :math:`K_D a /(K_f A\\omega_0^2)`, s: the time around a reversal in which that
        jitter can flip the sign of the velocity.
    """

    mismatch_a: np.ndarray
    period_mean_a: np.ndarray
    k: np.ndarray
    predicted_m: np.ndarray
    measured_m: np.ndarray
    threshold_m: np.ndarray
    current_rms_a: float
    d_term_noise_rms_a: float
    velocity_jitter_m_s: float
    window_s: float

    def rows(self, k_min: int = 2) -> list[dict]:
        """One row per harmonic: predicted from the mismatch, measured, and the threshold."""
        return [{"k": int(k), "predicted_m": _g4(self.predicted_m[k]), "measured_m": _g4(self.measured_m[k]),
                 "difference_pct": round(100 * (self.predicted_m[k] / self.measured_m[k] - 1), 1),
                 "threshold_m": _g4(self.threshold_m[k]),
                 "significant": bool(self.measured_m[k] > self.threshold_m[k])}
                for k in self.k[k_min:]]


def feedforward_residual(result, *, harmonics: int = 10, skip_periods: int = 1,
                         eta: float = 0.95) -> FeedforwardResidual:
    """Recover from a run the friction the feedforward failed to cancel, and its harmonics.

    Between samples the current :math:`i_k` is held and
    :math:`K_f\\ddot x = i - F(\\dot x)`; integrating twice over the two
    samples around :math:`t_k` gives exactly

    .. math:: K_f\\,\\frac{x_{k+1} - 2x_k + x_{k-1}}{T^2} = \\frac{i_{k-1} + i_k}{2} - \\tilde F_k ,

    with :math:`\\tilde F_k` the triangle-weighted mean of the friction over
    :math:`[t_{k-1}, t_{k+1}]`, switches inside the samples included.  The
    mismatch is :math:`d_k = FF\\,(s_{k-1} + s_k)/2 - \\tilde F_k` with
    :math:`s_k` the feedforward's sign.  It enters where the friction does, so
    the position harmonics it makes are :math:`P_s(jk\\omega_0)\\,\\bar D(k\\omega_0)`
    with :math:`P_s = 1/(K_f s^2 + K_D s + K_P)` (continuous approximation of
    the sampled loop).

    Parameters
    ----------
    result : SimulationResult
        One run of :func:`~shaketable_lab.simulate.simulate` with a sine reference.
    harmonics, skip_periods, eta
        As for :func:`~shaketable_lab.hosidf.analyze_simulation`.

    Returns
    -------
    FeedforwardResidual

    Examples
    --------
    >>> from shaketable_lab import simulate
    >>> res = feedforward_residual(simulate(ff_gain=0.0, periods=4))
    >>> bool(abs(res.predicted_m[3] / res.measured_m[3] - 1) < 0.01)
    True
    """
    from . import theory
    from .hosidf import analyze_harmonics, cut_periods

    s = result.settings
    if s.f0_hz is None:
        raise ValueError("feedforward_residual needs a periodic (sine) reference")
    fs = s.fs_hz
    n = result.t.size
    _, _, rdot, _ = s.reference.sample(n, fs)
    if s.ff_sign == "measured":
        direction = np.r_[0.0, np.diff(result.y)]
    else:
        direction = np.asarray(rdot)
    sign = np.sign(direction)
    x, i = result.x, result.i
    K_f = s.plant.K_f
    acc = K_f * (x[2:] - 2.0 * x[1:-1] + x[:-2]) * fs * fs
    f_tilde = 0.5 * (i[:-2] + i[1:-1]) - acc
    mismatch = np.r_[0.0, result.ff_gain * 0.5 * (sign[:-2] + sign[1:-1]) - f_tilde, 0.0]
    kw = dict(fs_hz=fs, f0_hz=s.f0_hz, harmonics=harmonics, skip_periods=skip_periods, eta=eta)
    D = analyze_harmonics(result.r, mismatch, check_input=False, **kw)
    Y = analyze_harmonics(result.r, result.y, **kw)
    Ps = theory.process_sensitivity(D.k * s.f0_hz, s.gains)
    periods = cut_periods(mismatch, fs, s.f0_hz, skip_periods)
    start = skip_periods * periods.shape[-1]
    a = s.noise_m
    g = s.gains
    jitter = g.K_D * a / K_f
    accel = s.amplitude_m * (2.0 * np.pi * s.f0_hz) ** 2
    return FeedforwardResidual(
        mismatch_a=mismatch, period_mean_a=periods.mean(axis=0), k=D.k,
        predicted_m=np.abs(Ps * D.Y), measured_m=Y.amplitude,
        threshold_m=np.sqrt(Y.threshold * Y.variance),
        current_rms_a=float(np.sqrt(np.mean(i[start:start + periods.size] ** 2))),
        d_term_noise_rms_a=float(g.K_D * fs * a * np.sqrt(2.0 / 3.0)),
        velocity_jitter_m_s=float(jitter), window_s=float(jitter / accel))


def cost_shape_rows(ff_gains, *, harmonics: int = 10, eta: float = 0.95, **simulation) -> list[dict]:
    """J(FF) simulated against the harmonic formula, one row per FF (the V of chapter 7).

    The formula (:func:`shaketable_lab.theory.predicted_harmonics`) gives the
    fixed-set sum :math:`J_\\Sigma(FF) = \\sum_{k\\ \\mathrm{odd}}|Y_k|/|\\bar Y(\\omega_0)|`; the
    rows also hold Eq. 7 and its set of significant harmonics.

    Parameters
    ----------
    ff_gains : array_like
        Feedforward gains, A (one batch, one noise draw).
    harmonics, eta
        As for :func:`~shaketable_lab.hosidf.analyze_simulation`.
    **simulation
        Model options of :func:`~shaketable_lab.simulate.simulate_batch`; the
        formula uses the friction's Coulomb level and the loop's gains.

    Returns
    -------
    list of dict
        Keys ``FF_A``, ``J_sum``, ``J_sum_formula``, ``difference_pct``, ``J_paper``,
        ``N_K`` and ``significant``.
    """
    from . import theory
    from .friction import Coulomb

    if "ff_gains" in simulation or "store" in simulation:
        raise ValueError("cost_shape_rows sets ff_gains and store itself")
    ff = np.atleast_1d(np.asarray(ff_gains, dtype=float))
    batch = simulate_batch(ff, store=("y",), **simulation)
    a = analyze_simulation(batch, harmonics=harmonics, eta=eta)
    j_sum = np.atleast_1d(hosidf_cost(a, method="sum"))
    j_paper = np.atleast_1d(hosidf_cost(a))
    friction = simulation.get("friction") or Coulomb(2.0)
    rows = []
    for j, f in enumerate(ff):
        pred = theory.predicted_harmonics(coulomb_a=friction.coulomb_a, ff_gain=float(f),
                                          f0_hz=batch.settings.f0_hz, harmonics=harmonics,
                                          gains=batch.settings.gains)
        formula = float(np.nansum(pred[2:]) / a.amplitude[j, 1])
        sig = np.nonzero(a.significant[j, 2:])[0] + 2
        rows.append({"FF_A": float(f), "J_sum": _g4(j_sum[j]), "J_sum_formula": _g4(formula),
                     "difference_pct": round(100 * (formula / j_sum[j] - 1), 2) if formula else None,
                     "J_paper": _g4(j_paper[j]), "N_K": int(sig.size),
                     "significant": ", ".join(map(str, sig)) or "none"})
    return rows
