"""Chebyshev collocation of the annulus (issue 14): against the CVODES reference, its
error estimate, its convergence, the warning, and bad input."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import membrane as m
import membrane.hybrid.spectral as spectral
from membrane.hybrid._admissible import check_stretches
from membrane.hybrid.spectral import COLLOCATION_TOL, annulus_functions, collocate

GENT = m.Gent(Jm=138.8)  # VHB 4910, Sec. 5.5.3
RATIO = 60.96 / 12.7
LENGTH = math.log(RATIO)

# The fast path must agree with CVODES shooting at 1e-12 to within the collocation
# tolerance (1e-10, met by the estimate at every point) plus the error of CVODES itself,
# which is up to 1.2e-10 in lam_r(R1+) at 1e-12 (measured against CVODES at 1e-14):
# 1e-9 in stretch, and 1e-9 relative in voltage.
STRETCH_TOL = 1e-9
VOLTAGE_RTOL = 1e-9


@pytest.fixture(scope="module", params=[1.2, 2.0], ids=["pre1.2", "pre2"])
def pair(request):
    pre = request.param
    fast, ref = m.HybridMembrane(GENT, pre), m.HybridMembrane(GENT, pre, method="shooting")
    with warnings.catch_warnings():
        warnings.simplefilter("error", m.HybridAccuracyWarning)
        return fast, ref, fast.branch(), ref.branch()


def test_branch_matches_cvodes_reference(pair):
    _, _, b, r = pair
    assert b.stretch.size == r.stretch.size
    np.testing.assert_allclose(b.stretch, r.stretch, rtol=0, atol=STRETCH_TOL)
    vmax = r.voltage.max()
    np.testing.assert_allclose(b.voltage, r.voltage, rtol=0, atol=VOLTAGE_RTOL * vmax)
    for name in ("interface_radial_stretch", "ring_radial_stretch", "lam_r", "lam_t"):
        np.testing.assert_allclose(getattr(b, name), getattr(r, name), rtol=0, atol=STRETCH_TOL)
    fmax = np.abs(r.interface_force).max()  # it passes through 0 at the wrinkling onset
    np.testing.assert_allclose(b.interface_force, r.interface_force, rtol=0, atol=1e-9 * fmax)
    assert np.array_equal(b.stable, r.stable) and np.array_equal(b.taut, r.taut)
    for name in ("fold", "wrinkling"):
        p, q = getattr(b, name), getattr(r, name)
        assert p.stretch == pytest.approx(q.stretch, abs=STRETCH_TOL)
        assert p.voltage == pytest.approx(q.voltage, rel=VOLTAGE_RTOL)


def test_voltage_queries_match_cvodes_reference(pair):
    fast, ref, _, r = pair
    top = min(r.fold.voltage, r.wrinkling.voltage)
    for v in np.linspace(0.0, 0.999 * top, 5):
        p = fast.profile(voltage=float(v))
        assert p.stretch == pytest.approx(ref.active_stretch(voltage=float(v)), abs=STRETCH_TOL)
        assert p.stretch_error <= COLLOCATION_TOL


def test_results_carry_error_estimates(pair):
    _, _, b, r = pair
    assert b.stretch_error.shape == b.stretch.shape == b.voltage_error.shape
    assert np.all(b.stretch_error > 0) and b.stretch_error.max() <= COLLOCATION_TOL
    # the voltage error follows from the stretch error: far below the 1e-9 agreement
    assert np.all(b.voltage_error >= 0) and np.all(b.voltage_error[1:] < 1e-9 * b.voltage.max())
    assert b.fold.stretch_error <= COLLOCATION_TOL and b.fold.voltage_error > 0
    assert np.all(r.stretch_error == pytest.approx(1e-12 * np.maximum(
        1.0, r.interface_radial_stretch)))  # shooting: the nominal CVODES tolerance


@pytest.mark.parametrize("n", [12, 16, 20, 24])
def test_error_estimate_bounds_the_truncation_error(n):
    """Near the end of the pre-stretch-2 branch, where the truncation error is large."""
    ref = collocate(GENT, LENGTH, 3.5, 2.0, orders=(64,))
    sol = collocate(GENT, LENGTH, 3.5, 2.0, orders=(n,))
    actual = abs(sol.q - ref.q) + ref.error
    assert actual <= sol.error <= 100 * actual


def test_spectral_convergence():
    ref = collocate(GENT, LENGTH, 3.5, 2.0, orders=(64,)).q
    errs = [abs(collocate(GENT, LENGTH, 3.5, 2.0, orders=(n,)).q - ref) for n in (8, 12, 16, 24)]
    assert all(b < a / 5 for a, b in zip(errs, errs[1:], strict=False))  # geometric decay


def test_orders_are_climbed_until_the_tolerance_is_met():
    sol = collocate(GENT, LENGTH, 4.0, 2.0)
    assert sol.error <= COLLOCATION_TOL and sol.grid.n > spectral.ORDERS[0]
    assert collocate(GENT, LENGTH, 2.5, 2.0).grid.n == spectral.ORDERS[0]


def test_tangent_matches_finite_difference():
    an = m.Annulus(GENT, RATIO)
    h = 1e-4  # central difference: truncation ~1e-9, rounding ~1e-12 / h = 1e-8
    sol = an.solve_spectral(3.0, 2.0)
    fd = (an.solve_spectral(3.0 + h, 2.0).q - an.solve_spectral(3.0 - h, 2.0).q) / (2 * h)
    assert sol.dq == pytest.approx(fd, abs=5e-8)


@pytest.mark.parametrize("pre, lam_a", [(1.2, 1.3), (1.2, 1.6), (2.0, 2.5), (2.0, 3.0)])
def test_profile_matches_cvodes(pre, lam_a):
    an = m.Annulus(GENT, RATIO)
    sol = an.solve_spectral(lam_a, pre)
    q, dq = an.shoot(lam_a, pre, pre)
    assert sol.q == pytest.approx(q, abs=STRETCH_TOL) and sol.dq == pytest.approx(dq, abs=1e-8)
    s = np.linspace(0.0, an.length, 9)
    np.testing.assert_allclose(sol.profile(s), an.profile(lam_a, q, s), rtol=0, atol=STRETCH_TOL)


def test_uniform_state_at_the_prestretch():
    sol = m.Annulus(GENT, RATIO).solve_spectral(2.0, 2.0)
    np.testing.assert_allclose(sol.profile(np.linspace(0, LENGTH, 5)), 2.0, atol=1e-12)


def test_other_material_agrees_with_shooting():
    mat = m.MooneyRivlin(xi1=0.4, xi2=0.1)
    an = m.Annulus(mat, 3.0)
    assert an.solve_spectral(1.8, 1.5).q == pytest.approx(an.shoot(1.8, 1.5, 1.5)[0], abs=1e-9)


def test_warning_when_the_estimate_exceeds_the_tolerance(monkeypatch):
    monkeypatch.setattr(spectral, "ORDERS", (10,))
    h = m.HybridMembrane(GENT, 2.0, ring_radius=61e-3)  # an annulus not solved before
    with pytest.warns(m.HybridAccuracyWarning, match="exceeds the collocation tolerance"):
        b = h.branch()
    assert b.stretch_error.max() > COLLOCATION_TOL
    with pytest.warns(m.HybridAccuracyWarning, match="HybridMembrane.profile"):
        h.profile(voltage=0.99 * b.fold.voltage)


def test_functions_are_shared_per_material():
    assert annulus_functions(m.Gent(Jm=138.8)) is annulus_functions(GENT)
    assert annulus_functions(m.Gent(Jm=100.0)) is not annulus_functions(GENT)


@pytest.mark.parametrize("mat", [GENT, m.NeoHookean(), m.MooneyRivlin(xi1=0.4, xi2=0.1)])
@pytest.mark.parametrize("lam1, lam2", [
    (2.0, 3.0), (8.4, 8.4), (9.0, 1.0), (-1.0, 2.0), (math.nan, 2.0), (1e200, 1.0),
    (1e-200, 1.0), (np.array([1.5, 9.0]), np.array([1.5, 9.0]))])
def test_fast_stretch_check_agrees_with_the_full_check(mat, lam1, lam2):
    try:
        mat.check_stretch(lam1, lam2)
        expected = None
    except ValueError as exc:
        expected = str(exc)
    if expected is None:
        check_stretches(mat, lam1, lam2)
    else:
        with pytest.raises(ValueError) as info:
            check_stretches(mat, lam1, lam2)
        assert str(info.value) == expected


@pytest.mark.parametrize("kwargs, match", [
    ({"orders": ()}, "orders must be a non-empty ascending tuple"),
    ({"orders": (3,)}, "orders must be a non-empty ascending tuple"),
    ({"orders": (32, 24)}, "orders must be a non-empty ascending tuple"),
    ({"orders": [24]}, "orders must be a non-empty ascending tuple"),
    ({"orders": (24.0,)}, "orders must be a non-empty ascending tuple"),
    ({"q0": -1.0}, "q0 must be"),
    ({"lam_a": math.nan}, "lam_a must be finite"),
    ({"lam_a": 9.0}, "lock-up"),
])
def test_solve_spectral_bad_input(kwargs, match):
    args = {"lam_a": 2.5, "prestretch": 2.0, **kwargs}
    with pytest.raises(ValueError, match=match):
        m.Annulus(GENT, RATIO).solve_spectral(**args)


@pytest.mark.parametrize("method", ["rk4", "", None, 1])
def test_method_is_checked(method):
    with pytest.raises(ValueError, match="method must be one of"):
        m.HybridMembrane(GENT, 2.0, method=method)


def test_branch_near_the_lockup_ends_where_the_reference_ends():
    mat = m.Gent(Jm=12.0)  # lock-up (equibiaxial stretch 2.74) reached inside the annulus
    b = m.HybridMembrane(mat, 2.0).branch()
    r = m.HybridMembrane(mat, 2.0, method="shooting").branch()
    np.testing.assert_allclose(b.stretch, r.stretch, rtol=0, atol=STRETCH_TOL)
    np.testing.assert_allclose(b.lam_r, r.lam_r, rtol=0, atol=STRETCH_TOL)


def test_query_next_to_the_fold_warns_about_the_amplification():
    fast, ref = m.HybridMembrane(GENT, 2.0), m.HybridMembrane(GENT, 2.0, method="shooting")
    b = fast.branch()
    assert b.fold.stretch < b.wrinkling.stretch  # pre-stretch 2: the branch ends at the fold
    v = b.fold.voltage * (1 - 1e-6)
    with pytest.warns(m.HybridAccuracyWarning, match="near the fold the voltage fixes"):
        p = fast.profile(voltage=v)
    assert p.stretch_error > COLLOCATION_TOL
    assert p.stretch == pytest.approx(ref.active_stretch(voltage=v), abs=10 * p.stretch_error)


def test_threads_sharing_an_annulus_give_the_serial_results():
    from concurrent.futures import ThreadPoolExecutor

    mat = m.Gent(Jm=100.0)  # an annulus no other test has solved
    volts = [1e3, 3e3, 5e3, 6e3]
    serial = [m.Annulus(mat, RATIO).solve_spectral(lam, 2.0).q for lam in (2.3, 2.6, 2.9)]
    h = m.HybridMembrane(mat, 2.0)
    with ThreadPoolExecutor(2) as pool:
        stretches = list(pool.map(lambda v: h.active_stretch(voltage=v), volts))
        qs = list(pool.map(lambda lam: h._annulus.solve_spectral(lam, 2.0).q, (2.3, 2.6, 2.9)))
    np.testing.assert_allclose(qs, serial, rtol=0, atol=1e-10)
    ref = m.HybridMembrane(mat, 2.0, method="shooting")
    np.testing.assert_allclose(stretches, [ref.active_stretch(voltage=v) for v in volts],
                               rtol=0, atol=STRETCH_TOL)


def test_solution_store_is_bounded(monkeypatch):
    import membrane.hybrid.bvp as bvp

    monkeypatch.setattr(bvp, "_MAX_STORED", 5)
    an = m.Annulus(GENT, RATIO)
    for k in range(12):
        an.solve_spectral(2.0 + 0.05 * k, 1.5 + 0.5 * (k % 2))
    assert sum(len(v) for v in an._solutions.values()) <= 6
    assert all(sorted(an._solutions[p]) == an._solution_keys[p] for p in an._solutions)
