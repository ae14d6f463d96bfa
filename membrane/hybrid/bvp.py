"""Membrane-theory boundary-value problem of the passive annulus (Sec. 5.4, issue 4).

The passive annulus ``R1 <= R <= R2`` (undeformed radii) of an incompressible
membrane in plane stress has the in-plane stretches ``lam_r = dr/dR`` and
``lam_t = r/R`` and ``lam_z = 1/(lam_r lam_t)``.  With the nominal stresses
``s_r = dW/dlam_r`` and ``s_t = dW/dlam_t`` (over mu, from the material's
energy by casadi AD), radial equilibrium is ``d(R s_r)/dR = s_t``.  In
``s = ln(R/R1)`` and with the state ``y = (lam_t, lam_r)`` this is the ODE

    dlam_t/ds = lam_r - lam_t,
    dlam_r/ds = (s_t - s_r - W_rt (lam_r - lam_t)) / W_rr,

(``W_rr = d2W/dlam_r2 > 0``, ``W_rt = d2W/dlam_r dlam_t``) on ``0 <= s <= L``,
``L = ln(R2/R1)``.  For an active (equibiaxial) stretch ``lam_a`` the boundary
conditions are ``lam_t(0) = lam_a`` (continuity of radius at the interface) and
``lam_t(L) = prestretch`` (fixed ring).  The interface radial force balance
``s_r(0) = W_1(lam_a, lam_a) - phi^2 lam_a^3`` then gives the voltage
explicitly, so the branch is parametrised by ``lam_a`` and never by voltage.

Three solvers: Chebyshev collocation with Newton on the exact Jacobian
(:meth:`Annulus.solve_spectral`, :mod:`membrane.hybrid.spectral`; the fast one,
with an error estimate), shooting on the unknown ``q = lam_r(0)`` with a CVODES
integrator and its variational equations (:meth:`Annulus.shoot`; the reference),
and ``scipy.integrate.solve_bvp`` collocation (:meth:`Annulus.solve_collocation`).
"""

from __future__ import annotations

import bisect
import functools
import math
import threading
from typing import Any

import casadi as ca
import numpy as np
from scipy.integrate import solve_bvp

import membrane.hybrid.spectral as spectral
from membrane._checks import finite_array, integer, real
from membrane._fastcall import fast
from membrane.hybrid._admissible import check_stretches
from membrane.hybrid.spectral import (
    SpectralSolution,
    _predict,
    annulus_functions,
    chebyshev_grid,
    collocate,
)

__all__ = ["Annulus", "AnnulusFailure"]

#: CVODES tolerances of the shooting integrator.
ODE_TOL = 1e-12
#: Spectral solutions kept per annulus (over all pre-stretches) as warm starts.
_MAX_STORED = 4096


def _ode_options() -> dict:
    """CVODES options of the annulus: Adams with fixed-point iteration (the ODE is not stiff)."""
    return {"abstol": ODE_TOL, "reltol": ODE_TOL, "max_num_steps": 20000,
            "linear_multistep_method": "adams", "nonlinear_solver_iteration": "functional",
            "disable_internal_warnings": True, "show_eval_warnings": False}


class AnnulusFailure(ValueError):
    """The annulus problem has no admissible solution (lock-up, ``lam_r <= 0``, no convergence).

    A subclass of ``ValueError``: the message says at which active stretch and why.

    Examples
    --------
    >>> import membrane as m
    >>> m.Annulus(m.Gent(Jm=138.8), 4.8).shoot(2.5, 2.0, -0.1)
    Traceback (most recent call last):
    ...
    membrane.hybrid.bvp.AnnulusFailure: annulus: start q0=-0.1 is not admissible at lam_a=2.5
    """


class Annulus:
    """Passive annulus ODE of one material and one radius ratio, with both solvers.

    Parameters
    ----------
    material : membrane.Material
        Incompressible material with a casadi ``energy(lam1, lam2)`` (over mu).
    ratio : float
        Ring radius over active radius, ``R2/R1 > 1`` (the same undeformed and
        after the uniform pre-stretch).

    Examples
    --------
    >>> import membrane as m
    >>> a = Annulus(m.Gent(Jm=138.8), 4.8)
    >>> q, dq = a.shoot(2.0, 2.0, 2.0)  # at lam_a = prestretch the state is uniform
    >>> round(q, 12)
    2.0
    """

    def __init__(self, material: Any, ratio: float) -> None:
        if not (callable(getattr(material, "energy", None))
                and callable(getattr(material, "check_stretch", None))):
            raise TypeError(f"Annulus: material must be a membrane.Material, got {material!r}")
        self.material = material
        self.ratio = real("Annulus", "ratio", ratio, above=1.0)
        self.length = math.log(self.ratio)

    def __getstate__(self) -> dict[str, Any]:
        return {"material": self.material, "ratio": self.ratio, "length": self.length}

    # --------------------------------------------------- spectral collocation
    @functools.cached_property
    def _solutions(self) -> dict[float, dict[float, SpectralSolution]]:
        """Spectral solutions by prestretch and active stretch: warm starts and profiles."""
        return {}

    @functools.cached_property
    def _solution_keys(self) -> dict[float, list[float]]:
        """The active stretches of :attr:`_solutions`, sorted, per prestretch."""
        return {}

    @functools.cached_property
    def _lock(self) -> threading.Lock:
        """Guards :attr:`_solutions` (membranes in several threads may share the annulus)."""
        return threading.Lock()

    def solve_spectral(self, lam_a: float, prestretch: float, q0: float | None = None,
                       orders: tuple[int, ...] | None = None) -> SpectralSolution:
        """Solve the annulus by Chebyshev collocation (Newton, exact Jacobian, error estimate).

        The start is the tangent predictor from the nearest solution solved
        before at the same pre-stretch; without one, the quadratic in ``s``
        with ``lam_r(0) = q0`` (or the straight line).  See
        :mod:`membrane.hybrid.spectral` for the method and its error estimate.

        Parameters
        ----------
        lam_a : float
            Active stretch (hoop stretch at the interface).
        prestretch : float
            Hoop stretch held by the ring.
        q0 : float, optional
            Guess of ``lam_r(R1+)`` when no neighbouring solution is known.
        orders : tuple of int, optional
            Node counts to try (ascending, each >= 4); default
            :data:`membrane.hybrid.spectral.ORDERS`.

        Returns
        -------
        SpectralSolution
            ``.q``, ``.dq`` (as :meth:`shoot`), ``.error`` (estimated error of
            the stretches) and ``.profile(s)``.

        Raises
        ------
        AnnulusFailure
            If Newton finds no admissible solution, or the solution is at or past
            the lock-up.

        Examples
        --------
        >>> import membrane as m
        >>> a = m.Annulus(m.Gent(Jm=138.8), 4.8)
        >>> sol = a.solve_spectral(2.5, 2.0)
        >>> bool(abs(sol.q - a.shoot(2.5, 2.0, 2.0)[0]) < 1e-10), sol.error < 1e-10
        (True, True)
        """
        owner = "Annulus.solve_spectral"
        lam_a = real(owner, "lam_a", lam_a, positive=True)
        prestretch = real(owner, "prestretch", prestretch, positive=True)
        if q0 is not None:
            q0 = real(owner, "q0", q0, positive=True)
        if orders is not None:
            if not (isinstance(orders, tuple) and orders
                    and all(isinstance(n, int) and not isinstance(n, bool) and n >= 4
                            for n in orders) and list(orders) == sorted(orders)):
                raise ValueError(f"{owner}: orders must be a non-empty ascending tuple of "
                                 f"ints >= 4, got {orders!r}")
        check_stretches(self.material, lam_a, lam_a)
        check_stretches(self.material, prestretch, prestretch)
        with self._lock:
            known = self._solutions.setdefault(prestretch, {})
            keys = self._solution_keys.setdefault(prestretch, [])
            sol = known.get(lam_a)
            if sol is not None and (orders is None or sol.grid.n in orders):
                return sol
            warm = _predict(known, keys, lam_a) if known else None
        cold = None
        if q0 is not None:
            grid = chebyshev_grid(self.length, (orders or spectral.ORDERS)[0])
            s, L = grid.s, self.length  # noqa: N806
            curve = (prestretch - lam_a - (q0 - lam_a) * L) / L**2
            cold = (lam_a + (q0 - lam_a) * s + curve * s**2, grid.n)
        sol = collocate(self.material, self.length, lam_a, prestretch, warm or cold, orders)
        if sol is None and warm is not None:  # a poor predictor: start again from q0
            sol = collocate(self.material, self.length, lam_a, prestretch, cold, orders)
        if sol is None:
            raise AnnulusFailure(f"annulus collocation found no admissible solution at "
                                 f"lam_a={lam_a!r}; the state is near the lock-up or lam_r -> 0")
        lam_r = sol.grid.ip @ sol.y
        try:
            check_stretches(self.material, lam_r, sol.y)
        except ValueError as exc:
            raise AnnulusFailure(f"annulus solution at lam_a={lam_a!r} is inadmissible: "
                                 f"{exc}") from None
        if orders is None:
            with self._lock:
                if sum(len(k) for k in self._solution_keys.values()) > _MAX_STORED:
                    for store in (*self._solutions.values(), *self._solution_keys.values()):
                        store.clear()
                if lam_a not in known:
                    bisect.insort(keys, lam_a)
                known[lam_a] = sol
        return sol

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)

    # ------------------------------------------------------------ casadi model
    @functools.cached_property
    def _grids(self) -> dict[tuple, ca.Function]:
        return {}

    @functools.cached_property
    def _fun(self) -> dict[str, ca.Function]:
        lr, lt = ca.SX.sym("lam_r"), ca.SX.sym("lam_t")
        w = self.material.energy(lr, lt)
        w1, w2 = ca.gradient(w, lr), ca.gradient(w, lt)
        w11, w12 = ca.gradient(w1, lr), ca.gradient(w1, lt)
        y = ca.vertcat(lt, lr)
        rhs = ca.vertcat(lr - lt, (w2 - w1 - w12 * (lr - lt)) / w11)
        dae = {"x": y, "ode": rhs}
        # the end state and its sensitivity d y(L)/d y(0) from the variational equations
        # Y' = (d rhs/dy) Y, Y(0) = I, integrated with the state (one CVODES run; casadi's
        # own integrator sensitivities cost about 40 times more here)
        sens = ca.SX.sym("Y", 2, 2)
        variational = {"x": ca.vertcat(y, ca.vec(sens)),
                       "ode": ca.vertcat(rhs, ca.vec(ca.mtimes(ca.jacobian(rhs, y), sens)))}
        end = ca.integrator("annulus", "cvodes", variational, 0.0, self.length, _ode_options())
        y0 = ca.MX.sym("y0", 2)
        yf = end(x0=ca.vertcat(y0, ca.DM([1.0, 0.0, 0.0, 1.0])))["xf"]
        return {
            "dae": dae,
            "end": ca.Function("end", [y0], [yf[:2], ca.reshape(yf[2:], 2, 2)]),
            "rhs": ca.Function("rhs", [y], [rhs, ca.jacobian(rhs, y)]),
        }

    def stress(self, lam_r: Any, lam_t: Any) -> tuple[np.ndarray, ...]:
        """Nominal stresses and stiffnesses ``(s_r, s_t, W_rr, W_rt)`` over mu (vectorised).

        Parameters
        ----------
        lam_r, lam_t : float or array_like
            Radial and hoop stretches (positive, before lock-up; broadcast).

        Examples
        --------
        >>> import membrane as m
        >>> a = m.Annulus(m.Gent(Jm=138.8), 4.8)
        >>> s_r, s_t, w_rr, w_rt = a.stress(2.0, 2.0)
        >>> bool(s_r == s_t)  # equibiaxial: equal stresses
        True
        """
        self.material.check_stretch(lam_r, lam_t)
        return self._stress(lam_r, lam_t)

    def _stress(self, lam_r: Any, lam_t: Any) -> tuple[np.ndarray, ...]:
        """:meth:`stress` without the check (the caller has checked the stretches)."""
        if isinstance(lam_r, float) and isinstance(lam_t, float):
            return tuple(fast(annulus_functions(self.material)["stress"]).scalars(lam_r, lam_t))
        a, b = np.broadcast_arrays(np.asarray(lam_r, float), np.asarray(lam_t, float))
        n = max(a.size, 1)
        maps = self._grids.setdefault("stress", {})
        if n not in maps:
            stress = annulus_functions(self.material)["stress"]
            maps[n] = stress if n == 1 else stress.map(n)
        out = fast(maps[n])(a.ravel(), b.ravel())
        return tuple(o.reshape(a.shape) for o in out)

    def profile(self, lam_a: float, q: float, s: np.ndarray) -> np.ndarray:
        """State ``(lam_t, lam_r)`` at the points ``s`` (ascending from 0), shape (2, len(s)).

        Parameters
        ----------
        lam_a : float
            Active stretch, the hoop stretch ``lam_t`` at the interface ``s = 0``.
        q : float
            Radial stretch ``lam_r`` just outside the interface (from :meth:`shoot`).
        s : array_like
            Points ``s = ln(R/R1)``, strictly increasing from 0 (at least 2).

        Examples
        --------
        >>> import membrane as m
        >>> a = m.Annulus(m.Gent(Jm=138.8), 4.8)
        >>> a.profile(2.0, 2.0, [0.0, 0.5, a.length]).round(12)  # uniform at lam_a = prestretch
        array([[2., 2., 2.],
               [2., 2., 2.]])
        """
        lam_a, q = self._start("Annulus.profile", lam_a, q)
        s = finite_array("Annulus.profile", "s", s, ndim=1)
        if s.size < 2 or s[0] != 0 or np.any(np.diff(s) <= 0):
            raise ValueError(
                f"Annulus.profile: s must be at least 2 strictly increasing points from 0, "
                f"got {s!r}"
            )
        key = tuple(s)
        grid = self._grids.get(key)
        if grid is None:
            integ = ca.integrator("annulus_grid", "cvodes", self._fun["dae"], 0.0, list(s[1:]),
                                  _ode_options())
            y0 = ca.MX.sym("y0", 2)
            grid = ca.Function("annulus_profile", [y0], [integ(x0=y0)["xf"]])
            self._grids[key] = grid
        try:
            yf = fast(grid)([lam_a, q])[0]
        except RuntimeError as exc:
            raise AnnulusFailure(f"annulus integration failed at lam_a={lam_a!r}: {exc}") from None
        return np.column_stack([[lam_a, q], yf])

    def _start(self, owner: str, lam_a: Any, q: Any) -> tuple[float, float]:
        lam_a = real(owner, "lam_a", lam_a, positive=True)
        q = real(owner, "q", q, positive=True)
        self.material.check_stretch(q, lam_a)
        return lam_a, q

    # ---------------------------------------------------------------- shooting
    def _end(self, lam_a: float, q: float) -> tuple[np.ndarray, np.ndarray] | None:
        if not (q > 0 and np.isfinite(q)):
            return None
        try:
            yf, jac = fast(self._fun["end"])([lam_a, q])
        except RuntimeError:
            return None
        yf = yf.ravel()
        if not (np.all(np.isfinite(yf)) and np.all(np.isfinite(jac)) and yf[1] > 0):
            return None
        return yf, jac

    def shoot(self, lam_a: float, prestretch: float, q0: float,
              tol: float = 1e-12) -> tuple[float, float]:
        """Interface radial stretch ``q = lam_r(R1+)`` with ``lam_t(R2) = prestretch``, by shooting.

        Damped Newton on ``lam_t(L; lam_a, q) - prestretch`` with the CVODES
        sensitivity; a step that leaves the admissible set (``lam_r <= 0``,
        lock-up, integrator failure) is halved.

        Parameters
        ----------
        lam_a : float
            Active stretch (hoop stretch at the interface).
        prestretch : float
            Hoop stretch held by the ring.
        q0 : float
            Start of the Newton iteration (e.g. the previous branch point).
        tol : float
            Tolerance on ``lam_t(R2) - prestretch``, relative to ``max(1, prestretch)``.

        Returns
        -------
        q, dq_dlam : float
            The solution and its tangent ``dq/dlam_a`` (implicit function theorem).

        Raises
        ------
        AnnulusFailure
            If no admissible solution is found from the start ``q0``, or the
            solution is at or past the lock-up at the interface or at the ring.

        Examples
        --------
        >>> import membrane as m
        >>> a = m.Annulus(m.Gent(Jm=138.8), 4.8)
        >>> q, dq = a.shoot(2.5, 2.0, 2.0)
        >>> bool(q < 2.0 and dq < 0)  # the annulus is pulled inwards: lam_r < lam_t
        True
        """
        lam_a = real("Annulus.shoot", "lam_a", lam_a, positive=True)
        prestretch = real("Annulus.shoot", "prestretch", prestretch, positive=True)
        q0 = real("Annulus.shoot", "q0", q0)
        tol = real("Annulus.shoot", "tol", tol, positive=True)
        self.material.check_stretch(lam_a)
        self.material.check_stretch(prestretch)
        q = q0
        cur = self._end(lam_a, q)
        if cur is None:
            raise AnnulusFailure(f"annulus: start q0={q0!r} is not admissible at lam_a={lam_a!r}")
        for _ in range(60):
            g = cur[0][0] - prestretch
            if abs(g) <= tol * max(1.0, prestretch):
                return self._admissible(lam_a, q, cur)
            dq = -g / cur[1][0, 1]
            for _ in range(30):
                trial = self._end(lam_a, q + dq)
                if trial is not None and abs(trial[0][0] - prestretch) < abs(g) * (1 + 1e-9):
                    break
                dq *= 0.5
            else:  # no decrease: accept at the integrator's noise floor, else fail
                if abs(g) <= 1e-10 * max(1.0, prestretch):
                    return self._admissible(lam_a, q, cur)
                break
            q, cur = q + dq, trial
        raise AnnulusFailure(
            f"annulus shooting did not converge at lam_a={lam_a!r} (last q={q!r}); the state "
            "is near the lock-up or lam_r -> 0"
        )

    def _admissible(self, lam_a: float, q: float,
                    cur: tuple[np.ndarray, np.ndarray]) -> tuple[float, float]:
        """``(q, dq/dlam_a)`` after checking the lock-up at both edges of the annulus."""
        (lam_t_end, lam_r_end), jac = cur
        try:
            self.material.check_stretch(np.array([q, lam_r_end]), np.array([lam_a, lam_t_end]))
        except ValueError as exc:
            raise AnnulusFailure(f"annulus solution at lam_a={lam_a!r} is inadmissible: "
                                 f"{exc}") from None
        return q, float(-jac[0, 0] / jac[0, 1])

    # ----------------------------------------------------------- collocation
    def solve_collocation(self, lam_a: float, prestretch: float, guess: np.ndarray | None = None,
                          nodes: int = 41, tol: float = 1e-10) -> Any:
        """Solve the same BVP with ``scipy.integrate.solve_bvp``; returns its result object.

        Parameters
        ----------
        lam_a : float
            Active stretch (``lam_t`` at the interface).
        prestretch : float
            Hoop stretch held by the ring.
        guess : array_like, optional
            State ``(lam_t, lam_r)`` at ``nodes`` equally spaced points, shape
            ``(2, nodes)``; default the linear interpolation between the two
            boundary values.
        nodes : int
            Initial mesh nodes (>= 2).
        tol : float
            Collocation tolerance of ``solve_bvp``.

        Returns
        -------
        scipy.integrate._bvp.BVPResult
            With ``sol.y[1, 0]`` the interface radial stretch.

        Examples
        --------
        >>> import membrane as m
        >>> a = m.Annulus(m.Gent(Jm=138.8), 4.8)
        >>> sol = a.solve_collocation(2.5, 2.0)
        >>> bool(abs(sol.y[1, 0] - a.shoot(2.5, 2.0, 2.0)[0]) < 1e-8)  # the two solvers agree
        True
        """
        owner = "Annulus.solve_collocation"
        lam_a = real(owner, "lam_a", lam_a, positive=True)
        prestretch = real(owner, "prestretch", prestretch, positive=True)
        self.material.check_stretch(lam_a)
        self.material.check_stretch(prestretch)
        nodes = integer(owner, "nodes", nodes, minimum=2)
        tol = real(owner, "tol", tol, positive=True)
        if guess is not None:
            guess = finite_array(owner, "guess", guess)
            if guess.shape != (2, nodes):
                raise ValueError(f"{owner}: guess must have shape (2, nodes) = (2, {nodes}), got "
                                 f"{guess.shape}")
        s = np.linspace(0.0, self.length, nodes)
        if guess is None:
            guess = np.vstack([np.linspace(lam_a, prestretch, nodes),
                               np.full(nodes, 0.5 * (lam_a + prestretch))])
        rhs = self._fun["rhs"]

        def fun(_s: np.ndarray, y: np.ndarray) -> np.ndarray:
            return np.asarray(rhs(y)[0])

        def jac(_s: np.ndarray, y: np.ndarray) -> np.ndarray:
            j = np.asarray(rhs(y)[1])  # (2, 2 n): horizontally stacked 2 x 2 blocks
            return j.reshape(2, -1, 2).transpose(0, 2, 1)

        def bc(ya: np.ndarray, yb: np.ndarray) -> np.ndarray:
            return np.array([ya[0] - lam_a, yb[0] - prestretch])

        def bc_jac(_ya: np.ndarray, _yb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            return np.array([[1.0, 0.0], [0.0, 0.0]]), np.array([[0.0, 0.0], [1.0, 0.0]])

        sol = solve_bvp(fun, bc, s, guess, fun_jac=jac, bc_jac=bc_jac, tol=tol,
                        bc_tol=1e-12, max_nodes=200000)
        if not sol.success:
            raise AnnulusFailure(f"solve_bvp failed at lam_a={lam_a!r}: {sol.message}")
        return sol
