"""The text reader's two engines: pyarrow's streaming reader and the pandas C engine.

Plain separated files go through pyarrow block by block; everything else (decimal commas,
whitespace, stray spaces, text, missing values) through the C engine, whose messages name
the line.  These tests check that both give the numbers ``numpy.loadtxt`` gives, that the
fast path's row-count estimate can be short without losing rows, and that a path that is not
a file is named for what it is.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import pytest

from shaketable_lab.measurements import read_measurement, reading


def _write(path, text, encoding="utf-8"):
    path.write_bytes(text.encode(encoding))
    return path


def _columns(m, names):
    return np.column_stack([m.column(n) for n in names])


@pytest.fixture
def spy(monkeypatch):
    """Record whether the pyarrow path returned numbers (True) or handed over (False)."""
    used = []
    original = reading._read_pyarrow

    def wrapped(*args):
        out = original(*args)
        used.append(out is not None)
        return out

    monkeypatch.setattr(reading, "_read_pyarrow", wrapped)
    return used


def _record(n=2000, fs=1000.0, seed=3):
    t = np.arange(n) / fs
    g = np.random.default_rng(seed)
    return t, np.column_stack([np.sin(2 * np.pi * t), g.normal(size=n), g.uniform(-1, 1, n)])


@pytest.mark.parametrize("sep", [",", ";", "\t"])
def test_plain_file_goes_through_pyarrow_and_matches_loadtxt(tmp_path, spy, sep):
    t, x = _record()
    path = tmp_path / "run.csv"
    np.savetxt(path, np.column_stack([t, x]), delimiter=sep, fmt="%.12g",
               header=sep.join(["t", "r", "y", "i"]), comments="")
    m = read_measurement(path)
    expect = np.loadtxt(path, delimiter=sep, skiprows=1)
    assert spy == [True]
    np.testing.assert_array_equal(_columns(m, ["r", "y", "i"]), expect[:, 1:])
    np.testing.assert_allclose(m.t_s, expect[:, 0], rtol=0, atol=1e-12)
    assert m.fs_hz == pytest.approx(1000.0, rel=1e-9)


def test_short_row_estimate_grows_without_losing_rows(tmp_path, spy):
    # The first 64 KiB hold long lines, the rest short ones: the estimate from the first
    # lines undercounts the rows by about 3x, so the columns must grow while reading.
    n_long, n_short = 3000, 60000
    t = np.arange(n_long + n_short) / 1000.0
    y = np.where(np.arange(t.size) < n_long, 0.123456789012345, 1.0)
    path = tmp_path / "uneven.csv"
    with open(path, "w") as fh:
        fh.write("t,y\n")
        for k in range(t.size):
            fh.write(f"{t[k]:.17g},{y[k]:.17g}\n" if k < n_long else f"{t[k]:.6f},1\n")
    reading_size = os.path.getsize(path)
    assert reading_size > reading._HEAD_BYTES
    m = read_measurement(path)
    assert spy == [True]
    assert m.column("y").size == t.size
    np.testing.assert_array_equal(m.column("y"), y)


def test_dropped_column_is_not_parsed(tmp_path, spy):
    path = _write(tmp_path / "status.csv",
                  "t,y,state\n" + "".join(f"{k / 100},{k},{'ok' if k % 2 else 'run'}\n"
                                          for k in range(50)))
    m = read_measurement(path, drop=["state"])
    assert spy == [True]
    np.testing.assert_array_equal(m.column("y"), np.arange(50.0))


@pytest.mark.parametrize("body, why", [
    ("0,1\n0.001,x\n0.002,3\n", "text in a number column"),
    ("0,1\n0.001,\n0.002,3\n", "an empty value"),
    ("0,1\n0.001,2,5\n0.002,3\n", "a ragged row"),
])
def test_defects_hand_over_to_the_c_engine(tmp_path, spy, body, why):
    path = _write(tmp_path / "d.csv", "t,y\n" + body)
    try:
        read_measurement(path)
    except ValueError as exc:
        assert "line 3" in str(exc), (why, str(exc))
    assert spy == [False], why


def test_stray_spaces_are_read_as_numbers(tmp_path):
    path = _write(tmp_path / "s.csv", "t, y\n0, 1\n0.001, 2\n0.002, 3\n")
    m = read_measurement(path)
    np.testing.assert_array_equal(m.column("y"), [1.0, 2.0, 3.0])


def test_latin1_file_is_read_with_a_note(tmp_path):
    path = _write(tmp_path / "l.csv", "t,Weg µm\n0,1\n0.001,2\n0.002,3\n", encoding="latin-1")
    m = read_measurement(path)
    np.testing.assert_array_equal(m.column("Weg µm"), [1.0, 2.0, 3.0])
    assert any("Latin-1" in note for note in m.notes)


def test_line_numbers_count_blank_lines_inside_the_data(tmp_path):
    path = _write(tmp_path / "b.csv", "t,y\n0,1\n\n0.001,2\n0.002,x\n")
    with pytest.raises(ValueError, match=r"line 5, column 'y'"):
        read_measurement(path)


def test_a_path_that_is_not_a_file_is_named(tmp_path):
    with pytest.raises(ValueError, match="a folder, not a file"):
        read_measurement(tmp_path)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match=r"a named pipe \(FIFO\), not a file"):
        read_measurement(fifo)
    with pytest.raises(ValueError, match="no such file"):
        read_measurement(tmp_path / "missing.csv")


@pytest.mark.parametrize("raw, what", [
    (b"t,r,y\r0,0,0\r0.001,1,1\r0.002,2,2\r", "CR-only line ends"),
    (bytes(range(256)) * 20, "binary data"),
    (b"t,r,y\n0,0\x00,0\n0.001,1,1\n", "a NUL inside a line"),
])
def test_files_that_are_not_text_exports_are_refused_in_one_sentence(tmp_path, raw, what):
    path = tmp_path / "odd.csv"
    path.write_bytes(raw)
    with pytest.raises(ValueError, match=str(path)) as info:
        read_measurement(path)
    assert "\n" not in str(info.value), what


def test_too_many_columns_are_refused_before_parsing(tmp_path):
    path = tmp_path / "wide.csv"
    n = reading.MAX_COLUMNS + 1
    path.write_text(",".join(["t"] + [f"c{j}" for j in range(n)]) + "\n"
                    + "\n".join(",".join([str(k / 1000)] + ["0"] * n) for k in range(5)) + "\n")
    with pytest.raises(ValueError, match=rf"{n + 1} columns; at most {reading.MAX_COLUMNS}"):
        read_measurement(path)


def test_an_infinite_value_is_named_plainly(tmp_path):
    path = _write(tmp_path / "inf.csv", "t,y\n0,1\n0.001,inf\n0.002,3\n")
    with pytest.raises(ValueError, match=r"line 3, column 'y': inf;") as info:
        read_measurement(path)
    assert "np.float64" not in str(info.value)


# --- the decimal mark and the digit grouping, decided from the body (issue: thousands separators) ---

def _counts_file(path, sep, decimal, grouping, n=3000, fs=1000.0):
    """t, r (decimals) and y (encoder counts, grouped): the truth is returned beside the file."""
    t = np.arange(n) / fs
    r = 0.02 * np.sin(2 * np.pi * t)
    counts = np.round(r / 1.55e-6 + 13000).astype(int)

    def dec(x):
        return f"{x:.6f}".replace(".", decimal)

    def grp(c):
        return f"{c:,}".replace(",", grouping) if grouping else str(c)

    with open(path, "w", encoding="utf-8") as fh:
        fh.write(sep.join(("t", "r", "y")) + "\n")
        for i in range(n):
            fh.write(sep.join((dec(t[i]), dec(r[i]), grp(counts[i]))) + "\n")
    return t, r, counts


def test_german_counts_with_dot_grouping_are_thousands(tmp_path):
    path = tmp_path / "de.csv"
    _, r, counts = _counts_file(path, ";", ",", ".")
    m = read_measurement(path)
    np.testing.assert_array_equal(m.columns["y"], counts)  # 13.081 is 13081 counts, not 13.081
    np.testing.assert_allclose(m.columns["r"], np.round(r, 6), rtol=0, atol=1e-12)
    assert "decimal comma" in m.format and "thousands '.'" in m.format


def test_english_counts_with_comma_grouping_in_a_tab_file(tmp_path):
    path = tmp_path / "en.tsv"
    _, _, counts = _counts_file(path, "\t", ".", ",")
    m = read_measurement(path)
    np.testing.assert_array_equal(m.columns["y"], counts)
    assert "decimal comma" not in m.format and "thousands ','" in m.format


def test_a_file_both_readings_fit_is_refused_until_told(tmp_path):
    path = tmp_path / "amb.csv"
    with open(path, "w") as fh:
        fh.write("t_ms;y\n" + "".join(f"{i};{13000 + i:,}\n".replace(",", ".") for i in range(50)))
    with pytest.raises(ValueError, match=r"'13\.000' reads as 13\.000 \(decimal '\.'\) or as 13000"):
        read_measurement(path)
    assert read_measurement(path, thousands=".").columns["y"][1] == 13001.0
    assert read_measurement(path, thousands=None).columns["y"][1] == pytest.approx(13.001)
    assert read_measurement(path, decimal=".").columns["y"][1] == pytest.approx(13.001)


def test_a_file_mixing_decimal_points_and_commas_is_refused(tmp_path):
    path = tmp_path / "mixed.csv"
    path.write_text("t;y\n0,001;1,5\n0,002;1.25\n0,003;1,75\n")
    with pytest.raises(ValueError, match="mixes decimal points .* and decimal commas"):
        read_measurement(path)


def test_a_first_row_of_zeros_and_quoted_decimal_commas_are_read(tmp_path):
    zeros = tmp_path / "zeros.csv"
    zeros.write_text("t;y\n0;0\n" + "".join(f"0,{i:03d};{i},5\n" for i in range(1, 50)))
    m = read_measurement(zeros)
    assert m.columns["y"][0] == 0.0 and m.columns["y"][1] == 1.5
    quoted = tmp_path / "quoted.csv"
    quoted.write_text("t,y\n" + "".join(f'"0,{i:03d}","{i},25"\n' for i in range(50)))
    m = read_measurement(quoted)
    assert m.units == {} and m.columns["y"][0] == 0.25 and m.columns["y"][49] == 49.25


def test_the_marks_are_checked_by_name():
    with pytest.raises(ValueError, match="decimal must be"):
        read_measurement(__file__, decimal=";")
    with pytest.raises(ValueError, match="thousands must be"):
        read_measurement(__file__, thousands=" ")


@pytest.mark.parametrize("chunk", [1 << 23, 7])
def test_a_nul_byte_inside_a_value_is_refused_naming_its_line(tmp_path, chunk):
    """``0.00\\0 0468`` was read as 0.0 and analyze exited 0; now the file is refused at its line
    (the scan in small chunks too, so a NUL after a chunk boundary is placed on its line)."""
    from shaketable_lab.measurements.reading import _refuse_nul

    lines = ["t,r,y"] + [f"{k / 1000:.3f},{k},{k}" for k in range(40)]
    lines[23] = "0.022,0.00\x00 0468,22"
    path = tmp_path / "nul.csv"
    path.write_bytes(("\n".join(lines) + "\n").encode())
    body_start = len(lines[0]) + 1
    with pytest.raises(ValueError, match=r"nul.csv: line 24: a NUL byte"):
        _refuse_nul(str(path), body_start, 2, chunk=chunk)
    with pytest.raises(ValueError, match=r"line 24: a NUL byte"):
        read_measurement(path, fs_hz=None)


@pytest.mark.parametrize("drop", ["xyz", b"xy", 3])
def test_drop_takes_a_list_of_names_not_a_string(tmp_path, drop):
    """``drop="xyz"`` dropped the columns x and y (a string read as a sequence of names)."""
    path = tmp_path / "m.csv"
    path.write_text("t,x,y,z\n" + "".join(f"{k / 1000},{k},{k},{k}\n" for k in range(50)))
    with pytest.raises(TypeError, match="drop must be a list of column names") as info:
        read_measurement(path, drop=drop)
    assert not isinstance(info.value, ValueError)
    assert list(read_measurement(path, drop=["x"]).columns) == ["y", "z"]


def test_read_measurement_names_a_bad_path_and_jitter_limit(tmp_path):
    """``read_measurement(None)`` said "None: no such file"; a negative jitter_limit "time
    stamps must be uniform"."""
    with pytest.raises(TypeError, match="path must be a file name"):
        read_measurement(None)
    path = tmp_path / "m.csv"
    path.write_text("t,r,y\n" + "".join(f"{k / 1000},{k},{k}\n" for k in range(50)))
    with pytest.raises(ValueError, match="jitter_limit must be >= 0|jitter_limit must be"):
        read_measurement(path, jitter_limit=-0.01)
    with pytest.raises(ValueError, match=r"jitter_limit must be at most 0.5 \(half a sample"):
        read_measurement(path, jitter_limit=0.9)


@pytest.mark.parametrize("make", ["long_header", "sparse"])
def test_a_line_without_end_is_refused_at_once(tmp_path, make):
    """A 50 MB header line or a 2 GiB sparse file (no line end at all) hung analyze: the head
    scan re-searched a growing buffer. One pass, refused beyond MAX_LINE_BYTES (4 MiB)."""
    path = tmp_path / f"{make}.csv"
    if make == "long_header":
        path.write_bytes(b"t," + b"x" * (50 * 2**20) + b"\n0,1\n")
    else:
        with open(path, "wb") as fh:
            fh.truncate(2 * 2**30)  # a hole: no disk used
    with pytest.raises(ValueError, match="line 1 is longer than 4 MiB without a line end"):
        read_measurement(path)


def test_a_mat_file_is_sized_before_it_is_loaded(tmp_path, monkeypatch):
    """A 2 MB .mat that inflates to 2 GB peaked at 3 GB even with a 100 MB budget: the variables'
    sizes (scipy.io.whosmat) are checked against the memory budget before loadmat runs."""
    import scipy.io as sio

    path = tmp_path / "zeros.mat"
    sio.savemat(path, {"big": np.zeros((2_000_000, 4))}, do_compression=True)  # 64 MB of zeros
    assert path.stat().st_size < 1_000_000
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_MEMORY", "100M")
    monkeypatch.setattr(sio, "loadmat", lambda *a, **k: pytest.fail("loadmat ran"))
    with pytest.raises(ValueError, match=r"zeros.mat \(8e\+06 numbers in 1 variables\) would need"):
        read_measurement(path)


# --- the library's own CSV (simulate --csv) read back: one reader for every file ---------------


def test_a_simulation_csv_reads_back_to_twelve_digits(tmp_path):
    from shaketable_lab.io import write_simulation_csv
    from shaketable_lab.simulation import simulate

    res = simulate(periods=2, noise_m=1e-5)
    path = tmp_path / "run.csv"
    write_simulation_csv(path, res)
    assert path.read_text().splitlines()[0] == "t,r,x,y,i"
    m = read_measurement(path)
    assert m.fs_hz == pytest.approx(10_000.0, rel=1e-9) and m.notes == ()
    # written with %.12g: 12 significant digits, so 1e-11 relative
    np.testing.assert_allclose(m.column("y"), res.y, rtol=1e-11, atol=1e-15)
    again = tmp_path / "again.csv"
    m.record.to_csv(again)  # the same samples on their grid write the same text
    assert again.read_text() == path.read_text()


@pytest.mark.parametrize("text, match", [
    ("", "the file is empty"),
    ("1,2,3\n4,5,6\n", "must be a header naming the columns"),
    ("a,b\n1,2\n3,4\n5,6\n", "no time column"),
    ("t,y\n0,1\n0.1,x\n0.2,3\n", "line 3, column 'y': 'x' is not a number"),
    ("t,y\n0,1\n0.1,2\n0.2,nan\n0.3,4\n", "line 4, column 'y': .*infinite values are not allowed"),
    ("t,y\n0,1\n0.1,inf\n0.2,3\n", "line 3, column 'y': inf; NaN"),
    ("t,y\n0,1\n0.2,2\n0.1,3\n0.3,3\n", "must increase; line 4"),
    ("t,y\n0,1\n0.1,2\n0.3,3\n0.4,3\n", "gap in the time stamps after t = 0.1 s"),
    ("t,y\n0,1\n0.1,2,3\n", "line 3 has 3 fields, the header has 2"),
    ("t,y\n0,1\n", "at least 3 rows of samples are needed, got 1"),
    ("t,y\n", "no rows of samples after the header"),
    # the first row is the short one: the engine takes its width from it, the line is still right
    ("y,t\n1\n2,0.1\n3,0.2\n", "line 2 has 1 fields, the header has 2"),
    ("t,x,x\n0,0,0\n1,0,0\n2,0,0\n3,0,0\n", r"the header must name every column once, got t\|x\|x"),
    ("t,,x\n0,0,0\n1,0,0\n2,0,0\n3,0,0\n", r"every column once, got t\|\|x"),
])
def test_a_defective_file_is_refused_naming_its_line(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=match) as info:
        read_measurement(path)
    assert str(info.value).startswith(f"{path}: ")


def test_a_missing_file_and_column_are_named(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        read_measurement(tmp_path / "nope.csv")
    path = tmp_path / "ok.csv"
    path.write_text("t,y\n0,1\n0.1,2\n0.2,3\n")
    with pytest.raises(ValueError, match="no column 'r'"):
        read_measurement(path).column("r")


def test_a_fifo_is_named_and_not_opened(tmp_path):
    os.mkfifo(tmp_path / "p")
    with pytest.raises(ValueError, match=r"is a named pipe \(FIFO\), not a file"):
        read_measurement(tmp_path / "p")


def test_a_utf8_file_is_read_whatever_the_locale(tmp_path):
    import locale

    path = tmp_path / "units.csv"
    path.write_bytes("t,x_µm\n0,1\n0.1,2\n0.2,3\n".encode("utf-8"))
    saved = locale.setlocale(locale.LC_CTYPE)
    try:
        locale.setlocale(locale.LC_CTYPE, "C")
        m = read_measurement(path)
    finally:
        locale.setlocale(locale.LC_CTYPE, saved)
    assert m.names == ["x_µm"]
    np.testing.assert_array_equal(m.column("x_µm"), [1.0, 2.0, 3.0])


# --- the time column: stamps, a given rate, or none (issue 21's refused valid files) ---------

def _write_rows(path, header, t_text, *columns):
    path.write_text(header + "\n" + "".join(
        ",".join([s] + [repr(float(c[i])) for c in columns]) + "\n" for i, s in enumerate(t_text)))
    return path


@pytest.mark.parametrize("jitter", [0.005, 0.009])
def test_jitter_inside_the_limit_is_read_on_every_seed(tmp_path, jitter):
    """Stamps jittered uniformly by up to 0.5 % / 0.9 % of the period (limit 1 %), 20,000 rows:
    the median step alone drifts by whole periods over the record; the grid must not."""
    for seed in range(12):
        rng = np.random.default_rng(seed)
        n, fs = 20_000, 1000.0
        k = np.arange(n)
        t = k / fs + rng.uniform(-jitter, jitter, n) / fs
        r = np.sin(2 * np.pi * k / fs)
        m = read_measurement(_write_rows(tmp_path / f"j{seed}.csv", "t,r", [f"{v:.9f}" for v in t], r))
        assert m.fs_hz == pytest.approx(fs, rel=1e-6), seed
        # measured from the fitted grid, which the jitter itself moves by a little
        assert 0.9 * jitter < m.jitter <= 1.1 * jitter, (seed, m.jitter)
        np.testing.assert_array_equal(m.column("r"), r)


def test_stamps_rounded_coarser_than_the_period_take_the_rate_from_fs(tmp_path):
    """1024 Hz with stamps written to 0.1 ms: 5 % of a period off the grid, so refused without
    the rate (which the message now gives right, 0.9766 ms, and points to --fs); with it the
    grid comes from the rate and a note says how far the stamps lie from it."""
    fs, n = 1024.0, 4096
    k = np.arange(n)
    r = np.sin(2 * np.pi * 2 * k / fs)
    path = _write_rows(tmp_path / "q.csv", "t,r", [f"{v:.4f}" for v in k / fs], r)
    with pytest.raises(ValueError, match=r"sample period 0\.000976562 s off the grid.*--fs HZ"):
        read_measurement(path)
    m = read_measurement(path, fs_hz=fs)
    assert m.fs_hz == fs and m.time_column is None and m.names == ["r"]
    np.testing.assert_array_equal(m.t_s, k / fs)
    (note,) = m.notes
    worst = np.max(np.abs(np.round(k / fs, 4) * fs - k))  # the stamps' own rounding, in periods
    assert f"within {100 * worst:.3g} % of a sample period" in note and "--fs 1024 Hz" in note


def test_a_time_column_counting_samples_with_fs_is_a_grid_of_that_rate(tmp_path):
    r = np.cos(2 * np.pi * np.arange(3000) / 1000.0)
    path = _write_rows(tmp_path / "idx.csv", "Time,r", [str(i) for i in range(7, 3007)], r)
    m = read_measurement(path, fs_hz=1000.0)
    assert m.fs_hz == 1000.0 and m.notes == ("time column 'Time' counts samples: the grid comes "
                                             "from --fs 1000 Hz",)
    np.testing.assert_array_equal(m.t_s, np.arange(3000) / 1000.0)


def test_a_gap_beside_a_given_rate_is_still_a_gap(tmp_path):
    """A rate given beside stamps that miss a sample is no licence to slide the rest of the
    record by a period: the stamps are used, and the gap is refused or filled."""
    k = np.delete(np.arange(3000), 1500)
    r = np.sin(2 * np.pi * k / 1000.0)
    path = _write_rows(tmp_path / "g.csv", "t,r", [f"{v / 1000:.6f}" for v in k], r)
    with pytest.raises(ValueError, match="gap in the time stamps after t = 1.499 s"):
        read_measurement(path, fs_hz=1000.0)
    m = read_measurement(path, fs_hz=1000.0, fill_gaps="interpolate")
    assert m.gaps_filled == 1 and m.column("r")[1500] == pytest.approx(np.sin(2 * np.pi * 1.5), abs=1e-5)
    with pytest.raises(ValueError, match=r"gives fs = 1000 Hz, not the --fs 1024 Hz.*--time none"):
        read_measurement(path, fs_hz=1024.0, fill_gaps="interpolate")


def test_a_dropped_text_time_column_leaves_the_grid_to_fs(tmp_path):
    path = tmp_path / "ts.csv"
    r = np.sin(2 * np.pi * np.arange(2000) / 1000.0)
    path.write_text("Timestamp,r\n" + "".join(f"2026-01-01T00:00:{i / 1000:06.3f},{float(v)!r}\n"
                                              for i, v in enumerate(r)))
    with pytest.raises(ValueError, match=r"holds text .*--drop 'Timestamp'"):
        read_measurement(path, fs_hz=1000.0)
    m = read_measurement(path, drop=["Timestamp"], fs_hz=1000.0)
    assert m.names == ["r"] and m.fs_hz == 1000.0 and m.time_column is None
    with pytest.raises(ValueError, match="the time column 'Timestamp' is also dropped"):
        read_measurement(path, time="Timestamp", drop=["Timestamp"], fs_hz=1000.0)


def test_time_none_reads_every_column_as_a_signal(tmp_path):
    r = np.sin(2 * np.pi * np.arange(100) / 50.0)
    path = _write_rows(tmp_path / "n.csv", "t,r", [f"{i * 0.3:.1f}" for i in range(100)], r)
    m = read_measurement(path, time="none", fs_hz=50.0)
    assert m.names == ["t", "r"] and m.time_column is None and m.fs_hz == 50.0
    with pytest.raises(ValueError, match=r"no time column .* give the sample rate \(--fs HZ\)"):
        read_measurement(path, time="none")


# --- formats labs write ------------------------------------------------------------------------

def test_simulink_tout_beside_yout_is_time_and_samples(tmp_path):
    """Simulink's Array format saves ``tout`` (N x 1) beside ``yout`` (N x k): the rows of yout
    are samples even when its first row happens to increase (it was read as a To File matrix of
    3 samples, and the messages ran from --dedupe to --fill-gaps to Nyquist)."""
    from scipy import io as sio

    t = np.arange(5000) / 1000.0
    y = np.column_stack([np.sin(2 * np.pi * t), 0.9 * np.sin(2 * np.pi * t), np.cos(t)])
    y[0] = [0.0, 1.0, 2.0]  # an increasing first row
    sio.savemat(tmp_path / "s.mat", {"tout": t[:, None], "yout": y})
    m = read_measurement(tmp_path / "s.mat")
    assert m.format == "MATLAB tout + yout (Simulink array format)" and m.time_column == "tout"
    assert m.fs_hz == pytest.approx(1000.0, rel=1e-12) and m.names == ["1", "2", "3"]
    np.testing.assert_array_equal(_columns(m, ["1", "2", "3"]), y)


def test_a_last_line_cut_off_mid_write_is_left_out_with_a_note(tmp_path):
    t = np.arange(3000) / 1000.0
    r = np.sin(2 * np.pi * t).tolist()
    body = "t,r,y\n" + "".join(f"{a:.3f},{b!r},{b!r}\n" for a, b in zip(t, r))
    (tmp_path / "cut.csv").write_text(body + "3.000,0.12")  # no line end, a value missing
    m = read_measurement(tmp_path / "cut.csv")
    assert m.t_s.size == 3000 and m.notes == (
        "the last line (3002) has no line end and misses values (a logger stopped mid-write?): "
        "it was left out",)
    # (read by pandas' C engine, whose decimal conversion keeps about 15 significant digits of the 17 written)
    np.testing.assert_allclose(m.column("y"), r, rtol=1e-13, atol=1e-17)
    # with its line end the short line is a defect of the file, named
    (tmp_path / "short.csv").write_text(body + "3.000,0.12\n")
    with pytest.raises(ValueError, match="line 3002, column 'y': an empty or missing value"):
        read_measurement(tmp_path / "short.csv")
    # a whole last line without its end is a sample like the others
    (tmp_path / "whole.csv").write_text(body.rstrip("\n"))
    assert read_measurement(tmp_path / "whole.csv").t_s.size == 3000


@pytest.mark.parametrize("sep, decimal", [(";", ","), (",", "."), ("\t", ",")])
def test_an_excel_separator_line_is_obeyed(tmp_path, sep, decimal):
    t = np.arange(3000) / 1000.0
    r = np.sin(2 * np.pi * t)
    rows = "".join(sep.join(f"{v:.6f}".replace(".", decimal) for v in (a, b, -b)) + "\n"
                   for a, b in zip(t, r))
    (tmp_path / "x.csv").write_text(f"sep={sep}\n" + sep.join("try") + "\n" + rows)
    m = read_measurement(tmp_path / "x.csv")
    shown = "tab" if sep == "\t" else sep
    assert m.names == ["r", "y"] and m.notes == (f"line 1: the separator is declared (sep={shown})",)
    np.testing.assert_allclose(m.column("y"), -np.round(r, 6), atol=0)


def _plain_record(tmp_path):
    t = np.arange(3000) / 1000.0
    r = np.sin(2 * np.pi * t).tolist()
    body = "t,r,y\n" + "".join(f"{a:.3f},{b!r},{-b!r}\n" for a, b in zip(t, r))
    (tmp_path / "p.csv").write_text(body)
    return body, r


def test_a_gzip_or_a_zip_of_one_record_reads_as_the_record(tmp_path):
    import gzip
    import zipfile

    body, r = _plain_record(tmp_path)
    with gzip.open(tmp_path / "p.csv.gz", "wt") as f:
        f.write(body)
    with zipfile.ZipFile(tmp_path / "p.zip", "w", zipfile.ZIP_DEFLATED) as z:
        z.write(tmp_path / "p.csv", "run/p.csv")
    (tmp_path / "renamed.dat").write_bytes((tmp_path / "p.csv.gz").read_bytes())  # by content
    plain = read_measurement(tmp_path / "p.csv")
    for name, fmt in (("p.csv.gz", "text (','), gzip of p.csv"), ("p.zip", "text (','), zip of p.csv"),
                      ("renamed.dat", "text (','), gzip of renamed.dat.unpacked")):
        m = read_measurement(tmp_path / name)
        assert m.format == fmt and m.path == str(tmp_path / name)
        np.testing.assert_array_equal(m.column("y"), plain.column("y"))
        np.testing.assert_array_equal(m.t_s, plain.t_s)


def test_an_archive_s_defects_name_the_archive(tmp_path):
    import gzip
    import zipfile

    body, _ = _plain_record(tmp_path)
    with gzip.open(tmp_path / "bad.csv.gz", "wt") as f:
        f.write(body.replace("0.500,", "0.500,x", 1))
    with pytest.raises(ValueError) as info:
        read_measurement(tmp_path / "bad.csv.gz")
    assert str(info.value).startswith(f"{tmp_path / 'bad.csv.gz'} (bad.csv): line 502, column 'r'")
    (tmp_path / "cut.gz").write_bytes((tmp_path / "bad.csv.gz").read_bytes()[:300])
    with pytest.raises(ValueError, match="the gzip file is damaged or cut short"):
        read_measurement(tmp_path / "cut.gz")
    with zipfile.ZipFile(tmp_path / "two.zip", "w") as z:
        z.writestr("a.csv", body)
        z.writestr("b.csv", body)
    with pytest.raises(ValueError, match=r"holds one file; this one holds 2 \(a.csv, b.csv\)"):
        read_measurement(tmp_path / "two.zip")
    assert not list(Path(tempfile.gettempdir()).glob("shaketable-unpacked-*"))  # nothing left


def test_a_record_bigger_than_the_disk_can_take_is_refused_before_it_is_written(tmp_path, monkeypatch):
    import gzip

    from shaketable_lab.measurements import _archives

    body, _ = _plain_record(tmp_path)
    with gzip.open(tmp_path / "p.csv.gz", "wt") as f:
        f.write(body)
    monkeypatch.setattr(_archives, "_room", lambda folder: 10_000)  # a nearly full disk
    with pytest.raises(ValueError, match="unpacks to more than the temporary folder's disk can take"):
        read_measurement(tmp_path / "p.csv.gz")


def test_a_matlab_file_is_known_by_its_header_whatever_its_name(tmp_path):
    from scipy import io as sio

    t = np.arange(1000) / 1000.0
    sio.savemat(tmp_path / "m.mat", {"t": t, "r": np.sin(2 * np.pi * t)})
    (tmp_path / "log.dat").write_bytes((tmp_path / "m.mat").read_bytes())
    m = read_measurement(tmp_path / "log.dat")
    assert m.format == "MATLAB vectors" and m.names == ["r"] and m.fs_hz == pytest.approx(1000.0)


def test_a_file_without_a_header_takes_its_names_from_columns(tmp_path):
    t = np.arange(3000) / 1000.0
    r = np.sin(2 * np.pi * t)
    path = tmp_path / "h.csv"
    path.write_text("".join(f"{a:.3f},{float(b)!r},{-float(b)!r}\n" for a, b in zip(t, r)))
    with pytest.raises(ValueError, match=r"got numbers; for a file without a header, name them "
                                         r"\(--columns t,r,y,i\)"):
        read_measurement(path)
    m = read_measurement(path, columns=["t", "r", "y"])
    assert m.names == ["r", "y"] and m.notes == ("no header: the columns are named t,r,y",)
    np.testing.assert_array_equal(m.column("y"), -r)  # the first row is a sample too
    assert m.fs_hz == pytest.approx(1000.0, rel=1e-12)
    with pytest.raises(ValueError, match=r"line 1 has 3 fields; --columns names 2 \(t,r\)"):
        read_measurement(path, columns=["t", "r"])
    (tmp_path / "named.csv").write_text("t,r,y\n" + path.read_text())
    with pytest.raises(ValueError, match=r"line 1 is a header \(t\|r\|y\)"):
        read_measurement(tmp_path / "named.csv", columns=["a", "b", "c"])
    with pytest.raises(TypeError, match="columns"):
        read_measurement(path, columns="t,r,y")


_LVM_HEAD = ("LabVIEW Measurement\t\nWriter_Version\t2\nReader_Version\t2\nSeparator\tTab\n"
             "Decimal_Separator\t{dec}\nMulti_Headings\tNo\nX_Columns\tOne\nTime_Pref\tRelative\n"
             "Operator\tlab\nDate\t2026/01/01\nTime\t10:00:00.000\n***End_of_Header***\t\n\t\n"
             "Channels\t2\t\nSamples\t3000\t3000\t\nDate\t2026/01/01\t2026/01/01\t\n"
             "Time\t10:00:00\t10:00:00\t\nX_Dimension\tTime\tTime\t\n"
             "X0\t0.0000000000000000E+0\t0.0000000000000000E+0\t\nDelta_X\t0.001000\t0.001000\t\n"
             "***End_of_Header***\t\t\t\nX_Value\tr\ty\tComment\n")


@pytest.mark.parametrize("dec", [".", ","])
def test_a_labview_measurement_file_is_read_past_its_header_blocks(tmp_path, dec):
    """LabVIEW's .lvm: a file header and a segment header, each ending ***End_of_Header***, then
    the channel names (X_Value is the time; a Comment column the rows leave out), in the
    decimal mark the header declares."""
    t = np.arange(3000) / 1000.0
    r = np.sin(2 * np.pi * t)
    rows = "".join(f"{a:.6f}\t{b:.9f}\t{0.9 * b:.9f}\n".replace(".", dec) for a, b in zip(t, r))
    (tmp_path / "m.lvm").write_text(_LVM_HEAD.format(dec=dec) + rows)
    m = read_measurement(tmp_path / "m.lvm")
    assert m.format.startswith("LabVIEW measurement (tab") and m.time_column == "X_Value"
    assert m.names == ["r", "y"] and m.fs_hz == pytest.approx(1000.0, rel=1e-12)
    np.testing.assert_allclose(m.column("y"), np.round(0.9 * r, 9), rtol=0, atol=1e-15)


def test_a_nul_byte_as_the_first_byte_of_the_body_is_refused(tmp_path):
    path = tmp_path / "n.csv"
    path.write_bytes(b"t,r\n\x000,1\n0.001,2\n0.002,3\n0.003,4\n")
    with pytest.raises(ValueError, match="line 2: a NUL byte inside the data"):
        read_measurement(path)


def _write_v73(path, variables):
    """A MATLAB v7.3 file as MATLAB writes one: HDF5 after a 512-byte header, arrays stored
    transposed (column-major), each with its MATLAB_class; a dict is a struct (an HDF5 group)."""
    import h5py

    def put(group, name, value):
        if isinstance(value, dict):
            sub = group.create_group(name)
            sub.attrs["MATLAB_class"] = np.bytes_("struct")
            for k, v in value.items():
                put(sub, k, v)
        else:
            data = np.atleast_2d(np.asarray(value, float))
            if data.shape[0] > 1 and np.asarray(value).ndim == 1:
                data = data.T  # a column vector, N x 1 in MATLAB
            group.create_dataset(name, data=data.T)
            group[name].attrs["MATLAB_class"] = np.bytes_("double")

    with h5py.File(path, "w", userblock_size=512) as f:
        for name, value in variables.items():
            put(f, name, value)
    text = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Tue Dec 22 2026 HDF5 schema 1.00 ."
    with open(path, "r+b") as fh:
        fh.write(text.ljust(116, b" ") + b"\x00" * 8 + b"\x00\x02IM")


def test_a_matlab_v73_file_is_read_through_hdf5(tmp_path):
    t = np.arange(4000) / 1000.0
    y = np.column_stack([np.sin(2 * np.pi * t), 0.8 * np.sin(2 * np.pi * t), np.cos(t)])
    _write_v73(tmp_path / "a.mat", {"tout": t, "yout": y})
    m = read_measurement(tmp_path / "a.mat")
    assert m.format == "MATLAB v7.3 tout + yout (Simulink array format)"
    assert m.names == ["1", "2", "3"] and m.fs_hz == pytest.approx(1000.0, rel=1e-12)
    np.testing.assert_array_equal(_columns(m, ["1", "2", "3"]), y)
    _write_v73(tmp_path / "s.mat", {"rec": {"time": t, "signals": {"values": y[:, :2]}}})
    m = read_measurement(tmp_path / "s.mat")
    assert m.format == "MATLAB v7.3 structure with time (rec)" and m.names == ["1", "2"]
    np.testing.assert_array_equal(_columns(m, ["1", "2"]), y[:, :2])


def test_a_dspace_controldesk_record_is_read_from_its_x_and_y_structs(tmp_path):
    """ControlDesk saves one struct: X (the time axis: Data) and Y (one struct per signal: its
    model path in Name, its samples in Data)."""
    from scipy import io as sio

    t = np.arange(3000) / 1000.0
    r, x = np.sin(2 * np.pi * t), 0.9 * np.sin(2 * np.pi * t)
    ys = np.array([("Model Root/Reference/r", r), ("Model Root/Plant/x", x),
                   ("Model Root/Plant/Encoder/x", x - 1e-4)],
                  dtype=[("Name", object), ("Data", object)])
    sio.savemat(tmp_path / "cd.mat", {"run7": {"X": {"Name": "Time", "Data": t}, "Y": ys,
                                               "Description": "ControlDesk capture"}})
    m = read_measurement(tmp_path / "cd.mat")
    assert m.format == "MATLAB dSPACE ControlDesk (run7)" and m.time_column == "run7.X"
    # the two signals whose paths end alike keep their whole path
    assert m.names == ["r", "Model Root/Plant/x", "Model Root/Plant/Encoder/x"]
    assert m.fs_hz == pytest.approx(1000.0, rel=1e-12)
    np.testing.assert_array_equal(m.column("r"), r)
    np.testing.assert_array_equal(m.column("3"), x - 1e-4)


def test_a_timeseries_saved_as_a_struct_is_time_beside_data(tmp_path):
    """``s = struct(ts)`` in MATLAB, or a v7.3 group holding ``Time`` and ``Data``."""
    from scipy import io as sio

    t = np.arange(2000) / 1000.0
    y = np.column_stack([np.sin(2 * np.pi * t), 0.5 * np.sin(2 * np.pi * t)])
    sio.savemat(tmp_path / "ts.mat", {"pos": {"Time": t, "Data": y, "Name": "pos"}})
    _write_v73(tmp_path / "ts73.mat", {"pos": {"Time": t, "Data": y}})
    for name, fmt in (("ts.mat", "MATLAB timeseries struct (pos: Time, Data)"),
                      ("ts73.mat", "MATLAB v7.3 timeseries struct (pos: Time, Data)")):
        m = read_measurement(tmp_path / name)
        assert m.format == fmt and m.names == ["1", "2"] and m.time_column == "pos.Time"
        np.testing.assert_array_equal(_columns(m, ["1", "2"]), y)
