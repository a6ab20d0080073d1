"""A plain separated body read fast: pyarrow's streaming CSV reader into columns sized once.

:func:`_read_pyarrow` returns None for anything it does not read cleanly, and
:func:`~shaketable_lab.measurements.reading.read_measurement` then reads the file with pandas'
C engine, whose messages name the line and column.
"""

from __future__ import annotations

import ctypes
import os

import numpy as np

__all__: list[str] = []

_BLOCK_BYTES = 1 << 22  # pyarrow's streaming block, bytes of text


def _return_freed_heap() -> None:
    """Give the C heap's freed pages back to the system, where the C library can (glibc).

    pyarrow's reader threads parse in heap arenas of their own, which glibc
    keeps after the blocks are freed (about 160 MB for a 240 MB file); without
    this the analysis that follows would add its temporaries on top.
    """
    try:
        trim = ctypes.CDLL(None).malloc_trim
    except (OSError, AttributeError):  # not glibc: nothing to do
        return
    trim(0)


def _read_pyarrow(path, offset, sep, n_columns, j_time, dropped):
    """Parse a plain separated body with pyarrow's streaming CSV reader, or None.

    Reads block by block, copying each block's numbers into columns allocated once from an
    estimate of the row count (grown if the estimate was short), so the file's text is never
    held whole and the peak stays near the size of the numbers.  Anything it does not read
    cleanly (ragged rows, text, empty or non-finite values) returns None: the
    pandas C engine then reads the file, and its messages name the line and column.

    Returns
    -------
    tuple or None
        ``(t, data)``: the time column (or None) and the other columns, Fortran-ordered.
    """
    import pyarrow as pa
    from pyarrow import csv as pacsv

    names = [f"c{j}" for j in range(n_columns)]
    keep = [j for j in range(n_columns) if j not in dropped]
    others = [j for j in range(n_columns) if j != j_time]
    size = os.path.getsize(path) - offset
    with open(path, "rb") as fh:
        fh.seek(offset)
        sample = fh.read(1 << 16)
    per_row = max(len(sample) / max(sample.count(b"\n"), 1), 2.0)
    capacity = int(1.05 * size / per_row) + 1024
    store = np.zeros((capacity, len(others)), order="F")
    stamps = np.zeros(capacity if j_time is not None else 0)
    where = {j: others.index(j) for j in others}
    rows = 0
    clean = True
    try:
        with open(path, "rb") as fh:
            fh.seek(offset)
            # the reader reads ahead on threads: close it (with) before leaving, never mid-stream
            with pacsv.open_csv(
                    fh, read_options=pacsv.ReadOptions(column_names=names, block_size=_BLOCK_BYTES),
                    parse_options=pacsv.ParseOptions(delimiter=sep, quote_char='"'),
                    convert_options=pacsv.ConvertOptions(
                        column_types={names[j]: pa.float64() for j in keep},
                        include_columns=[names[j] for j in keep]),
                    memory_pool=pa.system_memory_pool()) as reader:
                for batch in reader:  # read to the end even after a defect: no thread left behind
                    if not clean:
                        continue
                    n = batch.num_rows
                    if rows + n > capacity:  # the estimate was short: grow by half
                        capacity = max(rows + n, capacity + capacity // 2)
                        grown = np.zeros((capacity, len(others)), order="F")
                        grown[:rows] = store[:rows]
                        store = grown
                        if j_time is not None:
                            stamps = np.concatenate([stamps[:rows], np.zeros(capacity - rows)])
                    for j in keep:
                        column = batch.column(names[j])
                        if column.null_count:
                            clean = False
                            break
                        target = stamps if j == j_time else store[:, where[j]]
                        target[rows:rows + n] = column.to_numpy(zero_copy_only=False)
                    rows += n
    except (pa.ArrowException, ValueError, OSError):  # the C engine explains the defect
        return None
    _return_freed_heap()
    if not clean:
        return None
    if rows == 0:
        return None
    store, stamps = store[:rows], stamps[:rows]  # views: at most 5 % of spare rows are kept
    if not (np.all(np.isfinite(store)) and np.all(np.isfinite(stamps))):
        return None
    return (stamps if j_time is not None else None), store
