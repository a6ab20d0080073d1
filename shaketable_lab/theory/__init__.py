"""Closed-form predictions the book derives and checks against the simulator.

Everything here is pencil-and-paper analysis of the continuous PD loop with
Coulomb friction, in the current-equivalent units of :mod:`shaketable_lab.simulation`:

.. math:: K_f \\ddot x = K_P e + K_D \\dot e + FF\\,\\mathrm{sgn}(\\dot r) - F_c\\,\\mathrm{sgn}(\\dot x),
          \\qquad e = r - x, \\qquad r = A\\sin\\omega_0 t .

* **The harmonic formula.** While the stage slides, friction minus
  feedforward is (to first order) a square wave
  :math:`(FF - F_c)\\,\\mathrm{sgn}(\\cos\\omega_0 t)` entering at the current
  junction, where the loop passes it to the position through the *process
  sensitivity* :math:`P_s(s) = 1/(K_f s^2 + K_D s + K_P)`.  The Fourier
  series of the square wave then gives, for odd :math:`k \\ge 3`,
  :math:`|Y_k| = \\tfrac{4|F_c - FF|}{\\pi k}\\,|P_s(jk\\omega_0)|` and zero for even
  :math:`k` (:func:`predicted_harmonics`; complex values, the fundamental
  and a model of the stick phase in :func:`predicted_spectrum`).
* **The describing function of sgn** from the Fourier integral
  (:func:`sign_fourier_coefficients`, :func:`sign_hosidf`), friction as an
  equivalent viscous damping (:func:`friction_equivalent_damping`) and the
  first-harmonic balance of the loop (:func:`harmonic_balance_fundamental`).
* **The stick condition.** At a reversal the stage decelerates at about the
  reference's :math:`a = A\\omega_0^2`, so the drive at the instant the velocity
  reaches zero is :math:`i_0 \\approx F_c - 2FF - K_f a` (:func:`stick_current_a`);
  static friction can hold it only if :math:`|i_0| \\le F_c`, i.e.
  :math:`F_c - FF \\ge K_f a/2` (:func:`stick_threshold_a`,
  :func:`sticks_at_reversal`, :func:`no_stick_ff_a`).
* **The stick time.** Once stuck, the drive must change by
  :math:`\\Delta i = 2(F_c - FF) - K_f a` before the stage breaks away the
  other way; the error grows as :math:`a t^2/2` while the stage stands still,
  so the PD current changes by :math:`K_P a t^2/2 + K_D a t`
  (:func:`stick_ramp_current_a`) and the stick lasts the positive root of
  :math:`K_P a t^2/2 + K_D a t = \\Delta i` (:func:`stick_time_s`).

These are approximations — the friction's edges are put at the reference's
reversals, the error's slope is taken as zero at the stick instant, the
sampling is ignored — and the book shows by how much each one misses.

**Checks against the simulator.**  :func:`measured_sticks` reads the stick
phases off a simulated record (the samples over which the position does not
change); :func:`stick_table`, :func:`harmonic_table` and
:func:`harmonic_formula_error` run the simulator and set its numbers beside
the predictions, as the chapters' tables and figures show them.

The package ``shaketable_lab.theory`` holds one submodule per part: ``loop`` (process
sensitivity, tracking response), ``describing_function`` (sgn), ``harmonics`` (the harmonic
formula, the predicted spectrum), ``sticking``, ``balance`` and ``checks`` (the tables
against the simulator); every public name is re-exported here.
"""

from shaketable_lab.theory.balance import friction_equivalent_damping, harmonic_balance_fundamental
from shaketable_lab.theory.checks import (fundamental_table, harmonic_formula_error, harmonic_table,
                                          stick_table)
from shaketable_lab.theory.describing_function import (sign_describing_function,
                                                       sign_fourier_coefficients, sign_hosidf)
from shaketable_lab.theory.harmonics import (friction_waveform, predicted_harmonics,
                                             predicted_spectrum)
from shaketable_lab.theory.loop import process_sensitivity, tracking_response
from shaketable_lab.theory.sticking import (StickPhases, measured_sticks, no_stick_ff_a,
                                            stick_current_a, stick_ramp_current_a,
                                            stick_threshold_a, stick_time_s, sticks_at_reversal)

__all__ = ["process_sensitivity", "sign_fourier_coefficients", "sign_describing_function",
           "sign_hosidf", "tracking_response", "predicted_harmonics", "predicted_spectrum",
           "friction_waveform", "friction_equivalent_damping", "harmonic_balance_fundamental",
           "stick_threshold_a", "sticks_at_reversal", "stick_current_a", "no_stick_ff_a",
           "stick_time_s", "stick_ramp_current_a", "StickPhases", "measured_sticks", "stick_table",
           "harmonic_table", "fundamental_table", "harmonic_formula_error"]
