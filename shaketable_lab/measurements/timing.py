"""Timing repair: jitter, gaps, duplicated rows, epoch stamps and the nominal grid.

Stamps jittered by up to a limit (1 % of the sample period by default) are placed on the
least-squares grid; clock (epoch) stamps are referred to the first stamp; gaps and duplicated
rows are refused with their line, or filled by linear interpolation and removed on request.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.io import EPOCH_S as _EPOCH_S  # first stamps beyond it are clock times

__all__ = ["regularize"]



def regularize(t, data, *, path, line_of, fill_gaps, dedupe, jitter_limit):
    """Place time stamps and samples on their nominal grid, repairing what is allowed.

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Time stamps, s.
    data : numpy.ndarray, shape (n, m)
        The signals, one column each.
    path : str
        The file, for the messages.
    line_of : callable
        Row index → line number in the file, for the messages.
    fill_gaps : str or None
        ``"interpolate"`` fills missing samples linearly; None refuses gaps.
    dedupe : bool
        Remove rows that repeat the previous stamp; False refuses them.
    jitter_limit : float
        Largest accepted deviation of a stamp from the grid, in sample periods.

    Returns
    -------
    tuple
        ``(t_s, data, jitter, gaps_filled, duplicates_removed, notes, longest_gap)``: the
        longest gap filled, in samples (0 without one).

    Raises
    ------
    ValueError
        For stamps that do not increase, are not uniform, repeat or leave gaps (unless repaired).
    """
    notes = []
    t0 = float(t[0])
    rel = t - t0
    if not np.all(np.isfinite(rel)):
        i = int(np.argmax(~np.isfinite(rel)))
        raise ValueError(f"{path}: line {line_of(i)}: the time stamp is not a number")
    # Long records: work in place where possible, so the peak stays a few columns' worth.
    dt = np.diff(rel)
    positive = dt[dt > 0]
    if positive.size == 0:
        raise ValueError(f"{path}: time stamps must increase; they never do")
    step = float(np.median(positive, overwrite_input=True))
    del positive
    back = np.nonzero(dt < -0.01 * step)[0]
    if back.size:
        i = int(back[0]) + 1
        raise ValueError(f"{path}: time stamps must increase; line {line_of(i)} "
                         f"(t = {t[i]:.9g} s) does not")
    dup = np.abs(dt) <= 0.01 * step
    removed = 0
    if dup.any():
        i = int(np.argmax(dup)) + 1
        if not dedupe:
            raise ValueError(f"{path}: line {line_of(i)} repeats the time stamp of line "
                             f"{line_of(i - 1)} (t = {t[i]:.9g} s); remove the duplicated rows "
                             "(--dedupe)")
        keep = np.concatenate([[True], ~dup])
        removed = int((~keep).sum())
        rel, data = rel[keep], data[keep]
        orig_index = np.nonzero(keep)[0]
        notes.append(f"{removed} duplicated rows removed")
    else:
        orig_index = None
    del dt, dup
    offset = 0.0
    # The median step is biased where stamps are rounded coarser than the period (1024 Hz
    # written with %.4f: most steps read 0.0010 s, the period is 0.0009766 s), and off by
    # about 1.25 sigma / sqrt(N) of jittered steps' scatter, which over N samples is whole
    # periods (0.5 % jitter, N = 20,000). The span over the number of steps it holds is
    # neither: the rows, plus the samples the long steps (gaps) leave out, judged with the
    # median step.
    d = np.diff(rel)
    long_steps = d[d > 1.5 * step]
    intervals = rel.size - 1 + int(np.sum(np.rint(long_steps / step) - 1.0))
    del d, long_steps
    if intervals > 0 and float(rel[-1]) > 0:
        step = float(rel[-1]) / intervals
    # The median step is a difference of two parsed stamps, so it is off by up to one float
    # spacing at |t| (2.4e-7 s at epoch times near 1.7e9 s): over many samples the grid it
    # gives drifts by whole periods.  Fit it first on prefixes short enough for that error to
    # stay below a quarter period, each four times the last, until the whole record is reached.
    eps = float(np.spacing(max(abs(t0), abs(t0 + float(rel[-1]))))) / step
    m = max(16, int(0.25 / eps)) if eps > 0 else rel.size
    while m < rel.size:
        head = rel[:m]
        step, offset = _line_fit(np.rint((head - offset) / step), head)
        m *= 4
    n = np.rint((rel - offset) / step)
    for _ in range(2):  # least-squares grid: rel = offset + n * step
        step, offset = _line_fit(n, rel)
        np.subtract(rel, offset, out=n)
        n /= step
        np.rint(n, out=n)
    dev = n * step
    np.subtract(rel - offset, dev, out=dev)
    np.abs(dev, out=dev)
    dev /= step
    n = n.astype(np.int64)
    jitter = float(dev.max())
    steps = np.diff(n)

    def orig(i):
        return line_of(orig_index[i] if orig_index is not None else i)

    if jitter > jitter_limit or np.any(steps == 0):
        i = int(np.argmax(dev)) if jitter > jitter_limit else int(np.argmax(steps == 0)) + 1
        raise ValueError(f"{path}: time stamps must be uniform: line {orig(i)} (t = "
                         f"{t0 + rel[i]:.9g} s) is {100 * (jitter if jitter > jitter_limit else 0.5):.3g} % of the sample "
                         f"period {step:.6g} s off the grid (accepted: {100 * jitter_limit:g} %); "
                         "if the stamps are rounded coarser than that, give the sample rate "
                         "(--fs HZ): the grid then comes from it")
    gaps = np.nonzero(steps > 1)[0]
    filled = longest = 0
    if gaps.size:
        i = int(gaps[0])
        missing = int(np.sum(steps[gaps] - 1))
        if fill_gaps != "interpolate":
            raise ValueError(f"{path}: gap in the time stamps after t = {t0 + rel[i]:.9g} s "
                             f"(line {orig(i)}): {steps[i] - 1} samples missing before line "
                             f"{orig(i + 1)} ({missing} in {gaps.size} gaps); fill them with "
                             "--fill-gaps interpolate")
        full = np.arange(n[-1] + 1)
        data = np.column_stack([np.interp(full, n, data[:, j]) for j in range(data.shape[1])])
        filled, longest = missing, int(np.max(steps[gaps]) - 1)
        notes.append(f"{missing} missing samples in {gaps.size} gaps filled by linear interpolation")
        n = full
    if abs(t0) > _EPOCH_S:
        notes.append(f"clock time stamps: t is referred to the first stamp {t0:.12g} s")
        t0 = 0.0
    if jitter <= 1e-9:
        # stamps on the grid to round-off: the first one anchors it (the fitted offset is a few
        # float spacings, and a record read and written again would start at 2.2e-16 s, not 0)
        offset = 0.0
    t0 += offset
    if jitter > 1e-6:
        notes.append(f"time stamps jitter by up to {100 * jitter:.3g} % of the sample period: "
                     "analysed on the nominal grid")
    return t0 + n * step, data, jitter, filled, removed, notes, longest


def _line_fit(x, y):
    """Slope and intercept of the least-squares line through (x, y), from centred sums.

    Not ``np.polyfit(x, y, 1)``: it builds the N × 2 Vandermonde matrix and solves it by SVD
    (160 MB and seconds for a 10⁷-sample record); the centred sums need two passes and no copy.
    """
    xm, ym = float(x.mean()), float(y.mean())
    dx = x - xm
    slope = float((np.dot(dx, y) - ym * dx.sum()) / np.dot(dx, dx))
    return slope, ym - slope * xm
