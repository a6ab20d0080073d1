"""The table and its controller: the plant (Eq. 9–10), table presets and their limits, the PD design.

Four submodules, every public name re-exported here:

* ``plant`` — the shake-table parameters, the open-loop gain K_f (Eq. 10) and the
  transfer function X/I (Eq. 9);
* ``tables`` — table presets (a Shake Table II–class table, every constant cited) and their
  limits (:class:`TableLimits`);
* ``control_design`` — PD gains from ζ and f_n, the continuous closed-loop and target
  transfer functions, the step response, the noise current;
* ``sampled_loop`` — the loop the simulator runs: its exact poles, Jury conditions, stability
  limits (with a transport delay too) and discrete transfer function.

Nothing here simulates: the sampled loop with friction runs in :mod:`shaketable_lab.simulation`.
"""

from shaketable_lab.model import control_design, plant, sampled_loop, tables
from shaketable_lab.model.control_design import *  # noqa: F401,F403 (the names of __all__)
from shaketable_lab.model.plant import *  # noqa: F401,F403
from shaketable_lab.model.sampled_loop import *  # noqa: F401,F403
from shaketable_lab.model.tables import *  # noqa: F401,F403

__all__ = [*plant.__all__, *tables.__all__, *control_design.__all__, *sampled_loop.__all__]
