"""HOSIDFs of a static nonlinearity, computed from one period of its response to a cosine."""

from __future__ import annotations

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.hosidf.spectra import single_sided_spectra

__all__ = ["static_hosidf"]


def static_hosidf(nonlinearity, amplitude: float, harmonics: int = 9,
                  n_samples: int = 4096) -> np.ndarray:
    """HOSIDFs of a static nonlinearity y = f(u) for u = γ cos θ.

    Parameters
    ----------
    nonlinearity : callable
        Vectorised f(u).
    amplitude : float
        γ > 0.
    harmonics : int
        Highest harmonic K.
    n_samples : int
        Samples of one period (> 2K).

    Returns
    -------
    numpy.ndarray, complex, shape (K + 1,)
        :math:`H_k = Y(k\\omega_0)/U(\\omega_0)^k`.

    Examples
    --------
    >>> H = static_hosidf(np.sign, 1.0, harmonics=3)
    >>> np.round(np.abs(H[1:]), 4).tolist()  # 4/(pi k) for odd k
    [1.2732, 0.0, 0.4244]
    """
    gamma = _validate.positive("amplitude", amplitude)
    K = _validate.whole_number("harmonics", harmonics, minimum=1)
    M = _validate.whole_number("n_samples", n_samples, minimum=2 * K + 2)
    theta = 2.0 * np.pi * np.arange(M) / M
    u = gamma * np.cos(theta)
    y = np.asarray(nonlinearity(u), dtype=float)
    spectra = single_sided_spectra(np.stack([u, y])[:, None, :], K, fs_hz=float(M), f0_hz=1.0)
    U1 = spectra[0, 0, 1]
    return spectra[1, 0] / U1 ** np.arange(K + 1)
