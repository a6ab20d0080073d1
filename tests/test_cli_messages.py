"""The command line's refusals, run as ``python -m shaketable_lab`` in a subprocess.

A bad option value, a degenerate record or a run beyond a budget is refused with one line on
standard error and exit status 2 naming the option, never a traceback, a numpy warning or a
confident number:

* messages name the right thing (the option, the computed limit, f0 *and* fs);
* physical ranges (lengths up to 1 km, currents up to 1e9 A), and their edges run cleanly;
* degenerate signals: a table that never moves, a constant or zero output, a constant input, a
  scale that would overflow: refused (or the stuck points left out), never a confident number;
* sizes: a run's memory is estimated before anything is allocated and refused beyond the budget
  (half the available memory, or SHAKETABLE_LAB_MAX_MEMORY), naming the parameters; the LuGre
  integrator's work likewise (SHAKETABLE_LAB_MAX_SUBSTEPS).
"""

import json
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

import shaketable_lab
from shaketable_lab import simulate
from shaketable_lab._validate import MEMORY_ENV
from shaketable_lab.measurements import analyze_measurement, read_measurement
from shaketable_lab.model.sampled_loop import minimum_stable_derivative_cutoff


FS = 1000.0
T = np.arange(5000) / FS
R = 0.1 * np.sin(2 * np.pi * T)


def cli(tmp_path, *argv, env=None):
    """Run ``python -m shaketable_lab`` in ``tmp_path``, with ``env`` added to the environment."""
    full_env = dict(os.environ, **(env or {}))
    return subprocess.run([sys.executable, "-m", "shaketable_lab", *map(str, argv)],
                          capture_output=True, text=True, cwd=tmp_path, timeout=180, env=full_env)


def write(path, columns, t=T, fmt="{:.17g}"):
    with open(path, "w") as fh:
        fh.write("t," + ",".join(columns) + "\n")
        for k in range(t.size):
            fh.write(fmt.format(t[k]) + "," + ",".join(f"{columns[c][k]:.17g}" for c in columns)
                     + "\n")
    return path


def refused(proc, *words):
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == "" and proc.stderr.count("\n") == 1
    assert "Traceback" not in proc.stderr and "RuntimeWarning" not in proc.stderr
    for w in words:
        assert w in proc.stderr
    return proc.stderr


# ---------------------------------------------------------------------------------------------
# the version and the options the messages name


def test_version(tmp_path):
    proc = cli(tmp_path, "--version")
    assert proc.returncode == 0 and proc.stdout == f"shaketable-lab {shaketable_lab.__version__}\n"


@pytest.mark.parametrize("argv, wanted, unwanted", [
    (["simulate", "--fs", "1e300"], ["--fs", "memory"], ["too low"]),
    (["simulate", "--fs", "100"], ["--fs", "too low", "120.5 Hz"], []),
    (["simulate", "--derivative-cutoff", "0.001"], ["--derivative-cutoff", "filters the D term"],
     ["no sample rate below 1 GHz"]),
    (["simulate", "--ff", "-inf"], ["--ff must be a finite real number"], ["expected one argument"]),
    (["simulate", "--ff", "-1e-5"], ["--ff must be >= 0"], ["expected one argument"]),
    (["tune", "--periods", "1"], ["--periods", "use --periods >= 3"], ["skip"]),
    (["simulate", "--fs", "10000.5"], ["--fs", "whole multiple"], []),
    (["simulate", "--seed", "-3"], ["--seed"], []),
])
def test_messages_name_the_right_thing(tmp_path, argv, wanted, unwanted):
    err = refused(cli(tmp_path, *argv))
    for w in wanted:
        assert w in err
    for w in unwanted:
        assert w not in err


def test_the_derivative_cutoff_message_states_the_computed_limit(tmp_path):
    limit = minimum_stable_derivative_cutoff(fs_hz=10_000.0)
    err = refused(cli(tmp_path, "simulate", "--derivative-cutoff", "0.001"))
    assert f"{limit:.4g} Hz" in err
    assert simulate(derivative_cutoff_hz=1.01 * limit, periods=1).x.size == 10_000
    with pytest.raises(ValueError):
        simulate(derivative_cutoff_hz=0.99 * limit, periods=1)


@pytest.mark.parametrize("argv, options", [
    (["--derivative-cutoff", "1e9"], ["--derivative-cutoff", "--fs"]),
    (["--friction-model", "lugre", "--static", "0"], ["--static", "--friction"]),
    (["--friction-model", "stribeck", "--static", "1"], ["--static", "--friction"]),
])
def test_cutoff_and_breakaway_messages_name_the_options(tmp_path, argv, options):
    err = refused(cli(tmp_path, "simulate", "--periods", "2", "--fs", "1000", *argv))
    assert all(o in err for o in options)
    assert "derivative_cutoff_hz" not in err and "static_a" not in err and "coulomb_a" not in err


@pytest.mark.parametrize("f0", ["500", "400", "340", "600", "1000"])
def test_a_reference_at_or_near_nyquist_is_refused_naming_f0_and_fs(tmp_path, f0):
    err = refused(cli(tmp_path, "simulate", "--periods", "3", "--fs", "1000", "--f0", f0))
    assert "--f0" in err and "--fs" in err and "3 samples per period" in err


# ---------------------------------------------------------------------------------------------
# physical ranges


@pytest.mark.parametrize("argv, words", [
    (["tune", "--ff-max", "1e300"], ["--ff-max must be at most 1e+09 A"]),
    (["simulate", "--amplitude", "1e300"], ["--amplitude must be at most 1000 m"]),
    (["simulate", "--noise", "1e300"], ["--noise must be at most 1000 m"]),
    (["simulate", "--ff", "1e300"], ["--ff must be at most 1e+09 A"]),
    (["simulate", "--friction", "1e300"], ["--friction must be at most 1e+09 A"]),
])
def test_physical_ranges(tmp_path, argv, words):
    refused(cli(tmp_path, *argv), *words)


def test_edge_of_the_ranges_runs_without_numpy_warnings(tmp_path):
    for argv in (["--amplitude", "1000"], ["--noise", "1000"], ["--ff", "1e9"],
                 ["--friction", "1e9"]):
        proc = cli(tmp_path, "simulate", "--periods", "2", "--json", *argv)
        assert proc.returncode == 0 and proc.stderr == "", proc.stderr
        assert json.loads(proc.stdout)["rms_error"] is not None


# ---------------------------------------------------------------------------------------------
# degenerate signals: a table that never moves, constant columns, overflow, timing


def test_tune_refuses_a_table_that_never_moves(tmp_path):
    err = refused(cli(tmp_path, "tune", "--friction", "1e6", "--periods", "3"),
                  "does not move at any FF in [0, 30] A")
    assert "FF* =" not in err


@pytest.mark.parametrize("column, values, words", [
    ("y", np.full(T.size, 0.0123), ["output column 'y'", "no fundamental"]),
    ("y", np.zeros(T.size), ["output column 'y'", "no fundamental"]),
    ("r", np.full(T.size, 0.5), ["input column 'r' is constant"]),
])
def test_analyze_refuses_degenerate_columns(tmp_path, column, values, words):
    cols = {"r": R, "y": R.copy()}
    cols[column] = values
    path = write(tmp_path / "m.csv", cols)
    refused(cli(tmp_path, "analyze", path.name, "--f0", "1"), *words)
    rec = read_measurement(path)
    with pytest.raises(ValueError, match=words[-1]), warnings.catch_warnings():
        warnings.simplefilter("error")  # and no RuntimeWarning on the way
        analyze_measurement(rec, f0_hz=1.0)


def test_analyze_scale_that_would_overflow_is_refused(tmp_path):
    path = write(tmp_path / "m.csv", {"r": R, "y": R + 1e-4 * np.sin(6 * np.pi * T)})
    refused(cli(tmp_path, "analyze", path.name, "--f0", "1", "--scale", "1e300"),
            "output column 'y'", "--scale")


def test_epoch_stamps_are_uniform(tmp_path):
    from shaketable_lab.measurements import read_measurement

    path = write(tmp_path / "e.csv", {"r": R, "y": R}, t=1.7e9 + np.arange(T.size) / FS,
                 fmt="{:.3f}")
    rec = read_measurement(path).record
    # parsed as float64, stamps near 1.7e9 s are each off by up to 1.2e-7 s (half their spacing):
    # the fitted grid's rate is right to ~1e-10 and it starts within that rounding of t = 0
    assert rec.fs_hz == pytest.approx(FS, rel=1e-9) and abs(rec.t[0]) < 1.2e-7
    proc = cli(tmp_path, "analyze", path.name, "--f0", "1", "--json")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["fs_hz"] == pytest.approx(FS, rel=1e-9)


def test_analyze_reports_the_files_sample_rate(tmp_path):
    path = write(tmp_path / "m.csv", {"r": R, "y": R + 1e-4 * np.sin(6 * np.pi * T)})
    for f0 in ("1.00009", "1.000001"):
        proc = cli(tmp_path, "analyze", path.name, "--f0", f0)
        assert proc.returncode == 0, proc.stderr
        assert "fs = 1000 Hz" in proc.stdout.splitlines()[0]
        d = json.loads(cli(tmp_path, "analyze", path.name, "--f0", f0, "--json").stdout)
        assert d["fs_hz"] == d["fs"] == pytest.approx(1000.0, rel=1e-12)


# ---------------------------------------------------------------------------------------------
# sizes: the memory and work budgets


@pytest.mark.parametrize("argv, names, unit", [
    (["simulate", "--periods", "1000000000"], ["--periods"], "TiB"),
    (["simulate", "--fs", "1e9", "--periods", "1"], ["--fs", "--f0", "--periods"], "GiB"),
    (["simulate", "--f0", "1e-5"], ["--f0"], "GiB"),
    (["simulate", "--fs", "1e16"], ["--fs"], "EiB"),
    (["simulate", "--f0", "1e-6"], ["--f0"], "TiB"),  # the lowest f0 (below it: test_cli_main)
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
    small = cli(tmp_path, "simulate", "--json", env={MEMORY_ENV: "5M"})
    assert small.returncode == 2 and "budget of 5 MiB" in small.stderr
    assert MEMORY_ENV in small.stderr
    large = cli(tmp_path, "simulate", "--periods", "2", env={MEMORY_ENV: "1G"})
    assert large.returncode == 0, large.stderr
    bad = cli(tmp_path, "simulate", env={MEMORY_ENV: "lots"})
    assert bad.returncode == 2 and "SHAKETABLE_LAB_MAX_MEMORY must be a size" in bad.stderr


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


def test_a_bad_work_budget_variable_is_one_line(tmp_path):
    proc = cli(tmp_path, "simulate", "--periods", "1", env={"SHAKETABLE_LAB_MAX_SUBSTEPS": "lots"})
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "SHAKETABLE_LAB_MAX_SUBSTEPS" in proc.stderr
