"""Figures of the model and controller-design chapters (2 and 3).

Pole–zero maps in the s-plane, closed-loop magnitude with its peak marked,
z-plane poles against the unit circle, the spectral radius of the sampled
loop against the sample rate, the noise current against the derivative
filter's cutoff, and the friction-caused position error of two plants.
Like the rest of :mod:`shaketable_lab.figures`, nothing here computes a
result: every function draws what the library computed.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab.figures._text import clauses, num, q
from shaketable_lab.figures.style import COLORS, new_figure, set_alt_text
from shaketable_lab.result_table import format_number

__all__ = ["friction_error_figure", "pole_zero_figure", "magnitude_peak_figure",
           "z_plane_figure", "spectral_radius_figure", "noise_current_figure",
           "step_comparison_figure"]

_STYLES = [
    (COLORS["compensated"], "-"),
    (COLORS["uncompensated"], "--"),
    (COLORS["acceleration"], "-."),
    (COLORS["highlight"], ":"),
    (COLORS["reference"], (0, (5, 1, 1, 1, 1, 1))),
    (COLORS["noise"], (0, (1, 1))),
]
_MARKERS = ["x", "+", "^", "s", "D", "v"]


def _style(n: int):
    return _STYLES[n % len(_STYLES)]


def _poles_phrase(p) -> str:
    """Complex poles listed once per conjugate pair, rad/s or dimensionless."""
    p = np.asarray(p, dtype=complex)
    shown = [z for z in p if z.imag >= 0]
    return ", ".join(format_number(complex(z.real, z.imag), 3).replace(" + 0j", "")
                     .replace("+ ", "± ") for z in shown)


def friction_error_figure(curves, *, title: str = "position error caused by friction"):
    """Position error against time, one line per ``(label, t_s, error_m)``.

    Parameters
    ----------
    curves : sequence of (str, array_like, array_like)
        Label, time in s, error in m.
    title : str
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7, 3.6))
    for n, (label, t, err) in enumerate(curves):
        color, ls = _style(n)
        ax.plot(np.asarray(t), 1e3 * np.asarray(err), color=color, ls=ls, label=label)
    ax.axhline(0.0, color="#888888", lw=0.8)
    ax.set_xlabel("time t, s")
    ax.set_ylabel("error, mm")
    ax.set_title(title)
    ax.legend(loc="best")
    parts = [f"{label} peaks at {q(np.max(np.abs(np.asarray(err))), 'm')}" for label, _, err in curves]
    t_all = np.concatenate([np.asarray(t, dtype=float) for _, t, _ in curves])
    return set_alt_text(fig, (f"Position error caused by friction over {q(t_all.max() - t_all.min(), 's')}: "
                              + clauses(parts)))


def pole_zero_figure(systems):
    """Poles (crosses) and zeros (circles) in the s-plane, one colour per system.

    Parameters
    ----------
    systems : sequence of (str, control.TransferFunction)
        Continuous-time systems.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(6.4, 4.2))
    for n, (label, sys) in enumerate(systems):
        color, _ = _style(n)
        p, z = np.asarray(sys.poles()), np.asarray(sys.zeros())
        ax.plot(p.real, p.imag, ls="none", marker=_MARKERS[n % len(_MARKERS)], ms=10, mew=2,
                color=color, label=f"{label}: poles")
        if z.size:
            ax.plot(z.real, z.imag, ls="none", marker="o", ms=10, mfc="none", mew=2, color=color,
                    label=f"{label}: zero")
    ax.axhline(0.0, color="#888888", lw=0.8)
    ax.axvline(0.0, color="#888888", lw=0.8)
    lo, hi = ax.get_xlim()
    ax.set_xlim(lo * 1.15, max(hi, 0.25 * abs(lo)))
    ax.set_xlabel("real part of s, rad/s")
    ax.set_ylabel("imaginary part of s, rad/s")
    lo, hi = ax.get_ylim()
    ax.set_ylim(1.2 * lo, 1.2 * hi)
    ax.set_title("s-plane: placed poles and the zero of K_D s + K_P")
    ax.legend(loc="lower right")
    parts = []
    for label, sys in systems:
        part = f"{label} has poles at {_poles_phrase(sys.poles())} rad/s"
        z = np.asarray(sys.zeros())
        if z.size:
            part += f" and a zero at {_poles_phrase(z)} rad/s"
        parts.append(part)
    return set_alt_text(fig, "Poles and zeros in the s-plane: " + clauses(parts))


def magnitude_peak_figure(systems, peaks=(), f_hz=None):
    """Magnitude of transfer functions in dB against frequency, with marked peaks.

    Parameters
    ----------
    systems : sequence of (str, control.TransferFunction)
        Continuous systems, or discrete ones (evaluated on the unit circle).
    peaks : sequence of (str, ResonancePeak)
        Peaks to mark (:func:`shaketable_lab.model.control_design.closed_loop_peak`).
    f_hz : array_like or None
        Frequencies, Hz (default 0.1 Hz to 300 Hz).

    Returns
    -------
    matplotlib.figure.Figure
    """
    f_hz = np.logspace(-1, np.log10(300.0), 600) if f_hz is None else np.asarray(f_hz)
    fig, ax = new_figure(figsize=(7, 3.8))
    for n, (label, sys) in enumerate(systems):
        color, ls = _style(n)
        dt = sys.dt if sys.isdtime(strict=True) else None
        s = np.exp(2j * np.pi * f_hz * dt) if dt else 2j * np.pi * f_hz
        ax.semilogx(f_hz, 20 * np.log10(np.abs(np.asarray(sys(s), dtype=complex))), color=color,
                    ls=ls, label=label)
    for n, (label, peak) in enumerate(peaks):
        ax.plot([peak.f_hz], [peak.magnitude_db], "o", color=COLORS["highlight"], ms=7)
        ax.annotate(f"{label}: {peak.magnitude_db:+.2f} dB at {peak.f_hz:.1f} Hz",
                    (peak.f_hz, peak.magnitude_db), xytext=(-200, -60 - 16 * n),
                    textcoords="offset points", arrowprops={"arrowstyle": "->", "lw": 0.8},
                    fontsize=9)
    ax.axhline(0.0, color="#888888", lw=0.8)
    ax.set_ylim(-25, 5)
    ax.set_xlabel("frequency f, Hz")
    ax.set_ylabel("|X/R|, dB")
    ax.set_title("closed-loop magnitude")
    ax.legend(loc="lower left")
    if peaks:
        parts = [f"{label} peaks at {num(peak.magnitude_db)} dB at {q(peak.f_hz, 'Hz')}" for label, peak in peaks]
    else:
        parts = []
        for label, sys in systems:
            dt = sys.dt if sys.isdtime(strict=True) else None
            s = np.exp(2j * np.pi * f_hz * dt) if dt else 2j * np.pi * f_hz
            mag = 20 * np.log10(np.abs(np.asarray(sys(s), dtype=complex)))
            parts.append(f"{label} reaches at most {num(mag.max())} dB, at {q(f_hz[np.argmax(mag)], 'Hz')}")
    return set_alt_text(fig, (f"Closed-loop magnitude |X/R| of {len(systems)} systems from {q(f_hz.min(), 'Hz')} "
                              f"to {q(f_hz.max(), 'Hz')}: " + clauses(parts)))


def z_plane_figure(pole_sets):
    """Poles in the z-plane against the unit circle, one marker per labelled set.

    Parameters
    ----------
    pole_sets : sequence of (str, array_like)
        Label and complex poles.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(6.4, 5.4))
    th = np.linspace(0, 2 * np.pi, 721)
    ax.plot(np.cos(th), np.sin(th), color="#888888", lw=1.0, label="unit circle |z| = 1")
    reach = 1.05
    for n, (label, poles) in enumerate(pole_sets):
        color, _ = _style(n)
        p = np.asarray(poles, dtype=complex)
        reach = max(reach, 1.08 * float(np.abs(p).max()))
        ax.plot(p.real, p.imag, ls="none", marker=_MARKERS[n % len(_MARKERS)], ms=9, mew=2,
                color=color, label=label)
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="#bbbbbb", lw=0.6)
    ax.axvline(0.0, color="#bbbbbb", lw=0.6)
    ax.set_xlabel("real part of z (dimensionless)")
    ax.set_ylabel("imaginary part of z (dimensionless)")
    ax.set_title("z-plane poles of the sampled PD loop")
    ax.legend(loc="lower left", fontsize=8)
    parts = []
    for label, poles in pole_sets:
        r = float(np.abs(np.asarray(poles, dtype=complex)).max())
        parts.append(f"{label}: largest |z| = {format_number(r, 5)}, "
                     + ("inside the unit circle (stable)" if r < 1 else "outside the unit circle (unstable)"))
    return set_alt_text(fig, "Poles of the sampled loop in the z-plane against the unit circle; "
                             + clauses(parts))


def spectral_radius_figure(curves, limits=()):
    """Largest pole modulus of the sampled loop against the sample rate.

    Parameters
    ----------
    curves : sequence of (str, array_like, array_like)
        Label, sample rates in Hz, and the largest :math:`|z|` at each rate.
    limits : sequence of (str, float)
        Stability limits to mark, Hz, drawn as vertical dotted lines.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7, 3.6))
    for n, (label, fs_hz, r) in enumerate(curves):
        color, ls = _style(n)
        ax.semilogx(np.asarray(fs_hz), np.asarray(r), color=color, ls=ls, label=label)
    ax.axhline(1.0, color="#888888", lw=1.0)
    for n, (label, f) in enumerate(limits):
        ax.axvline(f, color=_style(n)[0], lw=1.0, ls=":", label=label)
    ax.set_xlabel("sample rate f_s, Hz")
    ax.set_ylabel("largest |z| (dimensionless)")
    ax.set_title("spectral radius of the sampled loop (stable below |z| = 1)")
    ax.legend(loc="upper right")
    parts = []
    for label, fs_hz, r in curves:
        fs_hz, r = np.asarray(fs_hz, dtype=float), np.asarray(r, dtype=float)
        order = np.argsort(fs_hz)
        fs_hz, r = fs_hz[order], r[order]
        unstable = np.nonzero(r >= 1.0)[0]
        if unstable.size == 0:
            parts.append(f"{label} stays below 1 (largest {format_number(r.max(), 4)})")
        elif unstable[-1] == r.size - 1:
            parts.append(f"{label} stays at or above 1 up to {q(fs_hz[-1], 'Hz')}")
        else:
            parts.append(f"{label} is below 1 from {q(fs_hz[unstable[-1] + 1], 'Hz')} up")
    parts += [f"{label} is marked at {q(f, 'Hz', 4)}" for label, f in limits]
    return set_alt_text(fig, (f"Largest pole modulus |z| of the sampled loop against the sample rate from "
                              f"{q(min(np.min(c[1]) for c in curves), 'Hz')} to "
                              f"{q(max(np.max(c[1]) for c in curves), 'Hz')}: " + clauses(parts)))


def noise_current_figure(curves, *, unfiltered=(), limits=(), marks=()):
    """RMS noise current against the derivative filter's cutoff (log–log).

    Parameters
    ----------
    curves : sequence of (str, array_like, array_like)
        Label, cutoffs in Hz and RMS current in A; a label containing
        "simulated" is drawn as markers, the others as lines.
    unfiltered : sequence of (str, float)
        Levels without a filter, A, drawn as horizontal dashed lines.
    limits : sequence of (str, float)
        Current limits or budgets, A, drawn as horizontal dotted lines.
    marks : sequence of (str, float)
        Cutoffs to mark, Hz, drawn as vertical dash-dotted lines.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7, 4.0))
    for n, (label, fc, rms) in enumerate(curves):
        color, ls = _style(n)
        if "simulated" in label:
            ax.loglog(np.asarray(fc, dtype=float), np.asarray(rms), ls="none", marker="o",
                      mfc="none", ms=8, mew=1.5, color=color, label=label)
        else:
            ax.loglog(np.asarray(fc, dtype=float), np.asarray(rms), color=color, ls=ls,
                      label=label)
    for label, level in unfiltered:
        ax.axhline(level, color=COLORS["uncompensated"], ls="--", lw=1.2, label=label)
    for label, level in limits:
        ax.axhline(level, color=COLORS["highlight"], ls=":", lw=1.5, label=label)
    for label, f in marks:
        ax.axvline(f, color=COLORS["acceleration"], ls="-.", lw=1.2, label=label)
    ax.set_xlabel("derivative filter cutoff f_c, Hz")
    ax.set_ylabel("RMS noise current, A")
    ax.set_title("sensor noise through the D term")
    ax.legend(loc="lower right", fontsize=8)
    parts = []
    for label, fc, rms in curves:
        fc, rms = np.asarray(fc, dtype=float), np.asarray(rms, dtype=float)
        lo, hi = int(np.argmin(fc)), int(np.argmax(fc))
        parts.append(f"{label}: {q(rms[lo], 'A')} at {q(fc[lo], 'Hz')} and {q(rms[hi], 'A')} at {q(fc[hi], 'Hz')}")
    parts += [f"{label}: {q(level, 'A')}" for label, level in tuple(unfiltered) + tuple(limits)]
    parts += [f"{label} cutoff {q(f, 'Hz')}" for label, f in marks]
    return set_alt_text(fig, "RMS noise current against the derivative filter's cutoff, log–log; "
                             + clauses(parts))


def step_comparison_figure(responses, *, marker_every_s: float = 0.004):
    """Step responses, one per ``(label, t_s, x)``, in distinct styles.

    A label containing "simulator" is drawn as markers (one every
    ``marker_every_s``) so that a simulated response lying on a computed
    one stays visible.

    Parameters
    ----------
    responses : sequence of (str, array_like, array_like)
        Label, time in s, position in m for a 1 m step.
    marker_every_s : float
        Spacing of the simulator's markers, s.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7, 3.8))
    for n, (label, t, x) in enumerate(responses):
        t, x = np.asarray(t), np.asarray(x)
        color, ls = _style(n)
        if "simulator" in label:
            step = max(1, int(round(marker_every_s / max(t[1] - t[0], 1e-12))))
            ax.plot(1e3 * t[::step], x[::step], ls="none", marker="o", mfc="none", ms=6,
                    color=color, label=label)
        else:
            ax.plot(1e3 * t, x, color=color, ls=ls, label=label)
    ax.axhline(1.0, color="#888888", lw=0.8)
    ax.set_xlabel("time t, ms")
    ax.set_ylabel("position x for a 1 m step, m")
    ax.set_title("step responses")
    ax.legend(loc="lower right")
    parts = []
    for label, t, x in responses:
        parts.append(_step_phrase(label, t, x))
    return set_alt_text(fig, "Step responses to a 1 m step: " + clauses(parts))


def _step_phrase(label, t, x) -> str:
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    j = int(np.argmax(x))
    if x[j] <= 1.0:
        return f"{label} rises to {format_number(x[j], 4)} m by {q(t[j], 's')} without overshoot"
    return (f"{label} peaks at {format_number(x[j], 4)} m ({num(100 * (x[j] - 1.0))} % overshoot) "
            f"at {q(t[j], 's')}")
