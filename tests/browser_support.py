"""Shared pieces of the real-browser tests: Debian's chromium driven by Playwright.

On a student's machine without chromium the browser tests skip with a message
saying how to get it; under ``CI=true`` a missing browser is a failure, since
``.ci/run`` installs it.
"""

import contextlib
import functools
import http.server
import os
import shutil
import socket
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
HTML = ROOT / "_build" / "html"
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def require(condition: bool, message: str):
    """Skip with ``message`` (fail under CI=true) unless ``condition`` holds."""
    if condition:
        return
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"{message} (CI=true: a skip here would hide a missing install step)")
    pytest.skip(message)


def chromium_path():
    return shutil.which("chromium") or shutil.which("chromium-browser")


@contextlib.contextmanager
def launched_browser():
    path = chromium_path()
    require(path is not None, "Debian's chromium is not installed (apt-get install chromium); "
                              "the browser tests need it")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=path, headless=True, args=CHROMIUM_ARGS)
        try:
            yield browser
        finally:
            browser.close()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def served(folder: Path):
    """Serve ``folder`` on 127.0.0.1 (a thread of this process) and yield the base URL."""
    handler = functools.partial(_QuietHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", free_port()), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


AXE_JS = ROOT / "node_modules" / "axe-core" / "axe.min.js"
WCAG21_AA_TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
PHONE = {"viewport": {"width": 390, "height": 844}, "is_mobile": True, "has_touch": True,
         "device_scale_factor": 1}


def built_pages() -> list[str]:
    """Every page of the built book (relative paths), without the theme's and Sphinx's assets."""
    if not HTML.exists():
        return []
    return sorted(p.relative_to(HTML).as_posix() for p in HTML.rglob("*.html")
                  if not p.relative_to(HTML).parts[0].startswith("_"))


def axe_source() -> str:
    """axe-core's script (npm, pinned by package-lock.json; `make test` runs `npm ci`)."""
    require(AXE_JS.exists(), "axe-core is not installed (run `npm ci` at the repository root, "
                             "which `make test` does when npm is there)")
    return AXE_JS.read_text(encoding="utf-8")


def offline_context(browser, *, mode: str = "light", **options):
    """A browser context that serves only 127.0.0.1 and starts the book in ``mode`` (light/dark)."""
    from urllib.parse import urlparse

    ctx = browser.new_context(color_scheme=mode, **options)
    # the theme keeps the reader's choice in localStorage and applies it before the first paint
    ctx.add_init_script(f"localStorage.setItem('mode', '{mode}'); localStorage.setItem('theme', '{mode}');")

    def route(r):
        url = r.request.url
        if url.startswith(("data:", "blob:")) or urlparse(url).hostname == "127.0.0.1":
            r.continue_()
        else:
            r.abort()

    ctx.route("**/*", route)
    return ctx


def wait_until_typeset(page, timeout_ms: int = 120_000):
    """Return once every equation of ``page`` is typeset and MathJax's start-up has settled
    (the book's own script marks over-wide equations then); at once on a page without math."""
    page.wait_for_function("""() => Array.from(document.querySelectorAll('.math'))
        .every(e => e.querySelector('mjx-container'))""", timeout=timeout_ms)
    page.evaluate("""async () => {
        const mj = window.MathJax;
        if (mj && mj.startup && mj.startup.promise) await mj.startup.promise;
        await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
    }""")


def goto_settled(page, base: str, page_path: str):
    """Open ``page_path`` of the book; for the root ``index.html`` (a redirect) wait until the
    page it sends the reader to has loaded."""
    response = page.goto(f"{base}/{page_path}", wait_until="load")
    if page_path == "index.html":
        page.wait_for_url("**/book/index.html")
        page.wait_for_load_state("load")
    return response
