"""The stick condition, current and time at a reversal, and the sticks measured in a record.

At a reversal the drive when the velocity reaches zero is
:math:`i_0 \\approx F_c - 2FF - K_f a` (:func:`stick_current_a`); static
friction holds it if :math:`F_c - FF \\ge K_f a/2` (:func:`stick_threshold_a`,
:func:`sticks_at_reversal`, :func:`no_stick_ff_a`).  Once stuck, the PD current
ramps as :math:`K_P a t^2/2 + K_D a t` (:func:`stick_ramp_current_a`) until it
has changed by :math:`2(F_c - FF) - K_f a` (:func:`stick_time_s`).
:func:`measured_sticks` reads the stick phases off a simulated record.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.control_design import PAPER_GAINS, PDGains
from shaketable_lab.theory.loop import _gains

__all__ = ["stick_threshold_a", "sticks_at_reversal", "stick_current_a", "no_stick_ff_a",
           "stick_time_s", "stick_ramp_current_a", "StickPhases", "measured_sticks"]


def _reversal_acceleration(amplitude_m, f0_hz) -> float:
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    return amplitude_m * (2.0 * math.pi * f0_hz) ** 2


def _net_level(coulomb_a, ff_gain) -> float:
    """F_c − FF, the friction the PD must overcome at a reversal, A."""
    coulomb_a = _validate.nonnegative("coulomb_a", coulomb_a)
    ff_gain = _validate.nonnegative("ff_gain", ff_gain)
    return coulomb_a - ff_gain


def stick_threshold_a(*, amplitude_m: float = 0.1, f0_hz: float = 1.0,
                      gains: PDGains = PAPER_GAINS) -> float:
    """Coulomb level, A, above which the stage sticks at each reversal: :math:`K_f A\\omega_0^2/2`.

    With feedforward the condition reads :math:`F_c - FF > K_f A\\omega_0^2/2`
    (:func:`sticks_at_reversal`).

    Parameters
    ----------
    amplitude_m : float
        Reference amplitude A, m (> 0).
    f0_hz : float
        Reference frequency, Hz (> 0).
    gains : PDGains
        Supplies :math:`K_f`.

    Examples
    --------
    >>> round(stick_threshold_a(), 3)
    1.045
    """
    return 0.5 * _gains(gains).K_f * _reversal_acceleration(amplitude_m, f0_hz)


def sticks_at_reversal(*, coulomb_a: float = 2.0, amplitude_m: float = 0.1, f0_hz: float = 1.0,
                       gains: PDGains = PAPER_GAINS, ff_gain: float = 0.0) -> bool:
    """Whether the stage sticks at a reversal: :math:`F_c - FF > K_f A\\omega_0^2/2`.

    Parameters
    ----------
    coulomb_a : float
        Coulomb level F_c, A (>= 0).
    amplitude_m, f0_hz, gains
        As for :func:`stick_threshold_a`.
    ff_gain : float
        Feedforward gain FF, A (>= 0; default 0, PD only).

    Examples
    --------
    >>> sticks_at_reversal(), sticks_at_reversal(coulomb_a=1.0), sticks_at_reversal(ff_gain=1.0)
    (True, False, False)
    """
    level = _net_level(coulomb_a, ff_gain)
    return level > stick_threshold_a(amplitude_m=amplitude_m, f0_hz=f0_hz, gains=gains)


def stick_current_a(*, coulomb_a: float = 2.0, ff_gain: float = 0.0, amplitude_m: float = 0.1,
                    f0_hz: float = 1.0, gains: PDGains = PAPER_GAINS) -> float:
    """Drive current at the instant the stage stops at a reversal, A: :math:`F_c - 2FF - K_f A\\omega_0^2`.

    Just before the reversal the sliding stage decelerates at about the
    reference's :math:`a = A\\omega_0^2`, so :math:`K_f(-a) = i - F_c` with the
    PD supplying :math:`F_c - FF - K_f a`; at the reversal the feedforward
    flips from :math:`+FF` to :math:`-FF`.  (For the reversal at the positive
    peak; the one at the trough is its mirror image.)

    Parameters
    ----------
    coulomb_a : float
        Coulomb level F_c, A (>= 0).
    ff_gain : float
        Feedforward gain FF, A (>= 0).
    amplitude_m, f0_hz, gains
        As for :func:`stick_threshold_a`.

    Examples
    --------
    >>> round(stick_current_a(), 3)
    -0.089
    """
    _net_level(coulomb_a, ff_gain)
    a = _reversal_acceleration(amplitude_m, f0_hz)
    return float(coulomb_a) - 2.0 * float(ff_gain) - _gains(gains).K_f * a


def no_stick_ff_a(*, coulomb_a: float = 2.0, amplitude_m: float = 0.1, f0_hz: float = 1.0,
                  gains: PDGains = PAPER_GAINS) -> float:
    """Smallest feedforward gain, A, with which the stage no longer sticks: :math:`\\max(0, F_c - K_f A\\omega_0^2/2)`.

    Parameters
    ----------
    coulomb_a : float
        Coulomb level F_c, A (>= 0).
    amplitude_m, f0_hz, gains
        As for :func:`stick_threshold_a`.

    Examples
    --------
    >>> round(no_stick_ff_a(), 3)
    0.955
    """
    coulomb_a = _validate.nonnegative("coulomb_a", coulomb_a)
    return max(0.0, coulomb_a - stick_threshold_a(amplitude_m=amplitude_m, f0_hz=f0_hz, gains=gains))


def stick_time_s(*, coulomb_a: float = 2.0, amplitude_m: float = 0.1, f0_hz: float = 1.0,
                 gains: PDGains = PAPER_GAINS, ff_gain: float = 0.0,
                 derivative: bool = True) -> float:
    """Predicted length of the stick phase at a reversal, s.

    The positive root of :math:`K_P a t^2/2 + K_D a t = \\Delta i` with
    :math:`a = A\\omega_0^2` and :math:`\\Delta i = 2(F_c - FF) - K_f a`; 0 when the
    stage does not stick (:math:`\\Delta i \\le 0`).

    Parameters
    ----------
    coulomb_a : float
        Coulomb level F_c, A (>= 0).
    amplitude_m, f0_hz, gains
        As for :func:`stick_threshold_a`.
    ff_gain : float
        Feedforward gain FF, A (>= 0; default 0, PD only).
    derivative : bool
        Include the D term (default).  ``False`` gives the P-only estimate
        :math:`\\sqrt{2\\Delta i/(K_P a)}`, which the book shows to be far off.

    Examples
    --------
    >>> round(1e3 * stick_time_s(), 2), round(1e3 * stick_time_s(derivative=False), 2)
    (5.51, 14.35)
    """
    level = _net_level(coulomb_a, ff_gain)
    if not isinstance(derivative, bool):
        raise ValueError(f"derivative must be True or False, got {derivative!r}")
    g = _gains(gains)
    a = _reversal_acceleration(amplitude_m, f0_hz)
    delta_i = 2.0 * level - g.K_f * a
    if delta_i <= 0.0:
        return 0.0
    # K_P a/2 t^2 + K_D a t - delta_i = 0, positive root (stable form)
    qa, qb = 0.5 * g.K_P * a, (g.K_D * a if derivative else 0.0)
    return 2.0 * delta_i / (qb + math.sqrt(qb * qb + 4.0 * qa * delta_i))


def stick_ramp_current_a(t_s, *, coulomb_a: float = 2.0, ff_gain: float = 0.0,
                         amplitude_m: float = 0.1, f0_hz: float = 1.0,
                         gains: PDGains = PAPER_GAINS, derivative: bool = True) -> np.ndarray:
    """Drive current while the stage is stuck, A: :math:`i_0 - K_P a t^2/2 - K_D a t`.

    ``t_s`` is the time since the stage stopped (at the positive peak), and
    :math:`i_0` is :func:`stick_current_a`.  The stage breaks away when the
    value reaches :math:`-F_c`, at :func:`stick_time_s`.

    Parameters
    ----------
    t_s : float or array_like
        Time since the stop, s (>= 0).
    coulomb_a, ff_gain, amplitude_m, f0_hz, gains
        As for :func:`stick_current_a`.
    derivative : bool
        Include the D term's contribution :math:`K_D a t` (default).

    Returns
    -------
    numpy.ndarray
        Current, A, the shape of ``t_s``.

    Examples
    --------
    >>> t = stick_time_s()
    >>> round(float(stick_ramp_current_a(t)), 9)
    -2.0
    """
    t = np.asarray(t_s, dtype=float)
    if not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError("t_s must be finite and >= 0")
    g = _gains(gains)
    a = _reversal_acceleration(amplitude_m, f0_hz)
    i0 = stick_current_a(coulomb_a=coulomb_a, ff_gain=ff_gain, amplitude_m=amplitude_m,
                         f0_hz=f0_hz, gains=g)
    return i0 - 0.5 * g.K_P * a * t**2 - (g.K_D * a * t if derivative else 0.0)

@dataclass(frozen=True)
class StickPhases:
    """The stick phases found in a simulated record (see :func:`measured_sticks`).

    A stick is a run of sample intervals over which the true position does
    not change.  The stage stops somewhere inside the interval before the
    run and breaks away at the sample instant that ends it, so a run of n
    intervals is a stick of between n and n + 1 sample periods; sticks
    shorter than one sample period leave no trace.

    Attributes
    ----------
    start : numpy.ndarray
        Index of the first stuck interval of each stick (int).
    n_samples : numpy.ndarray
        Number of stuck intervals of each stick (int).
    fs_hz : float
        Sample rate of the record, Hz.
    current_at_stop_a : numpy.ndarray
        Current held over the interval in which the stage stopped, A.
    last_stuck_current_a : numpy.ndarray
        Current held over the last stuck interval, A (still within ±F_s).
    breakaway_current_a : numpy.ndarray
        First current after the stick, A (beyond ±F_s: the stage slides).
    """

    start: np.ndarray
    n_samples: np.ndarray
    fs_hz: float
    current_at_stop_a: np.ndarray
    last_stuck_current_a: np.ndarray
    breakaway_current_a: np.ndarray

    @property
    def duration_s(self) -> np.ndarray:
        """Stick durations n / f_s, s (each exact to one sample period)."""
        return self.n_samples / self.fs_hz

    @property
    def count(self) -> int:
        """Number of sticks found."""
        return int(self.start.size)

    @property
    def longest_s(self) -> float:
        """Longest stick, s (0 if none)."""
        return float(self.duration_s.max()) if self.count else 0.0

    def table(self, n: int | None = None) -> list[dict]:
        """The first ``n`` sticks (all if ``None``) as table rows, times in s and currents in A.

        Parameters
        ----------
        n : int or None
            Number of rows.
        """
        stop = self.count if n is None else min(_validate.whole_number("n", n), self.count)
        return [{"stick": j + 1, "starts at t (s)": float(self.start[j] / self.fs_hz),
                 "stuck samples": int(self.n_samples[j]),
                 "i at stop (A)": float(self.current_at_stop_a[j]),
                 "last stuck i (A)": float(self.last_stuck_current_a[j]),
                 "breakaway i (A)": float(self.breakaway_current_a[j])} for j in range(stop)]


def measured_sticks(result, *, skip_periods: int = 1) -> StickPhases:
    """Find the stick phases of a simulated run from its true position.

    Parameters
    ----------
    result : SimulationResult
        A run of :func:`shaketable_lab.simulation.simulate` (or one row of a
        batch) that holds ``x`` and ``i``.
    skip_periods : int
        Periods skipped at the start (the transient; default 1).  A stick
        cut by the start or the end of the analysed record is dropped.

    Returns
    -------
    StickPhases

    Examples
    --------
    >>> from shaketable_lab import simulate
    >>> sticks = measured_sticks(simulate(periods=3))
    >>> sticks.count, int(sticks.n_samples[0])
    (4, 55)
    """
    skip_periods = _validate.whole_number("skip_periods", skip_periods)
    if result.x is None or result.i is None:
        raise ValueError("the run must hold x and i (store them in simulate_batch)")
    x, cur = np.asarray(result.x), np.asarray(result.i)
    first = skip_periods * result.samples_per_period()
    still = np.diff(x) == 0.0
    if first >= still.size:
        raise ValueError(f"skip_periods = {skip_periods} leaves no samples to search")
    edges = np.diff(np.r_[0, still[first:].astype(np.int8), 0])
    begin = np.flatnonzero(edges == 1) + first
    end = np.flatnonzero(edges == -1) + first  # first interval after the run
    keep = (begin >= 1) & (end < still.size)  # stopped and broke away inside the record
    if first > 0 and still[first - 1]:
        keep &= begin != first  # this stick began before the analysed record
    begin, end = begin[keep], end[keep]
    return StickPhases(begin.astype(int), (end - begin).astype(int), float(result.fs_hz),
                       cur[begin - 1], cur[end - 1], cur[end])
