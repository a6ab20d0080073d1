"""Figures of the real-table chapter (13): envelope, encoder, current limit, LuGre and the mystery table.

Each function draws results it is given — from ``shaketable_lab.studies.real_table``,
:mod:`shaketable_lab.friction.experiments` or a mystery table's record — and
computes nothing of its own beyond unit conversions.  Every axis carries its
unit, every curve its own colour and line style.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.figures._text import clauses, num, q, span
from shaketable_lab.figures.style import COLORS, new_figure, set_alt_text

__all__ = ["envelope_figure", "start_kick_figure", "quantisation_floor_figure",
           "derivative_jitter_figure", "clipping_figure", "lugre_signatures_figure",
           "lugre_residual_figure", "residual_spectra_figure", "mystery_record_figure"]

_PALETTE = [COLORS["compensated"], COLORS["uncompensated"], COLORS["acceleration"],
            COLORS["highlight"], "#9467bd", "#8c564b", "#17becf", COLORS["reference"]]
_LINES = ["-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1)), (0, (1, 1)), (0, (6, 2, 1, 2))]
_MARKS = ["o", "s", "^", "D", "v", "P", "X", "*"]


def _style(n: int) -> dict:
    return {"color": _PALETTE[n % len(_PALETTE)], "ls": _LINES[n % len(_LINES)],
            "marker": _MARKS[n % len(_MARKS)]}


def envelope_figure(env: dict, points=(), *, coulomb_a: float = 2.0):
    """The safe operating envelope: largest amplitude against frequency, log–log.

    Parameters
    ----------
    env : dict
        From ``shaketable_lab.studies.real_table.envelope``: ``f_hz`` and the
        amplitude limits ``stroke``, ``acceleration``, ``current``, ``kick``
        and ``safe``, m.
    points : sequence of (str, float, float)
        Operating points to mark: ``(label, f0_hz, amplitude_m)``.
    coulomb_a : float
        The F_c the current line assumes, A (for its label).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(8.2, 6.4))
    f = np.asarray(env["f_hz"])
    mm = {k: 1e3 * np.asarray(env[k]) for k in ("stroke", "acceleration", "current", "kick", "safe")}
    ax.fill_between(f, 1e-2, mm["safe"], color=COLORS["block"], label="safe: within all three limits")
    ax.plot(f, mm["stroke"], color=COLORS["reference"], ls="-", lw=2.0, label="stroke ±76.2 mm")
    ax.plot(f, mm["acceleration"], color=COLORS["uncompensated"], ls="--", lw=2.0,
            label="acceleration A ω² = 2.5 g")
    ax.plot(f, mm["current"], color=COLORS["compensated"], ls=":", lw=2.4,
            label=f"current K_f A ω² + F_c = 15 A (F_c = {coulomb_a:g} A)")
    ax.plot(f, mm["kick"], color=COLORS["highlight"], ls="-.", lw=1.6,
            label="start-up kick K_D A ω = 15 A (clipped above; not a limit)")
    for n, (label, f0, amp) in enumerate(points):
        ax.plot([f0], [1e3 * amp], ls="none", marker=_MARKS[(n + 3) % len(_MARKS)], ms=9,
                color=_PALETTE[(n + 4) % len(_PALETTE)], markeredgecolor="black", label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(f.min(), f.max())
    ax.set_ylim(max(0.3, 0.5 * mm["safe"].min()), 400.0)
    ax.set_xlabel("reference frequency f0, Hz")
    ax.set_ylabel("reference amplitude A, mm")
    ax.set_title("Safe envelope of the preset (no velocity limit: none published)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2, frameon=False, fontsize=8.5)
    safe = np.asarray(env["safe"], dtype=float)
    text = (f"Safe operating envelope from {q(f.min(), 'Hz')} to {q(f.max(), 'Hz')}, log–log: the largest "
            f"safe amplitude is {q(safe[0], 'm')} at {q(f[0], 'Hz')} and {q(safe[-1], 'm')} at {q(f[-1], 'Hz')}")
    marks = []
    for label, f0, amp in points:
        limit = float(np.exp(np.interp(np.log(f0), np.log(f), np.log(safe))))
        marks.append(f"{label} ({q(amp, 'm')} at {q(f0, 'Hz')}) is "
                     + ("inside" if amp <= limit else "outside") + f" (limit {q(limit, 'm')})")
    return set_alt_text(fig, clauses([text] + marks))


def start_kick_figure(t_s, free_a, limited_a, limit_a: float):
    """The current at the start of a sine reference, without and with the amplifier's limit.

    Parameters
    ----------
    t_s : array_like
        Time, s.
    free_a, limited_a : array_like
        Current without and with the limit, A.
    limit_a : float
        The limit, A.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(8.0, 3.6))
    t_ms = 1e3 * np.asarray(t_s)
    ax.plot(t_ms, free_a, color=COLORS["uncompensated"], ls="--", label="commanded (no limit)")
    ax.plot(t_ms, limited_a, color=COLORS["compensated"], ls="-", label=f"delivered (±{limit_a:g} A)")
    ax.axhline(limit_a, color=COLORS["noise"], ls=":", lw=1.0)
    ax.set_xlabel("time since the start, ms")
    ax.set_ylabel("current i, A")
    ax.legend(loc="upper right")
    free, lim = np.asarray(free_a, dtype=float), np.asarray(limited_a, dtype=float)
    return set_alt_text(fig, (
        f"Current over the first {q(np.ptp(np.asarray(t_s, dtype=float)), 's')} of a sine reference: the "
        f"commanded current peaks at {q(np.max(np.abs(free)), 'A')}, the delivered one at "
        f"{q(np.max(np.abs(lim)), 'A')} under the ±{q(limit_a, 'A')} limit"))


def quantisation_floor_figure(k, series, *, reference=None):
    """Harmonic floors (σ of Eq. 4 or amplitudes) against the harmonic number, log scale, nm.

    Parameters
    ----------
    k : array_like
        Harmonic numbers.
    series : sequence of (str, array_like)
        ``(label, values_m)``; zeros are not drawn.
    reference : (str, array_like) or None
        A series drawn as bars behind the others (e.g. the friction harmonics), m.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(8.2, 4.4))
    k = np.asarray(k)
    if reference is not None:
        label, vals = reference
        vals = 1e9 * np.asarray(vals, dtype=float)
        ax.bar(k[vals > 0], vals[vals > 0], width=0.5, color=COLORS["nonlinear"],
               edgecolor=COLORS["highlight"], label=label)
    for n, (label, vals) in enumerate(series):
        vals = 1e9 * np.asarray(vals, dtype=float)
        ok = vals > 0
        ax.plot(k[ok], vals[ok], label=label, ms=5, **_style(n))
    ax.set_yscale("log")
    ax.set_xticks(k)
    ax.set_xlabel("harmonic number k")
    ax.set_ylabel("magnitude, nm")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    parts = []
    for label, vals in series:
        vals = np.asarray(vals, dtype=float)
        parts.append(f"{label} {span(vals[vals > 0], 'm')}")
    if reference is not None:
        vals = np.asarray(reference[1], dtype=float)
        parts.append(f"bars of {reference[0]} {span(vals[vals > 0], 'm')}")
    return set_alt_text(fig, (f"Harmonic magnitudes for k = {int(k.min())} to {int(k.max())} on a log "
                              f"scale: " + clauses(parts)))


def derivative_jitter_figure(t_s, traces):
    """The current the encoder's counts make through the D term, for several filters.

    Parameters
    ----------
    t_s : array_like
        Time, s.
    traces : sequence of (str, array_like)
        ``(label, current_a)``: the quantised run's current minus the ideal sensor's.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(8.2, 3.8))
    t_ms = 1e3 * np.asarray(t_s)
    for n, (label, cur) in enumerate(traces):
        st = _style(n)
        ax.plot(t_ms, cur, color=st["color"], ls=st["ls"], lw=1.0 if n == 0 else 1.6, label=label)
    ax.set_xlabel("time, ms")
    ax.set_ylabel("current from the counts, A")
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncols=len(traces), frameon=False)
    parts = [f"{label} RMS {q(np.sqrt(np.mean(np.asarray(cur, dtype=float) ** 2)), 'A')}"
             for label, cur in traces]
    return set_alt_text(fig, (f"Current the encoder's counts make through the D term over "
                              f"{q(np.ptp(np.asarray(t_s, dtype=float)), 's')}: " + clauses(parts)))


def clipping_figure(study: dict):
    """At the envelope's edge: J against FF with and without the limit, and the clipping per period.

    Parameters
    ----------
    study : dict
        From ``shaketable_lab.studies.real_table.clipping_study``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax1, ax2) = new_figure(1, 2, figsize=(9.6, 4.0), width_ratios=(1.6, 1.0))
    ff = study["ff"]
    cases = (("free", "no limit, skip 1 period"), ("limited", "15 A limit, skip 1 period"),
             ("limited_skip3", "15 A limit, skip 3 periods"))
    for n, (key, label) in enumerate(cases):
        ax1.plot(ff, study[key]["paper"], label=label, ms=4, **_style(n))
    ax1.set_yscale("symlog", linthresh=1e-5)
    ax1.set_xlabel("feedforward gain FF, A")
    ax1.set_ylabel("HOSIDF cost J (Eq. 7), dimensionless")
    ax1.set_title(f"(a) {study['f0_hz']:g} Hz, {1e3 * study['amplitude_m']:g} mm")
    ax1.legend(loc="center left")
    per = 100 * np.asarray(study["clipped_per_period"])
    ax2.bar(np.arange(1, per.size + 1), per, color=COLORS["compensated"], width=0.6)
    ax2.set_xlabel("period number")
    ax2.set_ylabel("samples clipped, %")
    ax2.set_title("(b) clipping per period at FF = F_c")
    ffa = np.asarray(ff, dtype=float)
    parts = []
    for key, label in cases:
        cost = np.asarray(study[key]["paper"], dtype=float)
        parts.append(f"{label}: lowest J {num(cost.min())} at FF = {q(ffa[np.argmin(cost)], 'A')}")
    return set_alt_text(fig, (
        f"The cost J against FF at {q(study['f0_hz'], 'Hz')} and {q(study['amplitude_m'], 'm')}; "
        + clauses(parts) + f"; at FF = F_c the limit clips {span(per, '%')} of each period's samples"))


def lugre_signatures_figure(pre, loops, breakaway, stick, *, breakaway_estimate_a=None):
    """The four signature behaviours of LuGre friction, 2 × 2.

    Parameters
    ----------
    pre : OpenLoopRun
        From :func:`~shaketable_lab.friction.experiments.presliding`.
    loops : list of LagLoop
        From :func:`~shaketable_lab.friction.experiments.frictional_lag`.
    breakaway : Breakaway
        From :func:`~shaketable_lab.friction.experiments.breakaway_force`.
    stick : OpenLoopRun
        From :func:`~shaketable_lab.friction.experiments.stick_slip`.
    breakaway_estimate_a : array_like or None
        An estimate of the breakaway force at the same rates, A (drawn dashed).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = new_figure(2, 2, figsize=(10.0, 7.6))
    (a1, a2), (a3, a4) = axes
    f = pre.friction
    x_um = 1e6 * pre.displacement_m
    a1.plot(x_um, pre.friction_a, color=COLORS["compensated"], label="LuGre")
    lim = np.array([x_um.min(), x_um.max()])
    a1.plot(lim, 1e-6 * f.bristle_stiffness_a_per_m * lim, color=COLORS["noise"], ls="--",
            label="spring σ0 x")
    a1.set_xlabel("displacement x, µm")
    a1.set_ylabel("friction F, A")
    a1.set_title("(a) presliding: force below F_s, raised and lowered")
    a1.legend(loc="upper left")
    v_s = f.stribeck_velocity_m_s
    for n, loop in enumerate(loops):
        st = _style(n)
        a2.plot(1e3 * loop.velocity_m_s, loop.friction_a, color=st["color"], ls=st["ls"],
                label=f"{loop.frequency_hz:g} Hz")
    v = np.linspace(min(lp.velocity_m_s.min() for lp in loops),
                    max(lp.velocity_m_s.max() for lp in loops), 200)
    a2.plot(1e3 * v, f.force(v), color=COLORS["reference"], lw=1.0, label="steady state (Stribeck)")
    a2.set_xlabel("velocity v, mm/s")
    a2.set_ylabel("friction F, A")
    a2.set_title(f"(b) frictional lag, v = 1.1 v_s + v_s sin ωt (v_s = {1e3 * v_s:g} mm/s)")
    a2.legend(loc="upper right")
    a3.plot(breakaway.force_rate_a_per_s, breakaway.breakaway_force_a, color=COLORS["compensated"],
            marker="o", label="LuGre (simulated)")
    if breakaway_estimate_a is not None:
        a3.plot(breakaway.force_rate_a_per_s, breakaway_estimate_a, color=COLORS["highlight"],
                ls="--", marker="s", label="estimate F_s(1 − u̇/(σ0 v_s))")
    a3.axhline(f.static_a, color=COLORS["noise"], ls=":", lw=1.0)
    a3.axhline(f.coulomb_a, color=COLORS["noise"], ls=":", lw=1.0)
    a3.set_xscale("log")
    a3.set_xlabel("rate of the applied force, A/s")
    a3.set_ylabel("breakaway force, A")
    a3.set_title("(c) breakaway force against force rate")
    a3.legend(loc="lower left")
    a4.plot(stick.t_s, 1e3 * stick.velocity_m_s, color=COLORS["compensated"], label="velocity, mm/s")
    a4.set_xlabel("time, s")
    a4.set_ylabel("velocity v, mm/s")
    tw = a4.twinx()
    tw.plot(stick.t_s, stick.applied_a, color=COLORS["uncompensated"], ls="--", label="spring force, A")
    tw.set_ylabel("spring force, A")
    tw.grid(False)
    a4.set_title("(d) stick–slip: pulled through a spring")
    h1, l1 = a4.get_legend_handles_labels()
    h2, l2 = tw.get_legend_handles_labels()
    a4.legend(h1 + h2, l1 + l2, loc="upper left")
    rate, force = np.asarray(breakaway.force_rate_a_per_s), np.asarray(breakaway.breakaway_force_a)
    return set_alt_text(fig, (
        f"Four LuGre signatures: (a) presliding displacement up to {q(1e-6 * np.max(np.abs(x_um)), 'm')} "
        f"with friction up to {q(np.max(np.abs(pre.friction_a)), 'A')}; (b) frictional-lag loops at "
        + ", ".join(q(lp.frequency_hz, "Hz") for lp in loops)
        + f"; (c) the breakaway force goes from {q(force[np.argmin(rate)], 'A')} to "
        f"{q(force[np.argmax(rate)], 'A')} as the force rate rises from {q(rate.min(), 'A')}/s to "
        f"{q(rate.max(), 'A')}/s (F_s = {q(f.static_a, 'A')}, F_c = {q(f.coulomb_a, 'A')}); (d) stick–slip "
        f"with the velocity peaking at {q(np.max(np.abs(stick.velocity_m_s)), 'm')}/s"))


def lugre_residual_figure(rows):
    """What the Coulomb FF leaves on a LuGre table, against amplitude: distortion left and FF*.

    Parameters
    ----------
    rows : list of dict
        From ``shaketable_lab.studies.real_table.lugre_sweep``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax1, ax2) = new_figure(1, 2, figsize=(9.6, 4.0))
    freqs = sorted({r["f0 (Hz)"] for r in rows})
    for n, f0 in enumerate(freqs):
        sel = [r for r in rows if r["f0 (Hz)"] == f0]
        A = np.array([r["A (mm)"] for r in sel])
        ax1.plot(A, [r["distortion left at FF* (%)"] for r in sel], label=f"f0 = {f0:g} Hz",
                 **_style(n))
        ax2.plot(A, [r["FF* (A)"] for r in sel], label=f"f0 = {f0:g} Hz", **_style(n))
    A_all = np.array(sorted({r["A (mm)"] for r in rows}))
    first = [r for r in rows if r["f0 (Hz)"] == freqs[0]]
    anchor = first[-1]["distortion left at FF* (%)"] * np.sqrt(first[-1]["A (mm)"])
    ax1.plot(A_all, anchor / np.sqrt(A_all), color=COLORS["noise"], ls=":", label="slope −1/2")
    from matplotlib.ticker import FuncFormatter, NullFormatter

    ax1.set_xscale("log")
    ax1.set_yscale("log")
    ax1.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax1.yaxis.set_minor_formatter(NullFormatter())
    ax1.set_yticks([1, 2, 3, 5, 10, 20])
    ax1.set_xlabel("reference amplitude A, mm")
    ax1.set_ylabel("harmonic distortion left at FF*, %")
    ax1.set_title("(a) what the sign-based FF cannot cancel")
    ax1.legend(loc="upper right")
    ax2.axhline(2.0, color=COLORS["noise"], ls=":", lw=1.0, label="F_c (the Coulomb prediction)")
    ax2.set_xscale("log")
    for ax in (ax1, ax2):
        ax.set_xticks(A_all)
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.xaxis.set_minor_formatter(NullFormatter())
    ax2.set_xlabel("reference amplitude A, mm")
    ax2.set_ylabel("tuned FF*, A")
    ax2.set_title("(b) the tuned gain")
    ax2.legend(loc="upper right")
    parts = []
    for f0 in freqs:
        sel = [r for r in rows if r["f0 (Hz)"] == f0]
        parts.append(f"at {q(f0, 'Hz')} the distortion left is "
                     f"{span([r['distortion left at FF* (%)'] for r in sel], '%')} and FF* "
                     f"{span([r['FF* (A)'] for r in sel], 'A')}")
    return set_alt_text(fig, (f"What a Coulomb FF leaves on a LuGre table for amplitudes from "
                              f"{q(1e-3 * A_all.min(), 'm')} to {q(1e-3 * A_all.max(), 'm')}: " + clauses(parts)))


def residual_spectra_figure(k, spectra: dict):
    """Relative harmonics :math:`|Y_k|/|Y_1|` left at FF*, one line per case, log scale.

    Parameters
    ----------
    k : array_like
        Harmonic numbers (e.g. 2…10).
    spectra : dict of str to array_like
        Case label → relative amplitudes (dimensionless); zeros are not drawn.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(8.6, 4.6))
    k = np.asarray(k)
    for n, (label, vals) in enumerate(spectra.items()):
        vals = np.asarray(vals, dtype=float)
        ok = vals > 0
        ax.plot(k[ok], vals[ok], label=label, ms=5, lw=1.2, **_style(n))
    ax.set_yscale("log")
    ax.set_xticks(k)
    ax.set_xlabel("harmonic number k")
    ax.set_ylabel("|Y_k| / |Y_1| at FF*, dimensionless")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False, fontsize=8)
    parts = []
    for label, vals in spectra.items():
        vals = np.asarray(vals, dtype=float)
        j = int(np.argmax(vals))
        parts.append(f"{label} largest {num(vals[j])} at k = {int(k[j])}")
    return set_alt_text(fig, (f"Relative harmonics |Y_k|/|Y_1| left at FF* for k = {int(k.min())} to "
                              f"{int(k.max())}, log scale: " + clauses(parts)))


def mystery_record_figure(record, *, seconds: float = 2.0):
    """One experiment on a mystery table: reference, measured position and current.

    Parameters
    ----------
    record : Record
        From :meth:`shaketable_lab.simulation.mystery.MysteryTable.run` (columns t, r, y, i).
    seconds : float
        How much of the record to show, s.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax1, ax2) = new_figure(2, 1, figsize=(8.0, 4.8), sharex=True)
    t = record.column("t")
    n = min(t.size, int(round(seconds * record.fs_hz)))
    ax1.plot(t[:n], 1e3 * record.column("r")[:n], color=COLORS["reference"], ls="--", label="reference r")
    ax1.plot(t[:n], 1e3 * record.column("y")[:n], color=COLORS["compensated"], label="measured y")
    ax1.set_ylabel("position, mm")
    ax1.legend(loc="lower left")
    ax2.plot(t[:n], record.column("i")[:n], color=COLORS["uncompensated"], lw=0.8)
    ax2.set_xlabel("time, s")
    ax2.set_ylabel("current i, A")
    r, y, i = (np.asarray(record.column(c)[:n], dtype=float) for c in ("r", "y", "i"))
    return set_alt_text(fig, (
        f"The first {q(t[n - 1] - t[0], 's')} of a mystery-table record: the reference peaks at "
        f"{q(np.max(np.abs(r)), 'm')}, the measured position at {q(np.max(np.abs(y)), 'm')} (largest "
        f"difference {q(np.max(np.abs(r - y)), 'm')}), and the current spans {span(i, 'A')}"))
