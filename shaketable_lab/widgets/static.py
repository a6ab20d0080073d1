"""The lab without a kernel: range inputs over a grid of precomputed frames.

Without a kernel a widget is dead, so every explorer also carries an HTML fallback in its
display bundle: range inputs over a grid of precomputed frames (PNG files written by
:func:`render_static_frames` when the book is built, swapped by a short inline script that also
updates each slider's ``aria-valuetext``, the image's alt text and a live caption).  JupyterLab
shows the live widget (it ranks the widget view first); the HTML book is configured to skip
widget views and shows the fallback.  An image grid was chosen over ``to_jshtml`` (one
parameter only, silently drops frames past its ``embed_limit``) and over jslinked widget stacks
(they need the widget manager's JavaScript served from the book).
"""

from __future__ import annotations

import functools
import html
import json
import os

import numpy as np

from shaketable_lab.widgets.controls import CONTROLS
from shaketable_lab.widgets.model import LabModel, LabSettings

__all__ = ["STATIC_GRIDS", "FRAME_BUDGET", "STATIC_DPI", "frame_alt_texts", "render_static_frames",
           "static_fallback_html"]

_FF_VALUES = tuple(float(v) for v in np.round(np.arange(0.0, 4.01, 0.5), 2))
STATIC_GRIDS = {
    "lab-friction": {
        "title": "FF gain and Coulomb friction (noise ±0.01 mm)",
        "axes": [("ff_gain", "FF gain", "A", _FF_VALUES),
                 ("coulomb_a", "friction F_c", "A", (0.0, 1.0, 2.0, 3.0, 4.0))],
        "fixed": {"noise_m": 1e-5},
    },
    "lab-noise": {
        "title": "FF gain and sensor noise (F_c = 2 A)",
        "axes": [("ff_gain", "FF gain", "A", _FF_VALUES),
                 ("noise_m", "noise ±", "m", (0.0, 1e-5, 5e-5, 1e-4))],
        "fixed": {"coulomb_a": 2.0},
    },
    "ff-study": {
        "title": "FF gain (F_c = 2 A, noise ±0.01 mm)",
        "axes": [("ff_gain", "FF gain", "A", tuple(float(v) for v in np.round(np.arange(0, 4.01, 0.25), 2)))],
        "fixed": {"coulomb_a": 2.0, "noise_m": 1e-5},
    },
}
"""The precomputed grids: two parameters (FF and friction, FF and noise) and one (FF)."""

FRAME_BUDGET = {"frames": 100, "bytes": 4_000_000}
"""At most 100 frames and 4 MB of PNG for all grids together (checked by the tests)."""

STATIC_DPI = 80
"""Resolution of the static frames (the live lab renders at 100 dpi; the frames' budget is in bytes)."""


def _frame_name(index: tuple) -> str:
    return "_".join(str(i) for i in index) + ".png"


def _grid_indices(axes):
    shape = [len(a[3]) for a in axes]
    return [tuple(int(i) for i in idx) for idx in np.ndindex(*shape)]


def _compress_png(data: bytes) -> bytes:
    """Shrink a PNG with an adaptive 128-colour palette (the figures use few colours)."""
    import io

    from PIL import Image

    img = Image.open(io.BytesIO(data)).convert("RGB")
    out = io.BytesIO()
    img.quantize(colors=128, method=Image.Quantize.MEDIANCUT).save(out, format="PNG", optimize=True)
    return out.getvalue()


def _format_value(value: float, field: str) -> str:
    """A grid value (SI) as the live lab's control for ``field`` shows it, with its unit."""
    row = next(c for c in CONTROLS if c.field == field)
    return f"{row.shown(value):g} {row.unit}"


def _frames(name: str, figure=None):
    """Yield ``(index, values, view, figure)`` for every frame of a grid, the figure updated."""
    from shaketable_lab.widgets.figure import LabFigure

    spec = STATIC_GRIDS[name]
    axes = spec["axes"]
    fig = figure or LabFigure(LabSettings().harmonics, dpi=STATIC_DPI)
    model = LabModel(LabSettings(**spec["fixed"]))
    for idx in _grid_indices(axes):
        values = {a[0]: a[3][i] for a, i in zip(axes, idx)}
        ff = values.pop("ff_gain")
        if values and any(getattr(model.settings, k) != v for k, v in values.items()):
            model.set(**values)
            fig.reset_limits()
        view = model.evaluate(ff)
        note = " · ".join(str(m) for m in view.messages[:1])
        fig.update(view.uncompensated, view.compensated, view.analysis_uncompensated,
                   view.analysis_compensated, view.ff_grid, view.cost_curve, ff, note=note)
        info = bool(view.messages) and view.messages[0].level == "info"
        fig.note.set_color("#0b5394" if info else "#b03a00")  # information blue, warnings orange-red
        yield idx, values, view, fig


def _frame_alt(name: str, idx, fig) -> str:
    axes = STATIC_GRIDS[name]["axes"]
    shown = ", ".join(f"{a[1]} {_format_value(a[3][i], a[0])}" for a, i in zip(axes, idx))
    described = getattr(fig, "alt_text", "") or ""
    if described:
        return f"Precomputed lab frame for {shown}. {described}"
    return (f"Precomputed lab frame for {shown}: harmonics at FF = 0 and at this FF, the cost J(FF) "
            "with this FF marked, the zoom at a peak and the tracking error over the last period.")


@functools.lru_cache(maxsize=None)
def frame_alt_texts(grid: str) -> tuple:
    """One alt text per frame of ``grid`` (in the order of its frames), saying what the frame shows.

    Computed from the same runs as the frames (no drawing), so the page and the
    PNG files agree; cached per process.

    Parameters
    ----------
    grid : str
        A key of :data:`STATIC_GRIDS`.

    Returns
    -------
    tuple of str
    """
    if grid not in STATIC_GRIDS:
        raise ValueError(f"grid must be one of {', '.join(STATIC_GRIDS)}, got {grid!r}")
    return tuple(_frame_alt(grid, idx, fig) for idx, _, _, fig in _frames(grid))


def render_static_frames(out_dir, grids=None, progress=None) -> dict:
    """Render every frame of the static fallback into ``out_dir/<grid>/``.

    Returns ``{grid: {"frames": n, "bytes": total}}`` and writes a
    ``manifest.json`` per grid (frame names and their alt texts).
    Deterministic: fixed seeds, fixed grids.

    Parameters
    ----------
    out_dir : str
    grids : sequence of str or None
        Keys of :data:`STATIC_GRIDS` (default: all).
    progress : callable or None
        Called as ``progress(grid, frames_done)``.
    """
    grids = list(STATIC_GRIDS) if grids is None else list(grids)
    summary = {}
    for name in grids:
        if name not in STATIC_GRIDS:
            raise ValueError(f"grids must name grids of {', '.join(STATIC_GRIDS)}, got {name!r}")
        folder = os.path.join(out_dir, name)
        os.makedirs(folder, exist_ok=True)
        total, count, alts = 0, 0, []
        for idx, _, _, fig in _frames(name):
            data = _compress_png(fig.png(full=True))
            with open(os.path.join(folder, _frame_name(idx)), "wb") as fh:
                fh.write(data)
            alts.append(_frame_alt(name, idx, fig))
            total += len(data)
            count += 1
            if progress:
                progress(name, count)
        axes = STATIC_GRIDS[name]["axes"]
        manifest = {"grid": name, "axes": [[a[0], a[1], a[2], list(a[3])] for a in axes],
                    "frames": [_frame_name(i) for i in _grid_indices(axes)], "alt": alts}
        with open(os.path.join(folder, "manifest.json"), "w", encoding="utf-8") as fh:
            json.dump(manifest, fh, indent=1, ensure_ascii=False)
        summary[name] = {"frames": count, "bytes": total}
    return summary


_PLAYER_JS = """(function(){var r=document.getElementById('%(id)s');if(!r||r.dataset.ready)return;
r.dataset.ready='1';var s=r.querySelectorAll('input[type=range]'),im=r.querySelector('img'),
L=JSON.parse(r.dataset.labels),N=JSON.parse(r.dataset.names),A=JSON.parse(r.dataset.alts),
c=r.querySelector('.stl-caption'),v=r.querySelectorAll('.stl-value');function u(){var i=[],f=0,p=[];
s.forEach(function(x,k){var t=L[k][x.value];i.push(x.value);f=f*L[k].length+Number(x.value);
v[k].textContent=t;x.setAttribute('aria-valuetext',t);p.push(N[k]+' '+t);});
im.src=r.dataset.prefix+i.join('_')+'.png';im.alt=A[f]||'';c.textContent='Showing '+p.join(', ')+'.';}
s.forEach(function(x){x.addEventListener('input',u);});u();})();"""


def static_fallback_html(grid: str = "lab-friction", prefix: str = "../_lab/") -> str:
    """The page fragment of a precomputed grid: one range input per axis, an image and a live caption.

    Each range input has a name of its own (axis and grid), announces the shown
    value with its unit (``aria-valuetext``), and the image's alt text says what
    the current frame shows.

    Parameters
    ----------
    grid : str
        A key of :data:`STATIC_GRIDS`.
    prefix : str
        URL of the frames' folder relative to the page (the book copies
        ``book/_offline/_lab`` to ``_build/html/_lab``; chapters sit one level down).

    Returns
    -------
    str
    """
    if grid not in STATIC_GRIDS:
        raise ValueError(f"grid must be one of {', '.join(STATIC_GRIDS)}, got {grid!r}")
    spec = STATIC_GRIDS[grid]
    uid = f"stl-{grid}"
    axes = spec["axes"]
    labels = [[_format_value(v, a[0]) for v in a[3]] for a in axes]
    names = [a[1] for a in axes]
    alts = frame_alt_texts(grid)
    # FF starts at 0 (uncompensated); the other axes at the paper's 2 A where they have it
    start = [a[3].index(2.0) if a[0] != "ff_gain" and 2.0 in a[3] else 0 for a in axes]
    flat = 0
    for a, v0 in zip(axes, start):
        flat = flat * len(a[3]) + v0
    context = spec["title"]
    inputs = "".join(
        f"<label style='display:block;margin:4px 0'>{html.escape(a[1])} "
        f"<input type='range' min='0' max='{len(a[3]) - 1}' step='1' value='{v0}' "
        f"aria-label='{html.escape(a[1])}, {html.escape(context)}' "
        f"aria-valuetext='{html.escape(labels[k][v0])}' style='width:260px;max-width:60%;vertical-align:middle'> "
        f"<span class='stl-value' aria-hidden='true'>{html.escape(labels[k][v0])}</span></label>"
        for k, (a, v0) in enumerate(zip(axes, start)))
    first = prefix + grid + "/" + "_".join(map(str, start)) + ".png"
    caption = "Showing " + ", ".join(f"{n} {labels[k][v0]}" for k, (n, v0) in enumerate(zip(names, start))) + "."
    return (
        f"<div class='stl-fallback' id='{uid}' data-prefix='{prefix}{grid}/' "
        f"data-labels='{html.escape(json.dumps(labels, ensure_ascii=False))}' "
        f"data-names='{html.escape(json.dumps(names, ensure_ascii=False))}' "
        f"data-alts='{html.escape(json.dumps(list(alts), ensure_ascii=False))}' "
        f"role='group' aria-label='{html.escape(context)}' "
        f"style='border:1px solid #ccd;padding:8px;background:#fff;color:#222'>"
        f"<p style='margin:0 0 6px 0'><b>{html.escape(spec['title'])}</b> — a precomputed view "
        "that works without a kernel; open the notebook in JupyterLab for the live lab.</p>"
        f"{inputs}<p class='stl-caption' aria-live='polite' style='margin:4px 0'>{html.escape(caption)}</p>"
        f"<img src='{first}' alt='{html.escape(alts[flat])}' style='max-width:100%;background:#fff'>"
        f"<script>{_PLAYER_JS % {'id': uid}}</script></div>")
