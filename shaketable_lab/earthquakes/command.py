"""From a ground motion to a table command: scaling, similitude, baseline correction, limits.

:func:`table_command` scales the record (or fits it to the stroke), plays it ``time_scale``
times slower if asked, pads it, high-passes and integrates it twice on the controller's grid
(displacement, velocity and acceleration from one spectrum), brings it to rest at both ends
and checks it against the table's :class:`CommandLimits`; the result is a
:class:`TableCommand`.  :func:`double_integral` is the naive command without any correction,
for comparison.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.tables import TableLimits
from shaketable_lab.earthquakes.ground_motion import G, GroundMotion
from shaketable_lab.friction import Coulomb, Friction
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters
from shaketable_lab.simulation.signals import SampledReference

__all__ = ["CommandLimits", "TableCommand", "table_command", "double_integral", "DEFAULT_STROKE_M",
           "MIN_COMMAND_M", "MAX_COMMAND_M"]


DEFAULT_STROKE_M = 0.0762
"""Stroke used by ``fit_stroke`` when no limits are given: ±76.2 mm (a Shake Table II–class table)."""


MIN_COMMAND_M = 1e-9
"""Smallest stroke, and smallest command peak, accepted: 1 nm, m.

Below it no encoder resolves the motion (Shake Table II's encoder counts in
micrometres; the finest optical encoders in nanometres): the table would not
move, and an error of 0 m would be reported as a perfect replay."""


MAX_COMMAND_M = 1000.0
"""Largest stroke, and largest command peak, accepted: 1 km, m (as ``simulate``'s amplitude)."""


@dataclass(frozen=True)
class CommandLimits(TableLimits):
    """A table's limits as a replay checks its command: :class:`~shaketable_lab.model.tables.TableLimits`
    (the same four quantities, ``None`` for one without a limit), with the stroke kept between
    1 nm and 1 km, where a command can be computed.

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
    name : str
        Whose limits they are, for messages.
    """

    def __post_init__(self):
        super().__post_init__()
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
    limits : CommandLimits
        The limits the command was checked against (the replay checks the achieved
        motion against the same stroke).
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
    limits: CommandLimits = field(default_factory=CommandLimits, repr=False)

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
        of the stroke (the limits' stroke, or
        :data:`~shaketable_lab.earthquakes.command.DEFAULT_STROKE_M`), or lower if
        the velocity, acceleration or current limit would otherwise be passed
        (each then used to the same fraction); excludes ``scale``.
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
        lim = replace(lim, stroke_m=stroke)  # the command keeps the stroke it was fitted to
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
    cmd = TableCommand(t, d, v, a, fs_hz, float(scale), time_scale, highpass_hz, pad_s, target,
                       lim)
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
