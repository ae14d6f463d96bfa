"""Rigid tip body (gyrorotor.solid.rigid), sparse solver back ends, block eigen-solver."""

import numpy as np
import pytest

pytest.importorskip("skfem")

import scipy.sparse as sp  # noqa: E402

from gyrorotor.model.geometry import Cylinder, Material, Prism  # noqa: E402
from gyrorotor.model.sections import (  # noqa: E402
    CircularTube,
    Rectangle,
    RectangularTube,
)
from gyrorotor.solid.eigen import block_eigsh, m_orthonormal  # noqa: E402
from gyrorotor.solid.model import SolidModel  # noqa: E402
from gyrorotor.solid.rigid import RigidTip, moment_points  # noqa: E402
from gyrorotor.solid.solvers import available, factorize  # noqa: E402

AL = Material(68.9e9, 26e9, 2710.0)
ASYM = (RectangularTube(10e-3, 12.5e-3, 6e-3, 8.5e-3), 0.08, AL, Prism(10e-3, 15e-3, 20e-3, 2710.0))


@pytest.fixture(scope="module")
def pair():
    """Rigid and stiff-elastic (1e3) tip on the asymmetric system, 5 mm hex20."""
    return {tip: SolidModel.from_geometry(*ASYM, element_size=5e-3, element="hex20", tip=tip)
            for tip in ("rigid", "elastic")}


@pytest.mark.parametrize("body", [Prism(0.01, 0.02, 0.03, 2710.0), Cylinder(0.01, 0.02, 7800.0)])
def test_moment_points_reproduce_mass_centre_and_inertia(body):
    s, w = moment_points(body)
    assert w.sum() == pytest.approx(body.mass)
    c = w @ s / w.sum()
    assert c == pytest.approx([0.0, 0.0, body.length / 2], abs=1e-15)
    d = s - c
    J = np.einsum("k,ki,kj->ij", w, d, d)
    inertia = np.trace(J) * np.eye(3) - J
    assert np.diag(inertia) == pytest.approx(body.inertia, rel=1e-12)
    assert np.abs(inertia - np.diag(np.diag(inertia))).max() < 1e-12 * max(body.inertia)


def test_rigid_matrices_symmetry_and_rotation_about_e3():
    tip = RigidTip(Prism(0.01, 0.015, 0.02, 2710.0), 0.08)
    assert np.allclose(tip.M, tip.M.T) and np.allclose(tip.C, tip.C.T)
    assert np.allclose(tip.G, -tip.G.T)
    assert np.all(np.linalg.eigvalsh(tip.M) > 0)
    # a rigid rotation about E3 of the body alone: spin softening cancelled by Q
    assert tip.Q_body[2, 2] - tip.C[5, 5] == pytest.approx(0.0, abs=1e-14 * tip.C[5, 5])
    # the face-centre mass matrix carries the offset mass centre d = length / 2
    m = tip.M[0, 0]
    assert tip.M[0, 4] == pytest.approx(m * 0.005) and tip.M[1, 3] == pytest.approx(-m * 0.005)


def test_rigid_and_stiff_elastic_tip_agree_to_the_tip_flexibility(pair):
    """Measured (5 mm): frequencies at rest within 1.3e-5, critical speeds within 2e-7."""
    r, e = pair["rigid"], pair["elastic"]
    fr, fe = r.stationary_modes(8).frequencies, e.stationary_modes(8).frequencies
    assert fr == pytest.approx(fe, rel=3e-5)
    assert np.all(fr >= fe * (1 - 1e-9))  # a rigid tip is stiffer
    assert r.matrices.ndof < 0.85 * e.matrices.ndof
    cr, ce = r.critical_speeds(3), e.critical_speeds(3)
    assert cr == pytest.approx(ce, rel=1e-5)


def test_rigid_and_elastic_tip_agree_at_speed(pair):
    """Full eigenvalues at W = 30: the tip flexibility shows at 3e-5 (measured 2.6e-5)."""
    fr = pair["rigid"].full_eigenvalues(30.0, 6)
    fe = pair["elastic"].full_eigenvalues(30.0, 6)
    assert np.abs(fr - fe).max() / np.abs(fe).max() < 1e-4


@pytest.mark.parametrize("section,body", [
    (CircularTube(10e-3, 6e-3), Prism(10e-3, 15e-3, 20e-3, 2710.0)),
    (RectangularTube(10e-3, 12.5e-3, 6e-3, 8.5e-3), Cylinder(10e-3, 18e-3, 2710.0)),
])
def test_mixed_section_and_tip_body_with_a_rigid_tip(section, body):
    m = SolidModel.from_geometry(section, 0.08, AL, body, element_size=5e-3, element="hex20")
    s = m.stationary_modes(3)
    from gyrorotor.model.build import discretise

    lam = discretise(m.params, n=12).eigenvalues(0.0)  # the Galerkin beam of the same geometry
    gal = np.sort(lam.imag[lam.imag > 0])[:2]
    assert s.kinds[0].startswith("bending") and s.kinds[1].startswith("bending")
    # within a few per cent of the beam theory (Tables 4.1/4.2: 1 %); the 5 mm O-grid of the
    # circular tube is a coarse polygon, measured 3.5 % below the beam
    assert s.frequencies[:2] == pytest.approx(gal, rel=0.05)


@pytest.mark.parametrize("name", available())
def test_every_solver_back_end_gives_the_same_static_state(name):
    m = SolidModel.from_geometry(Rectangle(4e-3, 6e-3), 0.03, AL, Prism(4e-3, 8e-3, 8e-3, 2710.0),
                                 element_size=3e-3, element="hex20", solver=name)
    ref = SolidModel.from_geometry(Rectangle(4e-3, 6e-3), 0.03, AL, Prism(4e-3, 8e-3, 8e-3, 2710.0),
                                   element_size=3e-3, element="hex20", solver="superlu")
    assert m.matrices.solver == name
    u, u_ref = m.matrices.expand @ m.matrices.u0, ref.matrices.expand @ ref.matrices.u0
    assert np.linalg.norm(u - u_ref) <= 1e-9 * np.linalg.norm(u_ref)  # nodal displacements


@pytest.mark.parametrize("name", [n for n in available() if n != "cholmod"])
def test_indefinite_matrix_solves_and_is_not_given_to_cholmod(name):
    A = sp.diags([1.0, -2.0, 3.0]).tocsr() + sp.csr_matrix(np.full((3, 3), 0.1))
    fac = factorize(A, name, definite=False)
    assert fac.solve(A @ np.ones(3)) == pytest.approx(np.ones(3), rel=1e-12)
    if "cholmod" in available():
        with pytest.raises(ValueError, match="indefinite"):
            factorize(A, "cholmod", definite=False)


def test_auto_takes_superlu_for_small_systems():
    assert factorize(sp.identity(10, format="csr")).name == "superlu"


def test_unknown_solver_is_rejected():
    with pytest.raises(ValueError, match="solver"):
        factorize(sp.identity(2, format="csr"), "mumps")


def test_block_eigsh_matches_dense_generalised_eigenproblem():
    rng = np.random.default_rng(1)
    n = 120
    Q = np.linalg.qr(rng.standard_normal((n, n)))[0]
    K = sp.csr_matrix(Q @ np.diag(np.arange(1.0, n + 1.0)) @ Q.T)
    M = sp.csr_matrix(np.diag(rng.uniform(1.0, 2.0, n)))
    import scipy.linalg as sla

    ref = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True)[:6]
    lu = factorize(K, "superlu")
    vals, vecs, res = block_eigsh(K, M, lu.solve, 6)
    assert vals == pytest.approx(ref, rel=1e-10)
    assert res < 1e-7
    assert np.allclose(vecs.T @ (M @ vecs), np.eye(6), atol=1e-10)


def test_m_orthonormal_drops_dependent_directions_of_any_scale():
    M = sp.identity(4, format="csr")
    X = np.array([[1.0, 2e-9, 0.0], [0.0, 0.0, 1e-12], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    Q = m_orthonormal(np.column_stack([X, X[:, 0] * 3.0]), M)
    assert Q.shape[1] == 2  # the 1e-12 column is a direction, the parallel ones are dropped
