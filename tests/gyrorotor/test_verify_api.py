"""Public API of the verification modules: documented parameters, exports (issue 3)."""

import importlib
import inspect
import re

import pytest

import gyrorotor
from gyrorotor import closed_form

# importlib: the package attribute ``gyrorotor.fem`` is the function, not the module
fem = importlib.import_module("gyrorotor.fem")

MODULES = [closed_form, fem]
FUNCTIONS = [
    (m.__name__, name, obj)
    for m in MODULES
    for name in m.__all__
    if inspect.isfunction(obj := getattr(m, name))
] + [("gyrorotor.fem", "lowest_eigenvalues", fem.FEModel.lowest_eigenvalues)]


@pytest.mark.parametrize("module, name, func", FUNCTIONS, ids=[f[1] for f in FUNCTIONS])
def test_public_function_documents_parameters(module, name, func):
    doc = inspect.getdoc(func) or ""
    assert "Examples" in doc, f"{module}.{name} has no Examples section"
    match = re.search(r"^Parameters\n-+\n(.*?)(^\w+\n-+\n|\Z)", doc, re.M | re.S)
    params = match.group(1) if match else ""
    for arg in inspect.signature(func).parameters:
        if arg == "self":
            continue
        assert re.search(rf"(^|[ ,]){arg}\b", params, re.M), f"{name}: {arg} undocumented"


def test_package_exports():
    assert gyrorotor.closed_form is closed_form
    assert gyrorotor.fem is fem.fem and gyrorotor.FEModel is fem.FEModel
    for name in ("closed_form", "fem", "FEModel"):
        assert name in gyrorotor.__all__


def test_unknown_keyword_raises():
    from gyrorotor import SYMMETRIC

    with pytest.raises(TypeError):
        closed_form.frequencies(SYMMETRIC, 0.0, 2, orbits="forward")
    with pytest.raises(TypeError):
        fem.fem(SYMMETRIC, n=10)
