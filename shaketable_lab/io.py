"""CSV out, and the checks of the paths files are read from and written to.

:class:`Record` is a table of samples held in memory (a mystery table's run, a measurement on
its time grid); :func:`write_record` writes one to a temporary file and renames it, so a failed
write never leaves half a file behind (``simulate --csv`` writes ``t,r,x,y,i``). Files are read
by one reader, :func:`shaketable_lab.measurements.read_measurement`, which reads what the
library writes as well as what a lab's logger exports.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shaketable_lab import _validate

EPOCH_S = 1e6
"""A first time stamp beyond this, s (11.6 days), is a clock time: ``t`` is referred to it
(:mod:`shaketable_lab.measurements`)."""

__all__ = ["EPOCH_S", "Record", "write_record", "write_csv", "write_simulation_csv",
           "check_output_path", "check_input_file", "describe_path"]


@dataclass(frozen=True, eq=False)
class Record:
    """A validated table of samples.

    Attributes
    ----------
    columns : dict of str to numpy.ndarray
        Every column by its header name.
    fs_hz : float
        Sample rate estimated from ``t``, Hz.
    path : str
        Where it was read from (for a record made in memory, such as a
        mystery table's, what it came from).
    """

    columns: dict
    fs_hz: float
    path: str

    @property
    def t(self) -> np.ndarray:
        """The time column, s."""
        return self.columns["t"]

    def to_csv(self, path, *, fmt: str = "%.12g") -> None:
        """Write the record as CSV with its columns in order (:func:`write_record`, atomic).

        Parameters
        ----------
        path : str or pathlib.Path
            Target file; its folder must exist.
        fmt : str
            printf-style number format.
        """
        write_record(path, self.columns, fmt=fmt)

    def column(self, name: str) -> np.ndarray:
        """One column by name; a clear error if there is no such column."""
        if name not in self.columns:
            raise ValueError(f"{self.path}: no column {name!r}; the columns are "
                             f"{', '.join(self.columns)}")
        return self.columns[name]


def check_input_file(path, kind: str = "a file") -> str:
    """The path of a file to read, or one sentence saying why it cannot be read.

    Parameters
    ----------
    path : str or pathlib.Path
        The file (a symbolic link to a regular file is followed).
    kind : str
        What it should be, for the message (``"a CSV file"``, say).

    Returns
    -------
    str
        ``path`` as a string.

    Raises
    ------
    ValueError
        ``"<path>: is a folder, not a CSV file"`` (a device, a FIFO, a link to
        nothing: see :func:`describe_path`), ``"<path>: no such file"`` or
        ``"<path>: cannot read it (Permission denied)"``.
    """
    path = os.fspath(path)
    what = describe_path(path)
    if what is not None:
        raise ValueError(f"{path}: is {what}, not {kind}")
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    try:  # a file without read permission is bad input, said as such (not "cannot write")
        with open(path, "rb"):
            pass
    except OSError as exc:
        raise ValueError(f"{path}: cannot read it ({exc.strerror or exc})") from None
    return path


def describe_path(path) -> str | None:
    """What a path is when it is not a regular file (``"a folder"``, ``"a device"``, …), else ``None``.

    A symbolic link is followed; a link to nothing is ``"a symbolic link to a missing file"``;
    a path that does not exist gives ``None``.

    Parameters
    ----------
    path : str or pathlib.Path
        The path to look at (nothing is opened).

    Returns
    -------
    str or None
    """
    path = os.fspath(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return "a symbolic link to a missing file" if os.path.islink(path) else None
    except OSError:
        return None
    mode = st.st_mode
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISFIFO(mode):
        return "a named pipe (FIFO)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def check_output_path(path, *, name: str = "path") -> Path:
    """Check, before anything is computed, that ``path`` can be written as a regular file.

    The target may be a new file in an existing folder, an existing regular
    file, or a symbolic link to one (the link is kept and its target is
    written).  Refused, with a one-sentence :class:`ValueError` naming the
    path: an empty name, a folder, a device, a FIFO or socket, a link to a
    missing file, a missing folder, a loop of symbolic links (or any other
    error from looking the path up), a name longer than the file system
    allows, a read-only file, and a folder where no file can be created
    (read-only file system, no permission, ``/proc``).

    Parameters
    ----------
    path : str or pathlib.Path
    name : str
        The parameter or option to name when the path is empty.

    Returns
    -------
    pathlib.Path
        The file that will be replaced (the link's target for a link).
    """
    if not isinstance(path, (str, os.PathLike)):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a file name (str or path), got {type(path).__name__}", name)
    text = os.fspath(path)
    if not str(text).strip():
        raise _validate.ParameterError("{0} needs a file name, got an empty one", name)
    if str(text).endswith(("/", os.sep)) or (os.altsep and str(text).endswith(os.altsep)):
        raise _validate.ParameterError(
            f"{{0}} {_validate.literal(text)}: names a folder (it ends in a separator); give the "
            "name of the file to write, for example "
            f"{_validate.literal(os.path.join(str(text), 'run.csv'))}", name)
    try:  # a loop of links (ELOOP), a file used as a folder (ENOTDIR), no permission, …
        os.stat(text)
    except FileNotFoundError:
        pass  # a new file, or a link to a missing one (described below)
    except OSError as exc:
        if exc.errno != errno.ENAMETOOLONG:  # a name too long is measured below
            raise ValueError(f"{text}: cannot be written ({exc.strerror or exc})") from None
    what = describe_path(text)
    if what is not None:
        raise ValueError(f"{text}: is {what}; give the name of a regular file to write")
    target = Path(os.path.realpath(text)) if os.path.islink(text) else Path(text)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise ValueError(f"{text}: the folder {folder} does not exist")
    try:
        name_max = os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        name_max = 255
    size = len(os.fsencode(target.name))
    if size > name_max:
        raise ValueError(f"{text[:60]}…: the file name is {size} bytes long; this file system "
                         f"allows {name_max}")
    if target.exists() and not os.access(target, os.W_OK):
        raise ValueError(f"{text}: the file is read-only")
    try:  # can a file be created there at all (read-only file system, permissions, /proc)?
        fd, probe = tempfile.mkstemp(prefix=".tmp-", suffix=".probe", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ValueError(f"{text}: cannot write in {folder} ({exc.strerror or exc})") from None
    return target


def _umask() -> int:
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)  # no /proc: read it by setting it (and restoring it at once)
    os.umask(mask)
    return mask


def _columns_for_writing(columns: dict):
    if not isinstance(columns, dict) or not columns:
        raise _validate.ParameterTypeError("{0} must be a non-empty dict of name -> 1-D array",
                                           "columns")
    names = [str(n) for n in columns]
    arrays = [_validate.real_array(f"column {n!r}", columns[n], finite=False) for n in columns]
    if len({a.shape for a in arrays}) != 1 or arrays[0].ndim != 1:
        raise ValueError("all columns must be 1-D arrays of one length")
    return names, arrays


_ROWS_PER_CHUNK = 65_536


def _keep_owner(tmp, old) -> None:
    """As root on POSIX, give the replacement the replaced file's owner (Windows has no owners)."""
    geteuid = getattr(os, "geteuid", None)  # absent on Windows
    if geteuid is not None and hasattr(os, "chown") and geteuid() == 0 \
            and (old.st_uid, old.st_gid) != (0, 0):
        os.chown(tmp, old.st_uid, old.st_gid)


def write_csv(stream, columns: dict, *, fmt: str = "%.12g") -> None:
    """Write columns as CSV (a header row, then one row per sample) to an open text stream.

    The one CSV writer: :func:`write_record` uses it on its temporary file,
    the command line on standard output (``--csv -``).  Rows are formatted in
    chunks, so the memory it adds stays small whatever the length.

    Parameters
    ----------
    stream : file-like
        Open for writing text.
    columns : dict of str to array_like
        Name -> 1-D array, equal lengths.
    fmt : str
        printf-style number format.
    """
    names, arrays = _columns_for_writing(columns)
    stream.write(",".join(names) + "\n")
    n = arrays[0].size
    for start in range(0, n, _ROWS_PER_CHUNK):
        block = np.column_stack([a[start:start + _ROWS_PER_CHUNK] for a in arrays])
        np.savetxt(stream, block, delimiter=",", fmt=fmt)


def write_record(path, columns: dict, *, fmt: str = "%.12g") -> None:
    """Write columns (name -> 1-D array, equal lengths) as CSV, atomically.

    The data go to a temporary file beside the target, which then replaces
    it in one rename: an interrupted or failed write (a full disk, Ctrl-C,
    SIGTERM) removes the temporary file and leaves the target as it was.
    Only regular files are written (:func:`check_output_path`): a symbolic
    link keeps pointing at its target, which receives the data; a device, a
    folder or a FIFO is refused.  A new file gets the mode ``0666`` less the
    umask, an existing file keeps its mode (and, for root, its owner).

    Parameters
    ----------
    path : str or pathlib.Path
        Target file; its folder must exist.
    columns : dict of str to array_like
    fmt : str
        printf-style number format.

    Raises
    ------
    ValueError
        If the columns differ in length or are not real numbers, or the
        target cannot be written (see :func:`check_output_path`).
    OSError
        If writing fails on the way (a full disk, say); nothing is left behind.
    """
    target = check_output_path(path)
    names, arrays = _columns_for_writing(columns)
    folder = target.parent if str(target.parent) else Path(".")
    try:
        old = os.stat(target)
    except FileNotFoundError:
        old = None
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".csv", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            write_csv(fh, dict(zip(names, arrays)), fmt=fmt)
        if old is None:
            os.chmod(tmp, 0o666 & ~_umask())
        else:
            os.chmod(tmp, stat.S_IMODE(old.st_mode))
            _keep_owner(tmp, old)
        os.replace(tmp, target)
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError) and exc.filename is None:  # say which file failed
            raise OSError(exc.errno, exc.strerror or str(exc), os.fspath(path)) from exc
        raise


def write_simulation_csv(path, result) -> None:
    """Write a :class:`~shaketable_lab.simulation.SimulationResult` as ``t,r,x,y,i``.

    Parameters
    ----------
    path : str or pathlib.Path
    result : SimulationResult
    """
    write_record(path, {"t": result.t, "r": result.r, "x": result.x, "y": result.y, "i": result.i})
