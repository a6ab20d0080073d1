"""Reading real exports, timing repair, warnings, and FF* from a folder of experiments."""

import io
import json
import re

import numpy as np
import pytest
from scipy import io as sio

from shaketable_lab.cli import main
from shaketable_lab.measurements import (estimate_frequency, ff_from_name, harmonic_least_squares,
                                         read_manifest, read_measurement, tune_from_records)
from shaketable_lab.measurements import Measurement, analyze_measurement

FS, F0 = 1000.0, 2.0


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    code = main([str(a) for a in argv], out=out, err=err)
    return code, out.getvalue(), err.getvalue()


def signals(n=3000, fs=FS, f0=F0, t0=0.0):
    t = t0 + np.arange(n) / fs
    r = 0.1 * np.cos(2 * np.pi * f0 * t)
    y = r + 1e-3 * np.cos(3 * 2 * np.pi * f0 * t + 0.3)
    return t, r, y


def write_text(path, header, rows, *, sep=",", decimal=".", pre="", post="", newline="\n",
               units=None, bom=False, fmt="%.10g"):
    lines = [header]
    if units:
        lines.append(units)
    for row in rows:
        cells = [fmt % v for v in row]
        if decimal != ".":
            cells = [c.replace(".", decimal) for c in cells]
        lines.append(sep.join(cells))
    text = pre + newline.join(lines) + newline + post
    data = text.encode("utf-8")
    path.write_bytes((b"\xef\xbb\xbf" if bom else b"") + data)
    return path


def assert_clean(rec, t, r, y, names=("r", "y")):
    np.testing.assert_allclose(rec.t_s, t, atol=1e-9)
    np.testing.assert_allclose(rec.column(names[0]), r, atol=1e-9)
    np.testing.assert_allclose(rec.column(names[1]), y, atol=1e-9)
    assert rec.fs_hz == pytest.approx(FS)


# --- formats ---------------------------------------------------------------------------

@pytest.mark.parametrize("kw, header", [
    (dict(sep=";", decimal=","), "t;r;y"),
    (dict(sep="\t"), "time\tr\ty"),
    (dict(sep="   "), "t r y"),
    (dict(sep=" ", decimal=","), "Time r y"),
    (dict(bom=True), "t,r,y"),
    (dict(newline="\r\n", post="\r\n\r\n\r\n"), "t,r,y"),
    (dict(post="\n\n   \n"), "t,r,y"),
    (dict(), '"Time (s)","r","y"'),
    (dict(sep=";", decimal=","), '"time_s";"r";"y"'),
    (dict(pre="# exported by QUARC\n# run 7\n"), "T,r,y"),
    (dict(units="s,m,m"), "t,r,y"),
    (dict(sep=";", decimal=",", units="[s];[m];[m]", bom=True, newline="\r\n"), "TIME;r;y"),
])
def test_text_formats(tmp_path, kw, header):
    t, r, y = signals()
    path = write_text(tmp_path / "m.txt", header, zip(t, r, y), **kw)
    rec = read_measurement(path)
    assert_clean(rec, t, r, y)
    assert rec.names == ["r", "y"]


@pytest.mark.parametrize("header, extra, factor", [
    ("Time (ms),r,y", {}, 1e3),
    ("t_ms,r,y", {}, 1e3),
    ("t,r,y", {"time_unit": "ms"}, 1e3),
    ("stamp,r,y", {"time": "stamp", "time_unit": "us"}, 1e6),
])
def test_time_units(tmp_path, header, extra, factor):
    t, r, y = signals()
    path = write_text(tmp_path / "m.csv", header, zip(t * factor, r, y))
    assert_clean(read_measurement(path, **extra), t, r, y)


def test_units_row_gives_the_time_unit(tmp_path):
    t, r, y = signals()
    path = write_text(tmp_path / "m.csv", "t,r,y", zip(t * 1e3, r, y), units="ms,m,m")
    rec = read_measurement(path)
    assert_clean(rec, t, r, y)
    assert rec.units == {"r": "m", "y": "m"}


def test_no_time_column_needs_fs(tmp_path):
    t, r, y = signals()
    path = write_text(tmp_path / "m.csv", "r,y", zip(r, y))
    with pytest.raises(ValueError, match="--fs HZ"):
        read_measurement(path)
    rec = read_measurement(path, fs_hz=FS)
    assert_clean(rec, t, r, y)
    assert rec.time_column is None


def test_positions_and_case(tmp_path):
    t, r, y = signals()
    path = write_text(tmp_path / "m.csv", "t,Ref,Pos", zip(t, r, y))
    rec = read_measurement(path)
    np.testing.assert_array_equal(rec.column("1"), rec.column("ref"))
    np.testing.assert_array_equal(rec.column("2"), rec.column("Pos"))
    with pytest.raises(ValueError, match="no column 'q'"):
        rec.column("q")


def test_matlab_to_file_struct_and_quarc(tmp_path):
    t, r, y = signals()
    sio.savemat(tmp_path / "tofile.mat", {"ans": np.vstack([t, r, y])})
    rec = read_measurement(tmp_path / "tofile.mat")
    assert "To File" in rec.format
    assert_clean(rec, t, r, y, names=("1", "2"))
    sio.savemat(tmp_path / "array.mat", {"data": np.column_stack([t, r, y])})
    assert_clean(read_measurement(tmp_path / "array.mat"), t, r, y, names=("1", "2"))
    struct = {"time": t[:, None], "signals": {"values": np.column_stack([r, y]), "dimensions": 2,
                                              "label": ""}, "blockName": "model/Scope"}
    sio.savemat(tmp_path / "swt.mat", {"ScopeData": struct})
    rec = read_measurement(tmp_path / "swt.mat")
    assert "structure with time" in rec.format
    assert_clean(rec, t, r, y, names=("1", "2"))
    quarc = {"time": t, "signals": [{"values": r, "label": "r"}, {"values": y, "label": "y"}]}
    sio.savemat(tmp_path / "quarc.mat", {"data": quarc})
    rec = read_measurement(tmp_path / "quarc.mat")
    assert_clean(rec, t, r, y, names=("r", "y"))
    assert_clean(rec, t, r, y, names=("1", "2"))
    sio.savemat(tmp_path / "vectors.mat", {"t": t, "r": r, "y": y})
    assert_clean(read_measurement(tmp_path / "vectors.mat"), t, r, y)


def test_matlab_cli_by_position(tmp_path):
    t, r, y = signals()
    sio.savemat(tmp_path / "tofile.mat", {"ans": np.vstack([t, r, y])})
    code, out, err = run("analyze", tmp_path / "tofile.mat", "--f0", F0, "--input", "1",
                         "--output", "2", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["harmonics"][2]["relative"] == pytest.approx(0.01, rel=1e-6)
    assert d["harmonics"][2]["dbc"] == pytest.approx(-40.0, abs=1e-4)


# --- errors ----------------------------------------------------------------------------

@pytest.mark.parametrize("text, kw, match", [
    ("t,\ufeffr,y\n0,1,1\n0.001,2,2\n0.002,3,3\n", {}, r"line 1, column 2: .*U\+FEFF \(a byte-order mark\)"),
    ("# c\nt,r,y,status\n0,1,1,OK\n0.001,2,2,OK\n0.002,3,3,FAULT\n", {},
     r"column 'status' holds text \('OK' on line 3\).*--drop 'status'"),
    ("t,r,y\n0,1,1\n0.001,2,x\n0.002,3,3\n", {}, r"line 3, column 'y': 'x' is not a number"),
    ("t;r;y\n0;1;1\n0,001;2;2;9\n0,002;3;3\n", {}, r"line 3 has 4 fields, the header has 3"),
    ("t,r,y\n0,1,1\n0.001,2,nan\n0.002,3,3\n", {}, r"line 3, column 'y'.*NaN"),
    ("t,r,y\n0,1,1\n0.001,2,\n0.002,3,3\n", {}, r"line 3, column 'y': an empty"),
    ("1,2,3\n4,5,6\n", {}, "header"),
    ("t,r,y\n0,1,1\n0.002,2,2\n0.001,3,3\n0.003,3,3\n", {}, "line 4 .*does not"),
    ("t,r\n0,1\n0.001,2\n", {}, "at least 3"),
    ("t,r,y\n0,1,1\n0.001,2,2\n0.002,3,3\n", {"time": "clock"}, "no time column 'clock'"),
])
def test_errors_name_file_line_and_column(tmp_path, text, kw, match):
    path = tmp_path / "bad.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ValueError, match=match) as exc:
        read_measurement(path, **kw)
    assert str(exc.value).startswith(str(path))
    code, out, err = run("analyze", path, "--f0", "1", *sum((["--time", v] for v in kw.values()), []))
    assert code == 2 and out == "" and err.count("\n") == 1


def test_status_column_can_be_dropped(tmp_path):
    t, r, y = signals()
    path = tmp_path / "m.csv"
    path.write_text("t,r,y,status\n" + "".join(f"{a:.15g},{b:.15g},{c:.15g},OK\n" for a, b, c in zip(t, r, y)))
    rec = read_measurement(path, drop=["status"])
    assert rec.names == ["r", "y"]
    code, _, err = run("analyze", path, "--f0", F0, "--drop", "status")
    assert code == 0, err


def test_missing_and_v73_files(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        read_measurement(tmp_path / "none.csv")
    (tmp_path / "x.mat").write_bytes(b"garbage")
    with pytest.raises(ValueError, match="x.mat"):
        read_measurement(tmp_path / "x.mat")


# --- timing ----------------------------------------------------------------------------

def test_jitter_within_one_percent_is_put_on_the_grid(tmp_path):
    t, r, y = signals()
    rng = np.random.default_rng(1)
    tj = t + rng.uniform(-0.009, 0.009, t.size) / FS
    rec = read_measurement(write_text(tmp_path / "m.csv", "t,r,y", zip(tj, r, y), fmt="%.12g"))
    np.testing.assert_allclose(rec.t_s, t, atol=1e-3 / FS)
    np.testing.assert_allclose(rec.column("y"), y, atol=1e-9)
    assert 0.005 < rec.jitter < 0.01
    tj[100] += 0.05 / FS
    with pytest.raises(ValueError, match=r"line 102 .* 5\.\d+ % of the sample period.*accepted: 1 %"):
        read_measurement(write_text(tmp_path / "m.csv", "t,r,y", zip(tj, r, y), fmt="%.12g"))


def test_gaps_refused_or_interpolated(tmp_path):
    t, r, y = signals()
    keep = np.ones(t.size, bool)
    keep[500:503] = False
    path = write_text(tmp_path / "m.csv", "t,r,y", zip(t[keep], r[keep], y[keep]))
    with pytest.raises(ValueError, match=r"after t = 0.499 s \(line 501\): 3 samples missing"):
        read_measurement(path)
    rec = read_measurement(path, fill_gaps="interpolate")
    assert rec.gaps_filled == 3 and rec.t_s.size == t.size
    np.testing.assert_allclose(rec.column("r"), r, atol=1e-4)
    code, out, err = run("analyze", path, "--f0", F0, "--fill-gaps", "interpolate", "--json")
    assert code == 0, err and json.loads(out)["timing"]["gaps_filled"] == 3


def test_duplicates_refused_or_removed(tmp_path):
    t, r, y = signals()
    idx = np.insert(np.arange(t.size), 200, 199)
    path = write_text(tmp_path / "m.csv", "t,r,y", zip(t[idx], r[idx], y[idx]))
    with pytest.raises(ValueError, match="line 202 repeats the time stamp of line 201"):
        read_measurement(path)
    rec = read_measurement(path, dedupe=True)
    assert rec.duplicates_removed == 1
    assert_clean(rec, t, r, y)


def test_epoch_stamps(tmp_path):
    t, r, y = signals()
    path = write_text(tmp_path / "m.csv", "time,r,y", zip(1.7e9 + t, r, y), fmt="%.17g")
    rec = read_measurement(path)
    assert_clean(rec, t, r, y)
    assert any("first stamp" in n for n in rec.notes)
    code, _, err = run("analyze", path, "--f0", F0)
    assert code == 0, err


def test_long_epoch_record_at_10_khz_is_uniform(tmp_path):
    """40,000 stamps near 1.7e9 s at 10 kHz: a parsed stamp is off by up to half a float
    spacing (1.2e-7 s, 0.12 % of the period), so the median step is off by up to 0.24 % and a
    grid built from it alone drifts by whole periods within the record (it was refused as
    non-uniform at line 26769).  The stamps are uniform to within that round-off."""
    fs, n = 10_000.0, 40_000
    t = np.arange(n) / fs
    r = 0.1 * np.cos(2 * np.pi * F0 * t)
    path = write_text(tmp_path / "m.csv", "time,r,y", zip(1.7e9 + t, r, r), fmt="%.17g")
    rec = read_measurement(path)
    assert rec.fs_hz == pytest.approx(fs, rel=1e-9)
    spacing = np.spacing(1.7e9 + t[-1])
    assert rec.jitter <= spacing / (1 / fs)  # at most one float spacing, in sample periods
    np.testing.assert_allclose(rec.t_s, t, rtol=0, atol=spacing)  # the stamps carry no more
    np.testing.assert_array_equal(rec.column("r"), r)


def test_least_squares_equals_dft_on_whole_periods_and_runs_otherwise(tmp_path):
    from shaketable_lab.hosidf import cut_periods, single_sided_spectra

    t, r, y = signals()
    ls = harmonic_least_squares(y, t, f0_hz=F0, harmonics=5, t_start_s=0.5, n_periods=4)
    dft = single_sided_spectra(cut_periods(y, FS, F0, 1)[:4], 5, fs_hz=FS, f0_hz=F0, first_period=1)
    np.testing.assert_allclose(ls, dft, atol=1e-12)
    t, r, y = signals(n=10_000, f0=0.7)
    path = write_text(tmp_path / "m.csv", "t,r,y", zip(t, r, y), fmt="%.15g")
    code, out, err = run("analyze", path, "--f0", "0.7", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["estimator"] == "least-squares" and d["warnings"] == []
    assert d["harmonics"][2]["amplitude"] == pytest.approx(1e-3, rel=1e-6)
    assert d["harmonics"][2]["phase_deg"] == pytest.approx(np.degrees(0.3), abs=1e-4)
    assert d["harmonics_in_cost"] == [3]


def test_estimate_frequency():
    t = np.arange(20_000) / 1e4
    f, a, c = estimate_frequency(1.5 + 0.1 * np.sin(2 * np.pi * 0.95 * t), 1e4)
    assert f == pytest.approx(0.95, rel=1e-9) and a == pytest.approx(0.1) and c == pytest.approx(1.5)


# --- warnings --------------------------------------------------------------------------

def _record(tmp_path, t, cols, name="m.csv"):
    header = "t," + ",".join(cols)
    return write_text(tmp_path / name, header, zip(t, *cols.values()), fmt="%.15g")


def test_clean_record_has_no_warnings(tmp_path):
    t, r, y = signals()
    code, out, err = run("analyze", _record(tmp_path, t, {"r": r, "y": y}), "--f0", F0, "--json")
    d = json.loads(out)
    assert code == 0 and d["warnings"] == [] and err == ""
    for key in ("file", "f0_hz", "fs_hz", "estimator", "dc", "noise_floor", "window", "units",
                "harmonics_in_cost", "n_harmonics_in_cost", "input_dc"):
        assert key in d
    # the start is the fitted grid's, t0 + offset + n·step: equal to 0.5 s up to round-off
    assert d["window"] == {"t_start_s": pytest.approx(0.5, abs=1e-12), "periods": 5,
                           "samples": 2500, "duration_s": 2.5}


def test_drift_warning_and_detrend(tmp_path):
    t, r, y = signals()
    rng = np.random.default_rng(0)
    y = y + 2e-4 * t + rng.uniform(-1e-6, 1e-6, t.size)
    path = _record(tmp_path, t, {"r": r, "y": y})
    code, out, err = run("analyze", path, "--f0", F0, "--json")
    d = json.loads(out)
    assert code == 0 and [w["kind"] for w in d["warnings"]] == ["drift"]
    assert d["drift_m_s"] == pytest.approx(2e-4, rel=0.01) and "--detrend linear" in err
    code, out, err = run("analyze", path, "--f0", F0, "--json", "--detrend", "linear")
    d2 = json.loads(out)
    assert d2["warnings"] == [] and d2["detrended"]
    assert d2["n_harmonics_in_cost"] < d["n_harmonics_in_cost"]


def test_f0_mismatch_warning(tmp_path):
    t, r, y = signals(f0=2.01)
    code, out, err = run("analyze", _record(tmp_path, t, {"r": r, "y": y}), "--f0", F0, "--json")
    d = json.loads(out)
    assert "f0_mismatch" in [w["kind"] for w in d["warnings"]]
    assert d["f0_estimated_hz"] == pytest.approx(2.01, rel=1e-6) and "2.01 Hz" in err


def test_input_distortion_warns_but_a_dc_offset_does_not(tmp_path):
    t, r, y = signals()
    rng = np.random.default_rng(3)
    noisy = r + 0.05 + rng.normal(0, 1e-3, t.size)  # offset and noise: a clean sinusoid
    code, out, _ = run("analyze", _record(tmp_path, t, {"r": noisy, "y": y}), "--f0", F0, "--json")
    d = json.loads(out)
    assert d["warnings"] == [] and d["input_dc"] == pytest.approx(0.05, abs=1e-4)
    bent = r + 0.01 * np.cos(3 * 2 * np.pi * F0 * t)
    code, out, err = run("analyze", _record(tmp_path, t, {"r": bent, "y": y}), "--f0", F0)
    assert code == 0 and "not a clean sinusoid" in err and "warning:" in out


def test_saturation(tmp_path):
    t, r, y = signals()
    i = np.clip(20 * np.cos(2 * np.pi * F0 * t), -15, 15)
    path = _record(tmp_path, t, {"r": r, "y": y, "i": i})
    code, out, _ = run("analyze", path, "--f0", F0, "--current", "i", "--current-limit", "15",
                       "--json")
    d = json.loads(out)
    assert d["saturation_fraction"] == pytest.approx(np.mean(np.abs(i) >= 15), abs=1e-3)
    assert [w["kind"] for w in d["warnings"]] == ["saturation"]
    code, out, _ = run("analyze", path, "--f0", F0, "--current", "i", "--current-limit", "30",
                       "--json")
    assert json.loads(out)["saturation_fraction"] == 0 and json.loads(out)["warnings"] == []
    assert run("analyze", path, "--f0", F0, "--current-limit", "3")[0] == 2


@pytest.mark.parametrize("method, n", [("paper", 1), ("sum", 9), ("distortion", 9)])
def test_method_reports_the_harmonics_in_j(tmp_path, method, n):
    t, r, y = signals()
    code, out, _ = run("analyze", _record(tmp_path, t, {"r": r, "y": y}), "--f0", F0,
                       "--method", method)
    assert code == 0 and f"over {n} harmonics" in out


def test_scale(tmp_path):
    t, r, y = signals()
    path = _record(tmp_path, t, {"r": r, "y_mm": 1e3 * y})
    code, out, _ = run("analyze", path, "--f0", F0, "--output", "y_mm", "--scale", "0.001", "--json")
    assert json.loads(out)["harmonics"][2]["amplitude"] == pytest.approx(1e-3, rel=1e-6)


# --- FF from experiments ---------------------------------------------------------------

def test_ff_from_name_and_manifest(tmp_path):
    assert ff_from_name("a/run_ff_3.csv", "run_ff_{ff}.csv") == 3.0
    assert ff_from_name("x_ff2_5_r1.txt", "*ff{ff}_r*.txt") == 2.5
    with pytest.raises(ValueError, match="does not match"):
        ff_from_name("other.csv", "run_ff_{ff}.csv")
    (tmp_path / "m.csv").write_text("file,ff\na.csv,1\nb.csv,x\n")
    with pytest.raises(ValueError, match="line 3, column 'ff'"):
        read_manifest(tmp_path / "m.csv")


@pytest.fixture(scope="module")
def experiments(tmp_path_factory):
    """A folder of simulated experiments on a table whose friction (2.5 A) the model does not know."""
    from shaketable_lab import simulate
    from shaketable_lab.friction import Coulomb
    from shaketable_lab.io import write_simulation_csv

    folder = tmp_path_factory.mktemp("runs")
    for ff in (0.0, 1.0, 2.0, 3.0, 4.0, 5.0):
        res = simulate(ff_gain=ff, friction=Coulomb(2.5), periods=4, noise_m=1e-5, seed=7)
        write_simulation_csv(folder / f"run_ff_{ff:g}.csv", res)
    return folder


def test_sweep_finds_ff_within_the_bracket(experiments):
    files = sorted(experiments.glob("run_ff_*.csv"))
    ffs = [ff_from_name(f, "run_ff_{ff}.csv") for f in files]
    res = tune_from_records([read_measurement(f) for f in files], ffs, f0_hz=1.0)
    assert 2.0 <= res.ff_opt <= 3.0 and res.bracket[0] <= 2.5 <= res.bracket[1]
    assert all(res.bracket[0] < f < res.bracket[1] for f in res.next_ff) and res.next_ff
    assert all(r.tracking_column == "x" and r.tracking_rms_m > 0 for r in res.runs)
    code, out, err = run("sweep", *files, "--f0", "1", "--ff-from-name", "run_ff_{ff}.csv", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["ff_opt"] == res.ff_opt and len(d["runs"]) == 6 and d["next_ff"] == list(res.next_ff)
    assert {"file", "ff", "cost", "significant"} <= set(d["runs"][0])
    manifest = experiments / "manifest.csv"
    manifest.write_text("file,ff\n" + "".join(f"{f.name},{ff}\n" for f, ff in zip(files, ffs)))
    code, out, err = run("sweep", "--manifest", manifest, "--f0", "1")
    assert code == 0, err
    assert "FF* = " in out and "next FF to try" in out and "zero-cost band" in out


def test_sweep_errors(experiments):
    files = sorted(experiments.glob("run_ff_*.csv"))
    code, out, err = run("sweep", files[0], "--f0", "1", "--ff-from-name", "run_ff_{ff}.csv")
    assert code == 2 and "at least 2" in err and err.count("\n") == 1
    code, _, err = run("sweep", *files, "--f0", "1", "--ff-from-name", "run_{x}.csv")
    assert code == 2 and "{ff}" in err
    code, _, err = run("sweep", *files, "--f0", "1")
    assert code == 2


def test_a_nearly_whole_ratio_runs_the_least_squares_fit(tmp_path):
    """fs/f0 = 3333.33 is not whole: the DFT on P = 3333 would slip a third of a sample per period."""
    import numpy as np

    from shaketable_lab.measurements import analyze_measurement, read_measurement

    fs, f0 = 10_000.0, 3.0
    t = np.arange(int(fs * 4)) / fs
    r = 0.01 * np.sin(2 * np.pi * f0 * t)
    y = 0.98 * r + 1e-4 * np.sin(3 * 2 * np.pi * f0 * t)
    path = tmp_path / "rec.csv"
    path.write_text("t,r,y\n" + "\n".join(f"{a:.6f},{b:.9e},{c:.9e}" for a, b, c in zip(t, r, y)))
    res = analyze_measurement(read_measurement(path), f0_hz=f0)
    assert res.estimator == "least-squares"
    # no spurious even harmonic from a wrong period: H_2 stays at round-off
    amp = np.abs(res.analysis.Y)
    assert amp[2] < 1e-7
    assert amp[3] == pytest.approx(1e-4, rel=1e-3)


def test_a_decimal_comma_in_a_name_or_a_manifest_is_read_never_truncated(tmp_path):
    from shaketable_lab.measurements.sweep import ff_from_name, read_manifest

    assert ff_from_name("run_ff_1,5.csv", "run_ff_{ff}*.csv") == 1.5  # was read as 1
    assert ff_from_name("run_ff_0,5_take2.csv", "run_ff_{ff}*.csv") == 0.5
    with pytest.raises(ValueError, match="would cut a number"):
        ff_from_name("run_ff_1.5.2.csv", "run_ff_{ff}*.csv")
    manifest = tmp_path / "runs.csv"
    manifest.write_text("file;ff\na.csv;0,5\nb.csv;1,5\nc.csv;2\n", encoding="utf-8")
    assert [ff for _, ff in read_manifest(manifest)] == [0.5, 1.5, 2.0]


def _mm_files(tmp_path):
    fs, n = 1000, 5000
    t = np.arange(n) / fs
    r = 0.05 * np.sin(2 * np.pi * t)
    y = r + 2e-4 * np.sin(3 * 2 * np.pi * t)
    files = {}
    for name, header, units_row in (("row", "t,r,y", "s,mm,mm\n"), ("name", "t,ref_mm,pos_mm", ""),
                                    ("none", "t,r,y", "")):
        path = tmp_path / f"{name}.csv"
        with open(path, "w") as fh:
            fh.write(header + "\n" + units_row)
            fh.writelines(f"{t[i]:.6f},{1e3 * r[i]:.9g},{1e3 * y[i]:.9g}\n" for i in range(n))
        files[name] = path
    return files


def test_lengths_in_mm_are_converted_from_the_units_row_or_the_name(tmp_path):
    from shaketable_lab.measurements import analyze_measurement, read_measurement

    files = _mm_files(tmp_path)
    for key, cols in (("row", ("r", "y")), ("name", ("ref_mm", "pos_mm"))):
        res = analyze_measurement(read_measurement(files[key]), f0_hz=1.0, input=cols[0], output=cols[1])
        a = res.analysis
        assert a.amplitude[3] == pytest.approx(2e-4, rel=1e-6)  # metres, not mm
        assert abs(a.H[1]) == pytest.approx(1.0, rel=1e-6)
        assert abs(a.H[3]) == pytest.approx(2e-4 / 0.05 ** 3, rel=1e-5)  # H_3 = Y_3/U^3 in SI
        assert res.scaling["output"]["unit"] == "mm" and res.scaling["output"]["factor"] == 1e-3
        assert not [w for w in res.warnings if w["kind"] == "units"]


def test_a_unit_mix_up_is_warned_and_both_scales_can_be_given(tmp_path):
    from shaketable_lab.measurements import analyze_measurement, read_measurement

    m = read_measurement(_mm_files(tmp_path)["none"])
    only_output = analyze_measurement(m, f0_hz=1.0, scale=1e-3)  # H_1 = 0.001
    assert any(w["kind"] == "units" and "|H_1| = 0.001" in w["message"] for w in only_output.warnings)
    no_unit = analyze_measurement(m, f0_hz=1.0)  # nothing says mm: read as it is, and said so
    assert no_unit.scaling["input"] == {"column": "r", "unit": None, "factor": 1.0, "from": "none"}
    both = analyze_measurement(m, f0_hz=1.0, input_scale=1e-3, output_scale=1e-3)
    assert abs(both.analysis.H[3]) == pytest.approx(2e-4 / 0.05 ** 3, rel=1e-5)
    assert not [w for w in both.warnings if w["kind"] == "units"]
    with pytest.raises(ValueError, match="give one of scale and output_scale"):
        analyze_measurement(m, f0_hz=1.0, scale=1e-3, output_scale=1e-3)


def _settling_record(tmp_path, name, tau_s, duration_s=30.0, seed=1):
    from shaketable_lab import simulate

    run = simulate(duration_s=duration_s, noise_m=1e-5, seed=seed)
    y = run.y + (1e-3 * np.exp(-run.t / tau_s) if tau_s else 0.0)
    path = tmp_path / f"{name}.csv"
    np.savetxt(path, np.column_stack([run.t, run.r, y]), delimiter=",", header="t,r,y",
               comments="", fmt="%.10g")
    return path


def test_a_settling_output_is_not_steady_and_the_suggested_skip_settles_it(tmp_path):
    """A 1 mm offset decaying with tau = 1.5 s halves J and makes every harmonic significant
    when analysed from the second period; the warning's suggested skip gives the clean J."""
    from shaketable_lab.measurements import analyze_measurement, read_measurement

    clean_record = read_measurement(_settling_record(tmp_path, "clean", None))
    clean = analyze_measurement(clean_record, f0_hz=1.0)
    m = read_measurement(_settling_record(tmp_path, "settling", 1.5))
    first = analyze_measurement(m, f0_hz=1.0)
    assert abs(first.cost / clean.cost - 1) > 0.2  # the confident wrong number this check exists for
    warned = [w["message"] for w in first.warnings if w["kind"] == "not_steady"]
    assert warned, first.warnings
    skip = int(re.search(r"--skip-periods (\d+)", warned[0]).group(1))
    settled = analyze_measurement(m, f0_hz=1.0, skip_periods=skip)
    clean_same = analyze_measurement(clean_record, f0_hz=1.0, skip_periods=skip)
    assert not [w for w in settled.warnings if w["kind"] == "not_steady"]
    assert settled.cost == pytest.approx(clean_same.cost, rel=0.01)
    assert settled.in_cost == clean_same.in_cost


def test_a_record_too_short_to_settle_says_so(tmp_path):
    from shaketable_lab.measurements import analyze_measurement, read_measurement

    m = read_measurement(_settling_record(tmp_path, "short", 1.5, duration_s=12.0))
    res = analyze_measurement(m, f0_hz=1.0)
    assert any(w["kind"] == "not_steady" and "too short" in w["message"] for w in res.warnings)


def test_steady_records_raise_no_steady_state_warning(tmp_path):
    """False alarms: none over 12 steady records (the threshold sits above the largest
    distance measured on 280, see STEADY_RATIO)."""
    from shaketable_lab.measurements import analyze_measurement, read_measurement

    for seed in range(12):
        path = _settling_record(tmp_path, f"steady{seed}", None, duration_s=12.0, seed=100 + seed)
        res = analyze_measurement(read_measurement(path), f0_hz=1.0)
        assert not [w for w in res.warnings if w["kind"] == "not_steady"], seed


def _motion_records(seed, moving):
    """One 10-period record at 1 kHz: a 2 cm reference and a stage that follows it (with 1 µm
    of uniform encoder noise and a small third harmonic) or one that never moves (the noise only)."""
    rng = np.random.default_rng(seed)
    t = np.arange(10_000) / 1000.0
    r = 0.02 * np.sin(2 * np.pi * t)
    noise = rng.uniform(-1e-6, 1e-6, t.size)
    y = (0.98 * r + 2e-4 * np.sin(3 * 2 * np.pi * t) + noise) if moving else noise
    return Measurement(t, {"r": r, "y": y}, 1000.0, f"seed{seed}.csv")


def test_a_stage_that_never_moves_is_refused_and_one_that_moves_is_not():
    """Over 100 seeds each: no record of a stage that never moves gives a number (false
    acceptance 0/100; the issue's case passed the F-test on 9 of 300 seeds, as a 5 % test must),
    and no record of a moving stage is refused (false refusal 0/100). The refusal rests on
    |Y_1| < 10⁻³ |U_1|, not on the F-test: here the ratio is about 5·10⁻⁵ against 0.98."""
    refused = accepted = 0
    for seed in range(100):
        with pytest.raises(ValueError, match="the stage does not move") as info:
            analyze_measurement(_motion_records(seed, moving=False), f0_hz=1.0)
        refused += 1
        assert f"seed{seed}.csv" in str(info.value)
        res = analyze_measurement(_motion_records(seed, moving=True), f0_hz=1.0)
        accepted += 1
        assert res.analysis.amplitude[1] == pytest.approx(0.98 * 0.02, rel=1e-3)
    assert (refused, accepted) == (100, 100)


def test_a_sweep_with_a_record_that_never_moves_names_it(tmp_path):
    """A still record beside real ones must not become FF* (it made FF* = 5 A, band [5, 5])."""
    records = [_motion_records(s, moving=True) for s in range(3)] + [_motion_records(9, False)]
    with pytest.raises(ValueError, match="seed9.csv: the output column 'y' hardly moves"):
        tune_from_records(records, [0.0, 1.0, 2.0, 5.0], f0_hz=1.0)


def test_a_sweep_whose_cost_does_not_depend_on_ff_says_so():
    """Four identical records at FF 0–3 gave "FF* = 0 A, next FF to try: 0.5"."""
    same = _motion_records(4, moving=True)
    with pytest.raises(ValueError, match="the cost is the same at every FF"):
        tune_from_records([same] * 4, [0.0, 1.0, 2.0, 3.0], f0_hz=1.0)


# ---------------------------------------------------------------------------------------------
# FF values out of range in a manifest or given to tune_from_records


@pytest.mark.parametrize("value", ["-1", "inf", "2e9"])
def test_read_manifest_out_of_range_ff(tmp_path, value):
    m = tmp_path / "m.csv"
    m.write_text(f"file,ff\na.csv,1\nb.csv,{value}\n")
    with pytest.raises(ValueError, match="line 3, column 'ff'"):
        read_manifest(m)


def test_tune_from_records_refuses_non_finite_ff():
    with pytest.raises(ValueError, match=r"ff_values\[1\]"):
        tune_from_records([object(), object()], [1.0, float("nan")], f0_hz=1.0)


def _gap_file(tmp_path, gap_s, name="gap.csv"):
    """A 10 s, 1 kHz record of a 1 Hz reference and a tracking stage, with gap_s missing from 4 s."""
    t = np.arange(10_000) / 1000.0
    r = 0.02 * np.sin(2 * np.pi * t)
    y = 0.98 * r + 2e-4 * np.sin(6 * np.pi * t)
    keep = (t < 4.0) | (t >= 4.0 + gap_s - 1e-9)
    path = tmp_path / name
    path.write_text("t,r,y\n" + "".join(f"{a:.3f},{float(b)!r},{float(c)!r}\n"
                                        for a, b, c in zip(t[keep], r[keep], y[keep])))
    return path, int(round(gap_s * 1000))


def test_a_filled_gap_longer_than_max_gap_is_refused_and_a_short_one_reported(tmp_path):
    """A 2 s gap bridged by a straight line left |Y_k| 18-20 % low with no warning."""
    long_gap, _ = _gap_file(tmp_path, 2.0)
    code, out, err = run("analyze", long_gap, "--f0", "1", "--fill-gaps", "interpolate")
    assert code == 2 and "longest gap filled by interpolation is 2000 samples" in err
    assert "beyond --max-gap = 0.01 periods" in err
    short, _ = _gap_file(tmp_path, 0.005, "short.csv")  # 5 samples: 0.5 % of a period
    code, out, err = run("analyze", short, "--f0", "1", "--fill-gaps", "interpolate", "--json")
    d = json.loads(out)
    assert code == 0 and d["timing"]["gaps_filled"] == 5 and d["timing"]["longest_gap_samples"] == 5
    assert d["harmonics"][0]["amplitude"] == pytest.approx(0.98 * 0.02, rel=1e-3)


def test_a_distorted_input_names_the_filled_gap_not_a_wrong_f0(tmp_path):
    """The filled 2 s gap made the input 53 % off its sine and f0_mismatch advised --f0 1.00003."""
    path, _ = _gap_file(tmp_path, 2.0)
    code, out, err = run("analyze", path, "--f0", "1", "--fill-gaps", "interpolate",
                         "--max-gap", "3", "--json")
    kinds = [w["kind"] for w in json.loads(out)["warnings"]]
    assert code == 0 and "input_not_sinusoid" in kinds and "f0_mismatch" not in kinds
    assert "2000 of its samples were filled by interpolation" in err


def test_without_a_current_limit_a_clean_record_has_no_saturation_warning(tmp_path):
    """max|i| was taken as the limit, so every clean record "sat at the limit" in a few samples."""
    t, r, y = signals()
    i = 3.0 * np.cos(2 * np.pi * F0 * t)
    path = _record(tmp_path, t, {"r": r, "y": y, "i": i})
    code, out, _ = run("analyze", path, "--f0", F0, "--current", "i", "--json")
    d = json.loads(out)
    assert code == 0 and d["warnings"] == [] and d["saturation_fraction"] is None
    assert run("analyze", path, "--f0", F0, "--current", "nope")[0] == 2  # a wrong name still fails


def test_a_manifest_with_an_extra_field_or_latin_1_names_is_read_or_refused_by_line(tmp_path):
    """An extra field raised AttributeError; a Latin-1 manifest a decode error without its name."""
    extra = tmp_path / "extra.csv"
    extra.write_text("file,ff\nrun_a.csv,0\nrun_b.csv,1,oops\n")
    with pytest.raises(ValueError, match=r"extra.csv: line 3 has 3 fields, the header 2"):
        read_manifest(extra)
    latin = tmp_path / "latin.csv"
    latin.write_bytes("file;ff\nmessung_ä.csv;1,5\n".encode("latin-1"))
    [(name, ff)] = read_manifest(latin)
    assert name.endswith("messung_ä.csv") and ff == 1.5


def test_a_sweep_with_a_zero_cost_band_takes_its_middle():
    """FF* is the middle of the band of gains whose records show no significant harmonic
    (J = 0), not the first gain of it: noise-free runs at 0, 1 and 4 A keep a third harmonic,
    those at 2 and 3 A have none, so the band is [2, 3] A and FF* = 2.5 A. (With noise a clean
    run's nine higher bins are each flagged by a 5 % test: J = 0 is then a matter of chance.)"""
    def record(ff, harmonic_m, seed):
        t = np.arange(10_000) / 1000.0
        r = 0.02 * np.sin(2 * np.pi * t)
        y = 0.98 * r + harmonic_m * np.sin(3 * 2 * np.pi * t + 0.1 * seed)
        return Measurement(t, {"r": r, "y": y}, 1000.0, f"ff{ff}.csv")

    gains = [0.0, 1.0, 2.0, 3.0, 4.0]
    third = {0.0: 2e-4, 1.0: 1e-4, 2.0: 0.0, 3.0: 0.0, 4.0: 1e-4}
    res = tune_from_records([record(f, third[f], k) for k, f in enumerate(gains)], gains, f0_hz=1.0)
    assert [run.cost == 0.0 for run in res.runs] == [False, False, True, True, False]
    assert res.band == (2.0, 3.0) and res.ff_opt == 2.5
    # next: halve the steps on either side of the band, and its middle (not yet measured)
    assert res.bracket == (1.0, 4.0) and res.next_ff == (1.5, 2.5, 3.5)


def test_a_sweep_whose_best_gain_is_its_last_steps_one_grid_step_beyond():
    """J falling all the way to the largest gain measured: FF* is that gain, and the next gain to
    try lies one step beyond it (the optimum may be outside the range), besides the half step."""
    def record(ff, harmonic_m):
        t = np.arange(10_000) / 1000.0
        r = 0.02 * np.sin(2 * np.pi * t)
        y = 0.98 * r + harmonic_m * np.sin(3 * 2 * np.pi * t)
        return Measurement(t, {"r": r, "y": y}, 1000.0, f"ff{ff}.csv")

    gains = [0.0, 0.5, 1.0]
    res = tune_from_records([record(f, 3e-4 * (1.5 - f)) for f in gains], gains, f0_hz=1.0)
    assert res.band is None and res.ff_opt == 1.0
    assert res.next_ff == (0.75, 1.5)


def test_input_distortion_is_judged_beyond_the_noise_the_differences_estimate():
    """The input's white noise is estimated from first differences (their MAD over sqrt(2)): a
    third harmonic of 2 % of the sine's RMS under noise of 3 % is named a distortion (limit 1 %),
    and the same noise alone is not. An estimate off by sqrt(2) either way hides one or the other."""
    rng = np.random.default_rng(20261222)
    t = np.arange(20_000) / FS
    a = 0.1
    sine = a * np.cos(2 * np.pi * F0 * t)
    noise = rng.normal(0.0, 0.03 * a / np.sqrt(2), t.size)  # RMS: 3 % of the sine's
    third = 0.02 * a * np.cos(3 * 2 * np.pi * F0 * t)       # RMS: 2 % of the sine's
    y = 0.5 * sine + 1e-3 * np.cos(3 * 2 * np.pi * F0 * t + 0.3)

    def kinds(u):
        res = analyze_measurement(Measurement(t, {"r": u, "y": y}, FS, "synthetic"), f0_hz=F0)
        return {w["kind"]: w["message"] for w in res.warnings}

    assert "input_not_sinusoid" not in kinds(sine + noise)
    found = kinds(sine + third + noise)
    assert "input_not_sinusoid" in found
    shown = float(re.search(r"by ([\d.]+) %", found["input_not_sinusoid"]).group(1))
    assert shown == pytest.approx(2.0, rel=0.1)  # the distortion, with the noise taken out


def test_a_sweep_can_leave_out_a_damaged_file_and_says_which(experiments, tmp_path):
    """--skip-unreadable: a run cut short by a crash (a NUL-filled tail) is left out with a
    warning naming it, the sweep over the others gives the same FF* as without that run; without
    the option the sweep stops at it, and with fewer than 2 readable records it stops anyway."""
    import shutil

    files = sorted(experiments.glob("run_ff_*.csv"))
    for f in files:
        shutil.copy(f, tmp_path / f.name)
    damaged = tmp_path / "run_ff_5.csv"
    damaged.write_bytes(damaged.read_bytes()[:50_000] + b"\x00" * 4096)
    rest = sorted(tmp_path.glob("run_ff_[0-4].csv"))
    ffs = [ff_from_name(f, "run_ff_{ff}.csv") for f in rest]
    expected = tune_from_records([read_measurement(f) for f in rest], ffs, f0_hz=1.0)
    args = ("sweep", *sorted(tmp_path.glob("run_ff_*.csv")), "--f0", "1",
            "--ff-from-name", "run_ff_{ff}.csv")
    code, out, err = run(*args)
    assert code == 2 and "run_ff_5.csv" in err and "NUL" in err
    code, out, err = run(*args, "--skip-unreadable", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["ff_opt"] == expected.ff_opt and len(d["runs"]) == 5
    assert [s["file"] for s in d["skipped"]] == [str(damaged)] and d["skipped"][0]["ff"] == 5.0
    assert err.count("left out (--skip-unreadable)") == 1 and "run_ff_5.csv" in err
    code, out, err = run(*args, "--skip-unreadable")
    assert code == 0 and f"left out: {damaged} (FF 5 A): cannot be read" in out
    code, out, err = run("sweep", damaged, files[0], "--f0", "1", "--ff-from-name",
                         "run_ff_{ff}.csv", "--skip-unreadable")
    assert code == 2 and "fewer than 2 records are left" in err


def test_a_tab_manifest_with_decimal_commas_is_read(tmp_path):
    (tmp_path / "m.tsv").write_text("file\tff\na.csv\t1,5\nb.csv\t2\n")
    pairs = read_manifest(tmp_path / "m.tsv")
    assert [(p.name if hasattr(p, "name") else str(p).rsplit("/", 1)[-1], ff) for p, ff in pairs] \
        == [("a.csv", 1.5), ("b.csv", 2.0)]


def test_a_zero_scale_is_refused_by_its_name():
    t = np.arange(3000) / 1000.0
    r = np.sin(2 * np.pi * t)
    with pytest.raises(ValueError, match="^scale must not be 0$"):
        analyze_measurement(Measurement(t, {"r": r, "y": r}, 1000.0, "m"), f0_hz=1.0, scale=0.0)
