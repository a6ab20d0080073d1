"""Figures of chapter 9: the FF* = 21 investigation drawn from :mod:`shaketable_lab.reproduction`.

* :func:`ff_opt_noise_figure` — FF* against the sensor noise for both sign
  sources of the feedforward (each seed a marker, the median a line), with
  the paper's 21 and the k = 3 estimate for the measured sign;
* :func:`sign_agreement_figure` — how often the sign of the measured step
  is right, simulated bin by bin against the triangular-noise formula.

Nothing here computes results: every function draws what the library computed.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.figures._text import clauses, num, q
from shaketable_lab.figures.style import COLORS, new_figure, set_alt_text

__all__ = ["ff_opt_noise_figure", "sign_agreement_figure"]

_STYLE = {  # sign source -> (colour, marker, median line style, label)
    "measured": (COLORS["uncompensated"], "o", "-", "sign from the measured position y"),
    "reference": (COLORS["compensated"], "s", "--", "sign from the reference velocity (the paper's Fig. 4)"),
}


def ff_opt_noise_figure(sweeps, *, paper_ff: float = 21.0, paper_noise_m=None,
                        book_noise_m=None, estimate=None):
    """FF* against the noise amplitude: one marker per seed, the median as a line.

    Parameters
    ----------
    sweeps : sequence of FFOptVersusNoise
        Results of :func:`~shaketable_lab.reproduction.ff_opt_versus_noise`,
        one per sign source (``ff_sign`` "measured" and/or "reference").
    paper_ff : float
        The paper's optimum, A, drawn as a horizontal line.
    paper_noise_m : float or None
        The noise amplitude the paper states, m, drawn as a vertical line;
        ``None`` when it states none (the paper's case), which the legend says.
    book_noise_m : float or None
        The book's own choice of noise for the reproduction, m (dotted line).
    estimate : tuple of (array_like, array_like) or None
        ``(noise_m, ff_a)`` of a closed-form estimate (e.g.
        :func:`~shaketable_lab.reproduction.estimated_ff_opt_measured` on a
        fine grid), drawn as a dotted curve.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7.6, 5.6))
    top = paper_ff
    for sweep in sweeps:
        colour, marker, ls, label = _STYLE.get(sweep.ff_sign, ("#555555", "D", ":", sweep.ff_sign))
        a_um = 1e6 * np.asarray(sweep.noise_m)
        n_seeds = sweep.ff_opt.shape[1]
        offsets = (np.arange(n_seeds) - (n_seeds - 1) / 2) * 0.35  # µm: separate coincident markers
        for j in range(n_seeds):
            ax.plot(a_um + offsets[j], sweep.ff_opt[:, j], marker, ls="none", ms=5, mfc="white",
                    mew=1.2, color=colour, label=f"{label}: one seed each" if j == 0 else None)
        ax.plot(a_um, sweep.median, ls=ls, color=colour, lw=1.8,
                label=f"{label}: median of {n_seeds} seeds")
        top = max(top, float(np.max(sweep.ff_opt)))
    if estimate is not None:
        a_est, ff_est = (np.asarray(v, dtype=float) for v in estimate)
        keep = ff_est <= 1.25 * top
        ax.plot(1e6 * a_est[keep], ff_est[keep], ls=(0, (1, 1.5)), color=COLORS["acceleration"],
                lw=1.8, label="k = 3 estimate $F_c b_3/g_3$ (measured sign)")
    ax.axhline(paper_ff, color=COLORS["reference"], ls="-.", lw=1.2,
               label=f"the paper's FF* = {paper_ff:g} A")
    if paper_noise_m is not None:
        ax.axvline(1e6 * paper_noise_m, color=COLORS["highlight"], ls="-", lw=1.2,
                   label=f"the paper's noise ±{1e6 * paper_noise_m:g} µm")
    else:
        ax.plot([], [], ls="none", label="the paper states no noise amplitude")
    if book_noise_m is not None:
        ax.axvline(1e6 * book_noise_m, color=COLORS["noise"], ls=":", lw=1.2,
                   label=f"this book's reproduction noise ±{1e6 * book_noise_m:g} µm")
    ax.set_xlabel("sensor noise amplitude a (uniform on ±a), µm")
    ax.set_ylabel("tuned optimum FF*, A")
    ax.set_ylim(0, 1.08 * top)
    fig.legend(loc="outside lower center", ncols=2, fontsize=8)
    parts = []
    for sweep in sweeps:
        a, med = np.asarray(sweep.noise_m), np.asarray(sweep.median)
        parts.append(f"with the sign from the {sweep.ff_sign} the median FF* is {q(med[0], 'A')} at "
                     f"±{q(a[0], 'm')} and {q(med[-1], 'A')} at ±{q(a[-1], 'm')}")
    return set_alt_text(fig, ("The tuned FF* against the sensor noise amplitude, one marker per seed; "
                              + clauses(parts) + f"; the paper's FF* is {q(paper_ff, 'A')}"))


def sign_agreement_figure(agreements, *, curve_points: int = 200):
    """P(sgn Δy = sgn Δx) against the true step, simulated (markers) and predicted (lines).

    Parameters
    ----------
    agreements : sequence of SignAgreement
        Results of :func:`~shaketable_lab.reproduction.measured_sign_agreement`,
        one per noise level.
    curve_points : int
        Points of each predicted curve.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from shaketable_lab.reproduction import sign_agreement_probability

    fig, ax = new_figure(figsize=(7, 3.8))
    palette = (COLORS["compensated"], COLORS["uncompensated"], COLORS["acceleration"],
               COLORS["highlight"])
    lines = ("-", "--", "-.", ":")
    markers = ("o", "s", "^", "D")
    s_max = max(float(np.nanmax(ag.step_m)) for ag in agreements)
    s = np.linspace(0.0, 1.05 * s_max, curve_points)
    for n, ag in enumerate(agreements):
        c = palette[n % len(palette)]
        a_um = 1e6 * ag.noise_m
        ax.plot(1e6 * s, sign_agreement_probability(s, ag.noise_m), ls=lines[n % 4], color=c,
                label=f"±{a_um:g} µm: formula $1 - (1 - s/2a)^2/2$")
        ax.plot(1e6 * ag.step_m, ag.simulated, markers[n % 4], color=c, ls="none", ms=6,
                mfc="white", mew=1.3, label=f"±{a_um:g} µm: simulator")
    ax.set_xlabel("true step per sample |ẋ|·T, µm")
    ax.set_ylabel("P(sgn Δy = sgn Δx), dimensionless")
    ax.set_ylim(0.45, 1.02)
    ax.legend(loc="lower right", fontsize=8)
    parts = []
    for ag in agreements:
        pred = sign_agreement_probability(np.asarray(ag.step_m), ag.noise_m)
        sim = np.asarray(ag.simulated)
        ok = np.isfinite(sim)
        parts.append(f"±{q(ag.noise_m, 'm')}: simulated within {num(np.max(np.abs(sim[ok] - pred[ok])))} of "
                     f"the formula")
    return set_alt_text(fig, (f"Probability that the measured step has the true step's sign against the step "
                              f"up to {q(s_max, 'm')}, simulated and by formula; " + clauses(parts)))
