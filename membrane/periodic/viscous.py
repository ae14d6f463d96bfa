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

Floquet multipliers of the full state: :mod:`membrane.periodic.viscous_floquet`;
solving for an orbit: :mod:`membrane.periodic.viscous_orbit`; branches:
:mod:`membrane.periodic.viscous_branch`.
"""

from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np

from membrane.actuator.membrane import CircularMembrane
from membrane.periodic.harmonic import (
    PARAMETERS,
    damped_newton,
    differentiation_matrix,
    resample,
    tail_error,
)

__all__ = ["ViscousHarmonicSystem", "branch_dissipation", "check_viscous", "viscous_system"]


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
        from membrane.actuator.waveform import Waveform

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
        return damped_newton(self, np.array(z, dtype=float), q, self.n, tol, max_iter)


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
