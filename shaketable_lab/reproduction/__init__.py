"""The paper's numbers against ours, and the investigation of its FF* = 21.

:func:`reproduce` runs the paper's whole pipeline with its parameters
(Section 5: M_t = 15 kg, P_b = 0.0127 m/rev, K_t = 0.360 N·m/A, ζ = 0.75,
f_n = 15 Hz, Coulomb friction F_c = 2, a 10 cm sinusoid, sensor noise) and
returns a paper-versus-ours table; :func:`compare_compensation`,
:func:`predicted_tracking_error`, :func:`residual_harmonics` and
:func:`reversal_lag_harmonics` back the results chapter.

The paper reports FF* = 21 for F_c = 2.  In a model where friction and
feedforward share units and summing junction, and the feedforward takes its
sign from the reference velocity, FF = F_c cancels the friction exactly
whatever the units: the harmonics vanish and the tuning returns FF* = F_c
(2.0 for F_c = 2, noise-free and with 0.1 mm of noise).  Two families of
readings move FF*:

* **A mismatch of units or wiring** between the friction and the feedforward
  path (:func:`ff_conventions`): the 2π of the lead screw, friction as a
  force, a torque or an acceleration, feedforward injected after 1/K_f ...
  Each multiplies FF* by a fixed factor; the simulated rows are *rescalings*
  of the consistent model (predicted = simulated by construction), not
  independent tests.  None gives 21; the closest, feedforward injected as an
  acceleration into the 2π plant, gives :math:`F_c/K_f = 23.7`.
* **The feedforward's sign taken from the measured position**,
  :math:`FF\\,\\mathrm{sgn}(y_k - y_{k-1})` (``ff_sign="measured"``).  With
  uniform noise ±a the sign of the backward difference is right only with
  probability :func:`sign_agreement_probability`; the mean feedforward is a
  smooth function of the velocity (:func:`mean_measured_sign`,
  :func:`measured_sign_fourier_coefficients`) whose harmonics are weak, so
  the tuning raises FF to cancel the friction's third harmonic:
  FF* grows with the noise (:func:`ff_opt_versus_noise`,
  :func:`estimated_ff_opt_measured`) and passes 21 near ±70–80 µm — at the
  price of a tracking error several times larger than without feedforward.

Also here: the Ziegler–Nichols check of the PD gains
(:func:`p_only_loop_poles`, :func:`ziegler_nichols_rows`) and the readings of
the paper's garbled statistics, Eq. 4–6 (:func:`equation_readings`,
:func:`bessel_equivalent_eta`).

The package ``shaketable_lab.reproduction`` holds one submodule per part: ``paper`` (the
paper's numbers), ``table`` (the paper-versus-ours table, :func:`markdown_table`),
``conventions``, ``comparison`` (compensation, error budget, residual harmonics),
``measured_sign``, ``gains`` and ``readings``; every public name is re-exported here.
"""

from shaketable_lab.reproduction.comparison import (CompensationComparison, ResidualCase,
                                                    TrackingErrorPrediction, compare_compensation,
                                                    harmonic_suppression, predicted_tracking_error,
                                                    residual_harmonics, reversal_lag_harmonics,
                                                    reversal_lag_window_s)
from shaketable_lab.reproduction.conventions import Convention, ff_conventions
from shaketable_lab.reproduction.gains import p_only_loop_poles, ziegler_nichols_rows
from shaketable_lab.reproduction.measured_sign import (MEASURED_SIGN_NOISE_LEVELS_M,
                                                       FFOptVersusNoise, SignAgreement,
                                                       estimated_ff_opt_measured,
                                                       ff_opt_versus_noise, mean_measured_sign,
                                                       measured_sign_agreement,
                                                       measured_sign_fourier_coefficients,
                                                       sign_agreement_probability)
from shaketable_lab.reproduction.paper import PAPER, PAPER_NOISE_M, PAPER_STATED_NOISE_M
from shaketable_lab.reproduction.readings import bessel_equivalent_eta, equation_readings
from shaketable_lab.reproduction.table import markdown_table, reproduce

__all__ = ["PAPER", "PAPER_NOISE_M", "PAPER_STATED_NOISE_M", "MEASURED_SIGN_NOISE_LEVELS_M",
           "Convention", "ff_conventions", "harmonic_suppression", "CompensationComparison",
           "compare_compensation", "reproduce", "markdown_table", "TrackingErrorPrediction",
           "predicted_tracking_error", "ResidualCase", "residual_harmonics",
           "reversal_lag_window_s", "reversal_lag_harmonics", "sign_agreement_probability",
           "mean_measured_sign", "SignAgreement", "measured_sign_agreement",
           "measured_sign_fourier_coefficients", "estimated_ff_opt_measured", "FFOptVersusNoise",
           "ff_opt_versus_noise", "p_only_loop_poles", "ziegler_nichols_rows",
           "bessel_equivalent_eta", "equation_readings"]
