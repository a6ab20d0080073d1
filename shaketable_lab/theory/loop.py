"""The linear PD loop every prediction passes through: process sensitivity and tracking response.

:math:`P_s(s) = 1/(K_f s^2 + K_D s + K_P)` carries a current at the
junction to the position (:func:`process_sensitivity`);
:math:`T(s) = (K_D s + K_P)/(K_f s^2 + K_D s + K_P)` carries the reference to
it (:func:`tracking_response`).
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.model.control_design import PAPER_GAINS, PDGains

__all__ = ["process_sensitivity", "tracking_response"]


def _gains(gains) -> PDGains:
    if not isinstance(gains, PDGains):
        raise TypeError(f"gains must be a PDGains (see design_pd), got {type(gains).__name__}")
    return gains


def process_sensitivity(f_hz, gains: PDGains = PAPER_GAINS) -> np.ndarray:
    """Frequency response of :math:`P_s(s) = 1/(K_f s^2 + K_D s + K_P)`, m/A.

    The transfer from a current disturbance at the plant input (friction,
    feedforward) to the position, with the PD loop closed.

    Parameters
    ----------
    f_hz : float or array_like
        Frequencies, Hz (>= 0).
    gains : PDGains
        The loop's gains (their ``K_f`` is the plant's).

    Returns
    -------
    numpy.ndarray
        Complex :math:`P_s(j 2\\pi f)`, m/A, the shape of ``f_hz``.

    Examples
    --------
    >>> abs(complex(process_sensitivity(0.0))) * PAPER_GAINS.K_P
    1.0
    """
    gains = _gains(gains)
    f = np.asarray(f_hz, dtype=float)
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError("f_hz must be finite and >= 0")
    s = 2j * np.pi * f
    return 1.0 / (gains.K_f * s**2 + gains.K_D * s + gains.K_P)


def tracking_response(f_hz, gains: PDGains = PAPER_GAINS) -> np.ndarray:
    """Frequency response of the tracking loop :math:`T(s) = (K_D s + K_P)/(K_f s^2 + K_D s + K_P)`.

    The transfer from the reference to the position without friction
    (:math:`T = (K_D s + K_P) P_s`); its magnitude slightly above 1 at the
    test frequencies makes the stage swing a little wider than the reference.

    Parameters
    ----------
    f_hz : float or array_like
        Frequencies, Hz (>= 0).
    gains : PDGains
        The loop's gains.

    Returns
    -------
    numpy.ndarray
        Complex :math:`T(j2\\pi f)`, dimensionless, the shape of ``f_hz``.

    Examples
    --------
    >>> round(float(abs(tracking_response(1.0))), 5)
    1.00442
    """
    gains = _gains(gains)
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    return (gains.K_D * s + gains.K_P) * process_sensitivity(f_hz, gains)


def _tracking_response(f_hz: float, gains: PDGains) -> complex:
    return complex(tracking_response(f_hz, gains))
