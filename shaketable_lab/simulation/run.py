"""The sampled-data closed loop: PD (+ feedforward) on a shake table with friction.

Equation of motion, in current-equivalent units at the plant input,

.. math:: K_f \\ddot x = i - F(\\dot x), \\qquad
          i = \\underbrace{K_P e + K_D \\dot e}_{\\text{PD}}
            + \\underbrace{FF\\,\\mathrm{sgn}(\\dot r)}_{\\text{friction FF}}
            \\; [+ K_f \\ddot r], \\qquad e = r - y,

where :math:`y = x + n` is the measured position (sensor noise :math:`n`)
and :math:`i` is computed at every controller sample and held until the
next (zero-order hold).  Between samples the plant is integrated exactly:
the instants where the velocity reaches zero, and whether the stage then
sticks (:math:`|i| \\le F_s`) or reverses, are solved for inside the sample
rather than rounded to the grid (see ``shaketable_lab.simulation._kernel``).

:func:`simulate` runs one configuration; :func:`simulate_batch` runs many
feedforward gains and friction levels on one reference and one noise
realisation, as the tuning and the sliders need.

A real table (all off by default: the paper's ideal model).  Each effect is
one keyword argument, and ``table=`` switches on a preset's
(:mod:`shaketable_lab.model.tables`):

* ``encoder_resolution_m=q`` — the controller sees the position rounded to
  the nearest multiple of :math:`q`, :math:`y = q\\,\\mathrm{round}((x+n)/q)`:
  the sensor noise is added *before* the rounding;
* ``current_limit_a`` — the commanded current is clipped to
  :math:`\\pm i_{max}` before the plant; the result reports the fraction of
  samples clipped;
* ``delay_samples=N`` — the current computed at sample :math:`k` reaches
  the plant at sample :math:`k+N` (zero before); the loop's stability is
  checked with the delay (:func:`delayed_loop_poles`);
* ``limits`` — a reference whose position, velocity or acceleration peak
  exceeds :class:`~shaketable_lab.model.tables.TableLimits` is refused before the
  run; the limits' current, if any, is the current limit.

LuGre friction (:class:`~shaketable_lab.friction.LuGre`) is integrated with
``lugre_substeps`` sub-steps per sample, by default the smallest number that
keeps :math:`h\\,\\max(\\sqrt{\\sigma_0/K_f},\\,(2\\sigma_1+\\sigma_2)/K_f)`
at or below :data:`LUGRE_STEP_FRACTION` (one sub-step at 10 kHz with the
default parameters).  A stiff or strongly damped LuGre model needs many: a run
whose sub-steps (:func:`run_work_substeps`) exceed the work budget
(10^9 sub-steps, or the environment variable ``SHAKETABLE_LAB_MAX_SUBSTEPS``) is refused before it
starts, as one beyond the memory budget is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from numbers import Real
from typing import Sequence

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.control_design import (PAPER_GAINS, PDGains,
                                                 derivative_filter_coefficient, design_pd,
                                                 is_sampled_loop_stable, minimum_stable_sample_rate)
# the characteristic polynomial with delay_samples
from shaketable_lab.model.control_design import _characteristic as _delayed_characteristic
from shaketable_lab.friction import Coulomb, Friction, LuGre
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters
from shaketable_lab.simulation.signals import SampledReference, SineReference, uniform_noise
from shaketable_lab.model.tables import TableLimits, TablePreset, get_table

FF_SIGN_SOURCES = ("reference", "measured")
"""Where the friction feedforward's sign can come from (see :class:`LoopSettings`)."""

LUGRE_STEP_FRACTION = 0.2
"""Largest LuGre sub-step h times the fastest non-stiff rate of the stage (see the module notes)."""

MAX_AMPLITUDE_M = 1e3
"""Largest reference amplitude, m: beyond it squares of errors and accelerations leave float64's
comfortable range long before a physical table would (a shake table's stroke is < 1 m)."""

MAX_CURRENT_A = 1e9
"""Largest feedforward gain and friction level, A (the paper's are a few A)."""

MAX_NOISE_M = 1e3
"""Largest sensor-noise amplitude, m."""


def run_memory_bytes(n_samples: float, rows: int = 1, stored: int = 3) -> float:
    """Estimated memory of a run, bytes: what :func:`simulate` and :func:`simulate_batch` allocate.

    Eight bytes per sample for the time, the reference and its two
    derivatives, the noise and the kernel's working copies (9 arrays of
    ``n_samples``), and for each stored signal of each row
    (``rows · stored`` arrays).  Used to refuse a run beyond the memory
    budget (half of the memory available, or the environment variable
    ``SHAKETABLE_LAB_MAX_MEMORY``) before anything is allocated.

    Parameters
    ----------
    n_samples : float
        Controller samples of the run.
    rows : int
        Rows of a batch (1 for :func:`simulate`).
    stored : int
        Signals kept per row (x, y, i and the friction force: 4 for :func:`simulate`).

    Examples
    --------
    >>> run_memory_bytes(100_000, rows=1, stored=4) / 1e6   # MB for one 10-period run
    10.4
    """
    return 8.0 * float(n_samples) * (9 + rows * stored)

__all__ = ["FF_SIGN_SOURCES", "LUGRE_STEP_FRACTION", "MAX_AMPLITUDE_M", "MAX_CURRENT_A",
           "MAX_NOISE_M", "run_memory_bytes", "run_work_substeps", "LoopSettings",
           "SimulationResult",
           "BatchResult", "TrackingMetrics", "simulate", "simulate_batch", "tracking_metrics",
           "delayed_loop_poles", "largest_stable_delay", "lugre_substeps_per_sample"]


@dataclass(frozen=True)
class LoopSettings:
    """Everything that defines a run except the feedforward gain and friction.

    Attributes
    ----------
    plant : PlantParameters
    gains : PDGains
    reference : SineReference or SampledReference
    fs_hz : float
        Controller sample rate, Hz.
    n_samples : int
        Number of controller samples simulated.
    noise_m : float
        Sensor-noise amplitude a, m (uniform on (-a, a)).
    seed : int or None
        Seed of the noise generator (``None`` when a Generator was passed).
    derivative_cutoff_hz : float or None
        Cutoff of the first-order derivative filter (``None``: unfiltered).
    acceleration_ff : bool
        Whether the reference-acceleration feedforward K_f·r̈ is on.
    ff_sign : str
        Where the friction feedforward takes its sign from: ``"reference"``
        (sgn of dr/dt, the paper's scheme) or ``"measured"`` (sgn of the
        backward difference of the measured position y).
    encoder_resolution_m : float or None
        Position quantum of the measurement, m (``None``: not quantised).
    current_limit_a : float or None
        Current limit, A (``None``: unlimited).
    delay_samples : int
        Computation delay, controller samples.
    limits : TableLimits or None
        Limits the reference was checked against.
    table : str or None
        Name of the table preset used (``None``: the paper's ideal table).
    """

    plant: PlantParameters
    gains: PDGains
    reference: SineReference | SampledReference
    fs_hz: float
    n_samples: int
    noise_m: float
    seed: int | None
    derivative_cutoff_hz: float | None
    acceleration_ff: bool
    ff_sign: str = "reference"
    encoder_resolution_m: float | None = None
    current_limit_a: float | None = None
    delay_samples: int = 0
    limits: TableLimits | None = None
    table: str | None = None

    @property
    def f0_hz(self) -> float | None:
        """Fundamental frequency of the reference, Hz (``None`` if not periodic)."""
        return self.reference.f0_hz

    @property
    def amplitude_m(self) -> float:
        """Reference amplitude in m (for a sampled reference, its peak magnitude)."""
        if isinstance(self.reference, SineReference):
            return self.reference.amplitude_m
        return float(np.max(np.abs(self.reference.position_m)))

    def as_dict(self) -> dict:
        """The parameters as plain numbers, for JSON summaries."""
        return {
            "K_f": self.plant.K_f, "K_P": self.gains.K_P, "K_D": self.gains.K_D,
            "zeta": self.gains.zeta, "f_n_hz": self.gains.f_n_hz,
            "lead_screw_2pi": self.plant.lead_screw_2pi,
            "amplitude_m": self.amplitude_m, "f0_hz": self.f0_hz, "fs_hz": self.fs_hz,
            "n_samples": self.n_samples, "duration_s": self.n_samples / self.fs_hz,
            "noise_m": self.noise_m, "seed": self.seed,
            "derivative_cutoff_hz": self.derivative_cutoff_hz,
            "acceleration_ff": self.acceleration_ff, "ff_sign": self.ff_sign,
            "table": self.table, "encoder_resolution_m": self.encoder_resolution_m,
            "current_limit_a": self.current_limit_a, "delay_samples": self.delay_samples,
            "limits": None if self.limits is None else self.limits.as_dict(),
        }


@dataclass(frozen=True)
class TrackingMetrics:
    """Tracking error of the true position over the analysed periods.

    Attributes
    ----------
    rms_error_m : float
        RMS of r − x, m.
    max_error_m : float
        Peak magnitude of r − x, m.
    rms_error_percent : float
        RMS error as a percentage of the reference amplitude.
    max_error_percent : float
        Peak error as a percentage of the reference amplitude.
    rms_current_a : float
        RMS of the current command i, A.
    peak_current_a : float
        Peak magnitude of i, A.
    """

    rms_error_m: float
    max_error_m: float
    rms_error_percent: float
    max_error_percent: float
    rms_current_a: float
    peak_current_a: float


def tracking_metrics(r, x, i, amplitude_m: float, start: int = 0) -> TrackingMetrics:
    """Tracking metrics of samples ``start:`` (see :class:`TrackingMetrics`).

    Parameters
    ----------
    r, x : array_like
        Reference and true position, m.
    i : array_like
        Current, A.
    amplitude_m : float
        Reference amplitude for the percentages, m.
    start : int
        First sample evaluated.
    """
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    err = np.asarray(r)[start:] - np.asarray(x)[start:]
    cur = np.asarray(i)[start:]
    rms = float(np.sqrt(np.mean(err**2)))
    peak = float(np.max(np.abs(err)))
    return TrackingMetrics(rms, peak, 100.0 * rms / amplitude_m, 100.0 * peak / amplitude_m,
                           float(np.sqrt(np.mean(cur**2))), float(np.max(np.abs(cur))))


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """One closed-loop run.

    Attributes
    ----------
    t : numpy.ndarray
        Sample instants, s.
    r : numpy.ndarray
        Reference position, m.
    x : numpy.ndarray or None
        True stage position at the sample instants, m.
    y : numpy.ndarray or None
        Measured position x + noise, m.
    i : numpy.ndarray or None
        Current applied to the plant (PD + FF, after the delay and the
        current limit, if any), A, held over each sample.  Each of ``x``,
        ``y``, ``i`` is ``None`` only for a batch member whose signal the
        batch did not store.
    friction_force : numpy.ndarray or None
        Friction at the sample instants, A (static friction while stuck; for
        LuGre :math:`\\sigma_0 z + \\sigma_1 \\dot z + \\sigma_2 v`);
        ``None`` for the members of a batch.
    ff_gain : float
        Feedforward gain FF, A.
    friction : Friction
    settings : LoopSettings
    current_clipped_fraction : float
        Fraction of the samples (0…1) at which the current limit clipped the
        command (0 without a limit).
    """

    t: np.ndarray
    r: np.ndarray
    x: np.ndarray | None
    y: np.ndarray | None
    i: np.ndarray | None
    friction_force: np.ndarray | None
    ff_gain: float
    friction: Friction
    settings: LoopSettings = field(repr=False)
    current_clipped_fraction: float = 0.0

    @property
    def hit_current_limit(self) -> bool:
        """``True`` when the current limit clipped the command at least once."""
        return self.current_clipped_fraction > 0.0

    @property
    def fs_hz(self) -> float:
        """Controller sample rate, Hz."""
        return self.settings.fs_hz

    @property
    def f0_hz(self) -> float | None:
        """Reference frequency, Hz."""
        return self.settings.f0_hz

    def samples_per_period(self) -> int:
        """Whole number of samples in one reference period."""
        if self.f0_hz is None:
            raise ValueError("the reference has no f0_hz, so it has no periods")
        return int(round(self.fs_hz / self.f0_hz))

    def metrics(self, skip_periods: int = 1) -> TrackingMetrics:
        """Tracking metrics over the periods after the first ``skip_periods``.

        Raises
        ------
        ValueError
            If nothing is left after skipping.
        """
        skip_periods = _validate.whole_number("skip_periods", skip_periods)
        start = skip_periods * self.samples_per_period() if self.f0_hz else 0
        if start >= self.t.size:
            raise ValueError(f"skip_periods = {skip_periods} leaves no samples to evaluate")
        return tracking_metrics(self.r, self.x, self.i, self.settings.amplitude_m, start)

    def summary(self, skip_periods: int = 1) -> dict:
        """Parameters and metrics as a JSON-ready dict (keys of the command line's ``--json``).

        The metrics skip ``skip_periods`` periods, or none for a one-period run.
        """
        if self.f0_hz and self.t.size <= skip_periods * self.samples_per_period():
            skip_periods = 0
        m = self.metrics(skip_periods)
        out = self.settings.as_dict()
        out.update({
            "ff_gain": self.ff_gain, "friction": self.friction.describe(),
            "coulomb_a": self.friction.coulomb_a,
            "rms_error": m.rms_error_m, "max_error": m.max_error_m,
            "rms_error_percent": m.rms_error_percent, "max_error_percent": m.max_error_percent,
            "rms_current": m.rms_current_a, "peak_current": m.peak_current_a,
            "skip_periods": skip_periods,
            "current_clipped_fraction": self.current_clipped_fraction,
        })
        return out


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Many runs on one reference and one noise realisation.

    Attributes
    ----------
    t, r : numpy.ndarray
        Shared time (s) and reference (m), shape (n,).
    x, y, i : numpy.ndarray or None
        True position (m), measured position (m) and current (A), shape (B, n);
        ``None`` for a signal that was not stored.
    ff_gains : numpy.ndarray
        Feedforward gain of each row, A, shape (B,).
    frictions : tuple of Friction
        Friction model of each row.
    settings : LoopSettings
    current_clipped_fraction : numpy.ndarray or None
        Fraction of the samples clipped by the current limit, per row, shape (B,).
    """

    t: np.ndarray
    r: np.ndarray
    x: np.ndarray | None
    y: np.ndarray | None
    i: np.ndarray | None
    ff_gains: np.ndarray
    frictions: tuple[Friction, ...]
    settings: LoopSettings = field(repr=False)
    current_clipped_fraction: np.ndarray | None = None

    def __len__(self) -> int:
        return self.ff_gains.size

    def __getitem__(self, j: int) -> SimulationResult:
        def row(a):
            return None if a is None else a[j]

        clipped = 0.0 if self.current_clipped_fraction is None else self.current_clipped_fraction[j]
        return SimulationResult(self.t, self.r, row(self.x), row(self.y), row(self.i), None,
                                float(self.ff_gains[j]), self.frictions[j], self.settings,
                                float(clipped))


@lru_cache(maxsize=256)
def _delayed_poles(K_f, K_P, K_D, fs_hz, alpha, delay_samples) -> tuple:
    return tuple(np.roots(_delayed_characteristic(K_f, K_P, K_D, fs_hz, alpha, delay_samples)))


def delayed_loop_poles(gains: PDGains | None = None, fs_hz: float = 10_000.0,
                       derivative_cutoff_hz: float | None = None,
                       delay_samples: int = 0) -> np.ndarray:
    """Closed-loop poles (z-plane) of the sampled PD loop with a computation delay.

    The current computed at sample k reaches the plant at sample k + N, so
    the loop gain gains a factor :math:`z^{-N}` and the characteristic
    polynomial becomes :math:`D_c(z)(z-1)^2 z^N + \\tfrac{T^2}{2K_f}(z+1)N_c(z)`
    (for N = 0 that of
    :func:`~shaketable_lab.model.control_design.sampled_characteristic_polynomial`,
    which does not model a delay).

    Parameters
    ----------
    gains : PDGains or None
        PD gains (default: the paper's).
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).
    delay_samples : int
        N >= 0.

    Returns
    -------
    numpy.ndarray
        The N + 3 complex poles; the loop is stable when all have modulus < 1.

    Examples
    --------
    >>> bool(np.max(np.abs(delayed_loop_poles(delay_samples=10))) < 1)
    True
    """
    gains = _check_gains(gains)
    fs_hz = _validate.positive("fs_hz", fs_hz)
    alpha = derivative_filter_coefficient(fs_hz, derivative_cutoff_hz)
    n = _validate.whole_number("delay_samples", delay_samples)
    return np.array(_delayed_poles(gains.K_f, gains.K_P, gains.K_D, fs_hz, alpha, n))


def _stable_with_delay(gains, fs_hz, derivative_cutoff_hz, n) -> bool:
    return bool(np.max(np.abs(delayed_loop_poles(gains, fs_hz, derivative_cutoff_hz, n))) < 1.0)


def largest_stable_delay(gains: PDGains | None = None, fs_hz: float = 10_000.0,
                         derivative_cutoff_hz: float | None = None) -> int:
    """The largest computation delay, in samples, at which the sampled PD loop is still stable.

    Found by doubling and bisection on :func:`delayed_loop_poles`, which
    assumes that the loop, once destabilised by a delay, stays unstable for
    longer ones (true for the PD loop on :math:`1/(K_f s^2)`: its loop gain
    falls monotonically, so it has one crossover and one delay margin).

    Parameters
    ----------
    gains : PDGains or None
        PD gains (default: the paper's).
    fs_hz : float
        Sample rate, Hz.
    derivative_cutoff_hz : float or None
        Cutoff of the derivative filter (``None``: no filter).

    Returns
    -------
    int
        The largest stable N, or -1 when the loop is unstable without delay.

    Examples
    --------
    >>> 60 < largest_stable_delay() < 90   # about 7 ms at 10 kHz with the paper's gains
    True
    """
    gains = _check_gains(gains)
    if not _stable_with_delay(gains, fs_hz, derivative_cutoff_hz, 0):
        return -1
    lo, hi = 0, 1
    while _stable_with_delay(gains, fs_hz, derivative_cutoff_hz, hi):
        lo, hi = hi, 2 * hi
        if hi > 1 << 16:
            raise ValueError("the loop stays stable for delays beyond 65536 samples")
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if _stable_with_delay(gains, fs_hz, derivative_cutoff_hz, mid):
            lo = mid
        else:
            hi = mid
    return lo


def lugre_substeps_per_sample(friction: LuGre, K_f: float, fs_hz: float) -> int:
    """Sub-steps per controller sample for LuGre friction.

    The smallest n with :math:`h = 1/(n f_s)` and
    :math:`h \\max(\\sqrt{\\sigma_0/K_f},\\,(2\\sigma_1+\\sigma_2)/K_f) \\le`
    :data:`LUGRE_STEP_FRACTION`: the presliding spring's angular frequency
    and the fastest damping rate the bristles can put on the stage (the
    stiff bristle relaxation itself is integrated exactly).

    Parameters
    ----------
    friction : LuGre
    K_f : float
        Open-loop gain (the stage's mass in current units), A·s²/m.
    fs_hz : float
        Controller sample rate, Hz.

    Returns
    -------
    int

    Examples
    --------
    >>> from shaketable_lab.friction import LuGre
    >>> [lugre_substeps_per_sample(LuGre(), 0.5291667, fs) for fs in (10_000.0, 1000.0)]
    [1, 6]
    """
    if not isinstance(friction, LuGre):
        raise TypeError(f"friction must be a LuGre, got {type(friction).__name__}")
    K_f = _validate.positive("K_f", K_f)
    fs_hz = _validate.positive("fs_hz", fs_hz)
    return max(1, math.ceil(_lugre_substeps_float(friction, K_f, fs_hz) - 1e-9))


def _lugre_rates(friction: LuGre, K_f: float) -> tuple[float, float]:
    """The presliding spring's angular frequency and the bristles' fastest damping rate, 1/s."""
    return (math.sqrt(friction.bristle_stiffness_a_per_m / K_f),
            (2.0 * friction.bristle_damping_a_s_per_m + friction.viscous_a_s_per_m) / K_f)


def _lugre_substeps_float(friction: LuGre, K_f: float, fs_hz: float) -> float:
    """:func:`lugre_substeps_per_sample` before rounding up, as a float (never a huge int)."""
    return max(_lugre_rates(friction, K_f)) / (fs_hz * LUGRE_STEP_FRACTION)


def run_work_substeps(n_samples: float, substeps_per_row) -> float:
    """Estimated work of a run: integrator sub-steps, summed over the rows.

    Each sample of a row costs its sub-steps per sample (LuGre's
    :func:`lugre_substeps_per_sample` or ``lugre_substeps``, Stribeck's
    ``stribeck_substeps``; 1 for the exact laws).  Used to refuse a run beyond
    the work budget (10^9 sub-steps, or the environment variable ``SHAKETABLE_LAB_MAX_SUBSTEPS``)
    before it starts.

    Parameters
    ----------
    n_samples : float
        Controller samples of the run.
    substeps_per_row : sequence of float
        Sub-steps per sample of each row.

    Examples
    --------
    >>> run_work_substeps(100_000, [1, 20])
    2100000.0
    """
    return float(n_samples) * float(sum(float(k) for k in substeps_per_row))


def _substeps_per_row(frictions, K_f: float, fs_hz: float, stribeck_substeps: int,
                      lugre_substeps: int | None) -> list[float]:
    """Sub-steps per sample of each row (floats: a stiff LuGre's may be astronomically many)."""
    out = []
    for f in frictions:
        if isinstance(f, LuGre):
            out.append(float(lugre_substeps) if lugre_substeps is not None else
                       max(1.0, math.ceil(_lugre_substeps_float(f, K_f, fs_hz) - 1e-9)))
        elif f.has_stribeck:
            out.append(float(stribeck_substeps))
        else:
            out.append(1.0)
    return out


def _check_work(settings: LoopSettings, frictions, stribeck_substeps: int,
                lugre_substeps: int | None) -> None:
    """Refuse, before it starts, a run whose sub-steps exceed the work budget, naming the cause."""
    K_f, fs_hz, n = settings.plant.K_f, settings.fs_hz, settings.n_samples
    per_row = _substeps_per_row(frictions, K_f, fs_hz, stribeck_substeps, lugre_substeps)
    work = run_work_substeps(n, per_row)
    if work <= _validate.work_budget_substeps():
        return
    j = max(range(len(per_row)), key=per_row.__getitem__)
    f, steps = frictions[j], per_row[j]
    size = f"{_validate.show(n)} samples × {len(per_row)} row(s)"
    if isinstance(f, LuGre) and lugre_substeps is None:
        spring, damping = _lugre_rates(f, K_f)
        names = ["bristle_stiffness_a_per_m", "bristle_damping_a_s_per_m", "viscous_a_s_per_m"]
        if spring < damping:  # the damping sets the step: blame its larger part first
            names = ([names[1], names[2]] if 2.0 * f.bristle_damping_a_s_per_m
                     >= f.viscous_a_s_per_m else [names[2], names[1]]) + [names[0]]
        values = {"bristle_stiffness_a_per_m": f.bristle_stiffness_a_per_m,
                  "bristle_damping_a_s_per_m": f.bristle_damping_a_s_per_m,
                  "viscous_a_s_per_m": f.viscous_a_s_per_m}
        what = (f"LuGre friction with {{0}} = {_validate.show(values[names[0]])}, "
                f"{{1}} = {_validate.show(values[names[1]])} and "
                f"{{2}} = {_validate.show(values[names[2]])} needs {steps:.3g} sub-steps per "
                f"sample at {{3}} = {fs_hz:g} Hz; {size}")
        _validate.check_work(work, what, *names, "fs_hz")
    name = "lugre_substeps" if isinstance(f, LuGre) else "stribeck_substeps"
    _validate.check_work(work, f"{{0}} = {_validate.show(steps)} sub-steps per sample over "
                         f"{size}", name)


def _check_gains(gains) -> PDGains:
    if gains is None:
        return PAPER_GAINS
    if not isinstance(gains, PDGains):
        raise TypeError(f"gains must be a PDGains (see design_pd), got {type(gains).__name__}")
    return gains


def _reference_peaks(reference, n: int, fs_hz: float) -> tuple[float, float, float]:
    """Peak |r|, |dr/dt|, |d²r/dt²| of the reference (exact for a sine, sampled otherwise)."""
    if isinstance(reference, SineReference):
        w = 2.0 * math.pi * reference.f0_hz
        return reference.amplitude_m, reference.amplitude_m * w, reference.amplitude_m * w * w
    _, r, rdot, rddot = reference.sample(n, fs_hz)
    return (float(np.max(np.abs(r))), float(np.max(np.abs(rdot))), float(np.max(np.abs(rddot))))


def _unstable_loop_error(gains, fs_hz, derivative_cutoff_hz) -> ValueError:
    """Why the sampled loop is unstable at ``fs_hz``: too low a rate, too high, or the filter."""
    from shaketable_lab.model.control_design import minimum_stable_derivative_cutoff

    gain_text = f"with K_P = {gains.K_P:.4g}, K_D = {gains.K_D:.4g}"
    if derivative_cutoff_hz is not None and is_sampled_loop_stable(gains, fs_hz, None):
        low = minimum_stable_derivative_cutoff(gains, fs_hz)
        hint = (f"it must exceed {low:.4g} Hz at this sample rate" if low is not None else
                "no cutoff below fs/2 keeps it stable at this sample rate")
        return _validate.ParameterError(
            f"{{0}} = {derivative_cutoff_hz:g} Hz filters the D term so much that the sampled PD "
            f"loop ({gain_text}) is unstable at fs = {fs_hz:g} Hz: {hint}",
            "derivative_cutoff_hz")
    try:
        limit = minimum_stable_sample_rate(gains, derivative_cutoff_hz)
    except ValueError as exc:
        return exc
    if fs_hz > limit:  # stable in exact arithmetic; float64 rounds the poles onto z = 1
        return _validate.ParameterError(
            f"{{0}} = {fs_hz:g} Hz is too high for this model in float64: the sample period "
            f"{1 / fs_hz:.3g} s rounds the sampled loop's poles onto the unit circle (the "
            f"loop is stable above {limit:.1f} Hz); lower it", "fs_hz")
    return _validate.ParameterError(
        f"{{0}} = {fs_hz:g} Hz is too low for the sampled PD loop to be stable {gain_text}: "
        f"it must exceed {limit:.1f} Hz", "fs_hz")


def _loop_settings(*, plant, gains, reference, amplitude_m, f0_hz, periods, duration_s, fs_hz,
                   noise_m, seed, derivative_cutoff_hz, acceleration_ff, ff_sign, table=None,
                   encoder_resolution_m=None, current_limit_a=None, delay_samples=0,
                   limits=None, rows: int = 1, stored: int = 4) -> tuple:
    """Validate the loop's options (the run's size included); returns ``(LoopSettings, rng)``."""
    preset = None if table is None else get_table(table)
    if plant is None:
        plant = PAPER_PLANT if preset is None else preset.plant
    if not isinstance(plant, PlantParameters):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a PlantParameters, got {type(plant).__name__}", "plant")
    if gains is None:
        gains = design_pd(plant=plant)
    elif not isinstance(gains, PDGains):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a PDGains (see design_pd), got {type(gains).__name__}", "gains")
    fs_hz = _validate.positive("fs_hz", fs_hz)
    noise_m = _validate.at_most("noise_m", _validate.nonnegative("noise_m", noise_m),
                                MAX_NOISE_M, "m")
    acceleration_ff = _validate.boolean("acceleration_ff", acceleration_ff)
    if not isinstance(ff_sign, str):
        raise _validate.ParameterTypeError(f"{{0}} must be a str, got {type(ff_sign).__name__}",
                                           "ff_sign")
    if ff_sign not in FF_SIGN_SOURCES:
        raise _validate.ParameterError(f"{{0}} must be one of "
                                       f"{', '.join(map(repr, FF_SIGN_SOURCES))}, got "
                                       f"{_validate.show(ff_sign)}", "ff_sign")
    if limits is None and preset is not None:
        limits = preset.limits
    if limits is not None and not isinstance(limits, TableLimits):
        raise TypeError(f"limits must be a TableLimits or None, got {type(limits).__name__}")
    if encoder_resolution_m is None and preset is not None:
        encoder_resolution_m = preset.encoder_resolution_m
    if encoder_resolution_m is not None:
        encoder_resolution_m = _validate.positive("encoder_resolution_m", encoder_resolution_m)
    if current_limit_a is None and limits is not None:
        current_limit_a = limits.current_a
    if current_limit_a is not None:
        current_limit_a = _validate.positive("current_limit_a", current_limit_a)
    delay_samples = _validate.whole_number("delay_samples", delay_samples)
    if reference is None:
        reference = SineReference(amplitude_m=amplitude_m, f0_hz=f0_hz)
    elif not isinstance(reference, (SineReference, SampledReference)):
        raise _validate.ParameterTypeError(
            "{0} must be a SineReference, a SampledReference or None, "
            f"got {type(reference).__name__}", "reference")
    if isinstance(reference, SampledReference) and reference.fs_hz != fs_hz:
        raise _validate.ParameterError(f"{{0}} = {fs_hz:g} Hz must equal the sampled "
                                       f"reference's rate {reference.fs_hz:g} Hz", "fs_hz")
    if isinstance(reference, SineReference):
        _validate.at_most("amplitude_m", float(reference.amplitude_m), MAX_AMPLITUDE_M, "m")
    f0 = reference.f0_hz
    if duration_s is not None:
        duration_s = _validate.positive("duration_s", duration_s)
        if f0 is not None and duration_s * f0 < 1.0 - 1e-12:
            raise _validate.ParameterError(f"{{0}} must cover at least one period "
                                           f"(>= {1 / f0:g} s), got {duration_s:g} s",
                                           "duration_s")
    elif not isinstance(reference, SampledReference):
        periods = _validate.whole_number("periods", periods, minimum=1)
    if f0 is not None:  # whole_multiple also asks for 3 samples per period or more
        n_periods = duration_s * f0 if duration_s is not None else (
            periods if not isinstance(reference, SampledReference) else
            reference.position_m.size * f0 / fs_hz)
        per_period = _validate.whole_multiple("fs_hz", fs_hz, f0, n_periods=n_periods)
    if duration_s is not None:
        n_float = duration_s * fs_hz
        what, names = f"{{0}} = {duration_s:g} s at {{1}} = {fs_hz:g} Hz", ("duration_s", "fs_hz")
    elif isinstance(reference, SampledReference):
        n_float = reference.position_m.size  # the whole sampled reference
        what, names = f"a sampled {{0}} of {n_float} samples", ("reference",)
    else:
        n_float = float(periods) * per_period
        what = (f"a run of {{0}} = {_validate.show(periods)} period(s) × {{1}}/{{2}} = "
                f"{_validate.show(per_period)} samples per period ({n_float:.3g} samples)")
        names = ("periods", "fs_hz", "f0_hz")
    _validate.check_memory(run_memory_bytes(n_float, rows, stored), what, *names)
    n = int(round(n_float))
    if n < 2:
        raise ValueError(f"the run must hold at least 2 samples, got {n}")
    if isinstance(reference, SampledReference) and n > reference.position_m.size:
        raise _validate.ParameterError(f"{{0}} asks for {n} samples but the reference has "
                                       f"{reference.position_m.size}", "duration_s")
    derivative_filter_coefficient(fs_hz, derivative_cutoff_hz)  # validates the cutoff
    if not is_sampled_loop_stable(gains, fs_hz, derivative_cutoff_hz):
        raise _unstable_loop_error(gains, fs_hz, derivative_cutoff_hz)
    if delay_samples > 0:
        largest = largest_stable_delay(gains, fs_hz, derivative_cutoff_hz)
        if delay_samples > largest:  # one delay margin: every longer delay is unstable too
            rho = ""
            if delay_samples <= 4 * largest + 64:  # the poles of a modest delay are cheap
                rho = float(np.max(np.abs(delayed_loop_poles(gains, fs_hz, derivative_cutoff_hz,
                                                             delay_samples))))
                rho = f" (largest pole modulus {rho:.6g})"
            raise _validate.ParameterError(
                f"{{0}} = {_validate.show(delay_samples)} "
                f"({1e3 * delay_samples / fs_hz:.4g} ms) makes the sampled PD loop "
                f"unstable{rho}; at fs = {fs_hz:g} Hz with K_P = {gains.K_P:.4g}, "
                f"K_D = {gains.K_D:.4g} the largest stable delay is {largest} samples",
                "delay_samples")
    if limits is not None:
        peaks = _reference_peaks(reference, n, fs_hz)
        limits.check_reference(position_peak_m=peaks[0], velocity_peak_m_s=peaks[1],
                               acceleration_peak_m_s2=peaks[2])
    if not isinstance(seed, np.random.Generator):
        seed = _validate.whole_number("seed", seed)
    return LoopSettings(plant, gains, reference, fs_hz, n, noise_m,
                        seed if not isinstance(seed, np.random.Generator) else None,
                        None if derivative_cutoff_hz is None else float(derivative_cutoff_hz),
                        acceleration_ff, ff_sign, encoder_resolution_m, current_limit_a,
                        delay_samples, limits, None if preset is None else preset.name), seed


def _check_friction(friction) -> Friction:
    if friction is None:
        return Coulomb(2.0)
    if not isinstance(friction, Friction):
        raise _validate.ParameterTypeError(
            "{0} must be a Friction model (Coulomb, Viscous, Stribeck, LuGre), "
            f"got {type(friction).__name__}", "friction")
    for name in ("coulomb_a", "static_a"):
        _validate.at_most(name, float(getattr(friction, name)), MAX_CURRENT_A, "A",
                          "the model's current range")
    return friction


def _check_store(store) -> tuple[str, ...]:
    if isinstance(store, str) or not isinstance(store, (tuple, list)):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a tuple or list naming 'x', 'y', 'i', got {type(store).__name__}",
            "store")
    store = tuple(store)
    if not store or not all(isinstance(v, str) for v in store) or set(store) - {"x", "y", "i"}:
        raise _validate.ParameterError("{0} must name one or more of 'x', 'y', 'i', got "
                                       f"{_validate.show(store)}", "store")
    return store


def _check_ff_gains(ff_gains) -> np.ndarray:
    if isinstance(ff_gains, (Real, np.floating, np.integer)) and not isinstance(ff_gains, bool):
        values = [ff_gains]
    elif isinstance(ff_gains, (list, tuple, np.ndarray)):
        values = list(np.ravel(np.asarray(ff_gains, dtype=object))) if isinstance(
            ff_gains, np.ndarray) else list(ff_gains)
        if isinstance(ff_gains, np.ndarray) and ff_gains.ndim > 1:
            raise _validate.ParameterError(f"{{0}} must be 1-D, got shape {ff_gains.shape}",
                                           "ff_gains")
    else:
        raise _validate.ParameterTypeError(
            f"{{0}} must be a number or a list, tuple or 1-D array of numbers, got "
            f"{type(ff_gains).__name__}", "ff_gains")
    if not values:
        raise _validate.ParameterError("{0} must not be empty", "ff_gains")
    gains = np.array([_validate.nonnegative("ff_gains", v) for v in values], dtype=float)
    _validate.at_most("ff_gains", float(gains.max()), MAX_CURRENT_A, "A",
                      "the model's current range")
    return gains


def _run(settings: LoopSettings, seed: int | np.random.Generator, ff_gains: np.ndarray,
         frictions: Sequence[Friction], store: tuple[str, ...], stribeck_substeps: int,
         lugre_substeps: int | None = None) -> tuple[np.ndarray, np.ndarray, dict]:
    from shaketable_lab.simulation import _kernel  # numba is imported here, not with the package

    n = settings.n_samples
    t, r, rdot, rddot = settings.reference.sample(n, settings.fs_hz)
    noise = uniform_noise(settings.noise_m, n, seed)
    params = np.array([f.kernel_parameters() for f in frictions], dtype=float)
    law, sigma0, sigma1, n_sub = [], [], [], []
    for f in frictions:
        if isinstance(f, LuGre):
            law.append(_kernel.LAW_LUGRE)
            sigma0.append(f.bristle_stiffness_a_per_m)
            sigma1.append(f.bristle_damping_a_s_per_m)
            n_sub.append(lugre_substeps if lugre_substeps is not None else
                         lugre_substeps_per_sample(f, settings.plant.K_f, settings.fs_hz))
        else:
            law.append(_kernel.LAW_STRIBECK if f.has_stribeck else _kernel.LAW_EXACT)
            sigma0.append(0.0)
            sigma1.append(0.0)
            n_sub.append(stribeck_substeps)
    g = settings.gains
    alpha = derivative_filter_coefficient(settings.fs_hz, settings.derivative_cutoff_hz)
    out = _kernel.run(r, rdot, rddot, noise, 1.0 / settings.fs_hz, settings.plant.K_f,
                      g.K_P, g.K_D, alpha, 1.0 if settings.acceleration_ff else 0.0,
                      settings.ff_sign == "measured", ff_gains, np.array(law), params[:, 0],
                      params[:, 1], params[:, 2], params[:, 3], np.array(sigma0),
                      np.array(sigma1), np.array(n_sub),
                      quantum=settings.encoder_resolution_m or 0.0,
                      current_limit=(math.inf if settings.current_limit_a is None
                                     else settings.current_limit_a),
                      delay=settings.delay_samples, store=store)
    out["clipped_fraction"] = out.pop("clipped") / n
    for name in store:
        if not np.all(np.isfinite(out[name])):
            raise ValueError("the simulation left the range of float64 numbers (the state "
                             "overflowed): the loop's parameters are beyond what the model "
                             "can represent")
    return t, r, out


def _check_lugre_substeps(value):
    if value is None:
        return None
    return _validate.whole_number("lugre_substeps", value, minimum=1)


def simulate(*, ff_gain: float = 0.0, friction: Friction | None = None,
             amplitude_m: float = 0.1, f0_hz: float = 1.0, periods: int = 10,
             duration_s: float | None = None, fs_hz: float = 10_000.0, noise_m: float = 0.0,
             seed: int | np.random.Generator = 0, derivative_cutoff_hz: float | None = None,
             acceleration_ff: bool = False, ff_sign: str = "reference",
             reference: SineReference | SampledReference | None = None,
             plant: PlantParameters | None = None,
             gains: PDGains | None = None, stribeck_substeps: int = 20,
             table: TablePreset | str | None = None, encoder_resolution_m: float | None = None,
             current_limit_a: float | None = None, delay_samples: int = 0,
             limits: TableLimits | None = None,
             lugre_substeps: int | None = None) -> SimulationResult:
    """Simulate the sampled-data PD loop with friction and feedforward.

    Parameters
    ----------
    ff_gain : float
        Friction feedforward gain FF >= 0, A: adds FF·sgn(dr/dt) to the current.
    friction : Friction or None
        Friction model (default :class:`~shaketable_lab.friction.Coulomb` with
        F_c = 2 A; :class:`~shaketable_lab.friction.LuGre` for dynamic friction).
    amplitude_m : float
        Amplitude A of the sine reference r = A sin(2π f0 t), m (default 0.1).
    f0_hz : float
        Reference frequency, Hz (default 1).
    periods : int
        Number of reference periods to simulate (>= 1; default 10).
    duration_s : float or None
        Length of the run, s, instead of ``periods`` (at least one period).
    fs_hz : float
        Controller sample rate, Hz (default 10 kHz): a whole multiple of f0,
        at least 2·f0, and high enough for the sampled loop to be stable
        (:func:`~shaketable_lab.model.control_design.minimum_stable_sample_rate`).
    noise_m : float
        Sensor noise amplitude a >= 0, m: uniform on (-a, a), one draw per
        sample, added to the true position before any encoder rounding.
    seed : int or numpy.random.Generator
        Seed of the noise; the same seed gives the same run.
    derivative_cutoff_hz : float or None
        Cutoff of a first-order filter on the derivative (``None``: off, as in the paper).
    acceleration_ff : bool
        Add the reference-acceleration feedforward K_f·d²r/dt².
    ff_sign : str
        Sign of the friction feedforward: ``"reference"`` (sgn of dr/dt, as
        in the paper) or ``"measured"`` (sgn of y_k − y_{k−1}, the backward
        difference of the measured, noisy position; 0 at the first sample).
    reference : SineReference, SampledReference or None
        A reference object instead of ``amplitude_m`` and ``f0_hz``; a
        sampled reference is run to its end unless ``duration_s`` is given.
    plant : PlantParameters or None
        Plant parameters (default: the table's, or the paper's).
    gains : PDGains or None
        PD gains (default: :func:`~shaketable_lab.model.control_design.design_pd` for ``plant``).
    stribeck_substeps : int
        RK4 sub-steps per sample for Stribeck friction (others are exact).
    table : TablePreset, str or None
        A real table (:mod:`shaketable_lab.model.tables`, e.g. ``"stii"``): its
        plant, encoder resolution, current limit and limits are used for
        every one of those options left at ``None``.  Default ``None``: the
        paper's ideal table.
    encoder_resolution_m : float or None
        Encoder resolution q > 0, m: the controller sees
        q·round((x + noise)/q).  ``None``: the table's, or no quantisation.
    current_limit_a : float or None
        Current limit > 0, A: the current is clipped to ±limit before the
        plant.  ``None``: the limits' ``current_a``, or unlimited.
    delay_samples : int
        Computation delay N >= 0: the current computed at sample k is
        applied from sample k + N (zero before).  A delay that makes the
        loop unstable (:func:`delayed_loop_poles`) is refused.
    limits : TableLimits or None
        Stroke, velocity and acceleration limits checked against the
        reference's peaks before the run.  ``None``: the table's, or none.
    lugre_substeps : int or None
        Sub-steps per sample for LuGre friction (``None``: chosen by
        :func:`lugre_substeps_per_sample`).

    Returns
    -------
    SimulationResult

    Raises
    ------
    ValueError
        For a non-finite or out-of-range parameter, a sample rate that is
        below 2·f0, not a whole multiple of f0 or too low for stability, a
        delay that makes the loop unstable, a reference beyond the limits,
        or a run shorter than one period.
    TypeError
        For ``limits`` or ``table`` of the wrong type.

    Examples
    --------
    >>> res = simulate(ff_gain=2.0, periods=3)
    >>> res.x.shape
    (30000,)
    >>> res.metrics().max_error_m < simulate(ff_gain=0.0, periods=3).metrics().max_error_m
    True
    >>> real = simulate(table="stii", amplitude_m=0.05, periods=2)
    >>> real.settings.encoder_resolution_m, real.settings.current_limit_a
    (1.55029296875e-06, 15.0)
    """
    ff_gain = _validate.at_most("ff_gain", _validate.nonnegative("ff_gain", ff_gain),
                                MAX_CURRENT_A, "A", "the model's current range")
    friction = _check_friction(friction)
    stribeck_substeps = _validate.whole_number("stribeck_substeps", stribeck_substeps, minimum=1)
    lugre_substeps = _check_lugre_substeps(lugre_substeps)
    settings, rng = _loop_settings(plant=plant, gains=gains, reference=reference,
                                   amplitude_m=amplitude_m, f0_hz=f0_hz, periods=periods,
                                   duration_s=duration_s, fs_hz=fs_hz, noise_m=noise_m, seed=seed,
                                   derivative_cutoff_hz=derivative_cutoff_hz,
                                   acceleration_ff=acceleration_ff, ff_sign=ff_sign, table=table,
                                   encoder_resolution_m=encoder_resolution_m,
                                   current_limit_a=current_limit_a, delay_samples=delay_samples,
                                   limits=limits, rows=1, stored=4)
    _check_work(settings, [friction], stribeck_substeps, lugre_substeps)
    t, r, out = _run(settings, rng, np.array([ff_gain]), [friction],
                     ("x", "y", "i", "friction"), stribeck_substeps, lugre_substeps)
    return SimulationResult(t, r, out["x"][0], out["y"][0], out["i"][0], out["friction"][0],
                            ff_gain, friction, settings, float(out["clipped_fraction"][0]))


def simulate_batch(ff_gains=(0.0,), friction=None, *, amplitude_m: float = 0.1,
                   f0_hz: float = 1.0, periods: int = 10, duration_s: float | None = None,
                   fs_hz: float = 10_000.0, noise_m: float = 0.0,
                   seed: int | np.random.Generator = 0,
                   derivative_cutoff_hz: float | None = None, acceleration_ff: bool = False,
                   ff_sign: str = "reference",
                   reference: SineReference | SampledReference | None = None,
                   plant: PlantParameters | None = None, gains: PDGains | None = None,
                   stribeck_substeps: int = 20, store=("x", "y", "i"),
                   table: TablePreset | str | None = None,
                   encoder_resolution_m: float | None = None, current_limit_a: float | None = None,
                   delay_samples: int = 0, limits: TableLimits | None = None,
                   lugre_substeps: int | None = None) -> BatchResult:
    """Run many feedforward gains and friction models on one reference and one noise draw.

    Every row sees the same reference and the same noise realisation (one
    ``seed``), so differences between rows come from FF and friction only.

    Parameters
    ----------
    ff_gains : float or array_like
        Feedforward gains >= 0, A.
    friction : Friction, sequence of Friction, or None
        One model for all rows, or one per row (default Coulomb, F_c = 2 A);
        the same keyword as :func:`simulate`.  If ``ff_gains`` is a scalar and
        ``friction`` a sequence, the gain is used for every friction.
    amplitude_m, f0_hz, periods, duration_s, fs_hz, noise_m, seed, derivative_cutoff_hz, \
acceleration_ff, ff_sign, reference, plant, gains, stribeck_substeps, table, \
encoder_resolution_m, current_limit_a, delay_samples, limits, lugre_substeps
        As for :func:`simulate`.
    store : sequence of str
        Which signals to keep, of ``"x"``, ``"y"``, ``"i"`` (the others are
        ``None`` in the result).  A 64-row, 10-period run keeps 51 MB per
        signal: the tuning keeps ``("y",)`` only.

    Returns
    -------
    BatchResult

    Raises
    ------
    ValueError
        As :func:`simulate`, and when the two sequences have different lengths.

    Examples
    --------
    >>> b = simulate_batch([0.0, 2.0], periods=2)
    >>> b.y.shape
    (2, 20000)
    """
    gains_arr = _check_ff_gains(ff_gains)
    store = _check_store(store)
    if friction is None or isinstance(friction, Friction):
        frictions = [_check_friction(friction)] * gains_arr.size
    elif not isinstance(friction, (list, tuple)):
        raise _validate.ParameterTypeError(
            "{0} must be a Friction model, a list or tuple of them, or None, got "
            f"{type(friction).__name__}", "friction")
    else:
        frictions = [_check_friction(f) for f in friction]
        if len(frictions) == 0:
            raise ValueError("friction must not be an empty sequence")
        if gains_arr.size == 1 and len(frictions) > 1:
            gains_arr = np.full(len(frictions), gains_arr[0])
        if len(frictions) != gains_arr.size:
            raise ValueError(f"friction has {len(frictions)} models but ff_gains has "
                             f"{gains_arr.size} values; give one of each per row")
    stribeck_substeps = _validate.whole_number("stribeck_substeps", stribeck_substeps, minimum=1)
    lugre_substeps = _check_lugre_substeps(lugre_substeps)
    settings, rng = _loop_settings(plant=plant, gains=gains, reference=reference,
                                   amplitude_m=amplitude_m, f0_hz=f0_hz, periods=periods,
                                   duration_s=duration_s, fs_hz=fs_hz, noise_m=noise_m, seed=seed,
                                   derivative_cutoff_hz=derivative_cutoff_hz,
                                   acceleration_ff=acceleration_ff, ff_sign=ff_sign, table=table,
                                   encoder_resolution_m=encoder_resolution_m,
                                   current_limit_a=current_limit_a, delay_samples=delay_samples,
                                   limits=limits, rows=gains_arr.size, stored=len(store))
    _check_work(settings, frictions, stribeck_substeps, lugre_substeps)
    t, r, out = _run(settings, rng, gains_arr, frictions, store, stribeck_substeps, lugre_substeps)
    return BatchResult(t, r, out.get("x"), out.get("y"), out.get("i"),
                       gains_arr, tuple(frictions), settings, out["clipped_fraction"])
