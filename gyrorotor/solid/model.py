"""The 3-D solid model of the spinning beam with its tip body, in the rotating frame.

:class:`SolidModel` assembles the energy terms of :mod:`gyrorotor.solid.forms`
on a structured quadratic-hexahedron mesh (:mod:`gyrorotor.solid.mesh`), with
the face x3 = 0 clamped to the rotating frame.  The tip body is either

- ``tip="rigid"`` (the default): a rigid body tied to the beam's end face
  (:mod:`gyrorotor.solid.rigid`, its mass, first moment and inertia tensor
  about the face centre, and its rotational stress stiffness).  Any tip body
  fits any section (a Prism on a circular tube, a Cylinder on a rectangular
  one), the tip needs no elements (about 40 % fewer dofs for Table 2.1) and
  K is well conditioned; or
- ``tip="elastic"``: a **stiff elastic block** (Young's modulus
  ``tip_stiffness`` times the beam's) meshed conformally with the beam,
  which needs a Prism on a rectangular section or a Cylinder on a circular
  one.  Its tip flexibility is the residual difference to the rigid tip.

The dissertation's ANSYS model (Sec. 4.2) is the elastic kind: it meshed the
tip body with a Young's modulus 1e5 times the beam's, i.e. it approximated a
rigid body by a stiff elastic one.  A rigid tie is the limit it aimed at, so
it is the default; the ill-conditioning of 1e5 (eigenvalues carry about
1e-6 of round-off) is why the elastic kind defaults to 1e3.

Speeds follow the units rule of :mod:`gyromembrane.units`: a plain float is
nondimensional with the beam scale of the same geometry (Eq. 2.10,
``params.scales.frequency``), so the numbers compare with the Galerkin
model; a Quantity (``rpm``, ``hz``, ``rad_per_s``) is physical.  Results
report nondimensional values and Hz.

Per speed the model is reduced onto its first ``modes`` stationary modes plus
the static centrifugal shape (:mod:`gyrorotor.solid.reduced`);
:meth:`SolidModel.reduction_error` compares that with the full sparse
quadratic eigenproblem.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse.linalg as spla

from gyromembrane.units import nondimensional
from gyrorotor._checks import check_count
from gyrorotor.model.geometry import Cylinder, Material, Prism
from gyrorotor.model.params import BeamTipBody, from_geometry
from gyrorotor.model.sections import Circle, CircularTube, Rectangle, RectangularTube
from gyrorotor.solid.assembly import ElementKind, Matrices, RegionMaterial, assemble
from gyrorotor.solid.eigen import (
    ConvergenceWarning,
    block_eigsh,
    dense_single_thread,
    m_orthonormal,
)
from gyrorotor.solid.mesh import SolidMesh, build_mesh
from gyrorotor.solid.modes import SolidModes, classify
from gyrorotor.solid.reduced import ReducedSolid, section_rows
from gyrorotor.solid.solvers import SolverName, factorize

__all__ = ["MODE_TOL", "ReductionWarning", "SolidModel"]

#: ARPACK tolerance of the stationary modes (relative residual of the shift-inverted
#: problem): the frequencies carry about MODE_TOL^2, the shapes MODE_TOL.  At 1 mm 1e-6
#: takes 26-33 solves, 1e-8 to 1e-12 take 40 (measured, symmetric system, 12 modes).
MODE_TOL = 1e-6

#: Above this many unknowns the stationary modes start from a coarse model's modes (element
#: size COARSE_FACTOR times larger, interpolated: gyrorotor.solid.coarse) and converge by block
#: shift-invert Krylov (gyrorotor.solid.eigen.block_eigsh) in at most BLOCK_STEPS block solves,
#: else ARPACK runs.  Block solves cost 3-4x less per column than single ones at 1 mm, so 3
#: blocks beat ARPACK's 26-33 single solves there (bench_solid.py); below, ARPACK is faster.
#: Only for at most BLOCK_COUNT modes: 30 modes (reduced()) need 6 blocks of 47 columns at 1 mm,
#: 32 s against ARPACK's 23 s (asymmetric system, measured), as the higher modes converge slower.
BLOCK_MIN = 50_000
COARSE_FACTOR = 3.0
BLOCK_STEPS = 4
BLOCK_COUNT = 12


class ReductionWarning(UserWarning):
    """The modal reduction misses the full eigenvalues by more than its tolerance."""


@dataclass(frozen=True, eq=False)
class SolidModel:
    """Rotating-frame 3-D model; build it with :meth:`from_geometry`.

    Parameters
    ----------
    params : BeamTipBody
        Beam parameters of the same geometry (their scales define W and Hz).
    mesh : SolidMesh
        The mesh.
    matrices : Matrices
        Sparse SI matrices on the free dofs.
    element : {"hex27", "hex20"}
        Element used.
    element_size : float
        Target element size, m.
    _cache : dict
        Private cache of computed modes and reductions (not compared).

    Examples
    --------
    >>> from gyrorotor.model.geometry import Material
    >>> from gyrorotor.model.sections import Rectangle
    >>> m = SolidModel.from_geometry(Rectangle(4e-3, 4e-3), 0.04, Material(70e9, 26.3e9, 2700.0),
    ...                              element_size=4e-3)
    >>> sorted(m.stationary_modes(2).kinds)  # a square section: a degenerate pair
    ['bending-1', 'bending-2']
    """

    params: BeamTipBody
    mesh: SolidMesh
    matrices: Matrices
    element: str
    element_size: float
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_geometry(
        cls,
        section: RectangularTube | Rectangle | CircularTube | Circle,
        length: float,
        material: Material,
        tip_body: Prism | Cylinder | None = None,
        element_size: float = 2e-3,
        order: int = 2,
        element: ElementKind = "hex27",
        tip_stiffness: float = 1e3,
        intorder: int = 4,
        tip: str = "rigid",
        solver: SolverName = "auto",
    ) -> SolidModel:
        """Mesh and assemble the beam of ``section`` with its tip body (SI inputs).

        Parameters
        ----------
        section : RectangularTube, Rectangle, CircularTube or Circle
            Cross-section, as for ``BeamTipBody.from_geometry``.
        length : float
            Beam length L, m.
        material : Material
            Beam material; Poisson's ratio ``E / (2 G) - 1`` (0.325 for
            Table 2.1) unless ``material.poisson`` is given.
        tip_body : Prism or Cylinder, optional
            Tip body of its own density (any kind on any section with
            ``tip="rigid"``).
        element_size : float
            Largest element edge in the beam, m (> 0, at most L / 2).
        order : int
            Polynomial order of the elements; 2 (quadratic hexahedra).
        element : {"hex27", "hex20"}
            27-node Lagrange or 20-node serendipity hexahedra.
        tip_stiffness : float
            Tip-body Young's modulus over the beam's, >= 1 (``tip="elastic"``).
        intorder : int
            Quadrature degree (4: 3 Gauss points per direction).
        tip : {"rigid", "elastic"}
            Rigid tip body tied to the end face, or a stiff elastic block
            (see the module docstring).
        solver : {"auto", "pardiso", "cholmod", "superlu"}
            Sparse Cholesky/LU of K (:mod:`gyrorotor.solid.solvers`); the one
            that ran is ``model.matrices.solver``.

        Returns
        -------
        SolidModel

        Examples
        --------
        >>> from gyrorotor.model.geometry import Material
        >>> from gyrorotor.model.sections import Circle
        >>> m = SolidModel.from_geometry(Circle(4e-3), 0.04, Material(70e9, 26.3e9, 2700.0),
        ...                              element_size=4e-3, element="hex20")
        >>> m.matrices.ndof > 0
        True
        """
        if isinstance(order, bool) or order != 2:
            raise ValueError(f"order={order!r} is invalid: only quadratic hexahedra (order=2)")
        if isinstance(element_size, bool) or not isinstance(element_size, int | float):
            raise TypeError(f"element_size must be a real number (m), got {element_size!r}")
        if not (math.isfinite(element_size) and 0 < element_size <= length / 2):
            raise ValueError(
                f"element_size={element_size!r} is invalid: must be > 0 and <= length / 2 "
                f"= {length / 2!r} (m)"
            )
        if not (isinstance(tip_stiffness, int | float) and tip_stiffness >= 1):
            raise ValueError(f"tip_stiffness={tip_stiffness!r} is invalid: must be >= 1")
        if element not in ("hex27", "hex20"):
            raise ValueError(f"element={element!r} is unknown; valid: 'hex27', 'hex20'")
        if tip not in ("rigid", "elastic"):
            raise ValueError(f"tip={tip!r} is unknown; valid: 'rigid', 'elastic'")
        params = from_geometry(section, length, material, tip_body)
        rigid = tip == "rigid" and tip_body is not None
        mesh = build_mesh(section, length, None if rigid else tip_body, element_size)
        beam = RegionMaterial(material.E, material.nu, material.density)
        elastic = None
        if tip_body is not None and not rigid:
            elastic = RegionMaterial(material.E * tip_stiffness, material.nu, tip_body.density)
        mats = assemble(mesh, beam, elastic, kind=element, intorder=intorder,
                        rigid=tip_body if rigid else None, solver=solver)
        model = cls(params, mesh, mats, element, float(element_size))
        model._cache["inputs"] = dict(  # for the coarse start of stationary_modes
            section=section, length=length, material=material, tip_body=tip_body,
            element=element, tip_stiffness=tip_stiffness, intorder=intorder, tip=tip,
            solver=solver)
        return model

    # ----------------------------------------------------------------- units
    @property
    def frequency_scale(self) -> float:
        """Beam frequency scale ``sqrt(E I11 / (rho A L^4))`` in rad/s (Eq. 2.10)."""
        return self.params.scales.frequency

    def speed(self, speed: object, name: str = "speed") -> float | np.ndarray:
        """Nondimensional speed(s): plain floats pass, Quantities are converted.

        Parameters
        ----------
        speed : float, array_like or gyromembrane.units.Quantity
            Spin speed(s).
        name : str
            Parameter name for error messages.
        """
        value = nondimensional(speed, "rate", scale=self.frequency_scale, name=name)
        arr = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite, got {value!r}")
        return value

    # ------------------------------------------------------- stationary modes
    def stationary_modes(self, count: int = 8) -> SolidModes:
        """The first ``count`` modes at rest, ascending, with their kinds.

        Up to :data:`BLOCK_MIN` unknowns or for more than :data:`BLOCK_COUNT`
        modes, ARPACK (shift-invert Lanczos, at least 12 vectors so that both
        copies of a double mode are found).  Otherwise block
        shift-invert Krylov started from the ``count + max(12, count // 2)`` modes of
        the same geometry at a :data:`COARSE_FACTOR` times larger element size,
        interpolated onto this mesh, plus 2 random columns, converged to
        :data:`MODE_TOL`; ARPACK runs instead if that takes more than
        :data:`BLOCK_STEPS` block solves or if a frequency lies more than 2 % above
        the coarse one of the same index (a missed mode).  ``.method`` says which
        ran, ``.residuals`` gives the residual of every mode.

        Parameters
        ----------
        count : int
            Number of modes, 1 <= count < ndof.

        Returns
        -------
        SolidModes
        """
        count = check_count("count", count)
        if count >= self.matrices.ndof:
            raise ValueError(f"count={count!r} is invalid: must be < ndof = {self.matrices.ndof}")
        have = self._cache.get("modes")
        if have is None or have[0].size < count:
            have = self._block_modes(count) or self._arpack_modes(count)
            self._cache["modes"] = have
        vals, vecs, res = have[0][:count], have[1][:, :count], have[2][:count]
        omega = np.sqrt(np.maximum(vals, 0.0))
        kinds = tuple(classify(self, vecs[:, j]) for j in range(count))
        return SolidModes(frequencies=omega / self.frequency_scale,
                          frequencies_hz=omega / (2 * np.pi), kinds=kinds, shapes=vecs,
                          model=self, residuals=res, method=have[3])

    def _residuals(self, vals, vecs):
        kx = self.matrices.K @ vecs
        r = kx - (self.matrices.M @ vecs) * vals
        return np.linalg.norm(r, axis=0) / np.linalg.norm(kx, axis=0)

    def _arpack_modes(self, count):
        mats = self.matrices
        # ARPACK shift-invert Lanczos with the factorisation of K; at least 12 vectors, so
        # that degenerate pairs (the symmetric system) are both found
        op = spla.LinearOperator(mats.K.shape, matvec=mats.solve, dtype=float)
        k = min(max(count, 12), mats.ndof - 2)
        v0 = np.random.default_rng(12345).standard_normal(mats.ndof)  # reproducible
        vals, vecs = spla.eigsh(mats.K, k=k, M=mats.M, sigma=0.0, OPinv=op, tol=MODE_TOL, v0=v0)
        order = np.argsort(vals)
        vals, vecs = vals[order], vecs[:, order]
        return vals, vecs, self._residuals(vals, vecs), "arpack"

    def _block_modes(self, count):
        """Block Krylov from the coarse model's modes, or None (small model, no convergence)."""
        from gyrorotor.solid.coarse import coarse_start

        inputs = self._cache.get("inputs")
        mats = self.matrices
        size = COARSE_FACTOR * self.element_size
        if (inputs is None or mats.ndof <= BLOCK_MIN or count > BLOCK_COUNT
                or size > inputs["length"] / 2):
            return None
        coarse = SolidModel.from_geometry(**inputs, element_size=size)
        p = count + max(12, count // 2)  # 20 for 8 modes: 3 blocks of 22 at 1 mm (measured)
        if p + 2 >= coarse.matrices.ndof:
            return None
        cmodes = coarse.stationary_modes(p)
        start = coarse_start(coarse, self, cmodes.shapes)
        del coarse
        with warnings.catch_warnings():
            warnings.simplefilter("error", ConvergenceWarning)
            try:
                vals, vecs, _ = block_eigsh(mats.K, mats.M, mats.solve, count, tol=MODE_TOL,
                                            maxiter=BLOCK_STEPS, start=start)
            except (ConvergenceWarning, np.linalg.LinAlgError):
                return None  # ARPACK instead
        # the coarse mesh is stiffer: a fine frequency far above the coarse one of the same
        # index means a missed mode (e.g. one copy of a double mode), so ARPACK runs instead.
        # A heuristic: a mode missed inside a cluster closer than 2 % would pass.
        hz = np.sqrt(np.maximum(vals, 0.0)) / (2 * np.pi)
        if vals.size < count or np.any(hz > 1.02 * cmodes.frequencies_hz[:vals.size]):
            return None
        return vals, vecs, self._residuals(vals, vecs), "block"

    # -------------------------------------------------------------- reduction
    def reduced(self, modes: int = 30, corrections: int | None = None,
                second: int | None = None) -> ReducedSolid:
        """The model reduced onto ``modes`` stationary modes plus static corrections.

        The basis is the first ``modes`` stationary modes Phi, the static
        centrifugal shape u0 and the static responses ``K^-1 A Phi_c`` of the
        lowest ``corrections`` modes to the two speed-dependent terms, ``A =
        K_sigma - C`` (the W^2 stiffness) and ``A = G`` (one block of a
        Krylov sequence in ``K^-1 A``), the second block ``K^-1 A_j K^-1 A_i
        phi`` of the lowest ``second`` modes, M-orthonormalised (unit columns
        first) with dependent directions dropped.

        Measured on the asymmetric system, 5 mm mesh, against the full sparse
        quadratic eigenproblem (first ten eigenvalues, W = 0 / 10 / 30): the
        defaults (30 modes, 30 corrections, 4 second-order; 103
        coordinates) miss by 1.3e-11 / 4.4e-9 / 6.6e-7, and by 8.2e-6 / 4.6e-5
        at W = 45 / 60; with 12 second-order (133 coordinates, about twice the
        cost per speed) 3.4e-8 at W = 30 and 3.1e-5 at W = 60; without the
        second block 6.4e-8 at W = 10 and 2.2e-6 at W = 30.

        Parameters
        ----------
        modes : int
            Stationary modes kept, >= 1.
        corrections : int, optional
            Modes whose static corrections are added, 0 <= corrections <=
            modes (default: all of them).
        second : int, optional
            Lowest modes that also get the second Krylov block, 0 <= second
            <= corrections (default ``min(4, corrections)``).

        Returns
        -------
        ReducedSolid

        Examples
        --------
        >>> from gyrorotor.model.geometry import Material
        >>> from gyrorotor.model.sections import Rectangle
        >>> m = SolidModel.from_geometry(Rectangle(4e-3, 4e-3), 0.04,
        ...                              Material(70e9, 26.3e9, 2700.0), element_size=4e-3)
        >>> m.reduced(6, second=0).ndof  # 6 modes, u0, 2 x 6 corrections
        19
        """
        modes = check_count("modes", modes)
        if corrections is None:
            corrections = modes
        if (isinstance(corrections, bool) or not isinstance(corrections, int | np.integer)
                or not 0 <= corrections <= modes):
            raise ValueError(f"corrections={corrections!r} is invalid: must be an int in "
                             f"[0, modes = {modes}]")
        if second is None:
            second = min(4, corrections)
        if (isinstance(second, bool) or not isinstance(second, int | np.integer)
                or not 0 <= second <= corrections):
            raise ValueError(f"second={second!r} is invalid: must be an int in "
                             f"[0, corrections = {corrections}]")
        key = ("reduced", modes, int(corrections), int(second))
        if key in self._cache:
            return self._cache[key]
        mats = self.matrices
        Phi = self.stationary_modes(modes).shapes
        low = Phi[:, :corrections]
        X = mats.u0[:, None]
        if corrections:
            A = mats.K_sigma - mats.C
            X1 = mats.solve(np.column_stack([A @ low, mats.G @ low]))
            X = np.column_stack([X, X1])
            if second:
                L2 = np.column_stack([X1[:, :second], X1[:, corrections:corrections + second]])
                X = np.column_stack([X, mats.solve(np.column_stack([A @ L2, mats.G @ L2]))])
        with dense_single_thread():
            X = m_orthonormal(X, mats.M, Phi, drop=1e-13)
        V = np.column_stack([Phi, X])
        w = self.frequency_scale
        proj = lambda A: V.T @ (A @ V)  # noqa: E731
        M = proj(mats.M)
        K = proj(mats.K) / (w * w)
        G = proj(mats.G)
        C = proj(mats.C) - proj(mats.K_sigma)
        Ks = proj(mats.K_shear) / (w * w)
        sym = lambda A: 0.5 * (A + A.T)  # noqa: E731
        stations, rows = self._section_rows()
        red = ReducedSolid(self.params, sym(M), 0.5 * (G - G.T), sym(K), sym(C), sym(Ks),
                           stations, {f: r @ V for f, r in rows.items()})
        red.basis = V
        self._cache[key] = red
        return red

    def _section_rows(self):
        if "rows" not in self._cache:
            b = self.matrices.basis
            self._cache["rows"] = section_rows(np.asarray(b.doflocs), self.matrices.node_mass,
                                               self.mesh.length, self.matrices.expand)
        return self._cache["rows"]

    def full_eigenvalues(self, speed: object, count: int = 10) -> np.ndarray:
        """The ``count`` eigenvalues of least modulus of the full sparse model (Im >= 0).

        Shift-invert of the quadratic eigenproblem at 0 (nondimensional time).

        Parameters
        ----------
        speed : float or Quantity
            Spin speed.
        count : int
            Number of eigenvalues with ``Im >= 0``.

        Returns
        -------
        ndarray of complex, sorted by ``Im`` then ``Re``.
        """
        W = float(self.speed(speed))
        count = check_count("count", count)
        mats, w = self.matrices, self.frequency_scale
        Kt = mats.K / (w * w) + W * W * (mats.K_sigma - mats.C)
        if W == 0:
            solve = lambda b: w * w * mats.solve(b)  # noqa: E731
        else:  # indefinite above the first critical speed
            solve = factorize(Kt, mats.lu.name if mats.lu.name != "cholmod" else "auto",
                              definite=False, refine=mats.lu.refine).solve
        n = mats.ndof
        G, M = W * mats.G, mats.M

        def op(y):
            y1, y2 = y[:n], y[n:]
            x1 = -solve(M @ y2 + G @ y1)
            return np.concatenate([x1, y1])

        A = spla.LinearOperator((2 * n, 2 * n), matvec=op, dtype=float)
        mu = spla.eigs(A, k=min(2 * count + 4, 2 * n - 2), tol=1e-13, which="LM",
                       return_eigenvectors=False)
        lam = 1.0 / mu
        lam = lam[lam.imag >= -1e-9 * np.abs(lam)]
        lam = lam[np.lexsort((lam.real, np.abs(lam)))][:count]
        return lam[np.lexsort((lam.real, lam.imag))]

    def reduction_error(self, speeds, count: int = 10, modes: int = 30) -> float:
        """Largest relative error of the reduced against the full eigenvalues.

        Parameters
        ----------
        speeds : array_like of float or Quantity
            Speeds at which to compare.
        count : int
            Eigenvalues compared per speed (least modulus, Im >= 0).
        modes : int
            Stationary modes of the reduction.

        Returns
        -------
        float
            ``max |lambda_red - lambda_full| / |lambda_full|``.
        """
        red = self.reduced(modes)
        worst = 0.0
        for W in np.atleast_1d(self.speed(speeds, "speeds")):
            full = self.full_eigenvalues(float(W), count)
            lam = red.eigenvalues(float(W))
            for z in full:
                worst = max(worst, float(np.min(np.abs(lam - z)) / abs(z)))
        return worst

    # --------------------------------------------------------------- speeds
    def critical_speeds(self, count: int = 6, modes: int = 30) -> np.ndarray:
        """The first ``count`` nondimensional critical speeds (``det(K_total) = 0``).

        Multiply by :attr:`frequency_scale` for rad/s.  Torsion and axial
        modes have none: the stress stiffness cancels the spin softening of a
        rotation about E3.

        Parameters
        ----------
        count : int
            Number of speeds.
        modes : int
            Stationary modes of the reduction.

        Returns
        -------
        ndarray
        """
        from gyrorotor.analysis.modes import critical_speeds

        count = check_count("count", count)
        speeds = critical_speeds(self.reduced(modes))
        if speeds.size < count:
            warnings.warn(f"only {speeds.size} critical speeds resolved with modes={modes}",
                          ReductionWarning, stacklevel=2)
        return speeds[:count]

    def campbell(self, speeds, count: int = 8, modes: int = 30):
        """Tracked Campbell diagram in the rotating and inertial frames.

        Parameters
        ----------
        speeds : array_like of float, or Quantity
            Strictly increasing spin speeds.
        count : int
            Branches tracked (the lowest at the first speed).
        modes : int
            Stationary modes of the reduction.

        Returns
        -------
        SolidCampbell
        """
        from gyrorotor.solid.campbell import campbell

        return campbell(self, speeds, count, modes)
