"""The paper's result figures (Fig. 5, 6) and the book's first plots, in one style.

Fig. 5 and Fig. 6 are drawn with the artist groups of :mod:`shaketable_lab.figures.artists`
(which the lab's sliders redraw); Fig. 1–4 (schematics) live in
:mod:`shaketable_lab.figures.diagrams`.  Nothing here computes results: every function takes
what the library computed.
"""

from __future__ import annotations

import os

import numpy as np

from shaketable_lab.figures._text import and_list, clauses, num, plural, q, span
from shaketable_lab.figures.artists import (HarmonicPlot, TimeResponsePlot, _higher_harmonics,
                                            _period_error, _ratio_phrase)
from shaketable_lab.figures.style import COLORS, figure_style, new_figure, set_alt_text

__all__ = [
    "fig5_harmonics", "fig6_time_response",
    "step_response_figure", "closed_loop_bode_figure", "cost_curve_figure",
    "f_test_figure", "static_hosidf_figure", "friction_figure", "tracking_comparison_figure",
    "stick_slip_figure", "save_paper_figures"
]
# Every figure function attaches a one-sentence description of what it shows, with
# its key numbers computed from the data drawn: see shaketable_lab.figures.style.alt_text.


def fig5_harmonics(analysis_uncompensated, analysis_compensated, *, title=None,
                   label_compensated: str = "compensated"):
    """Fig. 5: harmonic magnitudes, squares uncompensated, circles compensated, log scale.

    Parameters
    ----------
    analysis_uncompensated, analysis_compensated : HarmonicAnalysis
    title : str or None
    label_compensated : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    K = analysis_uncompensated.k[-1]
    fig, ax = new_figure(figsize=(7.5, 4.4))
    with figure_style():
        plot = HarmonicPlot(ax, int(K))
        plot.update(analysis_uncompensated, analysis_compensated, label_compensated)
        ax.set_title(title or "Fig. 5 — output harmonics, uncompensated (□) and compensated (○)")
    K = int(K)
    s_off, n_off = _higher_harmonics(analysis_uncompensated, K)
    s_on, n_on = _higher_harmonics(analysis_compensated, K)
    return set_alt_text(fig, (
        f"Output harmonics |Ȳ(kω0)| for k = 1 to {K} on a log scale, with the fundamental at "
        f"{q(analysis_compensated.amplitude[1], 'm')}: the harmonics k = 2 to {K} sum to "
        f"{q(s_off, 'm')} uncompensated ({n_off} significant) and {q(s_on, 'm')} {label_compensated} "
        f"({n_on} significant), {_ratio_phrase(s_off, s_on)}"))


def fig6_time_response(uncompensated, compensated, *, period=None, zoom_half_width_s=0.06,
                       title=None, label_compensated: str = "compensated"):
    """Fig. 6: time response of reference, uncompensated and compensated position.

    Parameters
    ----------
    uncompensated, compensated : SimulationResult
    period : int or None
        The period shown in the zoom and error panels (default: the last).
    zoom_half_width_s : float
        Half width of the zoom window around the positive peak, s.
    title : str or None
    label_compensated : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = new_figure(1, 3, figsize=(12, 3.8))
    with figure_style():
        plot = TimeResponsePlot(axes, labels=("uncompensated", label_compensated))
        plot.update(uncompensated, compensated, period, zoom_half_width_s)
        fig.suptitle(title or "Fig. 6 — time response: reference (solid), uncompensated "
                              "(dash-dot), compensated (dashed)")
    shown, e_off = _period_error(uncompensated, period)
    _, e_on = _period_error(compensated, period)
    f0 = uncompensated.settings.f0_hz
    n_per = int(round(uncompensated.t.size * f0 / uncompensated.fs_hz))
    return set_alt_text(fig, (
        f"Time response to a {q(np.max(np.abs(uncompensated.r)), 'm')}, {q(f0, 'Hz')} sine over "
        f"{n_per} periods, with a zoom at a peak and the tracking error over period {shown + 1}: "
        f"the peak error there is {q(e_off, 'm')} uncompensated and {q(e_on, 'm')} {label_compensated}"))


def step_response_figure(responses):
    """Step responses, one line per ``(label, t, x)``; x in m for a 1 m step.

    Parameters
    ----------
    responses : iterable of (str, array_like, array_like)
        Label, time t (s) and position x (m) of each response.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7, 3.8))
    for label, t, x in responses:
        ax.plot(1e3 * np.asarray(t), x, label=label)
    ax.axhline(1.0, color="#888888", lw=0.8)
    ax.set_xlabel("time t, ms")
    ax.set_ylabel("position x for a 1 m step, m")
    ax.set_title("step responses")
    ax.legend()
    return set_alt_text(fig, "Step responses to a 1 m step: " + _step_phrases(responses))


def _step_phrases(responses) -> str:
    from shaketable_lab.figures.design import _step_phrase

    return clauses(_step_phrase(label, t, x) for label, t, x in responses)


def closed_loop_bode_figure(systems, f_hz=None):
    """Magnitude and phase of transfer functions against frequency in Hz.

    Parameters
    ----------
    systems : sequence of (str, control.TransferFunction)
    f_hz : array_like or None
        Frequencies, Hz (default 0.1 Hz to 1 kHz).

    Returns
    -------
    matplotlib.figure.Figure
    """
    f_hz = np.logspace(-1, 3, 400) if f_hz is None else np.asarray(f_hz)
    fig, (am, ap) = new_figure(2, 1, figsize=(7, 5), sharex=True)
    for label, sys in systems:
        resp = sys(2j * np.pi * f_hz)
        am.semilogx(f_hz, 20 * np.log10(np.abs(resp)), label=label)
        ap.semilogx(f_hz, np.degrees(np.unwrap(np.angle(resp))), label=label)
    am.set_ylabel("|X/R|, dB")
    ap.set_ylabel("phase, degrees")
    ap.set_xlabel("frequency f, Hz")
    am.legend()
    am.set_title("closed-loop frequency response")
    parts = []
    for label, sys in systems:
        mag = 20 * np.log10(np.abs(sys(2j * np.pi * f_hz)))
        j = int(np.argmax(mag))
        below = np.nonzero(mag < -3.0)[0]
        part = f"{label} reaches at most {num(mag[j])} dB, at {q(f_hz[j], 'Hz')},"
        if below.size:
            part += f" and falls below −3 dB at {q(f_hz[below[0]], 'Hz')}"
        part = part.rstrip(",")
        parts.append(part)
    return set_alt_text(fig, (f"Closed-loop magnitude and phase from {q(f_hz.min(), 'Hz')} to "
                              f"{q(f_hz.max(), 'Hz')}: " + clauses(parts)))


_EXTRA_STYLES = (("#2ca02c", "--", "s"), ("#9467bd", ":", "^"), ("#8c564b", "-.", "D"),
                 ("#17becf", (0, (5, 1, 1, 1)), "v"))
"""Colour, line style and marker of the extra curves of :func:`cost_curve_figure`, in turn."""


def cost_curve_figure(tuning, *, extra=()):
    """J(FF) of a :class:`~shaketable_lab.tuning.TuningResult`, with FF* and the zero band.

    The tuned cost is drawn solid with dots; each of ``extra``'s
    ``(label, ff_grid, cost)`` curves (other costs) gets its own colour,
    line style and marker.  The zero-cost band is shaded and has a patch in
    the legend; a band that is a single grid point is drawn as a narrow
    strip (1 % of the FF range) so that it stays visible, and the legend
    says so.

    Parameters
    ----------
    tuning : TuningResult
    extra : sequence of (str, array_like, array_like)

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Patch

    fig, ax = new_figure(figsize=(7.5, 4))
    ax.plot(tuning.ff_grid, tuning.cost, "-", marker=".", color=COLORS["compensated"],
            label=f"J, cost '{tuning.method}'")
    for j, (label, ff, cost) in enumerate(extra):
        color, ls, marker = _EXTRA_STYLES[j % len(_EXTRA_STYLES)]
        ax.plot(ff, cost, color=color, ls=ls, marker=marker, ms=3.5, label=label)
    handles, labels = ax.get_legend_handles_labels()
    ff_star = ax.axvline(tuning.ff_opt, color=COLORS["reference"], ls="-.", lw=1.2)
    handles.append(ff_star)
    labels.append(f"FF* = {tuning.ff_opt:.4g} A")
    if tuning.band:
        lo, hi = tuning.band
        span = float(np.ptp(tuning.ff_grid)) or 1.0
        if hi - lo < 0.01 * span:
            mid = 0.5 * (lo + hi)
            lo, hi = mid - 0.005 * span, mid + 0.005 * span
            text = f"J = 0 band: one grid point, FF = {tuning.band[0]:.4g} A"
        else:
            text = f"J = 0 band, {lo:.4g}–{hi:.4g} A"
        style = dict(facecolor=COLORS["highlight"], alpha=0.35, edgecolor=COLORS["highlight"])
        ax.axvspan(lo, hi, **style)
        handles.append(Patch(**style))
        labels.append(text)
    ax.set_xlabel("feedforward gain FF, A")
    ax.set_ylabel("cost J (relative harmonic amplitude)")
    ax.set_title("HOSIDF cost against the feedforward gain", pad=4)
    # outside the axes: the legend never covers a curve, FF* or the band
    fig.legend(handles, labels, loc="outside upper center", ncols=2, handlelength=2.6, fontsize=8)
    ff, cost = np.asarray(tuning.ff_grid, dtype=float), np.asarray(tuning.cost, dtype=float)
    first = int(np.argmin(ff))
    text = (f"HOSIDF cost J ('{tuning.method}') against the feedforward gain from {q(ff.min(), 'A')} to "
            f"{q(ff.max(), 'A')}: J is {num(cost[first])} at FF = {q(ff[first], 'A')} and lowest, "
            f"{num(cost.min())}, with FF* = {q(tuning.ff_opt, 'A')}")
    if tuning.band:
        lo, hi = tuning.band
        text += (f", and J = 0 only at FF = {q(lo, 'A')}" if q(lo, "A") == q(hi, "A")
                 else f", and J = 0 from {q(lo, 'A')} to {q(hi, 'A')}")
    if extra:
        text += f"; also drawn: {and_list(label for label, _, _ in extra)}"
    return set_alt_text(fig, text)


def f_test_figure(snr_samples, n_periods: int, eta: float = 0.95):
    """Histogram of the Eq. 8 statistic on noise-only data against the F(2, 2(N−1)) density.

    Parameters
    ----------
    snr_samples : array_like
        Values of the statistic for bins that hold only noise.
    n_periods : int
        N of the analysis.
    eta : float
        Confidence level whose threshold is drawn.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from scipy import stats

    snr = np.asarray(snr_samples).ravel()
    fig, ax = new_figure(figsize=(7, 3.8))
    top = np.quantile(snr, 0.995)
    ax.hist(snr, bins=80, range=(0, top), density=True, color=COLORS["block"], ec="#8899aa",
            label=f"noise-only statistic ({snr.size} bins)")
    x = np.linspace(1e-3, top, 400)
    ax.plot(x, stats.f.pdf(x, 2, 2 * (n_periods - 1)), color=COLORS["compensated"],
            label=f"F(2, {2 * (n_periods - 1)}) density")
    crit = stats.f.ppf(eta, 2, 2 * (n_periods - 1))
    ax.axvline(crit, color=COLORS["uncompensated"], ls="--",
               label=f"threshold F^η, η = {eta:g}: {100 * np.mean(snr > crit):.1f} % flagged")
    ax.set_xlabel("|Ȳ|² / σ²  (Eq. 8 statistic, dimensionless)")
    ax.set_ylabel("probability density")
    ax.legend()
    return set_alt_text(fig, (
        f"Histogram of the Eq. 8 statistic over {snr.size} noise-only bins against the "
        f"F(2, {2 * (n_periods - 1)}) density: {num(100 * np.mean(snr > crit))} % exceed the threshold "
        f"{num(crit)} of η = {eta:g}, where {num(100 * (1 - eta))} % are expected"))


def static_hosidf_figure(curves, K: int):
    """Magnitudes :math:`|H_k|` of static nonlinearities: ``curves`` holds ``(label, H)`` with H of length K + 1.

    Parameters
    ----------
    curves : sequence of (str, array_like)
        Label and HOSIDFs :math:`H_0 \\ldots H_K` (output/input^k) of each nonlinearity.
    K : int
        The highest harmonic drawn.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7, 3.8))
    k = np.arange(1, K + 1)
    width = 0.8 / max(len(curves), 1)
    for j, (label, H) in enumerate(curves):
        ax.bar(k + (j - (len(curves) - 1) / 2) * width, np.abs(np.asarray(H)[1:K + 1]), width,
               label=label)
    ax.set_xticks(k)
    ax.set_xlabel("harmonic number k")
    ax.set_ylabel("|H_k| (output / input^k)")
    ax.set_yscale("log")
    ax.set_ylim(1e-4, None)
    ax.legend()
    parts = []
    for label, H in curves:
        mag = np.abs(np.asarray(H))[1:K + 1]
        j = int(np.argmax(mag[1:])) + 1 if mag.size > 1 else 0
        parts.append(f"{label} has |H_1| = {num(mag[0])} and its largest higher harmonic "
                     f"|H_{j + 1}| = {num(mag[j])}")
    return set_alt_text(fig, f"Bar chart of |H_k| for k = 1 to {K} on a log scale: " + clauses(parts))


def friction_figure(models, v_max_m_s: float = 0.05):
    """Friction laws F(v), A against m/s.

    Parameters
    ----------
    models : sequence of (str, Friction)
    v_max_m_s : float
        Velocity range shown, ± m/s.

    Returns
    -------
    matplotlib.figure.Figure
    """
    v = np.linspace(-v_max_m_s, v_max_m_s, 801)
    v = v[v != 0]
    fig, ax = new_figure(figsize=(6.5, 3.6))
    for label, model in models:
        ax.plot(1e3 * v, model.force(v), label=label)
    ax.set_xlabel("velocity v, mm/s")
    ax.set_ylabel("friction F, A (current-equivalent)")
    ax.legend()
    v_low = v[v > 0].min()
    parts = [f"{label} gives {q(float(model.force(np.array([v_low]))[0]), 'A')} just above zero and "
             f"{q(float(model.force(np.array([v[-1]]))[0]), 'A')} at {num(1e3 * v[-1])} mm/s"
             for label, model in models]
    return set_alt_text(fig, (f"Friction against velocity within ±{num(1e3 * v_max_m_s)} mm/s, "
                              f"odd in v: " + clauses(parts)))


def tracking_comparison_figure(runs, period: int | None = None):
    """Tracking error over one period for several runs: ``(label, SimulationResult)`` pairs.

    Parameters
    ----------
    runs : sequence of (str, SimulationResult)
        Label and run of each line.
    period : int or None
        The period drawn, counted from 0 (default: the last).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(8, 3.8))
    for label, res in runs:
        f0 = res.settings.f0_hz
        n_per = int(round(res.t.size * f0 / res.fs_hz))
        p = n_per - 1 if period is None else period
        one = (res.t >= p / f0) & (res.t < (p + 1) / f0)
        m = res.metrics()
        ax.plot(res.t[one], 1e3 * (res.r - res.x)[one],
                label=f"{label}: RMS {1e3 * m.rms_error_m:.3f} mm")
    ax.set_xlabel("time t, s")
    ax.set_ylabel("tracking error r − x, mm")
    ax.legend()
    parts = []
    for label, res in runs:
        _, peak = _period_error(res, period)
        parts.append(f"{label} peaks at {q(peak, 'm')} (RMS {q(res.metrics().rms_error_m, 'm')})")
    return set_alt_text(fig, "Tracking error r − x over one period: " + clauses(parts))


def stick_slip_figure(result, *, center_s: float | None = None, half_width_s: float = 0.05):
    """Velocity, current and friction around a velocity reversal: where the stage sticks.

    Parameters
    ----------
    result : SimulationResult
        A single run (with its friction force stored).
    center_s : float or None
        Centre of the window, s (default: the positive peak of the last period).
    half_width_s : float
        Half width of the window, s.

    Returns
    -------
    matplotlib.figure.Figure
    """
    f0 = result.settings.f0_hz
    if center_s is None:
        n_per = int(round(result.t.size * f0 / result.fs_hz))
        center_s = (n_per - 1 + 0.25) / f0
    t = result.t
    w = np.abs(t - center_s) <= half_width_s
    v = np.gradient(result.x, t)
    stuck = np.r_[np.diff(result.x) == 0.0, False]
    fig, (av, ai) = new_figure(2, 1, figsize=(8, 5), sharex=True)
    av.plot(t[w], 1e3 * v[w], color=COLORS["compensated"], label="stage velocity")
    av.fill_between(t[w], 0, 1, where=stuck[w], transform=av.get_xaxis_transform(),
                    color=COLORS["highlight"], alpha=0.25, label="stuck (v = 0)")
    av.set_ylabel("velocity, mm/s")
    av.legend(loc="upper right")
    ai.plot(t[w], result.i[w], color=COLORS["reference"], label="drive current i")
    ai.plot(t[w], result.friction_force[w], "--", color=COLORS["uncompensated"], label="friction F")
    ai.set_xlabel("time t, s")
    ai.set_ylabel("current, A")
    ai.legend(loc="upper right")
    av.set_title("stick at a velocity reversal")
    n_stuck = int(np.sum(stuck[w]))
    text = (f"Stage velocity, drive current and friction within ±{q(half_width_s, 's')} of "
            f"t = {q(center_s, 's')}: ")
    if n_stuck:
        cur = result.i[w & stuck]
        text += (f"the stage is stuck for {plural(n_stuck, 'sample')} ({q(n_stuck / result.fs_hz, 's')}) while "
                 f"the current moves from {q(cur[0], 'A')} to {q(cur[-1], 'A')}, and friction spans "
                 + span(result.friction_force[w], "A"))
    else:
        text += "the stage does not stick, and friction spans " + span(result.friction_force[w], "A")
    return set_alt_text(fig, text)


def save_paper_figures(out_dir, comparison) -> list[str]:
    """Write Fig. 1–6 as PNG into ``out_dir``; returns the paths written.

    Each file is written to a temporary name and renamed, so an error
    leaves no partial image behind.

    Parameters
    ----------
    out_dir : str
        An existing folder.
    comparison : CompensationComparison
        From :func:`shaketable_lab.reproduction.compare_compensation`.
    """
    from shaketable_lab.figures import diagrams

    figs = {
        "fig1_hosidf_fft.png": diagrams.fig1_hosidf_fft(),
        "fig2_tuning_flowchart.png": diagrams.fig2_tuning_flowchart(),
        "fig3_shake_table.png": diagrams.fig3_shake_table(),
        "fig4_block_diagram.png": diagrams.fig4_block_diagram(),
        "fig5_harmonics.png": fig5_harmonics(comparison.analysis_uncompensated,
                                             comparison.analysis_compensated),
        "fig6_time_response.png": fig6_time_response(comparison.uncompensated,
                                                     comparison.compensated),
    }
    written = []
    for name, fig in figs.items():
        path = os.path.join(out_dir, name)
        tmp = os.path.join(out_dir, f".tmp-{name}")
        with figure_style():
            fig.savefig(tmp, format="png")
        os.replace(tmp, path)
        written.append(path)
    return written
