"""Floquet multipliers of a periodic orbit: CVODES monodromy and Hill's method.

Monodromy: the first-order system ``x' = f(x, phi(Omega tau))`` of Eq. 5.7, in
the orbit phase ``s`` (``tau = k s / Omega``), is integrated over one orbit
period by casadi's CVODES interface; the Jacobian of the end state with
respect to the start state (forward sensitivities) is the monodromy matrix
``M``, and its eigenvalues are the Floquet multipliers.  The same run gives
the shooting defect ``|x(kT) - x(0)|`` of the harmonic-balance orbit, an error
measure independent of the discretisation.

Hill's method (the cross-check): with ``y = e^{mu tau} p(tau)``, ``p``
periodic, the exponents mu are eigenvalues of ``A(s) - w d/ds`` (``w = Omega/k``)
on the harmonic-balance samples; of each family ``mu + i w j`` the member
whose eigenvector has the lowest harmonic content is kept and
``rho = exp(mu 2 pi / w)``.  Liouville's formula
``det M = exp(int trace A dtau)`` is a third, exact check.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import casadi as ca
import numpy as np

from membrane._fastcall import fast
from membrane.actuator.membrane import CircularMembrane
from membrane.periodic.harmonic import HarmonicSystem

__all__ = [
    "flow_function", "hill_multipliers", "liouville_determinant", "magnus_monodromy", "monodromy",
]

#: CVODES tolerances of the monodromy and of the long runs.
RTOL, ATOL = 1e-11, 1e-13


@functools.lru_cache(maxsize=32)
def flow_function(membrane: CircularMembrane, cos: tuple[float, ...], sin: tuple[float, ...],
                  multiple: int, periods: int = 1) -> ca.Function:
    """casadi Function ``flow(x0, q) -> (xf, M)`` over ``periods`` orbit periods (CVODES).

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator.
    cos, sin : tuple of float
        Waveform shape coefficients.
    multiple : int
        Orbit period in forcing periods.
    periods : int
        Number of orbit periods integrated (the output grid has one point per period).

    Returns
    -------
    casadi.Function
        ``xf`` of shape (n_states, periods) (the state after each period) and ``M``,
        the Jacobian of the last state with respect to ``x0`` (``membrane.n_states``:
        2, plus one inelastic stretch per branch of a viscoelastic membrane).

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0)
    >>> fn = flow_function(mem, (1.0,), (), 1)
    >>> xf, M = fn([mem.prestretch, 0.0], [1.0, 0.0, 0.0])
    >>> bool(abs(float(xf[0]) - mem.prestretch) < 1e-12)
    True
    """
    from membrane.actuator.waveform import Waveform

    shape = Waveform(0.0, 1.0, cos=cos, sin=sin)
    dim = membrane.n_states  # [lam, lam'] plus the inelastic stretches of a viscoelastic one
    x, q, s = ca.SX.sym("x", dim), ca.SX.sym("q", 3), ca.SX.sym("s")
    phi = q[1] + q[2] * shape.shape(multiple * s)
    ode = (multiple / q[0]) * membrane.ode(x, phi)
    grid = [2 * math.pi * (i + 1) for i in range(periods)]
    opts = {"abstol": ATOL, "reltol": RTOL, "max_num_steps": 200_000}
    integ = ca.integrator("periodic_flow", "cvodes", {"x": x, "p": q, "t": s, "ode": ode},
                          0.0, grid, opts)
    x0, qq = ca.MX.sym("x0", dim), ca.MX.sym("q", 3)
    xf = integ(x0=x0, p=qq)["xf"]
    return ca.Function("flow", [x0, qq], [xf, ca.jacobian(xf[:, -1], x0)], ["x0", "q"],
                       ["xf", "M"])


def monodromy(system: HarmonicSystem, cos: tuple[float, ...], sin: tuple[float, ...],
              lam: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, float]:
    """Monodromy matrix at the orbit's start state and the shooting defect.

    Parameters
    ----------
    system : HarmonicSystem
        The discretisation the orbit was solved with.
    cos, sin : tuple of float
        Waveform shape coefficients.
    lam : numpy.ndarray
        Orbit samples.
    q : numpy.ndarray
        ``[omega, dc, ac]``.

    Returns
    -------
    M : numpy.ndarray
        2 x 2 monodromy matrix.
    defect : float
        ``max |x(kT) - x(0)|`` of the CVODES run started on the orbit.

    Examples
    --------
    >>> import membrane as m
    >>> from membrane.periodic.harmonic import harmonic_system
    >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0, damping=0.1)
    >>> hs = harmonic_system(mem, (1.0,), (), 4, 1)
    >>> lam = np.full(9, mem.prestretch)
    >>> M, defect = monodromy(hs, (1.0,), (), lam, np.array([1.0, 0.0, 0.0]))
    >>> bool(np.all(np.abs(np.linalg.eigvals(M)) < 1)), defect < 1e-10
    (True, True)
    """
    fn = flow_function(system.membrane, cos, sin, system.multiple)
    x0 = np.array([lam[0], system.rate(lam, q[0])[0]])
    try:
        xf, mono = fn(x0, q)
    except RuntimeError as exc:  # CVODES failure, e.g. the lock-up reached
        raise RuntimeError(f"monodromy: CVODES failed on the orbit at omega={q[0]:.6g}: "
                           f"{str(exc).splitlines()[-1]}") from exc
    xf = np.asarray(xf, dtype=float).ravel()
    return np.asarray(mono, dtype=float), float(np.max(np.abs(xf - x0)))


def hill_multipliers(system: HarmonicSystem, lam: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Floquet multipliers by Hill's method on the harmonic-balance samples.

    Parameters
    ----------
    system : HarmonicSystem
        The discretisation the orbit was solved with.
    lam : numpy.ndarray
        Orbit samples.
    q : numpy.ndarray
        ``[omega, dc, ac]``.

    Returns
    -------
    numpy.ndarray
        The two multipliers, largest modulus first.

    Examples
    --------
    >>> import membrane as m
    >>> from membrane.periodic.harmonic import harmonic_system
    >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0, damping=0.1)
    >>> hs = harmonic_system(mem, (1.0,), (), 8, 1)
    >>> rho = hill_multipliers(hs, np.full(17, mem.prestretch), np.array([1.0, 0.0, 0.0]))
    >>> bool(np.isclose(np.prod(rho).real, np.exp(-0.1 * 2 * np.pi)))
    True
    """
    n = system.n
    w = q[0] / system.multiple
    x = np.vstack([lam, system.rate(lam, q[0])])
    a = np.asarray(system.ode_jacobian(x, system.phi(q).reshape(1, -1)), dtype=float)
    blocks = a.reshape(2, n, 2).transpose(1, 0, 2)  # blocks[j] = A(s_j)
    hill = np.zeros((2 * n, 2 * n))
    for j in range(n):
        hill[2 * j:2 * j + 2, 2 * j:2 * j + 2] = blocks[j]
    hill -= w * np.kron(system.D, np.eye(2))
    mu, vec = np.linalg.eig(hill)
    # harmonic content of each eigenvector: centroid of |k| weighted by its spectrum
    spec = np.abs(np.fft.fft(vec.reshape(n, 2, -1), axis=0)) ** 2
    k = np.abs(np.fft.fftfreq(n, 1.0 / n))
    centroid = np.einsum("k,kcm->m", k, spec) / np.einsum("kcm->m", spec)
    pick = np.argsort(centroid)[:2]
    rho = np.exp(mu[pick] * 2 * np.pi / w)
    return rho[np.argsort(-np.abs(rho))]


def liouville_determinant(system: HarmonicSystem, lam: np.ndarray, q: np.ndarray) -> float:
    """``det M = exp(int_0^{kT} trace A dtau)`` (Liouville), by the spectral quadrature.

    Parameters
    ----------
    system : HarmonicSystem
        The discretisation.
    lam : numpy.ndarray
        Orbit samples.
    q : numpy.ndarray
        ``[omega, dc, ac]``.

    Examples
    --------
    >>> import membrane as m
    >>> from membrane.periodic.harmonic import harmonic_system
    >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0, damping=0.1)
    >>> hs = harmonic_system(mem, (1.0,), (), 4, 1)
    >>> d = liouville_determinant(hs, np.full(9, mem.prestretch), np.array([1.0, 0.0, 0.0]))
    >>> bool(np.isclose(d, np.exp(-0.2 * np.pi)))
    True
    """
    n = system.n
    x = np.vstack([lam, system.rate(lam, q[0])])
    a = np.asarray(system.ode_jacobian(x, system.phi(q).reshape(1, -1)), dtype=float)
    blocks = a.reshape(2, n, 2).transpose(1, 0, 2)
    trace = blocks[:, 0, 0] + blocks[:, 1, 1]
    period = 2 * np.pi * system.multiple / q[0]
    return float(np.exp(np.mean(trace) * period))


def _expm2(x: np.ndarray) -> np.ndarray:
    """exp of a stack of real 2 x 2 matrices (closed form, Cayley-Hamilton)."""
    t = 0.5 * (x[:, 0, 0] + x[:, 1, 1])
    y = x - t[:, None, None] * np.eye(2)
    d = -(y[:, 0, 0] * y[:, 1, 1] - y[:, 0, 1] * y[:, 1, 0])  # y @ y = d I
    r = np.sqrt(d.astype(complex))
    small = np.abs(r) < 1e-6
    rs = np.where(small, 1.0, r)
    sinhc = np.where(small, 1 + d / 6 + d**2 / 120, np.sinh(rs) / rs)
    cosh = np.where(small, 1 + d / 2 + d**2 / 24, np.cosh(r))
    out = cosh.real[:, None, None] * np.eye(2) + sinhc.real[:, None, None] * y
    return np.exp(t)[:, None, None] * out


def magnus_monodromy(system: HarmonicSystem, waveform_shape: Any, lam: np.ndarray,
                     q: np.ndarray, intervals: int | None = None) -> np.ndarray:
    """Monodromy matrix of the variational equation along the harmonic-balance orbit.

    Fourth-order Magnus integrator (two Gauss points per interval) on the
    trigonometric interpolant of the orbit; ``intervals`` defaults to ``max(64, 4N)``.

    Parameters
    ----------
    system : HarmonicSystem
        The discretisation.
    waveform_shape : Waveform
        The voltage (its shape, ``dc`` and ``ac`` are taken from ``q``).
    lam : numpy.ndarray
        Orbit samples.
    q : numpy.ndarray
        ``[omega, dc, ac]``.
    intervals : int, optional
        Number of Magnus steps over the period.

    Returns
    -------
    numpy.ndarray
        2 x 2 monodromy matrix (start at ``s = 0``).

    Examples
    --------
    >>> import membrane as m
    >>> from membrane.periodic.harmonic import harmonic_system
    >>> from membrane.actuator.waveform import Waveform
    >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0, damping=0.1)
    >>> hs = harmonic_system(mem, (1.0,), (), 4, 1)
    >>> M = magnus_monodromy(hs, Waveform(0, 0), np.full(9, mem.prestretch), np.array([1.0, 0, 0]))
    >>> bool(np.isclose(np.linalg.det(M), np.exp(-0.2 * np.pi)))
    True
    """
    n = system.n
    m = intervals or max(64, 4 * n)
    w = q[0] / system.multiple
    h = 2 * np.pi / m
    g = np.array([0.5 - math.sqrt(3) / 6, 0.5 + math.sqrt(3) / 6])
    s = (np.arange(m)[:, None] + g[None, :]).ravel() * h
    c = np.fft.rfft(lam) / n
    c[1:] *= 2
    k = np.arange(c.size)
    e = np.exp(1j * np.outer(s, k))
    lam_s = np.real(e @ c)
    rate_s = w * np.real(e @ (1j * k * c))
    phi_s = q[1] + q[2] * np.asarray(waveform_shape.shape(system.multiple * s), dtype=float)
    fn = _mapped_jacobian(system, 2 * m)
    a = fast(fn)(np.vstack([lam_s, rate_s]), phi_s)[0]  # buffer call: no DM conversions
    a = a.reshape(2, 2 * m, 2).transpose(1, 0, 2) / w  # d/ds = A / w
    a1, a2 = a[0::2], a[1::2]
    comm = a2 @ a1 - a1 @ a2
    steps = _expm2(0.5 * h * (a1 + a2) + (math.sqrt(3) / 12) * h**2 * comm)
    while steps.shape[0] > 1:  # ordered product M = E_{m-1} ... E_1 E_0, pairwise
        if steps.shape[0] % 2:
            steps = np.concatenate([steps, np.eye(2)[None]], axis=0)
        steps = steps[1::2] @ steps[0::2]
    return steps[0]


@functools.lru_cache(maxsize=32)
def _mapped_ode_jacobian(membrane: CircularMembrane, count: int) -> ca.Function:
    x, u = ca.SX.sym("x", 2), ca.SX.sym("u")
    return ca.Function("ode_jacobian", [x, u], [ca.jacobian(membrane.ode(x, u), x)]).map(count)


def _mapped_jacobian(system: HarmonicSystem, count: int) -> ca.Function:
    return _mapped_ode_jacobian(system.membrane, count)


@functools.lru_cache(maxsize=32)
def _strobe_function(membrane: CircularMembrane, cos: tuple[float, ...], sin: tuple[float, ...],
                     periods: int) -> ca.Function:
    from membrane.actuator.waveform import Waveform

    shape = Waveform(0.0, 1.0, cos=cos, sin=sin)
    x, q, s = ca.SX.sym("x", membrane.n_states), ca.SX.sym("q", 3), ca.SX.sym("s")
    ode = (1 / q[0]) * membrane.ode(x, q[1] + q[2] * shape.shape(s))
    grid = [2 * math.pi * (i + 1) for i in range(periods)]
    opts = {"abstol": ATOL, "reltol": RTOL, "max_num_steps": 50_000}
    return ca.integrator("stroboscopic", "cvodes", {"x": x, "p": q, "t": s, "ode": ode},
                         0.0, grid, opts)


def stroboscopic(membrane: CircularMembrane, waveform: Any, omega: float, x0: Any,
                 periods: int) -> np.ndarray:
    """States at the ends of ``periods`` forcing periods of a long CVODES run from ``x0``.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator.
    waveform : Waveform
        The voltage ``phi(Omega tau)`` (exact, no sampling).
    omega : float
        Forcing frequency.
    x0 : array_like
        Start state ``[stretch, rate]`` at ``tau = 0`` (``[stretch, rate, xi_1, ...]``
        for a viscoelastic membrane: ``membrane.n_states`` entries).
    periods : int
        Number of forcing periods.

    Returns
    -------
    numpy.ndarray
        Shape (n_states, periods): the stroboscopic (Poincare) map iterates.

    Raises
    ------
    RuntimeError
        If CVODES fails (the stretch reached the lock-up: snap-through).

    Examples
    --------
    >>> import membrane as m
    >>> from membrane.actuator.waveform import Waveform
    >>> mem = m.CircularMembrane(m.NeoHookean(), chi=1.0, damping=0.1)
    >>> x = stroboscopic(mem, Waveform(0.0, 0.0), 1.0, [mem.prestretch, 0.0], 3)
    >>> bool(np.allclose(x[0], mem.prestretch))
    True
    """
    fn = _strobe_function(membrane, waveform.cos, waveform.sin, periods)
    try:
        out = fn(x0=np.asarray(x0, dtype=float), p=[omega, waveform.dc, waveform.ac])["xf"]
    except RuntimeError as exc:
        raise RuntimeError(f"stroboscopic: CVODES failed (lock-up or snap-through?): "
                           f"{str(exc).splitlines()[-1]}") from exc
    return np.asarray(out, dtype=float)
