"""Figures of the FF* = 21 investigation: opaque, labelled with units, legends off the data."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from shaketable_lab import simulate
from shaketable_lab.figures.reproduction import ff_opt_noise_figure, sign_agreement_figure
from shaketable_lab.reproduction import (FFOptVersusNoise, estimated_ff_opt_measured,
                                         measured_sign_agreement)

UNITS = (", µm", ", A", "dimensionless")


def _sweep(sign, values):
    noise = np.array([0.0, 4e-5, 8e-5])
    return FFOptVersusNoise(noise, (0, 1), np.array(values, dtype=float), sign, 2.0, 40.0)


def _check(fig):
    assert isinstance(fig, Figure)
    assert fig.get_facecolor()[:4] == (1.0, 1.0, 1.0, 1.0)
    for ax in fig.axes:
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            assert label and any(u in label for u in UNITS), label


def test_ff_opt_noise_figure():
    measured = _sweep("measured", [[2, 2], [8, 8.5], [23, 24]])
    reference = _sweep("reference", [[2, 2], [2, 2], [2, 2]])
    a = np.linspace(1e-6, 8e-5, 20)
    fig = ff_opt_noise_figure([measured, reference], book_noise_m=1e-5,
                              estimate=(a, [estimated_ff_opt_measured(x) for x in a]))
    _check(fig)
    ax = fig.axes[0]
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("21" in t for t in labels) and any("states no noise" in t for t in labels)
    assert any("median" in t and "measured" in t for t in labels)
    # the paper's 21 is drawn as a horizontal line
    assert any(np.allclose(line.get_ydata(), 21.0) for line in ax.get_lines() if len(line.get_ydata()) == 2)
    styles = {line.get_linestyle() for line in ax.get_lines() if line.get_label().endswith("seeds")}
    assert len(styles) == 2  # the two medians differ in line style as well as colour


def test_ff_opt_noise_figure_marks_a_stated_noise():
    fig = ff_opt_noise_figure([_sweep("measured", [[2, 2], [8, 8], [20, 21]])], paper_noise_m=5e-5)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("paper's noise ±50 µm" in t for t in labels)


@pytest.mark.parametrize("noise", [[2e-5, 7e-5]])
def test_sign_agreement_figure(noise):
    ags = [measured_sign_agreement(simulate(ff_gain=2.0, noise_m=a, seed=3, ff_sign="measured",
                                            periods=3)) for a in noise]
    fig = sign_agreement_figure(ags)
    _check(fig)
    assert len(fig.axes[0].get_lines()) == 4


def test_alt_texts_are_sentences_that_state_the_numbers_drawn():
    from test_figures import assert_one_sentence, assert_states

    from shaketable_lab.figures.style import alt_text

    measured = _sweep("measured", [[2, 2], [8, 8.5], [23, 24]])
    text = alt_text(ff_opt_noise_figure([measured]))
    assert_one_sentence(text)
    assert_states(text, float(np.median([23, 24])), "A")  # the median at the largest noise
    assert_states(text, 8e-5, "m")
    assert_states(text, 21.0, "A")
    ags = [measured_sign_agreement(simulate(ff_gain=2.0, noise_m=2e-5, seed=3, ff_sign="measured", periods=3))]
    text = alt_text(sign_agreement_figure(ags))
    assert_one_sentence(text)
    assert_states(text, 2e-5, "m")
