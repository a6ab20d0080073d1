"""Argument checks shared by every public function: one rule for types, values and sizes.

The rule:

* a value of the wrong *type* raises :class:`ParameterTypeError` (a
  :class:`TypeError`): a string, ``None``, a complex number or a container
  where a real number is expected, anything but ``True``/``False`` where a
  switch is expected.  Strings are never read as numbers (``"3"`` is refused
  everywhere alike);
* a value of the right type outside what is allowed raises
  :class:`ParameterError` (a :class:`ValueError`): NaN, infinity, a negative
  count, a sample rate that is not a whole multiple of f0, a run too large
  for the memory budget.

Both messages name the parameter and say what is allowed.  The parameter
names are kept apart from the text (:meth:`ParameterError.render`), so the
command line names its own options (``--fs`` for ``fs_hz``) without
rewriting the message.  :class:`ParameterTypeError` is also a
:class:`ValueError`, as numpy's ``AxisError`` is both a ``ValueError`` and an
``IndexError``: code written as ``except ValueError`` keeps catching every
bad argument.

Sizes: :func:`check_memory` refuses a computation whose estimated memory
exceeds :func:`memory_budget_bytes` — half of the memory available when it
is asked, or the environment variable ``SHAKETABLE_LAB_MAX_MEMORY`` (bytes,
or with a suffix ``K``, ``M``, ``G``, ``T``: ``SHAKETABLE_LAB_MAX_MEMORY=2G``).

Time: :func:`check_work` refuses a simulation whose estimated work — the
integrator's sub-steps, summed over samples and rows — exceeds
:func:`work_budget_substeps` (:data:`WORK_BUDGET_SUBSTEPS`, or the environment
variable ``SHAKETABLE_LAB_MAX_SUBSTEPS``), so that no run takes hours (and none
sits for long in compiled code, where a signal waits for it to return).
"""

from __future__ import annotations

import math
import os
from numbers import Integral, Real

import numpy as np

__all__ = [
    "NamedParameterError",
    "ParameterError",
    "ParameterTypeError",
    "show",
    "literal",
    "real",
    "finite",
    "positive",
    "nonnegative",
    "at_most",
    "whole_number",
    "in_open_interval",
    "boolean",
    "real_array",
    "callable_or_none",
    "samples_per_period",
    "whole_multiple",
    "MIN_SAMPLES_PER_PERIOD",
    "MEMORY_ENV",
    "MEMORY_FRACTION",
    "memory_budget_bytes",
    "format_bytes",
    "check_memory",
    "WORK_ENV",
    "WORK_BUDGET_SUBSTEPS",
    "work_budget_substeps",
    "check_work",
]


class NamedParameterError(Exception):
    """The base of the library's argument errors: a message that names the parameters at fault.

    Its two kinds follow Python's (and python-control's) convention: :class:`ParameterError`
    is a :class:`ValueError` (a value outside what is allowed), :class:`ParameterTypeError` a
    :class:`TypeError` (an argument of the wrong type).  The command line renders either with
    its option names instead of the library's (:meth:`render`).

    Parameters
    ----------
    template : str
        The message with ``{0}``, ``{1}``, … where the parameters' names go.
    *names : str
        The parameters named in the message; the first is the one at fault.

    Attributes
    ----------
    parameters : tuple of str
        ``names``.
    """


    def __init__(self, template: str, *names: str):
        self.template = template
        self.parameters = tuple(names)
        super().__init__(template.format(*names))

    def render(self, aliases: dict) -> str:
        """The message with each parameter named by ``aliases`` (a name missing there stays).

        Parameters
        ----------
        aliases : dict of str to str
            For example ``{"fs_hz": "--fs"}``.
        """
        return self.template.format(*(aliases.get(n, n) for n in self.parameters))


class ParameterError(NamedParameterError, ValueError):
    """A parameter with a value outside what is allowed (a :class:`ValueError`).

    Parameters
    ----------
    template : str
        The message with ``{0}``, ``{1}``, … where the parameters' names go.
    *names : str
        The parameters named in the message; the first is the one at fault.
    """


class ParameterTypeError(NamedParameterError, TypeError):
    """A parameter of the wrong type (a :class:`TypeError`, not a :class:`ValueError`).

    Parameters
    ----------
    template : str
        The message with ``{0}``, ``{1}``, … where the parameters' names go.
    *names : str
        The parameters named in the message; the first is the one at fault.
    """


def show(value, limit: int = 40) -> str:
    """A short, safe text for ``value`` in a message (no 300-digit numbers, no braces)."""
    if isinstance(value, bool) or value is None:
        text = repr(value)
    elif isinstance(value, Integral):
        digits = str(abs(int(value)))
        if len(digits) <= 15:
            text = str(int(value))
        elif len(digits) <= 308:
            text = f"{float(value):.6g}"
        else:
            text = f"{'-' if value < 0 else ''}{digits[0]}.{digits[1:6]}e+{len(digits) - 1}"
    elif isinstance(value, (float, np.floating)):
        text = f"{float(value):.10g}"
    elif isinstance(value, str):
        text = repr(value if len(value) <= limit else value[:limit] + "…")
    else:
        text = type(value).__name__
    return text.replace("{", "{{").replace("}", "}}")


def literal(text) -> str:
    """``text`` made safe inside a :class:`ParameterError` template (braces doubled)."""
    return str(text).replace("{", "{{").replace("}", "}}")


def _type_error(name: str, what: str, value) -> ParameterTypeError:
    return ParameterTypeError(f"{{0}} must be {what}, got {type(value).__name__} {show(value)}",
                              name)


def real(name: str, value) -> float:
    """``value`` as a float if it is a real number (NaN and inf included), else a type error."""
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise _type_error(name, "a real number", value)
    try:
        return float(value)
    except OverflowError:  # an int beyond the float range
        raise ParameterError(f"{{0}} must be a finite real number, got {show(value)}",
                             name) from None


def finite(name: str, value) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    value = real(name, value)
    if not math.isfinite(value):
        raise ParameterError(f"{{0}} must be a finite real number, got {show(value)}", name)
    return value


def positive(name: str, value) -> float:
    """Return ``value`` as a float, or raise if it is not finite and > 0."""
    value = finite(name, value)
    if value <= 0.0:
        raise ParameterError(f"{{0}} must be > 0, got {show(value)}", name)
    return value


def nonnegative(name: str, value) -> float:
    """Return ``value`` as a float, or raise if it is not finite and >= 0."""
    value = finite(name, value)
    if value < 0.0:
        raise ParameterError(f"{{0}} must be >= 0, got {show(value)}", name)
    return value


def at_most(name: str, value: float, limit: float, unit: str = "", why: str = "") -> float:
    """Return ``value`` (a float already checked), or raise if it exceeds ``limit``."""
    if value > limit:
        unit = f" {unit}" if unit else ""
        why = f" ({why})" if why else ""
        raise ParameterError(f"{{0}} must be at most {limit:g}{unit}{why}, got "
                             f"{show(value)}{unit}", name)
    return value


def whole_number(name: str, value, minimum: int = 0, maximum: int | None = None) -> int:
    """Return ``value`` as an int, or raise if it is not a whole number >= ``minimum``.

    An integral float (``3.0``) is accepted; a string (``"3"``) is a type error.  Counts
    (``maximum`` None) stay below 2⁶³, where every later float conversion is exact enough
    and no estimate overflows (a 400-digit ``periods`` raised OverflowError); a seed passes
    ``maximum`` of its own.
    """
    maximum = _MAX_COUNT if maximum is None else maximum
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise _type_error(name, f"a whole number >= {minimum}", value)
    if isinstance(value, (Integral, np.integer)):
        as_int = int(value)
    else:
        as_float = float(value)
        if not math.isfinite(as_float) or as_float != round(as_float):
            raise ParameterError(f"{{0}} must be a whole number >= {minimum}, got "
                                 f"{show(value)}", name)
        as_int = int(as_float)
    if as_int < minimum:
        raise ParameterError(f"{{0}} must be a whole number >= {minimum}, got {show(as_int)}",
                             name)
    if as_int > maximum:
        raise ParameterError(f"{{0}} must be at most {maximum:.3g}, got {show(as_int)}", name)
    return as_int


_MAX_COUNT = 2**63 - 1
"""Largest count :func:`whole_number` takes by default (numpy's int64)."""


def in_open_interval(name: str, value, low: float, high: float) -> float:
    """Return ``value`` as a float, or raise if it is not in the open interval (low, high)."""
    value = finite(name, value)
    if not low < value < high:
        raise ParameterError(f"{{0}} must lie strictly between {low:g} and {high:g}, got "
                             f"{show(value)}", name)
    return value


def boolean(name: str, value) -> bool:
    """Return ``value`` if it is ``True`` or ``False`` (or a numpy bool), else a type error."""
    if not isinstance(value, (bool, np.bool_)):
        raise _type_error(name, "True or False", value)
    return bool(value)


def real_array(name: str, value, *, min_ndim: int = 1, finite: bool = True) -> np.ndarray:
    """``value`` as a float array of real numbers with at least ``min_ndim`` axes.

    Complex, string, object and boolean arrays are type errors (nothing is
    silently truncated); NaN or infinity is a value error when ``finite``.
    """
    if isinstance(value, (str, bytes, dict, set, frozenset)) or value is None:
        raise _type_error(name, "an array of real numbers", value)
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        raise _type_error(name, "an array of real numbers", value) from None
    if arr.dtype.kind not in "iuf":
        raise ParameterTypeError(f"{{0}} must be an array of real numbers, got an array of "
                                 f"dtype {arr.dtype}", name)
    if arr.ndim < min_ndim:
        raise ParameterError(f"{{0}} must have at least {min_ndim} "
                             f"ax{'is' if min_ndim == 1 else 'es'}, got shape {arr.shape}", name)
    arr = arr.astype(float, copy=False)
    if finite and not np.all(np.isfinite(arr)):
        raise ParameterError("{0} must contain only finite values (no NaN or inf)", name)
    return arr


def callable_or_none(name: str, value):
    """Return ``value`` if it is callable or ``None``, else a type error."""
    if value is not None and not callable(value):
        raise _type_error(name, "a callable or None", value)
    return value


_SLIP_SAMPLES = 0.01
"""Largest slip of the period boundaries over a record, in samples, for fs/f0 to count as whole."""


def samples_per_period(fs_hz: float, f0_hz: float, n_periods: float = 1.0) -> int | None:
    """The whole number of samples per period ``round(fs/f0)``, or ``None`` if fs/f0 is not whole.

    The one rule of the package: fs/f0 counts as whole when cutting the
    record into periods of P = round(fs/f0) samples lets the period
    boundaries slip by at most 0.01 sample over all ``n_periods`` periods,
    :math:`|f_s/f_0 - P|\\,N \\le 0.01` (or the round-off of the ratio).

    Parameters
    ----------
    fs_hz, f0_hz : float
        Sample rate and excitation frequency, Hz (finite, > 0).
    n_periods : float
        Periods in the record (>= 1).

    Examples
    --------
    >>> samples_per_period(10_000.0, 1.0, 10), samples_per_period(10_000.5, 1.0, 10)
    (10000, None)
    >>> samples_per_period(1000.0, 0.3)
    """
    ratio = fs_hz / f0_hz
    if not math.isfinite(ratio):
        return None
    nearest = round(ratio)
    tolerance = max(_SLIP_SAMPLES / max(float(n_periods), 1.0), 8.0 * np.finfo(float).eps * ratio)
    if nearest < 1 or abs(ratio - nearest) > tolerance:
        return None
    return int(nearest)


def whole_multiple(name: str, fs_hz: float, f0_hz: float, rtol: float | None = None,
                   n_periods: float = 1.0) -> int:
    """Return ``fs_hz / f0_hz`` as an int, or raise if it is not whole (:func:`samples_per_period`).

    Exact harmonic bins (and a reference that repeats sample for sample)
    need a whole number of samples in each period, and at least
    :data:`MIN_SAMPLES_PER_PERIOD` of them (``f0_hz`` is blamed otherwise).  ``name`` is the
    parameter blamed; ``rtol`` is accepted for older callers and ignored
    (there is one rule).
    """
    P = samples_per_period(fs_hz, f0_hz, n_periods)
    ratio = fs_hz / f0_hz
    too_few = P < MIN_SAMPLES_PER_PERIOD if P is not None else ratio < MIN_SAMPLES_PER_PERIOD
    if too_few:
        raise ParameterError(
            f"{{0}} must be at most {{1}}/{MIN_SAMPLES_PER_PERIOD}: the sample rate must be more "
            f"than twice f0 (at fs/2 a sampled sine can vanish at every sample), so at least "
            f"{MIN_SAMPLES_PER_PERIOD} samples per period; f0 = {f0_hz:g} Hz and "
            f"fs = {fs_hz:g} Hz give {ratio:.6g} samples per period", "f0_hz", "fs_hz")
    if P is None:
        other = "f0_hz" if name == "fs_hz" else "fs_hz"
        raise ParameterError(
            f"{{0}} must make fs a whole multiple of f0 (a whole number of samples per period): "
            f"fs = {fs_hz:g} Hz and f0 = {f0_hz:g} Hz give fs/f0 = {fs_hz / f0_hz:.10g}, and over "
            f"{max(float(n_periods), 1.0):g} period(s) the period boundaries would slip by more "
            f"than {_SLIP_SAMPLES:g} sample", name, other)
    return P


MIN_SAMPLES_PER_PERIOD = 3
"""Fewest samples per period :func:`whole_multiple` accepts (f0 at fs/2 samples a sine at its zeros)."""

MEMORY_ENV = "SHAKETABLE_LAB_MAX_MEMORY"
"""Environment variable that sets the memory budget (bytes, or with K, M, G, T)."""

MEMORY_FRACTION = 0.5
"""Fraction of the available memory a single computation may use by default."""

_SUFFIX = {"": 1, "B": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}


def _available_bytes() -> int:
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return 4 * 2**30


def memory_budget_bytes() -> int:
    """The largest memory, in bytes, one computation may plan to use.

    ``SHAKETABLE_LAB_MAX_MEMORY`` if it is set (``2G``, ``500M``, ``1000000``),
    else :data:`MEMORY_FRACTION` of the memory available now.

    Raises
    ------
    ValueError
        If the environment variable is set but is not a size.
    """
    value = _budget_from_env(MEMORY_ENV, _size_bytes, "a size such as 2G, 500M or 1000000 (bytes)")
    return int(MEMORY_FRACTION * _available_bytes()) if value is None else int(value)


def _size_bytes(text: str) -> float:
    """``2G``, ``500MiB``, ``1000000`` → bytes (ValueError if it is not a size)."""
    number, suffix = text.upper().rstrip("IB") or "0", ""
    if number and number[-1] in _SUFFIX:
        number, suffix = number[:-1], number[-1]
    return float(number) * _SUFFIX[suffix]


def _budget_from_env(name: str, parse, expected: str) -> float | None:
    """The positive finite number the environment variable ``name`` sets, or None if it is unset.

    ``parse`` turns its text into a number (raising ValueError if it cannot);
    ``expected`` says, for the message, what the variable must hold.
    """
    text = os.environ.get(name, "").strip()
    if not text:
        return None
    try:
        value = parse(text)
    except ValueError:
        value = float("nan")
    if not math.isfinite(value) or value <= 0:
        raise ParameterError(f"the environment variable {{0}} must be {expected}, got {show(text)}",
                             name)
    return value


def format_bytes(n: float) -> str:
    """``n`` bytes as text with a binary unit (``73.2 TiB``)."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"):
        if abs(n) < 1024 or unit == "EiB":
            return f"{n:.3g} {unit}" if unit != "B" else f"{n:.0f} B"
        n /= 1024.0
    return f"{n:.3g} EiB"  # pragma: no cover


def check_memory(estimate_bytes: float, what: str, *names: str) -> None:
    """Refuse a computation whose estimated memory exceeds :func:`memory_budget_bytes`.

    Parameters
    ----------
    estimate_bytes : float
        The estimate, bytes (may be huge or inf: it is never allocated).
    what : str
        What makes it large, with ``{0}``, ``{1}``, … for the parameters (as
        :class:`ParameterError`), e.g. ``"{0} = 1e9 periods of 10000 samples"``.
    *names : str
        The parameters to lower, the first one at fault.

    Raises
    ------
    ParameterError
        Naming the parameters, the estimate and the budget.
    """
    budget = memory_budget_bytes()
    if estimate_bytes > budget:
        source = (f"{MEMORY_ENV}" if os.environ.get(MEMORY_ENV, "").strip()
                  else f"{MEMORY_FRACTION:g} of the available memory; set {MEMORY_ENV} to change it")
        raise ParameterError(f"{what} would need about {format_bytes(estimate_bytes)} of memory, "
                             f"beyond the budget of {format_bytes(budget)} ({source})", *names)


WORK_ENV = "SHAKETABLE_LAB_MAX_SUBSTEPS"
"""Environment variable that sets the work budget (integrator sub-steps of one run)."""

WORK_BUDGET_SUBSTEPS = 1e9
"""Default work budget, integrator sub-steps of one run (samples × sub-steps per sample × rows).

The kernel takes a few million sub-steps a second on one core, so the budget
bounds a run to a few minutes; a default run takes 1e5, a default tuning 6.2e7."""


def work_budget_substeps() -> float:
    """The most integrator sub-steps one run may plan: ``SHAKETABLE_LAB_MAX_SUBSTEPS`` or the default.

    Raises
    ------
    ValueError
        If the environment variable is set but is not a positive number.
    """
    value = _budget_from_env(WORK_ENV, float, "a positive number of sub-steps such as 1e9")
    return WORK_BUDGET_SUBSTEPS if value is None else value


def check_work(estimate_substeps: float, what: str, *names: str) -> None:
    """Refuse a run whose estimated work exceeds :func:`work_budget_substeps`.

    Parameters
    ----------
    estimate_substeps : float
        Integrator sub-steps the run would take (may be huge or inf: it is never run).
    what : str
        What makes it long, with ``{0}``, ``{1}``, … for the parameters (as
        :class:`ParameterError`).
    *names : str
        The parameters to lower, the first one at fault.

    Raises
    ------
    ParameterError
        Naming the parameters, the estimate and the budget.
    """
    budget = work_budget_substeps()
    if not estimate_substeps <= budget:  # NaN is refused too
        source = (WORK_ENV if os.environ.get(WORK_ENV, "").strip()
                  else f"set {WORK_ENV} to change it")
        raise ParameterError(f"{what} would take about {estimate_substeps:.3g} integrator "
                             f"sub-steps, beyond the budget of {budget:.3g} ({source})", *names)
