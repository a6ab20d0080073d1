"""requirements.txt, environment.yml and pyproject.toml describe one environment."""

import re
import sys
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parent.parent


def _requirements():
    reqs = {}
    for line in (ROOT / "requirements.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            r = Requirement(line)
            reqs[r.name.lower()] = str(r.specifier)
    return reqs


def _pyproject():
    if sys.version_info < (3, 11):
        tomli = pytest.importorskip("tomli", reason="reading pyproject.toml needs Python 3.11+ or tomli")
        data = tomli.loads((ROOT / "pyproject.toml").read_text())
    else:
        import tomllib

        data = tomllib.loads((ROOT / "pyproject.toml").read_text())
    return data["project"]


def test_pyproject_and_requirements_agree():
    reqs = _requirements()
    project = _pyproject()
    declared = list(project["dependencies"])
    for extra in project["optional-dependencies"].values():
        declared += extra
    pairs = {Requirement(d).name.lower(): str(Requirement(d).specifier) for d in declared}
    assert pairs == reqs


def test_environment_yml_installs_the_same_list():
    import yaml

    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    deps = env["dependencies"]
    python = [d for d in deps if isinstance(d, str) and d.startswith("python")]
    assert python and re.match(r"python>=3\.1\d", python[0])
    pip = next(d["pip"] for d in deps if isinstance(d, dict) and "pip" in d)
    assert "-r requirements.txt" in pip
    # nothing else pulls packages in behind the list's back
    assert all(p in ("-r requirements.txt", "-e .") for p in pip)


def test_jupyter_book_is_pinned_to_1x():
    assert _requirements()["jupyter-book"] == "<2,>=1.0.4"


def test_every_dependency_has_a_compatible_range():
    for name, spec in _requirements().items():
        assert ">=" in spec, f"{name} has no lower bound"


def test_axe_core_is_pinned_for_the_browser_test():
    import json

    package = json.loads((ROOT / "package.json").read_text())
    lock = json.loads((ROOT / "package-lock.json").read_text())
    pinned = package["devDependencies"]["axe-core"]
    assert re.fullmatch(r"\d+\.\d+\.\d+", pinned), "axe-core is pinned to one version"
    assert lock["packages"]["node_modules/axe-core"]["version"] == pinned
    assert lock["packages"][""]["devDependencies"] == package["devDependencies"]
    # axe-core is the only JavaScript package: nothing the book itself needs comes from npm
    assert set(package.get("dependencies", {})) | set(package["devDependencies"]) == {"axe-core"}


def test_building_the_book_needs_no_node():
    import shutil
    import subprocess

    make = shutil.which("make")
    if make is None:
        pytest.skip("make is not installed")
    # -n: print what would run, run nothing; -B: as if every target were out of date
    book = subprocess.run([make, "-n", "-B", "book"], cwd=ROOT, capture_output=True, text=True, check=True)
    assert "jupyter-book build" in book.stdout
    assert not re.search(r"\b(npm|npx|node)\b", book.stdout), book.stdout
    assert "sphinx-mathjax-offline" in _requirements()
    axe = subprocess.run([make, "-n", "-B", "axe"], cwd=ROOT, capture_output=True, text=True, check=True)
    assert "npm ci" in axe.stdout
