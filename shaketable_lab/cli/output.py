"""What the command line writes: JSON and text on standard output, CSV files, result folders.

Every file goes through :mod:`shaketable_lab.io`'s atomic writers; a folder of results is
written beside its destination and renamed into place, so an interrupted command leaves nothing
half-written.
"""

from __future__ import annotations

import json
import math
import os
import time

from shaketable_lab.cli.parser import UsageError

__all__ = ["jsonable", "print_json", "csv_destination", "write_csv_output", "real_table_lines",
           "ProgressBar", "checked_folder"]


def jsonable(value):
    """``value`` with every non-finite float (nan, ±inf) replaced by None, as JSON allows.

    Parameters
    ----------
    value : object
        A number, string, or dict/list/tuple of them, nested.
    """
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    return value


def print_json(obj, out):
    """Write ``obj`` as JSON indented by two spaces, non-finite numbers as null.

    Parameters
    ----------
    obj : object
        What to write (see :func:`jsonable`).
    out : file
        The text stream written to.
    """
    out.write(json.dumps(jsonable(obj), indent=2) + "\n")


def csv_destination(a):
    """``None`` (no CSV), ``"-"`` (standard output) or the checked file, before any computing.

    Parameters
    ----------
    a : argparse.Namespace
        The parsed arguments (``csv`` and ``json`` are read).
    """
    from shaketable_lab.io import check_output_path

    if a.csv is None:
        return None
    if a.csv == "-":
        if a.json:
            raise UsageError("--csv - and --json both write to standard output; give --csv a "
                             "file name, or leave one out")
        return "-"
    return check_output_path(a.csv, name="--csv")


def write_csv_output(dest, columns, out):
    """Write the CSV to a file (atomically) or to standard output; nothing for ``None``.

    Parameters
    ----------
    dest : str or None
        What :func:`csv_destination` returned.
    columns : dict
        Column name → 1-D array, in order.
    out : file
        Standard output, for ``dest == "-"``.
    """
    from shaketable_lab.io import write_csv, write_record

    if dest == "-":
        write_csv(out, columns)
    elif dest is not None:
        write_record(dest, columns)


def real_table_lines(summary: dict) -> list:
    """What the real-table options did, one line each (nothing for the ideal table).

    Parameters
    ----------
    summary : dict
        A run's summary as ``simulate --json`` writes it.
    """
    lines = []
    limits = summary.get("limits") or {}
    checked = [f"{label} {fmt.format(limits[key])}" for key, label, fmt in (
        ("stroke_m", "stroke", "±{:g} m"), ("velocity_m_s", "velocity", "≤ {:g} m/s"),
        ("acceleration_m_s2", "acceleration", "≤ {:.4g} m/s²")) if limits.get(key)]
    if summary.get("table") or checked:
        name = f"table {summary['table']}: " if summary.get("table") else ""
        lines.append(f"{name}reference checked against {', '.join(checked) or 'no limits'}")
    if summary.get("encoder_resolution_m"):
        lines.append(f"encoder: position rounded to {1e6 * summary['encoder_resolution_m']:.4g} µm")
    if summary.get("delay_samples"):
        lines.append(f"computation delay: {summary['delay_samples']} samples "
                     f"({1e3 * summary['delay_samples'] / summary['fs_hz']:.4g} ms)")
    limit = summary.get("current_limit_a")
    if limit:
        frac = summary["current_clipped_fraction"]
        if frac > 0:
            lines.append(f"current limit ±{limit:g} A reached: clipped in {100 * frac:.3g} % "
                         "of the samples")
        else:
            lines.append(f"current limit ±{limit:g} A not reached")
    return lines


class ProgressBar:
    """A progress bar on standard error, shown once a run takes more than a second.

    Parameters
    ----------
    stream : file
        Where the bar is drawn; nothing is drawn unless it is a terminal.
    """

    def __init__(self, stream):
        self.stream = stream
        self.start = time.perf_counter()
        self.shown = False

    def __call__(self, done, total):
        if not self.stream.isatty() or time.perf_counter() - self.start < 1.0:
            return
        frac = min(done / total, 1.0)
        bar = "#" * int(30 * frac)
        self.stream.write(f"\rtuning [{bar:<30}] {done}/{total} runs")
        self.stream.flush()
        self.shown = True

    def close(self):
        if self.shown:
            self.stream.write("\n")


def checked_folder(path: str) -> str:
    """A folder to write into: it exists (or its nearest existing parent does) and takes files.

    Parameters
    ----------
    path : str
        The ``--out`` folder.
    """
    import tempfile

    from shaketable_lab.io import describe_path

    if not path.strip():
        raise UsageError("--out needs a folder name, got an empty one")
    what = describe_path(path)
    if os.path.exists(path) and not os.path.isdir(path) or what not in (None, "a folder"):
        raise UsageError(f"--out {path}: is {what or 'a file'}, not a folder")
    probe_in = os.path.abspath(path)
    while not os.path.isdir(probe_in):
        parent = os.path.dirname(probe_in)
        if os.path.exists(probe_in) or parent == probe_in:
            raise UsageError(f"--out {path}: {probe_in} is not a folder")
        probe_in = parent
    try:
        fd, probe = tempfile.mkstemp(prefix=".tmp-", suffix=".probe", dir=probe_in)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UsageError(f"--out {path}: cannot write in {probe_in} "
                         f"({exc.strerror or exc})") from None
    return path
