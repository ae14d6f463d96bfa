"""Floquet multipliers of a viscoelastic orbit: the full state ``[lam, lam', xi_1, ...]``.

Three methods, as for the elastic membrane (:mod:`membrane.periodic.floquet`),
on all ``2 + n`` states: the CVODES monodromy matrix (forward sensitivities of
:func:`membrane.periodic.floquet.flow_function`, also the shooting defect), a
fourth-order Magnus product along the trigonometric interpolant of the orbit
(:func:`expm_batch` for the steps), and Hill's method on the samples.  The
three agree to 1e-8 in the tests, also for a stiff branch (``tau = 1e-4``, far
below the Magnus step); the CVODES monodromy is the reference.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from membrane.periodic.viscous import ViscousHarmonicSystem

__all__ = ["expm_batch", "hill_multipliers", "magnus_monodromy", "multipliers"]


def multipliers(system: ViscousHarmonicSystem, z: np.ndarray, q: np.ndarray,
                method: str) -> tuple[np.ndarray, float]:
    """Floquet multipliers of the full state (largest first) and the shooting defect.

    Parameters
    ----------
    system : ViscousHarmonicSystem
        The discretisation the orbit was solved with.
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
    >>> from membrane.periodic.viscous import viscous_system
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
    ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
    >>> vs = viscous_system(mem, (1.0,), (), 4, 1)
    >>> z = np.full(18, mem.prestretch)
    >>> rho, d = multipliers(vs, z, np.array([1.0, 0.0, 0.0]), "monodromy")
    >>> rho.shape, bool(np.all(np.abs(rho) < 1)), d < 1e-10
    ((3,), True, True)
    """
    if method == "monodromy":
        from membrane.periodic.floquet import flow_function

        fn = flow_function(system.membrane, system.cos, system.sin, system.multiple)
        x0 = system.state(z, q[0])[:, 0]
        try:
            xf, mono = fn(x0, q)
        except RuntimeError as exc:
            raise RuntimeError(f"monodromy: CVODES failed on the orbit at omega={q[0]:.6g}: "
                               f"{str(exc).splitlines()[-1]}") from exc
        defect = float(np.max(np.abs(np.asarray(xf, dtype=float).ravel() - x0)))
        rho = np.linalg.eigvals(np.asarray(mono, dtype=float))
    elif method == "magnus":
        rho, defect = np.linalg.eigvals(magnus_monodromy(system, z, q)), math.nan
    else:
        rho, defect = hill_multipliers(system, z, q), math.nan
    return rho[np.argsort(-np.abs(rho))], defect

def _jacobians(system: ViscousHarmonicSystem, x: np.ndarray, phi: np.ndarray) -> np.ndarray:
    count = x.shape[1]
    if count not in system._maps:  # building a map costs more than evaluating it
        system._maps[count] = system.ode_jacobian.map(count)
    a = np.asarray(system._maps[count](x, phi.reshape(1, -1)), dtype=float)
    d = x.shape[0]
    return a.reshape(d, -1, d).transpose(1, 0, 2)  # [j] = A at point j

def magnus_monodromy(system: ViscousHarmonicSystem, z: np.ndarray, q: np.ndarray,
                     intervals: int | None = None) -> np.ndarray:
    """Monodromy of the full state by a fourth-order Magnus product (``max(64, 4N)`` steps).

    Parameters
    ----------
    system : ViscousHarmonicSystem
        The discretisation the orbit was solved with.
    z : numpy.ndarray
        Converged unknown vector.
    q : numpy.ndarray
        ``[omega, dc, ac]``.
    intervals : int, optional
        Number of steps.

    Examples
    --------
    >>> import membrane as m
    >>> from membrane.periodic.viscous import viscous_system
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
    ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
    >>> vs = viscous_system(mem, (1.0,), (), 4, 1)
    >>> magnus_monodromy(vs, np.full(18, mem.prestretch), np.array([1.0, 0, 0])).shape
    (3, 3)
    """
    m = intervals or max(64, 4 * system.n)
    w = q[0] / system.multiple
    h = 2 * np.pi / m
    g = np.array([0.5 - math.sqrt(3) / 6, 0.5 + math.sqrt(3) / 6])
    s = (np.arange(m)[:, None] + g[None, :]).ravel() * h
    lam, xi = system.split(z)
    k = np.arange(system.n // 2 + 1)
    e = np.exp(1j * np.outer(s, k))

    def coefficients(v: np.ndarray) -> np.ndarray:
        c = np.fft.rfft(v) / system.n
        c[1:] *= 2
        return c

    c = coefficients(lam)
    rows = [np.real(e @ c), w * np.real(e @ (1j * k * c))]
    rows += [np.real(e @ coefficients(r)) for r in xi]
    from membrane.actuator.waveform import Waveform

    wf = Waveform(0.0, 1.0, cos=system.cos, sin=system.sin)
    phi = q[1] + q[2] * np.asarray(wf.shape(system.multiple * s), dtype=float)
    a = _jacobians(system, np.vstack(rows), phi) / w
    a1, a2 = a[0::2], a[1::2]
    steps = expm_batch(0.5 * h * (a1 + a2) + (math.sqrt(3) / 12) * h**2 * (a2 @ a1 - a1 @ a2))
    eye = np.eye(a.shape[1])
    while steps.shape[0] > 1:
        if steps.shape[0] % 2:
            steps = np.concatenate([steps, eye[None]], axis=0)
        steps = steps[1::2] @ steps[0::2]
    return steps[0]

def hill_multipliers(system: ViscousHarmonicSystem, z: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Floquet multipliers of the full state by Hill's method on the samples.

    Parameters
    ----------
    system : ViscousHarmonicSystem
        The discretisation the orbit was solved with.
    z : numpy.ndarray
        Converged unknown vector.
    q : numpy.ndarray
        ``[omega, dc, ac]``.

    Examples
    --------
    >>> import membrane as m
    >>> from membrane.periodic.viscous import viscous_system
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
    ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
    >>> vs = viscous_system(mem, (1.0,), (), 6, 1)
    >>> hill_multipliers(vs, np.full(26, mem.prestretch), np.array([1.0, 0, 0])).shape
    (3,)
    """
    n = system.n
    d = 2 + system.branches
    w = q[0] / system.multiple
    blocks = _jacobians(system, system.state(z, q[0]), system.phi(q))
    hill = np.zeros((d * n, d * n))
    for j in range(n):
        hill[d * j:d * j + d, d * j:d * j + d] = blocks[j]
    hill -= w * np.kron(system.D, np.eye(d))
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
