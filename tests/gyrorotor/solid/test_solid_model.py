"""3-D rotating-frame solid model (gyrorotor.solid): matrices, rigid rotation, reduction, modes."""

import math

import numpy as np
import pytest

pytest.importorskip("skfem")

from gyromembrane.units import hz, rpm  # noqa: E402
from gyrorotor.model.geometry import Cylinder, Material, Prism  # noqa: E402
from gyrorotor.model.sections import (  # noqa: E402
    Circle,
    CircularTube,
    Rectangle,
    RectangularTube,
)
from gyrorotor.solid.assembly import RegionMaterial, assemble  # noqa: E402
from gyrorotor.solid.mesh import build_mesh  # noqa: E402
from gyrorotor.solid.model import SolidModel  # noqa: E402

AL = Material(68.9e9, 26e9, 2710.0)  # Table 2.1 (ERRATA): nu = 0.325
ASYM = (RectangularTube(10e-3, 12.5e-3, 6e-3, 8.5e-3), 0.08, AL, Prism(10e-3, 15e-3, 20e-3, 2710.0))


@pytest.fixture(scope="module")
def coarse():
    """Asymmetric Table 2.1 system, 5 mm serendipity elements, rigid tip (fast)."""
    return SolidModel.from_geometry(*ASYM, element_size=5e-3, element="hex20")


def test_poisson_ratio_from_E_and_G():
    assert AL.nu == pytest.approx(0.325, abs=1e-12)


@pytest.mark.parametrize("kind", ["hex20", pytest.param("hex27", marks=pytest.mark.slow)])
def test_vectorised_assembly_equals_the_forms(kind):
    mesh = build_mesh(Rectangle(2e-3, 3e-3), 2e-3, Prism(1e-3, 4e-3, 4e-3, 5000.0), 1e-3)
    beam, tip = RegionMaterial(68.9e9, 0.325, 2710.0), RegionMaterial(68.9e12, 0.325, 5000.0)
    a = assemble(mesh, beam, tip, kind=kind)
    b = assemble(mesh, beam, tip, kind=kind, engine="forms")
    for name in ("M", "K", "G", "C", "K_sigma", "K_shear"):
        A, B = getattr(a, name), getattr(b, name)
        assert abs(A - B).max() <= 1e-11 * abs(B).max(), name
    assert np.allclose(a.f, b.f, rtol=0, atol=1e-13 * abs(b.f).max())


def test_symmetry_and_skewness(coarse):
    m = coarse.matrices
    for name in ("M", "K", "C", "K_sigma", "K_shear"):
        A = getattr(m, name)
        assert abs(A - A.T).max() <= 1e-12 * abs(A).max(), name
    assert abs(m.G + m.G.T).max() <= 1e-14 * abs(m.G).max()


@pytest.mark.parametrize("speed", [0.5, 3.0, 40.0])
def test_rigid_rotation_about_e3_has_zero_total_stiffness(speed):
    """Free body: r = e3 x x costs no energy, r^T (K + W^2 (K_sigma - C)) r = 0."""
    mesh = build_mesh(RectangularTube(6e-3, 8e-3, 3e-3, 4e-3), 0.02,
                      Prism(4e-3, 10e-3, 12e-3, 2710.0), 2e-3)
    beam, tip = RegionMaterial(68.9e9, 0.325, 2710.0), RegionMaterial(68.9e12, 0.325, 2710.0)
    mats = assemble(mesh, beam, tip, kind="hex20")
    # the static state of the *free* body: self-equilibrated load, 3-2-1 supports
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    from gyrorotor.solid import assembly

    skmesh = mesh.to_skfem()
    whole, _, terms, f = assembly._vectorised(skmesh, mesh, [beam, tip], "hex20", 4)
    pts = np.asarray(whole.doflocs)
    K = terms["K"].tocsr()
    n = K.shape[0]
    i0 = int(np.argmin(np.linalg.norm(pts.T - [0, 0, 0], axis=1)))
    i1 = int(np.argmin(np.linalg.norm(pts.T - [0, 0, 0.02], axis=1)))
    i2 = int(np.argmin(np.linalg.norm(pts.T - [3e-3, 0, 0], axis=1)))
    fixed = [3 * i0, 3 * i0 + 1, 3 * i0 + 2, 3 * i1, 3 * i1 + 1, 3 * i2 + 1]
    free = np.setdiff1d(np.arange(n), fixed)
    u0 = np.zeros(n)
    u0[free] = spla.spsolve(K[free][:, free].tocsc(), f[free])
    Ks = assembly._stress_stiffness(
        [(b, m) for b, m in _region_bases(skmesh, mesh, [beam, tip])], u0, whole.N)
    r = np.zeros((whole.N, 3))
    r[:, 0], r[:, 1] = -pts[1], pts[0]
    r = r.ravel()
    W2 = (speed * 1000.0) ** 2  # rad/s
    soft = r @ (terms["C"] @ r)
    assert abs(r @ (K @ r)) <= 1e-12 * abs(K).max() * (r @ r)  # rigid: no strain
    total = W2 * (r @ (Ks @ r) - soft)  # stress stiffness cancels the spin softening
    assert abs(total) <= 1e-9 * W2 * soft
    assert abs(W2 * soft) > 1e6 * abs(total)  # without K_sigma: -W^2 r^T C r
    assert mats.ndof > 0 and sp.issparse(Ks)


def _region_bases(skmesh, mesh, materials):
    from skfem import Basis, ElementHexS2

    whole = Basis(skmesh, ElementHexS2(), intorder=4)
    for r, mat in enumerate(materials):
        cells = np.nonzero(mesh.region == r)[0]
        yield Basis(skmesh, ElementHexS2(), intorder=4, elements=cells, dofs=whole.dofs), mat


def test_torsion_has_no_spurious_critical_speed(coarse):
    """Without K_sigma the torsional mode would vanish at its own frequency (about 11.3)."""
    modes = coarse.stationary_modes(4)
    torsion = modes.frequencies[modes.kinds.index("torsion")]
    crit = coarse.critical_speeds(6, modes=30)
    assert np.min(np.abs(crit - torsion)) > 0.5


def test_kinds_of_the_asymmetric_system(coarse):
    # Table 4.2 order: bending, bending, torsion, bending, bending, axial, bending, bending
    assert coarse.stationary_modes(8).kinds == (
        "bending-1", "bending-2", "torsion", "bending-1", "bending-2", "axial",
        "bending-1", "bending-2")


def test_frequencies_ascending_and_hz(coarse):
    s = coarse.stationary_modes(6)
    assert np.all(np.diff(s.frequencies_hz) > 0)
    assert s.frequencies_hz == pytest.approx(s.frequencies * coarse.frequency_scale / 2 / np.pi)


@pytest.mark.parametrize("speed", [0.0, 10.0, 30.0])
def test_reduced_matches_full_quadratic_eigenproblem(coarse, speed):
    """Issue 15: first ten eigenvalues within 1e-6 at three speeds including W = 30."""
    assert coarse.reduction_error([speed], count=10) < 1e-6


def test_second_krylov_block_is_what_reaches_1e_6_at_high_speed(coarse):
    """First-order static corrections alone stay above 1e-6 at W = 30 (about 2e-6 here)."""
    assert coarse.reduced(30, second=0).ndof < coarse.reduced(30).ndof
    red = coarse.reduced(30, second=0)
    import scipy.linalg as sla

    full = coarse.full_eigenvalues(30.0, 10)
    lam = sla.eigvals(red.state_matrix(30.0))
    assert max(np.min(np.abs(lam - z)) / abs(z) for z in full) > 1e-6


@pytest.mark.parametrize("kwargs", [{"corrections": 31}, {"corrections": -1},
                                    {"second": 31}, {"corrections": 5, "second": 6},
                                    {"corrections": 2.5}])
def test_bad_reduction_arguments(coarse, kwargs):
    with pytest.raises(ValueError):
        coarse.reduced(30, **kwargs)


def test_speed_units(coarse):
    s = coarse.frequency_scale
    assert coarse.speed(rpm(60 * s / (2 * math.pi))) == pytest.approx(1.0)
    assert coarse.speed(hz(s / (2 * math.pi))) == pytest.approx(1.0)
    assert coarse.speed(1.5) == 1.5


def test_campbell_tracks_divergence_of_the_first_pair(coarse):
    c = coarse.campbell(np.linspace(0.0, 3.0, 13), count=2, modes=20)
    crit = coarse.critical_speeds(2, modes=20)
    assert len(c.sweep.divergence) == 1
    lo, hi = c.sweep.divergence[0]
    assert lo == pytest.approx(crit[0], abs=1e-5) and hi == pytest.approx(crit[1], abs=1e-5)
    assert c.kinds == ("bending-1", "bending-2")


@pytest.mark.parametrize("section,body", [
    (Circle(6e-3), None), (CircularTube(8e-3, 4e-3), Cylinder(4e-3, 12e-3, 2710.0)),
    (Rectangle(4e-3, 6e-3), Prism(4e-3, 8e-3, 8e-3, 2710.0)),
])
def test_every_section_meshes_with_positive_volume(section, body):
    mesh = build_mesh(section, 0.03, body, 3e-3)
    from skfem import Basis, ElementHex1

    vol = Basis(mesh.to_skfem(), ElementHex1()).dx.sum(axis=1)
    assert vol[mesh.region == 0].sum() == pytest.approx(section.area * 0.03, rel=0.05)  # polygon


@pytest.mark.slow
def test_slender_circular_beam_approaches_euler_bernoulli():
    """Clamped-free EB beam: omega_n = (beta L)^2 sqrt(E I / (rho A L^4)), same mesh A and I."""
    L, d = 0.2, 4e-3
    m = SolidModel.from_geometry(Circle(d), L, AL, element_size=2.5e-3, element="hex20")
    s = m.stationary_modes(4)
    # section properties of the polygonal mesh section
    from skfem import Basis, ElementHex1

    b = Basis(m.mesh.to_skfem(), ElementHex1())
    x = b.global_coordinates().value
    A = b.dx.sum() / L
    I = np.sum(x[0] ** 2 * b.dx) / L
    scale = math.sqrt(AL.E * I / (AL.density * A * L**4))
    bl = np.array([1.8751041, 1.8751041, 4.6940911, 4.6940911])
    # slenderness 50: shear and rotary inertia lower the second pair by about 0.2 %
    assert s.frequencies * m.frequency_scale / scale == pytest.approx(bl**2, rel=4e-3)


@pytest.mark.parametrize("kwargs,error", [
    ({"element_size": 0.0}, ValueError), ({"element_size": 1.0}, ValueError),
    ({"element_size": "1"}, TypeError), ({"order": 1}, ValueError),
    ({"element": "hex8"}, ValueError), ({"tip_stiffness": 0.5}, ValueError),
    ({"tip": "soft"}, ValueError), ({"solver": "mumps"}, ValueError),
])
def test_bad_input(kwargs, error):
    args = dict(element_size=5e-3) | kwargs
    with pytest.raises(error):
        SolidModel.from_geometry(Rectangle(4e-3, 4e-3), 0.04, AL, **args)


def test_mismatched_tip_body_is_rejected_by_the_conforming_mesh():
    with pytest.raises(ValueError, match="Cylinder"):
        build_mesh(Circle(4e-3), 0.04, Prism(4e-3, 8e-3, 8e-3, 2710.0), 2e-3)
    with pytest.raises(ValueError, match="Cylinder"):
        SolidModel.from_geometry(Circle(4e-3), 0.04, AL, Prism(4e-3, 8e-3, 8e-3, 2710.0),
                                 element_size=4e-3, tip="elastic")


def test_bad_count(coarse):
    with pytest.raises(ValueError):
        coarse.stationary_modes(0)
    with pytest.raises(TypeError):
        coarse.stationary_modes(2.5)


@pytest.mark.parametrize(("call", "match"), [
    (lambda m: m.critical_speeds(0), "count=0"),
    (lambda m: m.critical_speeds(2, modes=0), "modes=0"),
    (lambda m: m.campbell([0.0, np.nan], 4), "speeds must be finite"),
    (lambda m: m.campbell([0.0, 1.0], 0), "branches=0"),
    (lambda m: m.full_eigenvalues(np.inf, 4), "speed must be finite"),
    (lambda m: m.full_eigenvalues(1.0, 0), "count=0"),
    (lambda m: m.reduction_error([np.nan]), "speeds must be finite"),
    (lambda m: m.reduction_error([1.0], count=0), "count=0"),
    (lambda m: m.stationary_modes(0), "count=0"),
])
def test_analyses_reject_bad_input_by_name(coarse, call, match):
    with pytest.raises(ValueError, match=match):
        call(coarse)
