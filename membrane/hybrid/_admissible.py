"""Admissibility of stretches for the hybrid solvers: the material's check with a fast path."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from membrane.materials.hyperelastic import Material

__all__ = ["check_stretches"]


def check_stretches(material: Any, lam1: Any, lam2: Any) -> None:
    """``material.check_stretch(lam1, lam2)``, with a fast path for admissible stretches.

    For a library material (whose ``check_stretch`` is the base class's) the
    admissible case is decided by one vectorised test of positivity, finiteness and
    ``I1 - 3 < Jm``; only a failing case (or a user override) calls the full check,
    which raises with its message.

    Parameters
    ----------
    material : membrane.Material
        The material.
    lam1, lam2 : float or ndarray
        In-plane principal stretches (broadcast).

    Examples
    --------
    >>> import membrane as m
    >>> check_stretches(m.Gent(Jm=138.8), 2.0, 3.0)  # admissible: returns None
    >>> check_stretches(m.Gent(Jm=138.8), 9.0, 9.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: Gent: stretch at or past the lock-up I1 - 3 >= Jm = 138.8 ...
    """
    if type(material).check_stretch is Material.check_stretch:
        jm = material.lockup_invariant
        if isinstance(lam1, float) and isinstance(lam2, float):
            prod = lam1 * lam2
            if lam1 > 0 and lam2 > 0 and prod > 0:
                i1 = lam1 * lam1 + lam2 * lam2 + 1.0 / (prod * prod) if prod > 1e-150 else math.inf
                if math.isfinite(i1) and i1 - 3 < jm:
                    return
            material.check_stretch(lam1, lam2)
            return
        a, b = np.asarray(lam1, float), np.asarray(lam2, float)
        if a.size and b.size and min(a.min(), b.min()) > 1e-50 and max(a.max(), b.max()) < 1e50:
            i1 = a * a + b * b + 1.0 / (a * b) ** 2  # no overflow in this range
            if (i1 - 3).max() < jm:
                return
    material.check_stretch(lam1, lam2)
