"""References and sensor noise.

* :class:`SineReference` — :math:`r(t) = A \\sin(2\\pi f_0 t)`, the test
  signal of the paper (A = 0.1 m, f_0 = 1 Hz by default), with its exact
  derivatives.
* :class:`SampledReference` — any reference given as samples at the
  controller rate; its derivatives are central differences
  (:func:`numpy.gradient`).
* :func:`uniform_noise` — sensor noise uniform on :math:`(-a, a)` metres,
  one draw per controller sample, from a seeded
  :class:`numpy.random.Generator`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from shaketable_lab import _validate

__all__ = ["MIN_F0_HZ", "SineReference", "SampledReference", "uniform_noise", "as_generator"]


MIN_F0_HZ = 1e-6
"""Lowest reference frequency, Hz (below it a period outlasts any experiment: 11.6 days)."""


@dataclass(frozen=True)
class SineReference:
    """Sinusoidal position reference :math:`r(t) = A\\sin(2\\pi f_0 t)`.

    Parameters
    ----------
    amplitude_m : float
        Amplitude :math:`A`, m (> 0; paper: 0.1 m = 10 cm).
    f0_hz : float
        Frequency :math:`f_0`, Hz (> 0).
    """

    amplitude_m: float = 0.1
    f0_hz: float = 1.0

    def __post_init__(self):
        _validate.positive("amplitude_m", self.amplitude_m)
        if _validate.positive("f0_hz", self.f0_hz) < MIN_F0_HZ:
            raise _validate.ParameterError(
                f"{{0}} must be at least {MIN_F0_HZ:g} Hz (a period of {1 / MIN_F0_HZ / 86400:.3g} "
                f"days), got {_validate.show(self.f0_hz)}", "f0_hz")

    def sample(self, n_samples: int, fs_hz: float):
        """Return ``t, r, dr/dt, d²r/dt²`` at ``n_samples`` instants ``k/fs_hz``.

        The arrays are read-only and cached: sliders and batches re-use them.
        """
        return _sine_samples(float(self.amplitude_m), float(self.f0_hz), int(n_samples),
                             float(fs_hz))


@lru_cache(maxsize=16)
def _sine_samples(amplitude_m, f0_hz, n_samples, fs_hz):
    t = np.arange(n_samples) / fs_hz
    w = 2.0 * math.pi * f0_hz
    s, c = np.sin(w * t), np.cos(w * t)
    out = (t, amplitude_m * s, amplitude_m * w * c, -amplitude_m * w * w * s)
    for a in out:
        a.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class SampledReference:
    """A reference given as samples at the controller rate.

    Parameters
    ----------
    position_m : array_like
        Reference samples, m, at instants ``k / fs_hz`` (at least 3, finite).
    fs_hz : float
        Their sample rate, Hz, which must equal the simulator's ``fs_hz``
        (another rate is refused, not resampled).
    f0_hz : float or None
        The fundamental frequency, Hz, if the signal is periodic (used for
        period-based metrics and analysis); ``None`` otherwise.
    """

    position_m: np.ndarray
    fs_hz: float
    f0_hz: float | None = None

    def __post_init__(self):
        r = _validate.real_array("position_m", self.position_m, finite=False)
        if r.ndim != 1 or r.size < 3:
            raise _validate.ParameterError(f"{{0}} must be a 1-D array of at least 3 samples, got "
                                           f"shape {r.shape}", "position_m")
        if not np.all(np.isfinite(r)):
            raise _validate.ParameterError("{0} must contain only finite values", "position_m")
        if not np.any(r):
            raise _validate.ParameterError("{0} is zero everywhere: a reference must move (the "
                                           "percentages of the tracking metrics are relative to "
                                           "its peak)", "position_m")
        object.__setattr__(self, "position_m", r)
        _validate.positive("fs_hz", self.fs_hz)
        if self.f0_hz is not None:
            _validate.positive("f0_hz", self.f0_hz)

    def sample(self, n_samples: int, fs_hz: float | None = None):
        """Return ``t, r, dr/dt, d²r/dt²`` for the first ``n_samples`` samples.

        Parameters
        ----------
        n_samples : int
            How many samples, from the first (at most the reference's length).
        fs_hz : float or None
            The rate the caller runs at, Hz; it must be the reference's own
            ``fs_hz`` (``None``: that rate).  Read at another rate, the samples
            would stand for another duration and their derivatives would be
            scaled wrongly, so it is refused rather than resampled.

        Raises
        ------
        ValueError
            For more samples than the reference holds, or another rate.
        """
        if fs_hz is not None and fs_hz != self.fs_hz:
            raise _validate.ParameterError(
                f"{{0}} = {fs_hz:g} Hz must equal the sampled reference's rate "
                f"{self.fs_hz:g} Hz (its samples would stand for "
                f"{self.position_m.size / fs_hz:.6g} s instead of "
                f"{self.position_m.size / self.fs_hz:.6g} s); resample the reference first",
                "fs_hz")
        if n_samples > self.position_m.size:
            raise ValueError(f"the reference has only {self.position_m.size} samples, "
                             f"{n_samples} were asked for")
        r = self.position_m[:n_samples]
        dt = 1.0 / self.fs_hz
        rdot = np.gradient(r, dt)
        return np.arange(n_samples) * dt, r, rdot, np.gradient(rdot, dt)


def as_generator(seed) -> np.random.Generator:
    """A :class:`numpy.random.Generator` from a seed (int) or an existing generator.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        A whole number >= 0 (a type error otherwise), or a generator, returned as it is.
    """
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise _validate.ParameterTypeError("{0} must be a whole number >= 0 or a numpy "
                                           f"Generator, got {type(seed).__name__}", "seed")
    if seed < 0:
        raise _validate.ParameterError(f"{{0}} must be a whole number >= 0 or a numpy Generator, "
                                       f"got {_validate.show(seed)}", "seed")
    return np.random.default_rng(int(seed))


def uniform_noise(amplitude_m: float, n_samples: int, seed=0) -> np.ndarray:
    """Sensor noise uniform on ``(-amplitude_m, amplitude_m)``, one value per sample.

    Parameters
    ----------
    amplitude_m : float
        Half-width :math:`a` of the distribution, m (>= 0; 0 gives zeros).
    n_samples : int
        Number of samples.
    seed : int or numpy.random.Generator
        The same seed gives the same noise.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> bool(np.array_equal(uniform_noise(1e-4, 5, seed=3), uniform_noise(1e-4, 5, seed=3)))
    True
    """
    amplitude_m = _validate.nonnegative("noise_m", amplitude_m)
    n_samples = _validate.whole_number("n_samples", n_samples)
    rng = as_generator(seed)
    if amplitude_m == 0.0:
        return np.zeros(n_samples)
    return rng.uniform(-amplitude_m, amplitude_m, n_samples)
