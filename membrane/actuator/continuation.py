"""Generic pseudo-arclength continuation of ``F(x, p) = 0`` with exact casadi Jacobians.

The engine knows nothing about membranes.  Give it any casadi ``Function``
``F(x, p) -> r`` with ``x`` of shape (n, 1), a scalar parameter ``p`` and a
residual ``r`` of shape (n, 1); it follows the solution curve ``y(s) = (x, p)``
by arclength ``s``:

- predictor along the unit tangent ``t`` (null vector of ``[F_x F_p]``, oriented
  continuously), corrector by Newton on ``[F(y); t . (y - y_pred)] = 0``;
- adaptive step (grows after quick convergence, shrinks after slow or failed
  corrections and after turns sharper than ``max_angle``);
- fold detection (sign change of the p-component of the tangent), each fold
  located exactly by the Moore-Spence system ``F = 0, F_x v = 0, c.v = 1``
  (its second derivatives ``d(F_x v)/dx`` by one forward sweep of casadi AD
  through ``[F_x F_p]`` in the direction ``v``);
- an optional stability callback ``stability(x, p) -> bool`` at every point.

Jacobians come from casadi AD of ``F`` (SX Functions are expanded for speed).
``F`` may have a third input ``a`` (a vector held fixed during a run, given as
``parameters``): one Function then serves a whole family of problems.

What is derived from ``F`` (the residual-Jacobian Function and, at the first
fold, the forward derivative of that Jacobian for the Moore-Spence system) is cached: a
per-thread LRU of :data:`CACHE_SIZE` entries keyed by the identity of ``F``.
Each entry holds a reference to its ``F``, so an ``id`` cannot be reused by
another Function while the entry lives, and a hit also checks ``entry is F``.
Repeated runs on the same Function (branches, folds, parameter families) reuse
it; :func:`clear_cache` empties it.

Examples
--------
The unit circle ``x^2 + p^2 = 1`` has folds at ``p = +-1``:

>>> import casadi as ca
>>> x, p = ca.SX.sym("x"), ca.SX.sym("p")
>>> F = ca.Function("F", [x, p], [x**2 + p**2 - 1])
>>> path = continuation(F, [1.0], 0.0, step=0.1, max_steps=200, p_bounds=(-2, 2),
...                     x_bounds=([0.0], [2.0]))
>>> [round(f.p, 12) for f in path.folds]
[1.0]
"""

from __future__ import annotations

import math
import threading
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import casadi as ca
import numpy as np
from tqdm.auto import tqdm

from membrane._checks import finite_array, flag, integer, is_real, optional_callable, real
from membrane._fastcall import FastCall

__all__ = ["CACHE_SIZE", "ContinuationFold", "ContinuationResult", "StopReason", "clear_cache",
           "continuation"]

#: Number of derived systems (one per casadi Function) kept per thread.
CACHE_SIZE = 32

StopReason = Literal["p_bounds", "x_bounds", "stop", "max_steps", "step_min", "newton"]


@dataclass(frozen=True)
class ContinuationFold:
    """A fold (limit point in p) found on the path.

    Attributes
    ----------
    x : numpy.ndarray
        State at the fold, shape (n,).
    p : float
        Parameter at the fold.
    index : int
        The fold lies between path points ``index`` and ``index + 1``.
    null_vector : numpy.ndarray
        Unit null vector ``v`` of ``F_x`` at the fold.
    converged : bool
        Whether the Moore-Spence Newton iteration met the tolerance (if not,
        ``x, p`` are the secant estimate).

    Examples
    --------
    >>> import casadi as ca
    >>> import membrane as m
    >>> x, p = ca.SX.sym("x"), ca.SX.sym("p")
    >>> res = m.continuation(ca.Function("F", [x, p], [x**3 - x - p]), [-2.0], -6.0,
    ...                      p_bounds=(-6, 6))
    >>> f = res.folds[0]
    >>> round(f.p, 10), f.converged, round(abs(float(f.null_vector[0])), 12)
    (0.3849001795, True, 1.0)
    """

    x: np.ndarray
    p: float
    index: int
    null_vector: np.ndarray
    converged: bool


@dataclass(frozen=True, eq=False)
class ContinuationResult:
    """Points of a continuation run.

    Attributes
    ----------
    x : numpy.ndarray
        States, shape (m, n).
    p : numpy.ndarray
        Parameters, shape (m,).
    tangent : numpy.ndarray
        Unit tangents ``(dx/ds, dp/ds)``, shape (m, n + 1).
    stable : numpy.ndarray or None
        Result of the stability callback at each point (bool, shape (m,)).
    folds : tuple of ContinuationFold
        Folds located on the path, in path order.
    reason : str
        Why the run stopped (a :data:`StopReason`).

    Examples
    --------
    >>> import casadi as ca
    >>> import membrane as m
    >>> x, p = ca.SX.sym("x"), ca.SX.sym("p")
    >>> res = m.continuation(ca.Function("F", [x, p], [x**3 - x - p]), [-2.0], -6.0,
    ...                      p_bounds=(-6, 6))
    >>> res.reason, len(res.folds), res.x.shape[1], res.tangent.shape[1]
    ('p_bounds', 2, 1, 2)
    """

    x: np.ndarray
    p: np.ndarray
    tangent: np.ndarray
    stable: np.ndarray | None
    folds: tuple[ContinuationFold, ...]
    reason: StopReason

    @property
    def n_points(self) -> int:
        """Number of points."""
        return int(self.p.size)


class _System:
    """Casadi Functions derived once from F: residual with Jacobian, Moore-Spence system."""

    def __init__(self, F: ca.Function, n: int) -> None:
        if not isinstance(F, ca.Function):
            raise TypeError(f"F must be a casadi.Function, got {F!r}")
        if F.n_in() not in (2, 3) or F.n_out() < 1:
            raise ValueError(f"F must have two inputs (x, p), or three (x, p, a), and one "
                             f"output, got {F.n_in()} inputs and {F.n_out()} outputs")
        if F.size_in(0) != (n, 1) or F.numel_in(1) != 1 or F.size_out(0) != (n, 1):
            raise ValueError(
                f"F must map x of shape ({n}, 1) and scalar p to ({n}, 1); its sizes are "
                f"{F.size_in(0)}, {F.size_in(1)} -> {F.size_out(0)}"
            )
        sym = ca.SX if F.is_a("SXFunction") else ca.MX
        x, p = sym.sym("x", n), sym.sym("p")
        #: number of fixed parameters (the third input), 0 without one
        self.n_parameters = F.numel_in(2) if F.n_in() == 3 else 0
        a = [sym.sym("a", self.n_parameters)] if self.n_parameters else []
        r = F.call([x, p, *a])[0]
        jx, jp = ca.jacobian(r, x), ca.jacobian(r, p)
        self.jac = ca.Function("residual_jacobian", [x, p, *a], [r, ca.horzcat(jx, jp)])
        self._fast = FastCall(self.jac)
        self.last_jacobian = np.zeros((n, n + 1))
        self._jacobian_derivative: ca.Function | None = None
        self.parameters = np.zeros(self.n_parameters)
        self.n = n
        #: in use by a run (a nested run on the same F, e.g. from a callback, builds its own)
        self.busy = False

    def set_parameters(self, values: np.ndarray) -> None:
        """Fix the third input of F for the following evaluations."""
        self.parameters = np.asarray(values, dtype=float).ravel().copy()
        if self.n_parameters:
            self._fast.set_input(2, self.parameters)

    @property
    def jacobian_derivative(self) -> ca.Function:
        """Forward derivative of ``[F_x F_p]`` (built at the first fold, then cached).

        By the symmetry of second derivatives, ``d(F_x v)/d(x, p)`` is the
        derivative of ``[F_x F_p]`` in the direction ``(v, 0)``: one forward
        sweep, exact, and 10-30 times cheaper to build than the symbolic
        Jacobian of the Moore-Spence system.
        """
        if self._jacobian_derivative is None:
            self._jacobian_derivative = self.jac.forward(1)
        return self._jacobian_derivative

    def moore_spence_eval(self, z: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Moore-Spence residual ``[F; F_x v; c.v - 1]`` at ``z = (x, p, v)`` and its Jacobian."""
        n = self.n
        y, v = z[:n + 1], z[n + 1:]
        r, j = self.eval(y)
        extra = [self.parameters] if self.n_parameters else []
        seed = [np.zeros(self.n_parameters)] if self.n_parameters else []
        dj = np.asarray(self.jacobian_derivative(y[:-1], y[-1], *extra, r, j, v, 0.0,
                                                 *seed)[1], dtype=float)
        jx = j[:, :n]
        g = np.concatenate([r, jx @ v, [float(c @ v) - 1.0]])
        jg = np.zeros((2 * n + 1, 2 * n + 1))
        jg[:n, :n + 1] = j
        jg[n:2 * n, :n + 1] = dj
        jg[n:2 * n, n + 1:] = jx
        jg[2 * n, n + 1:] = c
        return g, jg

    def eval(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        out = self._fast.dense_vector_call(y)
        if out is not None:
            return out
        extra = [self.parameters] if self.n_parameters else []
        r, j = self._fast(y[:-1], y[-1], *extra)
        return r.ravel(), j


_LOCAL = threading.local()


def _system(F: ca.Function, n: int) -> _System:
    """The cached :class:`_System` of ``F`` (see the module docstring), built on a miss."""
    cache = getattr(_LOCAL, "systems", None)
    if cache is None:
        cache = _LOCAL.systems = OrderedDict()
    entry = cache.get(id(F))
    if entry is not None and entry[0] is F and entry[1].n == n and not entry[1].busy:
        cache.move_to_end(id(F))
        return entry[1]
    system = _System(F, n)
    if entry is not None and entry[0] is F and entry[1].busy:
        return system  # nested run: leave the cached one to its owner
    cache[id(F)] = (F, system)
    while len(cache) > CACHE_SIZE:
        cache.popitem(last=False)
    return system


def clear_cache() -> int:
    """Empty this thread's cache of derived systems.

    Returns
    -------
    int
        Number of entries removed.

    Examples
    --------
    >>> import casadi as ca
    >>> x, p = ca.SX.sym("x"), ca.SX.sym("p")
    >>> F = ca.Function("F", [x, p], [x - p])
    >>> _ = continuation(F, [0.0], 0.0, p_bounds=(0, 1))
    >>> clear_cache() >= 1, clear_cache()
    (True, 0)
    """
    cache = getattr(_LOCAL, "systems", None)
    count = len(cache) if cache else 0
    if cache:
        cache.clear()
    return count


def _finite(*arrays: np.ndarray) -> bool:
    """Whether every entry is finite (a NaN or an infinity makes the sum non-finite)."""
    return all(math.isfinite(float(a.sum())) for a in arrays)


def _bordered_solve(jac: np.ndarray, row: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve ``[jac; row] x = rhs``; closed form for one equation (the numpy call dominates)."""
    if jac.shape == (1, 2):
        a, b, c, d = float(jac[0, 0]), float(jac[0, 1]), float(row[0]), float(row[1])
        det = a * d - b * c
        if det == 0 or not math.isfinite(det):
            raise np.linalg.LinAlgError("singular bordered system")
        return np.array([(d * rhs[0] - b * rhs[1]) / det, (a * rhs[1] - c * rhs[0]) / det])
    return np.linalg.solve(np.vstack([jac, row]), rhs)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / math.sqrt(float(v @ v))


def _tangent(jac: np.ndarray, previous: np.ndarray) -> np.ndarray:
    rhs = np.zeros(jac.shape[1])
    rhs[-1] = 1.0
    return _unit(_bordered_solve(jac, previous, rhs))


def _null_tangent(jac: np.ndarray) -> np.ndarray:
    _, _, vt = np.linalg.svd(jac)
    return vt[-1] / np.linalg.norm(vt[-1])


def _newton(system: _System, y: np.ndarray, t: np.ndarray, y_pred: np.ndarray, tol: float,
            max_iter: int) -> tuple[np.ndarray | None, int]:
    for k in range(1, max_iter + 1):
        r, j = system.eval(y)
        if not _finite(r, j):
            return None, k
        res = np.append(r, t @ (y - y_pred))
        try:
            dy = _bordered_solve(j, t, res)
        except np.linalg.LinAlgError:
            return None, k
        y = y - dy
        size = 1 + math.sqrt(float(y @ y))
        if math.sqrt(float(dy @ dy)) <= tol * size:
            r, j = system.eval(y)
            if _finite(r) and math.sqrt(float(r @ r)) <= 1e3 * tol * size:
                system.last_jacobian = j  # at the returned point: the tangent reuses it
                return y, k
    return None, max_iter


def _locate_fold(system: _System, y0: np.ndarray, y1: np.ndarray, t0: np.ndarray,
                 t1: np.ndarray, index: int, tol: float) -> ContinuationFold:
    n = system.n
    w = t0[-1] / (t0[-1] - t1[-1])  # secant estimate where dp/ds = 0
    y = (1 - w) * y0 + w * y1
    v = (1 - w) * t0[:n] + w * t1[:n]
    c = v / np.linalg.norm(v) ** 2
    z = np.concatenate([y, v])
    converged = False
    for _ in range(30):
        g, jg = system.moore_spence_eval(z, c)
        try:
            dz = np.linalg.solve(jg, g)
        except np.linalg.LinAlgError:
            break
        z = z - dz
        if not np.all(np.isfinite(z)):
            break
        if np.linalg.norm(dz) <= tol * (1 + np.linalg.norm(z)):
            converged = True
            break
    if not converged:
        z = np.concatenate([y, v])
    v = z[n + 1:]
    return ContinuationFold(x=z[:n].copy(), p=float(z[n]), index=index,
                            null_vector=v / np.linalg.norm(v), converged=converged)


def continuation(
    F: ca.Function,
    x0: Sequence[float] | np.ndarray,
    p0: float,
    *,
    parameters: Sequence[float] | np.ndarray | None = None,
    tangent: Sequence[float] | np.ndarray | None = None,
    direction: Literal[1, -1] = 1,
    step: float = 0.02,
    step_min: float = 1e-9,
    step_max: float = 0.2,
    max_steps: int = 5000,
    p_bounds: tuple[float, float] = (-math.inf, math.inf),
    x_bounds: tuple[Sequence[float], Sequence[float]] | None = None,
    stability: Callable[[np.ndarray, float], bool] | None = None,
    tol: float = 1e-12,
    max_newton: int = 8,
    max_angle: float = 0.5,
    locate_folds: bool = True,
    stop: Callable[[np.ndarray, float], bool] | None = None,
    progress: bool | None = None,
) -> ContinuationResult:
    """Follow the solution curve of ``F(x, p) = 0`` by pseudo-arclength continuation.

    Parameters
    ----------
    F : casadi.Function
        ``F(x, p) -> r`` with ``x`` of shape (n, 1), scalar ``p``, ``r`` of
        shape (n, 1), or ``F(x, p, a) -> r`` with a third input ``a`` held at
        ``parameters``.  Any SX or MX Function; Jacobians by casadi AD.  Only
        the first output is used.  What is derived from ``F`` is cached (see
        the module docstring): pass the same Function again to reuse it.
    x0 : array_like
        Initial guess of the state at ``p0`` (corrected by Newton at fixed ``p0``).
    p0 : float
        Initial parameter.
    parameters : array_like, optional
        Values of the third input of ``F`` (required exactly when it has one).
    tangent : array_like, optional
        A vector ``(dx, dp)`` of n + 1 entries (an estimate of the tangent): the
        start is corrected on the hyperplane through ``(x0, p0)`` normal to it
        instead of at fixed ``p0`` (well conditioned where ``F_x`` is singular or
        nearly so, at a fold or near a bifurcation), and the first tangent is
        oriented along it instead of by ``direction`` (to resume a run).
    direction : {1, -1}
        Initial direction of ``p`` (if the initial tangent has no p-component,
        the sign of its first x-component).
    step, step_min, step_max : float
        Initial, smallest and largest arclength step.
    max_steps : int
        Largest number of accepted steps.
    p_bounds : (float, float)
        The run stops at the first point outside ``[p_min, p_max]`` (kept).
    x_bounds : (array_like, array_like), optional
        Lower and upper bounds of ``x``; the run stops at the first point outside.
    stability : callable, optional
        ``stability(x, p) -> bool`` called at every point.
    tol : float
        Newton tolerance on the step (relative).
    max_newton : int
        Newton iterations per corrector.
    max_angle : float
        Largest angle (rad) between consecutive tangents of an accepted step.
    locate_folds : bool
        Locate each detected fold by the Moore-Spence system.
    stop : callable, optional
        ``stop(x, p) -> bool``; the run ends after the first accepted point
        where it returns True (reason ``"stop"``).
    progress : bool, optional
        Show a tqdm counter of accepted steps (default: only on a terminal).

    Returns
    -------
    ContinuationResult
        Points, tangents, stability, folds and the stop reason.

    Examples
    --------
    >>> import casadi as ca
    >>> x, p = ca.SX.sym("x"), ca.SX.sym("p")
    >>> F = ca.Function("F", [x, p], [x**3 - x - p])  # S-curve, folds at p = -+2/(3 sqrt 3)
    >>> res = continuation(F, [-2.0], -6.0, p_bounds=(-6, 6))
    >>> [round(f.p, 10) for f in res.folds]
    [0.3849001795, -0.3849001795]
    """
    owner = "continuation"
    x0 = np.atleast_1d(finite_array(owner, "x0", x0)).ravel()
    n = x0.size
    system = _system(F, n)
    if system.n_parameters:
        if parameters is None:
            raise ValueError(f"continuation: F has a third input of {system.n_parameters} "
                             "entries; pass parameters")
        values = np.atleast_1d(finite_array(owner, "parameters", parameters)).ravel()
        if values.size != system.n_parameters:
            raise ValueError(f"continuation: parameters must have {system.n_parameters} "
                             f"entries (the third input of F), got {values.size}")
        system.set_parameters(values)
    elif parameters is not None:
        raise ValueError("continuation: parameters given but F has only two inputs (x, p)")
    p0 = real(owner, "p0", p0)
    if tangent is not None:
        tangent = np.atleast_1d(finite_array(owner, "tangent", tangent)).ravel()
        if tangent.size != n + 1 or not np.any(tangent):
            raise ValueError(f"continuation: tangent must be a nonzero vector of {n + 1} "
                             f"entries (dx, dp), got {tangent.size} entries")
    step = real(owner, "step", step)
    step_min = real(owner, "step_min", step_min)
    step_max = real(owner, "step_max", step_max)
    if not (0 < step_min <= step <= step_max):
        raise ValueError(
            f"continuation: need 0 < step_min <= step <= step_max, got {step_min}, {step}, "
            f"{step_max}"
        )
    if direction not in (1, -1) or isinstance(direction, bool):
        raise ValueError(f"continuation: direction must be 1 or -1, got {direction!r}")
    max_steps = integer(owner, "max_steps", max_steps, minimum=1)
    max_newton = integer(owner, "max_newton", max_newton, minimum=1)
    tol = real(owner, "tol", tol, positive=True)
    max_angle = real(owner, "max_angle", max_angle, positive=True, at_most=math.pi)
    locate_folds = flag(owner, "locate_folds", locate_folds)
    progress = flag(owner, "progress", progress, optional=True)
    stability = optional_callable(owner, "stability", stability)
    stop = optional_callable(owner, "stop", stop)
    if not (isinstance(p_bounds, Sequence) and len(p_bounds) == 2
            and all(is_real(b) and not math.isnan(b) for b in p_bounds)
            and p_bounds[0] <= p_bounds[1]):
        raise ValueError(
            f"continuation: p_bounds must be (p_min, p_max) with p_min <= p_max (infinite "
            f"allowed, not NaN), got {p_bounds!r}"
        )
    if x_bounds is None:
        lo, hi = np.full(n, -np.inf), np.full(n, np.inf)
    else:
        try:
            lo, hi = (np.asarray(b, dtype=float).ravel() for b in x_bounds)
        except (TypeError, ValueError):
            raise TypeError(
                f"continuation: x_bounds must be (lower, upper), each {n} numbers, got "
                f"{x_bounds!r}"
            ) from None
        if lo.shape != (n,) or hi.shape != (n,) or np.any(np.isnan(lo)) or np.any(
                np.isnan(hi)) or np.any(lo > hi):
            raise ValueError(
                f"continuation: x_bounds must be (lower, upper), each {n} numbers (not NaN) "
                f"with lower <= upper, got {x_bounds!r}"
            )

    system.busy = True
    try:
        return _follow(system, x0, float(p0), tangent, direction, step, step_min, step_max,
                       max_steps, p_bounds, lo, hi, stability, tol, max_newton, max_angle,
                       locate_folds, stop, progress)
    finally:
        system.busy = False


def _follow(system: _System, x0: np.ndarray, p0: float, orient: np.ndarray | None,
            direction: int, step: float,
            step_min: float, step_max: float, max_steps: int, p_bounds: tuple[float, float],
            lo: np.ndarray, hi: np.ndarray, stability: Callable | None, tol: float,
            max_newton: int, max_angle: float, locate_folds: bool, stop: Callable | None,
            progress: bool | None) -> ContinuationResult:
    """The continuation loop of :func:`continuation` (arguments validated)."""
    n = system.n
    # correct the initial point at fixed p0
    y = np.concatenate([x0, [float(p0)]])
    if orient is None:
        row = np.zeros(n + 1)
        row[-1] = 1.0
    else:
        row = _unit(orient)
    y_c, _ = _newton(system, y, row, y, tol, 4 * max_newton)
    if y_c is None:
        raise ValueError(f"continuation: Newton did not converge at p0={p0} from x0={x0}")
    y = y_c
    t = _null_tangent(system.eval(y)[1])
    sign = t[-1] if abs(t[-1]) > 1e-12 else t[0]
    t = t * (direction * np.sign(sign) if sign != 0 else 1.0)
    if orient is not None and t @ orient < 0:
        t = -t

    ys, ts = [y], [t]
    folds: list[ContinuationFold] = []
    h = step
    reason: StopReason = "max_steps"
    cos_max = math.cos(max_angle)
    bar = tqdm(desc="continuation", unit="step", leave=False,
               disable=None if progress is None else not progress)
    while len(ys) <= max_steps:
        y_pred = y + h * t
        y_new, iters = _newton(system, y_pred.copy(), t, y_pred, tol, max_newton)
        t_new = None
        if y_new is not None:
            t_new = _tangent(system.last_jacobian, t)
            if t_new @ t < cos_max:
                y_new = None
        if y_new is None:
            h *= 0.5
            if h < step_min:
                reason = "step_min" if iters < max_newton else "newton"
                break
            continue
        if locate_folds and t[-1] * t_new[-1] < 0:
            folds.append(_locate_fold(system, y, y_new, t, t_new, len(ys) - 1, tol))
        y, t = y_new, t_new
        ys.append(y)
        ts.append(t)
        bar.update()
        if iters <= 2:
            h = min(step_max, 1.6 * h)
        elif iters >= 5:
            h = max(step_min, 0.6 * h)
        if not (p_bounds[0] <= y[-1] <= p_bounds[1]):
            reason = "p_bounds"
            break
        if np.any(y[:-1] < lo) or np.any(y[:-1] > hi):
            reason = "x_bounds"
            break
        if stop is not None and stop(y[:-1].copy(), float(y[-1])):
            reason = "stop"
            break
    bar.close()
    ya, ta = np.array(ys), np.array(ts)
    stable = None
    if stability is not None:
        stable = np.array([bool(stability(yy[:-1], float(yy[-1]))) for yy in ya])
    return ContinuationResult(x=ya[:, :-1], p=ya[:, -1], tangent=ta, stable=stable,
                              folds=tuple(folds), reason=reason)
