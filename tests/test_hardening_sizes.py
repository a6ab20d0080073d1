"""Issue 12, sizes: a run's memory is estimated before anything is allocated and refused beyond
the budget (half the available memory, or SHAKETABLE_LAB_MAX_MEMORY), naming the parameters."""

import os
import subprocess
import sys

import numpy as np
import pytest

from shaketable_lab import _validate, simulate, simulate_batch
from shaketable_lab.simulate import run_memory_bytes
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
