"""Branches of periodic orbits of a viscoelastic membrane (all states), through every fold.

The same pseudo-arclength engine as the elastic branches
(:func:`membrane.actuator.continuation`, folds of cycles located by its
Moore-Spence system) on the harmonic-balance residual over the stretch and the
inelastic stretches (:class:`membrane.periodic.viscous.ViscousHarmonicSystem`).
Every point gets the Floquet multipliers of the full state; a real multiplier
crossing -1 (sign change of ``prod (1 + rho_i)``) is a period doubling, located
by regula falsi.  :func:`membrane.periodic.branch.frequency_response` and
``continue_orbit`` call :func:`viscous_branch` for a viscoelastic membrane; the
result classes are passed in (this module does not import ``branch``).
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from membrane.actuator.continuation import continuation
from membrane.periodic.adaptive import LIMIT, _pd_test, _regula_falsi_pd
from membrane.periodic.orbit import PeriodicAccuracyWarning, PeriodicOrbit, extrema
from membrane.periodic.viscous import ViscousHarmonicSystem, viscous_system
from membrane.periodic.viscous_floquet import multipliers

__all__ = ["viscous_branch"]

_Q = {"omega": "omega", "phi_ac": "ac", "phi_dc": "dc"}
_INDEX = {"omega": 0, "phi_ac": 2, "phi_dc": 1}


def _half_range(lam: np.ndarray) -> float:
    lo, hi = extrema(lam)
    return 0.5 * (hi - lo)


def _locate_pd(system: ViscousHarmonicSystem, q0: np.ndarray, i_q: int, y0: np.ndarray,
               y1: np.ndarray, g0: float, g1: float,
               method: str) -> tuple[np.ndarray, float, bool]:
    """Illinois regula falsi on ``prod (1 + rho_i)`` between two branch points."""
    return _regula_falsi_pd(
        system.solve, lambda z, q: _pd_test(multipliers(system, z, q, method)[0]), q0, i_q,
        y0, y1, g0, g1)


def viscous_branch(orbit: PeriodicOrbit, parameter: str, bounds: tuple[float, float],
                   direction: int, points: int, floquet: str, branch_class: Any,
                   point_class: Any) -> Any:
    """Continuation of the viscoelastic orbits through ``orbit`` and stability of every point.

    Parameters
    ----------
    orbit : PeriodicOrbit
        Start orbit of a viscoelastic membrane (``orbit.inelastic`` set).
    parameter : {"omega", "phi_ac", "phi_dc"}
        Continuation parameter.
    bounds : (float, float)
        Nondimensional parameter range; the run stops at the first point outside.
    direction : {1, -1}
        Initial direction of the parameter.
    points : int
        Largest arclength step ``(high - low) / points``.
    floquet : {"magnus", "hill", "monodromy"}
        Multipliers of each point (of the full state).
    branch_class, point_class : type
        :class:`membrane.periodic.branch.ResponseBranch` and ``BranchPoint``.

    Returns
    -------
    ResponseBranch
        With ``inelastic`` samples of shape (points, branches, N) and
        ``2 + branches`` multipliers per point.

    Examples
    --------
    >>> import membrane as m
    >>> from membrane.periodic.branch import BranchPoint, ResponseBranch
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
    >>> orb = m.periodic_orbit(mem, 0.2, 0.01, 1.0, harmonics=6)
    >>> br = viscous_branch(orb, "omega", (1.0, 1.5), 1, 10, "magnus", ResponseBranch,
    ...                     BranchPoint)
    >>> br.multipliers.shape[1], br.inelastic.shape[1:], br.reason
    (3, (1, 13), 'p_bounds')
    """
    membrane, waveform = orbit.membrane, orbit.waveform
    system = viscous_system(membrane, waveform.cos, waveform.sin, orbit.harmonics,
                            orbit.multiple)
    q0 = np.array([orbit.omega, waveform.dc, waveform.ac])
    i_q = _INDEX[parameter]
    p0 = float(q0[i_q])
    root = math.sqrt(system.n)
    scaled = system.scaled_function(_Q[parameter], q0)
    h = (bounds[1] - bounds[0]) / points
    top = min(membrane.max_stretch, 1e3) / root
    start = system.join(orbit.samples, orbit.inelastic)

    def halt(y: np.ndarray, pp: float) -> bool:
        return system.error(root * y) > LIMIT

    path = continuation(scaled, start / root, p0, direction=direction, step=h, step_max=h,
                        step_min=1e-9 * h, p_bounds=bounds, max_steps=20 * points,
                        x_bounds=([1e-3 / root] * system.size, [top] * system.size),
                        stop=halt, progress=False, tol=1e-11)
    if path.reason == "stop":
        warnings.warn(
            f"branch stopped at {parameter}={path.p[-1]:.6g}: truncation error estimate "
            f"{system.error(root * path.x[-1]):.1e} > {LIMIT:.0e}; increase harmonics (now "
            f"{orbit.harmonics})", PeriodicAccuracyWarning, stacklevel=3)
    zs = root * path.x
    rho = np.empty((path.n_points, 2 + system.branches), dtype=complex)
    for i, (z, pp) in enumerate(zip(zs, path.p, strict=True)):
        q = q0.copy()
        q[i_q] = pp
        rho[i] = multipliers(system, z, q, floquet)[0]
    folds = tuple(point_class("fold", f.p, f.index, system.split(root * f.x)[0],
                              _half_range(system.split(root * f.x)[0]), f.converged)
                  for f in path.folds)
    g = np.array([_pd_test(r) for r in rho])
    pds = []
    for i in np.flatnonzero(g[:-1] * g[1:] < 0):
        if np.any(np.real(rho[i:i + 2]) < 0):  # through -1, not a fold through +1
            y0 = np.concatenate([zs[i], [path.p[i]]])
            y1 = np.concatenate([zs[i + 1], [path.p[i + 1]]])
            z, p, ok = _locate_pd(system, q0, i_q, y0, y1, g[i], g[i + 1], floquet)
            lam = system.split(z)[0]
            pds.append(point_class("period-doubling", p, int(i), lam, _half_range(lam), ok))
    lam = zs[:, :system.n]
    xi = zs[:, system.n:].reshape(path.n_points, system.branches, system.n)
    return branch_class(membrane, waveform, float(orbit.omega), parameter, path.p.copy(),
                        lam.copy(), rho, orbit.multiple, folds, tuple(pds), path.reason,
                        np.full(path.n_points, orbit.harmonics), inelastic=xi.copy())
