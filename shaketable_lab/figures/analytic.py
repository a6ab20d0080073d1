"""Figures of chapters 4 and 5: the closed-form predictions of :mod:`shaketable_lab.theory` beside the simulator.

Each function draws what the library computed — predicted and simulated
stick times, stick-phase currents, Fourier partial sums of the relay,
predicted and simulated harmonics, the harmonic formula's error — and
returns a :class:`matplotlib.figure.Figure` in the house style.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.figures._text import clauses, num, q, span
from shaketable_lab.figures.style import COLORS, new_figure, set_alt_text

__all__ = ["stick_time_figure", "stick_ramp_figure", "fourier_partial_sums_figure",
           "harmonic_prediction_figure", "formula_error_figure", "friction_waveform_figure"]

_MARKERS = ("o", "s", "^", "D", "v", "P")
_LINES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (3, 1)))
_PALETTE = (COLORS["compensated"], COLORS["uncompensated"], COLORS["acceleration"],
            COLORS["highlight"], "#9467bd", "#8c564b")


def stick_time_figure(coulomb_a, predicted_ms, simulated_ms, *, p_only_ms=None,
                      threshold_a=None):
    """Stick time against the Coulomb level: the prediction as curves, the simulator as markers.

    Parameters
    ----------
    coulomb_a : array_like
        Coulomb levels F_c, A (x axis).
    predicted_ms : array_like
        Predicted stick times, ms, at ``coulomb_a`` (a fine grid for a curve).
    simulated_ms : tuple of (array_like, array_like)
        ``(levels_a, stick_ms)`` measured in the simulator (markers).
    p_only_ms : array_like or None
        The P-only estimate at ``coulomb_a`` (dashed), if given.
    threshold_a : float or None
        The stick threshold, A, drawn as a vertical line.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7, 3.8))
    ax.plot(coulomb_a, predicted_ms, "-", color=COLORS["compensated"],
            label="predicted: $K_P a t^2/2 + K_D a t = \\Delta i$")
    if p_only_ms is not None:
        ax.plot(coulomb_a, p_only_ms, "--", color=COLORS["noise"],
                label="P only (D term ignored)")
    levels, sim = simulated_ms
    ax.plot(levels, sim, "o", color=COLORS["uncompensated"], ms=6, ls="none",
            label="simulator (samples with x unchanged)")
    if threshold_a is not None:
        ax.axvline(threshold_a, color=COLORS["highlight"], ls=":", lw=1.5,
                   label=f"stick threshold $K_f A\\omega_0^2/2$ = {threshold_a:.3f} A")
    ax.set_xlabel("Coulomb level F_c, A")
    ax.set_ylabel("stick time per reversal, ms")
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left")
    fc, pred = np.asarray(coulomb_a, dtype=float), np.asarray(predicted_ms, dtype=float)
    levels, sim = np.asarray(levels, dtype=float), np.asarray(sim, dtype=float)
    order = np.argsort(fc)
    gap = np.abs(sim - np.interp(levels, fc[order], pred[order]))
    text = (f"Stick time per reversal against the Coulomb level from {q(fc.min(), 'A')} to "
            f"{q(fc.max(), 'A')}: the prediction rises {span(pred, 'ms')} and the simulator's "
            f"{levels.size} levels lie within {num(gap.max())} ms of it")
    if threshold_a is not None:
        text += f", with no sticking below the threshold {q(threshold_a, 'A')}"
    return set_alt_text(fig, text)


def stick_ramp_figure(t_ms, simulated_a, predicted_a, *, coulomb_a, p_only_a=None):
    """The drive current while the stage is stuck: simulator samples against the predicted ramp.

    Parameters
    ----------
    t_ms : array_like
        Time since the stop (the reference's peak), ms.
    simulated_a : array_like
        Simulated current at ``t_ms``, A (markers).
    predicted_a : array_like
        Predicted current :math:`i_0 - K_P a t^2/2 - K_D a t` at ``t_ms``, A.
    coulomb_a : float
        F_c, A: the break-away level :math:`-F_c` is drawn.
    p_only_a : array_like or None
        The ramp without the D term, A, if given.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7, 3.8))
    ax.plot(t_ms, simulated_a, "o", ms=3.5, color=COLORS["uncompensated"], ls="none",
            label="simulator: current held in each sample")
    ax.plot(t_ms, predicted_a, "-", color=COLORS["compensated"], label="predicted ramp (P + D)")
    if p_only_a is not None:
        ax.plot(t_ms, p_only_a, "--", color=COLORS["noise"], label="P term only")
    ax.axhline(-coulomb_a, color=COLORS["reference"], ls=":", lw=1.2,
               label=f"break-away level $-F_c$ = {-coulomb_a:g} A")
    ax.set_xlabel("time since the reference's peak (the stop), ms")
    ax.set_ylabel("drive current i, A")
    ax.legend(loc="lower left")
    t, sim, pred = (np.asarray(v, dtype=float) for v in (t_ms, simulated_a, predicted_a))
    return set_alt_text(fig, (
        f"Drive current during the {num(t.max() - t.min())} ms after the stop: the simulator's current "
        f"goes from {q(sim[0], 'A')} to {q(sim[-1], 'A')} and the predicted ramp from {q(pred[0], 'A')} to "
        f"{q(pred[-1], 'A')}, at most {q(np.max(np.abs(sim - pred)), 'A')} apart, towards the break-away "
        f"level {q(-coulomb_a, 'A')}"))


def fourier_partial_sums_figure(coefficients, orders=(1, 3, 9, 29), n_points: int = 2000):
    """:math:`\\mathrm{sgn}(\\sin\\theta)` and partial sums of its sine series :math:`\\sum_{k\\le n} b_k\\sin k\\theta`.

    Parameters
    ----------
    coefficients : array_like
        :math:`b_0 … b_K` (e.g. :func:`shaketable_lab.theory.sign_fourier_coefficients`).
    orders : sequence of int
        Highest harmonic n of each partial sum drawn (<= K).
    n_points : int
        Points over one period.

    Returns
    -------
    matplotlib.figure.Figure
    """
    b = np.asarray(coefficients, dtype=float)
    theta = np.linspace(0.0, 2.0 * np.pi, int(n_points))
    fig, ax = new_figure(figsize=(7, 3.8))
    ax.plot(theta, np.sign(np.sin(theta)), "-", color=COLORS["reference"], lw=1.0,
            label="sgn(sin θ)")
    for j, n in enumerate(orders):
        k = np.arange(1, min(int(n), b.size - 1) + 1)
        partial = np.sin(np.outer(theta, k)) @ b[k]
        ax.plot(theta, partial, ls=_LINES[(j + 1) % len(_LINES)], color=_PALETTE[j % len(_PALETTE)],
                lw=1.2, label=f"harmonics up to k = {n}")
    ax.set_xlabel("phase θ, rad")
    ax.set_ylabel("relay output (dimensionless)")
    ax.set_xlim(0, 2 * np.pi)
    ax.set_ylim(-1.45, 1.75)
    ax.legend(loc="upper right", ncols=3, fontsize=8)
    n_top = min(int(max(orders)), b.size - 1)
    k = np.arange(1, n_top + 1)
    top = float(np.max(np.sin(np.outer(theta, k)) @ b[k]))
    return set_alt_text(fig, (
        f"The relay sgn(sin θ) over one period with partial sums of its sine series up to k = "
        f"{', '.join(str(int(n)) for n in orders)}: the sums approach the square wave, and the highest "
        f"one still overshoots to {num(top)} near each jump ({num(100 * (top - 1))} %, the Gibbs "
        f"overshoot)"))


def harmonic_prediction_figure(cases, K: int = 9):
    """Predicted (open markers on lines) against simulated (filled markers) :math:`|Y_k|`, k = 2…K.

    Parameters
    ----------
    cases : sequence of (str, array_like, array_like)
        ``(label, predicted, simulated)`` with arrays indexed by k = 0…K (m);
        zero predictions (even k) are not drawn.
    K : int
        Highest harmonic shown.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(8.5, 4.0))
    k = np.arange(3, K + 1, 2)
    for j, (label, pred, sim) in enumerate(cases):
        color = _PALETTE[j % len(_PALETTE)]
        p = np.asarray(pred, dtype=float)[k]
        s = np.asarray(sim, dtype=float)[k]
        ax.plot(k, p, ls=_LINES[j % len(_LINES)], marker=_MARKERS[j % len(_MARKERS)], mfc="white",
                color=color, ms=8, label=label)
        ax.plot(k, s, ls="none", marker=_MARKERS[j % len(_MARKERS)], color=color, ms=4)
    ax.plot([], [], "o", mfc="white", color="#555555", ms=8, ls="-", label="open, with line: formula")
    ax.plot([], [], "o", color="#555555", ms=4, ls="none", label="filled: simulator")
    ax.set_yscale("log")
    ax.set_xticks(k)
    ax.set_xlabel("harmonic number k (odd)")
    ax.set_ylabel("|Y_k|, m")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    parts = []
    for label, pred, sim in cases:
        p = np.asarray(pred, dtype=float)[k]
        s_ = np.asarray(sim, dtype=float)[k]
        ok = p > 0
        worst = float(np.max(np.abs(s_[ok] / p[ok] - 1))) if ok.any() else float("nan")
        parts.append(f"{label}: |Y_3| predicted {q(p[0], 'm')}, simulated {q(s_[0], 'm')}, the two at "
                     f"most {num(100 * worst)} % apart up to k = {int(k[-1])}")
    return set_alt_text(fig, "Predicted and simulated odd harmonics |Y_k| on a log scale; "
                             + clauses(parts))


def formula_error_figure(coulomb_a, errors, *, harmonics=(3, 5, 7, 9), threshold_a=None,
                         errors_stick_model=None):
    """Relative error of the harmonic formula against the Coulomb level, one curve per harmonic.

    Parameters
    ----------
    coulomb_a : array_like
        Coulomb levels F_c, A.
    errors : array_like
        simulated/predicted − 1, shape (len(coulomb_a), K + 1)
        (:func:`shaketable_lab.theory.harmonic_formula_error`).
    harmonics : sequence of int
        Harmonics drawn.
    threshold_a : float or None
        The stick threshold, A (vertical line).
    errors_stick_model : array_like or None
        The same errors for the prediction with the stick phase modelled
        (drawn thin, grey).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fc = np.asarray(coulomb_a, dtype=float)
    err = 100.0 * np.asarray(errors, dtype=float)
    fig, ax = new_figure(figsize=(7.5, 4.0))
    for j, k in enumerate(harmonics):
        ax.plot(fc, err[:, k], ls=_LINES[j % len(_LINES)], marker=_MARKERS[j % len(_MARKERS)],
                ms=4, color=_PALETTE[j % len(_PALETTE)], label=f"k = {k}")
    if errors_stick_model is not None:
        e2 = 100.0 * np.asarray(errors_stick_model, dtype=float)
        for j, k in enumerate(harmonics):
            ax.plot(fc, e2[:, k], ls=":", color=COLORS["noise"], lw=1.0,
                    label="with the stick modelled" if j == 0 else None)
    ax.axhline(-1.0, color=COLORS["reference"], ls="--", lw=0.8, label="−1 %")
    if threshold_a is not None:
        ax.axvline(threshold_a, color="#555555", ls=(0, (6, 2, 1, 2)), lw=1.2,
                   label=f"stick threshold {threshold_a:.3f} A")
    ax.set_xlabel("Coulomb level F_c, A (FF = 0)")
    ax.set_ylabel("error of |Y_k|, % (simulated/predicted − 1)")
    ax.legend(loc="lower left", fontsize=8, ncols=2)
    last = int(np.argmax(fc))
    parts = ", ".join(f"{num(err[last, k])} % (k = {k})" for k in harmonics)
    text = (f"Relative error of the harmonic formula against the Coulomb level from {q(fc.min(), 'A')} "
            f"to {q(fc.max(), 'A')}: at {q(fc[last], 'A')} it is {parts}, and its largest magnitude over "
            f"the levels is {num(np.max(np.abs(err[:, list(harmonics)])))} %")
    if errors_stick_model is not None:
        e2 = 100.0 * np.asarray(errors_stick_model, dtype=float)
        text += f" ({num(np.max(np.abs(e2[:, list(harmonics)])))} % with the stick modelled)"
    return set_alt_text(fig, text)


def friction_waveform_figure(t_ms, simulated_a, square_a, model_a):
    """The net disturbance FF·sgn(ṙ) − F around a reversal: simulator, square wave and stick model.

    Parameters
    ----------
    t_ms : array_like
        Time from the reference's peak, ms.
    simulated_a : array_like
        Simulated net disturbance at ``t_ms``, A.
    square_a : array_like
        The square wave of the harmonic formula, A.
    model_a : array_like
        The waveform with the stick phase modelled, A.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7.5, 3.8))
    ax.plot(t_ms, simulated_a, "-", color=COLORS["uncompensated"], lw=2.5, alpha=0.6,
            label="simulator")
    ax.plot(t_ms, square_a, "--", color=COLORS["reference"], lw=1.2,
            label="square wave (harmonic formula)")
    ax.plot(t_ms, model_a, "-.", color=COLORS["compensated"], lw=1.4, label="with the stick ramp")
    ax.set_xlabel("time from the reference's peak, ms")
    ax.set_ylabel("FF·sgn(ṙ) − F, A")
    ax.legend(loc="lower right", fontsize=8)
    t, sim, sq, mod = (np.asarray(v, dtype=float) for v in (t_ms, simulated_a, square_a, model_a))
    rms = lambda d: float(np.sqrt(np.mean(d ** 2)))  # noqa: E731
    return set_alt_text(fig, (
        f"Net disturbance FF·sgn(ṙ) − F over {num(t.max() - t.min())} ms around a reversal: the simulator "
        f"spans {span(sim, 'A')}; its RMS difference is {q(rms(sim - sq), 'A')} from the square wave of "
        f"the harmonic formula and {q(rms(sim - mod), 'A')} from the waveform with the stick ramp"))
