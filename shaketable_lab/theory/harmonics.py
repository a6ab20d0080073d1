"""The harmonic formula: the position's harmonics predicted from friction minus feedforward.

While the stage slides, friction minus feedforward is (to first order) a
square wave entering at the current junction; its Fourier series through
the process sensitivity gives, for odd :math:`k \\ge 3`,
:math:`|Y_k| = \\tfrac{4|F_c - FF|}{\\pi k}\\,|P_s(jk\\omega_0)|`
(:func:`predicted_harmonics`).  :func:`friction_waveform` and
:func:`predicted_spectrum` add a model of the stick phase and the complex
phasors.
"""

from __future__ import annotations

import math

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.control_design import PAPER_GAINS, PDGains
from shaketable_lab.theory.describing_function import sign_fourier_coefficients
from shaketable_lab.theory.loop import _gains, _tracking_response, process_sensitivity
from shaketable_lab.theory.sticking import _net_level, _reversal_acceleration, stick_time_s

__all__ = ["predicted_harmonics", "friction_waveform", "predicted_spectrum"]


def predicted_harmonics(*, coulomb_a: float = 2.0, ff_gain: float = 0.0, f0_hz: float = 1.0,
                        harmonics: int = 10, gains: PDGains = PAPER_GAINS) -> np.ndarray:
    """The harmonic formula: :math:`|Y_k|` of the position for k = 0…K, m.

    :math:`|Y_k| = \\tfrac{4|F_c - FF|}{\\pi k}\\,|P_s(jk\\omega_0)|` for odd
    :math:`k \\ge 3`, 0 for even k.  Entries k = 0 and 1 are ``nan``: the
    fundamental is dominated by the tracked reference, which the formula
    does not model (:func:`predicted_spectrum` adds it).  Valid while the
    stage slides through its reversals or sticks only briefly (see
    :func:`stick_time_s`).

    Parameters
    ----------
    coulomb_a : float
        Coulomb level F_c, A (>= 0).
    ff_gain : float
        Feedforward gain FF, A (>= 0).
    f0_hz : float
        Reference frequency, Hz (> 0).
    harmonics : int
        Highest harmonic K (>= 2).
    gains : PDGains
        The loop's gains.

    Returns
    -------
    numpy.ndarray
        Shape (K + 1,), m.

    Examples
    --------
    >>> y = predicted_harmonics(harmonics=5)
    >>> bool(y[2] == 0.0 and y[3] > y[5] > 0.0)
    True
    """
    coulomb_a = _validate.nonnegative("coulomb_a", coulomb_a)
    ff_gain = _validate.nonnegative("ff_gain", ff_gain)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    K = _validate.whole_number("harmonics", harmonics, minimum=2)
    k = np.arange(K + 1)
    out = abs(coulomb_a - ff_gain) * sign_fourier_coefficients(K) * np.abs(
        process_sensitivity(k * f0_hz, gains))
    out[:2] = np.nan
    return out

def friction_waveform(t_s, *, coulomb_a: float = 2.0, ff_gain: float = 0.0,
                      amplitude_m: float = 0.1, f0_hz: float = 1.0, gains: PDGains = PAPER_GAINS,
                      stick_model: bool = True) -> np.ndarray:
    """Modelled net disturbance :math:`d = FF\\,\\mathrm{sgn}(\\dot r) - F` at the current junction, A.

    Without ``stick_model`` it is the square wave :math:`(FF - F_c)\\,\\mathrm{sgn}(\\cos\\omega_0 t)`.
    With it, after each reversal the stage stands still for :func:`stick_time_s`
    while static friction equals the drive, so :math:`d = -i_{PD}`: the square
    wave plus the correction :math:`g(\\tau) - \\Delta i` over the stick
    (:math:`\\tau` the time since the reversal, :math:`g = K_P a\\tau^2/2 + K_D a\\tau`),
    mirrored at the other reversal.

    Parameters
    ----------
    t_s : float or array_like
        Instants, s (the waveform is periodic in :math:`1/f_0`).
    coulomb_a, ff_gain, amplitude_m, f0_hz, gains
        As for :func:`stick_current_a`.
    stick_model : bool
        Model the stick phase (default) or return the plain square wave.

    Returns
    -------
    numpy.ndarray
        Current, A, the shape of ``t_s``.

    Examples
    --------
    >>> np.round(friction_waveform([0.0, 0.5], stick_model=False), 6).tolist()
    [-2.0, 2.0]
    """
    t = np.asarray(t_s, dtype=float)
    if not np.all(np.isfinite(t)):
        raise ValueError("t_s must be finite")
    level = _net_level(coulomb_a, ff_gain)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    phase = np.mod(t * f0_hz, 1.0)  # in periods; reversals at 1/4 and 3/4
    moving_up = (phase < 0.25) | (phase >= 0.75)
    d = np.where(moving_up, -level, level).astype(float)
    if stick_model:
        ts = stick_time_s(coulomb_a=coulomb_a, ff_gain=ff_gain, amplitude_m=amplitude_m,
                          f0_hz=f0_hz, gains=gains)
        if ts > 0.0:
            g = _gains(gains)
            a = _reversal_acceleration(amplitude_m, f0_hz)
            delta_i = 2.0 * level - g.K_f * a
            for reversal, sign in ((0.25, 1.0), (0.75, -1.0)):
                tau = (phase - reversal) / f0_hz
                m = (tau >= 0.0) & (tau < ts)
                d[m] += sign * (0.5 * g.K_P * a * tau[m] ** 2 + g.K_D * a * tau[m] - delta_i)
    return d


def predicted_spectrum(*, coulomb_a: float = 2.0, ff_gain: float = 0.0, amplitude_m: float = 0.1,
                       f0_hz: float = 1.0, harmonics: int = 10, gains: PDGains = PAPER_GAINS,
                       stick_model: bool = False) -> np.ndarray:
    """Predicted single-sided spectrum of the position, complex phasors :math:`Y_k` for k = 0…K, m.

    :math:`Y_k = P_s(jk\\omega_0) D_k` with :math:`D_k` the Fourier
    coefficients of :func:`friction_waveform`, plus the tracked reference
    :math:`T(j\\omega_0)R` (with :math:`T = (K_D s + K_P)P_s`, :math:`R = -jA`) at k = 1.
    Without ``stick_model``, :math:`D_k = (FF - F_c)(-1)^{(k-1)/2}\\,4/(\\pi k)`
    for odd k and 0 for even k, whose magnitudes are :func:`predicted_harmonics`.
    With it, the stick correction's coefficients are added (Gauss–Legendre
    quadrature of a smooth integrand, exact to rounding).  Phasors follow
    :mod:`shaketable_lab.hosidf`: :math:`a\\cos(k\\omega_0 t + \\varphi) \\to a e^{j\\varphi}`.

    Parameters
    ----------
    coulomb_a, ff_gain, amplitude_m, f0_hz, gains
        As for :func:`stick_current_a`.
    harmonics : int
        Highest harmonic K (>= 1).
    stick_model : bool
        Include the stick phase (default ``False``: the plain harmonic formula).

    Returns
    -------
    numpy.ndarray
        Complex, shape (K + 1,), m.

    Examples
    --------
    >>> y = predicted_spectrum(harmonics=9)
    >>> bool(np.allclose(np.abs(y[3::2]), predicted_harmonics(harmonics=9)[3::2]))
    True
    """
    level = _net_level(coulomb_a, ff_gain)
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    K = _validate.whole_number("harmonics", harmonics, minimum=1)
    g = _gains(gains)
    k = np.arange(K + 1)
    sign = np.where(k % 4 == 3, -1.0, 1.0)
    D = (-level * sign * sign_fourier_coefficients(K)).astype(complex)
    if stick_model:
        ts = stick_time_s(coulomb_a=coulomb_a, ff_gain=ff_gain, amplitude_m=amplitude_m,
                          f0_hz=f0_hz, gains=g)
        if ts > 0.0:
            a = _reversal_acceleration(amplitude_m, f0_hz)
            delta_i = 2.0 * level - g.K_f * a
            nodes, weights = np.polynomial.legendre.leggauss(64)
            tau = 0.5 * ts * (nodes + 1.0)
            corr = 0.5 * g.K_P * a * tau**2 + g.K_D * a * tau - delta_i
            w0 = 2.0 * math.pi * f0_hz
            # (2/T)·∫ over both reversals: the second is the mirror image, so odd k double
            integral = (0.5 * ts * weights * corr) @ np.exp(-1j * w0 * np.outer(tau, k))
            odd = k % 2 == 1
            D[odd] += 4.0 * f0_hz * np.exp(-0.5j * math.pi * k[odd]) * integral[odd]
    Y = process_sensitivity(k * f0_hz, g) * D
    if K >= 1:
        Y[1] += _tracking_response(f0_hz, g) * (-1j * amplitude_m)
    return Y
