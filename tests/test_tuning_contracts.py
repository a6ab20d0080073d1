"""Contracts of the tuning studies that the other tests leave open (issue 14, surviving mutants).

Pinned down here: the order of :meth:`SeedStudy.set_counts` (most frequent first, ties by set);
:func:`significance_across_seeds` refusing each option it sets with its own message and
recording the gain as a float; :func:`predicted_band_half_width` using the gains it is given
(recomputed from the formula in the test); and :func:`feedforward_residual` on a run whose
feedforward takes its sign from the measured position; :func:`choose_optimum` refusing a
complex grid or complex costs (given as lists) with a TypeError, as the package's rule wants, and
:func:`zero_cost_band` a complex grid; :func:`hosidf_cost`'s ``max_harmonic`` messages and its
float for one record;
:func:`tune_feedforward`'s exact messages (``ff_min``, ``ff_max``, ``refine_points``, the options it
sets itself, ``periods`` too short for ``skip_periods``, the memory estimate of the coarse
batch, a stage that never moves), its default ``refine_levels`` (seen in the planned run count
given to ``progress``), ``floor_ratio`` reaching the costs, and ``periods`` playing no part with
a sampled reference.
"""

import math

import numpy as np
import pytest

from shaketable_lab import SampledReference, simulate
from shaketable_lab.friction import Coulomb
from shaketable_lab.hosidf import analyze_harmonics, analyze_simulation
from shaketable_lab.model.control_design import PAPER_GAINS, design_pd
from shaketable_lab.simulation import MAX_CURRENT_A
from shaketable_lab.tuning import (SeedStudy, feedforward_residual, hosidf_cost,
                                   predicted_band_half_width, significance_across_seeds,
                                   tune_feedforward, zero_cost_band)
from shaketable_lab.tuning.search import batch_costs, choose_optimum

# --- SeedStudy -------------------------------------------------------------------------------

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


# --- significance_across_seeds ---------------------------------------------------------------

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


# --- predicted_band_half_width ---------------------------------------------------------------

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


# --- feedforward_residual --------------------------------------------------------------------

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


# --- choose_optimum --------------------------------------------------------------------------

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


def test_zero_cost_band_refuses_a_complex_grid():
    assert zero_cost_band([0, 1, 2], [0.5, 0.0, 0.0]) == (1.0, 2.0)
    with pytest.raises(TypeError, match="^ff_grid must be an array of real numbers"):
        zero_cost_band([0.0, 1.0 + 0.5j, 2.0], [0.5, 0.0, 0.0])
    with pytest.raises(TypeError, match="^cost must be an array of real numbers"):
        zero_cost_band([0.0, 1.0, 2.0], ["0", "0", "1"])


def test_zero_cost_band_takes_nan_as_not_yet_computed():
    """The lab's curve holds NaN where a point is not computed yet: not zero, not refused."""
    assert zero_cost_band([0.0, 1.0, 2.0, 3.0], [math.nan, 0.0, 0.0, math.nan]) == (1.0, 2.0)


# --- hosidf_cost -----------------------------------------------------------------------------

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


# --- tune_feedforward's option checks --------------------------------------------------------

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
