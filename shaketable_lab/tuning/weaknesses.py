"""The weaknesses of Eq. 7 in numbers, and the three costs' optima compared.

* :func:`cost_weakness_examples` — synthetic spectra on which dividing by
  :math:`N_K` rewards more small harmonics and J's level moves with K;
* :func:`cost_across_seeds` and :func:`significance_across_seeds` — one run
  repeated over noise seeds: false alarms flicker, a systematic residual does not;
* :func:`optimum_by_method` — one search per cost on the same model and noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.simulation import simulate_batch
from shaketable_lab.tuning._digits import _g4
from shaketable_lab.tuning.costs import COST_METHODS, hosidf_cost
from shaketable_lab.tuning.search import TuningResult, tune_feedforward

__all__ = ["cost_weakness_examples", "cost_across_seeds", "optimum_by_method", "SeedStudy",
           "significance_across_seeds"]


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
    from shaketable_lab.hosidf import analyze_harmonics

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
        Model options of :func:`~shaketable_lab.simulation.simulate`.

    Returns
    -------
    numpy.ndarray
        One cost per seed.
    """
    from shaketable_lab.simulation import simulate

    costs = []
    for seed in seeds:
        res = simulate(ff_gain=ff_gain, seed=seed, **simulation)
        costs.append(hosidf_cost(analyze_simulation(res, harmonics=harmonics, eta=eta), method=method))
    return np.array(costs)


def optimum_by_method(methods=COST_METHODS, **tuning) -> dict[str, TuningResult]:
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
    seeds: tuple[int, ...]
    cost: np.ndarray
    significant: tuple[tuple[int, ...], ...]
    amplitude_m: np.ndarray
    threshold_m: np.ndarray

    def set_counts(self) -> dict[tuple[int, ...], int]:
        """``{significant set: number of seeds}``, most frequent first."""
        counts: dict = {}
        for s in self.significant:
            counts[s] = counts.get(s, 0) + 1
        return dict(sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))

    def most_common_set(self) -> tuple[tuple[int, ...], int]:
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
        Model options of :func:`~shaketable_lab.simulation.simulate_batch`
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


