"""The feedforward's sign taken from the measured position, and FF* as a function of the noise.

With uniform noise ±a the sign of the backward difference
:math:`\\mathrm{sgn}(y_k - y_{k-1})` is right only with probability
:func:`sign_agreement_probability`; the mean feedforward is a smooth function
of the velocity (:func:`mean_measured_sign`,
:func:`measured_sign_fourier_coefficients`) whose harmonics are weak, so the
tuning raises FF to cancel the friction's third harmonic: FF* grows with the
noise (:func:`ff_opt_versus_noise`, :func:`estimated_ff_opt_measured`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import Coulomb
from shaketable_lab.simulation import FF_SIGN_SOURCES
from shaketable_lab.theory import sign_fourier_coefficients
from shaketable_lab.tuning import tune_feedforward

__all__ = ["MEASURED_SIGN_NOISE_LEVELS_M", "sign_agreement_probability", "mean_measured_sign",
           "SignAgreement", "measured_sign_agreement", "measured_sign_fourier_coefficients",
           "estimated_ff_opt_measured", "FFOptVersusNoise", "ff_opt_versus_noise"]


MEASURED_SIGN_NOISE_LEVELS_M = (0.0, 1e-5, 2e-5, 3e-5, 4e-5, 5e-5, 6e-5, 7e-5, 8e-5)
"""Noise amplitudes (m) of the book's FF*-versus-noise study, 0 to ±80 µm."""
def _sampling(amplitude_m, f0_hz, fs_hz):
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    fs_hz = _validate.positive("fs_hz", fs_hz)
    return amplitude_m, f0_hz, fs_hz

# ------------------------------------------------ the feedforward's sign from the measured position

def sign_agreement_probability(step_m, noise_m: float):
    """Probability that sgn(Δy) equals sgn(Δx) for uniform sensor noise ±a.

    The measured step over one sample is :math:`\\Delta y = \\Delta x + n_k - n_{k-1}`.
    The difference of two independent :math:`U(-a, a)` draws is triangular
    on :math:`(-2a, 2a)` with density :math:`(2a - |d|)/(4a^2)`, so for a
    true step of magnitude :math:`s = |\\Delta x|`

    .. math:: P = 1 - \\frac{(2a - s)^2}{8a^2} = 1 - \\tfrac12\\Big(1 - \\frac{s}{2a}\\Big)^2
              \\quad (s < 2a), \\qquad P = 1 \\quad (s \\ge 2a).

    Parameters
    ----------
    step_m : float or array_like
        True step magnitude :math:`|\\dot x|T`, m (>= 0).
    noise_m : float
        Noise half-width a, m (>= 0; 0 gives P = 1 for every s > 0).

    Returns
    -------
    float or numpy.ndarray

    Examples
    --------
    >>> float(sign_agreement_probability(0.0, 1e-5)), float(sign_agreement_probability(2e-5, 1e-5))
    (0.5, 1.0)
    """
    a = _validate.nonnegative("noise_m", noise_m)
    s = np.abs(np.asarray(step_m, dtype=float))
    if a == 0.0:
        p = np.where(s > 0, 1.0, 0.5)
    else:
        p = 1.0 - 0.5 * (1.0 - np.minimum(s / (2.0 * a), 1.0)) ** 2
    return float(p) if np.ndim(p) == 0 else p


def mean_measured_sign(step_m, noise_m: float):
    """Mean of sgn(Δy) for a positive true step: the feedforward's effective gain, 2P − 1.

    .. math:: \\bar g(s) = 1 - \\Big(1 - \\frac{s}{2a}\\Big)^2 \\quad (s < 2a), \\qquad 1 \\quad (s \\ge 2a).

    Parameters
    ----------
    step_m : float or array_like
        True step :math:`|\\dot x|T`, m (>= 0).
    noise_m : float
        Noise half-width a, m.

    Returns
    -------
    float or numpy.ndarray

    Examples
    --------
    >>> round(float(mean_measured_sign(1e-5, 1e-5)), 3)
    0.75
    """
    p = sign_agreement_probability(step_m, noise_m)
    return 2.0 * p - 1.0


@dataclass(frozen=True, eq=False)
class SignAgreement:
    """How often sgn(Δy) matched sgn(Δx) in a simulation, by true step size.

    Attributes
    ----------
    step_m : numpy.ndarray
        Mean true step magnitude in each bin, m.
    simulated : numpy.ndarray
        Fraction of samples with sgn(Δy) = sgn(Δx).
    predicted : numpy.ndarray
        :func:`sign_agreement_probability` at ``step_m``.
    counts : numpy.ndarray
        Samples per bin.
    noise_m : float
        The run's noise half-width, m.
    """

    step_m: np.ndarray
    simulated: np.ndarray
    predicted: np.ndarray
    counts: np.ndarray
    noise_m: float

    def as_rows(self) -> list[dict]:
        """One row per bin: step (µm), step/2a, simulated and predicted P, their difference."""
        return [{"true step |Δx| (µm)": 1e6 * s, "s / 2a": s / (2 * self.noise_m),
                 "P simulated": p_sim, "P predicted": p_pred,
                 "difference (points)": p_sim - p_pred, "samples": int(n)}
                for s, p_sim, p_pred, n in zip(self.step_m, self.simulated, self.predicted,
                                               self.counts)]


def measured_sign_agreement(result, bins: int = 8, skip_periods: int = 1) -> SignAgreement:
    """Compare the sign of the measured step with the true one in a simulation, bin by bin.

    Parameters
    ----------
    result : SimulationResult
        A run with noise (x and y stored).
    bins : int
        Number of equal bins of the true step magnitude, from 0 to its maximum (>= 1).
    skip_periods : int
        Periods dropped at the start.

    Returns
    -------
    SignAgreement
    """
    bins = _validate.whole_number("bins", bins, minimum=1)
    a = float(result.settings.noise_m)
    if a <= 0.0:
        raise ValueError("the run has no sensor noise: every sign agrees")
    start = skip_periods * result.samples_per_period() if result.f0_hz else 0
    dx = np.diff(np.asarray(result.x)[start:])
    dy = np.diff(np.asarray(result.y)[start:])
    keep = dx != 0.0
    dx, dy = dx[keep], dy[keep]
    s = np.abs(dx)
    edges = np.linspace(0.0, s.max() * (1 + 1e-12), bins + 1)
    idx = np.clip(np.digitize(s, edges) - 1, 0, bins - 1)
    agree = np.sign(dy) == np.sign(dx)
    counts = np.bincount(idx, minlength=bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        step = np.bincount(idx, weights=s, minlength=bins) / counts
        sim = np.bincount(idx, weights=agree.astype(float), minlength=bins) / counts
    return SignAgreement(step, sim, sign_agreement_probability(step, a), counts, a)


def measured_sign_fourier_coefficients(noise_m: float, harmonics: int = 10, *,
                                       amplitude_m: float = 0.1, f0_hz: float = 1.0,
                                       fs_hz: float = 10_000.0, n_points: int = 20_000) -> np.ndarray:
    """Sine-series coefficients g_k of the mean measured-sign waveform, k = 0…K.

    Over a period the true velocity is :math:`A\\omega_0\\sin\\theta` and the
    step :math:`s(\\theta) = A\\omega_0 T|\\sin\\theta|`; the mean feedforward
    per ampere is :math:`\\bar g(s(\\theta))\\,\\mathrm{sgn}(\\sin\\theta)`
    (:func:`mean_measured_sign`).  Its coefficients
    :math:`g_k = \\frac{1}{\\pi}\\int_0^{2\\pi}\\bar g\\,\\mathrm{sgn}(\\sin\\theta)\\sin k\\theta\\,d\\theta`
    are computed by the midpoint rule.  Without noise they are those of
    sgn, :math:`b_k = 4/(\\pi k)` (odd k).  When the noise exceeds half the
    largest step (:math:`\\beta = A\\omega_0 T/(2a) \\le 1`) the waveform is
    :math:`2\\beta\\sin\\theta - \\beta^2\\sin\\theta|\\sin\\theta|` and, in closed form,
    :math:`g_k/b_k = 2\\beta^2/(k^2 - 4)` for odd k >= 3.

    Parameters
    ----------
    noise_m : float
        Noise half-width a, m (>= 0).
    harmonics : int
        Highest harmonic K (>= 1).
    amplitude_m, f0_hz, fs_hz : float
        Reference amplitude (m), frequency (Hz) and the controller's sample rate (Hz).
    n_points : int
        Quadrature points over one period (>= 100).

    Returns
    -------
    numpy.ndarray
        Shape (K + 1,), dimensionless (A per A of FF).

    Examples
    --------
    >>> g = measured_sign_fourier_coefficients(7e-5, 5)
    >>> beta = 0.1 * 2 * np.pi * 1e-4 / (2 * 7e-5)
    >>> bool(abs(g[3] / (4 / (3 * np.pi)) - 2 * beta**2 / 5) < 1e-6)
    True
    """
    a = _validate.nonnegative("noise_m", noise_m)
    K = _validate.whole_number("harmonics", harmonics, minimum=1)
    amplitude_m, f0_hz, fs_hz = _sampling(amplitude_m, f0_hz, fs_hz)
    n_points = _validate.whole_number("n_points", n_points, minimum=100)
    if a == 0.0:
        return sign_fourier_coefficients(K)
    theta = (np.arange(n_points) + 0.5) * (2.0 * math.pi / n_points)
    sn = np.sin(theta)
    step = amplitude_m * 2.0 * math.pi * f0_hz / fs_hz * np.abs(sn)
    wave = mean_measured_sign(step, a) * np.sign(sn)
    k = np.arange(K + 1)
    return 2.0 * np.mean(wave[None, :] * np.sin(np.outer(k, theta)), axis=1)


def estimated_ff_opt_measured(noise_m: float, *, coulomb_a: float = 2.0, harmonic: int = 3,
                              amplitude_m: float = 0.1, f0_hz: float = 1.0,
                              fs_hz: float = 10_000.0) -> float:
    """FF that cancels one harmonic of friction with the measured-sign feedforward: F_c b_k/g_k.

    For noise above half the largest step (:math:`a \\ge A\\omega_0 T/2`) and
    k = 3 this is :math:`10 F_c\\,(a/(A\\omega_0 T))^2`: FF* grows with the
    square of the noise.

    Parameters
    ----------
    noise_m : float
        Noise half-width a, m.
    coulomb_a : float
        F_c, A.
    harmonic : int
        The odd harmonic k >= 3 to cancel (default 3, the largest).
    amplitude_m, f0_hz, fs_hz : float
        Reference amplitude (m), frequency (Hz), sample rate (Hz).

    Returns
    -------
    float
        A.

    Examples
    --------
    >>> round(estimated_ff_opt_measured(7e-5), 2)
    24.82
    """
    coulomb_a = _validate.nonnegative("coulomb_a", coulomb_a)
    k = _validate.whole_number("harmonic", harmonic, minimum=3)
    if k % 2 == 0:
        raise ValueError(f"harmonic must be odd (sgn has no even harmonics), got {k}")
    g = measured_sign_fourier_coefficients(noise_m, k, amplitude_m=amplitude_m, f0_hz=f0_hz,
                                           fs_hz=fs_hz)
    return float(coulomb_a * sign_fourier_coefficients(k)[k] / g[k])


@dataclass(frozen=True, eq=False)
class FFOptVersusNoise:
    """FF* found by the tuning over noise levels × seeds.

    Attributes
    ----------
    noise_m : numpy.ndarray
        Noise half-widths a, m, shape (n,).
    seeds : tuple of int
    ff_opt : numpy.ndarray
        FF*, A, shape (n, len(seeds)).
    ff_sign : str
        ``"measured"`` or ``"reference"``.
    coulomb_a : float
        F_c of the model, A.
    ff_max : float
        Upper end of the search, A.
    """

    noise_m: np.ndarray
    seeds: tuple[int, ...]
    ff_opt: np.ndarray
    ff_sign: str
    coulomb_a: float
    ff_max: float

    @property
    def median(self) -> np.ndarray:
        """Median FF* over the seeds at each noise level, A."""
        return np.median(self.ff_opt, axis=1)

    def closest_noise_m(self, target: float = 21.0) -> float:
        """The noise level (of the grid) whose median FF* is closest to ``target``, m.

        Parameters
        ----------
        target : float
            FF, A (default the paper's 21).
        """
        return float(self.noise_m[int(np.argmin(np.abs(self.median - float(target))))])

    def noise_for_median_m(self, target: float = 21.0) -> float:
        """Noise at which the median FF* first reaches ``target`` (linear interpolation), m.

        ``nan`` if the median never reaches it on the grid.

        Parameters
        ----------
        target : float
            FF, A.
        """
        med = self.median
        above = np.nonzero(med >= target)[0]
        if above.size == 0 or above[0] == 0:
            return float("nan") if above.size == 0 else float(self.noise_m[0])
        j = int(above[0])
        return float(np.interp(target, med[j - 1:j + 1], self.noise_m[j - 1:j + 1]))

    def as_rows(self, estimate: bool = False) -> list[dict]:
        """One row per noise level: the seeds' FF*, their median and spread.

        Parameters
        ----------
        estimate : bool
            Add the k = 3 estimate of :func:`estimated_ff_opt_measured` (for
            the measured sign; F_c for the reference sign) and its relative
            difference from the median.
        """
        rows = []
        for a, ffs, med in zip(self.noise_m, self.ff_opt, self.median):
            row = {"noise ±a (µm)": 1e6 * a,
                   "FF* per seed (A)": ", ".join(f"{v:.2f}" for v in ffs),
                   "median (A)": float(med), "min–max (A)": f"{ffs.min():.2f}–{ffs.max():.2f}"}
            if estimate:
                est = (estimated_ff_opt_measured(a, coulomb_a=self.coulomb_a)
                       if self.ff_sign == "measured" else self.coulomb_a)
                row["k = 3 estimate (A)"] = est
                row["estimate vs median (%)"] = 100.0 * (est - med) / med
            rows.append(row)
        return rows


_SWEEP_CACHE: dict = {}


def ff_opt_versus_noise(noise_levels_m=MEASURED_SIGN_NOISE_LEVELS_M, seeds=(0, 1, 2, 3), *,
                        ff_sign: str = "measured", coulomb_a: float = 2.0, ff_max: float = 40.0,
                        refine_levels: int = 1, **tuning) -> FFOptVersusNoise:
    """Tune FF at each noise level for each seed: how FF* depends on the noise.

    One :func:`~shaketable_lab.tuning.tune_feedforward` per (noise, seed),
    about 0.15 s each.  Results are cached for identical arguments (the book
    and its exercises share one computation).

    Parameters
    ----------
    noise_levels_m : sequence of float
        Noise half-widths a, m (>= 0).
    seeds : sequence of int
        Noise seeds.
    ff_sign : str
        ``"measured"`` (sgn of the backward difference of y) or ``"reference"``.
    coulomb_a : float
        F_c of the model, A (> 0).
    ff_max : float
        Upper end of the FF search, A.
    refine_levels : int
        Refinements of the search (default 1: a resolution of ff_max/300,
        0.13 A for 40 A — enough for a trend over noise, and a third faster
        than the tuning's default of 2).
    **tuning
        Further options of :func:`~shaketable_lab.tuning.tune_feedforward`
        (method, harmonics, eta, periods, ...), the same for every run.

    Returns
    -------
    FFOptVersusNoise

    Examples
    --------
    >>> res = ff_opt_versus_noise([0.0], seeds=[0], ff_max=6.0)
    >>> round(float(res.ff_opt[0, 0]), 2)
    2.0
    """
    noise = np.array([_validate.nonnegative("noise_levels_m", a) for a in noise_levels_m])
    if noise.size == 0:
        raise ValueError("noise_levels_m must hold at least one level")
    seeds = tuple(_validate.whole_number("seeds", s) for s in seeds)
    if not seeds:
        raise ValueError("seeds must hold at least one seed")
    if ff_sign not in FF_SIGN_SOURCES:
        raise ValueError(f"ff_sign must be one of {', '.join(map(repr, FF_SIGN_SOURCES))}, "
                         f"got {ff_sign!r}")
    coulomb_a = _validate.positive("coulomb_a", coulomb_a)
    ff_max = _validate.positive("ff_max", ff_max)
    if "friction" in tuning or "noise_m" in tuning or "seed" in tuning:
        raise ValueError("ff_opt_versus_noise sets friction, noise_m and seed itself")
    try:
        key = (tuple(noise), seeds, ff_sign, coulomb_a, ff_max, refine_levels,
               tuple(sorted(tuning.items())))
        hash(key)
    except TypeError:
        key = None
    if key is not None and key in _SWEEP_CACHE:
        return _SWEEP_CACHE[key]
    ff = np.empty((noise.size, len(seeds)))
    for i, a in enumerate(noise):
        for j, seed in enumerate(seeds):
            ff[i, j] = tune_feedforward(friction=Coulomb(coulomb_a), noise_m=float(a), seed=seed,
                                        ff_sign=ff_sign, ff_max=ff_max,
                                        refine_levels=refine_levels, **tuning).ff_opt
    noise.setflags(write=False)
    ff.setflags(write=False)
    out = FFOptVersusNoise(noise, seeds, ff, ff_sign, coulomb_a, ff_max)
    if key is not None:
        _SWEEP_CACHE[key] = out
    return out
