"""Survivors of the 2026-12-20 fresh mutation sample (seed 2): defaults, messages and forwarded keywords of control_design, hosidf and tuning"""

import inspect

import control
import numpy as np
import pytest

from shaketable_lab import theory
from shaketable_lab.control_design import peak_magnitude
from shaketable_lab.friction import Coulomb
from shaketable_lab.hosidf import analyze_harmonics, analyze_simulation
from shaketable_lab.hosidf.closed_loop import closed_loop_noise_floor
from shaketable_lab.hosidf.noise_calibration import noise_only_analysis
from shaketable_lab.simulate import simulate_batch
from shaketable_lab.tuning.explanations import cost_shape_rows
from shaketable_lab.tuning.search import batch_costs, tune_feedforward
from shaketable_lab.tuning.weaknesses import optimum_by_method, significance_across_seeds


def test_peak_magnitude_default_band_starts_at_0_01_hz():
    # documented lower end of the band: 0.01 Hz. A first-order low-pass is largest at the
    # lowest frequency, so its peak is found at f_min_hz itself.
    assert inspect.signature(peak_magnitude).parameters["f_min_hz"].default == 0.01
    p = peak_magnitude(control.tf([1.0], [1.0, 1.0]))
    assert p.f_hz == pytest.approx(0.01, rel=1e-6)
    w = 2 * np.pi * 0.01
    assert p.magnitude == pytest.approx(1.0 / np.sqrt(1.0 + w * w), rel=1e-9)


def test_closed_loop_noise_floor_rejects_nonpositive_fs_hz_by_name():
    with pytest.raises(ValueError, match=r"^fs_hz must be > 0, got -1") as info:
        closed_loop_noise_floor(fs_hz=-1.0)
    assert info.value.parameters == ("fs_hz",)


def test_noise_only_analysis_adds_the_noise_to_the_fundamental():
    n_trials, n_periods, P, K, a, seed = 3, 3, 16, 4, 0.05, 7
    got = noise_only_analysis(n_trials=n_trials, n_periods=n_periods, samples_per_period=P,
                              harmonics=K, noise_m=a, seed=seed)
    rng = np.random.default_rng(seed)
    t = np.arange(P * (n_periods + 1)) / P
    u = np.cos(2 * np.pi * t)
    y = u + rng.uniform(-a, a, (n_trials, t.size))
    ref = analyze_harmonics(u, y, fs_hz=float(P), f0_hz=1.0, harmonics=K)
    np.testing.assert_allclose(got.output_periods, ref.output_periods, rtol=0, atol=1e-15)
    # the noise enters with a + sign: y - u is the noise drawn, not its negative
    np.testing.assert_allclose(got.Y - ref.Y, 0.0, atol=1e-15)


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
