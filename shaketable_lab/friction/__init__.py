"""Friction: the laws the simulator compiles, and the open-loop experiments that show them.

* ``laws`` — Coulomb, viscous, Stribeck (with sticking) and LuGre (the bristle state) behind
  one small dataclass, as plain functions the simulator's kernel compiles; every public name is
  re-exported here;
* ``experiments`` — the open-loop LuGre experiments of the 1995 paper (presliding, frictional
  lag, break-away versus force rate, stick–slip), imported as
  ``shaketable_lab.friction.experiments``.
"""

from shaketable_lab.friction import laws
from shaketable_lab.friction.laws import *  # noqa: F401,F403 (the names of __all__)

__all__ = [*laws.__all__]
