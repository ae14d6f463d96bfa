"""Orthogonal collocation in time of one period of the first-order membrane ODE.

The state ``x = [lam, lam', xi_1, ...]`` (every state, so viscoelastic membranes
too) obeys ``dx/ds = (k / Omega) f(x, phi(k s))`` in the orbit phase ``s`` in
``[0, 2 pi)`` (``tau = k s / Omega``, ``k`` forcing periods per orbit period).
The period is cut into ``m`` mesh intervals; on each, ``x`` is the polynomial of
degree ``d`` through the interval start and the ``d`` Gauss-Legendre points,
the ODE holds at the Gauss points, and the polynomial's end value is the next
interval's start (the last wraps onto the first: periodicity).  The forcing
fixes the phase, so no phase condition is needed.  The residual and its
per-interval Jacobian blocks are casadi SX functions (exact derivatives) mapped
over the mesh; Newton's method factors the sparse global Jacobian (scipy
``splu``).  At the mesh points the Gauss scheme superconverges at order ``2d``.

Mesh points are placed at the switches of a :class:`PiecewiseWaveform`, so
each interval sees a constant voltage and the order survives the
discontinuity (harmonic balance there converges only algebraically).

Floquet multipliers are condensed from the same Jacobian blocks: the
collocation rows of interval ``i`` give ``dX_c = -A_c^{-1} A_0 dx_i``, the end
value gives the transfer matrix ``T_i``, and the monodromy is
``T_{m-1} ... T_0``.  The error estimate is mesh halving: the orbit is solved
again with each interval split in two, and the largest change of the stretch
(and inelastic stretches) at the coarse mesh points is the error of the
returned (coarse) orbit.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import casadi as ca
import numpy as np

from membrane.actuator.membrane import CircularMembrane
from membrane.actuator.piecewise import PiecewiseWaveform
from membrane.actuator.waveform import Waveform

__all__ = ["CollocationSystem", "collocation_system", "gauss_scheme", "mesh_points"]

TWO_PI = 2 * math.pi
MAX_DEGREE = 10
MAX_MESH = 5000


def gauss_scheme(degree: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Gauss-Legendre collocation on ``[0, 1]``: nodes, ``C``, end weights, basis.

    Parameters
    ----------
    degree : int
        Number ``d`` of Gauss points (polynomial degree).

    Returns
    -------
    nodes : numpy.ndarray
        ``[0, t_1, ..., t_d]``.
    C : numpy.ndarray
        ``(d+1, d)``: ``C[r, j] = l_r'(t_j)`` (derivative of the Lagrange basis).
    end : numpy.ndarray
        ``l_r(1)``.
    basis : numpy.ndarray
        ``(d+1, d+1)`` power-series coefficients of ``l_r`` (rows).

    Examples
    --------
    >>> nodes, C, end, basis = gauss_scheme(2)
    >>> bool(np.allclose(np.ones(3) @ C, 0)), round(float(end.sum()), 12)
    (True, 1.0)
    """
    t = 0.5 * (np.polynomial.legendre.leggauss(degree)[0] + 1)
    nodes = np.concatenate([[0.0], t])
    basis = np.empty((degree + 1, degree + 1))
    for r in range(degree + 1):
        others = np.delete(nodes, r)
        p = np.polynomial.Polynomial.fromroots(others)
        basis[r] = (p / p(nodes[r])).coef
    c = np.array([[np.polynomial.Polynomial(b).deriv()(tj) for tj in t] for b in basis])
    end = np.array([np.polynomial.Polynomial(b)(1.0) for b in basis])
    return nodes, c, end, basis


def mesh_points(intervals: int, breaks: tuple[float, ...]) -> np.ndarray:
    """``intervals + 1`` mesh points on ``[0, 2 pi]`` containing every break.

    The segments between breaks share the intervals in proportion to their lengths
    (largest remainder, at least one each).

    Parameters
    ----------
    intervals : int
        Number of mesh intervals (at least the number of segments).
    breaks : tuple of float
        Phases in ``(0, 2 pi)`` that must be mesh points.

    Examples
    --------
    >>> bool(np.allclose(mesh_points(4, (np.pi,)), np.linspace(0, 2 * np.pi, 5)))
    True
    """
    edges = np.unique(np.concatenate([[0.0], np.asarray(breaks, dtype=float), [TWO_PI]]))
    lengths = np.diff(edges)
    if intervals < lengths.size:
        raise ValueError(f"collocation: mesh must be >= {lengths.size} (one interval per "
                         f"segment between the waveform's switches), got {intervals}")
    share = 1 + (intervals - lengths.size) * lengths / TWO_PI
    count = np.floor(share).astype(int)
    order = np.argsort(-(share - count))
    count[order[: intervals - count.sum()]] += 1
    pts = [np.linspace(a, b, n + 1)[:-1] for a, b, n in zip(edges[:-1], edges[1:], count,
                                                                    strict=True)]
    return np.append(np.concatenate(pts), TWO_PI)


class CollocationSystem:
    """Gauss collocation of one orbit period on a given mesh, with casadi blocks.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator (elastic or viscoelastic).
    mesh : numpy.ndarray
        Mesh points ``0 = s_0 < ... < s_m = 2 pi`` in the orbit phase.
    degree : int
        Gauss points per interval.
    multiple : int
        Orbit period in forcing periods.

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0)
    >>> cs = collocation_system(mem, 8, 3, 1)
    >>> cs.size, cs.times(2.0).shape
    (64, (32,))
    """

    def __init__(self, membrane: CircularMembrane, mesh: np.ndarray, degree: int,
                 multiple: int) -> None:
        self.membrane, self.degree, self.multiple = membrane, degree, multiple
        self.mesh = np.asarray(mesh, dtype=float)
        self.m = m = self.mesh.size - 1
        self.n = n = membrane.n_states
        self.h = np.diff(self.mesh)
        self.nodes, self.C, self.end, self.basis = gauss_scheme(degree)
        d = degree
        #: Orbit phase of every unknown point, shape (m, d+1).
        self.s = self.mesh[:-1, None] + self.h[:, None] * self.nodes[None, :]
        self.size = m * (d + 1) * n
        x, phi, c = ca.SX.sym("x", n, d + 1), ca.SX.sym("phi", d), ca.SX.sym("c")
        f = ca.horzcat(*[membrane.ode(x[:, j + 1], phi[j]) for j in range(d)])
        res = ca.vec(ca.mtimes(x, ca.DM(self.C)) - c * f)
        block = ca.Function("colloc_block", [x, phi, c], [res, ca.jacobian(res, ca.vec(x))])
        self._block = block.map(m)
        self._pattern()

    def _pattern(self) -> None:
        """COO indices of the global Jacobian (block values first, then continuity)."""
        m, n, d = self.m, self.n, self.degree
        w = n * (d + 1)
        base = np.arange(m) * w
        r = np.arange(n * d)[:, None] + np.zeros((1, w), dtype=int)
        cc = np.zeros((n * d, 1), dtype=int) + np.arange(w)[None, :]
        rows = [(base[:, None, None] + r[None]).ravel()]
        cols = [(base[:, None, None] + cc[None]).ravel()]
        a = np.arange(n)
        cont_r = base[:, None] + n * d + a[None, :]  # (m, n)
        for k in range(d + 1):  # - end[k] * X_k
            rows.append(cont_r.ravel())
            cols.append((base[:, None] + k * n + a[None, :]).ravel())
        rows.append(cont_r.ravel())
        cols.append((np.roll(base, -1)[:, None] + a[None, :]).ravel())  # + x_{i+1,0}
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        self._cont_vals = np.concatenate([np.full(m * n, -e) for e in self.end]
                                         + [np.ones(m * n)])
        # CSC structure once; each Jacobian only permutes its values (m = 1 repeats entries)
        self._order = np.lexsort((rows, cols))
        self._indices = rows[self._order]
        self._indptr = np.concatenate([[0], np.cumsum(np.bincount(cols, minlength=self.size))])

    def times(self, omega: float) -> np.ndarray:
        """Time ``tau`` of every unknown point (interval starts and Gauss points), flattened.

        Parameters
        ----------
        omega : float
            Forcing angular frequency.

        Examples
        --------
        >>> import membrane as m
        >>> cs = collocation_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), 4, 2, 1)
        >>> round(float(cs.times(1.0)[3]), 12) == round(np.pi / 2, 12)
        True
        """
        return (self.multiple / omega) * self.s.ravel()

    def voltage(self, waveform: Waveform | PiecewiseWaveform) -> np.ndarray:
        """Voltage at the Gauss points, shape (d, m).

        Parameters
        ----------
        waveform : Waveform or PiecewiseWaveform
            The voltage.

        Examples
        --------
        >>> import membrane as m
        >>> cs = collocation_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), 4, 2, 1)
        >>> cs.voltage(m.Waveform(0.2, 0.0)).shape
        (2, 4)
        """
        theta = self.multiple * self.s[:, 1:].T
        return np.asarray(waveform.values(theta), dtype=float)

    def evaluate(self, z: np.ndarray, phi: np.ndarray,
                 omega: float) -> tuple[np.ndarray, np.ndarray]:
        """Global residual and the per-interval Jacobian blocks at the unknowns ``z``.

        Parameters
        ----------
        z : numpy.ndarray
            Unknowns, the states at the points of :attr:`s` (C order, length :attr:`size`).
        phi : numpy.ndarray
            Voltage at the Gauss points (:meth:`voltage`).
        omega : float
            Forcing angular frequency.

        Returns
        -------
        residual : numpy.ndarray
        blocks : numpy.ndarray
            Shape (m, n d, n (d+1)).

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0)
        >>> cs = collocation_system(mem, 4, 2, 1)
        >>> z = np.tile(mem.rest_state(mem.prestretch), 12)
        >>> r, b = cs.evaluate(z, cs.voltage(m.Waveform(0.0, 0.0)), 1.0)
        >>> float(np.max(np.abs(r))) < 1e-12, b.shape
        (True, (4, 4, 6))
        """
        m, n, d = self.m, self.n, self.degree
        x = z.reshape(m * (d + 1), n).T
        c = (self.multiple / omega) * self.h[None, :]
        res, jac = self._block(x, phi, c)
        res = np.asarray(res).T  # (m, n d)
        blocks = np.asarray(jac).reshape(n * d, m, n * (d + 1)).transpose(1, 0, 2)
        zz = z.reshape(m, d + 1, n)
        cont = np.roll(zz[:, 0, :], -1, axis=0) - np.einsum("k,ikn->in", self.end, zz)
        return np.concatenate([res, cont], axis=1).ravel(), blocks

    def jacobian(self, blocks: np.ndarray) -> Any:
        """The sparse global Jacobian (CSC) from the blocks of :meth:`evaluate`.

        Parameters
        ----------
        blocks : numpy.ndarray
            Per-interval Jacobian blocks.

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0)
        >>> cs = collocation_system(mem, 4, 2, 1)
        >>> _, b = cs.evaluate(np.tile(mem.rest_state(), 12), np.zeros((2, 4)), 1.0)
        >>> cs.jacobian(b).shape
        (24, 24)
        """
        from scipy.sparse import csc_matrix

        vals = np.concatenate([blocks.ravel(), self._cont_vals])[self._order]
        jac = csc_matrix((vals, self._indices, self._indptr), shape=(self.size, self.size))
        if self.m == 1:
            jac.sum_duplicates()
        return jac

    def monodromy(self, blocks: np.ndarray) -> np.ndarray:
        """Monodromy matrix: the product of the interval transfer matrices (condensed blocks).

        Parameters
        ----------
        blocks : numpy.ndarray
            Per-interval Jacobian blocks at the orbit.

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0, damping=0.1)
        >>> cs = collocation_system(mem, 16, 3, 1)
        >>> _, b = cs.evaluate(np.tile(mem.rest_state(), 64), np.zeros((3, 16)), 1.0)
        >>> bool(np.all(np.abs(np.linalg.eigvals(cs.monodromy(b))) < 1))
        True
        """
        n = self.n
        mono = np.eye(n)
        tail = np.kron(self.end[1:][None, :], np.eye(n))  # (n, n d)
        for blk in blocks:
            xc = -np.linalg.solve(blk[:, n:], blk[:, :n])
            mono = (self.end[0] * np.eye(n) + tail @ xc) @ mono
        return mono

    def newton(self, z: np.ndarray, phi: np.ndarray, omega: float, tol: float = 1e-12,
               max_iter: int = 40) -> tuple[np.ndarray, np.ndarray] | None:
        """Newton's method with the exact sparse Jacobian (None if it fails).

        Parameters
        ----------
        z : numpy.ndarray
            Start.
        phi : numpy.ndarray
            Voltage at the Gauss points.
        omega : float
            Forcing angular frequency.
        tol : float
            Tolerance on the step (relative to the unknowns).
        max_iter : int
            Largest number of iterations.

        Returns
        -------
        (z, blocks) or None

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0)
        >>> cs = collocation_system(mem, 4, 2, 1)
        >>> z, _ = cs.newton(np.tile([1.3, 0.0], 12), np.zeros((2, 4)), 1.0)
        >>> bool(np.allclose(z[::2], mem.prestretch))
        True
        """
        from scipy.sparse.linalg import splu

        z = np.array(z, dtype=float)
        limit = self.membrane.max_stretch
        stretch = np.zeros(self.size, dtype=bool)
        stretch[::self.n] = True
        for _ in range(max_iter):
            r, blocks = self.evaluate(z, phi, omega)
            if not (np.all(np.isfinite(r)) and np.all(np.isfinite(blocks))):
                return None
            try:
                step = splu(self.jacobian(blocks)).solve(r)
            except RuntimeError:  # singular
                return None
            scale = 1.0
            while True:
                new = z - scale * step
                if np.all(new[stretch] > 0) and np.all(new[stretch] < limit):
                    break
                scale *= 0.5
                if scale < 1e-6:
                    return None
            z = new
            if scale == 1.0 and np.linalg.norm(step) <= tol * (1 + np.linalg.norm(z)):
                r, blocks = self.evaluate(z, phi, omega)
                ok = np.all(np.isfinite(r)) and np.linalg.norm(r) <= 1e4 * tol * (
                    1 + np.linalg.norm(z))
                return (z, blocks) if ok else None
        return None

    def states_at(self, z: np.ndarray, s: np.ndarray) -> np.ndarray:
        """States of the collocation polynomials at orbit phases ``s`` (in [0, 2 pi]).

        Parameters
        ----------
        z : numpy.ndarray
            Unknowns.
        s : numpy.ndarray
            Orbit phases.

        Returns
        -------
        numpy.ndarray
            Shape (len(s), n).

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0)
        >>> cs = collocation_system(mem, 4, 2, 1)
        >>> x = cs.states_at(np.tile([1.0, 0.0], 12), np.array([0.3, 6.0]))
        >>> x.shape, bool(np.allclose(x, [[1.0, 0.0], [1.0, 0.0]]))
        ((2, 2), True)
        """
        s = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(self.mesh, s, side="right") - 1, 0, self.m - 1)
        u = (s - self.mesh[i]) / self.h[i]
        powers = u[:, None] ** np.arange(self.degree + 1)[None, :]
        weights = powers @ self.basis.T  # (len(s), d+1): l_r(u)
        zz = z.reshape(self.m, self.degree + 1, self.n)
        return np.einsum("pk,pkn->pn", weights, zz[i])

    def stretch_range(self, z: np.ndarray) -> tuple[float, float]:
        """Exact (min, max) of the stretch polynomials over the period.

        Parameters
        ----------
        z : numpy.ndarray
            Unknowns.

        Examples
        --------
        >>> import membrane as m
        >>> cs = collocation_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), 4, 2, 1)
        >>> [round(v, 12) for v in cs.stretch_range(np.tile([1.0, 0.0], 12))]
        [1.0, 1.0]
        """
        lam = z.reshape(self.m, self.degree + 1, self.n)[:, :, 0]
        lo, hi = math.inf, -math.inf
        for row in lam:
            p = np.polynomial.Polynomial(row @ self.basis)
            u = [0.0, 1.0] + [r.real for r in p.deriv().roots()
                              if abs(r.imag) < 1e-12 and 0 < r.real < 1]
            v = p(np.array(u))
            lo, hi = min(lo, float(v.min())), max(hi, float(v.max()))
        return lo, hi


@functools.lru_cache(maxsize=64)
def _cached_system(membrane: CircularMembrane, mesh: tuple[float, ...], degree: int,
                   multiple: int) -> CollocationSystem:
    return CollocationSystem(membrane, np.array(mesh), degree, multiple)


def collocation_system(membrane: CircularMembrane, mesh: int | np.ndarray, degree: int,
                       multiple: int, breaks: tuple[float, ...] = ()) -> CollocationSystem:
    """The (cached) :class:`CollocationSystem` on ``mesh`` intervals (or given mesh points).

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator.
    mesh : int or numpy.ndarray
        Number of intervals (uniform, refined to contain ``breaks``) or the mesh points.
    degree : int
        Gauss points per interval.
    multiple : int
        Orbit period in forcing periods.
    breaks : tuple of float
        Orbit phases that must be mesh points.

    Returns
    -------
    CollocationSystem

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0)
    >>> collocation_system(mem, 8, 3, 1) is collocation_system(mem, 8, 3, 1)
    True
    """
    pts = mesh_points(mesh, breaks) if isinstance(mesh, (int, np.integer)) else mesh
    return _cached_system(membrane, tuple(float(v) for v in pts), degree, multiple)
