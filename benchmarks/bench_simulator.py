"""Simulator speed and accuracy against python-control, measured in the same run.

Times (median of repeated runs, after a warm-up that compiles the kernel):
one 10-period, 1 Hz run at 10 kHz; a batch of 64 FF gains; and, on the same
model and horizon, ``control.input_output_response`` of the equivalent
``control.nlsys`` (continuous PD, sgn friction), the tool a user would pick
instead.  Accuracy: the largest error of the position harmonics k = 1…9,
relative to each harmonic (or 1e-4 of the fundamental, whichever is larger),
against an independent solve_ivp solution with events (tests/reference_solver.py).

LuGre friction: one 10-period run timed against the Coulomb run of the same
benchmark (medians, goal: at most 5× its time), and its harmonic error against
the sample-by-sample LSODA solution of the same sampled loop
(``reference_solver.sampled_lugre_loop``, 3 periods, the first skipped).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from reference_solver import continuous_loop, sampled_lugre_loop  # noqa: E402

from shaketable_lab import PAPER_GAINS, Coulomb, simulate, simulate_batch  # noqa: E402
from shaketable_lab.friction import LuGre  # noqa: E402

F_C, FF, A, F0, PERIODS, FS = 2.0, 1.0, 0.1, 1.0, 10, 10_000.0


def median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def harmonics(x, per_period, K=9):
    n = x.size // per_period
    Y = np.fft.rfft(x[: n * per_period].reshape(n, per_period), axis=1)[:, : K + 1] * 2 / per_period
    return np.abs(Y.mean(axis=0))


def relative_error(ours, ref):
    scale = np.maximum(np.abs(ref), 1e-4 * ref[1])
    return float(np.max(np.abs(ours - ref)[1:] / scale[1:]))


def python_control_system():
    import control

    g = PAPER_GAINS
    w = 2 * np.pi * F0

    def updfcn(t, state, u, params):
        x, v = state
        r, rd = A * np.sin(w * t), A * w * np.cos(w * t)
        i = g.K_P * (r - x) + g.K_D * (rd - v) + FF * np.sign(rd)
        return [v, (i - F_C * np.sign(v)) / g.K_f]

    return control.nlsys(updfcn, None, inputs=0, states=2, outputs=2, name="shake_table")


def run(repeat_fast=21, repeat_slow=3) -> list[dict]:
    import control

    simulate(ff_gain=FF, friction=Coulomb(F_C))  # compile / load the cached kernel
    simulate_batch(np.linspace(0, 4, 64), store=("y",))
    single = median_time(lambda: simulate(ff_gain=FF, friction=Coulomb(F_C)), repeat_fast)
    gains = np.linspace(0.0, 4.0, 64)
    batch_y = median_time(lambda: simulate_batch(gains, store=("y",)), max(5, repeat_fast // 3))
    batch_all = median_time(lambda: simulate_batch(gains), max(5, repeat_fast // 3))

    res = simulate(ff_gain=FF, friction=Coulomb(F_C))
    t = res.t
    P = res.samples_per_period()
    ref = continuous_loop(t, F_c=F_C, FF=FF, f0=F0, A=A, K_f=PAPER_GAINS.K_f, K_P=PAPER_GAINS.K_P,
                          K_D=PAPER_GAINS.K_D)
    h_ref = harmonics(ref[P:], P)
    err_ours = relative_error(harmonics(res.x[P:], P), h_ref)

    sys_ = python_control_system()
    out = {}

    def pc():
        out["resp"] = control.input_output_response(sys_, T=t, U=0, X0=[0.0, 0.0])

    pc_time = median_time(pc, repeat_slow)
    x_pc = np.asarray(out["resp"].states[0])
    err_pc = relative_error(harmonics(x_pc[P:], P), h_ref)

    lugre = LuGre(F_C)
    simulate(ff_gain=FF, friction=lugre, periods=1)  # compile the LuGre path
    coulomb_t, lugre_t = [], []
    for _ in range(repeat_fast):  # interleaved, so that both see the same machine load
        coulomb_t.append(median_time(lambda: simulate(ff_gain=FF, friction=Coulomb(F_C)), 1))
        lugre_t.append(median_time(lambda: simulate(ff_gain=FF, friction=lugre), 1))
    coulomb_med, lugre_med = statistics.median(coulomb_t), statistics.median(lugre_t)
    short = simulate(ff_gain=FF, friction=lugre, periods=3)
    g = PAPER_GAINS
    ref_lugre = sampled_lugre_loop(short.t.size, fs=FS, F_c=lugre.coulomb_a, F_s=lugre.static_a,
                                   v_s=lugre.stribeck_velocity_m_s,
                                   sigma0=lugre.bristle_stiffness_a_per_m,
                                   sigma1=lugre.bristle_damping_a_s_per_m,
                                   sigma2=lugre.viscous_a_s_per_m, FF=FF, f0=F0, A=A,
                                   K_f=g.K_f, K_P=g.K_P, K_D=g.K_D)
    err_lugre = relative_error(harmonics(short.x[P:], P), harmonics(ref_lugre[P:], P))
    return [
        {"case": "python-control input_output_response (baseline)", "median_s": pc_time,
         "ratio": 1.0, "harmonic_error": err_pc},
        {"case": "shaketable_lab.simulation, one 10-period run", "median_s": single,
         "ratio": pc_time / single, "harmonic_error": err_ours},
        {"case": "simulate_batch, 64 FF gains, y only", "median_s": batch_y,
         "ratio": 64 * pc_time / batch_y, "harmonic_error": None},
        {"case": "simulate_batch, 64 FF gains, x, y, i", "median_s": batch_all,
         "ratio": 64 * pc_time / batch_all, "harmonic_error": None},
        {"case": "simulate, Coulomb, one 10-period run (baseline of the LuGre row)",
         "median_s": coulomb_med, "ratio": pc_time / coulomb_med, "harmonic_error": None},
        {"case": "simulate, LuGre friction, one 10-period run", "median_s": lugre_med,
         "ratio": pc_time / lugre_med, "harmonic_error": err_lugre,
         "lugre_over_coulomb": lugre_med / coulomb_med},
    ]


GOALS = {"single_s": 5e-3, "batch_s": 0.150, "speedup": 500.0, "lugre_over_coulomb": 5.0}
