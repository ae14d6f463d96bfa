"""Bad input of every public entry point of membrane.periodic, and its documented API."""

import importlib
import inspect

import numpy as np
import pytest

import membrane as m
from gyromembrane.units import UnitError, hz, seconds

MEM = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
ORB = None


def _orbit():
    global ORB
    if ORB is None:
        ORB = m.periodic_orbit(MEM, 0.2, 0.01, 1.5, harmonics=6)
    return ORB


@pytest.mark.parametrize("kwargs, error, match", [
    ({"membrane": None}, TypeError, "CircularMembrane"),
    ({"phi_dc": "0.2"}, TypeError, "phi_dc"),
    ({"phi_dc": np.nan}, ValueError, "phi_dc"),
    ({"phi_ac": -0.1}, ValueError, "phi_ac"),
    ({"omega": 0.0}, ValueError, "omega"),
    ({"omega": -1.0}, ValueError, "omega"),
    ({"omega": seconds(1.0)}, UnitError, "omega"),
    ({"omega": hz(10.0)}, UnitError, "no SI"),
    ({"harmonics": 0}, ValueError, "harmonics"),
    ({"harmonics": 2.5}, TypeError, "harmonics"),
    ({"multiple": 3}, ValueError, "multiple"),
    ({"floquet": "euler"}, ValueError, "floquet"),
    ({"tol": 0.0}, ValueError, "tol"),
    ({"waveform": "cos"}, TypeError, "waveform"),
    ({"guess": np.ones(4)}, ValueError, "guess"),
    ({"guess": "x"}, TypeError, "guess"),
    ({"membrane": m.CircularMembrane(m.NeoHookean(), chi=1.0), "phi_dc": 0.5}, ValueError,
     "no stable equilibrium"),
])
def test_periodic_orbit_bad_input(kwargs, error, match):
    args = {"membrane": MEM, "phi_dc": 0.2, "phi_ac": 0.01, "omega": 1.5, **kwargs}
    with pytest.raises(error, match=match):
        m.periodic_orbit(args.pop("membrane"), args.pop("phi_dc"), args.pop("phi_ac"),
                         args.pop("omega"), **args)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"omega": (2.0, 1.0)}, ValueError, "low < high"),
    ({"omega": 2.0}, TypeError, "pair"),
    ({"omega": (0.0, 1.0)}, ValueError, "omega"),
    ({"points": 5}, ValueError, "points"),
    ({"floquet": "x"}, ValueError, "floquet"),
    ({"harmonics": -1}, ValueError, "harmonics"),
])
def test_frequency_response_bad_input(kwargs, error, match):
    args = {"omega": (1.0, 1.5), "harmonics": 4, **kwargs}
    with pytest.raises(error, match=match):
        m.frequency_response(MEM, 0.2, 0.01, **args)


@pytest.mark.parametrize("args, kwargs, error, match", [
    (("orbit", "omega", (1.0, 2.0)), {}, TypeError, "PeriodicOrbit"),
    ((None, "chi", (1.0, 2.0)), {}, ValueError, "parameter"),
    ((None, "omega", (2.0, 3.0)), {}, ValueError, "outside"),
    ((None, "omega", (1.0, 2.0)), {"direction": 0}, ValueError, "direction"),
    ((None, "phi_ac", (0.0, 0.1)), {"points": 1}, ValueError, "points"),
])
def test_continue_orbit_bad_input(args, kwargs, error, match):
    orbit = _orbit() if args[0] is None else args[0]
    with pytest.raises(error, match=match):
        m.continue_orbit(orbit, *args[1:], **kwargs)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"omega": []}, ValueError, "omega"),
    ({"omega": [1.0, -2.0]}, ValueError, "omega"),
    ({"omega": "a"}, TypeError, "omega"),
    ({"phi_ac_max": 0.0}, ValueError, "phi_ac_max"),
    ({"verify": [5]}, ValueError, "verify"),
    ({"verify": ["a"]}, TypeError, "verify"),
    ({"periods": 5}, ValueError, "periods"),
    ({"margin": 0.9}, ValueError, "margin"),
    ({"phi_dc": 0.5, "membrane": m.CircularMembrane(m.NeoHookean(), chi=1.0)}, ValueError,
     "no stable equilibrium"),
])
def test_ac_stability_boundary_bad_input(kwargs, error, match):
    args = {"phi_dc": 0.2, "omega": [1.0], "membrane": MEM, **kwargs}
    with pytest.raises(error, match=match):
        m.ac_stability_boundary(args.pop("membrane"), args.pop("phi_dc"), args.pop("omega"),
                                **args)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"amplitudes": [0.0]}, ValueError, "amplitudes"),
    ({"amplitudes": [100.0]}, ValueError, "amplitudes"),
    ({"amplitudes": [np.nan]}, ValueError, "amplitudes"),
    ({"phi": "a"}, TypeError, "phi"),
])
def test_backbone_bad_input(kwargs, error, match):
    args = {"phi": 0.2, **kwargs}
    with pytest.raises(error, match=match):
        m.backbone(MEM, args.pop("phi"), **args)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"dc": "a"}, TypeError, "dc"),
    ({"ac": -1.0}, ValueError, "ac"),
    ({"cos": 1.0}, TypeError, "cos"),
    ({"cos": (), "sin": ()}, ValueError, "zero"),
    ({"sin": (np.inf,)}, ValueError, "sin"),
])
def test_waveform_bad_input(kwargs, error, match):
    args = {"dc": 0.2, "ac": 0.01, **kwargs}
    with pytest.raises(error, match=match):
        m.Waveform(**args)


@pytest.mark.parametrize("values, harmonics, match", [
    ([1.0, 2.0], None, ">= 3"), (np.ones(8), 4, "at most 3"), (np.ones((3, 3)), None, "1-dim"),
])
def test_waveform_from_samples_bad_input(values, harmonics, match):
    with pytest.raises(ValueError, match=match):
        m.Waveform.from_samples(values, harmonics)


def test_branch_methods_bad_input():
    frc = m.frequency_response(MEM, 0.2, 0.01, omega=(1.0, 1.2), harmonics=4, points=10)
    with pytest.raises(ValueError, match="index"):
        frc.orbit(frc.n_points)
    with pytest.raises(ValueError, match="no period doubling"):
        frc.period_doubled()
    with pytest.raises(ValueError, match="quantity"):
        frc.plot(quantity="phase")
    with pytest.raises(ValueError, match="kind"):
        frc.orbit(0).plot(kind="3d")


@pytest.mark.parametrize("fn", [m.periodic_orbit, m.frequency_response, m.backbone,
                                m.ac_stability_boundary, m.continue_orbit])
def test_unknown_keyword_raises_type_error(fn):
    with pytest.raises(TypeError):
        fn(MEM, 0.2, not_an_option=1)


MODULES = ["membrane.actuator.waveform", "membrane.actuator.piecewise"] + [
    f"membrane.periodic.{mod}" for mod in (
        "harmonic", "floquet", "orbit", "branch", "adaptive", "doubling", "backbone",
        "boundary", "plot", "collocation", "collocation_orbit", "viscous", "viscous_floquet",
        "viscous_orbit", "viscous_branch")]


def _public():
    for mod in MODULES:
        module = importlib.import_module(mod)
        for name in module.__all__:
            obj = getattr(module, name)
            if getattr(obj, "__module__", None) != module.__name__ or not callable(obj):
                continue
            yield f"{mod}.{name}", obj
            if inspect.isclass(obj):
                for attr, value in vars(obj).items():
                    if not attr.startswith("_") and inspect.isfunction(value):
                        yield f"{mod}.{name}.{attr}", value


@pytest.mark.parametrize("name, obj", list(_public()), ids=lambda v: v if isinstance(v, str)
                         else "")
def test_public_docstrings_have_examples_and_parameters(name, obj):
    doc = inspect.getdoc(obj) or ""
    assert "Examples" in doc, name
    if inspect.isfunction(obj) and "switch_branch" not in name:
        for param in inspect.signature(obj).parameters:
            if param not in ("self", "cls"):
                assert param in doc, f"{name}: {param} undocumented"
