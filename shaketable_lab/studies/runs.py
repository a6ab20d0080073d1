"""The studies' runs and their comparison with the predictions.

* :func:`default_periods` — how many periods a study simulates at a frequency.
* :func:`stick_time_per_reversal_s` — the stick time measured in a run (samples with an
  unchanged position).
* :func:`comparison_row` — one row of a prediction-versus-simulator table.
"""

from __future__ import annotations

import math

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.simulation import simulate  # noqa: F401 (the examples' runs)

__all__ = ["comparison_row", "default_periods", "stick_time_per_reversal_s"]


def comparison_row(quantity: str, predicted, simulated, *, scale: float = 1.0,
                   unit: str = "") -> dict:
    """One row of a prediction-versus-simulator table, with the relative difference.

    Rows with different units share the same columns, so they can go in one table.

    Parameters
    ----------
    quantity : str
        What is compared.
    predicted, simulated : float
        The two values (before ``scale``).
    scale : float
        Factor applied to both (e.g. 1e6 for µm).
    unit : str
        Unit after scaling.

    Examples
    --------
    >>> comparison_row("x", 1.0, 1.01)["relative difference (%)"]
    '-0.99'
    """
    p, m = scale * float(predicted), scale * float(simulated)
    rel = "—" if m == 0 else f"{100.0 * (p - m) / abs(m):.2f}"
    return {"quantity": quantity, "predicted": f"{p:.4g}", "simulated": f"{m:.4g}",
            "unit": unit or "—", "relative difference (%)": rel}


def default_periods(f0_hz: float) -> int:
    """Periods the studies simulate at ``f0_hz``: enough to cover 10 s, at least 4, at most 10.

    Low frequencies stay affordable (0.25 Hz: 4 periods of 40 000 samples)
    and every run keeps at least 3 analysed periods after the transient.

    Parameters
    ----------
    f0_hz : float
        Excitation frequency, Hz (> 0).

    Examples
    --------
    >>> [default_periods(f) for f in (0.25, 0.5, 1.0, 10.0)]
    [4, 5, 10, 10]
    """
    f0_hz = _validate.positive("f0_hz", f0_hz)
    return int(max(4, min(10, math.ceil(10.0 * f0_hz - 1e-9))))


def stick_time_per_reversal_s(result, *, skip_periods: int = 1):
    """Measured stick time per velocity reversal, s: samples with an unchanged position.

    While the stage sticks the simulator keeps its position exactly
    constant, so the stuck samples are those with :math:`x_k = x_{k-1}`;
    their number over the analysed periods, divided by the two reversals per
    period and by the sample rate, is the mean stick time of one reversal.

    Parameters
    ----------
    result : SimulationResult or BatchResult
        A run with its true position ``x`` stored (for a batch: every row).
    skip_periods : int
        Transient periods not counted.

    Returns
    -------
    float or numpy.ndarray
        One value per row of a batch.

    Examples
    --------
    >>> run = simulate(ff_gain=0.0, periods=3)
    >>> round(1e3 * float(stick_time_per_reversal_s(run)), 1)
    5.5
    """
    if result.x is None:
        raise ValueError("the run did not store x; use store=('x', ...) in simulate_batch")
    skip_periods = _validate.whole_number("skip_periods", skip_periods)
    P = int(round(result.settings.fs_hz / result.settings.f0_hz))
    n_periods = result.x.shape[-1] // P - skip_periods
    if n_periods < 1:
        raise ValueError(f"skip_periods = {skip_periods} leaves no whole period")
    x = result.x[..., skip_periods * P:(skip_periods + n_periods) * P]
    stuck = np.sum(np.diff(x, axis=-1) == 0.0, axis=-1)
    out = stuck / (2.0 * n_periods * result.settings.fs_hz)
    return float(out) if np.ndim(out) == 0 else out
