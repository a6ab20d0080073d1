"""The run's budgets, :mod:`shaketable_lab.simulation.budgets`: memory and integrator work.

A run's memory is estimated before anything is allocated and refused beyond the budget (half
the available memory, or SHAKETABLE_LAB_MAX_MEMORY), naming the parameters; the estimate covers
what a run holds (a single run keeps four signals: x, y, i and the friction force).  The work
budget (SHAKETABLE_LAB_MAX_SUBSTEPS) counts samples × sub-steps × rows and names the row that
needs the most sub-steps, and, for LuGre with 2σ1 = σ2, the bristle damping first.
"""

import os

import numpy as np
import pytest

from shaketable_lab import _validate, simulate, simulate_batch
from shaketable_lab._validate import ParameterError
from shaketable_lab.friction import LuGre, Stribeck, Viscous
from shaketable_lab.simulation import run_memory_bytes
from shaketable_lab.tuning import tune_feedforward


SHORT = {"periods": 1, "fs_hz": 1000.0}  # one 1 Hz period at 1 kHz: 1000 samples


# ---------------------------------------------------------------------------------------------
# memory


def test_the_estimate_covers_what_the_run_holds():
    res = simulate(periods=2)
    held = sum(a.nbytes for a in (res.t, res.r, res.x, res.y, res.i, res.friction_force))
    assert run_memory_bytes(res.t.size, 1, 4) >= held
    b = simulate_batch([0.0, 1.0, 2.0], periods=2, store=("y", "i"))
    assert run_memory_bytes(b.t.size, 3, 2) >= b.t.nbytes + b.r.nbytes + b.y.nbytes + b.i.nbytes


def test_api_refuses_before_allocating(monkeypatch):
    monkeypatch.setenv(_validate.MEMORY_ENV, "100M")
    with pytest.raises(ValueError, match=r"coarse_points = 1000000 \+ 1 runs") as info:
        tune_feedforward(coarse_points=10**6)
    assert info.value.parameters[0] == "coarse_points"
    with pytest.raises(ValueError, match="periods") as info:
        simulate_batch(np.zeros(10_000), periods=10)
    assert "periods" in info.value.parameters
    with pytest.raises(ValueError, match="duration_s"):
        simulate(duration_s=1e6)


def test_memory_budget_counts_the_four_signals_simulate_keeps(monkeypatch):
    """1000 samples: 104 000 B with x, y, i and the friction force (96 000 B with three)."""
    from shaketable_lab.simulation import run_memory_bytes

    assert run_memory_bytes(1000, 1, 4) == 8 * 1000 * (9 + 4)
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_MEMORY", "100000")
    with pytest.raises(ParameterError) as info:
        simulate(**SHORT)
    assert str(info.value) == ("a run of periods = 1 period(s) × fs_hz/f0_hz = 1000 samples per "
                               "period (1e+03 samples) would need about 102 KiB of memory, beyond "
                               "the budget of 97.7 KiB (SHAKETABLE_LAB_MAX_MEMORY)")


# ---------------------------------------------------------------------------------------------
# integrator work


def test_the_work_estimate_counts_samples_substeps_and_rows():
    from shaketable_lab.friction import LuGre, Stribeck
    from shaketable_lab.simulation import lugre_substeps_per_sample, run_work_substeps
    from shaketable_lab.simulation.run import _check_work

    stiff = LuGre(bristle_stiffness_a_per_m=1e12)
    n_sub = lugre_substeps_per_sample(stiff, 0.5291667, 1000.0)
    assert n_sub > 1000
    assert run_work_substeps(2000, [n_sub, 20, 1]) == 2000.0 * (n_sub + 21)
    with pytest.raises(ValueError, match="sub-steps") as info:
        simulate(periods=2, fs_hz=1000.0, friction=LuGre(viscous_a_s_per_m=1e9))
    assert info.value.parameters[0] == "viscous_a_s_per_m"
    # the budget is the one place the limit lives: lower it and a small batch is refused
    batch = simulate_batch([0.0, 1.0], Stribeck(2.0, 3.0, 5e-3), periods=1, fs_hz=1000.0,
                           stribeck_substeps=20)
    assert batch.y.shape == (2, 1000)
    os.environ[_validate.WORK_ENV] = str(2 * 1000 * 20 - 1)
    try:
        with pytest.raises(ValueError, match="stribeck_substeps") as info:
            _check_work(batch.settings, batch.frictions, 20, None)
        assert str(2 * 1000 * 20 - 1) in str(info.value) or "4e+04" in str(info.value)
    finally:
        del os.environ[_validate.WORK_ENV]
    _check_work(batch.settings, batch.frictions, 20, None)  # within the default budget


def test_work_budget_names_the_row_with_the_most_substeps(monkeypatch):
    """Stribeck (20 sub-steps) then Coulomb (1): the Stribeck row is the one reported."""
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_SUBSTEPS", "5000")
    with pytest.raises(ParameterError) as info:
        simulate_batch([0.0, 0.0], friction=[Stribeck(2.0, 3.0), Viscous()], **SHORT)
    assert str(info.value) == ("stribeck_substeps = 20 sub-steps per sample over 1000 samples × "
                               "2 row(s) would take about 2.1e+04 integrator sub-steps, beyond "
                               "the budget of 5e+03 (SHAKETABLE_LAB_MAX_SUBSTEPS)")
    assert info.value.parameters == ("stribeck_substeps",)


def test_work_budget_for_lugre_names_the_damping_first_on_a_tie(monkeypatch):
    """Damping-limited LuGre with 2σ1 = σ2 exactly: σ1 is named first, then σ2, then σ0."""
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_SUBSTEPS", "5000")
    f = LuGre(bristle_stiffness_a_per_m=10.0, bristle_damping_a_s_per_m=300.0,
              viscous_a_s_per_m=600.0)
    with pytest.raises(ParameterError) as info:
        simulate(friction=f, **SHORT)
    assert info.value.parameters == ("bristle_damping_a_s_per_m", "viscous_a_s_per_m",
                                     "bristle_stiffness_a_per_m", "fs_hz")
    assert str(info.value).startswith("LuGre friction with bristle_damping_a_s_per_m = 300, "
                                      "viscous_a_s_per_m = 600 and bristle_stiffness_a_per_m = 10 "
                                      "needs 12 sub-steps per sample at fs_hz = 1000 Hz; ")
