"""Unit-safe speeds (gyrorotor.model.units) and the SI presets TABLE_2_1 (issue 12)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gyrorotor as g
from gyromembrane.units import UnitError, rad_per_s, rpm

SI = g.TABLE_2_1["symmetric"]
F = SI.scales.frequency


def test_modes_at_a_physical_speed_equal_the_nondimensional_call():
    physical = g.modes(SI, g.rpm(3000), n=10)
    plain = g.modes(SI, rpm(3000).si / F, n=10)
    np.testing.assert_array_equal(physical.eigenvalues, plain.eigenvalues)
    assert physical.speed_rpm == pytest.approx(3000.0, rel=1e-12)
    assert physical.frequencies_hz[0] == pytest.approx(plain.frequencies[0] * F / (2 * np.pi))


@pytest.mark.parametrize("call", [
    lambda p: g.modes(p, g.rpm(3000), n=4),
    lambda p: g.critical_speeds(p, n=4, max_speed=g.rpm(60000)),
    lambda p: g.sweep(p, g.rpm(np.linspace(0, 30000, 4)), n=4, branches=2),
    lambda p: g.stability_regions(p, g.rpm([0.0, 30000.0]), n=4),
    lambda p: g.stability_map(p, "nu11", [0.003], g.rpm([0.0, 30000.0]), n=4),
    lambda p: g.to_statespace(p, g.hz(50), n=4),
    lambda p: g.statespace_family(p, g.rad_per_s([0.0, 300.0]), n=4),
])
def test_a_physical_speed_without_scales_raises(call):
    """Issue 12: g.modes(p, g.rpm(3000)) read 314 rad/s as W = 314."""
    with pytest.raises(UnitError, match="no SI scales"):
        call(g.SYMMETRIC)


def test_every_analysis_converts_physical_speeds():
    W = rpm(np.array([0.0, 40000.0, 80000.0])).si / F
    wc = g.critical_speeds(SI, n=8, max_speed=g.rpm(60000))
    np.testing.assert_array_equal(wc, g.critical_speeds(SI, n=8, max_speed=60000 * 2 * math.pi
                                                        / 60 / F))
    assert wc.size == 2 and 40000 < wc[0] * F * 60 / (2 * math.pi) < 60000
    s = g.sweep(SI, g.rpm([0.0, 40000.0, 80000.0]), n=8, branches=4)
    np.testing.assert_allclose(s.speeds, W, rtol=1e-14)
    np.testing.assert_allclose(s.speeds_rpm, [0.0, 40000.0, 80000.0], rtol=1e-12)
    np.testing.assert_allclose(s.critical_speeds_rpm, s.critical_speeds * F * 30 / math.pi)
    assert s.frequencies_hz.shape == s.frequencies.shape
    r = g.stability_regions(SI, g.rpm([0.0, 80000.0]), n=8)
    assert r.speeds == pytest.approx((0.0, W[-1]))
    fam = g.statespace_family(SI, g.rpm([0.0, 3000.0]), n=6, inputs="F1", outputs="u1c")
    one = g.to_statespace(SI, rpm(3000).si / F, n=6, inputs="F1", outputs="u1c")
    np.testing.assert_array_equal(fam[1].A, one.A)
    assert fam[1].name == "gyrorotor W=3000 rpm"
    si = g.to_statespace(SI, g.hz(50), n=6, inputs="F1", outputs="u1c", units="si")
    np.testing.assert_allclose(np.sort(np.abs(si.poles())), F * np.sort(np.abs(one.poles())),
                               rtol=1e-10)


@pytest.mark.parametrize(("value", "match"), [
    (g.Quantity(0.5, "time", "s"), "is a time; expected a rate"),
    (rad_per_s([1.0, 2.0]), "give one value"),
    ("fast", "speed must be a real number"),
])
def test_bad_speeds(value, match):
    with pytest.raises((UnitError, TypeError, ValueError), match=match):
        g.modes(SI, value, n=4)


def test_rpm_is_a_quantity_at_the_top_level():
    q = g.rpm(3000)
    assert isinstance(q, g.Quantity) and q.to("Hz") == pytest.approx(50.0)
    with pytest.raises(g.UnitError):
        float(q)
    assert g.hz(1).si == pytest.approx(2 * math.pi)


# Sec. 2.3 printed sets: tolerance = half a unit in the last printed digit
PRINTED_DIGITS = {"kappa": 5e-5, "mu": 5e-7, "alpha": 5e-5, "k13": 5e-5, "k23": 5e-5,
                  "eta": 5e-5, "nu11": 5e-7, "nu22": 5e-7, "nu33": 5e-7, "d": 5e-5}


@pytest.mark.parametrize("name", sorted(PRINTED_DIGITS))
def test_asymmetric_si_preset_matches_the_printed_set(name):
    """Table 2.1 asymmetric geometry (ERRATA.md) through from_geometry = ASYMMETRIC (Sec. 2.3),
    with the dissertation's square-box shear factor 0.4355 for both planes."""
    value, printed = getattr(g.TABLE_2_1["asymmetric"], name), getattr(g.ASYMMETRIC, name)
    assert value == pytest.approx(printed, abs=PRINTED_DIGITS[name])


@pytest.mark.parametrize(("name", "expected", "tol"), [
    ("alpha", 1.0, 0.0), ("k13", 0.4355, 5e-5), ("k23", 0.4355, 5e-5), ("d", 0.0625, 0.0),
    # ERRATA.md: the printed set uses the rectangular system's kappa, mu, eta
    ("kappa", 201.03, 5e-3), ("mu", 0.0018771, 5e-8), ("eta", 0.5065, 5e-5),
    # printed 0.00258875 and 0.00385782 agree with the geometry to about four digits only
    ("nu11", 0.00258812, 5e-9), ("nu22", 0.00258812, 5e-9), ("nu33", 0.00385715, 5e-9),
])
def test_symmetric_si_preset_values(name, expected, tol):
    assert getattr(SI, name) == pytest.approx(expected, abs=tol)


def test_symmetric_preset_differences_from_the_printed_set():
    rel = {n: getattr(SI, n) / getattr(g.SYMMETRIC, n) - 1 for n in ("nu11", "nu33", "kappa")}
    assert -2.5e-4 < rel["nu11"] < -2.3e-4 and -1.8e-4 < rel["nu33"] < -1.6e-4
    assert -3.7e-4 < rel["kappa"] < -3.5e-4


def test_presets_have_scales_and_reproduce_the_published_frequencies():
    m = g.modes(g.TABLE_2_1["asymmetric"], 0.0, n=12)
    np.testing.assert_allclose(m.frequencies[:2], [1.8485, 2.2315], atol=5e-4)  # Table 4.2
    assert 800 < m.frequencies_hz[0] < 815  # ANSYS 807.3 Hz (3-D FEM)
    with pytest.raises(TypeError):
        g.TABLE_2_1["symmetric"] = g.SYMMETRIC


@pytest.mark.parametrize("name, error", [("square", ValueError), ("Symmetric", ValueError),
                                         (None, ValueError)])
def test_table_2_1_geometry_rejects_an_unknown_system(name, error):
    from gyrorotor.model.params import table_2_1_geometry

    with pytest.raises(error, match=r"system=.* is unknown; valid: 'symmetric', 'asymmetric'"):
        table_2_1_geometry(name)


def test_table_2_1_geometry_builds_the_presets():
    from gyrorotor.model.params import TABLE_2_1, from_geometry, table_2_1_geometry

    section, body = table_2_1_geometry("symmetric")
    p = from_geometry(section, 0.08, g.Material(68.9e9, 26e9, 2710.0, poisson=0.3), body)
    assert p == TABLE_2_1["symmetric"]
