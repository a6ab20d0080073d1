"""Time ``shaketable-lab analyze`` of a 60 s, 10 kHz record (about 23 MB of CSV).

Run: ``python benchmarks/bench_analyze.py [--readme]`` (writes temporary files, prints a table;
``--readme`` also writes it into README.md); ``benchmarks/run.py`` runs it too.

Three timings, interleaved so a busy machine slows them alike, medians over the repeats:

* ``analyze`` in-process: reading, timing repair, f0 estimate, HOSIDFs, warnings, JSON
  (what "beyond start-up" means);
* the baseline: ``pandas.read_csv`` of the same file with the C engine and nothing else,
  the cost of just getting the numbers into memory the ordinary way;
* the whole command in a fresh interpreter (``python -m shaketable_lab analyze``), start-up
  included, against ``python -c "import shaketable_lab.cli"`` (the start-up alone).

and the peak resident memory of the whole command on a record ten times longer (600 s, about
240 MB of CSV) as a multiple of the file's size (goal: about 3x, issue 12).
"""

from __future__ import annotations

import datetime
import io
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

GOAL_S = 0.5  # "well under a second" beyond start-up
GOAL_MEMORY = 3.0  # peak resident memory / file size


def write_record(path: Path, seconds: float = 60.0, fs_hz: float = 10_000.0) -> int:
    """Write the benchmark's record: reference, response with a 3rd harmonic and noise, current."""
    t = np.arange(int(seconds * fs_hz)) / fs_hz
    r = 0.1 * np.sin(2 * np.pi * t)
    y = r + 1e-4 * np.sin(6 * np.pi * t) + np.random.default_rng(0).uniform(-1e-5, 1e-5, t.size)
    np.savetxt(path, np.column_stack([t, r, y, 5 * np.sign(r)]), delimiter=",",
               fmt="%.10g", header="t,r,y,i", comments="")
    return t.size


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def bench(repeats: int = 7) -> dict:
    """Median seconds of analyze (in-process and whole command) and of the baseline read."""
    import pandas as pd

    from shaketable_lab.cli import main

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "long.csv"
        rows = write_record(path)
        argv = ["analyze", str(path), "--f0", "1", "--json"]

        def analyze():
            assert main(argv, out=io.StringIO(), err=io.StringIO()) == 0

        def baseline():
            pd.read_csv(path, engine="c")

        def command():
            subprocess.run([sys.executable, "-m", "shaketable_lab", *argv], check=True,
                           stdout=subprocess.DEVNULL)

        def startup():
            subprocess.run([sys.executable, "-c", "import shaketable_lab.cli"], check=True)

        analyze()  # warm: imports, page cache
        times = {"analyze": [], "baseline": [], "command": [], "startup": []}
        for _ in range(repeats):
            for name, fn in (("analyze", analyze), ("baseline", baseline),
                             ("command", command), ("startup", startup)):
                times[name].append(_timed(fn))
        out = {name: statistics.median(v) for name, v in times.items()}
        out["size_mb"] = path.stat().st_size / 1e6
        out["rows"] = rows
    out["ratio"] = out["analyze"] / out["baseline"]
    return out


def memory(seconds: float = 600.0) -> dict:
    """Peak resident memory of ``analyze`` (a fresh process) on a long record, MB and per file MB."""
    import resource

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "longer.csv"
        write_record(path, seconds=seconds)
        size_mb = path.stat().st_size / 1e6
        before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        subprocess.run([sys.executable, "-m", "shaketable_lab", "analyze", str(path), "--f0", "1",
                        "--json"], check=True, stdout=subprocess.DEVNULL)
        peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024 / 1e6
    if peak_mb <= before * 1024 / 1e6:
        raise RuntimeError("an earlier child process had a larger peak; run memory() first")
    return {"size_mb": size_mb, "peak_mb": peak_mb, "ratio": peak_mb / size_mb}


def table(r: dict) -> str:
    """The result as a Markdown table."""
    return "\n".join([
        f"Record: {r['size_mb']:.1f} MB of CSV, {r['rows']} rows (60 s at 10 kHz, 4 columns).",
        "",
        "| what | median |",
        "|---|---|",
        f"| `analyze` in-process (beyond start-up) | {r['analyze']:.3f} s |",
        f"| baseline: `pandas.read_csv` (C engine) of the same file | {r['baseline']:.3f} s |",
        f"| `analyze` / baseline | {r['ratio']:.2f}× |",
        f"| whole command in a fresh interpreter | {r['command']:.3f} s |",
        f"| start-up alone (`import shaketable_lab.cli`) | {r['startup']:.3f} s |",
        "",
        f"Goal: ≤ {GOAL_S:g} s beyond start-up "
        f"({'met' if r['analyze'] <= GOAL_S else 'NOT met'}).",
    ] + ([] if "memory" not in r else [
        "",
        f"Peak memory of the whole command on a {r['memory']['size_mb']:.0f} MB record: "
        f"{r['memory']['peak_mb']:.0f} MB, {r['memory']['ratio']:.2f}× the file (goal ≈ "
        f"{GOAL_MEMORY:g}×: {'met' if r['memory']['ratio'] <= GOAL_MEMORY else 'NOT met'}).",
    ]))


def run() -> str:
    """Memory first (the children's peak is a maximum over all of them), then the timings:
    the table with the date and the machine, as README.md shows it."""
    from run import machine  # one description of the machine for every measured table

    peak = memory()
    result = bench()
    result["memory"] = peak
    return (f"Measured {datetime.date.today().isoformat()} on {machine()} (shared, medians).\n\n"
            + table(result))


def main(argv=None) -> int:
    import argparse

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--readme", action="store_true", help="write the table into README.md")
    a = p.parse_args(argv)
    text = run()
    print(text)
    if a.readme:
        sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
        from readme_block import write_block

        write_block("analyze", text)
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    sys.exit(main())
