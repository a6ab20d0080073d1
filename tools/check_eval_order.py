"""Check that every number a chapter's text quotes is computed above it, by a cell the build runs.

MyST-NB (inline mode) evaluates ``{eval}`num.name``` where the role stands, and it runs a
code cell only when the rendering reaches a cell it shows: a ``remove-cell`` cell is run late,
so a hidden cell that sets ``num.*`` is tagged ``remove-input`` (its input hidden, nothing
printed). jupyterlab-myst evaluates the same role from the student's kernel. Both need the
assignment ``num.name = ...`` in a code cell above the Markdown cell that quotes it.

    python tools/check_eval_order.py [NOTEBOOK ...]     (default: every chapter)

Exit status 1, with one line per problem, when a number is quoted above its assignment,
never assigned, or assigned in a ``remove-cell`` cell.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ASSIGN = re.compile(r"^\s*num\.([A-Za-z_]\w*)\s*=", re.M)
QUOTE = re.compile(r"\{eval\}`num\.([A-Za-z_]\w*)`")


def problems(path: Path) -> list[str]:
    """One sentence per number quoted before (or without) its assignment."""
    cells = json.loads(Path(path).read_text(encoding="utf-8"))["cells"]
    assigned, out = {}, []
    for i, cell in enumerate(cells):
        text = "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]
        if cell["cell_type"] == "code":
            late = "remove-cell" in cell.get("metadata", {}).get("tags", [])
            for name in ASSIGN.findall(text):
                assigned.setdefault(name, i)
                if late:
                    out.append(f"{path.name}: cell {i} sets num.{name} but is tagged remove-cell "
                               "(the build runs it late): tag it remove-input")
        elif cell["cell_type"] == "markdown":
            for name in QUOTE.findall(text):
                if name not in assigned:
                    out.append(f"{path.name}: cell {i} quotes num.{name}, which no cell above sets")
    return out


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    paths = [Path(a) for a in args] or sorted((ROOT / "book").glob("[01][0-9]_*.ipynb"))
    found = [p for path in paths for p in problems(path)]
    for line in found:
        print(line)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
