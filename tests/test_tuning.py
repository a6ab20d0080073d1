"""Eq. 7 and the FF search: fidelity, the zero band, robust alternatives, weaknesses.

The costs are also checked against numbers worked out in the test from known inputs, not
against the code's own output: on a record with known harmonic amplitudes Eq. 7 is the mean of
the significant relative harmonics, the fixed-set sum their sum, the distortion the root of
their squares; a stage that does not move has an infinite cost; the zero-cost band is the widest
in FF (ties to the lower band), NaN is "not computed yet" and a complex grid is refused.  And the
contracts of the studies: the order of :meth:`SeedStudy.set_counts` (most frequent first, ties
by set); :func:`significance_across_seeds` refusing each option it sets and recording the gain
as a float; :func:`predicted_band_half_width` using the gains it is given (recomputed from the
formula in the test); :func:`feedforward_residual` on a run whose feedforward takes its sign
from the measured position; :func:`hosidf_cost`'s ``max_harmonic`` messages and its float for
one record.
"""


import math

import numpy as np
import pytest

from shaketable_lab import Coulomb, simulate, theory
from shaketable_lab.friction import Coulomb
from shaketable_lab.hosidf import analyze_harmonics, analyze_simulation, check_fundamental
from shaketable_lab.model.control_design import PAPER_GAINS, design_pd
from shaketable_lab.simulation import simulate_batch
from shaketable_lab.tuning import (SeedStudy, cost_across_seeds, cost_weakness_examples,
                                   feedforward_residual, hosidf_cost, optimum_by_method,
                                   predicted_band_half_width, tune_feedforward, zero_cost_band)
from shaketable_lab.tuning.explanations import cost_shape_rows
from shaketable_lab.tuning.search import batch_costs, tune_feedforward
from shaketable_lab.tuning.weaknesses import optimum_by_method, significance_across_seeds
from record_support import A3, A5, F0, FS, PERIODS, U, known_harmonics_record  # noqa: F401


@pytest.mark.parametrize("F_c", [1.0, 2.0, 4.0])
@pytest.mark.parametrize("noise", [0.0, 1e-5, 1e-4])
def test_tuning_recovers_the_coulomb_level(F_c, noise):
    res = tune_feedforward(friction=Coulomb(F_c), noise_m=noise, seed=11)
    assert res.ff_opt == pytest.approx(F_c, rel=0.05)
    off = analyze_simulation(simulate(ff_gain=0.0, friction=Coulomb(F_c), noise_m=noise, seed=11))
    on = analyze_simulation(simulate(ff_gain=res.ff_opt, friction=Coulomb(F_c), noise_m=noise, seed=11))
    for k in (3, 5, 7, 9):  # the odd harmonics a Coulomb friction makes
        assert on.amplitude[k] < 0.1 * off.amplitude[k]


def test_result_holds_the_whole_curve(monkeypatch):
    import shaketable_lab.tuning.search as search

    simulated = []  # every FF handed to the simulator, batch by batch
    real = search.simulate_batch

    def spy(ff_gains, **kw):
        simulated.extend(float(f) for f in ff_gains)
        return real(ff_gains, **kw)

    monkeypatch.setattr(search, "simulate_batch", spy)
    res = tune_feedforward(ff_max=10.0, coarse_points=11, periods=4, noise_m=1e-5, seed=1)
    assert res.ff_grid[0] == 0.0 and np.all(np.diff(res.ff_grid) > 0)
    assert res.cost.shape == res.ff_grid.shape == (len(res.significant),)
    assert res.cost_uncompensated == res.cost[0] > 0
    # n_runs counts the runs made: each FF simulated once, and the grid is what was simulated
    assert len(simulated) == len(set(simulated)) == res.n_runs
    assert sorted(simulated) == res.ff_grid.tolist()
    assert res.n_runs > 11  # the refinements ran
    d = res.as_dict()
    assert {"ff_opt", "cost_opt", "cost_uncompensated", "ff_grid", "cost", "band"} <= set(d)


def test_zero_band_midpoint_is_the_deterministic_choice():
    kw = dict(friction=Coulomb(2.0), noise_m=1e-4, seed=5, periods=3, eta=0.999, ff_max=6.0,
              coarse_points=13)
    res = tune_feedforward(**kw)
    assert res.band is not None and res.band[0] < res.band[1]
    assert res.ff_opt == pytest.approx(0.5 * (res.band[0] + res.band[1]))
    inside = (res.ff_grid >= res.band[0]) & (res.ff_grid <= res.band[1])
    assert np.all(res.cost[inside] == 0.0)
    again = tune_feedforward(**kw)
    assert again.ff_opt == res.ff_opt and np.array_equal(again.cost, res.cost)


def test_zero_cost_band_picks_the_widest():
    assert zero_cost_band([0, 1, 2, 3, 4, 5, 6], [1, 0, 1, 0, 0, 0, 1]) == (3.0, 5.0)
    assert zero_cost_band([0, 1, 2], [1, 2, 3]) is None


def test_robust_costs_find_the_same_optimum():
    res = optimum_by_method(noise_m=1e-5, seed=3, ff_max=8.0, coarse_points=17)
    assert set(res) == {"paper", "sum", "distortion"}
    for method in ("sum", "distortion"):
        assert res[method].method == method
        assert res[method].ff_opt == pytest.approx(res["paper"].ff_opt, rel=0.02)
        assert res[method].band is None  # a fixed harmonic set never reads zero


def test_division_by_nk_rewards_more_small_harmonics():
    ex = cost_weakness_examples()["division_by_NK"]
    one, more = ex["paper"]
    assert more < 0.6 * one  # Eq. 7 halves although distortion grew
    assert ex["sum"][1] > ex["sum"][0]  # the fixed-set sum grows, as it should
    assert ex["distortion"][1] > ex["distortion"][0]


def test_cost_level_depends_on_k():
    ex = cost_weakness_examples()["depends_on_K"]
    assert ex["K=5"] == pytest.approx(1e-3, rel=1e-9)
    assert ex["K=10"] == pytest.approx(0.5 * (1e-3 + 1e-4), rel=1e-9)


def test_at_six_periods_eq7_still_reads_noise_level_at_the_optimum():
    """At FF = F_c with ±0.1 mm the cost stays at noise level, far below J(0) ~ 1e-3."""
    costs = cost_across_seeds(2.0, seeds=range(12), noise_m=1e-4, periods=6)
    assert costs.max() < 1e-4


def test_bad_tuning_input():
    with pytest.raises(ValueError, match="ff_max"):
        tune_feedforward(ff_min=5.0, ff_max=1.0)
    with pytest.raises(ValueError, match="method"):
        tune_feedforward(method="best")
    with pytest.raises(ValueError, match="coarse_points"):
        tune_feedforward(coarse_points=2)
    with pytest.raises(ValueError, match="noise_m"):
        tune_feedforward(noise_m=-1.0)


def test_at_the_optimum_with_more_noise_the_residual_is_systematic():
    """±0.1 mm at FF = F_c: the same odd harmonics are significant for every seed — not false alarms."""
    from shaketable_lab.tuning import significance_across_seeds

    study = significance_across_seeds(2.0, seeds=range(8), noise_m=1e-4)
    assert study.most_common_set() == ((3, 5, 7, 9), 8)
    assert np.all(study.amplitude_m[:, 3] > study.threshold_m[:, 3])
    assert len(study.rows()) == 8 and study.rows()[0]["significant"] == "3, 5, 7, 9"


def test_false_alarms_flicker_on_the_linear_plant():
    """Where only noise is left, J jumps between 0 and noise level from seed to seed."""
    from shaketable_lab import NoFriction

    costs = cost_across_seeds(0.0, seeds=range(16), friction=NoFriction(), noise_m=1e-4)
    assert np.any(costs == 0.0) and np.any(costs > 0.0)
    assert costs.max() < 1e-4  # noise level, far below J(0) ~ 1e-3 with friction


def test_feedforward_residual_explains_the_harmonics():
    from shaketable_lab.model.control_design import PAPER_GAINS
    from shaketable_lab.tuning import feedforward_residual

    noisy = feedforward_residual(simulate(ff_gain=2.0, noise_m=1e-4, seed=2019))
    odd = [3, 5, 7, 9]
    np.testing.assert_allclose(noisy.predicted_m[odd], noisy.measured_m[odd], rtol=0.2)
    assert noisy.current_rms_a == pytest.approx(noisy.d_term_noise_rms_a, rel=0.05)
    assert noisy.velocity_jitter_m_s == pytest.approx(PAPER_GAINS.K_D * 1e-4 / PAPER_GAINS.K_f)
    assert noisy.window_s == pytest.approx(noisy.velocity_jitter_m_s / (0.1 * (2 * np.pi) ** 2))
    # the averaged mismatch lives inside the window around each reversal
    P = noisy.period_mean_a.size
    t = np.arange(P) / 10_000.0
    far = (np.abs(t - 0.25) > 1.5 * noisy.window_s) & (np.abs(t - 0.75) > 1.5 * noisy.window_s)
    assert np.max(np.abs(noisy.period_mean_a[far])) < 1e-9
    # without noise and without feedforward the mismatch is the friction itself, exactly
    clean = feedforward_residual(simulate(ff_gain=0.0, periods=4))
    np.testing.assert_allclose(clean.predicted_m[odd], clean.measured_m[odd], rtol=0.01)
    assert [r["k"] for r in noisy.rows()] == list(range(2, 11))


def test_derivative_filter_removes_the_residual():
    from shaketable_lab.tuning import feedforward_residual

    res = feedforward_residual(simulate(ff_gain=2.0, noise_m=1e-4, seed=2019, derivative_cutoff_hz=500.0))
    assert not np.any(res.measured_m[2:] > res.threshold_m[2:])


def test_predicted_band_half_width_matches_a_fine_grid():
    from shaketable_lab import simulate_batch
    from shaketable_lab.tuning import hosidf_cost, predicted_band_half_width

    at_opt = analyze_simulation(simulate(ff_gain=2.0, noise_m=1e-5, seed=2019))
    pred = predicted_band_half_width(at_opt)
    assert pred.binding_harmonic == 3
    assert np.isnan(pred.per_harmonic_a[[0, 1, 2, 4]]).all()
    ff = 2.0 + pred.half_width_a * np.linspace(-2, 2, 81)
    J = hosidf_cost(analyze_simulation(simulate_batch(ff, noise_m=1e-5, seed=2019, store=("y",))))
    band = zero_cost_band(ff, J)
    assert 0.5 * (band[1] - band[0]) == pytest.approx(pred.half_width_a, rel=0.15)
    with pytest.raises(ValueError, match="single record"):
        predicted_band_half_width(analyze_simulation(simulate_batch([1.0, 2.0], periods=3)))


def test_cost_shape_rows_follow_the_harmonic_formula():
    from shaketable_lab.tuning import cost_shape_rows

    rows = cost_shape_rows([0.0, 1.0, 2.0, 3.0], noise_m=1e-5, seed=2019)
    assert [r["FF_A"] for r in rows] == [0.0, 1.0, 2.0, 3.0]
    for r in (rows[0], rows[1], rows[3]):
        assert abs(r["difference_pct"]) < 1.0 and r["significant"] == "3, 5, 7, 9"
    assert rows[2]["difference_pct"] is None  # the formula predicts nothing at FF = F_c
    # the V: J_sum(0) = 2 J_sum(1) (slope constant), symmetric about F_c
    assert rows[0]["J_sum"] == pytest.approx(2 * rows[1]["J_sum"], rel=0.01)
    assert rows[1]["J_sum"] == pytest.approx(rows[3]["J_sum"], rel=0.01)


# --- contracts: defaults, messages and forwarded keywords ---
# Survivors of the 2026-12-20 fresh mutation sample (seed 2): defaults, messages and forwarded keywords of control_design, hosidf and tuning


def test_cost_shape_rows_refuses_ff_gains_and_store_with_its_message():
    # (ff_gains is cost_shape_rows' own first parameter, so only store can reach **simulation)
    with pytest.raises(ValueError, match=r"^cost_shape_rows sets ff_gains and store itself$"):
        cost_shape_rows([0.0], store=("y",))


def test_cost_shape_rows_formula_uses_the_friction_passed():
    friction = Coulomb(1.0)
    ff = [0.0, 0.5]
    rows = cost_shape_rows(ff, friction=friction, periods=3)
    batch = simulate_batch(ff, friction=friction, store=("y",), periods=3)
    a = analyze_simulation(batch, harmonics=10, eta=0.95, require_fundamental=False)
    for j, f in enumerate(ff):
        pred = theory.predicted_harmonics(coulomb_a=1.0, ff_gain=f, f0_hz=batch.settings.f0_hz,
                                          harmonics=10, gains=batch.settings.gains)
        formula = float(np.nansum(pred[2:]) / a.amplitude[j, 1])
        assert rows[j]["J_sum_formula"] == pytest.approx(formula, rel=1e-3)
        pred2 = theory.predicted_harmonics(coulomb_a=2.0, ff_gain=f, f0_hz=batch.settings.f0_hz,
                                           harmonics=10, gains=batch.settings.gains)
        other = float(np.nansum(pred2[2:]) / a.amplitude[j, 1])
        assert abs(rows[j]["J_sum_formula"] - other) > 0.1 * abs(other)


def test_tune_feedforward_forwards_skip_periods():
    kw = dict(ff_max=4.0, coarse_points=3, refine_levels=0, periods=4, noise_m=1e-4, seed=1)
    res = tune_feedforward(skip_periods=2, **kw)
    cost, sig, _ = batch_costs(res.ff_grid, skip_periods=2, periods=4, noise_m=1e-4, seed=1)
    cost1, _, _ = batch_costs(res.ff_grid, skip_periods=1, periods=4, noise_m=1e-4, seed=1)
    assert not np.allclose(cost, cost1, rtol=1e-9)  # skipping 2 periods changes J
    np.testing.assert_allclose(res.cost, cost, rtol=1e-12)
    assert res.significant == sig


def test_optimum_by_method_forwards_the_tuning_options():
    kw = dict(ff_max=4.0, coarse_points=3, refine_levels=0, periods=3)
    res = optimum_by_method(("sum",), **kw)
    ref = tune_feedforward(method="sum", **kw)
    assert sorted(res) == ["sum"]
    np.testing.assert_array_equal(res["sum"].ff_grid, ref.ff_grid)
    np.testing.assert_array_equal(res["sum"].cost, ref.cost)
    assert res["sum"].ff_opt == ref.ff_opt
    assert res["sum"].ff_grid.max() <= 4.0


def test_significance_across_seeds_uses_each_seed():
    kw = dict(noise_m=1e-4, periods=3)
    s = significance_across_seeds(0.0, seeds=(5, 6), **kw)
    for i, seed in enumerate((5, 6)):
        batch = simulate_batch([0.0], seed=seed, store=("y",), **kw)
        a = analyze_simulation(batch, harmonics=10, eta=0.95)
        np.testing.assert_allclose(s.amplitude_m[i], a.amplitude[0], rtol=1e-12, atol=0)
        np.testing.assert_allclose(s.threshold_m[i], np.sqrt(a.threshold * a.variance[0]),
                                   rtol=1e-12, atol=0)
    assert not np.allclose(s.amplitude_m[0], s.amplitude_m[1], rtol=1e-9, atol=0)


# ---------------------------------------------------------------------------------------------
# costs on a record with known harmonic amplitudes, worked out here




@pytest.fixture(scope="module")
def analysis():
    u, y = known_harmonics_record()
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


# ---------------------------------------------------------------------------------------------
# hosidf_cost


@pytest.fixture(scope="module")
def one_record():
    """|Y_3|/|Y_1| = 1 %, K = 10."""
    t = np.arange(5000) / 1000.0
    r = 0.1 * np.sin(2 * np.pi * t)
    return analyze_harmonics(r, r + 1e-3 * np.sin(6 * np.pi * t), fs_hz=1000.0, f0_hz=1.0)


@pytest.mark.parametrize("max_harmonic, message", [
    (1, "max_harmonic must be a whole number >= 2, got 1"),
    (11, "max_harmonic must be <= the analysed K = 10, got 11"),
])
def test_hosidf_cost_names_max_harmonic(one_record, max_harmonic, message):
    with pytest.raises(ValueError) as info:
        hosidf_cost(one_record, max_harmonic=max_harmonic)
    assert str(info.value) == message


def test_hosidf_cost_of_one_record_is_a_float(one_record):
    for method in ("paper", "sum", "distortion"):
        cost = hosidf_cost(one_record, method=method)
        assert type(cost) is float and cost == pytest.approx(0.01, rel=1e-9)


# ---------------------------------------------------------------------------------------------
# a stage that does not move has an infinite cost


def test_api_tune_refuses_a_stuck_table_and_hosidf_cost_is_inf():
    with pytest.raises(ValueError, match="does not move"):
        tune_feedforward(friction=Coulomb(1e6), periods=3, coarse_points=3, refine_levels=0)
    run = simulate(friction=Coulomb(1e6), periods=3)
    with pytest.raises(ValueError, match="y has no fundamental at f0 = 1 Hz"):
        analyze_simulation(run)  # the API refuses by default, as the command line does
    stuck = analyze_simulation(run, require_fundamental=False)
    assert not stuck.fundamental_detected
    assert hosidf_cost(stuck) == np.inf and hosidf_cost(stuck, method="sum") == np.inf
    with pytest.raises(ValueError, match="has no fundamental"):
        check_fundamental(stuck)
    moving = analyze_simulation(simulate(periods=3))
    assert moving.fundamental_detected and np.isfinite(hosidf_cost(moving))
    check_fundamental(moving, reference_ratio=1e-3)


def test_batch_rows_without_motion_have_infinite_cost():
    b = simulate_batch([0.0, 2.0], friction=[Coulomb(1e6), Coulomb(2.0)], periods=3,
                       store=("y",))
    with pytest.raises(ValueError, match=r"y\[0\] \(1 of 2 records\) has no fundamental"):
        analyze_simulation(b)
    j = hosidf_cost(analyze_simulation(b, require_fundamental=False))
    assert j[0] == np.inf and np.isfinite(j[1])


# ---------------------------------------------------------------------------------------------
# zero_cost_band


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


def test_zero_cost_band_refuses_a_complex_grid():
    assert zero_cost_band([0, 1, 2], [0.5, 0.0, 0.0]) == (1.0, 2.0)
    with pytest.raises(TypeError, match="^ff_grid must be an array of real numbers"):
        zero_cost_band([0.0, 1.0 + 0.5j, 2.0], [0.5, 0.0, 0.0])
    with pytest.raises(TypeError, match="^cost must be an array of real numbers"):
        zero_cost_band([0.0, 1.0, 2.0], ["0", "0", "1"])


def test_zero_cost_band_takes_nan_as_not_yet_computed():
    """The lab's curve holds NaN where a point is not computed yet: not zero, not refused."""
    assert zero_cost_band([0.0, 1.0, 2.0, 3.0], [math.nan, 0.0, 0.0, math.nan]) == (1.0, 2.0)


# ---------------------------------------------------------------------------------------------
# SeedStudy and significance_across_seeds


def _study(significant):
    n = len(significant)
    return SeedStudy(1.0, tuple(range(n)), np.zeros(n), tuple(significant),
                     np.zeros((n, 11)), np.ones((n, 11)))


def test_set_counts_puts_the_most_frequent_set_first():
    """The set seen first is not the most frequent one: the order is by count, not by arrival."""
    study = _study([(3,), (3, 5), (3, 5), (), (3, 5), ()])
    counts = study.set_counts()
    assert list(counts.items()) == [((3, 5), 3), ((), 2), ((3,), 1)]
    assert study.most_common_set() == ((3, 5), 3)


def test_set_counts_breaks_ties_by_the_set():
    study = _study([(5, 7), (3,), (3, 9), (3,), (5, 7)])
    assert list(study.set_counts().items()) == [((3,), 2), ((5, 7), 2), ((3, 9), 1)]


@pytest.mark.parametrize("option", [{"ff_gains": [1.0]}, {"store": ("y",)}, {"seed": 3}])
def test_significance_across_seeds_refuses_each_option_it_sets(option):
    """Each of ff_gains, store and seed alone is refused with the function's own message."""
    with pytest.raises(ValueError) as info:
        significance_across_seeds(2.0, seeds=[0], **option)
    assert str(info.value) == "significance_across_seeds sets ff_gains, store and seed itself"


def test_significance_across_seeds_records_the_gain_and_seeds():
    study = significance_across_seeds(2, seeds=np.array([4]), noise_m=1e-5, periods=3)
    assert type(study.ff_gain) is float and study.ff_gain == 2.0
    assert study.seeds == (4,) and type(study.seeds[0]) is int
    assert study.cost.shape == (1,) and study.amplitude_m.shape == (1, 11)


# ---------------------------------------------------------------------------------------------
# predicted_band_half_width and feedforward_residual


def test_predicted_band_half_width_uses_the_given_gains():
    """h_k = sqrt(F^eta var_k) pi k / (4 |P_s(j k w0)|), P_s = 1/(K_f s^2 + K_D s + K_P) of *these* gains."""
    gains = design_pd(zeta=1.0, f_n_hz=25.0)
    a = analyze_simulation(simulate(ff_gain=2.0, noise_m=1e-5, seed=2019, periods=3, gains=gains))
    pred = predicted_band_half_width(a, gains=gains)
    k = np.arange(11)
    s = 2j * np.pi * k * a.f0_hz
    Ps = np.abs(1.0 / (gains.K_f * s**2 + gains.K_D * s + gains.K_P))
    h = np.sqrt(a.threshold * a.variance) * np.pi * k / (4.0 * Ps)
    odd = [3, 5, 7, 9]
    np.testing.assert_allclose(pred.per_harmonic_a[odd], h[odd], rtol=1e-12)
    assert np.isnan(pred.per_harmonic_a[[0, 1, 2, 4, 6, 8, 10]]).all()
    j = odd[int(np.argmin(h[odd]))]
    assert pred.binding_harmonic == j and pred.half_width_a == pytest.approx(h[j], rel=1e-12)
    # the paper's gains would give another band: the gains argument matters here
    other = predicted_band_half_width(a, gains=PAPER_GAINS)
    assert not np.allclose(other.per_harmonic_a[odd], h[odd], rtol=0.05)


def test_feedforward_residual_with_the_measured_sign():
    """With ``ff_sign="measured"`` the mismatch uses the sign of the measured velocity.

    At FF = F_c the recovered mismatch then explains the measured odd harmonics to 1 %
    (taking the reference's sign instead would be off by 2–14 %).
    """
    run = simulate(ff_gain=2.0, periods=3, ff_sign="measured", noise_m=1e-5, seed=4)
    res = feedforward_residual(run)
    odd = [3, 5, 7]
    np.testing.assert_allclose(res.predicted_m[odd], res.measured_m[odd], rtol=0.01)
    assert res.mismatch_a.shape == run.t.shape and res.mismatch_a[0] == 0.0
