"""Whole periods of a record and their single-sided spectra (the bins of Eq. 1–2).

:func:`cut_periods` cuts a signal into whole periods of the excitation;
:func:`single_sided_spectra` takes each period's bins at :math:`k\\omega_0`,
twice the two-sided DFT bin for :math:`\\omega > 0`, so that
:math:`a\\cos(k\\omega_0 t + \\varphi)` has bin :math:`a e^{j\\varphi}`.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab import _validate

__all__ = ["cut_periods", "single_sided_spectra"]


def cut_periods(signal, fs_hz: float, f0_hz: float, skip_periods: int = 1) -> np.ndarray:
    """Cut a signal into whole periods of the excitation.

    Parameters
    ----------
    signal : array_like, shape (..., n)
        Samples at ``fs_hz``; leading axes (a batch) are kept.
    fs_hz : float
        Sample rate, Hz; must be a whole multiple of ``f0_hz``.
    f0_hz : float
        Excitation frequency, Hz.
    skip_periods : int
        Periods dropped at the start (the transient), default 1.

    Returns
    -------
    numpy.ndarray, shape (..., N, P)
        The N whole periods after the skipped ones, P = fs/f0 samples each
        (an incomplete last period is dropped).

    Raises
    ------
    ValueError
        If fs/f0 is not a whole number, or no whole period is left.
    """
    fs_hz = _validate.positive("fs_hz", fs_hz)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    skip_periods = _validate.whole_number("skip_periods", skip_periods)
    x = _validate.real_array("signal", signal, finite=False)
    P = _validate.whole_multiple("fs_hz", fs_hz, f0_hz, n_periods=x.shape[-1] * f0_hz / fs_hz)
    n_periods = x.shape[-1] // P - skip_periods
    if n_periods < 1:
        raise ValueError(f"the signal holds {x.shape[-1] // P} whole periods of {P} samples; "
                         f"after skip_periods = {skip_periods} none is left")
    start = skip_periods * P
    return x[..., start:start + n_periods * P].reshape(*x.shape[:-1], n_periods, P)


def single_sided_spectra(periods, harmonics: int, *, fs_hz: float, f0_hz: float,
                         first_period: int = 0, t0_s: float = 0.0) -> np.ndarray:
    """Single-sided spectrum of each period at the harmonics k = 0…K.

    Parameters
    ----------
    periods : array_like, shape (..., N, P)
        Output of :func:`cut_periods`.
    harmonics : int
        Highest harmonic K (< P/2).
    fs_hz, f0_hz : float
        Sample and excitation rates, Hz.
    first_period : int
        Index of the first period in the original record (its skipped periods).
    t0_s : float
        Time of the record's first sample, s: phases are referred to t = 0.

    Returns
    -------
    numpy.ndarray, complex, shape (..., N, K + 1)
        Bin k of period n equals :math:`a e^{j\\varphi}` for a component
        :math:`a\\cos(k\\omega_0 t + \\varphi)` (t measured from 0).
    """
    p = np.asarray(periods, dtype=float)
    P = p.shape[-1]
    K = _validate.whole_number("harmonics", harmonics, minimum=1)
    if K >= P / 2:
        raise _validate.ParameterError(f"{{0}} must be below P/2 = {P / 2:g} (the Nyquist bin), got {K}",
                                       "harmonics")
    Y = np.fft.rfft(p, axis=-1)[..., :K + 1] / P
    Y[..., 1:] *= 2.0
    N = p.shape[-2]
    k = np.arange(K + 1)
    t_start = t0_s + (first_period + np.arange(N)) * (P / fs_hz)  # start of each period
    rotation = np.exp(-2j * np.pi * f0_hz * np.outer(t_start, k))  # (N, K+1)
    return Y * rotation
