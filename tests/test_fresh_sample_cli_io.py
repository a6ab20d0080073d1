"""Survivors of the 2026-12-20 fresh mutation sample (seed 2): defaults, messages and forwarding of the command line, io, friction and simulate.

* ``simulate``'s ``--periods`` defaults to the documented 10 (JSON and text);
* ``analyze``'s current-saturation line prints 100 × the fraction of samples at the limit;
* ``--json`` output is indented by two spaces, exactly as ``json.dumps(..., indent=2)``;
* ``_silence`` points a real descriptor at /dev/null (directly, and through ``main`` after a
  broken pipe on standard output);
* exact messages naming the parameter: ``Friction.scaled``'s ``factor``,
  ``lugre_substeps_per_sample``'s ``fs_hz``, ``samples_per_period`` of a run without f0, and the
  writers' "all columns must be 1-D arrays of one length" for equal-shaped 2-D columns.
"""

import io
import json
import os

import numpy as np
import pytest

from shaketable_lab import cli
from shaketable_lab.cli import main
from shaketable_lab.friction import Coulomb, LuGre, Stribeck, Viscous
from shaketable_lab.io import write_csv, write_record
from shaketable_lab.signals import SampledReference
from shaketable_lab.simulate import lugre_substeps_per_sample, simulate


def run(*argv, out=None):
    """Run the command line in-process: (status, standard output, standard error)."""
    out = io.StringIO() if out is None else out
    err = io.StringIO()
    status = main(list(argv), out=out, err=err)
    return status, (out.getvalue() if isinstance(out, io.StringIO) else None), err.getvalue()


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


# --- simulate: --periods defaults to 10 ---------------------------------------------------------

def test_simulate_periods_defaults_to_ten():
    status, out, err = run("simulate", "--fs", "1000", "--json")
    assert (status, err) == (0, "")
    d = json.loads(out)
    assert d["n_samples"] == 10 * 1000 and d["duration_s"] == 10.0
    status, explicit, _ = run("simulate", "--fs", "1000", "--periods", "10", "--json")
    assert status == 0 and json.loads(explicit) == d
    status, text, err = run("simulate", "--fs", "1000")
    assert (status, err) == (0, "")
    assert "tracking error r − x over periods 2…10: " in text.splitlines()[2]


# --- analyze: the saturation line ---------------------------------------------------------------

def test_analyze_prints_the_percentage_of_samples_at_the_current_limit(here):
    # fs = 6 Hz, f0 = 1 Hz, 6 periods; the current sits at ±15 A in 2 of every 6 samples
    periods = 6
    t = np.arange(6 * periods) / 6.0
    r = np.tile([2.0, 1.0, -1.0, -2.0, -1.0, 1.0], periods)
    i = np.tile([15.0, 1.0, 1.0, -15.0, 1.0, 1.0], periods)
    (here / "sat.csv").write_text("t,r,y,i\n" + "".join(
        f"{a!r},{b!r},{b!r},{c!r}\n" for a, b, c in zip(t.tolist(), r.tolist(), i.tolist())))
    argv = ("analyze", "sat.csv", "--f0", "1", "--harmonics", "2", "--current", "i",
            "--current-limit", "15")
    status, out, _ = run(*argv, "--json")
    assert status == 0
    assert json.loads(out)["saturation_fraction"] == pytest.approx(1 / 3, rel=1e-12)
    status, text, _ = run(*argv)
    assert status == 0
    expected = f"current at the limit in {100 * (1 / 3):.3g} % of the samples"
    assert expected == "current at the limit in 33.3 % of the samples"
    assert expected in text.splitlines()


# --- --json: two-space indentation ---------------------------------------------------------------

def test_print_json_indents_by_two_spaces():
    buf = io.StringIO()
    cli._print_json({"a": 1, "b": [1.5, float("nan")]}, buf)
    assert buf.getvalue() == '{\n  "a": 1,\n  "b": [\n    1.5,\n    null\n  ]\n}\n'


def test_simulate_json_is_the_indented_dump():
    status, out, _ = run("simulate", "--fs", "1000", "--periods", "2", "--json")
    assert status == 0
    assert out == json.dumps(json.loads(out), indent=2) + "\n"
    assert out.startswith('{\n  "K_f": ')


# --- _silence ------------------------------------------------------------------------------------

def test_silence_points_the_descriptor_at_devnull(tmp_path):
    path = tmp_path / "out.txt"
    with open(path, "w") as stream:
        stream.write("kept")  # buffered: the flush of _silence writes it
        cli._silence(stream)
        assert path.read_text() == "kept"
        os.write(stream.fileno(), b" lost")  # now goes to /dev/null
        assert os.path.samefile(f"/proc/self/fd/{stream.fileno()}", os.devnull)
    assert path.read_text() == "kept"


class _BrokenPipe:
    """Standard output whose reader has gone: every write raises BrokenPipeError."""

    def __init__(self, fd):
        self.fd = fd

    def write(self, text):
        raise BrokenPipeError(32, "Broken pipe")

    def flush(self):
        pass

    def fileno(self):
        return self.fd


def test_main_silences_standard_output_after_a_broken_pipe(tmp_path):
    path = tmp_path / "pipe.txt"
    fd = os.open(path, os.O_WRONLY | os.O_CREAT, 0o644)
    try:
        status, _, err = run("simulate", "--fs", "1000", "--periods", "2", "--json",
                             out=_BrokenPipe(fd))
        assert (status, err) == (141, "")
        os.write(fd, b"after")  # the descriptor now points at /dev/null
        assert os.path.samefile(f"/proc/self/fd/{fd}", os.devnull)
    finally:
        os.close(fd)
    assert path.read_bytes() == b""


# --- messages naming the parameter ---------------------------------------------------------------

@pytest.mark.parametrize("law", [Coulomb(2.0), Viscous(2.0, 1.0), Stribeck(2.0, 3.0, 5e-3)],
                         ids=["coulomb", "viscous", "stribeck"])
def test_friction_scaled_negative_factor_names_factor(law):
    with pytest.raises(ValueError) as info:
        law.scaled(-1.5)
    assert str(info.value) == "factor must be >= 0, got -1.5"
    assert info.value.parameters == ("factor",)


def test_lugre_substeps_nonpositive_fs_names_fs_hz():
    with pytest.raises(ValueError) as info:
        lugre_substeps_per_sample(LuGre(), 0.5291667, 0.0)
    assert str(info.value) == "fs_hz must be > 0, got 0"
    assert info.value.parameters == ("fs_hz",)
    assert info.value.render({"fs_hz": "--fs"}) == "--fs must be > 0, got 0"


def test_samples_per_period_without_f0_message():
    fs = 1000.0
    ref = SampledReference(0.01 * np.sin(2 * np.pi * np.arange(500) / fs), fs)  # no f0_hz
    res = simulate(reference=ref, fs_hz=fs)
    assert res.f0_hz is None
    with pytest.raises(ValueError) as info:
        res.samples_per_period()
    assert str(info.value) == "the reference has no f0_hz, so it has no periods"


# --- writers: columns must be 1-D of one length --------------------------------------------------

TWO_D = {"a": np.zeros((2, 3)), "b": np.ones((2, 3))}  # one shape, but not 1-D


def test_write_csv_refuses_equal_shaped_2d_columns():
    buf = io.StringIO()
    with pytest.raises(ValueError) as info:
        write_csv(buf, TWO_D)
    assert str(info.value) == "all columns must be 1-D arrays of one length"
    assert buf.getvalue() == ""


def test_write_record_refuses_equal_shaped_2d_columns(tmp_path):
    target = tmp_path / "r.csv"
    with pytest.raises(ValueError) as info:
        write_record(target, TWO_D)
    assert str(info.value) == "all columns must be 1-D arrays of one length"
    assert list(tmp_path.iterdir()) == []


def test_write_csv_refuses_columns_of_different_lengths():
    with pytest.raises(ValueError) as info:
        write_csv(io.StringIO(), {"a": np.zeros(3), "b": np.zeros(4)})
    assert str(info.value) == "all columns must be 1-D arrays of one length"
