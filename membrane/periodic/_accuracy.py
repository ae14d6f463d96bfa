"""The accuracy warning and the stability tolerance shared by every periodic-orbit solver.

Harmonic balance (:mod:`membrane.periodic.orbit`) and collocation
(:mod:`membrane.periodic.collocation`) both warn with
:class:`PeriodicAccuracyWarning` when their error estimate exceeds ``tol``.
"""

from __future__ import annotations

__all__ = ["STABILITY_TOL", "PeriodicAccuracyWarning"]

#: Multipliers with modulus below ``1 + STABILITY_TOL`` count as stable: an undamped
#: membrane has neutral multipliers on the unit circle, equal to 1 only to rounding.
STABILITY_TOL = 1e-7


class PeriodicAccuracyWarning(UserWarning):
    """The truncation error estimate of an orbit exceeds the requested tolerance.

    Examples
    --------
    >>> import warnings, membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     _ = m.periodic_orbit(mem, 0.2, 0.02, 2.5, harmonics=2)
    >>> w[0].category.__name__
    'PeriodicAccuracyWarning'
    """
