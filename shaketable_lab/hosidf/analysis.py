"""HOSIDFs and their noise statistics from a record (Eq. 2–6), and the η-significance F-test (Eq. 8).

:class:`HarmonicAnalysis` holds the per-period spectra and derives the mean
(Eq. 3), the variance of the mean (Eq. 4), the floor and spread (Eq. 5–6),
the significance mask (Eq. 8, threshold :func:`f_critical`) and the
HOSIDFs :math:`H_k = Y(k\\omega_0)/U(\\omega_0)^k`;
:func:`analyze_harmonics` builds one from input and output samples,
:func:`analyze_simulation` from a simulation result.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import special  # the F distribution without scipy.stats' 1 s import

from shaketable_lab import _validate
from shaketable_lab.hosidf.spectra import cut_periods, single_sided_spectra

__all__ = ["DEFAULT_FLOOR_RATIO", "MIN_MOTION_RATIO", "NotASinusoidWarning", "f_critical",
           "HarmonicAnalysis", "check_fundamental", "analyze_harmonics", "analyze_simulation"]


DEFAULT_FLOOR_RATIO = 1e-9
"""Numerical floor ε of the significance test (relative to the fundamental)."""


def _frozen(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a

class NotASinusoidWarning(UserWarning):
    """The chosen input column is not a clean sinusoid at f0."""

def f_critical(eta: float, n_periods: int) -> float:
    """The threshold :math:`F^{\\eta}_{2,2(N-1)}` of Eq. 8.

    Parameters
    ----------
    eta : float
        Confidence level in (0, 1).
    n_periods : int
        N >= 2, the number of periods averaged.

    Examples
    --------
    >>> round(f_critical(0.95, 9), 3)
    3.634
    """
    eta = _validate.in_open_interval("eta", eta, 0.0, 1.0)
    n_periods = _validate.whole_number("n_periods", n_periods, minimum=2)
    return float(special.fdtri(2, 2 * (n_periods - 1), eta))
@dataclass(frozen=True, eq=False)
class HarmonicAnalysis:
    """HOSIDFs and noise statistics of one record (or a batch of records).

    Arrays may carry leading batch axes; the last axis is the harmonic
    number k = 0…K.  Derived quantities (means, variances, the test) are
    computed once on first access and returned read-only.

    Attributes
    ----------
    f0_hz, fs_hz : float
        Excitation and sample rates, Hz.
    k : numpy.ndarray
        Harmonic numbers 0…K.
    n_periods : int
        N, the number of periods analysed.
    eta : float
        Confidence level of the test.
    floor_ratio : float
        ε of the numerical floor.
    input_periods, output_periods : numpy.ndarray
        Per-period single-sided spectra U_n(kω0), Y_n(kω0), shape (..., N, K+1).
    """

    f0_hz: float
    fs_hz: float
    k: np.ndarray
    n_periods: int
    eta: float
    floor_ratio: float
    input_periods: np.ndarray
    output_periods: np.ndarray

    def __post_init__(self):
        # H_k divides by U_1^k: refuse a K whose power leaves float64's range (it printed inf)
        u1 = np.abs(self.U[..., 1])  # the cached mean spectrum, computed once here
        K = int(np.max(self.k))
        with np.errstate(divide="ignore"):
            log_power = K * np.log10(u1[u1 > 0]) if np.any(u1 > 0) else np.zeros(1)
        if log_power.size and (np.min(log_power) < -_POWER_LIMIT or np.max(log_power) > _POWER_LIMIT):
            worst = float(u1[u1 > 0].min() if np.min(log_power) < -_POWER_LIMIT else u1.max())
            k_max = int(_POWER_LIMIT / abs(math.log10(worst))) if worst != 1.0 else K
            raise _validate.ParameterError(
                f"{{0}} = {K}: H_k = Y_k/U_1^k needs |U_1|^{K} = {worst:.3g}^{K}, beyond "
                f"float64's range (10^±{_POWER_LIMIT}); at most {{0}} = {k_max} for this input "
                "(or give the input in a unit where its fundamental is nearer 1)", "harmonics")

    @cached_property
    def U(self) -> np.ndarray:
        """Mean input spectrum :math:`\\bar U(k\\omega_0)` (Eq. 3 applied to u)."""
        return _frozen(self.input_periods.mean(axis=-2))

    @cached_property
    def Y(self) -> np.ndarray:
        """Mean output spectrum :math:`\\bar Y(k\\omega_0)` (Eq. 3)."""
        return _frozen(self.output_periods.mean(axis=-2))

    @property
    def amplitude(self) -> np.ndarray:
        """Single-sided amplitude :math:`|\\bar Y(k\\omega_0)|` in output units."""
        return np.abs(self.Y)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase of :math:`\\bar Y(k\\omega_0)`, degrees, referred to t = 0."""
        return np.degrees(np.angle(self.Y))

    @cached_property
    def variance(self) -> np.ndarray:
        """Variance of the mean :math:`\\sigma^2_{\\bar Y}(k\\omega_0)` (Eq. 4)."""
        N = self.n_periods
        dev = self.output_periods - self.Y[..., None, :]
        return _frozen(np.sum(np.abs(dev) ** 2, axis=-2) / (N * N - N))

    @property
    def average_variance(self) -> np.ndarray:
        """Average variance over k = 2…K (Eq. 5, as read in the module notes)."""
        return self.variance[..., 2:].mean(axis=-1)

    @property
    def variance_spread(self) -> np.ndarray:
        """Spread δ² of σ over k = 2…K around :math:`\\sqrt{\\text{Eq. 5}}` (Eq. 6)."""
        sigma = np.sqrt(self.variance[..., 2:])
        return np.mean((sigma - np.sqrt(self.average_variance)[..., None]) ** 2, axis=-1)

    @cached_property
    def snr(self) -> np.ndarray:
        """Left side of Eq. 8, :math:`|\\bar Y|^2/\\sigma^2_{\\bar Y}` (inf for zero variance)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return _frozen(np.abs(self.Y) ** 2 / self.variance)

    @cached_property
    def threshold(self) -> float:
        """:math:`F^{\\eta}_{2,2(N-1)}`, the right side of Eq. 8."""
        return f_critical(self.eta, self.n_periods)

    @cached_property
    def significant(self) -> np.ndarray:
        """Boolean mask of the η-significant harmonics (Eq. 8 and the floor; DC never)."""
        amp = self.amplitude
        above_floor = amp > self.floor_ratio * amp[..., 1:2]
        with np.errstate(invalid="ignore"):
            passed = (self.snr > self.threshold) & above_floor
        passed[..., 0] = False
        return _frozen(passed)

    @cached_property
    def fundamental_detected(self) -> np.ndarray:
        """Whether the output has a fundamental at all (per record; the one no-motion check).

        ``True`` where :math:`\\bar Y(\\omega_0)` passes Eq. 8 (its SNR above
        the threshold) and stands above round-off: :math:`|\\bar Y(\\omega_0)|`
        greater than ``max(floor_ratio, 1e-12)`` times the largest bin
        :math:`|\\bar Y(k\\omega_0)|`, DC included.  ``False`` for a table that
        does not move (an output that is zero, constant, or noise only), whose
        harmonics relative to the fundamental would be meaningless; see
        :func:`check_fundamental`.
        """
        amp = self.amplitude
        scale = amp.max(axis=-1)
        with np.errstate(invalid="ignore"):
            passed = (self.snr[..., 1] > self.threshold) & (
                amp[..., 1] > max(self.floor_ratio, _ROUNDOFF_RATIO) * scale)
        return _frozen(np.asarray(passed & (amp[..., 1] > 0)))

    @cached_property
    def H(self) -> np.ndarray:
        """HOSIDFs :math:`H_k = \\bar Y(k\\omega_0)/\\bar U(\\omega_0)^k`, units output/input^k."""
        return _frozen(self.Y / self.U[..., 1:2] ** self.k)

    def harmonics_table(self) -> list[dict]:
        """One dict per harmonic k >= 1 (the rows of the command line's ``analyze``)."""
        if self.Y.ndim != 1:
            raise ValueError("harmonics_table needs a single record, not a batch")
        H, snr, sig = self.H, self.snr, self.significant
        rows = []
        for k in self.k[1:]:
            rows.append({
                "k": int(k),
                "amplitude": float(self.amplitude[k]),
                "phase_deg": float(self.phase_deg[k]),
                "H_magnitude": float(abs(H[k])),
                "H_phase_deg": float(np.degrees(np.angle(H[k]))),
                "snr": float(snr[k]) if np.isfinite(snr[k]) else None,
                "significant": bool(sig[k]),
            })
        return rows


def check_fundamental(analysis: HarmonicAnalysis, *, name: str = "the output y",
                      reference_ratio: float | None = None) -> None:
    """Refuse a record whose output has no fundamental: the table does not move.

    The one degenerate-signal check of the package (analysis, tuning,
    measured records and the lab call it): without a fundamental every
    harmonic ratio, every cost and every HOSIDF is meaningless, so a number
    must not be reported.

    Parameters
    ----------
    analysis : HarmonicAnalysis
        One record (no batch axis).
    name : str
        The output, for the message (``"the output column 'y'"``, say).
    reference_ratio : float or None
        Also refuse when :math:`|\\bar Y(\\omega_0)| <` ``reference_ratio`` ·
        :math:`|\\bar U(\\omega_0)|` — for an output in the input's units (the
        table's position against its reference), where the stage follows
        less than that fraction of the command.  ``None``: no such check.

    Raises
    ------
    ValueError
        Saying that the stage does not move, with :math:`|\\bar Y(\\omega_0)|`
        and what it was compared with.
    """
    if not isinstance(analysis, HarmonicAnalysis):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a HarmonicAnalysis, got {type(analysis).__name__}", "analysis")
    if analysis.Y.ndim != 1:
        raise _validate.ParameterError("{0} must be a single record, not a batch", "analysis")
    y1 = float(analysis.amplitude[1])
    u1 = float(np.abs(analysis.U[1]))
    if not bool(analysis.fundamental_detected):
        floor = float(np.sqrt(analysis.variance[1] * analysis.threshold))
        raise ValueError(
            f"{name} has no fundamental at f0 = {analysis.f0_hz:g} Hz "
            f"(|Y_1| = {y1:.3g}, detection threshold {floor:.3g}, largest bin "
            f"{float(analysis.amplitude.max()):.3g}): the stage does not move (is the friction "
            "beyond what the drive can give, or the output column constant?); no HOSIDF or "
            "cost can be computed")
    if reference_ratio is not None and y1 < reference_ratio * u1:
        raise ValueError(
            f"{name} hardly moves: |Y_1| = {y1:.3g} is {100 * y1 / u1:.3g} % of the "
            f"reference's |U_1| = {u1:.3g} (below {100 * reference_ratio:g} %): the stage does "
            "not move (friction exceeds the drive, or the output is not the position in the "
            "reference's unit), and no HOSIDF or cost would mean anything")


_POWER_LIMIT = 300
"""|log10 |U_1|^K| beyond which H_k = Y_k/U_1^k is refused (float64 reaches about 10^±308)."""

_LARGEST_VALUE = 1e150
"""Largest magnitude of a record's samples: squares of the bins must stay in float64's range."""

_ROUNDOFF_RATIO = 1e-12
"""Bins below this fraction of a record's largest bin are round-off, not signal."""

MIN_MOTION_RATIO = 1e-3
"""A stage that follows less than this fraction of its reference's fundamental counts as not moving."""


def _check_input_has_fundamental(U: np.ndarray, name: str = "u") -> None:
    fundamental = np.abs(U[..., 1])
    scale = np.abs(U).max(axis=-1)
    if np.any(~(fundamental > _ROUNDOFF_RATIO * scale)) or np.any(fundamental == 0):
        raise _validate.ParameterError(
            f"{{0}} has no component at f0 (|U_1| = {float(np.min(fundamental)):.3g}): a constant "
            "or zero input cannot excite the system, and H_k = Y_k/U_1^k is undefined", name)


def _check_input_is_sinusoid(U: np.ndarray, tolerance: float = 0.01) -> None:
    fundamental = np.abs(U[..., 1])
    rest = np.sqrt(np.abs(U[..., 0]) ** 2 + np.sum(np.abs(U[..., 2:]) ** 2, axis=-1))
    if np.any(rest > tolerance * fundamental):
        ratio = float(np.max(rest / np.maximum(fundamental, np.finfo(float).tiny)))
        warnings.warn(f"the input is not a clean sinusoid at f0: its DC and harmonic content is "
                      f"{100 * ratio:.3g} % of the fundamental (limit {100 * tolerance:g} %); "
                      "is the input column the excitation?", NotASinusoidWarning, stacklevel=3)


def analyze_harmonics(u, y, *, fs_hz: float, f0_hz: float, harmonics: int = 10,
                      skip_periods: int = 1, eta: float = 0.95,
                      floor_ratio: float = DEFAULT_FLOOR_RATIO, t0_s: float = 0.0,
                      check_input: bool = True,
                      require_fundamental: bool = True) -> HarmonicAnalysis:
    """Estimate HOSIDFs and their statistics from input and output records.

    Parameters
    ----------
    u : array_like, shape (n,)
        Input samples (for the shake table: the reference r).
    y : array_like, shape (..., n)
        Output samples (the measured position y); leading axes form a batch.
    fs_hz : float
        Sample rate, Hz; a whole multiple of ``f0_hz``.
    f0_hz : float
        Excitation frequency, Hz.
    harmonics : int
        Highest harmonic K, 2 <= K < fs/(2 f0).
    skip_periods : int
        Transient periods dropped at the start (default 1).
    eta : float
        Confidence level of Eq. 8, in (0, 1) (default 0.95).
    floor_ratio : float
        Numerical floor ε (>= 0): harmonics below ε times the fundamental are not significant.
    t0_s : float
        Time of the first sample, s (phases are referred to t = 0).
    check_input : bool
        Warn (:class:`NotASinusoidWarning`) when u is not a clean sinusoid.
    require_fundamental : bool
        Refuse an output without a fundamental (default ``True``): a zero,
        constant or noise-only y, a table that does not move, whose
        H_k and costs would mean nothing.  ``False`` keeps such records and
        marks them in :attr:`HarmonicAnalysis.fundamental_detected` (for a
        batch of which some runs may not move, such as a tuning grid, or for
        records that are noise by design).

    Returns
    -------
    HarmonicAnalysis

    Raises
    ------
    ValueError
        For mismatched or non-finite records, fewer than 2 periods, a
        non-integer fs/f0, K outside 2…fs/(2f0), η outside (0, 1), an
        input without a component at f0 (constant or zero), or (with
        ``require_fundamental``) an output without one.
    TypeError
        For records that are not real numbers (complex, strings) or a
        ``check_input`` or ``require_fundamental`` that is not ``True``/``False``.

    Examples
    --------
    >>> fs, f0 = 1000.0, 10.0
    >>> t = np.arange(1000) / fs
    >>> u = np.cos(2 * np.pi * f0 * t)
    >>> a = analyze_harmonics(u, u**3, fs_hz=fs, f0_hz=f0, harmonics=5)
    >>> np.round(np.abs(a.H[1:4]), 6).tolist()
    [0.75, 0.0, 0.25]
    """
    fs_hz = _validate.positive("fs_hz", fs_hz)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    eta = _validate.in_open_interval("eta", eta, 0.0, 1.0)
    floor_ratio = _validate.nonnegative("floor_ratio", floor_ratio)
    t0_s = _validate.finite("t0_s", t0_s)
    K = _validate.whole_number("harmonics", harmonics, minimum=2)
    if K * f0_hz >= fs_hz / 2.0:
        raise ValueError(f"harmonics = {K} at f0 = {f0_hz:g} Hz reaches the Nyquist limit "
                         f"fs/2 = {fs_hz / 2:g} Hz: K·f0 must stay below it")
    check_input = _validate.boolean("check_input", check_input)
    require_fundamental = _validate.boolean("require_fundamental", require_fundamental)
    u = _validate.real_array("u", u)
    y = _validate.real_array("y", y)
    if u.ndim != 1 or y.shape[-1] != u.size:
        raise _validate.ParameterError(f"{{0}} must be 1-D and {{1}} must end with the same "
                                       f"length; got {u.shape}, {y.shape}", "u", "y")
    for name, arr in (("u", u), ("y", y)):
        peak = float(np.max(np.abs(arr))) if arr.size else 0.0
        if peak > _LARGEST_VALUE:
            raise _validate.ParameterError(
                f"{{0}} holds values up to {peak:.3g}, beyond {_LARGEST_VALUE:g}: their squares "
                "(the variances of Eq. 4) would overflow; rescale the record", name)
    skip_periods = _validate.whole_number("skip_periods", skip_periods)
    P = _validate.whole_multiple("fs_hz", fs_hz, f0_hz, n_periods=u.size * f0_hz / fs_hz)
    N = u.size // P - skip_periods
    if N < 2:
        raise ValueError(f"at least 2 whole periods are needed after skipping {skip_periods}; "
                         f"the record holds {u.size // P} periods of {P} samples")
    up = cut_periods(u, fs_hz, f0_hz, skip_periods)
    yp = cut_periods(y, fs_hz, f0_hz, skip_periods)
    kw = dict(fs_hz=fs_hz, f0_hz=f0_hz, first_period=skip_periods, t0_s=t0_s)
    U = single_sided_spectra(up, K, **kw)
    Y = single_sided_spectra(yp, K, **kw)
    _check_input_has_fundamental(U.mean(axis=-2))
    if check_input:
        _check_input_is_sinusoid(U.mean(axis=-2))
    analysis = HarmonicAnalysis(f0_hz, fs_hz, np.arange(K + 1), N, eta, floor_ratio, U, Y)
    if require_fundamental:
        _require_fundamental(analysis)
    return analysis


def _require_fundamental(analysis: HarmonicAnalysis) -> None:
    """`check_fundamental` on a record, or on the first record of a batch that has none."""
    detected = np.asarray(analysis.fundamental_detected)
    if bool(np.all(detected)):
        return
    if analysis.Y.ndim == 1:
        check_fundamental(analysis, name="y")
    missing = np.argwhere(~detected)
    index = tuple(int(i) for i in missing[0])
    one = HarmonicAnalysis(analysis.f0_hz, analysis.fs_hz, analysis.k, analysis.n_periods,
                           analysis.eta, analysis.floor_ratio,
                           np.broadcast_to(analysis.input_periods,
                                           analysis.output_periods.shape)[index],
                           analysis.output_periods[index])
    check_fundamental(one, name=f"y[{', '.join(map(str, index))}] ({missing.shape[0]} of "
                                f"{int(np.prod(analysis.Y.shape[:-1]))} records)")


def analyze_simulation(result, *, harmonics: int = 10, skip_periods: int = 1,
                       eta: float = 0.95, floor_ratio: float = DEFAULT_FLOOR_RATIO,
                       require_fundamental: bool = True) -> HarmonicAnalysis:
    """HOSIDF analysis of a simulation (or a batch): input r, output the measured y.

    Parameters
    ----------
    result : SimulationResult or BatchResult
        From :func:`shaketable_lab.simulation.simulate` or ``simulate_batch``.
    harmonics, skip_periods, eta, floor_ratio, require_fundamental
        As for :func:`analyze_harmonics`.

    Returns
    -------
    HarmonicAnalysis
    """
    if not hasattr(result, "settings") or not hasattr(result, "y"):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a SimulationResult or BatchResult, got {type(result).__name__}",
            "result")
    f0 = result.settings.f0_hz
    if f0 is None:
        raise ValueError("the simulation's reference has no f0_hz; HOSIDFs need a periodic excitation")
    if result.y is None:
        raise ValueError("the batch did not store y; run simulate_batch with 'y' in store")
    return analyze_harmonics(result.r, result.y, fs_hz=result.settings.fs_hz, f0_hz=f0,
                             harmonics=harmonics, skip_periods=skip_periods, eta=eta,
                             floor_ratio=floor_ratio, require_fundamental=require_fundamental)
