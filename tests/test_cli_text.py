"""The command line's printed text, its options reaching the library, and its messages, exactly.

Pinned down here, in-process (so that mutation testing sees every line):

* fixed header lines compared literally (``analyze``'s harmonic table, ``sweep``'s run table,
  ``reproduce``'s convention heading), the other lines rebuilt whole from the JSON of the same run;
* ``sweep``'s line when no run has a zero cost, ``tune``'s FF* line and its warning on standard
  error when the stage does not move at some FF values (counted from the JSON);
* ``reproduce``: its JSON key set, every table row, and a staging folder that is gone already
  not turning a finished run into a failure;
* options that must reach the library: ``--time-unit`` and ``--fs`` of the readers, ``--eta`` of
  ``tune``, ``--ff-sign`` and ``--encoder-counts 1`` of ``simulate`` (recomputed by the library);
* one-line messages word for word: ``--eta`` out of (0, 1), an empty ``--out``, ``experiment``'s
  ``--f0``, ``--encoder-counts`` below 1; the ``--out`` write probe being a hidden ``.tmp-*.probe`` file, as every temporary
  file of the package is;
* the real-table line for a table that states no limits;
* ``main``'s warnings: one line each after the results, repeats dropped, numpy's numerical ones
  prefixed ``numerical problem:``.

The records are the exact ones of ``test_cli_outputs``: a cosine sampled 6 times per period has
no second harmonic, and adding ``c·cos(2ωt)`` gives a second harmonic of exactly ``c``.
"""

import io
import json
import os

import numpy as np
import pytest
from fs_support import assert_one_hidden_probe_removed, unlinks_seen

from shaketable_lab import cli
from shaketable_lab.cli import main
from shaketable_lab.cli.output import real_table_lines

# one period of 2·cos(2π k/6) and of cos(2·2π k/6) (a second harmonic of amplitude 1)
COSINE_6 = np.array([2.0, 1.0, -1.0, -2.0, -1.0, 1.0])
SECOND_6 = np.array([1.0, -0.5, -0.5, 1.0, -0.5, -0.5])
PERIODS = 6


def run(*argv):
    """Run the command line in-process: (status, standard output, standard error)."""
    out, err = io.StringIO(), io.StringIO()
    status = main(list(argv), out=out, err=err)
    return status, out.getvalue(), err.getvalue()


def run_json(*argv):
    status, out, err = run(*argv, "--json")
    assert status == 0, err
    return json.loads(out)


def refused(*argv):
    """The one error line of a refused command (status 2, nothing on standard output)."""
    status, out, err = run(*argv)
    assert (status, out) == (2, ""), err
    return err


@pytest.fixture
def here(tmp_path, monkeypatch):
    """Run in an empty temporary folder (the commands read and write relative paths)."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def write_record(path, y_period, *, time_factor=1.0, with_time=True):
    """A record at fs = 6 Hz, f0 = 1 Hz: r the cosine, y one period repeated.

    ``time_factor`` scales the time column (1000: milliseconds); without a time column the
    file holds r,y only.
    """
    t = (np.arange(6 * PERIODS) / 6.0 * time_factor).tolist()
    r, y = np.tile(COSINE_6, PERIODS).tolist(), np.tile(y_period, PERIODS).tolist()
    if with_time:
        text = "t,r,y\n" + "".join(f"{a!r},{b!r},{c!r}\n" for a, b, c in zip(t, r, y))
    else:
        text = "r,y\n" + "".join(f"{b!r},{c!r}\n" for b, c in zip(r, y))
    path.write_text(text)
    return path


# --- analyze ------------------------------------------------------------------------------------

ANALYZE_HEADER = ("  k    amplitude   phase °      dBc        |H_k|    ∠H_k °         SNR  sig")


def test_analyze_prints_the_harmonic_table_header_before_the_rows(here):
    write_record(here / "h2.csv", COSINE_6 + 0.5 * SECOND_6)
    status, out, err = run("analyze", "h2.csv", "--f0", "1", "--harmonics", "2")
    assert (status, err) == (0, "")
    lines = out.splitlines()
    assert lines[2] == ANALYZE_HEADER
    assert lines[2] == (f"{'k':>3} {'amplitude':>12} {'phase °':>9} {'dBc':>8} {'|H_k|':>12} "
                        f"{'∠H_k °':>9} {'SNR':>11}  sig")
    assert [line.split()[0] for line in lines[3:5]] == ["1", "2"]  # the rows follow it


def test_analyze_time_unit_reaches_the_reader(here):
    """A time column in ms read with ``--time-unit ms`` gives the record of the seconds file."""
    write_record(here / "s.csv", COSINE_6 + 0.5 * SECOND_6)
    write_record(here / "ms.csv", COSINE_6 + 0.5 * SECOND_6, time_factor=1000.0)
    argv = ("--f0", "1", "--harmonics", "2")
    seconds = run_json("analyze", "s.csv", *argv)
    millis = run_json("analyze", "ms.csv", *argv, "--time-unit", "ms")
    assert millis["timing"]["time_unit"] == "ms"
    assert millis["fs_hz"] == pytest.approx(6.0, rel=1e-12)
    assert millis["cost"] == pytest.approx(0.25, rel=1e-12) == seconds["cost"]
    # read as seconds (the default for a column named t) the same numbers are 1000 × too slow
    err = refused("analyze", "ms.csv", *argv)
    assert "Nyquist" in err and "0.003 Hz" in err


def test_analyze_fs_reaches_the_reader_of_a_file_without_time(here):
    write_record(here / "nt.csv", COSINE_6 + 0.5 * SECOND_6, with_time=False)
    d = run_json("analyze", "nt.csv", "--f0", "1", "--harmonics", "2", "--fs", "6")
    assert d["fs_hz"] == 6.0
    assert d["cost"] == pytest.approx(0.25, rel=1e-12)
    d2 = run_json("analyze", "nt.csv", "--f0", "2", "--harmonics", "2", "--fs", "12")
    assert d2["fs_hz"] == 12.0  # the rate given, not a default
    assert refused("analyze", "nt.csv", "--f0", "1") == (
        "shaketable-lab: error: nt.csv: no time column (t, time, Time (s), time_s, …) among "
        "r, y: choose one (--time COL) or give the sample rate (--fs HZ)\n")


@pytest.mark.parametrize("eta", ["1.5", "0", "1"])
def test_analyze_eta_outside_zero_one_names_the_option(eta, here):
    write_record(here / "h2.csv", COSINE_6)
    err = refused("analyze", "h2.csv", "--f0", "1", "--eta", eta)
    assert err == f"shaketable-lab: error: --eta must lie strictly between 0 and 1, got {eta}\n"


def test_sweep_eta_outside_zero_one_names_the_option(here):
    err = refused("sweep", "--f0", "1", "--eta", "2", "--ff-from-name", "r_{ff}.csv", "r_1.csv")
    assert err == "shaketable-lab: error: --eta must lie strictly between 0 and 1, got 2\n"


# --- sweep --------------------------------------------------------------------------------------

def test_sweep_table_header_and_the_line_when_every_run_has_a_harmonic(here):
    # every record has a second harmonic: J = 0.25, 0.125, 0.0625, no zero-cost band
    seconds = {0: 0.5, 1: 0.25, 2: 0.125}
    files = [write_record(here / f"run_ff_{ff}.csv", COSINE_6 + c * SECOND_6).name
             for ff, c in seconds.items()]
    argv = ("sweep", "--f0", "1", "--harmonics", "2", "--ff-from-name", "run_ff_{ff}.csv", *files)
    d = run_json(*argv)
    assert d["band"] is None
    assert [r["cost"] for r in d["runs"]] == pytest.approx([0.25, 0.125, 0.0625], rel=1e-12)
    status, out, err = run(*argv)
    assert (status, err) == (0, "")
    lines = out.splitlines()
    width = len("run_ff_0.csv")
    assert lines[0] == f"{'file':<{width}} {'FF A':>8} {'J':>11} {'N_K':>4}  significant k  warnings"
    assert lines[0] == "file             FF A           J  N_K  significant k  warnings"
    assert lines[1:4] == [f"{r['file']:<{width}} {r['ff']:>8.4g} {r['cost']:>11.4g} "
                          f"{r['n_periods']:>4}  {'2':<13}  0" for r in d["runs"]]
    assert lines[-2] == "zero-cost band: none (every run has a significant harmonic)"
    assert lines[-1] == ("next FF to try: " + ", ".join(f"{v:.4g}" for v in d["next_ff"]) + " A")
    assert out.endswith("harmonic)\nnext FF to try: 1.5, 3 A\n")


# --- tune ---------------------------------------------------------------------------------------

TUNE = ("tune", "--periods", "3", "--ff-max", "6")


def test_tune_text_lines_rebuilt_from_its_json():
    d = run_json(*TUNE)
    status, out, err = run(*TUNE)
    assert (status, err) == (0, "")
    assert out.splitlines() == [
        f"{d['friction']}, noise ±0 m (seed 0), cost paper, K = 10, η = 0.95",
        f"FF* = {d['ff_opt']:.6g} A   J(FF*) = {d['cost_opt']:.4g}   "
        f"J(0) = {d['cost_uncompensated']:.4g}   ({d['n_runs']} runs)"]
    assert out.splitlines()[1].startswith("FF* = 2 A   J(FF*) = ")


def test_tune_warns_once_about_the_ff_values_at_which_the_stage_does_not_move():
    # 1000 A of friction: the PD alone (≤ 470 A at 0.1 m) never breaks the stage loose
    argv = ("tune", "--periods", "3", "--friction", "1000", "--ff-max", "2000")
    d = run_json(*argv)
    stuck = sum(c is None for c in d["cost"])
    assert stuck > 0 and d["cost_uncompensated"] is None
    status, out, err = run(*argv)
    assert status == 0
    assert err == (f"shaketable-lab: warning: the stage does not move at {stuck} of the "
                   f"{d['n_runs']} FF values tried (no fundamental in its position): they were "
                   "left out\n")
    assert out.splitlines()[1] == (f"FF* = {d['ff_opt']:.6g} A   J(FF*) = {d['cost_opt']:.4g}   "
                                   "J(0) = — (the stage does not move at FF = 0)   "
                                   f"({d['n_runs']} runs)")


def test_tune_eta_reaches_the_search():
    from shaketable_lab.tuning import tune_feedforward

    noisy = (*TUNE, "--noise", "1e-5")
    got = run_json(*noisy, "--eta", "0.5")
    api = tune_feedforward(ff_max=6.0, periods=3, noise_m=1e-5, eta=0.5)
    default = tune_feedforward(ff_max=6.0, periods=3, noise_m=1e-5)
    assert got["eta"] == 0.5
    np.testing.assert_allclose(got["cost"], api.cost, rtol=1e-12)
    assert got["significant"] == [list(s) for s in api.as_dict()["significant"]]
    # and η matters here: at 0.95 fewer harmonics pass the test, so the costs differ
    assert not np.allclose(api.cost, default.cost, rtol=1e-3)


# --- reproduce ----------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def reproduced():
    """``reproduce`` once as JSON and once as text (a few seconds each)."""
    status, out, err = run("reproduce", "--json")
    assert status == 0, err
    d = json.loads(out)
    status, text, err = run("reproduce")
    assert (status, err) == (0, "")
    return d, text


def _fmt(v):
    if v is None:
        return "—"
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def test_reproduce_json_keys(reproduced):
    d, _ = reproduced
    assert set(d) == {"rows", "conventions", "figures"}
    assert d["figures"] == []  # no --out, no figures
    assert all(set(r) == {"quantity", "paper", "ours", "status", "note"} for r in d["rows"])


def test_reproduce_text_rows_and_conventions_from_its_json(reproduced):
    d, text = reproduced
    lines = text.splitlines()
    rows = d["rows"]
    assert lines[0] == f"{'quantity':<32} {'paper':>10} {'ours':>18}  status"
    assert lines[1:1 + len(rows)] == [
        f"{r['quantity']:<32} {_fmt(r['paper']):>10} {_fmt(r['ours']):>18}  {r['status']}"
        f"  ({r['note']})" for r in rows]
    # the paper's and our values sit in their own columns: FF* is 21 in the paper, 2 here
    ff = next(line for line in lines if line.startswith("FF* "))
    assert ff.split()[1:3] == ["21", "2"]
    k = 1 + len(rows)
    assert lines[k:k + 2] == ["", "FF* under each candidate convention (paper: 21):"]
    conventions = d["conventions"]
    assert lines[k + 2:] == [
        f"  predicted {c['ff_predicted']:>10.4g}  simulated "
        f"{'—' if c['ff_simulated'] is None else format(c['ff_simulated'], '.4g'):>10}  "
        f"{c['name']}" for c in conventions]


def test_reproduce_out_survives_a_staging_folder_that_is_already_gone(here, monkeypatch):
    """Removing the hidden staging folder is best effort: the figures in place are the result."""
    import shaketable_lab.figures as figures
    import shaketable_lab.reproduction as reproduction

    monkeypatch.setattr(reproduction, "reproduce", lambda: ([], None))
    monkeypatch.setattr(reproduction, "ff_conventions", lambda: [])

    def save(staging, comparison):
        path = os.path.join(staging, "fig1.png")
        with open(path, "wb") as f:
            f.write(b"png")
        yield path  # the command moves it into place
        os.rmdir(staging)  # then the staging folder vanishes (another cleaner, say)

    monkeypatch.setattr(figures, "save_paper_figures", save)
    status, out, err = run("reproduce", "--out", "figs")
    assert (status, err) == (0, "")
    assert out.splitlines()[-1] == f"wrote {os.path.join('figs', 'fig1.png')}"
    assert sorted(os.listdir("figs")) == ["fig1.png"]


def test_reproduce_empty_out_refused(here):
    for empty in ("", "   "):
        assert refused("reproduce", "--out", empty) == (
            "shaketable-lab: error: --out needs a folder name, got an empty one\n")


def test_the_out_write_probe_is_a_hidden_tmp_probe_file(tmp_path):
    """The probe left by a run killed mid-check would be a hidden ``.tmp-*.probe``, nothing else:
    made in the nearest existing folder and removed again, nothing created."""
    target = str(tmp_path / "new" / "sub")
    with unlinks_seen() as seen:
        assert cli.output.checked_folder(target) == target
    assert_one_hidden_probe_removed(seen, tmp_path)


# --- experiment ---------------------------------------------------------------------------------

@pytest.mark.parametrize("f0", ["0", "-1"])
def test_experiment_f0_not_positive_names_the_option(f0, here):
    assert refused("experiment", "--mystery", "1", "--f0", f0) == (
        f"shaketable-lab: error: --f0 must be > 0, got {f0}\n")


# --- the real-table lines -----------------------------------------------------------------------

def test_real_table_lines_for_a_table_that_states_no_limits():
    assert real_table_lines({"table": "bare", "limits": {}}) == [
        "table bare: reference checked against no limits"]
    assert real_table_lines({"table": "bare"}) == [
        "table bare: reference checked against no limits"]
    assert real_table_lines({"table": None, "limits": {}}) == []  # the ideal table: no line


# --- simulate: model options reaching the loop --------------------------------------------------

def test_simulate_encoder_counts_of_one_is_a_whole_revolution():
    """``--encoder-counts 1`` (the documented minimum) rounds the position to one pitch P_b."""
    from shaketable_lab import simulate

    argv = ("simulate", "--periods", "2", "--fs", "1000", "--encoder-counts", "1")
    d = run_json(*argv)
    assert d["encoder_resolution_m"] == 0.0127  # P_b / 1
    api = simulate(periods=2, fs_hz=1000.0, encoder_resolution_m=0.0127).metrics()
    assert d["rms_error"] == pytest.approx(api.rms_error_m, rel=1e-12)
    status, out, err = run(*argv)
    assert (status, err) == (0, "")
    assert out.splitlines()[-1] == f"encoder: position rounded to {1e6 * 0.0127:.4g} µm"
    assert out.splitlines()[-1] == "encoder: position rounded to 1.27e+04 µm"


@pytest.mark.parametrize("counts", ["0", "-3"])
def test_simulate_encoder_counts_below_one_names_the_option(counts):
    assert refused("simulate", "--encoder-counts", counts) == (
        f"shaketable-lab: error: --encoder-counts must be a whole number >= 1, got {counts}\n")


def test_simulate_ff_sign_measured_reaches_the_loop():
    from shaketable_lab import simulate

    argv = ("simulate", "--periods", "3", "--ff", "2")
    reference = run_json(*argv)
    measured = run_json(*argv, "--ff-sign", "measured")
    assert (reference["ff_sign"], measured["ff_sign"]) == ("reference", "measured")
    api = simulate(periods=3, ff_gain=2.0, ff_sign="measured").metrics()
    assert measured["rms_error"] == pytest.approx(api.rms_error_m, rel=1e-12)
    # the sign from the measured position switches a sample late at each reversal
    assert measured["rms_error"] != pytest.approx(reference["rms_error"], rel=1e-6)


# --- main: warnings after the results -----------------------------------------------------------

def test_main_prints_each_warning_once_numerical_ones_named_so(monkeypatch):
    """Warnings raised while a command runs: one line each, after the results, repeats dropped."""
    import warnings

    def command(a, out, err):
        out.write("result\n")
        np.log(np.zeros(1))  # numpy's RuntimeWarning
        np.log(np.zeros(1))  # the same text again, from another line: printed once
        warnings.warn("a library\n   warning over   two lines", UserWarning)

    monkeypatch.setattr(cli, "_run", command)
    status, out, err = run("simulate")
    assert (status, out) == (0, "result\n")
    assert err == ("shaketable-lab: warning: numerical problem: divide by zero encountered in log\n"
                   "shaketable-lab: warning: a library warning over two lines\n")


# --- the parser ---------------------------------------------------------------------------------

def test_a_command_is_required():
    assert refused() == "shaketable-lab: error: the following arguments are required: command\n"


def test_analyze_default_output_is_the_column_named_y_exactly(here):
    """``--output`` defaults to ``y``: a file holding both ``y`` and ``Y`` is read at ``y``."""
    t = (np.arange(6 * PERIODS) / 6.0).tolist()
    r = np.tile(COSINE_6, PERIODS).tolist()
    y = np.tile(COSINE_6 + 0.5 * SECOND_6, PERIODS).tolist()  # J = 0.25
    (here / "both.csv").write_text("t,r,y,Y\n" + "".join(
        f"{a!r},{b!r},{c!r},{b!r}\n" for a, b, c in zip(t, r, y)))  # Y: the pure cosine, J = 0
    d = run_json("analyze", "both.csv", "--f0", "1", "--harmonics", "2")
    assert (d["input"], d["output"]) == ("r", "y")
    assert d["cost"] == pytest.approx(0.25, rel=1e-12)
    assert run_json("analyze", "both.csv", "--f0", "1", "--harmonics", "2",
                    "--output", "Y")["cost"] == 0.0


def test_tune_harmonics_is_read_as_a_number():
    from shaketable_lab.tuning import tune_feedforward

    got = run_json(*TUNE, "--harmonics", "3")
    api = tune_feedforward(ff_max=6.0, periods=3, harmonics=3)
    assert got["harmonics"] == 3
    np.testing.assert_allclose(got["cost"], api.cost, rtol=1e-12)
    assert not np.allclose(api.cost, tune_feedforward(ff_max=6.0, periods=3).cost, rtol=1e-3)


# ---------------------------------------------------------------------------------------------
# simulate's text names the periods it evaluates


def test_simulate_text_names_the_periods_it_evaluates():
    import io

    for periods, span in (("1", "over period 1:"), ("3", "over periods 2…3:")):
        out = io.StringIO()
        assert cli.main(["simulate", "--periods", periods], out=out, err=io.StringIO()) == 0
        assert span in out.getvalue()
