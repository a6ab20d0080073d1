"""The command line, in-process (fast) and once as a real subprocess.

Bad input to ``replay``, ``experiment`` and ``sweep`` is refused before anything is computed or
allocated, with one line on standard error and exit status 2 naming the option (never the
library's parameter name).
"""

import io
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from shaketable_lab import _validate, cli
from shaketable_lab.cli import main
from shaketable_lab.earthquakes.ground_motion import MAX_PGA_G
from shaketable_lab.measurements import ff_from_name
from shaketable_lab.tuning import COST_METHODS


def run(*argv, out=None):
    """Run the command line in-process: (status, standard output, standard error)."""
    out = io.StringIO() if out is None else out
    err = io.StringIO()
    code = main(list(argv), out=out, err=err)
    return code, (out.getvalue() if isinstance(out, io.StringIO) else None), err.getvalue()


def test_simulate_json_and_csv(tmp_path):
    csv = tmp_path / "s.csv"
    code, out, err = run("simulate", "--friction", "2", "--ff", "1", "--periods", "3",
                         "--noise", "1e-5", "--seed", "4", "--csv", str(csv), "--json")
    assert code == 0, err
    s = json.loads(out)
    for key in ("K_f", "K_P", "K_D", "rms_error", "max_error", "ff_gain", "noise_m", "seed", "fs_hz"):
        assert key in s
    assert s["K_P"] == pytest.approx(4700.4, abs=0.05)
    assert csv.read_text().splitlines()[0] == "t,r,x,y,i"
    assert len(csv.read_text().splitlines()) == 30_001


def test_simulate_plain_text():
    code, out, _ = run("simulate", "--periods", "2")
    assert code == 0 and "K_P = 4700.4" in out and "RMS" in out


def test_analyze_reads_simulate_output(tmp_path):
    csv = tmp_path / "s.csv"
    assert run("simulate", "--periods", "4", "--noise", "1e-5", "--csv", str(csv))[0] == 0
    code, out, err = run("analyze", str(csv), "--f0", "1", "--harmonics", "7", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["periods"] == 3 and d["fs"] == pytest.approx(10_000.0)
    assert [h["k"] for h in d["harmonics"]] == list(range(1, 8))
    h3 = d["harmonics"][2]
    assert h3["significant"] and h3["amplitude"] > 1e-4
    assert set(h3) == {"k", "amplitude", "phase_deg", "H_magnitude", "H_phase_deg", "snr", "significant",
                       "relative", "dbc", "in_cost"}
    assert h3["relative"] == pytest.approx(h3["amplitude"] / d["harmonics"][0]["amplitude"])
    assert d["cost"] > 0
    code, out, _ = run("analyze", str(csv), "--f0", "1")
    assert code == 0 and "cost J" in out


def test_analyze_warns_for_a_non_sinusoidal_input(tmp_path):
    csv = tmp_path / "s.csv"
    run("simulate", "--periods", "3", "--csv", str(csv))
    code, _, err = run("analyze", str(csv), "--f0", "1", "--input", "i")
    assert code == 0 and "warning" in err and "not a clean sinusoid" in err


def test_tune_json():
    code, out, err = run("tune", "--ff-max", "6", "--periods", "4", "--noise", "1e-5", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["ff_opt"] == pytest.approx(2.0, rel=0.05)
    assert len(d["ff_grid"]) == len(d["cost"]) and d["cost_uncompensated"] > d["cost_opt"]


def test_reproduce_writes_figures(tmp_path):
    code, out, err = run("reproduce", "--out", str(tmp_path / "figs"), "--json")
    assert code == 0, err
    d = json.loads(out)
    assert any(r["quantity"] == "FF*" and r["status"] == "not reproduced" for r in d["rows"])
    names = sorted(p.name for p in (tmp_path / "figs").iterdir())
    assert names == [f"fig{n}_{s}.png" for n, s in zip(range(1, 7), [
        "hosidf_fft", "tuning_flowchart", "shake_table", "block_diagram", "harmonics", "time_response"])]


@pytest.mark.parametrize("argv, match", [
    (["simulate", "--friction", "-1"], "--friction"),
    (["simulate", "--ff", "nan"], "--ff"),
    (["simulate", "--fs", "100"], "too low"),
    (["simulate", "--fs", "10000.5"], "whole multiple"),
    (["simulate", "--fs", "1.5"], "twice"),
    (["simulate", "--periods", "0"], "--periods"),
    (["simulate", "--amplitude", "0"], "--amplitude"),
    (["simulate", "--noise", "-1"], "--noise"),
    (["simulate", "--fs", "abc"], "invalid float"),
    (["simulate", "--bogus"], "unrecognized"),
    (["tune", "--ff-min", "5", "--ff-max", "1"], "--ff-max must exceed --ff-min = 5"),
    (["analyze", "missing.csv", "--f0", "1"], "no such file"),
    (["analyze", "x.csv"], "--f0"),
    (["frobnicate"], "invalid choice"),
])
def test_bad_input_one_line_exit_2(argv, match, tmp_path):
    code, out, err = run(*argv)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and match in err


def _write(tmp_path, text):
    p = tmp_path / "m.csv"
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize("text, extra, match", [
    ("t,r,y\n" + "".join(f"{k / 100},{k},{k}\n" for k in range(300)), ["--input", "q"], "no column 'q'"),
    ("1,2,3\n4,5,6\n", [], "header"),
    ("t,r,y\n0,1,a\n0.01,2,3\n0.02,1,1\n", [], "not a number"),
    ("t,r,y\n0,1,nan\n0.01,2,3\n0.02,1,1\n", [], "NaN"),
    ("t,r,y\n0,1,1\n0.02,2,3\n0.01,1,1\n", [], "increase"),
    ("t,r,y\n" + "".join(f"{k / 100},{k},{k}\n" for k in range(150)), [], "at least 2"),
    ("t,r,y\n" + "".join(f"{k / 100},{k},{k}\n" for k in range(300)), ["--eta", "1.2"], "--eta"),
    ("t,r,y\n" + "".join(f"{k / 100},{k},{k}\n" for k in range(300)), ["--harmonics", "60"], "Nyquist"),
])
def test_analyze_bad_files(tmp_path, text, extra, match):
    path = _write(tmp_path, text)
    code, out, err = run("analyze", path, "--f0", "1", *extra)
    assert code == 2 and out == "" and match in err and err.count("\n") == 1


def test_analyze_bad_f0(tmp_path):
    path = _write(tmp_path, "t,r,y\n" + "".join(f"{k / 100},{k},{k}\n" for k in range(300)))
    # fs/f0 = 333.3 is analysed by the least-squares fit now; 3 s hold under 2 periods of 0.3 Hz
    for f0, match in (("0", "--f0"), ("-1", "--f0"), ("0.3", "at least 2"), ("60", "Nyquist")):
        code, _, err = run("analyze", path, "--f0", f0)
        assert code == 2 and match in err


def test_no_file_written_on_error(tmp_path):
    csv = tmp_path / "never.csv"
    code, _, _ = run("simulate", "--fs", "100", "--csv", str(csv))
    assert code == 2 and not csv.exists()


def test_console_script_and_module_entry_points(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "shaketable_lab", "simulate", "--periods", "1",
                           "--json"], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "K_f" in json.loads(proc.stdout)
    proc = subprocess.run([sys.executable, "-m", "shaketable_lab", "simulate", "--noise", "-2"],
                          capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1


def test_progress_bar_only_on_a_terminal_after_a_second():
    from shaketable_lab.cli.output import ProgressBar

    class Tty(io.StringIO):
        def isatty(self):
            return True

    quiet = ProgressBar(io.StringIO())
    quiet.start -= 5
    quiet(3, 10)
    quiet.close()
    assert quiet.stream.getvalue() == ""
    tty = Tty()
    bar = ProgressBar(tty)
    bar(1, 10)  # within the first second: nothing
    assert tty.getvalue() == ""
    bar.start -= 5
    bar(5, 10)
    bar.close()
    assert "5/10 runs" in tty.getvalue() and tty.getvalue().endswith("\n")


def test_analyze_phases_are_relative_to_t_zero_of_the_file(tmp_path):
    import numpy as np

    fs = 100.0
    t = 0.25 + np.arange(500) / fs  # the record starts at t = 0.25 s
    r = np.cos(2 * np.pi * t)
    y = r + 0.01 * np.cos(2 * np.pi * 3 * t + 0.5)
    path = tmp_path / "m.csv"
    path.write_text("t,r,y\n" + "".join(f"{a:.17g},{b:.17g},{c:.17g}\n" for a, b, c in zip(t, r, y)))
    code, out, err = run("analyze", str(path), "--f0", "1", "--harmonics", "5", "--json")
    assert code == 0, err
    h = json.loads(out)["harmonics"]
    assert h[0]["phase_deg"] == pytest.approx(0.0, abs=1e-6)
    assert h[2]["phase_deg"] == pytest.approx(np.degrees(0.5), abs=1e-6)


def test_table_stii_refuses_the_papers_amplitude_and_writes_nothing(tmp_path):
    csv = tmp_path / "never.csv"
    code, out, err = run("simulate", "--table", "stii", "--csv", str(csv))
    assert code == 2 and out == "" and not csv.exists()
    assert err.count("\n") == 1 and "position peak 0.1 m exceeds the stroke ±0.0762 m" in err


def test_table_stii_json_reports_the_real_table():
    code, out, err = run("simulate", "--table", "stii", "--amplitude", "0.05", "--periods", "2",
                         "--json")
    assert code == 0, err
    s = json.loads(out)
    assert s["table"] == "stii" and s["current_limit_a"] == 15.0
    assert s["encoder_resolution_m"] == pytest.approx(0.0127 / 8192)
    assert s["limits"]["stroke_m"] == 0.0762 and 0 < s["current_clipped_fraction"] < 0.01
    code, out, _ = run("simulate", "--table", "stii", "--amplitude", "0.05", "--periods", "2")
    assert code == 0 and "table stii" in out and "current limit ±15 A reached" in out


def test_each_real_table_option_alone(tmp_path):
    import numpy as np

    from shaketable_lab.measurements import read_measurement

    csv = tmp_path / "q.csv"
    code, out, err = run("simulate", "--encoder-counts", "1024", "--periods", "2", "--csv", str(csv))
    assert code == 0, err
    y = read_measurement(csv).column("y")
    np.testing.assert_allclose(y / (0.0127 / 1024), np.round(y / (0.0127 / 1024)), atol=1e-6)
    assert "encoder: position rounded to 12.4 µm" in out
    code, out, _ = run("simulate", "--current-limit", "4", "--periods", "2")
    assert code == 0 and "current limit ±4 A reached: clipped in" in out
    code, out, _ = run("simulate", "--current-limit", "100", "--periods", "2", "--json")
    assert json.loads(out)["current_clipped_fraction"] == 0.0
    code, out, _ = run("simulate", "--delay-samples", "10", "--periods", "2")
    assert code == 0 and "computation delay: 10 samples (1 ms)" in out
    code, out, _ = run("simulate", "--periods", "2")
    assert "current limit" not in out and "encoder" not in out and "delay" not in out


def test_lugre_friction_options():
    code, out, err = run("simulate", "--friction-model", "lugre", "--friction", "1.5", "--static",
                         "2", "--stribeck-velocity", "2e-3", "--sigma0", "1e5", "--sigma1", "200",
                         "--viscous", "0.3", "--periods", "2", "--json")
    assert code == 0, err
    assert json.loads(out)["friction"] == ("LuGre(F_c = 1.5 A, F_s = 2 A, v_s = 0.002 m/s, "
                                           "σ0 = 100000 A/m, σ1 = 200 A·s/m, σ2 = 0.3 A·s/m)")
    code, out, _ = run("simulate", "--friction-model", "lugre", "--periods", "2", "--json")
    assert json.loads(out)["friction"] == ("LuGre(F_c = 2 A, F_s = 3 A, v_s = 0.001 m/s, "
                                           "σ0 = 200000 A/m, σ1 = 300 A·s/m, σ2 = 0.5 A·s/m)")
    code, out, _ = run("simulate", "--friction-model", "stribeck", "--periods", "2", "--json")
    assert "v_s = 0.005 m/s" in json.loads(out)["friction"]  # the Stribeck model's defaults stay


@pytest.mark.parametrize("argv, match", [
    (["simulate", "--sigma0", "0", "--friction-model", "lugre"], "--sigma0"),
    (["simulate", "--sigma1", "-1", "--friction-model", "lugre"], "--sigma1"),
    (["simulate", "--encoder-counts", "0"], "--encoder-counts"),
    (["simulate", "--current-limit", "-1"], "--current-limit"),
    (["simulate", "--delay-samples", "-1"], "--delay-samples"),
    (["simulate", "--delay-samples", "200"], "largest stable delay is 76 samples"),
    (["simulate", "--table", "stiii"], "invalid choice"),
    (["simulate", "--table", "stii", "--amplitude", "0.05", "--f0", "5"], "acceleration peak"),
    (["experiment", "--mystery", "1", "--amplitude", "0.1"], "exceeds the stroke"),
    (["experiment", "--mystery", "-1"], "--mystery"),
    (["experiment", "--mystery", "1", "--repeat", "-1"], "--repeat"),
    (["experiment", "--ff", "1"], "--mystery"),
])
def test_real_table_bad_input_one_line_exit_2(argv, match):
    code, out, err = run(*argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and match in err


def test_experiment_writes_the_same_record_as_the_library(tmp_path):
    import numpy as np

    from shaketable_lab.measurements import read_measurement
    from shaketable_lab.simulation.mystery import MysteryTable

    csv = tmp_path / "m.csv"
    code, out, err = run("experiment", "--mystery", "7", "--ff", "1", "--f0", "2", "--amplitude",
                         "0.02", "--periods", "3", "--csv", str(csv), "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["columns"] == ["t", "r", "y", "i"] and d["n_samples"] == 15_000 and "hidden" not in d
    rec = read_measurement(csv)
    lib = MysteryTable(7).run(ff_gain=1.0, f0_hz=2.0, amplitude_m=0.02, periods=3)
    np.testing.assert_allclose(rec.column("y"), lib.column("y"), rtol=1e-11, atol=1e-15)
    assert csv.read_text().splitlines()[0] == "t,r,y,i"
    code, out, _ = run("experiment", "--mystery", "7", "--periods", "1", "--reveal")
    assert code == 0 and "hidden: seed = 7" in out and "coulomb_a" in out
    never = tmp_path / "never.csv"
    assert run("experiment", "--mystery", "7", "--amplitude", "0.2", "--csv", str(never))[0] == 2
    assert not never.exists()


def test_replay_elcentro_fit_stroke_json(tmp_path):
    csv = tmp_path / "replay.csv"
    code, out, err = run("replay", "--record", "elcentro", "--fit-stroke", "--ff", "2",
                         "--acceleration-ff", "--csv", str(csv), "--json")
    assert code == 0, err
    d = json.loads(out)
    for key in ("scale", "peak_displacement_m", "peak_velocity_m_s", "peak_acceleration_g",
                "rms_error_m", "peak_error_m", "spectrum"):
        assert key in d
    assert d["peak_displacement_m"] == pytest.approx(0.9 * 0.0762)
    sp = d["spectrum"]
    assert {"periods_s", "damping", "target_psa_g", "achieved_psa_g", "ratio_min", "ratio_max"} <= set(sp)
    # the paper's model with its own friction compensated exactly: the spectrum is replayed
    assert 0.98 < sp["ratio_min"] <= sp["ratio_max"] < 1.02
    assert d["rms_error_m"] < 1e-6
    assert csv.read_text().splitlines()[0] == "t,command,drive,x,y,i,acceleration"


def test_replay_pd_alone_is_worse_than_with_feedforward():
    d0 = json.loads(run("replay", "--record", "elcentro", "--fit-stroke", "--json")[1])
    d2 = json.loads(run("replay", "--record", "elcentro", "--fit-stroke", "--ff", "2", "--json")[1])
    assert d2["rms_error_m"] < 0.5 * d0["rms_error_m"]
    assert d2["spectrum"]["ratio_max"] < d0["spectrum"]["ratio_max"]


def test_replay_at2_file_and_synthetic(tmp_path):
    at2 = tmp_path / "rec.AT2"
    values = [0.0, 0.05, -0.08, 0.12, -0.1, 0.06, -0.03, 0.01] * 50 + [0.0]
    rows = [" ".join(f"{v:.5E}" for v in values[i:i + 5]) for i in range(0, len(values), 5)]
    at2.write_text("PEER NGA STRONG MOTION DATABASE RECORD\nTest\nACCELERATION IN G\n"
                   f"NPTS= {len(values)}, DT= .0100 SEC\n" + "\n".join(rows) + "\n")
    code, out, err = run("replay", "--record", str(at2), "--fit-stroke", "--json")
    assert code == 0, err
    assert json.loads(out)["peak_displacement_m"] == pytest.approx(0.9 * 0.0762)
    a = json.loads(run("replay", "--synthetic", "kanai-tajimi", "--seed", "3", "--duration", "6",
                       "--pga", "0.1", "--json")[1])
    b = json.loads(run("replay", "--synthetic", "kanai-tajimi", "--seed", "3", "--duration", "6",
                       "--pga", "0.1", "--json")[1])
    assert a == b and a["target_pga_g"] == pytest.approx(0.1)


@pytest.mark.parametrize("argv, match", [
    (["--record", "elcentro", "--scale", "1", "--table", "stii"], "displacement of the command peaks"),
    (["--record", "elcentro", "--scale", "1", "--stroke", "0.05"], "beyond the stroke 0.05 m"),
    (["--record", "missing.AT2"], "no such file"),
    (["--record", "plain.txt"], "give --dt"),
    (["--record", "elcentro", "--time-scale", "0"], "--time-scale"),
    (["--record", "elcentro", "--ilc-iterations", "99"], "--ilc-iterations must be at most 50"),
    (["--synthetic", "kanai-tajimi", "--pga", "-1"], "--pga"),
    (["--record", "elcentro", "--scale", "1", "--fit-stroke"], "not allowed with"),
])
def test_replay_bad_input_one_line_exit_2(argv, match, tmp_path):
    csv = tmp_path / "never.csv"
    code, out, err = run("replay", *argv, "--csv", str(csv))
    assert code == 2 and match in err and err.count("\n") == 1 and out == ""
    assert not csv.exists()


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


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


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


def test_print_json_indents_by_two_spaces():
    buf = io.StringIO()
    cli.output.print_json({"a": 1, "b": [1.5, float("nan")]}, buf)
    assert buf.getvalue() == '{\n  "a": 1,\n  "b": [\n    1.5,\n    null\n  ]\n}\n'


def test_simulate_json_is_the_indented_dump():
    status, out, _ = run("simulate", "--fs", "1000", "--periods", "2", "--json")
    assert status == 0
    assert out == json.dumps(json.loads(out), indent=2) + "\n"
    assert out.startswith('{\n  "K_f": ')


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


# ---------------------------------------------------------------------------------------------
# the parser takes the cost names from the tuning module


def test_cost_names_come_from_the_tuning_module():
    parser = cli.build_parser()
    subs = next(a for a in parser._actions if a.dest == "command").choices
    for name in ("analyze", "sweep", "tune"):
        method = next(a for a in subs[name]._actions if a.dest == "method")
        assert tuple(method.choices) == COST_METHODS


# ---------------------------------------------------------------------------------------------
# replay, experiment and sweep: each bad input refused before anything is computed or allocated,
# with one line naming the option


def refused(*argv):
    """Run, check the bad-input promise, and return the one error line."""
    code, out, err = run(*argv)
    assert code == 2, (code, err)
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("shaketable-lab: error: "), err
    assert "Traceback" not in err and "warning" not in err
    return lines[0]


def test_replay_tiny_time_scale_refused_by_the_memory_budget(monkeypatch):
    monkeypatch.setenv(_validate.MEMORY_ENV, "1G")
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--time-scale", "1e-9")
    assert "--time-scale" in line and "--fs" in line
    assert "TiB" in line and "budget of 1 GiB" in line


def test_replay_huge_time_scale_names_the_options_and_the_estimate():
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--time-scale", "1e9")
    assert "--fs" in line and "--time-scale" in line
    assert "fs_hz" not in line and "time_scale" not in line
    assert "3.12e+13 samples" in line and "TiB per signal" in line


def test_replay_scale_beyond_a_km_command_refused():
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--scale", "1e300")
    assert "--scale" in line and "1 km" in line


def test_replay_pga_beyond_range_refused():
    line = refused("replay", "--fs", "1000", "--synthetic", "kanai-tajimi", "--pga", "1e300")
    assert "--pga" in line and f"{MAX_PGA_G:g} g" in line


def test_replay_tiny_stroke_refused():
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--stroke", "1e-300",
                   "--fit-stroke")
    assert "--stroke" in line and "1e-09" in line


def test_replay_tiny_scale_refused_not_reported_as_perfect():
    line = refused("replay", "--fs", "1000", "--record", "elcentro", "--scale", "1e-300")
    assert "--scale" in line and "1 nm" in line


def test_experiment_f0_beyond_the_table_rate_names_f0_not_fs():
    line = refused("experiment", "--mystery", "1", "--periods", "3", "--f0", "1e9")
    assert "--f0" in line and "--fs" not in line


def test_experiment_memory_message_names_no_fs():
    line = refused("experiment", "--mystery", "1", "--periods", "1000000000")
    assert "--periods" in line and "--fs" not in line and "fs_hz" not in line


def test_experiment_non_whole_ratio_names_f0():
    line = refused("experiment", "--mystery", "1", "--f0", "3000")
    assert "--f0" in line and "--fs" not in line


def test_sweep_manifest_nan_ff_refused_naming_row_and_column(tmp_path):
    m = tmp_path / "m.csv"
    m.write_text("file,ff\ngood.csv,nan\nepoch.csv,2\n")
    line = refused("sweep", "--f0", "1", "--manifest", str(m))
    assert "line 2" in line and "column 'ff'" in line and "nan" in line


def test_sweep_ff_from_name_out_of_range(tmp_path):
    big, good = tmp_path / "run_ff_1e300.csv", tmp_path / "run_ff_2.csv"
    big.write_text(""), good.write_text("")
    line = refused("sweep", "--f0", "1", "--ff-from-name", "run_ff_{ff}.csv", str(big), str(good))
    assert "run_ff_1e300.csv" in line and "[0, 1e+09] A" in line and "1e+300 A" in line
    digits = "5" * 200
    with pytest.raises(ValueError, match="in the name") as info:
        ff_from_name(f"run_ff_{digits}.csv", "run_ff_{ff}.csv")
    assert len(str(info.value)) < 400  # the 200 digits are shortened, not echoed


def test_sweep_manifest_folder_and_device(tmp_path):
    line = refused("sweep", "--f0", "1", "--manifest", str(tmp_path))
    assert "a folder" in line and "no such file" not in line
    if os.path.exists("/dev/null"):
        line = refused("sweep", "--f0", "1", "--manifest", "/dev/null")
        assert "a device" in line
