"""Chapter 7 (feedforward design): reference answers of the exercises."""

import numpy as np

from shaketable_lab import theory, tuning
from shaketable_lab.course import exercise
from shaketable_lab.friction import Coulomb, Viscous
from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.simulation import simulate

__all__: list[str] = []

_PAPER_RUN = dict(noise_m=1e-5, seed=2019)
"""The chapter's running example: ±0.01 mm of noise, seed 2019, 10 periods."""


_FC_71 = 3.07
"""Exercise 7.1: a friction level off the 0.2 A coarse grid."""

_LEVELS_71 = ("0", "1", "2")
"""The refinement levels Exercise 7.1 chooses from."""


def _tune_71(levels: int):
    return tuning.tune_feedforward(friction=Coulomb(_FC_71), ff_max=6.0, refine_levels=levels,
                                   **_PAPER_RUN)


def _meets_71(ff_opt: float) -> bool:
    """Exercise 7.1's specification: FF* within 0.5 % of F_c."""
    return abs(ff_opt - _FC_71) <= 0.005 * _FC_71


@exercise("7.1", title="Refinement levels for a ±0.5 % specification", kind="choice",
          choices=_LEVELS_71, tier="design",
          hint="Each refinement divides the step by 10 around the best point of the level before; "
               "compare the step with the distance from F_c to the coarse grid and with 0.5 % of "
               "F_c, then verify with the tuner.")
def _refine_levels():
    for choice in _LEVELS_71:
        if _meets_71(_tune_71(int(choice)).ff_opt):
            return choice
    raise RuntimeError("no refinement level of Exercise 7.1 meets the specification")


@exercise("7.2", title="How many harmonics enter J at FF = 4.5 A", unit="harmonics", rtol=0.0,
          atol=0.01, tier="understand",
          hint="N_K of Eq. 7 is a whole number: count the η-significant harmonics k = 2…10 of the "
               "FF = 4.5 A run (noise ±0.01 mm, seed 2019). Which kinds of harmonic can stand "
               "above the floor there?",
          slips={"that counts the odd harmonics only; at this FF the even ones are there too":
                 lambda: 4.0})
def _n_k_overcompensated():
    a = analyze_simulation(simulate(ff_gain=4.5, **_PAPER_RUN))
    return int(np.count_nonzero(a.significant[2:]))


@exercise("7.3", title="J_Σ at FF = 1.25 A by the fixed-set sum", unit="", rtol=0.01,
          tier="understand",
          hint="Sum |Ȳ(kω0)|/|Ȳ(ω0)| over k = 2…10, significant or not — or take the slope of "
               "the V times the friction left over, |F_c − FF|.")
def _sum_cost():
    a = analyze_simulation(simulate(ff_gain=1.25, **_PAPER_RUN))
    return tuning.hosidf_cost(a, method="sum")


@exercise("7.4", title="Predicted half-width of the zero-cost band at η = 0.99", unit="A",
          rtol=0.03, tier="implement",
          hint="Harmonic k hides below its threshold while 4|F_c − FF|/(πk)·|P_s(jkω0)| < "
               "√(F^η)·σ(kω0); take σ from the FF = F_c run (±0.01 mm, seed 2019) analysed at "
               "η = 0.99, and the smallest bound over the odd k.",
          slips={"that is the half-width at η = 0.95; the exercise analyses at η = 0.99":
                 lambda: tuning.predicted_band_half_width(
                     analyze_simulation(simulate(ff_gain=2.0, **_PAPER_RUN))).half_width_a})
def _band_half_width():
    a = analyze_simulation(simulate(ff_gain=2.0, **_PAPER_RUN), eta=0.99)
    return tuning.predicted_band_half_width(a).half_width_a


@exercise("7.5", title="Significant at FF = F_c with ±0.1 mm and a 2 kHz derivative filter",
          kind="set", tier="understand",
          hint="The filter shortens the window in which the noise decides the velocity's sign; "
               "run FF = 2 A with ±0.1 mm of noise (seed 2019) and the filter, and list the "
               "η-significant k >= 2.")
def _residual_set():
    a = analyze_simulation(simulate(ff_gain=2.0, noise_m=1e-4, seed=2019, derivative_cutoff_hz=2000.0))
    return {int(k) for k in np.nonzero(a.significant[2:])[0] + 2}


def _slope_2hz(fundamental_m=None):
    per_amp = theory.predicted_harmonics(coulomb_a=1.0, ff_gain=0.0, f0_hz=2.0)
    if fundamental_m is None:
        fundamental_m = analyze_simulation(simulate(ff_gain=0.0, f0_hz=2.0, **_PAPER_RUN)).amplitude[1]
    return float(np.nansum(per_amp[2:]) / fundamental_m)


@exercise("7.6", title="The slope of the V at 2 Hz", unit="1/A", rtol=0.01, tier="understand",
          hint="By the harmonic formula the fixed-set sum is |F_c − FF| times the sum over odd k of "
               "4|P_s(jkω0)|/(πk), divided by the fundamental |Ȳ(ω0)| — at ω0 = 2π·2 rad/s.",
          slips={"that divides by A = 0.1 m; at 2 Hz the measured fundamental |Ȳ(ω0)| differs "
                 "from A by more than the tolerance": lambda: _slope_2hz(0.1),
                 "that is the slope at 1 Hz; the exercise runs the reference at 2 Hz":
                 lambda: float(np.nansum(theory.predicted_harmonics(coulomb_a=1.0, ff_gain=0.0)[2:])
                               / analyze_simulation(simulate(ff_gain=0.0, **_PAPER_RUN)).amplitude[1])})
def _slope():
    return _slope_2hz()


@exercise("7.7", title="The resolution of a short, strict design", unit="A", rtol=0.02,
          tier="understand",
          hint="Tune with ±0.1 mm of noise, 3 periods (N = 2 after the transient), η = 0.999, "
               "seed 2019, FF from 0 to 6 A; the band's half-width is half the distance between "
               "its edges.")
def _short_band_half_width():
    band = tuning.tune_feedforward(ff_max=6.0, noise_m=1e-4, periods=3, eta=0.999, seed=2019).band
    return float(0.5 * (band[1] - band[0]))


@exercise("7.8", title="FF* for Coulomb plus viscous friction", unit="A", rtol=0.02, tier="design",
          hint="Ask what the viscous force changes in the loop, and whether any FF·sgn(ṙ) can "
               "cancel what that change leaves in the harmonics.",
          slips={"that adds the viscous force at the peak velocity, b·Aω0; a switching "
                 "feedforward cannot cancel a force proportional to the velocity":
                 lambda: 2.0 + 5.0 * 0.1 * 2 * np.pi})
def _ff_star_viscous():
    return tuning.tune_feedforward(friction=Viscous(2.0, 5.0), ff_max=8.0, **_PAPER_RUN).ff_opt
