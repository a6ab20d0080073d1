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
    """Names listed in a numpydoc ``Parameters``, ``Other Parameters`` or ``Attributes`` section,
    read by numpydoc's own parser (``numpydoc.docscrape``, as python-control's tests do)."""
    import warnings

    from numpydoc.docscrape import NumpyDocString

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an unknown section is the docstring's own business
        parsed = NumpyDocString(doc)
    names = set()
    for section in ("Parameters", "Other Parameters", "Attributes"):
        for entry in parsed[section]:
            names.update(part.strip().lstrip("*") for part in entry.name.split(","))
    return names


def _undocumented_arguments(qualname, obj) -> list:
    doc = inspect.getdoc(obj) or ""
    if not doc:
        return [f"{qualname} has no docstring"]
    target = obj.__init__ if inspect.isclass(obj) else obj
    if inspect.isclass(obj) and target is object.__init__:
        return []
    try:
        params = inspect.signature(target).parameters
    except (TypeError, ValueError):
        return []
    listed = _documented_parameters(doc)
    if inspect.isclass(obj) and obj.__init__.__doc__:
        listed |= _documented_parameters(inspect.getdoc(obj.__init__))
    return [f"{qualname}: argument {p.name} is not in its Parameters section"
            for p in params.values()
            if p.name not in ("self", "cls") and p.kind is not p.VAR_POSITIONAL
            and p.name not in listed]


@pytest.mark.parametrize("name", [m for m in MODULES if m != "__main__"])
def test_public_arguments_are_documented(name):
    """Every public function's and class's arguments are in its numpydoc Parameters (one test a
    module: the message lists every gap)."""
    gaps = [gap for qualname, obj in _public_callables()
            if qualname.rsplit(".", 1)[0] == name for gap in _undocumented_arguments(qualname, obj)]
    assert gaps == [], "\n".join(gaps)


def test_documented_parameters_reads_numpydoc_entries_only():
    doc = ("Do it.\n\nParameters\n----------\nx : float\n    The x; see y.\na, b : int\n"
           "    Two.\nflag\n    A bare entry.\n*names : str\n    More.\n\nReturns\n-------\n"
           "z : float\n    Result.")
    assert _documented_parameters(doc) == {"x", "a", "b", "flag", "names"}
