"""Where J's shape comes from: the harmonic formula's V, its zero-cost band, the residual at FF*.

* :func:`cost_shape_rows` — J(FF) simulated against the harmonic formula;
* :func:`predicted_band_half_width` — the zero-cost band's half-width from
  the formula and the record's noise floor;
* :func:`feedforward_residual` — the friction the feedforward failed to
  cancel, recovered from a run, and the harmonics it makes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shaketable_lab.hosidf import HarmonicAnalysis, analyze_simulation
from shaketable_lab.model.control_design import PDGains
from shaketable_lab.simulation import SimulationResult, simulate_batch
from shaketable_lab.tuning._digits import _g4
from shaketable_lab.tuning.costs import hosidf_cost

__all__ = ["BandPrediction", "predicted_band_half_width", "FeedforwardResidual",
           "feedforward_residual", "cost_shape_rows"]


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


def predicted_band_half_width(analysis: HarmonicAnalysis, *,
                              gains: PDGains | None = None) -> BandPrediction:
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
    from shaketable_lab import theory
    from shaketable_lab.model.control_design import PAPER_GAINS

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


def feedforward_residual(result: SimulationResult, *, harmonics: int = 10,
                         skip_periods: int = 1, eta: float = 0.95) -> FeedforwardResidual:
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
        One run of :func:`~shaketable_lab.simulation.simulate` with a sine reference.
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
    from shaketable_lab import theory
    from shaketable_lab.hosidf import analyze_harmonics, cut_periods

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
    # the mismatch is zero where the FF matches the friction exactly: no fundamental required
    D = analyze_harmonics(result.r, mismatch, check_input=False, require_fundamental=False, **kw)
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
        Model options of :func:`~shaketable_lab.simulation.simulate_batch`; the
        formula uses the friction's Coulomb level and the loop's gains.

    Returns
    -------
    list of dict
        Keys ``FF_A``, ``J_sum``, ``J_sum_formula``, ``difference_pct``, ``J_paper``,
        ``N_K`` and ``significant``.
    """
    from shaketable_lab import theory
    from shaketable_lab.friction import Coulomb

    if "ff_gains" in simulation or "store" in simulation:
        raise ValueError("cost_shape_rows sets ff_gains and store itself")
    ff = np.atleast_1d(np.asarray(ff_gains, dtype=float))
    batch = simulate_batch(ff, store=("y",), **simulation)
    a = analyze_simulation(batch, harmonics=harmonics, eta=eta, require_fundamental=False)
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
