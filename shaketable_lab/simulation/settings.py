"""The checked settings of one run (:class:`LoopSettings`) and the limits they are checked against.

Every keyword of :func:`~shaketable_lab.simulation.simulate` is validated here by name, with
the range it may take, before the run starts: the plant, gains, reference, sample rate, noise,
friction, the real-table effects (encoder, delay, current limit, a table preset's limits), and
the loop's stability with its delay (:func:`~shaketable_lab.model.sampled_loop.largest_stable_delay`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Real

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import Coulomb, Friction
from shaketable_lab.model.control_design import (PAPER_GAINS, PDGains,
                                                 derivative_filter_coefficient, design_pd)
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters
from shaketable_lab.model.sampled_loop import (delayed_loop_poles, is_sampled_loop_stable,
                                               largest_stable_delay, minimum_stable_sample_rate)
from shaketable_lab.model.tables import TableLimits, get_table
from shaketable_lab.simulation.budgets import run_memory_bytes
from shaketable_lab.simulation.signals import SampledReference, SineReference

__all__ = ["FF_SIGN_SOURCES", "MIN_AMPLITUDE_M", "MAX_AMPLITUDE_M", "MAX_CURRENT_A", "MAX_NOISE_M", "LoopSettings"]


FF_SIGN_SOURCES = ("reference", "measured")
"""Where the friction feedforward's sign can come from (see :class:`LoopSettings`)."""


MIN_AMPLITUDE_M = 1e-100
"""Smallest reference amplitude, m: the squares of errors a fraction of it stay normal floats."""

MAX_AMPLITUDE_M = 1e3
"""Largest reference amplitude, m: beyond it squares of errors and accelerations leave float64's
comfortable range long before a physical table would (a shake table's stroke is < 1 m)."""


MAX_CURRENT_A = 1e9
"""Largest feedforward gain and friction level, A (the paper's are a few A)."""


MAX_NOISE_M = 1e3
"""Largest sensor-noise amplitude, m."""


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
    from shaketable_lab.model.sampled_loop import minimum_stable_derivative_cutoff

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
        if reference.amplitude_m < MIN_AMPLITUDE_M:
            raise _validate.ParameterError(
                f"{{0}} must be at least {MIN_AMPLITUDE_M:g} m, got "
                f"{_validate.show(reference.amplitude_m)}: below it the squares of the tracking "
                "error leave float64's normal range and the metrics would be 0 % RMS and 100 % "
                "peak", "amplitude_m")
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
        seed = _validate.whole_number("seed", seed, maximum=2**128)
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
