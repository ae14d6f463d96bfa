"""A rigid tip body tied to the beam's end face (any tip body on any section).

The tip body is rigid with the 6 coordinates ``r = (a, theta)`` of its
attachment point, the end-face centre ``X0 = (0, 0, L)``.  A point ``X0 + s``
of the body, and every beam node on the end face, moves by

    u = a + theta x s + (1/2) theta x (theta x s) + ...      (exact rotation)

whose linear part ``u = T(s) r``, ``T(s) = [I, -[s]x]`` ties the face nodes.
In the rotating frame (spin W about E3, ``P = diag(1, 1, 0)``) the kinetic
energy of the body is ``(1/2) int rho |u' + W e3 x (X0 + s + u)|^2``.  Its
terms quadratic in r are those of :mod:`gyrorotor.solid.forms` with
``u = T r``:

- mass ``M_r = int rho T^T T`` (mass m, first moment m c, inertia tensor
  about the face centre, with the mass centre at the offset c = (0, 0, d)),
- gyroscopic ``G_r = 2 int rho T^T [e3]x T`` (the term ``rho u'.(e3 x u)``),
- spin softening ``C_r = int rho T^T P T`` and the centrifugal load
  ``f_r = int rho T^T P (X0 + s)``;

the terms ``rho u'.(e3 x X)`` are time derivatives and drop out.  One term
has no counterpart in the continuum forms: the centrifugal potential
``-W^2 int rho P X . u`` of the *quadratic* part of the rigid motion.  With
the end-face forces ``r_k = (K u0 - f)_k`` of the beam's static state (the
body's load reaches the beam there), and since both force systems together
are self-equilibrated, the total potential has the quadratic term
``(W^2 / 2) theta^T Q theta`` with

    Q = sum_k [sym(s_k r_k^T) - (s_k . r_k) I] - int rho [sym(s (P X)^T) - (s . P X) I],

the rigid body's stress stiffness (it joins K_sigma).  A rotation about E3
gets ``Q_33 = C_33``, i.e. no stiffness, as it must.

Every integral is quadratic in s, so a 6-point rule that matches the body's
mass, first and second moments integrates them exactly
(:func:`moment_points`).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from gyrorotor.model.geometry import Cylinder, Prism, TipBody

__all__ = ["RigidTip", "moment_points", "rigid_stress_stiffness", "tie"]

_E3X = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])  # v . (e3 x u) = v^T _E3X u
_P = np.diag([1.0, 1.0, 0.0])


def _cross(s: np.ndarray) -> np.ndarray:
    """``[s]x`` with ``[s]x v = s x v``."""
    return np.array([[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]])


def moment_points(body: TipBody) -> tuple[np.ndarray, np.ndarray]:
    """Six points and weights with the body's mass, first and second moments.

    Coordinates ``s`` are relative to the end-face centre; the body occupies
    ``0 <= s3 <= body.length``.  The points are ``c +- sqrt(3 lambda_i) e_i``
    on the principal axes of the mass distribution (variances lambda_i),
    each of weight m / 6: every polynomial of degree <= 2 integrates exactly.

    Parameters
    ----------
    body : Prism or Cylinder
        The tip body.

    Returns
    -------
    (ndarray (6, 3), ndarray (6,))
        Points in m and weights in kg.

    Examples
    --------
    >>> s, w = moment_points(Prism(0.01, 0.02, 0.03, 1000.0))
    >>> round(float(w.sum()), 9), np.round(w @ s, 12).tolist()  # mass, first moment
    (0.006, [0.0, 0.0, 3e-05])
    """
    if not isinstance(body, Prism | Cylinder):
        raise TypeError(f"body must be a Prism or a Cylinder, got {body!r}")
    m = body.mass
    j = np.asarray(body.inertia)  # about the mass centre
    var = (j.sum() - 2 * j) / (2 * m)  # J11 = m (var2 + var3), ...
    centre = np.array([0.0, 0.0, body.length / 2])
    pts = []
    for i in range(3):
        e = np.zeros(3)
        e[i] = np.sqrt(3 * var[i])
        pts += [centre + e, centre - e]
    return np.array(pts), np.full(6, m / 6)


class RigidTip:
    """Rigid-body matrices of a tip body about the end-face centre (6 x 6, SI, unit speed).

    Coordinates ``(a1, a2, a3, theta1, theta2, theta3)``; see the module docstring.

    Parameters
    ----------
    body : Prism or Cylinder
        The tip body.
    length : float
        Beam length L, m (the face centre is ``(0, 0, L)``).

    Attributes
    ----------
    M, G, C : ndarray (6, 6)
        Mass, gyroscopic (skew), spin softening.
    f : ndarray (6,)
        Centrifugal load at 1 rad/s.
    Q_body : ndarray (3, 3)
        The body's part of the rotational stress stiffness Q.

    Examples
    --------
    >>> tip = RigidTip(Prism(0.01, 0.02, 0.02, 1000.0), 0.08)
    >>> round(float(tip.M[0, 0]) * 1e3, 6), round(float(tip.M[0, 4] / tip.M[0, 0]), 6)  # m, d
    (4.0, 0.005)
    >>> bool(np.isclose(tip.Q_body[2, 2], tip.C[5, 5]))  # rotation about E3: Q - C = 0
    True
    """

    def __init__(self, body: TipBody, length: float) -> None:
        s, w = moment_points(body)
        x0 = np.array([0.0, 0.0, float(length)])
        self.M = np.zeros((6, 6))
        self.G = np.zeros((6, 6))
        self.C = np.zeros((6, 6))
        self.f = np.zeros(6)
        self.Q_body = np.zeros((3, 3))
        for sk, wk in zip(s, w, strict=True):
            T = np.hstack([np.eye(3), -_cross(sk)])
            px = _P @ (x0 + sk)
            self.M += wk * T.T @ T
            self.G += 2 * wk * T.T @ _E3X @ T
            self.C += wk * T.T @ _P @ T
            self.f += wk * T.T @ px
            sym = 0.5 * (np.outer(sk, px) + np.outer(px, sk))
            self.Q_body -= wk * (sym - (sk @ px) * np.eye(3))


def tie(points: np.ndarray, face: np.ndarray, length: float, keep: np.ndarray) -> sp.csr_matrix:
    """Expansion ``u = E q``: the kept nodal dofs pass, the face dofs follow the rigid body.

    Parameters
    ----------
    points : ndarray (3, nnodes)
        Node coordinates, m (dof ``3 s + c``).
    face : ndarray of int
        Nodes on the end face x3 = L.
    length : float
        Beam length L, m.
    keep : ndarray of int
        Nodal dofs that stay coordinates (neither clamped nor on the face).

    Returns
    -------
    scipy.sparse.csr_matrix, shape (3 nnodes, keep.size + 6)
        The last 6 columns are ``(a, theta)``.

    Examples
    --------
    >>> pts = np.array([[0.0, 1.0], [0.0, 0.0], [1.0, 1.0]])  # two nodes on the face x3 = 1
    >>> E = tie(pts, np.array([0, 1]), 1.0, np.array([], dtype=int)).toarray()
    >>> float(E[4, 5])  # u2 of the node at x1 = 1 from theta3: (e3 x e1) . e2
    1.0
    """
    n = points.shape[1]
    nk = keep.size
    rows = [keep]
    cols = [np.arange(nk)]
    vals = [np.ones(nk)]
    s = points[:, face].T - [0.0, 0.0, length]
    for c in range(3):  # translation
        rows.append(3 * face + c)
        cols.append(np.full(face.size, nk + c))
        vals.append(np.ones(face.size))
    # u = -[s]x theta: the (c, j) entry of -[s]x
    for c in range(3):
        for j in range(3):
            v = np.array([-_cross(sk)[c, j] for sk in s])
            nz = v != 0
            rows.append(3 * face[nz] + c)
            cols.append(np.full(int(nz.sum()), nk + 3 + j))
            vals.append(v[nz])
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(3 * n, nk + 6))


def rigid_stress_stiffness(points: np.ndarray, face: np.ndarray, length: float,
                           reaction: np.ndarray, tip: RigidTip) -> np.ndarray:
    """The rotational stress stiffness Q (3 x 3, unit speed) of the module docstring.

    Parameters
    ----------
    points : ndarray (3, nnodes)
        Node coordinates, m.
    face : ndarray of int
        Nodes on the end face.
    length : float
        Beam length L, m.
    reaction : ndarray (3 nnodes,)
        ``K u0 - f`` of the beam at 1 rad/s (nonzero on the face only).
    tip : RigidTip
        The body's matrices.

    Returns
    -------
    ndarray (3, 3)

    Examples
    --------
    >>> tip = RigidTip(Cylinder(0.01, 0.02, 1000.0), 0.05)
    >>> pts = np.zeros((3, 1))
    >>> Q = rigid_stress_stiffness(pts, np.array([0]), 0.05, np.zeros(3), tip)
    >>> bool(np.allclose(Q, tip.Q_body))
    True
    """
    s = points[:, face].T - [0.0, 0.0, length]
    r = reaction.reshape(-1, 3)[face]
    sym = 0.5 * (s.T @ r + r.T @ s)
    return sym - np.sum(s * r) * np.eye(3) + tip.Q_body
