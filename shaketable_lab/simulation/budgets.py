"""What a run costs before it starts: its memory, its work, and the LuGre sub-steps it needs.

A run is refused before anything is allocated when its estimate passes the memory budget (half
of the memory available, or ``SHAKETABLE_LAB_MAX_MEMORY``) or the work budget
(:func:`shaketable_lab._validate.check_memory` and ``check_work``).  LuGre friction is
integrated with sub-steps: :func:`lugre_substeps_per_sample` chooses them from the presliding
spring and the bristle damping (:data:`LUGRE_STEP_FRACTION`).
"""

from __future__ import annotations

import math

from shaketable_lab import _validate
from shaketable_lab.friction import LuGre

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing
if TYPE_CHECKING:
    from shaketable_lab.simulation.settings import LoopSettings


__all__ = ["LUGRE_STEP_FRACTION", "run_memory_bytes", "run_work_substeps", "lugre_substeps_per_sample"]


LUGRE_STEP_FRACTION = 0.2
"""Largest LuGre sub-step h times the fastest non-stiff rate of the stage (see the module notes)."""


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
    steps = _lugre_substeps_float(friction, K_f, fs_hz)
    if not steps < 1e15:  # a bristle so stiff or damped that no step count is computable
        raise _validate.ParameterError(
            f"LuGre friction with {{0}} = {_validate.show(friction.bristle_stiffness_a_per_m)} and "
            f"{{1}} = {_validate.show(friction.bristle_damping_a_s_per_m)} would need "
            f"{steps:.3g} sub-steps per sample at {{2}} = {fs_hz:g} Hz: beyond any computation",
            "bristle_stiffness_a_per_m", "bristle_damping_a_s_per_m", "fs_hz")
    return max(1, math.ceil(steps - 1e-9))


def _ceil_steps(steps: float) -> float:
    """Whole sub-steps (at least 1) as a float; inf stays inf, for the work check to refuse."""
    return max(1.0, math.ceil(steps - 1e-9)) if steps < 1e300 else math.inf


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
                       _ceil_steps(_lugre_substeps_float(f, K_f, fs_hz)))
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


def _check_lugre_substeps(value):
    if value is None:
        return None
    return _validate.whole_number("lugre_substeps", value, minimum=1)
