"""Chapter 1 (introduction): reference answers of the exercises.

Orders of magnitude of the paper's test, read from the model and the simulator.
"""

from __future__ import annotations

import math

import numpy as np

from shaketable_lab import theory
from shaketable_lab.course import exercise
from shaketable_lab.model.plant import PAPER_PLANT
from shaketable_lab.reproduction import PAPER_NOISE_M
from shaketable_lab.simulation import simulate
from shaketable_lab.tuning import tune_feedforward

__all__: list[str] = []

_A, _F0, _FS = 0.1, 1.0, 10_000.0  # the paper's test: 10 cm, 1 Hz; 10 kHz controller
_F_C = 2.0  # the paper's Coulomb friction, A
_A_FAST, _F0_FAST = 0.05, 2.0  # Exercises 1.1-1.2: a faster, smaller test
_I_PEAK_MAX = 4.0  # Exercise 1.8: the amplifier's peak current, A
_I_RMS_MAX = 2.3  # Exercise 1.9: the RMS current budget, A


@exercise("1.1", title="Peak acceleration of a faster test", unit="m/s²", rtol=0.01,
          tier="understand",
          hint="Differentiate r = A sin(ωt) twice; the peak grows with the square of the frequency.")
def _peak_acceleration():
    return _A_FAST * (2.0 * math.pi * _F0_FAST) ** 2


@exercise("1.2", title="Current that the inertia needs", unit="A", rtol=0.01, tier="understand",
          hint="K_f is the current per unit acceleration (Eq. 10).")
def _inertial_current():
    return PAPER_PLANT.K_f * _A_FAST * (2.0 * math.pi * _F0_FAST) ** 2


@exercise("1.3", title="RMS current with friction", unit="A", rtol=0.02, tier="understand",
          hint="A sinusoid of amplitude K_f·A·ω² plus a ±F_c square wave in quadrature: "
               "their mean squares add.")
def _rms_current():
    return simulate(ff_gain=0.0).metrics().rms_current_a


@exercise("1.4", title="When the error peaks", unit="ms", rtol=0.05, tier="implement",
          hint="Restrict the run to the half period after the reference's peak and find where "
               "|r − x| is largest there.")
def _error_peak_delay():
    res = simulate(ff_gain=0.0)
    half = (res.t >= 1.25) & (res.t < 1.75)
    k = int(np.argmax(np.abs(res.r - res.x)[half]))
    return 1e3 * (res.t[half][k] - 1.25)


@exercise("1.5", title="A first guess of FF", unit="A", rtol=0.02, tier="understand",
          hint="Friction and feedforward meet at the same summing junction, in the same units.")
def _ff_guess():
    return tune_feedforward(noise_m=PAPER_NOISE_M, seed=2019).ff_opt


@exercise("1.6", title="RMS error removed by FF = F_c", unit="%", rtol=0.02, tier="understand",
          hint="A relative change: (before − after)/before, with the RMS tracking errors of the "
               "runs without and with the feedforward.",
          slips={"that is the reduction of the peak error; the exercise asks for the RMS error":
                 lambda: _reduction("max_error_m")})
def _improvement():
    return _reduction("rms_error_m")


def _reduction(field):
    off = getattr(simulate(ff_gain=0.0).metrics(), field)
    on = getattr(simulate(ff_gain=_F_C).metrics(), field)
    return 100.0 * (off - on) / off


@exercise("1.7", title="Samples in one stick phase", unit="samples", rtol=0.03,
          tier="understand",
          hint="theory.stick_time_s() gives the stick time; the controller runs at 10 kHz.")
def _stick_samples():
    return theory.stick_time_s() * _FS


@exercise("1.8", title="Amplitude for a peak-current limit", unit="mm", rtol=0.01,
          tier="design",
          hint="Just after a reversal the inertial current and the friction current have the same "
               "sign: their peaks add.",
          slips={"that leaves no current for the friction at the reversal":
                 lambda: 1e3 * _I_PEAK_MAX / (PAPER_PLANT.K_f * (2.0 * math.pi * _F0) ** 2)})
def _amplitude_for_peak_current():
    return 1e3 * (_I_PEAK_MAX - _F_C) / (PAPER_PLANT.K_f * (2.0 * math.pi * _F0) ** 2)


@exercise("1.9", title="Test frequency for an RMS-current budget", unit="Hz", rtol=0.01,
          tier="design",
          hint="Solve the RMS formula of the chapter for the inertial amplitude, then for ω0.",
          slips={"that treats the inertial current's peak as its RMS value (the factor 1/√2)":
                 lambda: math.sqrt(math.sqrt(_I_RMS_MAX**2 - _F_C**2) / (PAPER_PLANT.K_f * _A))
                 / (2.0 * math.pi)})
def _frequency_for_rms_current():
    inertial_peak = math.sqrt(2.0 * (_I_RMS_MAX**2 - _F_C**2))
    return math.sqrt(inertial_peak / (PAPER_PLANT.K_f * _A)) / (2.0 * math.pi)


def rms_current_gap(run, *, inertial_a: float, coulomb_a: float = 2.0, fs_hz: float = 10_000.0) -> dict:
    """Exercise 1.3's solution: where the simulated RMS current departs from the formula.

    The formula adds the inertial current and the friction square wave as if uncorrelated:
    :math:`\\sqrt{i_a^2/2 + F_c^2}`. The loop adds two effects: :math:`|T(j\\omega_0)|` on the
    inertial current, and :math:`T` acting on the square wave's odd harmonics
    (:math:`i = K_f s^2 T r + T F_c\\,\\mathrm{sgn}(\\dot r)` for a loop that never sticks);
    sticking takes part of it back.

    Parameters
    ----------
    run : SimulationResult
        The PD-only run of the chapter.
    inertial_a : float
        :math:`K_f A\\omega_0^2`, A.
    coulomb_a : float
        :math:`F_c`, A.
    fs_hz : float
        The loop's sample rate, Hz.

    Returns
    -------
    dict
        ``simulated``, ``formula``, ``with_T1``, ``linear`` (A), ``T1`` (|T(jω0)|) and
        ``peak`` (the sampled loop's peak, a ``closed_loop_peak``-like result).
    """
    from shaketable_lab.model.control_design import PAPER_GAINS, peak_magnitude
    from shaketable_lab.model.sampled_loop import sampled_closed_loop_transfer_function

    loop_z = sampled_closed_loop_transfer_function(PAPER_GAINS, fs_hz)

    def T(f_hz):
        return complex(loop_z(np.exp(2j * np.pi * f_hz / fs_hz)))

    simulated = run.metrics().rms_current_a
    formula = np.sqrt(inertial_a ** 2 / 2 + coulomb_a ** 2)
    with_T1 = np.sqrt((abs(T(1.0)) * inertial_a) ** 2 / 2 + coulomb_a ** 2)
    odd = np.arange(1, int(fs_hz / 2), 2)  # the square wave's odd harmonics below Nyquist
    square = sum(abs(T(k)) ** 2 * (4 * coulomb_a / (np.pi * k)) ** 2 / 2 for k in odd)
    linear = np.sqrt((abs(T(1.0)) * inertial_a) ** 2 / 2 + square)
    return {"simulated": float(simulated), "formula": float(formula), "with_T1": float(with_T1),
            "linear": float(linear), "T1": abs(T(1.0)), "peak": peak_magnitude(loop_z, f_min_hz=0.1)}
