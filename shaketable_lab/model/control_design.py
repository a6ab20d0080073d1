"""PD design from second-order specifications, the continuous closed loop, the noise current.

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

The sampled loop the simulator runs (its exact poles, Jury conditions and stability
limits, with and without a transport delay) is :mod:`shaketable_lab.model.sampled_loop`.

Noise.  Uniform sensor noise on :math:`(-a, a)` passes through the PD to the
current; :func:`noise_current_rms` gives its RMS in closed form (with and
without the derivative filter), :func:`derivative_cutoff_for_noise_current`
the cutoff that meets a current budget (the trade-off over a few cutoffs, with the sampled
loop's damping, is :func:`~shaketable_lab.model.sampled_loop.derivative_filter_table`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters

__all__ = ["PDGains", "design_pd", "PAPER_GAINS", "check_gains", "closed_loop_transfer_function",
           "second_order_target", "step_response", "step_overshoot_percent",
           "derivative_filter_coefficient", "ResonancePeak", "closed_loop_peak", "peak_magnitude",
           "noise_current_rms", "derivative_cutoff_for_noise_current"]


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


def check_gains(gains) -> PDGains:
    """``gains``, or the paper's :data:`PAPER_GAINS` for None; TypeError for anything else.

    Parameters
    ----------
    gains : PDGains or None
        The controller's gains.
    """
    if gains is None:
        return PAPER_GAINS
    if not isinstance(gains, PDGains):
        raise TypeError(f"gains must be a PDGains (see design_pd), got {type(gains).__name__}")
    return gains
