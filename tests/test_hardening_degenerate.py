"""Issue 12, degenerate signals: a table that never moves, a constant or zero output, a constant
input, overflowing ranges — refused (or the stuck points left out), never a confident number."""

import json
import subprocess
import sys
import warnings

import numpy as np
import pytest

from shaketable_lab import simulate, simulate_batch
from shaketable_lab.friction import Coulomb
from shaketable_lab.hosidf import (HarmonicAnalysis, analyze_harmonics, analyze_simulation,
                                   check_fundamental)
from shaketable_lab.measurements import analyze_measurement, read_measurement
from shaketable_lab.tuning import hosidf_cost, tune_feedforward

FS = 1000.0
T = np.arange(5000) / FS
R = 0.1 * np.sin(2 * np.pi * T)


def cli(tmp_path, *argv):
    return subprocess.run([sys.executable, "-m", "shaketable_lab", *map(str, argv)],
                          capture_output=True, text=True, cwd=tmp_path, timeout=180)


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


def test_tune_refuses_a_table_that_never_moves(tmp_path):
    err = refused(cli(tmp_path, "tune", "--friction", "1e6", "--periods", "3"),
                  "does not move at any FF in [0, 30] A")
    assert "FF* =" not in err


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


def test_batch_rows_without_motion_have_infinite_cost():
    b = simulate_batch([0.0, 2.0], friction=[Coulomb(1e6), Coulomb(2.0)], periods=3,
                       store=("y",))
    with pytest.raises(ValueError, match=r"y\[0\] \(1 of 2 records\) has no fundamental"):
        analyze_simulation(b)
    j = hosidf_cost(analyze_simulation(b, require_fundamental=False))
    assert j[0] == np.inf and np.isfinite(j[1])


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


def test_a_round_off_fundamental_is_not_a_signal():
    y = np.full(T.size, 0.0123) + 1e-17 * np.sin(2 * np.pi * T)
    with pytest.raises(ValueError, match="y has no fundamental"):
        analyze_harmonics(R, y, fs_hz=FS, f0_hz=1.0)
    a = analyze_harmonics(R, y, fs_hz=FS, f0_hz=1.0, require_fundamental=False)
    assert not a.fundamental_detected and hosidf_cost(a) == np.inf


@pytest.mark.parametrize("y", [np.zeros(T.size), np.full(T.size, 0.0123),
                               1e-3 * np.random.default_rng(5).uniform(-1, 1, T.size)],
                         ids=["zero", "constant", "noise only"])
def test_analyze_harmonics_refuses_an_output_without_a_fundamental(y):
    # issue 12: an all-zero output gave J = 0; the API raises ValueError as the CLI refuses
    with pytest.raises(ValueError, match="y has no fundamental.*the stage does not move"):
        analyze_harmonics(R, y, fs_hz=FS, f0_hz=1.0)
    with pytest.raises(TypeError, match="require_fundamental"):
        analyze_harmonics(R, R, fs_hz=FS, f0_hz=1.0, require_fundamental="no")


def test_analyze_harmonics_refuses_an_input_without_a_fundamental():
    with pytest.raises(ValueError, match="u has no component at f0"):
        analyze_harmonics(np.zeros(T.size), R, fs_hz=FS, f0_hz=1.0)
    with pytest.raises(ValueError, match="u has no component at f0"):
        analyze_harmonics(np.full(T.size, 2.0), R, fs_hz=FS, f0_hz=1.0)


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


def test_analyze_scale_that_would_overflow_is_refused(tmp_path):
    path = write(tmp_path / "m.csv", {"r": R, "y": R + 1e-4 * np.sin(6 * np.pi * T)})
    refused(cli(tmp_path, "analyze", path.name, "--f0", "1", "--scale", "1e300"),
            "output column 'y'", "--scale")


def test_epoch_stamps_are_uniform(tmp_path):
    from shaketable_lab.io import read_record

    path = write(tmp_path / "e.csv", {"r": R, "y": R}, t=1.7e9 + np.arange(T.size) / FS,
                 fmt="{:.3f}")
    rec = read_record(path)
    assert rec.fs_hz == pytest.approx(FS, rel=1e-12) and rec.t[0] == 0.0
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


def test_harmonic_analysis_field_is_a_read_only_mask():
    a = analyze_simulation(simulate(periods=3))
    assert isinstance(a, HarmonicAnalysis) and a.fundamental_detected.dtype == bool
    with pytest.raises(ValueError):
        a.fundamental_detected[...] = False
