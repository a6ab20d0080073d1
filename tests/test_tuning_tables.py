"""The tuning tables the book shows, value by value.

Pins down :meth:`FeedforwardResidual.rows` (the residual at FF*: exact keys,
four-significant-digit amplitudes, the difference in % to one decimal, and
"significant" as *strictly* above the threshold) and the numbers of
:func:`cost_weakness_examples` against Eq. 7 and the two robust costs worked
out by hand on the spectra its docstring describes.
"""

import math

import numpy as np
import pytest

from shaketable_lab.tuning import COST_METHODS, FeedforwardResidual, cost_weakness_examples

ROW_KEYS = {"k", "predicted_m", "measured_m", "difference_pct", "threshold_m", "significant"}


def _four_significant(x: float) -> float:
    """x rounded to four significant digits, as the book's tables print it."""
    if x == 0:
        return 0.0
    digits = 3 - math.floor(math.log10(abs(x)))
    return round(float(x), digits)


def _residual(k, predicted, measured, threshold) -> FeedforwardResidual:
    """A residual whose harmonic arrays are chosen by hand (the per-sample fields are unused)."""
    z = np.zeros(4)
    return FeedforwardResidual(mismatch_a=z, period_mean_a=z, k=np.asarray(k),
                               predicted_m=np.asarray(predicted, float),
                               measured_m=np.asarray(measured, float),
                               threshold_m=np.asarray(threshold, float),
                               current_rms_a=0.0, d_term_noise_rms_a=0.0,
                               velocity_jitter_m_s=0.0, window_s=0.0)


# k = 0 and 1 are not rows (k_min = 2); k = 2…5 are chosen so that each column's rounding shows:
#   k=2: +20 % exactly, measured == threshold (not significant: the test is strict)
#   k=3: +2.880583 % (one decimal: 2.9), measured above threshold
#   k=4: −50 %, below threshold
#   k=5: +11.11 %, above threshold
HAND = _residual(
    np.arange(6),
    predicted=[9.0e-3, 1.0e-3, 1.2e-6, 1.234567e-5, 4.5e-7, 7.777777e-8],
    measured=[9.0e-3, 1.0e-3, 1.0e-6, 1.2e-5, 9.0e-7, 7.0e-8],
    threshold=[1.0, 1.0, 1.0e-6, 3.333333e-6, 2.0e-6, 5.0e-8],
)


def test_residual_rows_by_hand():
    assert HAND.rows() == [
        {"k": 2, "predicted_m": 1.2e-6, "measured_m": 1.0e-6, "difference_pct": 20.0,
         "threshold_m": 1.0e-6, "significant": False},
        {"k": 3, "predicted_m": 1.235e-5, "measured_m": 1.2e-5, "difference_pct": 2.9,
         "threshold_m": 3.333e-6, "significant": True},
        {"k": 4, "predicted_m": 4.5e-7, "measured_m": 9.0e-7, "difference_pct": -50.0,
         "threshold_m": 2.0e-6, "significant": False},
        {"k": 5, "predicted_m": 7.778e-8, "measured_m": 7.0e-8, "difference_pct": 11.1,
         "threshold_m": 5.0e-8, "significant": True},
    ]


def test_residual_rows_start_at_k_min_and_hold_plain_numbers():
    rows = HAND.rows(k_min=4)
    assert [r["k"] for r in rows] == [4, 5]
    for r in HAND.rows():
        assert set(r) == ROW_KEYS
        assert type(r["k"]) is int and type(r["significant"]) is bool
        # one decimal: a float such as 2.9, not an int 3 nor 2.88
        assert isinstance(r["difference_pct"], float)


def test_residual_rows_of_a_simulated_run_follow_its_fields():
    """On a real run, every row is the residual's own arrays, rounded as stated."""
    from shaketable_lab import simulate
    from shaketable_lab.tuning import feedforward_residual

    res = feedforward_residual(simulate(ff_gain=1.0, periods=3, noise_m=1e-5, seed=4))
    rows = res.rows()
    assert [r["k"] for r in rows] == list(range(2, int(res.k[-1]) + 1))
    for r in rows:
        k = r["k"]
        p, m, t = float(res.predicted_m[k]), float(res.measured_m[k]), float(res.threshold_m[k])
        assert {key: v for key, v in r.items() if key != "difference_pct"} == {
            "k": k, "predicted_m": _four_significant(p), "measured_m": _four_significant(m),
            "threshold_m": _four_significant(t), "significant": m > t}
        # the difference to one decimal; compared within half a step (plus round-off), as the
        # value computed here in another order may sit on the other side of a rounding edge
        pct = 100.0 * (p - m) / m
        assert r["difference_pct"] == round(r["difference_pct"], 1)
        assert abs(r["difference_pct"] - pct) <= 0.05 + 1e-12 * abs(pct)
    # the run holds both kinds of harmonic, so the column is not constant
    assert {r["significant"] for r in rows} == {True, False}


def test_cost_weakness_examples_against_eq7_by_hand():
    """The docstring's spectra, scored by hand.

    a: |Y_3|/|Y_1| = 1e-3;  b: a plus 1e-5 at k = 5;  c: 1e-3 at k = 3 and 1e-4 at k = 9.
    The records are noiseless, so exactly the harmonics put in are significant:
    Eq. 7 is their mean ratio, "sum" their sum, "distortion" the root of the sum of squares.

    Tolerance: the spectra come from an FFT, so the bins that are zero in exact arithmetic hold
    round-off of about 1e-16 of the fundamental; nine of them in "sum" move a value of 1e-3 by
    up to ~1e-12 relative.  1e-11 allows that and nothing else.
    """
    ex = cost_weakness_examples()
    assert set(ex) == {"division_by_NK", "depends_on_K"}
    assert set(ex["division_by_NK"]) == set(COST_METHODS)
    expected = {
        "paper": (1e-3, (1e-3 + 1e-5) / 2),
        "sum": (1e-3, 1e-3 + 1e-5),
        "distortion": (1e-3, math.hypot(1e-3, 1e-5)),
    }
    for method, (one, two) in expected.items():
        got = ex["division_by_NK"][method]
        assert got == pytest.approx((one, two), rel=1e-11), method
    assert ex["depends_on_K"] == pytest.approx({"K=5": 1e-3, "K=10": (1e-3 + 1e-4) / 2}, rel=1e-11)
