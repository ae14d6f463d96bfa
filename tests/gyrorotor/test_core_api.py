"""Public API of the gyrorotor core: docstrings document every parameter (issue 2)."""

import importlib
import inspect
import re

import pytest

from gyrorotor.discretisation import blas_single_thread

# importlib: the package attribute ``gyrorotor.modes`` is the function, not the module
MODULES = [
    importlib.import_module(f"gyrorotor.{name}")
    for name in ("basis", "galerkin", "geometry", "sections", "modal", "modes", "plotting")
]
FUNCTIONS = [
    (m.__name__, name, obj)
    for m in MODULES
    for name in m.__all__
    if inspect.isfunction(obj := getattr(m, name))
] + [("gyrorotor.discretisation", "blas_single_thread", blas_single_thread)]


@pytest.mark.parametrize("module, name, func", FUNCTIONS, ids=[f[1] for f in FUNCTIONS])
def test_public_function_documents_parameters(module, name, func):
    doc = inspect.getdoc(func) or ""
    assert "Examples" in doc, f"{module}.{name} has no Examples section"
    match = re.search(r"^Parameters\n-+\n(.*?)(^\w+\n-+\n|\Z)", doc, re.M | re.S)
    params = match.group(1) if match else ""
    for arg in inspect.signature(func).parameters:
        assert re.search(rf"(^|[ ,]){arg}\b", params, re.M), f"{name}: {arg} undocumented"


@pytest.mark.parametrize("module", MODULES, ids=[m.__name__ for m in MODULES])
def test_all_names_exist(module):
    for name in module.__all__:
        assert hasattr(module, name)


def test_unknown_keyword_raises():
    from gyrorotor import SYMMETRIC, critical_speeds, modes

    with pytest.raises(TypeError):
        modes(SYMMETRIC, 1.0, nn=5)
    with pytest.raises(TypeError):
        critical_speeds(SYMMETRIC, speed_max=5)
