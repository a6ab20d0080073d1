"""The HOSIDF analysis of a measured record and the checks where its numbers would lie.

:func:`analyze_measurement` runs the analysis of :mod:`~shaketable_lab.hosidf` (the DFT when
fs/f0 is whole, else the least-squares fit) and warns of a drift of the output, an f0 that
differs from the input's own frequency, an input that is not a clean sinusoid and current
saturation; :class:`MeasuredAnalysis` holds the result.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.hosidf.least_squares import (_robust_noise, estimate_frequency,
                                                 harmonic_least_squares, sine_fit)
from shaketable_lab.measurements.record import Measurement

if TYPE_CHECKING:  # annotations only (hosidf is imported on use)
    from shaketable_lab.hosidf import HarmonicAnalysis

__all__ = ["MeasuredAnalysis", "analyze_measurement", "LENGTH_UNITS", "length_unit", "steady_state",
           "MAX_GAP_PERIODS"]

LENGTH_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "μm": 1e-6,
                "nm": 1e-9, "in": 0.0254}
"""Length units a units row or a column name may give, with their factor to metres."""

_NAME_UNIT = re.compile(r"(?:[_ ]|\s*[\(\[])(m|cm|mm|um|µm|μm|nm|in)[\)\]]?\s*$", re.IGNORECASE)
MAX_GAP_PERIODS = 0.01
"""Longest interpolated gap accepted by default, periods of f0 (1 %: a chord across 1 % of a
period departs from the 10th harmonic by at most (2π·10·0.01)²/8 ≈ 5 % of it, locally)."""

H1_RANGE = (0.2, 5.0)
"""|H_1| of a position over a position outside this range is warned about (a unit mix-up)."""


STEADY_RATIO = 4.5
"""A first analysed period whose harmonics lie farther than this many late-period standard
deviations from the late periods' mean (and more than :data:`STEADY_FLOOR` of the fundamental
away) is still settling. Measured on 280 steady simulated records (the paper's loop, ±10 µm
and ±0.1 mm of noise, FF 0 and 2 A, 12 s, distinct seeds): the largest such distance was 3.55,
the 99th percentile 3.05."""
SETTLED_RATIO = 0.3
"""The distance a transient's decay is extrapolated down to when the periods to skip are
suggested (well inside the scatter, so that it no longer biases the HOSIDFs)."""
STEADY_FLOOR = 1e-6


def _settling(Y, fundamental):
    """Per period: how far its harmonics (k >= 1) lie from the steady state of the last half of
    the periods, in the late periods' standard deviations (the largest over two harmonics)."""
    N = Y.shape[0]
    late = Y[N - max(N // 2, 3):]
    ref = late.mean(axis=0)
    sd = late.std(axis=0, ddof=1) + STEADY_FLOOR * fundamental
    ratio = np.abs(Y - ref) / sd
    # the second largest over the harmonics: one harmonic alone beyond the limit is noise's tail
    return np.sort(ratio, axis=1)[:, -2] if Y.shape[1] >= 2 else ratio[:, 0]


def steady_state(output_periods, fundamental: float):
    """Whether the first analysed periods have settled to the state of the later ones.

    A transient (an offset decaying, a table warming up) shows as early periods whose
    harmonics lie far from the later periods' mean, measured in the later periods' own scatter.

    Parameters
    ----------
    output_periods : numpy.ndarray
        Per-period spectra, shape (N, K+1).
    fundamental : float
        |Y_1|, for the floor below which a difference is round-off.

    Returns
    -------
    tuple
        ``(steady, how far the first period lies in late standard deviations, periods to skip
        further)``; the last is None when even the first half of the window has not settled.
    """
    Yn = np.asarray(output_periods)[:, 1:]
    if Yn.shape[0] < 6 or Yn.shape[1] < 2:
        return True, 0.0, 0
    ratio = _settling(Yn, fundamental)
    first = float(ratio[0])
    if first <= STEADY_RATIO:
        return True, first, 0
    # the transient decays about geometrically: fit its decay over the periods still above the
    # scatter and extrapolate it down to SETTLED_RATIO
    above = np.nonzero(ratio > 2.0)[0]
    run = above[: int(np.argmax(np.diff(np.r_[above, above[-1] + 2]) > 1)) + 1]
    if run.size >= 2:
        slope, intercept = np.polyfit(run, np.log(ratio[run]), 1)
    else:
        slope, intercept = -np.log(STEADY_RATIO), np.log(first)
    if slope >= 0:
        return False, first, None
    extra = int(np.ceil((np.log(SETTLED_RATIO) - intercept) / slope))
    if Yn.shape[0] - extra < 6:
        return False, first, None
    return False, first, max(extra, 1)


def length_unit(measurement: Measurement, column: str):
    """The length unit of a column, from the units row or the name (``pos_mm``, ``y [mm]``).

    Parameters
    ----------
    measurement : Measurement
    column : str
        A resolved column name.

    Returns
    -------
    tuple
        ``(unit, factor to metres, where it was found)``, or ``(None, 1.0, None)``.
    """
    unit = (measurement.units or {}).get(column)
    if unit is not None:
        u = unit.strip().strip("[]()").strip()
        key = u if u in LENGTH_UNITS else u.lower()
        if key in LENGTH_UNITS:
            return key, LENGTH_UNITS[key], "units row"
        return None, 1.0, None
    m = _NAME_UNIT.search(column)
    if m:
        key = m.group(1) if m.group(1) in LENGTH_UNITS else m.group(1).lower()
        return key, LENGTH_UNITS[key], "column name"
    return None, 1.0, None


@dataclass(frozen=True, eq=False)
class MeasuredAnalysis:
    """The HOSIDF analysis of a measured record with what could make its numbers lie.

    Attributes
    ----------
    analysis : HarmonicAnalysis
        Per-period spectra and the test (output scaled by ``scale``).
    measurement : Measurement
        The record read.
    input, output : str
        The signals used.
    estimator : str
        ``"dft"`` (whole samples per period) or ``"least-squares"``.
    method : str
        The cost (``paper``, ``sum``, ``distortion``).
    cost : float
        J.
    in_cost : tuple of int
        Harmonics that entered J.
    f0_estimated_hz : float
        Frequency of the input column, Hz.
    f0_resolution_hz : float
        Mismatch the record resolves, Hz: three standard deviations of the
        frequency estimate (Cramér–Rao bound for the input's noise), at least a
        slip of 1e-4 cycle over the analysed window.
    input_dc, input_amplitude : float
        DC and amplitude of the input, input units.
    input_distortion : float
        Deviation of the input from a sinusoid beyond its noise, relative to its amplitude.
    drift_m_s : float
        Slope of the output's per-period mean, output units per s (m/s for a position).
    saturation_fraction : float or None
        Fraction of the samples at the current limit (None without a current column and a limit).
    t_start_s : float
        Start of the analysed window, s.
    samples_used : int
        Samples in the analysed window.
    detrended : bool
        Whether a linear trend was removed from the output.
    scaling : dict
        For ``"input"`` and ``"output"``: the column's ``unit``, the ``factor`` applied and
        where it came from (``"units row"``, ``"column name"``, an option, or ``"none"``).
    warnings : tuple of dict
        ``{"kind", "message"}`` for each warning.
    """

    analysis: HarmonicAnalysis
    measurement: Measurement
    input: str
    output: str
    estimator: str
    method: str
    cost: float
    in_cost: tuple[int, ...]
    f0_estimated_hz: float
    f0_resolution_hz: float
    input_dc: float
    input_amplitude: float
    input_distortion: float
    drift_m_s: float
    saturation_fraction: float | None
    t_start_s: float
    samples_used: int
    detrended: bool
    warnings: tuple[dict[str, str], ...]
    scaling: dict[str, dict[str, object]] = field(default_factory=dict)

    def as_dict(self) -> dict:
        """JSON-ready summary (the keys of ``shaketable-lab analyze --json``)."""
        a, m = self.analysis, self.measurement
        amp = a.amplitude
        rows = a.harmonics_table()
        for row in rows:
            rel = float(amp[row["k"]] / amp[1]) if amp[1] > 0 else None
            row["relative"] = rel
            row["dbc"] = float(20 * np.log10(rel)) if rel else None
            row["in_cost"] = row["k"] in self.in_cost
        noise = float(np.sqrt(a.average_variance))
        return {
            "file": m.path, "format": m.format, "input": self.input, "output": self.output,
            "f0": a.f0_hz, "fs": m.fs_hz, "f0_hz": a.f0_hz, "fs_hz": m.fs_hz,
            "f0_estimated_hz": self.f0_estimated_hz, "f0_resolution_hz": self.f0_resolution_hz,
            "estimator": self.estimator, "method": self.method,
            "periods": a.n_periods, "eta": a.eta, "threshold": a.threshold,
            "window": {"t_start_s": self.t_start_s, "periods": a.n_periods,
                       "samples": self.samples_used, "duration_s": a.n_periods / a.f0_hz},
            "timing": {"time_column": m.time_column, "time_unit": m.time_unit,
                       "jitter_periods": m.jitter, "gaps_filled": m.gaps_filled,
                       "longest_gap_samples": m.longest_gap,
                       "duplicates_removed": m.duplicates_removed, "notes": list(m.notes)},
            "dc": float(a.Y[0].real), "input_dc": self.input_dc,
            "input_amplitude": self.input_amplitude, "input_distortion": self.input_distortion,
            "noise_floor": noise, "drift_m_s": self.drift_m_s, "detrended": self.detrended,
            "saturation_fraction": self.saturation_fraction,
            "harmonics": rows, "cost": self.cost, "harmonics_in_cost": list(self.in_cost),
            "n_harmonics_in_cost": len(self.in_cost),
            "warnings": [dict(w) for w in self.warnings],
            "scaling": {k: dict(v) for k, v in self.scaling.items()},
            "units": {"f0_hz": "Hz", "fs_hz": "Hz", "f0_estimated_hz": "Hz", "t_start_s": "s",
                      "duration_s": "s", "amplitude": "output units (m)",
                      "dc": "output units (m)", "noise_floor": "output units (m)",
                      "drift_m_s": "output units per s (m/s)", "H_magnitude": "output/input^k",
                      "phase_deg": "degree", "dbc": "dB relative to the fundamental",
                      "relative": "|Y_k|/|Y_1|", "jitter_periods": "sample periods",
                      "saturation_fraction": "fraction of the samples"},
        }


def analyze_measurement(measurement: Measurement, *, f0_hz: float, input: str = "r",
                        output: str = "y", harmonics: int = 10, skip_periods: int = 1,
                        eta: float = 0.95, method: str = "paper", scale: float = 1.0,
                        detrend: str | None = None, current: str | None = None,
                        current_limit_a: float | None = None, input_scale: float | None = None,
                        output_scale: float | None = None,
                        max_gap_periods: float = MAX_GAP_PERIODS) -> MeasuredAnalysis:
    """HOSIDFs, cost and warnings of a measured record.

    Parameters
    ----------
    measurement : Measurement
        From :func:`read_measurement`.
    f0_hz : float
        Excitation frequency, Hz (any fs/f0: the least-squares fit runs when it is not whole).
    input, output : str
        Signals by name, label or position.
    harmonics : int
        Highest harmonic K.
    skip_periods : int
        Transient periods dropped.
    eta : float
        Confidence level of Eq. 8.
    method : str
        Cost: ``paper`` (Eq. 7), ``sum`` or ``distortion``.
    scale : float
        Factor applied to the output (for example 1e-3 for a position in mm); the same as
        ``output_scale`` (give one of the two).
    input_scale, output_scale : float or None
        Factors applied to the input and to the output. Default: the column's length unit
        from the units row or its name (``mm`` gives 1e-3, :func:`length_unit`), else 1.
    max_gap_periods : float
        Longest gap the reader may have filled by interpolation, in periods of f0 (default
        :data:`MAX_GAP_PERIODS`): a longer straight line across the record replaces its
        harmonics (a 2 s gap in a 1 Hz record left ``|Y_k|`` 18–20 % low).
    detrend : str or None
        ``"linear"`` removes a straight line from the output first.
    current : str or None
        Current column for the saturation check (made only with ``current_limit_a``).
    current_limit_a : float or None
        Amplifier limit, A: the share of the samples at it is reported and warned about.

    Returns
    -------
    MeasuredAnalysis

    Raises
    ------
    ValueError
        For a missing column, too short a record, K beyond Nyquist, a bad
        option, a constant input, or a stage that does not move: an output without a
        fundamental (:func:`~shaketable_lab.hosidf.check_fundamental`) or one whose fundamental
        is below ``MIN_MOTION_RATIO`` (10⁻³) of the input's (a position over a position).
    TypeError
        For a ``measurement`` or ``method`` of the wrong type.
    """
    from shaketable_lab.hosidf import (DEFAULT_FLOOR_RATIO, MIN_MOTION_RATIO, HarmonicAnalysis,
                                       analyze_harmonics, check_fundamental)
    from shaketable_lab.tuning.costs import _check_method, hosidf_cost

    m = measurement
    f0_hz = _validate.positive("f0_hz", f0_hz)
    eta = _validate.in_open_interval("eta", eta, 0.0, 1.0)
    scale = _validate.finite("scale", scale)
    if scale == 0:
        raise _validate.ParameterError("{0} must not be 0", "scale")
    if not isinstance(measurement, Measurement):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a Measurement (see read_measurement), got {type(measurement).__name__}",
            "measurement")
    max_gap_periods = _validate.nonnegative("max_gap_periods", max_gap_periods)
    if m.longest_gap and m.longest_gap / m.fs_hz > max_gap_periods / f0_hz:
        raise _validate.ParameterError(
            f"{_validate.literal(m.path)}: the longest gap filled by interpolation is "
            f"{m.longest_gap} samples ({m.longest_gap / m.fs_hz:.4g} s, "
            f"{m.longest_gap * f0_hz / m.fs_hz:.3g} periods at f0 = {f0_hz:g} Hz), beyond {{0}} = "
            f"{max_gap_periods:g} periods: a straight line that long replaces the harmonics it "
            "crosses; analyse the record on either side of the gap, or raise {0}",
            "max_gap_periods")
    method = _check_method(method)
    if detrend not in (None, "none", "linear"):
        raise _validate.ParameterError(f"{{0}} must be 'linear' or None, got "
                                       f"{_validate.show(detrend)}", "detrend")
    K = _validate.whole_number("harmonics", harmonics, minimum=2)
    skip_periods = _validate.whole_number("skip_periods", skip_periods)
    fs = m.fs_hz
    if K * f0_hz >= fs / 2:
        raise ValueError(f"harmonics {K} at f0 {f0_hz:g} Hz reaches the Nyquist limit "
                         f"fs/2 = {fs / 2:.6g} Hz of {m.path}: K·f0 must stay below it")
    in_name, out_name = m.resolve(input), m.resolve(output)
    if output_scale is not None and scale != 1.0:
        raise _validate.ParameterError("give one of {0} and {1}, not both", "scale", "output_scale")
    scaling = {}
    for role, name, given, option in (("input", in_name, input_scale, "input_scale"),
                                      ("output", out_name, output_scale if output_scale is not None
                                       else (scale if scale != 1.0 else None),
                                       "output_scale" if output_scale is not None else "scale")):
        unit, factor, source = length_unit(m, name)
        if given is not None:
            given = _validate.finite(option, given)
            if given == 0:
                raise _validate.ParameterError("{0} must not be 0", option)
            factor, source = float(given), option
        scaling[role] = {"column": name, "unit": unit, "factor": float(factor),
                         "from": source or "none"}
    u = m.columns[in_name] if scaling["input"]["factor"] == 1.0 else \
        m.columns[in_name] * scaling["input"]["factor"]
    scale = scaling["output"]["factor"]
    y = m.columns[out_name] if scale == 1.0 else m.columns[out_name] * scale
    for name, column, values in (("input", in_name, u), ("output", out_name, y)):
        peak = float(np.max(np.abs(values))) if values.size else 0.0
        if not peak <= 1e150:  # squares (variances, least squares) must stay finite
            raise _validate.ParameterError(
                f"{_validate.literal(m.path)}: the {name} column "
                f"{_validate.literal(repr(column))} reaches {peak:.3g}"
                f"{' after {0} = ' + format(scale, 'g') if name == 'output' else ''}, beyond "
                "1e150: its squares would overflow", "scale")
    t = m.t_s
    found = []

    def warn(kind, message):
        found.append({"kind": kind, "message": message})

    ratio = fs / f0_hz
    T0 = 1.0 / f0_hz
    n_total = (t[-1] - t[0] + 1.0 / fs) / T0
    N = int(np.floor(n_total + 1e-9)) - skip_periods
    # whole samples per period: the DFT on P = round(fs/f0) may slip by at most 0.01 sample over
    # the whole record, else (e.g. fs/f0 = 3333.33) the least-squares fit runs instead
    whole = _validate.samples_per_period(fs, f0_hz, n_total) is not None
    if N < 2:
        raise ValueError(f"{m.path}: at least 2 whole periods are needed after skipping "
                         f"{skip_periods}; the record holds {n_total:.3g} periods of {T0:.6g} s")
    t_start = float(t[0] + skip_periods * T0)
    # drift: slope of the per-period output mean over the analysed window
    edges = np.searchsorted(t, t_start + T0 * np.arange(N + 1) - 0.5 / fs)
    means = np.array([y[edges[p]:edges[p + 1]].mean() for p in range(N)])
    centres = t_start + T0 * (np.arange(N) + 0.5)
    drift = float(np.polyfit(centres, means, 1)[0]) if N >= 2 else 0.0
    detrended = detrend == "linear"
    if detrended:  # the line is fitted together with the harmonics, so they do not bias it
        sel = slice(edges[0], edges[-1])
        ts = t[sel] - t_start
        ph = 2 * np.pi * f0_hz * np.outer(ts, np.arange(1, K + 1))
        A = np.column_stack([np.ones(ts.size), ts, np.cos(ph), np.sin(ph)])
        slope = np.linalg.lstsq(A, y[sel], rcond=None)[0][1]
        y = y - slope * (t - t_start)
    # the input: its own frequency, DC, distortion beyond noise
    sel = slice(edges[0], edges[-1])
    span_in = float(np.ptp(u[sel])) if edges[-1] > edges[0] else 0.0
    if not span_in > 1e-12 * max(float(np.max(np.abs(u[sel]))), np.finfo(float).tiny):
        raise ValueError(f"{m.path}: the input column {in_name!r} is constant "
                         f"({float(u[sel][0]) if edges[-1] > edges[0] else 0.0:.6g}) over the "
                         "analysed window: it has no component at f0, so no HOSIDF can be "
                         "computed; is it the excitation?")
    f_est, amp_in, dc_in = estimate_frequency(u[sel], fs)
    duration = N * T0
    n_sel = edges[-1] - edges[0]
    _, resid = sine_fit(u[sel], 2 * np.pi * f_est / fs, residual=True)
    noise_in = _robust_noise(resid)
    # what the record resolves: 3 sigma of the Cramer-Rao bound, or a 1e-4 cycle slip
    crlb = np.sqrt(24.0) * noise_in / (2 * np.pi * max(amp_in, 1e-300) * duration * np.sqrt(n_sel))
    resolution = float(max(3 * crlb, 1e-4 / duration, 1e-9 * f0_hz))
    excess = np.sqrt(max(float(np.dot(resid, resid)) / resid.size - noise_in ** 2, 0.0))
    del resid
    distortion = float(excess / (amp_in / np.sqrt(2))) if amp_in > 0 else float("inf")
    if distortion > 0.01:
        # a distorted input's frequency estimate is no evidence of a wrong --f0 (following it
        # moved J by 15 %): name the causes a record can have instead
        cause = (f"{m.gaps_filled} of its samples were filled by interpolation, the likely cause"
                 if m.gaps_filled else "a fade-in, a gap, a transient or a reference that is "
                 "not a sine (a triangle) gives this")
        warn("input_not_sinusoid", f"column {in_name!r}: the input is not a clean sinusoid at "
             f"f0: it deviates from its best sine by {100 * distortion:.3g} % (RMS, beyond its "
             f"noise; limit 1 %): {cause}; is the input column the excitation?")
    elif abs(f_est - f0_hz) > resolution:
        warn("f0_mismatch", f"the input column {in_name!r} oscillates at {f_est:.6g} Hz, not at "
             f"--f0 {f0_hz:g} Hz: the difference exceeds what {duration:.4g} s resolve "
             f"({resolution:.2g} Hz); the harmonic bins leak")
    # saturation
    sat = None
    if current is not None and current_limit_a is None:
        m.column(current)  # a wrong name is still an error
    if current is not None and current_limit_a is not None:
        # without the amplifier's limit nothing can be said: max|i| is reached by every record
        # (it warned on every clean one), and a flat top is what a logger's rounding gives too
        i = m.column(current)
        limit = _validate.positive("current_limit_a", current_limit_a)
        sat = float(np.mean(np.abs(i) >= limit * (1 - 1e-6)))
        if sat > 0:
            warn("saturation", f"the current {current!r} sits at the limit ±{limit:g} A in "
                 f"{100 * sat:.3g} % of the samples: the loop was not linear there")
    # the analysis
    if whole:
        P = int(round(ratio))
        fs_grid = P * f0_hz
        start = int(round((t_start - t[0]) * fs))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            analysis = analyze_harmonics(u[start:start + N * P], y[start:start + N * P],
                                         fs_hz=fs_grid, f0_hz=f0_hz, harmonics=K,
                                         skip_periods=0, eta=eta, t0_s=float(t[start]),
                                         check_input=False, require_fundamental=False)
        estimator, used = "dft", N * P
    else:
        if N < 2:  # pragma: no cover - checked above
            raise ValueError("at least 2 periods are needed")
        bins = harmonic_least_squares(np.vstack([u, y]), t, f0_hz=f0_hz, harmonics=K,
                                      t_start_s=t_start, n_periods=N)
        analysis = HarmonicAnalysis(f0_hz, fs, np.arange(K + 1), N, eta, DEFAULT_FLOOR_RATIO,
                                    bins[0], bins[1])
        estimator, used = "least-squares", int(edges[-1] - edges[0])
    # no fundamental, or one below MIN_MOTION_RATIO of the input's: the stage does not move
    check_fundamental(analysis, name=f"{m.path}: the output column {out_name!r}",
                      reference_ratio=MIN_MOTION_RATIO)
    u1, y1 = float(np.abs(analysis.U[1])), float(analysis.amplitude[1])
    steady, how_far, extra = steady_state(analysis.output_periods, y1)
    if not steady:
        where = (f"skip {skip_periods + extra} periods (--skip-periods {skip_periods + extra}), "
                 f"which leaves {N - extra} settled ones" if extra is not None else
                 "the record is too short for it to settle: record longer, or start later")
        warn("not_steady", f"the record is not in steady state: the harmonics of {out_name!r} in "
             f"the first analysed period lie {how_far:.3g} standard deviations from those of the "
             f"later periods (a transient still settling); {where}")
    h1 = y1 / u1 if u1 > 0 else float("inf")
    if not H1_RANGE[0] <= h1 <= H1_RANGE[1]:
        units = {r: scaling[r]["unit"] or "no unit given" for r in ("input", "output")}
        warn("units", f"|H_1| = {h1:.4g}: the output {out_name!r} ({units['output']}, ×"
             f"{scaling['output']['factor']:g}) over the input {in_name!r} ({units['input']}, ×"
             f"{scaling['input']['factor']:g}); a table tracking its reference gives about 1, so "
             "the two are probably not in the same unit: give a units row or --input-scale / "
             "--output-scale")
    cost = float(hosidf_cost(analysis, method=method))
    if method == "paper":
        in_cost = tuple(int(k) for k in np.nonzero(analysis.significant[2:])[0] + 2)
    else:
        in_cost = tuple(range(2, K + 1))
    # drift leaks s·T0/(π k) into harmonic k; warn when that beats the noise floor at k = 2
    leak = abs(drift) / (2 * np.pi * f0_hz)
    floor = float(np.sqrt(analysis.average_variance))
    if not detrended and leak > 3 * floor and leak > 1e-5 * float(analysis.amplitude[1]):
        warn("drift", f"the output {out_name!r} drifts by {drift:.3g} m/s (its mean moves "
             f"{drift * duration:.3g} m over the window): that leaks {leak:.3g} m into H_2 and "
             "less into higher harmonics; remove it with --detrend linear")
    return MeasuredAnalysis(analysis, m, in_name, out_name, estimator, method, cost, in_cost,
                            f_est, resolution, dc_in, amp_in, distortion, drift, sat, t_start,
                            used, detrended, tuple(found), scaling)
