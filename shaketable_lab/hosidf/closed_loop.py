"""The F-test in closed loop: the PD loop's noise floor predicted and the test calibrated.

Inside the PD loop the measured position is :math:`y = T r + S n` with
:math:`S = 1 - T` the sensitivity, so the noise floor is shaped by
:math:`|S(jk\\omega_0)|`; and because the loop's noise-driven motion is not
periodic, cutting it into periods leaks part of it into every bin, a part
that neighbouring periods share with opposite signs.
:func:`closed_loop_noise_floor` predicts both exactly for the linear sampled
loop; :func:`closed_loop_noise_analysis` and :func:`closed_loop_calibration`
measure the test on simulated closed-loop records, one noise seed per record;
:func:`noise_floor_rows` and :func:`calibration_rows` tabulate them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import special  # the F distribution without scipy.stats' 1 s import

from shaketable_lab import _validate
from shaketable_lab.hosidf.analysis import (DEFAULT_FLOOR_RATIO, HarmonicAnalysis, _frozen,
                                            analyze_simulation, f_critical)
from shaketable_lab.hosidf.noise_calibration import flagged_fraction, noise_only_analysis, with_eta  # noqa: F401 (the doctests use noise_only_analysis)

__all__ = ["closed_loop_noise_analysis", "closed_loop_calibration", "NoiseFloorPrediction",
           "closed_loop_noise_floor", "noise_floor_rows", "calibration_rows"]


def _seed_list(seeds) -> list:
    try:
        out = [int(s) for s in seeds]
    except TypeError:
        raise ValueError(f"seeds must be an iterable of whole numbers, got {seeds!r}") from None
    if not out:
        raise ValueError("seeds must not be empty")
    return out


def closed_loop_noise_analysis(*, seeds=range(100), ff_gain: float = 0.0, friction=None,
                               noise_m: float = 1e-4, harmonics: int = 10, skip_periods: int = 1,
                               eta: float = 0.95, floor_ratio: float = DEFAULT_FLOOR_RATIO,
                               **simulation) -> HarmonicAnalysis:
    """Analyse closed-loop records that differ only in the noise seed (one record per seed).

    With the default ``friction=None`` the plant is linear (no friction) and
    ``ff_gain = 0``: every harmonic k >= 2 of the measured position is then
    pure noise, shaped by the loop, and every flagged one is a false alarm.
    :func:`~shaketable_lab.simulation.simulate_batch` shares one noise draw per
    batch, so the records are simulated one seed at a time.

    Parameters
    ----------
    seeds : iterable of int
        Noise seeds, one record each (default 100 records).
    ff_gain : float
        Feedforward gain, A (default 0).
    friction : Friction or None
        Friction model (default :class:`~shaketable_lab.friction.NoFriction`).
    noise_m : float
        Sensor-noise amplitude a > 0, m (uniform on (−a, a)).
    harmonics, skip_periods, eta, floor_ratio
        As for :func:`analyze_harmonics`.
    **simulation
        Further options of :func:`~shaketable_lab.simulation.simulate_batch`
        (periods, f0_hz, fs_hz, derivative_cutoff_hz, gains, …).

    Returns
    -------
    HarmonicAnalysis
        With a leading batch axis, one row per seed.

    Examples
    --------
    >>> a = closed_loop_noise_analysis(seeds=range(3), periods=3)
    >>> a.output_periods.shape
    (3, 2, 11)
    """
    from shaketable_lab.friction import NoFriction
    from shaketable_lab.simulation import simulate_batch

    seeds = _seed_list(seeds)
    noise_m = _validate.positive("noise_m", noise_m)
    if "ff_gains" in simulation or "store" in simulation or "seed" in simulation:
        raise ValueError("closed_loop_noise_analysis sets ff_gains, store and seed itself")
    friction = NoFriction() if friction is None else friction
    inputs, outputs, first = [], [], None
    for seed in seeds:
        batch = simulate_batch([ff_gain], friction, noise_m=noise_m, seed=seed, store=("y",),
                               **simulation)
        a = analyze_simulation(batch, harmonics=harmonics, skip_periods=skip_periods, eta=eta,
                               floor_ratio=floor_ratio)
        first = a if first is None else first
        inputs.append(a.input_periods)  # (N, K + 1): the reference, the same for every seed
        outputs.append(a.output_periods[0])
    return HarmonicAnalysis(first.f0_hz, first.fs_hz, first.k, first.n_periods, first.eta,
                            first.floor_ratio, _frozen(np.array(inputs)), _frozen(np.array(outputs)))


def closed_loop_calibration(etas=(0.8, 0.9, 0.95, 0.99), *, analysis: HarmonicAnalysis | None = None,
                            k_min: int = 2, **options) -> list[tuple]:
    """Flagged fraction of closed-loop pure-noise bins: ``[(eta, fraction, expected), …]``.

    The closed-loop counterpart of :func:`calibration`: the records come from
    :func:`closed_loop_noise_analysis` (the linear plant by default, so every
    flagged bin k >= ``k_min`` is a false alarm) and ``expected = 1 − η`` is
    what a calibrated test would flag.

    Parameters
    ----------
    etas : sequence of float
        Confidence levels in (0, 1).
    analysis : HarmonicAnalysis or None
        Records already analysed (re-tested at each η); ``None`` simulates them.
    k_min : int
        Lowest harmonic counted.
    **options
        Options of :func:`closed_loop_noise_analysis` (seeds, noise_m, friction, …),
        used only when ``analysis`` is ``None``.

    Examples
    --------
    >>> rows = closed_loop_calibration((0.9,), seeds=range(5), periods=4)
    >>> rows[0][0], rows[0][2]
    (0.9, 0.1)
    """
    if analysis is None:
        analysis = closed_loop_noise_analysis(**options)
    elif options:
        raise ValueError("give either analysis or the options to simulate it, not both")
    out = []
    for eta in etas:
        a = with_eta(analysis, eta)
        out.append((float(eta), round(flagged_fraction(a, k_min), 4), round(1.0 - float(eta), 4)))
    return out


@dataclass(frozen=True, eq=False)
class NoiseFloorPrediction:
    """The noise floor of the HOSIDF estimates of a linear sampled PD loop, predicted exactly.

    For uniform sensor noise of amplitude a (variance :math:`\\sigma_n^2 = a^2/3`)
    the measured position is :math:`y = S(z)\\,n` plus the tracked reference.
    Bin k of period n is :math:`Y_n(k) = \\sum_m g_k[m]\\,n[nP + m]` with
    :math:`g_k[m] = \\tfrac{2}{P}\\sum_{j=0}^{P-1} s[j-m]\\,e^{-j2\\pi kj/P}` and s
    the impulse response of S(z); hence the variance of one period's bin
    :math:`V_k = \\sigma_n^2\\sum_m |g_k[m]|^2` and the covariance of neighbouring
    periods :math:`c_k = \\sigma_n^2\\sum_m g_k[m]\\,\\overline{g_k[m-P]}`.

    Attributes
    ----------
    k : numpy.ndarray
        Harmonic numbers 0…K.
    noise_m : float
        Noise amplitude a, m.
    n_periods : int
        N, the periods averaged.
    samples_per_period : int
        P.
    sensitivity : numpy.ndarray
        :math:`|S(e^{j2\\pi k/P})|` of the sampled loop (dimensionless).
    period_variance_m2 : numpy.ndarray
        :math:`V_k`, m².
    adjacent_covariance_m2 : numpy.ndarray
        :math:`c_k` (complex), m².
    """

    k: np.ndarray
    noise_m: float
    n_periods: int
    samples_per_period: int
    sensitivity: np.ndarray
    period_variance_m2: np.ndarray
    adjacent_covariance_m2: np.ndarray

    @property
    def periodic_sigma_m(self) -> np.ndarray:
        """:math:`|S|\\,2\\sigma_n/\\sqrt{PN}`, m: the standard deviation of the mean if the
        noise response were periodic (no leakage), the first-order prediction."""
        sigma_n = self.noise_m / np.sqrt(3.0)
        scale = np.where(self.k == 0, 1.0, 2.0)
        return self.sensitivity * scale * sigma_n / np.sqrt(self.samples_per_period * self.n_periods)

    @property
    def adjacent_correlation(self) -> np.ndarray:
        """:math:`-\\mathrm{Re}\\,c_k / V_k`: the share of a bin that the next period takes back."""
        return -self.adjacent_covariance_m2.real / self.period_variance_m2

    @property
    def eq4_sigma_m(self) -> np.ndarray:
        """:math:`\\sqrt{E[\\text{Eq. 4}]} = \\sqrt{V/N - 2\\,\\mathrm{Re}\\,c/N^2}`, m: what Eq. 4 reads on average."""
        N = self.n_periods
        return np.sqrt(self.period_variance_m2 / N - 2.0 * self.adjacent_covariance_m2.real / N**2)

    @property
    def mean_sigma_m(self) -> np.ndarray:
        """True standard deviation of :math:`\\bar Y`, :math:`\\sqrt{(NV + 2(N-1)\\mathrm{Re}\\,c)/N^2}`, m."""
        N = self.n_periods
        return np.sqrt((N * self.period_variance_m2
                        + 2.0 * (N - 1) * self.adjacent_covariance_m2.real) / N**2)

    @property
    def variance_inflation(self) -> np.ndarray:
        """:math:`E[\\text{Eq. 4}]/\\mathrm{Var}(\\bar Y)`: 1 for independent periods, > 1 when they share leakage."""
        return (self.eq4_sigma_m / self.mean_sigma_m) ** 2

    def flag_rate(self, eta: float = 0.95) -> np.ndarray:
        """Approximate false-alarm rate of Eq. 8 per harmonic.

        Treats :math:`\\bar Y` as circular Gaussian with the true variance and
        Eq. 4 as an independent, scaled :math:`\\chi^2_{2(N-1)}` with the mean
        :meth:`eq4_sigma_m` squared, so the statistic is
        :math:`F_{2,2(N-1)}/\\lambda` with λ the :attr:`variance_inflation`
        (chapter 6's λ_k; ρ_k is the neighbouring periods' correlation):
        the rate is :math:`1 - \\mathrm{cdf}(\\lambda F^\\eta)`.  DC (k = 0) is 0.

        Parameters
        ----------
        eta : float
            Confidence level in (0, 1).
        """
        crit = f_critical(eta, self.n_periods)
        rate = special.fdtrc(2, 2 * (self.n_periods - 1), self.variance_inflation * crit)
        rate[0] = 0.0
        return rate


def closed_loop_noise_floor(harmonics: int = 10, *, noise_m: float = 1e-4, n_periods: int = 9,
                            f0_hz: float = 1.0, fs_hz: float = 10_000.0, gains=None,
                            derivative_cutoff_hz: float | None = None) -> NoiseFloorPrediction:
    """Predict the noise floor of Eq. 3–4 for the linear sampled PD loop (no friction).

    The sampled loop of :mod:`shaketable_lab.simulation` without friction has
    the sensitivity :math:`S(z) = D_c(z)(z-1)^2 / \\chi(z)`, with :math:`\\chi` its
    characteristic polynomial
    (:func:`~shaketable_lab.model.sampled_loop.sampled_characteristic_polynomial`)
    and :math:`D_c(z) = z - \\alpha` the derivative filter's denominator.  The
    prediction is exact for that loop up to the start-up transient (see
    :class:`NoiseFloorPrediction`).

    Parameters
    ----------
    harmonics : int
        Highest harmonic K (< P/2).
    noise_m : float
        Sensor-noise amplitude a, m (uniform on (−a, a)).
    n_periods : int
        N >= 2, the periods averaged (a run of N + 1 periods with the first skipped).
    f0_hz : float
        Excitation frequency, Hz.
    fs_hz : float
        Controller sample rate, Hz (a whole multiple of f0).
    gains : PDGains or None
        PD gains (default: the paper's, :data:`~shaketable_lab.model.control_design.PAPER_GAINS`).
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: off, as in the paper).

    Returns
    -------
    NoiseFloorPrediction

    Raises
    ------
    ValueError
        For invalid arguments, or a loop whose impulse response has not died
        out within one period.

    Examples
    --------
    >>> p = closed_loop_noise_floor()
    >>> bool(p.eq4_sigma_m[10] > 4 * p.eq4_sigma_m[2])
    True
    """
    from scipy import signal

    from shaketable_lab.model.control_design import PAPER_GAINS, derivative_filter_coefficient
    from shaketable_lab.model.sampled_loop import sampled_characteristic_polynomial

    noise_m = _validate.positive("noise_m", noise_m)
    n_periods = _validate.whole_number("n_periods", n_periods, minimum=2)
    fs_hz = _validate.positive("fs_hz", fs_hz)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    P = _validate.whole_multiple("fs_hz", fs_hz, f0_hz)
    K = _validate.whole_number("harmonics", harmonics, minimum=1)
    if K >= P / 2:
        raise _validate.ParameterError(f"{{0}} must be below P/2 = {P / 2:g}, got {K}", "harmonics")
    gains = PAPER_GAINS if gains is None else gains
    alpha = derivative_filter_coefficient(fs_hz, derivative_cutoff_hz)
    den = sampled_characteristic_polynomial(gains, fs_hz, derivative_cutoff_hz)
    num = np.polymul([1.0, -alpha], [1.0, -2.0, 1.0])
    impulse = np.zeros(P)
    impulse[0] = 1.0
    s = signal.lfilter(num, den, impulse)
    if np.max(np.abs(s[-P // 10:])) > 1e-9 * np.max(np.abs(s)):
        raise ValueError("the loop's noise response lasts longer than one period; "
                         "the prediction needs it to die out within a period")
    k = np.arange(K + 1)
    z = np.exp(2j * np.pi * k / P)
    sens = np.abs(np.polyval(num, z) / np.polyval(den, z))
    var_n = noise_m**2 / 3.0
    V = np.empty(K + 1)
    c1 = np.empty(K + 1, dtype=complex)
    j = np.arange(P)
    for kk in k:
        w = np.exp(-2j * np.pi * kk * j / P) * ((2.0 if kk else 1.0) / P)
        g = signal.fftconvolve(w, s[::-1])  # g[m] for m = -(P-1) … P-1, one period of memory
        V[kk] = var_n * np.sum(np.abs(g) ** 2)
        c1[kk] = var_n * np.sum(g[P:] * np.conj(g[:-P]))
    return NoiseFloorPrediction(k, noise_m, n_periods, P, _frozen(sens), _frozen(V), _frozen(c1))


def _g4(v) -> float:
    """A float rounded to four significant digits (for the book's tables)."""
    return float(f"{float(v):.4g}")


def noise_floor_rows(prediction: NoiseFloorPrediction, records: HarmonicAnalysis, *,
                     friction_records: HarmonicAnalysis | None = None, k_min: int = 2) -> list[dict]:
    """Predicted against measured noise floor, one row per harmonic (the book's tables).

    Parameters
    ----------
    prediction : NoiseFloorPrediction
        From :func:`closed_loop_noise_floor`.
    records : HarmonicAnalysis
        A batch of linear-plant records (:func:`closed_loop_noise_analysis`).
    friction_records : HarmonicAnalysis or None
        The same with friction, for the columns ``sigma_friction_m`` and ``friction_ratio``.
    k_min : int
        First harmonic listed.

    Returns
    -------
    list of dict
        Keys: ``k``; ``S`` (:math:`|S|` of the sampled loop); ``sigma_first_order_m`` (from :math:`|S|`
        alone); ``sigma_predicted_m`` (√E[Eq. 4], leakage included); ``sigma_measured_m``
        (RMS of Eq. 4 over the records); ``first_order_error_pct`` and ``predicted_error_pct``
        (prediction against measurement, %); ``rho`` (the neighbouring periods'
        correlation); ``std_mean_predicted_m`` and ``std_mean_measured_m`` (the true
        spread of Ȳ, predicted and over the records); ``inflation`` (E[Eq. 4]/Var Ȳ);
        and, with ``friction_records``, ``sigma_friction_m`` and ``friction_ratio``.
    """
    if records.Y.ndim != 2:
        raise ValueError("records must be a batch (one row per seed)")
    measured = np.sqrt(np.mean(records.variance, axis=0))
    spread = np.sqrt(np.mean(np.abs(records.Y - records.Y.mean(axis=0)) ** 2, axis=0))
    friction = None if friction_records is None else np.sqrt(np.mean(friction_records.variance, axis=0))
    rows = []
    first, exact = prediction.periodic_sigma_m, prediction.eq4_sigma_m
    for k in range(k_min, min(prediction.k[-1], records.k[-1]) + 1):
        row = {
            "k": k, "S": _g4(prediction.sensitivity[k]),
            "sigma_first_order_m": _g4(first[k]), "sigma_predicted_m": _g4(exact[k]),
            "sigma_measured_m": _g4(measured[k]),
            "first_order_error_pct": round(100 * (first[k] / measured[k] - 1), 1),
            "predicted_error_pct": round(100 * (exact[k] / measured[k] - 1), 1),
            "rho": round(float(prediction.adjacent_correlation[k]), 3),
            "std_mean_predicted_m": _g4(prediction.mean_sigma_m[k]),
            "std_mean_measured_m": _g4(spread[k]),
            "inflation": round(float(prediction.variance_inflation[k]), 2),
        }
        if friction is not None:
            row["sigma_friction_m"] = _g4(friction[k])
            row["friction_ratio"] = round(float(friction[k] / measured[k]), 2)
        rows.append(row)
    return rows


def calibration_rows(records: dict, etas=(0.8, 0.9, 0.95, 0.99), *, k_min: int = 2) -> list[dict]:
    """Flagged fraction of pure-noise bins for several η, one column per set of records.

    Parameters
    ----------
    records : dict
        ``{column label: HarmonicAnalysis}``, batches of records in which every
        bin k >= ``k_min`` is noise (:func:`closed_loop_noise_analysis`,
        :func:`noise_only_analysis`).
    etas : sequence of float
        Confidence levels in (0, 1).
    k_min : int
        Lowest harmonic counted.

    Returns
    -------
    list of dict
        One row per η: ``eta``, one fraction per label, and ``1 − η``.

    Examples
    --------
    >>> rows = calibration_rows({"white": noise_only_analysis(n_trials=100)}, etas=(0.9,))
    >>> sorted(rows[0])
    ['1 − η', 'eta', 'white']
    """
    rows = []
    for eta in etas:
        row = {"eta": float(eta)}
        for label, analysis in records.items():
            row[label] = round(flagged_fraction(with_eta(analysis, eta), k_min), 4)
        row["1 − η"] = round(1.0 - float(eta), 4)
        rows.append(row)
    return rows
