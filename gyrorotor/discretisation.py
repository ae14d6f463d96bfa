"""The discretised beam-tip-body system, shared by every discretisation.

Both the Galerkin model (:mod:`gyrorotor.galerkin`) and the finite-element
model (:mod:`gyrorotor.fem`) produce a :class:`Discretisation`: the matrices of
the second-order equation of motion (Eq. 2.19a, with the sign of ERRATA.md)

    M q'' + W G q' + (K - W^2 C) q = 0,

with ``M``, ``K``, ``C`` symmetric and ``G`` skew, plus row vectors that
evaluate the beam fields u1, u2, theta1, theta2 at any station x in [0, 1]
and the tip-body quantities u1c, u2c, Theta1, Theta2 (Eq. 2.2, linearised).
Every analysis (modes, critical speeds, sweeps, state-space export) takes a
:class:`Discretisation` or builds one with :func:`discretise`.
"""

from __future__ import annotations

import contextlib
import functools
import math
import numbers
import threading
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator
from functools import cache, cached_property
from typing import Literal, ParamSpec, TypeVar

import numpy as np
import scipy.linalg as sla

from .params import BeamTipBody

P = ParamSpec("P")
R = TypeVar("R")

__all__ = [
    "FIELDS",
    "TIP_QUANTITIES",
    "Discretisation",
    "Field",
    "Method",
    "TipQuantity",
    "as_model",
    "blas_single_thread",
    "single_threaded_blas",
    "check_count",
    "check_real",
    "check_speed",
    "check_stations",
    "discretise",
]

Field = Literal["u1", "u2", "theta1", "theta2"]
TipQuantity = Literal["u1c", "u2c", "Theta1", "Theta2"]
Method = Literal["galerkin", "fem"]
FIELDS: tuple[str, ...] = ("u1", "u2", "theta1", "theta2")
TIP_QUANTITIES: tuple[str, ...] = ("u1c", "u2c", "Theta1", "Theta2")


def check_speed(speed: object, name: str = "speed") -> float:
    """Return ``speed`` as a float, raising for non-real or non-finite values.

    Parameters
    ----------
    speed : float
        Value to check.
    name : str
        Parameter name used in the error message.

    Returns
    -------
    float

    Examples
    --------
    >>> check_speed(1)
    1.0
    >>> check_speed(float("nan"))
    Traceback (most recent call last):
    ...
    ValueError: speed=nan is invalid: must be finite
    """
    if isinstance(speed, bool) or not isinstance(speed, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(speed).__name__} {speed!r}")
    value = float(speed)
    if not math.isfinite(value):
        raise ValueError(f"{name}={speed!r} is invalid: must be finite")
    return value


def check_count(name: str, value: object, minimum: int = 1) -> int:
    """Return ``value`` as an int, raising unless it is an integer >= ``minimum``.

    Parameters
    ----------
    name : str
        Parameter name used in the error message.
    value : int
        Value to check (``bool`` is rejected).
    minimum : int
        Smallest valid value.

    Returns
    -------
    int

    Examples
    --------
    >>> check_count("n", 3)
    3
    >>> check_count("n", 0)
    Traceback (most recent call last):
    ...
    ValueError: n=0 is invalid: must be >= 1
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__} {value!r}")
    if value < minimum:
        raise ValueError(f"{name}={value!r} is invalid: must be >= {minimum}")
    return int(value)


def check_real(
    name: str,
    value: object,
    minimum: float | None = None,
    maximum: float | None = None,
    strict: bool = False,
) -> float:
    """Return ``value`` as a finite float within the bounds, else raise.

    ``strict`` makes the bounds exclusive.  Raises ``TypeError`` for a
    non-real value and ``ValueError`` naming ``name``, the value and the range.

    Parameters
    ----------
    name : str
        Parameter name used in the error message.
    value : float
        Value to check.
    minimum, maximum : float, optional
        Bounds (None: unbounded).
    strict : bool
        Exclusive bounds.

    Returns
    -------
    float

    Examples
    --------
    >>> check_real("poisson", 0.3, minimum=0.0, maximum=0.5)
    0.3
    >>> check_real("scale", 0.0, minimum=0.0, strict=True)
    Traceback (most recent call last):
    ...
    ValueError: scale=0.0 is invalid: must be > 0
    """
    value_f = check_speed(value, name)
    low_ok = minimum is None or (value_f > minimum if strict else value_f >= minimum)
    high_ok = maximum is None or (value_f < maximum if strict else value_f <= maximum)
    if not (low_ok and high_ok):
        lo = "" if minimum is None else f"{'>' if strict else '>='} {minimum:g}"
        hi = "" if maximum is None else f"{'<' if strict else '<='} {maximum:g}"
        rule = " and ".join(r for r in (lo, hi) if r)
        raise ValueError(f"{name}={value!r} is invalid: must be {rule}")
    return value_f


def check_stations(x: object, name: str = "x") -> np.ndarray:
    """Return stations ``x`` (scalar or 1-D) as a float array, raising unless all are in [0, 1].

    Parameters
    ----------
    x : float or array_like
        Stations along the beam.
    name : str
        Parameter name used in the error message.

    Returns
    -------
    ndarray
        0-D for scalar ``x``, else 1-D.

    Examples
    --------
    >>> check_stations([0.0, 0.5]).tolist()
    [0.0, 0.5]
    >>> check_stations(1.5)
    Traceback (most recent call last):
    ...
    ValueError: x=1.5 is invalid: stations must be finite and in [0, 1]
    """
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a real number or a 1-D array of them, got {x!r}") from None
    if arr.ndim > 1:
        raise ValueError(f"{name} must be a scalar or a 1-D array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0) or np.any(arr > 1):
        raise ValueError(f"{name}={x!r} is invalid: stations must be finite and in [0, 1]")
    return arr


@cache
def _controller() -> object | None:
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:  # optional: without it BLAS threading is left alone
        return None
    return ThreadpoolController()


@contextlib.contextmanager
def blas_single_thread(force: bool = False) -> Iterator[None]:
    """Limit BLAS/LAPACK to one thread inside the block (needs threadpoolctl).

    The eigenproblems here are small (state size 2 ndof <= a few hundred);
    on a machine with few, shared cores a multi-threaded BLAS makes them
    several times slower (``benchmarks/bench_modes.py``).  The methods of
    :class:`Discretisation` use this block by default.  The BLAS thread
    count is process-global, so by default the limit is only applied while
    the calling thread is the only Python thread (changing it while another
    thread runs BLAS is unsafe); a sweep that runs in worker threads should
    limit once, around the whole pool, with ``force=True``.

    Parameters
    ----------
    force : bool
        Apply the limit even when other Python threads are alive.

    Examples
    --------
    >>> from gyrorotor.discretisation import blas_single_thread
    >>> with blas_single_thread():
    ...     pass
    """
    ctl = _controller()
    if ctl is None or not (force or threading.active_count() == 1):
        yield
        return
    with ctl.limit(limits=1, user_api="blas"):
        yield


def single_threaded_blas(func: Callable[P, R]) -> Callable[P, R]:
    """Decorator: run ``func`` inside :func:`blas_single_thread`.

    For the public entry points whose work is many small dense operations
    (assembly, factorisations, eigenproblems of a few hundred unknowns), where a
    multi-threaded BLAS on a small shared machine is several times slower
    (``to_statespace`` at n = 25: 27-38 ms with the default threads, 7 ms
    with one, ``benchmarks/bench_lti.py``).

    Parameters
    ----------
    func : callable
        The function to wrap.

    Returns
    -------
    callable
        ``func`` with the same signature and docstring.

    Examples
    --------
    >>> @single_threaded_blas
    ... def trace(a):
    ...     "Trace of a."
    ...     return float(np.trace(a))
    >>> trace(np.eye(3)), trace.__doc__
    (3.0, 'Trace of a.')
    """

    @functools.wraps(func)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        with blas_single_thread():
            return func(*args, **kwargs)

    return wrapper


class Discretisation(ABC):
    """Matrices and evaluation rows of a discretised beam-tip-body system.

    Parameters
    ----------
    params : BeamTipBody
        The nondimensional parameters that were discretised.
    M, G, K, C : ndarray, shape (ndof, ndof)
        Mass, gyroscopic (skew), stiffness and centripetal matrices.
    K_shear : ndarray, shape (ndof, ndof)
        The shear-strain part of ``K`` (``q^T K_shear q / q^T K q`` is the
        shear strain energy ratio of Eq. 2.25).  Zero for ``kappa = inf``.
    dofs : tuple of str
        One name per generalised coordinate (used for state names).

    Examples
    --------
    >>> from gyrorotor import SYMMETRIC, Discretisation, discretise
    >>> model = discretise(SYMMETRIC, n=4)
    >>> isinstance(model, Discretisation), model.state_matrix(1.5).shape
    (True, (32, 32))
    """

    method: str = ""

    def __init__(
        self,
        params: BeamTipBody,
        M: np.ndarray,
        G: np.ndarray,
        K: np.ndarray,
        C: np.ndarray,
        K_shear: np.ndarray,
        dofs: tuple[str, ...],
    ) -> None:
        if not isinstance(params, BeamTipBody):
            raise TypeError(f"params must be a BeamTipBody, got {type(params).__name__}")
        ndof = len(dofs)
        for name, mat in (("M", M), ("G", G), ("K", K), ("C", C), ("K_shear", K_shear)):
            if np.shape(mat) != (ndof, ndof):
                raise ValueError(f"{name} has shape {np.shape(mat)}, expected {(ndof, ndof)}")
        self.params = params
        self.M, self.G, self.K, self.C, self.K_shear = (
            np.asarray(a, dtype=float) for a in (M, G, K, C, K_shear)
        )
        self.dofs = tuple(dofs)

    @property
    def ndof(self) -> int:
        """Number of generalised coordinates."""
        return len(self.dofs)

    @abstractmethod
    def field_rows(self, field: Field, x: float | np.ndarray, derivative: int = 0) -> np.ndarray:
        """Rows ``R`` with ``R @ q`` = the field (or its x-derivative) at the stations ``x``.

        Returns shape ``(len(x), ndof)`` for array ``x`` and ``(ndof,)`` for scalar ``x``.

        Parameters
        ----------
        field : {"u1", "u2", "theta1", "theta2"}
            Beam field.
        x : float or array_like
            Stations in [0, 1].
        derivative : int
            Order of the x-derivative, >= 0.
        """

    def tip_rows(self, name: TipQuantity) -> np.ndarray:
        """Row ``r`` with ``r @ q`` = a tip-body quantity (Eq. 2.2, linearised).

        ``u1c = u1(1) + d theta2(1)``, ``u2c = u2(1) - d theta1(1)``,
        ``Theta1 = theta1(1)``, ``Theta2 = theta2(1)``.

        Parameters
        ----------
        name : {"u1c", "u2c", "Theta1", "Theta2"}
            Tip-body quantity.
        """
        d = self.params.d
        if name == "u1c":
            return self.field_rows("u1", 1.0) + d * self.field_rows("theta2", 1.0)
        if name == "u2c":
            return self.field_rows("u2", 1.0) - d * self.field_rows("theta1", 1.0)
        if name == "Theta1":
            return self.field_rows("theta1", 1.0)
        if name == "Theta2":
            return self.field_rows("theta2", 1.0)
        raise ValueError(f"tip quantity {name!r} is unknown; valid names: {TIP_QUANTITIES}")

    @cached_property
    def _minv(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        factor = sla.cho_factor(self.M)
        solve = lambda B: sla.cho_solve(factor, B)  # noqa: E731
        return solve(self.K), solve(self.C), solve(self.G)

    @cached_property
    def _template(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        # state matrix at W = 0 and the blocks that change with W
        mk, mc, mg = self._minv
        n = self.ndof
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -mk
        return A, -mk, mc, -mg

    def stiffness(self, speed: float) -> np.ndarray:
        """Effective stiffness ``K - W^2 C`` at spin speed ``W``.

        Parameters
        ----------
        speed : float
            Nondimensional spin speed W (finite).
        """
        W = check_speed(speed)
        return self.K - W * W * self.C

    def state_matrix(self, speed: float) -> np.ndarray:
        """First-order matrix ``A`` for the state ``[q, q']`` (undamped).

        Parameters
        ----------
        speed : float
            Nondimensional spin speed W (finite).
        """
        W = check_speed(speed)
        template, neg_mk, mc, neg_mg = self._template
        n = self.ndof
        A = template.copy()
        if W != 0:
            lower = A[n:, :n]
            np.multiply(mc, W * W, out=lower)
            lower += neg_mk
            np.multiply(neg_mg, W, out=A[n:, n:])
        return A

    def eigenvalues(self, speed: float) -> np.ndarray:
        """Eigenvalues of the first-order system at spin speed ``W``.

        BLAS runs single-threaded here (see :func:`blas_single_thread`).

        Parameters
        ----------
        speed : float
            Nondimensional spin speed W (finite).
        """
        A = self.state_matrix(speed)
        with blas_single_thread():
            return sla.eigvals(A, overwrite_a=True, check_finite=False)

    def eig(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """Eigenvalues and right eigenvectors (columns, state ``[q, q']``) at ``W``.

        Parameters
        ----------
        speed : float
            Nondimensional spin speed W (finite).
        """
        A = self.state_matrix(speed)
        with blas_single_thread():
            return sla.eig(A, overwrite_a=True, check_finite=False)


def discretise(
    params: BeamTipBody,
    method: Method = "galerkin",
    n: int = 25,
    elements: int = 60,
) -> Discretisation:
    """Discretise ``params`` with the Galerkin method (``n`` polynomials per
    field) or with Timoshenko finite elements (``elements`` elements).

    Parameters
    ----------
    params : BeamTipBody
        Nondimensional parameters.
    method : {"galerkin", "fem"}
        Discretisation.
    n : int
        Galerkin basis functions per field (``method="galerkin"``).
    elements : int
        Finite elements (``method="fem"``).

    Returns
    -------
    Discretisation

    Examples
    --------
    >>> from gyrorotor.params import SYMMETRIC
    >>> discretise(SYMMETRIC, n=4).ndof, discretise(SYMMETRIC, "fem", elements=2).method
    (16, 'fem')
    """
    if method == "galerkin":
        from .galerkin import galerkin

        return galerkin(params, n=n)
    if method == "fem":
        from .fem import fem

        return fem(params, elements=elements)
    raise ValueError(f"method={method!r} is unknown; valid methods: 'galerkin', 'fem'")


def as_model(
    system: BeamTipBody | Discretisation,
    method: Method = "galerkin",
    n: int = 25,
    elements: int = 60,
) -> Discretisation:
    """Return ``system`` if it is already discretised, else :func:`discretise` it.

    Parameters
    ----------
    system : BeamTipBody or Discretisation
        Parameters or a ready model (returned as is; the other arguments are
        then ignored).
    method : {"galerkin", "fem"}
        Discretisation used for a BeamTipBody.
    n : int
        Galerkin basis functions per field.
    elements : int
        Finite elements.

    Returns
    -------
    Discretisation

    Examples
    --------
    >>> from gyrorotor import SYMMETRIC, as_model
    >>> model = as_model(SYMMETRIC, n=4)
    >>> as_model(model) is model
    True
    """
    if isinstance(system, Discretisation):
        return system
    if isinstance(system, BeamTipBody):
        return discretise(system, method=method, n=n, elements=elements)
    raise TypeError(
        f"expected a BeamTipBody or a Discretisation, got {type(system).__name__}"
    )
