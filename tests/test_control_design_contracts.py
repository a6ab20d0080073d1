"""Contracts of ``control_design`` that the other tests leave open.

* :func:`design_pd` — the two float-range refusals: an ``f_n_hz`` whose K_P underflows, and a
  ``zeta`` whose K_D overflows, each with its full message naming the parameter.
* :func:`second_order_target` — its errors name the parameter at fault (``zeta``,
  ``f_n_hz``), and the system's signals are labelled ``r`` (input) and ``x`` (output), like
  :func:`closed_loop_transfer_function`'s.
* :func:`sampled_characteristic_polynomial` — its default sample rate is 10 kHz (the
  default call equals the explicit one bit for bit).
* :func:`minimum_stable_sample_rate` — the 1 GHz limit of its upward search: a loop whose
  lowest stable rate lies a fraction of a hertz above 1 GHz is refused with the documented
  message, not answered with a rate above the limit.
* :func:`peak_magnitude` — a bad ``f_max_hz`` is reported under that name; a response that
  falls (or rises) over the whole band has its maximum at the band's end, the grid point
  itself, with the magnitude there.
"""

import math

import control
import numpy as np
import pytest

from shaketable_lab._validate import ParameterError
from shaketable_lab.control_design import (PAPER_GAINS, closed_loop_transfer_function, design_pd,
                                           is_sampled_loop_stable, minimum_stable_sample_rate,
                                           peak_magnitude, sampled_characteristic_polynomial,
                                           second_order_target)


# ---------------------------------------------------------------------------------------------
# design_pd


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


# ---------------------------------------------------------------------------------------------
# second_order_target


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


# ---------------------------------------------------------------------------------------------
# sampled_characteristic_polynomial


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


# ---------------------------------------------------------------------------------------------
# minimum_stable_sample_rate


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


# ---------------------------------------------------------------------------------------------
# peak_magnitude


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
