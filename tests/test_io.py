"""None"""

import io

import numpy as np
import pytest

from shaketable_lab import simulate
from shaketable_lab.io import read_record, write_csv, write_record, write_simulation_csv
from shaketable_lab.simulation import simulate


def test_round_trip(tmp_path):
    res = simulate(periods=2, noise_m=1e-5)
    path = tmp_path / "run.csv"
    write_simulation_csv(path, res)
    assert path.read_text().splitlines()[0] == "t,r,x,y,i"
    rec = read_record(path)
    assert rec.fs_hz == pytest.approx(10_000.0, rel=1e-9)
    np.testing.assert_allclose(rec.column("y"), res.y, rtol=1e-11, atol=1e-15)


@pytest.mark.parametrize("text, match", [
    ("", "empty"),
    ("1,2,3\n4,5,6\n", "header"),
    ("a,b\n1,2\n3,4\n5,6\n", "time column 't'"),
    ("t,y\n0,1\n0.1,x\n0.2,3\n", "not a number"),
    ("t,y\n0,1\n0.1,nan\n0.2,3\n", "NaN or infinite"),
    ("t,y\n0,1\n0.1,inf\n0.2,3\n", "NaN or infinite"),
    ("t,y\n0,1\n0.2,2\n0.1,3\n0.3,3\n", "increase"),
    ("t,y\n0,1\n0.1,2\n0.3,3\n0.4,3\n", "uniform"),
    ("t,y\n0,1\n0.1,2,3\n", "fields"),
    ("t,y\n0,1\n", "at least 3"),
])
def test_bad_files(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        read_record(path)


def test_missing_file_and_column(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        read_record(tmp_path / "nope.csv")
    path = tmp_path / "ok.csv"
    path.write_text("t,y\n0,1\n0.1,2\n0.2,3\n")
    with pytest.raises(ValueError, match="no column 'r'"):
        read_record(path).column("r")


def test_write_is_atomic(tmp_path):
    with pytest.raises(ValueError):
        write_record(tmp_path / "x.csv", {"t": np.arange(3), "y": np.arange(4)})
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(ValueError, match="does not exist"):
        write_record(tmp_path / "no" / "x.csv", {"t": np.arange(3)})


def test_record_to_csv_round_trip(tmp_path):
    res = simulate(periods=1, noise_m=1e-5)
    path = tmp_path / "run.csv"
    write_simulation_csv(path, res)
    rec = read_record(path)
    again = tmp_path / "again.csv"
    rec.to_csv(again)
    assert again.read_text() == path.read_text()
    with pytest.raises(ValueError, match="does not exist"):
        rec.to_csv(tmp_path / "no" / "x.csv")


def test_overwriting_a_csv_needs_no_posix_only_call(tmp_path, monkeypatch):
    """Windows has no os.geteuid / os.chown: replacing an existing CSV must not need them."""
    import os

    from shaketable_lab.io import read_record, write_record

    target = tmp_path / "run.csv"
    write_record(target, {"t": [0.0, 0.001, 0.002], "y": [1.0, 2.0, 3.0]})
    monkeypatch.delattr(os, "geteuid", raising=False)
    monkeypatch.delattr(os, "chown", raising=False)
    write_record(target, {"t": [0.0, 0.001, 0.002], "y": [3.0, 4.0, 5.0]})
    assert list(read_record(target).column("y")) == [3.0, 4.0, 5.0]


# --- contracts: defaults, messages and forwarded keywords ---
# Survivors of the 2026-12-20 fresh mutation sample (seed 2): defaults, messages and forwarding of the command line, io, friction and simulate.
# 
# * ``simulate``'s ``--periods`` defaults to the documented 10 (JSON and text);
# * ``analyze``'s current-saturation line prints 100 × the fraction of samples at the limit;
# * ``--json`` output is indented by two spaces, exactly as ``json.dumps(..., indent=2)``;
# * ``_silence`` points a real descriptor at /dev/null (directly, and through ``main`` after a
#   broken pipe on standard output);
# * exact messages naming the parameter: ``Friction.scaled``'s ``factor``,
#   ``lugre_substeps_per_sample``'s ``fs_hz``, ``samples_per_period`` of a run without f0, and the
#   writers' "all columns must be 1-D arrays of one length" for equal-shaped 2-D columns.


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
