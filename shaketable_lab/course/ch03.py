"""Chapter 3 (PD design): reference answers of the exercises."""

from __future__ import annotations

import numpy as np

from shaketable_lab.course import exercise
from shaketable_lab.friction import NoFriction
from shaketable_lab.model.control_design import (PAPER_GAINS, closed_loop_peak,
                                                 derivative_cutoff_for_noise_current, design_pd,
                                                 step_overshoot_percent)
from shaketable_lab.model.sampled_loop import minimum_stable_sample_rate
from shaketable_lab.simulation import simulate

__all__: list[str] = []


_ZETA_31 = 0.6  # Exercise 3.1: a less damped design, D on the measurement


@exercise("3.1", title="Derivative on the measurement", unit="%", rtol=0.003, tier="understand",
          hint="With i = K_P e − K_D ẏ the reference no longer passes the D term: "
               "X/R has no zero.",
          slips={"that is the loop sampled at 10 kHz; the exercise asks for the continuous loop":
                 lambda: _sampled_measurement_d_overshoot(_ZETA_31)})
def _overshoot_without_zero():
    z = _ZETA_31
    return 100.0 * float(np.exp(-np.pi * z / np.sqrt(1.0 - z**2)))  # exact; step_info samples


def _sampled_measurement_d_overshoot(zeta, f_n_hz=15.0, fs_hz=10_000.0):
    """Step overshoot of the loop sampled at fs_hz with the backward-difference D on y only."""
    import control

    from shaketable_lab.model.plant import PAPER_PLANT

    g = design_pd(zeta, f_n_hz)
    plant_z = control.sample_system(PAPER_PLANT.transfer_function(), 1.0 / fs_hz, "zoh")
    z = control.tf([1.0, 0.0], [1.0], 1.0 / fs_hz)
    feedback = g.K_P + g.K_D * fs_hz * (1 - 1 / z)  # what acts on the measured position
    loop = control.minreal(g.K_P * plant_z / (1 + feedback * plant_z), verbose=False)
    return step_overshoot_percent(loop)


@exercise("3.2", title="Gains for another specification", kind="array", unit="[A/m, A·s/m]",
          rtol=0.005, tier="design",
          hint="Match K_f s² + K_D s + K_P term by term to the specified polynomial.")
def _other_gains():
    g = design_pd(0.6, 10.0)
    return np.array([g.K_P, g.K_D])


@exercise("3.3", title="Peak of |X/R| of a critically damped loop", kind="array",
          unit="[Hz, dB]", rtol=0.02, tier="understand",
          hint="The chapter's u_peak² holds for every ζ > 0; insert it into |T|².")
def _peak():
    p = closed_loop_peak(design_pd(1.0, 15.0))
    return np.array([p.f_hz, p.magnitude_db])


@exercise("3.4", title="Linear tracking error of a faster test", unit="mm", rtol=0.01,
          tier="understand",
          hint="The error of a linear loop is (1 − T(jω))·R: its amplitude is |1 − T(jω0)|·A.")
def _linear_error():
    res = simulate(friction=NoFriction(), f0_hz=2.0, amplitude_m=0.05)
    start = int(res.fs_hz / res.f0_hz)
    return 1e3 * float(np.max(np.abs(res.r - res.x)[start:]))


@exercise("3.5", title="Noise current at ±50 µm", unit="A", rtol=0.03, tier="understand",
          hint="The backward difference of independent uniform noise has variance 2a²/3; "
               "multiply its standard deviation by K_D·f_s.")
def _noise_current():
    noisy = simulate(friction=NoFriction(), noise_m=5e-5, periods=2)
    clean = simulate(friction=NoFriction(), periods=2)
    return float(np.std(noisy.i - clean.i))


@exercise("3.6", title="Stability limit for f_n = 30 Hz, by bisection", unit="Hz", rtol=0.01,
          tier="implement",
          hint="Keep an interval whose lower end fails a Jury margin and whose upper end passes "
               "all four; halve it until it is narrow.")
def _limit_30():
    return minimum_stable_sample_rate(design_pd(0.75, 30.0))


@exercise("3.7", title="A cutoff for a 1 A noise budget", unit="Hz", rtol=0.05, tier="design",
          hint="For f_c ≪ f_s the filtered D term passes about K_D·2π f_c·a/√3 of RMS current.")
def _cutoff_budget():
    return derivative_cutoff_for_noise_current(1.0, 1e-5, PAPER_GAINS, 10_000.0)


@exercise("3.8", title="An ultimate gain for Ziegler–Nichols?", kind="bool", tier="understand",
          hint="Find the poles of K_f s² + K_P: do they ever cross from the left half plane "
               "into the right one as K_P grows?")
def _ultimate_gain_exists():
    # The P-only loop K_f s^2 + K_P has poles ±j·sqrt(K_P/K_f) for every K_P:
    # never stable, never crossing, so no ultimate gain exists.
    import control

    from shaketable_lab.model.plant import PAPER_PLANT

    G = PAPER_PLANT.transfer_function()
    poles = np.concatenate([control.feedback(k * G, 1).poles() for k in (10.0, 1e3, 1e5)])
    return bool(np.any(poles.real < -1e-9 * np.abs(poles).max()))


@exercise("3.9", title="Which Jury condition binds?", kind="choice",
          choices=("p1", "pm1", "a0", "det"), tier="understand",
          hint="Evaluate all four margins at the limit rate: which one is zero there?")
def _binding_condition():
    from shaketable_lab.model.sampled_loop import jury_conditions, sampled_characteristic_polynomial

    fs = minimum_stable_sample_rate(PAPER_GAINS)
    j = jury_conditions(sampled_characteristic_polynomial(PAPER_GAINS, fs))
    margins = {"p1": j.p_at_one, "pm1": j.minus_p_at_minus_one, "a0": j.constant_margin,
               "det": j.determinant_margin}
    return min(margins, key=lambda k: abs(margins[k]))
