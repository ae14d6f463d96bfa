"""Harmonic balance of Eq. 5.7 with alternating frequency-time evaluation, in casadi.

The orbit of period ``k T`` (``T = 2 pi / Omega`` the forcing period, ``k = 1``
or ``2`` after a period doubling) is the trigonometric polynomial of degree
``H`` through ``N = 2H + 1`` equally spaced samples ``lam_j = lam(s_j)``,
``s_j = 2 pi j / N``, ``tau = k s / Omega``.  Time derivatives are the exact
spectral derivatives of that polynomial (the Fourier differentiation matrix
``D``: frequency domain), the nonlinear terms are evaluated at the samples
(time domain), and the residual of Eq. 5.7 (ERRATA.md, with the viscous term)::

    m(lam) lam'' - 2 eta^2 lam^-7 lam'^2 + 2 du/dlam - 4 phi^2 lam^3 + c lam' - 4 chi = 0

vanishes at every sample.  With ``N = 2H + 1`` samples this equals the
Galerkin harmonic-balance residual of the first ``H`` harmonics (the DFT of the
sample residual), so it is harmonic balance with AFT.  casadi builds the
residual symbolically, hence exact Jacobians for Newton, continuation and the
Moore-Spence fold system.  The error estimate is the size of the highest
retained harmonics (the series converges exponentially for these analytic
orbits, so the tail bounds the truncation error).
"""

from __future__ import annotations

import functools
import math
from typing import Any

import casadi as ca
import numpy as np

from membrane.actuator.membrane import CircularMembrane

__all__ = [
    "HarmonicSystem", "damped_newton", "differentiation_matrix", "harmonic_system", "resample",
    "scaled_function",
    "tail_error",
]

#: Names of the parameters q of the harmonic-balance residual, in order.
PARAMETERS = ("omega", "dc", "ac")


def differentiation_matrix(n: int) -> np.ndarray:
    """Fourier differentiation matrix on ``n`` (odd) samples of one period 2 pi.

    Parameters
    ----------
    n : int
        Number of samples (odd, >= 3).

    Returns
    -------
    numpy.ndarray
        ``D`` with ``(D f)_j = f'(s_j)`` exactly for trigonometric polynomials of
        degree ``(n - 1) / 2``.

    Examples
    --------
    >>> s = 2 * np.pi * np.arange(7) / 7
    >>> bool(np.allclose(differentiation_matrix(7) @ np.sin(2 * s), 2 * np.cos(2 * s)))
    True
    """
    if n < 3 or n % 2 == 0:
        raise ValueError(f"differentiation_matrix: n must be odd and >= 3, got {n}")
    i = np.arange(n)
    diff = i[:, None] - i[None, :]
    with np.errstate(divide="ignore"):
        d = 0.5 * (-1.0) ** diff / np.sin(np.pi * diff / n)
    d[diff == 0] = 0.0
    return d


def tail_error(samples: np.ndarray) -> float:
    """Truncation error estimate: amplitudes of the highest retained harmonics.

    The sum of the amplitudes of the top ``max(2, H // 4)`` of ``H`` harmonics.

    Parameters
    ----------
    samples : numpy.ndarray
        ``N = 2H + 1`` samples of one period.

    Returns
    -------
    float

    Examples
    --------
    >>> s = 2 * np.pi * np.arange(21) / 21
    >>> tail_error(1 + 0.1 * np.cos(s)) < 1e-15
    True
    """
    c = np.fft.rfft(np.asarray(samples, dtype=float)) / samples.size
    h = c.size - 1
    top = max(2, h // 4)
    return float(np.sum(2 * np.abs(c[h - top + 1:])))


class HarmonicSystem:
    """The casadi harmonic-balance residual of one membrane, waveform shape and period.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator.
    cos, sin : tuple of float
        Fourier coefficients of the waveform shape (see
        :class:`membrane.actuator.waveform.Waveform`).
    harmonics : int
        Harmonics H of the orbit (``N = 2H + 1`` samples).
    multiple : int
        Period of the orbit in forcing periods (1, or 2 for a period-doubled orbit).

    Examples
    --------
    >>> import membrane as m
    >>> hs = harmonic_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), (1.0,), (), 8, 1)
    >>> hs.n, hs.residual.size_in(1)
    (17, (3, 1))
    """

    def __init__(self, membrane: CircularMembrane, cos: tuple[float, ...],
                 sin: tuple[float, ...], harmonics: int, multiple: int) -> None:
        from membrane.actuator.waveform import Waveform

        self.membrane = membrane
        self.harmonics = harmonics
        self.multiple = multiple
        self.n = n = 2 * harmonics + 1
        self.s = 2 * np.pi * np.arange(n) / n
        self.D = differentiation_matrix(n)
        self.shape = np.asarray(Waveform(0.0, 1.0, cos=cos, sin=sin).shape(multiple * self.s),
                                dtype=float)
        lam, q = ca.SX.sym("lam", n), ca.SX.sym("q", 3)
        omega, dc, ac = q[0], q[1], q[2]
        w = omega / multiple
        d = ca.DM(self.D)
        # D @ D precomputed: each residual depends on each sample through one product,
        # so AD gives the Jacobian in O(N^2) operations (not O(N^3) through D (D lam))
        rate = w * ca.mtimes(d, lam)
        acc = w**2 * ca.mtimes(ca.DM(self.D @ self.D), lam)
        phi = dc + ac * ca.DM(self.shape)
        x1 = ca.SX.sym("x1")
        du = ca.Function("du", [x1], [ca.gradient(membrane.material.energy(x1, x1), x1)])
        du_n = du.map(n)(lam.T).T
        eta2 = membrane.eta**2
        mass = 1 + (2.0 / 3.0) * eta2 * lam**-6
        res = (mass * acc - 2 * eta2 * lam**-7 * rate**2 + 2 * du_n - 4 * phi**2 * lam**3
               + membrane.damping * rate - 4 * membrane.chi)
        self._lam, self._q, self._res = lam, q, res
        #: ``residual(lam, q) -> r`` with ``q = [omega, dc, ac]``.
        self.residual = ca.Function("hb_residual", [lam, q], [res], ["lam", "q"], ["r"])
        #: ``jacobian(lam, q) -> (r, dr/dlam)``.
        self.jacobian = ca.Function("hb_jacobian", [lam, q], [res, ca.jacobian(res, lam)],
                                    ["lam", "q"], ["r", "J"])
        x, u = ca.SX.sym("x", 2), ca.SX.sym("u")
        a = ca.jacobian(membrane.ode(x, u), x)
        #: ``ode_jacobian(x, phi) -> df/dx`` of the first-order system (for Hill's method).
        self.ode_jacobian = ca.Function("ode_jacobian", [x, u], [a]).map(n)
        self._families: dict[str, ca.Function] = {}

    def family(self, parameter: str) -> ca.Function:
        """``F(z, p, q) = r(sqrt(N) z, q with entry parameter = p)``, built once per parameter.

        The scaled residual of :func:`scaled_function` with the fixed parameters
        ``q = [omega, dc, ac]`` as a third input (the free entry of ``q`` is
        ignored), for ``continuation(F, ..., parameters=q)``: one Function, and
        so one cached continuation system, serves every run of this
        discretisation along ``parameter``.

        Parameters
        ----------
        parameter : {"omega", "dc", "ac"}
            The free parameter p.

        Examples
        --------
        >>> import membrane as m
        >>> hs = harmonic_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), (1.0,), (), 4, 1)
        >>> hs.family("ac") is hs.family("ac"), hs.family("ac").n_in()
        (True, 3)
        """
        fn = self._families.get(parameter)
        if fn is None:
            i = PARAMETERS.index(parameter)
            z, p = ca.SX.sym("z", self.n), ca.SX.sym("p")
            qq = [self._q[k] if k != i else p for k in range(3)]
            r = ca.substitute(self._res, ca.vertcat(self._lam, self._q),
                              ca.vertcat(math.sqrt(self.n) * z, *qq))
            fn = self._families[parameter] = ca.Function(f"hb_family_{parameter}",
                                                         [z, p, self._q], [r])
        return fn

    def continuation_function(self, parameter: str, q: np.ndarray) -> ca.Function:
        """``F(lam, p)``: the residual with one entry of ``q`` as the free parameter.

        Parameters
        ----------
        parameter : {"omega", "dc", "ac"}
            The free parameter.
        q : numpy.ndarray
            Values of the other parameters (``[omega, dc, ac]``).

        Examples
        --------
        >>> import membrane as m
        >>> hs = harmonic_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), (1.0,), (), 4, 1)
        >>> hs.continuation_function("omega", np.array([1.0, 0.1, 0.01])).name()
        'hb_omega'
        """
        i = PARAMETERS.index(parameter)
        p = ca.SX.sym("p")
        qq = [ca.SX(float(v)) for v in q]
        qq[i] = p
        return ca.Function(f"hb_{parameter}", [self._lam, p],
                           [self.residual(self._lam, ca.vertcat(*qq))])

    def rate(self, lam: np.ndarray, omega: float) -> np.ndarray:
        """Samples of ``dlam/dtau`` (spectral derivative).

        Parameters
        ----------
        lam : numpy.ndarray
            Stretch samples.
        omega : float
            Forcing frequency Omega.

        Examples
        --------
        >>> import membrane as m
        >>> hs = harmonic_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), (1.0,), (), 4, 1)
        >>> bool(np.allclose(hs.rate(np.cos(hs.s), 2.0), -2.0 * np.sin(hs.s)))
        True
        """
        return (omega / self.multiple) * (self.D @ lam)

    def phi(self, q: np.ndarray) -> np.ndarray:
        """Voltage samples at the nodes.

        Parameters
        ----------
        q : numpy.ndarray
            ``[omega, dc, ac]``.

        Examples
        --------
        >>> import membrane as m
        >>> hs = harmonic_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), (1.0,), (), 4, 1)
        >>> round(float(hs.phi(np.array([1.0, 0.2, 0.01]))[0]), 12)
        0.21
        """
        return q[1] + q[2] * self.shape

    def solve(self, lam: np.ndarray, q: np.ndarray, tol: float = 1e-12,
              max_iter: int = 40) -> np.ndarray | None:
        """Newton's method from ``lam`` at fixed ``q`` (None if it fails).

        Parameters
        ----------
        lam : numpy.ndarray
            Initial samples.
        q : numpy.ndarray
            ``[omega, dc, ac]``.
        tol : float
            Tolerance on the Newton step (relative to the samples).
        max_iter : int
            Largest number of iterations.

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0)
        >>> hs = harmonic_system(mem, (1.0,), (), 4, 1)
        >>> lam = hs.solve(np.full(9, 1.3), np.array([1.0, 0.0, 0.0]))
        >>> bool(np.allclose(lam, mem.prestretch))
        True
        """
        return damped_newton(self, np.array(lam, dtype=float), q, len(lam), tol, max_iter)


def damped_newton(system: Any, z: np.ndarray, q: np.ndarray, stretches: int, tol: float,
                  max_iter: int) -> np.ndarray | None:
    """Newton on ``system.jacobian``/``system.residual`` at fixed ``q``, None if it fails.

    Steps are halved while they leave the admissible set: every unknown positive, and the
    first ``stretches`` unknowns (the stretch samples) below the lock-up stretch.
    Shared by :class:`HarmonicSystem` and the viscoelastic system of
    :mod:`membrane.periodic.viscous`.

    Parameters
    ----------
    system : HarmonicSystem or ViscousHarmonicSystem
        Has ``jacobian(z, q)``, ``residual(z, q)`` and ``membrane``.
    z : numpy.ndarray
        Initial unknowns (float, not modified).
    q : numpy.ndarray
        ``[omega, dc, ac]``.
    stretches : int
        How many leading unknowns are stretch samples (bounded by the lock-up).
    tol : float
        Tolerance on the Newton step (relative).
    max_iter : int
        Largest number of iterations.

    Returns
    -------
    numpy.ndarray or None

    Examples
    --------
    >>> import membrane as m
    >>> hs = harmonic_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), (1.0,), (), 4, 1)
    >>> lam = damped_newton(hs, np.full(9, 1.3), np.array([1.0, 0.0, 0.0]), 9, 1e-12, 40)
    >>> bool(np.allclose(lam, hs.membrane.prestretch))
    True
    """
    limit = system.membrane.max_stretch
    for _ in range(max_iter):
        r, j = system.jacobian(z, q)
        r, j = np.asarray(r, dtype=float).ravel(), np.asarray(j, dtype=float)
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(j))):
            return None
        try:
            step = np.linalg.solve(j, r)
        except np.linalg.LinAlgError:
            return None
        scale = 1.0
        while (np.any(z - scale * step <= 0)
               or np.any(z[:stretches] - scale * step[:stretches] >= limit)):
            scale *= 0.5
            if scale < 1e-6:
                return None
        z = z - scale * step
        if scale == 1.0 and np.linalg.norm(step) <= tol * (1 + np.linalg.norm(z)):
            r = np.asarray(system.residual(z, q), dtype=float).ravel()
            ok = np.all(np.isfinite(r)) and np.linalg.norm(r) <= 1e4 * tol * (
                1 + np.linalg.norm(z))
            return z if ok else None
    return None


def scaled_function(system: HarmonicSystem, name: str, q0: np.ndarray) -> ca.Function:
    """``F(z, p) = r(sqrt(N) z, p)`` for continuation, with ``z = lam / sqrt(N)``.

    The arclength then measures the RMS change of the stretch, independent of N.

    Parameters
    ----------
    system : HarmonicSystem
        The discretisation.
    name : {"omega", "dc", "ac"}
        The free parameter p.
    q0 : numpy.ndarray
        ``[omega, dc, ac]`` (the free entry is ignored).

    Returns
    -------
    casadi.Function

    Examples
    --------
    >>> import membrane as m
    >>> hs = harmonic_system(m.CircularMembrane(m.NeoHookean(), chi=1.0), (1.0,), (), 4, 1)
    >>> scaled_function(hs, "omega", np.array([1.0, 0.1, 0.01])).size_in(0)
    (9, 1)
    """
    root = math.sqrt(system.n)
    fn = system.continuation_function(name, q0)
    z, p = ca.SX.sym("z", system.n), ca.SX.sym("p")
    return ca.Function("hb_scaled", [z, p], [fn(root * z, p)])


@functools.lru_cache(maxsize=64)
def harmonic_system(membrane: CircularMembrane, cos: tuple[float, ...], sin: tuple[float, ...],
                    harmonics: int, multiple: int) -> HarmonicSystem:
    """The (cached) :class:`HarmonicSystem` of a membrane, shape, H and period multiple.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator.
    cos, sin : tuple of float
        Fourier coefficients of the waveform shape.
    harmonics : int
        Harmonics H.
    multiple : int
        Orbit period in forcing periods.

    Returns
    -------
    HarmonicSystem

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0)
    >>> harmonic_system(mem, (1.0,), (), 4, 1) is harmonic_system(mem, (1.0,), (), 4, 1)
    True
    """
    return HarmonicSystem(membrane, cos, sin, harmonics, multiple)


def resample(samples: np.ndarray, n: int) -> np.ndarray:
    """Trigonometric interpolation of one period of samples onto ``n`` equally spaced points.

    Parameters
    ----------
    samples : numpy.ndarray
        ``N`` (odd) samples.
    n : int
        Number of output points (>= N gives the exact interpolant).

    Examples
    --------
    >>> s = 2 * np.pi * np.arange(9) / 9
    >>> t = 2 * np.pi * np.arange(40) / 40
    >>> bool(np.allclose(resample(np.cos(s), 40), np.cos(t)))
    True
    """
    c = np.fft.rfft(samples)
    out = np.zeros(n // 2 + 1, dtype=complex)
    m = min(c.size, out.size)
    out[:m] = c[:m]
    return np.fft.irfft(out, n) * (n / samples.size)
