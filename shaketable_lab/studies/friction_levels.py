"""Pencil and paper: the effective Coulomb level each harmonic of the friction sees.

* :func:`effective_friction_levels` — :math:`F_{\\mathrm{eff},k}`, the k-th Fourier coefficient
  of the friction along the stage's steady velocity divided by that of
  :math:`\\mathrm{sgn}(\\dot r)`; :func:`stribeck_level_formula`, its closed form for a
  Stribeck dip.
* :func:`predicted_friction_harmonics` — the harmonic formula with :math:`F_c` replaced by
  :math:`F_{\\mathrm{eff},k}`; :func:`predicted_ff_optimum`, the FF that minimises their sum.
* :func:`measured_friction_levels` — the same levels read off the friction force of a run.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import Coulomb, Friction, Stribeck  # noqa: F401 (the examples' laws)
from shaketable_lab.model.control_design import PAPER_GAINS, PDGains
from shaketable_lab.simulation import simulate  # noqa: F401 (the examples' runs)
from shaketable_lab.studies.linear_error import _closed_loop, _process_sensitivity
from shaketable_lab.theory import sign_fourier_coefficients

__all__ = ["effective_friction_levels", "stribeck_level_formula", "predicted_friction_harmonics",
           "predicted_ff_optimum", "measured_friction_levels"]


def effective_friction_levels(friction: Friction, *, amplitude_m: float = 0.1, f0_hz: float = 1.0,
                              harmonics: int = 10, follow_loop: bool = True,
                              gains: PDGains = PAPER_GAINS, n_points: int = 16384) -> np.ndarray:
    """Effective Coulomb level :math:`F_{\\mathrm{eff},k}` that harmonic k of the friction has, A.

    The viscous part :math:`b v` of the friction is linear: it is moved into
    the loop (the damping :math:`K_D` becomes :math:`K_D + b`), and the rest,
    :math:`F_{nl}(v) = F(v) - b v`, is evaluated along the velocity the
    linear loop gives the stage,
    :math:`v(\\theta) = |T|\\,A\\omega_0\\cos(\\theta - \\varphi)` with
    :math:`\\theta = \\omega_0 t`, :math:`T = X/R(j\\omega_0)` and its lag
    :math:`\\varphi` (or exactly the reference's velocity,
    ``follow_loop=False``).  Its k-th complex Fourier coefficient is
    divided by that of :math:`\\mathrm{sgn}(\\cos\\theta) = \\mathrm{sgn}(\\dot r)`:

    .. math:: F_{\\mathrm{eff},k} = \\frac{c_k[F_{nl}(v)]}{c_k[\\mathrm{sgn}(\\dot r)]}.

    Coulomb friction gives :math:`F_c e^{-jk\\varphi}` for every odd k (just
    :math:`F_c` in phase with the reference); a Stribeck dip raises the level
    most at high k and low speed.

    Parameters
    ----------
    friction : Friction
        The friction law.
    amplitude_m : float
        Reference amplitude A, m (> 0).
    f0_hz : float
        Reference frequency, Hz (> 0).
    harmonics : int
        Highest harmonic K (>= 1).
    follow_loop : bool
        Use the linear loop's velocity (amplitude :math:`|T|` and lag) instead of the reference's.
    gains : PDGains
        The loop's gains.
    n_points : int
        Points per period of the quadrature (>= 64).

    Returns
    -------
    numpy.ndarray
        Complex, shape (K + 1,), A; ``nan`` for k = 0 and the even k.

    Examples
    --------
    >>> lev = effective_friction_levels(Coulomb(2.0), follow_loop=False, harmonics=5)
    >>> np.round(lev[[1, 3, 5]].real, 3).tolist()
    [2.0, 2.0, 2.0]
    """
    if not isinstance(friction, Friction):
        raise TypeError(f"friction must be a Friction model, got {type(friction).__name__}")
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    K = _validate.whole_number("harmonics", harmonics, minimum=1)
    n = _validate.whole_number("n_points", n_points, minimum=64)
    if not isinstance(follow_loop, bool):
        raise ValueError(f"follow_loop must be True or False, got {follow_loop!r}")
    b = friction.viscous_a_s_per_m
    theta = (np.arange(n) + 0.5) * (2.0 * np.pi / n)
    V = amplitude_m * 2.0 * np.pi * f0_hz
    T = complex(_closed_loop(f0_hz, gains, b)) if follow_loop else 1.0 + 0j
    v = abs(T) * V * np.cos(theta + np.angle(T))
    F = friction.force(v) - b * v
    k = np.arange(K + 1)
    c = 2.0 / n * (np.exp(-1j * np.outer(k, theta)) @ F)  # a e^{j phi} for a cos(k theta + phi)
    sgn = sign_fourier_coefficients(K) * np.where(k % 4 == 3, -1.0, 1.0)  # cosine series of sgn(cos)
    out = np.full(K + 1, np.nan + 0j)
    odd = k % 2 == 1
    out[odd] = c[odd] / sgn[odd]
    return out


def stribeck_level_formula(friction: Friction, *, amplitude_m: float = 0.1, f0_hz: float = 1.0,
                           harmonics: int = 10) -> np.ndarray:
    """Closed form of the Stribeck effective levels: :math:`F_c + (F_s - F_c)\\,2x_k D(x_k)`, A.

    Near a reversal the reference velocity is linear in the phase,
    :math:`v \\approx V\\psi` with :math:`V = A\\omega_0`; the Stribeck excess
    :math:`\\mathrm{sgn}(v)(F_s - F_c)e^{-(v/v_s)^2}` is then an odd pulse in
    :math:`\\psi` of width :math:`v_s/V`.  Its sine integral is
    :math:`\\int_0^\\infty e^{-(\\psi V/v_s)^2}\\sin k\\psi\\,d\\psi = (v_s/V)\\,D(x_k)`,
    with Dawson's function :math:`D` and :math:`x_k = k v_s/(2V)`, so each
    harmonic sees :math:`F_{\\mathrm{eff},k} = F_c + (F_s - F_c)\\,2x_k D(x_k)`.
    :math:`2xD(x)` rises from :math:`2x^2` to a peak of 1.28 near
    :math:`x = 1.5` and falls back to 1: slow reversals (small V) let the
    high harmonics see the whole breakaway level.  Valid for
    :math:`v_s \\ll V`; the reference is followed exactly and a viscous part
    is ignored.

    Parameters
    ----------
    friction : Friction
        A Stribeck (or any) friction law; with F_s = F_c every level is F_c.
    amplitude_m : float
        Reference amplitude A, m (> 0).
    f0_hz : float
        Reference frequency, Hz (> 0).
    harmonics : int
        Highest harmonic K (>= 1).

    Returns
    -------
    numpy.ndarray
        Real, shape (K + 1,), A; ``nan`` for k = 0 and the even k.

    Examples
    --------
    >>> lev = stribeck_level_formula(Stribeck(2.0, 3.0, 5e-3), amplitude_m=0.1, f0_hz=1.0)
    >>> bool(2.0 < lev[3] < lev[9] < 2.01)
    True
    """
    from scipy.special import dawsn

    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    K = _validate.whole_number("harmonics", harmonics, minimum=1)
    V = amplitude_m * 2.0 * np.pi * f0_hz
    k = np.arange(K + 1)
    x = k * friction.stribeck_velocity_m_s / (2.0 * V)
    out = friction.coulomb_a + (friction.static_a - friction.coulomb_a) * 2.0 * x * dawsn(x)
    out = out.astype(float)
    out[k % 2 == 0] = np.nan
    return out


def predicted_friction_harmonics(friction: Friction, *, ff_gain: float = 0.0,
                                 amplitude_m: float = 0.1, f0_hz: float = 1.0,
                                 harmonics: int = 10, follow_loop: bool = True,
                                 gains: PDGains = PAPER_GAINS) -> np.ndarray:
    """The harmonic formula with effective levels: :math:`|Y_k|`, m, for k = 0…K.

    :math:`|Y_k| = \\tfrac{4}{\\pi k}\\,|F_{\\mathrm{eff},k} - FF|\\,|P_s(jk\\omega_0)|`
    for odd :math:`k \\ge 3`, 0 for even k, ``nan`` for k = 0, 1 (see
    :func:`effective_friction_levels`; :math:`P_s` includes a viscous part
    :math:`b` in its damping).  For Coulomb friction and ``follow_loop=False``
    it is :func:`shaketable_lab.theory.predicted_harmonics`.  Valid while the
    stage slides through its reversals.

    Parameters
    ----------
    friction : Friction
        The friction law.
    ff_gain : float
        Feedforward gain FF, A (>= 0).
    amplitude_m, f0_hz, harmonics, follow_loop, gains
        As for :func:`effective_friction_levels` (``harmonics`` >= 2).

    Returns
    -------
    numpy.ndarray
        Shape (K + 1,), m.

    Examples
    --------
    >>> from shaketable_lab.theory import predicted_harmonics
    >>> a = predicted_friction_harmonics(Coulomb(2.0), follow_loop=False)
    >>> bool(np.allclose(a[2:], predicted_harmonics()[2:]))
    True
    """
    ff_gain = _validate.nonnegative("ff_gain", ff_gain)
    K = _validate.whole_number("harmonics", harmonics, minimum=2)
    lev = effective_friction_levels(friction, amplitude_m=amplitude_m, f0_hz=f0_hz, harmonics=K,
                                    follow_loop=follow_loop, gains=gains)
    k = np.arange(K + 1)
    Ps = np.abs(_process_sensitivity(k * f0_hz, gains, friction.viscous_a_s_per_m))
    out = np.zeros(K + 1)
    odd = k % 2 == 1
    out[odd] = sign_fourier_coefficients(K)[odd] * np.abs(lev[odd] - ff_gain) * Ps[odd]
    out[:2] = np.nan
    return out


def predicted_ff_optimum(friction: Friction, *, amplitude_m: float = 0.1, f0_hz: float = 1.0,
                         harmonics: int = 10, follow_loop: bool = True,
                         gains: PDGains = PAPER_GAINS, ff_max: float | None = None,
                         resolution_a: float = 1e-3) -> float:
    """FF, A, that minimises the sum of :func:`predicted_friction_harmonics` over odd k = 3…K.

    When every odd harmonic is significant, Eq. 7 divides that sum by
    almost the same :math:`N_K|\\bar Y(\\omega_0)|` at every FF, so this is its
    predicted minimiser.  The sum is a weighted sum of distances
    :math:`|F_{\\mathrm{eff},k} - FF|` with weights
    :math:`\\tfrac{4}{\\pi k}|P_s(jk\\omega_0)|`: for real levels its minimiser
    is their weighted median.

    Parameters
    ----------
    friction : Friction
        The friction law.
    amplitude_m, f0_hz, harmonics, follow_loop, gains
        As for :func:`effective_friction_levels` (``harmonics`` >= 3).
    ff_max : float or None
        Upper end of the search, A (default: twice the breakaway level, at least 1 A).
    resolution_a : float
        Grid step of the search, A (> 0).

    Returns
    -------
    float

    Examples
    --------
    >>> round(predicted_ff_optimum(Coulomb(2.0), f0_hz=1.0), 2)
    2.0
    """
    K = _validate.whole_number("harmonics", harmonics, minimum=3)
    step = _validate.positive("resolution_a", resolution_a)
    top = max(2.0 * friction.breakaway_a, 1.0) if ff_max is None else _validate.positive("ff_max", ff_max)
    lev = effective_friction_levels(friction, amplitude_m=amplitude_m, f0_hz=f0_hz, harmonics=K,
                                    follow_loop=follow_loop, gains=gains)
    k = np.arange(K + 1)
    sel = (k % 2 == 1) & (k >= 3)
    w = sign_fourier_coefficients(K)[sel] * np.abs(
        _process_sensitivity(k[sel] * f0_hz, gains, friction.viscous_a_s_per_m))
    grid = np.arange(0.0, top + 0.5 * step, step)
    cost = np.abs(lev[sel][None, :] - grid[:, None]) @ w
    return float(grid[int(np.argmin(cost))])


def measured_friction_levels(result, *, harmonics: int = 10, skip_periods: int = 1) -> np.ndarray:
    """Effective Coulomb levels of the friction a simulation applied, A (complex, k = 0…K).

    The measured counterpart of :func:`effective_friction_levels`: the k-th
    Fourier coefficient of the simulator's friction force over the analysed
    periods, divided by that of :math:`\\mathrm{sgn}(\\dot r)`; ``nan`` for
    k = 0 and the even k.

    Parameters
    ----------
    result : SimulationResult
        A single run of :func:`~shaketable_lab.simulation.simulate` (it stores the friction force).
    harmonics : int
        Highest harmonic K (>= 1).
    skip_periods : int
        Transient periods dropped.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> lev = measured_friction_levels(simulate(ff_gain=2.0, periods=3), harmonics=3)
    >>> bool(abs(lev[3] - 2.0) < 0.01)
    True
    """
    if getattr(result, "friction_force", None) is None:
        raise ValueError("result must be a single simulate() run: batch rows do not keep the friction")
    K = _validate.whole_number("harmonics", harmonics, minimum=1)
    skip_periods = _validate.whole_number("skip_periods", skip_periods)
    fs, f0 = result.settings.fs_hz, result.settings.f0_hz
    P = int(round(fs / f0))
    n_periods = result.t.size // P - skip_periods
    if n_periods < 1:
        raise ValueError(f"skip_periods = {skip_periods} leaves no whole period")
    sl = slice(skip_periods * P, (skip_periods + n_periods) * P)
    _, _, rdot, _ = result.settings.reference.sample(result.t.size, fs)
    k = np.arange(K + 1)
    theta = 2.0 * np.pi * f0 * result.t[sl]
    basis = np.exp(-1j * np.outer(k, theta))
    c_f = basis @ result.friction_force[sl]
    c_s = basis @ np.sign(rdot[sl])
    out = np.full(K + 1, np.nan + 0j)
    odd = k % 2 == 1
    out[odd] = c_f[odd] / c_s[odd]
    return out
