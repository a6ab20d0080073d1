"""Costs, HOSIDF scaling, metrics, bands, the FF search and the stability limit, each checked
against numbers worked out in the test from known inputs — not against the code's own output.

* costs on a record with known harmonic amplitudes: Eq. 7 is the mean of the significant
  relative harmonics, the fixed-set sum their sum, the distortion the root of their squares;
* H_k = Y_k / U^k with an input amplitude U != 1 (k = 3: a factor U^2 from Y/U);
* the DC bin is never "significant", however large the offset;
* the peak and RMS errors in per cent of the amplitude A (not of 2A);
* the zero-cost band: widest in FF, ties to the lower band;
* the FF search finds an optimum left of the best coarse point (the left neighbour is kept);
* the sampled loop's stability limit with and without a derivative filter, from the
  eigenvalues of a transition matrix written out here from the loop's difference equations.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shaketable_lab import PAPER_GAINS, Coulomb, NoFriction, simulate
from shaketable_lab.hosidf import analyze_harmonics
from shaketable_lab.model.sampled_loop import minimum_stable_sample_rate
from shaketable_lab.tuning import hosidf_cost, tune_feedforward, zero_cost_band

FS, F0, PERIODS = 1000.0, 1.0, 9
U, A3, A5 = 0.1, 1e-3, 4e-4  # input amplitude (m) and the two harmonics of the output (m)


def _record(u_amp=U, a3=A3, a5=A5, dc=0.0, noise=1e-7, seed=11):
    t = np.arange(int(PERIODS * FS / F0)) / FS
    w = 2 * np.pi * F0
    u = u_amp * np.sin(w * t)
    g = np.random.default_rng(seed)
    y = (dc + u + a3 * np.sin(3 * w * t + 0.4) + a5 * np.sin(5 * w * t - 1.1)
         + g.uniform(-noise, noise, t.size))
    return u, y


@pytest.fixture(scope="module")
def analysis():
    u, y = _record()
    return analyze_harmonics(u, y, fs_hz=FS, f0_hz=F0, eta=0.999)


def test_only_the_two_harmonics_are_significant(analysis):
    assert np.flatnonzero(analysis.significant).tolist() == [1, 3, 5]


def test_paper_cost_is_the_mean_of_the_significant_relative_harmonics(analysis):
    assert hosidf_cost(analysis, method="paper") == pytest.approx((A3 + A5) / U / 2, rel=1e-4)


def test_sum_cost_is_the_sum_not_the_mean(analysis):
    # k = 2…10: the two harmonics plus seven bins of noise (each below 1e-5 of U)
    assert hosidf_cost(analysis, method="sum") == pytest.approx((A3 + A5) / U, rel=1e-3)


def test_distortion_cost_is_the_root_of_the_squares(analysis):
    assert hosidf_cost(analysis, method="distortion") == pytest.approx(
        math.hypot(A3, A5) / U, rel=1e-3)


@pytest.mark.parametrize("u_amp", [0.1, 0.02])
def test_hosidf_divides_by_the_input_to_the_kth_power(u_amp):
    u, y = _record(u_amp=u_amp)
    res = analyze_harmonics(u, y, fs_hz=FS, f0_hz=F0)
    assert abs(res.H[1]) == pytest.approx(1.0, rel=1e-5)
    assert abs(res.H[3]) == pytest.approx(A3 / u_amp**3, rel=1e-4)
    assert abs(res.H[5]) == pytest.approx(A5 / u_amp**5, rel=1e-4)


def test_dc_is_never_a_significant_harmonic():
    u, y = _record(dc=0.05)
    res = analyze_harmonics(u, y, fs_hz=FS, f0_hz=F0)
    assert res.amplitude[0] == pytest.approx(0.05, rel=1e-4)  # the offset is measured ...
    assert not res.significant[0]  # ... but it is not a harmonic of the excitation


def test_error_percentages_are_of_the_amplitude():
    res = simulate(friction=Coulomb(2.0), amplitude_m=0.05, periods=3)
    P = res.samples_per_period()
    err = res.r[P:] - res.x[P:]
    m = res.metrics()
    assert m.max_error_m == pytest.approx(np.max(np.abs(err)), rel=1e-12)
    assert m.max_error_percent == pytest.approx(100 * np.max(np.abs(err)) / 0.05, rel=1e-12)
    assert m.rms_error_percent == pytest.approx(100 * np.sqrt(np.mean(err**2)) / 0.05, rel=1e-12)


@pytest.mark.parametrize("cost, band", [
    ([0.3, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.1], (4.0, 6.0)),  # the wider band wins
    ([0.0, 0.0, 0.5, 0.0, 0.0, 0.5, 0.5, 0.5], (0.0, 1.0)),  # a tie goes to the lower band
    ([0.5, 0.0, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5], (1.0, 1.0)),  # one zero point is a band
    ([0.5, 0.1, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5], None),
])
def test_zero_cost_band(cost, band):
    assert zero_cost_band(np.arange(8.0), cost) == band


def test_zero_cost_band_is_widest_in_ff_not_in_points():
    ff = [0.0, 0.1, 0.2, 0.3, 1.0, 3.0]
    cost = [0.0, 0.0, 0.0, 0.5, 0.0, 0.0]  # three points over 0.2 A against two over 2 A
    assert zero_cost_band(ff, cost) == (1.0, 3.0)


def test_search_keeps_the_left_neighbour_of_the_best_coarse_point():
    # F_c = 1.7 A on a 1 A coarse grid: the best coarse point is 2 A, the optimum lies left of it
    res = tune_feedforward(friction=Coulomb(1.7), ff_max=6.0, coarse_points=7, refine_levels=2,
                           refine_points=11, periods=3)
    assert abs(res.ff_opt - 1.7) <= 0.02  # the last grid's spacing is 0.04 A
    assert np.any((res.ff_grid > 1.0) & (res.ff_grid < 2.0))


def _spectral_radius(fs_hz, cutoff_hz=None, gains=PAPER_GAINS):
    """Spectral radius of the linear sampled loop (r = 0), from its difference equations.

    State [x_k, v_k, e_{k-1}, d_{k-1}]: e_k = -x_k, d_k = a d_{k-1} + (1-a)(e_k - e_{k-1}) fs
    (a = exp(-2π f_c/fs), 0 without a filter), i_k = K_P e_k + K_D d_k held over the sample,
    K_f x'' = i: x_{k+1} = x_k + T v_k + T²/(2K_f) i_k, v_{k+1} = v_k + T/K_f i_k.
    """
    T = 1.0 / fs_hz
    a = 0.0 if cutoff_hz is None else math.exp(-2 * math.pi * cutoff_hz * T)
    K_f, K_P, K_D = gains.K_f, gains.K_P, gains.K_D
    e = np.array([-1.0, 0.0, 0.0, 0.0])  # e_k as a row on the state
    d = a * np.array([0.0, 0.0, 0.0, 1.0]) + (1 - a) * fs_hz * (e - np.array([0, 0, 1.0, 0]))
    i = K_P * e + K_D * d
    M = np.array([np.array([1.0, T, 0, 0]) + T**2 / (2 * K_f) * i,
                  np.array([0.0, 1.0, 0, 0]) + T / K_f * i,
                  e,
                  d])
    return max(abs(np.linalg.eigvals(M)))


def _limit(cutoff_hz=None):
    lo, hi = (2.0 * cutoff_hz * 1.0001 if cutoff_hz else 10.0), 2000.0
    assert _spectral_radius(hi, cutoff_hz) < 1 <= _spectral_radius(lo, cutoff_hz)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _spectral_radius(mid, cutoff_hz) >= 1 else (lo, mid)
    return hi


@pytest.mark.parametrize("cutoff_hz", [None, 30.0, 50.0])
def test_stability_limit_matches_the_transition_matrix(cutoff_hz):
    ours = _limit(cutoff_hz)
    assert minimum_stable_sample_rate(derivative_cutoff_hz=cutoff_hz) == pytest.approx(ours, rel=1e-5)


def test_derivative_filter_moves_the_stability_limit():
    assert _limit(50.0) > 1.01 * _limit(None)  # the filter's lag costs stability margin


def test_linear_loop_is_stable_just_above_the_limit():
    fs = 1.05 * minimum_stable_sample_rate()
    res = simulate(friction=NoFriction(), fs_hz=round(fs), periods=3)
    assert np.all(np.isfinite(res.x)) and np.max(np.abs(res.x)) < 0.2
