"""Writing files from the command line: only regular files are written, the destination is
checked before anything is computed, OS errors are one line, modes follow the umask, nothing is
half-written, and an interrupted ``reproduce --out`` leaves no empty folder it created.

The command line runs in subprocesses inside a temporary folder; devices are never touched
(a FIFO, a folder, symbolic links, /proc and monkeypatched OS errors stand in for them).
"""

import errno
import io
import os
import stat
import subprocess
import sys

import numpy as np
import pytest

from shaketable_lab import io as sio
from shaketable_lab.cli import _Interrupted, main


def cli(tmp_path, *argv, timeout=120, **kw):
    kw.setdefault("stdout", subprocess.PIPE)
    kw.setdefault("stderr", subprocess.PIPE)
    return subprocess.run([sys.executable, "-m", "shaketable_lab", *map(str, argv)],
                          text=True, cwd=tmp_path, timeout=timeout, **kw)


def one_error_line(proc, status=2):
    assert proc.returncode == status, proc.stderr
    assert proc.stderr.count("\n") == 1 and proc.stderr.startswith("shaketable-lab: error: ")
    assert "Traceback" not in proc.stderr
    return proc.stderr


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(".tmp-"))


def run_inprocess(*argv):
    out, err = io.StringIO(), io.StringIO()
    return main(list(argv), out=out, err=err), out.getvalue(), err.getvalue()


def test_a_folder_is_refused(tmp_path):
    (tmp_path / "d").mkdir()
    err = one_error_line(cli(tmp_path, "simulate", "--periods", "1", "--csv", "d"))
    assert "d: is a folder" in err
    assert list((tmp_path / "d").iterdir()) == []


def test_a_fifo_is_refused_without_blocking(tmp_path):
    os.mkfifo(tmp_path / "pipe")
    err = one_error_line(cli(tmp_path, "simulate", "--periods", "1", "--csv", "pipe", timeout=60))
    assert "named pipe (FIFO)" in err
    assert stat.S_ISFIFO(os.lstat(tmp_path / "pipe").st_mode)  # still a FIFO, not replaced


def test_a_symlink_keeps_pointing_at_its_target_which_gets_the_data(tmp_path):
    (tmp_path / "real.csv").write_text("old\n")
    os.symlink("real.csv", tmp_path / "link.csv")
    proc = cli(tmp_path, "simulate", "--periods", "1", "--csv", "link.csv")
    assert proc.returncode == 0, proc.stderr
    assert os.path.islink(tmp_path / "link.csv")
    lines = (tmp_path / "real.csv").read_text().splitlines()
    assert lines[0] == "t,r,x,y,i" and len(lines) == 10_001
    assert leftovers(tmp_path) == []


def test_a_dangling_symlink_is_refused(tmp_path):
    os.symlink("nowhere.csv", tmp_path / "link.csv")
    err = one_error_line(cli(tmp_path, "simulate", "--periods", "1", "--csv", "link.csv"))
    assert "symbolic link to a missing file" in err
    assert not (tmp_path / "nowhere.csv").exists()


def test_a_name_too_long_and_a_path_under_proc_are_one_line(tmp_path):
    err = one_error_line(cli(tmp_path, "simulate", "--periods", "1", "--csv", "x" * 300 + ".csv"))
    assert "bytes long" in err and len(err) < 300
    err = one_error_line(cli(tmp_path, "simulate", "--periods", "1", "--csv",
                             "/proc/shaketable-lab-test.csv"))
    assert "cannot write in /proc" in err


def test_a_missing_folder_and_an_empty_name(tmp_path):
    assert "does not exist" in one_error_line(
        cli(tmp_path, "simulate", "--periods", "1", "--csv", "no/x.csv"))
    e1 = one_error_line(cli(tmp_path, "simulate", "--periods", "1", "--csv", ""))
    e2 = one_error_line(cli(tmp_path, "reproduce", "--out", ""))
    assert "--csv needs a file name" in e1 and "--out needs a folder name" in e2


def test_a_read_only_file_system_is_refused_before_computing(tmp_path, monkeypatch):
    import tempfile

    sim = sys.modules["shaketable_lab.simulation"]

    def read_only(*a, **k):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    def never(**k):
        raise AssertionError("the run started although the destination cannot be written")

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    monkeypatch.setattr(sim, "simulate", never)
    code, out, err = run_inprocess("simulate", "--csv", str(tmp_path / "x.csv"))
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "Read-only file system" in err and str(tmp_path) in err


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only folder anyway")
def test_a_read_only_folder_is_refused(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert "cannot write in" in one_error_line(
            cli(tmp_path, "simulate", "--periods", "1", "--csv", "ro/x.csv"))
    finally:
        ro.chmod(0o755)


def test_reproduce_out_on_an_unwritable_place_fails_before_computing(tmp_path, monkeypatch):
    import tempfile

    import shaketable_lab.reproduction as rep

    def read_only(*a, **k):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    def never(*a, **k):
        raise AssertionError("reproduce ran although --out cannot be written")

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    monkeypatch.setattr(rep, "reproduce", never)
    code, out, err = run_inprocess("reproduce", "--out", str(tmp_path / "figs"))
    assert code == 2 and err.count("\n") == 1 and "Read-only file system" in err
    assert not (tmp_path / "figs").exists()


def test_a_full_disk_while_writing_leaves_nothing_and_is_one_line(tmp_path, monkeypatch):
    target = tmp_path / "x.csv"
    target.write_text("before\n")
    real = np.savetxt
    calls = []

    def fill_up(fh, *a, **k):
        calls.append(1)
        if len(calls) > 1:  # the first chunk is written, then the disk is full
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(fh, *a, **k)

    monkeypatch.setattr(np, "savetxt", fill_up)
    code, out, err = run_inprocess("simulate", "--periods", "10", "--csv", str(target))
    assert code == 1 and err.count("\n") == 1
    assert f"cannot write {target}: No space left on device" in err
    assert target.read_text() == "before\n" and leftovers(tmp_path) == []


def test_standard_output_on_a_full_device_is_one_line(tmp_path):
    with open("/dev/full", "w") as full:
        proc = cli(tmp_path, "simulate", "--periods", "2", stdout=full, stderr=subprocess.PIPE)
    assert proc.returncode == 1
    assert proc.stderr == ("shaketable-lab: error: cannot write standard output: "
                           "No space left on device\n")


def test_a_closed_pipe_exits_quietly(tmp_path):
    for argv in (["simulate", "--periods", "5", "--csv", "-"], ["simulate", "--periods", "2"]):
        proc = subprocess.Popen([sys.executable, "-m", "shaketable_lab", *argv], cwd=tmp_path,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        proc.stdout.close()  # the reader has gone (as after `| head -1`) before anything is written
        err = proc.stderr.read()
        proc.wait(timeout=120)
        assert proc.returncode == 141 and err == "", err


def test_csv_dash_writes_the_same_csv_to_standard_output(tmp_path):
    proc = cli(tmp_path, "simulate", "--periods", "1", "--noise", "1e-5", "--csv", "-")
    assert proc.returncode == 0, proc.stderr
    assert cli(tmp_path, "simulate", "--periods", "1", "--noise", "1e-5",
               "--csv", "f.csv").returncode == 0
    assert proc.stdout == (tmp_path / "f.csv").read_text()
    assert "tracking error" in proc.stderr  # the summary moves to standard error
    assert "--json both write" in one_error_line(
        cli(tmp_path, "simulate", "--periods", "1", "--csv", "-", "--json"))


def test_new_files_follow_the_umask_and_existing_files_keep_their_mode(tmp_path):
    proc = cli(tmp_path, "simulate", "--periods", "1", "--csv", "new.csv",
               preexec_fn=lambda: os.umask(0o027))
    assert proc.returncode == 0, proc.stderr
    assert stat.S_IMODE(os.stat(tmp_path / "new.csv").st_mode) == 0o640
    old = tmp_path / "old.csv"
    old.write_text("x\n")
    old.chmod(0o604)
    sio.write_record(old, {"t": np.arange(3.0)})
    assert stat.S_IMODE(os.stat(old).st_mode) == 0o604
    assert old.read_text().splitlines() == ["t", "0", "1", "2"]


def test_a_loop_of_symbolic_links_is_refused_before_computing(tmp_path, monkeypatch):
    os.symlink("loop2", tmp_path / "loop1")
    os.symlink("loop1", tmp_path / "loop2")
    with pytest.raises(ValueError, match="symbolic links"):
        sio.check_output_path(tmp_path / "loop1", name="--csv")

    def no_simulation(**kw):
        raise AssertionError("the run was computed before the destination was checked")

    monkeypatch.setattr(sys.modules["shaketable_lab.simulation"], "simulate", no_simulation)
    status, out, err = run_inprocess("simulate", "--periods", "1", "--csv",
                                     str(tmp_path / "loop1"))
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and "loop1" in err and "symbolic links" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["loop1", "loop2"]


def test_any_error_looking_the_destination_up_is_one_line(tmp_path):
    (tmp_path / "plain").write_text("a file, not a folder\n")
    err = one_error_line(cli(tmp_path, "simulate", "--periods", "1", "--csv", "plain/out.csv"))
    assert "plain/out.csv" in err
    assert (tmp_path / "plain").read_text() == "a file, not a folder\n"


# ---------------------------------------------------------------------------------------------
# reproduce --out: an interrupted run leaves no empty folder it created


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
    got, out, err = run_inprocess("reproduce", "--out", str(target))
    assert got == code and len(err.splitlines()) == 1
    if existing:  # a folder the user had stays
        assert target.is_dir() and list(target.iterdir()) == []
    else:  # both folders this run created are gone, the parent it did not create stays
        assert not (tmp_path / "figs").exists() and tmp_path.is_dir()
