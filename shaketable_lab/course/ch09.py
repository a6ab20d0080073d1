"""Chapter 9 (reproducing the paper): reference answers of the exercises."""

from __future__ import annotations

import math

from scipy.optimize import brentq

from shaketable_lab.course import exercise
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters
from shaketable_lab.reproduction import (PAPER, bessel_equivalent_eta, estimated_ff_opt_measured,
                                         ff_conventions, ff_opt_versus_noise,
                                         measured_sign_fourier_coefficients, p_only_loop_poles,
                                         predicted_tracking_error, sign_agreement_probability)
from shaketable_lab.theory import sign_fourier_coefficients

__all__: list[str] = []

FALSE_ALARM_SPEC = 0.07
"""Exercise 9.12: the largest false-alarm rate of the no-Bessel test at η = 0.95 allowed."""


def _closest_row():
    rows = ff_conventions(PAPER["F_c"], simulate_each=False)
    return min(rows, key=lambda c: abs(c.ff_predicted - PAPER["ff_opt"]))


@exercise("9.1", title="The convention closest to 21, without the payload", unit="m/s²",
          rtol=0.01, tier="understand",
          hint="That row's feedforward is an acceleration, F_c/K_f of the 2π plant; K_f is "
               "proportional to the moving mass.",
          slips={"that is the loaded 15 kg table of the chapter's row; the exercise asks for the "
                 "stage without its 7.26 kg of load": lambda: _closest_row().ff_predicted})
def _closest_convention_unloaded():
    row = _closest_row()
    loaded = PlantParameters(lead_screw_2pi=True)
    unloaded = PlantParameters(lead_screw_2pi=True, total_mass_kg=PAPER_PLANT.stage_mass_kg,
                               load_mass_kg=0.0)
    # the row predicts F_c / K_f(2π plant); only K_f changes with the mass
    return row.ff_predicted * loaded.K_f / unloaded.K_f


@exercise("9.2", title="Bessel's correction as a confidence level, N = 4", unit="", rtol=0.002,
          tier="understand",
          hint="Without Bessel the ratio of Eq. 8 grows by N/(N − 1); find the level whose "
               "critical value of the F(2, 2(N − 1)) law is the 0.95 one times (N − 1)/N.",
          slips={"that is the chapter's N = 9; the exercise asks for N = 4 periods":
                 lambda: bessel_equivalent_eta(0.95, 9)})
def _bessel_eta():
    return bessel_equivalent_eta(0.95, 4)


@exercise("9.3", title="The sign at peak speed", unit="", rtol=0.01, tier="understand",
          hint="The true step is the peak velocity times T; the noise difference is triangular "
               "on (−2a, 2a).")
def _sign_at_peak():
    return sign_agreement_probability(0.1 * 2 * math.pi * 1.0 / 10_000.0, 7e-5)


@exercise("9.4", title="FF* in closed form at ±45 µm", unit="A", rtol=0.01, tier="understand",
          hint="Check β <= 1 first; then the k = 3 estimate is quadratic in a/(A ω0 T).",
          slips={"that is the ±50 µm value of the chapter's table; the exercise asks for ±45 µm":
                 lambda: estimated_ff_opt_measured(5e-5, coulomb_a=2.0)})
def _closed_form_45():
    return estimated_ff_opt_measured(4.5e-5, coulomb_a=2.0)


@exercise("9.5", title="F_c = 3 A at ±30 µm", unit="A", rtol=0.03,
          tier="understand",
          hint="The median over the seeds 0–3 of a tuning with F_c = 3 A; the estimate is "
               "proportional to F_c.")
def _fc3_30um():
    return float(ff_opt_versus_noise([3e-5], seeds=(0, 1, 2, 3), coulomb_a=3.0).median[0])


@exercise("9.6", title="The P-only loop at half the gain", unit="Hz", rtol=0.01,
          tier="understand",
          hint="K_f s² + K_P = 0 has imaginary poles; their frequency goes with the square root "
               "of K_P.",
          slips={"that is the paper's full K_P; the exercise asks for half of it":
                 lambda: float(p_only_loop_poles(PAPER["K_P"], K_f=PAPER_PLANT.K_f,
                                                 fs_hz=None)[0].imag.max()) / (2 * math.pi)})
def _p_only_frequency():
    s, _ = p_only_loop_poles(PAPER["K_P"] / 2.0, K_f=PAPER_PLANT.K_f, fs_hz=None)
    return float(s.imag.max()) / (2 * math.pi)


@exercise("9.7", title="Capstone: the noise that gives 21", unit="µm", rtol=0.01,
          tier="understand",
          hint="On the chapter's grid of noise levels (seeds 0–3), the level whose median FF* "
               "lies nearest 21 A.")
def _capstone_noise():
    return 1e6 * ff_opt_versus_noise().closest_noise_m(21.0)


def _tuned_ff_70():
    from shaketable_lab.reproduction import compare_compensation

    return compare_compensation(noise_m=7e-5, ff_sign="measured", seed=3, ff_max=40.0).tuning.ff_opt


def _rms_measured(ff_gain):
    g = measured_sign_fourier_coefficients(7e-5)
    return 1e3 * predicted_tracking_error(ff_gain=ff_gain, ff_coefficients=g).rms_m


@exercise("9.9", title="What the paper's FF = 21 costs under the measured sign", unit="mm",
          rtol=0.03, tier="understand",
          hint="The quadrature budget of Chapter 8 with the sign function's coefficients b_k "
               "replaced by the measured sign's g_k at ±70 µm.",
          slips={"that is the tuned FF* of the chapter's case; the exercise asks for FF = 21 A":
                 lambda: _rms_measured(_tuned_ff_70())})
def _rms_measured_21():
    return _rms_measured(PAPER["ff_opt"])


@exercise("9.10", title="The measured sign's coefficients by quadrature", unit="", rtol=0.01,
          tier="implement",
          hint="Average the sign over the noise first (ḡ = 2P − 1 of the true step), then take "
               "the sine-series coefficient over a period and divide by 4/(πk).",
          slips={"that is the closed form 2β²/5, which holds only for β <= 1":
                 lambda: 2 * (0.1 * 2 * math.pi * 1e-4 / (2 * 2e-5)) ** 2 / 5})
def _g3_quadrature():
    g = measured_sign_fourier_coefficients(2e-5)
    return float(g[3] / sign_fourier_coefficients(3)[3])


@exercise("9.11", title="The sensor an unbiased measured-sign tuning needs", unit="µm",
          rtol=0.01, tier="design",
          hint="FF* ≈ F_c b_3/g_3 with g_3 by quadrature; find the noise at which it reaches "
               "1.1 F_c — at small noise (β > 1) the closed form does not hold.",
          slips={"that is the closed form, which assumes β <= 1; at this noise β > 1":
                 lambda: 1e6 * 0.1 * 2 * math.pi * 1e-4 * math.sqrt(1.1 / 10.0)})
def _noise_spec():
    return 1e6 * brentq(lambda a: estimated_ff_opt_measured(a) - 1.1 * PAPER["F_c"], 1e-7, 4e-5,
                        xtol=1e-12)


@exercise("9.12", title="Periods enough for either reading of Eq. 4", unit="periods", atol=0.5,
          tier="design",
          hint="The no-Bessel test at η = 0.95 has the false-alarm rate 1 − η'(N); it falls "
               "towards 5 % as N grows.")
def _periods_spec():
    n = 2
    while 1.0 - bessel_equivalent_eta(0.95, n) > FALSE_ALARM_SPEC:
        n += 1
    return n
