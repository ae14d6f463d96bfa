"""Lowest modes of ``K x = lambda M x`` by block shift-invert Krylov with Rayleigh-Ritz.

A sparse direct solve with many right-hand sides costs far less per column
than one solve per column (PARDISO's solve phase with a block of 12 columns,
1 mm asymmetric system: see ``benchmarks/bench_solid.py``), while ARPACK's
Lanczos (``eigsh``) asks for one column at a time.  Here the subspace grows by
blocks ``K^-1 M V_j``, M-orthonormalised twice against the basis, the
Rayleigh-Ritz step reuses those blocks (no product with K until the end), and
the iteration stops when every wanted Krylov residual is below ``tol``.  The
result is the Rayleigh-Ritz pairs of the smoothed Ritz vectors ``S x / theta``
(in the range of K^-1, so their residual in K is the Krylov residual).

From a random start a block Krylov space of degree d needs about as many
steps as a single-vector one of the same degree, so it needs more columns in
all than ARPACK (1 mm, symmetric system, 8 modes: 5-6 blocks of 10-12 against
26-33 single solves) and is no faster.  From a **start block** that already
approximates the wanted modes (``start=``: a coarse model's modes interpolated,
:mod:`gyrorotor.solid.coarse`) it converges in 3 blocks at 1 mm
(22 columns each) and takes 8-10 s against ARPACK's 12-18 s (``benchmarks/bench_solid.py``),
which is how :meth:`gyrorotor.solid.model.SolidModel.stationary_modes` uses it
above ``BLOCK_MIN`` unknowns.
"""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Callable, Iterator

import numpy as np
import scipy.linalg
import scipy.sparse as sp

__all__ = ["ConvergenceWarning", "block_eigsh", "dense_single_thread", "m_orthonormal"]


@contextlib.contextmanager
def dense_single_thread() -> Iterator[None]:
    """One OpenBLAS thread for the tall-skinny dense products (MKL, i.e. PARDISO, keeps its own).

    On this shared 2-core machine a multi-threaded OpenBLAS made the block
    orthonormalisation 3.5 times slower (measured).

    Examples
    --------
    >>> with dense_single_thread():
    ...     pass
    """
    import threading

    from gyrorotor._blas import _controller

    ctl = _controller()
    if ctl is None or threading.active_count() != 1:
        yield
        return
    with ctl.limit(limits={"openblas": 1}):
        yield


def m_orthonormal(X: np.ndarray, M: sp.spmatrix, basis: np.ndarray | None = None,
                  drop: float = 1e-12) -> np.ndarray:
    """M-orthonormal columns spanning X (minus ``basis``), dependent directions dropped.

    Parameters
    ----------
    X : ndarray (n, k)
        Columns to orthonormalise.
    M : sparse matrix
        SPD inner product.
    basis : ndarray (n, j), optional
        M-orthonormal columns to project out first (twice, for round-off).
    drop : float
        Relative eigenvalue of the Gram matrix below which a direction is
        dependent.

    Returns
    -------
    ndarray (n, r), r <= k

    Examples
    --------
    >>> M = sp.identity(3, format="csr")
    >>> Q = m_orthonormal(np.array([[1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]), M)
    >>> np.allclose(Q.T @ Q, np.eye(2))
    True
    """
    X = np.array(X, dtype=float)
    for _ in range(2 if basis is not None else 0):
        X -= basis @ (basis.T @ (M @ X))
    norms = np.sqrt(np.maximum(np.einsum("ij,ij->j", X, M @ X), 0.0))
    X = X[:, norms > 0] / norms[norms > 0]  # unit columns: the drop test is scale-free
    for _ in range(2):
        g = X.T @ (M @ X)
        ev, Q = np.linalg.eigh(0.5 * (g + g.T))
        keep = ev > drop * max(ev.max(), 0.0)
        if not np.any(keep):
            return X[:, :0]
        X = X @ (Q[:, keep] / np.sqrt(ev[keep]))
        if basis is not None:
            X -= basis @ (basis.T @ (M @ X))
    return X


class ConvergenceWarning(UserWarning):
    """:func:`block_eigsh` stopped before every wanted residual was below its tolerance."""


def block_eigsh(K: sp.spmatrix, M: sp.spmatrix, solve: Callable[[np.ndarray], np.ndarray],
                count: int, tol: float = 1e-9, block: int | None = None,
                maxiter: int = 12, start: np.ndarray | None = None,
                guard: int = 2) -> tuple[np.ndarray, np.ndarray, float]:
    """The ``count`` smallest eigenpairs of ``K x = lambda M x`` (K, M SPD).

    Block shift-invert Krylov at the shift 0: the basis V grows by blocks
    ``S V_j`` of the operator ``S = K^-1 M`` (self-adjoint in the M inner
    product), each M-orthonormalised twice against V, and the Rayleigh-Ritz
    step uses ``T = V^T M S V`` from the blocks already computed, so K is
    applied only once, to the final Ritz vectors.  Each step is one call of
    ``solve`` with ``block`` columns.

    Parameters
    ----------
    K, M : sparse matrix
        Stiffness and mass.
    solve : callable
        ``K^-1 B`` for a block B (n, k).
    count : int
        Eigenpairs wanted.
    tol : float
        Largest relative residual ``|S x - x / lambda|_M lambda`` of the
        wanted Ritz pairs at which the iteration stops.
    block : int, optional
        Columns per step (default ``count + max(4, count // 2)``).
    maxiter : int
        Largest number of block steps.
    start : ndarray (n, k), optional
        Start block approximating the wanted eigenvectors (k >= count; e.g. a
        coarse model's modes, :mod:`gyrorotor.solid.coarse`), used instead of
        ``K^-1 M R`` for a random R; ``block`` is then ``k + guard``.
    guard : int
        Random columns appended to ``start`` (>= 0), so that a direction the
        start misses (a symmetry class, the second copy of a double mode) is
        still found.

    Returns
    -------
    (ndarray, ndarray, float)
        Ascending eigenvalues, M-orthonormal vectors (n, count) and the largest
        relative residual ``|K x - lambda M x| / |K x|`` of the result
        (a :class:`ConvergenceWarning` if the Krylov residual missed ``tol``).

    Examples
    --------
    >>> import scipy.sparse.linalg as spla
    >>> K = sp.diags(np.arange(1.0, 201.0)).tocsc()
    >>> lu = spla.splu(K)
    >>> vals, vecs, res = block_eigsh(K, sp.identity(200), lu.solve, 4)
    >>> np.round(vals, 8).tolist(), bool(res < 1e-7)
    ([1.0, 2.0, 3.0, 4.0], True)
    """
    n = K.shape[0]
    if isinstance(count, bool) or not isinstance(count, int | np.integer) or not 1 <= count < n:
        raise ValueError(f"count={count!r} is invalid: must be an int in [1, {n - 1}]")
    if not (isinstance(tol, float | int) and tol > 0):
        raise ValueError(f"tol={tol!r} is invalid: must be > 0")
    if isinstance(maxiter, bool) or not isinstance(maxiter, int | np.integer) or maxiter < 1:
        raise ValueError(f"maxiter={maxiter!r} is invalid: must be an int >= 1")
    if start is not None:
        start = np.asarray(start, dtype=float)
        if start.ndim != 2 or start.shape[0] != n or start.shape[1] < count:
            raise ValueError(f"start must have shape ({n}, k) with k >= count = {count}, got "
                             f"{start.shape}")
        if isinstance(guard, bool) or not isinstance(guard, int | np.integer) or guard < 0:
            raise ValueError(f"guard={guard!r} is invalid: must be an int >= 0")
        p = min(start.shape[1] + guard, n)
    else:
        p = min(block or count + max(4, count // 2), n)
    if p < count:
        raise ValueError(f"block={block!r} is invalid: must be >= count = {count}")
    with dense_single_thread():
        x, krylov = _block_krylov(M, solve, count, tol, p, maxiter, n, start)
        # Rayleigh-Ritz on the smoothed Ritz vectors S x / theta (in the range of K^-1, so their
        # residual in K is the Krylov residual; the Ritz vectors V y themselves carry the rough
        # part of the start block, which K amplifies): M-orthonormal, ascending
        kx, mx = K @ x, M @ x
        vals, Z = scipy.linalg.eigh(0.5 * (x.T @ kx + kx.T @ x), 0.5 * (x.T @ mx + mx.T @ x))
        x, kx, mx = x @ Z, kx @ Z, mx @ Z
        r = kx - mx * vals
        true = float(np.max(np.linalg.norm(r, axis=0) / np.linalg.norm(kx, axis=0)))
    if krylov > tol:
        warnings.warn(f"block_eigsh: residual {krylov:.1e} > tol = {tol:.1e} after "
                      f"{maxiter} steps", ConvergenceWarning, stacklevel=2)
    return vals, x, true


def _orthonormalise(X, MX_of, V, MV):
    """M-orthonormal columns of X against the M-orthonormal V (MV = M V): two passes."""
    for _ in range(2):
        if V is not None:
            X = X - V @ (MV.T @ X)
    MX = MX_of(X)
    for _ in range(2):  # Gram-eigh twice: the first pass leaves round-off of order cond(X)
        g = X.T @ MX
        ev, Q = np.linalg.eigh(0.5 * (g + g.T))
        keep = ev > 1e-13 * max(ev.max(), 0.0)
        Q = Q[:, keep] / np.sqrt(ev[keep])
        X, MX = X @ Q, MX @ Q
    return X, MX


def _block_krylov(M, solve, count, tol, p, maxiter, n, start=None):
    rng = np.random.default_rng(12345)
    if start is None:
        V0 = solve(M @ rng.standard_normal((n, p)))
    else:  # the start block and `guard` raw random columns (smoothed by the first step)
        V0 = np.column_stack([start, rng.standard_normal((n, p - start.shape[1]))])
    V, MV = _orthonormalise(V0, lambda X: M @ X, None, None)
    W = np.empty((n, 0))
    res = np.inf
    for _ in range(maxiter):
        last = W.shape[1]
        W = np.hstack([W, solve(MV[:, last:])])  # S V_j for the newest block V_j
        m = W.shape[1]
        T = MV[:, :m].T @ W
        theta, Y = np.linalg.eigh(0.5 * (T + T.T))
        theta, Y = theta[::-1][:count], Y[:, ::-1][:, :count]
        sx = W @ Y
        x = V[:, :m] @ Y
        r = sx - x * theta
        res = float(np.max(np.sqrt(np.einsum("ij,ij->j", r, M @ r)) / theta))
        if res < tol or m + p > n:
            break
        new, Mnew = _orthonormalise(W[:, last:], lambda X: M @ X, V, MV)
        if new.shape[1] == 0:
            break
        V, MV = np.hstack([V, new]), np.hstack([MV, Mnew])
    return sx / theta, res
