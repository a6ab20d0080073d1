"""Every chapter as a student reads it in JupyterLab: after *Run All* no raw role, key or name.

The chapters quote their numbers with MyST's ``{eval}`` role (``num.<name>``) and
cite with ``{eval}`cite.t("key")```; jupyterlab-myst renders both from the
kernel.  Before the run a one-line notice says numbers are still to come; after
it, no ``{glue``, ``{cite``, ``{eval}``, unevaluated ``num.…`` / ``cite.…``
expression or evaluation error may remain in any Markdown cell, and every
exercise shows the id its ``check`` takes.  One JupyterLab serves all chapters;
its notebook windowing is off so that every cell is attached to the page and read. The
application is loaded once; each chapter is opened in it (JupyterLab's ``docmanager:open``)
after the previous one is saved and closed, as a student goes from one chapter to the next.
"""

import json
import json as _json
import re
import shutil
import urllib.request
from pathlib import Path

import pytest
from browser_support import launched_browser
from jupyterlab_support import run_all_cells, running_jupyterlab, wait_until_idle

ROOT = Path(__file__).resolve().parent.parent
CHAPTERS = sorted(p.name for p in (ROOT / "book").glob("[01][0-9]_*.ipynb"))
RAW = re.compile(r"\{(glue|cite|eval)[:}]")
UNEVALUATED = ("() => Array.from(document.querySelectorAll('.jp-MarkdownCell code'))"
               ".filter(c => /^(num\\.[A-Za-z_]\\w*|cite\\.[tp]\\(.*\\))$/.test(c.textContent.trim()))"
               ".map(c => c.textContent)")


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("chapters")
    for name in CHAPTERS:
        shutil.copy(ROOT / "book" / name, tmp / name)
    settings = tmp / ".config" / "lab" / "user-settings" / "@jupyterlab" / "notebook-extension"
    settings.mkdir(parents=True)
    (settings / "tracker.jupyterlab-settings").write_text(json.dumps({"windowingMode": "none"}))
    with running_jupyterlab(tmp, expose_app=True) as (base, token), launched_browser() as browser:
        page = browser.new_page(viewport={"width": 1300, "height": 1000})
        page.goto(f"{base}/lab/workspaces/chapters?reset&token={token}")
        page.wait_for_function("() => window.jupyterapp && window.jupyterapp.started", timeout=90_000)
        page.evaluate("() => window.jupyterapp.started")
        try:
            yield base, token, page
        finally:
            page.close()


_OPEN = """async (name) => {
    const app = window.jupyterapp;
    await app.restored;
    if (app.shell.currentWidget) await app.commands.execute('docmanager:save');
    await app.commands.execute('application:close-all');
    await app.commands.execute('docmanager:open', {path: name});
}"""


def _open_alone(page, name):
    """Open ``name`` in the running JupyterLab, every other document closed (and saved, so that
    no dialog asks), and wait until its kernel is idle."""
    page.evaluate(_OPEN, name)
    page.wait_for_function("(n) => { const w = window.jupyterapp.shell.currentWidget;"
                           " return w && w.context && w.context.path === n; }", arg=name, timeout=90_000)
    assert page.locator(".jp-NotebookPanel").count() == 1
    page.wait_for_selector(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook-ExecutionIndicator[data-status='idle']",
                           timeout=90_000)


def _shut_down_kernels(base, token):
    """Stop every session, so that one chapter's kernel does not run beside the next."""
    with urllib.request.urlopen(f"{base}/api/sessions?token={token}", timeout=10) as r:
        sessions = _json.load(r)
    for session in sessions:
        req = urllib.request.Request(f"{base}/api/sessions/{session['id']}?token={token}", method="DELETE")
        urllib.request.urlopen(req, timeout=30).close()


def _markdown_text(page):
    return "\n".join(page.locator(".jp-MarkdownCell").all_inner_texts())


@pytest.mark.parametrize("name", CHAPTERS)
def test_chapter_shows_numbers_not_markup_after_run_all(lab, name):
    base, token, page = lab
    try:
        _open_alone(page, name)
        page.locator(".jp-MarkdownCell").first.wait_for(timeout=60_000)
        if "{eval}" in (ROOT / "book" / name).read_text():
            try:
                page.wait_for_function("() => Array.from(document.querySelectorAll('.jp-MarkdownCell'))"
                                       ".some(c => c.innerText.includes('Run All Cells'))", timeout=30_000)
            except Exception:
                raise AssertionError(f"{name}: no notice that the numbers come with the run") from None
        menus = page.locator(".lm-MenuBar-itemLabel").all_inner_texts()
        assert "Nbgrader" not in menus, "nbgrader's instructor menus show in the students' JupyterLab"
        run_all_cells(page)
        wait_until_idle(page, timeout_ms=900_000)
        try:
            page.wait_for_function(f"() => ({UNEVALUATED})().length === 0", timeout=120_000)
        except Exception:
            left = page.evaluate(UNEVALUATED)
            raise AssertionError(f"{name}: {len(left)} expressions still unevaluated after Run All: {left[:8]}")
        text = _markdown_text(page)
        raw = sorted(set(m.group(0) for m in RAW.finditer(text)))
        assert not raw, f"{name}: raw roles left in the rendered text: {raw}"
        errors = page.locator(".jp-MarkdownCell [data-mime-type='application/vnd.jupyter.stderr']")
        assert errors.count() == 0, f"{name}: an expression failed: {errors.first.inner_text()}"
        chapter = int(name[:2])
        titles = page.locator(".jp-MarkdownCell .myst-exercise").all_inner_texts()
        for t in titles:
            assert re.search(rf"\b{chapter}\.\d+\b", t.split("\n")[0]), f"{name}: exercise title without its id: {t[:80]}"
    finally:
        _shut_down_kernels(base, token)
