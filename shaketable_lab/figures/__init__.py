"""Figures: one style, the paper's figures and the book's plots, each with its alt text.

* ``style`` — the one figure style (opaque white background, units on every axis), PNG display
  in IPython, and the one-sentence alt text every figure carries;
* ``artists`` — the artist groups Fig. 5 and Fig. 6 are drawn with, which the lab redraws;
* ``paper`` — Fig. 5, Fig. 6 and the book's first plots (step and Bode responses, the cost
  curve, the F-test, static HOSIDFs, friction laws, tracking and stick–slip), re-exported here;
* ``diagrams`` — Fig. 1–4, drawn from code;
* one submodule per topic of the book's new figures: ``design``, ``analytic``, ``noise``,
  ``reproduction``, ``operating``, ``real_table``, ``earthquake``.

Nothing here computes results: every function takes what the library computed.
"""

from shaketable_lab.figures import paper
from shaketable_lab.figures.artists import ExplorerFigure, HarmonicPlot, TimeResponsePlot
from shaketable_lab.figures.paper import *  # noqa: F401,F403 (the names of __all__)

__all__ = ["HarmonicPlot", "TimeResponsePlot", "ExplorerFigure", *paper.__all__]
