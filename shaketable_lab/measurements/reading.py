"""Reading real exports: text files here, MATLAB files in :mod:`._matlab`, then the time grid.

:func:`read_measurement` reads text files (any separator or an Excel ``sep=`` line, decimal
commas, a byte-order mark, quoted headers, ``#`` comments, a units row, a last line cut off
mid-write) and MATLAB files (:mod:`~shaketable_lab.measurements._matlab`); it finds the time
column (:mod:`~shaketable_lab.measurements.time_columns`) and hands the stamps to
:mod:`~shaketable_lab.measurements.timing` for the nominal grid. Plain CSV bodies go through
pyarrow's streaming reader (:mod:`~shaketable_lab.measurements._fast_csv`), the rest through
pandas' C engine, whose messages name the line. pandas and scipy.io are imported on use.
"""

from __future__ import annotations

import dataclasses
import os
import re

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.measurements._archives import archive_kind, unpacked
from shaketable_lab.measurements._fast_csv import _read_pyarrow
from shaketable_lab.measurements._matlab import _read_mat
from shaketable_lab.measurements.record import Measurement, _invisible
from shaketable_lab.measurements.time_columns import (NO_TIME, TIME_UNITS, _pick_time,
                                                      _stamps_on_rate, _time_unit_of)
from shaketable_lab.measurements.timing import regularize

__all__ = ["TIME_UNITS", "MAX_COLUMNS", "NO_TIME", "read_measurement"]

def read_measurement(path, *, time: str | None = None, time_unit: str | None = None,
                     fs_hz: float | None = None, fill_gaps: str | None = None,
                     dedupe: bool = False, drop=(), jitter_limit: float = 0.01,
                     decimal: str | None = None, thousands="auto",
                     columns=None) -> Measurement:
    """Read a measured record (text or MATLAB) and place it on its nominal time grid.

    Parameters
    ----------
    path : str or pathlib.Path
        A text export (any extension; a LabVIEW ``.lvm`` too), a MATLAB file (v5 to v7.3), or
        either gzipped or as the one file of a zip, each found by its content.
    time : str or None
        The time column by name (default: the first of ``t``, ``time``,
        ``Time (s)``, ``time_s``, … in any case that is not dropped); ``"none"``: no column is
        the time, the grid comes from ``fs_hz``.
    time_unit : str or None
        ``s``, ``ms`` or ``us``; overrides a unit in the header.
    fs_hz : float or None
        Sample rate, Hz: needed for a file without a time column. Beside a time column found
        by its name it sets the grid when the column counts samples or holds one stamp per
        grid point (stamps rounded coarser than the period), with a note; otherwise the stamps
        are used and must agree with it. Beside a column named by ``time`` the stamps are used.
    fill_gaps : str or None
        ``"interpolate"`` fills missing samples linearly; default: refuse gaps.
    dedupe : bool
        Remove rows that repeat the previous time stamp; default: refuse them.
    drop : iterable of str
        Columns to ignore (a text status column, for instance).
    jitter_limit : float
        Largest accepted deviation of a stamp from the grid, in sample periods (default 0.01).
    decimal : str or None
        The decimal mark of a text file, ``"."`` or ``","``; default: decided from the first
        rows of the body (:func:`~shaketable_lab.measurements.numbers.number_format`).
    thousands : str or None
        The digit-grouping mark, ``"."``, ``","`` or None (none); default ``"auto"``: decided
        with the decimal mark. A file where both readings stay possible is refused.

    columns : sequence of str or None
        Names for the columns of a text file without a header row (its first row is then
        data), for example ``["t", "r", "y", "i"]``; refused for a file that has a header.

    Returns
    -------
    Measurement

    Raises
    ------
    ValueError
        One sentence naming the file, and the line and column where there is one.
    """
    from shaketable_lab.io import check_input_file

    if not isinstance(path, (str, os.PathLike)):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a file name (str or path), got {type(path).__name__}", "path")
    path = check_input_file(os.fspath(path), "a file (a measured record: a text, MATLAB, .gz or "
                                             ".zip file)")
    jitter_limit = _validate.at_most("jitter_limit", _validate.nonnegative("jitter_limit", jitter_limit),
                                    0.5, why="half a sample period")
    if time_unit is not None and time_unit not in TIME_UNITS:
        raise ValueError(f"time_unit must be one of s, ms, us, got {time_unit!r}")
    if fs_hz is not None:
        fs_hz = _validate.positive("fs_hz", fs_hz)
    if fill_gaps not in (None, "interpolate"):
        raise ValueError(f"fill_gaps must be None or 'interpolate', got {fill_gaps!r}")
    if decimal not in (None, ".", ","):
        raise ValueError(f"decimal must be '.' or ',' (or None: from the file), got {decimal!r}")
    if thousands not in ("auto", None, ".", ","):
        raise ValueError(f"thousands must be 'auto', None, '.' or ',', got {thousands!r}")
    if isinstance(drop, (str, bytes)) or not hasattr(drop, "__iter__"):
        raise _validate.ParameterTypeError(
            f"{{0}} must be a list of column names, got {type(drop).__name__} "
            f"{_validate.show(drop)} (a single name: drop=[{_validate.literal(repr(drop))}])",
            "drop")
    drop = set(drop)
    if columns is not None:
        if isinstance(columns, (str, bytes)) or not all(isinstance(c, str) for c in columns):
            raise _validate.ParameterTypeError(
                f"{{0}} must be a list of column names, got {_validate.show(columns)}", "columns")
        columns = [c.strip() for c in columns]
        if len(set(columns)) != len(columns) or "" in columns:
            raise ValueError(f"columns must name every column once, got {','.join(columns)}")
    kind = archive_kind(path)
    if kind is not None:
        options = dict(time=time, time_unit=time_unit, fs_hz=fs_hz, fill_gaps=fill_gaps,
                       dedupe=dedupe, drop=drop, jitter_limit=jitter_limit, decimal=decimal,
                       thousands=thousands, columns=columns)
        with unpacked(path, kind) as (inner, member):
            shown = f"{path} ({member})"
            try:
                m = read_measurement(inner, **options)
            except ValueError as exc:  # name the archive, not the temporary copy
                raise ValueError(str(exc).replace(inner, shown)) from None
        return dataclasses.replace(m, path=path, format=f"{m.format}, {kind} of {member}")
    if path.lower().endswith(".mat") or _is_matlab(path):
        if columns is not None:
            raise ValueError(f"{path}: a MATLAB file names its own signals; columns= (--columns) "
                             "is for a text file without a header")
        fmt, names, t_raw, data, units, line_of, t_unit, notes = _read_mat(path, time, fs_hz)
    else:
        fmt, names, t_raw, data, units, line_of, t_unit, notes = _read_text(
            path, time, fs_hz, drop, decimal, thousands, columns)
    keep = [j for j, n in enumerate(names) if n not in drop]
    if len(keep) < len(names):
        names, data = [names[j] for j in keep], np.asfortranarray(data[:, keep])
    if not names:
        raise ValueError(f"{path}: no signal columns besides the time")
    if time_unit is not None:
        t_unit = time_unit
    n_rows = data.shape[0]
    if n_rows < 3:
        raise ValueError(f"{path}: at least 3 rows of samples are needed, got {n_rows}")
    if t_raw is None:
        if fs_hz is None:
            raise ValueError(f"{path}: no time column (t, time, Time (s), time_s, …) among "
                             f"{', '.join(names)}: choose one (--time COL) or give the sample "
                             "rate (--fs HZ)")
        t = np.arange(n_rows) / fs_hz
        return Measurement(t, {n: data[:, j].copy() for j, n in enumerate(names)}, fs_hz, path,
                           fmt, None, "s", 0.0, 0, 0, units, tuple(notes))
    t_col, t_raw = t_raw
    t = t_raw if TIME_UNITS[t_unit] == 1.0 else t_raw * TIME_UNITS[t_unit]
    del t_raw
    if fs_hz is not None and time is None:
        # a rate given beside a column found by its name: the rate sets the grid when the
        # column counts samples or holds one stamp per grid point (stamps rounded coarser than
        # the period, 1024 Hz written with %.4f); otherwise the stamps are read as stamps
        on_grid = _stamps_on_rate(t, t_col, fs_hz)
        if on_grid is not None:
            t = np.arange(n_rows) / fs_hz
            return Measurement(t, {n: data[:, j] for j, n in enumerate(names)}, fs_hz, path, fmt,
                               None, "s", 0.0, 0, 0, units, tuple(notes + [on_grid]))
    t, data, jitter, filled, removed, more, longest = regularize(
        t, data, path=path, line_of=line_of, fill_gaps=fill_gaps, dedupe=dedupe,
        jitter_limit=jitter_limit)
    fs = 1.0 / (t[1] - t[0]) if t.size > 1 else float("nan")
    if fs_hz is not None and abs(fs - fs_hz) > 1e-3 * fs_hz:
        raise ValueError(f"{path}: the time column {t_col!r} gives fs = {fs:.6g} Hz, not the "
                         f"--fs {fs_hz:g} Hz given; leave out --fs to use the stamps, check their "
                         "unit (--time-unit), or ignore them (--time none)")
    return Measurement(t, {n: data[:, j] for j, n in enumerate(names)}, float(fs), path, fmt,
                       t_col, t_unit, jitter, filled, removed, units, tuple(notes + more),
                       longest)


def _is_matlab(path) -> bool:
    """A MATLAB file whatever its name: its text header starts with ``MATLAB``."""
    with open(path, "rb") as fh:
        return fh.read(6) == b"MATLAB"


def _split_header(line: str, sep: str) -> list:
    import csv
    import shlex

    if sep is None:
        try:
            fields = shlex.split(line)
        except ValueError:
            fields = line.split()
    else:
        try:
            fields = next(csv.reader([line], delimiter=sep, quotechar='"'))
        except csv.Error as exc:  # a stray carriage return or NUL: not a text export
            raise ValueError(f"cannot be read as a separated text file ({exc}); old Mac line "
                             "endings (CR only) or binary data are not supported: re-save it "
                             "with LF or CRLF line ends") from None
    return [f.strip().strip('"').strip("'").strip() for f in fields]


def _sniff(header: str, first: str, declared: str | None = None):
    outside = re.sub(r'"[^"]*"', "", header)
    if declared is not None:
        sep = declared
    elif "\t" in outside:
        sep = "\t"
    elif ";" in outside:
        sep = ";"
    elif "," in outside:
        sep = ","
    else:
        sep = None  # whitespace
    decimal = "," if sep != "," and re.search(r"\d,\d", first) else "."
    return sep, decimal


def _is_number(text: str, decimal: str) -> bool:
    try:
        float(text.replace(decimal, ".") if decimal != "." else text)
    except ValueError:
        return False
    return True


def _looks_numeric(text: str) -> bool:
    """A field that is a number in some notation (quoted, decimal point or comma, grouped)."""
    s = text.strip().strip('"').strip()
    return any(_is_number(s.replace(g, ""), d) for d, g in ((".", ""), (",", ""), (",", "."), (".", ",")))


MAX_LINE_BYTES = 4 * 2**20
"""Longest header, units row or first data row read, bytes (a row of 64 numbers is ~1.5 kB)."""

_HEAD_BYTES = 1 << 16  # the header region is read and decoded here; the body goes to the parser
MAX_COLUMNS = 1000
"""Most columns a text export may have (a record holds a handful; 10^5 columns of 5 rows took a
minute and 1.9 GB before this limit)."""


def _head_lines(path):
    """The first three lines that are not blank (nor a leading '#' comment, nor Excel's
    ``sep=;`` line), with offsets.

    Returns ``(lines, encoding, notes, sep)`` with ``lines`` a list of
    ``(line number, text, byte offset of the next line, byte offset of the line)`` and ``sep`` the separator an Excel
    ``sep=`` line declares (None without one).
    """
    notes, sep, lvm = [], None, None
    with open(path, "rb") as fh:
        head = fh.read(_HEAD_BYTES)
        start = 0
        if head.startswith(b"\xef\xbb\xbf"):
            start = 3
            notes.append("a UTF-8 byte-order mark was removed")
        encoding = "utf-8"
        pos, line_no, lines, searched = start, 0, [], start
        while len(lines) < 3:
            end = head.find(b"\n", max(pos, searched))  # each byte searched once: no n² scan
            if end < 0:
                searched = len(head)
                if searched - pos > MAX_LINE_BYTES:  # a header or first row this long is no export
                    raise ValueError(
                        f"{path}: line {line_no + 1} is longer than {MAX_LINE_BYTES // 2**20} MiB "
                        "without a line end: not a text export of a record (a binary or damaged "
                        "file?)")
                more = fh.read(_HEAD_BYTES)
                if more:
                    head += more
                    continue
                end = len(head)
            if pos >= len(head):
                break
            line_no += 1
            chunk = head[pos:end]
            try:
                line = chunk.decode(encoding)
            except UnicodeDecodeError:
                encoding = "latin-1"
                notes.append("not UTF-8: read as Latin-1")
                line = chunk.decode(encoding)
            line = line.rstrip("\r")
            stripped = line.strip()
            if not lines and lvm is None and stripped.startswith("LabVIEW Measurement"):
                lvm = {"ends": 0, "sep": "\t", "decimal": None, "line": line_no}
                pos = end + 1
                continue
            if lvm is not None and not lines:  # LabVIEW's header blocks, up to the channel names
                key, _, value = line.partition("\t")
                key, value = key.strip(), value.strip()
                if key == "Separator":
                    lvm["sep"] = {"Tab": "\t", "Comma": ",", "Semicolon": ";"}.get(value, "\t")
                elif key == "Decimal_Separator" and value in (".", ","):
                    lvm["decimal"] = value
                elif key == "***End_of_Header***":
                    lvm["ends"] += 1
                if not (key == "X_Value" or (lvm["ends"] >= 2 and stripped
                                              and key != "***End_of_Header***")):
                    pos = end + 1
                    continue
            declared = re.fullmatch(r"sep=(.)", line.strip(" "), re.I) if not lines else None
            if declared and declared.group(1) in ",;\t":  # Excel's separator line
                sep = declared.group(1)
                notes.append(f"line {line_no}: the separator is declared "
                             f"({'sep=tab' if sep == chr(9) else stripped})")
            elif stripped and not (not lines and stripped.startswith("#")):
                lines.append((line_no, line, end + 1, pos))
            pos = end + 1
    hints = {"sep": sep}
    if lvm is not None:
        hints = {"sep": lvm["sep"], "decimal": lvm["decimal"], "time": "X_Value",
                 "format": "LabVIEW measurement"}
        notes.append(f"LabVIEW measurement file: its header blocks (from line {lvm['line']}) "
                     "were skipped")
    return lines, encoding, notes, hints


def _read_text(path, time, fs_hz, drop, decimal_given=None, thousands_given="auto", columns=None):
    import pandas as pd

    from shaketable_lab.measurements.numbers import number_format, sample_body

    lines, encoding, notes, hints = _head_lines(path)
    declared = hints["sep"]
    if "time" in hints:  # LabVIEW: X_Value is the time
        time = hints["time"] if time is None else time
        decimal_given = hints["decimal"] if decimal_given is None else decimal_given
    if not lines:
        raise ValueError(f"{path}: the file is empty")
    header_no, header, body_start, _ = lines[0]
    first = lines[1][1] if len(lines) > 1 else ""
    sep, decimal = _sniff(header, first, declared)
    if "\r" in header or "\x00" in header:
        raise ValueError(f"{path}: line {header_no}: a carriage return or NUL inside the line: old "
                         "Mac line endings (CR only) or binary data are not supported; re-save the "
                         "file with LF or CRLF line ends")
    try:
        names = _split_header(header, sep)
    except ValueError as exc:
        raise ValueError(f"{path}: line {header_no}: {exc}") from None
    if "time" in hints and len(names) > 1 and names[-1] == "Comment":
        names = names[:-1]  # LabVIEW names a Comment column its rows mostly leave out
    if len(names) > MAX_COLUMNS:
        raise ValueError(f"{path}: line {header_no}: {len(names)} columns; at most {MAX_COLUMNS} "
                         "are read (keep the time, the reference, the position and the current)")
    headerless = all(_is_number(h, decimal) for h in names)
    if headerless and columns is None:
        raise ValueError(f"{path}: line {header_no}: the first row must be a header naming the "
                         "columns (for example t,r,x,y,i), got numbers; for a file without a "
                         "header, name them (--columns t,r,y,i)")
    if columns is not None and not headerless:
        raise ValueError(f"{path}: line {header_no} is a header ({'|'.join(names)}): --columns "
                         "names the columns of a file without one")
    if headerless:
        if len(columns) != len(names):
            raise ValueError(f"{path}: line {header_no} has {len(names)} fields; --columns names "
                             f"{len(columns)} ({','.join(columns)})")
        names, body_start = list(columns), lines[0][3]
        notes.append(f"no header: the columns are named {','.join(columns)}")
    for j, n in enumerate(names):
        bad = _invisible(n)
        if bad:
            raise ValueError(f"{path}: line {header_no}, column {j + 1}: the header name {n!r} holds "
                             f"an invisible character U+{ord(bad[0]):04X}"
                             f"{' (a byte-order mark)' if bad[0] == chr(0xFEFF) else ''}; re-save "
                             "the file as plain UTF-8 or rename the column")
    if len(set(names)) != len(names) or any(n == "" for n in names):
        raise ValueError(f"{path}: line {header_no}: the header must name every column once, got "
                         f"{'|'.join(names)}")
    units = {}
    data_first_no = header_no if headerless else header_no + 1
    if len(lines) > 1 and not headerless:
        try:
            fields = _split_header(first, sep)
        except ValueError as exc:
            raise ValueError(f"{path}: line {lines[1][0]}: {exc}") from None
        if len(fields) == len(names) and not any(_looks_numeric(f) for f in fields if f):
            units = {n: f.strip("[]()") for n, f in zip(names, fields)}
            decimal = _sniff(header, lines[2][1] if len(lines) > 2 else "", declared)[1]
            body_start = lines[1][2]
            data_first_no = lines[1][0] + 1
            notes.append(f"units row: {','.join(fields)}")
        else:
            data_first_no = lines[1][0]
    if not headerless and (len(lines) == 1 or (units and len(lines) == 2)):
        raise ValueError(f"{path}: no rows of samples after the header")
    line_of = _LineNumbers(path, body_start, data_first_no)
    j_time = _pick_time(names, time, path, header_no, drop)
    others = [j for j in range(len(names)) if j != j_time]
    nf = number_format(sample_body(path, body_start, encoding), sep, path=path,
                       first_line=data_first_no, decimal=decimal_given,
                       thousands=None if thousands_given == "auto" else thousands_given,
                       thousands_given=thousands_given != "auto")
    decimal, thousands = nf.decimal, nf.thousands
    desc = {",": "','", ";": "';'", "\t": "tab", None: "whitespace"}[sep]
    fmt = f"{hints.get('format', 'text')} ({desc}{', ' + nf.describe() if nf.describe() else ''})"
    _refuse_nul(path, body_start, data_first_no)
    fast = None
    if sep is not None and decimal == "." and thousands is None and encoding == "utf-8":
        fast = _read_pyarrow(path, body_start, sep, len(names), j_time,
                             [j for j in others if names[j] in drop])
    if fast is not None:
        t_values, data = fast
        return _text_result(fmt, names, j_time, others, t_values, data, units, line_of, notes)
    frame = None
    while frame is None:
        try:
            with open(path, "rb") as fh:
                fh.seek(body_start)
                frame = pd.read_csv(fh, sep=r"\s+" if sep is None else sep, header=None,
                                    decimal=decimal, thousands=thousands, quotechar='"',
                                    skip_blank_lines=True,
                                    engine="c", encoding=encoding, skipinitialspace=True,
                                    on_bad_lines="error", low_memory=False)
        except UnicodeDecodeError:
            if encoding == "latin-1":
                raise
            encoding = "latin-1"
            notes.append("not UTF-8: read as Latin-1")
        except pd.errors.EmptyDataError:
            raise ValueError(f"{path}: no rows of samples after the header") from None
        except pd.errors.ParserError as exc:
            m = re.search(r"Expected (\d+) fields in line (\d+), saw (\d+)", str(exc))
            if m:
                expected, line, saw = (int(g) for g in m.groups())
                # the C engine takes its width from the first row: when that row is the short
                # one, the defect is there, not on the line the engine stopped at
                row, fields = (0, expected) if expected != len(names) else (line - 1, saw)
                raise ValueError(f"{path}: line {line_of(row)} has {fields} fields, the header "
                                 f"has {len(names)}") from None
            raise ValueError(f"{path}: cannot be read ({' '.join(str(exc).split())})") from None
    if len(frame) > 3 and frame.iloc[-1].isna().any() and not _ends_with_newline(path):
        # a logger stopped mid-write leaves a last line without its end, short of fields
        notes.append(f"the last line ({line_of(len(frame) - 1)}) has no line end and misses "
                     "values (a logger stopped mid-write?): it was left out")
        frame = frame.iloc[:-1]
    if frame.shape[1] != len(names):
        raise ValueError(f"{path}: line {line_of(0)} has {frame.shape[1]} fields, the header has "
                         f"{len(names)}")
    frame.columns = names
    data = np.empty((len(frame), len(others)), order="F")  # contiguous columns
    t_values = None
    for j, n in enumerate(names):
        if n in drop and j != j_time:
            data[:, others.index(j)] = 0.0
            continue
        col = frame[n]
        if col.dtype.kind not in "fiub":
            text = col.astype(str).str.strip().str.strip('"').str.strip()
            if thousands:
                text = text.str.replace(thousands, "", regex=False)
            if decimal != ".":
                text = text.str.replace(decimal, ".", regex=False)
            values = pd.to_numeric(text.where(col.notna()), errors="coerce")
            bad = values.isna() & col.notna()
            if bad.any():
                i = int(np.argmax(bad.to_numpy()))
                if not values.notna().any():
                    raise ValueError(f"{path}: column {n!r} holds text ({col.iloc[i]!r} on line "
                                     f"{line_of(i)}), not numbers: drop it (--drop {n!r}) or "
                                     "delete it from the file")
                raise ValueError(f"{path}: line {line_of(i)}, column {n!r}: {col.iloc[i]!r} is "
                                 "not a number")
            col = values
        arr = col.to_numpy(dtype=float)
        if not np.all(np.isfinite(arr)):
            i = int(np.argmax(~np.isfinite(arr)))
            raw_value = frame[n].iloc[i]
            what = "an empty or missing value" if pd.isna(raw_value) else \
                f"{float(raw_value) if isinstance(raw_value, (float, np.floating)) else raw_value!r}"
            raise ValueError(f"{path}: line {line_of(i)}, column {n!r}: {what}; NaN, empty or "
                             "infinite values are not allowed")
        if j == j_time:
            t_values = np.array(arr, copy=True)
        else:
            data[:, others.index(j)] = arr
        frame.drop(columns=n, inplace=True)  # free each column once it is copied
    del frame
    return _text_result(fmt, names, j_time, others, t_values, data, units, line_of, notes)


def _ends_with_newline(path) -> bool:
    with open(path, "rb") as fh:
        fh.seek(0, os.SEEK_END)
        if fh.tell() == 0:
            return True
        fh.seek(-1, os.SEEK_END)
        return fh.read(1) in (b"\n", b"\r")


def _refuse_nul(path, body_start: int, first_line: int, chunk: int = 1 << 23) -> None:
    """Refuse a NUL byte anywhere in a text body, naming its line (the parsers stop a number at it).

    A logger killed mid-write or a disk error leaves NULs inside a value (``0.00\\0 0468``);
    pandas and pyarrow read such a value as the digits before the NUL, a confident wrong number.
    One pass of ``bytes.find`` over the body in chunks of ``chunk`` bytes (about 0.1 ms per MB).
    """
    newlines = 0
    with open(path, "rb") as fh:
        fh.seek(body_start)
        while True:
            block = fh.read(chunk)
            if not block:
                return
            at = block.find(b"\x00")
            if at >= 0:
                line = first_line + newlines + block.count(b"\n", 0, at)
                raise ValueError(f"{path}: line {line}: a NUL byte inside the data (a truncated or "
                                 "damaged export): repair or re-export the file")
            newlines += block.count(b"\n")


def _text_result(fmt, names, j_time, others, t_values, data, units, line_of, notes):
    if j_time is None:
        return fmt, names, None, data, units, line_of, "s", notes
    t_name = names[j_time]
    unit = _time_unit_of(t_name) or ""
    if not unit and units.get(t_name, "").lower() in TIME_UNITS:
        unit = units[t_name].lower()
    return (fmt, [names[j] for j in others], (t_name, t_values), data,
            {names[j]: units[names[j]] for j in others if names[j] in units}, line_of,
            unit or "s", notes)


class _LineNumbers:
    """Data-row index -> physical line number; the file is scanned only when a message needs one."""

    def __init__(self, path: str, body_start: int, first_line: int):
        self._path, self._start, self._first = path, body_start, first_line
        self._rows = None

    def __call__(self, i: int) -> int:
        i = int(i)
        if self._rows is None:
            with open(self._path, "rb") as fh:
                fh.seek(self._start)
                body = fh.read()
            if re.search(rb"\n[ \t\r]*\n", body.rstrip()) is None:
                self._rows = False  # no blank line inside the data: row i is line first + i
            else:
                self._rows = [k for k, ln in enumerate(body.split(b"\n")) if ln.strip()]
        if self._rows is False or i >= len(self._rows):
            return self._first + i
        return self._first + self._rows[i]


