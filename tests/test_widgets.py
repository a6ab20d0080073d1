"""The lab driven from Python: sliders and button change the outputs; edge cases are explained."""

import json

import numpy as np
import pytest

from shaketable_lab.widgets import (FRAME_BUDGET, STATIC_GRIDS, LabExplorer, LabModel, LabSettings,
                                    allowed_f0, frame_alt_texts, render_static_frames, static_fallback_html)


@pytest.fixture(scope="module")
def lab():
    return LabExplorer(debounce_s=0)


def test_ff_slider_changes_picture_metrics_and_cost(lab):
    lab.ff.value = 0.0
    before = (lab.image.value, lab.metrics.value, lab.last_view.cost)
    lab.ff.value = 2.0
    after = (lab.image.value, lab.metrics.value, lab.last_view.cost)
    assert before[0] != after[0] and before[1] != after[1]
    assert after[2] < 0.01 * before[2]
    assert lab.image.value[:8] == b"\x89PNG\r\n\x1a\n"


def test_friction_slider_recomputes_the_cost_curve(lab):
    lab.ff.value = 2.0
    curve = lab.last_view.cost_curve.copy()
    lab.coulomb.value = 3.0
    assert not np.array_equal(curve, lab.last_view.cost_curve)
    assert abs(lab.last_view.ff_best_on_curve - 3.0) <= 0.125 + 1e-9
    lab.coulomb.value = 2.0


def test_zero_friction_is_explained(lab):
    lab.coulomb.value = 0.0
    assert "No friction" in lab.notes.value
    lab.coulomb.value = 2.0
    assert "No friction" not in lab.notes.value


def test_nothing_significant_through_eta_and_periods():
    lab = LabExplorer(LabSettings(noise_m=1e-4), debounce_s=0)
    lab.periods.value = 3
    lab.eta.value = 0.999
    lab.ff.value = 2.0
    assert "significant" in lab.notes.value and "J = 0" in lab.notes.value


def test_over_compensation_is_explained(lab):
    lab.ff.value = 6.0
    assert "Over-compensation" in lab.notes.value
    lab.ff.value = 2.0


def test_noise_shows_rms_current_and_filter_helps(lab):
    lab.noise.value = 0.1
    assert "try the derivative filter" in lab.notes.value
    raw = lab.last_view.compensated.metrics().rms_current_a
    lab.filter.value = 200.0
    filtered = lab.last_view.compensated.metrics().rms_current_a
    assert filtered < 0.3 * raw and "RMS current" in lab.metrics.value
    lab.filter.value = 0.0
    lab.noise.value = 0.01


def test_tune_button_moves_the_ff_slider(lab):
    lab.ff.value = 0.0
    lab.tune_button.click()
    assert lab.ff.value == pytest.approx(2.0, abs=0.05)
    assert lab.progress.max > 1 and lab.progress.value == lab.progress.max
    assert "FF*" in lab.tune_status.value


def test_f0_offers_only_whole_samples_per_period(lab):
    for f0 in lab.f0.options:
        assert (10_000 / f0).is_integer()
    assert allowed_f0(10_000.0, (3.0, 7.0)) == ()


def test_sliders_carry_their_units():
    lab = LabExplorer(debounce_s=0)
    assert lab.amplitude.value == 10.0 and lab.noise.value == 0.01  # no 10.000000000000002 for the reader
    lab.amplitude.value = 1.0  # cm
    assert lab.last_view.uncompensated.settings.amplitude_m == pytest.approx(0.01)
    lab.noise.value = 0.05  # mm
    assert lab.model.settings.noise_m == pytest.approx(5e-5)
    assert "(A)" in lab.ff.description and "(cm)" in lab.amplitude.description


def test_a_failing_update_is_reported_not_raised(monkeypatch):
    lab = LabExplorer(debounce_s=0)

    def broken(ff_gain, **kw):
        raise ValueError("ff_gain must be >= 0, got -1")

    monkeypatch.setattr(lab.model, "evaluate", broken)
    lab.ff.value = 1.0
    assert "ff_gain must be" in lab.notes.value


def test_display_bundle_carries_widget_and_static_fallback(lab):
    bundle = lab._repr_mimebundle_()
    data = bundle[0] if isinstance(bundle, tuple) else bundle
    assert "application/vnd.jupyter.widget-view+json" in data
    assert "stl-fallback" in data["text/html"]


def test_fallback_html_names_every_axis():
    html = static_fallback_html("lab-noise")
    assert html.count("type='range'") == 2 and "noise" in html and "<script>" in html
    with pytest.raises(ValueError, match="grid"):
        static_fallback_html("nope")


def test_frame_budget_holds_by_construction():
    frames = sum(int(np.prod([len(a[3]) for a in g["axes"]])) for g in STATIC_GRIDS.values())
    assert frames <= FRAME_BUDGET["frames"]


def test_render_static_frames(tmp_path):
    summary = render_static_frames(str(tmp_path), grids=["ff-study"])
    n = len(STATIC_GRIDS["ff-study"]["axes"][0][3])
    files = sorted(p.name for p in (tmp_path / "ff-study").glob("*.png"))
    assert summary["ff-study"]["frames"] == n == len(files)
    manifest = json.loads((tmp_path / "ff-study" / "manifest.json").read_text())
    assert sorted(manifest["frames"]) == files
    assert len(manifest["alt"]) == n and list(manifest["alt"]) == list(frame_alt_texts("ff-study"))
    sizes = {p.stat().st_size for p in (tmp_path / "ff-study").glob("*.png")}
    assert len(sizes) > 1  # the frames differ


def test_model_caches_the_baseline_and_curve():
    m = LabModel()
    a = m.baseline()
    assert m.baseline() is a
    g1 = m.cost_curve()
    assert m.cost_curve() is g1
    m.set(coulomb_a=1.0)
    assert m.baseline() is not a


def test_dragging_is_debounced_to_one_update():
    """Inside a running event loop (as in a kernel), five quick slider events compute once."""
    import asyncio

    lab = LabExplorer(debounce_s=0.05)
    calls = []
    original = lab.update

    def counted():
        calls.append(lab.ff.value)
        original()

    lab.update = counted

    async def drag():
        for v in (0.5, 1.0, 1.5, 2.0, 2.5):
            lab.ff.value = v
            await asyncio.sleep(0.005)
        await asyncio.sleep(0.3)

    asyncio.run(drag())
    assert calls == [2.5]
    assert lab.last_view.ff_gain == 2.5


def test_model_cache_is_bounded():
    m = LabModel()
    first = m.baseline()
    for fc in np.linspace(0.5, 4.5, LabModel._CACHE_SIZE + 2):
        m.set(coulomb_a=float(fc))
        m.baseline()
    assert len(m._baselines) == LabModel._CACHE_SIZE
    m.set(coulomb_a=2.0)
    assert m.baseline() is not first  # the oldest setting was evicted and recomputed


# -- issue 13: the lab's bugs --------------------------------------------------------------

def _run_in_loop(coro):
    import asyncio

    return asyncio.run(coro)


def test_tune_message_survives_the_delayed_redraw():
    """The delayed (debounced) redraw after *Tune FF* moved the slider must not erase the result."""
    import asyncio

    async def scenario():
        lab = LabExplorer(debounce_s=0.05)
        lab.tune_button.click()
        await asyncio.sleep(0.4)  # far past the debounce delay
        return lab

    lab = _run_in_loop(scenario())
    assert "FF* =" in lab.tune_status.value and "runs" in lab.tune_status.value
    assert lab.last_view.ff_gain == pytest.approx(lab.tune_result.ff_opt, abs=0.05)


def test_derivative_filter_dropdown_shows_a_label_for_off():
    lab = LabExplorer(debounce_s=0)
    assert lab.filter.label == "off (paper)" and lab.filter.index == 0
    assert lab.model.settings.derivative_cutoff_hz is None
    lab.filter.value = 200.0
    assert lab.model.settings.derivative_cutoff_hz == 200.0 and lab.filter.label == "200 Hz"


def test_j_zero_at_the_optimum_is_information_not_a_warning():
    lab = LabExplorer(LabSettings(periods=3, eta=0.999), debounce_s=0)
    lab.ff.value = 2.0
    notes = lab.last_view.messages
    assert notes and all(n.level == "info" for n in notes), notes
    assert "J = 0" in lab.notes.value and "⚠" not in lab.notes.value
    lab.ff.value = 6.0  # over-compensation is a warning
    assert any(n.level == "warning" for n in lab.last_view.messages) and "⚠" in lab.notes.value


@pytest.mark.parametrize("control, typed, used, words", [
    ("_ff", -5.0, 0.0, "outside"), ("_coulomb", -1.0, 0.0, "outside"), ("_noise", 5.0, 0.2, "outside"),
    ("_periods", 2.5, 3, "outside"), ("_periods", 7.5, 8, "whole number"), ("_amplitude", 3.2, 3.0, "multiple"),
])
def test_typed_values_out_of_range_are_explained_next_to_the_control(control, typed, used, words):
    lab = LabExplorer(debounce_s=0)
    c = getattr(lab, control)
    c.text.value = typed
    assert c.slider.value == pytest.approx(used) and c.text.value == pytest.approx(used)
    assert words in c.note.value and "using" in c.note.value and c.note.layout.display != "none"
    c.text.value = c.slider.value  # a good value clears nothing it should not
    c.value = c.slider.min
    assert c.note.value == "" and c.note.layout.display == "none"


def test_ff_moves_are_blitted_and_match_a_full_redraw():
    """While only FF moves the picture is blitted; the pixels equal a full redraw of the same state."""
    import io

    from PIL import Image

    lab = LabExplorer(debounce_s=0)
    lab.ff.value = 1.0
    lab.ff.value = 1.05
    assert lab.figure.last_draw == "blit"
    blit = np.asarray(Image.open(io.BytesIO(lab.image.value)))
    full = np.asarray(Image.open(io.BytesIO(lab.figure.png(full=True))))
    assert blit.shape == full.shape and np.array_equal(blit, full)
    lab.f0.value = 2.0  # new time axes: everything is redrawn
    assert lab.last_timing["draw"] == "full"
    lab.ff.value = 1.1
    assert lab.figure.last_draw == "blit"


def test_legends_sit_outside_the_panels_and_text_is_readable():
    lab = LabExplorer(debounce_s=0)
    fig = lab.figure.fig
    assert all(ax.get_legend() is None for ax in fig.axes)
    renderer = fig.canvas.get_renderer()
    legend_box = lab.figure.legend.get_window_extent(renderer)
    for ax in fig.axes:
        assert not legend_box.overlaps(ax.get_window_extent(renderer))
    # tick labels at least 12 px tall at the image's natural size
    size_px = min(t.get_fontsize() for ax in fig.axes for t in ax.get_xticklabels()) * lab.figure.dpi / 72
    assert size_px >= 12


def test_a_new_setting_shows_the_runs_first_then_the_curve():
    import asyncio

    async def scenario():
        lab = LabExplorer(debounce_s=0.01)
        lab.coulomb.value = 3.0
        await asyncio.sleep(0.05)
        first = (lab.last_timing.get("curve_deferred"), lab.last_view.cost_curve is None)
        for _ in range(100):
            await asyncio.sleep(0.05)
            if lab.last_view.cost_curve is not None:
                break
        return lab, first

    lab, first = _run_in_loop(scenario())
    assert first == (True, True)
    assert lab.last_view.cost_curve is not None and abs(lab.last_view.ff_best_on_curve - 3.0) <= 0.125 + 1e-9
    assert "computing" not in lab.busy.value


def test_lab_says_when_the_stage_does_not_move():
    lab = LabExplorer(LabSettings(coulomb_a=1e6), debounce_s=0)
    assert "does not move" in lab.notes.value and "friction exceeds the drive" in lab.notes.value
    assert "∞" in lab.metrics.value  # never a J = 0 that reads as perfect


@pytest.mark.parametrize("change, name", [
    ({"ff_max": -1}, "ff_max"), ({"curve_points": 0}, "curve_points"), ({"f0_hz": 3.0}, "f0_hz"),
    ({"amplitude_m": 0.0}, "amplitude_m"), ({"harmonics": 1}, "harmonics"),
    ({"derivative_cutoff_hz": -5.0}, "derivative_cutoff_hz"),
])
def test_bad_settings_name_the_setting(change, name):
    m = LabModel()
    before = m.settings
    with pytest.raises(ValueError, match=rf"^{name}") as info:
        m.set(**change)
    assert "ff_gains" not in str(info.value) and "10000 Hz must" not in str(info.value)
    assert m.settings == before


def test_unknown_setting_is_a_type_error():
    with pytest.raises(TypeError, match="unknown setting"):
        LabModel().set(friction=2.0)


def test_simulator_state_is_reported():
    from shaketable_lab.widgets.explorer import _simulator_state

    LabModel().evaluate(0.0)
    assert _simulator_state() == "loaded"


def test_chapter_checks_leave_the_students_lab_alone():
    """The hidden cells of chapter 11 must not move the student's sliders or keep check objects."""
    from pathlib import Path

    import nbformat

    nb = nbformat.read(Path(__file__).resolve().parent.parent / "book" / "11_interactive_lab.ipynb", 4)
    hidden = [c.source for c in nb.cells if c.cell_type == "code" and "remove-cell" in c.metadata.get("tags", [])]
    assert hidden
    for src in hidden:
        assert "lab." not in src.replace("_lab.", "") and "lab =" not in src, src[:120]


def test_static_sliders_announce_values_and_have_distinct_names():
    import re

    pages = [static_fallback_html(g) for g in ("lab-friction", "lab-noise")]
    names = [n for p in pages for n in re.findall(r"aria-label='([^']*)'", p) if "," in n]
    assert len(names) == 4 and len(set(names)) == 4
    for p in pages:
        texts = re.findall(r"aria-valuetext='([^']*)'", p)
        assert texts and all(re.fullmatch(r"[0-9.]+ (A|mm)", t) for t in texts), texts
        assert "aria-live='polite'" in p and "stl-caption" in p
        alt = re.search(r"<img src='[^']*' alt='([^']*)'", p).group(1)
        assert "FF gain 0 A" in alt and "lab panels for the chosen values" not in alt


def test_static_alt_texts_follow_the_frames():
    for grid, spec in STATIC_GRIDS.items():
        alts = frame_alt_texts(grid)
        assert len(alts) == int(np.prod([len(a[3]) for a in spec["axes"]])) and len(set(alts)) == len(alts)
    # the frame at FF = 2 A, F_c = 2 A names both values
    axes = STATIC_GRIDS["lab-friction"]["axes"]
    flat = axes[0][3].index(2.0) * len(axes[1][3]) + axes[1][3].index(2.0)
    assert "FF gain 2 A, friction F_c 2 A" in frame_alt_texts("lab-friction")[flat]
