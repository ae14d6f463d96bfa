"""A few eigenvalues near a shift, without the full spectrum (private helper of the sweeps).

The refinements of a sweep (a coalescence, a crossing, a veering minimum) ask
about two branches at a time, yet a full eigen-solve of the ``2n x 2n`` state
matrix costs about 25 (2n)^3 flops.  :func:`cluster` computes only the ``k``
eigenvalues nearest a complex shift ``s``, by subspace iteration with
``(A - s I)^-1``.  The inverse needs one LU factorisation of the ``n x n``
quadratic pencil ``P(s) = s^2 M + s W G + K - W^2 C``: for ``b = [b1; b2]``,

    x1 = -P(s)^-1 (M b2 + (W G + s M) b1),   x2 = b1 + s x1,

solves ``(A - s I) x = b``.  The Ritz values come from the pencil projected
onto the displacement part of the basis (projecting ``A``, whose ``M^-1 K``
block is badly scaled, loses digits).  The iteration stops when the
coefficients of ``prod (lambda - values)``, which stay well conditioned where
two values coalesce, settle, or when the Ritz pairs' backward error in the
pencil reaches round-off.  At n = 25 (100 unknowns) a call from a warm start
costs about a tenth of a full solve.  Eigenvalues at distance ``d_i`` from the
shift converge like ``(d_i / d_{p+1})^j`` after ``j`` steps with ``p`` basis
vectors, so the shift should sit among the wanted ones; the block carries
two guard vectors.  A call that does not converge returns None: the caller
then falls back to the full solve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from gyrorotor._blas import blas_single_thread
from gyrorotor.analysis._spectrum import krein
from gyrorotor.model.discretisation import Discretisation

__all__ = ["GUARD", "Cluster", "cluster"]

GUARD = 2  # extra basis vectors beyond the wanted ones
_RTOL = 1e-13  # relative change of the characteristic coefficients at convergence
_MAXITER = 40
_ETA = 1e-15  # backward error of the Ritz pairs in the pencil at which one step suffices
_SETTLED_ETA = 1e-10  # backward error a settled iteration must also have reached


@dataclass(frozen=True)
class Cluster:
    """The ``k`` eigenvalues nearest ``shift`` at ``speed``, nearest first.

    Attributes
    ----------
    speed : float
        Spin speed.
    shift : complex
        Shift of the inverse iteration.
    values : ndarray of complex
        Eigenvalues, ordered by distance from ``shift``.
    vectors : ndarray of complex, shape (n, k)
        Their mode vectors ``q`` (Ritz vectors, unit 2-norm).
    poly : ndarray of complex
        Coefficients of ``prod (lambda - values)`` (highest power first): well
        conditioned where two of the values coalesce, unlike the values.
    basis : ndarray
        Orthonormal state-space basis of the last iterate (a warm start nearby).
    steps : int
        Iterations used.
    """

    speed: float
    shift: complex
    values: np.ndarray
    vectors: np.ndarray
    poly: np.ndarray
    basis: np.ndarray
    steps: int

    @property
    def discriminant(self) -> float:
        """``Re((lambda_1 - lambda_2)^2)`` of a pair (``k = 2``) from :attr:`poly`.

        ``-(w_1 - w_2)^2`` for two stable branches ``j w``, ``4 s^2`` for the
        flutter pair ``+-s + j w``: linear in the speed through a coalescence.
        """
        c = self.poly
        return float((c[1] * c[1] - 4.0 * c[2]).real)

    def krein(self, model: Discretisation) -> np.ndarray:
        """Krein signature of each value (``_spectrum.krein``; 0 where unstable)."""
        return krein(model, self.speed, self.values, self.vectors)


def _norms(model: Discretisation) -> tuple[float, float, float, float]:
    """1-norms of ``M``, ``G``, ``K`` and ``C``, computed once per model.

    Kept in the model's ``__dict__`` (as its cached properties are), so they go
    with the model, also into worker processes.
    """
    cached = model.__dict__.get("_pencil_norms")
    if cached is None:
        cached = tuple(float(np.abs(X).sum(axis=0).max()) for X in (model.M, model.G, model.K,
                                                                       model.C))
        model.__dict__["_pencil_norms"] = cached
    return cached


def _cmul(A: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``A @ X`` for real ``A`` and complex ``X`` without a complex copy of ``A``."""
    Y = A @ np.hstack([X.real, X.imag])
    k = X.shape[1]
    return Y[:, :k] + 1j * Y[:, k:]


def _pencil(model: Discretisation, speed: float, s: complex) -> np.ndarray:
    """``P(s) = s^2 M + s W G + K - W^2 C``, built from real products."""
    a, b, W = s.real, s.imag, float(speed)
    K = model.K - (W * W) * model.C
    re = (a * a - b * b) * model.M + (a * W) * model.G + K
    im = (2 * a * b) * model.M + (b * W) * model.G
    return re + 1j * im


def _ritz(stack: np.ndarray, U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenpairs of the quadratic pencil projected onto the columns of ``U``.

    ``stack`` is ``[M; W G; K - W^2 C]``.  Projecting these (not the state
    matrix, whose M^-1 K block is badly scaled) keeps the Ritz values accurate
    to the round-off of the pencil.  Returns the values and the coefficient
    vectors (first ``p`` rows of the small state vectors).
    """
    p = U.shape[1]
    n = U.shape[0]
    XU = _cmul(stack, U)
    UH = U.conj().T
    Mp, Gp, Kp = (UH @ XU[i * n : (i + 1) * n] for i in range(3))
    top = np.hstack([np.zeros((p, p)), np.eye(p)])
    small = np.vstack([top, -np.linalg.solve(Mp, np.hstack([Kp, Gp]))])
    theta, Y = np.linalg.eig(small)
    return theta, Y[:p]


def cluster(
    model: Discretisation,
    speed: float,
    shift: complex,
    k: int = 2,
    start: np.ndarray | None = None,
) -> Cluster | None:
    """The ``k`` eigenvalues of the state matrix at ``speed`` nearest ``shift``.

    Parameters
    ----------
    model : Discretisation
        Undamped model ``M q'' + W G q' + (K - W^2 C) q = 0``.
    speed : float
        Spin speed W.
    shift : complex
        Shift; not an eigenvalue.
    k : int
        Number of eigenvalues wanted.
    start : ndarray, optional
        State-space vectors (columns) spanning a guess of the wanted invariant
        subspace, e.g. the basis of a call at a nearby speed.

    Returns
    -------
    Cluster or None
        None when the iteration did not converge in ``_MAXITER`` steps, or the
        pencil at the shift is singular or not finite.

    Notes
    -----
    The iteration stops when the backward error of the wanted Ritz pairs in
    the pencil reaches ``_ETA``, or when the coefficients of ``prod (lambda -
    values)`` change by less than ``_RTOL`` (relative) in one step and the
    backward error is below ``_SETTLED_ETA`` (a slowly converging iteration
    also settles).
    """
    n = model.ndof
    p = k + GUARD
    W = float(speed)
    shift = complex(shift)
    with blas_single_thread():
        lu = sla.lu_factor(_pencil(model, W, shift), check_finite=False)
        pivots = np.abs(np.diag(lu[0]))
        if not np.all(np.isfinite(pivots)) or np.min(pivots) == 0.0:
            return None
        if start is not None and start.shape[1] >= p:
            V = start[:, :p]
        else:
            rng = np.random.default_rng(12345)
            V = rng.standard_normal((2 * n, p)) + 1j * rng.standard_normal((2 * n, p))
            if start is not None:
                V[:, : start.shape[1]] = start
        G = W * model.G
        stack = np.vstack([model.M, G, model.K - (W * W) * model.C])
        GM = np.hstack([G, model.M])  # x1 = -P^-1 (W G b1 + M (s b1 + b2))
        norm_m, norm_g, norm_k, norm_c = _norms(model)
        scale = np.array([norm_m, abs(W) * norm_g, norm_k + W * W * norm_c])
        weight = None
        previous = None
        for step in range(1, _MAXITER + 1):
            b1 = V[:n]
            x1 = -sla.lu_solve(lu, _cmul(GM, np.vstack([b1, shift * b1 + V[n:]])),
                               check_finite=False)
            V, _ = np.linalg.qr(np.vstack([x1, b1 + shift * x1]))
            U = V[:n]
            theta, Y = _ritz(stack, U)
            order = np.argsort(np.abs(theta - shift), kind="stable")[:k]
            theta = theta[order]
            poly = np.poly(theta)
            if weight is None:
                weight = (1.0 + np.max(np.abs(theta))) ** np.arange(k + 1)
            q = U @ Y[:, order]
            settled = previous is not None and np.all(np.abs(poly - previous) <= _RTOL * weight)
            eta = _backward_error(stack, scale, theta, q)
            if (settled and eta <= _SETTLED_ETA) or eta <= _ETA:
                q = q / np.linalg.norm(q, axis=0)
                return Cluster(W, shift, theta, q, poly, V, step)
            previous = poly
    return None


def _backward_error(
    stack: np.ndarray, scale: np.ndarray, theta: np.ndarray, q: np.ndarray
) -> float:
    """Largest backward error of the pairs ``(theta, q)`` in the pencil (1-norms).

    ``||P(theta) q|| / ((|theta|^2 |M| + |theta| |W G| + |K - W^2 C|) ||q||)``.
    """
    n = q.shape[0]
    Y = _cmul(stack, q)
    R = Y[:n] * theta**2 + Y[n : 2 * n] * theta + Y[2 * n :]
    a = np.abs(theta)
    den = (a * a * scale[0] + a * scale[1] + scale[2]) * np.abs(q).sum(axis=0)
    return float(np.max(np.abs(R).sum(axis=0) / den))
