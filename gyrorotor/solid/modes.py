"""Stationary modes of the 3-D model and their kinds from the modal energy.

The kinetic energy of a mode is split over the rigid motions of its
cross-section planes: mean displacement along E1 (``"bending-1"``: bending in
the (1, 3) plane, stiffness E I11, like the beam model's u1), along E2
(``"bending-2"``), along E3 (``"axial"``) and the mean rotation about E3
(``"torsion"``).  The largest share names the mode.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

if TYPE_CHECKING:
    from gyrorotor.solid.model import SolidModel

__all__ = ["KINDS", "Kind", "SolidModes", "classify", "energy_shares", "modes_plot"]

Kind = Literal["bending-1", "bending-2", "axial", "torsion"]
KINDS: tuple[str, ...] = ("bending-1", "bending-2", "axial", "torsion")


def _nodal(model: SolidModel, vector: np.ndarray) -> np.ndarray:
    """Nodal displacement ``(3, nnodes)`` of a coordinate vector (zeros at the clamp)."""
    return (model.matrices.expand @ vector).reshape(-1, 3).T


def energy_shares(model: SolidModel, vector: np.ndarray) -> dict[str, float]:
    """Shares of the kinetic energy in the four rigid section motions (sum to 1).

    Parameters
    ----------
    model : SolidModel
        The model.
    vector : ndarray
        A mode on the free dofs (real or complex).

    Returns
    -------
    dict of str to float
        ``{"bending-1", "bending-2", "axial", "torsion"}``.

    Examples
    --------
    >>> from gyrorotor.model.geometry import Material
    >>> from gyrorotor.model.sections import Rectangle
    >>> from gyrorotor.solid.model import SolidModel
    >>> m = SolidModel.from_geometry(Rectangle(4e-3, 4e-3), 0.04,
    ...                              Material(70e9, 26.3e9, 2700.0), element_size=4e-3)
    >>> s = energy_shares(m, m.stationary_modes(1).shapes[:, 0])
    >>> bool(s["bending-1"] + s["bending-2"] > 0.99)
    True
    """
    u = _nodal(model, vector)
    pts = np.asarray(model.matrices.basis.doflocs)
    w = model.matrices.node_mass
    z = np.round(pts[2] / model.mesh.length, 10)
    _, station = np.unique(z, return_inverse=True)  # the cross-section plane of each node

    def per_station(v):  # sum over each station's nodes, complex values allowed
        re = np.bincount(station, weights=np.real(v))
        return re + 1j * np.bincount(station, weights=np.imag(v)) if np.iscomplexobj(v) else re

    W, J = per_station(w), per_station(w * (pts[0] ** 2 + pts[1] ** 2))
    e = {"bending-1": per_station(w * u[0]), "bending-2": per_station(w * u[1]),
         "axial": per_station(w * u[2]),
         "torsion": per_station(w * (pts[0] * u[1] - pts[1] * u[0]))}
    e = {k: float(np.sum(np.abs(v) ** 2 / (J if k == "torsion" else W))) for k, v in e.items()}
    total = sum(e.values()) or 1.0
    return {k: v / total for k, v in e.items()}


def classify(model: SolidModel, vector: np.ndarray) -> str:
    """Kind of a mode: the rigid section motion with the largest energy share.

    Parameters
    ----------
    model : SolidModel
        The model.
    vector : ndarray
        A mode on the free dofs.

    Returns
    -------
    str
        One of ``"bending-1"``, ``"bending-2"``, ``"axial"``, ``"torsion"``.

    Examples
    --------
    >>> from gyrorotor.model.geometry import Material
    >>> from gyrorotor.model.sections import Rectangle
    >>> from gyrorotor.solid.model import SolidModel
    >>> m = SolidModel.from_geometry(Rectangle(4e-3, 6e-3), 0.04,
    ...                              Material(70e9, 26.3e9, 2700.0), element_size=4e-3)
    >>> classify(m, m.stationary_modes(1).shapes[:, 0])  # softer along E1
    'bending-1'
    """
    shares = energy_shares(model, vector)
    return max(shares, key=shares.get)


@dataclass(frozen=True, eq=False)
class SolidModes:
    """Stationary modes of a :class:`~gyrorotor.solid.model.SolidModel`.

    Attributes
    ----------
    frequencies : ndarray
        Nondimensional natural frequencies (beam scale, Eq. 2.10), ascending.
    frequencies_hz : ndarray
        The same in Hz.
    kinds : tuple of str
        ``"bending-1"``, ``"bending-2"``, ``"torsion"`` or ``"axial"``.
    shapes : ndarray, shape (ndof, count)
        M-orthonormal mode shapes on the free dofs.
    model : SolidModel
        The model (for plotting).
    residuals : ndarray or None
        Relative residuals ``|K x - lambda M x| / |K x|`` of the shapes (the
        eigen-solve stops at :data:`gyrorotor.solid.model.MODE_TOL` on the
        shift-inverted problem; ARPACK raises if it does not converge).
    method : str or None
        Eigen-solver that ran: ``"arpack"`` or ``"block"`` (block Krylov from
        a coarse model's modes, :meth:`SolidModel.stationary_modes`).

    Examples
    --------
    >>> import numpy as np
    >>> m = SolidModes(np.array([1.0]), np.array([434.6]), ("torsion",), np.eye(1), None)
    >>> m.kinds[0]
    'torsion'
    """

    frequencies: np.ndarray
    frequencies_hz: np.ndarray
    kinds: tuple[str, ...]
    shapes: np.ndarray
    model: object
    residuals: np.ndarray | None = None
    method: str | None = None

    def plot(self, index: int = 0, ax=None):
        """Deformed mesh of mode ``index`` coloured by displacement (Figs. 4.2-4.3 style).

        Parameters
        ----------
        index : int
            Mode number (0-based).
        ax : matplotlib 3-D Axes, optional
            Axes to draw on.

        Returns
        -------
        matplotlib.axes.Axes
        """
        return modes_plot(self, index, ax=ax)


def _body_faces(body, length: float, r: np.ndarray, scale: float) -> list[np.ndarray]:
    """Faces (mm) of the rigid tip body displaced by ``u = a + theta x s`` (times ``scale``)."""
    from gyrorotor.model.geometry import Prism

    if isinstance(body, Prism):
        x = np.array([-1, 1, 1, -1]) * body.size1 / 2
        y = np.array([-1, -1, 1, 1]) * body.size2 / 2
    else:
        t = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
        x, y = body.diameter / 2 * np.cos(t), body.diameter / 2 * np.sin(t)
    rings = [np.column_stack([x, y, np.full(x.size, z)]) for z in (0.0, body.length)]
    a, theta = np.real(r[:3]), np.real(r[3:])

    def moved(s):
        return (s + scale * (a + np.cross(theta, s)) + [0.0, 0.0, length]) * 1e3

    lo, hi = moved(rings[0]), moved(rings[1])
    n = x.size
    sides = [np.array([lo[k], lo[(k + 1) % n], hi[(k + 1) % n], hi[k]]) for k in range(n)]
    return [lo, hi, *sides]


def modes_plot(modes: SolidModes, index: int = 0, ax=None):
    """Surface of the deformed beam and tip body for one mode, coloured by |u|.

    Parameters
    ----------
    modes : SolidModes
        Modes with their model.
    index : int
        Mode number (0-based).
    ax : matplotlib 3-D Axes, optional
        Axes to draw on.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from gyrorotor.model.geometry import Material
    >>> from gyrorotor.model.sections import Rectangle
    >>> from gyrorotor.solid.model import SolidModel
    >>> m = SolidModel.from_geometry(Rectangle(4e-3, 4e-3), 0.04,
    ...                              Material(70e9, 26.3e9, 2700.0), element_size=4e-3)
    >>> ax = m.stationary_modes(1).plot(0)
    >>> ax.get_zlabel()
    'x3 (mm)'
    """
    import matplotlib.pyplot as plt
    from matplotlib import cm

    if ax is None:
        fig = plt.figure(figsize=(4.2, 5.6), layout="constrained")
        ax = fig.add_subplot(projection="3d")
    model = modes.model
    u = _nodal(model, modes.shapes[:, index])
    mesh = model.mesh
    nv = mesh.points.shape[1]
    disp = u[:, :nv]  # vertices come first in the scalar dof numbering
    amp = np.abs(disp).max() or 1.0
    scale = 0.15 * mesh.length / amp
    p = (mesh.points + scale * disp) * 1e3
    # boundary faces of the hexahedra (faces used by one element only)
    faces = np.array([[0, 1, 4, 2], [0, 1, 5, 3], [0, 2, 6, 3], [1, 4, 7, 5],
                      [2, 4, 7, 6], [3, 5, 7, 6]])
    f = mesh.cells[faces].transpose(2, 0, 1).reshape(-1, 4)
    key = np.sort(f, axis=1)
    _, idx, counts = np.unique(key, axis=0, return_index=True, return_counts=True)
    outer = f[idx[counts == 1]]
    mag = np.linalg.norm(disp, axis=0)[outer].mean(axis=1) / np.linalg.norm(disp, axis=0).max()
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    coll = Poly3DCollection(p.T[outer], facecolors=cm.jet(mag), edgecolors="k", linewidths=0.1)
    ax.add_collection3d(coll)
    body = model.matrices.rigid
    if body is not None:  # the rigid tip body, moved by its 6 coordinates
        faces_b = _body_faces(body, model.mesh.length, modes.shapes[-6:, index], scale)
        ax.add_collection3d(Poly3DCollection(faces_b, facecolors="0.6", edgecolors="k",
                                             linewidths=0.3, alpha=0.6))
        p = np.hstack([p, np.vstack(faces_b).T])
    lo, hi = p.min(axis=1), p.max(axis=1)
    span = (hi - lo).max() / 2
    mid = (hi + lo) / 2
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid, strict=True):
        setter(c - span, c + span)
    ax.set_xlabel("x1 (mm)")
    ax.set_ylabel("x2 (mm)")
    ax.set_zlabel("x3 (mm)")
    ax.set_title(f"mode {index + 1}: {modes.kinds[index]}, {modes.frequencies_hz[index]:.1f} Hz"
                 "\ncolour |u|: blue 0, red max", fontsize=8)
    return ax
