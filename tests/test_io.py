"""The CSV writer and the path checks of :mod:`shaketable_lab.io` (files are read by
:func:`shaketable_lab.measurements.read_measurement`, tested in ``test_measurements_reading.py``).

Paths: :func:`~shaketable_lab.io.check_input_file` expects "a file" unless told;
:func:`~shaketable_lab.io.describe_path` has exact words for a link to nothing and for a socket;
:func:`~shaketable_lab.io.check_output_path` names the type given in its type error, measures a
name longer than the file system allows, and probes with a hidden ``.tmp-*.probe`` beside the
target.

Writing (:func:`~shaketable_lab.io.write_csv`, :func:`~shaketable_lab.io.write_record`): atomic,
only regular files (a device or a read-only file is refused, never replaced), the default
``%.12g`` format (lower-case ``e``, ``nan``, ``inf``), NaN and infinite values written rather than
refused, UTF-8 whatever the locale, the temporary file a hidden ``.tmp-*.csv`` beside the target;
a new file's mode ``0666`` less the umask, read without setting the umask (which other threads
share), and without ``/proc/self/status`` (not Linux) read by setting and restoring it; for root,
an existing file's owner *and* group kept (a root-owned file of group 1 included).
"""

import builtins
import io
import locale
import os
import re
import socket
import stat
from contextlib import contextmanager

import numpy as np
import pytest
from fs_support import assert_one_hidden_probe_removed, umask, unlinks_seen

import shaketable_lab.io as sio
from shaketable_lab._validate import ParameterTypeError
from shaketable_lab.io import (check_input_file, check_output_path, describe_path,
                               write_csv, write_record)
from shaketable_lab.measurements import read_measurement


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


def test_write_is_atomic(tmp_path):
    with pytest.raises(ValueError):
        write_record(tmp_path / "x.csv", {"t": np.arange(3), "y": np.arange(4)})
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(ValueError, match="does not exist"):
        write_record(tmp_path / "no" / "x.csv", {"t": np.arange(3)})


def test_overwriting_a_csv_needs_no_posix_only_call(tmp_path, monkeypatch):
    """Windows has no os.geteuid / os.chown: replacing an existing CSV must not need them."""
    import os

    from shaketable_lab.io import write_record

    target = tmp_path / "run.csv"
    write_record(target, {"t": [0.0, 0.001, 0.002], "y": [1.0, 2.0, 3.0]})
    monkeypatch.delattr(os, "geteuid", raising=False)
    monkeypatch.delattr(os, "chown", raising=False)
    write_record(target, {"t": [0.0, 0.001, 0.002], "y": [3.0, 4.0, 5.0]})
    assert list(read_measurement(target).column("y")) == [3.0, 4.0, 5.0]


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


# ---------------------------------------------------------------------------------------------
# check_input_file, describe_path and check_output_path


def test_check_input_file_default_kind_is_a_file(tmp_path):
    """Unless ``kind`` is given, a folder is "not a file"."""
    with pytest.raises(ValueError) as info:
        check_input_file(tmp_path)
    assert str(info.value) == f"{tmp_path}: is a folder, not a file"


def test_describe_path_of_a_link_to_nothing(tmp_path):
    link = tmp_path / "dangling.csv"
    link.symlink_to(tmp_path / "missing.csv")
    assert describe_path(link) == "a symbolic link to a missing file"
    assert describe_path(tmp_path / "missing.csv") is None  # a path that does not exist


@pytest.mark.skipif(not hasattr(socket, "AF_UNIX"), reason="no Unix sockets here")
def test_describe_path_of_a_socket(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a short relative name: AF_UNIX paths are limited to ~100 bytes
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sock:
        sock.bind("s.sock")
        assert describe_path("s.sock") == "a socket"
        assert describe_path(tmp_path / "s.sock") == "a socket"


@pytest.mark.parametrize("path, kind", [(3, "int"), (None, "NoneType"), (b"x.csv", "bytes")])
def test_check_output_path_type_error_names_the_type_given(path, kind):
    with pytest.raises(ParameterTypeError) as info:
        check_output_path(path, name="--csv")
    assert str(info.value) == f"--csv must be a file name (str or path), got {kind}"
    assert info.value.parameters == ("--csv",)


def test_check_output_path_too_long_a_name_is_measured(tmp_path):
    """A name past NAME_MAX: the message gives its length in bytes and the file system's limit."""
    name_max = os.pathconf(tmp_path, "PC_NAME_MAX")
    text = str(tmp_path / ("é" * name_max + ".csv"))  # 2 bytes per é
    with pytest.raises(ValueError) as info:
        check_output_path(text)
    size = 2 * name_max + 4
    assert str(info.value) == (f"{text[:60]}…: the file name is {size} bytes long; "
                               f"this file system allows {name_max}")


def test_check_output_path_probe_is_a_hidden_tmp_file(tmp_path):
    """The write probe (left behind only by a run killed mid-check) is a hidden ``.tmp-*.probe``."""
    with unlinks_seen() as seen:
        assert check_output_path(tmp_path / "run.csv") == tmp_path / "run.csv"
    assert_one_hidden_probe_removed(seen, tmp_path)


# ---------------------------------------------------------------------------------------------
# writing: the format, the temporary file, only regular files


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


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(".tmp-"))


def test_a_device_is_refused(tmp_path, monkeypatch):
    target = tmp_path / "dev"
    target.write_text("x")
    real_stat = os.stat

    def fake_stat(path, *a, **k):  # report a character device, as /dev/null would
        st = real_stat(path, *a, **k)
        if os.fspath(path) == os.fspath(target):
            return os.stat_result((stat.S_IFCHR | 0o666,) + tuple(st)[1:])
        return st

    monkeypatch.setattr(os, "stat", fake_stat)
    with pytest.raises(ValueError, match="is a device"):
        sio.write_record(target, {"t": np.arange(3.0)})
    assert target.read_text() == "x"


def test_a_read_only_file_is_not_replaced(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root may write any file")
    f = tmp_path / "ro.csv"
    f.write_text("keep\n")
    f.chmod(0o444)
    with pytest.raises(ValueError, match="read-only"):
        sio.write_record(f, {"t": np.arange(3.0)})
    assert f.read_text() == "keep\n"


def test_api_writer_types_and_lengths(tmp_path):
    with pytest.raises(TypeError, match="columns"):
        sio.write_record(tmp_path / "x.csv", [1, 2, 3])
    with pytest.raises(TypeError, match="column 'y'"):
        sio.write_record(tmp_path / "x.csv", {"y": np.array([1j, 2j])})
    with pytest.raises(TypeError, match="path"):
        sio.write_record(None, {"t": np.arange(3.0)})
    assert leftovers(tmp_path) == [] and list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------------------------
# writing: mode, owner and group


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


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0,
                    reason="only root can give a file to another owner")
@pytest.mark.parametrize("uid, gid", [(0, 1), (0, 5678), (1234, 0), (1234, 1)])
def test_root_keeps_the_owner_and_group_of_an_existing_file(tmp_path, uid, gid):
    """Replacing a file as root keeps its owner and group, whichever of them is not root's."""
    path = tmp_path / "theirs.csv"
    path.write_text("x\n")
    os.chown(path, uid, gid)
    path.chmod(0o640)
    write_record(path, {"t": np.arange(3.0)})
    st = os.stat(path)
    assert (st.st_uid, st.st_gid) == (uid, gid)
    assert stat.S_IMODE(st.st_mode) == 0o640


def _proc_umask():
    """The umask from /proc/self/status (None where there is none), read without setting it."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    return None


@pytest.mark.parametrize("mask, mode", [(0o027, 0o640), (0o077, 0o600)])
def test_write_record_without_proc_still_gives_0666_less_the_umask(tmp_path, monkeypatch,
                                                                   mask, mode):
    """/proc/self/status unreadable: the mode is still 0666 & ~umask, the umask kept."""
    def no_proc(file, *args, **kwargs):
        if os.fspath(file) == "/proc/self/status":
            raise FileNotFoundError(2, "No such file or directory", file)
        return builtins.open(file, *args, **kwargs)

    path = tmp_path / "new.csv"
    with umask(mask):
        monkeypatch.setattr(sio, "open", no_proc, raising=False)
        write_record(path, {"t": np.arange(3.0)})
        monkeypatch.undo()
        after = _proc_umask()
        if after is None:  # no /proc here either: read it the only other way
            after = os.umask(mask)
            os.umask(after)
    assert stat.S_IMODE(os.stat(path).st_mode) == mode
    assert after == mask


def test_an_input_that_cannot_be_read_is_bad_input_not_a_failed_write(tmp_path, monkeypatch):
    """An unreadable input said "cannot write" and exited 1; it is named as a read (exit 2).
    (Root reads any file, so the refusal is simulated at the open call.)"""
    import builtins

    from shaketable_lab import io as sio
    from shaketable_lab.cli import main

    path = tmp_path / "locked.csv"
    path.write_text("t,r,y\n0,0,0\n")
    real_open = builtins.open

    def locked(file, *a, **k):
        if os.fspath(file) == str(path):
            raise PermissionError(13, "Permission denied", str(path))
        return real_open(file, *a, **k)

    monkeypatch.setattr(builtins, "open", locked)
    with pytest.raises(ValueError, match=r"locked.csv: cannot read it \(Permission denied\)"):
        sio.check_input_file(path)
    import io as _io

    err = _io.StringIO()
    assert main(["analyze", str(path), "--f0", "1"], out=_io.StringIO(), err=err) == 2
    assert "cannot read it (Permission denied)" in err.getvalue()
