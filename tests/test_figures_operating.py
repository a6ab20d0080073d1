"""The operating-map figures: opaque, labelled with units, colour bars labelled, values readable."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from shaketable_lab import Coulomb, Stribeck, studies
from shaketable_lab.figures import operating
from shaketable_lab.figures.style import figure_png

UNITS = (", mm", ", Hz", ", A", ", ms", "dimensionless", "harmonic number")


@pytest.fixture(scope="module")
def small_map():
    return studies.operating_map((0.5, 1.0, 4.0), (0.001, 0.01, 0.1), periods=3)


def _figures(m):
    s = Stribeck(2.0, 3.0, 5e-3)
    return {
        "stick": operating.stick_map_figure(m),
        "cost": operating.cost_map_figure(m),
        "error": operating.error_map_figure(m),
        "levels": operating.friction_level_figure(
            [("Coulomb", studies.effective_friction_levels(Coulomb(2.0), follow_loop=False)),
             ("Stribeck", studies.stribeck_level_formula(s, amplitude_m=0.0025))],
            levels=[("F_c", 2.0), ("F_s", 3.0)]),
    }


def test_figures_are_opaque_and_every_axis_has_a_unit(small_map):
    for name, fig in _figures(small_map).items():
        assert isinstance(fig, Figure), name
        assert fig.get_facecolor()[:4] == (1.0, 1.0, 1.0, 1.0), name
        for ax in fig.axes:
            labels = [lb for lb in (ax.get_xlabel(), ax.get_ylabel()) if lb]
            assert labels or ax.get_shared_x_axes().get_siblings(ax) != [ax], name
            for label in labels:
                assert any(u in label for u in UNITS), f"{name}: '{label}' has no unit"
        assert figure_png(fig)[:4] == b"\x89PNG"


def test_heat_maps_write_every_value_and_label_the_colour_bar(small_map):
    figs = _figures(small_map)
    for name in ("stick", "cost", "error"):
        fig = figs[name]
        maps = [ax for ax in fig.axes if ax.get_ylabel().startswith("excitation")]
        colourbars = [ax for ax in fig.axes if ax not in maps]
        assert len(colourbars) == 1 and colourbars[0].get_ylabel(), name
        for ax in maps:
            assert len(ax.texts) == small_map.f0_hz.size * small_map.amplitude_m.size, name
            assert [t.get_text() for t in ax.get_yticklabels()] == ["0.5", "1", "4"]
    assert figs["stick"].axes[0].get_legend() is not None


def test_stick_boundary_is_drawn_only_inside_the_grid(small_map):
    fig = operating.stick_map_figure(small_map)
    line = fig.axes[0].lines[0]
    x = np.asarray(line.get_xdata(), dtype=float)
    inside = np.isfinite(x)
    assert inside.sum() >= 1 and np.all((x[inside] >= -0.5) & (x[inside] <= 2.5))


def test_cost_map_marks_the_tuning_point(small_map):
    fig = operating.cost_map_figure(small_map)
    assert all(len(ax.patches) == 1 for ax in fig.axes[:3])


def test_alt_texts_are_sentences_that_state_the_map(small_map):
    from test_figures import assert_one_sentence, assert_states

    from shaketable_lab.figures.style import alt_text

    figs = _figures(small_map)
    for name, fig in figs.items():
        assert_one_sentence(alt_text(fig))
    m = small_map
    stick = 1e3 * m.stick_time_off_s
    text = alt_text(figs["stick"])
    assert_states(text, 1e-3 * float(stick[stick > 0].max()), "s")
    assert f"{int(np.sum(~(stick > 0)))} of {stick.size} cells slide" in text
    assert_states(alt_text(figs["cost"]), float(np.max(m.cost_off)))
    i, j = m.index(1.0, 0.1)
    assert_states(alt_text(figs["error"]), float(m.rms_error_on_m[i, j]), "m")
    assert_states(alt_text(figs["levels"]), 3.0, "A")
