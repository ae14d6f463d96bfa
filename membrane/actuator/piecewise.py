"""Piecewise-constant periodic voltages (square and pulse waves), for collocation in time.

``phi(theta) = dc + ac * shape(theta)``, the shape constant between switching
phases.  Its Fourier series converges like 1/k, so harmonic balance converges only
algebraically; orthogonal collocation (:mod:`membrane.periodic.collocation`) puts
mesh points at the switches and keeps its order.  :meth:`PiecewiseWaveform.fourier`
gives the truncated series as a :class:`membrane.actuator.waveform.Waveform` for
harmonic balance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from membrane._checks import finite_array, integer, real
from membrane.actuator.waveform import Waveform

__all__ = ["PiecewiseWaveform"]

TWO_PI = 2 * math.pi


@dataclass(frozen=True)
class PiecewiseWaveform:
    """Periodic voltage ``dc + ac * levels[i]`` for ``theta`` in ``[switches[i], switches[i+1])``.

    The last level holds from ``switches[-1]`` to ``switches[0] + 2 pi``; theta is the
    forcing phase ``Omega tau`` (rad).

    Parameters
    ----------
    dc : float
        Voltage offset (finite).
    ac : float
        Amplitude factor of the levels (finite, >= 0).
    switches : tuple of float
        Switching phases, strictly increasing in ``[0, 2 pi)`` (at least 2).
    levels : tuple of float
        Shape level after each switch (finite, same length as ``switches``).

    Examples
    --------
    >>> w = PiecewiseWaveform.square(0.2, 0.01)
    >>> [round(float(v), 12) for v in w.values(np.array([0.0, np.pi]))]
    [0.21, 0.19]
    >>> w.switches == (np.pi / 2, 3 * np.pi / 2)
    True
    """

    dc: float
    ac: float
    switches: tuple[float, ...]
    levels: tuple[float, ...]

    def __post_init__(self) -> None:
        owner = "PiecewiseWaveform"
        object.__setattr__(self, "dc", real(owner, "dc", self.dc))
        object.__setattr__(self, "ac", real(owner, "ac", self.ac, nonnegative=True))
        sw = finite_array(owner, "switches", self.switches, ndim=1)
        lv = finite_array(owner, "levels", self.levels, ndim=1)
        if sw.size < 2 or lv.size != sw.size:
            raise ValueError(f"{owner}: switches and levels need the same length >= 2, got "
                             f"{sw.size} switches and {lv.size} levels")
        if sw[0] < 0 or sw[-1] >= TWO_PI or np.any(np.diff(sw) <= 0):
            raise ValueError(f"{owner}: switches must increase strictly in [0, 2 pi), got "
                             f"{sw.tolist()}")
        if np.all(np.diff(lv) == 0):
            raise ValueError(f"{owner}: the levels are all equal ({lv[0]!r}): no switching")
        object.__setattr__(self, "switches", tuple(float(v) for v in sw))
        object.__setattr__(self, "levels", tuple(float(v) for v in lv))

    @classmethod
    def square(cls, dc: float, ac: float, duty: float = 0.5) -> PiecewiseWaveform:
        """Square wave of unit level, ``+1`` for ``|theta| < pi duty`` and ``-1`` elsewhere.

        Parameters
        ----------
        dc, ac : float
            Offset and amplitude.
        duty : float
            Fraction of the period at ``+1`` (in (0, 1)); 0.5 gives ``sign(cos theta)``.

        Returns
        -------
        PiecewiseWaveform

        Examples
        --------
        >>> PiecewiseWaveform.square(0.0, 1.0, duty=0.25).levels
        (-1.0, 1.0)
        """
        duty = real("PiecewiseWaveform.square", "duty", duty, positive=True)
        if not duty < 1:
            raise ValueError(f"PiecewiseWaveform.square: duty must be in (0, 1), got {duty!r}")
        half = math.pi * duty
        return cls(dc, ac, (half, TWO_PI - half), (-1.0, 1.0))

    def shape(self, theta: Any) -> np.ndarray:
        """Shape level at phase ``theta`` (numbers or arrays).

        Parameters
        ----------
        theta : float or array_like
            Forcing phase (rad).

        Examples
        --------
        >>> float(PiecewiseWaveform.square(0.0, 1.0).shape(3.0))
        -1.0
        """
        th = np.mod(np.asarray(theta, dtype=float), TWO_PI)
        idx = np.searchsorted(np.asarray(self.switches), th, side="right") - 1
        return np.asarray(self.levels)[idx]  # idx = -1 before the first switch: the last level

    def values(self, theta: Any) -> np.ndarray:
        """Voltage ``dc + ac * shape(theta)``.

        Parameters
        ----------
        theta : float or array_like
            Forcing phase (rad).

        Examples
        --------
        >>> round(float(PiecewiseWaveform.square(0.2, 0.01).values(0.1)), 12)
        0.21
        """
        return self.dc + self.ac * self.shape(theta)

    def scaled(self, dc: float | None = None, ac: float | None = None) -> PiecewiseWaveform:
        """The same shape at another DC or AC level.

        Parameters
        ----------
        dc, ac : float, optional
            New levels (default: unchanged).

        Examples
        --------
        >>> PiecewiseWaveform.square(0.2, 0.01).scaled(ac=0.02).ac
        0.02
        """
        return replace(self, dc=self.dc if dc is None else dc, ac=self.ac if ac is None else ac)

    def fourier(self, harmonics: int) -> Waveform:
        """Fourier series truncated at ``harmonics`` (exact coefficients), for harmonic balance.

        Parameters
        ----------
        harmonics : int
            Harmonics kept (>= 1).

        Returns
        -------
        Waveform
            With the shape's mean moved into ``dc``.

        Examples
        --------
        >>> w = PiecewiseWaveform.square(0.0, 1.0).fourier(3)
        >>> [round(c * np.pi / 4, 12) for c in w.cos]  # 4/pi (1, 0, -1/3)
        [1.0, 0.0, -0.333333333333]
        """
        harmonics = integer("PiecewiseWaveform.fourier", "harmonics", harmonics, minimum=1)
        a = np.asarray(self.switches)
        b = np.append(a[1:], a[0] + TWO_PI)
        lv = np.asarray(self.levels)
        k = np.arange(1, harmonics + 1)[:, None]
        cos = (lv * (np.sin(k * b) - np.sin(k * a))).sum(axis=1) / (math.pi * k[:, 0])
        sin = (lv * (np.cos(k * a) - np.cos(k * b))).sum(axis=1) / (math.pi * k[:, 0])
        mean = float(np.sum(lv * (b - a)) / TWO_PI)
        cos = np.where(np.abs(cos) < 1e-15, 0.0, cos)
        sin = np.where(np.abs(sin) < 1e-15, 0.0, sin)
        return Waveform(self.dc + self.ac * mean, self.ac, cos=tuple(cos), sin=tuple(sin))
