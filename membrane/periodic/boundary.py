"""Dynamic instability under AC: the critical AC voltage versus Omega at a fixed DC voltage.

For each Omega the T-periodic orbit is followed from rest (``phi_ac = 0``, the
DC equilibrium) by continuation in phi_ac until it first loses stability:

- a fold of cycles (multiplier +1): the orbit disappears and the membrane
  jumps, usually over the potential barrier (snap-through); located by the
  Moore-Spence system of the continuation engine;
- a period doubling (multiplier -1): the T-periodic state is lost to a
  subharmonic one; located by regula falsi on ``(1 + rho1)(1 + rho2)``.

(With damping, ``|rho1 rho2| < 1``, so no other loss of stability exists.)
Selected points are verified by long CVODES runs of ``m.simulate`` (400 periods, the
exact voltage inside the ODE, sampled once per period): started next to the orbit (a kick
of 1e-4 of its amplitude), the membrane stays at 10 % below the boundary (the kick decays) and
leaves at 10 % above (the distance grows, or it snaps to the lock-up).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from membrane._checks import finite_array, integer, real
from membrane.actuator.continuation import continuation
from membrane.actuator.membrane import CircularMembrane
from membrane.actuator.simulate import SimulationError, simulate
from membrane.actuator.waveform import Waveform
from membrane.periodic import _inputs as inp
from membrane.periodic._inputs import rest_equilibrium
from membrane.periodic.adaptive import _locate_pd, _pd_test
from membrane.periodic.floquet import ATOL, RTOL
from membrane.periodic.harmonic import harmonic_system
from membrane.periodic.orbit import floquet_multipliers

__all__ = ["BoundaryCheck", "StabilityBoundary", "ac_stability_boundary"]

#: CVODES tolerances of the checks (those of the monodromy and floquet.stroboscopic).
TOLERANCES = {"rtol": RTOL, "atol": ATOL}


@dataclass(frozen=True)
class BoundaryCheck:
    """A CVODES run at one point near the boundary.

    Attributes
    ----------
    omega, phi_ac : float
        Where the run was made.
    left : bool
        Whether the membrane left the T-periodic orbit (or snapped through).
    deviation : float
        Largest distance of the stretch from the orbit over the last periods.

    Examples
    --------
    >>> BoundaryCheck(1.0, 0.1, False, 1e-9).left
    False
    """

    omega: float
    phi_ac: float
    left: bool
    deviation: float


@dataclass(frozen=True, eq=False)
class StabilityBoundary:
    """Critical AC voltage versus Omega at one DC voltage.

    Attributes
    ----------
    membrane : CircularMembrane
        The actuator.
    phi_dc : float
        The DC voltage.
    omega : numpy.ndarray
        Forcing frequencies.
    phi_ac : numpy.ndarray
        Critical AC voltage at each (NaN where none up to ``phi_ac_max``).
    kind : numpy.ndarray
        ``"fold"``, ``"period-doubling"`` or ``"none"`` at each Omega.
    amplitude : numpy.ndarray
        Stretch amplitude of the orbit at the boundary.
    checks : tuple of BoundaryCheck
        CVODES verifications.
    phi_ac_max : float
        The search limit (``kind == "none"``: stable at least up to it).

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> b = m.ac_stability_boundary(mem, 0.2, omega=[1.0, 2.6], phi_ac_max=0.2)
    >>> bool(b.phi_ac[1] < b.phi_ac[0])  # a dip at the primary resonance
    True
    """

    membrane: CircularMembrane
    phi_dc: float
    omega: np.ndarray
    phi_ac: np.ndarray
    kind: np.ndarray
    amplitude: np.ndarray
    checks: tuple[BoundaryCheck, ...]
    phi_ac_max: float = math.inf

    def plot(self, ax: Any = None, units: str = "nondimensional") -> Any:
        """The boundary; see :func:`membrane.periodic.plot.boundary_plot`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.
        units : {"nondimensional", "si"}
            Axis units.

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
        >>> m.ac_stability_boundary(mem, 0.2, omega=[1.0, 2.0], phi_ac_max=0.1).plot(
        ...     ).get_xlabel()
        'forcing frequency $\\\\Omega$ (rad per unit $\\\\tau$)'
        """
        from membrane.periodic.plot import boundary_plot

        return boundary_plot(self, ax=ax, units=units)


def _critical(membrane: CircularMembrane, phi_dc: float, omega: float, lam0: float,
              ac_max: float, harmonics: int) -> tuple[str, float, np.ndarray]:
    wf = Waveform(phi_dc, 0.0)
    system = harmonic_system(membrane, wf.cos, wf.sin, harmonics, 1)
    q0 = np.array([omega, phi_dc, 0.0])
    root = math.sqrt(system.n)
    fn = system.family("ac")
    state: dict[str, Any] = {"g": 1.0, "x": None, "p": 0.0, "kind": "none"}

    def stop(z: np.ndarray, p: float) -> bool:
        x = root * z
        q = np.array([omega, phi_dc, p])
        rho, _ = floquet_multipliers(system, wf.scaled(ac=max(p, 0.0)), x, q, "magnus")
        g = _pd_test(rho)
        if p < state["p"]:
            state["kind"] = "fold"
            return True
        if g < 0 and np.any(np.real(rho) < 0):
            state["kind"] = "period-doubling"
            state["pd"] = (state["x"], state["p"], state["g"], x.copy(), p, g)
            return True
        state.update(g=g, x=x.copy(), p=p)
        return False

    h = min(ac_max / 20, 0.02)  # in phi_ac and in RMS stretch
    top = min(membrane.max_stretch, 1e3) / root
    path = continuation(fn, np.full(system.n, lam0 / root), 0.0, parameters=q0, step=h, step_max=h,
                        step_min=1e-9 * h, p_bounds=(-math.inf, ac_max), max_steps=4000,
                        stop=stop, progress=False, tol=1e-11,
                        x_bounds=([1e-3 / root] * system.n, [top] * system.n))
    if state["kind"] == "fold" and path.folds:
        f = path.folds[-1]
        return "fold", float(f.p), root * f.x
    if state["kind"] == "period-doubling":
        x0, p0, g0, x1, p1, g1 = state["pd"]
        lam, p, _ = _locate_pd(system, wf, q0, 2, np.append(x0, p0), np.append(x1, p1), g0, g1,
                               "magnus")
        return "period-doubling", p, lam
    return "none", math.nan, root * path.x[-1]


#: Forcing periods per CVODES chunk of a boundary check.
CHUNK = 25


def _verify(membrane: CircularMembrane, phi_dc: float, omega: float, crit: float,
            harmonics: int, factor: float, periods: int, margin: float) -> BoundaryCheck:
    from membrane.periodic.orbit import periodic_orbit

    below = periodic_orbit(membrane, phi_dc, (1 - margin) * crit, omega, harmonics=harmonics,
                           floquet="magnus", tol=0.5)
    ac = factor * crit
    try:  # above a period doubling the (unstable) T-periodic orbit still exists
        ref = below if factor < 1 else periodic_orbit(
            membrane, phi_dc, ac, omega, harmonics=harmonics, guess=below, floquet="magnus",
            tol=0.5)
    except ValueError:  # above a fold it does not
        ref = below
    kick = 1e-4 * max(ref.amplitude, 1e-2)
    far = 0.2 * max(ref.amplitude, 1e-2)
    x = np.array([ref.stretch[0] + kick, ref.rate[0]])
    # in chunks of CHUNK periods (exact: each starts at a multiple of the period), ending
    # early once the verdict is settled: far from the orbit (left), or the kick decayed to
    # 1e-3 of itself (the orbit attracts: it stays); only slow growth needs every period
    parts: list[np.ndarray] = []
    done = 0
    while done < periods:
        k = min(CHUNK, periods - done)
        try:  # one CVODES run with the voltage inside the ODE, sampled once per period
            part = simulate(membrane, Waveform(phi_dc, ac), k * 2 * math.pi / omega, x0=x,
                            n_points=k + 1, omega=omega, **TOLERANCES).states[:, 1:]
        except SimulationError:  # CVODES stopped at the lock-up: snap-through
            return BoundaryCheck(omega, ac, True, math.inf)
        parts.append(part)
        done += k
        x = part[:, -1]
        recent = np.abs(part[0, -10:] - ref.stretch[0])
        if recent[-1] > far or (done >= 2 * CHUNK and np.max(recent) < 1e-3 * kick):
            break
    dist = np.abs(np.concatenate([p[0] for p in parts]) - ref.stretch[0])
    first, last = float(np.max(dist[:10])), float(np.max(dist[-10:]))
    # stays: the kick decays; leaves: the distance grows, or the state is far away
    left = last > far or last > 2 * first + 10 * kick
    return BoundaryCheck(omega, ac, bool(left), last)


def ac_stability_boundary(
    membrane: CircularMembrane,
    phi_dc: Any,
    omega: Any,
    *,
    phi_ac_max: Any = 0.3,
    harmonics: int = 12,
    verify: Any = (),
    periods: int = 400,
    margin: float = 0.1,
) -> StabilityBoundary:
    """Critical AC voltage versus Omega (fixed phi_dc): first loss of the T-periodic state.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator (with damping: the orbits are attracting below the boundary).
    phi_dc : float or Quantity
        DC voltage (below the static snap-through).
    omega : array_like of float, or Quantity
        Forcing frequencies (positive).
    phi_ac_max : float or Quantity
        Largest AC voltage searched (> 0).
    harmonics : int
        Harmonics H of the orbits.
    verify : sequence of int
        Indices of ``omega`` checked by CVODES at ``1 -+ margin`` times the critical value.
    periods : int
        Largest number of forcing periods of each CVODES check (>= 20); a check
        ends early (in chunks of :data:`CHUNK`) once it is far from the orbit
        or its initial kick has decayed to 1e-3 of itself.
    margin : float
        Relative distance of the CVODES checks from the boundary (0 < margin < 0.5).

    Returns
    -------
    StabilityBoundary

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> b = m.ac_stability_boundary(mem, 0.2, omega=[2.6], phi_ac_max=0.2, verify=[0])
    >>> str(b.kind[0]), [c.left for c in b.checks]
    ('fold', [False, True])
    """
    owner = "ac_stability_boundary"
    membrane = inp.elastic_membrane_arg(owner, membrane)
    phi_dc = inp.voltage_arg(owner, membrane, phi_dc, "phi_dc")
    if inp.is_quantity(omega):
        omegas = np.atleast_1d(inp.nondimensional(omega, "rate", inp.rate_scale(membrane),
                                                  "omega"))
    else:
        omegas = np.atleast_1d(finite_array(owner, "omega", omega)).ravel()
    if omegas.size == 0 or np.any(omegas <= 0):
        raise ValueError(f"{owner}: omega must be positive frequencies, got {omega!r}")
    ac_max = inp.voltage_arg(owner, membrane, phi_ac_max, "phi_ac_max")
    if not ac_max > 0:
        raise ValueError(f"{owner}: phi_ac_max must be > 0, got {ac_max!r}")
    harmonics = inp.harmonics_arg(owner, harmonics)
    periods = integer(owner, "periods", periods, minimum=20)
    margin = real(owner, "margin", margin, positive=True, at_most=0.5)
    try:
        verify = [integer(owner, "verify index", int(i) if isinstance(i, np.integer) else i,
                          minimum=-omegas.size) for i in verify]
    except TypeError:
        raise TypeError(f"{owner}: verify must be a sequence of indices of omega, got "
                        f"{verify!r}") from None
    if any(i >= omegas.size for i in verify):
        raise ValueError(f"{owner}: verify indices must be < {omegas.size}, got {verify!r}")
    lam0 = rest_equilibrium(owner, membrane, phi_dc)
    kinds, crit, amps = [], [], []
    with inp.single_thread():
        for om in omegas:
            kind, value, lam = _critical(membrane, phi_dc, float(om), lam0, ac_max, harmonics)
            kinds.append(kind)
            crit.append(value)
            amps.append(0.5 * (np.max(lam) - np.min(lam)))
        checks = []
        for i in verify:
            if kinds[i] == "none":
                continue
            for factor in (1 - margin, 1 + margin):
                checks.append(_verify(membrane, phi_dc, float(omegas[i]), crit[i], harmonics,
                                      factor, periods, margin))
    return StabilityBoundary(membrane, phi_dc, omegas.astype(float), np.array(crit),
                             np.array(kinds), np.array(amps), tuple(checks), ac_max)
