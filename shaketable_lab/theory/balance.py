"""Friction as an equivalent viscous damping, and the first-harmonic balance of the loop."""

from __future__ import annotations

import math

import numpy as np  # noqa: F401 (the examples use np)

from shaketable_lab import _validate
from shaketable_lab.model.control_design import PAPER_GAINS, PDGains
from shaketable_lab.theory.describing_function import sign_describing_function
from shaketable_lab.theory.loop import _gains, _tracking_response

__all__ = ["friction_equivalent_damping", "harmonic_balance_fundamental"]


def friction_equivalent_damping(coulomb_a: float, velocity_amplitude_m_s: float) -> float:
    """Describing function of Coulomb friction as a viscous coefficient, A·s/m: :math:`4F_c/(\\pi V)`.

    For a sinusoidal velocity of amplitude V the fundamental of
    :math:`F_c\\,\\mathrm{sgn}(\\dot x)` equals :math:`b_{eq}\\dot x` with
    :math:`b_{eq} = F_c N(V)`, :math:`N` the describing function of sgn.

    Parameters
    ----------
    coulomb_a : float
        Coulomb level F_c, A (>= 0).
    velocity_amplitude_m_s : float
        Velocity amplitude V, m/s (> 0).

    Examples
    --------
    >>> round(friction_equivalent_damping(2.0, 0.1 * 2 * np.pi), 3)
    4.053
    """
    coulomb_a = _validate.nonnegative("coulomb_a", coulomb_a)
    return coulomb_a * sign_describing_function(_validate.positive(
        "velocity_amplitude_m_s", velocity_amplitude_m_s))


def harmonic_balance_fundamental(*, coulomb_a: float = 2.0, ff_gain: float = 0.0,
                                 amplitude_m: float = 0.1, f0_hz: float = 1.0,
                                 gains: PDGains = PAPER_GAINS, tol: float = 1e-13,
                                 max_iter: int = 200) -> complex:
    """First-harmonic balance of the loop: the fundamental phasor :math:`X_1` of the position, m.

    Friction is replaced by its describing function, a viscous coefficient
    :math:`b_{eq} = 4F_c/(\\pi|j\\omega_0 X_1|)` that depends on the answer
    itself, and the feedforward by its fundamental :math:`(4FF/\\pi)\\cos\\omega_0 t`:

    .. math:: X_1 = \\frac{(K_D s + K_P)R + 4FF/\\pi}{K_f s^2 + (K_D + b_{eq})s + K_P},
              \\quad s = j\\omega_0, \\quad R = -jA,

    solved by fixed-point iteration.  Phasors follow
    :mod:`shaketable_lab.hosidf`: :math:`a\\cos(\\omega_0 t + \\varphi) \\to a e^{j\\varphi}`.

    Parameters
    ----------
    coulomb_a : float
        Coulomb level F_c, A (>= 0).
    ff_gain : float
        Feedforward gain FF, A (>= 0).
    amplitude_m, f0_hz, gains
        As for :func:`stick_threshold_a`.
    tol : float
        Relative change of :math:`X_1` at which the iteration stops (> 0).
    max_iter : int
        Iteration limit (>= 1).

    Raises
    ------
    RuntimeError
        If the iteration does not converge within ``max_iter`` steps.

    Examples
    --------
    >>> x1 = harmonic_balance_fundamental(coulomb_a=0.0)
    >>> bool(abs(x1 - _tracking_response(1.0, PAPER_GAINS) * -0.1j) < 1e-15)
    True
    """
    coulomb_a = _validate.nonnegative("coulomb_a", coulomb_a)
    ff_gain = _validate.nonnegative("ff_gain", ff_gain)
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    tol = _validate.positive("tol", tol)
    max_iter = _validate.whole_number("max_iter", max_iter, minimum=1)
    g = _gains(gains)
    s = 2j * math.pi * f0_hz
    R = -1j * amplitude_m
    drive = (g.K_D * s + g.K_P) * R + 4.0 * ff_gain / math.pi
    x1 = _tracking_response(f0_hz, g) * R
    for _ in range(max_iter):
        b_eq = friction_equivalent_damping(coulomb_a, abs(s * x1)) if coulomb_a > 0 else 0.0
        new = drive / (g.K_f * s * s + (g.K_D + b_eq) * s + g.K_P)
        if abs(new - x1) <= tol * abs(new):
            return complex(new)
        x1 = new
    raise RuntimeError(f"the harmonic balance did not converge in {max_iter} iterations")
