"""The package's one rule for arguments, :mod:`shaketable_lab._validate`.

Wrong types raise TypeError naming the argument and wrong values ValueError, whichever public
function is called; strings are never numbers; library names become command-line options by a
mapping, not by rewriting the text; the whole-multiple rule (fs a whole multiple of f0) and the
memory budget (half the available memory, or SHAKETABLE_LAB_MAX_MEMORY) exist once.
"""

import inspect

import numpy as np
import pytest

from shaketable_lab import SampledReference, _validate, cli, simulate, simulate_batch
from shaketable_lab.hosidf import analyze_harmonics, cut_periods
from shaketable_lab.tuning import hosidf_cost, tune_feedforward


T = np.arange(4000) / 1000.0
U = np.cos(2 * np.pi * T)


# ---------------------------------------------------------------------------------------------
# messages: library names become options


def test_library_names_become_options_without_rewriting_text():
    err = _validate.ParameterError("{0} must exceed {1} = 5, got 1", "ff_max", "ff_min")
    assert str(err) == "ff_max must exceed ff_min = 5, got 1"
    assert err.render(cli._OPTION_OF) == "--ff-max must exceed --ff-min = 5, got 1"
    source = inspect.getsource(cli)
    assert "re.sub" not in source and "_option_names" not in source


# ---------------------------------------------------------------------------------------------
# the whole-multiple rule


def test_the_whole_multiple_rule_exists_once():
    assert _validate.samples_per_period(10_000.0, 1.0, 10) == 10_000
    assert _validate.samples_per_period(10_000.0005, 1.0, 10) == 10_000  # slips 0.005 sample
    assert _validate.samples_per_period(10_000.005, 1.0, 10) is None     # slips 0.05 sample
    assert _validate.samples_per_period(1000.0, 0.3) is None
    with pytest.raises(ValueError, match="whole multiple"):
        cut_periods(np.zeros(100), 10.5, 1.0)
    with pytest.raises(ValueError, match="whole multiple"):
        simulate(fs_hz=10_000.5, periods=2)


# ---------------------------------------------------------------------------------------------
# wrong types are TypeError naming the argument, wrong values ValueError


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


# ---------------------------------------------------------------------------------------------
# the memory budget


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
