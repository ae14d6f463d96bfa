"""Public API of the LTI export and tuning (issue 6): documented parameters, no **kwargs."""

import importlib
import inspect
import re

import pytest

MODULES = [
    importlib.import_module(f"gyrorotor.{name}")
    for name in ("lti", "lti_signals", "lti_damping", "lti_reduction", "lti_plot", "tuning",
                 "tuning_targets",
                 "cli_statespace")
]
FUNCTIONS = [
    (m.__name__, name, obj)
    for m in MODULES
    for name in m.__all__
    if inspect.isfunction(obj := getattr(m, name))
]


@pytest.mark.parametrize("module, name, func", FUNCTIONS, ids=[f[1] for f in FUNCTIONS])
def test_public_function_documents_parameters(module, name, func):
    doc = inspect.getdoc(func) or ""
    assert "Examples" in doc, f"{module}.{name} has no Examples section"
    match = re.search(r"^Parameters\n-+\n(.*?)(^\w+\n-+\n|\Z)", doc, re.M | re.S)
    params = match.group(1) if match else ""
    for arg, p in inspect.signature(func).parameters.items():
        assert p.kind is not p.VAR_KEYWORD, f"{name} swallows **{arg}"
        assert re.search(rf"(^|[ ,]){arg}\b", params, re.M), f"{name}: {arg} undocumented"


@pytest.mark.parametrize("module", MODULES, ids=[m.__name__ for m in MODULES])
def test_all_names_exist(module):
    for name in module.__all__:
        assert hasattr(module, name)


def test_unknown_keyword_raises():
    from gyrorotor import SYMMETRIC, statespace_family, to_statespace, tune

    with pytest.raises(TypeError):
        to_statespace(SYMMETRIC, 1.0, n=4, damp="q=10")
    with pytest.raises(TypeError):
        statespace_family(SYMMETRIC, [1.0], n=4, speed=2.0)
    with pytest.raises(TypeError):
        tune(SYMMETRIC, [], vary=["eta"], bound={})
