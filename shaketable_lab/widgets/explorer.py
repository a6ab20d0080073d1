"""The live lab: ipywidgets controls around :class:`~shaketable_lab.widgets.model.LabModel`.

Every number control is a slider with a text box beside it: a typed value
outside the slider's range (or between its steps) is not clamped silently —
the lab says what it used instead, next to the control.  The FF slider only
re-simulates one run and blits the picture (:class:`~shaketable_lab.widgets.figure.LabFigure`);
a model slider shows the new runs at once and fills in the J(FF) curve a
moment later, so no key press waits for the 49-run curve.

The controls are declared once, in the table ``CONTROLS``: each ``Control``
row names the setting it sets, its label, the unit it shows and the scale from
the setting's SI value to that unit, and its range.  The explorer builds its
widgets, reads the settings back and writes settings into them from that table
alone, so a unit conversion lives in one row and a new row is a new control.
"""

from __future__ import annotations

import asyncio
import html
import math
import os
import time
import warnings

import numpy as np

from shaketable_lab.widgets.controls import _SETTING_FIELDS, CONTROLS, FF_FIELD, Control
from shaketable_lab.widgets.model import LabModel, LabSettings, LabView, format_cost

__all__ = ["LabExplorer", "show_lab", "show_ff_study"]


_ICONS = {"info": "ℹ️", "warning": "⚠️"}

# ipywidgets gives no way to name a slider's handle or set its aria-valuetext, so the
# lab's container carries this small script (run once by the browser when an HTML
# widget renders an <img> that fails to load).  It names every handle after its
# label and announces the value with its unit, e.g. "FF gain: 2.05 A".
_A11Y_SCRIPT = r"""
(function(img){var root=img.closest('.stl-live');if(!root)return;
function txt(e){return e?e.textContent.trim():'';}
function wire(){root.querySelectorAll('.widget-slider').forEach(function(w){
 var h=w.querySelector('.noUi-handle');if(!h||h.dataset.stlWired)return;h.dataset.stlWired='1';
 var label=txt(w.querySelector('.widget-label'));var m=/^(.*?)\s*\(([^)]*)\)\s*$/.exec(label);
 var name=m?m[1]:label,unit=m?m[2]:'';h.setAttribute('aria-label',name);
 function say(){var ro=w.querySelector('.widget-readout');var v=ro&&ro.offsetParent!==null?txt(ro):
  String(+parseFloat(h.getAttribute('aria-valuetext')||h.getAttribute('aria-valuenow')).toFixed(4));
  var t=(v+' '+unit).trim();if(h.getAttribute('aria-valuetext')!==t)h.setAttribute('aria-valuetext',t);}
 new MutationObserver(say).observe(h,{attributes:true,attributeFilter:['aria-valuenow','aria-valuetext']});
 say();});}
wire();[100,500,1500,4000,10000].forEach(function(ms){setTimeout(wire,ms);});
})(this)"""


def _a11y_html() -> str:
    script = html.escape(" ".join(_A11Y_SCRIPT.split()), quote=True)
    return f"<img src='' alt='' style='display:none' onerror=\"{script}\">"


def _simulator_state() -> str:
    """``"loaded"`` (compiled in this process), ``"cached"`` (on disk) or ``"cold"`` (to compile)."""
    from shaketable_lab.simulation import _kernel

    dispatcher = _kernel.closed_loop_serial
    if dispatcher.signatures:
        return "loaded"
    try:
        index = dispatcher._cache._cache_file._index_path  # numba's on-disk cache index
        fresh = os.path.getmtime(index) >= os.path.getmtime(_kernel.__file__)
    except (AttributeError, OSError):
        return "cached"
    return "cached" if fresh else "cold"


class _NumberControl:
    """A slider and a text box for one number; out-of-range or off-step typing is explained, not hidden."""

    def __init__(self, w, row: Control, *, value, lo, hi):
        self.lo, self.hi, self.step, self.unit = lo, hi, row.step, row.unit
        self.integer, self.decimals = row.integer, row.decimals
        cls = w.IntSlider if row.integer else w.FloatSlider
        extra = {} if row.integer else {"readout_format": f".{row.decimals}f"}
        self.slider = cls(value=value, min=lo, max=hi, step=row.step, description=row.description,
                          readout=False, continuous_update=row.continuous,
                          style={"description_width": "150px"},
                          layout=w.Layout(flex="1 1 auto", min_width="240px", max_width="420px"), **extra)
        self.text = w.FloatText(value=value, step=row.step, description="",
                                layout=w.Layout(width="86px", min_width="86px"))
        self.text.add_class("stl-value-box")
        self.note = w.HTML(value="", layout=w.Layout(display="none"))
        self.box = w.VBox([w.HBox([self.slider, self.text], layout=w.Layout(align_items="center")),
                           self.note], layout=w.Layout(width="100%"))
        self.slider.observe(self._from_slider, names="value")
        self.text.observe(self._from_text, names="value")

    def _show(self, message: str):
        self.note.value = (f"<span style='color:#8a4b00;font-size:0.9em'>{html.escape(message)}</span>"
                           if message else "")
        self.note.layout.display = "flex" if message else "none"

    def _fmt(self, v) -> str:
        if self.integer:
            return f"{int(v)}"
        return f"{v:.{self.decimals}f}".rstrip("0").rstrip(".") if "." in f"{v:.{self.decimals}f}" else f"{v}"

    def _from_slider(self, change):
        value = change["new"]
        if not self.integer:  # the browser's step arithmetic leaves 10.000000000000002
            snapped = round(value, 9)
            if snapped != value:
                self.slider.value = snapped  # observed again with the clean value
                return
        if self.text.value != value:
            self.text.value = value

    def _from_text(self, change):
        typed = change["new"]
        if typed is None or not math.isfinite(typed):
            self._show(f"not a number: using {self._fmt(self.slider.value)} {self.unit}")
            self.text.value = self.slider.value
            return
        if typed == self.slider.value:
            return
        used = min(max(typed, self.lo), self.hi)
        steps = math.floor((used - self.lo) / self.step + 0.5)  # halves round up, as people do
        used = self.lo + steps * self.step
        used = int(round(used)) if self.integer else round(used, 10)
        used = min(max(used, self.lo), self.hi)
        if typed < self.lo or typed > self.hi:
            self._show(f"{self._fmt(typed) if not self.integer else f'{typed:g}'} {self.unit} is outside "
                       f"{self._fmt(self.lo)}–{self._fmt(self.hi)} {self.unit}: using {self._fmt(used)} {self.unit}")
        elif abs(used - typed) > 1e-9 * max(1.0, abs(typed)):
            what = "a whole number" if self.integer else f"a multiple of {self._fmt(self.step)} {self.unit}"
            self._show(f"{typed:g} {self.unit} is not {what}: using {self._fmt(used)} {self.unit}")
        else:
            self._show("")
        if self.slider.value != used:
            self.slider.value = used
        if self.text.value != used:
            self.text.value = used

    def set_range(self, lo, hi):
        """Move the slider's ends (the value is set afterwards by the caller)."""
        self.lo, self.hi = lo, hi
        if lo > self.slider.max:
            self.slider.max = hi
            self.slider.min = lo
        else:
            self.slider.min = lo
            self.slider.max = hi

    @property
    def value(self):
        return self.slider.value

    @value.setter
    def value(self, v):
        self._show("")
        self.slider.value = v


def _metrics_html(view: LabView) -> str:
    m0, m1 = view.uncompensated.metrics(), view.compensated.metrics()
    from shaketable_lab.tuning import hosidf_cost

    with np.errstate(all="ignore"):
        j0 = float(hosidf_cost(view.analysis_uncompensated))
    rows = [
        ("RMS error r − x", f"{1e3 * m0.rms_error_m:.4f} mm ({m0.rms_error_percent:.3f} %)",
         f"{1e3 * m1.rms_error_m:.4f} mm ({m1.rms_error_percent:.3f} %)"),
        ("peak error", f"{1e3 * m0.max_error_m:.4f} mm ({m0.max_error_percent:.3f} %)",
         f"{1e3 * m1.max_error_m:.4f} mm ({m1.max_error_percent:.3f} %)"),
        ("RMS current", f"{m0.rms_current_a:.2f} A", f"{m1.rms_current_a:.2f} A"),
        ("cost J (Eq. 7)", format_cost(j0), format_cost(view.cost)),
        ("significant k ≥ 2",
         ", ".join(str(int(k)) for k in np.nonzero(view.analysis_uncompensated.significant[2:])[0] + 2) or "none",
         ", ".join(map(str, view.significant)) or "none"),
    ]
    body = "".join(f"<tr><th scope='row' style='text-align:left;font-weight:normal'>{a}</th>"
                   f"<td>{b}</td><td>{c}</td></tr>" for a, b, c in rows)
    return (f"<table class='stl-metrics'><caption style='text-align:left'>tracking and harmonics</caption>"
            f"<tr><th></th><th scope='col'>FF = 0</th><th scope='col'>FF = {view.ff_gain:.2f} A</th></tr>"
            f"{body}</table>")


def _notes_html(notes) -> str:
    parts = []
    for n in notes:
        level = getattr(n, "level", "warning")
        color = "#0b5394" if level == "info" else "#8a4b00"
        parts.append(f"<p style='color:{color};margin:2px 0'><span aria-hidden='true'>{_ICONS[level]}</span> "
                     f"<span class='stl-note-{level}'>{html.escape(str(n))}</span></p>")
    return "".join(parts)


class LabExplorer:
    """The interactive lab (chapter 11), and the FF-gain study (chapter 7) with ``controls="ff"``.

    Parameters
    ----------
    settings : LabSettings or None
    controls : {"all", "ff"}
        Every control, or the FF gain (and the tune button) only.
    debounce_s : float
        Wait this long after the last event before computing, so that a drag or
        a burst of key presses computes once (0: compute at once, as the tests do).
    static_grid : str or sequence of str
        Name(s) of the precomputed grid(s) shown as the fallback in the HTML book.

    Notes
    -----
    The controls come from the table ``CONTROLS`` (one row per control: the
    setting it sets, its label, unit and scale, its range): the explorer builds
    them, reads the settings from them and writes settings into them from that
    table alone, so a row added to it is a new control.
    """

    CONTROLS = CONTROLS
    """The table the controls are built from (a tuple of ``Control`` rows; a subclass may extend it).

    :meta hide-value:
    """

    CURVE_DELAY_S = 0.35
    """Pause between a new setting's first picture and the runs of its J(FF) curve, s."""

    def __init__(self, settings: LabSettings | None = None, *, controls: str = "all",
                 debounce_s: float = 0.01, static_grid: str = "lab-friction"):
        import ipywidgets as w

        from shaketable_lab import _validate
        from shaketable_lab.widgets.figure import LabFigure
        from shaketable_lab.widgets.static import STATIC_GRIDS

        if controls not in ("all", "ff"):
            raise ValueError(f"controls must be 'all' or 'ff', got {controls!r}")
        grids = (static_grid,) if isinstance(static_grid, str) else tuple(static_grid)
        for g in grids:
            if g not in STATIC_GRIDS:
                raise ValueError(f"static_grid must name grids of {', '.join(STATIC_GRIDS)}, got {g!r}")
        self.model = LabModel(settings)
        self.static_grid = grids
        self.debounce_s = _validate.nonnegative("debounce_s", debounce_s)
        s = self.model.settings
        self.tune_button = w.Button(description="Tune FF (Fig. 2)", button_style="primary", icon="search",
                                    tooltip="run the search of Fig. 2 and move the FF slider to FF*")
        self.progress = w.IntProgress(value=0, min=0, max=1, description="tuning",
                                      layout=w.Layout(visibility="hidden", width="300px"))
        self.busy = w.HTML(value="")
        self.tune_status = w.HTML(value="")
        self.figure = LabFigure(s.harmonics)
        native = self.figure.fig.get_size_inches() * self.figure.dpi
        self.image = w.Image(format="png", layout=w.Layout(width="100%", max_width=f"{int(native[0])}px",
                                                           height="auto"))
        self.metrics = w.HTML()
        self.notes = w.HTML()
        self.notes.add_class("stl-notes")
        self.last_timing: dict = {}
        self.last_view: LabView | None = None
        self.tune_result = None
        self._pending_model = False
        self._handle = None
        self._curve_handle = None
        self._generation = 0
        self._quiet = False
        rows = self._build_controls(w, controls)
        self.tune_button.on_click(self._on_tune)
        a11y = w.HTML(value=_a11y_html(), layout=w.Layout(display="none"))
        self.widget = w.VBox([
            w.HBox([w.VBox(rows, layout=w.Layout(flex="1 1 420px", min_width="0", max_width="560px")),
                    w.VBox([self.tune_button, self.progress, self.busy, self.tune_status, self.metrics],
                           layout=w.Layout(flex="1 1 320px", min_width="0"))],
                   layout=w.Layout(flex_flow="row wrap", width="100%")),
            self.notes, self.image, a11y,
        ], layout=w.Layout(width="100%"))
        self.widget.add_class("stl-live")
        self._first_update()

    def _build_controls(self, w, controls: str) -> list:
        """Build every row of the table into a widget at ``self.<name>``; the boxes to show."""
        table = tuple(self.CONTROLS)
        for attr in ("name", "field"):
            seen = [getattr(c, attr) for c in table]
            twice = sorted({v for v in seen if seen.count(v) > 1})
            if twice:
                raise ValueError(f"CONTROLS must give each control its own {attr}, got {', '.join(twice)} twice")
        ff_rows = [c for c in table if c.field == FF_FIELD]
        if len(ff_rows) != 1 or ff_rows[0].kind != "number":
            raise ValueError(f"CONTROLS must hold one {FF_FIELD!r} row of kind 'number', got "
                             f"{[c.kind for c in ff_rows]}")
        self._table, self._ff_row = table, ff_rows[0]
        values = self._values(self.model.settings, 0.0)
        common = dict(style={"description_width": "150px"},
                      layout=w.Layout(flex="1 1 auto", min_width="240px", max_width="420px"))
        shown_rows = []
        for c in table:
            if hasattr(self, c.name) or hasattr(self, f"_{c.name}"):
                raise ValueError(f"CONTROLS: the name {c.name!r} is taken by the explorer")
            value = c.shown(values[c.field])
            if c.kind == "number":
                lo, hi = c.bounds(value, values)  # a setting beyond the usual range widens it
                number = _NumberControl(w, c, value=value, lo=lo, hi=hi)
                setattr(self, f"_{c.name}", number)
                widget, box = number.slider, number.box
            elif c.kind == "selection":
                widget = box = w.SelectionSlider(options=c.options, value=value, description=c.description,
                                                 continuous_update=False, **common)
            else:
                widget = box = w.Dropdown(options=c.options, value=value, description=c.description, **common)
            setattr(self, c.name, widget)
            widget.observe(self._on_ff if c is self._ff_row else self._on_model, names="value")
            if controls == "all" or c is self._ff_row:
                shown_rows.append(box)
        return shown_rows

    @staticmethod
    def _values(settings: LabSettings, ff_gain: float) -> dict:
        return {**{name: getattr(settings, name) for name in _SETTING_FIELDS}, FF_FIELD: ff_gain}

    def _read_controls(self) -> dict:
        """The settings the controls show, by field, in SI units (the FF gain under ``"ff_gain"``)."""
        return {c.field: c.setting(getattr(self, c.name).value) for c in self._table}

    def _write_controls(self, settings: LabSettings, ff_gain: float | None = None):
        """Set every control to ``settings`` (and the FF gain) and compute once.

        Parameters
        ----------
        settings : LabSettings
            The new settings; those without a control (``harmonics``, ``seed``, …) are
            taken too.  A value beyond a slider's usual range widens the range.
        ff_gain : float or None
            The FF gain, A (None: leave the FF slider where it is).

        Raises
        ------
        ValueError
            A setting is invalid (named); the controls are left as they were.
        """
        if not isinstance(settings, LabSettings):
            raise TypeError(f"settings must be a LabSettings, got {type(settings).__name__}")
        self.model.set(**{name: getattr(settings, name) for name in _SETTING_FIELDS})
        values = self._values(self.model.settings, self._ff_row.setting(self._ff_slider.value)
                              if ff_gain is None else ff_gain)
        self._quiet = True
        try:
            for c in self._table:
                value = c.shown(values[c.field])
                if c.kind == "number":
                    number = getattr(self, f"_{c.name}")
                    number.set_range(*c.bounds(value, values))
                    number.value = value
                else:
                    getattr(self, c.name).value = value
        finally:
            self._quiet = False
        self._on_model(None)

    @property
    def _ff_slider(self):
        return getattr(self, self._ff_row.name)  # lab.ff with the lab's table

    def _ff_gain(self) -> float:
        return float(self._ff_row.setting(self._ff_slider.value))

    def _first_update(self):
        state = _simulator_state()
        handle = None
        if state != "loaded":
            message = ("compiling the simulator (first run only, about half a minute)…" if state == "cold"
                       else "loading the simulator…")
            self.busy.value = f"<i>{message}</i>"
            try:
                from IPython import get_ipython
                from IPython.display import HTML, display

                if get_ipython() is not None and getattr(get_ipython(), "kernel", None) is not None:
                    handle = display(HTML(f"<p class='stl-loading'><i>{message}</i></p>"), display_id=True)
            except ImportError:  # pragma: no cover - IPython comes with ipywidgets
                handle = None
        t0 = time.perf_counter()
        self.update(schedule_curve=False)
        if handle is not None:
            handle.update(HTML(f"<p class='stl-loading' style='color:#555'><small>simulator ready "
                               f"({time.perf_counter() - t0:.1f} s)</small></p>"))

    # -- events ---------------------------------------------------------------------------
    def _on_ff(self, change):
        if not self._quiet:
            self._schedule()

    def _on_model(self, change):
        if self._quiet:
            return  # _write_controls sets every control, then computes once
        self._pending_model = True
        self._generation += 1
        if self.tune_result is not None and "previous setting" not in self.tune_status.value:
            self.tune_status.value = self.tune_status.value.replace(
                "FF* =", "FF* (for the previous setting) =", 1)
        self._schedule()

    @staticmethod
    def _loop():
        try:
            return asyncio.get_running_loop()  # a kernel runs one; plain Python does not
        except RuntimeError:
            return None

    def _schedule(self):
        loop = self._loop() if self.debounce_s > 0 else None
        if loop is None:
            self.update()
            return
        if self._handle is not None:
            self._handle.cancel()
        self._handle = loop.call_later(self.debounce_s, self.update)

    def _on_tune(self, _button=None):
        self.progress.layout.visibility = "visible"
        self.busy.value = "<i>tuning: searching FF on a grid, then refining…</i>"
        self.tune_status.value = ""

        def progress(done, total):
            self.progress.max = total
            self.progress.value = min(done, total)

        caught = []
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                result = self.model.tune(progress)
        except ValueError as exc:
            self.busy.value = ""
            self.tune_status.value = f"<p style='color:#b00'>tuning failed: {html.escape(str(exc))}</p>"
            return
        finally:
            self.progress.layout.visibility = "hidden"
        self.tune_result = result
        self._quiet = True
        try:
            number = getattr(self, f"_{self._ff_row.name}")
            number.value = min(max(self._ff_row.shown(float(result.ff_opt)), number.lo), number.hi)
        finally:
            self._quiet = False
        self.update()
        band = f", J = 0 band {result.band[0]:.2f}–{result.band[1]:.2f} A" if result.band else ""
        extra = "".join(f"<br><span style='color:#8a4b00'>⚠️ {html.escape(str(c.message))}</span>"
                        for c in caught)
        self.tune_status.value = (f"<span role='status'>FF* = {result.ff_opt:.3f} A "
                                  f"({result.n_runs} runs{band})</span>{extra}")

    # -- computing and drawing ------------------------------------------------------------
    def _sync_model(self):
        shown = self._read_controls()
        shown.pop(FF_FIELD)
        self.model.set(**shown)

    def update(self, schedule_curve: bool = True):
        """Recompute and redraw now (the debounced handlers end here).

        Parameters
        ----------
        schedule_curve : bool
            When the J(FF) curve of a new setting is not yet computed and an event loop
            runs, show the runs first and compute the curve in a second step (the
            tests, without a loop, always get both at once).
        """
        self._handle = None
        t0 = time.perf_counter()
        try:
            self._sync_model()
            deferred = (schedule_curve and not self.model.has_curve() and self.debounce_s > 0
                        and self._loop() is not None)
            view = self.model.evaluate(self._ff_gain(), with_curve=not deferred)
        except ValueError as exc:  # the lab says what is wrong instead of raising
            self.notes.value = f"<p style='color:#b00'>{html.escape(str(exc))}</p>"
            self.busy.value = ""
            return
        if deferred:
            self.busy.value = "<i>computing J(FF) for the new setting…</i>"
        t1 = time.perf_counter()
        self._draw(view)
        t2 = time.perf_counter()
        if not deferred:
            self.busy.value = ""
        self._pending_model = False
        self.last_timing = {"compute_s": t1 - t0, "redraw_s": t2 - t1, "total_s": t2 - t0,
                            "draw": self.figure.last_draw, "curve_deferred": deferred}
        if deferred:
            generation = self._generation
            if self._curve_handle is not None:
                self._curve_handle.cancel()
            # a pause before the curve's runs, so that the new picture is sent, decoded and painted
            # first: the batch runs on every core, and on a small machine the browser would wait
            self._curve_handle = self._loop().call_later(self.CURVE_DELAY_S, self._finish_curve, generation)

    def _finish_curve(self, generation):
        self._curve_handle = None
        if generation != self._generation or self._handle is not None:
            return  # the setting moved on; the next update computes what it needs
        t0 = time.perf_counter()
        try:
            view = self.model.evaluate(self._ff_gain())
        except ValueError as exc:
            self.notes.value = f"<p style='color:#b00'>{html.escape(str(exc))}</p>"
            return
        t1 = time.perf_counter()
        self._draw(view)
        self.busy.value = ""
        self.last_timing.update({"curve_compute_s": t1 - t0, "curve_redraw_s": time.perf_counter() - t1})

    def _draw(self, view: LabView):
        self.figure.update(view.uncompensated, view.compensated, view.analysis_uncompensated,
                           view.analysis_compensated, view.ff_grid, view.cost_curve, view.ff_gain)
        self.image.value = self.figure.png()
        self.metrics.value = _metrics_html(view)
        self.notes.value = _notes_html(view.messages)
        self.last_view = view

    # -- display ---------------------------------------------------------------------------
    def _repr_mimebundle_(self, **kwargs):
        from shaketable_lab.widgets.static import static_fallback_html

        bundle = self.widget._repr_mimebundle_(**kwargs)
        data, meta = bundle if isinstance(bundle, tuple) else (bundle, {})
        data = dict(data)
        data["text/html"] = "".join(static_fallback_html(g) for g in self.static_grid)
        if self.image.value:  # the printed book (LaTeX has no HTML): the picture at the start values
            import base64

            data["image/png"] = base64.b64encode(bytes(self.image.value)).decode("ascii")
        return (data, meta) if meta else data


def show_lab(**settings) -> LabExplorer:
    """The chapter-11 lab: every control (one-line call for the chapter).

    Parameters
    ----------
    **settings
        Fields of :class:`LabSettings`.
    """
    return LabExplorer(LabSettings(**settings), controls="all", static_grid=("lab-friction", "lab-noise"))


def show_ff_study(**settings) -> LabExplorer:
    """The FF-gain study of chapter 7: the FF slider and the tune button.

    Parameters
    ----------
    **settings
        Fields of :class:`LabSettings`.
    """
    return LabExplorer(LabSettings(**settings), controls="ff", static_grid="ff-study")
