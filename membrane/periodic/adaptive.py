"""Continuation of harmonic-balance orbits with adaptive harmonics and stop guards.

A branch is followed in segments of fixed H.  After every accepted point the
truncation error estimate :func:`membrane.periodic.harmonic.tail_error` is
checked:

- above ``tol`` (and H below ``max_harmonics``): the segment ends, the orbit
  is resampled to ``H' = ceil(1.5 H)`` (exact: a trigonometric polynomial),
  re-solved by Newton at the same parameter, and continuation resumes from
  there with the tangent oriented as before (so a fold in between is passed
  the right way);
- when the orbit resampled to ``H / 1.5`` (not below the starting H) has an
  error below ``tol / 100``, H is lowered again the same way;
- above :data:`LIMIT` with H at its cap: the branch stops
  (:class:`~membrane.periodic.orbit.PeriodicAccuracyWarning`).

Two guards end a branch that cannot reach the end of its range, with a
:class:`BranchStopWarning` naming the cause: a stall (the last
:data:`STALL_STEPS` accepted steps together cover less than 5 % of one
nominal step: the corrector only converges for vanishing steps) and the
engine's own ``newton``/``step_min``/``max_steps`` ends.  On an undamped
membrane the message names the undamped resonance (``k Omega`` near the
natural frequency), where the forced response has no finite amplitude.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from membrane.actuator.continuation import ContinuationFold, continuation
from membrane.actuator.membrane import CircularMembrane
from membrane.actuator.waveform import Waveform
from membrane.periodic._inputs import rest_equilibrium
from membrane.periodic.harmonic import (
    PARAMETERS,
    HarmonicSystem,
    harmonic_system,
    resample,
    tail_error,
)
from membrane.periodic.orbit import FloquetMethod, floquet_multipliers

__all__ = ["GROWTH", "LIMIT", "STALL_STEPS", "BranchStopWarning"]  # Trace, trace: internal

#: Truncation error at which a branch stops when H is at its cap.
LIMIT = 1e-4
#: Factor by which H is raised (and lowered).
GROWTH = 1.5
#: Accepted steps over which a stall is judged.
STALL_STEPS = 50
_MAX_SEGMENTS = 40


class BranchStopWarning(UserWarning):
    """A branch ended before the end of its parameter range; the message names the cause.

    Examples
    --------
    >>> issubclass(BranchStopWarning, UserWarning)
    True
    """


@dataclass
class Trace:
    """Points of a segmented run (each at its own H), folds and the stop reason."""

    samples: list[np.ndarray] = field(default_factory=list)
    values: list[float] = field(default_factory=list)
    harmonics: list[int] = field(default_factory=list)
    folds: list[tuple[ContinuationFold, int]] = field(default_factory=list)
    reason: str = "max_steps"


def _natural_frequency(membrane: CircularMembrane, dc: float) -> float:
    lam0 = rest_equilibrium("frequency_response", membrane, dc)
    k0 = float(membrane.stiffness(lam0, dc))
    m0 = 1 + (2 / 3) * membrane.eta**2 * lam0**-6
    return math.sqrt(k0 / m0)


def stop_message(membrane: CircularMembrane, waveform: Waveform, name: str, value: float,
                 reason: str) -> str:
    """Why a branch ended early, in words (for :class:`BranchStopWarning`)."""
    cause = {"stalled": "the steps shrank to nothing (stall)",
             "newton": "the corrector failed at the smallest step",
             "step_min": "the step fell below its minimum",
             "max_steps": "it used all its steps",
             "x_bounds": "the stretch left its range",
             "harmonics": "Newton failed after changing the harmonics",
             "segments": f"H changed {_MAX_SEGMENTS} times (raise max_harmonics or tol)",
             "limit": f"the truncation error exceeded {LIMIT:.0e} at the cap of H"
             }.get(reason, reason)
    text = f"branch stopped at {name}={value:.6g} before the end of its range: {cause}"
    if membrane.damping == 0:
        text += ("; the membrane is undamped (damping = 0), and at an undamped resonance the "
                 "forced response has no finite amplitude: the branch grows without bound or "
                 "runs onto the next superharmonic")
        if name == "omega":
            try:
                w0 = _natural_frequency(membrane, waveform.dc)
            except ValueError:
                w0 = math.nan
            if math.isfinite(w0):
                k = max(1, round(w0 / value))
                kind = "the primary resonance" if k == 1 else f"the superharmonic resonance " \
                    f"of order {k}"
                text += (f" (here {kind}: {k} Omega = {k * value:.4g}, natural frequency "
                         f"omega0 = {w0:.4g}, shifted by the nonlinearity)")
        text += "; give the membrane damping > 0 (e.g. damping=0.02)"
    return text


def trace(membrane: CircularMembrane, waveform: Waveform, omega: float, name: str,
          start: np.ndarray, p0: float, bounds: tuple[float, float], direction: int,
          points: int, multiple: int, stop: Any, max_steps: int | None, tol: float,
          max_harmonics: int | None, tangent: np.ndarray | None = None) -> Trace:
    """Follow the branch from ``start`` (see the module docstring)."""
    i_q = PARAMETERS.index(name)
    q0 = np.array([omega, waveform.dc, waveform.ac], dtype=float)
    h_start = (start.size - 1) // 2
    cap = max(h_start, max_harmonics or h_start)
    step = (bounds[1] - bounds[0]) / points
    budget = max_steps or 20 * points
    harmonics, lam, p, orient = h_start, np.asarray(start, dtype=float), p0, tangent
    out = Trace()
    for _ in range(_MAX_SEGMENTS):
        system = harmonic_system(membrane, waveform.cos, waveform.sin, harmonics, multiple)
        root = math.sqrt(system.n)
        n_low = 2 * max(h_start, int(harmonics / GROWTH)) + 1 if harmonics > h_start else 0
        state: dict[str, Any] = {"why": None, "last": None, "steps": deque(maxlen=STALL_STEPS)}

        def halt(z: np.ndarray, pp: float, root: float = root, n_low: int = n_low,
                 harmonics: int = harmonics, state: dict[str, Any] = state) -> bool:
            x = root * z
            err = tail_error(x)
            y = np.append(z, pp)
            if state["last"] is not None:
                state["steps"].append(float(np.linalg.norm(y - state["last"])))
            state["last"] = y
            if err > tol and harmonics < cap:
                state["why"] = "raise"
            elif err > LIMIT:
                state["why"] = "limit"
            elif n_low and tail_error(resample(x, n_low)) < 0.01 * tol:
                state["why"] = "lower"
            elif stop is not None and stop(x, pp):
                state["why"] = "stop"
            elif (len(state["steps"]) == STALL_STEPS
                  and sum(state["steps"]) < 0.05 * step):
                state["why"] = "stalled"
            return state["why"] is not None

        top = min(membrane.max_stretch, 1e3) / root
        path = continuation(system.family(name), lam / root, p, parameters=q0, tangent=orient,
                            direction=direction, step=step, step_max=step,
                            step_min=1e-9 * step, p_bounds=bounds, max_steps=budget,
                            x_bounds=([1e-3 / root] * system.n, [top] * system.n), stop=halt,
                            progress=False, tol=1e-11)
        budget -= path.n_points - 1
        xs = root * path.x
        why = state["why"]
        switch = why in ("raise", "lower") and budget > 0
        keep = path.n_points - 1 if switch else path.n_points
        offset = len(out.values)
        out.samples.extend(xs[:keep])
        out.values.extend(float(v) for v in path.p[:keep])
        out.harmonics.extend([harmonics] * keep)
        out.folds.extend((f, offset) for f in path.folds)
        out.reason = why if why in ("limit", "stop", "stalled") else path.reason
        if why in ("raise", "lower") and not switch:
            out.reason = "max_steps"  # the step budget ran out at a change of H
        if not switch:
            break
        new = math.ceil(GROWTH * harmonics) if why == "raise" else int(harmonics / GROWTH)
        new = min(cap, max(h_start, new))
        q = q0.copy()
        q[i_q] = path.p[-1]
        solved = _resolve(membrane, waveform, multiple, xs[-1], q, new, tol, cap)
        if solved is None:
            out.samples.append(xs[-1])
            out.values.append(float(path.p[-1]))
            out.harmonics.append(harmonics)
            out.reason = "harmonics"
            break
        harmonics, lam = solved
        n_new = lam.size
        t = path.tangent[-1]
        orient = np.append(resample(t[:-1], n_new) * (root / math.sqrt(n_new)), t[-1])
        p = float(path.p[-1])
    else:  # H changed _MAX_SEGMENTS times: keep the last re-solved point and say so
        out.samples.append(lam)
        out.values.append(p)
        out.harmonics.append(harmonics)
        out.reason = "segments"
    return out


def _resolve(membrane: CircularMembrane, waveform: Waveform, multiple: int, x: np.ndarray,
             q: np.ndarray, harmonics: int, tol: float, cap: int
             ) -> tuple[int, np.ndarray] | None:
    """Newton at the new H from the resampled orbit; raise H again while the error > tol."""
    while True:
        system = harmonic_system(membrane, waveform.cos, waveform.sin, harmonics, multiple)
        lam = system.solve(resample(x, system.n), q)
        if lam is None:
            return None
        if tail_error(lam) <= tol or harmonics >= cap:
            return harmonics, lam
        x, harmonics = lam, min(cap, math.ceil(GROWTH * harmonics))


def _pd_test(rho: np.ndarray) -> float:
    return float(np.real(np.prod(1.0 + rho)))


def _regula_falsi_pd(solve: Any, test: Any, q0: np.ndarray, i_q: int, y0: np.ndarray,
                     y1: np.ndarray, g0: float, g1: float) -> tuple[np.ndarray, float, bool]:
    """Illinois regula falsi on a period-doubling test between two branch points.

    ``solve(z, q)`` corrects the orbit at parameters ``q`` (None if it fails) and
    ``test(z, q)`` is ``prod (1 + rho_i)``; shared by the elastic and viscoelastic branches.
    """
    a, b, ga, gb = 0.0, 1.0, g0, g1
    best = (y0[:-1], float(y0[-1]), False)
    side = 0
    for _ in range(40):
        w = a - ga * (b - a) / (gb - ga)
        y = (1 - w) * y0 + w * y1
        q = q0.copy()
        q[i_q] = y[-1]
        z = solve(y[:-1], q)
        if z is None:
            return best
        g = test(z, q)
        best = (z, float(y[-1]), False)
        if abs(b - a) * abs(y1[-1] - y0[-1]) < 1e-11 or g == 0:
            return z, float(y[-1]), True
        if g * ga > 0:
            a, ga = w, g
            if side == -1:
                gb *= 0.5
            side = -1
        else:
            b, gb = w, g
            if side == 1:
                ga *= 0.5
            side = 1
    return best


def _locate_pd(system: HarmonicSystem, waveform: Waveform, q0: np.ndarray, i_q: int,
               y0: np.ndarray, y1: np.ndarray, g0: float, g1: float,
               method: FloquetMethod) -> tuple[np.ndarray, float, bool]:
    """Regula falsi (Illinois) on ``(1 + rho1)(1 + rho2)`` between two branch points."""

    def test(lam: np.ndarray, q: np.ndarray) -> float:
        wf = waveform.scaled(dc=q[1], ac=q[2])
        return _pd_test(floquet_multipliers(system, wf, lam, q, method)[0])

    return _regula_falsi_pd(system.solve, test, q0, i_q, y0, y1, g0, g1)
