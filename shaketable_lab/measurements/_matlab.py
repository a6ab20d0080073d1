"""MATLAB records, v5 to v7 by scipy.io and v7.3 (HDF5) by h5py: Simulink To File, Array
(``tout`` beside ``yout``), Structure with time, QUARC-style structs, dSPACE ControlDesk's X/Y
structs, a timeseries saved as a struct (Time beside Data), one vector per variable; sized
before they are loaded.
"""

from __future__ import annotations

import math

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.measurements.time_columns import NO_TIME, _pick_time, _time_unit_of

__all__: list[str] = []

def _time_vector(vectors: dict, matrix: np.ndarray, time):
    """``(name, t)`` of the time vector saved beside ``matrix`` (``tout``, or a vector named
    like a time, or ``time`` by name) whose length is one of the matrix's sides; else None."""
    if time == NO_TIME:
        return None
    for name, v in vectors.items():
        named = name == time if time is not None else (
            name.lower() == "tout" or _time_unit_of(name) is not None)
        if named and v.size in matrix.shape:
            return name, v
    return None


_NUMERIC_CLASSES = {"double", "single", "int8", "uint8", "int16", "uint16", "int32", "uint32",
                    "int64", "uint64", "logical"}


def _load_v73(path) -> dict:
    """The variables of a MATLAB v7.3 file (HDF5, Simulink's default for large logs) as
    :func:`scipy.io.loadmat` with ``simplify_cells`` gives them: numeric arrays in MATLAB's
    orientation (HDF5 stores them transposed), a struct as a dict of its fields (one level of
    nesting below it, as Simulink's *Structure with time* has: ``signals.values``), text as str. Sized before it is read."""
    import h5py

    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise ValueError(f"{path}: cannot be read as a MATLAB v7.3 (HDF5) file ({exc})") from None
    with f:
        sizes = []
        f.visititems(lambda _, obj: sizes.append(obj.size) if isinstance(obj, h5py.Dataset) else None)
        _validate.check_memory(16.0 * sum(sizes), f"the MATLAB file {_validate.literal(path)} "
                               f"({sum(sizes):.3g} numbers in {len(sizes)} arrays)", "path")

        def value(obj, depth):
            if isinstance(obj, h5py.Group):
                if depth >= 3:
                    return None
                return {k: value(obj[k], depth + 1) for k in obj if not k.startswith("#")}
            kind = obj.attrs.get("MATLAB_class", b"")
            kind = kind.decode() if isinstance(kind, bytes) else str(kind)
            if kind == "char":
                return "".join(map(chr, np.asarray(obj[()]).ravel()))
            if kind not in _NUMERIC_CLASSES or obj.attrs.get("MATLAB_empty", 0):
                return None  # cells, objects (timeseries), empties: not a record's numbers
            data = np.asarray(obj[()]).T  # MATLAB's column-major order, as loadmat gives it
            return data.ravel() if data.ndim == 2 and 1 in data.shape else data

        out = {k: value(f[k], 1) for k in f if not k.startswith("#")}
    return {k: v for k, v in out.items() if v is not None}


def _dspace_record(path, name, s):
    """A dSPACE ControlDesk record: a struct whose ``X`` holds the time (``Data``) and whose ``Y``
    is one struct per signal (``Name``, a model path, and ``Data``). A signal is named by the
    last part of its path, or by the whole path where two last parts are alike."""
    x = s["X"][0] if isinstance(s["X"], list) else s["X"]
    ys = s["Y"] if isinstance(s["Y"], list) else [s["Y"]]
    if not isinstance(x, dict) or "Data" not in x or not ys or \
            not all(isinstance(y, dict) and "Data" in y for y in ys):
        raise ValueError(f"{path}: the struct {name} has X and Y but not dSPACE's Data fields")
    t = np.asarray(x["Data"], float).ravel()
    full = [str(y.get("Name", "") or j + 1) for j, y in enumerate(ys)]
    short = [f.replace("\\", "/").rstrip("/").rsplit("/", 1)[-1].strip('"') for f in full]
    names = [sh if short.count(sh) == 1 and sh else f for sh, f in zip(short, full)]
    cols = []
    for label, y in zip(full, ys):
        values = np.asarray(y["Data"], float).ravel()
        if values.size != t.size:
            raise ValueError(f"{path}: the dSPACE signal {label!r} has {values.size} samples, "
                             f"its time axis {t.size}")
        cols.append(values)
    return name, (f"{name}.X", t), names, np.column_stack(cols)


def _read_mat(path, time, fs_hz):
    from scipy import io as sio

    try:  # sizes first: a compressed variable can inflate a thousandfold (2 MB -> 2 GB)
        listed = sio.whosmat(path)
    except NotImplementedError:
        listed = None  # v7.3: HDF5
    except Exception as exc:  # scipy raises several types for a damaged file
        raise ValueError(f"{path}: cannot be read as a MATLAB file ({exc})") from None
    if listed is None:
        variables = _load_v73(path)
        fmt_note = "MATLAB v7.3"
    else:
        elements = sum(math.prod(shape) for _, shape, _ in listed)
        # loadmat's arrays, then the float copies this reader makes of them: 16 bytes an element
        _validate.check_memory(16.0 * elements, f"the MATLAB file {_validate.literal(path)} "
                               f"({elements:.3g} numbers in {len(listed)} variables)", "path")
        try:
            mat = sio.loadmat(path, simplify_cells=True)
        except Exception as exc:  # scipy raises several types for a damaged file
            raise ValueError(f"{path}: cannot be read as a MATLAB file ({exc})") from None
        variables = {k: v for k, v in mat.items() if not k.startswith("__")}
        fmt_note = None

    def line_of(i):  # a MATLAB file has samples, not lines
        return int(i) + 1

    structs = {k: v for k, v in variables.items() if isinstance(v, dict) and "signals" in v}
    dspace = {k: v for k, v in variables.items() if isinstance(v, dict) and "X" in v and "Y" in v}
    # a timeseries saved as a struct (struct(ts) or a v7.3 group): Time beside Data
    series = {k: v for k, v in variables.items() if isinstance(v, dict)
              and {"Time", "Data"} <= set(v) and k not in structs and k not in dspace}
    matrices = {k: np.asarray(v, float) for k, v in variables.items()
                if isinstance(v, np.ndarray) and v.ndim == 2 and min(v.shape) >= 2
                and v.dtype.kind in "fiu"}
    vectors = {k: np.asarray(v, float).ravel() for k, v in variables.items()
               if isinstance(v, np.ndarray) and v.dtype.kind in "fiu" and v.ndim == 1 and v.size > 2}
    found = list(structs) + list(dspace) + list(series) + list(matrices)
    if len(found) > 1:
        raise ValueError(f"{path}: the file holds several records ({', '.join(found)}); keep one "
                         "per file")
    if dspace:
        name, t_pair, names, data = _dspace_record(path, *next(iter(dspace.items())))
        fmt = f"MATLAB dSPACE ControlDesk ({name})"
    elif series:
        name, s = next(iter(series.items()))
        t = np.asarray(s["Time"], float).ravel()
        values = np.asarray(s["Data"], float)
        values = values[:, None] if values.ndim == 1 else values
        if values.shape[0] != t.size and values.ndim == 2 and values.shape[1] == t.size:
            values = values.T
        if values.ndim != 2 or values.shape[0] != t.size:
            raise ValueError(f"{path}: {name}.Data has shape {values.shape}, its Time "
                             f"{t.size} samples")
        data, names = values, [str(j) for j in range(1, values.shape[1] + 1)]
        fmt, t_pair = f"MATLAB timeseries struct ({name}: Time, Data)", (f"{name}.Time", t)
    elif structs:
        name, s = next(iter(structs.items()))
        sig = s["signals"]
        sig = sig if isinstance(sig, list) else [sig]
        names, cols = [], []
        for j, one in enumerate(sig, start=1):
            values = np.asarray(one["values"], float)
            values = values.reshape(values.shape[0], -1) if values.ndim > 1 else values[:, None]
            label = one.get("label", "") if isinstance(one.get("label", ""), str) else ""
            for c in range(values.shape[1]):
                names.append(label if label and values.shape[1] == 1 and label not in names
                             else str(len(names) + 1))
                cols.append(values[:, c])
        data = np.column_stack(cols)
        t = np.asarray(s.get("time", []), float).ravel()
        fmt = f"MATLAB structure with time ({name})" if t.size else f"MATLAB structure ({name})"
        t_pair = (f"{name}.time", t) if t.size else None
    elif matrices and _time_vector(vectors, next(iter(matrices.values())), time):
        # Simulink's "Save to workspace" in Array format: tout beside yout (N x k), whose rows
        # are samples whatever its first row looks like
        name, m = next(iter(matrices.items()))
        t_name, t = _time_vector(vectors, m, time)
        data = m if m.shape[0] == t.size else m.T
        names = [str(j) for j in range(1, data.shape[1] + 1)]
        fmt, t_pair = f"MATLAB {t_name} + {name} (Simulink array format)", (t_name, t)
    elif matrices:
        name, m = next(iter(matrices.items()))
        rows_increasing = np.all(np.diff(m[0]) > 0)
        cols_increasing = np.all(np.diff(m[:, 0]) > 0)
        if rows_increasing and (m.shape[0] < m.shape[1] or not cols_increasing):
            data, fmt = m[1:].T, f"MATLAB To File ({name}: first row time)"
            t_pair = (f"{name}(1,:)", m[0])
        elif cols_increasing:
            data, fmt = m[:, 1:], f"MATLAB array ({name}: first column time)"
            t_pair = (f"{name}(:,1)", m[:, 0])
        elif fs_hz is not None:
            data = m.T if m.shape[0] < m.shape[1] else m
            fmt, t_pair = f"MATLAB matrix ({name}, no time)", None
        else:
            raise ValueError(f"{path}: the matrix {name} has no increasing time row or column; "
                             "give the sample rate (--fs HZ)")
        names = [str(j) for j in range(1, data.shape[1] + 1)]
    elif vectors:
        lengths = {v.size for v in vectors.values()}
        if len(lengths) != 1:
            raise ValueError(f"{path}: the vectors {', '.join(vectors)} differ in length")
        names = list(vectors)
        j_time = _pick_time(names, time, path, 1)
        t_pair = (names[j_time], vectors[names[j_time]]) if j_time is not None else None
        names = [n for j, n in enumerate(names) if j != j_time]
        data = np.column_stack([vectors[n] for n in names])
        fmt = "MATLAB vectors"
    else:
        raise ValueError(f"{path}: no numeric record found (a To File matrix, a structure with "
                         "time, or vectors); Simulink timeseries objects need Save format Array")
    if not np.all(np.isfinite(data)):
        i, j = np.argwhere(~np.isfinite(data))[0]
        raise ValueError(f"{path}: sample {i + 1}, signal {names[j]!r}: NaN or infinite values "
                         "are not allowed")
    unit = ""
    if t_pair is not None:
        unit = _time_unit_of(t_pair[0].rsplit(".", 1)[-1]) or ""
    if fmt_note:
        fmt = fmt.replace("MATLAB", fmt_note, 1)
    return fmt, names, t_pair, data, {}, line_of, unit or "s", []
