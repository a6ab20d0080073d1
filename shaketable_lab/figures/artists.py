"""The artist groups Fig. 5 and Fig. 6 are drawn with, and the lab's four panels.

:class:`HarmonicPlot` (|Ȳ(kω0)| with the detection threshold) and :class:`TimeResponsePlot`
(the reference and the position over a period, the error, a zoom on a reversal) draw on an
axes they are given and update their data in place; :class:`ExplorerFigure` arranges them, with
the current and the J(FF) curve, for the interactive lab of ``shaketable_lab.widgets``, which
redraws only what a slider changed.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.figures._text import num, q
from shaketable_lab.figures.style import COLORS, alt_text, figure_style, new_figure, set_alt_text

__all__ = ["HarmonicPlot", "TimeResponsePlot", "ExplorerFigure"]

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
