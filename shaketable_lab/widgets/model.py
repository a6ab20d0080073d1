"""The computations behind the lab's sliders (no widgets, no plotting).

:class:`LabModel` caches the FF = 0 baseline and the J(FF) curve per model
setting, so moving the FF gain costs one simulation and one analysis;
:class:`LabView` is what the lab shows for one FF gain, with
:class:`LabNote` messages for the edge cases.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, field, fields, replace

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import Coulomb
from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.simulation import (MAX_AMPLITUDE_M, MAX_CURRENT_A, MAX_NOISE_M,
                                       run_memory_bytes, simulate, simulate_batch)
from shaketable_lab.tuning import hosidf_cost, tune_feedforward, zero_cost_band

__all__ = ["FS_HZ", "NO_MOTION_FRACTION", "allowed_f0", "LabSettings", "LabNote", "LabView", "LabModel",
           "stage_moves", "format_cost"]

FS_HZ = 10_000.0
"""Sample rate of the lab's loop, Hz."""

NO_MOTION_FRACTION = 0.1
"""Below this fraction of the reference amplitude, the output's fundamental means the stage does not move."""


def allowed_f0(fs_hz: float = FS_HZ, candidates=(0.25, 0.5, 1.0, 2.0, 2.5, 4.0, 5.0)) -> tuple:
    """Reference frequencies, Hz, with a whole number of samples per period at ``fs_hz``.

    Parameters
    ----------
    fs_hz : float
    candidates : sequence of float

    Examples
    --------
    >>> allowed_f0(10_000.0, (0.3, 1.0, 3.0, 4.0))
    (1.0, 4.0)
    """
    out = []
    for f0 in candidates:
        ratio = fs_hz / f0
        if abs(ratio - round(ratio)) < 1e-9 * ratio:
            out.append(float(f0))
    return tuple(out)


@dataclass(frozen=True)
class LabSettings:
    """Everything the lab's sliders set, except the FF gain.

    Attributes
    ----------
    coulomb_a : float
        Coulomb friction F_c, A.
    noise_m : float
        Sensor noise amplitude, m.
    f0_hz : float
        Reference frequency, Hz (fs/f0 whole).
    amplitude_m : float
        Reference amplitude, m.
    eta : float
        Confidence level of Eq. 8.
    periods : int
        Periods simulated (the first is skipped in the analysis).
    derivative_cutoff_hz : float or None
        Derivative filter cutoff, Hz (None: off).
    harmonics : int
        K of the analysis and the cost.
    seed : int
        Noise seed (the same at every FF).
    ff_max : float
        Right end of the FF slider and of the J(FF) curve, A.
    curve_points : int
        Points of the J(FF) curve.
    """

    coulomb_a: float = 2.0
    noise_m: float = 1e-5
    f0_hz: float = 1.0
    amplitude_m: float = 0.1
    eta: float = 0.95
    periods: int = 10
    derivative_cutoff_hz: float | None = None
    harmonics: int = 10
    seed: int = 2019
    ff_max: float = 6.0
    curve_points: int = 49

    def simulation_kwargs(self) -> dict:
        """Keyword arguments of :func:`~shaketable_lab.simulation.simulate` (without FF)."""
        return dict(friction=Coulomb(self.coulomb_a), noise_m=self.noise_m, f0_hz=self.f0_hz,
                    amplitude_m=self.amplitude_m, periods=self.periods, fs_hz=FS_HZ,
                    seed=self.seed, derivative_cutoff_hz=self.derivative_cutoff_hz)


def _checked(s: LabSettings, changed=()) -> LabSettings:
    """The settings with every field validated under its own name (ValueError/TypeError).

    The ranges are the command line's (amplitude up to 1 km, FF and friction up to the model's
    current range, the memory budget for a run and for the J(FF) curve); a run or a curve too
    large for the budget names first the setting among ``changed`` that makes it large.
    """
    s = _checked_fields(s)
    per_period = FS_HZ / s.f0_hz

    def blame(*names):
        return tuple(sorted(names, key=lambda n: n not in changed))

    run = (f"a run of {{0}} = {s.periods} period(s) of {per_period:.6g} samples ({{1}} = "
           f"{s.f0_hz:g} Hz at the lab's {FS_HZ:g} Hz)")
    names = blame("periods", "f0_hz")
    if names[0] == "f0_hz":
        run = (f"a run at {{0}} = {s.f0_hz:g} Hz ({per_period:.6g} samples per period at the "
               f"lab's {FS_HZ:g} Hz) over {{1}} = {s.periods} period(s)")
    n_samples = float(s.periods) * per_period
    _validate.check_memory(run_memory_bytes(n_samples, rows=1, stored=4), run, *names)
    names = blame("curve_points", "periods", "f0_hz")
    _validate.check_memory(run_memory_bytes(n_samples, rows=s.curve_points, stored=1),
                           f"a J(FF) curve of {{0}} = {s.curve_points} runs of {n_samples:.3g} "
                           f"samples ({{1}}, {{2}})", *names)
    return s


def _checked_fields(s: LabSettings) -> LabSettings:
    ratio = FS_HZ / _validate.positive("f0_hz", s.f0_hz)
    if abs(ratio - round(ratio)) > 1e-9 * ratio:
        raise ValueError(f"f0_hz must give a whole number of samples per period at the lab's "
                         f"fs = {FS_HZ:g} Hz (for example {', '.join(f'{f:g}' for f in allowed_f0())} Hz), "
                         f"got {s.f0_hz!r} (fs/f0 = {ratio:.6g})")
    cutoff = s.derivative_cutoff_hz
    if cutoff is not None:
        cutoff = _validate.positive("derivative_cutoff_hz", cutoff)
    return replace(
        s,
        coulomb_a=_validate.at_most("coulomb_a", _validate.nonnegative("coulomb_a", s.coulomb_a),
                                    MAX_CURRENT_A, "A", "the model's current range"),
        noise_m=_validate.at_most("noise_m", _validate.nonnegative("noise_m", s.noise_m),
                                  MAX_NOISE_M, "m"),
        f0_hz=float(s.f0_hz),
        amplitude_m=_validate.at_most("amplitude_m", _validate.positive("amplitude_m", s.amplitude_m),
                                      MAX_AMPLITUDE_M, "m"),
        eta=_validate.in_open_interval("eta", s.eta, 0.0, 1.0),
        periods=_validate.whole_number("periods", s.periods, minimum=3),
        derivative_cutoff_hz=cutoff,
        harmonics=_validate.whole_number("harmonics", s.harmonics, minimum=2),
        seed=_validate.whole_number("seed", s.seed),
        ff_max=_validate.at_most("ff_max", _validate.positive("ff_max", s.ff_max), MAX_CURRENT_A,
                                 "A", "the model's current range"),
        curve_points=_validate.whole_number("curve_points", s.curve_points, minimum=2),
    )


@dataclass(frozen=True)
class LabNote:
    """One message of the lab.

    Attributes
    ----------
    level : {"info", "warning"}
        ``"info"`` for an expected, good outcome (J = 0 at the optimum), ``"warning"`` for
        something the student should act on.
    text : str
    """

    level: str
    text: str

    def __str__(self) -> str:
        return self.text


@dataclass(frozen=True, eq=False)
class LabView:
    """What the lab shows for one FF gain: runs, analyses, cost and messages.

    Attributes
    ----------
    ff_gain : float
        The FF gain shown, A.
    uncompensated, compensated : SimulationResult
    analysis_uncompensated, analysis_compensated : HarmonicAnalysis
    ff_grid, cost_curve : numpy.ndarray or None
        The J(FF) curve (``None`` while it is still to be computed).
    cost : float
        J at ``ff_gain``.
    significant : tuple of int
        Significant harmonics k >= 2 at ``ff_gain``.
    messages : tuple of LabNote
        Notes for the edge cases.
    """

    ff_gain: float
    uncompensated: object
    compensated: object
    analysis_uncompensated: object
    analysis_compensated: object
    ff_grid: np.ndarray | None
    cost_curve: np.ndarray | None
    cost: float
    significant: tuple
    messages: tuple = field(default=())

    @property
    def ff_best_on_curve(self) -> float | None:
        """The grid point of the J(FF) curve with the lowest cost (middle of a J = 0 run); None without a curve."""
        if self.cost_curve is None:
            return None
        finite = np.isfinite(self.cost_curve)
        if not finite.any():
            return None
        band = zero_cost_band(self.ff_grid, self.cost_curve) if self.cost_curve[finite].min() == 0 else None
        if band:
            return 0.5 * (band[0] + band[1])
        return float(self.ff_grid[int(np.nanargmin(np.where(finite, self.cost_curve, np.nan)))])


def stage_moves(analysis, amplitude_m: float) -> bool:
    """Whether the output's fundamental reaches :data:`NO_MOTION_FRACTION` of the reference amplitude.

    Parameters
    ----------
    analysis : HarmonicAnalysis
        Analysis of one run's output.
    amplitude_m : float
        Amplitude of the reference, m.
    """
    detected = getattr(analysis, "fundamental_detected", True)
    return bool(np.all(detected)) and float(analysis.amplitude[1]) >= NO_MOTION_FRACTION * amplitude_m


class LabModel:
    """Cached computations behind the explorer.

    Parameters
    ----------
    settings : LabSettings or None
    """

    def __init__(self, settings: LabSettings | None = None):
        self.settings = _checked(settings or LabSettings())
        self._baselines: OrderedDict = OrderedDict()
        self._curves: OrderedDict = OrderedDict()

    def set(self, **changes) -> LabSettings:
        """Change settings (each field validated under its own name); returns the new settings.

        Parameters
        ----------
        **changes
            Fields of :class:`LabSettings`.

        Raises
        ------
        TypeError
            For a name that is not a field of :class:`LabSettings`.
        ValueError
            Naming the field whose value is not allowed; the settings are left unchanged.
        """
        names = {f.name for f in fields(LabSettings)}
        unknown = sorted(set(changes) - names)
        if unknown:
            raise TypeError(f"LabModel.set got unknown setting(s) {', '.join(unknown)}; "
                            f"the settings are {', '.join(sorted(names))}")
        self.settings = _checked(replace(self.settings, **changes), tuple(changes))
        return self.settings

    _CACHE_SIZE = 8  # settings remembered: a baseline run holds about 3 MB

    def _cached(self, cache: OrderedDict, compute):
        key = self.settings
        if key in cache:
            cache.move_to_end(key)
        else:
            cache[key] = compute(key)
            while len(cache) > self._CACHE_SIZE:
                cache.popitem(last=False)
        return cache[key]

    def has_curve(self) -> bool:
        """Whether the J(FF) curve of the current setting is already computed."""
        return self.settings in self._curves

    def baseline(self):
        """The FF = 0 run and its analysis (cached for the last few settings)."""
        def compute(s):
            off = simulate(ff_gain=0.0, **s.simulation_kwargs())
            return off, analyze_simulation(off, harmonics=s.harmonics, eta=s.eta,
                                           require_fundamental=False)  # stage_moves tells

        return self._cached(self._baselines, compute)

    def cost_curve(self):
        """``(ff_grid, cost)`` of J(FF) over the slider's range (cached for the last few settings)."""
        def compute(s):
            grid = np.linspace(0.0, s.ff_max, s.curve_points)
            batch = simulate_batch(grid, store=("y",), **s.simulation_kwargs())
            a = analyze_simulation(batch, harmonics=s.harmonics, eta=s.eta,
                                   require_fundamental=False)
            with np.errstate(all="ignore"):
                cost = np.atleast_1d(np.asarray(hosidf_cost(a), dtype=float))
            return grid, cost

        return self._cached(self._curves, compute)

    def evaluate(self, ff_gain: float, *, with_curve: bool = True) -> LabView:
        """Simulate and analyse the loop at ``ff_gain`` against the cached baseline.

        Parameters
        ----------
        ff_gain : float
            FF gain, A (>= 0).
        with_curve : bool
            Also compute (or take from the cache) the J(FF) curve; without it the
            view's ``ff_grid`` and ``cost_curve`` are ``None``.
        """
        ff_gain = _validate.nonnegative("ff_gain", ff_gain)
        s = self.settings
        off, a_off = self.baseline()
        on = simulate(ff_gain=ff_gain, **s.simulation_kwargs())
        a_on = analyze_simulation(on, harmonics=s.harmonics, eta=s.eta, require_fundamental=False)
        grid, curve = self.cost_curve() if with_curve else (None, None)
        sig = tuple(int(k) for k in np.nonzero(a_on.significant[2:])[0] + 2)
        with np.errstate(all="ignore"):
            cost = float(hosidf_cost(a_on))
        view = LabView(ff_gain, off, on, a_off, a_on, grid, curve, cost, sig)
        return replace(view, messages=tuple(self.messages(view)))

    def messages(self, view: LabView) -> list:
        """Plain-language notes (:class:`LabNote`) for the edge cases of the current setting.

        Parameters
        ----------
        view : LabView
        """
        s = self.settings
        notes = []
        if not stage_moves(view.analysis_uncompensated, s.amplitude_m):
            moved = 1e3 * float(view.analysis_uncompensated.amplitude[1])
            notes.append(LabNote("warning", (
                f"The stage does not move: friction exceeds the drive (F_c = {s.coulomb_a:g} A; the output's "
                f"fundamental is {moved:.3g} mm against the {1e3 * s.amplitude_m:g} mm commanded). "
                "The harmonics and the cost J mean nothing here — lower the friction or raise the amplitude.")))
            return notes
        sig_off = np.nonzero(view.analysis_uncompensated.significant[2:])[0]
        if s.coulomb_a == 0.0:
            notes.append(LabNote("info", "No friction (F_c = 0): the loop is linear, there are no harmonics "
                                         "to remove, and any FF > 0 creates them."))
        elif sig_off.size == 0:
            notes.append(LabNote("warning", (
                f"Even without feedforward no harmonic is significant at η = {s.eta:g} "
                f"with {view.analysis_uncompensated.n_periods} periods: J is 0 everywhere "
                "and the cost cannot guide the tuning. Lower η or add periods.")))
        elif not view.significant:
            notes.append(LabNote("info", (
                f"J = 0 at FF = {view.ff_gain:.2f} A: no harmonic k ≥ 2 is significant at η = {s.eta:g} — "
                "the output is indistinguishable from a sinusoid at this noise level, which is what "
                "the tuning aims for.")))
        best = view.ff_best_on_curve
        if best is not None and s.coulomb_a > 0 and view.ff_gain > 1.5 * best + 0.2:
            notes.append(LabNote("warning", (
                f"Over-compensation: FF = {view.ff_gain:.2f} A is well past the optimum "
                f"(about {best:.2f} A); the feedforward now makes the harmonics itself.")))
        m = view.compensated.metrics()
        if s.noise_m > 0 and s.derivative_cutoff_hz is None and m.peak_current_a > 20:
            notes.append(LabNote("warning", (
                f"The unfiltered D term turns ±{1e3 * s.noise_m:g} mm of noise into "
                f"{m.peak_current_a:.0f} A peaks (RMS {m.rms_current_a:.1f} A); try the derivative filter.")))
        return notes

    def tune(self, progress=None):
        """Run :func:`~shaketable_lab.tuning.tune_feedforward` on the current setting.

        Parameters
        ----------
        progress : callable or None
            Called as ``progress(runs_done, runs_planned)``.
        """
        s = self.settings
        return tune_feedforward(ff_max=s.ff_max, harmonics=s.harmonics, eta=s.eta,
                                progress=progress, **s.simulation_kwargs())


def format_cost(value: float) -> str:
    """J for the tables and messages: three significant digits, ∞ for a stage that does not move.

    Parameters
    ----------
    value : float
        The cost J.

    Examples
    --------
    >>> format_cost(0.01234), format_cost(float("inf"))
    ('0.0123', '∞')
    """
    if not math.isfinite(value):
        return "∞"
    return f"{value:.3g}"
