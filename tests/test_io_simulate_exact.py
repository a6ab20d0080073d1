"""Exact contracts of the CSV reader and writer and of the simulator's stability messages.

Reading (:func:`shaketable_lab.io.read_record`): the line a NaN is reported on, a header with
no samples or a first row short of the time column (one-sentence errors, not an
``IndexError``), UTF-8 whatever the locale.

Writing (:func:`~shaketable_lab.io.write_csv`, :func:`~shaketable_lab.io.write_record`): the
default ``%.12g`` format (lower-case ``e``, ``nan``, ``inf``), NaN and infinite values written
rather than refused, UTF-8 whatever the locale, the temporary file a hidden ``.tmp-*.csv`` beside
the target, a new file's mode ``0666`` less the umask — read without setting the umask, which
other threads share — and, for root, an existing file's owner kept.

Simulator (:mod:`shaketable_lab.simulation`): the message for a derivative filter that makes the
loop unstable gives the cutoff it must exceed *at the run's sample rate* (checked against
eigenvalues of the loop's transition matrix at that rate) or says that no cutoff helps;
:func:`~shaketable_lab.model.sampled_loop.delayed_loop_poles` names ``fs_hz``; and
:func:`~shaketable_lab.model.sampled_loop.largest_stable_delay`'s search returns the largest stable delay
of a known monotone stability test up to its 65536-sample limit.
"""

from __future__ import annotations

import importlib
import io
import locale
import math
import os
import re
import stat
from contextlib import contextmanager

import numpy as np
import pytest
from fs_support import umask

import shaketable_lab.io as sio
from shaketable_lab import PAPER_GAINS, NoFriction, simulate
from shaketable_lab._validate import ParameterError
from shaketable_lab.io import read_record, write_csv, write_record

ssim = importlib.import_module("shaketable_lab.model.sampled_loop")  # where the delay search runs

# ---------------------------------------------------------------------------------------------
# reading


def test_a_nan_is_reported_on_its_own_line(tmp_path):
    path = tmp_path / "nan.csv"
    path.write_text("t,y\n0,1\n0.1,2\n0.2,nan\n0.3,4\n")  # the NaN is on line 4 of the file
    with pytest.raises(ValueError) as info:
        read_record(path)
    assert str(info.value) == f"{path}: line 4, column 'y': NaN or infinite values are not allowed"


def test_a_header_without_samples_asks_for_rows(tmp_path):
    path = tmp_path / "header.csv"
    path.write_text("t,y\n")
    with pytest.raises(ValueError) as info:
        read_record(path)
    assert str(info.value) == f"{path}: at least 3 rows of samples are needed, got 0"


def test_a_first_row_short_of_the_time_column_is_counted(tmp_path):
    path = tmp_path / "short.csv"
    path.write_text("y,t\n1\n2,0.1\n3,0.2\n")  # the time column is the second one
    with pytest.raises(ValueError) as info:
        read_record(path)
    assert str(info.value) == f"{path}: line 2 has 1 fields, the header has 2"


@contextmanager
def _ascii_locale():
    """LC_CTYPE = C for the block, so that a default text encoding would be ASCII."""
    saved = locale.setlocale(locale.LC_CTYPE)
    try:
        locale.setlocale(locale.LC_CTYPE, "C")
        if locale.getpreferredencoding(False).lower().replace("-", "") == "utf8":
            pytest.skip("this Python uses UTF-8 whatever the locale")
        yield
    finally:
        locale.setlocale(locale.LC_CTYPE, saved)


def test_a_utf8_file_is_read_whatever_the_locale(tmp_path):
    path = tmp_path / "units.csv"
    path.write_bytes("t,x_µm\n0,1\n0.1,2\n0.2,3\n".encode("utf-8"))
    with _ascii_locale():
        rec = read_record(path)
    assert list(rec.columns) == ["t", "x_µm"]
    np.testing.assert_array_equal(rec.column("x_µm"), [1.0, 2.0, 3.0])


# ---------------------------------------------------------------------------------------------
# writing


def test_the_default_format_is_twelve_significant_digits_in_lower_case():
    out = io.StringIO()
    write_csv(out, {"t": np.array([0.0, 1.0, 2.0]),
                    "y": np.array([1.5e-20, 1 / 3, 2.5e21])})
    assert out.getvalue() == "t,y\n0,1.5e-20\n1,0.333333333333\n2,2.5e+21\n"


def test_nan_and_infinite_values_are_written_not_refused():
    out = io.StringIO()
    write_csv(out, {"t": np.array([0.0, 1.0, 2.0]), "y": np.array([np.nan, np.inf, -np.inf])})
    assert out.getvalue() == "t,y\n0,nan\n1,inf\n2,-inf\n"


def test_a_record_is_written_in_utf8_whatever_the_locale(tmp_path):
    path = tmp_path / "units.csv"
    with _ascii_locale():
        write_record(path, {"t": np.arange(3.0), "x_µm": np.array([1.0, 2.0, 3.0])})
    assert path.read_bytes().decode("utf-8") == "t,x_µm\n0,1\n1,2\n2,3\n"


def test_the_data_go_to_a_hidden_csv_beside_the_target(tmp_path, monkeypatch):
    seen = []
    real_write_csv = sio.write_csv

    def spy(stream, columns, **kw):
        seen.append(sorted(p.name for p in tmp_path.iterdir()))
        real_write_csv(stream, columns, **kw)

    monkeypatch.setattr(sio, "write_csv", spy)
    target = tmp_path / "run.csv"
    write_record(target, {"t": np.arange(3.0)})
    assert len(seen) == 1 and len(seen[0]) == 1
    assert re.fullmatch(r"\.tmp-.+\.csv", seen[0][0])  # beside the target: one rename replaces it
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv"]


@pytest.mark.parametrize("mask, mode", [(0o022, 0o644), (0o027, 0o640), (0o077, 0o600)])
def test_a_new_file_gets_0666_less_the_umask(tmp_path, mask, mode):
    path = tmp_path / "new.csv"
    with umask(mask):
        write_record(path, {"t": np.arange(3.0)})
    assert stat.S_IMODE(os.stat(path).st_mode) == mode


def test_the_umask_is_read_without_being_set(tmp_path, monkeypatch):
    """The umask is process-wide: setting it, even for a moment, races with other threads."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            has_umask = any(line.startswith("Umask:") for line in fh)
    except OSError:
        has_umask = False
    if not has_umask:
        pytest.skip("no /proc/self/status with a Umask line here")
    calls = []
    real_umask = os.umask
    with umask(0o027):
        monkeypatch.setattr(os, "umask", lambda m: calls.append(m) or real_umask(m))
        write_record(tmp_path / "new.csv", {"t": np.arange(3.0)})
        monkeypatch.undo()
    assert calls == []
    assert stat.S_IMODE(os.stat(tmp_path / "new.csv").st_mode) == 0o640


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0,
                    reason="only root can give a file to another owner")
def test_root_keeps_the_owner_of_an_existing_file(tmp_path):
    path = tmp_path / "theirs.csv"
    path.write_text("x\n")
    os.chown(path, 1234, 5678)
    path.chmod(0o640)
    write_record(path, {"t": np.arange(3.0)})
    st = os.stat(path)
    assert (st.st_uid, st.st_gid, stat.S_IMODE(st.st_mode)) == (1234, 5678, 0o640)
    assert path.read_text() == "t\n0\n1\n2\n"


# ---------------------------------------------------------------------------------------------
# the simulator's stability messages


def _radius(gains, fs_hz, cutoff_hz):
    """Spectral radius of the loop's transition matrix on [x, v, e_prev, d_prev] (r = 0)."""
    T, a = 1.0 / fs_hz, math.exp(-2 * math.pi * cutoff_hz / fs_hz)
    e = np.array([-1.0, 0.0, 0.0, 0.0])
    d = a * np.array([0.0, 0.0, 0.0, 1.0]) + (1 - a) * fs_hz * (e - np.array([0, 0, 1.0, 0]))
    i = gains.K_P * e + gains.K_D * d
    A = np.array([np.array([1.0, T, 0, 0]) + T * T / (2 * gains.K_f) * i,
                  np.array([0.0, 1.0, 0, 0]) + T / gains.K_f * i, e, d])
    return float(np.max(np.abs(np.linalg.eigvals(A))))


@pytest.mark.parametrize("fs_hz", [1000.0, 2000.0])
def test_a_too_low_cutoff_is_told_the_cutoff_needed_at_its_own_sample_rate(fs_hz):
    with pytest.raises(ParameterError) as info:
        simulate(friction=NoFriction(), fs_hz=fs_hz, periods=1, derivative_cutoff_hz=1.5)
    assert info.value.parameters == ("derivative_cutoff_hz",)
    m = re.fullmatch(
        rf"derivative_cutoff_hz = 1\.5 Hz filters the D term so much that the sampled PD loop "
        rf"\(with K_P = 4700, K_D = 74\.81\) is unstable at fs = {fs_hz:g} Hz: it must exceed "
        r"(\S+) Hz at this sample rate", str(info.value))
    assert m, str(info.value)
    needed = float(m.group(1))  # four significant digits
    assert _radius(PAPER_GAINS, fs_hz, 1.5) > 1.0
    assert _radius(PAPER_GAINS, fs_hz, needed * (1 + 1e-3)) < 1.0
    assert _radius(PAPER_GAINS, fs_hz, needed * (1 - 1e-3)) > 1.0


def test_no_cutoff_helps_just_above_the_unfiltered_limit():
    # 121 Hz is just above the unfiltered limit, 120.5 Hz: any filter destabilises the loop
    with pytest.raises(ParameterError) as info:
        simulate(friction=NoFriction(), fs_hz=121.0, periods=1, derivative_cutoff_hz=50.0)
    assert info.value.parameters == ("derivative_cutoff_hz",)
    assert str(info.value) == (
        "derivative_cutoff_hz = 50 Hz filters the D term so much that the sampled PD loop "
        "(with K_P = 4700, K_D = 74.81) is unstable at fs = 121 Hz: no cutoff below fs/2 keeps "
        "it stable at this sample rate")
    for fc in np.geomspace(1e-3, 60.5 * (1 - 1e-9), 30):
        assert _radius(PAPER_GAINS, 121.0, fc) > 1.0


def test_delayed_loop_poles_names_the_sample_rate():
    with pytest.raises(ParameterError, match=r"^fs_hz must be > 0, got 0$") as info:
        ssim.delayed_loop_poles(PAPER_GAINS, 0.0)
    assert info.value.parameters == ("fs_hz",)


@pytest.mark.parametrize("margin", [5, 37, 40_000, 65_535])
def test_largest_stable_delay_finds_the_margin_of_a_monotone_test(monkeypatch, margin):
    """Stable for delays up to ``margin`` samples and unstable beyond: the search returns it.

    Delays of tens of thousands of samples are far too costly to root (a polynomial of that
    degree), so the stability test is replaced by a known one; the search is what is checked.
    """
    asked = []

    def stable(gains, fs_hz, cutoff_hz, n):
        asked.append(n)
        return n <= margin

    monkeypatch.setattr(ssim, "_stable_with_delay", stable)
    assert ssim.largest_stable_delay(PAPER_GAINS, 10_000.0) == margin
    assert max(asked) <= 1 << 16


def test_largest_stable_delay_refuses_beyond_65536_samples(monkeypatch):
    monkeypatch.setattr(ssim, "_stable_with_delay", lambda g, fs, fc, n: n <= 65_536)
    with pytest.raises(ValueError, match="^the loop stays stable for delays beyond 65536 samples$"):
        ssim.largest_stable_delay(PAPER_GAINS, 10_000.0)
