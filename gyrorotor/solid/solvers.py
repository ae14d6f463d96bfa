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
first importable one in that order (1 mm, 99414 dofs: PARDISO 5.8-8 s,
CHOLMOD 74 s; SuperLU took 78 s already at 2 mm / 58.5k dofs).  A solve can
do one step of iterative refinement (a stiff elastic tip body makes K
ill-conditioned; the rigid tip needs none: residual 4.4e-12 without it).

PARDISO runs with ``pardisoinit``'s defaults plus variable-block storage
(:data:`VBSR`), its solve phase is called directly with all right-hand sides
in one call, and MKL gets :func:`default_threads` threads inside the
factorisation and the solves only.  Measured side by side at 1 mm (asymmetric
system, load 2.5, ``benchmarks/bench_solid.py``): factor 7.8 s with the
defaults on 2 threads, 5.8 s with VBSR on 1 thread; one solve 0.55 s through
``pypardiso.solve``, 0.39 s direct on 1 thread, 1.11 s refined; 12
right-hand sides 5.5 s one by one, 1.2 s as one block.
``benchmarks/bench_solid.py`` measures the back ends side by side (``--solvers``).
"""

from __future__ import annotations

import contextlib
import os
import weakref
from collections.abc import Iterator
from typing import Literal

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = [
    "SMALL", "VBSR", "Factorisation", "SolverName", "available", "default_threads", "factorize",
    "mkl_threads",
]

SolverName = Literal["auto", "pardiso", "cholmod", "superlu"]
#: Below this many unknowns ``"auto"`` uses SuperLU (faster there, see above).
SMALL = 20000
_ORDER = ("pardiso", "cholmod", "superlu")


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def default_threads() -> int:
    """MKL threads for a new factorisation: ``MKL_NUM_THREADS`` if set, else by load.

    Without ``MKL_NUM_THREADS``: every core if the machine is idle, else one.
    The thread count changes the factor only by round-off (1e-16 measured).

    Measured on this 2-core machine (1 mm meshes): idle (load 1.1), 2 threads
    factor the symmetric system in 9.4 s against 16.4 s with one; busy (load
    2.5, another job on the second core), 2 threads take 8.0 s against 5.8 s
    for the asymmetric one and a solve 0.55 s against 0.39 s, because every
    parallel step waits for the thread that shares its core.  "Idle" is a
    one-minute load average below ``cores - 0.5``.

    Returns
    -------
    int

    Examples
    --------
    >>> 1 <= default_threads() <= _cores()
    True
    """
    cores = _cores()
    wanted = os.environ.get("MKL_NUM_THREADS", "").strip()
    if wanted.isdigit() and int(wanted) > 0:
        return min(int(wanted), cores)
    try:
        busy = os.getloadavg()[0]
    except (AttributeError, OSError):  # no load average on this platform
        return 1
    return cores if busy < cores - 0.5 else 1


_MKL_RT: list[str] = []  # the MKL runtime pypardiso found first (its path)


@contextlib.contextmanager
def _mkl_rt_named() -> Iterator[None]:
    """Name the MKL runtime found before in ``PYPARDISO_MKL_RT`` while a solver is made.

    pypardiso searches sys.prefix for it on every new solver (0.8 s here) unless
    its documented variable names the library.  The variable is restored after.
    """
    if not _MKL_RT or "PYPARDISO_MKL_RT" in os.environ:
        yield
        return
    os.environ["PYPARDISO_MKL_RT"] = _MKL_RT[0]
    try:
        yield
    finally:
        os.environ.pop("PYPARDISO_MKL_RT", None)


def _remember_mkl_rt(solver: object) -> None:
    name = getattr(getattr(solver, "libmkl", None), "_name", None)
    if not _MKL_RT and isinstance(name, str) and os.path.isfile(name):
        _MKL_RT.append(name)


@contextlib.contextmanager
def mkl_threads(lib: object, threads: int | None) -> Iterator[None]:
    """MKL's thread count for the calling thread only, inside the block.

    ``MKL_Set_Num_Threads_Local`` overrides ``OMP_NUM_THREADS`` and
    ``MKL_NUM_THREADS`` for MKL calls from this thread and leaves OpenBLAS
    (numpy's dense algebra, kept at one thread by :mod:`gyrorotor._blas`)
    alone.  Without that symbol (or with ``threads=None``) nothing changes.

    Parameters
    ----------
    lib : ctypes.CDLL or None
        The loaded ``mkl_rt`` library.
    threads : int or None
        Threads for MKL inside the block.

    Examples
    --------
    >>> with mkl_threads(None, 2):
    ...     pass
    """
    setter = getattr(lib, "MKL_Set_Num_Threads_Local", None) if threads else None
    if setter is None:
        yield
        return
    previous = setter(int(threads))
    try:
        yield
    finally:
        setter(previous)


#: PARDISO's variable-block (VBSR) threshold, ``iparm(37) = -VBSR``: the nodal 3 x 3
#: blocks of K make the reordering about 3 times faster (1 mm symmetric, 128k unknowns:
#: 1.3 s instead of 3.3-5.5 s; the factor is the same, 97M nonzeros).
VBSR = 90


def _pardiso_vbsr(solver: object, mtype: int) -> bool:
    """PARDISO's default parameters for ``mtype`` (``pardisoinit``) with VBSR storage."""
    import ctypes

    init = getattr(getattr(solver, "libmkl", None), "pardisoinit", None)
    iparm, pt = getattr(solver, "iparm", None), getattr(solver, "pt", None)
    if init is None or not isinstance(iparm, np.ndarray) or iparm.shape != (64,) or (
            iparm.dtype != np.int32 or not isinstance(pt, np.ndarray)):
        return False
    init(pt.ctypes.data_as(ctypes.c_void_p), ctypes.byref(ctypes.c_int32(mtype)),
         iparm.ctypes.data_as(ctypes.c_void_p))
    iparm[36] = -VBSR
    return True


def _pardiso_direct(solver: object) -> bool:
    """Has this pypardiso the factorised-solve internals (``set_phase``, ``_call_pardiso``)?"""
    return callable(getattr(solver, "set_phase", None)) and callable(
        getattr(solver, "_call_pardiso", None))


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
    """A factorised SPD matrix ``A``: ``solve(b)`` is ``A^-1 b``, refined if asked.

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
    threads : int, optional
        MKL threads inside PARDISO's factorisation and solves (default
        :func:`default_threads`; see :func:`mkl_threads`).

    Attributes
    ----------
    name : str
        The back end that factorised ``A``.
    direct : bool
        PARDISO only: solves call its solve phase directly (one call for a
        block of right-hand sides) instead of ``pypardiso.solve``, which
        compares the whole matrix with the factorised one on every call.
    vbsr : bool
        PARDISO only: its parameters are set with ``pardisoinit`` and the
        matrix is stored in variable-size blocks (:data:`VBSR`).

    Examples
    --------
    >>> A = sp.diags([4.0, 5.0, 6.0]).tocsr()
    >>> fac = Factorisation(A, "superlu")
    >>> fac.solve(np.array([4.0, 10.0, 6.0])).tolist(), fac.name
    ([1.0, 2.0, 1.0], 'superlu')
    """

    def __init__(self, A: sp.spmatrix, solver: SolverName = "auto", definite: bool = True,
                 refine: bool = True, threads: int | None = None) -> None:
        if solver not in ("auto", *_ORDER):
            raise ValueError(f"solver={solver!r} is unknown; valid: 'auto', {_ORDER}")
        if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int)
                                    or threads < 1):
            raise ValueError(f"threads={threads!r} is invalid: must be an int >= 1 or None")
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
        self.threads = default_threads() if threads is None else threads
        self.direct = self.vbsr = False
        self.A = sp.csr_matrix(A)
        if solver == "pardiso":
            import pypardiso

            self._upper = sp.triu(self.A, format="csr")
            self._upper.sort_indices()
            mtype = 2 if definite else -2
            with _mkl_rt_named():
                self._pardiso = pypardiso.PyPardisoSolver(mtype=mtype)
            _remember_mkl_rt(self._pardiso)
            # pypardiso keeps the factor until told: free it with this object
            weakref.finalize(self, self._pardiso.free_memory, True)
            self.vbsr = _pardiso_vbsr(self._pardiso, mtype)
            with mkl_threads(self._pardiso.libmkl, self.threads):
                self._pardiso.factorize(self._upper)
            self.direct = _pardiso_direct(self._pardiso)
            self._raw = self._pardiso_solve
        elif solver == "cholmod":
            from sksparse.cholmod import cholesky

            factor = cholesky(self.A.tocsc())
            self._raw = factor
        else:
            lu = spla.splu(self.A.tocsc(), permc_spec="MMD_AT_PLUS_A")
            self._raw = lu.solve

    def _pardiso_solve(self, b: np.ndarray) -> np.ndarray:
        with mkl_threads(self._pardiso.libmkl, self.threads):
            if not self.direct:
                return self._pardiso.solve(self._upper, b)
            # phase 33 (solve with the stored factor), all columns in one call; PARDISO
            # reads b in column-major order
            self._pardiso.set_phase(33)
            return self._pardiso._call_pardiso(self._upper, np.asfortranarray(b))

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
        if b.ndim not in (1, 2) or b.shape[0] != self.A.shape[0]:
            raise ValueError(f"b has shape {b.shape}; expected ({self.A.shape[0]},) or "
                             f"({self.A.shape[0]}, k) for this {self.A.shape[0]} x "
                             f"{self.A.shape[0]} matrix")
        x = np.asarray(self._raw(b)).reshape(b.shape)
        if not self.refine:
            return x
        return x + np.asarray(self._raw(b - self.A @ x)).reshape(b.shape)


def factorize(A: sp.spmatrix, solver: SolverName = "auto", definite: bool = True,
              refine: bool = True, threads: int | None = None) -> Factorisation:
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
    threads : int, optional
        MKL threads inside PARDISO (default :func:`default_threads`).

    Returns
    -------
    Factorisation

    Examples
    --------
    >>> fac = factorize(sp.diags([2.0, 4.0]).tocsr(), "superlu")
    >>> fac.solve(np.array([2.0, 2.0])).tolist()
    [1.0, 0.5]
    """
    return Factorisation(A, solver, definite, refine, threads)
