"""Figures of the earthquake chapter: the record, its table command, spectra, reversals and ILC."""

from __future__ import annotations

import numpy as np

from shaketable_lab.figures._text import clauses, num, q
from shaketable_lab.figures.style import COLORS, new_figure, set_alt_text

__all__ = ["record_and_command_figure", "baseline_figure", "spectra_figure",
           "reversal_figure", "ilc_history_figure", "ratio_map_figure"]

_STYLES = {"pd": (COLORS["uncompensated"], "-"),
           "friction-ff": (COLORS["compensated"], "--"),
           "friction-ff+acceleration": (COLORS["acceleration"], "-."),
           "ilc": (COLORS["highlight"], ":")}


def record_and_command_figure(motion, command, stroke_m: float | None = None):
    """The record's acceleration (g) above the table's displacement command (mm).

    Parameters
    ----------
    motion : GroundMotion
        The unscaled record.
    command : TableCommand
        Its command (from :func:`shaketable_lab.earthquakes.table_command`).
    stroke_m : float or None
        Draw ±stroke as dashed lines, m.
    """
    fig, (ax1, ax2) = new_figure(2, 1, figsize=(8.0, 5.0), sharex=True)
    pad = command.pad_s
    ax1.plot(motion.time_s + pad, motion.acceleration_g, color=COLORS["reference"], lw=0.8,
             label=f"{motion.name} (PGA {motion.pga_g:.3g} g)")
    ax1.set_ylabel("ground acceleration (g)")
    ax1.legend(loc="upper right")
    ax2.plot(command.t_s, 1e3 * command.displacement_m, color=COLORS["compensated"], lw=1.0,
             label=f"table command, scale {command.scale:.3g}")
    if stroke_m is not None:
        for s in (-1, 1):
            ax2.axhline(s * 1e3 * stroke_m, color=COLORS["uncompensated"], ls="--", lw=1.0,
                        label="stroke ±{:.1f} mm".format(1e3 * stroke_m) if s > 0 else None)
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("displacement (mm)")
    ax2.legend(loc="lower right", ncols=2)
    text = (f"{motion.name}'s ground acceleration over {q(motion.time_s[-1] - motion.time_s[0], 's')} "
            f"(PGA {num(motion.pga_g)} g) above the table's displacement command, scaled by "
            f"{num(command.scale)}, which peaks at {q(np.max(np.abs(command.displacement_m)), 'm')}")
    if stroke_m is not None:
        text += f" within the stroke ±{q(stroke_m, 'm')}"
    return set_alt_text(fig, text)


def baseline_figure(t_s, raw_m, corrected_m):
    """Displacement by plain double integration (drifting) and after baseline correction, mm.

    Parameters
    ----------
    t_s : array_like
        Time, s.
    raw_m, corrected_m : array_like
        The two displacements, m.
    """
    fig, ax = new_figure(figsize=(8.0, 3.4))
    ax.plot(t_s, 1e3 * np.asarray(raw_m), color=COLORS["uncompensated"], ls="--",
            label="double integration, no correction")
    ax.plot(t_s, 1e3 * np.asarray(corrected_m), color=COLORS["compensated"],
            label="high-passed (0.1 Hz) and integrated")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("displacement (mm)")
    ax.legend(loc="upper left")
    raw, corr, t = np.asarray(raw_m), np.asarray(corrected_m), np.asarray(t_s)
    return set_alt_text(fig, (
        f"Displacement over {q(t[-1] - t[0], 's')} from the record: plain double integration drifts to "
        f"{q(raw[-1], 'm')} at the end (largest {q(np.max(np.abs(raw)), 'm')}), while the baseline-corrected "
        f"displacement stays within ±{q(np.max(np.abs(corr)), 'm')} and ends at {q(corr[-1], 'm')}"))


def spectra_figure(results: dict, *, title: str | None = None):
    """Pseudo-acceleration spectra: the target and each controller's achieved motion (g).

    Parameters
    ----------
    results : dict of str to ReplayResult
        Keyed as :func:`shaketable_lab.earthquakes.compare_controllers` returns them.
    title : str or None
    """
    fig, (ax1, ax2) = new_figure(2, 1, figsize=(8.0, 6.0), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    first = next(iter(results.values()))
    p = first.target_spectrum.periods_s
    ax1.plot(p, first.target_spectrum.psa_g, color=COLORS["reference"], lw=2.2, label="target")
    for key, res in results.items():
        color, ls = _STYLES.get(key, (COLORS["noise"], "-"))
        ax1.plot(p, res.achieved_spectrum.psa_g, color=color, ls=ls, label=res.controller)
        ax2.plot(p, res.spectrum_ratio, color=color, ls=ls, label=res.controller)
    ax1.set_xscale("log")
    ax1.set_ylabel(f"PSA, ζ = {first.target_spectrum.damping:g} (g)")
    ax1.legend(loc="upper right", fontsize=8)
    if title:
        ax1.set_title(title)
    ax2.axhline(1.0, color=COLORS["reference"], lw=0.8)
    ax2.axvspan(0.1, 2.0, color=COLORS["block"], alpha=0.6, zorder=0, label="0.1–2 s band")
    ax2.set_xlabel("natural period T (s)")
    ax2.set_ylabel("achieved / target")
    band = (p >= 0.1) & (p <= 2.0)
    psa = np.asarray(first.target_spectrum.psa_g)
    parts = []
    for res in results.values():
        ratio = np.asarray(res.spectrum_ratio)[band]
        worst = ratio[np.argmax(np.abs(ratio - 1.0))] if ratio.size else float("nan")
        parts.append(f"{res.controller} {num(worst)}")
    return set_alt_text(fig, (
        f"Pseudo-acceleration spectra (ζ = {first.target_spectrum.damping:g}) over periods from "
        f"{q(p.min(), 's')} to {q(p.max(), 's')}: the target peaks at {num(psa.max())} g at "
        f"T = {q(p[np.argmax(psa)], 's')}, and the achieved/target ratio furthest from 1 within "
        f"0.1–2 s is " + ", ".join(parts)))


def reversal_figure(results: dict, center_s: float, half_width_s: float = 0.15):
    """Achieved table acceleration around one velocity reversal, each controller (m/s²).

    Parameters
    ----------
    results : dict of str to ReplayResult
    center_s : float
        Time of the reversal, s.
    half_width_s : float
        Half the window, s.
    """
    fig, (ax1, ax2) = new_figure(2, 1, figsize=(8.0, 5.2), sharex=True)
    first = next(iter(results.values()))
    t = first.t_s
    sel = (t > center_s - half_width_s) & (t < center_s + half_width_s)
    ax1.plot(t[sel], 1e3 * first.target_m[sel], color=COLORS["reference"], lw=2.0, label="command")
    target_acc = np.gradient(np.gradient(first.target_m, t), t)
    ax2.plot(t[sel], target_acc[sel], color=COLORS["reference"], lw=2.0, label="command")
    for key, res in results.items():
        color, ls = _STYLES.get(key, (COLORS["noise"], "-"))
        ax1.plot(t[sel], 1e3 * res.x_m[sel], color=color, ls=ls, label=res.controller)
        ax2.plot(t[sel], res.acceleration_m_s2[sel], color=color, ls=ls, lw=1.0)
    ax1.set_ylabel("displacement (mm)")
    ax1.legend(loc="best", fontsize=8)
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("table acceleration (m/s²)")
    parts = [f"{res.controller} {num(np.max(np.abs(res.acceleration_m_s2[sel] - target_acc[sel])))} m/s²"
             for res in results.values()]
    return set_alt_text(fig, (
        f"Displacement and table acceleration within ±{q(half_width_s, 's')} of the reversal at "
        f"t = {q(center_s, 's')}, where the command's acceleration reaches "
        f"{num(np.max(np.abs(target_acc[sel])))} m/s²: the largest acceleration error is " + ", ".join(parts)))


def ilc_history_figure(history_m, label: str = "ILC"):
    """RMS displacement error of each ILC run, µm, on a log axis.

    Parameters
    ----------
    history_m : sequence of float
        RMS error of runs 0, 1, …, m.
    label : str
    """
    fig, ax = new_figure(figsize=(6.0, 3.4))
    h = 1e6 * np.asarray(history_m, dtype=float)
    ax.semilogy(np.arange(h.size), h, "o-", color=COLORS["highlight"], label=label)
    ax.set_xlabel("run j (0: no correction yet)")
    ax.set_ylabel("RMS error r − x (µm)")
    ax.set_xticks(np.arange(h.size))
    ax.legend(loc="upper right")
    return set_alt_text(fig, (
        f"RMS displacement error of {h.size} runs of {label} on a log scale: from {q(1e-6 * h[0], 'm')} "
        f"before any correction to {q(1e-6 * h[-1], 'm')} after run {h.size - 1}, "
        f"{num(h[0] / h[-1]) if h[-1] > 0 else 'infinitely many'} times smaller"))


def ratio_map_figure(pga_g, frictions_a, ratio_max, *, label: str = "max achieved/target, 0.1–2 s"):
    """Worst spectrum ratio over a grid of PGA (x) and friction level (lines).

    Parameters
    ----------
    pga_g : array_like
        PGAs of the synthetic motions, g.
    frictions_a : array_like
        Coulomb levels, A (one line each).
    ratio_max : array_like, shape (len(frictions_a), len(pga_g))
        The worst ratio of each case.
    label : str
        y-axis label.
    """
    fig, ax = new_figure(figsize=(6.4, 3.8))
    r = np.asarray(ratio_max, dtype=float)
    styles = ["-", "--", "-.", ":"]
    for j, fc in enumerate(frictions_a):
        ax.plot(pga_g, r[j], marker="o", ls=styles[j % 4], label=f"F_c = {fc:g} A")
    ax.axhline(1.0, color=COLORS["reference"], lw=0.8)
    ax.set_xlabel("PGA of the synthetic motion (g)")
    ax.set_ylabel(label)
    ax.legend(loc="upper right")
    pga = np.asarray(pga_g, dtype=float)
    lo, hi = int(np.argmin(pga)), int(np.argmax(pga))
    parts = [f"F_c = {fc:g} A: {num(r[j, lo])} at {num(pga[lo])} g and {num(r[j, hi])} at {num(pga[hi])} g"
             for j, fc in enumerate(frictions_a)]
    return set_alt_text(fig, f"{label} against PGA, one line per friction level; " + clauses(parts))
