"""Voltage programs and their CVODES runs for :func:`membrane.actuator.simulate.simulate`.

Private.  Sampled voltages are piecewise-linear controls, one per output interval
(casadi re-initialises CVODES wherever a control changes).

A :class:`membrane.actuator.waveform.Waveform` at angular frequency Omega is
``phi(tau) = dc + ac * shape(Omega tau)``: a casadi expression of the time,
so CVODES integrates ``x' = f(x, phi(tau))`` in one run over the output grid
with fixed parameters ``p = [Omega, dc, ac]``.  Nothing is sampled or
interpolated, and CVODES is not re-initialised at the output points (the
piecewise-linear path changes its control, hence restarts, at every sample).

Units: a plain float is nondimensional.  In an SI call (membrane from
``from_physical``) ``omega`` is a rate Quantity (``hz(50)``) and the levels are
``phi_dc=``/``phi_ac=`` voltage Quantities (``kilovolts(4)``); a waveform then
gives only its shape, since its own ``dc``/``ac`` are nondimensional.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from gyromembrane.units import UnitError, is_quantity, nondimensional
from membrane._checks import real
from membrane.actuator.membrane import CircularMembrane
from membrane.actuator.waveform import Waveform

__all__: list[str] = []

_OWNER = "simulate"


@dataclass(frozen=True)
class Periodic:
    """A nondimensional periodic voltage: the waveform (with its levels) and Omega."""

    waveform: Waveform
    omega: float

    @property
    def bound(self) -> float:
        """Upper bound of ``|phi(tau)|`` (DC plus the sum of the harmonic sizes)."""
        w = self.waveform
        size = np.hypot(np.pad(w.cos, (0, w.harmonics - len(w.cos))),
                        np.pad(w.sin, (0, w.harmonics - len(w.sin))))
        return abs(w.dc) + w.ac * float(np.sum(size))

    def values(self, t: np.ndarray) -> np.ndarray:
        """Voltage at the times ``t`` (tau)."""
        return np.asarray(self.waveform.values(self.omega * t), dtype=float)

    def expression(self, tau: ca.SX, p: ca.SX) -> ca.SX:
        """``phi(tau)`` with ``p = [Omega, dc, ac]`` symbolic (one integrator per shape)."""
        return p[1] + p[2] * self.waveform.shape(p[0] * tau)

    def describe(self) -> str:
        """The voltage in words, for messages."""
        w = self.waveform
        shape = "cos(Omega tau)" if (w.cos, w.sin) == ((1.0,), ()) else "shape(Omega tau)"
        return f"phi = {w.dc:.6g} + {w.ac:.6g} {shape} at Omega = {self.omega:.6g}"

    @property
    def parameters(self) -> list[float]:
        return [self.omega, self.waveform.dc, self.waveform.ac]


def is_periodic(phi: Any, voltage: Any, omega: Any, phi_dc: Any, phi_ac: Any) -> bool:
    """True for a periodic-voltage call (a Waveform, or any of omega, phi_dc, phi_ac)."""
    if isinstance(voltage, Waveform):
        raise TypeError(
            "simulate: voltage= takes volts; for a periodic voltage in SI pass the waveform "
            "(its shape) as phi with phi_dc=kilovolts(...), phi_ac=kilovolts(...), "
            "omega=hz(...)")
    return isinstance(phi, Waveform) or any(v is not None for v in (omega, phi_dc, phi_ac))


def periodic_arguments(membrane: CircularMembrane, phi: Any, voltage: Any, omega: Any,
                       phi_dc: Any, phi_ac: Any, t_final: Any,
                       times: Any) -> tuple[Periodic, Any, Any]:
    """Nondimensional ``(Periodic, t_final, times)`` of a periodic-voltage call."""
    if voltage is not None:
        raise TypeError("simulate: give the periodic voltage as phi=Waveform(...) and/or "
                        f"phi_dc=, phi_ac=, omega=; not voltage={voltage!r} as well")
    if phi is not None and not isinstance(phi, Waveform):
        raise TypeError(
            f"simulate: with omega=, phi_dc= or phi_ac= the voltage is periodic; phi must be a "
            f"membrane.Waveform (its shape) or None (DC + AC cos), got {phi!r}")
    if omega is None:
        raise TypeError("simulate: a periodic voltage needs omega= (the forcing angular "
                        "frequency Omega, rad per unit tau, or hz(...) with scales)")
    if phi is None and (phi_dc is None or phi_ac is None):
        raise TypeError(
            "simulate: DC + AC needs both phi_dc= and phi_ac= (or phi=Waveform(dc, ac)), got "
            f"phi_dc={phi_dc!r}, phi_ac={phi_ac!r}")
    if t_final is None:
        raise TypeError("simulate: t_final is required (tau, or seconds(...) in SI)")
    base = Waveform(0.0, 1.0) if phi is None else phi
    named = {"t_final": t_final, "omega": omega, "phi_dc": phi_dc, "phi_ac": phi_ac,
             "times": times}
    given = {k: v for k, v in named.items() if v is not None}
    physical = any(is_quantity(v) for v in given.values())
    if physical:
        plain = [k for k, v in given.items() if not is_quantity(v)]
        missing = [k for k in ("phi_dc", "phi_ac") if named[k] is None]
        if plain or missing:
            why = (f"{', '.join(plain)} plain (nondimensional)" if plain else
                   f"the waveform's nondimensional {' and '.join(k[4:] for k in missing)} "
                   "level kept")
            raise UnitError(
                f"simulate: a periodic SI call needs omega, t_final (and times), phi_dc and "
                f"phi_ac all as Quantities (hz, seconds, kilovolts); got {why}. Or pass them "
                "all as plain nondimensional numbers")
        scales = membrane.scales
        t_scale = None if scales is None else scales.time
        v_scale = None if scales is None else scales.voltage
        t_final = nondimensional(t_final, "time", t_scale, "t_final")
        if times is not None:
            times = nondimensional(times, "time", t_scale, "times")
        omega = nondimensional(omega, "rate", None if t_scale is None else 1 / t_scale,
                               "omega")
        phi_dc = nondimensional(phi_dc, "voltage", v_scale, "phi_dc")
        phi_ac = nondimensional(phi_ac, "voltage", v_scale, "phi_ac")
    omega = real(_OWNER, "omega", omega)
    if not omega > 0:
        raise ValueError(f"simulate: omega must be a positive angular frequency (the period "
                         f"2 pi / omega must be positive and finite), got {omega!r}")
    dc = base.dc if phi_dc is None else real(_OWNER, "phi_dc", phi_dc)
    ac = base.ac if phi_ac is None else real(_OWNER, "phi_ac", phi_ac)
    if ac < 0:
        raise ValueError(f"simulate: phi_ac must be >= 0 (the AC amplitude; shift the phase "
                         f"with the waveform's coefficients), got {ac!r}")
    return Periodic(base.scaled(dc=dc, ac=ac), omega), t_final, times


def periodic_integrator(membrane: CircularMembrane, forcing: Periodic, t: np.ndarray,
                        opts: dict, t0: float | None = None) -> tuple[dict, ca.Function]:
    """The DAE dict and CVODES integrator with the voltage inside the ODE (``p`` fixed)."""
    k = membrane.n_states
    x, p, tau = ca.SX.sym("x", k), ca.SX.sym("p", 3), ca.SX.sym("t")
    dae = {"x": x, "p": p, "t": tau, "ode": membrane.ode(x, forcing.expression(tau, p))}
    start = float(t[0]) if t0 is None else t0
    return dae, ca.integrator("membrane_cvodes_periodic", "cvodes", dae, start, t, opts)


def units(membrane: CircularMembrane, phi: Any, t_final: Any, times: Any,
           voltage: Any) -> tuple[Any, Any, Any]:
    """Nondimensional ``(phi, t_final, times)`` from a nondimensional or an SI call."""
    if (phi is None) == (voltage is None):
        raise TypeError("simulate: give exactly one of phi (nondimensional) and voltage= "
                        f"(volts), got phi={phi!r}, voltage={voltage!r}")
    if t_final is None:
        raise TypeError("simulate: t_final is required (tau, or seconds(...) with voltage=)")
    scales = membrane.scales
    physical = voltage is not None or is_quantity(phi)
    if voltage is None:
        voltage = phi
    for name, value in (("t_final", t_final), ("times", times)):
        if value is not None and is_quantity(value) != physical:
            raise UnitError(
                f"simulate: {name}={value!r} mixes units with the voltage: give voltage= in "
                "volts with times in seconds (gyromembrane.units), or phi and times as plain "
                "nondimensional numbers")
    if not physical:
        return phi, t_final, times
    t_scale = None if scales is None else scales.time
    v_scale = None if scales is None else scales.voltage
    t_final = nondimensional(t_final, "time", t_scale, "t_final")
    if times is not None:
        times = nondimensional(times, "time", t_scale, "times")
    if callable(voltage) and not is_quantity(voltage):
        fn = voltage

        def phi(tau: float) -> float:
            value = fn(tau * t_scale)
            if not is_quantity(value):
                raise UnitError(f"simulate: voltage(t) must return volts (a Quantity), got "
                                f"{value!r} at t = {tau * t_scale:.6g} s")
            return nondimensional(value, "voltage", v_scale, "voltage(t)")

        return phi, t_final, times
    if not is_quantity(voltage):
        raise UnitError(f"simulate: voltage={voltage!r} is a plain number; voltage= takes volts "
                        "(e.g. kilovolts(4.6)); pass a nondimensional voltage as phi")
    return nondimensional(voltage, "voltage", v_scale, "voltage"), t_final, times


#: Output-interval length (tau, tens of natural periods) per base CVODES step budget.
STEP_SPAN = 100.0

#: ``run(start, stop, state)``: the states at ``t[start + 1 : stop + 1]`` from ``state`` at
#: ``t[start]`` (one CVODES call; RuntimeError if it fails).
Run = Callable[[int, int, np.ndarray], Any]


def sampled_run(membrane: CircularMembrane, opts: dict, t: np.ndarray,
                 values: np.ndarray) -> Run:
    """Piecewise-linear samples as controls ``phi = u0 + u1 (tau - u2)`` per output interval."""
    # CVODES' step limit counts per output interval: allow it per STEP_SPAN of tau spanned,
    # so a long run with few outputs is not cut short (the guard against a stall stays finite)
    spans = max(1, math.ceil(float(np.max(np.diff(t))) / STEP_SPAN))
    opts = {**opts, "max_num_steps": opts["max_num_steps"] * spans}
    x, u, tau = ca.SX.sym("x", membrane.n_states), ca.SX.sym("u", 3), ca.SX.sym("t")
    dae = {"x": x, "u": u, "t": tau, "ode": membrane.ode(x, u[0] + u[1] * (tau - u[2]))}
    controls = np.zeros((3, t.size))
    controls[0, 1:] = values[:-1]
    controls[1, 1:] = np.diff(values) / np.diff(t)
    controls[2, 1:] = t[:-1]

    def run(start: int, stop: int, state: np.ndarray) -> Any:
        integ = ca.integrator("membrane_cvodes", "cvodes", dae, float(t[start]),
                              t[start + 1:stop + 1], opts)
        return integ(x0=state, u=controls[:, start + 1:stop + 1])["xf"]

    return run


def periodic_run(membrane: CircularMembrane, opts: dict, t: np.ndarray,
                  forcing: Periodic) -> Run:
    """The voltage inside the ODE: fixed parameters, no restart at the output points."""

    # CVODES' step limit counts per output interval: allow it per forcing period spanned, so
    # a long run with few outputs is not cut short (the guard against a stall stays finite)
    spans = max(1, math.ceil(float(np.max(np.diff(t))) * forcing.omega / (2 * math.pi)))
    opts = {**opts, "max_num_steps": opts["max_num_steps"] * spans}

    def run(start: int, stop: int, state: np.ndarray) -> Any:
        _, integ = periodic_integrator(membrane, forcing, t[start + 1:stop + 1], opts,
                                       t0=float(t[start]))
        return integ(x0=state, p=forcing.parameters)["xf"]

    return run


def time_reached(run: Run, t: np.ndarray, x0: np.ndarray) -> tuple[float, np.ndarray]:
    """Last output time CVODES reaches (and the state there), integrating chunk by chunk."""
    start, state, end = 0, np.asarray(x0, dtype=float), t.size - 1
    while start < end:
        chunk = max(1, (end - start) // 16) if end - start > 32 else 1
        stop = start + chunk
        try:
            xf = np.asarray(run(start, stop, state))
        except RuntimeError:
            if chunk == 1:
                break
            end = stop  # refine inside this chunk
            continue
        start, state = stop, xf[:, -1]
    return float(t[start]), state
