"""Issue 12, sizes: a run's memory is estimated before anything is allocated and refused beyond
the budget (half the available memory, or SHAKETABLE_LAB_MAX_MEMORY), naming the parameters."""

import os
import subprocess
import sys

import numpy as np
import pytest

from shaketable_lab import _validate, simulate, simulate_batch
from shaketable_lab.simulation import run_memory_bytes
from shaketable_lab.tuning import tune_feedforward


def cli(tmp_path, *argv, env=None):
    full_env = dict(os.environ, **(env or {}))
    return subprocess.run([sys.executable, "-m", "shaketable_lab", *map(str, argv)],
                          capture_output=True, text=True, cwd=tmp_path, timeout=120, env=full_env)


@pytest.mark.parametrize("argv, names, unit", [
    (["simulate", "--periods", "1000000000"], ["--periods"], "TiB"),
    (["simulate", "--fs", "1e9", "--periods", "1"], ["--fs", "--f0", "--periods"], "GiB"),
    (["simulate", "--f0", "1e-5"], ["--f0"], "GiB"),
    (["simulate", "--fs", "1e16"], ["--fs"], "EiB"),
    (["simulate", "--f0", "1e-300"], ["--f0"], "EiB"),
    (["simulate", "--fs", "1e20"], ["--fs"], "EiB"),
    (["experiment", "--mystery", "1", "--periods", "1000000000"], ["--periods"], "TiB"),
    (["replay", "--synthetic", "kanai-tajimi", "--duration", "1e12"], ["--duration"], "PiB"),
])
def test_a_run_beyond_the_budget_is_refused_naming_the_parameters(tmp_path, argv, names, unit):
    proc = cli(tmp_path, *argv)
    assert proc.returncode == 2, proc.stderr
    err = proc.stderr
    assert err.count("\n") == 1 and "Traceback" not in err and "Maximum allowed size" not in err
    assert "would need about" in err and unit in err and "budget" in err
    assert all(n in err for n in names)
    assert list(tmp_path.iterdir()) == []


def test_the_budget_can_be_set_by_the_environment(tmp_path):
    # 10 periods at 10 kHz, one run: run_memory_bytes(1e5, 1, 4) = 10.4 MB
    small = cli(tmp_path, "simulate", "--json", env={_validate.MEMORY_ENV: "5M"})
    assert small.returncode == 2 and "budget of 5 MiB" in small.stderr
    assert _validate.MEMORY_ENV in small.stderr
    large = cli(tmp_path, "simulate", "--periods", "2", env={_validate.MEMORY_ENV: "1G"})
    assert large.returncode == 0, large.stderr
    bad = cli(tmp_path, "simulate", env={_validate.MEMORY_ENV: "lots"})
    assert bad.returncode == 2 and "SHAKETABLE_LAB_MAX_MEMORY must be a size" in bad.stderr


@pytest.mark.parametrize("text, expected", [("2G", 2 * 2**30), ("500M", 500 * 2**20),
                                            ("1000000", 10**6), ("1.5GiB", int(1.5 * 2**30)),
                                            ("64k", 64 * 2**10)])
def test_budget_sizes(monkeypatch, text, expected):
    monkeypatch.setenv(_validate.MEMORY_ENV, text)
    assert _validate.memory_budget_bytes() == expected


def test_default_budget_is_half_the_available_memory(monkeypatch):
    monkeypatch.delenv(_validate.MEMORY_ENV, raising=False)
    available = _validate._available_bytes()
    assert abs(_validate.memory_budget_bytes() - 0.5 * available) < 0.05 * available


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


def test_a_delay_beyond_the_margin_is_refused_without_a_huge_polynomial(tmp_path):
    proc = cli(tmp_path, "simulate", "--delay-samples", "1000000000")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "largest stable delay is 76 samples" in proc.stderr


def test_huge_numbers_in_messages_are_short(tmp_path):
    proc = cli(tmp_path, "simulate", "--periods", "1" + "0" * 300)
    assert proc.returncode == 2 and "1e+300" in proc.stderr
    assert len(proc.stderr) < 400 and "0" * 20 not in proc.stderr


@pytest.mark.parametrize("argv, first", [
    (["simulate", "--sigma0", "1e300"], "--sigma0"),
    (["simulate", "--sigma1", "1e300"], "--sigma1"),
    (["simulate", "--viscous", "1e9"], "--viscous"),
    (["simulate", "--sigma0", "1e17"], "--sigma0"),
    (["tune", "--sigma0", "1e300"], "--sigma0"),
])
def test_a_lugre_run_beyond_the_work_budget_is_refused_before_it_starts(tmp_path, argv, first):
    proc = cli(tmp_path, *argv[:1], "--periods", "3", "--fs", "1000", "--friction-model", "lugre",
               *argv[1:])
    assert proc.returncode == 2, proc.stderr
    err = proc.stderr
    assert err.count("\n") == 1 and "Traceback" not in err and "OverflowError" not in err
    assert "shaketable-lab: error: LuGre friction with " + first in err
    assert all(n in err for n in ("--sigma0", "--sigma1", "--viscous", "--fs"))
    assert "sub-steps" in err and "budget" in err
    assert list(tmp_path.iterdir()) == []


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


def test_a_bad_work_budget_variable_is_one_line(tmp_path):
    proc = cli(tmp_path, "simulate", "--periods", "1", env={"SHAKETABLE_LAB_MAX_SUBSTEPS": "lots"})
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "SHAKETABLE_LAB_MAX_SUBSTEPS" in proc.stderr
