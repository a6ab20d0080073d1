"""The closed-loop noise-floor table, the predicted flag rate and the calibration table, by value.

Pins down :func:`noise_floor_rows` (the exact keys of each row, every value
recomputed here from the prediction's fields and from the records' own
per-period spectra, with the stated rounding), :meth:`NoiseFloorPrediction.flag_rate`
(0 at DC, the F distribution's tail at ρF^η elsewhere, its default η) and
:func:`calibration` (the F-test counted by hand on the same noise-only
records, 1 − η to four decimals, its defaults).

The F distribution with 2 and m degrees of freedom has a closed form, used
here in place of the library's scipy calls: survival
:math:`(1 + 2x/m)^{-m/2}`, so the η-quantile is :math:`\\tfrac{m}{2}((1-\\eta)^{-2/m} - 1)`.
"""

import math

import numpy as np
import pytest

from shaketable_lab.hosidf import (HarmonicAnalysis, NoiseFloorPrediction, calibration,
                                   closed_loop_noise_floor, noise_floor_rows, noise_only_analysis)

K, N, SEEDS, NOISE_M = 10, 9, 40, 1e-4

BASE_KEYS = {"k", "S", "sigma_first_order_m", "sigma_predicted_m", "sigma_measured_m",
             "first_order_error_pct", "predicted_error_pct", "rho", "std_mean_predicted_m",
             "std_mean_measured_m", "inflation"}
FRICTION_KEYS = {"sigma_friction_m", "friction_ratio"}


def _four_significant(x: float) -> float:
    """x rounded to four significant digits, as the book's tables print it."""
    if x == 0:
        return 0.0
    return round(float(x), 3 - math.floor(math.log10(abs(x))))


def _f_quantile(eta: float, m: int) -> float:
    """F^η with 2 and m degrees of freedom (closed form)."""
    return 0.5 * m * ((1.0 - eta) ** (-2.0 / m) - 1.0)


def _f_tail(x, m: int):
    """P(F_{2,m} > x) (closed form)."""
    return (1.0 + 2.0 * np.asarray(x) / m) ** (-0.5 * m)


def _eq4(output_periods: np.ndarray) -> np.ndarray:
    """Eq. 4 by hand: sum over periods of |Y_n − Ȳ|² / (N(N − 1)), per record and k."""
    n = output_periods.shape[-2]
    dev = output_periods - output_periods.mean(axis=-2, keepdims=True)
    return (dev.real**2 + dev.imag**2).sum(axis=-2) / (n * (n - 1))


def _records(seed: int, n_harmonics: int = K, level: float = 1.0) -> HarmonicAnalysis:
    """A batch of SEEDS synthetic records: per-period spectra of noise around a per-record mean.

    The per-record means differ from record to record and from k to k, so the spread of Ȳ over
    records, Eq. 4 within records and any mix-up of the two axes give different numbers.
    """
    rng = np.random.default_rng(seed)
    k = np.arange(n_harmonics + 1)
    scale = level * 1e-7 * (1.0 + 0.3 * k)
    shape = (SEEDS, N, k.size)
    periods = scale * (rng.standard_normal(shape) + 1j * rng.standard_normal(shape))
    periods += 2e-7 * (1.0 + k) * rng.standard_normal((SEEDS, 1, k.size))
    periods[..., 1] += 1e-3  # a fundamental
    inputs = np.zeros((N, k.size), complex)
    inputs[:, 1] = 1e-3
    return HarmonicAnalysis(1.0, 10_000.0, k, N, 0.95, 1e-9, inputs, periods)


@pytest.fixture(scope="module")
def prediction() -> NoiseFloorPrediction:
    return closed_loop_noise_floor(K, noise_m=NOISE_M, n_periods=N)


@pytest.fixture(scope="module")
def records() -> HarmonicAnalysis:
    return _records(11)


def _expected_row(p: NoiseFloorPrediction, rec: HarmonicAnalysis, k: int) -> dict:
    """One row of the table recomputed from the prediction's fields and the records' periods."""
    V, c = p.period_variance_m2[k], p.adjacent_covariance_m2[k].real
    n, P = p.n_periods, p.samples_per_period
    sigma_n = p.noise_m / math.sqrt(3.0)
    first = p.sensitivity[k] * 2.0 * sigma_n / math.sqrt(P * n)  # k >= 1: single-sided factor 2
    exact = math.sqrt(V / n - 2.0 * c / n**2)
    true_sd = math.sqrt((n * V + 2.0 * (n - 1) * c) / n**2)
    measured = math.sqrt(np.mean(_eq4(rec.output_periods)[:, k]))
    means = rec.output_periods[:, :, k].mean(axis=1)  # Ȳ(k) of each record
    spread = float(np.std(means))  # complex: sqrt(mean |Ȳ − mean Ȳ|²) over the records
    return {
        "k": k, "S": _four_significant(p.sensitivity[k]),
        "sigma_first_order_m": _four_significant(first),
        "sigma_predicted_m": _four_significant(exact),
        "sigma_measured_m": _four_significant(measured),
        "first_order_error_pct": round(100.0 * (first - measured) / measured, 1),
        "predicted_error_pct": round(100.0 * (exact - measured) / measured, 1),
        "rho": round(-c / V, 3),
        "std_mean_predicted_m": _four_significant(true_sd),
        "std_mean_measured_m": _four_significant(spread),
        "inflation": round(exact**2 / true_sd**2, 2),
    }


def test_noise_floor_rows_recomputed(prediction, records):
    rows = noise_floor_rows(prediction, records)
    assert [r["k"] for r in rows] == list(range(2, K + 1))
    for row in rows:
        assert set(row) == BASE_KEYS  # no friction columns without friction records
        expected = _expected_row(prediction, records, row["k"])
        # the rounded columns: compared after rounding; recomputed in another order here, a value
        # could in principle land on the other side of a rounding edge, which these records do not
        assert row == expected


def test_noise_floor_rows_round_as_stated(prediction, records):
    """One decimal for the errors, three for ρ, two for the inflation: floats, not ints."""
    rows = noise_floor_rows(prediction, records)
    for row in rows:
        assert type(row["k"]) is int
        for key, digits in (("first_order_error_pct", 1), ("predicted_error_pct", 1), ("rho", 3),
                            ("inflation", 2)):
            assert isinstance(row[key], float) and row[key] == round(row[key], digits), key
    # the columns carry information beyond their rounding: not all whole numbers
    for key in ("first_order_error_pct", "predicted_error_pct", "rho", "inflation"):
        assert any(r[key] != round(r[key]) for r in rows), key


def test_noise_floor_rows_friction_columns(prediction, records):
    friction = _records(12, level=3.0)
    rows = noise_floor_rows(prediction, records, friction_records=friction)
    plain = noise_floor_rows(prediction, records)
    for row, base in zip(rows, plain, strict=True):
        k = row["k"]
        assert set(row) == BASE_KEYS | FRICTION_KEYS
        assert {key: row[key] for key in BASE_KEYS} == base
        sigma_f = math.sqrt(np.mean(_eq4(friction.output_periods)[:, k]))
        sigma = math.sqrt(np.mean(_eq4(records.output_periods)[:, k]))
        assert row["sigma_friction_m"] == _four_significant(sigma_f)
        assert row["friction_ratio"] == pytest.approx(sigma_f / sigma, abs=0.005 + 1e-12)
        assert row["friction_ratio"] == round(row["friction_ratio"], 2)


def test_noise_floor_rows_cover_k_min_to_the_shorter_analysis(prediction):
    rows = noise_floor_rows(prediction, _records(13, n_harmonics=6), k_min=4)
    assert [r["k"] for r in rows] == [4, 5, 6]


def test_noise_floor_rows_refuse_a_single_record(prediction, records):
    one = HarmonicAnalysis(records.f0_hz, records.fs_hz, records.k, N, 0.95, 1e-9,
                           records.input_periods, records.output_periods[0])
    with pytest.raises(ValueError, match=r"^records must be a batch \(one row per seed\)$"):
        noise_floor_rows(prediction, one)


# --- the predicted false-alarm rate ----------------------------------------------------------

def test_flag_rate_is_the_f_tail_at_rho_times_the_threshold(prediction):
    m = 2 * (N - 1)
    for eta in (0.8, 0.95, 0.99):
        rate = prediction.flag_rate(eta)
        assert rate[0] == 0.0  # DC is never tested, so never flagged
        expected = _f_tail(prediction.variance_inflation[1:] * _f_quantile(eta, m), m)
        # closed form against scipy's incomplete beta: agreement to round-off of both
        np.testing.assert_allclose(rate[1:], expected, rtol=1e-9, atol=1e-300)
    assert np.all(np.diff(prediction.flag_rate(0.95)[1:]) > 0)  # ρ falls with k here: rate rises


def test_flag_rate_default_is_95_percent(prediction):
    np.testing.assert_array_equal(prediction.flag_rate(), prediction.flag_rate(0.95))


def test_flag_rate_of_independent_periods_is_one_minus_eta():
    """No neighbour covariance: ρ = 1, so the rate is 1 − η at every k >= 1, and 0 at DC."""
    k = np.arange(5)
    V = np.full(5, 4e-12)
    p = NoiseFloorPrediction(k, 1e-3, 4, 100, np.ones(5), V, np.zeros(5, complex))
    rate = p.flag_rate(0.9)
    assert rate[0] == 0.0
    np.testing.assert_allclose(rate[1:], 0.1, rtol=1e-12)


# --- the calibration table on pure noise -----------------------------------------------------

def _fraction_by_hand(analysis: HarmonicAnalysis, eta: float) -> float:
    """Eq. 8 counted over the bins k >= 2 of every record.

    The noise (~1e-4 per bin) is far above the floor ε·|Y_1| = 1e-9, so the floor never
    decides and only |Ȳ|²/σ² > F^η counts.
    """
    mean = analysis.output_periods.mean(axis=-2)
    snr = np.abs(mean) ** 2 / _eq4(analysis.output_periods)
    return float(np.mean(snr[:, 2:] > _f_quantile(eta, 2 * (analysis.n_periods - 1))))


def test_calibration_counts_eq8_on_the_same_noise_records():
    etas = (0.8, 0.95, 0.123456)
    rows = calibration(etas, n_trials=15, seed=5)
    records = noise_only_analysis(n_trials=15, seed=5)  # the same records for every η
    assert [r[0] for r in rows] == list(etas)
    for eta, fraction, _ in rows:
        assert fraction == round(_fraction_by_hand(records, eta), 4)
    # 1 − η to four decimals
    assert [r[2] for r in rows] == [0.2, 0.05, 0.8765]
    assert [type(v) for r in rows for v in r] == [float] * 9


def test_calibration_defaults_are_the_books_table():
    """calibration() is what the book shows: 2000 records from seed 2, and calibrated.

    Each fraction is a mean over 2000 × 19 independent bins: within four binomial standard
    deviations of 1 − η (plus the rounding to four decimals).
    """
    rows = calibration()
    assert rows == calibration((0.8, 0.9, 0.95, 0.99), n_trials=2000, seed=2)
    for eta, fraction, expected in rows:
        assert expected == round(1.0 - eta, 4)
        assert abs(fraction - expected) < 4.0 * math.sqrt(eta * (1.0 - eta) / (2000 * 19)) + 5e-5
