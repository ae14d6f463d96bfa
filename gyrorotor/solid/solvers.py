"""Sparse factorisations of the symmetric positive definite stiffness (static solve, shift-invert).

Three back ends behind one interface, :func:`factorize`:

- ``"pardiso"``: Intel MKL PARDISO (``pypardiso``, the ``solid`` extra on
  x86_64), a supernodal Cholesky (matrix type 2) with nested-dissection
  (METIS) ordering of the upper triangle.
- ``"cholmod"``: SuiteSparse CHOLMOD (``scikit-sparse``; PyPI has no wheels,
  it builds against ``libsuitesparse-dev``), supernodal Cholesky, METIS/AMD.
- ``"superlu"``: scipy's SuperLU (LU with MMD on A^T + A), always available.

``"auto"`` takes SuperLU below :data:`SMALL` unknowns (measured, asymmetric
system, 3 mm, 9885 dofs: SuperLU 0.38 s, PARDISO 1.6 s) and otherwise the
first importable one in that order (1 mm, 99414 dofs: PARDISO 22.7 s,
CHOLMOD 74 s; SuperLU took 78 s already at 2 mm / 58.5k dofs).  A solve can
do one step of iterative refinement (a stiff elastic tip body makes K
ill-conditioned).
``benchmarks/bench_solid.py`` measures the three side by side.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["SMALL", "Factorisation", "SolverName", "available", "factorize"]

SolverName = Literal["auto", "pardiso", "cholmod", "superlu"]
#: Below this many unknowns ``"auto"`` uses SuperLU (faster there, see above).
SMALL = 20000
_ORDER = ("pardiso", "cholmod", "superlu")


def available() -> tuple[str, ...]:
    """The back ends importable here, in the order ``"auto"`` tries them.

    Returns
    -------
    tuple of str

    Examples
    --------
    >>> "superlu" in available()
    True
    """
    out = []
    for name in _ORDER[:2]:
        try:
            __import__("pypardiso" if name == "pardiso" else "sksparse.cholmod")
        except (ImportError, OSError):
            continue
        out.append(name)
    return (*out, "superlu")


class Factorisation:
    """A factorised SPD matrix ``A``: ``solve(b)`` is ``A^-1 b`` with one refinement step.

    Parameters
    ----------
    A : scipy.sparse matrix
        Symmetric positive definite matrix.
    solver : {"auto", "pardiso", "cholmod", "superlu"}
        Back end.
    definite : bool
        True if ``A`` is positive definite; an indefinite ``A`` (the total
        stiffness above a critical speed) uses PARDISO's symmetric indefinite
        LDL^T (matrix type -2, Bunch-Kaufman pivoting) or SuperLU, never CHOLMOD.
    refine : bool
        One step of iterative refinement per solve (for an ill-conditioned
        ``A``, e.g. with a stiff elastic tip body; it doubles the solve cost).

    Attributes
    ----------
    name : str
        The back end that factorised ``A``.

    Examples
    --------
    >>> A = sp.diags([4.0, 5.0, 6.0]).tocsr()
    >>> fac = Factorisation(A, "superlu")
    >>> fac.solve(np.array([4.0, 10.0, 6.0])).tolist(), fac.name
    ([1.0, 2.0, 1.0], 'superlu')
    """

    def __init__(self, A: sp.spmatrix, solver: SolverName = "auto", definite: bool = True,
                 refine: bool = True) -> None:
        if solver not in ("auto", *_ORDER):
            raise ValueError(f"solver={solver!r} is unknown; valid: 'auto', {_ORDER}")
        have = available()
        if not definite:
            have = tuple(h for h in have if h != "cholmod")
        if solver == "auto":
            solver = "superlu" if A.shape[0] < SMALL else have[0]
        elif solver not in have:
            raise ValueError(f"solver={solver!r} is not importable here (or cannot factorise an "
                             f"indefinite matrix); available: {have}")
        self.name = solver
        self.refine = bool(refine)
        self.A = sp.csr_matrix(A)
        if solver == "pardiso":
            import pypardiso

            self._upper = sp.triu(self.A, format="csr")
            self._upper.sort_indices()
            self._pardiso = pypardiso.PyPardisoSolver(mtype=2 if definite else -2)
            self._pardiso.factorize(self._upper)
            self._raw = lambda b: self._pardiso.solve(self._upper, b)
        elif solver == "cholmod":
            from sksparse.cholmod import cholesky

            factor = cholesky(self.A.tocsc())
            self._raw = factor
        else:
            lu = spla.splu(self.A.tocsc(), permc_spec="MMD_AT_PLUS_A")
            self._raw = lu.solve

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``A^-1 b`` (one or several right-hand sides as columns), refined if asked.

        Parameters
        ----------
        b : ndarray, shape (n,) or (n, k)
            Right-hand side(s).

        Returns
        -------
        ndarray

        Examples
        --------
        >>> fac = Factorisation(sp.identity(2, format="csr"), "superlu")
        >>> fac.solve(np.ones((2, 2))).shape
        (2, 2)
        """
        b = np.asarray(b, dtype=float)
        x = np.asarray(self._raw(b)).reshape(b.shape)
        if not self.refine:
            return x
        return x + np.asarray(self._raw(b - self.A @ x)).reshape(b.shape)


def factorize(A: sp.spmatrix, solver: SolverName = "auto", definite: bool = True,
              refine: bool = True) -> Factorisation:
    """Factorise the SPD matrix ``A`` with ``solver`` (see the module docstring).

    Parameters
    ----------
    A : scipy.sparse matrix
        Symmetric positive definite matrix.
    solver : {"auto", "pardiso", "cholmod", "superlu"}
        Back end; ``"auto"`` is SuperLU below :data:`SMALL` unknowns, else the
        first of :func:`available`.
    definite : bool
        False for an indefinite symmetric ``A`` (see :class:`Factorisation`).
    refine : bool
        One step of iterative refinement per solve.

    Returns
    -------
    Factorisation

    Examples
    --------
    >>> fac = factorize(sp.diags([2.0, 4.0]).tocsr(), "superlu")
    >>> fac.solve(np.array([2.0, 2.0])).tolist()
    [1.0, 0.5]
    """
    return Factorisation(A, solver, definite, refine)
