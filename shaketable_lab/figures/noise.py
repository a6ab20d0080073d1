"""Figures of chapters 6 and 7: the noise floor, the F-test in closed loop, residuals and the zero band.

Each function takes what :mod:`shaketable_lab.hosidf` and
:mod:`shaketable_lab.tuning` computed and draws it in the house style;
nothing here computes results.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.figures._text import clauses, num, plural, q, span
from shaketable_lab.figures.style import COLORS, new_figure, set_alt_text

__all__ = ["noise_floor_figure", "flag_rate_figure", "period_states_figure",
           "residual_window_figure", "zero_band_figure"]

_GREEN, _PURPLE = "#2ca02c", "#9467bd"


def noise_floor_figure(k, measured_m, *, predicted_m=None, sensitivity_only_m=None,
                       friction_m=None, title=None):
    """The noise floor :math:`\\sigma_{\\bar Y}(k\\omega_0)` against the harmonic number, log scale.

    Parameters
    ----------
    k : array_like
        Harmonic numbers drawn.
    measured_m : array_like
        Measured floor (linear plant), m, one per k.
    predicted_m : array_like or None
        The exact prediction (window leakage included), m.
    sensitivity_only_m : array_like or None
        The first-order prediction :math:`|S|\\,2\\sigma_n/\\sqrt{PN}`, m.
    friction_m : array_like or None
        Measured floor with friction, m.
    title : str or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    k = np.asarray(k)
    fig, ax = new_figure(figsize=(7.2, 4.0))
    ax.semilogy(k, measured_m, "o", color=COLORS["compensated"], ms=6,
                label="measured, linear plant (Eq. 4)")
    if predicted_m is not None:
        ax.semilogy(k, predicted_m, "-", color=COLORS["reference"], lw=1.3,
                    label="predicted, exact (leakage included)")
    if sensitivity_only_m is not None:
        ax.semilogy(k, sensitivity_only_m, "--", color=COLORS["highlight"], lw=1.5,
                    label="predicted from |S(jkω0)| only")
    if friction_m is not None:
        ax.semilogy(k, friction_m, "s", mfc="white", color=COLORS["uncompensated"], ms=6, mew=1.4,
                    label="measured, with friction (FF = 0)")
    ax.set_xticks(k)
    ax.set_xlabel("harmonic number k (frequency k·f0)")
    ax.set_ylabel("noise floor σ(k ω0), m")
    ax.set_title(title or "noise floor of the 9-period average")
    ax.legend(loc="lower right")
    meas = np.asarray(measured_m, dtype=float)
    text = (f"Noise floor σ(kω0) for k = {int(k.min())} to {int(k.max())} on a log scale: measured "
            f"{q(meas[0], 'm')} at k = {int(k[0])} and {q(meas[-1], 'm')} at k = {int(k[-1])}")
    extra = []
    if predicted_m is not None:
        pred = np.asarray(predicted_m, dtype=float)
        extra.append(f"the exact prediction is within {num(100 * np.max(np.abs(meas / pred - 1)))} % of it")
    if sensitivity_only_m is not None:
        extra.append(f"the |S|-only prediction gives {q(np.asarray(sensitivity_only_m)[0], 'm')} at "
                     f"k = {int(k[0])}")
    if friction_m is not None:
        fr = np.asarray(friction_m, dtype=float)
        extra.append(f"with friction the floor is {span(fr, 'm')}")
    return set_alt_text(fig, clauses([text] + extra))


def flag_rate_figure(k, closed_loop_rate, eta: float, *, n_records=None, predicted_rate=None,
                     open_loop_rate=None):
    """Fraction of pure-noise bins flagged by Eq. 8, per harmonic, against 1 − η.

    Parameters
    ----------
    k : array_like
        Harmonic numbers drawn.
    closed_loop_rate : array_like
        Measured fraction per k on closed-loop records (linear plant).
    eta : float
        The confidence level tested.
    n_records : int or None
        Records behind each fraction: draws the ±2 standard-error band of a calibrated test.
    predicted_rate : array_like or None
        The approximate rate from the prediction of the floor.
    open_loop_rate : array_like or None
        Measured fraction per k on open-loop (white) noise.

    Returns
    -------
    matplotlib.figure.Figure
    """
    k = np.asarray(k)
    fig, ax = new_figure(figsize=(7.2, 3.8))
    width = 0.38 if open_loop_rate is not None else 0.6
    shift = width / 2 if open_loop_rate is not None else 0.0
    ax.bar(k - shift, closed_loop_rate, width, color=COLORS["compensated"], alpha=0.85,
           label="closed loop, linear plant")
    if open_loop_rate is not None:
        ax.bar(k + shift, open_loop_rate, width, color=COLORS["block"], ec="#8899aa",
               hatch="//", label="open loop, white noise")
    if predicted_rate is not None:
        ax.plot(k, predicted_rate, "D--", color=COLORS["reference"], ms=4, lw=1.0,
                label="predicted from the floor's leakage")
    p = 1.0 - eta
    ax.axhline(p, color=COLORS["uncompensated"], ls="-.", lw=1.3, label=f"1 − η = {p:g}")
    if n_records:
        se = np.sqrt(p * eta / n_records)
        for sgn in (-1, 1):
            ax.axhline(max(p + sgn * 2 * se, 0.0), color=COLORS["uncompensated"], ls=":", lw=1.0,
                       label=f"1 − η ± 2 standard errors ({n_records} records)" if sgn > 0 else None)
    ax.set_xticks(k)
    ax.set_xlabel("harmonic number k")
    ax.set_ylabel("flagged fraction (dimensionless)")
    top = max(np.max(closed_loop_rate), p * 2.2,
              0.0 if open_loop_rate is None else np.max(open_loop_rate))
    ax.set_ylim(0, 1.45 * top)
    ax.legend(loc="upper left", ncols=2, fontsize=8)
    ax.set_title(f"false alarms of Eq. 8 at η = {eta:g}")
    rate = np.asarray(closed_loop_rate, dtype=float)
    text = (f"Fraction of pure-noise bins flagged by Eq. 8 for k = {int(k.min())} to {int(k.max())}: "
            f"closed loop {span(rate, '')} (mean {num(rate.mean())}) against 1 − η = {p:g}")
    if n_records:
        text += f" ± {num(2 * np.sqrt(p * eta / n_records))} for {n_records} records"
    if open_loop_rate is not None:
        text += f", open loop mean {num(np.mean(open_loop_rate))}"
    return set_alt_text(fig, text)


def period_states_figure(periods, amplitudes_m, labels, *, state=None, state_label="state"):
    """Per-period amplitudes :math:`|Y_n(k\\omega_0)|` of a few harmonics, to see periods that differ.

    Parameters
    ----------
    periods : array_like
        Period numbers n (of the original record).
    amplitudes_m : sequence of array_like
        One array per harmonic, m, one value per period.
    labels : sequence of str
        Legend label of each harmonic.
    state : array_like of bool or None
        Periods to shade (for instance, where the feedforward's sign at a
        reversal sample came out negative).
    state_label : str
        Legend label of the shading.

    Returns
    -------
    matplotlib.figure.Figure
    """
    periods = np.asarray(periods)
    fig, ax = new_figure(figsize=(7.2, 3.6))
    styles = ((COLORS["compensated"], "o", "-"), (COLORS["uncompensated"], "s", "--"),
              (_GREEN, "^", ":"), (_PURPLE, "D", "-."))
    floor = 1e-12
    clipped = False
    for j, (amp, label) in enumerate(zip(amplitudes_m, labels)):
        color, marker, ls = styles[j % len(styles)]
        amp = np.asarray(amp)
        clipped |= bool(np.any(amp < floor))
        ax.plot(periods, np.maximum(amp, floor), ls=ls, marker=marker, color=color, label=label)
    if state is not None:
        on = np.r_[False, np.asarray(state, dtype=bool), False]
        starts = np.nonzero(np.diff(on.astype(int)) == 1)[0]
        ends = np.nonzero(np.diff(on.astype(int)) == -1)[0]
        for j, (a, b) in enumerate(zip(starts, ends)):  # one span per run of periods
            ax.axvspan(periods[a] - 0.5, periods[b - 1] + 0.5, color=COLORS["highlight"], alpha=0.18,
                       lw=0, label=state_label if j == 0 else None)
    if clipped:
        ax.axhline(floor, color=COLORS["noise"], lw=0.8, ls=":",
                   label="10⁻¹² m: values below (round-off zeros) drawn here")
    ax.set_yscale("log")
    ax.set_xticks(periods)
    ax.set_xlabel("period number n (time, s, at f0 = 1 Hz)")
    ax.set_ylabel("|Y_n(k ω0)| of one period, m")
    ax.legend(loc="center right", fontsize=8)
    ax.set_title("one spectrum per period, no noise, FF = F_c")
    parts = [f"{label} {span(amp, 'm')}" for amp, label in zip(amplitudes_m, labels)]
    text = (f"Per-period harmonic amplitudes over periods {int(periods.min())} to {int(periods.max())} "
            f"on a log scale: " + clauses(parts))
    if state is not None:
        text += f"; {plural(int(np.sum(state)), 'period')} shaded as {state_label}"
    return set_alt_text(fig, text)


def residual_window_figure(t_s, mismatch_a, window_s, *, center_s: float, half_width_s: float = 0.012):
    """The period-averaged mismatch :math:`FF\\,\\mathrm{sgn} - F` around a reversal, with the window ±τ.

    Parameters
    ----------
    t_s : array_like
        Time within the period, s (one period).
    mismatch_a : array_like
        Period-averaged mismatch, A (one period).
    window_s : float
        Predicted half-width τ of the window where the velocity's sign is random, s.
    center_s : float
        Time of the reversal within the period, s.
    half_width_s : float
        Half-width of the time window drawn, s.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = np.asarray(t_s)
    d = np.asarray(mismatch_a)
    w = np.abs(t - center_s) <= half_width_s
    fig, ax = new_figure(figsize=(7.2, 3.6))
    ax.plot(1e3 * (t[w] - center_s), d[w], "-", color=COLORS["compensated"], lw=1.2,
            label="mismatch FF·sgn − F, mean over the periods")
    ax.axvspan(-1e3 * window_s, 1e3 * window_s, color=COLORS["highlight"], alpha=0.2,
               label=f"predicted window ±τ = ±{1e3 * window_s:.2g} ms")
    ax.axhline(0.0, color=COLORS["noise"], lw=0.8)
    ax.set_xlabel("time from the reversal, ms")
    ax.set_ylabel("mismatch current, A")
    ax.set_title("what the feedforward leaves of the friction at a reversal")
    ax.legend(loc="lower left", fontsize=8)
    outside = w & (np.abs(t - center_s) > window_s)
    j = int(np.argmax(np.abs(d[w])))
    where = "inside" if abs(t[w][j] - center_s) <= window_s else "outside"
    text = (f"Period-averaged mismatch FF·sgn − F within ±{q(half_width_s, 's')} of a reversal: it peaks at "
            f"{q(abs(d[w][j]), 'A')}, {where} the predicted window ±τ = ±{q(window_s, 's')}")
    if outside.any():
        text += f", and stays within ±{q(np.max(np.abs(d[outside])), 'A')} outside it"
    return set_alt_text(fig, text)


def zero_band_figure(ff_a, cost, *, band, predicted_half_width_a: float, center_a: float):
    """J near the optimum on a fine grid, with the measured zero band and the predicted edges.

    Parameters
    ----------
    ff_a : array_like
        FF values, A.
    cost : array_like
        J at each.
    band : tuple of float or None
        Measured zero-cost band (low, high), A.
    predicted_half_width_a : float
        Predicted half-width h, A.
    center_a : float
        Centre of the predicted band (F_c), A.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Patch

    ff = np.asarray(ff_a)
    fig, ax = new_figure(figsize=(7.2, 3.8))
    x = 1e3 * (ff - center_a)
    ax.plot(x, cost, ".-", color=COLORS["compensated"], ms=4, label="J (Eq. 7), fine grid")
    handles, labels = ax.get_legend_handles_labels()
    if band is not None:
        style = dict(facecolor=COLORS["highlight"], alpha=0.3, edgecolor=COLORS["highlight"])
        ax.axvspan(1e3 * (band[0] - center_a), 1e3 * (band[1] - center_a), **style)
        handles.append(Patch(**style))
        labels.append("measured J = 0 band")
    h = 1e3 * predicted_half_width_a
    for sgn in (-1, 1):
        line = ax.axvline(sgn * h, color=COLORS["reference"], ls="--", lw=1.2)
    handles.append(line)
    labels.append(f"predicted edges ±h = ±{h:.3g} mA")
    ax.set_xlabel("FF − F_c, mA")
    ax.set_ylabel("cost J (relative harmonic amplitude)")
    ax.set_title("the zero-cost band", pad=4)
    fig.legend(handles, labels, loc="outside upper center", ncols=3, fontsize=8)
    text = (f"The cost J on {ff.size} FF values from {q(ff.min() - center_a, 'A')} to "
            f"{q(ff.max() - center_a, 'A')} about F_c = {q(center_a, 'A')}: ")
    if band is not None:
        text += (f"J = 0 from {q(band[0] - center_a, 'A')} to {q(band[1] - center_a, 'A')} (width "
                 f"{q(band[1] - band[0], 'A')})")
    else:
        text += f"J is never 0 (smallest {num(np.min(cost))})"
    return set_alt_text(fig, text + f", against the predicted edges ±{q(predicted_half_width_a, 'A')}")
