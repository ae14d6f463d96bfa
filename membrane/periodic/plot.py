"""Figures of the periodic response: response curves, orbits, multipliers, boundary, backbone.

Every function takes the result object(s) and an optional Axes, and returns
the Axes it drew in.  Stable orbits are solid, unstable dashed; folds of
cycles are circles, period doublings diamonds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from membrane.periodic._inputs import rate_scale, voltage_scale

__all__ = ["backbone_plot", "boundary_plot", "branch_plot", "multipliers_plot", "orbit_plot"]

_PARAM_LABEL = {
    "omega": (r"forcing frequency $\Omega$ (rad per unit $\tau$)", "forcing frequency (Hz)"),
    "phi_ac": (r"AC voltage $\phi_{ac}$ (-)", "AC voltage (kV)"),
    "phi_dc": (r"DC voltage $\phi_{dc}$ (-)", "DC voltage (kV)"),
}
_STYLES = ("-", "-.", ":", (0, (5, 1, 1, 1)))
_COLORS = ("tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown")


def _axes(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.4, 4.4))
    return ax


def _runs(mask: np.ndarray) -> list[slice]:
    edges = np.flatnonzero(np.diff(mask.astype(int))) + 1
    starts = np.concatenate([[0], edges])
    stops = np.concatenate([edges + 1, [mask.size]])
    return [slice(a, min(b, mask.size)) for a, b in zip(starts, stops, strict=True)]


def _factor(membrane: Any, parameter: str, units: str) -> float:
    if units == "nondimensional":
        return 1.0
    if units != "si":
        raise ValueError(f"units must be 'nondimensional' or 'si', got {units!r}")
    scale = rate_scale(membrane) if parameter == "omega" else voltage_scale(membrane)
    if scale is None:
        raise ValueError("units='si' needs a membrane with SI scales (from_physical)")
    return scale / (2 * math.pi) if parameter == "omega" else scale / 1e3


def branch_plot(branches: Sequence[Any], ax: Any = None, quantity: str = "amplitude",
                units: str = "nondimensional", labels: Sequence[str] | None = None) -> Any:
    """Response curves of one or more branches on one Axes.

    Parameters
    ----------
    branches : sequence of ResponseBranch
        Branches along the same parameter.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.
    quantity : {"amplitude", "extremes"}
        ``(max - min)/2`` of the stretch, or max and min stretch.
    units : {"nondimensional", "si"}
        Parameter axis units (Hz or kV need scales).
    labels : sequence of str, optional
        Legend label of each branch.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> frc = m.frequency_response(mem, 0.2, 0.01, omega=(1.0, 1.5), harmonics=8)
    >>> branch_plot([frc], quantity="extremes").get_ylabel()
    'stretch $\\\\lambda$ max / min (-)'
    """
    if quantity not in ("amplitude", "extremes"):
        raise ValueError(f"branch_plot: quantity must be 'amplitude' or 'extremes', got "
                         f"{quantity!r}")
    ax = _axes(ax)
    param = branches[0].parameter
    seen: set[str] = set()
    for i, br in enumerate(branches):
        f = _factor(br.membrane, br.parameter, units)
        x = br.values * f
        ys = [br.amplitude] if quantity == "amplitude" else [br.max_stretch, br.min_stretch]
        color = _COLORS[i % len(_COLORS)]
        name = labels[i] if labels else (f"period {br.multiple}T" if br.multiple > 1 else
                                         "periodic orbits")
        for y in ys:
            for run in _runs(br.stable):
                stable = bool(br.stable[run.start])
                ax.plot(x[run], y[run], color=color, lw=1.6 if stable else 1.2,
                        ls=_STYLES[i % len(_STYLES)] if stable else "--")
        # legend entries only for what is drawn (a branch may be all stable or all unstable)
        if br.stable.any():
            ax.plot([], [], color=color, ls=_STYLES[i % len(_STYLES)], label=f"{name}, stable")
        if not br.stable.all():
            ax.plot([], [], color=color, ls="--", lw=1.2, label=f"{name}, unstable")
        for pts, marker, what in ((br.folds, "o", "fold (jump)"),
                                  (br.period_doublings, "D", "period doubling")):
            if pts:
                px = [p.value * f for p in pts]
                py = ([p.amplitude for p in pts] if quantity == "amplitude"
                      else [float(np.max(p.samples)) for p in pts])
                ax.plot(px, py, marker, ms=6, mfc="none", color="k", ls="none",
                        label=None if what in seen else what)
                seen.add(what)
    ax.set_xlabel(_PARAM_LABEL[param][0 if units == "nondimensional" else 1])
    ax.set_ylabel(r"stretch amplitude $(\lambda_{max}-\lambda_{min})/2$ (-)"
                  if quantity == "amplitude" else r"stretch $\lambda$ max / min (-)")
    ax.legend(fontsize=8)
    return ax


def orbit_plot(orbit: Any, ax: Any = None, kind: str = "time") -> Any:
    """One orbit: stretch versus time (two periods) or the phase plane.

    Parameters
    ----------
    orbit : PeriodicOrbit
        The orbit.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.
    kind : {"time", "phase"}
        What to draw.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import membrane as m
    >>> orb = m.periodic_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2, 0.01, 1.5)
    >>> orbit_plot(orb).get_xlabel()
    'time $\\\\tau$ (-)'
    """
    if kind not in ("time", "phase"):
        raise ValueError(f"orbit_plot: kind must be 'time' or 'phase', got {kind!r}")
    ax = _axes(ax)
    t, lam, rate = orbit.dense(400)
    ls = "-" if orbit.stable else "--"
    label = (f"$\\Omega$ = {orbit.omega:.4g}, {'stable' if orbit.stable else 'unstable'}")
    if kind == "time":
        tt = np.concatenate([t, t + orbit.period])
        ax.plot(tt, np.concatenate([lam, lam]), ls=ls, label=label)
        ax.plot(orbit.time, orbit.stretch, "o", ms=3, mfc="none", label="harmonic-balance nodes")
        ax.set_xlabel(r"time $\tau$ (-)")
        ax.set_ylabel(r"stretch $\lambda$ (-)")
    else:
        ax.plot(np.append(lam, lam[0]), np.append(rate, rate[0]), ls=ls, label=label)
        ax.set_xlabel(r"stretch $\lambda$ (-)")
        ax.set_ylabel(r"rate $d\lambda/d\tau$ (-)")
    ax.legend(fontsize=8)
    return ax


def multipliers_plot(orbits: Sequence[Any], ax: Any = None) -> Any:
    """Floquet multipliers of orbits in the complex plane, with the unit circle.

    Parameters
    ----------
    orbits : sequence of PeriodicOrbit or ResponseBranch
        Orbits (or whole branches: all their multipliers).
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import membrane as m
    >>> orb = m.periodic_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2, 0.01, 1.5)
    >>> multipliers_plot([orb]).get_ylabel()
    'Im $\\\\rho$ (-)'
    """
    ax = _axes(ax)
    th = np.linspace(0, 2 * np.pi, 361)
    ax.plot(np.cos(th), np.sin(th), "k:", lw=1, label="unit circle")
    rho = np.concatenate([np.ravel(o.multipliers) for o in orbits])
    inside = np.abs(rho) < 1
    ax.plot(rho.real[inside], rho.imag[inside], "o", ms=4, mfc="none", color="tab:blue",
            label=r"$|\rho| < 1$")
    if np.any(~inside):
        ax.plot(rho.real[~inside], rho.imag[~inside], "x", ms=5, color="tab:red",
                label=r"$|\rho| \geq 1$")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(r"Re $\rho$ (-)")
    ax.set_ylabel(r"Im $\rho$ (-)")
    ax.legend(fontsize=8)
    return ax


def boundary_plot(boundary: Any, ax: Any = None, units: str = "nondimensional") -> Any:
    """Critical AC voltage versus Omega, with the kind of instability and CVODES checks.

    Parameters
    ----------
    boundary : StabilityBoundary
        From :func:`membrane.ac_stability_boundary`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.
    units : {"nondimensional", "si"}
        Axis units (Hz and kV need scales).

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> b = m.ac_stability_boundary(mem, 0.2, omega=[1.0, 2.0], phi_ac_max=0.1)
    >>> boundary_plot(b).get_ylabel()
    'critical AC voltage $\\\\phi_{ac}$ (-)'
    """
    ax = _axes(ax)
    fx = _factor(boundary.membrane, "omega", units)
    fy = _factor(boundary.membrane, "phi_ac", units)
    x, y = boundary.omega * fx, boundary.phi_ac * fy
    ax.plot(x, y, "k-", lw=1.2, label="stability boundary")
    for kind, marker, color in (("fold", "o", "tab:red"), ("period-doubling", "D", "tab:blue")):
        sel = boundary.kind == kind
        if np.any(sel):
            ax.plot(x[sel], y[sel], marker, ms=4, color=color, ls="none",
                    label=f"{kind} (jump)" if kind == "fold" else kind)
    top = boundary.phi_ac_max if math.isfinite(boundary.phi_ac_max) else np.nanmax(y)
    ax.fill_between(x, y, top * fy, color="0.9", label="no stable T-periodic orbit from rest")
    none = boundary.kind == "none"
    if np.any(none):
        ax.plot(x[none], np.full(none.sum(), top * fy), "^", ms=4, color="0.5", ls="none",
                label=r"stable up to the search limit $\phi_{ac,max}$")
    if boundary.checks:
        for c in boundary.checks:
            ax.plot(c.omega * fx, c.phi_ac * fy, "v" if c.left else "^", ms=7,
                    mfc="none" if not c.left else "tab:orange", color="tab:orange", ls="none")
        ax.plot([], [], "^", mfc="none", color="tab:orange", ls="none",
                label="CVODES: stays on the orbit")
        ax.plot([], [], "v", color="tab:orange", ls="none", label="CVODES: leaves it")
    ax.set_xlabel(_PARAM_LABEL["omega"][0 if units == "nondimensional" else 1])
    ax.set_ylabel(r"critical AC voltage $\phi_{ac}$ (-)" if units == "nondimensional"
                  else "critical AC voltage (kV)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return ax


def backbone_plot(backbones: Sequence[Any], ax: Any = None,
                  labels: Sequence[str] | None = None) -> Any:
    """Free-vibration frequency versus amplitude (backbone curves).

    Parameters
    ----------
    backbones : sequence of Backbone
        From :func:`membrane.backbone`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.
    labels : sequence of str, optional
        Legend labels (default the material names).

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import membrane as m
    >>> bb = m.backbone(m.CircularMembrane(m.Gent(), 1.0), 0.2, amplitudes=[0.01, 0.1])
    >>> backbone_plot([bb]).get_xlabel()
    'free-vibration frequency $\\\\omega$ (rad per unit $\\\\tau$)'
    """
    ax = _axes(ax)
    for i, bb in enumerate(backbones):
        name = labels[i] if labels else type(bb.membrane.material).__name__
        ax.plot(bb.frequency, bb.amplitude, color=_COLORS[i % len(_COLORS)],
                ls=_STYLES[i % len(_STYLES)], lw=1.6, label=name)
    ax.set_xlabel(r"free-vibration frequency $\omega$ (rad per unit $\tau$)")
    ax.set_ylabel(r"stretch amplitude $(\lambda_{max}-\lambda_{min})/2$ (-)")
    ax.legend(fontsize=8)
    return ax
