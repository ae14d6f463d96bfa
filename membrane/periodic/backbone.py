"""Backbone curve: free-vibration frequency of the undamped membrane versus amplitude.

At a constant voltage the undamped Eq. 5.7 conserves
``E = (1/2) m(lam) lam'^2 + V(lam)`` with ``m = 1 + (2/3) eta^2 lam^-6`` and
``V = 2u - phi^2 lam^4 - 4 chi lam``.  An oscillation between the turning
points ``lam1 < lam0 < lam2`` (``V(lam1) = V(lam2) = E``) has the period
``T = 2 int sqrt(m / (2 (E - V))) dlam``; with ``lam = c + r sin theta`` the
integrand is smooth and Gauss-Legendre quadrature converges exponentially.
In the integrand, ``E - V(lam)`` is the integral of ``V'`` (no cancellation near
the turning points).  The frequency ``2 pi / T`` tends to the linear natural frequency
as the amplitude ``r = (lam2 - lam1)/2`` tends to 0, and to 0 at the
separatrix of the potential barrier (snap-through).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq

from membrane._checks import finite_array
from membrane.actuator.membrane import CircularMembrane
from membrane.periodic import _inputs as inp

__all__ = ["Backbone", "backbone"]

_X, _W = np.polynomial.legendre.leggauss(64)
_XI, _WI = np.polynomial.legendre.leggauss(24)


@dataclass(frozen=True, eq=False)
class Backbone:
    """Free-vibration frequency versus amplitude at one DC voltage.

    Attributes
    ----------
    membrane : CircularMembrane
        The actuator (its damping is ignored).
    phi : float
        The constant voltage.
    amplitude : numpy.ndarray
        ``(lam2 - lam1)/2`` of each oscillation.
    frequency : numpy.ndarray
        ``2 pi / T`` (rad per unit tau).
    min_stretch, max_stretch : numpy.ndarray
        Turning points ``lam1`` and ``lam2``.

    Examples
    --------
    >>> import membrane as m
    >>> bb = m.backbone(m.CircularMembrane(m.Gent(), 1.0), 0.2, amplitudes=[1e-3, 0.2])
    >>> bool(bb.frequency[1] > bb.frequency[0])  # Gent hardens at phi = 0.2 (no barrier)
    True
    """

    membrane: CircularMembrane
    phi: float
    amplitude: np.ndarray
    frequency: np.ndarray
    min_stretch: np.ndarray
    max_stretch: np.ndarray

    def plot(self, ax: Any = None) -> Any:
        """Frequency versus amplitude; see :func:`membrane.periodic.plot.backbone_plot`.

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
        >>> bb = m.backbone(m.CircularMembrane(m.Gent(), 1.0), 0.2, amplitudes=[0.01, 0.1])
        >>> bb.plot().get_ylabel()
        'stretch amplitude $(\\\\lambda_{max}-\\\\lambda_{min})/2$ (-)'
        """
        from membrane.periodic.plot import backbone_plot

        return backbone_plot([self], ax=ax)


def _dv(membrane: CircularMembrane, phi: float, lam: np.ndarray) -> np.ndarray:
    return 2 * membrane.material.material_function(lam) - 4 * phi**2 * lam**3 - 4 * membrane.chi


def _drop(membrane: CircularMembrane, phi: float, a: np.ndarray, b: float) -> np.ndarray:
    """``V(b) - V(a) = int_a^b V'`` for an array of ``a`` (Gauss-Legendre)."""
    a = np.atleast_1d(a)
    half = 0.5 * (b - a)
    x = 0.5 * (b + a)[:, None] + half[:, None] * _XI[None, :]
    return half * (_dv(membrane, phi, x.ravel()).reshape(x.shape) @ _WI)


def _valid(membrane: CircularMembrane, lam: float) -> bool:
    try:
        membrane.material.check_stretch(lam)
    except ValueError:
        return False
    return True


def _smallest_stretch(membrane: CircularMembrane, lam0: float) -> float:
    """Smallest stretch (>= 0.2 lam0) before the compressive lock-up, by bisection."""
    lo, hi = 0.2 * lam0, lam0
    if _valid(membrane, lo):
        return lo
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if _valid(membrane, mid) else (mid, hi)
    return hi


def _period(membrane: CircularMembrane, phi: float, lo: float, hi: float) -> float:
    c, r = 0.5 * (hi + lo), 0.5 * (hi - lo)
    theta = 0.5 * math.pi * _X
    lam = c + r * np.sin(theta)
    gap = _drop(membrane, phi, lam, hi)  # E - V(lam) > 0 inside
    mass = 1 + (2 / 3) * membrane.eta**2 * lam**-6
    f = r * np.cos(theta) * np.sqrt(mass / (2 * gap))
    return float(2 * 0.5 * math.pi * (f @ _W))


def backbone(membrane: CircularMembrane, phi: Any, amplitudes: Any = None) -> Backbone:
    """Backbone curve of the undamped membrane at the constant voltage ``phi``.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator (damping ignored).
    phi : float or Quantity
        Constant voltage (nondimensional, or V/kV with scales); the oscillation is
        about the smallest stable equilibrium.
    amplitudes : array_like, optional
        Amplitudes ``(lam2 - lam1)/2`` (positive, below the barrier); default 60
        values up to 99 % of the largest one that stays in the well.

    Returns
    -------
    Backbone

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0)
    >>> bb = m.backbone(mem, 0.2, amplitudes=[1e-4])
    >>> w0 = m.natural_frequency(mem, m.equilibria(mem, 0.2)[0])
    >>> bool(abs(bb.frequency[0] / w0 - 1) < 1e-6)
    True
    """
    from membrane.actuator.equilibria import equilibria
    from membrane.periodic._inputs import rest_equilibrium

    owner = "backbone"
    membrane = inp.elastic_membrane_arg(owner, membrane)
    phi = inp.voltage_arg(owner, membrane, phi, "phi")
    lam0 = rest_equilibrium(owner, membrane, phi)
    eqs = [e.stretch for e in equilibria(membrane, phi) if e.stretch > lam0 + 1e-9]
    barrier = eqs[0] if eqs else min(membrane.max_stretch, 50.0 * lam0)
    if math.isfinite(membrane.max_stretch):
        barrier = min(barrier, membrane.max_stretch * (1 - 1e-9))

    floor = _smallest_stretch(membrane, lam0)

    def lower(hi: float) -> float:
        v_hi = float(membrane.potential(hi, phi))
        lo = brentq(lambda lo: v_hi - float(membrane.potential(lo, phi)), floor, lam0,
                    xtol=1e-15, rtol=1e-15)
        for _ in range(3):  # polish on the quadrature (no cancellation at small amplitude)
            step = float(_drop(membrane, phi, np.array([lo]), hi)[0]) / float(
                _dv(membrane, phi, np.array([lo]))[0])
            if not (abs(step) < 1e-6 * (hi - lo) and lo + step > floor):
                break
            lo += step
        return lo

    # the largest oscillation in the well: lam2 at the barrier (bounded by the lock-up)
    hi_max = lam0 + (1 - 1e-6) * (barrier - lam0)
    v_floor = float(membrane.potential(floor, phi))
    if float(membrane.potential(hi_max, phi)) >= v_floor:  # the left wall is lower
        hi_max = brentq(lambda h: float(membrane.potential(h, phi)) - v_floor, lam0, hi_max,
                        xtol=1e-14)
        hi_max = lam0 + (1 - 1e-6) * (hi_max - lam0)
    a_max = 0.5 * (hi_max - lower(hi_max))
    if amplitudes is None:
        amplitudes = np.linspace(a_max / 60, 0.99 * a_max, 60)
    amps = finite_array(owner, "amplitudes", amplitudes)
    amps = np.atleast_1d(amps).ravel()
    if amps.size == 0 or np.any(amps <= 0) or np.any(amps >= a_max):
        raise ValueError(f"{owner}: amplitudes must be in (0, {a_max:.6g}) (the largest "
                         f"oscillation in the potential well at phi={phi:.6g}), got {amplitudes!r}")
    his, los, freqs = [], [], []
    for a in amps:
        # amplitude(h) > (h - lam0)/2, and ~ (h - lam0) for small h - lam0
        hi = brentq(lambda h, a=a: 0.5 * (h - lower(h)) - a, min(lam0 + 0.5 * a, hi_max),
                    hi_max, xtol=1e-15, rtol=1e-15)
        lo = lower(hi)
        his.append(hi)
        los.append(lo)
        freqs.append(2 * math.pi / _period(membrane, phi, lo, hi))
    return Backbone(membrane, phi, 0.5 * (np.array(his) - np.array(los)), np.array(freqs),
                    np.array(los), np.array(his))
