"""The controllers replaying a command, and their comparison by response spectra.

:func:`replay` runs one controller — PD, + the friction feedforward, + the
reference-acceleration feedforward, + iterative drive correction (:func:`ilc_update`) — and
sets the response spectrum of the achieved acceleration beside the target's
(:class:`ReplayResult`); :func:`compare_controllers` runs the four of :data:`CONTROLLERS` on
one command, and :func:`spectrum_ratio_study` the worst spectrum ratios over a grid of PGA
and friction (:class:`RatioStudy`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.earthquakes.command import TableCommand, table_command
from shaketable_lab.earthquakes.ground_motion import G
from shaketable_lab.earthquakes.response_spectra import (ResponseSpectrum, default_periods,
                                                         response_spectrum)
from shaketable_lab.friction import Coulomb, Friction

__all__ = ["ReplayResult", "replay", "ilc_update", "compare_controllers", "spectrum_ratio_study",
           "RatioStudy", "CONTROLLERS"]


CONTROLLERS = ("pd", "friction-ff", "friction-ff+acceleration", "ilc")
"""The controllers :func:`~shaketable_lab.earthquakes.compare_controllers` runs, in order."""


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
        Name (one of :data:`~shaketable_lab.earthquakes.controllers.CONTROLLERS` or a description).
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
    target_acceleration_m_s2 : numpy.ndarray
        The command's own acceleration, m/s² (from the same spectrum as its displacement).
    current_clipped_fraction : float
        Fraction of the samples (0…1) at which the current limit clipped the last run's
        current (0 without a limit).
    stroke_m : float or None
        The stroke the achieved motion was checked against, m (None: no stroke given).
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
    target_acceleration_m_s2: np.ndarray | None = field(default=None, repr=False)
    current_clipped_fraction: float = 0.0
    stroke_m: float | None = None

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
        """Errors of the replay (displacement RMS and peak, m; acceleration RMS, g), the peaks
        reached (stage position, m; acceleration, g; current, A) and the current limit's share."""
        err = self.target_m - self.x_m
        target_acc = (self.target_acceleration_m_s2 if self.target_acceleration_m_s2 is not None
                      else np.gradient(np.gradient(self.target_m, self.t_s), self.t_s))
        return {"rms_error_m": float(np.sqrt(np.mean(err**2))),
                "peak_error_m": float(np.max(np.abs(err))),
                "rms_acceleration_error_g": float(np.sqrt(np.mean(
                    (target_acc - self.acceleration_m_s2) ** 2)) / G),
                "peak_acceleration_g": float(np.max(np.abs(self.acceleration_m_s2)) / G),
                "peak_current_a": float(np.max(np.abs(self.i_a))),
                "peak_position_m": float(np.max(np.abs(self.x_m))),
                "current_clipped_fraction": float(self.current_clipped_fraction)}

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
        Further options of :func:`~shaketable_lab.simulation.simulate` (plant,
        gains, derivative_cutoff_hz, ...).

    Returns
    -------
    ReplayResult
    """
    from shaketable_lab.simulation import simulate

    if not isinstance(command, TableCommand):
        raise TypeError(f"command must be a TableCommand (see table_command), got "
                        f"{type(command).__name__}")
    ilc_iterations = _validate.whole_number("ilc_iterations", ilc_iterations)
    _validate.at_most("ilc_iterations", ilc_iterations, 50)
    for forbidden in ("reference", "fs_hz", "duration_s", "periods", "amplitude_m", "f0_hz"):
        if forbidden in model:
            raise ValueError(f"replay sets {forbidden} from the command; do not pass it")
    friction = Coulomb(2.0) if friction is None else friction
    rng = np.random.default_rng(_validate.whole_number("seed", seed, maximum=2**128))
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
    stroke = command.limits.stroke_m
    if stroke is not None:
        beyond = np.abs(res.x) > stroke
        if beyond.any():
            raise ValueError(
                f"the achieved motion leaves the stroke: the stage reaches "
                f"{1e3 * float(np.max(np.abs(res.x))):.4g} mm, beyond ±{1e3 * stroke:.4g} mm, in "
                f"{int(beyond.sum())} samples (from t = {float(command.t_s[np.argmax(beyond)]):.4g} "
                "s): the command fits, but the loop's error does not leave room; lower the scale "
                "or fit the command to a smaller share of the stroke")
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
                        drive, tuple(history), target_spectrum, achieved,
                        command.acceleration_m_s2, float(res.current_clipped_fraction), stroke)


def compare_controllers(command: TableCommand, *, ff_gain: float = 2.0, ilc_iterations: int = 6,
                        **options) -> dict:
    """The four controllers of :data:`~shaketable_lab.earthquakes.controllers.CONTROLLERS` on one command.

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
        Keyed by :data:`~shaketable_lab.earthquakes.controllers.CONTROLLERS`.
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
    from shaketable_lab.earthquakes.ground_motion import kanai_tajimi

    pgas = np.asarray(pga_g, dtype=float)
    fcs = np.asarray(frictions_a, dtype=float)
    if pgas.ndim != 1 or pgas.size == 0 or np.any(pgas <= 0) or not np.all(np.isfinite(pgas)):
        raise _validate.ParameterError("{0} must be a non-empty sequence of PGAs > 0", "pga_g")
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
