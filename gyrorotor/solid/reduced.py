"""The reduced 3-D model as a beam-style :class:`~gyrorotor.model.discretisation.Discretisation`.

The solid's displacement is ``u = V q`` with V the first m stationary modes
plus the static centrifugal shape (M-orthonormalised).  In nondimensional
time (beam scale of Eq. 2.10) the reduced equation is the beam model's

    M q'' + W G q' + (K - W^2 C) q = 0,   C = V^T (C_spin - K_sigma) V,

so every analysis of :mod:`gyrorotor.analysis` (critical speeds, tracked
sweeps, divergence and flutter intervals, veering) runs on it unchanged.
The beam fields are section averages: u1, u2 the mass-weighted mean
transverse displacement of the nodes of a cross-section plane, theta1,
theta2 the least-squares rotations of that plane (``u3 = theta1 x2 -
theta2 x1``), all divided by L; stations between planes interpolate linearly.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from gyrorotor.model.discretisation import Discretisation
from gyrorotor.model.params import BeamTipBody

__all__ = ["ReducedSolid", "section_rows"]


def section_rows(points: np.ndarray, weights: np.ndarray, length: float,
                 expand: sp.spmatrix) -> tuple[np.ndarray, dict[str, sp.csr_matrix]]:
    """Plane positions (nondimensional) and rows of the section fields on the coordinates.

    Parameters
    ----------
    points : ndarray, shape (3, nnodes)
        Coordinates of the scalar dofs (nodes), m.
    weights : ndarray, shape (nnodes,)
        Nodal mass weights (row sums of the scalar mass matrix).
    length : float
        Beam length L, m.
    expand : scipy.sparse matrix, shape (3 nnodes, ncoords)
        Nodal displacement of the coordinates (``Matrices.expand``).

    Returns
    -------
    (ndarray, dict)
        Stations ``x3 / L`` of the beam's planes and, per field, a sparse
        matrix ``(nplanes, ncoords)``.

    Examples
    --------
    >>> p = np.array([[-1.0, 1.0, -1.0, 1.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0]])
    >>> x, rows = section_rows(p, np.ones(4), 1.0, sp.identity(12, format="csr"))
    >>> x.tolist(), rows["u1"].toarray()[1, [6, 9]].tolist()
    ([0.0, 1.0], [0.5, 0.5])
    """
    z = np.round(points[2] / length, 10)
    stations = np.unique(z[z <= 1.0 + 1e-12])
    index = np.searchsorted(stations, z)
    on = z <= 1.0 + 1e-12
    nodes = np.nonzero(on)[0]
    plane = index[nodes]
    w = weights[nodes]
    x1, x2 = points[0, nodes], points[1, nodes]
    total = np.bincount(plane, w, stations.size)
    j2 = np.maximum(np.bincount(plane, w * x2 * x2, stations.size), 1e-300)
    j1 = np.maximum(np.bincount(plane, w * x1 * x1, stations.size), 1e-300)
    rows = {}
    for name, comp, coeff in (
        ("u1", 0, w / total[plane] / length),
        ("u2", 1, w / total[plane] / length),
        ("theta1", 2, w * x2 / j2[plane]),
        ("theta2", 2, -w * x1 / j1[plane]),
    ):
        full = sp.csr_matrix((coeff, (plane, 3 * nodes + comp)),
                             shape=(stations.size, 3 * points.shape[1]))
        rows[name] = (full @ expand).tocsr()
    return stations, rows


class ReducedSolid(Discretisation):
    """Reduced 3-D model in the beam vocabulary (see the module docstring).

    Parameters
    ----------
    params : BeamTipBody
        Beam parameters of the same geometry (their scales define W).
    M, G, K, C, K_shear : ndarray
        Reduced matrices (nondimensional time; K_shear is the transverse
        shear part of K).
    stations : ndarray
        Plane positions ``x3 / L``.
    rows : dict of str to ndarray
        Section-field rows on the reduced coordinates, ``(nplanes, m)``
        (dense).

    Examples
    --------
    >>> import numpy as np
    >>> from gyrorotor.model.params import SYMMETRIC
    >>> eye = np.eye(2)
    >>> r = ReducedSolid(SYMMETRIC, eye, 0 * eye, eye, 0 * eye, 0 * eye, np.array([0.0, 1.0]),
    ...                  {f: np.ones((2, 2)) for f in ("u1", "u2", "theta1", "theta2")})
    >>> r.field_rows("u1", 0.5).tolist()
    [1.0, 1.0]
    """

    method = "solid"

    def __init__(self, params: BeamTipBody, M, G, K, C, K_shear, stations, rows) -> None:
        super().__init__(params, M, G, K, C, K_shear, tuple(f"q{i}" for i in range(len(M))))
        self.stations = np.asarray(stations, dtype=float)
        self.rows = rows

    def field_rows(self, field, x, derivative: int = 0) -> np.ndarray:
        """Rows of a section field at stations ``x`` (linear between planes).

        Parameters
        ----------
        field : {"u1", "u2", "theta1", "theta2"}
            Section field.
        x : float or array_like
            Stations in [0, 1].
        derivative : int
            0 (the field) or 1 (its x-derivative, by central differences of
            the plane values).
        """
        if field not in self.rows:
            raise ValueError(f"field={field!r} is unknown; valid: {tuple(self.rows)}")
        if derivative not in (0, 1):
            raise ValueError(f"derivative={derivative!r} is invalid: the solid gives 0 or 1")
        data = self.rows[field]
        if derivative == 1:
            data = np.gradient(data, self.stations, axis=0)
        xs = np.atleast_1d(np.asarray(x, dtype=float))
        if np.any((xs < 0) | (xs > 1)):
            raise ValueError(f"x={x!r} is invalid: stations must be in [0, 1]")
        out = np.stack([np.interp(xs, self.stations, data[:, j]) for j in range(data.shape[1])],
                       axis=1)
        return out[0] if np.ndim(x) == 0 else out
