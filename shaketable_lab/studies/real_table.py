"""Chapter 13's studies: one effect of a real table at a time in the paper's loop.

The studies put one effect of a real table at a time into the paper's loop
(:data:`~shaketable_lab.model.tables.SHAKE_TABLE_II`: its encoder, its 15 A amplifier, a
computation delay, LuGre friction) and report what each does to the harmonics, to the HOSIDF
cost J (Eq. 7) and to the tuned FF*.  Each is cached, so the chapter, its exercises' hidden
checks and the worked solutions share one computation.  The mystery-table lab
(:func:`bracket_search`, :func:`hidden_optimum`) is the worked solution of exercise 13.9.
Imported as ``shaketable_lab.studies.real_table`` (its names are not re-exported by
:mod:`shaketable_lab.studies`: they are the chapter's).  The module is one chapter's studies,
kept in one file (about 650 lines) so that the chapter imports one module and each study sits
beside the ones it builds on.
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import lru_cache

import numpy as np

from shaketable_lab import theory
from shaketable_lab.friction import LuGre, NoFriction
from shaketable_lab.hosidf import analyze_harmonics, analyze_simulation, closed_loop_noise_floor
from shaketable_lab.model.control_design import (PAPER_GAINS, PDGains,
                                                 derivative_filter_coefficient, noise_current_rms)
from shaketable_lab.model.sampled_loop import largest_stable_delay, sampled_pair_damping
from shaketable_lab.model.tables import SHAKE_TABLE_II, STANDARD_GRAVITY_M_S2
from shaketable_lab.simulation import simulate, simulate_batch
from shaketable_lab.simulation.mystery import MysteryTable
from shaketable_lab.tuning import hosidf_cost, tune_feedforward

__all__ = ["PRESET", "AMPLITUDE_M", "EDGE", "MYSTERY_SEED", "FILTER_TARGET_A", "preset_rows",
           "envelope", "start_kick", "peak_current_rows", "quantisation_floor",
           "derivative_filter_rows", "filter_cutoff_for_kick", "jitter_traces", "clipping_study",
           "delay_margin_estimate", "delay_rows", "breakaway_estimate", "lugre_sweep", "residual_slopes",
           "effects_rows", "mystery_table", "experiment_cost", "bracket_search",
           "solve_mystery", "hidden_optimum"]


PRESET = SHAKE_TABLE_II
"""The chapter's table."""


AMPLITUDE_M = 0.05
"""The chapter's test amplitude, m (the paper's 10 cm exceeds the ±76.2 mm stroke)."""


EDGE = {"f0_hz": 4.0, "amplitude_m": 0.038}
"""A point at the edge of the envelope: 2.45 g, just inside the acceleration and current lines."""


MYSTERY_SEED = 13
"""The mystery table of the chapter's lab."""


FILTER_TARGET_A = 0.1
"""Largest current kick per encoder count the chapter's derivative filter allows, A."""


_F_C = 2.0


_FS = 10_000.0


_TUNE = dict(ff_max=6.0, coarse_points=13, refine_levels=2, refine_points=11)


def _q() -> float:
    return PRESET.encoder_resolution_m


def preset_rows() -> list[dict]:
    """The preset's constants with units and sources (rows for ``markdown_table``)."""
    p, lim = PRESET.plant, PRESET.limits
    manual = "maker's manual"
    rows = [
        ("total moving mass M_t", p.total_mass_kg, "kg", "stage + the paper's load"),
        ("bare stage", PRESET.stage_mass_kg, "kg", manual),
        ("load", p.load_mass_kg, "kg", "the paper, Section 5"),
        ("lead-screw pitch P_b", 1e3 * p.screw_pitch_m_per_rev, "mm/rev", manual),
        ("torque constant K_t", p.torque_constant_nm_per_a, "N·m/A", manual),
        ("open-loop gain K_f = M_t P_b / K_t", p.K_f, "A·s²/m", "Eq. 10"),
        ("encoder", PRESET.encoder_counts_per_rev, "counts/rev", manual + " (2048 lines × 4)"),
        ("encoder resolution q = P_b/8192", 1e6 * PRESET.encoder_resolution_m, "µm", "computed"),
        ("stroke", 1e3 * lim.stroke_m, "± mm", manual),
        ("acceleration limit", lim.acceleration_m_s2 / STANDARD_GRAVITY_M_S2, "g", manual),
        ("amplifier current limit", lim.current_a, "A", manual),
        ("velocity limit", "none", "", "no published value found: not checked"),
    ]
    return [{"quantity": q, "value": (round(v, 4) if isinstance(v, float) else v), "unit": u,
             "source": s} for q, v, u, s in rows]


def envelope(f_hz, *, coulomb_a: float = _F_C, gains: PDGains = PAPER_GAINS) -> dict:
    """The largest amplitude, m, each limit of the preset allows at each frequency.

    ``stroke``: A <= stroke; ``acceleration``: A ω² <= 2.5 g; ``current``:
    K_f A ω² + F_c <= i_max (the current of an ideally compensated table at a
    reversal); ``kick``: K_D A ω <= i_max (above it the D term's first sample
    is clipped — not a limit of the table, a transient the amplifier clips);
    ``safe``: the smallest of the first three.

    Parameters
    ----------
    f_hz : array_like
        Frequencies, Hz.
    coulomb_a : float
        Coulomb level F_c, A.
    gains : PDGains
        The loop's gains (K_f and K_D).
    """
    f = np.asarray(f_hz, dtype=float)
    w = 2.0 * np.pi * f
    lim = PRESET.limits
    out = {"f_hz": f,
           "stroke": np.full_like(f, lim.stroke_m),
           "acceleration": lim.acceleration_m_s2 / w**2,
           "current": (lim.current_a - coulomb_a) / (gains.K_f * w**2),
           "kick": lim.current_a / (gains.K_D * w)}
    out["safe"] = np.minimum.reduce([out["stroke"], out["acceleration"], out["current"]])
    return out


@lru_cache(maxsize=1)
def start_kick(amplitude_m: float = AMPLITUDE_M, f0_hz: float = 1.0, ff_gain: float = _F_C) -> dict:
    """The D term's kick at the start of a sine: predicted and simulated, with and without 15 A.

    Returns the first 25 ms of the current of both runs and the predicted
    first-sample current :math:`(K_P + K_D f_s) A \\sin(\\omega_0/f_s) + FF`.

    Parameters
    ----------
    amplitude_m : float
        Reference amplitude, m.
    f0_hz : float
        Reference frequency, Hz.
    ff_gain : float
        Feedforward gain, A.
    """
    g = PAPER_GAINS
    opts = dict(ff_gain=ff_gain, amplitude_m=amplitude_m, f0_hz=f0_hz, periods=2)
    free = simulate(**opts)
    limited = simulate(current_limit_a=PRESET.current_limit_a, **opts)
    n = int(0.025 * _FS)
    predicted = (g.K_P + g.K_D * _FS) * amplitude_m * math.sin(2 * math.pi * f0_hz / _FS) + ff_gain
    return {"t_s": free.t[:n], "free_a": free.i[:n], "limited_a": limited.i[:n],
            "predicted_a": predicted, "approx_a": g.K_D * amplitude_m * 2 * math.pi * f0_hz,
            "simulated_a": float(free.i[1]), "limited_first_a": float(limited.i[1]),
            "clipped_fraction": limited.current_clipped_fraction,
            "clipped_samples": int(round(limited.current_clipped_fraction * limited.t.size))}


@lru_cache(maxsize=1)
def peak_current_rows(points=((1.0, AMPLITUDE_M), (2.0, 0.05), (4.0, 0.038))) -> list[dict]:
    """Peak current after the first period against K_f A ω² + F_c (no current limit, Coulomb 2 A).

    Parameters
    ----------
    points : sequence of (float, float)
        ``(f0_hz, amplitude_m)`` pairs.
    """
    rows = []
    for f0, A in points:
        b = simulate_batch([0.0, _F_C], amplitude_m=A, f0_hz=f0, periods=3, store=("i",))
        P = int(round(_FS / f0))
        peaks = np.abs(b.i[:, P:]).max(axis=1)
        pred = PAPER_GAINS.K_f * A * (2 * math.pi * f0) ** 2 + _F_C
        rows.append({"f0 (Hz)": f0, "A (mm)": 1e3 * A, "K_f A ω² + F_c (A)": round(pred, 3),
                     "peak, FF = F_c (A)": round(float(peaks[1]), 3),
                     "difference (%)": round(100 * (peaks[1] / pred - 1), 2),
                     "peak, FF = 0 (A)": round(float(peaks[0]), 3)})
    return rows


@lru_cache(maxsize=1)
def quantisation_floor(harmonics: int = 10) -> dict:
    """The harmonic floor of the encoder, measured and predicted (5 cm, 1 Hz, 10 periods).

    Friction-free loop (the floor alone): σ of Eq. 4 with the encoder only,
    with one count of uniform noise only, and with both, against the linear
    loop's prediction for uniform noise of the same variance
    (quantisation as noise of variance q²/12, i.e. amplitude q/2).  Also the
    RMS of y − x (the quantisation error in time) and, for scale, the odd
    harmonics of the Coulomb table at FF = 0 and the Coulomb table's floor
    at FF = F_c with the encoder and one count of noise.

    Parameters
    ----------
    harmonics : int
        Highest harmonic K.
    """
    q = _q()
    base = dict(amplitude_m=AMPLITUDE_M, periods=10)
    out = {"k": np.arange(2, harmonics + 1)}
    cases = {"encoder": dict(encoder_resolution_m=q), "noise": dict(noise_m=q),
             "both": dict(encoder_resolution_m=q, noise_m=q)}
    for name, opts in cases.items():
        run = simulate(friction=NoFriction(), **base, **opts)
        a = analyze_simulation(run, harmonics=harmonics)
        out[name + "_sigma_m"] = np.sqrt(a.variance[2:])
        out[name + "_amplitude_m"] = a.amplitude[2:]
        if name == "encoder":
            out["rms_error_m"] = float(np.std((run.y - run.x)[10_000:]))
            out["n_periods"] = a.n_periods
    out["predicted_encoder_m"] = closed_loop_noise_floor(harmonics, noise_m=q / 2).eq4_sigma_m[2:]
    out["predicted_both_m"] = closed_loop_noise_floor(
        harmonics, noise_m=math.sqrt(q**2 + q**2 / 4)).eq4_sigma_m[2:]
    coulomb0 = analyze_simulation(simulate(**base, encoder_resolution_m=q), harmonics=harmonics)
    out["coulomb_ff0_m"] = coulomb0.amplitude[2:]
    at_fc = analyze_simulation(simulate(ff_gain=_F_C, **base, encoder_resolution_m=q, noise_m=q),
                               harmonics=harmonics)
    out["coulomb_fc_sigma_m"] = np.sqrt(at_fc.variance[2:])
    out["fundamental_m"] = float(coulomb0.amplitude[1])
    out["q_over_sqrt12_m"] = q / math.sqrt(12.0)
    out["dY3_dFF_m_per_a"] = float(theory.predicted_harmonics(coulomb_a=1.0, harmonics=3)[3])
    return out


def filter_cutoff_for_kick(kick_a: float = FILTER_TARGET_A, gains: PDGains = PAPER_GAINS,
                           fs_hz: float = _FS) -> float:
    """The cutoff, Hz, at which one encoder count moves the filtered D term by ``kick_a``.

    One count steps the error by q; the filtered derivative jumps by
    (1 − α) q f_s, so the current by K_D (1 − α) q f_s with α = exp(−2π f_c/f_s):
    f_c = −(f_s/2π) ln(1 − kick/(K_D q f_s)).

    Parameters
    ----------
    kick_a : float
        Allowed current jump per count, A (below K_D q f_s).
    gains : PDGains
        The loop's gains.
    fs_hz : float
        Sample rate, Hz.
    """
    full = gains.K_D * _q() * fs_hz
    return -fs_hz / (2 * math.pi) * math.log(1.0 - kick_a / full)


@lru_cache(maxsize=1)
def derivative_filter_rows(cutoffs_hz=(None, 1000.0, 500.0, 200.0, "design", 100.0)) -> list[dict]:
    """Per cutoff: the kick per count (formula and simulated peak), the RMS jitter, the loop's price.

    The jitter is the current of the quantised run minus that of the same run
    with an ideal sensor (Coulomb 2 A, FF = 2 A, 5 cm, 1 Hz, noise-free),
    after the first period; its RMS is compared with the closed form for
    uniform noise of variance q²/12
    (:func:`~shaketable_lab.model.control_design.noise_current_rms` at a = q/2).
    ``"design"`` is :func:`filter_cutoff_for_kick`.

    Parameters
    ----------
    cutoffs_hz : sequence of (float, None or "design")
        Cutoffs, Hz (``None``: unfiltered).
    """
    q = _q()
    rows = []
    for fc in cutoffs_hz:
        fc = filter_cutoff_for_kick() if fc == "design" else fc
        opts = dict(ff_gain=_F_C, amplitude_m=AMPLITUDE_M, periods=3, derivative_cutoff_hz=fc)
        quantised = simulate(encoder_resolution_m=q, **opts)
        jitter = (quantised.i - simulate(**opts).i)[10_000:]
        alpha = derivative_filter_coefficient(_FS, fc)
        zeta, f_n = sampled_pair_damping(PAPER_GAINS, _FS, fc)
        rms_pred = noise_current_rms(q / 2, derivative_cutoff_hz=fc)
        rows.append({"cutoff (Hz)": "none" if fc is None else round(fc, 1),
                     "kick per count K_D(1−α)q f_s (A)": round(PAPER_GAINS.K_D * (1 - alpha) * q * _FS, 4),
                     "largest jitter (A)": round(float(np.abs(jitter).max()), 4),
                     "RMS jitter (A)": round(float(jitter.std()), 4),
                     "RMS, q²/12 model (A)": round(rms_pred, 4),
                     "model error (%)": round(100 * (rms_pred / jitter.std() - 1), 2),
                     "pair ζ": round(zeta, 3), "pair f_n (Hz)": round(f_n, 2),
                     "largest stable delay (samples)": largest_stable_delay(derivative_cutoff_hz=fc),
                     "RMS tracking error (µm)": round(1e6 * quantised.metrics().rms_error_m, 2)})
    return rows


@lru_cache(maxsize=1)
def jitter_traces(cutoffs_hz=(None, "design"), start_s: float = 1.235, stop_s: float = 1.265) -> dict:
    """The current the encoder's counts make (quantised run minus ideal sensor) near a reversal.

    Coulomb 2 A, FF = 2 A, 5 cm, 1 Hz, noise-free; ``"design"`` is
    :func:`filter_cutoff_for_kick`.  Returns ``t_s`` and, per cutoff, the trace.

    Parameters
    ----------
    cutoffs_hz : sequence of (float, None or "design")
        Cutoffs, Hz (``None``: unfiltered).
    start_s, stop_s : float
        The window returned, s.
    """
    q = _q()
    out = {}
    for fc in cutoffs_hz:
        fc = filter_cutoff_for_kick() if fc == "design" else fc
        opts = dict(ff_gain=_F_C, amplitude_m=AMPLITUDE_M, periods=2, derivative_cutoff_hz=fc)
        quantised, ideal = simulate(encoder_resolution_m=q, **opts), simulate(**opts)
        keep = (quantised.t >= start_s) & (quantised.t < stop_s)
        out["t_s"] = quantised.t[keep]
        out[fc] = (quantised.i - ideal.i)[keep]
    return out


@lru_cache(maxsize=1)
def clipping_study(ff_step: float = 0.25, ff_max: float = 5.0, periods: int = 12) -> dict:
    """J(FF) at the envelope's edge (:data:`EDGE`), with and without the 15 A limit (Coulomb 2 A).

    The limited runs are analysed twice: skipping one period (the paper's
    choice) and skipping three.  Also: the fraction of each period's samples
    clipped at FF = F_c, and the tuned FF* of the limited table for both skips.

    Parameters
    ----------
    ff_step, ff_max : float
        The FF grid 0, ff_step, …, ff_max, A.
    periods : int
        Periods simulated.
    """
    ffs = np.round(np.arange(0.0, ff_max + 1e-9, ff_step), 6)
    out = {"ff": ffs, "periods": periods, **EDGE}
    P = int(round(_FS / EDGE["f0_hz"]))
    for name, lim, skip in (("free", None, 1), ("limited", PRESET.current_limit_a, 1),
                            ("limited_skip3", PRESET.current_limit_a, 3)):
        b = simulate_batch(ffs, periods=periods, current_limit_a=lim, store=("y", "i"), **EDGE)
        a = analyze_simulation(b, skip_periods=skip)
        out[name] = {"paper": hosidf_cost(a), "sum": hosidf_cost(a, method="sum"),
                     "n_significant": a.significant[:, 2:].sum(axis=1),
                     "snr3": a.snr[:, 3], "y3_rel": a.amplitude[:, 3] / a.amplitude[:, 1],
                     "clipped": b.current_clipped_fraction,
                     "clipped_steady": np.mean(np.abs(b.i[:, 3 * P:]) >= lim * (1 - 1e-12), axis=1)
                     if lim else np.zeros(ffs.size)}
        if lim:
            j = int(np.argmin(np.abs(ffs - _F_C)))
            out["clipped_per_period"] = np.mean(
                np.abs(b.i[j].reshape(periods, P)) >= lim * (1 - 1e-12), axis=1)
            res = tune_feedforward(periods=periods, current_limit_a=lim, skip_periods=skip,
                                   **_TUNE, **EDGE)
            out[name]["ff_opt"], out[name]["band"] = res.ff_opt, res.band
    return out


def delay_margin_estimate(gains: PDGains = PAPER_GAINS, fs_hz: float = _FS) -> dict:
    """Delay margin of the continuous loop L(s) = (K_D s + K_P)/(K_f s²), and its sample count.

    ω_c solves K_f² ω⁴ = K_D² ω² + K_P²; the phase margin is
    φ_m = arctan(K_D ω_c / K_P); the delay margin τ_m = φ_m/ω_c.  The
    sampled loop adds about half a sample (the hold) and, weighted by the D
    term's share of the controller at ω_c, another half (the backward
    difference).

    Parameters
    ----------
    gains : PDGains
        The loop's gains.
    fs_hz : float
        Sample rate, Hz.
    """
    Kf, KP, KD = gains.K_f, gains.K_P, gains.K_D
    wc = math.sqrt((KD**2 + math.sqrt(KD**4 + 4 * Kf**2 * KP**2)) / (2 * Kf**2))
    pm = math.atan(KD * wc / KP)
    tau = pm / wc
    d_share = (KD * wc) ** 2 / (KP**2 + (KD * wc) ** 2)
    return {"crossover_hz": wc / (2 * math.pi), "phase_margin_deg": math.degrees(pm),
            "delay_margin_s": tau, "continuous_samples": tau * fs_hz,
            "sampled_estimate_samples": tau * fs_hz - 0.5 - 0.5 * d_share,
            "exact_samples": largest_stable_delay(gains, fs_hz)}


@lru_cache(maxsize=1)
def delay_rows(delays=(0, 1, 5, 10, 20, 40)) -> list[dict]:
    """What N samples of computation delay do to FF*, J* and ``|Y_3|/|Y_1|`` (Coulomb 2 A, 5 cm, 1 Hz).

    Prediction: the delayed FF switches N samples after the stage's reversal;
    if K_f A ω² < 2F_c the stage sticks for those N samples instead of
    following the reference's acceleration, which is an impulse of
    K_f A ω² N/f_s per reversal, alternating in sign: odd harmonics
    4 K_f A ω² N f0/f_s · ``|P_s(jkω0)|``.

    Parameters
    ----------
    delays : sequence of int
        Delays N, samples.
    """
    A, f0 = AMPLITUDE_M, 1.0
    w = 2 * math.pi * f0
    Ps3 = abs(theory.process_sensitivity(3 * f0))
    rows = []
    for N in delays:
        res = tune_feedforward(amplitude_m=A, periods=6, delay_samples=N, **_TUNE)
        a = analyze_simulation(simulate(ff_gain=_F_C, amplitude_m=A, periods=6, delay_samples=N))
        sim = float(a.amplitude[3] / a.amplitude[1])
        pred = 4 * PAPER_GAINS.K_f * A * w**2 * N * f0 / _FS * Ps3 / A
        rows.append({"delay N (samples)": N, "delay (ms)": 1e3 * N / _FS, "FF* (A)": res.ff_opt,
                     "J at FF*": float(f"{res.cost_opt:.3g}"),
                     "|Y3|/|Y1| at F_c, predicted": float(f"{pred:.3g}"),
                     "|Y3|/|Y1| at F_c, simulated": float(f"{sim:.3g}"),
                     "difference (%)": (round(100 * (pred / sim - 1), 1) if N else "—")})
    return rows


def breakaway_estimate(force_rates_a_per_s, friction: LuGre | None = None) -> np.ndarray:
    """Order-of-magnitude breakaway force, A: F_s (1 − u̇/(σ0 v_s)).

    Quasi-statically the presliding displacement is x = −(F_s/σ0) ln(1 − F/F_s),
    so under a ramp the creep velocity is v = (u̇/σ0)/(1 − F/F_s); taking
    "breakaway" as the instant v reaches v_s gives the estimate.

    Parameters
    ----------
    force_rates_a_per_s : array_like
        Ramp rates, A/s.
    friction : LuGre or None
        The model (default ``LuGre()``).
    """
    f = LuGre() if friction is None else friction
    rate = np.asarray(force_rates_a_per_s, dtype=float)
    return f.static_a * (1.0 - rate / (f.bristle_stiffness_a_per_m * f.stribeck_velocity_m_s))


@lru_cache(maxsize=1)
def lugre_sweep(amplitudes_m=(0.001, 0.003, 0.01, 0.03), f0s_hz=(1.0, 4.0)) -> list[dict]:
    """The Coulomb FF on a LuGre table (F_c = 2 A, F_s = 3 A): FF*, and what it leaves.

    Noise-free, ideal sensor, 6 periods.  For each point: the tuned FF*, the
    uncompensated ``|Y_3|/|Y_1|`` (simulated, and the Coulomb formula's), the
    residual at FF* and the fraction of the harmonic distortion (k = 2…10)
    the tuned FF leaves.

    Parameters
    ----------
    amplitudes_m : sequence of float
        Reference amplitudes, m.
    f0s_hz : sequence of float
        Reference frequencies, Hz.
    """
    rows = []
    for f0 in f0s_hz:
        for A in amplitudes_m:
            opts = dict(amplitude_m=A, f0_hz=f0, periods=6, friction=LuGre())
            res = tune_feedforward(**{**_TUNE, "ff_max": 5.0, "coarse_points": 11}, **opts)
            b = simulate_batch([0.0, res.ff_opt], store=("y",), **opts)
            a = analyze_simulation(b)
            rel3 = a.amplitude[:, 3] / a.amplitude[:, 1]
            thd = hosidf_cost(a, method="distortion")
            pred = float(theory.predicted_harmonics(coulomb_a=_F_C, f0_hz=f0, harmonics=3)[3]) / A
            rows.append({"f0 (Hz)": f0, "A (mm)": 1e3 * A, "FF* (A)": round(res.ff_opt, 3),
                         "|Y3|/|Y1| FF = 0, Coulomb formula": float(f"{pred:.3g}"),
                         "|Y3|/|Y1| FF = 0, LuGre": float(f"{rel3[0]:.3g}"),
                         "|Y3|/|Y1| at FF*": float(f"{rel3[1]:.3g}"),
                         "distortion left at FF* (%)": round(100 * thd[1] / thd[0], 2)})
    return rows


def residual_slopes(rows, *, min_amplitude_mm: float = 3.0) -> dict:
    """Log–log slope of the distortion :func:`lugre_sweep` leaves at FF*, against amplitude, per f0.

    Fitted over the amplitudes >= ``min_amplitude_mm`` (below, the Stribeck
    hump moves FF* and the presliding argument alone no longer holds).

    Parameters
    ----------
    rows : list of dict
        From :func:`lugre_sweep`.
    min_amplitude_mm : float
        Smallest amplitude fitted, mm.
    """
    out = {}
    for f0 in sorted({r["f0 (Hz)"] for r in rows}):
        sel = [r for r in rows if r["f0 (Hz)"] == f0 and r["A (mm)"] >= min_amplitude_mm]
        A = np.log([r["A (mm)"] for r in sel])
        left = np.log([r["distortion left at FF* (%)"] for r in sel])
        out[f0] = float(np.polyfit(A, left, 1)[0])
    return out


@lru_cache(maxsize=1)
def effects_rows() -> tuple:
    """One effect at a time, then all of them (5 cm, 1 Hz, 6 periods): FF*, J and the residual.

    Returns ``(rows, spectra)``: table rows, and per case the relative
    harmonics ``|Y_k|/|Y_1|`` (k = 2…10) at FF*.
    """
    q = _q()
    cases = [
        ("the paper's model (Coulomb 2 A)", {}),
        ("+ encoder (1.55 µm)", dict(encoder_resolution_m=q)),
        ("+ encoder + 1 count of noise", dict(encoder_resolution_m=q, noise_m=q)),
        ("+ 15 A current limit", dict(current_limit_a=PRESET.current_limit_a)),
        ("+ 1 sample of delay", dict(delay_samples=1)),
        ("LuGre friction instead", dict(friction=LuGre())),
        ("all: Shake Table II preset, LuGre, 1 count, 1 sample, filtered D",
         dict(table=PRESET, friction=LuGre(), noise_m=q, delay_samples=1,
              derivative_cutoff_hz=filter_cutoff_for_kick())),
    ]
    rows, spectra = [], {}
    for name, opts in cases:
        opts = dict(amplitude_m=AMPLITUDE_M, periods=6, **opts)
        res = tune_feedforward(**_TUNE, **opts)
        b = simulate_batch([0.0, res.ff_opt], store=("y",), **opts)
        a = analyze_simulation(b)
        rel = a.amplitude[:, 2:] / a.amplitude[:, 1:2]
        spectra[name] = rel[1]
        rows.append({"case": name, "FF* (A)": round(res.ff_opt, 3),
                     "J at FF = 0": float(f"{res.cost_uncompensated:.3g}"),
                     "J at FF*": float(f"{res.cost_opt:.3g}"),
                     "|Y3|/|Y1| at FF*": float(f"{rel[1, 1]:.3g}"),
                     "clipped (%)": round(100 * float(b.current_clipped_fraction[1]), 3)})
    return rows, spectra


def mystery_table(seed: int = MYSTERY_SEED) -> MysteryTable:
    """The chapter's mystery table.

    Parameters
    ----------
    seed : int
        Which table (default :data:`MYSTERY_SEED`).
    """
    return MysteryTable(seed)


def experiment_cost(table: MysteryTable, ff_gain: float, *, f0_hz: float = 1.0,
                    amplitude_m: float = AMPLITUDE_M, periods: int = 10) -> dict:
    """One experiment on a mystery table, analysed as the paper does: J (Eq. 7) and the fixed-set sum.

    Runs ``table.run``, then :func:`~shaketable_lab.hosidf.analyze_harmonics`
    on the record's reference and measured position, then
    :func:`~shaketable_lab.tuning.hosidf_cost`.

    Parameters
    ----------
    table : MysteryTable
        The table.
    ff_gain : float
        Feedforward gain, A.
    f0_hz : float
        Reference frequency, Hz.
    amplitude_m : float
        Reference amplitude, m.
    periods : int
        Periods run (the first is skipped in the analysis).
    """
    rec = table.run(ff_gain=ff_gain, f0_hz=f0_hz, amplitude_m=amplitude_m, periods=periods)
    a = analyze_harmonics(rec.column("r"), rec.column("y"), fs_hz=rec.fs_hz, f0_hz=f0_hz)
    return {"FF (A)": float(ff_gain), "J (Eq. 7)": hosidf_cost(a),
            "J (sum)": hosidf_cost(a, method="sum"),
            "significant harmonics": int(a.significant[2:].sum())}


def bracket_search(table: MysteryTable, *, step: float = 1.0, ff_max: float = 10.0,
                   halvings: int = 2) -> dict:
    """Find FF* on a mystery table with few experiments: step up, bracket, halve, fit the V.

    1. From FF = 0, raise FF by ``step`` until J (Eq. 7) rises: the minimum
       is bracketed by the neighbours of the best point (the paper's Fig. 2,
       started at FF = 0).
    2. ``halvings`` times, halve the step and try both neighbours of the best point.
    3. The fixed-set cost is a V in FF (each harmonic ∝ ``|F_c − FF|``): fit
       J = s|FF − c| + b to the experiments within two final steps of the best
       point; its vertex c is the estimate.

    Parameters
    ----------
    table : MysteryTable
        The table.
    step : float
        First step of FF, A.
    ff_max : float
        Largest FF tried in the first stage, A.
    halvings : int
        Number of halvings of the step.

    Returns
    -------
    dict
        ``experiments`` (the rows of :func:`experiment_cost`, in the order run),
        ``best_grid`` (the best FF tried), ``estimate`` (the V's vertex) and
        ``n_experiments``.
    """
    runs: dict[float, dict] = {}

    def run(ff):
        ff = round(float(ff), 9)
        if ff not in runs and ff >= 0.0:
            runs[ff] = experiment_cost(table, ff)
        return runs.get(ff)

    ff = 0.0
    run(ff)
    while ff + step <= ff_max:
        ff += step
        if run(ff)["J (Eq. 7)"] > run(ff - step)["J (Eq. 7)"]:
            break

    def best():
        return min(runs, key=lambda f: runs[f]["J (Eq. 7)"])

    for _ in range(halvings):
        step /= 2.0
        b = best()
        run(b - step)
        run(b + step)
    b = best()
    near = np.array(sorted(f for f in runs if abs(f - b) <= 2 * step + 1e-9))
    cost = np.array([runs[f]["J (sum)"] for f in near])
    vertices = np.linspace(near[0], near[-1], 2001)
    residuals = []
    for c in vertices:
        design = np.column_stack([np.abs(near - c), np.ones_like(near)])
        coef, *_ = np.linalg.lstsq(design, cost, rcond=None)
        residuals.append(float(np.sum((design @ coef - cost) ** 2)))
    return {"experiments": list(runs.values()), "best_grid": float(b),
            "estimate": float(vertices[int(np.argmin(residuals))]), "n_experiments": len(runs)}


@lru_cache(maxsize=2)
def solve_mystery(seed: int = MYSTERY_SEED) -> dict:
    """:func:`bracket_search` on :func:`mystery_table` ``(seed)`` (cached): the worked solution of 13.9.

    Parameters
    ----------
    seed : int
        Which table.
    """
    return bracket_search(mystery_table(seed))


@lru_cache(maxsize=2)
def hidden_optimum(seed: int = MYSTERY_SEED, amplitude_m: float = AMPLITUDE_M) -> dict:
    """The truth behind a mystery table: its parameters and the FF* tuned on them, noise-free.

    The tune runs the revealed table (mass, LuGre friction, the nominal PD,
    the preset's encoder and limits) without sensor noise at 1 Hz and 10
    periods, with three refinements of the grid.

    Parameters
    ----------
    seed : int
        Which table.
    amplitude_m : float
        Reference amplitude, m (default the lab's 5 cm).
    """
    table = MysteryTable(seed)
    p = table.reveal()
    plant = replace(PRESET.plant, total_mass_kg=p.total_mass_kg,
                    load_mass_kg=min(PRESET.plant.load_mass_kg, p.total_mass_kg))
    res = tune_feedforward(ff_max=8.0, coarse_points=17, refine_levels=3, refine_points=11,
                           friction=p.friction, table=PRESET, plant=plant, gains=table.gains,
                           amplitude_m=amplitude_m, periods=10)
    return {"parameters": p, "ff_opt": res.ff_opt, "tuning": res}
