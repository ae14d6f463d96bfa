"""Branches of periodic orbits: continuation in Omega, phi_ac or phi_dc, folds, period doubling.

The harmonic-balance residual ``F(lam, p)`` (one of ``omega``, ``ac``, ``dc``
free) goes to the generic pseudo-arclength engine
:func:`membrane.actuator.continuation`, which follows stable and unstable
orbits through folds and locates every fold of cycles (a jump in a sweep) by
the Moore-Spence system.  The Floquet multipliers of every point come from
a fourth-order Magnus product along the orbit (default; no ODE
solver), Hill's method or the CVODES monodromy matrix.  A real
multiplier crossing -1 (sign change of ``(1 + rho1)(1 + rho2)``) is a period
doubling, located by regula falsi; :meth:`ResponseBranch.period_doubled`
switches onto the period-doubled branch.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from membrane._checks import integer
from membrane.actuator.membrane import CircularMembrane
from membrane.actuator.waveform import Waveform
from membrane.periodic import _inputs as inp
from membrane.periodic.adaptive import (
    LIMIT,
    BranchStopWarning,
    _locate_pd,
    _pd_test,
    stop_message,
    trace,
)
from membrane.periodic.doubling import switch_branch
from membrane.periodic.harmonic import harmonic_system, resample, tail_error
from membrane.periodic.orbit import (
    FLOQUET_METHODS,
    STABILITY_TOL,
    FloquetMethod,
    PeriodicAccuracyWarning,
    PeriodicOrbit,
    extrema,
    floquet_multipliers,
    periodic_orbit,
)
from membrane.periodic.viscous_branch import viscous_branch

__all__ = ["BranchPoint", "Parameter", "ResponseBranch", "continue_orbit", "frequency_response"]

Parameter = Literal["omega", "phi_ac", "phi_dc"]
_Q = {"omega": "omega", "phi_ac": "ac", "phi_dc": "dc"}
_INDEX = {"omega": 0, "phi_ac": 2, "phi_dc": 1}


@dataclass(frozen=True, eq=False)
class BranchPoint:
    """A fold of cycles or a period doubling on a branch.

    Attributes
    ----------
    kind : {"fold", "period-doubling"}
        Multiplier +1 (fold: the orbit jumps) or -1 (period doubling).
    value : float
        Parameter at the point.
    index : int
        It lies between branch points ``index`` and ``index + 1``.
    samples : numpy.ndarray
        Orbit samples at the point.
    amplitude : float
        ``(max - min) / 2`` of the stretch there.
    converged : bool
        Whether the location converged (else the secant estimate).

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.02)
    >>> frc = m.frequency_response(mem, 0.2, 0.005, omega=(2.5, 2.9), harmonics=8, points=40)
    >>> [p.kind for p in frc.folds]
    ['fold', 'fold']
    """

    kind: Literal["fold", "period-doubling"]
    value: float
    index: int
    samples: np.ndarray
    amplitude: float
    converged: bool


@dataclass(frozen=True, eq=False)
class ResponseBranch:
    """A branch of periodic orbits along one parameter.

    Attributes
    ----------
    membrane : CircularMembrane
        The actuator.
    waveform : Waveform
        The voltage at the start (the free parameter replaces its level).
    base_omega : float
        Omega at the start (the value used when ``parameter`` is not Omega).
    parameter : {"omega", "phi_ac", "phi_dc"}
        The continuation parameter.
    values : numpy.ndarray
        Parameter at each point, shape (m,).
    samples : numpy.ndarray
        Orbit samples at each point, shape (m, 2H + 1).
    multipliers : numpy.ndarray
        Floquet multipliers, shape (m, 2), largest modulus first.
    multiple : int
        Orbit period in forcing periods.
    folds : tuple of BranchPoint
        Folds of cycles (jumps), in path order.
    period_doublings : tuple of BranchPoint
        Period-doubling points, in path order.
    reason : str
        Why the continuation stopped.
    harmonics : numpy.ndarray
        Harmonics H of each point (int, shape (m,)); ``samples`` hold every
        point at the largest H used (exact upsampling).
    inelastic : numpy.ndarray or None
        Inelastic stretches at each point, shape (m, branches, 2H + 1), of a
        viscoelastic membrane (then ``multipliers`` has ``2 + branches`` columns:
        the full state); None if elastic.

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.02)
    >>> frc = m.frequency_response(mem, 0.2, 0.005, omega=(2.5, 2.9), harmonics=8, points=40)
    >>> bool(frc.stable[0]), bool(frc.stable.all()), frc.omega.shape == frc.amplitude.shape
    (True, False, True)
    """

    membrane: CircularMembrane
    waveform: Waveform
    base_omega: float
    parameter: Parameter
    values: np.ndarray
    samples: np.ndarray
    multipliers: np.ndarray
    multiple: int
    folds: tuple[BranchPoint, ...]
    period_doublings: tuple[BranchPoint, ...]
    reason: str
    harmonics: np.ndarray
    inelastic: np.ndarray | None = None

    def _column(self, name: str) -> np.ndarray:
        if self.parameter == name:
            return self.values
        base = {"omega": self.base_omega, "phi_ac": self.waveform.ac,
                "phi_dc": self.waveform.dc}[name]
        return np.full(self.values.size, base)

    @property
    def omega(self) -> np.ndarray:
        """Omega at each point."""
        return self._column("omega")

    @property
    def phi_ac(self) -> np.ndarray:
        """AC level at each point."""
        return self._column("phi_ac")

    @property
    def phi_dc(self) -> np.ndarray:
        """DC level at each point."""
        return self._column("phi_dc")

    @functools.cached_property
    def _extrema(self) -> np.ndarray:
        return np.array([extrema(s) for s in self.samples])

    @property
    def amplitude(self) -> np.ndarray:
        """``(max - min) / 2`` of the stretch at each point."""
        return 0.5 * (self._extrema[:, 1] - self._extrema[:, 0])

    @property
    def max_stretch(self) -> np.ndarray:
        """Largest stretch over the period at each point."""
        return self._extrema[:, 1]

    @property
    def min_stretch(self) -> np.ndarray:
        """Smallest stretch over the period at each point."""
        return self._extrema[:, 0]

    @property
    def stable(self) -> np.ndarray:
        """All multipliers inside the unit circle (``1 + STABILITY_TOL``), at each point."""
        return np.max(np.abs(self.multipliers), axis=1) < 1.0 + STABILITY_TOL

    @property
    def error(self) -> np.ndarray:
        """Truncation error estimate at each point."""
        return np.array([tail_error(self._own(i)) for i in range(self.n_points)])

    def _own(self, index: int) -> np.ndarray:
        """Samples of point ``index`` at its own H (exact: the stored ones are upsampled)."""
        n = 2 * int(self.harmonics[index]) + 1
        s = self.samples[index]
        return s.copy() if s.size == n else resample(s, n)

    @property
    def n_points(self) -> int:
        """Number of points."""
        return int(self.values.size)

    def orbit(self, index: int) -> PeriodicOrbit:
        """The orbit at one point (multipliers as stored; no shooting defect).

        Parameters
        ----------
        index : int
            Point index (negative counts from the end).

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
        >>> frc = m.frequency_response(mem, 0.2, 0.01, omega=(1.0, 1.5), harmonics=8)
        >>> bool(frc.orbit(-1).omega == frc.omega[-1])
        True
        """
        index = integer("ResponseBranch.orbit", "index", index, minimum=-self.n_points)
        if index >= self.n_points:
            raise ValueError(f"ResponseBranch.orbit: index must be < {self.n_points}, got "
                             f"{index}")
        wf = self.waveform.scaled(dc=float(self.phi_dc[index]), ac=float(self.phi_ac[index]))
        return PeriodicOrbit(self.membrane, wf, float(self.omega[index]), self.multiple,
                             self._own(index), self.multipliers[index].copy(),
                             tail_error(self._own(index)), math.nan,
                             None if self.inelastic is None else self.inelastic[index].copy())

    def period_doubled(self, point: BranchPoint | None = None, *, points: int = 100,
                       floquet: FloquetMethod = "magnus",
                       max_harmonics: int | None = None) -> ResponseBranch:
        """Switch onto the period-doubled branch at a period-doubling point.

        Parameters
        ----------
        point : BranchPoint, optional
            One of :attr:`period_doublings` (default the first).
        points : int
            Resolution of the new branch, as in :func:`frequency_response`.
        floquet : {"magnus", "hill", "monodromy"}
            Multipliers of each point.
        max_harmonics : int, optional
            Cap of H on the new branch (its orbits start with twice the point's H;
            default three times that).

        Returns
        -------
        ResponseBranch
            With ``multiple = 2``, from the point until it rejoins the primary
            branch or leaves the parameter range of this branch.

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.02)
        >>> frc = m.frequency_response(mem, 0.2, 0.05, omega=(4.8, 5.8), harmonics=8)
        >>> sub = frc.period_doubled(points=30, max_harmonics=16)
        >>> sub.multiple, bool(sub.amplitude.max() > frc.amplitude.max())
        (2, True)
        """
        if point is None:
            if not self.period_doublings:
                raise ValueError("ResponseBranch.period_doubled: the branch has no period "
                                 "doubling")
            point = self.period_doublings[0]
        if self.inelastic is not None:
            raise ValueError("ResponseBranch.period_doubled: branch switching is not available "
                             "for a viscoelastic membrane (its period doublings are located)")
        if not isinstance(point, BranchPoint) or point.kind != "period-doubling":
            raise TypeError(f"ResponseBranch.period_doubled: point must be a period-doubling "
                            f"BranchPoint of this branch, got {point!r}")
        owner = "ResponseBranch.period_doubled"
        points = integer(owner, "points", points, minimum=10)
        start = point.samples.size - 1  # 2H of the point = H of the doubled orbit
        cap = _cap(owner, start, max_harmonics)
        with inp.single_thread():
            return switch_branch(self, point, points, floquet, run_branch, _INDEX, _Q, cap)

    def plot(self, ax: Any = None, quantity: Literal["amplitude", "extremes"] = "amplitude",
             units: Literal["nondimensional", "si"] = "nondimensional") -> Any:
        """Response curve: stable solid, unstable dashed, folds and period doublings marked.

        See :func:`membrane.periodic.plot.branch_plot`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.
        quantity : {"amplitude", "extremes"}
            ``(max - min)/2`` of the stretch, or the max and min stretch.
        units : {"nondimensional", "si"}
            Parameter axis in nondimensional units or in Hz / kV (needs scales).

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
        >>> frc = m.frequency_response(mem, 0.2, 0.01, omega=(1.0, 1.5), harmonics=8)
        >>> frc.plot().get_xlabel()
        'forcing frequency $\\\\Omega$ (rad per unit $\\\\tau$)'
        """
        from membrane.periodic.plot import branch_plot

        return branch_plot([self], ax=ax, quantity=quantity, units=units)


def run_branch(membrane: CircularMembrane, waveform: Waveform, omega: float,
               parameter: Parameter, start: np.ndarray, p0: float, bounds: tuple[float, float],
               direction: int, points: int, floquet: FloquetMethod, multiple: int,
               stop: Any = None, max_steps: int | None = None, tol: float = 1e-6,
               max_harmonics: int | None = None,
               tangent: np.ndarray | None = None) -> ResponseBranch:
    """Continuation of the harmonic-balance orbits and stability of every point.

    H adapts between the start's H and ``max_harmonics`` (see
    :mod:`membrane.periodic.adaptive`); the samples are stored at the largest
    H used (exact upsampling) and ``harmonics`` records the H of each point.
    ``tangent`` (in the scaled unknowns ``lam / sqrt(N)``, then the parameter)
    orients the start and corrects it on the normal hyperplane.
    """
    q0 = np.array([omega, waveform.dc, waveform.ac])
    i_q = _INDEX[parameter]
    run = trace(membrane, waveform, omega, _Q[parameter], start, p0, bounds, direction, points,
                multiple, stop, max_steps, tol, max_harmonics, tangent)
    values = np.array(run.values)
    hs = np.array(run.harmonics, dtype=int)
    last = float(values[-1])
    if run.reason == "limit":
        warnings.warn(
            f"branch stopped at {parameter}={last:.6g}: truncation error estimate "
            f"{tail_error(run.samples[-1]):.1e} > {LIMIT:.0e} with H = {hs[-1]}, the cap "
            "max_harmonics: raise max_harmonics", PeriodicAccuracyWarning, stacklevel=3)
    if run.reason not in ("p_bounds", "stop", "limit") or (
            run.reason == "limit" and membrane.damping == 0):
        warnings.warn(stop_message(membrane, waveform, parameter, last, run.reason),
                      BranchStopWarning, stacklevel=3)
    rho = np.empty((values.size, 2), dtype=complex)
    fixed = parameter == "omega"
    for i, (x, pp, h) in enumerate(zip(run.samples, values, hs, strict=True)):
        q = q0.copy()
        q[i_q] = pp
        system = harmonic_system(membrane, waveform.cos, waveform.sin, int(h), multiple)
        wf = waveform if fixed else waveform.scaled(dc=q[1], ac=q[2])
        rho[i] = floquet_multipliers(system, wf, x, q, floquet)[0]
    n_max = 2 * int(hs.max()) + 1
    samples = np.array([x if x.size == n_max else resample(x, n_max) for x in run.samples])
    folds = []
    for f, offset in run.folds:
        x = math.sqrt(f.x.size) * f.x
        lo, hi = extrema(x)
        folds.append(BranchPoint("fold", f.p, f.index + offset, x, 0.5 * (hi - lo),
                                 f.converged))
    g = np.array([_pd_test(r) for r in rho])
    pds = []
    for i in np.flatnonzero(g[:-1] * g[1:] < 0):
        # a fold (rho = +1) changes the sign of (1 + rho) only through rho = -1: skip folds
        if np.any(np.real(rho[i:i + 2]) < 0):
            h = int(hs[i + 1])
            system = harmonic_system(membrane, waveform.cos, waveform.sin, h, multiple)
            x0 = run.samples[i] if hs[i] == h else resample(run.samples[i], system.n)
            y0 = np.concatenate([x0, [values[i]]])
            y1 = np.concatenate([run.samples[i + 1], [values[i + 1]]])
            lam, p, ok = _locate_pd(system, waveform, q0, i_q, y0, y1, g[i], g[i + 1], floquet)
            lo, hi = extrema(lam)
            pds.append(BranchPoint("period-doubling", p, int(i), lam, 0.5 * (hi - lo), ok))
    return ResponseBranch(membrane, waveform, float(omega), parameter, values, samples, rho,
                          multiple, tuple(folds), tuple(pds), run.reason, hs)


def _cap(owner: str, harmonics: int, max_harmonics: int | None) -> int:
    if max_harmonics is None:
        return 3 * harmonics
    return integer(owner, "max_harmonics", max_harmonics, minimum=harmonics)


def continue_orbit(orbit: PeriodicOrbit, parameter: Parameter, bounds: tuple[Any, Any], *,
                   direction: Literal[1, -1] = 1, points: int = 200,
                   floquet: FloquetMethod = "magnus", tol: float = 1e-6,
                   max_harmonics: int | None = None) -> ResponseBranch:
    """Follow the orbits through ``orbit`` along Omega, phi_ac or phi_dc.

    Parameters
    ----------
    orbit : PeriodicOrbit
        The starting orbit (from :func:`periodic_orbit`).
    parameter : {"omega", "phi_ac", "phi_dc"}
        Continuation parameter.
    bounds : (low, high)
        The run stops at the first point outside (floats or Quantities).
    direction : {1, -1}
        Initial direction of the parameter.
    points : int
        Largest step ``(high - low) / points`` (so >= ``points`` points across).
    floquet : {"magnus", "hill", "monodromy"}
        Multipliers of each point.
    tol : float
        Truncation error tolerance of the adaptive harmonics (as in
        :func:`frequency_response`).
    max_harmonics : int, optional
        Cap of H (default three times the orbit's H).

    Returns
    -------
    ResponseBranch

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> orb = m.periodic_orbit(mem, 0.2, 0.01, 1.5, harmonics=8)
    >>> br = m.continue_orbit(orb, "phi_ac", (0.0, 0.05), points=20)
    >>> br.reason, bool(br.phi_ac[-1] >= 0.05)
    ('p_bounds', True)
    """
    owner = "continue_orbit"
    if not isinstance(orbit, PeriodicOrbit):
        raise TypeError(f"{owner}: orbit must be a PeriodicOrbit, got {orbit!r}")
    if parameter not in _Q:
        raise ValueError(f"{owner}: parameter must be one of {sorted(_Q)}, got {parameter!r}")
    kind = "rate" if parameter == "omega" else "voltage"
    bounds = inp.range_arg(owner, orbit.membrane, bounds, "bounds", kind)
    if direction not in (1, -1) or isinstance(direction, bool):
        raise ValueError(f"{owner}: direction must be 1 or -1, got {direction!r}")
    points = integer(owner, "points", points, minimum=10)
    if floquet not in FLOQUET_METHODS:
        raise ValueError(f"{owner}: floquet must be one of {FLOQUET_METHODS}, got {floquet!r}")
    p0 = {"omega": orbit.omega, "phi_ac": orbit.waveform.ac, "phi_dc": orbit.waveform.dc}[
        parameter]
    if not bounds[0] <= p0 <= bounds[1]:
        raise ValueError(f"{owner}: the orbit's {parameter}={p0:.6g} is outside bounds "
                         f"{bounds}")
    tol = inp.tolerance_arg(owner, tol)
    cap = _cap(owner, orbit.harmonics, max_harmonics)
    with inp.single_thread():
        if orbit.inelastic is not None:  # viscoelastic: all states (viscous_branch.py)
            return viscous_branch(orbit, parameter, bounds, direction, points, floquet,
                                  ResponseBranch, BranchPoint)
        return run_branch(orbit.membrane, orbit.waveform, orbit.omega, parameter,
                          orbit.samples, p0, bounds, direction, points, floquet, orbit.multiple,
                          tol=tol, max_harmonics=cap)


def frequency_response(
    membrane: CircularMembrane,
    phi_dc: float,
    phi_ac: float,
    omega: tuple[Any, Any] = (0.2, 3.0),
    *,
    waveform: Waveform | None = None,
    harmonics: int = 20,
    points: int = 200,
    floquet: FloquetMethod = "magnus",
    tol: float = 1e-6,
    max_harmonics: int | None = None,
) -> ResponseBranch:
    """Frequency-response curve from ``omega[0]`` to ``omega[1]``, through every fold.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator.
    phi_dc, phi_ac : float or Quantity
        DC level and AC amplitude (V or kV with scales).
    omega : (low, high)
        Range of Omega (floats in rad per unit tau, or Quantities such as ``hz``).
    waveform : Waveform, optional
        Voltage shape (default ``cos``).
    harmonics : int
        Harmonics H at the start (and the least H used).
    points : int
        The largest arclength step is ``(high - low) / points`` (>= 10).
    floquet : {"magnus", "hill", "monodromy"}
        Multipliers of each point (default: the Magnus monodromy along the orbit).
    tol : float
        Truncation error tolerance: a warning at the start orbit above it; on the
        branch H is raised by 1.5x (up to ``max_harmonics``) where the error
        estimate exceeds it, and lowered again where ``tol / 100`` is met with
        fewer (see :mod:`membrane.periodic.adaptive`).
    max_harmonics : int, optional
        Cap of H on the branch (default ``3 * harmonics``; ``harmonics`` keeps H
        fixed).  At the cap the branch stops with a ``PeriodicAccuracyWarning``
        where the error estimate exceeds 1e-4.

    Returns
    -------
    ResponseBranch

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.02)
    >>> frc = m.frequency_response(mem, 0.2, 0.005, omega=(2.5, 2.9), harmonics=8, points=40)
    >>> [round(f.value, 4) for f in frc.folds]  # H raised from 8 to 18 near the folds
    [2.7064, 2.6719]
    >>> sorted(set(frc.harmonics.tolist()))
    [8, 12, 18]
    """
    owner = "frequency_response"
    membrane = inp.membrane_arg(owner, membrane)
    low, high = inp.range_arg(owner, membrane, omega, "omega", "rate")
    points = integer(owner, "points", points, minimum=10)
    if floquet not in FLOQUET_METHODS:
        raise ValueError(f"{owner}: floquet must be one of {FLOQUET_METHODS}, got {floquet!r}")
    with inp.single_thread():
        start = periodic_orbit(membrane, phi_dc, phi_ac, low, waveform=waveform,
                               harmonics=harmonics, floquet=floquet, tol=tol)
        if start.inelastic is not None:  # viscoelastic: all states (viscous_branch.py)
            return viscous_branch(start, "omega", (low, high), 1, points, floquet,
                                  ResponseBranch, BranchPoint)
        cap = _cap(owner, start.harmonics, max_harmonics)
        return run_branch(membrane, start.waveform, low, "omega", start.samples, low,
                          (low, high), 1, points, floquet, 1, tol=float(tol),
                          max_harmonics=cap)
