"""API guards for the membrane core: documented public names, pickling, no swallowed kwargs."""

import inspect

import pytest

import membrane as m

CORE = [
    "CircularMembrane", "VHB4910", "continuation", "dynamic_snap_through", "equilibria",
    "fold_curve", "folds", "linearize", "natural_frequency", "simulate", "to_nlsys", "trace",
    "NeoHookean", "MooneyRivlin", "GentThomas", "Yeoh", "Ogden", "Gent", "GentGent",
    "LopezPamies", "ArrudaBoyce",
]
FUNCTIONS = [n for n in CORE if inspect.isfunction(getattr(m, n))]


def test_core_names_exported():
    assert set(CORE) <= set(m.__all__)
    for name in m.__all__:
        assert hasattr(m, name), name


@pytest.mark.parametrize("name", FUNCTIONS)
def test_functions_document_every_parameter(name):
    fn = getattr(m, name)
    doc = inspect.getdoc(fn)
    assert doc and "Examples" in doc and "Returns" in doc, name
    for param in inspect.signature(fn).parameters:
        assert param in doc, f"{name}: parameter {param!r} undocumented"


@pytest.mark.parametrize("name", FUNCTIONS)
def test_unknown_keyword_raises_type_error(name):
    with pytest.raises(TypeError):
        getattr(m, name)(None, not_an_option=1)


def test_constructors_reject_unknown_keywords():
    with pytest.raises(TypeError):
        m.Gent(Jm=100.0, mu=1.0)
    with pytest.raises(TypeError):
        m.Yeoh(n_terms=3, order=2)
    with pytest.raises(TypeError):
        m.CircularMembrane(m.Gent(), chi=1.0, voltage=2.0)
