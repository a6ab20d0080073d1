"""Chapter 8 (results): reference answers of the exercises."""

from __future__ import annotations

from scipy.optimize import brentq

from shaketable_lab.course import exercise
from shaketable_lab.model.plant import PlantParameters
from shaketable_lab.reproduction import compare_compensation, predicted_tracking_error
from shaketable_lab.theory import (predicted_harmonics, process_sensitivity,
                                   sign_fourier_coefficients)
from shaketable_lab.tuning import tune_feedforward

__all__: list[str] = []

RMS_SPEC_MM = 0.40
"""Exercise 8.9: the RMS tracking error the table must meet at the paper's point, mm."""

RMS_SPEC_F0_MM = 0.50
"""Exercise 8.10: the RMS tracking error allowed at A = 10 cm with FF = F_c, mm."""


def _half_amplitude():
    return compare_compensation(amplitude_m=0.05)


@exercise("8.1", title="Suppression at ±0.1 mm of noise", unit="×", rtol=0.02, tier="understand",
          hint="Sum the harmonic amplitudes k >= 2 of the run without feedforward and divide by "
               "the same sum with FF*, both on the ±0.1 mm record.")
def _suppression_noisy():
    return compare_compensation(noise_m=1e-4).suppression


@exercise("8.2", title="RMS error in % of A at A = 5 cm", unit="% of A", rtol=0.02,
          tier="understand",
          hint="The error of the run without feedforward, in percent of the 5 cm amplitude; the "
               "friction part of it does not shrink with A.",
          slips={"that is the error in mm; the exercise asks for it in % of the 5 cm amplitude":
                 lambda: 1e3 * _half_amplitude().uncompensated.metrics().rms_error_m,
                 "that is the run with feedforward; the exercise asks for the one without":
                 lambda: _half_amplitude().compensated.metrics().rms_error_percent})
def _rms_half_amplitude():
    return _half_amplitude().uncompensated.metrics().rms_error_percent


@exercise("8.3", title="Peak-error reduction at A = 5 cm", unit="percentage points", rtol=0.02,
          tier="understand",
          hint="A difference of two peak errors, each in % of the 5 cm amplitude — not a ratio.",
          slips={"that is the relative change of the peak error; the exercise asks for the "
                 "difference in percentage points of A":
                 lambda: 100.0 * (1.0 - _half_amplitude().compensated.metrics().max_error_m
                                  / _half_amplitude().uncompensated.metrics().max_error_m),
                 "that is the 10 cm case of the chapter; the exercise asks for A = 5 cm":
                 lambda: (compare_compensation().uncompensated.metrics().max_error_percent
                          - compare_compensation().compensated.metrics().max_error_percent)})
def _peak_points():
    c = _half_amplitude()
    return c.uncompensated.metrics().max_error_percent - c.compensated.metrics().max_error_percent


@exercise("8.4", title="The third harmonic by hand at 2 Hz", unit="µm", rtol=0.02,
          tier="understand",
          hint="The square wave's third coefficient times F_c, times the process sensitivity at "
               "three times the new fundamental.",
          slips={"that is the 1 Hz value of the chapter's table; the exercise asks for f0 = 2 Hz":
                 lambda: 1e6 * float(predicted_harmonics(coulomb_a=2.0, ff_gain=0.0)[3])})
def _y3_by_hand():
    return 1e6 * float(predicted_harmonics(coulomb_a=2.0, ff_gain=0.0, f0_hz=2.0)[3])


@exercise("8.5", title="The residual as a gain error at A = 5 cm", unit="A", rtol=0.05,
          tier="understand",
          hint="Invert the harmonic formula at k = 3 for the gain error, using the third harmonic "
               "of the noise-free compensated run at 5 cm.",
          slips={"that is the 10 cm residual of the chapter; the exercise asks for A = 5 cm":
                 lambda: (compare_compensation(noise_m=0.0).analysis_compensated.amplitude[3]
                          / (sign_fourier_coefficients(3)[3]
                             * abs(complex(process_sensitivity(3.0)))))})
def _equivalent_gain_error():
    c = compare_compensation(noise_m=0.0, amplitude_m=0.05)
    y3 = float(c.analysis_compensated.amplitude[3])
    return y3 / (sign_fourier_coefficients(3)[3] * abs(complex(process_sensitivity(3.0))))


@exercise("8.6", title="FF* on the 2π plant", kind="choice", choices=("same", "larger", "smaller"),
          tier="understand",
          hint="Where do friction and feedforward meet, and in which unit? A change of K_f moves "
               "the gains and the harmonics' size, not necessarily their zero.")
def _ff_2pi():
    ff_2pi = tune_feedforward(plant=PlantParameters(lead_screw_2pi=True), noise_m=1e-5,
                              seed=2019).ff_opt
    ff_paper = tune_feedforward(noise_m=1e-5, seed=2019).ff_opt
    ratio = ff_2pi / ff_paper
    if abs(ratio - 1.0) < 0.02:
        return "same"
    return "larger" if ratio > 1.0 else "smaller"


@exercise("8.7", title="The error budget, written once", unit="mm", rtol=0.01, tier="implement",
          hint="Three parts in quadrature: the loop's own error at f0, the friction's fundamental "
               "4|F_c − FF|/π through |P_s(jω0)|, and the odd harmonics 3…9 of the harmonic "
               "formula; the RMS is the root of half their summed squares.")
def _rms_half_ff():
    return 1e3 * predicted_tracking_error(ff_gain=1.0).rms_m


def _ff_for_rms_spec():
    """The smallest FF whose predicted RMS error meets RMS_SPEC_MM (the budget falls with FF up to F_c)."""
    return brentq(lambda ff: 1e3 * predicted_tracking_error(ff_gain=ff).rms_m - RMS_SPEC_MM,
                  0.0, 2.0, xtol=1e-9)


@exercise("8.9", title="The smallest feedforward for an RMS specification", unit="A", rtol=0.02,
          tier="design",
          hint="Your budget falls monotonically from FF = 0 to FF = F_c: find where it crosses the "
               "specification.")
def _ff_spec():
    return _ff_for_rms_spec()


@exercise("8.10", title="The highest test frequency for an RMS specification", unit="Hz",
          rtol=0.01, tier="design",
          hint="With FF = F_c only the loop's own error is left; it grows with f0 — find where it "
               "reaches the specification.")
def _f0_spec():
    return brentq(lambda f: 1e3 * predicted_tracking_error(ff_gain=2.0, f0_hz=f).rms_m
                  - RMS_SPEC_F0_MM, 0.1, 10.0, xtol=1e-9)
