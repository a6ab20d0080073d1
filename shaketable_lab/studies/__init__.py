"""Studies beyond the paper: model mismatch, the linear error, and the operating map.

* :func:`model_mismatch` — tune FF on the Coulomb model, then apply it to
  plants whose friction is viscous or Stribeck: how much of the harmonic
  content and tracking error is removed when the model is wrong?
* :func:`controller_comparison` — PD, PD + friction FF, and PD + friction
  FF + reference-acceleration FF :math:`K_f\\ddot r` on the same plant: the
  error left after friction compensation is linear (the closed loop's
  amplitude and phase error at f0), and the acceleration feedforward removes it.
* :func:`operating_map` — the loop on a grid of excitation frequencies
  :math:`f_0` and amplitudes :math:`A` (HOSIDFs are functions of both):
  harmonics, the cost J (Eq. 7), the tracking error with and without the
  feedforward, and the stick time, with one batch simulation per grid point.
* :func:`ff_optimum_survey` — :math:`FF^*` tuned at several operating points
  for several friction laws: does the optimum move with :math:`(f_0, A)`?

Pencil-and-paper companions, checked in chapter 10 of the book:

* :func:`effective_friction_levels` — the *effective Coulomb level* each
  harmonic sees.  Write the friction along the stage's steady velocity
  :math:`v(\\theta)` as a Fourier series and divide its k-th coefficient by
  that of :math:`\\mathrm{sgn}(\\dot r)`: :math:`F_{\\mathrm{eff},k}`.  For
  Coulomb friction in phase with the reference it is :math:`F_c` for every
  odd k; a viscous term changes only k = 1; a Stribeck dip raises it most at
  high k and low speed; a lagging stage turns it into :math:`F_c e^{-jk\\varphi}`.
* :func:`predicted_friction_harmonics` — the harmonic formula of
  :func:`shaketable_lab.theory.predicted_harmonics` with :math:`F_c` replaced
  by :math:`F_{\\mathrm{eff},k}`:
  :math:`|Y_k| = \\tfrac{4}{\\pi k}|F_{\\mathrm{eff},k} - FF|\\,|P_s(jk\\omega_0)|`.
* :func:`predicted_ff_optimum` — the FF that minimises the sum of those
  predicted harmonics (Eq. 7 when every odd harmonic is significant).
* :func:`linear_error_rms_m`, :func:`predicted_fundamental`,
  :func:`velocity_dither_m_s` — the linear tracking error, the fundamental
  with a viscous term, and the stage-velocity dither the sensor noise makes
  through the unfiltered D term.
* :func:`stick_time_per_reversal_s` — the stick time measured in a run.

The package ``shaketable_lab.studies`` holds one submodule per study: ``mismatch`` (a wrong
friction model, the three controllers, the studies' sensor noise ``DEFAULT_NOISE_M``),
``linear_error`` (the linear error, the fundamental and the loop's lag, the noise's share and
the velocity dither), ``friction_levels`` (the effective Coulomb levels, predicted and
measured, the harmonics and FF they predict), ``runs`` (the periods of a run, the measured
stick time, the prediction-versus-simulator row), ``operating`` (the operating map) and
``ff_survey`` (FF* across the map); every public name is re-exported here.
"""

from shaketable_lab.studies.ff_survey import FFOptimum, ff_optimum_survey
from shaketable_lab.studies.friction_levels import (effective_friction_levels,
                                                    measured_friction_levels, predicted_ff_optimum,
                                                    predicted_friction_harmonics,
                                                    stribeck_level_formula)
from shaketable_lab.studies.linear_error import (linear_error_rms_m, loop_lag_deg,
                                                 noise_error_rms_m, predicted_fundamental,
                                                 velocity_dither_m_s)
from shaketable_lab.studies.mismatch import (DEFAULT_NOISE_M, MismatchCase, controller_comparison,
                                             model_mismatch)
from shaketable_lab.studies.operating import OperatingMap, operating_map
from shaketable_lab.studies.runs import comparison_row, default_periods, stick_time_per_reversal_s

__all__ = ["MismatchCase", "model_mismatch", "controller_comparison", "comparison_row",
           "default_periods", "stick_time_per_reversal_s", "linear_error_rms_m",
           "predicted_fundamental", "loop_lag_deg", "noise_error_rms_m", "velocity_dither_m_s",
           "effective_friction_levels", "stribeck_level_formula", "predicted_friction_harmonics",
           "predicted_ff_optimum", "measured_friction_levels",
           "OperatingMap", "operating_map", "FFOptimum", "ff_optimum_survey"]
