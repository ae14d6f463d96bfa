"""Coarse-mesh fields on a fine mesh: the start subspace of the block eigen-solve.

The lowest stationary modes of a coarse model (3 mm for the 1 mm systems, a
few seconds) interpolated onto the fine mesh approximate the fine modes well
enough that a block shift-invert Krylov iteration started from them
(:func:`gyrorotor.solid.eigen.block_eigsh` with ``start=``) converges in a few
block solves (:meth:`gyrorotor.solid.model.SolidModel.stationary_modes`).

:func:`interpolation` locates each point's coarse element among the ``k``
nearest element centres (a KD-tree, then Newton on the isoparametric map,
keeping the candidate whose reference coordinates lie inside
[0, 1]^3 or closest to it) and evaluates that element's shape functions there,
all vectorised.  scikit-fem's ``Basis.probes`` does the same with a general
element finder that took 7.5 s for the 43,596 nodes of the symmetric 1 mm
mesh.  A point outside every coarse element (a curved boundary meshed
differently) takes the nearest element's values at the clipped reference
coordinates: a start subspace only has to approximate the modes.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["coarse_start", "interpolation"]


def _outside(X: np.ndarray) -> np.ndarray:
    """Distance of reference coordinates (3, n) from the unit cube, per point."""
    return np.max(np.maximum(np.maximum(-X, X - 1.0), 0.0), axis=0)


def _inverse_map(mapping, x: np.ndarray, cells: np.ndarray, iters: int = 8) -> np.ndarray:
    """Reference coordinates (3, n) of the points x (3, n) in the elements ``cells``.

    Newton on the isoparametric map, not clipped to the element (scikit-fem's
    ``invF`` clips and raises for a point outside), so a point outside its
    candidate element gets coordinates outside [0, 1]^3.
    """
    xx = x[:, :, None]
    X = np.full(xx.shape, 0.5)
    for _ in range(iters):
        dX = np.einsum("ijkl,jkl->ikl", mapping.invDF(X, cells), xx - mapping.F(X, cells))
        X = np.clip(X + dX, -1.0, 2.0)
        if np.max(np.abs(dX)) < 1e-13:
            break
    return X[:, :, 0]


def interpolation(basis, x: np.ndarray, candidates: int = 8) -> sp.csr_matrix:
    """Matrix P with ``P @ u`` the scalar field u of ``basis`` at the points ``x``.

    Parameters
    ----------
    basis : skfem.CellBasis
        Scalar basis of a hexahedral mesh (its nodal field is interpolated).
    x : ndarray, shape (3, npts)
        Points, in the units of the mesh.
    candidates : int
        Nearest element centres tried per point (>= 1).

    Returns
    -------
    scipy.sparse.csr_matrix, shape (npts, basis.N)

    Examples
    --------
    >>> from skfem import Basis, ElementHex2, MeshHex
    >>> b = Basis(MeshHex.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 1, 3),
    ...                               np.linspace(0, 2, 3)), ElementHex2())
    >>> u = b.doflocs[0] ** 2 + b.doflocs[1] * b.doflocs[2]  # quadratic: reproduced exactly
    >>> x = np.array([[0.3, 0.9], [0.25, 0.1], [1.7, 0.4]])
    >>> np.allclose(interpolation(b, x) @ u, x[0] ** 2 + x[1] * x[2])
    True
    """
    from scipy.spatial import cKDTree

    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[0] != 3:
        raise ValueError(f"x must have shape (3, npts), got {x.shape}")
    if isinstance(candidates, bool) or not isinstance(candidates, int) or candidates < 1:
        raise ValueError(f"candidates={candidates!r} is invalid: must be an int >= 1")
    mesh, mapping = basis.mesh, basis.mapping
    centres = np.asarray(mesh.p)[:, np.asarray(mesh.t)].mean(axis=1)
    k = min(candidates, centres.shape[1])
    _, near = cKDTree(centres.T).query(x.T, k=k)
    near = near.reshape(x.shape[1], k)
    npts = x.shape[1]
    cells = near[:, 0].copy()
    X = _inverse_map(mapping, x, cells)
    dist = _outside(X)
    for j in range(1, k):  # only the points not yet inside their element try the next one
        todo = np.nonzero(dist > 1e-9)[0]
        if todo.size == 0:
            break
        Xj = _inverse_map(mapping, x[:, todo], near[todo, j])
        dj = _outside(Xj)
        better = dj < dist[todo]
        idx = todo[better]
        cells[idx], X[:, idx], dist[idx] = near[idx, j], Xj[:, better], dj[better]
    X = np.clip(X, 0.0, 1.0)
    nb = basis.Nbfun
    vals = np.stack([basis.elem.lbasis(X, i)[0] for i in range(nb)])  # (nb, npts)
    rows = np.tile(np.arange(npts), nb)
    cols = np.asarray(basis.element_dofs)[:, cells].ravel()
    return sp.csr_matrix((vals.ravel(), (rows, cols)), shape=(npts, basis.N))


def coarse_start(coarse, fine, shapes: np.ndarray) -> np.ndarray:
    """Fine-model coordinates of coarse-model coordinate vectors (columns of ``shapes``).

    The nodal displacements ``coarse.matrices.expand @ shapes`` are
    interpolated onto the fine nodes and restricted to the fine free dofs; the
    6 rigid tip coordinates (translation and rotation of the tip body, the
    same on both meshes) are copied.

    Parameters
    ----------
    coarse, fine : SolidModel
        The same geometry on two meshes (the same tip kind).
    shapes : ndarray, shape (coarse ndof, k)
        Coarse coordinate vectors.

    Returns
    -------
    ndarray, shape (fine ndof, k)

    Examples
    --------
    >>> from gyrorotor.model.geometry import Material
    >>> from gyrorotor.model.sections import Rectangle
    >>> from gyrorotor.solid.model import SolidModel
    >>> args = (Rectangle(4e-3, 4e-3), 0.04, Material(70e9, 26.3e9, 2700.0))
    >>> c = SolidModel.from_geometry(*args, element_size=8e-3, element="hex20")
    >>> f = SolidModel.from_geometry(*args, element_size=4e-3, element="hex20")
    >>> coarse_start(c, f, c.stationary_modes(2).shapes).shape == (f.matrices.ndof, 2)
    True
    """
    cm, fm = coarse.matrices, fine.matrices
    extra_c = cm.ndof - cm.free.size
    extra_f = fm.ndof - fm.free.size
    if extra_c != extra_f:
        raise ValueError(f"coarse and fine models differ in their rigid coordinates "
                         f"({extra_c} and {extra_f})")
    shapes = np.asarray(shapes, dtype=float)
    if shapes.ndim != 2 or shapes.shape[0] != cm.ndof:
        raise ValueError(f"shapes must have shape ({cm.ndof}, k), got {shapes.shape}")
    P = interpolation(cm.basis, np.asarray(fm.basis.doflocs))
    u = (cm.expand @ shapes).reshape(-1, 3 * shapes.shape[1])  # node-major, (Nc, 3 k)
    uf = (P @ u).reshape(-1, shapes.shape[1])  # (3 Nf, k), dof 3 s + c
    out = np.empty((fm.ndof, shapes.shape[1]))
    out[:fm.free.size] = uf[fm.free]
    if extra_f:
        out[fm.free.size:] = shapes[cm.free.size:]
    return out
