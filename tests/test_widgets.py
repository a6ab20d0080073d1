"""The lab driven from Python: sliders and button change the outputs; edge cases are explained."""

import json

import numpy as np
import pytest

from shaketable_lab import _validate
from shaketable_lab.widgets import (FRAME_BUDGET, STATIC_GRIDS, LabExplorer, LabModel, LabSettings,
                                    allowed_f0, frame_alt_texts, render_static_frames,
                                    static_fallback_html)
from shaketable_lab.widgets.controls import CONTROLS, FF_FIELD, Control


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


# -- issue 14: the controls come from one table -----------------------------------------------

def _descendants(widget):
    yield widget
    for child in getattr(widget, "children", ()):
        yield from _descendants(child)


def _row(name):
    return next(c for c in CONTROLS if c.name == name)


def test_the_table_names_every_public_control_with_the_descriptions_the_a11y_script_reads():
    """The chapter, the tests and the JupyterLab script use these names and labels; the table keeps them."""
    lab = LabExplorer(debounce_s=0)
    shown = {c.name: getattr(lab, c.name).description for c in CONTROLS}
    assert shown == {"ff": "FF gain (A)", "coulomb": "friction F_c (A)", "noise": "noise ± (mm)",
                     "f0": "f0 (Hz)", "amplitude": "amplitude (cm)", "eta": "η, Eq. 8",
                     "periods": "periods N + 1", "filter": "derivative filter"}
    tree = list(_descendants(lab.widget))
    for c in CONTROLS:  # every row is on screen, as its slider-and-box pair where it has one
        box = getattr(lab, f"_{c.name}").box if c.kind == "number" else getattr(lab, c.name)
        assert any(w is box for w in tree), c.name
    # the static lab names its axes and units as the live controls do
    for spec in STATIC_GRIDS.values():
        for field, label, _unit, _values in spec["axes"]:
            assert label == next(c for c in CONTROLS if c.field == field).label


def test_every_control_shows_its_scale_times_the_setting():
    s = LabSettings(coulomb_a=1.5, noise_m=2e-5, f0_hz=2.0, amplitude_m=0.05, eta=0.99, periods=6,
                    derivative_cutoff_hz=200.0)
    lab = LabExplorer(s, debounce_s=0)
    for c in CONTROLS:
        setting = 0.0 if c.field == FF_FIELD else getattr(s, c.field)
        assert getattr(lab, c.name).value == pytest.approx(c.scale * setting, rel=1e-12), c.name
    # the same numbers written out by hand: 0.02 mm of noise, a 5 cm amplitude
    assert (lab.noise.value, lab.amplitude.value, lab.coulomb.value, lab.periods.value) == (0.02, 5.0, 1.5, 6)
    assert lab._noise.text.value == 0.02 and lab._amplitude.text.value == 5.0
    assert (lab.f0.value, lab.eta.value, lab.filter.value) == (2.0, 0.99, 200.0)
    assert lab.model.settings == s  # building the controls changed no setting


ROUND_TRIPS = [  # (control, a value typed in its unit, the setting it must give in SI units)
    ("ff", 2.5, 2.5), ("coulomb", 3.0, 3.0), ("noise", 0.05, 5e-5), ("f0", 2.0, 2.0),
    ("amplitude", 2.5, 0.025), ("eta", 0.99, 0.99), ("periods", 5, 5), ("filter", 100.0, 100.0),
]


def test_the_round_trips_cover_every_row():
    assert sorted(name for name, _, _ in ROUND_TRIPS) == sorted(c.name for c in CONTROLS)


@pytest.mark.parametrize("name, shown, si", ROUND_TRIPS)
def test_each_control_round_trips_to_the_settings(name, shown, si):
    lab = LabExplorer(debounce_s=0)
    row = _row(name)
    assert getattr(lab, name).value != shown  # the value moves
    getattr(lab, name).value = shown
    used = lab.last_view.ff_gain if name == "ff" else getattr(lab.model.settings, row.field)
    assert used == pytest.approx(si, rel=1e-12)
    fresh = LabModel(lab.model.settings).evaluate(lab.last_view.ff_gain, with_curve=False)
    drawn = lab.last_view.compensated
    assert drawn.y is not None and np.array_equal(fresh.compensated.y, drawn.y)  # the run drawn is the new one
    assert row.shown(used) == pytest.approx(shown, rel=1e-12) and row.setting(shown) == pytest.approx(si)
    assert lab._read_controls()[row.field] == pytest.approx(si, rel=1e-12)


def test_the_off_filter_is_none_in_the_settings_and_zero_on_screen():
    row = _row("filter")
    assert row.setting(0.0) is None and row.shown(None) == 0.0
    with pytest.raises(ValueError, match="coulomb_a cannot be None"):
        _row("coulomb").shown(None)


def test_settings_beyond_the_usual_ranges_widen_them():
    s = LabSettings(coulomb_a=7.0, noise_m=5e-4, amplitude_m=0.005, periods=30, ff_max=8.0)
    lab = LabExplorer(s, debounce_s=0)
    assert (lab.coulomb.max, lab.coulomb.value) == (7.0, 7.0)
    assert (lab.noise.max, lab.noise.value) == (0.5, 0.5)
    assert (lab.amplitude.min, lab.amplitude.value, lab.amplitude.max) == (0.5, 0.5, 15.0)
    assert (lab.periods.max, lab.periods.value) == (30, 30)
    assert lab.ff.max == 8.0 and LabExplorer(debounce_s=0).ff.max == 6.0  # the FF slider ends at ff_max
    assert lab.model.settings == s


def test_writing_settings_sets_every_control_widens_and_computes_once():
    lab = LabExplorer(debounce_s=0)
    calls = []
    original = lab.update
    lab.update = lambda: (calls.append(1), original())
    s = LabSettings(coulomb_a=7.0, noise_m=5e-5, f0_hz=4.0, amplitude_m=0.25, eta=0.9, periods=30,
                    derivative_cutoff_hz=500.0, seed=11)
    lab._write_controls(s, ff_gain=1.5)
    assert calls == [1] and lab.model.settings == s
    for c in CONTROLS:
        setting = 1.5 if c.field == FF_FIELD else getattr(s, c.field)
        assert getattr(lab, c.name).value == pytest.approx(c.scale * setting, rel=1e-12), c.name
    assert (lab.coulomb.max, lab.amplitude.max, lab.periods.max) == (7.0, 25.0, 30)
    assert lab.last_view.ff_gain == 1.5 and lab.last_view.uncompensated.settings.amplitude_m == 0.25
    # a bad setting is refused under its name and leaves every control as it was
    before = {c.name: getattr(lab, c.name).value for c in CONTROLS}
    with pytest.raises(ValueError, match="^amplitude_m"):
        lab._write_controls(LabSettings(amplitude_m=0.0))
    assert {c.name: getattr(lab, c.name).value for c in CONTROLS} == before and lab.model.settings == s


def test_a_new_row_in_the_table_is_a_working_control(monkeypatch):
    monkeypatch.setattr(LabExplorer, "CONTROLS", CONTROLS + (
        Control("seed", "seed", "noise seed", "", lo=0, hi=10_000, step=1, integer=True),))
    lab = LabExplorer(LabSettings(noise_m=1e-4), debounce_s=0)
    assert lab.seed.value == 2019 and lab.seed.description == "noise seed"
    assert any(w is lab._seed.box for w in _descendants(lab.widget))
    rms_before = lab.last_view.uncompensated.metrics().rms_error_m
    lab.seed.value = 7
    assert lab.model.settings.seed == 7 and lab.last_view.uncompensated.settings.seed == 7
    assert lab.last_view.uncompensated.metrics().rms_error_m != rms_before  # other noise, other run
    lab._seed.text.value = 20_000  # typed beyond the range: said, not hidden
    assert lab.seed.value == 10_000 and "outside" in lab._seed.note.value


def test_a_row_with_a_scale_replaces_a_control_without_other_code(monkeypatch):
    """The filter dropdown replaced by a slider in kHz: the conversion is the row's scale alone."""
    table = tuple(c for c in CONTROLS if c.name != "filter") + (
        Control("cutoff", "derivative_cutoff_hz", "filter cutoff", "kHz", scale=1e-3, lo=0.0, hi=1.0,
                step=0.05, optional=True),)
    monkeypatch.setattr(LabExplorer, "CONTROLS", table)
    lab = LabExplorer(LabSettings(derivative_cutoff_hz=500.0), debounce_s=0)
    assert lab.cutoff.value == 0.5 and lab.cutoff.description == "filter cutoff (kHz)"
    assert not hasattr(lab, "filter")
    lab.cutoff.value = 0.2
    assert lab.model.settings.derivative_cutoff_hz == pytest.approx(200.0)
    lab.cutoff.value = 0.0
    assert lab.model.settings.derivative_cutoff_hz is None


def test_the_ff_study_shows_the_ff_row_only():
    lab = LabExplorer(debounce_s=0, controls="ff")
    tree = list(_descendants(lab.widget))
    assert any(w is lab._ff.box for w in tree)
    assert not any(w is lab._coulomb.box or w is lab.f0 or w is lab.filter for w in tree)


@pytest.mark.parametrize("change, name", [
    ({"kind": "knob"}, "kind"), ({"field": "friction"}, "field"), ({"scale": 0.0}, "scale"),
    ({"scale": float("nan")}, "scale"), ({"hi": 0.0}, "hi"), ({"hi": "friction"}, "hi"), ({"step": 0.0}, "step"),
    ({"kind": "selection"}, "options"), ({"name": "_x"}, "name"), ({"name": "a b"}, "name"),
])
def test_a_bad_row_names_what_is_wrong(change, name):
    row = dict(name="x", field="seed", label="x", unit="", lo=0.0, hi=1.0, step=0.1)
    with pytest.raises(ValueError, match=rf"^{name} must"):
        Control(**{**row, **change})


@pytest.mark.parametrize("edit, words", [
    (lambda t: t + (t[1],), "own name"),
    (lambda t: t + (Control("friction2", "coulomb_a", "x", "A", hi=5.0, step=0.1),), "own field"),
    (lambda t: t[1:], "one 'ff_gain' row"),
    (lambda t: t + (Control("update", "seed", "x", "", hi=5.0),), "taken"),
])
def test_a_bad_table_is_refused_by_the_explorer(monkeypatch, edit, words):
    monkeypatch.setattr(LabExplorer, "CONTROLS", edit(CONTROLS))
    with pytest.raises(ValueError, match=words):
        LabExplorer(debounce_s=0)


# ---------------------------------------------------------------------------------------------
# LabModel.set validates before it changes anything


@pytest.mark.parametrize("change, name", [
    ({"ff_max": 1e300}, "ff_max"),
    ({"amplitude_m": 1e300}, "amplitude_m"),
    ({"periods": 10**9}, "periods"),
    ({"f0_hz": 1e-5}, "f0_hz"),
    ({"curve_points": 10**7}, "curve_points"),
])
def test_lab_model_set_refuses_by_name(monkeypatch, change, name):
    monkeypatch.setenv(_validate.MEMORY_ENV, "2G")
    model = LabModel()
    before = model.settings
    with pytest.raises(ValueError) as info:
        model.set(**change)
    assert info.value.parameters[0] == name
    assert "ff_gains" not in str(info.value)
    assert model.settings == before


def test_lab_model_defaults_still_pass(monkeypatch):
    monkeypatch.setenv(_validate.MEMORY_ENV, "2G")
    assert LabModel().set(ff_max=1e9, amplitude_m=1000.0) == LabSettings(ff_max=1e9,
                                                                          amplitude_m=1000.0)
