"""The house rules: one-way imports, lazy heavy imports, __all__ and documented arguments."""

import importlib
import inspect
import pkgutil
import re
import subprocess
import sys

import pytest

import shaketable_lab

MODULES = sorted(m.name.removeprefix("shaketable_lab.")
                 for m in pkgutil.walk_packages(shaketable_lab.__path__, "shaketable_lab.")
                 if not m.name.rsplit(".", 1)[-1].startswith("_"))
BELOW_FIGURES = ["model", "friction", "simulation", "theory", "hosidf", "tuning", "reproduction",
                 "studies", "io", "measurements", "earthquakes", "course"]


def _loaded_after(code):
    out = subprocess.run([sys.executable, "-c", code + "; import sys; print(' '.join(sorted(sys.modules)))"],
                         capture_output=True, text=True, check=True)
    return set(out.stdout.split())


def test_package_import_is_light():
    mods = _loaded_after("import shaketable_lab")
    assert "numba" not in mods and "matplotlib" not in mods and "ipywidgets" not in mods


@pytest.mark.parametrize("name", BELOW_FIGURES)
def test_lower_floors_do_not_import_plotting_or_widgets(name):
    mods = _loaded_after(f"import shaketable_lab.{name}")
    assert "matplotlib.pyplot" not in mods and "matplotlib.figure" not in mods
    assert "ipywidgets" not in mods


@pytest.mark.parametrize("name", MODULES)
def test_module_has_docstring_and_all(name):
    mod = importlib.import_module(f"shaketable_lab.{name}")
    assert mod.__doc__ and len(mod.__doc__) > 40
    if re.fullmatch(r"course\.ch\d\d", name):  # a chapter's answers register themselves
        assert hasattr(mod, "__all__")
    elif name not in ("__main__",):
        assert hasattr(mod, "__all__") and mod.__all__
        for public in mod.__all__:
            assert hasattr(mod, public), f"{name}.__all__ names {public}"


def _public_callables():
    for name in MODULES:
        if name == "__main__":
            continue
        mod = importlib.import_module(f"shaketable_lab.{name}")
        for public in mod.__all__:
            obj = getattr(mod, public)
            if inspect.isclass(obj) and issubclass(obj, BaseException):
                continue
            if inspect.isfunction(obj) or inspect.isclass(obj):
                yield f"{name}.{public}", obj


def _documented_parameters(doc: str) -> set:
    """Names listed in a numpydoc ``Parameters`` (or ``Other Parameters``/``Attributes``) section.

    An entry is a line at the section's indentation, ``name : type``, ``a, b : type`` or a bare
    ``name``; names in the prose below an entry do not count.
    """
    names, section = set(), None
    lines = doc.splitlines()
    for i, line in enumerate(lines):
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if nxt.strip() and set(nxt.strip()) == {"-"} and line.strip():
            section = line.strip()
            continue
        if set(line.strip()) == {"-"}:
            continue
        if section not in ("Parameters", "Other Parameters", "Attributes", "Keyword Arguments"):
            continue
        if not line.strip() or line.startswith((" ", "\t")):
            continue
        head = line.split(" : ", 1)[0] if " : " in line else line
        names.update(part.strip().lstrip("*") for part in head.split(","))
    return names


@pytest.mark.parametrize("qualname, obj", list(_public_callables()), ids=lambda v: v if isinstance(v, str) else "")
def test_public_arguments_are_documented(qualname, obj):
    doc = inspect.getdoc(obj) or ""
    assert doc, f"{qualname} has no docstring"
    target = obj.__init__ if inspect.isclass(obj) else obj
    if inspect.isclass(obj) and target is object.__init__:
        return
    try:
        params = inspect.signature(target).parameters
    except (TypeError, ValueError):
        return
    listed = _documented_parameters(doc)
    if inspect.isclass(obj) and obj.__init__.__doc__:
        listed |= _documented_parameters(inspect.getdoc(obj.__init__))
    for p in params.values():
        if p.name in ("self", "cls") or p.kind in (p.VAR_POSITIONAL,):
            continue
        assert p.name in listed, f"{qualname}: argument {p.name} is not in its Parameters section"


def test_documented_parameters_reads_numpydoc_entries_only():
    doc = ("Do it.\n\nParameters\n----------\nx : float\n    The x; see y.\na, b : int\n"
           "    Two.\nflag\n    A bare entry.\n\nReturns\n-------\nz : float\n    Result.")
    assert _documented_parameters(doc) == {"x", "a", "b", "flag"}
