"""What a run returns: :class:`SimulationResult`, :class:`BatchResult` and the tracking metrics.

Frozen dataclasses with their units in the field docs; the metrics (:func:`tracking_metrics`)
are the RMS and peak tracking error over the analysed periods, in metres and in per cent of the
amplitude.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import Friction
from shaketable_lab.simulation.settings import LoopSettings

__all__ = ["TrackingMetrics", "tracking_metrics", "SimulationResult", "BatchResult"]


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
