"""The paper's result figures (Fig. 5, 6) and the book's other plots, in one style.

Fig. 1–4 (schematics) live in :mod:`shaketable_lab.figures.diagrams`.  The reusable
artist groups :class:`HarmonicPlot` and :class:`TimeResponsePlot` draw
Fig. 5 and Fig. 6 and also serve the sliders of ``shaketable_lab.widgets``,
which update their data instead of rebuilding figures.  Nothing here
computes results: every function takes what the library computed.
"""

from __future__ import annotations

import os

import numpy as np

from shaketable_lab.figures._text import and_list, clauses, num, plural, q, span
from shaketable_lab.figures.style import COLORS, alt_text, figure_style, new_figure, set_alt_text

__all__ = [
    "HarmonicPlot", "TimeResponsePlot", "fig5_harmonics", "fig6_time_response",
    "step_response_figure", "closed_loop_bode_figure", "cost_curve_figure",
    "f_test_figure", "static_hosidf_figure", "friction_figure", "tracking_comparison_figure",
    "stick_slip_figure", "save_paper_figures", "ExplorerFigure",
]
# Every figure function attaches a one-sentence description of what it shows, with
# its key numbers computed from the data drawn: see shaketable_lab.figures.style.alt_text.

_TINY = 1e-12  # m: where exact zeros are drawn on a log axis


def _higher_harmonics(analysis, K: int):
    """Sum of |Ȳ(kω0)|, k = 2…K, m, and how many of them are significant."""
    return float(np.sum(analysis.amplitude[2:K + 1])), int(np.sum(analysis.significant[2:K + 1]))


def _ratio_phrase(before: float, after: float) -> str:
    if after == 0.0:
        return "none left"
    if after <= before:
        return f"{num(before / after)} times less"
    return f"{num(after / before)} times more"


def _period_error(res, period: int | None = None):
    """(period shown, peak |r − x| over it, m) as :class:`TimeResponsePlot` draws it."""
    f0 = res.settings.f0_hz
    n_per = int(round(res.t.size * f0 / res.fs_hz))
    period = n_per - 1 if period is None else period
    one = (res.t >= period / f0) & (res.t < (period + 1) / f0)
    return period, float(np.max(np.abs((res.r - res.x)[one]))) if one.any() else 0.0


class HarmonicPlot:
    """Fig. 5 on an axes: :math:`|\\bar Y(k\\omega_0)|` for FF = 0 (squares) and the compensated case (circles).

    Filled markers are η-significant harmonics, hollow ones are not; the grey
    steps are the detection threshold :math:`\\sqrt{F^\\eta\\sigma^2_{\\bar Y}}`
    of the compensated record.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    K : int
        Highest harmonic shown.
    """

    def __init__(self, ax, K: int):
        self.ax = ax
        self.k = np.arange(1, K + 1)
        c_off, c_on = COLORS["uncompensated"], COLORS["compensated"]
        kw = dict(ls="none", ms=7, mew=1.4)
        self.off_sig, = ax.plot([], [], "s", color=c_off, label="uncompensated (FF = 0)", **kw)
        self.off_not, = ax.plot([], [], "s", mfc="white", color=c_off, **kw)
        self.on_sig, = ax.plot([], [], "o", color=c_on, label="compensated", **kw)
        self.on_not, = ax.plot([], [], "o", mfc="white", color=c_on, **kw)
        self.threshold, = ax.step([], [], where="mid", color=COLORS["noise"], lw=1.0,
                                  label="detection threshold (Eq. 8)")
        ax.set_yscale("log")
        ax.set_xlim(0.5, K + 0.5)
        ax.set_xticks(self.k)
        ax.set_xlabel("harmonic number k (frequency k·f0)")
        ax.set_ylabel("|Ȳ(k ω0)|, m")
        ax.plot([], [], "s", mfc="white", color="#555555", ls="none", label="hollow: not significant")
        ax.legend(loc="upper right")

    def update(self, off, on, label_on: str = "compensated"):
        """Redraw from two :class:`~shaketable_lab.hosidf.HarmonicAnalysis` (updates data only)."""
        K = self.k.size
        for analysis, sig_line, not_line in ((off, self.off_sig, self.off_not),
                                             (on, self.on_sig, self.on_not)):
            amp = np.maximum(analysis.amplitude[1:K + 1], _TINY)
            sig = analysis.significant[1:K + 1]
            sig_line.set_data(self.k[sig], amp[sig])
            not_line.set_data(self.k[~sig], amp[~sig])
        thr = np.sqrt(on.threshold * on.variance[1:K + 1])
        self.threshold.set_data(self.k, np.maximum(thr, _TINY))
        if self.on_sig.get_label() != label_on:
            self.on_sig.set_label(label_on)
            self.ax.legend(loc="upper right")
        values = np.concatenate([np.maximum(a.amplitude[1:K + 1], _TINY) for a in (off, on)])
        lo = max(values.min(), 1e-11)
        self.ax.set_ylim(lo / 3, values.max() * 3)


def _fit_ylim(ax, arrays, pad_fraction=0.1):
    values = np.concatenate(arrays)
    pad = pad_fraction * (values.max() - values.min()) + 1e-9
    ax.set_ylim(values.min() - pad, values.max() + pad)


class TimeResponsePlot:
    """Fig. 6 on axes: the whole record (optional), a zoom at a peak, and the tracking error.

    Parameters
    ----------
    axes : sequence of three matplotlib.axes.Axes
        ``(whole record or None, zoom, error)``.
    labels : tuple of str
        Legend labels of the uncompensated and compensated runs.
    """

    def __init__(self, axes, labels=("uncompensated", "compensated")):
        self.ax_all, self.ax_zoom, self.ax_err = axes
        c = COLORS
        self.lines = {}
        for ax, key in ((self.ax_all, "all"), (self.ax_zoom, "zoom")):
            if ax is None:
                continue
            self.lines[key] = (
                ax.plot([], [], "-", color=c["reference"], lw=1.2, label="reference r")[0],
                ax.plot([], [], "-.", color=c["uncompensated"], label=f"x, {labels[0]}")[0],
                ax.plot([], [], "--", color=c["compensated"], label=f"x, {labels[1]}")[0],
            )
            ax.set_xlabel("time t, s")
            ax.set_ylabel("position, m")
        self.err_off, = self.ax_err.plot([], [], "-.", color=c["uncompensated"], label=labels[0])
        self.err_on, = self.ax_err.plot([], [], "--", color=c["compensated"], label=labels[1])
        self.ax_zoom.set_title("zoom at a peak (low velocity)")
        self.ax_err.set_xlabel("time t, s")
        self.ax_err.set_ylabel("tracking error r − x, mm")
        self.ax_err.set_title("error over one period")
        self.ax_err.legend(loc="lower left")
        self.ax_zoom.legend(loc="lower center")
        self.span = None
        if self.ax_all is not None:
            self.ax_all.set_title("all periods")
            self.span = self.ax_all.axvspan(0, 0, color=COLORS["highlight"], alpha=0.25)

    def update(self, off, on, period: int | None = None, zoom_half_width_s: float = 0.06):
        """Redraw from two :class:`~shaketable_lab.simulation.SimulationResult` (data only).

        ``period`` is the period shown in the zoom and error panels (default: the last).
        """
        t, r = off.t, off.r
        f0 = off.settings.f0_hz
        n_per = int(round(t.size * f0 / off.fs_hz))
        period = n_per - 1 if period is None else period
        half = min(zoom_half_width_s, 0.2 / f0)
        t_peak = (period + 0.25) / f0
        window = np.abs(t - t_peak) <= half
        for line, y in zip(self.lines["zoom"], (r, off.x, on.x)):
            line.set_data(t[window], y[window])
        self.ax_zoom.set_xlim(t_peak - half, t_peak + half)
        _fit_ylim(self.ax_zoom, [y[window] for y in (r, off.x, on.x)])
        one = (t >= period / f0) & (t < (period + 1) / f0)
        e_off, e_on = 1e3 * (r - off.x)[one], 1e3 * (r - on.x)[one]
        self.err_off.set_data(t[one], e_off)
        self.err_on.set_data(t[one], e_on)
        self.ax_err.set_xlim(period / f0, (period + 1) / f0)
        _fit_ylim(self.ax_err, [e_off, e_on])
        if self.ax_all is not None:
            step = max(1, t.size // 4000)  # the whole record is drawn decimated
            for line, y in zip(self.lines["all"], (r, off.x, on.x)):
                line.set_data(t[::step], y[::step])
            self.span.set_x(t_peak - half)
            self.span.set_width(2 * half)
            self.ax_all.set_xlim(t[0], t[-1])
            amp = np.max(np.abs(r))
            self.ax_all.set_ylim(-1.15 * amp, 1.15 * amp)


class ExplorerFigure:
    """The lab's four panels, redrawn by updating artists' data.

    Harmonics (Fig. 5 style, FF = 0 against the current FF), the cost
    J(FF) with the current FF marked, the zoom at a peak and the tracking
    error over one period (Fig. 6 style).  The lab draws it through its
    subclass ``widgets.figure.LabFigure`` (blitting, kept
    limits), both live and for the static book's frames, so the two look the same.

    Parameters
    ----------
    K : int
        Highest harmonic shown.
    figsize : tuple of float
        Size in inches.
    dpi : int
        Resolution of the rendered PNG.
    """

    _NOTE_PLACEHOLDER = "\u2002\n\u2002"
    _NOTE_WIDTH = 150  # characters per line of the note (fits 9.6 in at 8 pt)

    def __init__(self, K: int = 10, figsize=(9.6, 5.8), dpi: int = 72):
        self.fig, axes = new_figure(2, 2, figsize=figsize)
        self.fig.set_dpi(dpi)  # the explorer renders at this resolution
        self.dpi = dpi
        (ah, ac), (az, ae) = axes
        self.harmonics = HarmonicPlot(ah, K)
        ah.set_title("harmonics: FF = 0 (□) and current FF (○)")
        self.cost_line, = ac.plot([], [], ".-", color=COLORS["compensated"], ms=3, label="J(FF), Eq. 7")
        self.cost_zero, = ac.plot([], [], "o", mfc="white", color=COLORS["highlight"], ms=4,
                                  ls="none", label="J = 0 (nothing significant)")
        self.cost_marker = ac.axvline(0.0, color=COLORS["uncompensated"], ls="--", label="current FF")
        ac.set_xlabel("feedforward gain FF, A")
        ac.set_ylabel("cost J")
        ac.set_title("HOSIDF cost")
        ac.legend(loc="best")  # re-placed at every draw, away from the curve
        self.ax_cost = ac
        self.time = TimeResponsePlot((None, az, ae), labels=("FF = 0", "current FF"))
        ae.set_title("error over the last period")
        # The note is the figure's x super-label, so the layout keeps a strip
        # for it below the panels: it can never overlap an axis label.  The
        # strip is sized for two lines at the first draw and then kept.
        self.note = self.fig.supxlabel(self._NOTE_PLACEHOLDER, fontsize=8,
                                       color=COLORS["uncompensated"])
        self.alt_text = "The lab's four panels, not yet drawn."
        """One sentence describing the panels as last drawn (the image's alt text), with its numbers."""

    def update(self, off, on, analysis_off, analysis_on, ff_grid, cost, ff_gain,
               note: str = "", zoom_half_width_s: float = 0.06):
        """Redraw every panel from the library's results (artists' data only)."""
        self.harmonics.update(analysis_off, analysis_on, "current FF")
        ff_grid, cost = np.asarray(ff_grid), np.asarray(cost)
        self.cost_line.set_data(ff_grid, cost)
        zero = cost == 0.0
        self.cost_zero.set_data(ff_grid[zero], cost[zero])
        self.cost_marker.set_xdata([ff_gain, ff_gain])
        self.ax_cost.set_xlim(ff_grid.min(), ff_grid.max())
        finite = cost[np.isfinite(cost)]  # J = inf where the stage does not move: a gap
        top = float(finite.max()) if finite.size and finite.max() > 0 else 1.0
        self.ax_cost.set_ylim(-0.05 * top, 1.1 * top)
        self.time.update(off, on, zoom_half_width_s=zoom_half_width_s)
        self.note.set_text(self._wrap_note(note))
        K = int(self.harmonics.k[-1])
        s_off, _ = _higher_harmonics(analysis_off, K)
        s_on, _ = _higher_harmonics(analysis_on, K)
        _, e_off = _period_error(off)
        _, e_on = _period_error(on)
        text = (f"Lab panels at FF = {q(ff_gain, 'A')}: the harmonics k = 2 to {K} sum to "
                f"{q(s_off, 'm')} at FF = 0 and {q(s_on, 'm')} now")
        if np.isfinite(cost).any():
            best = int(np.argmin(cost))
            here = int(np.argmin(np.abs(ff_grid - ff_gain)))
            text += (f"; the cost J is lowest, {num(cost[best])}, at FF = {q(ff_grid[best], 'A')}, and "
                     f"{num(cost[here])} at the grid point nearest the current FF")
        text += (f"; the peak tracking error over the last period is {q(e_off, 'm')} at FF = 0 and "
                 f"{q(e_on, 'm')} now")
        self.alt_text = alt_text(set_alt_text(self.fig, text))

    @classmethod
    def _wrap_note(cls, note: str) -> str:
        """The note on exactly two lines (blank-padded; shortened with an ellipsis if longer).

        Always two lines, so the strip the first layout reserved fits every note.
        """
        import textwrap

        lines = textwrap.wrap(note, cls._NOTE_WIDTH) if note else []
        if len(lines) > 2:
            lines = [lines[0], textwrap.shorten(" ".join(lines[1:]), cls._NOTE_WIDTH, placeholder=" …")]
        lines += ["\u2002"] * (2 - len(lines))
        return "\n".join(lines)

    def png(self) -> bytes:
        """The figure as PNG bytes at the explorer's resolution.

        One Agg draw, then a fast PNG encoding.  The first call lays the
        figure out (constrained layout); later calls keep that layout, so a
        redraw only re-renders the artists.
        """
        import io

        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from PIL import Image

        canvas = self.fig.canvas if isinstance(self.fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(self.fig)
        with figure_style():
            canvas.draw()
        if self.fig.get_layout_engine() is not None:
            self.fig.set_layout_engine("none")
        buf = io.BytesIO()
        Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1) \
            .convert("RGB").save(buf, format="PNG", compress_level=1)
        return buf.getvalue()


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
