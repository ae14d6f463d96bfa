"""Harmonic balance of a viscoelastic membrane over all its states (stretch and dashpots).

A viscoelastic membrane (:class:`membrane.ViscoelasticMaterial`, e.g. VHB 4910
with three Maxwell branches) has the state ``[lam, lam', xi_1, ..., xi_n]``:
Eq. 5.7 with the free energy ``u(lam, xi)`` of all networks at fixed ``xi``,
plus one first-order evolution law ``xi_b' = g_b(lam, xi_b)`` per branch
(:mod:`membrane.materials.viscoelastic`).  A periodic orbit has every state
periodic, so the unknowns are the samples of ``lam`` and of every ``xi_b`` at
the ``N = 2H + 1`` nodes (:mod:`membrane.periodic.harmonic`), and the
residuals, with ``f = membrane.ode`` (the Function ``m.simulate`` integrates)::

    m(lam_j) (w^2 (D^2 lam)_j - f_2(x_j, phi_j)) = 0               (Eq. 5.7 times the mass)
    tau_b (w (D xi_b)_j - f_{2+b}(x_j, phi_j))  = 0                (first order, times tau_b)

at every node ``j`` (``w = Omega / k``, ``x_j = [lam_j, w (D lam)_j, xi_j]``).
The first row is exactly the elastic harmonic-balance residual; the factor
``tau_b`` makes the branch rows O(1) for every relaxation time (the mean of
``xi_b``, fixed by ``mean g_b = 0``, stays well conditioned as ``tau_b`` grows).
casadi differentiates the whole residual: exact Jacobians for Newton, the
continuation and its Moore-Spence fold system.  The error estimate is the
largest tail of the stretch and the inelastic stretches
(:func:`membrane.periodic.harmonic.tail_error`).

A branch that never relaxes (``tau = math.inf``) has no periodic steady
state of its own (its inelastic stretch keeps its initial value): use
``membrane.instantaneous(xi)`` instead; such membranes are rejected.

Floquet multipliers come from the monodromy matrix of the full state
(CVODES sensitivities, :func:`membrane.periodic.floquet.flow_function`), a
fourth-order Magnus product or Hill's method on the full state.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import casadi as ca
import numpy as np

from membrane.actuator.continuation import continuation
from membrane.actuator.membrane import CircularMembrane
from membrane.periodic.harmonic import PARAMETERS, differentiation_matrix, resample, tail_error

__all__ = [
    "ViscousHarmonicSystem", "branch_dissipation", "check_viscous", "expm_batch", "solve_orbit",
    "viscous_system",
]


def check_viscous(owner: str, membrane: CircularMembrane) -> None:
    """Reject branches that never relax (their inelastic stretch is not periodic-determined).

    Parameters
    ----------
    owner : str
        Name of the calling function (for the message).
    membrane : CircularMembrane
        A viscoelastic membrane.

    Examples
    --------
    >>> import math, membrane as m
    >>> v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
    ...                            branches=[(m.NeoHookean(), 1.0, math.inf)])
    >>> check_viscous("f", m.CircularMembrane(v, chi=1.0))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: f: branch 1 of the material never relaxes (relaxation time inf): ...
    """
    for i, tau in enumerate(membrane.relaxation_times):
        if not math.isfinite(tau):
            raise ValueError(
                f"{owner}: branch {i + 1} of the material never relaxes (relaxation time "
                f"{tau}): its inelastic stretch keeps its initial value, so no periodic steady "
                "state is defined; use membrane.instantaneous(xi) for the frozen branch")


class ViscousHarmonicSystem:
    """Harmonic-balance residual over ``[lam, xi_1, ..., xi_n]`` of a viscoelastic membrane.

    The unknown vector ``z`` stacks the ``N`` samples of the stretch and then of
    each inelastic stretch (length ``N (1 + n)``).  Same methods as
    :class:`membrane.periodic.harmonic.HarmonicSystem`, on ``z``.

    Parameters
    ----------
    membrane : CircularMembrane
        A membrane with a viscoelastic material (finite relaxation times).
    cos, sin : tuple of float
        Fourier coefficients of the waveform shape.
    harmonics : int
        Harmonics H (``N = 2H + 1`` samples per state).
    multiple : int
        Orbit period in forcing periods.

    Examples
    --------
    >>> import membrane as m
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0, damping=0.05), (1.0,), (), 4, 1)
    >>> vs.n, vs.size, vs.residual.size_in(0)
    (9, 18, (18, 1))
    """

    def __init__(self, membrane: CircularMembrane, cos: tuple[float, ...],
                 sin: tuple[float, ...], harmonics: int, multiple: int) -> None:
        from membrane.periodic.waveform import Waveform

        check_viscous("ViscousHarmonicSystem", membrane)
        self.membrane = membrane
        self.cos, self.sin = cos, sin
        self.harmonics = harmonics
        self.multiple = multiple
        self.branches = nb = membrane.n_inelastic
        self.times = np.array(membrane.relaxation_times, dtype=float)
        self.n = n = 2 * harmonics + 1
        self.size = n * (1 + nb)
        self.s = 2 * np.pi * np.arange(n) / n
        self.D = differentiation_matrix(n)
        self.shape = np.asarray(Waveform(0.0, 1.0, cos=cos, sin=sin).shape(multiple * self.s),
                                dtype=float)
        z, q = ca.SX.sym("z", self.size), ca.SX.sym("q", 3)
        w = q[0] / multiple
        cols = ca.reshape(z, n, 1 + nb)  # column 0: lam, column b: xi_b
        lam = cols[:, 0]
        rate = w * ca.mtimes(ca.DM(self.D), lam)
        acc = w**2 * ca.mtimes(ca.DM(self.D @ self.D), lam)
        phi = q[1] + q[2] * ca.DM(self.shape)
        states = ca.horzcat(lam, rate, cols[:, 1:]).T  # (2 + nb, n)
        f = membrane.ode.map(n)(states, phi.T)  # (2 + nb, n)
        mass = 1 + (2.0 / 3.0) * membrane.eta**2 * lam**-6
        rows = [mass * (acc - f[1, :].T)]
        for b in range(nb):
            # D annihilates constants: differentiating xi - xi_0 (the same derivative)
            # keeps the rounding of the tau-scaled row at the size of the oscillation
            xi = cols[:, 1 + b]
            xi_rate = w * ca.mtimes(ca.DM(self.D), xi - xi[0])
            rows.append(float(self.times[b]) * (xi_rate - f[2 + b, :].T))
        res = ca.vertcat(*rows)
        self._z, self._q = z, q
        #: ``residual(z, q) -> r`` with ``q = [omega, dc, ac]``.
        self.residual = ca.Function("vhb_residual", [z, q], [res], ["z", "q"], ["r"])
        #: ``jacobian(z, q) -> (r, dr/dz)``.
        self.jacobian = ca.Function("vhb_jacobian", [z, q], [res, ca.jacobian(res, z)],
                                    ["z", "q"], ["r", "J"])
        x, u = ca.SX.sym("x", 2 + nb), ca.SX.sym("u")
        #: ``ode_jacobian(x, phi) -> df/dx`` of the full first-order system, mapped over nodes.
        self.ode_jacobian = ca.Function("ode_jacobian", [x, u],
                                        [ca.jacobian(membrane.ode(x, u), x)])
        self._maps: dict[int, ca.Function] = {}

    # ----------------------------------------------------------------- layout
    def split(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Stretch samples (N,) and inelastic samples (n, N) of ``z``.

        Parameters
        ----------
        z : numpy.ndarray
            Unknown vector.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0), (1.0,), (), 1, 1)
        >>> [a.shape for a in vs.split(np.arange(6.0))]
        [(3,), (1, 3)]
        """
        z = np.asarray(z, dtype=float)
        return z[:self.n], z[self.n:].reshape(self.branches, self.n)

    def join(self, lam: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """The unknown vector from stretch (N,) and inelastic (n, N) samples.

        Parameters
        ----------
        lam : numpy.ndarray
            Stretch samples.
        xi : numpy.ndarray
            Inelastic stretch samples, one row per branch.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0), (1.0,), (), 1, 1)
        >>> vs.join(np.ones(3), np.zeros((1, 3))).tolist()
        [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
        """
        return np.concatenate([np.asarray(lam, dtype=float).ravel(),
                               np.asarray(xi, dtype=float).ravel()])

    def relaxed_start(self, lam: np.ndarray, omega: float) -> np.ndarray:
        """Unknown vector from stretch samples with each ``xi_b`` the linear relaxation of lam.

        ``xi_b`` harmonic ``k`` is ``lam_k / (1 + i k w tau_b)`` (the small-strain
        law ``xi' = (lam - xi) / tau``): a Newton start for any stretch guess.

        Parameters
        ----------
        lam : numpy.ndarray
            Stretch samples (any odd count; resampled to N).
        omega : float
            Forcing frequency Omega.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0), (1.0,), (), 2, 1)
        >>> bool(np.allclose(vs.relaxed_start(np.full(5, 1.3), 1.0), 1.3))
        True
        """
        lam = resample(np.asarray(lam, dtype=float), self.n)
        k = np.fft.rfftfreq(self.n, 1.0 / self.n)
        c = np.fft.rfft(lam)
        w = omega / self.multiple
        xi = np.array([np.fft.irfft(c / (1 + 1j * k * w * tau), self.n) for tau in self.times])
        return self.join(lam, xi)

    def state(self, z: np.ndarray, omega: float) -> np.ndarray:
        """Full state ``[lam, lam', xi...]`` at every node, shape (2 + n, N).

        Parameters
        ----------
        z : numpy.ndarray
            Unknown vector.
        omega : float
            Forcing frequency Omega.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0), (1.0,), (), 2, 1)
        >>> vs.state(np.full(10, 1.2), 1.0).shape
        (3, 5)
        """
        lam, xi = self.split(z)
        return np.vstack([lam, self.rate(lam, omega), xi])

    def error(self, z: np.ndarray) -> float:
        """Truncation error estimate: the largest tail over the stretch and every ``xi_b``.

        Parameters
        ----------
        z : numpy.ndarray
            Unknown vector.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0), (1.0,), (), 4, 1)
        >>> vs.error(np.full(18, 1.2)) < 1e-15
        True
        """
        lam, xi = self.split(z)
        return max([tail_error(lam)] + [tail_error(r) for r in xi])

    # ------------------------------------------------------ HarmonicSystem API
    def continuation_function(self, parameter: str, q: np.ndarray) -> ca.Function:
        """``F(z, p)``: the residual with one entry of ``q`` free.

        Parameters
        ----------
        parameter : {"omega", "dc", "ac"}
            The free parameter.
        q : numpy.ndarray
            Values of the other parameters.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0), (1.0,), (), 2, 1)
        >>> vs.continuation_function("omega", np.array([1.0, 0.1, 0.01])).name()
        'vhb_omega'
        """
        i = PARAMETERS.index(parameter)
        p = ca.SX.sym("p")
        qq = [ca.SX(float(v)) for v in q]
        qq[i] = p
        return ca.Function(f"vhb_{parameter}", [self._z, p],
                           [self.residual(self._z, ca.vertcat(*qq))])

    def scaled_function(self, parameter: str, q: np.ndarray) -> ca.Function:
        """``F(y, p) = r(sqrt(N) y, p)``: arclength as the RMS change of all states.

        Parameters
        ----------
        parameter : {"omega", "dc", "ac"}
            The free parameter.
        q : numpy.ndarray
            Values of the other parameters.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0), (1.0,), (), 2, 1)
        >>> vs.scaled_function("ac", np.array([1.0, 0.1, 0.0])).size_in(0)
        (10, 1)
        """
        fn = self.continuation_function(parameter, q)
        y, p = ca.SX.sym("y", self.size), ca.SX.sym("p")
        return ca.Function("vhb_scaled", [y, p], [fn(math.sqrt(self.n) * y, p)])

    def rate(self, lam: np.ndarray, omega: float) -> np.ndarray:
        """Samples of ``dlam/dtau`` from stretch samples (spectral derivative).

        Parameters
        ----------
        lam : numpy.ndarray
            Stretch samples (N,).
        omega : float
            Forcing frequency Omega.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0), (1.0,), (), 4, 1)
        >>> bool(np.allclose(vs.rate(np.cos(vs.s), 2.0), -2.0 * np.sin(vs.s)))
        True
        """
        return (omega / self.multiple) * (self.D @ np.asarray(lam, dtype=float))

    def phi(self, q: np.ndarray) -> np.ndarray:
        """Voltage samples at the nodes.

        Parameters
        ----------
        q : numpy.ndarray
            ``[omega, dc, ac]``.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> vs = viscous_system(m.CircularMembrane(v, chi=1.0), (1.0,), (), 1, 1)
        >>> round(float(vs.phi(np.array([1.0, 0.2, 0.01]))[0]), 12)
        0.21
        """
        return q[1] + q[2] * self.shape

    def solve(self, z: np.ndarray, q: np.ndarray, tol: float = 1e-12,
              max_iter: int = 40) -> np.ndarray | None:
        """Newton's method on all states from ``z`` at fixed ``q`` (None if it fails).

        Parameters
        ----------
        z : numpy.ndarray
            Initial unknown vector.
        q : numpy.ndarray
            ``[omega, dc, ac]``.
        tol : float
            Tolerance on the Newton step (relative).
        max_iter : int
            Largest number of iterations.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> mem = m.CircularMembrane(v, chi=1.0)
        >>> vs = viscous_system(mem, (1.0,), (), 2, 1)
        >>> z = vs.solve(np.full(10, 1.2), np.array([1.0, 0.0, 0.0]))
        >>> bool(np.allclose(z, mem.prestretch))
        True
        """
        z = np.array(z, dtype=float)
        limit = self.membrane.max_stretch
        for _ in range(max_iter):
            r, j = self.jacobian(z, q)
            r, j = np.asarray(r, dtype=float).ravel(), np.asarray(j, dtype=float)
            if not (np.all(np.isfinite(r)) and np.all(np.isfinite(j))):
                return None
            try:
                step = np.linalg.solve(j, r)
            except np.linalg.LinAlgError:
                return None
            scale = 1.0
            while np.any(z - scale * step <= 0) or np.any(z[:self.n] - scale * step[:self.n]
                                                          >= limit):
                scale *= 0.5
                if scale < 1e-6:
                    return None
            z = z - scale * step
            if scale == 1.0 and np.linalg.norm(step) <= tol * (1 + np.linalg.norm(z)):
                r = np.asarray(self.residual(z, q), dtype=float).ravel()
                ok = np.all(np.isfinite(r)) and np.linalg.norm(r) <= 1e4 * tol * (
                    1 + np.linalg.norm(z))
                return z if ok else None
        return None

    def from_rest(self, owner: str, omega: float, dc: float, ac: float,
                  lam0: float) -> np.ndarray:
        """The orbit connected to the relaxed DC equilibrium ``lam0``.

        Newton from the equilibrium (its first step is the linear response), else
        continuation in the AC level from 0.

        Parameters
        ----------
        owner : str
            Caller name for messages.
        omega, dc, ac : float
            Forcing frequency, DC level and AC amplitude.
        lam0 : float
            The stable (long-term) equilibrium stretch at ``dc``.

        Returns
        -------
        numpy.ndarray
            The unknown vector.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
        >>> vs = viscous_system(mem, (1.0,), (), 6, 1)
        >>> lam0 = m.equilibria(mem, 0.2)[0].stretch
        >>> z = vs.from_rest("f", 2.0, 0.2, 0.01, lam0)
        >>> bool(vs.error(z) < 1e-8)
        True
        """
        q = np.array([omega, dc, ac])
        z = self.solve(np.full(self.size, lam0), q)
        if z is not None:
            return z
        root = math.sqrt(self.n)
        fn = self.scaled_function("ac", q)
        h = min(0.25 * ac, 0.02)
        path = continuation(fn, np.full(self.size, lam0 / root), 0.0, step=h, step_max=h,
                            p_bounds=(-math.inf, ac), max_steps=2000, locate_folds=False,
                            progress=False, stop=lambda y, p: bool(np.any(y <= 0)))
        if path.reason != "p_bounds":
            raise ValueError(
                f"{owner}: no periodic orbit connected to rest at omega={omega:.6g}: "
                f"continuation in phi_ac stopped ({path.reason}) at phi_ac={path.p[-1]:.6g} < "
                f"{ac:.6g} (a fold: the membrane jumps or snaps through); pass a guess")
        a, b = path.p[-2], path.p[-1]
        w = (ac - a) / (b - a)
        z = self.solve(root * ((1 - w) * path.x[-2] + w * path.x[-1]), q)
        if z is None:
            raise ValueError(f"{owner}: Newton failed at the end of the phi_ac continuation")
        return z

    # ---------------------------------------------------------------- Floquet
    def multipliers(self, z: np.ndarray, q: np.ndarray,
                    method: str) -> tuple[np.ndarray, float]:
        """Floquet multipliers of the full state (largest first) and the shooting defect.

        Parameters
        ----------
        z : numpy.ndarray
            Converged unknown vector.
        q : numpy.ndarray
            ``[omega, dc, ac]``.
        method : {"monodromy", "magnus", "hill"}
            CVODES monodromy (also gives the defect ``max |x(kT) - x(0)|``), a
            fourth-order Magnus product along the orbit, or Hill's method.

        Returns
        -------
        multipliers : numpy.ndarray
            ``2 + n`` multipliers.
        defect : float
            NaN unless ``method == "monodromy"``.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
        >>> vs = viscous_system(mem, (1.0,), (), 4, 1)
        >>> z = np.full(18, mem.prestretch)
        >>> rho, d = vs.multipliers(z, np.array([1.0, 0.0, 0.0]), "monodromy")
        >>> rho.shape, bool(np.all(np.abs(rho) < 1)), d < 1e-10
        ((3,), True, True)
        """
        if method == "monodromy":
            from membrane.periodic.floquet import flow_function

            fn = flow_function(self.membrane, self.cos, self.sin, self.multiple)
            x0 = self.state(z, q[0])[:, 0]
            try:
                xf, mono = fn(x0, q)
            except RuntimeError as exc:
                raise RuntimeError(f"monodromy: CVODES failed on the orbit at omega={q[0]:.6g}: "
                                   f"{str(exc).splitlines()[-1]}") from exc
            defect = float(np.max(np.abs(np.asarray(xf, dtype=float).ravel() - x0)))
            rho = np.linalg.eigvals(np.asarray(mono, dtype=float))
        elif method == "magnus":
            rho, defect = np.linalg.eigvals(self.magnus_monodromy(z, q)), math.nan
        else:
            rho, defect = self.hill_multipliers(z, q), math.nan
        return rho[np.argsort(-np.abs(rho))], defect

    def _jacobians(self, x: np.ndarray, phi: np.ndarray) -> np.ndarray:
        count = x.shape[1]
        if count not in self._maps:  # building a map costs more than evaluating it
            self._maps[count] = self.ode_jacobian.map(count)
        a = np.asarray(self._maps[count](x, phi.reshape(1, -1)), dtype=float)
        d = x.shape[0]
        return a.reshape(d, -1, d).transpose(1, 0, 2)  # [j] = A at point j

    def magnus_monodromy(self, z: np.ndarray, q: np.ndarray,
                         intervals: int | None = None) -> np.ndarray:
        """Monodromy of the full state by a fourth-order Magnus product (``max(64, 4N)`` steps).

        Parameters
        ----------
        z : numpy.ndarray
            Converged unknown vector.
        q : numpy.ndarray
            ``[omega, dc, ac]``.
        intervals : int, optional
            Number of steps.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
        >>> vs = viscous_system(mem, (1.0,), (), 4, 1)
        >>> vs.magnus_monodromy(np.full(18, mem.prestretch), np.array([1.0, 0, 0])).shape
        (3, 3)
        """
        m = intervals or max(64, 4 * self.n)
        w = q[0] / self.multiple
        h = 2 * np.pi / m
        g = np.array([0.5 - math.sqrt(3) / 6, 0.5 + math.sqrt(3) / 6])
        s = (np.arange(m)[:, None] + g[None, :]).ravel() * h
        lam, xi = self.split(z)
        k = np.arange(self.n // 2 + 1)
        e = np.exp(1j * np.outer(s, k))

        def coefficients(v: np.ndarray) -> np.ndarray:
            c = np.fft.rfft(v) / self.n
            c[1:] *= 2
            return c

        c = coefficients(lam)
        rows = [np.real(e @ c), w * np.real(e @ (1j * k * c))]
        rows += [np.real(e @ coefficients(r)) for r in xi]
        from membrane.periodic.waveform import Waveform

        wf = Waveform(0.0, 1.0, cos=self.cos, sin=self.sin)
        phi = q[1] + q[2] * np.asarray(wf.shape(self.multiple * s), dtype=float)
        a = self._jacobians(np.vstack(rows), phi) / w
        a1, a2 = a[0::2], a[1::2]
        steps = expm_batch(0.5 * h * (a1 + a2) + (math.sqrt(3) / 12) * h**2 * (a2 @ a1 - a1 @ a2))
        eye = np.eye(a.shape[1])
        while steps.shape[0] > 1:
            if steps.shape[0] % 2:
                steps = np.concatenate([steps, eye[None]], axis=0)
            steps = steps[1::2] @ steps[0::2]
        return steps[0]

    def hill_multipliers(self, z: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Floquet multipliers of the full state by Hill's method on the samples.

        Parameters
        ----------
        z : numpy.ndarray
            Converged unknown vector.
        q : numpy.ndarray
            ``[omega, dc, ac]``.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
        >>> vs = viscous_system(mem, (1.0,), (), 6, 1)
        >>> vs.hill_multipliers(np.full(26, mem.prestretch), np.array([1.0, 0, 0])).shape
        (3,)
        """
        n = self.n
        d = 2 + self.branches
        w = q[0] / self.multiple
        blocks = self._jacobians(self.state(z, q[0]), self.phi(q))
        hill = np.zeros((d * n, d * n))
        for j in range(n):
            hill[d * j:d * j + d, d * j:d * j + d] = blocks[j]
        hill -= w * np.kron(self.D, np.eye(d))
        mu, vec = np.linalg.eig(hill)
        spec = np.abs(np.fft.fft(vec.reshape(n, d, -1), axis=0)) ** 2
        k = np.abs(np.fft.fftfreq(n, 1.0 / n))
        centroid = np.einsum("k,kcm->m", k, spec) / np.einsum("kcm->m", spec)
        return np.exp(mu[np.argsort(centroid)[:d]] * 2 * np.pi / w)


def expm_batch(x: np.ndarray) -> np.ndarray:
    """Matrix exponentials of a stack (m, d, d): scaling and squaring, Taylor degree 12.

    The stack is scaled by one power of two to 1-norms <= 1/4 (truncation below
    1e-17), so the whole batch is a few vectorised matrix products.

    Parameters
    ----------
    x : numpy.ndarray
        Shape (m, d, d).

    Returns
    -------
    numpy.ndarray
        ``exp(x[i])`` for every ``i``.

    Examples
    --------
    >>> from scipy.linalg import expm
    >>> x = np.random.default_rng(0).normal(size=(4, 3, 3)) * 3
    >>> bool(np.allclose(expm_batch(x), [expm(a) for a in x], rtol=1e-12, atol=0))
    True
    """
    x = np.asarray(x, dtype=float)
    norm = float(np.max(np.sum(np.abs(x), axis=-2), initial=0.0))
    squarings = max(0, math.ceil(math.log2(norm / 0.25))) if norm > 0 else 0
    y = x / 2.0**squarings
    term = np.broadcast_to(np.eye(x.shape[-1]), x.shape).copy()
    out = term.copy()
    for k in range(1, 13):
        term = term @ y / k
        out += term
    for _ in range(squarings):
        out = out @ out
    return out


@functools.lru_cache(maxsize=32)
def viscous_system(membrane: CircularMembrane, cos: tuple[float, ...], sin: tuple[float, ...],
                   harmonics: int, multiple: int) -> ViscousHarmonicSystem:
    """The (cached) :class:`ViscousHarmonicSystem` of a membrane, shape, H and period multiple.

    Parameters
    ----------
    membrane : CircularMembrane
        A viscoelastic membrane.
    cos, sin : tuple of float
        Waveform shape coefficients.
    harmonics : int
        Harmonics H.
    multiple : int
        Orbit period in forcing periods.

    Returns
    -------
    ViscousHarmonicSystem

    Examples
    --------
    >>> import membrane as m
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> mem = m.CircularMembrane(v, chi=1.0)
    >>> viscous_system(mem, (1.0,), (), 3, 1) is viscous_system(mem, (1.0,), (), 3, 1)
    True
    """
    return ViscousHarmonicSystem(membrane, cos, sin, harmonics, multiple)


def branch_dissipation(membrane: CircularMembrane, lam: np.ndarray, rate: np.ndarray,
                       xi: np.ndarray) -> np.ndarray:
    """Dissipation rate of the dashpots ``-2 sum_b (du/dxi_b) xi_b'`` (>= 0) at given states.

    Parameters
    ----------
    membrane : CircularMembrane
        A viscoelastic membrane.
    lam, rate : numpy.ndarray
        Stretch and its rate at ``m`` points.
    xi : numpy.ndarray
        Inelastic stretches, shape (n, m).

    Returns
    -------
    numpy.ndarray
        Shape (m,), in the units of the energy ``E`` per unit tau.

    Examples
    --------
    >>> import membrane as m
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> mem = m.CircularMembrane(v, chi=1.0)
    >>> d = branch_dissipation(mem, np.array([1.3, 1.3]), np.zeros(2), np.array([[1.3, 1.2]]))
    >>> float(d[0]), bool(d[1] > 0)
    (0.0, True)
    """
    x = np.vstack([lam, rate, xi])
    fn = membrane._casadi["dissipation"].map(x.shape[1])
    return np.asarray(fn(x), dtype=float).ravel()


def _guess_vector(owner: str, system: ViscousHarmonicSystem, guess: Any,
                  omega: float) -> np.ndarray:
    """Unknown vector from a PeriodicOrbit (its inelastic samples if any) or stretch samples."""
    inelastic = getattr(guess, "inelastic", None)
    start = getattr(guess, "samples", guess)
    try:
        start = np.asarray(start, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{owner}: guess must be a PeriodicOrbit or stretch samples, got "
                        f"{guess!r}") from None
    if start.ndim != 1 or start.size < 3 or start.size % 2 == 0 or not np.all(
            np.isfinite(start)):
        raise ValueError(f"{owner}: guess must be an odd number (>= 3) of finite stretch "
                         f"samples over one period, got shape {start.shape}")
    if inelastic is not None and np.shape(inelastic)[0] == system.branches:
        xi = np.array([resample(np.asarray(r, dtype=float), system.n) for r in inelastic])
        return system.join(resample(start, system.n), xi)
    return system.relaxed_start(start, omega)


def solve_orbit(owner: str, membrane: CircularMembrane, waveform: Any, omega: float,
                harmonics: int, multiple: int, guess: Any,
                floquet: str) -> tuple[ViscousHarmonicSystem, np.ndarray, np.ndarray, float]:
    """Periodic orbit of a viscoelastic membrane: the system, unknowns, multipliers, defect.

    The work of :func:`membrane.periodic.orbit.periodic_orbit` for
    ``membrane.n_inelastic > 0`` (which wraps the result in a ``PeriodicOrbit``).

    Parameters
    ----------
    owner : str
        Caller name for messages.
    membrane : CircularMembrane
        A viscoelastic membrane.
    waveform : Waveform
        The voltage.
    omega : float
        Forcing frequency.
    harmonics, multiple : int
        Harmonics H and orbit period in forcing periods.
    guess : PeriodicOrbit or array_like or None
        Newton start (None: from the relaxed DC equilibrium).
    floquet : {"monodromy", "magnus", "hill"}
        Multiplier method.

    Returns
    -------
    system, z, multipliers, defect

    Examples
    --------
    >>> import membrane as m
    >>> from membrane.periodic.waveform import Waveform
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
    >>> vs, z, rho, d = solve_orbit("f", mem, Waveform(0.2, 0.01), 2.0, 6, 1, None, "monodromy")
    >>> z.size, rho.size, d < 1e-9
    (26, 3, True)
    """
    system = viscous_system(membrane, waveform.cos, waveform.sin, harmonics, multiple)
    q = np.array([omega, waveform.dc, waveform.ac])
    if guess is not None:
        z = system.solve(_guess_vector(owner, system, guess, omega), q)
        if z is None:
            raise ValueError(f"{owner}: Newton did not converge from the guess at "
                             f"omega={omega:.6g}")
    else:
        from membrane.actuator.equilibria import equilibria

        stable = [e.stretch for e in equilibria(membrane, waveform.dc) if e.stable]
        if not stable:
            raise ValueError(f"{owner}: no stable equilibrium at phi_dc={waveform.dc:.6g} "
                             "(beyond the snap-through voltage?)")
        z = system.from_rest(owner, omega, waveform.dc, waveform.ac, stable[0])
    rho, defect = system.multipliers(z, q, floquet)
    return system, z, rho, defect
