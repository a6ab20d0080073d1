"""Earthquakes: ground motions, their response spectra, and their replay on the table.

Four submodules, every public name re-exported here: ``ground_motion`` (El Centro 1940, PEER
``.AT2`` and plain files, seeded Kanai–Tajimi / Clough–Penzien motion), ``response_spectra``
(exact piecewise-linear pseudo-acceleration spectra), ``command`` and ``controllers`` (the
replay, below).

Replaying an earthquake on the table, from a ground motion to a command, and controllers compared.

The chain, each step documented where it happens:

1. **Scale** the record's acceleration (``scale``, or ``fit_stroke``: the
   largest scale whose displacement peaks at ``stroke_fraction`` of the
   stroke), and optionally play it ``time_scale`` times slower
   (similitude: displacement kept, velocity ÷ λ, acceleration ÷ λ²).
2. **Baseline correction and integration**: the record is padded with
   ``pad_s`` of zeros at both ends and integrated twice in the frequency
   domain, :math:`D(\\omega) = -A(\\omega)\\,|H_{hp}(\\omega)|^2/\\omega^2`, where
   :math:`|H_{hp}|^2` is a zero-phase 4th-order Butterworth high-pass with its
   corner at ``highpass_hz`` (the magnitude of a forward-backward pass).
   That removes the drift a raw double integration of a record with a tiny
   offset produces, at the price of the content below the corner; a
   half-cosine ramp over each padding brings the command to rest at zero at
   both ends (the zero-phase filter's response reaches into the padding).
3. **At the controller rate**: the record's acceleration is interpolated
   linearly between its samples (the assumption the response spectrum makes
   too), high-passed and integrated on the controller's grid, and the
   command's velocity and acceleration come from the same spectrum as its
   displacement, so the three are consistent.
4. **Limits**: stroke, velocity, acceleration and the current the
   acceleration alone needs (:math:`K_f|a| + F_c`) are checked before any run.
5. **Controllers** (:func:`replay`): PD; PD + the paper's friction
   feedforward FF·sgn(ṙ); + the reference-acceleration feedforward
   :math:`K_f\\ddot r`; and iterative drive correction (ILC) over repeated runs,
   :math:`d_{j+1} = Q\\,(d_j + \\gamma\\, e_j)` with the error
   :math:`e_j = r - y_j` measured on run j, a learning gain γ, and a
   zero-phase Butterworth low-pass Q (:func:`ilc_update`).
6. **Achieved acceleration** from the model at the simulator's rate:
   :math:`\\ddot x_k = (i_k - F_k)/K_f` with the current and the friction at
   each sample instant (not a differentiated, decimated position), and its
   response spectrum against the target's (the scaled record itself, before
   the baseline correction).

The submodule ``command`` holds (steps 1–4: the
command, its scaling, baseline correction and limits, and the constants
:data:`~shaketable_lab.earthquakes.command.DEFAULT_STROKE_M`,
:data:`~shaketable_lab.earthquakes.command.MIN_COMMAND_M` and
:data:`~shaketable_lab.earthquakes.command.MAX_COMMAND_M`);  ``controllers`` (steps 5–6: the
controllers, ILC, :data:`~shaketable_lab.earthquakes.controllers.CONTROLLERS` and the spectrum
comparisons).
"""

from shaketable_lab.earthquakes.command import (DEFAULT_STROKE_M, MAX_COMMAND_M, MIN_COMMAND_M,
                                                CommandLimits, TableCommand, double_integral,
                                                table_command)
from shaketable_lab.earthquakes.controllers import (CONTROLLERS, RatioStudy, ReplayResult,
                                                    compare_controllers, ilc_update, replay,
                                                    spectrum_ratio_study)
from shaketable_lab.earthquakes.ground_motion import (MAX_PGA_G, G, GroundMotion, el_centro_1940,
                                                      kanai_tajimi, read_at2, read_plain)
from shaketable_lab.earthquakes.response_spectra import (SAMPLES_PER_PERIOD, ResponseSpectrum,
                                                         default_periods, response_spectrum)

__all__ = ["G", "MAX_PGA_G", "GroundMotion", "el_centro_1940", "kanai_tajimi", "read_at2",
           "read_plain", "ResponseSpectrum", "response_spectrum", "default_periods",
           "SAMPLES_PER_PERIOD", "CommandLimits", "TableCommand", "table_command", "double_integral", "ReplayResult",
           "replay", "ilc_update", "compare_controllers", "spectrum_ratio_study", "RatioStudy",
           "CONTROLLERS", "DEFAULT_STROKE_M", "MIN_COMMAND_M", "MAX_COMMAND_M"]
