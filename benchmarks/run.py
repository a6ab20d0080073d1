"""Run the benchmarks and print their tables (``make benchmark``).

``python benchmarks/run.py --readme`` also writes the tables into README.md
between the ``<!-- benchmark -->`` markers, with the machine they came from.
``--browser`` adds the lab's latency measured in JupyterLab in headless Chromium
(``bench_lab_browser.py``, a few minutes; with ``--readme`` it fills the
``<!-- lab-latency -->`` section).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import bench_analyze  # noqa: E402
import bench_lab  # noqa: E402
import bench_simulator  # noqa: E402


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def simulator_table(rows) -> str:
    g = bench_simulator.GOALS
    lines = ["| case | median | speed vs python-control | harmonic error (k = 1…9) |",
             "|---|---|---|---|"]
    for r in rows:
        err = "—" if r["harmonic_error"] is None else f"{100 * r['harmonic_error']:.3g} %"
        lines.append(f"| {r['case']} | {1e3 * r['median_s']:.2f} ms | {r['ratio']:.0f}× | {err} |")
    single, batch = rows[1]["median_s"], rows[2]["median_s"]
    lines.append("")
    lines.append(f"Goals: one run ≤ {1e3 * g['single_s']:.0f} ms ({'met' if single <= g['single_s'] else 'NOT met'}), "
                 f"64-gain batch ≤ {1e3 * g['batch_s']:.0f} ms ({'met' if batch <= g['batch_s'] else 'NOT met'}), "
                 f"≥ {g['speedup']:.0f}× python-control ({'met' if rows[1]['ratio'] >= g['speedup'] else 'NOT met'}). "
                 "Harmonic error: the largest deviation of the position harmonics from an independent "
                 "solve_ivp solution with events, relative to each harmonic (or 1e-4 of the fundamental).")
    lugre = [r for r in rows if "lugre_over_coulomb" in r]
    if lugre:
        ratio = lugre[0]["lugre_over_coulomb"]
        lines.append("")
        lines.append(f"LuGre friction: {ratio:.2f}× the Coulomb run's time, measured interleaved in the "
                     f"same run (goal ≤ {g['lugre_over_coulomb']:g}×: "
                     f"{'met' if ratio <= g['lugre_over_coulomb'] else 'NOT met'}); its harmonic error "
                     "is against the sample-by-sample LSODA solution of the same sampled loop.")
    return "\n".join(lines)


def lab_table(r) -> str:
    g = bench_lab.GOALS
    ok = lambda v, goal: "met" if v <= goal else "NOT met"  # noqa: E731
    return "\n".join([
        "| lab update | compute | redraw | whole update | goal |",
        "|---|---|---|---|---|",
        f"| FF slider | {1e3 * r['ff_compute_s']:.1f} ms | {1e3 * r['ff_redraw_s']:.0f} ms | "
        f"{1e3 * r['ff_total_s']:.0f} ms | compute ≤ 50 ms ({ok(r['ff_compute_s'], g['ff_compute_s'])}), "
        f"whole ≤ 200 ms ({ok(r['ff_total_s'], g['ff_total_s'])}) |",
        f"| friction slider (new J(FF) curve) | {1e3 * r['model_compute_s']:.0f} ms | — | "
        f"{1e3 * r['model_total_s']:.0f} ms | ≤ 1 s ({ok(r['model_total_s'], g['model_total_s'])}) |",
        "",
        f"Redraw by updating artists: {1e3 * r['ff_redraw_s']:.0f} ms against "
        f"{1e3 * r['naive_redraw_s']:.0f} ms for rebuilding the figures "
        f"({r['redraw_ratio']:.1f}× faster), medians.",
    ])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--readme", action="store_true", help="write the tables into README.md")
    p.add_argument("--browser", action="store_true",
                   help="also measure the lab in JupyterLab in headless Chromium (bench_lab_browser.py)")
    a = p.parse_args(argv)
    if a.browser:
        import bench_lab_browser

        bench_lab_browser.main(["--readme"] if a.readme else [])
    sim = simulator_table(bench_simulator.run())
    lab = lab_table(bench_lab.run())
    text = f"Measured on {machine()} (shared, medians).\n\n{sim}\n\n{lab}\n"
    print(text)
    analyze = bench_analyze.run()
    print(analyze)
    if a.readme:
        sys.path.insert(0, str(HERE.parent / "tools"))
        from readme_block import write_block

        write_block("benchmark", text)
        write_block("analyze", analyze)
    return 0


if __name__ == "__main__":
    sys.exit(main())
