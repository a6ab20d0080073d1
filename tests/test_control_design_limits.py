"""The sampled loop's limits and derivative-filter table in ``control_design``, each checked
against a computation written out here rather than against the code's own output.

The reference is the loop written as a transition matrix on the state
``[x_k, v_k, e_{k-1}, d_{k-1}]`` (error ``e_k = r_k - x_k``, filtered backward difference
``d_k = a d_{k-1} + (1 - a)(e_k - e_{k-1}) f_s``, current ``i_k = K_P e_k + K_D d_k`` held over
the sample, stage ``K_f x'' = i``); its eigenvalues are the loop's poles.  The frequency response
``X/R = C P_d / (1 + C P_d)`` is evaluated pointwise at ``z = e^{j 2π f / f_s}`` from the
controller ``C(z)`` and the hold equivalent ``P_d(z)`` as complex numbers.

* :func:`minimum_stable_sample_rate`: equal to a bisection on the transition matrix's spectral
  radius, with and without a derivative filter (whose lag raises the limit); stable at the
  returned rate, unstable a hair below it, to
  the stated 1e-6 relative (also where the search must first raise its upper end, and for a loop
  whose limit is far below 1 Hz); the unfiltered limit against the closed form of the Jury
  determinant; the message naming ``derivative_cutoff_hz`` when no rate below 1 GHz works.
* :func:`minimum_stable_derivative_cutoff`: the default 10 kHz, the bracket to 1e-4 relative at
  other rates, ``None`` when no cutoff below fs/2 is stable, the message naming ``fs_hz``.
* :func:`peak_magnitude` of a discrete system against a dense evaluation of ``|H(e^{jωT})|``.
* :func:`sampled_pair_damping` with a derivative filter, and ``(nan, nan)`` when all poles are real.
* :func:`derivative_filter_table`: exact keys, and every value of every row recomputed (the
  filter pole, the complex pair, the real pole's frequency ``-f_s ln|z|/2π``, the step overshoot,
  the peak of ``|X/R|`` from 0.1 Hz, the noise current from the controller's impulse response),
  with the defaults and with a slow loop whose peak lies below 1 Hz.
* the parameter-named messages of :func:`noise_current_rms` and
  :func:`sampled_characteristic_polynomial`.
"""

from __future__ import annotations

import math
import re

import control
import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from scipy.signal import lfilter

from shaketable_lab._validate import ParameterError
from shaketable_lab.model.control_design import (PAPER_GAINS, design_pd, noise_current_rms,
                                                 peak_magnitude)
from shaketable_lab.model.sampled_loop import (derivative_filter_table,
                                               minimum_stable_derivative_cutoff,
                                               minimum_stable_sample_rate,
                                               sampled_characteristic_polynomial,
                                               sampled_pair_damping)

KEYS = ["cutoff, Hz", "alpha", "pair zeta", "pair f_n, Hz", "real pole, Hz",
        "step overshoot, %", "peak |X/R|, dB", "noise current RMS, A"]


# ---------------------------------------------------------------------------------------------
# the reference loop, written out here


def _alpha(fs_hz, cutoff_hz):
    return 0.0 if cutoff_hz is None else math.exp(-2.0 * math.pi * cutoff_hz / fs_hz)


def _transition(gains, fs_hz, cutoff_hz=None):
    """``(A, B)`` of the sampled loop: state ``[x, v, e_prev, d_prev]``, input ``r_k``."""
    T, a = 1.0 / fs_hz, _alpha(fs_hz, cutoff_hz)
    K_f, K_P, K_D = gains.K_f, gains.K_P, gains.K_D
    # every signal as (row on the state, coefficient of r_k)
    e = (np.array([-1.0, 0.0, 0.0, 0.0]), 1.0)
    d = (a * np.array([0.0, 0.0, 0.0, 1.0]) + (1 - a) * fs_hz * (e[0] - np.array([0, 0, 1.0, 0])),
         (1 - a) * fs_hz * e[1])
    i = (K_P * e[0] + K_D * d[0], K_P * e[1] + K_D * d[1])
    A = np.array([np.array([1.0, T, 0, 0]) + T * T / (2 * K_f) * i[0],
                  np.array([0.0, 1.0, 0, 0]) + T / K_f * i[0], e[0], d[0]])
    B = np.array([T * T / (2 * K_f) * i[1], T / K_f * i[1], e[1], d[1]])
    return A, B


def _poles(gains, fs_hz, cutoff_hz=None):
    """The loop's poles (the state's structural pole at z = 0 left out)."""
    lam = np.linalg.eigvals(_transition(gains, fs_hz, cutoff_hz)[0])
    return lam[np.abs(lam) > 1e-9]


def _radius(gains, fs_hz, cutoff_hz=None):
    return float(np.max(np.abs(_poles(gains, fs_hz, cutoff_hz))))


def _pair(gains, fs_hz, cutoff_hz=None):
    """(zeta, f_n) of the complex pair mapped by s = f_s ln z, or None if all poles are real."""
    lam = _poles(gains, fs_hz, cutoff_hz)
    upper = lam[lam.imag > 1e-9 * np.abs(lam)]
    if upper.size == 0:
        return None
    assert upper.size == 1
    s = fs_hz * np.log(upper[0])
    return -s.real / abs(s), abs(s) / (2 * math.pi)


def _real_pole_hz(gains, fs_hz, cutoff_hz=None):
    lam = _poles(gains, fs_hz, cutoff_hz)
    real = lam[np.abs(lam.imag) <= 1e-9 * np.abs(lam)].real
    return float(np.min(-fs_hz * np.log(np.abs(real)) / (2 * math.pi)))


def _x_over_r(gains, fs_hz, cutoff_hz, f_hz):
    """|X/R| at z = e^{j2πf/fs}: C(z) P_d(z) / (1 + C(z) P_d(z)), pointwise."""
    a, T = _alpha(fs_hz, cutoff_hz), 1.0 / fs_hz
    z = np.exp(2j * np.pi * np.asarray(f_hz, dtype=float) / fs_hz)
    C = gains.K_P + gains.K_D * fs_hz * (1 - a) * (z - 1) / (z - a)
    P = T * T * (z + 1) / (2 * gains.K_f * (z - 1) ** 2)
    return np.abs(C * P / (1 + C * P))


def _dense_peak(mag, f_lo, f_hi, n=20001):
    """(f, max) of ``mag`` on [f_lo, f_hi]: a dense log grid, then a local refinement."""
    f = np.geomspace(f_lo, f_hi, n)
    m = mag(f)
    k = int(np.argmax(m))
    assert 0 < k < n - 1, "the maximum must lie inside the band"
    res = minimize_scalar(lambda u: -float(mag(math.exp(u))), method="bounded",
                          bounds=(math.log(f[k - 1]), math.log(f[k + 1])),
                          options={"xatol": 1e-12})
    return math.exp(res.x), max(-res.fun, float(m[k]))


def _step_overshoot_percent(gains, fs_hz, cutoff_hz, n=20000):
    A, B = _transition(gains, fs_hz, cutoff_hz)
    s, peak = np.zeros(4), 0.0
    for _ in range(n):  # x_0 = 0, then r_k = 1 for every k >= 0
        s = A @ s + B
        peak = max(peak, s[0])
    assert abs(s[0] - 1.0) < 1e-9  # settled on the unit step
    return 100.0 * (peak - 1.0)


def _noise_current_rms(a_m, gains, fs_hz, cutoff_hz):
    """σ·sqrt(Σ h_k²) for the controller's impulse response to the noise, from the recursion."""
    al = _alpha(fs_hz, cutoff_hz)
    e = np.zeros(40000)
    e[0] = -1.0  # the noise enters the error with a minus sign
    d = lfilter([(1 - al) * fs_hz, -(1 - al) * fs_hz], [1.0, -al], e)
    h = gains.K_P * e + gains.K_D * d
    return a_m / math.sqrt(3.0) * math.sqrt(float(np.sum(h * h)))


def _unfiltered_limit_hz(gains):
    """Root of ζx² + (1 + 4ζ²)x − 4ζ = 0 in x = ω_n T (the Jury determinant of the cubic)."""
    zeta = gains.K_D / (2 * math.sqrt(gains.K_P * gains.K_f))
    w_n = math.sqrt(gains.K_P / gains.K_f)
    b = 1 + 4 * zeta * zeta
    x = (-b + math.sqrt(b * b + 16 * zeta * zeta)) / (2 * zeta)
    return w_n / x


def test_the_reference_loop_is_the_librarys_loop():
    """The transition matrix has the poles of the library's polynomial (with and without filter)."""
    for fs_hz, fc in ((10_000.0, None), (2000.0, 100.0), (500.0, 40.0)):
        np.testing.assert_allclose(
            np.sort_complex(_poles(PAPER_GAINS, fs_hz, fc)),
            np.sort_complex(np.roots(sampled_characteristic_polynomial(PAPER_GAINS, fs_hz, fc))),
            rtol=1e-9, atol=1e-12)


# ---------------------------------------------------------------------------------------------
# minimum_stable_sample_rate


@pytest.mark.parametrize("gains, cutoff_hz", [
    (PAPER_GAINS, None),
    (PAPER_GAINS, 10.0),
    (PAPER_GAINS, 50.0),
    (design_pd(0.75, 150.0), None),   # limit ~1205 Hz: above the search's first upper end, 1 kHz
    (design_pd(0.75, 0.001), None),   # limit ~0.008 Hz: far below 1 Hz
    (design_pd(0.3, 40.0), 50.0),
], ids=["paper", "paper-30Hz", "paper-50Hz", "fast", "slow", "light-damping-filtered"])
def test_stable_at_the_returned_rate_and_unstable_just_below_it(gains, cutoff_hz):
    fs = minimum_stable_sample_rate(gains, cutoff_hz)
    assert _radius(gains, fs * (1 + 1e-9), cutoff_hz) < 1.0
    # the stated precision: 1e-6 relative (a little more for the unstable side's bracket)
    assert _radius(gains, fs * (1 - 1.01e-6), cutoff_hz) > 1.0


# (800, 1e5): limit ≈ 5.03e8 Hz, between the search's last bracket below 1 GHz (4^n·1 kHz ≈ 2.7e8)
# and 1 GHz, which the search once refused
@pytest.mark.parametrize("zeta, f_n", [(0.75, 15.0), (0.75, 150.0), (0.75, 0.001), (2.0, 3.0),
                                       (800.0, 1e5)])
def test_the_unfiltered_limit_is_the_closed_form_to_one_part_per_million(zeta, f_n):
    g = design_pd(zeta, f_n)
    exact, found = _unfiltered_limit_hz(g), minimum_stable_sample_rate(g)
    assert found >= exact * (1 - 1e-12)  # the returned rate is on the stable side
    assert found - exact <= 1e-6 * found


def test_stable_at_the_lowest_rate_considered_returns_that_rate():
    # rates at or below twice the cutoff are not considered: the search's lower end is returned
    g = design_pd(0.3, 40.0)
    fs = minimum_stable_sample_rate(g, 200.0)
    assert fs == pytest.approx(400.0, rel=1e-8) and fs > 400.0
    assert _radius(g, fs, 200.0) < 1.0


def test_a_cutoff_no_sample_rate_rescues_is_named():
    with pytest.raises(ParameterError) as info:
        minimum_stable_sample_rate(PAPER_GAINS, 0.001)
    assert info.value.parameters == ("derivative_cutoff_hz",)
    assert str(info.value) == (
        "derivative_cutoff_hz = 0.001 Hz filters the D term so much that no sample rate below "
        "1 GHz makes the sampled PD loop stable (K_P = 4700, K_D = 74.81): raise the cutoff")
    for fs in (1e3, 1e5, 1e7, 5e8):  # and indeed the loop is unstable there
        assert _radius(PAPER_GAINS, fs, 0.001) > 1.0


# ---------------------------------------------------------------------------------------------
# minimum_stable_derivative_cutoff


def test_the_default_sample_rate_is_10_khz():
    assert minimum_stable_derivative_cutoff() == minimum_stable_derivative_cutoff(PAPER_GAINS,
                                                                                 10_000.0)
    assert minimum_stable_derivative_cutoff(PAPER_GAINS) == minimum_stable_derivative_cutoff()


@pytest.mark.parametrize("gains, fs_hz", [
    (PAPER_GAINS, 10_000.0), (PAPER_GAINS, 1000.0), (PAPER_GAINS, 125.0),
    (design_pd(0.4, 40.0), 5000.0),
])
def test_the_cutoff_brackets_the_crossing_to_1e_4(gains, fs_hz):
    fc = minimum_stable_derivative_cutoff(gains, fs_hz)
    assert fc is not None and 1e-6 < fc < fs_hz / 2
    assert _radius(gains, fs_hz, fc * (1 + 1e-9)) < 1.0
    assert _radius(gains, fs_hz, fc / (1 + 1.01e-4)) > 1.0


def test_no_cutoff_when_even_the_top_one_is_unstable():
    # 121 Hz is just above the unfiltered limit (120.5 Hz): any filter lag destabilises the loop
    assert minimum_stable_derivative_cutoff(PAPER_GAINS, 121.0) is None
    for fc in np.geomspace(1e-6, 60.5 * (1 - 1e-9), 60):
        assert _radius(PAPER_GAINS, 121.0, fc) > 1.0


def test_a_bad_sample_rate_is_named():
    with pytest.raises(ParameterError, match=r"^fs_hz must be > 0, got 0$") as info:
        minimum_stable_derivative_cutoff(PAPER_GAINS, 0.0)
    assert info.value.parameters == ("fs_hz",)


# ---------------------------------------------------------------------------------------------
# peak_magnitude of a discrete system


def _resonator(r, f_hz, fs_hz):
    th = 2 * math.pi * f_hz / fs_hz
    return control.tf([1.0, 0.0, 0.0], [1.0, -2 * r * math.cos(th), r * r], 1.0 / fs_hz)


@pytest.mark.parametrize("r, f_hz, fs_hz", [(0.95, 50.0, 1000.0), (0.99, 120.0, 2000.0),
                                            (0.9, 7.0, 100.0)])
def test_discrete_peak_is_the_maximum_of_h_on_the_unit_circle(r, f_hz, fs_hz):
    H = _resonator(r, f_hz, fs_hz)
    num, den = np.asarray(H.num[0][0], float), np.asarray(H.den[0][0], float)

    def mag(f):
        z = np.exp(2j * np.pi * np.asarray(f, dtype=float) / fs_hz)
        return np.abs(np.polyval(num, z) / np.polyval(den, z))

    f_ref, m_ref = _dense_peak(mag, 0.01, 0.499 * fs_hz)
    p = peak_magnitude(H)
    assert p.f_hz == pytest.approx(f_ref, rel=1e-6)
    assert p.magnitude == pytest.approx(m_ref, rel=1e-10)


# ---------------------------------------------------------------------------------------------
# sampled_pair_damping


@pytest.mark.parametrize("fs_hz, cutoff_hz", [(2000.0, 100.0), (10_000.0, 50.0), (500.0, 40.0),
                                              (1000.0, None)])
def test_pair_damping_of_the_filtered_loop(fs_hz, cutoff_hz):
    zeta, f_n = sampled_pair_damping(PAPER_GAINS, fs_hz, cutoff_hz)
    ref_zeta, ref_f = _pair(PAPER_GAINS, fs_hz, cutoff_hz)
    assert zeta == pytest.approx(ref_zeta, rel=1e-9)
    assert f_n == pytest.approx(ref_f, rel=1e-9)


def test_pair_damping_is_nan_without_a_complex_pair():
    g = design_pd(1.5, 15.0)  # overdamped: every pole real
    assert _pair(g, 10_000.0) is None
    zeta, f_n = sampled_pair_damping(g, 10_000.0)
    assert math.isnan(zeta) and math.isnan(f_n)


# ---------------------------------------------------------------------------------------------
# derivative_filter_table


def _check_row(row, gains, fs_hz, fc, noise_m):
    assert list(row) == KEYS
    assert row["cutoff, Hz"] == ("none" if fc is None else fc)
    assert row["alpha"] == pytest.approx(_alpha(fs_hz, fc), rel=1e-12, abs=0.0)
    ref_zeta, ref_f = _pair(gains, fs_hz, fc)
    assert row["pair zeta"] == pytest.approx(ref_zeta, rel=1e-9)
    assert row["pair f_n, Hz"] == pytest.approx(ref_f, rel=1e-9)
    assert row["real pole, Hz"] == pytest.approx(_real_pole_hz(gains, fs_hz, fc), rel=1e-8)
    assert row["step overshoot, %"] == pytest.approx(_step_overshoot_percent(gains, fs_hz, fc),
                                                     rel=1e-6)
    _, m = _dense_peak(lambda f: _x_over_r(gains, fs_hz, fc, f), 0.1, 0.499 * fs_hz)
    assert row["peak |X/R|, dB"] == pytest.approx(20 * math.log10(m), abs=1e-8)
    assert row["noise current RMS, A"] == pytest.approx(
        _noise_current_rms(noise_m, gains, fs_hz, fc), rel=1e-9)


def test_the_default_table_row_by_row():
    rows = derivative_filter_table()
    cutoffs = [None, 1000.0, 500.0, 200.0, 100.0, 50.0]
    assert [r["cutoff, Hz"] for r in rows] == ["none"] + cutoffs[1:]
    for row, fc in zip(rows, cutoffs):
        _check_row(row, PAPER_GAINS, 10_000.0, fc, 1e-5)


def test_a_slow_loop_whose_peak_lies_below_1_hz():
    g = design_pd(0.75, 0.5)  # |X/R| peaks near 0.39 Hz: the search starts at 0.1 Hz
    rows = derivative_filter_table((None, 10.0), g, 100.0, 2e-6)
    for row, fc in zip(rows, (None, 10.0)):
        _check_row(row, g, 100.0, fc, 2e-6)
    f_peak, _ = _dense_peak(lambda f: _x_over_r(g, 100.0, None, f), 0.1, 49.9)
    assert 0.1 < f_peak < 1.0


# ---------------------------------------------------------------------------------------------
# the other parameter-named messages


@pytest.mark.parametrize("call, message, name", [
    (lambda: noise_current_rms(1e-5, PAPER_GAINS, -1.0), r"^fs_hz must be > 0, got -1$", "fs_hz"),
    (lambda: noise_current_rms(-1e-5), r"^noise_m must be >= 0, got -1e-05$", "noise_m"),
    (lambda: sampled_characteristic_polynomial(PAPER_GAINS, 0.0), r"^fs_hz must be > 0, got 0$",
     "fs_hz"),
    (lambda: sampled_pair_damping(PAPER_GAINS, 0.0), r"^fs_hz must be > 0, got 0$", "fs_hz"),
])
def test_messages_name_the_parameter(call, message, name):
    with pytest.raises(ParameterError, match=message) as info:
        call()
    assert info.value.parameters == (name,)
    assert re.match(message, info.value.render({}))


# ---------------------------------------------------------------------------------------------
# the stability limit against a bisection on the transition matrix


def _limit(cutoff_hz=None):
    lo, hi = (2.0 * cutoff_hz * 1.0001 if cutoff_hz else 10.0), 2000.0
    assert _radius(PAPER_GAINS, hi, cutoff_hz) < 1 <= _radius(PAPER_GAINS, lo, cutoff_hz)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _radius(PAPER_GAINS, mid, cutoff_hz) >= 1 else (lo, mid)
    return hi


@pytest.mark.parametrize("cutoff_hz", [None, 30.0, 50.0])
def test_stability_limit_matches_the_transition_matrix(cutoff_hz):
    ours = _limit(cutoff_hz)
    assert minimum_stable_sample_rate(derivative_cutoff_hz=cutoff_hz) == pytest.approx(ours, rel=1e-5)


def test_derivative_filter_moves_the_stability_limit():
    assert _limit(50.0) > 1.01 * _limit(None)  # the filter's lag costs stability margin
