"""The interactive lab: ipywidgets explorers, alive in JupyterLab and in the static HTML book.

* ``model`` — :class:`LabModel`, the computations behind the sliders (no widgets): the FF = 0
  baseline and the J(FF) curve are cached per model setting, so moving the FF gain costs one
  simulation and one analysis.
* ``figure`` — ``LabFigure``, the four panels, redrawn by blitting while only FF moves.
* ``controls`` — the table ``CONTROLS`` of ``Control`` rows (setting, label, unit, scale,
  range), from which the explorer and the static lab are built;
* ``explorer`` — :class:`LabExplorer`: sliders with text boxes for friction, noise, FF gain,
  reference frequency and amplitude, η, the number of periods and the derivative filter; a
  button that runs the tuning of Fig. 2 and moves the FF slider to FF*; metrics and
  plain-language notes for the edge cases.
* ``static`` — the fallback without a kernel: range inputs over a grid of precomputed frames,
  for the HTML book.

Every public name is re-exported here.
"""

from shaketable_lab.widgets.controls import CONTROLS, ETA_CHOICES, FILTER_CHOICES
from shaketable_lab.widgets.explorer import LabExplorer, show_ff_study, show_lab
from shaketable_lab.widgets.model import FS_HZ, LabModel, LabNote, LabSettings, LabView, allowed_f0
from shaketable_lab.widgets.static import (FRAME_BUDGET, STATIC_DPI, STATIC_GRIDS, frame_alt_texts,
                                           render_static_frames, static_fallback_html)

__all__ = ["LabSettings", "LabModel", "LabView", "LabNote", "LabExplorer", "allowed_f0",
           "STATIC_GRIDS", "FRAME_BUDGET", "STATIC_DPI", "frame_alt_texts", "render_static_frames",
           "static_fallback_html", "show_lab", "show_ff_study", "FS_HZ", "ETA_CHOICES",
           "FILTER_CHOICES", "CONTROLS"]
