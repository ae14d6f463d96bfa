"""Periodic voltage waveforms ``phi(theta) = dc + ac * shape(theta)`` (theta = Omega tau).

A waveform is data, not a closure: the DC level, the AC level and the Fourier
coefficients of a zero-mean shape of unit first-harmonic size.  ``DC + AC``
is ``Waveform(dc, ac)`` (shape ``cos theta``); any other periodic voltage is
given by its Fourier coefficients or sampled over one period
(:meth:`Waveform.from_samples`).  The Maxwell stress goes with ``phi^2``, so
even a pure ``DC + AC`` voltage forces at Omega and 2 Omega.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from membrane._checks import finite_array, integer, real

__all__ = ["Waveform"]


@dataclass(frozen=True)
class Waveform:
    """Periodic nondimensional voltage ``phi(theta) = dc + ac * shape(theta)``.

    ``shape(theta) = sum_k cos_k cos(k theta) + sin_k sin(k theta)`` for
    ``k = 1, 2, ...``; theta is the forcing phase ``Omega tau`` (rad).

    Parameters
    ----------
    dc : float
        Mean voltage (finite).
    ac : float
        Amplitude factor of the shape (finite, >= 0).
    cos, sin : tuple of float
        Fourier coefficients of the shape, harmonics 1, 2, ... (default
        ``cos = (1.0,)``, ``sin = ()``: ``phi = dc + ac cos theta``).

    Examples
    --------
    >>> w = Waveform(0.2, 0.01)
    >>> round(float(w.values(np.array([0.0, np.pi]))[1]), 12)
    0.19
    >>> Waveform(0.2, 0.01, cos=(), sin=(1.0,)).harmonics
    1
    """

    dc: float
    ac: float
    cos: tuple[float, ...] = (1.0,)
    sin: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "dc", real("Waveform", "dc", self.dc))
        object.__setattr__(self, "ac", real("Waveform", "ac", self.ac, nonnegative=True))
        for name in ("cos", "sin"):
            value = getattr(self, name)
            if isinstance(value, (str, bytes)) or np.ndim(value) != 1:
                raise TypeError(f"Waveform: {name} must be a sequence of Fourier coefficients "
                                f"(harmonics 1, 2, ...), got {value!r}")
            arr = finite_array("Waveform", name, value, ndim=1)
            object.__setattr__(self, name, tuple(float(v) for v in arr))
        if not any(self.cos) and not any(self.sin):
            raise ValueError("Waveform: the shape is zero (cos and sin all zero); use a "
                             "constant voltage with ac=0 and cos=(1.0,) instead")

    @classmethod
    def from_samples(cls, values: Any, harmonics: int | None = None) -> Waveform:
        """Waveform from equally spaced samples of one period (``theta_j = 2 pi j / n``).

        Parameters
        ----------
        values : array_like
            Voltage samples over one period, without the repeated end point (>= 3, finite).
        harmonics : int, optional
            Harmonics kept (default all that the samples resolve, ``(n - 1) // 2``).

        Returns
        -------
        Waveform
            With ``ac = 1`` and the shape's coefficients from the DFT.

        Examples
        --------
        >>> theta = 2 * np.pi * np.arange(16) / 16
        >>> w = Waveform.from_samples(0.2 + 0.01 * np.cos(theta) + 0.002 * np.sin(3 * theta))
        >>> round(w.dc, 12), round(w.cos[0], 12), round(w.sin[2], 12)
        (0.2, 0.01, 0.002)
        """
        v = finite_array("Waveform.from_samples", "values", values, ndim=1)
        if v.size < 3:
            raise ValueError(f"Waveform.from_samples: values needs >= 3 samples, got {v.size}")
        top = (v.size - 1) // 2
        harmonics = top if harmonics is None else integer(
            "Waveform.from_samples", "harmonics", harmonics, minimum=1)
        if harmonics > top:
            raise ValueError(f"Waveform.from_samples: {v.size} samples resolve at most {top} "
                             f"harmonics, got harmonics={harmonics}")
        c = np.fft.rfft(v) / v.size
        cos = tuple(float(2 * c[k].real) for k in range(1, harmonics + 1))
        sin = tuple(float(-2 * c[k].imag) for k in range(1, harmonics + 1))
        return cls(float(c[0].real), 1.0, cos=cos, sin=sin)

    @property
    def harmonics(self) -> int:
        """Highest harmonic of the shape."""
        return max(len(self.cos), len(self.sin))

    def shape(self, theta: Any) -> Any:
        """Zero-mean shape at phase ``theta`` (numbers, arrays or casadi expressions).

        Parameters
        ----------
        theta : float, array_like or casadi SX/MX
            Forcing phase (rad).

        Examples
        --------
        >>> round(float(Waveform(0.0, 1.0).shape(0.0)), 12)
        1.0
        """
        import casadi as ca

        symbolic = isinstance(theta, (ca.SX, ca.MX))
        cosf, sinf = (ca.cos, ca.sin) if symbolic else (np.cos, np.sin)
        out = 0 * theta
        for k, a in enumerate(self.cos, start=1):
            if a:
                out = out + a * cosf(k * theta)
        for k, b in enumerate(self.sin, start=1):
            if b:
                out = out + b * sinf(k * theta)
        return out

    def values(self, theta: Any) -> Any:
        """Voltage ``dc + ac * shape(theta)``.

        Parameters
        ----------
        theta : float, array_like or casadi SX/MX
            Forcing phase (rad).

        Examples
        --------
        >>> round(float(Waveform(0.2, 0.01).values(0.0)), 12)
        0.21
        """
        return self.dc + self.ac * self.shape(theta)

    def scaled(self, dc: float | None = None, ac: float | None = None) -> Waveform:
        """The same shape at another DC or AC level.

        Parameters
        ----------
        dc, ac : float, optional
            New levels (default: unchanged).

        Examples
        --------
        >>> Waveform(0.2, 0.01).scaled(ac=0.02).ac
        0.02
        """
        return replace(self, dc=self.dc if dc is None else dc, ac=self.ac if ac is None else ac)
