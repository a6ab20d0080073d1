"""Contracts of the tuning studies that the other tests leave open (issue 14, surviving mutants).

Pinned down here: the order of :meth:`SeedStudy.set_counts` (most frequent first, ties by set);
:func:`significance_across_seeds` refusing each option it sets with its own message and
recording the gain as a float; :func:`predicted_band_half_width` using the gains it is given
(recomputed from the formula in the test); and :func:`feedforward_residual` on a run whose
feedforward takes its sign from the measured position; :func:`choose_optimum` refusing a
complex grid or complex costs (given as lists) with a TypeError, as the package's rule wants;
:func:`tune_feedforward`'s exact messages for ``ff_min`` and ``ff_max``.
"""

import numpy as np
import pytest

from shaketable_lab import simulate
from shaketable_lab.control_design import PAPER_GAINS, design_pd
from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.simulate import MAX_CURRENT_A
from shaketable_lab.tuning import (SeedStudy, feedforward_residual, predicted_band_half_width,
                                   significance_across_seeds, tune_feedforward)
from shaketable_lab.tuning.search import choose_optimum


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
    TypeError, not ordered as complex numbers (the rule of ``shaketable_lab._validate``)."""
    grid = [0.0, 1.0, 2.0, 3.0]
    assert choose_optimum(grid, [0.5, 0.1, 0.2, 0.4]) == (1.0, None)
    with pytest.raises(TypeError):
        choose_optimum([0.0, 1.0 + 0.5j, 2.0, 3.0], [0.5, 0.1, 0.2, 0.4])
    with pytest.raises(TypeError):
        choose_optimum(grid, [0.5 + 0j, 0.1 + 0j, 0.2 + 0j, 0.4 + 0j])


# --- tune_feedforward's option checks --------------------------------------------------------

@pytest.mark.parametrize("options, message", [
    ({"ff_min": -1.0}, "ff_min must be >= 0, got -1"),
    ({"ff_max": 2 * MAX_CURRENT_A},
     "ff_max must be at most 1e+09 A (the model's current range), got 2000000000 A"),
])
def test_tune_feedforward_names_the_bad_bound(options, message):
    """Refused before any run, with the parameter's name and (for ff_max) why it is limited."""
    assert MAX_CURRENT_A == 1e9
    with pytest.raises(ValueError) as info:
        tune_feedforward(**options)
    assert str(info.value) == message
