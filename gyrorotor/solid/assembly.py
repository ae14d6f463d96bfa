"""Assembly of the rotating-frame matrices of :mod:`gyrorotor.solid.forms` (SI units).

Every energy term is assembled region by region (beam, tip body) with its
own material, then restricted to the free dofs (the face x3 = 0 is clamped
to the rotating frame).  The pre-stress of K_sigma is the static centrifugal
state ``K u0 = f`` at the unit speed 1 rad/s; K_sigma at speed W is
``W^2 K_sigma``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp

from gyrorotor.model.geometry import TipBody
from gyrorotor.solid.mesh import SolidMesh
from gyrorotor.solid.rigid import _E3X, RigidTip, rigid_stress_stiffness, tie
from gyrorotor.solid.solvers import SolverName, factorize

__all__ = ["ElementKind", "Matrices", "RegionMaterial", "assemble", "element"]

#: ``"hex27"``: 27-node Lagrange hexahedron; ``"hex20"``: 20-node serendipity.
ElementKind = Literal["hex27", "hex20"]


@dataclass(frozen=True)
class RegionMaterial:
    """Isotropic linear-elastic material of one region (SI units).

    Parameters
    ----------
    E : float
        Young's modulus, Pa.
    nu : float
        Poisson's ratio.
    density : float
        kg/m^3.

    Examples
    --------
    >>> m = RegionMaterial(68.9e9, 0.325, 2710.0)
    >>> round(m.mu / 1e9, 3)  # = G
    26.0
    """

    E: float
    nu: float
    density: float

    @property
    def lam(self) -> float:
        """First Lame constant, Pa."""
        return self.E * self.nu / ((1 + self.nu) * (1 - 2 * self.nu))

    @property
    def mu(self) -> float:
        """Shear modulus, Pa."""
        return self.E / (2 * (1 + self.nu))


@dataclass(frozen=True, eq=False)
class Matrices:
    """Sparse rotating-frame matrices on the free dofs (SI units).

    ``M u'' + W G u' + (K + W^2 (K_sigma - C)) u = W^2 f`` with W in rad/s.

    Attributes
    ----------
    M, K, G, C, K_sigma, K_shear : scipy.sparse.csr_matrix
        Mass, stiffness, gyroscopic (skew), spin softening, stress stiffness
        at 1 rad/s, transverse-shear part of K.
    f : ndarray
        Centrifugal load at 1 rad/s, N.
    u0 : ndarray
        Static centrifugal displacement at 1 rad/s, m.
    free : ndarray of int
        Global dof numbers of the free nodal dofs (not clamped, not tied).
    basis : skfem.Basis
        Scalar basis of the whole mesh (global node numbering).
    lu : gyrorotor.solid.solvers.Factorisation
        Factorisation of K (reused by the eigen-solvers); ``lu.name`` is the
        sparse solver that ran.
    node_mass : ndarray
        Diagonal of the scalar mass matrix per node (positive weights).
    expand : scipy.sparse.csr_matrix
        Nodal displacement ``u = expand @ q`` of a coordinate vector q (the
        selection of the free dofs, plus the rigid tie of the end face).
    rigid : Prism, Cylinder or None
        The rigid tip body, whose 6 coordinates ``(a, theta)`` come last.

    Examples
    --------
    >>> from gyrorotor.model.sections import Rectangle
    >>> from gyrorotor.solid.mesh import build_mesh
    >>> mesh = build_mesh(Rectangle(2e-3, 2e-3), 0.01, None, 1e-3)
    >>> mats = assemble(mesh, RegionMaterial(70e9, 0.3, 2700.0), None)
    >>> mats.M.shape == mats.K.shape
    True
    """

    M: sp.csr_matrix
    K: sp.csr_matrix
    G: sp.csr_matrix
    C: sp.csr_matrix
    K_sigma: sp.csr_matrix
    K_shear: sp.csr_matrix
    f: np.ndarray
    u0: np.ndarray
    free: np.ndarray
    basis: object
    lu: object
    node_mass: np.ndarray
    expand: sp.csr_matrix
    rigid: object = None

    @property
    def solver(self) -> str:
        """The sparse factorisation that ran: ``"pardiso"``, ``"cholmod"`` or ``"superlu"``."""
        return self.lu.name

    @property
    def ndof(self) -> int:
        """Number of free dofs."""
        return self.M.shape[0]

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``K^-1 b`` with one step of iterative refinement (the tip block is stiff).

        Parameters
        ----------
        b : ndarray
            Right-hand side(s) on the coordinates (columns for several).

        Returns
        -------
        ndarray
        """
        return self.lu.solve(b)


def element(kind: ElementKind):
    """The scikit-fem vector element of ``kind``.

    Parameters
    ----------
    kind : {"hex27", "hex20"}
        27-node Lagrange or 20-node serendipity hexahedron.

    Returns
    -------
    skfem.ElementVector

    Examples
    --------
    >>> element("hex20").dim
    3
    """
    from skfem import ElementHex2, ElementHexS2, ElementVector

    if kind == "hex27":
        return ElementVector(ElementHex2())
    if kind == "hex20":
        return ElementVector(ElementHexS2())
    raise ValueError(f"element={kind!r} is unknown; valid: 'hex27', 'hex20'")


def _scalar_terms(b, mat, u0_nodal):
    """Element matrices of one region from the scalar basis ``b``, vectorised over elements.

    Returns ``(mass, grads, stress_stiffness, load)``: ``rho int phi_a phi_b``,
    ``int d_c phi_a d_d phi_b`` (shape (nel, 27, 27, 3, 3)), ``int sigma0_kl
    d_k phi_a d_l phi_b`` (None without ``u0_nodal``) and ``int rho x_c phi_a``.
    """
    nb = len(b.basis)
    val = np.stack([np.asarray(b.basis[a][0]) for a in range(nb)])  # (nb, nel, nq)
    grd = np.stack([b.basis[a][0].grad for a in range(nb)])  # (nb, 3, nel, nq)
    dx = b.dx  # (nel, nq)
    nel, nq = dx.shape
    V = val.transpose(1, 0, 2)  # (nel, nb, nq)
    mass = mat.density * np.einsum("eaq,ebq->eab", V * dx[:, None], V)
    X = grd.transpose(2, 0, 1, 3).reshape(nel, 3 * nb, nq)  # rows (a, c)
    grads = np.einsum("eiq,ejq->eij", X * dx[:, None], X).reshape(nel, nb, 3, nb, 3)
    grads = grads.transpose(0, 1, 3, 2, 4)  # (nel, a, b, c, d)
    x = np.asarray(b.global_coordinates())  # (3, nel, nq)
    load = mat.density * np.einsum("ceq,eaq->eac", x[:2] * dx, V)
    ks = None
    if u0_nodal is not None:
        u = u0_nodal[:, b.element_dofs]  # (3, nb, nel)
        gu = np.einsum("cae,akeq->ckeq", u, grd)  # d u_c / d x_k
        eps = 0.5 * (gu + gu.transpose(1, 0, 2, 3))
        tr = eps[0, 0] + eps[1, 1] + eps[2, 2]
        sigma = 2 * mat.mu * eps + mat.lam * tr * np.eye(3)[:, :, None, None]
        Y = np.einsum("kleq,eakq->ealq", sigma * dx, X.reshape(nel, nb, 3, nq))
        ks = np.einsum("ealq,eblq->eab", Y, X.reshape(nel, nb, 3, nq))
    return mass, grads, ks, load


def _scatter(edofs: np.ndarray, data: np.ndarray, n: int) -> sp.csr_matrix:
    """Global scalar matrix from element matrices ``data`` (nel, nb, nb)."""
    nb = edofs.shape[0]
    rows = np.repeat(edofs.T, nb, axis=1).ravel()
    cols = np.tile(edofs.T, (1, nb)).ravel()
    return sp.coo_matrix((data.ravel(), (rows, cols)), shape=(n, n)).tocsr()




def _blocks(grads: np.ndarray, mat: RegionMaterial) -> tuple[list, list]:
    """Element data of the 3 x 3 component blocks of K and of K_shear.

    ``K_cd = lambda g_cd + mu g_dc + delta_cd mu sum_k g_kk`` and, with
    ``eps_p3 = (d3 u_p + dp u3) / 2``, ``K_shear = 4 mu sum_p eps_p3 eps_p3``.
    """
    lam, mu = mat.lam, mat.mu
    tr = grads[..., 0, 0] + grads[..., 1, 1] + grads[..., 2, 2]
    K = [[lam * grads[..., c, d] + mu * grads[..., d, c] + (mu * tr if c == d else 0.0)
          for d in range(3)] for c in range(3)]
    S = [[None] * 3 for _ in range(3)]
    for p in (0, 1):
        S[p][p] = mu * grads[..., 2, 2]
        S[p][2] = mu * grads[..., 2, p]
        S[2][p] = mu * grads[..., p, 2]
    S[2][2] = mu * (grads[..., 0, 0] + grads[..., 1, 1])
    return K, S


def _kron_blocks(blocks: list) -> sp.csr_matrix:
    out = 0
    for c in range(3):
        for d in range(3):
            if blocks[c][d] is None or isinstance(blocks[c][d], int):
                continue
            e_cd = sp.coo_matrix(([1.0], ([c], [d])), shape=(3, 3))
            out = out + sp.kron(blocks[c][d], e_cd)
    return out.tocsr()


def _vectorised(skmesh, mesh, materials, kind, intorder):
    """Global vector matrices (dof ``3 s + c``) by Kronecker products of scalar ones."""
    from skfem import Basis, ElementHex2, ElementHexS2

    scalar = ElementHex2() if kind == "hex27" else ElementHexS2()
    whole = Basis(skmesh, scalar, intorder=intorder)
    n = whole.N
    Ms = 0
    Kb = [[0] * 3 for _ in range(3)]
    Sb = [[0] * 3 for _ in range(3)]
    f = np.zeros((n, 3))
    bases = []
    for r, mat in enumerate(materials):
        cells = np.nonzero(mesh.region == r)[0]
        if cells.size == 0:
            continue
        if mat is None:
            raise ValueError("the mesh has a tip body but tip=None")
        b = Basis(skmesh, scalar, intorder=intorder, elements=cells, dofs=whole.dofs)
        bases.append((b, mat))
        mass, grads, _, load = _scalar_terms(b, mat, None)
        edofs = b.element_dofs
        Ms = Ms + _scatter(edofs, mass, n)
        K, S = _blocks(grads, mat)
        for c in range(3):
            for d in range(3):
                Kb[c][d] = Kb[c][d] + _scatter(edofs, K[c][d], n)
                if r == 0 and S[c][d] is not None:
                    Sb[c][d] = Sb[c][d] + _scatter(edofs, S[c][d], n)
        for c in (0, 1):
            np.add.at(f[:, c], edofs.T.ravel(), load[..., c].ravel())
    eye, plane = sp.identity(3), sp.diags([1.0, 1.0, 0.0])
    terms = {"M": sp.kron(Ms, eye), "K": _kron_blocks(Kb), "G": 2.0 * sp.kron(Ms, _E3X),
             "C": sp.kron(Ms, plane), "K_shear": _kron_blocks(Sb)}
    return whole, bases, terms, f.ravel()


def _stress_stiffness(bases, u0_full: np.ndarray, n: int) -> sp.csr_matrix:
    nodal = u0_full.reshape(-1, 3).T
    S = 0
    for b, mat in bases:
        _, _, ks, _ = _scalar_terms(b, mat, nodal)
        S = S + _scatter(b.element_dofs, ks, n)
    return sp.kron(S, sp.identity(3)).tocsr()


def _forms(skmesh, mesh, materials, kind, intorder):
    """The same matrices from the scikit-fem forms of :mod:`gyrorotor.solid.forms`.

    Slow (one kernel call per pair of the 81 local vector functions) but the
    definition; the dofs are renumbered to ``3 s + c`` like :func:`_vectorised`.
    """
    from skfem import Basis, asm

    from gyrorotor.solid import forms

    e = element(kind)
    whole = Basis(skmesh, e, intorder=intorder)
    scalar = Basis(skmesh, e.elem, intorder=intorder)
    perm = np.empty(whole.N, dtype=int)  # vector dof -> 3 s + c
    for i in range(whole.element_dofs.shape[0]):
        a, c = divmod(i, 3)
        perm[whole.element_dofs[i]] = 3 * scalar.element_dofs[a] + c
    P = sp.coo_matrix((np.ones(whole.N), (perm, np.arange(whole.N))), shape=(whole.N,) * 2)
    P = P.tocsr()
    terms = {k: 0 for k in ("M", "K", "G", "C", "K_shear")}
    names = {"M": forms.kinetic_energy, "K": forms.strain_energy,
             "G": forms.gyroscopic_coupling, "C": forms.spin_softening,
             "K_shear": forms.transverse_shear_energy}
    f = np.zeros(whole.N)
    for r, mat in enumerate(materials):
        cells = np.nonzero(mesh.region == r)[0]
        if cells.size == 0:
            continue
        b = Basis(skmesh, e, intorder=intorder, elements=cells, dofs=whole.dofs)
        kw = {"rho": mat.density, "lam": mat.lam, "mu": mat.mu}
        for key, form in names.items():
            if key != "K_shear" or r == 0:
                terms[key] = terms[key] + asm(form, b, **kw)
        f += asm(forms.centrifugal_load, b, **kw)
    return {k: (P @ v @ P.T).tocsr() for k, v in terms.items()}, P @ f


def geometric_stiffness_forms(mesh: SolidMesh, materials, u0_full, kind="hex27", intorder=None):
    """K_sigma from the form :data:`gyrorotor.solid.forms.geometric_stiffness` (reference).

    Parameters
    ----------
    mesh : SolidMesh
        Mesh.
    materials : sequence of RegionMaterial
        Beam and tip materials.
    u0_full : ndarray
        Static displacement on all dofs (numbering ``3 s + c``).
    kind : {"hex27", "hex20"}
        Element.
    intorder : int, optional
        Quadrature order.

    Returns
    -------
    scipy.sparse.csr_matrix

    Examples
    --------
    >>> from gyrorotor.model.sections import Rectangle
    >>> from gyrorotor.solid.mesh import build_mesh
    >>> mesh = build_mesh(Rectangle(2e-3, 2e-3), 2e-3, None, 2e-3)
    >>> steel = RegionMaterial(200e9, 0.3, 7800.0)
    >>> geometric_stiffness_forms(mesh, [steel], np.zeros(81), "hex20").nnz
    0
    """
    from skfem import Basis, asm

    from gyrorotor.solid import forms

    skmesh = mesh.to_skfem()
    e = element(kind)
    whole = Basis(skmesh, e, intorder=intorder)
    scalar = Basis(skmesh, e.elem, intorder=intorder)
    perm = np.empty(whole.N, dtype=int)
    for i in range(whole.element_dofs.shape[0]):
        a, c = divmod(i, 3)
        perm[whole.element_dofs[i]] = 3 * scalar.element_dofs[a] + c
    out = 0
    for r, mat in enumerate(materials):
        cells = np.nonzero(mesh.region == r)[0]
        if cells.size == 0:
            continue
        b = Basis(skmesh, e, intorder=intorder, elements=cells, dofs=whole.dofs)
        out = out + asm(forms.geometric_stiffness, b, u0=b.interpolate(u0_full[perm]),
                        lam=mat.lam, mu=mat.mu)
    P = sp.coo_matrix((np.ones(whole.N), (perm, np.arange(whole.N))), shape=(whole.N,) * 2)
    return (P @ out @ P.T).tocsr()


Engine = Literal["vectorised", "forms"]


def assemble(
    mesh: SolidMesh,
    beam: RegionMaterial,
    tip: RegionMaterial | None,
    kind: ElementKind = "hex27",
    intorder: int = 4,
    engine: Engine = "vectorised",
    rigid: TipBody | None = None,
    solver: SolverName = "auto",
) -> Matrices:
    """Assemble every energy term and solve the static centrifugal state.

    Dofs are numbered ``3 s + c`` (node or scalar dof ``s`` of the quadratic
    element, component ``c``); the coordinates are the free nodal dofs and,
    with a rigid tip body, its 6 coordinates last (``Matrices.expand``).

    Parameters
    ----------
    mesh : SolidMesh
        Structured mesh (region 0 beam, region 1 an elastic tip body).
    beam, tip : RegionMaterial
        Materials of the regions (``tip`` None without an elastic tip body).
    kind : {"hex27", "hex20"}
        Element.
    intorder : int
        Polynomial degree integrated exactly (4: 3 Gauss points per
        direction, exact for the mass matrix; scikit-fem's own default for
        quadratic hexahedra uses 7 points per direction).
    engine : {"vectorised", "forms"}
        Element matrices vectorised over all elements with Kronecker products
        of scalar matrices (fast), or the scikit-fem forms (the reference).
    rigid : Prism or Cylinder, optional
        A rigid tip body tied to the end face (:mod:`gyrorotor.solid.rigid`);
        the mesh must then have no tip region.
    solver : {"auto", "pardiso", "cholmod", "superlu"}
        Sparse factorisation of K (:mod:`gyrorotor.solid.solvers`).

    Returns
    -------
    Matrices

    Examples
    --------
    >>> from gyrorotor.model.sections import Rectangle
    >>> from gyrorotor.solid.mesh import build_mesh
    >>> mesh = build_mesh(Rectangle(2e-3, 2e-3), 0.01, None, 1e-3)
    >>> m = assemble(mesh, RegionMaterial(70e9, 0.3, 2700.0), None, kind="hex20")
    >>> bool(abs(m.G + m.G.T).max() <= 1e-15 * abs(m.G).max())
    True
    """
    if kind not in ("hex27", "hex20"):
        raise ValueError(f"kind={kind!r} is unknown; valid: 'hex27', 'hex20'")
    if rigid is not None and np.any(mesh.region != 0):
        raise ValueError("rigid tip body: the mesh must be the beam alone (no tip region)")
    skmesh = mesh.to_skfem()
    materials = [beam, tip]
    if engine == "vectorised":
        whole, bases, terms, f = _vectorised(skmesh, mesh, materials, kind, intorder)
    elif engine == "forms":
        terms, f = _forms(skmesh, mesh, materials, kind, intorder)
    else:
        raise ValueError(f"engine={engine!r} is unknown; valid: 'vectorised', 'forms'")
    if engine == "vectorised":
        scalar = whole  # the scalar basis of the whole mesh, already built
    else:
        from skfem import Basis, ElementHex2, ElementHexS2

        scalar = Basis(skmesh, ElementHex2() if kind == "hex27" else ElementHexS2(),
                       intorder=intorder)
    n = 3 * scalar.N
    pts = np.asarray(scalar.doflocs)
    clamped_s = np.nonzero(np.isclose(pts[2], 0.0))[0]
    fixed = clamped_s
    body = None
    if rigid is not None:
        face = np.nonzero(np.isclose(pts[2], mesh.length))[0]
        fixed = np.union1d(clamped_s, face)
    fixed_dofs = (3 * fixed[:, None] + np.arange(3)).ravel()
    free = np.setdiff1d(np.arange(n), fixed_dofs)
    if rigid is None:
        expand = sp.csr_matrix((np.ones(free.size), (free, np.arange(free.size))),
                               shape=(n, free.size))
    else:
        body = RigidTip(rigid, mesh.length)
        expand = tie(pts, face, mesh.length, free)
    ET = expand.T.tocsr()

    def restrict(A, extra=None):
        out = ET @ sp.csr_matrix(A) @ expand
        if extra is not None:
            m = out.shape[0]
            i, j = np.meshgrid(np.arange(m - 6, m), np.arange(m - 6, m), indexing="ij")
            out = out + sp.csr_matrix((extra.ravel(), (i.ravel(), j.ravel())), shape=out.shape)
        return sp.csr_matrix(out)

    def body_part(name):
        return None if body is None else getattr(body, name)

    K = restrict(terms["K"])
    fred = ET @ f
    if body is not None:
        fred[-6:] += body.f
    fac = factorize(K, solver, refine=tip is not None)  # a stiff elastic tip: ill-conditioned
    u0 = fac.solve(fred)
    full = expand @ u0
    if engine == "vectorised":
        Ks_full = _stress_stiffness(bases, full, scalar.N)
    else:
        Ks_full = geometric_stiffness_forms(mesh, materials, full, kind, intorder)
    Q = None
    if body is not None:
        Q = np.zeros((6, 6))
        reaction = terms["K"] @ full - f
        Q[3:, 3:] = rigid_stress_stiffness(pts, face, mesh.length, reaction, body)
    return Matrices(
        M=restrict(terms["M"], body_part("M")), K=K, G=restrict(terms["G"], body_part("G")),
        C=restrict(terms["C"], body_part("C")), K_sigma=restrict(Ks_full, Q),
        K_shear=restrict(terms["K_shear"]), f=fred, u0=u0, free=free, basis=scalar, lu=fac,
        node_mass=terms["M"].diagonal()[::3].copy(), expand=expand, rigid=rigid,
    )
