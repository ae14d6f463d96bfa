"""Path following for the circular membrane: the equilibrium curve and the fold curve.

Both use the generic engine :func:`membrane.actuator.continuation.continuation`:

- :func:`trace` follows ``r(lam, phi) = du/dlam - 2 phi^2 lam^3 - 2 chi = 0`` in
  ``(lam, phi)`` from the pre-stretch at ``phi = 0`` through every fold to near
  the lock-up (Fig. 5.4a);
- :func:`fold_curve` follows the folds ``r = 0, dr/dlam = 0`` in
  ``(lam, phi; chi)``.  The snap-through and snap-back branches meet at a cusp
  (where also ``d2r/dlam2 = 0``), a fold of this system in ``chi``: above the
  cusp load the membrane no longer snaps.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from membrane._checks import integer, real
from membrane._fastcall import fast
from membrane.actuator.continuation import continuation
from membrane.actuator.equilibria import DEFAULT_STRETCH_MAX, Fold, _check_membrane, folds
from membrane.actuator.membrane import CircularMembrane

__all__ = ["Cusp", "EquilibriumPath", "FoldCurve", "fold_curve", "trace"]

#: Default end of :func:`trace` for materials without lock-up.
TRACE_STRETCH_MAX = 20.0


@dataclass(frozen=True, eq=False)
class EquilibriumPath:
    """Equilibrium curve ``lam(phi)`` of a membrane, with stability and folds (Fig. 5.4a).

    Attributes
    ----------
    phi, stretch : numpy.ndarray
        Points along the curve (in arclength order).
    stable : numpy.ndarray
        Stability (sign of the linearised stiffness) at each point.
    folds : tuple of Fold
        Folds located on the path, in path order.
    chi : float
        Load of the membrane.

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0)
    >>> path = m.trace(mem)
    >>> [round(p, 3) for p in path.band], bool(path.stable[0])
    ([0.224, 0.369], True)
    """

    phi: np.ndarray
    stretch: np.ndarray
    stable: np.ndarray
    folds: tuple[Fold, ...]
    chi: float

    @property
    def band(self) -> tuple[float, float] | None:
        """``(phi_snap_back, phi_snap_through)``: the voltages with three equilibria, or None."""
        st = [f.phi for f in self.folds if f.kind == "snap-through"]
        sb = [f.phi for f in self.folds if f.kind == "snap-back"]
        if not st or not sb:
            return None
        return (min(sb), max(st))

    def plot(self, ax: Any = None) -> Any:
        """Stable solid, unstable dashed, three-equilibria band shaded (Fig. 5.4a).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in (a new figure if None).

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> import membrane as m
        >>> ax = m.trace(m.CircularMembrane(m.Gent(), chi=1.0)).plot()
        >>> ax.get_xlabel()
        'voltage $\\\\phi$ (-)'
        """
        from membrane.plotting import equilibrium_path_plot

        return equilibrium_path_plot(self, ax=ax)


@dataclass(frozen=True)
class Cusp:
    """Cusp of the fold curve: the load above which the membrane does not snap.

    Parameters
    ----------
    chi : float
        Load at the cusp.
    phi, stretch : float
        Voltage and stretch where the snap-through and snap-back folds meet.

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0)
    >>> cusp = m.fold_curve(mem, (0.5, 5.0)).cusp
    >>> bool(cusp.chi > 0.5 and cusp.phi > 0)
    True
    """

    chi: float
    phi: float
    stretch: float


@dataclass(frozen=True, eq=False)
class FoldCurve:
    """Fold (snap-through and snap-back) voltages versus load chi.

    Attributes
    ----------
    chi, phi, stretch : numpy.ndarray
        Points along the fold curve.
    kind : numpy.ndarray
        ``"snap-through"`` or ``"snap-back"`` at each point.
    cusp : Cusp or None
        Where the two branches meet (None if not in ``chi_range``).

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0)
    >>> curve = m.fold_curve(mem, (0.5, 5.0))
    >>> sorted(str(k) for k in set(curve.kind))
    ['snap-back', 'snap-through']
    """

    chi: np.ndarray
    phi: np.ndarray
    stretch: np.ndarray
    kind: np.ndarray
    cusp: Cusp | None

    def plot(self, ax: Any = None) -> Any:
        """Fold voltages versus load, with the cusp marked.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in (a new figure if None).

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> import membrane as m
        >>> ax = m.fold_curve(m.CircularMembrane(m.Gent(), chi=1.0), (0.5, 4.0)).plot()
        >>> ax.get_xlabel()
        'load $\\\\chi$ (-)'
        """
        from membrane.plotting import fold_curve_plot

        return fold_curve_plot(self, ax=ax)


def _stretch_stop(membrane: CircularMembrane, stretch_max: float | None) -> float:
    lock = membrane.max_stretch
    top = lock - 1e-3 * (lock - 1) if math.isfinite(lock) else TRACE_STRETCH_MAX
    if stretch_max is not None:
        top = min(top, real("trace", "stretch_max", stretch_max, above=1.0))
    return top


def trace(
    membrane: CircularMembrane,
    phi_max: float | None = None,
    stretch_max: float | None = None,
    step: float = 0.01,
    step_max: float = 0.1,
    max_steps: int = 20000,
) -> EquilibriumPath:
    """Pseudo-arclength continuation of the equilibrium curve from ``phi = 0``.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator.
    phi_max : float, optional
        Stop above this voltage (default 1.5 times the largest fold voltage, or 1).
    stretch_max : float, optional
        Stop above this stretch (default 0.1 % of ``lock-up - 1`` below the
        lock-up, or 20 without lock-up).
    step, step_max : float
        Initial and largest arclength step in ``(lam, phi)``.
    max_steps : int
        Largest number of steps.

    Returns
    -------
    EquilibriumPath

    Examples
    --------
    >>> import membrane as m
    >>> path = m.trace(m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0))
    >>> [round(f.phi, 3) for f in path.folds], round(path.band[1], 3)
    ([0.369, 0.224], 0.369)
    """
    membrane = _check_membrane(membrane)
    top = _stretch_stop(membrane, stretch_max)
    step = real("trace", "step", step, positive=True)
    step_max = real("trace", "step_max", step_max, positive=True)
    max_steps = integer("trace", "max_steps", max_steps, minimum=1)
    if phi_max is None:
        exact = folds(membrane)
        phi_max = 1.5 * max(f.phi for f in exact) if exact else 1.0
    else:
        phi_max = real("trace", "phi_max", phi_max, positive=True)
    # membrane.residual(lam, phi, chi) is shared per material: with chi as the fixed third
    # input the continuation system derived from it is cached across membranes and calls
    res, chi = fast(membrane.residual), membrane.chi
    result = continuation(
        membrane.residual, [membrane.prestretch], 0.0, parameters=[chi], direction=1,
        step=step, step_max=step_max,
        step_min=1e-10, max_steps=max_steps, p_bounds=(-1e-12, phi_max),
        x_bounds=([1.0], [top]),
        stability=lambda x, p: res.scalars(float(x[0]), p, chi)[1] > 0,
    )
    found = tuple(
        Fold(phi=abs(f.p), stretch=float(f.x[0]),
             kind="snap-through" if result.tangent[f.index, -1] > 0 else "snap-back")
        for f in result.folds
    )
    return EquilibriumPath(phi=result.p.copy(), stretch=result.x[:, 0].copy(),
                           stable=result.stable, folds=found, chi=membrane.chi)


def fold_curve(
    membrane: CircularMembrane,
    chi_range: tuple[float, float],
    step: float = 0.01,
    step_max: float = 0.1,
    stretch_max: float | None = None,
) -> FoldCurve:
    """Continue the folds in ``(chi, phi)`` and locate the cusp.

    Starts at the snap-through fold at ``chi_range[0]`` and follows the fold
    system in increasing ``chi``; at the cusp the curve turns back along the
    snap-back branch.  Without a cusp in the range, the snap-back branch is
    traced separately.  ``membrane.chi`` is ignored (the material and ``eta``
    are used).

    Parameters
    ----------
    membrane : CircularMembrane
        Gives the material.
    chi_range : (float, float)
        Load interval ``0 <= chi_min < chi_max``.
    step, step_max : float
        Initial and largest arclength step in ``(lam, phi, chi)``.
    stretch_max : float, optional
        Stretch bound (default: the lock-up stretch or 100).

    Returns
    -------
    FoldCurve

    Examples
    --------
    >>> import membrane as m
    >>> curve = m.fold_curve(m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0), (0.5, 5.0))
    >>> curve.cusp is not None
    True
    """
    membrane = _check_membrane(membrane)
    step = real("fold_curve", "step", step, positive=True)
    step_max = real("fold_curve", "step_max", step_max, positive=True)
    if stretch_max is not None:
        stretch_max = real("fold_curve", "stretch_max", stretch_max, above=1.0)
    try:
        c0, c1 = (float(c) for c in chi_range)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"fold_curve: chi_range must be two numbers, got {chi_range!r}") from exc
    if not (math.isfinite(c0) and math.isfinite(c1) and 0 <= c0 < c1):
        raise ValueError(f"fold_curve: chi_range must satisfy 0 <= chi_min < chi_max, "
                         f"got {chi_range!r}")
    start = dataclasses.replace(membrane, chi=c0, scales=None)
    initial = folds(start, stretch_max)
    if not initial:
        raise ValueError(f"fold_curve: the membrane has no folds at chi={c0} (start below the "
                         "cusp)")
    lock = membrane.max_stretch
    top = lock * (1 - 1e-9) if math.isfinite(lock) else DEFAULT_STRETCH_MAX
    if stretch_max is not None:
        top = min(top, float(stretch_max))
    lam, phi, chi = ca.SX.sym("lam"), ca.SX.sym("phi"), ca.SX.sym("chi")
    r, r_lam, _ = membrane.residual(lam, phi, chi)
    G = ca.Function("fold_system", [ca.vertcat(lam, phi), chi], [ca.vertcat(r, r_lam)])
    curvature = ca.Function("fold_curvature", [lam, phi, chi], [ca.gradient(r_lam, lam)])
    bounds = ([1.0, 0.0], [top, math.inf])

    def run(fold: Fold) -> Any:
        return continuation(G, [fold.stretch, fold.phi], c0, direction=1, step=step,
                            step_max=step_max, p_bounds=(c0 - 1e-12, c1), x_bounds=bounds)

    branches = [run(next((f for f in initial if f.kind == "snap-through"), initial[0]))]
    cusp = None
    if branches[0].folds:
        f = branches[0].folds[0]
        cusp = Cusp(chi=f.p, phi=float(f.x[1]), stretch=float(f.x[0]))
    else:
        branches += [run(f) for f in initial if f.kind == "snap-back"]
    x = np.concatenate([b.x for b in branches])
    p = np.concatenate([b.p for b in branches])
    keep = (p >= c0 - 1e-12) & (p <= c1) & (x[:, 1] >= 0)  # drop the stopping points
    x, p = x[keep], p[keep]
    kind = np.array(["snap-through" if float(curvature(xx[0], xx[1], pp)) < 0 else "snap-back"
                     for xx, pp in zip(x, p, strict=True)])
    return FoldCurve(chi=p, phi=x[:, 1], stretch=x[:, 0], kind=kind, cusp=cusp)
