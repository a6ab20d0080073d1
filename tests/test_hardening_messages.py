"""Issue 12 (messages and types) and issue 14 (one rule): messages name the right thing, wrong
types raise TypeError naming the argument, wrong values ValueError, through ``_validate``."""

import inspect
import subprocess
import sys

import numpy as np
import pytest

import shaketable_lab
from shaketable_lab import SampledReference, _validate, cli, simulate, simulate_batch
from shaketable_lab.hosidf import analyze_harmonics, cut_periods
from shaketable_lab.model.control_design import design_pd
from shaketable_lab.model.sampled_loop import minimum_stable_derivative_cutoff
from shaketable_lab.tuning import COST_METHODS, hosidf_cost, tune_feedforward

T = np.arange(4000) / 1000.0
U = np.cos(2 * np.pi * T)


def run(tmp_path, *argv):
    return subprocess.run([sys.executable, "-m", "shaketable_lab", *map(str, argv)],
                          capture_output=True, text=True, cwd=tmp_path, timeout=180)


def one_line(proc):
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == "" and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    return proc.stderr


def test_version(tmp_path):
    proc = run(tmp_path, "--version")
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
    err = one_line(run(tmp_path, *argv))
    for w in wanted:
        assert w in err
    for w in unwanted:
        assert w not in err


def test_a_rate_too_high_for_float64_is_not_called_too_low():
    ref = SampledReference(np.sin(np.arange(100) / 10.0), 1e13)  # measured: unstable in float64
    with pytest.raises(ValueError, match="^fs_hz = 1e.13 Hz is too high"):
        simulate(reference=ref, fs_hz=1e13)


def test_the_derivative_cutoff_message_states_the_computed_limit(tmp_path):
    limit = minimum_stable_derivative_cutoff(fs_hz=10_000.0)
    err = one_line(run(tmp_path, "simulate", "--derivative-cutoff", "0.001"))
    assert f"{limit:.4g} Hz" in err
    assert simulate(derivative_cutoff_hz=1.01 * limit, periods=1).x.size == 10_000
    with pytest.raises(ValueError):
        simulate(derivative_cutoff_hz=0.99 * limit, periods=1)


def test_simulate_text_names_the_periods_it_evaluates():
    import io

    for periods, span in (("1", "over period 1:"), ("3", "over periods 2…3:")):
        out = io.StringIO()
        assert cli.main(["simulate", "--periods", periods], out=out, err=io.StringIO()) == 0
        assert span in out.getvalue()


def test_design_pd_blames_the_natural_frequency():
    with pytest.raises(ValueError, match="^f_n_hz = 1e.308 Hz gives K_P") as info:
        design_pd(f_n_hz=1e308)
    assert info.value.parameters == ("f_n_hz",)


def test_library_names_become_options_without_rewriting_text():
    err = _validate.ParameterError("{0} must exceed {1} = 5, got 1", "ff_max", "ff_min")
    assert str(err) == "ff_max must exceed ff_min = 5, got 1"
    assert err.render(cli._OPTION_OF) == "--ff-max must exceed --ff-min = 5, got 1"
    source = inspect.getsource(cli)
    assert "re.sub" not in source and "_option_names" not in source


def test_cost_names_come_from_the_tuning_module():
    parser = cli.build_parser()
    subs = next(a for a in parser._actions if a.dest == "command").choices
    for name in ("analyze", "sweep", "tune"):
        method = next(a for a in subs[name]._actions if a.dest == "method")
        assert tuple(method.choices) == COST_METHODS


def test_the_whole_multiple_rule_exists_once():
    assert _validate.samples_per_period(10_000.0, 1.0, 10) == 10_000
    assert _validate.samples_per_period(10_000.0005, 1.0, 10) == 10_000  # slips 0.005 sample
    assert _validate.samples_per_period(10_000.005, 1.0, 10) is None     # slips 0.05 sample
    assert _validate.samples_per_period(1000.0, 0.3) is None
    with pytest.raises(ValueError, match="whole multiple"):
        cut_periods(np.zeros(100), 10.5, 1.0)
    with pytest.raises(ValueError, match="whole multiple"):
        simulate(fs_hz=10_000.5, periods=2)


# --- API: wrong types are TypeError naming the argument, wrong values ValueError ---

@pytest.mark.parametrize("call, name", [
    (lambda: simulate(periods="3"), "periods"),
    (lambda: simulate(ff_gain="2"), "ff_gain"),
    (lambda: simulate(fs_hz=None), "fs_hz"),
    (lambda: simulate(acceleration_ff="no"), "acceleration_ff"),
    (lambda: simulate(friction="coulomb"), "friction"),
    (lambda: simulate_batch({1.0, 2.0}), "ff_gains"),
    (lambda: simulate_batch({"a": 1.0}), "ff_gains"),
    (lambda: simulate_batch(x for x in (1.0, 2.0)), "ff_gains"),
    (lambda: simulate_batch([1.0], store=None), "store"),
    (lambda: simulate_batch([1.0], store="y"), "store"),
    (lambda: simulate_batch([1.0], friction={1, 2}), "friction"),
    (lambda: hosidf_cost(None), "analysis"),
    (lambda: hosidf_cost(analyze_harmonics(U, U, fs_hz=1000.0, f0_hz=1.0), method=3), "method"),
    (lambda: tune_feedforward(progress=1), "progress"),
    (lambda: analyze_harmonics(U, U, fs_hz=1000.0, f0_hz=1.0, check_input="no"), "check_input"),
    (lambda: analyze_harmonics(U + 0j, U, fs_hz=1000.0, f0_hz=1.0), "u"),
    (lambda: analyze_harmonics(U, ["a"] * U.size, fs_hz=1000.0, f0_hz=1.0), "y"),
    (lambda: SampledReference(np.ones(5) * 1j, 1000.0), "position_m"),
])
def test_wrong_types_raise_type_error_naming_the_argument(call, name):
    with pytest.raises(TypeError, match=f"^{name} must") as info:
        call()
    assert not isinstance(info.value, ValueError)  # one convention: a wrong type is a TypeError
    assert info.value.parameters[0] == name


def test_tune_checks_progress_before_running(monkeypatch):
    tuning = sys.modules["shaketable_lab.tuning.search"]  # where tune_feedforward runs its batches

    def never(*a, **k):
        raise AssertionError("a batch ran before the argument check")

    monkeypatch.setattr(tuning, "simulate_batch", never)
    with pytest.raises(TypeError, match="progress"):
        tune_feedforward(progress=1)


@pytest.mark.parametrize("call, name", [
    (lambda: analyze_harmonics(U, 1.0, fs_hz=1000.0, f0_hz=1.0), "y"),
    (lambda: analyze_harmonics(U, U[:10], fs_hz=1000.0, f0_hz=1.0), "u"),
    (lambda: SampledReference(np.zeros(100), 1000.0), "position_m"),
    (lambda: simulate(periods=0), "periods"),
    (lambda: simulate(periods=2.5), "periods"),
    (lambda: simulate_batch([]), "ff_gains"),
    (lambda: simulate_batch([1.0, -1.0]), "ff_gains"),
    (lambda: simulate_batch([1.0], store=("q",)), "store"),
])
def test_wrong_values_raise_value_error_naming_the_argument(call, name):
    with pytest.raises(ValueError, match=f"^{name} ") as info:
        call()
    assert not isinstance(info.value, TypeError)


def test_strings_are_never_numbers():
    for check in (_validate.finite, _validate.positive, _validate.nonnegative,
                  _validate.whole_number):
        with pytest.raises(TypeError):
            check("x", "3")
    assert _validate.whole_number("x", 3.0) == 3 and _validate.finite("x", np.float32(2)) == 2.0


@pytest.mark.parametrize("argv, options", [
    (["--derivative-cutoff", "1e9"], ["--derivative-cutoff", "--fs"]),
    (["--friction-model", "lugre", "--static", "0"], ["--static", "--friction"]),
    (["--friction-model", "stribeck", "--static", "1"], ["--static", "--friction"]),
])
def test_cutoff_and_breakaway_messages_name_the_options(tmp_path, argv, options):
    err = one_line(run(tmp_path, "simulate", "--periods", "2", "--fs", "1000", *argv))
    assert all(o in err for o in options)
    assert "derivative_cutoff_hz" not in err and "static_a" not in err and "coulomb_a" not in err


def test_cutoff_and_breakaway_errors_name_the_parameters_in_the_library():
    from shaketable_lab.friction import LuGre
    from shaketable_lab.model.control_design import derivative_filter_coefficient

    with pytest.raises(_validate.ParameterError, match="derivative_cutoff_hz") as info:
        derivative_filter_coefficient(1000.0, 500.0)
    assert info.value.parameters == ("derivative_cutoff_hz", "fs_hz")
    with pytest.raises(_validate.ParameterError, match="static_a must be >= coulomb_a") as info:
        LuGre(2.0, 0.0)
    assert info.value.parameters == ("static_a", "coulomb_a")


@pytest.mark.parametrize("f0", ["500", "400", "340", "600", "1000"])
def test_a_reference_at_or_near_nyquist_is_refused_naming_f0_and_fs(tmp_path, f0):
    err = one_line(run(tmp_path, "simulate", "--periods", "3", "--fs", "1000", "--f0", f0))
    assert "--f0" in err and "--fs" in err and "3 samples per period" in err


def test_three_samples_per_period_are_enough():
    res = simulate(periods=3, fs_hz=1000.0, f0_hz=1000.0 / 3.0, amplitude_m=1e-3)
    assert res.samples_per_period() == 3
    # the sampled reference is not degenerate: its samples reach sin(2π/3)·A
    assert np.max(np.abs(res.r)) == pytest.approx(1e-3 * np.sin(2 * np.pi / 3), rel=1e-12)
    with pytest.raises(_validate.ParameterError) as info:
        simulate(periods=3, fs_hz=1000.0, f0_hz=500.0)
    assert info.value.parameters == ("f0_hz", "fs_hz")
