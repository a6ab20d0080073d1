"""PD design from second-order specifications, closed-loop responses and the
stability limit of the sampled loop.

Design rule (pole placement).  With the plant :math:`1/(K_f s^2)` and the PD
law :math:`i = K_P e + K_D \\dot e` acting on the error :math:`e = r - y`,
the closed-loop characteristic polynomial is
:math:`K_f s^2 + K_D s + K_P`.  Matching it to
:math:`K_f (s^2 + 2\\zeta\\omega_n s + \\omega_n^2)` gives

.. math:: K_P = K_f \\omega_n^2, \\qquad K_D = 2 \\zeta \\omega_n K_f .

The paper credits this to a second-order approximation "and Ziegler–Nichols";
the numbers it reports (:math:`K_P = 4700.4`, :math:`K_D = 74.8` for
:math:`\\zeta = 0.75`, :math:`f_n = 15` Hz) are exactly this pole placement,
the set-up rule of the table's maker.  Ziegler–Nichols cannot have produced
them: the P-only loop :math:`K_f s^2 + K_P` is marginally stable for every
:math:`K_P`, so a double integrator has no ultimate gain.

Because the D term acts on the error, the reference also passes through it:
:math:`X/R = (K_D s + K_P)/(K_f s^2 + K_D s + K_P)` has a zero at
:math:`-K_P/K_D` that the pure second-order target
:math:`\\omega_n^2/(s^2 + 2\\zeta\\omega_n s + \\omega_n^2)` lacks.  The poles
are placed as specified, but the step overshoot is about 19 % instead of the
2.8 % that :math:`\\zeta = 0.75` promises for the target.

Sampled loop.  The controller of :mod:`shaketable_lab.simulation` runs at
:math:`f_s` with a backward-difference derivative (optionally low-pass
filtered) and a zero-order hold; :func:`sampled_loop_poles` gives its exact
discrete poles, :func:`jury_conditions` the four Jury conditions of its cubic,
:func:`minimum_stable_sample_rate` the lowest stable :math:`f_s` (about 120 Hz
with the paper's gains) and :func:`unfiltered_stability_limit_hz` the same
limit in closed form.  :func:`sampled_closed_loop_transfer_function` is the
loop's exact discrete transfer function from the sampled reference to the
sampled position.

Noise.  Uniform sensor noise on :math:`(-a, a)` passes through the PD to the
current; :func:`noise_current_rms` gives its RMS in closed form (with and
without the derivative filter), :func:`derivative_cutoff_for_noise_current`
the cutoff that meets a current budget, and :func:`derivative_filter_table`
the trade-off between noise current and loop behaviour over a few cutoffs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters

__all__ = [
    "PDGains",
    "design_pd",
    "sampled_characteristic_polynomial",
    "PAPER_GAINS",
    "closed_loop_transfer_function",
    "second_order_target",
    "step_response",
    "step_overshoot_percent",
    "derivative_filter_coefficient",
    "sampled_loop_poles",
    "is_sampled_loop_stable",
    "minimum_stable_sample_rate",
    "minimum_stable_derivative_cutoff",
    "ResonancePeak",
    "closed_loop_peak",
    "peak_magnitude",
    "JuryConditions",
    "jury_conditions",
    "unfiltered_stability_limit_hz",
    "sampled_closed_loop_transfer_function",
    "sampled_pair_damping",
    "noise_current_rms",
    "derivative_cutoff_for_noise_current",
    "derivative_filter_table",
]


@dataclass(frozen=True)
class PDGains:
    """PD gains and the specification they were designed for.

    Attributes
    ----------
    K_P : float
        Proportional gain, A/m.
    K_D : float
        Derivative gain, A·s/m.
    K_f : float
        Open-loop gain of the plant the gains were designed for, A·s²/m.
    zeta : float
        Damping ratio of the placed closed-loop poles (dimensionless).
    f_n_hz : float
        Natural frequency of the placed poles, Hz.
    """

    K_P: float
    K_D: float
    K_f: float
    zeta: float
    f_n_hz: float

    def __post_init__(self):
        for name in ("K_P", "K_D", "K_f", "zeta", "f_n_hz"):
            _validate.positive(name, getattr(self, name))

    @property
    def omega_n(self) -> float:
        """Natural frequency in rad/s."""
        return 2.0 * math.pi * self.f_n_hz


def design_pd(zeta: float = 0.75, f_n_hz: float = 15.0,
              plant: PlantParameters = PAPER_PLANT) -> PDGains:
    """PD gains that place the closed-loop poles at damping ``zeta`` and frequency ``f_n_hz``.

    Uses :math:`K_P = K_f\\omega_n^2` and :math:`K_D = 2\\zeta\\omega_n K_f`
    (pole placement on :math:`K_f s^2 + K_D s + K_P`).

    Parameters
    ----------
    zeta : float
        Damping ratio, > 0 (paper: 0.75).
    f_n_hz : float
        Natural frequency in Hz, > 0 (paper: 15 Hz).
    plant : PlantParameters
        The plant whose :math:`K_f` is used.

    Returns
    -------
    PDGains

    Raises
    ------
    ValueError
        If ``zeta`` or ``f_n_hz`` is not finite and positive.

    Examples
    --------
    >>> g = design_pd()
    >>> round(g.K_P, 1), round(g.K_D, 1)
    (4700.4, 74.8)
    """
    zeta = _validate.positive("zeta", zeta)
    f_n_hz = _validate.positive("f_n_hz", f_n_hz)
    if not isinstance(plant, PlantParameters):
        raise ValueError(f"plant must be a PlantParameters, got {type(plant).__name__}")
    w_n = 2.0 * math.pi * f_n_hz
    K_P, K_D = plant.K_f * w_n * w_n, 2.0 * zeta * w_n * plant.K_f  # w_n**2 raises OverflowError
    if not (math.isfinite(K_P) and K_P > 0):  # K_P depends on f_n alone
        raise _validate.ParameterError(
            f"{{0}} = {f_n_hz:g} Hz gives K_P = K_f·ω_n² = {K_P:.3g} A/m, outside the float "
            "range; choose a natural frequency between about 1e-150 and 1e150 Hz", "f_n_hz")
    if not (math.isfinite(K_D) and K_D > 0):  # then ζ·ω_n is what over- or underflows
        raise _validate.ParameterError(
            f"{{0}} = {zeta:g} with f_n = {f_n_hz:g} Hz gives K_D = 2ζω_n·K_f = {K_D:.3g} "
            "A·s/m, outside the float range", "zeta")
    return PDGains(K_P=K_P, K_D=K_D, K_f=plant.K_f, zeta=zeta, f_n_hz=f_n_hz)


PAPER_GAINS = design_pd()
"""The paper's PD gains — K_P ≈ 4700.4 A/m and K_D ≈ 74.8 A·s/m."""


def closed_loop_transfer_function(gains: PDGains = PAPER_GAINS):
    """Reference-to-position transfer function of the continuous PD loop.

    :math:`X/R = (K_D s + K_P)/(K_f s^2 + K_D s + K_P)`: the placed poles
    and the zero at :math:`-K_P/K_D` that the D term on the error adds.

    Parameters
    ----------
    gains : PDGains

    Returns
    -------
    control.TransferFunction

    Examples
    --------
    >>> T = closed_loop_transfer_function()
    >>> round(float(abs(T(0))), 12)
    1.0
    """
    import control

    return control.tf([gains.K_D, gains.K_P], [gains.K_f, gains.K_D, gains.K_P],
                      inputs="r", outputs="x")


def second_order_target(zeta: float = 0.75, f_n_hz: float = 15.0):
    """The pure second-order system :math:`\\omega_n^2/(s^2+2\\zeta\\omega_n s+\\omega_n^2)`.

    Parameters
    ----------
    zeta : float
        Damping ratio, > 0.
    f_n_hz : float
        Natural frequency in Hz, > 0.

    Returns
    -------
    control.TransferFunction
    """
    import control

    zeta = _validate.positive("zeta", zeta)
    w_n = 2.0 * math.pi * _validate.positive("f_n_hz", f_n_hz)
    return control.tf([w_n**2], [1.0, 2.0 * zeta * w_n, w_n**2], inputs="r", outputs="x")


def step_response(system, duration_s: float = 0.2, n_points: int = 2001):
    """Unit-step response of ``system`` on a uniform grid.

    Parameters
    ----------
    system : control.TransferFunction
    duration_s : float
        Length of the response, s.
    n_points : int
        Number of time points (>= 2).

    Returns
    -------
    t : numpy.ndarray
        Time, s.
    x : numpy.ndarray
        Response to a 1 m step, m.
    """
    import control

    duration_s = _validate.positive("duration_s", duration_s)
    n_points = _validate.whole_number("n_points", n_points, minimum=2)
    t = np.linspace(0.0, duration_s, n_points)
    resp = control.step_response(system, T=t)
    return np.asarray(resp.time), np.asarray(resp.outputs).reshape(-1)


def step_overshoot_percent(system) -> float:
    """Percent overshoot of the unit-step response, from :func:`control.step_info`.

    Parameters
    ----------
    system : control.TransferFunction

    Examples
    --------
    >>> round(step_overshoot_percent(second_order_target()), 1)
    2.8
    >>> round(step_overshoot_percent(closed_loop_transfer_function()))
    19
    """
    import control

    return float(control.step_info(system)["Overshoot"])


def derivative_filter_coefficient(fs_hz: float, cutoff_hz: float | None) -> float:
    """Pole :math:`\\alpha` of the first-order derivative filter.

    The filtered derivative is
    :math:`d_n = \\alpha d_{n-1} + (1-\\alpha)(e_n - e_{n-1}) f_s` with
    :math:`\\alpha = e^{-2\\pi f_c / f_s}` (the discrete pole matched to a
    continuous first-order low-pass of cutoff :math:`f_c`); ``None`` means
    no filter (:math:`\\alpha = 0`, the plain backward difference).

    Parameters
    ----------
    fs_hz : float
        Controller sample rate, Hz.
    cutoff_hz : float or None
        Filter cutoff, Hz (> 0 and below fs/2), or ``None``.

    Returns
    -------
    float
    """
    fs_hz = _validate.positive("fs_hz", fs_hz)
    if cutoff_hz is None:
        return 0.0
    cutoff_hz = _validate.positive("derivative_cutoff_hz", cutoff_hz)
    if cutoff_hz >= fs_hz / 2.0:
        raise _validate.ParameterError(
            f"{{0}} must be below {{1}}/2 = {fs_hz / 2:g} Hz, got {_validate.show(cutoff_hz)}",
            "derivative_cutoff_hz", "fs_hz")
    return math.exp(-2.0 * math.pi * cutoff_hz / fs_hz)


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


def _loop_zeta_omega(gains: PDGains) -> tuple[float, float]:
    """Damping and natural frequency (rad/s) of :math:`K_f s^2 + K_D s + K_P`."""
    w_n = math.sqrt(gains.K_P / gains.K_f)
    return gains.K_D / (2.0 * gains.K_f * w_n), w_n


@dataclass(frozen=True)
class ResonancePeak:
    """The maximum of a magnitude response.

    Attributes
    ----------
    f_hz : float
        Frequency of the maximum, Hz.
    magnitude : float
        The maximum of :math:`|X/R|` (dimensionless).
    """

    f_hz: float
    magnitude: float

    @property
    def magnitude_db(self) -> float:
        """The maximum in dB, :math:`20\\log_{10}|X/R|`."""
        return 20.0 * math.log10(self.magnitude)


def closed_loop_peak(gains: PDGains = PAPER_GAINS) -> ResonancePeak:
    r"""Peak of :math:`|X/R|` of the continuous PD loop, in closed form.

    With :math:`u = \omega/\omega_n` the loop's magnitude is
    :math:`|X/R|^2 = (1 + 4\zeta^2u^2)/((1-u^2)^2 + 4\zeta^2u^2)`.  Setting
    the derivative with respect to :math:`w = u^2` to zero leaves
    :math:`4\zeta^2 w^2 + 2w - 2 = 0`, so the peak sits at
    :math:`u^2 = (\sqrt{1 + 8\zeta^2} - 1)/(4\zeta^2)`, below
    :math:`\omega_n` and above 0 dB for every :math:`\zeta > 0` — unlike the
    pure second-order target, which has no peak for
    :math:`\zeta \ge 1/\sqrt 2`.  :math:`\zeta` and :math:`\omega_n` are those
    of the gains, :math:`\omega_n^2 = K_P/K_f`, :math:`2\zeta\omega_n = K_D/K_f`.

    Parameters
    ----------
    gains : PDGains

    Returns
    -------
    ResonancePeak

    Examples
    --------
    >>> p = closed_loop_peak()
    >>> round(p.f_hz, 2), round(p.magnitude_db, 2)
    (11.6, 1.92)
    """
    zeta, w_n = _loop_zeta_omega(gains)
    c = 4.0 * zeta * zeta
    w = (math.sqrt(1.0 + 2.0 * c) - 1.0) / c
    mag2 = (1.0 + c * w) / ((1.0 - w) ** 2 + c * w)
    return ResonancePeak(f_hz=math.sqrt(w) * w_n / (2.0 * math.pi), magnitude=math.sqrt(mag2))


def peak_magnitude(system, f_min_hz: float = 0.01, f_max_hz: float | None = None,
                   n_points: int = 4001) -> ResonancePeak:
    """Numerical maximum of :math:`|G(j2\\pi f)|` (or :math:`|G(e^{j2\\pi f T})|`) over a band.

    A log-spaced grid followed by a golden-section refinement around the
    best grid point; works for continuous and discrete
    :class:`control.TransferFunction` objects alike.

    Parameters
    ----------
    system : control.TransferFunction
        Continuous, or discrete with sample time ``system.dt``.
    f_min_hz : float
        Lower end of the band, Hz (> 0).
    f_max_hz : float or None
        Upper end, Hz (default: 1 kHz for a continuous system, just below
        the Nyquist frequency for a discrete one).
    n_points : int
        Grid points (>= 10).

    Returns
    -------
    ResonancePeak

    Examples
    --------
    >>> p = peak_magnitude(closed_loop_transfer_function())
    >>> round(p.f_hz, 2), round(p.magnitude_db, 2)
    (11.6, 1.92)
    """
    f_min_hz = _validate.positive("f_min_hz", f_min_hz)
    n_points = _validate.whole_number("n_points", n_points, minimum=10)
    dt = system.dt if system.isdtime(strict=True) else None
    if f_max_hz is None:
        f_max_hz = 0.499 / dt if dt else 1e3
    f_max_hz = _validate.positive("f_max_hz", f_max_hz)
    if f_max_hz <= f_min_hz:
        raise ValueError(f"f_max_hz must exceed f_min_hz = {f_min_hz:g} Hz, got {f_max_hz!r}")

    def mag(f):
        s = np.exp(2j * np.pi * np.asarray(f) * dt) if dt else 2j * np.pi * np.asarray(f)
        return np.abs(np.asarray(system(s), dtype=complex))

    grid = np.geomspace(f_min_hz, f_max_hz, n_points)
    m = mag(grid)
    k = int(np.argmax(m))
    lo, hi = math.log(grid[max(k - 1, 0)]), math.log(grid[min(k + 1, n_points - 1)])
    g = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(80):  # golden section on log f
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        if mag(math.exp(a)) >= mag(math.exp(b)):
            hi = b
        else:
            lo = a
    f = math.exp(0.5 * (lo + hi))
    best = float(mag(f))
    if best < m[k]:
        f, best = float(grid[k]), float(m[k])
    return ResonancePeak(f_hz=float(f), magnitude=best)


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


def noise_current_rms(noise_m: float, gains: PDGains = PAPER_GAINS, fs_hz: float = 10_000.0,
                      derivative_cutoff_hz: float | None = None) -> float:
    """RMS current, A, that uniform sensor noise on (−a, a) makes through the PD, in closed form.

    The noise :math:`n_k` (independent, variance :math:`\\sigma^2 = a^2/3`)
    enters the controller as :math:`-(K_P n_k + K_D d_k)`, with the filtered
    backward difference, :math:`K_D d = c\\,(1 - z^{-1})/(1 - \\alpha z^{-1})\\,n`
    with :math:`c = K_D f_s (1-\\alpha)`.  The impulse response is :math:`h_0 = K_P + c`,
    :math:`h_k = -c(1-\\alpha)\\alpha^{k-1}` (k >= 1), so

    .. math:: \\sigma_i^2 = \\sigma^2\\Big[(K_P + c)^2 + c^2\\,\\frac{1-\\alpha}{1+\\alpha}\\Big],
              \\qquad c = K_D f_s (1 - \\alpha).

    Without the filter (:math:`\\alpha = 0`) and with :math:`K_P \\ll K_D f_s`
    this is :math:`K_D f_s \\sqrt 2\\, a/\\sqrt 3`.  The loop's reaction (the
    noise current moving the stage) is neglected: at 10 kHz it changes the
    RMS by well under 1 %.

    Parameters
    ----------
    noise_m : float
        Noise amplitude a, m (>= 0).
    gains : PDGains
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).

    Returns
    -------
    float

    Examples
    --------
    >>> round(noise_current_rms(1e-5), 2)
    6.13
    >>> round(noise_current_rms(1e-5, derivative_cutoff_hz=200.0), 3)
    0.552
    """
    a = _validate.nonnegative("noise_m", noise_m)
    fs_hz = _validate.positive("fs_hz", fs_hz)
    alpha = derivative_filter_coefficient(fs_hz, derivative_cutoff_hz)
    c = gains.K_D * fs_hz * (1.0 - alpha)
    sigma = a / math.sqrt(3.0)
    return sigma * math.sqrt((gains.K_P + c) ** 2 + c * c * (1.0 - alpha) / (1.0 + alpha))


def derivative_cutoff_for_noise_current(rms_a: float, noise_m: float,
                                        gains: PDGains = PAPER_GAINS,
                                        fs_hz: float = 10_000.0) -> float | None:
    """Derivative-filter cutoff, Hz, at which :func:`noise_current_rms` equals ``rms_a``.

    The noise current grows monotonically with the cutoff, from
    :math:`K_P a/\\sqrt 3` (cutoff → 0) to the unfiltered value; the root is
    found by bisection on :math:`\\log f_c`.

    Parameters
    ----------
    rms_a : float
        Allowed RMS noise current, A (> 0).
    noise_m : float
        Noise amplitude a, m (> 0).
    gains : PDGains
    fs_hz : float
        Sample rate, Hz.

    Returns
    -------
    float or None
        The cutoff, Hz; ``None`` if even the unfiltered derivative stays
        within ``rms_a`` (no filter needed).

    Raises
    ------
    ValueError
        If ``rms_a`` is below the proportional term's share
        :math:`K_P a/\\sqrt 3`, which no derivative filter removes.

    Examples
    --------
    >>> round(derivative_cutoff_for_noise_current(1.0, 1e-5))
    382
    """
    rms_a = _validate.positive("rms_a", rms_a)
    a = _validate.positive("noise_m", noise_m)
    fs_hz = _validate.positive("fs_hz", fs_hz)
    floor = gains.K_P * a / math.sqrt(3.0)
    if rms_a <= floor * (1 + 1e-9):
        raise ValueError(f"rms_a must exceed K_P·a/√3 = {floor:.4g} A, which the derivative "
                         f"filter cannot remove, got {rms_a!r}")
    if noise_current_rms(a, gains, fs_hz, None) <= rms_a:
        return None
    lo, hi = math.log(1e-9 * fs_hz), math.log(0.5 * fs_hz * (1 - 1e-12))
    if noise_current_rms(a, gains, fs_hz, math.exp(hi)) <= rms_a:
        return math.exp(hi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if noise_current_rms(a, gains, fs_hz, math.exp(mid)) > rms_a:
            hi = mid
        else:
            lo = mid
        if hi - lo < 1e-12:
            break
    return math.exp(0.5 * (lo + hi))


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
