"""control_design: PD gains, the closed loop, the sampled loop's poles and limits, the
derivative filter, and the contracts of its functions (messages naming the parameter).

:func:`derivative_cutoff_for_noise_current` exactly: its defining property (the noise current at
the returned cutoff equals the requested RMS, checked against a noise formula and a root finder
written here), the floor :math:`K_P a/\\sqrt 3` below which it refuses (boundary included), the
two ends of its range (``None`` when the unfiltered derivative already meets the budget, the top
cutoff just below fs/2 when no cutoff does), its precision near the floor and on a slowed-down
loop, and the messages that name each parameter.
"""

import inspect
import math

import control
import numpy as np
import pytest
from scipy.optimize import brentq

from shaketable_lab import _validate
from shaketable_lab._validate import ParameterError
from shaketable_lab.model.control_design import (PAPER_GAINS, ResonancePeak, closed_loop_peak,
                                                 closed_loop_transfer_function,
                                                 derivative_cutoff_for_noise_current,
                                                 derivative_filter_coefficient, design_pd,
                                                 noise_current_rms, peak_magnitude,
                                                 second_order_target, step_overshoot_percent,
                                                 step_response)
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters
from shaketable_lab.model.sampled_loop import (JuryConditions, derivative_filter_table,
                                               is_sampled_loop_stable, jury_conditions,
                                               minimum_stable_sample_rate,
                                               sampled_characteristic_polynomial,
                                               sampled_closed_loop_transfer_function,
                                               sampled_loop_poles, sampled_pair_damping,
                                               unfiltered_stability_limit_hz)


def test_paper_gains_to_a_tenth():
    g = design_pd(0.75, 15.0)
    assert round(g.K_P, 1) == 4700.4
    assert round(g.K_D, 1) == 74.8


def test_poles_are_placed_at_the_specification():
    g = design_pd(0.6, 10.0)
    poles = closed_loop_transfer_function(g).poles()
    w_n = 2 * math.pi * 10.0
    np.testing.assert_allclose(np.abs(poles), w_n, rtol=1e-9)
    np.testing.assert_allclose(-poles.real / np.abs(poles), 0.6, rtol=1e-9)


def test_zero_of_d_on_error_and_overshoots():
    T = closed_loop_transfer_function()
    np.testing.assert_allclose(T.zeros(), [-PAPER_GAINS.K_P / PAPER_GAINS.K_D])
    # pure second order with zeta = 0.75: exp(-pi zeta / sqrt(1 - zeta^2)) = 2.84 %
    expected = 100 * math.exp(-math.pi * 0.75 / math.sqrt(1 - 0.75**2))
    assert step_overshoot_percent(second_order_target()) == pytest.approx(expected, abs=0.05)
    assert step_overshoot_percent(T) == pytest.approx(19.4, abs=0.5)


def test_step_response_reaches_one():
    t, x = step_response(closed_loop_transfer_function(), duration_s=0.5)
    assert x[-1] == pytest.approx(1.0, abs=1e-3)
    assert t.shape == x.shape


def test_sampled_poles_match_python_control():
    fs = 1000.0
    Pd = control.sample_system(PAPER_PLANT.transfer_function(), 1 / fs, "zoh")
    z = control.tf([1, 0], [1], 1 / fs)
    C = PAPER_GAINS.K_P + PAPER_GAINS.K_D * fs * (1 - 1 / z)
    ref = np.sort_complex(control.feedback(C * Pd, 1).poles())
    ours = sampled_loop_poles(PAPER_GAINS, fs)
    # the minimal realisation has the same non-trivial poles
    for p in ours:
        assert np.min(np.abs(ref - p)) < 1e-9


def test_stability_limit_near_120_hz_and_consistent():
    limit = minimum_stable_sample_rate()
    assert 110 < limit < 130
    assert is_sampled_loop_stable(PAPER_GAINS, limit * 1.001)
    assert not is_sampled_loop_stable(PAPER_GAINS, limit * 0.999)


def test_stability_limit_moves_with_gains():
    soft = design_pd(0.75, 5.0)
    assert minimum_stable_sample_rate(soft) < minimum_stable_sample_rate()


@pytest.mark.parametrize("kw, name", [({"zeta": 0}, "zeta"), ({"zeta": -1}, "zeta"),
                                      ({"f_n_hz": 0}, "f_n_hz"), ({"f_n_hz": float("nan")}, "f_n_hz")])
def test_bad_specs(kw, name):
    with pytest.raises(ValueError, match=name):
        design_pd(**kw)


def test_design_for_the_2pi_plant():
    p = PlantParameters(lead_screw_2pi=True)
    g = design_pd(plant=p)
    assert g.K_P == pytest.approx(PAPER_GAINS.K_P / (2 * math.pi))


@pytest.mark.parametrize("zeta, f_n", [(0.75, 15.0), (0.3, 5.0), (1.2, 40.0)])
def test_closed_loop_peak_matches_numerical_maximum(zeta, f_n):
    g = design_pd(zeta, f_n)
    exact = closed_loop_peak(g)
    numeric = peak_magnitude(closed_loop_transfer_function(g))
    assert isinstance(exact, ResonancePeak)
    assert exact.f_hz == pytest.approx(numeric.f_hz, rel=1e-4)
    assert exact.magnitude == pytest.approx(numeric.magnitude, rel=1e-9)
    assert exact.magnitude > 1.0  # the zero makes a peak for every damping


def test_paper_loop_peak_is_about_1_9_db_near_11_6_hz():
    p = closed_loop_peak()
    assert p.magnitude_db == pytest.approx(1.921, abs=1e-3)
    assert p.f_hz == pytest.approx(11.598, abs=1e-3)


def test_target_has_no_peak_above_one_over_root_two():
    assert peak_magnitude(second_order_target(0.75, 15.0)).magnitude <= 1.0 + 1e-9
    assert peak_magnitude(second_order_target(0.5, 15.0)).magnitude > 1.1


def test_peak_magnitude_of_a_discrete_system_stays_below_nyquist():
    Tz = sampled_closed_loop_transfer_function(fs_hz=1000.0)
    p = peak_magnitude(Tz, f_min_hz=0.1)
    assert 0.1 <= p.f_hz < 500.0 and p.magnitude > 1.0
    with pytest.raises(ValueError, match="f_max_hz"):
        peak_magnitude(Tz, f_min_hz=10.0, f_max_hz=5.0)


def test_jury_conditions_agree_with_roots():
    rng = np.random.default_rng(1)
    for _ in range(300):
        c = np.r_[1.0, rng.uniform(-3, 3, 3)]
        assert jury_conditions(c).stable == bool(np.max(np.abs(np.roots(c))) < 1.0)


def test_jury_conditions_of_the_sampled_loop_in_closed_form():
    # z^3 + (p+q-2) z^2 + (1+p) z - q with p = (w_n T)^2/2, q = zeta w_n T
    fs = 500.0
    j = jury_conditions(sampled_characteristic_polynomial(PAPER_GAINS, fs))
    x = PAPER_GAINS.omega_n / fs
    p, q = x * x / 2, PAPER_GAINS.zeta * x
    assert isinstance(j, JuryConditions)
    assert j.p_at_one == pytest.approx(2 * p)
    assert j.minus_p_at_minus_one == pytest.approx(4.0)
    assert j.constant_margin == pytest.approx(1 - q)
    assert j.determinant_margin == pytest.approx(2 * q * (1 - q) - p * (1 + q))
    rows = j.as_rows()
    assert len(rows) == 4 and all(r["holds"] for r in rows)


def test_jury_rejects_bad_coefficients():
    with pytest.raises(ValueError, match="coefficients"):
        jury_conditions([1.0, 2.0])
    with pytest.raises(ValueError, match="coefficients"):
        jury_conditions([0.0, 1.0, 1.0, 1.0])


@pytest.mark.parametrize("zeta, f_n", [(0.75, 15.0), (0.75, 30.0), (0.4, 8.0), (2.0, 15.0)])
def test_closed_form_limit_equals_bisection_and_binds_the_determinant(zeta, f_n):
    g = design_pd(zeta, f_n)
    limit = unfiltered_stability_limit_hz(g)
    assert limit == pytest.approx(minimum_stable_sample_rate(g), rel=1e-5)
    j = jury_conditions(sampled_characteristic_polynomial(g, limit))
    assert abs(j.determinant_margin) < 1e-9
    assert min(j.p_at_one, j.minus_p_at_minus_one, j.constant_margin) > 0.0


def test_limit_does_not_depend_on_k_f():
    g2 = design_pd(plant=PlantParameters(lead_screw_2pi=True))
    assert unfiltered_stability_limit_hz(g2) == pytest.approx(unfiltered_stability_limit_hz())
    assert minimum_stable_sample_rate(g2) == pytest.approx(minimum_stable_sample_rate(), rel=1e-5)


def test_filtered_limit_near_127_hz():
    assert minimum_stable_sample_rate(PAPER_GAINS, 50.0) == pytest.approx(126.97, abs=0.02)


def test_sampled_transfer_function_has_unit_dc_gain_and_the_loop_poles():
    Tz = sampled_closed_loop_transfer_function(PAPER_GAINS, 2000.0, 100.0)
    assert abs(complex(Tz(1.0))) == pytest.approx(1.0, abs=1e-9)
    np.testing.assert_allclose(np.sort_complex(Tz.poles()),
                               np.sort_complex(sampled_loop_poles(PAPER_GAINS, 2000.0, 100.0)),
                               atol=1e-9)
    assert Tz.dt == pytest.approx(1 / 2000.0)


def test_sampled_pair_approaches_the_design_at_high_rates():
    z, f = sampled_pair_damping(PAPER_GAINS, 1e6)
    assert z == pytest.approx(0.75, rel=1e-3) and f == pytest.approx(15.0, rel=1e-3)
    z10, f10 = sampled_pair_damping(PAPER_GAINS, 10_000.0)
    assert abs(z10 - 0.75) < 0.01 and abs(f10 - 15.0) < 0.2


def test_noise_current_formula_unfiltered_and_limits():
    a, fs = 1e-5, 10_000.0
    d_only = PAPER_GAINS.K_D * fs * math.sqrt(2) * a / math.sqrt(3)
    full = noise_current_rms(a)
    assert full == pytest.approx(d_only, rel=0.01) and full > d_only
    assert noise_current_rms(0.0) == 0.0
    # strong filtering leaves the proportional share K_P a / sqrt(3)
    assert noise_current_rms(a, derivative_cutoff_hz=1e-3) == pytest.approx(
        PAPER_GAINS.K_P * a / math.sqrt(3), rel=1e-3)


def test_noise_current_formula_matches_the_impulse_response():
    a, fs, fc = 1e-5, 10_000.0, 300.0
    alpha = derivative_filter_coefficient(fs, fc)
    k = np.arange(1, 4000)
    h = np.r_[PAPER_GAINS.K_P + PAPER_GAINS.K_D * fs * (1 - alpha),
              -PAPER_GAINS.K_D * fs * (1 - alpha) ** 2 * alpha ** (k - 1)]
    assert noise_current_rms(a, PAPER_GAINS, fs, fc) == pytest.approx(
        a / math.sqrt(3) * math.sqrt(np.sum(h**2)), rel=1e-9)


def test_cutoff_for_a_noise_budget():
    fc = derivative_cutoff_for_noise_current(1.0, 1e-5)
    assert noise_current_rms(1e-5, derivative_cutoff_hz=fc) == pytest.approx(1.0, rel=1e-6)
    assert 350 < fc < 400
    assert derivative_cutoff_for_noise_current(100.0, 1e-5) is None  # no filter needed
    with pytest.raises(ValueError, match="rms_a"):
        derivative_cutoff_for_noise_current(0.01, 1e-5)


def test_derivative_filter_table_rows():
    rows = derivative_filter_table((None, 200.0))
    assert rows[0]["cutoff, Hz"] == "none" and rows[1]["cutoff, Hz"] == 200.0
    assert rows[0]["alpha"] == 0.0
    assert rows[0]["step overshoot, %"] == pytest.approx(19.6, abs=0.1)
    assert rows[1]["noise current RMS, A"] == pytest.approx(0.552, abs=1e-3)
    assert rows[0]["peak |X/R|, dB"] == pytest.approx(1.94, abs=0.01)


def test_design_pd_refuses_an_f_n_whose_k_p_underflows():
    """f_n = 1e-200 Hz: ω_n² underflows to 0, refused under ``f_n_hz`` with the usable range."""
    with pytest.raises(ParameterError) as info:
        design_pd(f_n_hz=1e-200)
    assert str(info.value) == ("f_n_hz = 1e-200 Hz gives K_P = K_f·ω_n² = 0 A/m, outside the "
                               "float range; choose a natural frequency between about 1e-150 "
                               "and 1e150 Hz")
    assert info.value.parameters == ("f_n_hz",)


def test_design_pd_refuses_an_f_n_whose_k_p_overflows_with_a_value_error():
    """ω_n² beyond the float range is the documented ValueError naming f_n_hz, not OverflowError."""
    with pytest.raises(ParameterError) as info:
        design_pd(f_n_hz=1e160)
    assert info.value.parameters == ("f_n_hz",)
    assert str(info.value).startswith("f_n_hz = 1e+160 Hz gives K_P = K_f·ω_n² = inf A/m")


def test_design_pd_refuses_a_zeta_whose_k_d_overflows():
    """ζ = 1e300 at 10 GHz: K_P is finite but 2ζω_n·K_f is not, refused under ``zeta``."""
    with pytest.raises(ParameterError) as info:
        design_pd(zeta=1e300, f_n_hz=1e10)
    assert str(info.value) == ("zeta = 1e+300 with f_n = 1e+10 Hz gives K_D = 2ζω_n·K_f = inf "
                               "A·s/m, outside the float range")
    assert info.value.parameters == ("zeta",)


@pytest.mark.parametrize("kwargs, name, shown", [
    ({"zeta": 0.0}, "zeta", "0"),
    ({"zeta": -0.5}, "zeta", "-0.5"),
    ({"f_n_hz": 0.0}, "f_n_hz", "0"),
    ({"f_n_hz": -15.0}, "f_n_hz", "-15"),
])
def test_second_order_target_errors_name_the_parameter(kwargs, name, shown):
    """A non-positive ``zeta`` or ``f_n_hz`` is refused in a message naming it."""
    with pytest.raises(ParameterError) as info:
        second_order_target(**kwargs)
    assert str(info.value) == f"{name} must be > 0, got {shown}"
    assert info.value.parameters == (name,)


def test_second_order_target_signals_are_r_and_x():
    """Input ``r``, output ``x``: the target can stand in for the loop in a block diagram."""
    target = second_order_target()
    loop = closed_loop_transfer_function()
    assert list(target.input_labels) == ["r"] == list(loop.input_labels)
    assert list(target.output_labels) == ["x"] == list(loop.output_labels)


def test_sampled_characteristic_polynomial_default_rate_is_10_khz():
    """The default call is the explicit 10 kHz call, bit for bit (and 10.001 kHz differs)."""
    default = sampled_characteristic_polynomial()
    explicit = sampled_characteristic_polynomial(PAPER_GAINS, 10_000.0, None)
    assert default.tobytes() == explicit.tobytes()
    assert not np.array_equal(default, sampled_characteristic_polynomial(PAPER_GAINS, 10_001.0))
    # and it is the cubic of T = 1e-4 s: z³ + (b c1 − 2) z² + (1 + b(c1 − c0)) z − b c0
    T = 1e-4
    b = T * T / (2.0 * PAPER_GAINS.K_f)
    c0 = PAPER_GAINS.K_D / T
    c1 = PAPER_GAINS.K_P + c0
    np.testing.assert_allclose(default, [1.0, b * c1 - 2.0, 1.0 + b * (c1 - c0), -b * c0],
                               rtol=1e-12, atol=1e-15)


def test_minimum_stable_sample_rate_refuses_a_limit_just_above_1_ghz():
    """Lowest stable rate between 1 GHz and 1 GHz + 0.5 Hz: refused, not returned.

    The gains are placed (ζ ≈ 0.195, f_n ≈ 97.7 MHz) so that the upward search, which starts
    at f_n/100 and multiplies by 4, would land on 1e9 + 0.5 Hz, and the loop is unstable at
    1 GHz but stable at 1e9 + 0.5 Hz.  No rate below 1 GHz is stable, so the documented refusal
    is the right answer.
    """
    f_n = 100.0 * (1e9 + 0.5) / 1024.0
    gains = design_pd(zeta=0.1951261575, f_n_hz=f_n)
    top = max(1e3, 10.0 * (f_n * 1e-3)) * 4.0 ** 5
    assert 1e9 < top <= 1e9 + 0.5
    assert not is_sampled_loop_stable(gains, 1e9)
    assert is_sampled_loop_stable(gains, top)
    with pytest.raises(ValueError) as info:
        minimum_stable_sample_rate(gains)
    assert str(info.value) == ("no sample rate below 1 GHz makes the sampled PD loop stable "
                               f"with K_P = {gains.K_P:.4g}, K_D = {gains.K_D:.4g}")


@pytest.mark.parametrize("f_max_hz, shown", [(0.0, "0"), (-1.0, "-1"), (math.inf, "inf")])
def test_peak_magnitude_bad_f_max_is_named(f_max_hz, shown):
    """A non-positive or infinite ``f_max_hz`` is reported as ``f_max_hz``."""
    with pytest.raises(ParameterError) as info:
        peak_magnitude(closed_loop_transfer_function(), f_max_hz=f_max_hz)
    expected = (f"f_max_hz must be > 0, got {shown}" if math.isfinite(f_max_hz)
                else f"f_max_hz must be a finite real number, got {shown}")
    assert str(info.value) == expected
    assert info.value.parameters == ("f_max_hz",)


def test_peak_magnitude_of_a_falling_response_is_at_the_lower_band_end():
    """ζ = 1: |G| falls from 1 at every frequency, so the maximum is at ``f_min_hz``."""
    target = second_order_target(zeta=1.0, f_n_hz=15.0)
    peak = peak_magnitude(target, f_min_hz=0.01)
    assert peak.f_hz == 0.01
    u = 0.01 / 15.0
    expected = 1.0 / abs(complex(1.0 - u * u, 2.0 * u))  # |1/(1 − u² + 2jζu)|, ζ = 1
    assert peak.magnitude == pytest.approx(expected, rel=1e-12)


def test_peak_magnitude_of_a_rising_response_is_at_the_upper_band_end():
    """s/(s + 1) rises over the whole band, so the maximum is at ``f_max_hz``."""
    high_pass = control.tf([1.0, 0.0], [1.0, 1.0])
    peak = peak_magnitude(high_pass, f_min_hz=0.01, f_max_hz=50.0)
    assert peak.f_hz == 50.0
    w = 2.0 * math.pi * 50.0
    assert peak.magnitude == pytest.approx(w / math.hypot(1.0, w), rel=1e-12)


# --- contracts: defaults, messages and forwarded keywords ---
# Survivors of the 2026-12-20 fresh mutation sample (seed 2): defaults, messages and forwarded keywords of control_design, hosidf and tuning


def test_peak_magnitude_default_band_starts_at_0_01_hz():
    # documented lower end of the band: 0.01 Hz. A first-order low-pass is largest at the
    # lowest frequency, so its peak is found at f_min_hz itself.
    assert inspect.signature(peak_magnitude).parameters["f_min_hz"].default == 0.01
    p = peak_magnitude(control.tf([1.0], [1.0, 1.0]))
    assert p.f_hz == pytest.approx(0.01, rel=1e-6)
    w = 2 * np.pi * 0.01
    assert p.magnitude == pytest.approx(1.0 / np.sqrt(1.0 + w * w), rel=1e-9)


# ---------------------------------------------------------------------------------------------
# errors that name the parameter they blame


def test_design_pd_blames_the_natural_frequency():
    with pytest.raises(ValueError, match="^f_n_hz = 1e.308 Hz gives K_P") as info:
        design_pd(f_n_hz=1e308)
    assert info.value.parameters == ("f_n_hz",)


def test_cutoff_and_breakaway_errors_name_the_parameters_in_the_library():
    from shaketable_lab.friction import LuGre
    from shaketable_lab.model.control_design import derivative_filter_coefficient

    with pytest.raises(_validate.ParameterError, match="derivative_cutoff_hz") as info:
        derivative_filter_coefficient(1000.0, 500.0)
    assert info.value.parameters == ("derivative_cutoff_hz", "fs_hz")
    with pytest.raises(_validate.ParameterError, match="static_a must be >= coulomb_a") as info:
        LuGre(2.0, 0.0)
    assert info.value.parameters == ("static_a", "coulomb_a")


# ---------------------------------------------------------------------------------------------
# derivative_cutoff_for_noise_current


def _noise_rms(a, gains, fs_hz, cutoff_hz):
    """RMS current of uniform noise on (−a, a) through the PD, from its impulse response.

    h_0 = K_P + c, h_k = −c (1 − α) α^(k−1) for k >= 1, c = K_D f_s (1 − α), α = e^(−2π f_c/f_s):
    Σ h_k² = h_0² + c² (1 − α)² / (1 − α²) (a geometric series), times σ² = a²/3.
    """
    alpha = 0.0 if cutoff_hz is None else math.exp(-2.0 * math.pi * cutoff_hz / fs_hz)
    c = gains.K_D * fs_hz * (1.0 - alpha)
    total = (gains.K_P + c) ** 2 + c * c * (1.0 - alpha) ** 2 / (1.0 - alpha * alpha)
    return a * math.sqrt(total / 3.0)


def _cutoff_by_root_finding(rms_a, a, gains, fs_hz):
    """The cutoff where :func:`_noise_rms` equals ``rms_a``, by Brent's method on log f_c."""
    def excess(log_fc):
        return _noise_rms(a, gains, fs_hz, math.exp(log_fc)) / rms_a - 1.0

    return math.exp(brentq(excess, math.log(1e-15 * fs_hz), math.log(0.499999 * fs_hz),
                           xtol=1e-14, rtol=1e-15, maxiter=500))


def _floor(a, gains=PAPER_GAINS):
    """The proportional term's share of the noise current, K_P a/√3, A."""
    return gains.K_P * a / math.sqrt(3.0)


# The paper's loop slowed down 15000 times (f_n = 1 mHz, fs = 0.667 Hz, the same fs/f_n):
# every cutoff scales by 1/15000, so a budget just above the floor needs a cutoff of ~1e-9 Hz.
SLOW_GAINS = design_pd(0.75, 15.0 / 15_000.0)


SLOW_FS_HZ = 10_000.0 / 15_000.0


CASES = {
    # name: (rms_a, a, gains, fs_hz, rtol of the cutoff against the root finder)
    "paper budget 1 A": (1.0, 1e-5, PAPER_GAINS, 10_000.0, 1e-9),
    "budget 80 % of unfiltered": (0.8 * _noise_rms(1e-5, PAPER_GAINS, 10_000.0, None), 1e-5,
                                  PAPER_GAINS, 10_000.0, 1e-9),
    "coarse sensor, 1 kHz": (5.0, 1e-4, PAPER_GAINS, 1_000.0, 1e-9),
    # 0.1 % above the floor: a cutoff of ~0.01 Hz.  The noise exceeds the floor by only 1e-3
    # relative there, so a 1e-16 error in the noise moves the root by ~1e-13; rtol 1e-7.
    "0.1 % above the floor": (_floor(1e-5) * (1 + 1e-3), 1e-5, PAPER_GAINS, 10_000.0, 1e-7),
    # 1.5e-6 above the floor on the slowed loop: a cutoff of ~1e-9 Hz, within a factor 2 of
    # the bottom of the search range (1e-9 fs); rtol 1e-6 for the same conditioning reason.
    "slowed loop near the floor": (_floor(1e-5, SLOW_GAINS) * (1 + 1.5e-6), 1e-5, SLOW_GAINS,
                                   SLOW_FS_HZ, 1e-6),
}


@pytest.mark.parametrize("case", list(CASES))
def test_the_cutoff_makes_the_noise_current_equal_the_budget(case):
    rms_a, a, gains, fs_hz, rtol = CASES[case]
    fc = derivative_cutoff_for_noise_current(rms_a, a, gains, fs_hz)
    assert isinstance(fc, float) and 0.0 < fc < fs_hz / 2.0
    # the bisection stops at a bracket of 1e-12 in log f_c; d log(noise)/d log(f_c) <= 1, so
    # the noise current meets the budget to ~1e-12: 1e-11 relative
    assert noise_current_rms(a, gains, fs_hz, fc) == pytest.approx(rms_a, rel=1e-11)
    assert _noise_rms(a, gains, fs_hz, fc) == pytest.approx(rms_a, rel=1e-11)
    assert fc == pytest.approx(_cutoff_by_root_finding(rms_a, a, gains, fs_hz), rel=rtol)


def test_the_paper_budget_cutoff_is_382_hz():
    # chapter 3 quotes it: 1 A of noise current from 10 µm of sensor noise at 10 kHz
    assert round(derivative_cutoff_for_noise_current(1.0, 1e-5)) == 382


@pytest.mark.parametrize("relative_budget", [1 + 1e-3, 1.01, 1.5, 3.0])
def test_slowing_the_loop_down_scales_the_cutoff(relative_budget):
    # time scaling by s: K_P and K_D·fs scale by 1/s², so with the budget the same multiple of
    # the floor, α (and so f_c/f_s) is unchanged: f_c scales by 1/s.
    fc = derivative_cutoff_for_noise_current(_floor(1e-5) * relative_budget, 1e-5)
    slow = derivative_cutoff_for_noise_current(_floor(1e-5, SLOW_GAINS) * relative_budget, 1e-5,
                                               SLOW_GAINS, SLOW_FS_HZ)
    assert slow == pytest.approx(fc / 15_000.0, rel=1e-7)  # conditioning near the floor, above


def test_refuses_a_budget_at_or_below_the_floor():
    a = 1e-5
    floor = _floor(a)
    # the message names the floor K_P·a/√3 = 0.02714 A for the paper's gains and 10 µm
    start = r"^rms_a must exceed K_P·a/√3 = 0\.02714 A, which the derivative filter cannot remove"
    assert f"{floor:.4g}" == "0.02714"
    for rms_a in (0.5 * floor, 0.9 * floor, floor, floor * (1 + 1e-9)):
        with pytest.raises(ValueError, match=start + ", got " + re_float(rms_a) + "$"):
            derivative_cutoff_for_noise_current(rms_a, a)


def test_accepts_a_budget_just_above_the_floor():
    a = 1e-5
    for relative_budget in (1 + 1e-3, 1.1, 1.5, 2.5):
        rms_a = _floor(a) * relative_budget
        fc = derivative_cutoff_for_noise_current(rms_a, a)
        assert noise_current_rms(a, PAPER_GAINS, 10_000.0, fc) == pytest.approx(rms_a, rel=1e-11)


def re_float(x):
    """A regular expression matching ``repr(x)`` literally."""
    return repr(x).replace(".", r"\.").replace("+", r"\+")


def test_no_filter_when_the_unfiltered_current_meets_the_budget():
    a = 1e-5
    unfiltered = noise_current_rms(a)  # 6.13 A
    assert unfiltered == pytest.approx(_noise_rms(a, PAPER_GAINS, 10_000.0, None), rel=1e-14)
    assert derivative_cutoff_for_noise_current(unfiltered, a) is None  # met exactly
    assert derivative_cutoff_for_noise_current(2.0 * unfiltered, a) is None
    assert derivative_cutoff_for_noise_current(unfiltered * (1 - 1e-9), a) is not None


def test_the_top_cutoff_when_no_cutoff_below_nyquist_is_low_enough():
    # between the current at a cutoff at fs/2 (α = e^−π) and the unfiltered current no cutoff
    # below fs/2 meets the budget: the answer is the highest cutoff the filter accepts,
    # 0.5·fs·(1 − 1e-12); exp(log x) reproduces x to a few ulps, hence rel=1e-14.
    a, fs_hz = 1e-5, 10_000.0
    at_nyquist = _noise_rms(a, PAPER_GAINS, fs_hz, 0.5 * fs_hz)
    unfiltered = _noise_rms(a, PAPER_GAINS, fs_hz, None)
    assert at_nyquist < 0.95 * unfiltered
    top = 0.5 * fs_hz * (1 - 1e-12)
    for rms_a in (0.5 * (at_nyquist + unfiltered), 0.99 * unfiltered, at_nyquist * (1 + 1e-6)):
        fc = derivative_cutoff_for_noise_current(rms_a, a, PAPER_GAINS, fs_hz)
        assert fc == pytest.approx(top, rel=1e-14) and fc < fs_hz / 2.0
        assert noise_current_rms(a, PAPER_GAINS, fs_hz, fc) <= rms_a
    # a budget met exactly at the top cutoff ("stays within" includes equality) returns it
    exactly = noise_current_rms(a, PAPER_GAINS, fs_hz, fc)
    assert derivative_cutoff_for_noise_current(exactly, a, PAPER_GAINS, fs_hz) == pytest.approx(
        fc, rel=1e-14)


@pytest.mark.parametrize("name, bad", [
    ("rms_a", 0.0), ("rms_a", -1.0), ("noise_m", 0.0), ("noise_m", -1e-5),
    ("fs_hz", 0.0), ("fs_hz", -10.0),
])
def test_each_bad_parameter_is_named(name, bad):
    kwargs = {"rms_a": 1.0, "noise_m": 1e-5, "fs_hz": 10_000.0, name: bad}
    with pytest.raises(ParameterError, match=rf"^{name} must be > 0, got {bad:g}$") as info:
        derivative_cutoff_for_noise_current(**kwargs)
    assert info.value.parameters == (name,)


@pytest.mark.parametrize("name", ["rms_a", "noise_m", "fs_hz"])
def test_a_non_finite_parameter_is_named(name):
    kwargs = {"rms_a": 1.0, "noise_m": 1e-5, "fs_hz": 10_000.0, name: float("nan")}
    with pytest.raises(ParameterError, match=rf"^{name} must be a finite real number, got nan$"):
        derivative_cutoff_for_noise_current(**kwargs)
