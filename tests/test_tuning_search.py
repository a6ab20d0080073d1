"""The FF search's steps alone: coarse grid, refinement interval and points, FF*, the batch costs.

Also: :func:`choose_optimum` refusing complex values, digit strings, None and NaN (inf is a run
without motion); the search keeping the left neighbour of the best coarse point and leaving out
the gains where the stage sticks; :func:`tune_feedforward`'s exact messages, before any run
(``ff_min``, ``ff_max``, ``refine_points``, the options it sets itself, ``periods`` too short for
``skip_periods``, ``progress``, the memory estimate of the coarse batch, a stage that never
moves), its default ``refine_levels`` (seen in the planned run count given to ``progress``),
``floor_ratio`` reaching the costs, and ``periods`` playing no part with a sampled reference.
"""

import math
import sys

import numpy as np
import pytest

import shaketable_lab.tuning.search as search
from shaketable_lab import Coulomb, SampledReference, simulate
from shaketable_lab.hosidf import MIN_MOTION_RATIO, analyze_simulation
from shaketable_lab.simulation import MAX_CURRENT_A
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


# ---------------------------------------------------------------------------------------------
# choose_optimum


def test_choose_optimum_refuses_complex_values():
    """FF and J are real: a complex grid, or complex costs without a zero-cost band, are a
    TypeError naming the argument, not ordered as complex numbers (the rule of
    ``shaketable_lab._validate``)."""
    grid = [0.0, 1.0, 2.0, 3.0]
    assert choose_optimum(grid, [0.5, 0.1, 0.2, 0.4]) == (1.0, None)
    with pytest.raises(TypeError, match="^ff_grid must be an array of real numbers"):
        choose_optimum([0.0, 1.0 + 0.5j, 2.0, 3.0], [0.5, 0.1, 0.2, 0.4])
    with pytest.raises(TypeError, match="^cost must be an array of real numbers"):
        choose_optimum(grid, [0.5 + 0j, 0.1 + 0j, 0.2 + 0j, 0.4 + 0j])
    with pytest.raises(TypeError, match="^cost must be an array of real numbers"):
        choose_optimum(grid, [0.5 + 0j, 0.0 + 0j, 0.0 + 0j, 0.4 + 0j])  # with a band, too


@pytest.mark.parametrize("cost, error, message", [
    (["9", "10", "11", "12"], TypeError, "cost must be an array of real numbers, got an array of dtype <U2"),
    ([None, 1.0, 2.0, 3.0], TypeError, "cost must be an array of real numbers, got an array of dtype object"),
    ([0.5, float("nan"), 0.2, 0.4], ValueError, "cost must not contain NaN (inf marks a run without motion)"),
    ([0.5, 0.1, 0.2], ValueError, "ff_grid and cost must be 1-D and of one length, got shapes (4,) and (3,)"),
], ids=["digit strings", "None", "NaN", "shorter"])
def test_choose_optimum_reads_no_strings_none_or_nan_as_costs(cost, error, message):
    """Digit strings were once read as numbers and None as NaN, which argmin then picked."""
    with pytest.raises(error) as info:
        choose_optimum([0.0, 1.0, 2.0, 3.0], cost)
    assert str(info.value) == message


def test_choose_optimum_takes_an_infinite_cost_as_a_run_without_motion():
    assert choose_optimum([0.0, 1.0, 2.0], [math.inf, 0.2, 0.1]) == (2.0, None)


# ---------------------------------------------------------------------------------------------
# the search


def test_search_keeps_the_left_neighbour_of_the_best_coarse_point():
    # F_c = 1.7 A on a 1 A coarse grid: the best coarse point is 2 A, the optimum lies left of it
    res = tune_feedforward(friction=Coulomb(1.7), ff_max=6.0, coarse_points=7, refine_levels=2,
                           refine_points=11, periods=3)
    assert abs(res.ff_opt - 1.7) <= 0.02  # the last grid's spacing is 0.04 A
    assert np.any((res.ff_grid > 1.0) & (res.ff_grid < 2.0))


def test_tune_leaves_out_the_gains_where_the_stage_sticks():
    # PD alone gives at most about 470 A against 600 A of friction: stuck at FF = 0 and 200 A
    # only the gains that move the stage count, and FF* = F_c as for any Coulomb level
    res = tune_feedforward(friction=Coulomb(600.0), ff_max=1200.0, periods=3, coarse_points=7,
                           refine_levels=0)
    stuck = res.ff_grid[~np.isfinite(res.cost)]
    assert 0.0 in stuck and not np.isfinite(res.cost_uncompensated)
    assert res.ff_opt == pytest.approx(600.0) and np.isfinite(res.cost_opt)
    d = res.as_dict()
    assert d["cost_uncompensated"] == np.inf  # JSON prints it as null (the CLI's _jsonable)


# ---------------------------------------------------------------------------------------------
# tune_feedforward's option checks, before any run


@pytest.mark.parametrize("options, message", [
    ({"ff_min": -1.0}, "ff_min must be >= 0, got -1"),
    ({"ff_max": 2 * MAX_CURRENT_A},
     "ff_max must be at most 1e+09 A (the model's current range), got 2000000000 A"),
    ({"refine_points": 2}, "refine_points must be a whole number >= 3, got 2"),
    ({"ff_gains": [1.0]}, "tune_feedforward chooses ff_gains and store itself"),
    ({"store": ("y",)}, "tune_feedforward chooses ff_gains and store itself"),
    # the simulator's default of 10 periods, against 9 skipped + 2 analysed
    ({"skip_periods": 9}, "periods = 10 is too short to tune: the analysis drops 9 transient "
                          "period(s) and needs 2 more; use periods >= 11"),
])
def test_tune_feedforward_names_the_bad_bound(options, message):
    """Refused before any run, with the parameter's name and (for ff_max) why it is limited."""
    assert MAX_CURRENT_A == 1e9
    with pytest.raises(ValueError) as info:
        tune_feedforward(**options)
    assert str(info.value) == message


def test_tune_feedforward_refuses_a_coarse_batch_beyond_the_memory_budget(monkeypatch):
    """31 + 1 rows of 10 periods of fs/f0 = 5000 samples: 8 B · 50000 · (9 + 32) · 2 = 31.3 MiB."""
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_MEMORY", "1M")
    with pytest.raises(ValueError) as info:
        tune_feedforward(f0_hz=2.0)
    assert 8 * 50_000 * (9 + 32) * 2 / 2**20 == pytest.approx(31.28, abs=0.01)
    assert str(info.value) == (
        "tuning on coarse_points = 31 + 1 runs at once, each 10 periods of 5000 samples would "
        "need about 31.3 MiB of memory, beyond the budget of 1 MiB (SHAKETABLE_LAB_MAX_MEMORY)")


def test_tune_feedforward_says_why_a_stuck_stage_has_no_optimum():
    with pytest.raises(ValueError) as info:
        tune_feedforward(friction=Coulomb(1e6), periods=3, coarse_points=3, refine_levels=0)
    assert str(info.value) == (
        "the stage does not move at any FF in [0, 30] A: the output has no fundamental above the "
        "noise floor (friction exceeds the drive), so no FF* can be chosen; lower the friction or "
        "raise ff_max")


def test_tune_checks_progress_before_running(monkeypatch):
    tuning = sys.modules["shaketable_lab.tuning.search"]  # where tune_feedforward runs its batches

    def never(*a, **k):
        raise AssertionError("a batch ran before the argument check")

    monkeypatch.setattr(tuning, "simulate_batch", never)
    with pytest.raises(TypeError, match="progress"):
        tune_feedforward(progress=1)


# ---------------------------------------------------------------------------------------------
# tune_feedforward's defaults and the options it passes on


class _Stop(Exception):
    pass


def _planned_runs(**options):
    """The ``runs_planned`` that the first ``progress`` call reports (the search stops there)."""
    calls = []

    def progress(done, planned):
        calls.append((done, planned))
        raise _Stop

    with pytest.raises(_Stop):
        tune_feedforward(progress=progress, **options)
    return calls[0]


def test_tune_feedforward_refines_twice_by_default():
    """Planned: 3 coarse + refine_levels · 21 + 1 (FF*) = 46 runs with the default two levels."""
    default = _planned_runs(coarse_points=3, periods=3)
    assert default == (3, 3 + 2 * 21 + 1)
    assert default == _planned_runs(coarse_points=3, periods=3, refine_levels=2, refine_points=21)


def test_tune_feedforward_passes_floor_ratio_to_the_costs():
    """With floor_ratio = 1e-3 the harmonics below 0.1 % of |Y_1| do not count: J(3 A) = 0."""
    res = tune_feedforward(floor_ratio=1e-3, coarse_points=3, refine_levels=0, periods=3,
                           ff_max=6.0)
    cost, significant, _ = batch_costs([0.0, 3.0, 6.0], floor_ratio=1e-3, periods=3)
    assert res.ff_grid.tolist() == [0.0, 3.0, 6.0]
    np.testing.assert_array_equal(res.cost, cost)
    assert res.significant == significant and res.cost[1] == 0.0
    assert res.band == (3.0, 3.0) and res.ff_opt == 3.0
    # the default floor (1e-9) counts them: the floor ratio is what makes J(3 A) zero here
    assert batch_costs([3.0], periods=3)[0][0] > 0.0


def test_periods_play_no_part_with_a_sampled_reference():
    """A sampled reference sets the run's length itself; ``periods`` (here 1) is not checked."""
    fs = 10_000.0
    t = np.arange(40_000) / fs
    ref = SampledReference(0.1 * np.sin(2 * np.pi * t), fs, f0_hz=1.0)
    options = dict(reference=ref, coarse_points=5, ff_max=4.0, refine_levels=0)
    without = tune_feedforward(**options)
    with_periods = tune_feedforward(periods=1, **options)
    assert with_periods.ff_opt == without.ff_opt == 2.0
    np.testing.assert_array_equal(with_periods.cost, without.cost)


def test_refine_levels_beyond_float64_s_resolution_are_refused_before_any_run(monkeypatch):
    """``tune_feedforward(refine_levels=10**6)`` ran on for hours."""
    monkeypatch.setattr(search, "batch_costs", lambda *a, **k: pytest.fail("a batch ran"))
    with pytest.raises(ValueError, match="refine_levels must be at most 40"):
        tune_feedforward(refine_levels=10**6)
