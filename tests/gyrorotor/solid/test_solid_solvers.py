"""Sparse factorisations of gyrorotor.solid.solvers: PARDISO's direct block solve and its
fallbacks, MKL threads, the block eigen-solver's convergence report."""

import os

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from gyrorotor.solid import solvers
from gyrorotor.solid.eigen import ConvergenceWarning, block_eigsh
from gyrorotor.solid.solvers import available, factorize, mkl_threads

PARDISO = pytest.mark.skipif("pardiso" not in available(), reason="pypardiso not importable")


def _spd(n=60, seed=3):
    """A sparse SPD matrix with a 2-D Laplacian-like pattern and unequal entries."""
    rng = np.random.default_rng(seed)
    A = sp.random(n, n, density=0.08, random_state=rng)
    A = A + A.T + sp.diags(np.full(n, 4.0 + n * 0.2))
    return sp.csr_matrix(A)


@PARDISO
@pytest.mark.parametrize("shape", [(60,), (60, 1), (60, 5)])
def test_pardiso_direct_block_solve_matches_scipy(shape):
    A = _spd()
    b = np.random.default_rng(0).standard_normal(shape)
    fac = factorize(A, "pardiso", refine=False)
    assert fac.direct  # the installed pypardiso has the solve-phase internals
    x = fac.solve(b)
    assert x.shape == b.shape
    ref = spla.spsolve(A.tocsc(), b)
    assert np.allclose(x.reshape(ref.shape), ref, rtol=1e-12, atol=1e-14)


@PARDISO
def test_pardiso_without_internals_falls_back_to_the_public_solve(monkeypatch):
    monkeypatch.setattr(solvers, "_pardiso_direct", lambda solver: False)
    A = _spd()
    b = np.random.default_rng(1).standard_normal((60, 3))
    fac = factorize(A, "pardiso", refine=False)
    assert not fac.direct
    assert np.allclose(fac.solve(b), spla.spsolve(A.tocsc(), b), rtol=1e-12, atol=1e-14)


@PARDISO
def test_pardiso_indefinite_direct_solve():
    A = sp.diags([1.0, -2.0, 3.0, -4.0]).tocsr() + sp.csr_matrix(np.full((4, 4), 0.1))
    fac = factorize(A, "pardiso", definite=False)
    assert fac.direct
    assert fac.solve(A @ np.ones((4, 2))) == pytest.approx(np.ones((4, 2)), rel=1e-12)


def test_direct_flag_needs_both_internals():
    class Public:
        def solve(self, A, b):
            return b

    class Internal(Public):
        def set_phase(self, phase):
            pass

        def _call_pardiso(self, A, b):
            return b

    assert not solvers._pardiso_direct(Public())
    assert solvers._pardiso_direct(Internal())


@PARDISO
def test_mkl_threads_are_set_inside_the_block_and_restored():
    import pypardiso

    lib = pypardiso.PyPardisoSolver().libmkl
    before = lib.mkl_get_max_threads()
    with mkl_threads(lib, 1):
        assert lib.mkl_get_max_threads() == 1
    assert lib.mkl_get_max_threads() == before


def test_mkl_threads_without_the_library_or_a_count_changes_nothing():
    with mkl_threads(None, 2), mkl_threads(object(), None):
        pass


@pytest.mark.parametrize("threads", [0, -1, 1.5, True, "2"])
def test_bad_thread_count_is_rejected(threads):
    with pytest.raises(ValueError, match="threads"):
        factorize(sp.identity(3, format="csr"), "superlu", threads=threads)


def test_block_eigsh_reports_its_residual_and_warns_when_not_converged():
    n = 300
    K = sp.diags(np.linspace(1.0, 2.0, n) ** 2).tocsc()  # clustered: slow convergence
    lu = spla.splu(K)
    with pytest.warns(ConvergenceWarning, match="residual"):
        _, _, res = block_eigsh(K, sp.identity(n), lu.solve, 6, tol=1e-12, block=6, maxiter=1)
    assert res > 1e-6
    K = sp.diags(np.arange(1.0, n + 1.0)).tocsc()  # well separated: converges
    vals, _, res = block_eigsh(K, sp.identity(n), spla.splu(K).solve, 3, tol=1e-10)
    assert res < 1e-8 and vals == pytest.approx([1.0, 2.0, 3.0], rel=1e-12)


@pytest.mark.parametrize("kwargs, match", [({"count": 0}, "count"), ({"count": 300}, "count"),
                                           ({"tol": 0.0}, "tol"), ({"block": 2}, "block")])
def test_block_eigsh_bad_input(kwargs, match):
    n = 300
    K = sp.identity(n, format="csc")
    args = {"count": 3, **kwargs}
    with pytest.raises(ValueError, match=match):
        block_eigsh(K, K, spla.splu(K).solve, **args)


@PARDISO
def test_pardiso_runs_with_its_defaults_and_variable_blocks():
    A = sp.kron(_spd(30), np.array([[2.0, 0.5, 0.0], [0.5, 2.0, 0.1], [0.0, 0.1, 1.0]]),
                format="csr")  # nodal 3 x 3 blocks, as in the solid model
    fac = factorize(A, "pardiso", refine=False)
    assert fac.vbsr and fac._pardiso.iparm[36] == -solvers.VBSR and fac._pardiso.iparm[0] == 1
    b = np.random.default_rng(2).standard_normal((90, 2))
    assert np.allclose(fac.solve(b), spla.spsolve(A.tocsc(), b), rtol=1e-12, atol=1e-14)


def test_vbsr_is_skipped_without_pardisoinit():
    class Bare:
        libmkl = None
        iparm = np.zeros(64, dtype=np.int32)
        pt = np.zeros(64, dtype=np.int64)

    assert not solvers._pardiso_vbsr(Bare(), 2)
    assert not Bare.iparm.any()


@pytest.mark.parametrize("B", [np.eye(3), np.diag([1.0, 1.0, 0.0]),
                               np.array([[0.0, -2.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 0.0]])])
def test_pattern_kron_equals_scipy_kron(B):
    from gyrorotor.solid.assembly import _Pattern

    rng = np.random.default_rng(0)
    p = _Pattern([rng.integers(0, 50, size=(8, 30)), rng.integers(0, 50, size=(8, 5))], 50)
    v = rng.standard_normal(p.nnz)
    S = sp.csr_matrix((v, p.indices, p.indptr), shape=(50, 50))
    A = p.kron(v, B)
    A.check_format(full_check=True)
    assert A.has_sorted_indices and abs(A - sp.kron(S, B)).max() == 0.0
    assert A.nnz == sp.kron(S, B).count_nonzero()


def test_pattern_kron_rejects_a_full_row():
    from gyrorotor.solid.assembly import _Pattern

    p = _Pattern([np.array([[0, 1], [1, 2]])], 3)
    with pytest.raises(ValueError, match="one nonzero per row"):
        p.kron(np.ones(p.nnz), np.ones((3, 3)))


@pytest.mark.parametrize("load, cores, expected", [(0.2, 2, 2), (1.4, 2, 2), (1.6, 2, 1),
                                                   (3.0, 2, 1), (0.0, 1, 1), (2.0, 4, 4)])
def test_default_threads_use_every_core_only_on_an_idle_machine(monkeypatch, load, cores,
                                                                expected):
    monkeypatch.delenv("MKL_NUM_THREADS", raising=False)
    monkeypatch.setattr(solvers.os, "getloadavg", lambda: (load, load, load))
    monkeypatch.setattr(solvers, "_cores", lambda: cores)
    assert solvers.default_threads() == expected
    assert factorize(sp.identity(3, format="csr"), "superlu").threads == expected


def test_stationary_modes_report_their_residuals():
    pytest.importorskip("skfem")
    from gyrorotor.model.geometry import Material
    from gyrorotor.model.sections import Rectangle
    from gyrorotor.solid.model import MODE_TOL, SolidModel

    m = SolidModel.from_geometry(Rectangle(4e-3, 6e-3), 0.04, Material(70e9, 26.3e9, 2700.0),
                                 element_size=4e-3)
    modes = m.stationary_modes(5)
    assert modes.residuals.shape == (5,)
    assert np.all(modes.residuals > 0) and np.all(modes.residuals < 10 * MODE_TOL)
    K, M, x = m.matrices.K, m.matrices.M, modes.shapes[:, 0]
    lam = (modes.frequencies_hz[0] * 2 * np.pi) ** 2
    assert np.linalg.norm(K @ x - lam * (M @ x)) / np.linalg.norm(K @ x) == pytest.approx(
        modes.residuals[0], rel=1e-3, abs=1e-13)


def test_mkl_num_threads_is_respected(monkeypatch):
    monkeypatch.setattr(solvers.os, "getloadavg", lambda: (0.0, 0.0, 0.0))
    monkeypatch.setattr(solvers, "_cores", lambda: 2)
    monkeypatch.setenv("MKL_NUM_THREADS", "1")
    assert solvers.default_threads() == 1


@pytest.mark.parametrize("name", solvers.available())
@pytest.mark.parametrize("shape", [(3,), (8, 2), (6, 1, 1)])
def test_a_right_hand_side_of_the_wrong_shape_is_refused(name, shape):
    # the direct PARDISO call skips pypardiso's checks: it read out of bounds before
    fac = factorize(sp.identity(6, format="csr") * 2.0, name)
    with pytest.raises(ValueError, match="b has shape"):
        fac.solve(np.ones(shape))


def test_the_mkl_library_variable_does_not_outlive_the_solver():
    pytest.importorskip("pypardiso")
    before = os.environ.get("PYPARDISO_MKL_RT")
    for _ in range(2):
        factorize(sp.identity(30000, format="csr") * 2.0, "pardiso")
    assert os.environ.get("PYPARDISO_MKL_RT") == before
