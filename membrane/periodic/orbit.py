"""One periodic steady state of the membrane under a periodic voltage.

:func:`periodic_orbit` solves the harmonic-balance equations
(:mod:`membrane.periodic.harmonic`) by Newton's method from the linear
response about the DC equilibrium, falling back on continuation in the AC
level from rest, and computes the Floquet multipliers
(:mod:`membrane.periodic.floquet`).  The result carries the truncation error
estimate and warns when it exceeds ``tol``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from membrane._checks import integer
from membrane.actuator.continuation import continuation
from membrane.actuator.membrane import CircularMembrane
from membrane.actuator.waveform import Waveform
from membrane.periodic import _inputs as inp
from membrane.periodic._accuracy import STABILITY_TOL, PeriodicAccuracyWarning
from membrane.periodic._inputs import rest_equilibrium
from membrane.periodic.floquet import hill_multipliers, magnus_monodromy, monodromy
from membrane.periodic.harmonic import (
    HarmonicSystem,
    harmonic_system,
    resample,
    tail_error,
)
from membrane.periodic.viscous import branch_dissipation, viscous_system
from membrane.periodic.viscous_orbit import solve_orbit

__all__ = [
    "FLOQUET_METHODS", "FloquetMethod", "PeriodicAccuracyWarning", "PeriodicOrbit",
    "periodic_orbit",
]

FloquetMethod = Literal["monodromy", "magnus", "hill"]
FLOQUET_METHODS = ("monodromy", "magnus", "hill")


def _extremum(c: np.ndarray, s: float, sign: float) -> float:
    """Newton on the derivative of the trigonometric polynomial ``Re sum c_k e^{iks}``."""
    k = np.arange(c.size)
    for _ in range(8):
        e = np.exp(1j * k * s)
        d1 = np.real(np.sum(1j * k * c * e))
        d2 = np.real(np.sum(-(k**2) * c * e))
        if d2 * sign >= 0:
            break
        step = d1 / d2
        s -= step
        if abs(step) < 1e-14:
            break
    return float(np.real(np.sum(c * np.exp(1j * k * s))))


def extrema(samples: np.ndarray) -> tuple[float, float]:
    """Exact (min, max) of the trigonometric interpolant of one period of samples."""
    n = samples.size
    c = np.fft.rfft(samples) / n
    c[1:] *= 2
    dense = resample(samples, 16 * n)
    s = 2 * np.pi * np.arange(dense.size) / dense.size
    hi = _extremum(c, s[int(np.argmax(dense))], 1.0)
    lo = _extremum(c, s[int(np.argmin(dense))], -1.0)
    return min(lo, float(dense.min())), max(hi, float(dense.max()))


@dataclass(frozen=True, eq=False)
class PeriodicOrbit:
    """A periodic steady state: harmonic-balance samples, Floquet multipliers, error estimate.

    Attributes
    ----------
    membrane : CircularMembrane
        The actuator.
    waveform : Waveform
        The voltage ``phi(Omega tau)``.
    omega : float
        Forcing angular frequency Omega (rad per unit tau).
    multiple : int
        Orbit period in forcing periods (2 on a period-doubled branch).
    samples : numpy.ndarray
        Stretch at the ``N = 2H + 1`` nodes ``tau_j = multiple * 2 pi j / (N Omega)``.
    multipliers : numpy.ndarray
        Floquet multipliers, largest modulus first.
    error : float
        Truncation error estimate (amplitude of the highest harmonics, in stretch;
        of a viscoelastic membrane, the largest over the stretch and every ``xi_b``).
    defect : float
        ``max |x(kT) - x(0)|`` of a CVODES run from the orbit (NaN if not computed).
    inelastic : numpy.ndarray or None
        Inelastic stretches ``xi_b`` at the nodes, shape (branches, N), of a
        viscoelastic membrane (:mod:`membrane.periodic.viscous`); None if elastic.
        Its multipliers are those of the full state ``[lam, lam', xi...]``.

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> orb = m.periodic_orbit(mem, 0.2, 0.01, 1.5)
    >>> orb.stable, orb.time.shape == orb.stretch.shape, round(orb.amplitude, 5)
    (True, True, 0.00795)
    """

    membrane: CircularMembrane
    waveform: Waveform
    omega: float
    multiple: int
    samples: np.ndarray
    multipliers: np.ndarray
    error: float
    defect: float
    inelastic: np.ndarray | None = None

    @property
    def harmonics(self) -> int:
        """Harmonics H of the discretisation."""
        return (self.samples.size - 1) // 2

    @property
    def period(self) -> float:
        """Orbit period ``multiple * 2 pi / Omega`` (tau)."""
        return self.multiple * 2 * math.pi / self.omega

    @property
    def time(self) -> np.ndarray:
        """Node times over one period (tau)."""
        return self.period * np.arange(self.samples.size) / self.samples.size

    @property
    def stretch(self) -> np.ndarray:
        """Stretch at the node times."""
        return self.samples

    @property
    def rate(self) -> np.ndarray:
        """``dlam/dtau`` at the node times (spectral derivative)."""
        return self._system.rate(self.samples, self.omega)

    @property
    def phi(self) -> np.ndarray:
        """Voltage at the node times."""
        return np.asarray(self.waveform.values(self.omega * self.time), dtype=float)

    @property
    def min_stretch(self) -> float:
        """Minimum of the stretch over the period (of the trigonometric interpolant)."""
        return extrema(self.samples)[0]

    @property
    def max_stretch(self) -> float:
        """Maximum of the stretch over the period (of the trigonometric interpolant)."""
        return extrema(self.samples)[1]

    @property
    def amplitude(self) -> float:
        """``(max - min) / 2`` of the stretch."""
        lo, hi = extrema(self.samples)
        return 0.5 * (hi - lo)

    @property
    def mean_stretch(self) -> float:
        """Mean stretch over the period."""
        return float(np.mean(self.samples))

    @property
    def stable(self) -> bool:
        """All multipliers inside the unit circle (up to ``1 + STABILITY_TOL``: neutral counts)."""
        return bool(np.max(np.abs(self.multipliers)) < 1.0 + STABILITY_TOL)

    @property
    def _system(self) -> HarmonicSystem:
        if self.inelastic is not None:
            return viscous_system(self.membrane, self.waveform.cos, self.waveform.sin,
                                  self.harmonics, self.multiple)
        return harmonic_system(self.membrane, self.waveform.cos, self.waveform.sin,
                               self.harmonics, self.multiple)

    def dense(self, n: int = 512) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Time, stretch and rate on ``n`` equally spaced points of one period.

        Parameters
        ----------
        n : int
            Number of points (>= 2).

        Examples
        --------
        >>> import membrane as m
        >>> orb = m.periodic_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2, 0.01,
        ...                        1.5)
        >>> [a.shape for a in orb.dense(64)]
        [(64,), (64,), (64,)]
        """
        n = integer("PeriodicOrbit.dense", "n", n, minimum=2)
        lam = resample(self.samples, n)
        rate = resample(self.rate, n)
        return self.period * np.arange(n) / n, lam, rate

    def energy_balance(self) -> tuple[float, float]:
        """Work of the electrostatic force and viscous dissipation over one period.

        Multiplying Eq. 5.7 by ``lam'`` and integrating over a period (the
        energy ``(1/2) m lam'^2 + 2u - 4 chi lam`` is periodic) gives
        ``int 4 phi^2 lam^3 lam' dtau = int c lam'^2 dtau``.  Both integrals use
        the trigonometric interpolant on 8N points (exact trapezoidal rule).
        A viscoelastic membrane has the free energy ``u(lam, xi)`` in ``E``, and
        ``dE/dtau = 4 phi^2 lam^3 lam' - c lam'^2 + 2 (du/dxi) . xi'``, so the
        dissipated energy adds the dashpots' ``int -2 (du/dxi) . xi' dtau >= 0``.

        Returns
        -------
        input_work, dissipated : float

        Examples
        --------
        >>> import membrane as m
        >>> orb = m.periodic_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2, 0.01,
        ...                        1.5)
        >>> w, d = orb.energy_balance()
        >>> bool(abs(w - d) < 1e-10 * d)
        True
        """
        t, lam, rate = self.dense(8 * self.samples.size)
        phi = np.asarray(self.waveform.values(self.omega * t), dtype=float)
        work = float(np.mean(4 * phi**2 * lam**3 * rate) * self.period)
        dissipation = self.membrane.damping * rate**2
        if self.inelastic is not None:
            xi = np.array([resample(r, t.size) for r in self.inelastic])
            dissipation = dissipation + branch_dissipation(self.membrane, lam, rate, xi)
        dissipated = float(np.mean(dissipation) * self.period)
        return work, dissipated

    def plot(self, ax: Any = None, kind: Literal["time", "phase"] = "time") -> Any:
        """The orbit in time or in the phase plane; see :func:`membrane.periodic.plot.orbit_plot`.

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
        >>> orb = m.periodic_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2, 0.01,
        ...                        1.5)
        >>> orb.plot(kind="phase").get_xlabel()
        'stretch $\\\\lambda$ (-)'
        """
        from membrane.periodic.plot import orbit_plot

        return orbit_plot(self, ax=ax, kind=kind)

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
        >>> orb = m.periodic_orbit(m.CircularMembrane(m.Gent(), 1.0, damping=0.05), 0.2, 0.01,
        ...                        1.5)
        >>> orb.plot_multipliers().get_xlabel()
        'Re $\\\\rho$ (-)'
        """
        from membrane.periodic.plot import multipliers_plot

        return multipliers_plot([self], ax=ax)


def floquet_multipliers(system: HarmonicSystem, waveform: Waveform, lam: np.ndarray,
                        q: np.ndarray, method: FloquetMethod) -> tuple[np.ndarray, float]:
    """Multipliers (largest first) and the shooting defect (NaN for Hill's method)."""
    if method == "hill":
        return hill_multipliers(system, lam, q), math.nan
    if method == "magnus":
        mono = magnus_monodromy(system, waveform, lam, q)
        if not np.all(np.isfinite(mono)):  # the interpolant left the material's range
            return hill_multipliers(system, lam, q), math.nan
        rho = np.linalg.eigvals(mono)
        return rho[np.argsort(-np.abs(rho))], math.nan
    mono, defect = monodromy(system, waveform.cos, waveform.sin, lam, q)
    rho = np.linalg.eigvals(mono)
    return rho[np.argsort(-np.abs(rho))], defect


def make_orbit(system: HarmonicSystem, waveform: Waveform, lam: np.ndarray, omega: float,
               method: FloquetMethod, tol: float) -> PeriodicOrbit:
    """Wrap converged samples: multipliers, error estimate, warning above ``tol``."""
    q = np.array([omega, waveform.dc, waveform.ac])
    rho, defect = floquet_multipliers(system, waveform, lam, q, method)
    orbit = PeriodicOrbit(system.membrane, waveform, float(omega), system.multiple, lam.copy(),
                          rho, tail_error(lam), defect)
    _warn_error(orbit, tol)
    return orbit


def _warn_error(orbit: PeriodicOrbit, tol: float) -> None:
    if orbit.error > tol:
        warnings.warn(
            f"periodic orbit at omega={orbit.omega:.6g}: truncation error estimate "
            f"{orbit.error:.2e} > tol {tol:.1e}; increase harmonics (now {orbit.harmonics})",
            PeriodicAccuracyWarning, stacklevel=4)


def linear_guess(system: HarmonicSystem, waveform: Waveform, omega: float,
                 lam0: float) -> np.ndarray:
    """Linear response about the DC equilibrium ``lam0``, harmonic by harmonic."""
    mem = system.membrane
    dc = waveform.dc
    phi = system.phi(np.array([omega, dc, waveform.ac]))
    force = 4 * lam0**3 * (phi**2 - dc**2)
    k0 = float(mem.stiffness(lam0, dc))
    m0 = 1 + (2 / 3) * mem.eta**2 * lam0**-6
    n = system.n
    wk = (omega / system.multiple) * np.fft.fftfreq(n, 1.0 / n)
    den = k0 - m0 * wk**2 + 1j * mem.damping * wk
    den = np.where(np.abs(den) < 0.05 * k0, 0.05 * k0, den)
    y = np.real(np.fft.ifft(np.fft.fft(force) / den))
    return np.clip(lam0 + y, 0.5 * lam0 + 0.5, 0.5 * (lam0 + min(mem.max_stretch, 10 * lam0)))


def _homotopy(owner: str, system: HarmonicSystem, waveform: Waveform, omega: float,
              lam0: float) -> np.ndarray:
    """Continuation in the AC level from rest (ac = 0) to ``waveform.ac``."""
    target = waveform.ac
    root = math.sqrt(system.n)
    fn = system.family("ac")
    h = min(0.25 * target, 0.02)
    path = continuation(fn, np.full(system.n, lam0 / root), 0.0,
                        parameters=[omega, waveform.dc, 0.0], step=h, step_max=h,
                        p_bounds=(-math.inf, target), max_steps=2000, locate_folds=False,
                        progress=False, stop=lambda z, p: bool(np.any(root * z <= 0)))
    if path.reason != "p_bounds":
        raise ValueError(
            f"{owner}: no periodic orbit connected to rest at omega={omega:.6g}: continuation "
            f"in phi_ac stopped ({path.reason}) at phi_ac={path.p[-1]:.6g} < {target:.6g} "
            "(a fold: the membrane jumps or snaps through); pass a guess")
    a, b = path.p[-2], path.p[-1]
    w = (target - a) / (b - a)
    lam = system.solve(root * ((1 - w) * path.x[-2] + w * path.x[-1]),
                       np.array([omega, waveform.dc, target]))
    if lam is None:
        raise ValueError(f"{owner}: Newton failed at the end of the phi_ac continuation")
    return lam


def periodic_orbit(
    membrane: CircularMembrane,
    phi_dc: float,
    phi_ac: float,
    omega: float,
    *,
    waveform: Waveform | None = None,
    harmonics: int = 20,
    multiple: int = 1,
    guess: PeriodicOrbit | np.ndarray | None = None,
    floquet: FloquetMethod | Literal["collocation"] | None = None,
    tol: float = 1e-6,
    method: Literal["harmonic", "collocation"] = "harmonic",
    mesh: int = 40,
    degree: int = 4,
) -> Any:
    """Periodic steady state under ``phi = phi_dc + phi_ac cos(Omega tau)`` (or a waveform).

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator (any material, damping and eta).
    phi_dc, phi_ac : float or Quantity
        DC level and AC amplitude (nondimensional; volts or kV if the membrane has
        scales).  With ``waveform``, they replace its ``dc`` and ``ac``.
    omega : float or Quantity
        Forcing angular frequency Omega (rad per unit tau; ``hz(f)`` with scales).
    waveform : Waveform, optional
        Shape of the voltage (default ``cos``).
    harmonics : int
        Harmonics H of the orbit (``2H + 1`` samples; 1..400).
    multiple : int
        Orbit period in forcing periods (1 or 2).
    guess : PeriodicOrbit or array_like, optional
        Start of Newton's method (samples over one orbit period, any odd count);
        default the linear response about the DC equilibrium, then continuation
        in phi_ac from rest.
    floquet : {"monodromy", "magnus", "hill", "collocation"}, optional
        Multipliers from the CVODES monodromy matrix (also gives the shooting
        defect; the default of harmonic balance), a Magnus product along the orbit,
        Hill's method, or (``method="collocation"``, its default) condensed from the
        collocation Jacobian.
    tol : float
        Truncation error above which a :class:`PeriodicAccuracyWarning` is issued.
    method : {"harmonic", "collocation"}
        Harmonic balance (``harmonics``) or Gauss collocation in time (``mesh``,
        ``degree``; :func:`membrane.periodic.collocation_orbit.collocation_orbit`, which
        also takes a :class:`~membrane.actuator.piecewise.PiecewiseWaveform`).
    mesh, degree : int
        Mesh intervals and Gauss points per interval of collocation (ignored by
        harmonic balance).

    Returns
    -------
    PeriodicOrbit or CollocationOrbit

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> orb = m.periodic_orbit(mem, 0.2, 0.01, 1.5)
    >>> w, d = orb.energy_balance()
    >>> orb.stable, bool(abs(w - d) < 1e-10 * d), orb.defect < 1e-8
    (True, True, True)
    """
    owner = "periodic_orbit"
    if method == "collocation":
        from membrane.periodic.collocation_orbit import collocation_orbit

        if floquet not in (None, "collocation", "monodromy"):
            raise ValueError(f"{owner}: method='collocation' takes floquet 'collocation' or "
                             f"'monodromy', got {floquet!r}")
        return collocation_orbit(membrane, phi_dc, phi_ac, omega, waveform=waveform, mesh=mesh,
                                 degree=degree, multiple=multiple, guess=guess,
                                 floquet=floquet or "collocation", tol=tol)
    if method != "harmonic":
        raise ValueError(f"{owner}: method must be 'harmonic' or 'collocation', got {method!r}")
    floquet = "monodromy" if floquet is None else floquet
    membrane = inp.membrane_arg(owner, membrane)
    phi_dc = inp.voltage_arg(owner, membrane, phi_dc, "phi_dc")
    phi_ac = inp.voltage_arg(owner, membrane, phi_ac, "phi_ac", nonnegative=True)
    omega = inp.omega_arg(owner, membrane, omega)
    harmonics = inp.harmonics_arg(owner, harmonics)
    multiple = integer(owner, "multiple", multiple, minimum=1)
    if multiple > 2:
        raise ValueError(f"{owner}: multiple must be 1 or 2, got {multiple}")
    if floquet not in FLOQUET_METHODS:
        raise ValueError(f"{owner}: floquet must be one of {FLOQUET_METHODS}, got {floquet!r}")
    tol = inp.tolerance_arg(owner, tol)
    if waveform is None:
        waveform = Waveform(phi_dc, phi_ac)
    elif not isinstance(waveform, Waveform):
        raise TypeError(f"{owner}: waveform must be a membrane.periodic Waveform, got "
                        f"{waveform!r}")
    else:
        waveform = waveform.scaled(dc=phi_dc, ac=phi_ac)
    if membrane.n_inelastic:  # viscoelastic: harmonic balance over all states (viscous.py)
        vs, z, rho, defect = solve_orbit(owner, membrane, waveform, omega, harmonics, multiple,
                                         guess, floquet)
        lam, xi = vs.split(z)
        orbit = PeriodicOrbit(membrane, waveform, float(omega), multiple, lam, rho,
                              vs.error(z), defect, xi)
        _warn_error(orbit, tol)
        return orbit
    system = harmonic_system(membrane, waveform.cos, waveform.sin, harmonics, multiple)
    q = np.array([omega, waveform.dc, waveform.ac])
    lam = None
    if guess is not None:
        start = guess.samples if isinstance(guess, PeriodicOrbit) else guess
        try:
            start = np.asarray(start, dtype=float)
        except (TypeError, ValueError):
            raise TypeError(f"{owner}: guess must be a PeriodicOrbit or stretch samples, got "
                            f"{guess!r}") from None
        if start.ndim != 1 or start.size < 3 or start.size % 2 == 0 or not np.all(
                np.isfinite(start)):
            raise ValueError(f"{owner}: guess must be an odd number (>= 3) of finite stretch "
                             f"samples over one period, got shape {start.shape}")
        lam = system.solve(resample(start, system.n), q)
        if lam is None:
            raise ValueError(f"{owner}: Newton did not converge from the guess at "
                             f"omega={omega:.6g}")
    else:
        lam0 = rest_equilibrium(owner, membrane, waveform.dc)
        lam = system.solve(linear_guess(system, waveform, omega, lam0), q)
        if lam is None:
            lam = _homotopy(owner, system, waveform, omega, lam0)
    return make_orbit(system, waveform, lam, omega, floquet, tol)
