"""shaketable_lab — feedforward friction compensation on a shake table by HOSIDFs.

A teaching library that reproduces *Feedforward Friction Compensator Design
for Shake Table System* (Ç.Ü. Müh. Mim. Fak. Dergisi 34(1), 2019).  It is grouped by
domain, and its rooms import one way::

    model, friction -> simulation -> hosidf -> measurements, tuning -> reproduction, studies
        earthquakes beside them; theory (predictions); figures, widgets, course, cli on top

``import shaketable_lab`` loads nothing heavy: the names below are imported
from their modules on first use.  numba (the simulator's compiled kernel)
loads on the first run, matplotlib with :mod:`shaketable_lab.figures`,
ipywidgets with :mod:`shaketable_lab.widgets`.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

# name -> module that owns it; imported on first use (PEP 562), so that ``import shaketable_lab``
# (and the command line's signal handling in ``__main__``) loads nothing heavy, not even numpy
_EXPORTS = {
    "PAPER_GAINS": "model.control_design", "PDGains": "model.control_design", "design_pd": "model.control_design",
    "Coulomb": "friction", "Friction": "friction", "LuGre": "friction",
    "NoFriction": "friction", "Stribeck": "friction", "Viscous": "friction",
    "PAPER_PLANT": "model.plant", "PlantParameters": "model.plant",
    "SampledReference": "simulation.signals", "SineReference": "simulation.signals",
    "simulate": "simulation.run", "simulate_batch": "simulation.run",
    "SHAKE_TABLE_II": "model.tables",
}

__all__ = [
    "PAPER_GAINS", "PAPER_PLANT", "PDGains", "PlantParameters", "design_pd",
    "Coulomb", "Friction", "LuGre", "NoFriction", "Stribeck", "Viscous", "SHAKE_TABLE_II",
    "SampledReference", "SineReference", "simulate", "simulate_batch", "__version__",
]

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (a few ms)
if TYPE_CHECKING:  # what type checkers and IDEs see; at run time __getattr__ loads these
    from shaketable_lab.friction import Coulomb, Friction, LuGre, NoFriction, Stribeck, Viscous
    from shaketable_lab.model.control_design import PAPER_GAINS, PDGains, design_pd
    from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters
    from shaketable_lab.model.tables import SHAKE_TABLE_II
    from shaketable_lab.simulation import simulate, simulate_batch
    from shaketable_lab.simulation.signals import SampledReference, SineReference


def __getattr__(name: str):
    owner = _EXPORTS.get(name)
    if owner is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{owner}", __name__), name)
    globals()[name] = value  # later lookups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
