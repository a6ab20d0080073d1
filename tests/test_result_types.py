"""Result classes carry precise field types: no ``object``, no bare containers, ``| None`` where a field can be None.

Covers the result dataclasses of tuning, simulate, hosidf, measurements, replay and
reproduction.  The annotations are strings (``from __future__ import annotations``); each is
evaluated here against the library's names, so a misspelt or stale type fails too.
"""

import dataclasses
import importlib
import pkgutil
import typing

import numpy as np
import pytest

PACKAGES = ("tuning", "hosidf", "reproduction", "earthquakes", "simulation")
MODULES = ( "measurements.analysis", "measurements.record",
           "measurements.sweep")


def _modules():
    for name in MODULES:
        yield importlib.import_module(f"shaketable_lab.{name}")
    for name in PACKAGES:
        pkg = importlib.import_module(f"shaketable_lab.{name}")
        for m in pkgutil.iter_modules(pkg.__path__, f"{pkg.__name__}."):
            yield importlib.import_module(m.name)


def _result_classes():
    seen = {}
    for mod in _modules():
        for obj in vars(mod).values():
            if (isinstance(obj, type) and dataclasses.is_dataclass(obj)
                    and obj.__module__ == mod.__name__):
                seen[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return seen


CLASSES = _result_classes()


def _namespace(cls):
    ns = {"np": np, "typing": typing}
    for mod_name in ("shaketable_lab", "shaketable_lab.hosidf", "shaketable_lab.tuning",
                     "shaketable_lab.simulation", "shaketable_lab.io", "shaketable_lab.earthquakes.response_spectra",
                     "shaketable_lab.earthquakes.ground_motion", "shaketable_lab.model.tables",
                     "shaketable_lab.measurements"):
        ns.update(vars(importlib.import_module(mod_name)))
    ns.update(vars(importlib.import_module(cls.__module__)))
    return ns


def test_the_classes_are_found():
    names = {n.rsplit(".", 1)[-1] for n in CLASSES}
    assert {"TuningResult", "SimulationResult", "BatchResult", "LoopSettings", "HarmonicAnalysis",
            "MeasuredAnalysis", "Measurement", "ReplayResult", "CompensationComparison",
            "SeedStudy", "FFOptVersusNoise"} <= names


@pytest.mark.parametrize("name", sorted(CLASSES))
def test_fields_are_typed_precisely(name):
    cls = CLASSES[name]
    hints = typing.get_type_hints(cls, globalns=_namespace(cls))
    for f in dataclasses.fields(cls):
        text = f.type if isinstance(f.type, str) else repr(f.type)
        assert text not in ("object", "tuple", "dict", "list", "typing.Any", "Any"), (
            f"{name}.{f.name} is annotated {text!r}")
        if f.default is None:
            assert type(None) in typing.get_args(hints[f.name]), (
                f"{name}.{f.name} defaults to None but is annotated {text!r}")


def _none_fields(obj):
    return [f.name for f in dataclasses.fields(obj) if getattr(obj, f.name) is None]


def _allows_none(obj, field_name):
    hints = typing.get_type_hints(type(obj), globalns=_namespace(type(obj)))
    return type(None) in typing.get_args(hints[field_name])


def test_fields_that_are_none_at_run_time_say_so():
    """Results built the usual ways: every field that holds None is annotated ``X | None``."""
    from shaketable_lab import simulate, simulate_batch
    from shaketable_lab.tuning import tune_feedforward

    batch = simulate_batch([0.0, 2.0], periods=2, store=("y",))
    samples = [batch, batch[0], simulate(periods=2).settings,
               tune_feedforward(ff_max=4.0, coarse_points=5, refine_levels=0, periods=3)]
    checked = 0
    for obj in samples:
        for field_name in _none_fields(obj):
            assert _allows_none(obj, field_name), f"{type(obj).__name__}.{field_name} is None"
            checked += 1
    assert checked >= 8  # x, i and friction_force of a batch row, x and i of the batch, settings' Nones
