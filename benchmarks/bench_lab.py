"""Latency of the lab's sliders: compute and redraw timed separately, medians.

The baseline, measured in the same run, is what a naive explorer would do:
build a fresh figure for every update (``fig5_harmonics`` + ``fig6_time_response``
rendered to PNG) instead of updating the artists of one figure.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from shaketable_lab.figures import fig5_harmonics, fig6_time_response
from shaketable_lab.figures.style import figure_png
from shaketable_lab.widgets import LabExplorer

GOALS = {"ff_compute_s": 0.050, "ff_total_s": 0.200, "model_total_s": 1.0}


def run(n_ff=25, n_model=6) -> dict:
    lab = LabExplorer(debounce_s=0)
    for v in (0.5, 1.0):  # warm-up
        lab.ff.value = v
    compute, redraw, total = [], [], []
    for v in np.linspace(0.1, 4.0, n_ff):
        lab.ff.value = float(round(v, 2))
        compute.append(lab.last_timing["compute_s"])
        redraw.append(lab.last_timing["redraw_s"])
        total.append(lab.last_timing["total_s"])
    model_total, model_compute = [], []
    for fc in np.linspace(1.0, 3.5, n_model):
        lab.coulomb.value = float(round(fc, 1))
        model_total.append(lab.last_timing["total_s"])
        model_compute.append(lab.last_timing["compute_s"])
    view = lab.last_view
    naive = []
    for _ in range(5):
        t0 = time.perf_counter()
        figure_png(fig5_harmonics(view.analysis_uncompensated, view.analysis_compensated))
        figure_png(fig6_time_response(view.uncompensated, view.compensated))
        naive.append(time.perf_counter() - t0)
    med = statistics.median
    return {
        "ff_compute_s": med(compute), "ff_redraw_s": med(redraw), "ff_total_s": med(total),
        "model_compute_s": med(model_compute), "model_total_s": med(model_total),
        "naive_redraw_s": med(naive), "redraw_ratio": med(naive) / med(redraw),
    }
