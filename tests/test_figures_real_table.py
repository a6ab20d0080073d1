"""The real-table figures (chapter 13): opaque, every axis labelled with its unit, legends present."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from shaketable_lab.figures import real_table
from shaketable_lab.figures.style import figure_png
from shaketable_lab.friction import experiments as fe
from shaketable_lab.simulation.mystery import MysteryTable
from shaketable_lab.studies import real_table as studies

UNITS = (", A", ", mm", ", Hz", ", nm", ", s", ", ms", ", µm", ", %", ", A/s", ", mm/s",
         "dimensionless", "harmonic number", "period number")


@pytest.fixture(scope="module")
def figures():
    t = np.arange(50) / 10_000.0
    k = np.arange(2, 11)
    quant = [("measured", np.full(k.size, 1e-9)), ("predicted", np.linspace(1e-9, 3e-9, k.size))]
    study = {"ff": np.array([0.0, 1.0, 2.0]), "f0_hz": 4.0, "amplitude_m": 0.038,
             "clipped_per_period": np.array([0.9, 0.1, 0.1])}
    for key in ("free", "limited", "limited_skip3"):
        study[key] = {"paper": np.array([1e-3, 0.0, 1e-4])}
    sweep = [{"f0 (Hz)": f0, "A (mm)": a, "FF* (A)": 2.0 + 0.1 / a,
              "distortion left at FF* (%)": 10.0 / np.sqrt(a)}
             for f0 in (1.0, 4.0) for a in (1.0, 10.0)]
    record = MysteryTable(1).run(ff_gain=1.0, periods=2)
    return {
        "envelope": real_table.envelope_figure(studies.envelope(np.geomspace(0.1, 20.0, 50)),
                                               [("a point", 1.0, 0.05)]),
        "kick": real_table.start_kick_figure(t, 20 - 100 * t, np.minimum(20 - 100 * t, 15.0), 15.0),
        "quantisation": real_table.quantisation_floor_figure(
            k, quant, reference=("friction", np.where(k % 2 == 1, 1e-4, 0.0))),
        "jitter": real_table.derivative_jitter_figure(t, [("none", np.sin(t)), ("filtered", 0.1 * np.sin(t))]),
        "clipping": real_table.clipping_figure(study),
        "lugre": real_table.lugre_signatures_figure(
            fe.presliding(n_points=201), fe.frictional_lag(frequencies_hz=(1.6,), points_per_period=64),
            fe.breakaway_force((0.1, 10.0)), fe.stick_slip(duration_s=1.0, n_points=501),
            breakaway_estimate_a=studies.breakaway_estimate((0.1, 10.0))),
        "residual": real_table.lugre_residual_figure(sweep),
        "spectra": real_table.residual_spectra_figure(k, {"case a": np.full(k.size, 1e-6),
                                                          "case b": np.linspace(1e-7, 1e-5, k.size)}),
        "record": real_table.mystery_record_figure(record, seconds=1.0),
    }


def test_figures_are_opaque_and_every_axis_has_a_unit(figures):
    for name, fig in figures.items():
        assert isinstance(fig, Figure), name
        assert fig.get_facecolor()[:4] == (1.0, 1.0, 1.0, 1.0), name
        for ax in fig.axes:
            labels = [lb for lb in (ax.get_xlabel(), ax.get_ylabel()) if lb]
            assert labels, f"{name}: an axis without labels"
            for label in labels:
                assert any(u in label for u in UNITS), f"{name}: '{label}' has no unit"
        assert figure_png(fig)[:4] == b"\x89PNG"


def test_curves_are_labelled_and_distinct(figures):
    for name in ("envelope", "kick", "quantisation", "jitter", "clipping", "residual", "spectra"):
        ax = figures[name].axes[0]
        assert ax.get_legend() is not None, name
        lines = [ln for ln in ax.get_lines() if not ln.get_label().startswith("_")]
        styles = {(ln.get_color(), str(ln.get_linestyle()), ln.get_marker()) for ln in lines}
        assert len(styles) == len(lines), f"{name}: two curves look the same"
    assert len(figures["lugre"].axes) == 5  # four panels and the twin axis of the stick–slip panel


def test_envelope_draws_every_limit_and_the_safe_region():
    env = studies.envelope(np.geomspace(0.1, 20.0, 40))
    fig = real_table.envelope_figure(env)
    ax = fig.axes[0]
    labels = " ".join(ln.get_label() for ln in ax.get_lines())
    for word in ("stroke", "acceleration", "current", "kick"):
        assert word in labels
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert len(ax.collections) == 1  # the shaded safe region


def test_alt_texts_are_sentences_that_state_the_numbers_drawn(figures):
    from test_figures import assert_one_sentence, assert_states

    from shaketable_lab.figures.style import alt_text

    for name, fig in figures.items():
        assert_one_sentence(alt_text(fig))
    env = studies.envelope(np.geomspace(0.1, 20.0, 50))
    assert_states(alt_text(figures["envelope"]), float(env["safe"][-1]), "m")
    assert "a point (50 mm at 1 Hz) is inside" in alt_text(figures["envelope"])
    assert_states(alt_text(figures["kick"]), 20.0, "A")
    assert_states(alt_text(figures["kick"]), 15.0, "A")
    assert_states(alt_text(figures["clipping"]), 90.0, "%")
    t = np.arange(50) / 10_000.0
    assert_states(alt_text(figures["jitter"]), float(np.sqrt(np.mean(np.sin(t) ** 2))), "A")
    assert_states(alt_text(figures["spectra"]), 1e-5)
