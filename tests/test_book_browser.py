"""The built HTML book in headless Chromium: offline pages, images, typeset math, links, the static
lab; WCAG 2.1 A/AA by axe-core in light and dark mode, the phone layout, page weight, alt texts."""

import re
import sys
from pathlib import Path
from urllib.parse import urlparse

import pytest
from browser_support import (AXE_JS, HTML, PHONE, ROOT, WCAG21_AA_TAGS, axe_source, built_pages,
                             goto_settled, launched_browser, offline_context, require, served,
                             wait_until_typeset)

PAGES = sorted(p.relative_to(HTML).as_posix() for p in (HTML / "book").glob("*.html")) if HTML.exists() else []
ALL_PAGES = built_pages()  # the chapters, API pages, bibliography, general and module index, search
CHAPTERS = [p for p in PAGES if re.match(r"book/\d\d_", p)]
PAGE_BUDGET_BYTES = 4_500_000  # the lab page with every frame it can show
# What a reader's browser fetches to show a page (first load, nothing cached, 1280 x 800 window,
# figures below the window not yet fetched): the goal of issue 13 is 1.5 MB per chapter, down from
# 3.6-4.1 MB. Measured as the decoded bytes the book's files take (the test server sends them
# uncompressed, as a laptop's file:// copy does); a compressing web server sends about a third.
FIRST_LOAD_BUDGET_BYTES = 1_500_000


@pytest.fixture(scope="module")
def site():
    require((HTML / "index.html").exists(), "the book is not built (run `make book` first)")
    with served(HTML) as base, launched_browser() as browser:
        yield base, browser


def _open(browser, base, page_path):
    ctx = browser.new_context()
    external, failed = [], []

    def route(r):
        host = urlparse(r.request.url).hostname
        if r.request.url.startswith(("data:", "blob:")) or host == "127.0.0.1":
            r.continue_()
        else:
            external.append(r.request.url)
            r.abort()

    ctx.route("**/*", route)
    page = ctx.new_page()
    page.on("requestfailed", lambda req: failed.append(req.url))
    response = goto_settled(page, base, page_path)
    return ctx, page, response, external, failed


def test_every_chapter_is_built():
    require(bool(PAGES), "the book is not built (run `make book` first)")
    names = {Path(p).stem for p in PAGES}
    for n in ("01_introduction", "06_harmonics_in_noise", "11_interactive_lab",
              "12_replaying_an_earthquake", "api_reference", "bibliography"):
        assert n in names
    # the API reference is split by floor of the library (one page was 1.5 MB with ~560 equations)
    api = sorted(n for n in names if n.startswith("api_reference_"))
    assert len(api) >= 6, api
    for n in api:
        assert (HTML / "book" / f"{n}.html").stat().st_size < 600_000, n


_AXE_RUN = """async (tags) => {
    const r = await axe.run(document, {runOnly: {type: 'tag', values: tags}});
    return r.violations.map(v => v.id + ' (' + v.impact + '): ' +
        v.nodes.slice(0, 5).map(n => n.target.join(' ')).join(' | '));
}"""


@pytest.fixture(scope="module")
def visits(site):
    """Each page opened once, the findings of every check kept for the tests that read them.

    ``visits(page_path)`` loads the page in a desktop window (1280 x 800), light mode, no
    network, and records in turn: the first load's bytes (before lazy figures are asked for);
    the load checks (every image, every equation typeset, links, nothing fetched from
    outside); axe-core's WCAG 2.1 A/AA check; then, on the same page, the reader's switch to
    dark mode (the theme's own button, with the system preference dark too) and axe again;
    then the window narrowed to a 390 px phone's width and the overflow check (the book's
    script re-marks scroll boxes on resize, as a phone turned on its side does). One load
    per page instead of three takes about half off the browser tests; each check still
    fails on its own.
    """
    base, browser = site
    axe = axe_source() if AXE_JS.exists() else None
    seen = {}

    def visit(page_path):
        if page_path not in seen:
            seen[page_path] = _visit(browser, base, page_path, axe)
        return seen[page_path]
    return visit


_TO_DARK = """() => {
    const button = document.querySelector('.theme-switch-button');
    if (!button) return document.documentElement.dataset.theme;
    for (let i = 0; i < 3 && document.documentElement.dataset.theme !== 'dark'; i++) button.click();
    return document.documentElement.dataset.theme;
}"""


_SETTLED = """async () => {
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
    await Promise.all(document.getAnimations().map(a => a.finished.catch(() => null)));
}"""


def _visit(browser, base, page_path, axe):
    found = {}
    ctx = offline_context(browser, mode="light", viewport={"width": 1280, "height": 800})
    external, failed, fetched = [], [], {}

    def route(r):  # offline_context's rule, recording what it refuses
        host = urlparse(r.request.url).hostname
        if r.request.url.startswith(("data:", "blob:")) or host == "127.0.0.1":
            r.continue_()
        else:
            external.append(r.request.url)
            r.abort()

    ctx.unroute("**/*")
    ctx.route("**/*", route)
    try:
        page = ctx.new_page()
        page.on("requestfailed", lambda req: failed.append(req.url))
        page.on("requestfinished",
                lambda req: fetched.__setitem__(req.url, req.sizes()["responseBodySize"]))
        response = goto_settled(page, base, page_path)
        wait_until_typeset(page)
        found["theme_light"] = page.evaluate("() => document.documentElement.dataset.theme")
        page.wait_for_load_state("networkidle")
        found["fetched"] = dict(fetched)
        found["math_count"] = page.locator(".math").count()
        found.update(_load_checks(page, response))
        if axe is not None:
            page.add_script_tag(content=axe)
            found["axe_light"] = page.evaluate(_AXE_RUN, WCAG21_AA_TAGS)
            page.emulate_media(color_scheme="dark")
            found["theme_dark"] = page.evaluate(_TO_DARK)
            # the theme fades its colours in: axe reads them once every transition has ended
            page.evaluate(_SETTLED)
            found["axe_dark"] = page.evaluate(_AXE_RUN, WCAG21_AA_TAGS)
        page.set_viewport_size(PHONE["viewport"])
        # the book's resize handler and the theme's are debounced (up to 300 ms)
        page.wait_for_timeout(400)
        found["overflow"] = page.evaluate(_OVERFLOW)
        found["external"], found["failed"] = list(external), list(failed)
        return found
    finally:
        ctx.close()


def _load_checks(page, response) -> dict:
    """What a reader gets: status, images, typeset equations, rendered tables, the links."""
    out = {"status": response.status}
    # figures load lazily (tools/book_html.py); here every one is asked for at once
    page.evaluate("() => document.querySelectorAll('img[loading=lazy]').forEach(i => { i.loading = 'eager'; })")
    page.wait_for_function("""() => Array.from(document.images).every(i => i.complete)
        && Array.from(document.querySelectorAll('.math'))
                .every(e => e.querySelector('mjx-container'))""", timeout=120_000)
    out["broken"] = page.evaluate("""() => Array.from(document.images)
        .filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src)""")
    out["raw_math"] = page.evaluate("""() => Array.from(document.querySelectorAll('.math'))
        .filter(e => !e.querySelector('mjx-container')).length""")
    out["article"] = page.inner_text("article") if page.locator("article").count() else ""
    out["hrefs"] = page.evaluate("() => Array.from(document.querySelectorAll('a[href]')).map(a => a.href)")
    return out


@pytest.mark.parametrize("page_path", ["index.html"] + PAGES)
def test_page_loads_offline_with_images_math_and_links(visits, page_path):
    v = visits(page_path)
    assert v["status"] == 200
    assert v["broken"] == []  # every image loaded
    # equations typeset by the book's own MathJax: output present, no raw TeX left
    assert v["raw_math"] == 0
    if v["math_count"]:
        assert "\\frac" not in v["article"] and "\\tag" not in v["article"] and "$$" not in v["article"]
    # Markdown outputs (tables) are rendered, not shown as raw pipes
    assert not re.search(r"\|\s*[-—–]+\s*\|", v["article"]), "raw Markdown table"
    # internal links resolve
    for href in set(v["hrefs"]):
        url = urlparse(href)
        if url.hostname != "127.0.0.1" or url.scheme not in ("http", "https"):
            continue
        target = HTML / url.path.lstrip("/")
        if url.path.endswith("/"):
            target = target / "index.html"
        assert target.exists(), f"{page_path}: broken link {href}"
    # nothing is fetched from outside the book: it works from a copy with no network
    assert v["external"] == [], v["external"]
    assert v["failed"] == [], v["failed"]


def test_chapter_pages_offer_the_notebook_download(site):
    base, browser = site
    ctx, page, *_ = _open(browser, base, "book/03_pd_design.html")
    try:
        links = page.evaluate("() => Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href'))")
        ipynb = [h for h in links if h.endswith(".ipynb")]
        assert ipynb, "no download link to the notebook"
        assert (HTML / "book" / ipynb[0]).resolve().exists() or (HTML / ipynb[0].lstrip("./")).exists()
    finally:
        ctx.close()


def test_static_lab_slider_changes_the_picture(site):
    base, browser = site
    ctx, page, response, external, _ = _open(browser, base, "book/11_interactive_lab.html")
    try:
        lab = page.locator("#stl-lab-friction")
        img = lab.locator("img")
        page.wait_for_function("() => { const i = document.querySelector('#stl-lab-friction img');"
                               " return i && i.complete && i.naturalWidth > 0; }")
        src0, shot0, alt0 = img.get_attribute("src"), img.screenshot(), img.get_attribute("alt")
        names = page.locator(".stl-fallback input[type=range]").evaluate_all(
            "(es) => es.map((e) => e.getAttribute('aria-label'))")
        assert len(names) == len(set(names)) == 4  # every slider of the page has its own name
        for axis in range(2):
            slider = lab.locator("input[type=range]").nth(axis)
            slider.evaluate("(e) => { e.value = String(Number(e.max)); "
                            "e.dispatchEvent(new Event('input', {bubbles: true})); }")
            page.wait_for_function("() => { const i = document.querySelector('#stl-lab-friction img');"
                                   " return i.complete && i.naturalWidth > 0; }")
            src1, shot1, alt1 = img.get_attribute("src"), img.screenshot(), img.get_attribute("alt")
            assert src1 != src0 and shot1 != shot0
            assert alt1 != alt0 and len(alt1.split()) >= 4  # the alt says what this frame shows
            shown = slider.evaluate("(e) => e.parentElement.querySelector('.stl-value').textContent")
            assert slider.get_attribute("aria-valuetext") == shown  # announced as shown, with unit
            assert re.search(r"\d \S+$", shown), shown
            src0, shot0, alt0 = src1, shot1, alt1
        caption = lab.locator("[aria-live=polite]")
        assert caption.count() == 1 and "4 A" in caption.inner_text()
        assert "4 A" in lab.inner_text()
        # the live widget is not on the page, the fallback is
        assert page.locator(".jupyter-widgets").count() == 0
        assert page.locator(".stl-fallback").count() == 2
    finally:
        ctx.close()


def test_every_frame_is_there_and_the_lab_page_stays_small():
    require((HTML / "_lab").exists(), "the book is not built (run `make book` first)")
    from shaketable_lab.widgets.static import FRAME_BUDGET, STATIC_GRIDS, _frame_name, _grid_indices

    total = 0
    for name, spec in STATIC_GRIDS.items():
        for idx in _grid_indices(spec["axes"]):
            frame = HTML / "_lab" / name / _frame_name(idx)
            assert frame.exists(), f"frame dropped: {frame}"
            total += frame.stat().st_size
    assert total <= FRAME_BUDGET["bytes"]
    page = (HTML / "book" / "11_interactive_lab.html").stat().st_size
    lab_frames = sum(f.stat().st_size for g in ("lab-friction", "lab-noise")
                     for f in (HTML / "_lab" / g).glob("*.png"))
    assert page + lab_frames <= PAGE_BUDGET_BYTES


# --- accessibility, phone layout, weight (issue 13) ----------------------------------------------

@pytest.mark.parametrize("mode", ["light", "dark"])
@pytest.mark.parametrize("page_path", ALL_PAGES)
def test_axe_finds_no_wcag21_aa_violation(visits, page_path, mode):
    require(AXE_JS.exists(), "axe-core is not installed (npm ci)")
    v = visits(page_path)
    # the page really is in the mode under test (the stored choice, then the theme's button)
    assert v[f"theme_{mode}"] == mode
    assert v[f"axe_{mode}"] == [], f"{page_path} ({mode}): " + "; ".join(v[f"axe_{mode}"])


def test_root_redirect_is_a_labelled_page():
    require((HTML / "index.html").exists(), "the book is not built (run `make book` first)")
    text = (HTML / "index.html").read_text(encoding="utf-8")
    assert re.search(r'<html lang="en"', text)
    title = re.search(r"<title>([^<]+)</title>", text)
    assert title and title.group(1).strip()
    target = re.search(r'http-equiv="Refresh" content="0; url=([^"]+)"', text).group(1)
    assert (HTML / target).exists()
    assert f'href="{target}"' in text  # a visible link for a browser that does not follow it


_OVERFLOW = """() => {
    const W = document.documentElement.clientWidth;
    const scrolls = e => ['auto', 'scroll'].includes(getComputedStyle(e).overflowX);
    const sticking = [];
    for (const e of document.querySelectorAll('article.bd-article *, .prev-next-area *')) {
        const r = e.getBoundingClientRect();
        if (r.width === 0 || r.right <= W + 1 || e.closest('mjx-assistive-mml')) continue;
        // inside a box of its own that scrolls and itself fits the screen: the reader can scroll it
        let a = e.parentElement, held = false;
        for (; a && a !== document.body; a = a.parentElement) {
            if (scrolls(a) && a.getBoundingClientRect().right <= W + 1) { held = true; break; }
        }
        if (!held) sticking.push(e.tagName.toLowerCase() + '.' + String(e.getAttribute('class') || '')
                                 .split(' ').slice(0, 2).join('.') + ' to ' + Math.round(r.right) + ' px');
    }
    // a box that scrolls must be reachable from the keyboard (WCAG 2.1.1)
    const unreachable = [];
    for (const e of document.querySelectorAll('article.bd-article *')) {
        if (!scrolls(e) || e.scrollWidth <= e.clientWidth + 1) continue;
        if (e.tabIndex >= 0 || e.querySelector('a[href], button, input, select, textarea, [tabindex]')) continue;
        unreachable.push(e.tagName.toLowerCase() + '.' + String(e.getAttribute('class') || '').split(' ')[0]);
    }
    return {page: document.documentElement.scrollWidth, W, sticking: sticking.slice(0, 10),
            unreachable: unreachable.slice(0, 10)};
}"""


@pytest.mark.parametrize("page_path", ALL_PAGES)
def test_no_horizontal_overflow_on_a_390_px_phone(visits, page_path):
    r = visits(page_path)["overflow"]
    assert r["page"] <= r["W"], f"{page_path}: the page is {r['page']} px wide on a {r['W']} px screen"
    assert r["sticking"] == [], f"{page_path}: cut off at {r['W']} px: {r['sticking']}"
    assert r["unreachable"] == [], f"{page_path}: scroll boxes without a keyboard stop: {r['unreachable']}"


@pytest.mark.parametrize("page_path", ALL_PAGES)
def test_first_load_stays_within_the_page_weight_budget(visits, page_path):
    v = visits(page_path)
    fetched = v["fetched"]
    total = sum(fetched.values())
    biggest = sorted(fetched.items(), key=lambda kv: -kv[1])[:5]
    assert total <= FIRST_LOAD_BUDGET_BYTES, (
        f"{page_path}: {total / 1e6:.2f} MB on first load; biggest: "
        + ", ".join(f"{urlparse(u).path.rsplit('/', 1)[-1]} {n / 1e3:.0f} kB" for u, n in biggest))
    # the 1.5 MB icon script is gone, and MathJax comes only where there is an equation
    assert not any("fontawesome.js" in u for u in fetched)
    if v["math_count"] == 0:
        assert not any("/_static/mathjax/" in u for u in fetched), f"{page_path} loads MathJax without math"


_PATH_OR_HASH = re.compile(r"(\.(png|jpe?g|svg|gif|webp)\b)|[0-9a-f]{16,}|^(\.\./|/|_images)", re.I)


@pytest.mark.parametrize("page_path", CHAPTERS)
def test_every_figure_has_a_real_alt_text(page_path):
    """WCAG 1.1.1: a sentence saying what the figure shows, not its file name or hash, not empty."""
    text = (HTML / page_path).read_text(encoding="utf-8")
    article = text[text.find("<article"):text.find("</article>")]
    bad = []
    for tag in re.findall(r"<img\b[^>]*>", article):
        alt = re.search(r'\balt="([^"]*)"', tag) or re.search(r"\balt='([^']*)'", tag)
        alt = alt.group(1).strip() if alt else ""
        if len(alt.split()) < 4 or _PATH_OR_HASH.search(alt):
            bad.append(alt or "(no alt)")
    assert bad == [], f"{page_path}: {len(bad)} figure(s) without a real alt text: {bad[:5]}"


@pytest.mark.parametrize("page_path", CHAPTERS)
def test_figures_open_full_size_with_a_tap(page_path):
    text = (HTML / page_path).read_text(encoding="utf-8")
    links = re.findall(r'<a class="stl-figure-link" href="([^"]+)"[^>]*><img\b[^>]*\bsrc="([^"]+)"', text)
    figures = re.findall(r'<img\b[^>]*\bsrc="(?:\.\./)*_images/', text)
    assert len(links) == len(figures)
    for href, src in links:
        assert href == src and (HTML / "book" / href).resolve().is_file()


def test_dark_mode_shows_figures_as_drawn(site):
    base, browser = site
    ctx = offline_context(browser, mode="dark")
    try:
        page = ctx.new_page()
        page.goto(f"{base}/book/03_pd_design.html", wait_until="load")
        filters = page.evaluate("() => Array.from(document.querySelectorAll('article img'))"
                                ".map(i => getComputedStyle(i).filter)")
        assert filters and set(filters) == {"none"}
    finally:
        ctx.close()


def test_the_html_fixes_are_idempotent(tmp_path):
    """A page the build already fixed comes out of the fixes unchanged (incremental builds)."""
    require(bool(CHAPTERS), "the book is not built (run `make book` first)")
    sys.path.insert(0, str(ROOT / "tools"))
    import book_html

    for rel in (CHAPTERS[0], "book/bibliography.html", "search.html"):
        page = HTML / rel
        text = page.read_text(encoding="utf-8")
        assert book_html.fix_page(text, page, search_page=rel == "search.html", images=HTML / "_images") == text
    css = (HTML / "_static" / "styles" / "pydata-sphinx-theme.css").read_text(encoding="utf-8")
    assert css.startswith('@charset "UTF-8";') and book_html._SLIM_MARK in css[:500]


def test_css_purge_keeps_every_rule_that_can_match():
    sys.path.insert(0, str(ROOT / "tools"))
    from book_html import purge_css

    css = ('@charset "UTF-8";.a{color:red}.gone{color:red}.a .gone,.b{x:1}'
           'p:not(.gone){y:2}@media (min-width:1px){.gone{z:3}.a:hover{z:4}}'
           '@font-face{font-family:X}.bs-tooltip-top{w:5}[data-x=".gone"]{v:6}')
    out = purge_css(css, {"a", "b"})
    assert out == ('@charset "UTF-8";.a{color:red}.a .gone,.b{x:1}p:not(.gone){y:2}'
                   '@media (min-width:1px){.a:hover{z:4}}@font-face{font-family:X}'
                   '.bs-tooltip-top{w:5}[data-x=".gone"]{v:6}')
