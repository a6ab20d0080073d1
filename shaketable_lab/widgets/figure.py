"""The lab's picture: :class:`~shaketable_lab.figures.ExplorerFigure` made fast and readable.

* **Legends outside the data**: one figure legend above the panels replaces the
  four legends inside the axes (they covered the harmonics at k = 5 and the error).
* **Readable text**: rendered at 100 dpi, so 10 pt text is about 14 px on screen
  at the image's natural width (it was about 9 px at 72 dpi).
* **Blitting**: while only the FF gain moves, the axes, ticks, labels, legend and
  the FF = 0 curves stay as they are; the background is kept as pixels and only
  the artists of the current FF (its harmonics, the detection threshold, the FF
  marker, its zoom and error curves) are drawn over it.  The axis limits are
  *sticky* for a model setting: they only grow, so the picture does not jump while
  FF moves, and a full redraw happens only when a curve would leave its panel or
  the setting changes.
"""

from __future__ import annotations

import io

import numpy as np

from ..figures import ExplorerFigure
from ..style import COLORS, figure_style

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
        zoom_r, zoom_off, zoom_on = self.time.lines["zoom"]
        self._moving = [h.on_sig, h.on_not, h.threshold, self.cost_marker, zoom_on, self.time.err_on]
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
        """Forget the sticky axis limits (call when the model setting changes)."""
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
        else:
            finite = curve[np.isfinite(curve)]
            top = float(finite.max()) if finite.size and finite.max() > 0 else 1.0
            self.ax_cost.set_ylim(-0.05 * top, 1.1 * top)
        self.cost_placeholder.set_visible(pending)
        self._apply_sticky_limits()
        # what the background shows: the FF = 0 run, the curve, the note
        self._fixed = (None if pending else ff_grid, cost, off, analysis_off, self.note.get_text())

    def _apply_sticky_limits(self):
        h, t = self.harmonics, self.time
        values = [np.asarray(line.get_ydata(), dtype=float)
                  for line in (h.off_sig, h.off_not, h.on_sig, h.on_not)]
        values = np.concatenate([v for v in values if v.size] or [np.array([1e-9])])
        lo, hi = max(float(values.min()), 1e-11), float(values.max())
        self._grow("harmonics", h.ax, lo, hi, log=True)
        for key, ax, lines in (("zoom", t.ax_zoom, t.lines["zoom"]), ("error", t.ax_err, (t.err_off, t.err_on))):
            data = np.concatenate([np.asarray(line.get_ydata(), dtype=float) for line in lines])
            if data.size:
                self._grow(key, ax, float(data.min()), float(data.max()))

    def _grow(self, key, ax, lo, hi, log=False):
        lim = self._limits.get(key)
        if not _inside(lim, lo, hi):
            if log:
                new = (lo / 4, hi * 4)
            else:
                pad = self._PAD * (hi - lo) + 1e-12
                new = (lo - pad, hi + pad)
            lim = _union(lim, *new)
            self._limits[key] = lim
        ax.set_ylim(*lim)

    # -- pixels ----------------------------------------------------------------------------
    def _key(self):
        fixed = self._fixed
        axes_state = tuple((ax.get_xlim(), ax.get_ylim()) for ax in self._panels)
        return (axes_state, fixed[4], tuple(id(x) for x in fixed[:4]), self.cost_placeholder.get_visible())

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
        fixed = self._fixed
        same = (self._background is not None and not full and self._background_key is not None
                and self._background_key[0] == key[0] and self._background_key[1] == key[1]
                and self._background_key[3] == key[3]
                and all(a is b for a, b in zip(self._background_objects, fixed[:4])))
        with figure_style():
            if same:
                canvas.restore_region(self._background)
                self.last_draw = "blit"
            else:
                canvas.draw()  # everything but the moving artists
                if self.fig.get_layout_engine() is not None:
                    self.fig.set_layout_engine("none")  # keep the first layout from now on
                self._background = canvas.copy_from_bbox(self.fig.bbox)
                self._background_key = self._key()
                self._background_objects = fixed[:4]
                self.last_draw = "full"
            renderer = canvas.get_renderer()
            for artist in self._moving:
                artist.draw(renderer)
        buf = io.BytesIO()
        Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1) \
            .convert("RGB").save(buf, format="PNG", compress_level=1)
        return buf.getvalue()
