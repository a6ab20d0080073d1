"""Where the PD gains come from: the P-only loop's poles and the Ziegler–Nichols rows."""

from __future__ import annotations

import math

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.plant import PAPER_PLANT
from shaketable_lab.reproduction.paper import PAPER

__all__ = ["p_only_loop_poles", "ziegler_nichols_rows"]


def p_only_loop_poles(K_P: float, *, K_f: float = PAPER_PLANT.K_f, fs_hz: float | None = 10_000.0):
    """Closed-loop poles of a proportional-only loop on the double integrator 1/(K_f s²).

    Continuous: :math:`K_f s^2 + K_P = 0`, so :math:`s = \\pm j\\sqrt{K_P/K_f}`
    — undamped for *every* K_P > 0.  Sampled with a zero-order hold
    (period T, no extra delay): the plant is
    :math:`T^2(z + 1)/(2K_f(z - 1)^2)` and the loop's characteristic
    polynomial :math:`z^2 + (c - 2)z + (1 + c)`, :math:`c = K_P T^2/(2K_f)`,
    whose roots multiply to :math:`1 + c > 1` — unstable for every K_P > 0.
    Either way no gain separates stable from unstable: there is no ultimate
    gain for Ziegler–Nichols to find.

    Parameters
    ----------
    K_P : float
        Proportional gain, A/m (> 0).
    K_f : float
        Plant gain, A·s²/m (> 0).
    fs_hz : float or None
        Sample rate of the sampled loop, Hz; ``None`` skips it.

    Returns
    -------
    continuous : numpy.ndarray
        The two poles in s, rad/s.
    sampled : numpy.ndarray or None
        The two poles in z.

    Examples
    --------
    >>> s, z = p_only_loop_poles(4700.4)
    >>> bool(np.all(s.real == 0) and np.max(np.abs(z)) > 1)
    True
    """
    K_P = _validate.positive("K_P", K_P)
    K_f = _validate.positive("K_f", K_f)
    w = math.sqrt(K_P / K_f)
    continuous = np.array([1j * w, -1j * w])
    sampled = None
    if fs_hz is not None:
        T = 1.0 / _validate.positive("fs_hz", fs_hz)
        c = K_P * T * T / (2.0 * K_f)
        sampled = np.roots([1.0, c - 2.0, 1.0 + c])
    return continuous, sampled


def ziegler_nichols_rows(gains_a_per_m=(100.0, 1000.0, PAPER["K_P"], 20_000.0), *,
                         K_f: float = PAPER_PLANT.K_f, fs_hz: float = 10_000.0) -> list[dict]:
    """The P-only loop for several gains: damping, oscillation frequency, largest sampled pole magnitude.

    Parameters
    ----------
    gains_a_per_m : sequence of float
        Proportional gains K_P, A/m.
    K_f : float
        Plant gain, A·s²/m.
    fs_hz : float
        Sample rate of the sampled loop, Hz.

    Returns
    -------
    list of dict
    """
    rows = []
    for kp in gains_a_per_m:
        s, z = p_only_loop_poles(kp, K_f=K_f, fs_hz=fs_hz)
        w = float(np.max(s.imag))
        rows.append({"K_P (A/m)": float(kp), "continuous poles Re s (1/s)": float(np.max(s.real)),
                     "damping ratio": 0.0, "oscillation (Hz)": w / (2.0 * math.pi),
                     "sampled |z| max": float(np.max(np.abs(z)))})
    return rows
