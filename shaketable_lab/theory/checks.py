"""Checks against the simulator: the predictions beside simulated numbers, as the chapters show them."""

from __future__ import annotations

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.control_design import PAPER_GAINS
from shaketable_lab.theory.balance import harmonic_balance_fundamental
from shaketable_lab.theory.harmonics import predicted_spectrum
from shaketable_lab.theory.sticking import measured_sticks, stick_current_a, stick_time_s

__all__ = ["stick_table", "harmonic_table", "fundamental_table", "harmonic_formula_error"]


def stick_table(coulomb_levels=(1.25, 1.5, 2.0, 3.0, 4.0, 5.0), *, ff_gain: float = 0.0,
                **simulate_options) -> list[dict]:
    """Predicted against simulated stick phases for several Coulomb levels.

    Parameters
    ----------
    coulomb_levels : sequence of float
        Coulomb levels F_c, A.
    ff_gain : float
        Feedforward gain FF, A (the same for every level).
    **simulate_options
        Passed to :func:`shaketable_lab.simulation.simulate_batch` (e.g.
        ``amplitude_m``, ``f0_hz``, ``periods``; noise-free by default).

    Returns
    -------
    list of dict
        One row per level: ``F_c (A)``, ``stick predicted (ms)``,
        ``stick simulated (ms)`` (the longest stick, n sample periods),
        ``difference (%)``, ``i at stop predicted (A)``, ``i at stop simulated (A)``
        (mean over the sticks at the positive peaks; ``None`` if no stick, and
        ``None`` with feedforward: its sign flips at the reversal sample, within the
        sample in which the stage stops, so the held current is either side of the flip) and
        ``peak error (mm)`` (the peak of :math:`|r - x|` after the first period).
    """
    from shaketable_lab.friction import Coulomb
    from shaketable_lab.simulation import simulate_batch

    levels = [_validate.nonnegative("coulomb_levels", f) for f in coulomb_levels]
    if not levels:
        raise ValueError("coulomb_levels must hold at least one level")
    amplitude_m = simulate_options.get("amplitude_m", 0.1)
    f0_hz = simulate_options.get("f0_hz", 1.0)
    gains = simulate_options.get("gains") or PAPER_GAINS
    batch = simulate_batch(ff_gain, [Coulomb(f) for f in levels], store=("x", "i"),
                           **simulate_options)
    rows = []
    for j, level in enumerate(levels):
        sticks = measured_sticks(batch[j])
        predicted = stick_time_s(coulomb_a=level, ff_gain=ff_gain, amplitude_m=amplitude_m,
                                 f0_hz=f0_hz, gains=gains)
        simulated = sticks.longest_s
        positive = sticks.last_stuck_current_a < 0  # the sticks at the positive peaks
        i_stop = None
        if np.any(positive) and ff_gain == 0.0:
            i_stop = float(np.mean(sticks.current_at_stop_a[positive]))
        rows.append({
            "F_c (A)": level,
            "stick predicted (ms)": 1e3 * predicted,
            "stick simulated (ms)": 1e3 * simulated,
            "difference (%)": 100.0 * (simulated / predicted - 1.0) if predicted > 0 else None,
            "i at stop predicted (A)": stick_current_a(coulomb_a=level, amplitude_m=amplitude_m,
                                                       f0_hz=f0_hz, gains=gains)
            if predicted > 0 and ff_gain == 0.0 else None,
            "i at stop simulated (A)": i_stop,
            "peak error (mm)": 1e3 * batch[j].metrics().max_error_m,
        })
    return rows


def _simulated_harmonics(cases, harmonics, simulate_options):
    from shaketable_lab.friction import Coulomb
    from shaketable_lab.hosidf import analyze_simulation
    from shaketable_lab.simulation import simulate_batch

    ffs = [_validate.nonnegative("ff_gain", ff) for _, ff in cases]
    frictions = [Coulomb(_validate.nonnegative("coulomb_a", fc)) for fc, _ in cases]
    batch = simulate_batch(ffs, frictions, store=("y",), **simulate_options)
    return analyze_simulation(batch, harmonics=harmonics)


def harmonic_table(cases=((2.0, 0.0), (2.0, 1.0), (0.5, 0.0), (1.0, 4.0)), *,
                   harmonics=(3, 5, 7, 9), stick_model: bool = False,
                   **simulate_options) -> list[dict]:
    """The harmonic formula against the simulator: one row per case and harmonic.

    Parameters
    ----------
    cases : sequence of (float, float)
        ``(F_c, FF)`` pairs, A.
    harmonics : sequence of int
        Harmonic numbers k >= 2 shown.
    stick_model : bool
        Predict with the stick phase modelled (:func:`predicted_spectrum`).
    **simulate_options
        Passed to :func:`shaketable_lab.simulation.simulate_batch` (``noise_m``,
        ``seed``, ``periods``, ``amplitude_m``, ``f0_hz`` …).

    Returns
    -------
    list of dict
        ``F_c (A)``, ``FF (A)``, ``k``, ``predicted |Y_k| (m)``,
        ``simulated |Y_k| (m)``, ``difference (%)`` (``None`` where the
        prediction is 0), and ``noise σ (m)`` (the standard deviation of the
        mean, Eq. 4) when ``noise_m`` > 0.
    """
    cases = [tuple(c) for c in cases]
    ks = [_validate.whole_number("harmonics", k, minimum=2) for k in harmonics]
    if not cases or not ks:
        raise ValueError("cases and harmonics must not be empty")
    K = max(ks)
    analysis = _simulated_harmonics(cases, K, simulate_options)
    kw = {name: simulate_options[name] for name in ("amplitude_m", "f0_hz", "gains")
          if simulate_options.get(name) is not None}
    noisy = simulate_options.get("noise_m", 0.0) > 0
    rows = []
    for j, (fc, ff) in enumerate(cases):
        pred = np.abs(predicted_spectrum(coulomb_a=fc, ff_gain=ff, harmonics=K,
                                         stick_model=stick_model, **kw))
        for k in ks:
            sim = float(analysis.amplitude[j, k])
            row = {"F_c (A)": float(fc), "FF (A)": float(ff), "k": k,
                   "predicted |Y_k| (m)": float(pred[k]), "simulated |Y_k| (m)": sim,
                   "difference (%)": 100.0 * (sim / pred[k] - 1.0) if pred[k] > 0 else None}
            if noisy:
                row["noise σ (m)"] = float(np.sqrt(analysis.variance[j, k]))
            rows.append(row)
    return rows


def fundamental_table(cases=((0.0, 0.0), (0.5, 0.0), (2.0, 0.0), (5.0, 0.0)),
                      **simulate_options) -> list[dict]:
    """The fundamental of the tracking error, :math:`|E_1| = |R - Y_1|`: two predictions and the simulator.

    The predictions are the first-harmonic balance (:func:`harmonic_balance_fundamental`,
    friction as the describing function acting on the stage velocity) and the
    harmonic formula's fundamental (:func:`predicted_spectrum`, the friction
    square wave switching at the reference's reversals).

    Parameters
    ----------
    cases : sequence of (float, float)
        ``(F_c, FF)`` pairs, A.
    **simulate_options
        Passed to :func:`shaketable_lab.simulation.simulate_batch` (``amplitude_m``,
        ``f0_hz``, ``gains``, ``periods`` …; noise-free by default).

    Returns
    -------
    list of dict
        ``F_c (A)``, ``FF (A)``, ``|E_1| harmonic balance (mm)``,
        ``|E_1| square wave (mm)``, ``|E_1| simulated (mm)`` and the two
        differences in %.
    """
    cases = [tuple(c) for c in cases]
    if not cases:
        raise ValueError("cases must not be empty")
    analysis = _simulated_harmonics(cases, 2, simulate_options)
    kw = {name: simulate_options[name] for name in ("amplitude_m", "f0_hz", "gains")
          if simulate_options.get(name) is not None}
    rows = []
    for j, (fc, ff) in enumerate(cases):
        R = analysis.U[1]
        sim = abs(R - analysis.Y[j, 1])
        hb = abs(R - harmonic_balance_fundamental(coulomb_a=fc, ff_gain=ff, **kw))
        sq = abs(R - predicted_spectrum(coulomb_a=fc, ff_gain=ff, harmonics=1, **kw)[1])
        rows.append({"F_c (A)": float(fc), "FF (A)": float(ff),
                     "|E_1| harmonic balance (mm)": 1e3 * hb, "|E_1| square wave (mm)": 1e3 * sq,
                     "|E_1| simulated (mm)": 1e3 * sim,
                     "balance difference (%)": 100.0 * (hb / sim - 1.0),
                     "square-wave difference (%)": 100.0 * (sq / sim - 1.0)})
    return rows


def harmonic_formula_error(coulomb_levels, *, ff_gain: float = 0.0, harmonics: int = 9,
                           stick_model: bool = False, **simulate_options) -> np.ndarray:
    """Relative error of the predicted magnitudes :math:`|Y_k|`, simulated/predicted − 1.

    Parameters
    ----------
    coulomb_levels : sequence of float
        Coulomb levels F_c, A.
    ff_gain : float
        Feedforward gain FF, A.
    harmonics : int
        Highest harmonic K (>= 2).
    stick_model : bool
        Predict with the stick phase modelled.
    **simulate_options
        Passed to :func:`shaketable_lab.simulation.simulate_batch`.

    Returns
    -------
    numpy.ndarray
        Shape (len(coulomb_levels), K + 1); ``nan`` for k < 2 and where the
        prediction is zero (even k).
    """
    K = _validate.whole_number("harmonics", harmonics, minimum=2)
    levels = [float(f) for f in coulomb_levels]
    if not levels:
        raise ValueError("coulomb_levels must hold at least one level")
    analysis = _simulated_harmonics([(f, ff_gain) for f in levels], K, simulate_options)
    kw = {name: simulate_options[name] for name in ("amplitude_m", "f0_hz", "gains")
          if simulate_options.get(name) is not None}
    pred = np.array([np.abs(predicted_spectrum(coulomb_a=f, ff_gain=ff_gain, harmonics=K,
                                               stick_model=stick_model, **kw)) for f in levels])
    with np.errstate(divide="ignore", invalid="ignore"):
        err = analysis.amplitude / pred - 1.0
    err[:, :2] = np.nan
    err[~(pred > 1e-30)] = np.nan
    return err
