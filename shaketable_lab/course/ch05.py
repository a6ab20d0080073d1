"""Chapter 5 (describing functions and HOSIDFs): reference answers of the exercises."""

import numpy as np

from shaketable_lab import theory
from shaketable_lab.course import exercise
from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.simulation import simulate

__all__: list[str] = []


@exercise("5.1", title="|H_3| of sgn at amplitude 0.5", unit="", rtol=0.01,
          tier="understand",
          hint="A HOSIDF relates the output's k-th harmonic to the input amplitude raised to "
               "the k-th power; the relay's output is a square wave, whose Fourier series you know.")
def _sign_h3():
    return float(abs(theory.sign_hosidf(0.5, 3)[3]))


def _vanishing_bins(**settings):
    """The bins k = 0…10 of the noise-free position below 1e-9 times the fundamental."""
    analysis = analyze_simulation(simulate(**settings), harmonics=10)
    amp = analysis.amplitude
    return {int(k) for k in np.flatnonzero(amp < 1e-9 * amp[1])}


@exercise("5.2", title="Which harmonics vanish at 1.6 Hz with FF = 1.5 A", kind="set",
          tier="understand",
          hint="Look at k = 0 too. Ask whether loop, friction and reference are unchanged by "
               "x → −x with t → t + T/2, and what such a symmetry does to bin k.")
def _zero_harmonics():
    return _vanishing_bins(f0_hz=1.6, ff_gain=1.5)


def _y5(level_a, f_hz):
    """|Y_5| of a square wave of height level_a through P_s evaluated at f_hz."""
    return float(4.0 * level_a / (5.0 * np.pi) * abs(theory.process_sensitivity(f_hz)))


@exercise("5.3", title="Your harmonic formula: |Y_5| for FF = 1.2 A", unit="m", rtol=0.01,
          tier="implement",
          hint="The disturbance is a square wave of height |F_c − FF|; each of its odd harmonics "
               "passes the closed loop's process sensitivity at its own frequency k·ω0.",
          slips={"that uses P_s at the fundamental for every harmonic; take it at 5·ω0":
                 lambda: _y5(0.8, 1.0),
                 "that misses the 1/k of the square wave's coefficients": lambda: 5.0 * _y5(0.8, 5.0)})
def _y5_ff12():
    return float(theory.predicted_harmonics(coulomb_a=2.0, ff_gain=1.2, harmonics=5)[5])


@exercise("5.4", title="The ratio |Y_3|/|Y_5|", unit="", rtol=0.005, tier="understand",
          hint="The square wave gives 5/3; the loop's P_s(jkω0) is not the same at 3 Hz and 5 Hz.")
def _ratio_35():
    y = theory.predicted_harmonics(harmonics=5)
    return float(y[3] / y[5])


@exercise("5.5", title="Friction as an equivalent damping at 0.5 Hz", unit="A·s/m", rtol=0.01,
          tier="understand",
          hint="Replace the relay by the gain its describing function gives at the velocity "
               "amplitude of this test, and read that gain as a damping coefficient.")
def _equivalent_damping():
    return theory.friction_equivalent_damping(2.0, 0.1 * 2.0 * np.pi * 0.5)


@exercise("5.6", title="Up to which F_c the formula holds to 1 % on |Y_9|", unit="A", rtol=0.02,
          tier="design",
          hint="Sweep F_c with FF = 0 on a grid fine enough to resolve the trend, compare the "
               "simulated ninth harmonic with the formula's, and interpolate where their relative "
               "difference reaches 1 %.")
def _breakdown_level():
    levels = np.linspace(2.0, 2.6, 25)
    err9 = theory.harmonic_formula_error(levels, harmonics=9)[:, 9]
    return float(np.interp(0.01, -err9, levels))


@exercise("5.7", title="Harmonic balance with feedforward", unit="mm", rtol=0.01,
          tier="understand",
          hint="Solve X_1 = ((K_D s + K_P)R + 4FF/π)/(K_f s² + (K_D + b_eq)s + K_P) with "
               "b_eq = 4F_c/(π|sX_1|), R = −jA, s = jω0, by iteration; the answer is |R − X_1|.")
def _fundamental_error():
    x1 = theory.harmonic_balance_fundamental(coulomb_a=2.0, ff_gain=1.0)
    return float(1e3 * abs(-0.1j - x1))


def _ff_for_y3(y3_max_m, *, side=-1.0):
    """FF on one side of F_c = 2 A at which the formula's |Y_3| equals y3_max_m."""
    per_amp = float(theory.predicted_harmonics(coulomb_a=1.0, ff_gain=0.0, harmonics=3)[3])
    return 2.0 + side * y3_max_m / per_amp


@exercise("5.9", title="Feedforward for a third-harmonic specification", unit="A", rtol=0.002,
          tier="design",
          hint="Every harmonic is proportional to |F_c − FF|; the specification on |Y_3| bounds "
               "that distance, and the exercise asks for the under-compensating side.",
          slips={"that is the over-compensating side (FF > F_c); the exercise asks for the "
                 "smallest FF": lambda: _ff_for_y3(1e-5, side=+1.0)})
def _ff_spec():
    return _ff_for_y3(1e-5)
