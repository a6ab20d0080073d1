"""End to end in a real client: JupyterLab on localhost, the lab notebook, MyST, a slider, a new picture.

One JupyterLab session over a copy of chapter 11 checks what a student sees:
MyST rendered (an exercise, its solution folded away), the live lab drawn,
a key press on the FF slider giving a new picture, the *Tune FF* result still
there after the redraw that follows it, and the derivative-filter dropdown
showing its label.  The latency of each control is measured by
``benchmarks/bench_lab_browser.py``, not here (no timed tests).
"""

import os
import shutil
from pathlib import Path

import pytest
from browser_support import launched_browser
from jupyterlab_support import (open_notebook, run_all_cells, running_jupyterlab,
                                wait_for_lab_image, wait_until_idle)

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def lab_page(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("jupyterlab")
    shutil.copy(ROOT / "book" / "11_interactive_lab.ipynb", tmp / "lab.ipynb")
    # every cell attached to the page (JupyterLab 4 otherwise detaches cells out of view, and a
    # located exercise far down the page can be gone before it is scrolled to)
    settings = tmp / ".config" / "lab" / "user-settings" / "@jupyterlab" / "notebook-extension"
    settings.mkdir(parents=True)
    (settings / "tracker.jupyterlab-settings").write_text('{"windowingMode": "none"}')
    with running_jupyterlab(tmp) as (base, token), launched_browser() as browser:
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        open_notebook(page, base, token, "lab.ipynb")
        yield page


def _shot(page, name):
    shot = Path(os.environ.get("TMPDIR", "/tmp")) / f"shaketable-jupyterlab-{name}.png"
    page.screenshot(path=str(shot), full_page=True)
    return shot


def test_myst_renders_exercises_with_their_solutions_folded(lab_page):
    page = lab_page
    exercise = page.locator(".jp-MarkdownCell .myst-exercise", has_text="11.1").first
    exercise.wait_for(timeout=30_000)
    exercise.scroll_into_view_if_needed()
    solution = page.locator(".jp-MarkdownCell details", has_text="Solution to Exercise").first
    solution.wait_for(state="attached", timeout=30_000)
    assert solution.evaluate("(d) => d.open") is False
    body = solution.locator(":scope > :not(summary)").first
    assert not body.is_visible()  # the worked solution is folded away
    # the raw markup is gone
    cell_text = page.locator(".jp-MarkdownCell", has=page.locator(".myst-exercise", has_text="11.1")) \
        .first.inner_text()
    assert "```{exercise}" not in cell_text and "{solution}" not in cell_text and ":class: dropdown" not in cell_text
    admonition = page.locator(".jp-MarkdownCell .myst-admonition", has_text="Learning goals").first
    admonition.scroll_into_view_if_needed()
    assert admonition.is_visible()


def test_lab_runs_a_slider_redraws_tune_message_stays_and_dropdown_is_labelled(lab_page):
    page = lab_page
    run_all_cells(page)
    try:
        image = wait_for_lab_image(page)
        wait_until_idle(page)
    except Exception as exc:
        outputs = page.locator(".jp-OutputArea-output").all_inner_texts()
        raise AssertionError(f"no live widget image after Run All (screenshot {_shot(page, 'run')}); "
                             f"outputs: {outputs[:3]}") from exc
    # the live explorer is shown, not the static fallback
    assert page.locator(".jp-OutputArea-output .stl-fallback").count() == 0
    live = page.locator(".stl-live").first
    live.scroll_into_view_if_needed()

    # the dropdown shows a label for "off (paper)" (its value used to be None: blank)
    select = live.locator(".widget-dropdown select").first
    assert select.evaluate("(s) => s.selectedIndex") == 0
    shown = select.evaluate("(s) => s.options[s.selectedIndex].textContent")
    assert shown.replace("\xa0", " ").strip() == "off (paper)"  # ipywidgets writes non-breaking spaces

    # a key press on the FF handle gives a new picture; the handle is named and speaks its unit
    slider = live.locator(".widget-slider", has=page.locator(".widget-label", has_text="FF gain (A)")).first
    handle = slider.locator(".noUi-handle")
    src_before = image.get_attribute("src")
    handle.focus()
    for _ in range(4):
        handle.press("ArrowRight")
    page.wait_for_function(
        "(src) => { const i = document.querySelector('.jp-OutputArea-output .widget-image');"
        " return i && i.src !== src && i.complete && i.naturalWidth > 0; }", arg=src_before, timeout=60_000)
    page.wait_for_function("(h) => h.getAttribute('aria-label') === 'FF gain'"
                           " && /^[0-9.]+ A$/.test(h.getAttribute('aria-valuetext') || '')",
                           arg=handle.element_handle(), timeout=20_000)
    box = slider.locator("xpath=..").locator(".stl-value-box input").first
    page.wait_for_function("([h, b]) => parseFloat(h.getAttribute('aria-valuetext')) === parseFloat(b.value)",
                           arg=[handle.element_handle(), box.element_handle()], timeout=20_000)
    assert float(box.input_value()) == pytest.approx(0.2)  # four steps of 0.05 A, no 0.20000000000000004

    # Tune FF: the result stays after the delayed redraw that moving the slider causes
    button = live.locator("button", has_text="Tune FF")
    before_tune = image.get_attribute("src")
    button.click()
    status = live.locator(".widget-html", has_text="FF* =").first
    status.wait_for(timeout=120_000)
    page.wait_for_function(
        "(src) => document.querySelector('.jp-OutputArea-output .widget-image').src !== src",
        arg=before_tune, timeout=60_000)
    wait_until_idle(page)
    page.wait_for_timeout(1500)  # well past the debounce and any redraw it triggers
    assert "FF* =" in status.inner_text() and "runs" in status.inner_text(), _shot(page, "tune")
    ff_now = float(box.input_value())
    assert 1.8 <= ff_now <= 2.2  # the slider moved to FF* (F_c = 2 A)
    assert page.locator(".jp-OutputArea-output [data-mime-type='application/vnd.jupyter.stderr']").count() == 0
