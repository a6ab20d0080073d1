"""Replace one marked block of README.md: the measured tables the benchmark and report scripts write.

A block is the text between ``<!-- name -->`` and ``<!-- /name -->`` on lines of their own;
the markers stay, the text between them is replaced.  Used by ``benchmarks/run.py``,
``benchmarks/bench_lab_browser.py``, ``benchmarks/bench_analyze.py`` and
``tools/mutation_report.py``.
"""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def write_block(name: str, text: str, readme: Path = README) -> None:
    """Put ``text`` between the ``name`` markers of ``readme``.

    Raises
    ------
    SystemExit
        If the file does not hold exactly one such block (nothing is written).
    """
    body = readme.read_text()
    pattern = rf"(<!-- {re.escape(name)} -->\n).*?(\n?<!-- /{re.escape(name)} -->)"
    new, n = re.subn(pattern, lambda m: m.group(1) + text.rstrip("\n") + "\n" + m.group(2).lstrip("\n"),
                     body, flags=re.S)
    if n != 1:
        raise SystemExit(f"{readme.name} needs one <!-- {name} --> … <!-- /{name} --> block, "
                         f"found {n}")
    readme.write_text(new)
