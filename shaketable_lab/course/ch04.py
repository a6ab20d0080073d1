"""Chapter 4 (Coulomb friction): reference answers of the exercises.

Every reference is computed by :mod:`shaketable_lab.theory` or the simulator;
the tolerances admit the hand formula *and* the simulator's reading where the
two differ by less than the tolerance (the chapter shows both).  The cases
asked for (test signal, friction level, FF, stick-time specification) are
ones the chapter's tables do not show.
"""

import math

import numpy as np
from scipy.optimize import brentq

from shaketable_lab import theory
from shaketable_lab.course import exercise
from shaketable_lab.friction import Coulomb
from shaketable_lab.model.control_design import PAPER_GAINS, design_pd
from shaketable_lab.simulation import simulate

__all__: list[str] = []


def _simulated_onset_25hz():
    """The first Coulomb level of the chapter's 2.60 … 2.72 A sweep with a stuck interval at 2.5 Hz, 4 cm."""
    rows = theory.stick_table([2.60, 2.62, 2.64, 2.66, 2.68, 2.70, 2.72], amplitude_m=0.04, f0_hz=2.5)
    return float(next(r["F_c (A)"] for r in rows if r["stick simulated (ms)"] > 0))


@exercise("4.1", title="Stick threshold at 2.5 Hz, 4 cm", unit="A", rtol=0.025, tier="understand",
          hint="At the instant the velocity reaches zero the drive is about F_c − K_f·A·ω²; "
               "static friction holds it only while |i| ≤ F_c. Mind ω = 2π·f0.",
          slips={"that is K_f·A·ω0², the whole drive step; the threshold is where the drive at "
                 "the stop just reaches −F_c":
                 lambda: 2.0 * theory.stick_threshold_a(amplitude_m=0.04, f0_hz=2.5),
                 "that includes |T(jω0)|, the refined threshold (the simulator's onset lies close "
                 "to it); the exercise asks for the first-order formula ½K_f·A·ω0²":
                 lambda: theory.stick_threshold_a(amplitude_m=0.04, f0_hz=2.5)
                 * abs(theory.tracking_response(2.5)),
                 "that is the simulator's onset of visible sticking (or, close to it, the refined "
                 "threshold with |T(jω0)|); the exercise asks for the first-order formula "
                 "½K_f·A·ω0²": lambda: _simulated_onset_25hz()})
def _stick_threshold():
    return theory.stick_threshold_a(amplitude_m=0.04, f0_hz=2.5)


@exercise("4.2", title="Stick time at F_c = 2.5 A", unit="ms", rtol=0.03, tier="understand",
          hint="The current ramps down from its value at the stop along the P and D terms of an "
               "error that falls as a parabola; the stick ends when it reaches −F_c. Keep the D term.",
          slips={"that is the P-only estimate; the D term does most of the work in a short stick":
                 lambda: 1e3 * theory.stick_time_s(coulomb_a=2.5, derivative=False)})
def _stick_time_25():
    return 1e3 * theory.stick_time_s(coulomb_a=2.5)


@exercise("4.3", title="Current at the stick instant, F_c = 2.5 A", unit="A", rtol=0.03,
          tier="understand",
          hint="Just before the stop the stage slides forward against friction and decelerates "
               "about as the reference does at its peak.")
def _stick_current_25():
    return theory.stick_current_a(coulomb_a=2.5)


@exercise("4.4", title="The smallest FF that stops the sticking", unit="A", rtol=0.005, tier="design",
          hint="What does FF·sgn(ṙ) do to the drive at the instant the stage stops? "
               "Then apply the stick condition |i| ≤ F_c to that drive.")
def _no_stick_ff():
    return theory.no_stick_ff_a(coulomb_a=2.0)


@exercise("4.5", title="Peak error with a weaker friction", unit="mm", rtol=0.02, tier="understand",
          hint="Run the PD-only loop with the weaker Coulomb level and take the largest |r − x| "
               "after the first period.")
def _peak_error_weak():
    return 1e3 * simulate(friction=Coulomb(0.75)).metrics().max_error_m


def _zeta_for_stick(t_max_s, *, derivative=True):
    """Smallest ζ (f_n = 15 Hz) whose predicted stick at F_c = 2 A is t_max_s."""
    return brentq(lambda z: theory.stick_time_s(gains=design_pd(zeta=z), derivative=derivative)
                  - t_max_s, 0.05, 10.0, xtol=1e-10)


def _zeta_d_only(t_max_s):
    """The wrong route that keeps only the D term: t_s ≈ Δi/(K_D a)."""
    a = 0.1 * (2 * math.pi) ** 2
    delta_i = 2 * 2.0 - PAPER_GAINS.K_f * a
    K_D = delta_i / (a * t_max_s)
    return K_D / (2 * (2 * math.pi * 15.0) * PAPER_GAINS.K_f)


@exercise("4.6", title="Damping for a stick-time specification", unit="", rtol=0.01, tier="design",
          hint="K_P = K_f ω_n² stays, K_D = 2ζω_n K_f grows with ζ; the stick time is the root of "
               "the ramp equation, so set it equal to the specification and solve for K_D.",
          slips={"that keeps only the D term of the ramp; the P term still shortens the stick":
                 lambda: _zeta_d_only(4.5e-3)})
def _zeta_spec():
    return _zeta_for_stick(4.5e-3)


@exercise("4.7", title="Stick time with FF = 0.4 A", unit="ms", rtol=0.05, tier="understand",
          hint="With feedforward the drive at the stop is lowered by the flip of FF·sgn(ṙ); "
               "redo the step to break away with that drive.")
def _stick_time_ff():
    return 1e3 * theory.stick_time_s(coulomb_a=2.0, ff_gain=0.4)


@exercise("4.9", title="Stuck intervals of your loop at F_c = 3.5 A", unit="samples", atol=0.01,
          rtol=0.0, tier="implement",
          hint="Run your own closed loop with your exact step for one period and count the "
               "intervals over which the position does not change at all — start included.")
def _stuck_count_35():
    return int(np.sum(np.diff(simulate(periods=1, friction=Coulomb(3.5)).x) == 0.0))
