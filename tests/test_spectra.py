"""Response spectra: Chopra's El Centro values and an independent ODE solution."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from shaketable_lab.earthquakes.ground_motion import el_centro_1940
from shaketable_lab.earthquakes.response_spectra import (_transition, default_periods,
                                                         response_spectrum)


def test_el_centro_spectrum_matches_chopra():
    s = response_spectrum(el_centro_1940(), None, [0.5, 1.0, 2.0], damping=0.02)
    # Chopra, Dynamics of Structures: 1.09 g, 0.610 g, 0.191 g (2 % damping)
    np.testing.assert_allclose(s.psa_g, [1.09, 0.610, 0.191], rtol=0.01)


def test_exact_for_piecewise_linear_input_against_solve_ivp():
    rng = np.random.default_rng(1)
    dt = 0.02
    a = rng.standard_normal(200) * 0.2
    a[-1] = 0.0  # np.interp holds the last value after the record: make it the zeros that follow
    a[0] = 0.0   # at rest at t = 0 (the spectrum ramps in from 0 one step before the first sample)
    t = np.arange(a.size) * dt
    for T, zeta in ((0.3, 0.05), (1.0, 0.02), (2.5, 0.0)):
        w = 2 * np.pi / T

        def rhs(time, x):
            ag = np.interp(time, t, a)
            return [x[1], -ag - 2 * zeta * w * x[1] - w**2 * x[0]]

        fine = np.arange(0.0, t[-1] + T, dt / 80)  # the true peak, read finely
        sol = solve_ivp(rhs, (0, fine[-1]), [0.0, 0.0], max_step=dt / 20, rtol=1e-10, atol=1e-12,
                        t_eval=fine)
        peak = np.max(np.abs(sol.y[0]))
        s = response_spectrum(a, dt, [T], damping=zeta)
        assert s.peak_displacement[0] == pytest.approx(peak, rel=2e-3)
        assert s.psa_g[0] == pytest.approx(w**2 * peak, rel=2e-3)


def test_closed_form_step_is_the_matrix_exponential():
    from scipy.linalg import expm

    w, z, h = 7.0, 0.05, 0.01
    Phi, W0, W1 = _transition(w, z, h)
    F = np.array([[0.0, 1.0], [-w * w, -2 * z * w]])
    np.testing.assert_allclose(Phi, expm(F * h), rtol=1e-10)
    # a constant load p = 1 gives W0 + W1 = integral of e^{F s} [0, 1] ds
    M = np.zeros((3, 3))
    M[:2, :2] = F * h
    M[:2, 2] = [0.0, h]
    np.testing.assert_allclose(W0 + W1, expm(M)[:2, 2], rtol=1e-8)


def test_spectrum_validation_and_interpolation():
    s = response_spectrum(el_centro_1940(), None, default_periods(30), damping=0.05)
    assert s.periods_s[0] == pytest.approx(0.05) and s.periods_s[-1] == pytest.approx(3.0)
    assert s.at(1.0) == pytest.approx(response_spectrum(el_centro_1940(), None, [1.0]).psa_g[0],
                                      rel=0.05)
    with pytest.raises(ValueError, match="period_s"):
        s.at(10.0)
    with pytest.raises(ValueError, match="damping"):
        response_spectrum([0.0, 1.0, 0.0], 0.01, [1.0], damping=1.0)
    with pytest.raises(ValueError, match="dt_s"):
        response_spectrum([0.0, 1.0, 0.0], None)
    with pytest.raises(ValueError, match="periods_s"):
        response_spectrum([0.0, 1.0, 0.0], 0.01, [0.0])


def test_a_record_ending_in_a_pulse_counts_the_free_vibration_after_it():
    """A record of zeros ending in a one-sample pulse (a triangle of half-width dt on the
    piecewise-linear excitation): every oscillator reaches its peak a quarter period after the
    record ends, the longest one 0.5 s later. Undamped, the free vibration's amplitude is the
    pulse's Fourier transform over omega: SD = a dt sinc^2(omega dt / 2) / omega."""
    dt, a_peak = 0.001, 1.0
    a = np.zeros(1000)
    a[-1] = a_peak
    periods = np.array([0.05, 0.5, 2.0])
    s = response_spectrum(a, dt, periods, damping=0.0)
    w = 2 * np.pi / periods
    x = w * dt / 2
    sd = a_peak * dt * (np.sin(x) / x) ** 2 / w
    # read at >= 40 samples per period: the sampled peak is within 1 - cos(pi/40) = 0.3 % below
    np.testing.assert_allclose(s.peak_displacement, sd, rtol=4e-3)
    np.testing.assert_allclose(s.psa_g, w**2 * sd, rtol=4e-3)
