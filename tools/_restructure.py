"""One-off: move modules into rooms by domain and rewrite every import (deleted after use)."""
import re
import subprocess
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
PKG = "shaketable_lab"

MOVES = {  # old module -> new module
    "plant": "model.plant",
    "control_design": "model.control_design",
    "tables": "model.tables",
    "friction": "friction.laws",
    "friction_experiments": "friction.experiments",
    "signals": "simulation.signals",
    "simulate": "simulation.run",
    "_kernel": "simulation._kernel",
    "_numba_cache": "simulation._numba_cache",
    "mystery": "simulation.mystery",
    "ground_motion": "earthquakes.ground_motion",
    "spectra": "earthquakes.response_spectra",
    "replay.command": "earthquakes.command",
    "replay.controllers": "earthquakes.controllers",
    "replay": "earthquakes",
    "measurements.harmonics": "hosidf.least_squares",
    "style": "figures.style",
    "diagrams": "figures.diagrams",
}
# how other code names a moved module: the public face it should import from
FACES = {
    "friction.laws": "friction",
    "simulation.run": "simulation",
}
OLD_FILES = {
    "replay": "replay/__init__.py", "replay.command": "replay/command.py",
    "replay.controllers": "replay/controllers.py",
    "measurements.harmonics": "measurements/harmonics.py",
}
NEW_FILES = {"earthquakes": "earthquakes/__init__.py"}


def old_path(mod):
    return OLD_FILES.get(mod, mod.replace(".", "/") + ".py")


def new_path(mod):
    return NEW_FILES.get(mod, mod.replace(".", "/") + ".py")


def module_of(path: Path) -> str:
    rel = path.relative_to(ROOT / PKG).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join([PKG] + parts)


def is_package(path: Path) -> bool:
    return path.name == "__init__.py"


REL = re.compile(r"^(\s*)from (\.+)([\w.]*) import ", re.M)


def absolutize(text: str, path: Path) -> str:
    mod = module_of(path)
    pkg_parts = mod.split(".") if is_package(path) else mod.split(".")[:-1]

    def sub(m):
        dots, rest = len(m.group(2)), m.group(3)
        base = pkg_parts[: len(pkg_parts) - (dots - 1)]
        target = ".".join(base + ([rest] if rest else []))
        return f"{m.group(1)}from {target} import "
    return REL.sub(sub, text)


def all_modules():
    mods = set()
    for p in (ROOT / PKG).rglob("*.py"):
        mods.add(module_of(p))
    return mods


def rename(name: str, face: bool = True) -> str:
    """A dotted name shaketable_lab.a.b.c after the moves (longest moved prefix first).

    A moved module named by itself, or with a public attribute after it, is named by its
    package face (``simulation``, ``friction``); a private attribute by its real module.
    """
    if not name.startswith(PKG + "."):
        return name
    rest = name[len(PKG) + 1:]
    for old in sorted(MOVES, key=len, reverse=True):
        if rest == old or rest.startswith(old + "."):
            new = MOVES[old]
            tail = rest[len(old):]
            first = tail[1:].split(".")[0] if tail else ""
            if face and not first.startswith("_") and (PKG + "." + rest) not in OLD_MODULES | {PKG + "." + old}:
                new = FACES.get(new, new)
            elif face and rest == old:
                new = FACES.get(new, new)
            return f"{PKG}.{new}{tail}"
    return name


OLD_MODULES = None
FROM = re.compile(r"^(?P<ind>[ \t]*)from (?P<mod>shaketable_lab[\w.]*) import (?P<names>\([^)]*\)|[^\n]*)", re.M)
DOTTED = re.compile(r"(?<![\w.])shaketable_lab(?:\.\w+)+")
PATHS = re.compile(r"shaketable_lab/([\w/]+)\.py")


def rewrite(text: str) -> str:
    def from_sub(m):
        ind, mod, names = m.group("ind"), m.group("mod"), m.group("names")
        paren = names.startswith("(")
        inner = names[1:-1] if paren else names
        comment = ""
        if not paren and "#" in inner:
            inner, comment = inner.split("#", 1)
            comment = "  #" + comment
        items = [s.strip() for s in inner.replace("\n", " ").split(",") if s.strip()]
        groups = {}
        for item in items:
            base = item.split(" as ")[0].strip()
            full = f"{mod}.{base}"
            if full in OLD_MODULES and rename(full) != full and full != PKG + ".simulate":  # importing a moved module by name
                new = rename(full)
                parent, leaf = new.rsplit(".", 1)
                alias = item.split(" as ")[1].strip() if " as " in item else None
                item = leaf + (f" as {alias}" if alias else (f" as {base}" if leaf != base else ""))
                groups.setdefault(parent, []).append(item)
            else:
                groups.setdefault(rename(mod, face=not base.startswith("_")), []).append(item)
        lines = []
        for target, its in groups.items():
            line = f"{ind}from {target} import {', '.join(its)}"
            if len(line) > 100:
                line = f"{ind}from {target} import ({', '.join(its)})"
            lines.append(line)
        return "\n".join(lines) + comment
    text = FROM.sub(from_sub, text)
    text = DOTTED.sub(lambda m: rename(m.group(0)), text)
    text = PATHS.sub(lambda m: "shaketable_lab/" + new_path(rename(PKG + "." + m.group(1).replace("/", "."))[len(PKG) + 1:]), text)
    return text


def main():
    global OLD_MODULES
    OLD_MODULES = all_modules()
    pkg = ROOT / PKG
    # 1. relative imports -> absolute, at the old locations
    for p in pkg.rglob("*.py"):
        p.write_text(absolutize(p.read_text(encoding="utf-8"), p), encoding="utf-8")
    # 2. move the files
    for old, new in MOVES.items():
        src, dst = pkg / old_path(old), pkg / new_path(new)
        if old == "friction":
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run(["git", "mv", str(src), str(dst)], check=True, cwd=ROOT)
    (pkg / "friction").mkdir(exist_ok=True)
    subprocess.run(["git", "mv", str(pkg / "friction.py"), str(pkg / "friction" / "laws.py")], check=True, cwd=ROOT)
    # 3. rewrite every reference
    files = [p for p in ROOT.rglob("*") if p.is_file() and not any(
        part in (".venv", "_build", "node_modules", ".git", "__pycache__", "_offline") for part in p.relative_to(ROOT).parts)
        and p.suffix in (".py", ".md", ".ipynb", ".toml", ".yml", ".txt", ".cfg", ".json") or p.name == "Makefile"]
    for p in files:
        if p.name == "_restructure.py" or p.name in ("package-lock.json", "package.json"):
            continue
        if p.suffix == ".ipynb":
            nb = nbformat.read(p, as_version=4)
            changed = False
            for cell in nb.cells:
                new = rewrite(cell.source)
                if new != cell.source:
                    cell.source, changed = new, True
            if changed:
                nbformat.write(nb, p)
        else:
            text = p.read_text(encoding="utf-8")
            new = rewrite(text)
            if new != text:
                p.write_text(new, encoding="utf-8")


if __name__ == "__main__":
    main()
