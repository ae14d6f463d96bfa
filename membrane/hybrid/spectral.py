"""Chebyshev collocation of the passive annulus: the fast solver of the hybrid branch (issue 14).

The annulus ODE of :mod:`membrane.hybrid.bvp` is written for the hoop stretch
alone: ``lam_r = lam_t + lam_t'`` (from ``dlam_t/ds = lam_r - lam_t``), and

    lam_r' = g(lam_r, lam_t),   g = (s_t - s_r - W_rt (lam_r - lam_t)) / W_rr,

with ``lam_t(0) = lam_a`` and ``lam_t(L) = prestretch``.  ``lam_t`` is
collocated at the ``n + 1`` Chebyshev points of the second kind, mapped to
``s = L (exp(c u) - 1) / (exp(c) - 1)``, ``u = (1 - x)/2``, which clusters the
nodes towards the interface ``s = 0`` where the solution is steepest.  The
nodal residual ``D (I + D) y - g`` has the exact dense Jacobian
``D (I + D) - diag(g_r) (I + D) - diag(g_t)`` (``g_r, g_t`` by casadi AD), so
Newton converges quadratically; the same factorisation gives the tangent
``dy/dlam_a``.

Error estimate: the solution is analytic on the annulus, so its Chebyshev
coefficients decay geometrically and the error of the collocation solution is
of the size of the last coefficients.  The estimate is the largest of the last
three coefficients of ``lam_r`` (whose value at ``s = 0`` is the unknown of the
branch) plus the rounding floor ``20 n^2 eps max|lam_r|`` of the differentiation
matrices (measured: the solutions for n = 20 ... 80 scatter by 3e-12 to 1.5e-11
in ``lam_r(0)`` once the truncation error is below that).  The node counts
:data:`ORDERS` are tried in turn until the estimate meets :data:`COLLOCATION_TOL`.

Why this and not a compiled fixed-step integrator: a 6th-order explicit RK
shooting step with its variational equations costs about 3500 casadi
instructions, and 30-60 steps are needed for 1e-10 to 1e-11 near the fold; 21 to
29 Chebyshev nodes need 249 instructions each per Newton step for the same
accuracy, and Newton from a cubic Hermite predictor needs about 2.3 steps per
branch point (see ``benchmarks/bench_hybrid.py``).
"""

from __future__ import annotations

import bisect
import functools
import math
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
from scipy.linalg.lapack import dgesv

from membrane._fastcall import fast

__all__ = ["COLLOCATION_TOL", "ORDERS", "HybridAccuracyWarning", "SpectralSolution",
           "annulus_functions", "chebyshev_grid", "collocate"]

#: Node counts ``n`` tried in turn until the error estimate meets the tolerance.
ORDERS = (20, 28, 40, 56)
#: Target of the estimated error of the stretches (``lam_r(R1+)``, the profiles).
COLLOCATION_TOL = 1e-10
#: Clustering of the nodes towards the interface (0: plain Chebyshev points in s).
CLUSTER = 1.5
#: Newton stops when the largest nodal update is below this (the update is then applied).
NEWTON_TOL = 1e-10
_MAX_NEWTON = 40
#: Factor of the rounding floor ``n^2 eps max|lam_r|`` of the error estimate.
_FLOOR = 20.0
_EPS = float(np.finfo(float).eps)


class HybridAccuracyWarning(UserWarning):
    """The error estimate of a hybrid solution exceeds the collocation tolerance.

    ``HybridMembrane.branch`` and ``.profile`` (with ``method="spectral"``) issue
    it; the estimates are on the results (``stretch_error``, ``voltage_error``).

    Examples
    --------
    >>> import membrane as m
    >>> import membrane.hybrid.spectral as spectral
    >>> a = m.Annulus(m.Gent(Jm=138.8), 4.8)
    >>> sol = a.solve_spectral(3.5, 2.0, orders=(8,))  # far too few nodes
    >>> bool(sol.error > spectral.COLLOCATION_TOL)  # a branch would warn here
    True
    """


@dataclass(frozen=True)
class ChebyshevGrid:
    """Mapped Chebyshev nodes of one annulus and node count, with the matrices of the solver.

    Attributes
    ----------
    n : int
        Polynomial degree (``n + 1`` nodes).
    x, s : ndarray
        Chebyshev points ``cos(pi j / n)`` and the mapped points ``s`` (ascending from 0).
    d, dd, ip : ndarray
        ``d/ds`` on the nodes, ``D (I + D)`` and ``I + D``.
    tail : ndarray
        Rows of the Chebyshev transform that give the last three coefficients.
    """

    n: int
    x: np.ndarray
    s: np.ndarray
    d: np.ndarray
    dd: np.ndarray
    ip: np.ndarray
    tail: np.ndarray


def _x_of_s(s: np.ndarray, length: float) -> np.ndarray:
    """Inverse of the node map: the Chebyshev coordinate of the points ``s``."""
    u = s / length if CLUSTER == 0 else np.log1p(s / length * math.expm1(CLUSTER)) / CLUSTER
    return 1.0 - 2.0 * u


def _barycentric(x_nodes: np.ndarray, x_eval: np.ndarray) -> np.ndarray:
    """Interpolation matrix from values at Chebyshev points of the 2nd kind to ``x_eval``."""
    n = x_nodes.size - 1
    w = (-1.0) ** np.arange(n + 1)
    w[0] *= 0.5
    w[-1] *= 0.5
    diff = x_eval[:, None] - x_nodes[None, :]
    exact = np.isclose(diff, 0.0, rtol=0.0, atol=1e-15)
    diff[exact] = 1.0
    m = w / diff
    m /= m.sum(axis=1, keepdims=True)
    rows = np.flatnonzero(exact.any(axis=1))
    m[rows] = exact[rows].astype(float)
    return m


@functools.lru_cache(maxsize=64)
def chebyshev_grid(length: float, n: int) -> ChebyshevGrid:
    """The mapped Chebyshev grid of an annulus of log-length ``length`` with ``n + 1`` nodes.

    Parameters
    ----------
    length : float
        ``L = ln(R2/R1) > 0``.
    n : int
        Polynomial degree (>= 4).

    Returns
    -------
    ChebyshevGrid

    Examples
    --------
    >>> import numpy as np
    >>> g = chebyshev_grid(np.log(4.8), 24)
    >>> bool(np.allclose(g.d @ g.s**2, 2 * g.s))  # differentiates polynomials exactly
    True
    """
    j = np.arange(n + 1)
    x = np.cos(np.pi * j / n)
    c = np.where((j == 0) | (j == n), 2.0, 1.0) * (-1.0) ** j
    dx = x[:, None] - x[None, :] + np.eye(n + 1)
    dmat = np.outer(c, 1.0 / c) / dx
    dmat -= np.diag(dmat.sum(axis=1))
    u = 0.5 * (1.0 - x)
    if CLUSTER == 0:
        s, dsdu = length * u, np.full_like(u, length)
    else:
        s = length * np.expm1(CLUSTER * u) / math.expm1(CLUSTER)
        dsdu = length * CLUSTER * np.exp(CLUSTER * u) / math.expm1(CLUSTER)
    s[0] = 0.0
    d = (-2.0 / dsdu)[:, None] * dmat  # d/ds = (du/ds) (dx/du) d/dx
    ip = np.eye(n + 1) + d
    k = np.arange(n - 2, n + 1)
    half = np.where((j == 0) | (j == n), 0.5, 1.0)
    tail = (2.0 / n) * np.cos(np.pi * np.outer(k, j) / n) * half
    tail[-1] *= 0.5
    return ChebyshevGrid(n=n, x=x, s=s, d=d, dd=d @ ip, ip=ip, tail=tail)


@functools.lru_cache(maxsize=256)
def _interpolation(length: float, n_from: int, target: tuple[float, ...] | int) -> np.ndarray:
    """Matrix from the nodes of ``n_from`` to another grid's nodes (int) or to points ``s``."""
    src = chebyshev_grid(length, n_from).x
    if isinstance(target, int):
        return _barycentric(src, chebyshev_grid(length, target).x)
    return _barycentric(src, _x_of_s(np.asarray(target), length))


@functools.lru_cache(maxsize=64)
def _uniform_interpolation(length: float, n: int, points: int) -> np.ndarray:
    """Matrix from the nodes of degree ``n`` to ``points`` equally spaced points in s."""
    return _interpolation(length, n, tuple(np.linspace(0.0, length, points).tolist()))


def _build(material: Any) -> dict[Any, ca.Function]:
    lr, lt = ca.SX.sym("lam_r"), ca.SX.sym("lam_t")
    w = material.energy(lr, lt)
    w1, w2 = ca.gradient(w, lr), ca.gradient(w, lt)
    w11, w12 = ca.gradient(w1, lr), ca.gradient(w1, lt)
    g = (w2 - w1 - w12 * (lr - lt)) / w11
    out = ca.cse(ca.vertcat(g, ca.gradient(g, lr), ca.gradient(g, lt)))
    return {"g": ca.Function("annulus_g", [lr, lt], [out]),
            "stress": ca.Function("stress", [lr, lt], [w1, w2, w11, w12])}


@functools.lru_cache(maxsize=128)
def _shared(cls: type, material: Any) -> dict[Any, ca.Function]:
    return _build(material)


def annulus_functions(material: Any) -> dict[Any, ca.Function]:
    """casadi Functions of the annulus, built once per material class and parameters.

    ``"g"``: ``(lam_r, lam_t) -> [g, dg/dlam_r, dg/dlam_t]``; ``"stress"``:
    ``(lam_r, lam_t) -> (s_r, s_t, W_rr, W_rt)`` (over mu); an int key ``k``: the
    map of ``"g"`` over ``k`` points (added on first use).

    Parameters
    ----------
    material : membrane.Material
        Incompressible material with a casadi ``energy(lam1, lam2)``.

    Returns
    -------
    dict

    Examples
    --------
    >>> import membrane as m
    >>> annulus_functions(m.Gent(Jm=138.8)) is annulus_functions(m.Gent(Jm=138.8))
    True
    """
    try:
        return _shared(type(material), material)
    except TypeError:  # an unhashable user material: cache on the instance
        cache = material.__dict__.get("_annulus_functions_local")
        if cache is None:
            cache = _build(material)
            object.__setattr__(material, "_annulus_functions_local", cache)
        return cache


def _rhs_map(material: Any, nodes: int) -> ca.Function:
    cache = annulus_functions(material)
    fun = cache.get(nodes)
    if fun is None:
        fun = cache[nodes] = cache["g"].map(nodes)
    return fun


@dataclass(frozen=True)
class SpectralSolution:
    """Collocation solution of the annulus at one active stretch.

    Attributes
    ----------
    lam_a, prestretch : float
        Boundary values ``lam_t(0)`` and ``lam_t(L)``.
    q, dq : float
        ``lam_r(0)`` (the interface radial stretch) and its tangent ``dq/dlam_a``.
    y, t : ndarray
        ``lam_t`` at the nodes and its tangent ``dy/dlam_a``.
    grid : ChebyshevGrid
        The nodes used.
    error : float
        Estimated error of the stretches (see the module docstring).
    iterations : int
        Newton iterations (evaluations of the residual and Jacobian).
    """

    lam_a: float
    prestretch: float
    q: float
    dq: float
    y: np.ndarray
    t: np.ndarray
    grid: ChebyshevGrid
    error: float
    iterations: int

    def profile(self, s: np.ndarray) -> np.ndarray:
        """``(lam_t, lam_r)`` at the points ``s`` in ``[0, L]``, shape (2, len(s)).

        Parameters
        ----------
        s : ndarray
            Points ``s = ln(R/R1)``.

        Returns
        -------
        ndarray

        Examples
        --------
        >>> import numpy as np, membrane as m
        >>> from membrane.hybrid.spectral import collocate
        >>> sol = collocate(m.Gent(Jm=138.8), np.log(4.8), 2.0, 2.0)
        >>> sol.profile(np.array([0.0, 1.0])).round(12)  # uniform at lam_a = prestretch
        array([[2., 2.],
               [2., 2.]])
        """
        length = float(self.grid.s[-1])
        mat = _interpolation(length, self.grid.n, tuple(float(v) for v in s))
        return np.vstack([mat @ self.y, mat @ (self.grid.ip @ self.y)])

    def uniform_profile(self, points: int) -> np.ndarray:
        """:meth:`profile` at ``points`` equally spaced ``s`` from 0 to L (cached matrices).

        Parameters
        ----------
        points : int
            Number of points (>= 2).

        Returns
        -------
        ndarray
            Shape (2, points).

        Examples
        --------
        >>> import numpy as np, membrane as m
        >>> from membrane.hybrid.spectral import collocate
        >>> sol = collocate(m.Gent(Jm=138.8), np.log(4.8), 2.5, 2.0)
        >>> s = np.linspace(0.0, np.log(4.8), 5)
        >>> bool(np.allclose(sol.uniform_profile(5), sol.profile(s), rtol=0, atol=1e-14))
        True
        """
        mat = _uniform_interpolation(float(self.grid.s[-1]), self.grid.n, points)
        return np.vstack([mat @ self.y, mat @ (self.grid.ip @ self.y)])


def _evaluate(material: Any, grid: ChebyshevGrid, y: np.ndarray, lam_a: float,
              prestretch: float) -> tuple[np.ndarray, np.ndarray] | None:
    """Residual and Jacobian at the nodal values ``y``, or None where ``g`` is not finite."""
    lam_r = grid.ip @ y
    if not lam_r.min() > 0:
        return None
    out = fast(_rhs_map(material, grid.n + 1))(lam_r, y)[0]
    if not math.isfinite(out.sum()):
        return None
    res = grid.dd @ y - out[0]
    jac = grid.dd - out[1][:, None] * grid.ip
    jac.flat[:: grid.n + 2] -= out[2]  # the diagonal
    res[0], res[-1] = y[0] - lam_a, y[-1] - prestretch
    jac[0] = 0.0
    jac[-1] = 0.0
    jac[0, 0] = jac[-1, -1] = 1.0
    return res, jac


def _newton(material: Any, grid: ChebyshevGrid, y: np.ndarray, lam_a: float,
            prestretch: float) -> tuple[np.ndarray, np.ndarray, int] | None:
    """Damped Newton from ``y``; returns ``(y, dy/dlam_a, iterations)`` or None."""
    rhs = np.zeros((grid.n + 1, 2), order="F")
    cur = _evaluate(material, grid, y, lam_a, prestretch)
    if cur is None:
        return None
    for it in range(1, _MAX_NEWTON + 1):
        res, jac = cur
        rhs[:, 0] = -res
        rhs[:, 1] = 0.0
        rhs[0, 1] = 1.0  # d(residual)/d(lam_a) = -e_0
        _, _, sol, info = dgesv(jac, rhs, overwrite_a=True)
        if info != 0 or not math.isfinite(sol.sum()):
            return None
        dy, tangent = sol[:, 0], sol[:, 1]
        if np.abs(dy).max() <= NEWTON_TOL:
            return y + dy, tangent, it
        for _ in range(30):  # halve a step that leaves the admissible set
            trial = _evaluate(material, grid, y + dy, lam_a, prestretch)
            if trial is not None:
                break
            dy = 0.5 * dy
        else:
            return None
        y, cur = y + dy, trial
    return None


def collocate(material: Any, length: float, lam_a: float, prestretch: float,
              guess: tuple[np.ndarray, int] | None = None,
              orders: tuple[int, ...] | None = None) -> SpectralSolution | None:
    """Solve the annulus BVP by Chebyshev collocation; None if Newton finds no solution.

    The node counts ``orders`` (default :data:`ORDERS`, from the one of the
    guess upwards) are tried until the error estimate meets
    :data:`COLLOCATION_TOL`; the last solution is returned with its estimate.

    Parameters
    ----------
    material : membrane.Material
        Incompressible material with a casadi ``energy(lam1, lam2)``.
    length : float
        ``L = ln(R2/R1)``.
    lam_a, prestretch : float
        ``lam_t(0)`` and ``lam_t(L)``.
    guess : (ndarray, int), optional
        Nodal values of ``lam_t`` and their degree ``n`` (e.g. a neighbouring
        solution's predictor); default the straight line between the boundary values.
    orders : tuple of int, optional
        Node counts to try, ascending.

    Returns
    -------
    SpectralSolution or None

    Examples
    --------
    >>> import numpy as np, membrane as m
    >>> sol = collocate(m.Gent(Jm=138.8), np.log(4.8), 2.5, 2.0)
    >>> q, _ = m.Annulus(m.Gent(Jm=138.8), 4.8).shoot(2.5, 2.0, 2.0)  # CVODES reference
    >>> bool(abs(sol.q - q) < 1e-10 and sol.error < 1e-10)
    True
    """
    orders = ORDERS if orders is None else orders
    start = 0
    if guess is not None:
        y_guess, n_guess = guess
        start = next((i for i, n in enumerate(orders) if n >= n_guess), len(orders) - 1)
        n0 = orders[start]
        y = y_guess if n0 == n_guess else _interpolation(length, n_guess, n0) @ y_guess
        y = y.copy()
    else:
        grid = chebyshev_grid(length, orders[0])
        y = lam_a + (prestretch - lam_a) * grid.s / length
    y[0], y[-1] = lam_a, prestretch
    best = None
    total = 0
    for i in range(start, len(orders)):
        grid = chebyshev_grid(length, orders[i])
        if best is not None:
            y = _interpolation(length, best.grid.n, grid.n) @ best.y
        found = _newton(material, grid, y, lam_a, prestretch)
        if found is None:
            return best
        y, t, its = found
        total += its
        lam_r = grid.ip @ y
        error = float(np.max(np.abs(grid.tail @ lam_r))
                      + _FLOOR * grid.n**2 * _EPS * np.max(np.abs(lam_r)))
        best = SpectralSolution(lam_a=lam_a, prestretch=prestretch, q=float(lam_r[0]),
                                dq=float((grid.ip @ t)[0]), y=y, t=t, grid=grid, error=error,
                                iterations=total)
        if error <= COLLOCATION_TOL:
            break
    return best


def _predict(known: dict[float, SpectralSolution], keys: list[float],
             lam_a: float) -> tuple[np.ndarray, int]:
    """Start of Newton at ``lam_a`` from the solutions ``known`` (``keys``: sorted stretches).

    The cubic Hermite through the two nearest solutions (values and tangents), when
    they share their nodes and ``lam_a`` lies within their spacing of them; else the
    tangent line of the nearest.
    """
    i = bisect.bisect_left(keys, lam_a)
    ranked = sorted(keys[max(i - 2, 0):i + 2], key=lambda lam: abs(lam - lam_a))[:2]
    a = known[ranked[0]]
    if len(ranked) == 2:
        b = known[ranked[1]]
        h = b.lam_a - a.lam_a
        if a.grid.n == b.grid.n and abs(lam_a - a.lam_a) <= 1.5 * abs(h):
            u = (lam_a - a.lam_a) / h
            h00, h10 = (1 + 2 * u) * (1 - u) ** 2, u * (1 - u) ** 2
            h01, h11 = u * u * (3 - 2 * u), u * u * (u - 1)
            return h00 * a.y + h10 * h * a.t + h01 * b.y + h11 * h * b.t, a.grid.n
    return a.y + a.t * (lam_a - a.lam_a), a.grid.n
