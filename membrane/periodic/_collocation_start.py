"""Start and refinement of a collocation orbit (private to :mod:`collocation_orbit`).

The mesh breaks of a piecewise voltage, the Newton start from a given orbit or from
rest (with natural continuation in the AC level), and the halved mesh of the error
estimate.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from membrane.actuator.piecewise import PiecewiseWaveform
from membrane.actuator.waveform import Waveform
from membrane.periodic._inputs import rest_equilibrium
from membrane.periodic.collocation import CollocationSystem, collocation_system

__all__: list[str] = []

TWO_PI = 2 * math.pi


def breaks(waveform: Waveform | PiecewiseWaveform, multiple: int) -> tuple[float, ...]:
    """Orbit phases of the waveform's switches (none for a smooth waveform)."""
    if not isinstance(waveform, PiecewiseWaveform):
        return ()
    theta = np.asarray(waveform.switches)
    s = np.concatenate([(theta + TWO_PI * j) / multiple for j in range(multiple)])
    s = np.mod(s, TWO_PI)
    return tuple(float(v) for v in np.sort(s[(s > 1e-14) & (s < TWO_PI - 1e-14)]))


def guess_states(owner: str, system: CollocationSystem, guess: Any, omega: float) -> np.ndarray:
    """Unknowns from an orbit (collocation or harmonic balance) or a state array."""
    s = system.s.ravel()
    if hasattr(guess, "states_at") and hasattr(guess, "mesh"):  # a collocation orbit
        return guess.states_at(s * system.multiple / omega).ravel()
    if hasattr(guess, "dense") and hasattr(guess, "samples"):  # a harmonic-balance orbit
        from membrane.periodic.harmonic import resample

        n = 16 * guess.samples.size
        _, lam, rate = guess.dense(n)
        rows = [lam, rate]
        if getattr(guess, "inelastic", None) is not None:
            rows += [resample(r, n) for r in guess.inelastic]
        grid = TWO_PI * np.arange(n + 1) / n
        return np.stack([np.interp(s, grid, np.append(r, r[0])) for r in rows], axis=1).ravel()
    try:
        z = np.asarray(guess, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{owner}: guess must be an orbit or an array of states, got "
                        f"{guess!r}") from None
    if z.size != system.size or not np.all(np.isfinite(z)):
        raise ValueError(f"{owner}: a guess array needs {system.size} finite states "
                         f"(intervals x (degree + 1) x n_states), got shape {z.shape}")
    return z.ravel()


def from_rest(owner: str, system: CollocationSystem, waveform: Any,
               omega: float) -> tuple[np.ndarray, np.ndarray]:
    """Newton from the rest state at the DC equilibrium, else natural continuation in ac."""
    mem = system.membrane
    lam0 = rest_equilibrium(owner, mem, waveform.dc)
    z = np.tile(mem.rest_state(lam0), system.m * (system.degree + 1))
    out = system.newton(z, system.voltage(waveform), omega)
    if out is not None:
        return out
    done, step = 0.0, 0.25
    blocks = None
    while done < 1.0:
        trial = min(1.0, done + step)
        out = system.newton(z, system.voltage(waveform.scaled(ac=trial * waveform.ac)), omega)
        if out is None:
            step *= 0.5
            if step < 1e-3:
                raise ValueError(
                    f"{owner}: no periodic orbit connected to rest at omega={omega:.6g}: "
                    f"continuation in phi_ac stopped at phi_ac={done * waveform.ac:.6g} (a "
                    "fold: the membrane jumps or snaps through); pass a guess")
            continue
        (z, blocks), done, step = out, trial, min(2 * step, 0.5)
    return z, blocks


def refined(system: CollocationSystem) -> CollocationSystem:
    """The system on the mesh with every interval halved (for the error estimate)."""
    mid = 0.5 * (system.mesh[:-1] + system.mesh[1:])
    pts = np.sort(np.concatenate([system.mesh, mid]))
    return collocation_system(system.membrane, pts, system.degree, system.multiple)
