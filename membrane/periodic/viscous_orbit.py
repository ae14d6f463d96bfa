"""Solving for one periodic orbit of a viscoelastic membrane (all states).

:func:`solve_orbit` is the work of :func:`membrane.periodic.orbit.periodic_orbit`
for ``membrane.n_inelastic > 0``: Newton's method on the harmonic-balance
residual over the stretch and the inelastic stretches
(:class:`membrane.periodic.viscous.ViscousHarmonicSystem`) from a guess or from
the membrane relaxed at the DC equilibrium (:func:`from_rest`, with
continuation in the AC level as the fallback), then the Floquet multipliers of
the full state (:mod:`membrane.periodic.viscous_floquet`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from membrane.actuator.continuation import continuation
from membrane.actuator.membrane import CircularMembrane
from membrane.periodic._inputs import rest_equilibrium
from membrane.periodic.harmonic import resample
from membrane.periodic.viscous import ViscousHarmonicSystem, viscous_system
from membrane.periodic.viscous_floquet import multipliers

__all__ = ["from_rest", "solve_orbit"]


def from_rest(system: ViscousHarmonicSystem, owner: str, omega: float, dc: float, ac: float,
              lam0: float) -> np.ndarray:
    """The orbit connected to the relaxed DC equilibrium ``lam0``.

    Newton from the equilibrium (its first step is the linear response), else
    continuation in the AC level from 0.

    Parameters
    ----------
    system : ViscousHarmonicSystem
        The discretisation.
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
    >>> from membrane.periodic.viscous import viscous_system
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(),
    ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
    >>> vs = viscous_system(mem, (1.0,), (), 6, 1)
    >>> lam0 = m.equilibria(mem, 0.2)[0].stretch
    >>> z = from_rest(vs, "f", 2.0, 0.2, 0.01, lam0)
    >>> bool(vs.error(z) < 1e-8)
    True
    """
    q = np.array([omega, dc, ac])
    z = system.solve(np.full(system.size, lam0), q)
    if z is not None:
        return z
    root = math.sqrt(system.n)
    fn = system.scaled_function("ac", q)
    h = min(0.25 * ac, 0.02)
    path = continuation(fn, np.full(system.size, lam0 / root), 0.0, step=h, step_max=h,
                        p_bounds=(-math.inf, ac), max_steps=2000, locate_folds=False,
                        progress=False, stop=lambda y, p: bool(np.any(y <= 0)))
    if path.reason != "p_bounds":
        raise ValueError(
            f"{owner}: no periodic orbit connected to rest at omega={omega:.6g}: "
            f"continuation in phi_ac stopped ({path.reason}) at phi_ac={path.p[-1]:.6g} < "
            f"{ac:.6g} (a fold: the membrane jumps or snaps through); pass a guess")
    a, b = path.p[-2], path.p[-1]
    w = (ac - a) / (b - a)
    z = system.solve(root * ((1 - w) * path.x[-2] + w * path.x[-1]), q)
    if z is None:
        raise ValueError(f"{owner}: Newton failed at the end of the phi_ac continuation")
    return z

# ---------------------------------------------------------------- Floquet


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
    >>> from membrane.actuator.waveform import Waveform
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
        lam0 = rest_equilibrium(owner, membrane, waveform.dc)
        z = from_rest(system, owner, omega, waveform.dc, waveform.ac, lam0)
    rho, defect = multipliers(system, z, q, floquet)
    return system, z, rho, defect
