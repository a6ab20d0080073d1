"""Summarise the last ``mutmut run`` per module: the score ``make mutation`` reports.

Run after ``mutmut run`` (``make mutation`` does both)::

    python tools/mutation_report.py            # print the table
    python tools/mutation_report.py --readme   # also write it into README.md between the
                                               # <!-- mutation --> markers, with date and machine

A mutant is *killed* when a test failed (or timed out: the mutation made the code loop) and
*survived* when every test passed; a mutant no test executes counts as survived.  Mutants
listed in ``tests/mutation_equivalents.txt`` (one ``name  # reason`` per line) change no
behaviour and leave the denominator, as do mutants a stopped run has not checked yet (shown in
their own column, so a partial run says it is partial).  Score = killed / (checked − equivalent).
"""

from __future__ import annotations

import argparse
import datetime
import re
import subprocess
import sys
from collections import Counter, defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EQUIVALENTS = ROOT / "tests" / "mutation_equivalents.txt"
KILLED = {"killed", "timeout"}
GOAL = 0.90


def results(saved: Path | None = None) -> dict:
    """``{mutant name: status}`` from ``mutmut results --all true``, or from its saved output."""
    if saved is not None:
        out = Path(saved).read_text()
    else:
        out = subprocess.run([str(Path(sys.executable).with_name("mutmut")), "results", "--all",
                              "true"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    found = {}
    for line in out.splitlines():
        name, sep, status = line.strip().rpartition(": ")
        if sep and name:
            found[name] = status.strip()
    if not found:
        raise SystemExit("no mutmut results: run `mutmut run` (or `make mutation`) first")
    return found


def equivalents() -> dict:
    """``{mutant name: reason}`` of the mutants judged equivalent."""
    if not EQUIVALENTS.exists():
        return {}
    out = {}
    for line in EQUIVALENTS.read_text().splitlines():
        name, _, reason = line.partition("#")
        if name.strip():
            out[name.strip()] = reason.strip()
    return out


def module_of(name: str) -> str:
    """``shaketable_lab.friction.xǁFrictionǁforce__mutmut_3`` → ``shaketable_lab.friction``."""
    return re.split(r"\.x[ǁ_]", name, maxsplit=1)[0]


def in_modules(name: str, modules) -> bool:
    """Whether mutant ``name`` lies in one of ``modules`` (a module or a package of them)."""
    m = module_of(name)
    return any(m == p or m.startswith(p + ".") for p in modules)


def table(found: dict, equivalent: dict) -> tuple[str, float]:
    """The Markdown table per module and the overall score."""
    by_module = defaultdict(Counter)
    for name, status in found.items():
        by_module[module_of(name)]["equivalent" if name in equivalent else status] += 1
    lines = ["| module | mutants | not yet checked | killed | survived | not run by any test | "
             "other (signal, crash) | equivalent | score |",
             "|---|---|---|---|---|---|---|---|---|"]
    total = Counter()
    for module in sorted(by_module):
        c = by_module[module]
        total.update(c)
        lines.append(_row(module.removeprefix("shaketable_lab."), c))
    lines.append(_row("**all**", total))
    return "\n".join(lines), _score(total)


SEEN = KILLED | {"survived", "no tests", "equivalent", "not checked"}


def _score(c: Counter) -> float:
    counted = sum(c.values()) - c["equivalent"] - c["not checked"]
    return sum(c[s] for s in KILLED) / counted if counted else float("nan")


def _row(label: str, c: Counter) -> str:
    other = sum(v for k, v in c.items() if k not in SEEN)
    return (f"| {label} | {sum(c.values())} | {c['not checked']} | {sum(c[s] for s in KILLED)} | "
            f"{c['survived']} | {c['no tests']} | {other} | {c['equivalent']} | "
            f"{100 * _score(c):.1f} % |")


def sample(names, n: int, seed: int) -> list:
    """A seeded uniform sample of ``n`` mutant names (without replacement), sorted."""
    import numpy as np

    names = sorted(names)
    if n >= len(names):
        return names
    pick = np.random.default_rng(seed).choice(len(names), size=n, replace=False)
    return sorted(names[i] for i in pick)


def wilson_interval(killed: int, counted: int, z: float = 1.96) -> tuple[float, float]:
    """The 95 % Wilson score interval of a kill rate measured on a sample."""
    if counted == 0:
        return float("nan"), float("nan")
    p = killed / counted
    centre = (p + z * z / (2 * counted)) / (1 + z * z / counted)
    half = z * ((p * (1 - p) / counted + z * z / (4 * counted * counted)) ** 0.5) / (1 + z * z / counted)
    return centre - half, centre + half


def fresh_estimate(every: dict, first: set, n: int, seed: int, equivalent: dict) -> tuple:
    """``(line, score, low, high)`` of :func:`fresh_line`."""
    chosen = [name for name in sample(every, n, seed) if name not in first]
    c = Counter("equivalent" if name in equivalent else every[name] for name in chosen)
    counted = len(chosen) - c["not checked"] - c["equivalent"]
    killed = sum(c[s] for s in KILLED)
    lo, hi = wilson_interval(killed, counted)
    return (fresh_line(every, first, n, seed, equivalent),
            killed / counted if counted else float("nan"), lo, hi)


def fresh_line(every: dict, first: set, n: int, seed: int, equivalent: dict) -> str:
    """The score of a second sample outside the first one, which no test was written for.

    Its survivors are not triaged, so every one counts against the score (none is taken as
    equivalent unless already listed); mutants it has not checked yet are reported as such.
    """
    chosen = [name for name in sample(every, n, seed) if name not in first]
    c = Counter("equivalent" if name in equivalent else every[name] for name in chosen)
    unchecked = c["not checked"]
    counted = len(chosen) - unchecked - c["equivalent"]
    killed = sum(c[s] for s in KILLED)
    lo, hi = wilson_interval(killed, counted)
    return (f"Estimate for the mutants outside that sample: a second seeded sample (seed {seed}) "
            f"of {n}, of which {len(chosen)} lie outside the first, checked after the triage "
            f"without any triage of its own: {killed} of {counted} killed "
            f"({100 * killed / counted if counted else float('nan'):.1f} %; 95 % interval "
            f"{100 * lo:.1f}–{100 * hi:.1f} %)"
            + (f", {unchecked} not yet checked." if unchecked else "."))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--readme", action="store_true", help="write the table into README.md")
    parser.add_argument("--sample", type=int, default=0, metavar="N",
                        help="report on a seeded uniform sample of N mutants (0: all of them)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the sample (default 1)")
    parser.add_argument("--triaged", action="store_true",
                        help="the sample's survivors have been triaged (killed by tests written "
                             "for them, or judged equivalent): its score is then no estimate "
                             "for the other mutants, and no interval is given")
    parser.add_argument("--fresh", type=int, default=0, metavar="N",
                        help="also report a second seeded sample of N mutants, left out of the "
                             "triage: the estimate for the mutants outside the first sample")
    parser.add_argument("--fresh-seed", type=int, default=2, help="its seed (default 2)")
    parser.add_argument("--results", type=Path, metavar="FILE",
                        help="read the first sample's statuses from saved `mutmut results --all "
                             "true` output (the fresh sample always reads the live results)")
    parser.add_argument("--modules", metavar="A,B", default="",
                        help="only the mutants of these modules (prefixes of the module names "
                             "after shaketable_lab., e.g. earthquakes,measurements,model.tables)")
    parser.add_argument("--names", action="store_true",
                        help="print the sample's mutant names (for `mutmut run`) and stop")
    a = parser.parse_args(argv)
    found, equivalent = results(a.results), equivalents()
    if a.modules:
        prefixes = ["shaketable_lab." + m.strip() for m in a.modules.split(",") if m.strip()]
        found = {name: st for name, st in found.items() if in_modules(name, prefixes)}
    if a.names:  # the sample's names, or every name without --sample
        print("\n".join(sample(found, a.sample, a.seed) if a.sample else sorted(found)))
        return 0
    every = found
    if a.sample:
        chosen = sample(found, a.sample, a.seed)
        total = len(found)
        found = {name: found[name] for name in chosen}
    text, score = table(found, equivalent)
    if a.sample:
        c = Counter("equivalent" if name in equivalent else st for name, st in found.items())
        killed = sum(c[s] for s in KILLED)
        lo, hi = wilson_interval(killed, sum(c.values()) - c["equivalent"] - c["not checked"])
        if a.triaged:
            text = (f"A seeded uniform sample (seed {a.seed}) of {len(found)} of the {total} "
                    "mutants, whose survivors were then each killed by a test written for it or "
                    "judged equivalent: its score says what the triage left, not what the other "
                    "mutants would give.\n\n" + text)
        else:
            text = (f"A seeded uniform sample (seed {a.seed}) of {len(found)} of the {total} "
                    f"mutants; 95 % interval of the score over all of them: "
                    f"{100 * lo:.1f}–{100 * hi:.1f} %.\n\n" + text)
    if a.fresh:
        live = results() if a.results else every
        line, est, lo, hi = fresh_estimate(live, set(found), a.fresh, a.fresh_seed, equivalent)
        text += "\n\n" + line
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from run import machine  # one description of the machine for every measured table

    if a.fresh:  # the goal is judged on the estimate for all mutants, not on the triaged sample
        verdict = ("met, with the whole 95 % interval above it" if lo >= GOAL else
                   "met by the estimate; its 95 % interval reaches below" if est >= GOAL else
                   "NOT met by the estimate")
    else:
        verdict = "met" if score >= GOAL else "NOT met"
    block = (f"{text}\n\nMeasured {datetime.date.today().isoformat()} on {machine()}; goal "
             f"≥ {100 * GOAL:.0f} % of the non-equivalent mutants killed ({verdict}).")
    print(block)
    if a.readme:
        from readme_block import write_block

        write_block("mutation", block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
