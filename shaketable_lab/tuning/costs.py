"""The cost J of a record: Eq. 7, its two robust alternatives, and the zero-cost band.

``"paper"`` is Eq. 7 (the mean relative magnitude of the η-significant
harmonics 2…K, 0 when none is significant); ``"sum"`` and ``"distortion"``
score the fixed set k = 2…K without the significance test (see the notes of
:mod:`shaketable_lab.tuning`).  :func:`zero_cost_band` finds where J reads 0
on a grid of FF values.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.hosidf import HarmonicAnalysis

__all__ = ["COST_LABELS", "COST_METHODS", "hosidf_cost", "zero_cost_band"]


COST_LABELS = {"paper": "Eq. 7", "sum": "fixed-set sum", "distortion": "harmonic distortion"}
"""What each cost is, by its ``method`` name (the command line's labels)."""

COST_METHODS = tuple(COST_LABELS)
"""Names accepted by ``method``: Eq. 7, the fixed-set sum, the harmonic distortion."""


def _check_method(method) -> str:
    if not isinstance(method, str):
        raise _validate.ParameterTypeError(
            f"{{0}} must be one of {', '.join(COST_METHODS)} (a str), got {type(method).__name__}",
            "method")
    if method not in COST_METHODS:
        raise _validate.ParameterError(f"{{0}} must be one of {', '.join(COST_METHODS)}, got "
                                       f"{_validate.show(method)}", "method")
    return method


def _relative_higher_harmonics(analysis: HarmonicAnalysis,
                               max_harmonic: int | None) -> tuple[np.ndarray, int]:
    amp = analysis.amplitude
    K = amp.shape[-1] - 1
    if max_harmonic is None:
        max_harmonic = K
    max_harmonic = _validate.whole_number("max_harmonic", max_harmonic, minimum=2)
    if max_harmonic > K:
        raise ValueError(f"max_harmonic must be <= the analysed K = {K}, got {max_harmonic}")
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = amp[..., 2:max_harmonic + 1] / amp[..., 1:2]
    return rel, max_harmonic


def hosidf_cost(analysis: HarmonicAnalysis, *, method: str = "paper",
                max_harmonic: int | None = None) -> float | np.ndarray:
    """The cost J of one analysis (or of each member of a batch).

    Parameters
    ----------
    analysis : HarmonicAnalysis
    method : str
        ``"paper"`` is Eq. 7 over the η-significant harmonics 2…K (0 when
        none is significant); ``"sum"`` and ``"distortion"`` use all
        harmonics 2…K (see the module notes).
    max_harmonic : int or None
        K of the cost (default: every analysed harmonic).

    Returns
    -------
    float or numpy.ndarray
        J; ``inf`` for a record whose output has no fundamental
        (``HarmonicAnalysis.fundamental_detected`` is ``False``: a table that
        does not move), whose harmonics relative
        to :math:`|\\bar Y(\\omega_0)|` mean nothing — never a J = 0 that
        would read as "perfect".

    Raises
    ------
    TypeError
        If ``analysis`` is not a :class:`~shaketable_lab.hosidf.HarmonicAnalysis`.

    Examples
    --------
    >>> import numpy as np
    >>> from shaketable_lab.hosidf import analyze_harmonics
    >>> t = np.arange(4000) / 1000.0
    >>> u = np.cos(2 * np.pi * t)
    >>> y = u + 0.01 * np.cos(3 * 2 * np.pi * t)
    >>> round(float(hosidf_cost(analyze_harmonics(u, y, fs_hz=1000.0, f0_hz=1.0))), 6)
    0.01
    """
    if not isinstance(analysis, HarmonicAnalysis):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a HarmonicAnalysis (see analyze_harmonics), got "
            f"{type(analysis).__name__}", "analysis")
    method = _check_method(method)
    rel, K = _relative_higher_harmonics(analysis, max_harmonic)
    if method == "paper":
        sig = analysis.significant[..., 2:K + 1]
        n_k = sig.sum(axis=-1)
        total = np.where(sig, rel, 0.0).sum(axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):
            cost = np.where(n_k > 0, total / np.maximum(n_k, 1), 0.0)
    elif method == "sum":
        cost = rel.sum(axis=-1)
    else:
        cost = np.sqrt(np.sum(rel**2, axis=-1))
    cost = np.where(analysis.fundamental_detected, cost, np.inf)
    return float(cost) if np.ndim(cost) == 0 else cost


def _cost_table(ff_grid, cost, *, allow_nan: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """``(ff_grid, cost)`` as two real 1-D float arrays of one length, checked by name.

    The rule of :mod:`shaketable_lab._validate`: strings, complex or object values are a
    ``TypeError``; a grid that is not finite, arrays of other shapes, or (unless
    ``allow_nan``) a NaN cost are a ``ValueError``.  J may be inf (a run without motion).
    """
    ff = _validate.real_array("ff_grid", ff_grid)
    J = _validate.real_array("cost", cost, finite=False)
    if ff.ndim != 1 or J.shape != ff.shape:
        raise _validate.ParameterError(
            f"{{0}} and {{1}} must be 1-D and of one length, got shapes {ff.shape} and {J.shape}",
            "ff_grid", "cost")
    if not allow_nan and np.isnan(J).any():
        raise _validate.ParameterError("{0} must not contain NaN (inf marks a run without motion)",
                                       "cost")
    return ff, J


def zero_cost_band(ff_grid, cost) -> tuple[float, float] | None:
    """The widest contiguous run of grid points with J = 0, as ``(low, high)``, or ``None``.

    Parameters
    ----------
    ff_grid : array_like
        Sorted FF values, A.
    cost : array_like
        J at each of them.

    Returns
    -------
    tuple of float or None
        The band's first and last grid points, A (equal for a band of one
        point): the widest in FF, at equal width the one of more points, then
        the lower; ``None`` when no point has J = 0.

    Examples
    --------
    >>> zero_cost_band([0, 1, 2, 3, 4], [0.3, 0.0, 0.0, 0.2, 0.0])
    (1.0, 2.0)
    """
    ff, cost = _cost_table(ff_grid, cost)
    zero = cost == 0.0
    best, run_start, best_len = None, None, 0
    for j, z in enumerate(np.append(zero, False)):
        if z and run_start is None:
            run_start = j
        elif not z and run_start is not None:
            # widest in FF; ties go to the lower band (deterministic)
            width = ff[j - 1] - ff[run_start]
            if best is None or width > best[1] - best[0] or (j - run_start) > best_len and width == best[1] - best[0]:
                best, best_len = (float(ff[run_start]), float(ff[j - 1])), j - run_start
            run_start = None
    return best
