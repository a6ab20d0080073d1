"""Response spectra: the pseudo-acceleration spectrum of an acceleration history.

For each natural period :math:`T_n` the damped single-degree-of-freedom oscillator

.. math:: \\ddot u + 2\\zeta\\omega_n \\dot u + \\omega_n^2 u = -a_g(t), \\qquad \\omega_n = 2\\pi/T_n,

is solved *exactly* for an excitation that is linear between samples (the
Nigam–Jennings method): the state :math:`(u, \\dot u)` advances by the exact
transition matrix :math:`\\Phi = e^{Fh}` and two load matrices for the values
at the start and the end of the step, all from one matrix exponential of an
augmented system.  That recursion is a second-order linear filter of
:math:`a_g`, so it runs as :func:`scipy.signal.lfilter` (compiled), fast enough
for a 10 kHz record.  The pseudo-acceleration is :math:`A = \\omega_n^2 \\max|u|`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shaketable_lab import _validate

__all__ = ["ResponseSpectrum", "response_spectrum", "default_periods", "SAMPLES_PER_PERIOD"]

SAMPLES_PER_PERIOD = 40
"""Fewest samples per oscillator period at which the peak is read (the record is refined
linearly where it is coarser): the sampled peak is then within 1 − cos(π/40) ≈ 0.3 % of the true one."""


def default_periods(n: int = 120, low_s: float = 0.05, high_s: float = 3.0) -> np.ndarray:
    """Log-spaced natural periods, s (default 120 from 0.05 s to 3 s).

    Parameters
    ----------
    n : int
        Number of periods (>= 2).
    low_s, high_s : float
        Range, s (0 < low_s < high_s).
    """
    n = _validate.whole_number("n", n, minimum=2)
    low_s = _validate.positive("low_s", low_s)
    high_s = _validate.positive("high_s", high_s)
    if high_s <= low_s:
        raise ValueError(f"high_s must exceed low_s = {low_s:g} s, got {high_s!r}")
    return np.geomspace(low_s, high_s, n)


@dataclass(frozen=True, eq=False)
class ResponseSpectrum:
    """A pseudo-acceleration response spectrum.

    Attributes
    ----------
    periods_s : numpy.ndarray
        Natural periods, s.
    damping : float
        Damping ratio ζ of the oscillators.
    psa_g : numpy.ndarray
        Pseudo-acceleration :math:`\\omega_n^2 \\max|u|`, g (same unit as the excitation).
    peak_displacement : numpy.ndarray
        :math:`\\max|u|` in the excitation's unit times s² (g·s²).
    """

    periods_s: np.ndarray
    damping: float
    psa_g: np.ndarray
    peak_displacement: np.ndarray

    def at(self, period_s: float) -> float:
        """PSA at one period, g (linear interpolation in log-period).

        Parameters
        ----------
        period_s : float
            A period inside the spectrum's range, s.
        """
        period_s = _validate.positive("period_s", period_s)
        if not self.periods_s[0] <= period_s <= self.periods_s[-1]:
            raise ValueError(f"period_s must lie in {self.periods_s[0]:g}…{self.periods_s[-1]:g} s, "
                             f"got {period_s!r}")
        return float(np.interp(np.log(period_s), np.log(self.periods_s), self.psa_g))


def _transition(omega: float, zeta: float, h: float):
    """Nigam–Jennings step for u'' + 2ζωu' + ω²u = p (linear p over the step).

    Returns ``(Phi, W0, W1)``: ``x_{i+1} = Phi x_i + W0 p_i + W1 p_{i+1}`` for
    ``x = (u, u')``, in the closed form of Chopra, *Dynamics of Structures*,
    Table 5.2.1 (unit mass, stiffness ω²).
    """
    k = omega * omega
    q = np.sqrt(1.0 - zeta * zeta)
    wd = omega * q
    e = np.exp(-zeta * omega * h)
    sn, cs = np.sin(wd * h), np.cos(wd * h)
    A = e * (zeta / q * sn + cs)
    B = e * sn / wd
    C = (2 * zeta / (omega * h) + e * (((1 - 2 * zeta**2) / (wd * h) - zeta / q) * sn
                                       - (1 + 2 * zeta / (omega * h)) * cs)) / k
    D = (1 - 2 * zeta / (omega * h) + e * ((2 * zeta**2 - 1) / (wd * h) * sn
                                           + 2 * zeta / (omega * h) * cs)) / k
    Ap = -e * omega / q * sn
    Bp = e * (cs - zeta / q * sn)
    Cp = (-1 / h + e * ((omega / q + zeta / (h * q)) * sn + cs / h)) / k
    Dp = (1 - e * (zeta / q * sn + cs)) / (k * h)
    return np.array([[A, B], [Ap, Bp]]), np.array([C, Cp]), np.array([D, Dp])


def _filter_coefficients(omega: float, zeta: float, h: float):
    """lfilter (b, a) giving u_k from a_g samples (p = -a_g), exact for piecewise-linear a_g."""
    Phi, W0, W1 = _transition(omega, zeta, h)
    B0, B1 = -W0, -W1          # weights of a_i and a_{i+1}
    A11, A12, A21, A22 = Phi[0, 0], Phi[0, 1], Phi[1, 0], Phi[1, 1]
    # u(z) = [z - A22, A12] (B0 + B1 z) / det(zI - Phi)
    b = np.array([B1[0], B0[0] - A22 * B1[0] + A12 * B1[1], -A22 * B0[0] + A12 * B0[1]])
    a = np.array([1.0, -(A11 + A22), A11 * A22 - A12 * A21])
    return b, a


def response_spectrum(acceleration, dt_s: float, periods_s=None, damping: float = 0.05) -> ResponseSpectrum:
    """Pseudo-acceleration spectrum of an acceleration history (exact for piecewise-linear input).

    Parameters
    ----------
    acceleration : array_like or GroundMotion
        Acceleration samples (any unit; g gives PSA in g), or a
        :class:`~shaketable_lab.earthquakes.ground_motion.GroundMotion` (then ``dt_s``
        may be ``None``).
    dt_s : float or None
        Sample step, s.
    periods_s : array_like or None
        Natural periods, s (default :func:`default_periods`).
    damping : float
        Damping ratio ζ, 0 <= ζ < 1 (default 0.05).

    Returns
    -------
    ResponseSpectrum

    Notes
    -----
    Where the record's step exceeds 1/40 of a period the excitation is
    refined linearly (the same piecewise-linear function) before the peak is
    read, since a peak read only at the samples of a coarse record can miss
    the true one by up to 1 − cos(π·Δt/T) (7 % at T = 0.1 s for El Centro's
    0.02 s step).  The oscillators start at rest; the excitation ramps in from 0 over one
    step before the first sample (immaterial for records that start at 0,
    as recorded accelerograms do) and is followed by zeros for the longest
    period, so that a peak of the free vibration after the record counts.

    Examples
    --------
    >>> from shaketable_lab.earthquakes.ground_motion import el_centro_1940
    >>> s = response_spectrum(el_centro_1940(), None, [0.5, 1.0, 2.0], damping=0.02)
    >>> np.round(s.psa_g, 3).tolist()  # Chopra: 1.09, 0.610, 0.191
    [1.098, 0.61, 0.191]
    """
    from scipy import signal

    if hasattr(acceleration, "acceleration_g") and hasattr(acceleration, "dt_s"):
        dt_s = acceleration.dt_s if dt_s is None else dt_s
        acceleration = acceleration.acceleration_g
    if dt_s is None:
        raise _validate.ParameterError("{0} must be given for an array of samples", "dt_s")
    dt_s = _validate.positive("dt_s", dt_s)
    a = _validate.real_array("acceleration", acceleration, finite=False)
    if a.ndim != 1 or a.size < 2 or not np.all(np.isfinite(a)):
        raise ValueError("acceleration must be a 1-D array of at least 2 finite samples")
    damping = _validate.finite("damping", damping)
    if not 0.0 <= damping < 1.0:
        raise _validate.ParameterError(f"{{0}} must lie in [0, 1), got {_validate.show(damping)}", "damping")
    periods = default_periods() if periods_s is None else _validate.real_array("periods_s", periods_s, finite=False)
    if periods.ndim != 1 or periods.size == 0 or not np.all(np.isfinite(periods)) or np.any(periods <= 0):
        raise ValueError("periods_s must be a non-empty 1-D sequence of periods > 0")
    # the oscillator continues after the record ends: free vibration to its next peaks
    tail = int(np.ceil(np.max(periods) / dt_s))
    padded = np.concatenate([a, np.zeros(tail)])
    t = np.arange(padded.size) * dt_s
    refined = {}
    peak = np.empty(periods.size)
    for j, T in enumerate(periods):  # one compiled filter pass per period
        # the peak is read at the samples: at least SAMPLES_PER_PERIOD of them per period, on
        # the same piecewise-linear excitation (so the solution stays exact)
        m = max(1, int(np.ceil(SAMPLES_PER_PERIOD * dt_s / T)))
        if m not in refined:
            fine = np.arange((padded.size - 1) * m + 1) * (dt_s / m)
            refined[m] = padded if m == 1 else np.interp(fine, t, padded)
        omega = 2.0 * np.pi / T
        b, den = _filter_coefficients(omega, damping, dt_s / m)
        peak[j] = np.max(np.abs(signal.lfilter(b, den, refined[m])))
    omega = 2.0 * np.pi / periods
    return ResponseSpectrum(periods.copy(), damping, omega**2 * peak, peak)
