"""The command line's entry (``shaketable_lab.cli.main``): one line and the right exit status for
every way a run can end — bad input, a value too large, a bug, closed or narrow streams."""

import io
import os
import subprocess
import sys

import pytest

from shaketable_lab.cli import main


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), out=out, err=err)
    return code, out.getvalue(), err.getvalue()


def one_line(err: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.mark.parametrize("argv, says", [
    (["simulate", "--periods", "9" * 400], "--periods must be at most 9.22e+18"),
    (["tune", "--harmonics", "9" * 400], "--harmonics must be at most"),
    (["simulate", "--friction-model", "lugre", "--sigma0", "1e308"], "--sigma0 = 1e+308"),
    (["simulate", "--f0", "1e-320"], "--f0 must be at least 1e-06 Hz"),
    (["simulate", "--amplitude", "1e-300"], "--amplitude must be at least 1e-100 m"),
])
def test_numbers_beyond_what_can_be_computed_are_refused_naming_the_option(argv, says):
    """400-digit counts raised OverflowError, --sigma0 1e308 overflowed the work estimate, --f0
    1e-320 said "0 periods of inf s", --amplitude 1e-300 reported RMS 0 % and peak 100 % of A."""
    code, out, err = run(*argv)
    assert code == 2 and out == ""
    assert says in one_line(err)


def test_an_unexpected_exception_is_one_line_that_says_it_is_a_bug(monkeypatch):
    import shaketable_lab.cli.commands as commands

    def broken(a, out, err):
        raise KeyError("signals")

    monkeypatch.setitem(commands.COMMANDS, "simulate", broken)
    code, out, err = run("simulate")
    assert code == 1
    assert one_line(err) == ("shaketable-lab: error: internal error, a bug in shaketable-lab "
                             "(please report it with the command you ran): KeyError: 'signals'")
    monkeypatch.setitem(commands.COMMANDS, "simulate",
                        lambda a, out, err: (_ for _ in ()).throw(TypeError("bad operand")))
    code, _, err = run("simulate")
    assert code == 1 and "internal error" in one_line(err) and "TypeError: bad operand" in err


def test_a_csv_destination_that_names_a_folder_is_refused(tmp_path):
    """``--csv newdir/`` wrote a file called newdir and printed "wrote newdir/"."""
    target = tmp_path / "newdir"
    code, out, err = run("simulate", "--periods", "1", "--csv", f"{target}{os.sep}")
    assert code == 2 and "names a folder (it ends in a separator)" in one_line(err)
    assert not target.exists()


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "shaketable_lab", *args], capture_output=True,
                          text=True, timeout=120, **kw)


def test_a_closed_standard_output_or_error_still_gives_one_status():
    """``simulate >&-`` raised AttributeError; ``2>&-`` turned bad input's status 2 into 1."""
    closed_out = subprocess.run([sys.executable, "-m", "shaketable_lab", "simulate", "--periods",
                                 "1"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                text=True, timeout=120, preexec_fn=lambda: os.close(1))
    assert closed_out.returncode == 1
    assert closed_out.stderr.strip() == ("shaketable-lab: error: cannot write standard output: "
                                         "it is closed")
    closed_err = subprocess.run([sys.executable, "-m", "shaketable_lab", "simulate", "--periods",
                                 "-1"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                text=True, timeout=120, preexec_fn=lambda: os.close(2))
    assert closed_err.returncode == 2 and closed_err.stdout == ""


def test_an_ascii_standard_output_gets_stand_ins_not_half_a_report():
    """An output that cannot encode ·, −, ±, η stopped half-way with "codec can't encode"."""
    proc = _cli("simulate", "--periods", "2", env={**os.environ, "PYTHONIOENCODING": "ascii"})
    assert proc.returncode == 0 and proc.stderr == ""
    assert "current: RMS" in proc.stdout and "noise ?0 m" in proc.stdout


@pytest.mark.parametrize("argv, says", [
    (["simulate", "--static", "-5"], "--static does not apply to --friction-model coulomb"),
    (["simulate", "--viscous", "2"], "--viscous does not apply to --friction-model coulomb"),
    (["simulate", "--friction-model", "viscous", "--stribeck-velocity", "0.01"],
     "--stribeck-velocity does not apply to --friction-model viscous"),
    (["simulate", "--sigma0", "nan"], "--sigma0 must be a finite real number"),
    (["replay", "--record", "elcentro", "--dt", "nan"], "--dt is the step of a plain file"),
])
def test_options_the_chosen_mode_ignores_are_refused_or_checked(argv, says):
    """``--sigma0 nan`` with Coulomb, ``--static -5`` with Coulomb and ``--dt nan`` with El Centro
    ran as if they were not there: a typo in an option passed unseen."""
    code, out, err = run(*argv)
    assert code == 2 and out == "" and says in one_line(err)
