"""Signals: SIGTERM and SIGINT during ``simulate --csv`` remove the temporary file,
print one line and exit 143 / 130; the target is never half-written."""

import signal
import subprocess
import sys
import time

import pytest


def _default_signals():
    # A process started with SIGINT ignored (a background job, or a test runner that ignores
    # it, as mutmut's does) rightly keeps ignoring it: give the child the default dispositions.
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def start_long_write(tmp_path):
    # 300 periods = 3 million rows: writing them takes seconds, so the signal lands mid-write
    return subprocess.Popen([sys.executable, "-m", "shaketable_lab", "simulate", "--periods",
                             "300", "--csv", "big.csv"], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=_default_signals)


def wait_for_temporary_file(tmp_path, proc, timeout_s=120.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        tmp = [p for p in tmp_path.iterdir() if p.name.startswith(".tmp-") and p.suffix == ".csv"]
        if tmp and tmp[0].stat().st_size > 0:
            return tmp[0]
        if proc.poll() is not None:
            pytest.fail(f"the run ended before writing: {proc.stderr.read()}")
        time.sleep(0.02)
    proc.kill()
    pytest.fail("no temporary file appeared")


@pytest.mark.parametrize("sig, status, word", [(signal.SIGTERM, 143, "SIGTERM"),
                                               (signal.SIGINT, 130, "interrupted")])
def test_a_signal_mid_write_removes_the_temporary_file(tmp_path, sig, status, word):
    (tmp_path / "big.csv").write_text("the previous run\n")
    proc = start_long_write(tmp_path)
    wait_for_temporary_file(tmp_path, proc)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == status, err
    assert err.count("\n") == 1 and word in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.csv"]
    assert (tmp_path / "big.csv").read_text() == "the previous run\n"


def test_the_handler_is_restored_after_main():
    import io

    from shaketable_lab.cli import main

    before = signal.getsignal(signal.SIGTERM)
    assert main(["simulate", "--periods", "1"], out=io.StringIO(), err=io.StringIO()) == 0
    assert signal.getsignal(signal.SIGTERM) is before


# The child, through an import hook, sends itself the signal while ``python -m shaketable_lab``
# is importing what it needs: the command line (``shaketable_lab.cli``), the moment before main()
# installs its own handling, or numpy, the first heavy import.  The package itself imports
# nothing before ``__main__`` has installed its handler (its names load on first use).
_SIGNAL_DURING_IMPORT = """
import os, runpy, signal, sys

SIGNAL = getattr(signal, sys.argv[1])
MODULE = sys.argv[2]


class SignalOnImport:
    def find_spec(self, name, path=None, target=None):
        if name == MODULE:
            sys.meta_path.remove(self)
            os.kill(os.getpid(), SIGNAL)
            for _ in range(1000):  # the handler runs between bytecodes, here
                pass
        return None

sys.meta_path.insert(0, SignalOnImport())
sys.argv = ["shaketable_lab", "simulate", "--periods", "2", "--csv", "out.csv"]
runpy.run_module("shaketable_lab", run_name="__main__", alter_sys=True)
"""


@pytest.mark.parametrize("module", ["shaketable_lab.cli", "numpy"])
@pytest.mark.parametrize("sig, status, line", [
    ("SIGTERM", 143, "shaketable-lab: stopped by SIGTERM\n"),
    ("SIGINT", 130, "shaketable-lab: interrupted\n")])
def test_a_signal_while_the_command_line_is_imported_is_one_line(tmp_path, sig, status, line,
                                                                  module):
    proc = subprocess.run([sys.executable, "-c", _SIGNAL_DURING_IMPORT, sig, module],
                          cwd=tmp_path,
                          capture_output=True, text=True, timeout=120,
                          preexec_fn=_default_signals)
    assert proc.returncode == status, proc.stderr
    assert proc.stderr == line and proc.stdout == ""
    assert list(tmp_path.iterdir()) == []


def test_the_package_and_the_entry_point_import_nothing_before_the_handler():
    # the console script is __main__:_entry, and the package loads its names on first use:
    # between the interpreter's start and the handler only `signal` is imported
    from importlib.metadata import entry_points

    (script,) = [e for e in entry_points(group="console_scripts") if e.name == "shaketable-lab"]
    assert script.value == "shaketable_lab.__main__:_entry"
    code = ("import sys; before = set(sys.modules); import shaketable_lab.__main__; "
            "print(sorted(m for m in set(sys.modules) - before if not m.startswith('shaketable_lab')))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "['signal']"


def test_the_command_line_module_imports_nothing_heavy():
    # cli.main installs the handling once __main__:_entry has called it: the module itself must
    # load quickly, without numba or scipy
    code = ("import sys; import shaketable_lab.cli; "
            "print(sorted(m for m in ('numba', 'scipy', 'matplotlib') if m in sys.modules))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"
