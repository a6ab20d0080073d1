"""Figures of the earthquake chapter: one-sentence alt texts that state the record's and the runs' numbers."""

import numpy as np
import pytest
from test_figures import assert_one_sentence, assert_states

from shaketable_lab import Coulomb
from shaketable_lab.earthquakes import DEFAULT_STROKE_M, compare_controllers, table_command
from shaketable_lab.earthquakes.ground_motion import el_centro_1940
from shaketable_lab.figures import earthquake
from shaketable_lab.figures.style import alt_text


@pytest.fixture(scope="module")
def record_and_runs():
    record = el_centro_1940()
    command = table_command(record, fit_stroke=True)
    return record, command, compare_controllers(command, ilc_iterations=1, friction=Coulomb(2.0))


def test_record_and_baseline_alts(record_and_runs):
    record, command, _ = record_and_runs
    text = alt_text(earthquake.record_and_command_figure(record, command, stroke_m=DEFAULT_STROKE_M))
    assert_one_sentence(text)
    assert_states(text, record.pga_g, "g")
    assert_states(text, command.scale)
    assert_states(text, float(np.max(np.abs(command.displacement_m))), "m")
    assert_states(text, DEFAULT_STROKE_M, "m")
    t = np.linspace(0, 10, 101)
    text = alt_text(earthquake.baseline_figure(t, 0.01 * t ** 2, 0.003 * np.sin(t)))
    assert_one_sentence(text)
    assert_states(text, 1.0, "m")
    assert_states(text, 0.003 * np.max(np.abs(np.sin(t))), "m")


def test_spectra_reversal_ilc_and_map_alts(record_and_runs):
    _, _, results = record_and_runs
    text = alt_text(earthquake.spectra_figure(results))
    assert_one_sentence(text)
    first = results["pd"]
    assert_states(text, float(np.max(first.target_spectrum.psa_g)), "g")
    band = (first.target_spectrum.periods_s >= 0.1) & (first.target_spectrum.periods_s <= 2.0)
    ratio = first.spectrum_ratio[band]
    assert_states(text, float(ratio[np.argmax(np.abs(ratio - 1))]))
    t_rev = float(first.t_s[first.t_s.size // 2])
    text = alt_text(earthquake.reversal_figure(results, center_s=t_rev, half_width_s=0.08))
    assert_one_sentence(text)
    assert_states(text, 0.08, "s")
    h = results["ilc"].ilc_rms_error_m
    text = alt_text(earthquake.ilc_history_figure(h))
    assert_one_sentence(text)
    assert_states(text, h[0], "m")
    assert_states(text, h[-1], "m")
    text = alt_text(earthquake.ratio_map_figure([0.1, 0.3], [1.0, 2.0], [[1.5, 1.1], [2.5, 1.3]]))
    assert_one_sentence(text)
    assert_states(text, 2.5)
    assert_states(text, 1.1)
