"""The describing function and HOSIDFs of sgn, from its Fourier integral."""

from __future__ import annotations

import math

import numpy as np

from shaketable_lab import _validate

__all__ = ["sign_fourier_coefficients", "sign_describing_function", "sign_hosidf"]


def sign_fourier_coefficients(harmonics: int) -> np.ndarray:
    """Sine-series coefficients :math:`b_k` of :math:`\\mathrm{sgn}(\\sin\\theta)`, k = 0…K.

    From :math:`b_k = \\tfrac{1}{\\pi}\\int_0^{2\\pi}\\mathrm{sgn}(\\sin\\theta)\\sin k\\theta\\,d\\theta
    = \\tfrac{2}{\\pi k}(1 - \\cos k\\pi)`: :math:`4/(\\pi k)` for odd k, 0 for even k
    (and :math:`b_0 = 0`).

    Parameters
    ----------
    harmonics : int
        Highest harmonic K (>= 1).

    Returns
    -------
    numpy.ndarray
        Shape (K + 1,).

    Examples
    --------
    >>> np.round(sign_fourier_coefficients(3) * np.pi / 4, 6).tolist()
    [0.0, 1.0, 0.0, 0.333333]
    """
    K = _validate.whole_number("harmonics", harmonics, minimum=1)
    k = np.arange(K + 1)
    b = np.zeros(K + 1)
    odd = k % 2 == 1
    b[odd] = 4.0 / (np.pi * k[odd])
    return b


def sign_describing_function(amplitude: float) -> float:
    """Classic describing function :math:`N(a) = 4/(\\pi a)` of the ideal relay sgn.

    Parameters
    ----------
    amplitude : float
        Amplitude a of the sinusoidal input (> 0).

    Examples
    --------
    >>> round(sign_describing_function(4 / np.pi), 12)
    1.0
    """
    return 4.0 / (math.pi * _validate.positive("amplitude", amplitude))


def sign_hosidf(amplitude: float, harmonics: int) -> np.ndarray:
    """HOSIDFs :math:`H_k = Y_k / U^k` of sgn for the input :math:`u = a\\cos\\theta`.

    The output :math:`\\mathrm{sgn}(\\cos\\theta)` has cosine coefficients
    :math:`(-1)^{(k-1)/2}\\,4/(\\pi k)` for odd k, so
    :math:`H_k = (-1)^{(k-1)/2}\\,4/(\\pi k\\,a^k)` — real, alternating in sign,
    zero for even k.  :math:`H_1` is :func:`sign_describing_function`.
    Comparable with :func:`shaketable_lab.hosidf.static_hosidf` of ``numpy.sign``.

    Parameters
    ----------
    amplitude : float
        Input amplitude a (> 0).
    harmonics : int
        Highest harmonic K (>= 1).

    Returns
    -------
    numpy.ndarray
        Complex, shape (K + 1,); index 0 (DC) is 0.

    Examples
    --------
    >>> np.round(sign_hosidf(1.0, 3).real * np.pi / 4, 6).tolist()
    [0.0, 1.0, 0.0, -0.333333]
    """
    a = _validate.positive("amplitude", amplitude)
    b = sign_fourier_coefficients(harmonics)
    k = np.arange(b.size)
    sign = np.where(k % 4 == 3, -1.0, 1.0)
    return (sign * b / a ** k).astype(complex)
