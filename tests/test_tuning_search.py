"""The FF search's steps alone: coarse grid, refinement interval and points, FF*, the batch costs."""

import numpy as np
import pytest

import shaketable_lab.tuning.search as search
from shaketable_lab import Coulomb, simulate
from shaketable_lab.hosidf import MIN_MOTION_RATIO, analyze_simulation
from shaketable_lab.tuning import hosidf_cost, tune_feedforward
from shaketable_lab.tuning.search import (batch_costs, choose_optimum, coarse_grid,
                                          refinement_interval, refinement_points)


def test_coarse_grid_is_uniform_and_starts_at_zero():
    np.testing.assert_array_equal(coarse_grid(0.0, 30.0, 31), np.arange(31.0))
    g = coarse_grid(2.0, 4.0, 5)  # FF = 0 is added below the interval, once
    np.testing.assert_allclose(g, [0.0, 2.0, 2.5, 3.0, 3.5, 4.0], rtol=0, atol=1e-15)
    assert g.size == np.unique(g).size


GRID = np.arange(7.0)  # 0, 1, …, 6 A


@pytest.mark.parametrize("cost, expected", [
    ([5, 4, 3, 2, 3, 4, 5], (2.0, 4.0, None)),        # interior best: both neighbours
    ([1, 2, 3, 4, 5, 6, 7], (0.0, 1.0, None)),        # best at the left end: itself and the right one
    ([7, 6, 5, 4, 3, 2, 1], (5.0, 6.0, None)),        # best at the right end
    ([5, 1, 3, 1, 3, 4, 5], (0.0, 2.0, None)),        # a tie: the smaller FF
    ([5, 4, 0, 0, 0, 4, 5], (1.0, 5.0, (2.0, 4.0))),  # a band: the neighbours of its edges
    ([0, 0, 3, 2, 3, 4, 5], (0.0, 2.0, (0.0, 1.0))),  # a band at the left end
    ([5, 0, 3, 0, 0, 0, 4], (2.0, 6.0, (3.0, 5.0))),  # the widest band, not the first
])
def test_refinement_interval(cost, expected):
    assert refinement_interval(GRID, np.array(cost, dtype=float)) == expected


def test_refinement_interval_on_an_uneven_grid_keeps_the_left_neighbour():
    grid = [0.0, 1.0, 1.5, 1.75, 2.0, 3.0]
    assert refinement_interval(grid, [9, 5, 2, 1, 3, 8]) == (1.5, 2.0, None)


def test_refinement_without_a_band_spans_the_neighbours_uniformly():
    pts = refinement_points(GRID, [5, 4, 3, 2, 3, 4, 5], 21)
    np.testing.assert_allclose(pts, np.linspace(2.0, 4.0, 21))


def test_refinement_with_a_band_samples_both_edges_and_not_its_inside():
    cost = [5, 4, 0, 0, 0, 4, 5]  # band 2…4 A
    pts = refinement_points(GRID, cost, 9)
    left, right = pts[:5], pts[5:]  # 9 // 2 + 1 points per edge
    np.testing.assert_allclose(left, np.linspace(1.0, 2.0, 5))
    np.testing.assert_allclose(right, np.linspace(4.0, 5.0, 5))
    assert not np.any((pts > 2.0) & (pts < 4.0))  # J is known to be 0 inside


def test_choose_optimum_takes_the_band_midpoint_or_the_smallest_argmin():
    assert choose_optimum(GRID, [5, 4, 0, 0, 0, 4, 5]) == (3.0, (2.0, 4.0))
    assert choose_optimum(GRID, [5, 0, 3, 0, 0, 0, 4]) == (4.0, (3.0, 5.0))  # the widest band
    assert choose_optimum(GRID, [5, 0, 3, 4, 4, 4, 4]) == (1.0, (1.0, 1.0))  # one zero point
    assert choose_optimum(GRID, [5, 2, 3, 2, 4, 4, 4]) == (1.0, None)  # a tie: the smaller FF
    inf = np.inf  # stuck points never win
    assert choose_optimum(GRID, [inf, inf, 0.3, 0.1, 0.2, inf, inf]) == (3.0, None)


def test_batch_costs_equal_single_runs_and_mark_a_stuck_stage():
    kw = dict(periods=4, noise_m=1e-5, seed=7)
    ff = [0.0, 1.0, 2.0]
    cost, sig, settings = batch_costs(ff, method="sum", **kw)
    for j, f in enumerate(ff):  # an independent route: one simulate() and analysis per FF
        a = analyze_simulation(simulate(ff_gain=f, **kw))
        assert cost[j] == pytest.approx(hosidf_cost(a, method="sum"), rel=1e-9)
        assert sig[j] == tuple(int(k) for k in np.nonzero(a.significant[2:])[0] + 2)
    assert sig[0] == (3, 5, 7, 9) and settings.noise_m == 1e-5 and settings.seed == 7
    stuck, _, _ = batch_costs([0.0], friction=Coulomb(1e6), periods=3, noise_m=1e-3, seed=1)
    assert stuck[0] == np.inf


def test_batch_costs_refuse_a_fundamental_that_is_noise_on_a_stuck_stage():
    # seed 35: the noise on a stage that never moves passes Eq. 8 at k = 1 by chance (a false
    # alarm), so hosidf_cost reads a finite J; the stage follows less than MIN_MOTION_RATIO
    # of the reference, and the search must not take it for a moving table
    kw = dict(friction=Coulomb(1e6), periods=4, noise_m=1e-3, seed=35)
    a = analyze_simulation(simulate(**kw))
    assert a.fundamental_detected and np.isfinite(hosidf_cost(a))
    assert a.amplitude[1] < MIN_MOTION_RATIO * abs(a.U[1])
    assert batch_costs([0.0], **kw)[0][0] == np.inf


@pytest.mark.parametrize("model, grid_kw, has_band", [
    (dict(friction=Coulomb(1.7), periods=3, noise_m=1e-5, seed=4),
     dict(ff_max=6.0, coarse_points=7, refine_levels=2, refine_points=7), False),
    (dict(friction=Coulomb(1.3), periods=3, noise_m=1e-4, seed=1),  # a band off the grid's centre
     dict(ff_max=6.0, coarse_points=13, refine_levels=2, refine_points=21, eta=0.999), True),
])
def test_search_is_the_composition_of_its_steps(model, grid_kw, has_band):
    """tune_feedforward evaluates the coarse grid, each refinement of the table so far, then FF*."""
    res = tune_feedforward(**grid_kw, **model)
    eta = grid_kw.get("eta", 0.95)
    table = {}

    def add(ffs):
        new = sorted(set(map(float, ffs)) - table.keys())
        if new:
            table.update(zip(new, batch_costs(new, eta=eta, **model)[0]))

    def grid_and_cost():
        g = np.array(sorted(table))
        return g, np.array([table[f] for f in g])

    add(coarse_grid(0.0, grid_kw["ff_max"], grid_kw["coarse_points"]))
    for _ in range(grid_kw["refine_levels"]):
        add(refinement_points(*grid_and_cost(), grid_kw["refine_points"]))
    ff_opt, band = choose_optimum(*grid_and_cost())
    assert (band is not None) == has_band
    assert (ff_opt not in table) == has_band  # a band's midpoint is a new point
    add([ff_opt])
    grid, cost = grid_and_cost()
    np.testing.assert_array_equal(res.ff_grid, grid)
    np.testing.assert_array_equal(res.cost, cost)
    assert (res.ff_opt, res.band) == (ff_opt, band)
    assert res.cost_opt == table[ff_opt] and res.cost_uncompensated == table[0.0]
    assert abs(res.ff_opt - model["friction"].coulomb_a) < 0.05


def test_progress_reports_distinct_runs_and_completes():
    calls = []
    res = tune_feedforward(ff_max=6.0, coarse_points=7, refine_levels=2, refine_points=7, periods=3,
                           progress=lambda done, planned: calls.append((done, planned)))
    done = [d for d, _ in calls]
    assert done == sorted(done) and calls[-1] == (res.n_runs, res.n_runs)
    assert all(p == 7 + 2 * 7 + 1 for _, p in calls[:-1])  # coarse + refinements + FF*


def test_a_stage_that_never_moves_is_refused_before_refining(monkeypatch):
    sizes = []
    real = search.simulate_batch

    def spy(ff_gains, **kw):
        sizes.append(len(ff_gains))
        return real(ff_gains, **kw)

    monkeypatch.setattr(search, "simulate_batch", spy)
    with pytest.raises(ValueError, match="does not move at any FF"):
        tune_feedforward(friction=Coulomb(1e6), ff_max=6.0, coarse_points=5, periods=3)
    assert sizes == [5]  # the coarse batch only


def test_tuning_refuses_when_the_noise_hides_every_harmonic():
    """tune --noise 1 gave FF* = 15 A, the middle of a range over which J = 0 everywhere."""
    from shaketable_lab.cli import main

    with pytest.raises(ValueError, match=r"any FF from 0 to 15 A \(J = 0 there\), so FF\* cannot be chosen: the noise hides"):
        tune_feedforward(noise_m=1.0, seed=1, periods=4, coarse_points=5, refine_levels=0)
    import io

    err = io.StringIO()
    assert main(["tune", "--noise", "1", "--periods", "4"], out=io.StringIO(), err=err) == 2
    assert "(lower --noise, or analyse more --periods)" in err.getvalue()
