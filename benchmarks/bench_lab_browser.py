"""Lab latency where the student is: JupyterLab in headless Chromium, key press → new image painted.

Opens chapter 11 in a private JupyterLab, runs it, then presses arrow keys on
each control's slider handle (the derivative-filter dropdown gets its next
option through a ``change`` event, since a closed ``<select>`` ignores arrow
keys in headless Chromium) and times, in the page, from the ``keydown`` event to the frame after the lab's
image has a new ``src``, decoded and painted (``requestAnimationFrame`` and a
posted message).  A model control first shows the new runs and then the J(FF)
curve; both times are recorded ("first image" and "curve").  A press that
lands on a setting met before in the run is a *revisit* (cached); medians are
reported separately for new values.

Run on demand (needs Debian's ``chromium``; about 3–5 minutes)::

    flock /tmp/browser.lock .venv/bin/python benchmarks/bench_lab_browser.py [--readme] [--repeats N]

``--readme`` writes the table into README.md between ``<!-- lab-latency -->`` markers.
"""

from __future__ import annotations

import argparse
import datetime
import json
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "tests"))

GOALS_MS = {"ff": 150.0, "other": 400.0}

_PROBE = """() => {
  if (window.__lat) return;
  const lat = window.__lat = {press: 0, t0: 0, samples: []};
  document.addEventListener('keydown', () => { lat.press += 1; lat.t0 = performance.now(); }, true);
  const img = document.querySelector('.jp-OutputArea-output .widget-image');
  new MutationObserver(() => {
    const press = lat.press, t0 = lat.t0;
    img.decode().then(() => requestAnimationFrame(() => {
      const ch = new MessageChannel();
      ch.port1.onmessage = () => lat.samples.push({press, ms: performance.now() - t0});
      ch.port2.postMessage(0);
    })).catch(() => {});
  }).observe(img, {attributes: true, attributeFilter: ['src']});
}"""

CONTROLS = [  # (key, description label, kind)
    ("ff", "FF gain (A)", "slider"),
    ("friction", "friction F_c (A)", "slider"),
    ("noise", "noise ± (mm)", "slider"),
    ("f0", "f0 (Hz)", "slider"),
    ("amplitude", "amplitude (cm)", "slider"),
    ("eta", "η, Eq. 8", "slider"),
    ("periods", "periods N + 1", "slider"),
    ("filter", "derivative filter", "dropdown"),
]


def _plan(now: int, lo: int, hi: int, repeats: int):
    """Arrow presses that stay in range: up to ``repeats`` right, back left past the start, and back."""
    keys, pos = [], now
    for direction, n in ((+1, repeats), (-1, 2 * repeats), (+1, repeats)):
        for _ in range(n):
            if lo <= pos + direction <= hi:
                pos += direction
                keys.append(direction)
    return keys


def _slider(page, label):
    return page.locator(".widget-slider", has=page.locator(".widget-label", has_text=label)).first


def _value(page, label) -> str:
    """The value a control shows: its text box (number controls) or its readout (selection sliders)."""
    slider = _slider(page, label)
    readout = slider.locator(".widget-readout")
    if readout.count() and readout.first.is_visible():
        return readout.first.inner_text().strip()
    return slider.locator("xpath=..").locator(".stl-value-box input").first.input_value()


def _wait_settled(page, press, timeout_s=60.0):
    """Samples of one press: the first image, then (for a new setting) until the J(FF) curve is drawn.

    The lab says "computing J(FF)…" while the curve is pending; the press is settled when that
    note is gone and no further image arrives for a short while.
    """
    page.wait_for_function(f"() => window.__lat.samples.some(s => s.press === {press})", timeout=timeout_s * 1e3)
    page.wait_for_function("() => !Array.from(document.querySelectorAll('.stl-live .widget-html'))"
                           ".some(e => e.textContent.includes('computing J(FF)'))", timeout=timeout_s * 1e3)
    time.sleep(0.3)
    return [s["ms"] for s in page.evaluate(f"() => window.__lat.samples.filter(s => s.press === {press})")]


def measure(page, repeats: int = 5, ff_presses: int = 20) -> dict:
    page.evaluate(_PROBE)
    results = {}
    for key, label, kind in CONTROLS:
        rows = []
        if kind == "slider":
            handle = _slider(page, label).locator(".noUi-handle")
            now = int(round(float(handle.get_attribute("aria-valuenow") or 0)))
            vmin = float(handle.get_attribute("aria-valuemin"))
            vmax = float(handle.get_attribute("aria-valuemax"))
            value = float(handle.get_attribute("aria-valuenow"))
            if key == "ff":
                plan = [+1] * ff_presses
            else:
                # positions in steps: SelectionSliders report indices; numeric sliders values
                step = {"friction": 0.1, "noise": 0.005, "amplitude": 0.5, "periods": 1.0}.get(key, 1.0)
                now = int(round((value - vmin) / step))
                plan = _plan(now, 0, int(round((vmax - vmin) / step)), repeats)
            seen = {_value(page, label)}
            for direction in plan:
                handle.focus()
                press = page.evaluate("() => window.__lat.press") + 1
                handle.press("ArrowRight" if direction > 0 else "ArrowLeft")
                samples = _wait_settled(page, press)
                v = _value(page, label)
                # FF moves one way only: every press is a new value (noUiSlider rounds aria-valuenow)
                new = key == "ff" or v not in seen
                rows.append({"value": v, "new": new, "first_ms": samples[0], "last_ms": samples[-1],
                             "images": len(samples)})
                print(f"  {key} -> {v}: {samples[0]:.0f} ms first, {samples[-1]:.0f} ms last", file=sys.stderr)
                seen.add(v)
        else:
            select = page.locator(".widget-dropdown", has=page.locator(".widget-label", has_text=label)) \
                .first.locator("select")
            n = select.evaluate("(s) => s.options.length")
            seen = {select.evaluate("(s) => s.selectedIndex")}
            for direction in [+1] * (n - 1) + [-1] * (n - 1):
                # a closed <select> ignores arrow keys in headless Chromium: choose the option the way
                # the keyboard would (next / previous) and time from that change event
                press = select.evaluate("(s, d) => { const lat = window.__lat; lat.press += 1;"
                                        " lat.t0 = performance.now(); s.selectedIndex += d;"
                                        " s.dispatchEvent(new Event('change', {bubbles: true})); return lat.press; }",
                                        direction)
                samples = _wait_settled(page, press)
                v = select.evaluate("(s) => s.selectedIndex")
                rows.append({"value": v, "new": v not in seen, "first_ms": samples[0], "last_ms": samples[-1],
                             "images": len(samples)})
                print(f"  {key} -> {v}: {samples[0]:.0f} ms first, {samples[-1]:.0f} ms last", file=sys.stderr)
                seen.add(v)
        results[key] = rows
    return results


def summarise(results: dict) -> dict:
    out = {}
    for key, rows in results.items():
        new = [r for r in rows if r["new"]] or rows
        old = [r for r in rows if not r["new"]]
        med = statistics.median
        out[key] = {
            "n_new": len(new), "n_revisit": len(old),
            "first_median_ms": med(r["first_ms"] for r in new),
            "first_range_ms": (min(r["first_ms"] for r in new), max(r["first_ms"] for r in new)),
            "last_median_ms": med(r["last_ms"] for r in new),
            "revisit_median_ms": med(r["first_ms"] for r in old) if old else None,
        }
    return out


def run(repeats: int = 5, ff_presses: int = 20, setup: str = "") -> dict:
    from browser_support import launched_browser
    from jupyterlab_support import (open_notebook, run_all_cells, running_jupyterlab,
                                    wait_for_lab_image, wait_until_idle)

    with tempfile.TemporaryDirectory(prefix="stl-bench-") as tmp:
        shutil.copy(ROOT / "book" / "11_interactive_lab.ipynb", Path(tmp) / "lab.ipynb")
        if setup:  # an experiment: code run right after the lab is created (e.g. "lab.debounce_s = 0")
            import nbformat

            nb = nbformat.read(Path(tmp) / "lab.ipynb", 4)
            for cell in nb.cells:
                if cell.cell_type == "code" and "show_lab()" in cell.source:
                    cell.source = cell.source.replace("lab = show_lab()", "lab = show_lab()\n" + setup)
            nbformat.write(nb, Path(tmp) / "lab.ipynb")
        with running_jupyterlab(Path(tmp)) as (base, token), launched_browser() as browser:
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            open_notebook(page, base, token, "lab.ipynb")
            run_all_cells(page)
            wait_for_lab_image(page)
            wait_until_idle(page)
            _slider(page, "FF gain (A)").scroll_into_view_if_needed()
            raw = measure(page, repeats=repeats, ff_presses=ff_presses)
    return {"raw": raw, "summary": summarise(raw)}


def table(summary: dict, machine: str, date: str) -> str:
    names = {"ff": "FF gain slider", "friction": "friction F_c", "noise": "noise ±", "f0": "f0",
             "amplitude": "amplitude", "eta": "η", "periods": "periods", "filter": "derivative filter (dropdown)"}
    lines = [f"Measured {date} on {machine}: JupyterLab in headless Chromium, chapter 11, "
             "key press → new image painted, medians over the presses that reached a new value.",
             "",
             "| control | presses (new / revisit) | first image, median (range) | with the J(FF) curve | revisit | goal |",
             "|---|---|---|---|---|---|"]
    for key, r in summary.items():
        goal = GOALS_MS["ff" if key == "ff" else "other"]
        ok = "met" if r["first_median_ms"] <= goal else "NOT met"
        rev = "—" if r["revisit_median_ms"] is None else f"{r['revisit_median_ms']:.0f} ms"
        curve = "—" if key == "ff" else f"{r['last_median_ms']:.0f} ms"
        lines.append(f"| {names[key]} | {r['n_new']} / {r['n_revisit']} | {r['first_median_ms']:.0f} ms "
                     f"({r['first_range_ms'][0]:.0f}–{r['first_range_ms'][1]:.0f}) | {curve} | {rev} | "
                     f"≤ {goal:.0f} ms ({ok}) |")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--readme", action="store_true", help="write the table into README.md")
    p.add_argument("--repeats", type=int, default=5, help="presses each way per model control")
    p.add_argument("--ff-presses", type=int, default=20, help="presses of the FF slider")
    p.add_argument("--json", help="also write the raw samples to this file")
    p.add_argument("--setup", default="", help="experiment: code run after the lab is created")
    p.add_argument("--only", default="", help="comma-separated controls to measure (default: all)")
    a = p.parse_args(argv)
    from run import machine

    if a.only:
        keep = set(a.only.split(","))
        CONTROLS[:] = [c for c in CONTROLS if c[0] in keep]
    result = run(a.repeats, a.ff_presses, a.setup)
    text = table(result["summary"], machine(), datetime.date.today().isoformat())
    print(text)
    if a.json:
        Path(a.json).write_text(json.dumps(result, indent=1))
    if a.readme:
        sys.path.insert(0, str(ROOT / "tools"))
        from readme_block import write_block

        write_block("lab-latency", text)
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(HERE))
    sys.exit(main())
