"""Figures of the operating map (chapter 10): heat maps over excitation frequency and amplitude.

The heat maps take an :class:`~shaketable_lab.studies.OperatingMap` and
draw one cell per grid point (rows: frequencies, columns: amplitudes),
with the value written in the cell, a logarithmic colour scale and a
labelled colour bar.  :func:`friction_level_figure` draws the effective
Coulomb levels of :func:`~shaketable_lab.studies.effective_friction_levels`
as a family of lines.  Nothing here computes results.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.figures._text import num, q
from shaketable_lab.figures.style import COLORS, new_figure, set_alt_text

__all__ = ["stick_map_figure", "cost_map_figure", "error_map_figure", "friction_level_figure"]

_MARK = (1.0, 0.1)  # the paper's operating point, where FF* = 2 A was tuned


def _amplitude_labels(amplitudes_m):
    return [f"{1e3 * a:g}" for a in amplitudes_m]


def _heatmap(ax, m, values, norm, cmap, fmt, *, zero_text="0", mark=True):
    """Draw (F, A) ``values`` on ``ax`` with index axes; return the QuadMesh."""
    import matplotlib
    from matplotlib.patches import Rectangle

    vals = np.asarray(values, dtype=float)
    F, A = vals.shape
    shown = np.ma.masked_where(~(vals > 0), vals)
    cmap_obj = matplotlib.colormaps[cmap].with_extremes(bad="#e6e6e6")
    mesh = ax.pcolormesh(np.arange(A + 1) - 0.5, np.arange(F + 1) - 0.5, shown, cmap=cmap_obj,
                         norm=norm, shading="flat", edgecolors="white", linewidth=0.5)
    for i in range(F):
        for j in range(A):
            v = vals[i, j]
            if v > 0:
                r, g, b, _ = cmap_obj(norm(v))
                dark = 0.299 * r + 0.587 * g + 0.114 * b < 0.55
                ax.text(j, i, format(v, fmt), ha="center", va="center", fontsize=7.5,
                        color="white" if dark else "black")
            else:
                ax.text(j, i, zero_text, ha="center", va="center", fontsize=7.5, color="#333333")
    ax.set_xticks(np.arange(A))
    ax.set_xticklabels(_amplitude_labels(m.amplitude_m))
    ax.set_yticks(np.arange(F))
    ax.set_yticklabels([f"{f:g}" for f in m.f0_hz])
    ax.set_xlim(-0.5, A - 0.5)
    ax.set_ylim(-0.5, F - 0.5)
    ax.grid(False)
    ax.set_xlabel("reference amplitude A, mm")
    ax.set_ylabel("excitation frequency f0, Hz")
    if mark:
        try:
            i, j = m.index(*_MARK)
        except ValueError:
            pass
        else:
            ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False,
                                   edgecolor=COLORS["highlight"], linewidth=2.2))
    return mesh


def _log_norm(*arrays):
    import matplotlib.colors as mcolors

    vals = np.concatenate([np.ravel(a) for a in arrays])
    pos = vals[vals > 0]
    if pos.size == 0:
        return mcolors.LogNorm(1e-3, 1.0)
    return mcolors.LogNorm(pos.min(), pos.max())


def _amplitude_index(m, amplitude_m):
    """Fractional column index of amplitudes (log interpolation over the grid)."""
    return np.interp(np.log(amplitude_m), np.log(m.amplitude_m), np.arange(m.amplitude_m.size),
                     left=-0.5, right=m.amplitude_m.size - 0.5)


def _grid_phrase(m) -> str:
    f, a = np.asarray(m.f0_hz), np.asarray(m.amplitude_m)
    return (f"{f.size} frequencies from {q(f.min(), 'Hz')} to {q(f.max(), 'Hz')} and {a.size} amplitudes "
            f"from {q(a.min(), 'm')} to {q(a.max(), 'm')}")


def _at_mark(m, values):
    """The value at the framed cell (the paper's point), or None when it is not on the grid."""
    try:
        i, j = m.index(*_MARK)
    except ValueError:
        return None
    return float(np.asarray(values)[i, j])


def _three_panels():
    """Three stacked map axes and room for a colour bar (a fixed layout: faster than constrained)."""
    fig, axes = new_figure(3, 1, figsize=(8.2, 10.5), sharex=True, layout=None)
    fig.subplots_adjust(left=0.1, right=0.84, top=0.965, bottom=0.055, hspace=0.22)
    return fig, axes


def stick_map_figure(m):
    """Measured stick time per reversal of the PD-only loop, with the predicted stick boundary.

    Parameters
    ----------
    m : OperatingMap
        From :func:`shaketable_lab.studies.operating_map`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(8.2, 4.6))
    vals = 1e3 * m.stick_time_off_s
    mesh = _heatmap(ax, m, vals, _log_norm(vals), "magma_r", ".3g", zero_text="slides")
    inside = (m.stick_threshold_amplitude_m >= m.amplitude_m[0]) & (
        m.stick_threshold_amplitude_m <= m.amplitude_m[-1])
    x = np.where(inside, _amplitude_index(m, m.stick_threshold_amplitude_m), np.nan)
    ax.plot(x, np.arange(m.f0_hz.size), color=COLORS["compensated"], lw=2.0, ls="--",
            marker="o", ms=4, label="predicted boundary A* = 2F_c/(K_f ω0²) (where it falls inside the grid)")
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.16), frameon=False)
    ax.set_title("PD only: stick time per reversal (noise-free), ms")
    cb = fig.colorbar(mesh, ax=ax)
    cb.set_label("stick time per reversal, ms")
    pos = vals[vals > 0]
    text = f"Heat map of the PD-only stick time per reversal over {_grid_phrase(m)}: "
    if pos.size:
        text += f"from {num(pos.min())} ms to {num(pos.max())} ms where the stage sticks, "
    text += f"and {int(np.sum(~(vals > 0)))} of {vals.size} cells slide without sticking"
    here = _at_mark(m, vals)
    if here is not None:
        text += f"; {num(here)} ms at the framed paper's point"
    return set_alt_text(fig, text)


def cost_map_figure(m):
    """J (Eq. 7) on the map: FF = 0, the tuned FF, and the tuned FF with the acceleration FF.

    Grey cells with "0" are points where no harmonic is significant (J = 0).
    The framed cell is the point where FF was tuned.

    Parameters
    ----------
    m : OperatingMap

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _three_panels()
    norm = _log_norm(m.cost_off, m.cost_on, m.cost_acceleration)
    titles = ("(a) FF = 0", f"(b) FF = {m.ff_gain:g} A",
              f"(c) FF = {m.ff_gain:g} A + acceleration FF K_f·r̈")
    for ax, vals, title in zip(axes, (m.cost_off, m.cost_on, m.cost_acceleration), titles):
        mesh = _heatmap(ax, m, vals, norm, "viridis", ".1e")
        ax.set_title(title)
    for ax in axes[:-1]:
        ax.set_xlabel("")
    cb = fig.colorbar(mesh, cax=fig.add_axes([0.87, 0.25, 0.025, 0.5]))
    cb.set_label("HOSIDF cost J (Eq. 7), dimensionless")
    parts = []
    for name, vals in (("FF = 0", m.cost_off), (f"FF = {m.ff_gain:g} A", m.cost_on),
                       ("with the acceleration FF", m.cost_acceleration)):
        vals = np.asarray(vals, dtype=float)
        here = _at_mark(m, vals)
        parts.append(f"{name} largest {num(vals.max())}, J = 0 in {int(np.sum(~(vals > 0)))} cells"
                     + (f", {num(here)} at the framed point" if here is not None else ""))
    return set_alt_text(fig, f"Heat maps of the cost J over {_grid_phrase(m)}: " + "; ".join(parts))


def error_map_figure(m):
    """RMS tracking error on the map: FF = 0, the tuned FF, and the tuned FF + acceleration FF.

    Parameters
    ----------
    m : OperatingMap

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _three_panels()
    vals = [1e3 * m.rms_error_off_m, 1e3 * m.rms_error_on_m, 1e3 * m.rms_error_acceleration_m]
    norm = _log_norm(*vals)
    titles = ("(a) FF = 0", f"(b) FF = {m.ff_gain:g} A",
              f"(c) FF = {m.ff_gain:g} A + acceleration FF K_f·r̈")
    for ax, v, title in zip(axes, vals, titles):
        mesh = _heatmap(ax, m, v, norm, "cividis", ".2g")
        ax.set_title(title)
    for ax in axes[:-1]:
        ax.set_xlabel("")
    cb = fig.colorbar(mesh, cax=fig.add_axes([0.87, 0.25, 0.025, 0.5]))
    cb.set_label("RMS tracking error r − x, mm")
    parts = []
    for name, v in zip(("FF = 0", f"FF = {m.ff_gain:g} A", "with the acceleration FF"), vals):
        here = _at_mark(m, v)
        parts.append(f"{name} largest {q(1e-3 * v.max(), 'm')}"
                     + (f", {q(1e-3 * here, 'm')} at the framed point" if here is not None else ""))
    return set_alt_text(fig, f"Heat maps of the RMS tracking error over {_grid_phrase(m)}: " + "; ".join(parts))


def friction_level_figure(curves, *, levels=()):
    """Effective Coulomb level of each odd harmonic, one line per case.

    Parameters
    ----------
    curves : sequence of (str, array_like)
        ``(label, levels)`` with levels for k = 0…K as returned by
        :func:`~shaketable_lab.studies.effective_friction_levels` or
        :func:`~shaketable_lab.studies.stribeck_level_formula` (the real part is drawn).
    levels : sequence of (str, float)
        Horizontal reference lines, e.g. ``[("F_c", 2.0), ("F_s", 3.0)]``, A.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(8, 4.2))
    styles = ["-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1))]
    markers = ["o", "s", "^", "D", "v", "P"]
    palette = [COLORS["compensated"], COLORS["uncompensated"], COLORS["acceleration"],
               COLORS["highlight"], "#9467bd", "#8c564b"]
    for n, (label, lev) in enumerate(curves):
        lev = np.asarray(lev)
        k = np.arange(lev.size)
        odd = (k % 2 == 1) & np.isfinite(lev)
        ax.plot(k[odd], np.real(lev[odd]), ls=styles[n % len(styles)], marker=markers[n % len(markers)],
                color=palette[n % len(palette)], label=label)
    for name, value in levels:
        ax.axhline(value, color=COLORS["noise"], lw=1.0, ls=":")
        ax.annotate(name, (1.0, value), xycoords=("axes fraction", "data"), xytext=(4, 0),
                    textcoords="offset points", va="center", color="#444444")
    ax.set_xticks(np.arange(1, max(np.asarray(c[1]).size for c in curves), 2))
    ax.set_xlabel("harmonic number k (odd)")
    ax.set_ylabel("effective Coulomb level F_eff,k, A")
    ax.legend(loc="upper left", bbox_to_anchor=(1.04, 1.0), frameon=False)
    parts = []
    for label, lev in curves:
        lev = np.asarray(lev)
        k = np.arange(lev.size)
        odd = np.nonzero((k % 2 == 1) & np.isfinite(lev))[0]
        if odd.size:
            parts.append(f"{label} {q(np.real(lev[odd[0]]), 'A')} at k = {odd[0]} and "
                         f"{q(np.real(lev[odd[-1]]), 'A')} at k = {odd[-1]}")
    text = "Effective Coulomb level of each odd harmonic; " + "; ".join(parts)
    if levels:
        text += "; reference lines " + ", ".join(f"{name} = {q(v, 'A')}" for name, v in levels)
    return set_alt_text(fig, text)
