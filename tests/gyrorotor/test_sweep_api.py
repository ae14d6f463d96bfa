"""Public API of the sweep modules: documented parameters, Examples, strict keywords (issue 7)."""

import importlib
import inspect
import re

import pytest

import gyrorotor

MODULES = [importlib.import_module(f"gyrorotor.{m}") for m in ("sweep", "stability", "cli")]
FUNCTIONS = [
    (m.__name__, name, obj)
    for m in MODULES
    for name in m.__all__
    if inspect.isfunction(obj := getattr(m, name)) and name not in ("main", "build_parser")
]


@pytest.mark.parametrize("module, name, func", FUNCTIONS, ids=[f[1] for f in FUNCTIONS])
def test_public_function_documented(module, name, func):
    doc = inspect.getdoc(func) or ""
    assert doc, f"{module}.{name} has no docstring"
    if "Parameters" in doc:
        assert "Examples" in doc, f"{module}.{name} has no Examples section"
        match = re.search(r"^Parameters\n-+\n(.*?)(^\w+\n-+\n|\Z)", doc, re.M | re.S)
        for arg in inspect.signature(func).parameters:
            assert re.search(rf"(^|[ ,]){arg}\b", match.group(1), re.M), f"{name}: {arg}"


@pytest.mark.parametrize("name", ["sweep", "stability_map", "SpeedSweep", "campbell_plot"])
def test_exported_from_package(name):
    assert name in gyrorotor.__all__ and hasattr(gyrorotor, name)


def test_unknown_keyword_raises():
    with pytest.raises(TypeError):
        gyrorotor.sweep(gyrorotor.SYMMETRIC, [0.0, 1.0], nn=4)
    with pytest.raises(TypeError):
        gyrorotor.stability_map(gyrorotor.SYMMETRIC, "alpha", [1.0], [0.0, 1.0], speed=2)
