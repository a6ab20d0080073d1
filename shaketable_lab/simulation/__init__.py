"""Simulation: the sampled-data closed loop with friction, its inputs and a practice table.

* ``run`` — :func:`simulate` and :func:`simulate_batch`, built from ``settings`` (the checked
  settings of one run), ``results`` (result types and tracking metrics), ``delay`` (the loop's
  poles and stability limit with a transport delay) and ``budgets`` (memory and work of a run,
  the LuGre sub-steps); the compiled loop itself is ``_kernel`` (numba, loaded on the first
  run) with its source-stamped cache ``_numba_cache``;
* ``signals`` — sine and sampled references with their derivatives, seeded sensor noise;
* ``mystery`` — a seeded table with hidden parameters that returns only what a real table's
  export holds, imported as ``shaketable_lab.simulation.mystery``.

The public names of ``run`` and ``signals`` are re-exported here.
"""

from shaketable_lab.simulation import run, signals
from shaketable_lab.simulation.run import *  # noqa: F401,F403 (the names of __all__)
from shaketable_lab.simulation.signals import *  # noqa: F401,F403

__all__ = [*run.__all__, *signals.__all__]
