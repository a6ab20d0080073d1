"""Every figure function: returns a Figure, opaque white, labelled axes with units, one style."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from shaketable_lab import Coulomb, Stribeck, figures, simulate
from shaketable_lab.figures import diagrams
from shaketable_lab.figures.style import RC, figure_png
from shaketable_lab.hosidf import analyze_simulation, noise_only_analysis, static_hosidf
from shaketable_lab.model.control_design import (closed_loop_transfer_function, second_order_target,
                                                 step_response)
from shaketable_lab.tuning import tune_feedforward

UNITS = (", m", ", s", ", A", ", mm", ", Hz", ", dB", "degrees", "dimensionless", "(output", "cost",
         "density", "harmonic number", "mm/s")


@pytest.fixture(scope="module")
def runs():
    off = simulate(ff_gain=0.0, noise_m=1e-5, periods=4)
    on = simulate(ff_gain=2.0, noise_m=1e-5, periods=4)
    return off, on, analyze_simulation(off), analyze_simulation(on)


def _figures(runs):
    off, on, a_off, a_on = runs
    tuning = tune_feedforward(ff_max=4.0, coarse_points=9, refine_levels=1, periods=4, noise_m=1e-5)
    cal = noise_only_analysis(n_trials=200)
    return {
        "fig5": figures.fig5_harmonics(a_off, a_on),
        "fig6": figures.fig6_time_response(off, on),
        "step": figures.step_response_figure([("loop", *step_response(closed_loop_transfer_function()))]),
        "bode": figures.closed_loop_bode_figure([("target", second_order_target())]),
        "cost": figures.cost_curve_figure(tuning),
        "ftest": figures.f_test_figure(cal.snr[:, 2:], cal.n_periods),
        "static": figures.static_hosidf_figure([("sgn", static_hosidf(np.sign, 1.0))], K=9),
        "friction": figures.friction_figure([("Coulomb", Coulomb()), ("Stribeck", Stribeck())]),
        "tracking": figures.tracking_comparison_figure([("off", off), ("on", on)]),
        "stick": figures.stick_slip_figure(off),
    }


def test_data_figures_are_opaque_and_labelled_with_units(runs):
    for name, fig in _figures(runs).items():
        assert isinstance(fig, Figure), name
        assert fig.get_facecolor()[:4] == (1.0, 1.0, 1.0, 1.0), name
        for ax in fig.axes:
            if not ax.get_visible() or not ax.has_data():
                continue
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                if label:
                    assert any(u in label for u in UNITS), f"{name}: '{label}' has no unit"
            assert ax.get_xlabel() or ax.get_shared_x_axes().get_siblings(ax) != [ax], name
            assert ax.get_ylabel(), f"{name}: unlabelled y axis"


@pytest.mark.parametrize("fn", [diagrams.fig1_hosidf_fft, diagrams.fig2_tuning_flowchart,
                                diagrams.fig3_shake_table, diagrams.fig4_block_diagram])
def test_diagrams_render_on_white(fn):
    fig = fn()
    png = figure_png(fig)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    import io

    from PIL import Image

    img = Image.open(io.BytesIO(png)).convert("RGBA")
    assert img.getpixel((2, 2)) == (255, 255, 255, 255)  # opaque white corner
    assert fig.axes[0].get_title().startswith("Fig.")


def test_one_style_everywhere():
    assert RC["figure.facecolor"] == RC["savefig.facecolor"] == "white"
    assert RC["savefig.transparent"] is False


def test_explorer_figure_updates_data_only(runs):
    off, on, a_off, a_on = runs
    fig = figures.ExplorerFigure()
    fig.update(off, on, a_off, a_on, np.linspace(0, 4, 5), np.array([1e-3, 5e-4, 0.0, 5e-4, 1e-3]), 2.0)
    first = fig.png()
    artists = len(fig.fig.axes[0].lines)
    fig.update(off, off, a_off, a_off, np.linspace(0, 4, 5), np.array([1e-3, 5e-4, 0.0, 5e-4, 1e-3]), 0.0)
    second = fig.png()
    assert first != second and len(fig.fig.axes[0].lines) == artists


def test_explorer_figure_draws_a_stage_that_never_moves(runs):
    """J = inf where the stage does not move: the cost panel keeps finite limits, leaves a gap,
    and the alt text names the least finite J."""
    off, on, a_off, a_on = runs
    fig = figures.ExplorerFigure()
    grid = np.linspace(0, 4, 5)
    fig.update(off, on, a_off, a_on, grid, np.full(5, np.inf), 2.0)
    assert np.all(np.isfinite(fig.ax_cost.get_ylim()))
    fig.update(off, on, a_off, a_on, grid, np.array([np.inf, 2e-3, 1e-3, np.inf, np.inf]), 2.0)
    lo, hi = fig.ax_cost.get_ylim()
    assert hi == pytest.approx(1.1 * 2e-3) and lo == pytest.approx(-0.05 * 2e-3)
    assert "FF = 2 A" in fig.alt_text
    fig.png()


def _legend_entries(ax):
    legend = ax.get_legend() or ax.figure.legends[0]
    return legend, legend.legend_handles, [t.get_text() for t in legend.get_texts()]


def test_cost_curve_distinct_styles_and_a_visible_band_patch():
    from matplotlib.patches import Patch, Rectangle

    tuning = tune_feedforward(ff_max=4.0, coarse_points=9, refine_levels=1, periods=4, noise_m=1e-5)
    assert tuning.band is not None
    extra = [("sum", tuning.ff_grid, 2 * tuning.cost), ("thd", tuning.ff_grid, 3 * tuning.cost)]
    fig = figures.cost_curve_figure(tuning, extra=extra)
    ax = fig.axes[0]
    curves = [ln for ln in ax.lines if len(ln.get_xdata()) > 2]
    styles = {(ln.get_color(), ln.get_linestyle()) for ln in curves}
    assert len(curves) == 3 and len({c for c, _ in styles}) == 3 and len({s for _, s in styles}) == 3
    legend, handles, texts = _legend_entries(ax)
    band = [h for h, t in zip(handles, texts) if t.startswith("J = 0 band")]
    assert len(band) == 1 and isinstance(band[0], (Patch, Rectangle))
    fig.canvas.draw()
    patch = band[0]
    assert patch.get_width() > 5 and patch.get_height() > 3  # drawn in the legend, in pixels
    # the band on the axes is visible too, even when it is a single grid point
    spans = [p for p in ax.patches if p.get_alpha() and p.get_alpha() < 1]
    x0, x1 = spans[0].get_window_extent().x0, spans[0].get_window_extent().x1
    assert x1 - x0 > 2


def _boxes_overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_explorer_note_overlaps_no_label(runs):
    off, on, a_off, a_on = runs
    fig = figures.ExplorerFigure()
    long_note = ("Over-compensation: FF = 3.50 A is well past the optimum (about 2.00 A); the feedforward "
                 "now makes the harmonics itself. " * 2)
    fig.update(off, on, a_off, a_on, np.linspace(0, 4, 5), np.array([1e-3, 5e-4, 0.0, 5e-4, 1e-3]), 2.0,
               note="short note")
    fig.png()  # lays the figure out once
    fig.update(off, on, a_off, a_on, np.linspace(0, 4, 5), np.array([1e-3, 5e-4, 0.0, 5e-4, 1e-3]), 3.5,
               note=long_note)
    fig.png()
    renderer = fig.fig.canvas.get_renderer()
    note = fig.note.get_window_extent(renderer)
    assert note.y0 >= 0 and note.x0 >= 0 and note.x1 <= fig.fig.bbox.width
    for ax in fig.fig.axes:
        for text in (ax.xaxis.label, ax.yaxis.label, ax.title):
            if text.get_text():
                assert not _boxes_overlap(note, text.get_window_extent(renderer)), text.get_text()
        for tick in ax.get_xticklabels():
            if tick.get_text():
                assert not _boxes_overlap(note, tick.get_window_extent(renderer))
    assert fig.note.get_text().count("\n") == 1  # always two lines, shortened if needed


def test_noise_figures_render_with_units():
    from matplotlib.figure import Figure as _Figure

    from shaketable_lab.figures import noise

    k = np.arange(2, 11)
    figs = [
        noise.noise_floor_figure(k, np.linspace(1, 4, 9) * 1e-8, predicted_m=np.linspace(1, 4, 9) * 1e-8,
                                 sensitivity_only_m=np.linspace(0.2, 4, 9) * 1e-8,
                                 friction_m=np.full(9, 1e-7)),
        noise.flag_rate_figure(k, np.linspace(0, 0.07, 9), 0.95, n_records=100,
                               predicted_rate=np.linspace(0, 0.05, 9), open_loop_rate=np.full(9, 0.05)),
        noise.period_states_figure(np.arange(1, 10), [np.r_[np.zeros(2), np.ones(5), np.zeros(2)] * 1e-7],
                                   ["k = 2"], state=np.r_[np.zeros(2), np.ones(5), np.zeros(2)] > 0),
        noise.residual_window_figure(np.arange(1000) / 1000, np.sin(np.arange(1000)), 0.004, center_s=0.25),
        noise.zero_band_figure(2 + np.linspace(-1e-3, 1e-3, 21), np.abs(np.linspace(-1, 1, 21)) * 1e-6,
                               band=(1.9995, 2.0005), predicted_half_width_a=5e-4, center_a=2.0),
    ]
    for fig in figs:
        assert isinstance(fig, _Figure)
        assert fig.get_facecolor()[:4] == (1.0, 1.0, 1.0, 1.0)
        ax = fig.axes[0]
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            assert any(u in label for u in UNITS), label
        assert fig_png_ok(fig)


def fig_png_ok(fig):
    return figure_png(fig)[:8] == b"\x89PNG\r\n\x1a\n"


# -- alt text: one sentence with the figure's key numbers ------------------------------------------

_PREFIX = {"p": 1e-12, "n": 1e-9, "µ": 1e-6, "m": 1e-3, "": 1.0, "k": 1e3, "M": 1e6}
_SUPER = str.maketrans("⁻⁰¹²³⁴⁵⁶⁷⁸⁹", "-0123456789")
_NUMBER = r"(?<![\d.])([−-]?\d+(?:\.\d+)?)(?!\d)(?: × 10([⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+))?"
_UNIT_AFTER = r"\s?(?:[pnµmkM]?(?:m|A|s|Hz|V|N|W|rad)|g|kg|dB|%)(?![A-Za-z])"


def stated_values(text, unit=""):
    """Every number the text states in ``unit`` (any SI prefix), converted to the base unit."""
    import re

    if unit in ("", "%"):
        pattern = _NUMBER + (r"\s?%" if unit == "%" else "(?!" + _UNIT_AFTER + ")")
        found = [(m.group(1), m.group(2), "") for m in re.finditer(pattern, text)]
    else:
        pattern = _NUMBER + r"\s?(p|n|µ|m|k|M)?" + re.escape(unit) + r"(?![A-Za-z/²])"
        found = [(m.group(1), m.group(2), m.group(3) or "") for m in re.finditer(pattern, text)]
    values = []
    for mantissa, exp, prefix in found:
        v = float(mantissa.replace("−", "-"))
        if exp:
            v *= 10.0 ** int(exp.translate(_SUPER))
        values.append(v * _PREFIX[prefix])
    return values


def assert_states(text, value, unit="", rtol=0.006, atol=0.0):
    """The text states ``value`` (in ``unit``) to its printed digits (3 significant: 0.5 %)."""
    values = stated_values(text, unit)
    assert any(abs(v - value) <= rtol * abs(value) + atol for v in values), (
        f"{value:g} {unit} not stated in: {text!r} (found {values})")


def assert_one_sentence(text):
    import re

    assert isinstance(text, str) and 20 <= len(text) <= 600, text
    assert text[0].isupper() and text.endswith("."), text
    assert "\n" not in text and "  " not in text, text
    assert not re.search(r"(?<!Eq)(?<!Fig)[.!?]\s+[A-Z]", text[:-1]), f"more than one sentence: {text!r}"
    assert "nan" not in text.lower().split() and "<Figure" not in text, text


@pytest.fixture(scope="module")
def all_figures(runs):
    return _figures(runs)


def test_every_figure_describes_itself_in_one_sentence(all_figures):
    from shaketable_lab.figures.style import alt_text

    for name, fig in all_figures.items():
        assert_one_sentence(alt_text(fig))


def test_fig5_alt_states_the_summed_harmonics_before_and_after(runs, all_figures):
    from shaketable_lab.figures.style import alt_text

    _, _, a_off, a_on = runs
    text = alt_text(all_figures["fig5"])
    K = int(a_off.k[-1])
    assert_states(text, float(np.sum(np.abs(a_off.Y[2:K + 1]))), "m")
    assert_states(text, float(np.sum(np.abs(a_on.Y[2:K + 1]))), "m")
    assert_states(text, float(abs(a_on.Y[1])), "m")  # the fundamental
    assert f"{int(a_off.significant[2:K + 1].sum())} significant" in text


def test_fig6_and_tracking_alt_state_the_peak_error_of_the_last_period(runs, all_figures):
    from shaketable_lab.figures.style import alt_text

    off, on, _, _ = runs
    last = off.t >= off.t[-1] - 1.0 + 0.5 / off.fs_hz  # the last 1 s period of the 1 Hz record
    for name in ("fig6", "tracking"):
        text = alt_text(all_figures[name])
        assert_states(text, float(np.max(np.abs(off.r - off.x)[last])), "m")
        assert_states(text, float(np.max(np.abs(on.r - on.x)[last])), "m")


def test_other_alts_state_their_numbers(runs, all_figures):
    from scipy import stats

    from shaketable_lab.figures.style import alt_text
    from shaketable_lab.model.control_design import closed_loop_transfer_function, step_response

    t, x = step_response(closed_loop_transfer_function())
    assert_states(alt_text(all_figures["step"]), 100 * (np.max(x) - 1.0), "%")
    assert_states(alt_text(all_figures["static"]), 4 / np.pi)  # |H_1| of sgn at unit amplitude
    assert_states(alt_text(all_figures["static"]), 4 / (3 * np.pi))  # |H_3|
    cal = noise_only_analysis(n_trials=200)
    snr = cal.snr[:, 2:].ravel()
    crit = stats.f.ppf(0.95, 2, 2 * (cal.n_periods - 1))
    assert_states(alt_text(all_figures["ftest"]), 100 * np.mean(snr > crit), "%")
    friction = alt_text(all_figures["friction"])
    assert_states(friction, Coulomb().coulomb_a, "A")
    assert_states(friction, Stribeck().static_a, "A")
    cost = alt_text(all_figures["cost"])
    tuning = tune_feedforward(ff_max=4.0, coarse_points=9, refine_levels=1, periods=4, noise_m=1e-5)
    assert_states(cost, tuning.ff_opt, "A")
    assert_states(cost, float(tuning.cost[np.argmin(tuning.ff_grid)]))


def test_explorer_alt_follows_each_update(runs):
    off, on, a_off, a_on = runs
    fig = figures.ExplorerFigure()
    grid, cost = np.linspace(0, 4, 5), np.array([1e-3, 5e-4, 0.0, 5e-4, 1e-3])
    fig.update(off, on, a_off, a_on, grid, cost, 2.0)
    first = fig.alt_text
    assert_one_sentence(first)
    assert_states(first, 2.0, "A")
    assert_states(first, float(np.sum(a_on.amplitude[2:11])), "m")
    fig.update(off, off, a_off, a_off, grid, cost, 0.0)
    assert fig.alt_text != first
    assert_states(fig.alt_text, float(np.sum(a_off.amplitude[2:11])), "m")


def test_diagram_alts_state_the_plant_they_draw():
    from shaketable_lab.figures.style import alt_text
    from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters

    for fn in (diagrams.fig1_hosidf_fft, diagrams.fig2_tuning_flowchart, diagrams.fig3_shake_table,
               diagrams.fig4_block_diagram):
        text = alt_text(fn())
        assert_one_sentence(text)
        assert text.startswith("Fig. " + fn.__name__[3])
    text = alt_text(diagrams.fig3_shake_table())
    assert_states(text, PAPER_PLANT.load_mass_kg, "kg")
    assert_states(text, PAPER_PLANT.total_mass_kg, "kg")
    other = alt_text(diagrams.fig3_shake_table(PlantParameters(load_mass_kg=3.5)))
    assert_states(other, 3.5, "kg")


def test_display_bundle_carries_the_sentence_as_alt(all_figures):
    import base64
    import html
    import io
    import re

    from PIL import Image

    from shaketable_lab.figures.style import alt_text, figure_mimebundle

    fig = all_figures["fig5"]
    data, metadata = figure_mimebundle(fig)
    text = alt_text(fig)
    assert metadata["image/png"]["alt"] == text and data["text/plain"] == text
    img = re.fullmatch(r'<img class="shaketable-figure" src="data:image/png;base64,([^"]+)" alt="([^"]*)">',
                       data["text/html"])
    assert img and html.unescape(img.group(2)) == text
    assert img.group(1) == data["image/png"]
    shown = np.asarray(Image.open(io.BytesIO(base64.b64decode(data["image/png"]))).convert("RGB"), int)
    full = np.asarray(Image.open(io.BytesIO(figure_png(fig))).convert("RGB"), int)
    assert shown.shape == full.shape
    off = np.abs(shown - full).max(axis=2)
    assert np.mean(off > 8) < 0.02 and np.percentile(off, 99.5) <= 24  # 256 colours, faithful


def test_ipython_displays_figures_with_their_alt():
    from IPython.core.interactiveshell import InteractiveShell

    from shaketable_lab.figures.style import alt_text, new_figure, set_alt_text

    shell = InteractiveShell.instance()
    fig, ax = new_figure()
    ax.plot([0, 1], [0, 2])
    ax.set_xlabel("time t, s")
    ax.set_ylabel("position x, m")
    ax.set_title("a ramp")
    data, md = shell.display_formatter.format(fig)
    assert "a ramp" in md["image/png"]["alt"] and "position x, m" in data["text/html"]  # the fallback
    set_alt_text(fig, "a ramp from 0 m to 2 m in 1 s")
    data, md = shell.display_formatter.format(fig)
    assert md["image/png"]["alt"] == alt_text(fig) == "A ramp from 0 m to 2 m in 1 s."
    assert 'alt="A ramp from 0 m to 2 m in 1 s."' in data["text/html"]
    with pytest.raises(ValueError, match="text"):
        set_alt_text(fig, "  ")
    with pytest.raises(TypeError, match="fig"):
        set_alt_text("not a figure", "a sentence")
