"""The F-test on pure noise: noise-only records, the flagged fraction and the calibration of η.

Pure noise should flag a fraction 1 − η of the bins tested;
:func:`noise_only_analysis` builds white-noise records,
:func:`flagged_fraction` counts the flags, :func:`with_eta` re-tests at another
η and :func:`calibration` sets the flagged fraction beside 1 − η.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.hosidf.analysis import HarmonicAnalysis, analyze_harmonics

__all__ = ["noise_only_analysis", "flagged_fraction", "calibration", "with_eta"]


def noise_only_analysis(*, n_trials: int = 2000, n_periods: int = 6, samples_per_period: int = 64,
                        harmonics: int = 20, noise_m: float = 1e-3, eta: float = 0.95,
                        seed=0) -> HarmonicAnalysis:
    """Analyse many records that hold a clean fundamental plus uniform noise only.

    Every harmonic k >= 2 is then pure noise, so the fraction flagged by
    Eq. 8 should be 1 − η: the calibration check of the test.

    Parameters
    ----------
    n_trials : int
        Number of independent records (a batch).
    n_periods : int
        Periods analysed per record (one more is simulated and skipped).
    samples_per_period : int
        Samples per period P (> 2K).
    harmonics : int
        Highest harmonic K.
    noise_m : float
        Noise amplitude a: uniform on (−a, a).
    eta : float
        Confidence level.
    seed : int or numpy.random.Generator

    Returns
    -------
    HarmonicAnalysis
        With a leading batch axis of length ``n_trials``.
    """
    from shaketable_lab.simulation.signals import as_generator

    n_trials = _validate.whole_number("n_trials", n_trials, minimum=1)
    n_periods = _validate.whole_number("n_periods", n_periods, minimum=2)
    P = _validate.whole_number("samples_per_period", samples_per_period, minimum=4)
    noise_m = _validate.positive("noise_m", noise_m)
    rng = as_generator(seed)
    t = np.arange(P * (n_periods + 1)) / P
    u = np.cos(2 * np.pi * t)
    y = u + rng.uniform(-noise_m, noise_m, (n_trials, t.size))
    return analyze_harmonics(u, y, fs_hz=float(P), f0_hz=1.0, harmonics=harmonics, eta=eta)


def flagged_fraction(analysis: HarmonicAnalysis, k_min: int = 2) -> float:
    """Fraction of the bins k >= ``k_min`` flagged significant (over a batch, too).

    Parameters
    ----------
    analysis : HarmonicAnalysis
    k_min : int
        Lowest harmonic counted.
    """
    return float(np.mean(analysis.significant[..., k_min:]))


def calibration(etas=(0.8, 0.9, 0.95, 0.99), *, n_trials: int = 2000, seed=2) -> list[tuple]:
    """Flagged fraction of pure-noise bins for several η: ``[(eta, fraction, expected), …]``.

    A calibrated test gives ``fraction ≈ expected = 1 − η`` within the sampling
    error of the ``n_trials × (K − 1)`` bins (see :func:`noise_only_analysis`).

    Parameters
    ----------
    etas : sequence of float
        Confidence levels in (0, 1).
    n_trials : int
        Noise-only records per level.
    seed : int
        Seed of the noise (the same records for every η).
    """
    out = []
    for eta in etas:
        a = noise_only_analysis(n_trials=n_trials, eta=eta, seed=seed)
        out.append((float(eta), round(flagged_fraction(a), 4), round(1.0 - float(eta), 4)))
    return out



def with_eta(analysis: HarmonicAnalysis, eta: float) -> HarmonicAnalysis:
    """The same records tested at another confidence level η (nothing is re-simulated).

    Parameters
    ----------
    analysis : HarmonicAnalysis
    eta : float
        The new confidence level, in (0, 1).

    Examples
    --------
    >>> a = noise_only_analysis(n_trials=50, seed=1)
    >>> with_eta(a, 0.99).threshold > a.threshold
    True
    """
    eta = _validate.in_open_interval("eta", eta, 0.0, 1.0)
    return dataclasses.replace(analysis, eta=eta)
