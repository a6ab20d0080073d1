"""One figure style for the library, the book and the command line, and how figures display.

Opaque white backgrounds (readable in a dark-mode browser or notebook),
labelled axes with units, one colour per role.  Every figure function of
:mod:`shaketable_lab.figures` and :mod:`shaketable_lab.figures.diagrams` draws inside
:func:`figure_style` and attaches a one-sentence description of what the
figure shows, with its key numbers (:func:`set_alt_text`).

In IPython a figure displays as an ``<img>`` whose ``alt`` is that sentence
(``text/html``, the output Jupyter Book and JupyterLab render), together
with the PNG itself, whose output metadata carries the same ``alt`` (the
place nbconvert reads it from), and the sentence as ``text/plain``.
"""

from __future__ import annotations

import base64
import contextlib
import html

__all__ = ["RC", "COLORS", "figure_style", "new_figure", "figure_png", "set_alt_text", "alt_text",
           "figure_html", "figure_mimebundle", "FIGURE_CLASS"]

FIGURE_CLASS = "shaketable-figure"
"""HTML class of every displayed figure's ``<img>`` (for the book's CSS: dark mode, zoom)."""

_ALT_ATTRIBUTE = "_shaketable_alt_text"

RC = {
    "figure.facecolor": "white",
    "axes.facecolor": "white",
    "savefig.facecolor": "white",
    "savefig.transparent": False,
    "savefig.dpi": 110,
    "figure.dpi": 100,
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 9,
    "legend.framealpha": 0.95,
    "lines.linewidth": 1.5,
}
"""matplotlib rcParams of the house style."""

COLORS = {
    "reference": "#222222",
    "uncompensated": "#d62728",
    "compensated": "#1f77b4",
    "acceleration": "#2ca02c",
    "noise": "#7f7f7f",
    "highlight": "#ff7f0e",
    "block": "#e8eef7",
    "nonlinear": "#fde2cf",
}
"""One colour per role — reference, uncompensated (FF = 0), compensated (FF*) and others."""


@contextlib.contextmanager
def figure_style():
    """Context manager that applies :data:`RC`."""
    import matplotlib

    with matplotlib.rc_context(RC):
        yield


def new_figure(nrows: int = 1, ncols: int = 1, **kwargs):
    """A new figure and its axes in the house style (constrained layout, white background).

    The figure is a plain :class:`matplotlib.figure.Figure`, not registered
    with pyplot: nothing is shown twice in a notebook and nothing needs
    closing.  In IPython it displays with its alt text (see :func:`figure_mimebundle`).

    Parameters
    ----------
    nrows, ncols : int
        Grid of axes.
    **kwargs
        ``figsize`` and ``layout`` (default ``"constrained"``) for the figure;
        the rest go to :meth:`matplotlib.figure.Figure.subplots`.
    """
    from matplotlib.figure import Figure

    figsize = kwargs.pop("figsize", None)
    layout = kwargs.pop("layout", "constrained")
    with figure_style():
        fig = Figure(figsize=figsize, layout=layout)
        ax = fig.subplots(nrows, ncols, **kwargs)
    fig.patch.set_facecolor("white")
    fig.patch.set_alpha(1.0)
    _enable_notebook_display()
    return fig, ax


def figure_png(fig) -> bytes:
    """The figure as PNG bytes, on an opaque white background.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to render.
    """
    import io

    buf = io.BytesIO()
    with figure_style():
        fig.savefig(buf, format="png")
    return buf.getvalue()


def set_alt_text(fig, text: str):
    """Attach the one-sentence description shown as the figure's alt text; returns ``fig``.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    text : str
        One sentence saying what the figure shows, with its key numbers
        (computed from the data drawn); a final full stop is added if missing.

    Returns
    -------
    matplotlib.figure.Figure
        The same figure.
    """
    from matplotlib.figure import Figure

    if not isinstance(fig, Figure):
        raise TypeError(f"fig must be a matplotlib Figure, got {type(fig).__name__}")
    if not isinstance(text, str) or not text.strip():
        raise ValueError("text must be a non-empty sentence describing the figure")
    text = " ".join(text.split())
    if not text.endswith("."):
        text += "."
    setattr(fig, _ALT_ATTRIBUTE, text[0].upper() + text[1:])
    return fig


def alt_text(fig) -> str:
    """The figure's description: the attached sentence, or one built from its titles and axis labels.

    Parameters
    ----------
    fig : matplotlib.figure.Figure

    Returns
    -------
    str
    """
    text = getattr(fig, _ALT_ATTRIBUTE, None)
    if text:
        return text
    panels = []
    for ax in fig.axes:
        if not ax.get_visible() or not (ax.has_data() or ax.get_title()):
            continue
        part = ax.get_title() or "a panel"
        labels = [lbl for lbl in (ax.get_xlabel(), ax.get_ylabel()) if lbl]
        if labels:
            part += " (" + " against ".join(reversed(labels)) + ")"
        panels.append(part)
    sup = fig._suptitle.get_text() if getattr(fig, "_suptitle", None) is not None else ""
    head = f"Figure {sup}" if sup else "Figure"
    if not panels:
        return head + "."
    return f"{head} with {len(panels)} panel{'s' if len(panels) > 1 else ''}: " + "; ".join(panels) + "."


def _compact_png(png: bytes) -> bytes:
    """The PNG with at most 256 colours (median cut, no dithering): about a third of the bytes.

    Lossless when the image has 256 colours or fewer; otherwise the few
    anti-aliasing shades are merged (pale fills and thin lines survive).
    """
    import io

    from PIL import Image

    img = Image.open(io.BytesIO(png)).convert("RGB")
    if img.getcolors(256) is not None:
        small = img.convert("P", palette=Image.Palette.ADAPTIVE, colors=256)
    else:
        small = img.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    buf = io.BytesIO()
    small.save(buf, format="PNG", optimize=True)
    return buf.getvalue() if buf.tell() < len(png) else png


def figure_html(fig, png: bytes | None = None) -> str:
    """An ``<img>`` of the figure with its description as ``alt`` (the PNG inline, base64).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    png : bytes or None
        The PNG to embed (default: the figure's, reduced to 256 colours).

    Returns
    -------
    str
    """
    png = _compact_png(figure_png(fig)) if png is None else png
    data = base64.b64encode(png).decode("ascii")
    return (f'<img class="{FIGURE_CLASS}" src="data:image/png;base64,{data}" '
            f'alt="{html.escape(alt_text(fig), quote=True)}">')


def figure_mimebundle(fig, include=None, exclude=None):
    """The display bundle of a figure: ``text/html`` (``<img alt>``), ``image/png`` with ``alt`` metadata, text.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    include, exclude : collection of str or None
        Mime types to keep or drop (IPython's display arguments).

    Returns
    -------
    data : dict
        Mime type to content (the PNG base64-encoded).
    metadata : dict
        ``{"image/png": {"alt": ...}}``.
    """
    png = _compact_png(figure_png(fig))
    text = alt_text(fig)
    data = {"text/html": figure_html(fig, png), "image/png": base64.b64encode(png).decode("ascii"),
            "text/plain": text}
    if include:
        data = {k: v for k, v in data.items() if k in include}
    if exclude:
        data = {k: v for k, v in data.items() if k not in exclude}
    return data, {"image/png": {"alt": text}}


_DISPLAY_READY = False


def _enable_notebook_display():
    """Teach a running IPython to show our figures with their alt text (once per session)."""
    global _DISPLAY_READY
    if _DISPLAY_READY:
        return
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython is a dependency of ipywidgets
        return
    ip = get_ipython()
    if ip is None:
        return
    from matplotlib.figure import Figure

    ip.display_formatter.mimebundle_formatter.for_type(Figure, figure_mimebundle)
    _DISPLAY_READY = True
