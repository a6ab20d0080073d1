"""The sampled loop the simulator runs: its exact poles, stability limits and transfer function.

The controller of :mod:`shaketable_lab.simulation` runs at :math:`f_s` with a backward-difference
derivative (optionally low-pass filtered) and a zero-order hold on the plant
:math:`1/(K_f s^2)`.  :func:`sampled_characteristic_polynomial` is the loop's exact
characteristic polynomial and :func:`sampled_loop_poles` its discrete poles;
:func:`jury_conditions` gives the four Jury conditions of its cubic,
:func:`minimum_stable_sample_rate` the lowest stable :math:`f_s` (about 120 Hz with the paper's
gains) and :func:`unfiltered_stability_limit_hz` the same limit in closed form.
:func:`sampled_closed_loop_transfer_function` is the exact discrete transfer function from the
sampled reference to the sampled position and :func:`sampled_pair_damping` the damping of its
dominant pair; :func:`derivative_filter_table` sets the derivative filter's trade-off between
noise current and loop behaviour over a few cutoffs.

A transport delay of N samples multiplies the loop gain by :math:`z^{-N}`:
:func:`delayed_loop_poles` and :func:`largest_stable_delay` give the poles and the longest
delay the loop survives (the simulator refuses a run beyond it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.control_design import (PAPER_GAINS, PDGains, _loop_zeta_omega,
                                                 check_gains, derivative_filter_coefficient,
                                                 noise_current_rms, peak_magnitude)

__all__ = ["sampled_characteristic_polynomial", "sampled_loop_poles", "is_sampled_loop_stable",
           "minimum_stable_sample_rate", "minimum_stable_derivative_cutoff", "JuryConditions",
           "jury_conditions", "unfiltered_stability_limit_hz",
           "sampled_closed_loop_transfer_function", "sampled_pair_damping",
           "derivative_filter_table", "delayed_loop_poles", "largest_stable_delay"]


def _characteristic(K_f: float, K_P: float, K_D: float, fs_hz: float, alpha: float,
                    delay_samples: int = 0) -> np.ndarray:
    """D_c(z)(z-1)^2 z^N + b (z+1) N_c(z): the sampled loop's polynomial, N samples of delay."""
    T = 1.0 / fs_hz
    b = T * T / (2.0 * K_f)  # ZOH of 1/(K_f s^2): b (z + 1) / (z - 1)^2
    # Controller C(z) = N_c(z)/D_c(z): K_P + K_D fs (1-alpha)(z-1)/(z-alpha)
    n_c = np.polyadd(K_P * np.array([1.0, -alpha]), K_D * fs_hz * (1.0 - alpha) * np.array([1.0, -1.0]))
    d_c = np.array([1.0, -alpha])
    plant_side = np.concatenate([np.polymul(d_c, [1.0, -2.0, 1.0]), np.zeros(delay_samples)])
    return np.polyadd(plant_side, b * np.polymul([1.0, 1.0], n_c))


@lru_cache(maxsize=256)
def _poles(K_f: float, K_P: float, K_D: float, fs_hz: float, alpha: float) -> tuple:
    return tuple(np.roots(_characteristic(K_f, K_P, K_D, fs_hz, alpha)))


def sampled_characteristic_polynomial(gains: PDGains = PAPER_GAINS, fs_hz: float = 10_000.0,
                                      derivative_cutoff_hz: float | None = None) -> np.ndarray:
    """Coefficients (highest power first) of the sampled loop's characteristic polynomial in z.

    :math:`D_c(z)(z-1)^2 + \\tfrac{T^2}{2K_f}(z+1)N_c(z)` with the controller
    :math:`C(z) = N_c/D_c = K_P + K_D f_s (1-\\alpha)(z-1)/(z-\\alpha)`.  Without
    the derivative filter (:math:`\\alpha = 0`) it is the cubic
    :math:`z^3 + (b c_1 - 2) z^2 + (1 + b(c_1 - c_0)) z - b c_0` with
    :math:`b = T^2/(2K_f)`, :math:`c_1 = K_P + K_D/T`, :math:`c_0 = K_D/T`.

    Parameters
    ----------
    gains : PDGains
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).

    Returns
    -------
    numpy.ndarray
        Polynomial coefficients (``numpy.roots`` order); degree 3 (both
        with and without the filter, whose pole takes the place of the
        backward difference's pole at z = 0).

    Examples
    --------
    >>> c = sampled_characteristic_polynomial()
    >>> c.size, bool(c[0] == 1.0)
    (4, True)
    """
    fs_hz = _validate.positive("fs_hz", fs_hz)
    alpha = derivative_filter_coefficient(fs_hz, derivative_cutoff_hz)
    return _characteristic(gains.K_f, gains.K_P, gains.K_D, fs_hz, alpha)


def sampled_loop_poles(gains: PDGains = PAPER_GAINS, fs_hz: float = 10_000.0,
                       derivative_cutoff_hz: float | None = None) -> np.ndarray:
    """Closed-loop poles (z-plane) of the sampled PD loop without friction.

    The controller samples the position at ``fs_hz``, forms
    :math:`i_n = K_P e_n + K_D d_n` with the (optionally filtered)
    backward-difference derivative :math:`d_n`, and holds :math:`i_n` over
    the sample (zero-order hold).  The ZOH equivalent of
    :math:`1/(K_f s^2)` is :math:`T^2 (z+1) / (2 K_f (z-1)^2)`.

    Parameters
    ----------
    gains : PDGains
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).

    Returns
    -------
    numpy.ndarray
        Complex poles; the loop is stable when all have modulus < 1.
    """
    fs_hz = _validate.positive("fs_hz", fs_hz)
    alpha = derivative_filter_coefficient(fs_hz, derivative_cutoff_hz)
    return np.array(_poles(gains.K_f, gains.K_P, gains.K_D, fs_hz, alpha))


def is_sampled_loop_stable(gains: PDGains = PAPER_GAINS, fs_hz: float = 10_000.0,
                           derivative_cutoff_hz: float | None = None) -> bool:
    """``True`` when every pole of :func:`sampled_loop_poles` lies inside the unit circle.

    Parameters
    ----------
    gains : PDGains
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).
    """
    return bool(np.max(np.abs(sampled_loop_poles(gains, fs_hz, derivative_cutoff_hz))) < 1.0)


def minimum_stable_sample_rate(gains: PDGains = PAPER_GAINS,
                               derivative_cutoff_hz: float | None = None) -> float:
    """Lowest sample rate, Hz, at which the sampled PD loop is stable.

    Found by bisection on the spectral radius of :func:`sampled_loop_poles`
    (to 1e-6 relative).  With a derivative filter the cutoff is held fixed
    while the sample rate varies (sample rates at or below twice the cutoff
    are not considered).

    Parameters
    ----------
    gains : PDGains
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).

    Examples
    --------
    >>> 110 < minimum_stable_sample_rate() < 130
    True
    """
    lo = 2.0 * derivative_cutoff_hz * (1 + 1e-9) if derivative_cutoff_hz else gains.f_n_hz * 1e-3
    hi = max(1e3, 10.0 * lo)

    def stable(fs):
        return is_sampled_loop_stable(gains, fs, derivative_cutoff_hz)

    while not stable(hi):
        if hi >= 1e9:
            if derivative_cutoff_hz:
                raise _validate.ParameterError(
                    f"{{0}} = {derivative_cutoff_hz:g} Hz filters the D term so much that no "
                    "sample rate below 1 GHz makes the sampled PD loop stable "
                    f"(K_P = {gains.K_P:.4g}, K_D = {gains.K_D:.4g}): raise the cutoff",
                    "derivative_cutoff_hz")
            raise ValueError(f"no sample rate below 1 GHz makes the sampled PD loop stable "
                             f"with K_P = {gains.K_P:.4g}, K_D = {gains.K_D:.4g}")
        hi = min(4.0 * hi, 1e9)  # the last bracket is 1 GHz itself, checked before refusing
    if stable(lo):
        return lo
    while hi - lo > 1e-6 * hi:
        mid = 0.5 * (lo + hi)
        if stable(mid):
            hi = mid
        else:
            lo = mid
    return hi


def minimum_stable_derivative_cutoff(gains: PDGains = PAPER_GAINS,
                                     fs_hz: float = 10_000.0) -> float | None:
    """Lowest derivative-filter cutoff, Hz, at which the sampled PD loop is stable at ``fs_hz``.

    A first-order filter on the D term delays the damping it gives; below
    some cutoff the loop oscillates.  Found by bisection in log-frequency
    (to 1e-4 relative) between 1 µHz and just below fs/2, assuming one
    crossing (stable above it).

    Parameters
    ----------
    gains : PDGains
    fs_hz : float
        Sample rate, Hz.

    Returns
    -------
    float or None
        The cutoff, or ``None`` if no cutoff below fs/2 makes the loop stable.

    Examples
    --------
    >>> 0.1 < minimum_stable_derivative_cutoff() < 1.0   # the paper's gains at 10 kHz
    True
    """
    fs_hz = _validate.positive("fs_hz", fs_hz)

    def stable(fc):
        return is_sampled_loop_stable(gains, fs_hz, fc)

    lo, hi = 1e-6, 0.5 * fs_hz * (1 - 1e-9)
    if not stable(hi):
        return None
    if stable(lo):
        return lo
    while hi / lo > 1 + 1e-4:
        mid = math.sqrt(lo * hi)
        if stable(mid):
            hi = mid
        else:
            lo = mid
    return hi


@dataclass(frozen=True)
class JuryConditions:
    """The four Jury conditions of a cubic :math:`z^3 + a_2 z^2 + a_1 z + a_0`.

    Each field is a *margin*: the condition holds when it is > 0, and all
    four hold exactly when every root lies inside the unit circle.

    Attributes
    ----------
    p_at_one : float
        :math:`P(1)` (a real root crossing at z = +1 makes it 0).
    minus_p_at_minus_one : float
        :math:`-P(-1)` (a real root crossing at z = −1).
    constant_margin : float
        :math:`1 - |a_0|` (the product of the roots' moduli reaching 1).
    determinant_margin : float
        :math:`1 - a_0^2 - |a_0 a_2 - a_1|` (a complex pair crossing the
        unit circle); the second row of Jury's table.
    """

    p_at_one: float
    minus_p_at_minus_one: float
    constant_margin: float
    determinant_margin: float

    @property
    def stable(self) -> bool:
        """``True`` when all four margins are > 0."""
        return min(self.p_at_one, self.minus_p_at_minus_one, self.constant_margin,
                   self.determinant_margin) > 0.0

    def as_rows(self) -> list[dict]:
        """The conditions as table rows (condition, margin, holds)."""
        names = [("P(1) > 0", self.p_at_one), ("−P(−1) > 0", self.minus_p_at_minus_one),
                 ("1 − |a0| > 0", self.constant_margin),
                 ("1 − a0² − |a0·a2 − a1| > 0", self.determinant_margin)]
        return [{"condition": n, "margin": float(v), "holds": bool(v > 0)} for n, v in names]


def jury_conditions(coefficients) -> JuryConditions:
    """Jury's stability conditions for a cubic, from its coefficients.

    For :math:`P(z) = z^3 + a_2 z^2 + a_1 z + a_0` every root lies inside
    the unit circle if and only if :math:`P(1) > 0`, :math:`-P(-1) > 0`,
    :math:`|a_0| < 1` and :math:`|a_0^2 - 1| > |a_0 a_2 - a_1|` (the first
    two rows of Jury's table; see Franklin, Powell and Workman, *Digital
    Control of Dynamic Systems*).

    Parameters
    ----------
    coefficients : array_like
        Four coefficients, highest power first (``numpy.roots`` order), as
        returned by :func:`sampled_characteristic_polynomial`; the leading one
        must be > 0 (it is divided out).

    Returns
    -------
    JuryConditions

    Examples
    --------
    >>> jury_conditions(sampled_characteristic_polynomial()).stable
    True
    >>> jury_conditions(sampled_characteristic_polynomial(fs_hz=100.0)).stable
    False
    """
    c = np.asarray(coefficients, dtype=float).ravel()
    if c.size != 4 or not np.all(np.isfinite(c)) or c[0] <= 0:
        raise ValueError("coefficients must be 4 finite numbers (a cubic, highest power first) "
                         f"with a positive leading one, got {coefficients!r}")
    a3, a2, a1, a0 = c / c[0]
    p1 = 1.0 + a2 + a1 + a0
    pm1 = -(-1.0 + a2 - a1 + a0)
    return JuryConditions(float(p1), float(pm1), float(1.0 - abs(a0)),
                          float(1.0 - a0 * a0 - abs(a0 * a2 - a1)))


def unfiltered_stability_limit_hz(gains: PDGains = PAPER_GAINS) -> float:
    r"""Lowest stable sample rate of the unfiltered sampled PD loop, in closed form, Hz.

    With :math:`b = T^2/(2K_f)` the cubic of
    :func:`sampled_characteristic_polynomial` is
    :math:`z^3 + (p + q - 2) z^2 + (1 + p) z - q` with
    :math:`p = (\omega_n T)^2/2` and :math:`q = \zeta\omega_n T`.  Its Jury
    conditions give :math:`P(1) = 2p > 0` and :math:`-P(-1) = 4 > 0` always;
    :math:`1 - |a_0| = 1 - q`; and the determinant condition
    :math:`2q(1 - q) > p(1 + q)`, i.e. with :math:`x = \omega_n T`,
    :math:`\zeta x^2 + (1 + 4\zeta^2)x - 4\zeta < 0`.  That last one binds
    (its root lies below :math:`1/\zeta`), so

    .. math:: f_{s,\min} = \omega_n\,\frac{(1 + 4\zeta^2) + \sqrt{(1 + 4\zeta^2)^2 + 16\zeta^2}}{8\zeta} .

    The limit depends on :math:`\zeta` and :math:`\omega_n` only — not on
    :math:`K_f` — so the 2π plant with its own gains has the same limit.

    Parameters
    ----------
    gains : PDGains

    Returns
    -------
    float

    Examples
    --------
    >>> round(unfiltered_stability_limit_hz(), 2)
    120.53
    """
    zeta, w_n = _loop_zeta_omega(gains)
    B = 1.0 + 4.0 * zeta * zeta
    return w_n * (B + math.sqrt(B * B + 16.0 * zeta * zeta)) / (8.0 * zeta)


def sampled_closed_loop_transfer_function(gains: PDGains = PAPER_GAINS, fs_hz: float = 10_000.0,
                                          derivative_cutoff_hz: float | None = None):
    """Exact discrete transfer function from the sampled reference to the sampled position.

    :math:`X(z)/R(z) = C(z)P_d(z)/(1 + C(z)P_d(z))` with the ZOH equivalent
    :math:`P_d(z) = T^2(z+1)/(2K_f(z-1)^2)` and the controller of
    :func:`sampled_characteristic_polynomial`.  It reproduces the simulator
    without friction at the sample instants (the simulator's derivative is
    zero at the first sample, so a reference step should start at sample 1).

    Parameters
    ----------
    gains : PDGains
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).

    Returns
    -------
    control.TransferFunction
        Discrete, ``dt = 1/fs_hz``.

    Examples
    --------
    >>> Tz = sampled_closed_loop_transfer_function()
    >>> round(float(abs(Tz(1.0))), 9)
    1.0
    """
    import control

    fs_hz = _validate.positive("fs_hz", fs_hz)
    alpha = derivative_filter_coefficient(fs_hz, derivative_cutoff_hz)
    b = 1.0 / (2.0 * gains.K_f * fs_hz * fs_hz)
    n_c = np.polyadd(gains.K_P * np.array([1.0, -alpha]),
                     gains.K_D * fs_hz * (1.0 - alpha) * np.array([1.0, -1.0]))
    num = b * np.polymul([1.0, 1.0], n_c)
    den = _characteristic(gains.K_f, gains.K_P, gains.K_D, fs_hz, alpha)
    return control.tf(num, den, 1.0 / fs_hz, inputs="r", outputs="x")


def sampled_pair_damping(gains: PDGains = PAPER_GAINS, fs_hz: float = 10_000.0,
                         derivative_cutoff_hz: float | None = None) -> tuple[float, float]:
    """Damping ratio and natural frequency (Hz) of the sampled loop's complex pole pair.

    Each z-plane pole is mapped to :math:`s = f_s \\ln z`; the pair with
    non-zero imaginary part is reported as
    :math:`\\zeta = -\\mathrm{Re}\\,s/|s|`, :math:`f_n = |s|/2\\pi`.

    Parameters
    ----------
    gains : PDGains
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).

    Returns
    -------
    tuple of float
        ``(zeta, f_n_hz)``; ``(nan, nan)`` if all poles are real.

    Examples
    --------
    >>> z, f = sampled_pair_damping()
    >>> round(z, 3), round(f, 2)
    (0.753, 15.11)
    """
    fs_hz = _validate.positive("fs_hz", fs_hz)
    poles = sampled_loop_poles(gains, fs_hz, derivative_cutoff_hz).astype(complex)
    s = fs_hz * np.log(poles)
    pair = s[s.imag > 1e-9 * np.abs(s).max()]
    if pair.size == 0:
        return float("nan"), float("nan")
    p = pair[np.argmax(np.abs(poles[s.imag > 1e-9 * np.abs(s).max()]))]
    return float(-p.real / abs(p)), float(abs(p) / (2.0 * math.pi))


def derivative_filter_table(cutoffs_hz=(None, 1000.0, 500.0, 200.0, 100.0, 50.0),
                            gains: PDGains = PAPER_GAINS, fs_hz: float = 10_000.0,
                            noise_m: float = 1e-5) -> list[dict]:
    """What a derivative-filter cutoff does to the loop and to the noise current.

    For each cutoff: the filter pole :math:`\\alpha`, the damping and natural
    frequency of the sampled loop's complex pair (:func:`sampled_pair_damping`),
    the frequency of its real pole (:math:`-f_s\\ln z/2\\pi`), its step overshoot and the peak of :math:`|X/R|` (from
    :func:`sampled_closed_loop_transfer_function`), and the RMS noise
    current of :func:`noise_current_rms`.

    Parameters
    ----------
    cutoffs_hz : sequence of (float or None)
        Cutoffs, Hz (``None``: unfiltered, as in the paper).
    gains : PDGains
    fs_hz : float
        Sample rate, Hz.
    noise_m : float
        Sensor-noise amplitude a, m, for the noise-current column.

    Returns
    -------
    list of dict
        One row per cutoff (for :func:`shaketable_lab.reproduction.markdown_table`).

    Examples
    --------
    >>> rows = derivative_filter_table((None, 200.0))
    >>> rows[0]["noise current RMS, A"] > 10 * rows[1]["noise current RMS, A"]
    True
    """
    import control

    rows = []
    for fc in cutoffs_hz:
        T = sampled_closed_loop_transfer_function(gains, fs_hz, fc)
        zeta, f_n = sampled_pair_damping(gains, fs_hz, fc)
        poles = sampled_loop_poles(gains, fs_hz, fc)
        real = poles[np.abs(poles.imag) <= 1e-12].real
        real_hz = -fs_hz * np.log(np.abs(real)) / (2.0 * math.pi) if real.size else np.array([np.nan])
        rows.append({
            "cutoff, Hz": "none" if fc is None else float(fc),
            "alpha": derivative_filter_coefficient(fs_hz, fc),
            "pair zeta": zeta,
            "pair f_n, Hz": f_n,
            "real pole, Hz": float(np.min(real_hz)),
            "step overshoot, %": float(control.step_info(T)["Overshoot"]),
            "peak |X/R|, dB": peak_magnitude(T, f_min_hz=0.1).magnitude_db,
            "noise current RMS, A": noise_current_rms(noise_m, gains, fs_hz, fc),
        })
    return rows


@lru_cache(maxsize=256)
def _delayed_poles(K_f, K_P, K_D, fs_hz, alpha, delay_samples) -> tuple:
    return tuple(np.roots(_characteristic(K_f, K_P, K_D, fs_hz, alpha, delay_samples)))


def delayed_loop_poles(gains: PDGains | None = None, fs_hz: float = 10_000.0,
                       derivative_cutoff_hz: float | None = None,
                       delay_samples: int = 0) -> np.ndarray:
    """Closed-loop poles (z-plane) of the sampled PD loop with a computation delay.

    The current computed at sample k reaches the plant at sample k + N, so
    the loop gain gains a factor :math:`z^{-N}` and the characteristic
    polynomial becomes :math:`D_c(z)(z-1)^2 z^N + \\tfrac{T^2}{2K_f}(z+1)N_c(z)`
    (for N = 0 that of
    :func:`~shaketable_lab.model.sampled_loop.sampled_characteristic_polynomial`,
    which does not model a delay).

    Parameters
    ----------
    gains : PDGains or None
        PD gains (default: the paper's).
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).
    delay_samples : int
        N >= 0.

    Returns
    -------
    numpy.ndarray
        The N + 3 complex poles; the loop is stable when all have modulus < 1.

    Examples
    --------
    >>> bool(np.max(np.abs(delayed_loop_poles(delay_samples=10))) < 1)
    True
    """
    gains = check_gains(gains)
    fs_hz = _validate.positive("fs_hz", fs_hz)
    alpha = derivative_filter_coefficient(fs_hz, derivative_cutoff_hz)
    n = _validate.whole_number("delay_samples", delay_samples)
    return np.array(_delayed_poles(gains.K_f, gains.K_P, gains.K_D, fs_hz, alpha, n))


def _stable_with_delay(gains, fs_hz, derivative_cutoff_hz, n) -> bool:
    return bool(np.max(np.abs(delayed_loop_poles(gains, fs_hz, derivative_cutoff_hz, n))) < 1.0)


def largest_stable_delay(gains: PDGains | None = None, fs_hz: float = 10_000.0,
                         derivative_cutoff_hz: float | None = None) -> int:
    """The largest computation delay, in samples, at which the sampled PD loop is still stable.

    Found by doubling and bisection on :func:`delayed_loop_poles`, which
    assumes that the loop, once destabilised by a delay, stays unstable for
    longer ones (true for the PD loop on :math:`1/(K_f s^2)`: its loop gain
    falls monotonically, so it has one crossover and one delay margin).

    Parameters
    ----------
    gains : PDGains or None
        PD gains (default: the paper's).
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).

    Returns
    -------
    int
        The largest stable N, or -1 when the loop is unstable without delay.

    Examples
    --------
    >>> 60 < largest_stable_delay() < 90   # about 7 ms at 10 kHz with the paper's gains
    True
    """
    gains = check_gains(gains)
    if not _stable_with_delay(gains, fs_hz, derivative_cutoff_hz, 0):
        return -1
    lo, hi = 0, 1
    while _stable_with_delay(gains, fs_hz, derivative_cutoff_hz, hi):
        lo, hi = hi, 2 * hi
        if hi > 1 << 16:
            raise ValueError("the loop stays stable for delays beyond 65536 samples")
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if _stable_with_delay(gains, fs_hz, derivative_cutoff_hz, mid):
            lo = mid
        else:
            hi = mid
    return lo
