"""The lab's picture: :class:`~shaketable_lab.figures.ExplorerFigure` made fast and readable.

* **Legends outside the data**: one figure legend above the panels replaces the
  four legends inside the axes (they covered the harmonics at k = 5 and the error).
* **Readable text**: rendered at 100 dpi, so 10 pt text is about 14 px on screen
  at the image's natural width (it was about 9 px at 72 dpi).
* **Blitting**: the axes, ticks, labels, titles and legend are drawn once and kept
  as pixels; every update draws only the data artists over them.  Each panel's
  limits are rounded outward to 1-2-5 steps (decades on the log panel) and kept
  while the data fit and fill a fair part of them, so moving FF — and most
  changes of friction, noise, η or the filter — reuse the background; a full
  redraw happens when a panel's limits must change (f0, periods, a new scale).
"""

from __future__ import annotations

import io

import numpy as np

from shaketable_lab.figures import ExplorerFigure
from shaketable_lab.figures.style import COLORS, figure_style

__all__ = ["LabFigure"]


def _union(lim, lo, hi):
    return (lo, hi) if lim is None else (min(lim[0], lo), max(lim[1], hi))


def _inside(lim, lo, hi) -> bool:
    return lim is not None and lo >= lim[0] and hi <= lim[1]


class LabFigure(ExplorerFigure):
    """The four panels of the lab, with a background kept for fast FF updates.

    Parameters
    ----------
    K : int
        Highest harmonic shown.
    figsize : tuple of float
        Size in inches.
    dpi : int
        Resolution of the PNG.
    """

    _PAD = 0.12  # fraction of a linear panel's data range added above and below

    def __init__(self, K: int = 10, figsize=(9.6, 6.0), dpi: int = 100):
        super().__init__(K, figsize=figsize, dpi=dpi)
        from matplotlib.lines import Line2D

        for ax in self.fig.axes:
            if ax.get_legend() is not None:
                ax.get_legend().remove()
        h = self.harmonics
        h.on_sig.set_label("current FF")  # so HarmonicPlot.update never re-creates its legend
        self.cost_marker.set_color(COLORS["compensated"])
        self.cost_marker.set_linestyle(":")
        c_off, c_on = COLORS["uncompensated"], COLORS["compensated"]
        handles = [
            Line2D([], [], color=c_off, ls="-.", marker="s", ms=6, label="FF = 0 (□, dash-dot)"),
            Line2D([], [], color=c_on, ls="--", marker="o", ms=6, label="current FF (○, dashed; dotted marker on J)"),
            Line2D([], [], color=COLORS["reference"], lw=1.2, label="reference r"),
            Line2D([], [], color="#555555", ls="none", marker="o", mfc="white", ms=6,
                   label="hollow: not significant (Eq. 8)"),
            Line2D([], [], color=COLORS["noise"], lw=1.0, drawstyle="steps-mid", label="detection threshold"),
            Line2D([], [], color=c_on, marker=".", ms=5, label="J(FF), Eq. 7"),
            Line2D([], [], color=COLORS["highlight"], ls="none", marker="o", mfc="white", ms=5,
                   label="J = 0 (nothing significant)"),
        ]
        with figure_style():
            self.legend = self.fig.legend(handles=handles, loc="outside upper center", ncols=4,
                                          fontsize=9, frameon=False, handlelength=2.4,
                                          columnspacing=1.2)
        self.cost_placeholder = self.ax_cost.text(
            0.5, 0.5, "computing J(FF) for the new setting…", transform=self.ax_cost.transAxes,
            ha="center", va="center", fontsize=10, color="#444444", visible=False)
        # every data artist is drawn over the kept background, which holds only the axes, ticks,
        # labels, titles and the legend: a new setting whose curves fit the same (rounded)
        # limits is a blit too
        self._moving = [h.off_sig, h.off_not, h.on_sig, h.on_not, h.threshold, self.cost_line,
                        self.cost_zero, self.cost_marker, *self.time.lines["zoom"], self.time.err_off,
                        self.time.err_on, self.cost_placeholder]
        for artist in self._moving:
            artist.set_animated(True)
        self._panels = [h.ax, self.ax_cost, self.time.ax_zoom, self.time.ax_err]
        self._background = None
        self._background_key = None
        self._limits: dict = {}
        self._fixed = None
        self.last_draw = "none"
        """``"full"`` or ``"blit"``: how the last :meth:`png` was drawn."""

    def reset_limits(self):
        """Forget the kept axis limits (the next update rounds them anew)."""
        self._limits = {}

    # -- data ------------------------------------------------------------------------------
    def update(self, off, on, analysis_off, analysis_on, ff_grid, cost, ff_gain,
               note: str = "", zoom_half_width_s: float = 0.06):
        """Set every artist's data; ``ff_grid``/``cost`` may be ``None`` while J(FF) is computed.

        Parameters
        ----------
        off, on : SimulationResult
            The FF = 0 run and the run at ``ff_gain``.
        analysis_off, analysis_on : HarmonicAnalysis
        ff_grid, cost : numpy.ndarray or None
            The J(FF) curve.
        ff_gain : float
            Current FF, A.
        note : str
            Text of the strip below the panels (the static frames' message).
        zoom_half_width_s : float
            Half width of the zoom window, s.
        """
        pending = ff_grid is None or cost is None
        if pending:
            ff_max = max(float(ff_gain), 1.0)
            if self._fixed is not None and self._fixed[0] is not None:
                ff_max = max(ff_max, float(np.max(self._fixed[0])))
            grid, curve = np.array([0.0, ff_max]), np.array([np.nan, np.nan])
        else:
            grid, curve = np.asarray(ff_grid, dtype=float), np.asarray(cost, dtype=float)
        finite_curve = bool(np.all(np.isfinite(curve)))
        shown = np.where(np.isfinite(curve), curve, np.nan) if not pending else np.zeros_like(curve)
        with np.errstate(all="ignore"):
            super().update(off, on, analysis_off, analysis_on, grid, shown, ff_gain, note=note,
                           zoom_half_width_s=zoom_half_width_s)
        if not pending and not finite_curve:
            self.alt_text = (f"Lab panels at FF = {ff_gain:.2f} A: the cost J is undefined where the output "
                             "has no fundamental (the stage does not move), so no J(FF) curve is drawn")
        if pending:
            self.cost_line.set_data([], [])
            self.cost_zero.set_data([], [])
            self.alt_text = (f"Lab panels at FF = {ff_gain:.2f} A for a new setting; the cost curve J(FF) "
                             "is still being computed")
        self.cost_placeholder.set_visible(pending)
        self._apply_sticky_limits(cost_pending=pending)
        self._fixed = (None if pending else ff_grid, cost)

    def _apply_sticky_limits(self, cost_pending=False):
        h, t = self.harmonics, self.time
        values = [np.asarray(line.get_ydata(), dtype=float)
                  for line in (h.off_sig, h.off_not, h.on_sig, h.on_not)]
        values = np.concatenate([v for v in values if v.size] or [np.array([1e-9])])
        lo, hi = max(float(values.min()), 1e-11), float(values.max())
        self._fit("harmonics", h.ax, lo, hi, log=True)
        for key, ax, lines in (("zoom", t.ax_zoom, t.lines["zoom"]), ("error", t.ax_err, (t.err_off, t.err_on))):
            data = np.concatenate([np.asarray(line.get_ydata(), dtype=float) for line in lines])
            if data.size:
                self._fit(key, ax, float(data.min()), float(data.max()))
        if cost_pending and "cost" in self._limits:  # keep the panel as it was until the curve comes
            self.ax_cost.set_ylim(*self._limits["cost"])
            return
        cost = np.asarray(self.cost_line.get_ydata(), dtype=float)
        cost = cost[np.isfinite(cost)]
        top = float(cost.max()) if cost.size and cost.max() > 0 else 1.0
        self._fit("cost", self.ax_cost, 0.0, top, floor_zero=True)

    def _fit(self, key, ax, lo, hi, log=False, floor_zero=False):
        """Keep the panel's limits while the data fit and fill a fair part of them; else round anew.

        Limits are rounded outward to 1-2-5 steps (decades on the log panel), so they stay
        the same over many FF values and neighbouring settings: the background is reused.
        """
        lim = self._limits.get(key)
        if log:
            fits = _inside(lim, lo, hi) and np.log10(lim[1] / lim[0]) <= np.log10(hi / lo) + 3.0
        else:
            fits = _inside(lim, lo, hi) and (hi - lo) >= 0.3 * (lim[1] - lim[0])
        if not fits:
            if log:
                lim = (10.0 ** np.floor(np.log10(lo / 2)), 10.0 ** np.ceil(np.log10(hi * 2)))
            else:
                span = max(hi - lo, 1e-12 * max(1.0, abs(hi)))
                raw = span / 4
                mag = 10.0 ** np.floor(np.log10(raw))
                step = mag * next(m for m in (1.0, 2.0, 2.5, 5.0, 10.0) if m * mag >= raw)
                low = np.floor((lo - self._PAD * span) / step) * step
                high = np.ceil((hi + self._PAD * span) / step) * step
                if floor_zero:
                    low = -0.05 * high
                lim = (float(low), float(high))
            self._limits[key] = lim
        ax.set_ylim(*lim)

    # -- pixels ----------------------------------------------------------------------------
    def _key(self):
        axes_state = tuple((ax.get_xlim(), ax.get_ylim()) for ax in self._panels)
        return axes_state, self.note.get_text()

    def png(self, *, full: bool = False) -> bytes:
        """The figure as PNG bytes: a blit over the kept background when only FF moved.

        Parameters
        ----------
        full : bool
            Redraw everything even when the background could be reused.
        """
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from PIL import Image

        canvas = self.fig.canvas if isinstance(self.fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(self.fig)
        key = self._key()
        with figure_style():
            if self._background is not None and not full and self._background_key == key:
                canvas.restore_region(self._background)
                self.last_draw = "blit"
            else:
                canvas.draw()  # everything but the data artists
                if self.fig.get_layout_engine() is not None:
                    self.fig.set_layout_engine("none")  # keep the first layout from now on
                self._background = canvas.copy_from_bbox(self.fig.bbox)
                self._background_key = key
                self.last_draw = "full"
            renderer = canvas.get_renderer()
            for artist in self._moving:
                artist.draw(renderer)
        buf = io.BytesIO()
        Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1) \
            .convert("RGB").save(buf, format="PNG", compress_level=1)
        return buf.getvalue()
