"""Pencil and paper: the linear tracking error of the PD loop, and what the sensor noise adds.

* :func:`linear_error_rms_m` — the RMS error :math:`A\\,|S(j\\omega_0)|/\\sqrt 2` left once
  friction is compensated (with a viscous term, without the acceleration feedforward).
* :func:`predicted_fundamental`, :func:`loop_lag_deg` — the fundamental of the position and
  its lag behind the reference.
* :func:`noise_error_rms_m`, :func:`velocity_dither_m_s` — the error the sensor noise alone
  makes in the sampled loop, and the stage-velocity dither it makes through the unfiltered
  D term.

The loop's :math:`T` and :math:`P_s` with a viscous term (``_closed_loop``,
``_process_sensitivity``) are shared with ``friction_levels``.
"""

from __future__ import annotations

import math

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.control_design import PAPER_GAINS, PDGains
from shaketable_lab.studies.mismatch import DEFAULT_NOISE_M

__all__ = ["linear_error_rms_m", "predicted_fundamental", "loop_lag_deg", "noise_error_rms_m",
           "velocity_dither_m_s"]


def _closed_loop(f_hz, gains: PDGains, viscous_a_s_per_m: float = 0.0):
    """:math:`T = (K_D s + K_P)/(K_f s^2 + (K_D + b)s + K_P)` at :math:`s = j2\\pi f`."""
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    return (gains.K_D * s + gains.K_P) / (gains.K_f * s**2 + (gains.K_D + viscous_a_s_per_m) * s
                                          + gains.K_P)


def _process_sensitivity(f_hz, gains: PDGains, viscous_a_s_per_m: float = 0.0):
    """:math:`P_s = 1/(K_f s^2 + (K_D + b)s + K_P)` at :math:`s = j2\\pi f`, m/A."""
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    return 1.0 / (gains.K_f * s**2 + (gains.K_D + viscous_a_s_per_m) * s + gains.K_P)


def linear_error_rms_m(*, amplitude_m: float = 0.1, f0_hz: float = 1.0,
                       viscous_a_s_per_m: float = 0.0, gains: PDGains = PAPER_GAINS) -> float:
    """RMS of the linear tracking error of the PD loop, m: :math:`A\\,|S(j\\omega_0)|/\\sqrt 2`.

    Without friction :math:`K_f\\ddot e + K_D\\dot e + K_P e = K_f\\ddot r`, so
    :math:`E/R = S(s) = K_f s^2 P_s(s)`, the loop's sensitivity.  A viscous
    term :math:`b\\dot x` (with the Coulomb part cancelled by FF) turns it into
    :math:`(K_f s^2 + b s)/(K_f s^2 + (K_D + b)s + K_P)`.  The acceleration
    feedforward :math:`K_f\\ddot r` removes the :math:`K_f s^2` part.

    Parameters
    ----------
    amplitude_m : float
        Reference amplitude A, m (> 0).
    f0_hz : float
        Reference frequency, Hz (> 0).
    viscous_a_s_per_m : float
        Viscous coefficient b, A·s/m (>= 0).
    gains : PDGains
        The loop's gains.

    Examples
    --------
    >>> round(1e3 * linear_error_rms_m(), 3)
    0.314
    """
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    b = _validate.nonnegative("viscous_a_s_per_m", viscous_a_s_per_m)
    S = abs(1.0 - complex(_closed_loop(f0_hz, gains, b)))
    return amplitude_m * S / math.sqrt(2.0)


def predicted_fundamental(*, amplitude_m: float = 0.1, f0_hz: float = 1.0,
                          viscous_a_s_per_m: float = 0.0, gains: PDGains = PAPER_GAINS) -> complex:
    """Fundamental :math:`\\bar Y(\\omega_0)` of the position when the Coulomb part is cancelled, m.

    With :math:`FF = F_c` the loop left is linear, with the viscous term
    :math:`b\\dot x` added to the D term's damping:
    :math:`X/R = (K_D s + K_P)/(K_f s^2 + (K_D + b)s + K_P)`.  For the
    reference :math:`A\\sin\\omega_0 t` the single-sided bin is
    :math:`-jA\\,X/R(j\\omega_0)` (phase referred to a cosine).

    Parameters
    ----------
    amplitude_m : float
        Reference amplitude A, m (> 0).
    f0_hz : float
        Reference frequency, Hz (> 0).
    viscous_a_s_per_m : float
        Viscous coefficient b, A·s/m (>= 0).
    gains : PDGains
        The loop's gains.

    Examples
    --------
    >>> y0 = abs(predicted_fundamental())
    >>> y5 = abs(predicted_fundamental(viscous_a_s_per_m=5.0))
    >>> bool(y5 < y0)
    True
    """
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    b = _validate.nonnegative("viscous_a_s_per_m", viscous_a_s_per_m)
    return complex(-1j * amplitude_m * _closed_loop(f0_hz, gains, b))


def loop_lag_deg(*, f0_hz: float = 1.0, viscous_a_s_per_m: float = 0.0,
                 gains: PDGains = PAPER_GAINS) -> float:
    """Phase lag :math:`\\varphi = -\\angle T(j\\omega_0)` of the position behind the reference, degrees.

    Parameters
    ----------
    f0_hz : float
        Reference frequency, Hz (> 0).
    viscous_a_s_per_m : float
        Viscous coefficient b added to the loop's damping, A·s/m (>= 0).
    gains : PDGains
        The loop's gains.

    Examples
    --------
    >>> round(loop_lag_deg(f0_hz=10.0), 1)
    15.9
    """
    f0_hz = _validate.positive("f0_hz", f0_hz)
    b = _validate.nonnegative("viscous_a_s_per_m", viscous_a_s_per_m)
    return -math.degrees(np.angle(complex(_closed_loop(f0_hz, gains, b))))


def noise_error_rms_m(noise_m: float = DEFAULT_NOISE_M, *, gains: PDGains = PAPER_GAINS,
                      fs_hz: float = 10_000.0) -> float:
    """RMS tracking error, m, that the sensor noise alone makes in the sampled loop.

    The controller sees :math:`r - x - n`, so the noise reaches the position
    as the reference does, with the opposite sign: :math:`x_n = -T_z\\,n`, with
    :math:`T_z` the exact sampled loop
    (:func:`~shaketable_lab.model.sampled_loop.sampled_closed_loop_transfer_function`).
    For white noise of variance :math:`\\sigma^2 = a^2/3` the RMS is
    :math:`\\sigma\\,\\|T_z\\|_2` with
    :math:`\\|T_z\\|_2^2 = \\tfrac{1}{\\pi}\\int_0^\\pi |T_z(e^{j\\theta})|^2 d\\theta`.

    Parameters
    ----------
    noise_m : float
        Noise amplitude a, m (>= 0).
    gains : PDGains
        The loop's gains.
    fs_hz : float
        Sample rate, Hz.

    Examples
    --------
    >>> round(1e6 * noise_error_rms_m(1e-5), 2)
    0.59
    """
    from shaketable_lab.model.sampled_loop import sampled_closed_loop_transfer_function

    a = _validate.nonnegative("noise_m", noise_m)
    Tz = sampled_closed_loop_transfer_function(gains, fs_hz)
    num, den = np.asarray(Tz.num[0][0], dtype=float), np.asarray(Tz.den[0][0], dtype=float)
    theta = np.linspace(0.0, np.pi, 400_001)
    z = np.exp(1j * theta)
    H2 = np.abs(np.polyval(num, z) / np.polyval(den, z)) ** 2
    norm2 = float(np.sum(0.5 * (H2[1:] + H2[:-1]) * np.diff(theta)) / np.pi)
    return a / math.sqrt(3.0) * math.sqrt(norm2)


def velocity_dither_m_s(noise_m: float = DEFAULT_NOISE_M, *, gains: PDGains = PAPER_GAINS) -> float:
    """Half-width, m/s, of the stage-velocity dither that sensor noise makes through the D term.

    The unfiltered D term puts :math:`-K_D f_s (n_k - n_{k-1})` into the
    current for one sample; the stage integrates it to a velocity step of
    :math:`-(K_D/K_f)(n_k - n_{k-1})`, and the steps telescope: the velocity
    carries :math:`-(K_D/K_f)\\,n_{k}`, uniform on :math:`\\pm W` with
    :math:`W = K_D a/K_f` for noise uniform on :math:`\\pm a`.  The mean
    velocity over one sample, :math:`(x_{k+1} - x_k) f_s`, averages two
    neighbouring values: its standard deviation is :math:`W/\\sqrt 6`.

    Parameters
    ----------
    noise_m : float
        Noise amplitude a, m (>= 0).
    gains : PDGains
        The loop's gains.

    Examples
    --------
    >>> round(1e3 * velocity_dither_m_s(1e-5), 2)
    1.41
    """
    return gains.K_D * _validate.nonnegative("noise_m", noise_m) / gains.K_f
