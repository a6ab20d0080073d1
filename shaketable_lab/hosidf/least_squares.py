"""Estimation on a measured record: the least-squares harmonic fit and the f0 estimate.

:func:`harmonic_least_squares` gives the per-period single-sided bins for any fs/f0 (the DFT's
when fs/f0 is whole); :func:`estimate_frequency` finds the frequency, amplitude and DC of the
dominant sinusoid by a least-squares fit.
"""

from __future__ import annotations

import numpy as np

__all__ = ["estimate_frequency", "sine_fit", "harmonic_least_squares"]


def estimate_frequency(u, fs_hz: float) -> tuple:
    """Frequency, amplitude and DC of the dominant sinusoid of ``u``, by a least-squares fit.

    A Hann-windowed FFT peak, interpolated, starts three Gauss–Newton steps
    on :math:`u \\approx c + a\\cos\\omega t + b\\sin\\omega t`.  On a long record the
    steps run on block means of ``q`` samples (at least 64 blocks per period of the peak):
    a block mean of a sinusoid is the same sinusoid at the block's centre, scaled by a
    constant, so the frequency is unchanged and the fit is ``q`` times cheaper.  The amplitude
    and DC come from one linear fit on every sample at the estimated frequency.

    Parameters
    ----------
    u : array_like
        Samples.
    fs_hz : float
        Sample rate, Hz.

    Returns
    -------
    tuple of float
        ``(f_hz, amplitude, dc)``.

    Examples
    --------
    >>> t = np.arange(5000) / 1000.0
    >>> f, a, c = estimate_frequency(0.2 + 3 * np.cos(2 * np.pi * 1.234 * t + 1), 1000.0)
    >>> round(f, 6), round(a, 6), round(c, 6)
    (1.234, 3.0, 0.2)
    """
    u = np.asarray(u, float)
    n = u.size
    spec = np.abs(np.fft.rfft((u - u.mean()) * np.hanning(n)))
    k = int(np.argmax(spec[1:])) + 1
    if 1 <= k < spec.size - 1:
        a, b, c = np.log(spec[k - 1:k + 2] + 1e-300)
        k = k + 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else k
    w = 2 * np.pi * k / n  # rad/sample
    q = max(1, int(2 * np.pi / w / 64))  # samples per block: >= 64 blocks per period
    m = n // q
    if q > 1 and m >= 256:
        ub = u[:m * q].reshape(m, q).mean(axis=1)
        centre = (q - 1) / 2 + q * np.arange(m)  # the block means' sample times
    else:
        ub, centre = u, np.arange(n, dtype=float)
    mid = (n - 1) / 2
    tt = (centre - mid) / n  # centred and scaled: well-conditioned normal equations
    ones = np.ones(tt.size)
    for _ in range(3):  # Gauss-Newton on the frequency
        cw, sw = np.cos(w * n * tt), np.sin(w * n * tt)
        coef = _solve(np.vstack([ones, cw, sw]), ub)
        deriv = n * tt * (-coef[1] * sw + coef[2] * cw)
        res = ub - (coef[0] + coef[1] * cw + coef[2] * sw)
        w += _solve(np.vstack([ones, cw, sw, deriv]), res)[3]
    coef, _ = sine_fit(u, w)
    return float(w * fs_hz / (2 * np.pi)), float(np.hypot(coef[1], coef[2])), float(coef[0])


_CHUNK = 1 << 18
"""Samples per chunk of :func:`sine_fit`: its temporaries stay at a few MB on any record."""


def _chunk_regressors(start: int, stop: int, w: float, mid: float) -> np.ndarray:
    phase = w * (np.arange(start, stop) - mid)
    return np.vstack([np.ones(stop - start), np.cos(phase), np.sin(phase)])


def sine_fit(u, w: float, *, residual: bool = False) -> tuple:
    """Least-squares fit of :math:`c + a\\cos w n' + b\\sin w n'` at a known frequency, in chunks.

    :math:`n' = n - (N-1)/2` is the centred sample index.  The normal equations
    are summed over chunks of :data:`_CHUNK` samples, so a record of any length
    needs no regressor matrix of its own size.

    Parameters
    ----------
    u : array_like, shape (N,)
        Samples.
    w : float
        Frequency, rad/sample.
    residual : bool
        Also return the residual :math:`u - \\hat u` (one array of N samples).

    Returns
    -------
    tuple
        ``(coef, residual)``: ``coef = (c, a, b)`` and the residual, or None.

    Examples
    --------
    >>> phase = 0.1 * (np.arange(1000) - 499.5)
    >>> coef, res = sine_fit(1.5 + 2 * np.cos(phase) + 0.5 * np.sin(phase), 0.1, residual=True)
    >>> np.round(coef, 9).tolist(), bool(np.max(np.abs(res)) < 1e-9)  # (c, a, b)
    ([1.5, 2.0, 0.5], True)
    """
    u = np.asarray(u, float)
    n, mid = u.size, (u.size - 1) / 2
    gram, rhs = np.zeros((3, 3)), np.zeros(3)
    for start in range(0, n, _CHUNK):
        stop = min(start + _CHUNK, n)
        A = _chunk_regressors(start, stop, w, mid)
        gram += A @ A.T
        rhs += A @ u[start:stop]
    coef = np.linalg.solve(gram, rhs)
    if not residual:
        return coef, None
    out = np.empty(n)
    for start in range(0, n, _CHUNK):
        stop = min(start + _CHUNK, n)
        np.subtract(u[start:stop], coef @ _chunk_regressors(start, stop, w, mid),
                    out=out[start:stop])
    return coef, out


def _solve(A, b):
    """Least squares by the (small) normal equations: rows of ``A`` are the regressors."""
    return np.linalg.solve(A @ A.T, A @ b)


def harmonic_least_squares(x, t_s, *, f0_hz: float, harmonics: int, t_start_s: float,
                           n_periods: int) -> np.ndarray:
    """Per-period single-sided bins k = 0…K by a least-squares harmonic fit.

    Works for any fs/f0; for a whole number it equals the DFT of
    :func:`~shaketable_lab.hosidf.single_sided_spectra`.  (It could move to
    :mod:`~shaketable_lab.hosidf`.)

    Parameters
    ----------
    x : array_like, shape (n,) or (m, n)
        Samples (rows: several signals on the same grid).
    t_s : array_like, shape (n,)
        Sample times, s.
    f0_hz : float
        Excitation frequency, Hz.
    harmonics : int
        K.
    t_start_s : float
        Start of the first period analysed, s.
    n_periods : int
        N periods of 1/f0 from ``t_start_s``.

    Returns
    -------
    numpy.ndarray, complex, shape (N, K + 1) or (m, N, K + 1)
        Bin k equals :math:`a e^{j\\varphi}` for :math:`a\\cos(k\\omega_0 t + \\varphi)`.
    """
    single = np.ndim(x) == 1
    x = np.atleast_2d(np.asarray(x, float))
    t = np.asarray(t_s, float)
    K = int(harmonics)
    T0 = 1.0 / f0_hz
    k = np.arange(K + 1)
    out = np.empty((x.shape[0], n_periods, K + 1), complex)
    edges = np.searchsorted(t, t_start_s + T0 * np.arange(n_periods + 1) - 1e-9 * T0)
    for p in range(n_periods):
        sl = slice(edges[p], edges[p + 1])
        ph = 2 * np.pi * f0_hz * np.outer(t[sl], k[1:])
        A = np.column_stack([np.ones(ph.shape[0]), np.cos(ph), np.sin(ph)])
        coef = np.linalg.lstsq(A, x[:, sl].T, rcond=None)[0]  # (2K+1, m)
        out[:, p, 0] = coef[0]
        out[:, p, 1:] = (coef[1:K + 1] - 1j * coef[K + 1:]).T
    return out[0] if single else out


def _robust_noise(x) -> float:
    """White-noise σ from the median absolute deviation of first differences (in place)."""
    d = np.diff(np.asarray(x, float))
    d -= np.median(d)
    np.abs(d, out=d)
    return float(1.4826 * np.median(d, overwrite_input=True) / np.sqrt(2.0))
