"""The operating map: the loop on a grid of excitation frequencies and amplitudes.

:func:`operating_map` runs, at every point :math:`(f_0, A)` of the grid, batch simulations
with FF = 0, with a fixed feedforward, with the acceleration feedforward added and without
friction, and gathers the harmonics, the cost J (Eq. 7), the tracking errors and the stick
time, beside their predictions, in an :class:`OperatingMap`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import Coulomb, Friction
from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.simulation import simulate_batch
from shaketable_lab.studies.linear_error import linear_error_rms_m
from shaketable_lab.studies.mismatch import DEFAULT_NOISE_M
from shaketable_lab.studies.runs import comparison_row, default_periods, stick_time_per_reversal_s
from shaketable_lab.theory import stick_threshold_a, stick_time_s
from shaketable_lab.tuning import hosidf_cost

__all__ = ["OperatingMap", "operating_map"]


@dataclass(frozen=True, eq=False)
class OperatingMap:
    """The loop on a grid of excitation frequencies and amplitudes (:func:`operating_map`).

    Every array has shape (F, A) — one row per frequency, one column per
    amplitude — or (F, A, K + 1) for the harmonics.

    Attributes
    ----------
    f0_hz : numpy.ndarray
        Excitation frequencies, Hz, shape (F,).
    amplitude_m : numpy.ndarray
        Reference amplitudes, m, shape (A,).
    periods : numpy.ndarray
        Periods simulated at each frequency, shape (F,) (the first is skipped).
    ff_gain : float
        The friction feedforward applied, A (tuned at one point, applied everywhere).
    friction : Friction
        The plant's friction.
    noise_m : float
        Sensor-noise amplitude, m.
    seed : int
        Noise seed (the same at every grid point).
    harmonics : int
        K of the analysis.
    harmonics_off, harmonics_on : numpy.ndarray
        :math:`|\\bar Y(k\\omega_0)|`, m, for k = 0…K, with FF = 0 and with ``ff_gain``.
    input_amplitude_m : numpy.ndarray
        :math:`|\\bar U(\\omega_0)|` of the reference, m (equal to A).
    cost_off, cost_on, cost_acceleration : numpy.ndarray
        J of Eq. 7 with FF = 0, with ``ff_gain``, and with ``ff_gain`` plus the
        acceleration feedforward :math:`K_f\\ddot r` (dimensionless).
    rms_error_off_m, rms_error_on_m, rms_error_acceleration_m : numpy.ndarray
        RMS of r − x, m, for the same three runs.
    rms_error_linear_m : numpy.ndarray
        RMS of r − x without friction and without FF, m: the linear error,
        plus the sensor noise's share (about 0.6 µm for ±10 µm), which shows
        at the smallest amplitudes.
    stick_time_off_s, stick_time_on_s : numpy.ndarray
        Measured stick time per reversal, s, with FF = 0 and with ``ff_gain``,
        from noise-free runs (the noise's dither would hide the mechanism).
    stick_time_predicted_s : numpy.ndarray
        :func:`shaketable_lab.theory.stick_time_s` of the PD-only loop, s.
    stick_threshold_amplitude_m : numpy.ndarray
        Amplitude below which the PD-only stage sticks, :math:`2F_c/(K_f\\omega_0^2)`, m, shape (F,).
    rms_error_linear_predicted_m : numpy.ndarray
        :func:`linear_error_rms_m` at each point, m.
    """

    f0_hz: np.ndarray
    amplitude_m: np.ndarray
    periods: np.ndarray
    ff_gain: float
    friction: Friction
    noise_m: float
    seed: int
    harmonics: int
    harmonics_off: np.ndarray
    harmonics_on: np.ndarray
    input_amplitude_m: np.ndarray
    cost_off: np.ndarray
    cost_on: np.ndarray
    cost_acceleration: np.ndarray
    rms_error_off_m: np.ndarray
    rms_error_on_m: np.ndarray
    rms_error_acceleration_m: np.ndarray
    rms_error_linear_m: np.ndarray
    stick_time_off_s: np.ndarray
    stick_time_on_s: np.ndarray
    stick_time_predicted_s: np.ndarray
    stick_threshold_amplitude_m: np.ndarray
    rms_error_linear_predicted_m: np.ndarray

    @property
    def sticks(self) -> np.ndarray:
        """Whether the PD-only stage sticks at its reversals (measured, noise-free)."""
        return self.stick_time_off_s > 0.0

    def hosidf_magnitude(self, which: str = "on") -> np.ndarray:
        """:math:`|H_k| = |\\bar Y(k\\omega_0)|/|\\bar U(\\omega_0)|^k`, units m^(1−k), shape (F, A, K+1).

        Parameters
        ----------
        which : str
            ``"on"`` (with ``ff_gain``) or ``"off"`` (FF = 0).
        """
        if which not in ("on", "off"):
            raise ValueError(f"which must be 'on' or 'off', got {which!r}")
        Y = self.harmonics_on if which == "on" else self.harmonics_off
        k = np.arange(self.harmonics + 1)
        return Y / self.input_amplitude_m[..., None] ** k

    def index(self, f0_hz: float, amplitude_m: float) -> tuple[int, int]:
        """Grid indices ``(i, j)`` of a point of the map.

        Parameters
        ----------
        f0_hz : float
            One of the map's frequencies, Hz.
        amplitude_m : float
            One of the map's amplitudes, m.
        """
        i = np.flatnonzero(np.isclose(self.f0_hz, f0_hz, rtol=1e-9, atol=0.0))
        j = np.flatnonzero(np.isclose(self.amplitude_m, amplitude_m, rtol=1e-9, atol=0.0))
        if i.size != 1 or j.size != 1:
            raise ValueError(f"({f0_hz!r} Hz, {amplitude_m!r} m) is not a point of the map")
        return int(i[0]), int(j[0])

    def compare(self, measured: str, predicted: str, points, *, scale: float = 1.0,
                unit: str = "") -> list[dict]:
        """Rows ``predicted | measured | relative difference`` at some points of the map.

        Parameters
        ----------
        measured, predicted : str
            Names of two (F, A) attributes, e.g. ``"stick_time_off_s"`` and
            ``"stick_time_predicted_s"``.
        points : sequence of (float, float)
            ``(f0_hz, amplitude_m)`` points of the map.
        scale : float
            Factor applied to both values (e.g. 1e3 for ms).
        unit : str
            Unit after scaling, for the headers.
        """
        rows = []
        for f0, amp in points:
            i, j = self.index(f0, amp)
            rows.append(comparison_row(f"f0 = {f0:g} Hz, A = {1e3 * amp:g} mm",
                                       getattr(self, predicted)[i, j], getattr(self, measured)[i, j],
                                       scale=scale, unit=unit))
        return rows

    def table(self, values, *, scale: float = 1.0, fmt: str = ".3g",
              unit: str = "") -> list[dict]:
        """One row per frequency, one column per amplitude, for a markdown table.

        Parameters
        ----------
        values : str or numpy.ndarray
            The name of an (F, A) attribute (e.g. ``"cost_on"``) or an (F, A) array.
        scale : float
            Factor applied before formatting (e.g. 1e3 for mm).
        fmt : str
            Format of each number.
        unit : str
            Unit of the values, shown in the first column's header.
        """
        arr = getattr(self, values) if isinstance(values, str) else np.asarray(values)
        if arr.shape != (self.f0_hz.size, self.amplitude_m.size):
            raise ValueError(f"values must have shape {(self.f0_hz.size, self.amplitude_m.size)}")
        head = f"f0 (Hz) \\ A{f' [{unit}]' if unit else ''}"
        rows = []
        for i, f0 in enumerate(self.f0_hz):
            row = {head: f"{f0:g}"}
            for j, amp in enumerate(self.amplitude_m):
                row[f"{1e3 * amp:g} mm"] = format(scale * arr[i, j], fmt)
            rows.append(row)
        return rows


def _check_grid(name, values, validator):
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D sequence")
    for v in arr:
        validator(name, float(v))
    if np.any(np.diff(arr) <= 0):
        raise ValueError(f"{name} must be strictly increasing")
    return arr


def operating_map(f0_grid_hz=(0.25, 0.5, 1.0, 2.0, 4.0, 5.0, 10.0),
                  amplitude_grid_m=(0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2), *,
                  ff_gain: float = 2.0, coulomb_a: float = 2.0, friction: Friction | None = None,
                  noise_m: float = DEFAULT_NOISE_M, seed: int = 7, harmonics: int = 10,
                  periods: int | None = None, fs_hz: float = 10_000.0,
                  stribeck_substeps: int = 2, progress=None) -> OperatingMap:
    """Harmonics, cost, tracking error and stick time on a grid of (f0, A).

    At each grid point three batch simulations run on one reference: the
    noisy batch FF = 0, FF = ``ff_gain``, and the frictionless loop; the
    noisy run with ``ff_gain`` and the acceleration feedforward; and a
    noise-free batch FF = 0, ``ff_gain`` for the stick time (the noise's
    dither through the unfiltered D term breaks the stick phases, see
    :func:`velocity_dither_m_s`).  The default grid runs in about 2 s.

    Parameters
    ----------
    f0_grid_hz : sequence of float
        Excitation frequencies, Hz, increasing; each must divide ``fs_hz``
        into a whole number of samples per period.
    amplitude_grid_m : sequence of float
        Reference amplitudes, m, increasing.
    ff_gain : float
        Friction feedforward applied at every point, A (the paper's FF* = 2 A).
    coulomb_a : float
        F_c of the default Coulomb friction, A.
    friction : Friction or None
        The plant's friction instead of ``Coulomb(coulomb_a)``.
    noise_m : float
        Sensor-noise amplitude, m.
    seed : int
        Noise seed, the same at every point.
    harmonics : int
        K of the analysis (K·f0 must stay below fs/2).
    periods : int or None
        Periods per run; ``None``: :func:`default_periods` of each frequency.
    fs_hz : float
        Controller sample rate, Hz.
    stribeck_substeps : int
        RK4 sub-steps per sample for a Stribeck friction (the book checks
        that 2 gives the harmonics of 20 to four digits).
    progress : callable or None
        Called as ``progress(done, total)`` after each grid point.

    Returns
    -------
    OperatingMap

    Raises
    ------
    ValueError
        For an empty or unsorted grid, or a frequency or option the
        simulator rejects.

    Examples
    --------
    >>> m = operating_map((1.0, 2.0), (0.01, 0.1), periods=4)
    >>> m.cost_on.shape
    (2, 2)
    >>> bool(m.sticks[0, 0] and not m.sticks[1, 1])
    True
    """
    f0s = _check_grid("f0_grid_hz", f0_grid_hz, _validate.positive)
    amps = _check_grid("amplitude_grid_m", amplitude_grid_m, _validate.positive)
    ff_gain = _validate.nonnegative("ff_gain", ff_gain)
    friction = Coulomb(_validate.nonnegative("coulomb_a", coulomb_a)) if friction is None else friction
    if not isinstance(friction, Friction):
        raise ValueError(f"friction must be a Friction model, got {type(friction).__name__}")
    K = _validate.whole_number("harmonics", harmonics, minimum=2)
    if periods is not None:
        periods = _validate.whole_number("periods", periods, minimum=3)
    none = friction.scaled(0.0)  # same Stribeck velocity, so it can share the batch
    shape = (f0s.size, amps.size)
    out = {name: np.zeros(shape) for name in (
        "cost_off", "cost_on", "cost_acceleration", "rms_error_off_m", "rms_error_on_m",
        "rms_error_acceleration_m", "rms_error_linear_m", "stick_time_off_s", "stick_time_on_s",
        "stick_time_predicted_s", "input_amplitude_m")}
    Y_off = np.zeros(shape + (K + 1,))
    threshold = np.array([friction.coulomb_a / stick_threshold_a(amplitude_m=1.0, f0_hz=float(f))
                          for f in f0s])
    linear = np.array([[linear_error_rms_m(amplitude_m=float(a), f0_hz=float(f)) for a in amps]
                       for f in f0s])
    Y_on = np.zeros(shape + (K + 1,))
    per_f = np.array([default_periods(f) if periods is None else periods for f in f0s], dtype=int)
    total, done = f0s.size * amps.size, 0
    for i, f0 in enumerate(f0s):
        for j, amp in enumerate(amps):
            kw = dict(f0_hz=float(f0), amplitude_m=float(amp), periods=int(per_f[i]), fs_hz=fs_hz,
                      stribeck_substeps=stribeck_substeps)
            noisy = simulate_batch([0.0, ff_gain, 0.0], [friction, friction, none], noise_m=noise_m,
                                   seed=seed, store=("x", "y"), **kw)
            acc = simulate_batch([ff_gain], friction, noise_m=noise_m, seed=seed,
                                 acceleration_ff=True, store=("x", "y"), **kw)
            clean = simulate_batch([0.0, ff_gain], friction, noise_m=0.0, store=("x",), **kw)
            a_noisy = analyze_simulation(noisy, harmonics=K)
            a_acc = analyze_simulation(acc, harmonics=K)
            cost = np.atleast_1d(hosidf_cost(a_noisy))
            out["cost_off"][i, j], out["cost_on"][i, j] = cost[0], cost[1]
            out["cost_acceleration"][i, j] = np.atleast_1d(hosidf_cost(a_acc))[0]
            Y_off[i, j], Y_on[i, j] = a_noisy.amplitude[0], a_noisy.amplitude[1]
            out["input_amplitude_m"][i, j] = abs(a_noisy.U[1])
            start = noisy.t.size // int(per_f[i])
            err = noisy.r[start:] - noisy.x[:, start:]
            rms = np.sqrt(np.mean(err**2, axis=-1))
            out["rms_error_off_m"][i, j], out["rms_error_on_m"][i, j] = rms[0], rms[1]
            out["rms_error_linear_m"][i, j] = rms[2]
            out["rms_error_acceleration_m"][i, j] = np.sqrt(np.mean((acc.r[start:] - acc.x[0, start:])**2))
            st = stick_time_per_reversal_s(clean)
            out["stick_time_off_s"][i, j], out["stick_time_on_s"][i, j] = st[0], st[1]
            out["stick_time_predicted_s"][i, j] = stick_time_s(
                coulomb_a=friction.coulomb_a, amplitude_m=float(amp), f0_hz=float(f0))
            done += 1
            if progress is not None:
                progress(done, total)
    return OperatingMap(f0_hz=f0s, amplitude_m=amps, periods=per_f, ff_gain=ff_gain,
                        friction=friction, noise_m=float(noise_m), seed=seed, harmonics=K,
                        harmonics_off=Y_off, harmonics_on=Y_on, stick_threshold_amplitude_m=threshold,
                        rms_error_linear_predicted_m=linear, **out)
