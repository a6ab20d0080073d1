"""The paper-versus-ours table and the FF* = 21 investigation."""

import pytest

from shaketable_lab.reproduction import PAPER, compare_compensation, ff_conventions, reproduce


@pytest.fixture(scope="module")
def conventions():
    return ff_conventions()


def test_no_convention_gives_21(conventions):
    assert all(abs(c.ff_predicted - PAPER["ff_opt"]) > 2.0 for c in conventions)
    closest = min(conventions, key=lambda c: abs(c.ff_predicted - 21.0))
    assert "2π" in closest.name and closest.ff_predicted == pytest.approx(23.7475, abs=1e-3)


def test_shared_units_and_junction_give_ff_equal_to_fc(conventions):
    shared = [c for c in conventions if c.friction_to_current == c.ff_to_current == 1.0]
    assert len(shared) >= 4  # consistent, noisy, 2π plant, position in cm
    for c in shared:
        assert c.ff_simulated == pytest.approx(2.0, rel=0.01)


def test_simulated_mismatch_matches_the_closed_form(conventions):
    for c in conventions:
        if c.ff_simulated is not None and c.ff_predicted > 0:
            assert c.ff_simulated == pytest.approx(c.ff_predicted, rel=0.02), c.name


def test_reproduce_table():
    rows, cmp = reproduce(with_conventions=True)
    by = {r["quantity"]: r for r in rows}
    assert by["K_P (A/m)"]["status"] == "reproduced"
    assert by["K_D (A·s/m)"]["status"] == "reproduced"
    assert by["FF*"]["status"] == "not reproduced"
    assert by["FF*"]["ours"] == pytest.approx(2.0, rel=0.05)
    assert cmp.suppression > 10
    m_off, m_on = cmp.uncompensated.metrics(), cmp.compensated.metrics()
    assert m_on.rms_error_m < m_off.rms_error_m and m_on.max_error_m < m_off.max_error_m


def test_remaining_error_is_linear_and_acceleration_ff_removes_it():
    cmp = compare_compensation(noise_m=0.0, acceleration_ff=True)
    assert cmp.tuning.ff_opt == pytest.approx(2.0, rel=0.05)
    assert cmp.compensated.metrics().rms_error_m < 0.05 * cmp.uncompensated.metrics().rms_error_m


def test_metrics_rows_report_the_measured_change():
    cmp = compare_compensation(noise_m=0.0)
    rows = {r["metric"]: r for r in cmp.metrics_rows()}
    m0, m1 = cmp.uncompensated.metrics(), cmp.compensated.metrics()
    assert rows["RMS error (mm)"]["FF = 0"] == pytest.approx(1e3 * m0.rms_error_m)
    assert rows["peak error (% of A)"]["change (%)"] == pytest.approx(
        100 * (m1.max_error_percent - m0.max_error_percent) / m0.max_error_percent)
    assert rows["RMS error (mm)"]["change (%)"] < -30


# ----------------------------------------------------------------- additions for chapters 8 and 9

import math

import numpy as np

from shaketable_lab import Viscous, simulate
from shaketable_lab.hosidf import f_critical
from shaketable_lab.model.control_design import PAPER_GAINS, PDGains
from shaketable_lab.model.sampled_loop import sampled_loop_poles
from shaketable_lab.reproduction import (FFOptVersusNoise, bessel_equivalent_eta, equation_readings,
                                         estimated_ff_opt_measured, ff_opt_versus_noise,
                                         mean_measured_sign, measured_sign_agreement,
                                         measured_sign_fourier_coefficients, p_only_loop_poles,
                                         predicted_tracking_error, residual_harmonics,
                                         reversal_lag_harmonics, sign_agreement_probability,
                                         ziegler_nichols_rows)
from shaketable_lab.theory import sign_fourier_coefficients

STEP_MAX = 0.1 * 2 * math.pi * 1.0 / 10_000.0  # A ω0 T, m


def test_rescaling_rows_are_flagged_and_the_rest_are_not(conventions):
    by = {c.name: c for c in conventions}
    independent = [n for n, c in by.items() if not c.rescaling]
    assert any("consistent" in n for n in independent)
    assert any("viscous" in n for n in independent)
    assert any("2π in K_f" in n for n in independent)
    for c in conventions:
        if c.rescaling:
            assert c.friction_to_current != 1.0 or c.ff_to_current != 1.0
            assert "rescaling" in c.as_row()["simulated row is"]


def test_metrics_rows_units_choice():
    cmp = compare_compensation(noise_m=0.0)
    mm = [r["metric"] for r in cmp.metrics_rows(units=("mm",))]
    assert mm == ["RMS error (mm)", "peak error (mm)", "RMS current (A)"]
    with pytest.raises(ValueError, match="units"):
        cmp.metrics_rows(units=("cm",))


def test_harmonics_rows_formula_matches_the_simulator():
    cmp = compare_compensation()
    rows = cmp.harmonics_rows()
    odd = [r for r in rows if r["k"] % 2 == 1 and r["k"] >= 3]
    assert len(odd) == 4 and all(abs(r["formula vs simulated (%)"]) < 1.0 for r in odd)
    assert all(r["significant FF = 0 / FF*"] == "yes / no" for r in odd)


@pytest.mark.parametrize("ff", [0.0, 1.0, 2.0])
def test_predicted_tracking_error_matches_the_simulator(ff):
    sim = simulate(ff_gain=ff, noise_m=0.0).metrics().rms_error_m
    assert predicted_tracking_error(ff_gain=ff).rms_m == pytest.approx(sim, rel=0.01)


def test_predicted_tracking_error_with_measured_sign_coefficients():
    cmp = compare_compensation(noise_m=7e-5, ff_sign="measured", seed=3, ff_max=40.0)
    g = measured_sign_fourier_coefficients(7e-5)
    pred = predicted_tracking_error(ff_gain=cmp.tuning.ff_opt, ff_coefficients=g)
    assert pred.rms_m == pytest.approx(cmp.compensated.metrics().rms_error_m, rel=0.02)
    assert cmp.compensated.metrics().rms_error_m > 3 * cmp.uncompensated.metrics().rms_error_m
    with pytest.raises(ValueError, match="ff_coefficients"):
        predicted_tracking_error(ff_coefficients=[1.0, 2.0])


def test_reversal_lag_model_for_a_viscous_plant():
    res = simulate(ff_gain=2.0, friction=Viscous(2.0, 5.0), noise_m=0.0)
    from shaketable_lab.hosidf import analyze_simulation

    sim = analyze_simulation(res).amplitude
    pred = reversal_lag_harmonics(viscous_a_s_per_m=5.0)
    for k in (3, 5, 7, 9):
        assert pred[k] == pytest.approx(sim[k], rel=0.08)
    assert pred[2] == pred[4] == 0.0


def test_residual_harmonics_by_plant():
    cases = {c.label: c for c in residual_harmonics()}
    coulomb = cases["Coulomb, paper plant"]
    assert coulomb.harmonics_on[3] < 1e-7 and not coulomb.significant_on[3]
    viscous = next(c for k, c in cases.items() if "viscous" in k)
    assert viscous.harmonics_on[3] > 1e-6 and viscous.significant_on[3]
    assert all(c.harmonics_off[3] / c.harmonics_on[3] > 100 for c in cases.values())


def test_sign_agreement_probability_formula_and_monte_carlo():
    assert sign_agreement_probability(0.0, 1e-5) == 0.5
    assert sign_agreement_probability(3e-5, 1e-5) == 1.0
    assert sign_agreement_probability(1e-5, 0.0) == 1.0
    rng = np.random.default_rng(0)
    a, s = 7e-5, 4e-5
    n = rng.uniform(-a, a, (2, 400_000))
    mc = np.mean(s + n[0] - n[1] > 0)
    assert sign_agreement_probability(s, a) == pytest.approx(mc, abs=3e-3)
    assert mean_measured_sign(s, a) == pytest.approx(2 * mc - 1, abs=6e-3)


def test_measured_sign_agreement_in_the_simulator():
    res = simulate(ff_gain=2.0, noise_m=7e-5, seed=3, ff_sign="measured")
    ag = measured_sign_agreement(res, bins=8)
    assert np.all(np.abs(ag.simulated[1:] - ag.predicted[1:]) < 0.01)
    assert len(ag.as_rows()) == 8
    with pytest.raises(ValueError, match="noise"):
        measured_sign_agreement(simulate(ff_gain=2.0, periods=2))


def test_measured_sign_coefficients_closed_form():
    b = sign_fourier_coefficients(9)
    np.testing.assert_allclose(measured_sign_fourier_coefficients(0.0, 9), b)
    a = 7e-5
    beta = STEP_MAX / (2 * a)
    g = measured_sign_fourier_coefficients(a, 9)
    assert g[1] == pytest.approx(b[1] * (math.pi * beta / 2 - 2 * beta**2 / 3), rel=1e-6)
    for k in (3, 5, 7, 9):
        assert g[k] == pytest.approx(b[k] * 2 * beta**2 / (k * k - 4), rel=1e-5)
    assert np.all(np.abs(g[::2]) < 1e-9)


def test_estimated_ff_opt_grows_with_the_square_of_the_noise():
    for a in (4e-5, 7e-5):
        assert estimated_ff_opt_measured(a) == pytest.approx(10 * 2.0 * (a / STEP_MAX) ** 2,
                                                             rel=1e-5)
    assert estimated_ff_opt_measured(0.0) == pytest.approx(2.0)
    assert estimated_ff_opt_measured(3e-5, coulomb_a=3.0) == pytest.approx(
        1.5 * estimated_ff_opt_measured(3e-5))
    with pytest.raises(ValueError, match="odd"):
        estimated_ff_opt_measured(1e-5, harmonic=4)


@pytest.fixture(scope="module")
def sweep70():
    return ff_opt_versus_noise([0.0, 7e-5], seeds=(0, 1, 2, 3))


def test_ff_opt_versus_noise_measured_reaches_about_21(sweep70):
    assert isinstance(sweep70, FFOptVersusNoise) and sweep70.ff_opt.shape == (2, 4)
    np.testing.assert_allclose(sweep70.ff_opt[0], 2.0, rtol=0.01)
    assert np.all((sweep70.ff_opt[1] > 17.0) & (sweep70.ff_opt[1] < 22.0))
    assert sweep70.closest_noise_m(21.0) == 7e-5
    assert np.isnan(sweep70.noise_for_median_m(100.0))
    assert ff_opt_versus_noise([0.0, 7e-5], seeds=(0, 1, 2, 3)) is sweep70  # cached
    rows = sweep70.as_rows(estimate=True)
    assert rows[1]["k = 3 estimate (A)"] == pytest.approx(estimated_ff_opt_measured(7e-5))
    assert not sweep70.ff_opt.flags.writeable


def test_ff_opt_versus_noise_reference_sign_stays_at_fc():
    res = ff_opt_versus_noise([7e-5], seeds=(0,), ff_sign="reference")
    assert res.ff_opt[0, 0] == pytest.approx(2.0, rel=0.01)


@pytest.mark.parametrize("kw, match", [
    (dict(noise_levels_m=[]), "noise_levels_m"), (dict(seeds=()), "seeds"),
    (dict(ff_sign="velocity"), "ff_sign"), (dict(seed=3), "sets friction"),
])
def test_ff_opt_versus_noise_rejects_bad_arguments(kw, match):
    kw.setdefault("noise_levels_m", [0.0])
    with pytest.raises(ValueError, match=match):
        ff_opt_versus_noise(**kw)


def test_p_only_loop_has_no_ultimate_gain():
    for kp in (1.0, 4700.4, 1e6):
        s, z = p_only_loop_poles(kp)
        assert np.all(s.real == 0.0)
        assert np.max(np.abs(z)) > 1.0
        assert np.prod(z).real == pytest.approx(1 + kp * 1e-8 / (2 * PAPER_GAINS.K_f))
    tiny_d = PDGains(K_P=4700.4, K_D=1e-9, K_f=PAPER_GAINS.K_f, zeta=0.75, f_n_hz=15.0)
    lib = sorted(sampled_loop_poles(tiny_d), key=abs)[1:]
    np.testing.assert_allclose(np.sort_complex(np.array(lib)),
                               np.sort_complex(p_only_loop_poles(4700.4)[1]), atol=1e-9)
    rows = ziegler_nichols_rows()
    paper = next(r for r in rows if r["K_P (A/m)"] == PAPER["K_P"])
    assert paper["oscillation (Hz)"] == pytest.approx(15.0, rel=1e-4)


def test_bessel_equivalent_eta_is_the_no_bessel_test():
    cmp = compare_compensation(noise_m=7e-5, ff_sign="measured", seed=3, ff_max=40.0)
    a = cmp.analysis_compensated
    N = a.n_periods
    eta2 = bessel_equivalent_eta(0.95, N)
    no_bessel = a.snr * N / (N - 1) > f_critical(0.95, N)
    assert np.array_equal(no_bessel[1:], (a.snr > f_critical(eta2, N))[1:])
    assert eta2 < 0.95


def test_equation_readings_on_the_paper_case():
    rows = equation_readings(compare_compensation().analysis_uncompensated)
    lib = [r for r in rows if r["library"] == "yes"]
    assert len(lib) == 3 and all(r["value / library's"] == 1.0 for r in lib)
    no_bessel = next(r for r in rows if "no Bessel" in r["reading"])
    assert no_bessel["value / library's"] == pytest.approx(8 / 9)
    literal = next(r for r in rows if "as printed (complex)" in r["reading"])
    assert literal["value / library's"] <= 1.0
    assert all(r["significant k"] == "1, 3, 5, 7, 9" for r in rows if r["equation"] != "Eq. 6")
