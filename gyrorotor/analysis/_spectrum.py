"""Per-speed spectra and their linking across speeds (private helpers of the sweeps).

The undamped gyroscopic system ``M q'' + W G q' + (K - W^2 C) q = 0`` has a
Hamiltonian spectrum: with ``lambda`` also ``-lambda``, ``conj(lambda)`` and
``-conj(lambda)`` are eigenvalues.  A *branch* stands for one of the ``ndof``
classes.  Its representative ``lambda`` is the eigenvalue with ``Im > 0``, or
for a real pair ``+-sigma`` the one with ``Re >= 0``.  A stable branch is
``j omega`` with ``omega > 0``, a diverging one is real and positive, and a
flutter quadruple gives two branches ``+-sigma + j omega``.

Branches are linked between neighbouring speeds by an M-weighted modal
assurance criterion that is blind to complex conjugation (the representative
of a branch that passes through zero, as at the degenerate critical speeds of
a symmetric system, switches from ``q`` to ``conj(q)``), plus a penalty on the
distance to a linearly predicted eigenvalue, solved as an optimal assignment.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.linalg import lapack as _lapack
from scipy.optimize import linear_sum_assignment

from gyrorotor._blas import blas_single_thread
from gyrorotor.model.discretisation import Discretisation

__all__ = [
    "REAL_TOL",
    "Spectrum",
    "Status",
    "half",
    "eigenvalues",
    "krein",
    "confident_except",
    "link",
    "solve",
    "status",
]

# eigenvalues with |Im| (or Re) below REAL_TOL * max|lambda| count as zero; the
# round-off of the n = 25 Galerkin spectrum is about 1e-16 * max|lambda|
REAL_TOL = 1e-10

# assignment confidence: the best cost must beat the runner-up by this much
_MARGIN = 0.25


def _tolerance(lam: np.ndarray) -> float:
    return REAL_TOL * max(1.0, float(np.max(np.abs(lam)))) if lam.size else REAL_TOL


def half(lam: np.ndarray) -> np.ndarray:
    """Indices of the ``len(lam) // 2`` branch representatives of a Hamiltonian spectrum."""
    lam = np.asarray(lam)
    tol = _tolerance(lam)
    n = lam.size // 2
    upper = np.flatnonzero(lam.imag > tol)
    near = np.flatnonzero(np.abs(lam.imag) <= tol)
    k = n - upper.size
    if k < 0 or k > near.size:
        # round-off split a conjugate pair unevenly; fall back to ordering by Im
        order = np.lexsort((lam.real, lam.imag))
        return np.sort(order[-n:])
    near = near[np.argsort(-lam.real[near], kind="stable")][:k]
    return np.sort(np.concatenate([upper, near]))


@dataclass(frozen=True)
class Status:
    """Stability state at one speed: diverging and fluttering branch counts."""

    divergence: int
    flutter: int

    @property
    def stable(self) -> bool:
        return self.divergence == 0 and self.flutter == 0


def status(lam: np.ndarray) -> Status:
    """Count real positive (divergence) and complex right-half-plane (flutter) branches."""
    lam = np.asarray(lam)
    tol = _tolerance(lam)
    rep = lam[half(lam)]
    real = np.abs(rep.imag) <= tol
    positive = rep.real > tol
    return Status(int(np.sum(real & positive)), int(np.sum(~real & positive)))


@dataclass(frozen=True)
class Spectrum:
    """Branch representatives at one speed, with M-normalised mode vectors ``q``."""

    speed: float
    eigenvalues: np.ndarray
    vectors: np.ndarray
    status: Status
    krein: np.ndarray


def solve(model: Discretisation, speed: float) -> Spectrum:
    """Eigen-solve at ``speed`` and keep the branch representatives."""
    lam, q, idx = _eig_half(model, speed)
    mq, gq = _products(model, q)
    scale = 1.0 / np.sqrt(np.real(np.sum(q.conj() * mq, axis=0)))
    # fix the phase (largest component real positive) for reproducibility
    big = np.argmax(np.abs(q), axis=0)
    phase = q[big, np.arange(q.shape[1])]
    scale = scale * (np.abs(phase) / phase)
    q, mq, gq = q * scale, mq * scale, gq * scale
    return Spectrum(float(speed), lam[idx], q, status(lam), _signs(speed, lam[idx], q, mq, gq))


def _eig_half(model: Discretisation, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All eigenvalues, and the ``q`` parts of the representatives' eigenvectors.

    LAPACK's ``dgeev`` (as in ``model.eig``), but only the representatives'
    complex vectors are formed, from LAPACK's real pairs: ``scipy.linalg.eig``
    builds all ``2 n`` of them in a Python loop.
    """
    A = model.state_matrix(speed)
    n = model.ndof
    with blas_single_thread():
        wr, wi, _, vr, info = _lapack.dgeev(A, compute_vl=0, compute_vr=1,
                                            lwork=_lwork(A.shape[0]), overwrite_a=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgeev failed at speed {speed!r} (info={info})")
    lam = wr + 1j * wi
    idx = half(lam)
    # a pair is stored as columns (re, im) from its member with wi > 0; wi < 0 is its conjugate
    first = np.where(wi[idx] < 0, idx - 1, idx)
    second = np.clip(first + 1, 0, lam.size - 1)
    sign = np.where(wi[idx] > 0, 1.0, np.where(wi[idx] < 0, -1.0, 0.0))
    q = vr[:n, first] + 1j * sign * vr[:n, second]
    return lam, q, idx


@cache
def _lwork(size: int) -> int:
    """LAPACK's optimal ``dgeev`` workspace (as ``scipy.linalg.eig`` asks for)."""
    work, info = _lapack.dgeev_lwork(size, compute_vl=0, compute_vr=1)
    return max(1, int(work.real)) if info == 0 else 4 * size


def _products(model: Discretisation, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``M q`` and ``G q`` for complex ``q`` by one real matrix product each."""
    k = q.shape[1]
    parts = np.hstack([q.real, q.imag])
    mq, gq = model.M @ parts, model.G @ parts
    return mq[:, :k] + 1j * mq[:, k:], gq[:, :k] + 1j * gq[:, k:]


def _macs(model: Discretisation, qa: np.ndarray, qb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """M-weighted MAC of the columns of ``qa`` with those of ``qb`` and of ``conj(qb)``."""
    mq = model.M @ qb
    direct = np.abs(qa.conj().T @ mq) ** 2
    flipped = np.abs(qa.T @ mq) ** 2  # (conj(qa))^H M qb = |qa^H M conj(qb)|
    return np.minimum(direct, 1.0), np.minimum(flipped, 1.0)


def link(
    model: Discretisation,
    a: Spectrum,
    b: Spectrum,
    rows: np.ndarray,
    previous: np.ndarray | None = None,
    ratio: float = 1.0,
    expect: np.ndarray | None = None,
    with_cost: bool = False,
) -> tuple[np.ndarray, bool] | tuple[np.ndarray, bool, np.ndarray]:
    """Assign branches of ``b`` to the tracked branches ``rows`` of ``a``.

    Parameters
    ----------
    model : Discretisation
        Supplies the mass matrix of the MAC.
    a, b : Spectrum
        Spectra at two neighbouring speeds.
    rows : ndarray of int
        Columns of ``a`` that are tracked.
    previous : ndarray, optional
        Eigenvalues of the tracked branches one step before ``a``; with them the
        eigenvalues at ``b`` are predicted linearly.
    ratio : float
        ``(b.speed - a.speed) / (a.speed - previous speed)``.
    expect : ndarray of int, optional
        Krein signature each tracked branch must have at ``b`` if it is stable
        there (0: any).  Used when a branch leaves a flutter region: through
        the coalescence the eigenvectors carry no memory, but the branch of
        positive signature continues as the positive one (a collision of
        opposite signatures).  A mismatch costs 2.
    with_cost : bool
        Also return the cost matrix (for :func:`confident_except`).

    Returns
    -------
    cols : ndarray of int
        Branch ``rows[i]`` of ``a`` continues as column ``cols[i]`` of ``b``.
    confident : bool
        False when a runner-up candidate costs less than ``_MARGIN`` more.

    Notes
    -----
    The cost of a candidate is ``1 - MAC`` plus the distance to the predicted
    eigenvalue in units of ``max(gap, step)`` (capped at 4), where ``gap`` is
    the distance to the nearest other branch and ``step`` the predicted
    movement.  It is evaluated for the candidate as computed and for its
    conjugate (a branch through zero), whichever is cheaper.
    """
    lam_a = a.eigenvalues[rows]
    if previous is None:
        target = lam_a
        step = np.zeros(rows.size)
    else:
        # keep the previous values in the half-plane of lam_a (conjugation-blind)
        prev = np.where(
            np.abs(previous - lam_a) <= np.abs(np.conj(previous) - lam_a), previous,
            np.conj(previous),
        )
        target = lam_a + ratio * (lam_a - prev)
        step = np.abs(target - lam_a)
    direct, flipped = _macs(model, a.vectors[:, rows], b.vectors)
    gaps = np.abs(lam_a[:, None] - a.eigenvalues[None, :])
    gaps[np.arange(rows.size), rows] = np.inf
    floor = 1e-9 * (1.0 + np.abs(lam_a))
    scale = np.maximum(np.maximum(np.min(gaps, axis=1), step), floor)[:, None]
    lb = b.eigenvalues[None, :]
    cost_d = (1.0 - direct) + np.minimum(np.abs(target[:, None] - lb) / scale, 4.0)
    cost_f = (1.0 - flipped) + np.minimum(np.abs(target[:, None] - np.conj(lb)) / scale, 4.0)
    cost = np.minimum(cost_d, cost_f)
    if expect is not None:
        kb = b.krein[None, :]
        cost = cost + 2.0 * ((expect[:, None] != 0) & (kb != 0) & (kb != expect[:, None]))
    r, cols = linear_sum_assignment(cost)
    out = np.empty(rows.size, dtype=int)
    out[r] = cols
    confident = confident_except(cost, out, ())
    return (out, confident, cost) if with_cost else (out, confident)


def confident_except(cost: np.ndarray, cols: np.ndarray, skip) -> bool:
    """Does every row not in ``skip`` beat its runner-up by ``_MARGIN``?

    The runner-up of row ``i`` is the cheapest other column of the row, or
    other row of its column ``cols[i]``; the rows in ``skip`` and their
    columns (an assignment decided otherwise) take no part.
    """
    keep = np.setdiff1d(np.arange(cols.size), np.asarray(skip, dtype=int))
    if keep.size == 0:
        return True
    taken = np.setdiff1d(np.arange(cost.shape[1]), cols[np.asarray(skip, dtype=int)])
    sub = cost[np.ix_(keep, taken)]
    pos = np.searchsorted(taken, cols[keep])
    best = sub[np.arange(keep.size), pos]
    others = sub.copy()
    others[np.arange(keep.size), pos] = np.inf
    runner = np.minimum(np.min(others, axis=1), np.min(others[:, pos], axis=0))
    return bool(np.all(runner - best >= _MARGIN))


def krein(model: Discretisation, speed: float, lam: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Krein signature (+1, -1) of each stable branch, 0 for unstable ones.

    The sign of ``q^H (2 omega M - j W G) q`` for ``lambda = j omega``: the
    slope of the Hermitian pencil ``L(omega) = -omega^2 M + j omega W G + K - W^2 C``
    along its eigenvector.  All branches are +1 at ``W = 0``; branches of
    opposite signature can coalesce into flutter, equal ones only veer.
    """
    return _signs(speed, lam, q, *_products(model, q))


def _signs(
    speed: float, lam: np.ndarray, q: np.ndarray, mq: np.ndarray, gq: np.ndarray
) -> np.ndarray:
    """:func:`krein` from the products ``mq = M q`` and ``gq = G q``."""
    tol = _tolerance(lam)
    w = lam.imag
    qc = q.conj()
    form = np.real(2 * w * np.sum(qc * mq, axis=0) - 1j * speed * np.sum(qc * gq, axis=0))
    sign = np.sign(form).astype(int)
    stable = (np.abs(lam.real) <= tol) & (w > tol)
    return np.where(stable, sign, 0)


def eigenvalues(model: Discretisation, speed: float) -> np.ndarray:
    """All eigenvalues at ``speed`` (state matrix, no vectors; single-thread BLAS)."""
    return model.eigenvalues(speed)
