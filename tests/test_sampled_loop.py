"""The sampled loop, :mod:`shaketable_lab.model.sampled_loop`: Jury's table, delays, poles.

* :meth:`JuryConditions.as_rows`, the Jury table of chapter 3: exactly four rows, in order, with
  their exact labels and keys, margins equal to the Jury margins computed here from the
  characteristic polynomial (written out independently from the closed-form cubic), and
  ``holds`` true only for a strictly positive margin (a root *on* the unit circle is not inside it).
* :func:`delayed_loop_poles`: the poles are those of the gains passed (with no delay, the poles
  of :func:`sampled_loop_poles`); anything but a
  :class:`~shaketable_lab.model.control_design.PDGains` is refused, a bad ``fs_hz`` named.
* :func:`largest_stable_delay`: its search returns the largest stable delay of a known monotone
  stability test, up to its 65536-sample limit.
"""

import importlib

import numpy as np
import pytest

from shaketable_lab._validate import ParameterError
from shaketable_lab.model.control_design import PAPER_GAINS, design_pd
from shaketable_lab.model.sampled_loop import (JuryConditions, delayed_loop_poles, jury_conditions,
                                               sampled_characteristic_polynomial,
                                               sampled_loop_poles)


ssim = importlib.import_module("shaketable_lab.model.sampled_loop")  # where the delay search runs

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
# delayed_loop_poles


def test_delayed_loop_poles_use_the_gains_passed():
    """No delay: the poles of ``sampled_loop_poles`` for those gains, not the paper's."""
    gains = design_pd(zeta=0.3, f_n_hz=40.0)
    poles = np.sort_complex(delayed_loop_poles(gains, fs_hz=2_000.0, delay_samples=0))
    expected = np.sort_complex(sampled_loop_poles(gains, fs_hz=2_000.0))
    np.testing.assert_allclose(poles, expected, rtol=0, atol=1e-12)
    paper = np.sort_complex(delayed_loop_poles(PAPER_GAINS, fs_hz=2_000.0, delay_samples=0))
    assert np.max(np.abs(poles - paper)) > 1e-3
    # and None means the paper's gains
    np.testing.assert_array_equal(delayed_loop_poles(None, fs_hz=2_000.0, delay_samples=3),
                                  delayed_loop_poles(PAPER_GAINS, fs_hz=2_000.0, delay_samples=3))


def test_delayed_loop_poles_refuse_other_gains_types():
    """A non-PDGains ``gains`` is a TypeError naming the type given."""
    with pytest.raises(TypeError) as info:
        delayed_loop_poles("paper")
    assert str(info.value) == "gains must be a PDGains (see design_pd), got str"


def test_delayed_loop_poles_names_the_sample_rate():
    with pytest.raises(ParameterError, match=r"^fs_hz must be > 0, got 0$") as info:
        ssim.delayed_loop_poles(PAPER_GAINS, 0.0)
    assert info.value.parameters == ("fs_hz",)


# ---------------------------------------------------------------------------------------------
# largest_stable_delay


@pytest.mark.parametrize("margin", [5, 37, 40_000, 65_535])
def test_largest_stable_delay_finds_the_margin_of_a_monotone_test(monkeypatch, margin):
    """Stable for delays up to ``margin`` samples and unstable beyond: the search returns it.

    Delays of tens of thousands of samples are far too costly to root (a polynomial of that
    degree), so the stability test is replaced by a known one; the search is what is checked.
    """
    asked = []

    def stable(gains, fs_hz, cutoff_hz, n):
        asked.append(n)
        return n <= margin

    monkeypatch.setattr(ssim, "_stable_with_delay", stable)
    assert ssim.largest_stable_delay(PAPER_GAINS, 10_000.0) == margin
    assert max(asked) <= 1 << 16


def test_largest_stable_delay_refuses_beyond_65536_samples(monkeypatch):
    monkeypatch.setattr(ssim, "_stable_with_delay", lambda g, fs, fc, n: n <= 65_536)
    with pytest.raises(ValueError, match="^the loop stays stable for delays beyond 65536 samples$"):
        ssim.largest_stable_delay(PAPER_GAINS, 10_000.0)
