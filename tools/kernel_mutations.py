"""Mutation testing of the numba kernel and the friction laws it compiles, which mutmut cannot reach.

mutmut replaces each function by a Python trampoline that numba cannot compile, so
``shaketable_lab/simulation/_kernel.py`` and the three law functions of ``shaketable_lab/friction/laws.py``
(between ``# pragma: no mutate start/end``) are left out of ``make mutation``'s mutmut run.
This script mutates them the same way by hand: each entry of :data:`MUTATIONS` is one small,
plausible change (a sign, a factor, a dropped term, an off-by-one) to one line.  For each, it
copies the package and the tests into a temporary folder, applies the change, runs the tests
that exercise the kernel against the copy (numba compiles the mutated kernel afresh), and
records whether some test failed (*killed*) or all passed (*survived*).

Run (``make mutation`` does, after mutmut)::

    python tools/kernel_mutations.py              # every mutation, prints the table
    python tools/kernel_mutations.py --readme     # also writes it into README.md
    python tools/kernel_mutations.py --only 3 7   # some of them (numbers as printed)

Each mutation compiles the kernel once (about half a minute) and runs the selected tests, stopping
at the first failure; a survivor runs them all.  An entry judged *equivalent* says why in its
``equivalent`` field and leaves the score's denominator.
"""

from __future__ import annotations

import argparse
import datetime
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TESTS = ["tests/test_friction_reference.py", "tests/test_simulate.py", "tests/test_lugre.py",
         "tests/test_tuning_search.py", "tests/test_cli_options.py", "tests/test_tables.py",
         "tests/test_theory.py"]
TIMEOUT_S = 1200.0
GOAL = 0.90


@dataclass(frozen=True)
class Mutation:
    """One hand mutation: ``original`` (which must occur exactly once in ``path``) → ``mutated``."""

    path: str
    original: str
    mutated: str
    what: str
    equivalent: str = ""
    note: str = ""  # what a survivor changes, measured, when it is not equivalent


K, F = "shaketable_lab/simulation/_kernel.py", "shaketable_lab/friction/laws.py"
MUTATIONS = [
    # the controller
    Mutation(K, "y = quantum * math.floor(y / quantum + 0.5)", "y = quantum * math.floor(y / quantum)",
             "the encoder truncates instead of rounding"),
    Mutation(K, "raw = 0.0 if k == 0 else (e - e_prev) * fs", "raw = 0.0 if k == 0 else (e - e_prev) / fs",
             "the derivative divides by fs instead of multiplying"),
    Mutation(K, "raw = 0.0 if k == 0 else (e - e_prev) * fs", "raw = e * fs if k == 0 else (e - e_prev) * fs",
             "the first sample's derivative uses e_{-1} = 0"),
    Mutation(K, "d = alpha * d + (1.0 - alpha) * raw", "d = (1.0 - alpha) * d + alpha * raw",
             "the derivative filter's weights swapped"),
    Mutation(K, "                sr = -1.0", "                sr = 1.0",
             "the feedforward's sign never negative"),
    Mutation(K, "direction = 0.0 if k == 0 else y - y_prev", "direction = 0.0 if k == 0 else y_prev - y",
             "the measured-velocity sign reversed"),
    Mutation(K, "acc_gain * K_f * rddot[k]", "acc_gain * rddot[k]",
             "acceleration feedforward without K_f"),
    Mutation(K, "cur = pending[(k + 1) % (delay + 1)]", "cur = pending[k % (delay + 1)]",
             "the delay line applies the current at once"),
    Mutation(K, "                cur = -current_limit", "                cur = current_limit",
             "the negative current limit clips to the positive one"),
    Mutation(K, "            if cur > current_limit:\n                cur = current_limit\n                clipped += 1",
             "            if cur > current_limit:\n                cur = current_limit",
             "clipping at the positive limit is not counted"),
    Mutation(K, "f_out[j, k] = _static_friction(cur, fs_)", "f_out[j, k] = _static_friction(cur, fc)",
             "the stored friction of a stuck stage capped at F_c"),
    # exact Coulomb/viscous integration
    Mutation(K, "if abs(cur) <= F_s:", "if abs(cur) < F_s:",
             "breakaway when |i| equals F_s"),
    Mutation(K, "a = (cur - s * F_c) * inv_K_f", "a = (cur + s * F_c) * inv_K_f",
             "Coulomb friction pushes instead of opposing"),
    Mutation(K, "            if s * a < 0.0:", "            if s * a > 0.0:",
             "the stop test of a decelerating stage reversed"),
    Mutation(K, "x += v * tz + 0.5 * a * tz * tz", "x += v * tz",
             "the position at the stop without the acceleration term"),
    Mutation(K, "x += v * rem + 0.5 * a * rem * rem", "x += v * rem + a * rem * rem",
             "the constant-acceleration position update doubled"),
    Mutation(K, "v_inf = (cur - s * F_c) / b", "v_inf = (cur - s * F_c) / (-b)",
             "viscous friction with the wrong sign"),
    Mutation(K, "tz = tau * math.log(1.0 - v / v_inf)", "tz = tau * math.log(1.0 + v / v_inf)",
             "the viscous stop instant"),
    Mutation(K, "decay = math.exp(-rem / tau)", "decay = math.exp(-rem / (2.0 * tau))",
             "the viscous decay twice as slow"),
    # Stribeck by RK4
    Mutation(K, "v_new = v + dt * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0", "v_new = v + dt * k1",
             "RK4's velocity update replaced by Euler's"),
    Mutation(K, "x += dt * (v + dt * (k1 + k2 + k3) / 6.0)", "x += dt * v",
             "RK4's position update replaced by Euler's"),
    Mutation(K, "x += 0.5 * v * tz", "x += v * tz",
             "the position at an interpolated stop"),
    Mutation(K, "hs = h / n_sub\n    for _ in range(64):", "hs = h\n    for _ in range(64):",
             "Stribeck without sub-steps"),
    # LuGre
    Mutation(K, "zdot_p = (v - lam0 * z) / (1.0 + lam0 * hs)", "zdot_p = v - lam0 * z",
             "the LuGre predictor explicit instead of implicit",
             note="measured 2026-12-20 on six LuGre runs (FF 0 and 2 A; 1 Hz/0.1 m, 0.5 Hz/10 mm, "
                  "5 Hz/1 mm): positions move by at most 3.3e-8 m and harmonics by at most 0.11 %, "
                  "inside the 1 % tolerance of the test against LSODA; the predictor only sets the "
                  "velocity at which λ is frozen for the exact corrector"),
    Mutation(K, "f = s0 * z_mean + s1 * (z_end - z) * inv_hs + s2 * v_m", "f = s0 * z_mean + s2 * v_m",
             "the bristle damping dropped from the corrector"),
    Mutation(K, "x += 0.5 * hs * (v + v_new)", "x += hs * v",
             "the LuGre position update by Euler"),
    Mutation(K, "        return (1.0 - y * (0.5 - y * (1.0 / 6.0", "        return (1.0 - y * (0.5 - y * (1.0 / 3.0",
             "a Taylor coefficient of phi_1"),
    # the laws (friction/laws.py, compiled by the kernel)
    Mutation(F, "/ stribeck_velocity_m_s) ** 2))", "/ stribeck_velocity_m_s) ** 1))",
             "the Stribeck exponent 2 → 1"),
    Mutation(F, "            + viscous_a_s_per_m * velocity_m_s)", "            - viscous_a_s_per_m * velocity_m_s)",
             "the viscous term of the sliding law with the wrong sign"),
    Mutation(F, "np.maximum(drive_a, -static_a)", "np.maximum(drive_a, -0.5 * static_a)",
             "the static friction's negative bound halved"),
    Mutation(F, "sigma0_a_per_m * np.abs(velocity_m_s)", "sigma0_a_per_m * velocity_m_s",
             "LuGre's |v| in the bristle equation without the absolute value"),
    Mutation(F, "* deflection_m / level_a)", "* deflection_m * level_a)",
             "LuGre's bristle relaxation multiplied by g(v) instead of divided"),
]


def _copy_project(into: Path) -> None:
    for name in ("shaketable_lab", "tests"):
        shutil.copytree(ROOT / name, into / name,
                        ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    for name in ("pyproject.toml", "README.md", "requirements.txt"):
        shutil.copy2(ROOT / name, into / name)


def check_applies(m: Mutation) -> None:
    """Refuse a mutation whose original text is not found exactly once (the source has moved)."""
    n = (ROOT / m.path).read_text().count(m.original)
    if n != 1:
        raise SystemExit(f"{m.path}: {m.what!r}: the original text occurs {n} times, not once; "
                         "update tools/kernel_mutations.py")


def run_one(m: Mutation, tests=TESTS) -> tuple[str, float, str]:
    """``(status, seconds, first failing test or '')`` of one mutation."""
    check_applies(m)
    with tempfile.TemporaryDirectory(prefix="kmut-") as tmp:
        folder = Path(tmp)
        _copy_project(folder)
        target = folder / m.path
        target.write_text(target.read_text().replace(m.original, m.mutated))
        env = dict(os.environ, PYTHONPATH=str(folder), NUMBA_CACHE_DIR=str(folder / ".numba"),
                   PYTHONDONTWRITEBYTECODE="1")
        probe = subprocess.run([sys.executable, "-c", "import shaketable_lab; print(shaketable_lab.__file__)"],
                               cwd=folder, env=env, capture_output=True, text=True, check=True)
        if not probe.stdout.strip().startswith(str(folder)):
            raise SystemExit(f"the copy is not the package imported ({probe.stdout.strip()})")
        start = time.perf_counter()
        try:
            proc = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
                                   "-m", "not slow", *tests], cwd=folder, env=env,
                                  capture_output=True, text=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return "timeout", time.perf_counter() - start, ""
        took = time.perf_counter() - start
    if proc.returncode == 0:
        return "survived", took, ""
    failed = next((line.split(" ", 1)[1].split(" - ")[0] for line in proc.stdout.splitlines()
                   if line.startswith(("FAILED ", "ERROR "))), "")
    return ("killed" if proc.returncode == 1 else f"error (exit {proc.returncode})"), took, failed


def table(rows) -> tuple[str, float]:
    """The Markdown table of ``(number, mutation, status, seconds, failed test)`` rows and the score."""
    lines = ["| # | file | mutation | result | caught by (or what a survivor changes) |",
             "|---|---|---|---|---|"]
    killed = counted = 0
    for i, m, status, _, failed in rows:
        if m.equivalent:
            status = f"equivalent: {m.equivalent}"
        else:
            counted += 1
            killed += status in ("killed", "timeout")
        caught = f"`{failed}`" if failed else (m.note if status == "survived" else "")
        lines.append(f"| {i} | `{Path(m.path).name}` | {m.what} | {status} | {caught} |")
    score = killed / counted if counted else float("nan")
    return "\n".join(lines), score


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--only", type=int, nargs="*", help="run only these mutations (1-based)")
    p.add_argument("--readme", action="store_true", help="write the table into README.md")
    a = p.parse_args(argv)
    chosen = [(i, m) for i, m in enumerate(MUTATIONS, 1) if not a.only or i in a.only]
    for _, m in chosen:
        check_applies(m)
    rows = []
    for i, m in chosen:
        status, took, failed = run_one(m)
        print(f"{i:2d} {status:9s} {took:6.1f} s  {m.what}  {failed}", flush=True)
        rows.append((i, m, status, took, failed))
    text, score = table(rows)
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from run import machine

    block = (f"Kernel and law mutations (`tools/kernel_mutations.py`, {len(rows)} of {len(MUTATIONS)}), "
             f"measured {datetime.date.today().isoformat()} on {machine()}: {100 * score:.1f} % killed "
             f"(goal ≥ {100 * GOAL:.0f} %: {'met' if score >= GOAL else 'NOT met'}).\n\n{text}")
    print(block)
    if a.readme:
        sys.path.insert(0, str(ROOT / "tools"))
        from readme_block import write_block

        write_block("kernel-mutation", block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
