"""JupyterLab on localhost for the end-to-end test and the browser latency benchmark.

:func:`running_jupyterlab` starts a private JupyterLab (own config and runtime
folders, a random token) over a folder holding a copy of a chapter;
:func:`open_and_run` opens the notebook in a Playwright page and runs every cell.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

from browser_support import free_port, require

ROOT = Path(__file__).resolve().parent.parent


@contextlib.contextmanager
def running_jupyterlab(folder: Path, timeout_s: float = 90.0, *, expose_app: bool = False):
    """Start JupyterLab with ``folder`` as its root; yield ``(base_url, token)``; stop it afterwards.

    ``expose_app`` sets ``window.jupyterapp`` in the page (JupyterLab's own switch for its
    end-to-end tests, Galata), so that a test can run JupyterLab's commands: open a notebook in
    the running application instead of loading the application again for each one.
    """
    jupyter = Path(sys.executable).with_name("jupyter")
    require(jupyter.exists(), "JupyterLab is not installed in this environment (pip install jupyterlab)")
    folder = Path(folder)
    token, port = secrets.token_hex(16), free_port()
    env = dict(os.environ, JUPYTER_CONFIG_DIR=str(folder / ".config"),
               JUPYTER_RUNTIME_DIR=str(folder / ".runtime"))
    log = open(folder / ".jupyterlab.log", "w")
    proc = subprocess.Popen(
        [str(jupyter), "lab", "--no-browser", "--ip=127.0.0.1", f"--port={port}", "--allow-root",
         f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={folder}",
         "--LabApp.news_url=", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
         *(["--LabApp.expose_app_in_browser=True"] if expose_app else [])],
        stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + timeout_s
        while True:
            try:
                with urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                pass
            if proc.poll() is not None or time.monotonic() > deadline:
                log.flush()
                raise RuntimeError("JupyterLab did not start: "
                                   + (folder / ".jupyterlab.log").read_text(errors="replace")[-2000:])
            time.sleep(0.5)
        yield base, token
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        log.close()


def run_all_cells(page, attempts: int = 4):
    """Run > Run All Cells, until a cell shows it has started (the command is disabled while
    the notebook is not yet the active widget, so a click can fall on nothing)."""
    started = ("() => Array.from(document.querySelectorAll('.jp-InputPrompt'))"
               ".some(p => /\\[(\\*|\\d+)\\]/.test(p.textContent))")
    for _ in range(attempts):
        page.locator(".jp-Cell").first.click()
        page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
        page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
        try:
            page.wait_for_function(started, timeout=20_000)
            return
        except Exception:
            page.keyboard.press("Escape")
    raise AssertionError("JupyterLab never started running the cells")


def open_notebook(page, base: str, token: str, name: str):
    """Open ``name`` in JupyterLab and wait until its kernel is idle."""
    page.goto(f"{base}/lab/tree/{name}?token={token}")
    page.wait_for_selector(".jp-NotebookPanel", timeout=90_000)
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']", timeout=90_000)


def wait_for_lab_image(page, timeout_ms: int = 180_000):
    """Wait until the live lab's image has loaded; return its locator."""
    image = page.locator(".jp-OutputArea-output .widget-image").first
    image.wait_for(timeout=timeout_ms)
    page.wait_for_function("() => { const i = document.querySelector('.jp-OutputArea-output .widget-image');"
                           " return i && i.complete && i.naturalWidth > 0; }", timeout=timeout_ms)
    return image


def wait_until_idle(page, timeout_ms: int = 600_000):
    """Wait until no cell is queued or running and the kernel is idle."""
    page.wait_for_function(
        "() => !Array.from(document.querySelectorAll('.jp-InputPrompt')).some(p => p.textContent.includes('*'))"
        " && document.querySelector(\".jp-Notebook-ExecutionIndicator[data-status='idle']\")",
        timeout=timeout_ms)
