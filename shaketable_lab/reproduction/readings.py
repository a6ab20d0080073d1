"""Readings of the paper's garbled statistics, Eq. 4–6, and Bessel's correction."""

from __future__ import annotations

import math

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.hosidf import f_critical

__all__ = ["bessel_equivalent_eta", "equation_readings"]


def bessel_equivalent_eta(eta: float = 0.95, n_periods: int = 9) -> float:
    """The η that the no-Bessel variance (1/N² in Eq. 4) amounts to in the Eq. 8 test.

    Dividing by :math:`N^2` instead of :math:`N^2 - N` lowers every
    :math:`\\sigma^2_{\\bar Y}` by :math:`(N-1)/N`; the test
    :math:`|\\bar Y|^2/\\sigma^2 > F^\\eta` then passes exactly when the
    library's ratio exceeds :math:`F^\\eta (N-1)/N`, i.e. at the confidence
    level :math:`\\eta' = \\mathrm{cdf}_{F_{2,2(N-1)}}(F^\\eta (N-1)/N)`.

    Parameters
    ----------
    eta : float
        Nominal confidence level, in (0, 1).
    n_periods : int
        N (>= 2).

    Returns
    -------
    float

    Examples
    --------
    >>> round(bessel_equivalent_eta(0.95, 9), 4)
    0.9337
    """
    from scipy import stats

    N = _validate.whole_number("n_periods", n_periods, minimum=2)
    F = f_critical(eta, N)
    return float(stats.f.cdf(F * (N - 1) / N, 2, 2 * (N - 1)))


def _sig_set(mask) -> str:
    ks = [int(k) for k in np.nonzero(mask)[0] if k >= 1]
    return ", ".join(map(str, ks)) if ks else "none"


def equation_readings(analysis) -> list[dict]:
    """Each reading of the paper's Eq. 4–6 applied to one record, against the library's.

    For Eq. 4 the alternative variances replace :math:`\\sigma^2_{\\bar Y}(k\\omega_0)`
    in Eq. 8; for Eq. 5 the alternative averages are used *as if* Eq. 8 took
    the pooled :math:`\\bar\\sigma^2` (the paper does not say it does; the
    library's Eq. 8 uses the per-harmonic variance).  Eq. 6 enters nothing.

    Parameters
    ----------
    analysis : HarmonicAnalysis
        One record (not a batch).

    Returns
    -------
    list of dict
        Keys ``equation``, ``reading``, ``library`` (yes/no), ``value / library's``
        (mean over k = 2…K for Eq. 4) and ``significant k`` (Eq. 8 with that reading).
    """
    if np.ndim(analysis.Y) != 1:
        raise ValueError("equation_readings needs a single record, not a batch")
    N = analysis.n_periods
    K = int(analysis.k[-1])
    dev = analysis.output_periods - analysis.Y[None, :]
    amp2 = np.abs(analysis.Y) ** 2
    F = analysis.threshold
    floor = analysis.amplitude > analysis.floor_ratio * analysis.amplitude[1]
    lib = analysis.variance

    def sig(var):
        with np.errstate(divide="ignore", invalid="ignore"):
            m = (amp2 / var > F) & floor
        m = np.array(m)
        m[0] = False
        return _sig_set(m)

    literal = np.abs(np.sum(dev**2, axis=0)) / (N * N - N)
    no_bessel = np.sum(np.abs(dev) ** 2, axis=0) / (N * N)
    eq5 = {"A": lib[2:].mean(), "B": lib[1:].sum() / (K - 1), "C": lib[1:].mean()}
    sigma = np.sqrt(lib)
    eq6_lib = float(np.mean((sigma[2:] - math.sqrt(eq5["A"])) ** 2))
    eq6_bessel = float(np.sum((sigma[1:] - sigma[1:].mean()) ** 2) / (K - 1))

    def ratio(v):
        return float(np.mean(v[2:] / lib[2:]))

    return [
        {"equation": "Eq. 4", "reading": "|Y_n − Ȳ|², divided by N² − N", "library": "yes",
         "value / library's": 1.0, "significant k": sig(lib)},
        {"equation": "Eq. 4", "reading": "(Y_n − Ȳ)² as printed (complex), modulus of the sum",
         "library": "no", "value / library's": ratio(literal), "significant k": sig(literal)},
        {"equation": "Eq. 4", "reading": "|Y_n − Ȳ|², divided by N² (no Bessel correction)",
         "library": "no", "value / library's": ratio(no_bessel), "significant k": sig(no_bessel)},
        {"equation": "Eq. 5", "reading": "σ²(kω0) averaged over k = 2…K (÷ K − 1)", "library": "yes",
         "value / library's": 1.0, "significant k": sig(np.full_like(lib, eq5["A"]))},
        {"equation": "Eq. 5", "reading": "Σ over k = 1…K ÷ (K − 1), as printed", "library": "no",
         "value / library's": float(eq5["B"] / eq5["A"]),
         "significant k": sig(np.full_like(lib, eq5["B"]))},
        {"equation": "Eq. 5", "reading": "plain mean over k = 1…K (÷ K)", "library": "no",
         "value / library's": float(eq5["C"] / eq5["A"]),
         "significant k": sig(np.full_like(lib, eq5["C"]))},
        {"equation": "Eq. 6", "reading": "mean of (σ_k − √Eq. 5)² over k = 2…K", "library": "yes",
         "value / library's": 1.0, "significant k": "(enters no test)"},
        {"equation": "Eq. 6", "reading": "sample variance of σ_k over k = 1…K (÷ K − 1, Bessel)",
         "library": "no", "value / library's": eq6_bessel / eq6_lib if eq6_lib > 0 else float("nan"),
         "significant k": "(enters no test)"},
    ]
