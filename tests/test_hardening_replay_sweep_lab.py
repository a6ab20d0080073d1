"""Hardening of replay, experiment, sweep, reproduce and the lab model (adversarial findings).

Each bad input is refused before anything is computed or allocated: on the command line
with one line on standard error and exit status 2 naming the option; in the library with a
ValueError/TypeError naming the parameter.
"""

import io
import os

import pytest

from shaketable_lab import _validate
from shaketable_lab.cli import _Interrupted, main
from shaketable_lab.earthquakes import MAX_COMMAND_M, MIN_COMMAND_M, CommandLimits, table_command
from shaketable_lab.earthquakes.ground_motion import MAX_PGA_G, el_centro_1940, kanai_tajimi
from shaketable_lab.measurements import ff_from_name, read_manifest, tune_from_records
from shaketable_lab.widgets.model import LabModel, LabSettings


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), out=out, err=err)
    return code, out.getvalue(), err.getvalue()


def refused(*argv):
    """Run, check the bad-input promise, and return the one error line."""
    code, out, err = run(*argv)
    assert code == 2, (code, err)
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("shaketable-lab: error: "), err
    assert "Traceback" not in err and "warning" not in err
    return lines[0]


# 1. sizes estimated before allocating ------------------------------------------------------------

def test_replay_tiny_time_scale_refused_by_the_memory_budget(monkeypatch):
    monkeypatch.setenv(_validate.MEMORY_ENV, "1G")
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--time-scale", "1e-9")
    assert "--time-scale" in line and "--fs" in line
    assert "TiB" in line and "budget of 1 GiB" in line


def test_table_command_tiny_time_scale_names_time_scale(monkeypatch):
    monkeypatch.setenv(_validate.MEMORY_ENV, "1G")
    with pytest.raises(ValueError, match="memory") as info:
        table_command(el_centro_1940(), fs_hz=1000.0, time_scale=1e-9)
    assert info.value.parameters[0] == "time_scale"


def test_replay_huge_time_scale_names_the_options_and_the_estimate():
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--time-scale", "1e9")
    assert "--fs" in line and "--time-scale" in line
    assert "fs_hz" not in line and "time_scale" not in line
    assert "3.12e+13 samples" in line and "TiB per signal" in line


# 2. physical ranges ------------------------------------------------------------------------------

def test_replay_scale_beyond_a_km_command_refused():
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--scale", "1e300")
    assert "--scale" in line and "1 km" in line


def test_replay_pga_beyond_range_refused():
    line = refused("replay", "--fs", "1000", "--synthetic", "kanai-tajimi", "--pga", "1e300")
    assert "--pga" in line and f"{MAX_PGA_G:g} g" in line


def test_library_scale_and_pga_ranges():
    with pytest.raises(ValueError) as info:
        table_command(el_centro_1940(), fs_hz=1000.0, scale=1e300)
    assert info.value.parameters == ("scale",)
    with pytest.raises(ValueError, match="pga_g"):
        kanai_tajimi(pga_g=1e300)
    assert kanai_tajimi(pga_g=MAX_PGA_G, duration_s=2.0).pga_g == pytest.approx(MAX_PGA_G)


# 3. a command too small to represent -------------------------------------------------------------

def test_replay_tiny_stroke_refused():
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--stroke", "1e-300",
                   "--fit-stroke")
    assert "--stroke" in line and "1e-09" in line


def test_replay_tiny_scale_refused_not_reported_as_perfect():
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--scale", "1e-300")
    assert "--scale" in line and "1 nm" in line


def test_stroke_range_in_the_library():
    for bad in (1e-300, MIN_COMMAND_M / 2, MAX_COMMAND_M * 2):
        with pytest.raises(ValueError, match="stroke_m"):
            CommandLimits(stroke_m=bad)
    assert CommandLimits(stroke_m=MIN_COMMAND_M).stroke_m == MIN_COMMAND_M


# 4. experiment names only its own options --------------------------------------------------------

def test_experiment_f0_beyond_the_table_rate_names_f0_not_fs():
    line = refused("experiment", "--mystery", "1", "--periods", "3", "--f0", "1e9")
    assert "--f0" in line and "--fs" not in line


def test_experiment_memory_message_names_no_fs():
    line = refused("experiment", "--mystery", "1", "--periods", "1000000000")
    assert "--periods" in line and "--fs" not in line and "fs_hz" not in line


def test_experiment_non_whole_ratio_names_f0():
    line = refused("experiment", "--mystery", "1", "--f0", "3000")
    assert "--f0" in line and "--fs" not in line


# 5. sweep: FF values and the manifest path -------------------------------------------------------

def test_sweep_manifest_nan_ff_refused_naming_row_and_column(tmp_path):
    m = tmp_path / "m.csv"
    m.write_text("file,ff\ngood.csv,nan\nepoch.csv,2\n")
    line = refused("sweep", "--f0", "1", "--manifest", str(m))
    assert "line 2" in line and "column 'ff'" in line and "nan" in line


@pytest.mark.parametrize("value", ["-1", "inf", "2e9"])
def test_read_manifest_out_of_range_ff(tmp_path, value):
    m = tmp_path / "m.csv"
    m.write_text(f"file,ff\na.csv,1\nb.csv,{value}\n")
    with pytest.raises(ValueError, match="line 3, column 'ff'"):
        read_manifest(m)


def test_sweep_ff_from_name_out_of_range(tmp_path):
    big, good = tmp_path / "run_ff_1e300.csv", tmp_path / "run_ff_2.csv"
    big.write_text(""), good.write_text("")
    line = refused("sweep", "--f0", "1", "--ff-from-name", "run_ff_{ff}.csv", str(big), str(good))
    assert "run_ff_1e300.csv" in line and "[0, 1e+09] A" in line and "1e+300 A" in line
    digits = "5" * 200
    with pytest.raises(ValueError, match="in the name") as info:
        ff_from_name(f"run_ff_{digits}.csv", "run_ff_{ff}.csv")
    assert len(str(info.value)) < 400  # the 200 digits are shortened, not echoed


def test_tune_from_records_refuses_non_finite_ff():
    with pytest.raises(ValueError, match=r"ff_values\[1\]"):
        tune_from_records([object(), object()], [1.0, float("nan")], f0_hz=1.0)


def test_sweep_manifest_folder_and_device(tmp_path):
    line = refused("sweep", "--f0", "1", "--manifest", str(tmp_path))
    assert "a folder" in line and "no such file" not in line
    if os.path.exists("/dev/null"):
        line = refused("sweep", "--f0", "1", "--manifest", "/dev/null")
        assert "a device" in line


# 6. reproduce --out: an interrupted run leaves no empty folder it created -----------------------

@pytest.mark.parametrize("stop, code", [(KeyboardInterrupt, 130), (_Interrupted(15), 143)])
@pytest.mark.parametrize("existing", [False, True])
def test_reproduce_interrupted_removes_the_folder_it_created(tmp_path, monkeypatch, stop, code,
                                                             existing):
    import shaketable_lab.figures as figures
    import shaketable_lab.reproduction as reproduction

    def stopped(folder, cmp):
        assert os.path.isdir(folder)
        raise stop
        yield  # pragma: no cover

    monkeypatch.setattr(reproduction, "reproduce", lambda: ([], None))
    monkeypatch.setattr(reproduction, "ff_conventions", lambda: [])
    monkeypatch.setattr(figures, "save_paper_figures", stopped)
    target = tmp_path / "figs" / "inner"
    if existing:
        target.mkdir(parents=True)
    got, out, err = run("reproduce", "--out", str(target))
    assert got == code and len(err.splitlines()) == 1
    if existing:  # a folder the user had stays
        assert target.is_dir() and list(target.iterdir()) == []
    else:  # both folders this run created are gone, the parent it did not create stays
        assert not (tmp_path / "figs").exists() and tmp_path.is_dir()


# 7. the lab model validates in set -----------------------------------------------------------------

@pytest.mark.parametrize("change, name", [
    ({"ff_max": 1e300}, "ff_max"),
    ({"amplitude_m": 1e300}, "amplitude_m"),
    ({"periods": 10**9}, "periods"),
    ({"f0_hz": 1e-5}, "f0_hz"),
    ({"curve_points": 10**7}, "curve_points"),
])
def test_lab_model_set_refuses_by_name(monkeypatch, change, name):
    monkeypatch.setenv(_validate.MEMORY_ENV, "2G")
    model = LabModel()
    before = model.settings
    with pytest.raises(ValueError) as info:
        model.set(**change)
    assert info.value.parameters[0] == name
    assert "ff_gains" not in str(info.value)
    assert model.settings == before


def test_lab_model_defaults_still_pass(monkeypatch):
    monkeypatch.setenv(_validate.MEMORY_ENV, "2G")
    assert LabModel().set(ff_max=1e9, amplitude_m=1000.0) == LabSettings(ff_max=1e9,
                                                                          amplitude_m=1000.0)
