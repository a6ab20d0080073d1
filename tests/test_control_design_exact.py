"""Exact contracts of two pieces of ``control_design`` that the book displays or quotes.

* :meth:`JuryConditions.as_rows` — the Jury table of chapter 3: exactly four rows, in order,
  with their exact labels and keys, margins equal to the Jury margins computed here from the
  characteristic polynomial (written out independently from the closed-form cubic), and
  ``holds`` true only for a strictly positive margin (a root *on* the unit circle is not inside
  it).
* :func:`derivative_cutoff_for_noise_current` — its defining property (the noise current at
  the returned cutoff equals the requested RMS, checked against a noise formula and a root
  finder written here), the floor :math:`K_P a/\\sqrt 3` below which it refuses (boundary
  included), the two ends of its range (``None`` when the unfiltered derivative already meets
  the budget, the top cutoff just below fs/2 when no cutoff does), its precision near the floor
  and on a slowed-down loop, and the messages that name each parameter.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from shaketable_lab._validate import ParameterError
from shaketable_lab.model.control_design import (PAPER_GAINS, derivative_cutoff_for_noise_current,
                                                 design_pd, noise_current_rms)
from shaketable_lab.model.sampled_loop import (JuryConditions, jury_conditions,
                                               sampled_characteristic_polynomial)

LABELS = ["P(1) > 0", "−P(−1) > 0", "1 − |a0| > 0", "1 − a0² − |a0·a2 − a1| > 0"]


# ---------------------------------------------------------------------------------------------
# JuryConditions.as_rows


def _closed_form_cubic(gains, fs_hz):
    """The unfiltered loop's cubic z³ + (p + q − 2) z² + (1 + p) z − q, p = (ω_n T)²/2, q = ζω_n T.

    Written from the design rule, not from the library's polynomial code.
    """
    x = gains.omega_n / fs_hz
    p, q = x * x / 2.0, gains.zeta * x
    return np.array([1.0, p + q - 2.0, 1.0 + p, -q])


def _jury_margins(coefficients):
    """The four Jury margins of a monic-normalised cubic, evaluated directly."""
    c = np.asarray(coefficients, dtype=float) / coefficients[0]
    _, a2, a1, a0 = c
    return [np.polyval(c, 1.0), -np.polyval(c, -1.0), 1.0 - abs(a0),
            1.0 - a0 ** 2 - abs(a0 * a2 - a1)]


@pytest.mark.parametrize("fs_hz, holds", [
    (10_000.0, [True, True, True, True]),   # the paper's loop: stable
    (500.0, [True, True, True, True]),
    (100.0, [True, True, True, False]),     # below the ~120.5 Hz limit: the complex pair is out
])
def test_jury_rows_are_the_four_conditions_with_their_margins(fs_hz, holds):
    cubic = _closed_form_cubic(PAPER_GAINS, fs_hz)
    # the library's polynomial is this cubic (so the rows below describe the sampled loop)
    np.testing.assert_allclose(sampled_characteristic_polynomial(PAPER_GAINS, fs_hz), cubic,
                               rtol=1e-12, atol=1e-15)
    rows = jury_conditions(sampled_characteristic_polynomial(PAPER_GAINS, fs_hz)).as_rows()
    assert [list(r) for r in rows] == [["condition", "margin", "holds"]] * 4
    assert [r["condition"] for r in rows] == LABELS
    # margins: round-off of a few 1e-16 in the coefficients, and P(1) = 2p is a cancellation
    # of O(1) terms down to ~1e-5 at 10 kHz, so 1e-9 relative plus 1e-14 absolute
    for row, expected in zip(rows, _jury_margins(cubic)):
        assert type(row["margin"]) is float
        assert row["margin"] == pytest.approx(expected, rel=1e-9, abs=1e-14)
    assert [r["holds"] for r in rows] == holds
    assert all(type(r["holds"]) is bool for r in rows)


@pytest.mark.parametrize("roots, marginal", [
    ([1.0, 0.5, -0.5], 0),       # a real root at z = +1: P(1) = 0
    ([-1.0, 0.5, -0.5], 1),      # a real root at z = −1: −P(−1) = 0
    ([1j, -1j, 0.5], 3),         # a complex pair on the unit circle: determinant margin 0
])
def test_a_root_on_the_unit_circle_is_not_inside_it(roots, marginal):
    coefficients = np.real(np.poly(roots))  # exact in binary for these roots
    j = jury_conditions(coefficients)
    rows = j.as_rows()
    assert rows[marginal]["margin"] == 0.0
    assert rows[marginal]["holds"] is False
    assert j.stable is False
    others = [r for k, r in enumerate(rows) if k != marginal]
    assert all(r["holds"] is (r["margin"] > 0) for r in others)


def test_rows_follow_the_fields_in_order():
    j = JuryConditions(p_at_one=0.25, minus_p_at_minus_one=-2.0, constant_margin=0.0,
                       determinant_margin=np.float64(0.5))
    assert j.as_rows() == [
        {"condition": LABELS[0], "margin": 0.25, "holds": True},
        {"condition": LABELS[1], "margin": -2.0, "holds": False},
        {"condition": LABELS[2], "margin": 0.0, "holds": False},
        {"condition": LABELS[3], "margin": 0.5, "holds": True},
    ]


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
