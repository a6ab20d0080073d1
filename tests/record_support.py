"""A record with known harmonics, shared by the HOSIDF and cost tests: a sine input of amplitude
U and an output that adds a 3rd and a 5th harmonic of known amplitude (and optionally a DC
offset) over uniform noise, 9 periods of 1 Hz at 1 kHz."""

import numpy as np

FS, F0, PERIODS = 1000.0, 1.0, 9
U, A3, A5 = 0.1, 1e-3, 4e-4  # input amplitude (m) and the two harmonics of the output (m)


def known_harmonics_record(u_amp=U, a3=A3, a5=A5, dc=0.0, noise=1e-7, seed=11):
    """``(u, y)``: the input and an output with harmonics a3, a5 (m), dc and noise ±noise."""
    t = np.arange(int(PERIODS * FS / F0)) / FS
    w = 2 * np.pi * F0
    u = u_amp * np.sin(w * t)
    g = np.random.default_rng(seed)
    y = (dc + u + a3 * np.sin(3 * w * t + 0.4) + a5 * np.sin(5 * w * t - 1.1)
         + g.uniform(-noise, noise, t.size))
    return u, y
