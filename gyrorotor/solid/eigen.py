"""Lowest modes of ``K x = lambda M x`` by block shift-invert Krylov with Rayleigh-Ritz.

A sparse direct solve with many right-hand sides costs far less per column
than one solve per column (at the 1 mm mesh PARDISO takes about 0.2 s per
column in a block of 40 against 0.7-1.2 s for a single one), while ARPACK's
Lanczos (``eigsh``) asks for one column at a time.  Here the subspace grows by
blocks ``K^-1 M X``, M-orthonormalised twice against the basis, and the
Ritz pairs are accepted when every wanted residual
``|K x - lambda M x| / |K x|`` is below ``tol``.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

__all__ = ["block_eigsh", "dense_single_thread", "m_orthonormal"]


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


def block_eigsh(K: sp.spmatrix, M: sp.spmatrix, solve: Callable[[np.ndarray], np.ndarray],
                count: int, tol: float = 1e-7, block: int | None = None,
                maxiter: int = 12) -> tuple[np.ndarray, np.ndarray, float]:
    """The ``count`` smallest eigenpairs of ``K x = lambda M x`` (K, M SPD).

    Parameters
    ----------
    K, M : sparse matrix
        Stiffness and mass.
    solve : callable
        ``K^-1 B`` for a block B (n, k).
    count : int
        Eigenpairs wanted.
    tol : float
        Largest relative residual ``|K x - lambda M x| / |K x|`` accepted.
    block : int, optional
        Columns added per step (default ``2 count``, at least ``count + 8``).
    maxiter : int
        Largest number of block steps.

    Returns
    -------
    (ndarray, ndarray, float)
        Ascending eigenvalues, M-orthonormal vectors (n, count) and the largest
        residual reached.

    Examples
    --------
    >>> import scipy.sparse.linalg as spla
    >>> K = sp.diags(np.arange(1.0, 201.0)).tocsc()
    >>> lu = spla.splu(K)
    >>> vals, vecs, res = block_eigsh(K, sp.identity(200), lu.solve, 4)
    >>> np.round(vals, 8).tolist(), bool(res < 1e-7)
    ([1.0, 2.0, 3.0, 4.0], True)
    """
    with dense_single_thread():
        return _block_eigsh(K, M, solve, count, tol, block, maxiter)


def _block_eigsh(K, M, solve, count, tol, block, maxiter):
    n = K.shape[0]
    p = min(block or count + max(8, count), n)
    rng = np.random.default_rng(12345)
    last = m_orthonormal(solve(M @ rng.standard_normal((n, p))), M)
    basis = last
    res = np.inf
    for _ in range(maxiter):
        KB = K @ basis
        vals, vecs = sla.eigh(basis.T @ KB, basis.T @ (M @ basis))
        x, kx = basis @ vecs[:, :count], KB @ vecs[:, :count]
        r = kx - (M @ x) * vals[:count]
        res = float(np.max(np.linalg.norm(r, axis=0) / np.linalg.norm(kx, axis=0)))
        if res < tol or basis.shape[1] + p > n:
            break
        last = m_orthonormal(solve(M @ last), M, basis)
        if last.shape[1] == 0:
            break
        basis = np.hstack([basis, last])
    return vals[:count], x, res
