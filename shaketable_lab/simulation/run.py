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

import inspect
import math
from typing import Sequence

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import Friction, LuGre
from shaketable_lab.model.control_design import PDGains, derivative_filter_coefficient
from shaketable_lab.model.plant import PlantParameters
from shaketable_lab.model.tables import TableLimits, TablePreset
from shaketable_lab.simulation.budgets import (_check_lugre_substeps, _check_work,
                                               lugre_substeps_per_sample)
from shaketable_lab.simulation.results import BatchResult, SimulationResult
from shaketable_lab.simulation.settings import (MAX_CURRENT_A, LoopSettings, _check_ff_gains,
                                                _check_friction, _check_store, _loop_settings)
from shaketable_lab.simulation.signals import SampledReference, SineReference, uniform_noise

__all__ = ["simulate", "simulate_batch"]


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

_LOOP_OPTIONS = frozenset(inspect.signature(_loop_settings).parameters) - {"rows", "stored"}
"""The loop's options, which :func:`simulate` and :func:`simulate_batch` take by the same names
and hand to :func:`~shaketable_lab.simulation.settings._loop_settings` as they are."""


def _validated_run(ff_gains: np.ndarray, frictions: list, store: tuple[str, ...],
                   stribeck_substeps, lugre_substeps, loop: dict):
    """Validate the substeps and the loop's options, check the run's work, run it: one path for
    :func:`simulate` and :func:`simulate_batch`. Returns ``(settings, t, r, out)``."""
    stribeck_substeps = _validate.whole_number("stribeck_substeps", stribeck_substeps, minimum=1)
    lugre_substeps = _check_lugre_substeps(lugre_substeps)
    settings, rng = _loop_settings(**loop, rows=ff_gains.size, stored=len(store))
    _check_work(settings, frictions, stribeck_substeps, lugre_substeps)
    t, r, out = _run(settings, rng, ff_gains, frictions, store, stribeck_substeps, lugre_substeps)
    return settings, t, r, out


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
        (:func:`~shaketable_lab.model.sampled_loop.minimum_stable_sample_rate`).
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
    given = locals()  # the options as called (none of their names is rebound above)
    loop = {name: given[name] for name in _LOOP_OPTIONS}
    settings, t, r, out = _validated_run(np.array([ff_gain]), [friction], ("x", "y", "i", "friction"),
                                         stribeck_substeps, lugre_substeps, loop)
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
    given = locals()  # the options as called (none of their names is rebound above)
    loop = {name: given[name] for name in _LOOP_OPTIONS}
    settings, t, r, out = _validated_run(gains_arr, frictions, store, stribeck_substeps,
                                         lugre_substeps, loop)
    return BatchResult(t, r, out.get("x"), out.get("y"), out.get("i"),
                       gains_arr, tuple(frictions), settings, out["clipped_fraction"])
