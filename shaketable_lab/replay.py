"""Replaying an earthquake on the table: from a ground motion to a command, and controllers compared.

The chain, each step documented where it happens:

1. **Scale** the record's acceleration (``scale``, or ``fit_stroke``: the
   largest scale whose displacement peaks at ``stroke_fraction`` of the
   stroke), and optionally play it ``time_scale`` times slower
   (similitude: displacement kept, velocity ÷ λ, acceleration ÷ λ²).
2. **Baseline correction and integration**: the record is padded with
   ``pad_s`` of zeros at both ends and integrated twice in the frequency
   domain, :math:`D(\\omega) = -A(\\omega)\\,|H_{hp}(\\omega)|^2/\\omega^2`, where
   :math:`|H_{hp}|^2` is a zero-phase 4th-order Butterworth high-pass with its
   corner at ``highpass_hz`` (the magnitude of a forward-backward pass).
   That removes the drift a raw double integration of a record with a tiny
   offset produces, at the price of the content below the corner; a
   half-cosine ramp over each padding brings the command to rest at zero at
   both ends (the zero-phase filter's response reaches into the padding).
3. **At the controller rate**: the record's acceleration is interpolated
   linearly between its samples (the assumption the response spectrum makes
   too), high-passed and integrated on the controller's grid, and the
   command's velocity and acceleration come from the same spectrum as its
   displacement, so the three are consistent.
4. **Limits**: stroke, velocity, acceleration and the current the
   acceleration alone needs (:math:`K_f|a| + F_c`) are checked before any run.
5. **Controllers** (:func:`replay`): PD; PD + the paper's friction
   feedforward FF·sgn(ṙ); + the reference-acceleration feedforward
   :math:`K_f\\ddot r`; and iterative drive correction (ILC) over repeated runs,
   :math:`d_{j+1} = Q\\,(d_j + \\gamma\\, e_j)` with the error
   :math:`e_j = r - y_j` measured on run j, a learning gain γ, and a
   zero-phase Butterworth low-pass Q (:func:`ilc_update`).
6. **Achieved acceleration** from the model at the simulator's rate:
   :math:`\\ddot x_k = (i_k - F_k)/K_f` with the current and the friction at
   each sample instant (not a differentiated, decimated position), and its
   response spectrum against the target's (the scaled record itself, before
   the baseline correction).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _validate
from .friction import Coulomb, Friction
from .ground_motion import G, GroundMotion
from .plant import PAPER_PLANT, PlantParameters
from .signals import SampledReference
from .spectra import ResponseSpectrum, default_periods, response_spectrum

__all__ = ["CommandLimits", "TableCommand", "table_command", "double_integral", "ReplayResult",
           "replay", "ilc_update", "compare_controllers", "spectrum_ratio_study", "RatioStudy",
           "CONTROLLERS", "DEFAULT_STROKE_M", "MIN_COMMAND_M", "MAX_COMMAND_M"]

DEFAULT_STROKE_M = 0.0762
"""Stroke used by ``fit_stroke`` when no limits are given: ±76.2 mm (a Shake Table II–class table)."""

MIN_COMMAND_M = 1e-9
"""Smallest stroke, and smallest command peak, accepted: 1 nm, m.

Below it no encoder resolves the motion (Shake Table II's encoder counts in
micrometres; the finest optical encoders in nanometres): the table would not
move, and an error of 0 m would be reported as a perfect replay."""

MAX_COMMAND_M = 1000.0
"""Largest stroke, and largest command peak, accepted: 1 km, m (as ``simulate``'s amplitude)."""

CONTROLLERS = ("pd", "friction-ff", "friction-ff+acceleration", "ilc")
"""The controllers :func:`compare_controllers` runs, in order."""


@dataclass(frozen=True)
class CommandLimits:
    """What a table can do; ``None`` for a quantity without a limit.

    Attributes
    ----------
    stroke_m : float or None
        Largest displacement magnitude, m.
    velocity_m_s : float or None
        Largest velocity magnitude, m/s.
    acceleration_m_s2 : float or None
        Largest acceleration magnitude, m/s².
    current_a : float or None
        Amplifier current limit, A (checked against :math:`K_f|a| + F_c`).
    """

    stroke_m: float | None = None
    velocity_m_s: float | None = None
    acceleration_m_s2: float | None = None
    current_a: float | None = None

    def __post_init__(self):
        for name in ("stroke_m", "velocity_m_s", "acceleration_m_s2", "current_a"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _validate.positive(name, getattr(self, name)))
        if self.stroke_m is not None and not MIN_COMMAND_M <= self.stroke_m <= MAX_COMMAND_M:
            raise _validate.ParameterError(
                f"{{0}} must lie in [{MIN_COMMAND_M:g}, {MAX_COMMAND_M:g}] m (1 nm, below which no "
                f"encoder resolves the motion, to 1 km), got {_validate.show(self.stroke_m)} m",
                "stroke_m")

    @classmethod
    def of(cls, limits) -> "CommandLimits":
        """Limits from any object with some of the four attributes (e.g. a table preset's).

        Parameters
        ----------
        limits : object or None
            ``None`` gives no limits.
        """
        if limits is None or isinstance(limits, cls):
            return cls() if limits is None else limits
        names = ("stroke_m", "velocity_m_s", "acceleration_m_s2", "current_a")
        found = {n: getattr(limits, n, None) for n in names}
        if all(v is None for v in found.values()):
            raise TypeError(f"limits must have stroke_m, velocity_m_s, acceleration_m_s2 or current_a; "
                            f"got {type(limits).__name__}")
        return cls(**found)


@dataclass(frozen=True, eq=False)
class TableCommand:
    """A ground motion turned into a displacement command at the controller rate.

    Attributes
    ----------
    t_s : numpy.ndarray
        Controller sample instants, s (the padded record, stretched by ``time_scale``).
    displacement_m, velocity_m_s, acceleration_m_s2 : numpy.ndarray
        The command and its derivatives (from one spectrum), m, m/s, m/s².
    fs_hz : float
        Controller sample rate, Hz.
    scale : float
        Factor applied to the record's acceleration.
    time_scale : float
        λ: the record is played λ times slower.
    highpass_hz : float
        Corner of the baseline-correction high-pass (in the played time), Hz.
    pad_s : float
        Zeros added before and after the record (in the played time), s.
    target : GroundMotion
        The scaled (and time-scaled) record itself, in g, at its own step: the
        spectrum target, before baseline correction.
    """

    t_s: np.ndarray
    displacement_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray
    fs_hz: float
    scale: float
    time_scale: float
    highpass_hz: float
    pad_s: float
    target: GroundMotion = field(repr=False)

    @property
    def peak_displacement_m(self) -> float:
        """Largest magnitude of the command, m."""
        return float(np.max(np.abs(self.displacement_m)))

    @property
    def peak_velocity_m_s(self) -> float:
        """Largest magnitude of the command's velocity, m/s."""
        return float(np.max(np.abs(self.velocity_m_s)))

    @property
    def peak_acceleration_g(self) -> float:
        """Largest magnitude of the command's acceleration, g."""
        return float(np.max(np.abs(self.acceleration_m_s2)) / G)

    def reference(self, displacement_m=None) -> SampledReference:
        """The command (or a corrected drive of the same length) as a simulator reference.

        Parameters
        ----------
        displacement_m : array_like or None
            A drive signal instead of the command (ILC), m.
        """
        d = self.displacement_m if displacement_m is None else displacement_m
        return SampledReference(np.asarray(d, dtype=float), self.fs_hz)

    def summary(self) -> dict:
        """Scale and peaks as plain numbers (keys of ``replay --json``)."""
        return {"scale": self.scale, "time_scale": self.time_scale,
                "highpass_hz": self.highpass_hz, "pad_s": self.pad_s, "fs_hz": self.fs_hz,
                "duration_s": float(self.t_s[-1]),
                "peak_displacement_m": self.peak_displacement_m,
                "peak_velocity_m_s": self.peak_velocity_m_s,
                "peak_acceleration_g": self.peak_acceleration_g,
                "target_pga_g": self.target.pga_g}


def _derivatives(x: np.ndarray, dt: float, highpass_hz: float | None = None):
    """Signal, first and second derivative by FFT on a zero-padded grid (optionally high-passed).

    With ``highpass_hz`` the signal is taken as an *acceleration*: it is
    high-passed by the zero-phase 4th-order Butterworth magnitude
    :math:`|H|^2 = 1/(1 + (f_c/f)^8)` and integrated twice, and the result is
    ``(displacement, velocity, acceleration)``.  Without, the signal is a
    displacement and the result is ``(x, x', x'')``.
    """
    n = x.size
    nfft = 1 << int(np.ceil(np.log2(2 * n)))  # zero-padded: no wrap-around
    X = np.fft.rfft(x, nfft)
    w = 2 * np.pi * np.fft.rfftfreq(nfft, dt)
    jw = 1j * w
    if highpass_hz is not None:
        gain = np.zeros_like(w)
        nz = w > 0
        gain[nz] = 1.0 / (1.0 + (2 * np.pi * highpass_hz / w[nz]) ** 8)
        A = X * gain
        D = np.zeros_like(A)
        D[nz] = -A[nz] / w[nz] ** 2
    else:
        D = X
    return tuple(np.fft.irfft(Y, nfft)[:n] for Y in (D, D * jw, D * jw**2))


def _rest_taper_at(t: np.ndarray, pad_s: float, end_s: float) -> np.ndarray:
    """Half-cosine ramps over the padding, so the command starts and ends at rest at zero."""
    w = np.ones_like(t)
    if pad_s > 0:
        head, tail = t < pad_s, t > end_s - pad_s
        w[head] = 0.5 * (1.0 - np.cos(np.pi * t[head] / pad_s))
        w[tail] = 0.5 * (1.0 - np.cos(np.pi * (end_s - t[tail]) / pad_s))
    return w


def table_command(motion: GroundMotion, *, fs_hz: float = 10_000.0, scale: float | None = None,
                  fit_stroke: bool = False, stroke_fraction: float = 0.9, time_scale: float = 1.0,
                  highpass_hz: float = 0.1, pad_s: float = 3.0, limits=None,
                  friction: Friction | None = None, plant: PlantParameters = PAPER_PLANT,
                  max_samples: int = 5_000_000) -> TableCommand:
    """Turn a ground motion into a table command, checked against the limits.

    Parameters
    ----------
    motion : GroundMotion
        The record (g).
    fs_hz : float
        Controller rate, Hz.
    scale : float or None
        Factor on the record's acceleration (default 1 unless ``fit_stroke``).
    fit_stroke : bool
        Choose the largest scale whose displacement peaks at ``stroke_fraction``
        of the stroke (the limits' stroke, or :data:`DEFAULT_STROKE_M`), or
        lower if the velocity, acceleration or current limit would otherwise
        be passed (each then used to the same fraction); excludes ``scale``.
    stroke_fraction : float
        Fraction of the stroke used by ``fit_stroke``, in (0, 1].
    time_scale : float
        λ > 0: play the record λ times slower (λ < 1: faster).
    highpass_hz : float
        Baseline-correction corner, Hz (> 0), in played time.
    pad_s : float
        Zeros before and after the record, s (>= 0).
    limits : CommandLimits, a table preset's limits, or None
        Checked before returning; a violated limit raises naming the quantity.
    friction : Friction or None
        Used for the current check :math:`K_f|a| + F_c` (default Coulomb 2 A).
    plant : PlantParameters
        Supplies :math:`K_f` for the current check.
    max_samples : int
        Largest command length allowed (memory guard).

    Returns
    -------
    TableCommand

    Raises
    ------
    ValueError
        For bad options, or a command beyond the limits (naming the quantity,
        its peak and the limit).
    """
    if not isinstance(motion, GroundMotion):
        raise TypeError(f"motion must be a GroundMotion, got {type(motion).__name__}")
    fs_hz = _validate.positive("fs_hz", fs_hz)
    time_scale = _validate.positive("time_scale", time_scale)
    highpass_hz = _validate.positive("highpass_hz", highpass_hz)
    pad_s = _validate.nonnegative("pad_s", pad_s)
    if not isinstance(fit_stroke, bool):
        raise TypeError(f"fit_stroke must be True or False, got {fit_stroke!r}")
    if fit_stroke and scale is not None:
        raise ValueError("give scale or fit_stroke, not both")
    stroke_fraction = _validate.finite("stroke_fraction", stroke_fraction)
    if not 0.0 < stroke_fraction <= 1.0:
        raise ValueError(f"stroke_fraction must lie in (0, 1], got {stroke_fraction!r}")
    scale = 1.0 if scale is None else _validate.positive("scale", scale)
    lim = CommandLimits.of(limits)
    friction = Coulomb(2.0) if friction is None else friction
    if not isinstance(friction, Friction):
        raise TypeError(f"friction must be a Friction model, got {type(friction).__name__}")
    if not isinstance(plant, PlantParameters):
        raise TypeError(f"plant must be a PlantParameters, got {type(plant).__name__}")

    dt = motion.dt_s * time_scale
    # sizes from floats first: a tiny time_scale pads with pad_s / dt zeros, a large one
    # stretches the record to many controller samples; nothing is allocated before the checks
    n_pad_f = pad_s / dt if dt > 0 else (0.0 if pad_s == 0 else math.inf)
    n_rec_f = motion.acceleration_g.size + 2.0 * n_pad_f
    played_s = (motion.acceleration_g.size - 1 + 2.0 * n_pad_f) * dt
    n_out_f = math.floor(played_s * fs_hz) + 1.0 if math.isfinite(played_s * fs_hz) else math.inf
    if n_out_f > max_samples:
        raise _validate.ParameterError(
            f"the command would hold {n_out_f:.3g} samples ({played_s:.4g} s played at "
            f"{{1}} = {time_scale:g}, sampled at {{0}} = {fs_hz:g} Hz; about "
            f"{_validate.format_bytes(8.0 * n_out_f)} per signal), beyond max_samples = "
            f"{max_samples}: lower {{0}} or {{1}}", "fs_hz", "time_scale")
    # the padded record, its interpolation onto the controller grid and the FFT work arrays
    # (complex spectra of up to 4 n_out points): about 2 arrays of n_rec and 40 of n_out
    _validate.check_memory(8.0 * (2.0 * n_rec_f + 40.0 * n_out_f),
                           f"a command from {n_rec_f:.3g} record samples (the record at {{0}} = "
                           f"{time_scale:g} with {pad_s:g} s of padding at each end) and "
                           f"{n_out_f:.3g} samples at {{1}} = {fs_hz:g} Hz", "time_scale", "fs_hz")
    n_pad = int(round(n_pad_f))
    n_rec = motion.acceleration_g.size + 2 * n_pad
    n_out = int(np.floor((n_rec - 1) * dt * fs_hz)) + 1
    if highpass_hz >= 0.5 / dt:
        raise ValueError(f"highpass_hz must be below the record's Nyquist frequency {0.5 / dt:g} Hz")
    played_pga_g = motion.pga_g / time_scale**2
    if not played_pga_g <= 1e100:  # far beyond any table; the integration would overflow
        raise _validate.ParameterError(
            f"the record played at {{0}} = {time_scale:g} peaks at {played_pga_g:.3g} g, too large "
            f"to integrate into a command; raise {{0}}", "time_scale")
    acc = np.concatenate([np.zeros(n_pad), motion.acceleration_g * G / time_scale**2,
                          np.zeros(n_pad)])
    t = np.arange(n_out) / fs_hz
    # the record's acceleration between its samples: linear, as the response spectrum takes it
    acc_fine = np.interp(t, np.arange(acc.size) * dt, acc)
    d_unit = _derivatives(acc_fine, 1.0 / fs_hz, highpass_hz)[0]
    d_unit = d_unit * _rest_taper_at(t, pad_s, t[-1])
    d_unit, v_unit, a_unit = _derivatives(d_unit, 1.0 / fs_hz)
    peak_unit = float(np.max(np.abs(d_unit)))
    if peak_unit == 0.0:
        raise ValueError("the record has no content above highpass_hz: the table would not move")
    if fit_stroke:
        stroke = lim.stroke_m if lim.stroke_m is not None else DEFAULT_STROKE_M
        scale = stroke_fraction * stroke / peak_unit
        # every quantity is linear in the scale: scale down further where another limit binds
        # (the same margin); the current needs K_f |a| + F_s, so only its K_f |a| part scales
        peak_a = float(np.max(np.abs(a_unit)))
        caps = []
        if lim.velocity_m_s is not None:
            caps.append(lim.velocity_m_s / float(np.max(np.abs(v_unit))))
        if lim.acceleration_m_s2 is not None:
            caps.append(lim.acceleration_m_s2 / peak_a)
        if lim.current_a is not None and lim.current_a > friction.breakaway_a:
            caps.append((lim.current_a - friction.breakaway_a) / (plant.K_f * peak_a))
        if caps:
            scale = min(scale, stroke_fraction * min(caps))
    peak_m = scale * peak_unit
    if fit_stroke:
        named = ("stroke_m", "stroke_fraction")
        why = "the fitted scale (stroke_fraction of the stroke, or less where another limit binds)"
    else:
        named = ("scale",)
        why = f"{{0}} = {_validate.show(scale)}"
    if not peak_m >= MIN_COMMAND_M:
        raise _validate.ParameterError(
            f"{why} gives a command peaking at {peak_m:.3g} m, below {MIN_COMMAND_M:g} m (1 nm): "
            f"no encoder resolves that motion, so the table would not move; raise "
            + " or ".join(f"{{{k}}}" for k in range(len(named))), *named)
    if not peak_m <= MAX_COMMAND_M:
        raise _validate.ParameterError(
            f"{why} gives a command peaking at {peak_m:.3g} m, beyond {MAX_COMMAND_M:g} m (1 km); "
            f"lower " + " or ".join(f"{{{k}}}" for k in range(len(named))), *named)
    d, v, a = scale * d_unit, scale * v_unit, scale * a_unit
    target = GroundMotion(motion.acceleration_g * scale / time_scale**2, dt,
                          f"{motion.name} × {scale:.4g}" + (f", time × {time_scale:g}"
                                                            if time_scale != 1.0 else ""))
    cmd = TableCommand(t, d, v, a, fs_hz, float(scale), time_scale, highpass_hz, pad_s, target)
    checks = (("displacement", cmd.peak_displacement_m, lim.stroke_m, "m", "the stroke"),
              ("velocity", cmd.peak_velocity_m_s, lim.velocity_m_s, "m/s", "the velocity limit"),
              ("acceleration", float(np.max(np.abs(a))), lim.acceleration_m_s2, "m/s²",
               "the acceleration limit"),
              ("current", plant.K_f * float(np.max(np.abs(a))) + friction.breakaway_a, lim.current_a,
               "A", "the current limit (K_f·|a| + F_s)"))
    for quantity, peak, limit, unit_name, what in checks:
        if limit is not None and peak > limit:
            raise ValueError(f"the {quantity} of the command peaks at {peak:.4g} {unit_name}, beyond "
                             f"{what} {limit:.4g} {unit_name}: lower scale or use fit_stroke")
    return cmd


def double_integral(motion: GroundMotion, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Displacement by plain trapezoidal double integration from rest, no correction (m).

    What a naive command would be: any offset ε in the record grows as
    :math:`\\varepsilon t^2/2`.  For comparison with :func:`table_command`.

    Parameters
    ----------
    motion : GroundMotion
    scale : float
        Factor on the acceleration.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Time (s) and displacement (m) at the record's samples.
    """
    from scipy.integrate import cumulative_trapezoid

    if not isinstance(motion, GroundMotion):
        raise TypeError(f"motion must be a GroundMotion, got {type(motion).__name__}")
    scale = _validate.positive("scale", scale)
    a = motion.acceleration_g * G * scale
    v = cumulative_trapezoid(a, dx=motion.dt_s, initial=0.0)
    return motion.time_s, cumulative_trapezoid(v, dx=motion.dt_s, initial=0.0)


def ilc_update(drive_m, error_m, *, fs_hz: float, learning_gain: float = 1.0,
               q_cutoff_hz: float = 40.0) -> np.ndarray:
    """One iterative-learning update :math:`d_{j+1} = Q\\,(d_j + \\gamma\\, e_j)`.

    With the PD loop's complementary sensitivity :math:`T`, the error after
    the update obeys :math:`e_{j+1} = Q(1 - \\gamma T)\\,e_j` (plus what Q
    removes from the target): it shrinks from run to run at every frequency
    where :math:`|Q(1 - \\gamma T)| < 1`.  At low frequency
    :math:`1 - T = K_f s^2/(K_f s^2 + K_D s + K_P)` is small, so γ = 1
    converges fast there; Q, a zero-phase 4th-order Butterworth low-pass
    (forward–backward, no phase lag), stops the learning above
    ``q_cutoff_hz`` where the loop no longer follows and noise would
    accumulate.

    Parameters
    ----------
    drive_m, error_m : array_like
        Drive of run j and its measured error r − y, m (same length).
    fs_hz : float
        Sample rate, Hz.
    learning_gain : float
        γ, in (0, 2).
    q_cutoff_hz : float
        Corner of Q, Hz (below fs/2).

    Returns
    -------
    numpy.ndarray
        The next drive, m.
    """
    from scipy import signal

    fs_hz = _validate.positive("fs_hz", fs_hz)
    learning_gain = _validate.in_open_interval("learning_gain", learning_gain, 0.0, 2.0)
    q_cutoff_hz = _validate.positive("q_cutoff_hz", q_cutoff_hz)
    if q_cutoff_hz >= fs_hz / 2:
        raise ValueError(f"q_cutoff_hz must be below fs/2 = {fs_hz / 2:g} Hz")
    d = np.asarray(drive_m, dtype=float)
    e = np.asarray(error_m, dtype=float)
    if d.shape != e.shape or d.ndim != 1:
        raise ValueError("drive_m and error_m must be 1-D arrays of one length")
    sos = signal.butter(4, q_cutoff_hz, btype="low", fs=fs_hz, output="sos")
    return signal.sosfiltfilt(sos, d + learning_gain * e)


@dataclass(frozen=True, eq=False)
class ReplayResult:
    """One controller replaying one command.

    Attributes
    ----------
    controller : str
        Name (one of :data:`CONTROLLERS` or a description).
    t_s, target_m, x_m, y_m, i_a : numpy.ndarray
        Time, command, true and measured position, current.
    acceleration_m_s2 : numpy.ndarray
        Achieved table acceleration from the model, :math:`(i - F)/K_f`, m/s².
    drive_m : numpy.ndarray
        The drive signal the loop received (the command, or the ILC's last drive).
    ilc_rms_error_m : tuple of float
        RMS displacement error of each ILC run (empty without ILC).
    target_spectrum, achieved_spectrum : ResponseSpectrum
        PSA of the target record and of the achieved acceleration (g).
    """

    controller: str
    t_s: np.ndarray
    target_m: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    i_a: np.ndarray
    acceleration_m_s2: np.ndarray
    drive_m: np.ndarray
    ilc_rms_error_m: tuple[float, ...]
    target_spectrum: ResponseSpectrum = field(repr=False)
    achieved_spectrum: ResponseSpectrum = field(repr=False)

    @property
    def spectrum_ratio(self) -> np.ndarray:
        """Achieved / target PSA at each period."""
        return self.achieved_spectrum.psa_g / self.target_spectrum.psa_g

    def ratio_range(self, low_s: float = 0.1, high_s: float = 2.0) -> tuple[float, float]:
        """(min, max) of :attr:`spectrum_ratio` over periods in [low_s, high_s].

        Parameters
        ----------
        low_s, high_s : float
            Period band, s.
        """
        p = self.target_spectrum.periods_s
        sel = (p >= low_s) & (p <= high_s)
        if not np.any(sel):
            raise ValueError(f"no spectrum period lies in [{low_s:g}, {high_s:g}] s")
        r = self.spectrum_ratio[sel]
        return float(r.min()), float(r.max())

    def metrics(self) -> dict:
        """Errors of the replay: displacement (RMS, peak, m), acceleration (RMS, m/s² and g)."""
        err = self.target_m - self.x_m
        # the command's own acceleration, from the same spline as the drive: r'' at each sample
        return {"rms_error_m": float(np.sqrt(np.mean(err**2))),
                "peak_error_m": float(np.max(np.abs(err))),
                "rms_acceleration_error_g": float(np.sqrt(np.mean(
                    (self._target_acc - self.acceleration_m_s2) ** 2)) / G),
                "peak_acceleration_g": float(np.max(np.abs(self.acceleration_m_s2)) / G),
                "peak_current_a": float(np.max(np.abs(self.i_a)))}

    @property
    def _target_acc(self) -> np.ndarray:
        return np.gradient(np.gradient(self.target_m, self.t_s), self.t_s)

    def summary(self) -> dict:
        """Metrics, spectrum ratio range and ILC history as plain numbers."""
        lo, hi = self.ratio_range()
        out = {"controller": self.controller, **self.metrics(), "ratio_min": lo, "ratio_max": hi}
        if self.ilc_rms_error_m:
            out["ilc_rms_error_m"] = list(self.ilc_rms_error_m)
        return out


def replay(command: TableCommand, *, ff_gain: float = 0.0, acceleration_ff: bool = False,
           ilc_iterations: int = 0, learning_gain: float = 1.0, q_cutoff_hz: float = 40.0,
           friction: Friction | None = None, noise_m: float = 0.0, seed=0,
           periods_s=None, damping: float = 0.05, controller: str | None = None,
           **model) -> ReplayResult:
    """Replay a command with PD (+ friction FF, + acceleration FF, + ILC) and compare spectra.

    Parameters
    ----------
    command : TableCommand
        From :func:`table_command`.
    ff_gain : float
        Friction feedforward FF, A (sign of the drive's velocity, as in the paper).
    acceleration_ff : bool
        Add :math:`K_f\\ddot r` of the drive.
    ilc_iterations : int
        Runs of drive correction after the first (0: none).
    learning_gain, q_cutoff_hz : float
        γ and Q of :func:`ilc_update`.
    friction : Friction or None
        Friction model (default Coulomb 2 A).
    noise_m : float
        Sensor noise amplitude, m; every run draws new noise from one
        generator seeded by ``seed`` (run j ≠ run j+1, as on a real table).
    seed : int
        Seed of that generator.
    periods_s : array_like or None
        Spectrum periods, s (default 0.05–3 s).
    damping : float
        Spectrum damping ratio (default 0.05).
    controller : str or None
        Name for tables (default: derived from the options).
    **model
        Further options of :func:`~shaketable_lab.simulate.simulate` (plant,
        gains, derivative_cutoff_hz, ...).

    Returns
    -------
    ReplayResult
    """
    from .simulate import simulate

    if not isinstance(command, TableCommand):
        raise TypeError(f"command must be a TableCommand (see table_command), got "
                        f"{type(command).__name__}")
    ilc_iterations = _validate.whole_number("ilc_iterations", ilc_iterations)
    _validate.at_most("ilc_iterations", ilc_iterations, 50)
    for forbidden in ("reference", "fs_hz", "duration_s", "periods", "amplitude_m", "f0_hz"):
        if forbidden in model:
            raise ValueError(f"replay sets {forbidden} from the command; do not pass it")
    friction = Coulomb(2.0) if friction is None else friction
    rng = np.random.default_rng(_validate.whole_number("seed", seed))
    periods = default_periods(60) if periods_s is None else periods_s
    target_spectrum = response_spectrum(command.target, None, periods, damping)
    drive = command.displacement_m
    history = []

    def run(d):
        return simulate(ff_gain=ff_gain, friction=friction, reference=command.reference(d),
                        fs_hz=command.fs_hz, noise_m=noise_m, seed=rng,
                        acceleration_ff=acceleration_ff, **model)

    res = run(drive)
    for _ in range(ilc_iterations):
        history.append(float(np.sqrt(np.mean((command.displacement_m - res.x) ** 2))))
        drive = ilc_update(drive, command.displacement_m - res.y, fs_hz=command.fs_hz,
                           learning_gain=learning_gain, q_cutoff_hz=q_cutoff_hz)
        res = run(drive)
    if ilc_iterations:
        history.append(float(np.sqrt(np.mean((command.displacement_m - res.x) ** 2))))
    K_f = res.settings.plant.K_f
    acc = (res.i - res.friction_force) / K_f
    achieved = response_spectrum(acc / G, 1.0 / command.fs_hz, target_spectrum.periods_s, damping)
    if controller is None:
        parts = ["PD"]
        if ff_gain:
            parts.append(f"friction FF {ff_gain:g} A")
        if acceleration_ff:
            parts.append("acceleration FF")
        if ilc_iterations:
            parts.append(f"ILC × {ilc_iterations}")
        controller = " + ".join(parts)
    return ReplayResult(controller, command.t_s, command.displacement_m, res.x, res.y, res.i, acc,
                        drive, tuple(history), target_spectrum, achieved)


def compare_controllers(command: TableCommand, *, ff_gain: float = 2.0, ilc_iterations: int = 6,
                        **options) -> dict:
    """The four controllers of :data:`CONTROLLERS` on one command.

    ``"ilc"`` is PD + friction FF + acceleration FF with ``ilc_iterations``
    runs of drive correction.

    Parameters
    ----------
    command : TableCommand
    ff_gain : float
        Friction feedforward of the three FF controllers, A.
    ilc_iterations : int
        Correction runs of the ILC controller.
    **options
        Passed to :func:`replay` (friction, noise_m, seed, damping, ...).

    Returns
    -------
    dict of str to ReplayResult
        Keyed by :data:`CONTROLLERS`.
    """
    return {
        "pd": replay(command, controller="PD", **options),
        "friction-ff": replay(command, ff_gain=ff_gain, controller="PD + friction FF", **options),
        "friction-ff+acceleration": replay(command, ff_gain=ff_gain, acceleration_ff=True,
                                           controller="PD + friction FF + acceleration FF",
                                           **options),
        "ilc": replay(command, ff_gain=ff_gain, acceleration_ff=True,
                      ilc_iterations=ilc_iterations, controller="+ ILC", **options),
    }


@dataclass(frozen=True, eq=False)
class RatioStudy:
    """Worst spectrum ratios of synthetic motions over a grid of PGA and friction.

    Attributes
    ----------
    pga_g : numpy.ndarray
        PGAs, g.
    frictions_a : numpy.ndarray
        Coulomb levels of the table, A.
    ratio_min, ratio_max : numpy.ndarray
        Shape (len(frictions_a), len(pga_g)): the range of achieved/target PSA over 0.1–2 s.
    ff_gain : float
        The friction feedforward used, A.
    """

    pga_g: np.ndarray
    frictions_a: np.ndarray
    ratio_min: np.ndarray
    ratio_max: np.ndarray
    ff_gain: float


def spectrum_ratio_study(pga_g=(0.05, 0.1, 0.2, 0.3), frictions_a=(1.0, 2.0, 3.0), *,
                         ff_gain: float = 0.0, seed: int = 0, duration_s: float = 15.0,
                         **options) -> RatioStudy:
    """How far the achieved spectrum strays from the target, over PGA and friction.

    One Kanai–Tajimi motion (``seed``) is scaled to each PGA and played with
    each Coulomb level (same PD, feedforward ``ff_gain``).

    Parameters
    ----------
    pga_g : sequence of float
        PGAs, g.
    frictions_a : sequence of float
        Coulomb levels, A.
    ff_gain : float
        Friction feedforward, A (0: PD alone).
    seed : int
        Seed of the synthetic motion.
    duration_s : float
        Its length, s.
    **options
        Passed to :func:`replay` (noise_m, acceleration_ff, damping, ...).

    Returns
    -------
    RatioStudy
    """
    from .ground_motion import kanai_tajimi

    pgas = np.asarray(pga_g, dtype=float)
    fcs = np.asarray(frictions_a, dtype=float)
    if pgas.ndim != 1 or pgas.size == 0 or np.any(pgas <= 0) or not np.all(np.isfinite(pgas)):
        raise ValueError("pga_g must be a non-empty sequence of PGAs > 0")
    if fcs.ndim != 1 or fcs.size == 0 or np.any(fcs < 0) or not np.all(np.isfinite(fcs)):
        raise ValueError("frictions_a must be a non-empty sequence of levels >= 0")
    base = kanai_tajimi(duration_s=duration_s, seed=seed, pga_g=1.0,
                        strong_end_s=0.6 * duration_s)
    lo = np.empty((fcs.size, pgas.size))
    hi = np.empty_like(lo)
    commands = [table_command(base, scale=float(p), pad_s=2.0) for p in pgas]
    for i, fc in enumerate(fcs):
        for j, cmd in enumerate(commands):
            res = replay(cmd, ff_gain=ff_gain, friction=Coulomb(float(fc)), **options)
            lo[i, j], hi[i, j] = res.ratio_range()
    return RatioStudy(pgas, fcs, lo, hi, float(ff_gain))
