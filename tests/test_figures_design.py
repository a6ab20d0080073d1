"""The design chapters' figures: a Figure on white, labelled axes with units, legends clear of data."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from shaketable_lab.figures import design
from shaketable_lab.model.control_design import (PAPER_GAINS, closed_loop_peak,
                                                 closed_loop_transfer_function, second_order_target)
from shaketable_lab.model.sampled_loop import sampled_loop_poles

UNITS = (", s", ", mm", ", m", ", Hz", ", dB", ", A", "rad/s", "dimensionless")


def _figures():
    loop, target = closed_loop_transfer_function(), second_order_target()
    t = np.linspace(0, 0.2, 2001)
    rates = np.geomspace(100, 1000, 20)
    return {
        "friction_error": design.friction_error_figure([("a", t, 1e-4 * np.sin(30 * t)),
                                                        ("b", t, 5e-4 * np.cos(30 * t))]),
        "pole_zero": design.pole_zero_figure([("loop", loop), ("target", target)]),
        "magnitude": design.magnitude_peak_figure([("loop", loop), ("target", target)],
                                                  peaks=[("loop", closed_loop_peak())]),
        "z_plane": design.z_plane_figure([("1 kHz", sampled_loop_poles(PAPER_GAINS, 1000.0)),
                                          ("110 Hz", sampled_loop_poles(PAPER_GAINS, 110.0))]),
        "radius": design.spectral_radius_figure(
            [("unfiltered", rates, [np.abs(sampled_loop_poles(PAPER_GAINS, f)).max() for f in rates])],
            limits=[("limit", 120.5)]),
        "noise": design.noise_current_figure([("formula", [10, 100, 1000], [0.1, 0.3, 2.0]),
                                              ("simulated", [10, 100], [0.1, 0.3])],
                                             unfiltered=[("unfiltered", 6.1)], limits=[("1 A", 1.0)],
                                             marks=[("chosen", 200.0)]),
        "step": design.step_comparison_figure([("simulator", t, 1 - np.exp(-50 * t)),
                                               ("model", t, 1 - np.exp(-50 * t))]),
    }


def test_every_design_figure_is_opaque_and_labelled_with_units():
    for name, fig in _figures().items():
        assert isinstance(fig, Figure), name
        assert fig.get_facecolor()[:4] == (1.0, 1.0, 1.0, 1.0), name
        for ax in fig.axes:
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                assert label and any(u in label for u in UNITS), f"{name}: {label!r}"
            assert ax.get_legend() is not None, name


def test_distinct_curves_have_distinct_styles():
    fig = _figures()["friction_error"]
    lines = [ln for ln in fig.axes[0].get_lines() if ln.get_label() in ("a", "b")]
    assert len(lines) == 2
    assert lines[0].get_color() != lines[1].get_color()
    assert lines[0].get_linestyle() != lines[1].get_linestyle()


def test_z_plane_shows_poles_outside_the_unit_circle():
    fig = design.z_plane_figure([("110 Hz", sampled_loop_poles(PAPER_GAINS, 110.0))])
    ax = fig.axes[0]
    reach = np.abs(sampled_loop_poles(PAPER_GAINS, 110.0)).max()
    assert ax.get_xlim()[1] > reach and ax.get_ylim()[1] > reach > 1.0


def test_simulated_points_are_markers():
    fig = _figures()["noise"]
    sim = [ln for ln in fig.axes[0].get_lines() if ln.get_label() == "simulated"][0]
    assert sim.get_linestyle() == "None" and sim.get_marker() == "o"


@pytest.mark.parametrize("name", ["magnitude", "pole_zero"])
def test_legend_does_not_cover_the_data(name):
    fig = _figures()[name]
    fig.canvas.draw() if hasattr(fig.canvas, "draw") else None
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig).draw()
    ax = fig.axes[0]
    renderer = fig.canvas.get_renderer()
    box = ax.get_legend().get_window_extent(renderer)
    for line in ax.get_lines():
        xy = ax.transData.transform(np.column_stack(line.get_data()).astype(float))
        inside = (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)
        assert not inside.any(), f"{name}: legend covers {line.get_label()}"


def test_alt_texts_are_sentences_that_state_the_numbers_drawn():
    from test_figures import assert_one_sentence, assert_states

    from shaketable_lab.figures.style import alt_text

    figs = _figures()
    for name, fig in figs.items():
        assert_one_sentence(alt_text(fig))
    assert_states(alt_text(figs["friction_error"]), 5e-4, "m")
    peak = closed_loop_peak()
    assert_states(alt_text(figs["magnitude"]), peak.magnitude_db, "dB")
    assert_states(alt_text(figs["magnitude"]), peak.f_hz, "Hz")
    for f in (1000.0, 110.0):
        assert_states(alt_text(figs["z_plane"]), float(np.abs(sampled_loop_poles(PAPER_GAINS, f)).max()),
                      rtol=1e-4)
    assert "outside the unit circle" in alt_text(figs["z_plane"])
    poles = closed_loop_transfer_function().poles()
    assert_states(alt_text(figs["pole_zero"]), float(poles.real[0]))
    assert_states(alt_text(figs["noise"]), 6.1, "A")
