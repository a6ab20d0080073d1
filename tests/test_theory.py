"""The closed-form predictions of shaketable_lab.theory against the simulator."""

import numpy as np
import pytest

from shaketable_lab import Coulomb, simulate, theory
from shaketable_lab.hosidf import analyze_simulation, static_hosidf
from shaketable_lab.model.control_design import PAPER_GAINS
from shaketable_lab.model.sampled_loop import (minimum_stable_sample_rate,
                                               sampled_characteristic_polynomial,
                                               sampled_loop_poles)


def _longest_stick_s(res):
    """Longest run of samples over which the true position did not change, s."""
    still = np.diff(res.x) == 0.0
    best = run = 0
    for s in still[res.samples_per_period():]:  # after the first period
        run = run + 1 if s else 0
        best = max(best, run)
    return best / res.fs_hz


@pytest.mark.parametrize("coulomb_a, ff", [(2.0, 0.0), (2.0, 1.0), (2.0, 3.0), (0.5, 0.0), (1.0, 4.0)])
def test_harmonic_formula_predicts_simulated_odd_harmonics(coulomb_a, ff):
    sim = analyze_simulation(simulate(ff_gain=ff, friction=Coulomb(coulomb_a)), harmonics=9)
    pred = theory.predicted_harmonics(coulomb_a=coulomb_a, ff_gain=ff, harmonics=9)
    odd = slice(3, 10, 2)
    # the derivation ignores the short stick phase and the sampling: 1 % is its measured reach
    np.testing.assert_allclose(sim.amplitude[odd], pred[odd], rtol=0.01)
    # even harmonics: zero in the formula, at least 100x below the odd ones in the simulator
    assert np.max(sim.amplitude[2:10:2]) < 1e-2 * np.min(sim.amplitude[odd])


def test_harmonic_formula_fails_where_the_stage_sticks_long():
    sim = analyze_simulation(simulate(friction=Coulomb(5.0)), harmonics=9)
    pred = theory.predicted_harmonics(coulomb_a=5.0, harmonics=9)
    assert abs(sim.amplitude[9] / pred[9] - 1) > 0.03


def test_stick_threshold_separates_sticking_from_sliding():
    threshold = theory.stick_threshold_a()
    assert threshold == pytest.approx(0.5 * PAPER_GAINS.K_f * 0.1 * (2 * np.pi) ** 2)
    below = simulate(friction=Coulomb(0.98 * threshold))
    above = simulate(friction=Coulomb(1.03 * threshold))
    assert _longest_stick_s(below) == 0.0
    assert _longest_stick_s(above) > 0.0
    assert not theory.sticks_at_reversal(coulomb_a=0.98 * threshold)
    assert theory.sticks_at_reversal(coulomb_a=1.03 * threshold)


@pytest.mark.parametrize("coulomb_a", [1.5, 2.0, 3.0])
def test_stick_time_matches_the_simulator(coulomb_a):
    predicted = theory.stick_time_s(coulomb_a=coulomb_a)
    simulated = _longest_stick_s(simulate(friction=Coulomb(coulomb_a)))
    # the derivation takes de/dt = 0 at the stick instant: 10 % covers it and two samples
    assert simulated == pytest.approx(predicted, rel=0.10, abs=2e-4)


def test_stick_time_is_zero_without_sticking_and_the_d_term_matters():
    assert theory.stick_time_s(coulomb_a=1.0) == 0.0
    t = theory.stick_time_s()
    a = 0.1 * (2 * np.pi) ** 2
    p_only = np.sqrt(2 * (4.0 - PAPER_GAINS.K_f * a) / (PAPER_GAINS.K_P * a))
    assert t < 0.5 * p_only  # ignoring K_D would more than double the estimate


def test_sign_hosidf_matches_the_numerical_hosidf():
    for a in (0.5, 1.0, 2.0):
        exact, numeric = theory.sign_hosidf(a, 7), static_hosidf(np.sign, a, 7, n_samples=1 << 16)
        # the sampled period puts two samples on sgn's jumps: an error of order 1/n_samples
        np.testing.assert_allclose(numeric[1:], exact[1:], rtol=1e-3, atol=1e-9)
    assert theory.sign_describing_function(2.0) == pytest.approx(2 / np.pi)


def test_process_sensitivity_is_the_dc_compliance_and_rolls_off():
    ps = theory.process_sensitivity(np.array([0.0, 100.0]))
    assert abs(ps[0]) == pytest.approx(1 / PAPER_GAINS.K_P)
    assert abs(ps[1]) < 0.05 * abs(ps[0])
    with pytest.raises(ValueError, match="f_hz"):
        theory.process_sensitivity(-1.0)
    with pytest.raises(TypeError, match="gains"):
        theory.process_sensitivity(1.0, gains=None)


def test_characteristic_polynomial_roots_are_the_sampled_poles():
    for cutoff in (None, 50.0):
        c = sampled_characteristic_polynomial(PAPER_GAINS, 10_000.0, cutoff)
        np.testing.assert_allclose(np.sort_complex(np.roots(c)),
                                   np.sort_complex(sampled_loop_poles(PAPER_GAINS, 10_000.0, cutoff)))
    limit = minimum_stable_sample_rate()
    assert np.max(np.abs(np.roots(sampled_characteristic_polynomial(fs_hz=limit * 1.01)))) < 1
    assert np.max(np.abs(np.roots(sampled_characteristic_polynomial(fs_hz=limit * 0.99)))) > 1


# --- the extensions used by chapters 4 and 5 -------------------------------------------------

def test_measured_sticks_reads_the_stick_phases_of_a_run():
    sticks = theory.measured_sticks(simulate())
    assert sticks.count == 18  # two reversals in each of the nine analysed periods
    assert set(sticks.n_samples.tolist()) == {55}
    assert sticks.longest_s == pytest.approx(_longest_stick_s(simulate()))
    # the current held while the stage stopped, and the breakaway just beyond -F_c
    np.testing.assert_allclose(sticks.current_at_stop_a[0], -0.0983, atol=1e-4)
    assert abs(sticks.last_stuck_current_a[0]) <= 2.0 < abs(sticks.breakaway_current_a[0])
    assert sticks.table(2)[1]["stick"] == 2 and len(sticks.table()) == 18
    assert theory.measured_sticks(simulate(friction=Coulomb(0.5))).count == 0
    with pytest.raises(ValueError, match="skip_periods"):
        theory.measured_sticks(simulate(periods=2), skip_periods=2)


def test_stick_current_with_the_stage_amplitude_is_exact():
    sticks = theory.measured_sticks(simulate())
    a = 0.1 * (2 * np.pi) ** 2
    refined = 2.0 - PAPER_GAINS.K_f * abs(theory.tracking_response(1.0)) * a
    assert sticks.current_at_stop_a[0] == pytest.approx(refined, abs=1e-6)
    # the first-order formula is the difference of two near-equal currents: 10 % off
    assert theory.stick_current_a() == pytest.approx(2.0 - PAPER_GAINS.K_f * a)
    assert abs(sticks.current_at_stop_a[0] / theory.stick_current_a() - 1) < 0.15


@pytest.mark.parametrize("ff", [0.94, 0.97])
def test_feedforward_lowers_the_friction_the_pd_must_overcome(ff):
    threshold = theory.no_stick_ff_a()
    assert threshold == pytest.approx(2.0 - theory.stick_threshold_a())
    sticks = theory.measured_sticks(simulate(ff_gain=ff)).count
    assert (sticks > 0) == (ff < threshold) == theory.sticks_at_reversal(ff_gain=ff)
    assert theory.stick_time_s(ff_gain=0.5) == theory.stick_time_s(coulomb_a=1.5)
    assert theory.no_stick_ff_a(coulomb_a=0.5) == 0.0


def test_stick_ramp_reaches_minus_fc_at_the_stick_time_and_matches_the_simulator():
    run = simulate()
    sticks = theory.measured_sticks(run)
    peak = sticks.start[0] - 1
    t = np.arange(sticks.n_samples[0]) / run.fs_hz
    # the simulated current during the stick follows the predicted parabola about one sample
    # late (the stage stops inside the first interval; the backward difference lags): the
    # deviation stays below the ramp's change over one sample, K_D·a·T + K_P·a·t_s·T
    a = 0.1 * (2 * np.pi) ** 2
    one_sample = (PAPER_GAINS.K_D * a + PAPER_GAINS.K_P * a * theory.stick_time_s()) / run.fs_hz
    deviation = np.abs(run.i[peak:peak + t.size] - theory.stick_ramp_current_a(t))
    assert np.max(deviation) < one_sample
    assert float(theory.stick_ramp_current_a(theory.stick_time_s())) == pytest.approx(-2.0)
    with pytest.raises(ValueError, match="t_s"):
        theory.stick_ramp_current_a(-1.0)


def test_stick_table_rows():
    rows = theory.stick_table([0.5, 2.0, 3.0])
    assert rows[0]["stick predicted (ms)"] == 0.0 and rows[0]["stick simulated (ms)"] == 0.0
    assert rows[1]["stick simulated (ms)"] == pytest.approx(5.5)
    assert rows[2]["difference (%)"] == pytest.approx(0.38, abs=0.05)
    assert rows[1]["peak error (mm)"] == pytest.approx(0.882, abs=1e-3)
    assert theory.stick_table([2.0], ff_gain=0.5)[0]["i at stop simulated (A)"] is None
    with pytest.raises(ValueError, match="coulomb_levels"):
        theory.stick_table([])


def test_describing_function_damping_and_harmonic_balance():
    assert theory.friction_equivalent_damping(2.0, 1.0) == pytest.approx(8 / np.pi)
    assert theory.friction_equivalent_damping(0.0, 1.0) == 0.0
    # without friction the balance is the linear tracking response
    x1 = theory.harmonic_balance_fundamental(coulomb_a=0.0)
    assert x1 == pytest.approx(complex(theory.tracking_response(1.0)) * -0.1j)
    for fc, ff, tol in ((2.0, 0.0, 0.005), (2.0, 1.0, 0.005), (5.0, 0.0, 0.02)):
        row = theory.fundamental_table([(fc, ff)])[0]
        assert abs(row["balance difference (%)"]) < 100 * tol, row
    with pytest.raises(RuntimeError, match="converge"):
        theory.harmonic_balance_fundamental(max_iter=1)


def test_predicted_spectrum_complex_values_and_the_stick_model():
    for fc, ff in ((0.5, 0.0), (2.0, 3.0)):
        sim = analyze_simulation(simulate(ff_gain=ff, friction=Coulomb(fc)), harmonics=9)
        pred = theory.predicted_spectrum(coulomb_a=fc, ff_gain=ff, harmonics=9)
        # magnitude and phase of the odd harmonics, and the whole fundamental
        np.testing.assert_allclose(sim.Y[1::2], pred[1::2], rtol=2e-3)
        np.testing.assert_allclose(np.abs(pred[3::2]),
                                   theory.predicted_harmonics(coulomb_a=fc, ff_gain=ff, harmonics=9)[3::2])
    # the stick model repairs the formula where the stage sticks long
    sim5 = analyze_simulation(simulate(friction=Coulomb(5.0)), harmonics=9)
    stick = theory.predicted_spectrum(coulomb_a=5.0, harmonics=9, stick_model=True)
    np.testing.assert_allclose(sim5.Y[3::2], stick[3::2], rtol=2e-3)
    # without sticking the stick model changes nothing
    np.testing.assert_array_equal(theory.predicted_spectrum(coulomb_a=0.5, stick_model=True),
                                  theory.predicted_spectrum(coulomb_a=0.5))


def test_friction_waveform_is_the_simulated_disturbance():
    run = simulate(friction=Coulomb(5.0))
    window = np.abs(run.t - 9.25) <= 0.03
    model = theory.friction_waveform(run.t[window], coulomb_a=5.0)
    # the simulated friction is the drive while stuck: the model follows it within 0.1 A,
    # except at the one sample where the stage stops
    miss = np.abs(-run.friction_force[window] - model) > 0.1
    assert miss.sum() <= 2
    square = theory.friction_waveform([0.1, 0.4, 0.9], coulomb_a=2.0, ff_gain=0.5, stick_model=False)
    np.testing.assert_allclose(square, [-1.5, 1.5, -1.5])


def test_harmonic_formula_error_shape_and_noise_column():
    err = theory.harmonic_formula_error([1.0, 2.0], harmonics=9)
    assert err.shape == (2, 10)
    assert np.all(np.isnan(err[:, :2])) and np.all(np.isnan(err[:, 2::2]))
    assert np.all(np.abs(err[0, 3::2]) < 1e-3) and abs(err[1, 9]) > abs(err[0, 9])
    rows = theory.harmonic_table([(2.0, 2.0)], harmonics=(3,), noise_m=1e-5)
    assert rows[0]["difference (%)"] is None and rows[0]["noise σ (m)"] > 0
