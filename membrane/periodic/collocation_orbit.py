"""One periodic orbit by orthogonal collocation in time (:mod:`membrane.periodic.collocation`).

:func:`collocation_orbit` solves the Gauss collocation equations by Newton's
method from the rest state at the DC equilibrium (continuation in the AC level
if that fails) or from a given orbit, estimates the error by mesh halving and
computes the Floquet multipliers from the collocation Jacobian (or the CVODES
monodromy).  ``m.periodic_orbit(..., method="collocation")`` calls it.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from membrane._checks import integer
from membrane.actuator.membrane import CircularMembrane
from membrane.actuator.piecewise import PiecewiseWaveform
from membrane.actuator.waveform import Waveform
from membrane.periodic import _inputs as inp
from membrane.periodic._accuracy import STABILITY_TOL, PeriodicAccuracyWarning
from membrane.periodic._collocation_start import breaks, from_rest, guess_states, refined
from membrane.periodic.collocation import (
    MAX_DEGREE,
    MAX_MESH,
    CollocationSystem,
    collocation_system,
)

__all__ = ["CollocationOrbit", "collocation_orbit"]

TWO_PI = 2 * math.pi
CollocationFloquet = Literal["collocation", "monodromy"]
FLOQUET = ("collocation", "monodromy")


@dataclass(frozen=True, eq=False)
class CollocationOrbit:
    """A periodic steady state by Gauss collocation: mesh, states, multipliers, error.

    Attributes
    ----------
    membrane : CircularMembrane
        The actuator.
    waveform : Waveform or PiecewiseWaveform
        The voltage ``phi(Omega tau)``.
    omega : float
        Forcing angular frequency Omega.
    multiple : int
        Orbit period in forcing periods.
    degree : int
        Gauss points per mesh interval.
    mesh : numpy.ndarray
        Mesh points in the orbit phase ``s`` (``tau = multiple s / Omega``), 0 to 2 pi.
    states : numpy.ndarray
        States at the interval starts and Gauss points, shape (intervals, degree + 1,
        n_states), ``x = [lam, lam', xi...]``.
    multipliers : numpy.ndarray
        Floquet multipliers, largest modulus first.
    error : float
        Error estimate (mesh halving: largest change of the stretch and inelastic
        stretches at the mesh points).
    defect : float
        ``max |x(kT) - x(0)|`` of a CVODES run (``floquet="monodromy"``; NaN otherwise).

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> orb = m.collocation_orbit(mem, 0.2, 0.01, 1.5)
    >>> orb.stable, orb.error < 1e-9, round(orb.amplitude, 5)
    (True, True, 0.00795)
    """

    membrane: CircularMembrane
    waveform: Waveform | PiecewiseWaveform
    omega: float
    multiple: int
    degree: int
    mesh: np.ndarray
    states: np.ndarray
    multipliers: np.ndarray
    error: float
    defect: float

    @property
    def _system(self) -> CollocationSystem:
        return collocation_system(self.membrane, self.mesh, self.degree, self.multiple)

    @property
    def intervals(self) -> int:
        """Number of mesh intervals."""
        return self.mesh.size - 1

    @property
    def period(self) -> float:
        """Orbit period ``multiple * 2 pi / Omega`` (tau)."""
        return self.multiple * TWO_PI / self.omega

    @property
    def time(self) -> np.ndarray:
        """Times of the interval starts and Gauss points (tau), increasing."""
        return self._system.times(self.omega)

    @property
    def stretch(self) -> np.ndarray:
        """Stretch at :attr:`time`."""
        return self.states[:, :, 0].ravel()

    @property
    def rate(self) -> np.ndarray:
        """``dlam/dtau`` at :attr:`time`."""
        return self.states[:, :, 1].ravel()

    @property
    def mesh_time(self) -> np.ndarray:
        """Times of the mesh points (tau), without the end of the period."""
        return self.mesh[:-1] * self.multiple / self.omega

    @property
    def mesh_states(self) -> np.ndarray:
        """States at the mesh points, shape (intervals, n_states) (order ``2 degree``)."""
        return self.states[:, 0, :]

    def states_at(self, time: Any) -> np.ndarray:
        """States of the collocation polynomials at times ``tau`` (any, taken mod the period).

        Parameters
        ----------
        time : float or array_like
            Times (tau).

        Returns
        -------
        numpy.ndarray
            Shape (len(time), n_states).

        Examples
        --------
        >>> import membrane as m
        >>> orb = m.collocation_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2,
        ...                           0.01, 1.5)
        >>> bool(np.allclose(orb.states_at(orb.period), orb.states_at(0.0), atol=1e-12))
        True
        """
        t = np.atleast_1d(np.asarray(time, dtype=float))
        s = np.mod(t * self.omega / self.multiple, TWO_PI)
        return self._system.states_at(self.states.ravel(), s)

    def dense(self, n: int = 512) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Time, stretch and rate on ``n`` equally spaced points of one period.

        Parameters
        ----------
        n : int
            Number of points (>= 2).

        Examples
        --------
        >>> import membrane as m
        >>> orb = m.collocation_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2,
        ...                           0.01, 1.5)
        >>> [a.shape for a in orb.dense(64)]
        [(64,), (64,)...(64,)]
        """
        n = integer("CollocationOrbit.dense", "n", n, minimum=2)
        t = self.period * np.arange(n) / n
        x = self.states_at(t)
        return t, x[:, 0], x[:, 1]

    @property
    def min_stretch(self) -> float:
        """Minimum of the stretch polynomials over the period."""
        return self._system.stretch_range(self.states.ravel())[0]

    @property
    def max_stretch(self) -> float:
        """Maximum of the stretch polynomials over the period."""
        return self._system.stretch_range(self.states.ravel())[1]

    @property
    def amplitude(self) -> float:
        """``(max - min) / 2`` of the stretch."""
        lo, hi = self._system.stretch_range(self.states.ravel())
        return 0.5 * (hi - lo)

    @property
    def mean_stretch(self) -> float:
        """Mean stretch over the period (Gauss quadrature of the polynomials: exact)."""
        d = self.degree
        w = 0.5 * np.polynomial.legendre.leggauss(d)[1]
        h = np.diff(self.mesh)
        return float(np.sum(h[:, None] * w[None, :] * self.states[:, 1:, 0]) / TWO_PI)

    @property
    def stable(self) -> bool:
        """All multipliers inside the unit circle (up to ``1 + STABILITY_TOL``)."""
        return bool(np.max(np.abs(self.multipliers)) < 1.0 + STABILITY_TOL)

    def energy_balance(self) -> tuple[float, float]:
        """Work of the electrostatic force and dissipated energy over one period.

        ``int 4 phi^2 lam^3 lam' dtau`` and ``int c lam'^2 dtau`` (plus the dashpots'
        ``int -2 (du/dxi) . xi' dtau`` of a viscoelastic membrane; see
        :meth:`membrane.periodic.orbit.PeriodicOrbit.energy_balance`), by the Gauss
        quadrature of each interval at its collocation points (order ``2 degree``; the
        voltage is smooth inside the intervals when the mesh holds the switches).
        The mean of ``phi^2`` is taken out of the work integrand first: it contributes
        ``mean * [lam^4] = 0`` over a period, but in floating point it leaves the round-off
        of the derivative of the high-degree polynomials (about 1e-12 at degree 6).

        Returns
        -------
        input_work, dissipated : float

        Examples
        --------
        >>> import membrane as m
        >>> mem = m.CircularMembrane(m.Gent(), 1.0, damping=0.05)
        >>> w, d = m.collocation_orbit(mem, 0.2, 0.01, 1.5).energy_balance()
        >>> bool(abs(w - d) < 1e-8 * d)
        True
        """
        system = self._system
        weight = (0.5 * np.polynomial.legendre.leggauss(self.degree)[1][None, :]
                  * np.diff(self.mesh)[:, None] * self.multiple / self.omega)  # dtau
        x = self.states[:, 1:, :]
        lam, rate = x[..., 0], x[..., 1]
        phi = system.voltage(self.waveform).T
        # a constant c0 in phi^2 contributes c0 [lam^4] = 0 over the period (continuity is
        # exact); removing it avoids the round-off of a large cancelling DC term
        force = phi**2 - np.sum(weight * phi**2) / np.sum(weight)
        work = float(np.sum(weight * 4 * force * lam**3 * rate))
        dissipation = self.membrane.damping * rate**2
        if self.membrane.n_inelastic:
            from membrane.periodic.viscous import branch_dissipation

            xi = x[..., 2:].reshape(-1, self.membrane.n_inelastic).T
            dissipation = dissipation + branch_dissipation(
                self.membrane, lam.ravel(), rate.ravel(), xi).reshape(lam.shape)
        return work, float(np.sum(weight * dissipation))

    def plot_multipliers(self, ax: Any = None) -> Any:
        """Multipliers and the unit circle; see :func:`membrane.periodic.plot.multipliers_plot`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> import membrane as m
        >>> orb = m.collocation_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2,
        ...                           0.01, 1.5, mesh=8)
        >>> orb.plot_multipliers().get_xlabel()
        'Re $\\\\rho$ (-)'
        """
        from membrane.periodic.plot import multipliers_plot

        return multipliers_plot([self], ax=ax)

    def plot(self, ax: Any = None, kind: Literal["time", "phase"] = "time") -> Any:
        """The orbit in time or in the phase plane; see :func:`collocation_plot`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in (a new figure if None).
        kind : {"time", "phase"}
            Stretch versus time, or rate versus stretch.

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> import membrane as m
        >>> orb = m.collocation_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2,
        ...                           0.01, 1.5)
        >>> orb.plot().get_xlabel()
        'time $\\\\tau$ (-)'
        """
        return collocation_plot(self, ax=ax, kind=kind)


def collocation_plot(orbit: CollocationOrbit, ax: Any = None, kind: str = "time") -> Any:
    """A collocation orbit over two periods (mesh points marked) or in the phase plane.

    Parameters
    ----------
    orbit : CollocationOrbit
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
    >>> orb = m.collocation_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2,
    ...                           0.01, 1.5, mesh=8)
    >>> collocation_plot(orb, kind="phase").get_ylabel()
    'rate $d\\\\lambda/d\\\\tau$ (-)'
    """
    if kind not in ("time", "phase"):
        raise ValueError(f"collocation_plot: kind must be 'time' or 'phase', got {kind!r}")
    import matplotlib.pyplot as plt

    if ax is None:
        ax = plt.figure(figsize=(6, 3.6)).add_subplot()
    t, lam, rate = orbit.dense(800)
    ls = "-" if orbit.stable else "--"
    label = f"$\\Omega$ = {orbit.omega:.4g}, {'stable' if orbit.stable else 'unstable'}"
    if kind == "time":
        ax.plot(np.concatenate([t, t + orbit.period]), np.concatenate([lam, lam]), ls=ls,
                label=label)
        ax.plot(orbit.mesh_time, orbit.mesh_states[:, 0], "s", ms=3, mfc="none",
                label=f"mesh points ({orbit.intervals}, degree {orbit.degree})")
        ax.set_xlabel(r"time $\tau$ (-)")
        ax.set_ylabel(r"stretch $\lambda$ (-)")
    else:
        ax.plot(np.append(lam, lam[0]), np.append(rate, rate[0]), ls=ls, label=label)
        ax.set_xlabel(r"stretch $\lambda$ (-)")
        ax.set_ylabel(r"rate $d\lambda/d\tau$ (-)")
    ax.legend(fontsize=8)
    return ax


def collocation_orbit(
    membrane: CircularMembrane,
    phi_dc: Any,
    phi_ac: Any,
    omega: Any,
    *,
    waveform: Waveform | PiecewiseWaveform | None = None,
    mesh: int = 40,
    degree: int = 4,
    multiple: int = 1,
    guess: Any = None,
    floquet: CollocationFloquet = "collocation",
    align: bool = True,
    tol: float = 1e-6,
) -> CollocationOrbit:
    """Periodic steady state by Gauss collocation in time, with a mesh-halving error estimate.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator (elastic or viscoelastic: all states are collocated).
    phi_dc, phi_ac : float or Quantity
        DC level and AC amplitude (replace the waveform's ``dc`` and ``ac``).
    omega : float or Quantity
        Forcing angular frequency Omega.
    waveform : Waveform or PiecewiseWaveform, optional
        Shape of the voltage (default ``cos``).
    mesh : int
        Mesh intervals over one orbit period (1..5000).
    degree : int
        Gauss-Legendre points per interval (1..10); order ``2 degree`` at the mesh points.
    multiple : int
        Orbit period in forcing periods (1 or 2).
    guess : CollocationOrbit, PeriodicOrbit or array_like, optional
        Newton start; default the rest state at the DC equilibrium, then continuation
        in phi_ac.
    floquet : {"collocation", "monodromy"}
        Multipliers condensed from the collocation Jacobian, or from the CVODES
        monodromy (also the shooting defect; a smooth :class:`Waveform` only).
    align : bool
        Put mesh points at the switches of a :class:`PiecewiseWaveform`.
    tol : float
        Error estimate above which a :class:`PeriodicAccuracyWarning` is issued.

    Returns
    -------
    CollocationOrbit

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> sq = m.PiecewiseWaveform.square(0.2, 0.01)
    >>> orb = m.collocation_orbit(mem, 0.2, 0.01, 1.5, waveform=sq, mesh=20)
    >>> orb.stable, orb.error < 1e-8
    (True, True)
    """
    owner = "collocation_orbit"
    membrane = inp.membrane_arg(owner, membrane)
    phi_dc = inp.voltage_arg(owner, membrane, phi_dc, "phi_dc")
    phi_ac = inp.voltage_arg(owner, membrane, phi_ac, "phi_ac", nonnegative=True)
    omega = inp.omega_arg(owner, membrane, omega)
    mesh = integer(owner, "mesh", mesh, minimum=1)
    if mesh > MAX_MESH:
        raise ValueError(f"{owner}: mesh must be an int in 1..{MAX_MESH}, got {mesh}")
    degree = integer(owner, "degree", degree, minimum=1)
    if degree > MAX_DEGREE:
        raise ValueError(f"{owner}: degree must be an int in 1..{MAX_DEGREE}, got {degree}")
    multiple = integer(owner, "multiple", multiple, minimum=1)
    if multiple > 2:
        raise ValueError(f"{owner}: multiple must be 1 or 2, got {multiple}")
    if floquet not in FLOQUET:
        raise ValueError(f"{owner}: floquet must be one of {FLOQUET}, got {floquet!r}")
    if not isinstance(align, bool):
        raise TypeError(f"{owner}: align must be a bool, got {align!r}")
    tol = inp.tolerance_arg(owner, tol)
    if waveform is None:
        waveform = Waveform(phi_dc, phi_ac)
    elif not isinstance(waveform, (Waveform, PiecewiseWaveform)):
        raise TypeError(f"{owner}: waveform must be a Waveform or PiecewiseWaveform, got "
                        f"{waveform!r}")
    else:
        waveform = waveform.scaled(dc=phi_dc, ac=phi_ac)
    if floquet == "monodromy" and not isinstance(waveform, Waveform):
        raise ValueError(f"{owner}: floquet='monodromy' needs a smooth Waveform (CVODES); use "
                         "floquet='collocation' for a PiecewiseWaveform")
    system = collocation_system(membrane, mesh, degree, multiple,
                                breaks(waveform, multiple) if align else ())
    phi = system.voltage(waveform)
    if guess is None:
        z, blocks = from_rest(owner, system, waveform, omega)
    else:
        out = system.newton(guess_states(owner, system, guess, omega), phi, omega)
        if out is None:
            raise ValueError(f"{owner}: Newton did not converge from the guess at "
                             f"omega={omega:.6g}")
        z, blocks = out
    fine = refined(system)
    out = fine.newton(system.states_at(z, fine.s.ravel()).ravel(), fine.voltage(waveform), omega)
    keep = [i for i in range(system.n) if i != 1]  # stretch and inelastic stretches
    if out is None:
        error = math.inf
    else:
        coarse = z.reshape(system.m, -1, system.n)[:, 0, keep]
        halved = out[0].reshape(fine.m, -1, fine.n)[::2, 0, keep]
        error = float(np.max(np.abs(coarse - halved)))
    defect = math.nan
    if floquet == "monodromy":
        from membrane.periodic.floquet import flow_function

        flow = flow_function(membrane, waveform.cos, waveform.sin, multiple)
        x0 = z[:system.n]
        xf, mono = flow(x0, [omega, waveform.dc, waveform.ac])
        mono = np.asarray(mono, dtype=float)
        defect = float(np.max(np.abs(np.asarray(xf, dtype=float).ravel() - x0)))
    else:
        mono = system.monodromy(blocks)
    rho = np.linalg.eigvals(mono)
    orbit = CollocationOrbit(membrane, waveform, float(omega), multiple, degree,
                             system.mesh.copy(), z.reshape(system.m, degree + 1, system.n),
                             rho[np.argsort(-np.abs(rho))], error, defect)
    if not error <= tol:
        warnings.warn(
            f"collocation orbit at omega={omega:.6g}: mesh-halving error estimate {error:.2e} "
            f"> tol {tol:.1e}; increase mesh (now {mesh}) or degree (now {degree})",
            PeriodicAccuracyWarning, stacklevel=2)
    return orbit
