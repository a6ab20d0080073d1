"""The figures of chapters 4 and 5: Figures on white, every axis labelled with its unit, legends present."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from shaketable_lab import Coulomb, simulate, theory
from shaketable_lab.figures import analytic
from shaketable_lab.hosidf import analyze_simulation

UNITS = (", A", ", ms", ", m", ", mm", ", rad", "%", "(dimensionless)", "harmonic number")


@pytest.fixture(scope="module")
def figures():
    run = simulate(periods=3)
    run5 = simulate(friction=Coulomb(5.0), periods=3)
    sticks = theory.measured_sticks(run)
    t = np.arange(sticks.n_samples[0] + 2) / run.fs_hz
    peak = sticks.start[0] - 1
    levels = np.array([1.0, 2.0, 3.0])
    near = np.abs(run5.t - 2.25) <= 0.02
    a = analyze_simulation(run, harmonics=9)
    return {
        "stick_time": analytic.stick_time_figure(
            levels, [1e3 * theory.stick_time_s(coulomb_a=f) for f in levels], (levels, [0.0, 5.5, 10.1]),
            p_only_ms=[1e3 * theory.stick_time_s(coulomb_a=f, derivative=False) for f in levels],
            threshold_a=theory.stick_threshold_a()),
        "stick_ramp": analytic.stick_ramp_figure(1e3 * t, run.i[peak:peak + t.size],
                                                 theory.stick_ramp_current_a(t), coulomb_a=2.0,
                                                 p_only_a=theory.stick_ramp_current_a(t, derivative=False)),
        "partial_sums": analytic.fourier_partial_sums_figure(theory.sign_fourier_coefficients(9), (1, 3, 9)),
        "prediction": analytic.harmonic_prediction_figure(
            [("F_c = 2 A", theory.predicted_harmonics(harmonics=9), a.amplitude)], K=9),
        "error": analytic.formula_error_figure(levels, np.full((3, 10), -0.001), threshold_a=1.0,
                                               errors_stick_model=np.full((3, 10), -0.0005)),
        "waveform": analytic.friction_waveform_figure(
            1e3 * (run5.t[near] - 2.25), -run5.friction_force[near],
            theory.friction_waveform(run5.t[near], coulomb_a=5.0, stick_model=False),
            theory.friction_waveform(run5.t[near], coulomb_a=5.0)),
    }


def test_every_figure_is_opaque_labelled_and_has_a_legend(figures):
    for name, fig in figures.items():
        assert isinstance(fig, Figure), name
        assert fig.get_facecolor()[:4] == (1.0, 1.0, 1.0, 1.0), name
        ax = fig.axes[0]
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            assert label and any(u in label for u in UNITS), f"{name}: '{label}' has no unit"
        assert ax.get_legend() is not None, name


def test_distinct_curves_have_distinct_styles(figures):
    for name in ("partial_sums", "error"):
        lines = [ln for ln in figures[name].axes[0].get_lines() if ln.get_label()[:1] != "_"]
        styles = {(ln.get_color(), str(ln.get_linestyle()), ln.get_marker()) for ln in lines}
        assert len(styles) == len(lines), name


def test_alt_texts_are_sentences_that_state_the_numbers_drawn(figures):
    from test_figures import assert_one_sentence, assert_states

    from shaketable_lab.figures.style import alt_text

    for name, fig in figures.items():
        assert_one_sentence(alt_text(fig))
    assert_states(alt_text(figures["stick_time"]), theory.stick_threshold_a(), "A")
    assert_states(alt_text(figures["stick_time"]), 1e3 * theory.stick_time_s(coulomb_a=3.0), "ms")
    b = theory.sign_fourier_coefficients(9)
    theta = np.linspace(0.0, 2.0 * np.pi, 2000)
    top = max(sum(b[k] * np.sin(k * th) for k in range(1, 10)) for th in theta)
    assert_states(alt_text(figures["partial_sums"]), top)  # the Gibbs overshoot of the k ≤ 9 sum
    predicted = theory.predicted_harmonics(harmonics=9)[3]
    assert_states(alt_text(figures["prediction"]), predicted, "m")
    assert_states(alt_text(figures["error"]), -0.1, "%")
