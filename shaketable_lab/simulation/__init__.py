"""Simulation: the sampled-data closed loop with friction, its inputs and a practice table.

* ``run`` — :func:`simulate` and :func:`simulate_batch`, built from ``settings`` (the checked
  settings of one run and their limits), ``results`` (result types and tracking metrics) and
  ``budgets`` (memory and work of a run, the LuGre sub-steps; the loop's stability with a delay
  is :mod:`shaketable_lab.model.sampled_loop`); the compiled loop itself is ``_kernel`` (numba, loaded on the first
  run) with its source-stamped cache ``_numba_cache``;
* ``signals`` — sine and sampled references with their derivatives, seeded sensor noise;
* ``mystery`` — a seeded table with hidden parameters that returns only what a real table's
  export holds, imported as ``shaketable_lab.simulation.mystery``.

The public names of ``run``, ``settings``, ``results``, ``budgets`` and ``signals`` are
re-exported here.
"""

from shaketable_lab.simulation import budgets, results, run, settings, signals
from shaketable_lab.simulation.budgets import *  # noqa: F401,F403 (the names of __all__)
from shaketable_lab.simulation.results import *  # noqa: F401,F403
from shaketable_lab.simulation.run import *  # noqa: F401,F403
from shaketable_lab.simulation.settings import *  # noqa: F401,F403
from shaketable_lab.simulation.signals import *  # noqa: F401,F403

__all__ = [*run.__all__, *settings.__all__, *results.__all__, *budgets.__all__, *signals.__all__]
