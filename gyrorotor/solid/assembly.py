"""Assembly of the rotating-frame matrices of :mod:`gyrorotor.solid.forms` (SI units).

Every energy term is assembled region by region (beam, tip body) with its
own material, then restricted to the free dofs (the face x3 = 0 is clamped
to the rotating frame).  The pre-stress of K_sigma is the static centrifugal
state ``K u0 = f`` at the unit speed 1 rad/s; K_sigma at speed W is
``W^2 K_sigma``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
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
    timings : dict of str to float
        Wall-clock seconds of the assembly phases (``"elements"``: element
        integration and the sparse pattern, ``"tie"``: restriction to the
        coordinates and the rigid tie, ``"factor"``, ``"static"``,
        ``"K_sigma"``), for ``benchmarks/bench_solid.py``.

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
    timings: dict = field(default_factory=dict, compare=False)

    @property
    def solver(self) -> str:
        """The sparse factorisation that ran: ``"pardiso"``, ``"cholmod"`` or ``"superlu"``."""
        return self.lu.name

    @property
    def ndof(self) -> int:
        """Number of free dofs."""
        return self.M.shape[0]

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``K^-1 b`` (refined once with a stiff elastic tip body, which makes K ill-conditioned).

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


def _shape_data(b):
    """Values (nel, nb, nq), gradients (nel, nb, 3, nq) and weights (nel, nq) of ``b``."""
    nb = len(b.basis)
    val = np.stack([np.asarray(b.basis[a][0]) for a in range(nb)])  # (nb, nel, nq)
    grd = np.stack([b.basis[a][0].grad for a in range(nb)])  # (nb, 3, nel, nq)
    return val.transpose(1, 0, 2), grd.transpose(2, 0, 1, 3), b.dx


def _scalar_terms(b, mat):
    """Element matrices of one region from the scalar basis ``b``, vectorised over elements.

    Returns ``(mass, grads, load)``: ``rho int phi_a phi_b`` (nel, nb, nb),
    ``int d_c phi_a d_d phi_b`` (shape (nel, nb, 3, nb, 3), axes (e, a, c, b,
    d)) and ``int rho x_c phi_a`` (nel, nb, 2).  The contractions over the
    quadrature points are batched matrix products (BLAS), not einsum loops.
    """
    V, G, dx = _shape_data(b)
    nel, nb, _, nq = G.shape
    mass = mat.density * np.matmul(V * dx[:, None], V.transpose(0, 2, 1))
    X = G.reshape(nel, 3 * nb, nq)  # rows (a, c)
    grads = np.matmul(X * dx[:, None], X.transpose(0, 2, 1)).reshape(nel, nb, 3, nb, 3)
    x = np.asarray(b.global_coordinates())  # (3, nel, nq)
    load = mat.density * np.matmul(V, (x[:2] * dx).transpose(1, 2, 0))
    return mass, grads, load


def _stress_terms(b, mat, u0_nodal):
    """``int sigma0_kl d_k phi_a d_l phi_b`` (nel, nb, nb) of the static state ``u0_nodal``."""
    _, G, dx = _shape_data(b)
    nel, nb, _, nq = G.shape
    u = u0_nodal[:, b.element_dofs]  # (3, nb, nel)
    gu = np.einsum("cae,eakq->ckeq", u, G)  # d u_c / d x_k
    eps = 0.5 * (gu + gu.transpose(1, 0, 2, 3))
    tr = eps[0, 0] + eps[1, 1] + eps[2, 2]
    sigma = (2 * mat.mu * eps + mat.lam * tr * np.eye(3)[:, :, None, None]) * dx
    Y = np.einsum("kleq,eakq->ealq", sigma, G).reshape(nel, nb, 3 * nq)
    return np.matmul(Y, G.reshape(nel, nb, 3 * nq).transpose(0, 2, 1))


class _Pattern:
    """Scalar CSR pattern of all elements and the position of every element entry in it.

    Summing element matrices into it is one ``np.bincount`` per matrix (the
    sort that a COO -> CSR conversion does for every matrix is done once).
    """

    def __init__(self, edofs: list[np.ndarray], n: int) -> None:
        keys = [(e.T[:, :, None].astype(np.int64) * n + e.T[:, None, :]).ravel() for e in edofs]
        uniq, inv = np.unique(np.concatenate(keys), return_inverse=True)
        self.n, self.nnz = n, uniq.size
        self.indices = (uniq % n).astype(np.int32)
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(uniq // n, minlength=n))])
        self.indptr = self.indptr.astype(np.int32)
        bounds = np.cumsum([0] + [k.size for k in keys])
        self.maps = [inv[bounds[r]:bounds[r + 1]] for r in range(len(keys))]

    def sum(self, r: int, data: np.ndarray) -> np.ndarray:
        """Assembled values (nnz,) of the element matrices ``data`` (nel, nb, nb) of region r."""
        return np.bincount(self.maps[r], weights=np.ravel(data), minlength=self.nnz)

    def kron(self, values: np.ndarray, B: np.ndarray) -> sp.csr_matrix:
        """``kron(S, B)`` of the scalar matrix S with these values and a 3 x 3 ``B`` with at
        most one nonzero per row (I, diag(1, 1, 0), [e3]x), built directly in CSR order."""
        B = np.asarray(B, dtype=float)
        lengths = np.diff(self.indptr)
        row = np.repeat(np.arange(self.n), lengths)
        rows_c = [np.flatnonzero(B[c]) for c in range(3)]
        if any(r.size > 1 for r in rows_c):
            raise ValueError("B must have at most one nonzero per row")
        nz = np.array([r.size for r in rows_c])
        # vector row 3 s + c holds row s of S once if row c of B has its nonzero
        starts = self.indptr[:-1].astype(np.int64) * nz.sum()
        indptr = np.zeros(3 * self.n + 1, dtype=np.int64)
        indptr[1:] = np.cumsum((lengths[:, None] * nz[None, :]).ravel())
        data = np.empty(int(indptr[-1]))
        indices = np.empty(int(indptr[-1]), dtype=np.int32)
        within = np.arange(self.nnz) - self.indptr[row]
        before = 0
        for c in range(3):
            if not nz[c]:
                continue
            pos = starts[row] + before * lengths[row] + within
            data[pos] = values * B[c, rows_c[c][0]]
            indices[pos] = 3 * self.indices + rows_c[c][0]
            before += 1
        return sp.csr_matrix((data, indices, indptr), shape=(3 * self.n, 3 * self.n))

    def vector(self, blocks: np.ndarray) -> sp.csr_matrix:
        """The vector matrix (dof ``3 s + c``) of 3 x 3 blocks (nnz, 3, 3), zeros dropped."""
        out = sp.bsr_matrix((blocks, self.indices, self.indptr),
                            shape=(3 * self.n, 3 * self.n)).tocsr()
        out.eliminate_zeros()
        return out


def _vectorised(skmesh, mesh, materials, kind, intorder):
    """Global vector matrices (dof ``3 s + c``) from 3 x 3 blocks of scalar ones."""
    from skfem import Basis, ElementHex2, ElementHexS2

    scalar = ElementHex2() if kind == "hex27" else ElementHexS2()
    whole = Basis(skmesh, scalar, intorder=intorder)
    n = whole.N
    bases = []
    for r, mat in enumerate(materials):
        cells = np.nonzero(mesh.region == r)[0]
        if cells.size == 0:
            continue
        if mat is None:
            raise ValueError("the mesh has a tip body but tip=None")
        b = whole if cells.size == mesh.region.size else Basis(
            skmesh, scalar, intorder=intorder, elements=cells, dofs=whole.dofs)
        bases.append((b, mat))
    pattern = _Pattern([b.element_dofs for b, _ in bases], n)
    Ms = np.zeros(pattern.nnz)
    Kb = np.zeros((pattern.nnz, 3, 3))
    Sb = np.zeros((pattern.nnz, 3, 3))
    f = np.zeros((n, 3))
    for r, (b, mat) in enumerate(bases):
        mass, grads, load = _scalar_terms(b, mat)
        Ms += pattern.sum(r, mass)
        g = np.empty((pattern.nnz, 3, 3))  # int d_c phi_s d_d phi_t per pattern entry
        for c in range(3):
            for d in range(3):
                g[:, c, d] = pattern.sum(r, grads[:, :, c, :, d])
        lam, mu = mat.lam, mat.mu
        tr = g[:, 0, 0] + g[:, 1, 1] + g[:, 2, 2]
        # K_cd = lambda g_cd + mu g_dc + delta_cd mu sum_k g_kk
        Kb += lam * g + mu * g.transpose(0, 2, 1) + mu * tr[:, None, None] * np.eye(3)
        if b is bases[0][0]:  # K_shear = 4 mu sum_p eps_p3 eps_p3, eps_p3 = (d3 u_p + dp u3)/2
            for p in (0, 1):
                Sb[:, p, p] += mu * g[:, 2, 2]
                Sb[:, p, 2] += mu * g[:, 2, p]
                Sb[:, 2, p] += mu * g[:, p, 2]
            Sb[:, 2, 2] += mu * (g[:, 0, 0] + g[:, 1, 1])
        for c in (0, 1):
            np.add.at(f[:, c], b.element_dofs.T.ravel(), load[..., c].ravel())
    terms = {"M": pattern.kron(Ms, np.eye(3)), "K": pattern.vector(Kb),
             "G": pattern.kron(Ms, 2.0 * _E3X), "C": pattern.kron(Ms, np.diag([1.0, 1.0, 0.0])),
             "K_shear": pattern.vector(Sb)}
    whole._pattern = pattern  # reused by the stress stiffness
    return whole, bases, terms, f.ravel()


def _stress_stiffness(bases, u0_full: np.ndarray, n: int, pattern=None) -> sp.csr_matrix:
    nodal = u0_full.reshape(-1, 3).T
    if pattern is None:
        pattern = _Pattern([b.element_dofs for b, _ in bases], n)
    S = np.zeros(pattern.nnz)
    for r, (b, mat) in enumerate(bases):
        S += pattern.sum(r, _stress_terms(b, mat, nodal))
    return pattern.kron(S, np.eye(3))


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
    clock = [time.perf_counter()]
    timings = {}

    def lap(name):
        now = time.perf_counter()
        timings[name] = timings.get(name, 0.0) + now - clock[0]
        clock[0] = now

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

    lap("elements")
    K = restrict(terms["K"])
    fred = ET @ f
    if body is not None:
        fred[-6:] += body.f
    lap("tie")
    fac = factorize(K, solver, refine=tip is not None)  # a stiff elastic tip: ill-conditioned
    lap("factor")
    u0 = fac.solve(fred)
    full = expand @ u0
    lap("static")
    if engine == "vectorised":
        Ks_full = _stress_stiffness(bases, full, scalar.N, getattr(whole, "_pattern", None))
    else:
        Ks_full = geometric_stiffness_forms(mesh, materials, full, kind, intorder)
    Q = None
    if body is not None:
        Q = np.zeros((6, 6))
        reaction = terms["K"] @ full - f
        Q[3:, 3:] = rigid_stress_stiffness(pts, face, mesh.length, reaction, body)
    lap("K_sigma")
    out = dict(M=restrict(terms["M"], body_part("M")), G=restrict(terms["G"], body_part("G")),
               C=restrict(terms["C"], body_part("C")), K_sigma=restrict(Ks_full, Q),
               K_shear=restrict(terms["K_shear"]))
    lap("tie")
    return Matrices(K=K, f=fred, u0=u0, free=free, basis=scalar, lu=fac,
                    node_mass=terms["M"].diagonal()[::3].copy(), expand=expand, rigid=rigid,
                    timings=timings, **out)
